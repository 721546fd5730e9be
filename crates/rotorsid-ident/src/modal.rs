//! Modal analysis of any continuous-time state matrix; MAC and optimal (Hungarian) mode pairing.
//!
//! For an eigenvalue `λ = σ + iω_d` of `A_c`: natural frequency
//! `f = |λ|/2π` [Hz], damped frequency `f_d = ω_d/2π` [Hz], damping ratio
//! `ζ = −σ/|λ|`. Conjugate pairs are reported once (`ω_d > 0`), sorted by
//! `f`; real eigenvalues are non-oscillatory modes, listed apart.

use faer::{Mat, MatRef};
use serde::{Deserialize, Serialize};

use crate::{C64, Error};

/// A named group of states (e.g. `flap` = the flap hinge angles).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Group {
    /// Group name (used as the mode label).
    pub name: String,
    /// State indices in the group.
    pub states: Vec<usize>,
}

/// What the modal analysis needs to know about the states.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalParams {
    /// State names (for labels without groups); may be empty.
    pub state_names: Vec<String>,
    /// The displacement states (the shape is normalized on these); `None`:
    /// every state.
    pub displacements: Option<Vec<usize>>,
    /// Channel groups for the labels and participation fractions.
    pub groups: Vec<Group>,
    /// An eigenvalue is real when `|Im λ| ≤ real_tolerance · |λ|` (e.g. 1e-9).
    pub real_tolerance: f64,
}

impl ModalParams {
    /// Named states, all treated as displacements, no groups, real tolerance 1e-9.
    pub fn named(state_names: Vec<String>) -> Self {
        ModalParams {
            state_names,
            displacements: None,
            groups: Vec::new(),
            real_tolerance: 1e-9,
        }
    }
}

/// One oscillatory mode (a conjugate pair, reported once).
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Continuous eigenvalue `σ + iω_d` [1/s], `ω_d > 0`.
    pub eigenvalue: C64,
    /// Natural frequency `|λ|/2π` [Hz].
    pub frequency_hz: f64,
    /// Damped frequency `ω_d/2π` [Hz].
    pub damped_frequency_hz: f64,
    /// Damping ratio `−σ/|λ|` (a fraction; negative = unstable).
    pub damping_ratio: f64,
    /// Mode shape, normalized so that its largest displacement entry is 1 at
    /// zero phase (its largest entry, if the displacement part vanishes).
    pub shape: Vec<C64>,
    /// Index of that largest displacement entry.
    pub dominant_state: usize,
    /// Dominant group name (or the dominant state's name without groups).
    pub label: String,
    /// Participation fraction of each group, Σ_{i∈g}|φ_i|² / Σ_{i∈any group}|φ_i|².
    pub participation: Vec<(String, f64)>,
}

/// One non-oscillatory (real) mode, e.g. an inflow-state mode.
#[derive(Debug, Clone, PartialEq)]
pub struct RealMode {
    /// Continuous eigenvalue [1/s].
    pub eigenvalue: f64,
    /// Mode shape (real), largest displacement entry 1.
    pub shape: Vec<f64>,
    /// Index of that entry.
    pub dominant_state: usize,
    /// Dominant group (or state) name.
    pub label: String,
    /// Participation fraction of each group.
    pub participation: Vec<(String, f64)>,
}

/// The modes of a state matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalAnalysis {
    /// Oscillatory modes, sorted by natural frequency.
    pub modes: Vec<Mode>,
    /// Real modes, sorted by |λ|.
    pub real_modes: Vec<RealMode>,
}

/// Modal analysis of a continuous-time state matrix `A_c` [1/s] (any source:
/// identified, or an exact Jacobian).
pub fn modal_analysis(a_c: MatRef<'_, f64>, params: &ModalParams) -> Result<ModalAnalysis, Error> {
    let n = a_c.nrows();
    assert_eq!(n, a_c.ncols(), "modal_analysis: A_c must be square");
    let evd = a_c.eigen().map_err(|_| Error::NoConvergence {
        what: "eigendecomposition of A_c",
    })?;
    let lambda: Vec<C64> = (0..n).map(|i| evd.S().column_vector()[i]).collect();
    modes_from_eigen(&lambda, evd.U(), params)
}

