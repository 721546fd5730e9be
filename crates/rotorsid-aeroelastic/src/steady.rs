//! Steady state of the coupled blade: static equilibrium in the rotating
//! frame under aerodynamic and centrifugal loads with consistent induction,
//! by Newton iteration on `z = [q, a, a′]`:
//!
//! R(z) = [M q̈(q, q̇ = 0; a, a′), a_qs(q, a, a′) − a, a′_qs(q, a, a′) − a′] = 0,
//!
//! where M q̈ at q̇ = 0 is the static generalized-force residual (centrifugal,
//! springs, aerodynamic loads) [N m], and a_qs, a′_qs are the quasi-steady
//! inductions the current loads imply (`rotorsid_aero::blade_loads`: the
//! rotor thrust of B identical blades for uniform induction, the annulus
//! balances for annular induction). The start is the rigid rotor's steady
//! BEM (`bem_solve`, same induction model, on the strip-centre sections).

use rotorsid_aero::unsteady::{self, SectionInput};
use rotorsid_aero::{InductionLayout, SolveParams, Wake, bem_solve};

use crate::Error;
use crate::system::{AeroelasticModel, AeroelasticSystem};

/// Knobs of the steady-state Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyParams {
    /// Converged when the generalized-force residual's max norm is below [N m].
    pub force_tolerance: f64,
    /// ... and the induction residuals' max norm below this [-].
    pub induction_tolerance: f64,
    /// Newton iterations allowed.
    pub max_iterations: usize,
}

impl SteadyParams {
    /// 1e-6 N m, 1e-10, 50 iterations.
    pub const TIGHT: SteadyParams = SteadyParams {
        force_tolerance: 1e-6,
        induction_tolerance: 1e-10,
        max_iterations: 50,
    };
}

/// A steady state of the coupled blade.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SteadyState {
    /// Hinge angles [rad].
    pub q: Vec<f64>,
    /// Axial induction per induction element [-].
    pub induction: Vec<f64>,
    /// Tangential induction per section [-].
    pub a_prime: Vec<f64>,
    /// The coupled state x = [q, q̇ = 0, w, u] for the model's wake and
    /// section aerodynamics (w: the dynamic-inflow steady state when that is
    /// on; u: the unsteady lag states at rest, xᵢ = Aᵢ α, when those are on).
    pub x: Vec<f64>,
    /// Max norm of the generalized-force residual [N m].
    pub force_residual: f64,
    /// Max norm of the induction residuals [-].
    pub induction_residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Thrust of one blade [N].
    pub blade_thrust: f64,
    /// Aerodynamic power of one blade [W].
    pub blade_power: f64,
    /// Rotor thrust B × blade [N].
    pub rotor_thrust: f64,
    /// Rotor aerodynamic power B × blade [W].
    pub rotor_power: f64,
}

/// The rigid rotor's steady induction on the strip-centre sections:
/// (induction per element, a′ per section).
pub fn rigid_induction(model: &AeroelasticModel) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let mut data = rotorsid_aero::Data::new(&model.aero);
    let params = SolveParams::tight(
        model.coupling.induction,
        model.coupling.tip_loss,
        model.coupling.hub_loss,
    )
    .with_drag_in_induction(model.coupling.drag_in_induction);
    let s = bem_solve(&model.aero, &mut data, &model.op, &params)?;
    let a_prime = data.sections.iter().map(|x| x.a_prime).collect();
    let a = match model.coupling.induction {
        InductionLayout::Uniform => vec![s.axial_induction],
        InductionLayout::Annular => data.sections.iter().map(|x| x.a).collect(),
    };
    Ok((a, a_prime))
}

