//! Hostile inputs of issue 15 against the binary: each refused with a message,
//! nothing destroyed, nothing left behind.

use std::path::Path;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_rotorsid");
const EXAMPLES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn copy_example(dir: &Path, name: &str) -> Vec<u8> {
    let bytes = std::fs::read(Path::new(EXAMPLES).join(name)).unwrap();
    std::fs::write(dir.join(name), &bytes).unwrap();
    bytes
}

/// Run `args` in `dir`, expect a refusal naming the input, and `input` kept
/// byte for byte.
fn assert_refused_and_kept(dir: &Path, args: &[&str], input: &str, bytes: &[u8]) {
    let o = run(dir, args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("is the input"), "{err}");
    assert_eq!(std::fs::read(dir.join(input)).unwrap(), bytes);
}

/// `identify s.csv --json s.csv`, `simulate --model m.toml --out m.toml` and
/// `linearize --model m.toml --json m.toml` refuse, and the input is kept.
#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let csv = copy_example(d, "decay.csv");
    let identify = ["identify", "decay.csv", "--json", "./decay.csv"];
    assert_refused_and_kept(d, &identify, "decay.csv", &csv);
    let toml = copy_example(d, "flaplag.toml");
    let simulate = [
        "simulate",
        "--model",
        "flaplag.toml",
        "--out",
        "flaplag.toml",
    ];
    assert_refused_and_kept(d, &simulate, "flaplag.toml", &toml);
    let linearize = [
        "linearize",
        "--model",
        "flaplag.toml",
        "--json",
        "flaplag.toml",
    ];
    assert_refused_and_kept(d, &linearize, "flaplag.toml", &toml);
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn analyze(dir: &Path, wind: &str, duration: &str, out: &str) -> Output {
    let args = [
        "analyze",
        "--winds",
        wind,
        "--wake",
        "frozen",
        "--duration",
        duration,
        "--threads",
        "1",
        "--no-plots",
        "--quiet",
        "--out",
        out,
    ];
    run(dir, &args)
}

/// Re-running `analyze` into an old `--out` replaces it as a whole (no stale
/// record of a wind not in the new run), leaves no temporary directory, and
/// an `--out` that is a file is refused before the computation.
#[test]
fn analyze_output_is_one_complete_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for wind in ["7", "8"] {
        let o = analyze(d, wind, "2", "r");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let records = names(&d.join("r/records"));
    assert!(
        records.iter().any(|n| n.starts_with("decay_8ms"))
            && !records.iter().any(|n| n.starts_with("decay_7ms")),
        "{records:?}"
    );
    assert_eq!(names(d), ["r"]);

    std::fs::write(d.join("f"), b"keep").unwrap();
    let start = std::time::Instant::now();
    let o = analyze(d, "7", "2", "f");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("not a directory"),
        "{err}"
    );
    // refused up front: far less than the study's own run time (seconds)
    assert!(start.elapsed().as_secs_f64() < 1.0, "{:?}", start.elapsed());
    assert_eq!(std::fs::read(d.join("f")).unwrap(), b"keep");
    assert_eq!(names(d), ["f", "r"]);
}

/// `simulate --model flaplag.toml --out x.csv` with `extra` in `dir`.
fn simulate_flaplag(dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["simulate", "--model", "flaplag.toml", "--out", "x.csv"];
    args.extend_from_slice(extra);
    run(dir, &args)
}

/// `simulate --duration 1e8` and `analyze --duration 1e12` are refused with
/// the memory estimate, not aborted by the allocator (exit 134).
#[test]
fn a_record_too_large_for_memory_is_refused_with_its_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    copy_example(d, "flaplag.toml");
    let simulate = ["--duration", "1e8", "--dt", "0.001", "--sample-rate", "200"];
    for o in [simulate_flaplag(d, &simulate), analyze(d, "7", "1e12", "r")] {
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains("bytes") && err.contains("limit"), "{err}");
    }
    assert_eq!(names(d), ["flaplag.toml"]);
}

/// `--initial q1=0.1,lag=0.2` names the DOF `lag` (q1) twice: refused.
#[test]
fn a_dof_named_twice_in_initial_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    copy_example(d, "flaplag.toml");
    for initial in ["q1=0.1,lag=0.2", "flap=0.1,flap=0.1"] {
        let args = [
            "simulate",
            "--model",
            "flaplag.toml",
            "--duration",
            "0.01",
            "--initial",
            initial,
            "--out",
            "x.csv",
        ];
        let o = run(d, &args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains("named twice"), "{err}");
    }
    assert_eq!(names(d), ["flaplag.toml"]);
}

