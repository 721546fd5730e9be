//! `rotorsid-multibody`: automatic equations of motion of hinged rigid-body
//! chains on a prescribed rotating hub.
//!
//! DOCS-PLACEHOLDER

mod analysis;
mod data;
mod dynamics;
mod file;
mod model;
pub mod spatial;
pub mod superelement;

pub use analysis::{
    EigenError, Equilibrium, EquilibriumParams, LinearizeParams, Mode, StateForm, linearize,
    modes, static_equilibrium, static_residual,
};
pub use data::{Data, LoadFrame};
pub use dynamics::*;
pub use file::{ModelFile, parse_model, read_model_file};
pub use model::{AXIS_UNIT_TOL, Body, BodySpec, Error, Hub, Joint, Model, ModelBuilder, Point};
