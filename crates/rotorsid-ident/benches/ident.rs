//! Benchmarks of the identification (placeholder).
fn main() {}
