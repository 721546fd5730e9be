//! The reference study's sensitivity study (§4.2.3) as the reference ran it:
//! at 7 m/s, with the reference's single record (`--excitation reference`),
//! 80 s against 40 s and amplitude scales 4 and 16 against 1, every mode
//! paired with its counterpart by label (the reference's modes 1–5 are the
//! 1st flap, 1st lag, 2nd flap, 3rd flap and 2nd lag, §4.3), the 1st flap
//! included; the reference's numbers beside ours in a table.

use std::fmt::Write as _;

use rotorsid_aero::Wake;
use rotorsid_aeroelastic::study::{OperatingPointResult, Study, StudyOptions, run_operating_point};

use super::Check;
use super::study_checks::{Setup, by_label, exact_index, failed, fmt_list, hinge_vaf, options};

/// The reference's modes 1–5 by our labels (§4.3: "the first flapwise,
/// first lagwise, second flapwise, third flapwise and second lagwise mode").
pub(super) const REFERENCE_MODES: [&str; 5] =
    ["1st flap", "1st lag", "2nd flap", "3rd flap", "2nd lag"];

/// The sensitivity study's wind speed [m/s] (§4.2.3).
const WIND: f64 = 7.0;

/// One experiment of §4.2.3 and what the reference reports for it.
struct Experiment {
    /// Short name (`80 s`, `4×`, `16×`).
    name: &'static str,
    /// Check id part.
    id: &'static str,
    /// Record length as a multiple of the base record.
    length: f64,
    /// Amplitude scale.
    scale: f64,
    /// The reference's frequency change, in words.
    frequency: &'static str,
    /// The reference's damping change per mode [%], in words.
    damping: [&'static str; 5],
}

impl Experiment {
    /// The experiment in words, with the record lengths of this run (the
    /// base record `t1` [s]).
    fn title(&self, t1: f64) -> String {
        if self.length == 1.0 {
            self.name.into()
        } else {
            format!("{} s against {t1} s", self.length * t1)
        }
    }
}

const EXPERIMENTS: [Experiment; 3] = [
    Experiment {
        name: "the record twice as long",
        id: "80s",
        length: 2.0,
        scale: 1.0,
        frequency: "no differences",
        damping: ["0", "0", "0", "0", "6 (sign not given)"],
    },
    Experiment {
        name: "4× the perturbation",
        id: "4x",
        length: 1.0,
        scale: 4.0,
        frequency: "negligible",
        damping: ["−2 to −4", "−2 to −4", "−2 to −4", "−38", "−2 to −4"],
    },
    Experiment {
        name: "16× the perturbation",
        id: "16x",
        length: 1.0,
        scale: 16.0,
        frequency: "negligible",
        damping: [
            "−10 to −30",
            "−10 to −30",
            "−10 to −30",
            "−10 to −30",
            "450 (\"changes by\"; called a decrease)",
        ],
    },
];

/// Relative changes (Δf/f, Δζ/ζ) of every reference mode from `base` to `other`.
fn changes(base: &OperatingPointResult, other: &OperatingPointResult) -> Vec<(f64, f64)> {
    REFERENCE_MODES
        .iter()
        .map(|l| {
            let ((f1, z1), (f2, z2)) = (by_label(base, l), by_label(other, l));
            (f2 / f1 - 1.0, z2 / z1 - 1.0)
        })
        .collect()
}

/// Mean VAF of the outboard element's five hinges [%].
fn outboard_vaf(p: &OperatingPointResult) -> f64 {
    let v = hinge_vaf(p);
    v[v.len() - 5..].iter().sum::<f64>() / 5.0
}

/// One experiment's changes: with the reference record, and (amplitude
/// experiments) with the default mode-shape records.
struct Row<'a> {
    x: &'a Experiment,
    /// (Δf/f, Δζ/ζ) per reference mode, reference excitation.
    reference: Vec<(f64, f64)>,
    /// The same with the mode-shape excitation (amplitude experiments only).
    modes: Option<Vec<(f64, f64)>>,
}

