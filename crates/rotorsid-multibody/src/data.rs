//! [`Data`]: every intermediate of the algorithms, preallocated once per model,
//! and read-only accessors for the kinematics it holds.

use nalgebra::{Matrix3, Vector3};

use crate::model::{Hub, Model};
use crate::spatial::{ArticulatedInertia, Force, Inertia, Motion};

/// Which kinematics stage last filled a [`Data`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stage {
    /// Nothing valid.
    Empty,
    /// Positions, orientations, mass matrix (factorized) and hub momentum `b`.
    Configuration,
    /// Also velocities (q̇, twists, momenta, point velocities).
    Velocity,
}

/// Frame in which a point load's force and moment vectors are given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadFrame {
    /// Inertial-frame components.
    Inertial,
    /// Components in the rotating hub frame.
    Hub,
    /// Components in the frame of the body carrying the point.
    Body,
}

/// Preallocated scratch and results of one model evaluation (Model/Data
/// convention: the [`Model`] is never mutated; everything that changes lives here).
///
/// Filled by [`crate::kinematics_hamiltonian`], [`crate::kinematics_second_order`]
/// or [`crate::kinematics`]; read by the accessors below. All inertial-frame
/// vectors are about the inertial origin (the hub centre).
#[derive(Debug, Clone)]
pub struct Data {
    pub(crate) n: usize,
    pub(crate) stage: Stage,
    /// Time of the current evaluation [s].
    pub(crate) t: f64,
    pub(crate) hub_rot: Matrix3<f64>,
    /// The hub the constant rotations below were computed for, the yaw–tilt
    /// rotation `R_z(yaw0) R_y(tilt)` (constant without yaw rate) and the root
    /// frame in the hub frame.
    pub(crate) hub_cache: Option<(Hub, Matrix3<f64>, Matrix3<f64>)>,
    pub(crate) root_rot: Matrix3<f64>,
    pub(crate) hub_twist: Motion,
    pub(crate) hub_acc: Motion,
    pub(crate) q: Vec<f64>,
    pub(crate) qdot: Vec<f64>,
    pub(crate) p: Vec<f64>,
    /// Body orientation in the inertial frame.
    pub(crate) rot: Vec<Matrix3<f64>>,
    /// Body frame origin (hinge point) in the inertial frame [m].
    pub(crate) pos: Vec<Vector3<f64>>,
    /// Joint motion subspace `[a; p × a]` in the inertial frame.
    pub(crate) axis: Vec<Motion>,
    /// Body centre of mass in the inertial frame [m].
    pub(crate) com: Vec<Vector3<f64>>,
    pub(crate) inertia: Vec<Inertia>,
    pub(crate) composite: Vec<Inertia>,
    pub(crate) vel: Vec<Motion>,
    pub(crate) mom: Vec<Force>,
    pub(crate) acc: Vec<Motion>,
    pub(crate) sum_a: Vec<Force>,
    pub(crate) sum_b: Vec<Force>,
    /// External wrenches accumulated per body (about the origin, inertial) [N, N m].
    pub(crate) ext: Vec<Force>,
    /// Whether a load was added since the last configuration (else `ext` is zero).
    pub(crate) ext_loaded: bool,
    /// Extra generalized forces added by the caller [N m].
    pub(crate) gen_force: Vec<f64>,
    /// Mass matrix, row-major n×n [kg m²].
    pub(crate) mass: Vec<f64>,
    /// Cholesky factor (lower, row-major).
    pub(crate) chol: Vec<f64>,
    pub(crate) chol_ok: Option<(usize, f64)>,
    /// Whether `chol` is the factor of the current `mass` (the O(n) paths
    /// skip the factorization; [`crate::second_order_rates_crba`] then forms it on demand).
    pub(crate) chol_valid: bool,
    /// Whether `mass` holds `M(q)` of the current configuration (the O(n)
    /// Hamiltonian and second-order paths do not need it).
    pub(crate) mass_valid: bool,
    /// Articulated-body inertias (inertial frame, about the origin).
    pub(crate) art: Vec<ArticulatedInertia>,
    /// Articulated-body bias momenta `[n; f]` [kg m²/s, kg m/s].
    pub(crate) art_bias: Vec<Force>,
    /// `U_i = I^A_i S_i`.
    pub(crate) aba_u: Vec<Force>,
    /// `1 / (S_i · U_i)` [1/(kg m²)].
    pub(crate) aba_inv_d: Vec<f64>,
    /// `p_i − S_i · p^A_i` [kg m²/s].
    pub(crate) aba_r: Vec<f64>,
    /// Hub-induced generalized momentum `b(q, t)` (p = M q̇ + b) [kg m²/s].
    pub(crate) b: Vec<f64>,
    pub(crate) rhs: Vec<f64>,
    pub(crate) point_pos: Vec<Vector3<f64>>,
    pub(crate) point_vel: Vec<Vector3<f64>>,
}

