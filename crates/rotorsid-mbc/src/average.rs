//! The azimuth-averaged fixed-frame model (OpenFAST's way) and its modes labelled collective / BW / FW with their whirl direction.
//!
//! Each rotating-frame linearization at azimuth `ψ_k` is transformed to the
//! fixed frame, and the fixed-frame matrices are averaged:
//! `Ā = (1/N) Σ_k A_NR(ψ_k)` (and `B̄`, `C̄`, `D̄`). For an isotropic rotor
//! without periodic terms `A_NR` does not depend on `ψ` and the average is
//! exact; otherwise it drops the periodic part, an approximation measured by
//! [`AveragedMbc::periodicity`] and compared to Floquet in
//! [`crate::floquet_vs_mbc`].
//!
//! **Whirl.** In a mode `z(t) = Re(φ e^{iωt})` (`ω > 0`) a blade DOF's cyclic
//! pair `a = φ_cos`, `b = φ_sin` moves blade `b` as
//! `Re[(a cos ψ_b + b sin ψ_b) e^{iωt}] = Re[((a − ib)/2) e^{i(ωt + ψ_b)} + ((a + ib)/2) e^{i(ωt − ψ_b)}]`:
//! the first term is a pattern travelling against the rotation (backward
//! whirl, amplitude `|a − ib|/2`), the second with it (forward whirl,
//! `|a + ib|/2`). The energy shares are taken in blade-deflection terms,
//! `(1/B) Σ_b |q_b|² = |z_0|² + |a + ib|²/4 + |a − ib|²/4 (+ |z_d|²)`, so a
//! collective and a cyclic mode of the same blade amplitude weigh the same.
//! This is the phase rule of openfast_toolbox / ACDC (sine lagging the cosine
//! by 90° is forward) made continuous: the whirl direction is
//! `(E_FW − E_BW)/E_blades ∈ [−1, 1]` (`E_blades` all blade-DOF energy, so a
//! collective mode has direction 0 and a pure whirl ±1).

use faer::{Mat, MatRef};
use rotorsid_ident::{C64, Group, ModalParams, Mode, RealMode, modal_analysis};

use crate::Error;
use crate::transform::{
    BladePartition, Harmonic, LinearSystem, MbcWork, RotorMotion, StateLayout, SystemLayout,
    mbc_state_matrix, mbc_system,
};

/// One rotating-frame linearization at a known rotor azimuth and speed.
#[derive(Debug, Clone)]
pub struct AzimuthLinearization {
    /// Azimuth of blade 1, rotor speed and acceleration at the linearization.
    pub motion: RotorMotion,
    /// The rotating-frame model `A, B, C, D` (state `[q, q̇, w]`).
    pub system: LinearSystem,
}

/// The azimuth-averaged fixed-frame model.
#[derive(Debug, Clone)]
pub struct AveragedMbc {
    /// `Ā, B̄, C̄, D̄`, the averages of the fixed-frame matrices.
    pub system: LinearSystem,
    /// Number of azimuths averaged.
    pub n_azimuths: usize,
    /// Mean rotor speed [rad/s].
    pub speed: f64,
    /// `max_k max_ij |A_NR(ψ_k) − Ā|_ij / max_ij |Ā|_ij`: 0 (to round-off)
    /// for a rotor whose fixed-frame model is time-invariant.
    pub periodicity: f64,
}