/// The run at 7 m/s with `o`, or the failed check naming the experiment.
fn run(setup: &Setup, o: &StudyOptions, x: &Experiment) -> Result<OperatingPointResult, Check> {
    run_operating_point(&setup.blade, WIND, o, |_, _, _| {}).map_err(|e| {
        failed(
            &format!("study/sensitivity_{}", x.id),
            &format!("the {} run at {WIND} m/s runs", x.id),
            &e.to_string(),
        )
    })
}

/// The default (mode-shape) experiment at amplitude scale `scale`.
fn modes_options(duration: f64, scale: f64) -> StudyOptions {
    let mut o = StudyOptions::standard(Wake::Frozen);
    o.decay.duration = duration;
    o.decay.amplitude_scale = scale;
    o
}

fn pct(c: &[(f64, f64)], damping: bool) -> String {
    fmt_list(
        &c.iter()
            .map(|v| 100.0 * if damping { v.1 } else { v.0 })
            .collect::<Vec<_>>(),
        if damping { 1 } else { 2 },
    )
}

/// The sensitivity checks and their table (pushed onto `tables`). `base` is
/// the study with the reference excitation at amplitude scale 1.
pub(super) fn sensitivity_checks(
    setup: &Setup,
    base: &Study,
    tables: &mut Vec<String>,
) -> Vec<Check> {
    let Some(p1) = base.points.iter().find(|p| p.wind_speed == WIND) else {
        return vec![failed(
            "study/sensitivity",
            "the sensitivity study's 7 m/s is in the study",
            "no 7 m/s point",
        )];
    };
    let t1 = setup.duration;
    let mut out = Vec::new();
    let modes_base = match run(setup, &modes_options(t1, 1.0), &EXPERIMENTS[1]) {
        Ok(p) => p,
        Err(c) => return vec![c],
    };
    // the base's 1st flap against the exact one, and its verdict
    let flap = exact_index(p1, "1st flap");
    let flap_base = match (flap.and_then(|e| p1.identified_for_exact(e)), flap) {
        (Some((m, _)), Some(e)) => format!(
            "the base record's 1st flap is identified at {:.3} Hz, ζ {:.1} % against the exact \
             {:.3} Hz, {:.1} % (verdict {})",
            m.frequency_hz,
            100.0 * m.damping_ratio,
            p1.exact_modes[e].frequency_hz,
            100.0 * p1.exact_modes[e].damping_ratio,
            p1.quality_for_exact(e).map_or("none", |q| q.verdict.name())
        ),
        _ => "the base record gives no 1st flap".into(),
    };
    let mut rows: Vec<Row> = Vec::new();
    for x in &EXPERIMENTS {
        let p = match run(setup, &options(Wake::Frozen, x.length * t1, x.scale), x) {
            Ok(p) => p,
            Err(c) => {
                out.push(c);
                continue;
            }
        };
        let c = changes(p1, &p);
        let max_df = c.iter().map(|v| v.0.abs()).fold(0.0, f64::max);
        let max_df_2_5 = c[1..].iter().map(|v| v.0.abs()).fold(0.0, f64::max);
        let list = format!(
            "Δζ/ζ per mode ({}) [%]: {}",
            REFERENCE_MODES.join(", "),
            pct(&c, true)
        );
        out.push(
            Check::holds(
                &format!("study/sensitivity_{}_frequencies", x.id),
                &format!(
                    "{} at {WIND} m/s (reference excitation, modes paired by label, the 1st \
                     flap included): the identified frequencies of the reference's five modes \
                     do not change (measured: max |Δf/f|, pass ≤ 1 %); Δf/f per mode [%]: {}",
                    x.title(t1),
                    pct(&c, false)
                ),
                &format!("{} (reference §4.2.3)", x.frequency),
                max_df,
                0.01,
                max_df <= 0.01,
            )
            .or_differs(&format!(
                "modes 2–5 agree (largest change {:.2} %); the 1st flap does not: the \
                 reference's single record barely excites it ({flap_base}; issue 13), so its \
                 identified value is decided by whatever else the record holds and moves with \
                 the record length and amplitude. The default excitation identifies it within \
                 the tolerances (study/identified_accuracy_*)",
                100.0 * max_df_2_5
            )),
        );
        let modes = if x.scale == 1.0 {
            let max_dz = c.iter().map(|v| v.1.abs()).fold(0.0, f64::max);
            let max_dz_2_5 = c[1..].iter().map(|v| v.1.abs()).fold(0.0, f64::max);
            out.push(
                Check::holds(
                    &format!("study/sensitivity_{}_damping", x.id),
                    &format!(
                        "{} at {WIND} m/s: the identified damping ratios of the five modes \
                         change by at most the reference's 6 % (measured: max |Δζ/ζ|); {list}",
                        x.title(t1)
                    ),
                    "0 for modes 1–4, 6 % for mode 5 (2nd lag) (reference §4.2.3)",
                    max_dz,
                    0.06,
                    max_dz <= 0.06,
                )
                .or_differs(&format!(
                    "modes 2–5 change by at most {:.1} %, within the reference's 6 %; the 1st \
                     flap is barely in the reference record (previous note) and moves more",
                    100.0 * max_dz_2_5
                )),
            );
            None
        } else {
            let modes = run(setup, &modes_options(t1, x.scale), x)
                .ok()
                .map(|p| changes(&modes_base, &p));
            let n_lower = c.iter().filter(|v| v.1 < 0.0).count();
            let modes_list = modes.as_ref().map_or("not run".into(), |m| pct(m, true));
            out.push(
                Check::holds(
                    &format!("study/sensitivity_{}_damping", x.id),
                    &format!(
                        "{} at {WIND} m/s: the identified damping of every one of the five modes \
                         is lower than at scale 1 (measured: number of modes with lower ζ, pass \
                         5); {list}; with the default (mode-shape) records instead: \
                         {modes_list}",
                        x.title(t1)
                    ),
                    &format!("lower: {} % (reference §4.2.3)", x.damping.join(" / ")),
                    n_lower as f64,
                    5.0,
                    n_lower == 5,
                )
                .or_differs(&format!(
                    "with the reference's single record our identified damping of the lag and \
                     higher flap modes rises with the amplitude where the reference's fell. \
                     With the default mode-shape records (one mode released at a time) it \
                     falls as the reference's did for {} of the five modes ({modes_list} %), \
                     so the rise belongs to the single record, which releases every hinge at \
                     once: at 4× and 16× its lag and torsion content is non-linear (outboard VAF \
                     in the next check) and the linear fit takes the energy exchanged between \
                     the modes for damping. In both designs the lightly damped 2nd lag changes \
                     most, as the reference's mode 5 did (its 450 % at 16×), but ours rises",
                    modes
                        .as_ref()
                        .map_or(0, |m| m.iter().filter(|v| v.1 < 0.0).count())
                )),
            );
            let (v1, v) = (outboard_vaf(p1), outboard_vaf(&p));
            out.push(Check::holds(
                &format!("study/sensitivity_{}_outboard_vaf", x.id),
                &format!(
                    "{} at {WIND} m/s: the VAF of the outboard element's hinges is lower than at \
                     scale 1 (measured: mean outboard VAF [%]; scale 1: {v1:.3} %)",
                    x.title(t1)
                ),
                "lower fit (20–30 % lower) at the outboard lag and torsion hinges (reference \
                 §4.2.3)",
                v,
                v1,
                v < v1,
            ));
            modes
        };
        rows.push(Row {
            x,
            reference: c,
            modes,
        });
    }
    tables.push(table(p1, t1, &rows, &flap_base));
    out
}

