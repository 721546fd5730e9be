//! `rotorsid sweep CASES.toml --shard K/N --out DIR` and `rotorsid merge
//! DIR... --out DIR`: a case list run as deterministic shards (one result
//! file per case, e.g. one SLURM array task per shard), then merged into one
//! `summary.json` and `campbell.csv`.
//!
//! A case is one operating point; its modes are labelled and numbered by its
//! own exact linearization (frequency order), since tracking across wind
//! speeds needs the shapes, which the result files do not carry.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use rotorsid_aeroelastic::study::run_operating_point;

use crate::args::{ExcitationArg, load_blade, parse_induction, parse_wake, study_options};
use crate::cmd_analyze::{PointSummary, Summary, point_summary};
use crate::sweep::{CaseResult, Shard, merge, parse_cases, run_shard};

/// Arguments of `rotorsid sweep`.
#[derive(Debug, Clone, Args)]
pub struct SweepArgs {
    /// The case list (TOML, `[[study]]` tables).
    pub cases: PathBuf,
    /// Which shard to run: `K/N` (1-based K).
    #[arg(long, default_value = "1/1")]
    pub shard: String,
    /// Output directory (one `case-NNNNNN.json` per case).
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads for this shard's cases (results do not depend on it).
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// No per-case lines.
    #[arg(long)]
    pub quiet: bool,
}

/// Arguments of `rotorsid merge`.
#[derive(Debug, Clone, Args)]
pub struct MergeArgs {
    /// Shard output directories.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output directory for summary.json and campbell.csv.
    #[arg(long)]
    pub out: PathBuf,
}

/// Run one case.
fn run_case(case: &crate::sweep::Case) -> Result<PointSummary> {
    let blade = load_blade(&case.blade)?;
    let o = study_options(
        parse_wake(&case.wake)?,
        parse_induction(&case.induction)?,
        case.duration_s,
        case.amplitude_scale,
        ExcitationArg::Modes,
    )?;
    let p = run_operating_point(&blade, case.wind_speed_m_s, &o, |_, _, _| {})?;
    let tracks: Vec<(usize, String, usize)> = p
        .exact_labels
        .iter()
        .enumerate()
        .map(|(i, l)| (i + 1, l.clone(), i))
        .collect();
    Ok(point_summary(&p, &tracks))
}

/// Run `rotorsid sweep`.
pub fn run_sweep(args: &SweepArgs) -> Result<()> {
    let text =
        std::fs::read_to_string(&args.cases).with_context(|| args.cases.display().to_string())?;
    let cases = parse_cases(&text, &args.cases.display().to_string())?;
    let shard: Shard = args.shard.parse()?;
    crate::args::check_threads(args.threads)?;
    // refused before the computation, not after it
    if args.out.exists() && !args.out.is_dir() {
        bail!(
            "--out {}: exists and is not a directory",
            args.out.display()
        );
    }
    std::fs::create_dir_all(&args.out).with_context(|| format!("--out {}", args.out.display()))?;
    // Run this shard's cases on a pool, then write them in case order.
    let mine = crate::sweep::shard_cases(&cases, shard);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build()?;
    let results: Vec<(usize, Result<PointSummary>)> = pool.install(|| {
        use rayon::prelude::*;
        mine.par_iter()
            .map(|c| {
                if !args.quiet {
                    eprintln!(
                        "case {}: {} {} m/s {} wake, {} induction, scale {}",
                        c.index, c.blade, c.wind_speed_m_s, c.wake, c.induction, c.amplitude_scale
                    );
                }
                (c.index, run_case(c))
            })
            .collect()
    });
    let mut results: std::collections::BTreeMap<usize, Result<PointSummary>> =
        results.into_iter().collect();
    let written = run_shard(&cases, shard, &args.out, |c| {
        results
            .remove(&c.index)
            .unwrap_or_else(|| Err(anyhow::anyhow!("case {} was not run", c.index)))
    })?;
    eprintln!(
        "shard {}: {} of {} cases written to {}",
        args.shard,
        written.len(),
        cases.len(),
        args.out.display()
    );
    Ok(())
}

