//! The immutable [`Model`]: bodies, hinges, springs, named points, the hub and
//! gravity; its validating [`ModelBuilder`] and the crate's [`Error`].

use nalgebra::{Matrix3, Rotation3, SymmetricEigen, Vector3};

/// Tolerance on `|‖axis‖ − 1|` for a hinge axis to count as a unit vector.
pub const AXIS_UNIT_TOL: f64 = 1e-9;

/// Errors of model descriptions, model files and the numerical services
/// (equilibrium) of this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The model has no body (no degree of freedom).
    #[error("the model has no body")]
    EmptyModel,
    /// Two bodies or two points share a name.
    #[error("duplicate {kind} name `{name}`")]
    DuplicateName {
        /// `"body"` or `"point"`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A number in the description is NaN or infinite.
    #[error("`{owner}`: field `{field}` is not finite ({value})")]
    NonFinite {
        /// Body, point or `"hub"`/`"gravity"`.
        owner: String,
        /// The field.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A body's mass is zero or negative.
    #[error("body `{body}`: mass {mass} kg must be > 0")]
    NonPositiveMass {
        /// The body.
        body: String,
        /// Its mass [kg].
        mass: f64,
    },
    /// A body's inertia tensor is not symmetric.
    #[error("body `{body}`: inertia tensor is not symmetric (max asymmetry {asymmetry} kg m²)")]
    InertiaNotSymmetric {
        /// The body.
        body: String,
        /// Largest |I_ij − I_ji| [kg m²].
        asymmetry: f64,
    },
    /// A body's inertia tensor has a non-positive principal moment.
    #[error(
        "body `{body}`: inertia tensor is not positive definite (principal moments {principal:?} kg m²)"
    )]
    InertiaNotPositiveDefinite {
        /// The body.
        body: String,
        /// Principal moments, ascending [kg m²].
        principal: [f64; 3],
    },
    /// A body's principal moments violate `I1 + I2 ≥ I3` (no real mass distribution has them).
    #[error("body `{body}`: principal moments {principal:?} kg m² violate the triangle inequality")]
    InertiaTriangleInequality {
        /// The body.
        body: String,
        /// Principal moments, ascending [kg m²].
        principal: [f64; 3],
    },
    /// A hinge axis is the zero vector.
    #[error("body `{body}`: hinge axis is zero")]
    ZeroAxis {
        /// The body whose hinge it is.
        body: String,
    },
    /// A hinge axis is not a unit vector.
    #[error("body `{body}`: hinge axis {axis:?} has norm {norm}, must be 1")]
    NonUnitAxis {
        /// The body whose hinge it is.
        body: String,
        /// The axis as given.
        axis: [f64; 3],
        /// Its norm.
        norm: f64,
    },
    /// A spring stiffness or damper coefficient is negative.
    #[error("body `{body}`: {field} = {value} must be >= 0")]
    NegativeCoefficient {
        /// The body whose hinge it is.
        body: String,
        /// `"stiffness"` or `"damping"`.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// A body names a parent that does not exist.
    #[error("body `{body}`: parent `{parent}` does not exist")]
    UnknownParent {
        /// The body.
        body: String,
        /// The missing parent's name.
        parent: String,
    },
    /// The parent links form a cycle (not a tree).
    #[error("the parent links form a cycle: {}", bodies.join(" -> "))]
    Cycle {
        /// The bodies on the cycle, in parent order.
        bodies: Vec<String>,
    },
    /// A point is attached to a body that does not exist.
    #[error("point `{point}`: body `{body}` does not exist")]
    UnknownPointBody {
        /// The point.
        point: String,
        /// The missing body's name.
        body: String,
    },
    /// A hub or beam parameter is out of range.
    #[error("{what}: {reason}")]
    InvalidParameter {
        /// Which parameter.
        what: String,
        /// Why it is rejected.
        reason: String,
    },
    /// The model file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The model file is not valid TOML or does not match the format.
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A description error located in a model file. Its message is the
    /// location; the reason is its [`source`](std::error::Error::source),
    /// which a chain printer (`{:#}` of anyhow) adds once.
    #[error("{path}:{line}:{column}: field `{field}`")]
    InFile {
        /// The file.
        path: String,
        /// 1-based line of the offending field.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The offending field (TOML key path).
        field: String,
        /// The underlying description error.
        source: Box<Error>,
    },
    /// Newton iteration for the static equilibrium did not converge.
    #[error(
        "static equilibrium not found: residual {residual:e} N m after {iterations} iterations \
         (tolerance {tolerance:e}); {reason}"
    )]
    EquilibriumNotConverged {
        /// Iterations performed.
        iterations: usize,
        /// Final residual norm [N m].
        residual: f64,
        /// The tolerance asked for [N m].
        tolerance: f64,
        /// What went wrong.
        reason: String,
    },
    /// The mass matrix is not positive definite at some configuration.
    #[error("mass matrix not positive definite at pivot {pivot} (value {value:e})")]
    SingularMassMatrix {
        /// Index of the failing pivot.
        pivot: usize,
        /// The pivot value.
        value: f64,
    },
}

