//! `rotorsid campbell`: the exact modes at a sweep of operating points (wind
//! speeds on the blade's schedule, or rotor speeds at one wind) of one blade
//! (rotating frame) or of the three-bladed rotor (fixed frame, multi-blade
//! coordinates), tracked across the points by MAC, written as
//! `campbell.csv` and the Campbell figure.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use rotorsid_aero::{InductionLayout, OperatingPoint, Wake};
use rotorsid_aeroelastic::linear::linearize;
use rotorsid_aeroelastic::steady::steady_state;
use rotorsid_aeroelastic::study::{StudyOptions, exact_as_mode};
use rotorsid_aeroelastic::system::{AeroelasticModel, CouplingParams};
use rotorsid_blade::Blade;
use rotorsid_capture::write_atomic_with;
use rotorsid_ident::{Mode, Track, TrackParams, track_sweep};
use rotorsid_plot::{Campbell, CampbellPoint, CampbellTrack, Theme};

use crate::args::{induction_parser, wake_parser};
use crate::staging::Staging;

/// Arguments of `rotorsid campbell`.
#[derive(Debug, Clone, Args)]
pub struct CampbellArgs {
    /// A blade: `nm80` (the default), `nrel5mw` or a blade TOML file. Its
    /// modes are the exact linearization in the rotating frame (one blade on
    /// a hub at prescribed speed).
    #[arg(long, conflicts_with = "rotor")]
    pub blade: Option<String>,
    /// The rotor of a blade (`nm80`, `nrel5mw` or a blade TOML file; its
    /// blade count): the fixed-frame modes in multi-blade coordinates
    /// (collective, BW, FW; `rotorsid-rotor`, the azimuth-averaged MBC model,
    /// exact for this isotropic rotor).
    #[arg(long)]
    pub rotor: Option<String>,
    /// Wind speeds [m/s], comma separated; rotor speed and pitch from the
    /// blade's schedule at each.
    #[arg(
        long,
        value_delimiter = ',',
        required_unless_present = "rotor_speeds",
        conflicts_with = "rotor_speeds"
    )]
    pub winds: Vec<f64>,
    /// Rotor speeds [rpm], comma separated, at the one wind speed `--wind`.
    #[arg(long, value_delimiter = ',', requires = "wind")]
    pub rotor_speeds: Vec<f64>,
    /// The wind speed [m/s] of a `--rotor-speeds` sweep.
    #[arg(long, conflicts_with = "winds")]
    pub wind: Option<f64>,
    /// Pitch [deg] of a `--rotor-speeds` sweep (default: the schedule's at `--wind`).
    #[arg(long, allow_negative_numbers = true, requires = "rotor_speeds")]
    pub pitch: Option<f64>,
    /// Wake model. `frozen` (the default, as `linearize --blade`): the
    /// structure's modes with the aerodynamic stiffness and damping of a
    /// fixed induction; `dynamic` adds the inflow state (`quasi-steady`:
    /// blade only).
    #[arg(long, value_parser = wake_parser(), default_value = "frozen")]
    pub wake: Wake,
    /// Induction layout.
    #[arg(long, value_parser = induction_parser(), default_value = "uniform")]
    pub induction: InductionLayout,
    /// Structural damping of the blade: `on` (the blade's own), `off`, or a
    /// ratio of critical on every non-rotating mode (as `analyze`).
    #[arg(long, value_parser = crate::args::parse_structural_damping, default_value = "on")]
    pub structural_damping: crate::args::StructuralDamping,
    /// A tracking step whose MAC is below this flags the track
    /// (`uncertain`); below 0.5 a step opens a new track unless the labels agree.
    #[arg(long, default_value_t = 0.8)]
    pub flag_mac: f64,
    /// Number of tracks in the figure and the table (every track goes to campbell.csv).
    #[arg(long, default_value_t = 6)]
    pub modes: usize,
    /// Output directory (built beside it and moved into place whole).
    #[arg(long, default_value = "campbell")]
    pub out: PathBuf,
    /// Worker threads (default: the available cores); the results are the
    /// same bits for any number.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Also identify each point's modes from free decays, as `analyze` does
    /// (one record along each of the first five exact modes, fitted
    /// together, with the verdict): `--blade` with `--winds` only.
    #[arg(long, conflicts_with_all = ["rotor", "rotor_speeds"])]
    pub identify: bool,
    /// Free-decay duration [s] of `--identify`.
    #[arg(long, default_value_t = 40.0, requires = "identify")]
    pub duration: f64,
    /// Do not draw the figure.
    #[arg(long)]
    pub no_plots: bool,
    /// No table on standard output.
    #[arg(long)]
    pub quiet: bool,
}