/// Group merged case results into one summary per (blade, wake, induction,
/// amplitude scale, duration), in case order.
pub fn summaries(results: Vec<CaseResult<PointSummary>>) -> Vec<Summary> {
    let mut out: Vec<Summary> = Vec::new();
    for r in results {
        let c = &r.case;
        let pos = out.iter().position(|s| {
            s.blade == c.blade
                && s.wake == c.wake
                && s.induction == c.induction
                && s.amplitude_scale == c.amplitude_scale
                && s.duration_s == c.duration_s
        });
        let i = match pos {
            Some(i) => i,
            None => {
                out.push(Summary {
                    blade: c.blade.clone(),
                    wake: c.wake.clone(),
                    induction: c.induction.clone(),
                    amplitude_scale: c.amplitude_scale,
                    duration_s: c.duration_s,
                    excitation: "modes".into(),
                    operating_points: Vec::new(),
                });
                out.len() - 1
            }
        };
        out[i].operating_points.push(r.result);
    }
    out
}

/// The merged `summary.json`: one summary per study.
#[derive(serde::Serialize)]
struct Merged<'a> {
    studies: &'a [Summary],
}

/// Run `rotorsid merge`.
pub fn run_merge(args: &MergeArgs) -> Result<()> {
    let results: Vec<CaseResult<PointSummary>> = merge(&args.dirs)?;
    if results.is_empty() {
        bail!("no cases");
    }
    let n = results.len();
    let s = summaries(results);
    std::fs::create_dir_all(&args.out).with_context(|| args.out.display().to_string())?;
    crate::json::write_json(&args.out.join("summary.json"), &Merged { studies: &s })?;
    let refs: Vec<&Summary> = s.iter().collect();
    crate::cmd_analyze::write_campbell(&args.out.join("campbell.csv"), &refs)?;
    eprintln!(
        "merged {n} cases into {} studies in {}",
        s.len(),
        args.out.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two shards merged give the same summary as one run of all cases
    /// (short real cases: 2 s frozen-wake decays at 2 wind speeds × 2 scales).
    #[test]
    fn two_shards_merged_equal_one_run() {
        let dir = tempfile::tempdir().unwrap();
        let cases = dir.path().join("cases.toml");
        std::fs::write(
            &cases,
            "[[study]]\nblade = [\"nm80\"]\nwinds = [7.0, 13.0]\nwake = [\"frozen\"]\n\
             amplitude_scale = [0.01, 1.0]\nduration_s = 2.0\n",
        )
        .unwrap();
        let sweep = |shard: &str, out: &str| {
            run_sweep(&SweepArgs {
                cases: cases.clone(),
                shard: shard.into(),
                out: dir.path().join(out),
                threads: 2,
                quiet: true,
            })
            .unwrap()
        };
        sweep("1/1", "one");
        sweep("1/2", "s1");
        sweep("2/2", "s2");
        for (dirs, out) in [(vec!["one"], "m1"), (vec!["s1", "s2"], "m2")] {
            run_merge(&MergeArgs {
                dirs: dirs.iter().map(|d| dir.path().join(d)).collect(),
                out: dir.path().join(out),
            })
            .unwrap();
        }
        for f in ["summary.json", "campbell.csv"] {
            let a = std::fs::read(dir.path().join("m1").join(f)).unwrap();
            let b = std::fs::read(dir.path().join("m2").join(f)).unwrap();
            assert_eq!(a, b, "{f} differs");
        }
        let text = std::fs::read_to_string(dir.path().join("m1/summary.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        // two studies (scale 0.01 and 1), two wind speeds each
        assert_eq!(v["studies"].as_array().unwrap().len(), 2);
        assert_eq!(
            v["studies"][0]["operating_points"]
                .as_array()
                .unwrap()
                .len(),
            2
        );
    }
}
