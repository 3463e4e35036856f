//! Claiming the output paths of a command before any work (SPEC §6): each path is checked
//! (exit 2, one plain sentence, when it cannot hold the output) and locked against a second
//! run writing the same path at once (exit 2, naming the other run); see
//! [`rheodyn::output::lock`]. The lock files are removed when the command ends, also when a
//! signal ends it ([`super::signals`]).

use std::path::Path;

use super::signals::{remove_on_interrupt, Registered};
use super::Failure;
use rheodyn::output::{atomic_target, OutputLock};

/// A claimed output path; released when dropped.
pub struct Claim {
    // field order: unregister after the lock file is gone
    _lock: OutputLock,
    _cleanup: Registered,
}

/// Claim `path` for this run.
pub fn claim(path: &Path) -> Result<Claim, Failure> {
    let lock = OutputLock::acquire(path).map_err(|e| Failure::bad_input(format!("{e}.")))?;
    let cleanup = remove_on_interrupt(lock.lock_file());
    Ok(Claim {
        _lock: lock,
        _cleanup: cleanup,
    })
}

/// Claim every path given.
pub fn claim_all<'a>(paths: impl IntoIterator<Item = &'a Path>) -> Result<Vec<Claim>, Failure> {
    let paths: Vec<&Path> = paths.into_iter().collect();
    // every path checked before anything (a directory, a lock) is created for any of them
    for p in &paths {
        rheodyn::output::check_usable(p).map_err(|e| Failure::bad_input(format!("{e}.")))?;
    }
    paths.into_iter().map(claim).collect()
}

/// The temporary sibling of a write-and-rename output, removed if a signal ends the process
/// while the guard lives.
pub fn temporary(path: &Path) -> Registered {
    remove_on_interrupt(&atomic_target(path))
}
