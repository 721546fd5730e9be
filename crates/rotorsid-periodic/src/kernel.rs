//! The one periodic-rotor kernel: a model supplies its equations ([`PeriodicRotor`]); RK4 over a revolution, the period map with its variational equations, settling, shooting, the exact monodromy, the perturbation records and their periodic identification are written once, here.
//!
//! # State order
//! Every rotor of this crate has the flat state `x = [β, ζ, β̇, ζ̇]`: flap
//! angle β [rad], lag angle ζ [rad], then their rates with respect to the
//! model's independent variable ([`PeriodicRotor::TIME`]): per radian of
//! azimuth for the reference equations (time ψ = Ωt), per second for the
//! rigid rotor (time t). Flap first because the reference study writes its
//! equations, figures and records flap first and its flap equation does not
//! see the lag; the rigid rotor's multibody model, whose lag hinge is the
//! parent body, keeps its own `[ζ, β]` order inside its derivative.
//! [`PeriodicRotor::rate_scale`] (Ω in the rotor's time unit per radian of
//! azimuth) makes the rates per radian wherever states are compared or
//! perturbed: residuals and changes are the scaled max-norm
//! `max(|Δβ|, |Δζ|, |Δβ̇|/s, |Δζ̇|/s)`.

use rotorsid_floquet::faer::linalg::solvers::Solve;
use rotorsid_floquet::faer::{Mat, c64};
use rotorsid_floquet::{FloquetAnalysis, FloquetParams, floquet_analysis};
use rotorsid_ident::{
    LsqParams, PeriodicModel, PeriodicParams, PeriodicSeries, identify_periodic, reconstruction_vaf,
};
use rotorsid_integrate::{Rk4Work, System, rk4_step};

use crate::Error;

/// The state names, in the one state order `[β, ζ, β̇, ζ̇]` (records, VAF, JSON).
pub const STATE_NAMES: [&str; 4] = ["beta", "zeta", "beta_rate", "zeta_rate"];

/// The Floquet knobs of the rotor analyses: harmonics −2..=2 listed in each
/// mode's participation, |1 − ρ| ≤ 1e-6 marginal, no periodic shapes kept.
pub const FLOQUET_PARAMS: FloquetParams = FloquetParams {
    n_harmonics: 2,
    marginal_tolerance: 1e-6,
    keep_periodic_shapes: false,
};

/// The independent variable of a rotor's equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TimeAxis {
    /// Its symbol (`ψ`, `t`).
    pub symbol: &'static str,
    /// Its unit (`rad`, `s`).
    pub unit: &'static str,
}

/// A rigid rotor with periodic equations in the state `[β, ζ, β̇, ζ̇]`: all a
/// model supplies to the kernel. Model/Data style: the rotor is immutable,
/// `Data` holds the scratch of one evaluation ([`PeriodicRotor::data`]
/// allocates it once; the evaluations do not allocate).
pub trait PeriodicRotor {
    /// Scratch of one evaluation of the equations.
    type Data;
    /// The independent variable of the equations.
    const TIME: TimeAxis;
    /// Newton tolerance of the shooting in [`exact_monodromy`] and
    /// [`identify_rotor`] (scaled residual): a little above the round-off of
    /// one revolution of this model's equations.
    const SHOOTING_TOLERANCE: f64;
    /// Allocate the scratch.
    fn data(&self) -> Self::Data;
    /// The period of the coefficients (one revolution) in [`PeriodicRotor::TIME`] units.
    fn period(&self) -> f64;
    /// Ω in [`PeriodicRotor::TIME`] units: rate × 1/`rate_scale` is per radian of azimuth.
    fn rate_scale(&self) -> f64;
    /// Check the description before a steady state is sought.
    fn validate(&self) -> Result<(), Error>;
    /// `dxdt = f(t, x)` (both of length 4).
    fn derivative(&self, data: &mut Self::Data, t: f64, x: &[f64], dxdt: &mut [f64]);
    /// The Jacobian `∂f/∂x` at `(t, x)`, row-major 4 × 4.
    fn jacobian(&self, data: &mut Self::Data, t: f64, x: &[f64], j: &mut [f64; 16]);
}

/// A [`PeriodicRotor`] with its scratch: a `rotorsid_integrate::System` in the rotor's time.
#[derive(Debug, Clone)]
pub struct PeriodicSystem<'r, R: PeriodicRotor> {
    rotor: &'r R,
    /// The scratch (for a rigid rotor: the kinematics and section states of the last evaluation).
    pub data: R::Data,
}