/// The prescribed motion of the hub carrying the root of the chain.
///
/// The hub frame H (rotating with the rotor) is
/// `R_H(t) = R_z(ψ_yaw(t)) · R_y(tilt) · R_x(ψ(t))` in the inertial frame I
/// (x downwind along the untilted shaft, z up, y = z × x), with azimuth
/// `ψ(t) = azimuth0 + speed·t` and yaw `ψ_yaw(t) = yaw0 + yaw_rate·t`. The
/// chain's root frame is `R_0 = R_H · R_y(cone) · R_z(pitch)`: cone leans the
/// blade axis (hub z) towards +x (downwind), pitch turns the whole blade about
/// its own axis, so every hinge axis turns with it. Hub centre at the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hub {
    /// Rotor speed Ω about the shaft (hub x axis) [rad/s].
    pub speed: f64,
    /// Azimuth at t = 0 [rad].
    pub azimuth0: f64,
    /// Shaft tilt: rotation about the yaw frame's y axis [rad].
    pub tilt: f64,
    /// Cone: rotation of the blade root about the hub y axis [rad].
    pub cone: f64,
    /// Blade pitch: rotation about the coned blade axis (root-frame z) [rad].
    pub pitch: f64,
    /// Yaw angle at t = 0, about the inertial z axis [rad].
    pub yaw0: f64,
    /// Prescribed yaw rate [rad/s].
    pub yaw_rate: f64,
}

impl Hub {
    /// A hub turning at `speed` [rad/s] with all angles and the yaw rate zero.
    pub fn spinning(speed: f64) -> Self {
        Self {
            speed,
            azimuth0: 0.0,
            tilt: 0.0,
            cone: 0.0,
            pitch: 0.0,
            yaw0: 0.0,
            yaw_rate: 0.0,
        }
    }

    /// Orientation of the rotating hub frame in the inertial frame at time `t` [s].
    pub fn hub_rotation(&self, t: f64) -> Matrix3<f64> {
        self.hub_rotation_from(&self.yaw_tilt(t), t)
    }

    /// The yaw–tilt part `R_z(ψ_yaw(t)) R_y(tilt)` of [`Hub::hub_rotation`].
    pub(crate) fn yaw_tilt(&self, t: f64) -> Matrix3<f64> {
        let yaw = self.yaw0 + self.yaw_rate * t;
        rot_z(yaw) * rot_y(self.tilt)
    }

    /// [`Hub::hub_rotation`] from its yaw–tilt part `yt`.
    #[inline]
    pub(crate) fn hub_rotation_from(&self, yt: &Matrix3<f64>, t: f64) -> Matrix3<f64> {
        let psi = self.azimuth0 + self.speed * t;
        yt * rot_x(psi)
    }

    /// Angular velocity and acceleration (as [`Hub::angular_velocity`] and
    /// [`Hub::angular_acceleration`]) from the yaw–tilt part `yt`.
    #[inline]
    pub(crate) fn rates_from(&self, yt: &Matrix3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let shaft = yt * Vector3::x();
        (
            Vector3::z() * self.yaw_rate + shaft * self.speed,
            Vector3::z().cross(&shaft) * (self.yaw_rate * self.speed),
        )
    }

