//! Fit of an identified model: simulate it from each record's initial state; VAF and NRMSE per channel.
//!
//! `VAF = 100 (1 − var(y − ŷ)/var(y))` % (the reference study's metric) and
//! the normalized-RMSE fit `100 (1 − ‖y − ŷ‖/‖y − ȳ‖)` %, with `ŷ` the free
//! response `x̂_{k+1} = A_d x̂_k`, `x̂_0 = x_0` of each record, the
//! statistics pooled over all records.

use faer::linalg::matmul::matmul;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Accum, Mat, MatRef, Par};

/// Fit statistics per channel.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// VAF per channel [%].
    pub vaf_percent: Vec<f64>,
    /// NRMSE fit per channel [%].
    pub nrmse_fit_percent: Vec<f64>,
}

/// Running sums for the pooled statistics (shifted to keep precision).
#[derive(Debug, Clone)]
pub struct FitAccumulator {
    shift: Vec<f64>,
    count: usize,
    sum_y: Vec<f64>,
    sum_yy: Vec<f64>,
    sum_e: Vec<f64>,
    sum_ee: Vec<f64>,
}

impl FitAccumulator {
    /// An accumulator for `n` channels; `shift` (≈ a typical value of each
    /// channel, e.g. its first sample) keeps the sums well conditioned.
    pub fn new(shift: Vec<f64>) -> Self {
        let n = shift.len();
        FitAccumulator {
            shift,
            count: 0,
            sum_y: vec![0.0; n],
            sum_yy: vec![0.0; n],
            sum_e: vec![0.0; n],
            sum_ee: vec![0.0; n],
        }
    }

    /// Add one sample: measured `y` and estimated `y_est`.
    pub fn add(&mut self, y: &[f64], y_est: &[f64]) {
        let n = self.shift.len();
        assert!(
            y.len() == n && y_est.len() == n,
            "FitAccumulator::add: lengths"
        );
        for i in 0..n {
            let d = y[i] - self.shift[i];
            let e = y[i] - y_est[i];
            self.sum_y[i] += d;
            self.sum_yy[i] += d * d;
            self.sum_e[i] += e;
            self.sum_ee[i] += e * e;
        }
        self.count += 1;
    }

    /// The statistics so far.
    pub fn fit(&self) -> Fit {
        let c = self.count.max(1) as f64;
        let n = self.shift.len();
        let mut vaf = Vec::with_capacity(n);
        let mut nrmse = Vec::with_capacity(n);
        for i in 0..n {
            let var_y = (self.sum_yy[i] - self.sum_y[i] * self.sum_y[i] / c).max(0.0);
            let var_e = (self.sum_ee[i] - self.sum_e[i] * self.sum_e[i] / c).max(0.0);
            if var_y > 0.0 {
                vaf.push(100.0 * (1.0 - var_e / var_y));
                nrmse.push(100.0 * (1.0 - (self.sum_ee[i] / var_y).sqrt()));
            } else {
                let exact = self.sum_ee[i] == 0.0;
                vaf.push(if exact { 100.0 } else { f64::NEG_INFINITY });
                nrmse.push(if exact { 100.0 } else { f64::NEG_INFINITY });
            }
        }
        Fit {
            vaf_percent: vaf,
            nrmse_fit_percent: nrmse,
        }
    }
}

/// One step `next = A x` with `a` column-major `n × n` (vectorizable axpy form).
#[inline]
pub(crate) fn matvec(a: &[f64], x: &[f64], next: &mut [f64]) {
    let n = x.len();
    next.fill(0.0);
    for (j, &xj) in x.iter().enumerate() {
        let col = &a[j * n..(j + 1) * n];
        for (o, &c) in next.iter_mut().zip(col) {
            *o += c * xj;
        }
    }
}

pub(crate) fn dense_col_major(a: MatRef<'_, f64>) -> Vec<f64> {
    let (r, c) = (a.nrows(), a.ncols());
    let mut v = Vec::with_capacity(r * c);
    for j in 0..c {
        for i in 0..r {
            v.push(a[(i, j)]);
        }
    }
    v
}

fn column(z: MatRef<'_, f64>, k: usize, buf: &mut [f64]) {
    match z.col(k).try_as_col_major() {
        Some(c) => buf.copy_from_slice(c.as_slice()),
        None => {
            for (i, b) in buf.iter_mut().enumerate() {
                *b = z[(i, k)];
            }
        }
    }
}

