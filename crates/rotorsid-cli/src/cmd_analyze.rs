//! `rotorsid analyze`: the reference study end to end — for each wind speed
//! (in parallel) steady state, free decay, identification, exact
//! linearization and pairing; modes tracked across wind speeds; a table,
//! `summary.json`, `campbell.csv`, the records and the figures.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{Context, Result, bail};
use clap::Args;
use rotorsid_aero::{InductionLayout, Wake};
use rotorsid_aeroelastic::study::{Progress, Stage, Study, mode_deflection, run_study};
use rotorsid_plot::{Chart, Legend, Series, Style, Theme};

use crate::analyze_flaplag::draw_flaplag;
use crate::args::{ExcitationArg, induction_parser, load_blade, study_options, wake_parser};
use crate::json::write_json;
use crate::staging::Staging;

/// Arguments of `rotorsid analyze`.
#[derive(Debug, Clone, Args)]
pub struct AnalyzeArgs {
    /// A blade: `nm80`, `nrel5mw` or a blade TOML file.
    #[arg(long, default_value = "nm80")]
    pub blade: String,
    /// Wind speeds [m/s], comma separated.
    #[arg(long, value_delimiter = ',', default_value = "7,10,13,16,19")]
    pub winds: Vec<f64>,
    /// Wake model (frozen: a fixed; dynamic: Pitt–Peters inflow state,
    /// identified with a). The default is the reference study's `dynamic`;
    /// `simulate` and `linearize --blade` default to `frozen`, the structure
    /// alone.
    #[arg(long, value_parser = wake_parser(), default_value = "dynamic")]
    pub wake: Wake,
    /// Induction layout.
    #[arg(long, value_parser = induction_parser(), default_value = "uniform")]
    pub induction: InductionLayout,
    /// Free-decay duration [s].
    #[arg(long, default_value_t = 40.0)]
    pub duration: f64,
    /// Scale on the reference perturbation.
    #[arg(long, default_value_t = 1.0)]
    pub amplitude_scale: f64,
    /// Output directory.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Worker threads (default: the available cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Number of modes in the table and figures (all tracked modes go to summary.json).
    #[arg(long, default_value_t = 5)]
    pub modes: usize,
    /// Print summary.json to stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// No progress output.
    #[arg(long)]
    pub quiet: bool,
    /// Do not write the decay records as CSV (they are large: ~30 MB per wind speed at 40 s).
    #[arg(long)]
    pub no_records: bool,
    /// Do not draw the figures.
    #[arg(long)]
    pub no_plots: bool,
    /// Also draw the reference study's periodic flap–lag rotor (Figs. 14–15
    /// and flaplag.json) with a blade other than `nm80`, whose study it
    /// belongs to (with `nm80` it is always drawn).
    #[arg(long)]
    pub flaplag: bool,
    /// Excitation design: `modes` (one record along each of the first five
    /// exact modes, fitted together) or `reference` (the reference study's
    /// single record).
    #[arg(long, value_enum, default_value = "modes")]
    pub excitation: ExcitationArg,
    /// Exit non-zero when a mode of interest (the first `--modes` tracks at
    /// any wind speed) is not `good`.
    #[arg(long)]
    pub strict: bool,
}

pub use crate::summary::{
    FreqDamp, ModeSummary, PointSummary, Summary, point_summary, print_table, summarize,
    write_campbell,
};

/// Progress reporting: indicatif bars on a terminal, plain lines otherwise.
struct Reporter {
    bars: Option<(indicatif::MultiProgress, Vec<indicatif::ProgressBar>)>,
    last: Mutex<Vec<Option<Stage>>>,
    winds: Vec<f64>,
    quiet: bool,
}