/// The multiples of the rotation frequency drawn on the diagram.
pub const HARMONICS: [u32; 3] = [1, 3, 6];

/// One operating point of the sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    /// Wind speed [m/s].
    pub wind_speed: f64,
    /// Rotor speed [rad/s].
    pub rotor_speed: f64,
    /// Collective pitch [rad].
    pub pitch: f64,
}

/// The exact, tracked modes of a sweep.
#[derive(Debug, Clone)]
pub struct CampbellResult {
    /// What was linearized (`NREL 5-MW blade`, ...).
    pub source: String,
    /// The frame of the modes (`rotating` for one blade).
    pub frame: &'static str,
    /// Wake model.
    pub wake: Wake,
    /// Induction layout.
    pub induction: InductionLayout,
    /// The sweep is over rotor speed (`--rotor-speeds`), not wind speed.
    pub over_rotor_speed: bool,
    /// The operating points, in the order given.
    pub points: Vec<SweepPoint>,
    /// The oscillatory exact modes of each point, by frequency (labelled
    /// by hinge energy, shapes over the hinge angles).
    pub modes: Vec<Vec<Mode>>,
    /// The tracks, by frequency at first appearance.
    pub tracks: Vec<Track>,
    /// A tracking step below this MAC flags its track [-].
    pub flag_mac: f64,
    /// With `--identify`: per point and exact mode, its identified partner
    /// (`None`: no partner, which is `poor`).
    pub identified: Option<Vec<Vec<Option<Identified>>>>,
}

/// The identified partner of an exact mode (`--identify`).
#[derive(Debug, Clone, PartialEq)]
pub struct Identified {
    /// Natural frequency [Hz].
    pub frequency_hz: f64,
    /// Damping ratio [-].
    pub damping_ratio: f64,
    /// MAC of the identified and exact shapes over the hinge angles [-].
    pub mac: f64,
    /// The verdict on the identified mode.
    pub verdict: rotorsid_ident::Verdict,
}

/// The exact modes of `blade` at wind speed `u` on its schedule with their
/// identified partners: `analyze`'s pipeline at one point.
fn identified_point(
    blade: &Blade,
    u: f64,
    options: &StudyOptions,
) -> Result<(Vec<Mode>, Vec<Option<Identified>>)> {
    let r = rotorsid_aeroelastic::study::run_operating_point(blade, u, options, |_, _, _| {})?;
    let partners = (0..r.exact_modes.len())
        .map(|e| {
            let (m, mac) = r.identified_for_exact(e)?;
            Some(Identified {
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping_ratio,
                mac,
                verdict: r
                    .quality_for_exact(e)
                    .map_or(rotorsid_ident::Verdict::Poor, |q| q.verdict),
            })
        })
        .collect();
    Ok((r.exact_modes, partners))
}

fn rpm(rad_s: f64) -> f64 {
    rad_s * 30.0 / std::f64::consts::PI
}

/// The operating points of the arguments (checked: finite, positive wind
/// and rotor speeds, finite pitch).
pub fn sweep_points(args: &CampbellArgs, blade: &Blade) -> Result<Vec<SweepPoint>> {
    let positive = |flag: &str, v: &[f64]| -> Result<()> {
        if let Some(x) = v.iter().find(|x| !(**x > 0.0 && x.is_finite())) {
            bail!("{flag} {}: need values > 0", crate::args::number(*x));
        }
        Ok(())
    };
    if args.rotor_speeds.is_empty() {
        positive("--winds", &args.winds)?;
        return args
            .winds
            .iter()
            .map(|&u| {
                let s = blade
                    .schedule
                    .at(&blade.aero, u)
                    .with_context(|| format!("--winds {u}: the schedule of {}", blade.name))?;
                Ok(SweepPoint {
                    wind_speed: u,
                    rotor_speed: s.point.rotor_speed,
                    pitch: s.point.pitch,
                })
            })
            .collect();
    }
    positive("--rotor-speeds", &args.rotor_speeds)?;
    let u = args.wind.context("--rotor-speeds needs --wind U [m/s]")?;
    positive("--wind", &[u])?;
    let pitch = match args.pitch {
        Some(p) if !p.is_finite() => bail!("--pitch {}: must be finite", crate::args::number(p)),
        Some(p) => p.to_radians(),
        None => {
            let s = blade
                .schedule
                .at(&blade.aero, u)
                .with_context(|| format!("--wind {u}: the schedule of {}", blade.name))?;
            s.point.pitch
        }
    };
    Ok(args
        .rotor_speeds
        .iter()
        .map(|&r| SweepPoint {
            wind_speed: u,
            rotor_speed: r * std::f64::consts::PI / 30.0,
            pitch,
        })
        .collect())
}

