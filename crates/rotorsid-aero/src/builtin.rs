//! Built-in rigid rotors from the data embedded in the binary (`data/` at the
//! workspace root, see each folder's SOURCES.md): the NREL 5-MW and the NM80.

use crate::Error;
use crate::polar::{Interpolation, Polar, csv_table, table_value};
use crate::rotor::{Model, RotorBuilder, RotorSpec, SectionAirfoil, SectionSpec};

const NREL_BLADE: &str = include_str!("../../../data/nrel5mw/blade_aero.csv");
/// The eight NREL 5-MW AeroDyn v15 airfoil files, in `airfoil_id` order (1-based ids).
const NREL_AIRFOILS: [(&str, &str); 8] = [
    (
        "Cylinder1.dat",
        include_str!("../../../data/nrel5mw/Airfoils/Cylinder1.dat"),
    ),
    (
        "Cylinder2.dat",
        include_str!("../../../data/nrel5mw/Airfoils/Cylinder2.dat"),
    ),
    (
        "DU40_A17.dat",
        include_str!("../../../data/nrel5mw/Airfoils/DU40_A17.dat"),
    ),
    (
        "DU35_A17.dat",
        include_str!("../../../data/nrel5mw/Airfoils/DU35_A17.dat"),
    ),
    (
        "DU30_A17.dat",
        include_str!("../../../data/nrel5mw/Airfoils/DU30_A17.dat"),
    ),
    (
        "DU25_A17.dat",
        include_str!("../../../data/nrel5mw/Airfoils/DU25_A17.dat"),
    ),
    (
        "DU21_A17.dat",
        include_str!("../../../data/nrel5mw/Airfoils/DU21_A17.dat"),
    ),
    (
        "NACA64_A17.dat",
        include_str!("../../../data/nrel5mw/Airfoils/NACA64_A17.dat"),
    ),
];

const NM80_GEOMETRY: &str = include_str!("../../../data/nm80/geometry.csv");
/// FFA-W3 stand-ins with their relative thickness (data/airfoils/SOURCES.md).
const FFA_AIRFOILS: [(&str, f64, &str); 7] = [
    (
        "FFA-W3-211.csv",
        0.211,
        include_str!("../../../data/airfoils/FFA-W3-211.csv"),
    ),
    (
        "FFA-W3-241.csv",
        0.241,
        include_str!("../../../data/airfoils/FFA-W3-241.csv"),
    ),
    (
        "FFA-W3-270blend.csv",
        0.270,
        include_str!("../../../data/airfoils/FFA-W3-270blend.csv"),
    ),
    (
        "FFA-W3-301.csv",
        0.301,
        include_str!("../../../data/airfoils/FFA-W3-301.csv"),
    ),
    (
        "FFA-W3-330blend.csv",
        0.330,
        include_str!("../../../data/airfoils/FFA-W3-330blend.csv"),
    ),
    (
        "FFA-W3-360.csv",
        0.360,
        include_str!("../../../data/airfoils/FFA-W3-360.csv"),
    ),
    (
        "SNL-FFA-W3-500.csv",
        0.500,
        include_str!("../../../data/airfoils/SNL-FFA-W3-500.csv"),
    ),
];

/// NREL 5-MW: 3 blades, hub radius 1.5 m, tip radius 63 m, ρ = 1.225 kg/m³,
/// hub height 90 m (Jonkman et al. 2009); the 19 AeroDyn v15 nodes (radius =
/// 1.5 m + span) with their twist, chord and airfoil; aerodynamic centre and
/// load point at the quarter chord. No cone or tilt: the axisymmetric
/// idealisation (the turbine's 2.5° precone and 5° tilt are in
/// [`nrel5mw_published_spec`]).
pub fn nrel5mw_spec() -> RotorSpec {
    RotorSpec {
        n_blades: 3,
        hub_radius: 1.5,
        tip_radius: 63.0,
        cone: 0.0,
        tilt: 0.0,
        air_density: 1.225,
        hub_height: Some(90.0),
    }
}

/// The NREL 5-MW precone, 2.5° upwind (Jonkman et al. 2009, Table 1-1;
/// ElastoDyn `PreCone = -2.5`) as rotorsid's cone β (positive downwind) [deg].
pub const NREL5MW_CONE_DEG: f64 = -2.5;

/// The NREL 5-MW shaft tilt, 5° raising the upwind end (Table 1-1;
/// ElastoDyn `ShftTilt = -5`) as rotorsid's tilt τ [deg].
pub const NREL5MW_TILT_DEG: f64 = 5.0;

/// [`nrel5mw_spec`] with the turbine's published precone and shaft tilt
/// ([`NREL5MW_CONE_DEG`], [`NREL5MW_TILT_DEG`]): the geometry OpenFAST
/// computes, for like-for-like steady values (tilt makes the inflow skewed:
/// [`crate::bem_solve`] averages the rotor totals over azimuth). The section
/// radii stay measured along the coned blade axis, as AeroDyn's `BlSpn`.
pub fn nrel5mw_published_spec() -> RotorSpec {
    RotorSpec {
        cone: NREL5MW_CONE_DEG.to_radians(),
        tilt: NREL5MW_TILT_DEG.to_radians(),
        ..nrel5mw_spec()
    }
}

