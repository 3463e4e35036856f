//! [`Hdf5Sink`]: the SPEC §6 `simulate` HDF5 layout, written as the run goes.
//!
//! * one 1-D `float64` dataset per [`Channel`] at [`Channel::path`] (intermediate groups are
//!   created), chunked ([`DEFAULT_CHUNK_ROWS`] rows), shuffle + deflate (level 1: on the paper
//!   machine's trace 16 % faster to write than level 4, for a file 0.7 % larger; the trace's
//!   chunks shuffled and deflated by the sink and written whole, `chunks`),
//!   unlimited maximum size and extended as rows arrive; unwritten space reads as NaN;
//! * every dataset carries ASCII `units` and `long_name` attributes (non-ASCII text is
//!   transliterated by [`to_ascii`](super::to_ascii));
//! * root attributes: those given to [`start`](ChannelSink::start) (software, version,
//!   format_version, created_utc, command_line, dt_s, every, history, tolerance, …), plus
//!   `complete` (`false` from creation, `true` only after a clean
//!   [`finish`](ChannelSink::finish)), `steps_written` (rows in every dataset, updated by
//!   every [`flush`](ChannelSink::flush)) and `stop_reason` when the run stopped early;
//! * optionally `/input/case.toml`, a scalar variable-length UTF-8 string dataset.
//!
//! The file is valid HDF5 from its first appearance at its path: it is built in a hidden
//! sibling (`.<name>.<pid>.tmp`) — root attributes with `complete = false`, `/input/case.toml`,
//! every dataset of [`start`](ChannelSink::start) and [`add_table`](ChannelSink::add_table) —
//! and moved to the path, flushed, at the first [`append`](ChannelSink::append),
//! [`append_table`](ChannelSink::append_table), [`flush`](ChannelSink::flush) or
//! [`finish`](ChannelSink::finish); a sink dropped before leaves nothing at the path (a
//! process killed before leaves only the hidden sibling).
//!
//! The file format is HDF5 1.8's (superblock version 2, no SWMR flags): an object with many
//! attributes (`/summary`, a few per channel) keeps them in dense, name-indexed storage, so
//! writing them takes time linear in their number (the earliest format scans the object
//! header on every attribute added: 62 s for the 15 000 attributes of 200 observed points).
//!
//! Rows are buffered in memory per channel and written one chunk at a time; `flush` writes
//! the partial buffers too, calls `H5Fflush` and `fsync`s the file, so that after it another
//! process (h5py) can read every row so far, even if this process is then killed. HDF5 file
//! locking is disabled for the writer so readers may open the file while the run continues,
//! and no SWMR consistency flags are set (they would make a killed writer's file unopenable
//! without `h5clear`).
//!
//! HDF5's chunk cache is off: every block of rows goes to the file when written (the memory of
//! a trace is this sink's own buffers, one chunk per channel), and before each block the space
//! it can take is reserved past the end of the file ([`super::reserve`]); on a full disk the
//! rows that still fit are written (the further tables' buffered rows, then as many of the
//! block's rows as the space left holds), nothing more is written, and the file is closed with
//! `complete = false` and a `stop_reason` naming the path and the OS error. Attributes of a
//! group written after that ([`set_group_attrs`](ChannelSink::set_group_attrs), `/summary`)
//! get `not_in_file`, saying which rows the file lacks of the run they describe; when they do
//! not fit either they are not written and `stop_reason` says so. When not even the skeleton
//! fits, the path gets the smallest honest file (root attributes, `steps_written = 0`,
//! `stop_reason`), or nothing when that does not fit either. File space is allocated by aggregation without reuse of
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
use ::hdf5::types::VarLenUnicode;
use ::hdf5::{Dataset, File, SimpleExtents};

mod attrs;
mod chunks;
mod reopen;
mod rows;
mod space;
use attrs::{ascii, attrs_bytes, put_attr, put_attrs, put_scalar_attr};
use chunks::ChunkWriter;
use space::{closing_margin, write_tombstone};

