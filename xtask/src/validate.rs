//! `cargo xtask validate [--quick]`: every experiment of the reference study
//! and every exact cross-check, as a list of [`Check`]s written to
//! `target/validation/report.json` and rendered as `docs/validation.md`,
//! with the reference study's figures redrawn from the run's data as SVG in
//! `docs/validation/` ([`figures`]) and linked from the checks they illustrate.
//!
//! A check states a claim, the reference value it is judged against (a
//! published number, an analytic answer or an independent algorithm), what we
//! measured, the tolerance and the verdict. The command exits non-zero when any
//! check fails. `--quick` uses shorter records and fewer operating points so
//! that it runs in CI; it writes its page and figures under
//! `target/validation/quick/`, never over the committed `docs/` ([`page_dir`]).

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use rotorsid_capture::write_atomic;
use serde::Serialize;

use rotorsid_integrate::{Rk4Params, Rk4Work, System, rk4_integrate};

mod aero_checks;
mod attribution;
pub mod figures;
mod identified;
mod sensitivity;
mod study_checks;

use figures::Figure;

/// One validated claim.
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    /// Stable identifier, e.g. `integrate/rk4_order`.
    pub id: String,
    /// What is claimed, in words.
    pub claim: String,
    /// The reference it is judged against (value and source).
    pub reference: String,
    /// What we measured.
    pub measured: f64,
    /// The allowed deviation (same units as `measured`), as applied by `pass`.
    pub tolerance: f64,
    /// The verdict.
    pub pass: bool,
    /// Where our physics gives another result than the reference study: why
    /// (docs/validation.md prints it). Such a check has `pass: false` and is
    /// reported as a documented difference, not as a failure of the code.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub differs: Option<String>,
}

impl Check {
    /// A check that `measured` is within `tolerance` of `expected`.
    pub fn near(
        id: &str,
        claim: &str,
        reference: &str,
        expected: f64,
        measured: f64,
        tolerance: f64,
    ) -> Self {
        let pass = (measured - expected).abs() <= tolerance;
        Self::holds(id, claim, reference, measured, tolerance, pass)
    }

    /// A check whose verdict is a stated condition on `measured`.
    pub fn holds(
        id: &str,
        claim: &str,
        reference: &str,
        measured: f64,
        tolerance: f64,
        pass: bool,
    ) -> Self {
        Check {
            id: id.into(),
            claim: claim.into(),
            reference: reference.into(),
            measured,
            tolerance,
            pass: pass && measured.is_finite(),
            differs: None,
        }
    }

    /// Mark a failing check as a documented difference from the reference
    /// (no effect on a passing check).
    pub fn or_differs(mut self, why: &str) -> Self {
        if !self.pass {
            self.differs = Some(why.into());
        }
        self
    }

    /// Failed without a documented difference.
    pub fn failed(&self) -> bool {
        !self.pass && self.differs.is_none()
    }
}

/// The whole report.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Whether this was a `--quick` run.
    pub quick: bool,
    /// Every check, in run order.
    pub checks: Vec<Check>,
    /// The figures (written to `docs/validation/`, not to report.json).
    #[serde(skip)]
    pub figures: Vec<Figure>,
    /// Further Markdown sections of docs/validation.md (tables of the
    /// reference's numbers beside ours), in run order.
    #[serde(skip)]
    pub tables: Vec<String>,
}

/// Options of a validation run.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    /// Shorter records and fewer operating points (CI).
    pub quick: bool,
}

/// Run every check.
pub fn run_checks(opts: Options) -> Report {
    let mut figures = Vec::new();
    let mut tables = Vec::new();
    let mut checks = vec![rk4_order()];
    checks.extend(beam_checks());
    checks.extend(flaplag_checks(&mut figures));
    checks.extend(aero_checks::aero_checks());
    checks.extend(study_checks::study_checks(
        opts.quick,
        &mut figures,
        &mut tables,
    ));
    Report {
        quick: opts.quick,
        checks,
        figures,
        tables,
    }
}

