//! Exact linearization of the coupled system at a steady state (the
//! Jacobian of the full state derivative, the inflow state included when it
//! is on) and its modes, labelled by the participation of the hinge groups.

use rotorsid_aero::Wake;
use rotorsid_integrate::System;
use rotorsid_multibody::{EquilibriumParams, Hub, linearize_at_equilibrium, modes as mb_modes};

use crate::Error;
use crate::steady::SteadyState;
use crate::system::{AeroelasticModel, AeroelasticSystem, StructureParams, structure_model};
use rotorsid_blade::StructuralTable;

/// Below this share of the eigenvector's |φ|² in the hinge angles (over the
/// angles, the inflow and the unsteady lag states) an oscillatory mode of a
/// model with unsteady sections is labelled "aerodynamic". Measured on the
/// NM80 at 7, 13, 19 m/s over every wake and induction: the blade's modes
/// have shares ≥ 0.059, the near-critically damped pairs of the lag and
/// inflow states (ζ ≥ 0.96) ≤ 0.0059; 0.02 lies a factor 3 from both.
pub const AERO_SHARE: f64 = 0.02;

/// One mode of the linearized system.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ExactMode {
    /// "1st flap", "1st lag", "2nd flap", "1st torsion", ..., or "inflow" /
    /// "aperiodic" for a real eigenvalue.
    pub label: String,
    /// Eigenvalue (re, im ≥ 0) [1/s].
    pub eigenvalue: (f64, f64),
    /// Undamped natural frequency |λ|/2π [Hz].
    pub frequency_hz: f64,
    /// Damping ratio −re λ/|λ| [-].
    pub damping_ratio: f64,
    /// Mode shape over the hinge angles (largest entry 1 + 0i).
    pub shape: Vec<(f64, f64)>,
    /// Share of Σ|φ|² in the lag, flap and torsion hinges [-].
    pub participation: [f64; 3],
}

/// A linearization.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// State dimension.
    pub n_state: usize,
    /// A = ∂f/∂x, row-major.
    pub a: Vec<f64>,
    /// Modes sorted by frequency.
    pub modes: Vec<ExactMode>,
}

/// Run `f` (a faer eigen-solve) on a scoped thread of its own.
///
/// Measured here: after a faer eigen-decomposition, the SSE-compiled RK4
/// loop of the same thread ran about 6× slower (2.4 s → 15 s for the 40 s
/// NM80 decay), which is the signature of a dirty AVX upper-register state
/// left by the SIMD kernels (no `vzeroupper`). A fresh thread starts clean,
/// and the calling thread's state is never touched.
pub fn isolated<T: Send>(f: impl FnOnce() -> T + Send) -> T {
    std::thread::scope(|s| s.spawn(f).join().expect("eigen-solve thread panicked"))
}