/// Newton iteration for the steady state of `model` (see the module docs).
/// With aerodynamics off, the induction is zero and only q is solved.
pub fn steady_state(model: &AeroelasticModel, params: &SteadyParams) -> Result<SteadyState, Error> {
    let n = model.n_dof();
    let ne = model.n_induction();
    let ns = model.aero.n_sections();
    let aero = model.coupling.aerodynamics;
    let (a0, ap0) = if aero {
        rigid_induction(model)?
    } else {
        (vec![0.0; ne], vec![0.0; ns])
    };
    let mut sys = AeroelasticSystem::new(model, &a0, &ap0);
    let nz = if aero { n + ne + ns } else { n };
    let mut z: Vec<f64> = (0..n).map(|_| 0.0).chain(a0).chain(ap0).collect();
    z.truncate(nz);
    let mut qp = vec![0.0; 2 * n];
    let mut dqp = vec![0.0; 2 * n];
    let mut rf = vec![0.0; n];
    let mut ri = vec![0.0; ne];
    let mut rip = vec![0.0; ns];
    // scale of the force residual in the merit function: 1 mrad of the stiffest hinge
    let k_max = model
        .structure
        .bodies()
        .iter()
        .fold(0.0_f64, |m, b| m.max(b.joint.stiffness));
    let f_scale = (k_max * 1e-3).max(1e-300);
    let mut eval = |sys: &mut AeroelasticSystem<'_>, z: &[f64], r: &mut [f64]| -> (f64, f64) {
        if aero {
            sys.induction.copy_from_slice(&z[n..n + ne]);
            sys.a_prime.copy_from_slice(&z[n + ne..]);
        }
        sys.static_residual(&z[..n], &mut qp, &mut dqp, &mut rf, &mut ri, &mut rip);
        r[..n].copy_from_slice(&rf);
        if aero {
            r[n..n + ne].copy_from_slice(&ri);
            r[n + ne..].copy_from_slice(&rip);
        }
        let fr = rf.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let ir = if aero {
            ri.iter().chain(&rip).fold(0.0_f64, |m, v| m.max(v.abs()))
        } else {
            0.0
        };
        (fr, ir)
    };
    let merit = |(f, i): (f64, f64)| (f / f_scale).max(i);
    let mut r = vec![0.0; nz];
    let mut res = eval(&mut sys, &z, &mut r);
    let mut it = 0;
    let mut jac = vec![0.0; nz * nz];
    let mut rp = vec![0.0; nz];
    let mut rm = vec![0.0; nz];
    let mut trial = vec![0.0; nz];
    let fail = |it: usize, res: (f64, f64), why: &str| Error::SteadyNotConverged {
        wind_speed: model.op.wind_speed,
        iterations: it,
        force_residual: res.0,
        induction_residual: res.1,
        why: why.into(),
    };
    while !(res.0 <= params.force_tolerance && res.1 <= params.induction_tolerance) {
        if !(res.0.is_finite() && res.1.is_finite()) {
            return Err(fail(it, res, "the residual is not finite"));
        }
        if it == params.max_iterations {
            return Err(fail(it, res, "iteration limit reached"));
        }
        it += 1;
        let mut zj = z.clone();
        for j in 0..nz {
            let h = if j < n { 1e-7 } else { 1e-8 };
            zj[j] = z[j] + h;
            eval(&mut sys, &zj, &mut rp);
            zj[j] = z[j] - h;
            eval(&mut sys, &zj, &mut rm);
            zj[j] = z[j];
            for i in 0..nz {
                jac[i * nz + j] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        let mut dz: Vec<f64> = r.iter().map(|v| -v).collect();
        if !rotorsid_multibody::lu_solve(&mut jac, &mut dz, nz) {
            return Err(fail(it, res, "the residual Jacobian is singular"));
        }
        let m0 = merit(res);
        let mut step = 1.0;
        loop {
            for i in 0..nz {
                trial[i] = z[i] + step * dz[i];
            }
            let rt = eval(&mut sys, &trial, &mut rp);
            if merit(rt) < m0 || step < 1e-4 {
                z.copy_from_slice(&trial);
                r.copy_from_slice(&rp);
                res = rt;
                break;
            }
            step *= 0.5;
        }
    }
    // final evaluation at z: loads, totals, momenta
    eval(&mut sys, &z, &mut r);
    let q = z[..n].to_vec();
    let (induction, a_prime) = if aero {
        (z[n..n + ne].to_vec(), z[n + ne..].to_vec())
    } else {
        (vec![0.0; ne], vec![0.0; ns])
    };
    let mut x = Vec::with_capacity(model.state_dim());
    x.extend_from_slice(&q);
    x.extend(std::iter::repeat_n(0.0, n));
    if let Wake::DynamicInflow(m) = model.coupling.wake {
        let mut w = vec![0.0; model.n_inflow_state()];
        rotorsid_aero::dynamic_inflow::steady_state(&m, &induction, &mut w);
        x.extend_from_slice(&w);
    }
    if let Some(um) = &model.unsteady {
        // the lag states at rest at the final evaluation's quarter-chord α
        // (q = 0 there, so α₃/₄ = α and the loads are the polar's)
        let inputs: Vec<SectionInput> = sys
            .aero
            .sections
            .iter()
            .map(|s| SectionInput::steady(s.relative_speed, s.alpha))
            .collect();
        let mut u = vec![0.0; um.state_dim()];
        unsteady::steady_state(um, &inputs, &mut u);
        x.extend_from_slice(&u);
    }
    let (bt, bp) = if aero {
        (sys.totals.thrust, sys.totals.power)
    } else {
        (0.0, 0.0)
    };
    let b = model.aero.n_blades() as f64;
    Ok(SteadyState {
        q,
        induction,
        a_prime,
        x,
        force_residual: res.0,
        induction_residual: res.1,
        iterations: it,
        blade_thrust: bt,
        blade_power: bp,
        rotor_thrust: b * bt,
        rotor_power: b * bp,
    })
}
