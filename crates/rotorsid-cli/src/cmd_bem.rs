//! `rotorsid bem`: steady BEM of a rigid rotor (built-in NREL 5-MW or NM80, or a rotor TOML file).
//!
//! The built-in `nrel5mw` is the turbine as published, with its 2.5° upwind
//! precone and 5° shaft tilt (`rotorsid_aero::builtin::nrel5mw_published`;
//! the totals are averaged over 8 azimuths, since tilt skews the inflow).
//!
//! Rotor file format (TOML; polar paths relative to the file; `.dat` = AeroDyn v15,
//! anything else = CSV `alpha_deg,cl,cd,cm`):
//!
//! ```toml
//! n_blades = 3
//! hub_radius_m = 1.5
//! tip_radius_m = 63.0
//! air_density_kg_m3 = 1.225
//! cone_deg = 0.0            # optional, 0 if absent
//! tilt_deg = 0.0            # optional, 0 if absent
//! interpolation = "linear"  # or "smooth"
//! [[airfoil]]
//! file = "polars/DU40_A17.dat"
//! thickness = 0.405         # optional t/c, needed for sections given by thickness
//! [[section]]
//! r_m = 11.75
//! chord_m = 4.557
//! twist_deg = 13.308
//! airfoil = 1               # 1-based airfoil index, or instead: thickness = 0.40
//! # aero_centre and load_point (chord fractions) are optional, 0.25 if absent
//! ```

use std::f64::consts::PI;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use rotorsid_aero::{
    Data, InductionLayout, Interpolation, Model, OperatingPoint, Polar, RotorBuilder, RotorSpec,
    RotorSummary, SectionAirfoil, SectionSpec, SolveParams, bem_solve, builtin,
};
use serde::{Deserialize, Serialize};

