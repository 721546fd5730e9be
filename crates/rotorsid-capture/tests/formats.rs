//! Other tools' files: OpenFAST `.out`/`.outb` (every FileID, written here in
//! `WrBinFAST`'s layout), HAWC2 `.sel` + `.dat` (ASCII and binary with scale
//! factors), `read_record`'s choice of format, and located errors.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use proptest::prelude::*;
use rotorsid_capture::*;

fn data_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// The analytic channels of `tests/data/nrel5mw_decay.out` (SOURCES.md).
fn decay_channels(t: f64) -> [f64; 5] {
    let (w, z) = (2.0 * PI * 0.7, 0.05);
    let env = (-z * w * t).exp();
    [
        8.0,
        0.0,
        12.1 + 0.1 * (2.0 * PI * 0.2 * t).sin(),
        2.0 * env * (w * t).cos(),
        0.3 * env * (w * t).sin(),
    ]
}

#[test]
fn an_openfast_text_output_reads_with_its_title_names_units_and_rounded_times() {
    let path = data_file("nrel5mw_decay.out");
    let r = read_record(&path).unwrap();
    assert_eq!(
        r.channel_names(),
        ["Wind1VelX", "BldPitch1", "RotSpeed", "TipDxc1", "TipDyc1"]
    );
    let units: Vec<_> = r.channels().iter().map(|c| c.unit.as_deref()).collect();
    assert_eq!(
        units,
        [Some("m/s"), Some("deg"), Some("rpm"), Some("m"), Some("m")]
    );
    assert_eq!(r.n_samples(), 400);
    // Times printed to 4 decimals: dt from the first and last, both exact in
    // 4 decimals (0 and 2.4938 for 399 · 0.00625 = 2.49375): within 1e-4/399.
    assert!(
        (r.dt() - 0.00625).abs() <= 0.5e-4 / 399.0 + 1e-15,
        "{}",
        r.dt()
    );
    assert_eq!(r.t0(), 0.0);
    // Every value within half the last digit of ES10.3E2 (4 significant digits).
    for k in 0..r.n_samples() {
        let exact = decay_channels(k as f64 * 0.00625);
        for (j, (&v, &x)) in r.sample(k).iter().zip(&exact).enumerate() {
            assert!(
                (v - x).abs() <= 5e-4 * x.abs() + 1e-300,
                "sample {k} channel {j}: {v} vs {x}"
            );
        }
    }
    assert_eq!(detect_format(&path, b""), Format::OpenFastOut);
    // The generic reader reads the same file the same way.
    let bytes = std::fs::read(&path).unwrap();
    let g = parse_delimited(&bytes, None, &CsvParams::default()).unwrap();
    assert_eq!(g.as_slice(), r.as_slice());
    assert_eq!(g.channels(), r.channels());
}

/// Channel scale and offset as `WrBinFAST` computes them (f32): the range
/// maps onto the full int16 range.
fn int16_scaling(col: &[f64]) -> (f32, f32) {
    let (lo, hi) = col
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let range = if hi > lo { (hi - lo) as f32 } else { 1.0 };
    let scl = 65535.0f32 / range;
    let off = -32768.0f32 - lo as f32 * scl;
    (scl, off)
}

