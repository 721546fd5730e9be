//! Excitation design by measurement: the first five exact modes of the
//! NM80-class blade (7, 13, 19 m/s) and the NREL 5-MW (8, 11.4, 16 m/s),
//! dynamic wake, uniform induction, identified from the reference single
//! record and from the mode-shape records, at amplitude scale 1, against the
//! issue-13 tolerances (|Δf/f| ≤ 1.5 %, |Δζ| ≤ 0.12 ζ + 0.002, MAC ≥ 0.9)
//! (`cargo run --release -p rotorsid-aeroelastic --example excitation_design
//! [scale] [design...]`, designs `reference`, `modes`).

use rotorsid_aero::Wake;
use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::excitation::{Excitation, ModeShapeParams, plan_records, run_records};
use rotorsid_aeroelastic::linear::{isolated, linearize};
use rotorsid_aeroelastic::steady::steady_state;
use rotorsid_aeroelastic::study::{StudyOptions, exact_as_mode, operating_model, state_names};
use rotorsid_capture::Experiments;
use rotorsid_ident::{IdentParams, Mode, identify, pair_modes};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scale: f64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let designs: Vec<String> = if args.len() > 1 {
        args[1..].to_vec()
    } else {
        vec!["reference".into(), "modes".into()]
    };
    let cases = [
        ("nm80", vec![7.0, 13.0, 19.0]),
        ("nrel5mw", vec![8.0, 11.4, 16.0]),
    ];
    for design in &designs {
        let excitation = match design.as_str() {
            "reference" => Excitation::Reference,
            "modes" => Excitation::standard(),
            other => {
                // modes:E_FOLDS:MIN:MAX
                let f: Vec<f64> = other
                    .split(':')
                    .skip(1)
                    .map(|v| v.parse().unwrap())
                    .collect();
                Excitation::ModeShapes(ModeShapeParams {
                    n_modes: 5,
                    decay_e_folds: f[0],
                    min_duration: f[1],
                    max_duration: f[2],
                })
            }
        };
        println!("== design {design}, amplitude scale {scale}");
        let mut n_fail = 0;
        for (name, winds) in &cases {
            let b = catalogue::builtin_blade(name).unwrap().unwrap();
            for &u in winds {
                let mut o =
                    StudyOptions::reference(Wake::DynamicInflow(DynamicInflowModel::PittPeters));
                o.decay.amplitude_scale = scale;
                let m = operating_model(&b, u, &o).unwrap();
                let st = steady_state(&m, &o.steady).unwrap();
                let lin = linearize(&m, &st).unwrap();
                let plan = plan_records(&m, &st, &lin, &excitation, &o.decay).unwrap();
                let t = std::time::Instant::now();
                let runs = run_records(&m, &st, &plan, &o.decay, |_, _| {}).unwrap();
                let sim_s = t.elapsed().as_secs_f64();
                let recs = runs.into_iter().map(|r| r.record).collect();
                let ex = Experiments::new(recs).unwrap();
                let n = m.n_dof();
                let states = state_names(&m, true);
                let names: Vec<&str> = states.iter().map(String::as_str).collect();
                let mut ip = IdentParams::standard(o.max_condition);
                ip.displacements = Some((1..=n).map(|i| format!("q{i}")).collect());
                let id = isolated(|| identify(&ex, &names, &ip)).unwrap();
                let exact: Vec<Mode> = lin
                    .modes
                    .iter()
                    .filter(|e| e.eigenvalue.1 != 0.0)
                    .map(exact_as_mode)
                    .collect();
                let idq: Vec<Mode> = id
                    .modal
                    .modes
                    .iter()
                    .map(|m| Mode {
                        shape: m.shape[..n].to_vec(),
                        ..m.clone()
                    })
                    .collect();
                let pairs = pair_modes(&exact, &idq, &o.pair);
                let durations: Vec<String> =
                    plan.iter().map(|p| format!("{:.1}", p.duration)).collect();
                println!(
                    "{name} {u} m/s: records [{}] s, simulation {sim_s:.2} s, cond {:.1e}",
                    durations.join(", "),
                    id.lsq.condition_number
                );
                for (e, ex_mode) in exact.iter().enumerate().take(5) {
                    let label = &lin
                        .modes
                        .iter()
                        .filter(|e| e.eigenvalue.1 != 0.0)
                        .nth(e)
                        .unwrap()
                        .label;
                    match pairs.iter().find(|p| p.a == e) {
                        Some(p) => {
                            let im = &idq[p.b];
                            let df = im.frequency_hz / ex_mode.frequency_hz - 1.0;
                            let dz = im.damping_ratio - ex_mode.damping_ratio;
                            let ok = df.abs() <= 0.015
                                && dz.abs() <= 0.12 * ex_mode.damping_ratio + 0.002
                                && p.mac >= 0.9;
                            if !ok {
                                n_fail += 1;
                            }
                            println!(
                                "  {label:<12} f {:.4} / {:.4} Hz ({:+.2} %)  ζ {:.4} / {:.4} (Δ {:+.4}, tol {:.4})  MAC {:.3} {}",
                                im.frequency_hz,
                                ex_mode.frequency_hz,
                                100.0 * df,
                                im.damping_ratio,
                                ex_mode.damping_ratio,
                                dz,
                                0.12 * ex_mode.damping_ratio + 0.002,
                                p.mac,
                                if ok { "ok" } else { "FAIL" }
                            );
                        }
                        None => {
                            n_fail += 1;
                            println!("  {label:<12} not identified FAIL");
                        }
                    }
                }
            }
        }
        println!("design {design}: {n_fail} of 30 modes outside the tolerances");
    }
}
