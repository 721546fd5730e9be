//! The blade TOML file: the NREL 5-MW blade from its OpenFAST files, and
//! every error kind with its file, line and field (never a panic).

use std::path::{Path, PathBuf};

use rotorsid_blade::file::{parse_blade, parse_sections_csv, read_blade_file};
use rotorsid_blade::{
    Blade, Error, STRUCTURE_CSV_HEADER, Schedule, parse_structure_csv, read_beamdyn_blade,
    read_elastodyn_blade, table_from_openfast,
};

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

/// The NREL 5-MW blade file without its sections (paths relative to
/// `data/nrel5mw`).
fn head() -> String {
    let mut s = String::from(
        "name = \"nrel5mw-from-files\"\nair_density = 1.225\n\n[rotor]\nblades = 3\nhub_radius = 1.5\ntip_radius = 63.0\ncone_deg = 0.0\n\n[structure]\nelastodyn = \"NRELOffshrBsline5MW_Blade.dat\"\nbeamdyn = \"NRELOffshrBsline5MW_BeamDyn_Blade.dat\"\nmass_factor = 1.0074341\ndamping_percent = 0.477465\n\n[schedule]\ntip_speed_ratio = 7.55\nrated_rpm = 12.1\nfine_pitch_deg = 0.0\nrated_power_w = 5.29661e6\n",
    );
    for a in AIRFOILS {
        s.push_str(&format!(
            "\n[[polar]]\nname = \"{a}\"\nfile = \"Airfoils/{a}\"\nformat = \"aerodyn\"\n"
        ));
    }
    s
}

/// A valid NREL 5-MW blade file referencing the repository's OpenFAST files
/// (inline `[[section]]` tables).
fn nrel_file() -> String {
    inline_file()
}

/// The NREL 5-MW blade file (the ElastoDyn + BeamDyn pair, mass factor
/// 1.0074341) gives the built-in blade's mass (the catalogue's factor
/// 17,740/16,845/1.04536 to 8 digits, relative 1.7e-7) and the aerodynamic
/// rotor of
/// `rotorsid_aero::builtin::nrel5mw`: the same sections and the same
/// scheduled power at 8 m/s. (The catalogue's tests compare the standstill
/// frequencies of the two structures.)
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
    // the catalogue's table: the same files, the full-precision factor
    let data = |f: &str| std::fs::read_to_string(data().join(f)).unwrap();
    let ed = read_elastodyn_blade(&data("NRELOffshrBsline5MW_Blade.dat"), "ed").unwrap();
    let bd = read_beamdyn_blade(&data("NRELOffshrBsline5MW_BeamDyn_Blade.dat"), "bd").unwrap();
    let direct =
        table_from_openfast(&ed, &bd, 61.5, 17_740.0 / 16_845.0 / 1.04536, "nrel").unwrap();
    let m = b.structure.mass_integrals().mass_kg;
    let want = direct.mass_integrals().mass_kg;
    assert!((m / want - 1.0).abs() < 1e-6, "{m} kg vs {want} kg");
    let aero = rotorsid_aero::builtin::nrel5mw(rotorsid_aero::Interpolation::Smooth).unwrap();
    assert_eq!(b.aero.n_sections(), aero.n_sections());
    let rule = Schedule::Rule {
        tip_speed_ratio: 7.55,
        rated_rotor_speed: 12.1 * std::f64::consts::PI / 30.0,
        fine_pitch: 0.0,
        rated_power: 5.296_61e6,
    };
    assert_eq!(b.schedule, rule);
    let s = b.schedule.at(&b.aero, 8.0).unwrap();
    let t = rule.at(&aero, 8.0).unwrap();
    assert!((s.power / t.power - 1.0).abs() < 1e-12);
}

