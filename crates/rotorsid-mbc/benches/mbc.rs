//! Benchmarks: MBC of a 3-blade rotor with 45 DOF per blade (plus hub and inflow) at one and at 36 azimuths.

use criterion::{Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rotorsid_mbc::faer::{Mat, MatRef};
use rotorsid_mbc::{
    BladePartition, MbcWork, RotorMotion, StateLayout, average_state_matrix, mbc_state_matrix,
};
use std::f64::consts::TAU;
use std::hint::black_box;

/// 6 fixed displacements (tower, shaft) + 3 × 45 blade DOFs, their rates,
/// and 3 × 9 per-blade inflow states + 3 fixed ones: 312 states.
fn layout() -> StateLayout {
    let q = BladePartition::blade_major(6, 3, 45).unwrap();
    let w = BladePartition::blade_major(3, 3, 9).unwrap();
    StateLayout::new(q, w).unwrap()
}

fn mbc_bench(c: &mut Criterion) {
    let layout = layout();
    let n = layout.n_states();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    // 36 dense rotating-frame linearizations (row-major), as a linearizer would give.
    let a_k: Vec<Vec<f64>> = (0..36)
        .map(|_| (0..n * n).map(|_| rng.random_range(-1.0..1.0)).collect())
        .collect();
    let mut work = MbcWork::new(&layout);
    let a0 = MatRef::from_row_major_slice(&a_k[0], n, n);
    c.bench_function("mbc/state_matrix/n=312", |b| {
        b.iter(|| {
            mbc_state_matrix(
                &layout,
                &mut work,
                &RotorMotion::steady(0.4, 1.0),
                black_box(a0),
            );
            black_box(work.result()[(0, 0)])
        })
    });
    c.bench_function("mbc/average/n=312,N=36", |b| {
        b.iter(|| {
            let avg: Mat<f64> = average_state_matrix(&layout, 1.0, 0.0, 36, |psi, a| {
                let k = ((psi / TAU) * 36.0).round() as usize % 36;
                a.copy_from_slice(&a_k[k]);
            })
            .unwrap();
            black_box(avg[(0, 0)])
        })
    });
}

fn config() -> Criterion {
    Criterion::default().without_plots()
}

criterion_group! {
    name = benches;
    config = config();
    targets = mbc_bench
}
criterion_main!(benches);
