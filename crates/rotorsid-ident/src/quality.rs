//! A quality verdict on every identified mode, from the data alone and,
//! where an exact model exists, against it.
//!
//! The numbers behind the verdict, per oscillatory mode of a
//! [`TimeInvariantModel`]:
//!
//! * **participation**: the mode's share of the energy of the model's free
//!   response from each record's initial state, every channel scaled by its
//!   RMS over the records (so radians and radians per second weigh alike):
//!   `E_i = Σ_r |c_ri|² ‖D v_i‖² Σ_{k<N_r} |μ_i|^{2k}` with `c_r = V⁻¹ x_r(0)`,
//!   the share `E_i / Σ_j E_j` over all eigenvalues (a conjugate pair counts
//!   twice). A mode with a share of 1e-4 is fitted to what little of it the
//!   records hold, and whatever else is in the data (non-linear content,
//!   other modes' errors) decides its value.
//! * **σ_f, σ_ζ**: a dependent wild bootstrap of the one-step residuals
//!   `e_k = x_{k+1} − A_d x_k` with the regressors fixed (Shao 2010, *The
//!   dependent wild bootstrap*, JASA 105): each resample is the least
//!   squares of `y*_k = A_d x_k + w_k e_k`, i.e.
//!   `A* = A_d + (Σ_k w_k e_k x_kᵀ)(X Xᵀ)⁻¹`, with a smooth random
//!   multiplier `w_k = cos(πτ/2) s_b + sin(πτ/2) s_{b+1}` between Gaussian
//!   knots `s_b` every `block_len` pairs (τ the position between them, so
//!   `Var w_k = 1` everywhere). The multiplier must be smooth: measurement
//!   noise makes `e_k` nearly a first difference, whose products with a
//!   slowly varying `x_k` cancel between neighbours; a sign flip between
//!   blocks breaks that cancellation and overstated σ 20-fold in the test
//!   with 0.1 % noise. The per-block products are formed once (one pass over
//!   the data), so a resample costs one small eigen-decomposition, not a new
//!   least squares. The
//!   increment is solved by normal equations (equilibrated Cholesky):
//!   their `κ²` loss falls on the increment, not on `A_d`.
//! * **amplitude shift**: the same model re-solved from the first and from
//!   the second half of every record (large against small amplitudes: the
//!   same exact increment, `A_h = A_d + E_h X_hᵀ (X_h X_hᵀ)⁻¹`); a linear
//!   system gives the same mode from both, a non-linear one an
//!   amplitude-dependent one. `Δf/f = (f_early − f_late)/f`,
//!   `Δζ = ζ_early − ζ_late`.
//! * **reference** (optional, [`ModeQuality::with_reference`]): MAC with the
//!   exact mode, `Δf/f` and `Δζ` against it.
//!
//! The verdict ([`Verdict`]) compares these with the accuracy asked for,
//! [`QualityParams::frequency_tolerance`] and
//! [`QualityParams::damping_tolerance`]: `good` when nothing says the mode is
//! outside them, `uncertain` when the data cannot tell (3σ or the amplitude
//! shift beyond the tolerance, a participation below
//! [`QualityParams::min_participation`]), `poor` when the data say it is
//! wrong (one σ or three shifts beyond a tolerance, almost no
//! participation) or the reference comparison fails; the rules are in
//! [`judge`]. Each verdict carries its reasons as sentences.

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::{Accum, Mat, MatRef, Par, Side};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rotorsid_capture::Experiments;

use crate::identify::{modal_params, state_data};
use crate::{C64, Error, IdentParams, ModalParams, Mode, PairParams, TimeInvariantModel};
use crate::{modes_from_eigen, pair_modes};

/// How good an identified mode is.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Nothing says the mode is outside the tolerances.
    Good,
    /// The data cannot tell (too little of the mode in the records, a large
    /// spread or an amplitude-dependent value).
    Uncertain,
    /// The data or the reference say the mode is wrong.
    Poor,
}

impl Verdict {
    /// `good`, `uncertain`, `poor`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Good => "good",
            Verdict::Uncertain => "uncertain",
            Verdict::Poor => "poor",
        }
    }
}

