//! Claiming an output path before any work (SPEC §6): the path must be usable, and only one
//! run at a time may write it.
//!
//! [`OutputLock::acquire`] first checks the path as the engineer gave it — not a directory, a
//! parent that is (or can be made) a directory, a directory where files can be created — and
//! then takes an exclusive advisory lock (`flock(LOCK_EX | LOCK_NB)`) on the lock file
//! `<dir>/.<name>.lock` beside it, writing into it who holds it (process id, start time in
//! UTC, command line). A second run that asks for the same path while the lock is held gets
//! [`OutputLockError::Busy`] naming the holder.
//!
//! The lock is on a file of its own, not on the output: the output is written under another
//! name (`<stem>.incomplete.<ext>`, or a temporary sibling) and renamed into place, and the
//! lock must hold across that rename. Dropping the lock removes the lock file while still
//! holding it; a run that opened the file just before the removal notices (the path no longer
//! names the inode it locked) and starts over, so two runs never both believe they hold it. A
//! lock file left by a killed process is not locked (the kernel releases `flock` locks with the
//! process) and is simply taken over.

use std::fs::{File, OpenOptions};
use std::io::{Read, Write};
use std::os::unix::fs::MetadataExt;
use std::os::unix::io::AsRawFd;
use std::path::{Path, PathBuf};

/// Why an output path cannot be claimed.
#[derive(Debug, thiserror::Error)]
pub enum OutputLockError {
    /// The path cannot hold the output (one plain sentence, the path named).
    #[error("cannot write {}: {reason}", path.display())]
    Unusable {
        /// The output path.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// Another run is writing the same path.
    #[error("{} is being written by another run ({holder}); wait for it to end or choose another output path", path.display())]
    Busy {
        /// The output path.
        path: PathBuf,
        /// Who holds it: process id, start time, command line.
        holder: String,
    },
}

/// An exclusive claim on an output path, released (lock file removed) on drop.
#[derive(Debug)]
pub struct OutputLock {
    file: File,
    lock_path: PathBuf,
}

/// The lock file of `target`: `<dir>/.<name>.lock`.
pub fn lock_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_owned());
    target.with_file_name(format!(".{name}.lock"))
}

/// Where a run writes before it is complete: `<stem>.incomplete.<ext>` beside `target`
/// (renamed to `target` once complete; kept under this name when the run stops early).
pub fn incomplete_path(target: &Path) -> PathBuf {
    let stem = target
        .file_stem()
        .map_or_else(|| "output".into(), |s| s.to_string_lossy().into_owned());
    match target.extension() {
        Some(ext) => target.with_file_name(format!("{stem}.incomplete.{}", ext.to_string_lossy())),
        None => target.with_file_name(format!("{stem}.incomplete")),
    }
}

/// Check that `target` can hold an output: not a directory, and its directory exists or can be
/// created (its nearest existing ancestor is a directory). Nothing is created here; whether
/// files can be created in the directory is found by [`OutputLock::acquire`].
pub fn check_usable(target: &Path) -> Result<(), OutputLockError> {
    let unusable = |reason: String| OutputLockError::Unusable {
        path: target.to_owned(),
        reason,
    };
    if target.file_name().is_none() {
        return Err(unusable("the output path names no file".into()));
    }
    if target.is_dir() {
        return Err(unusable("it is a directory".into()));
    }
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
        _ => PathBuf::from("."),
    };
    // the nearest existing ancestor must be a directory
    let mut existing = dir.as_path();
    loop {
        match std::fs::metadata(existing) {
            Ok(m) if m.is_dir() => break,
            Ok(_) => {
                return Err(unusable(format!(
                    "{} is a file, not a directory",
                    existing.display()
                )))
            }
            Err(_) => match existing.parent() {
                Some(p) if !p.as_os_str().is_empty() => existing = p,
                _ => break,
            },
        }
    }
    Ok(())
}

