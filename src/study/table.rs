//! Result rows of a study, as CSV (the `csv` crate) or HDF5.
//!
//! Columns, in order: `point`; the value columns of the [`super::Plan`] (TOML text of each
//! value set, drawn values included); the command's headline figures (numbers in the
//! shortest form that reads back to the same f64; an empty cell where there is no figure);
//! then `status` (`ok` or `error`), `error` (the message of a failed point), `study` (study
//! hash), `hash` (point hash) and `study_points` (how many points the whole study has, so that
//! `merge` can tell a missing shard). Every column is a function of the study and the point
//! alone, so shards merged are byte-identical to the unsharded file.
//!
//! `.h5` tables hold the same columns as HDF5 datasets (`study::h5`, feature `hdf5`). While
//! a sweep runs, rows are appended to `<stem>.incomplete.<ext>` in the order points finish,
//! each flushed; at the end the rows are written sorted by point to the output path (beside
//! it, then renamed into place) and the incomplete file is removed.
//!
//! Reading is strict ([`Table::read`], used by `merge`): every row whole and UTF-8, else an
//! error naming the file and line. [`Table::read_resumable`] (`--resume`) leaves out only a
//! torn last row — the one write a kill or a full disk can cut short.

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The columns after the headline figures.
pub const TAIL: [&str; 5] = ["status", "error", "study", "hash", "study_points"];

/// Errors of reading, writing or merging result tables.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// A file that cannot be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// Rows that do not belong together (exit 2).
    #[error("{0}")]
    Refused(String),
}

const UNENDED: &str = "is not ended by a newline";

fn not_a_table(path: &Path) -> TableError {
    TableError::Refused(format!(
        "{}: not a rheodyn study table (its header must start with `point` and end with {})",
        path.display(),
        TAIL.join(",")
    ))
}

fn io(path: &Path, e: impl std::fmt::Display) -> TableError {
    TableError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// The full header.
pub fn header(values: &[String], headline: &[String]) -> Vec<String> {
    let mut h = vec!["point".to_string()];
    h.extend(values.iter().cloned());
    h.extend(headline.iter().cloned());
    h.extend(TAIL.iter().map(|s| s.to_string()));
    h
}

/// A number as a cell: shortest round-trip form; NaN (no figure) is an empty cell.
pub fn number_cell(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        ryu::Buffer::new().format_finite(x).to_string()
    }
}

