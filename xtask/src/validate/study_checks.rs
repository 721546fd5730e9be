//! Checks 1–11 and 13 of the validation issue: the reference study's single
//! NM80 blade (section 4), run through `rotorsid_aeroelastic::study`.
//!
//! Full run: 7, 10, 13, 16, 19 m/s with 40 s records; `--quick`: 7, 13,
//! 19 m/s with 10 s records. The reference's sensitivity study is in
//! [`super::sensitivity`], the trend checks on identified values in
//! [`super::identified`].

use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aero::{InductionLayout, Wake};
use rotorsid_aeroelastic::catalogue::nm80;
use rotorsid_aeroelastic::linear::linearize;
use rotorsid_aeroelastic::steady::steady_state;
use rotorsid_aeroelastic::study::{
    OperatingPointResult, Study, StudyOptions, operating_model, run_operating_point, run_study,
};
use rotorsid_blade::Blade;

use super::figures::{self, Figure};
use super::{Check, figure_failed, identified, sensitivity};

/// The method note appended to docs/validation.md.
pub const METHOD_NOTE: &str = "
## How the blade checks are made

Every `study/*` check runs the library pipeline of `rotorsid analyze`
(`rotorsid_aeroelastic::study`): the steady state on the blade's schedule,
the free decay from the reference perturbation (flap ±10–20 %, torsion
±60 %, lag ±80–100 % of the steady deflection, times the amplitude scale;
the reference's single record, `--excitation reference`, for every check of
the reference's experiments, and the default one record along each of the
first five exact modes, `--excitation modes`, for the `study/identified_*`
checks),
RK4 at 0.5 ms sampled at 2 kHz, the identification of `A_d` from
`[q, (a), q̇]`, and the exact linearization (Jacobian of the coupled
derivative). Modes are named by the exact linearization's labels (energy
participation of the lag, flap and torsion hinges) and identified modes are
paired with exact ones by MAC and frequency (Hungarian assignment). The
`--quick` run (CI) uses 7, 13 and 19 m/s and 10 s records (20 s for the
record-length check); the full run (`cargo xtask validate`, a few minutes
on two cores in release) uses 7, 10, 13, 16 and 19 m/s and 40 s records
(80 s). The sensitivity study runs at 7 m/s only, as the reference's did. A check marked *differs* has `pass: false` in report.json: our model
gives another answer than the reference study, and the reason given above is
what we know, not a tuned agreement.
";

const FIRST_FIVE: usize = 5;

/// What every blade check runs on.
pub(super) struct Setup {
    /// The NM80-class blade.
    pub blade: Blade,
    /// The study's wind speeds [m/s].
    pub winds: Vec<f64>,
    /// Record length of the reference excitation [s].
    pub duration: f64,
    /// Threads of the study runs.
    pub threads: usize,
}

/// The reference experiment (reference excitation) with `wake`, records of
/// `duration` [s] and amplitude scale `scale`.
pub(super) fn options(wake: Wake, duration: f64, scale: f64) -> StudyOptions {
    let mut o = StudyOptions::reference(wake);
    o.decay.duration = duration;
    o.decay.amplitude_scale = scale;
    o
}

/// Index of the exact mode labelled `label`.
pub(super) fn exact_index(p: &OperatingPointResult, label: &str) -> Option<usize> {
    p.exact_labels.iter().position(|l| l == label)
}

/// Identified (f [Hz], ζ) of the mode labelled `label` at `p`: the
/// identified partner of that exact mode, by MAC and frequency (NaN when it
/// has none). Pairs modes by label, not by position.
pub(super) fn by_label(p: &OperatingPointResult, label: &str) -> (f64, f64) {
    exact_index(p, label)
        .and_then(|e| p.identified_for_exact(e))
        .map_or((f64::NAN, f64::NAN), |(m, _)| {
            (m.frequency_hz, m.damping_ratio)
        })
}

