//! The reference study's pipeline at one operating point and over a sweep of
//! wind speeds: steady state → free decay → identification → exact
//! linearization → pairing of identified to exact modes; then mode tracking
//! across wind speeds so that "mode 2" is one physical mode everywhere.
//!
//! Each operating point is computed on one thread from its inputs alone, so
//! [`run_study`] gives the same bits for any thread count (the rayon pool
//! only decides which thread runs which wind speed; results are collected in
//! wind order).
//!
//! Pairing and tracking compare mode shapes over the hinge angles `q` only
//! (the identified shapes also carry `q̇` and possibly `a`; the exact ones are
//! over `q`), with the cost `(1 − MAC) + w |Δf|/f` and the optimal
//! (Hungarian) assignment of `rotorsid_ident::pair_modes`.

use std::time::Instant;

use rotorsid_aero::OperatingPoint;
use rotorsid_aero::{InductionLayout, Wake};
use rotorsid_capture::{Experiments, Record};
use rotorsid_ident::{
    IdentParams, Mode, ModePair, ModeQuality, PairParams, QualityParams, TimeInvariantModel,
    TrackParams, assess_modes, identify, pair_modes, track_modes,
};
use rotorsid_integrate::System;

use crate::Error;
use crate::excitation::{Excitation, plan_records, run_records};
use crate::experiment::{DecayParams, hinge_angle_channel, identified_states};
use crate::linear::{ExactMode, Linearization, isolated, linearize};
use crate::steady::{SteadyParams, SteadyState, steady_state};
use crate::system::{AeroelasticModel, AeroelasticSystem, CouplingParams, StructureParams};
use rotorsid_blade::Blade;

/// Knobs of one operating point's pipeline.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyOptions {
    /// Wake model.
    pub wake: Wake,
    /// InductionLayout layout.
    pub induction: InductionLayout,
    /// Section aerodynamics ([`CouplingParams::unsteady`]: `None`
    /// quasi-steady, the reference study's).
    pub unsteady: Option<rotorsid_aero::unsteady::Params>,
    /// What drives the induction ([`CouplingParams::feedback`]).
    pub feedback: rotorsid_aero::InductionFeedback,
    /// The free-decay experiment (duration, step, sampling, amplitude scale).
    pub decay: DecayParams,
    /// Which free decays are recorded and fitted together.
    pub excitation: Excitation,
    /// Knobs of the quality verdict on every identified mode.
    pub quality: QualityParams,
    /// Include the induction `a` as an identified state (meaningful with a
    /// dynamic wake; the reference study's section 4.2.2).
    pub inflow_state: bool,
    /// Largest condition number the least-squares solve accepts.
    pub max_condition: f64,
    /// Pairing cost (identified ↔ exact, and wind speed ↔ wind speed).
    pub pair: PairParams,
    /// A tracking pair below this MAC opens a new track.
    pub min_track_mac: f64,
    /// Structural model.
    pub structure: StructureParams,
    /// Steady-state Newton knobs.
    pub steady: SteadyParams,
}

impl StudyOptions {
    /// The reference study's experiment: 40 s free decay at 2 kHz with RK4 at
    /// 0.5 ms, amplitude scale 1, uniform induction, `a` identified when the
    /// wake is dynamic, frequency weight 1, tracking MAC ≥ 0.5, 3 elements;
    /// the reference's single record ([`Excitation::Reference`]) and the
    /// standard verdict ([`QualityParams::standard`]).
    pub fn reference(wake: Wake) -> Self {
        Self {
            wake,
            induction: InductionLayout::Uniform,
            unsteady: None,
            feedback: rotorsid_aero::InductionFeedback::Collective,
            decay: DecayParams::reference(1.0),
            excitation: Excitation::Reference,
            quality: QualityParams::standard(),
            inflow_state: matches!(wake, Wake::DynamicInflow(_)),
            max_condition: 1e12,
            pair: PairParams {
                frequency_weight: 1.0,
            },
            min_track_mac: 0.5,
            structure: StructureParams::REFERENCE,
            steady: SteadyParams::TIGHT,
        }
    }
}

