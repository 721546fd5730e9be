//! `rotorsid analyze` end to end on a tiny case (one wind speed, a 2 s
//! frozen-wake decay at a small amplitude): the files it promises exist and
//! their content is sane — the records' columns and finite values, the
//! summary's identification read back, the periodic flap–lag rotor's
//! Figs. 14–15 with their reconstruction VAF.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rotorsid");

/// The number in `text` after the first `prefix` (up to the next character
/// that cannot be part of a number).
fn number_after(text: &str, prefix: &str) -> Option<f64> {
    let i = text.find(prefix)? + prefix.len();
    let rest = &text[i..];
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
        .unwrap_or(rest.len());
    rest[..end].parse().ok()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `analyze` at 7 m/s, frozen wake, the reference's single record of `duration` s.
fn tiny_analyze(duration: &str) -> Command {
    let mut cmd = Command::new(BIN);
    cmd.args(["analyze", "--winds", "7", "--wake", "frozen"])
        .args(["--duration", duration, "--excitation", "reference"]);
    cmd
}

/// The default records (Parquet) hold the same bits as `--records csv`,
/// both read back by capture's one reader (the route `identify` takes), and
/// are several times smaller. Without `--hinge-points` the records hold
/// the same leading channels (q, q̇, a, a′, thrust, power) to the bit and
/// none of the hinge-point positions.
#[test]
fn parquet_records_hold_the_csv_records_bits() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str], out: &Path| {
        let mut cmd = tiny_analyze("1");
        cmd.args(["--threads", "1", "--quiet"])
            .arg("--no-plots")
            .args(args)
            .arg("--out")
            .arg(out);
        let r = cmd.output().unwrap();
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    };
    let (a, b, c) = (
        dir.path().join("pq"),
        dir.path().join("csv"),
        dir.path().join("default"),
    );
    run(&["--hinge-points"], &a);
    run(&["--hinge-points", "--records", "csv"], &b);
    run(&[], &c);
    let short = rotorsid_capture::read_record(&c.join("records/decay_7ms.parquet")).unwrap();
    let pq_path = a.join("records/decay_7ms.parquet");
    let csv_path = b.join("records/decay_7ms.csv");
    let pq = rotorsid_capture::read_record(&pq_path).unwrap();
    let csv = rotorsid_capture::read_record(&csv_path).unwrap();
    assert_eq!(pq.channels(), csv.channels());
    assert_eq!(pq.dt().to_bits(), csv.dt().to_bits());
    assert_eq!(pq.metadata, csv.metadata);
    let bits = |r: &rotorsid_capture::Record| -> Vec<u64> {
        r.as_slice().iter().map(|v| v.to_bits()).collect()
    };
    assert_eq!(bits(&pq), bits(&csv));
    // the default record: the leading channels of the full one, no positions
    let (ns, nl) = (short.n_channels(), pq.n_channels());
    assert_eq!(ns, 2 * 15 + 4, "{:?}", short.channels());
    assert_eq!(short.channels(), &pq.channels()[..ns]);
    assert!(
        pq.channels()[ns..]
            .iter()
            .all(|c| c.unit.as_deref() == Some("m"))
    );
    assert_eq!(short.n_samples(), pq.n_samples());
    for (k, row) in short.as_slice().chunks(ns).enumerate() {
        let full = &pq.as_slice()[k * nl..][..ns];
        assert!(
            row.iter()
                .zip(full)
                .all(|(x, y)| x.to_bits() == y.to_bits())
        );
    }
    let size = |p: &Path| std::fs::metadata(p).unwrap().len();
    assert!(
        3 * size(&pq_path) < size(&csv_path),
        "{} vs {} bytes",
        size(&pq_path),
        size(&csv_path)
    );
}

