//! Running a study's points: selection (shard, resume), parallel execution, rows.
//!
//! Points run in parallel on `jobs` worker threads, which take the next point as they become
//! free; each worker runs its points inside a one-thread rayon pool of its own, so the rayon
//! work inside a command (response grids, tuning curves) stays on that worker: `jobs` points
//! use `jobs` cores. (The workers are plain threads, not a rayon pool: a rayon worker blocked
//! in another pool's `install` steals further points of its own pool meanwhile, so points
//! would pile up on one stack and their rows appear only at the end.) The parallel and the
//! sequential paths of a command compute every number independently of the thread count, so
//! a row equals the command run by hand.
//!
//! A stop request (`stop`, set by SIGINT/SIGTERM) starts no new point; the running points
//! finish and write their rows, except those the command itself stops early (`simulate`
//! checks the request every ~1000 steps), which are left for `--resume` rather than recorded
//! as failed. `resume` keeps every row of the incomplete file (or of a
//! finished output) whose point is selected, whose status is `ok` and whose point hash is the
//! expected one; failed points are run again. A row of another study (hash) is refused rather
//! than silently dropped, and so is a table holding points the shard does not run (another
//! shard layout's, or the whole study's: the run would replace it with its own rows only). A
//! torn last row (a kill or a full disk cut it short) is left out, said in
//! [`SweepOutcome::notes`], and its point runs again; a malformed row before it is an error.
//!
//! The incomplete file has the table's format (`.h5`: an HDF5 file with `complete = false`
//! from its creation). Claiming the paths against a second writer is the caller's (the
//! binary claims the table and its incomplete file before calling [`sweep`]).

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;

use super::file::Study;
use super::overrides::parse_with;
use super::points::Plan;
use super::shard::Shard;
use super::table::{header, incomplete_path, number_cell, Kind, RowWriter, Table, TableError};
use crate::model::{Case, Model};

/// The figures a command reports for one case.
pub trait Headline: Sync {
    /// Column names (fixed for the study).
    fn columns(&self) -> Vec<String>;
    /// One number per column (NaN: no figure), or the error message of the command.
    fn evaluate(&self, case: &Case, model: &Model) -> Result<Vec<f64>, String>;
}

/// Told as the sweep goes (a progress bar).
pub trait Progress: Sync {
    /// The sweep starts `to_run` points, `skipped` being kept from an earlier run.
    fn start(&self, _to_run: u64, _skipped: u64) {}
    /// A point finished (its row is written).
    fn point_done(&self, _failed: bool) {}
}

/// No progress output.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;
impl Progress for Silent {}

/// How to run.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// The result table (`.csv`, or `.h5` with feature `hdf5`).
    pub output: PathBuf,
    /// The points run.
    pub shard: Shard,
    /// Points run at once.
    pub jobs: usize,
    /// Keep the rows of an earlier run with the same hashes.
    pub resume: bool,
}

/// What happened.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepOutcome {
    /// Points of this shard.
    pub selected: u64,
    /// Points kept from an earlier run (`--resume`).
    pub skipped: u64,
    /// Points run now (finished, ok or failed).
    pub computed: u64,
    /// Points run now that failed (their error is in their row).
    pub failed: u64,
    /// Stopped before every selected point ran: the rows are in `incomplete`.
    pub interrupted: bool,
    /// The complete output (when not interrupted) or the incomplete file.
    pub written: PathBuf,
    /// Indices of the points run now, in the order they finished.
    pub computed_points: Vec<u64>,
    /// What the sweep has to say about the files it read (`--resume`: a torn last row left
    /// out and computed again), one sentence each.
    pub notes: Vec<String>,
}

/// Errors of a sweep: bad input (exit 2) or a failed write (exit 3).
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// Bad input, found before any point runs.
    #[error("{0}")]
    BadInput(String),
    /// A row or the table could not be written.
    #[error("{0}")]
    Write(String),
}

impl From<TableError> for SweepError {
    fn from(e: TableError) -> Self {
        match e {
            TableError::Refused(m) => SweepError::BadInput(m),
            TableError::Io { .. } => SweepError::Write(e.to_string()),
        }
    }
}

