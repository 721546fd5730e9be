//! The commands' JSON documents for other front ends (the Python extension
//! in `python/`): each function takes a command's options as its flags
//! (`["--wind=8.0", "--rotor-speed=9.0"]`, no program or command name),
//! parses them with the command's own clap definitions (so defaults,
//! validation and messages are the CLI's), computes with the command's own
//! code, and returns the text that `--json` writes. Nothing is printed and
//! no file is written.

use anyhow::{Result, bail};
use clap::{CommandFactory, FromArgMatches, Parser};
use rotorsid_capture::Record;

use crate::cmd_analyze::AnalyzeArgs;
use crate::cmd_bem::BemArgs;
use crate::cmd_floquet::FloquetArgs;
use crate::cmd_identify::IdentifyArgs;
use crate::cmd_linearize::LinearizeArgs;
use crate::cmd_simulate::SimulateArgs;

/// `rotorsid identify` options (its positional files are the records' labels).
#[derive(Debug, Parser)]
#[command(name = "identify", no_binary_name = true)]
struct IdentifyCommand {
    #[command(flatten)]
    args: IdentifyArgs,
}

/// `rotorsid linearize` options.
#[derive(Debug, Parser)]
#[command(name = "linearize", no_binary_name = true)]
struct LinearizeCommand {
    #[command(flatten)]
    args: LinearizeArgs,
}

/// `rotorsid bem` options.
#[derive(Debug, Parser)]
#[command(name = "bem", no_binary_name = true)]
struct BemCommand {
    #[command(flatten)]
    args: BemArgs,
}

/// `rotorsid floquet` options.
#[derive(Debug, Parser)]
#[command(name = "floquet", no_binary_name = true)]
struct FloquetCommand {
    #[command(flatten)]
    args: FloquetArgs,
}

/// `rotorsid simulate` options.
#[derive(Debug, Parser)]
#[command(name = "simulate", no_binary_name = true)]
struct SimulateCommand {
    #[command(flatten)]
    args: SimulateArgs,
}

/// `rotorsid analyze` options.
#[derive(Debug, Parser)]
#[command(name = "analyze", no_binary_name = true)]
struct AnalyzeCommand {
    #[command(flatten)]
    args: AnalyzeArgs,
}

/// Parse options, a clap error becoming one line without clap's usage text.
fn parse<P: Parser>(command: &str, options: &[String]) -> Result<P> {
    P::try_parse_from(options).map_err(|e| clap_error(command, &e))
}

/// A clap error as one line naming the command.
fn clap_error(command: &str, e: &clap::Error) -> anyhow::Error {
    let text = e.to_string();
    let first = text
        .lines()
        .next()
        .unwrap_or("")
        .trim_start_matches("error: ");
    anyhow::anyhow!("rotorsid {command}: {first}")
}

/// Options that write files have no place here: the caller gets the document.
fn refuse_file_outputs(command: &str, given: &[(bool, &str)]) -> Result<()> {
    let flags: Vec<&str> = given
        .iter()
        .filter(|(on, _)| *on)
        .map(|&(_, f)| f)
        .collect();
    if !flags.is_empty() {
        bail!(
            "rotorsid {command}: {} would write a file; the document is returned instead",
            flags.join(", ")
        );
    }
    Ok(())
}

/// `rotorsid identify OPTIONS` on `records` (one experiment each): the JSON
/// document of `--json` (`--method state`, `era` or `ssi-cov`). The periodic
/// path (`--period-samples`, `--azimuth-channel`) reads files and is not
/// offered here.
pub fn identify(options: &[String], records: Vec<Record>) -> Result<String> {
    if records.is_empty() {
        bail!("rotorsid identify: no records");
    }
    let mut argv = options.to_vec();
    // the positional FILE arguments: labels only, the records are given
    argv.push("--".into());
    argv.extend((1..=records.len()).map(|k| format!("<record {k}>")));
    let IdentifyCommand { args } = parse("identify", &argv)?;
    refuse_file_outputs(
        "identify",
        &[
            (args.json.is_some(), "--json"),
            (args.oma.stabilization.is_some(), "--stabilization"),
        ],
    )?;
    if args.oma.is_output_only() {
        let o = crate::cmd_identify_oma::compute_records(&args, records)?;
        return crate::cmd_identify_oma::to_json(&o.result, o.multi_blade.as_ref());
    }
    crate::cmd_identify::refuse_output_only_options(&args)?;
    if args.periodic.is_periodic() {
        bail!(
            "rotorsid identify: the periodic identification reads its records from files: \
             run `rotorsid identify FILES --period-samples N` on the command line"
        );
    }
    let records = crate::cmd_identify::preprocess_records(&args, records)?;
    let outcome = crate::cmd_identify::compute_records(&args, records)?;
    crate::cmd_identify::to_json(&outcome)
}

