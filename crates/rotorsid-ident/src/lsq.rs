//! The least-squares kernel: `B X ≈ Y` for column-sample matrices, solved stably.
//!
//! `X` (`n × N`) and `Y` (`p × N`) hold one sample per column. The solution
//! minimises `‖B X − Y‖_F`, i.e. the regression `Xᵀ Bᵀ ≈ Yᵀ` with the
//! regressor `Xᵀ` (`N × n`). Every route ends in the same place: an upper
//! triangular `R` with `Xᵀ = Q R` (`Q` orthonormal, never formed) and
//! `F = Qᵀ Yᵀ`; then `Bᵀ = R⁻¹ F` (full rank) or `Bᵀ = V_k Σ_k⁻¹ U_kᵀ F` from
//! the SVD `R = U Σ Vᵀ` truncated to rank `k`. The singular values of `R` are
//! those of `X`.
//!
//! Routes to `R` and `F` ([`LsqMethod`]):
//! * **CholeskyQR2** (the default `Qr` route when `X` is not too
//!   ill-conditioned): `R₀ = chol(X Xᵀ)`, `W = R₀⁻ᵀ X` (a triangular solve of
//!   the data, which is what makes it a QR of the *data* and not the normal
//!   equations), `R₁ = chol(W Wᵀ)`, `R = R₁ R₀`, `F = R₁⁻ᵀ W Yᵀ`. Yamamoto et
//!   al. (2015) show the computed `Q` is orthonormal and `Q R = Xᵀ` to working
//!   precision when κ(X) ≲ u^{-1/2} ≈ 7·10⁷; we use it only when the
//!   equilibrated κ ≤ 10⁶ and otherwise fall back to Householder. All its
//!   work is matrix–matrix products, about 4× faster than Householder here.
//! * **Householder**: faer's blocked Householder QR of the joint `[Xᵀ Yᵀ]`
//!   (`R` and `F` are its leading blocks).
//! * **NormalEquations** (reference only, as in the study, eq. 5):
//!   `Bᵀ = (X Xᵀ)⁻¹ X Yᵀ` by Cholesky; its error grows like κ(X)².

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::matmul::matmul;
use faer::linalg::qr::no_pivoting::factor as qr_factor;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Accum, Mat, MatRef, Par, Side};
use serde::{Deserialize, Serialize};

use crate::Error;
use crate::error::Involved;

/// Largest equilibrated condition number for which the `Qr` route uses
/// CholeskyQR2 (its error analysis needs κ ≲ u^{-1/2} ≈ 6.7·10⁷; 10⁶ leaves
/// a wide margin). Above it, Householder QR is used.
pub const CHOLESKY_QR2_MAX_CONDITION: f64 = 1e6;

/// Columns of `X` processed at a time by CholeskyQR2 (a chunk of `W` stays in cache).
const CHUNK_COLUMNS: usize = 2048;

/// How the least-squares problem is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum LsqMethod {
    /// Stable QR of the data matrix: CholeskyQR2 when the data are
    /// well enough conditioned (≤ [`CHOLESKY_QR2_MAX_CONDITION`]),
    /// Householder QR otherwise.
    Qr,
    /// Always Householder QR of `[Xᵀ Yᵀ]`.
    Householder,
    /// The reference form `Y Xᵀ (X Xᵀ)⁻¹` by Cholesky (comparison only).
    NormalEquations,
}

/// The route actually taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SolveRoute {
    /// CholeskyQR2.
    CholeskyQr2,
    /// Householder QR.
    Householder,
    /// Normal equations with Cholesky.
    NormalEquations,
}

/// Knobs of the least-squares solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LsqParams {
    /// The method.
    pub method: LsqMethod,
    /// Largest accepted condition number σ_max/σ_min of `X` when no rank is
    /// given; above it (or when `X` is rank deficient) the solve fails with
    /// [`Error::NearSingular`] naming the states involved.
    pub max_condition: f64,
    /// Solve by truncated SVD keeping this many singular values (1 ≤ rank ≤ n),
    /// instead of failing on near-singular data.
    pub rank: Option<usize>,
}

impl LsqParams {
    /// Stable QR solve, failing above `max_condition`.
    pub fn qr(max_condition: f64) -> Self {
        LsqParams {
            method: LsqMethod::Qr,
            max_condition,
            rank: None,
        }
    }
}

