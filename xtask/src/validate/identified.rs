//! Trend checks on IDENTIFIED values (issue 13 item 5), beside the exact ones
//! of `study_checks`: the default excitation (one record along each of the
//! first five exact modes, `--excitation modes`) at amplitude scale 1, and
//! the acceptance: both catalogue blades identified within the
//! tolerances with a good verdict, the reference's single record flagged.

use rotorsid_aero::Wake;
use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aeroelastic::excitation::Excitation;
use rotorsid_aeroelastic::study::{Study, StudyOptions, run_study};
use rotorsid_ident::{QualityParams, Verdict};

use super::Check;
use super::sensitivity::REFERENCE_MODES;
use super::study_checks::{Setup, by_label, exact_index, failed, fmt_list, rated_wind};

/// The default (mode-shape) experiment with `wake` and at most `duration` [s]
/// per record.
fn modes_options(wake: Wake, duration: f64) -> StudyOptions {
    let mut o = StudyOptions::standard(wake);
    o.decay.duration = duration;
    o
}

/// Trend and acceptance checks on identified values.
pub(super) fn identified_checks(setup: &Setup) -> Vec<Check> {
    let o = modes_options(Wake::Frozen, setup.duration);
    let s = match run_study(&setup.blade, &setup.winds, &o, setup.threads, &|_| {}) {
        Ok(s) => s,
        Err(e) => {
            return vec![failed(
                "study/identified",
                "the frozen-wake study with the mode-shape excitation runs",
                &e.to_string(),
            )];
        }
    };
    let mut out = trend_checks(&s);
    out.push(dip_check(setup, &o));
    out.extend(acceptance_checks(setup));
    out
}

/// Mode order, frequency flatness and the lag damping sign, identified.
fn trend_checks(s: &Study) -> Vec<Check> {
    // order: the labels of the identified partners of the first five exact
    // modes, sorted by identified frequency, against the exact order
    let mut same = 0usize;
    let mut orders = Vec::new();
    for p in &s.points {
        let exact: Vec<&str> = p.exact_labels.iter().take(5).map(String::as_str).collect();
        let mut ident: Vec<(f64, &str)> = exact.iter().map(|l| (by_label(p, l).0, *l)).collect();
        ident.sort_by(|a, b| a.0.total_cmp(&b.0));
        let order: Vec<&str> = ident.iter().map(|v| v.1).collect();
        if order == exact && ident.iter().all(|v| v.0.is_finite()) {
            same += 1;
        }
        orders.push(format!("{} m/s: {}", p.wind_speed, order.join(", ")));
    }
    let n = s.points.len();
    let mut out = vec![Check::holds(
        "study/identified_mode_order",
        &format!(
            "with the default excitation (modes) at amplitude scale 1, the identified first five \
             modes come in the exact order at every wind speed (measured: number of wind speeds \
             of {n}); {}",
            orders.join("; ")
        ),
        "the exact order (study/mode_order; reference §4.3, Fig. 8)",
        same as f64,
        n as f64,
        same == n,
    )];
    // flatness: the same band criterion as the exact check
    let mut worst: f64 = 0.0;
    let mut bands = Vec::new();
    for label in REFERENCE_MODES {
        let v: Vec<f64> = s.points.iter().map(|p| by_label(p, label).0).collect();
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let band = 100.0 * (hi - lo) / (v.iter().sum::<f64>() / v.len() as f64);
        // a missing mode (NaN band) fails the check, whatever follows
        worst = if band.is_nan() || worst.is_nan() {
            f64::NAN
        } else {
            worst.max(band)
        };
        bands.push(format!("{label} {lo:.3}–{hi:.3} Hz ({band:.1} %)"));
    }
    out.push(Check::holds(
        "study/identified_frequencies_nearly_constant",
        &format!(
            "identified frequencies of the first five modes (default excitation, scale 1) are \
             nearly constant over the wind speeds (measured: largest band (max−min)/mean [%]): {}",
            bands.join("; ")
        ),
        "almost constant over 7–19 m/s (reference §4.3, Fig. 8); tolerance 10 %, as the exact \
         check",
        worst,
        10.0,
        worst <= 10.0,
    ));
    // lag damping: the identified sign is the exact sign wherever the exact
    // value is farther from zero than the damping tolerance (elsewhere the
    // sign is not resolved to the accuracy asked for, and not counted)
    let tol = QualityParams::standard();
    let mut agree = 0usize;
    let mut counted = 0usize;
    let mut zs = Vec::new();
    for p in &s.points {
        let zi = by_label(p, "1st lag").1;
        let ze = exact_index(p, "1st lag").map_or(f64::NAN, |e| p.exact_modes[e].damping_ratio);
        zs.push(format!(
            "{} m/s {:.3} ({:.3})",
            p.wind_speed,
            100.0 * zi,
            100.0 * ze
        ));
        if ze.abs() > tol.damping_tolerance_at(ze) || !ze.is_finite() {
            counted += 1;
            if zi.signum() == ze.signum() {
                agree += 1;
            }
        }
    }
    out.push(Check::holds(
        "study/identified_lag_damping_sign",
        &format!(
            "the identified 1st lag damping has the exact sign at every wind speed where the \
             exact |ζ| exceeds the damping tolerance 0.12 ζ + 0.002 (measured: wind speeds that \
             agree, of {counted} counted); identified ζ [%] (exact): {}",
            zs.join("; ")
        ),
        "small, around zero; slightly negative 13–19 m/s (reference §4.3; our exact sign: \
         study/lag_damping_negative_13_19)",
        agree as f64,
        counted as f64,
        agree == counted,
    ));
    out
}

