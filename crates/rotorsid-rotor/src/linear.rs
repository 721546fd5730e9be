//! Exact linearization of the rotor at an azimuth, its multi-blade
//! (Coleman/MBC3) fixed-frame model, and the fixed-frame modes labelled
//! "1st flap BW", "1st flap collective", "1st flap FW".
//!
//! # The Jacobian
//! Blade `k`'s rates depend on its own `[q_k, q̇_k]` and on the shared
//! inflow `w` only, and the inflow rate is the blade mean of each blade's
//! (see [`crate::model`]). So the rotor's `A` is assembled exactly from the
//! single blades' Jacobians `J_k = ∂f_k/∂[q_k, q̇_k, w]`, each the
//! Richardson-extrapolated central differences of
//! `rotorsid_aeroelastic::linear::linearize` (truncation O(h⁴)):
//!
//! ```text
//! A[blade k rows, blade k cols] = J_k[qq],  A[blade k rows, w] = J_k[qw],
//! A[w, blade k cols] = J_k[wq] / B,         A[w, w] = Σ_k J_k[ww] / B
//! ```
//!
//! and every other block is zero (the blades' structures meet only at the
//! prescribed hub). The test cross-checks it against central differences
//! of the whole [`crate::RotorSystem`].
//!
//! # The fixed frame
//! `A_NR = T⁻¹ (A T − Ṫ)` at the linearization azimuth (`rotorsid-mbc`),
//! averaged over `n_azimuths` equally spaced azimuths as OpenFAST's MBC3
//! does (for this rotor, without gravity, shear or tilt, `A_NR` does not
//! depend on the azimuth and the average is exact: the reported
//! `periodicity` is round-off). Each oscillatory fixed-frame mode gets the
//! whirl of `rotorsid_mbc::fixed_frame_modes` and the family of the
//! single blade's rotating-frame mode whose shape matches best (MAC of the
//! mode's collective part, or of its backward `(z_c − i z_s)/2` or forward
//! `(z_c + i z_s)/2` cyclic part, against the blade's hinge-angle shape).

use rotorsid_aeroelastic::linear::{ExactMode, Linearization, linearize};
use rotorsid_aeroelastic::steady::SteadyParams;
use rotorsid_aeroelastic::system::{CouplingParams, StructureParams};
use rotorsid_blade::Blade;
use rotorsid_ident::{C64, mac};
use rotorsid_mbc::faer::{Mat, MatRef};
use rotorsid_mbc::{
    FixedFrameModes, Harmonic, LabelParams, MbcWork, RotorMotion, StateLayout, Whirl,
    fixed_frame_modes, mbc_state_matrix,
};

use crate::Error;
use crate::model::{RotorModel, RotorSteady};

/// The rotor's rotating-frame linearization at one azimuth.
#[derive(Debug, Clone)]
pub struct RotorLinearization {
    /// Azimuth of blade 1 [rad].
    pub azimuth: f64,
    /// Rotor speed Ω [rad/s].
    pub speed: f64,
    /// State dimension 2 B n + n_w.
    pub n_state: usize,
    /// A = ∂f/∂x of the rotor state ([`crate::model`]), row-major [1/s].
    pub a: Vec<f64>,
    /// Each blade's own linearization (its Jacobian and labelled
    /// rotating-frame modes; the inflow rows are that blade's alone).
    pub blades: Vec<Linearization>,
}

/// Linearize the rotor at its azimuth about `steady` (see the module docs).
pub fn linearize_rotor(
    model: &RotorModel,
    steady: &RotorSteady,
) -> Result<RotorLinearization, Error> {
    let (nb, n, nw) = (
        model.n_blades(),
        model.n_blade_dof(),
        model.n_inflow_state(),
    );
    let ns = model.state_dim();
    let n1 = 2 * n + nw;
    let blades = model
        .blades
        .iter()
        .map(|b| linearize(b, &steady.blade))
        .collect::<Result<Vec<_>, _>>()?;
    let mut a = vec![0.0; ns * ns];
    // rotor index of the single blade's state index i for blade k
    let at = |k: usize, i: usize| -> usize {
        if i < n {
            k * n + i
        } else if i < 2 * n {
            nb * n + k * n + (i - n)
        } else {
            2 * nb * n + (i - 2 * n)
        }
    };
    let inv = 1.0 / nb as f64;
    for (k, lin) in blades.iter().enumerate() {
        for i in 0..n1 {
            let scale = if i < 2 * n { 1.0 } else { inv };
            for j in 0..n1 {
                a[at(k, i) * ns + at(k, j)] += scale * lin.a[i * n1 + j];
            }
        }
    }
    Ok(RotorLinearization {
        azimuth: model.azimuth,
        speed: model.rotor_speed(),
        n_state: ns,
        a,
        blades,
    })
}