/// The solution of `B X ≈ Y` and what the data said about it.
#[derive(Debug, Clone)]
pub struct LeastSquares {
    /// `B` (`p × n`).
    pub matrix: Mat<f64>,
    /// Singular values of `X`, largest first (`n` of them).
    pub singular_values: Vec<f64>,
    /// σ_max / σ_min of `X` (∞ if σ_min = 0).
    pub condition_number: f64,
    /// Right singular vectors of the regressor `Xᵀ` (`n × n`, columns in the
    /// order of `singular_values`): the state-space directions.
    pub singular_vectors: Mat<f64>,
    /// The rank used (n unless truncated).
    pub rank: usize,
    /// The route taken.
    pub route: SolveRoute,
    /// The triangular factor `R` (`n × n`) with `Xᵀ = Q R`.
    pub r_factor: Mat<f64>,
    /// Number of sample pairs (columns of `X`).
    pub n_samples: usize,
}

/// Solve `B X ≈ Y` (`X`: `n × N`, `Y`: `p × N`, one sample per column).
///
/// This is the kernel every identification calls (time-invariant: `X`, `Y`
/// are a record and the record shifted by one sample; periodic: the samples
/// at one azimuth step, a strided view). Any strides are accepted.
///
/// Panics if the shapes disagree (programmer error).
pub fn least_squares(
    x: MatRef<'_, f64>,
    y: MatRef<'_, f64>,
    params: &LsqParams,
) -> Result<LeastSquares, Error> {
    least_squares_segments(&[(x, y)], params)
}

/// [`least_squares`] over several segments `(X_s, Y_s)` at once, as if their
/// columns were concatenated (several records, bootstrap blocks), without
/// copying them together.
pub fn least_squares_segments(
    segments: &[(MatRef<'_, f64>, MatRef<'_, f64>)],
    params: &LsqParams,
) -> Result<LeastSquares, Error> {
    assert!(!segments.is_empty(), "least_squares: no data segments");
    let n = segments[0].0.nrows();
    let p = segments[0].1.nrows();
    assert!(n > 0, "least_squares: X has no rows");
    let mut n_samples = 0;
    for (x, y) in segments {
        assert_eq!(
            x.nrows(),
            n,
            "least_squares: segments with different state counts"
        );
        assert_eq!(
            y.nrows(),
            p,
            "least_squares: segments with different output counts"
        );
        assert_eq!(
            x.ncols(),
            y.ncols(),
            "least_squares: X and Y with different sample counts"
        );
        for m in [x, y] {
            if let Some((state, sample)) = first_non_finite(*m) {
                return Err(Error::NonFinite {
                    state,
                    sample: n_samples + sample,
                });
            }
        }
        n_samples += x.ncols();
    }
    if let Some(k) = params.rank
        && !(1..=n).contains(&k)
    {
        return Err(Error::Invalid(format!(
            "rank {k} must be between 1 and {n}"
        )));
    }
    // A condition number is ≥ 1 by definition: a smaller (or NaN) limit
    // would reject every data set with a misleading near-singularity error.
    if !(params.max_condition >= 1.0) {
        return Err(Error::Invalid(format!(
            "max_condition {} must be >= 1 (a condition number is never below 1)",
            params.max_condition
        )));
    }
    if n_samples < n {
        return Err(Error::TooFewSamples {
            samples: n_samples,
            states: n,
        });
    }
    let (r, f, route) = match params.method {
        LsqMethod::Householder => householder(segments, n, p, n_samples),
        LsqMethod::NormalEquations => normal_equations(segments, n, p, params)?,
        LsqMethod::Qr => match cholesky_qr2(segments, n, p) {
            Some(rf) => rf,
            None => householder(segments, n, p, n_samples),
        },
    };
    finish(r, f, route, params, n_samples)
}

/// (row, column) of the first non-finite entry.
fn first_non_finite(m: MatRef<'_, f64>) -> Option<(usize, usize)> {
    for j in 0..m.ncols() {
        let c = m.col(j);
        if let Some(c) = c.try_as_col_major() {
            if let Some(i) = c.as_slice().iter().position(|v| !v.is_finite()) {
                return Some((i, j));
            }
        } else if let Some(i) = (0..m.nrows()).find(|&i| !m[(i, j)].is_finite()) {
            return Some((i, j));
        }
    }
    None
}

/// Σ X_s X_sᵀ.
fn gram(segments: &[(MatRef<'_, f64>, MatRef<'_, f64>)], n: usize) -> Mat<f64> {
    let mut g = Mat::<f64>::zeros(n, n);
    for (x, _) in segments {
        matmul(g.as_mut(), Accum::Add, *x, x.transpose(), 1.0, Par::Seq);
    }
    g
}

/// Lower Cholesky factor of a symmetric matrix, or `None` if not positive definite.
fn cholesky_lower(g: &Mat<f64>) -> Option<Mat<f64>> {
    let llt = g.llt(Side::Lower).ok()?;
    let l = llt.L().to_owned();
    let ok = (0..l.nrows()).all(|i| l[(i, i)].is_finite() && l[(i, i)] > 0.0);
    ok.then_some(l)
}

