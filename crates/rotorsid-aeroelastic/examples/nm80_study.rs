//! The reference study's sensitivity experiment: identified against exact
//! modes of the NM80-class blade at 7–19 m/s and amplitude scales 0.01, 1, 4,
//! 16, with the VAF per hinge (`cargo run --release -p rotorsid-aeroelastic
//! --example nm80_study [frozen|dynamic]`).

use rotorsid_aero::Wake;
use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aeroelastic::catalogue;
use rotorsid_aeroelastic::experiment::{DecayParams, free_decay, identified_states};
use rotorsid_aeroelastic::linear::linearize;
use rotorsid_aeroelastic::steady::{SteadyParams, steady_state};
use rotorsid_aeroelastic::study::{
    StudyOptions, decay_ident_params, identify_decay, operating_model,
};
use rotorsid_ident::{C64, mac};

fn main() {
    let dynamic = std::env::args().nth(1).as_deref() == Some("dynamic");
    let wake = if dynamic {
        Wake::DynamicInflow(DynamicInflowModel::PittPeters)
    } else {
        Wake::Frozen
    };
    let b = catalogue::nm80().unwrap();
    for u in [7.0, 10.0, 13.0, 16.0, 19.0] {
        let m = operating_model(&b, u, &StudyOptions::reference(wake)).unwrap();
        let st = steady_state(&m, &SteadyParams::TIGHT).unwrap();
        let exact = linearize(&m, &st).unwrap();
        let ex: Vec<_> = exact
            .modes
            .iter()
            .filter(|m| m.eigenvalue.1 != 0.0)
            .take(5)
            .collect();
        println!(
            "U = {u} m/s ({:?}): exact {}",
            wake,
            ex.iter()
                .map(|m| format!(
                    "{} {:.4} Hz ζ {:.4}",
                    m.label, m.frequency_hz, m.damping_ratio
                ))
                .collect::<Vec<_>>()
                .join("; ")
        );
        for scale in [0.01, 1.0, 4.0, 16.0] {
            let p = DecayParams::reference(scale);
            let run = free_decay(&m, &st, &p).unwrap();
            let n = m.n_dof();
            let states = identified_states(&m, dynamic);
            let id = match identify_decay(run.record, &states, &decay_ident_params(&m, 1e14), u)
                .map(|(id, _)| id)
            {
                Ok(x) => x,
                Err(e) => {
                    println!("  scale {scale}: identification failed: {e}");
                    continue;
                }
            };
            let mut line = format!("  scale {scale:>5}: cond {:.1e};", id.lsq.condition_number);
            for e in &ex {
                // pair by MAC of the hinge shapes, then frequency (the strongly
                // damped 1st flap is easily mistaken for the 1st lag by frequency alone)
                let phi: Vec<C64> = e.shape.iter().map(|&(r, i)| C64::new(r, i)).collect();
                let best = id
                    .modal
                    .modes
                    .iter()
                    .max_by(|x, y| {
                        let score = |m: &rotorsid_ident::Mode| {
                            mac(&phi, &m.shape[..n])
                                - 0.5 * (m.frequency_hz / e.frequency_hz - 1.0).abs()
                        };
                        score(x).total_cmp(&score(y))
                    })
                    .unwrap();
                line.push_str(&format!(
                    " {} Δf {:+.2}% ζ {:.4} (Δ {:+.1}%);",
                    e.label,
                    100.0 * (best.frequency_hz / e.frequency_hz - 1.0),
                    best.damping_ratio,
                    100.0 * (best.damping_ratio / e.damping_ratio - 1.0)
                ));
            }
            println!("{line}");
            let vaf: Vec<String> = id
                .fit
                .vaf_percent
                .iter()
                .take(n)
                .map(|v| format!("{v:.2}"))
                .collect();
            println!("    VAF q1..q{n} [%]: {}", vaf.join(" "));
            if dynamic {
                println!("    VAF a [%]: {:.2}", id.fit.vaf_percent[n]);
            }
        }
    }
}
