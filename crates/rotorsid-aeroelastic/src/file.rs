//! The blade TOML file (schema: `docs/blade-file.md`), read into a
//! [`Blade`] with errors naming file, line and field. Paths in the file are
//! relative to the file's directory.
//!
//! ```toml
//! name = "my-blade"
//! air_density = 1.225              # [kg/m³]
//!
//! [rotor]
//! blades = 3
//! hub_radius = 1.5                 # blade root radius [m]
//! tip_radius = 63.0                # [m]
//! cone_deg = 0.0                   # optional [deg]
//!
//! [structure]                      # either a CSV (rotorsid's structural table) ...
//! csv = "structure.csv"
//! # ... or the OpenFAST pair (ElastoDyn blade + BeamDyn blade for GJ and inertias)
//! # elastodyn = "Blade.dat"
//! # beamdyn = "BeamDyn_Blade.dat"
//! # mass_factor = 1.0              # optional extra factor on the ElastoDyn density
//!
//! [[polar]]                        # referenced by name from the sections
//! name = "du21"
//! file = "DU21_A17.dat"
//! format = "aerodyn"               # or "csv" (alpha_deg,cl,cd,cm)
//! thickness = 0.21                 # optional t/c [-], for sections given by thickness
//!
//! [[section]]                      # radii from the rotor centre, increasing
//! radius = 1.5                     # [m]
//! chord = 3.5                      # [m]
//! twist_deg = 13.3                 # positive towards feather [deg]
//! airfoil = "du21"                 # or: thickness = 0.4 (interpolated between polars)
//! # ... or, instead of [[section]] tables, a CSV (columns radius_m, chord_m,
//! # twist_deg, airfoil and optionally thickness; see [`parse_sections_csv`]):
//! # sections = "sections.csv"
//!
//! [schedule]                       # the rule ...
//! tip_speed_ratio = 7.55
//! rated_rpm = 12.1
//! fine_pitch_deg = 0.0
//! rated_power_w = 5.29661e6
//! # ... or a table: points = [[wind m/s, rotor rpm, pitch deg], ...]
//! ```

use std::ops::Range;
use std::path::{Path, PathBuf};

use rotorsid_aero::{Interpolation, Polar, RotorBuilder, RotorSpec, SectionAirfoil, SectionSpec};
use serde::Deserialize;
use toml::Spanned;

use crate::Error;
use crate::blade::{Blade, Schedule, SchedulePoint};
use crate::structure::{
    read_beamdyn_blade, read_elastodyn_blade, read_structure_csv, table_from_openfast,
};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    name: Spanned<String>,
    air_density: Spanned<f64>,
    rotor: Spanned<RawRotor>,
    structure: Spanned<RawStructure>,
    #[serde(default)]
    polar: Vec<Spanned<RawPolar>>,
    #[serde(default)]
    section: Vec<Spanned<RawSection>>,
    sections: Option<Spanned<String>>,
    schedule: Spanned<RawSchedule>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRotor {
    blades: Spanned<i64>,
    hub_radius: Spanned<f64>,
    tip_radius: Spanned<f64>,
    cone_deg: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStructure {
    csv: Option<Spanned<String>>,
    elastodyn: Option<Spanned<String>>,
    beamdyn: Option<Spanned<String>>,
    mass_factor: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPolar {
    name: Spanned<String>,
    file: Spanned<String>,
    format: Spanned<String>,
    thickness: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSection {
    radius: Spanned<f64>,
    chord: Spanned<f64>,
    twist_deg: Spanned<f64>,
    airfoil: Option<Spanned<String>>,
    thickness: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSchedule {
    tip_speed_ratio: Option<Spanned<f64>>,
    rated_rpm: Option<Spanned<f64>>,
    fine_pitch_deg: Option<Spanned<f64>>,
    rated_power_w: Option<Spanned<f64>>,
    points: Option<Spanned<Vec<[f64; 3]>>>,
}

struct Ctx<'a> {
    text: &'a str,
    file: &'a str,
}

impl Ctx<'_> {
    fn line(&self, span: &Range<usize>) -> usize {
        let end = span.start.min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }
    fn err(&self, span: &Range<usize>, field: &str, rule: impl Into<String>) -> Error {
        Error::Parse {
            file: self.file.to_string(),
            line: self.line(span),
            field: field.to_string(),
            rule: rule.into(),
        }
    }
    fn positive(&self, v: &Spanned<f64>, field: &str) -> Result<f64, Error> {
        let x = *v.get_ref();
        if x > 0.0 && x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(&v.span(), field, format!("must be finite and > 0, got {x}")))
        }
    }
    fn finite(&self, v: &Spanned<f64>, field: &str) -> Result<f64, Error> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(&v.span(), field, format!("must be finite, got {x}")))
        }
    }
}