/// Modal analysis from a known eigendecomposition (eigenvalues [1/s] and
/// eigenvector columns, `n_states × n_eigenvalues`), e.g. the one the ZOH
/// conversion already computed.
pub fn modes_from_eigen(
    eigenvalues: &[C64],
    eigenvectors: MatRef<'_, C64>,
    params: &ModalParams,
) -> Result<ModalAnalysis, Error> {
    let n = eigenvectors.nrows();
    assert_eq!(
        eigenvectors.ncols(),
        eigenvalues.len(),
        "modes_from_eigen: one eigenvector column per eigenvalue"
    );
    for g in &params.groups {
        if let Some(&i) = g.states.iter().find(|&&i| i >= n) {
            return Err(Error::Invalid(format!(
                "group `{}` names state {i} of {n}",
                g.name
            )));
        }
    }
    let disp: Vec<usize> = match &params.displacements {
        Some(d) => {
            if let Some(&i) = d.iter().find(|&&i| i >= n) {
                return Err(Error::Invalid(format!("displacement state {i} of {n}")));
            }
            if d.is_empty() {
                (0..n).collect()
            } else {
                d.clone()
            }
        }
        None => (0..n).collect(),
    };
    let mut modes = Vec::new();
    let mut real_modes = Vec::new();
    for (k, &l) in eigenvalues.iter().enumerate() {
        let mag = l.norm();
        let is_real = l.im.abs() <= params.real_tolerance * mag;
        if !is_real && l.im < 0.0 {
            continue; // the conjugate partner is reported
        }
        let phi: Vec<C64> = (0..n).map(|i| eigenvectors[(i, k)]).collect();
        let largest = |set: &mut dyn Iterator<Item = usize>| {
            set.max_by(|&a, &b| phi[a].norm().total_cmp(&phi[b].norm()).then(b.cmp(&a)))
                .unwrap_or(0)
        };
        let overall = largest(&mut (0..n));
        let mut dominant_state = largest(&mut disp.iter().copied());
        // A mode without displacement part (e.g. a pure inflow mode) is
        // normalized on its largest entry.
        if phi[dominant_state].norm() <= 1e-9 * phi[overall].norm() {
            dominant_state = overall;
        }
        let pivot = phi[dominant_state];
        let shape: Vec<C64> = if pivot.norm() > 0.0 {
            phi.iter().map(|&v| v / pivot).collect()
        } else {
            phi.clone()
        };
        let (label, participation) = label_of(&shape, dominant_state, params);
        if is_real {
            real_modes.push(RealMode {
                eigenvalue: l.re,
                shape: shape.iter().map(|v| v.re).collect(),
                dominant_state,
                label,
                participation,
            });
        } else {
            modes.push(Mode {
                eigenvalue: l,
                frequency_hz: mag / (2.0 * std::f64::consts::PI),
                damped_frequency_hz: l.im / (2.0 * std::f64::consts::PI),
                damping_ratio: -l.re / mag,
                shape,
                dominant_state,
                label,
                participation,
            });
        }
    }
    modes.sort_by(|a, b| {
        a.frequency_hz
            .total_cmp(&b.frequency_hz)
            .then(a.damping_ratio.total_cmp(&b.damping_ratio))
    });
    real_modes.sort_by(|a, b| a.eigenvalue.abs().total_cmp(&b.eigenvalue.abs()));
    Ok(ModalAnalysis { modes, real_modes })
}

fn label_of(
    shape: &[C64],
    dominant_state: usize,
    params: &ModalParams,
) -> (String, Vec<(String, f64)>) {
    if params.groups.is_empty() {
        let name = params
            .state_names
            .get(dominant_state)
            .cloned()
            .unwrap_or_else(|| format!("x{dominant_state}"));
        return (name, Vec::new());
    }
    let energy: Vec<f64> = params
        .groups
        .iter()
        .map(|g| g.states.iter().map(|&i| shape[i].norm_sqr()).sum())
        .collect();
    let total: f64 = energy.iter().sum();
    let participation: Vec<(String, f64)> = params
        .groups
        .iter()
        .zip(&energy)
        .map(|(g, &e)| (g.name.clone(), if total > 0.0 { e / total } else { 0.0 }))
        .collect();
    let best = participation
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.1.total_cmp(&b.1.1).then(b.0.cmp(&a.0)))
        .map(|(_, p)| p.0.clone())
        .unwrap_or_default();
    (best, participation)
}

