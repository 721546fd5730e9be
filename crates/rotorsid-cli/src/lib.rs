//! rotorsid's commands as a library: every sub-command of the `rotorsid`
//! binary, its clap arguments and the JSON documents it writes.
//!
//! The binary (`main.rs`) only parses the command line and calls
//! `cmd_<name>::run`; the Python extension (`python/`) calls the same
//! computations and gets the same documents, byte for byte.
//!
//! ```
//! let v: serde_json::Value = serde_json::from_str(&rotorsid_cli::json::to_text(&[1.5, 2.0])?)?;
//! assert_eq!(v[0], 1.5);
//! # Ok::<(), anyhow::Error>(())
//! ```

/// Write to standard output. A closed pipe (`rotorsid ... | head`) ends the
/// program quietly with success, as Unix filters do; any other write error
/// is reported as one line. `println!` would panic on both.
pub fn write_stdout(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: standard output: {e}");
        std::process::exit(1);
    }
}

/// `print!` through [`write_stdout`].
macro_rules! out {
    ($($arg:tt)*) => { $crate::write_stdout(format_args!($($arg)*)) };
}

/// `println!` through [`write_stdout`].
macro_rules! outln {
    () => { $crate::write_stdout(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::write_stdout(format_args!("{}\n", format_args!($($arg)*))) };
}

pub mod analyze_flaplag;
pub mod api;
pub mod args;
pub mod cmd_analyze;
pub mod cmd_analyze_figures;
pub mod cmd_bem;
pub mod cmd_blade;
pub mod cmd_campbell;
pub mod cmd_floquet;
pub mod cmd_identify;
pub mod cmd_identify_oma;
pub mod cmd_identify_periodic;
pub mod cmd_info;
pub mod cmd_linearize;
pub mod cmd_rotor;
pub mod cmd_simulate;
pub mod cmd_sweep;
pub mod json;
pub mod staging;
pub mod summary;
pub mod sweep;
