//! `rotorsid-capture`: Uniformly sampled multichannel records: observers, perturbations, stacking, CSV.
//!
//! Not built yet: see the project's issues. This crate's place in the layers
//! is fixed in `docs/architecture.md`.
