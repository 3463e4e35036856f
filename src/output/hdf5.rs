//! [`Hdf5Sink`]: the SPEC §6 `simulate` HDF5 layout, written as the run goes.
//!
//! * one 1-D `float64` dataset per [`Channel`] at [`Channel::path`] (intermediate groups are
//!   created), chunked ([`DEFAULT_CHUNK_ROWS`] rows), shuffle + deflate (level 1: on the paper
//!   machine's trace 16 % faster to write than level 4, for a file 0.7 % larger),
//!   unlimited maximum size and extended as rows arrive; unwritten space reads as NaN;
//! * every dataset carries ASCII `units` and `long_name` attributes (non-ASCII text is
//!   transliterated by [`to_ascii`]);
//! * root attributes: those given to [`start`](ChannelSink::start) (software, version,
//!   format_version, created_utc, command_line, dt_s, every, history, tolerance, …), plus
//!   `complete` (`false` from creation, `true` only after a clean
//!   [`finish`](ChannelSink::finish)), `steps_written` (rows in every dataset, updated by
//!   every [`flush`](ChannelSink::flush)) and `stop_reason` when the run stopped early;
//! * optionally `/input/case.toml`, a scalar variable-length UTF-8 string dataset.
//!
//! Rows are buffered in memory per channel and written one chunk at a time; `flush` writes
//! the partial buffers too, calls `H5Fflush` and `fsync`s the file, so that after it another
//! process (h5py) can read every row so far, even if this process is then killed. HDF5 file
//! locking is disabled for the writer so readers may open the file while the run continues,
//! and the default (earliest) file-format bounds are kept: no SWMR consistency flags that
//! would make a killed writer's file unopenable without `h5clear`.
//!
//! HDF5's chunk cache is off: every block of rows goes to the file when written (the memory of
//! a trace is this sink's own buffers, one chunk per channel), and before each block the space
//! it can take is reserved past the end of the file ([`super::reserve`]); on a full disk
//! nothing more is written and the file is closed with `complete = false` and a `stop_reason`
//! naming the path and the OS error. File space is allocated by aggregation without reuse of
//! freed space (`H5F_FSPACE_STRATEGY_AGGR`): a chunk rewritten after a flush goes to a new
//! place, so the chunks that the last flushed index points to are never overwritten and a
//! killed writer's file still reads back every flushed row.
//!
//! Dropping the sink without `finish` writes what is buffered, records a `stop_reason`
//! (unless one is set) and leaves `complete = false`.
//!
//! Attribute writes are idempotent: an existing attribute is overwritten in place when its
//! type matches, deleted and recreated otherwise.

use std::path::{Path, PathBuf};

use ::hdf5::plist::file_create::FileSpaceStrategy;
use ::hdf5::types::{VarLenAscii, VarLenUnicode};
use ::hdf5::{Dataset, Datatype, File, H5Type, Location, SimpleExtents};

use super::{ensure_parent_dir, to_ascii, validate_channels};
use super::{AttrValue, Channel, ChannelSink, OutputError, RunStatus};

/// Rows per chunk (32 KiB of `f64` per dataset chunk).
pub const DEFAULT_CHUNK_ROWS: usize = 4096;
/// Fewest rows per chunk [`chunk_rows_for`] chooses (2 KiB of `f64`: compression and the chunk
/// index stay efficient).
pub const MIN_CHUNK_ROWS: usize = 256;
/// Row-buffer memory [`chunk_rows_for`] aims at over all channels of a trace.
pub const BUFFER_BUDGET_BYTES: usize = 8 << 20;

/// Rows per chunk for a trace of `channels` channels: [`DEFAULT_CHUNK_ROWS`], or fewer (not
/// below `MIN_CHUNK_ROWS`) when one chunk per channel would exceed `BUFFER_BUDGET_BYTES`
/// — the sink buffers one chunk per channel, so this bounds the memory per observed point.
pub fn chunk_rows_for(channels: usize) -> usize {
    (BUFFER_BUDGET_BYTES / (8 * channels.max(1))).clamp(MIN_CHUNK_ROWS, DEFAULT_CHUNK_ROWS)
}

