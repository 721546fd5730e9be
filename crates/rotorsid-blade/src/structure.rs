//! Distributed structural properties of a blade along its span, the
//! OpenFAST readers that fill them (ElastoDyn blade file, BeamDyn blade file)
//! and the integrals (mass, first and second mass moments about the root)
//! used to check and to calibrate them.
//!
//! Frame and sign conventions: `span` is measured along the pitch axis from
//! the blade root [m]; "flap" bending is out of the rotor plane (about the
//! chordwise axis), "edge" (lag) bending is in the rotor plane; all stiffness
//! values are about the principal axes of the section, which this crate takes
//! aligned with the pitch axis frame (no structural twist, as in the reference
//! study).

use std::path::Path;

use crate::Error;

/// Properties of one blade station. No `Default`: physics has no silent values.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Station {
    /// Distance from the blade root along the pitch axis [m].
    pub span_m: f64,
    /// Mass per unit length [kg/m].
    pub mass_per_length_kg_m: f64,
    /// Flapwise (out-of-plane) bending stiffness [N m²].
    pub ei_flap_nm2: f64,
    /// Edgewise (in-plane, lag) bending stiffness [N m²].
    pub ei_edge_nm2: f64,
    /// Torsional stiffness [N m²].
    pub gj_nm2: f64,
    /// Section mass moment of inertia per unit length about the chordwise
    /// (flap) axis [kg m].
    pub flap_inertia_kg_m: f64,
    /// Section mass moment of inertia per unit length about the flapwise
    /// (edge) axis [kg m].
    pub edge_inertia_kg_m: f64,
}

impl Station {
    /// Polar mass moment of inertia per unit length about the pitch axis [kg m]
    /// (perpendicular-axis sum of the two section inertias).
    pub fn polar_inertia_kg_m(&self) -> f64 {
        self.flap_inertia_kg_m + self.edge_inertia_kg_m
    }
}

/// A blade's distributed structural properties, validated: stations strictly
/// increasing from the root (span 0) to the tip, every value finite, mass
/// and stiffness positive, section inertias non-negative.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StructuralTable {
    stations: Vec<Station>,
    /// Where the data came from (file name, or a description).
    source: String,
}

/// Mass integrals of a table about the blade root (trapezoidal rule over the
/// stations, which is how the tables are meant: linear between stations).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MassIntegrals {
    /// Blade mass ∫ μ ds [kg].
    pub mass_kg: f64,
    /// First mass moment about the root ∫ μ s ds [kg m].
    pub first_moment_kg_m: f64,
    /// Second mass moment (flapwise inertia) about the root ∫ μ s² ds [kg m²].
    pub second_moment_kg_m2: f64,
}

