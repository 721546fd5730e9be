//! Shared test fixtures: linear modal systems sampled exactly (ZOH), their free decays and white-noise responses, seeded.
#![allow(dead_code)]

use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rotorsid_capture::{Channel, Experiments, Record};
use rotorsid_ident::matrix_exp;
use rotorsid_oma::OmaResult;
use std::f64::consts::{PI, TAU};

/// A classically damped system in modal coordinates, state
/// `[η₁, η̇₁, η₂, η̇₂, …]`, outputs `y = Φ η` (displacements) or `Φ η̇`
/// (velocities), sampled exactly: `A_d = exp(A_c Δt)` and the ZOH input
/// matrix `B_d` of unit modal forces from the exponential of `[[A_c, B], [0, 0]]`.
pub struct ModalSystem {
    /// (natural frequency [Hz], damping ratio) per mode.
    pub modes: Vec<(f64, f64)>,
    /// Sensor × mode shape matrix (real).
    pub shapes: Vec<Vec<f64>>,
    /// Sample interval [s].
    pub dt: f64,
    pub a_d: Mat<f64>,
    pub b_d: Mat<f64>,
    /// Outputs are velocities instead of displacements.
    pub velocity: bool,
}

/// The 5-mode system of the targets: f = 0.55 … 5.9 Hz, ζ = 1.2 … 3 %,
/// seen by 3 sensors at 0.3, 0.65, 1.0 of a cantilever
/// (`φ_j(x) = sin((2j+1)πx/2)`), sampled at 50 Hz.
pub fn five_modes() -> ModalSystem {
    let modes = vec![
        (0.55, 0.012),
        (1.3, 0.02),
        (2.4, 0.015),
        (3.8, 0.025),
        (5.9, 0.03),
    ];
    let shapes = [0.3, 0.65, 1.0]
        .iter()
        .map(|x| {
            (0..5)
                .map(|j| ((2 * j + 1) as f64 * PI * x / 2.0).sin())
                .collect()
        })
        .collect();
    ModalSystem::new(modes, shapes, 0.02)
}

impl ModalSystem {
    pub fn new(modes: Vec<(f64, f64)>, shapes: Vec<Vec<f64>>, dt: f64) -> Self {
        let m = modes.len();
        let n = 2 * m;
        // Augmented [[A_c, B], [0, 0]] (n + m), B = unit modal force on η̈_j.
        let mut aug = Mat::<f64>::zeros(n + m, n + m);
        for (j, &(f, z)) in modes.iter().enumerate() {
            let w = TAU * f;
            aug[(2 * j, 2 * j + 1)] = 1.0;
            aug[(2 * j + 1, 2 * j)] = -w * w;
            aug[(2 * j + 1, 2 * j + 1)] = -2.0 * z * w;
            aug[(2 * j + 1, n + j)] = 1.0;
        }
        let e = matrix_exp((&aug * faer::Scale(dt)).as_ref());
        let a_d = e.as_ref().submatrix(0, 0, n, n).to_owned();
        let b_d = e.as_ref().submatrix(0, n, n, m).to_owned();
        ModalSystem {
            modes,
            shapes,
            dt,
            a_d,
            b_d,
            velocity: false,
        }
    }

    pub fn n_sensors(&self) -> usize {
        self.shapes.len()
    }

    pub fn channel_names(&self) -> Vec<String> {
        (1..=self.n_sensors()).map(|i| format!("y{i}")).collect()
    }

    fn output(&self, x: &[f64], y: &mut [f64]) {
        let off = usize::from(self.velocity);
        for (s, row) in self.shapes.iter().enumerate() {
            y[s] = row
                .iter()
                .enumerate()
                .map(|(j, p)| p * x[2 * j + off])
                .sum();
        }
    }

    fn step(&self, x: &mut Vec<f64>, u: &[f64]) {
        let n = x.len();
        let next: Vec<f64> = (0..n)
            .map(|i| {
                (0..n).map(|k| self.a_d[(i, k)] * x[k]).sum::<f64>()
                    + (0..u.len()).map(|k| self.b_d[(i, k)] * u[k]).sum::<f64>()
            })
            .collect();
        *x = next;
    }

    /// `n` samples of the outputs; `forces[j]` scales mode j's white force
    /// (0: free decay from `x0`); Gaussian noise of `noise` × each channel's
    /// RMS added afterwards.
    fn simulate(&self, x0: &[f64], forces: &[f64], n: usize, noise: f64, seed: u64) -> Record {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let p = self.n_sensors();
        let mut x = x0.to_vec();
        let mut values = vec![0.0; n * p];
        let mut u = vec![0.0; forces.len()];
        for k in 0..n {
            self.output(&x, &mut values[k * p..(k + 1) * p]);
            for (uj, f) in u.iter_mut().zip(forces) {
                *uj = f * gaussian(&mut rng);
            }
            self.step(&mut x, &u);
        }
        add_noise(&mut values, p, noise, &mut rng);
        let channels = self
            .channel_names()
            .into_iter()
            .map(|c| Channel::new(c, if self.velocity { "m/s" } else { "m" }))
            .collect();
        Record::from_sample_major(channels, self.dt, 0.0, values).unwrap()
    }

