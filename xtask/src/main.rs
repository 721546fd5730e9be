//! `cargo xtask`: project automation in Rust.
//!
//! * `cargo xtask tidy` runs the tidy checks (they also run as ordinary
//!   tests under `cargo test`, so CI enforces them);
//! * `cargo xtask validate [--quick]` (the reference study end to end) comes
//!   with its issue.

mod tidy;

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
        Some(other) => bail!("unknown xtask `{other}`; available: tidy"),
        None => bail!("usage: cargo xtask <tidy>"),
    }
}
