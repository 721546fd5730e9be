//! Zero-order hold: discrete `A_d` ↔ continuous `A_c` by the principal matrix logarithm and exponential.
//!
//! `A_d = exp(A_c Δt)`, so `A_c = log(A_d)/Δt` with the principal logarithm,
//! computed from the eigendecomposition `A_d = U Λ U⁻¹`:
//! `log A_d = U diag(ln λ_i) U⁻¹` (real part; the imaginary part is round-off
//! for a real matrix whose eigenvalues avoid the closed negative real axis).
//! Guards: the angle of every `λ_i` must stay below `π (1 − margin)` (a mode
//! at or above Nyquist otherwise), `|λ_i| > 0`, the eigenvector condition
//! number, the size of the discarded imaginary part and the round trip
//! `exp(A_c Δt) ≈ A_d` (exponential by scaling and squaring, Padé 13,
//! Higham 2005).

use faer::complex::Complex;
use faer::linalg::matmul::matmul;
use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{Accum, Mat, MatRef, Par};

use crate::Error;

/// Complex f64.
pub type C64 = Complex<f64>;

/// Knobs of the ZOH conversion and its guards.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZohParams {
    /// Reject discrete eigenvalues whose angle exceeds `π (1 − nyquist_margin)`
    /// (a damped frequency above `(1 − margin)` × Nyquist), e.g. 0.02.
    pub nyquist_margin: f64,
    /// Largest accepted eigenvector condition number `‖U‖_F ‖U⁻¹‖_F`, e.g. 1e10.
    pub max_eigenvector_condition: f64,
    /// Largest accepted `max|Im log A_d| / max|log A_d|`, e.g. 1e-6.
    pub max_imaginary: f64,
    /// Largest accepted `‖exp(A_c Δt) − A_d‖_F / ‖A_d‖_F`, e.g. 1e-8.
    pub max_round_trip_error: f64,
}

impl ZohParams {
    /// The guards used by `rotorsid identify`: margin 0.02, eigenvector
    /// condition 1e10, imaginary part 1e-6, round trip 1e-8.
    pub fn standard() -> Self {
        ZohParams {
            nyquist_margin: 0.02,
            max_eigenvector_condition: 1e10,
            max_imaginary: 1e-6,
            max_round_trip_error: 1e-8,
        }
    }
}

/// What the guards measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZohDiagnostics {
    /// `max|Im log A_d| / max|log A_d|` (round-off for a valid logarithm).
    pub max_imaginary: f64,
    /// `‖U‖_F ‖U⁻¹‖_F` of the eigenvectors (≥ n; large for nearly defective `A_d`).
    pub eigenvector_condition: f64,
    /// `‖exp(A_c Δt) − A_d‖_F / ‖A_d‖_F`.
    pub round_trip_error: f64,
    /// Largest `|arg λ_d| / π` (1 means at Nyquist).
    pub max_angle_fraction: f64,
}

/// The continuous-time model of a discrete one.
#[derive(Debug, Clone)]
pub struct Continuous {
    /// Continuous state matrix `A_c = log(A_d)/Δt` [1/s].
    pub a_c: Mat<f64>,
    /// Sample interval Δt [s].
    pub dt: f64,
    /// Eigenvalues of `A_d` (dimensionless), in faer's order.
    pub discrete_eigenvalues: Vec<C64>,
    /// Eigenvalues of `A_c`, `ln(λ_d)/Δt` [1/s], same order.
    pub eigenvalues: Vec<C64>,
    /// Eigenvectors (columns, unit 2-norm), shared by `A_d` and `A_c`
    /// (`n × R` after a rank-`R` truncation, see `to_continuous`).
    pub eigenvectors: Mat<C64>,
    /// The guards' measurements.
    pub diagnostics: ZohDiagnostics,
}

fn frobenius(m: MatRef<'_, f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s += m[(i, j)] * m[(i, j)];
        }
    }
    s.sqrt()
}

fn frobenius_c(m: MatRef<'_, C64>) -> f64 {
    let mut s = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s += m[(i, j)].norm_sqr();
        }
    }
    s.sqrt()
}

