//! `rotorsid linearize --rotor ... --mbc` end to end: the fixed-frame modes
//! of the 3-blade rotor and their JSON.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rotorsid");

/// The NREL 5-MW rotor at 8 m/s, 9 rpm, pitch 0, frozen wake: the JSON has
/// each family's BW, collective and FW mode; the isotropic rotor's cyclic
/// pair is the rotating eigenvalue ∓ iΩ and its collective the rotating
/// eigenvalue itself, to solver precision (1e-9 relative; the JSON numbers
/// round-trip exactly).
#[test]
fn nrel5mw_rotor_mbc_modes_are_the_blade_modes_shifted_by_the_rotor_speed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rotor.json");
    let o = Command::new(BIN)
        .args([
            "linearize",
            "--rotor",
            "nrel5mw",
            "--wind",
            "8",
            "--rotor-speed",
            "9",
            "--pitch",
            "0",
            "--mbc",
            "--json",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("1st flap BW"), "{stdout}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["kind"], "rotor-mbc-linearization");
    assert_eq!(v["n_blades"], 3);
    assert!((v["rotor_speed_rpm"].as_f64().unwrap() - 9.0).abs() < 1e-12);
    let omega = 9.0 * std::f64::consts::PI / 30.0;
    let modes = v["modes"].as_array().unwrap();
    let find = |label: &str| {
        modes
            .iter()
            .find(|m| m["label"] == label)
            .unwrap_or_else(|| panic!("no mode `{label}` in {modes:?}"))
    };
    let eig = |m: &serde_json::Value| {
        let e = m["eigenvalue"].as_array().unwrap();
        (e[0].as_f64().unwrap(), e[1].as_f64().unwrap())
    };
    let rotating = v["rotating_modes"].as_array().unwrap();
    for (family, blade_label) in [
        ("1st flap", "1st flap"),
        ("1st edge", "1st lag"),
        ("2nd flap", "2nd flap"),
    ] {
        let r = rotating.iter().find(|m| m["label"] == blade_label).unwrap();
        let (re, im) = eig(r);
        let tol = 1e-9 * re.hypot(im);
        let (bw, co, fw) = (
            find(&format!("{family} BW")),
            find(&format!("{family} collective")),
            find(&format!("{family} FW")),
        );
        for (m, want, dir) in [(bw, im - omega, -1.0), (co, im, 0.0), (fw, im + omega, 1.0)] {
            let (mre, mim) = eig(m);
            assert!(
                (mre - re).abs() < tol && (mim - want).abs() < tol,
                "{}: {:?} against ({re}, {want})",
                m["label"],
                (mre, mim)
            );
            let wd = m["whirl_direction"].as_f64().unwrap();
            assert!(
                (wd - dir).abs() < 1e-6,
                "{}: whirl direction {wd}",
                m["label"]
            );
        }
    }
    // the shapes are over the multi-blade coordinates the document names
    let n_states = v["states"].as_array().unwrap().len();
    assert_eq!(n_states, 2 * 3 * 15);
    assert_eq!(modes[0]["shape"].as_array().unwrap().len(), n_states);
}

/// `--rotor` without `--mbc`, and a rotor that is neither built in nor a
/// file, are refused with a message naming the flag or the name.
#[test]
fn linearize_rotor_refuses_without_mbc_and_unknown_rotors() {
    let o = Command::new(BIN)
        .args(["linearize", "--rotor", "nm80", "--wind", "10"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--mbc"), "{e}");
    let o = Command::new(BIN)
        .args([
            "linearize",
            "--rotor",
            "no-such-rotor",
            "--wind",
            "10",
            "--mbc",
        ])
        .output()
        .unwrap();
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("no-such-rotor"), "{e}");
}

/// The single blade's unsteady sections and single-blade induction
/// feedback are not in the rotor's state layout: `--rotor` refuses them
/// with a one-line error naming the flag (before, a longer blade state or a
/// panic in the derivative).
#[test]
fn rotor_refuses_unsteady_sections_and_single_feedback() {
    for (flag, value) in [("--unsteady", "on"), ("--induction-feedback", "single")] {
        let o = Command::new(BIN)
            .args([
                "linearize",
                "--rotor",
                "nm80",
                flag,
                value,
                "--wind",
                "10",
                "--mbc",
            ])
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{flag} {value}: {e}");
        assert!(e.contains(&format!("{flag} {value}")), "{e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    }
}
