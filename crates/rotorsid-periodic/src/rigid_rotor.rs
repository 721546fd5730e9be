//! The rigid flap–lag rotor through the general crates: a rigid blade on a
//! lag and a flap hinge built with `rotorsid-multibody`, loaded by
//! `rotorsid-aero`, with gravity, yaw misalignment, yaw rate, wind shear and
//! cross-flow; its periodic steady state, periodic identification and
//! Floquet analysis against its own exact monodromy.
//!
//! # The model
//! * **Structure** ([`RigidBlade`]): on a hub turning at constant Ω (cone from
//!   the aerodynamic model, no tilt, prescribed yaw rate), a dummy body on a
//!   lag hinge at radius e (axis −x of the coned root frame: ζ > 0 lags,
//!   against the rotation), then the blade on a flap hinge at the same point
//!   (axis +y of the dummy frame: β > 0 flaps downwind), each hinge with a
//!   linear spring (and the lag hinge with a damper). The blade is one rigid
//!   body: mass m, first and second mass moments S, I₂ about the hinge and the
//!   spanwise integrals of the section inertias J_f (thickness spread, about
//!   the chord) and J_e (chord spread) — a distributed blade lumped
//!   ([`RigidBlade::from_table`]). Hinge springs from the blade's first flap
//!   and edge frequencies or from chosen rotating frequencies ([`Springs`]).
//! * **Aerodynamics**: at every strip-centre section point the relative flow
//!   is formed here, in the deflected section frame, from the inertial section
//!   velocity of the multibody kinematics and the free stream of
//!   `rotorsid_aero::free_stream_in_blade_frame` evaluated at the section's
//!   actual position (so shear sees the actual height, cross-flow and yaw are
//!   projected on the flapped and lagged blade), minus a frozen induced
//!   velocity (axial `a V cos γ` along the shaft, swirl `a′ Ω r`; from a steady
//!   annular BEM at the axial wind, or a stated uniform `a`, [`FrozenInduction`]).
//!   `rotorsid_aero::blade_loads` then gives the section loads from that
//!   relative flow: it is called with a still-air, non-rotating operating
//!   point and the relative flow passed as the section motion, because its own
//!   free stream is evaluated in the undeflected (coned) blade frame and the
//!   flapping blade needs it in the deflected one (β·Ū₀ terms of the
//!   reference equations). Loads are applied in the blade body frame.
//! * **Periodicity**: the wind turns with the nacelle (constant misalignment γ
//!   under a constant yaw rate, the reference equations' quasi-steady
//!   assumption), and gravity is along the yaw axis, so the equations are
//!   periodic in t with period T = 2π/Ω.
//!
//! State: the kernel's `x = [β, ζ, β̇, ζ̇]` [rad, rad, rad/s, rad/s] (the
//! multibody model's own order, lag hinge first, is swapped inside the
//! derivative), time t [s], azimuth ψ = Ω t (ψ = 0: blade up).
//!
//! `RigidRotorModel` is a [`PeriodicRotor`]: the periodic steady state, the
//! exact monodromy, the perturbation records and their identification are the
//! kernel's (`crate::kernel`), as for the reference equations of
//! [`crate::flaplag`]. Here also: the map to the reference equations'
//! parameters ([`RigidRotorModel::to_flaplag`]).

use nalgebra::{Matrix3, Rotation3, Vector3};
use rotorsid_aero::{
    AxialInduction, BladeInput, InductionLayout, LoadFrame as AeroFrame, LoadParams,
    Model as AeroModel, OperatingPoint, RotorBuilder, SectionAirfoil, SectionSpec, SolveParams,
    bem_solve, blade_frame, free_stream_in_blade_frame,
};
use rotorsid_multibody::{
    BodySpec, Data, Hub, Joint, LoadFrame, Model, ModelBuilder, add_point_load,
    kinematics_second_order, second_order_rates,
};
use std::f64::consts::TAU;

use rotorsid_aeroelastic::catalogue::standstill_frequencies;
use rotorsid_blade::{Blade, StructuralTable, strip_centre_model};

use crate::Error;
use crate::flaplag::{FlapLagParams, strip_theory_a4};
use crate::kernel::{PeriodicRotor, TimeAxis};

fn check(name: &'static str, value: f64, ok: bool, reason: &str) -> Result<(), Error> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            model: "rigid rotor",
            name,
            value,
            reason: reason.into(),
        })
    }
}

