//! Sweeps beyond one machine: a case list (blades × wind speeds × options)
//! expanded in a fixed order, split into N deterministic shards, one result
//! file per case, and a merge that checks completeness.
//!
//! `CASES.toml`:
//!
//! ```toml
//! [[study]]
//! blade = ["nm80"]                 # built-in name or blade file
//! winds = [7.0, 10.0, 13.0]        # wind speeds [m/s]
//! wake = ["frozen", "dynamic"]
//! induction = ["uniform", "annular"]
//! amplitude_scale = [1.0]
//! duration_s = 40.0
//! ```
//!
//! Each list may also be one value (`blade = "nm80"`, `winds = 10.0`), a
//! list of one. Every `[[study]]` expands to the Cartesian product of its
//! lists, in the order blade, wake, induction, amplitude scale, wind; studies
//! follow each other. Cases and shards are numbered from 1 alike: shard K
//! of N takes the cases whose number c satisfies `(c − 1) % N == K − 1`, so
//! the shards are disjoint, cover every case and balance wind speeds across
//! tasks; case c writes `case-<c, six digits>.json`. `examples/CASES.toml`
//! is a small example. A SLURM job array runs one shard per task
//! (`docs/sweep.slurm`).

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

/// One expanded case: everything that identifies a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// Position in the expanded list, numbered from 1 (as shards are).
    pub index: usize,
    /// Built-in blade name or blade file.
    pub blade: String,
    /// Wind speed [m/s].
    pub wind_speed_m_s: f64,
    /// Wake model: `frozen`, `dynamic` or `quasi-steady`.
    pub wake: String,
    /// Induction model: `uniform` or `annular`.
    pub induction: String,
    /// Scale on the free-decay perturbation amplitudes [-].
    pub amplitude_scale: f64,
    /// Simulated duration [s].
    pub duration_s: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Study {
    #[serde(deserialize_with = "one_or_many")]
    blade: Vec<String>,
    #[serde(deserialize_with = "one_or_many")]
    winds: Vec<f64>,
    #[serde(default = "default_wake", deserialize_with = "one_or_many")]
    wake: Vec<String>,
    #[serde(default = "default_induction", deserialize_with = "one_or_many")]
    induction: Vec<String>,
    #[serde(default = "default_scale", deserialize_with = "one_or_many")]
    amplitude_scale: Vec<f64>,
    #[serde(default = "default_duration")]
    duration_s: f64,
}

/// A value or a list of values.
#[derive(Deserialize)]
#[serde(untagged, expecting = "a value or a list of values")]
enum OneOrMany<T> {
    One(T),
    Many(Vec<T>),
}

/// A list, or one value as a list of one.
fn one_or_many<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Vec<T>, D::Error> {
    Ok(match OneOrMany::deserialize(d)? {
        OneOrMany::One(v) => vec![v],
        OneOrMany::Many(v) => v,
    })
}