/// Exact damping ratio of `label` at every point.
fn exact_zeta(s: &Study, label: &str) -> Vec<f64> {
    s.points
        .iter()
        .map(|p| exact_index(p, label).map_or(f64::NAN, |e| p.exact_modes[e].damping_ratio))
        .collect()
}

/// (max |Δf/f|, max |Δζ|) of identified against exact over the first five
/// exact modes at every point.
fn identified_vs_exact(s: &Study) -> (f64, f64) {
    let mut df: f64 = 0.0;
    let mut dz: f64 = 0.0;
    for p in &s.points {
        for e in 0..FIRST_FIVE.min(p.exact_modes.len()) {
            let ex = &p.exact_modes[e];
            match p.identified_for_exact(e) {
                Some((m, _)) => {
                    df = df.max((m.frequency_hz / ex.frequency_hz - 1.0).abs());
                    dz = dz.max((m.damping_ratio - ex.damping_ratio).abs());
                }
                None => return (f64::NAN, f64::NAN),
            }
        }
    }
    (df, dz)
}

/// VAF of the hinge angles `q` only.
pub(super) fn hinge_vaf(p: &OperatingPointResult) -> Vec<f64> {
    let n = p.model.n_dof();
    p.vaf_percent.iter().take(n).map(|(_, v)| *v).collect()
}