/// RK4's observed order on q̈ + 4q = cos t (exact solution known) by step halving.
fn rk4_order() -> Check {
    struct Forced;
    impl System for Forced {
        fn dim(&self) -> usize {
            2
        }
        fn derivative(&mut self, t: f64, x: &[f64], d: &mut [f64]) {
            d[0] = x[1];
            d[1] = -4.0 * x[0] + t.cos();
        }
    }
    let t_end: f64 = 2.0;
    let exact = 2.0 / 3.0 * (2.0 * t_end).cos() + t_end.cos() / 3.0;
    let err = |n: usize| {
        let mut x = [1.0, 0.0];
        let mut w = Rk4Work::new(2);
        let p = Rk4Params {
            dt: t_end / n as f64,
            n_steps: n,
            observe_every: n,
            bound: None,
        };
        rk4_integrate(&mut Forced, &mut w, &p, 0.0, &mut x, |_, _, _, _| {}).expect("bounded run");
        (x[0] - exact).abs()
    };
    let order = (err(80) / err(160)).log2();
    Check::near(
        "integrate/rk4_order",
        "fixed-step RK4 converges with order 4 (step halving)",
        "4 (classical RK4)",
        4.0,
        order,
        0.1,
    )
}

/// Check 14: the super-element beam benchmarks with the reference study's
/// 3 elements (15 DOF): the non-rotating uniform cantilever against
/// Euler–Bernoulli, and the rotating one against the published table.
fn beam_checks() -> Vec<Check> {
    use nalgebra::Vector3;
    use rotorsid_multibody::superelement::{
        SuperelementParams, superelement_beam, uniform_stations,
    };
    use rotorsid_multibody::{Data, Hub, LinearizeParams, linearize, modes};

    // Uniform unit beam (m = EI = GJ = L = 1), clamped at the hub centre; its
    // flap frequencies [rad/s], from the flap block of the linearization
    // (flap decouples from lag and torsion at the straight equilibrium).
    let flap_frequencies = |speed: f64| -> Vec<f64> {
        let st = uniform_stations(0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1e-6, 1e-6);
        let params = SuperelementParams {
            root_radius: 0.0,
            tip_radius: 1.0,
            boundaries: None,
            n_elements: 3,
            dummy_mass_fraction: 1e-6,
        };
        let (model, layout) =
            superelement_beam(Hub::spinning(speed), Vector3::zeros(), &st, &params, &[])
                .expect("valid beam");
        let n = model.n_dof();
        let mut data = Data::new(&model);
        let a = linearize(
            &model,
            &mut data,
            0.0,
            &vec![0.0; 2 * n],
            &LinearizeParams::second_order(1e-3),
            |_, _| {},
        );
        let ix: Vec<usize> = layout
            .flap
            .iter()
            .copied()
            .chain(layout.flap.iter().map(|i| i + n))
            .collect();
        let sub: Vec<f64> = ix
            .iter()
            .flat_map(|&r| ix.iter().map(move |&c| (r, c)))
            .map(|(r, c)| a[r * 2 * n + c])
            .collect();
        let k = ix.len();
        modes(&sub, k, k / 2)
            .expect("eigen-decomposition")
            .iter()
            .map(|m| 2.0 * std::f64::consts::PI * m.frequency_hz)
            .collect()
    };
    let mut checks = Vec::new();
    let f0 = flap_frequencies(0.0);
    // βL of the Euler–Bernoulli cantilever; tolerances: the documented
    // 3-element discretization errors (multibody beam tests).
    for (k, (beta_l, tol)) in [
        (1.875_104_07_f64, 1e-4),
        (4.694_091_13, 4e-3),
        (7.854_757_44, 6e-2),
    ]
    .into_iter()
    .enumerate()
    {
        let exact = beta_l * beta_l;
        checks.push(Check::near(
            &format!("beam/cantilever_flap_{}", k + 1),
            &format!(
                "3-element super-element cantilever, bending mode {}: ω/√(EI/mL⁴) (relative error)",
                k + 1
            ),
            &format!("Euler–Bernoulli (βL)² = {exact:.4}"),
            0.0,
            (f0[k] - exact) / exact,
            tol,
        ));
    }
    // Wright, Smith, Thresher & Wang 1982, Table 1, first flap mode.
    for (lambda, table) in [(6.0, 7.3604), (12.0, 13.1702)] {
        let f = flap_frequencies(lambda)[0];
        checks.push(Check::near(
            &format!("beam/rotating_flap_1_lambda_{lambda}"),
            &format!(
                "rotating cantilever at λ = {lambda}: first flap ω/√(EI/mL⁴) (relative error)"
            ),
            &format!("Wright et al. 1982: {table}"),
            0.0,
            (f - table) / table,
            2e-2,
        ));
    }
    checks
}

/// A figure that could not be drawn: a failing check naming it.
pub fn figure_failed(what: &str, e: &anyhow::Error) -> Check {
    Check::holds(
        &format!("figures/{what}"),
        &format!("the {what} figure of docs/validation.md is drawn"),
        &format!("{e:#}"),
        f64::NAN,
        0.0,
        false,
    )
}

