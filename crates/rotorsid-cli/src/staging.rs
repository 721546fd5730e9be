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
        remove_stale(&parent, &name);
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

/// Remove the `.<name>.tmp-<pid>` and `.<name>.old-<pid>` directories in
/// `parent` that a killed run (SIGKILL, power loss: no `Drop`) left, those
/// whose process is no longer alive. Liveness is read from `/proc/<pid>`;
/// where there is no `/proc` nothing is removed. A directory of a live
/// process (another run into the same `--out`) is left alone.
fn remove_stale(parent: &Path, name: &str) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for entry in entries.flatten() {
        let file = entry.file_name();
        let Some(rest) = file
            .to_str()
            .and_then(|f| f.strip_prefix(&format!(".{name}.")))
        else {
            continue;
        };
        let pid = rest
            .strip_prefix("tmp-")
            .or_else(|| rest.strip_prefix("old-"));
        let Some(pid) = pid.filter(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()))
        else {
            continue;
        };
        let dead = !Path::new("/proc").join(pid).exists();
        if dead && entry.file_type().is_ok_and(|t| t.is_dir()) {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A staging directory of a dead process (a killed run) is removed when
    /// the next run starts; one of a live process, and other names, are kept.
    #[test]
    fn a_killed_runs_staging_directory_is_removed_a_live_ones_kept() {
        if !Path::new("/proc/self").exists() {
            return; // liveness cannot be read here
        }
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        // Above Linux's largest pid (2^22), so never alive.
        let dead = [".r.tmp-4194305", ".r.old-4194306"];
        // pid 1 (init) is always alive; so are names not of this pattern.
        let others = [".r.tmp-1", ".r.tmp-x", ".q.tmp-4194305", "r.tmp-4194305"];
        for n in dead.iter().chain(&others) {
            std::fs::create_dir(d.join(n)).unwrap();
            std::fs::write(d.join(n).join("summary.json"), "{}").unwrap();
        }
        let staging = Staging::new(&d.join("r")).unwrap();
        for n in dead {
            assert!(!d.join(n).exists(), "{n}");
        }
        for n in others {
            assert!(d.join(n).exists(), "{n}");
        }
        let own = format!(".r.tmp-{}", std::process::id());
        assert_eq!(staging.tmp, d.join(own));
        assert!(staging.tmp.is_dir());
    }
}
