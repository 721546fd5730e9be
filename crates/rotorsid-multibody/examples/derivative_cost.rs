//! Repeats one Hamiltonian state derivative of the super-element blade with
//! `n_el` elements (5 DOF each) `reps` times, for instruction counts that do
//! not depend on the machine load:
//! `valgrind --tool=callgrind target/release/examples/derivative_cost 3 10000`
//! (inclusive cost of `hamiltonian_derivative` / reps = instructions per derivative).

use std::hint::black_box;

use rotorsid_multibody::superelement::uniform_reference_blade;
use rotorsid_multibody::{Data, hamiltonian_derivative, momentum};

fn main() {
    let mut args = std::env::args().skip(1);
    let n_el: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(3);
    let reps: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(10_000);
    let (model, _) = uniform_reference_blade(n_el).unwrap();
    let n = model.n_dof();
    let q: Vec<f64> = (0..n).map(|i| 0.01 * ((i as f64) * 0.7).sin()).collect();
    let qd: Vec<f64> = (0..n).map(|i| 0.1 * ((i as f64) * 1.3).cos()).collect();
    let mut data = Data::new(&model);
    let mut p = vec![0.0; n];
    momentum(&model, &mut data, 0.0, &q, &qd, &mut p);
    let x: Vec<f64> = q.into_iter().chain(p).collect();
    let mut dx = vec![0.0; 2 * n];
    let mut acc = 0.0;
    for k in 0..reps {
        hamiltonian_derivative(
            &model,
            &mut data,
            0.1 + 1e-6 * k as f64,
            black_box(&x),
            &mut dx,
        );
        acc += dx[n];
    }
    println!("n_dof = {n}: {reps} derivatives, checksum {acc:e}");
}
