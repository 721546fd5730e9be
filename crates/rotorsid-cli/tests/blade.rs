//! `rotorsid simulate --blade` and `rotorsid linearize --blade` end to end.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rotorsid");

/// The `--json` document of `linearize` with `args` (which must succeed).
fn linearize_json(args: &[&str]) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("modes.json");
    let o = Command::new(BIN)
        .arg("linearize")
        .args(args)
        .arg("--json")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap()
}

#[test]
fn linearize_nm80_standstill_structure_gives_the_calibrated_first_flap() {
    let v = linearize_json(&["--blade", "nm80", "--aero", "off"]);
    let m0 = &v["modes"][0];
    assert_eq!(m0["label"], "1st flap");
    // 0.955 Hz by construction of the NM80-class blade
    assert!(
        (m0["frequency_hz"].as_f64().unwrap() - 0.955).abs() < 1e-6,
        "{m0}"
    );
    assert_eq!(v["modes"][1]["label"], "1st lag");
}

#[test]
fn simulate_nm80_writes_a_record_identify_reads() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.csv");
    let o = Command::new(BIN)
        .args([
            "simulate",
            "--blade",
            "nm80",
            "--wind",
            "10",
            "--wake",
            "dynamic",
            "--duration",
            "0.5",
            "--amplitude-scale",
            "0.01",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let header = text.lines().next().unwrap();
    for ch in [
        "q1 [rad]",
        "qd15 [rad/s]",
        "a [-]",
        "a_prime [-]",
        "thrust [N]",
        "power [W]",
        "tip_z [m]",
    ] {
        assert!(header.contains(ch), "{ch} missing in {header}");
    }
    // 0.5 s at 2 kHz: 1001 samples
    assert_eq!(text.lines().count(), 1 + 1001);
    // the full state of the coupled blade with a dynamic wake: [q, a, q̇]
    let full: Vec<String> = (1..=15)
        .map(|i| format!("q{i}"))
        .chain(["a".to_string()])
        .chain((1..=15).map(|i| format!("qd{i}")))
        .collect();
    let identify = |states: &str| {
        Command::new(BIN)
            .args(["identify"])
            .arg(&out)
            .args(["--states", states, "--max-condition", "1e14"])
            .output()
            .unwrap()
    };
    let o = identify(&full.join(","));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // three hinges of fifteen are not the state: refused, pointing to the
    // output-only methods (the free response explains VAF −119 % of qd2)
    let o = identify("q1,q2,q3,qd1,qd2,qd3");
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--method era"), "{err}");
}

#[test]
fn blade_errors_are_one_line() {
    for args in [
        vec![
            "simulate", "--blade", "nm81", "--wind", "7", "--out", "x.csv",
        ],
        vec!["simulate", "--blade", "nm80", "--out", "x.csv"],
        vec!["linearize", "--blade", "nm80", "--wind", "-3"],
    ] {
        let o = Command::new(BIN).args(&args).output().unwrap();
        assert!(!o.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.starts_with("error: "), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// `--structural-damping`: the NREL 5-MW's own 0.477465 % by default, none
/// with `off`, a given ratio otherwise; at standstill with aerodynamics off
/// every mode carries exactly that ratio (the damping matrix's identity, to
/// the linearization's round-off); a bad value is a one-line error.
#[test]
fn linearize_structural_damping_on_off_and_a_ratio() {
    let zeta = |flag: &[&str]| -> Vec<f64> {
        let args: Vec<&str> = ["--blade", "nrel5mw", "--aero", "off"]
            .iter()
            .chain(flag)
            .copied()
            .collect();
        linearize_json(&args)["modes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["damping_ratio"].as_f64().unwrap())
            .collect()
    };
    for (flag, want) in [
        (&[][..], 0.00477465),
        (&["--structural-damping", "on"][..], 0.00477465),
        (&["--structural-damping", "off"][..], 0.0),
        (&["--structural-damping", "0.02"][..], 0.02),
    ] {
        let z = zeta(flag);
        assert!(z.len() >= 5, "{flag:?}: {z:?}");
        assert!(
            z.iter().all(|x| (x - want).abs() < 1e-10),
            "{flag:?}: {z:?}"
        );
    }
    let o = Command::new(BIN)
        .args(["linearize", "--blade", "nrel5mw", "--aero", "off"])
        .args(["--structural-damping", "5"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("ratio of critical"), "{err}");
}
