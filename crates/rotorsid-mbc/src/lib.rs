//! `rotorsid-mbc`: multi-blade coordinates — Coleman/MBC3 transforms of rotating-frame linear systems and records; whirl labels.
//!
//! The one concept: a rotor's blades are described in their rotating frames,
//! but the tower, the nacelle and an engineer's Campbell diagram see the rotor
//! as a whole, in the fixed frame. The Coleman transformation (Coleman &
//! Feingold 1958), in the form of OpenFAST's MBC3 (Bir 2008,
//! NREL/TP-500-42553), replaces each blade DOF's `B` blade values
//! `q_b` (blade `b = 0..B` at azimuth `ψ_b = ψ + 2πb/B`) by multi-blade
//! coordinates:
//!
//! ```text
//! q_b = z_0 + z_c cos ψ_b + z_s sin ψ_b   (B = 3; higher B adds cos nψ_b, sin nψ_b, and (−1)^b z_d for even B)
//! z_0 = (1/B) Σ q_b,   z_c = (2/B) Σ q_b cos ψ_b,   z_s = (2/B) Σ q_b sin ψ_b
//! ```
//!
//! Per DOF `q = T1(ψ) z`; fixed-frame entries are unchanged. For the state
//! `x = [q, q̇, w]` (displacements, their rates, first-order states such as
//! inflow) `x = T z` with `T = [[T1, 0, 0], [Ω T1′, T1, 0], [0, 0, T1_w]]`
//! (`′ = d/dψ`), and `ẋ = A x + B u`, `y = C x + D u` become
//!
//! ```text
//! ż = A_NR z + B_NR u_NR,   A_NR = T⁻¹ (A T − Ṫ),   B_NR = T⁻¹ B T_u,   C_NR = T_y⁻¹ C T,   D_NR = T_y⁻¹ D T_u
//! Ṫ = [[Ω T1′, 0, 0], [Ω² T1″ + Ω̇ T1′, Ω T1′, 0], [0, 0, Ω T1_w′]]
//! ```
//!
//! For an isotropic rotor `A_NR` does not depend on `ψ`; otherwise OpenFAST
//! averages it over the linearization azimuths, and the exact alternative is
//! Floquet theory (Skjoldan & Hansen 2009), which this crate runs on the
//! same transformed system to show the difference.
//!
//! * [`BladePartition`], [`StateLayout`], [`SystemLayout`]: which entries are
//!   blade DOFs (any index layout; `B ≥ 3`); [`Harmonic`] names each slot.
//! * [`mbc_state_matrix`] (no allocation, caller-owned [`MbcWork`]),
//!   [`mbc_system`] (`A, B, C, D`), [`transformation`] (dense `T`, `Ṫ`, `T⁻¹`).
//! * [`average_mbc`] / [`average_state_matrix`]: the azimuth-averaged model;
//!   [`fixed_frame_modes`]: its modes labelled "1st flap BW" with the whirl
//!   direction and each blade DOF's collective/BW/FW participation.
//! * [`mbc_record`] / [`blade_record`]: the same transform on records (blade
//!   channels ↔ collective/cos/sin channels, rates included), so that a
//!   time-invariant identification can run on rotor records;
//!   [`record_shape_label`] labels a mode identified from such a record
//!   (collective / BW / FW of its dominant group).
//! * [`floquet_fixed_frame`], [`floquet_vs_mbc`], [`compare_with_floquet`]:
//!   Floquet multipliers and fixed-frame principal frequencies
//!   (`rotorsid-floquet`) against the averaged MBC modes.
//!
//! **Two blades** (`B = 2`) have no cyclic pair: `z_0` and `z_d` exist but the
//! fixed-frame system stays periodic even for an isotropic rotor, so only
//! Floquet analysis applies; [`BladePartition::new`] refuses `B < 3`
//! ([`Error::TooFewBlades`]). `B = 4` works here (collective, cos, sin,
//! differential; the differential DOF stays in the rotating frame).
//!
//! External crates: `faer` (matrices; re-exported by `rotorsid-floquet`),
//! `thiserror` for [`Error`]. Internal: `rotorsid-ident` (modal analysis,
//! MAC, Hungarian pairing), `rotorsid-floquet` (monodromy, principal
//! frequencies), `rotorsid-capture` (records).
//!
//! # Example
//!
//! Three identical blades, each a damped oscillator `q̈ + 2ζω q̇ + ω² q = 0`
//! in its rotating frame, at rotor speed `Ω`. In the fixed frame the
//! collective mode keeps `λ`, and the cyclic pair becomes `λ ± iΩ`: the
//! forward whirl at `ω_d + Ω`, the backward whirl at `ω_d − Ω`.
//!
//! ```
//! use rotorsid_mbc::{
//!     fixed_frame_modes, mbc_state_matrix, BladePartition, LabelParams, MbcWork, RotorMotion,
//!     StateLayout, Whirl,
//! };
//! use rotorsid_mbc::faer::Mat;
//!
//! let (w, zeta, speed) = (3.0, 0.02, 1.0); // [rad/s], -, [rad/s]
//! let q = BladePartition::blade_major(0, 3, 1).unwrap(); // q = [q_1, q_2, q_3]
//! let layout = StateLayout::new(q, BladePartition::blade_major(0, 3, 0).unwrap()).unwrap();
//! // x = [q_1, q_2, q_3, q̇_1, q̇_2, q̇_3]
//! let a = Mat::<f64>::from_fn(6, 6, |i, j| match (i, j) {
//!     (i, j) if i < 3 && j == i + 3 => 1.0,
//!     (i, j) if i >= 3 && j == i - 3 => -w * w,
//!     (i, j) if i >= 3 && j == i => -2.0 * zeta * w,
//!     _ => 0.0,
//! });
//! let mut work = MbcWork::new(&layout);
//! mbc_state_matrix(&layout, &mut work, &RotorMotion::steady(0.7, speed), a.as_ref());
//! let labels = LabelParams {
//!     q_dof_names: vec!["1st flap".into()],
//!     w_dof_names: vec![],
//!     fixed_groups: vec![],
//!     real_tolerance: 1e-9,
//! };
//! let modes = fixed_frame_modes(&layout, work.result(), &labels).unwrap();
//! let wd = w * (1.0 - zeta * zeta).sqrt();
//! let tau = std::f64::consts::TAU;
//! let by = |whirl| modes.modes.iter().find(|m| m.whirl == whirl).unwrap();
//! assert!((by(Whirl::Collective).mode.damped_frequency_hz - wd / tau).abs() < 1e-12);
//! assert!((by(Whirl::Backward(1)).mode.damped_frequency_hz - (wd - speed) / tau).abs() < 1e-12);
//! assert!((by(Whirl::Forward(1)).mode.damped_frequency_hz - (wd + speed) / tau).abs() < 1e-12);
//! assert_eq!(by(Whirl::Forward(1)).label, "1st flap FW");
//! ```

