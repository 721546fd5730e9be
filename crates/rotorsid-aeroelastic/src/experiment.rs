//! Free-decay experiments as in the reference study (section 4.2): from the
//! steady state, every hinge is perturbed by a fraction of its own steady
//! deflection (flap ±10–20 %, torsion ±60 %, lag ±80–100 %, signs alternating
//! along the span so that higher modes are excited too), times an amplitude
//! scale; the blade is released at rest (q̇ = 0, inflow state at its steady
//! value) and integrated with RK4; every sample records q, q̇, a, a′ (at the
//! section nearest 75 % R), rotor thrust and power, and on request
//! ([`DecayParams::hinge_points`]) the x, y, z of every hinge point (and the
//! tip) in the hub frame, each minus its steady value, straight into a
//! capture [`Recorder`] from the integrator's observer.
//!
//! The channel names have one definition here ([`hinge_angle_channel`],
//! [`hinge_rate_channel`], [`INDUCTION_CHANNEL`], [`decay_channels`],
//! [`identified_states`]), and the record starts with the states the study
//! identifies, in its order (`q`, then `a` with a dynamic wake, then `q̇`), so
//! that identification reads them as a view of the record, without a copy.

use rotorsid_aero::Wake;
use rotorsid_capture::{Channel, Record, Recorder};
use rotorsid_integrate::{Rk4Params, Rk4Work, System, rk4_integrate_evaluated};

use crate::Error;
use crate::steady::SteadyState;
use crate::system::{AeroelasticModel, AeroelasticSystem};

/// Perturbation fractions of the steady deflection, cycled along each group.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Perturbation {
    /// Fractions for the flap hinges, root to tip, cycled [-].
    pub flap: Vec<f64>,
    /// Fractions for the lag hinges [-].
    pub lag: Vec<f64>,
    /// Fractions for the torsion hinges [-].
    pub torsion: Vec<f64>,
}

impl Perturbation {
    /// The reference study's ranges with alternating signs: flap
    /// +20, −10, +15, −20, +10, −15 %; lag +100, −80, +90, −100, +80, −90 %;
    /// torsion +60, −60, +60 %.
    pub fn reference() -> Self {
        Self {
            flap: vec![0.20, -0.10, 0.15, -0.20, 0.10, -0.15],
            lag: vec![1.0, -0.8, 0.9, -1.0, 0.8, -0.9],
            torsion: vec![0.6, -0.6, 0.6],
        }
    }
}

/// Knobs of a free-decay experiment.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DecayParams {
    /// Simulated time [s] (the reference study: 40).
    pub duration: f64,
    /// RK4 step [s] (the reference study: 0.5e-3).
    pub dt: f64,
    /// Sampling rate [Hz]; must divide 1/dt into a whole number of steps.
    pub sample_rate: f64,
    /// Scale on the perturbation (the reference study: 1, 4, 16).
    pub amplitude_scale: f64,
    /// Perturbation fractions.
    pub perturbation: Perturbation,
    /// Whether the record also carries the hub-frame x, y, z [m] of every
    /// hinge point and the tip (`<hinge point>_x|_y|_z`, three channels per
    /// point after the 34 of q, q̇, a, a′, thrust and power on the NM80
    /// blade: a deterministic function of `q`, for output-only
    /// identification from positions).
    pub hinge_points: bool,
}

impl DecayParams {
    /// 40 s, 0.5 ms, 2 kHz, the reference perturbation times
    /// `amplitude_scale`, no hinge-point positions in the record.
    pub fn reference(amplitude_scale: f64) -> Self {
        Self {
            duration: 40.0,
            dt: 0.5e-3,
            sample_rate: 2000.0,
            amplitude_scale,
            perturbation: Perturbation::reference(),
            hinge_points: false,
        }
    }

    /// The RK4 knobs of the experiment: step `dt`, the whole number of steps
    /// per sample (checked), as many steps as fit in `duration` rounded
    /// down to a whole sample, blow-up bound 1e12.
    pub fn rk4_params(&self) -> Result<Rk4Params, Error> {
        let steps_per_sample = 1.0 / (self.sample_rate * self.dt);
        let every = steps_per_sample.round() as usize;
        if !(self.dt > 0.0
            && self.duration > 0.0
            && every >= 1
            && (steps_per_sample - every as f64).abs() < 1e-9
            && self.amplitude_scale.is_finite())
        {
            return Err(Error::InvalidDecay {
                dt: self.dt,
                duration: self.duration,
                sample_rate: self.sample_rate,
            });
        }
        let n_steps = (self.duration / self.dt).round() as usize;
        Ok(Rk4Params {
            dt: self.dt,
            n_steps: n_steps - n_steps % every,
            observe_every: every,
            bound: Some(1e12),
        })
    }
}

