//! The arguments several commands share, in one place: the wake and
//! induction flags mapped to the modelling vocabulary of `rotorsid-aero`
//! ([`Wake`], [`InductionLayout`]), the `--blade` options, blade loading and
//! the study options of `analyze` and `sweep`.
//!
//! A flag's value is parsed straight into the library's type (no enum of the
//! command line's own), by the same names files and JSON use.

use std::path::Path;

use anyhow::{Result, bail};
use clap::Args;
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use rotorsid_aero::dynamic_inflow::DynamicInflowModel;
use rotorsid_aero::{InductionFeedback, InductionLayout, Wake, unsteady};
use rotorsid_aeroelastic::catalogue::builtin_blade;
use rotorsid_aeroelastic::study::StudyOptions;
use rotorsid_blade::Blade;
use rotorsid_blade::read_blade_file;

/// The wake models the command line offers, with their help.
const WAKES: [(Wake, &str); 3] = [
    (Wake::Frozen, "a and a′ fixed at their steady values"),
    (
        Wake::DynamicInflow(DynamicInflowModel::PittPeters),
        "a a state (Pitt–Peters dynamic inflow)",
    ),
    (
        Wake::QuasiSteady,
        "a in momentum equilibrium at every instant",
    ),
];

/// The induction layouts, with their help.
const INDUCTIONS: [(InductionLayout, &str); 2] = [
    (
        InductionLayout::Uniform,
        "one a for the rotor (the reference study)",
    ),
    (InductionLayout::Annular, "one a per annulus"),
];

/// A clap parser of one of `choices` by its name.
fn choice_parser<T>(
    choices: &'static [(T, &'static str)],
    name: fn(T) -> &'static str,
) -> impl TypedValueParser<Value = T>
where
    T: Copy + Send + Sync + 'static,
{
    PossibleValuesParser::new(
        choices
            .iter()
            .map(|&(v, help)| PossibleValue::new(name(v)).help(help)),
    )
    .try_map(move |s: String| {
        choices
            .iter()
            .find(|&&(v, _)| name(v) == s)
            .map(|&(v, _)| v)
            .ok_or_else(|| format!("`{s}` is not offered"))
    })
}

/// The feedback choices, with their help.
const FEEDBACKS: [(InductionFeedback, &str); 2] = [
    (
        InductionFeedback::Collective,
        "B × this blade's thrust drives the induction",
    ),
    (
        InductionFeedback::Single,
        "only this blade's load change; the others stay steady",
    ),
];

/// The parser of `--induction-feedback` (`collective`, `single`).
pub fn feedback_parser() -> impl TypedValueParser<Value = InductionFeedback> {
    choice_parser(&FEEDBACKS, InductionFeedback::name)
}

/// The parser of `--wake` (`frozen`, `dynamic`, `quasi-steady`).
pub fn wake_parser() -> impl TypedValueParser<Value = Wake> {
    choice_parser(&WAKES, Wake::name)
}

/// The parser of `--induction` (`uniform`, `annular`).
pub fn induction_parser() -> impl TypedValueParser<Value = InductionLayout> {
    choice_parser(&INDUCTIONS, InductionLayout::name)
}

/// A name from `choices`, or an error naming the accepted names.
fn parse_choice<T: Copy>(
    text: &str,
    choices: &[(T, &str)],
    name: fn(T) -> &'static str,
) -> Result<T> {
    if let Some(&(v, _)) = choices.iter().find(|&&(v, _)| name(v) == text) {
        return Ok(v);
    }
    let names: Vec<&str> = choices.iter().map(|&(v, _)| name(v)).collect();
    let (last, rest) = names.split_last().expect("a choice has names");
    bail!("`{text}` is not {} or {last}", rest.join(", "))
}

/// A wake model the command line offers, by name (for files such as a sweep's case list).
pub fn parse_wake(text: &str) -> Result<Wake> {
    parse_choice(text, &WAKES, Wake::name)
}