/// The fixed-frame state matrix `A_NR` of a rotating-frame linearization
/// at its own azimuth and speed (column-major faer matrix).
pub fn fixed_frame_matrix(layout: &StateLayout, lin: &RotorLinearization) -> Mat<f64> {
    let mut work = MbcWork::new(layout);
    let a = MatRef::from_row_major_slice(&lin.a, lin.n_state, lin.n_state);
    mbc_state_matrix(
        layout,
        &mut work,
        &RotorMotion::steady(lin.azimuth, lin.speed),
        a,
    );
    work.result().to_owned()
}

/// Knobs of [`rotor_modes`]; no silent defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorParams {
    /// Wake and induction of the coupling (frozen or dynamic inflow).
    pub coupling: CouplingParams,
    /// Super-elements per blade.
    pub structure: StructureParams,
    /// Newton tolerances of the steady state.
    pub steady: SteadyParams,
    /// Azimuths of the MBC average (≥ 1; OpenFAST often takes 36).
    pub n_azimuths: usize,
}

/// One fixed-frame mode of the rotor.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorMode {
    /// "1st flap BW", "1st flap collective", "1st edge FW", ... (family and
    /// whirl tag), or the inflow / fixed label of `rotorsid-mbc`.
    pub label: String,
    /// The single blade's mode family ("1st flap"; the blade's hinge-group
    /// labels, lag = edge).
    pub family: String,
    /// Whirl class (collective, BW, FW, ...).
    pub whirl: Whirl,
    /// `(E_FW − E_BW) / E_blades`: +1 pure forward, −1 pure backward, 0 collective.
    pub whirl_direction: f64,
    /// MAC of the mode's blade pattern with its family's rotating-frame shape.
    pub family_mac: f64,
    /// Eigenvalue (re, im > 0) of the fixed-frame model [1/s].
    pub eigenvalue: (f64, f64),
    /// Natural frequency |λ|/2π [Hz].
    pub frequency_hz: f64,
    /// Damped frequency Im λ/2π [Hz].
    pub damped_frequency_hz: f64,
    /// Damping ratio −Re λ/|λ| [-].
    pub damping_ratio: f64,
    /// Mode shape over the multi-blade coordinates of the state
    /// ([`RotorModel::mbc_state_names`]), largest displacement entry 1:
    /// compare modes across operating points by MAC of these.
    pub shape: Vec<(f64, f64)>,
}

/// The fixed-frame modes of a rotor at one operating point.
#[derive(Debug, Clone)]
pub struct RotorModes {
    /// Oscillatory fixed-frame modes, by natural frequency.
    pub modes: Vec<RotorMode>,
    /// Real (non-oscillatory) eigenvalues of the fixed-frame model [1/s].
    pub real_eigenvalues: Vec<f64>,
    /// The single blade's rotating-frame modes (blade 1).
    pub rotating: Vec<ExactMode>,
    /// Names of the multi-blade coordinates ([`RotorModel::mbc_state_names`]).
    pub state_names: Vec<String>,
    /// The azimuth-averaged fixed-frame state matrix, row-major [1/s].
    pub a_fixed: Vec<f64>,
    /// Azimuths averaged.
    pub n_azimuths: usize,
    /// `max_k |A_NR(ψ_k) − Ā|_max / |Ā|_max` (round-off for this rotor).
    pub periodicity: f64,
    /// The rotor's steady state.
    pub steady: RotorSteady,
    /// Rotor speed Ω [rad/s].
    pub speed: f64,
}

/// The fixed-frame modes of the rotor of `blade` at `op` (wind speed, rotor
/// speed, pitch; axial flow): steady state, exact linearization at
/// `params.n_azimuths` equally spaced azimuths, MBC, average, modes with
/// labels. The function the Campbell diagram is drawn from.
pub fn rotor_modes(
    blade: &Blade,
    op: rotorsid_aero::OperatingPoint,
    params: &RotorParams,
) -> Result<RotorModes, Error> {
    if params.n_azimuths == 0 {
        return Err(Error::NoAzimuths);
    }
    let model = RotorModel::new(blade, op, params.coupling, params.structure)?;
    let steady = model.steady_state(&params.steady)?;
    let layout = model.state_layout();
    let ns = model.state_dim();
    let mut each = Vec::with_capacity(params.n_azimuths);
    let mut first = None;
    for k in 0..params.n_azimuths {
        let psi = std::f64::consts::TAU * k as f64 / params.n_azimuths as f64;
        let at = model.at_azimuth(psi)?;
        let lin = linearize_rotor(&at, &steady)?;
        each.push(fixed_frame_matrix(&layout, &lin));
        if first.is_none() {
            first = Some(lin);
        }
    }
    let lin0 = first.expect("n_azimuths >= 1");
    let inv = 1.0 / params.n_azimuths as f64;
    let abar = Mat::<f64>::from_fn(ns, ns, |i, j| {
        each.iter().map(|a| a[(i, j)]).sum::<f64>() * inv
    });
    let big = max_abs(abar.as_ref()).max(f64::MIN_POSITIVE);
    let periodicity = each
        .iter()
        .map(|a| max_abs((a - &abar).as_ref()) / big)
        .fold(0.0, f64::max);
    let rotating = lin0.blades[0].modes.clone();
    let modes = label_fixed_frame(&model, &layout, abar.as_ref(), &rotating)?;
    Ok(RotorModes {
        modes: modes.0,
        real_eigenvalues: modes.1,
        rotating,
        state_names: model.mbc_state_names(),
        a_fixed: (0..ns * ns).map(|k| abar[(k / ns, k % ns)]).collect(),
        n_azimuths: params.n_azimuths,
        periodicity,
        steady,
        speed: model.rotor_speed(),
    })
}