/// An OpenFAST binary output in `WrBinFAST`'s layout (little-endian), for
/// `file_id` 1–4; `data` is sample-major without the time.
fn write_outb(file_id: i16, names: &[&str], units: &[&str], t: &[f64], data: &[f64]) -> Vec<u8> {
    let n_ch = names.len() - 1;
    let nt = t.len();
    let longest = names
        .iter()
        .chain(units)
        .map(|s| s.len())
        .max()
        .unwrap_or(1);
    let len_name = if file_id == 4 { longest } else { 10 };
    let mut b = Vec::new();
    b.extend_from_slice(&file_id.to_le_bytes());
    if file_id == 4 {
        b.extend_from_slice(&(len_name as i16).to_le_bytes());
    }
    b.extend_from_slice(&(n_ch as i32).to_le_bytes());
    b.extend_from_slice(&(nt as i32).to_le_bytes());
    // Time: scale and offset of an int32 time (FileID 1), else first and step.
    let (t_scl, t_off) = (1.0 / (t[1] - t[0]) * 16.0, -t[0] * 16.0 / (t[1] - t[0]));
    if file_id == 1 {
        b.extend_from_slice(&t_scl.to_le_bytes());
        b.extend_from_slice(&t_off.to_le_bytes());
    } else {
        b.extend_from_slice(&t[0].to_le_bytes());
        b.extend_from_slice(&(t[1] - t[0]).to_le_bytes());
    }
    let scaling: Vec<(f32, f32)> = (0..n_ch)
        .map(|j| {
            int16_scaling(
                &data
                    .iter()
                    .skip(j)
                    .step_by(n_ch)
                    .copied()
                    .collect::<Vec<_>>(),
            )
        })
        .collect();
    if file_id != 3 {
        for s in &scaling {
            b.extend_from_slice(&s.0.to_le_bytes());
        }
        for s in &scaling {
            b.extend_from_slice(&s.1.to_le_bytes());
        }
    }
    let desc = b"Description from the FAST input file: test";
    b.extend_from_slice(&(desc.len() as i32).to_le_bytes());
    b.extend_from_slice(desc);
    for s in names.iter().chain(units) {
        let mut f = s.as_bytes().to_vec();
        f.resize(len_name, b' ');
        b.extend_from_slice(&f);
    }
    if file_id == 1 {
        for &tk in t {
            b.extend_from_slice(&((t_scl * tk + t_off).round() as i32).to_le_bytes());
        }
    }
    for (i, &x) in data.iter().enumerate() {
        if file_id == 3 {
            b.extend_from_slice(&x.to_le_bytes());
        } else {
            let (s, o) = scaling[i % n_ch];
            let p = (s as f64 * x + o as f64).round().clamp(-32768.0, 32767.0) as i16;
            b.extend_from_slice(&p.to_le_bytes());
        }
    }
    b
}

#[test]
fn openfast_binary_outputs_of_every_file_id_round_trip() {
    let names = ["Time", "TipDxc1", "RootMyc1_long_name", "Const"];
    let units = ["(s)", "(m)", "(kN-m)", "(-)"];
    let (dt, t0) = (0.0125, 30.0);
    let t: Vec<f64> = (0..500).map(|k| t0 + k as f64 * dt).collect();
    let mut data = Vec::new();
    for &tk in &t {
        data.extend_from_slice(&[
            3.0 * (2.0 * PI * 0.9 * tk).cos(),
            -1.2e4 + 800.0 * (2.0 * PI * 2.3 * tk).sin(),
            7.0,
        ]);
    }
    let dir = tempfile::tempdir().unwrap();
    for id in 1..=4i16 {
        let bytes = write_outb(id, &names, &units, &t, &data);
        let path = dir.path().join(format!("id{id}.outb"));
        std::fs::write(&path, &bytes).unwrap();
        let r = read_record(&path).unwrap_or_else(|e| panic!("FileID {id}: {e}"));
        let want_names: Vec<&str> = if id == 4 {
            names[1..].to_vec()
        } else {
            // 10 characters per name: OpenFAST truncates longer names.
            vec!["TipDxc1", "RootMyc1_l", "Const"]
        };
        assert_eq!(r.channel_names(), want_names, "FileID {id}");
        assert_eq!(r.channels()[1].unit.as_deref(), Some("kN-m"));
        assert_eq!(r.n_samples(), 500);
        // Time: exact (FileID 2–4 store t0 and dt), or to 1/(2 TimeScl) per time.
        let t_res = if id == 1 { 0.5 * dt / 16.0 } else { 0.0 };
        assert!(
            (r.t0() - t0).abs() <= t_res + 1e-12,
            "FileID {id}: t0 {}",
            r.t0()
        );
        assert!(
            (r.dt() - dt).abs() <= 2.0 * t_res / 499.0 + 1e-15,
            "FileID {id}: dt {}",
            r.dt()
        );
        for k in 0..500 {
            for j in 0..3 {
                let x = data[k * 3 + j];
                let v = r.sample(k)[j];
                if id == 3 {
                    assert_eq!(v, x, "FileID 3 is uncompressed");
                } else {
                    // Half a count of the int16 packing, plus the f32 rounding
                    // of the offset (|ColOff| < 2^16·(1 + |min|·scale), 2^-24 relative).
                    let (s, o) =
                        int16_scaling(&data.iter().skip(j).step_by(3).copied().collect::<Vec<_>>());
                    let tol = (0.5 + (o.abs() as f64 + 65536.0) * 2f64.powi(-23)) / s as f64;
                    assert!(
                        (v - x).abs() <= tol,
                        "FileID {id} sample {k} ch {j}: {v} vs {x} (tol {tol})"
                    );
                }
            }
        }
        assert_eq!(
            r.metadata["description"],
            serde_json::json!("Description from the FAST input file: test")
        );
        // Content detection without the extension.
        assert_eq!(
            detect_format(Path::new("x.bin"), &bytes),
            Format::OpenFastOutb
        );
    }
}