/// Half the fan-out of the chunk index (v1 B-tree) of every dataset (HDF5's default is 32):
/// a smaller node keeps the library's per-dataset memory small when a trace has thousands
/// of channels; a 1-D dataset of 1e6 rows in 4096-row chunks still has a tree of depth 3.
pub const CHUNK_BTREE_K: u32 = 4;

/// Deflate (gzip) level of every dataset.
pub const DEFLATE_LEVEL: u8 = 1;
/// Path of the case-file dataset.
pub const CASE_TOML_PATH: &str = "input/case.toml";

/// HDF5 exporter, see the module documentation(self).
#[derive(Debug)]
pub struct Hdf5Sink {
    path: PathBuf,
    chunk_rows: usize,
    inner: Option<Inner>,
    /// Rows in the file once finished.
    stored: u64,
}

#[derive(Debug)]
struct Inner {
    file: File,
    /// A plain descriptor of the same file, for `fsync` and space reservations.
    sync: Option<std::fs::File>,
    /// Set when a reservation found the disk full: nothing more is written (module docs).
    disk_full: Option<String>,
    datasets: Vec<Dataset>,
    /// Rows per chunk of every dataset (set by `start`).
    chunk: usize,
    names: Vec<String>,
    /// Per channel, rows not yet written to the file.
    buffers: Vec<Vec<f64>>,
    rows_written: u64,
    /// Further tables of their own length ([`ChannelSink::add_table`]).
    extra: Vec<ExtraTable>,
}

/// Rows per chunk of the datasets of a further table.
pub const EXTRA_CHUNK_ROWS: usize = 256;

/// A further table of the file: datasets of one length, extended as its rows arrive.
#[derive(Debug)]
struct ExtraTable {
    datasets: Vec<Dataset>,
    names: Vec<String>,
    buffers: Vec<Vec<f64>>,
    rows_written: u64,
}

/// Create the chunked, compressed, extendable 1-D dataset of `ch` with its attributes.
fn create_channel(
    file: &File,
    path: &Path,
    ch: &Channel,
    chunk: usize,
) -> Result<(Dataset, String), OutputError> {
    let name = ch.path.trim_matches('/').to_owned();
    let ds = file
        .new_dataset::<f64>()
        .chunk(chunk)
        .shuffle()
        .deflate(DEFLATE_LEVEL)
        .fill_value(f64::NAN)
        .shape(SimpleExtents::resizable([0]))
        .create(name.as_str())
        .map_err(|e| OutputError::hdf5(path, format!("create dataset /{name}"), e))?;
    put_scalar_attr(&ds, "units", &ascii(&ch.units))
        .and_then(|()| put_scalar_attr(&ds, "long_name", &ascii(&ch.long_name)))
        .map_err(|e| OutputError::hdf5(path, format!("write attributes of /{name}"), e))?;
    Ok((ds, name))
}

/// Whether `values` are a whole number of `n`-channel rows.
fn whole_rows(path: &Path, values: usize, n: usize) -> Result<(), OutputError> {
    if values.is_multiple_of(n) {
        Ok(())
    } else {
        Err(OutputError::invalid(
            path,
            format!("append of {values} values is not a whole number of {n}-channel rows"),
        ))
    }
}

/// Overwrite-or-create a scalar attribute `name` of `loc` holding `value`.
fn put_scalar_attr<T: H5Type>(loc: &Location, name: &str, value: &T) -> ::hdf5::Result<()> {
    let dtype = Datatype::from_type::<T>()?;
    if loc.attr_names()?.iter().any(|n| n == name) {
        let attr = loc.attr(name)?;
        if attr.is_scalar() && attr.dtype()? == dtype {
            return attr.as_writer().write_scalar(value);
        }
        loc.delete_attr(name)?;
    }
    loc.new_attr::<T>()
        .shape(())
        .create(name)?
        .as_writer()
        .write_scalar(value)
}

/// An ASCII variable-length string, `s` transliterated if needed.
fn ascii(s: &str) -> VarLenAscii {
    let t = to_ascii(s);
    // `to_ascii` returns NUL-free ASCII, which `from_ascii` accepts.
    VarLenAscii::from_ascii(&t).unwrap_or_default()
}

