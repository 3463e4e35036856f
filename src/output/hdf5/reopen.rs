//! Continuing a file after a checkpoint ([`Hdf5Sink::reopen`]): every check (datasets there,
//! long enough, chunked as the chunk writer writes) before the file is changed, then the
//! datasets cut back to the checkpoint's rows and the partial chunks' rows read back for the
//! chunk writer.

use super::*;

impl Hdf5Sink {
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
            .with_fapl(file_access)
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
        let to_len = |rows: u64| row_count(path, rows);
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
            let (mut t_datasets, mut t_names) = (Vec::new(), Vec::new());
            for ch in *chs {
                let (ds, name) = open(ch, *n)?;
                t_datasets.push(ds);
                t_names.push(name);
            }
            let tails = read_tails(path, &t_datasets, &t_names, *n, EXTRA_CHUNK_ROWS)?;
            extra.push(ExtraTable {
                buffers: (0..t_datasets.len())
                    .map(|_| Vec::with_capacity(EXTRA_CHUNK_ROWS))
                    .collect(),
                datasets: t_datasets,
                names: t_names,
                chunks: ChunkWriter::new(EXTRA_CHUNK_ROWS, DEFLATE_LEVEL, tails),
                rows_written: *n,
            });
        }
        // the rows of every dataset's last, partial chunk, for the chunk writer (refused when
        // a dataset is chunked otherwise: a check, so before the file is changed)
        let tails = read_tails(path, &datasets, &names, rows, chunk)?;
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
            chunks: ChunkWriter::new(chunk, DEFLATE_LEVEL, tails),
            rows_written: rows,
            last_time: None,
            closing: closing_margin(
                channels.len() + tables.iter().map(|t| t.0.len()).sum::<usize>(),
            ),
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
            building: None,
            chunk_rows: chunk,
            inner: Some(inner),
            stored: 0,
        };
        sink.flush()?;
        Ok(sink)
    }
}

/// Per dataset, its rows from the start of the chunk (of `chunk` rows) holding row `rows` up
/// to `rows`: what a [`ChunkWriter`] continuing the datasets keeps. Refused when a dataset is
/// chunked otherwise (the writer writes whole chunks of that size).
fn read_tails(
    path: &Path,
    datasets: &[Dataset],
    names: &[String],
    rows: u64,
    chunk: usize,
) -> Result<Vec<Vec<f64>>, OutputError> {
    let first = row_count(path, rows / chunk as u64 * chunk as u64)?;
    let end = row_count(path, rows)?;
    datasets
        .iter()
        .zip(names)
        .map(|(ds, name)| {
            if ds.chunk() != Some(vec![chunk]) {
                return Err(OutputError::invalid(
                    path,
                    format!("dataset /{name} is not chunked in {chunk} rows"),
                ));
            }
            ds.read_slice_1d::<f64, _>(first..end)
                .map(|a| a.to_vec())
                .map_err(|e| OutputError::hdf5(path, format!("read dataset /{name}"), e))
        })
        .collect()
}

/// `rows` as a dataset length (refused where it overflows `usize`).
fn row_count(path: &Path, rows: u64) -> Result<usize, OutputError> {
    usize::try_from(rows).map_err(|_| OutputError::invalid(path, "dataset length overflows usize"))
}