#[test]
fn analyze_writes_records_summary_and_the_periodic_rotor_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    // the reference's single record: the pinned record checks below
    let run = tiny_analyze("2")
        .args(["--records", "csv"])
        .args([
            "--amplitude-scale",
            "0.01",
            "--threads",
            "1",
            "--modes",
            "3",
        ])
        .arg("--quiet")
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let n_dof = 15;

    // the record: time, q1..q15, qd1..qd15, a, a_prime, thrust, power (no
    // hinge-point positions without `--hinge-points`); 2 s at 2 kHz; every
    // value finite
    let csv = read(&out.join("records/decay_7ms.csv"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let names: Vec<&str> = header
        .iter()
        .map(|h| h.split(" [").next().unwrap())
        .collect();
    assert_eq!(names[0], "time");
    for i in 1..=n_dof {
        assert!(names.contains(&format!("q{i}").as_str()), "{header:?}");
        assert!(names.contains(&format!("qd{i}").as_str()), "{header:?}");
    }
    for c in ["a", "a_prime", "thrust", "power"] {
        assert!(names.contains(&c), "{c} missing: {header:?}");
    }
    assert!(header.contains(&"q1 [rad]") && header.contains(&"thrust [N]"));
    assert!(!names.iter().any(|n| n.ends_with("_x")), "{header:?}");
    assert_eq!(header.len(), 1 + 2 * n_dof + 4);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 4001, "2 s at 2 kHz, both ends");
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len(), "row {k}");
        assert!(r.iter().all(|v| v.is_finite()), "row {k}: {r:?}");
    }
    // the decay starts from the perturbed state (steady values subtracted):
    // the hinges are displaced, at rest
    let (iq1, iqd1) = (1, 1 + n_dof);
    assert!(
        rows[0][iq1] != 0.0 && rows[0][iqd1] == 0.0,
        "{:?}",
        &rows[0][..4]
    );
    assert!((rows[1][0] - 5e-4).abs() < 1e-12, "sample interval");
    // its sidecar
    let side: serde_json::Value =
        serde_json::from_str(&read(&out.join("records/decay_7ms.json"))).unwrap();
    assert_eq!(side["n_samples"], 4001);
    assert_eq!(side["metadata"]["wind_speed_m_s"], 7.0);
    assert_eq!(side["metadata"]["steady_state_subtracted"], true);

    // the summary read back: at amplitude scale 0.01 the responses are
    // linear, so the identified model reproduces every hinge (the issue:
    // VAF above 99.9 %), and the modes are labelled
    let summary: serde_json::Value =
        serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    let p = &summary["operating_points"][0];
    assert_eq!(p["wind_speed_m_s"], 7.0);
    let vaf = p["vaf_percent"].as_object().unwrap();
    for i in 1..=n_dof {
        let v = vaf[&format!("q{i}")].as_f64().unwrap();
        assert!(v >= 99.9, "q{i}: VAF {v}");
    }
    let cond = p["condition_number"].as_f64().unwrap();
    assert!(cond.is_finite() && cond > 1.0, "{cond}");
    let modes = p["modes"].as_array().unwrap();
    assert_eq!(modes[0]["label"], "1st flap");
    for m in modes {
        let f = m["exact"]["frequency_hz"].as_f64().unwrap();
        assert!(f.is_finite() && f > 0.0, "{m}");
    }
    let campbell = read(&out.join("campbell.csv"));
    assert!(campbell.starts_with(
        "blade,wake,induction,amplitude_scale,wind_speed_m_s,rotor_speed_rpm,pitch_deg,mode,\
         label,f_identified_hz,zeta_identified_percent,f_exact_hz,zeta_exact_percent,"
    ));
    assert!(campbell.lines().count() > modes.len().min(3), "{campbell}");
    // the operating point as in summary.json, ζ in percent as in the table
    let row: Vec<&str> = campbell.lines().nth(1).unwrap().split(',').collect();
    // to the last bit (both written shortest round-trip, read back exactly:
    // the workspace's serde_json parses with `float_roundtrip`)
    let field = |i: usize| row[i].parse::<f64>().unwrap();
    let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
    assert!(
        same(field(5), p["rotor_speed_rpm"].as_f64().unwrap()),
        "{row:?}"
    );
    assert!(same(field(6), p["pitch_deg"].as_f64().unwrap()), "{row:?}");
    assert_eq!(row[7], modes[0]["track"].to_string());
    let zeta = modes[0]["exact"]["damping_ratio"].as_f64().unwrap();
    assert!(same(field(12), 100.0 * zeta), "{row:?}");

    // Figs. 14–15: the periodic flap–lag rotor, PNG and SVG, titled with
    // the reconstruction VAF, axes with units, a legend
    for (stem, what) in [
        ("fig14_flaplag_flap", "flap β"),
        ("fig15_flaplag_lag", "lag ζ"),
    ] {
        let png = std::fs::read(out.join(format!("{stem}.png"))).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{stem}");
        let svg = read(&out.join(format!("{stem}.svg")));
        assert!(
            svg.contains(&format!("Periodic flap–lag rotor: {what}")),
            "{stem}"
        );
        for label in [
            "azimuth ψ / 2π [revolutions]",
            "simulated (RK4)",
            "reconstructed",
        ] {
            assert!(svg.contains(label), "{stem}: no `{label}`");
        }
        let v = number_after(&svg, "reconstructed (VAF ").unwrap();
        assert!(v >= 99.9, "{stem}: reconstruction VAF {v}");
    }
    // ... and the numbers behind them: reconstruction VAF and the
    // identified spectral radius against the exact monodromy (issue 7: 1e-4)
    let fl: serde_json::Value = serde_json::from_str(&read(&out.join("flaplag.json"))).unwrap();
    for ch in ["beta", "zeta"] {
        let v = fl["reconstruction_vaf_percent"][ch].as_f64().unwrap();
        assert!(v >= 99.9, "flaplag.json: {ch} reconstruction VAF {v}");
    }
    let rho = &fl["spectral_radius"];
    let (id, ex) = (
        rho["identified"].as_f64().unwrap(),
        rho["exact"].as_f64().unwrap(),
    );
    assert!(
        (id - ex).abs() <= 1e-4,
        "spectral radius {id} vs exact {ex}"
    );
    // no temporary files left behind
    for e in std::fs::read_dir(&out).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(!name.contains(".tmp"), "{name}");
    }
}
