//! Floquet analysis of the periodic fixed-frame system and its difference to the azimuth-averaged MBC model (Skjoldan & Hansen 2009).
//!
//! `T(ψ)` is `2π`-periodic, so `z = T⁻¹ x` is a Lyapunov–Floquet-type change
//! of variables: the rotating-frame `A(ψ)` and the fixed-frame
//! `A_NR(ψ) = T⁻¹ (A T − Ṫ)` have the **same** Floquet multipliers. Their
//! principal frequencies differ by the frame the harmonic content is judged
//! in; judged in the fixed frame (the periodic shape of `A_NR`), they are the
//! fixed-frame frequencies an engineer reads on a Campbell diagram, and for
//! an isotropic rotor equal the MBC eigenvalues exactly. Where gravity,
//! shear or tilt leave `A_NR` periodic, the averaged model `Ā` is an
//! approximation; [`floquet_vs_mbc`] pairs its modes with the exact Floquet
//! modes and reports the differences.

use faer::Mat;
use rotorsid_floquet::{
    FloquetAnalysis, FloquetParams, PeriodicLinearSystem, discretize_periodic, floquet_analysis,
};
use rotorsid_ident::{C64, hungarian, mac};

use crate::Error;
use crate::average::{FixedFrameModes, LabelParams, average_state_matrix, fixed_frame_modes};
use crate::transform::{MbcWork, RotorMotion, StateLayout, mbc_state_matrix, result_row_major};

/// Knobs of the Floquet side; no silent defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct FloquetMbcParams {
    /// Samples per revolution of the exact one-sample maps (and azimuths of the average).
    pub n_azimuths: usize,
    /// RK4 steps per sample of the fundamental matrix (`rotorsid-floquet`).
    pub steps_per_sample: usize,
    /// The Floquet analysis knobs.
    pub floquet: FloquetParams,
}

/// `A_NR(ψ(t))` as a [`PeriodicLinearSystem`] in time `t` [s], `ψ = ψ_0 + Ω t`.
struct FixedFrameSystem<'a, F> {
    layout: &'a StateLayout,
    work: MbcWork,
    a_rot: F,
    buf: Vec<f64>,
    speed: f64,
    azimuth0: f64,
}

impl<F: FnMut(f64, &mut [f64])> PeriodicLinearSystem for FixedFrameSystem<'_, F> {
    fn dim(&self) -> usize {
        self.layout.n_states()
    }
    fn period(&self) -> f64 {
        std::f64::consts::TAU / self.speed
    }
    fn state_matrix(&mut self, t: f64, a: &mut [f64]) {
        let n = self.layout.n_states();
        let psi = self.azimuth0 + self.speed * t;
        (self.a_rot)(psi, &mut self.buf);
        let rot = faer::MatRef::from_row_major_slice(&self.buf, n, n);
        mbc_state_matrix(
            self.layout,
            &mut self.work,
            &RotorMotion::steady(psi, self.speed),
            rot,
        );
        result_row_major(&self.work, a);
    }
}

fn check_speed(speed: f64) -> Result<(), Error> {
    if !(speed.is_finite() && speed > 0.0) {
        return Err(Error::InvalidSpeed { speed });
    }
    Ok(())
}

/// Floquet analysis of the periodic fixed-frame system `ż = A_NR(ψ) z` of a
/// rotating-frame `A(ψ)` (`a_rot(ψ, a)` fills `a` row-major, `n × n`) at
/// constant speed `Ω` [rad/s], `ψ(t) = azimuth0 + Ω t`: multipliers, and
/// principal frequencies by the harmonic content of the **fixed-frame**
/// periodic mode shapes.
pub fn floquet_fixed_frame<F: FnMut(f64, &mut [f64])>(
    layout: &StateLayout,
    speed: f64,
    azimuth0: f64,
    a_rot: F,
    params: &FloquetMbcParams,
) -> Result<FloquetAnalysis, Error> {
    check_speed(speed)?;
    let n = layout.n_states();
    let mut sys = FixedFrameSystem {
        layout,
        work: MbcWork::new(layout),
        a_rot,
        buf: vec![0.0; n * n],
        speed,
        azimuth0,
    };
    let a_k = discretize_periodic(&mut sys, params.n_azimuths, params.steps_per_sample)?;
    let dt = sys.period() / params.n_azimuths as f64;
    Ok(floquet_analysis(&a_k, dt, &params.floquet)?)
}