/// The azimuth-averaged fixed-frame model from linearizations at `N ≥ 1`
/// azimuths (OpenFAST's MBC3: take them equally spaced over one revolution).
///
/// Errors: no linearization ([`Error::NoLinearizations`]), or any error of
/// [`mbc_system`] (shapes, non-finite entries, missing partitions), or a
/// non-finite rotor motion.
pub fn average_mbc(
    layout: &SystemLayout,
    linearizations: &[AzimuthLinearization],
) -> Result<AveragedMbc, Error> {
    if linearizations.is_empty() {
        return Err(Error::NoLinearizations);
    }
    let mut sum: Option<LinearSystem> = None;
    let mut each = Vec::with_capacity(linearizations.len());
    for (k, lin) in linearizations.iter().enumerate() {
        let m = &lin.motion;
        if !(m.azimuth.is_finite() && m.speed.is_finite() && m.acceleration.is_finite()) {
            return Err(Error::NonFiniteMotion { index: k });
        }
        let fixed = mbc_system(layout, m, &lin.system)?;
        sum = Some(match sum {
            None => fixed.clone(),
            Some(s) => add_systems(&s, &fixed, k)?,
        });
        each.push(fixed.a);
    }
    let n = linearizations.len() as f64;
    let s = sum.expect("at least one linearization");
    let scale = |m: &Mat<f64>| Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] / n);
    let system = LinearSystem {
        a: scale(&s.a),
        b: s.b.as_ref().map(scale),
        c: s.c.as_ref().map(scale),
        d: s.d.as_ref().map(scale),
    };
    let abar = &system.a;
    let big = max_abs(abar.as_ref()).max(f64::MIN_POSITIVE);
    let periodicity = each
        .iter()
        .map(|a| max_abs((a - abar).as_ref()) / big)
        .fold(0.0, f64::max);
    let speed = linearizations.iter().map(|l| l.motion.speed).sum::<f64>() / n;
    Ok(AveragedMbc {
        system,
        n_azimuths: linearizations.len(),
        speed,
        periodicity,
    })
}

fn max_abs(m: MatRef<'_, f64>) -> f64 {
    (0..m.ncols())
        .flat_map(|j| (0..m.nrows()).map(move |i| (i, j)))
        .fold(0.0f64, |acc, (i, j)| acc.max(m[(i, j)].abs()))
}

fn add_systems(s: &LinearSystem, t: &LinearSystem, index: usize) -> Result<LinearSystem, Error> {
    let add = |a: &Option<Mat<f64>>, b: &Option<Mat<f64>>, what| match (a, b) {
        (None, None) => Ok(None),
        (Some(a), Some(b)) if a.nrows() == b.nrows() && a.ncols() == b.ncols() => Ok(Some(a + b)),
        _ => Err(Error::InconsistentLinearization { index, what }),
    };
    Ok(LinearSystem {
        a: s.a.clone() + &t.a,
        b: add(&s.b, &t.b, "B")?,
        c: add(&s.c, &t.c, "C")?,
        d: add(&s.d, &t.d, "D")?,
    })
}

/// The average of `A_NR(ψ_k)` over `n_azimuths` equally spaced azimuths
/// `ψ_k = azimuth0 + 2πk/N` of a rotating-frame `A(ψ)` given by a closure
/// (`a_rot(ψ, a)` fills `a` row-major `n × n`), at constant speed `Ω`.
pub fn average_state_matrix<F: FnMut(f64, &mut [f64])>(
    layout: &StateLayout,
    speed: f64,
    azimuth0: f64,
    n_azimuths: usize,
    mut a_rot: F,
) -> Result<Mat<f64>, Error> {
    if n_azimuths == 0 {
        return Err(Error::NoLinearizations);
    }
    let n = layout.n_states();
    let mut work = MbcWork::new(layout);
    let mut buf = vec![0.0; n * n];
    let mut sum = Mat::<f64>::zeros(n, n);
    for k in 0..n_azimuths {
        let psi = azimuth0 + std::f64::consts::TAU * k as f64 / n_azimuths as f64;
        a_rot(psi, &mut buf);
        if let Some(idx) = buf.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                what: "A(psi)",
                row: idx / n,
                col: idx % n,
            });
        }
        let a = MatRef::from_row_major_slice(&buf, n, n);
        mbc_state_matrix(layout, &mut work, &RotorMotion::steady(psi, speed), a);
        sum += work.result();
    }
    Ok(Mat::from_fn(n, n, |i, j| sum[(i, j)] / n_azimuths as f64))
}

