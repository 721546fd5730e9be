//! `rotorsid-floquet`: Floquet analysis of linear time-periodic systems: monodromy, multipliers, principal frequencies.
//!
//! Not built yet: see the project's issues. This crate's place in the layers
//! is fixed in `docs/architecture.md`.