fn max_abs(m: MatRef<'_, f64>) -> f64 {
    let mut best = 0.0f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            best = best.max(m[(i, j)].abs());
        }
    }
    best
}

/// The labelled modes of a fixed-frame matrix of `model`'s layout, the
/// families taken from the rotating-frame modes `rotating` (hinge shapes).
pub fn label_fixed_frame(
    model: &RotorModel,
    layout: &StateLayout,
    a_nr: MatRef<'_, f64>,
    rotating: &[ExactMode],
) -> Result<(Vec<RotorMode>, Vec<f64>), Error> {
    let n = model.n_blade_dof();
    let bl = &model.blades[0].layout;
    let labels = LabelParams {
        q_dof_names: (0..n).map(|j| bl.dof_name(j)).collect(),
        w_dof_names: Vec::new(),
        fixed_groups: Vec::new(),
        real_tolerance: 1e-9,
    };
    let FixedFrameModes { modes, real_modes } = fixed_frame_modes(layout, a_nr, &labels)?;
    let families: Vec<(String, Vec<C64>)> = rotating
        .iter()
        .filter(|m| m.eigenvalue.1 > 0.0)
        .map(|m| {
            let shape = m.shape.iter().map(|&(re, im)| C64::new(re, im)).collect();
            (family_name(&m.label), shape)
        })
        .collect();
    let q = layout.q();
    let nb = model.n_blades();
    let out = modes
        .into_iter()
        .map(|fm| {
            let pattern = blade_pattern(&fm.mode.shape, q, nb, n, fm.whirl);
            let (family, family_mac) = match &pattern {
                Some(p) => families
                    .iter()
                    .map(|(name, s)| (name.clone(), mac(p, s)))
                    .max_by(|a, b| a.1.total_cmp(&b.1))
                    .unwrap_or((fm.label.clone(), 0.0)),
                None => (fm.label.clone(), 0.0),
            };
            let label = if pattern.is_some() {
                format!("{family} {}", fm.whirl.tag())
            } else {
                fm.label.clone()
            };
            let m = &fm.mode;
            RotorMode {
                label,
                family,
                whirl: fm.whirl,
                whirl_direction: fm.whirl_direction,
                family_mac,
                eigenvalue: (m.eigenvalue.re, m.eigenvalue.im),
                frequency_hz: m.frequency_hz,
                damped_frequency_hz: m.damped_frequency_hz,
                damping_ratio: m.damping_ratio,
                shape: m.shape.iter().map(|z| (z.re, z.im)).collect(),
            }
        })
        .collect();
    Ok((out, real_modes.iter().map(|r| r.eigenvalue).collect()))
}

/// "1st lag" is the blade's edgewise family: "1st edge", as Campbell diagrams say.
fn family_name(label: &str) -> String {
    match label.strip_suffix(" lag") {
        Some(k) => format!("{k} edge"),
        None => label.to_string(),
    }
}

/// The blade pattern (n hinge amplitudes) of a fixed-frame shape for its
/// whirl class: the collective slot, or `(z_c ∓ i z_s)/2` of harmonic h.
fn blade_pattern(
    shape: &[C64],
    q: &rotorsid_mbc::BladePartition,
    nb: usize,
    n: usize,
    whirl: Whirl,
) -> Option<Vec<C64>> {
    let slot_of = |want: Harmonic| (0..nb).find(|&m| Harmonic::of_slot(m, nb) == want);
    let z = |m: usize, j: usize| shape[q.index(m, j)];
    match whirl {
        Whirl::Collective => Some((0..n).map(|j| z(0, j)).collect()),
        Whirl::Differential => {
            let d = slot_of(Harmonic::Differential)?;
            Some((0..n).map(|j| z(d, j)).collect())
        }
        Whirl::Backward(h) | Whirl::Forward(h) => {
            let c = slot_of(Harmonic::Cos(h))?;
            let s = slot_of(Harmonic::Sin(h))?;
            let sign = if matches!(whirl, Whirl::Backward(_)) {
                -1.0
            } else {
                1.0
            };
            Some(
                (0..n)
                    .map(|j| {
                        let (a, b) = (z(c, j), z(s, j));
                        (a + C64::new(-b.im, b.re) * sign) * 0.5
                    })
                    .collect(),
            )
        }
        Whirl::FixedFrame => None,
    }
}