/// One averaged-MBC mode against its Floquet partner.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeDifference {
    /// Index in [`FloquetComparison::averaged`]`.modes`.
    pub mbc_index: usize,
    /// Index in [`FloquetComparison::floquet`]`.modes`.
    pub floquet_index: usize,
    /// The MBC mode's label.
    pub label: String,
    /// Averaged-MBC eigenvalue [1/s].
    pub mbc_eigenvalue: C64,
    /// Floquet principal exponent [1/s].
    pub floquet_exponent: C64,
    /// Damped frequency, MBC [Hz].
    pub mbc_frequency_hz: f64,
    /// Principal frequency, Floquet [Hz].
    pub floquet_frequency_hz: f64,
    /// Damping ratio, MBC.
    pub mbc_damping_ratio: f64,
    /// Damping ratio, Floquet.
    pub floquet_damping_ratio: f64,
    /// `|λ_MBC − λ_Floquet| / |λ_Floquet|`.
    pub relative_eigenvalue_difference: f64,
    /// MAC of the MBC shape and the Floquet fixed-frame eigenvector `p(0)`.
    pub mac: f64,
}

/// The averaged MBC model, the exact Floquet analysis, and their differences.
#[derive(Debug, Clone)]
pub struct FloquetComparison {
    /// The azimuth average `Ā` of `A_NR(ψ_k)`.
    pub averaged_matrix: Mat<f64>,
    /// Its labelled modes.
    pub averaged: FixedFrameModes,
    /// The Floquet analysis of the fixed-frame periodic system.
    pub floquet: FloquetAnalysis,
    /// One entry per averaged oscillatory mode that has a Floquet partner
    /// (optimal assignment on eigenvalue distance and shape), by MBC index.
    pub differences: Vec<ModeDifference>,
}

/// Pair averaged-MBC modes with Floquet modes: cost
/// `|λ_MBC − λ_F| / |λ_F| + (1 − MAC)`, optimal assignment.
pub fn compare_with_floquet(
    averaged: &FixedFrameModes,
    floquet: &FloquetAnalysis,
) -> Vec<ModeDifference> {
    let fl: Vec<usize> = (0..floquet.modes.len())
        .filter(|&j| floquet.modes[j].is_pair)
        .collect();
    let rel = |i: usize, j: usize| {
        let (a, b) = (
            averaged.modes[i].mode.eigenvalue,
            floquet.modes[fl[j]].principal_exponent,
        );
        (a - b).norm() / b.norm().max(f64::MIN_POSITIVE)
    };
    let shape_mac = |i: usize, j: usize| {
        mac(
            &averaged.modes[i].mode.shape,
            &floquet.modes[fl[j]].eigenvector,
        )
    };
    let cost = Mat::<f64>::from_fn(averaged.modes.len(), fl.len(), |i, j| {
        let c = rel(i, j) + (1.0 - shape_mac(i, j));
        if c.is_finite() { c } else { f64::MAX / 4.0 }
    });
    hungarian(cost.as_ref())
        .into_iter()
        .enumerate()
        .filter_map(|(i, j)| {
            let j = j?;
            let (m, f) = (&averaged.modes[i], &floquet.modes[fl[j]]);
            Some(ModeDifference {
                mbc_index: i,
                floquet_index: fl[j],
                label: m.label.clone(),
                mbc_eigenvalue: m.mode.eigenvalue,
                floquet_exponent: f.principal_exponent,
                mbc_frequency_hz: m.mode.damped_frequency_hz,
                floquet_frequency_hz: f.frequency_hz,
                mbc_damping_ratio: m.mode.damping_ratio,
                floquet_damping_ratio: f.damping_ratio,
                relative_eigenvalue_difference: rel(i, j),
                mac: shape_mac(i, j),
            })
        })
        .collect()
}

/// The whole comparison for a rotating-frame `A(ψ)` at constant speed:
/// average `A_NR` over `params.n_azimuths` equally spaced azimuths, label its
/// modes, run the fixed-frame Floquet analysis, pair and report differences.
pub fn floquet_vs_mbc<F: FnMut(f64, &mut [f64])>(
    layout: &StateLayout,
    speed: f64,
    azimuth0: f64,
    mut a_rot: F,
    labels: &LabelParams,
    params: &FloquetMbcParams,
) -> Result<FloquetComparison, Error> {
    check_speed(speed)?;
    let averaged_matrix =
        average_state_matrix(layout, speed, azimuth0, params.n_azimuths, &mut a_rot)?;
    let averaged = fixed_frame_modes(layout, averaged_matrix.as_ref(), labels)?;
    let floquet = floquet_fixed_frame(layout, speed, azimuth0, &mut a_rot, params)?;
    let differences = compare_with_floquet(&averaged, &floquet);
    Ok(FloquetComparison {
        averaged_matrix,
        averaged,
        floquet,
        differences,
    })
}
