//! `rotorsid identify` end to end: the shipped example record, and malformed input.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rotorsid");
const EXAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/decay.csv");
const EXAMPLE_JSON: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/decay.json");

#[test]
fn identify_the_example_record_and_write_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("model.json");
    let status = Command::new(BIN)
        .args([
            "identify",
            EXAMPLE,
            "--groups",
            "lag=q1",
            "--groups",
            "flap=q2",
            "--groups",
            "torsion=q3",
        ])
        .args(["--displacements", "q1,q2,q3", "--bootstrap", "20", "--json"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let table = String::from_utf8(status.stdout).unwrap();
    assert!(
        table.contains("f [Hz]") && table.contains("VAF [%]") && table.contains("torsion"),
        "{table}"
    );
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(json["kind"], "time-invariant");
    assert_eq!(json["dt"], 0.005);
    assert_eq!(json["states"].as_array().unwrap().len(), 6);
    assert_eq!(json["singular_values"].as_array().unwrap().len(), 6);
    assert!(json["condition_number"].as_f64().unwrap() > 1.0);
    assert!(json["real_modes"].as_array().unwrap().is_empty());
    // The exact modes, from the sidecar the generator wrote.
    let meta: serde_json::Value =
        serde_json::from_slice(&std::fs::read(EXAMPLE_JSON).unwrap()).unwrap();
    let exact = meta["metadata"]["exact_modes"].as_array().unwrap();
    let modes = json["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 3);
    let labels: Vec<&str> = modes.iter().map(|m| m["label"].as_str().unwrap()).collect();
    assert_eq!(labels, ["flap", "lag", "torsion"]);
    for (m, e) in modes.iter().zip(exact) {
        let (f, fe) = (
            m["frequency_hz"].as_f64().unwrap(),
            e["frequency_hz"].as_f64().unwrap(),
        );
        let (z, ze) = (
            m["damping_ratio"].as_f64().unwrap(),
            e["damping_ratio"].as_f64().unwrap(),
        );
        // 0.1 % noise: frequencies to 1e-3 relative, damping to 1e-3 absolute.
        assert!((f - fe).abs() < 1e-3 * fe, "f {f} vs {fe}");
        assert!((z - ze).abs() < 1e-3, "ζ {z} vs {ze}");
        let ev = m["eigenvalue"].as_array().unwrap();
        let (re, im) = (ev[0].as_f64().unwrap(), ev[1].as_f64().unwrap());
        assert!((-re / re.hypot(im) - z).abs() < 1e-12 && im > 0.0);
        let shape = m["shape"].as_array().unwrap();
        assert_eq!(shape.len(), 6);
        assert!(
            shape.iter().take(3).any(|c| c[0] == 1.0 && c[1] == 0.0),
            "{shape:?}"
        );
        // The discrete eigenvalue is exp(λ dt) of the continuous one
        // (round-off of one complex exponential); the damped frequency is
        // Im λ / 2π; the group participations are fractions summing to 1.
        let mu = m["discrete_eigenvalue"].as_array().unwrap();
        let (mr, mi) = (mu[0].as_f64().unwrap(), mu[1].as_f64().unwrap());
        let dt = 0.005;
        let (er, ei) = (
            (re * dt).exp() * (im * dt).cos(),
            (re * dt).exp() * (im * dt).sin(),
        );
        assert!((mr - er).abs() < 1e-14 && (mi - ei).abs() < 1e-14, "{mu:?}");
        let fd = m["damped_frequency_hz"].as_f64().unwrap();
        assert!((fd - im / std::f64::consts::TAU).abs() < 1e-12 * fd, "{fd}");
        let part = m["participation"].as_object().unwrap();
        assert_eq!(part.len(), 3, "{part:?}");
        let total: f64 = part.values().map(|v| v.as_f64().unwrap()).sum();
        assert!((total - 1.0).abs() < 1e-12, "{part:?}");
        let label = m["label"].as_str().unwrap();
        assert!(
            part.values()
                .all(|v| v.as_f64().unwrap() <= part[label].as_f64().unwrap())
        );
        assert!(m["std_frequency_hz"].as_f64().unwrap() > 0.0);
        assert!(m["std_damping_ratio"].as_f64().unwrap() > 0.0);
    }
    let vaf = json["vaf_percent"].as_object().unwrap();
    assert_eq!(vaf.len(), 6);
    assert!(vaf.values().all(|v| v.as_f64().unwrap() > 99.99));
    // NRMSE fit 100 (1 − ‖e‖/‖y − ȳ‖) ≤ VAF 100 (1 − ‖e‖²/‖y − ȳ‖²) for a fit better than 0.
    let nrmse = json["nrmse_fit_percent"].as_object().unwrap();
    assert_eq!(nrmse.len(), 6);
    for (k, v) in nrmse {
        let v = v.as_f64().unwrap();
        assert!(v > 90.0 && v <= vaf[k].as_f64().unwrap(), "{k}: {v}");
    }
}

fn run_err(args: &[&str]) -> (i32, String) {
    let out = Command::new(BIN).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn malformed_input_gives_one_line_naming_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "time,q1,q2\n0,1,2\n0.1,1,oops\n").unwrap();
    let (code, err) = run_err(&["identify", bad.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("error: ") && err.contains("bad.csv:3:3: not a number: `oops`"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
    // Ragged row.
    std::fs::write(&bad, "time,q1,q2\n0,1,2\n0.1,1\n").unwrap();
    let (code, err) = run_err(&["identify", bad.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("bad.csv:3:3: expected 3 fields, found 2"),
        "{err}"
    );
    // A requested channel that does not exist.
    let (code, err) = run_err(&["identify", EXAMPLE, "--states", "q1,nope"]);
    assert_eq!(code, 1);
    assert_eq!(err.lines().count(), 1);
    assert!(err.contains("decay.csv:1: no channel `nope`"), "{err}");
    // Identical channels: the near-singularity error names them.
    let dup = dir.path().join("dup.csv");
    let text = std::fs::read_to_string(EXAMPLE).unwrap();
    let mut out = String::new();
    for (i, line) in text.lines().enumerate() {
        let first = line.split(',').nth(1).unwrap();
        out.push_str(line);
        out.push(',');
        out.push_str(if i == 0 { "copy [rad]" } else { first });
        out.push('\n');
    }
    std::fs::write(&dup, out).unwrap();
    let (code, err) = run_err(&["identify", dup.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert_eq!(err.lines().count(), 1);
    assert!(
        err.contains("near-singular") && err.contains("q1 (") && err.contains("copy ("),
        "{err}"
    );
    let ok = Command::new(BIN)
        .args(["identify", dup.to_str().unwrap(), "--rank", "6"])
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
}

/// `identify` reads a Parquet record as it reads the CSV it was made from:
/// the same bits in, the same model out (singular values and modes equal).
#[test]
fn identify_reads_parquet_records_to_the_same_model_as_csv() {
    let dir = tempfile::tempdir().unwrap();
    let record = rotorsid_capture::read_record(std::path::Path::new(EXAMPLE)).unwrap();
    let pq = dir.path().join("decay.parquet");
    rotorsid_capture::write_parquet(&record, &pq).unwrap();
    let model = |input: &std::path::Path, json: &str| -> serde_json::Value {
        let out = dir.path().join(json);
        let run = Command::new(BIN)
            .arg("identify")
            .arg(input)
            .args(["--displacements", "q1,q2,q3", "--json"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap()
    };
    let (a, b) = (
        model(std::path::Path::new(EXAMPLE), "a.json"),
        model(&pq, "b.json"),
    );
    for key in ["singular_values", "modes", "dt", "states"] {
        assert_eq!(a[key], b[key], "{key}");
    }
    assert_eq!(b["modes"].as_array().unwrap().len(), 3);
}