/// An induction layout by name (for files such as a sweep's case list).
pub fn parse_induction(text: &str) -> Result<InductionLayout> {
    parse_choice(text, &INDUCTIONS, InductionLayout::name)
}

/// The blade and its operating choices, shared by `simulate --blade` and
/// `linearize --blade`.
#[derive(Debug, Clone, Args)]
pub struct BladeArgs {
    /// A blade: `nm80`, `nrel5mw` or a blade TOML file (docs/blade-file.md).
    #[arg(long)]
    pub blade: Option<String>,
    /// Uniform wind speed [m/s] (rotor speed and pitch from the blade's schedule).
    #[arg(long)]
    pub wind: Option<f64>,
    /// Wake model. The default here is `frozen` (a and a′ fixed, the
    /// state `[q, q̇]` of the structure alone, as a model file's); `analyze`
    /// defaults to `dynamic`, the reference study's wake, whose inflow state
    /// it identifies with the structure.
    #[arg(long, value_parser = wake_parser(), default_value = "frozen")]
    pub wake: Wake,
    /// Induction layout.
    #[arg(long, value_parser = induction_parser(), default_value = "uniform")]
    pub induction: InductionLayout,
    /// Structural damping of the blade: `on` (the blade's own: 0.477465 %
    /// of critical on every mode for `nrel5mw`, as its ElastoDyn file; none
    /// for `nm80`; a blade file's `damping_percent`), `off` (undamped, the
    /// reference study's structure), or a ratio of critical on every
    /// non-rotating mode (`0.005` = 0.5 %).
    #[arg(long, value_parser = parse_structural_damping, default_value = "on")]
    pub structural_damping: StructuralDamping,
    /// Drag in the quasi-steady induction (`on`) or lift alone (`off`,
    /// AeroDyn's default `AIDrag = TIDrag = False`); the loads carry the
    /// drag either way.
    #[arg(long, value_enum, default_value = "on")]
    pub drag_in_induction: Switch,
    /// Section aerodynamics and induction feedback.
    #[command(flatten)]
    pub choices: AeroChoices,
}

/// The section-aerodynamics and induction-feedback flags of `simulate
/// --blade`, `linearize --blade` and `analyze`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Args)]
pub struct AeroChoices {
    /// Section aerodynamics: `off` quasi-steady (the polar at the
    /// quarter-chord angle of attack, the reference study's model, the
    /// default, so earlier results stay bit-identical); `on` unsteady
    /// attached flow (Jones' two-pole Wagner lag, the 3/4-chord pitch-rate
    /// downwash and the non-circulatory pitch-rate terms; two states per
    /// section). The steady state is the same either way.
    #[arg(long, value_enum, default_value = "off")]
    pub unsteady: Switch,
    /// What drives the induction with `--wake dynamic` or `quasi-steady`:
    /// `collective` B × this blade's thrust (per annulus with annular
    /// induction), as if all blades moved together, the reference study's
    /// code and the default (earlier results stay bit-identical); `single`
    /// only this blade's load change, the other B − 1 blades at their steady
    /// thrust, as in the reference's isolated-blade decay (1/B of the
    /// feedback; docs/theory.md).
    #[arg(long, value_parser = feedback_parser(), default_value = "collective")]
    pub induction_feedback: InductionFeedback,
}

impl AeroChoices {
    /// The reference study's choices (quasi-steady sections).
    pub const REFERENCE: AeroChoices = AeroChoices {
        unsteady: Switch::Off,
        induction_feedback: InductionFeedback::Collective,
    };

    /// The library's choice (`CouplingParams::unsteady`,
    /// `StudyOptions::unsteady`): Jones' constants when on.
    pub fn unsteady_params(&self) -> Option<unsteady::Params> {
        match self.unsteady {
            Switch::On => Some(unsteady::Params::jones()),
            Switch::Off => None,
        }
    }
}