/// The rigid blade: lumped inertia about the (coincident) lag and flap
/// hinges, hinge springs and dampers. Body frame: z along the span from the
/// hinge, x downwind (flap direction), y against the rotation.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RigidBlade {
    /// Hinge offset e: distance of the hinges from the shaft axis along the blade [m].
    pub hinge_radius: f64,
    /// Blade mass m [kg].
    pub mass: f64,
    /// First mass moment about the hinge S = ∫ μ s ds [kg m].
    pub first_moment: f64,
    /// Second mass moment about the hinge I₂ = ∫ μ s² ds [kg m²].
    pub second_moment: f64,
    /// ∫ j_flap ds, section inertia about the chord (mass spread across the thickness, x) [kg m²].
    pub flap_section_inertia: f64,
    /// ∫ j_edge ds, section inertia about the flapwise axis (mass spread along the chord, y) [kg m²].
    pub edge_section_inertia: f64,
    /// Flap hinge spring K_β [N m/rad].
    pub flap_spring: f64,
    /// Lag hinge spring K_ζ [N m/rad].
    pub lag_spring: f64,
    /// Lag hinge damper D_ζ [N m s/rad].
    pub lag_damper: f64,
}

/// How the hinge springs are chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Springs {
    /// Non-rotating (Ω = 0, no gravity) flap and lag frequencies [Hz]:
    /// K_β = I_β (2π f_flap)², K_ζ = I_ζ (2π f_lag)².
    NonRotatingHz {
        /// Flap frequency [Hz].
        flap: f64,
        /// Lag frequency [Hz].
        lag: f64,
    },
    /// Rotating frequencies squared in per-rev² at the operating Ω (the
    /// reference equations' K and K2), including the centrifugal stiffness.
    RotatingPerRevSquared {
        /// ν_β² = K [-].
        flap: f64,
        /// ν_ζ² = K2 [-].
        lag: f64,
    },
}

impl RigidBlade {
    /// The distributed blade of `table` (span 0 at the hinge, radius
    /// `hinge_radius`) lumped into one rigid body, trapezoidal integrals; no
    /// springs or damper yet.
    pub fn from_table(table: &StructuralTable, hinge_radius: f64) -> Self {
        let mi = table.mass_integrals();
        let mut jf = 0.0;
        let mut je = 0.0;
        for w in table.stations().windows(2) {
            let h = w[1].span_m - w[0].span_m;
            jf += 0.5 * h * (w[0].flap_inertia_kg_m + w[1].flap_inertia_kg_m);
            je += 0.5 * h * (w[0].edge_inertia_kg_m + w[1].edge_inertia_kg_m);
        }
        Self {
            hinge_radius,
            mass: mi.mass_kg,
            first_moment: mi.first_moment_kg_m,
            second_moment: mi.second_moment_kg_m2,
            flap_section_inertia: jf,
            edge_section_inertia: je,
            flap_spring: 0.0,
            lag_spring: 0.0,
            lag_damper: 0.0,
        }
    }

    /// Check the fields: finite, mass and moments positive, I₂ ≥ S²/m, springs ≥ 0.
    pub fn validate(&self) -> Result<(), Error> {
        check(
            "hinge_radius",
            self.hinge_radius,
            self.hinge_radius >= 0.0,
            "must be >= 0",
        )?;
        check("mass", self.mass, self.mass > 0.0, "must be > 0")?;
        check(
            "first_moment",
            self.first_moment,
            self.first_moment > 0.0,
            "must be > 0",
        )?;
        check(
            "second_moment",
            self.second_moment,
            self.second_moment >= self.first_moment.powi(2) / self.mass * (1.0 - 1e-12),
            "must be >= S²/m (a real mass distribution)",
        )?;
        for (n, v) in [
            ("flap_section_inertia", self.flap_section_inertia),
            ("edge_section_inertia", self.edge_section_inertia),
            ("flap_spring", self.flap_spring),
            ("lag_spring", self.lag_spring),
            ("lag_damper", self.lag_damper),
        ] {
            check(n, v, v >= 0.0, "must be >= 0")?;
        }
        Ok(())
    }

    /// Flap inertia about the hinge I_β = I₂ + J_f [kg m²].
    pub fn flap_inertia(&self) -> f64 {
        self.second_moment + self.flap_section_inertia
    }

    /// Lag inertia about the hinge I_ζ = I₂ + J_e [kg m²].
    pub fn lag_inertia(&self) -> f64 {
        self.second_moment + self.edge_section_inertia
    }

    /// Centrifugal hinge stiffnesses per Ω² [kg m²] at β = ζ = 0 (no cone):
    /// flap e S + I₂ − J_f, lag e S (docs/theory.md).
    pub fn centrifugal_stiffness_per_omega2(&self) -> (f64, f64) {
        let es = self.hinge_radius * self.first_moment;
        (es + self.second_moment - self.flap_section_inertia, es)
    }

