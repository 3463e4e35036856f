//! Claiming every file name a command will write before any work (SPEC §6), and putting its
//! finished outputs into place together.
//!
//! * [`claim_all`] takes the output paths of one run. For each it claims the path itself
//!   and `<stem>.incomplete.<ext>` (where a run keeps a partial result): every name is
//!   checked (exit 2, one plain sentence, when it cannot hold a file) and locked against
//!   another live run writing the same name ([`rheodyn::output::lock`]; exit 2 naming the
//!   name, the path it belongs to and the other run). The names are locked in one order
//!   (sorted by their absolute lock file), so two runs whose names overlap never both get
//!   some of them: one of the two is refused, never both, and never neither. An output path
//!   whose own name ends in `.incomplete.<ext>` (or `.incomplete`) is refused: it is the
//!   partial-result name of another output and would make the two indistinguishable.
//! * The lock files are created while the signal registry is held and removed when the
//!   command ends, also when a signal ends it ([`super::signals`]).
//! * [`Staged`] writes finished outputs beside their paths (hidden temporary siblings) and
//!   [`Staged::commit`] renames them all into place while a signal waits: an interrupted
//!   command leaves every file at its output paths as it was (the temporaries removed), a
//!   finished one replaces them all.

use std::path::{Path, PathBuf};

use super::signals::{commit_guarded, create_registered, Registered};
use super::Failure;
use rheodyn::output::{atomic_target, incomplete_path, lock_path, OutputLock, OutputLockError};

/// A claimed file name; released when dropped.
pub struct Claim {
    // field order: unregister after the lock file is gone
    _lock: OutputLock,
    _cleanup: Registered,
}

/// Claim the one name `path` for this run.
pub fn claim(path: &Path) -> Result<Claim, Failure> {
    let lock_file = lock_path(path);
    let (lock, cleanup) = create_registered(&lock_file, || OutputLock::acquire(path))
        .map_err(|e| Failure::bad_input(format!("{e}.")))?;
    Ok(Claim {
        _lock: lock,
        _cleanup: cleanup,
    })
}

/// Is `path`'s name one a run keeps for a partial result (`<stem>.incomplete.<ext>`,
/// `<stem>.incomplete`)? Then the name of the output it belongs to.
pub fn partial_result_of(path: &Path) -> Option<String> {
    let name = path.file_name()?.to_string_lossy().into_owned();
    if let Some(stem) = name.strip_suffix(".incomplete") {
        return Some(stem.to_owned());
    }
    let (front, ext) = name.rsplit_once('.')?;
    let stem = front.strip_suffix(".incomplete")?;
    Some(format!("{stem}.{ext}"))
}

/// Where `dir` is, absolutely (resolved when it exists), for ordering and comparing names.
fn absolute_dir(path: &Path) -> PathBuf {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
        _ => PathBuf::from("."),
    };
    std::fs::canonicalize(&dir)
        .or_else(|_| std::path::absolute(&dir))
        .unwrap_or(dir)
}

/// Claim every name the run writes for the output paths given (module docs): each path and
/// its `<stem>.incomplete.<ext>`.
pub fn claim_all<'a>(paths: impl IntoIterator<Item = &'a Path>) -> Result<Vec<Claim>, Failure> {
    let paths: Vec<&Path> = paths.into_iter().collect();
    for p in &paths {
        if let Some(of) = partial_result_of(p) {
            return Err(Failure::bad_input(format!(
                "cannot write {}: a name ending in .incomplete is where a run writing {of} keeps its partial result; choose another name.",
                p.display()
            )));
        }
    }
    // (name, the output path it is written for)
    let mut names: Vec<(PathBuf, &Path)> = Vec::new();
    for &p in &paths {
        names.push((p.to_owned(), p));
        names.push((incomplete_path(p), p));
    }
    // every name checked before anything (a directory, a lock) is created for any of them
    for (n, _) in &names {
        rheodyn::output::check_usable(n).map_err(|e| Failure::bad_input(format!("{e}.")))?;
    }
    // one order for every run: sorted by the absolute lock file
    let mut keyed: Vec<(PathBuf, PathBuf, &Path)> = names
        .into_iter()
        .map(|(n, p)| {
            let key = absolute_dir(&n).join(lock_path(&n).file_name().unwrap_or_default());
            (key, n, p)
        })
        .collect();
    keyed.sort_by(|a, b| a.0.cmp(&b.0));
    keyed.dedup_by(|b, a| a.0 == b.0 && a.2 == b.2);
    if let Some(w) = keyed.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(Failure::bad_input(format!(
            "cannot write {}: it is the same file as {}, another output of this run.",
            w[1].1.display(),
            w[0].1.display()
        )));
    }
    let mut claims = Vec::with_capacity(keyed.len());
    for (_, name, owner) in keyed {
        match claim(&name) {
            Ok(c) => claims.push(c),
            Err(f) => {
                drop(claims);
                return Err(refusal(&paths, &name, owner, f));
            }
        }
    }
    Ok(claims)
}

