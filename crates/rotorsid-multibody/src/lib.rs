//! `rotorsid-multibody`: automatic equations of motion of hinged rigid-body
//! chains on a prescribed rotating hub.
//!
//! # The one concept
//! A tree of rigid bodies, each joined to its parent by a single-axis hinge
//! with a linear spring and damper, carried by a hub turning at a prescribed
//! speed Ω (with fixed tilt, cone and pitch and an optional yaw rate). The
//! equations of motion are formed automatically from the bodies' geometry
//! and inertia, in the reference study's formulation, Hamilton's canonical
//! equations with generalized momenta `p = ∂T/∂q̇`:
//!
//! ```text
//! q̇ = M(q)⁻¹ (p − b(q, t))                    b = ∂T/∂q̇ at q̇ = 0 (hub rotation)
//! ṗ = ∂T/∂q − K (q − q₀) − D q̇ + Q_gravity + Qᵀ_loads
//! ∂T/∂q_k = (V_λ(k) ×ₘ S_k) · H_k              H_k: momentum of the subtree of k
//! ```
//!
//! computed recursively and exactly (world-frame spatial algebra): q̇ from p
//! by the O(n) articulated-body recursion (no mass matrix is formed), then
//! O(n) momentum and wrench sweeps, so the Hamiltonian derivative costs O(n)
//! (≈ 19k instructions for the 15-DOF super-element blade, 1.2k per extra
//! DOF); no symbolic derivation per model, no numerical differentiation in
//! the derivative. The second-order form `[q, q̇]` solves the forward
//! dynamics `M q̈ = τ − c(q, q̇, t)` in O(n) by Featherstone's articulated-body
//! algorithm ([`second_order_rates`]); [`second_order_rates_crba`] solves the
//! same equation through the composite-rigid-body mass matrix, its Cholesky
//! factor and the recursive Newton–Euler bias (used by the equilibrium and
//! the linearization, where `M` is wanted anyway). ABA and CRBA agree to
//! round-off (tested to 1e-12 relative), and so do the two forms.
//! Derivations in `docs/theory.md`, section "Multibody dynamics".
//!
//! # State layouts
//! * Hamiltonian: `x = [q₀..q_{n−1}, p₀..p_{n−1}]`, hinge angles [rad] and
//!   generalized momenta [kg m²/s] ([`hamiltonian_derivative`]).
//! * Second order: `x = [q, q̇]` [rad, rad/s] ([`second_order_derivative`]).
//!
//! DOF `i` is the hinge of body `i`; parents come before children.
//!
//! # Per-evaluation API (aero-elastic coupling)
//! 1. kinematics once: [`kinematics_hamiltonian`] / [`kinematics_second_order`]
//!    fill [`Data`] with body and point positions, orientations and
//!    velocities, readable in the inertial and the hub frame
//!    ([`Data::point_velocity_hub`], [`Data::point_relative_velocity_hub`], …);
//!    the mass matrix and hub momentum ([`Data::mass_matrix`],
//!    [`Data::hub_momentum`]) after [`update_configuration`], [`kinematics`]
//!    or [`update_mass_matrix`] only (the O(n) paths do not need them);
//! 2. loads from them: [`add_point_load`] (inertial, hub or body components),
//!    or generalized forces through [`Data::generalized_force_mut`];
//! 3. generalized forces `Q = Jᵀ F` are formed by one backward sweep in stage 4
//!    ([`point_jacobian`] and [`generalized_load_forces`] expose them);
//! 4. the state derivative: [`hamiltonian_rates`] / [`second_order_rates`].
//!
//! Nothing allocates in these stages.
//!
//! # Example: a pendulum, both forms
//! ```
//! use nalgebra::{Matrix3, Vector3};
//! use rotorsid_multibody::*;
//! let mut b = ModelBuilder::new(Hub::spinning(0.0), Vector3::new(0.0, 0.0, -9.81));
//! b.body(BodySpec {
//!     name: "bob".into(),
//!     parent: None,
//!     mass: 1.0,
//!     com: Vector3::new(0.0, 0.0, -1.0),
//!     inertia: Matrix3::identity() * 1e-3,
//!     joint: Joint::revolute(Vector3::y(), Vector3::zeros()),
//! });
//! let model = b.build().unwrap();
//! let mut data = Data::new(&model);
//! // second order at q = 0.1 rad, q̇ = 0
//! let mut dx = [0.0; 2];
//! second_order_derivative(&model, &mut data, 0.0, &[0.1, 0.0], &mut dx);
//! let qdd = -9.81 * 0.1_f64.sin() / (1.0 + 1e-3); // m g l sin q / I_O
//! assert!((dx[1] - qdd).abs() < 1e-12);
//! // Hamiltonian: p = M q̇ = 0 here, ṗ = −m g l sin q
//! hamiltonian_derivative(&model, &mut data, 0.0, &[0.1, 0.0], &mut dx);
//! assert!((dx[1] - qdd * (1.0 + 1e-3)).abs() < 1e-12);
//! ```
//!
//! # Also here
//! Energies and the Jacobi integral ([`jacobi_integral`]), inverse dynamics,
//! static equilibrium in the rotating frame ([`static_equilibrium`]),
//! linearization ([`linearize`]) and modes ([`modes`]), super-element beams
//! ([`superelement`]), and the TOML model file ([`parse_model`], format in
//! the [`file`] module docs).
//!
//! # External crates
//! `nalgebra` for the fixed-size 3-vectors and 3×3 matrices of the
//! kinematics (stack types, no allocation); `faer` for the general
//! eigen-decomposition (complex eigenvectors) in [`modes`]; `toml`/`serde`
//! for the model file (with `Spanned` fields for error locations);
//! `thiserror` for the typed [`Error`].

mod analysis;
mod data;
mod dynamics;
pub mod file;
mod model;
pub mod spatial;
pub mod superelement;

pub use analysis::{
    EigenError, Equilibrium, EquilibriumParams, LinearizeParams, Mode, StateForm, linearize,
    linearize_at_equilibrium, lu_solve, modes, static_equilibrium, static_residual,
};
pub use data::{Data, LoadFrame};
pub use dynamics::*;
pub use file::{ModelFile, parse_model, read_model_file};
pub use model::{
    AXIS_UNIT_TOL, Body, BodyOf, BodySpec, Error, Hub, Joint, Model, ModelBuilder, Point,
};
