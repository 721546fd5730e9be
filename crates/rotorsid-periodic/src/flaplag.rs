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
//! State: the kernel's `x = [β, ζ, β′, ζ′]` ([rad, rad, rad/rad, rad/rad]);
//! the independent variable is the azimuth ψ [rad], the period 2π.
//!
//! What is here: the parameter set ([`FlapLagParams::typical`]), the
//! coefficients ([`coefficients`]), the equations and their analytic Jacobian
//! (`FlapLagParams` is a [`PeriodicRotor`] in ψ), and the reference study's
//! second-order finite-difference scheme ([`fd_integrate`]). The periodic
//! steady state, the exact monodromy, the perturbation records and their
//! identification are the kernel's (`crate::kernel`), as for the rigid rotor.

use crate::Error;
use crate::kernel::{PeriodicRotor, TimeAxis};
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
                    model: "flap-lag",
                    name,
                    value: v,
                    reason: "must be finite".into(),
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
                    model: "flap-lag",
                    name,
                    value: v,
                    reason: "must be > 0".into(),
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

/// The reference equations as a [`PeriodicRotor`]: time ψ [rad] (Ω = 1,
/// period 2π), state `[β, ζ, β′, ζ′]`, no scratch, an analytic Jacobian.
impl PeriodicRotor for FlapLagParams {
    type Data = ();
    const TIME: TimeAxis = TimeAxis {
        symbol: "ψ",
        unit: "rad",
    };
    /// Polynomial coefficients of order one in ψ units: a revolution's round-off is ~1e-15.
    const SHOOTING_TOLERANCE: f64 = 1e-13;
    fn data(&self) {}
    fn period(&self) -> f64 {
        TAU
    }
    fn rate_scale(&self) -> f64 {
        1.0
    }
    fn validate(&self) -> Result<(), Error> {
        FlapLagParams::validate(self)
    }
    fn derivative(&self, _: &mut (), psi: f64, x: &[f64], dxdt: &mut [f64]) {
        let k = coefficients(self, psi);
        let (beta, zeta, db, dz) = (x[0], x[1], x[2], x[3]);
        dxdt[0] = db;
        dxdt[1] = dz;
        dxdt[2] = k.f2 - k.c1 * db - k.c2 * beta;
        dxdt[3] = k.f1 - k.c_zeta * dz - k.c0 * zeta
            + (k.x_beta_rate0 + k.x_beta_rate_slope * beta) * db
            - k.x_beta * beta;
    }
    fn jacobian(&self, _: &mut (), psi: f64, x: &[f64], j: &mut [f64; 16]) {
        let k = coefficients(self, psi);
        let (beta, db) = (x[0], x[2]);
        #[rustfmt::skip]
        let jac = [
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            -k.c2, 0.0, -k.c1, 0.0,
            k.x_beta_rate_slope * db - k.x_beta, -k.c0, k.x_beta_rate0 + k.x_beta_rate_slope * beta, -k.c_zeta,
        ];
        *j = jac;
    }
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
    let mut d = [0.0; 4];
    p.derivative(&mut (), psi0, &x0, &mut d);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::*;
    use rotorsid_floquet::FloquetParams;
    use rotorsid_floquet::faer::Mat;
    use rotorsid_integrate::jacobian_central;

    fn fl_params() -> FloquetParams {
        FLOQUET_PARAMS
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

    #[test]
    fn the_analytic_jacobian_matches_central_differences() {
        let p = FlapLagParams::typical();
        let mut sys = PeriodicSystem::new(&p);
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
        let shot = shooting(&p, [0.0; 4], n, FlapLagParams::SHOOTING_TOLERANCE, 20).unwrap();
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
        let id = identify_rotor(&p, &DELTAS, &experiment(), &fl_params()).unwrap();
        assert!(id.steady.residual <= 1e-13);
        let mu_exact = exact.multipliers().unwrap();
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
        let id = identify_rotor(&p, &DELTAS, &experiment(), &fl_params()).unwrap();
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
            m.multipliers().unwrap()[0].norm() - 1.0
        };
        let identified_rho = |th: f64| {
            let id = identify_rotor(&with_pitch(th), &DELTAS, &ex, &fl_params()).unwrap();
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
            m.multipliers().unwrap()[0].norm() - 1.0
        };
        let identified_rho = |b: f64| {
            let id = identify_rotor(&with_gravity(b), &DELTAS, &ex, &fl_params()).unwrap();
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
        let mu = m.multipliers().unwrap()[0];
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