/// Knobs of the quality assessment and its verdict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QualityParams {
    /// Accuracy asked for in frequency, relative [-] (e.g. 0.015).
    pub frequency_tolerance: f64,
    /// Accuracy asked for in damping ratio: `rel · ζ + abs` [-]
    /// (e.g. (0.12, 0.002)).
    pub damping_tolerance: (f64, f64),
    /// Smallest MAC with the reference mode of a good mode (e.g. 0.9).
    pub min_reference_mac: f64,
    /// Participation below which a mode is uncertain (ten times less: poor)
    /// [-] (e.g. 0.01).
    pub min_participation: f64,
    /// Bootstrap resamples (0: no σ).
    pub n_resamples: usize,
    /// Spacing of the bootstrap multiplier's knots [sample pairs] (e.g.
    /// 2000: 1 s at 2 kHz); longer than `1/(ω Δt)` of the slowest mode.
    pub block_len: usize,
    /// Seed of the (ChaCha8) generator of the bootstrap signs.
    pub seed: u64,
    /// How resampled and half-record modes are matched to the nominal ones.
    pub pair: PairParams,
    /// Smallest MAC of a counted match (e.g. 0.8).
    pub min_match_mac: f64,
}

impl QualityParams {
    /// The tolerances of the reference study's comparison (issue 13):
    /// 1.5 % in f, 0.12 ζ + 0.002 in ζ, MAC 0.9; participation 1 %; 100
    /// resamples with knots every 2000 pairs (1 s at 2 kHz); seed 13;
    /// frequency weight 1, match MAC 0.8.
    pub fn standard() -> Self {
        Self {
            frequency_tolerance: 0.015,
            damping_tolerance: (0.12, 0.002),
            min_reference_mac: 0.9,
            min_participation: 0.01,
            n_resamples: 100,
            block_len: 2000,
            seed: 13,
            pair: PairParams {
                frequency_weight: 1.0,
            },
            min_match_mac: 0.8,
        }
    }

    /// The damping tolerance at damping ratio `zeta` [-].
    pub fn damping_tolerance_at(&self, zeta: f64) -> f64 {
        self.damping_tolerance.0 * zeta.abs() + self.damping_tolerance.1
    }
}

/// An identified mode against its exact (reference) mode.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ReferenceComparison {
    /// MAC of the two shapes [-].
    pub mac: f64,
    /// `f_identified / f_reference − 1` [-].
    pub frequency_error: f64,
    /// `ζ_identified − ζ_reference` [-].
    pub damping_error: f64,
    /// The reference frequency [Hz].
    pub reference_frequency_hz: f64,
    /// The reference damping ratio [-].
    pub reference_damping_ratio: f64,
}

/// The numbers behind one mode's verdict, and the verdict.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ModeQuality {
    /// Identified natural frequency [Hz].
    pub frequency_hz: f64,
    /// Identified damping ratio [-].
    pub damping_ratio: f64,
    /// Share of the mode in the free response of the records [-].
    pub participation: f64,
    /// Bootstrap standard deviation of f [Hz] (`None`: fewer than 2 matches).
    pub std_frequency_hz: Option<f64>,
    /// Bootstrap standard deviation of ζ [-].
    pub std_damping_ratio: Option<f64>,
    /// Fraction of the resamples in which the mode was found [-].
    pub matched_fraction: f64,
    /// `(f_early − f_late)/f` from the first and second half of the records
    /// [-] (`None`: not found in a half).
    pub amplitude_shift_frequency: Option<f64>,
    /// `ζ_early − ζ_late` [-].
    pub amplitude_shift_damping: Option<f64>,
    /// Against the exact mode, where one exists.
    pub reference: Option<ReferenceComparison>,
    /// The verdict.
    pub verdict: Verdict,
    /// Why (empty for a good mode).
    pub reasons: Vec<String>,
}

impl ModeQuality {
    /// Add the comparison with the reference mode `reference` (MAC `mac`
    /// of the shapes) and judge again.
    pub fn with_reference(mut self, reference: &Mode, mac: f64, params: &QualityParams) -> Self {
        self.reference = Some(ReferenceComparison {
            mac,
            frequency_error: self.frequency_hz / reference.frequency_hz - 1.0,
            damping_error: self.damping_ratio - reference.damping_ratio,
            reference_frequency_hz: reference.frequency_hz,
            reference_damping_ratio: reference.damping_ratio,
        });
        judge(&mut self, params);
        self
    }
}

