//! The sections CSV of a blade file (columns named by its header, any
//! order): rows of radius, chord, twist and airfoil (a polar name or a
//! thickness), with errors naming file, line, field and column.

use crate::Error;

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
pub(super) enum Column {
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
    pub(super) fn toml_field(self) -> &'static str {
        [
            "section.radius",
            "section.chord",
            "section.twist_deg",
            "section.airfoil",
            "section.thickness",
        ][self as usize]
    }
    pub(super) fn csv_name(self) -> &'static str {
        SECTIONS_CSV_COLUMNS[self as usize]
    }
}

pub(super) fn csv_err(
    file: &str,
    line: usize,
    field: &str,
    column: Option<usize>,
    rule: String,
) -> Error {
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

/// Parse a sections CSV: a header naming the columns (any order, each at
/// most once) `radius_m`, `chord_m`, `twist_deg` and at least one of
/// `airfoil` (a polar name) and `thickness` (t/c), then one row per section;
/// `#` comment lines and blank lines are skipped, cells are trimmed and may
/// be wrapped in double quotes. Each row gives exactly one of `airfoil` and
/// `thickness` (the other cell empty); numbers must be finite. `file` names
/// the file in errors (field = the column name, the rule says which column).
/// Radii, chords and polar names are checked against the rotor by
/// [`parse_blade`](super::parse_blade).
pub fn parse_sections_csv(text: &str, file: &str) -> Result<Vec<SectionRow>, Error> {
    parse_csv_rows(text, file).map(|(rows, _)| rows)
}

/// [`parse_sections_csv`] with the 1-based column number of each [`Column`].
pub(super) fn parse_csv_rows(
    text: &str,
    file: &str,
) -> Result<(Vec<SectionRow>, [Option<usize>; 5]), Error> {
    let records = crate::delimited::rows(text, file)?;
    let mut lines = records.iter();
    let Some(header) = lines.next() else {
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
    let hline = header.line;
    let names = &header.cells;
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
    for row in lines {
        let (line, v) = (row.line, &row.cells);
        if v.len() != names.len() {
            return Err(csv_err(
                file,
                line,
                "row",
                None,
                format!("expected {} values, found {}", names.len(), v.len()),
            ));
        }
        let cell = |c: Column| columns[c as usize].map(|j| &v[j]).filter(|x| !x.is_empty());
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
