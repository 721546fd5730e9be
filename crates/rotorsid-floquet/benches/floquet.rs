//! Benchmarks: periodic identification (n = 4, N = 400, 100 periods) and the monodromy of 400 maps of 31 states.

use criterion::{Criterion, criterion_group, criterion_main};
use faer::Mat;
use rotorsid_floquet::{
    FloquetParams, PeriodicLinearSystem, discretize_periodic, floquet_analysis, monodromy_discrete,
};
use rotorsid_ident::{PeriodicParams, PeriodicSeries, identify_periodic, simulate_periodic};
use std::hint::black_box;

/// Two coupled oscillators with periodic stiffness and coupling, `T = 2π`.
struct Coupled4;
impl PeriodicLinearSystem for Coupled4 {
    fn dim(&self) -> usize {
        4
    }
    fn period(&self) -> f64 {
        std::f64::consts::TAU
    }
    fn state_matrix(&mut self, t: f64, a: &mut [f64]) {
        let (s, c) = t.sin_cos();
        #[rustfmt::skip]
        let m = [
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            -(0.49 + 0.1 * c), -0.2 * s, -0.05, 0.0,
            -0.2 * c, -(2.56 + 0.15 * s), 0.0, -0.08,
        ];
        a.copy_from_slice(&m);
    }
}

fn identify_periodic_bench(c: &mut Criterion) {
    let n_per = 400;
    let a_k = discretize_periodic(&mut Coupled4, n_per, 2).unwrap();
    let states: Vec<String> = ["q1", "q2", "dq1", "dq2"].map(String::from).to_vec();
    let exact = rotorsid_ident::PeriodicModel {
        a: a_k,
        states: states.clone(),
        columns: vec![0; n_per],
        condition_numbers: vec![1.0; n_per],
        min_singular_values: vec![1.0; n_per],
        routes: vec![rotorsid_ident::SolveRoute::Householder; n_per],
    };
    // Four experiments of 25 periods each: 100 periods, 100 columns per A_k.
    let initial = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let data: Vec<Vec<f64>> = initial
        .iter()
        .map(|x0| simulate_periodic(&exact, x0, 0, 25 * n_per + 1))
        .collect();
    let series: Vec<PeriodicSeries> = data
        .iter()
        .map(|d| PeriodicSeries {
            samples: d,
            first_azimuth_step: 0,
        })
        .collect();
    let params = PeriodicParams {
        period_samples: n_per,
        lsq: rotorsid_ident::LsqParams::qr(1e10),
    };
    c.bench_function("floquet/identify_periodic/n=4,N=400,periods=100", |b| {
        b.iter(|| identify_periodic(black_box(&series), &states, &params).unwrap())
    });
}

fn monodromy_bench(c: &mut Criterion) {
    let (n, n_per) = (31, 400);
    // Deterministic, well-scaled maps I + 0.01 G (G entries in [−1, 1]).
    let a_k: Vec<Mat<f64>> = (0..n_per)
        .map(|k| {
            Mat::from_fn(n, n, |i, j| {
                let g = ((k * 977 + i * 31 + j) as f64 * 0.618_033_988_75).fract() * 2.0 - 1.0;
                (if i == j { 1.0 } else { 0.0 }) + 0.01 * g
            })
        })
        .collect();
    c.bench_function("floquet/monodromy/n=31,N=400", |b| {
        b.iter(|| monodromy_discrete(black_box(&a_k)).unwrap())
    });
    let params = FloquetParams {
        n_harmonics: 3,
        marginal_tolerance: 1e-9,
        keep_periodic_shapes: false,
    };
    c.bench_function("floquet/analysis/n=31,N=400", |b| {
        b.iter(|| floquet_analysis(black_box(&a_k), 1e-3, &params).unwrap())
    });
}

fn config() -> Criterion {
    Criterion::default().without_plots()
}

criterion_group! {
    name = benches;
    config = config();
    targets = identify_periodic_bench, monodromy_bench
}
criterion_main!(benches);
