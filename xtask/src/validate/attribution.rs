//! Issue 16's attribution study (`study/flap_damping_attribution*`): the
//! exact 1st-flap damping of the NM80-class blade at 7, 13 and 19 m/s over
//! wake {frozen, quasi-steady, dynamic} × induction {uniform, annular} ×
//! feedback {collective, single} × sections {quasi-steady, unsteady}, as a
//! table beside the reference's "40–70 % higher with annular induction",
//! and the lag and torsion damping with the unsteady terms in.

use std::fmt::Write as _;

use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aero::unsteady::Params;
use rotorsid_aero::{InductionFeedback, InductionLayout, Wake};
use rotorsid_aeroelastic::linear::{ExactMode, linearize};
use rotorsid_aeroelastic::steady::steady_state;
use rotorsid_aeroelastic::study::{StudyOptions, operating_model};
use rotorsid_aeroelastic::system::AeroelasticSystem;
use rotorsid_integrate::System;

use super::Check;
use super::study_checks::{Setup, failed, fmt_list};

/// The study's wind speeds [m/s] (every run, quick or full: exact
/// linearizations only, a few seconds).
const WINDS: [f64; 3] = [7.0, 13.0, 19.0];

/// The reference's band for the partners' 1st-flap damping over WOBBE's
/// (reference §4.3: "in the order of 40 %" for the 1st and 3rd flap mode,
/// 70 % for the 4th) as a ratio.
const BAND: (f64, f64) = (1.4, 1.7);

/// One modelling combination.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Case {
    wake: Wake,
    induction: InductionLayout,
    feedback: InductionFeedback,
    unsteady: bool,
}

impl Case {
    fn options(&self) -> StudyOptions {
        let mut o = StudyOptions::reference(self.wake);
        o.induction = self.induction;
        o.feedback = self.feedback;
        o.unsteady = self.unsteady.then(Params::jones);
        o
    }

    fn name(&self) -> String {
        let feedback = if self.wake == Wake::Frozen {
            "–".to_string()
        } else {
            self.feedback.name().to_string()
        };
        format!(
            "{} | {} | {} | {}",
            if self.unsteady {
                "unsteady"
            } else {
                "quasi-steady"
            },
            self.induction.name(),
            self.wake.name(),
            feedback
        )
    }
}

const DYNAMIC: Wake = Wake::DynamicInflow(DynamicInflowModel::PittPeters);

/// Every case; the frozen wake once per induction and sections (the
/// feedback acts only through the induction's dynamics, so frozen ×
/// single is frozen × collective).
fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for unsteady in [false, true] {
        for induction in InductionLayout::ALL {
            for (wake, feedback) in [
                (Wake::Frozen, InductionFeedback::Collective),
                (Wake::QuasiSteady, InductionFeedback::Collective),
                (Wake::QuasiSteady, InductionFeedback::Single),
                (DYNAMIC, InductionFeedback::Collective),
                (DYNAMIC, InductionFeedback::Single),
            ] {
                out.push(Case {
                    wake,
                    induction,
                    feedback,
                    unsteady,
                });
            }
        }
    }
    out
}

/// The reference's own model (WOBBE, §4.1): uniform induction, Pitt–Peters
/// dynamic inflow driven by B × the blade's thrust, quasi-steady sections.
const WOBBE: Case = Case {
    wake: DYNAMIC,
    induction: InductionLayout::Uniform,
    feedback: InductionFeedback::Collective,
    unsteady: false,
};

/// Exact modes of `case` at `wind`, and the 1st flap's reduced frequency
/// k = ω c/(2W) at the section nearest 0.75 R and the spread of Re C_J(k)
/// over the sections outboard of 0.5 R (min, max).
struct Point {
    modes: Vec<ExactMode>,
    k75: f64,
    re_c_spread: (f64, f64),
}

