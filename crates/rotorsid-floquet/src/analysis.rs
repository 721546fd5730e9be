//! Floquet analysis: multipliers, exponents, principal frequencies by harmonic content, stability.
//!
//! From the state-transition matrices `Φ(k)` of a discrete periodic system
//! (sample interval `Δt`, period `T = N Δt`, rotor frequency `Ω = 2π/T`):
//!
//! * multipliers `μ_j`, eigenvectors `v_j` of the monodromy `Φ(N)`;
//! * characteristic exponents `η_j = ln μ_j / T` (principal branch,
//!   `|Im η| ≤ Ω/2`): the imaginary part is defined only modulo `Ω`;
//! * the periodic mode shape `p_j(k) = e^{−η_j t_k} Φ(k) v_j`, periodic
//!   with period `N` because `Φ(N) v_j = μ_j v_j = e^{η_j T} v_j`;
//! * its Fourier harmonics `P_j,h = (1/N) Σ_k p_j(k) e^{−i h Ω t_k}`, so that the
//!   free response is `x(t) = Σ_h P_j,h e^{(η_j + i h Ω) t}`: harmonic `h`
//!   vibrates at `Im η_j + h Ω`. The principal harmonic is the one with the
//!   largest energy `Σ_i |P_ij,h|²`, and the principal exponent is
//!   `λ_j = η_j + i h* Ω` (Skjoldan & Hansen 2009; Bottasso & Cacciola 2015).

use faer::{Accum, Mat, Par, c64};

use crate::Error;
use crate::dft::Dft;
use crate::monodromy::transition_matrices;

/// Knobs of [`floquet_analysis`]; no silent defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct FloquetParams {
    /// Harmonics `h = −n_harmonics ..= n_harmonics` are listed in each mode's
    /// [`FloquetMode::harmonic_participation`] (the dominant harmonic is
    /// searched among all `N` of them regardless).
    pub n_harmonics: usize,
    /// `|1 − ρ|` at most this gives the verdict [`Verdict::Marginal`].
    pub marginal_tolerance: f64,
    /// Keep each mode's periodic shape `p_j(k)` at every azimuth step (for plotting).
    pub keep_periodic_shapes: bool,
}

/// Stability verdict from the spectral radius `ρ` of the monodromy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// `ρ < 1 − marginal_tolerance`: every perturbation decays.
    Stable,
    /// `|1 − ρ| ≤ marginal_tolerance`: on the boundary within the tolerance.
    Marginal,
    /// `ρ > 1 + marginal_tolerance`: some perturbation grows.
    Unstable,
}

/// One Floquet mode. A complex-conjugate pair of multipliers is one mode,
/// represented by the member with the positive principal frequency.
#[derive(Debug, Clone)]
pub struct FloquetMode {
    /// Floquet multiplier `μ` (eigenvalue of the monodromy).
    pub multiplier: c64,
    /// Characteristic exponent on the principal branch, `ln μ / T` [1/s].
    pub exponent: c64,
    /// The harmonic `h*` whose energy dominates the periodic mode shape.
    pub dominant_harmonic: i64,
    /// Principal exponent `λ = η + i h* Ω` [1/s].
    pub principal_exponent: c64,
    /// Principal frequency `Im λ / 2π` [Hz] (≥ 0 for the representative of a pair).
    pub frequency_hz: f64,
    /// Damping ratio `−Re λ / |λ|` (a fraction); 0 when `λ = 0`.
    pub damping_ratio: f64,
    /// `true` when the multiplier is complex and stands for a conjugate pair.
    pub is_pair: bool,
    /// Harmonics listed in `harmonic_participation` (`−H..=H`).
    pub harmonics: Vec<i64>,
    /// Fraction of the periodic shape's energy in each of `harmonics`.
    pub harmonic_participation: Vec<f64>,
    /// Fraction of the energy in the dominant harmonic.
    pub dominant_participation: f64,
    /// Eigenvector `v = p(0)` normalized so that its largest entry is 1 at zero phase.
    pub eigenvector: Vec<c64>,
    /// Periodic shape `p(k)` for `k = 0..N` (sample-major, `N × n`), same
    /// normalization; empty unless `keep_periodic_shapes`.
    pub periodic_shape: Vec<c64>,
}

