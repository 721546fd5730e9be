//! The reference flap–lag rotor (Eggleston & Stoddard 1987, p. 211; reference study §5): a rigid hinged blade with periodic coefficients.
//!
//! In non-dimensional time ψ = Ωt (′ = d/dψ), flap β and lag ζ (both [rad]):
//!
//! ```text
//! ζ″ + C_ζ ζ′ + C0 ζ − X_β′(β) β′ + X_β β = F1
//! β″ + C1 β′ + C2 β = F2
//! C0 = 2B cos ψ + K2
//! X_β′ = 2β − (γ/2) A4 + (γ/2) cos ψ [K1 V̄0/2 + (θp/3)(Ū0 + q̄′)] + (γ/2) sin ψ [q̄/2 + (2/3) β Ū0]
//! X_β = (γ/2) Ū0 (λ + θp/3) sin ψ
//! C1 = (γ/8) [1 − (4/3) cos ψ (Ū0 + q̄′)]
//! C2 = K + 2B cos ψ + (γ/6) Ū0 sin ψ
//! ```
//!
//! as quoted in the reference study (eqs. 6, 7), with the forcing F1, F2 and
//! the lag damping C_ζ (left implicit there) derived from strip theory in
//! docs/theory.md ("The reference flap–lag rotor"):
//!
//! ```text
//! F2 = (γ/2) [θp (1/4 − (2/3) U cos ψ) + λ/3 − (λ/2) U cos ψ + (K1 V̄0/4) cos ψ + (q̄/4) sin ψ] + 2 q̄ cos ψ
//! F1 = 2B sin ψ − (γ/2) [θp (λ/3 − (λ/2) U cos ψ + (K1 V̄0/4) cos ψ + (q̄/4) sin ψ)
//!                        + λ²/2 + (2λ/3)(K1 V̄0 cos ψ + q̄ sin ψ) − (c_d0/a)(1/4 − (2/3) U cos ψ)]
//! C_ζ = 2 ζ_s √K2 + (γ/4)(c_d0/a) − (γ/6) θp λ,       U = Ū0 + q̄′
//! ```
//!
//! State layout (flat, as everywhere in rotorsid): `x = [β, ζ, β′, ζ′]`
//! ([rad, rad, rad/rad, rad/rad]); the independent variable is the azimuth
//! ψ [rad], the period 2π.
//!
//! What is here: the parameter set ([`FlapLagParams::typical`]), the
//! non-linear system ([`FlapLag`], a `rotorsid_integrate::System` in ψ), the
//! reference study's second-order finite-difference scheme ([`fd_integrate`]),
//! the periodic steady state by integration ([`settle_periodic`]) and by
//! shooting ([`shooting`]), the exact monodromy of the variational equations
//! ([`exact_monodromy`]), the perturbation experiment ([`perturbation_record`])
//! and the periodic identification + Floquet analysis of its records
//! ([`identify_flaplag`]).

use rotorsid_floquet::faer::Mat;
use rotorsid_floquet::faer::linalg::solvers::Solve;
use rotorsid_floquet::{FloquetAnalysis, FloquetParams, floquet_analysis};
use rotorsid_ident::{
    LsqParams, PeriodicModel, PeriodicParams, PeriodicSeries, identify_periodic, reconstruction_vaf,
};
use rotorsid_integrate::{Rk4Work, System, rk4_step};
use std::f64::consts::TAU;

/// Non-dimensional parameters of the reference flap–lag rotor (no defaults:
/// [`FlapLagParams::typical`] is a documented physically typical set).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FlapLagParams {
    /// Lock number γ = ρ a c R⁴ / I_b [-].
    pub lock_number: f64,
    /// Flap stiffness K = ν_β² = 1 + K_β/(I_b Ω²) (rotating flap frequency², per rev²) [-].
    pub flap_stiffness: f64,
    /// Lag stiffness K2 = ν_ζ² = K_ζ/(I_b Ω²) (rotating lag frequency², per rev²) [-].
    pub lag_stiffness: f64,
    /// Gravity term B = g S_b / (2 I_b Ω²) (S_b blade first mass moment) [-].
    pub gravity: f64,
    /// Vertical shear gradient K1: the axial wind is V0 (1 + K1 r̄ cos ψ) (ψ = 0 blade down,
    /// so the usual shear, more wind higher up, has K1 < 0) [-].
    pub shear_gradient: f64,
    /// Free-stream wind speed V̄0 = V0 / (ΩR) [-].
    pub wind_speed: f64,
    /// Crossflow Ū0: in-plane wind component / (ΩR), horizontal [-].
    pub crossflow: f64,
    /// Yaw rate q̄ = q / Ω [-].
    pub yaw_rate: f64,
    /// q̄′: the in-plane hub velocity from yawing about an axis behind the
    /// hub, / (ΩR); enters like crossflow [-].
    pub yaw_crossflow: f64,
    /// Blade pitch θp, positive increasing the angle of attack α = θp + φ [rad].
    pub pitch: f64,
    /// Inflow ratio λ = V0 (1 − a) / (ΩR) [-].
    pub inflow_ratio: f64,
    /// Axisymmetric flow term A4 (strip theory: −(θp/4 + 2λ/3), [`strip_theory_a4`]) [-].
    pub axisymmetric_flow: f64,
    /// Profile drag over lift slope c_d0 / a [-].
    pub drag_ratio: f64,
    /// Structural lag damping ratio ζ_s (fraction of critical) [-].
    pub lag_structural_damping: f64,
}