/// Check 12: the periodic flap–lag rotor (reference equations): identified
/// Floquet multipliers against the exact monodromy, and the reconstruction;
/// Figs. 14–15 (a fifth, combined perturbation, simulated against the
/// identified model's reconstruction) into `figures`.
fn flaplag_checks(figures: &mut Vec<Figure>) -> Vec<Check> {
    use rotorsid_periodic::flaplag::FlapLagParams;
    use rotorsid_periodic::{
        ExperimentParams, FLOQUET_PARAMS, exact_monodromy, identify_rotor, perturbation_record,
        unit_perturbations,
    };

    let p = FlapLagParams::typical();
    let exact = exact_monodromy(&p, 400, 1e-12, 6).expect("exact monodromy converges");
    let mu_exact = exact.multipliers().expect("eigenvalues");
    let ex = ExperimentParams {
        samples_per_revolution: 200,
        steps_per_sample: 2,
        revolutions: 4,
        settle_revolutions: 5,
    };
    let deltas = unit_perturbations(&p, 1e-6);
    let id = identify_rotor(&p, &deltas, &ex, &FLOQUET_PARAMS).expect("identification");
    let distance = rotorsid_floquet::multiplier_distance(&id.floquet.multipliers, &mu_exact);
    let min_vaf = id
        .vaf_percent
        .iter()
        .take(2)
        .copied()
        .fold(f64::INFINITY, f64::min);
    let mut out = Vec::new();
    // Figs. 14–15: a combined perturbation the identification has not seen
    let d = 1e-6;
    let delta = [d, -0.5 * d, 0.3 * d, 0.0];
    let drawn = perturbation_record(&p, &id.steady, delta, &ex)
        .map_err(anyhow::Error::from)
        .and_then(|sim| {
            let n = sim.len() / 4;
            let rec = rotorsid_ident::simulate_periodic(&id.model, &delta, 0, n);
            let per_unit = |v: &[f64]| v.iter().map(|x| x / d).collect::<Vec<_>>();
            figures::flaplag_figures(&per_unit(&sim), &per_unit(&rec), ex.samples_per_revolution)
        });
    match drawn {
        Ok(f) => figures.extend(f),
        Err(e) => out.push(figure_failed("flaplag", &e)),
    }
    out.extend([
        Check::near(
            "flaplag/floquet_multipliers",
            "periodic flap–lag rotor: identified Floquet multipliers equal the exact ones (max distance)",
            "exact monodromy of the variational equations",
            0.0,
            distance,
            1e-4,
        ),
        Check::near(
            "flaplag/reconstruction_vaf",
            "periodic flap–lag rotor: reconstructed β and ζ equal the simulation (lowest VAF [%])",
            "reference study Figs. 14–15: no visible difference (VAF ≥ 99.9 %)",
            100.0,
            min_vaf,
            0.1,
        ),
    ]);
    out
}

/// The figures' directory, relative to the Markdown page's directory.
pub const FIGURE_DIR: &str = "validation";

/// Where a run's Markdown page (`validation.md`) and its figures' directory
/// go: `docs/` for the full run, which regenerates the committed page, and
/// `target/validation/quick/` for `--quick` (CI and the tests), so that a
/// quick run never rewrites what is committed.
pub fn page_dir(root: &Path, quick: bool) -> PathBuf {
    if quick {
        root.join("target/validation/quick")
    } else {
        root.join("docs")
    }
}

/// Write `report.json` atomically to `target/validation/`, and the page
/// `validation.md` with its figures (`validation/*.svg`, removing SVGs there
/// that this run did not draw) to [`page_dir`]. Returns the page's path.
pub fn write_outputs(root: &Path, report: &Report) -> Result<PathBuf> {
    let dir = root.join("target/validation");
    fs::create_dir_all(&dir).with_context(|| dir.display().to_string())?;
    write_atomic(
        &dir.join("report.json"),
        serde_json::to_string_pretty(report)?.as_bytes(),
    )?;
    let page = page_dir(root, report.quick);
    let figs = page.join(FIGURE_DIR);
    fs::create_dir_all(&figs).with_context(|| figs.display().to_string())?;
    for f in &report.figures {
        write_atomic(&figs.join(format!("{}.svg", f.stem)), f.svg.as_bytes())?;
    }
    for entry in fs::read_dir(&figs).with_context(|| figs.display().to_string())? {
        let path = entry?.path();
        let stale = path.extension().is_some_and(|e| e == "svg")
            && !report
                .figures
                .iter()
                .any(|f| path.file_stem().is_some_and(|s| s == f.stem.as_str()));
        if stale {
            fs::remove_file(&path).with_context(|| path.display().to_string())?;
        }
    }
    let md = page.join("validation.md");
    write_atomic(&md, render_markdown(report).as_bytes())?;
    Ok(md)
}