impl Reporter {
    fn new(winds: &[f64], quiet: bool) -> Self {
        let bars = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let mp = indicatif::MultiProgress::new();
            let style =
                indicatif::ProgressStyle::with_template("{prefix:>9} {bar:30} {percent:>3}% {msg}")
                    .expect("progress template");
            let bars = winds
                .iter()
                .map(|w| {
                    let b = mp.add(indicatif::ProgressBar::new(1));
                    b.set_style(style.clone());
                    b.set_prefix(format!("{w} m/s"));
                    b.set_message("waiting");
                    b
                })
                .collect();
            (mp, bars)
        });
        Self {
            bars,
            last: Mutex::new(vec![None; winds.len()]),
            winds: winds.to_vec(),
            quiet,
        }
    }

    fn report(&self, p: Progress) {
        if self.quiet {
            return;
        }
        let name = match p.stage {
            Stage::Steady => "steady state",
            Stage::Simulation => "simulation",
            Stage::Identification => "identification",
            Stage::Linearization => "linearization",
            Stage::Done => "done",
        };
        let changed = {
            let mut last = self.last.lock().expect("progress lock");
            let c = last[p.point] != Some(p.stage);
            last[p.point] = Some(p.stage);
            c
        };
        match &self.bars {
            Some((_, bars)) => {
                let b = &bars[p.point];
                if changed {
                    b.set_message(name);
                    b.set_length(p.total as u64);
                }
                b.set_position(p.done as u64);
                if p.stage == Stage::Done {
                    b.finish_with_message("done");
                }
            }
            None => {
                if changed {
                    eprintln!("{} m/s: {name}", self.winds[p.point]);
                }
            }
        }
    }
}

fn decimated(t: &[f64], y: &[f64], every: usize) -> Vec<(f64, f64)> {
    t.iter()
        .zip(y)
        .step_by(every.max(1))
        .map(|(&a, &b)| (a, b))
        .collect()
}