/// The result of a Floquet analysis.
#[derive(Debug, Clone)]
pub struct FloquetAnalysis {
    /// Samples per period `N`.
    pub period_samples: usize,
    /// Sample interval `Δt` [s].
    pub dt: f64,
    /// Period `T = N Δt` [s].
    pub period: f64,
    /// Rotor frequency `Ω = 2π / T` [rad/s].
    pub rotor_frequency: f64,
    /// The monodromy `Φ = A_{N−1} ··· A_0`.
    pub monodromy: Mat<f64>,
    /// All `n` multipliers, sorted by decreasing modulus (then by argument).
    pub multipliers: Vec<c64>,
    /// Spectral radius `ρ = max |μ|`.
    pub spectral_radius: f64,
    /// Stability margin `1 − ρ` (positive when stable).
    pub margin: f64,
    /// `ρ < 1`.
    pub stable: bool,
    /// Verdict with the caller's marginal tolerance.
    pub verdict: Verdict,
    /// Modes (one per conjugate pair, one per real multiplier), sorted by
    /// principal frequency, then by decreasing multiplier modulus.
    pub modes: Vec<FloquetMode>,
}

/// Relative tolerance below which two harmonic energies count as a tie (a
/// real eigenvector has exactly mirrored harmonics `±h`; round-off splits
/// them at ~1e-15). Ties go to the non-negative principal frequency of
/// smallest magnitude.
const TIE: f64 = 1e-9;

