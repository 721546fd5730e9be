//! A blade as the coupled system needs it: distributed structure, the rigid
//! aerodynamic rotor it belongs to, and its operating schedule; the
//! strip-centre resampling of the aerodynamic sections used by the coupling.

use rotorsid_aero::{
    Model as AeroModel, OperatingPoint, Polar, RotorBuilder, SectionAirfoil, SectionSpec,
    SolveParams, bem_solve, blend,
};

use crate::Error;
use crate::structure::StructuralTable;

/// Wind speed → rotor speed and pitch.
#[derive(Debug, Clone, PartialEq)]
pub enum Schedule {
    /// Variable-speed rule: Ω = min(λ·U/R, Ω_rated), pitch = fine pitch
    /// below rated; above rated the pitch (towards feather) for which the
    /// steady aerodynamic power of the rigid rotor (annular BEM, Prandtl tip
    /// and hub loss) equals the rated power (root find on pitch).
    Rule {
        /// Tip-speed ratio below rated [-].
        tip_speed_ratio: f64,
        /// Rated (maximum) rotor speed [rad/s].
        rated_rotor_speed: f64,
        /// Pitch below rated [rad].
        fine_pitch: f64,
        /// Rated aerodynamic power [W].
        rated_power: f64,
    },
    /// A table, linearly interpolated (clamped at its ends).
    Table(Vec<SchedulePoint>),
}

/// One point of an operating schedule.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SchedulePoint {
    /// Wind speed [m/s].
    pub wind_speed: f64,
    /// Rotor speed [rad/s].
    pub rotor_speed: f64,
    /// Pitch, positive towards feather [rad].
    pub pitch: f64,
}

/// A resolved operating point with the rigid-rotor aerodynamic power that
/// fixed it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ScheduledPoint {
    /// Wind speed, rotor speed and pitch.
    pub point: SchedulePoint,
    /// Steady aerodynamic power of the rigid rotor (annular BEM) [W].
    pub power: f64,
    /// Steady thrust of the rigid rotor (annular BEM) [N].
    pub thrust: f64,
}

/// The BEM knobs of the schedule's power evaluation.
fn schedule_bem() -> SolveParams {
    SolveParams::tight(rotorsid_aero::InductionLayout::Annular, true, true)
}

impl Schedule {
    /// The operating point at `wind_speed` [m/s] for the rotor `aero`.
    pub fn at(&self, aero: &AeroModel, wind_speed: f64) -> Result<ScheduledPoint, Error> {
        if !(wind_speed > 0.0 && wind_speed.is_finite()) {
            return Err(Error::Schedule {
                wind_speed,
                why: "the wind speed must be finite and > 0".into(),
            });
        }
        let mut data = rotorsid_aero::Data::new(aero);
        let eval = |data: &mut rotorsid_aero::Data, omega: f64, pitch: f64| {
            let op = OperatingPoint::axial(wind_speed, omega, pitch);
            bem_solve(aero, data, &op, &schedule_bem())
                .map_err(|source| Error::ScheduleBem { wind_speed, source })
        };
        match self {
            Schedule::Table(points) => {
                let p = interpolate_table(points, wind_speed);
                let s = eval(&mut data, p.rotor_speed, p.pitch)?;
                Ok(ScheduledPoint {
                    point: p,
                    power: s.power,
                    thrust: s.thrust,
                })
            }
            Schedule::Rule {
                tip_speed_ratio,
                rated_rotor_speed,
                fine_pitch,
                rated_power,
            } => {
                let omega =
                    (tip_speed_ratio * wind_speed / aero.tip_radius()).min(*rated_rotor_speed);
                let s0 = eval(&mut data, omega, *fine_pitch)?;
                let done = |pitch: f64, s: rotorsid_aero::RotorSummary| ScheduledPoint {
                    point: SchedulePoint {
                        wind_speed,
                        rotor_speed: omega,
                        pitch,
                    },
                    power: s.power,
                    thrust: s.thrust,
                };
                if s0.power <= *rated_power {
                    return Ok(done(*fine_pitch, s0));
                }
                // Above rated: bisection on pitch (power falls as the blade feathers).
                let (mut lo, mut hi) = (*fine_pitch, fine_pitch + 45f64.to_radians());
                let s_hi = eval(&mut data, omega, hi)?;
                if s_hi.power > *rated_power {
                    return Err(Error::Schedule {
                        wind_speed,
                        why: format!(
                            "power {:.3} MW still above rated at 45° pitch",
                            s_hi.power / 1e6
                        ),
                    });
                }
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if eval(&mut data, omega, mid)?.power > *rated_power {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                    if hi - lo < 1e-10 {
                        break;
                    }
                }
                let pitch = 0.5 * (lo + hi);
                let s = eval(&mut data, omega, pitch)?;
                Ok(done(pitch, s))
            }
        }
    }
}

fn interpolate_table(points: &[SchedulePoint], u: f64) -> SchedulePoint {
    let n = points.len();
    if u <= points[0].wind_speed {
        return SchedulePoint {
            wind_speed: u,
            ..points[0]
        };
    }
    if u >= points[n - 1].wind_speed {
        return SchedulePoint {
            wind_speed: u,
            ..points[n - 1]
        };
    }
    let k = points
        .partition_point(|p| p.wind_speed <= u)
        .clamp(1, n - 1);
    let (a, b) = (points[k - 1], points[k]);
    let w = (u - a.wind_speed) / (b.wind_speed - a.wind_speed);
    SchedulePoint {
        wind_speed: u,
        rotor_speed: a.rotor_speed + w * (b.rotor_speed - a.rotor_speed),
        pitch: a.pitch + w * (b.pitch - a.pitch),
    }
}

