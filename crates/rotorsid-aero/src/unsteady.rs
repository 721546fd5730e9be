//! Unsteady attached-flow section aerodynamics as continuous states: Wagner's
//! indicial response by a two-pole (Jones) approximation driven by the
//! 3/4-chord downwash, and the non-circulatory (added-mass) lift and moment,
//! as in the attached-flow part of Hansen, Gaunaa & Madsen (2004,
//! Risø-R-1354) and of Beddoes–Leishman.
//!
//! # The equations (per section of chord c = 2b)
//! The caller gives the relative flow speed W and angle of attack α at the
//! quarter chord (what [`crate::blade_loads`] computes quasi-steadily), the
//! chord's nose-up pitch rate q (= −θ̇ with θ positive towards feather) and
//! acceleration q̇, and the rate ẇ₁/₄ of the chord-normal relative velocity
//! W sin α seen in the chord frame. Then
//!
//! - 3/4-chord angle: α₃/₄ = α + q c/(2W) (thin-airfoil downwash at the
//!   rear neutral point; the pitch-rate term is the pitch damping that a
//!   quarter-chord velocity misses);
//! - two lag states per section, in time t with the local W:
//!   ẋᵢ = (2W/c) bᵢ (Aᵢ α₃/₄ − xᵢ), i = 1, 2;
//! - effective angle α_E = (1 − A₁ − A₂) α₃/₄ + x₁ + x₂, so that a step in
//!   α₃/₄ at constant W gives α_E/α₃/₄ = φ(s) = 1 − A₁e^{−b₁s} − A₂e^{−b₂s},
//!   s = 2Wt/c, and harmonic α₃/₄ at reduced frequency k = ωc/(2W) gives
//!   α_E/α₃/₄ = C_J(k) = 1 − A₁ ik/(ik + b₁) − A₂ ik/(ik + b₂), the
//!   approximation of Theodorsen's C(k);
//! - circulatory lift: the steady polar at α₃/₄ plus the lag,
//!   c_l,c = c_l(α₃/₄) + c_lα (α_E − α₃/₄) (= c_lα(α_E − α₀) on a linear
//!   polar; exactly the polar in steady flow, where xᵢ = Aᵢ α₃/₄);
//! - added mass (the flat plate's apparent mass πρb² and inertia πρb⁴/8):
//!   with ẇ_mid = ẇ₁/₄ + q̇ c/4 the normal acceleration at mid-chord,
//!   c_l,nc = π c ẇ_mid/(2W²) acting at mid-chord, and about the quarter
//!   chord c_m,nc = −π c/(8W²) (ẇ_mid + W q + c q̇/8).
//!
//! For harmonic pitch about the quarter chord and harmonic plunge this is
//! Theodorsen's lift and moment with C(k) replaced by C_J(k) (tested, with
//! the exact C(k) from [`theodorsen`]). Coefficients are per ½ρW²c (lift)
//! and ½ρW²c² (moment); the lift acts ⟂ W like the polar's. Theory and
//! references: `docs/theory.md`, "Unsteady attached flow".
//!
//! # Model / Data / state
//! [`Model`] holds per section the chord, the lift slope c_lα and the
//! zero-lift angle α₀ of its polar (given by the caller) and the indicial
//! constants ([`Params`]); [`Data`] holds the per-section [`SectionOutput`]s,
//! allocated once. The state is `x = [x₁,₀, x₂,₀, x₁,₁, x₂,₁, …]` (two per
//! section, section-major). [`derivative`], [`outputs`] and
//! [`steady_state`] do not allocate.
//!
//! # Example: the lag of the lift after a step in angle of attack
//! ```
//! use rotorsid_aero::unsteady::{self, Data, Model, Params, SectionConstants, SectionInput};
//!
//! let section = SectionConstants { chord: 2.0, lift_slope: 2.0 * std::f64::consts::PI,
//!     zero_lift_angle: 0.0 };
//! let model = Model::new(vec![section], Params::jones()).unwrap();
//! let mut data = Data::new(&model);
//! let step = [SectionInput::steady(10.0, 0.01)]; // W = 10 m/s, α = 0.01 rad
//! let x = [0.0, 0.0]; // states still at α = 0
//! unsteady::outputs(&model, &mut data, &step, &x);
//! // at once only half the circulatory lift (Wagner: φ(0) = 1/2, Jones: 1 − A₁ − A₂)
//! assert!((data.sections[0].alpha_eff / 0.01 - 0.5).abs() < 1e-12);
//! let mut xs = [0.0; 2];
//! unsteady::steady_state(&model, &step, &mut xs);
//! unsteady::outputs(&model, &mut data, &step, &xs);
//! assert!(data.sections[0].cl_lag.abs() < 1e-15); // steady: the polar itself
//! ```