/// Write `value` as attribute `name` of `loc` (strings ASCII when they are, UTF-8 otherwise).
fn put_attr(loc: &Location, name: &str, value: &AttrValue) -> ::hdf5::Result<()> {
    match value {
        AttrValue::Str(s) if s.is_ascii() && !s.contains('\0') => {
            put_scalar_attr(loc, name, &ascii(s))
        }
        AttrValue::Str(s) => {
            let u = s.replace('\0', " ");
            let v: VarLenUnicode = u.parse().map_err(|e| ::hdf5::Error::from(format!("{e}")))?;
            put_scalar_attr(loc, name, &v)
        }
        AttrValue::F64(v) => put_scalar_attr(loc, name, v),
        AttrValue::U64(v) => put_scalar_attr(loc, name, v),
        AttrValue::Bool(v) => put_scalar_attr(loc, name, v),
    }
}

impl Inner {
    fn root_attr(&self, path: &Path, name: &str, value: &AttrValue) -> Result<(), OutputError> {
        put_attr(&self.file, name, value)
            .map_err(|e| OutputError::hdf5(path, format!("write attribute /{name}"), e))
    }

    /// Write every buffered row. Idempotent on failure: the buffers are kept and the same
    /// rows go to the same place on the next try.
    fn write_buffers(&mut self, path: &Path) -> Result<(), OutputError> {
        let n = self.buffers.first().map_or(0, Vec::len);
        if self.disk_full.is_some() {
            for buf in &mut self.buffers {
                buf.clear();
            }
        }
        if n == 0 || self.disk_full.is_some() {
            return Ok(());
        }
        let start = usize::try_from(self.rows_written)
            .map_err(|_| OutputError::invalid(path, "dataset length overflows usize"))?;
        let end = start + n;
        self.reserve_rows(path, start, end)?;
        for ((ds, buf), name) in self.datasets.iter().zip(&self.buffers).zip(&self.names) {
            ds.resize(end)
                .map_err(|e| OutputError::hdf5(path, format!("extend dataset /{name}"), e))?;
            ds.write_slice(buf.as_slice(), start..end)
                .map_err(|e| OutputError::hdf5(path, format!("write dataset /{name}"), e))?;
        }
        for buf in &mut self.buffers {
            buf.clear();
        }
        self.rows_written = end as u64;
        Ok(())
    }

    /// Write the buffered rows of every further table (dropped once the disk was full).
    fn write_extra(&mut self, path: &Path) -> Result<(), OutputError> {
        for t in 0..self.extra.len() {
            let n = self.extra[t].buffers.first().map_or(0, Vec::len);
            if self.disk_full.is_some() {
                self.extra[t].buffers.iter_mut().for_each(Vec::clear);
                continue;
            }
            if n == 0 {
                continue;
            }
            let width = self.extra[t].names.len() as u64;
            let bytes = (n + EXTRA_CHUNK_ROWS) as u64 * 8 * width;
            self.reserve_bytes(path, bytes + bytes / 64 + 512 * width)?;
            let table = &mut self.extra[t];
            let start = usize::try_from(table.rows_written)
                .map_err(|_| OutputError::invalid(path, "dataset length overflows usize"))?;
            let end = start + n;
            for ((ds, buf), name) in table.datasets.iter().zip(&table.buffers).zip(&table.names) {
                ds.resize(end)
                    .map_err(|e| OutputError::hdf5(path, format!("extend dataset /{name}"), e))?;
                ds.write_slice(buf.as_slice(), start..end)
                    .map_err(|e| OutputError::hdf5(path, format!("write dataset /{name}"), e))?;
            }
            table.buffers.iter_mut().for_each(Vec::clear);
            table.rows_written = end as u64;
        }
        Ok(())
    }

    fn flush(&mut self, path: &Path) -> Result<(), OutputError> {
        self.write_buffers(path)?;
        self.write_extra(path)?;
        self.reserve_bytes(path, 0)?;
        self.root_attr(path, "steps_written", &AttrValue::U64(self.rows_written))?;
        self.file
            .flush()
            .map_err(|e| OutputError::hdf5(path, "flush file", e))?;
        if let Some(f) = &self.sync {
            f.sync_data()
                .map_err(|e| OutputError::io(path, "fsync", e))?;
        }
        Ok(())
    }