/// A recorded free decay.
#[derive(Debug, Clone, PartialEq)]
pub struct DecayRun {
    /// The record ([`decay_channels`], steady state subtracted, t0 = 0), with
    /// the blade, operating point, wake, amplitude scale and the subtracted
    /// steady values in its metadata.
    pub record: Record,
    /// The steady value of each channel (subtracted).
    pub steady_values: Vec<f64>,
    /// The initial state.
    pub x_initial: Vec<f64>,
    /// RK4 steps taken.
    pub steps: usize,
}

/// The channel of hinge angle `i` (0-based DOF index): `q1`, `q2`, ... [rad].
pub fn hinge_angle_channel(i: usize) -> String {
    format!("q{}", i + 1)
}

/// The channel of hinge rate `i` (0-based DOF index): `qd1`, `qd2`, ... [rad/s].
pub fn hinge_rate_channel(i: usize) -> String {
    format!("qd{}", i + 1)
}

/// The channel of the axial induction at the section nearest 75 % R [-].
pub const INDUCTION_CHANNEL: &str = "a";

/// Whether the decay record of `model` carries `a` among its leading
/// states (`[q, a, q̇]`): with a dynamic wake, where `a` is a state.
fn induction_leads(model: &AeroelasticModel) -> bool {
    matches!(model.coupling.wake, Wake::DynamicInflow(_))
}

/// The states the study identifies for `model`: `q1..qn`, `a` (if
/// `inflow_state`), `qd1..qdn`. With `inflow_state` equal to whether the
/// wake is dynamic (the study's reference) they are the record's first
/// channels, in this order.
pub fn identified_states(model: &AeroelasticModel, inflow_state: bool) -> Vec<String> {
    let n = model.n_dof();
    let mut s: Vec<String> = (0..n).map(hinge_angle_channel).collect();
    if inflow_state {
        s.push(INDUCTION_CHANNEL.into());
    }
    s.extend((0..n).map(hinge_rate_channel));
    s
}

/// Channel list of a model's decay record: `q1..qn [rad]`, then with a
/// dynamic wake `a [-]` and `qd1..qdn [rad/s]`, otherwise `qd1..qdn` and
/// `a`; then `a_prime [-]`, `thrust [N]`, `power [W]` and, with
/// `hinge_points`, `<hinge point>_x|_y|_z [m]`.
pub fn decay_channels(model: &AeroelasticModel, hinge_points: bool) -> Vec<Channel> {
    let n = model.n_dof();
    let mut ch: Vec<Channel> = (0..n)
        .map(|i| Channel::new(hinge_angle_channel(i), "rad"))
        .collect();
    let a = Channel::new(INDUCTION_CHANNEL, "-");
    if induction_leads(model) {
        ch.push(a.clone());
    }
    ch.extend((0..n).map(|i| Channel::new(hinge_rate_channel(i), "rad/s")));
    if !induction_leads(model) {
        ch.push(a);
    }
    ch.push(Channel::new("a_prime", "-"));
    ch.push(Channel::new("thrust", "N"));
    ch.push(Channel::new("power", "W"));
    let names = if hinge_points {
        &model.layout.hinge_points[..]
    } else {
        &[]
    };
    for name in names {
        for c in ["x", "y", "z"] {
            ch.push(Channel::new(format!("{name}_{c}"), "m"));
        }
    }
    ch
}

/// Evaluate the system at (t, x) and write one sample of the channels
/// (the hinge-point positions when `out` has room for them).
fn sample(
    sys: &mut AeroelasticSystem<'_>,
    t: f64,
    x: &[f64],
    dxdt: &mut [f64],
    i75: usize,
    out: &mut [f64],
) {
    sys.derivative(t, x, dxdt);
    sample_evaluated(sys, x, i75, out);
}

