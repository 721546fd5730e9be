//! Benchmarks: steady uniform and annular BEM solves, one allocation-free
//! section-loads evaluation and one unsteady attached-flow derivative and
//! output evaluation, on a 20-section NREL 5-MW rotor.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rotorsid_aero::builtin::{nrel5mw, nrel5mw_polars, nrel5mw_spec};
use rotorsid_aero::unsteady::{self, SectionConstants, SectionInput};
use rotorsid_aero::{
    AxialInduction, BladeInput, Data, InductionLayout, Interpolation, LoadFrame, LoadParams, Model,
    OperatingPoint, RotorBuilder, SectionAirfoil, SectionSpec, SolveParams, bem_solve, blade_loads,
};

/// The NREL 5-MW blade resampled to 20 sections (linear in radius between the
/// 19 AeroDyn nodes; airfoil of the nearest node).
fn rotor20() -> Model {
    let base = nrel5mw(Interpolation::Linear).unwrap();
    let s = base.sections();
    let mut b = RotorBuilder::new(nrel5mw_spec(), Interpolation::Linear);
    for p in nrel5mw_polars().unwrap() {
        b = b.airfoil(p);
    }
    let (r0, r1) = (s[0].radius, s[s.len() - 1].radius);
    for i in 0..20 {
        let r = r0 + (r1 - r0) * i as f64 / 19.0;
        let k = s.partition_point(|x| x.radius <= r).clamp(1, s.len() - 1);
        let t = (r - s[k - 1].radius) / (s[k].radius - s[k - 1].radius);
        let near = if t < 0.5 { k - 1 } else { k };
        b = b.section(SectionSpec {
            radius: r,
            chord: s[k - 1].chord + t * (s[k].chord - s[k - 1].chord),
            twist: s[k - 1].twist + t * (s[k].twist - s[k - 1].twist),
            airfoil: SectionAirfoil::Index(s[near].polar),
            aero_centre: 0.25,
            load_point: 0.25,
        });
    }
    b.build().unwrap()
}

fn bench(c: &mut Criterion) {
    let model = rotor20();
    let mut data = Data::new(&model);
    let op = OperatingPoint::axial(8.0, 7.55 * 8.0 / 63.0, 0.0);
    let uniform = SolveParams::tight(InductionLayout::Uniform, true, true);
    let annular = SolveParams::tight(InductionLayout::Annular, true, true);
    c.bench_function("aero/bem_uniform/n_sections=20", |b| {
        b.iter(|| bem_solve(&model, &mut data, black_box(&op), &uniform).unwrap())
    });
    c.bench_function("aero/bem_annular/n_sections=20", |b| {
        b.iter(|| bem_solve(&model, &mut data, black_box(&op), &annular).unwrap())
    });
    bem_solve(&model, &mut data, &op, &annular).unwrap();
    let a: Vec<f64> = data.sections.iter().map(|x| x.a).collect();
    let ap: Vec<f64> = data.sections.iter().map(|x| x.a_prime).collect();
    let mut input = BladeInput::new(&model, 0.3);
    for (i, v) in input.velocity.iter_mut().enumerate() {
        *v = [0.0, 0.01 * i as f64, 0.05];
    }
    let params = LoadParams {
        tip_loss: true,
        hub_loss: true,
        drag_in_induction: true,
        frame: LoadFrame::Chord,
    };
    c.bench_function("aero/section_loads/n_sections=20", |b| {
        b.iter(|| {
            blade_loads(
                &model,
                &mut data,
                black_box(&op),
                &input,
                AxialInduction::PerSection(&a),
                &ap,
                &params,
            )
        })
    });
    // unsteady attached flow on the same 20 sections, moving inputs
    let sections: Vec<SectionConstants> = model
        .sections()
        .iter()
        .map(|s| SectionConstants {
            chord: s.chord,
            lift_slope: 2.0 * std::f64::consts::PI,
            zero_lift_angle: -0.03,
        })
        .collect();
    let umodel = unsteady::Model::new(sections, unsteady::Params::jones()).unwrap();
    let mut udata = unsteady::Data::new(&umodel);
    let inputs: Vec<SectionInput> = (0..umodel.n_sections())
        .map(|i| SectionInput {
            speed: 10.0 + 3.0 * i as f64,
            alpha: 0.05 + 0.002 * i as f64,
            normal_velocity_rate: 0.3,
            pitch_rate: 0.01 * i as f64,
            pitch_acceleration: 0.1,
        })
        .collect();
    let x: Vec<f64> = (0..umodel.state_dim()).map(|j| 0.001 * j as f64).collect();
    let mut dxdt = vec![0.0; umodel.state_dim()];
    c.bench_function("aero/unsteady/derivative/n_sections=20", |b| {
        b.iter(|| unsteady::derivative(&umodel, black_box(&inputs), black_box(&x), &mut dxdt))
    });
    c.bench_function("aero/unsteady/outputs/n_sections=20", |b| {
        b.iter(|| unsteady::outputs(&umodel, &mut udata, black_box(&inputs), black_box(&x)))
    });
    c.bench_function("aero/unsteady/evaluate/n_sections=20", |b| {
        b.iter(|| {
            unsteady::evaluate(
                &umodel,
                &mut udata,
                black_box(&inputs),
                black_box(&x),
                &mut dxdt,
            )
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