    /// Rotating frequencies squared, per rev², in vacuum at rotor speed `omega` [rad/s]:
    /// (ν_β², ν_ζ²) = ((K_cf,β Ω² + K_β)/(I_β Ω²), (K_cf,ζ Ω² + K_ζ)/(I_ζ Ω²)).
    pub fn rotating_frequencies_squared(&self, omega: f64) -> (f64, f64) {
        let (cf, cl) = self.centrifugal_stiffness_per_omega2();
        let w2 = omega * omega;
        (
            (cf * w2 + self.flap_spring) / (self.flap_inertia() * w2),
            (cl * w2 + self.lag_spring) / (self.lag_inertia() * w2),
        )
    }

    /// The same blade with springs chosen by `springs` at rotor speed `omega` [rad/s].
    pub fn with_springs(&self, springs: Springs, omega: f64) -> Result<Self, Error> {
        let mut b = self.clone();
        match springs {
            Springs::NonRotatingHz { flap, lag } => {
                check("flap frequency [Hz]", flap, flap > 0.0, "must be > 0")?;
                check("lag frequency [Hz]", lag, lag > 0.0, "must be > 0")?;
                b.flap_spring = self.flap_inertia() * (TAU * flap).powi(2);
                b.lag_spring = self.lag_inertia() * (TAU * lag).powi(2);
            }
            Springs::RotatingPerRevSquared { flap, lag } => {
                check("omega", omega, omega > 0.0, "must be > 0")?;
                let (cf, cl) = self.centrifugal_stiffness_per_omega2();
                let w2 = omega * omega;
                let kb = self.flap_inertia() * flap * w2 - cf * w2;
                let kz = self.lag_inertia() * lag * w2 - cl * w2;
                let min_flap = cf / self.flap_inertia();
                let min_lag = cl / self.lag_inertia();
                check(
                    "K (flap per-rev²)",
                    flap,
                    kb >= 0.0,
                    &format!("must be at least the centrifugal {min_flap:.6} (no negative spring)"),
                )?;
                check(
                    "K2 (lag per-rev²)",
                    lag,
                    kz >= 0.0,
                    &format!("must be at least the centrifugal {min_lag:.6} (no negative spring)"),
                )?;
                b.flap_spring = kb;
                b.lag_spring = kz;
            }
        }
        Ok(b)
    }
}

/// Wind and rotor state of the rigid rotor (no defaults: [`RigidOperation::axial`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RigidOperation {
    /// Free-stream wind speed at hub height [m/s].
    pub wind_speed: f64,
    /// Rotor speed Ω [rad/s].
    pub rotor_speed: f64,
    /// Collective pitch, positive towards feather [rad].
    pub pitch: f64,
    /// Yaw misalignment γ: the wind blows along (cos γ, sin γ, 0) of the nacelle frame [rad].
    pub yaw: f64,
    /// Prescribed yaw rate of the nacelle about the vertical [rad/s].
    pub yaw_rate: f64,
    /// Power-law shear exponent α, V(h) = V (h/h_hub)^α [-].
    pub shear_exponent: f64,
    /// Extra uniform in-plane cross-flow, (y_H horizontal, z_H vertical) [m/s].
    pub crossflow: [f64; 2],
    /// Gravitational acceleration (0: gravity off) [m/s²].
    pub gravity: f64,
    /// Aerodynamic loads on (false: the rotor in vacuum).
    pub aerodynamics: bool,
}

impl RigidOperation {
    /// Uniform axial wind, no yaw, shear or cross-flow, gravity off.
    pub fn axial(wind_speed: f64, rotor_speed: f64, pitch: f64) -> Self {
        Self {
            wind_speed,
            rotor_speed,
            pitch,
            yaw: 0.0,
            yaw_rate: 0.0,
            shear_exponent: 0.0,
            crossflow: [0.0, 0.0],
            gravity: 0.0,
            aerodynamics: true,
        }
    }

    /// Standard gravity on (9.81 m/s²).
    pub fn with_gravity(mut self) -> Self {
        self.gravity = 9.81;
        self
    }

    /// The aerodynamic operating point of the free stream.
    pub fn aero_point(&self) -> OperatingPoint {
        OperatingPoint {
            wind_speed: self.wind_speed,
            rotor_speed: self.rotor_speed,
            pitch: self.pitch,
            shear_exponent: self.shear_exponent,
            yaw: self.yaw,
            crossflow: self.crossflow,
        }
    }