/// The finished rows an earlier run left for the selected points, and what was said about
/// the files read (a torn last row left out).
fn resumable(
    paths: &[PathBuf],
    head: &[String],
    plan: &Plan,
    study: &Study,
    shard: Shard,
) -> Result<(Vec<Vec<String>>, Vec<String>), SweepError> {
    let mut kept = Vec::new();
    let mut notes = Vec::new();
    let mut have = HashSet::new();
    for p in paths.iter().filter(|p| p.exists()) {
        let (t, torn) = Table::read_resumable(p)?;
        if t.header != head {
            return Err(SweepError::BadInput(format!(
                "--resume: {} has other columns than this study writes: it is the result of another study or command; remove it or run without --resume",
                p.display()
            )));
        }
        if let Some(m) = torn {
            notes.push(format!("--resume: {m}; its point is computed again"));
        }
        // rows of points this shard does not run: the file is the table of another shard
        // layout (or of the whole study), which a run of this shard would replace with its
        // own rows only
        let mut outside: Vec<u64> = t
            .rows
            .iter()
            .filter_map(|r| Table::point(r))
            .filter(|&i| i < plan.total && !shard.contains(i))
            .collect();
        if !outside.is_empty() {
            outside.sort_unstable();
            outside.dedup();
            return Err(SweepError::BadInput(format!(
                "--resume --shard {shard}: {} holds {} points this shard does not run ({}): it is the table of another shard layout or of the whole study; nothing was changed: resume it with the --shard it was made with, or write this shard to another -o",
                p.display(),
                outside.len(),
                super::table::ranges(&outside, 10)
            )));
        }
        for r in &t.rows {
            if t.study(r) != plan.study_hash {
                return Err(SweepError::BadInput(format!(
                    "--resume: {} holds point {} of another study (hash {}, this study {}): the study or its case changed; remove the file or run without --resume",
                    p.display(),
                    r[0],
                    t.study(r),
                    plan.study_hash
                )));
            }
            let Some(i) = Table::point(r) else { continue };
            if i >= plan.total || !shard.contains(i) || t.status(r) != "ok" || have.contains(&i) {
                continue;
            }
            let expected = plan.point(study, i).map(|pt| pt.hash).unwrap_or_default();
            if t.hash(r) == expected {
                have.insert(i);
                kept.push(r.clone());
            }
        }
    }
    Ok((kept, notes))
}

/// One point's row.
fn row_of(
    study: &Study,
    plan: &Plan,
    headline: &dyn Headline,
    width: usize,
    index: u64,
    inner: Option<&rayon::ThreadPool>,
) -> (Vec<String>, bool) {
    let mut row = vec![index.to_string()];
    let (cells, hash, result) = match plan.point(study, index) {
        Ok(p) => {
            let result = parse_with(&study.case_path, &study.case_text, &p.overrides)
                .map_err(|e| e.to_string())
                .and_then(|(case, model)| match inner {
                    Some(pool) => pool.install(|| headline.evaluate(&case, &model)),
                    None => headline.evaluate(&case, &model),
                });
            (p.cells, p.hash, result)
        }
        Err(e) => (
            vec![String::new(); plan.columns.len()],
            plan.bare_hash(index),
            Err(e),
        ),
    };
    row.extend(cells);
    let ok = match result {
        Ok(v) if v.len() == width => {
            row.extend(v.into_iter().map(number_cell));
            row.extend(["ok".to_string(), String::new()]);
            true
        }
        Ok(v) => {
            row.extend(std::iter::repeat_n(String::new(), width));
            row.extend([
                "error".to_string(),
                format!("{} figures where the study has {width} columns", v.len()),
            ]);
            false
        }
        Err(e) => {
            row.extend(std::iter::repeat_n(String::new(), width));
            row.extend(["error".to_string(), e.replace(['\n', '\r'], " ")]);
            false
        }
    };
    row.extend([plan.study_hash.clone(), hash, plan.total.to_string()]);
    (row, ok)
}