/// Write one sample of the channels at the state `x` the system was last
/// evaluated at (its scratch holds the loads and kinematics of `x`); the
/// hinge-point positions only when `out` has room for them
/// ([`decay_channels`] with `hinge_points`).
fn sample_evaluated(sys: &AeroelasticSystem<'_>, x: &[f64], i75: usize, out: &mut [f64]) {
    let m = sys.model();
    let n = m.n_dof();
    out[..n].copy_from_slice(&x[..n]);
    let (qd, ia) = if induction_leads(m) {
        (n + 1, n)
    } else {
        (n, 2 * n)
    };
    out[qd..qd + n].copy_from_slice(&x[n..2 * n]);
    let a = match m.coupling.wake {
        Wake::DynamicInflow(_) => {
            let ne = m.n_induction();
            if ne == 1 { x[2 * n] } else { x[2 * n + i75] }
        }
        _ => {
            let ind = sys.induction();
            if ind.len() == 1 { ind[0] } else { ind[i75] }
        }
    };
    let b = m.aero.n_blades() as f64;
    out[ia] = a;
    out[2 * n + 1] = sys.aero.sections[i75].a_prime_qs;
    out[2 * n + 2] = b * sys.totals.thrust;
    out[2 * n + 3] = b * sys.totals.power;
    let mut c = 2 * n + 4;
    if out.len() == c {
        return;
    }
    for &k in &m.hinge_points {
        let p = sys.mb.point_position_hub(k);
        out[c..c + 3].copy_from_slice(&[p.x, p.y, p.z]);
        c += 3;
    }
}

/// The perturbed initial state of a decay from `steady`.
pub fn perturbed_state(
    model: &AeroelasticModel,
    steady: &SteadyState,
    perturbation: &Perturbation,
    amplitude_scale: f64,
) -> Vec<f64> {
    let n = model.n_dof();
    let mut q = steady.q.clone();
    let l = &model.layout;
    for (idx, fr) in [
        (&l.flap, &perturbation.flap),
        (&l.lag, &perturbation.lag),
        (&l.torsion, &perturbation.torsion),
    ] {
        if fr.is_empty() {
            continue;
        }
        for (j, &i) in idx.iter().enumerate() {
            q[i] += amplitude_scale * fr[j % fr.len()] * steady.q[i];
        }
    }
    let mut x = steady.x.clone();
    x[..n].copy_from_slice(&q);
    x[n..2 * n].iter_mut().for_each(|v| *v = 0.0);
    x
}

/// Run a free-decay experiment from `steady` (the model's wake decides the
/// state: frozen and quasi-steady [q, q̇], dynamic inflow [q, q̇, w]).
pub fn free_decay(
    model: &AeroelasticModel,
    steady: &SteadyState,
    params: &DecayParams,
) -> Result<DecayRun, Error> {
    free_decay_with_progress(model, steady, params, |_, _| {})
}

/// [`free_decay`] calling `progress(sample, n_samples)` after every sample
/// (for a progress bar; keep it cheap).
pub fn free_decay_with_progress(
    model: &AeroelasticModel,
    steady: &SteadyState,
    params: &DecayParams,
    progress: impl FnMut(usize, usize),
) -> Result<DecayRun, Error> {
    let x = perturbed_state(model, steady, &params.perturbation, params.amplitude_scale);
    free_decay_from(model, steady, x, params, progress)
}

/// A free decay from the initial state `x_initial` (the model's state
/// layout; `params.perturbation` and `amplitude_scale` are not used), with
/// `progress` as in [`free_decay_with_progress`].
pub fn free_decay_from(
    model: &AeroelasticModel,
    steady: &SteadyState,
    x_initial: Vec<f64>,
    params: &DecayParams,
    mut progress: impl FnMut(usize, usize),
) -> Result<DecayRun, Error> {
    assert_eq!(
        x_initial.len(),
        model.state_dim(),
        "free_decay_from: initial state of the wrong length"
    );
    let rk4 = params.rk4_params()?;
    let every = rk4.observe_every;
    let channels = decay_channels(model, params.hinge_points);
    let nc = channels.len();
    let i75 = model.section_near(0.75);
    let mut sys = AeroelasticSystem::from_steady(model, steady);
    let mut dxdt = vec![0.0; model.state_dim()];
    let mut steady_values = vec![0.0; nc];
    sample(&mut sys, 0.0, &steady.x, &mut dxdt, i75, &mut steady_values);
    let mut x = x_initial.clone();
    let n_samples = rk4.n_steps / every + 1;
    let sample_interval = params.dt * every as f64;
    let mut recorder = Recorder::new(channels, sample_interval, 0.0, n_samples)?;
    let mut work = Rk4Work::new(model.state_dim());
    // The observer runs right after the first RK4 stage f(t_k, x_k) of the
    // next step: the system's scratch then holds the kinematics and loads
    // of the sampled state, so sampling costs no extra evaluation.
    let summary =
        rk4_integrate_evaluated(&mut sys, &mut work, &rk4, 0.0, &mut x, |sys, k, t, x, _| {
            recorder.push_with(t, |row| {
                sample_evaluated(sys, x, i75, row);
                for (v, s) in row.iter_mut().zip(&steady_values) {
                    *v -= s;
                }
            });
            progress(k + 1, n_samples);
        })?;
    let mut record = recorder.finish()?;
    describe(&mut record, model, params, &steady_values);
    Ok(DecayRun {
        record,
        steady_values,
        x_initial,
        steps: summary.n_steps,
    })
}