/// Names for the labels: one per blade DOF of each partition, and named
/// groups of fixed-frame entries.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelParams {
    /// Name of each blade DOF `j` of the displacement partition, e.g. "1st flap".
    pub q_dof_names: Vec<String>,
    /// Name of each blade DOF of the first-order partition, e.g. "inflow".
    pub w_dof_names: Vec<String>,
    /// Named fixed-frame groups of **state** indices (e.g. the hub
    /// displacements `"hub whirl"`; use displacement indices).
    pub fixed_groups: Vec<Group>,
    /// An eigenvalue is real when `|Im λ| ≤ real_tolerance · |λ|` (e.g. 1e-9).
    pub real_tolerance: f64,
}

/// The whirl class of a fixed-frame mode (or of one blade DOF's part in it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Whirl {
    /// All blades in phase.
    Collective,
    /// Pattern of harmonic `n` travelling against the rotation.
    Backward(usize),
    /// Pattern of harmonic `n` travelling with the rotation.
    Forward(usize),
    /// Even `B`: neighbouring blades in anti-phase.
    Differential,
    /// Dominated by fixed-frame states (no blade participation to classify).
    FixedFrame,
}

impl Whirl {
    /// `collective`, `BW`, `FW`, `BW2`, ..., `differential`, `fixed`.
    pub fn tag(self) -> String {
        match self {
            Whirl::Collective => "collective".into(),
            Whirl::Backward(1) => "BW".into(),
            Whirl::Forward(1) => "FW".into(),
            Whirl::Backward(n) => format!("BW{n}"),
            Whirl::Forward(n) => format!("FW{n}"),
            Whirl::Differential => "differential".into(),
            Whirl::FixedFrame => "fixed".into(),
        }
    }
}

/// The part of one blade DOF (or fixed group) in a mode, as fractions of the
/// mode's total energy (all participations sum to 1).
#[derive(Debug, Clone, PartialEq)]
pub struct Participation {
    /// The blade DOF or fixed group name.
    pub name: String,
    /// `true` for a fixed-frame group.
    pub fixed_frame: bool,
    /// Total share.
    pub share: f64,
    /// Collective share.
    pub collective: f64,
    /// Backward-whirl share (all harmonics).
    pub backward: f64,
    /// Forward-whirl share (all harmonics).
    pub forward: f64,
    /// Differential share (even `B`).
    pub differential: f64,
    /// The dominant class of this DOF's part.
    pub whirl: Whirl,
}

/// One fixed-frame mode with its label.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedFrameMode {
    /// Frequency, damping and shape in multi-blade coordinates (`rotorsid-ident`).
    pub mode: Mode,
    /// Label: the dominant blade DOF and its whirl ("1st flap BW"), or the
    /// dominant fixed group's name.
    pub label: String,
    /// Whirl class of the dominant participant.
    pub whirl: Whirl,
    /// `(E_FW − E_BW) / E_blades` over all blade DOFs (`E_blades` their whole
    /// energy): +1 pure forward, −1 pure backward, 0 collective (or no blade motion).
    pub whirl_direction: f64,
    /// Participation of every blade DOF and fixed group, in layout order.
    pub participation: Vec<Participation>,
}

/// The labelled modes of a fixed-frame state matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedFrameModes {
    /// Oscillatory modes, sorted by natural frequency.
    pub modes: Vec<FixedFrameMode>,
    /// Non-oscillatory modes (inflow, ...), from `rotorsid-ident`.
    pub real_modes: Vec<RealMode>,
}

/// Backward and forward energies `|a − ib|²/4`, `|a + ib|²/4` of a cyclic pair.
fn cyclic_energies(a: C64, b: C64) -> (f64, f64) {
    let ib = C64::new(-b.im, b.re);
    ((a - ib).norm_sqr() / 4.0, (a + ib).norm_sqr() / 4.0)
}