fn cholesky_qr2(
    segments: &[(MatRef<'_, f64>, MatRef<'_, f64>)],
    n: usize,
    p: usize,
) -> Option<(Mat<f64>, Mat<f64>, SolveRoute)> {
    let g0 = gram(segments, n);
    // Equilibrate (unit diagonal) to judge the conditioning independently of
    // the channels' units; Cholesky itself is scale-invariant.
    let d: Vec<f64> = (0..n).map(|i| g0[(i, i)].sqrt()).collect();
    if d.iter().any(|&v| !(v > 0.0 && v.is_finite())) {
        return None;
    }
    let g0s = Mat::<f64>::from_fn(n, n, |i, j| g0[(i, j)] / (d[i] * d[j]));
    let l0s = cholesky_lower(&g0s)?;
    let sv = l0s.singular_values().ok()?;
    let cond = sv[0] / sv[n - 1];
    if !(cond <= CHOLESKY_QR2_MAX_CONDITION) {
        return None;
    }
    // L0 = D L0s, so that X Xᵀ = L0 L0ᵀ.
    let l0 = Mat::<f64>::from_fn(n, n, |i, j| d[i] * l0s[(i, j)]);
    // W = L0⁻¹ X in column chunks that stay in cache (no N-sized buffer).
    let max_cols = segments.iter().map(|(x, _)| x.ncols()).max().unwrap_or(0);
    let chunk = CHUNK_COLUMNS.min(max_cols.max(1));
    let mut w = Mat::<f64>::zeros(n, chunk);
    let mut g1 = Mat::<f64>::zeros(n, n);
    let mut pw = Mat::<f64>::zeros(n, p);
    for (x, y) in segments {
        let m = x.ncols();
        let mut start = 0;
        while start < m {
            let len = chunk.min(m - start);
            let mut ws = w.as_mut().submatrix_mut(0, 0, n, len);
            ws.copy_from(x.subcols(start, len));
            solve_lower_triangular_in_place(l0.as_ref(), ws.rb_mut(), Par::Seq);
            let ws = ws.rb();
            matmul(g1.as_mut(), Accum::Add, ws, ws.transpose(), 1.0, Par::Seq);
            matmul(
                pw.as_mut(),
                Accum::Add,
                ws,
                y.subcols(start, len).transpose(),
                1.0,
                Par::Seq,
            );
            start += len;
        }
    }
    let l1 = cholesky_lower(&g1)?;
    // R = R1 R0 = L1ᵀ L0ᵀ = (L0 L1)ᵀ ; F = L1⁻¹ P.
    let mut l0l1 = Mat::<f64>::zeros(n, n);
    matmul(
        l0l1.as_mut(),
        Accum::Replace,
        l0.as_ref(),
        l1.as_ref(),
        1.0,
        Par::Seq,
    );
    let r = Mat::<f64>::from_fn(n, n, |i, j| if j >= i { l0l1[(j, i)] } else { 0.0 });
    let mut f = pw;
    solve_lower_triangular_in_place(l1.as_ref(), f.as_mut(), Par::Seq);
    Some((r, f, SolveRoute::CholeskyQr2))
}

fn householder(
    segments: &[(MatRef<'_, f64>, MatRef<'_, f64>)],
    n: usize,
    p: usize,
    n_samples: usize,
) -> (Mat<f64>, Mat<f64>, SolveRoute) {
    let k = n + p;
    let mut a = Mat::<f64>::zeros(n_samples, k);
    let mut row = 0;
    for (x, y) in segments {
        let m = x.ncols();
        a.as_mut()
            .submatrix_mut(row, 0, m, n)
            .copy_from(x.transpose());
        a.as_mut()
            .submatrix_mut(row, n, m, p)
            .copy_from(y.transpose());
        row += m;
    }
    let size = n_samples.min(k);
    let block = qr_factor::recommended_block_size::<f64>(n_samples, k);
    let mut q_coeff = Mat::<f64>::zeros(block, size);
    let mut buf = MemBuffer::new(qr_factor::qr_in_place_scratch::<f64>(
        n_samples,
        k,
        block,
        Par::Seq,
        Default::default(),
    ));
    qr_factor::qr_in_place(
        a.as_mut(),
        q_coeff.as_mut(),
        Par::Seq,
        MemStack::new(&mut buf),
        Default::default(),
    );
    let r = Mat::<f64>::from_fn(n, n, |i, j| if j >= i { a[(i, j)] } else { 0.0 });
    let f = Mat::<f64>::from_fn(n, p, |i, j| a[(i, n + j)]);
    (r, f, SolveRoute::Householder)
}

