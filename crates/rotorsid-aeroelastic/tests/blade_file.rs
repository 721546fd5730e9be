//! The blade TOML file: the NREL 5-MW blade from its OpenFAST files, and
//! every error kind with its file, line and field (never a panic).

use std::path::{Path, PathBuf};

use rotorsid_aeroelastic::Error;
use rotorsid_aeroelastic::blade::{self, standstill_frequencies};
use rotorsid_aeroelastic::file::{parse_blade, read_blade_file};

fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/nrel5mw")
}

const AIRFOILS: [&str; 8] = [
    "Cylinder1.dat",
    "Cylinder2.dat",
    "DU40_A17.dat",
    "DU35_A17.dat",
    "DU30_A17.dat",
    "DU25_A17.dat",
    "DU21_A17.dat",
    "NACA64_A17.dat",
];

/// A valid NREL 5-MW blade file referencing the repository's OpenFAST files.
fn nrel_file() -> String {
    let mut s = String::from(
        "name = \"nrel5mw-from-files\"\nair_density = 1.225\n\n[rotor]\nblades = 3\nhub_radius = 1.5\ntip_radius = 63.0\ncone_deg = 0.0\n\n[structure]\nelastodyn = \"NRELOffshrBsline5MW_Blade.dat\"\nbeamdyn = \"NRELOffshrBsline5MW_BeamDyn_Blade.dat\"\nmass_factor = 1.0074341\n\n[schedule]\ntip_speed_ratio = 7.55\nrated_rpm = 12.1\nfine_pitch_deg = 0.0\nrated_power_w = 5.29661e6\n",
    );
    for a in AIRFOILS {
        s.push_str(&format!(
            "\n[[polar]]\nname = \"{a}\"\nfile = \"Airfoils/{a}\"\nformat = \"aerodyn\"\n"
        ));
    }
    let csv = std::fs::read_to_string(data().join("blade_aero.csv")).unwrap();
    for l in csv.lines().skip(1) {
        let f: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
        s.push_str(&format!(
            "\n[[section]]\nradius = {}\nchord = {}\ntwist_deg = {}\nairfoil = \"{}\"\n",
            1.5 + f[0],
            f[2],
            f[1],
            AIRFOILS[f[3] as usize - 1]
        ));
    }
    s
}

#[test]
fn nrel5mw_loads_from_its_openfast_files_like_the_builtin() {
    let dir = tempfile::tempdir().unwrap();
    // paths relative to the blade file: write it next to the data
    let text = nrel_file()
        .replace("\"NREL", &format!("\"{}/NREL", data().display()))
        .replace("\"Airfoils/", &format!("\"{}/Airfoils/", data().display()));
    let path = dir.path().join("nrel.toml");
    std::fs::write(&path, text).unwrap();
    let b = read_blade_file(&path).unwrap();
    let builtin = blade::nrel5mw().unwrap();
    // mass factor 1.0074341 = NREL_EXTRA_MASS_FACTOR to 8 digits (relative 1.7e-7)
    let m = b.structure.mass_integrals().mass_kg;
    assert!(
        (m / builtin.structure.mass_integrals().mass_kg - 1.0).abs() < 1e-6,
        "{m} vs {}",
        builtin.structure.mass_integrals().mass_kg
    );
    let f = standstill_frequencies(&b.structure, 1.5, 3).unwrap();
    let g = standstill_frequencies(&builtin.structure, 1.5, 3).unwrap();
    assert!(
        (f.flap_hz / g.flap_hz - 1.0).abs() < 1e-5 && (f.edge_hz / g.edge_hz - 1.0).abs() < 1e-5
    );
    assert_eq!(b.aero.n_sections(), builtin.aero.n_sections());
    let s = b.schedule.at(&b.aero, 8.0).unwrap();
    let t = builtin.schedule.at(&builtin.aero, 8.0).unwrap();
    assert!((s.power / t.power - 1.0).abs() < 1e-12);
}

fn parse(text: &str) -> Result<rotorsid_aeroelastic::blade::Blade, Error> {
    parse_blade(text, "test.toml", &data())
}

/// (line, field) of a Parse error.
fn located(e: &Error) -> (usize, String) {
    match e {
        Error::Parse {
            file, line, field, ..
        } => {
            assert_eq!(file, "test.toml");
            (*line, field.clone())
        }
        other => panic!("not a located error: {other}"),
    }
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).expect(needle) + 1
}

#[test]
fn the_valid_file_parses() {
    let b = parse(&nrel_file()).unwrap();
    assert_eq!(b.name, "nrel5mw-from-files");
}