impl StructuralTable {
    /// Validate and wrap the stations.
    pub fn new(stations: Vec<Station>, source: impl Into<String>) -> Result<Self, Error> {
        let source = source.into();
        if stations.len() < 2 {
            return Err(Error::Structure {
                source_name: source,
                station: stations.len(),
                field: "stations",
                rule: "a table needs at least two stations (root and tip)".into(),
            });
        }
        for (i, s) in stations.iter().enumerate() {
            let bad = |field: &'static str, rule: &str| Error::Structure {
                source_name: source.clone(),
                station: i,
                field,
                rule: rule.into(),
            };
            let finite = [
                ("span_m", s.span_m),
                ("mass_per_length_kg_m", s.mass_per_length_kg_m),
                ("ei_flap_nm2", s.ei_flap_nm2),
                ("ei_edge_nm2", s.ei_edge_nm2),
                ("gj_nm2", s.gj_nm2),
                ("flap_inertia_kg_m", s.flap_inertia_kg_m),
                ("edge_inertia_kg_m", s.edge_inertia_kg_m),
            ];
            for (field, v) in finite {
                if !v.is_finite() {
                    return Err(bad(field, &format!("must be finite, got {v}")));
                }
            }
            for (field, v) in [
                ("mass_per_length_kg_m", s.mass_per_length_kg_m),
                ("ei_flap_nm2", s.ei_flap_nm2),
                ("ei_edge_nm2", s.ei_edge_nm2),
                ("gj_nm2", s.gj_nm2),
            ] {
                if !(v > 0.0) {
                    return Err(bad(field, &format!("must be > 0, got {v}")));
                }
            }
            for (field, v) in [
                ("flap_inertia_kg_m", s.flap_inertia_kg_m),
                ("edge_inertia_kg_m", s.edge_inertia_kg_m),
            ] {
                if v < 0.0 {
                    return Err(bad(field, &format!("must be >= 0, got {v}")));
                }
            }
            if i == 0 && s.span_m != 0.0 {
                return Err(bad(
                    "span_m",
                    &format!("the first station must be the root (0 m), got {}", s.span_m),
                ));
            }
            if i > 0 && !(s.span_m > stations[i - 1].span_m) {
                return Err(bad(
                    "span_m",
                    &format!(
                        "stations must be strictly increasing: {} m after {} m",
                        s.span_m,
                        stations[i - 1].span_m
                    ),
                ));
            }
        }
        Ok(Self { stations, source })
    }

    /// The stations, root first.
    pub fn stations(&self) -> &[Station] {
        &self.stations
    }

    /// Where the data came from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Blade length (span of the last station) [m].
    pub fn length_m(&self) -> f64 {
        self.stations.last().map(|s| s.span_m).unwrap_or(0.0)
    }

    /// Properties at `span_m` by linear interpolation (clamped to the ends).
    pub fn at(&self, span_m: f64) -> Station {
        let st = &self.stations;
        let s = span_m.clamp(0.0, self.length_m());
        let k = st.partition_point(|x| x.span_m <= s).clamp(1, st.len() - 1);
        let (a, b) = (&st[k - 1], &st[k]);
        let w = (s - a.span_m) / (b.span_m - a.span_m);
        let lerp = |x: f64, y: f64| x + w * (y - x);
        Station {
            span_m: s,
            mass_per_length_kg_m: lerp(a.mass_per_length_kg_m, b.mass_per_length_kg_m),
            ei_flap_nm2: lerp(a.ei_flap_nm2, b.ei_flap_nm2),
            ei_edge_nm2: lerp(a.ei_edge_nm2, b.ei_edge_nm2),
            gj_nm2: lerp(a.gj_nm2, b.gj_nm2),
            flap_inertia_kg_m: lerp(a.flap_inertia_kg_m, b.flap_inertia_kg_m),
            edge_inertia_kg_m: lerp(a.edge_inertia_kg_m, b.edge_inertia_kg_m),
        }
    }

    /// Mass, first and second mass moments about the root (trapezoidal).
    pub fn mass_integrals(&self) -> MassIntegrals {
        let mut m = MassIntegrals {
            mass_kg: 0.0,
            first_moment_kg_m: 0.0,
            second_moment_kg_m2: 0.0,
        };
        for w in self.stations.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let h = b.span_m - a.span_m;
            let (fa, fb) = (a.mass_per_length_kg_m, b.mass_per_length_kg_m);
            m.mass_kg += 0.5 * h * (fa + fb);
            m.first_moment_kg_m += 0.5 * h * (fa * a.span_m + fb * b.span_m);
            m.second_moment_kg_m2 += 0.5 * h * (fa * a.span_m.powi(2) + fb * b.span_m.powi(2));
        }
        m
    }

    /// A copy with every station's properties mapped by `f` (span kept), re-validated.
    pub fn map(
        &self,
        source: impl Into<String>,
        f: impl Fn(&Station) -> Station,
    ) -> Result<Self, Error> {
        Self::new(self.stations.iter().map(f).collect(), source)
    }
}

/// Numbers on one line of an OpenFAST text file: every whitespace-separated
/// token up to the first one that is not a number.
fn leading_numbers(line: &str) -> Vec<f64> {
    line.split_whitespace()
        .map_while(|t| t.parse::<f64>().ok())
        .collect()
}

fn parse_err(file: &str, line: usize, field: &str, rule: impl Into<String>) -> Error {
    Error::Parse {
        file: file.into(),
        line,
        field: field.into(),
        rule: rule.into(),
    }
}

