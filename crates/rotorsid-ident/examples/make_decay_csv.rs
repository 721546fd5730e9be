//! Generate `examples/decay.csv` (+ `decay.json`): the free decay of a 3-DOF blade-like model.
//!
//! `q̈ + C q̇ + K q = 0` with `q = [lag, flap, torsion]` (unit mass matrix),
//! states `[q1, q2, q3, q1dot, q2dot, q3dot]`, sampled at 200 Hz for 10 s
//! by the exact discrete map `A_d = exp(A_c Δt)`, plus seeded white
//! measurement noise of 0.1 % RMS; the exact modes are listed in the sidecar
//! metadata.
//!
//! `cargo run -p rotorsid-ident --example make_decay_csv -- examples/decay.csv`

use std::f64::consts::PI;
use std::path::PathBuf;

use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rotorsid_capture::{Channel, Record, write_csv};
use rotorsid_ident::{ModalParams, continuous_to_discrete, modal_analysis};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "examples/decay.csv".into()),
    );
    // Uncoupled frequencies [Hz] and damping ratios, then weak coupling.
    let f = [1.1, 0.8, 6.5];
    let z = [0.005, 0.25, 0.03];
    let w: Vec<f64> = f.iter().map(|f| 2.0 * PI * f).collect();
    let mut k = Mat::<f64>::from_fn(3, 3, |i, j| if i == j { w[i] * w[i] } else { 0.0 });
    let mut c = Mat::<f64>::from_fn(3, 3, |i, j| if i == j { 2.0 * z[i] * w[i] } else { 0.0 });
    for (i, j, kk, cc) in [(0, 1, 4.0, 0.2), (1, 2, 30.0, 0.3)] {
        k[(i, j)] = kk;
        k[(j, i)] = kk;
        c[(i, j)] = cc;
        c[(j, i)] = cc;
    }
    let a_c = Mat::<f64>::from_fn(6, 6, |i, j| match (i, j) {
        (i, j) if i < 3 && j == i + 3 => 1.0,
        (i, j) if i >= 3 && j < 3 => -k[(i - 3, j)],
        (i, j) if i >= 3 && j >= 3 => -c[(i - 3, j - 3)],
        _ => 0.0,
    });
    let dt = 0.005;
    let n_samples = 2001;
    let a_d = continuous_to_discrete(a_c.as_ref(), dt);
    let mut x = vec![0.05, 0.2, 0.01, 0.0, 0.0, 0.3];
    let mut values = Vec::with_capacity(6 * n_samples);
    for _ in 0..n_samples {
        values.extend_from_slice(&x);
        x = (0..6)
            .map(|i| (0..6).map(|j| a_d[(i, j)] * x[j]).sum())
            .collect();
    }
    let channels = vec![
        Channel::new("q1", "rad"),
        Channel::new("q2", "rad"),
        Channel::new("q3", "rad"),
        Channel::new("q1dot", "rad/s"),
        Channel::new("q2dot", "rad/s"),
        Channel::new("q3dot", "rad/s"),
    ];
    // Measurement noise: 0.1 % of each channel's RMS, seeded.
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let rms: Vec<f64> = (0..6)
        .map(|i| {
            (values.iter().skip(i).step_by(6).map(|v| v * v).sum::<f64>() / n_samples as f64).sqrt()
        })
        .collect();
    for (idx, v) in values.iter_mut().enumerate() {
        let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random());
        let g = (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos();
        *v += 1e-3 * rms[idx % 6] * g;
    }
    let mut record = Record::from_sample_major(channels, dt, 0.0, values)?;
    let mut p = ModalParams::named(vec![]);
    p.displacements = Some(vec![0, 1, 2]);
    let exact = modal_analysis(a_c.as_ref(), &p)?;
    record.metadata.insert(
        "source".into(),
        serde_json::json!("cargo run -p rotorsid-ident --example make_decay_csv (exact discrete free decay of a 3-DOF lag/flap/torsion model, 0.1 % RMS noise)"),
    );
    record.metadata.insert(
        "exact_modes".into(),
        serde_json::json!(exact
            .modes
            .iter()
            .map(|m| serde_json::json!({"frequency_hz": m.frequency_hz, "damping_ratio": m.damping_ratio}))
            .collect::<Vec<_>>()),
    );
    write_csv(&record, &path)?;
    for m in &exact.modes {
        println!("{:.6} Hz  ζ = {:.6}", m.frequency_hz, m.damping_ratio);
    }
    Ok(())
}