/// The airfoil of a section: a polar by name, or a thickness interpolated
/// between the polars that have one.
#[derive(Debug, Clone, PartialEq)]
pub enum RowAirfoil {
    /// The `name` of a `[[polar]]`.
    Name(String),
    /// Relative thickness t/c [-].
    Thickness(f64),
}

/// One aerodynamic section as described (inline `[[section]]` or a row of
/// the sections CSV), before it is checked against the rotor and polars.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionRow {
    /// Radius from the rotor centre [m].
    pub radius_m: f64,
    /// Chord [m].
    pub chord_m: f64,
    /// Aerodynamic twist, positive towards feather [deg].
    pub twist_deg: f64,
    /// The airfoil.
    pub airfoil: RowAirfoil,
    /// 1-based line in the file it came from.
    pub line: usize,
}

/// The columns of the sections CSV, in [`Column`] order: required
/// `radius_m`, `chord_m`, `twist_deg`; `airfoil` and/or `thickness`.
pub const SECTIONS_CSV_COLUMNS: [&str; 5] =
    ["radius_m", "chord_m", "twist_deg", "airfoil", "thickness"];

/// A section field (the index into [`SECTIONS_CSV_COLUMNS`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Column {
    Radius = 0,
    Chord = 1,
    Twist = 2,
    Airfoil = 3,
    Thickness = 4,
}

impl Column {
    const ALL: [Column; 5] = [
        Column::Radius,
        Column::Chord,
        Column::Twist,
        Column::Airfoil,
        Column::Thickness,
    ];
    /// The inline TOML key.
    fn toml_field(self) -> &'static str {
        [
            "section.radius",
            "section.chord",
            "section.twist_deg",
            "section.airfoil",
            "section.thickness",
        ][self as usize]
    }
    fn csv_name(self) -> &'static str {
        SECTIONS_CSV_COLUMNS[self as usize]
    }
}

/// Where the section rows came from, for their errors.
enum Origin<'a> {
    /// Inline tables (their spans locate each field).
    Toml(Vec<&'a RawSection>),
    /// A CSV file and the 1-based column number of each [`Column`].
    Csv {
        file: String,
        columns: [Option<usize>; 5],
    },
}

impl Origin<'_> {
    fn err(
        &self,
        ctx: &Ctx<'_>,
        i: usize,
        row: &SectionRow,
        column: Column,
        rule: String,
    ) -> Error {
        match self {
            Origin::Toml(tables) => {
                let t = tables[i];
                let span = match (column, &t.airfoil, &t.thickness) {
                    (Column::Chord, ..) => t.chord.span(),
                    (Column::Twist, ..) => t.twist_deg.span(),
                    (Column::Airfoil, Some(a), _) => a.span(),
                    (Column::Thickness, _, Some(th)) => th.span(),
                    _ => t.radius.span(),
                };
                ctx.err(&span, column.toml_field(), rule)
            }
            Origin::Csv { file, columns } => csv_err(
                file,
                row.line,
                column.csv_name(),
                columns[column as usize],
                rule,
            ),
        }
    }
}

fn csv_err(file: &str, line: usize, field: &str, column: Option<usize>, rule: String) -> Error {
    Error::Parse {
        file: file.to_string(),
        line,
        field: field.to_string(),
        rule: match column {
            Some(c) => format!("column {c}: {rule}"),
            None => rule,
        },
    }
}

/// An inline `[[section]]` as a row (numbers finite, exactly one airfoil).
fn toml_row(ctx: &Ctx<'_>, s: &RawSection) -> Result<SectionRow, Error> {
    let airfoil = match (&s.airfoil, &s.thickness) {
        (Some(a), None) => RowAirfoil::Name(a.get_ref().clone()),
        (None, Some(t)) => RowAirfoil::Thickness(ctx.finite(t, "section.thickness")?),
        _ => {
            return Err(ctx.err(
                &s.radius.span(),
                "section",
                "give exactly one of `airfoil` and `thickness`",
            ));
        }
    };
    Ok(SectionRow {
        radius_m: ctx.finite(&s.radius, "section.radius")?,
        chord_m: ctx.finite(&s.chord, "section.chord")?,
        twist_deg: ctx.finite(&s.twist_deg, "section.twist_deg")?,
        airfoil,
        line: ctx.line(&s.radius.span()),
    })
}