impl Data {
    /// All buffers for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.n_dof();
        let np = model.points.len();
        Self {
            n,
            stage: Stage::Empty,
            t: 0.0,
            hub_rot: Matrix3::identity(),
            hub_cache: None,
            root_rot: Matrix3::identity(),
            hub_twist: Motion::zero(),
            hub_acc: Motion::zero(),
            q: vec![0.0; n],
            qdot: vec![0.0; n],
            p: vec![0.0; n],
            rot: vec![Matrix3::identity(); n],
            pos: vec![Vector3::zeros(); n],
            axis: vec![Motion::zero(); n],
            com: vec![Vector3::zeros(); n],
            inertia: vec![Inertia::default(); n],
            composite: vec![Inertia::default(); n],
            vel: vec![Motion::zero(); n],
            mom: vec![Force::zero(); n],
            acc: vec![Motion::zero(); n],
            sum_a: vec![Force::zero(); n],
            sum_b: vec![Force::zero(); n],
            ext: vec![Force::zero(); n],
            ext_loaded: false,
            gen_force: vec![0.0; n],
            mass: vec![0.0; n * n],
            chol: vec![0.0; n * n],
            chol_ok: None,
            chol_valid: false,
            mass_valid: false,
            art: vec![ArticulatedInertia::default(); n],
            art_bias: vec![Force::zero(); n],
            aba_u: vec![Force::zero(); n],
            aba_inv_d: vec![0.0; n],
            aba_r: vec![0.0; n],
            b: vec![0.0; n],
            rhs: vec![0.0; n],
            point_pos: vec![Vector3::zeros(); np],
            point_vel: vec![Vector3::zeros(); np],
        }
    }

    /// Number of degrees of freedom this scratch was made for.
    pub fn n_dof(&self) -> usize {
        self.n
    }
    /// Time of the last kinematics evaluation [s].
    pub fn time(&self) -> f64 {
        self.t
    }
    /// Generalized coordinates (hinge angles) of the last evaluation [rad].
    pub fn q(&self) -> &[f64] {
        &self.q
    }
    /// Generalized velocities of the last evaluation [rad/s] (computed from p
    /// in the Hamiltonian form).
    pub fn qdot(&self) -> &[f64] {
        self.assert_stage(Stage::Velocity);
        &self.qdot
    }
    /// Generalized momenta `p = M q̇ + b` of the last evaluation [kg m²/s].
    pub fn p(&self) -> &[f64] {
        self.assert_stage(Stage::Velocity);
        &self.p
    }
    /// Mass matrix `M(q)`, row-major n×n [kg m²], after
    /// [`crate::update_configuration`], [`crate::kinematics`] or
    /// [`crate::update_mass_matrix`]. The Hamiltonian and second-order
    /// kinematics ([`crate::kinematics_hamiltonian`],
    /// [`crate::kinematics_second_order`]) solve in O(n) without forming `M`
    /// (panics then: call `update_mass_matrix`).
    pub fn mass_matrix(&self) -> &[f64] {
        self.assert_stage(Stage::Configuration);
        assert!(
            self.mass_valid,
            "multibody Data: the Hamiltonian kinematics do not form the mass matrix; \
             call update_configuration first"
        );
        &self.mass
    }
    /// Hub-induced momentum `b(q, t) = ∂T/∂q̇ at q̇ = 0` [kg m²/s].
    /// Formed with the mass matrix (see [`Data::mass_matrix`]).
    pub fn hub_momentum(&self) -> &[f64] {
        self.assert_stage(Stage::Configuration);
        assert!(
            self.mass_valid,
            "multibody Data: the Hamiltonian kinematics do not form the hub momentum; \
             call update_configuration first"
        );
        &self.b
    }
    /// `Some((pivot, value))` when the mass matrix failed to factorize in the
    /// last evaluation (round-off on an extreme model); the derivative is then NaN.
    /// After [`crate::hamiltonian_rates`] and [`crate::second_order_rates`] the
    /// pivot is that of the articulated-body solve (`S_i · I^A_i S_i`, body
    /// `i`); after [`crate::update_configuration`] and
    /// [`crate::second_order_rates_crba`] that of the Cholesky factor.
    pub fn mass_matrix_failure(&self) -> Option<(usize, f64)> {
        self.chol_ok
    }
    /// Orientation of the rotating hub frame in the inertial frame.
    pub fn hub_rotation(&self) -> &Matrix3<f64> {
        &self.hub_rot
    }
    /// Orientation of the chain's root frame (hub · cone · pitch) in the inertial frame.
    pub fn root_rotation(&self) -> &Matrix3<f64> {
        &self.root_rot
    }
    /// Hub angular velocity in the inertial frame [rad/s].
    pub fn hub_angular_velocity(&self) -> Vector3<f64> {
        self.hub_twist.w
    }

    /// Orientation of body `i` in the inertial frame (columns: body axes).
    pub fn body_rotation(&self, i: usize) -> &Matrix3<f64> {
        &self.rot[i]
    }
    /// Orientation of body `i` in the hub frame.
    pub fn body_rotation_hub(&self, i: usize) -> Matrix3<f64> {
        self.hub_rot.transpose() * self.rot[i]
    }
    /// Origin (hinge point) of body `i` in the inertial frame [m].
    pub fn body_position(&self, i: usize) -> &Vector3<f64> {
        &self.pos[i]
    }
    /// Centre of mass of body `i` in the inertial frame [m].
    pub fn body_com(&self, i: usize) -> &Vector3<f64> {
        &self.com[i]
    }
    /// Angular velocity of body `i` in the inertial frame [rad/s].
    pub fn body_angular_velocity(&self, i: usize) -> Vector3<f64> {
        self.assert_stage(Stage::Velocity);
        self.vel[i].w
    }
    /// Angular velocity of body `i` relative to the hub frame, in hub axes [rad/s].
    pub fn body_angular_velocity_hub(&self, i: usize) -> Vector3<f64> {
        self.assert_stage(Stage::Velocity);
        self.hub_rot.transpose() * (self.vel[i].w - self.hub_twist.w)
    }
    /// Inertial velocity of the origin of body `i` [m/s].
    pub fn body_velocity(&self, i: usize) -> Vector3<f64> {
        self.assert_stage(Stage::Velocity);
        self.vel[i].point_velocity(&self.pos[i])
    }

    /// Position of point `k` in the inertial frame [m].
    pub fn point_position(&self, k: usize) -> &Vector3<f64> {
        &self.point_pos[k]
    }
    /// Position of point `k` in the hub frame [m].
    pub fn point_position_hub(&self, k: usize) -> Vector3<f64> {
        self.hub_rot.transpose() * self.point_pos[k]
    }
    /// Inertial velocity of point `k`, inertial components [m/s].
    pub fn point_velocity(&self, k: usize) -> &Vector3<f64> {
        self.assert_stage(Stage::Velocity);
        &self.point_vel[k]
    }
    /// Inertial velocity of point `k` in hub-frame components [m/s]
    /// (includes the hub rotation Ω × r and the chain's own motion).
    pub fn point_velocity_hub(&self, k: usize) -> Vector3<f64> {
        self.assert_stage(Stage::Velocity);
        self.hub_rot.transpose() * self.point_vel[k]
    }
    /// Velocity of point `k` relative to the rotating hub frame, in hub
    /// components [m/s] (the chain's own motion only).
    pub fn point_relative_velocity_hub(&self, k: usize) -> Vector3<f64> {
        self.assert_stage(Stage::Velocity);
        let v_frame = self.hub_twist.point_velocity(&self.point_pos[k]);
        self.hub_rot.transpose() * (self.point_vel[k] - v_frame)
    }

    /// Extra generalized forces [N m] applied in the next rate evaluation;
    /// zeroed by every kinematics call. Add joint torques here directly.
    pub fn generalized_force_mut(&mut self) -> &mut [f64] {
        &mut self.gen_force
    }

    pub(crate) fn assert_stage(&self, need: Stage) {
        let ok = match need {
            Stage::Empty => true,
            Stage::Configuration => self.stage != Stage::Empty,
            Stage::Velocity => self.stage == Stage::Velocity,
        };
        assert!(
            ok,
            "multibody Data: kinematics not computed (stage {:?}, need {need:?})",
            self.stage
        );
    }
}
