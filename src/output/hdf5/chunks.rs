//! The trace's chunks shuffled, deflated and written whole by the sink ([`ChunkWriter`]).
//!
//! Each main-table dataset is made with HDF5's shuffle + deflate pipeline (SPEC §6), and
//! readers decode it with that pipeline. The writer applies the two filters itself and hands
//! HDF5 the finished chunk (`H5Dwrite_chunk`, filter mask 0: every filter applied). The
//! shuffle is HDF5's byte transpose: byte `b` of element `i` goes to `b·n + i` of the chunk's
//! `n` elements. The deflate is libdeflate's zlib stream (RFC 1950), the very format of HDF5's
//! deflate filter, at the dataset's level, about twice as fast as zlib at level 1 for the same
//! size (BENCHMARKS.md). The chunk that is still filling is kept in memory: its rows already
//! in the file, the *tail*. Each write completes it from the new rows and writes it whole,
//! padded with the fill value. HDF5 therefore never reads a partial chunk back to merge it, as
//! it did on every flush.
//!
//! A write that fails leaves the writer able to write the same rows again. The tail is cut
//! back to the rows before the write's first row, so a retry rewrites the same chunks.

use ::hdf5::Dataset;
use libdeflater::{CompressionLvl, Compressor};

/// Writes whole chunks of 1-D `f64` datasets of `chunk` rows each (module docs).
pub(super) struct ChunkWriter {
    chunk: usize,
    /// Per dataset, the rows of its current (partial) chunk that are in the file.
    tails: Vec<Vec<f64>>,
    shuffled: Vec<u8>,
    packed: Vec<u8>,
    level: CompressionLvl,
    /// Made at the first chunk written (a writer replaced before it costs no compressor).
    compressor: Option<Compressor>,
}

impl std::fmt::Debug for ChunkWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ChunkWriter")
            .field("chunk", &self.chunk)
            .field("datasets", &self.tails.len())
            .finish()
    }
}

impl ChunkWriter {
    /// A writer of chunks of `chunk` rows at deflate `level` (1–9), the tails `tails` (one per
    /// dataset: the rows of its last, partial chunk already in the file; empty for a new file).
    pub(super) fn new(chunk: usize, level: u8, tails: Vec<Vec<f64>>) -> Self {
        let level = CompressionLvl::new(i32::from(level.clamp(1, 9)))
            .unwrap_or_else(|_| CompressionLvl::fastest());
        ChunkWriter {
            chunk: chunk.max(1),
            tails,
            shuffled: Vec::new(),
            packed: Vec::new(),
            level,
            compressor: None,
        }
    }

    /// One more dataset, with no row yet.
    pub(super) fn push_dataset(&mut self) {
        self.tails.push(Vec::with_capacity(self.chunk));
    }

    /// Write `rows` as rows `start …` of dataset `i`, `ds`, already extended to hold them.
    pub(super) fn write(
        &mut self,
        i: usize,
        ds: &Dataset,
        start: u64,
        rows: &[f64],
    ) -> ::hdf5::Result<()> {
        let chunk = self.chunk as u64;
        let mut row0 = start / chunk * chunk;
        let have = (start - row0) as usize;
        let mut tail = std::mem::take(&mut self.tails[i]);
        if tail.len() < have {
            self.tails[i] = tail;
            return Err(
                format!("the first {have} rows of the chunk at row {row0} are not known").into(),
            );
        }
        tail.truncate(have);
        let mut rest = rows;
        let result = loop {
            let take = (self.chunk - tail.len()).min(rest.len());
            tail.extend_from_slice(&rest[..take]);
            rest = &rest[take..];
            if let Err(e) = self.put(ds, row0, &tail) {
                break Err(e);
            }
            if tail.len() < self.chunk || rest.is_empty() {
                if tail.len() == self.chunk {
                    tail.clear();
                }
                break Ok(());
            }
            tail.clear();
            row0 += chunk;
        };
        self.tails[i] = tail;
        result
    }

    /// Shuffle `values` (padded to a whole chunk with NaN, the fill value), deflate them, and
    /// write the chunk of `ds` starting at row `row0`.
    fn put(&mut self, ds: &Dataset, row0: u64, values: &[f64]) -> ::hdf5::Result<()> {
        let n = self.chunk;
        self.shuffled.clear();
        self.shuffled.resize(8 * n, 0);
        for (i, v) in values
            .iter()
            .copied()
            .chain(std::iter::repeat(f64::NAN))
            .take(n)
            .enumerate()
        {
            for (b, byte) in v.to_le_bytes().into_iter().enumerate() {
                self.shuffled[b * n + i] = byte;
            }
        }
        let level = self.level;
        let compressor = self
            .compressor
            .get_or_insert_with(|| Compressor::new(level));
        let bound = compressor.zlib_compress_bound(self.shuffled.len());
        self.packed.resize(bound, 0);
        let len = compressor
            .zlib_compress(&self.shuffled, &mut self.packed)
            .map_err(|e| ::hdf5::Error::from(format!("deflate a chunk: {e}")))?;
        let offset = [row0];
        let id = ds.id();
        let status = ::hdf5::sync::sync(|| unsafe {
            // SAFETY: a valid dataset id, a 1-D chunk offset, `len` bytes of the packed chunk
            ::hdf5_sys::h5d::H5Dwrite_chunk(
                id,
                ::hdf5_sys::h5p::H5P_DEFAULT,
                0,
                offset.as_ptr(),
                len,
                self.packed.as_ptr().cast(),
            )
        });
        if status < 0 {
            return Err(format!("write the chunk at row {row0}").into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rows written in pieces of every size through the writer (a piece inside a chunk, one
    /// across several, a retry of a piece already written) read back through HDF5's own
    /// pipeline (its shuffle and its zlib inflate) equal to the rows, with the fill value past
    /// the end; and the chunks are stored compressed.
    #[test]
    fn chunks_written_whole_read_back_through_the_datasets_own_filters() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("c.h5");
        let chunk = 64;
        let values: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.01).sin()).collect();
        {
            let f = ::hdf5::File::create(&path).expect("file");
            let ds = f
                .new_dataset::<f64>()
                .chunk(chunk)
                .shuffle()
                .deflate(1)
                .fill_value(f64::NAN)
                .shape(::hdf5::SimpleExtents::resizable([0]))
                .create("x")
                .expect("dataset");
            let mut w = ChunkWriter::new(chunk, 1, Vec::new());
            w.push_dataset();
            let mut at = 0usize;
            for piece in [1, 5, 58, 64, 200, 7, 0, 300, 365] {
                let end = at + piece;
                ds.resize(end).expect("extend");
                w.write(0, &ds, at as u64, &values[at..end]).expect("write");
                if piece == 200 {
                    // the same rows again, as after a failure
                    w.write(0, &ds, at as u64, &values[at..end])
                        .expect("rewrite");
                }
                let back: Vec<f64> = ds.read_raw().expect("read");
                assert_eq!(back, values[..end], "after {end} rows");
                at = end;
            }
            assert_eq!(at, values.len());
            ds.resize(1010).expect("extend");
            let back: Vec<f64> = ds.read_raw().expect("read");
            assert!(back[1000..].iter().all(|v| v.is_nan()));
            // 16 chunks of 512 bytes, stored deflated (a sine keeps its low mantissa bytes)
            let stored = ds.storage_size();
            assert!(stored < 16 * 512, "{stored} bytes stored for 8192");
        }
    }
}