fn ordinal(k: usize) -> String {
    let suffix = match (k % 10, k % 100) {
        (1, 11) | (2, 12) | (3, 13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{k}{suffix}")
}

/// Label modes by hinge-group participation, counting within each group in
/// order of frequency. `groups` = (lag, flap, torsion) DOF indices;
/// `stiffness` [N m/rad] per DOF weighs each hinge's |φ|², so the shares are
/// those of the mode's spring energy (a torsion hinge's radian is not a lag
/// hinge's radian).
pub fn label_modes(
    modes: &[rotorsid_multibody::Mode],
    groups: [&[usize]; 3],
    stiffness: &[f64],
    real_label: &str,
) -> Vec<ExactMode> {
    let names = ["lag", "flap", "torsion"];
    let mut count = [0usize; 3];
    modes
        .iter()
        .map(|m| {
            let mut share = [0.0; 3];
            for (g, idx) in groups.iter().enumerate() {
                share[g] = idx
                    .iter()
                    .map(|&i| stiffness[i] * (m.shape[i].0.powi(2) + m.shape[i].1.powi(2)))
                    .sum();
            }
            let tot: f64 = share.iter().sum();
            if tot > 0.0 {
                share.iter_mut().for_each(|s| *s /= tot);
            }
            let label = if m.eigenvalue.1 == 0.0 {
                real_label.to_string()
            } else {
                let g = (0..3)
                    .max_by(|&a, &b| share[a].total_cmp(&share[b]))
                    .unwrap_or(0);
                count[g] += 1;
                format!("{} {}", ordinal(count[g]), names[g])
            };
            ExactMode {
                label,
                eigenvalue: m.eigenvalue,
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping_ratio,
                shape: m.shape.clone(),
                participation: share,
            }
        })
        .collect()
}

/// Hinge spring stiffness per DOF [N m/rad].
pub fn stiffnesses(model: &rotorsid_multibody::Model) -> Vec<f64> {
    model.bodies().iter().map(|b| b.joint.stiffness).collect()
}

/// The Jacobian of the coupled derivative at the steady state (central
/// differences with Richardson extrapolation from h and h/2: truncation
/// O(h⁴)); angles h = 1e-5 rad, rates h = 1e-5 rad/s (the derivative is
/// quadratic in them: exact), inflow h = 1e-5. Then its modes.
pub fn linearize(model: &AeroelasticModel, steady: &SteadyState) -> Result<Linearization, Error> {
    let n = model.n_dof();
    let ns = model.state_dim();
    let mut sys = AeroelasticSystem::from_steady(model, steady);
    let x0 = &steady.x;
    assert_eq!(
        x0.len(),
        ns,
        "linearize: steady state made for another wake"
    );
    let mut a = vec![0.0; ns * ns];
    let mut xp = x0.clone();
    let mut fp = vec![0.0; ns];
    let mut fm = vec![0.0; ns];
    let mut d1 = vec![0.0; ns];
    for j in 0..ns {
        let h = 1e-5;
        for (pass, hh) in [h, 0.5 * h].into_iter().enumerate() {
            xp[j] = x0[j] + hh;
            if model.coupling.wake == Wake::QuasiSteady {
                sys.induction.copy_from_slice(&steady.induction);
            }
            sys.derivative(0.0, &xp, &mut fp);
            xp[j] = x0[j] - hh;
            if model.coupling.wake == Wake::QuasiSteady {
                sys.induction.copy_from_slice(&steady.induction);
            }
            sys.derivative(0.0, &xp, &mut fm);
            xp[j] = x0[j];
            let two_h = (x0[j] + hh) - (x0[j] - hh);
            for i in 0..ns {
                let d = (fp[i] - fm[i]) / two_h;
                if pass == 0 {
                    d1[i] = d;
                } else {
                    a[i * ns + j] = (4.0 * d - d1[i]) / 3.0;
                }
            }
        }
    }
    let (raw, full) = isolated(|| {
        let raw = mb_modes(&a, ns, n)?;
        // with unsteady sections, the whole eigenvectors too (same matrix,
        // same order): which modes live in the aerodynamic states
        let full = if model.n_unsteady_state() > 0 {
            Some(mb_modes(&a, ns, ns)?)
        } else {
            None
        };
        Ok::<_, rotorsid_multibody::EigenError>((raw, full))
    })?;
    let real = if matches!(model.coupling.wake, Wake::DynamicInflow(_)) {
        "inflow"
    } else {
        "aperiodic"
    };
    let l = &model.layout;
    let k = stiffnesses(&model.structure);
    let modes = match full {
        None => label_modes(&raw, [&l.lag, &l.flap, &l.torsion], &k, real),
        Some(full) => {
            // an oscillatory mode whose hinge angles carry less than
            // AERO_SHARE of |φ|² over [q, w, u] (rates left out: they are
            // λ q) is an aerodynamic mode, labelled apart from the blade's
            let structural: Vec<bool> = full
                .iter()
                .map(|m| {
                    let sq = |r: std::ops::Range<usize>| -> f64 {
                        m.shape[r].iter().map(|z| z.0 * z.0 + z.1 * z.1).sum()
                    };
                    let share = sq(0..n) / (sq(0..n) + sq(2 * n..ns));
                    m.eigenvalue.1 == 0.0 || share >= AERO_SHARE
                })
                .collect();
            let kept: Vec<rotorsid_multibody::Mode> = raw
                .iter()
                .zip(&structural)
                .filter(|(_, s)| **s)
                .map(|(m, _)| m.clone())
                .collect();
            let mut labelled =
                label_modes(&kept, [&l.lag, &l.flap, &l.torsion], &k, real).into_iter();
            let aero = label_modes(&raw, [&l.lag, &l.flap, &l.torsion], &k, "aerodynamic");
            raw.iter()
                .zip(&structural)
                .zip(aero)
                .map(|((_, &s), mut a)| {
                    if s {
                        labelled.next().expect("one label per kept mode")
                    } else {
                        a.label = "aerodynamic".into();
                        a
                    }
                })
                .collect()
        }
    };
    Ok(Linearization {
        n_state: ns,
        a,
        modes,
    })
}

/// Modes of the structure alone (aerodynamics off) at rotor speed `rotor_speed`
/// [rad/s], pitch `pitch` [rad] (towards feather) and cone `cone` [rad]:
/// static equilibrium under the centrifugal loads, then the multibody
/// linearization ([q, q̇] form) and its modes.
pub fn structural_modes(
    table: &StructuralTable,
    root_radius: f64,
    n_elements: usize,
    rotor_speed: f64,
    pitch: f64,
    cone: f64,
) -> Result<Vec<ExactMode>, Error> {
    let mut hub = Hub::spinning(rotor_speed);
    hub.pitch = -pitch;
    hub.cone = cone;
    let params = StructureParams {
        n_elements,
        ..StructureParams::REFERENCE
    };
    let (model, layout) = structure_model(table, root_radius, &params, hub, &[])?;
    let n = model.n_dof();
    let mut data = rotorsid_multibody::Data::new(&model);
    // Newton to 1e-6 N m from the straight blade; 1e-5 rad Jacobian steps
    let equilibrium = EquilibriumParams {
        tolerance: 1e-6,
        max_iterations: 50,
        fd_step: 1e-7,
    };
    let q0 = vec![0.0; n];
    let (_, a) = linearize_at_equilibrium(&model, &mut data, 0.0, &q0, &equilibrium, 1e-5)?;
    let raw = isolated(|| mb_modes(&a, 2 * n, n))?;
    Ok(label_modes(
        &raw,
        [&layout.lag, &layout.flap, &layout.torsion],
        &stiffnesses(&model),
        "aperiodic",
    ))
}