/// Find the line whose second token is `key` (OpenFAST `value key - comment`
/// layout) and return its first token as a number, with its 1-based line number.
fn keyed_value(lines: &[&str], file: &str, key: &str) -> Result<(f64, usize), Error> {
    for (i, l) in lines.iter().enumerate() {
        let mut toks = l.split_whitespace();
        if let (Some(v), Some(k)) = (toks.next(), toks.next())
            && k == key
        {
            return v
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .map(|v| (v, i + 1))
                .ok_or_else(|| {
                    parse_err(
                        file,
                        i + 1,
                        key,
                        format!("value `{v}` is not a finite number"),
                    )
                });
        }
    }
    Err(parse_err(file, lines.len(), key, "keyword not found"))
}

/// One ElastoDyn blade station as read (before mass adjustment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElastoDynStation {
    /// `BlFract`: fraction of the blade length from the root [-].
    pub bl_fract: f64,
    /// `BMassDen` [kg/m] (not yet multiplied by `AdjBlMs`).
    pub mass_per_length_kg_m: f64,
    /// `FlpStff` [N m²].
    pub ei_flap_nm2: f64,
    /// `EdgStff` [N m²].
    pub ei_edge_nm2: f64,
    /// `StrcTwst` [deg] as in the file.
    pub struct_twist_deg: f64,
}

/// An ElastoDyn v1 blade file: its distributed properties and adjustment factors.
#[derive(Debug, Clone, PartialEq)]
pub struct ElastoDynBlade {
    /// The stations, root first.
    pub stations: Vec<ElastoDynStation>,
    /// `AdjBlMs`: factor on the mass density [-].
    pub adj_mass: f64,
    /// `AdjFlSt`: factor on the flap stiffness [-].
    pub adj_flap_stiffness: f64,
    /// `AdjEdSt`: factor on the edge stiffness [-].
    pub adj_edge_stiffness: f64,
}

/// Read an ElastoDyn v1 blade file (text; `\n` or `\r\n`). `file` names it in errors.
pub fn read_elastodyn_blade(text: &str, file: &str) -> Result<ElastoDynBlade, Error> {
    let lines: Vec<&str> = text.lines().collect();
    let (n, n_line) = keyed_value(&lines, file, "NBlInpSt")?;
    if !(n >= 2.0 && n.fract() == 0.0) {
        return Err(parse_err(
            file,
            n_line,
            "NBlInpSt",
            format!("must be a whole number >= 2, got {n}"),
        ));
    }
    let n = n as usize;
    let (adj_mass, _) = keyed_value(&lines, file, "AdjBlMs")?;
    let (adj_flap_stiffness, _) = keyed_value(&lines, file, "AdjFlSt")?;
    let (adj_edge_stiffness, _) = keyed_value(&lines, file, "AdjEdSt")?;
    let header = lines
        .iter()
        .position(|l| l.split_whitespace().next() == Some("BlFract"))
        .ok_or_else(|| {
            parse_err(
                file,
                lines.len(),
                "BlFract",
                "table header `BlFract ...` not found",
            )
        })?;
    let cols: Vec<&str> = lines[header].split_whitespace().collect();
    let col = |name: &str| {
        cols.iter().position(|c| *c == name).ok_or_else(|| {
            parse_err(
                file,
                header + 1,
                name,
                "column missing from the table header",
            )
        })
    };
    let (c_frac, c_twist, c_mass, c_flap, c_edge) = (
        col("BlFract")?,
        col("StrcTwst")?,
        col("BMassDen")?,
        col("FlpStff")?,
        col("EdgStff")?,
    );
    // Header, units line, then `n` rows.
    let first = header + 2;
    let mut stations = Vec::with_capacity(n);
    for k in 0..n {
        let li = first + k;
        let line = lines.get(li).ok_or_else(|| {
            parse_err(
                file,
                lines.len(),
                "NBlInpSt",
                format!("file ends after {k} of {n} stations"),
            )
        })?;
        let v = leading_numbers(line);
        if v.len() < cols.len() {
            return Err(parse_err(
                file,
                li + 1,
                cols.get(v.len()).copied().unwrap_or("row"),
                format!("expected {} numbers, found {}", cols.len(), v.len()),
            ));
        }
        if let Some(j) = v.iter().position(|x| !x.is_finite()) {
            return Err(parse_err(file, li + 1, cols[j], "value is not finite"));
        }
        stations.push(ElastoDynStation {
            bl_fract: v[c_frac],
            struct_twist_deg: v[c_twist],
            mass_per_length_kg_m: v[c_mass],
            ei_flap_nm2: v[c_flap],
            ei_edge_nm2: v[c_edge],
        });
    }
    Ok(ElastoDynBlade {
        stations,
        adj_mass,
        adj_flap_stiffness,
        adj_edge_stiffness,
    })
}