fn point(setup: &Setup, case: &Case, wind: f64) -> anyhow::Result<Point> {
    let o = case.options();
    let m = operating_model(&setup.blade, wind, &o)?;
    let st = steady_state(&m, &o.steady)?;
    let lin = linearize(&m, &st)?;
    let flap = lin
        .modes
        .iter()
        .find(|m| m.label == "1st flap")
        .ok_or_else(|| anyhow::anyhow!("no 1st flap mode at {wind} m/s ({})", case.name()))?;
    let omega = 2.0 * std::f64::consts::PI * flap.frequency_hz;
    let mut sys = AeroelasticSystem::from_steady(&m, &st);
    let mut dx = vec![0.0; m.state_dim()];
    sys.derivative(0.0, &st.x, &mut dx);
    let k_at =
        |i: usize| omega * m.aero.sections()[i].chord / (2.0 * sys.aero.sections[i].relative_speed);
    let jones = Params::jones();
    let mut spread = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, s) in m.aero.sections().iter().enumerate() {
        if s.radius >= 0.5 * m.aero.tip_radius() {
            let re = jones.transfer(k_at(i)).0;
            spread = (spread.0.min(re), spread.1.max(re));
        }
    }
    Ok(Point {
        k75: k_at(m.section_near(0.75)),
        modes: lin.modes,
        re_c_spread: spread,
    })
}

fn zeta(p: &Point, label: &str) -> f64 {
    p.modes
        .iter()
        .find(|m| m.label == label)
        .map_or(f64::NAN, |m| m.damping_ratio)
}