    fn validate(&self) -> Result<(), Error> {
        check(
            "wind_speed",
            self.wind_speed,
            self.wind_speed >= 0.0,
            "must be >= 0",
        )?;
        check(
            "rotor_speed",
            self.rotor_speed,
            self.rotor_speed > 0.0,
            "must be > 0",
        )?;
        for (n, v) in [
            ("pitch", self.pitch),
            ("yaw", self.yaw),
            ("yaw_rate", self.yaw_rate),
            ("shear_exponent", self.shear_exponent),
            ("crossflow_y", self.crossflow[0]),
            ("crossflow_z", self.crossflow[1]),
        ] {
            check(n, v, true, "must be finite")?;
        }
        // blade-element momentum theory with a skewed wake is an engineering
        // model for moderate yaw; at 90° and beyond the wind no longer comes
        // through the rotor from upstream
        check(
            "yaw",
            self.yaw,
            self.yaw.abs() < 60f64.to_radians(),
            "|yaw| [rad] must be below 60° (BEM in yaw is not valid further)",
        )?;
        check("gravity", self.gravity, self.gravity >= 0.0, "must be >= 0")
    }
}

/// Where the rigid rotor's frozen induction (a, a′ per section) comes from.
///
/// Not a second spelling of [`InductionLayout`] (uniform or annular) or of
/// the wake model ([`rotorsid_aero::Wake`]): the rigid rotor's wake is
/// always frozen, and this choice is the *source of the frozen values*. The
/// BEM source always solves per annulus (its layout is fixed,
/// [`InductionLayout::Annular`]); the other is a value the caller states,
/// which no layout can express (a layout says how a is solved, not what it
/// is). Hence its own name, `FrozenInduction`, rather than one more
/// uniform/annular type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrozenInduction {
    /// A steady annular BEM (tip and hub loss) of the rigid, undeflected rotor
    /// at the axial wind V cos γ: a and a′ per section.
    SteadyBem,
    /// A stated uniform axial induction a, no swirl (a′ = 0).
    Uniform(f64),
}

/// The immutable rigid-rotor model.
#[derive(Debug, Clone)]
pub struct RigidRotorModel {
    /// Blade name.
    pub name: String,
    /// The rigid blade.
    pub blade: RigidBlade,
    /// The operating point.
    pub op: RigidOperation,
    /// The multibody structure (DOF 0 lag on the dummy body, DOF 1 flap on the blade).
    pub structure: Model,
    /// The aerodynamic sections (and hub height for shear).
    pub aero: AeroModel,
    /// Frozen axial induction per section [-].
    pub induction: Vec<f64>,
    /// Frozen tangential induction per section [-].
    pub a_prime: Vec<f64>,
    section_points: Vec<usize>,
}

/// Body index of the blade in the multibody model.
const BLADE_BODY: usize = 1;

/// Rebuild `aero` with another spec (hub height), same sections and weights.
fn rebuilt(aero: &AeroModel, hub_height: Option<f64>) -> Result<AeroModel, Error> {
    let mut spec = *aero.spec();
    if hub_height.is_some() {
        spec.hub_height = hub_height;
    }
    let mut b = RotorBuilder::new(spec, aero.interpolation());
    for p in aero.polars() {
        b = b.airfoil(p.clone());
    }
    let mut w = Vec::with_capacity(aero.n_sections());
    for s in aero.sections() {
        b = b.section(s.spec());
        w.push(s.span_weight);
    }
    b.span_weights(w).build().map_err(Error::Aero)
}

