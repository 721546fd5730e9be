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
/// hinge has been articulated out, so stored as three 3×3 blocks.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ArticulatedInertia {
    /// Angular–angular block (symmetric) [kg m²].
    pub(crate) a: Matrix3<f64>,
    /// Angular–linear block [kg m].
    pub(crate) b: Matrix3<f64>,
    /// Linear–linear block (symmetric) [kg].
    pub(crate) c: Matrix3<f64>,
}

impl ArticulatedInertia {
    /// The rigid-body inertia `i`: `A = I_O`, `B = [mc]×`, `C = m 1`.
    #[inline]
    pub(crate) fn from_rigid(i: &Inertia) -> Self {
        Self {
            a: i.io,
            b: i.mc.cross_matrix(),
            c: Matrix3::from_diagonal_element(i.m),
        }
    }
    /// `I V`.
    #[inline]
    pub(crate) fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            n: self.a * v.w + self.b * v.v,
            f: self.b.tr_mul(&v.w) + self.c * v.v,
        }
    }
    /// `self += o − s u uᵀ` (the articulated inertia of a child seen through its hinge).
    #[inline]
    pub(crate) fn add_minus_rank1(&mut self, o: &Self, u: &Force, s: f64) {
        let un = u.n * s;
        let uf = u.f * s;
        self.a += o.a - un * u.n.transpose();
        self.b += o.b - un * u.f.transpose();
        self.c += o.c - uf * u.f.transpose();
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
