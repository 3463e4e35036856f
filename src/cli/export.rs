//! Writing finished tables (response, modes, tune) atomically as CSV or HDF5 by extension.

use std::path::Path;

use super::Failure;
use rheodyn::channel::Channel;
use rheodyn::output::{AttrValue, ChannelSink, CsvSink, Hdf5Sink, RunStatus};

/// The output kind of a path, or a bad-input failure naming what would be valid.
pub fn check_extension(path: &Path, allowed: &[&str], flag: &str) -> Result<String, Failure> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    if allowed.contains(&ext.as_str()) {
        Ok(ext)
    } else {
        Err(Failure::bad_input(format!(
            "{flag} {}: unsupported file type \"{ext}\"; valid: {}",
            path.display(),
            allowed
                .iter()
                .map(|e| format!(".{e}"))
                .collect::<Vec<_>>()
                .join(", ")
        )))
    }
}

/// Write columns (all of equal length) to `path`: CSV, or HDF5 for `.h5` with the case text.
pub fn write_table(
    path: &Path,
    channels: &[Channel],
    columns: &[Vec<f64>],
    attrs: &[(String, AttrValue)],
    case_text: &str,
) -> Result<(), Failure> {
    let rows = columns.first().map_or(0, Vec::len);
    let mut data = Vec::with_capacity(rows * columns.len());
    for r in 0..rows {
        for c in columns {
            data.push(c[r]);
        }
    }
    let fail = |e: rheodyn::output::OutputError| Failure::run(e.to_string());
    let is_h5 = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("h5"));
    if is_h5 {
        let tmp = rheodyn::output::atomic_target(path);
        rheodyn::output::ensure_parent_dir(path).map_err(fail)?;
        let result = (|| {
            let mut sink = Hdf5Sink::create(&tmp, Some(case_text))?;
            sink.start(channels, attrs)?;
            sink.append(&data)?;
            sink.finish(&RunStatus::complete(rows as u64))
        })();
        if let Err(e) = result {
            let _ = std::fs::remove_file(&tmp);
            return Err(fail(e));
        }
        rheodyn::output::commit(&tmp, path).map_err(fail)
    } else {
        let mut sink = CsvSink::create(path).map_err(fail)?;
        sink.start(channels, attrs).map_err(fail)?;
        sink.append(&data).map_err(fail)?;
        sink.finish(&RunStatus::complete(rows as u64)).map_err(fail)
    }
}
