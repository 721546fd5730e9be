//! The shared kernel of ERA and SSI-COV: the SVD of a block Hankel matrix and the balanced realization at every order.
//!
//! With `H₀ = O Γ` (observability × controllability, both of rank `n`) and
//! the shifted `H₁ = O A Γ`, the SVD `H₀ = U Σ Vᵀ` truncated at order `n`
//! gives the balanced realization (Juang & Pappa 1985)
//!
//! ```text
//! A_n = Σ_n^{-1/2} U_nᵀ H₁ V_n Σ_n^{-1/2},    C_n = first p rows of U_n Σ_n^{1/2}
//! ```
//!
//! `M = U_maxᵀ H₁ V_max` is formed once; every lower order uses its leading
//! `n × n` block, so a stabilization diagram over all orders costs one SVD
//! and one small eigendecomposition per order.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};
use rotorsid_ident::{C64, ModalAnalysis, ModalParams, modes_from_eigen};

use crate::Error;

/// Singular values below this fraction of the largest are round-off: the
/// numerical rank of `H₀` (and the largest usable order) stops there.
pub const RANK_RATIO: f64 = 1e-12;

/// The balanced realizations of one Hankel pair, up to a largest order.
#[derive(Debug, Clone)]
pub struct Realization {
    /// Sample interval [s].
    pub dt: f64,
    /// Every singular value of `H₀`, largest first (units of the data, or of
    /// the covariances for SSI-COV).
    pub singular_values: Vec<f64>,
    /// The largest order available (≤ the order asked for and ≤ the
    /// numerical rank).
    pub max_order: usize,
    /// First `p` rows of `U_max` (`p × max_order`).
    u_top: Mat<f64>,
    /// `U_maxᵀ H₁ V_max` (`max_order × max_order`).
    m: Mat<f64>,
}

/// `out = a · b` (sequential, same bits for any thread count).
pub(crate) fn product(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(a.nrows(), b.ncols());
    matmul(out.as_mut(), Accum::Replace, a, b, 1.0, Par::Seq);
    out
}

/// The realization of `(H₀, H₁)` (`p·i × columns` each) for orders up to
/// `max_order` (capped at the numerical rank of `H₀`).
pub fn realize(
    h0: MatRef<'_, f64>,
    h1: MatRef<'_, f64>,
    n_outputs: usize,
    dt: f64,
    max_order: usize,
) -> Result<Realization, Error> {
    realize_by(h0, h1, n_outputs, dt, max_order, false)
}

/// [`realize`], or with `gram` from the small Gram matrices
/// `H₀H₀ᵀ = U Σ² Uᵀ` and `H₁H₀ᵀ` (`p·i × p·i` each): with
/// `V_n = H₀ᵀ U_n Σ_n⁻¹`, `U_nᵀ H₁ V_n = U_nᵀ (H₁H₀ᵀ) U_n Σ_n⁻¹`, so the wide
/// `H₀` is only multiplied, never decomposed (measured 2.7× faster over the
/// ERA bootstrap of 3 × 3,000 samples). Squaring `H₀` squares its
/// condition: singular values below `1e-7 σ₁` are not resolved and cap the
/// order. For the bootstrap's replicates of noisy data (full rank, realized
/// at the nominal order); the nominal realization takes the SVD.
pub(crate) fn realize_by(
    h0: MatRef<'_, f64>,
    h1: MatRef<'_, f64>,
    n_outputs: usize,
    dt: f64,
    max_order: usize,
    gram: bool,
) -> Result<Realization, Error> {
    assert_eq!(h0.shape(), h1.shape(), "realize: H0 and H1 differ in shape");
    assert!(
        n_outputs > 0 && n_outputs <= h0.nrows(),
        "realize: bad output count"
    );
    let order_of = |singular_values: &[f64], ratio: f64| {
        let s0 = singular_values.first().copied().unwrap_or(0.0);
        let rank = singular_values
            .iter()
            .take_while(|&&s| s > ratio * s0)
            .count();
        max_order.min(rank)
    };
    let (singular_values, u_top, m) = if gram {
        let r = h0.nrows();
        let evd = product(h0, h0.transpose())
            .self_adjoint_eigen(faer::Side::Lower)
            .map_err(|_| Error::NoConvergence {
                what: "eigendecomposition of the Hankel Gram matrix",
            })?;
        // nondecreasing eigenvalues: the largest singular value is the last
        let lambda = evd.S().column_vector();
        let sv: Vec<f64> = (0..r).rev().map(|i| lambda[i].max(0.0).sqrt()).collect();
        let n = order_of(&sv, 1e-7);
        let u = Mat::<f64>::from_fn(r, n, |i, j| evd.U()[(i, r - 1 - j)]);
        let ut_cross = product(u.transpose(), product(h1, h0.transpose()).as_ref());
        let mut m = product(ut_cross.as_ref(), u.as_ref());
        for j in 0..n {
            for i in 0..n {
                m[(i, j)] /= sv[j];
            }
        }
        (sv, u.as_ref().subrows(0, n_outputs).to_owned(), m)
    } else {
        let svd = h0.thin_svd().map_err(|_| Error::NoConvergence {
            what: "SVD of the block Hankel matrix",
        })?;
        let k = h0.nrows().min(h0.ncols());
        let sv: Vec<f64> = (0..k).map(|i| svd.S().column_vector()[i]).collect();
        let n = order_of(&sv, RANK_RATIO);
        let u = svd.U().subcols(0, n);
        let uh1 = product(u.transpose(), h1);
        let m = product(uh1.as_ref(), svd.V().subcols(0, n));
        (sv, u.subrows(0, n_outputs).to_owned(), m)
    };
    Ok(Realization {
        dt,
        singular_values,
        max_order: m.nrows(),
        u_top,
        m,
    })
}

