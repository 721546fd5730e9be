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