impl StudyOptions {
    /// [`StudyOptions::reference`] with the default excitation design, one
    /// record along each of the first five exact modes
    /// ([`Excitation::standard`], docs/theory.md "Excitation design"):
    /// what `rotorsid analyze` runs.
    pub fn standard(wake: Wake) -> Self {
        Self {
            excitation: Excitation::standard(),
            ..Self::reference(wake)
        }
    }
}

/// Wall-clock time of the pipeline's parts [s] (not deterministic; never
/// part of a summary).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timing {
    /// Steady state [s].
    pub steady_s: f64,
    /// Free-decay simulation [s].
    pub simulation_s: f64,
    /// Identification [s].
    pub identification_s: f64,
    /// Exact linearization [s].
    pub linearization_s: f64,
}

/// One identified mode with its exact partner.
#[derive(Debug, Clone, PartialEq)]
pub struct PairedMode {
    /// Index into [`OperatingPointResult::identified`]`.modal.modes`.
    pub identified: usize,
    /// Index into [`OperatingPointResult::exact_modes`].
    pub exact: usize,
    /// MAC of the two shapes over the hinge angles.
    pub mac: f64,
}

/// Everything computed at one operating point.
#[derive(Debug, Clone)]
pub struct OperatingPointResult {
    /// Wind speed [m/s].
    pub wind_speed: f64,
    /// Rotor speed [rad/s].
    pub rotor_speed: f64,
    /// Pitch [rad] (towards feather).
    pub pitch: f64,
    /// The coupled model.
    pub model: AeroelasticModel,
    /// Steady state.
    pub steady: SteadyState,
    /// The free-decay records (steady values subtracted), in the order of
    /// the excitation design; each names its design in the metadata
    /// `excitation_record` (`reference`, `1st flap`, ...).
    pub records: Vec<Record>,
    /// The steady value of each record channel.
    pub steady_values: Vec<f64>,
    /// The identified states, in order (`q…`, [`a`], `qd…`).
    pub states: Vec<String>,
    /// The identified model.
    pub identified: TimeInvariantModel,
    /// The exact linearization.
    pub exact: Linearization,
    /// The oscillatory exact modes (frequency order), as `rotorsid_ident`
    /// modes with shapes over the hinge angles.
    pub exact_modes: Vec<Mode>,
    /// Their labels ("1st flap", ...).
    pub exact_labels: Vec<String>,
    /// Identified ↔ exact pairs, sorted by exact index.
    pub pairs: Vec<PairedMode>,
    /// The verdict on every identified mode (one per
    /// `identified.modal.modes`), with the exact comparison where paired.
    pub quality: Vec<ModeQuality>,
    /// VAF per identified state [%] (the free response from the record's
    /// initial state).
    pub vaf_percent: Vec<(String, f64)>,
    /// Condition number of the data matrix.
    pub condition_number: f64,
    /// Singular values of the data matrix, largest first.
    pub singular_values: Vec<f64>,
    /// Wall-clock times.
    pub timing: Timing,
}

impl OperatingPointResult {
    /// The deflection ([`mode_deflection`]) of exact mode `e` and, when it
    /// has an identified partner, the partner's (its shape over the hinge
    /// angles) with their MAC: what Figs. 6–7 draw.
    pub fn deflections_of_exact(
        &self,
        e: usize,
    ) -> (ModeDeflection, Option<(ModeDeflection, f64)>) {
        let n = self.model.n_dof();
        let exact = mode_deflection(&self.model, &self.steady, &self.exact_modes[e].shape);
        let identified = self.identified_for_exact(e).map(|(m, mac)| {
            (
                mode_deflection(&self.model, &self.steady, &m.shape[..n]),
                mac,
            )
        });
        (exact, identified)
    }