/// Arguments of `rotorsid bem`.
#[derive(Debug, clap::Args)]
pub struct BemArgs {
    /// `nrel5mw`, `nm80`, or a rotor TOML file (format in `rotorsid bem --help` docs).
    #[arg(long)]
    blade: String,
    /// Hub-height wind speed [m/s].
    #[arg(long, allow_negative_numbers = true)]
    wind: f64,
    /// Rotor speed [rpm].
    #[arg(long, allow_negative_numbers = true)]
    rpm: f64,
    /// Collective pitch, positive towards feather [deg].
    #[arg(long, allow_hyphen_values = true)]
    pitch: f64,
    /// Induction layout (annular: a and a′ per annulus, Prandtl losses, Ning's
    /// guaranteed-convergence solve; uniform: one a from the rotor thrust balance).
    #[arg(long, value_parser = crate::args::induction_parser(), default_value = "annular")]
    induction: InductionLayout,
    /// Switch Prandtl tip and hub losses off (they are on by default).
    #[arg(long)]
    no_losses: bool,
    /// Drag in the induction's momentum balance (`on`, Ning 2014's c_n and
    /// c_t) or lift alone (`off`, AeroDyn's default `AIDrag = TIDrag =
    /// False`: use it to compare with OpenFAST). The loads carry the drag
    /// either way.
    #[arg(long, value_enum, default_value = "on")]
    drag_in_induction: crate::args::Switch,
    /// Write the results as JSON to this file (written atomically).
    #[arg(long)]
    pub(crate) json: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
struct SectionOut {
    r_m: f64,
    alpha_deg: f64,
    a: f64,
    a_prime: f64,
    cl: f64,
    cd: f64,
    normal_force_n_per_m: f64,
    tangential_force_n_per_m: f64,
}

#[derive(Debug, Serialize)]
pub(crate) struct Output {
    blade: String,
    induction: InductionLayout,
    /// Drag in the induction's momentum balance.
    drag_in_induction: bool,
    /// The rotor's cone, positive downwind [deg].
    cone_deg: f64,
    /// The rotor's shaft tilt, positive raising the upwind end [deg].
    tilt_deg: f64,
    wind_m_s: f64,
    rpm: f64,
    pitch_deg: f64,
    power_w: f64,
    thrust_n: f64,
    torque_nm: f64,
    cp: f64,
    ct: f64,
    axial_induction: f64,
    sections: Vec<SectionOut>,
    /// The operating point outside the model's range of validity (also on
    /// stderr); empty when inside.
    warnings: Vec<String>,
}

/// The tip-speed ratios Ω R / U [-] inside which steady BEM is used in
/// practice (design points 5–10; Buhl's high-induction correction covers
/// the lightly loaded and the turbulent-wake ends of this range).
const TSR_RANGE: std::ops::RangeInclusive<f64> = 1.0..=20.0;

/// The axial inductions [-] momentum theory describes: below −0.5 the rotor
/// is a propeller, at 1 and above the wake would stand still or reverse.
const INDUCTION_RANGE: std::ops::Range<f64> = -0.5..1.0;

/// The power coefficient's upper bound, Betz's 16/27 [-].
const BETZ_CP: f64 = 16.0 / 27.0;

/// Check a solution: warnings outside the tip-speed ratio range or for
/// sections without a root; an error for a non-physical result (an induction
/// outside [`INDUCTION_RANGE`], C_P above Betz, a non-finite number).
fn check_validity(
    model: &Model,
    op: &OperatingPoint,
    s: &RotorSummary,
    sections: &[SectionOut],
) -> anyhow::Result<Vec<String>> {
    let mut problems = Vec::new();
    let bad_a: Vec<String> = sections
        .iter()
        .enumerate()
        .filter(|(_, x)| !INDUCTION_RANGE.contains(&x.a))
        .map(|(i, x)| format!("section {} (r = {} m) a = {:.6e}", i + 1, x.r_m, x.a))
        .collect();
    if !bad_a.is_empty() || !INDUCTION_RANGE.contains(&s.axial_induction) {
        problems.push(format!(
            "axial induction outside [{}, {}) where momentum theory holds: rotor a = {:.6e}{}{}",
            INDUCTION_RANGE.start,
            INDUCTION_RANGE.end,
            s.axial_induction,
            if bad_a.is_empty() { "" } else { "; " },
            bad_a.into_iter().take(3).collect::<Vec<_>>().join(", ")
        ));
    }
    if s.cp > BETZ_CP {
        problems.push(format!("C_P = {:.6e} above the Betz limit 16/27", s.cp));
    }
    let all = [s.power, s.thrust, s.torque, s.cp, s.ct, s.axial_induction];
    if all.iter().any(|v| !v.is_finite()) {
        problems.push("a non-finite power, thrust, torque or coefficient".into());
    }
    if !problems.is_empty() {
        bail!("non-physical result: {}", problems.join("; "));
    }
    let mut warnings = Vec::new();
    let tsr = op.rotor_speed * model.spec().tip_radius / op.wind_speed;
    if !TSR_RANGE.contains(&tsr) {
        warnings.push(format!(
            "tip-speed ratio {} outside {}..{}, where steady BEM is used in practice",
            crate::args::number(tsr),
            TSR_RANGE.start(),
            TSR_RANGE.end()
        ));
    }
    if s.sections_without_root > 0 {
        warnings.push(format!(
            "{} section(s) had no induction root and were evaluated without induction",
            s.sections_without_root
        ));
    }
    Ok(warnings)
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RotorFile {
    n_blades: usize,
    hub_radius_m: f64,
    tip_radius_m: f64,
    air_density_kg_m3: f64,
    cone_deg: Option<f64>,
    tilt_deg: Option<f64>,
    interpolation: String,
    airfoil: Vec<AirfoilEntry>,
    section: Vec<SectionEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AirfoilEntry {
    file: PathBuf,
    thickness: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SectionEntry {
    r_m: f64,
    chord_m: f64,
    twist_deg: f64,
    airfoil: Option<usize>,
    thickness: Option<f64>,
    aero_centre: Option<f64>,
    load_point: Option<f64>,
}

fn load_rotor_file(path: &Path) -> anyhow::Result<Model> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    let f: RotorFile = toml::from_str(&text).map_err(|e| toml_error(path, &text, &e))?;
    let interpolation = match f.interpolation.as_str() {
        "linear" => Interpolation::Linear,
        "smooth" => Interpolation::Smooth,
        other => bail!(
            "{}: interpolation = {other:?}: expected \"linear\" or \"smooth\"",
            path.display()
        ),
    };
    let spec = RotorSpec {
        n_blades: f.n_blades,
        hub_radius: f.hub_radius_m,
        tip_radius: f.tip_radius_m,
        cone: f.cone_deg.unwrap_or(0.0).to_radians(),
        tilt: f.tilt_deg.unwrap_or(0.0).to_radians(),
        air_density: f.air_density_kg_m3,
        hub_height: None,
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut b = RotorBuilder::new(spec, interpolation);
    for af in &f.airfoil {
        let mut p = Polar::read_file(&dir.join(&af.file))?;
        if let Some(t) = af.thickness {
            p = p.with_thickness(t);
        }
        b = b.airfoil(p);
    }
    for (i, s) in f.section.iter().enumerate() {
        let airfoil = match (s.airfoil, s.thickness) {
            (Some(k), None) if (1..=f.airfoil.len()).contains(&k) => SectionAirfoil::Index(k - 1),
            (Some(k), None) => bail!(
                "{}: section {}: airfoil = {k}: no such airfoil (the file has {} [[airfoil]] \
                 table(s), numbered from 1)",
                path.display(),
                i + 1,
                f.airfoil.len()
            ),
            (None, Some(t)) => SectionAirfoil::Thickness(t),
            _ => bail!(
                "{}: section {}: give exactly one of `airfoil` (1-based index) or `thickness`",
                path.display(),
                i + 1
            ),
        };
        b = b.section(SectionSpec {
            radius: s.r_m,
            chord: s.chord_m,
            twist: s.twist_deg.to_radians(),
            airfoil,
            aero_centre: s.aero_centre.unwrap_or(0.25),
            load_point: s.load_point.unwrap_or(0.25),
        });
    }
    b.build().map_err(|e| match e {
        // the file's sections are numbered from 1, as in every other message
        rotorsid_aero::Error::InvalidSection {
            section,
            what,
            value,
            reason,
        } => anyhow::anyhow!(
            "{}: section {}: {what} = {}: {reason}",
            path.display(),
            section + 1,
            crate::args::number(value)
        ),
        e => anyhow::Error::new(e).context(path.display().to_string()),
    })
}

/// A TOML error as one line, `file:line:column: message` (the toml crate's
/// own display is a multi-line snippet).
fn toml_error(path: &Path, text: &str, e: &toml::de::Error) -> anyhow::Error {
    let message = e.message().trim();
    match e.span() {
        Some(span) => {
            let before = &text.as_bytes()[..span.start.min(text.len())];
            let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
            let column = 1 + before.iter().rev().take_while(|&&b| b != b'\n').count();
            anyhow::anyhow!("{}:{line}:{column}: {message}", path.display())
        }
        None => anyhow::anyhow!("{}: {message}", path.display()),
    }
}

/// The steady BEM solution with its validity warnings: the document of
/// `bem --json` (no printing).
pub(crate) fn solve(args: &BemArgs) -> anyhow::Result<Output> {
    let model = match args.blade.as_str() {
        "nrel5mw" => builtin::nrel5mw_published(Interpolation::Linear)?,
        "nm80" => builtin::nm80(Interpolation::Linear)?,
        file => load_rotor_file(Path::new(file))?,
    };
    for (what, v) in [
        ("--wind", args.wind),
        ("--rpm", args.rpm),
        ("--pitch", args.pitch),
    ] {
        if !v.is_finite() {
            bail!("{what} {} is not a finite number", crate::args::number(v));
        }
    }
    // steady BEM of a turbine: wind from upstream, rotor turning the way its
    // twist is built for (negative values would be reversed flow, which the
    // momentum theory here does not describe)
    for (what, v) in [("--wind", args.wind), ("--rpm", args.rpm)] {
        if v < 0.0 {
            bail!(
                "{what} {}: must be >= 0 (reversed flow or rotation is not modelled)",
                crate::args::number(v)
            );
        }
    }
    let losses = !args.no_losses;
    let op = OperatingPoint::axial(args.wind, args.rpm * PI / 30.0, args.pitch.to_radians());
    let mut data = Data::new(&model);
    let s = bem_solve(
        &model,
        &mut data,
        &op,
        &SolveParams::tight(args.induction, losses, losses)
            .with_drag_in_induction(args.drag_in_induction.is_on()),
    )?;
    let out = Output {
        blade: args.blade.clone(),
        induction: args.induction,
        drag_in_induction: args.drag_in_induction.is_on(),
        cone_deg: model.spec().cone.to_degrees(),
        tilt_deg: model.spec().tilt.to_degrees(),
        wind_m_s: args.wind,
        rpm: args.rpm,
        pitch_deg: args.pitch,
        power_w: s.power,
        thrust_n: s.thrust,
        torque_nm: s.torque,
        cp: s.cp,
        ct: s.ct,
        axial_induction: s.axial_induction,
        sections: model
            .sections()
            .iter()
            .zip(&data.sections)
            .map(|(sec, st)| SectionOut {
                r_m: sec.radius,
                alpha_deg: st.alpha.to_degrees(),
                a: st.a,
                a_prime: st.a_prime,
                cl: st.cl,
                cd: st.cd,
                normal_force_n_per_m: st.force[2],
                tangential_force_n_per_m: st.force[1],
            })
            .collect(),
        warnings: Vec::new(),
    };
    Ok(Output {
        warnings: check_validity(&model, &op, &s, &out.sections)?,
        ..out
    })
}

/// Run `rotorsid bem`.
pub fn run(args: BemArgs) -> anyhow::Result<()> {
    if let Some(json) = &args.json {
        crate::args::refuse_output_that_is_an_input("--json", json, [Path::new(&args.blade)])?;
    }
    let out = solve(&args)?;
    let losses = !args.no_losses;
    for w in &out.warnings {
        eprintln!("warning: {w}");
    }
    // one write of the whole report; a closed pipe (`| head`) is not an error
    use std::fmt::Write as _;
    let mut text = String::new();
    writeln!(
        text,
        "{} at {} m/s, {} rpm, pitch {} deg, {} induction{}, drag in the induction {}, cone {} deg, tilt {} deg",
        out.blade,
        args.wind,
        args.rpm,
        args.pitch,
        out.induction,
        if losses {
            ", Prandtl tip and hub losses"
        } else {
            ""
        },
        if out.drag_in_induction { "on" } else { "off" },
        crate::args::number(out.cone_deg),
        crate::args::number(out.tilt_deg)
    )?;
    writeln!(
        text,
        "power {:.4} MW  thrust {:.2} kN  torque {:.2} kN m  C_P {:.4}  C_T {:.4}  a {:.4}",
        out.power_w / 1e6,
        out.thrust_n / 1e3,
        out.torque_nm / 1e3,
        out.cp,
        out.ct,
        out.axial_induction
    )?;
    writeln!(
        text,
        "{:>8} {:>10} {:>7} {:>8} {:>7} {:>7}",
        "r [m]", "alpha[deg]", "a", "a'", "cl", "cd"
    )?;
    for x in &out.sections {
        writeln!(
            text,
            "{:>8.3} {:>10.3} {:>7.4} {:>8.5} {:>7.4} {:>7.4}",
            x.r_m, x.alpha_deg, x.a, x.a_prime, x.cl, x.cd
        )?;
    }
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
        r => r?,
    }
    if let Some(path) = &args.json {
        crate::json::write_json(path, &out)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bem(blade: &str, wind: f64, rpm: f64, induction: InductionLayout) -> BemArgs {
        BemArgs {
            blade: blade.into(),
            wind,
            rpm,
            pitch: 0.0,
            induction,
            no_losses: false,
            drag_in_induction: crate::args::Switch::On,
            json: None,
        }
    }

    #[test]
    fn bem_writes_json_for_the_built_in_rotor_and_reads_a_rotor_file() {
        let dir = tempfile::tempdir().unwrap();
        let json = dir.path().join("out.json");
        run(BemArgs {
            json: Some(json.clone()),
            ..bem("nrel5mw", 8.0, 9.156, InductionLayout::Annular)
        })
        .unwrap();
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let cp = v["cp"].as_f64().unwrap();
        assert!(cp > 0.45 && cp < 0.51, "{cp}");
        assert_eq!(v["sections"].as_array().unwrap().len(), 19);
        // the published geometry, and drag in the induction by default
        assert_eq!(v["cone_deg"].as_f64(), Some(-2.5));
        assert!((v["tilt_deg"].as_f64().unwrap() - 5.0).abs() < 1e-12);
        assert_eq!(v["drag_in_induction"].as_bool(), Some(true));
        // leaving the drag out of the induction moves the solution (not the
        // geometry): the same solve as the library's with the switch off
        let off = solve(&BemArgs {
            drag_in_induction: crate::args::Switch::Off,
            ..bem("nrel5mw", 8.0, 9.156, InductionLayout::Annular)
        })
        .unwrap();
        let model = builtin::nrel5mw_published(Interpolation::Linear).unwrap();
        let op = OperatingPoint::axial(8.0, 9.156 * PI / 30.0, 0.0);
        let params = SolveParams::tight(InductionLayout::Annular, true, true);
        let lib = bem_solve(
            &model,
            &mut Data::new(&model),
            &op,
            &params.with_drag_in_induction(false),
        )
        .unwrap();
        assert_eq!((off.thrust_n, off.power_w), (lib.thrust, lib.power));
        assert_ne!(off.thrust_n, v["thrust_n"].as_f64().unwrap());
        // a small rotor file with a CSV polar
        std::fs::write(
            dir.path().join("p.csv"),
            "alpha_deg,cl,cd,cm\n-180,0,0.5,0\n-10,-0.8,0.012,0\n0,0.3,0.008,-0.05\n12,1.4,0.02,-0.05\n180,0,0.5,0\n",
        )
        .unwrap();
        let rotor = dir.path().join("r.toml");
        std::fs::write(
            &rotor,
            "n_blades = 3\nhub_radius_m = 1.0\ntip_radius_m = 10.0\nair_density_kg_m3 = 1.225\ninterpolation = \"linear\"\n\
             [[airfoil]]\nfile = \"p.csv\"\n\
             [[section]]\nr_m = 2.0\nchord_m = 1.0\ntwist_deg = 10.0\nairfoil = 1\n\
             [[section]]\nr_m = 9.0\nchord_m = 0.5\ntwist_deg = 1.0\nairfoil = 1\n",
        )
        .unwrap();
        let file = rotor.display().to_string();
        run(BemArgs {
            no_losses: true,
            ..bem(&file, 8.0, 60.0, InductionLayout::Uniform)
        })
        .unwrap();
        // a bad file is an error naming it, not a panic
        std::fs::write(&rotor, "n_blades = 0\n").unwrap();
        let e = run(bem(&file, 8.0, 60.0, InductionLayout::Annular)).unwrap_err();
        assert!(format!("{e:#}").contains("r.toml"), "{e:#}");
        // a TOML syntax error is one line naming file, line and column
        std::fs::write(&rotor, "n_blades = 3\nhub_radius_m 1.0\n").unwrap();
        let e = run(bem(&file, 8.0, 60.0, InductionLayout::Annular)).unwrap_err();
        let msg = format!("{e:#}");
        assert!(!msg.contains('\n'), "{msg}");
        assert!(msg.contains("r.toml:2:14: "), "{msg}");
    }

    /// `--rpm 1e6` (a = −16,908, C_P = −6e13 before) is refused as
    /// non-physical; a tip-speed ratio below the range is a warning in the
    /// JSON; the design point has none.
    #[test]
    fn results_outside_the_models_validity_are_refused_or_warned() {
        let e = run(bem("nrel5mw", 8.0, 1e6, InductionLayout::Annular)).unwrap_err();
        let msg = format!("{e:#}");
        assert!(
            msg.starts_with("non-physical result: axial induction outside"),
            "{msg}"
        );
        let dir = tempfile::tempdir().unwrap();
        let json = dir.path().join("out.json");
        let warnings = |rpm: f64| {
            run(BemArgs {
                json: Some(json.clone()),
                ..bem("nrel5mw", 8.0, rpm, InductionLayout::Annular)
            })
            .unwrap();
            let v: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
            v["warnings"].as_array().unwrap().clone()
        };
        // Ω R / U = (1 rpm)(63 m)/(8 m/s) = 0.82
        let w = warnings(1.0);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].as_str().unwrap().starts_with("tip-speed ratio 0.82"),
            "{w:?}"
        );
        assert!(warnings(9.156).is_empty());
    }

    /// `airfoil = 99` and `airfoil = 0` both name the section and the value
    /// as the file numbers them (from 1), not `airfoil index = 98`.
    #[test]
    fn an_airfoil_number_outside_the_file_is_named_as_written() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("p.csv"),
            "alpha_deg,cl,cd,cm\n-180,0,0.5,0\n0,0.3,0.008,0\n180,0,0.5,0\n",
        )
        .unwrap();
        let rotor = dir.path().join("r.toml");
        for k in [99, 0] {
            std::fs::write(
                &rotor,
                format!(
                    "n_blades = 3\nhub_radius_m = 1.0\ntip_radius_m = 10.0\nair_density_kg_m3 = 1.225\ninterpolation = \"linear\"\n\
                     [[airfoil]]\nfile = \"p.csv\"\n\
                     [[section]]\nr_m = 2.0\nchord_m = 1.0\ntwist_deg = 10.0\nairfoil = 1\n\
                     [[section]]\nr_m = 9.0\nchord_m = 0.5\ntwist_deg = 1.0\nairfoil = {k}\n"
                ),
            )
            .unwrap();
            let file = rotor.display().to_string();
            let e = run(bem(&file, 8.0, 60.0, InductionLayout::Annular)).unwrap_err();
            let msg = format!("{e:#}");
            assert!(
                msg.contains(&format!("section 2: airfoil = {k}: no such airfoil")),
                "{msg}"
            );
        }
    }

    #[test]
    fn negative_wind_or_rotor_speed_is_an_error_naming_the_flag() {
        for (wind, rpm, flag) in [(-8.0, 9.156, "--wind"), (8.0, -9.156, "--rpm")] {
            let e = run(bem("nrel5mw", wind, rpm, InductionLayout::Annular)).unwrap_err();
            let msg = format!("{e:#}");
            assert!(msg.starts_with(flag) && msg.contains(">= 0"), "{msg}");
        }
    }
}
