//! Writing finished tables (response, tune) as CSV or HDF5 by extension, staged beside the
//! output path and renamed into place with the command's other outputs ([`Staged`]).

use std::path::Path;

use super::claim::Staged;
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

/// Stage the table of `columns` (all of equal length) for the output `path` ([`Staged`]):
/// CSV, or HDF5 for `.h5` with the case text; it replaces `path` when the stage is committed.
pub fn stage_table(
    staged: &mut Staged,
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
    let is_h5 = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("h5"));
    staged.stage(path, |file| {
        let status = RunStatus::complete(rows as u64);
        let result = if is_h5 {
            Hdf5Sink::create(file, Some(case_text)).and_then(|mut sink| {
                sink.start(channels, attrs)?;
                sink.append(&data)?;
                sink.finish(&status)
            })
        } else {
            // written straight into the staged file, which is renamed into place on commit
            CsvSink::create_streaming(file).and_then(|mut sink| {
                sink.start(channels, attrs)?;
                sink.append(&data)?;
                sink.finish(&status)
            })
        };
        // the message names the output path, not its temporary sibling
        result.map_err(|e| {
            Failure::run(
                e.to_string()
                    .replace(&file.display().to_string(), &path.display().to_string()),
            )
        })
    })
}
