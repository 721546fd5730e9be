//! The rotor's free decay: RK4 on [`RotorSystem`] from the steady state plus
//! a perturbation, every rotating-frame state (minus its steady value)
//! recorded from the integrator's observer into a capture `Recorder`, and
//! the record's multi-blade groups for `rotorsid_mbc::mbc_record`.
//!
//! The record's channels are [`RotorModel::state_names`] (`b1 flap 1`, ...,
//! `b3 torsion 3_dot`, `inflow 1`) in the state order, rad and rad/s; the
//! hub turns at constant speed, so its azimuth is
//! [`record_azimuth`]'s `ψ(t) = ψ₀ + Ω t` (no azimuth channel is needed).
//! The blade's own experiment knobs (`rotorsid_aeroelastic::experiment::DecayParams`:
//! duration, RK4 step, sample rate) are used as they are; its perturbation
//! fields are used only by [`perturb_blade`].

use rotorsid_aeroelastic::experiment::{DecayParams, Perturbation, perturbed_state};
use rotorsid_aeroelastic::linear::isolated;
use rotorsid_aeroelastic::study::identify_decay;
use rotorsid_capture::{Channel, Record, Recorder};
use rotorsid_ident::{IdentParams, TimeInvariantModel};
use rotorsid_integrate::{Rk4Work, rk4_integrate};
use rotorsid_mbc::{BladeChannels, RecordAzimuth, mbc_record};

use crate::Error;
use crate::model::{RotorModel, RotorSteady, RotorSystem};

/// A recorded rotor free decay.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorDecay {
    /// The record: every rotating-frame state minus its steady value
    /// ([`RotorModel::state_names`], rad and rad/s), t0 = 0, with the blade,
    /// operating point, wake and RK4 step in its metadata.
    pub record: Record,
    /// The initial state (rotor layout).
    pub x_initial: Vec<f64>,
    /// RK4 steps taken.
    pub steps: usize,
}

/// The rotor's steady state with blade `blade` (0-based) perturbed as the
/// single blade's free decay perturbs it (`perturbed_state`:
/// `perturbation` times `amplitude_scale` of each hinge's steady
/// deflection), every other blade at rest in the steady state. One blade
/// alone excites the collective and every cyclic coordinate equally.
///
/// Panics if `blade >= B` (a programming error, not input).
pub fn perturb_blade(
    model: &RotorModel,
    steady: &RotorSteady,
    blade: usize,
    perturbation: &Perturbation,
    amplitude_scale: f64,
) -> Vec<f64> {
    assert!(
        blade < model.n_blades(),
        "perturb_blade: blade {blade} of {}",
        model.n_blades()
    );
    let n = model.n_blade_dof();
    let one = perturbed_state(
        &model.blades[blade],
        &steady.blade,
        perturbation,
        amplitude_scale,
    );
    let mut x = steady.x.clone();
    x[blade * n..(blade + 1) * n].copy_from_slice(&one[..n]);
    x
}

/// The rotor's azimuth in a decay record: blade 1 at `model.azimuth` at
/// t = 0, constant speed Ω.
pub fn record_azimuth(model: &RotorModel) -> RecordAzimuth {
    RecordAzimuth::Constant {
        azimuth0: model.azimuth,
        speed: model.rotor_speed(),
    }
}

/// The multi-blade groups of a decay record: for every blade DOF `<dof>`
/// (e.g. `flap 1`) its angle group `<dof>` over `b1 <dof>` .. `bB <dof>`
/// and its rate group `<dof>_dot`; `mbc_record` turns them into
/// `<dof>_coll`, `<dof>_cos`, `<dof>_sin` (B = 3) and the rates'
/// `<dof>_dot_coll`, ..., the exact time derivatives of the former.
pub fn mbc_groups(model: &RotorModel) -> Vec<BladeChannels> {
    let (nb, n) = (model.n_blades(), model.n_blade_dof());
    let names = model.state_names();
    let layout = &model.blades[0].layout;
    let group = |j: usize, off: usize| -> Vec<&str> {
        (0..nb).map(|k| names[off + k * n + j].as_str()).collect()
    };
    let angles = (0..n).map(|j| BladeChannels::new(layout.dof_name(j), &group(j, 0)));
    let rates = (0..n).map(|j| {
        let dof = layout.dof_name(j);
        BladeChannels::rate_of(format!("{dof}_dot"), &group(j, nb * n), &dof)
    });
    angles.chain(rates).collect()
}