/// Rows of one table, keyed by point.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// One row of cells per point.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    fn tail(&self, row: &[String], k: usize) -> String {
        row.get(self.header.len() - TAIL.len() + k)
            .cloned()
            .unwrap_or_default()
    }
    /// The point index of a row.
    pub fn point(row: &[String]) -> Option<u64> {
        row.first()?.parse().ok()
    }
    /// `ok` or `error`.
    pub fn status(&self, row: &[String]) -> String {
        self.tail(row, 0)
    }
    /// The study hash of a row.
    pub fn study(&self, row: &[String]) -> String {
        self.tail(row, 2)
    }
    /// The point hash of a row.
    pub fn hash(&self, row: &[String]) -> String {
        self.tail(row, 3)
    }
    /// The number of points of the study a row belongs to.
    pub fn study_points(&self, row: &[String]) -> Option<u64> {
        self.tail(row, 4).parse().ok()
    }

    /// Read a result table (`.h5`: HDF5, else CSV). Every row must be whole: the header's
    /// width, a point index, UTF-8; a row that is not is an error naming the file and line,
    /// the last row included (a shard whose last row was cut short is not finished).
    pub fn read(path: &Path) -> Result<Table, TableError> {
        let (t, torn) = Table::read_rows(path, false)?;
        debug_assert!(torn.is_none());
        Ok(t)
    }

    /// Read a table an interrupted run may have left (`--resume`): as [`Table::read`], but a
    /// torn LAST row — cut short by a kill or a full disk: not ended by a newline, or not
    /// whole — is left out and described in the second value (a malformed row before the
    /// last is still an error: it was not the run's own last write).
    pub fn read_resumable(path: &Path) -> Result<(Table, Option<String>), TableError> {
        Table::read_rows(path, true)
    }

    fn read_rows(path: &Path, drop_torn: bool) -> Result<(Table, Option<String>), TableError> {
        let (t, torn) = if is_h5(path) {
            (read_h5(path)?, None)
        } else {
            Table::read_csv(path, drop_torn)?
        };
        let n = t.header.len();
        if t.header.first().map(String::as_str) != Some("point")
            || n < 1 + TAIL.len()
            || t.header[n - TAIL.len()..] != TAIL
        {
            return Err(not_a_table(path));
        }
        Ok((t, torn))
    }

    fn read_csv(path: &Path, drop_torn: bool) -> Result<(Table, Option<String>), TableError> {
        let bytes = std::fs::read(path).map_err(|e| io(path, e))?;
        let ends_whole = bytes.last().is_none_or(|&b| b == b'\n');
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(bytes.as_slice());
        // every record with the line it starts on (a record that is not CSV ends the file)
        let mut records: Vec<(u64, Result<Vec<String>, String>)> = Vec::new();
        let mut rec = csv::ByteRecord::new();
        loop {
            let line = r.position().line();
            match r.read_byte_record(&mut rec) {
                Ok(false) => break,
                Ok(true) => {
                    let cells: Result<Vec<String>, String> = rec
                        .iter()
                        .map(|c| {
                            std::str::from_utf8(c)
                                .map(str::to_string)
                                .map_err(|_| "is not UTF-8 text".to_string())
                        })
                        .collect();
                    records.push((line, cells));
                }
                Err(e) => {
                    records.push((line, Err(format!("is not CSV ({e})"))));
                    break;
                }
            }
        }
        let mut records = records.into_iter();
        let header = match records.next() {
            Some((_, Ok(h))) => h,
            _ => return Err(not_a_table(path)),
        };
        if header.first().map(String::as_str) != Some("point")
            || header.len() < 1 + TAIL.len()
            || header[header.len() - TAIL.len()..] != TAIL
        {
            return Err(not_a_table(path));
        }
        let records: Vec<_> = records.collect();
        let last = records.len();
        let mut rows = Vec::new();
        let mut torn = None;
        for (k, (line, cells)) in records.into_iter().enumerate() {
            let is_last = k + 1 == last;
            let (row, problem) = match cells {
                Err(m) => (None, Some(m)),
                Ok(row) => {
                    let problem = if row.len() != header.len() {
                        Some(format!(
                            "has {} fields, the header {}",
                            row.len(),
                            header.len()
                        ))
                    } else if Table::point(&row).is_none() {
                        Some("has no point index in its first field".to_string())
                    } else if is_last && !ends_whole {
                        Some(UNENDED.to_string())
                    } else {
                        None
                    };
                    (Some(row), problem)
                }
            };
            match (problem, row) {
                (None, Some(row)) => rows.push(row),
                (None, None) => {}
                (Some(m), _) if drop_torn && is_last => {
                    torn = Some(format!(
                        "{}: the last row (line {line}) {m}: it was cut short (a kill or a full disk) and is left out",
                        path.display()
                    ));
                }
                // a hand-made table may end without a newline: its last row is whole
                (Some(m), Some(row)) if m == UNENDED => rows.push(row),
                (Some(m), _) => {
                    return Err(TableError::Refused(format!(
                        "{}: line {line}: the row {m}{}",
                        path.display(),
                        if is_last {
                            " (a table whose last row was cut short is unfinished: run its sweep again with --resume)"
                        } else {
                            ""
                        }
                    )))
                }
            }
        }
        Ok((Table { header, rows }, torn))
    }

    /// CSV text of the table.
    pub fn to_csv(&self) -> Result<Vec<u8>, csv::Error> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&self.header)?;
        for r in &self.rows {
            w.write_record(r)?;
        }
        w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
    }

    /// Write the table to `path` atomically (beside it, then renamed): HDF5 for `.h5`, else CSV.
    pub fn write(&self, path: &Path) -> Result<(), TableError> {
        if is_h5(path) {
            return write_h5(self, path);
        }
        let bytes = self.to_csv().map_err(|e| io(path, e))?;
        crate::output::write_atomic(path, &bytes).map_err(|e| io(path, e))
    }

    /// Write the table to `path` itself (no temporary of its own, synced), in the format a
    /// name does not tell: HDF5 when `hdf5`, else CSV. For a staged temporary beside the
    /// output, which the caller renames into place.
    pub fn write_as(&self, path: &Path, hdf5: bool) -> Result<(), TableError> {
        if hdf5 {
            return write_h5_to(self, path);
        }
        use std::io::Write;
        let bytes = self.to_csv().map_err(|e| io(path, e))?;
        std::fs::File::create(path)
            .and_then(|mut f| f.write_all(&bytes).and_then(|()| f.sync_all()))
            .map_err(|e| io(path, e))
    }

    /// Sort rows by point.
    pub fn sort(&mut self) {
        self.rows
            .sort_by_key(|r| Table::point(r).unwrap_or(u64::MAX));
    }
}