#[test]
fn broken_openfast_binaries_are_located_errors() {
    let t: Vec<f64> = (0..10).map(|k| k as f64 * 0.1).collect();
    let data: Vec<f64> = (0..10).map(|k| k as f64).collect();
    let good = write_outb(2, &["Time", "x"], &["(s)", "(m)"], &t, &data);
    // Cut anywhere: an error naming the byte where the file ends, never a panic.
    for cut in [0, 1, 3, 9, 20, 40, good.len() - 1] {
        let e = parse_openfast_outb(
            &good[..cut],
            Some(Path::new("a.outb")),
            &CsvParams::default(),
        )
        .unwrap_err();
        assert!(matches!(e, Error::Binary { .. }), "cut {cut}: {e}");
        assert!(e.to_string().starts_with("a.outb: byte "), "{e}");
    }
    let mut bad = good.clone();
    bad[0] = 7;
    let e = parse_openfast_outb(&bad, None, &CsvParams::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "<input>: byte 0: FileID 7 is not an OpenFAST binary output (1, 2, 3 or 4)"
    );
    // FileID 1 with a skipped time step: names the sample.
    let mut t1 = t.clone();
    t1[6] += 0.1;
    let b = write_outb(1, &["Time", "x"], &["(s)", "(m)"], &t1, &data);
    let e = parse_openfast_outb(&b, None, &CsvParams::default()).unwrap_err();
    assert!(matches!(e, Error::OffGridTime { .. }), "{e}");
    assert_eq!(e.location().map(|l| l.line), Some(7), "{e}");
}

/// A HAWC2 `.sel` file in HAWC2's layout (fixed columns, scale factors for
/// binary data).
fn write_sel(
    n_scans: usize,
    duration: f64,
    channels: &[(&str, &str, &str)],
    scale: Option<&[f64]>,
) -> String {
    let rule = "_".repeat(120);
    let mut s = String::new();
    s.push_str(&format!("{rule}\n  Version ID : HAWC2MB 12.9\n"));
    s.push_str(&format!(
        "{:>70}\n{:>70}\n",
        "Time : 12:00:00", "Date : 17:12.2026"
    ));
    s.push_str(&format!(
        "{rule}\n  Result file : ./res/decay.dat\n{rule}\n"
    ));
    s.push_str("   Scans    Channels    Time [sec]      Format\n");
    let format = if scale.is_some() { "BINARY" } else { "ASCII" };
    s.push_str(&format!(
        "{n_scans:>9}{:>12}{duration:>14.3}{format:>13}\n\n",
        channels.len()
    ));
    s.push_str(&format!("  Channel   Variable Descriptions\n  {rule}\n"));
    for (i, (name, unit, desc)) in channels.iter().enumerate() {
        s.push_str(&format!("{:>9}   {name:<31}{unit:<11}{desc}\n", i + 1));
    }
    s.push_str(&format!("{rule}\n"));
    if let Some(scale) = scale {
        s.push_str("Scale factors:\n");
        for f in scale {
            s.push_str(&format!("  {f:.5E}\n"));
        }
    }
    s
}