    /// Reserve the space rows `start..end` can take in every dataset (the whole chunks they
    /// touch, uncompressed, plus 1/64 and the chunk index), see [`super::reserve`].
    fn reserve_rows(&mut self, path: &Path, start: usize, end: usize) -> Result<(), OutputError> {
        let chunk = self.chunk.max(1);
        let rows = (end - start / chunk * chunk) as u64;
        let bytes = rows * 8 * self.names.len() as u64;
        self.reserve_bytes(path, bytes + bytes / 64 + 512 * self.names.len() as u64)
    }

    /// Reserve `bytes` plus the closing margin past the end of the file. The first full-disk
    /// failure is returned and stops all further writing: buffered rows are dropped and later
    /// calls succeed without writing, so that the file can still be closed (module docs).
    fn reserve_bytes(&mut self, path: &Path, bytes: u64) -> Result<(), OutputError> {
        use super::reserve::{is_disk_full, reserve, CLOSING_MARGIN};
        let (Some(f), None) = (&self.sync, &self.disk_full) else {
            return Ok(());
        };
        let len = bytes + CLOSING_MARGIN;
        match reserve(f, len) {
            Ok(_) => Ok(()),
            Err(e) => {
                let full = is_disk_full(&e);
                let err = OutputError::io(
                    path,
                    format!("reserve {len} bytes of disk space for the next rows"),
                    e,
                );
                if full {
                    self.disk_full = Some(format!(
                        "disk full: {err}; the file holds the {} rows written before",
                        self.rows_written
                    ));
                    for buf in &mut self.buffers {
                        buf.clear();
                    }
                }
                Err(err)
            }
        }
    }

    /// The status to record: incomplete with the disk-full reason once the disk was full;
    /// `steps_written` is always the rows actually in the datasets.
    fn final_status(&self, status: &RunStatus) -> RunStatus {
        match &self.disk_full {
            Some(why) => RunStatus::stopped(self.rows_written, why.clone()),
            None => RunStatus {
                steps_written: self.rows_written,
                ..status.clone()
            },
        }
    }

    fn has_root_attr(&self, name: &str) -> bool {
        self.file
            .attr_names()
            .map(|names| names.iter().any(|n| n == name))
            .unwrap_or(false)
    }
}

impl Hdf5Sink {
    /// Create (truncate) the HDF5 file at `path`, its parent directory if missing, with
    /// `complete = false` and, when given, `/input/case.toml` holding `input_case_toml`.
    pub fn create(path: &Path, input_case_toml: Option<&str>) -> Result<Self, OutputError> {
        ensure_parent_dir(path)?;
        let file = File::with_options()
            .with_fapl(|fapl| fapl.file_locking(false).chunk_cache(0, 0, 1.0))
            .with_fcpl(|fcpl| {
                fcpl.file_space_strategy(FileSpaceStrategy::PageAggregation)
                    .istore_k(CHUNK_BTREE_K)
            })
            .create(path)
            .map_err(|e| OutputError::hdf5(path, "create file", e))?;
        let sync = std::fs::OpenOptions::new().write(true).open(path).ok();
        let inner = Inner {
            file,
            sync,
            disk_full: None,
            datasets: Vec::new(),
            chunk: DEFAULT_CHUNK_ROWS,
            names: Vec::new(),
            buffers: Vec::new(),
            rows_written: 0,
            extra: Vec::new(),
        };
        inner.root_attr(path, "complete", &AttrValue::Bool(false))?;
        inner.root_attr(path, "steps_written", &AttrValue::U64(0))?;
        if let Some(text) = input_case_toml {
            let v: VarLenUnicode = text
                .replace('\0', " ")
                .parse()
                .map_err(|e| OutputError::invalid(path, format!("case file text: {e}")))?;
            let ds = inner
                .file
                .new_dataset::<VarLenUnicode>()
                .shape(())
                .create(CASE_TOML_PATH)
                .map_err(|e| {
                    OutputError::hdf5(path, format!("create dataset /{CASE_TOML_PATH}"), e)
                })?;
            ds.as_writer().write_scalar(&v).map_err(|e| {
                OutputError::hdf5(path, format!("write dataset /{CASE_TOML_PATH}"), e)
            })?;
            put_scalar_attr(&ds, "units", &ascii("1"))
                .and_then(|()| {
                    put_scalar_attr(&ds, "long_name", &ascii("the case file as run (TOML text)"))
                })
                .map_err(|e| {
                    OutputError::hdf5(path, format!("write attributes of /{CASE_TOML_PATH}"), e)
                })?;
        }
        Ok(Hdf5Sink {
            path: path.to_owned(),
            chunk_rows: DEFAULT_CHUNK_ROWS,
            inner: Some(inner),
            stored: 0,
        })
    }

