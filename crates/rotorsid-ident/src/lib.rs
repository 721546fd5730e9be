//! `rotorsid-ident`: linear models from records; modal analysis.
mod error;
mod fit;
mod identify;
mod lsq;
mod modal;
mod zoh;
pub use error::{Error, Involved};
pub use fit::{Fit, FitAccumulator, fit, simulate, vaf_percent};
pub use identify::*;
pub use lsq::*;
pub use modal::*;
pub use zoh::*;

mod periodic;
pub use periodic::{
    AzimuthPeriod, PeriodSource, PeriodicError, PeriodicModel, PeriodicParams, PeriodicRecords,
    PeriodicSeries, identify_periodic, period_from_azimuth, prepare_periodic, reconstruction_vaf,
    simulate_periodic, vaf_per_channel,
};