#[test]
fn every_malformed_field_is_located() {
    let good = nrel_file();
    let cases: Vec<(&str, &str, &str, &str)> = vec![
        // (replace, with, expected field, line needle in the bad text)
        (
            "air_density = 1.225",
            "air_density = -1.0",
            "air_density",
            "air_density",
        ),
        ("blades = 3", "blades = 0", "rotor.blades", "blades"),
        (
            "hub_radius = 1.5",
            "hub_radius = -1.5",
            "rotor.hub_radius",
            "hub_radius",
        ),
        (
            "tip_radius = 63.0",
            "tip_radius = 1.0",
            "rotor.tip_radius",
            "tip_radius",
        ),
        (
            "cone_deg = 0.0",
            "cone_deg = 60.0",
            "rotor.cone_deg",
            "cone_deg",
        ),
        (
            "mass_factor = 1.0074341",
            "mass_factor = 0.0",
            "structure.mass_factor",
            "mass_factor",
        ),
        (
            "elastodyn = \"NRELOffshrBsline5MW_Blade.dat\"",
            "elastodyn = \"missing.dat\"",
            "structure.elastodyn",
            "missing.dat",
        ),
        (
            "tip_speed_ratio = 7.55",
            "tip_speed_ratio = -7.55",
            "schedule.tip_speed_ratio",
            "tip_speed_ratio",
        ),
        ("rated_rpm = 12.1\n", "", "schedule", "[schedule]"),
        (
            "format = \"aerodyn\"",
            "format = \"xfoil\"",
            "polar.format",
            "xfoil",
        ),
        (
            "file = \"Airfoils/Cylinder1.dat\"",
            "file = \"Airfoils/none.dat\"",
            "polar.file",
            "none.dat",
        ),
        (
            "name = \"Cylinder2.dat\"",
            "name = \"Cylinder1.dat\"",
            "polar.name",
            "",
        ),
        (
            "chord = 3.542",
            "chord = -3.542",
            "section.chord",
            "chord = -3.542",
        ),
        (
            "twist_deg = 13.308",
            "twist_deg = nan",
            "section.twist_deg",
            "twist_deg = nan",
        ),
        (
            "radius = 2.8667",
            "radius = 1.0",
            "section.radius",
            "radius = 1.0",
        ),
        (
            "airfoil = \"NACA64_A17.dat\"",
            "airfoil = \"NACA00.dat\"",
            "section.airfoil",
            "NACA00",
        ),
        (
            "airfoil = \"DU21_A17.dat\"",
            "airfoil = \"DU21_A17.dat\"\nthickness = 0.2",
            "section",
            "radius",
        ),
        (
            "air_density = 1.225",
            "air_density = 1.225\ncolour = \"red\"",
            "toml",
            "colour",
        ),
        (
            "air_density = 1.225",
            "air_density = \"thick\"",
            "toml",
            "air_density",
        ),
        ("[rotor]", "[rotor", "toml", "[rotor"),
    ];
    for (from, to, field, needle) in cases {
        assert!(good.contains(from), "fixture lacks `{from}`");
        let bad = good.replacen(from, to, 1);
        let e = parse(&bad).unwrap_err();
        let (line, f) = located(&e);
        assert_eq!(f, field, "{from} -> {to}: {e}");
        if !needle.is_empty() && field != "section" && field != "schedule" && field != "toml" {
            let needle_line = line_of(&bad, needle.lines().next().unwrap());
            assert_eq!(line, needle_line, "{from} -> {to}: {e}");
        }
        assert!(line >= 1 && e.to_string().starts_with("test.toml:"), "{e}");
    }
}

#[test]
fn structure_and_schedule_alternatives_are_checked() {
    let good = nrel_file();
    // neither csv nor the OpenFAST pair
    let bad = good.replacen(
        "beamdyn = \"NRELOffshrBsline5MW_BeamDyn_Blade.dat\"\n",
        "",
        1,
    );
    assert_eq!(located(&parse(&bad).unwrap_err()).1, "structure");
    // a CSV that does not exist
    let bad = good.replacen(
        "elastodyn = \"NRELOffshrBsline5MW_Blade.dat\"\nbeamdyn = \"NRELOffshrBsline5MW_BeamDyn_Blade.dat\"\nmass_factor = 1.0074341",
        "csv = \"nope.csv\"",
        1,
    );
    assert_eq!(located(&parse(&bad).unwrap_err()).1, "structure.csv");
    // a schedule table with decreasing wind speeds
    let bad = good.replacen(
        "tip_speed_ratio = 7.55\nrated_rpm = 12.1\nfine_pitch_deg = 0.0\nrated_power_w = 5.29661e6",
        "points = [[10.0, 12.1, 0.0], [8.0, 10.0, 0.0]]",
        1,
    );
    assert_eq!(located(&parse(&bad).unwrap_err()).1, "schedule.points");
    // a valid table
    let ok = good.replacen(
        "tip_speed_ratio = 7.55\nrated_rpm = 12.1\nfine_pitch_deg = 0.0\nrated_power_w = 5.29661e6",
        "points = [[8.0, 9.2, 0.0], [12.0, 12.1, 4.0]]",
        1,
    );
    let b = parse(&ok).unwrap();
    let p = b.schedule.at(&b.aero, 10.0).unwrap().point;
    assert!((p.pitch.to_degrees() - 2.0).abs() < 1e-12);
    // a structural table of another length than the rotor's blade: a mismatch
    let e = rotorsid_aeroelastic::blade::Blade::new(
        "mixed",
        blade::nm80_structure().unwrap(),
        blade::nrel5mw().unwrap().aero,
        blade::nrel5mw_schedule(),
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::Mismatch { .. }) && e.to_string().contains("mixed"),
        "{e}"
    );
    // no polars, too few sections
    let cut = good.find("\n[[polar]]").unwrap();
    let e = parse(&good[..cut]).unwrap_err();
    assert_eq!(located(&e).1, "polar");
}

#[test]
fn arbitrary_bytes_never_panic() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
    let good = nrel_file();
    for _ in 0..300 {
        let mut bytes = good.clone().into_bytes();
        for _ in 0..rng.random_range(1..8) {
            let k = rng.random_range(0..bytes.len());
            bytes[k] = rng.random_range(32..127);
        }
        let text = String::from_utf8_lossy(&bytes).to_string();
        let _ = parse(&text);
    }
}
