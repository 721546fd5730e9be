//! Shared test fixtures: seeded random stable linear systems with known modes, and their free decays.
#![allow(dead_code)]

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rotorsid_capture::{Channel, Experiments, Record, Recorder};
use std::f64::consts::PI;

/// A system with known modes, `A_c = T J T⁻¹` with `J` block diagonal.
pub struct TrueSystem {
    /// (natural frequency [Hz], damping ratio) of each oscillatory mode.
    pub modes: Vec<(f64, f64)>,
    /// Eigenvalues [1/s] of the real modes.
    pub real: Vec<f64>,
    pub a_c: Mat<f64>,
    pub a_d: Mat<f64>,
    pub dt: f64,
}

impl TrueSystem {
    pub fn n(&self) -> usize {
        self.a_c.nrows()
    }
}

fn log_uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    (lo.ln() + rng.random::<f64>() * (hi.ln() - lo.ln())).exp()
}

fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    // Box–Muller
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

/// Random orthogonal matrix (QR of a Gaussian matrix).
fn orthogonal(rng: &mut ChaCha8Rng, n: usize) -> Mat<f64> {
    let g = Mat::<f64>::from_fn(n, n, |_, _| gaussian(rng));
    g.qr().compute_Q()
}

/// A random well-conditioned similarity: `U diag(s) Vᵀ`, `s` log-uniform in [0.4, 2.5] (κ ≤ 6.25).
pub fn similarity(rng: &mut ChaCha8Rng, n: usize) -> Mat<f64> {
    let u = orthogonal(rng, n);
    let v = orthogonal(rng, n);
    let s: Vec<f64> = (0..n).map(|_| log_uniform(rng, 0.4, 2.5)).collect();
    let us = Mat::<f64>::from_fn(n, n, |i, j| u[(i, j)] * s[j]);
    &us * v.transpose()
}

/// Build from mode list, real eigenvalues and a similarity.
pub fn build(modes: Vec<(f64, f64)>, real: Vec<f64>, t: Mat<f64>, dt: f64) -> TrueSystem {
    let n = 2 * modes.len() + real.len();
    assert_eq!(t.nrows(), n);
    let mut j = Mat::<f64>::zeros(n, n);
    let mut jd = Mat::<f64>::zeros(n, n);
    for (k, &(f, z)) in modes.iter().enumerate() {
        let wn = 2.0 * PI * f;
        let s = -z * wn;
        let wd = wn * (1.0 - z * z).sqrt();
        let i = 2 * k;
        j[(i, i)] = s;
        j[(i, i + 1)] = wd;
        j[(i + 1, i)] = -wd;
        j[(i + 1, i + 1)] = s;
        let e = (s * dt).exp();
        let (sn, cs) = (wd * dt).sin_cos();
        jd[(i, i)] = e * cs;
        jd[(i, i + 1)] = e * sn;
        jd[(i + 1, i)] = -e * sn;
        jd[(i + 1, i + 1)] = e * cs;
    }
    for (k, &l) in real.iter().enumerate() {
        let i = 2 * modes.len() + k;
        j[(i, i)] = l;
        jd[(i, i)] = (l * dt).exp();
    }
    let t_inv = t.partial_piv_lu().inverse();
    let a_c = &t * &j * &t_inv;
    let a_d = &t * &jd * &t_inv;
    TrueSystem {
        modes,
        real,
        a_c,
        a_d,
        dt,
    }
}

/// A seeded random stable system with `n` states: ⌊n/2⌋ modes with f
/// log-uniform in [0.1, 80] Hz and ζ log-uniform in [0.001, 0.3], one real
/// mode (λ ∈ [−20, −0.5] 1/s) when `n` is odd, mixed by a random
/// well-conditioned similarity; sampled at 2 kHz.
pub fn random_system(seed: u64, n: usize) -> TrueSystem {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let modes: Vec<(f64, f64)> = (0..n / 2)
        .map(|_| {
            (
                log_uniform(&mut rng, 0.1, 80.0),
                log_uniform(&mut rng, 0.001, 0.3),
            )
        })
        .collect();
    let real: Vec<f64> = (0..n % 2)
        .map(|_| -log_uniform(&mut rng, 0.5, 20.0))
        .collect();
    let t = similarity(&mut rng, n);
    build(modes, real, t, 5e-4)
}

pub fn state_names(n: usize) -> Vec<String> {
    (0..n).map(|i| format!("x{}", i + 1)).collect()
}

/// Free decay `x_{k+1} = A_d x_k` from `x0` (through a `Recorder`), plus
/// optional white measurement noise of standard deviation `noise` × RMS of each channel.
pub fn decay(
    sys: &TrueSystem,
    x0: &[f64],
    n_samples: usize,
    t0: f64,
    noise: f64,
    seed: u64,
) -> Record {
    let n = sys.n();
    let names = state_names(n);
    let mut rec = Recorder::new(
        names.iter().map(|s| Channel::unitless(s.clone())).collect(),
        sys.dt,
        t0,
        n_samples,
    )
    .unwrap();
    let a = sys.a_d.as_ref();
    let mut x = x0.to_vec();
    let mut next = vec![0.0; n];
    let mut clean = Vec::with_capacity(n_samples * n);
    for _ in 0..n_samples {
        clean.extend_from_slice(&x);
        for i in 0..n {
            next[i] = (0..n).map(|j| a[(i, j)] * x[j]).sum();
        }
        std::mem::swap(&mut x, &mut next);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let rms: Vec<f64> = (0..n)
        .map(|i| {
            ((0..n_samples)
                .map(|k| clean[k * n + i].powi(2))
                .sum::<f64>()
                / n_samples as f64)
                .sqrt()
        })
        .collect();
    let mut row = vec![0.0; n];
    for k in 0..n_samples {
        for i in 0..n {
            row[i] = clean[k * n + i]
                + if noise > 0.0 {
                    noise * rms[i] * gaussian(&mut rng)
                } else {
                    0.0
                };
        }
        recorder_push(&mut rec, t0 + k as f64 * sys.dt, &row);
    }
    rec.finish().unwrap()
}

fn recorder_push(rec: &mut Recorder, t: f64, row: &[f64]) {
    rec.push(t, row);
}

/// Random initial state with unit-variance Gaussian entries.
pub fn random_x0(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(7919).wrapping_add(1));
    (0..n).map(|_| gaussian(&mut rng)).collect()
}

pub fn experiments(records: Vec<Record>) -> Experiments {
    Experiments::new(records).unwrap()
}

/// Max |a − b| over entries.
pub fn max_abs_diff(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> f64 {
    let mut m: f64 = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max((a[(i, j)] - b[(i, j)]).abs());
        }
    }
    m
}

/// True (f, ζ) sorted by f.
pub fn sorted_modes(sys: &TrueSystem) -> Vec<(f64, f64)> {
    let mut m = sys.modes.clone();
    m.sort_by(|a, b| a.0.total_cmp(&b.0));
    m
}

/// Two well-separated modes (1.2 Hz, ζ 2 %; 7 Hz, ζ 5 %) in four states
/// mixed by a seeded similarity, sampled at 2 kHz: the noise and quality
/// tests' system.
pub fn two_mode_system() -> TrueSystem {
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    build(
        vec![(1.2, 0.02), (7.0, 0.05)],
        vec![],
        similarity(&mut rng, 4),
        5e-4,
    )
}