    /// The identified partner of exact mode `e`, if any.
    pub fn identified_for_exact(&self, e: usize) -> Option<(&Mode, f64)> {
        self.pairs
            .iter()
            .find(|p| p.exact == e)
            .map(|p| (&self.identified.modal.modes[p.identified], p.mac))
    }

    /// The verdict on the identified partner of exact mode `e`, if any.
    pub fn quality_for_exact(&self, e: usize) -> Option<&ModeQuality> {
        self.pairs
            .iter()
            .find(|p| p.exact == e)
            .map(|p| &self.quality[p.identified])
    }
}

/// Progress of a study: which operating point, which stage, how far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Operating point index (wind order).
    pub point: usize,
    /// Stage.
    pub stage: Stage,
    /// Units done within the stage (simulation: RK4 steps).
    pub done: usize,
    /// Units of the stage.
    pub total: usize,
}

/// Pipeline stages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Steady state.
    Steady,
    /// Free-decay simulation.
    Simulation,
    /// Identification.
    Identification,
    /// Exact linearization.
    Linearization,
    /// Finished.
    Done,
}

/// A mode shape restricted to the first `n` entries (the hinge angles).
fn restrict(m: &Mode, n: usize) -> Mode {
    Mode {
        shape: m.shape[..n].to_vec(),
        ..m.clone()
    }
}

/// An exact mode as a `rotorsid_ident` mode (shape over the hinge angles).
pub fn exact_as_mode(e: &ExactMode) -> Mode {
    use rotorsid_ident::C64;
    let lambda = C64::new(e.eigenvalue.0, e.eigenvalue.1);
    let shape: Vec<C64> = e.shape.iter().map(|&(r, i)| C64::new(r, i)).collect();
    let dominant = (0..shape.len())
        .max_by(|&a, &b| shape[a].norm().total_cmp(&shape[b].norm()))
        .unwrap_or(0);
    Mode {
        eigenvalue: lambda,
        frequency_hz: e.frequency_hz,
        damped_frequency_hz: e.eigenvalue.1 / std::f64::consts::TAU,
        damping_ratio: e.damping_ratio,
        shape,
        dominant_state: dominant,
        label: e.label.clone(),
        participation: vec![
            ("lag".into(), e.participation[0]),
            ("flap".into(), e.participation[1]),
            ("torsion".into(), e.participation[2]),
        ],
    }
}

/// The identified state names for `model`: `q1..qn`, `a` (if
/// `inflow_state`), `qd1..qdn` ([`identified_states`]).
pub fn state_names(model: &AeroelasticModel, inflow_state: bool) -> Vec<String> {
    identified_states(model, inflow_state)
}

/// The identification knobs of a decay record of `model`: the standard
/// knobs with `max_condition`, displacements `q1..qn`, and the lag, flap
/// and torsion hinge groups (for the participations).
pub fn decay_ident_params(model: &AeroelasticModel, max_condition: f64) -> IdentParams {
    let mut ip = IdentParams::standard(max_condition);
    ip.displacements = Some((0..model.n_dof()).map(hinge_angle_channel).collect());
    let l = &model.layout;
    let group = |idx: &[usize]| idx.iter().map(|&i| hinge_angle_channel(i)).collect();
    ip.groups = vec![
        ("lag".into(), group(&l.lag)),
        ("flap".into(), group(&l.flap)),
        ("torsion".into(), group(&l.torsion)),
    ];
    ip
}

/// Identify the decay `record` of the operating point at `wind_speed`
/// [m/s] over `states` (on a thread of its own, [`isolated`]); the record
/// is given back. An identification error stays one
/// ([`Error::Identification`], e.g. a near-singular data matrix with the
/// channels involved).
pub fn identify_decay(
    record: Record,
    states: &[String],
    params: &IdentParams,
    wind_speed: f64,
) -> Result<(TimeInvariantModel, Record), Error> {
    let names: Vec<&str> = states.iter().map(String::as_str).collect();
    let experiments = Experiments::new(vec![record])?;
    // faer's kernels leave the thread slow for SSE code (see linear::isolated)
    let identified = isolated(|| identify(&experiments, &names, params))
        .map_err(|source| Error::Identification { wind_speed, source })?;
    let record = experiments
        .into_records()
        .pop()
        .expect("one record was stacked");
    Ok((identified, record))
}