impl RigidRotorModel {
    /// Build the model: `blade` on the hub, loaded at the sections of `aero`
    /// (used as given: pass strip centres, [`strip_centre_model`]), at `op`.
    /// `hub_height` [m] overrides the aerodynamic model's (needed for shear
    /// when it has none).
    pub fn new(
        name: impl Into<String>,
        blade: RigidBlade,
        aero: &AeroModel,
        op: RigidOperation,
        induction: FrozenInduction,
        hub_height: Option<f64>,
    ) -> Result<Self, Error> {
        blade.validate()?;
        op.validate()?;
        if let Some(h) = hub_height {
            check("hub_height", h, h > 0.0, "must be > 0")?;
        }
        let aero = rebuilt(aero, hub_height)?;
        let spec = *aero.spec();
        check(
            "aero tilt",
            spec.tilt,
            spec.tilt == 0.0,
            "shaft tilt is not supported",
        )?;
        if op.shear_exponent != 0.0 && spec.hub_height.is_none() {
            return Err(Error::InvalidParameter {
                model: "rigid rotor",
                name: "shear_exponent",
                value: op.shear_exponent,
                reason: "wind shear needs a hub height (the blade has none: give one)".into(),
            });
        }
        let e = blade.hinge_radius;
        if let Some(s) = aero.sections().iter().find(|s| s.radius <= e) {
            return Err(Error::InvalidParameter {
                model: "rigid rotor",
                name: "hinge_radius",
                value: e,
                reason: format!(
                    "an aerodynamic section at {} m is not outboard of it",
                    s.radius
                ),
            });
        }
        let mut hub = Hub::spinning(op.rotor_speed);
        hub.cone = spec.cone;
        hub.yaw_rate = op.yaw_rate;
        let mut b = ModelBuilder::new(hub, Vector3::new(0.0, 0.0, -op.gravity));
        let dm = 1e-6 * blade.mass;
        let sc = blade.first_moment / blade.mass;
        let msc2 = blade.mass * sc * sc;
        let polar = (blade.flap_section_inertia + blade.edge_section_inertia)
            .max(1e-9 * blade.second_moment);
        b.body(BodySpec {
            name: "lag".into(),
            parent: None,
            mass: dm,
            com: Vector3::zeros(),
            inertia: Matrix3::identity() * (dm * 1e-2),
            joint: Joint::revolute(-Vector3::x(), Vector3::new(0.0, 0.0, e))
                .with_spring(blade.lag_spring, 0.0)
                .with_damper(blade.lag_damper),
        });
        b.body(BodySpec {
            name: "blade".into(),
            parent: Some("lag".into()),
            mass: blade.mass,
            com: Vector3::new(0.0, 0.0, sc),
            inertia: Matrix3::from_diagonal(&Vector3::new(
                (blade.lag_inertia() - msc2).max(0.0) + 1e-9 * blade.second_moment,
                (blade.flap_inertia() - msc2).max(0.0) + 1e-9 * blade.second_moment,
                polar,
            )),
            joint: Joint::revolute(Vector3::y(), Vector3::zeros())
                .with_spring(blade.flap_spring, 0.0),
        });
        for (i, s) in aero.sections().iter().enumerate() {
            b.point(
                &format!("aero{i}"),
                Some("blade"),
                Vector3::new(0.0, 0.0, s.radius - e),
            );
        }
        let structure = b.build().map_err(Error::Multibody)?;
        let section_points = (0..aero.n_sections())
            .map(|i| {
                structure
                    .point_index(&format!("aero{i}"))
                    .expect("point exists")
            })
            .collect();
        let n = aero.n_sections();
        let (induction, a_prime) = match induction {
            FrozenInduction::Uniform(a) => {
                check(
                    "induction",
                    a,
                    (0.0..0.5).contains(&a),
                    "must be in [0, 0.5)",
                )?;
                (vec![a; n], vec![0.0; n])
            }
            FrozenInduction::SteadyBem => {
                let mut d = rotorsid_aero::Data::new(&aero);
                let axial =
                    OperatingPoint::axial(op.wind_speed * op.yaw.cos(), op.rotor_speed, op.pitch);
                bem_solve(
                    &aero,
                    &mut d,
                    &axial,
                    &SolveParams::tight(InductionLayout::Annular, true, true),
                )
                .map_err(Error::Aero)?;
                (
                    d.sections.iter().map(|s| s.a).collect(),
                    d.sections.iter().map(|s| s.a_prime).collect(),
                )
            }
        };
        Ok(Self {
            name: name.into(),
            blade,
            op,
            structure,
            aero,
            induction,
            a_prime,
            section_points,
        })
    }

    /// A [`Blade`] made rigid ([`RigidBlade::from_table`], hinges at its root
    /// radius), its strip-centre sections, and hinge springs: by default
    /// (`springs = None`) from the blade's first flap and edge standstill
    /// frequencies of the 3-element super-element model
    /// ([`standstill_frequencies`]), so the rigid blade's non-rotating flap
    /// and lag frequencies equal them.
    pub fn from_blade(
        blade: &Blade,
        springs: Option<Springs>,
        op: RigidOperation,
        induction: FrozenInduction,
        hub_height: Option<f64>,
    ) -> Result<Self, Error> {
        let rigid = RigidBlade::from_table(&blade.structure, blade.root_radius());
        let springs = match springs {
            Some(s) => s,
            None => {
                let f = standstill_frequencies(&blade.structure, blade.root_radius(), 3)?;
                Springs::NonRotatingHz {
                    flap: f.flap_hz,
                    lag: f.edge_hz,
                }
            }
        };
        let rigid = rigid.with_springs(springs, op.rotor_speed)?;
        let aero = strip_centre_model(&blade.aero)?;
        Self::new(blade.name.clone(), rigid, &aero, op, induction, hub_height)
    }

