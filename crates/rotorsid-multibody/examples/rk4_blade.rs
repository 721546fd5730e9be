//! Times the reference run (40 s, RK4 at 0.5 ms, capture every step) of the
//! 15-DOF super-element blade, reporting wall and CPU time (the machine may
//! be shared): `cargo run --release -p rotorsid-multibody --example rk4_blade [runs] [steps]`
//! (defaults 3 runs of 80000 steps; `1 8000` under `valgrind --tool=callgrind`
//! counts the instructions per derivative independently of the machine load).

use std::time::Instant;

use rotorsid_integrate::{Rk4Params, Rk4Work, System, rk4_integrate};
use rotorsid_multibody::superelement::uniform_reference_blade;
use rotorsid_multibody::{Data, Model, hamiltonian_derivative, momentum};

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

/// User + system CPU time of this process [s] from /proc/self/stat (Linux).
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let fields: Vec<&str> = s
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let ticks = |k: usize| {
        fields
            .get(k)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (ticks(11) + ticks(12)) / 100.0
}

fn main() {
    let (model, _) = uniform_reference_blade(3).unwrap();
    let n = model.n_dof();
    let q: Vec<f64> = (0..n).map(|i| 0.01 * ((i as f64) * 0.7).sin()).collect();
    let qd = vec![0.0; n];
    let mut data = Data::new(&model);
    let mut p = vec![0.0; n];
    momentum(&model, &mut data, 0.0, &q, &qd, &mut p);
    let x0: Vec<f64> = q.into_iter().chain(p).collect();
    let mut args = std::env::args().skip(1);
    let runs: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(3);
    let steps: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(80_000);
    let mut sys = Blade {
        model: &model,
        data,
    };
    let mut work = Rk4Work::new(2 * n);
    let mut record = vec![0.0; (steps + 1) * 2 * n];
    for run in 0..runs {
        let mut x = x0.clone();
        let (w0, c0) = (Instant::now(), cpu_seconds());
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
        println!(
            "run {run}: {steps} steps of the {n}-DOF blade: wall {:.3} s, cpu {:.2} s",
            w0.elapsed().as_secs_f64(),
            cpu_seconds() - c0
        );
    }
}