/// One BeamDyn station: the diagonal terms rotorsid uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamDynStation {
    /// Non-dimensional position along the blade [-].
    pub eta: f64,
    /// Edgewise bending stiffness K44 [N m²].
    pub ei_edge_nm2: f64,
    /// Flapwise bending stiffness K55 [N m²].
    pub ei_flap_nm2: f64,
    /// Torsional stiffness K66 [N m²].
    pub gj_nm2: f64,
    /// Mass per length M11 [kg/m].
    pub mass_per_length_kg_m: f64,
    /// Edge-axis section inertia M44 [kg m].
    pub edge_inertia_kg_m: f64,
    /// Flap-axis section inertia M55 [kg m].
    pub flap_inertia_kg_m: f64,
}

/// Read a BeamDyn v1 blade file: per station `eta`, a 6×6 stiffness and a
/// 6×6 mass matrix (BeamDyn's section frame: 1, 2 shear, 3 axial; 4 edge, 5
/// flap bending; 6 torsion).
pub fn read_beamdyn_blade(text: &str, file: &str) -> Result<Vec<BeamDynStation>, Error> {
    let lines: Vec<&str> = text.lines().collect();
    let (n, n_line) = keyed_value(&lines, file, "station_total")?;
    if !(n >= 2.0 && n.fract() == 0.0) {
        return Err(parse_err(
            file,
            n_line,
            "station_total",
            format!("must be a whole number >= 2, got {n}"),
        ));
    }
    let n = n as usize;
    let start = lines
        .iter()
        .position(|l| l.contains("DISTRIBUTED PROPERTIES"))
        .ok_or_else(|| {
            parse_err(
                file,
                lines.len(),
                "DISTRIBUTED PROPERTIES",
                "section not found",
            )
        })?;
    // Numeric lines after the section header: 1 (eta) + 6 + 6 per station.
    let mut numeric = lines
        .iter()
        .enumerate()
        .skip(start + 1)
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| (i + 1, leading_numbers(l)));
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let mut next = |what: &str, len: usize| -> Result<(usize, Vec<f64>), Error> {
            let (line, v) = numeric.next().ok_or_else(|| {
                parse_err(
                    file,
                    lines.len(),
                    "station_total",
                    format!("file ends in station {} of {n}", k + 1),
                )
            })?;
            if v.len() != len || v.iter().any(|x| !x.is_finite()) {
                return Err(parse_err(
                    file,
                    line,
                    what,
                    format!("expected {len} finite numbers, found {}", v.len()),
                ));
            }
            Ok((line, v))
        };
        let (_, eta) = next("eta", 1)?;
        let mut stiff = [[0.0; 6]; 6];
        for row in &mut stiff {
            row.copy_from_slice(&next("stiffness matrix row", 6)?.1);
        }
        let mut mass = [[0.0; 6]; 6];
        for row in &mut mass {
            row.copy_from_slice(&next("mass matrix row", 6)?.1);
        }
        out.push(BeamDynStation {
            eta: eta[0],
            ei_edge_nm2: stiff[3][3],
            ei_flap_nm2: stiff[4][4],
            gj_nm2: stiff[5][5],
            mass_per_length_kg_m: mass[0][0],
            edge_inertia_kg_m: mass[3][3],
            flap_inertia_kg_m: mass[4][4],
        });
    }
    Ok(out)
}

