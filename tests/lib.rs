//! Shared sample models and helpers of the workspace integration tests
//! (one place, used by every module of `tests.rs`).
