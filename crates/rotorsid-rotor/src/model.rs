//! The rotor model: B coupled super-element blades on one hub at prescribed
//! speed, their shared induction, the rotor state layout and its derivative.
//!
//! # State layout
//! `x = [q_1, ..., q_B, q̇_1, ..., q̇_B, w]`: blade `k`'s n hinge angles
//! [rad] (the single blade's DOF order, `rotorsid_aeroelastic::system`),
//! then all the rates [rad/s] in the same order, then the rotor's shared
//! dynamic-inflow state `w` (only with a dynamic wake; the single blade's
//! inflow layout). This is the blade-major layout of
//! `rotorsid_mbc::BladePartition::blade_major` for `q` and `q̇`, with `w`
//! in the fixed frame.
//!
//! # The tree
//! With the hub's motion prescribed, the hub is the root of the tree and
//! every blade a branch clamped to it: the tree's mass matrix is block
//! diagonal in the blades, so the articulated-body recursion over the tree
//! is exactly one recursion per branch. Blade `k` is therefore the single
//! coupled blade of `rotorsid-aeroelastic` with its hub azimuth at
//! `ψ + 2π k / B` (the same equations, not a copy of them); what couples the
//! blades is the induction, which is the rotor's.
//!
//! # Shared induction
//! Frozen wake: one induction (the steady state's, uniform or per annulus)
//! for all blades. Dynamic inflow: one inflow state for the rotor, driven
//! by the mean over the blades of each blade's inflow rate,
//! `ẇ = (1/B) Σ_k f_w(w, a_qs,k)`. Each blade's quasi-steady induction
//! `a_qs,k` is the momentum balance of B blades loaded like blade `k`, so
//! the mean of the thrust-driven rates (Pitt–Peters: `C_T(a_qs,k)`) is the
//! rate driven by the whole rotor's thrust; for the filters that are linear
//! in `a_qs` (linearized Pitt–Peters, Øye) it is the rate of the mean
//! `a_qs`. The quasi-steady wake (induction solved inside every evaluation)
//! is per blade by construction and is refused.

use rotorsid_aero::{InductionFeedback, OperatingPoint, Wake};
use rotorsid_aeroelastic::steady::{SteadyParams, SteadyState, steady_state};
use rotorsid_aeroelastic::system::{
    AeroelasticModel, AeroelasticSystem, CouplingParams, StructureParams,
};
use rotorsid_blade::Blade;
use rotorsid_integrate::System;
use rotorsid_mbc::{BladePartition, Harmonic, StateLayout};

use crate::Error;

/// The immutable rotor at one operating point and one azimuth.
#[derive(Debug, Clone)]
pub struct RotorModel {
    /// Blade `k` (0-based) with its hub azimuth at `azimuth + 2π k / B`.
    pub blades: Vec<AeroelasticModel>,
    /// Azimuth ψ of blade 1 at t = 0 [rad] (0: blade 1 up).
    pub azimuth: f64,
}

impl RotorModel {
    /// The rotor of `blade.aero`'s `B` blades (the number the momentum
    /// balance of the blade's aerodynamic model is made for) at `op`, blade
    /// 1 at azimuth 0.
    ///
    /// Errors: fewer than 3 blades ([`Error::TooFewBlades`]), the
    /// quasi-steady wake ([`Error::QuasiSteadyWake`]), unsteady sections or
    /// single-blade feedback ([`Error::Unsupported`]), and every error of
    /// `AeroelasticModel::new` (operating point, shear, yaw, tilt, blade).
    pub fn new(
        blade: &Blade,
        op: OperatingPoint,
        coupling: CouplingParams,
        structure: StructureParams,
    ) -> Result<Self, Error> {
        let n_blades = blade.aero.n_blades();
        if n_blades < 3 {
            return Err(Error::TooFewBlades {
                blade: blade.name.clone(),
                n_blades,
            });
        }
        if coupling.wake == Wake::QuasiSteady {
            return Err(Error::QuasiSteadyWake);
        }
        if coupling.unsteady.is_some() {
            return Err(Error::Unsupported {
                option: "--unsteady on",
                why: "the rotor's state layout has no unsteady section states",
            });
        }
        if coupling.feedback != InductionFeedback::Collective {
            return Err(Error::Unsupported {
                option: "--induction-feedback single",
                why: "the rotor's blades all drive the shared induction (collective by construction)",
            });
        }
        let one = AeroelasticModel::new(blade, op, coupling, structure)?;
        let mut rotor = RotorModel {
            blades: vec![one; n_blades],
            azimuth: 0.0,
        };
        rotor.set_azimuth(0.0)?;
        Ok(rotor)
    }