    /// Constant orientation of the chain's root frame in the hub frame (cone, then pitch).
    pub fn root_in_hub(&self) -> Matrix3<f64> {
        rot_y(self.cone) * rot_z(self.pitch)
    }

    /// Angular velocity of the hub in the inertial frame at `t` [rad/s].
    pub fn angular_velocity(&self, t: f64) -> Vector3<f64> {
        let yaw = self.yaw0 + self.yaw_rate * t;
        let shaft = rot_z(yaw) * rot_y(self.tilt) * Vector3::x();
        Vector3::z() * self.yaw_rate + shaft * self.speed
    }

    /// Angular acceleration of the hub in the inertial frame at `t` [rad/s²]
    /// (non-zero only with both yaw rate and rotor speed).
    pub fn angular_acceleration(&self, t: f64) -> Vector3<f64> {
        let yaw = self.yaw0 + self.yaw_rate * t;
        let shaft = rot_z(yaw) * rot_y(self.tilt) * Vector3::x();
        Vector3::z().cross(&shaft) * (self.yaw_rate * self.speed)
    }

    fn validate(&self) -> Result<(), Error> {
        let fields = [
            ("speed", self.speed),
            ("azimuth0", self.azimuth0),
            ("tilt", self.tilt),
            ("cone", self.cone),
            ("pitch", self.pitch),
            ("yaw0", self.yaw0),
            ("yaw_rate", self.yaw_rate),
        ];
        for (field, value) in fields {
            if !value.is_finite() {
                return Err(Error::NonFinite {
                    owner: "hub".into(),
                    field,
                    value,
                });
            }
        }
        Ok(())
    }
}

pub(crate) fn rot_x(a: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::x_axis(), a).matrix()
}
pub(crate) fn rot_y(a: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::y_axis(), a).matrix()
}
pub(crate) fn rot_z(a: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::z_axis(), a).matrix()
}

/// A single-axis revolute hinge joining a body to its parent, with a linear
/// rotational spring and damper.
///
/// At angle `q` the child frame is the parent frame rotated by `q` about
/// `axis` (right-hand rule), with its origin at `position`.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Unit hinge axis in the parent frame (equal in the child frame) [-].
    pub axis: Vector3<f64>,
    /// Hinge point (child frame origin) in the parent frame [m].
    pub position: Vector3<f64>,
    /// Rotational spring stiffness [N m/rad].
    pub stiffness: f64,
    /// Spring neutral angle [rad].
    pub neutral: f64,
    /// Linear rotational damper [N m s/rad].
    pub damping: f64,
}

impl Joint {
    /// A hinge about `axis` at `position`, without spring or damper.
    pub fn revolute(axis: Vector3<f64>, position: Vector3<f64>) -> Self {
        Self {
            axis,
            position,
            stiffness: 0.0,
            neutral: 0.0,
            damping: 0.0,
        }
    }
    /// The same hinge with a spring of `stiffness` [N m/rad] and neutral angle `neutral` [rad].
    pub fn with_spring(mut self, stiffness: f64, neutral: f64) -> Self {
        self.stiffness = stiffness;
        self.neutral = neutral;
        self
    }
    /// The same hinge with a damper of `damping` [N m s/rad].
    pub fn with_damper(mut self, damping: f64) -> Self {
        self.damping = damping;
        self
    }
}

/// A rigid body and the hinge joining it to its parent (one degree of freedom).
///
/// The parent is referred to by `P`: an index into the [`Model`]'s bodies in
/// a built model ([`Body`]), a name in a [`ModelBuilder`] description
/// ([`BodySpec`]); `None` is the hub's root frame.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyOf<P> {
    /// Unique name.
    pub name: String,
    /// The parent body (an index or a name, see above); `None` for the hub's root frame.
    pub parent: Option<P>,
    /// Mass [kg].
    pub mass: f64,
    /// Centre of mass in the body frame [m].
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass in the body frame [kg m²].
    pub inertia: Matrix3<f64>,
    /// The hinge to the parent.
    pub joint: Joint,
}