fn parse(text: &str) -> Result<Blade, Error> {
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
    // ElastoDyn's 0.477465 % as a ratio; absent, the blade is undamped
    assert_eq!(b.structural_damping, 0.477465 / 100.0);
    let undamped = parse(&nrel_file().replace("damping_percent = 0.477465\n", "")).unwrap();
    assert_eq!(undamped.structural_damping, 0.0);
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
            "damping_percent = 0.477465",
            "damping_percent = 100.0",
            "structure.damping_percent",
            "damping_percent",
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
            "",
            "colour",
        ),
        (
            "air_density = 1.225",
            "air_density = \"thick\"",
            "",
            "air_density",
        ),
        // a syntax error: the file, not a field (`field `toml`` before)
        ("[rotor]", "[rotor", "", "[rotor"),
    ];
    for (from, to, field, needle) in cases {
        assert!(good.contains(from), "fixture lacks `{from}`");
        let bad = good.replacen(from, to, 1);
        let e = parse(&bad).unwrap_err();
        let (line, f) = located(&e);
        assert_eq!(f, field, "{from} -> {to}: {e}");
        if !needle.is_empty() && field != "section" && field != "schedule" && !field.is_empty() {
            let needle_line = line_of(&bad, needle.lines().next().unwrap());
            assert_eq!(line, needle_line, "{from} -> {to}: {e}");
        }
        assert!(line >= 1 && e.to_string().starts_with("test.toml:"), "{e}");
        // a syntax error names no field (`field `toml`` before)
        let names_field = e
            .to_string()
            .starts_with(&format!("test.toml:{line}: field `"));
        assert_eq!(names_field, !field.is_empty(), "{e}");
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
    let short =
        format!("{STRUCTURE_CSV_HEADER}\n0,100,1e9,2e9,1e8,1,2\n38.8,100,1e9,2e9,1e8,1,2\n");
    let e = Blade::new(
        "mixed",
        parse_structure_csv(&short, "short.csv").unwrap(),
        b.aero.clone(),
        b.schedule.clone(),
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

// The sections CSV: a round trip against inline `[[section]]` tables (the
// NREL 5-MW blade from its OpenFAST files) and every error kind with its
// file, line, field and column.

/// (radius [m], chord [m], twist [deg], airfoil) of the NREL 5-MW
/// sections, as the repository's `blade_aero.csv` gives them.
fn nrel_sections() -> Vec<(String, String, String, &'static str)> {
    let csv = std::fs::read_to_string(data().join("blade_aero.csv")).unwrap();
    csv.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').map(str::trim).collect();
            let span: f64 = f[0].parse().unwrap();
            let id: usize = f[3].parse().unwrap();
            (
                format!("{}", 1.5 + span),
                f[2].to_string(),
                f[1].to_string(),
                AIRFOILS[id - 1],
            )
        })
        .collect()
}

fn inline_file() -> String {
    let mut s = head();
    for (r, c, t, a) in nrel_sections() {
        s.push_str(&format!(
            "\n[[section]]\nradius = {r}\nchord = {c}\ntwist_deg = {t}\nairfoil = \"{a}\"\n"
        ));
    }
    s
}

/// The same sections as CSV text (columns in the documented order).
fn sections_csv() -> String {
    let mut s =
        String::from("# NREL 5-MW aerodynamic sections\nradius_m,chord_m,twist_deg,airfoil\n");
    for (r, c, t, a) in nrel_sections() {
        s.push_str(&format!("{r},{c},{t},{a}\n"));
    }
    s
}

/// A blade file `blade.toml` in a temporary directory whose sections
/// come from `csv` written there as `sections.csv`; the other paths
/// point into the repository.
fn with_csv(toml_extra: &str, csv: &str) -> (tempfile::TempDir, PathBuf, Result<Blade, Error>) {
    let dir = tempfile::tempdir().unwrap();
    let d = data().display().to_string();
    let text = head()
        .replace("\"NREL", &format!("\"{d}/NREL"))
        .replace("\"Airfoils/", &format!("\"{d}/Airfoils/"))
        .replacen(
            "air_density = 1.225\n",
            &format!("air_density = 1.225\nsections = \"sections.csv\"\n{toml_extra}"),
            1,
        );
    let path = dir.path().join("blade.toml");
    std::fs::write(&path, text).unwrap();
    std::fs::write(dir.path().join("sections.csv"), csv).unwrap();
    let r = read_blade_file(&path);
    (dir, path, r)
}