    /// Continue the file at `path` written by a sink of `channels` (and of the further
    /// tables `tables`, in [`ChannelSink::add_table`] order) from its first `rows` rows (and
    /// `tables[i].1` rows of each table), as they were after a flush: every dataset is cut
    /// back to those rows (rows written after them are dropped), `complete` is set `false`,
    /// `steps_written` to `rows`, and an earlier `stop_reason` is removed. The sink is then
    /// started: the next [`append`](ChannelSink::append) continues at row `rows`, and the
    /// tables are 0, 1, … for [`append_table`](ChannelSink::append_table). Refused when a
    /// dataset is missing or holds fewer rows.
    pub fn reopen(
        path: &Path,
        channels: &[Channel],
        rows: u64,
        tables: &[(&[Channel], u64)],
        chunk_rows: usize,
    ) -> Result<Self, OutputError> {
        let file = File::with_options()
            .with_fapl(|fapl| fapl.file_locking(false).chunk_cache(0, 0, 1.0))
            .open_rw(path)
            .map_err(|e| OutputError::hdf5(path, "open to continue", e))?;
        let open = |ch: &Channel, rows: u64| -> Result<(Dataset, String), OutputError> {
            let name = ch.path.trim_matches('/').to_owned();
            let ds = file
                .dataset(&name)
                .map_err(|e| OutputError::hdf5(path, format!("open dataset /{name}"), e))?;
            let len = ds.shape().first().copied().unwrap_or(0) as u64;
            if ds.ndim() != 1 || len < rows {
                return Err(OutputError::invalid(
                    path,
                    format!(
                        "dataset /{name} holds {len} rows, not the {rows} the checkpoint recorded"
                    ),
                ));
            }
            Ok((ds, name))
        };
        let to_len = |rows: u64| {
            usize::try_from(rows)
                .map_err(|_| OutputError::invalid(path, "dataset length overflows usize"))
        };
        let chunk = chunk_rows.max(1);
        let (mut datasets, mut names, mut buffers) = (Vec::new(), Vec::new(), Vec::new());
        for ch in channels {
            let (ds, name) = open(ch, rows)?;
            datasets.push(ds);
            names.push(name);
            buffers.push(Vec::with_capacity(chunk));
        }
        let mut extra = Vec::new();
        for (chs, n) in tables {
            let mut t = ExtraTable {
                datasets: Vec::new(),
                names: Vec::new(),
                buffers: Vec::new(),
                rows_written: *n,
            };
            for ch in *chs {
                let (ds, name) = open(ch, *n)?;
                t.datasets.push(ds);
                t.names.push(name);
                t.buffers.push(Vec::with_capacity(EXTRA_CHUNK_ROWS));
            }
            extra.push(t);
        }
        // every check passed: only now is the file changed
        for (ds, name) in datasets.iter().zip(&names) {
            ds.resize(to_len(rows)?)
                .map_err(|e| OutputError::hdf5(path, format!("cut dataset /{name}"), e))?;
        }
        for t in &extra {
            for (ds, name) in t.datasets.iter().zip(&t.names) {
                ds.resize(to_len(t.rows_written)?)
                    .map_err(|e| OutputError::hdf5(path, format!("cut dataset /{name}"), e))?;
            }
        }
        let sync = std::fs::OpenOptions::new().write(true).open(path).ok();
        let inner = Inner {
            file,
            sync,
            disk_full: None,
            datasets,
            chunk,
            names,
            buffers,
            rows_written: rows,
            extra,
        };
        if inner.has_root_attr("stop_reason") {
            inner
                .file
                .delete_attr("stop_reason")
                .map_err(|e| OutputError::hdf5(path, "remove attribute /stop_reason", e))?;
        }
        inner.root_attr(path, "complete", &AttrValue::Bool(false))?;
        inner.root_attr(path, "steps_written", &AttrValue::U64(rows))?;
        let mut sink = Hdf5Sink {
            path: path.to_owned(),
            chunk_rows: chunk,
            inner: Some(inner),
            stored: 0,
        };
        sink.flush()?;
        Ok(sink)
    }

