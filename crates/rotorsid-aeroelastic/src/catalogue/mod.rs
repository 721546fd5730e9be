//! The built-in blades (`nm80`, `nrel5mw`, embedded from `data/`) and the
//! NM80-class derivation with its frequency oracle: above the blade data
//! types ([`rotorsid_blade`]) they use and the structural model
//! ([`crate::linear::structural_modes`]) the oracle needs.

pub mod nm80_derivation;

use rotorsid_aero::{Interpolation, Model as AeroModel, builtin};
use rotorsid_blade::{
    Blade, Schedule, StructuralTable, parse_structure_csv, read_beamdyn_blade,
    read_elastodyn_blade, table_from_openfast,
};

pub use nm80_derivation::{
    Derivation, FirstFrequencies, Nm80Operation, Nm80Targets, Rated, derive_nm80,
};

use crate::Error;
use crate::linear::structural_modes;

const NREL_ED: &str = include_str!("../../../../data/nrel5mw/NRELOffshrBsline5MW_Blade.dat");
const NREL_BD: &str =
    include_str!("../../../../data/nrel5mw/NRELOffshrBsline5MW_BeamDyn_Blade.dat");
const NM80_STRUCTURE: &str = include_str!("../../../../data/nm80/structure.csv");

/// Mass factor reproducing the NREL 5-MW blade's published 17,740 kg (see
/// [`table_from_openfast`]).
pub const NREL_EXTRA_MASS_FACTOR: f64 = 17_740.0 / 16_845.0 / 1.04536;

/// The NREL 5-MW structural table from its OpenFAST files (embedded copies of
/// `data/nrel5mw`).
pub fn nrel5mw_structure() -> Result<StructuralTable, Error> {
    Ok(nrel5mw_structure_with(NREL_EXTRA_MASS_FACTOR)?)
}

/// The NREL 5-MW structural table with another factor on the ElastoDyn
/// density (as a blade file's `mass_factor` gives it).
fn nrel5mw_structure_with(mass_factor: f64) -> Result<StructuralTable, rotorsid_blade::Error> {
    let ed = read_elastodyn_blade(NREL_ED, "data/nrel5mw/NRELOffshrBsline5MW_Blade.dat")?;
    let bd = read_beamdyn_blade(
        NREL_BD,
        "data/nrel5mw/NRELOffshrBsline5MW_BeamDyn_Blade.dat",
    )?;
    table_from_openfast(&ed, &bd, 61.5, mass_factor, "NREL 5-MW blade")
}

/// The NM80-class structural table as committed in `data/nm80/structure.csv`
/// (derived by [`derive_nm80_structure`]; a test re-derives and compares).
pub fn nm80_structure() -> Result<StructuralTable, Error> {
    Ok(parse_structure_csv(
        NM80_STRUCTURE,
        "data/nm80/structure.csv",
    )?)
}

/// The standstill, aero-off first frequencies of a structural table with the
/// analysis model (`n_elements` super-elements): the NM80 derivation's oracle.
pub fn standstill_frequencies(
    table: &StructuralTable,
    root_radius: f64,
    n_elements: usize,
) -> Result<FirstFrequencies, Error> {
    let modes = structural_modes(table, root_radius, n_elements, 0.0, 0.0, 0.0)?;
    let pick = |label: &str| {
        modes
            .iter()
            .find(|m| m.label == label)
            .map(|m| m.frequency_hz)
            .ok_or_else(|| Error::Calibration {
                what: "frequency oracle".into(),
                why: format!("no `{label}` mode among the structural modes"),
            })
    };
    Ok(FirstFrequencies {
        flap_hz: pick("1st flap")?,
        edge_hz: pick("1st lag")?,
        torsion_hz: pick("1st torsion")?,
    })
}

/// Derive the NM80-class table from the embedded NREL 5-MW files with the
/// 3-element super-element model as frequency oracle (root at 1.24 m).
pub fn derive_nm80_structure() -> Result<Derivation, Error> {
    let nrel = nrel5mw_structure()?;
    derive_nm80(&nrel, &Nm80Targets::PUBLISHED, |t| {
        standstill_frequencies(t, 0.0, 3)
    })
}

