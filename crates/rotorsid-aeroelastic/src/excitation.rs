//! Excitation design: which free decays an operating point is identified
//! from. The reference study's single record (every hinge moved by a
//! fraction of its steady deflection, signs alternating) excites the heavily
//! damped 1st flap mode barely above the non-linear lag and torsion content
//! at the reference's amplitudes (docs/theory.md, "Excitation design"); the
//! default instead releases the blade once along each of the first exact
//! modes (initial state `x_s + s Re φ_k`, `φ_k` the exact eigenvector over
//! `[q, q̇, w]`), with the reference perturbation's spring energy, each record
//! as long as its mode needs to decay, all fitted together by one
//! multi-record least squares.

use rotorsid_ident::{C64, ModalAnalysis, ModalParams, modal_analysis};

use crate::Error;
use crate::experiment::{DecayParams, DecayRun, free_decay_from, perturbed_state};
use crate::linear::{Linearization, isolated, stiffnesses};
use crate::steady::SteadyState;
use crate::system::AeroelasticModel;

/// Which free decays an operating point is identified from.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum Excitation {
    /// The reference study's single record: the
    /// [`crate::experiment::Perturbation`] of the decay parameters, released
    /// at rest, `duration` long (`--excitation reference`).
    Reference,
    /// One record per exact mode, released along the mode
    /// (`--excitation modes`, the default).
    ModeShapes(ModeShapeParams),
}

impl Excitation {
    /// The default design: the first five oscillatory exact modes,
    /// [`ModeShapeParams::standard`].
    pub fn standard() -> Self {
        Self::ModeShapes(ModeShapeParams::standard())
    }

    /// A short name for tables and metadata (`reference`, `modes`).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Reference => "reference",
            Self::ModeShapes(_) => "modes",
        }
    }
}

/// Knobs of the mode-shape excitation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ModeShapeParams {
    /// Number of oscillatory exact modes released (in frequency order).
    pub n_modes: usize,
    /// Envelope decay of each record: a record lasts `decay_e_folds / σ_k`
    /// (σ_k = ζ_k ω_k the mode's decay rate [1/s]) [-].
    pub decay_e_folds: f64,
    /// Shortest record [s].
    pub min_duration: f64,
    /// Longest record [s] (and at most the decay parameters' `duration`).
    pub max_duration: f64,
}

impl ModeShapeParams {
    /// Five modes, 4.6 e-folds (to 1 % of the initial amplitude), each record
    /// between 2 and 12 s (at most 60 s in all; 40 s is the single
    /// reference record).
    pub fn standard() -> Self {
        Self {
            n_modes: 5,
            decay_e_folds: 4.6,
            min_duration: 2.0,
            max_duration: 12.0,
        }
    }
}

/// One designed record: its name, initial state and duration.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedRecord {
    /// `reference` or the exact mode's label (`1st flap`, ...).
    pub name: String,
    /// Initial state (the model's layout `[q, q̇, w]`).
    pub x_initial: Vec<f64>,
    /// Simulated time [s].
    pub duration: f64,
}

/// The exact modes with their eigenvectors over the whole state `[q, q̇, w]`
/// (the [`Linearization`]'s modes carry the hinge angles only), in frequency
/// order, shapes scaled so that the largest hinge angle is 1.
pub fn full_state_modes(
    model: &AeroelasticModel,
    exact: &Linearization,
) -> Result<ModalAnalysis, Error> {
    let ns = exact.n_state;
    let a = faer::Mat::<f64>::from_fn(ns, ns, |i, j| exact.a[i * ns + j]);
    let n = model.n_dof();
    let mut p = ModalParams::named((0..ns).map(|i| format!("x{i}")).collect());
    p.displacements = Some((0..n).collect());
    isolated(|| modal_analysis(a.as_ref(), &p)).map_err(|source| Error::ExactModes {
        wind_speed: model.op.wind_speed,
        source,
    })
}

/// Spring energy `Σ k_i Δq_i²` of a hinge-angle change [N m] (times 2).
fn spring_energy(k: &[f64], dq: impl Iterator<Item = f64>) -> f64 {
    k.iter().zip(dq).map(|(k, d)| k * d * d).sum()
}

/// The records of `excitation` at the operating point of `model`: their
/// initial states and durations. The mode records have the spring energy
/// of the reference perturbation times `decay.amplitude_scale`.
pub fn plan_records(
    model: &AeroelasticModel,
    steady: &SteadyState,
    exact: &Linearization,
    excitation: &Excitation,
    decay: &DecayParams,
) -> Result<Vec<PlannedRecord>, Error> {
    let x_ref = perturbed_state(model, steady, &decay.perturbation, decay.amplitude_scale);
    let p = match excitation {
        Excitation::Reference => {
            return Ok(vec![PlannedRecord {
                name: "reference".into(),
                x_initial: x_ref,
                duration: decay.duration,
            }]);
        }
        Excitation::ModeShapes(p) => p,
    };
    let n = model.n_dof();
    let k = stiffnesses(&model.structure);
    let e_ref = spring_energy(&k, (0..n).map(|i| x_ref[i] - steady.x[i]));
    let full = full_state_modes(model, exact)?;
    let mut out = Vec::new();
    for m in full.modes.iter().take(p.n_modes) {
        let label = exact
            .modes
            .iter()
            .filter(|e| e.eigenvalue.1 != 0.0)
            .min_by(|a, b| {
                let d = |e: &&crate::linear::ExactMode| {
                    (C64::new(e.eigenvalue.0, e.eigenvalue.1) - m.eigenvalue).norm()
                };
                d(a).total_cmp(&d(b))
            })
            .map(|e| e.label.clone())
            .unwrap_or_default();
        let e_mode = spring_energy(&k, m.shape[..n].iter().map(|z| z.re));
        if !(e_mode > 0.0 && e_ref.is_finite()) {
            return Err(Error::Operating(format!(
                "mode `{label}` has no hinge-angle part to release the blade along"
            )));
        }
        let s = (e_ref / e_mode).sqrt();
        let mut x = steady.x.clone();
        for (xi, z) in x.iter_mut().zip(&m.shape) {
            *xi += s * z.re;
        }
        // `decay.duration` caps every record (a short study stays short)
        let longest = p.max_duration.min(decay.duration);
        let shortest = p.min_duration.min(longest);
        let sigma = -m.eigenvalue.re;
        let duration = if sigma > 0.0 {
            (p.decay_e_folds / sigma).clamp(shortest, longest)
        } else {
            longest
        };
        // a whole number of samples
        let duration = (duration * decay.sample_rate).round() / decay.sample_rate;
        out.push(PlannedRecord {
            name: label,
            x_initial: x,
            duration,
        });
    }
    Ok(out)
}

/// Simulate the planned records (each with `decay`'s step and sampling and
/// its own duration).
pub fn run_records(
    model: &AeroelasticModel,
    steady: &SteadyState,
    plan: &[PlannedRecord],
    decay: &DecayParams,
    mut progress: impl FnMut(usize, usize),
) -> Result<Vec<DecayRun>, Error> {
    let total: usize = plan
        .iter()
        .map(|r| (r.duration * decay.sample_rate).round() as usize + 1)
        .sum();
    let mut done = 0;
    plan.iter()
        .map(|r| {
            let p = DecayParams {
                duration: r.duration,
                ..decay.clone()
            };
            let run = free_decay_from(model, steady, r.x_initial.clone(), &p, |d, _| {
                progress(done + d, total)
            })?;
            done += run.record.n_samples();
            Ok(run)
        })
        .collect()
}