pub mod stall;
pub mod theodorsen;

use crate::{Error, Interpolation, Polar};

/// Number of states per section.
pub const STATES_PER_SECTION: usize = 2;

/// The two-pole indicial approximation φ(s) = 1 − A₁e^{−b₁s} − A₂e^{−b₂s}
/// and the speed floor of the coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// A₁ [-].
    pub a1: f64,
    /// b₁ [-] (per half chord travelled).
    pub b1: f64,
    /// A₂ [-].
    pub a2: f64,
    /// b₂ [-].
    pub b2: f64,
    /// Speed below which W is replaced by this value in the divisions
    /// q c/(2W), ẇ/W² (a parked section without wind) [m/s].
    pub min_speed: f64,
}

impl Params {
    /// R. T. Jones' (1938) approximation of Wagner's function for the
    /// incompressible flat plate, A₁ = 0.165, b₁ = 0.0455, A₂ = 0.335,
    /// b₂ = 0.3 (the constants of HAWC2's and HGM's attached flow); speed
    /// floor 1 m/s. Chosen over Beddoes–Leishman's (0.3, 0.14, 0.7, 0.53),
    /// which fit compressible indicial data with φ(0) = 0 and reproduce
    /// neither Wagner's φ(0) = 1/2 nor Theodorsen's C(k).
    pub fn jones() -> Self {
        Params {
            a1: 0.165,
            b1: 0.0455,
            a2: 0.335,
            b2: 0.3,
            min_speed: 1.0,
        }
    }

    /// Check the constants: Aᵢ ≥ 0 with A₁ + A₂ ≤ 1, bᵢ > 0, a positive
    /// speed floor, all finite.
    pub fn validate(&self) -> Result<(), Error> {
        let all = [self.a1, self.b1, self.a2, self.b2, self.min_speed];
        if !all.iter().all(|v| v.is_finite())
            || self.a1 < 0.0
            || self.a2 < 0.0
            || self.a1 + self.a2 > 1.0
            || self.b1 <= 0.0
            || self.b2 <= 0.0
            || self.min_speed <= 0.0
        {
            return Err(Error::InvalidParams(format!(
                "unsteady aerodynamics: A1 = {}, b1 = {}, A2 = {}, b2 = {}, min_speed = {} \
                 (need A_i >= 0, A1 + A2 <= 1, b_i > 0, min_speed > 0, all finite)",
                self.a1, self.b1, self.a2, self.b2, self.min_speed
            )));
        }
        Ok(())
    }

    /// φ(s), the approximation's indicial response at s half-chords travelled.
    pub fn indicial(&self, s: f64) -> f64 {
        1.0 - self.a1 * (-self.b1 * s).exp() - self.a2 * (-self.b2 * s).exp()
    }

    /// C_J(k) = 1 − A₁ ik/(ik + b₁) − A₂ ik/(ik + b₂) as (Re, Im): the
    /// approximation of Theodorsen's C(k) at reduced frequency k = ωc/(2W).
    pub fn transfer(&self, k: f64) -> (f64, f64) {
        // ik/(ik + b) = (k² + i k b)/(k² + b²)
        let pole = |a: f64, b: f64| {
            let d = k * k + b * b;
            (a * k * k / d, a * k * b / d)
        };
        let (r1, i1) = pole(self.a1, self.b1);
        let (r2, i2) = pole(self.a2, self.b2);
        (1.0 - r1 - r2, -i1 - i2)
    }
}

/// The constants of one section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionConstants {
    /// Chord c [m].
    pub chord: f64,
    /// Lift slope c_lα of the section's polar in attached flow [1/rad] (0:
    /// no circulatory lag, e.g. a cylinder).
    pub lift_slope: f64,
    /// Zero-lift angle of attack α₀ [rad].
    pub zero_lift_angle: f64,
}

/// Points of the least-squares line in [`SectionConstants::from_polar`].
const LINE_POINTS: usize = 41;

