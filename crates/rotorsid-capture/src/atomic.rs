//! Atomic file writes: the one writer every rotorsid command and `xtask` use.
//!
//! The bytes go to a temporary file beside the target (a name unique to
//! this process and call, so parallel writers never share one), are flushed
//! to disk (`fsync`), and the temporary file is then renamed over the
//! target: a reader sees the old file or the complete new one, never a
//! partial one, and a failure leaves no file behind. A target that is a
//! directory (or a link to one, or a path ending in a separator) is refused
//! rather than written into, and so is a target without write permission
//! (a read-only file is an error, never silently replaced).

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::Error;

/// Write `bytes` to `path` atomically (see the module docs).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Write to `path` atomically what `write` writes (buffered; for output too
/// large to build in memory first, e.g. a long CSV record).
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), Error> {
    let io = |error| Error::Io {
        file: path.to_path_buf(),
        error,
    };
    let ends_in_separator = path
        .as_os_str()
        .as_encoded_bytes()
        .last()
        .is_some_and(|&b| std::path::is_separator(b as char));
    let name = match path.file_name() {
        Some(n) if !ends_in_separator && !path.is_dir() => n.to_string_lossy().into_owned(),
        _ => {
            return Err(io(std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "is a directory (or names none), not a file to write",
            )));
        }
    };
    if std::fs::metadata(path).is_ok_and(|m| m.permissions().readonly()) {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::PermissionDenied,
            "is read-only: refusing to replace it",
        )));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let unique = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}.tmp-{}-{unique}", std::process::id()));
    let result = (|| -> std::io::Result<()> {
        let mut f = BufWriter::new(std::fs::File::create_new(&tmp)?);
        write(&mut f)?;
        f.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(e));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn writes_replaces_and_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.json");
        write_atomic(&p, b"first").unwrap();
        write_atomic_with(&p, |w| {
            w.write_all(b"sec")?;
            w.write_all(b"ond")
        })
        .unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"second");
        assert_eq!(names(dir.path()), ["out.json"]);
    }

    #[test]
    fn a_failed_write_keeps_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.csv");
        write_atomic(&p, b"old").unwrap();
        let e = write_atomic_with(&p, |w| {
            w.write_all(b"partial")?;
            Err(std::io::Error::other("disk full"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("out.csv: disk full"), "{e}");
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert_eq!(names(dir.path()), ["out.csv"]);
    }

    #[test]
    fn a_directory_is_refused_not_written_into() {
        let dir = tempfile::tempdir().unwrap();
        let sub = dir.path().join("figures");
        std::fs::create_dir(&sub).unwrap();
        for target in [sub.clone(), PathBuf::from(format!("{}/", sub.display()))] {
            let e = write_atomic(&target, b"x").unwrap_err();
            assert!(e.to_string().contains("is a directory"), "{e}");
        }
        // nothing was created in or beside the directory
        assert!(names(&sub).is_empty());
        assert_eq!(names(dir.path()), ["figures"]);
        // a path ending in a separator that names no directory yet is refused too
        let e = write_atomic(&dir.path().join("new/"), b"x").unwrap_err();
        assert!(e.to_string().contains("is a directory"), "{e}");
    }

    #[test]
    fn a_read_only_target_is_an_error_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("keep.csv");
        std::fs::write(&p, b"old").unwrap();
        let mut perm = std::fs::metadata(&p).unwrap().permissions();
        perm.set_readonly(true);
        std::fs::set_permissions(&p, perm).unwrap();
        let e = write_atomic(&p, b"new").unwrap_err();
        assert!(e.to_string().contains("read-only"), "{e}");
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert!(std::fs::metadata(&p).unwrap().permissions().readonly());
        assert_eq!(names(dir.path()), ["keep.csv"]);
    }

    #[test]
    fn parallel_writers_to_one_target_never_collide() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("shared.txt");
        std::thread::scope(|s| {
            for i in 0..8u8 {
                let p = &p;
                s.spawn(move || write_atomic(p, &[b'a' + i; 1000]).unwrap());
            }
        });
        let got = std::fs::read(&p).unwrap();
        // one writer's complete content, never a mixture
        assert_eq!(got.len(), 1000);
        assert!(got.iter().all(|&b| b == got[0]));
        assert_eq!(names(dir.path()), ["shared.txt"]);
    }
}