    /// The same rotor with blade 1 at azimuth `azimuth` [rad] at t = 0.
    pub fn at_azimuth(&self, azimuth: f64) -> Result<RotorModel, Error> {
        let mut r = self.clone();
        r.set_azimuth(azimuth)?;
        Ok(r)
    }

    fn set_azimuth(&mut self, azimuth: f64) -> Result<(), Error> {
        let nb = self.blades.len();
        for (k, b) in self.blades.iter_mut().enumerate() {
            let mut hub = *b.structure.hub();
            hub.azimuth0 = azimuth + std::f64::consts::TAU * k as f64 / nb as f64;
            b.structure = b.structure.with_hub(hub)?;
        }
        self.azimuth = azimuth;
        Ok(())
    }

    /// Number of blades B.
    pub fn n_blades(&self) -> usize {
        self.blades.len()
    }

    /// Hinge DOFs per blade n.
    pub fn n_blade_dof(&self) -> usize {
        self.blades[0].n_dof()
    }

    /// Structural DOFs of the rotor B n.
    pub fn n_dof(&self) -> usize {
        self.n_blades() * self.n_blade_dof()
    }

    /// Length of the shared inflow state (0 unless dynamic inflow).
    pub fn n_inflow_state(&self) -> usize {
        self.blades[0].n_inflow_state()
    }

    /// State dimension 2 B n + n_w.
    pub fn state_dim(&self) -> usize {
        2 * self.n_dof() + self.n_inflow_state()
    }

    /// Rotor speed Ω [rad/s].
    pub fn rotor_speed(&self) -> f64 {
        self.blades[0].op.rotor_speed
    }

    /// The multi-blade layout of the state: `q`, `q̇` blade-major, `w` fixed.
    pub fn state_layout(&self) -> StateLayout {
        let (nb, n) = (self.n_blades(), self.n_blade_dof());
        let q = BladePartition::blade_major(0, nb, n).expect("B >= 3 checked by new");
        let w = BladePartition::blade_major(self.n_inflow_state(), nb, 0)
            .expect("B >= 3 checked by new");
        StateLayout::new(q, w).expect("same B")
    }

    /// Names of the rotating-frame states: `b<k> <dof>` (e.g. `b2 flap 1`),
    /// their rates with `_dot`, and `inflow <i>`.
    pub fn state_names(&self) -> Vec<String> {
        self.names(|k, _| format!("b{}", k + 1))
    }

    /// Names of the multi-blade coordinates of the same slots:
    /// `<dof> coll`, `<dof> cos`, `<dof> sin` (rotorsid-mbc's suffixes),
    /// rates with `_dot`, and `inflow <i>`.
    pub fn mbc_state_names(&self) -> Vec<String> {
        self.names(|slot, nb| Harmonic::of_slot(slot, nb).suffix())
    }

    fn names(&self, slot_name: impl Fn(usize, usize) -> String) -> Vec<String> {
        let (nb, n) = (self.n_blades(), self.n_blade_dof());
        let layout = &self.blades[0].layout;
        let q: Vec<String> = (0..nb)
            .flat_map(|k| {
                let s = slot_name(k, nb);
                (0..n).map(move |j| (s.clone(), j))
            })
            .map(|(s, j)| {
                let dof = layout.dof_name(j);
                if s.starts_with('b') {
                    format!("{s} {dof}")
                } else {
                    format!("{dof} {s}")
                }
            })
            .collect();
        let rates = q.iter().map(|s| format!("{s}_dot"));
        let inflow = (0..self.n_inflow_state()).map(|i| format!("inflow {}", i + 1));
        q.iter().cloned().chain(rates).chain(inflow).collect()
    }

