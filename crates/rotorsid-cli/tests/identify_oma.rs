//! `rotorsid identify --method era|ssi-cov` end to end: the shipped example decay seen through positions only.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rotorsid");
const EXAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/decay.csv");
const EXAMPLE_JSON: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/decay.json");

fn exact_modes() -> Vec<(f64, f64)> {
    let meta: serde_json::Value =
        serde_json::from_slice(&std::fs::read(EXAMPLE_JSON).unwrap()).unwrap();
    meta["metadata"]["exact_modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["frequency_hz"].as_f64().unwrap(),
                e["damping_ratio"].as_f64().unwrap(),
            )
        })
        .collect()
}

/// The example decay (3-DOF linear model, 0.1 % noise) through its three
/// positions only: `--method state` refuses and points to the output-only
/// methods; ERA finds the three exact modes, each within 4 of its bootstrap
/// σ (calibrated, see the rotorsid-oma tests) and within the ERA
/// targets (0.1 % in f, 3 % in ζ), with its verdict, and writes the
/// stabilization diagram as data and figure.
#[test]
fn era_on_positions_only_finds_the_exact_modes() {
    let out = Command::new(BIN)
        .args(["identify", EXAMPLE, "--states", "q1,q2,q3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("not the full state") && err.contains("--method era"),
        "{err}"
    );

    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("modes.json");
    let png = dir.path().join("stab.png");
    let out = Command::new(BIN)
        .args([
            "identify",
            EXAMPLE,
            "--method",
            "era",
            "--channels",
            "q1,q2,q3",
        ])
        .args(["--max-order", "24", "--json"])
        .arg(&json)
        .arg("--stabilization")
        .arg(&png)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(
        table.contains("ERA") && table.contains("quality"),
        "{table}"
    );
    let doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(doc["kind"], "output-only");
    assert_eq!(doc["method"], "era");
    let modes = doc["modes"].as_array().unwrap();
    let exact = exact_modes();
    assert!(modes.len() <= exact.len() + 1, "{table}");
    for (f, z) in exact {
        let m = modes
            .iter()
            .min_by(|a, b| {
                let d = |m: &serde_json::Value| (m["frequency_hz"].as_f64().unwrap() - f).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        let (fi, zi) = (
            m["frequency_hz"].as_f64().unwrap(),
            m["damping_ratio"].as_f64().unwrap(),
        );
        let (sf, sz) = (
            m["std_frequency_hz"].as_f64().unwrap(),
            m["std_damping_ratio"].as_f64().unwrap(),
        );
        assert!(
            (fi - f).abs() < 1e-3 * f && (zi - z).abs() < 0.03 * z,
            "{table}"
        );
        assert!(
            (fi - f).abs() < 4.0 * sf && (zi - z).abs() < 4.0 * sz,
            "{table}"
        );
        assert_eq!(m["shape"].as_array().unwrap().len(), 3);
        assert!(m["quality"]["verdict"].is_string());
        assert!(m["eigenvalue"].as_array().unwrap().len() == 2);
    }
    for ext in ["png", "svg", "json"] {
        let p = png.with_extension(ext);
        assert!(std::fs::metadata(&p).unwrap().len() > 0, "{}", p.display());
    }
    let diagram: serde_json::Value =
        serde_json::from_slice(&std::fs::read(png.with_extension("json")).unwrap()).unwrap();
    assert!(!diagram["poles"].as_array().unwrap().is_empty());
    assert!(!diagram["clusters"].as_array().unwrap().is_empty());
}

/// Options of the other method are refused in one sentence.
#[test]
fn mixed_method_options_are_refused() {
    for (args, needle) in [
        (
            vec!["--method", "era", "--states", "q1"],
            "belong to --method state",
        ),
        (vec!["--order", "6"], "add --method era"),
        (
            vec!["--method", "era", "--references", "q1"],
            "belong to --method ssi-cov",
        ),
    ] {
        let out = Command::new(BIN)
            .arg("identify")
            .arg(EXAMPLE)
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

/// An OpenFAST text output (`.out`: title lines, names and units rows,
/// tab-separated, times printed to 4 decimals) read by `identify` through
/// capture's `read_record`, and its two tip deflections identified by ERA.
/// The file's channels are analytic (crates/rotorsid-capture/tests/data/
/// SOURCES.md): `TipDxc1 = 2 e^(−ζωt) cos ωt`, `TipDyc1 = 0.3 e^(−ζωt) sin ωt`,
/// ω = 2π·0.7 rad/s, ζ = 0.05, so the pole is `λ = −ζω ± iω`:
/// f = |λ|/2π = 0.7·√(1 + ζ²) Hz and ζ_mode = ζ/√(1 + ζ²). The values are
/// printed with 4 significant digits (relative rounding ≤ 5e-4), which
/// bounds the tolerances: f within 1e-3, ζ within 1 % (relative).
#[test]
fn era_reads_an_openfast_out_file_and_finds_its_analytic_pole() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../rotorsid-capture/tests/data/nrel5mw_decay.out"
    );
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("of.json");
    let o = Command::new(BIN)
        .args(["identify", file, "--method", "era"])
        .args(["--channels", "TipDxc1,TipDyc1", "--order", "2", "--json"])
        .arg(&json)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 1, "{v}");
    let (zeta, f0) = (0.05_f64, 0.7_f64);
    let f_exact = f0 * (1.0 + zeta * zeta).sqrt();
    let zeta_exact = zeta / (1.0 + zeta * zeta).sqrt();
    let f = modes[0]["frequency_hz"].as_f64().unwrap();
    let z = modes[0]["damping_ratio"].as_f64().unwrap();
    assert!((f / f_exact - 1.0).abs() < 1e-3, "f {f} against {f_exact}");
    assert!(
        (z / zeta_exact - 1.0).abs() < 1e-2,
        "ζ {z} against {zeta_exact}"
    );
}