/// Simulate `x_{k+1} = A_d x_k` from `x0`, writing `n_samples` states into
/// `out` (sample-major: `out[k n + i]` is state `i` at sample `k`).
pub fn simulate(a_d: MatRef<'_, f64>, x0: &[f64], out: &mut [f64]) {
    let n = x0.len();
    assert_eq!(a_d.nrows(), n, "simulate: A_d and x0 sizes");
    assert_eq!(a_d.ncols(), n, "simulate: A_d must be square");
    assert_eq!(out.len() % n.max(1), 0, "simulate: out length");
    let a = dense_col_major(a_d);
    let m = out.len() / n.max(1);
    if m == 0 {
        return;
    }
    out[..n].copy_from_slice(x0);
    for k in 1..m {
        let (prev, rest) = out.split_at_mut(k * n);
        matvec(&a, &prev[(k - 1) * n..], &mut rest[..n]);
    }
}

/// Fit of `A_d` on records given as column-sample matrices (`n × M_r`):
/// each simulated from its first sample.
pub fn fit(a_d: MatRef<'_, f64>, records: &[MatRef<'_, f64>]) -> Fit {
    let n = a_d.nrows();
    assert_eq!(a_d.ncols(), n, "fit: A_d must be square");
    let mut shift = vec![0.0; n];
    if let Some(z) = records.first() {
        assert_eq!(z.nrows(), n, "fit: record rows");
        column(*z, 0, &mut shift);
    }
    let mut acc = FitAccumulator::new(shift);
    let powers = Powers::new(a_d, SIM_BLOCK);
    for z in records {
        assert_eq!(z.nrows(), n, "fit: record rows");
        if z.ncols() == 0 {
            continue;
        }
        free_response_chunks(&powers, *z, |z_chunk, starts, blocks| {
            pulp::Arch::new().dispatch(AccumulateKernel {
                acc: &mut acc,
                y: z_chunk,
                starts,
                blocks,
            });
        });
    }
    acc.fit()
}

/// Steps per block of the blocked free response.
const SIM_BLOCK: usize = 64;
/// Blocks per chunk (a chunk of 64 × 32 samples stays in cache).
const SIM_CHUNK_BLOCKS: usize = 32;

/// `[A; A²; …; A^b]` stacked (`b n × n`), for the blocked free response.
struct Powers {
    n: usize,
    b: usize,
    stacked: Mat<f64>,
    /// `A^b`, column-major dense.
    a_b: Vec<f64>,
}

impl Powers {
    fn new(a: MatRef<'_, f64>, b: usize) -> Self {
        let n = a.nrows();
        let mut stacked = Mat::<f64>::zeros(b * n, n);
        stacked.as_mut().submatrix_mut(0, 0, n, n).copy_from(a);
        for i in 1..b {
            let (prev, mut cur) = stacked.as_mut().split_at_row_mut(i * n);
            matmul(
                cur.rb_mut().submatrix_mut(0, 0, n, n),
                Accum::Replace,
                a,
                prev.rb().submatrix((i - 1) * n, 0, n, n),
                1.0,
                Par::Seq,
            );
        }
        let a_b = dense_col_major(stacked.as_ref().submatrix((b - 1) * n, 0, n, n));
        Powers { n, b, stacked, a_b }
    }
}