/// `examples/decay.csv` with one more channel `name`, its value in each row
/// given by `value(row)` from the row's fields.
fn decay_with_channel(dir: &Path, file: &str, name: &str, value: impl Fn(&[&str]) -> String) {
    let text = std::fs::read_to_string(Path::new(EXAMPLES).join("decay.csv")).unwrap();
    let mut out = String::new();
    for (i, line) in text.lines().enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        let extra = if i == 0 {
            name.to_string()
        } else {
            value(&fields)
        };
        out.push_str(&format!("{line},{extra}\n"));
    }
    std::fs::write(dir.join(file), out).unwrap();
}

/// A constant channel (VAF −∞, written as `null`, before) and an all-zero
/// one under `--rank` (`condition_number: null`, an eigenvalue silently
/// missing) are refused naming the channel; a truncated model's JSON
/// has a finite condition number σ_1/σ_R and stderr says what was left out.
#[test]
fn no_null_number_a_constant_channel_is_refused_and_a_truncation_is_said() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    decay_with_channel(d, "c.csv", "c [rad]", |_| "1.5".into());
    decay_with_channel(d, "z.csv", "z [rad]", |_| "0".into());
    let cases: [&[&str]; 3] = [
        &["identify", "c.csv", "--json", "o.json"],
        &[
            "identify",
            "c.csv",
            "--states",
            "q1,q2,q3,q1dot,q2dot,q3dot",
            "--outputs",
            "c",
            "--json",
            "o.json",
        ],
        &["identify", "z.csv", "--rank", "6", "--json", "o.json"],
    ];
    for args in cases {
        let o = run(d, args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains("channel `") && err.contains("in every sample"),
            "{err}"
        );
        assert!(!d.join("o.json").exists());
    }
    // q3 copied into `copy`: rank 6 of 7.
    decay_with_channel(d, "dup.csv", "copy [rad]", |f| f[3].to_string());
    let o = run(
        d,
        &["identify", "dup.csv", "--rank", "6", "--json", "o.json"],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("warning: --rank 6 of 7 states") && err.contains("copy"),
        "{err}"
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("o.json")).unwrap()).unwrap();
    let s: Vec<f64> = doc["singular_values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let kappa = doc["condition_number"].as_f64().expect("a number");
    // the same two numbers of the document, divided: exact
    assert_eq!(kappa, s[0] / s[5]);
    assert!(
        !std::fs::read_to_string(d.join("o.json"))
            .unwrap()
            .contains("\"vaf_percent\": null")
    );
}

/// `linearize --model` prints its modes without `--json` (the reference
/// values of the README: 0.4194 Hz, 1.1579 Hz); `--tolerance` outside its
/// range, `--time nan` and `--tolerance` with `--blade` (ignored before)
/// are refused.
#[test]
fn linearize_prints_its_table_and_refuses_what_it_would_ignore() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    copy_example(d, "flaplag.toml");
    let o = run(d, &["linearize", "--model", "flaplag.toml"]);
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        table.contains("0.4194") && table.contains("1.1579"),
        "{table}"
    );
    assert_eq!(names(d), ["flaplag.toml"]);
    for bad in [
        ["--tolerance", "0"],
        ["--tolerance", "-1"],
        ["--tolerance", "1e-30"],
        ["--time", "nan"],
    ] {
        let o = run(d, &["linearize", "--model", "flaplag.toml", bad[0], bad[1]]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{bad:?}: {err}");
        assert!(
            err.contains(&format!("{} ", bad[0])) && err.contains("must be"),
            "{err}"
        );
    }
    let o = run(
        d,
        &[
            "linearize",
            "--blade",
            "nm80",
            "--aero",
            "off",
            "--tolerance",
            "1e-3",
        ],
    );
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("cannot be used"));
    // a 500-body chain (minutes, ∝ n^3) is refused up front with its cost
    let mut chain = String::from("gravity = [0.0, 0.0, 0.0]\n[hub]\nspeed_rpm = 20.0\n");
    for i in 0..500 {
        let parent = if i == 0 {
            "hub".to_string()
        } else {
            format!("b{}", i - 1)
        };
        chain.push_str(&format!(
            "[[body]]\nname = \"b{i}\"\nparent = \"{parent}\"\nmass = 1.0\ncom = [0.0, 0.0, 0.05]\n\
             inertia = [0.01, 0.01, 0.001]\naxis = [1.0, 0.0, 0.0]\nposition = [0.0, 0.0, 0.1]\n\
             stiffness = 400.0\ndamping = 0.4\n"
        ));
    }
    std::fs::write(d.join("chain.toml"), chain).unwrap();
    let start = std::time::Instant::now();
    let o = run(d, &["linearize", "--model", "chain.toml"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("500 DOF: linearize takes at most 400"),
        "{err}"
    );
    assert!(start.elapsed().as_secs_f64() < 5.0, "{:?}", start.elapsed());
}