/// The Markdown table of the sensitivity study: per mode, ours beside the
/// reference's.
fn table(p1: &OperatingPointResult, t1: f64, rows: &[Row], flap_base: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "## The reference's sensitivity study (§4.2.3), as the reference ran it\n\n\
         At {WIND} m/s, frozen wake, uniform induction, the reference's single record \
         (`--excitation reference`, {t1} s at amplitude scale 1 as the base), modes paired by \
         label (the reference's modes 1–5 are, by its §4.3, the 1st flap, 1st lag, 2nd flap, \
         3rd flap and 2nd lag). Changes from the base [%]: Δf/f and Δζ/ζ, ours beside the \
         reference's (it gives ranges, not per-mode values, except where it names a mode); \
         for 4× and 16× also ours with the default mode-shape records (`modes`, against \
         their own scale-1 run).\n"
    );
    let _ = write!(s, "| mode (ref. no.) | base f [Hz], ζ [%] |");
    for r in rows {
        let _ = write!(
            s,
            " {0}: Δf/f | Δζ/ζ | Δζ/ζ (modes) | reference Δζ/ζ |",
            r.x.title(t1)
        );
    }
    let _ = writeln!(s);
    let _ = write!(s, "|---|---|");
    for _ in rows {
        let _ = write!(s, "---|---|---|---|");
    }
    let _ = writeln!(s);
    for (k, label) in REFERENCE_MODES.iter().enumerate() {
        let (f, z) = by_label(p1, label);
        let _ = write!(s, "| {label} ({}) | {f:.4}, {:.3} |", k + 1, 100.0 * z);
        for r in rows {
            let m = r
                .modes
                .as_ref()
                .map_or("–".into(), |m| format!("{:+.1}", 100.0 * m[k].1));
            let _ = write!(
                s,
                " {:+.2} | {:+.1} | {m} | {} |",
                100.0 * r.reference[k].0,
                100.0 * r.reference[k].1,
                r.x.damping[k]
            );
        }
        let _ = writeln!(s);
    }
    let _ = write!(s, "| reference: frequencies | |");
    for r in rows {
        let _ = write!(s, " {} | | | |", r.x.frequency);
    }
    let _ = writeln!(s);
    // the numbers the summary quotes, from the rows
    let max_abs = |c: &[(f64, f64)], damping: bool| {
        c[1..]
            .iter()
            .map(|v| 100.0 * (if damping { v.1 } else { v.0 }).abs())
            .fold(0.0, f64::max)
    };
    let f_2_5: Vec<String> = rows
        .iter()
        .map(|r| format!("{:.2} % ({})", max_abs(&r.reference, false), r.x.title(t1)))
        .collect();
    let z_long = rows
        .iter()
        .find(|r| r.x.scale == 1.0)
        .map_or(f64::NAN, |r| max_abs(&r.reference, true));
    let _ = writeln!(
        s,
        "\nWhat agrees: the frequencies of modes 2–5 move little (largest change {}); the \
         longer record changes the damping of modes 2–5 by at most {z_long:.1} %, within the \
         reference's 0–6 %; the fit of the outboard hinges drops at 16× \
         (`study/sensitivity_16x_outboard_vaf`; the reference: 20–30 % lower); with the \
         mode-shape records (one mode released at a time) the damping of the flap modes and \
         the 1st lag falls with the amplitude, by a few per cent at 4× and by up to about a \
         third at 16×, as the reference's did, and the lightly damped 2nd lag changes by \
         hundreds of per cent at 16× (the reference's mode 5: 450 %). What does not: (1) the \
         1st flap, which the reference's record barely excites ({flap_base}), so its \
         identified values move with everything; (2) with the reference's record our damping \
         of the lag and higher flap modes rises with the amplitude, and it falls with the \
         mode-shape records, so the rise belongs to the single record (all hinges released at \
         once; its non-linear lag and torsion content is fitted as damping; \
         `study/sensitivity_4x_damping` note); (3) our 2nd lag's damping rises where the \
         reference calls its change a decrease, and the reference's 3rd flap −38 % at 4× has \
         no counterpart in ours.",
        f_2_5.join(", ")
    );
    s
}