/// The 1st flap damping dip at rated, identified: ζ at our rated wind speed
/// at least 5 % below the smaller of ζ at rated ± 3 m/s (the exact check's
/// criterion, study/flap_damping_dip_at_rated).
fn dip_check(setup: &Setup, o: &StudyOptions) -> Check {
    let id = "study/identified_flap_damping_dip_at_rated";
    let claim = "identified 1st flap damping dips at rated";
    let rated = match rated_wind(setup) {
        Ok(u) => u,
        Err(e) => return failed(id, claim, &e),
    };
    let winds = [rated - 3.0, rated, rated + 3.0];
    let s = match run_study(&setup.blade, &winds, o, setup.threads, &|_| {}) {
        Ok(s) => s,
        Err(e) => return failed(id, claim, &e.to_string()),
    };
    let zi: Vec<f64> = s.points.iter().map(|p| by_label(p, "1st flap").1).collect();
    let ze: Vec<f64> = s
        .points
        .iter()
        .map(|p| exact_index(p, "1st flap").map_or(f64::NAN, |e| p.exact_modes[e].damping_ratio))
        .collect();
    let depth = zi[1] / zi[0].min(zi[2]);
    Check::holds(
        id,
        &format!(
            "with the default excitation (frozen wake, scale 1), the identified 1st flap damping \
             at our rated {rated:.2} m/s is at least 5 % below the smaller of its values at \
             rated ∓ 3 m/s (measured: the ratio); identified ζ [%] at {} m/s: {} (exact: {})",
            fmt_list(&winds, 2),
            fmt_list(&zi.iter().map(|v| 100.0 * v).collect::<Vec<_>>(), 2),
            fmt_list(&ze.iter().map(|v| 100.0 * v).collect::<Vec<_>>(), 2)
        ),
        "a clear reduction at rated (reference §4.3, Fig. 9); the exact criterion of \
         study/flap_damping_dip_at_rated",
        depth,
        0.95,
        depth <= 0.95,
    )
}

/// Worst errors of one study's first five modes against the exact ones.
#[derive(Default)]
struct Errors {
    /// max |Δf/f|.
    df: f64,
    /// max |Δζ| / (0.12 ζ + 0.002).
    dz: f64,
    /// min MAC.
    mac: f64,
    /// Modes not good.
    not_good: usize,
    /// Modes outside a tolerance yet judged good.
    wrong_but_good: usize,
    /// Modes within every tolerance yet judged poor.
    right_but_poor: usize,
    /// Modes without a verdict.
    no_verdict: usize,
    /// The modes not judged good, with the verdict and its first reason.
    flagged: Vec<String>,
    /// Modes in all.
    n: usize,
    /// The worst mode's error in tolerances (the larger of f and ζ).
    score: f64,
    /// The worst mode in words.
    worst: String,
}

fn errors(studies: &[(&str, Study)]) -> Errors {
    let q = QualityParams::standard();
    let mut r = Errors {
        mac: 1.0,
        ..Errors::default()
    };
    for (blade, s) in studies {
        for p in &s.points {
            // fewer than five exact modes: the missing ones count as failed
            if p.exact_modes.len() < 5 {
                r.n += 5 - p.exact_modes.len();
                r.df = f64::INFINITY;
            }
            for e in 0..5.min(p.exact_modes.len()) {
                let ex = &p.exact_modes[e];
                r.n += 1;
                let (df, dz, mac) = match p.identified_for_exact(e) {
                    Some((m, mac)) => (
                        (m.frequency_hz / ex.frequency_hz - 1.0).abs(),
                        (m.damping_ratio - ex.damping_ratio).abs()
                            / q.damping_tolerance_at(ex.damping_ratio),
                        mac,
                    ),
                    None => (f64::INFINITY, f64::INFINITY, 0.0),
                };
                let verdict = p.quality_for_exact(e).map(|v| v.verdict);
                let good = verdict == Some(Verdict::Good);
                let within = df <= q.frequency_tolerance && dz <= 1.0 && mac >= q.min_reference_mac;
                r.not_good += usize::from(!good);
                r.wrong_but_good += usize::from(good && !within);
                r.right_but_poor += usize::from(within && verdict == Some(Verdict::Poor));
                r.no_verdict += usize::from(verdict.is_none());
                if let Some(v) = p.quality_for_exact(e).filter(|_| !good) {
                    r.flagged.push(format!(
                        "{blade} {} m/s {} {} ({})",
                        p.wind_speed,
                        p.exact_labels[e],
                        v.verdict.name(),
                        v.reasons.first().map_or("", String::as_str)
                    ));
                }
                let score = (df / q.frequency_tolerance).max(dz);
                if score > r.score {
                    r.score = score;
                    r.worst = format!("{blade} {} m/s {}", p.wind_speed, p.exact_labels[e]);
                }
                r.df = r.df.max(df);
                r.dz = r.dz.max(dz);
                r.mac = r.mac.min(mac);
            }
        }
    }
    r
}

