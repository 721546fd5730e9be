//! The output directory of a run, staged beside `--out` and moved into place whole.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

/// The output directory of one run, built in a temporary directory beside
/// `--out` and renamed into place only when complete: what is at `--out` is
/// always one whole run (never stale files of an earlier one mixed in, never
/// a summary without its records), and a failed run removes its temporary
/// directory.
pub struct Staging {
    /// The temporary directory the run writes into.
    pub tmp: PathBuf,
    /// The final `--out`.
    out: PathBuf,
    /// Set once renamed into place.
    done: bool,
}

impl Staging {
    /// Check `out` (refused when it is a file) and create the temporary
    /// directory beside it.
    pub fn new(out: &Path) -> Result<Self> {
        if out.exists() && !out.is_dir() {
            bail!("--out {}: exists and is not a directory", out.display());
        }
        let name = out
            .file_name()
            .with_context(|| format!("--out {}: names no directory", out.display()))?
            .to_string_lossy()
            .into_owned();
        let parent = match out.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).with_context(|| format!("--out {}", out.display()))?;
        let tmp = parent.join(format!(".{name}.tmp-{}", std::process::id()));
        if tmp.exists() {
            std::fs::remove_dir_all(&tmp).with_context(|| tmp.display().to_string())?;
        }
        std::fs::create_dir(&tmp).with_context(|| format!("--out {}", out.display()))?;
        Ok(Self {
            tmp,
            out: out.to_path_buf(),
            done: false,
        })
    }

    /// Move the complete run into place (an earlier run at `--out` is
    /// replaced as a whole).
    pub fn commit(mut self) -> Result<()> {
        let ctx = || format!("--out {}", self.out.display());
        if self.out.exists() {
            let old = self.tmp.with_file_name(format!(
                ".{}.old-{}",
                self.out.file_name().unwrap_or_default().to_string_lossy(),
                std::process::id()
            ));
            std::fs::rename(&self.out, &old).with_context(ctx)?;
            std::fs::rename(&self.tmp, &self.out).with_context(ctx)?;
            std::fs::remove_dir_all(&old).with_context(ctx)?;
        } else {
            std::fs::rename(&self.tmp, &self.out).with_context(ctx)?;
        }
        self.done = true;
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}