/// The operating point, the coupling and the study's structure and
/// steady-state knobs (those of `analyze` and `linearize --blade`) of a
/// sweep point.
fn knobs(p: &SweepPoint, args: &CampbellArgs) -> (OperatingPoint, CouplingParams, StudyOptions) {
    let mut coupling = CouplingParams::reference(args.wake);
    coupling.induction = args.induction;
    let op = OperatingPoint::axial(p.wind_speed, p.rotor_speed, p.pitch);
    (op, coupling, StudyOptions::reference(args.wake))
}

/// The oscillatory exact modes of `blade` at one operating point (wake and
/// induction of `args`), by frequency.
pub fn blade_modes(blade: &Blade, p: &SweepPoint, args: &CampbellArgs) -> Result<Vec<Mode>> {
    let (op, coupling, options) = knobs(p, args);
    let model = AeroelasticModel::new(blade, op, coupling, options.structure)?;
    let steady = steady_state(&model, &options.steady)?;
    let lin = linearize(&model, &steady)?;
    Ok(lin
        .modes
        .iter()
        .filter(|m| m.eigenvalue.1 != 0.0)
        .map(exact_as_mode)
        .collect())
}

/// The oscillatory fixed-frame modes of the rotor of `blade` at one
/// operating point, by frequency (labelled "1st flap BW", ...; shapes over
/// the multi-blade coordinates).
pub fn rotor_modes(blade: &Blade, p: &SweepPoint, args: &CampbellArgs) -> Result<Vec<Mode>> {
    let (op, coupling, options) = knobs(p, args);
    let params = rotorsid_rotor::RotorParams {
        coupling,
        structure: options.structure,
        steady: options.steady,
        // no gravity, tilt, shear or yaw: the rotor is isotropic and one
        // azimuth gives the MBC average exactly
        n_azimuths: 1,
    };
    let r = rotorsid_rotor::rotor_modes(blade, op, &params)?;
    Ok(r.modes
        .iter()
        .map(|m| Mode {
            participation: Vec::new(),
            ..exact_as_mode(&rotorsid_aeroelastic::linear::ExactMode {
                label: m.label.clone(),
                eigenvalue: m.eigenvalue,
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping_ratio,
                shape: m.shape.clone(),
                participation: [0.0; 3],
            })
        })
        .collect())
}