/// Issue 13's acceptance: `rotorsid analyze`'s default experiment (dynamic
/// wake, uniform induction, modes excitation, scale 1) on the NM80-class
/// blade at 7, 13, 19 m/s and the NREL 5-MW at 8, 11.4, 16 m/s; then the
/// reference's single record at the same points, whose wrong modes must not
/// be judged good.
fn acceptance_checks(setup: &Setup) -> Vec<Check> {
    let wake = Wake::DynamicInflow(DynamicInflowModel::PittPeters);
    // the six points; `--quick` (CI) one per blade, at rated, where
    // the reference record fails worst
    let cases = if setup.duration < 40.0 {
        [("nm80", vec![13.0]), ("nrel5mw", vec![11.4])]
    } else {
        [
            ("nm80", vec![7.0, 13.0, 19.0]),
            ("nrel5mw", vec![8.0, 11.4, 16.0]),
        ]
    };
    let run = |excitation: Excitation| -> Result<Vec<(&'static str, Study)>, String> {
        let mut o = modes_options(wake, setup.duration);
        o.excitation = excitation;
        let mut v = Vec::new();
        for (name, winds) in &cases {
            let b = rotorsid_aeroelastic::catalogue::builtin_blade(name)
                .ok_or("no such blade")?
                .map_err(|e| e.to_string())?;
            let s = run_study(&b, winds, &o, setup.threads, &|_| {}).map_err(|e| e.to_string())?;
            v.push((*name, s));
        }
        Ok(v)
    };
    let claim = &format!(
        "NM80-class at {} m/s and NREL 5-MW at {} m/s (dynamic wake, uniform induction, \
         amplitude scale 1)",
        fmt_list(&cases[0].1, 1),
        fmt_list(&cases[1].1, 1)
    );
    let mut out = Vec::new();
    match run(Excitation::standard()) {
        Ok(v) => {
            let r = errors(&v);
            out.extend([
                Check::holds(
                    "study/identified_accuracy_frequency",
                    &format!(
                        "{claim}, default excitation: the first five modes' identified \
                         frequencies within 1.5 % of the exact (measured: max |Δf/f| over {} \
                         modes; worst in tolerances: {})",
                        r.n, r.worst
                    ),
                    "issue 13 acceptance: 1.5 %",
                    r.df,
                    0.015,
                    r.df <= 0.015,
                ),
                Check::holds(
                    "study/identified_accuracy_damping",
                    &format!(
                        "{claim}, default excitation: identified damping ratios within \
                         0.12 ζ + 0.002 of the exact (measured: max |Δζ| / (0.12 ζ + 0.002))"
                    ),
                    "issue 13 acceptance: at most 1",
                    r.dz,
                    1.0,
                    r.dz <= 1.0,
                ),
                Check::holds(
                    "study/identified_accuracy_mac",
                    &format!(
                        "{claim}, default excitation: MAC with the exact shape (measured: min)"
                    ),
                    "issue 13 acceptance: at least 0.9",
                    r.mac,
                    0.9,
                    r.mac >= 0.9,
                ),
                Check::holds(
                    "study/identified_verdicts",
                    &format!(
                        "{claim}, default excitation: every one of the {} modes carries a \
                         verdict (measured: modes without one); {} not good, {} of them poor \
                         though within the tolerances (a false alarm, listed, not hidden): {}",
                        r.n,
                        r.not_good,
                        r.right_but_poor,
                        if r.flagged.is_empty() {
                            "none".into()
                        } else {
                            r.flagged.join("; ")
                        }
                    ),
                    "issue 13 acceptance: every mode carries its verdict",
                    r.no_verdict as f64,
                    0.0,
                    r.no_verdict == 0,
                ),
            ]);
        }
        Err(e) => out.push(failed("study/identified_accuracy", claim, &e)),
    }
    match run(Excitation::Reference) {
        Ok(v) => {
            let r = errors(&v);
            out.push(Check::holds(
                "study/reference_excitation_flagged",
                &format!(
                    "{claim}, the reference's single record ({} s): no mode outside the \
                     tolerances is judged good, and some are flagged (measured: modes outside a \
                     tolerance yet good; {} of {} not good; worst |Δf/f| {:.1} % ({}), |Δζ| {:.1} \
                     tolerances, min MAC {:.2})",
                    setup.duration,
                    r.not_good,
                    r.n,
                    100.0 * r.df,
                    r.worst,
                    r.dz,
                    r.mac
                ),
                "issue 13 acceptance: a deliberately poor excitation is flagged rather than \
                 passed",
                r.wrong_but_good as f64,
                0.0,
                r.wrong_but_good == 0 && r.not_good > 0,
            ));
        }
        Err(e) => out.push(failed("study/reference_excitation_flagged", claim, &e)),
    }
    out
}