impl<'r, R: PeriodicRotor> PeriodicSystem<'r, R> {
    /// The system of `rotor`, its scratch allocated.
    pub fn new(rotor: &'r R) -> Self {
        Self {
            rotor,
            data: rotor.data(),
        }
    }

    /// The rotor.
    pub fn rotor(&self) -> &'r R {
        self.rotor
    }
}

impl<R: PeriodicRotor> System for PeriodicSystem<'_, R> {
    fn dim(&self) -> usize {
        4
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.rotor.derivative(&mut self.data, t, x, dxdt);
    }
}

/// The Jacobian `∂f/∂x` (row-major 4 × 4) of `rotor` at `(t, x)`.
pub fn jacobian<R: PeriodicRotor>(rotor: &R, t: f64, x: &[f64; 4]) -> [f64; 16] {
    let mut data = rotor.data();
    let mut j = [0.0; 16];
    rotor.jacobian(&mut data, t, x, &mut j);
    j
}

/// The state together with its variational equations `Ψ̇ = J(t, x) Ψ`:
/// 4 + 16 states (`Ψ` column-major). RK4 on this system gives the exact
/// Jacobian of the RK4 map, which is what Newton's method on the period map needs.
struct Variational<'r, R: PeriodicRotor> {
    sys: PeriodicSystem<'r, R>,
    j: [f64; 16],
}

impl<R: PeriodicRotor> System for Variational<'_, R> {
    fn dim(&self) -> usize {
        20
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.sys.derivative(t, &x[..4], &mut dxdt[..4]);
        let rotor = self.sys.rotor;
        rotor.jacobian(&mut self.sys.data, t, &x[..4], &mut self.j);
        for col in 0..4 {
            for row in 0..4 {
                let mut acc = 0.0;
                for m in 0..4 {
                    acc += self.j[row * 4 + m] * x[4 + col * 4 + m];
                }
                dxdt[4 + col * 4 + row] = acc;
            }
        }
    }
}

fn blow_up<R: PeriodicRotor>(at: f64) -> Error {
    Error::BlowUp {
        variable: R::TIME.symbol,
        unit: R::TIME.unit,
        at,
    }
}

/// Integrate one revolution `[t0, t0 + T]` with `n_steps` RK4 steps, in place.
pub fn rk4_revolution<R: PeriodicRotor>(
    rotor: &R,
    x: &mut [f64; 4],
    t0: f64,
    n_steps: usize,
) -> Result<(), Error> {
    let mut sys = PeriodicSystem::new(rotor);
    let mut work = Rk4Work::new(4);
    let h = rotor.period() / n_steps as f64;
    for i in 0..n_steps {
        rk4_step(&mut sys, &mut work, t0 + i as f64 * h, h, x);
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err(blow_up::<R>(t0 + rotor.period()));
    }
    Ok(())
}

/// The period map from `x0` at t = 0 and its Jacobian (the monodromy of the
/// RK4 map of the variational equations), `n_steps` RK4 steps per revolution.
pub fn period_map_with_jacobian<R: PeriodicRotor>(
    rotor: &R,
    x0: &[f64; 4],
    n_steps: usize,
) -> Result<([f64; 4], Mat<f64>), Error> {
    let mut sys = Variational {
        sys: PeriodicSystem::new(rotor),
        j: [0.0; 16],
    };
    let mut work = Rk4Work::new(20);
    let mut z = [0.0; 20];
    z[..4].copy_from_slice(x0);
    for i in 0..4 {
        z[4 + i * 4 + i] = 1.0;
    }
    let h = rotor.period() / n_steps as f64;
    for i in 0..n_steps {
        rk4_step(&mut sys, &mut work, i as f64 * h, h, &mut z);
    }
    if z.iter().any(|v| !v.is_finite()) {
        return Err(blow_up::<R>(rotor.period()));
    }
    let phi = Mat::from_fn(4, 4, |i, j| z[4 + j * 4 + i]);
    Ok(([z[0], z[1], z[2], z[3]], phi))
}

/// A periodic steady state and how it was found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PeriodicState {
    /// The state at t = 0 (mod T), `[β, ζ, β̇, ζ̇]`.
    pub x0: [f64; 4],
    /// Scaled max |P(x0) − x0| of the one-revolution map (angles [rad], rates / Ω [rad/rad]).
    pub residual: f64,
    /// Revolutions integrated ([`settle_periodic`]) or Newton iterations ([`shooting`]).
    pub iterations: usize,
}

