//! [`CsvSink`]: a plain CSV table, one header line of [`Channel::csv_name`]s then one line per
//! row.
//!
//! Numbers use Rust's `{}` formatting of `f64`, the shortest decimal string that reads back
//! to the same bits, never in exponent notation (`0.000001`, `1234.5`, `-0`); non-finite
//! values are written `inf`, `-inf`, `nan`. Header fields containing a comma, quote or
//! line break are quoted (RFC 4180). Attributes are not written: the file stays a pure table
//! that `pandas.read_csv(path)` reads with no options.
//!
//! [`CsvSink::create`] writes to a temporary sibling and renames it over the target only in
//! a [`finish`](ChannelSink::finish) with `complete = true`, so a failed run leaves an
//! existing file untouched. [`CsvSink::create_streaming`] writes the target directly (the
//! rows flushed so far survive an interruption).

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::{atomic_target, commit, ensure_parent_dir, validate_channels};
use super::{AttrValue, Channel, ChannelSink, OutputError, RunStatus};

/// CSV exporter, see the module documentation(self).
#[derive(Debug)]
pub struct CsvSink {
    /// The file the table ends up in.
    path: PathBuf,
    /// The file being written (`path` itself, or its temporary sibling).
    writing: PathBuf,
    atomic: bool,
    out: Option<BufWriter<File>>,
    columns: usize,
    rows_written: u64,
    line: String,
    /// Bytes handed to the writer; line ends (offset, rows) still in its buffer; the last line
    /// end (offset, rows) known to have reached the file. After a failed write a streaming file
    /// is cut back to that: whole rows only.
    bytes_written: u64,
    pending: std::collections::VecDeque<(u64, u64)>,
    good: (u64, u64),
    failed: bool,
}

impl CsvSink {
    /// Atomic CSV output to `path` (committed by a complete [`finish`](ChannelSink::finish)).
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        Self::open(path, true)
    }

    /// CSV output written directly to `path` as the rows come.
    pub fn create_streaming(path: &Path) -> Result<Self, OutputError> {
        Self::open(path, false)
    }

    fn open(path: &Path, atomic: bool) -> Result<Self, OutputError> {
        ensure_parent_dir(path)?;
        let writing = if atomic {
            atomic_target(path)
        } else {
            path.to_owned()
        };
        let file = File::create(&writing)
            .map_err(|e| OutputError::io(path, format!("create {}", writing.display()), e))?;
        Ok(CsvSink {
            path: path.to_owned(),
            writing,
            atomic,
            out: Some(BufWriter::with_capacity(1 << 16, file)),
            columns: 0,
            rows_written: 0,
            line: String::new(),
            bytes_written: 0,
            pending: std::collections::VecDeque::new(),
            good: (0, 0),
            failed: false,
        })
    }

    /// Number of rows appended so far.
    pub fn rows_written(&self) -> u64 {
        self.rows_written
    }

    /// Continue the streaming CSV table at `path` of `columns` columns whose first `bytes`
    /// bytes hold its header and `rows` rows (as [`ChannelSink::bytes_written`] and
    /// [`Self::rows_written`] told after a flush): the file is cut to those bytes and the
    /// next rows are appended. Refused (nothing changed) when the file is shorter or its
    /// `bytes`-th byte does not end a line.
    pub fn reopen_streaming(
        path: &Path,
        columns: usize,
        bytes: u64,
        rows: u64,
    ) -> Result<Self, OutputError> {
        use std::io::{Read, Seek, SeekFrom};
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(path)
            .map_err(|e| OutputError::io(path, "open to continue", e))?;
        let len = file
            .metadata()
            .map_err(|e| OutputError::io(path, "read the length", e))?
            .len();
        let mut last = [0u8];
        let ends_a_line = bytes > 0
            && len >= bytes
            && file.seek(SeekFrom::Start(bytes - 1)).is_ok()
            && file.read_exact(&mut last).is_ok()
            && last[0] == b'\n';
        if columns == 0 || !ends_a_line {
            return Err(OutputError::invalid(
                path,
                format!(
                    "holds {len} bytes, not the {bytes} bytes of {rows} rows the checkpoint recorded"
                ),
            ));
        }
        file.set_len(bytes)
            .and_then(|()| file.seek(SeekFrom::End(0)).map(|_| ()))
            .and_then(|()| file.sync_data())
            .map_err(|e| OutputError::io(path, "cut back to the checkpoint", e))?;
        Ok(CsvSink {
            path: path.to_owned(),
            writing: path.to_owned(),
            atomic: false,
            out: Some(BufWriter::with_capacity(1 << 16, file)),
            columns,
            rows_written: rows,
            line: String::new(),
            bytes_written: bytes,
            pending: std::collections::VecDeque::new(),
            good: (bytes, rows),
            failed: false,
        })
    }

    fn writer(&mut self) -> Result<&mut BufWriter<File>, OutputError> {
        match self.out.as_mut() {
            Some(w) => Ok(w),
            None => Err(OutputError::invalid(
                &self.path,
                "CSV output already finished",
            )),
        }
    }

    fn write_line(&mut self) -> Result<(), OutputError> {
        let line = std::mem::take(&mut self.line);
        let result = self.writer()?.write_all(line.as_bytes());
        self.bytes_written += line.len() as u64;
        self.line = line;
        self.failed |= result.is_err();
        result.map_err(|e| OutputError::io(&self.path, "write", e))?;
        let rows = self.rows_written + u64::from(self.columns != 0);
        self.pending.push_back((self.bytes_written, rows));
        self.advance();
        Ok(())
    }

    /// Move the line ends that left the writer's buffer to `good`.
    fn advance(&mut self) {
        let buffered = self.out.as_ref().map_or(0, |w| w.buffer().len()) as u64;
        let passed = self.bytes_written - buffered;
        while let Some(&(end, rows)) = self.pending.front() {
            if end > passed {
                break;
            }
            self.good = (end, rows);
            self.pending.pop_front();
        }
    }

    /// After a failed write: drop what is buffered and cut the file back to the last whole row
    /// that reached it (a full disk leaves no half-written line).
    fn cut_to_synced(&mut self) {
        if let Some(w) = self.out.take() {
            let (file, _unwritten) = w.into_parts();
            let _ = file.set_len(self.good.0);
            let _ = file.sync_all();
            self.rows_written = self.good.1;
        }
    }

    fn close(&mut self) -> Result<(), OutputError> {
        if let Some(w) = self.out.take() {
            let file = w
                .into_inner()
                .map_err(|e| OutputError::io(&self.path, "write", e.into_error()))?;
            file.sync_all()
                .map_err(|e| OutputError::io(&self.path, "sync", e))?;
        }
        Ok(())
    }
}