/// `v` as a comma-separated list with `digits` decimals.
pub(super) fn fmt_list(v: &[f64], digits: usize) -> String {
    v.iter()
        .map(|x| format!("{x:.digits$}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A check that could not be made (`why`: the error).
pub(super) fn failed(id: &str, claim: &str, why: &str) -> Check {
    Check::holds(id, claim, why, f64::NAN, 0.0, false)
}

/// All blade checks.
pub fn study_checks(
    quick: bool,
    figures: &mut Vec<Figure>,
    tables: &mut Vec<String>,
) -> Vec<Check> {
    let blade = match nm80() {
        Ok(b) => b,
        Err(e) => {
            return vec![failed(
                "study/blade",
                "the NM80-class blade loads",
                &e.to_string(),
            )];
        }
    };
    let setup = Setup {
        blade,
        winds: if quick {
            vec![7.0, 13.0, 19.0]
        } else {
            vec![7.0, 10.0, 13.0, 16.0, 19.0]
        },
        duration: if quick { 10.0 } else { 40.0 },
        threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let mut checks = Vec::new();
    let run = |o: &StudyOptions| run_study(&setup.blade, &setup.winds, o, setup.threads, &|_| {});
    let base = match run(&options(Wake::Frozen, setup.duration, 1.0)) {
        Ok(s) => s,
        Err(e) => {
            checks.push(failed(
                "study/frozen_scale_1",
                "the frozen-wake study at amplitude scale 1 runs",
                &e.to_string(),
            ));
            return checks;
        }
    };
    match figures::study_figures(&base, FIRST_FIVE) {
        Ok(f) => figures.extend(f),
        Err(e) => checks.push(figure_failed("study", &e)),
    }
    checks.extend(trend_checks(&base));
    checks.push(rated_dip_check(&setup));
    checks.extend(vaf_checks(&base));
    checks.extend(conditioning_checks(&base));
    checks.extend(small_amplitude_checks(&setup, &base, &run));
    checks.extend(dynamic_inflow_checks(&setup, figures));
    checks.extend(sensitivity::sensitivity_checks(&setup, &base, tables));
    checks.extend(identified::identified_checks(&setup));
    checks.extend(annular_checks(&setup));
    checks.extend(super::attribution::attribution_checks(&setup, tables));
    checks
}

/// Checks 1–4: mode order, frequency band, flap damping dip, lag damping.
fn trend_checks(s: &Study) -> Vec<Check> {
    let reference_order = ["1st flap", "1st lag", "2nd flap", "3rd flap", "2nd lag"];
    let orders: Vec<Vec<String>> = s
        .points
        .iter()
        .map(|p| p.exact_labels.iter().take(FIRST_FIVE).cloned().collect())
        .collect();
    let ours = orders[0].join(", ");
    let consistent = orders.iter().all(|o| *o == orders[0]);
    let same_as_reference = orders[0].iter().zip(reference_order).all(|(a, b)| a == b);
    let f = |label: &str| -> Vec<f64> {
        s.points
            .iter()
            .map(|p| exact_index(p, label).map_or(f64::NAN, |e| p.exact_modes[e].frequency_hz))
            .collect()
    };
    let mut out = vec![
        Check::holds(
            "study/mode_order",
            &format!(
                "the first five modes come in one order at every wind speed; ours: {ours} \
                 (measured: number of wind speeds with that order)"
            ),
            "1st flap, 1st lag, 2nd flap, 3rd flap, 2nd lag (reference §4.3, Fig. 8)",
            orders.iter().filter(|o| **o == orders[0]).count() as f64,
            0.0,
            consistent && same_as_reference,
        )
        .or_differs(&format!(
            "our order is {ours} at every wind speed{}: the 2nd lag (edgewise) mode of our \
             NM80-class blade lies below its 3rd flap mode. The NM80's structural distributions \
             are not public; ours are the NREL 5-MW distributions scaled to 38.8 m and calibrated \
             to the NM80's mass, flap inertia and 0.955 Hz first flap frequency, keeping the NREL \
             blade's edge-to-flap and torsion-to-flap ratios (docs/nm80-blade.md). The higher \
             frequencies depend on those assumed distributions (the reference itself reports \
             ±15 % spread between tools for modes 3 and 5).",
            if consistent {
                ""
            } else {
                " (not at every wind speed)"
            }
        )),
    ];
    // 2: frequency band
    let mut bands = Vec::new();
    let mut worst: f64 = 0.0;
    for label in orders[0].iter() {
        let v = f(label);
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let band = 100.0 * (hi - lo) / mean;
        worst = worst.max(band);
        bands.push(format!("{label} {lo:.3}–{hi:.3} Hz ({band:.1} %)"));
    }
    out.push(Check::holds(
        "study/frequencies_nearly_constant",
        &format!(
            "exact frequencies of the first five modes are nearly constant over {}–{} m/s \
             (measured: largest band (max−min)/mean [%]): {}",
            s.points[0].wind_speed,
            s.points[s.points.len() - 1].wind_speed,
            bands.join("; ")
        ),
        "almost constant over 7–19 m/s (reference §4.3, Fig. 8); tolerance 10 %",
        worst,
        10.0,
        worst <= 10.0,
    ));
    // 3: flap damping dip near rated: `rated_dip_check` (a fine exact grid)
    let winds: Vec<f64> = s.points.iter().map(|p| p.wind_speed).collect();
    // 4: lag damping small, slightly negative 13–19 m/s
    let zl = exact_zeta(s, "1st lag");
    let max_abs = zl.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    out.push(Check::holds(
        "study/lag_damping_small",
        &format!(
            "1st lag damping is small at every wind speed (measured: max |ζ| [%]); exact ζ [%]: {}",
            fmt_list(&zl.iter().map(|v| 100.0 * v).collect::<Vec<_>>(), 3)
        ),
        "very small, around zero (reference §4.3); tolerance 1 %",
        100.0 * max_abs,
        1.0,
        100.0 * max_abs <= 1.0,
    ));
    let high: Vec<f64> = winds
        .iter()
        .zip(&zl)
        .filter(|(w, _)| **w >= 13.0)
        .map(|(_, z)| *z)
        .collect();
    let min_high = high.iter().copied().fold(f64::INFINITY, f64::min);
    out.push(
        Check::holds(
            "study/lag_damping_negative_13_19",
            "1st lag damping slightly negative somewhere between 13 and 19 m/s without \
             structural damping (measured: min ζ over 13–19 m/s [%])",
            "slightly negative between 13 and 19 m/s (reference §4.3)",
            100.0 * min_high,
            0.0,
            min_high < 0.0,
        )
        .or_differs(
            "our 1st lag damping stays positive (smallest at 19 m/s) although, as in the \
             reference, there is no structural damping. The pure in-plane aerodynamic term of our \
             cambered stand-in airfoils is negative up to rated (about −0.05, −0.09, −0.23 % in ζ \
             at 7, 10, 13 m/s), but our lag mode carries 0.1–1.7 % flap and torsion energy (the \
             steady flap deflection couples edgewise inertia into torsion) and the heavily damped \
             flap content outweighs it; with torsion made rigid (GJ × 100) the lag damping \
             halves and stays positive (docs/nm80-blade.md). The reference's sign is a small \
             balance of such terms; we do not tune an input to reproduce it. With unsteady \
             sections (the 3/4-chord pitch-rate damping that puts the torsion modes at 6–9 %) \
             the 1st lag damping stays positive at every wind speed (table \"Lag and torsion \
             damping with unsteady sections\").",
        ),
    );
    out
}

/// Exact 1st flap damping ratio at `wind` [-] (frozen wake).
fn exact_flap_zeta(blade: &Blade, wind: f64, induction: InductionLayout) -> anyhow::Result<f64> {
    let mut o = StudyOptions::reference(Wake::Frozen);
    o.induction = induction;
    let m = operating_model(blade, wind, &o)?;
    let st = steady_state(&m, &o.steady)?;
    let lin = linearize(&m, &st)?;
    lin.modes
        .iter()
        .find(|m| m.label == "1st flap")
        .map(|m| m.damping_ratio)
        .ok_or_else(|| anyhow::anyhow!("no 1st flap mode at {wind} m/s"))
}

/// Our rated wind speed [m/s] (the schedule's, searched over 9.6–20 m/s).
pub(super) fn rated_wind(setup: &Setup) -> Result<f64, String> {
    match rotorsid_aeroelastic::catalogue::nm80_derivation::rated_wind_speed(
        &setup.blade.aero,
        &setup.blade.schedule,
        9.6,
        20.0,
    ) {
        Ok(Some(u)) => Ok(u),
        Ok(None) => Err("the schedule reaches no rated point in 9.6–20 m/s".into()),
        Err(e) => Err(e.to_string()),
    }
}

/// Check 3: the 1st flap damping dips at rated. Our schedule (2.75 MW
/// aerodynamic, the project's rule) is rated below the reference study's
/// 13 m/s, so the dip is looked for where *our* rated is: the exact damping
/// on a 0.25 m/s grid over 9–16 m/s (linearizing is cheap), its minimum
/// within ±0.75 m/s of our rated wind speed and at least 5 % below the
/// damping 3 m/s either side.
fn rated_dip_check(setup: &Setup) -> Check {
    let id = "study/flap_damping_dip_at_rated";
    let claim = "1st flap damping dips at rated wind speed";
    let rated = match rated_wind(setup) {
        Ok(u) => u,
        Err(e) => return failed(id, claim, &e),
    };
    let grid: Vec<f64> = (0..=28).map(|k| 9.0 + 0.25 * k as f64).collect();
    let mut z = Vec::with_capacity(grid.len());
    for &w in &grid {
        match exact_flap_zeta(&setup.blade, w, InductionLayout::Uniform) {
            Ok(v) => z.push(v),
            Err(e) => return failed(id, claim, &e.to_string()),
        }
    }
    let at = |u: f64| -> f64 {
        // linear interpolation on the grid (u inside it)
        let k = (((u - grid[0]) / 0.25).floor() as usize).min(grid.len() - 2);
        let t = (u - grid[k]) / 0.25;
        z[k] + t * (z[k + 1] - z[k])
    };
    let (i_min, z_min) =
        z.iter().copied().enumerate().fold(
            (0, f64::INFINITY),
            |b, (i, v)| if v < b.1 { (i, v) } else { b },
        );
    let u_min = grid[i_min];
    let (below, above) = (
        at((rated - 3.0).max(grid[0])),
        at((rated + 3.0).min(grid[grid.len() - 1])),
    );
    let depth = z_min / below.min(above);
    let pass = (u_min - rated).abs() <= 0.75 && depth <= 0.95;
    Check::holds(
        id,
        &format!(
            "1st flap damping dips at rated wind speed (ours {rated:.2} m/s: the schedule holds \
             2.75 MW aerodynamic power; the reference's is 13 m/s). Exact ζ (frozen wake, \
             uniform induction) on a 0.25 m/s grid over 9–16 m/s: minimum {:.2} % at {u_min:.2} \
             m/s; {:.2} % at rated − 3 m/s, {:.2} % at rated + 3 m/s (measured: ζ_min / the \
             smaller of the two; the minimum must lie within ±0.75 m/s of rated and be ≥ 5 % \
             lower). At the study's 7/10/13/16/19 m/s the dip is missed: 13 m/s is already \
             pitched (docs/nm80-blade.md)",
            100.0 * z_min,
            100.0 * below,
            100.0 * above
        ),
        "a clear reduction at rated wind speed from the reduced lift slope at high angles of \
         attack (reference §4.3, Fig. 9)",
        depth,
        0.95,
        pass,
    )
}

/// Check 5: VAF at amplitude scale 1.
fn vaf_checks(s: &Study) -> Vec<Check> {
    let mut frac = Vec::new();
    let mut lowest_outboard = 0usize;
    let mut lowest = Vec::new();
    for p in &s.points {
        let v = hinge_vaf(p);
        frac.push(v.iter().filter(|x| **x > 99.0).count() as f64 / v.len() as f64);
        let i = (0..v.len())
            .min_by(|&a, &b| v[a].total_cmp(&v[b]))
            .unwrap_or(0);
        let l = &p.model.layout;
        let outer_lag = l.lag[l.lag.len() / 2..].contains(&i);
        let outer_torsion = l.torsion[l.torsion.len() / 2..].contains(&i);
        if outer_lag || outer_torsion || l.torsion.contains(&i) {
            lowest_outboard += 1;
        }
        lowest.push(format!("{} m/s q{} {:.2} %", p.wind_speed, i + 1, v[i]));
    }
    let mean_frac = frac.iter().sum::<f64>() / frac.len() as f64;
    let share = lowest_outboard as f64 / s.points.len() as f64;
    vec![
        Check::holds(
            "study/vaf_above_99_most_hinges",
            "at amplitude scale 1 most hinge responses have VAF above 99 % (measured: mean \
             fraction of hinges above 99 %)",
            "typically above 99 % (reference §4.2.1, Fig. 4); 'most' = more than half",
            mean_frac,
            0.5,
            mean_frac > 0.5,
        ),
        Check::holds(
            "study/vaf_lowest_outboard_lag_torsion",
            &format!(
                "the lowest hinge VAF is at an outboard lag or a torsion hinge (measured: share \
                 of wind speeds where it is); lowest: {}",
                lowest.join("; ")
            ),
            "lowest (88–95 %) at outboard lag and torsion hinges (reference §4.2.1)",
            share,
            0.5,
            share >= 0.5,
        )
        .or_differs(
            "the lowest-VAF hinge is elsewhere at most wind speeds (listed in the claim); our \
             responses at scale 1 are more linear than the reference's (all hinges above 99 %), \
             so the ranking of the few lowest is decided by small differences.",
        ),
    ]
}

/// Checks 9 and 10: condition numbers, Nyquist.
fn conditioning_checks(s: &Study) -> Vec<Check> {
    let conds: Vec<f64> = s.points.iter().map(|p| p.condition_number).collect();
    let in_range = conds.iter().all(|c| (1e3..=1e6).contains(c));
    let max_c = conds.iter().copied().fold(0.0, f64::max);
    let f_max = s
        .points
        .iter()
        .flat_map(|p| p.identified.modal.modes.iter().map(|m| m.frequency_hz))
        .fold(0.0, f64::max);
    let nyquist = 0.5 / s.points[0].records[0].dt();
    vec![
        Check::holds(
            "study/condition_number",
            &format!(
                "condition number of the data matrix at each wind speed: {} (measured: the \
                 largest; pass: all within 1e3–1e6, one decade around the reference's range)",
                conds
                    .iter()
                    .map(|c| format!("{c:.2e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            "10⁴–10⁵ (reference §4.2, Fig. 3)",
            max_c,
            1e6,
            in_range,
        ),
        Check::holds(
            "study/below_nyquist",
            &format!(
                "highest identified frequency well below the Nyquist frequency {nyquist:.0} Hz \
                 (measured: f_max / f_Nyquist; pass below 0.5)"
            ),
            "81 Hz against 1,000 Hz = 0.081 (reference §4.2)",
            f_max / nyquist,
            0.5,
            f_max / nyquist < 0.5,
        ),
    ]
}

/// Check 13: identified = exact at a small amplitude; scale 1 reported.
fn small_amplitude_checks(
    setup: &Setup,
    base: &Study,
    run: &dyn Fn(&StudyOptions) -> Result<Study, rotorsid_aeroelastic::Error>,
) -> Vec<Check> {
    let (df1, dz1) = identified_vs_exact(base);
    let mut out = Vec::new();
    match run(&options(Wake::Frozen, setup.duration, 0.01)) {
        Ok(small) => {
            let (df, dz) = identified_vs_exact(&small);
            out.push(Check::holds(
                "study/small_amplitude_frequency",
                "at amplitude scale 0.01 (linear responses) identified frequencies of the first \
                 five modes equal the exact linearization at every wind speed (measured: max \
                 |Δf/f|)",
                "exact linearization (issue: 0.5 %)",
                df,
                5e-3,
                df <= 5e-3,
            ));
            out.push(Check::holds(
                "study/small_amplitude_damping",
                "at amplitude scale 0.01 identified damping ratios of the first five modes equal \
                 the exact ones at every wind speed (measured: max |Δζ|)",
                "exact linearization (issue: 0.005)",
                dz,
                5e-3,
                dz <= 5e-3,
            ));
        }
        Err(e) => out.push(failed(
            "study/small_amplitude",
            "the study at amplitude scale 0.01 runs",
            &e.to_string(),
        )),
    }
    out.push(Check::holds(
        "study/nonlinearity_error_scale_1",
        &format!(
            "REPORTED, not a criterion: at amplitude scale 1 the identified modes differ from the \
             exact ones by the method's non-linearity error; measured max |Δf/f| over the first \
             five modes (max |Δζ| = {dz1:.4}); it is largest for the heavily damped 1st flap mode"
        ),
        "the reference's sensitivity study (§4.2.3)",
        df1,
        f64::INFINITY,
        df1.is_finite() && dz1.is_finite(),
    ));
    out
}

/// Check 6: dynamic inflow with a as an added state; Fig. 5 into `figures`.
fn dynamic_inflow_checks(setup: &Setup, figures: &mut Vec<Figure>) -> Vec<Check> {
    let wake = Wake::DynamicInflow(DynamicInflowModel::PittPeters);
    let wind = 13.0;
    let with_a = options(wake, setup.duration, 1.0);
    let mut without = with_a.clone();
    without.inflow_state = false;
    let (a, b) = match (
        run_operating_point(&setup.blade, wind, &with_a, |_, _, _| {}),
        run_operating_point(&setup.blade, wind, &without, |_, _, _| {}),
    ) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => {
            return vec![failed(
                "study/dynamic_inflow",
                "the dynamic-inflow study runs",
                &e.to_string(),
            )];
        }
    };
    let mut out = Vec::new();
    match figures::induction_figure(&a) {
        Ok(f) => figures.push(f),
        Err(e) => out.push(figure_failed("induction", &e)),
    }
    let va = hinge_vaf(&a);
    let vb = hinge_vaf(&b);
    let gain = va.iter().zip(&vb).map(|(x, y)| x - y).collect::<Vec<_>>();
    let mean_gain = gain.iter().sum::<f64>() / gain.len() as f64;
    let max_gain = gain.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min_with = va.iter().copied().fold(f64::INFINITY, f64::min);
    let vaf_a = a
        .vaf_percent
        .iter()
        .find(|(n, _)| n == "a")
        .map_or(f64::NAN, |(_, v)| *v);
    out.extend([
        Check::holds(
            "study/inflow_state_raises_vaf",
            &format!(
                "with dynamic inflow at {wind} m/s, adding a as a state raises the hinge VAF \
                 (measured: mean gain [percentage points]; largest gain {max_gain:.3}, lowest \
                 hinge VAF with a {min_with:.2} %)"
            ),
            "raises the fit to about 99 %, +3 % on some responses (reference §4.2.2)",
            mean_gain,
            0.0,
            mean_gain > 0.0,
        )
        .or_differs(
            "in our model the hinge responses are fitted to above 99.8 % with or without a: \
             the Pitt–Peters inflow state with uniform induction moves little during a blade \
             decay (one blade of three drives the rotor-average induction), so leaving it out \
             costs no measurable fit. The identified a itself fits its record (next check).",
        ),
        Check::holds(
            "study/identified_induction_vaf",
            &format!(
                "the identified a fits its record at {wind} m/s (measured: VAF of a [%], pass \
                 ≥ 75 %)"
            ),
            "VAF about 75–90 % (reference §4.2.2, Fig. 5)",
            vaf_a,
            75.0,
            vaf_a >= 75.0,
        ),
    ]);
    out
}

/// Check 11: annular against uniform induction (exact linearization).
fn annular_checks(setup: &Setup) -> Vec<Check> {
    let mut ratios = Vec::new();
    for &w in &setup.winds {
        let z = |ind: InductionLayout| exact_flap_zeta(&setup.blade, w, ind);
        match (z(InductionLayout::Annular), z(InductionLayout::Uniform)) {
            (Ok(a), Ok(u)) => ratios.push(a / u),
            (Err(e), _) | (_, Err(e)) => {
                return vec![failed(
                    "study/annular_flap_damping",
                    "annular and uniform linearizations run",
                    &e.to_string(),
                )];
            }
        }
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    let all = ratios.iter().all(|r| *r > 1.0);
    vec![
        Check::holds(
            "study/annular_flap_damping",
            &format!(
                "annular induction gives higher 1st flap damping than uniform induction (exact, \
                 frozen wake; measured: mean ratio annular/uniform; per wind speed {} m/s: {})",
                fmt_list(&setup.winds, 0),
                fmt_list(&ratios, 3)
            ),
            "other tools' 40–70 % higher flap damping explained by their annular induction \
             (reference §4.3): ratio about 1.4–1.7",
            mean,
            1.0,
            all,
        )
        .or_differs(
            "annular induction raises our 1st flap damping by at most 1 % (ratios in the \
             claim), not 40–70 %. As the reference says, annular a is larger outboard than the \
             uniform a (13 m/s: 0.25–0.27 against 0.22), which lowers the outboard angle of attack \
             by only 0.4–0.5°; with our stand-in polars that raises the local lift slope by about \
             3 %. The reference's 40–70 % is a difference between whole tools (structure, polars, \
             wake), which the induction layout alone does not produce in our model \
             (docs/nm80-blade.md).",
        ),
    ]
}