/// The `faer` of the public API (`Mat<f64>`, `MatRef`), re-exported.
pub use rotorsid_floquet::faer;

mod average;
mod floquet;
mod record;
mod transform;

#[cfg(test)]
mod tests;

pub use average::{
    AveragedMbc, AzimuthLinearization, FixedFrameMode, FixedFrameModes, LabelParams, Participation,
    ShapeLabel, Whirl, average_mbc, average_state_matrix, fixed_frame_modes,
};
pub use floquet::{
    FloquetComparison, FloquetMbcParams, ModeDifference, compare_with_floquet, floquet_fixed_frame,
    floquet_vs_mbc,
};
pub use record::{BladeChannels, RecordAzimuth, blade_record, mbc_record, record_shape_label};
pub use transform::{
    BladePartition, Harmonic, LinearSystem, MbcWork, RotorMotion, StateLayout, SystemLayout,
    Transformation, mbc_state_matrix, mbc_system, transformation,
};

/// Errors of the multi-blade transformation: bad layouts, shapes, records, or a failed analysis.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Fewer than three blades: no cyclic coordinates exist.
    #[error(
        "{n_blades} blades: multi-blade coordinates need B >= 3 (a two-bladed rotor stays \
         periodic in any blade coordinates; use the Floquet analysis)"
    )]
    TooFewBlades {
        /// Number of blades given.
        n_blades: usize,
    },
    /// A blade has another number of DOFs than blade 1.
    #[error(
        "blade {blade} lists {found} DOFs, blade 1 lists {expected}: every blade needs the same layout"
    )]
    BladeDofCount {
        /// Blade index (0-based).
        blade: usize,
        /// DOFs of blade 1.
        expected: usize,
        /// DOFs of this blade.
        found: usize,
    },
    /// A blade DOF index beyond the vector.
    #[error("blade {blade} names index {index} of a vector of length {len}")]
    IndexOutOfRange {
        /// Blade index (0-based).
        blade: usize,
        /// The index.
        index: usize,
        /// The vector length.
        len: usize,
    },
    /// An index assigned to two blade DOFs.
    #[error("index {index} is named twice in the blade partition")]
    RepeatedIndex {
        /// The index.
        index: usize,
    },
    /// Two partitions with different blade counts.
    #[error("partitions disagree on the blade count: {expected} and {found}")]
    BladeCountMismatch {
        /// The state layout's blade count.
        expected: usize,
        /// The other partition's.
        found: usize,
    },
    /// A matrix or partition of the wrong size.
    #[error("{what} is {}x{}, expected {}x{}", found.0, found.1, expected.0, expected.1)]
    Shape {
        /// Which matrix (`A`, `B`, `C`, `D`, `inputs`, `outputs`).
        what: &'static str,
        /// Expected (rows, columns).
        expected: (usize, usize),
        /// Found (rows, columns).
        found: (usize, usize),
    },
    /// A NaN or infinite matrix entry.
    #[error("{what} has a non-finite entry at ({row}, {col})")]
    NonFinite {
        /// Which matrix.
        what: &'static str,
        /// Row.
        row: usize,
        /// Column.
        col: usize,
    },
    /// `B`, `C` or `D` given without the input or output partition.
    #[error("the {what} partition is needed to transform B, C or D")]
    MissingPartition {
        /// `inputs` or `outputs`.
        what: &'static str,
    },
    /// No linearization (or zero azimuths) to average.
    #[error("no linearizations to average: at least one azimuth is needed")]
    NoLinearizations,
    /// Linearizations disagree on which of B, C, D they have, or on their shape.
    #[error("linearization {index} has a {what} unlike linearization 0 (present or shape)")]
    InconsistentLinearization {
        /// Index of the linearization.
        index: usize,
        /// `B`, `C` or `D`.
        what: &'static str,
    },
    /// A non-finite azimuth, speed or acceleration.
    #[error("linearization {index}: non-finite azimuth, speed or acceleration")]
    NonFiniteMotion {
        /// Index of the linearization.
        index: usize,
    },
    /// A rotor speed not usable for a periodic analysis.
    #[error("rotor speed {speed} rad/s: must be finite and > 0 for a periodic analysis")]
    InvalidSpeed {
        /// The speed given [rad/s].
        speed: f64,
    },
    /// A list of DOF names of the wrong length.
    #[error("{what} has {found} names for {expected} blade DOFs")]
    LabelCount {
        /// Which list.
        what: &'static str,
        /// Blade DOFs in the partition.
        expected: usize,
        /// Names given.
        found: usize,
    },
    /// A fixed-frame label group naming a blade state or an out-of-range state.
    #[error("fixed group `{group}` names state {state}, which is a blade state or out of range")]
    FixedGroup {
        /// Group name.
        group: String,
        /// The state index.
        state: usize,
    },
    /// A record group with another number of blade channels than the first group.
    #[error("record group `{group}` has {found} blade channels, expected {expected}")]
    GroupSize {
        /// Group name.
        group: String,
        /// Blade count of the first group.
        expected: usize,
        /// Channels of this group.
        found: usize,
    },
    /// One channel used twice (in two groups, or as azimuth and blade channel).
    #[error("channel `{channel}` is used twice in the multi-blade transform")]
    ChannelTwice {
        /// The channel.
        channel: String,
    },
    /// A rate group's displacement group does not exist.
    #[error(
        "rate group `{group}` refers to displacement group `{displacement}`, which is not given"
    )]
    UnknownDisplacementGroup {
        /// The rate group.
        group: String,
        /// The name it refers to.
        displacement: String,
    },
    /// A rate group needs the rotor speed.
    #[error("rate group `{group}` needs the rotor speed: give a speed channel")]
    MissingSpeed {
        /// The rate group.
        group: String,
    },
    /// A multi-blade channel of a group is missing from a mode's channels.
    #[error(
        "multi-blade channel `{channel}` of group `{group}` is not among the channels: \
         the whirl of a group needs all of its multi-blade channels"
    )]
    MissingMbcChannel {
        /// The group.
        group: String,
        /// The missing channel.
        channel: String,
    },
    /// A record error (unknown channel, duplicate channel name ...).
    #[error(transparent)]
    Record(#[from] rotorsid_capture::Error),
    /// The modal analysis failed.
    #[error(transparent)]
    Modal(#[from] rotorsid_ident::Error),
    /// The Floquet analysis failed.
    #[error(transparent)]
    Floquet(#[from] rotorsid_floquet::Error),
}