// The defaults of a study are the reference study's experiment (`analyze`'s defaults).
fn default_wake() -> Vec<String> {
    vec!["dynamic".into()]
}
fn default_induction() -> Vec<String> {
    vec!["uniform".into()]
}
fn default_scale() -> Vec<f64> {
    vec![1.0]
}
fn default_duration() -> f64 {
    40.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseFile {
    study: Vec<Study>,
}

/// Parse and expand a case list. `file` names it in errors (which carry the
/// TOML line and column).
pub fn parse_cases(text: &str, file: &str) -> Result<Vec<Case>> {
    let parsed: CaseFile = toml::from_str(text).map_err(|e| {
        let (line, col) = e
            .span()
            .map(|s| {
                let before = &text[..s.start.min(text.len())];
                (
                    before.matches('\n').count() + 1,
                    before.rsplit('\n').next().map_or(0, str::len) + 1,
                )
            })
            .unwrap_or((1, 1));
        anyhow::anyhow!("{file}:{line}:{col}: {}", e.message())
    })?;
    let mut cases = Vec::new();
    for (si, s) in parsed.study.iter().enumerate() {
        let ctx = |field: &str, rule: &str| {
            anyhow::anyhow!("{file}: study {}: field `{field}`: {rule}", si + 1)
        };
        if s.blade.is_empty() || s.winds.is_empty() || s.wake.is_empty() || s.induction.is_empty() {
            return Err(ctx("blade/winds/wake/induction", "lists must not be empty"));
        }
        if let Some(w) = s.winds.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
            return Err(ctx(
                "winds",
                &format!(
                    "wind speed {} must be finite and >= 0",
                    crate::args::number(*w)
                ),
            ));
        }
        if let Some(e) = s.wake.iter().find_map(|w| crate::args::parse_wake(w).err()) {
            return Err(ctx("wake", &e.to_string()));
        }
        if let Some(e) = s
            .induction
            .iter()
            .find_map(|w| crate::args::parse_induction(w).err())
        {
            return Err(ctx("induction", &e.to_string()));
        }
        if let Some(a) = s
            .amplitude_scale
            .iter()
            .find(|a| !(a.is_finite() && **a > 0.0))
        {
            return Err(ctx(
                "amplitude_scale",
                &format!("{} must be finite and > 0", crate::args::number(*a)),
            ));
        }
        if !(s.duration_s.is_finite() && s.duration_s > 0.0) {
            return Err(ctx(
                "duration_s",
                &format!(
                    "{} must be finite and > 0",
                    crate::args::number(s.duration_s)
                ),
            ));
        }
        for blade in &s.blade {
            for wake in &s.wake {
                for induction in &s.induction {
                    for &amplitude_scale in &s.amplitude_scale {
                        for &wind_speed_m_s in &s.winds {
                            cases.push(Case {
                                index: cases.len() + 1,
                                blade: blade.clone(),
                                wind_speed_m_s,
                                wake: wake.clone(),
                                induction: induction.clone(),
                                amplitude_scale,
                                duration_s: s.duration_s,
                            });
                        }
                    }
                }
            }
        }
    }
    Ok(cases)
}

/// A shard `K/N` (1-based K).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 1..=count.
    pub k: usize,
    /// Number of shards.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = anyhow::Error;
    fn from_str(s: &str) -> Result<Self> {
        let (k, n) = s
            .split_once('/')
            .with_context(|| format!("shard `{s}` must be K/N, e.g. 3/16"))?;
        let k: usize = k
            .trim()
            .parse()
            .with_context(|| format!("shard `{s}`: K is not a whole number"))?;
        let count: usize = n
            .trim()
            .parse()
            .with_context(|| format!("shard `{s}`: N is not a whole number"))?;
        if count == 0 || k == 0 || k > count {
            bail!("shard `{s}`: need 1 <= K <= N");
        }
        Ok(Shard { k, count })
    }
}

/// The cases of one shard, in list order.
pub fn shard_cases(cases: &[Case], shard: Shard) -> Vec<Case> {
    cases
        .iter()
        .filter(|c| (c.index - 1) % shard.count == shard.k - 1)
        .cloned()
        .collect()
}

/// One case's result file: the case and what the runner produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult<T> {
    /// Number of cases in the whole list (to check completeness on merge).
    pub n_cases: usize,
    /// Fingerprint of the whole case list ([`cases_fingerprint`]): `merge`
    /// refuses shards of two different lists even when their counts agree.
    pub cases_fingerprint: String,
    /// The case.
    pub case: Case,
    /// The runner's result.
    pub result: T,
}

/// A fingerprint of a case list: the 64-bit FNV-1a hash of its JSON text, as
/// 16 hex digits (deterministic across runs and machines; a check against
/// mixing lists, not a cryptographic digest).
pub fn cases_fingerprint(cases: &[Case]) -> Result<String> {
    let text = serde_json::to_vec(cases)?;
    let hash = text.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    Ok(format!("{hash:016x}"))
}

/// The file name of a case's result.
pub fn case_file_name(case: &Case) -> String {
    format!("case-{:06}.json", case.index)
}