/// A body of a built [`Model`]: its parent is an index into the model's bodies.
pub type Body = BodyOf<usize>;

/// A body (or hub) description for the [`ModelBuilder`]: the parent is named.
pub type BodySpec = BodyOf<String>;

/// A named point fixed in a body (hinge points, aerodynamic sections, markers).
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Unique name.
    pub name: String,
    /// Index of the body carrying it; `None` for the hub's root frame.
    pub body: Option<usize>,
    /// Position in that body's frame [m].
    pub position: Vector3<f64>,
}

/// An immutable, validated multibody model: a tree of bodies on hinges,
/// carried by a hub with prescribed rotation.
///
/// Degree of freedom `i` is the hinge angle of body `i`; every parent has a
/// smaller index than its children.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub(crate) bodies: Vec<Body>,
    pub(crate) points: Vec<Point>,
    pub(crate) hub: Hub,
    pub(crate) gravity: Vector3<f64>,
    /// Per body: which coordinate axis the hinge turns about (0, 1, 2), or 3 for a general axis.
    pub(crate) axis_kind: Vec<u8>,
    /// Per body: whether the inertia tensor is diagonal in the body frame.
    pub(crate) diagonal_inertia: Vec<bool>,
    /// Per body: whether the hinge sits at the parent frame's origin.
    pub(crate) zero_position: Vec<bool>,
    /// Per body: whether the centre of mass is at the body frame's origin.
    pub(crate) zero_com: Vec<bool>,
}

impl Model {
    /// Number of degrees of freedom (= bodies = hinges).
    pub fn n_dof(&self) -> usize {
        self.bodies.len()
    }
    /// The bodies in degree-of-freedom order.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }
    /// The named points.
    pub fn points(&self) -> &[Point] {
        &self.points
    }
    /// The hub motion.
    pub fn hub(&self) -> &Hub {
        &self.hub
    }
    /// Gravity acceleration in the inertial frame [m/s²].
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }
    /// Index of the body called `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }
    /// Index of the point called `name`.
    pub fn point_index(&self, name: &str) -> Option<usize> {
        self.points.iter().position(|p| p.name == name)
    }
    /// Whether the Jacobi integral is conserved (without external loads):
    /// no yaw rate, no damper, and gravity zero or along the shaft.
    pub fn conserves_jacobi_integral(&self) -> bool {
        let shaft = self.hub.hub_rotation(0.0) * Vector3::x();
        self.hub.yaw_rate == 0.0
            && self.gravity.cross(&shaft).norm() == 0.0
            && self.bodies.iter().all(|b| b.joint.damping == 0.0)
    }
    /// A copy with a different hub (for parameter sweeps).
    pub fn with_hub(&self, hub: Hub) -> Result<Model, Error> {
        hub.validate()?;
        let mut m = self.clone();
        m.hub = hub;
        Ok(m)
    }
    /// A copy with different gravity [m/s²].
    pub fn with_gravity(&self, gravity: Vector3<f64>) -> Result<Model, Error> {
        check_vec("gravity", "gravity", &gravity)?;
        let mut m = self.clone();
        m.gravity = gravity;
        Ok(m)
    }
}

/// Validating builder of a [`Model`].
///
/// ```
/// use nalgebra::{Matrix3, Vector3};
/// use rotorsid_multibody::{BodySpec, Hub, Joint, ModelBuilder};
/// let mut b = ModelBuilder::new(Hub::spinning(0.0), Vector3::new(0.0, 0.0, -9.81));
/// b.body(BodySpec {
///     name: "bob".into(),
///     parent: None,
///     mass: 1.0,
///     com: Vector3::new(0.0, 0.0, -1.0),
///     inertia: Matrix3::identity() * 1e-3,
///     joint: Joint::revolute(Vector3::y(), Vector3::zeros()),
/// });
/// b.point("tip", Some("bob"), Vector3::new(0.0, 0.0, -1.0));
/// let model = b.build().unwrap();
/// assert_eq!(model.n_dof(), 1);
/// ```
#[derive(Debug, Clone)]
pub struct ModelBuilder {
    hub: Hub,
    gravity: Vector3<f64>,
    bodies: Vec<BodySpec>,
    points: Vec<(String, Option<String>, Vector3<f64>)>,
}