/// Modal Assurance Criterion `|φᴴψ|² / ((φᴴφ)(ψᴴψ))` ∈ [0, 1].
pub fn mac(phi: &[C64], psi: &[C64]) -> f64 {
    assert_eq!(phi.len(), psi.len(), "mac: shapes of different length");
    let mut dot = C64::new(0.0, 0.0);
    let mut nphi = 0.0;
    let mut npsi = 0.0;
    for (a, b) in phi.iter().zip(psi) {
        dot += a.conj() * b;
        nphi += a.norm_sqr();
        npsi += b.norm_sqr();
    }
    if nphi == 0.0 || npsi == 0.0 {
        return 0.0;
    }
    dot.norm_sqr() / (nphi * npsi)
}

/// MAC between every shape of `a` (rows) and every shape of `b` (columns).
pub fn mac_matrix<A: AsRef<[C64]>, B: AsRef<[C64]>>(a: &[A], b: &[B]) -> Mat<f64> {
    Mat::<f64>::from_fn(a.len(), b.len(), |i, j| mac(a[i].as_ref(), b[j].as_ref()))
}

/// Optimal assignment (Hungarian algorithm, O(n²m)) of the rows of a cost
/// matrix to distinct columns, minimising the total cost. Returns for each
/// row its column, or `None` when there are more rows than columns and the
/// row is left out.
pub fn hungarian(cost: MatRef<'_, f64>) -> Vec<Option<usize>> {
    let (rows, cols) = (cost.nrows(), cost.ncols());
    assert!(
        (0..rows).all(|i| (0..cols).all(|j| cost[(i, j)].is_finite())),
        "hungarian: non-finite cost"
    );
    if rows > cols {
        let t = hungarian(cost.transpose());
        let mut out = vec![None; rows];
        for (j, i) in t.into_iter().enumerate() {
            if let Some(i) = i {
                out[i] = Some(j);
            }
        }
        return out;
    }
    // Shortest augmenting paths with potentials (1-based, row 0 / col 0 are sentinels).
    let (n, m) = (rows, cols);
    let mut u = vec![0.0; n + 1];
    let mut v = vec![0.0; m + 1];
    let mut p = vec![0usize; m + 1];
    let mut way = vec![0usize; m + 1];
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![f64::INFINITY; m + 1];
        let mut used = vec![false; m + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = f64::INFINITY;
            let mut j1 = 0;
            for j in 1..=m {
                if !used[j] {
                    let cur = cost[(i0 - 1, j - 1)] - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=m {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut out = vec![None; n];
    for j in 1..=m {
        if p[j] != 0 {
            out[p[j] - 1] = Some(j - 1);
        }
    }
    out
}

/// Knobs of mode pairing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairParams {
    /// Weight of the relative frequency difference in the cost
    /// `(1 − MAC) + w |f_a − f_b| / max(f_a, f_b)` (e.g. 1).
    pub frequency_weight: f64,
}

/// One pair of modes from two sets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModePair {
    /// Index in the first set.
    pub a: usize,
    /// Index in the second set.
    pub b: usize,
    /// MAC of the two shapes.
    pub mac: f64,
    /// Relative frequency difference `(f_b − f_a)/f_a`.
    pub frequency_difference: f64,
}

/// Pair two mode sets (identified vs exact, one wind speed vs the next) by
/// MAC and frequency with an optimal assignment; `min(len a, len b)` pairs,
/// sorted by `a`.
pub fn pair_modes(a: &[Mode], b: &[Mode], params: &PairParams) -> Vec<ModePair> {
    let cost = Mat::<f64>::from_fn(a.len(), b.len(), |i, j| {
        let (fa, fb) = (a[i].frequency_hz, b[j].frequency_hz);
        let df = (fa - fb).abs() / fa.max(fb).max(f64::MIN_POSITIVE);
        (1.0 - mac(&a[i].shape, &b[j].shape)) + params.frequency_weight * df
    });
    hungarian(cost.as_ref())
        .into_iter()
        .enumerate()
        .filter_map(|(i, j)| {
            j.map(|j| ModePair {
                a: i,
                b: j,
                mac: mac(&a[i].shape, &b[j].shape),
                frequency_difference: (b[j].frequency_hz - a[i].frequency_hz) / a[i].frequency_hz,
            })
        })
        .collect()
}