/// Identify several decay records of the operating point at `wind_speed`
/// [m/s] together over `states` (no `(x_k, x_k+1)` pair spans two records)
/// and judge every identified mode from the data alone
/// ([`assess_modes`]); on a thread of its own ([`isolated`]). The records
/// are given back. An identification error stays one
/// ([`Error::Identification`]).
pub fn identify_records(
    records: Vec<Record>,
    states: &[String],
    params: &IdentParams,
    quality: &QualityParams,
    wind_speed: f64,
) -> Result<(TimeInvariantModel, Vec<ModeQuality>, Vec<Record>), Error> {
    let names: Vec<&str> = states.iter().map(String::as_str).collect();
    let experiments = Experiments::new(records)?;
    // faer's kernels leave the thread slow for SSE code (see linear::isolated)
    let (identified, judged) = isolated(|| {
        let id = identify(&experiments, &names, params)?;
        let q = assess_modes(&experiments, &id, params, quality)?;
        Ok::<_, rotorsid_ident::Error>((id, q))
    })
    .map_err(|source| Error::Identification { wind_speed, source })?;
    Ok((identified, judged, experiments.into_records()))
}

/// The coupled model of `blade` at wind speed `wind` [m/s] on its schedule.
pub fn operating_model(
    blade: &Blade,
    wind: f64,
    options: &StudyOptions,
) -> Result<AeroelasticModel, Error> {
    let s = blade.schedule.at(&blade.aero, wind)?;
    let op = OperatingPoint::axial(wind, s.point.rotor_speed, s.point.pitch);
    let mut coupling = CouplingParams::reference(options.wake);
    coupling.induction = options.induction;
    coupling.unsteady = options.unsteady;
    coupling.feedback = options.feedback;
    AeroelasticModel::new(blade, op, coupling, options.structure)
}

/// The whole pipeline at one wind speed [m/s]. `progress` is called from
/// the calling thread.
pub fn run_operating_point(
    blade: &Blade,
    wind: f64,
    options: &StudyOptions,
    mut progress: impl FnMut(Stage, usize, usize),
) -> Result<OperatingPointResult, Error> {
    if options.inflow_state && !matches!(options.wake, Wake::DynamicInflow(_)) {
        return Err(Error::Operating(
            "the induction can be an identified state only with a dynamic wake".into(),
        ));
    }
    let mut timing = Timing::default();
    progress(Stage::Steady, 0, 1);
    let t = Instant::now();
    let model = operating_model(blade, wind, options)?;
    let steady = steady_state(&model, &options.steady)?;
    timing.steady_s = t.elapsed().as_secs_f64();

    // the exact linearization first: the mode-shape excitation needs its modes
    progress(Stage::Linearization, 0, 1);
    let t = Instant::now();
    let exact = linearize(&model, &steady)?;
    timing.linearization_s = t.elapsed().as_secs_f64();
    let osc: Vec<&ExactMode> = exact
        .modes
        .iter()
        .filter(|m| m.eigenvalue.1 != 0.0)
        .collect();
    let exact_modes: Vec<Mode> = osc.iter().map(|e| exact_as_mode(e)).collect();
    let exact_labels = osc.iter().map(|e| e.label.clone()).collect();

    let t = Instant::now();
    let plan = plan_records(&model, &steady, &exact, &options.excitation, &options.decay)?;
    let runs = run_records(&model, &steady, &plan, &options.decay, |d, n| {
        progress(Stage::Simulation, d, n)
    })?;
    let steady_values = runs[0].steady_values.clone();
    let records: Vec<Record> = runs
        .into_iter()
        .zip(&plan)
        .map(|(run, planned)| {
            let mut r = run.record;
            r.metadata
                .insert("excitation_record".into(), planned.name.clone().into());
            r
        })
        .collect();
    timing.simulation_s = t.elapsed().as_secs_f64();

    progress(Stage::Identification, 0, 1);
    let t = Instant::now();
    let n = model.n_dof();
    let states = state_names(&model, options.inflow_state);
    let ip = decay_ident_params(&model, options.max_condition);
    let (identified, mut quality, records) =
        identify_records(records, &states, &ip, &options.quality, wind)?;
    timing.identification_s = t.elapsed().as_secs_f64();

    let id_q: Vec<Mode> = identified
        .modal
        .modes
        .iter()
        .map(|m| restrict(m, n))
        .collect();
    let mut pairs: Vec<PairedMode> = pair_modes(&exact_modes, &id_q, &options.pair)
        .into_iter()
        .map(|p: ModePair| PairedMode {
            identified: p.b,
            exact: p.a,
            mac: p.mac,
        })
        .collect();
    pairs.sort_by_key(|p| p.exact);
    for p in &pairs {
        quality[p.identified] = quality[p.identified].clone().with_reference(
            &exact_modes[p.exact],
            p.mac,
            &options.quality,
        );
    }
    let vaf_percent = states
        .iter()
        .cloned()
        .zip(identified.fit.vaf_percent.iter().copied())
        .collect();
    let condition_number = identified.lsq.condition_number;
    let singular_values = identified.lsq.singular_values.clone();
    progress(Stage::Done, 1, 1);
    Ok(OperatingPointResult {
        wind_speed: wind,
        rotor_speed: model.op.rotor_speed,
        pitch: model.op.pitch,
        steady,
        records,
        steady_values,
        states,
        identified,
        exact,
        exact_modes,
        exact_labels,
        pairs,
        quality,
        vaf_percent,
        condition_number,
        singular_values,
        timing,
        model,
    })
}