/// Parse a sections CSV: a header naming the columns (any order, each at
/// most once) `radius_m`, `chord_m`, `twist_deg` and at least one of
/// `airfoil` (a polar name) and `thickness` (t/c), then one row per section;
/// `#` comment lines and blank lines are skipped, cells are trimmed and may
/// be wrapped in double quotes. Each row gives exactly one of `airfoil` and
/// `thickness` (the other cell empty); numbers must be finite. `file` names
/// the file in errors (field = the column name, the rule says which column).
/// Radii, chords and polar names are checked against the rotor by
/// [`parse_blade`].
pub fn parse_sections_csv(text: &str, file: &str) -> Result<Vec<SectionRow>, Error> {
    parse_csv_rows(text, file).map(|(rows, _)| rows)
}

/// [`parse_sections_csv`] with the 1-based column number of each [`Column`].
fn parse_csv_rows(text: &str, file: &str) -> Result<(Vec<SectionRow>, [Option<usize>; 5]), Error> {
    let cells = |l: &str| -> Vec<String> {
        l.split(',')
            .map(|c| {
                let c = c.trim();
                c.strip_prefix('"')
                    .and_then(|c| c.strip_suffix('"'))
                    .unwrap_or(c)
                    .trim()
                    .to_string()
            })
            .collect()
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.strip_prefix('\u{feff}').unwrap_or(l)))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((hline, header)) = lines.next() else {
        return Err(csv_err(
            file,
            1,
            "header",
            None,
            format!(
                "file is empty: expected a header with {}",
                SECTIONS_CSV_COLUMNS.join(", ")
            ),
        ));
    };
    let names = cells(header);
    let mut columns: [Option<usize>; 5] = [None; 5];
    for (j, n) in names.iter().enumerate() {
        match Column::ALL.iter().find(|c| c.csv_name() == n) {
            Some(&c) if columns[c as usize].is_some() => {
                return Err(csv_err(
                    file,
                    hline,
                    "header",
                    Some(j + 1),
                    format!("column `{n}` appears twice"),
                ));
            }
            Some(&c) => columns[c as usize] = Some(j),
            None => {
                return Err(csv_err(
                    file,
                    hline,
                    "header",
                    Some(j + 1),
                    format!(
                        "unknown column `{n}`: expected {}",
                        SECTIONS_CSV_COLUMNS.join(", ")
                    ),
                ));
            }
        }
    }
    for c in [Column::Radius, Column::Chord, Column::Twist] {
        if columns[c as usize].is_none() {
            return Err(csv_err(
                file,
                hline,
                "header",
                None,
                format!("missing column `{}`", c.csv_name()),
            ));
        }
    }
    if columns[Column::Airfoil as usize].is_none() && columns[Column::Thickness as usize].is_none()
    {
        return Err(csv_err(
            file,
            hline,
            "header",
            None,
            "missing column `airfoil` (or `thickness`)".into(),
        ));
    }
    let shown = columns.map(|c| c.map(|j| j + 1));
    let mut rows = Vec::new();
    for (line, l) in lines {
        let v = cells(l);
        if v.len() != names.len() {
            return Err(csv_err(
                file,
                line,
                "row",
                None,
                format!("expected {} values, found {}", names.len(), v.len()),
            ));
        }
        let cell = |c: Column| {
            columns[c as usize]
                .map(|j| v[j].as_str())
                .filter(|x| !x.is_empty())
        };
        let number = |c: Column| -> Result<Option<f64>, Error> {
            match cell(c) {
                None => Ok(None),
                Some(x) => x
                    .parse::<f64>()
                    .ok()
                    .filter(|y| y.is_finite())
                    .map(Some)
                    .ok_or_else(|| {
                        csv_err(
                            file,
                            line,
                            c.csv_name(),
                            shown[c as usize],
                            format!("`{x}` is not a finite number"),
                        )
                    }),
            }
        };
        let required = |c: Column| -> Result<f64, Error> {
            number(c)?.ok_or_else(|| {
                csv_err(
                    file,
                    line,
                    c.csv_name(),
                    shown[c as usize],
                    "is empty".into(),
                )
            })
        };
        let radius_m = required(Column::Radius)?;
        let chord_m = required(Column::Chord)?;
        let twist_deg = required(Column::Twist)?;
        let airfoil = match (cell(Column::Airfoil), number(Column::Thickness)?) {
            (Some(a), None) => RowAirfoil::Name(a.to_string()),
            (None, Some(t)) => RowAirfoil::Thickness(t),
            _ => {
                let (c, col) = match shown[Column::Airfoil as usize] {
                    Some(_) => (Column::Airfoil, shown[Column::Airfoil as usize]),
                    None => (Column::Thickness, shown[Column::Thickness as usize]),
                };
                return Err(csv_err(
                    file,
                    line,
                    c.csv_name(),
                    col,
                    "give exactly one of `airfoil` and `thickness`".into(),
                ));
            }
        };
        rows.push(SectionRow {
            radius_m,
            chord_m,
            twist_deg,
            airfoil,
            line,
        });
    }
    Ok((rows, shown))
}

