//! Optional dynamic stall by Øye's time lag of the separation point (Øye
//! 1991, *Dynamic stall simulated as time lag of separation*; Hansen,
//! *Aerodynamics of Wind Turbines*, 2nd ed. 2008, ch. 9), one state f per
//! section, its own slice beside the attached-flow states.
//!
//! With the attached line c_l,inv(α) = c_lα (α − α₀) of the section's
//! [`SectionConstants`], Kirchhoff's flat-plate relation
//! c_l = c_l,inv ((1 + √f)/2)² defines the steady separation point of the
//! polar, f_st = (2 √(c_l,st/c_l,inv) − 1)² clipped to [0, 1], and the fully
//! separated lift c_l,fs = (c_l,st − f_st c_l,inv)/(1 − f_st) (its limit
//! c_l,inv/2 at f_st = 1). The separation point lags,
//! df/dt = (f_st(α) − f)/τ, τ = A c/W (A = 4, Øye), and the lift is
//! c_l = f c_l,inv + (1 − f) c_l,fs, written as the deviation from the polar
//! c_l = c_l,st(α) + (c_l,inv − c_l,fs)(f − f_st) so that steady flow
//! (f = f_st) gives the polar exactly, also where f_st is clipped.
//!
//! The caller evaluates the polar: per section it gives W, the angle α at
//! which the lag acts (the attached model's α_E, as in Hansen, Gaunaa &
//! Madsen 2004, or the quasi-steady α) and c_l,st(α).

use super::{Data, Model, SectionConstants};
use crate::Error;

/// Øye's time-constant factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// A in τ = A c/W [-] (chords travelled).
    pub time_constant_chords: f64,
}

impl Params {
    /// Øye's A = 4.
    pub fn oye() -> Self {
        Params {
            time_constant_chords: 4.0,
        }
    }

    /// A must be positive and finite.
    pub fn validate(&self) -> Result<(), Error> {
        let a = self.time_constant_chords;
        if !(a.is_finite() && a > 0.0) {
            return Err(Error::InvalidParams(format!(
                "dynamic stall: time_constant_chords = {a} must be positive and finite"
            )));
        }
        Ok(())
    }
}

/// What the caller gives per section.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Input {
    /// Relative flow speed W [m/s] (floored at the model's `min_speed`).
    pub speed: f64,
    /// Angle of attack at which the separation lags [rad].
    pub alpha: f64,
    /// The steady polar's lift coefficient at `alpha` [-].
    pub cl_steady: f64,
}

/// The stall outputs of one section.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Output {
    /// Steady separation point f_st of the polar at α [-] (1 attached, 0 separated).
    pub f_steady: f64,
    /// The dynamic lift coefficient [-] (circulatory; add the added mass).
    pub cl: f64,
}

/// Kirchhoff's separation point f = (2 √(c_l,st/c_l,inv) − 1)², clipped to
/// [0, 1] (0 also where the polar's lift has the other sign or c_l,inv = 0
/// with c_l,st ≠ 0; 1 where both vanish).
pub fn separation_point(cl_steady: f64, cl_attached: f64) -> f64 {
    if cl_attached == 0.0 {
        return if cl_steady == 0.0 { 1.0 } else { 0.0 };
    }
    let ratio = cl_steady / cl_attached;
    if ratio <= 0.25 {
        return 0.0;
    }
    let g = 2.0 * ratio.sqrt() - 1.0;
    (g * g).min(1.0)
}

/// f_st and c_l,inv − c_l,fs of one section at (α, c_l,st).
fn separation(c: &SectionConstants, alpha: f64, cl_steady: f64) -> (f64, f64) {
    let cl_inv = c.lift_slope * (alpha - c.zero_lift_angle);
    let f = separation_point(cl_steady, cl_inv);
    // c_l,inv − c_l,fs = (c_l,inv − c_l,st)/(1 − f); Kirchhoff's limit
    // c_l,inv/2 as f → 1 (there c_l,st ≈ c_l,inv)
    let gap = if f > 1.0 - 1e-9 {
        0.5 * cl_inv
    } else {
        (cl_inv - cl_steady) / (1.0 - f)
    };
    (f, gap)
}

/// Check slice lengths (a programming error if wrong).
fn check(model: &Model, inputs: &[Input], f: &[f64], what: &str) {
    let n = model.n_sections();
    assert!(
        inputs.len() == n && f.len() == n,
        "unsteady::stall::{what}: {n} inputs and states needed, got {} and {}",
        inputs.len(),
        f.len()
    );
}

/// df/dt of every section's separation point (one state per section).
/// Allocation-free.
///
/// # Panics
/// If slice lengths do not match the model.
pub fn derivative(model: &Model, params: &Params, inputs: &[Input], f: &[f64], dfdt: &mut [f64]) {
    check(model, inputs, f, "derivative");
    assert_eq!(dfdt.len(), f.len(), "unsteady::stall::derivative: dfdt");
    let floor = model.params().min_speed;
    for (i, (c, input)) in model.sections().iter().zip(inputs).enumerate() {
        let (f_st, _) = separation(c, input.alpha, input.cl_steady);
        let w = input.speed.max(floor);
        dfdt[i] = (f_st - f[i]) * w / (params.time_constant_chords * c.chord);
    }
}

/// Every section's [`Output`] into `data.stall`. Allocation-free.
///
/// # Panics
/// If slice lengths do not match the model.
pub fn outputs(model: &Model, data: &mut Data, inputs: &[Input], f: &[f64]) {
    check(model, inputs, f, "outputs");
    for (i, (c, input)) in model.sections().iter().zip(inputs).enumerate() {
        let (f_st, gap) = separation(c, input.alpha, input.cl_steady);
        data.stall[i] = Output {
            f_steady: f_st,
            cl: input.cl_steady + gap * (f[i] - f_st),
        };
    }
}

/// The equilibrium f = f_st(α) of constant inputs.
///
/// # Panics
/// If slice lengths do not match the model.
pub fn steady_state(model: &Model, inputs: &[Input], f: &mut [f64]) {
    check(model, inputs, f, "steady_state");
    for (i, (c, input)) in model.sections().iter().zip(inputs).enumerate() {
        f[i] = separation(c, input.alpha, input.cl_steady).0;
    }
}
