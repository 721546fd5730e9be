//! Derivation of the NM80-class blade's structural distributions.
//!
//! The NM80's distributed structural properties are not public. What is
//! public (`data/nm80/facts.md`): length 38.8 m, mass 9,590 kg, flapwise mass
//! moment of inertia about the root 2.0·10⁶ kg m², first non-rotating flap
//! frequency 0.955 Hz. The NREL 5-MW blade (61.5 m) supplies the *shape* of
//! the distributions. The derivation, step by step (`docs/nm80-blade.md`):
//!
//! 1. **Span**: every station scaled by s = 38.8/61.5 (ξ = span/L kept).
//! 2. **Mass**: μ(ξ) = c · μ_NREL(ξ) · e^(−dξ). A plain scaling cannot meet
//!    both the mass and the root inertia: J/(M L²) is 0.1755 for the NREL
//!    blade and 0.1385 for the NM80, whose mass sits closer to the root. The
//!    exponent d is solved for the ratio (J/(M L²) falls monotonically with d;
//!    bisection), then c for the mass.
//! 3. **Section inertias**: per unit length they scale as mass × length²:
//!    I(ξ) = I_NREL(ξ) · (μ(ξ)/μ_NREL(ξ)) · s².
//! 4. **Stiffness**: EI_flap, EI_edge and GJ are the NREL distributions times
//!    one factor each (k_f, k_e, k_t). Without structural twist and offsets the
//!    flap, edge and torsion modes of the non-rotating blade are uncoupled, so
//!    each family's frequencies scale exactly with the square root of its
//!    factor. k_f sets the first flap frequency to 0.955 Hz; k_e and k_t keep
//!    the NREL blade's first-edge/first-flap and first-torsion/first-flap
//!    frequency ratios, both computed with the **same** structural model as the
//!    one used for the analysis (a frequency oracle passed in by the caller), so
//!    the 0.955 Hz holds by construction for that model.

//!
//! The module also holds the NM80 **operating schedule** ([`nm80_schedule`]):
//! variable speed at λ = 7.6 up to 17.24 rpm, fine pitch 0.1°, and above
//! rated the pitch that holds the rated aerodynamic power. Where rated lies
//! is a choice ([`Rated`]): the built-in blade follows the project's rule,
//! 2.75 MW *aerodynamic* power ([`Nm80Operation::PUBLISHED`]; rated then falls
//! at about 12.3 m/s with our BEM and stand-in polars). The published 2.75 MW
//! is the *electrical* rating, and the reference study puts rated at 13 m/s;
//! [`Nm80Operation::REFERENCE_RATED_WIND`] places rated there, its rated
//! aerodynamic power being the rigid rotor's BEM power at 13 m/s, 17.24 rpm
//! and fine pitch (3.13 MW, an implied drivetrain efficiency of 0.88;
//! `docs/nm80-blade.md`, "Operating schedule").

use rotorsid_aero::Model as AeroModel;

use rotorsid_blade::{Schedule, Station, StructuralTable};

use crate::Error;

/// Where the schedule's rated point lies.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Rated {
    /// Rated aerodynamic power [W]: above rated the pitch holds it.
    AerodynamicPower(f64),
    /// Rated wind speed [m/s]: the rated aerodynamic power is the rotor's
    /// fine-pitch power at this wind speed and the rated rotor speed.
    WindSpeed(f64),
}

/// The NM80 operating facts the schedule is built from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Nm80Operation {
    /// Tip-speed ratio below rated rotor speed [-] (NM80.m: λ_n = 7.6).
    pub tip_speed_ratio: f64,
    /// Rated rotor speed [rad/s] (generator 1140 rpm / gearbox 66.12 = 17.24 rpm).
    pub rated_rotor_speed_rad_s: f64,
    /// Fine pitch below rated, positive towards feather [rad] (NM80.m: 0.1°).
    pub fine_pitch_rad: f64,
    /// Where rated lies.
    pub rated: Rated,
    /// Rated electrical power [W] (2.75 MW), for the implied efficiency.
    pub rated_electrical_power_w: f64,
}