/// Read a blade file from disk (paths inside relative to its directory).
pub fn read_blade_file(path: &Path) -> Result<Blade, Error> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: name.clone(),
        message: e.to_string(),
    })?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse_blade(&text, &name, &dir)
}

fn read_text(
    ctx: &Ctx<'_>,
    dir: &Path,
    p: &Spanned<String>,
    field: &str,
) -> Result<(String, String), Error> {
    let full: PathBuf = dir.join(p.get_ref());
    let shown = full.display().to_string();
    std::fs::read_to_string(&full)
        .map(|t| (t, shown.clone()))
        .map_err(|e| ctx.err(&p.span(), field, format!("cannot read `{shown}`: {e}")))
}

/// Parse a blade file's text; `file` names it in errors, `dir` resolves its paths.
pub fn parse_blade(text: &str, file: &str, dir: &Path) -> Result<Blade, Error> {
    let ctx = Ctx { text, file };
    let raw: RawFile = toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        ctx.err(&span, "toml", e.message().to_string())
    })?;
    let rho = ctx.positive(&raw.air_density, "air_density")?;
    let rot = raw.rotor.get_ref();
    let blades = *rot.blades.get_ref();
    if !(1..=100).contains(&blades) {
        return Err(ctx.err(
            &rot.blades.span(),
            "rotor.blades",
            format!("must be 1..100, got {blades}"),
        ));
    }
    let hub = ctx.finite(&rot.hub_radius, "rotor.hub_radius")?;
    if hub < 0.0 {
        return Err(ctx.err(&rot.hub_radius.span(), "rotor.hub_radius", "must be >= 0"));
    }
    let tip = ctx.positive(&rot.tip_radius, "rotor.tip_radius")?;
    if tip <= hub {
        return Err(ctx.err(
            &rot.tip_radius.span(),
            "rotor.tip_radius",
            format!("must exceed hub_radius {hub}"),
        ));
    }
    let cone = match &rot.cone_deg {
        Some(c) => {
            let v = ctx.finite(c, "rotor.cone_deg")?;
            if v.abs() >= 45.0 {
                return Err(ctx.err(&c.span(), "rotor.cone_deg", "must be within ±45°"));
            }
            v.to_radians()
        }
        None => 0.0,
    };
    // structure
    let st = raw.structure.get_ref();
    let structure = match (&st.csv, &st.elastodyn, &st.beamdyn) {
        (Some(csv), None, None) => {
            let full = dir.join(csv.get_ref());
            if !full.exists() {
                return Err(ctx.err(
                    &csv.span(),
                    "structure.csv",
                    format!("no such file `{}`", full.display()),
                ));
            }
            read_structure_csv(&full)?
        }
        (None, Some(ed), Some(bd)) => {
            let (et, en) = read_text(&ctx, dir, ed, "structure.elastodyn")?;
            let (bt, bn) = read_text(&ctx, dir, bd, "structure.beamdyn")?;
            let factor = match &st.mass_factor {
                Some(f) => ctx.positive(f, "structure.mass_factor")?,
                None => 1.0,
            };
            let e = read_elastodyn_blade(&et, &en)?;
            let b = read_beamdyn_blade(&bt, &bn)?;
            table_from_openfast(&e, &b, tip - hub, factor, &en)?
        }
        _ => {
            return Err(ctx.err(
                &raw.structure.span(),
                "structure",
                "give either `csv` or both `elastodyn` and `beamdyn`",
            ));
        }
    };
    // polars
    let mut b = RotorBuilder::new(
        RotorSpec {
            n_blades: blades as usize,
            hub_radius: hub,
            tip_radius: tip,
            cone,
            tilt: 0.0,
            air_density: rho,
            hub_height: None,
        },
        Interpolation::Smooth,
    );
    let mut names: Vec<String> = Vec::new();
    for p in &raw.polar {
        let p = p.get_ref();
        let name = p.name.get_ref().clone();
        if names.contains(&name) {
            return Err(ctx.err(
                &p.name.span(),
                "polar.name",
                format!("duplicate polar `{name}`"),
            ));
        }
        let (t, shown) = read_text(&ctx, dir, &p.file, "polar.file")?;
        let polar = match p.format.get_ref().as_str() {
            "aerodyn" => Polar::from_aerodyn_str(&t, &shown),
            "csv" => Polar::from_csv_str(&t, &shown),
            other => {
                return Err(ctx.err(
                    &p.format.span(),
                    "polar.format",
                    format!("`{other}`: expected `aerodyn` or `csv`"),
                ));
            }
        }
        .map_err(|e| ctx.err(&p.file.span(), "polar.file", e.to_string()))?;
        let polar = match &p.thickness {
            Some(th) => polar.with_thickness(ctx.positive(th, "polar.thickness")?),
            None => polar,
        };
        b = b.airfoil(polar);
        names.push(name);
    }
    if names.is_empty() {
        return Err(ctx.err(&(0..0), "polar", "at least one [[polar]] is needed"));
    }
    let (rows, origin, build_at) = match (&raw.sections, raw.section.is_empty()) {
        (Some(csv), true) => {
            let (t, shown) = read_text(&ctx, dir, csv, "sections")?;
            let (rows, columns) = parse_csv_rows(&t, &shown)?;
            if rows.len() < 2 {
                return Err(ctx.err(
                    &csv.span(),
                    "sections",
                    format!(
                        "`{shown}` has {} section row(s); at least two are needed",
                        rows.len()
                    ),
                ));
            }
            (
                rows,
                Origin::Csv {
                    file: shown,
                    columns,
                },
                (csv.span(), "sections"),
            )
        }
        (Some(csv), false) => {
            return Err(ctx.err(
                &csv.span(),
                "sections",
                "give either `sections` (a CSV file) or [[section]] tables, not both",
            ));
        }
        (None, _) => {
            if raw.section.len() < 2 {
                return Err(ctx.err(
                    &(0..0),
                    "section",
                    "at least two [[section]] (or a `sections` CSV file) are needed",
                ));
            }
            let rows = raw
                .section
                .iter()
                .map(|s| toml_row(&ctx, s.get_ref()))
                .collect::<Result<Vec<_>, _>>()?;
            let tables = raw.section.iter().map(Spanned::get_ref).collect();
            (
                rows,
                Origin::Toml(tables),
                (raw.section[0].span(), "section"),
            )
        }
    };
    let mut last_r = f64::NEG_INFINITY;
    for (i, row) in rows.iter().enumerate() {
        let err = |column: Column, rule: String| origin.err(&ctx, i, row, column, rule);
        let r = row.radius_m;
        if r < hub - 1e-9 || r > tip + 1e-9 || r <= last_r {
            return Err(err(
                Column::Radius,
                format!(
                    "{r} m: radii must increase and lie in [hub_radius, tip_radius] = [{hub}, {tip}]"
                ),
            ));
        }
        last_r = r;
        if !(row.chord_m > 0.0) {
            return Err(err(
                Column::Chord,
                format!("must be finite and > 0, got {}", row.chord_m),
            ));
        }
        let airfoil = match &row.airfoil {
            RowAirfoil::Name(a) => match names.iter().position(|n| n == a) {
                Some(k) => SectionAirfoil::Index(k),
                None => return Err(err(Column::Airfoil, format!("no polar named `{a}`"))),
            },
            RowAirfoil::Thickness(t) => {
                if !(*t > 0.0) {
                    return Err(err(
                        Column::Thickness,
                        format!("must be finite and > 0, got {t}"),
                    ));
                }
                SectionAirfoil::Thickness(*t)
            }
        };
        b = b.section(SectionSpec {
            radius: r,
            chord: row.chord_m,
            twist: row.twist_deg.to_radians(),
            airfoil,
            aero_centre: 0.25,
            load_point: 0.25,
        });
    }
    let aero = b
        .build()
        .map_err(|e| ctx.err(&build_at.0, build_at.1, e.to_string()))?;
    // schedule
    let sc = raw.schedule.get_ref();
    let rpm = std::f64::consts::PI / 30.0;
    let schedule = match (
        &sc.points,
        &sc.tip_speed_ratio,
        &sc.rated_rpm,
        &sc.rated_power_w,
    ) {
        (Some(p), None, None, None) => {
            let pts: Vec<SchedulePoint> = p
                .get_ref()
                .iter()
                .map(|r| SchedulePoint {
                    wind_speed: r[0],
                    rotor_speed: r[1] * rpm,
                    pitch: r[2].to_radians(),
                })
                .collect();
            let ok = !pts.is_empty()
                && pts.iter().all(|x| {
                    x.wind_speed > 0.0
                        && x.wind_speed.is_finite()
                        && x.rotor_speed >= 0.0
                        && x.rotor_speed.is_finite()
                        && x.pitch.is_finite()
                })
                && pts.windows(2).all(|w| w[1].wind_speed > w[0].wind_speed);
            if !ok {
                return Err(ctx.err(
                    &p.span(),
                    "schedule.points",
                    "need [wind m/s > 0, rpm >= 0, pitch deg] rows with increasing wind speed",
                ));
            }
            Schedule::Table(pts)
        }
        (None, Some(tsr), Some(r), Some(pw)) => Schedule::Rule {
            tip_speed_ratio: ctx.positive(tsr, "schedule.tip_speed_ratio")?,
            rated_rotor_speed: ctx.positive(r, "schedule.rated_rpm")? * rpm,
            fine_pitch: match &sc.fine_pitch_deg {
                Some(f) => ctx.finite(f, "schedule.fine_pitch_deg")?.to_radians(),
                None => 0.0,
            },
            rated_power: ctx.positive(pw, "schedule.rated_power_w")?,
        },
        _ => {
            return Err(ctx.err(
                &raw.schedule.span(),
                "schedule",
                "give either `points` or `tip_speed_ratio`, `rated_rpm` and `rated_power_w`",
            ));
        }
    };
    Blade::new(raw.name.get_ref().clone(), structure, aero, schedule)
}

