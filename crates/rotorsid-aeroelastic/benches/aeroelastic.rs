//! Benchmarks: one coupled derivative of the NM80-class blade, and the whole
//! reference experiment (40 s, 80,000 RK4 steps, 2 kHz capture), with
//! quasi-steady and with unsteady section aerodynamics (`,unsteady`).

use criterion::{Criterion, criterion_group, criterion_main};
use rotorsid_aero::OperatingPoint;
use rotorsid_aero::Wake;
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::experiment::{DecayParams, free_decay};
use rotorsid_aeroelastic::steady::{SteadyParams, steady_state};
use rotorsid_aeroelastic::system::{
    AeroelasticModel, AeroelasticSystem, CouplingParams, StructureParams,
};
use rotorsid_integrate::System;

fn benches(c: &mut Criterion) {
    let b = catalogue::nm80().unwrap();
    let s = b.schedule.at(&b.aero, 7.0).unwrap();
    let op = OperatingPoint::axial(7.0, s.point.rotor_speed, s.point.pitch);
    let m = AeroelasticModel::new(
        &b,
        op,
        CouplingParams::reference(Wake::Frozen),
        StructureParams::REFERENCE,
    )
    .unwrap();
    let st = steady_state(&m, &SteadyParams::TIGHT).unwrap();
    let mut g = c.benchmark_group("aeroelastic");
    let mut sys = AeroelasticSystem::new(&m, &st.induction, &st.a_prime);
    let mut d = vec![0.0; m.state_dim()];
    let x = st.x.clone();
    g.bench_function("derivative/nm80", |bch| {
        bch.iter(|| sys.derivative(0.0, std::hint::black_box(&x), &mut d))
    });
    g.sample_size(10);
    let p = DecayParams::reference(1.0);
    g.bench_function("simulate/nm80,40s", |bch| {
        bch.iter(|| free_decay(&m, &st, &p).unwrap().record.n_samples())
    });
    let mut cu = CouplingParams::reference(Wake::Frozen);
    cu.unsteady = Some(rotorsid_aero::unsteady::Params::jones());
    let mu = AeroelasticModel::new(&b, op, cu, StructureParams::REFERENCE).unwrap();
    let su = steady_state(&mu, &SteadyParams::TIGHT).unwrap();
    g.bench_function("simulate/nm80,40s,unsteady", |bch| {
        bch.iter(|| free_decay(&mu, &su, &p).unwrap().record.n_samples())
    });
    g.finish();
}

criterion_group!(group, benches);
criterion_main!(group);