    /// Whether every periodic term is absent (gravity, yaw, yaw rate, shear,
    /// cross-flow): then the equations have constant coefficients.
    pub fn is_axisymmetric(&self) -> bool {
        self.op.gravity == 0.0
            && self.op.yaw == 0.0
            && self.op.yaw_rate == 0.0
            && self.op.shear_exponent == 0.0
            && self.op.crossflow == [0.0, 0.0]
    }

    /// The reference equations' parameters ([`FlapLagParams`]) of this rotor
    /// (docs/theory.md, "The rigid flap–lag rotor through the general crates"):
    /// γ = 4ρ Σ w_i c_i a_i r_i (r_i − e)² / I_β with the local lift slopes a_i at
    /// the steady undeflected angle of attack; K, K2 the vacuum rotating
    /// frequencies²; B = g S/(2 I_β Ω²); V̄0 = V cos γ/(ΩR); Ū0 the horizontal
    /// in-plane wind / (ΩR); q̄ = yaw rate/Ω; K1 = −α R/h_hub (ψ = 0 down there);
    /// λ = V̄0 (1 − ā) (ā span-weighted); θp and c_d0/a at 0.75 R (θp = −(pitch + twist));
    /// ζ_s = D_ζ/(2 I_ζ Ω ν_ζ).
    pub fn to_flaplag(&self) -> FlapLagParams {
        let op = &self.op;
        let omega = op.rotor_speed;
        let r_tip = self.aero.tip_radius();
        let e = self.blade.hinge_radius;
        let rho = self.aero.spec().air_density;
        let v_ax = op.wind_speed * op.yaw.cos();
        let interp = self.aero.interpolation();
        let alpha_of = |i: usize| {
            let s = &self.aero.sections()[i];
            let un = v_ax * (1.0 - self.induction[i]);
            let ut = omega * s.radius * (1.0 + self.a_prime[i]);
            un.atan2(ut) - (s.twist + op.pitch)
        };
        let slope = |i: usize, alpha: f64| {
            let d = 0.25f64.to_radians();
            let p = self.aero.section_polar(i);
            (p.eval(alpha + d, interp).cl - p.eval(alpha - d, interp).cl) / (2.0 * d)
        };
        let mut num = 0.0;
        let (mut a_sum, mut w_sum) = (0.0, 0.0);
        for (i, s) in self.aero.sections().iter().enumerate() {
            let a = slope(i, alpha_of(i));
            num += s.span_weight * s.chord * a * s.radius * (s.radius - e).powi(2);
            a_sum += s.span_weight * self.induction[i];
            w_sum += s.span_weight;
        }
        let i_b = self.blade.flap_inertia();
        let i75 = (0..self.aero.n_sections())
            .min_by(|&a, &b| {
                let da = (self.aero.sections()[a].radius - 0.75 * r_tip).abs();
                let db = (self.aero.sections()[b].radius - 0.75 * r_tip).abs();
                da.total_cmp(&db)
            })
            .expect("at least one section");
        let s75 = &self.aero.sections()[i75];
        let al75 = alpha_of(i75);
        let a75 = slope(i75, al75);
        let cd75 = self.aero.section_polar(i75).eval(al75, interp).cd;
        let (k, k2) = self.blade.rotating_frequencies_squared(omega);
        let wind = op.wind_speed / (omega * r_tip);
        let inflow = wind * op.yaw.cos() * (1.0 - a_sum / w_sum);
        let pitch = -(op.pitch + s75.twist);
        let shear = match self.aero.spec().hub_height {
            Some(h) => -op.shear_exponent * r_tip / h,
            None => 0.0,
        };
        FlapLagParams {
            lock_number: 4.0 * rho * num / i_b,
            flap_stiffness: k,
            lag_stiffness: k2,
            gravity: op.gravity * self.blade.first_moment / (2.0 * i_b * omega * omega),
            shear_gradient: shear,
            wind_speed: wind * op.yaw.cos(),
            crossflow: (op.wind_speed * op.yaw.sin() + op.crossflow[0]) / (omega * r_tip),
            yaw_rate: op.yaw_rate / omega,
            yaw_crossflow: 0.0,
            pitch,
            inflow_ratio: inflow,
            axisymmetric_flow: strip_theory_a4(pitch, inflow),
            drag_ratio: cd75 / a75,
            lag_structural_damping: self.blade.lag_damper
                / (2.0 * self.blade.lag_inertia() * omega * k2.sqrt()),
        }
    }
}

/// Scratch of one evaluation of the rigid rotor's equations (Model/Data
/// style: allocated once by [`PeriodicRotor::data`]).
#[derive(Debug, Clone)]
pub struct RigidRotorData {
    /// Multibody scratch (kinematics of the last evaluation).
    pub mb: Data,
    /// Aerodynamic scratch (section states of the last evaluation).
    pub aero: rotorsid_aero::Data,
    input: BladeInput,
    zeros: Vec<f64>,
    still_air: OperatingPoint,
    free_stream: OperatingPoint,
}