/// Continuous-time equivalent of `A_d` under zero-order hold (see the module docs).
pub fn discrete_to_continuous(
    a_d: MatRef<'_, f64>,
    dt: f64,
    params: &ZohParams,
) -> Result<Continuous, Error> {
    let n = a_d.nrows();
    assert_eq!(n, a_d.ncols(), "discrete_to_continuous: A_d must be square");
    assert!(
        dt > 0.0 && dt.is_finite(),
        "discrete_to_continuous: dt must be > 0"
    );
    let evd = a_d.eigen().map_err(|_| Error::NoConvergence {
        what: "eigendecomposition of A_d",
    })?;
    let u = evd.U().to_owned();
    let discrete_eigenvalues: Vec<C64> = (0..n).map(|i| evd.S().column_vector()[i]).collect();
    let scale = discrete_eigenvalues
        .iter()
        .map(|l| l.norm())
        .fold(1.0, f64::max);
    let nyquist_hz = 0.5 / dt;
    let limit = 1.0 - params.nyquist_margin;
    let mut max_angle_fraction: f64 = 0.0;
    for l in &discrete_eigenvalues {
        if !(l.norm() > 1e-12 * scale) {
            return Err(Error::ZeroEigenvalue { re: l.re, im: l.im });
        }
        let fraction = l.im.atan2(l.re).abs() / std::f64::consts::PI;
        max_angle_fraction = max_angle_fraction.max(fraction);
        if fraction >= limit {
            return Err(Error::AboveNyquist {
                re: l.re,
                im: l.im,
                fraction,
                limit,
                nyquist_hz,
            });
        }
    }
    let eigenvalues: Vec<C64> = discrete_eigenvalues
        .iter()
        .map(|l| C64::new(l.norm().ln() / dt, l.im.atan2(l.re) / dt))
        .collect();
    let u_inv = u.partial_piv_lu().inverse();
    let eigenvector_condition = frobenius_c(u.as_ref()) * frobenius_c(u_inv.as_ref());
    if !(eigenvector_condition <= params.max_eigenvector_condition) {
        return Err(Error::LogarithmUnreliable {
            reason: format!(
                "eigenvector condition number {eigenvector_condition:.3e} above {:.3e} (A_d nearly defective)",
                params.max_eigenvector_condition
            ),
        });
    }
    // A_c = U diag(λ_c) U⁻¹
    let mut ul = u.clone();
    for j in 0..n {
        for i in 0..n {
            ul[(i, j)] *= eigenvalues[j];
        }
    }
    let mut ac_c = Mat::<C64>::zeros(n, n);
    matmul(
        ac_c.as_mut(),
        Accum::Replace,
        ul.as_ref(),
        u_inv.as_ref(),
        C64::new(1.0, 0.0),
        Par::Seq,
    );
    let mut max_re: f64 = 0.0;
    let mut max_im: f64 = 0.0;
    for j in 0..n {
        for i in 0..n {
            max_re = max_re.max(ac_c[(i, j)].re.abs());
            max_im = max_im.max(ac_c[(i, j)].im.abs());
        }
    }
    let max_imaginary = if max_re > 0.0 { max_im / max_re } else { 0.0 };
    if !(max_imaginary <= params.max_imaginary) {
        return Err(Error::LogarithmUnreliable {
            reason: format!(
                "imaginary part {max_imaginary:.3e} of the logarithm above {:.3e}",
                params.max_imaginary
            ),
        });
    }
    let a_c = Mat::<f64>::from_fn(n, n, |i, j| ac_c[(i, j)].re);
    let back = matrix_exp((&a_c * faer::Scale(dt)).as_ref());
    let round_trip_error =
        frobenius((&back - a_d).as_ref()) / frobenius(a_d).max(f64::MIN_POSITIVE);
    if !(round_trip_error <= params.max_round_trip_error) {
        return Err(Error::LogarithmUnreliable {
            reason: format!(
                "round trip ‖exp(A_c Δt) − A_d‖/‖A_d‖ = {round_trip_error:.3e} above {:.3e}",
                params.max_round_trip_error
            ),
        });
    }
    Ok(Continuous {
        a_c,
        dt,
        discrete_eigenvalues,
        eigenvalues,
        eigenvectors: u,
        diagnostics: ZohDiagnostics {
            max_imaginary,
            eigenvector_condition,
            round_trip_error,
            max_angle_fraction,
        },
    })
}

/// `A_d = exp(A_c Δt)`: the discrete matrix of a continuous one under zero-order hold.
pub fn continuous_to_discrete(a_c: MatRef<'_, f64>, dt: f64) -> Mat<f64> {
    matrix_exp((a_c * faer::Scale(dt)).as_ref())
}

/// Matrix exponential by scaling and squaring with the degree-13 Padé
/// approximant (Higham 2005, "The scaling and squaring method for the matrix
/// exponential revisited"); accurate to a few ulps times κ for normal use.
pub fn matrix_exp(a: MatRef<'_, f64>) -> Mat<f64> {
    let n = a.nrows();
    assert_eq!(n, a.ncols(), "matrix_exp: matrix must be square");
    const B: [f64; 14] = [
        64764752532480000.0,
        32382376266240000.0,
        7771770303897600.0,
        1187353796428800.0,
        129060195264000.0,
        10559470521600.0,
        670442572800.0,
        33522128640.0,
        1323241920.0,
        40840800.0,
        960960.0,
        16380.0,
        182.0,
        1.0,
    ];
    const THETA_13: f64 = 5.371920351148152;
    // 1-norm
    let norm1 = (0..n)
        .map(|j| (0..n).map(|i| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    assert!(norm1.is_finite(), "matrix_exp: non-finite matrix");
    let s = if norm1 > THETA_13 {
        (norm1 / THETA_13).log2().ceil() as i32
    } else {
        0
    };
    let scale = 0.5f64.powi(s);
    let a = a * faer::Scale(scale);
    let mul = |x: &Mat<f64>, y: &Mat<f64>| {
        let mut out = Mat::<f64>::zeros(n, n);
        matmul(
            out.as_mut(),
            Accum::Replace,
            x.as_ref(),
            y.as_ref(),
            1.0,
            Par::Seq,
        );
        out
    };
    let ident = Mat::<f64>::identity(n, n);
    let a2 = mul(&a, &a);
    let a4 = mul(&a2, &a2);
    let a6 = mul(&a4, &a2);
    let lin = |c6: f64, c4: f64, c2: f64, c0: f64| -> Mat<f64> {
        Mat::<f64>::from_fn(n, n, |i, j| {
            c6 * a6[(i, j)] + c4 * a4[(i, j)] + c2 * a2[(i, j)] + c0 * ident[(i, j)]
        })
    };
    let u_inner = mul(&a6, &lin(B[13], B[11], B[9], 0.0)) + lin(B[7], B[5], B[3], B[1]);
    let u = mul(&a, &u_inner);
    let v = mul(&a6, &lin(B[12], B[10], B[8], 0.0)) + lin(B[6], B[4], B[2], B[0]);
    let p = &v + &u;
    let q = &v - &u;
    let mut r = q.partial_piv_lu().solve(p.as_ref());
    for _ in 0..s {
        r = mul(&r, &r);
    }
    r
}