#[cfg(test)]
impl BladeArgs {
    /// No blade (the `--model` path), the flags' defaults.
    pub fn none() -> Self {
        Self {
            blade: None,
            wind: None,
            wake: Wake::Frozen,
            induction: InductionLayout::Uniform,
            choices: AeroChoices::REFERENCE,
            structural_damping: StructuralDamping::On,
            drag_in_induction: Switch::On,
        }
    }
}

/// `--structural-damping`: the blade's own, none, or one ratio of critical.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StructuralDamping {
    /// The blade's own structural damping ([`Blade::structural_damping`]).
    On,
    /// No structural damping.
    Off,
    /// This ratio of critical on every non-rotating mode [-].
    Ratio(f64),
}

impl StructuralDamping {
    /// `blade` with this damping (a ratio is checked by
    /// [`Blade::with_structural_damping`]).
    pub fn apply(self, blade: Blade) -> Result<Blade> {
        Ok(match self {
            StructuralDamping::On => blade,
            StructuralDamping::Off => blade.with_structural_damping(0.0)?,
            StructuralDamping::Ratio(r) => blade.with_structural_damping(r)?,
        })
    }
}

/// The parser of `--structural-damping` (`on`, `off` or a ratio in [0, 1)).
pub fn parse_structural_damping(text: &str) -> std::result::Result<StructuralDamping, String> {
    match text {
        "on" => Ok(StructuralDamping::On),
        "off" => Ok(StructuralDamping::Off),
        _ => match text.parse::<f64>() {
            Ok(r) if r.is_finite() && (0.0..1.0).contains(&r) => Ok(StructuralDamping::Ratio(r)),
            _ => Err(format!(
                "`{text}` is not `on`, `off` or a ratio of critical in [0, 1) (0.005 = 0.5 %)"
            )),
        },
    }
}

/// [`load_blade`] with the structural damping `damping`.
pub fn load_blade_damped(spec: &str, damping: StructuralDamping) -> Result<Blade> {
    damping.apply(load_blade(spec)?)
}

/// Load a built-in blade (`nm80`, `nrel5mw`) or a blade file.
pub fn load_blade(spec: &str) -> Result<Blade> {
    match builtin_blade(spec) {
        Some(b) => Ok(b?),
        None => {
            let p = Path::new(spec);
            if !p.exists() {
                bail!("--blade `{spec}`: neither a built-in blade (nm80, nrel5mw) nor a file");
            }
            Ok(read_blade_file(p)?)
        }
    }
}

/// A number for a message or a table, as a person reads it: at most 12
/// significant digits (so a dt of `0.09999999999999999` computed from a
/// time column reads `0.1`), the shortest digits that give that value back,
/// and scientific notation outside 1e-4 ≤ |x| < 1e15 (`1e300`, never 300
/// digits). Non-finite values read `NaN`, `inf`, `-inf`.
pub fn number(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    let rounded: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    if rounded == 0.0 || (1e-4..1e15).contains(&rounded.abs()) {
        rounded.to_string()
    } else {
        format!("{rounded:e}")
    }
}

/// A switch given as `on` or `off` (`--drag-in-induction`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Switch {
    /// On.
    On,
    /// Off.
    Off,
}

impl Switch {
    /// Whether the switch is on.
    pub fn is_on(self) -> bool {
        self == Switch::On
    }
}

/// `--excitation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExcitationArg {
    /// One record along each of the first five exact modes.
    Modes,
    /// The reference study's single record.
    Reference,
}

/// `--records`: the file format of the decay records `analyze` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RecordsArg {
    /// Parquet (BYTE_STREAM_SPLIT + zstd, lossless; pandas, polars and
    /// MATLAB read it), with a JSON sidecar.
    Parquet,
    /// rotorsid's CSV (`time,<name> [unit],...`), with a JSON sidecar.
    Csv,
}

impl RecordsArg {
    /// The file extension (`parquet`, `csv`), which selects the writer
    /// (`rotorsid_capture::write_record`).
    pub fn extension(self) -> &'static str {
        match self {
            RecordsArg::Parquet => "parquet",
            RecordsArg::Csv => "csv",
        }
    }
}