/// The kernel's state `[β, ζ, β̇, ζ̇]` from the multibody's `[ζ, β, ζ̇, β̇]`
/// (DOF 0 is the lag hinge of the dummy body, DOF 1 the flap hinge of the
/// blade) and back: the same swap both ways.
fn swap_flap_lag(x: &[f64]) -> [f64; 4] {
    [x[1], x[0], x[3], x[2]]
}

/// The rigid rotor as a [`PeriodicRotor`] in t [s] (period 2π/Ω), state
/// `[β, ζ, β̇, ζ̇]` [rad, rad, rad/s, rad/s]; the Jacobian by central
/// differences of the derivative with steps 1e-6 rad for the angles and
/// 1e-6 Ω rad/s for the rates (truncation O(h²) ≈ 1e-12, round-off ≈ 1e-10
/// relative).
impl PeriodicRotor for RigidRotorModel {
    type Data = RigidRotorData;
    const TIME: TimeAxis = TimeAxis {
        symbol: "t",
        unit: "s",
    };
    /// Round-off of a revolution of a few hundred RK4 steps of the multibody
    /// and aerodynamic evaluation is ~1e-14 (scaled).
    const SHOOTING_TOLERANCE: f64 = 1e-11;

    fn data(&self) -> RigidRotorData {
        let n = self.aero.n_sections();
        RigidRotorData {
            mb: Data::new(&self.structure),
            aero: rotorsid_aero::Data::new(&self.aero),
            input: BladeInput::new(&self.aero, 0.0),
            zeros: vec![0.0; n],
            still_air: OperatingPoint::axial(0.0, 0.0, self.op.pitch),
            free_stream: self.op.aero_point(),
        }
    }

    fn period(&self) -> f64 {
        TAU / self.op.rotor_speed
    }

    fn rate_scale(&self) -> f64 {
        self.op.rotor_speed
    }

    /// Validated when built ([`RigidRotorModel::new`]).
    fn validate(&self) -> Result<(), Error> {
        Ok(())
    }

    fn derivative(&self, data: &mut RigidRotorData, t: f64, x: &[f64], dxdt: &mut [f64]) {
        let mut rates = [0.0; 4];
        multibody_derivative(self, data, t, &swap_flap_lag(x), &mut rates);
        dxdt[..4].copy_from_slice(&swap_flap_lag(&rates));
    }

    fn jacobian(&self, data: &mut RigidRotorData, t: f64, x: &[f64], j: &mut [f64; 16]) {
        let w = self.op.rotor_speed;
        let steps = [1e-6, 1e-6, 1e-6 * w, 1e-6 * w];
        let (mut fp, mut fm) = ([0.0; 4], [0.0; 4]);
        for c in 0..4 {
            let mut xp = [x[0], x[1], x[2], x[3]];
            xp[c] += steps[c];
            self.derivative(data, t, &xp, &mut fp);
            xp[c] = x[c] - steps[c];
            self.derivative(data, t, &xp, &mut fm);
            for r in 0..4 {
                j[r * 4 + c] = (fp[r] - fm[r]) / (2.0 * steps[c]);
            }
        }
    }
}