/// The free response `x̂_k = A^k x_0` (`x_0` = first column of `z`),
/// delivered chunk by chunk as `(z columns, block starts, block interiors)`:
/// sample `j b` of the chunk is `starts[:, j]`, sample `j b + i` (`i ≥ 1`)
/// is rows `(i−1) n .. i n` of `blocks[:, j]`. Blocked: `x̂` at block
/// starts by `A^b`, inside the blocks by one matrix product with the stacked
/// powers, so the work is matrix–matrix products (fast) instead of 80,000
/// dependent matrix–vector products; the values agree with the step-by-step
/// recursion to round-off.
fn free_response_chunks(
    powers: &Powers,
    z: MatRef<'_, f64>,
    mut sink: impl FnMut(MatRef<'_, f64>, MatRef<'_, f64>, MatRef<'_, f64>),
) {
    let (n, b) = (powers.n, powers.b);
    let m = z.ncols();
    let mut x = vec![0.0; n];
    column(z, 0, &mut x);
    let mut next = vec![0.0; n];
    let chunk_blocks = SIM_CHUNK_BLOCKS;
    let mut starts = Mat::<f64>::zeros(n, chunk_blocks);
    let mut out = Mat::<f64>::zeros(b * n, chunk_blocks);
    let mut k0 = 0; // first sample of the chunk: x̂_{k0} = x
    while k0 < m {
        let remaining = m - k0;
        let n_blocks = remaining.div_ceil(b).min(chunk_blocks);
        for j in 0..n_blocks {
            starts
                .as_mut()
                .col_mut(j)
                .try_as_col_major_mut()
                .expect("Mat columns are contiguous")
                .as_slice_mut()
                .copy_from_slice(&x);
            matvec(&powers.a_b, &x, &mut next);
            std::mem::swap(&mut x, &mut next);
        }
        // out[:, j] = [A; …; A^b] x̂_{k0 + j b}: samples k0 + j b + 1 ..= k0 + (j+1) b.
        matmul(
            out.as_mut().submatrix_mut(0, 0, b * n, n_blocks),
            Accum::Replace,
            powers.stacked.as_ref(),
            starts.as_ref().submatrix(0, 0, n, n_blocks),
            1.0,
            Par::Seq,
        );
        let len = remaining.min(n_blocks * b);
        sink(
            z.subcols(k0, len),
            starts.as_ref().submatrix(0, 0, n, n_blocks),
            out.as_ref().submatrix(0, 0, b * n, n_blocks),
        );
        k0 += len;
    }
}

/// Accumulate the fit sums over a chunk, compiled with the CPU's SIMD
/// features by `pulp`'s (safe) runtime dispatch.
struct AccumulateKernel<'a, 'b, 'c> {
    acc: &'a mut FitAccumulator,
    y: MatRef<'b, f64>,
    starts: MatRef<'c, f64>,
    blocks: MatRef<'c, f64>,
}

impl pulp::WithSimd for AccumulateKernel<'_, '_, '_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        let AccumulateKernel {
            acc,
            y,
            starts,
            blocks,
        } = self;
        let n = y.nrows();
        let b = blocks.nrows() / n.max(1);
        let mut ybuf = vec![0.0; n];
        let FitAccumulator {
            shift,
            count,
            sum_y,
            sum_yy,
            sum_e,
            sum_ee,
        } = acc;
        for k in 0..y.ncols() {
            let (j, i) = (k / b, k % b);
            let y_k: &[f64] = match y.col(k).try_as_col_major() {
                Some(c) => c.as_slice(),
                None => {
                    column(y, k, &mut ybuf);
                    &ybuf
                }
            };
            let x_k: &[f64] = if i == 0 {
                starts
                    .col(j)
                    .try_as_col_major()
                    .expect("contiguous")
                    .as_slice()
            } else {
                &blocks
                    .col(j)
                    .try_as_col_major()
                    .expect("contiguous")
                    .as_slice()[(i - 1) * n..i * n]
            };
            accumulate(shift, sum_y, sum_yy, sum_e, sum_ee, y_k, x_k);
        }
        *count += y.ncols();
    }
}

#[inline(always)]
fn accumulate(
    shift: &[f64],
    sum_y: &mut [f64],
    sum_yy: &mut [f64],
    sum_e: &mut [f64],
    sum_ee: &mut [f64],
    y: &[f64],
    y_est: &[f64],
) {
    let n = y.len();
    let (shift, sum_y, sum_yy) = (&shift[..n], &mut sum_y[..n], &mut sum_yy[..n]);
    let (sum_e, sum_ee, y_est) = (&mut sum_e[..n], &mut sum_ee[..n], &y_est[..n]);
    // One output array per loop: each vectorizes (few alias checks).
    for ((s, &yi), &c) in sum_y.iter_mut().zip(y).zip(shift) {
        *s += yi - c;
    }
    for ((s, &yi), &c) in sum_yy.iter_mut().zip(y).zip(shift) {
        *s += (yi - c) * (yi - c);
    }
    for ((s, &yi), &xi) in sum_e.iter_mut().zip(y).zip(y_est) {
        *s += yi - xi;
    }
    for ((s, &yi), &xi) in sum_ee.iter_mut().zip(y).zip(y_est) {
        *s += (yi - xi) * (yi - xi);
    }
}

/// VAF [%] of one channel: `100 (1 − var(y − ŷ)/var(y))`.
pub fn vaf_percent(y: &[f64], y_est: &[f64]) -> f64 {
    let mut acc = FitAccumulator::new(vec![y.first().copied().unwrap_or(0.0)]);
    for (a, b) in y.iter().zip(y_est) {
        acc.add(&[*a], &[*b]);
    }
    acc.fit().vaf_percent[0]
}