fn normal_equations(
    segments: &[(MatRef<'_, f64>, MatRef<'_, f64>)],
    n: usize,
    p: usize,
    params: &LsqParams,
) -> Result<(Mat<f64>, Mat<f64>, SolveRoute), Error> {
    let g = gram(segments, n);
    let mut h = Mat::<f64>::zeros(n, p);
    for (x, y) in segments {
        matmul(h.as_mut(), Accum::Add, *x, y.transpose(), 1.0, Par::Seq);
    }
    let Some(l) = cholesky_lower(&g) else {
        // Not positive definite: report from the symmetric eigendecomposition.
        let evd = g
            .self_adjoint_eigen(Side::Lower)
            .map_err(|_| Error::NoConvergence {
                what: "symmetric eigendecomposition of X Xᵀ",
            })?;
        let u = evd.U();
        // eigenvalues ascending: the first column is the smallest direction.
        let v = Mat::<f64>::from_fn(n, 1, |i, _| u[(i, 0)]);
        return Err(near_singular(
            f64::INFINITY,
            params.max_condition,
            1,
            n,
            v.as_ref(),
        ));
    };
    let r = l.transpose().to_owned();
    let mut f = h;
    solve_lower_triangular_in_place(l.as_ref(), f.as_mut(), Par::Seq);
    Ok((r, f, SolveRoute::NormalEquations))
}

/// Build the near-singularity error from the near-singular directions (columns of `v`).
fn near_singular(
    condition_number: f64,
    limit: f64,
    n_small: usize,
    n_states: usize,
    v: MatRef<'_, f64>,
) -> Error {
    let mut weights: Vec<(usize, f64)> = (0..v.nrows())
        .map(|i| (i, (0..v.ncols()).map(|j| v[(i, j)] * v[(i, j)]).sum()))
        .collect();
    weights.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let top = weights.first().map(|w| w.1).unwrap_or(0.0);
    let involved = weights
        .into_iter()
        .filter(|w| w.1 >= 0.1 * top && w.1 > 0.0)
        .take(8)
        .map(|(index, weight)| Involved {
            index,
            name: None,
            weight,
        })
        .collect();
    Error::NearSingular {
        condition_number,
        limit,
        n_small,
        n_states,
        involved,
    }
}

fn finish(
    r: Mat<f64>,
    f: Mat<f64>,
    route: SolveRoute,
    params: &LsqParams,
    n_samples: usize,
) -> Result<LeastSquares, Error> {
    let n = r.nrows();
    let p = f.ncols();
    let svd = r
        .svd()
        .map_err(|_| Error::NoConvergence { what: "SVD of R" })?;
    let s: Vec<f64> = (0..n).map(|i| svd.S().column_vector()[i]).collect();
    let smax = s[0];
    let smin = s[n - 1];
    let condition_number = if smin > 0.0 {
        smax / smin
    } else {
        f64::INFINITY
    };
    let v = svd.V();
    let rank = match params.rank {
        Some(k) => k,
        None => {
            if !(condition_number <= params.max_condition) {
                let limit = params.max_condition;
                let n_small = s.iter().filter(|&&si| !(si * limit >= smax)).count().max(1);
                let vs = v.submatrix(0, n - n_small, n, n_small);
                return Err(near_singular(condition_number, limit, n_small, n, vs));
            }
            n
        }
    };
    let bt = if rank == n && smin > 0.0 {
        let mut bt = f.clone();
        solve_upper_triangular_in_place(r.as_ref(), bt.as_mut(), Par::Seq);
        bt
    } else {
        // Bᵀ = V_k Σ_k⁻¹ U_kᵀ F
        let u = svd.U();
        let mut t = Mat::<f64>::zeros(rank, p);
        matmul(
            t.as_mut(),
            Accum::Replace,
            u.submatrix(0, 0, n, rank).transpose(),
            f.as_ref(),
            1.0,
            Par::Seq,
        );
        for i in 0..rank {
            let inv = if s[i] > 0.0 { 1.0 / s[i] } else { 0.0 };
            for j in 0..p {
                t[(i, j)] *= inv;
            }
        }
        let mut bt = Mat::<f64>::zeros(n, p);
        matmul(
            bt.as_mut(),
            Accum::Replace,
            v.submatrix(0, 0, n, rank),
            t.as_ref(),
            1.0,
            Par::Seq,
        );
        bt
    };
    Ok(LeastSquares {
        matrix: bt.transpose().to_owned(),
        singular_values: s,
        condition_number,
        singular_vectors: v.to_owned(),
        rank,
        route,
        r_factor: r,
        n_samples,
    })
}