/// Energies of one blade DOF group's multi-blade components in a shape.
fn group_energy(shape: &[C64], part: &BladePartition, offset: usize, dof: usize) -> [f64; 4] {
    let nb = part.n_blades();
    let mut e = [0.0; 4]; // collective, backward, forward, differential
    let z = |m: usize| shape[offset + part.index(m, dof)];
    for m in 0..nb {
        match Harmonic::of_slot(m, nb) {
            Harmonic::Collective => e[0] += z(m).norm_sqr(),
            Harmonic::Differential => e[3] += z(m).norm_sqr(),
            Harmonic::Sin(_) => {}
            Harmonic::Cos(_) => {
                let (bw, fw) = cyclic_energies(z(m), z(m + 1));
                e[1] += bw;
                e[2] += fw;
            }
        }
    }
    e
}

/// The dominant class of the energies `[collective, BW, FW, differential]`
/// (ties to the earlier class), harmonic resolved from the shape.
fn dominant_whirl(
    shape: &[C64],
    part: &BladePartition,
    offset: usize,
    dof: usize,
    e: [f64; 4],
) -> Whirl {
    let nb = part.n_blades();
    let mut best = (Whirl::Collective, e[0]);
    if e[3] > best.1 {
        best = (Whirl::Differential, e[3]);
    }
    let z = |m: usize| shape[offset + part.index(m, dof)];
    for m in 0..nb {
        if let Harmonic::Cos(h) = Harmonic::of_slot(m, nb) {
            let (bw, fw) = cyclic_energies(z(m), z(m + 1));
            if bw > best.1 {
                best = (Whirl::Backward(h), bw);
            }
            if fw > best.1 {
                best = (Whirl::Forward(h), fw);
            }
        }
    }
    best.0
}

/// Modes of a fixed-frame state matrix (`A_NR` or the average `Ā`, state
/// `[q, q̇, w]` in multi-blade coordinates) with labels and whirl.
///
/// Errors: a name list of the wrong length ([`Error::LabelCount`]), a fixed
/// group naming a blade or out-of-range state, a failed eigendecomposition.
pub fn fixed_frame_modes(
    layout: &StateLayout,
    a_nr: MatRef<'_, f64>,
    labels: &LabelParams,
) -> Result<FixedFrameModes, Error> {
    let (q, w) = (layout.q(), layout.w());
    let n = layout.n_states();
    if labels.q_dof_names.len() != q.n_blade_dofs() {
        return Err(Error::LabelCount {
            what: "q_dof_names",
            expected: q.n_blade_dofs(),
            found: labels.q_dof_names.len(),
        });
    }
    if labels.w_dof_names.len() != w.n_blade_dofs() {
        return Err(Error::LabelCount {
            what: "w_dof_names",
            expected: w.n_blade_dofs(),
            found: labels.w_dof_names.len(),
        });
    }
    let w0 = 2 * q.len();
    let is_blade_state = |i: usize| -> bool {
        if i < q.len() {
            !q.fixed().contains(&i)
        } else if i >= w0 {
            !w.fixed().contains(&(i - w0))
        } else {
            false
        }
    };
    for g in &labels.fixed_groups {
        if let Some(&i) = g.states.iter().find(|&&i| i >= n || is_blade_state(i)) {
            return Err(Error::FixedGroup {
                group: g.name.clone(),
                state: i,
            });
        }
    }
    let params = ModalParams {
        state_names: Vec::new(),
        displacements: if q.is_empty() {
            None
        } else {
            Some((0..q.len()).collect())
        },
        groups: Vec::new(),
        real_tolerance: labels.real_tolerance,
    };
    let modal = modal_analysis(a_nr, &params)?;
    let modes = modal
        .modes
        .into_iter()
        .map(|mode| label_mode(layout, labels, mode))
        .collect();
    Ok(FixedFrameModes {
        modes,
        real_modes: modal.real_modes,
    })
}

