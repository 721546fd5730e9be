//! Benchmarks: one state derivative of super-element blades (3, 6, 12, 24
//! elements) on a spinning hub, and the reference 40 s RK4 run of the
//! 15-DOF blade with capture at 2 kHz.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rotorsid_integrate::{Rk4Params, Rk4Work, System, rk4_integrate};
use rotorsid_multibody::superelement::uniform_reference_blade;
use rotorsid_multibody::{
    Data, Model, hamiltonian_derivative, momentum, second_order_derivative, update_configuration,
};

fn blade(n_el: usize) -> Model {
    uniform_reference_blade(n_el).unwrap().0
}

fn state(model: &Model) -> Vec<f64> {
    let n = model.n_dof();
    let q: Vec<f64> = (0..n).map(|i| 0.01 * ((i as f64) * 0.7).sin()).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.1 * ((i as f64) * 1.3).cos()).collect();
    let mut data = Data::new(model);
    let mut p = vec![0.0; n];
    momentum(model, &mut data, 0.0, &q, &qd, &mut p);
    q.into_iter().chain(p).collect()
}

struct Blade<'a> {
    model: &'a Model,
    data: Data,
}

impl System for Blade<'_> {
    fn dim(&self) -> usize {
        2 * self.model.n_dof()
    }
    fn derivative(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        hamiltonian_derivative(self.model, &mut self.data, t, x, dxdt);
    }
}

fn derivative(c: &mut Criterion) {
    for n_el in [3, 6, 12, 24] {
        let model = blade(n_el);
        let n = model.n_dof();
        let x = state(&model);
        let mut data = Data::new(&model);
        let mut dx = vec![0.0; 2 * n];
        c.bench_function(&format!("multibody/derivative/n_dof={n}"), |b| {
            b.iter(|| {
                hamiltonian_derivative(&model, &mut data, 0.1, black_box(&x), &mut dx);
                black_box(dx[0])
            })
        });
        if n_el == 3 {
            c.bench_function(&format!("multibody/configuration/n_dof={n}"), |b| {
                b.iter(|| {
                    update_configuration(&model, &mut data, 0.1, black_box(&x[..n]));
                    black_box(data.mass_matrix()[0])
                })
            });
            c.bench_function(
                &format!("multibody/derivative_second_order/n_dof={n}"),
                |b| {
                    b.iter(|| {
                        second_order_derivative(&model, &mut data, 0.1, black_box(&x), &mut dx);
                        black_box(dx[0])
                    })
                },
            );
        }
    }
}

fn integrate(c: &mut Criterion) {
    let model = blade(3);
    let n = model.n_dof();
    let x0 = state(&model);
    let steps = 80_000;
    let mut sys = Blade {
        model: &model,
        data: Data::new(&model),
    };
    let mut work = Rk4Work::new(2 * n);
    // capture at 2 kHz = every 0.5 ms step: preallocated record of all states
    let mut record = vec![0.0; (steps + 1) * 2 * n];
    let mut group = c.benchmark_group("integrate");
    group.sample_size(10);
    group.bench_function(format!("rk4/n_dof={n},steps={steps}"), |b| {
        b.iter(|| {
            let mut x = x0.clone();
            rk4_integrate(
                &mut sys,
                &mut work,
                &Rk4Params {
                    dt: 5e-4,
                    n_steps: steps,
                    observe_every: 1,
                    bound: Some(1e9),
                },
                0.0,
                &mut x,
                |_, k, _, x| record[k * 2 * n..(k + 1) * 2 * n].copy_from_slice(x),
            )
            .unwrap();
            black_box(record[record.len() - 1])
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = derivative, integrate
}
criterion_main!(benches);
