//! Time one 40 s free decay of the NM80-class blade at 7 m/s
//! (`cargo run --release -p rotorsid-aeroelastic --example nm80_decay`).

use rotorsid_aero::Wake;
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::experiment::{DecayParams, free_decay};
use rotorsid_aeroelastic::steady::{SteadyParams, steady_state};
use rotorsid_aeroelastic::system::{AeroelasticModel, CouplingParams, StructureParams};

fn main() {
    let b = catalogue::nm80().expect("blade");
    let sp = b.schedule.at(&b.aero, 7.0).expect("schedule");
    let op = rotorsid_aero::OperatingPoint::axial(7.0, sp.point.rotor_speed, sp.point.pitch);
    for wake in [
        Wake::Frozen,
        Wake::DynamicInflow(rotorsid_aero::dynamic_inflow::DynamicInflowModel::PittPeters),
        Wake::QuasiSteady,
    ] {
        let m = AeroelasticModel::new(
            &b,
            op,
            CouplingParams::reference(wake),
            StructureParams::REFERENCE,
        )
        .expect("model");
        let s = steady_state(&m, &SteadyParams::TIGHT).expect("steady");
        let t0 = std::time::Instant::now();
        let run = free_decay(
            &m,
            &s,
            &DecayParams::reference(
                std::env::args()
                    .nth(1)
                    .map(|s| s.parse().unwrap())
                    .unwrap_or(1.0),
            ),
        )
        .expect("decay");
        println!(
            "{wake:?}: {} steps, {} samples in {:?}",
            run.steps,
            run.record.n_samples(),
            t0.elapsed()
        );
        let q2 = run.record.channel("q2").unwrap();
        println!(
            "  q2 at 0, 1, 10, 40 s: {:.3e} {:.3e} {:.3e} {:.3e}",
            q2[0],
            q2[2000],
            q2[20000],
            q2[run.record.n_samples() - 1]
        );
    }
}
