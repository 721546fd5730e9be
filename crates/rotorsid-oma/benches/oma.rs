//! Benchmarks of the output-only methods at the sizes, each with its stabilization diagram up to order 40.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use rotorsid_oma::{BootstrapParams, OmaParams, era, ssi_cov};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let sys = common::five_modes();
    let decay = common::experiments(vec![sys.free_decay(
        &[1.0, 0.8, -0.6, 0.5, 0.4],
        3000,
        0.01,
        11,
    )]);
    let ambient = common::experiments(vec![sys.ambient(180_000, 0.02, 21)]);
    let channels = ["y1", "y2", "y3"];
    let mut params = OmaParams::standard(40, 3);
    params.bootstrap = BootstrapParams::none();
    c.bench_function("oma/era/p=3,N=3000,max_order=40", |b| {
        b.iter(|| era(black_box(&decay), &channels, &params).unwrap())
    });
    c.bench_function("oma/ssi_cov/p=3,N=180000,max_order=40", |b| {
        b.iter(|| ssi_cov(black_box(&ambient), &channels, &[], &params).unwrap())
    });
    let with_bootstrap = OmaParams::standard(40, 3);
    c.bench_function("oma/era_bootstrap100/p=3,N=3000,max_order=40", |b| {
        b.iter(|| era(black_box(&decay), &channels, &with_bootstrap).unwrap())
    });
    c.bench_function("oma/ssi_cov_bootstrap100/p=3,N=180000,max_order=40", |b| {
        b.iter(|| ssi_cov(black_box(&ambient), &channels, &[], &with_bootstrap).unwrap())
    });
}

criterion_group! {
    name = oma;
    config = Criterion::default().without_plots().sample_size(10);
    targets = benches
}
criterion_main!(oma);
