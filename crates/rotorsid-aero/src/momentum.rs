//! Momentum theory: thrust coefficient against axial induction with the
//! Glauert/Buhl high-induction correction, its inverse, Prandtl's loss factor,
//! and Brent's bracketed root finder used by the solvers.

use std::f64::consts::PI;

/// Induction above which Buhl's empirical parabola replaces momentum theory.
pub const A_CRITICAL: f64 = 0.4;

/// Local thrust coefficient of an annulus with loss factor `f` at axial
/// induction `a`: momentum theory C_T = 4 F a (1 − a) for a ≤ 0.4, Buhl's
/// parabola C_T = 8/9 + (4F − 40/9) a + (50/9 − 4F) a² above (tangent at 0.4,
/// C_T = 2 at a = 1). `f = 1` gives the rotor-level relation.
pub fn thrust_coefficient(a: f64, f: f64) -> f64 {
    if a <= A_CRITICAL {
        4.0 * f * a * (1.0 - a)
    } else {
        8.0 / 9.0 + (4.0 * f - 40.0 / 9.0) * a + (50.0 / 9.0 - 4.0 * f) * a * a
    }
}

/// dC_T/da of [`thrust_coefficient`].
pub fn thrust_coefficient_slope(a: f64, f: f64) -> f64 {
    if a <= A_CRITICAL {
        4.0 * f * (1.0 - 2.0 * a)
    } else {
        (4.0 * f - 40.0 / 9.0) + 2.0 * (50.0 / 9.0 - 4.0 * f) * a
    }
}

/// The axial induction whose momentum thrust coefficient is `ct` (inverse of
/// [`thrust_coefficient`], physical branch), clamped to [−1, 1]. `f` > 0.
pub fn induction_from_thrust_coefficient(ct: f64, f: f64) -> f64 {
    let f = f.max(1e-12);
    let ct_crit = 4.0 * f * A_CRITICAL * (1.0 - A_CRITICAL);
    let a = if ct <= ct_crit {
        0.5 * (1.0 - (1.0 - ct / f).max(0.0).sqrt())
    } else {
        let qa = 50.0 / 9.0 - 4.0 * f;
        let qb = 4.0 * f - 40.0 / 9.0;
        let qc = 8.0 / 9.0 - ct;
        (-qb + (qb * qb - 4.0 * qa * qc).max(0.0).sqrt()) / (2.0 * qa)
    };
    a.clamp(-1.0, 1.0)
}

/// Prandtl's tip and hub loss factor F = F_tip·F_hub with
/// F_tip = (2/π) acos(exp(−B (R − r)/(2 r |sin φ|))) and
/// F_hub = (2/π) acos(exp(−B (r − R_hub)/(2 R_hub |sin φ|))).
/// Returns 1 for a disabled loss; never NaN (|sin φ| is floored).
pub fn prandtl_loss(
    n_blades: f64,
    r: f64,
    tip_radius: f64,
    hub_radius: f64,
    sin_phi: f64,
    tip: bool,
    hub: bool,
) -> f64 {
    let s = sin_phi.abs().max(1e-9);
    let mut f = 1.0;
    if tip {
        let x = 0.5 * n_blades * (tip_radius - r).max(0.0) / (r * s);
        f *= 2.0 / PI * (-x).exp().min(1.0).acos();
    }
    if hub && hub_radius > 0.0 {
        let x = 0.5 * n_blades * (r - hub_radius).max(0.0) / (hub_radius * s);
        f *= 2.0 / PI * (-x).exp().min(1.0).acos();
    }
    f
}

/// Outcome of [`brent`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Root {
    pub x: f64,
    pub fx: f64,
    pub iterations: usize,
    pub converged: bool,
}

/// Brent's method on a bracket [a, b] with f(a)·f(b) ≤ 0 (Brent 1973,
/// "zeroin"): bisection safeguarded inverse quadratic interpolation;
/// converges whenever the bracket is valid.
pub(crate) fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    xtol: f64,
    max_iter: usize,
) -> Root {
    for (x, fx) in [(a, fa), (b, fb)] {
        if fx == 0.0 {
            return Root {
                x,
                fx,
                iterations: 0,
                converged: true,
            };
        }
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for it in 0..max_iter {
        if fb * fc > 0.0 {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Root {
                x: b,
                fx: fb,
                iterations: it,
                converged: true,
            };
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
    }
    Root {
        x: b,
        fx: fb,
        iterations: max_iter,
        converged: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buhl_is_tangent_to_momentum_at_the_critical_induction_and_reaches_two_at_one() {
        for f in [0.3, 0.7, 1.0] {
            let below = 4.0 * f * A_CRITICAL * (1.0 - A_CRITICAL);
            let above = 8.0 / 9.0
                + (4.0 * f - 40.0 / 9.0) * A_CRITICAL
                + (50.0 / 9.0 - 4.0 * f) * A_CRITICAL * A_CRITICAL;
            assert!((below - above).abs() < 1e-14, "value jump at F = {f}");
            let s_below = 4.0 * f * (1.0 - 2.0 * A_CRITICAL);
            let s_above = thrust_coefficient_slope(A_CRITICAL + 1e-15, f);
            assert!((s_below - s_above).abs() < 1e-12, "slope jump at F = {f}");
            assert!((thrust_coefficient(1.0, f) - 2.0).abs() < 1e-14);
        }
    }

    #[test]
    fn thrust_coefficient_inverse_round_trips() {
        for f in [0.2, 0.6, 1.0] {
            for k in 0..=90 {
                let a = -0.3 + 1.29 * k as f64 / 90.0;
                let ct = thrust_coefficient(a, f);
                let back = induction_from_thrust_coefficient(ct, f);
                assert!((back - a).abs() < 1e-9, "a = {a}, F = {f}: back {back}");
            }
        }
    }

    #[test]
    fn brent_finds_a_cubic_root_to_tolerance() {
        let f = |x: f64| x * x * x - 2.0 * x - 5.0;
        let r = brent(f, 2.0, 3.0, f(2.0), f(3.0), 1e-13, 100);
        assert!(r.converged);
        assert!((r.x - 2.094_551_481_542_326_5).abs() < 1e-12, "{}", r.x);
        assert!(r.iterations < 15);
    }
}
