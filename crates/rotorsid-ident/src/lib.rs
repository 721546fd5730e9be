//! `rotorsid-ident`: linear models from records; modal analysis.
//!
//! The one concept: a black-box state-space model identified by least
//! squares from free responses whose states are measured (Marrant,
//! Lisandrin & van Holten, sec. 3.2). Over every pair of consecutive samples
//! within each record,
//!
//! ```text
//! x_{k+1} = A_d x_k          Y = A_d X,   X = [x_0 … x_{N−1}],  Y = [x_1 … x_N]
//! A_d = argmin ‖A X − Y‖_F   (solved by a QR factorization of the data, never (X Xᵀ)⁻¹)
//! A_c = log(A_d) / Δt        (zero-order hold, principal logarithm)
//! λ = σ ± iω_d:  f = |λ|/2π,  ζ = −σ/|λ|
//! ```
//!
//! * [`least_squares`] / [`least_squares_segments`]: the kernel, `B X ≈ Y`
//!   for column-sample matrices (faer views, any strides), with singular
//!   values, condition number and a near-singularity error naming the states
//!   involved ([`Error::NearSingular`]) unless a truncated rank is asked for.
//!   The periodic identification calls it once per azimuth step.
//! * [`discrete_to_continuous`], [`continuous_to_discrete`], [`matrix_exp`]:
//!   the ZOH conversion with its guards (mode at/above Nyquist, nearly
//!   defective `A_d`, imaginary residue, round trip).
//! * [`modal_analysis`] (any continuous state matrix, e.g. an exact
//!   Jacobian) and [`modes_from_eigen`]: frequencies, damping, normalized
//!   shapes, labels and participation from channel [`Group`]s; [`mac`],
//!   [`hungarian`], [`pair_modes`].
//! * [`fit`], [`simulate`]: the free response of the model from each
//!   record's initial state, VAF and NRMSE per channel.
//! * [`identify`] (the time-invariant pipeline over
//!   [`rotorsid_capture::Experiments`]), [`identify_outputs`] (`y = C x`),
//!   [`bootstrap`] (standard deviations of f and ζ).
//! * [`assess_modes`]: a [`Verdict`] (`good` / `uncertain` / `poor`) on every
//!   identified mode with the numbers behind it ([`ModeQuality`]: modal
//!   participation in the records, block wild bootstrap σ, the shift between
//!   the first and second half of the records, and against an exact mode
//!   where one exists).
//! * [`identify_periodic`] (periodic data, reference study eqs. 3–5): one
//!   `A_k` per azimuth step `k = 0..N−1` from the columns
//!   `X̄_k = [x(k), x(k+N), …]`, `Ȳ_k = [x(k+1), x(k+1+N), …]` of every
//!   period of every record, each solved by the same kernel on strided views;
//!   [`prepare_periodic`] / [`period_from_azimuth`] (N and each record's
//!   starting step from an azimuth channel), [`simulate_periodic`] and
//!   [`reconstruction_vaf`]. Too little data is a [`PeriodicError`] saying how
//!   many periods or records are needed. `rotorsid-floquet` analyses the
//!   resulting [`PeriodicModel`].
//!
//! Matrices in the API are faer `Mat<f64>` / `MatRef<'_, f64>` (complex:
//! `Mat<C64>`); data matrices hold one sample per **column**, so a
//! [`rotorsid_capture::Record`]'s sample-major buffer is a zero-copy
//! `MatRef::from_column_major_slice(record.as_slice(), n_channels, n_samples)`.
//! Vectors of per-state values are plain `Vec<f64>` in state order.
//!
//! External crates: `faer` for the dense linear algebra (QR, Cholesky, SVD,
//! the non-symmetric eigendecomposition with complex eigenvectors, matrix
//! products; always `Par::Seq`, so results are the same bits whatever the
//! thread count); `pulp` for the safe runtime SIMD dispatch of one small
//! accumulation loop; `rand`/`rand_chacha` for the seeded bootstrap;
//! `thiserror` for [`Error`]. The matrix logarithm, the Padé exponential,
//! the Hungarian algorithm and CholeskyQR2 are written here.
//!
//! # Example
//!
//! A damped 2 Hz oscillator `[q, q̇]` (ζ = 0.05) sampled at 1 kHz: the
//! identification returns its frequency and damping.
//!
//! ```
//! use rotorsid_capture::{Channel, Experiments, Recorder};
//! use rotorsid_ident::{continuous_to_discrete, identify, IdentParams};
//! use faer::Mat;
//!
//! let (wn, zeta, dt) = (2.0 * std::f64::consts::TAU, 0.05, 1e-3); // 2 Hz
//! let a_c = Mat::<f64>::from_fn(2, 2, |i, j| match (i, j) {
//!     (0, 1) => 1.0,
//!     (1, 0) => -wn * wn,
//!     (1, 1) => -2.0 * zeta * wn,
//!     _ => 0.0,
//! });
//! let a_d = continuous_to_discrete(a_c.as_ref(), dt);
//! let mut recorder = Recorder::new(vec![Channel::new("q", "m"), Channel::new("qdot", "m/s")], dt, 0.0, 2000).unwrap();
//! let mut x = [1.0, 0.0];
//! for k in 0..2000 {
//!     recorder.push(k as f64 * dt, &x);
//!     x = [a_d[(0, 0)] * x[0] + a_d[(0, 1)] * x[1], a_d[(1, 0)] * x[0] + a_d[(1, 1)] * x[1]];
//! }
//! let experiments = Experiments::new(vec![recorder.finish().unwrap()]).unwrap();
//! let model = identify(&experiments, &["q", "qdot"], &IdentParams::standard(1e8)).unwrap();
//! let mode = &model.modal.modes[0];
//! assert!((mode.frequency_hz - wn / std::f64::consts::TAU).abs() < 1e-9);
//! assert!((mode.damping_ratio - zeta).abs() < 1e-9);
//! assert!(model.fit.vaf_percent.iter().all(|&v| v > 99.9999));
//! ```

mod error;
mod fit;
mod identify;
mod lsq;
mod modal;
mod quality;
mod tracking;
mod zoh;

pub use error::{Error, Involved};
pub use fit::{Fit, FitAccumulator, fit, simulate, vaf_percent};
pub use identify::{
    Bootstrap, BootstrapParams, BootstrapUnit, IdentParams, ModeSpread, OutputModel,
    TimeInvariantModel, bootstrap, identify, identify_outputs, to_continuous,
};
pub use lsq::{
    CHOLESKY_QR2_MAX_CONDITION, LeastSquares, LsqMethod, LsqParams, SolveRoute, least_squares,
    least_squares_segments,
};
pub use modal::{
    Group, ModalAnalysis, ModalParams, Mode, ModePair, PairParams, RealMode, hungarian, mac,
    mac_matrix, modal_analysis, modes_from_eigen, pair_modes,
};
pub use quality::{ModeQuality, QualityParams, ReferenceComparison, Verdict, assess_modes, judge};
pub use tracking::{Track, TrackParams, track_modes, track_sweep};
pub use zoh::{
    C64, Continuous, ZohDiagnostics, ZohParams, continuous_to_discrete, discrete_to_continuous,
    matrix_exp,
};

mod periodic;
pub use periodic::{
    AzimuthPeriod, PeriodSource, PeriodicError, PeriodicModel, PeriodicParams, PeriodicRecords,
    PeriodicSeries, identify_periodic, period_from_azimuth, prepare_periodic, reconstruction_vaf,
    simulate_periodic, vaf_per_channel,
};
