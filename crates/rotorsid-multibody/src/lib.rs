//! `rotorsid-multibody`: automatic equations of motion of hinged rigid-body
//! chains on a prescribed rotating hub.
//!
//! DOCS-PLACEHOLDER

mod data;
mod dynamics;
mod model;
pub mod spatial;

pub use data::{Data, LoadFrame};
pub use dynamics::*;
pub use model::{AXIS_UNIT_TOL, Body, BodySpec, Error, Hub, Joint, Model, ModelBuilder, Point};