/// Draw the figures of a study into `out`.
pub fn draw_figures(study: &Study, out: &Path, n_modes: usize) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    let tracks: Vec<_> = study.tracks.iter().take(n_modes).collect();
    // Figs. 8 and 9: frequency and damping against wind speed
    for (stem, title, y_label, value) in [
        (
            "fig8_frequencies",
            "Natural frequencies against wind speed",
            "frequency [Hz]",
            (|m: &rotorsid_ident::Mode| m.frequency_hz) as fn(&rotorsid_ident::Mode) -> f64,
        ),
        (
            "fig9_damping",
            "Damping ratios against wind speed",
            "damping ratio ζ [%]",
            |m: &rotorsid_ident::Mode| 100.0 * m.damping_ratio,
        ),
    ] {
        let mut series = Vec::new();
        for (c, t) in tracks.iter().enumerate() {
            let mut id = Vec::new();
            let mut flagged = Vec::new();
            let mut ex = Vec::new();
            for (s, p) in study.points.iter().enumerate() {
                if let Some(e) = t.exact[s] {
                    ex.push((p.wind_speed, value(&p.exact_modes[e])));
                    if let Some((m, _)) = p.identified_for_exact(e) {
                        let good = p
                            .quality_for_exact(e)
                            .is_some_and(|q| q.verdict == rotorsid_ident::Verdict::Good);
                        if good { &mut id } else { &mut flagged }.push((p.wind_speed, value(m)));
                    }
                }
            }
            series.push(Series {
                name: format!("{} {} identified", t.number, t.label),
                points: id,
                style: Style::Markers,
                color: c,
            });
            if !flagged.is_empty() {
                series.push(Series {
                    name: format!("{} {} identified, not good", t.number, t.label),
                    points: flagged,
                    style: Style::HollowMarkers,
                    color: c,
                });
            }
            series.push(Series {
                name: format!("{} {} exact", t.number, t.label),
                points: ex,
                style: Style::Dashed,
                color: c,
            });
        }
        let chart = Chart {
            title: title.into(),
            x_label: "wind speed [m/s]".into(),
            y_label: y_label.into(),
            log_y: false,
            legend: Legend::MiddleRight,
            series,
        };
        written.extend(chart.write(&Theme::REPORT, &out.join(stem))?);
    }
    // Fig. 3: singular values of the data matrix
    let series = study
        .points
        .iter()
        .enumerate()
        .map(|(c, p)| Series {
            name: format!("{} m/s (cond {:.2e})", p.wind_speed, p.condition_number),
            points: p
                .singular_values
                .iter()
                .enumerate()
                .map(|(i, &s)| ((i + 1) as f64, s))
                .collect(),
            style: Style::LineMarkers,
            color: c,
        })
        .collect();
    let chart = Chart {
        title: "Singular values of the data matrix".into(),
        x_label: "index [-]".into(),
        y_label: "singular value [-]".into(),
        log_y: true,
        legend: Legend::MiddleRight,
        series,
    };
    written.extend(chart.write(&Theme::REPORT, &out.join("fig3_singular_values"))?);
    for p in &study.points {
        let u = p.wind_speed;
        let rec = &p.records[0];
        let ns = p.states.len();
        let nk = rec.n_samples();
        let x0: Vec<f64> = p
            .states
            .iter()
            .map(|s| rec.channel(s).map(|c| c[0]))
            .collect::<Result<_, _>>()?;
        let mut sim = vec![0.0; nk * ns];
        rotorsid_ident::simulate(p.identified.a_d.as_ref(), &x0, &mut sim);
        let t: Vec<f64> = (0..nk).map(|k| rec.time(k)).collect();
        let col = |i: usize| -> Vec<f64> { (0..nk).map(|k| sim[k * ns + i]).collect() };
        // Fig. 4: the first three hinges, original against identified, one
        // panel each (their amplitudes differ by an order of magnitude), the
        // first 10 s
        let k_end = nk.min((10.0 / rec.dt()).round() as usize + 1);
        let every = (k_end / 4000).max(1);
        for i in 0..3.min(p.model.n_dof()) {
            let name = &p.states[i];
            let orig: Vec<f64> = rec.channel(name)?.iter().map(|v| v.to_degrees()).collect();
            let idv: Vec<f64> = col(i).iter().map(|v| v.to_degrees()).collect();
            let vaf = p.vaf_percent[i].1;
            let hinge = p.model.layout.dof_name(i);
            let chart = Chart {
                title: format!("{name} ({hinge} hinge) at {u} m/s: VAF {vaf:.2} %"),
                x_label: "time [s]".into(),
                y_label: "hinge angle − steady [deg]".into(),
                log_y: false,
                legend: Legend::MiddleRight,
                series: vec![
                    Series {
                        name: "original (simulation)".into(),
                        points: decimated(&t[..k_end], &orig[..k_end], every),
                        style: Style::Line,
                        color: 0,
                    },
                    Series {
                        name: "identified model".into(),
                        points: decimated(&t[..k_end], &idv[..k_end], every),
                        style: Style::Dashed,
                        color: 1,
                    },
                ],
            };
            written.extend(chart.write(
                &Theme::REPORT,
                &out.join(format!("fig4_response_{name}_{u}ms")),
            )?);
        }
        // Fig. 5: the induction factor (when identified)
        if let Some(ia) = p.states.iter().position(|s| s == "a") {
            let orig: Vec<f64> = rec.channel("a")?.to_vec();
            let vaf = p.vaf_percent[ia].1;
            let chart = Chart {
                title: format!("Axial induction factor at {u} m/s"),
                x_label: "time [s]".into(),
                y_label: "a − steady a [-]".into(),
                log_y: false,
                legend: Legend::MiddleRight,
                series: vec![
                    Series {
                        name: "original".into(),
                        points: decimated(&t, &orig, every),
                        style: Style::Line,
                        color: 0,
                    },
                    Series {
                        name: format!("identified (VAF {vaf:.1} %)"),
                        points: decimated(&t, &col(ia), every),
                        style: Style::Dashed,
                        color: 1,
                    },
                ],
            };
            written
                .extend(chart.write(&Theme::REPORT, &out.join(format!("fig5_induction_{u}ms")))?);
        }
    }
    // Figs. 6–7: first flap and first lag mode shapes at the first wind speed
    if let Some(p) = study.points.first() {
        let n = p.model.n_dof();
        for (fig, want) in [
            ("fig6_first_flap", "1st flap"),
            ("fig7_first_lag", "1st lag"),
        ] {
            let Some(e) = p.exact_labels.iter().position(|l| l == want) else {
                continue;
            };
            let ex = mode_deflection(&p.model, &p.steady, &p.exact_modes[e].shape);
            let mut series = vec![
                Series {
                    name: format!("exact flapwise (coupling {:.1} %)", ex.coupling_percent),
                    points: ex
                        .radius
                        .iter()
                        .copied()
                        .zip(ex.flap.iter().copied())
                        .collect(),
                    style: Style::Dashed,
                    color: 0,
                },
                Series {
                    name: "exact lagwise".into(),
                    points: ex
                        .radius
                        .iter()
                        .copied()
                        .zip(ex.lag.iter().copied())
                        .collect(),
                    style: Style::Dashed,
                    color: 1,
                },
            ];
            if let Some((m, mac)) = p.identified_for_exact(e) {
                let id = mode_deflection(&p.model, &p.steady, &m.shape[..n]);
                series.push(Series {
                    name: format!(
                        "identified flapwise (coupling {:.1} %, MAC {mac:.3})",
                        id.coupling_percent
                    ),
                    points: id
                        .radius
                        .iter()
                        .copied()
                        .zip(id.flap.iter().copied())
                        .collect(),
                    style: Style::LineMarkers,
                    color: 0,
                });
                series.push(Series {
                    name: "identified lagwise".into(),
                    points: id
                        .radius
                        .iter()
                        .copied()
                        .zip(id.lag.iter().copied())
                        .collect(),
                    style: Style::LineMarkers,
                    color: 1,
                });
            }
            let chart = Chart {
                title: format!(
                    "{want} mode at {} m/s ({:.3} Hz), tip deflection 1 m",
                    p.wind_speed, p.exact_modes[e].frequency_hz
                ),
                x_label: "radius [m]".into(),
                y_label: "deflection [m]".into(),
                log_y: false,
                legend: Legend::MiddleRight,
                series,
            };
            written.extend(chart.write(&Theme::REPORT, &out.join(fig))?);
        }
    }
    Ok(written)
}