/// Run a shard: `run` for each of its cases, each result written atomically
/// to `out/case-NNNNNN.json`. Returns the written paths.
pub fn run_shard<T: Serialize>(
    cases: &[Case],
    shard: Shard,
    out: &Path,
    mut run: impl FnMut(&Case) -> Result<T>,
) -> Result<Vec<PathBuf>> {
    fs::create_dir_all(out).with_context(|| out.display().to_string())?;
    let mut written = Vec::new();
    let fingerprint = cases_fingerprint(cases)?;
    for case in shard_cases(cases, shard) {
        let result = run(&case).with_context(|| format!("case {}", case.index))?;
        let path = out.join(case_file_name(&case));
        let text = crate::json::to_text(&CaseResult {
            n_cases: cases.len(),
            cases_fingerprint: fingerprint.clone(),
            case,
            result,
        })?;
        rotorsid_capture::write_atomic(&path, text.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}

/// Read every `case-*.json` under the given directories and return them in
/// case order, checking that together they are exactly one complete list.
pub fn merge<T: for<'de> Deserialize<'de>>(dirs: &[PathBuf]) -> Result<Vec<CaseResult<T>>> {
    let mut by_index: BTreeMap<usize, (PathBuf, CaseResult<T>)> = BTreeMap::new();
    let mut n_cases = None;
    let mut fingerprint: Option<(PathBuf, String)> = None;
    for dir in dirs {
        let entries = fs::read_dir(dir).with_context(|| dir.display().to_string())?;
        let mut paths: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("case-") && n.ends_with(".json"))
            })
            .collect();
        paths.sort();
        for p in paths {
            let text = fs::read_to_string(&p).with_context(|| p.display().to_string())?;
            let r: CaseResult<T> = serde_json::from_str(&text)
                .map_err(|e| anyhow::anyhow!("{}:{}:{}: {e}", p.display(), e.line(), e.column()))?;
            match n_cases {
                None => n_cases = Some(r.n_cases),
                Some(n) if n != r.n_cases => {
                    bail!(
                        "{}: from a list of {} cases, others from a list of {n}",
                        p.display(),
                        r.n_cases
                    )
                }
                _ => {}
            }
            match &fingerprint {
                None => fingerprint = Some((p.clone(), r.cases_fingerprint.clone())),
                Some((first, f)) if *f != r.cases_fingerprint => bail!(
                    "{}: from a different case list (fingerprint {}) than {} ({f}); \
                     refusing to merge shards of two lists",
                    p.display(),
                    r.cases_fingerprint,
                    first.display()
                ),
                _ => {}
            }
            if let Some((other, _)) = by_index.get(&r.case.index) {
                bail!(
                    "case {} appears twice: {} and {}",
                    r.case.index,
                    other.display(),
                    p.display()
                );
            }
            by_index.insert(r.case.index, (p, r));
        }
    }
    let n = n_cases.context("no case-*.json files found")?;
    let missing: Vec<usize> = (1..=n).filter(|i| !by_index.contains_key(i)).collect();
    if !missing.is_empty() {
        bail!(
            "{} of {n} cases missing (first: {:?})",
            missing.len(),
            &missing[..missing.len().min(10)]
        );
    }
    Ok(by_index.into_values().map(|(_, r)| r).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    const CASES: &str = r#"
[[study]]
blade = ["nm80"]
winds = [7.0, 10.0, 13.0, 16.0, 19.0]
wake = ["frozen", "dynamic"]
induction = ["uniform", "annular"]

[[study]]
blade = ["nrel5mw"]
winds = [8.0]
duration_s = 20.0
"#;

    #[test]
    fn expansion_order_and_defaults() {
        let c = parse_cases(CASES, "CASES.toml").unwrap();
        assert_eq!(c.len(), 5 * 2 * 2 + 1);
        assert_eq!(
            (
                c[0].wake.as_str(),
                c[0].induction.as_str(),
                c[0].wind_speed_m_s
            ),
            ("frozen", "uniform", 7.0)
        );
        assert_eq!(c[4].wind_speed_m_s, 19.0);
        assert_eq!(c[5].induction, "annular");
        let last = c.last().unwrap();
        assert_eq!(
            (last.blade.as_str(), last.wake.as_str(), last.duration_s),
            ("nrel5mw", "dynamic", 20.0)
        );
        // numbered from 1, as shards are
        assert!(c.iter().enumerate().all(|(i, c)| c.index == i + 1));
        assert_eq!(case_file_name(&c[0]), "case-000001.json");
        // one value is a list of one
        let one = parse_cases(
            "[[study]]\nblade = \"nm80\"\nwinds = 10\nwake = \"frozen\"\namplitude_scale = 0.5\n",
            "c.toml",
        )
        .unwrap();
        assert_eq!(one.len(), 1);
        assert_eq!(
            (
                one[0].blade.as_str(),
                one[0].wind_speed_m_s,
                one[0].wake.as_str()
            ),
            ("nm80", 10.0, "frozen")
        );
        assert_eq!(one[0].amplitude_scale, 0.5);
    }

    #[test]
    fn shards_are_disjoint_and_merge_equals_one_run() {
        let cases = parse_cases(CASES, "CASES.toml").unwrap();
        // A deterministic stand-in runner: the merge logic is what is tested here.
        let run = |c: &Case| Ok(c.wind_speed_m_s * 10.0 + c.index as f64);
        let dir = tempfile::tempdir().unwrap();
        let one = dir.path().join("one");
        run_shard(&cases, Shard { k: 1, count: 1 }, &one, run).unwrap();
        let n = 4;
        let shard_dirs: Vec<PathBuf> = (1..=n).map(|k| dir.path().join(format!("s{k}"))).collect();
        let mut total = 0;
        for (k, d) in shard_dirs.iter().enumerate() {
            total += run_shard(&cases, Shard { k: k + 1, count: n }, d, run)
                .unwrap()
                .len();
        }
        assert_eq!(total, cases.len());
        let merged: Vec<CaseResult<f64>> = merge(&shard_dirs).unwrap();
        let single: Vec<CaseResult<f64>> = merge(&[one]).unwrap();
        assert_eq!(merged, single);
        // Missing and duplicated shards are refused.
        let e = merge::<f64>(&shard_dirs[..3]).unwrap_err().to_string();
        assert!(e.contains("missing"), "{e}");
        let dup = vec![shard_dirs[0].clone(), shard_dirs[0].clone()];
        let e = merge::<f64>(&dup).unwrap_err().to_string();
        assert!(e.contains("twice"), "{e}");
        // Shards of another list with the same count are refused: here the
        // second study's duration differs, nothing else.
        let other = parse_cases(&CASES.replace("20.0", "30.0"), "CASES.toml").unwrap();
        assert_eq!(other.len(), cases.len());
        let foreign = dir.path().join("foreign");
        run_shard(&other, Shard { k: 4, count: n }, &foreign, run).unwrap();
        let mut mixed = shard_dirs[..3].to_vec();
        mixed.push(foreign);
        let e = merge::<f64>(&mixed).unwrap_err().to_string();
        assert!(e.contains("different case list"), "{e}");
    }

    #[test]
    fn bad_case_files_and_shards_are_clear_errors() {
        let e = parse_cases(
            "[[study]]\nblade = [\"nm80\"]\nwinds = [7.0]\nwake = [\"fast\"]\n",
            "c.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("c.toml") && e.contains("wake"), "{e}");
        let e = parse_cases(
            "[[study]]\nblade = [\"nm80\"]\nwinds = \"fast\"\n",
            "c.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("c.toml:3:"), "{e}");
        let e = parse_cases(
            "[[study]]\nblade = [\"nm80\"]\nwinds = [7.0]\nspeed = 3\n",
            "c.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("c.toml:4"), "{e}");
        for bad in ["0/3", "4/3", "x/3", "3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
        assert_eq!("2/3".parse::<Shard>().unwrap(), Shard { k: 2, count: 3 });
    }
}