/// Strip-theory value of the axisymmetric flow term, A4 = −(θp/4 + 2λ/3).
pub fn strip_theory_a4(pitch: f64, inflow_ratio: f64) -> f64 {
    -(pitch / 4.0 + 2.0 * inflow_ratio / 3.0)
}

impl FlapLagParams {
    /// A physically typical set for a ~40 m, 38 rpm stall-era rotor
    /// (R = 20 m, Ω = 4 rad/s, V0 = 8 m/s, a = 1/3, uniform blade):
    /// γ = 6, K = 1.2, K2 = 2.0, B = 1.5 g/(2 R Ω²) = 0.023,
    /// K1 = −0.1 (power-law shear 0.2 at 40 m hub height: 0.2 R/H),
    /// V̄0 = 0.1, λ = 0.0667, Ū0 = 0.02 (≈ 11° yaw misalignment),
    /// q̄ = 0.005 (1.1°/s yaw rate), q̄′ = 0, θp = 0.04 rad (α ≈ 6° at the tip),
    /// A4 from strip theory, c_d0/a = 0.01/5.7, ζ_s = 0.5 %.
    pub fn typical() -> Self {
        let (pitch, inflow_ratio) = (0.04, 0.1 * (1.0 - 1.0 / 3.0));
        Self {
            lock_number: 6.0,
            flap_stiffness: 1.2,
            lag_stiffness: 2.0,
            gravity: 1.5 * 9.81 / (2.0 * 20.0 * 16.0),
            shear_gradient: -0.1,
            wind_speed: 0.1,
            crossflow: 0.02,
            yaw_rate: 0.005,
            yaw_crossflow: 0.0,
            pitch,
            inflow_ratio,
            axisymmetric_flow: strip_theory_a4(pitch, inflow_ratio),
            drag_ratio: 0.01 / 5.7,
            lag_structural_damping: 0.005,
        }
    }

    /// The same rotor with every periodic term removed (no gravity, shear,
    /// crossflow or yaw): constant coefficients.
    pub fn without_periodic_terms(&self) -> Self {
        Self {
            gravity: 0.0,
            shear_gradient: 0.0,
            crossflow: 0.0,
            yaw_rate: 0.0,
            yaw_crossflow: 0.0,
            ..self.clone()
        }
    }

    /// Check that every parameter is finite and the stiffnesses and Lock number positive.
    pub fn validate(&self) -> Result<(), Error> {
        let fields = [
            ("lock_number", self.lock_number),
            ("flap_stiffness", self.flap_stiffness),
            ("lag_stiffness", self.lag_stiffness),
            ("gravity", self.gravity),
            ("shear_gradient", self.shear_gradient),
            ("wind_speed", self.wind_speed),
            ("crossflow", self.crossflow),
            ("yaw_rate", self.yaw_rate),
            ("yaw_crossflow", self.yaw_crossflow),
            ("pitch", self.pitch),
            ("inflow_ratio", self.inflow_ratio),
            ("axisymmetric_flow", self.axisymmetric_flow),
            ("drag_ratio", self.drag_ratio),
            ("lag_structural_damping", self.lag_structural_damping),
        ];
        for (name, v) in fields {
            if !v.is_finite() {
                return Err(Error::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be finite",
                });
            }
        }
        for (name, v) in [
            ("lock_number", self.lock_number),
            ("flap_stiffness", self.flap_stiffness),
            ("lag_stiffness", self.lag_stiffness),
        ] {
            if !(v > 0.0) {
                return Err(Error::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be > 0",
                });
            }
        }
        Ok(())
    }

    /// Set one parameter by its field name (for `--param name=value`).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), Error> {
        let slot = match name {
            "gamma" | "lock_number" => &mut self.lock_number,
            "K" | "flap_stiffness" => &mut self.flap_stiffness,
            "K2" | "lag_stiffness" => &mut self.lag_stiffness,
            "B" | "gravity" => &mut self.gravity,
            "K1" | "shear_gradient" => &mut self.shear_gradient,
            "V0" | "wind_speed" => &mut self.wind_speed,
            "U0" | "crossflow" => &mut self.crossflow,
            "q" | "yaw_rate" => &mut self.yaw_rate,
            "q_prime" | "yaw_crossflow" => &mut self.yaw_crossflow,
            "theta_p" | "pitch" => &mut self.pitch,
            "lambda" | "inflow_ratio" => &mut self.inflow_ratio,
            "A4" | "axisymmetric_flow" => &mut self.axisymmetric_flow,
            "cd_over_a" | "drag_ratio" => &mut self.drag_ratio,
            "zeta_s" | "lag_structural_damping" => &mut self.lag_structural_damping,
            _ => return Err(Error::UnknownParameter(name.to_string())),
        };
        *slot = value;
        Ok(())
    }
}