/// A number for the table: fixed point in [1e-3, 1e5), scientific otherwise.
fn number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e5).contains(&x.abs()) {
        format!("{x:.6}")
    } else {
        format!("{x:.4e}")
    }
}

/// The validation table as Markdown.
pub fn render_markdown(report: &Report) -> String {
    let mut s = String::new();
    let n_pass = report.checks.iter().filter(|c| c.pass).count();
    let _ = writeln!(s, "# rotorsid validation\n");
    let _ = writeln!(
        s,
        "Generated by `cargo xtask validate{}`; do not edit by hand. \
         {n_pass} of {} checks pass.\n",
        if report.quick { " --quick" } else { "" },
        report.checks.len()
    );
    let _ = writeln!(
        s,
        "| id | claim | reference | ours | tolerance | pass | figures |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for c in &report.checks {
        let mut linked: Vec<&Figure> = report
            .figures
            .iter()
            .filter(|f| f.checks.contains(&c.id))
            .collect();
        linked.sort_by_key(|f| figures::figure_number(f));
        let links: Vec<String> = linked
            .iter()
            .map(|f| format!("[{}](#{})", link_text(f), f.stem))
            .collect();
        let _ = writeln!(
            s,
            "| `{}` | {} | {} | {} | {:.3e} | {} | {} |",
            c.id,
            c.claim,
            c.reference,
            number(c.measured),
            c.tolerance,
            if c.pass {
                "yes"
            } else if c.differs.is_some() {
                "differs (note)"
            } else {
                "**NO**"
            },
            links.join(", ")
        );
    }
    for t in &report.tables {
        let _ = writeln!(s, "\n{}", t.trim_end());
    }
    let notes: Vec<_> = report
        .checks
        .iter()
        .filter_map(|c| c.differs.as_ref().map(|w| (&c.id, w)))
        .collect();
    if !notes.is_empty() {
        let _ = writeln!(
            s,
            "\n## Where our results differ from the reference study\n"
        );
        for (id, why) in notes {
            let _ = writeln!(s, "- `{id}`: {why}");
        }
    }
    if !report.figures.is_empty() {
        let _ = writeln!(
            s,
            "\n## Figures\n\nThe reference study's figures redrawn from this run's data \
             (SVG in `docs/{FIGURE_DIR}/`, written by the same command).\n"
        );
        let mut ordered: Vec<&Figure> = report.figures.iter().collect();
        ordered.sort_by_key(|f| figures::figure_number(f));
        for f in ordered {
            let checks: Vec<String> = f.checks.iter().map(|c| format!("`{c}`")).collect();
            let _ = writeln!(
                s,
                "<a id=\"{stem}\"></a>\n### {text}: {title}\n\n{caption} Checks: {checks}.\n\n\
                 ![{text}]({FIGURE_DIR}/{stem}.svg)\n",
                stem = f.stem,
                text = link_text(f),
                title = f.title,
                caption = f.caption,
                checks = checks.join(", ")
            );
        }
    }
    s.push_str(study_checks::METHOD_NOTE);
    s
}

