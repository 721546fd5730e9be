//! A free decay of the NM80-class blade at 7 m/s, timed (wall and CPU) and
//! ready for instruction counting:
//! `valgrind --tool=callgrind target/release/examples/nm80_profile [seconds] [frozen|dynamic]`
//! (defaults 1 s, frozen wake; the steady state is solved first; `40` is the
//! reference run, also measured by the criterion bench `aeroelastic/simulate`).

use rotorsid_aero::Wake;
use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::experiment::{DecayParams, free_decay};
use rotorsid_aeroelastic::steady::{SteadyParams, steady_state};
use rotorsid_aeroelastic::system::{AeroelasticModel, CouplingParams, StructureParams};

fn main() {
    let mut args = std::env::args().skip(1);
    let seconds: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1.0);
    let wake = match args.next().as_deref() {
        Some("dynamic") => Wake::DynamicInflow(DynamicInflowModel::PittPeters),
        _ => Wake::Frozen,
    };
    let b = catalogue::nm80().expect("blade");
    let sp = b.schedule.at(&b.aero, 7.0).expect("schedule");
    let op = rotorsid_aero::OperatingPoint::axial(7.0, sp.point.rotor_speed, sp.point.pitch);
    let m = AeroelasticModel::new(
        &b,
        op,
        CouplingParams::reference(wake),
        StructureParams::REFERENCE,
    )
    .expect("model");
    let s = steady_state(&m, &SteadyParams::TIGHT).expect("steady");
    let mut p = DecayParams::reference(1.0);
    p.duration = seconds;
    let (t0, c0) = (std::time::Instant::now(), cpu_seconds());
    let run = free_decay(&m, &s, &p).expect("decay");
    let cpu = cpu_seconds() - c0;
    let last = run.record.sample(run.record.n_samples() - 1);
    println!(
        "{} samples in {:?} (cpu {cpu:.2} s); last q1 {:e}, thrust {:e}",
        run.record.n_samples(),
        t0.elapsed(),
        last[0],
        last[2 * m.n_dof() + 2]
    );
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
