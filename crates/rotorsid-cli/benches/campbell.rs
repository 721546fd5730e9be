//! Benchmark of `rotorsid campbell`'s computation: a 12-point Campbell
//! diagram (steady state, exact linearization and modes at each point, in
//! parallel on two threads, then the tracking by MAC), without the files:
//! `campbell/nrel5mw_rotor/12_winds` (the three-bladed rotor in the fixed
//! frame, 3–25 m/s on the blade's schedule, frozen wake; issue 17's target
//! is under 2 s), `campbell/nrel5mw_blade/12_winds` (one blade, rotating
//! frame) and `campbell/nm80_blade/12_winds` (4–26 m/s).

use clap::Parser;
use criterion::{Criterion, criterion_group, criterion_main};
use rotorsid_cli::cmd_campbell::{CampbellArgs, compute};

#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    args: CampbellArgs,
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("campbell");
    g.sample_size(10);
    for (what, blade, winds) in [
        ("rotor", "nrel5mw", "3,5,7,9,11,13,15,17,19,21,23,25"),
        ("blade", "nrel5mw", "3,5,7,9,11,13,15,17,19,21,23,25"),
        ("blade", "nm80", "4,6,8,10,12,14,16,18,20,22,24,26"),
    ] {
        let flag = format!("--{what}");
        let args = Cli::parse_from(["campbell", flag.as_str(), blade, "--winds", winds]).args;
        g.bench_function(format!("{blade}_{what}/12_winds"), |b| {
            b.iter(|| compute(&args, 2).unwrap())
        });
    }
    g.finish();
}

criterion_group!(campbell, benches);
criterion_main!(campbell);
