//! `rotorsid info`: what this build contains.

/// Print the version of the workspace.
pub fn run() -> anyhow::Result<()> {
    outln!("rotorsid {}", env!("CARGO_PKG_VERSION"));
    Ok(())
}