/// One physical mode followed across the wind speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeTrack {
    /// Track number, 1-based, in order of frequency at first appearance.
    pub number: usize,
    /// Label of the exact mode where the track first appears.
    pub label: String,
    /// Index into each point's `exact_modes` (None: no member there).
    pub exact: Vec<Option<usize>>,
}

/// A sweep over wind speeds.
#[derive(Debug, Clone)]
pub struct Study {
    /// One result per wind speed, in the order given.
    pub points: Vec<OperatingPointResult>,
    /// The mode tracks (from the exact modes, which are free of noise and
    /// non-linearity; the identified modes follow through the pairs).
    pub tracks: Vec<ModeTrack>,
}

/// Track the exact modes of `points` across the sweep.
pub fn track(points: &[OperatingPointResult], options: &StudyOptions) -> Vec<ModeTrack> {
    // the exact modes named by their hinge-energy labels, which the tracking
    // trusts where a shape turned between distant wind speeds
    let sets: Vec<Vec<Mode>> = points
        .iter()
        .map(|p| {
            let mut modes = p.exact_modes.clone();
            for (m, l) in modes.iter_mut().zip(&p.exact_labels) {
                m.label = l.clone();
            }
            modes
        })
        .collect();
    let raw = track_modes(
        &sets,
        &TrackParams {
            pair: options.pair,
            min_mac: options.min_track_mac,
        },
    );
    raw.into_iter()
        .enumerate()
        .map(|(t, members)| {
            let label = members
                .iter()
                .enumerate()
                .find_map(|(s, m)| m.map(|i| points[s].exact_labels[i].clone()))
                .unwrap_or_default();
            ModeTrack {
                number: t + 1,
                label,
                exact: members,
            }
        })
        .collect()
}