/// The storage of one column in an HDF5 table (`study::h5`, feature `hdf5`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Whole numbers written plainly (`point`, `study_points`).
    U64,
    /// Numbers in their shortest round-trip form, or empty (NaN).
    F64,
    /// Anything else: variable-length UTF-8.
    Text,
}

// `.h5` tables (feature `hdf5`); without it, an `.h5` path is an error naming the feature

#[cfg(feature = "hdf5")]
fn read_h5(path: &Path) -> Result<Table, TableError> {
    super::h5::read(path)
}

#[cfg(feature = "hdf5")]
fn write_h5(table: &Table, path: &Path) -> Result<(), TableError> {
    super::h5::write(table, path)
}

#[cfg(feature = "hdf5")]
fn write_h5_to(table: &Table, path: &Path) -> Result<(), TableError> {
    super::h5::write_to(table, path)
}

#[cfg(feature = "hdf5")]
fn h5_sink(path: &Path, header: &[String], kinds: &[Kind]) -> Result<Sink, TableError> {
    Ok(Sink::H5(super::h5::H5RowWriter::create(
        path, header, kinds,
    )?))
}

#[cfg(not(feature = "hdf5"))]
fn without_hdf5(path: &Path) -> TableError {
    io(
        path,
        "an .h5 table needs rheodyn built with the `hdf5` feature (a default one); write .csv",
    )
}

#[cfg(not(feature = "hdf5"))]
fn read_h5(path: &Path) -> Result<Table, TableError> {
    Err(without_hdf5(path))
}

#[cfg(not(feature = "hdf5"))]
fn write_h5(_: &Table, path: &Path) -> Result<(), TableError> {
    Err(without_hdf5(path))
}

#[cfg(not(feature = "hdf5"))]
fn write_h5_to(_: &Table, path: &Path) -> Result<(), TableError> {
    Err(without_hdf5(path))
}

#[cfg(not(feature = "hdf5"))]
fn h5_sink(path: &Path, _: &[String], _: &[Kind]) -> Result<Sink, TableError> {
    Err(without_hdf5(path))
}

/// Whether a table path is HDF5 (`.h5`).
pub fn is_h5(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("h5"))
}

/// `<stem>.incomplete.<ext>` beside `path`.
pub fn incomplete_path(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(|| "study".into(), |s| s.to_string_lossy().into_owned());
    let ext = if is_h5(path) { "h5" } else { "csv" };
    path.with_file_name(format!("{stem}.incomplete.{ext}"))
}

enum Sink {
    Csv(Box<csv::Writer<File>>),
    #[cfg(feature = "hdf5")]
    H5(super::h5::H5RowWriter),
}

/// Appends rows to the incomplete file, each flushed as it is written (shared by the workers).
pub struct RowWriter {
    path: PathBuf,
    inner: Mutex<Sink>,
}

impl std::fmt::Debug for RowWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RowWriter")
            .field("path", &self.path)
            .finish_non_exhaustive()
    }
}

impl RowWriter {
    /// Create (truncate) the file with its header; `kinds` are the HDF5 column types.
    pub fn create(path: &Path, header: &[String], kinds: &[Kind]) -> Result<RowWriter, TableError> {
        let sink = if is_h5(path) {
            h5_sink(path, header, kinds)?
        } else {
            crate::output::ensure_parent_dir(path).map_err(|e| io(path, e))?;
            let file = File::create(path).map_err(|e| io(path, e))?;
            let mut w = csv::WriterBuilder::new()
                .has_headers(false)
                .from_writer(file);
            w.write_record(header).map_err(|e| io(path, e))?;
            w.flush().map_err(|e| io(path, e))?;
            Sink::Csv(Box::new(w))
        };
        Ok(RowWriter {
            path: path.to_path_buf(),
            inner: Mutex::new(sink),
        })
    }

    /// Rename the file being written to `to` (same directory); later errors name `to`.
    pub fn rename(&mut self, to: &Path) -> Result<(), TableError> {
        std::fs::rename(&self.path, to).map_err(|e| io(to, e))?;
        self.path = to.to_path_buf();
        match self.inner.get_mut().unwrap_or_else(|p| p.into_inner()) {
            Sink::Csv(_) => {}
            #[cfg(feature = "hdf5")]
            Sink::H5(h) => h.renamed(to),
        }
        Ok(())
    }

