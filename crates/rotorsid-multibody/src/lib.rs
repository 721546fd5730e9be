//! `rotorsid-multibody`: Automatic equations of motion of hinged rigid-body chains on a prescribed rotating hub.
//!
//! Not built yet: see the project's issues. This crate's place in the layers
//! is fixed in `docs/architecture.md`.
