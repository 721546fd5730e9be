//! Benchmarks of the reference study end to end (`rotorsid analyze`'s
//! library pipeline): `analyze/nm80/5_winds` (7, 10, 13, 16, 19 m/s,
//! dynamic wake, the default excitation: five mode-shape records with the
//! quality verdict, two threads) and its parts at 13 m/s: steady state,
//! the reference's 40 s free decay, its identification and the exact
//! linearization.

use criterion::{Criterion, criterion_group, criterion_main};
use rotorsid_aero::Wake;
use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::experiment::free_decay;
use rotorsid_aeroelastic::linear::{isolated, linearize};
use rotorsid_aeroelastic::steady::steady_state;
use rotorsid_aeroelastic::study::{StudyOptions, operating_model, run_study, state_names};

use rotorsid_capture::Experiments;
use rotorsid_ident::{IdentParams, identify};

fn benches(c: &mut Criterion) {
    let b = catalogue::nm80().unwrap();
    let o = StudyOptions::reference(Wake::DynamicInflow(DynamicInflowModel::PittPeters));
    let mut g = c.benchmark_group("analyze");
    g.sample_size(10);
    let m = operating_model(&b, 13.0, &o).unwrap();
    g.bench_function("nm80/steady_state", |bch| {
        bch.iter(|| steady_state(&m, &o.steady).unwrap())
    });
    let st = steady_state(&m, &o.steady).unwrap();
    g.bench_function("nm80/simulation_40s", |bch| {
        bch.iter(|| free_decay(&m, &st, &o.decay).unwrap())
    });
    let rec = free_decay(&m, &st, &o.decay).unwrap().record;
    let ex = Experiments::new(vec![rec]).unwrap();
    let states = state_names(&m, true);
    let names: Vec<&str> = states.iter().map(String::as_str).collect();
    let ip = IdentParams::standard(1e12);
    g.bench_function("nm80/identification", |bch| {
        bch.iter(|| isolated(|| identify(&ex, &names, &ip).unwrap()))
    });
    g.bench_function("nm80/linearization", |bch| {
        bch.iter(|| linearize(&m, &st).unwrap())
    });
    let standard = StudyOptions::standard(Wake::DynamicInflow(DynamicInflowModel::PittPeters));
    g.bench_function("nm80/5_winds", |bch| {
        bch.iter(|| run_study(&b, &[7.0, 10.0, 13.0, 16.0, 19.0], &standard, 2, &|_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(study, benches);
criterion_main!(study);