/// The attribution checks and their tables.
pub(super) fn attribution_checks(setup: &Setup, tables: &mut Vec<String>) -> Vec<Check> {
    let all = cases();
    let mut points: Vec<Vec<Point>> = Vec::new();
    for case in &all {
        let mut row = Vec::new();
        for &w in &WINDS {
            match point(setup, case, w) {
                Ok(p) => row.push(p),
                Err(e) => {
                    return vec![failed(
                        "study/flap_damping_attribution",
                        "every combination linearizes",
                        &e.to_string(),
                    )];
                }
            }
        }
        points.push(row);
    }
    let find = |c: &Case| all.iter().position(|x| x == c).expect("case in the grid");
    let flap = |c: &Case| -> Vec<f64> {
        points[find(c)]
            .iter()
            .map(|p| zeta(p, "1st flap"))
            .collect()
    };
    let base = flap(&WOBBE);
    tables.push(table(&all, &points, &base));
    tables.push(lag_torsion_table(&all, &points));
    let mut out = Vec::new();
    let case = |wake, induction, feedback, unsteady| Case {
        wake,
        induction,
        feedback,
        unsteady,
    };
    use InductionFeedback::{Collective, Single};
    use InductionLayout::{Annular, Uniform};
    // (1) the reference's explanation: the induction layout alone
    let mut layout = Vec::new();
    for unsteady in [false, true] {
        for (wake, fb) in [
            (Wake::Frozen, Collective),
            (DYNAMIC, Collective),
            (DYNAMIC, Single),
        ] {
            let a = flap(&case(wake, Annular, fb, unsteady));
            let u = flap(&case(wake, Uniform, fb, unsteady));
            layout.extend(a.iter().zip(&u).map(|(a, u)| a / u));
        }
    }
    let max_layout = layout.iter().fold(0.0_f64, |m, r| m.max(*r));
    out.push(
        Check::holds(
            "study/flap_damping_attribution_layout",
            &format!(
                "annular over uniform induction alone, the wake held (frozen, or dynamic inflow \
                 with either feedback; either sections), raises the 1st flap damping by the \
                 reference's 40–70 % (measured: the largest ratio of {} at 7, 13, 19 m/s)",
                layout.len()
            ),
            "reference §4.3: other tools' 1st flap damping about 40 % higher, attributed to \
             their annular induction (ratio 1.4–1.7)",
            max_layout,
            BAND.0,
            max_layout >= BAND.0,
        )
        .or_differs(
            "with the wake held, annular induction changes our 1st flap damping by at most \
             1–2 % (table \"Attribution of the 1st flap damping\"): the layout alone does not \
             make the reference's 40 %.",
        ),
    );
    // (2) the combination that does: annular induction, frozen wake against
    // the quasi-steady wake with collective feedback
    let frozen = flap(&case(Wake::Frozen, Annular, Collective, false));
    let qs = flap(&case(Wake::QuasiSteady, Annular, Collective, false));
    let ratios: Vec<f64> = frozen.iter().zip(&qs).map(|(f, q)| f / q).collect();
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    out.push(Check::holds(
        "study/flap_damping_attribution_wake",
        &format!(
            "the reference's ratio is the wake model's: annular induction, 1st flap damping \
             with the induction held over a flap cycle (frozen) over the quasi-steady wake \
             with collective feedback (quasi-steady sections), mean over 7, 13, 19 m/s \
             (per wind speed: {})",
            fmt_list(&ratios, 3)
        ),
        "reference §4.3: about 40 % higher (ratio 1.4–1.7)",
        mean,
        BAND.1 - BAND.0,
        (BAND.0..=BAND.1).contains(&mean),
    ));
    // (3) single feedback lies between frozen and collective everywhere
    let mut outside = 0usize;
    let mut n_single = 0usize;
    for c in all.iter().filter(|c| c.feedback == Single) {
        let s = flap(c);
        let col = flap(&Case {
            feedback: Collective,
            ..*c
        });
        let fr = flap(&Case {
            wake: Wake::Frozen,
            feedback: Collective,
            ..*c
        });
        for k in 0..WINDS.len() {
            n_single += 1;
            if (s[k] - fr[k]) * (s[k] - col[k]) > 0.0 {
                outside += 1;
            }
        }
    }
    out.push(Check::holds(
        "study/flap_damping_attribution_feedback",
        &format!(
            "single feedback (only the decaying blade's load change drives the induction, the \
             reference's isolated-blade decay) gives a 1st flap damping between the frozen \
             wake's and collective feedback's (measured: points outside, of {n_single})"
        ),
        "exact linearization: single feeds back 1/B of collective's induction change \
         (crates/rotorsid-aeroelastic/tests/unsteady.rs)",
        outside as f64,
        0.0,
        outside == 0,
    ));
    // (4) unsteady sections: the flap damping falls by Re C(k)
    let qsf = &points[find(&case(Wake::Frozen, Uniform, Collective, false))];
    let usf = &points[find(&case(Wake::Frozen, Uniform, Collective, true))];
    let jones = Params::jones();
    let mut worst = 0.0_f64;
    let mut slack = f64::INFINITY;
    let mut rows = Vec::new();
    for (q, u) in qsf.iter().zip(usf) {
        let ratio = zeta(u, "1st flap") / zeta(q, "1st flap");
        let re = jones.transfer(q.k75).0;
        let half = 0.5 * (q.re_c_spread.1 - q.re_c_spread.0);
        worst = worst.max((ratio - re).abs());
        slack = slack.min(half - (ratio - re).abs());
        rows.push(format!(
            "{ratio:.3} vs {re:.3} (k = {:.3}, ±{half:.3})",
            q.k75
        ));
    }
    out.push(Check::holds(
        "study/flap_damping_attribution_unsteady",
        &format!(
            "unsteady sections lower the 1st flap damping (frozen wake, uniform induction) by \
             the lift deficiency Re C_J(k) at the mode's reduced frequency at 0.75 R, within \
             half the spread of Re C_J over the sections outboard of 0.5 R (measured: the \
             largest |ζ_unsteady/ζ_qs − Re C_J(k₀.₇₅)|; 7, 13, 19 m/s: {})",
            rows.join("; ")
        ),
        "Theodorsen: the circulatory lift of plunge is C(k) times the quasi-steady one",
        worst,
        worst + slack.max(0.0),
        slack >= 0.0,
    ));
    out
}