/// Errors of the flap–lag rotor.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A parameter out of range.
    #[error("flap-lag parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Field name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A `--param` name that does not exist.
    #[error(
        "unknown flap-lag parameter '{0}' (known: gamma, K, K2, B, K1, V0, U0, q, q_prime, \
         theta_p, lambda, A4, cd_over_a, zeta_s)"
    )]
    UnknownParameter(String),
    /// Integration until periodic did not reach the tolerance.
    #[error(
        "no periodic steady state after {revolutions} revolutions: one-revolution change \
         {change:e} > tolerance {tolerance:e}"
    )]
    NotPeriodic {
        /// Revolutions integrated.
        revolutions: usize,
        /// Last max |x(ψ + 2π) − x(ψ)|.
        change: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// Newton on the period map did not converge.
    #[error("shooting did not converge in {iterations} iterations: residual {residual:e}")]
    ShootingFailed {
        /// Iterations made.
        iterations: usize,
        /// Last residual max |P(x0) − x0|.
        residual: f64,
    },
    /// The state left any bound (the rotor is unstable at these parameters).
    #[error("the state became non-finite at ψ = {psi} rad")]
    BlowUp {
        /// Azimuth reached [rad].
        psi: f64,
    },
    /// The exact monodromy did not converge by step halving.
    #[error(
        "exact monodromy not converged: error estimate {error_estimate:e} > {tolerance:e} with \
         {steps_per_revolution} steps per revolution"
    )]
    MonodromyNotConverged {
        /// Steps per revolution of the last integration.
        steps_per_revolution: usize,
        /// Its error estimate.
        error_estimate: f64,
        /// The tolerance.
        tolerance: f64,
    },
    /// Identification failed.
    #[error(transparent)]
    Identification(#[from] rotorsid_ident::PeriodicError),
    /// Floquet analysis failed.
    #[error(transparent)]
    Floquet(#[from] rotorsid_floquet::Error),
}

/// The coefficients of the equations at one azimuth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// C0 (lag stiffness).
    pub c0: f64,
    /// C1 (flap damping).
    pub c1: f64,
    /// C2 (flap stiffness).
    pub c2: f64,
    /// C_ζ (lag damping).
    pub c_zeta: f64,
    /// The part of X_β′ independent of β.
    pub x_beta_rate0: f64,
    /// ∂X_β′/∂β = 2 + (γ/3) Ū0 sin ψ.
    pub x_beta_rate_slope: f64,
    /// X_β.
    pub x_beta: f64,
    /// F1 (lag forcing).
    pub f1: f64,
    /// F2 (flap forcing).
    pub f2: f64,
}

/// Evaluate every coefficient at azimuth ψ [rad].
pub fn coefficients(p: &FlapLagParams, psi: f64) -> Coefficients {
    let (s, c) = psi.sin_cos();
    let g = p.lock_number;
    let u = p.crossflow + p.yaw_crossflow;
    let (th, la) = (p.pitch, p.inflow_ratio);
    let shear = p.shear_gradient * p.wind_speed;
    let c0 = 2.0 * p.gravity * c + p.lag_stiffness;
    let c1 = g / 8.0 * (1.0 - 4.0 / 3.0 * c * u);
    let c2 = p.flap_stiffness + 2.0 * p.gravity * c + g / 6.0 * p.crossflow * s;
    let x_beta_rate0 = -g / 2.0 * p.axisymmetric_flow
        + g / 2.0 * c * (shear / 2.0 + th / 3.0 * u)
        + g / 2.0 * s * (p.yaw_rate / 2.0);
    let x_beta_rate_slope = 2.0 + g / 2.0 * s * (2.0 / 3.0) * p.crossflow;
    let x_beta = g / 2.0 * p.crossflow * (la + th / 3.0) * s;
    let f2 = g / 2.0
        * (th * (0.25 - 2.0 / 3.0 * u * c) + la / 3.0 - la / 2.0 * u * c
            + shear / 4.0 * c
            + p.yaw_rate / 4.0 * s)
        + 2.0 * p.yaw_rate * c;
    let f1 = 2.0 * p.gravity * s
        - g / 2.0
            * (th * (la / 3.0 - la / 2.0 * u * c + shear / 4.0 * c + p.yaw_rate / 4.0 * s)
                + la * la / 2.0
                + 2.0 * la / 3.0 * (shear * c + p.yaw_rate * s)
                - p.drag_ratio * (0.25 - 2.0 / 3.0 * u * c));
    let c_zeta = 2.0 * p.lag_structural_damping * p.lag_stiffness.sqrt() + g / 4.0 * p.drag_ratio
        - g / 6.0 * th * la;
    Coefficients {
        c0,
        c1,
        c2,
        c_zeta,
        x_beta_rate0,
        x_beta_rate_slope,
        x_beta,
        f1,
        f2,
    }
}

/// The non-linear flap–lag system in ψ, state `[β, ζ, β′, ζ′]`.
#[derive(Debug, Clone)]
pub struct FlapLag {
    /// Its parameters.
    pub params: FlapLagParams,
}

impl System for FlapLag {
    fn dim(&self) -> usize {
        4
    }
    fn derivative(&mut self, psi: f64, x: &[f64], dxdt: &mut [f64]) {
        let k = coefficients(&self.params, psi);
        let (beta, zeta, db, dz) = (x[0], x[1], x[2], x[3]);
        dxdt[0] = db;
        dxdt[1] = dz;
        dxdt[2] = k.f2 - k.c1 * db - k.c2 * beta;
        dxdt[3] = k.f1 - k.c_zeta * dz - k.c0 * zeta
            + (k.x_beta_rate0 + k.x_beta_rate_slope * beta) * db
            - k.x_beta * beta;
    }
}

/// The Jacobian `∂f/∂x` (row-major 4 × 4) of [`FlapLag`] at `(ψ, x)`.
pub fn jacobian(p: &FlapLagParams, psi: f64, x: &[f64]) -> [f64; 16] {
    let k = coefficients(p, psi);
    let (beta, db) = (x[0], x[2]);
    #[rustfmt::skip]
    let j = [
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        -k.c2, 0.0, -k.c1, 0.0,
        k.x_beta_rate_slope * db - k.x_beta, -k.c0, k.x_beta_rate0 + k.x_beta_rate_slope * beta, -k.c_zeta,
    ];
    j
}

/// The state together with its variational equations `Ψ′ = J(ψ, x) Ψ`:
/// 4 + 16 states (`Ψ` column-major). RK4 on this system gives the exact
/// Jacobian of the RK4 map, which is what Newton's method on the period map needs.
struct Variational {
    params: FlapLagParams,
    nonlinear: FlapLag,
}