/// Run a study's selected points (module docs).
pub fn sweep(
    study: &Study,
    plan: &Plan,
    headline: &dyn Headline,
    opts: &SweepOptions,
    progress: &dyn Progress,
    stop: &AtomicBool,
) -> Result<SweepOutcome, SweepError> {
    let columns = headline.columns();
    let head = header(&plan.columns, &columns);
    let incomplete = incomplete_path(&opts.output);
    let (kept, notes) = if opts.resume {
        resumable(
            &[incomplete.clone(), opts.output.clone()],
            &head,
            plan,
            study,
            opts.shard,
        )?
    } else {
        (Vec::new(), Vec::new())
    };
    let done: HashSet<u64> = kept.iter().filter_map(|r| Table::point(r)).collect();
    let todo: Vec<u64> = (0..plan.total)
        .filter(|&i| opts.shard.contains(i) && !done.contains(&i))
        .collect();
    let selected = (done.len() + todo.len()) as u64;
    let kinds: Vec<Kind> = head
        .iter()
        .enumerate()
        .map(|(k, _)| {
            let values = 1 + plan.columns.len();
            match k {
                0 => Kind::U64,
                k if k < values => Kind::Text,
                k if k < values + columns.len() => Kind::F64,
                k if k + 1 == head.len() => Kind::U64,
                _ => Kind::Text,
            }
        })
        .collect();
    // the kept rows go to a new file beside the incomplete one, which replaces it only once
    // they are all written (a kill meanwhile loses nothing); the finished points follow
    let staging = staging_path(&incomplete);
    // an unusable output path is bad input, found before any point runs
    let mut writer = RowWriter::create(&staging, &head, &kinds).map_err(|e| {
        let why = match e {
            TableError::Io { message, .. } => message,
            other => other.to_string(),
        };
        SweepError::BadInput(format!(
            "-o {}: cannot write there: {why}",
            opts.output.display()
        ))
    })?;
    for r in &kept {
        if let Err(e) = writer.write(r) {
            drop(writer);
            let _ = std::fs::remove_file(&staging);
            return Err(e.into());
        }
    }
    // the rows go on into the incomplete file, and errors name it
    if let Err(e) = writer.rename(&incomplete) {
        drop(writer);
        let _ = std::fs::remove_file(&staging);
        return Err(e.into());
    }
    progress.start(todo.len() as u64, kept.len() as u64);
    let finished: Mutex<Vec<(Vec<String>, bool)>> = Mutex::new(Vec::new());
    let write_error: Mutex<Option<TableError>> = Mutex::new(None);
    let next = AtomicU64::new(0);
    let worker = || {
        // this worker's own one-thread pool for the rayon work inside a command
        let inner = rayon::ThreadPoolBuilder::new().num_threads(1).build().ok();
        loop {
            let k = next.fetch_add(1, Ordering::SeqCst) as usize;
            if k >= todo.len() || stop.load(Ordering::SeqCst) {
                return;
            }
            let (row, ok) = row_of(
                study,
                plan,
                headline,
                columns.len(),
                todo[k],
                inner.as_ref(),
            );
            if !ok && stop.load(Ordering::SeqCst) {
                // a point cut short by the stop request is not finished: it runs on --resume
                return;
            }
            if let Err(e) = writer.write(&row) {
                stop.store(true, Ordering::SeqCst);
                *write_error.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                return;
            }
            progress.point_done(!ok);
            finished
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .push((row, ok));
        }
    };
    std::thread::scope(|s| {
        for _ in 0..opts.jobs.clamp(1, todo.len().max(1)) {
            s.spawn(worker);
        }
    });
    if let Some(e) = write_error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        // the file may not take even this (a full disk): the rows it holds are what counts
        let _ = writer.stopped(&format!("a row could not be written: {e}"));
        return Err(e.into());
    }
    let finished = finished.into_inner().unwrap_or_else(|p| p.into_inner());
    if finished.len() < todo.len() {
        writer.stopped(&format!(
            "stopped on request: {} of the {selected} selected points finished; run again with --resume",
            kept.len() + finished.len()
        ))?;
    }
    drop(writer);
    let computed_points: Vec<u64> = finished
        .iter()
        .filter_map(|(r, _)| Table::point(r))
        .collect();
    let failed = finished.iter().filter(|(_, ok)| !ok).count() as u64;
    let interrupted = finished.len() < todo.len();
    let written = if interrupted {
        incomplete.clone()
    } else {
        let mut t = Table {
            header: head,
            rows: kept
                .into_iter()
                .chain(finished.into_iter().map(|(r, _)| r))
                .collect(),
        };
        t.sort();
        t.write(&opts.output)?;
        let _ = std::fs::remove_file(&incomplete);
        opts.output.clone()
    };
    Ok(SweepOutcome {
        selected,
        skipped: done.len() as u64,
        computed: computed_points.len() as u64,
        failed,
        interrupted,
        written,
        computed_points,
        notes,
    })
}

/// The new incomplete file, written beside `incomplete` and renamed over it: a hidden name
/// of this process that keeps the table's format (`.h5` stays HDF5).
fn staging_path(incomplete: &Path) -> PathBuf {
    let name = incomplete
        .file_name()
        .map_or_else(|| "study".into(), |n| n.to_string_lossy().into_owned());
    let ext = if super::table::is_h5(incomplete) {
        "h5"
    } else {
        "csv"
    };
    incomplete.with_file_name(format!(".{name}.{}.tmp.{ext}", std::process::id()))
}

/// Whether `path` is a usable table path (`.csv` or `.h5`).
pub fn check_output(path: &Path) -> Result<(), SweepError> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("csv") || e.eq_ignore_ascii_case("h5") => Ok(()),
        _ => Err(SweepError::BadInput(format!(
            "{}: a study table is written as .csv or .h5",
            path.display()
        ))),
    }
}
