//! `rotorsid-oma`: output-only modal analysis — ERA, SSI-COV, stabilization diagrams.
//!
//! The one concept: modes (frequency, damping, shape over the measured
//! channels) from records of a few outputs only — displacements, strains or
//! accelerations, free decays or ambient response — without the states that
//! `rotorsid-ident`'s least squares needs. Both methods realize a state-space
//! model `x_{k+1} = A x_k`, `y_k = C x_k` from a block Hankel matrix of a
//! sequence that is `C A^k (·)`:
//!
//! ```text
//! ERA      (free decays, impulse responses):  the outputs themselves, y_k = C A^k x_0
//! SSI-COV  (ambient, white-noise excitation):  the covariances R_k = E[y_{t+k} y_refᵀ] = C A^{k−1} G
//! H₀ = U Σ Vᵀ,  A_n = Σ_n^{-1/2} U_nᵀ H₁ V_n Σ_n^{-1/2},  C_n = (U_n Σ_n^{1/2})_{1:p}
//! λ = ln(μ)/Δt,  f = |λ|/2π,  ζ = −Re λ/|λ|,  shape = C_n ψ
//! ```
//!
//! * [`era`] (Juang & Pappa 1985) over several records (each a column block
//!   of the Hankel matrix) and any observable channels.
//! * [`ssi_cov`] (Peeters & De Roeck 1999) with optional reference channels.
//! * [`stabilization_diagram`]: the poles of every order, their stability
//!   between orders in frequency, damping and MAC, the hard criteria
//!   (damping range, [`mpc`], [`mpd_deg`]) and the automatic single-linkage
//!   clustering into physical modes (Magalhães et al. 2009), as serde data.
//! * [`OmaMode`]: each mode with its bootstrap σ of f and ζ (moving
//!   blocks of the noise about the realized free response for ERA, blocks
//!   of samples for SSI-COV; checked against the spread over noise seeds),
//!   its spread over
//!   the orders and a [`Quality`] verdict from the data alone.
//! * [`realize`] / [`Realization`]: the shared kernel (one SVD, then every
//!   order from the leading block of `U ᵀH₁ V`).
//!
//! Data-driven SSI is not included: on the long ambient records this crate
//! targets (10⁵–10⁶ samples) SSI-COV works on a `p·i × r·i` matrix of
//! covariances (for 3 channels × 180,000 samples and 30 block rows about
//! 0.2 Gflop), while SSI-DATA needs a QR of the `2·i·p × N` block Hankel of
//! the raw data (about 9 Gflop, some 50× more), and Peeters & De Roeck
//! (2001, a review comparing both on the same data) found the two of
//! similar accuracy. It would earn its place on short records; none of the
//! targets here are short.
//!
//! Modal tools are reused from `rotorsid-ident` ([`rotorsid_ident::modes_from_eigen`],
//! [`rotorsid_ident::mac`]); the ZOH relation is applied pole by pole
//! (`ln μ / Δt`, no matrix logarithm: a diagram holds noise poles near
//! Nyquist that `discrete_to_continuous`'s guards would rightly reject for a
//! whole matrix). External crates: `faer` (SVD, eigendecomposition, products;
//! built without rayon, so sequential and the same bits for any thread
//! count), `rand`/`rand_chacha` (the seeded bootstrap), `serde` (the diagram
//! and modes as data), `thiserror`.
//!
//! # Example
//!
//! Two free decays of a 2-mode system seen by two displacement sensors:
//! ERA recovers both modes exactly.
//!
//! ```
//! use faer::Mat;
//! use rotorsid_capture::{Channel, Experiments, Record};
//! use rotorsid_ident::continuous_to_discrete;
//! use rotorsid_oma::{era, OmaParams, Selection};
//! use std::f64::consts::TAU;
//!
//! let modes = [(1.0, 0.02), (2.7, 0.05)]; // (f [Hz], ζ)
//! let phi = [[1.0, 0.6], [0.4, -1.0]]; // sensor × mode
//! let dt = 0.02;
//! let a_c = Mat::<f64>::from_fn(4, 4, |i, j| {
//!     let (m, w) = (i / 2, TAU * modes[i / 2].0);
//!     match (i % 2, j) {
//!         (0, j) if j == i + 1 => 1.0,
//!         (1, j) if j == 2 * m => -w * w,
//!         (1, j) if j == i => -2.0 * modes[m].1 * w,
//!         _ => 0.0,
//!     }
//! });
//! let a_d = continuous_to_discrete(a_c.as_ref(), dt);
//! let record = |x0: [f64; 4]| {
//!     let mut x = Mat::<f64>::from_fn(4, 1, |i, _| x0[i]);
//!     let mut values = Vec::new();
//!     for _ in 0..600 {
//!         for s in &phi {
//!             values.push(s[0] * x[(0, 0)] + s[1] * x[(2, 0)]);
//!         }
//!         x = &a_d * &x;
//!     }
//!     Record::from_sample_major(vec![Channel::new("y1", "m"), Channel::new("y2", "m")], dt, 0.0, values)
//!         .unwrap()
//! };
//! let experiments = Experiments::new(vec![record([1.0, 0.0, 0.5, 0.0]), record([0.0, 1.0, 0.0, -3.0])]).unwrap();
//! // Noise-free: the Hankel matrix has rank 4, so the diagram stops at order 4.
//! let mut params = OmaParams::standard(8, 2);
//! params.selection = Selection::Order(4);
//! let result = era(&experiments, &["y1", "y2"], &params).unwrap();
//! assert_eq!(result.modes.len(), 2);
//! for (mode, (f, zeta)) in result.modes.iter().zip(modes) {
//!     assert!((mode.frequency_hz - f).abs() < 1e-8 * f);
//!     assert!((mode.damping_ratio - zeta).abs() < 1e-8 * zeta);
//! }
//! ```

mod error;
mod methods;
mod modes;
mod realization;
mod stabilization;

pub use error::Error;
pub use methods::{Method, OmaParams, OmaResult, era, ssi_cov};
pub use modes::{BootstrapParams, BootstrapSummary, OmaMode, Quality, QualityParams, Selection};
pub use realization::{RANK_RATIO, Realization, realize};
/// The verdict on a mode: one type for the workspace, defined in `rotorsid-ident`
/// (good, uncertain, poor; serialized lowercase).
pub use rotorsid_ident::Verdict;
pub use stabilization::{
    Cluster, ClusterParams, Pole, Stability, StabilizationDiagram, StabilizationParams, mpc,
    mpd_deg, stabilization_diagram,
};
