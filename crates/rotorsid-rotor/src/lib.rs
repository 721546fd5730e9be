//! `rotorsid-rotor`: the B-blade rotor — B coupled super-element blades on
//! one hub, shared induction, exact linearization, and its fixed-frame modes
//! in multi-blade coordinates.
//!
//! # The one concept
//! The single coupled blade of `rotorsid-aeroelastic`, B times, at azimuths
//! `ψ + 2πk/B` on a hub turning at prescribed speed Ω, with one induction for
//! the rotor ([`model`]):
//!
//! ```text
//! M(q_k) q̈_k = −K q_k − c(q_k, q̇_k) + Q_aero(q_k, q̇_k, w),  k = 1..B
//! ẇ = (1/B) Σ_k f_w(w, a_qs,k)            (dynamic inflow; frozen: w fixed)
//! ```
//!
//! linearized exactly at an azimuth ([`linear`]; the rotating-frame `A`),
//! transformed to multi-blade coordinates by `rotorsid-mbc`
//! (`A_NR = T⁻¹(A T − Ṫ)`), averaged over azimuths as OpenFAST's MBC3 does,
//! and its modes labelled "1st flap BW", "1st flap collective",
//! "1st flap FW" with their whirl direction.
//!
//! # For the Campbell diagram
//! [`rotor_modes`]`(&blade, op, &RotorParams) -> Result<RotorModes, Error>`:
//! for a blade (`rotorsid_aeroelastic::catalogue::{nrel5mw, nm80}` or a blade
//! file) and an operating point `rotorsid_aero::OperatingPoint::axial(wind
//! [m/s], rotor speed [rad/s], pitch [rad])`, the fixed-frame modes
//! ([`RotorMode`]: `label`, `family`, `whirl`, `whirl_direction`,
//! `frequency_hz`, `damped_frequency_hz`, `damping_ratio`, `eigenvalue`, and
//! `shape` over the multi-blade coordinates [`RotorModes::state_names`] for
//! MAC tracking across operating points), the single blade's rotating-frame
//! modes, the averaged fixed-frame matrix and the steady state.
//!
//! # What is modelled, and what not (yet)
//! Frozen wake or dynamic inflow (one rotor state), uniform or annular
//! induction, prescribed rotor speed, rigid tower. No gravity, shaft tilt,
//! shear or yaw (the single blade refuses them), so the rotor is isotropic
//! and time-invariant in multi-blade coordinates: the MBC average is exact
//! and equals the Floquet analysis (tested). No rotor-speed DOF, drivetrain
//! or tower.
//!
//! # Validation and speed
//! `tests/rotor.rs`: the assembled Jacobian against central differences of
//! the whole [`RotorSystem`] (shared inflow included); the symmetric steady
//! state is an equilibrium; the isotropic rotor's fixed-frame eigenvalues
//! are the blade's λ and λ ∓ iΩ to 1e-8; with a dynamic wake the collective
//! modes are the single blade's with the same inflow and the cyclic ones the
//! frozen-wake blade's ± iΩ; the Floquet multipliers of `A_NR(ψ)` are
//! `e^{λT}` of the MBC eigenvalues (each family's collective, BW and FW share
//! one, as `e^{±iΩT} = 1`). A published OpenFAST MBC3 table of the NREL 5-MW
//! at 8 m/s, 9 rpm, frozen wake, rigid tower was not found (only figures and
//! the linearization operating points), so that comparison is not made here;
//! the parked rotor's asymmetric flap, edge and 2nd flap modes agree with
//! FAST's full-system Table 9-1 (Jonkman et al. 2009) within 0.2–2.3 %.
//! `tests/decay.rs`: the NREL 5-MW rotor's free decay (8 m/s, 9 rpm,
//! frozen wake), transformed to multi-blade coordinates and identified by
//! least squares, gives the exact 1st flap BW/collective/FW and 1st edge
//! BW/FW modes with an error linear in the amplitude (1e-4 of the
//! reference perturbation: Δf/f ≤ 1.5e-5, Δζ ≤ 3.9e-5).
//! `benches/rotor.rs`: linearizing the 45-DOF NREL 5-MW rotor 5.7 ms
//! (frozen) and 6.2 ms (Øye inflow), `rotor_modes` 30 ms; the 40 s free
//! decay ([`decay`]: RK4 at 0.5 ms, 2 kHz record) 6.5 s at a load average
//! of 7–9 (9.6 s at 12), above the issue's 3 s target (criterion medians,
//! release, two shared cores).
//!
//! # Example: the NM80-class rotor at 7 m/s
//!
//! ```
//! use rotorsid_aero::{OperatingPoint, Wake};
//! use rotorsid_aeroelastic::{catalogue, steady::SteadyParams, system::*};
//! use rotorsid_rotor::{RotorParams, Whirl, rotor_modes};
//!
//! let blade = catalogue::nm80().unwrap();
//! let s = blade.schedule.at(&blade.aero, 7.0).unwrap();
//! let op = OperatingPoint::axial(7.0, s.point.rotor_speed, s.point.pitch);
//! let params = RotorParams {
//!     coupling: CouplingParams::reference(Wake::Frozen),
//!     structure: StructureParams::REFERENCE,
//!     steady: SteadyParams::TIGHT,
//!     n_azimuths: 1,
//! };
//! let r = rotor_modes(&blade, op, &params).unwrap();
//! // the cyclic edge pair sits at the rotating edge frequency ∓ Ω
//! let edge = r.rotating.iter().find(|m| m.label == "1st lag").unwrap();
//! let bw = r.modes.iter().find(|m| m.label == "1st edge BW").unwrap();
//! let fw = r.modes.iter().find(|m| m.label == "1st edge FW").unwrap();
//! let omega_hz = r.speed / std::f64::consts::TAU;
//! let fd = edge.eigenvalue.1 / std::f64::consts::TAU;
//! assert!((bw.damped_frequency_hz - (fd - omega_hz)).abs() < 1e-6);
//! assert!((fw.damped_frequency_hz - (fd + omega_hz)).abs() < 1e-6);
//! assert_eq!(fw.whirl, Whirl::Forward(1));
//! ```
//!
//! # External crates
//! `thiserror` for [`Error`]; matrices are `rotorsid-mbc`'s re-exported faer.

