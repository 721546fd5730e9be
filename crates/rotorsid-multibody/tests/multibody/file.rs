//! The TOML model file: a valid file, and every malformed-file error
//! reported with its kind, line and field, never a panic.

use rotorsid_multibody::{Error, parse_model, read_model_file};

const GOOD: &str = r#"gravity = [0.0, 0.0, -9.81]

[hub]
speed_rpm = 10.0
cone_deg = 2.0

[[body]]
name = "upper"
mass = 2.0
com = [0.0, 0.0, 0.5]
inertia = [0.2, 0.2, 0.01]
axis = [0.0, 1.0, 0.0]
position = [0.0, 0.0, 0.3]
stiffness = 100.0
initial_deg = 5.0
[[body.point]]
name = "elbow"
position = [0.0, 0.0, 1.0]

[[body]]
name = "lower"
parent = "upper"
mass = 1.0
com = [0.0, 0.0, 0.5]
inertia = [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.005]]
axis = [1.0, 0.0, 0.0]
position = [0.0, 0.0, 1.0]
stiffness = 0.0
damping = 0.5

[[point]]
name = "root"
position = [0.0, 0.0, 0.0]
"#;

const BEAM: &str = r#"gravity = [0.0, 0.0, 0.0]

[hub]
speed_rpm = 16.2

[beam]
root_radius = 1.0
tip_radius = 10.0
n_elements = 3
dummy_mass_fraction = 1e-6
stations = [
  { radius = 1.0, mass_per_length = 50.0, ei_flap = 1e7, ei_edge = 3e7, gj = 1e6, jx = 2.0, jy = 0.2 },
  { radius = 10.0, mass_per_length = 30.0, ei_flap = 5e6, ei_edge = 1e7, gj = 5e5, jx = 1.0, jy = 0.1 },
]
sections = [ { name = "s5", radius = 5.0 }, { name = "s9", radius = 9.0, offset_x = 0.1 } ]
"#;

