//! Cost of one coupled derivative, with and without aerodynamics
//! (`cargo run --release -p rotorsid-aeroelastic --example nm80_timing`).

use rotorsid_aero::Wake;
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::steady::{SteadyParams, steady_state};
use rotorsid_aeroelastic::system::{
    AeroelasticModel, AeroelasticSystem, CouplingParams, StructureParams,
};
use rotorsid_integrate::System;

fn main() {
    let b = catalogue::nm80().expect("blade");
    let sp = b.schedule.at(&b.aero, 7.0).expect("schedule");
    let op = rotorsid_aero::OperatingPoint::axial(7.0, sp.point.rotor_speed, sp.point.pitch);
    for aero in [true, false] {
        let mut c = CouplingParams::reference(Wake::Frozen);
        c.aerodynamics = aero;
        let m = AeroelasticModel::new(&b, op, c, StructureParams::REFERENCE).expect("model");
        let s = steady_state(&m, &SteadyParams::TIGHT).expect("steady");
        let mut sys = AeroelasticSystem::new(&m, &s.induction, &s.a_prime);
        let mut d = vec![0.0; m.state_dim()];
        let n = 200_000;
        let t0 = std::time::Instant::now();
        for k in 0..n {
            sys.derivative(k as f64 * 1e-6, &s.x, &mut d);
        }
        println!("aero {aero}: {:?} per derivative", t0.elapsed() / n);
    }
    let mut data = rotorsid_aero::Data::new(&b.aero);
    let _ = &mut data;
}