impl ModelBuilder {
    /// Start a model on `hub` with gravity `gravity` in the inertial frame [m/s²].
    pub fn new(hub: Hub, gravity: Vector3<f64>) -> Self {
        Self {
            hub,
            gravity,
            bodies: Vec::new(),
            points: Vec::new(),
        }
    }
    /// Add a body with its hinge.
    pub fn body(&mut self, spec: BodySpec) -> &mut Self {
        self.bodies.push(spec);
        self
    }
    /// Add a named point at `position` [m] in the frame of body `body`
    /// (`None`: the hub's root frame).
    pub fn point(&mut self, name: &str, body: Option<&str>, position: Vector3<f64>) -> &mut Self {
        self.points
            .push((name.to_string(), body.map(str::to_string), position));
        self
    }
    /// Number of bodies added so far.
    pub fn n_bodies(&self) -> usize {
        self.bodies.len()
    }

    /// Validate and build. Bodies keep their order when every parent comes
    /// before its children; otherwise they are sorted stably into that order.
    pub fn build(&self) -> Result<Model, Error> {
        self.hub.validate()?;
        check_vec("gravity", "gravity", &self.gravity)?;
        if self.bodies.is_empty() {
            return Err(Error::EmptyModel);
        }
        let n = self.bodies.len();
        for (i, b) in self.bodies.iter().enumerate() {
            if self.bodies[..i].iter().any(|o| o.name == b.name) {
                return Err(Error::DuplicateName {
                    kind: "body",
                    name: b.name.clone(),
                });
            }
            validate_body(b)?;
        }
        // Parent indices in declaration order.
        let mut parent_decl = vec![None; n];
        for (i, b) in self.bodies.iter().enumerate() {
            if let Some(p) = &b.parent {
                let j = self
                    .bodies
                    .iter()
                    .position(|o| &o.name == p)
                    .ok_or_else(|| Error::UnknownParent {
                        body: b.name.clone(),
                        parent: p.clone(),
                    })?;
                parent_decl[i] = Some(j);
            }
        }
        // Cycle detection: walk up from each body; more than n steps means a loop.
        for start in 0..n {
            let mut path = vec![start];
            let mut cur = start;
            while let Some(p) = parent_decl[cur] {
                if let Some(k) = path.iter().position(|&x| x == p) {
                    let mut bodies: Vec<String> = path[k..]
                        .iter()
                        .map(|&i| self.bodies[i].name.clone())
                        .collect();
                    bodies.push(self.bodies[p].name.clone());
                    return Err(Error::Cycle { bodies });
                }
                path.push(p);
                cur = p;
            }
        }
        // Stable topological order: repeatedly take the first unplaced body whose parent is placed.
        let mut order = Vec::with_capacity(n);
        let mut placed = vec![false; n];
        while order.len() < n {
            let next = (0..n)
                .find(|&i| !placed[i] && parent_decl[i].is_none_or(|p| placed[p]))
                .expect("acyclic tree always has a placeable body");
            placed[next] = true;
            order.push(next);
        }
        let mut new_index = vec![0; n];
        for (k, &i) in order.iter().enumerate() {
            new_index[i] = k;
        }
        let bodies: Vec<Body> = order
            .iter()
            .map(|&i| {
                let s = &self.bodies[i];
                Body {
                    name: s.name.clone(),
                    parent: parent_decl[i].map(|p| new_index[p]),
                    mass: s.mass,
                    com: s.com,
                    inertia: s.inertia,
                    joint: s.joint.clone(),
                }
            })
            .collect();
        let mut points = Vec::with_capacity(self.points.len());
        for (k, (name, body, pos)) in self.points.iter().enumerate() {
            if self.points[..k].iter().any(|o| &o.0 == name) {
                return Err(Error::DuplicateName {
                    kind: "point",
                    name: name.clone(),
                });
            }
            check_vec(name, "position", pos)?;
            let body = match body {
                None => None,
                Some(bn) => Some(bodies.iter().position(|b| &b.name == bn).ok_or_else(|| {
                    Error::UnknownPointBody {
                        point: name.clone(),
                        body: bn.clone(),
                    }
                })?),
            };
            points.push(Point {
                name: name.clone(),
                body,
                position: *pos,
            });
        }
        let axis_kind = bodies
            .iter()
            .map(|b| {
                let a = b.joint.axis;
                if a == Vector3::x() {
                    0
                } else if a == Vector3::y() {
                    1
                } else if a == Vector3::z() {
                    2
                } else {
                    3
                }
            })
            .collect();
        let diagonal_inertia = bodies
            .iter()
            .map(|b| {
                let i = &b.inertia;
                i[(0, 1)] == 0.0 && i[(0, 2)] == 0.0 && i[(1, 2)] == 0.0
            })
            .collect();
        let zero_position = bodies
            .iter()
            .map(|b| b.joint.position == Vector3::zeros())
            .collect();
        let zero_com = bodies.iter().map(|b| b.com == Vector3::zeros()).collect();
        Ok(Model {
            bodies,
            points,
            hub: self.hub,
            gravity: self.gravity,
            axis_kind,
            diagonal_inertia,
            zero_position,
            zero_com,
        })
    }
}