#[cfg(test)]
mod tests {
    //! The sections CSV: a round trip against inline `[[section]]` tables
    //! (the NREL 5-MW blade from its OpenFAST files) and every error kind
    //! with its file, line, field and column.

    use super::*;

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
            "name = \"nrel5mw\"\nair_density = 1.225\n\n[rotor]\nblades = 3\nhub_radius = 1.5\ntip_radius = 63.0\n\n[structure]\nelastodyn = \"NRELOffshrBsline5MW_Blade.dat\"\nbeamdyn = \"NRELOffshrBsline5MW_BeamDyn_Blade.dat\"\n\n[schedule]\ntip_speed_ratio = 7.55\nrated_rpm = 12.1\nrated_power_w = 5.29661e6\n",
        );
        for a in AIRFOILS {
            s.push_str(&format!(
                "\n[[polar]]\nname = \"{a}\"\nfile = \"Airfoils/{a}\"\nformat = \"aerodyn\"\n"
            ));
        }
        s
    }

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
    fn located(e: &Error) -> (String, usize, String, String) {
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
            let (f, l, fd, ru) = located(&e);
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
        let (_, l, fd, ru) = located(&r.unwrap_err());
        assert_eq!((l, fd.as_str()), (2, "airfoil"));
        assert!(ru.contains("exactly one"), "{ru}");
        let t = "radius_m,chord_m,twist_deg,thickness\n2.0,3.0,10.0,-0.3\n3.0,3.0,10.0,0.3\n";
        let (_d, _, r) = with_csv("", t);
        let (_, l, fd, ru) = located(&r.unwrap_err());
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
            let (f, l, fd, ru) = located(&e);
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
        let (f, l, fd, ru) = located(&e);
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
        assert_eq!(located(&e).2, "section");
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
}
