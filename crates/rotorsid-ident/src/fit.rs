//! Fit of an identified model: simulate it from each record's initial state; VAF and NRMSE per channel.
//!
//! `VAF = 100 (1 − var(y − ŷ)/var(y))` % (the reference study's metric) and
//! the normalized-RMSE fit `100 (1 − ‖y − ŷ‖/‖y − ȳ‖)` %, with `ŷ` the free
//! response `x̂_{k+1} = A_d x̂_k`, `x̂_0 = x_0` of each record, the
//! statistics pooled over all records.

use faer::MatRef;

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
    let a = dense_col_major(a_d);
    let mut shift = vec![0.0; n];
    if let Some(z) = records.first() {
        assert_eq!(z.nrows(), n, "fit: record rows");
        column(*z, 0, &mut shift);
    }
    let mut acc = FitAccumulator::new(shift);
    let mut x = vec![0.0; n];
    let mut next = vec![0.0; n];
    let mut y = vec![0.0; n];
    for z in records {
        assert_eq!(z.nrows(), n, "fit: record rows");
        if z.ncols() == 0 {
            continue;
        }
        column(*z, 0, &mut x);
        for k in 0..z.ncols() {
            column(*z, k, &mut y);
            acc.add(&y, &x);
            matvec(&a, &x, &mut next);
            std::mem::swap(&mut x, &mut next);
        }
    }
    acc.fit()
}

/// VAF [%] of one channel: `100 (1 − var(y − ŷ)/var(y))`.
pub fn vaf_percent(y: &[f64], y_est: &[f64]) -> f64 {
    let mut acc = FitAccumulator::new(vec![y.first().copied().unwrap_or(0.0)]);
    for (a, b) in y.iter().zip(y_est) {
        acc.add(&[*a], &[*b]);
    }
    acc.fit().vaf_percent[0]
}
