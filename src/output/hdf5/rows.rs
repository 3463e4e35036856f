//! The sink's rows (module docs of [`super`]): buffered per channel, written a chunk at a
//! time through the chunk writer after a reservation of their space, and flushed (`H5Fflush`
//! and `fsync`) so that another process reads every row so far.

use super::*;

impl Inner {
    /// Rows buffered for the main table.
    pub(super) fn buffered(&self) -> usize {
        self.buffers.first().map_or(0, Vec::len)
    }

    /// The space the next `k` buffered rows can take in every dataset: the whole chunks they
    /// touch from the start of the chunk holding row `rows_written` (a partial chunk is
    /// rewritten whole, to a new place), uncompressed plus 1/64, and the chunk index.
    pub(super) fn rows_bytes(&self, k: usize) -> u64 {
        if k == 0 {
            return 0;
        }
        let chunk = self.chunk.max(1) as u64;
        let rows = self.rows_written + k as u64 - self.rows_written / chunk * chunk;
        let bytes = rows * 8 * self.names.len() as u64;
        bytes + bytes / 64 + 512 * self.names.len() as u64
    }

    /// The space the buffered rows of every further table can take (as [`Self::rows_bytes`]).
    pub(super) fn extra_bytes(&self) -> u64 {
        self.extra
            .iter()
            .map(|t| {
                let n = t.buffers.first().map_or(0, Vec::len) as u64;
                if n == 0 {
                    return 0;
                }
                let width = t.names.len() as u64;
                let bytes = (n + EXTRA_CHUNK_ROWS as u64) * 8 * width;
                bytes + bytes / 64 + 512 * width
            })
            .sum()
    }

    /// Drop every buffered row (of every table).
    pub(super) fn clear_buffers(&mut self) {
        self.buffers.iter_mut().for_each(Vec::clear);
        for t in &mut self.extra {
            t.buffers.iter_mut().for_each(Vec::clear);
        }
    }

    /// Write the first `k` buffered rows of the main table, without a reservation, and
    /// remove them from the buffers. Idempotent on failure: the buffers are kept and the same
    /// rows go to the same place on the next try.
    pub(super) fn write_main_rows(&mut self, path: &Path, k: usize) -> Result<(), OutputError> {
        if k == 0 {
            return Ok(());
        }
        let start = usize::try_from(self.rows_written)
            .map_err(|_| OutputError::invalid(path, "dataset length overflows usize"))?;
        let end = start + k;
        let each = self.datasets.iter().zip(&self.buffers).zip(&self.names);
        for (i, ((ds, buf), name)) in each.enumerate() {
            ds.resize(end)
                .map_err(|e| OutputError::hdf5(path, format!("extend dataset /{name}"), e))?;
            self.chunks
                .write(i, ds, start as u64, &buf[..k])
                .map_err(|e| OutputError::hdf5(path, format!("write dataset /{name}"), e))?;
        }
        if self.names.first().is_some_and(|n| n == "time") {
            self.last_time = self.buffers[0].get(k - 1).copied();
        }
        for buf in &mut self.buffers {
            buf.drain(..k);
        }
        self.rows_written = end as u64;
        Ok(())
    }

    /// Write the buffered rows of every further table, without a reservation.
    pub(super) fn write_extra_rows(&mut self, path: &Path) -> Result<(), OutputError> {
        for table in &mut self.extra {
            let n = table.buffers.first().map_or(0, Vec::len);
            if n == 0 {
                continue;
            }
            let start = usize::try_from(table.rows_written)
                .map_err(|_| OutputError::invalid(path, "dataset length overflows usize"))?;
            let end = start + n;
            let each = table.datasets.iter().zip(&table.buffers).zip(&table.names);
            for (i, ((ds, buf), name)) in each.enumerate() {
                ds.resize(end)
                    .map_err(|e| OutputError::hdf5(path, format!("extend dataset /{name}"), e))?;
                table
                    .chunks
                    .write(i, ds, start as u64, buf)
                    .map_err(|e| OutputError::hdf5(path, format!("write dataset /{name}"), e))?;
            }
            table.buffers.iter_mut().for_each(Vec::clear);
            table.rows_written = end as u64;
        }
        Ok(())
    }

    /// Write every buffered row of the main table (after reserving its space).
    pub(super) fn write_buffers(&mut self, path: &Path) -> Result<(), OutputError> {
        if self.disk_full.is_some() {
            self.clear_buffers();
            return Ok(());
        }
        let n = self.buffered();
        if n == 0 {
            return Ok(());
        }
        self.reserve_bytes(path, self.rows_bytes(n))?;
        self.write_main_rows(path, n)
    }

    /// Write the buffered rows of every further table (after reserving their space; dropped
    /// once the disk was full).
    pub(super) fn write_extra(&mut self, path: &Path) -> Result<(), OutputError> {
        if self.disk_full.is_some() {
            self.clear_buffers();
            return Ok(());
        }
        let bytes = self.extra_bytes();
        if bytes == 0 {
            return Ok(());
        }
        self.reserve_bytes(path, bytes)?;
        self.write_extra_rows(path)
    }

    pub(super) fn flush(&mut self, path: &Path) -> Result<(), OutputError> {
        self.write_buffers(path)?;
        self.write_extra(path)?;
        self.reserve_with(path, 0, SKELETON_CLOSING)?;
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
}