#[test]
fn valid_files_build_models() {
    let f = parse_model(GOOD, "good.toml").unwrap();
    assert_eq!(f.model.n_dof(), 2);
    assert_eq!(f.model.points().len(), 2);
    assert!((f.initial_q[0] - 5f64.to_radians()).abs() < 1e-15);
    assert!((f.model.hub().speed - 10.0 * std::f64::consts::PI / 30.0).abs() < 1e-15);
    let b = parse_model(BEAM, "beam.toml").unwrap();
    assert_eq!(b.model.n_dof(), 15);
    let layout = b.beam.unwrap();
    assert_eq!(
        (layout.lag.len(), layout.flap.len(), layout.torsion.len()),
        (6, 6, 3)
    );
    assert!(b.model.point_index("s9").is_some());
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

/// Replace `from` by `to` in GOOD and expect an error located on the line of
/// `to` whose inner error matches `check`.
fn expect(from: &str, to: &str, field: &str, check: impl Fn(&Error) -> bool) {
    assert!(GOOD.contains(from), "{from}");
    let text = GOOD.replacen(from, to, 1);
    let err = parse_model(&text, "bad.toml").unwrap_err();
    let msg = err.to_string();
    assert!(msg.starts_with("bad.toml:"), "{msg}");
    match &err {
        Error::InFile {
            line,
            field: f,
            source,
            ..
        } => {
            // the line where the replacement went (the last line of `to` for
            // multi-line insertions whose error is on the added key)
            let start = GOOD.find(from).unwrap();
            let first = GOOD[..start].matches('\n').count() + 1;
            let last = first + to.matches('\n').count();
            assert!(
                *line == first || *line == last,
                "{msg}: expected line {first}..{last}"
            );
            assert!(f.contains(field), "{msg}");
            assert!(check(source), "{msg}");
        }
        other => panic!("expected InFile, got {other:?}"),
    }
}

#[test]
fn every_validation_error_is_reported_with_its_line() {
    expect("mass = 1.0", "mass = 0.0", "mass", |e| {
        matches!(e, Error::NonPositiveMass { .. })
    });
    expect("mass = 1.0", "mass = nan", "mass", |e| {
        matches!(e, Error::NonFinite { .. })
    });
    expect(
        "inertia = [0.2, 0.2, 0.01]",
        "inertia = [0.2, -0.2, 0.01]",
        "inertia",
        |e| matches!(e, Error::InertiaNotPositiveDefinite { .. }),
    );
    expect(
        "inertia = [0.2, 0.2, 0.01]",
        "inertia = [0.1, 0.1, 0.5]",
        "inertia",
        |e| matches!(e, Error::InertiaTriangleInequality { .. }),
    );
    expect(
        "inertia = [[0.1, 0.0, 0.0]",
        "inertia = [[0.1, 0.02, 0.0]",
        "inertia",
        |e| matches!(e, Error::InertiaNotSymmetric { .. }),
    );
    expect(
        "axis = [1.0, 0.0, 0.0]",
        "axis = [0.0, 0.0, 0.0]",
        "axis",
        |e| matches!(e, Error::ZeroAxis { .. }),
    );
    expect(
        "axis = [1.0, 0.0, 0.0]",
        "axis = [1.0, 1.0, 0.0]",
        "axis",
        |e| matches!(e, Error::NonUnitAxis { .. }),
    );
    expect("stiffness = 100.0", "stiffness = -1.0", "stiffness", |e| {
        matches!(e, Error::NegativeCoefficient { .. })
    });
    expect("damping = 0.5", "damping = -0.5", "damping", |e| {
        matches!(e, Error::NegativeCoefficient { .. })
    });
    expect("parent = \"upper\"", "parent = \"nobody\"", "parent", |e| {
        matches!(e, Error::UnknownParent { .. })
    });
    expect("name = \"lower\"", "name = \"upper\"", "name", |e| {
        matches!(e, Error::DuplicateName { kind: "body", .. })
    });
    // `hub` is the root frame in `parent = "hub"`: a body of that name would
    // make its children silently hang from the root (reserved), and a body
    // needs a name to be a parent or a label.
    for reserved in ["name = \"hub\"", "name = \"\"", "name = \"  \""] {
        expect("name = \"upper\"", reserved, "body.name", |e| {
            matches!(e, Error::InvalidParameter { .. })
        });
    }
    expect("name = \"root\"", "name = \"elbow\"", "name", |e| {
        matches!(e, Error::DuplicateName { kind: "point", .. })
    });
    expect(
        "name = \"root\"",
        "name = \"root\"\nbody = \"ghost\"",
        "body",
        |e| matches!(e, Error::UnknownPointBody { .. }),
    );
    expect(
        "speed_rpm = 10.0",
        "speed_rpm = inf",
        "hub.speed_rpm",
        |e| matches!(e, Error::NonFinite { .. }),
    );
}

#[test]
fn cycles_and_empty_models_are_rejected() {
    let text = GOOD.replacen(
        "name = \"upper\"\nmass",
        "name = \"upper\"\nparent = \"lower\"\nmass",
        1,
    );
    match parse_model(&text, "cyc.toml").unwrap_err() {
        Error::InFile { source, .. } => assert!(matches!(*source, Error::Cycle { .. })),
        e => panic!("{e:?}"),
    }
    match parse_model(
        "gravity = [0.0, 0.0, 0.0]\n[hub]\nspeed_rpm = 0.0\n",
        "empty.toml",
    )
    .unwrap_err()
    {
        Error::InFile { source, .. } => assert!(matches!(*source, Error::EmptyModel)),
        e => panic!("{e:?}"),
    }
}

/// Physics has no silent defaults: gravity, the hub speed and every hinge's
/// stiffness must be written (0 for none); leaving one out is an error that
/// names the missing key.
#[test]
fn missing_physics_keys_are_errors_naming_the_key() {
    for (from, key) in [
        ("gravity = [0.0, 0.0, -9.81]\n", "gravity"),
        ("[hub]\nspeed_rpm = 10.0\ncone_deg = 2.0\n", "hub"),
        ("speed_rpm = 10.0\n", "speed_rpm"),
        ("stiffness = 100.0\n", "stiffness"),
        ("stiffness = 0.0\n", "stiffness"),
    ] {
        assert!(GOOD.contains(from), "{from}");
        let text = GOOD.replacen(from, "", 1);
        match parse_model(&text, "bad.toml").unwrap_err() {
            Error::Parse { message, line, .. } => {
                assert!(
                    message.contains(&format!("missing field `{key}`")),
                    "{message}"
                );
                assert!(line >= 1);
            }
            e => panic!("{key}: {e:?}"),
        }
    }
}

#[test]
fn syntax_type_and_unknown_field_errors_carry_line_and_column() {
    for (from, to) in [
        ("mass = 2.0", "mass = \"heavy\""),
        ("mass = 2.0", "masss = 2.0"),
        (
            "com = [0.0, 0.0, 0.5]\ninertia = [0.2",
            "com = [0.0, 0.0]\ninertia = [0.2",
        ),
        ("speed_rpm = 10.0", "speed_rpm = = 10.0"),
    ] {
        let text = GOOD.replacen(from, to, 1);
        match parse_model(&text, "bad.toml").unwrap_err() {
            Error::Parse { line, column, .. } => {
                let want = line_of(&text, to.lines().next().unwrap());
                assert!(
                    line == want || line == want + 1,
                    "{to}: line {line} vs {want}"
                );
                assert!(column >= 1);
            }
            e => panic!("{to}: {e:?}"),
        }
    }
}

#[test]
fn beam_errors_and_missing_files() {
    let text = BEAM.replacen("gj = 1e6", "gj = 0.0", 1);
    match parse_model(&text, "beam.toml").unwrap_err() {
        Error::InFile { source, line, .. } => {
            assert!(matches!(*source, Error::InvalidParameter { .. }));
            assert_eq!(line, line_of(&text, "[beam]"));
        }
        e => panic!("{e:?}"),
    }
    let text = BEAM.replacen("radius = 9.0", "radius = 19.0", 1);
    assert!(parse_model(&text, "beam.toml").is_err());
    let e = read_model_file(std::path::Path::new("/nonexistent/model.toml")).unwrap_err();
    assert!(matches!(e, Error::Io { .. }), "{e:?}");
}