/// The state of a time-invariant model over the multi-blade record of
/// [`mbc_groups`]: every angle group's multi-blade channels, then every
/// rate group's, then the inflow states (fixed-frame channels kept as
/// they are).
pub fn mbc_record_states(model: &RotorModel) -> Vec<String> {
    let names = model.state_names();
    let inflow = names[2 * model.n_dof()..].iter().cloned();
    mbc_groups(model)
        .iter()
        .flat_map(|g| g.mbc_names())
        .chain(inflow)
        .collect()
}

/// A free decay of the rotor from `x_initial` (the rotor's state layout,
/// e.g. [`perturb_blade`]), with `params`' duration, RK4 step and sample
/// rate; every state minus `steady`'s is recorded at every sample.
///
/// Errors: inconsistent knobs (`Error::Aeroelastic(InvalidDecay)`), a
/// blow-up ([`Error::Simulation`]), a non-finite sample ([`Error::Capture`]).
/// Panics if `x_initial` is not of the rotor's state length.
pub fn rotor_free_decay(
    model: &RotorModel,
    steady: &RotorSteady,
    x_initial: Vec<f64>,
    params: &DecayParams,
) -> Result<RotorDecay, Error> {
    assert_eq!(
        x_initial.len(),
        model.state_dim(),
        "rotor_free_decay: initial state of the wrong length"
    );
    let rk4 = params.rk4_params()?;
    let every = rk4.observe_every;
    let (nq, nx) = (model.n_dof(), model.state_dim());
    let channels = model
        .state_names()
        .into_iter()
        .enumerate()
        .map(|(i, name)| {
            let unit = if i < nq {
                "rad"
            } else if i < 2 * nq {
                "rad/s"
            } else {
                "-"
            };
            Channel::new(name, unit)
        })
        .collect();
    let n_samples = rk4.n_steps / every + 1;
    let recorder = Recorder::new(channels, params.dt * every as f64, 0.0, n_samples)?;
    // on a thread of its own: after a faer eigen-solve on the calling
    // thread (e.g. `rotor_modes`) the RK4 loop runs several times slower
    // (`rotorsid_aeroelastic::linear::isolated`)
    let (summary, recorder) = isolated(|| {
        let mut recorder = recorder;
        let mut sys = RotorSystem::new(model, steady);
        let mut work = Rk4Work::new(nx);
        let mut x = x_initial.clone();
        let summary = rk4_integrate(&mut sys, &mut work, &rk4, 0.0, &mut x, |_, _, t, x| {
            recorder.push_with(t, |row| {
                for ((v, xi), s) in row.iter_mut().zip(x).zip(&steady.x) {
                    *v = xi - s;
                }
            });
        });
        (summary, recorder)
    });
    let summary = summary?;
    let mut record = recorder.finish()?;
    let b = &model.blades[0];
    let md = &mut record.metadata;
    md.insert("source".into(), "rotorsid-rotor free decay".into());
    md.insert("blade".into(), b.blade.clone().into());
    md.insert("n_blades".into(), model.n_blades().into());
    md.insert("wind_speed_m_s".into(), b.op.wind_speed.into());
    md.insert(
        "rotor_speed_rpm".into(),
        (b.op.rotor_speed * 30.0 / std::f64::consts::PI).into(),
    );
    md.insert("pitch_deg".into(), b.op.pitch.to_degrees().into());
    md.insert("azimuth0_rad".into(), model.azimuth.into());
    md.insert("wake".into(), b.coupling.wake.name().into());
    md.insert("dt_s".into(), params.dt.into());
    md.insert("steady_state_subtracted".into(), true.into());
    Ok(RotorDecay {
        record,
        x_initial,
        steps: summary.n_steps,
    })
}

/// Identify a decay record of `model` (a [`RotorDecay::record`]) in the
/// fixed frame: the record in multi-blade coordinates ([`mbc_groups`],
/// [`record_azimuth`]), then the least squares on [`mbc_record_states`]
/// (`rotorsid_aeroelastic::study::identify_decay`: standard knobs failing
/// above `max_condition`, the multi-blade angles as displacements).
///
/// Errors: a record without the rotor's channels ([`Error::Mbc`]), and the
/// identification's ([`Error::Aeroelastic`], e.g. a near-singular data
/// matrix with the channels involved).
pub fn identify_rotor_decay(
    model: &RotorModel,
    record: &Record,
    max_condition: f64,
) -> Result<TimeInvariantModel, Error> {
    let mbc = mbc_record(record, &mbc_groups(model), &record_azimuth(model))?;
    let states = mbc_record_states(model);
    let mut ip = IdentParams::standard(max_condition);
    ip.displacements = Some(states[..model.n_dof()].to_vec());
    let wind = model.blades[0].op.wind_speed;
    Ok(identify_decay(mbc, &states, &ip, wind)?.0)
}