/// A blade: structure along the span (span 0 at the rotor's hub radius),
/// the rigid aerodynamic rotor it belongs to and its schedule.
#[derive(Debug, Clone)]
pub struct Blade {
    /// Name (for records and reports).
    pub name: String,
    /// Distributed structural properties (span from the blade root) [SI].
    pub structure: StructuralTable,
    /// The rigid rotor: sections as described, polars, blades, hub and tip
    /// radius, cone, air density.
    pub aero: AeroModel,
    /// The operating schedule.
    pub schedule: Schedule,
    /// Structural damping ratio of every mode of the non-rotating blade
    /// (ElastoDyn's `BldFlDmp`/`BldEdDmp`, as a fraction of critical, not
    /// in %) [-]; 0 for an undamped structure. Set by
    /// [`Blade::with_structural_damping`]; the coupled blade turns it into
    /// the damping matrix C = M Φ diag(2ζωᵢ) Φᵀ M of those modes.
    pub structural_damping: f64,
}

impl Blade {
    /// Validate that structure and aerodynamics describe the same blade:
    /// root at the hub radius, tip at the tip radius (within 1 mm).
    pub fn new(
        name: impl Into<String>,
        structure: StructuralTable,
        aero: AeroModel,
        schedule: Schedule,
    ) -> Result<Self, Error> {
        let name = name.into();
        let spec = aero.spec();
        let tip = spec.hub_radius + structure.length_m();
        if (tip - spec.tip_radius).abs() > 1e-3 {
            return Err(Error::Mismatch {
                blade: name,
                why: format!(
                    "hub radius {} m + structural length {} m = {tip} m, but the tip radius is {} m",
                    spec.hub_radius,
                    structure.length_m(),
                    spec.tip_radius
                ),
            });
        }
        if let Schedule::Table(p) = &schedule {
            let ok = !p.is_empty()
                && p.windows(2).all(|w| w[1].wind_speed > w[0].wind_speed)
                && p.iter().all(|x| {
                    x.wind_speed.is_finite() && x.rotor_speed.is_finite() && x.pitch.is_finite()
                });
            if !ok {
                return Err(Error::Mismatch {
                    blade: name,
                    why: "the schedule table must be non-empty, finite, with strictly increasing wind speeds".into(),
                });
            }
        }
        Ok(Self {
            name,
            structure,
            aero,
            schedule,
            structural_damping: 0.0,
        })
    }

    /// The same blade with structural damping ratio `ratio` of critical on
    /// every non-rotating mode ([`Blade::structural_damping`]); `ratio` must
    /// be finite, ≥ 0 and < 1 (a ratio, not a percentage).
    pub fn with_structural_damping(self, ratio: f64) -> Result<Self, Error> {
        if !(ratio.is_finite() && (0.0..1.0).contains(&ratio)) {
            return Err(Error::Mismatch {
                blade: self.name,
                why: format!(
                    "the structural damping ratio must be finite, >= 0 and < 1 (of critical), got {ratio}"
                ),
            });
        }
        Ok(Self {
            structural_damping: ratio,
            ..self
        })
    }

    /// Rotor radius R [m].
    pub fn tip_radius(&self) -> f64 {
        self.aero.tip_radius()
    }

    /// Blade root (hub) radius [m].
    pub fn root_radius(&self) -> f64 {
        self.aero.spec().hub_radius
    }
}

/// The aerodynamic model of the coupling: one section at the centre of each
/// strip between consecutive described sections, chord and twist linearly
/// interpolated, the polar of the two neighbours (or their 50/50 blend when
/// they differ), span weight = the strip width. This keeps every aerodynamic
/// point away from the exact hub and tip radius, where the Prandtl factor
/// vanishes and the quasi-steady a′ is meaningless, and makes the load sum a
/// midpoint rule over the described blade.
pub fn strip_centre_model(aero: &AeroModel) -> Result<AeroModel, Error> {
    let secs = aero.sections();
    if secs.len() < 2 {
        return Err(Error::Mismatch {
            blade: "aerodynamic model".into(),
            why: "strip centres need at least two sections".into(),
        });
    }
    let mut b = RotorBuilder::new(*aero.spec(), aero.interpolation());
    let mut polars: Vec<Polar> = aero.polars().to_vec();
    let mut blends: Vec<(usize, usize, usize)> = Vec::new();
    let mut specs = Vec::new();
    let mut weights = Vec::new();
    for w in secs.windows(2) {
        let (s0, s1) = (&w[0], &w[1]);
        let polar = if s0.polar == s1.polar {
            s0.polar
        } else if let Some(&(_, _, k)) = blends
            .iter()
            .find(|(a, c, _)| *a == s0.polar && *c == s1.polar)
        {
            k
        } else {
            polars.push(blend(
                &aero.polars()[s0.polar],
                &aero.polars()[s1.polar],
                0.5,
            ));
            let k = polars.len() - 1;
            blends.push((s0.polar, s1.polar, k));
            k
        };
        specs.push(SectionSpec {
            radius: 0.5 * (s0.radius + s1.radius),
            chord: 0.5 * (s0.chord + s1.chord),
            twist: 0.5 * (s0.twist + s1.twist),
            airfoil: SectionAirfoil::Index(polar),
            aero_centre: 0.5 * (s0.aero_centre + s1.aero_centre),
            load_point: 0.5 * (s0.load_point + s1.load_point),
        });
        weights.push(s1.radius - s0.radius);
    }
    for p in polars {
        b = b.airfoil(p);
    }
    for s in specs {
        b = b.section(s);
    }
    Ok(b.span_weights(weights).build()?)
}