/// Whether this run draws the flap–lag rotor: the NM80 reference study's
/// figures, so with `--blade nm80` or when asked (`--flaplag`).
fn draws_flaplag(args: &AnalyzeArgs) -> bool {
    args.blade == "nm80" || args.flaplag
}

/// The study and its summary (no files; progress and timings on standard
/// error unless `--quiet`): what `run` writes and prints.
pub fn compute(args: &AnalyzeArgs) -> Result<(Study, Summary)> {
    check_winds(args)?;
    let blade = load_blade(&args.blade)?;
    let options = study_options(
        args.wake,
        args.induction,
        args.duration,
        args.amplitude_scale,
        args.excitation,
    )?;
    let threads = match args.threads {
        Some(t) => crate::args::check_threads(t)?,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let reporter = Reporter::new(&args.winds, args.quiet);
    let study = run_study(&blade, &args.winds, &options, threads, &|p| {
        reporter.report(p)
    })?;
    if let Some((mp, _)) = &reporter.bars {
        let _ = mp.clear();
    }
    if !args.quiet {
        let sum = |f: fn(&rotorsid_aeroelastic::study::Timing) -> f64| -> f64 {
            study.points.iter().map(|p| f(&p.timing)).sum()
        };
        eprintln!(
            "time (summed over wind speeds): steady {:.2} s, simulation {:.2} s, \
             identification {:.2} s, linearization {:.2} s",
            sum(|t| t.steady_s),
            sum(|t| t.simulation_s),
            sum(|t| t.identification_s),
            sum(|t| t.linearization_s)
        );
    }
    let summary = summarize(&study, &blade.name, args.wake, args.induction, &options);
    Ok((study, summary))
}

/// Run `rotorsid analyze`.
pub fn run(args: AnalyzeArgs) -> Result<()> {
    check_winds(&args)?;
    // checked before the computation: an --out that cannot be one is refused now
    let staging = Staging::new(&args.out)?;
    let out = staging.tmp.clone();
    let (study, summary) = compute(&args)?;
    write_json(&out.join("summary.json"), &summary)?;
    write_campbell(&out.join("campbell.csv"), &[&summary])?;
    if !args.no_records {
        let dir = out.join("records");
        std::fs::create_dir_all(&dir).with_context(|| dir.display().to_string())?;
        for p in &study.points {
            for (k, rec) in p.records.iter().enumerate() {
                // one record: decay_<U>ms.csv; several: decay_<U>ms_<k>.csv
                let path = if p.records.len() == 1 {
                    dir.join(format!("decay_{}ms.csv", p.wind_speed))
                } else {
                    dir.join(format!("decay_{}ms_{}.csv", p.wind_speed, k + 1))
                };
                rotorsid_capture::write_csv(rec, &path)
                    .with_context(|| path.display().to_string())?;
            }
        }
    }
    if !args.no_plots {
        draw_figures(&study, &out, args.modes)?;
        if draws_flaplag(&args) {
            draw_flaplag(&out)?;
        }
    }
    staging.commit()?;
    if args.json {
        outln!("{}", crate::json::to_text(&summary)?);
    } else {
        print_table(&summary, args.modes);
        if !args.quiet {
            eprintln!("results in {}", args.out.display());
        }
    }
    if args.strict {
        refuse_not_good(&summary, args.modes)?;
    }
    Ok(())
}

/// `--winds`: at least one, each > 0.
fn check_winds(args: &AnalyzeArgs) -> Result<()> {
    if args.winds.is_empty() || args.winds.iter().any(|w| !(*w > 0.0 && w.is_finite())) {
        bail!("--winds {:?}: need wind speeds > 0", args.winds);
    }
    Ok(())
}

/// `--strict`: an error listing the modes of interest that are not `good`.
pub fn refuse_not_good(summary: &Summary, n_modes: usize) -> Result<()> {
    let bad = not_good(summary, n_modes);
    if !bad.is_empty() {
        bail!(
            "--strict: {} mode(s) of interest not good: {}",
            bad.len(),
            bad.join("; ")
        );
    }
    Ok(())
}

/// The modes of interest (the first `n_modes` tracks) that are not `good`,
/// as `<label> at <U> m/s: <verdict> (<reasons>)`.
pub fn not_good(summary: &Summary, n_modes: usize) -> Vec<String> {
    let mut out = Vec::new();
    for p in &summary.operating_points {
        for m in p.modes.iter().filter(|m| m.track <= n_modes) {
            let v = m.verdict();
            if v != rotorsid_ident::Verdict::Good {
                let why = m
                    .quality
                    .as_ref()
                    .map_or_else(|| "no identified partner".into(), |q| q.reasons.join(", "));
                out.push(format!(
                    "{} at {} m/s: {} ({why})",
                    m.label,
                    p.wind_speed_m_s,
                    v.name()
                ));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        args: AnalyzeArgs,
    }

    fn args(extra: &[&str]) -> AnalyzeArgs {
        let mut v = vec!["analyze", "--winds", "7,13", "--quiet"];
        v.extend_from_slice(extra);
        if !extra.iter().any(|a| a.starts_with("--duration")) {
            v.extend_from_slice(&["--duration", "2"]);
        }
        Cli::parse_from(v).args
    }

    /// summary.json is bit-identical for 1 and 2 threads (2 winds, 2 s
    /// dynamic-wake decays); the figures and Campbell table are written.
    #[test]
    fn summary_is_bit_identical_for_one_and_two_threads() {
        let dir = tempfile::tempdir().unwrap();
        let d1 = dir.path().join("t1");
        let d2 = dir.path().join("t2");
        let s1 = d1.to_str().unwrap();
        let s2 = d2.to_str().unwrap();
        run(args(&["--threads", "1", "--out", s1, "--no-records"])).unwrap();
        run(args(&["--threads", "2", "--out", s2, "--no-plots"])).unwrap();
        let a = std::fs::read(d1.join("summary.json")).unwrap();
        let b = std::fs::read(d2.join("summary.json")).unwrap();
        assert_eq!(a, b);
        let s: Summary = serde_json::from_slice(&a).unwrap();
        assert_eq!(s.operating_points.len(), 2);
        assert_eq!(s.operating_points[0].modes[0].label, "1st flap");
        assert!(s.operating_points[0].vaf_percent.contains_key("a"));
        // what was simulated: five mode records of the 2 s asked (to a sample)
        for p in &s.operating_points {
            let t = &p.record_durations_s;
            assert!(
                t.len() == 5 && t.iter().all(|t| (t - 2.0).abs() <= 1e-3),
                "{t:?}"
            );
        }
        for f in [
            "fig8_frequencies.png",
            "fig9_damping.svg",
            "fig3_singular_values.png",
            "fig6_first_flap.png",
            "campbell.csv",
        ] {
            assert!(d1.join(f).exists(), "{f}");
        }
        assert!(d2.join("records/decay_7ms_1.csv").exists());
    }

    #[test]
    fn the_flaplag_figures_are_the_nm80_studys_unless_asked() {
        assert!(draws_flaplag(&args(&[])));
        assert!(!draws_flaplag(&args(&["--blade", "nrel5mw"])));
        assert!(draws_flaplag(&args(&["--blade", "nrel5mw", "--flaplag"])));
    }

    #[test]
    fn bad_arguments_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().to_str().unwrap();
        assert!(run(args(&["--threads", "0", "--out", out])).is_err());
        assert!(run(args(&["--blade", "no-such-blade", "--out", out])).is_err());
        assert!(run(args(&["--duration=-1", "--out", out])).is_err());
    }
}