/// The NM80 schedule of `data/nm80/facts.md` for the rigid rotor `aero`:
/// λ = 7.6, 17.24 rpm rated, 0.1° fine pitch, 2.75 MW rated aerodynamic
/// power ([`Nm80Operation::PUBLISHED`]; the reference study's rated wind
/// speed is the alternative [`Nm80Operation::REFERENCE_RATED_WIND`]).
pub fn nm80_schedule(aero: &AeroModel) -> Result<Schedule, Error> {
    nm80_derivation::nm80_schedule(aero, &Nm80Operation::PUBLISHED)
}

/// The NREL 5-MW schedule rule (Jonkman et al. 2009): λ = 7.55, 12.1 rpm
/// rated, 0° fine pitch, 5.296610 MW rated mechanical power.
pub fn nrel5mw_schedule() -> Schedule {
    Schedule::Rule {
        tip_speed_ratio: 7.55,
        rated_rotor_speed: 12.1 * std::f64::consts::PI / 30.0,
        fine_pitch: 0.0,
        rated_power: 5.296_61e6,
    }
}

/// The built-in NM80-class blade (structure `data/nm80/structure.csv`,
/// aerodynamics `rotorsid_aero::builtin::nm80` with smooth polars), without
/// structural damping: its source data give none for the blade
/// (`data/nm80/facts.md`) and the reference study's blade is undamped.
pub fn nm80() -> Result<Blade, Error> {
    let aero = builtin::nm80(Interpolation::Smooth)?;
    let schedule = nm80_schedule(&aero)?;
    Ok(Blade::new("nm80", nm80_structure()?, aero, schedule)?)
}

/// The NREL 5-MW blade's structural damping, 0.477465 % of critical on
/// every mode (ElastoDyn's `BldFlDmp(1)`, `BldFlDmp(2)`, `BldEdDmp(1)` in
/// `data/nrel5mw/NRELOffshrBsline5MW_Blade.dat`; Jonkman et al. 2009: a 3 %
/// logarithmic decrement) [-].
pub const NREL5MW_STRUCTURAL_DAMPING: f64 = 0.477465e-2;

/// The built-in NREL 5-MW blade (structure from its ElastoDyn + BeamDyn
/// files, aerodynamics `rotorsid_aero::builtin::nrel5mw` with smooth polars)
/// with the turbine's 2.5° upwind precone (`builtin::NREL5MW_CONE_DEG`) and
/// its structural damping ([`NREL5MW_STRUCTURAL_DAMPING`]). The 5° shaft
/// tilt is not in the isolated blade: with it the inflow changes with
/// azimuth and the blade has no steady state to linearize about (the
/// rigid-rotor BEM, `builtin::nrel5mw_published`, averages it over azimuth).
pub fn nrel5mw() -> Result<Blade, Error> {
    let spec = rotorsid_aero::RotorSpec {
        cone: builtin::NREL5MW_CONE_DEG.to_radians(),
        ..builtin::nrel5mw_spec()
    };
    let aero = builtin::nrel5mw_with(spec, Interpolation::Smooth)?;
    Ok(
        Blade::new("nrel5mw", nrel5mw_structure()?, aero, nrel5mw_schedule())?
            .with_structural_damping(NREL5MW_STRUCTURAL_DAMPING)?,
    )
}

/// A built-in blade by name (`nm80`, `nrel5mw`).
pub fn builtin_blade(name: &str) -> Option<Result<Blade, Error>> {
    match name {
        "nm80" => Some(nm80()),
        "nrel5mw" => Some(nrel5mw()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The blade file's NREL 5-MW (`mass_factor = 1.0074341`, the 8-digit
    /// [`NREL_EXTRA_MASS_FACTOR`], relative 1.7e-7) and the built-in have
    /// the same standstill flap and edge frequencies: a mass factor f moves
    /// them by f^(−1/2), 1e-7 here, well inside 1e-5.
    #[test]
    fn the_blade_file_mass_factor_gives_the_builtin_frequencies() {
        let file = nrel5mw_structure_with(1.0074341).unwrap();
        let builtin = nrel5mw().unwrap();
        let f = standstill_frequencies(&file, 1.5, 3).unwrap();
        let g = standstill_frequencies(&builtin.structure, 1.5, 3).unwrap();
        assert!(
            (f.flap_hz / g.flap_hz - 1.0).abs() < 1e-5
                && (f.edge_hz / g.edge_hz - 1.0).abs() < 1e-5,
            "{f:?} vs {g:?}"
        );
    }
}
