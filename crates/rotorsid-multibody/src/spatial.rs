//! Spatial (6-D) vector algebra in the inertial frame, about the inertial origin.
//!
//! A motion vector (twist) is `[ω; v_O]`: angular velocity and the velocity of
//! the body point that momentarily coincides with the inertial origin O. A
//! force vector (wrench) is `[n_O; f]`: moment about O and force. Because every
//! quantity is expressed in the one inertial frame about the one point O, no
//! frame transforms are needed between bodies (Featherstone 2008, ch. 2).

use nalgebra::{Matrix3, Vector3};

/// A spatial motion vector `[ω; v_O]` (twist, joint axis, acceleration).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Angular part (angular velocity [rad/s] or unit axis) in the inertial frame.
    pub w: Vector3<f64>,
    /// Linear part: velocity of the point at the inertial origin [m/s] (or `p × a` for an axis).
    pub v: Vector3<f64>,
}

/// A spatial force vector `[n_O; f]` (wrench, momentum).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    /// Moment about the inertial origin [N m] (or angular momentum [kg m²/s]).
    pub n: Vector3<f64>,
    /// Force [N] (or linear momentum [kg m/s]).
    pub f: Vector3<f64>,
}

/// Spatial inertia of a rigid body (or composite) about the inertial origin,
/// in the inertial frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inertia {
    /// Mass [kg].
    pub m: f64,
    /// First mass moment `m c` about the origin [kg m].
    pub mc: Vector3<f64>,
    /// Rotational inertia about the origin [kg m²].
    pub io: Matrix3<f64>,
}

impl Motion {
    /// The zero twist.
    pub fn zero() -> Self {
        Self::default()
    }
    /// Scalar product with a force vector (power, generalized force).
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.w.dot(&f.n) + self.v.dot(&f.f)
    }
    /// Motion cross product `self ×ₘ other`.
    #[inline]
    pub fn cross_motion(&self, o: &Motion) -> Motion {
        Motion {
            w: self.w.cross(&o.w),
            v: self.w.cross(&o.v) + self.v.cross(&o.w),
        }
    }
    /// Force cross product `self ×* f`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            n: self.w.cross(&f.n) + self.v.cross(&f.f),
            f: self.w.cross(&f.f),
        }
    }
    /// `self + s·o`.
    #[inline]
    pub fn add_scaled(&self, o: &Motion, s: f64) -> Motion {
        Motion {
            w: self.w + o.w * s,
            v: self.v + o.v * s,
        }
    }
    /// Velocity of the point at `x` (inertial frame) moving with this twist [m/s].
    #[inline]
    pub fn point_velocity(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.v + self.w.cross(x)
    }
}

impl Force {
    /// The zero wrench.
    pub fn zero() -> Self {
        Self::default()
    }
    /// A force `f` applied at the point `x` plus a free moment `moment`, about the origin.
    #[inline]
    pub fn at_point(x: &Vector3<f64>, f: &Vector3<f64>, moment: &Vector3<f64>) -> Force {
        Force {
            n: x.cross(f) + moment,
            f: *f,
        }
    }
}

impl std::ops::AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, o: Force) {
        self.n += o.n;
        self.f += o.f;
    }
}

impl std::ops::Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, o: Force) -> Force {
        Force {
            n: self.n + o.n,
            f: self.f + o.f,
        }
    }
}

impl std::ops::Sub for Force {
    type Output = Force;
    #[inline]
    fn sub(self, o: Force) -> Force {
        Force {
            n: self.n - o.n,
            f: self.f - o.f,
        }
    }
}

impl Inertia {
    /// Spatial inertia of a body of mass `m` with centre of mass at `c` and
    /// rotational inertia `ic` about the centre of mass (all inertial frame).
    #[inline]
    pub fn from_body(m: f64, c: &Vector3<f64>, ic: &Matrix3<f64>) -> Self {
        let mc = c * m;
        let io = ic + Matrix3::from_diagonal_element(mc.dot(c)) - mc * c.transpose();
        Self { m, mc, io }
    }
    /// Momentum `I V`.
    #[inline]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            n: self.io * v.w + self.mc.cross(&v.v),
            f: v.v * self.m - self.mc.cross(&v.w),
        }
    }
}