/// Build a table from an ElastoDyn blade (mass and bending stiffness, with its
/// adjustment factors and an extra mass factor) and a BeamDyn blade of the
/// same stations (torsional stiffness and section inertias, which ElastoDyn
/// does not carry). `length_m` is the blade length along the pitch axis.
///
/// `extra_mass_factor` exists because ElastoDyn's own node integration of the
/// NREL 5-MW table gives 17,740 kg where a trapezoidal integration of the
/// tabulated density with `AdjBlMs` gives 17,609 kg (see `data/nrel5mw`):
/// the factor 17,740 / 16,845 / 1.04536 reproduces the published mass.
pub fn table_from_openfast(
    elastodyn: &ElastoDynBlade,
    beamdyn: &[BeamDynStation],
    length_m: f64,
    extra_mass_factor: f64,
    source: &str,
) -> Result<StructuralTable, Error> {
    let ed = &elastodyn.stations;
    if beamdyn.len() != ed.len() {
        return Err(Error::Structure {
            source_name: source.into(),
            station: beamdyn.len().min(ed.len()),
            field: "stations",
            rule: format!(
                "ElastoDyn has {} stations, BeamDyn {}: they must match",
                ed.len(),
                beamdyn.len()
            ),
        });
    }
    let stations = ed
        .iter()
        .zip(beamdyn)
        .enumerate()
        .map(|(i, (e, b))| {
            if (e.bl_fract - b.eta).abs() > 1e-4 {
                return Err(Error::Structure {
                    source_name: source.into(),
                    station: i,
                    field: "span_m",
                    rule: format!("ElastoDyn BlFract {} != BeamDyn eta {}", e.bl_fract, b.eta),
                });
            }
            Ok(Station {
                span_m: e.bl_fract * length_m,
                mass_per_length_kg_m: e.mass_per_length_kg_m
                    * elastodyn.adj_mass
                    * extra_mass_factor,
                ei_flap_nm2: e.ei_flap_nm2 * elastodyn.adj_flap_stiffness,
                ei_edge_nm2: e.ei_edge_nm2 * elastodyn.adj_edge_stiffness,
                gj_nm2: b.gj_nm2,
                flap_inertia_kg_m: b.flap_inertia_kg_m,
                edge_inertia_kg_m: b.edge_inertia_kg_m,
            })
        })
        .collect::<Result<Vec<_>, Error>>()?;
    StructuralTable::new(stations, source)
}

/// Read a structural table from a path (`.dat` pair is not supported here;
/// this reads a CSV with the [`Station`] field names as header).
pub fn read_structure_csv(path: &Path) -> Result<StructuralTable, Error> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: name.clone(),
        message: e.to_string(),
    })?;
    parse_structure_csv(&text, &name)
}

/// The CSV columns of a structural table, in order.
pub const STRUCTURE_CSV_HEADER: &str = "span_m,mass_per_length_kg_m,ei_flap_nm2,ei_edge_nm2,gj_nm2,flap_inertia_kg_m,edge_inertia_kg_m";

/// Parse a structural table CSV (header [`STRUCTURE_CSV_HEADER`]; `#` comment
/// lines and blank lines skipped; cells may be quoted; LF or CRLF line ends).
pub fn parse_structure_csv(text: &str, file: &str) -> Result<StructuralTable, Error> {
    let rows = crate::delimited::rows(text, file)?;
    let mut rows = rows.iter();
    let header = rows
        .next()
        .ok_or_else(|| parse_err(file, 1, "header", "file is empty"))?;
    let expected: Vec<&str> = STRUCTURE_CSV_HEADER.split(',').collect();
    if !header.cells.iter().eq(expected.iter().copied()) {
        return Err(parse_err(
            file,
            header.line,
            "header",
            format!("expected `{STRUCTURE_CSV_HEADER}`"),
        ));
    }
    let mut stations = Vec::new();
    for row in rows {
        let cells = &row.cells;
        if cells.len() != expected.len() {
            return Err(parse_err(
                file,
                row.line,
                "row",
                format!("expected {} values, found {}", expected.len(), cells.len()),
            ));
        }
        let mut v = [0.0; 7];
        for (j, c) in cells.iter().enumerate() {
            v[j] = c
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    parse_err(
                        file,
                        row.line,
                        expected[j],
                        format!("`{c}` is not a finite number"),
                    )
                })?;
        }
        stations.push(Station {
            span_m: v[0],
            mass_per_length_kg_m: v[1],
            ei_flap_nm2: v[2],
            ei_edge_nm2: v[3],
            gj_nm2: v[4],
            flap_inertia_kg_m: v[5],
            edge_inertia_kg_m: v[6],
        });
    }
    StructuralTable::new(stations, file)
}