impl System for Variational {
    fn dim(&self) -> usize {
        20
    }
    fn derivative(&mut self, psi: f64, x: &[f64], dxdt: &mut [f64]) {
        self.nonlinear.derivative(psi, &x[..4], &mut dxdt[..4]);
        let j = jacobian(&self.params, psi, &x[..4]);
        for col in 0..4 {
            for row in 0..4 {
                let mut acc = 0.0;
                for m in 0..4 {
                    acc += j[row * 4 + m] * x[4 + col * 4 + m];
                }
                dxdt[4 + col * 4 + row] = acc;
            }
        }
    }
}

/// Integrate one revolution `[ψ0, ψ0 + 2π]` with `n_steps` RK4 steps, in place.
pub fn rk4_revolution(
    p: &FlapLagParams,
    x: &mut [f64],
    psi0: f64,
    n_steps: usize,
) -> Result<(), Error> {
    let mut sys = FlapLag { params: p.clone() };
    let mut work = Rk4Work::new(4);
    let h = TAU / n_steps as f64;
    for i in 0..n_steps {
        rk4_step(&mut sys, &mut work, psi0 + i as f64 * h, h, x);
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err(Error::BlowUp { psi: psi0 + TAU });
    }
    Ok(())
}

/// The period map and its Jacobian (the monodromy of the RK4 map) from `x0` at ψ = 0.
pub fn period_map_with_jacobian(
    p: &FlapLagParams,
    x0: &[f64],
    n_steps: usize,
) -> Result<([f64; 4], Mat<f64>), Error> {
    let mut sys = Variational {
        params: p.clone(),
        nonlinear: FlapLag { params: p.clone() },
    };
    let mut work = Rk4Work::new(20);
    let mut z = [0.0; 20];
    z[..4].copy_from_slice(x0);
    for i in 0..4 {
        z[4 + i * 4 + i] = 1.0;
    }
    let h = TAU / n_steps as f64;
    for i in 0..n_steps {
        rk4_step(&mut sys, &mut work, i as f64 * h, h, &mut z);
    }
    if z.iter().any(|v| !v.is_finite()) {
        return Err(Error::BlowUp { psi: TAU });
    }
    let phi = Mat::from_fn(4, 4, |i, j| z[4 + j * 4 + i]);
    Ok(([z[0], z[1], z[2], z[3]], phi))
}

/// A periodic steady state and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicState {
    /// The state at ψ = 0 (mod 2π) `[β, ζ, β′, ζ′]`.
    pub x0: [f64; 4],
    /// max |P(x0) − x0| of the one-revolution map.
    pub residual: f64,
    /// Revolutions integrated ([`settle_periodic`]) or Newton iterations ([`shooting`]).
    pub iterations: usize,
}

/// From zero initial conditions, integrate revolution by revolution until
/// the one-revolution change max |x(2π(i+1)) − x(2πi)| is at most `tolerance`.
pub fn settle_periodic(
    p: &FlapLagParams,
    steps_per_revolution: usize,
    tolerance: f64,
    max_revolutions: usize,
) -> Result<PeriodicState, Error> {
    p.validate()?;
    let mut x = [0.0; 4];
    let mut change = f64::INFINITY;
    for rev in 1..=max_revolutions {
        let prev = x;
        rk4_revolution(p, &mut x, 0.0, steps_per_revolution)?;
        change = x
            .iter()
            .zip(&prev)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        if change <= tolerance {
            return Ok(PeriodicState {
                x0: x,
                residual: change,
                iterations: rev,
            });
        }
    }
    Err(Error::NotPeriodic {
        revolutions: max_revolutions,
        change,
        tolerance,
    })
}

/// The periodic steady state by shooting: Newton's method on `P(x0) − x0 = 0`
/// with the Jacobian `Φ − I` from the variational equations, starting at `start`.
pub fn shooting(
    p: &FlapLagParams,
    start: [f64; 4],
    steps_per_revolution: usize,
    tolerance: f64,
    max_iterations: usize,
) -> Result<PeriodicState, Error> {
    p.validate()?;
    let (x0, residual, iterations, _) = newton_on_period_map(
        |x| period_map_with_jacobian(p, x, steps_per_revolution),
        |r| r.iter().fold(0.0f64, |m, v| m.max(v.abs())),
        start,
        (tolerance, max_iterations),
        |iterations, residual| Error::ShootingFailed {
            iterations,
            residual,
        },
    )?;
    Ok(PeriodicState {
        x0,
        residual,
        iterations,
    })
}

/// Newton's method on `P(x0) − x0 = 0` for a 4-state one-revolution map
/// `map(x) = (P(x), Φ(x))` (Φ its Jacobian, the monodromy), with the
/// residual measured by `norm`: `(x0, residual, iterations, Φ(x0))`, or
/// `failed(max_iterations, residual)` after `max_iterations` Newton steps.
/// Shared by this module and the rigid rotor of `crate::rigid_rotor`.
pub(crate) fn newton_on_period_map<E>(
    mut map: impl FnMut(&[f64; 4]) -> Result<([f64; 4], Mat<f64>), E>,
    norm: impl Fn(&[f64]) -> f64,
    start: [f64; 4],
    (tolerance, max_iterations): (f64, usize),
    failed: impl FnOnce(usize, f64) -> E,
) -> Result<([f64; 4], f64, usize, Mat<f64>), E> {
    let mut x = start;
    let mut residual = f64::INFINITY;
    for it in 0..=max_iterations {
        let (px, phi) = map(&x)?;
        let r: Vec<f64> = (0..4).map(|i| px[i] - x[i]).collect();
        residual = norm(&r);
        if residual <= tolerance {
            return Ok((x, residual, it, phi));
        }
        if it == max_iterations {
            break;
        }
        let jm = Mat::from_fn(4, 4, |i, j| phi[(i, j)] - if i == j { 1.0 } else { 0.0 });
        let rhs = Mat::from_fn(4, 1, |i, _| -r[i]);
        let dx = jm.partial_piv_lu().solve(&rhs);
        for i in 0..4 {
            x[i] += dx[(i, 0)];
        }
    }
    Err(failed(max_iterations, residual))
}