/// Articulated-body inertia `[[A, B], [Bᵀ, C]]` (`[ω; v] → [n; f]`, about
/// the inertial origin, inertial frame): not a rigid-body inertia once a
/// hinge has been articulated out, so stored as its blocks: the symmetric
/// `A` and `C` by their upper triangles `[xx, xy, xz, yy, yz, zz]`, `B`
/// row-major (21 numbers instead of 36; the products below are written out).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ArticulatedInertia {
    /// Angular–angular block (symmetric, upper triangle) [kg m²].
    pub(crate) a: [f64; 6],
    /// Angular–linear block, row-major [kg m].
    pub(crate) b: [f64; 9],
    /// Linear–linear block (symmetric, upper triangle) [kg].
    pub(crate) c: [f64; 6],
}

impl ArticulatedInertia {
    /// The rigid-body inertia `i`: `A = I_O` (its upper triangle),
    /// `B = [mc]×`, `C = m 1`.
    #[inline]
    pub(crate) fn from_rigid(i: &Inertia) -> Self {
        let io = &i.io;
        let (x, y, z) = (i.mc.x, i.mc.y, i.mc.z);
        Self {
            a: [
                io[(0, 0)],
                io[(0, 1)],
                io[(0, 2)],
                io[(1, 1)],
                io[(1, 2)],
                io[(2, 2)],
            ],
            b: [0.0, -z, y, z, 0.0, -x, -y, x, 0.0],
            c: [i.m, 0.0, 0.0, i.m, 0.0, i.m],
        }
    }
    /// `I V`.
    #[inline]
    pub(crate) fn mul_motion(&self, v: &Motion) -> Force {
        let (a, b, c) = (&self.a, &self.b, &self.c);
        let (w0, w1, w2) = (v.w.x, v.w.y, v.w.z);
        let (v0, v1, v2) = (v.v.x, v.v.y, v.v.z);
        Force {
            n: Vector3::new(
                a[0] * w0 + a[1] * w1 + a[2] * w2 + b[0] * v0 + b[1] * v1 + b[2] * v2,
                a[1] * w0 + a[3] * w1 + a[4] * w2 + b[3] * v0 + b[4] * v1 + b[5] * v2,
                a[2] * w0 + a[4] * w1 + a[5] * w2 + b[6] * v0 + b[7] * v1 + b[8] * v2,
            ),
            f: Vector3::new(
                b[0] * w0 + b[3] * w1 + b[6] * w2 + c[0] * v0 + c[1] * v1 + c[2] * v2,
                b[1] * w0 + b[4] * w1 + b[7] * w2 + c[1] * v0 + c[3] * v1 + c[4] * v2,
                b[2] * w0 + b[5] * w1 + b[8] * w2 + c[2] * v0 + c[4] * v1 + c[5] * v2,
            ),
        }
    }
    /// `self += o − s u uᵀ` (the articulated inertia of a child seen through its hinge).
    #[inline]
    pub(crate) fn add_minus_rank1(&mut self, o: &Self, u: &Force, s: f64) {
        let (n0, n1, n2) = (u.n.x, u.n.y, u.n.z);
        let (f0, f1, f2) = (u.f.x, u.f.y, u.f.z);
        let (m0, m1, m2) = (n0 * s, n1 * s, n2 * s);
        let (g0, g1, g2) = (f0 * s, f1 * s, f2 * s);
        let a = [m0 * n0, m0 * n1, m0 * n2, m1 * n1, m1 * n2, m2 * n2];
        let b = [
            m0 * f0,
            m0 * f1,
            m0 * f2,
            m1 * f0,
            m1 * f1,
            m1 * f2,
            m2 * f0,
            m2 * f1,
            m2 * f2,
        ];
        let c = [g0 * f0, g0 * f1, g0 * f2, g1 * f1, g1 * f2, g2 * f2];
        add_diff(&mut self.a, &o.a, &a);
        add_diff(&mut self.b, &o.b, &b);
        add_diff(&mut self.c, &o.c, &c);
    }
}

/// `x += y − z` entry by entry (fixed length: unrolled by the compiler).
#[inline(always)]
fn add_diff<const N: usize>(x: &mut [f64; N], y: &[f64; N], z: &[f64; N]) {
    for ((x, y), z) in x.iter_mut().zip(y).zip(z) {
        *x += y - z;
    }
}

impl std::ops::AddAssign for Inertia {
    #[inline]
    fn add_assign(&mut self, o: Inertia) {
        self.m += o.m;
        self.mc += o.mc;
        self.io += o.io;
    }
}