/// Set `q.verdict` and `q.reasons` from its numbers:
///
/// * poor: participation below `min_participation / 10`; σ_f above the
///   frequency tolerance or σ_ζ above the damping tolerance (one σ: the
///   value is not known to the accuracy asked); the mode found in fewer than
///   half of the resamples; an amplitude shift above three tolerances; the
///   reference comparison outside the tolerances or below the MAC;
/// * uncertain: participation below `min_participation`; 3σ above a
///   tolerance; found in fewer than 90 % of the resamples; an amplitude
///   shift above one tolerance; no half-record estimate;
/// * good otherwise.
pub fn judge(q: &mut ModeQuality, p: &QualityParams) {
    let tol_f = p.frequency_tolerance * q.frequency_hz;
    let tol_z = p.damping_tolerance_at(q.damping_ratio);
    let mut poor = Vec::new();
    let mut unsure = Vec::new();
    if q.participation < 0.1 * p.min_participation {
        poor.push(format!(
            "participation {:.1e} below {:.0e}",
            q.participation,
            0.1 * p.min_participation
        ));
    } else if q.participation < p.min_participation {
        unsure.push(format!(
            "participation {:.1e} below {:.0e}",
            q.participation, p.min_participation
        ));
    }
    if p.n_resamples > 0 {
        for (what, s, tol) in [
            ("f", q.std_frequency_hz, tol_f),
            ("ζ", q.std_damping_ratio, tol_z),
        ] {
            match s {
                Some(s) if s > tol => {
                    poor.push(format!("σ_{what} {s:.2e} above the tolerance {tol:.2e}"))
                }
                Some(s) if 3.0 * s > tol => unsure.push(format!(
                    "3σ_{what} {:.2e} above the tolerance {tol:.2e}",
                    3.0 * s
                )),
                Some(_) => {}
                None => unsure.push(format!("no bootstrap σ_{what}")),
            }
        }
        if q.matched_fraction < 0.5 {
            poor.push(format!(
                "found in {:.0} % of the resamples",
                100.0 * q.matched_fraction
            ));
        } else if q.matched_fraction < 0.9 {
            unsure.push(format!(
                "found in {:.0} % of the resamples",
                100.0 * q.matched_fraction
            ));
        }
    }
    match (q.amplitude_shift_frequency, q.amplitude_shift_damping) {
        (Some(df), Some(dz)) => {
            let rf = df.abs() * q.frequency_hz / tol_f;
            let rz = dz.abs() / tol_z;
            for (what, r, v) in [("f", rf, df), ("ζ", rz, dz)] {
                let text = format!(
                    "early/late {what} shift {v:+.2e} is {r:.1} tolerances (amplitude-dependent)"
                );
                if r > 3.0 {
                    poor.push(text);
                } else if r > 1.0 {
                    unsure.push(text);
                }
            }
        }
        _ => unsure.push("not found in both halves of the records".into()),
    }
    if let Some(r) = &q.reference {
        let tol_zr = p.damping_tolerance_at(r.reference_damping_ratio);
        if r.frequency_error.abs() > p.frequency_tolerance {
            poor.push(format!(
                "f off the exact by {:+.2} % (tolerance {:.1} %)",
                100.0 * r.frequency_error,
                100.0 * p.frequency_tolerance
            ));
        }
        if r.damping_error.abs() > tol_zr {
            poor.push(format!(
                "ζ off the exact by {:+.4} (tolerance {tol_zr:.4})",
                r.damping_error
            ));
        }
        if r.mac < p.min_reference_mac {
            poor.push(format!(
                "MAC {:.3} with the exact mode below {}",
                r.mac, p.min_reference_mac
            ));
        }
    }
    q.verdict = if !poor.is_empty() {
        Verdict::Poor
    } else if !unsure.is_empty() {
        Verdict::Uncertain
    } else {
        Verdict::Good
    };
    poor.extend(unsure);
    q.reasons = poor;
}