/// `rotorsid linearize OPTIONS` (`--blade` or `--model`): the JSON document
/// of `--json`.
pub fn linearize(options: &[String]) -> Result<String> {
    let LinearizeCommand { args } = parse("linearize", options)?;
    refuse_file_outputs("linearize", &[(args.json.is_some(), "--json")])?;
    if args.blade.common.blade.is_some() {
        let x = crate::cmd_blade::exact(&args.blade)?;
        return crate::json::to_text(&crate::cmd_blade::exact_document(&x));
    }
    let Some(model) = &args.model else {
        bail!("rotorsid linearize: --model or --blade is required");
    };
    crate::json::to_text(&crate::cmd_linearize::model_document(&args, model)?)
}

/// `rotorsid bem OPTIONS`: the JSON document of `--json`.
pub fn bem(options: &[String]) -> Result<String> {
    let BemCommand { args } = parse("bem", options)?;
    refuse_file_outputs("bem", &[(args.json.is_some(), "--json")])?;
    crate::json::to_text(&crate::cmd_bem::solve(&args)?)
}

/// `rotorsid floquet OPTIONS` (`--case flaplag` or `--blade`): the JSON
/// document of `--json`.
pub fn floquet(options: &[String]) -> Result<String> {
    let FloquetCommand { args } = parse("floquet", options)?;
    refuse_file_outputs("floquet", &[(args.json.is_some(), "--json")])?;
    let (doc, _) = crate::cmd_floquet::analyse(&args)?;
    crate::json::to_text(&doc)
}

/// `rotorsid simulate --blade ... OPTIONS`: the record the command writes
/// as CSV (steady state subtracted, its metadata as in the JSON sidecar).
/// The `--model` path writes its samples straight to the file and is not
/// offered here.
pub fn simulate(options: &[String]) -> Result<Record> {
    let mut argv = options.to_vec();
    // --out is required by the command: the record is returned instead
    argv.push("--out=<returned>".into());
    let SimulateCommand { args } = parse("simulate", &argv)?;
    if args.blade.common.blade.is_none() {
        bail!(
            "rotorsid simulate: only --blade is offered here; run `rotorsid simulate --model FILE --out OUT.csv` \
             and read OUT.csv"
        );
    }
    let d = crate::cmd_blade::decay(&args.blade, args.duration, args.dt, args.sample_rate, false)?;
    Ok(d.run.record)
}

/// `rotorsid analyze OPTIONS`: the study's `summary.json` document. Nothing
/// is written (`--out`, `--no-records`, `--no-plots`, `--json` are refused)
/// and nothing printed (`--quiet` always); `--strict` is an error listing
/// the modes of interest that are not `good`, as in the CLI.
pub fn analyze(options: &[String]) -> Result<String> {
    let matches = AnalyzeCommand::command()
        .try_get_matches_from(options)
        .map_err(|e| clap_error("analyze", &e))?;
    let given = |id: &str| matches.value_source(id) == Some(clap::parser::ValueSource::CommandLine);
    refuse_file_outputs(
        "analyze",
        &[
            (given("out"), "--out"),
            (given("no_records"), "--no-records"),
            (given("no_plots"), "--no-plots"),
            (given("json"), "--json"),
        ],
    )?;
    let AnalyzeCommand { mut args } =
        AnalyzeCommand::from_arg_matches(&matches).map_err(|e| clap_error("analyze", &e))?;
    args.quiet = true;
    let (_, summary) = crate::cmd_analyze::compute(&args)?;
    if args.strict {
        crate::cmd_analyze::refuse_not_good(&summary, args.modes)?;
    }
    crate::json::to_text(&summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn bad_options_are_one_line_errors_naming_the_command() {
        let e = bem(&opts(&[
            "--blade=nrel5mw",
            "--wind=8",
            "--rpm=9",
            "--pitch=0",
            "--foo=1",
        ]))
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("rotorsid bem: ") && e.contains("--foo"),
            "{e}"
        );
        assert!(!e.contains('\n'), "{e}");
        let e = linearize(&opts(&["--blade=nrel5mw", "--wind=8", "--json=x.json"]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("--json would write a file"), "{e}");
        let e = identify(&[], Vec::new()).unwrap_err().to_string();
        assert!(e.contains("no records"), "{e}");
    }
}
