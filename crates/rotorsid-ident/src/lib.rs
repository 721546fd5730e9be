//! `rotorsid-ident`: Least-squares identification of linear state-space models from free-decay records; modal analysis.
//!
//! Not built yet: see the project's issues. This crate's place in the layers
//! is fixed in `docs/architecture.md`.

mod periodic;
pub use periodic::{
    AzimuthPeriod, PeriodicError, PeriodicModel, PeriodicParams, PeriodicSeries, identify_periodic,
    period_from_azimuth, reconstruction_vaf, simulate_periodic, vaf_per_channel,
};