/// Floquet analysis of the discrete periodic system `x(k+1) = A_k x(k)`
/// sampled every `dt` seconds (`a_k.len() = N` samples per period).
///
/// Errors: an empty or inconsistent sequence, a non-finite entry, a failed
/// eigendecomposition, a zero multiplier (a singular `A_k`: no exponent).
pub fn floquet_analysis(
    a_k: &[Mat<f64>],
    dt: f64,
    params: &FloquetParams,
) -> Result<FloquetAnalysis, Error> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::InvalidParams(format!(
            "dt = {dt} must be finite and > 0"
        )));
    }
    let phi = transition_matrices(a_k)?;
    let n_per = a_k.len();
    let n = a_k[0].nrows();
    let period = n_per as f64 * dt;
    let omega = 2.0 * std::f64::consts::PI / period;
    let monodromy = phi[n_per].clone();

    let eig = monodromy.eigen().map_err(|e| Error::EigenFailed {
        reason: format!("{e:?}"),
    })?;
    let mu: Vec<c64> = (0..n).map(|j| eig.S()[j]).collect();
    let v = eig.U().to_owned();
    let phi_norm = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .fold(0.0f64, |m, (i, j)| m.max(monodromy[(i, j)].abs()));
    for (j, m) in mu.iter().enumerate() {
        if !(m.norm() > 1e-300 * phi_norm.max(1.0)) || !m.re.is_finite() || !m.im.is_finite() {
            return Err(Error::ZeroMultiplier {
                index: j,
                modulus: m.norm(),
            });
        }
    }
    // An N-sample period resolves N harmonics; more would only list aliases
    // (and an absurd count would allocate without bound).
    if params.n_harmonics > n_per {
        return Err(Error::InvalidParams(format!(
            "n_harmonics = {} exceeds the {n_per} samples per period",
            params.n_harmonics
        )));
    }
    let eta: Vec<c64> = mu
        .iter()
        .map(|m| c64::new(m.norm().ln(), m.im.atan2(m.re)) / period)
        .collect();

    // Periodic shapes p_j(k) = e^{−η_j t_k} Φ(k) v_j, gathered per (mode, state) for the DFT.
    // shapes[(j * n + i) * N + k]
    let mut shapes = vec![c64::new(0.0, 0.0); n * n * n_per];
    let mut xk = Mat::<c64>::zeros(n, n);
    for k in 0..n_per {
        let phik = Mat::<c64>::from_fn(n, n, |i, j| c64::new(phi[k][(i, j)], 0.0));
        faer::linalg::matmul::matmul(
            &mut xk,
            Accum::Replace,
            &phik,
            &v,
            c64::new(1.0, 0.0),
            Par::Seq,
        );
        let t = k as f64 * dt;
        for j in 0..n {
            let decay = (-eta[j] * t).exp();
            for i in 0..n {
                shapes[(j * n + i) * n_per + k] = xk[(i, j)] * decay;
            }
        }
    }

    let mut dft = Dft::new(n_per);
    let mut spectrum = vec![c64::new(0.0, 0.0); n_per];
    let mut energy = vec![0.0f64; n_per];
    let mut modes = Vec::with_capacity(n);
    let real_tol = 1e-10;
    for j in 0..n {
        energy.iter_mut().for_each(|e| *e = 0.0);
        for i in 0..n {
            spectrum.copy_from_slice(&shapes[(j * n + i) * n_per..(j * n + i + 1) * n_per]);
            dft.forward(&mut spectrum);
            for (e, s) in energy.iter_mut().zip(&spectrum) {
                *e += s.norm_sqr();
            }
        }
        let total: f64 = energy.iter().sum();
        let e_max = energy.iter().fold(0.0f64, |m, &e| m.max(e));
        // Dominant harmonic: largest energy; near-ties to the smallest |frequency|, then ≥ 0.
        let harmonic_of = |bin: usize| -> i64 {
            if 2 * bin <= n_per {
                bin as i64
            } else {
                bin as i64 - n_per as i64
            }
        };
        let mut best: Option<(i64, f64)> = None;
        for (bin, &e) in energy.iter().enumerate() {
            if e < (1.0 - TIE) * e_max {
                continue;
            }
            let h = harmonic_of(bin);
            let f = eta[j].im + h as f64 * omega;
            let better = match best {
                None => true,
                Some((_, fb)) => {
                    let (a, b) = (f.abs(), fb.abs());
                    if (a - b).abs() > TIE * omega {
                        a < b
                    } else {
                        f > fb
                    }
                }
            };
            if better {
                best = Some((h, f));
            }
        }
        let (h_star, _) = best.expect("energy has at least one bin");
        let principal = eta[j] + c64::new(0.0, h_star as f64 * omega);
        let is_pair = mu[j].im.abs() > real_tol * mu[j].norm();
        let damping_ratio = if principal.norm() > 0.0 {
            -principal.re / principal.norm()
        } else {
            0.0
        };
        // Each DFT bin is one harmonic (the Nyquist bin of an even N is +N/2);
        // harmonics beyond the sampled range carry no energy.
        let share = |h: i64| -> f64 {
            let bin = h.rem_euclid(n_per as i64) as usize;
            if total > 0.0 && harmonic_of(bin) == h {
                energy[bin] / total
            } else {
                0.0
            }
        };
        let hmax = params.n_harmonics as i64;
        let harmonics: Vec<i64> = (-hmax..=hmax).collect();
        let harmonic_participation = harmonics.iter().map(|&h| share(h)).collect();

        // Normalize: the largest entry of v = p(0) becomes 1 at zero phase.
        let col: Vec<c64> = (0..n).map(|i| shapes[(j * n + i) * n_per]).collect();
        let big =
            col.iter().copied().fold(
                c64::new(0.0, 0.0),
                |m, c| if c.norm() > m.norm() { c } else { m },
            );
        let scale = if big.norm() > 0.0 {
            c64::new(1.0, 0.0) / big
        } else {
            c64::new(1.0, 0.0)
        };
        let eigenvector = col.iter().map(|c| c * scale).collect();
        let periodic_shape = if params.keep_periodic_shapes {
            let mut out = vec![c64::new(0.0, 0.0); n_per * n];
            for k in 0..n_per {
                for i in 0..n {
                    out[k * n + i] = shapes[(j * n + i) * n_per + k] * scale;
                }
            }
            out
        } else {
            Vec::new()
        };
        modes.push(FloquetMode {
            multiplier: mu[j],
            exponent: eta[j],
            dominant_harmonic: h_star,
            principal_exponent: principal,
            frequency_hz: principal.im / (2.0 * std::f64::consts::PI),
            damping_ratio,
            is_pair,
            harmonics,
            harmonic_participation,
            dominant_participation: share(h_star),
            eigenvector,
            periodic_shape,
        });
    }
    // One representative per conjugate pair: the member with positive principal frequency.
    modes.retain(|m| !m.is_pair || m.frequency_hz > 0.0);
    modes.sort_by(|a, b| {
        a.frequency_hz
            .total_cmp(&b.frequency_hz)
            .then(b.multiplier.norm().total_cmp(&a.multiplier.norm()))
    });

    let mut multipliers = mu;
    multipliers.sort_by(|a, b| {
        b.norm()
            .total_cmp(&a.norm())
            .then(a.im.atan2(a.re).total_cmp(&b.im.atan2(b.re)))
    });
    let spectral_radius = multipliers.first().map_or(0.0, |m| m.norm());
    let margin = 1.0 - spectral_radius;
    let verdict = if margin.abs() <= params.marginal_tolerance {
        Verdict::Marginal
    } else if margin > 0.0 {
        Verdict::Stable
    } else {
        Verdict::Unstable
    };
    Ok(FloquetAnalysis {
        period_samples: n_per,
        dt,
        period,
        rotor_frequency: omega,
        monodromy,
        multipliers,
        spectral_radius,
        margin,
        stable: spectral_radius < 1.0,
        verdict,
        modes,
    })
}

/// The largest distance from each multiplier of `a` to its nearest in `b`
/// (an order-free comparison of two spectra, e.g. identified against exact
/// multipliers); 0 when `a` is empty.
pub fn multiplier_distance(a: &[c64], b: &[c64]) -> f64 {
    a.iter()
        .map(|x| {
            b.iter()
                .map(|y| (x - y).norm())
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}