fn check_vec(owner: &str, field: &'static str, v: &Vector3<f64>) -> Result<(), Error> {
    v.iter()
        .try_for_each(|&value| check_num(owner, field, value))
}

fn check_num(owner: &str, field: &'static str, value: f64) -> Result<(), Error> {
    if !value.is_finite() {
        return Err(Error::NonFinite {
            owner: owner.to_string(),
            field,
            value,
        });
    }
    Ok(())
}

fn validate_body(b: &BodySpec) -> Result<(), Error> {
    let name = &b.name;
    check_num(name, "mass", b.mass)?;
    check_vec(name, "com", &b.com)?;
    for &value in b.inertia.iter() {
        check_num(name, "inertia", value)?;
    }
    check_vec(name, "axis", &b.joint.axis)?;
    check_vec(name, "position", &b.joint.position)?;
    check_num(name, "stiffness", b.joint.stiffness)?;
    check_num(name, "neutral", b.joint.neutral)?;
    check_num(name, "damping", b.joint.damping)?;
    if !(b.mass > 0.0) {
        return Err(Error::NonPositiveMass {
            body: name.clone(),
            mass: b.mass,
        });
    }
    let i = &b.inertia;
    let scale = i.abs().max().max(f64::MIN_POSITIVE);
    let asym = (i - i.transpose()).abs().max();
    if asym > 1e-12 * scale {
        return Err(Error::InertiaNotSymmetric {
            body: name.clone(),
            asymmetry: asym,
        });
    }
    let sym = (i + i.transpose()) * 0.5;
    let mut ev: Vec<f64> = SymmetricEigen::new(sym)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    ev.sort_by(|a, b| a.total_cmp(b));
    let principal = [ev[0], ev[1], ev[2]];
    if !(ev[0] > 0.0) {
        return Err(Error::InertiaNotPositiveDefinite {
            body: name.clone(),
            principal,
        });
    }
    if ev[0] + ev[1] < ev[2] * (1.0 - 1e-12) {
        return Err(Error::InertiaTriangleInequality {
            body: name.clone(),
            principal,
        });
    }
    let norm = b.joint.axis.norm();
    if norm == 0.0 {
        return Err(Error::ZeroAxis { body: name.clone() });
    }
    if (norm - 1.0).abs() > AXIS_UNIT_TOL {
        let a = b.joint.axis;
        return Err(Error::NonUnitAxis {
            body: name.clone(),
            axis: [a.x, a.y, a.z],
            norm,
        });
    }
    for (field, value) in [
        ("stiffness", b.joint.stiffness),
        ("damping", b.joint.damping),
    ] {
        if value < 0.0 {
            return Err(Error::NegativeCoefficient {
                body: name.clone(),
                field,
                value,
            });
        }
    }
    Ok(())
}
