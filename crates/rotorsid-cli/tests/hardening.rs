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

/// `simulate --duration 1e8` and `analyze --duration 1e12` are refused with
/// the memory estimate, not aborted by the allocator (exit 134).
#[test]
fn a_record_too_large_for_memory_is_refused_with_its_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    copy_example(d, "flaplag.toml");
    let simulate = [
        "simulate",
        "--model",
        "flaplag.toml",
        "--duration",
        "1e8",
        "--dt",
        "0.001",
        "--sample-rate",
        "200",
        "--out",
        "x.csv",
    ];
    for o in [run(d, &simulate), analyze(d, "7", "1e12", "r")] {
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