impl OutputLock {
    /// Check `target` ([`check_usable`]) and claim it for this process.
    pub fn acquire(target: &Path) -> Result<OutputLock, OutputLockError> {
        check_usable(target)?;
        if let Some(dir) = target.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| OutputLockError::Unusable {
                path: target.to_owned(),
                reason: format!("its directory {} cannot be created ({e})", dir.display()),
            })?;
        }
        let lock_path = lock_path(target);
        let unusable = |e: std::io::Error| OutputLockError::Unusable {
            path: target.to_owned(),
            reason: format!(
                "files cannot be created in its directory ({})",
                e.to_string()
                    .split(" (os error")
                    .next()
                    .unwrap_or("")
                    .to_owned()
            ),
        };
        loop {
            let mut file = OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(&lock_path)
                .map_err(unusable)?;
            // SAFETY: flock on a descriptor owned by `file`, which outlives the call.
            let r = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
            if r != 0 {
                let err = std::io::Error::last_os_error();
                if err.raw_os_error() == Some(libc::EWOULDBLOCK) {
                    let mut holder = String::new();
                    let _ = file.read_to_string(&mut holder);
                    let holder = holder.trim().to_owned();
                    return Err(OutputLockError::Busy {
                        path: target.to_owned(),
                        holder: if holder.is_empty() {
                            "a run that is just starting".to_owned()
                        } else {
                            holder
                        },
                    });
                }
                return Err(unusable(err));
            }
            // the holder before us may have removed the file after we opened it
            let same = match (file.metadata(), std::fs::metadata(&lock_path)) {
                (Ok(a), Ok(b)) => a.ino() == b.ino() && a.dev() == b.dev(),
                _ => false,
            };
            if !same {
                continue;
            }
            let who = format!(
                "pid {}, started {}, command line: {}",
                std::process::id(),
                super::utc_now_iso8601(),
                std::env::args_os()
                    .map(|a| a.to_string_lossy().into_owned())
                    .collect::<Vec<_>>()
                    .join(" ")
            );
            let written = file
                .set_len(0)
                .and_then(|()| file.write_all(who.as_bytes()))
                .and_then(|()| file.flush());
            match written {
                Ok(()) => {}
                // a full disk holds the lock (flock needs no space) but not who holds it: the
                // file is left empty (another run is told "a run that is just starting"),
                // and the run's own writes meet the full disk as a run failure (exit 3)
                Err(e) if matches!(e.raw_os_error(), Some(libc::ENOSPC | libc::EDQUOT)) => {
                    let _ = file.set_len(0);
                }
                Err(e) => return Err(unusable(e)),
            }
            return Ok(OutputLock { file, lock_path });
        }
    }

    /// The lock file.
    pub fn lock_file(&self) -> &Path {
        &self.lock_path
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        // removed while still locked (module docs); the lock goes with the descriptor
        let _ = std::fs::remove_file(&self.lock_path);
        let _ = self.file.flush();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_claim_is_refused_naming_the_holder_and_released_on_drop() {
        let dir = tempfile::tempdir().expect("tempdir");
        let target = dir.path().join("run.h5");
        let first = OutputLock::acquire(&target).expect("first claim");
        assert!(first.lock_file().exists());
        // flock locks belong to open file descriptions: a second open in this process
        // conflicts exactly as another process would
        match OutputLock::acquire(&target) {
            Err(OutputLockError::Busy { holder, .. }) => {
                assert!(
                    holder.contains(&format!("pid {}", std::process::id())),
                    "{holder}"
                );
                assert!(holder.contains("started 20"), "{holder}");
            }
            other => panic!("expected Busy, got {other:?}"),
        }
        drop(first);
        assert!(!lock_path(&target).exists(), "lock file removed");
        let again = OutputLock::acquire(&target).expect("claim after release");
        drop(again);
        // a stale, unlocked lock file is taken over
        std::fs::write(lock_path(&target), "pid 1, a killed run").expect("write");
        drop(OutputLock::acquire(&target).expect("stale lock taken over"));
    }

    #[test]
    fn unusable_paths_are_named_in_one_sentence() {
        let dir = tempfile::tempdir().expect("tempdir");
        let d = dir.path().join("d.csv");
        std::fs::create_dir(&d).expect("mkdir");
        let e = OutputLock::acquire(&d).expect_err("directory").to_string();
        assert!(e.ends_with("it is a directory"), "{e}");
        let f = dir.path().join("afile");
        std::fs::write(&f, "x").expect("write");
        let e = OutputLock::acquire(&f.join("sub/m.csv"))
            .expect_err("parent is a file")
            .to_string();
        assert!(e.contains("afile is a file, not a directory"), "{e}");
        // missing directories are created
        let deep = dir.path().join("a/b/c.h5");
        drop(OutputLock::acquire(&deep).expect("created"));
        assert!(dir.path().join("a/b").is_dir());
    }
}