impl Nm80Operation {
    /// The values of `data/nm80/facts.md` with the project's rule: rated
    /// aerodynamic power 2.75 MW (the built-in blade `nm80`).
    pub const PUBLISHED: Nm80Operation = Nm80Operation {
        tip_speed_ratio: 7.6,
        rated_rotor_speed_rad_s: 1140.0 / 66.12 * std::f64::consts::PI / 30.0,
        fine_pitch_rad: 0.1 * std::f64::consts::PI / 180.0,
        rated: Rated::AerodynamicPower(2.75e6),
        rated_electrical_power_w: 2.75e6,
    };

    /// The same facts with rated at the reference study's rated wind speed
    /// (§4.3: "rated wind speed (i.e. 13 m/s)"), 2.75 MW being electrical.
    pub const REFERENCE_RATED_WIND: Nm80Operation = Nm80Operation {
        rated: Rated::WindSpeed(13.0),
        ..Nm80Operation::PUBLISHED
    };
}

/// The rated aerodynamic power of the rigid rotor `aero` [W]: given, or its
/// steady power (the schedule's own BEM: annular, Prandtl tip and hub loss)
/// at the rated wind speed, rated rotor speed and fine pitch of `op`.
pub fn rated_aerodynamic_power(aero: &AeroModel, op: &Nm80Operation) -> Result<f64, Error> {
    let wind = match op.rated {
        Rated::AerodynamicPower(p) => return Ok(p),
        Rated::WindSpeed(w) => w,
    };
    // The same rule with an unreachable rated power: the fine-pitch point,
    // evaluated by exactly the code that evaluates the schedule itself.
    let probe = Schedule::Rule {
        tip_speed_ratio: op.tip_speed_ratio,
        rated_rotor_speed: op.rated_rotor_speed_rad_s,
        fine_pitch: op.fine_pitch_rad,
        rated_power: f64::INFINITY,
    };
    let s = probe.at(aero, wind)?;
    if s.point.rotor_speed < op.rated_rotor_speed_rad_s {
        return Err(Error::Calibration {
            what: "NM80 rated power".into(),
            why: format!("at the rated wind speed {wind} m/s the rotor is below its rated speed"),
        });
    }
    Ok(s.power)
}

/// The NM80 schedule for the rigid rotor `aero`: Ω = min(λ·U/R, Ω_rated),
/// fine pitch below rated, and above rated the pitch that holds the rated
/// aerodynamic power of [`rated_aerodynamic_power`].
pub fn nm80_schedule(aero: &AeroModel, op: &Nm80Operation) -> Result<Schedule, Error> {
    Ok(Schedule::Rule {
        tip_speed_ratio: op.tip_speed_ratio,
        rated_rotor_speed: op.rated_rotor_speed_rad_s,
        fine_pitch: op.fine_pitch_rad,
        rated_power: rated_aerodynamic_power(aero, op)?,
    })
}

/// The rated wind speed of a [`Schedule::Rule`] [m/s]: where the rated rotor
/// speed at fine pitch first gives the rated power (bisection on the fine-pitch
/// power to 1e-6 m/s between `lo` and `hi`); `None` for a table, or when rated
/// is not reached in the bracket.
pub fn rated_wind_speed(
    aero: &AeroModel,
    schedule: &Schedule,
    lo: f64,
    hi: f64,
) -> Result<Option<f64>, Error> {
    let Schedule::Rule {
        tip_speed_ratio,
        rated_rotor_speed,
        fine_pitch,
        rated_power,
    } = *schedule
    else {
        return Ok(None);
    };
    let probe = Schedule::Rule {
        tip_speed_ratio,
        rated_rotor_speed,
        fine_pitch,
        rated_power: f64::INFINITY,
    };
    let excess = |u: f64| probe.at(aero, u).map(|s| s.power - rated_power);
    let (mut a, mut b) = (lo, hi);
    if excess(a)? >= 0.0 || excess(b)? < 0.0 {
        return Ok(None);
    }
    while b - a > 1e-6 {
        let m = 0.5 * (a + b);
        if excess(m)? < 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    Ok(Some(0.5 * (a + b)))
}

/// The public NM80 facts the derivation meets.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Nm80Targets {
    /// Blade length along the pitch axis [m].
    pub length_m: f64,
    /// Blade mass [kg].
    pub mass_kg: f64,
    /// Flapwise mass moment of inertia about the blade root [kg m²].
    pub root_inertia_kg_m2: f64,
    /// First non-rotating flapwise natural frequency [Hz].
    pub first_flap_hz: f64,
}

