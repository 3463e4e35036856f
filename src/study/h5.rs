//! Result tables as HDF5 (`-o FILE.h5`): one 1-D dataset per column at the root, named as
//! the CSV column (`/point`, `/absorber[*].mass`, `/optimum_hz`, …), so h5py, pandas and
//! MATLAB users get plain vectors; root attributes `columns` (the column names in order, one
//! per line), `complete` (true only for a finished table), `software`, `version`, `rows`.
//!
//! A column is `uint64` when every cell is a whole number written plainly (`point`,
//! `study_points`), `float64` when every cell is a number in its shortest round-trip form or
//! empty (NaN; the headline figures, also when no point has a figure: a column of empty
//! cells is `float64` NaN), else variable-length UTF-8 text (values set as TOML, `status`,
//! `error` — always text —, hashes). Each typing reads back to exactly the cell text, so a table
//! round-trips CSV → HDF5 → CSV unchanged, and `--resume` and `merge` accept either format.
//! While a sweep runs, [`H5RowWriter`] extends every dataset by one row per finished point
//! and flushes the file; that incomplete table is an HDF5 file from its creation, with
//! `complete = false` and a `stop_reason` (why it ends before every point ran).

use std::path::Path;

use ::hdf5::types::{TypeDescriptor, VarLenUnicode};
use ::hdf5::{Dataset, File, H5Type, SimpleExtents};

use super::table::{number_cell, Kind, Table, TableError};

fn err(path: &Path, what: &str, e: impl std::fmt::Display) -> TableError {
    TableError::Io {
        path: path.to_path_buf(),
        message: format!("{what}: {e}"),
    }
}

/// The narrowest kind that reads back to exactly these cells; a column of empty cells is a
/// float column of NaN (a figure no point has), except `error` (text: no point failed).
pub fn kind_of<'a>(name: &str, cells: impl Iterator<Item = &'a str> + Clone) -> Kind {
    if name == "error" {
        Kind::Text
    } else if cells.clone().all(str::is_empty) {
        Kind::F64
    } else if cells
        .clone()
        .all(|c| c.parse::<u64>().is_ok_and(|v| v.to_string() == c))
    {
        Kind::U64
    } else if cells.clone().all(|c| {
        c.is_empty()
            || c.parse::<f64>()
                .is_ok_and(|v| !v.is_nan() && number_cell(v) == c)
    }) {
        Kind::F64
    } else {
        Kind::Text
    }
}

/// `stop_reason` of an incomplete table while its sweep runs (or when it was killed).
const RUNNING: &str =
    "the sweep was still running (or was killed): the rows are the points finished so far";

fn text(path: &Path, s: &str) -> Result<VarLenUnicode, TableError> {
    s.replace('\0', " ")
        .parse()
        .map_err(|e| err(path, "text cell", e))
}

/// The root attributes of a new file.
fn root_attrs(
    file: &File,
    path: &Path,
    header: &[String],
    complete: bool,
    rows: u64,
) -> Result<(), TableError> {
    fn put<T: H5Type>(file: &File, path: &Path, name: &str, v: &T) -> Result<(), TableError> {
        file.new_attr::<T>()
            .shape(())
            .create(name)
            .and_then(|a| a.as_writer().write_scalar(v))
            .map_err(|e| err(path, name, e))
    }
    put(file, path, "columns", &text(path, &header.join("\n"))?)?;
    put(file, path, "software", &text(path, "rheodyn sweep")?)?;
    put(
        file,
        path,
        "version",
        &text(path, env!("CARGO_PKG_VERSION"))?,
    )?;
    put(file, path, "complete", &complete)?;
    put(file, path, "rows", &rows)
}

fn create_file(path: &Path) -> Result<File, TableError> {
    crate::output::ensure_parent_dir(path).map_err(|e| err(path, "directory", e))?;
    File::with_options()
        .with_fapl(|fapl| fapl.file_locking(false))
        .create(path)
        .map_err(|e| err(path, "create", e))
}

fn dataset(
    file: &File,
    path: &Path,
    name: &str,
    kind: Kind,
    rows: usize,
) -> Result<Dataset, TableError> {
    let b = file.new_dataset_builder();
    let shape = SimpleExtents::resizable([rows]);
    match kind {
        Kind::U64 => b.empty::<u64>().chunk(64).shape(shape).create(name),
        Kind::F64 => b
            .empty::<f64>()
            .chunk(64)
            .fill_value(f64::NAN)
            .shape(shape)
            .create(name),
        Kind::Text => b
            .empty::<VarLenUnicode>()
            .chunk(64)
            .shape(shape)
            .create(name),
    }
    .map_err(|e| err(path, &format!("create dataset /{name}"), e))
}

fn write_cells(
    ds: &Dataset,
    path: &Path,
    kind: Kind,
    cells: &[&str],
    at: usize,
) -> Result<(), TableError> {
    let range = at..at + cells.len();
    let name = ds.name();
    match kind {
        Kind::U64 => {
            let v: Vec<u64> = cells.iter().map(|c| c.parse().unwrap_or(0)).collect();
            ds.write_slice(&v, range)
        }
        Kind::F64 => {
            let v: Vec<f64> = cells
                .iter()
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect();
            ds.write_slice(&v, range)
        }
        Kind::Text => {
            let v: Vec<VarLenUnicode> = cells
                .iter()
                .map(|c| text(path, c))
                .collect::<Result<_, _>>()?;
            ds.write_slice(&v, range)
        }
    }
    .map_err(|e| err(path, &format!("write {name}"), e))
}

/// Write a finished table (`complete = true`) beside `path`, then rename it into place.
pub fn write(table: &Table, path: &Path) -> Result<(), TableError> {
    let tmp = crate::output::atomic_target(path);
    write_to(table, &tmp)?;
    crate::output::commit(&tmp, path).map_err(|e| err(path, "rename into place", e))
}