impl Realization {
    /// Number of output channels `p`.
    pub fn n_outputs(&self) -> usize {
        self.u_top.nrows()
    }

    /// The discrete state matrix `A_n` and output matrix `C_n` at `order`.
    pub fn matrices(&self, order: usize) -> Result<(Mat<f64>, Mat<f64>), Error> {
        if order == 0 || order > self.max_order {
            return Err(Error::RankTooLow {
                rank: self.max_order,
                order,
                ratio: RANK_RATIO,
            });
        }
        let s = &self.singular_values;
        let a = Mat::<f64>::from_fn(order, order, |i, j| {
            self.m[(i, j)] / (s[i].sqrt() * s[j].sqrt())
        });
        let c = Mat::<f64>::from_fn(self.n_outputs(), order, |i, j| {
            self.u_top[(i, j)] * s[j].sqrt()
        });
        Ok((a, c))
    }

    /// The modes of the realization at `order`: continuous eigenvalues
    /// `ln(μ)/Δt` of each discrete pole `μ` (the ZOH relation pole by pole),
    /// shapes `C_n ψ` over the output channels. Poles at the origin or with
    /// `|arg μ| ≥ π (1 − nyquist_margin)` (at Nyquist, e.g. negative real) have
    /// no continuous equivalent and are left out.
    pub fn modes(
        &self,
        order: usize,
        modal: &ModalParams,
        nyquist_margin: f64,
    ) -> Result<ModalAnalysis, Error> {
        let (a, c) = self.matrices(order)?;
        let evd = a.eigen().map_err(|_| Error::NoConvergence {
            what: "eigendecomposition of the realized A",
        })?;
        let mu = evd.S().column_vector();
        let psi = evd.U();
        let scale = (0..order).map(|i| mu[i].norm()).fold(0.0, f64::max);
        let limit = std::f64::consts::PI * (1.0 - nyquist_margin);
        let kept: Vec<usize> = (0..order)
            .filter(|&i| {
                let z = mu[i];
                z.norm() > 1e-12 * scale && z.im.atan2(z.re).abs() < limit
            })
            .collect();
        let lambda: Vec<C64> = kept
            .iter()
            .map(|&i| {
                let z = mu[i];
                C64::new(z.norm().ln() / self.dt, z.im.atan2(z.re) / self.dt)
            })
            .collect();
        let p = self.n_outputs();
        let shapes = Mat::<C64>::from_fn(p, kept.len(), |r, k| {
            let col = kept[k];
            let mut acc = C64::new(0.0, 0.0);
            for j in 0..order {
                acc += psi[(j, col)] * c[(r, j)];
            }
            acc
        });
        Ok(modes_from_eigen(&lambda, shapes.as_ref(), modal)?)
    }

    /// The order with the largest relative drop `σ_n / σ_{n+1}` of the
    /// singular values, among even orders `2 ≤ n ≤ max_order` (a first guess
    /// of the model order; the stabilization diagram is the better judge).
    pub fn order_from_gap(&self) -> usize {
        let s = &self.singular_values;
        let mut best = (2.min(self.max_order), 0.0);
        let mut n = 2;
        while n <= self.max_order && n < s.len() {
            let ratio = s[n - 1] / s[n].max(f64::MIN_POSITIVE);
            if ratio > best.1 {
                best = (n, ratio);
            }
            n += 2;
        }
        best.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Gram-matrix realization of the bootstrap (`realize_by(.., true)`)
    /// equals the SVD one:
    /// on a noisy 3-channel record of two damped modes (1 % noise, a
    /// deterministic pseudo-random sequence), the poles at orders 4 and 8
    /// agree to 1e-9 relative (the Gram route loses √ε of the SVD's
    /// precision in the singular vectors, about 1e-8 of σ₁, far below the
    /// 1e-3 scatter the bootstrap measures).
    #[test]
    fn gram_realization_matches_the_svd_realization() {
        let (p, n, i, dt) = (3, 1200, 10, 0.02);
        let mut seed = 1u64;
        let mut noise = || {
            // xorshift64: uniform in [-0.5, 0.5)
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let y = Mat::<f64>::from_fn(p, n, |c, k| {
            let t = k as f64 * dt;
            let shape = [[1.0, 0.4], [0.6, -1.0], [0.2, 0.9]][c];
            shape[0] * (-0.1 * t).exp() * (6.0 * t).cos()
                + shape[1] * (-0.3 * t).exp() * (15.0 * t + 0.5).cos()
        });
        let y = Mat::<f64>::from_fn(p, n, |c, k| y[(c, k)] + 0.02 * noise());
        let cols = n - i;
        let h0 = Mat::<f64>::from_fn(p * i, cols, |r, t| y[(r % p, t + r / p)]);
        let h1 = Mat::<f64>::from_fn(p * i, cols, |r, t| y[(r % p, t + r / p + 1)]);
        let svd = realize(h0.as_ref(), h1.as_ref(), p, dt, 8).unwrap();
        let gram = realize_by(h0.as_ref(), h1.as_ref(), p, dt, 8, true).unwrap();
        let modal = ModalParams::named(vec!["a".into(), "b".into(), "c".into()]);
        for order in [4, 8] {
            let a = svd.modes(order, &modal, 0.02).unwrap();
            let b = gram.modes(order, &modal, 0.02).unwrap();
            assert_eq!(a.modes.len(), b.modes.len());
            for (x, z) in a.modes.iter().zip(&b.modes) {
                let d = (x.eigenvalue - z.eigenvalue).norm() / x.eigenvalue.norm();
                assert!(
                    d < 1e-9,
                    "order {order}: {:?} against {:?}",
                    x.eigenvalue,
                    z.eigenvalue
                );
            }
        }
    }
}