pub mod decay;
pub mod linear;
pub mod model;

pub use decay::{
    RotorDecay, identify_rotor_decay, mbc_groups, mbc_record_states, perturb_blade, record_azimuth,
    rotor_free_decay,
};
pub use linear::{
    RotorLinearization, RotorMode, RotorModes, RotorParams, fixed_frame_matrix, label_fixed_frame,
    linearize_rotor, rotor_modes,
};
pub use model::{RotorModel, RotorSteady, RotorSystem};
pub use rotorsid_mbc::Whirl;

/// Errors of the rotor: an unusable description, or a lower crate's error kept whole.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A rotor needs at least three blades for multi-blade coordinates.
    #[error(
        "blade `{blade}`: its aerodynamic model has {n_blades} blades; the rotor needs B >= 3 \
         (multi-blade coordinates)"
    )]
    TooFewBlades {
        /// Blade name.
        blade: String,
        /// Number of blades of its aerodynamic model.
        n_blades: usize,
    },
    /// The quasi-steady wake solves each blade's induction inside every
    /// evaluation: it cannot be shared by the rotor.
    #[error(
        "the quasi-steady wake is per blade: use the frozen wake or dynamic inflow for a rotor"
    )]
    QuasiSteadyWake,
    /// A coupling option of the single blade that the rotor does not model
    /// yet (unsteady section states, single-blade induction feedback): the
    /// rotor's state layout and its shared induction are the quasi-steady,
    /// collective ones.
    #[error("the rotor does not support {option} yet: {why}")]
    Unsupported {
        /// The option, as the command line spells it.
        option: &'static str,
        /// Why it cannot be used.
        why: &'static str,
    },
    /// No azimuth to linearize at.
    #[error("n_azimuths = 0: the MBC average needs at least one azimuth")]
    NoAzimuths,
    /// The coupled blade (operating point, blade, steady state, eigen-solve).
    #[error(transparent)]
    Aeroelastic(#[from] rotorsid_aeroelastic::Error),
    /// The multibody model (a blade's hub at its azimuth).
    #[error(transparent)]
    Multibody(#[from] rotorsid_multibody::Error),
    /// The multi-blade transformation or its modal analysis.
    #[error(transparent)]
    Mbc(#[from] rotorsid_mbc::Error),
    /// The time simulation of a free decay failed (blow-up; `rotorsid-integrate`).
    #[error(transparent)]
    Simulation(#[from] rotorsid_integrate::Error),
    /// A decay record could not be made (`rotorsid-capture`).
    #[error(transparent)]
    Capture(#[from] rotorsid_capture::Error),
}