/// Write `table` to `path` itself (no temporary of its own; removed when the write fails):
/// for a staged temporary its caller renames into place.
pub fn write_to(table: &Table, path: &Path) -> Result<(), TableError> {
    let result = (|| {
        let file = create_file(path)?;
        for (k, name) in table.header.iter().enumerate() {
            let cells: Vec<&str> = table.rows.iter().map(|r| r[k].as_str()).collect();
            let kind = kind_of(name, cells.iter().copied());
            let ds = dataset(&file, path, name, kind, cells.len())?;
            write_cells(&ds, path, kind, &cells, 0)?;
        }
        root_attrs(&file, path, &table.header, true, table.rows.len() as u64)?;
        file.flush().map_err(|e| err(path, "flush", e))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(path);
    }
    result
}

/// Read a table written by [`write()`] or [`H5RowWriter`].
pub fn read(path: &Path) -> Result<Table, TableError> {
    let file = File::open(path).map_err(|e| err(path, "open", e))?;
    let columns: VarLenUnicode =
        file.attr("columns")
            .and_then(|a| a.read_scalar())
            .map_err(|_| {
                TableError::Refused(format!(
                    "{}: not a rheodyn study table (no `columns` attribute)",
                    path.display()
                ))
            })?;
    let header: Vec<String> = columns.as_str().split('\n').map(str::to_string).collect();
    let mut cols: Vec<Vec<String>> = Vec::new();
    for name in &header {
        let ds = file
            .dataset(name)
            .map_err(|e| err(path, &format!("dataset /{name}"), e))?;
        let dt = ds
            .dtype()
            .and_then(|t| t.to_descriptor())
            .map_err(|e| err(path, name, e))?;
        let cells: Vec<String> = match dt {
            TypeDescriptor::Unsigned(_) => ds
                .read_raw::<u64>()
                .map(|v| v.iter().map(u64::to_string).collect()),
            TypeDescriptor::Float(_) => ds
                .read_raw::<f64>()
                .map(|v| v.into_iter().map(number_cell).collect()),
            _ => ds
                .read_raw::<VarLenUnicode>()
                .map(|v| v.iter().map(|s| s.as_str().to_string()).collect()),
        }
        .map_err(|e| err(path, &format!("read /{name}"), e))?;
        cols.push(cells);
    }
    // rows every dataset holds, and no more than the writer counted as finished (a kill
    // between extending the datasets and counting the row leaves that row out)
    let counted = file
        .attr("rows")
        .and_then(|a| a.read_scalar::<u64>())
        .ok()
        .map_or(usize::MAX, |r| usize::try_from(r).unwrap_or(usize::MAX));
    let n = cols.iter().map(Vec::len).min().unwrap_or(0).min(counted);
    let rows = (0..n)
        .map(|i| cols.iter().map(|c| c[i].clone()).collect())
        .collect();
    Ok(Table { header, rows })
}

/// Streams rows into an HDF5 table (`complete = false`), one row per call, flushed.
pub struct H5RowWriter {
    path: std::path::PathBuf,
    file: File,
    datasets: Vec<(Dataset, Kind)>,
    rows: usize,
}

impl std::fmt::Debug for H5RowWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("H5RowWriter")
            .field("path", &self.path)
            .field("rows", &self.rows)
            .finish_non_exhaustive()
    }
}

impl H5RowWriter {
    /// Create the file with one empty dataset per column of the given kinds.
    pub fn create(
        path: &Path,
        header: &[String],
        kinds: &[Kind],
    ) -> Result<H5RowWriter, TableError> {
        let file = create_file(path)?;
        let mut datasets = Vec::new();
        for (name, &kind) in header.iter().zip(kinds) {
            datasets.push((dataset(&file, path, name, kind, 0)?, kind));
        }
        root_attrs(&file, path, header, false, 0)?;
        let running = text(path, RUNNING)?;
        file.new_attr::<VarLenUnicode>()
            .shape(())
            .create("stop_reason")
            .and_then(|a| a.as_writer().write_scalar(&running))
            .map_err(|e| err(path, "stop_reason", e))?;
        file.flush().map_err(|e| err(path, "flush", e))?;
        Ok(H5RowWriter {
            path: path.to_path_buf(),
            file,
            datasets,
            rows: 0,
        })
    }

    /// Say why the table ends before every point ran (root attribute `stop_reason`).
    pub fn stop(&mut self, reason: &str) -> Result<(), TableError> {
        let v = text(&self.path, reason)?;
        self.file
            .attr("stop_reason")
            .and_then(|a| a.as_writer().write_scalar(&v))
            .map_err(|e| err(&self.path, "stop_reason", e))?;
        self.file.flush().map_err(|e| err(&self.path, "flush", e))
    }

    /// The file was renamed to `to`: later errors name it.
    pub fn renamed(&mut self, to: &Path) {
        self.path = to.to_path_buf();
    }

    /// Append one row (one cell per column) and flush the file.
    pub fn write(&mut self, row: &[String]) -> Result<(), TableError> {
        for ((ds, kind), cell) in self.datasets.iter().zip(row) {
            ds.resize(self.rows + 1)
                .map_err(|e| err(&self.path, "extend", e))?;
            write_cells(ds, &self.path, *kind, &[cell.as_str()], self.rows)?;
        }
        self.rows += 1;
        let rows = self.rows as u64;
        if let Ok(a) = self.file.attr("rows") {
            a.as_writer()
                .write_scalar(&rows)
                .map_err(|e| err(&self.path, "rows", e))?;
        }
        self.file.flush().map_err(|e| err(&self.path, "flush", e))
    }
}
