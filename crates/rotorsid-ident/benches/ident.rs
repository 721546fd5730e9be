//! Benchmarks of the identification: the stable least-squares solve, the whole pipeline, and log + eigen.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use faer::MatRef;
use rotorsid_ident::{
    IdentParams, LsqMethod, LsqParams, ModalParams, ZohParams, discrete_to_continuous, identify,
    least_squares, modes_from_eigen,
};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let n = 30;
    let n_pairs = 80_000;
    let sys = common::random_system(30, n);
    let rec = common::decay(&sys, &common::random_x0(30, n), n_pairs + 1, 0.0, 0.0, 0);
    let z = MatRef::from_column_major_slice(rec.as_slice(), n, n_pairs + 1);
    let (x, y) = (z.subcols(0, n_pairs), z.subcols(1, n_pairs));
    for (name, method) in [
        ("least_squares", LsqMethod::Qr),
        ("least_squares_householder", LsqMethod::Householder),
        ("least_squares_normal_equations", LsqMethod::NormalEquations),
    ] {
        let params = LsqParams {
            method,
            max_condition: 1e8,
            rank: None,
        };
        c.bench_function(&format!("ident/{name}/n=30,N=80000"), |b| {
            b.iter(|| least_squares(black_box(x), black_box(y), &params).unwrap())
        });
    }
    let ex = common::experiments(vec![rec.clone()]);
    let names = common::state_names(n);
    let states: Vec<&str> = names.iter().map(String::as_str).collect();
    let params = IdentParams::standard(1e8);
    c.bench_function("ident/pipeline/n=30,N=80000", |b| {
        b.iter(|| identify(black_box(&ex), &states, &params).unwrap())
    });

    let sys31 = common::random_system(31, 31);
    let modal = ModalParams::named(common::state_names(31));
    let zoh = ZohParams::standard();
    c.bench_function("ident/modes/n=31", |b| {
        b.iter(|| {
            let cont =
                discrete_to_continuous(black_box(sys31.a_d.as_ref()), sys31.dt, &zoh).unwrap();
            modes_from_eigen(&cont.eigenvalues, cont.eigenvectors.as_ref(), &modal).unwrap()
        })
    });
}

criterion_group! {
    name = ident;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(ident);