/// The refusal `f` of the name `name` (written for the output `owner`): about the first path
/// given (the command's output) when another run holds that too, the plainest message;
/// otherwise about `name`, saying which output it belongs to.
fn refusal(paths: &[&Path], name: &Path, owner: &Path, mut f: Failure) -> Failure {
    if let Some(&first) = paths.first().filter(|&&p| p != name) {
        // (a probe that gets the lock drops it at once)
        if let Err(e @ OutputLockError::Busy { .. }) = OutputLock::acquire(first) {
            return Failure::bad_input(format!("{e}."));
        }
    }
    if name != owner {
        f.message = format!(
            "{} (the name a run writing {} keeps its partial result under).",
            f.message.trim_end_matches('.'),
            owner.display()
        );
    }
    f
}

/// Finished outputs written beside their paths, renamed into place together by
/// [`Staged::commit`] (module docs). Dropped uncommitted, it removes its temporaries (a file
/// [`adopt`](Staged::adopt)ed stays).
#[derive(Default)]
pub struct Staged {
    files: Vec<StagedFile>,
}

/// One staged output.
struct StagedFile {
    /// The file written.
    from: PathBuf,
    /// The output path it is renamed to.
    to: PathBuf,
    /// A temporary sibling's registration for removal on a signal (`None`: an adopted file).
    temporary: Option<Registered>,
}

impl Staged {
    /// Nothing staged yet.
    pub fn new() -> Staged {
        Staged::default()
    }

    /// Write the output `path` by `write(tmp)` into its temporary sibling `tmp`, created and
    /// registered while a signal waits (it then removes the sibling, and nothing is renamed).
    pub fn stage(
        &mut self,
        path: &Path,
        write: impl FnOnce(&Path) -> Result<(), Failure>,
    ) -> Result<(), Failure> {
        let tmp = atomic_target(path);
        let ((), registered) = create_registered(&tmp, || {
            write(&tmp).inspect_err(|_| {
                let _ = std::fs::remove_file(&tmp);
            })
        })?;
        self.files.push(StagedFile {
            from: tmp,
            to: path.to_owned(),
            temporary: Some(registered),
        });
        Ok(())
    }

    /// [`Self::stage`] the bytes `data` (written and synced).
    pub fn stage_bytes(&mut self, path: &Path, data: &[u8]) -> Result<(), Failure> {
        self.stage(path, |tmp| {
            use std::io::Write;
            std::fs::File::create(tmp)
                .and_then(|mut f| f.write_all(data).and_then(|()| f.sync_all()))
                .map_err(|e| Failure::run(format!("cannot write {}: {e}", path.display())))
        })
    }

    /// Rename the finished file `written` (such as a complete `<stem>.incomplete.<ext>`) to
    /// `path` with the others; it is neither removed on a signal nor when dropped.
    pub fn adopt(&mut self, written: &Path, path: &Path) {
        self.files.push(StagedFile {
            from: written.to_owned(),
            to: path.to_owned(),
            temporary: None,
        });
    }

    /// Rename every staged file (the command's complete outputs) into place, in the order
    /// staged, while a signal waits; a signal that came before (outside
    /// [`super::signals::cooperate`]) ends the command with nothing renamed.
    pub fn commit(self) -> Result<(), Failure> {
        self.rename_all(true)
    }

    /// [`Self::commit`] for partial results (`<stem>.incomplete.<ext>`): a later signal does
    /// not say that the outputs are complete.
    pub fn commit_partial(self) -> Result<(), Failure> {
        self.rename_all(false)
    }

    fn rename_all(mut self, finished: bool) -> Result<(), Failure> {
        let files = std::mem::take(&mut self.files);
        let result = commit_guarded(finished, || {
            for f in &files {
                std::fs::rename(&f.from, &f.to).map_err(|e| {
                    format!(
                        "{}: rename {} into place: {e}",
                        f.to.display(),
                        f.from.display()
                    )
                })?;
            }
            Ok::<(), String>(())
        });
        remove_temporaries(&files);
        result.map_err(Failure::run)
    }
}

fn remove_temporaries(files: &[StagedFile]) {
    for f in files.iter().filter(|f| f.temporary.is_some()) {
        let _ = std::fs::remove_file(&f.from);
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        remove_temporaries(&self.files);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partial_result_names_are_recognised_with_the_output_they_belong_to() {
        let of = |p: &str| partial_result_of(Path::new(p));
        assert_eq!(of("o/ss.incomplete.h5").as_deref(), Some("ss.h5"));
        assert_eq!(
            of("t.tracking.incomplete.csv").as_deref(),
            Some("t.tracking.csv")
        );
        assert_eq!(of("run.incomplete").as_deref(), Some("run"));
        for plain in [
            "ss.h5",
            "incomplete.h5",
            "an.incompleteness.csv",
            "x.incomplete.h5.csv",
        ] {
            assert_eq!(of(plain), None, "{plain}");
        }
        // every partial-result name the commands write is recognised as one
        for out in ["o/ss.h5", "t.csv", "p.svg", "x.checkpoint", "noext"] {
            let p = incomplete_path(Path::new(out));
            assert_eq!(
                of(p.to_str().unwrap()).as_deref(),
                Path::new(out).file_name().and_then(|n| n.to_str()),
                "{out}"
            );
        }
    }
}