/// The exact monodromy of the variational equations about the periodic
/// steady state, converged by step halving.
#[derive(Debug, Clone)]
pub struct ExactMonodromy {
    /// The periodic state at ψ = 0 (shooting at the final step).
    pub periodic: PeriodicState,
    /// The monodromy (4 × 4).
    pub monodromy: Mat<f64>,
    /// RK4 steps per revolution of the accepted result.
    pub steps_per_revolution: usize,
    /// max |Φ_h − Φ_2h| / 15 (Richardson estimate for RK4).
    pub error_estimate: f64,
}

/// Exact monodromy: shooting + variational equations with RK4, halving the
/// step from `steps_per_revolution` until the error estimate is at most `tolerance`.
pub fn exact_monodromy(
    p: &FlapLagParams,
    steps_per_revolution: usize,
    tolerance: f64,
    max_halvings: usize,
) -> Result<ExactMonodromy, Error> {
    let mut n = steps_per_revolution;
    let mut periodic = shooting(p, [0.0; 4], n, 1e-13, 20)?;
    let (_, mut phi) = period_map_with_jacobian(p, &periodic.x0, n)?;
    let mut error_estimate = f64::INFINITY;
    for _ in 0..max_halvings {
        n *= 2;
        periodic = shooting(p, periodic.x0, n, 1e-13, 20)?;
        let (_, fine) = period_map_with_jacobian(p, &periodic.x0, n)?;
        let mut change = 0.0f64;
        for i in 0..4 {
            for j in 0..4 {
                change = change.max((fine[(i, j)] - phi[(i, j)]).abs());
            }
        }
        error_estimate = change / 15.0;
        phi = fine;
        if error_estimate <= tolerance {
            return Ok(ExactMonodromy {
                periodic,
                monodromy: phi,
                steps_per_revolution: n,
                error_estimate,
            });
        }
    }
    Err(Error::MonodromyNotConverged {
        steps_per_revolution: n,
        error_estimate,
        tolerance,
    })
}

/// Integrate with the reference study's second-order finite-difference scheme:
/// central differences for y″ and y′ at step j, the coefficient X_β′ evaluated
/// with β_j (linearized), flap first (it does not depend on ζ), then lag with
/// β′_j = (β_{j+1} − β_{j−1})/(2h). The first step uses the Taylor start
/// y_1 = y_0 + h y′_0 + h²/2 y″_0. Returns `[β_j, ζ_j]` for j = 0..=n_steps
/// (sample-major, 2 per step).
pub fn fd_integrate(
    p: &FlapLagParams,
    x0: [f64; 4],
    psi0: f64,
    h: f64,
    n_steps: usize,
) -> Vec<f64> {
    let mut out = Vec::with_capacity(2 * (n_steps + 1));
    out.extend_from_slice(&[x0[0], x0[1]]);
    if n_steps == 0 {
        return out;
    }
    let mut sys = FlapLag { params: p.clone() };
    let mut d = [0.0; 4];
    sys.derivative(psi0, &x0, &mut d);
    let (mut b_prev, mut z_prev) = (x0[0], x0[1]);
    let (mut b, mut z) = (
        x0[0] + h * x0[2] + 0.5 * h * h * d[2],
        x0[1] + h * x0[3] + 0.5 * h * h * d[3],
    );
    out.extend_from_slice(&[b, z]);
    for j in 1..n_steps {
        let k = coefficients(p, psi0 + j as f64 * h);
        let h2 = h * h;
        let b_next = (k.f2 * h2 - k.c2 * h2 * b + 2.0 * b - b_prev + 0.5 * k.c1 * h * b_prev)
            / (1.0 + 0.5 * k.c1 * h);
        let db = (b_next - b_prev) / (2.0 * h);
        let xbr = k.x_beta_rate0 + k.x_beta_rate_slope * b;
        let rhs = k.f1 + xbr * db - k.x_beta * b;
        let z_next = (rhs * h2 - k.c0 * h2 * z + 2.0 * z - z_prev + 0.5 * k.c_zeta * h * z_prev)
            / (1.0 + 0.5 * k.c_zeta * h);
        b_prev = b;
        z_prev = z;
        b = b_next;
        z = z_next;
        out.extend_from_slice(&[b, z]);
    }
    out
}

/// Knobs of the perturbation experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentParams {
    /// Samples per revolution N.
    pub samples_per_revolution: usize,
    /// RK4 steps between samples.
    pub steps_per_sample: usize,
    /// Revolutions recorded after the perturbation.
    pub revolutions: usize,
    /// Revolutions of steady operation before the perturbation (the reference study: 5).
    pub settle_revolutions: usize,
}