#[test]
fn the_same_blade_inline_and_from_a_sections_csv_is_the_same_model() {
    let inline = parse_blade(&inline_file(), "inline.toml", &data()).unwrap();
    let (_dir, _, csv) = with_csv("", &sections_csv());
    let csv = csv.unwrap();
    assert_eq!(csv.aero.n_sections(), 19);
    assert_eq!(inline.aero.sections(), csv.aero.sections());
    assert_eq!(inline.aero.polars(), csv.aero.polars());
    assert_eq!(inline.aero.spec(), csv.aero.spec());
    assert_eq!(inline.structure, csv.structure);
    assert_eq!(inline.schedule, csv.schedule);
    // and the same physics, bit for bit: the scheduled operating point at 9 m/s
    let a = inline.schedule.at(&inline.aero, 9.0).unwrap();
    let b = csv.schedule.at(&csv.aero, 9.0).unwrap();
    assert_eq!(a, b);
    // columns in another order, quoted names, CRLF line ends, a
    // thickness column left empty: the same sections
    let mut shuffled = String::from("airfoil,thickness,twist_deg,radius_m,chord_m\r\n");
    for (r, c, t, a) in nrel_sections() {
        shuffled.push_str(&format!("\"{a}\",,{t},{r},{c}\r\n"));
    }
    let (_dir, _, s) = with_csv("", &shuffled);
    assert_eq!(s.unwrap().aero.sections(), inline.aero.sections());
}

#[test]
fn sections_by_thickness_from_csv() {
    // polars with a thickness, sections by thickness: the same blend
    // as the inline `thickness = ...`
    // only polars with a thickness (every builder polar needs one then)
    let h = head();
    let cut = h.find("\n[[polar]]").unwrap();
    let thick = format!(
        "{}\n[[polar]]\nname = \"DU21_A17.dat\"\nfile = \"Airfoils/DU21_A17.dat\"\nformat = \"aerodyn\"\nthickness = 0.21\n\n[[polar]]\nname = \"DU25_A17.dat\"\nfile = \"Airfoils/DU25_A17.dat\"\nformat = \"aerodyn\"\nthickness = 0.25\n",
        &h[..cut]
    );
    let inline = format!(
        "{thick}\n[[section]]\nradius = 30.0\nchord = 3.0\ntwist_deg = 5.0\nthickness = 0.23\n\n[[section]]\nradius = 40.0\nchord = 2.5\ntwist_deg = 3.0\nairfoil = \"DU21_A17.dat\"\n"
    );
    let a = parse_blade(&inline, "inline.toml", &data()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("s.csv"),
        "radius_m,chord_m,twist_deg,airfoil,thickness\n30.0,3.0,5.0,,0.23\n40.0,2.5,3.0,DU21_A17.dat,\n",
    )
    .unwrap();
    let d = data().display().to_string();
    let via_csv = thick
        .replace("\"NREL", &format!("\"{d}/NREL"))
        .replace("\"Airfoils/", &format!("\"{d}/Airfoils/"))
        .replacen(
            "air_density = 1.225\n",
            "air_density = 1.225\nsections = \"s.csv\"\n",
            1,
        );
    let b = parse_blade(&via_csv, "csv.toml", dir.path()).unwrap();
    assert_eq!(a.aero.sections(), b.aero.sections());
    assert_eq!(a.aero.polars(), b.aero.polars());
}