/// The record's metadata: the blade, operating point, wake, amplitude scale
/// and the subtracted steady values.
fn describe(record: &mut Record, model: &AeroelasticModel, params: &DecayParams, steady: &[f64]) {
    let md = &mut record.metadata;
    md.insert("source".into(), "rotorsid-aeroelastic free decay".into());
    md.insert("blade".into(), model.blade.clone().into());
    md.insert("wind_speed_m_s".into(), model.op.wind_speed.into());
    md.insert(
        "rotor_speed_rpm".into(),
        (model.op.rotor_speed * 30.0 / std::f64::consts::PI).into(),
    );
    md.insert("pitch_deg".into(), model.op.pitch.to_degrees().into());
    md.insert("wake".into(), model.coupling.wake.name().into());
    md.insert("induction".into(), model.coupling.induction.name().into());
    md.insert("amplitude_scale".into(), params.amplitude_scale.into());
    md.insert("dt_s".into(), params.dt.into());
    md.insert("steady_state_subtracted".into(), true.into());
    md.insert(
        "steady_values".into(),
        serde_json::Value::from(steady.to_vec()),
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::steady::{SteadyParams, steady_state};
    use rotorsid_aero::OperatingPoint;
    use rotorsid_integrate::rk4_step;

    /// The record of [`free_decay`] (sampled after the next step's first
    /// stage) equals, bit for bit, a record taken the slow way: plain RK4
    /// steps and a fresh evaluation of the system at every sampled state.
    #[test]
    fn samples_equal_a_fresh_evaluation_at_the_sampled_state() {
        let b = crate::catalogue::nm80().unwrap();
        let s = b.schedule.at(&b.aero, 10.0).unwrap();
        let op = OperatingPoint::axial(10.0, s.point.rotor_speed, s.point.pitch);
        let dynamic =
            Wake::DynamicInflow(rotorsid_aero::dynamic_inflow::DynamicInflowModel::PittPeters);
        for wake in [Wake::Frozen, dynamic] {
            let m = AeroelasticModel::reference(&b, op, wake).unwrap();
            let st = steady_state(&m, &SteadyParams::TIGHT).unwrap();
            let mut p = DecayParams::reference(1.0);
            p.duration = 0.02;
            p.sample_rate = 500.0; // every 4th step
            p.hinge_points = true;
            let run = free_decay(&m, &st, &p).unwrap();
            assert_eq!(run.record.n_samples(), 11);
            // without the hinge points: the same leading channels, to the bit
            let short = free_decay(
                &m,
                &st,
                &DecayParams {
                    hinge_points: false,
                    ..p.clone()
                },
            )
            .unwrap()
            .record;
            let (ns, nl) = (short.n_channels(), run.record.n_channels());
            assert_eq!(nl - ns, 3 * m.hinge_points.len());
            assert_eq!(short.channels(), &run.record.channels()[..ns]);
            for k in 0..11 {
                let (a, b) = (
                    &short.as_slice()[k * ns..][..ns],
                    &run.record.as_slice()[k * nl..][..ns],
                );
                assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()));
            }
            // the user's spelling (`--wake dynamic`), not a Rust debug name
            assert_eq!(run.record.metadata["wake"], wake.name());
            assert_eq!(
                run.record.metadata["induction"],
                m.coupling.induction.name()
            );
            let nc = run.record.n_channels();
            let i75 = m.section_near(0.75);
            let mut sys = AeroelasticSystem::new(&m, &st.induction, &st.a_prime);
            let mut d = vec![0.0; m.state_dim()];
            let mut steady = vec![0.0; nc];
            sample(&mut sys, 0.0, &st.x, &mut d, i75, &mut steady);
            assert_eq!(steady, run.steady_values);
            let mut x = run.x_initial.clone();
            let mut work = Rk4Work::new(x.len());
            let mut row = vec![0.0; nc];
            for k in 0..run.record.n_samples() {
                let t = k as f64 * 4.0 * p.dt;
                sample(&mut sys, t, &x, &mut d, i75, &mut row);
                for c in 0..nc {
                    let want = row[c] - steady[c];
                    let got = run.record.as_slice()[k * nc + c];
                    assert_eq!(
                        got.to_bits(),
                        want.to_bits(),
                        "{wake:?} sample {k} {}",
                        run.record.channels()[c].name
                    );
                }
                for j in 0..4 {
                    rk4_step(&mut sys, &mut work, (4 * k + j) as f64 * p.dt, p.dt, &mut x);
                }
            }
        }
    }
}
