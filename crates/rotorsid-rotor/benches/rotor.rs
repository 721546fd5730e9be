//! Benchmarks of the rotor: the exact linearization of the 3-blade NREL 5-MW
//! rotor (3 × 15 = 45 structural DOF, frozen wake and dynamic inflow) and the
//! whole fixed-frame mode analysis at one operating point, and a 40 s free
//! decay of that rotor (RK4, 0.5 ms, 2 kHz record, one blade perturbed).

use criterion::{Criterion, criterion_group, criterion_main};
use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aero::{OperatingPoint, Wake};
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::experiment::DecayParams;
use rotorsid_aeroelastic::steady::SteadyParams;
use rotorsid_aeroelastic::system::{CouplingParams, StructureParams};
use rotorsid_rotor::{
    RotorModel, RotorParams, linearize_rotor, perturb_blade, rotor_free_decay, rotor_modes,
};
use std::hint::black_box;

fn rotor_bench(c: &mut Criterion) {
    let blade = catalogue::nrel5mw().unwrap();
    let op = OperatingPoint::axial(8.0, 9.0 * std::f64::consts::PI / 30.0, 0.0);
    for (name, wake) in [
        ("frozen", Wake::Frozen),
        ("oye", Wake::DynamicInflow(DynamicInflowModel::Oye)),
    ] {
        let coupling = CouplingParams::reference(wake);
        let model = RotorModel::new(&blade, op, coupling, StructureParams::REFERENCE).unwrap();
        let steady = model.steady_state(&SteadyParams::TIGHT).unwrap();
        c.bench_function(
            &format!("rotor/linearize/nrel5mw,B=3,n_dof=45,{name}"),
            |b| b.iter(|| black_box(linearize_rotor(&model, &steady).unwrap().a[0])),
        );
    }
    let params = RotorParams {
        coupling: CouplingParams::reference(Wake::Frozen),
        structure: StructureParams::REFERENCE,
        steady: SteadyParams::TIGHT,
        n_azimuths: 1,
    };
    c.bench_function("rotor/rotor_modes/nrel5mw,B=3,n_dof=45,frozen", |b| {
        b.iter(|| black_box(rotor_modes(&blade, op, &params).unwrap().modes.len()))
    });
    let model = RotorModel::new(&blade, op, params.coupling, params.structure).unwrap();
    let steady = model.steady_state(&SteadyParams::TIGHT).unwrap();
    let decay = DecayParams::reference(0.01);
    let x0 = perturb_blade(
        &model,
        &steady,
        0,
        &decay.perturbation,
        decay.amplitude_scale,
    );
    let mut g = c.benchmark_group("rotor/decay");
    g.sample_size(10);
    g.bench_function("nrel5mw,40s", |b| {
        b.iter(|| {
            let run = rotor_free_decay(&model, &steady, x0.clone(), &decay).unwrap();
            black_box(run.steps)
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots().sample_size(20);
    targets = rotor_bench
}
criterion_main!(benches);