/// The sweep's exact modes, computed in parallel on `threads` threads (each
/// point from its inputs alone, collected in order: the same bits for any
/// `threads`), and tracked by MAC.
pub fn compute(args: &CampbellArgs, threads: usize) -> Result<CampbellResult> {
    use rayon::prelude::*;
    if !(args.flag_mac.is_finite() && (0.0..=1.0).contains(&args.flag_mac)) {
        bail!(
            "--flag-mac {}: must be in [0, 1]",
            crate::args::number(args.flag_mac)
        );
    }
    let rotor = args.rotor.is_some();
    let spec = args
        .rotor
        .as_deref()
        .or(args.blade.as_deref())
        .unwrap_or("nm80");
    let unknown = rotorsid_aeroelastic::catalogue::builtin_blade(spec).is_none()
        && !std::path::Path::new(spec).exists();
    if rotor && unknown {
        bail!("--rotor `{spec}`: neither a built-in blade (nm80, nrel5mw) nor a file");
    }
    let blade = crate::args::load_blade_damped(spec, args.structural_damping)?;
    let points = sweep_points(args, &blade)?;
    let modes_at = if rotor { rotor_modes } else { blade_modes };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("rotorsid-campbell-{i}"))
        .build()?;
    let study = match args.identify {
        true => Some(crate::args::study_options(
            args.wake,
            args.induction,
            args.duration,
            1.0,
            crate::args::ExcitationArg::Modes,
        )?),
        false => None,
    };
    let results = pool.install(|| {
        points
            .par_iter()
            .map(|p| {
                match &study {
                    Some(o) => identified_point(&blade, p.wind_speed, o).map(|(m, i)| (m, Some(i))),
                    None => modes_at(&blade, p, args).map(|m| (m, None)),
                }
                .with_context(|| {
                    format!(
                        "{} at {} m/s, {} rpm, pitch {}°",
                        blade.name,
                        crate::args::number(p.wind_speed),
                        crate::args::number(rpm(p.rotor_speed)),
                        crate::args::number(p.pitch.to_degrees())
                    )
                })
            })
            .collect::<Result<Vec<_>>>()
    })?;
    let (modes, identified): (Vec<Vec<Mode>>, Vec<_>) = results.into_iter().unzip();
    let identified = args
        .identify
        .then(|| identified.into_iter().flatten().collect());
    let options = StudyOptions::reference(args.wake);
    let tracks = track_sweep(
        &modes,
        &TrackParams {
            pair: options.pair,
            min_mac: options.min_track_mac,
        },
        args.flag_mac,
    );
    Ok(CampbellResult {
        source: format!("{} {}", blade.name, if rotor { "rotor" } else { "blade" }),
        frame: if rotor { "fixed" } else { "rotating" },
        wake: args.wake,
        induction: args.induction,
        over_rotor_speed: !args.rotor_speeds.is_empty(),
        points,
        modes,
        tracks,
        flag_mac: args.flag_mac,
        identified,
    })
}

/// One row of the table and campbell.csv: a tracked mode at one point.
struct Row<'a> {
    /// Track number, 1-based.
    number: usize,
    track: &'a Track,
    point: &'a SweepPoint,
    /// The MAC of the tracking step into the point.
    step_mac: Option<f64>,
    mode: &'a Mode,
    /// `--identify`: the identified partner (`Some(None)`: none).
    identified: Option<Option<&'a Identified>>,
}

impl CampbellResult {
    /// What was linearized, the frame, the wake and the induction, by name.
    fn names(&self) -> [&str; 4] {
        [
            &self.source,
            self.frame,
            self.wake.name(),
            self.induction.name(),
        ]
    }

    /// The rows of the first `n_tracks` tracks, track by track, in point order.
    fn rows(&self, n_tracks: usize) -> impl Iterator<Item = Row<'_>> {
        self.tracks
            .iter()
            .take(n_tracks)
            .enumerate()
            .flat_map(move |(t, track)| {
                self.points
                    .iter()
                    .enumerate()
                    .filter_map(move |(s, point)| {
                        let i = track.members[s]?;
                        Some(Row {
                            number: t + 1,
                            track,
                            point,
                            step_mac: track.step_mac[s],
                            mode: &self.modes[s][i],
                            identified: self.identified.as_ref().map(|id| id[s][i].as_ref()),
                        })
                    })
            })
    }

    /// The abscissa of point `s` (wind speed [m/s] or rotor speed [rpm]).
    fn x(&self, s: usize) -> f64 {
        let p = &self.points[s];
        if self.over_rotor_speed {
            rpm(p.rotor_speed)
        } else {
            p.wind_speed
        }
    }

    /// The Campbell figure of the first `n_tracks` tracks.
    pub fn figure(&self, n_tracks: usize) -> Campbell {
        let tracks = self
            .tracks
            .iter()
            .take(n_tracks)
            .enumerate()
            .map(|(t, track)| CampbellTrack {
                label: format!("{} {}", t + 1, track.label),
                points: (0..self.points.len())
                    .filter_map(|s| {
                        let m = &self.modes[s][track.members[s]?];
                        Some(CampbellPoint {
                            x: self.x(s),
                            frequency_hz: m.frequency_hz,
                            damping_percent: 100.0 * m.damping_ratio,
                            flagged: track.step_mac[s].is_some_and(|mac| mac < self.flag_mac),
                        })
                    })
                    .collect(),
            })
            .collect();
        Campbell {
            title: format!(
                "Campbell diagram: {}, {} frame, {} wake",
                self.source,
                self.frame,
                self.wake.name()
            ),
            x_label: if self.over_rotor_speed {
                "rotor speed [rpm]".into()
            } else {
                "wind speed [m/s]".into()
            },
            rotor_frequency_hz: (0..self.points.len())
                .map(|s| {
                    (
                        self.x(s),
                        self.points[s].rotor_speed / std::f64::consts::TAU,
                    )
                })
                .collect(),
            harmonics: HARMONICS.to_vec(),
            tracks,
        }
    }
}