impl Nm80Targets {
    /// The values of `data/nm80/facts.md` (source: NM80.m of
    /// iwoodsawyer/WindTurbineSim3D, after Hansen et al., Risø-I-2017).
    pub const PUBLISHED: Nm80Targets = Nm80Targets {
        length_m: 38.8,
        mass_kg: 9590.0,
        root_inertia_kg_m2: 2.0e6,
        first_flap_hz: 0.955,
    };
}

/// First non-rotating natural frequencies of a blade [Hz]: what the stiffness
/// calibration needs from a structural model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FirstFrequencies {
    /// First flapwise bending [Hz].
    pub flap_hz: f64,
    /// First edgewise (lag) bending [Hz].
    pub edge_hz: f64,
    /// First torsion [Hz].
    pub torsion_hz: f64,
}

/// What the derivation found, for the documentation table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Derivation {
    /// Span scale s [-].
    pub span_scale: f64,
    /// Mass-distribution exponent d [-].
    pub mass_exponent: f64,
    /// Mass factor c [-].
    pub mass_factor: f64,
    /// Stiffness factors on the NREL flap EI, edge EI and GJ [-].
    pub stiffness_factors: [f64; 3],
    /// The NREL blade's first frequencies with the caller's model [Hz].
    pub nrel_frequencies: FirstFrequencies,
    /// The derived blade's first frequencies with the caller's model [Hz].
    pub derived_frequencies: FirstFrequencies,
    /// The derived table.
    pub table: StructuralTable,
}

/// J/(M L²) of a table.
fn inertia_ratio(t: &StructuralTable) -> f64 {
    let m = t.mass_integrals();
    m.second_moment_kg_m2 / (m.mass_kg * t.length_m().powi(2))
}

/// Steps 1–3: the span- and mass-scaled table (stiffness still NREL's).
pub fn scale_mass(
    nrel: &StructuralTable,
    targets: &Nm80Targets,
) -> Result<(StructuralTable, f64, f64, f64), Error> {
    let s = targets.length_m / nrel.length_m();
    let target_ratio = targets.root_inertia_kg_m2 / (targets.mass_kg * targets.length_m.powi(2));
    let shaped = |d: f64, c: f64| {
        nrel.map("NM80-class blade derived from the NREL 5-MW blade", |st| {
            let xi = st.span_m / nrel.length_m();
            let w = c * (-d * xi).exp();
            Station {
                span_m: st.span_m * s,
                mass_per_length_kg_m: st.mass_per_length_kg_m * w,
                flap_inertia_kg_m: st.flap_inertia_kg_m * w * s * s,
                edge_inertia_kg_m: st.edge_inertia_kg_m * w * s * s,
                ..st.clone()
            }
        })
    };
    // Bisection on d: the ratio decreases monotonically as mass moves to the root.
    let (mut lo, mut hi) = (-20.0_f64, 20.0_f64);
    let f = |d: f64| -> Result<f64, Error> { Ok(inertia_ratio(&shaped(d, 1.0)?) - target_ratio) };
    let (flo, fhi) = (f(lo)?, f(hi)?);
    if !(flo > 0.0 && fhi < 0.0) {
        return Err(Error::Calibration {
            what: "mass distribution exponent".into(),
            why: format!(
                "target J/(M L²) = {target_ratio:.4} is outside what e^(-dξ) reshaping reaches"
            ),
        });
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid)? > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    let d = 0.5 * (lo + hi);
    let c = targets.mass_kg / shaped(d, 1.0)?.mass_integrals().mass_kg;
    Ok((shaped(d, c)?, s, d, c))
}