/// Append `v` formatted as a CSV number (see the module documentation).
pub fn push_number(line: &mut String, v: f64) {
    if v.is_nan() {
        line.push_str("nan");
    } else if v.is_infinite() {
        line.push_str(if v > 0.0 { "inf" } else { "-inf" });
    } else {
        // Writing into a String cannot fail.
        let _ = write!(line, "{v}");
    }
}

/// Append `field` as a CSV header field, quoted when needed.
fn push_field(line: &mut String, field: &str) {
    if field.contains([',', '"', '\n', '\r']) {
        line.push('"');
        line.push_str(&field.replace('"', "\"\""));
        line.push('"');
    } else {
        line.push_str(field);
    }
}

impl ChannelSink for CsvSink {
    fn start(
        &mut self,
        channels: &[Channel],
        _attrs: &[(String, AttrValue)],
    ) -> Result<(), OutputError> {
        if self.columns != 0 {
            return Err(OutputError::invalid(&self.path, "start called twice"));
        }
        validate_channels(&self.path, channels)?;
        self.line.clear();
        for (i, ch) in channels.iter().enumerate() {
            if i > 0 {
                self.line.push(',');
            }
            push_field(&mut self.line, &ch.csv_name);
        }
        self.line.push('\n');
        self.write_line()?;
        self.columns = channels.len();
        if !self.atomic {
            // the header is durable before the first row: a cut-back file is still a table
            self.flush()?;
        }
        Ok(())
    }

    fn append(&mut self, rows: &[f64]) -> Result<(), OutputError> {
        let n = self.columns;
        if n == 0 {
            return Err(OutputError::invalid(&self.path, "append before start"));
        }
        if !rows.len().is_multiple_of(n) {
            return Err(OutputError::invalid(
                &self.path,
                format!(
                    "append of {} values is not a whole number of {n}-column rows",
                    rows.len()
                ),
            ));
        }
        for row in rows.chunks_exact(n) {
            self.line.clear();
            for (i, &v) in row.iter().enumerate() {
                if i > 0 {
                    self.line.push(',');
                }
                push_number(&mut self.line, v);
            }
            self.line.push('\n');
            self.write_line()?;
            self.rows_written += 1;
        }
        Ok(())
    }

    /// Attributes are not part of a CSV table: accepted and ignored.
    fn set_attr(&mut self, _name: &str, _value: AttrValue) -> Result<(), OutputError> {
        Ok(())
    }

    fn flush(&mut self) -> Result<(), OutputError> {
        let path = self.path.clone();
        if self.failed {
            return Err(OutputError::invalid(&path, "an earlier write failed"));
        }
        let w = self.writer()?;
        let result = w
            .flush()
            .map_err(|e| OutputError::io(&path, "flush", e))
            .and_then(|()| {
                w.get_ref()
                    .sync_data()
                    .map_err(|e| OutputError::io(&path, "sync", e))
            });
        match result {
            Ok(()) => self.advance(),
            Err(_) => self.failed = true,
        }
        result
    }

    fn rows_stored(&self) -> u64 {
        self.rows_written
    }

    fn bytes_written(&self) -> Option<u64> {
        Some(self.bytes_written)
    }

    /// Close the file. An atomic sink is renamed into place when `status.complete`, and
    /// discarded otherwise (the previous file, if any, is kept).
    fn finish(&mut self, status: &RunStatus) -> Result<(), OutputError> {
        if self.out.is_none() {
            return Err(OutputError::invalid(
                &self.path,
                "CSV output already finished",
            ));
        }
        if self.failed && !self.atomic {
            self.cut_to_synced();
            return Ok(());
        }
        if let Err(e) = self.close() {
            if self.atomic {
                let _ = std::fs::remove_file(&self.writing);
            }
            return Err(e);
        }
        if self.atomic {
            if status.complete {
                commit(&self.writing, &self.path)?;
            } else {
                let _ = std::fs::remove_file(&self.writing);
            }
        }
        Ok(())
    }
}

impl Drop for CsvSink {
    /// Without [`finish`](ChannelSink::finish): a streaming sink flushes what it has, an
    /// atomic one removes its temporary file.
    fn drop(&mut self) {
        if self.failed && !self.atomic {
            self.cut_to_synced();
        }
        if self.out.is_some() {
            let _ = self.close();
            if self.atomic {
                let _ = std::fs::remove_file(&self.writing);
            }
        }
    }
}
