//! The exact thin-airfoil references the unsteady model is judged against:
//! Bessel functions J₀, J₁, Y₀, Y₁, Theodorsen's function C(k) and Wagner's
//! indicial function φ(s) by the inverse transform of C(k).
//!
//! These are reference evaluations for tests and validation, not for a step
//! loop (one [`wagner`] value costs thousands of C(k) evaluations).
//!
//! # Bessel functions
//! For x ≤ 12 the power series (Abramowitz & Stegun 9.1.10, 9.1.11):
//! J₀ = Σ (−x²/4)ᵐ/(m!)², J₁ = (x/2) Σ (−x²/4)ᵐ/(m!(m+1)!),
//! Y₀ = (2/π)(ln(x/2) + γ) J₀ + (2/π) Σ_{m≥1} (−1)^{m+1} H_m (x²/4)ᵐ/(m!)²,
//! Y₁ = −2/(πx) + (2/π) ln(x/2) J₁ − (1/π) Σ_{m≥0} (−1)ᵐ (ψ(m+1) + ψ(m+2)) (x/2)^{2m+1}/(m!(m+1)!)
//! (H_m the harmonic numbers, ψ(n) = −γ + H_{n−1}); above, Hankel's
//! asymptotic expansion (A&S 9.2.5–9.2.10) summed to its smallest term. At
//! x = 12 the largest series term is about 4·10³ (cancellation error about
//! 10⁻¹²) and the asymptotic series' smallest term about e⁻²⁴; the two are
//! tested against each other there.

use std::f64::consts::PI;

/// Euler–Mascheroni constant γ.
const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// Below or at this argument the power series are used, above it the
/// asymptotic expansion.
pub const SERIES_LIMIT: f64 = 12.0;

/// J₀(x), J₁(x), Y₀(x), Y₁(x) of Bessel's first and second kind, for x > 0
/// (Y is singular at 0; J at x = 0 is (1, 0)).
///
/// # Panics
/// If x is not positive and finite (a programming error: the references are
/// evaluated on grids the caller chooses).
pub fn bessel_j0_j1_y0_y1(x: f64) -> [f64; 4] {
    assert!(
        x > 0.0 && x.is_finite(),
        "bessel_j0_j1_y0_y1: x = {x} must be positive and finite"
    );
    if x <= SERIES_LIMIT {
        bessel_series(x)
    } else {
        bessel_asymptotic(x)
    }
}

/// The power series of J₀, J₁, Y₀, Y₁ (accurate for x ≲ 15).
pub fn bessel_series(x: f64) -> [f64; 4] {
    let q = 0.25 * x * x;
    let half = 0.5 * x;
    // term_m = (−q)^m/(m!)² for J0, (x/2)(−q)^m/(m!(m+1)!) for J1
    let mut t0 = 1.0;
    let mut t1 = half;
    let (mut j0, mut j1) = (t0, t1);
    let mut y0_sum = 0.0;
    // ψ(1) + ψ(2) = −2γ + 1
    let mut harmonic = 0.0; // H_m
    let mut y1_sum = (-2.0 * EULER_GAMMA + 1.0) * t1;
    let mut m = 0.0;
    loop {
        m += 1.0;
        t0 *= -q / (m * m);
        t1 *= -q / (m * (m + 1.0));
        harmonic += 1.0 / m;
        j0 += t0;
        j1 += t1;
        // (−1)^{m+1} H_m q^m/(m!)² = −H_m t0
        y0_sum -= harmonic * t0;
        // ψ(m+1) + ψ(m+2) = −2γ + 2H_m + 1/(m+1)
        y1_sum += (-2.0 * EULER_GAMMA + 2.0 * harmonic + 1.0 / (m + 1.0)) * t1;
        if (m > q.sqrt() && t0.abs() + t1.abs() < 1e-18) || m > 300.0 {
            break;
        }
    }
    let log_half = half.ln();
    let y0 = (2.0 / PI) * ((log_half + EULER_GAMMA) * j0 + y0_sum);
    let y1 = -2.0 / (PI * x) + (2.0 / PI) * log_half * j1 - y1_sum / PI;
    [j0, j1, y0, y1]
}

/// Hankel's asymptotic expansion of J₀, J₁, Y₀, Y₁ (accurate for x ≳ 10),
/// summed until the terms stop decreasing.
pub fn bessel_asymptotic(x: f64) -> [f64; 4] {
    let pq = |n: f64| {
        let mu = 4.0 * n * n;
        let (mut p, mut q) = (1.0, 0.0);
        let mut term: f64 = 1.0;
        let mut k = 0.0;
        loop {
            k += 1.0;
            let odd = 2.0 * k - 1.0;
            let next = term * (mu - odd * odd) / (k * 8.0 * x);
            if next.abs() >= term.abs() || next.abs() < 1e-18 {
                break;
            }
            term = next;
            // a_k enters P (k even) or Q (k odd) with alternating signs
            match (k as u64) % 4 {
                1 => q += term,
                2 => p -= term,
                3 => q -= term,
                _ => p += term,
            }
        }
        (p, q)
    };
    let amp = (2.0 / (PI * x)).sqrt();
    let (p0, q0) = pq(0.0);
    let (p1, q1) = pq(1.0);
    let chi0 = x - 0.25 * PI;
    let chi1 = x - 0.75 * PI;
    let (s0, c0) = chi0.sin_cos();
    let (s1, c1) = chi1.sin_cos();
    [
        amp * (p0 * c0 - q0 * s0),
        amp * (p1 * c1 - q1 * s1),
        amp * (p0 * s0 + q0 * c0),
        amp * (p1 * s1 + q1 * c1),
    ]
}