use super::reserve::CLOSING_MARGIN;
use super::{ensure_parent_dir, validate_channels};
use super::{AttrValue, Channel, ChannelSink, OutputError, RunStatus};

/// Rows per chunk (32 KiB of `f64` per dataset chunk).
pub const DEFAULT_CHUNK_ROWS: usize = 4096;
/// Fewest rows per chunk [`chunk_rows_for`] chooses (2 KiB of `f64`: compression and the chunk
/// index stay efficient).
pub const MIN_CHUNK_ROWS: usize = 256;
/// Row-buffer memory [`chunk_rows_for`] aims at over all channels of a trace (the rows not yet
/// written; the chunk writer keeps as much again, each channel's chunk still filling).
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
    /// The hidden sibling the file is built in until it is published at `path` (module docs).
    building: Option<PathBuf>,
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
    /// Writes the main table's chunks whole (submodule `chunks`).
    chunks: ChunkWriter,
    rows_written: u64,
    /// The last value of channel `time` written (when the first channel is `time`).
    last_time: Option<f64>,
    /// Further tables of their own length ([`ChannelSink::add_table`]).
    extra: Vec<ExtraTable>,
    /// Bytes every reservation keeps free for closing: [`CLOSING_MARGIN`] plus
    /// [`CLOSING_BYTES_PER_CHANNEL`] per dataset (the `/summary` attributes grow with them).
    closing: u64,
}

/// Bytes of closing margin per dataset on top of [`CLOSING_MARGIN`] before a block of rows
/// (the `/summary` attributes, a few per channel, and the chunk index updates at close).
pub const CLOSING_BYTES_PER_CHANNEL: u64 = 512;

/// Bytes reserved per dataset for creating it (object header, attributes, link).
pub const SKELETON_BYTES_PER_CHANNEL: u64 = 1024;

/// The smaller closing margin of the skeleton and of a flush: the root attributes only
/// (`/summary`, when it no longer fits, is not written and `stop_reason` says so), so that a
/// nearly full disk still gets the whole skeleton, valid and honest, with no rows.
pub const SKELETON_CLOSING: u64 = 32 * 1024;

/// Rows per chunk of the datasets of a further table.
pub const EXTRA_CHUNK_ROWS: usize = 256;

/// A further table of the file: datasets of one length, extended as its rows arrive.
#[derive(Debug)]
struct ExtraTable {
    datasets: Vec<Dataset>,
    names: Vec<String>,
    buffers: Vec<Vec<f64>>,
    chunks: ChunkWriter,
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

/// The file-access properties of every file: no HDF5 file locking (readers may open the file
/// while the run continues), no chunk cache, and the HDF5 1.8 file format: an object with
/// many attributes (`/summary`) keeps them in dense, name-indexed storage, so that adding one
/// does not scan all the others (the earliest format stores them all in the object header and
/// makes writing `n` attributes take time in `n^2`); no SWMR flags (HDF5 1.10 format).
fn file_access(
    fapl: &mut ::hdf5::plist::file_access::FileAccessBuilder,
) -> &mut ::hdf5::plist::file_access::FileAccessBuilder {
    use ::hdf5::plist::file_access::LibraryVersion;
    fapl.file_locking(false)
        .chunk_cache(0, 0, 1.0)
        .libver_bounds(LibraryVersion::V18, LibraryVersion::V110)
}

impl Inner {
    fn root_attr(&self, path: &Path, name: &str, value: &AttrValue) -> Result<(), OutputError> {
        put_attr(&self.file, name, value)
            .map_err(|e| OutputError::hdf5(path, format!("write attribute /{name}"), e))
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

    /// Rows of each further table in the file.
    fn extra_rows(&self) -> Vec<u64> {
        self.extra.iter().map(|t| t.rows_written).collect()
    }

    fn has_root_attr(&self, name: &str) -> bool {
        self.file
            .attr_names()
            .map(|names| names.iter().any(|n| n == name))
            .unwrap_or(false)
    }
}

impl Hdf5Sink {
    /// Create the HDF5 file to be published at `path` (its parent directory created if
    /// missing), with `complete = false` and, when given, `/input/case.toml` holding
    /// `input_case_toml`. The file is built in a hidden sibling and appears at `path` (replacing
    /// a file there) only once its whole skeleton is flushed: at the first
    /// [`append`](ChannelSink::append), [`append_table`](ChannelSink::append_table),
    /// [`flush`](ChannelSink::flush) or [`finish`](ChannelSink::finish) (module docs).
    pub fn create(path: &Path, input_case_toml: Option<&str>) -> Result<Self, OutputError> {
        ensure_parent_dir(path)?;
        let building = super::atomic_target(path);
        let result = Self::build(path, &building, input_case_toml);
        if result.is_err() {
            let _ = std::fs::remove_file(&building);
        }
        result
    }

