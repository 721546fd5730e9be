//! `rotorsid analyze`: the reference study end to end — for each wind speed
//! (in parallel) steady state, free decay, identification, exact
//! linearization and pairing; modes tracked across wind speeds; a table,
//! `summary.json`, `campbell.csv`, the records and the figures.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;

use anyhow::{Context, Result, bail};
use clap::Args;
use rotorsid_aero::{InductionLayout, Wake};
use rotorsid_aeroelastic::study::{Progress, Stage, Study, run_study};

use crate::analyze_flaplag::draw_flaplag;
use crate::args::{
    AeroChoices, ExcitationArg, RecordsArg, induction_parser, load_blade_damped, study_options,
    wake_parser,
};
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
    /// Section aerodynamics.
    #[command(flatten)]
    pub choices: AeroChoices,
    /// Structural damping of the blade: `on` (the blade's own), `off`, or a
    /// ratio of critical on every non-rotating mode (as `simulate --blade`).
    #[arg(long, value_parser = crate::args::parse_structural_damping, default_value = "on")]
    pub structural_damping: crate::args::StructuralDamping,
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
    /// Do not write the decay records.
    #[arg(long)]
    pub no_records: bool,
    /// Also record the hub-frame x, y, z [m] of every hinge point and the
    /// tip (three channels per point, about 1.7 times the Parquet records'
    /// size; a function of q, for output-only identification from positions).
    #[arg(long)]
    pub hinge_points: bool,
    /// File format of the decay records: `parquet` (lossless, about 4 times
    /// smaller than CSV and faster to write) or `csv`.
    #[arg(long, value_enum, default_value = "parquet")]
    pub records: RecordsArg,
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

/// Whether this run draws the flap–lag rotor: the NM80 reference study's
/// figures, so with `--blade nm80` or when asked (`--flaplag`).
fn draws_flaplag(args: &AnalyzeArgs) -> bool {
    args.blade == "nm80" || args.flaplag
}

/// The study and its summary (no files; progress and timings on standard
/// error unless `--quiet`): what `run` writes and prints.
pub fn compute(args: &AnalyzeArgs) -> Result<(Study, Summary)> {
    check_winds(args)?;
    let blade = load_blade_damped(&args.blade, args.structural_damping)?;
    let mut options = study_options(
        args.wake,
        args.induction,
        args.duration,
        args.amplitude_scale,
        args.excitation,
    )?;
    options.unsteady = args.choices.unsteady_params();
    options.feedback = args.choices.induction_feedback;
    options.decay.hinge_points = args.hinge_points;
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
        let ext = args.records.extension();
        let mut jobs = Vec::new();
        for p in &study.points {
            for (k, rec) in p.records.iter().enumerate() {
                // one record: decay_<U>ms.<ext>; several: decay_<U>ms_<k>.<ext>
                let name = match p.records.len() {
                    1 => format!("decay_{}ms.{ext}", p.wind_speed),
                    _ => format!("decay_{}ms_{}.{ext}", p.wind_speed, k + 1),
                };
                jobs.push((dir.join(name), rec));
            }
        }
        let threads = args
            .threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        rotorsid_capture::write_records(&jobs, threads)?;
    }
    if !args.no_plots {
        crate::cmd_analyze_figures::draw_figures(&study, &out, args.modes)?;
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
        // the default record format is Parquet, read back by capture's one reader
        let rec = d2.join("records/decay_7ms_1.parquet");
        assert!(d2.join("records/decay_7ms_1.json").exists());
        let back = rotorsid_capture::read_record(&rec).unwrap();
        assert_eq!(back.channel_names()[0], "q1");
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
