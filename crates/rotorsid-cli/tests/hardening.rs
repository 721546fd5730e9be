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

/// `identify s.csv --json s.csv` and `simulate --model m.toml --out m.toml`
/// refuse, and the input is kept byte for byte.
#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let dir = tempfile::tempdir().unwrap();
    let csv = copy_example(dir.path(), "decay.csv");
    let o = run(
        dir.path(),
        &["identify", "decay.csv", "--json", "./decay.csv"],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("is the input"), "{err}");
    assert_eq!(std::fs::read(dir.path().join("decay.csv")).unwrap(), csv);

    let toml = copy_example(dir.path(), "flaplag.toml");
    let o = run(
        dir.path(),
        &[
            "simulate",
            "--model",
            "flaplag.toml",
            "--duration",
            "1",
            "--out",
            "flaplag.toml",
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("is the input"), "{err}");
    assert_eq!(
        std::fs::read(dir.path().join("flaplag.toml")).unwrap(),
        toml
    );

    let o = run(
        dir.path(),
        &[
            "linearize",
            "--model",
            "flaplag.toml",
            "--json",
            "flaplag.toml",
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("is the input"), "{err}");
    assert_eq!(
        std::fs::read(dir.path().join("flaplag.toml")).unwrap(),
        toml
    );
}