    fn build(
        path: &Path,
        building: &Path,
        input_case_toml: Option<&str>,
    ) -> Result<Self, OutputError> {
        let file = File::with_options()
            .with_fapl(file_access)
            .with_fcpl(|fcpl| {
                fcpl.file_space_strategy(FileSpaceStrategy::PageAggregation)
                    .istore_k(CHUNK_BTREE_K)
            })
            .create(building)
            .map_err(|e| OutputError::hdf5(path, "create file", e))?;
        let sync = std::fs::OpenOptions::new().write(true).open(building).ok();
        let mut inner = Inner {
            file,
            sync,
            disk_full: None,
            datasets: Vec::new(),
            chunk: DEFAULT_CHUNK_ROWS,
            names: Vec::new(),
            buffers: Vec::new(),
            chunks: ChunkWriter::new(DEFAULT_CHUNK_ROWS, DEFLATE_LEVEL, Vec::new()),
            rows_written: 0,
            last_time: None,
            extra: Vec::new(),
            closing: closing_margin(0),
        };
        let text_len = input_case_toml.map_or(0, str::len) as u64;
        if let Err(e) = inner.reserve_with(path, 2 * text_len + 4096, SKELETON_CLOSING) {
            if let Some(why) = inner.disk_full.take() {
                drop(inner);
                let _ = std::fs::remove_file(building);
                write_tombstone(path, &why);
            }
            return Err(e);
        }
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
            building: Some(building.to_owned()),
            chunk_rows: DEFAULT_CHUNK_ROWS,
            inner: Some(inner),
            stored: 0,
        })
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

    /// Flush the file built so far and move it from its hidden sibling to the path: from then
    /// on the file at the path is valid HDF5 after every flush (module docs). Once only.
    fn publish(&mut self) -> Result<(), OutputError> {
        let Some(building) = self.building.clone() else {
            return Ok(());
        };
        let path = self.path.clone();
        self.inner()?.flush(&path)?;
        std::fs::rename(&building, &path).map_err(|e| {
            OutputError::io(
                &path,
                format!("rename {} into place", building.display()),
                e,
            )
        })?;
        self.building = None;
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            // the new name durable too (best effort: some file systems refuse a directory fsync)
            let _ = std::fs::File::open(dir).and_then(|d| d.sync_all());
        }
        Ok(())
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
        inner.chunks = ChunkWriter::new(chunk, DEFLATE_LEVEL, Vec::new());
        inner.closing = closing_margin(channels.len());
        inner.reserve_with(
            &path,
            SKELETON_BYTES_PER_CHANNEL * channels.len() as u64,
            SKELETON_CLOSING,
        )?;
        for ch in channels {
            let (ds, name) = create_channel(&inner.file, &path, ch, chunk)?;
            inner.datasets.push(ds);
            inner.names.push(name);
            inner.buffers.push(Vec::with_capacity(chunk));
            inner.chunks.push_dataset();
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
        if self.inner()?.names.is_empty() {
            return Err(OutputError::invalid(&path, "append before start"));
        }
        self.publish()?;
        let inner = self.inner()?;
        let n = inner.names.len();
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
        if self.building.is_some() {
            return self.publish();
        }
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
        let width: usize = inner.extra.iter().map(|t| t.names.len()).sum();
        inner.closing = closing_margin(inner.names.len() + width + channels.len());
        inner.reserve_with(
            &path,
            SKELETON_BYTES_PER_CHANNEL * channels.len() as u64,
            SKELETON_CLOSING,
        )?;
        let mut table = ExtraTable {
            datasets: Vec::new(),
            names: Vec::new(),
            buffers: Vec::new(),
            chunks: ChunkWriter::new(EXTRA_CHUNK_ROWS, DEFLATE_LEVEL, Vec::new()),
            rows_written: 0,
        };
        for ch in channels {
            let (ds, name) = create_channel(&inner.file, &path, ch, EXTRA_CHUNK_ROWS)?;
            table.datasets.push(ds);
            table.names.push(name);
            table.buffers.push(Vec::with_capacity(EXTRA_CHUNK_ROWS));
            table.chunks.push_dataset();
        }
        inner.extra.push(table);
        Ok(Some(inner.extra.len() - 1))
    }