/// The Markdown table of the 1st flap damping over every case.
fn table(all: &[Case], points: &[Vec<Point>], base: &[f64]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "## Attribution of the 1st flap damping (issue 16)\n\n\
         Exact 1st flap damping ratio ζ [%] of the NM80-class blade (exact linearization, \
         Pitt–Peters dynamic inflow, no structural damping), and its ratio to the reference's \
         own model (WOBBE, §4.1: uniform induction, dynamic inflow driven by B × the blade's \
         thrust, quasi-steady sections; marked ★). The reference (§4.3) finds the other \
         partners' 1st flap damping \"in the order of 40 %\" higher (70 % for the 4th flap \
         mode) and attributes it to their annular induction. Feedback: what drives the \
         induction (`collective` B × this blade's loads, `single` only its load change, the \
         reference's isolated-blade decay); the frozen wake has none.\n"
    );
    let _ = writeln!(
        s,
        "| sections | induction | wake | feedback | ζ 7 m/s | ζ 13 m/s | ζ 19 m/s | ratio to ★ (7, 13, 19 m/s) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for (c, row) in all.iter().zip(points) {
        let z: Vec<f64> = row.iter().map(|p| zeta(p, "1st flap")).collect();
        let r: Vec<f64> = z.iter().zip(base).map(|(a, b)| a / b).collect();
        let star = if *c == WOBBE { " ★" } else { "" };
        let _ = writeln!(
            s,
            "| {}{star} | {:.2} | {:.2} | {:.2} | {} |",
            c.name(),
            100.0 * z[0],
            100.0 * z[1],
            100.0 * z[2],
            fmt_list(&r, 3)
        );
    }
    let _ = writeln!(
        s,
        "\nNo combination that keeps the reference's own difference (uniform against annular \
         induction, the same wake) reaches its 40 % (`study/flap_damping_attribution_layout`). \
         Ratios of the reference's size appear only between the wake models: between a wake \
         that holds the induction over the ≈ 1 s flap period (frozen, or Pitt–Peters dynamic \
         inflow, whose time constant 0.42 R/(V(1 − 2a)) is several flap periods here) and the \
         quasi-steady wake, whose induction follows the blade's thrust at once and takes back \
         part of the lift change; with annular induction and collective feedback, frozen over \
         quasi-steady lies in the reference's band on the mean over 7, 13 and 19 m/s \
         (`study/flap_damping_attribution_wake`). Single feedback, the isolated blade's \
         physics, shrinks the quasi-steady wake's effect, and unsteady sections lower every \
         flap damping by the lift deficiency Re C(k) (`study/flap_damping_attribution_unsteady`). \
         The reference's 40 % is therefore best read as a wake-model difference (a code whose \
         induction responds within the flap cycle, against a frozen or slow dynamic wake), not \
         an induction-layout one.\n"
    );
    s
}

/// The lag and torsion damping with and without the unsteady terms
/// (frozen wake, uniform induction): the notes of docs/nm80-blade.md.
fn lag_torsion_table(all: &[Case], points: &[Vec<Point>]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "## Lag and torsion damping with unsteady sections (issue 16)\n\n\
         Exact damping ratio ζ [%], frozen wake, uniform induction, quasi-steady sections \
         (qs) against unsteady attached flow (us: Jones lag, 3/4-chord pitch-rate downwash, \
         non-circulatory pitch-rate terms).\n"
    );
    let labels = ["1st lag", "2nd lag", "1st torsion", "2nd torsion"];
    let _ = write!(s, "| U [m/s] |");
    for l in labels {
        let _ = write!(s, " {l} qs | {l} us |");
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "|---|{}", "---|---|".repeat(labels.len()));
    let pick = |unsteady| {
        let c = Case {
            wake: Wake::Frozen,
            induction: InductionLayout::Uniform,
            feedback: InductionFeedback::Collective,
            unsteady,
        };
        &points[all.iter().position(|x| *x == c).expect("case")]
    };
    let (q, u) = (pick(false), pick(true));
    for (k, w) in WINDS.iter().enumerate() {
        let _ = write!(s, "| {w} |");
        for l in labels {
            let _ = write!(
                s,
                " {:.3} | {:.3} |",
                100.0 * zeta(&q[k], l),
                100.0 * zeta(&u[k], l)
            );
        }
        let _ = writeln!(s);
    }
    s
}