fn label_mode(layout: &StateLayout, labels: &LabelParams, mode: Mode) -> FixedFrameMode {
    let (q, w) = (layout.q(), layout.w());
    let w0 = 2 * q.len();
    let l = label_shape(
        &mode.shape,
        &[(q, 0, &labels.q_dof_names), (w, w0, &labels.w_dof_names)],
        &labels.fixed_groups,
        &mode.label,
    );
    FixedFrameMode {
        mode,
        label: l.label,
        whirl: l.whirl,
        whirl_direction: l.whirl_direction,
        participation: l.participation,
    }
}

/// The whirl label of one shape over multi-blade coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeLabel {
    /// The dominant blade DOF and its whirl ("flap BW"), or the dominant
    /// fixed group's name.
    pub label: String,
    /// Whirl class of the dominant participant.
    pub whirl: Whirl,
    /// `(E_FW − E_BW) / E_blades` (see [`FixedFrameMode::whirl_direction`]).
    pub whirl_direction: f64,
    /// Participation of every blade DOF and fixed group.
    pub participation: Vec<Participation>,
}

/// Label `shape` (multi-blade coordinates, the phase of `e^{λt}` with
/// `Im λ > 0`): per partition `(part, offset, names)` the energies of each
/// blade DOF's collective and cyclic parts, per fixed group its energy, and
/// the dominant one; `fallback` when there is no participant at all.
pub(crate) fn label_shape(
    shape: &[C64],
    parts: &[(&BladePartition, usize, &Vec<String>)],
    fixed_groups: &[Group],
    fallback: &str,
) -> ShapeLabel {
    let mut raw: Vec<(String, bool, [f64; 4], Whirl)> = Vec::new();
    for &(part, offset, names) in parts {
        for (dof, name) in names.iter().enumerate() {
            let e = group_energy(shape, part, offset, dof);
            let whirl = dominant_whirl(shape, part, offset, dof, e);
            raw.push((name.clone(), false, e, whirl));
        }
    }
    for g in fixed_groups {
        let e: f64 = g.states.iter().map(|&i| shape[i].norm_sqr()).sum();
        raw.push((g.name.clone(), true, [e, 0.0, 0.0, 0.0], Whirl::FixedFrame));
    }
    let total: f64 = raw.iter().map(|r| r.2.iter().sum::<f64>()).sum();
    let frac = |v: f64| if total > 0.0 { v / total } else { 0.0 };
    let participation: Vec<Participation> = raw
        .into_iter()
        .map(|(name, fixed_frame, e, whirl)| Participation {
            name,
            fixed_frame,
            share: frac(e.iter().sum()),
            collective: if fixed_frame { 0.0 } else { frac(e[0]) },
            backward: frac(e[1]),
            forward: frac(e[2]),
            differential: frac(e[3]),
            whirl,
        })
        .collect();
    let (fw, bw, blades) = participation
        .iter()
        .filter(|p| !p.fixed_frame)
        .fold((0.0, 0.0, 0.0), |(f, b, e), p| {
            (f + p.forward, b + p.backward, e + p.share)
        });
    let whirl_direction = if blades > 0.0 {
        (fw - bw) / blades
    } else {
        0.0
    };
    let dominant = participation
        .iter()
        .enumerate()
        .max_by(|(i, a), (j, b)| a.share.total_cmp(&b.share).then(j.cmp(i)));
    let (label, whirl) = match dominant {
        Some((_, p)) if p.fixed_frame => (p.name.clone(), Whirl::FixedFrame),
        Some((_, p)) => (format!("{} {}", p.name, p.whirl.tag()), p.whirl),
        None => (fallback.to_string(), Whirl::FixedFrame),
    };
    ShapeLabel {
        label,
        whirl,
        whirl_direction,
        participation,
    }
}