    /// Use chunks of `rows` rows (at least 1) instead of [`DEFAULT_CHUNK_ROWS`]; before
    /// [`start`](ChannelSink::start).
    pub fn with_chunk_rows(mut self, rows: usize) -> Self {
        self.chunk_rows = rows.max(1);
        self
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Rows appended so far (written or buffered).
    pub fn rows_appended(&self) -> u64 {
        self.inner.as_ref().map_or(0, |i| {
            i.rows_written + i.buffers.first().map_or(0, Vec::len) as u64
        })
    }

    fn inner(&mut self) -> Result<&mut Inner, OutputError> {
        match self.inner.as_mut() {
            Some(i) => Ok(i),
            None => Err(OutputError::invalid(
                &self.path,
                "HDF5 output already finished",
            )),
        }
    }
}

impl ChannelSink for Hdf5Sink {
    fn start(
        &mut self,
        channels: &[Channel],
        attrs: &[(String, AttrValue)],
    ) -> Result<(), OutputError> {
        let path = self.path.clone();
        let chunk = self.chunk_rows;
        let inner = self.inner()?;
        if !inner.names.is_empty() {
            return Err(OutputError::invalid(&path, "start called twice"));
        }
        validate_channels(&path, channels)?;
        inner.chunk = chunk;
        inner.reserve_bytes(&path, 4096 * channels.len() as u64)?;
        for ch in channels {
            let (ds, name) = create_channel(&inner.file, &path, ch, chunk)?;
            inner.datasets.push(ds);
            inner.names.push(name);
            inner.buffers.push(Vec::with_capacity(chunk));
        }
        for (name, value) in attrs {
            inner.root_attr(&path, name, value)?;
        }
        inner.root_attr(&path, "complete", &AttrValue::Bool(false))?;
        inner.root_attr(&path, "steps_written", &AttrValue::U64(inner.rows_written))
    }

    fn append(&mut self, rows: &[f64]) -> Result<(), OutputError> {
        let path = self.path.clone();
        let chunk = self.chunk_rows;
        let inner = self.inner()?;
        let n = inner.names.len();
        if n == 0 {
            return Err(OutputError::invalid(&path, "append before start"));
        }
        whole_rows(&path, rows.len(), n)?;
        let mut rest = rows;
        while !rest.is_empty() {
            let buffered = inner.buffers[0].len();
            let take = chunk.saturating_sub(buffered).max(1).min(rest.len() / n);
            let (now, later) = rest.split_at(take * n);
            for row in now.chunks_exact(n) {
                for (buf, &v) in inner.buffers.iter_mut().zip(row) {
                    buf.push(v);
                }
            }
            if inner.buffers[0].len() >= chunk {
                inner.write_buffers(&path)?;
            }
            rest = later;
        }
        Ok(())
    }

    fn set_attr(&mut self, name: &str, value: AttrValue) -> Result<(), OutputError> {
        let path = self.path.clone();
        self.inner()?.root_attr(&path, name, &value)
    }

    fn flush(&mut self) -> Result<(), OutputError> {
        let path = self.path.clone();
        self.inner()?.flush(&path)
    }

    fn rows_stored(&self) -> u64 {
        self.inner.as_ref().map_or(self.stored, |i| i.rows_written)
    }