/// The table as CSV with [`STRUCTURE_CSV_HEADER`] (shortest round-trip numbers).
pub fn structure_csv(table: &StructuralTable, comment: &str) -> String {
    let mut s = String::new();
    for l in comment.lines() {
        s.push_str("# ");
        s.push_str(l);
        s.push('\n');
    }
    s.push_str(STRUCTURE_CSV_HEADER);
    s.push('\n');
    for st in table.stations() {
        s.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            st.span_m,
            st.mass_per_length_kg_m,
            st.ei_flap_nm2,
            st.ei_edge_nm2,
            st.gj_nm2,
            st.flap_inertia_kg_m,
            st.edge_inertia_kg_m
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    const ELASTODYN: &str = include_str!("../../../data/nrel5mw/NRELOffshrBsline5MW_Blade.dat");
    const BEAMDYN: &str =
        include_str!("../../../data/nrel5mw/NRELOffshrBsline5MW_BeamDyn_Blade.dat");

    fn nrel() -> StructuralTable {
        let ed = read_elastodyn_blade(ELASTODYN, "ElastoDyn").unwrap();
        let bd = read_beamdyn_blade(BEAMDYN, "BeamDyn").unwrap();
        table_from_openfast(&ed, &bd, 61.5, 17_740.0 / 16_845.0 / 1.04536, "nrel").unwrap()
    }

    #[test]
    fn nrel5mw_openfast_files_give_the_published_blade_mass_and_moments() {
        let t = nrel();
        assert_eq!(t.stations().len(), 49);
        let m = t.mass_integrals();
        // Jonkman et al. 2009, Table 2-2: 17,740 kg; 363,231 kg m; 11,776,047 kg m².
        // The mass factor is defined from the trapezoidal mass 16,845 kg (rounded to
        // 1 kg), so the mass agrees to that rounding; the moments come from ElastoDyn's
        // own node integration, which differs from trapezoids by ~0.2 %.
        assert!((m.mass_kg - 17_740.0).abs() < 2.0, "{m:?}");
        assert!(
            (m.first_moment_kg_m / 363_231.0 - 1.0).abs() < 3e-3,
            "{m:?}"
        );
        assert!(
            (m.second_moment_kg_m2 / 11_776_047.0 - 1.0).abs() < 3e-3,
            "{m:?}"
        );
        // BeamDyn's K55 equals ElastoDyn's FlpStff at every station (same source data).
        let bd = read_beamdyn_blade(BEAMDYN, "BeamDyn").unwrap();
        for (s, b) in t.stations().iter().zip(&bd) {
            assert!((s.ei_flap_nm2 / b.ei_flap_nm2 - 1.0).abs() < 1e-6);
        }
        assert_eq!(t.stations()[0].gj_nm2, 5.5644e9);
    }

    #[test]
    fn crlf_and_lf_read_the_same() {
        let lf = ELASTODYN.replace("\r\n", "\n");
        assert_eq!(
            read_elastodyn_blade(&lf, "a").unwrap(),
            read_elastodyn_blade(ELASTODYN, "a").unwrap()
        );
    }

    /// The structure CSV on the `csv` crate: CRLF line ends, quoted cells
    /// (a quoted header name, a quoted number), comment and blank lines read
    /// as the plain LF file does, and an error after them still names the
    /// file's own line.
    #[test]
    fn structure_csv_with_crlf_quotes_and_comments_reads_like_plain_lf() {
        let plain =
            format!("{STRUCTURE_CSV_HEADER}\n0,100,1e9,2e9,1e8,1,2\n10,80,5e8,1e9,5e7,0.5,1\n");
        let want = parse_structure_csv(&plain, "plain.csv").unwrap();
        let quoted_header = STRUCTURE_CSV_HEADER.replacen("span_m", "\"span_m\"", 1);
        let fancy = format!(
            "# a comment, with a comma\r\n\r\n{quoted_header}\r\n \"0\" , 100,1e9,2e9,1e8,1,2\r\n  # indented comment\r\n10,80,5e8,1e9,5e7,0.5,\"1\"\r\n"
        );
        let got = parse_structure_csv(&fancy, "fancy.csv").unwrap();
        assert_eq!(got.stations(), want.stations());
        // line 6 of the file (after two comments and a blank line)
        let bad = fancy.replacen("0.5", "\"half\"", 1);
        let e = parse_structure_csv(&bad, "bad.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "bad.csv:6: field `flap_inertia_kg_m`: `half` is not a finite number"
        );
        let short = fancy.replacen(",\"1\"\r\n", "\r\n", 1);
        let e = parse_structure_csv(&short, "short.csv").unwrap_err();
        assert_eq!(
            e.to_string(),
            "short.csv:6: field `row`: expected 7 values, found 6"
        );
    }

    #[test]
    fn malformed_elastodyn_files_name_line_and_field() {
        let lf = ELASTODYN.replace("\r\n", "\n");
        let cases: Vec<(String, &str)> = vec![
            (lf.replace("49   NBlInpSt", "4.5   NBlInpSt"), "NBlInpSt"),
            (lf.replace("AdjBlMs", "AdjXXX"), "AdjBlMs"),
            (
                lf.replace("6.7893500E+02  1.8110000E+10", "6.7893500E+02  abc"),
                "FlpStff",
            ),
            (
                lf.lines().take(40).collect::<Vec<_>>().join("\n"),
                "NBlInpSt",
            ),
            (lf.replace("BMassDen", "Mass"), "BMassDen"),
        ];
        for (text, field) in cases {
            let err = read_elastodyn_blade(&text, "blade.dat").unwrap_err();
            let msg = err.to_string();
            assert!(msg.contains("blade.dat:") && msg.contains(field), "{msg}");
        }
    }

    #[test]
    fn invalid_tables_are_rejected_with_the_station_and_field() {
        let t = nrel();
        let mut st = t.stations().to_vec();
        st[3].mass_per_length_kg_m = -1.0;
        let e = StructuralTable::new(st, "x").unwrap_err().to_string();
        assert!(
            e.contains("station 3") && e.contains("mass_per_length_kg_m"),
            "{e}"
        );
        let mut st = t.stations().to_vec();
        st[5].span_m = st[4].span_m;
        let e = StructuralTable::new(st, "x").unwrap_err().to_string();
        assert!(e.contains("strictly increasing"), "{e}");
        let mut st = t.stations().to_vec();
        st[7].gj_nm2 = f64::NAN;
        assert!(StructuralTable::new(st, "x").is_err());
    }

    #[test]
    fn csv_round_trip_is_exact() {
        let t = nrel();
        let text = structure_csv(&t, "test\nsecond line");
        let back = parse_structure_csv(&text, "t.csv").unwrap();
        assert_eq!(back.stations(), t.stations());
        let bad = text.replacen("0,", "x,", 1);
        let e = parse_structure_csv(&bad, "t.csv").unwrap_err().to_string();
        assert!(e.contains("t.csv:"), "{e}");
    }

    #[test]
    fn interpolation_hits_stations_and_is_linear_between() {
        let t = nrel();
        let s = &t.stations()[10];
        assert_eq!(t.at(s.span_m).ei_flap_nm2, s.ei_flap_nm2);
        let (a, b) = (&t.stations()[20], &t.stations()[21]);
        let mid = t.at(0.5 * (a.span_m + b.span_m));
        assert!(
            (mid.mass_per_length_kg_m - 0.5 * (a.mass_per_length_kg_m + b.mass_per_length_kg_m))
                .abs()
                < 1e-9
        );
    }
}
