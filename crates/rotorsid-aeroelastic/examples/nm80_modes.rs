//! Steady state and exact modes of the NM80-class blade at a few wind speeds
//! (`cargo run --release -p rotorsid-aeroelastic --example nm80_modes`).

use rotorsid_aero::Wake;
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::linear::linearize;
use rotorsid_aeroelastic::steady::{SteadyParams, steady_state};
use rotorsid_aeroelastic::system::{AeroelasticModel, CouplingParams, StructureParams};

fn main() {
    let b = catalogue::nm80().expect("blade");
    for u in [7.0, 10.0, 13.0, 16.0, 19.0] {
        let sp = b.schedule.at(&b.aero, u).expect("schedule");
        let op = rotorsid_aero::OperatingPoint::axial(u, sp.point.rotor_speed, sp.point.pitch);
        let m = AeroelasticModel::new(
            &b,
            op,
            CouplingParams::reference(Wake::Frozen),
            StructureParams::REFERENCE,
        )
        .expect("model");
        let t0 = std::time::Instant::now();
        let s = steady_state(&m, &SteadyParams::TIGHT).expect("steady");
        let t1 = t0.elapsed();
        let lin = linearize(&m, &s).expect("lin");
        println!(
            "U {u}: Ω {:.3} rpm pitch {:.3}° P_rigid {:.3} MW T {:.1} kN | coupled P {:.3} MW T {:.1} kN a {:.4} | res {:.2e} {:.2e} it {} ({:?})",
            sp.point.rotor_speed * 30.0 / std::f64::consts::PI,
            sp.point.pitch.to_degrees(),
            sp.power / 1e6,
            sp.thrust / 1e3,
            s.rotor_power / 1e6,
            s.rotor_thrust / 1e3,
            s.induction[0],
            s.force_residual,
            s.induction_residual,
            s.iterations,
            t1
        );
        println!(
            "   q = {:?}",
            s.q.iter().map(|v| format!("{v:.2e}")).collect::<Vec<_>>()
        );
        for md in lin.modes.iter().take(8) {
            println!(
                "   {:12} f {:8.4} Hz  ζ {:8.5}  part {:?}",
                md.label,
                md.frequency_hz,
                md.damping_ratio,
                md.participation.map(|x| (x * 100.0).round())
            );
        }
    }
}