/// Run [`run_operating_point`] for every wind speed in parallel on a
/// dedicated rayon pool of `threads` threads; results in wind order, the
/// same bits for any `threads`. `progress` may be called from any pool
/// thread.
pub fn run_study(
    blade: &Blade,
    winds: &[f64],
    options: &StudyOptions,
    threads: usize,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Study, Error> {
    use rayon::prelude::*;
    assert!(threads >= 1, "run_study: need at least one thread");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("rotorsid-study-{i}"))
        .build()?;
    let results: Vec<Result<OperatingPointResult, Error>> = pool.install(|| {
        winds
            .par_iter()
            .enumerate()
            .map(|(i, &w)| {
                run_operating_point(blade, w, options, |stage, done, total| {
                    progress(Progress {
                        point: i,
                        stage,
                        done,
                        total,
                    })
                })
            })
            .collect()
    });
    let points = results.into_iter().collect::<Result<Vec<_>, _>>()?;
    let tracks = track(&points, options);
    Ok(Study { points, tracks })
}

/// A mode shape drawn as the blade's deflection: per hinge point (root to
/// tip) its radius [m] and its flapwise (hub x, downwind) and lagwise (hub
/// y) displacement [m], real parts after scaling the tip's larger component
/// to 1 m at zero phase.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeDeflection {
    /// Radius of each hinge point at the steady state [m].
    pub radius: Vec<f64>,
    /// Flapwise deflection [m] (tip ±1 m when the mode is flap-dominated).
    pub flap: Vec<f64>,
    /// Lagwise deflection [m].
    pub lag: Vec<f64>,
    /// |lag tip| / |flap tip| × 100 for a flap-dominated tip, the inverse for
    /// a lag-dominated one [%]: the flap/lag coupling.
    pub coupling_percent: f64,
}

/// The hub-frame positions [m] of the hinge points (and the tip) at state `x`.
fn hinge_point_positions(
    sys: &mut AeroelasticSystem<'_>,
    x: &[f64],
    dx: &mut [f64],
) -> Vec<[f64; 3]> {
    sys.derivative(0.0, x, dx);
    sys.model()
        .hinge_points
        .iter()
        .map(|&k| {
            let p = sys.mb.point_position_hub(k);
            [p.x, p.y, p.z]
        })
        .collect()
}

/// The hub-frame positions of the hinge points (and the tip) linearized
/// at the steady state: row `3k + c` is `∂p_k,c / ∂q` (`c` = x, y, z; the
/// order of the records' `<hinge point>_x|_y|_z` channels), `n_dof`
/// columns [m/rad], by central differences of step 1e-6 rad. The output
/// matrix `y = J q` of an observer that sees only hinge-point positions.
pub fn hinge_point_jacobian(model: &AeroelasticModel, steady: &SteadyState) -> Vec<Vec<f64>> {
    let n = model.n_dof();
    let np = model.hinge_points.len();
    let mut sys = AeroelasticSystem::from_steady(model, steady);
    let mut dx = vec![0.0; model.state_dim()];
    let mut jac = vec![vec![0.0; n]; 3 * np];
    let h = 1e-6;
    let mut x = steady.x.clone();
    for j in 0..n {
        x[j] = steady.x[j] + h;
        let pp = hinge_point_positions(&mut sys, &x, &mut dx);
        x[j] = steady.x[j] - h;
        let pm = hinge_point_positions(&mut sys, &x, &mut dx);
        x[j] = steady.x[j];
        for k in 0..np {
            for c in 0..3 {
                jac[3 * k + c][j] = (pp[k][c] - pm[k][c]) / (2.0 * h);
            }
        }
    }
    jac
}