/// Scaled max-norm of a state difference: angles [rad], rates / `scale` [rad/rad].
fn scaled_norm(d: &[f64], scale: f64) -> f64 {
    d[0].abs()
        .max(d[1].abs())
        .max(d[2].abs() / scale)
        .max(d[3].abs() / scale)
}

/// From zero initial conditions, integrate revolution by revolution until the
/// scaled one-revolution change is at most `tolerance`.
pub fn settle_periodic<R: PeriodicRotor>(
    rotor: &R,
    steps_per_revolution: usize,
    tolerance: f64,
    max_revolutions: usize,
) -> Result<PeriodicState, Error> {
    rotor.validate()?;
    let mut x = [0.0; 4];
    let mut change = f64::INFINITY;
    for rev in 1..=max_revolutions {
        let prev = x;
        rk4_revolution(rotor, &mut x, 0.0, steps_per_revolution)?;
        let d = [
            x[0] - prev[0],
            x[1] - prev[1],
            x[2] - prev[2],
            x[3] - prev[3],
        ];
        change = scaled_norm(&d, rotor.rate_scale());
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
/// with the Jacobian `Φ − I` from the variational equations, from `start`.
pub fn shooting<R: PeriodicRotor>(
    rotor: &R,
    start: [f64; 4],
    steps_per_revolution: usize,
    tolerance: f64,
    max_iterations: usize,
) -> Result<PeriodicState, Error> {
    shooting_with_monodromy(
        rotor,
        start,
        steps_per_revolution,
        tolerance,
        max_iterations,
    )
    .map(|(s, _)| s)
}

/// [`shooting`], also returning the monodromy of the RK4 map at the solution.
fn shooting_with_monodromy<R: PeriodicRotor>(
    rotor: &R,
    start: [f64; 4],
    steps_per_revolution: usize,
    tolerance: f64,
    max_iterations: usize,
) -> Result<(PeriodicState, Mat<f64>), Error> {
    rotor.validate()?;
    let scale = rotor.rate_scale();
    let mut x = start;
    let mut residual = f64::INFINITY;
    for it in 0..=max_iterations {
        let (px, phi) = period_map_with_jacobian(rotor, &x, steps_per_revolution)?;
        let r = [px[0] - x[0], px[1] - x[1], px[2] - x[2], px[3] - x[3]];
        residual = scaled_norm(&r, scale);
        if residual <= tolerance {
            let state = PeriodicState {
                x0: x,
                residual,
                iterations: it,
            };
            return Ok((state, phi));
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
    Err(Error::ShootingFailed {
        iterations: max_iterations,
        residual,
    })
}

/// The exact monodromy of the variational equations about the periodic
/// steady state, converged by step halving.
#[derive(Debug, Clone)]
pub struct ExactMonodromy {
    /// The periodic state at t = 0 (shooting at the final step).
    pub periodic: PeriodicState,
    /// The monodromy (4 × 4, state `[β, ζ, β̇, ζ̇]`).
    pub monodromy: Mat<f64>,
    /// RK4 steps per revolution of the accepted result.
    pub steps_per_revolution: usize,
    /// max |Φ_h − Φ_2h| / 15 / max(1, max|Φ|) (Richardson estimate for RK4).
    pub error_estimate: f64,
}

impl ExactMonodromy {
    /// Its eigenvalues (Floquet multipliers), largest magnitude first (ties: by imaginary part).
    pub fn multipliers(&self) -> Result<Vec<c64>, Error> {
        let mut mu = self.monodromy.eigenvalues().map_err(|e| {
            Error::Floquet(rotorsid_floquet::Error::InvalidParams(format!(
                "eigenvalues of the exact monodromy: {e:?}"
            )))
        })?;
        mu.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(a.im.total_cmp(&b.im)));
        Ok(mu)
    }
}

/// Exact monodromy: shooting (tolerance [`PeriodicRotor::SHOOTING_TOLERANCE`],
/// from rest) + variational equations with RK4, halving the step from
/// `steps_per_revolution` until the error estimate is at most `tolerance`.
pub fn exact_monodromy<R: PeriodicRotor>(
    rotor: &R,
    steps_per_revolution: usize,
    tolerance: f64,
    max_halvings: usize,
) -> Result<ExactMonodromy, Error> {
    let mut n = steps_per_revolution;
    let (mut periodic, mut phi) =
        shooting_with_monodromy(rotor, [0.0; 4], n, R::SHOOTING_TOLERANCE, 20)?;
    let mut error_estimate = f64::INFINITY;
    for _ in 0..max_halvings {
        n *= 2;
        let (p, fine) = shooting_with_monodromy(rotor, periodic.x0, n, R::SHOOTING_TOLERANCE, 20)?;
        periodic = p;
        let mut change = 0.0f64;
        let mut scale = 1.0f64;
        for i in 0..4 {
            for j in 0..4 {
                change = change.max((fine[(i, j)] - phi[(i, j)]).abs());
                scale = scale.max(fine[(i, j)].abs());
            }
        }
        error_estimate = change / 15.0 / scale;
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
/// `delta` (added to `[β, ζ, β̇, ζ̇]`) at t = T·settle_revolutions,
/// integrated for `revolutions`, minus the steady periodic response at the
/// same azimuths. Sample-major `[β, ζ, β̇, ζ̇]`, N·revolutions + 1 samples,
/// the first at azimuth step 0.
pub fn perturbation_record<R: PeriodicRotor>(
    rotor: &R,
    steady: &PeriodicState,
    delta: [f64; 4],
    ex: &ExperimentParams,
) -> Result<Vec<f64>, Error> {
    let n_per = ex.samples_per_revolution;
    let period = rotor.period();
    let h = period / (n_per * ex.steps_per_sample) as f64;
    let mut sys = PeriodicSystem::new(rotor);
    let mut work = Rk4Work::new(4);
    // The steady response over one revolution at the sample azimuths.
    let mut steady_samples = Vec::with_capacity(4 * n_per);
    let mut x = steady.x0;
    for k in 0..n_per {
        steady_samples.extend_from_slice(&x);
        for s in 0..ex.steps_per_sample {
            let t = (k * ex.steps_per_sample + s) as f64 * h;
            rk4_step(&mut sys, &mut work, t, h, &mut x);
        }
    }
    let t_start = period * ex.settle_revolutions as f64;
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
            rk4_step(&mut sys, &mut work, t_start + step * h, h, &mut x);
        }
        if x.iter().any(|v| !v.is_finite()) {
            let at = t_start + (sample + 1) as f64 * h * ex.steps_per_sample as f64;
            return Err(blow_up::<R>(at));
        }
    }
    Ok(out)
}

/// The four perturbations of the experiment: `size` rad on each angle and
/// `size`·Ω (per radian of azimuth, [`PeriodicRotor::rate_scale`]) on each rate.
pub fn unit_perturbations<R: PeriodicRotor>(rotor: &R, size: f64) -> [[f64; 4]; 4] {
    let w = rotor.rate_scale();
    [
        [size, 0.0, 0.0, 0.0],
        [0.0, size, 0.0, 0.0],
        [0.0, 0.0, size * w, 0.0],
        [0.0, 0.0, 0.0, size * w],
    ]
}

/// Identified periodic model, its Floquet analysis and the reconstruction VAF.
#[derive(Debug, Clone)]
pub struct PeriodicIdentification {
    /// The periodic steady state (shooting) the records are taken about.
    pub steady: PeriodicState,
    /// The identified `A_k`.
    pub model: PeriodicModel,
    /// Floquet analysis of the identified model (dt = T/N in the rotor's time unit).
    pub floquet: FloquetAnalysis,
    /// VAF [%] of `[β, ζ, β̇, ζ̇]` reconstructed from each record's initial state.
    pub vaf_percent: Vec<f64>,
}

/// Run the perturbation experiments `deltas` about the periodic steady state
/// (shooting with the records' step, tolerance
/// [`PeriodicRotor::SHOOTING_TOLERANCE`]), identify the periodic model and analyse it.
pub fn identify_rotor<R: PeriodicRotor>(
    rotor: &R,
    deltas: &[[f64; 4]],
    ex: &ExperimentParams,
    floquet_params: &FloquetParams,
) -> Result<PeriodicIdentification, Error> {
    let n_steps = ex.samples_per_revolution * ex.steps_per_sample;
    let steady = shooting(rotor, [0.0; 4], n_steps, R::SHOOTING_TOLERANCE, 20)?;
    let records: Vec<Vec<f64>> = deltas
        .iter()
        .map(|d| perturbation_record(rotor, &steady, *d, ex))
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
        rotor.period() / ex.samples_per_revolution as f64,
        floquet_params,
    )?;
    Ok(PeriodicIdentification {
        steady,
        model,
        floquet,
        vaf_percent,
    })
}
