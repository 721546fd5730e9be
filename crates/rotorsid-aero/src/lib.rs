//! `rotorsid-aero`: Blade-element momentum aerodynamics: polars, uniform and annular induction, dynamic inflow.
//!
//! Not built yet: see the project's issues. This crate's place in the layers
//! is fixed in `docs/architecture.md`.
