//! The `rotorsid` command: a thin front end over the library crates.
//!
//! Each sub-command lives in its own module and returns `anyhow::Result`;
//! `main` prints any error as one line (`error: ...`) and exits with code 1,
//! never with a panic message.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use rotorsid_cli::{
    cmd_analyze, cmd_bem, cmd_campbell, cmd_floquet, cmd_identify, cmd_info, cmd_linearize,
    cmd_simulate, cmd_sweep,
};

/// Aero-elastic stability analysis of wind-turbine rotors by system identification.
#[derive(Debug, Parser)]
#[command(name = "rotorsid", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the crates and their versions.
    Info,
    /// Identify a linear model from CSV records and print its modes.
    Identify(Box<cmd_identify::IdentifyArgs>),
    /// Steady BEM of a rigid rotor: power, thrust, C_P, C_T, induction and per-section results.
    Bem(cmd_bem::BemArgs),
    /// Simulate a multibody model file with RK4 and write a capture CSV.
    Simulate(cmd_simulate::SimulateArgs),
    /// Static equilibrium and exact modes of a multibody model file (modal JSON).
    Linearize(cmd_linearize::LinearizeArgs),
    /// Floquet stability of a periodic rotor (built-in case or a blade made rigid), identified and exact.
    Floquet(cmd_floquet::FloquetArgs),
    /// The reference study end to end: per wind speed steady state, free decay,
    /// identification, exact modes; tracked modes, table, summary.json, figures.
    Analyze(cmd_analyze::AnalyzeArgs),
    /// Campbell diagram: exact modes at a sweep of wind or rotor speeds,
    /// tracked by MAC; campbell.csv and the figure.
    Campbell(cmd_campbell::CampbellArgs),
    /// Run shard K of N of a case list (CASES.toml), one result file per case.
    Sweep(cmd_sweep::SweepArgs),
    /// Merge shard directories into one summary.json and campbell.csv.
    Merge(cmd_sweep::MergeArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Info => cmd_info::run(),
        Command::Identify(args) => cmd_identify::run(&args),
        Command::Bem(args) => cmd_bem::run(args),
        Command::Simulate(args) => cmd_simulate::run(args),
        Command::Linearize(args) => cmd_linearize::run(args),
        Command::Floquet(args) => cmd_floquet::run(&args),
        Command::Analyze(args) => cmd_analyze::run(args),
        Command::Campbell(args) => cmd_campbell::run(args),
        Command::Sweep(args) => cmd_sweep::run_sweep(&args),
        Command::Merge(args) => cmd_sweep::run_merge(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line: the chain of causes joined by ": ".
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