/// One duration rule for `simulate` and `analyze` (5.00001 s is not a whole
/// number of 0.5 ms steps; `analyze` accepted it before); `--threads 100000`
/// and `--bootstrap 1000000000` are refused with their bound, up front.
#[test]
fn durations_threads_and_bootstrap_have_one_bound_each() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    copy_example(d, "flaplag.toml");
    let simulate = simulate_flaplag(d, &["--duration", "5.00001"]);
    for o in [simulate, analyze(d, "7", "5.00001", "r")] {
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(
            err.contains("--duration 5.00001 s is not a whole number of RK4 steps"),
            "{err}"
        );
    }
    // a number in a message in its shortest form, not 300 digits
    let o = simulate_flaplag(d, &["--sample-rate", "1e-300"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--sample-rate 1e-300 Hz is not") && err.len() < 200,
        "{err}"
    );
    let threads = [
        "analyze",
        "--winds",
        "7",
        "--threads",
        "100000",
        "--out",
        "r",
    ];
    let boot = ["identify", "x.csv", "--bootstrap", "1000000000"];
    for (args, bound) in [(&threads[..], "at most 256"), (&boot[..], "at most 10000")] {
        let start = std::time::Instant::now();
        let o = run(d, args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(bound), "{err}");
        assert!(start.elapsed().as_secs_f64() < 2.0, "{:?}", start.elapsed());
    }
    assert_eq!(names(d), ["flaplag.toml"]);
}

/// `info` prints the crates its help promises; the top-level description
/// names every command; `simulate --help` says why its wake default differs
/// from `analyze`'s.
#[test]
fn info_help_and_defaults_say_what_they_promise() {
    let dir = tempfile::tempdir().unwrap();
    let o = run(dir.path(), &["info"]);
    let info = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success());
    assert!(
        info.contains("  rotorsid-ident ") && info.contains("  clap "),
        "{info}"
    );
    let o = run(dir.path(), &["--help"]);
    let help = String::from_utf8_lossy(&o.stdout);
    let first = help.lines().next().unwrap();
    for c in [
        "identify",
        "simulate",
        "linearize",
        "bem",
        "floquet",
        "analyze",
        "campbell",
        "sweep",
        "merge",
        "info",
    ] {
        assert!(first.contains(c), "{first}");
    }
    let o = run(dir.path(), &["simulate", "--help"]);
    // whitespace collapsed: clap wraps long help lines
    let help = String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(help.contains("`analyze` defaults to `dynamic`"), "{help}");
}

/// `examples/CASES.toml` (scalars where a list of one would do) runs as two
/// shards, numbered from 1 like its cases, and merges into one Campbell
/// table with both wind speeds; `sweep --out FILE` is refused up front.
#[test]
fn the_example_case_list_runs_in_two_shards_and_merges() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases = Path::new(EXAMPLES).join("CASES.toml");
    let cases = cases.to_str().unwrap();
    for k in ["1", "2"] {
        let shard = format!("{k}/2");
        let out = format!("s{k}");
        let o = run(
            d,
            &["sweep", cases, "--shard", &shard, "--out", &out, "--quiet"],
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        // case k is shard k's only case
        assert_eq!(names(&d.join(&out)), [format!("case-00000{k}.json")]);
    }
    let o = run(d, &["merge", "s1", "s2", "--out", "m"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let campbell = std::fs::read_to_string(d.join("m/campbell.csv")).unwrap();
    for wind in [",7,", ",13,"] {
        assert!(
            campbell.lines().skip(1).any(|l| l.contains(wind)),
            "{campbell}"
        );
    }
    std::fs::write(d.join("f"), b"keep").unwrap();
    let start = std::time::Instant::now();
    let o = run(d, &["sweep", cases, "--out", "f"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("not a directory"));
    assert!(start.elapsed().as_secs_f64() < 1.0, "{:?}", start.elapsed());
    assert_eq!(std::fs::read(d.join("f")).unwrap(), b"keep");
}
