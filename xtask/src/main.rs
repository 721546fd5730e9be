//! `cargo xtask`: project automation in Rust.
//!
//! * `cargo xtask tidy` runs the tidy checks (they also run as ordinary
//!   tests under `cargo test`, so CI enforces them);
//! * `cargo xtask validate [--quick]` runs the validation checks, writes
//!   `target/validation/report.json`, regenerates `docs/validation.md` and
//!   its figures (`docs/validation/*.svg`); `--quick` writes that page
//!   under `target/validation/quick/` instead, leaving `docs/` alone;
//!   it exits non-zero if any check fails.

mod tidy;
mod validate;

use anyhow::{Result, bail};

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("tidy") => {
            let root = tidy::workspace_root();
            let problems = tidy::all_problems(&root)?;
            if problems.is_empty() {
                println!("tidy: ok");
                Ok(())
            } else {
                for p in &problems {
                    eprintln!("tidy: {p}");
                }
                bail!("{} tidy problem(s)", problems.len())
            }
        }
        Some("validate") => {
            let quick = args.iter().any(|a| a == "--quick");
            let report = validate::run_checks(validate::Options { quick });
            let page = validate::write_outputs(&tidy::workspace_root(), &report)?;
            let failed: Vec<_> = report.checks.iter().filter(|c| c.failed()).collect();
            for c in &report.checks {
                println!(
                    "{} {}: {} (measured {}, tolerance {})",
                    if c.pass {
                        "pass"
                    } else if c.differs.is_some() {
                        "DIFFERS"
                    } else {
                        "FAIL"
                    },
                    c.id,
                    c.claim,
                    c.measured,
                    c.tolerance
                );
            }
            if failed.is_empty() {
                println!(
                    "validate: {} checks pass, {} differ from the reference ({} says why)",
                    report.checks.iter().filter(|c| c.pass).count(),
                    report.checks.iter().filter(|c| c.differs.is_some()).count(),
                    page.display()
                );
                Ok(())
            } else {
                bail!(
                    "{} of {} validation checks failed",
                    failed.len(),
                    report.checks.len()
                )
            }
        }
        Some(other) => bail!("unknown xtask `{other}`; available: tidy, validate [--quick]"),
        None => bail!("usage: cargo xtask <tidy | validate [--quick]>"),
    }
}