/// The study options of a wake / induction / duration / scale choice
/// (`analyze` and each case of `sweep`).
pub fn study_options(
    wake: Wake,
    induction: InductionLayout,
    duration: f64,
    amplitude_scale: f64,
    excitation: ExcitationArg,
) -> Result<StudyOptions> {
    if !(duration > 0.0 && duration.is_finite()) {
        bail!("--duration {} must be > 0", number(duration));
    }
    if !amplitude_scale.is_finite() {
        bail!(
            "--amplitude-scale {} must be finite",
            number(amplitude_scale)
        );
    }
    let mut o = match excitation {
        ExcitationArg::Modes => StudyOptions::standard(wake),
        ExcitationArg::Reference => StudyOptions::reference(wake),
    };
    o.induction = induction;
    whole_steps(duration, o.decay.dt)?;
    o.decay.duration = duration;
    // a lower bound: at least one channel (the time) per sample
    check_record_memory("--duration", duration * o.decay.sample_rate, 1)?;
    o.decay.amplitude_scale = amplitude_scale;
    Ok(o)
}

/// The one rule for a record's length, in `simulate` (model file or blade),
/// `analyze` and a sweep's `duration_s`: `--duration` is a whole number of
/// RK4 steps of `dt` (within 1e-6 of a step), never rounded silently.
/// Returns the number of steps.
pub fn whole_steps(duration: f64, dt: f64) -> Result<usize> {
    let n_steps_f = duration / dt;
    let n_steps = n_steps_f.round();
    if !((n_steps_f - n_steps).abs() <= 1e-6) || n_steps < 1.0 {
        bail!(
            "--duration {} s is not a whole number of RK4 steps of {} s ({} steps)",
            number(duration),
            number(dt),
            number(n_steps_f)
        );
    }
    Ok(n_steps as usize)
}

/// The most worker threads `analyze` and `sweep` take: the work is split
/// over wind speeds, records and cases, so more threads than that only add
/// stacks (2 MiB each) and can fail to start.
pub const MAX_THREADS: usize = 256;

/// `--threads N`: at least 1, at most [`MAX_THREADS`].
pub fn check_threads(n: usize) -> Result<usize> {
    if n == 0 {
        bail!("--threads 0: need at least one");
    }
    if n > MAX_THREADS {
        bail!(
            "--threads {n}: at most {MAX_THREADS} (the work is split over wind speeds, records and cases)"
        );
    }
    Ok(n)
}

/// The most bootstrap resamples: the relative error of a standard deviation
/// from N resamples is about 1/√(2N), 0.7 % at 10,000; more only costs time
/// (each resample is a full identification).
pub const MAX_BOOTSTRAP: usize = 10_000;

/// The most memory one record may take [bytes] (4 GiB): a run that would
/// need more is refused up front with its estimate, not aborted by the
/// allocator part way.
pub const RECORD_MEMORY_LIMIT_BYTES: f64 = 4.0 * 1024.0 * 1024.0 * 1024.0;

/// Refuse a record of `n_samples` × `n_channels` f64 values that would take
/// more than [`RECORD_MEMORY_LIMIT_BYTES`]; `what` names the flags that set
/// its size. The message states the estimate.
pub fn check_record_memory(what: &str, n_samples: f64, n_channels: usize) -> Result<()> {
    let bytes = n_samples * n_channels as f64 * 8.0;
    if !(bytes <= RECORD_MEMORY_LIMIT_BYTES) {
        bail!(
            "{what}: the record would need at least {bytes:.4e} bytes ({n_samples:.4e} \
             samples × {n_channels} channel(s) × 8 bytes), more than the limit of \
             {RECORD_MEMORY_LIMIT_BYTES:.4e} bytes (4 GiB); shorten the duration or lower \
             the sample rate"
        );
    }
    Ok(())
}

