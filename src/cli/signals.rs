//! SIGINT and SIGTERM for every command (SPEC §6: exit 130 when interrupted, cleaning up).
//!
//! [`install`] is called once at start-up. A signal then does one of two things:
//!
//! * while a command [`cooperate`]s (`simulate` during its run), it only raises the flag read
//!   by [`stop_requested`] and says so on stderr at once (from the signal thread, whatever the
//!   main thread is doing): the command stops at its next step, closes its partial result with
//!   `complete = false` and `stop_reason`, and exits 130 itself; a second signal ends the
//!   process at once;
//! * otherwise (the frequency-domain commands, `validate`, `check`, `simulate` before and after
//!   its run) the process ends at once with status 130 after removing every file registered
//!   with [`create_registered`] (temporary files of write-and-rename outputs, output locks):
//!   an interrupted command leaves no temporary file behind and never touches the file at its
//!   output path.
//!
//! A file registered for removal is created while the registry is held
//! ([`create_registered`]), and the renames that put finished outputs into place run while it
//! is held too ([`commit_guarded`]): a signal that arrives meanwhile waits for them, so it
//! never finds a file created but not yet registered (left behind), nor outputs half
//! renamed; after a commit its message says that the outputs are in place.
//!
//! The process ends with `_exit` from the signal thread (ctrlc runs the handler in a thread of
//! its own, not in signal context), so no library clean-up code (HDF5's `atexit`) races the
//! main thread.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

static STOP: AtomicBool = AtomicBool::new(false);
static COOPERATING: AtomicBool = AtomicBool::new(false);
static CLEANUP: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Set (under the registry) once finished outputs were renamed into place.
static COMMITTED: AtomicBool = AtomicBool::new(false);

/// Route SIGINT and SIGTERM to this module (once, at start-up).
pub fn install() {
    let _ = ctrlc::set_handler(on_signal);
}

fn on_signal() {
    if COOPERATING.load(Ordering::SeqCst) && !STOP.load(Ordering::SeqCst) {
        // answered at once, whatever the main thread is doing (closing a large file can take
        // a second); said before the flag is raised, so it comes before anything the command
        // prints once it has stopped
        errln!("{ACKNOWLEDGED}");
        if !STOP.swap(true, Ordering::SeqCst) {
            return;
        }
    }
    STOP.store(true, Ordering::SeqCst);
    exit_interrupted()
}

/// What a first signal prints at once while a command [`cooperate`]s.
pub const ACKNOWLEDGED: &str = "signal received (SIGINT or SIGTERM): stopping, writing what was \
     computed as an incomplete result (a second signal ends at once)";

/// End the process as an interrupted command (status 130): every registered file removed.
fn exit_interrupted() -> ! {
    // hold the registry until the end: nothing can be registered (created) after the sweep
    let files = CLEANUP.lock().unwrap_or_else(|p| p.into_inner());
    for f in files.iter() {
        let _ = std::fs::remove_file(f);
    }
    super::stdout::flush();
    if COMMITTED.load(Ordering::SeqCst) {
        errln!(
            "interrupted (SIGINT or SIGTERM) after the outputs were complete and in place: stopped"
        );
    } else {
        errln!("interrupted (SIGINT or SIGTERM): stopped, nothing at the output path was changed");
    }
    // SAFETY: `_exit` ends the process immediately; it takes no pointers.
    unsafe { libc::_exit(super::EXIT_INTERRUPTED) }
}

/// The flag [`stop_requested`] reads, for library loops that poll one (`study::sweep`).
pub fn flag() -> &'static AtomicBool {
    &STOP
}

/// Has SIGINT or SIGTERM arrived?
pub fn stop_requested() -> bool {
    STOP.load(Ordering::SeqCst)
}

/// While the returned guard lives, a first signal only raises [`stop_requested`].
pub fn cooperate() -> Cooperation {
    COOPERATING.store(true, Ordering::SeqCst);
    Cooperation(())
}

/// See [`cooperate`].
#[must_use]
pub struct Cooperation(());

impl Drop for Cooperation {
    fn drop(&mut self) {
        // a signal that came in the meantime is not lost: `stop_requested` stays true
        COOPERATING.store(false, Ordering::SeqCst);
    }
}

/// Run `create` (which creates `path`) and, when it succeeds, register `path` for removal,
/// both while the registry is held: a signal meanwhile waits, then removes the file. A
/// failed `create` registers nothing (the path may be another run's file).
pub fn create_registered<T, E>(
    path: &Path,
    create: impl FnOnce() -> Result<T, E>,
) -> Result<(T, Registered), E> {
    let mut files = CLEANUP.lock().unwrap_or_else(|p| p.into_inner());
    let value = create()?;
    files.push(path.to_owned());
    Ok((value, Registered(path.to_owned())))
}

/// Run `commit` (renames that put files into place) while the registry is held, so that a
/// signal meanwhile waits for it; when `finished` (the command's complete outputs), a signal
/// after it says the outputs are in place. A signal that came before (outside
/// [`cooperate`]) ends the process instead, nothing renamed.
pub fn commit_guarded<T, E>(finished: bool, commit: impl FnOnce() -> Result<T, E>) -> Result<T, E> {
    let files = CLEANUP.lock().unwrap_or_else(|p| p.into_inner());
    if STOP.load(Ordering::SeqCst) && !COOPERATING.load(Ordering::SeqCst) {
        drop(files);
        exit_interrupted();
    }
    let r = commit();
    if finished && r.is_ok() {
        COMMITTED.store(true, Ordering::SeqCst);
    }
    drop(files);
    r
}

/// See [`create_registered`]; dropping it unregisters the path (the file stays).
#[must_use]
pub struct Registered(PathBuf);

impl Drop for Registered {
    fn drop(&mut self) {
        let mut v = CLEANUP.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(i) = v.iter().rposition(|p| *p == self.0) {
            v.remove(i);
        }
    }
}