/// Write `campbell.csv`: one row per operating point and tracked mode, in
/// track order; the operating point as in analyze's campbell.csv (wind
/// speed [m/s], rotor speed [rpm], pitch [deg]), with `--identify` the
/// identified frequency [Hz] and damping [%] (empty without), the exact
/// frequency [Hz] and damping [%], with `--identify` the MAC of identified
/// and exact and the verdict (analyze's columns; `poor` without a
/// partner), the MAC of the tracking step into the point (empty at a
/// track's first point) and the track's verdict.
pub fn write_csv(path: &std::path::Path, c: &CampbellResult) -> Result<()> {
    write_atomic_with(path, |w| {
        writeln!(
            w,
            "source,frame,wake,induction,wind_speed_m_s,rotor_speed_rpm,pitch_deg,mode,label,\
             f_identified_hz,zeta_identified_percent,f_exact_hz,zeta_exact_percent,mac,verdict,\
             track_mac,track_verdict"
        )?;
        let [source, frame, wake, induction] = c.names();
        for r in c.rows(usize::MAX) {
            let id = r.identified.flatten();
            writeln!(
                w,
                "{source},{frame},{wake},{induction},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                r.point.wind_speed,
                rpm(r.point.rotor_speed),
                r.point.pitch.to_degrees(),
                r.number,
                r.track.label,
                id.map_or(String::new(), |i| i.frequency_hz.to_string()),
                id.map_or(String::new(), |i| (100.0 * i.damping_ratio).to_string()),
                r.mode.frequency_hz,
                100.0 * r.mode.damping_ratio,
                id.map_or(String::new(), |i| i.mac.to_string()),
                r.identified
                    .map_or("", |i| i.map_or("poor", |i| i.verdict.name())),
                r.step_mac.map_or(String::new(), |v| v.to_string()),
                r.track.verdict.name()
            )?;
        }
        Ok(())
    })?;
    Ok(())
}

/// Print the first `n_tracks` tracks: per point f, ζ and the step MAC.
fn print_table(c: &CampbellResult, n_tracks: usize) {
    let [source, frame, wake, induction] = c.names();
    outln!(
        "{source}, {frame} frame, {wake} wake, {induction} induction: {} operating points, {} tracks",
        c.points.len(),
        c.tracks.len()
    );
    outln!(
        "{:>4}  {:<12} {:>6} {:>8} {:>7}  {:>9} {:>8}  {:>6}  verdict",
        "mode",
        "label",
        "U[m/s]",
        "Ω[rpm]",
        "θ[deg]",
        "f[Hz]",
        "ζ[%]",
        "MAC"
    );
    for r in c.rows(n_tracks) {
        outln!(
            "{:>4}  {:<12} {:>6.1} {:>8.3} {:>7.2}  {:>9.4} {:>8.3}  {:>6}  {}",
            r.number,
            r.track.label,
            r.point.wind_speed,
            rpm(r.point.rotor_speed),
            r.point.pitch.to_degrees(),
            r.mode.frequency_hz,
            100.0 * r.mode.damping_ratio,
            r.step_mac.map_or("-".into(), |v| format!("{v:.4}")),
            r.track.verdict.name()
        );
    }
}