/// The NREL 5-MW rigid rotor with its published precone and tilt
/// ([`nrel5mw_published_spec`]).
pub fn nrel5mw_published(interpolation: Interpolation) -> Result<Model, Error> {
    nrel5mw_with(nrel5mw_published_spec(), interpolation)
}

/// The NREL 5-MW polars (AeroDyn v15 files), in `airfoil_id` order.
pub fn nrel5mw_polars() -> Result<Vec<Polar>, Error> {
    NREL_AIRFOILS
        .iter()
        .map(|(name, text)| Polar::from_aerodyn_str(text, name))
        .collect()
}

/// The NREL 5-MW rigid rotor with `spec` (start from [`nrel5mw_spec`]).
pub fn nrel5mw_with(spec: RotorSpec, interpolation: Interpolation) -> Result<Model, Error> {
    let mut b = RotorBuilder::new(spec, interpolation);
    for p in nrel5mw_polars()? {
        b = b.airfoil(p);
    }
    let name = "data/nrel5mw/blade_aero.csv";
    for (line, row) in csv_rows(NREL_BLADE, name, 4)? {
        let span = row[0];
        let id = row[3];
        if !(id >= 1.0 && id <= NREL_AIRFOILS.len() as f64 && id.fract() == 0.0) {
            return Err(Error::Parse {
                source_name: name.into(),
                line,
                field: "airfoil_id".into(),
                text: id.to_string(),
            });
        }
        b = b.section(SectionSpec {
            radius: spec.hub_radius + span,
            chord: row[2],
            twist: row[1].to_radians(),
            airfoil: SectionAirfoil::Index(id as usize - 1),
            aero_centre: 0.25,
            load_point: 0.25,
        });
    }
    b.build()
}

/// The NREL 5-MW rigid rotor of [`nrel5mw_spec`].
pub fn nrel5mw(interpolation: Interpolation) -> Result<Model, Error> {
    nrel5mw_with(nrel5mw_spec(), interpolation)
}

/// NM80: 3 blades, hub radius = the first station (1.24 m; the source gives no
/// separate hub radius), tip radius 40.04 m, ρ = 1.25 kg/m³ (the source model's
/// value; the shared estimate table used 1.225), no hub height (not in the source).
pub fn nm80_spec() -> RotorSpec {
    RotorSpec {
        n_blades: 3,
        hub_radius: 1.24,
        tip_radius: 40.04,
        cone: 0.0,
        tilt: 0.0,
        air_density: 1.25,
        hub_height: None,
    }
}

/// The NM80 rigid rotor with `spec` (start from [`nm80_spec`]): the 23 stations
/// of `data/nm80/geometry.csv`; polars by the source model's thickness bands:
/// t/c ≥ 90 % → cylinder (NREL `Cylinder1`, cd = 0.5); otherwise the FFA-W3
/// family (21.1 … 50 %) interpolated by thickness, with t/c clamped to it
/// (thinner than 21.1 % → FFA-W3-211, 50–90 % → SNL-FFA-W3-500). Aerodynamic
/// centre and load point at the quarter chord.
pub fn nm80_with(spec: RotorSpec, interpolation: Interpolation) -> Result<Model, Error> {
    let mut b = RotorBuilder::new(spec, interpolation);
    for (name, t, text) in FFA_AIRFOILS {
        b = b.airfoil(Polar::from_csv_str(text, name)?.with_thickness(t));
    }
    let cyl = FFA_AIRFOILS.len();
    // the cylinder takes part in no thickness interpolation: its thickness is
    // above every clamped section thickness
    b = b.airfoil(
        Polar::from_aerodyn_str(NREL_AIRFOILS[0].1, NREL_AIRFOILS[0].0)?.with_thickness(1.0),
    );
    let name = "data/nm80/geometry.csv";
    for (_, row) in csv_rows(NM80_GEOMETRY, name, 4)? {
        let t = row[3] / 100.0;
        let airfoil = if t >= 0.90 {
            SectionAirfoil::Index(cyl)
        } else {
            SectionAirfoil::Thickness(t.clamp(0.211, 0.500))
        };
        b = b.section(SectionSpec {
            radius: row[0],
            chord: row[1],
            twist: row[2].to_radians(),
            airfoil,
            aero_centre: 0.25,
            load_point: 0.25,
        });
    }
    b.build()
}

/// The NM80 rigid rotor of [`nm80_spec`].
pub fn nm80(interpolation: Interpolation) -> Result<Model, Error> {
    nm80_with(nm80_spec(), interpolation)
}

/// Rows of a numeric CSV with a header line: (1-based line, first `n_cols`
/// values), read with the `csv` crate ([`crate::polar::csv_table`]).
pub(crate) fn csv_rows(
    text: &str,
    name: &str,
    n_cols: usize,
) -> Result<Vec<(usize, Vec<f64>)>, Error> {
    let (_, header, records) = csv_table(text, name, false)?;
    records
        .iter()
        .map(|(line, fields)| {
            let row = (0..n_cols)
                .map(|c| {
                    let col = header
                        .get(c)
                        .cloned()
                        .unwrap_or_else(|| format!("column {}", c + 1));
                    table_value(fields, c, name, *line, &col)
                })
                .collect::<Result<Vec<f64>, Error>>()?;
            Ok((*line, row))
        })
        .collect()
}