/// (file ends with, line, field, rule contains) of a Parse error.
fn located_csv(e: &Error) -> (String, usize, String, String) {
    match e {
        Error::Parse {
            file,
            line,
            field,
            rule,
        } => (file.clone(), *line, field.clone(), rule.clone()),
        other => panic!("not a located error: {other}"),
    }
}

#[test]
fn every_sections_csv_error_names_file_line_field_and_column() {
    let good = sections_csv();
    // line 2 is the header, line 3 the first section, line 5 the third
    let lines: Vec<&str> = good.lines().collect();
    let replace_line = |k: usize, with: &str| {
        let mut l = lines.clone();
        l[k - 1] = with;
        l.join("\n")
    };
    // (csv text, line, field, rule must contain)
    let cases: Vec<(String, usize, &str, &str)> = vec![
        (String::new(), 1, "header", "empty"),
        ("# only a comment\n".into(), 1, "header", "empty"),
        (
            replace_line(2, "radius_m,chord_m,twist_deg,airfoil,colour"),
            2,
            "header",
            "column 5: unknown column `colour`",
        ),
        (
            replace_line(2, "radius_m,chord_m,twist_deg,airfoil,chord_m"),
            2,
            "header",
            "column 5: column `chord_m` appears twice",
        ),
        (
            replace_line(2, "radius_m,twist_deg,airfoil"),
            2,
            "header",
            "missing column `chord_m`",
        ),
        (
            replace_line(2, "radius_m,chord_m,twist_deg"),
            2,
            "header",
            "missing column `airfoil`",
        ),
        (
            replace_line(5, "4.1833,3.854,13.308"),
            5,
            "row",
            "expected 4 values, found 3",
        ),
        (
            replace_line(5, "4.1833,wide,13.308,Cylinder1.dat"),
            5,
            "chord_m",
            "column 2: `wide` is not a finite number",
        ),
        (
            replace_line(5, "4.1833,3.854,,Cylinder1.dat"),
            5,
            "twist_deg",
            "column 3: is empty",
        ),
        (
            replace_line(5, "NaN,3.854,13.308,Cylinder1.dat"),
            5,
            "radius_m",
            "column 1: `NaN` is not a finite number",
        ),
        (
            replace_line(5, "4.1833,3.854,1e999,Cylinder1.dat"),
            5,
            "twist_deg",
            "not a finite number",
        ),
        (
            replace_line(5, "4.1833,3.854,13.308,"),
            5,
            "airfoil",
            "column 4: give exactly one of `airfoil` and `thickness`",
        ),
        // checked against the rotor and polars, still located in the CSV
        (
            replace_line(5, "2.0,3.854,13.308,Cylinder1.dat"),
            5,
            "radius_m",
            "column 1: 2 m: radii must increase",
        ),
        (
            replace_line(5, "70.0,3.854,13.308,Cylinder1.dat"),
            5,
            "radius_m",
            "lie in [hub_radius, tip_radius] = [1.5, 63]",
        ),
        (
            replace_line(5, "4.1833,-3.854,13.308,Cylinder1.dat"),
            5,
            "chord_m",
            "column 2: must be finite and > 0, got -3.854",
        ),
        (
            replace_line(5, "4.1833,3.854,13.308,NACA00"),
            5,
            "airfoil",
            "column 4: no polar named `NACA00`",
        ),
    ];
    for (csv, line, field, rule) in cases {
        let (_dir, _, r) = with_csv("", &csv);
        let e = r.unwrap_err();
        let (f, l, fd, ru) = located_csv(&e);
        assert!(f.ends_with("sections.csv"), "{e}");
        assert_eq!((l, fd.as_str()), (line, field), "{e}");
        assert!(ru.contains(rule), "`{rule}` not in: {e}");
        assert!(
            e.to_string()
                .contains(&format!("sections.csv:{line}: field `{field}`")),
            "{e}"
        );
    }
    // a thickness column: both cells given, and a non-positive thickness
    let t = "radius_m,chord_m,twist_deg,airfoil,thickness\n2.0,3.0,10.0,Cylinder1.dat,0.3\n3.0,3.0,10.0,Cylinder1.dat,\n";
    let (_d, _, r) = with_csv("", t);
    let (_, l, fd, ru) = located_csv(&r.unwrap_err());
    assert_eq!((l, fd.as_str()), (2, "airfoil"));
    assert!(ru.contains("exactly one"), "{ru}");
    let t = "radius_m,chord_m,twist_deg,thickness\n2.0,3.0,10.0,-0.3\n3.0,3.0,10.0,0.3\n";
    let (_d, _, r) = with_csv("", t);
    let (_, l, fd, ru) = located_csv(&r.unwrap_err());
    assert_eq!((l, fd.as_str()), (2, "thickness"));
    assert!(ru.contains("column 4: must be finite and > 0"), "{ru}");
}