#[test]
fn hawc2_results_ascii_and_binary_round_trip() {
    let channels = [
        ("Time", "s", "Time"),
        ("bea1 angle", "deg", "shaft_rot angle"),
        ("Tip def x", "m", "blade 1 tip deflection, flapwise"),
    ];
    let (n, dt) = (800, 0.02);
    let rows: Vec<[f64; 3]> = (0..n)
        .map(|k| {
            let t = (k + 1) as f64 * dt;
            [
                t,
                (360.0 * 0.2 * t) % 360.0,
                1.5 * (-0.3 * t).exp() * (2.0 * PI * 0.8 * t).cos(),
            ]
        })
        .collect();
    let dir = tempfile::tempdir().unwrap();
    // ASCII: rows of `{:.6E}` numbers.
    let sel = write_sel(n, n as f64 * dt, &channels, None);
    std::fs::write(dir.path().join("a.sel"), sel).unwrap();
    let dat: String = rows
        .iter()
        .map(|r| format!("  {:.6E}  {:.6E}  {:.6E}\n", r[0], r[1], r[2]))
        .collect();
    std::fs::write(dir.path().join("a.dat"), dat).unwrap();
    // Binary: channel after channel, int16 = round(x / scale), scale = max|x|/32000.
    let scale: Vec<f64> = (0..3)
        .map(|j| rows.iter().map(|r| r[j].abs()).fold(0.0, f64::max) / 32000.0)
        // as printed in the .sel (6 digits), so that writer and reader agree
        .map(|f| format!("{f:.5E}").parse::<f64>().unwrap())
        .collect();
    let sel = write_sel(n, n as f64 * dt, &channels, Some(&scale));
    std::fs::write(dir.path().join("b.sel"), sel).unwrap();
    let mut bin = Vec::new();
    for j in 0..3 {
        for r in &rows {
            bin.extend_from_slice(&((r[j] / scale[j]).round() as i16).to_le_bytes());
        }
    }
    std::fs::write(dir.path().join("b.dat"), bin).unwrap();
    for (name, binary) in [
        ("a.sel", false),
        ("a.dat", false),
        ("b.dat", true),
        ("b.sel", true),
    ] {
        let path = dir.path().join(name);
        assert_eq!(detect_format(&path, b""), Format::Hawc2);
        let r = read_record(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(r.channel_names(), ["bea1 angle", "Tip def x"], "{name}");
        assert_eq!(r.channels()[1].unit.as_deref(), Some("m"));
        assert_eq!(r.n_samples(), n);
        assert!(
            (r.t0() - dt).abs() <= if binary { scale[0] } else { 1e-6 },
            "{name}: t0 {}",
            r.t0()
        );
        assert!(
            (r.dt() - dt).abs() <= 1e-6 * dt + if binary { scale[0] / n as f64 } else { 0.0 },
            "{name}: dt {}",
            r.dt()
        );
        for (k, row) in rows.iter().enumerate() {
            for j in 1..3 {
                let v = r.sample(k)[j - 1];
                // Half a count of the int16 (binary) or half the 7th digit (ASCII).
                let tol = if binary {
                    0.5 * scale[j] * (1.0 + 1e-12)
                } else {
                    5e-7 * row[j].abs() + 1e-300
                };
                assert!(
                    (v - row[j]).abs() <= tol,
                    "{name} sample {k} ch {j}: {v} vs {}",
                    row[j]
                );
            }
        }
    }
    // A malformed line 9 names the line and field.
    std::fs::write(
        dir.path().join("c.sel"),
        write_sel(n, 16.0, &channels, None).replace("ASCII", "HDF5"),
    )
    .unwrap();
    std::fs::write(dir.path().join("c.dat"), "").unwrap();
    let e = read_record(&dir.path().join("c.sel")).unwrap_err();
    assert!(
        e.to_string()
            .ends_with("c.sel:9:4: format `hdf5` is neither ASCII nor BINARY"),
        "{e}"
    );
    // A binary .dat of the wrong size names the byte.
    std::fs::write(dir.path().join("b.dat"), [0u8; 10]).unwrap();
    let e = read_record(&dir.path().join("b.sel")).unwrap_err();
    assert!(matches!(e, Error::Binary { offset: 10, .. }), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, .. ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic_any_reader(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let p = CsvParams::default();
        let _ = parse_openfast_outb(&bytes, None, &p);
        let _ = parse_openfast_out(&bytes, None, &p);
        if let Ok(sel) = parse_hawc2_sel(&bytes, None) {
            let _ = parse_hawc2_dat(&bytes, None, &sel, &p);
        }
    }

    #[test]
    fn cut_or_flipped_binaries_never_panic(cut in 0usize..200, flip in 0usize..200, byte in any::<u8>()) {
        let t: Vec<f64> = (0..8).map(|k| k as f64 * 0.5).collect();
        let data: Vec<f64> = (0..16).map(|k| k as f64).collect();
        for id in 1..=4 {
            let mut b = write_outb(id, &["Time", "x", "y"], &["(s)", "(m)", "(m)"], &t, &data);
            if flip < b.len() { b[flip] = byte; }
            b.truncate(cut.max(1).min(b.len()));
            let _ = parse_openfast_outb(&b, None, &CsvParams::default());
        }
    }
}