    /// The steady state of the rotor: every blade in the single blade's
    /// steady state (Newton on `[q, a, a′]`, `rotorsid_aeroelastic::steady`).
    /// Without gravity, shear, yaw or tilt the rotating-frame equations do
    /// not depend on the azimuth, so the symmetric state is the rotor's
    /// steady state; [`RotorSystem`]'s derivative vanishes there (tested).
    pub fn steady_state(&self, params: &SteadyParams) -> Result<RotorSteady, Error> {
        let blade = steady_state(&self.blades[0], params)?;
        let (nb, n, nw) = (self.n_blades(), self.n_blade_dof(), self.n_inflow_state());
        let mut x = vec![0.0; self.state_dim()];
        for k in 0..nb {
            x[k * n..(k + 1) * n].copy_from_slice(&blade.q);
        }
        x[2 * nb * n..].copy_from_slice(&blade.x[2 * n..2 * n + nw]);
        Ok(RotorSteady { blade, x })
    }
}

/// The rotor's steady state.
#[derive(Debug, Clone)]
pub struct RotorSteady {
    /// The single blade's steady state (every blade's).
    pub blade: SteadyState,
    /// The rotor state `[q_1..q_B, q̇ = 0, w]`.
    pub x: Vec<f64>,
}

/// The rotor's coupled derivative (implements [`System`]): one
/// `AeroelasticSystem` per blade and the caller-owned scratch of one
/// blade's state; nothing allocates per evaluation.
#[derive(Debug, Clone)]
pub struct RotorSystem<'m> {
    model: &'m RotorModel,
    blades: Vec<AeroelasticSystem<'m>>,
    xb: Vec<f64>,
    db: Vec<f64>,
}

impl<'m> RotorSystem<'m> {
    /// The rotor's derivative with the frozen (or initial) induction of
    /// `steady` on every blade.
    pub fn new(model: &'m RotorModel, steady: &RotorSteady) -> Self {
        let blades = model
            .blades
            .iter()
            .map(|b| AeroelasticSystem::new(b, &steady.blade.induction, &steady.blade.a_prime))
            .collect();
        let nb1 = model.blades[0].state_dim();
        RotorSystem {
            model,
            blades,
            xb: vec![0.0; nb1],
            db: vec![0.0; nb1],
        }
    }
}

impl System for RotorSystem<'_> {
    fn dim(&self) -> usize {
        self.model.state_dim()
    }

    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        let m = self.model;
        let (nb, n, nw) = (m.n_blades(), m.n_blade_dof(), m.n_inflow_state());
        assert_eq!(x.len(), m.state_dim(), "rotor state length");
        assert_eq!(dxdt.len(), m.state_dim(), "rotor derivative length");
        let (dq, rest) = dxdt.split_at_mut(nb * n);
        let (dqd, dw) = rest.split_at_mut(nb * n);
        dw.iter_mut().for_each(|v| *v = 0.0);
        let w = &x[2 * nb * n..];
        for (k, sys) in self.blades.iter_mut().enumerate() {
            let r = k * n..(k + 1) * n;
            self.xb[..n].copy_from_slice(&x[r.clone()]);
            self.xb[n..2 * n].copy_from_slice(&x[nb * n + k * n..nb * n + (k + 1) * n]);
            self.xb[2 * n..].copy_from_slice(w);
            sys.derivative(t, &self.xb, &mut self.db);
            dq[r.clone()].copy_from_slice(&self.db[..n]);
            dqd[r].copy_from_slice(&self.db[n..2 * n]);
            for (a, b) in dw.iter_mut().zip(&self.db[2 * n..2 * n + nw]) {
                *a += b;
            }
        }
        let inv = 1.0 / nb as f64;
        dw.iter_mut().for_each(|v| *v *= inv);
    }
}