#[test]
fn sections_key_errors_are_located_in_the_blade_file() {
    // (extra toml, csv, field, rule contains); line = the `sections` key
    let good = sections_csv();
    let one_row: String = good.lines().take(3).collect::<Vec<_>>().join("\n");
    let cases = [
        (
            "\n[[section]]\nradius = 2.0\nchord = 3.0\ntwist_deg = 1.0\nairfoil = \"Cylinder1.dat\"\n",
            good.clone(),
            "sections",
            "not both",
        ),
        ("", one_row, "sections", "has 1 section row(s)"),
        // sections by thickness without a polar thickness: the aerodynamic
        // builder refuses, located at the key
        (
            "",
            "radius_m,chord_m,twist_deg,thickness\n2.0,3.0,10.0,0.3\n3.0,3.0,10.0,0.3\n"
                .to_string(),
            "sections",
            "no thickness",
        ),
    ];
    for (extra, csv, field, rule) in cases {
        // a [[section]] table must come after the top-level keys: append it
        let (_dir, path, _) = with_csv("", &csv);
        let mut text = std::fs::read_to_string(&path).unwrap();
        text.push_str(extra);
        std::fs::write(&path, &text).unwrap();
        let e = read_blade_file(&path).unwrap_err();
        let (f, l, fd, ru) = located_csv(&e);
        assert!(f.ends_with("blade.toml"), "{e}");
        let key_line = text
            .lines()
            .position(|l| l.starts_with("sections ="))
            .unwrap()
            + 1;
        assert_eq!((l, fd.as_str()), (key_line, field), "{e}");
        assert!(ru.contains(rule), "`{rule}` not in: {e}");
    }
    // a sections file that does not exist
    let (dir, path, _) = with_csv("", &good);
    std::fs::remove_file(dir.path().join("sections.csv")).unwrap();
    let e = read_blade_file(&path).unwrap_err();
    let (f, l, fd, ru) = located_csv(&e);
    assert!(
        f.ends_with("blade.toml") && l == 3 && fd == "sections",
        "{e}"
    );
    assert!(
        ru.contains("cannot read") && ru.contains("sections.csv"),
        "{e}"
    );
    // no sections at all
    let e = parse_blade(&head(), "t.toml", &data()).unwrap_err();
    assert_eq!(located_csv(&e).2, "section");
}

#[test]
fn arbitrary_sections_csv_bytes_never_panic() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(62);
    let good = sections_csv().into_bytes();
    let mut errors = 0;
    for _ in 0..300 {
        let mut bytes = good.clone();
        for _ in 0..rng.random_range(1..6) {
            let k = rng.random_range(0..bytes.len());
            let pool = b",#\"\n.-e0x ";
            bytes[k] = pool[rng.random_range(0..pool.len())];
        }
        let text = String::from_utf8_lossy(&bytes).to_string();
        // the parser alone (no file system): never a panic
        errors += usize::from(parse_sections_csv(&text, "s.csv").is_err());
    }
    // the mutations do break most files (the test exercises the error paths)
    assert!(errors > 100, "{errors}");
}