/// Run `rotorsid campbell`.
pub fn run(args: CampbellArgs) -> Result<()> {
    let threads = match args.threads {
        Some(t) => crate::args::check_threads(t)?,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let inputs = args
        .blade
        .iter()
        .chain(&args.rotor)
        .map(std::path::Path::new);
    crate::args::refuse_output_that_is_an_input("--out", &args.out, inputs)?;
    let staging = Staging::new(&args.out)?;
    let c = compute(&args, threads)?;
    write_csv(&staging.tmp.join("campbell.csv"), &c)?;
    if !args.no_plots {
        c.figure(args.modes)
            .figure()
            .write(&Theme::REPORT, &staging.tmp.join("campbell"))?;
    }
    staging.commit()?;
    if !args.quiet {
        print_table(&c, args.modes);
        eprintln!("results in {}", args.out.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        args: CampbellArgs,
    }

    fn args(extra: &[&str]) -> CampbellArgs {
        let mut v = vec!["campbell", "--quiet"];
        v.extend_from_slice(extra);
        Cli::parse_from(v).args
    }

    /// campbell.csv is the same bytes for 1 and 2 threads; every point's
    /// modes are those of `linearize --blade` at the same rotor speed and
    /// pitch, to the bit.
    #[test]
    fn campbell_is_bit_identical_for_any_thread_count_and_equals_linearize() {
        let dir = tempfile::tempdir().unwrap();
        let (d1, d2) = (dir.path().join("t1"), dir.path().join("t2"));
        let common = [
            "--rotor-speeds",
            "6,9,12",
            "--wind",
            "8",
            "--blade",
            "nrel5mw",
        ];
        let mut a1 = args(&common);
        a1.threads = Some(1);
        a1.out = d1.clone();
        a1.no_plots = true;
        run(a1).unwrap();
        let mut a2 = args(&common);
        a2.threads = Some(2);
        a2.out = d2.clone();
        run(a2).unwrap();
        let c1 = std::fs::read(d1.join("campbell.csv")).unwrap();
        assert_eq!(c1, std::fs::read(d2.join("campbell.csv")).unwrap());
        assert!(d2.join("campbell.png").exists() && d2.join("campbell.svg").exists());
        let c = compute(&args(&common), 2).unwrap();
        for (s, rpm) in [6.0, 9.0, 12.0].into_iter().enumerate() {
            let mut lin = crate::cmd_blade::BladeLinArgs::none();
            lin.common.blade = Some("nrel5mw".into());
            lin.common.wind = Some(8.0);
            lin.rotor_speed = Some(rpm);
            let x = crate::cmd_blade::exact(&lin).unwrap();
            let exact: Vec<_> = x
                .lin
                .modes
                .iter()
                .filter(|m| m.eigenvalue.1 != 0.0)
                .collect();
            assert_eq!(exact.len(), c.modes[s].len());
            for (e, m) in exact.iter().zip(&c.modes[s]) {
                assert_eq!(e.frequency_hz.to_bits(), m.frequency_hz.to_bits());
                assert_eq!(e.damping_ratio.to_bits(), m.damping_ratio.to_bits());
            }
        }
        // the 1st flap is one track over the sweep, its label the first point's
        let t = &c.tracks[0];
        assert_eq!(t.label, "1st flap");
        assert!(t.members.iter().all(Option::is_some));
    }

    #[test]
    fn bad_arguments_are_located_one_line_errors() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("o");
        let o = out.to_str().unwrap();
        for (extra, says) in [
            (vec!["--winds", "8,-1"], "--winds -1: need values > 0"),
            (
                vec!["--rotor-speeds", "0", "--wind", "8"],
                "--rotor-speeds 0",
            ),
            (vec!["--winds", "8", "--flag-mac", "2"], "--flag-mac 2"),
            (vec!["--winds", "8", "--blade", "nope"], "--blade `nope`"),
            (vec!["--winds", "8", "--rotor", "nope"], "--rotor `nope`"),
            (
                vec!["--winds", "8", "--rotor", "nm80", "--wake", "quasi-steady"],
                "nm80 at 8 m/s",
            ),
        ] {
            let mut v = extra.clone();
            v.extend_from_slice(&["--out", o]);
            let e = format!("{:#}", run(args(&v)).unwrap_err());
            assert!(e.contains(says) && !e.contains('\n'), "{e}");
            assert!(!out.exists(), "nothing written on {extra:?}");
        }
    }

    /// The NREL 5-MW rotor over rotor speed at 8 m/s: the same bytes for 1
    /// and 2 threads; the tracks found by MAC agree with the rotor's own
    /// labels (family and whirl, from hinge energy and the MBC coordinates)
    /// at every point, through the crossing of the 1st flap FW (f_flap + Ω)
    /// and the 1st edge BW (f_edge − Ω); each cyclic pair's damped
    /// frequencies differ by 2Ω, the isotropic rotor's identity.
    #[test]
    fn the_rotors_tracks_keep_their_whirl_labels_across_rotor_speed() {
        let dir = tempfile::tempdir().unwrap();
        let common = [
            "--rotor",
            "nrel5mw",
            "--rotor-speeds",
            "4,8,12,16",
            "--wind",
            "8",
        ];
        let mut bytes = Vec::new();
        for t in [1, 2] {
            let mut a = args(&common);
            a.threads = Some(t);
            a.out = dir.path().join(format!("t{t}"));
            a.no_plots = t == 1;
            run(a).unwrap();
            bytes.push(std::fs::read(dir.path().join(format!("t{t}/campbell.csv"))).unwrap());
        }
        assert_eq!(bytes[0], bytes[1]);
        let c = compute(&args(&common), 2).unwrap();
        assert_eq!(c.frame, "fixed");
        for t in c.tracks.iter().take(9) {
            for (s, m) in t.members.iter().enumerate() {
                let m = &c.modes[s][m.expect("a member at every rotor speed")];
                assert_eq!(m.label, t.label, "at {} rpm", rpm(c.points[s].rotor_speed));
            }
        }
        let track = |label: &str| c.tracks.iter().find(|t| t.label == label).unwrap();
        let (bw, fw) = (track("1st edge BW"), track("1st edge FW"));
        for (s, p) in c.points.iter().enumerate() {
            let f = |t: &Track| c.modes[s][t.members[s].unwrap()].damped_frequency_hz;
            let two_omega = 2.0 * p.rotor_speed / std::f64::consts::TAU;
            assert!(
                (f(fw) - f(bw) - two_omega).abs() < 1e-6,
                "{} rpm",
                rpm(p.rotor_speed)
            );
        }
        // the crossing: below it the flap FW is under the edge BW, above it over
        let f = |label: &str, s: usize| c.modes[s][track(label).members[s].unwrap()].frequency_hz;
        assert!(f("1st flap FW", 0) < f("1st edge BW", 0));
        assert!(f("1st flap FW", 3) > f("1st edge BW", 3));
    }

    /// `--identify` runs `analyze`'s pipeline at each point: the identified
    /// frequency and damping of every exact mode are analyze's to the bit
    /// (2 s decays, frozen wake, 13 m/s), and the lightly damped 1st lag is
    /// identified within 0.5 % of its exact frequency.
    #[test]
    fn identify_gives_analyzes_identified_modes() {
        let winds = ["--winds", "13", "--wake", "frozen"];
        let mut v = winds.to_vec();
        v.extend(["--identify", "--duration", "2"]);
        let c = compute(&args(&v), 2).unwrap();
        let mut a = vec!["analyze", "--quiet", "--duration", "2"];
        a.extend(winds);
        #[derive(Parser)]
        struct A {
            #[command(flatten)]
            args: crate::cmd_analyze::AnalyzeArgs,
        }
        let (_, summary) = crate::cmd_analyze::compute(&A::parse_from(a).args).unwrap();
        let identified = c.identified.as_ref().unwrap();
        let mut compared = 0;
        for (s, p) in summary.operating_points.iter().enumerate() {
            for m in &p.modes {
                let e = c.modes[s]
                    .iter()
                    .position(|x| x.frequency_hz.to_bits() == m.exact.frequency_hz.to_bits())
                    .unwrap();
                let ours = identified[s][e].as_ref();
                assert_eq!(
                    ours.map(|i| i.frequency_hz),
                    m.identified.map(|i| i.frequency_hz)
                );
                assert_eq!(
                    ours.map(|i| i.damping_ratio),
                    m.identified.map(|i| i.damping_ratio)
                );
                compared += 1;
            }
            let lag = c.modes[s]
                .iter()
                .position(|x| x.label == "1st lag")
                .unwrap();
            let id = identified[s][lag].as_ref().unwrap();
            let rel = (id.frequency_hz - c.modes[s][lag].frequency_hz).abs() / id.frequency_hz;
            assert!(rel < 5e-3, "{rel}");
        }
        assert!(compared >= 5);
    }
}