/// Per-block products `Σ_k cos(πτ_k/2) e_k x_kᵀ` and `Σ_k sin(πτ_k/2) e_k x_kᵀ`
/// (τ_k the position in the block, 0..1) of block `knot` of record `record`.
struct Block {
    c: Mat<f64>,
    s: Mat<f64>,
    record: usize,
    knot: usize,
}

fn std_dev(v: &[f64]) -> Option<f64> {
    if v.len() < 2 {
        return None;
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    Some((v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt())
}

/// `(Σ h)(Σ g)⁻¹` by an equilibrated Cholesky of the symmetric `Σ g`.
fn increment(h: &Mat<f64>, g: &Mat<f64>) -> Option<Mat<f64>> {
    let n = g.nrows();
    let d: Vec<f64> = (0..n)
        .map(|i| 1.0 / g[(i, i)].max(f64::MIN_POSITIVE).sqrt())
        .collect();
    let ge = Mat::<f64>::from_fn(n, n, |i, j| d[i] * g[(i, j)] * d[j]);
    let llt = ge.llt(Side::Lower).ok()?;
    // ΔA = H G⁻¹  ⇔  G ΔAᵀ = Hᵀ;  G = D⁻¹ Ge D⁻¹  ⇒  ΔAᵀ = D Ge⁻¹ D Hᵀ
    let rhs = Mat::<f64>::from_fn(n, h.nrows(), |i, j| d[i] * h[(j, i)]);
    let sol = llt.solve(rhs.as_ref());
    let out = Mat::<f64>::from_fn(h.nrows(), n, |i, j| d[j] * sol[(j, i)]);
    (0..out.nrows())
        .all(|i| (0..n).all(|j| out[(i, j)].is_finite()))
        .then_some(out)
}

/// Modes of `a_d + delta` (continuous eigenvalues `ln μ / dt`).
fn modes_of(
    a_d: MatRef<'_, f64>,
    delta: &Mat<f64>,
    dt: f64,
    mp: &ModalParams,
) -> Option<Vec<Mode>> {
    let a = Mat::<f64>::from_fn(a_d.nrows(), a_d.ncols(), |i, j| a_d[(i, j)] + delta[(i, j)]);
    let evd = a.eigen().ok()?;
    let n = a.nrows();
    let lambda: Vec<C64> = (0..n)
        .map(|i| {
            let l = evd.S().column_vector()[i];
            C64::new(l.norm().ln() / dt, l.im.atan2(l.re) / dt)
        })
        .collect();
    modes_from_eigen(&lambda, evd.U(), mp).ok().map(|m| m.modes)
}

/// Assess every oscillatory mode of `model` (identified from `experiments`
/// with `params`) from the data alone: participation, bootstrap σ, the
/// early/late amplitude shift, and the verdict. One entry per
/// `model.modal.modes`, in that order. Deterministic for a given seed.
pub fn assess_modes(
    experiments: &Experiments,
    model: &TimeInvariantModel,
    params: &IdentParams,
    quality: &QualityParams,
) -> Result<Vec<ModeQuality>, Error> {
    let n = model.states.len();
    if model.lsq.rank < n {
        return Err(Error::Invalid(format!(
            "quality of a rank-{} model of {n} states: the bootstrap needs the full rank",
            model.lsq.rank
        )));
    }
    assert!(
        quality.block_len >= 1,
        "assess_modes: block_len must be >= 1"
    );
    let states: Vec<&str> = model.states.iter().map(String::as_str).collect();
    let mp = modal_params(&model.states, params)?;
    let data = experiments
        .records()
        .iter()
        .map(|r| state_data(r, &states))
        .collect::<Result<Vec<_>, _>>()?;
    let a_d = model.a_d.as_ref();
    let dt = model.dt;

    // participation: the free response of the model from each record's x(0)
    let evecs = model.continuous.eigenvectors.as_ref();
    let mu = &model.continuous.discrete_eigenvalues;
    let mut rms = vec![0.0; n];
    let mut count = 0usize;
    for d in &data {
        let z = d.mat();
        for k in 0..z.ncols() {
            for (i, r) in rms.iter_mut().enumerate() {
                *r += z[(i, k)] * z[(i, k)];
            }
        }
        count += z.ncols();
    }
    let scale: Vec<f64> = rms
        .iter()
        .map(|&s| {
            let r = (s / count.max(1) as f64).sqrt();
            if r > 0.0 { 1.0 / r } else { 0.0 }
        })
        .collect();
    let lu = evecs.partial_piv_lu();
    let mut energy: Vec<f64> = vec![0.0; mu.len()];
    for d in &data {
        let z = d.mat();
        let x0 = Mat::<C64>::from_fn(n, 1, |i, _| C64::new(z[(i, 0)], 0.0));
        let c = lu.solve(x0.as_ref());
        let len = z.ncols() as i32;
        for (j, e) in energy.iter_mut().enumerate() {
            let norm2: f64 = (0..n).map(|i| (evecs[(i, j)] * scale[i]).norm_sqr()).sum();
            let r2 = mu[j].norm_sqr();
            let geometric = if (r2 - 1.0).abs() < 1e-12 {
                len as f64
            } else {
                (1.0 - r2.powi(len)) / (1.0 - r2)
            };
            *e += c[(j, 0)].norm_sqr() * norm2 * geometric;
        }
    }
    let total: f64 = energy.iter().filter(|e| e.is_finite()).sum();

    // one pass over the data: per half-record E Xᵀ and X Xᵀ (the shift), and
    // per block the multiplier-weighted products (the bootstrap)
    let nb = quality.block_len;
    let mut halves_hg = [
        (Mat::<f64>::zeros(n, n), Mat::<f64>::zeros(n, n)),
        (Mat::<f64>::zeros(n, n), Mat::<f64>::zeros(n, n)),
    ];
    let mut blocks: Vec<Block> = Vec::new();
    let mut e = Mat::<f64>::zeros(n, nb);
    let mut ew = Mat::<f64>::zeros(n, nb);
    for (r, d) in data.iter().enumerate() {
        let z = d.mat();
        let m = z.ncols() - 1;
        let half = m / 2;
        let mut s = 0;
        let mut knot = 0;
        while s < m {
            let len = nb.min(m - s);
            let x = z.subcols(s, len);
            let mut eb = e.as_mut().subcols_mut(0, len);
            eb.copy_from(z.subcols(s + 1, len));
            matmul(eb.as_mut(), Accum::Add, a_d, x, -1.0, Par::Seq);
            // the halves (a block may straddle the middle)
            for (h, (lo, hi)) in [(0usize, (0, half)), (1, (half, m))] {
                let (a0, a1) = (lo.max(s), hi.min(s + len));
                if a0 < a1 {
                    let xs = z.subcols(a0, a1 - a0);
                    let es = eb.as_ref().subcols(a0 - s, a1 - a0);
                    matmul(
                        halves_hg[h].0.as_mut(),
                        Accum::Add,
                        es,
                        xs.transpose(),
                        1.0,
                        Par::Seq,
                    );
                    matmul(
                        halves_hg[h].1.as_mut(),
                        Accum::Add,
                        xs,
                        xs.transpose(),
                        1.0,
                        Par::Seq,
                    );
                }
            }
            // w_k = cos(πτ/2) s_b + sin(πτ/2) s_{b+1}, τ = (k − start)/L
            let mut wsum = [Mat::<f64>::zeros(n, n), Mat::<f64>::zeros(n, n)];
            for (w, trig) in wsum.iter_mut().zip([f64::cos as fn(f64) -> f64, f64::sin]) {
                let mut ewb = ew.as_mut().subcols_mut(0, len);
                for k in 0..len {
                    let c = trig(std::f64::consts::FRAC_PI_2 * k as f64 / nb as f64);
                    for i in 0..n {
                        ewb[(i, k)] = c * eb[(i, k)];
                    }
                }
                matmul(
                    w.as_mut(),
                    Accum::Replace,
                    ewb.as_ref(),
                    x.transpose(),
                    1.0,
                    Par::Seq,
                );
            }
            let [c, sn] = wsum;
            blocks.push(Block {
                c,
                s: sn,
                record: r,
                knot,
            });
            s += len;
            knot += 1;
        }
    }
    let g_all = &halves_hg[0].1 + &halves_hg[1].1;
    let nominal = &model.modal.modes;
    let n_modes = nominal.len();
    let matched = |modes: &[Mode]| -> Vec<Option<usize>> {
        let mut out = vec![None; n_modes];
        for p in pair_modes(nominal, modes, &quality.pair) {
            if p.mac >= quality.min_match_mac {
                out[p.a] = Some(p.b);
            }
        }
        out
    };

    // early against late halves
    let halves: Vec<Vec<Option<(f64, f64)>>> = halves_hg
        .iter()
        .map(
            |(h, g)| match increment(h, g).and_then(|dlt| modes_of(a_d, &dlt, dt, &mp)) {
                Some(ms) => matched(&ms)
                    .into_iter()
                    .map(|o| o.map(|j| (ms[j].frequency_hz, ms[j].damping_ratio)))
                    .collect(),
                None => vec![None; n_modes],
            },
        )
        .collect();

    // dependent wild bootstrap: Gaussian knots, one more than blocks per record
    let mut knots_per_record = vec![0usize; data.len()];
    for b in &blocks {
        knots_per_record[b.record] = knots_per_record[b.record].max(b.knot + 2);
    }
    let offsets: Vec<usize> = knots_per_record
        .iter()
        .scan(0, |acc, &k| {
            let o = *acc;
            *acc += k;
            Some(o)
        })
        .collect();
    let n_knots: usize = knots_per_record.iter().sum();
    let mut freqs = vec![Vec::new(); n_modes];
    let mut damps = vec![Vec::new(); n_modes];
    let mut rng = ChaCha8Rng::seed_from_u64(quality.seed);
    let mut knots = vec![0.0; n_knots];
    for _ in 0..quality.n_resamples {
        for k in knots.iter_mut() {
            // Box–Muller
            let u1: f64 = rng.random::<f64>().max(1e-300);
            let u2: f64 = rng.random();
            *k = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
        }
        let mut h = Mat::<f64>::zeros(n, n);
        for b in &blocks {
            let o = offsets[b.record] + b.knot;
            h += faer::Scale(knots[o]) * &b.c;
            h += faer::Scale(knots[o + 1]) * &b.s;
        }
        let Some(ms) = increment(&h, &g_all).and_then(|dlt| modes_of(a_d, &dlt, dt, &mp)) else {
            continue;
        };
        for (i, o) in matched(&ms).into_iter().enumerate() {
            if let Some(j) = o {
                freqs[i].push(ms[j].frequency_hz);
                damps[i].push(ms[j].damping_ratio);
            }
        }
    }

    let out = nominal
        .iter()
        .enumerate()
        .map(|(i, m)| {
            // the eigen column of this mode and its conjugate
            let col = (0..mu.len())
                .min_by(|&a, &b| {
                    (model.continuous.eigenvalues[a] - m.eigenvalue)
                        .norm()
                        .total_cmp(&(model.continuous.eigenvalues[b] - m.eigenvalue).norm())
                })
                .unwrap_or(0);
            let participation = if total > 0.0 {
                2.0 * energy[col] / total
            } else {
                0.0
            };
            let (shift_f, shift_z) = match (halves[0][i], halves[1][i]) {
                (Some(a), Some(b)) => (Some((a.0 - b.0) / m.frequency_hz), Some(a.1 - b.1)),
                _ => (None, None),
            };
            let mut q = ModeQuality {
                frequency_hz: m.frequency_hz,
                damping_ratio: m.damping_ratio,
                participation,
                std_frequency_hz: std_dev(&freqs[i]),
                std_damping_ratio: std_dev(&damps[i]),
                matched_fraction: if quality.n_resamples > 0 {
                    freqs[i].len() as f64 / quality.n_resamples as f64
                } else {
                    0.0
                },
                amplitude_shift_frequency: shift_f,
                amplitude_shift_damping: shift_z,
                reference: None,
                verdict: Verdict::Good,
                reasons: Vec::new(),
            };
            judge(&mut q, quality);
            q
        })
        .collect();
    Ok(out)
}
