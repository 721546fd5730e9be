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
//! damping_percent = 0.477465       # optional, every non-rotating mode [% of critical], 0 if absent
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

mod sections_csv;

use sections_csv::{Column, csv_err, parse_csv_rows};
pub use sections_csv::{RowAirfoil, SECTIONS_CSV_COLUMNS, SectionRow, parse_sections_csv};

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
    damping_percent: Option<Spanned<f64>>,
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
        // a syntax or schema error of the file as a whole: no field of ours
        ctx.err(&span, "", e.message().to_string())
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
    let damping_percent = match &st.damping_percent {
        Some(d) => {
            let x = *d.get_ref();
            if !(x.is_finite() && (0.0..100.0).contains(&x)) {
                return Err(ctx.err(
                    &d.span(),
                    "structure.damping_percent",
                    format!("must be finite, >= 0 and < 100 (% of critical), got {x}"),
                ));
            }
            x
        }
        None => 0.0,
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
    Blade::new(raw.name.get_ref().clone(), structure, aero, schedule)?
        .with_structural_damping(damping_percent / 100.0)
}