/// One perturbation experiment: the periodic steady state, perturbed by
/// `delta` (added to `[β, ζ, β′, ζ′]`) at ψ = 2π·settle_revolutions,
/// integrated for `revolutions`, minus the steady periodic response sampled
/// at the same azimuths. Sample-major `[β, ζ, β′, ζ′]`, N·revolutions + 1
/// samples, the first at azimuth step 0.
pub fn perturbation_record(
    p: &FlapLagParams,
    steady: &PeriodicState,
    delta: [f64; 4],
    ex: &ExperimentParams,
) -> Result<Vec<f64>, Error> {
    let n_per = ex.samples_per_revolution;
    let h = TAU / (n_per * ex.steps_per_sample) as f64;
    let mut sys = FlapLag { params: p.clone() };
    let mut work = Rk4Work::new(4);
    // The steady response over one revolution at the sample azimuths.
    let mut steady_samples = Vec::with_capacity(4 * n_per);
    let mut x = steady.x0;
    for k in 0..n_per {
        steady_samples.extend_from_slice(&x);
        for s in 0..ex.steps_per_sample {
            let psi = (k * ex.steps_per_sample + s) as f64 * h;
            rk4_step(&mut sys, &mut work, psi, h, &mut x);
        }
    }
    let psi_start = TAU * ex.settle_revolutions as f64;
    let mut x = [0.0; 4];
    for i in 0..4 {
        x[i] = steady.x0[i] + delta[i];
    }
    let n_samples = n_per * ex.revolutions + 1;
    let mut out = Vec::with_capacity(4 * n_samples);
    for sample in 0..n_samples {
        let k = sample % n_per;
        for i in 0..4 {
            out.push(x[i] - steady_samples[4 * k + i]);
        }
        if sample + 1 == n_samples {
            break;
        }
        for s in 0..ex.steps_per_sample {
            let step = (sample * ex.steps_per_sample + s) as f64;
            rk4_step(&mut sys, &mut work, psi_start + step * h, h, &mut x);
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(Error::BlowUp {
                psi: psi_start + (sample + 1) as f64 * TAU / n_per as f64,
            });
        }
    }
    Ok(out)
}

/// Identified periodic model, its Floquet analysis and the reconstruction VAF.
#[derive(Debug, Clone)]
pub struct FlapLagIdentification {
    /// The identified `A_k`.
    pub model: PeriodicModel,
    /// Floquet analysis of the identified model (time in ψ: Δψ = 2π/N, Ω = 1).
    pub floquet: FloquetAnalysis,
    /// VAF [%] of `[β, ζ, β′, ζ′]` reconstructed from each record's initial state.
    pub vaf_percent: Vec<f64>,
}

/// The state names of the records.
pub const STATE_NAMES: [&str; 4] = ["beta", "zeta", "beta_rate", "zeta_rate"];