/// The deflection of the hinge points in mode shape `shape` (over the hinge
/// angles), through the kinematics linearized at the steady state
/// ([`hinge_point_jacobian`]).
pub fn mode_deflection(
    model: &AeroelasticModel,
    steady: &SteadyState,
    shape: &[rotorsid_ident::C64],
) -> ModeDeflection {
    use rotorsid_ident::C64;
    let n = model.n_dof();
    assert_eq!(
        shape.len(),
        n,
        "mode_deflection: shape over the hinge angles"
    );
    let np = model.hinge_points.len();
    let jac = hinge_point_jacobian(model, steady);
    let mut sys = AeroelasticSystem::from_steady(model, steady);
    let mut dx = vec![0.0; model.state_dim()];
    let p0 = hinge_point_positions(&mut sys, &steady.x, &mut dx);
    let mut d = vec![[C64::new(0.0, 0.0); 3]; np];
    for (j, phi) in shape.iter().enumerate() {
        for k in 0..np {
            for c in 0..3 {
                d[k][c] += *phi * jac[3 * k + c][j];
            }
        }
    }
    let tip = d[np - 1];
    let flap_dominated = tip[0].norm() >= tip[1].norm();
    let scale = if flap_dominated { tip[0] } else { tip[1] };
    let scale = if scale.norm() > 0.0 {
        scale
    } else {
        C64::new(1.0, 0.0)
    };
    let coupling_percent = if flap_dominated {
        100.0 * tip[1].norm() / tip[0].norm().max(f64::MIN_POSITIVE)
    } else {
        100.0 * tip[0].norm() / tip[1].norm().max(f64::MIN_POSITIVE)
    };
    ModeDeflection {
        radius: p0.iter().map(|p| p[2]).collect(),
        flap: d.iter().map(|v| (v[0] / scale).re).collect(),
        lag: d.iter().map(|v| (v[1] / scale).re).collect(),
        coupling_percent,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An identification that fails stays an identification error through
    /// the study: a condition-number limit of 1 makes any data matrix
    /// near-singular, and the error keeps the ident crate's `NearSingular`
    /// with the names of the record channels involved (`q…`, `qd…`), not a
    /// string under another heading.
    #[test]
    fn a_near_singular_identification_reports_as_identification_with_channel_names() {
        let blade = crate::catalogue::nm80().unwrap();
        let mut o = StudyOptions::reference(Wake::Frozen);
        o.decay.duration = 0.5;
        o.decay.amplitude_scale = 0.01;
        o.max_condition = 1.0;
        let e = run_operating_point(&blade, 7.0, &o, |_, _, _| {}).unwrap_err();
        let Error::Identification {
            wind_speed,
            source:
                rotorsid_ident::Error::NearSingular {
                    involved, limit, ..
                },
        } = &e
        else {
            panic!("not an identification error: {e:?}");
        };
        assert_eq!((*wind_speed, *limit), (7.0, 1.0));
        let names = state_names(&operating_model(&blade, 7.0, &o).unwrap(), false);
        assert!(!involved.is_empty());
        for i in involved {
            assert_eq!(i.name.as_deref(), Some(names[i.index].as_str()), "{i:?}");
        }
        // the chain keeps both: where, and what the identification said
        let cause = std::error::Error::source(&e).unwrap().to_string();
        assert!(e.to_string().starts_with("identification at 7 m/s"), "{e}");
        assert!(cause.contains(names[involved[0].index].as_str()), "{cause}");
    }

    /// A short sweep (2 winds, 2 s) is bit-identical for 1 and 2 threads,
    /// and the tracks pair every wind's modes.
    #[test]
    fn study_is_deterministic_across_thread_counts() {
        let blade = crate::catalogue::nm80().unwrap();
        let mut o = StudyOptions::reference(Wake::Frozen);
        o.decay.duration = 2.0;
        o.decay.amplitude_scale = 0.01;
        let a = run_study(&blade, &[7.0, 13.0], &o, 1, &|_| {}).unwrap();
        let b = run_study(&blade, &[7.0, 13.0], &o, 2, &|_| {}).unwrap();
        for (p, q) in a.points.iter().zip(&b.points) {
            assert_eq!(p.identified.a_d, q.identified.a_d);
            assert_eq!(p.exact.a, q.exact.a);
            assert_eq!(p.pairs, q.pairs);
        }
        assert_eq!(a.tracks, b.tracks);
        assert_eq!(a.points[0].wind_speed, 7.0);
        // every track of the first five exact modes has members at both winds
        for t in a.tracks.iter().take(5) {
            assert!(t.exact.iter().all(Option::is_some), "{t:?}");
        }
    }
}