    /// A free decay from modal displacements `eta0` (velocities zero).
    pub fn free_decay(&self, eta0: &[f64], n: usize, noise: f64, seed: u64) -> Record {
        let mut x0 = vec![0.0; 2 * self.modes.len()];
        for (j, e) in eta0.iter().enumerate() {
            x0[2 * j] = *e;
        }
        self.simulate(&x0, &[], n, noise, seed)
    }

    /// White-noise response (modal forces ∝ ω_j, so that the higher modes
    /// are seen though smaller), after a burn-in of 20 time constants of the
    /// slowest-decaying mode, with measurement noise.
    pub fn ambient(&self, n: usize, noise: f64, seed: u64) -> Record {
        let forces: Vec<f64> = self.modes.iter().map(|&(f, _)| TAU * f).collect();
        let tau = self
            .modes
            .iter()
            .map(|&(f, z)| 1.0 / (z * TAU * f))
            .fold(0.0, f64::max);
        let burn = (20.0 * tau / self.dt).ceil() as usize;
        let full = self.simulate(
            &vec![0.0; 2 * self.modes.len()],
            &forces,
            burn + n,
            0.0,
            seed,
        );
        let mut values = full.as_slice()[burn * self.n_sensors()..].to_vec();
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
        add_noise(&mut values, self.n_sensors(), noise, &mut rng);
        Record::from_sample_major(full.channels().to_vec(), self.dt, 0.0, values).unwrap()
    }
}

pub fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(1e-300);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

/// Add Gaussian noise of `level` × the channel's RMS to every channel.
fn add_noise(values: &mut [f64], p: usize, level: f64, rng: &mut ChaCha8Rng) {
    if level == 0.0 {
        return;
    }
    let n = values.len() / p;
    let rms: Vec<f64> = (0..p)
        .map(|c| ((0..n).map(|k| values[k * p + c].powi(2)).sum::<f64>() / n as f64).sqrt())
        .collect();
    for k in 0..n {
        for c in 0..p {
            values[k * p + c] += level * rms[c] * gaussian(rng);
        }
    }
}

pub fn experiments(records: Vec<Record>) -> Experiments {
    Experiments::new(records).unwrap()
}

/// Each exact mode's best identified match (nearest frequency within 5 %):
/// (exact index, identified index, relative f error, relative ζ error, MAC),
/// and the identified modes matched to no exact one (spurious).
pub struct Comparison {
    pub matched: Vec<(usize, usize, f64, f64, f64)>,
    pub missing: Vec<usize>,
    pub spurious: Vec<usize>,
}

pub fn compare(result: &OmaResult, sys: &ModalSystem) -> Comparison {
    let mut matched = Vec::new();
    let mut missing = Vec::new();
    let mut used = vec![false; result.modes.len()];
    for (e, &(f, z)) in sys.modes.iter().enumerate() {
        let best = result
            .modes
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .map(|(i, m)| (i, (m.frequency_hz - f).abs() / f))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match best {
            Some((i, df)) if df < 0.05 => {
                used[i] = true;
                let m = &result.modes[i];
                let exact: Vec<rotorsid_ident::C64> = sys
                    .shapes
                    .iter()
                    .map(|row| rotorsid_ident::C64::new(row[e], 0.0))
                    .collect();
                let mac = rotorsid_ident::mac(&m.shape_complex(), &exact);
                matched.push((e, i, df, (m.damping_ratio - z).abs() / z, mac));
            }
            _ => missing.push(e),
        }
    }
    let spurious = (0..result.modes.len()).filter(|&i| !used[i]).collect();
    Comparison {
        matched,
        missing,
        spurious,
    }
}

/// A readable table of identified against exact (printed on failure).
pub fn describe(result: &OmaResult, sys: &ModalSystem) -> String {
    let mut s = format!("exact: {:?}\nidentified:\n", sys.modes);
    for m in &result.modes {
        s += &format!(
            "  f {:.6} Hz  ζ {:.5}  order {}  σf {:?} σζ {:?}  {:?} {:?}\n",
            m.frequency_hz,
            m.damping_ratio,
            m.order,
            m.std_frequency_hz,
            m.std_damping_ratio,
            m.quality.verdict,
            m.quality.reasons
        );
    }
    s
}