    fn add_table(&mut self, channels: &[Channel]) -> Result<Option<usize>, OutputError> {
        let path = self.path.clone();
        let inner = self.inner()?;
        validate_channels(&path, channels)?;
        let clash = channels.iter().find(|c| {
            let p = c.path.trim_matches('/');
            inner.names.iter().any(|n| n == p)
                || inner.extra.iter().any(|t| t.names.iter().any(|n| n == p))
        });
        if let Some(c) = clash {
            return Err(OutputError::invalid(
                &path,
                format!("channel path {:?} is already in the file", c.path),
            ));
        }
        inner.reserve_bytes(&path, 4096 * channels.len() as u64)?;
        let mut table = ExtraTable {
            datasets: Vec::new(),
            names: Vec::new(),
            buffers: Vec::new(),
            rows_written: 0,
        };
        for ch in channels {
            let (ds, name) = create_channel(&inner.file, &path, ch, EXTRA_CHUNK_ROWS)?;
            table.datasets.push(ds);
            table.names.push(name);
            table.buffers.push(Vec::with_capacity(EXTRA_CHUNK_ROWS));
        }
        inner.extra.push(table);
        Ok(Some(inner.extra.len() - 1))
    }

    fn append_table(&mut self, table: usize, rows: &[f64]) -> Result<(), OutputError> {
        let path = self.path.clone();
        let inner = self.inner()?;
        let Some(t) = inner.extra.get_mut(table) else {
            return Err(OutputError::invalid(&path, format!("no table {table}")));
        };
        let n = t.names.len();
        whole_rows(&path, rows.len(), n)?;
        for row in rows.chunks_exact(n) {
            for (buf, &v) in t.buffers.iter_mut().zip(row) {
                buf.push(v);
            }
        }
        if t.buffers[0].len() >= EXTRA_CHUNK_ROWS {
            inner.write_extra(&path)?;
        }
        Ok(())
    }

    fn set_group_attrs(
        &mut self,
        group: &str,
        attrs: &[(String, AttrValue)],
    ) -> Result<(), OutputError> {
        let path = self.path.clone();
        let inner = self.inner()?;
        let g = group.trim_matches('/');
        let loc = match inner.file.group(g) {
            Ok(loc) => loc,
            Err(_) => inner
                .file
                .create_group(g)
                .map_err(|e| OutputError::hdf5(&path, format!("create group /{g}"), e))?,
        };
        for (name, value) in attrs {
            put_attr(&loc, name, value)
                .map_err(|e| OutputError::hdf5(&path, format!("write attribute /{g}/{name}"), e))?;
        }
        Ok(())
    }

    fn finish(&mut self, status: &RunStatus) -> Result<(), OutputError> {
        let path = self.path.clone();
        self.inner()?.write_buffers(&path)?;
        self.inner()?.write_extra(&path)?;
        let Some(inner) = self.inner.take() else {
            return Err(OutputError::invalid(&path, "HDF5 output already finished"));
        };
        let status = inner.final_status(status);
        self.stored = status.steps_written;
        if let Some(reason) = &status.stop_reason {
            inner.root_attr(&path, "stop_reason", &AttrValue::Str(reason.clone()))?;
        }
        inner.root_attr(
            &path,
            "steps_written",
            &AttrValue::U64(status.steps_written),
        )?;
        inner.root_attr(&path, "complete", &AttrValue::Bool(status.complete))?;
        inner
            .file
            .flush()
            .map_err(|e| OutputError::hdf5(&path, "flush file", e))?;
        let Inner {
            file,
            sync,
            datasets,
            extra,
            ..
        } = inner;
        drop(datasets);
        drop(extra);
        file.close()
            .map_err(|e| OutputError::hdf5(&path, "close file", e))?;
        if let Some(f) = sync {
            f.sync_all()
                .map_err(|e| OutputError::io(&path, "fsync", e))?;
        }
        Ok(())
    }
}

impl Drop for Hdf5Sink {
    fn drop(&mut self) {
        let Some(mut inner) = self.inner.take() else {
            return;
        };
        let path = self.path.clone();
        if !inner.has_root_attr("stop_reason") {
            let _ = inner.root_attr(
                &path,
                "stop_reason",
                &AttrValue::from("output closed before the run finished"),
            );
        }
        if let Err(e) = inner.flush(&path) {
            use std::io::Write;
            // never panics (a closed or full stderr is not a reason to abort in a drop)
            let _ = writeln!(std::io::stderr(), "warning: {e}");
        }
    }
}