    fn append_table(&mut self, table: usize, rows: &[f64]) -> Result<(), OutputError> {
        let path = self.path.clone();
        self.publish()?;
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
        // the space these attributes take, reserved (the disk may be full by now)
        if let Some(f) = &inner.sync {
            if let Err(e) = super::reserve::reserve(f, attrs_bytes(attrs) + SKELETON_CLOSING) {
                let err = OutputError::io(
                    &path,
                    format!("reserve disk space for the attributes of /{g}"),
                    e,
                );
                let before = inner.disk_full.take().unwrap_or_else(|| {
                    format!("disk full: the file holds all {} rows", inner.rows_written)
                });
                inner.disk_full = Some(format!("{before}; /{g} not written: {err}"));
                return Err(err);
            }
        }
        let mut all = attrs.to_vec();
        if inner.disk_full.is_some() {
            // the values describe the run as computed: say what of it the file lacks
            let upto = inner
                .last_time
                .map_or_else(String::new, |t| format!(", to t = {t} s"));
            let tables = inner.extra_rows();
            all.push((
                "not_in_file".to_owned(),
                AttrValue::Str(format!(
                    "the disk filled: these values describe the run as computed up to its stop, \
                     but the file holds only its first {} rows{upto}{}",
                    inner.rows_written,
                    if tables.is_empty() {
                        String::new()
                    } else {
                        format!(" and {tables:?} rows of the further tables (/tracking)")
                    }
                )),
            ));
        }
        put_attrs(&loc, &all).map_err(|(name, e)| {
            OutputError::hdf5(&path, format!("write attribute /{g}/{name}"), e)
        })
    }

    fn finish(&mut self, status: &RunStatus) -> Result<(), OutputError> {
        let path = self.path.clone();
        self.inner()?.write_buffers(&path)?;
        self.inner()?.write_extra(&path)?;
        self.publish()?;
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
        if let Some(building) = self.building.take() {
            // never published: nothing of the run is at the path; a full disk leaves the
            // smallest file that says so
            let why = inner.disk_full.clone();
            drop(inner);
            let _ = std::fs::remove_file(&building);
            if let Some(why) = why {
                write_tombstone(&path, &why);
            }
            return;
        }
        let flushed = inner.flush(&path);
        if !inner.has_root_attr("stop_reason") {
            let why = inner
                .disk_full
                .clone()
                .unwrap_or_else(|| "output closed before the run finished".to_owned());
            let _ = inner.root_attr(&path, "stop_reason", &AttrValue::Str(why));
        }
        let closed = flushed.and_then(|()| {
            inner
                .file
                .flush()
                .map_err(|e| OutputError::hdf5(&path, "flush file", e))
        });
        if let Err(e) = closed {
            use std::io::Write;
            // never panics (a closed or full stderr is not a reason to abort in a drop)
            let _ = writeln!(std::io::stderr(), "warning: {e}");
        }
    }
}
