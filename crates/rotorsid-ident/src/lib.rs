//! `rotorsid-ident`: Least-squares identification of linear state-space models from free-decay records; modal analysis.
//!
//! Not built yet: see the project's issues. This crate's place in the layers
//! is fixed in `docs/architecture.md`.