/// "Fig. 4 (q2)" style text of a figure: the reference figure, and the
/// part of the stem after the figure number when one figure has several files.
fn link_text(f: &Figure) -> String {
    match f.stem.strip_prefix("fig4_response_") {
        Some(state) => format!("{} ({state})", f.reference_figure),
        None => f.reference_figure.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quick_validation_passes_and_renders_every_check() {
        let report = run_checks(Options { quick: true });
        let failed: Vec<_> = report.checks.iter().filter(|c| c.failed()).collect();
        assert!(failed.is_empty(), "failed checks: {failed:#?}");
        let md = render_markdown(&report);
        for c in &report.checks {
            assert!(md.contains(&c.id), "{} missing from the table", c.id);
        }
        // the reference study's Figs. 3, 4 (three hinges), 5, 6, 7, 8, 9, 14, 15
        let stems: Vec<&str> = report.figures.iter().map(|f| f.stem.as_str()).collect();
        for want in [
            "fig3_singular_values",
            "fig4_response_q1",
            "fig4_response_q2",
            "fig4_response_q3",
            "fig5_induction",
            "fig6_first_flap",
            "fig7_first_lag",
            "fig8_frequencies",
            "fig9_damping",
            "fig14_flaplag_flap",
            "fig15_flaplag_lag",
        ] {
            assert!(stems.contains(&want), "{want} missing: {stems:?}");
        }
        for f in &report.figures {
            // an SVG with its title and axis units, small enough for git
            assert!(
                f.svg.starts_with("<svg") && f.svg.contains("</svg>"),
                "{}",
                f.stem
            );
            assert!(
                f.svg.contains('['),
                "{}: no unit in the axis labels",
                f.stem
            );
            assert!(f.svg.len() < 100_000, "{}: {} bytes", f.stem, f.svg.len());
            // linked from the table under each of its checks, and shown
            assert!(!f.checks.is_empty(), "{}", f.stem);
            for c in &f.checks {
                assert!(
                    report.checks.iter().any(|k| &k.id == c),
                    "{}: no check `{c}`",
                    f.stem
                );
                let row = md
                    .lines()
                    .find(|l| l.starts_with(&format!("| `{c}` |")))
                    .unwrap();
                assert!(row.contains(&format!("(#{})", f.stem)), "{row}");
            }
            assert!(md.contains(&format!("](validation/{}.svg)", f.stem)));
        }
    }

    #[test]
    fn write_outputs_writes_the_figures_and_a_quick_run_leaves_docs_alone() {
        let root = std::env::temp_dir().join(format!("xtask-validate-{}", std::process::id()));
        let figs = root.join("docs").join(FIGURE_DIR);
        fs::create_dir_all(&figs).unwrap();
        fs::write(figs.join("old.svg"), "<svg/>").unwrap();
        fs::write(figs.join("keep.txt"), "not a figure").unwrap();
        let chart = rotorsid_plot::Chart {
            title: "t".into(),
            x_label: "x [m]".into(),
            y_label: "y [m]".into(),
            log_y: false,
            legend: rotorsid_plot::Legend::UpperRight,
            series: vec![rotorsid_plot::Series {
                name: "s".into(),
                points: vec![(0.0, 0.0), (1.0, 1.0)],
                style: rotorsid_plot::Style::Line,
                color: 0,
            }],
        };
        let mut report = Report {
            quick: false,
            checks: vec![Check::near("x/y", "c", "r", 1.0, 1.0, 0.1)],
            figures: vec![Figure {
                stem: "fig8_frequencies".into(),
                reference_figure: "Fig. 8".into(),
                title: "t".into(),
                caption: "A caption.".into(),
                checks: vec!["x/y".into()],
                svg: chart.to_svg(&rotorsid_plot::Theme::DOCS).unwrap(),
            }],
            tables: vec!["## A table\n\n| a |\n|---|\n| 1 |".into()],
        };
        assert_eq!(
            write_outputs(&root, &report).unwrap(),
            root.join("docs/validation.md")
        );
        assert!(figs.join("fig8_frequencies.svg").exists());
        assert!(!figs.join("old.svg").exists());
        assert!(figs.join("keep.txt").exists());
        let md = fs::read_to_string(root.join("docs/validation.md")).unwrap();
        assert!(md.contains("| `x/y` |") && md.contains("[Fig. 8](#fig8_frequencies)"));
        assert!(md.contains("\n## A table\n\n| a |"));
        assert!(md.contains("![Fig. 8](validation/fig8_frequencies.svg)"));
        // A quick run leaves docs/ as it was and writes under target/.
        let before = fs::read(root.join("docs/validation.md")).unwrap();
        report.quick = true;
        report.figures[0].stem = "fig9_damping".into();
        let quick = write_outputs(&root, &report).unwrap();
        assert_eq!(quick, root.join("target/validation/quick/validation.md"));
        assert!(fs::read_to_string(&quick).unwrap().contains("--quick"));
        assert!(
            root.join("target/validation/quick/validation/fig9_damping.svg")
                .exists()
        );
        assert_eq!(fs::read(root.join("docs/validation.md")).unwrap(), before);
        assert!(figs.join("fig8_frequencies.svg").exists());
        assert!(!figs.join("fig9_damping.svg").exists());
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_check_outside_its_tolerance_fails() {
        assert!(!Check::near("x", "c", "r", 1.0, 1.2, 0.1).pass);
        assert!(Check::near("x", "c", "r", 1.0, 1.05, 0.1).pass);
        assert!(!Check::near("x", "c", "r", 1.0, f64::NAN, 0.1).pass);
    }
}