/// The equations in the multibody's own state `[ζ, β, ζ̇, β̇]`.
fn multibody_derivative(
    m: &RigidRotorModel,
    d: &mut RigidRotorData,
    t: f64,
    x: &[f64],
    dxdt: &mut [f64],
) {
    let omega = m.op.rotor_speed;
    kinematics_second_order(&m.structure, &mut d.mb, t, x);
    // Rotating hub components -> nacelle (yawing, non-rotating) components.
    let psi = m.structure.hub().azimuth0 + omega * t;
    let rx = *Rotation3::from_axis_angle(&Vector3::x_axis(), psi).matrix();
    let rb = rx * d.mb.body_rotation_hub(BLADE_BODY);
    let s_y = -(rb * Vector3::y());
    let s_z = rb * Vector3::x();
    if !m.op.aerodynamics {
        second_order_rates(&m.structure, &mut d.mb, dxdt);
        return;
    }
    let v_ax = m.op.wind_speed * m.op.yaw.cos();
    for (i, &k) in m.section_points.iter().enumerate() {
        let p = rx * d.mb.point_position_hub(k);
        let v = rx * d.mb.point_velocity_hub(k);
        let r = p.norm();
        let xh = p / r;
        let cone = xh.x.clamp(-1.0, 1.0).asin();
        let az = (-xh.y).atan2(xh.z);
        let f = blade_frame(az, cone);
        let vb = free_stream_in_blade_frame(&m.aero, &d.free_stream, &f, r);
        let to = |u: [f64; 3]| Vector3::new(u[0], u[1], u[2]);
        let wind = to(f.x) * vb[0] + to(f.y) * vb[1] + to(f.z) * vb[2];
        // e_t of the undeflected frame at this azimuth, in-plane radius.
        let e_t = Vector3::new(0.0, -az.cos(), -az.sin());
        let r_plane = p.y.hypot(p.z);
        let induced =
            -Vector3::x() * (m.induction[i] * v_ax) - e_t * (m.a_prime[i] * omega * r_plane);
        let w = wind + induced - v;
        let u_n = w.dot(&s_z);
        let u_t = -w.dot(&s_y);
        d.input.velocity[i] = [0.0, u_t, -u_n];
        d.input.radius[i] = r;
    }
    rotorsid_aero::blade_loads(
        &m.aero,
        &mut d.aero,
        &d.still_air,
        &d.input,
        AxialInduction::Uniform(0.0),
        &d.zeros,
        &LoadParams {
            tip_loss: false,
            hub_loss: false,
            drag_in_induction: true,
            frame: AeroFrame::Blade,
        },
    );
    for (i, sec) in m.aero.sections().iter().enumerate() {
        let s = &d.aero.sections[i];
        let w = sec.span_weight;
        // Blade frame B (x span, y rotation, z downwind) = body (z, −y, x).
        let force = Vector3::new(s.force[2], -s.force[1], 0.0) * w;
        let moment = Vector3::new(0.0, 0.0, s.moment[0] * w);
        add_point_load(
            &m.structure,
            &mut d.mb,
            m.section_points[i],
            &force,
            &moment,
            LoadFrame::Body,
        );
    }
    second_order_rates(&m.structure, &mut d.mb, dxdt);
}

/// A simple aerodynamic rotor for tests and examples: 3 blades, untwisted,
/// constant `chord` [m], `n_sections` strip-centre sections between
/// `root_radius` and `tip_radius` [m] (span weights = strip widths), one
/// polar with cl = `lift_slope` α exactly for |α| ≤ 20° (linear
/// interpolation, falling linearly to 0 at ±180°), constant cd = `drag`,
/// cm = 0; air density 1.225 kg/m³, no cone or tilt, `hub_height` [m].
pub fn uniform_rotor_aero(
    root_radius: f64,
    tip_radius: f64,
    chord: f64,
    n_sections: usize,
    lift_slope: f64,
    drag: f64,
    hub_height: Option<f64>,
) -> Result<AeroModel, Error> {
    use rotorsid_aero::{Interpolation, Polar, RotorSpec};
    let a20 = 20f64.to_radians();
    let pi = std::f64::consts::PI;
    let alpha = vec![-pi, -a20, a20, pi];
    let cl = vec![0.0, -lift_slope * a20, lift_slope * a20, 0.0];
    let polar =
        Polar::new("linear", alpha, cl, vec![drag; 4], vec![0.0; 4]).map_err(Error::Aero)?;
    let spec = RotorSpec {
        n_blades: 3,
        hub_radius: root_radius,
        tip_radius,
        cone: 0.0,
        tilt: 0.0,
        air_density: 1.225,
        hub_height,
    };
    let mut b = RotorBuilder::new(spec, Interpolation::Linear).airfoil(polar);
    let dr = (tip_radius - root_radius) / n_sections as f64;
    for i in 0..n_sections {
        b = b.section(SectionSpec {
            radius: root_radius + (i as f64 + 0.5) * dr,
            chord,
            twist: 0.0,
            airfoil: SectionAirfoil::Index(0),
            aero_centre: 0.25,
            load_point: 0.25,
        });
    }
    b.span_weights(vec![dr; n_sections])
        .build()
        .map_err(Error::Aero)
}

/// A uniform rigid blade from `hinge_radius` to `tip_radius` [m] of mass per
/// length `mass_per_length` [kg/m]: m, S, I₂ in closed form, section
/// inertias 0, no springs.
pub fn uniform_blade(hinge_radius: f64, tip_radius: f64, mass_per_length: f64) -> RigidBlade {
    let l = tip_radius - hinge_radius;
    RigidBlade {
        hinge_radius,
        mass: mass_per_length * l,
        first_moment: mass_per_length * l * l / 2.0,
        second_moment: mass_per_length * l.powi(3) / 3.0,
        flap_section_inertia: 0.0,
        edge_section_inertia: 0.0,
        flap_spring: 0.0,
        lag_spring: 0.0,
        lag_damper: 0.0,
    }
}
