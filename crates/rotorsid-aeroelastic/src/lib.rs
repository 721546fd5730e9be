//! `rotorsid-aeroelastic`: The coupled aero-elastic blade: structure + BEM + inflow state, steady state, experiments, exact linearization.
//!
//! Not built yet: see the project's issues. This crate's place in the layers
//! is fixed in `docs/architecture.md`.

pub mod flaplag;