impl SectionConstants {
    /// The attached-flow line of a polar: c_lα and α₀ of the least-squares
    /// line through cl(α) at 41 equally spaced angles in
    /// [`alpha_min`, `alpha_max`] [rad] (the linear range of the airfoil,
    /// e.g. −5°…5°; a line through a linear polar is recovered exactly).
    ///
    /// # Errors
    /// [`Error::InvalidParams`] naming the polar if the range is empty or not
    /// finite, or the fitted slope is not positive (no attached flow there).
    pub fn from_polar(
        chord: f64,
        polar: &Polar,
        interpolation: Interpolation,
        alpha_min: f64,
        alpha_max: f64,
    ) -> Result<Self, Error> {
        if !(alpha_min.is_finite() && alpha_max.is_finite() && alpha_min < alpha_max) {
            return Err(Error::InvalidParams(format!(
                "polar `{}`: attached range {alpha_min}..{alpha_max} rad is empty or not finite",
                polar.name()
            )));
        }
        let n = LINE_POINTS as f64;
        let at = |i: usize| alpha_min + (alpha_max - alpha_min) * i as f64 / (n - 1.0);
        let mean_alpha = 0.5 * (alpha_min + alpha_max);
        let mean_cl = (0..LINE_POINTS)
            .map(|i| polar.eval(at(i), interpolation).cl)
            .sum::<f64>()
            / n;
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for i in 0..LINE_POINTS {
            let dx = at(i) - mean_alpha;
            sxy += dx * (polar.eval(at(i), interpolation).cl - mean_cl);
            sxx += dx * dx;
        }
        let lift_slope = sxy / sxx;
        if !(lift_slope.is_finite() && lift_slope > 0.0) {
            return Err(Error::InvalidParams(format!(
                "polar `{}`: lift slope {lift_slope} /rad over {:.2}..{:.2} deg is not positive \
                 (choose the attached-flow range)",
                polar.name(),
                alpha_min.to_degrees(),
                alpha_max.to_degrees()
            )));
        }
        Ok(SectionConstants {
            chord,
            lift_slope,
            zero_lift_angle: mean_alpha - mean_cl / lift_slope,
        })
    }
}

/// The unsteady model: section constants and the indicial approximation.
/// Immutable once built.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    sections: Vec<SectionConstants>,
    params: Params,
}

impl Model {
    /// Validate and build: every chord positive and finite, every lift slope
    /// non-negative and finite (0 for a section without attached flow),
    /// |α₀| < π/2, and [`Params::validate`].
    ///
    /// # Errors
    /// [`Error::InvalidSection`] naming the section (0-based) and field, or
    /// [`Error::InvalidParams`].
    pub fn new(sections: Vec<SectionConstants>, params: Params) -> Result<Self, Error> {
        params.validate()?;
        for (i, s) in sections.iter().enumerate() {
            let bad = |what: &str, value: f64, reason: &str| Error::InvalidSection {
                section: i,
                what: what.into(),
                value,
                reason: reason.into(),
            };
            if !(s.chord.is_finite() && s.chord > 0.0) {
                return Err(bad("chord", s.chord, "must be positive and finite [m]"));
            }
            if !(s.lift_slope.is_finite() && s.lift_slope >= 0.0) {
                return Err(bad(
                    "lift_slope",
                    s.lift_slope,
                    "must be non-negative and finite [1/rad] (0: no circulation, e.g. a cylinder)",
                ));
            }
            if !(s.zero_lift_angle.is_finite()
                && s.zero_lift_angle.abs() < std::f64::consts::FRAC_PI_2)
            {
                return Err(bad(
                    "zero_lift_angle",
                    s.zero_lift_angle,
                    "must be finite and within ±π/2 [rad]",
                ));
            }
        }
        Ok(Model { sections, params })
    }

    /// The sections' constants.
    pub fn sections(&self) -> &[SectionConstants] {
        &self.sections
    }

    /// The indicial approximation.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Number of sections.
    pub fn n_sections(&self) -> usize {
        self.sections.len()
    }

    /// Length of the state, [`STATES_PER_SECTION`] per section.
    pub fn state_dim(&self) -> usize {
        STATES_PER_SECTION * self.sections.len()
    }
}

/// What the caller gives per section and evaluation (chord frame: the chord
/// from leading to trailing edge, nose-up rotation positive).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SectionInput {
    /// Relative flow speed W at the quarter chord [m/s].
    pub speed: f64,
    /// Quasi-steady angle of attack α at the quarter chord [rad].
    pub alpha: f64,
    /// d/dt of the chord-normal relative velocity W sin α at the quarter
    /// chord, seen in the (turning) chord frame [m/s²].
    pub normal_velocity_rate: f64,
    /// Nose-up pitch rate q of the chord [rad/s] (−θ̇ for θ positive towards feather).
    pub pitch_rate: f64,
    /// Nose-up pitch acceleration q̇ [rad/s²].
    pub pitch_acceleration: f64,
}