/// Theodorsen's function C(k) = F + iG = H₁⁽²⁾(k)/(H₁⁽²⁾(k) + i H₀⁽²⁾(k))
/// at reduced frequency k = ωb/U = ωc/(2U) ≥ 0 (b the half chord), returned
/// as (F, G). C(0) = 1, C(∞) = 1/2; G < 0 (the circulatory lift lags).
///
/// # Panics
/// If k is negative or not finite (C(−k) is the conjugate of C(k)).
pub fn theodorsen(k: f64) -> (f64, f64) {
    assert!(
        k >= 0.0 && k.is_finite(),
        "theodorsen: k = {k} must be non-negative and finite"
    );
    if k == 0.0 {
        return (1.0, 0.0);
    }
    let [j0, j1, y0, y1] = bessel_j0_j1_y0_y1(k);
    let (a, b) = (j1 + y0, y1 - j0);
    let den = a * a + b * b;
    ((j1 * a + y1 * b) / den, -(y1 * y0 + j1 * j0) / den)
}

/// Gauss–Legendre nodes and weights on [−1, 1], 8 points.
const GAUSS8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// Upper limit of the inverse-transform integrals in k.
pub const WAGNER_K_MAX: f64 = 400.0;

/// ∫₀^K f(k) dk by 8-point Gauss–Legendre on panels graded geometrically
/// towards k = 0 (where C(k) has its k ln k behaviour) and at most
/// `max_width` wide (a quarter of the oscillation period).
fn integrate_k(max_width: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    let mut panel = |lo: f64, hi: f64| {
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        GAUSS8
            .iter()
            .map(|&(x, w)| w * f(mid + half * x))
            .sum::<f64>()
            * half
    };
    let mut total = 0.0;
    // [0, 1e-10], then panels growing by √10 until they reach max_width,
    // then panels of max_width up to WAGNER_K_MAX
    let mut lo = 0.0;
    let mut hi = 1e-10;
    while hi - lo < max_width {
        total += panel(lo, hi);
        lo = hi;
        hi *= 10.0_f64.sqrt();
    }
    let n = ((WAGNER_K_MAX - lo) / max_width).ceil() as usize;
    let h = (WAGNER_K_MAX - lo) / n as f64;
    for i in 0..n {
        total += panel(lo + i as f64 * h, lo + (i + 1) as f64 * h);
    }
    total
}

/// Panel width for an oscillation cos(ks) or sin(ks).
fn panel_width(s: f64) -> f64 {
    (0.5 * PI / s.max(1e-3)).min(0.5)
}

/// Wagner's function φ(s): the circulatory lift of a flat plate after a
/// unit step in angle of attack, relative to its steady value, at s = Ut/b
/// half-chords travelled (φ(0) = 1/2, φ(∞) = 1), from the sine transform of
/// Re C(k): φ(s) = 1/2 + (2/π) ∫₀^∞ (F(k) − 1/2)/k · sin(ks) dk
/// (F − 1/2 decays like k⁻², so truncating at [`WAGNER_K_MAX`] costs about
/// 10⁻⁶). [`wagner_from_imaginary`] is the independent cosine form.
///
/// # Panics
/// If s is negative or not finite.
pub fn wagner(s: f64) -> f64 {
    assert!(s >= 0.0 && s.is_finite(), "wagner: s = {s}");
    if s == 0.0 {
        return 0.5;
    }
    0.5 + (2.0 / PI)
        * integrate_k(panel_width(s), |k| {
            let (f, _) = theodorsen(k);
            (f - 0.5) / k * (k * s).sin()
        })
}

/// Wagner's function from the cosine transform of Im C(k):
/// φ(s) = 1 + (2/π) ∫₀^∞ G(k)/k · cos(ks) dk (G/k has a log singularity at
/// 0 and decays like k⁻²; truncation costs about 10⁻⁴/(s K) for s > 0 and
/// 2·10⁻⁴ at s = 0). Independent of [`wagner`] (the other half of C(k)).
///
/// # Panics
/// If s is negative or not finite.
pub fn wagner_from_imaginary(s: f64) -> f64 {
    assert!(s >= 0.0 && s.is_finite(), "wagner_from_imaginary: s = {s}");
    1.0 + (2.0 / PI)
        * integrate_k(panel_width(s), |k| {
            let (_, g) = theodorsen(k);
            g / k * (k * s).cos()
        })
}