    /// Record why the table ends before every point ran (HDF5: root attribute `stop_reason`;
    /// a CSV table has no place for it).
    pub fn stopped(&self, reason: &str) -> Result<(), TableError> {
        #[cfg(not(feature = "hdf5"))]
        let _ = reason;
        match &mut *self.inner.lock().unwrap_or_else(|p| p.into_inner()) {
            Sink::Csv(_) => Ok(()),
            #[cfg(feature = "hdf5")]
            Sink::H5(h) => h.stop(reason),
        }
    }

    /// Append one row and flush it.
    pub fn write(&self, row: &[String]) -> Result<(), TableError> {
        let mut w = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        match &mut *w {
            Sink::Csv(w) => {
                w.write_record(row).map_err(|e| io(&self.path, e))?;
                w.flush().map_err(|e| io(&self.path, e))
            }
            #[cfg(feature = "hdf5")]
            Sink::H5(h) => h.write(row),
        }
    }
}

/// Point indices as compact ranges, `0-3, 7, 9-11` (at most `limit` ranges, then `…`).
pub fn ranges(points: &[u64], limit: usize) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < points.len() {
        let mut j = i;
        while j + 1 < points.len() && points[j + 1] == points[j] + 1 {
            j += 1;
        }
        if out.len() == limit {
            out.push("…".into());
            break;
        }
        out.push(if i == j {
            points[i].to_string()
        } else {
            format!("{}-{}", points[i], points[j])
        });
        i = j + 1;
    }
    out.join(", ")
}

/// Join the result tables of shards in point order, refusing missing, repeated or foreign
/// points (rows of another study hash, or tables with other columns).
pub fn merge(parts: &[PathBuf]) -> Result<Table, TableError> {
    let first = parts
        .first()
        .ok_or_else(|| TableError::Refused("merge: give at least one part".into()))?;
    let tables: Vec<Table> = parts
        .iter()
        .map(|p| Table::read(p))
        .collect::<Result<_, _>>()?;
    let t0 = &tables[0];
    let study = t0
        .rows
        .first()
        .map(|r| t0.study(r))
        .or_else(|| {
            tables
                .iter()
                .find_map(|t| t.rows.first().map(|r| t.study(r)))
        })
        .unwrap_or_default();
    let mut problems = Vec::new();
    let mut seen: BTreeMap<u64, usize> = BTreeMap::new();
    let mut repeated: BTreeMap<u64, Vec<usize>> = BTreeMap::new();
    let mut total: Option<u64> = None;
    let mut rows = Vec::new();
    for (k, t) in tables.iter().enumerate() {
        if t.header != t0.header {
            problems.push(format!(
                "{} is foreign: its columns differ from those of {}",
                parts[k].display(),
                first.display()
            ));
            continue;
        }
        let mut foreign = Vec::new();
        for r in &t.rows {
            let p = Table::point(r).unwrap_or(u64::MAX);
            if t.study(r) != study {
                foreign.push(p);
                continue;
            }
            match (total, t.study_points(r)) {
                (None, n) => total = n,
                (Some(a), Some(b)) if a != b => foreign.push(p),
                _ => {}
            }
            if let Some(&other) = seen.get(&p) {
                repeated.entry(p).or_insert_with(|| vec![other]).push(k);
            } else {
                seen.insert(p, k);
                rows.push(r.clone());
            }
        }
        if !foreign.is_empty() {
            foreign.sort_unstable();
            problems.push(format!(
                "{}: foreign points {} (of another study than {}, hash {study})",
                parts[k].display(),
                ranges(&foreign, 20),
                first.display()
            ));
        }
    }
    for (p, ks) in &repeated {
        problems.push(format!(
            "point {p} is repeated in {}",
            ks.iter()
                .map(|&k| parts[k].display().to_string())
                .collect::<Vec<_>>()
                .join(" and ")
        ));
    }
    let total = total.unwrap_or(0);
    let missing: Vec<u64> = (0..total).filter(|p| !seen.contains_key(p)).collect();
    if !missing.is_empty() {
        problems.push(format!(
            "missing points {} of 0-{} ({} of {total}): a shard is missing or incomplete",
            ranges(&missing, 20),
            total.saturating_sub(1),
            missing.len()
        ));
    }
    if let Some(p) = seen.keys().find(|&&p| p >= total) {
        problems.push(format!(
            "point {p} is outside the study's 0-{}",
            total.saturating_sub(1)
        ));
    }
    if total == 0 {
        problems.push("the parts hold no rows".into());
    }
    if !problems.is_empty() {
        return Err(TableError::Refused(format!(
            "merge refused: {}",
            problems.join("; ")
        )));
    }
    let mut t = Table {
        header: t0.header.clone(),
        rows,
    };
    t.sort();
    Ok(t)
}