/// Run the perturbation experiments `deltas` about the periodic steady state
/// (found by shooting), identify the periodic model and analyse it.
pub fn identify_flaplag(
    p: &FlapLagParams,
    deltas: &[[f64; 4]],
    ex: &ExperimentParams,
    floquet_params: &FloquetParams,
) -> Result<(PeriodicState, FlapLagIdentification), Error> {
    let n_steps = ex.samples_per_revolution * ex.steps_per_sample;
    let steady = shooting(p, [0.0; 4], n_steps, 1e-13, 20)?;
    let records: Vec<Vec<f64>> = deltas
        .iter()
        .map(|d| perturbation_record(p, &steady, *d, ex))
        .collect::<Result<_, _>>()?;
    let series: Vec<PeriodicSeries> = records
        .iter()
        .map(|r| PeriodicSeries {
            samples: r,
            first_azimuth_step: 0,
        })
        .collect();
    let names: Vec<String> = STATE_NAMES.iter().map(|s| s.to_string()).collect();
    let model = identify_periodic(
        &series,
        &names,
        &PeriodicParams {
            period_samples: ex.samples_per_revolution,
            lsq: LsqParams::qr(1e12),
        },
    )?;
    let vaf_percent = reconstruction_vaf(&model, &series);
    let floquet = floquet_analysis(
        &model.a,
        TAU / ex.samples_per_revolution as f64,
        floquet_params,
    )?;
    Ok((
        steady,
        FlapLagIdentification {
            model,
            floquet,
            vaf_percent,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotorsid_integrate::jacobian_central;

    fn fl_params() -> FloquetParams {
        FloquetParams {
            n_harmonics: 2,
            marginal_tolerance: 1e-6,
            keep_periodic_shapes: false,
        }
    }

    fn experiment() -> ExperimentParams {
        ExperimentParams {
            samples_per_revolution: 200,
            steps_per_sample: 2,
            revolutions: 4,
            settle_revolutions: 5,
        }
    }

    /// Perturbations small enough to stay linear: the quadratic term 2 δβ δβ′
    /// is 1e-6 of the linear ones.
    const DELTAS: [[f64; 4]; 4] = [
        [1e-6, 0.0, 0.0, 0.0],
        [0.0, 1e-6, 0.0, 0.0],
        [0.0, 0.0, 1e-6, 0.0],
        [0.0, 0.0, 0.0, 1e-6],
    ];

    fn sorted_multipliers(phi: &Mat<f64>) -> Vec<rotorsid_floquet::faer::c64> {
        let mut mu = phi.eigenvalues().unwrap();
        mu.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(a.im.total_cmp(&b.im)));
        mu
    }

    #[test]
    fn the_analytic_jacobian_matches_central_differences() {
        let p = FlapLagParams::typical();
        let mut sys = FlapLag { params: p.clone() };
        let x = [0.08, -0.02, 0.01, 0.003];
        for psi in [0.0, 1.0, 2.5, 4.0] {
            let fd = jacobian_central(&mut sys, psi, &x, 6e-6);
            let an = jacobian(&p, psi, &x);
            for (a, b) in fd.iter().zip(an.iter()) {
                // Central differences: O(h²) truncation of a quadratic f is exact; round-off ~1e-10.
                assert!((a - b).abs() < 1e-9, "{a} vs {b}");
            }
        }
    }

    #[test]
    fn the_steady_state_by_integration_and_by_shooting_agree() {
        let p = FlapLagParams::typical();
        let n = 400;
        let shot = shooting(&p, [0.0; 4], n, 1e-13, 20).unwrap();
        assert!(shot.residual <= 1e-13 && shot.iterations <= 4, "{shot:?}");
        // The lag mode decays as e^{−π C_ζ} ≈ 0.955 per revolution: hundreds of revolutions.
        let settled = settle_periodic(&p, n, 1e-10, 2000).unwrap();
        let diff = settled
            .x0
            .iter()
            .zip(&shot.x0)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        // A one-revolution change of 1e-10 with contraction 0.955 leaves ≲ 1e-10/(1 − 0.955) ≈ 2e-9.
        assert!(diff < 5e-9, "settled vs shooting {diff:e}; {settled:?}");
        // The mean coning follows the constant flap forcing: β0 ≈ F2/K ≈ 0.08.
        assert!(
            shot.x0[0] > 0.0 && shot.x0[0] < 0.2,
            "coning {}",
            shot.x0[0]
        );
    }

    #[test]
    fn finite_differences_converge_at_second_order_to_rk4() {
        let p = FlapLagParams::typical();
        let x0 = [0.05, 0.01, 0.0, 0.0];
        let psi_end = 4.0 * TAU;
        let reference = {
            let mut x = x0;
            for r in 0..4 {
                rk4_revolution(&p, &mut x, r as f64 * TAU, 4000).unwrap();
            }
            x
        };
        let err = |n: usize| {
            let out = fd_integrate(&p, x0, 0.0, psi_end / n as f64, n);
            let last = &out[2 * n..];
            (last[0] - reference[0])
                .abs()
                .max((last[1] - reference[1]).abs())
        };
        let (e1, e2, e3) = (err(800), err(1600), err(3200));
        let (o1, o2) = ((e1 / e2).log2(), (e2 / e3).log2());
        // Second order: ratios of 4 (order 2) up to higher-order terms.
        assert!(
            (o1 - 2.0).abs() < 0.15 && (o2 - 2.0).abs() < 0.1,
            "orders {o1}, {o2} ({e1:e}, {e2:e}, {e3:e})"
        );
        assert!(e3 < 1e-5);
    }

    #[test]
    fn identified_floquet_multipliers_match_the_exact_monodromy_of_the_variational_equations() {
        let p = FlapLagParams::typical();
        let exact = exact_monodromy(&p, 400, 1e-12, 6).unwrap();
        assert!(exact.error_estimate <= 1e-12);
        let (steady, id) = identify_flaplag(&p, &DELTAS, &experiment(), &fl_params()).unwrap();
        assert!(steady.residual <= 1e-13);
        let mu_exact = sorted_multipliers(&exact.monodromy);
        let d = rotorsid_floquet::multiplier_distance(&id.floquet.multipliers, &mu_exact);
        eprintln!(
            "flap-lag: multipliers exact {mu_exact:?}, identified - exact {d:e}, VAF {:?}",
            id.vaf_percent
        );
        assert!(d < 1e-4, "multipliers off by {d:e}");
        assert!(
            id.vaf_percent[0] >= 99.9 && id.vaf_percent[1] >= 99.9,
            "{:?}",
            id.vaf_percent
        );
        // The flap block does not see ζ: its multipliers' product is e^{−∫C1} = e^{−πγ/4}
        // (Liouville on the flap block), the lag pair's e^{−2π C_ζ}.
        let c = coefficients(&p, 0.0);
        let det_exact: f64 = (-(p.lock_number / 8.0 + c.c_zeta) * TAU).exp();
        let det_id = id
            .floquet
            .multipliers
            .iter()
            .fold(rotorsid_floquet::faer::c64::new(1.0, 0.0), |a, b| a * b);
        assert!(
            (det_id.re - det_exact).abs() < 1e-6 * det_exact.max(1e-3),
            "{det_id} vs {det_exact}"
        );
    }

    #[test]
    fn without_periodic_terms_floquet_equals_the_ordinary_eigenvalues() {
        let p = FlapLagParams::typical().without_periodic_terms();
        let exact = exact_monodromy(&p, 400, 1e-12, 6).unwrap();
        // Constant coefficients: the steady state is constant and so is the Jacobian.
        let j = jacobian(&p, 0.0, &exact.periodic.x0);
        let jm = Mat::from_fn(4, 4, |r, c| j[r * 4 + c]);
        let lam = jm.eigenvalues().unwrap();
        let (_, id) = identify_flaplag(&p, &DELTAS, &experiment(), &fl_params()).unwrap();
        for mode in &id.floquet.modes {
            let nearest = lam
                .iter()
                .map(|l| (l - mode.principal_exponent).norm())
                .fold(f64::INFINITY, f64::min);
            // In ψ, Ω = 1: principal exponents are eigenvalues in 1/rad. The
            // identified RK4 maps carry ~1e-9; 1e-6 is a wide margin.
            assert!(
                nearest < 1e-6,
                "{} not an eigenvalue of {lam:?}",
                mode.principal_exponent
            );
            assert!(mode.dominant_participation > 1.0 - 1e-9);
        }
        // Lag at √K2 ≈ 1.41 /rev is resolved above Ω/2, not folded to 0.41.
        let lag = id
            .floquet
            .modes
            .iter()
            .find(|m| m.frequency_hz * TAU > 1.0)
            .unwrap();
        assert_eq!(lag.dominant_harmonic, 1);
    }

    #[test]
    fn pitch_sweep_through_the_lag_stability_boundary_by_identification_and_exactly() {
        // The flap block does not see ζ, so the lag pair decides stability; with
        // K2 = 2 (away from the Mathieu tongues of C0 = K2 + 2B cos ψ) its
        // multipliers are e^{−π C_ζ ± iν·2π}: ρ = 1 exactly where C_ζ = 0,
        // θp* = (2 ζ_s √K2 + (γ/4) c_d0/a) / ((γ/6) λ).
        let base = FlapLagParams::typical();
        let theta_star = (2.0 * base.lag_structural_damping * base.lag_stiffness.sqrt()
            + base.lock_number / 4.0 * base.drag_ratio)
            / (base.lock_number / 6.0 * base.inflow_ratio);
        let with_pitch = |th: f64| {
            let mut p = base.clone();
            p.pitch = th;
            p.axisymmetric_flow = strip_theory_a4(th, p.inflow_ratio);
            p
        };
        let ex = ExperimentParams {
            revolutions: 3,
            ..experiment()
        };
        let exact_rho = |th: f64| {
            let m = exact_monodromy(&with_pitch(th), 400, 1e-11, 4).unwrap();
            sorted_multipliers(&m.monodromy)[0].norm() - 1.0
        };
        let identified_rho = |th: f64| {
            let (_, id) = identify_flaplag(&with_pitch(th), &DELTAS, &ex, &fl_params()).unwrap();
            id.floquet.spectral_radius - 1.0
        };
        let bisect = |f: &dyn Fn(f64) -> f64| {
            let (mut lo, mut hi) = (0.5 * theta_star, 1.5 * theta_star);
            assert!(f(lo) < 0.0 && f(hi) > 0.0);
            for _ in 0..30 {
                let mid = 0.5 * (lo + hi);
                if f(mid) < 0.0 { lo = mid } else { hi = mid }
            }
            0.5 * (lo + hi)
        };
        let te = bisect(&exact_rho);
        let ti = bisect(&identified_rho);
        eprintln!("pitch boundary: analytic {theta_star}, exact {te}, identified {ti}");
        // Analytic to the bisection width (θ* 2^-30) and the RK4 error of ρ (~1e-10).
        assert!(
            (te - theta_star).abs() < 1e-6 * theta_star,
            "exact {te} vs analytic {theta_star}"
        );
        // The issue asks for 1 %; identification is far better on noise-free data.
        assert!((ti - te).abs() < 1e-3 * te, "identified {ti} vs exact {te}");
    }

    #[test]
    fn gravity_sweep_through_the_first_lag_tongue_of_a_soft_in_plane_rotor() {
        // A soft-in-plane rotor, ν_ζ ≈ 0.51/rev (K2 = 0.26): the gravity term of
        // C0 = K2 + 2B cos ψ pumps the lag parametrically (a damped Mathieu
        // equation, δ = K2, ε = 2B) and the lag goes unstable through the first
        // tongue with real negative multipliers. First-order averaging: the
        // boundary is where (1/2)√(ε²/4 − Δ²) = C_ζ/2, Δ = K2 − 1/4 (+ ε²/8).
        let mut base = FlapLagParams::typical();
        base.lag_stiffness = 0.26;
        let with_gravity = |b: f64| FlapLagParams {
            gravity: b,
            ..base.clone()
        };
        let ex = ExperimentParams {
            revolutions: 3,
            ..experiment()
        };
        let exact_rho = |b: f64| {
            let m = exact_monodromy(&with_gravity(b), 400, 1e-11, 4).unwrap();
            sorted_multipliers(&m.monodromy)[0].norm() - 1.0
        };
        let identified_rho = |b: f64| {
            let (_, id) = identify_flaplag(&with_gravity(b), &DELTAS, &ex, &fl_params()).unwrap();
            id.floquet.spectral_radius - 1.0
        };
        let bisect = |f: &dyn Fn(f64) -> f64| {
            let (mut lo, mut hi) = (0.0, 0.03);
            assert!(f(lo) < 0.0 && f(hi) > 0.0);
            for _ in 0..30 {
                let mid = 0.5 * (lo + hi);
                if f(mid) < 0.0 { lo = mid } else { hi = mid }
            }
            0.5 * (lo + hi)
        };
        let be = bisect(&exact_rho);
        let bi = bisect(&identified_rho);
        let c_zeta = coefficients(&base, 0.0).c_zeta;
        let first_order = ((0.26f64 - 0.25).powi(2) + c_zeta * c_zeta / 4.0).sqrt();
        eprintln!("gravity boundary: first-order {first_order}, exact {be}, identified {bi}");
        // The multipliers at the crossing are real, −1: period doubling.
        let m = exact_monodromy(&with_gravity(be), 400, 1e-11, 4).unwrap();
        let mu = sorted_multipliers(&m.monodromy)[0];
        assert!(mu.re < -0.99 && mu.im.abs() < 1e-6, "{mu}");
        // The issue asks for 1 %; noise-free identification carries only the
        // ~1e-9 RK4 error of its records (observed 1e-7 relative).
        assert!((bi - be).abs() < 1e-5 * be, "identified {bi} vs exact {be}");
        // Averaging neglects O(ε²) shifts: within 10 % of the first-order estimate.
        assert!(
            (be - first_order).abs() < 0.1 * first_order,
            "{be} vs {first_order}"
        );
    }
}