impl SectionInput {
    /// A section in steady flow at speed W [m/s] and angle α [rad] (no
    /// motion).
    pub fn steady(speed: f64, alpha: f64) -> Self {
        SectionInput {
            speed,
            alpha,
            ..Default::default()
        }
    }

    /// From the blade-plane components of [`crate::rotor`]'s convention:
    /// relative velocity (U_t, U_n) [m/s] (tangential, towards the leading
    /// edge; normal, downwind) and its rate (U̇_t, U̇_n) [m/s²], section angle
    /// θ [rad] (positive towards feather, α = atan2(U_n, U_t) − θ), its rate
    /// θ̇ [rad/s] and acceleration θ̈ [rad/s²]. The chord-normal velocity is
    /// U_n cos θ − U_t sin θ = W sin α; its rate in the chord frame is
    /// U̇_n cos θ − U̇_t sin θ − θ̇ (U_t cos θ + U_n sin θ).
    pub fn from_blade_plane(
        velocity: [f64; 2],
        velocity_rate: [f64; 2],
        theta: f64,
        theta_rate: f64,
        theta_acceleration: f64,
    ) -> Self {
        let [ut, un] = velocity;
        let [dut, dun] = velocity_rate;
        let (s, c) = theta.sin_cos();
        SectionInput {
            speed: ut.hypot(un),
            alpha: un.atan2(ut) - theta,
            normal_velocity_rate: dun * c - dut * s - theta_rate * (ut * c + un * s),
            pitch_rate: -theta_rate,
            pitch_acceleration: -theta_acceleration,
        }
    }
}

/// The unsteady aerodynamics of one section at one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SectionOutput {
    /// Angle of attack at the 3/4 chord α₃/₄ = α + q c/(2W) [rad]: where the
    /// caller evaluates the steady polar.
    pub alpha_34: f64,
    /// Effective (lagged) angle of attack α_E [rad].
    pub alpha_eff: f64,
    /// Circulatory lift deficiency c_lα (α_E − α₃/₄) [-]: add to the polar's
    /// c_l(α₃/₄); zero in steady flow.
    pub cl_lag: f64,
    /// Non-circulatory (added-mass) lift coefficient [-] (per ½ρW²c).
    pub cl_added_mass: f64,
    /// Non-circulatory pitching moment about the quarter chord, nose up [-]
    /// (per ½ρW²c²).
    pub cm_added_mass: f64,
    /// The linear attached-flow lift c_lα (α_E − α₀) + c_l,nc [-]
    /// (Theodorsen's lift on a flat plate with c_lα = 2π, α₀ = 0).
    pub cl_attached: f64,
}

/// Per-evaluation results, allocated once.
#[derive(Debug, Clone, PartialEq)]
pub struct Data {
    /// One output per section, filled by [`outputs`] and [`evaluate`].
    pub sections: Vec<SectionOutput>,
    /// One dynamic-stall output per section, filled by [`stall::outputs`].
    pub stall: Vec<stall::Output>,
}

impl Data {
    /// Buffers for `model`.
    pub fn new(model: &Model) -> Self {
        Data {
            sections: vec![SectionOutput::default(); model.n_sections()],
            stall: vec![stall::Output::default(); model.n_sections()],
        }
    }
}

