//! Polar readers, validation errors, interpolation, Viterna extension and blending.

use std::f64::consts::PI;

use rotorsid_aero::{
    Error, Interpolation, Polar, RotorBuilder, RotorSpec, SectionAirfoil, SectionSpec,
    ViternaParams, blend, builtin, viterna_extend,
};

const NAMES: [&str; 8] = [
    "Cylinder1",
    "Cylinder2",
    "DU40_A17",
    "DU35_A17",
    "DU30_A17",
    "DU25_A17",
    "DU21_A17",
    "NACA64_A17",
];

fn repo_file(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

#[test]
fn aerodyn_dat_and_csv_readers_give_identical_nrel_tables() {
    // two independent readers of the same numbers (the CSVs were written from the .dat files)
    for name in NAMES {
        let dat =
            Polar::read_file(&repo_file(&format!("data/nrel5mw/Airfoils/{name}.dat"))).unwrap();
        let csv = Polar::read_file(&repo_file(&format!("data/nrel5mw/polars/{name}.csv"))).unwrap();
        assert_eq!(dat.alpha(), csv.alpha(), "{name}: alpha");
        assert_eq!(dat.cl(), csv.cl(), "{name}: cl");
        assert_eq!(dat.cd(), csv.cd(), "{name}: cd");
        assert_eq!(dat.cm(), csv.cm(), "{name}: cm");
        assert!(dat.covers_full_circle(1e-9), "{name} covers ±180°");
    }
    // the files really have CRLF line ends, and a table count we can check
    let raw = std::fs::read_to_string(repo_file("data/nrel5mw/Airfoils/DU21_A17.dat")).unwrap();
    assert!(raw.contains("\r\n"), "the original keeps CRLF");
    let du21 = Polar::from_aerodyn_str(&raw, "DU21_A17.dat").unwrap();
    assert_eq!(du21.alpha().len(), 142);
    let p = builtin::nrel5mw_polars().unwrap();
    assert_eq!(p[6].cl(), du21.cl());
}

#[test]
fn csv_reader_accepts_crlf_comments_and_any_column_order() {
    let text = "# a comment\r\ncm,alpha_deg,cd,cl\r\n0.0,-180,0.1,0\r\n\r\n-0.1,0,0.01,0.5\r\n0,180,0.1,0\r\n";
    let p = Polar::from_csv_str(text, "t.csv").unwrap();
    assert_eq!(p.alpha().len(), 3);
    assert_eq!(p.cl()[1], 0.5);
    assert_eq!(p.cm()[1], -0.1);
    assert!((p.alpha()[2] - PI).abs() < 1e-15);
}

#[test]
fn csv_reader_reads_quoted_fields_like_plain_ones_and_locates_errors_under_quotes() {
    let plain = "alpha_deg,cl,cd,cm\n-10,-0.5,0.02,0\n0,0.1,0.01,-0.05\n10,1.1,0.03,-0.1\n";
    let quoted = "\"alpha_deg\",\"cl\",\"cd\",\"cm\",\"note, with a comma\"\r\n  # indented comment\r\n\"-10\",-0.5,0.02,0,\"a\"\r\n0,\"0.1\",0.01,-0.05,\"b\"\"c\"\r\n10,1.1,\"0.03\",-0.1,\r\n";
    let a = Polar::from_csv_str(plain, "p.csv").unwrap();
    let b = Polar::from_csv_str(quoted, "q.csv").unwrap();
    assert_eq!(
        (a.alpha(), a.cl(), a.cd(), a.cm()),
        (b.alpha(), b.cl(), b.cd(), b.cm())
    );
    // A field that spans two lines inside quotes: the next row's line is counted right.
    let e = expect_err(Polar::from_csv_str(
        "alpha_deg,cl,cd,cm,note\n0,0,0,0,\"two\nlines\"\n1,zz,0,0,x\n",
        "f.csv",
    ));
    assert!(
        matches!(e, Error::Parse { line: 4, ref field, .. } if field == "cl"),
        "{e}"
    );
}

fn expect_err(r: Result<Polar, Error>) -> Error {
    match r {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

#[test]
fn malformed_polar_files_give_every_error_kind_with_file_and_line() {
    // not increasing: line 4 repeats 0 deg
    let e = expect_err(Polar::from_csv_str(
        "alpha_deg,cl,cd,cm\n-10,0,0,0\n0,0,0,0\n0,1,0,0\n",
        "f.csv",
    ));
    assert!(
        matches!(e, Error::NotIncreasing { line: 4, ref source_name, .. } if source_name == "f.csv"),
        "{e}"
    );
    assert!(e.to_string().starts_with("f.csv:4:"), "{e}");
    // non-finite
    let e = expect_err(Polar::from_csv_str(
        "alpha_deg,cl,cd,cm\n0,NaN,0,0\n1,0,0,0\n",
        "f.csv",
    ));
    assert!(
        matches!(e, Error::NonFinite { line: 2, ref column, .. } if column == "cl"),
        "{e}"
    );
    let e = expect_err(Polar::from_csv_str(
        "alpha_deg,cl,cd,cm\n0,0,inf,0\n1,0,0,0\n",
        "f.csv",
    ));
    assert!(
        matches!(e, Error::NonFinite { line: 2, ref column, .. } if column == "cd"),
        "{e}"
    );
    // missing column in the header and in a row
    let e = expect_err(Polar::from_csv_str("alpha_deg,cl,cd\n0,0,0\n", "f.csv"));
    assert!(
        matches!(e, Error::MissingColumn { line: 1, ref column, .. } if column == "cm"),
        "{e}"
    );
    let e = expect_err(Polar::from_csv_str(
        "alpha_deg,cl,cd,cm\n0,0,0,0\n1,0,0\n",
        "f.csv",
    ));
    assert!(
        matches!(e, Error::MissingColumn { line: 3, ref column, .. } if column == "cm"),
        "{e}"
    );
    // unparsable text
    let e = expect_err(Polar::from_csv_str(
        "alpha_deg,cl,cd,cm\n0,0,0,0\n1,x1,0,0\n",
        "f.csv",
    ));
    assert!(
        matches!(e, Error::Parse { line: 3, ref text, .. } if text == "x1"),
        "{e}"
    );
    // too few rows, empty file
    let e = expect_err(Polar::from_csv_str(
        "alpha_deg,cl,cd,cm\n0,0,0,0\n",
        "f.csv",
    ));
    assert!(matches!(e, Error::TooFewRows { n_rows: 1, .. }), "{e}");
    let e = expect_err(Polar::from_csv_str("", "f.csv"));
    assert!(matches!(e, Error::MissingColumn { .. }), "{e}");
    // AeroDyn: no NumAlf, bad NumAlf, truncated table, short row
    let e = expect_err(Polar::from_aerodyn_str("! header\r\n 0.75 Re\r\n", "f.dat"));
    assert!(
        matches!(e, Error::MissingKey { ref key, .. } if key == "NumAlf"),
        "{e}"
    );
    let e = expect_err(Polar::from_aerodyn_str(
        "! h\r\n  x3  NumAlf ! n\r\n",
        "f.dat",
    ));
    assert!(
        matches!(e, Error::Parse { line: 2, ref field, .. } if field == "NumAlf"),
        "{e}"
    );
    let e = expect_err(Polar::from_aerodyn_str(
        "! h\r\n 3 NumAlf\r\n! a cl cd cm\r\n -180 0 0.5 0\r\n 0 0 0.5 0\r\n",
        "f.dat",
    ));
    assert!(
        matches!(
            e,
            Error::Truncated {
                expected: 3,
                found: 2,
                ..
            }
        ),
        "{e}"
    );
    let e = expect_err(Polar::from_aerodyn_str(
        "! h\r\n 2 NumAlf\r\n -180 0 0.5\r\n 180 0 0.5 0\r\n",
        "f.dat",
    ));
    assert!(
        matches!(e, Error::MissingColumn { line: 3, ref column, .. } if column == "cm"),
        "{e}"
    );
    let e = expect_err(Polar::from_aerodyn_str(
        "! h\r\n 2 NumAlf\r\n 10 0 0.5 0\r\n 5 0 0.5 0\r\n",
        "f.dat",
    ));
    assert!(matches!(e, Error::NotIncreasing { line: 4, .. }), "{e}");
    // missing file
    let e = expect_err(Polar::read_file(std::path::Path::new("/nonexistent/x.csv")));
    assert!(matches!(e, Error::Io { .. }), "{e}");
    // a table that does not cover the needed range is refused by the rotor builder
    let short = Polar::from_csv_str(
        "alpha_deg,cl,cd,cm\n-10,-0.8,0.01,0\n15,1.4,0.02,-0.05\n",
        "s.csv",
    )
    .unwrap();
    let r = RotorBuilder::new(spec(), Interpolation::Linear)
        .airfoil(short.clone())
        .section(section(5.0, SectionAirfoil::Index(0)))
        .build();
    assert!(matches!(r, Err(Error::RangeNotCovered { .. })), "{r:?}");
    // ... and Viterna cannot start beyond 90°
    let wide = Polar::from_csv_str(
        "alpha_deg,cl,cd,cm\n-10,-0.8,0.01,0\n95,0.1,1.2,-0.3\n",
        "w.csv",
    )
    .unwrap();
    let r = viterna_extend(&wide, &viterna());
    assert!(matches!(r, Err(Error::CannotExtend { .. })), "{r:?}");
}

fn spec() -> RotorSpec {
    RotorSpec {
        n_blades: 3,
        hub_radius: 1.0,
        tip_radius: 10.0,
        cone: 0.0,
        tilt: 0.0,
        air_density: 1.225,
        hub_height: None,
    }
}

fn section(radius: f64, airfoil: SectionAirfoil) -> SectionSpec {
    SectionSpec {
        radius,
        chord: 1.0,
        twist: 0.0,
        airfoil,
        aero_centre: 0.25,
        load_point: 0.25,
    }
}

fn viterna() -> ViternaParams {
    ViternaParams {
        cd_max: 1.11 + 0.018 * 10.0,
        cl_reverse_factor: 0.7,
        step: 2f64.to_radians(),
        coverage_tolerance: 1e-9,
    }
}

#[test]
fn linear_interpolation_is_exact_at_nodes_and_midpoints() {
    let p = builtin::nrel5mw_polars().unwrap().remove(7);
    for k in 0..p.alpha().len() - 1 {
        let c = p.eval(p.alpha()[k], Interpolation::Linear);
        assert_eq!(c.cl, p.cl()[k]);
        let mid = 0.5 * (p.alpha()[k] + p.alpha()[k + 1]);
        let c = p.eval(mid, Interpolation::Linear);
        assert!((c.cd - 0.5 * (p.cd()[k] + p.cd()[k + 1])).abs() < 1e-12);
    }
    // wrapping: α + 2π is α (up to the rounding of α + 2π − 2π)
    let a = 0.1;
    let (c0, c1) = (
        p.eval(a, Interpolation::Linear),
        p.eval(a + 2.0 * PI, Interpolation::Linear),
    );
    assert!((c0.cl - c1.cl).abs() < 1e-12 && (c0.cd - c1.cd).abs() < 1e-12);
}

#[test]
fn smooth_interpolation_hits_nodes_is_c1_and_does_not_overshoot() {
    let p = builtin::nrel5mw_polars().unwrap().remove(7);
    let n = p.alpha().len();
    for k in 1..n - 1 {
        let x = p.alpha()[k];
        let c = p.eval(x, Interpolation::Smooth);
        assert!((c.cl - p.cl()[k]).abs() < 1e-12, "node {k}");
        // C1: one-sided difference quotients agree to O(h) (h = 1e-7 rad)
        let h = 1e-7;
        let left = (c.cl - p.eval(x - h, Interpolation::Smooth).cl) / h;
        let right = (p.eval(x + h, Interpolation::Smooth).cl - c.cl) / h;
        assert!(
            (left - right).abs() < 1e-4 * (1.0 + left.abs()),
            "slope jump at node {k}: {left} vs {right}"
        );
        // monotone data stays within the neighbouring values (no overshoot)
        let (y0, y1) = (p.cl()[k], p.cl()[k + 1]);
        for j in 1..10 {
            let xx = x + (p.alpha()[k + 1] - x) * j as f64 / 10.0;
            let y = p.eval(xx, Interpolation::Smooth).cl;
            assert!(
                y >= y0.min(y1) - 1e-12 && y <= y0.max(y1) + 1e-12,
                "overshoot in interval {k}"
            );
        }
    }
}

#[test]
fn viterna_extension_is_continuous_and_has_flat_plate_values_at_90_degrees() {
    let short = Polar::from_csv_str(
        "alpha_deg,cl,cd,cm\n-12,-0.7,0.02,0.01\n0,0.4,0.008,-0.08\n14,1.3,0.03,-0.06\n",
        "s.csv",
    )
    .unwrap();
    let p = viterna_extend(&short, &viterna()).unwrap();
    assert!(p.covers_full_circle(1e-9));
    let cdmax = viterna().cd_max;
    let c90 = p.eval(90f64.to_radians(), Interpolation::Linear);
    // cl(90°) = (cd_max/2) sin 180° + A2 cos²90°/sin 90° = 0, cd(90°) = cd_max + B2 cos 90° = cd_max
    assert!(c90.cl.abs() < 1e-9, "cl(90) = {}", c90.cl);
    assert!((c90.cd - cdmax).abs() < 1e-9, "cd(90) = {}", c90.cd);
    let cm90 = p.eval(-90f64.to_radians(), Interpolation::Linear);
    assert!((cm90.cd - cdmax).abs() < 1e-9);
    // continuous at the stall points: the first generated row beyond 14° is close to the table end
    let k = p
        .alpha()
        .iter()
        .position(|&a| a > 14f64.to_radians() + 1e-9)
        .unwrap();
    assert!((p.cl()[k] - 1.3).abs() < 0.1 && (p.cd()[k] - 0.03).abs() < 0.1);
    assert!((p.eval(PI - 1e-9, Interpolation::Linear).cl).abs() < 1e-6);
    // the table part is unchanged
    let c = p.eval(0.0, Interpolation::Linear);
    assert_eq!((c.cl, c.cd, c.cm), (0.4, 0.008, -0.08));
    // a covered table is returned as it is
    let full = builtin::nrel5mw_polars().unwrap().remove(3);
    assert_eq!(viterna_extend(&full, &viterna()).unwrap(), full);
}

#[test]
fn thickness_interpolation_blends_the_bracketing_airfoils() {
    let a = Polar::from_csv_str(
        "alpha_deg,cl,cd,cm\n-180,0,0.1,0\n0,0.4,0.01,-0.1\n180,0,0.1,0\n",
        "a",
    )
    .unwrap()
    .with_thickness(0.2);
    let b = Polar::from_csv_str(
        "alpha_deg,cl,cd,cm\n-180,0,0.2,0\n10,1.0,0.03,-0.05\n180,0,0.2,0\n",
        "b",
    )
    .unwrap()
    .with_thickness(0.3);
    let model = RotorBuilder::new(spec(), Interpolation::Linear)
        .airfoil(a.clone())
        .airfoil(b.clone())
        .section(section(2.0, SectionAirfoil::Thickness(0.1)))
        .section(section(3.0, SectionAirfoil::Thickness(0.225)))
        .section(section(4.0, SectionAirfoil::Thickness(0.4)))
        .build()
        .unwrap();
    assert_eq!(model.sections()[0].polar, 0, "clamped to the thinnest");
    assert_eq!(model.sections()[2].polar, 1, "clamped to the thickest");
    let mid = model.section_polar(1);
    assert!((mid.thickness().unwrap() - 0.225).abs() < 1e-12);
    for x in [-2.0, 0.0, 0.1, 0.17, 1.0] {
        let (ca, cb, cm) = (
            a.eval(x, Interpolation::Linear),
            b.eval(x, Interpolation::Linear),
            mid.eval(x, Interpolation::Linear),
        );
        assert!(
            (cm.cl - (0.75 * ca.cl + 0.25 * cb.cl)).abs() < 1e-12,
            "alpha {x}"
        );
    }
    let half = blend(&a, &b, 0.0);
    assert_eq!(
        half.eval(0.05, Interpolation::Linear),
        a.eval(0.05, Interpolation::Linear)
    );
}

/// The hinted evaluation picks the same table interval as the bisection of
/// `eval` whatever the hint (stale, neighbouring, out of range), so the
/// coefficients are equal bit for bit: angles on and between table rows,
/// at both ends, beyond the table (periodic gap) and wrapped.
#[test]
fn hinted_polar_evaluation_equals_eval_bit_for_bit() {
    // A deterministic pseudo-random walk (a 64-bit LCG): no dependency needed.
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let n = 40;
    let alpha: Vec<f64> = (0..n)
        .map(|i| -2.5 + 5.0 * i as f64 / (n - 1) as f64)
        .collect();
    let cl: Vec<f64> = alpha.iter().map(|a| (2.0 * a).sin()).collect();
    let cd: Vec<f64> = alpha.iter().map(|a| 0.01 + a * a).collect();
    let cm: Vec<f64> = alpha.iter().map(|a| -0.1 * a.cos()).collect();
    let polar = Polar::new("walk", alpha.clone(), cl, cd, cm).unwrap();
    let mut probes: Vec<f64> = alpha.clone();
    probes.extend([-PI, PI - 1e-15, 3.0, -3.0, 7.0, -9.5, 2.5, -2.5]);
    let mut x = 0.0;
    for _ in 0..4000 {
        // small steps (the hint's use) and occasional jumps
        x += if uniform() < 0.9 {
            0.05 * (uniform() - 0.5)
        } else {
            6.0 * (uniform() - 0.5)
        };
        probes.push(x);
    }
    for interp in [Interpolation::Linear, Interpolation::Smooth] {
        let mut hint = 0;
        for (i, &a) in probes.iter().enumerate() {
            if i % 97 == 0 {
                hint = (uniform() * 100.0) as usize; // any hint, even out of range
            }
            let want = polar.eval(a, interp);
            let got = polar.eval_hinted(a, interp, &mut hint);
            for (g, w) in [(got.cl, want.cl), (got.cd, want.cd), (got.cm, want.cm)] {
                assert_eq!(g.to_bits(), w.to_bits(), "alpha {a}, {interp:?}");
            }
        }
    }
}

/// `fast_atan2` against the library `atan2`: within 2 ulp of the result in
/// every quadrant, over ratios from 1e-12 to 1e12 and magnitudes from 1e-6
/// to 1e6 (the polynomial's stated accuracy is below one ulp; the quotient
/// y/x and π − z add at most one more), and exactly the library on the axes.
#[test]
fn fast_atan2_is_within_two_ulp_of_the_library() {
    use rotorsid_aero::polar::fast_atan2;
    let mut state: u64 = 12345;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut worst_ulps: f64 = 0.0;
    for k in 0..400_000 {
        let (y, x) = if k < 200_000 {
            let mag = 10f64.powf(12.0 * (uniform() - 0.5));
            let ratio = 10f64.powf(24.0 * (uniform() - 0.5));
            let sy = if uniform() < 0.5 { -1.0 } else { 1.0 };
            let sx = if uniform() < 0.5 { -1.0 } else { 1.0 };
            (sy * mag * ratio.sqrt(), sx * mag / ratio.sqrt())
        } else {
            // inflow-like: U_n in (−20, 80) m/s, U_t in (−5, 90) m/s
            (100.0 * uniform() - 20.0, 95.0 * uniform() - 5.0)
        };
        let want = y.atan2(x);
        let got = fast_atan2(y, x);
        let ulp = f64::EPSILON * want.abs().max(f64::MIN_POSITIVE);
        let ulps = (got - want).abs() / ulp;
        worst_ulps = worst_ulps.max(ulps);
        assert!(
            ulps <= 2.0,
            "atan2({y:e}, {x:e}): {got:e} vs {want:e} ({ulps} ulp)"
        );
    }
    for (y, x) in [
        (0.0, 1.0),
        (0.0, -1.0),
        (-0.0, -1.0),
        (1.0, 0.0),
        (-1.0, 0.0),
        (0.0, 0.0),
        (f64::INFINITY, 1.0),
        (1.0, f64::NEG_INFINITY),
    ] {
        assert_eq!(
            fast_atan2(y, x).to_bits(),
            y.atan2(x).to_bits(),
            "({y}, {x})"
        );
    }
    assert!(fast_atan2(f64::NAN, 1.0).is_nan());
    eprintln!("fast_atan2: worst {worst_ulps} ulp");
}
