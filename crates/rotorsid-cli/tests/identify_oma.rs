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
    // as written, and again with the channels as a glob pattern and the
    // record decimated by 2 (160 → 80 Hz; the 0.7 Hz pole is deep in the
    // filter's passband, ripple 3e-4, so the same tolerances hold)
    for extra in [
        &["--channels", "TipDxc1,TipDyc1"][..],
        &["--channels", "TipD?c1", "--decimate", "2"][..],
    ] {
        let v = era_on_openfast_sample(extra);
        let channels: Vec<&str> = v["channels"]
            .as_array()
            .map(|a| a.iter().filter_map(|c| c.as_str()).collect())
            .unwrap_or_default();
        assert_eq!(channels, ["TipDxc1", "TipDyc1"], "{extra:?}: {v}");
        let modes = v["modes"].as_array().unwrap();
        assert_eq!(modes.len(), 1, "{v}");
        let (zeta, f0) = (0.05_f64, 0.7_f64);
        let f_exact = f0 * (1.0 + zeta * zeta).sqrt();
        let zeta_exact = zeta / (1.0 + zeta * zeta).sqrt();
        let f = modes[0]["frequency_hz"].as_f64().unwrap();
        let z = modes[0]["damping_ratio"].as_f64().unwrap();
        assert!(
            (f / f_exact - 1.0).abs() < 1e-3,
            "{extra:?}: f {f} against {f_exact}"
        );
        assert!(
            (z / zeta_exact - 1.0).abs() < 1e-2,
            "{extra:?}: ζ {z} against {zeta_exact}"
        );
    }
}

const OPENFAST_SAMPLE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../rotorsid-capture/tests/data/nrel5mw_decay.out"
);

/// `rotorsid identify` of the OpenFAST sample by ERA at order 2 with `extra`.
fn era_command(extra: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args([
        "identify",
        OPENFAST_SAMPLE,
        "--method",
        "era",
        "--order",
        "2",
    ])
    .args(extra);
    c
}

/// `identify` of the OpenFAST sample by ERA at order 2 with `extra`
/// options: its JSON document.
fn era_on_openfast_sample(extra: &[&str]) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("of.json");
    let o = era_command(extra)
        .arg("--json")
        .arg(&json)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap()
}

/// Preprocessing options that contradict each other or cannot apply are
/// refused with the option named.
#[test]
fn bad_preprocessing_options_are_refused() {
    for (extra, needle) in [
        (&["--decimate", "1"][..], "--decimate 1"),
        (&["--remove-mean", "--detrend", "linear"][..], "choose one"),
        (&["--channels", "NoSuch*"][..], "NoSuch*"),
    ] {
        let o = era_command(extra).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(needle),
            "{extra:?}: {err}"
        );
    }
}