/// One section's outputs and state derivative from a single pass (one
/// division: 1/W).
#[inline]
pub fn section_evaluate(
    c: &SectionConstants,
    p: &Params,
    input: &SectionInput,
    x: [f64; 2],
) -> (SectionOutput, [f64; 2]) {
    let w = input.speed.max(p.min_speed);
    let inv_w = 1.0 / w;
    let a34 = input.alpha + 0.5 * input.pitch_rate * c.chord * inv_w;
    let rate = 2.0 * w / c.chord;
    let dxdt = [
        rate * p.b1 * (p.a1 * a34 - x[0]),
        rate * p.b2 * (p.a2 * a34 - x[1]),
    ];
    let alpha_eff = (1.0 - p.a1 - p.a2) * a34 + x[0] + x[1];
    let w_mid_rate = input.normal_velocity_rate + input.pitch_acceleration * 0.25 * c.chord;
    let scale = std::f64::consts::PI * c.chord * inv_w * inv_w;
    let cl_added_mass = 0.5 * scale * w_mid_rate;
    let cm_added_mass = -0.125
        * scale
        * (w_mid_rate + w * input.pitch_rate + 0.125 * c.chord * input.pitch_acceleration);
    let output = SectionOutput {
        alpha_34: a34,
        alpha_eff,
        // α_E − α₃/₄ as Σ (xᵢ − Aᵢ α₃/₄): exactly 0 at [`steady_state`]
        cl_lag: c.lift_slope * ((x[0] - p.a1 * a34) + (x[1] - p.a2 * a34)),
        cl_added_mass,
        cm_added_mass,
        cl_attached: c.lift_slope * (alpha_eff - c.zero_lift_angle) + cl_added_mass,
    };
    (output, dxdt)
}

/// Check the slice lengths against the model (a programming error if wrong).
fn check_lengths(model: &Model, inputs: &[SectionInput], x: &[f64], what: &str) {
    let n = model.n_sections();
    assert!(
        inputs.len() == n && x.len() == model.state_dim(),
        "unsteady::{what}: {n} inputs and {} states needed, got {} and {}",
        model.state_dim(),
        inputs.len(),
        x.len()
    );
}

/// Run `f(section, output, dxdt)` for every section (the one loop of
/// [`evaluate`], [`derivative`] and [`outputs`]).
#[inline]
fn each_section(
    model: &Model,
    inputs: &[SectionInput],
    x: &[f64],
    what: &str,
    mut f: impl FnMut(usize, SectionOutput, [f64; 2]),
) {
    check_lengths(model, inputs, x, what);
    for (i, (c, input)) in model.sections.iter().zip(inputs).enumerate() {
        let j = STATES_PER_SECTION * i;
        let (o, d) = section_evaluate(c, &model.params, input, [x[j], x[j + 1]]);
        f(i, o, d);
    }
}

/// Outputs into `data.sections` and dx/dt of the whole state in one pass:
/// what a coupled derivative calls. Allocation-free.
///
/// # Panics
/// If `inputs`, `x` or `dxdt` do not match the model (a programming error).
pub fn evaluate(
    model: &Model,
    data: &mut Data,
    inputs: &[SectionInput],
    x: &[f64],
    dxdt: &mut [f64],
) {
    assert_eq!(dxdt.len(), x.len(), "unsteady::evaluate: dxdt length");
    each_section(model, inputs, x, "evaluate", |i, o, d| {
        data.sections[i] = o;
        dxdt[STATES_PER_SECTION * i..STATES_PER_SECTION * (i + 1)].copy_from_slice(&d);
    });
}

/// dx/dt of the whole state (layout in the module docs). Allocation-free.
///
/// # Panics
/// If `inputs`, `x` or `dxdt` do not match the model (a programming error).
pub fn derivative(model: &Model, inputs: &[SectionInput], x: &[f64], dxdt: &mut [f64]) {
    assert_eq!(dxdt.len(), x.len(), "unsteady::derivative: dxdt length");
    each_section(model, inputs, x, "derivative", |i, _, d| {
        dxdt[STATES_PER_SECTION * i..STATES_PER_SECTION * (i + 1)].copy_from_slice(&d);
    });
}

/// Every section's [`SectionOutput`] into `data.sections`. Allocation-free.
///
/// # Panics
/// If `inputs` or `x` do not match the model (a programming error).
pub fn outputs(model: &Model, data: &mut Data, inputs: &[SectionInput], x: &[f64]) {
    each_section(model, inputs, x, "outputs", |i, o, _| data.sections[i] = o);
}

/// The equilibrium state for constant inputs: xᵢ = Aᵢ α₃/₄ (then α_E = α₃/₄
/// and the lag vanishes).
///
/// # Panics
/// If `inputs` or `x` do not match the model (a programming error).
pub fn steady_state(model: &Model, inputs: &[SectionInput], x: &mut [f64]) {
    check_lengths(model, inputs, x, "steady_state");
    let p = model.params;
    for (i, (c, input)) in model.sections.iter().zip(inputs).enumerate() {
        let (o, _) = section_evaluate(c, &p, input, [0.0, 0.0]);
        x[STATES_PER_SECTION * i] = p.a1 * o.alpha_34;
        x[STATES_PER_SECTION * i + 1] = p.a2 * o.alpha_34;
    }
}
