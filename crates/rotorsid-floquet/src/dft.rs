//! Discrete Fourier transform of any length (radix-2 FFT, Bluestein's chirp-z for other lengths).
//!
//! The harmonic content of a periodic mode shape needs the DFT of `n_states`
//! sequences of `N` samples per mode (one per azimuth step), `N` being
//! whatever the rotor's sampling gives (400, 360, 401 ...). A direct DFT costs
//! `N²` per sequence, `N² n²` per analysis (0.15 G operations for n = 31,
//! N = 400); Bluestein's algorithm turns any length into a power-of-two
//! convolution at `O(N log N)`. No FFT crate is in the workspace and this is
//! thirty lines, so it lives here.

use faer::c64;
use std::f64::consts::PI;

/// A prepared forward DFT of fixed length `n`:
/// `X[m] = Σ_k x[k] e^{−2πi m k / n}` for `m = 0..n`.
#[derive(Debug, Clone)]
pub(crate) struct Dft {
    n: usize,
    /// Length of the power-of-two convolution (`n` itself when it is a power of two).
    m: usize,
    /// Chirp `w_k = e^{−iπ k²/n}` (Bluestein only).
    chirp: Vec<c64>,
    /// FFT of the zero-padded conjugate chirp (Bluestein only).
    chirp_hat: Vec<c64>,
    /// Scratch of length `m`.
    work: Vec<c64>,
    /// Forward twiddles `e^{−2πi k/m}`, `k < m/2`, of the power-of-two FFT.
    twiddles: Vec<c64>,
}

impl Dft {
    /// Prepare a DFT of length `n ≥ 1`.
    pub(crate) fn new(n: usize) -> Self {
        assert!(n >= 1, "Dft::new: length must be >= 1");
        if n.is_power_of_two() {
            return Self {
                n,
                m: n,
                chirp: Vec::new(),
                chirp_hat: Vec::new(),
                work: vec![c64::new(0.0, 0.0); n],
                twiddles: twiddles(n),
            };
        }
        let m = (2 * n - 1).next_power_of_two();
        let tw = twiddles(m);
        // k² mod 2n keeps the chirp's argument small (exact for large k).
        let chirp: Vec<c64> = (0..n)
            .map(|k| {
                let k2 = ((k as u128 * k as u128) % (2 * n as u128)) as f64;
                let a = -PI * k2 / n as f64;
                c64::new(a.cos(), a.sin())
            })
            .collect();
        let mut chirp_hat = vec![c64::new(0.0, 0.0); m];
        chirp_hat[0] = chirp[0].conj();
        for k in 1..n {
            chirp_hat[k] = chirp[k].conj();
            chirp_hat[m - k] = chirp[k].conj();
        }
        fft_pow2(&mut chirp_hat, &tw, false);
        Self {
            n,
            m,
            chirp,
            chirp_hat,
            work: vec![c64::new(0.0, 0.0); m],
            twiddles: tw,
        }
    }

    /// Transform `data` (length `n`) in place.
    pub(crate) fn forward(&mut self, data: &mut [c64]) {
        assert_eq!(data.len(), self.n, "Dft::forward: wrong length");
        if self.chirp.is_empty() {
            fft_pow2(data, &self.twiddles, false);
            return;
        }
        let zero = c64::new(0.0, 0.0);
        for (k, w) in self.work.iter_mut().enumerate() {
            *w = if k < self.n {
                data[k] * self.chirp[k]
            } else {
                zero
            };
        }
        fft_pow2(&mut self.work, &self.twiddles, false);
        for (w, h) in self.work.iter_mut().zip(&self.chirp_hat) {
            *w *= *h;
        }
        fft_pow2(&mut self.work, &self.twiddles, true);
        let scale = 1.0 / self.m as f64;
        for k in 0..self.n {
            data[k] = self.work[k] * self.chirp[k] * scale;
        }
    }
}

/// Forward twiddles `e^{−2πi k/m}` for `k < m/2`, each computed directly (no recurrence).
fn twiddles(m: usize) -> Vec<c64> {
    (0..m / 2)
        .map(|k| {
            let a = -2.0 * PI * k as f64 / m as f64;
            c64::new(a.cos(), a.sin())
        })
        .collect()
}

/// In-place iterative radix-2 FFT (unnormalized) with the twiddle table of
/// `twiddles(a.len())`; `inverse` flips the sign of the exponent.
fn fft_pow2(a: &mut [c64], tw: &[c64], inverse: bool) {
    let n = a.len();
    debug_assert!(n.is_power_of_two());
    let mut j = 0usize;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            a.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let half = len / 2;
        let stride = n / len;
        for start in (0..n).step_by(len) {
            for k in 0..half {
                let w = if inverse {
                    tw[k * stride].conj()
                } else {
                    tw[k * stride]
                };
                let u = a[start + k];
                let v = a[start + k + half] * w;
                a[start + k] = u + v;
                a[start + k + half] = u - v;
            }
        }
        len <<= 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive(x: &[c64]) -> Vec<c64> {
        let n = x.len();
        (0..n)
            .map(|m| {
                x.iter().enumerate().fold(c64::new(0.0, 0.0), |s, (k, v)| {
                    let a = -2.0 * PI * ((m * k) % n) as f64 / n as f64;
                    s + v * c64::new(a.cos(), a.sin())
                })
            })
            .collect()
    }

    #[test]
    fn matches_the_direct_dft_for_power_of_two_and_other_lengths() {
        for &n in &[1usize, 2, 7, 16, 100, 360, 401] {
            let x: Vec<c64> = (0..n)
                .map(|k| c64::new((0.37 * k as f64).sin() + 0.1, (1.3 * k as f64).cos()))
                .collect();
            let mut y = x.clone();
            Dft::new(n).forward(&mut y);
            let z = naive(&x);
            let scale = (n as f64).sqrt() * 2.0;
            for (a, b) in y.iter().zip(&z) {
                // Round-off of an FFT grows like ε log n times the norm of the data.
                assert!((a - b).norm() < 1e-12 * scale, "n = {n}: {a} vs {b}");
            }
        }
    }
}