/// An isotropic 3-blade rotor, one flap DOF per blade (rotating frame
/// 1.0 Hz, ζ = 3 %) at 12.1 rpm, written as an OpenFAST text `.out` file
/// (`Time`, `Azimuth` in degrees wrapped to [0, 360), `OoPDefl1..3`, and a
/// constant wind channel). Its fixed-frame modes are known exactly: the
/// collective at `λ_r`, the backward and forward whirl at `λ_r ∓ iΩ` (Bir
/// 2008; rotorsid-mbc's doctest). The blade signals are built here from
/// the fixed-frame decay, `q_b = z₀ + z_c cos ψ_b + z_s sin ψ_b`,
/// `ψ_b = ψ + 2π b/3`, independently of the crate's transform; the
/// forward whirl is `(z_c, z_s) ∝ e^{σt}(cos ω t, sin ω t)`, the backward
/// `(cos ω t, −sin ω t)`. `--blades` + `--azimuth` transform to
/// `OoPDefl_coll|cos|sin` (the degrees detected from the unit line) and
/// ERA at order 6 returns the three fixed-frame modes exactly (1e-6, the
/// issue's noise-free bound; the file carries 11 digits), labelled
/// `OoPDefl BW`, `OoPDefl collective`, `OoPDefl FW` in frequency order.
/// Without a unit the azimuth is refused with the flag that settles it.
#[test]
fn era_with_blades_and_azimuth_finds_the_fixed_frame_modes_of_an_isotropic_rotor() {
    use std::f64::consts::TAU;
    use std::fmt::Write as _;
    let (f_r, zeta_r) = (1.0_f64, 0.03_f64);
    let omega = 12.1 * TAU / 60.0; // rotor speed [rad/s]
    let w_r = TAU * f_r;
    let sigma = zeta_r * w_r;
    let w_d = w_r * (1.0 - zeta_r * zeta_r).sqrt();
    let (w_bw, w_fw) = (w_d - omega, w_d + omega);
    let exact = |w: f64| {
        let abs = (sigma * sigma + w * w).sqrt();
        (abs / TAU, sigma / abs)
    };
    let want = [
        (exact(w_bw), "OoPDefl BW"),
        (exact(w_d), "OoPDefl collective"),
        (exact(w_fw), "OoPDefl FW"),
    ];
    let (dt, n) = (0.02, 1500);
    let write = |unit: &str| {
        let mut s = String::from("Synthetic isotropic rotor (rotorsid test)\n\n\n");
        s += "Time\tWind1VelX\tAzimuth\tOoPDefl1\tOoPDefl2\tOoPDefl3\n";
        let _ = writeln!(s, "(s)\t(m/s)\t{unit}\t(m)\t(m)\t(m)");
        for k in 0..n {
            let t = k as f64 * dt;
            let e = (-sigma * t).exp();
            let z0 = 0.8 * e * (w_d * t + 0.3).cos();
            let zc = e * (0.5 * (w_bw * t).cos() + 0.7 * (w_fw * t + 1.0).cos());
            let zs = e * (-0.5 * (w_bw * t).sin() + 0.7 * (w_fw * t + 1.0).sin());
            let psi = 0.4 + omega * t;
            let _ = write!(
                s,
                "{t:.4}\t8.0\t{:.10e}",
                psi.to_degrees().rem_euclid(360.0)
            );
            for b in 0..3 {
                let pb = psi + TAU * b as f64 / 3.0;
                let _ = write!(s, "\t{:.10e}", z0 + zc * pb.cos() + zs * pb.sin());
            }
            s.push('\n');
        }
        s
    };
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("rotor.out");
    std::fs::write(&file, write("(deg)")).unwrap();
    let json = dir.path().join("rotor.json");
    let o = Command::new(BIN)
        .arg("identify")
        .arg(&file)
        .args(["--method", "era", "--blades", "OoPDefl1,OoPDefl2,OoPDefl3"])
        .args(["--azimuth", "Azimuth", "--order", "6", "--bootstrap", "0"])
        .arg("--json")
        .arg(&json)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        stdout.contains("azimuth `Azimuth` in deg (from the channel unit)"),
        "{stdout}"
    );
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(
        v["channels"],
        serde_json::json!(["OoPDefl_coll", "OoPDefl_cos", "OoPDefl_sin"])
    );
    assert_eq!(v["multi_blade"]["azimuth_unit"], "deg");
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 3, "{v}");
    for (m, ((f, z), label)) in modes.iter().zip(want) {
        let fm = m["frequency_hz"].as_f64().unwrap();
        let zm = m["damping_ratio"].as_f64().unwrap();
        assert!((fm / f - 1.0).abs() < 1e-6, "{label}: f {fm} against {f}");
        assert!((zm / z - 1.0).abs() < 1e-6, "{label}: ζ {zm} against {z}");
        assert_eq!(m["label"], label, "{m}");
    }

    std::fs::write(&file, write("(-)")).unwrap();
    let o = Command::new(BIN)
        .arg("identify")
        .arg(&file)
        .args([
            "--method",
            "era",
            "--blades",
            "flap=OoPDefl1,OoPDefl2,OoPDefl3",
        ])
        .args(["--azimuth", "Azimuth", "--order", "6"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        err.contains("azimuth channel `Azimuth`") && err.contains("--azimuth-unit deg|rad"),
        "{err}"
    );
}
