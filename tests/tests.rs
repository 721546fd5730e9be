//! The workspace integration-test binary: one module per end-to-end topic.
//!
//! Add a module here (`mod topic;` with `tests/topic.rs`) rather than a new
//! `[[test]]` target, so the suite links once.