/// The whole derivation (steps 1–4) with the caller's frequency oracle
/// (typically: the super-element model of the table at standstill, aero off).
pub fn derive_nm80(
    nrel: &StructuralTable,
    targets: &Nm80Targets,
    mut frequencies: impl FnMut(&StructuralTable) -> Result<FirstFrequencies, Error>,
) -> Result<Derivation, Error> {
    let nrel_f = frequencies(nrel)?;
    let (massed, s, d, c) = scale_mass(nrel, targets)?;
    let f0 = frequencies(&massed)?;
    let edge_target = targets.first_flap_hz * nrel_f.edge_hz / nrel_f.flap_hz;
    let torsion_target = targets.first_flap_hz * nrel_f.torsion_hz / nrel_f.flap_hz;
    // Uncoupled families: f ∝ sqrt(k) exactly.
    let k = [
        (targets.first_flap_hz / f0.flap_hz).powi(2),
        (edge_target / f0.edge_hz).powi(2),
        (torsion_target / f0.torsion_hz).powi(2),
    ];
    let table = massed.map(massed.source().to_owned(), |st| Station {
        ei_flap_nm2: st.ei_flap_nm2 * k[0],
        ei_edge_nm2: st.ei_edge_nm2 * k[1],
        gj_nm2: st.gj_nm2 * k[2],
        ..st.clone()
    })?;
    let derived = frequencies(&table)?;
    Ok(Derivation {
        span_scale: s,
        mass_exponent: d,
        mass_factor: c,
        stiffness_factors: k,
        nrel_frequencies: nrel_f,
        derived_frequencies: derived,
        table,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nrel() -> StructuralTable {
        super::super::nrel5mw_structure().unwrap()
    }

    /// Rayleigh-quotient frequencies with the cantilever shape φ = ξ² (flap,
    /// edge) and φ = ξ (torsion): an independent, crude oracle whose frequencies
    /// also scale with sqrt(stiffness) — enough to test the calibration logic.
    fn rayleigh(t: &StructuralTable) -> Result<FirstFrequencies, Error> {
        let l = t.length_m();
        let (mut kf, mut ke, mut kt, mut m2, mut j1) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let st = t.stations();
        for w in st.windows(2) {
            let h = w[1].span_m - w[0].span_m;
            for s in [&w[0], &w[1]] {
                let xi = s.span_m / l;
                let phi2 = 2.0 / (l * l); // φ'' of ξ²
                kf += 0.5 * h * s.ei_flap_nm2 * phi2 * phi2;
                ke += 0.5 * h * s.ei_edge_nm2 * phi2 * phi2;
                kt += 0.5 * h * s.gj_nm2 / (l * l);
                m2 += 0.5 * h * s.mass_per_length_kg_m * xi.powi(4);
                j1 += 0.5 * h * s.polar_inertia_kg_m() * xi * xi;
            }
        }
        let hz = |k: f64, m: f64| (k / m).sqrt() / (2.0 * std::f64::consts::PI);
        Ok(FirstFrequencies {
            flap_hz: hz(kf, m2),
            edge_hz: hz(ke, m2),
            torsion_hz: hz(kt, j1),
        })
    }

    #[test]
    fn derived_blade_meets_every_published_fact() {
        let t = Nm80Targets::PUBLISHED;
        let d = derive_nm80(&nrel(), &t, rayleigh).unwrap();
        let m = d.table.mass_integrals();
        assert!((d.table.length_m() - 38.8).abs() < 1e-12);
        // Mass and root inertia: solved to bisection precision (1e-15 in d).
        assert!((m.mass_kg / 9590.0 - 1.0).abs() < 1e-12, "{m:?}");
        assert!((m.second_moment_kg_m2 / 2.0e6 - 1.0).abs() < 1e-9, "{m:?}");
        // Mass moves to the root: positive exponent.
        assert!(d.mass_exponent > 0.0, "{}", d.mass_exponent);
        // Frequencies: exact sqrt scaling of uncoupled families.
        let f = d.derived_frequencies;
        assert!((f.flap_hz - 0.955).abs() < 1e-12, "{f:?}");
        let n = d.nrel_frequencies;
        assert!((f.edge_hz / f.flap_hz - n.edge_hz / n.flap_hz).abs() < 1e-12);
        assert!((f.torsion_hz / f.flap_hz - n.torsion_hz / n.flap_hz).abs() < 1e-12);
    }

    #[test]
    fn rated_power_is_the_fine_pitch_power_at_the_rated_wind_speed() {
        let aero = rotorsid_aero::builtin::nm80(rotorsid_aero::Interpolation::Smooth).unwrap();
        let op = Nm80Operation::REFERENCE_RATED_WIND;
        let p = rated_aerodynamic_power(&aero, &op).unwrap();
        // an independent evaluation: the annular BEM at 13 m/s, 17.24 rpm, 0.1°
        let mut data = rotorsid_aero::Data::new(&aero);
        let point = rotorsid_aero::OperatingPoint::axial(
            13.0,
            op.rated_rotor_speed_rad_s,
            op.fine_pitch_rad,
        );
        let params =
            rotorsid_aero::SolveParams::tight(rotorsid_aero::InductionLayout::Annular, true, true);
        let s = rotorsid_aero::bem_solve(&aero, &mut data, &point, &params).unwrap();
        assert_eq!(p, s.power);
        // above the 2.75 MW electrical rating by a plausible loss (5–15 %)
        let eta = op.rated_electrical_power_w / p;
        assert!((0.85..0.95).contains(&eta), "{eta}");
        // the schedule holds it: fine pitch at 13 m/s, pitched just above,
        // and its rated wind speed found back by bisection
        let sched = nm80_schedule(&aero, &op).unwrap();
        assert_eq!(
            sched.at(&aero, 13.0).unwrap().point.pitch,
            op.fine_pitch_rad
        );
        assert!(sched.at(&aero, 13.2).unwrap().point.pitch > op.fine_pitch_rad);
        let u = rated_wind_speed(&aero, &sched, 9.6, 20.0).unwrap().unwrap();
        assert!((u - 13.0).abs() < 1e-5, "{u}");
    }

    #[test]
    fn published_rule_holds_2_75_mw_aerodynamic_and_is_rated_below_13_m_s() {
        let aero = rotorsid_aero::builtin::nm80(rotorsid_aero::Interpolation::Smooth).unwrap();
        let sched = nm80_schedule(&aero, &Nm80Operation::PUBLISHED).unwrap();
        assert!(matches!(sched, Schedule::Rule { rated_power, .. } if rated_power == 2.75e6));
        let u = rated_wind_speed(&aero, &sched, 9.6, 20.0).unwrap().unwrap();
        // the fine-pitch power is below 2.75 MW just under u and above it at u
        let p = |w: f64| {
            Schedule::Rule {
                tip_speed_ratio: 7.6,
                rated_rotor_speed: Nm80Operation::PUBLISHED.rated_rotor_speed_rad_s,
                fine_pitch: Nm80Operation::PUBLISHED.fine_pitch_rad,
                rated_power: f64::INFINITY,
            }
            .at(&aero, w)
            .unwrap()
            .power
        };
        assert!(p(u - 1e-5) < 2.75e6 && p(u + 1e-5) > 2.75e6, "{u}");
        // facts.md's estimate puts it at about 12.7 m/s (±2° in pitch)
        assert!((11.5..13.0).contains(&u), "{u}");
    }

    #[test]
    fn rated_wind_speed_below_rated_rotor_speed_is_a_calibration_error() {
        let aero = rotorsid_aero::builtin::nm80(rotorsid_aero::Interpolation::Smooth).unwrap();
        // 17.24 rpm at λ = 7.6 needs 9.5 m/s: at 8 m/s the rotor is slower
        let op = Nm80Operation {
            rated: Rated::WindSpeed(8.0),
            ..Nm80Operation::PUBLISHED
        };
        let e = rated_aerodynamic_power(&aero, &op).unwrap_err().to_string();
        assert!(e.contains("below its rated speed"), "{e}");
    }

    #[test]
    fn unreachable_inertia_ratio_is_a_calibration_error() {
        // J/(M L²) of a physical beam is at most 1 (all mass at the tip).
        let t = Nm80Targets {
            root_inertia_kg_m2: 2.0e7,
            ..Nm80Targets::PUBLISHED
        };
        let e = scale_mass(&nrel(), &t).unwrap_err().to_string();
        assert!(e.contains("mass distribution exponent"), "{e}");
    }
}