/// The input files of a command that takes `--model FILE` or `--blade B`
/// (`simulate`, `linearize`): the model file and the blade, which is a file
/// unless it is a built-in name (a name that is no file never matches an
/// output in [`refuse_output_that_is_an_input`]).
pub fn model_and_blade_inputs<'a>(
    model: Option<&'a Path>,
    blade: Option<&'a str>,
) -> impl Iterator<Item = &'a Path> {
    model.into_iter().chain(blade.map(Path::new))
}

/// Refuse an output path that names one of the inputs (the same file by
/// device and inode, so a link or a `./` spelling is caught too): writing it
/// would destroy the input. `flag` names the output option in the message.
pub fn refuse_output_that_is_an_input<'a>(
    flag: &str,
    out: &Path,
    inputs: impl IntoIterator<Item = &'a Path>,
) -> Result<()> {
    use std::os::unix::fs::MetadataExt;
    let Ok(o) = std::fs::metadata(out) else {
        return Ok(()); // a new file is never an input
    };
    for input in inputs {
        if let Ok(i) = std::fs::metadata(input)
            && (i.dev(), i.ino()) == (o.dev(), o.ino())
        {
            bail!(
                "{flag} {}: is the input {}; refusing to overwrite an input",
                out.display(),
                input.display()
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    /// Shortest digits, 12 significant at most, exponent form far from 1.
    #[test]
    fn numbers_read_as_a_person_wrote_them() {
        assert_eq!(super::number(1.0 - 0.9), "0.1");
        assert_eq!(super::number(0.09999999999999999), "0.1");
        assert_eq!(super::number(5.00001), "5.00001");
        assert_eq!(super::number(1e300), "1e300");
        assert_eq!(super::number(-2.5e-7), "-2.5e-7");
        assert_eq!(super::number(40.0), "40");
        assert_eq!(super::number(f64::NEG_INFINITY), "-inf");
        assert!(super::number(f64::MAX).len() < 30);
    }

    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Cli {
        #[command(flatten)]
        blade: BladeArgs,
    }

    /// `--unsteady` and `--induction-feedback` default to the reference
    /// study's quasi-steady sections and collective feedback.
    #[test]
    fn aerodynamic_choices_default_to_the_reference_and_parse() {
        let d = Cli::try_parse_from(["x"]).unwrap().blade.choices;
        assert_eq!(d, AeroChoices::REFERENCE);
        assert_eq!(d.unsteady_params(), None);
        let c = Cli::try_parse_from(["x", "--unsteady", "on", "--induction-feedback", "single"])
            .unwrap()
            .blade
            .choices;
        assert_eq!(c.unsteady_params(), Some(unsteady::Params::jones()));
        assert_eq!(c.induction_feedback, InductionFeedback::Single);
        assert!(Cli::try_parse_from(["x", "--induction-feedback", "all"]).is_err());
    }

    #[test]
    fn flags_parse_into_the_vocabulary_by_its_names() {
        let c =
            Cli::try_parse_from(["x", "--wake", "quasi-steady", "--induction", "annular"]).unwrap();
        assert_eq!(c.blade.wake, Wake::QuasiSteady);
        assert_eq!(c.blade.induction, InductionLayout::Annular);
        let d = Cli::try_parse_from(["x"]).unwrap();
        assert_eq!(
            (d.blade.wake, d.blade.induction),
            (Wake::Frozen, InductionLayout::Uniform)
        );
        for (w, _) in WAKES {
            let c = Cli::try_parse_from(["x", "--wake", w.name()]).unwrap();
            assert_eq!(c.blade.wake, w);
            assert_eq!(parse_wake(w.name()).unwrap(), w);
        }
        // the debug name is not a name, and only the offered wakes parse
        for bad in ["QuasiSteady", "oye", "Frozen"] {
            assert!(Cli::try_parse_from(["x", "--wake", bad]).is_err(), "{bad}");
        }
        assert_eq!(
            parse_wake("oye").unwrap_err().to_string(),
            "`oye` is not frozen, dynamic or quasi-steady"
        );
        assert_eq!(
            parse_induction("annulus").unwrap_err().to_string(),
            "`annulus` is not uniform or annular"
        );
    }
}
