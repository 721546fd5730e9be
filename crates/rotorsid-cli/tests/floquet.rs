//! `rotorsid floquet --blade`: a built-in blade made rigid, identified and exact, end to end.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rotorsid");

#[test]
fn floquet_blade_nm80_in_yaw_and_shear_writes_identified_and_exact_multipliers() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rigid.json");
    let o = Command::new(BIN)
        .args([
            "floquet",
            "--blade",
            "nm80",
            "--wind",
            "8",
            "--yaw",
            "-10", // negative values parse as values, not as flags
            "--yaw-rate",
            "0.5",
            "--shear",
            "0.2",
            "--hub-height",
            "57",
            "--crossflow",
            "0.3",
            "--gravity",
            "on",
            "--samples-per-rev",
            "64",
            "--steps-per-sample",
            "8",
            "--revolutions",
            "2",
            "--json",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("spectral radius: identified"), "{text}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["kind"], "periodic");
    assert_eq!(v["case"], "rigid_blade");
    let id = v["floquet"]["spectral_radius"].as_f64().unwrap();
    let ex = v["exact"]["spectral_radius"].as_f64().unwrap();
    // Noise-free records at 512 RK4 steps/rev: the issue asks for 1e-4.
    assert!((id - ex).abs() < 1e-4, "{id} vs {ex}");
    assert!(ex < 1.0, "the NM80 rigid rotor is stable here: {ex}");
    assert_eq!(v["exact"]["multipliers"].as_array().unwrap().len(), 4);
    for s in ["zeta", "beta", "zeta_rate", "beta_rate"] {
        assert!(v["vaf_percent"][s].as_f64().unwrap() >= 99.9, "{s}");
    }
    assert!(v["steady_state"]["residual"].as_f64().unwrap() <= 1e-11);
    assert!(v["reference_parameters"]["lock_number"].as_f64().unwrap() > 0.0);
}

#[test]
fn floquet_blade_errors_are_one_line() {
    let run = |args: &[&str]| {
        let o = Command::new(BIN).args(args).output().unwrap();
        assert!(!o.status.success());
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let e = run(&[
        "floquet", "--blade", "nm80", "--wind", "8", "--shear", "0.2",
    ]);
    assert!(e.contains("hub height"), "{e}");
    let e = run(&["floquet", "--blade", "nm80"]);
    assert!(e.contains("--wind"), "{e}");
    let e = run(&[
        "floquet",
        "--blade",
        "nm80",
        "--wind",
        "8",
        "--crossflow",
        "x",
    ]);
    assert!(e.contains("not a number"), "{e}");
    let e = run(&["floquet", "--blade", "no-such-blade", "--wind", "8"]);
    assert!(e.contains("neither a built-in blade"), "{e}");
    // wind from beside or behind the rotor: outside BEM in yaw
    let e = run(&["floquet", "--blade", "nm80", "--wind", "8", "--yaw", "95"]);
    assert!(e.contains("yaw") && e.contains("60°"), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
}
