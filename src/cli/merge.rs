//! `rheodyn merge OUT PART…`: join the result tables of a study's shards in point order.
//! Refuses (exit 2, naming them) missing, repeated or foreign points; nothing is written then.
//!
//! Files are told apart by what they are, not how they are spelled (`./o/p0.csv`,
//! `o/../o/p0.csv`, an absolute path or a link: the same device and inode): a part given twice
//! is refused, and so is an output that is one of the parts. The output is claimed like every
//! output (SPEC §6: usable, not written by another run) before any part is read, so an
//! unusable output path is bad input (exit 2).

use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

use super::{Failure, EXIT_OK};
use rheodyn::study::{merge, TableError};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The merged table (.csv or .h5), written only when every point is there exactly once.
    pub output: PathBuf,
    /// The shards' tables.
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
}

/// The identity of an existing file: device and inode (links and spellings resolved).
fn identity(p: &Path) -> Option<(u64, u64)> {
    std::fs::metadata(p).ok().map(|m| (m.dev(), m.ino()))
}

/// Refuse an output that is a part, and a part given twice, whatever their spelling.
fn check_distinct(output: &Path, parts: &[PathBuf]) -> Result<(), Failure> {
    let out = identity(output);
    let mut seen: Vec<((u64, u64), &Path)> = Vec::new();
    for p in parts {
        let Some(id) = identity(p) else {
            // an unreadable part is named by the merge itself
            continue;
        };
        if out == Some(id) {
            return Err(Failure::bad_input(format!(
                "{}: the output is the part {} (the same file): merge into a new path; nothing was written",
                output.display(),
                p.display()
            )));
        }
        if let Some((_, first)) = seen.iter().find(|(i, _)| *i == id) {
            return Err(Failure::bad_input(format!(
                "merge: the parts {} and {} are the same file: give each shard's table once; nothing was written",
                first.display(),
                p.display()
            )));
        }
        seen.push((id, p));
    }
    Ok(())
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    rheodyn::study::check_output(&a.output).map_err(|e| Failure::bad_input(e.to_string()))?;
    check_distinct(&a.output, &a.parts)?;
    let _claim = super::claim::claim_all([a.output.as_path()])?;
    // an unreadable or foreign part is bad input
    let table = merge(&a.parts).map_err(|e| Failure::bad_input(e.to_string()))?;
    let mut staged = super::claim::Staged::new();
    staged.stage(&a.output, |tmp| {
        table
            .write_as(tmp, rheodyn::study::is_h5(&a.output))
            .map_err(|e: TableError| {
                // named by the path asked for, not by the hidden temporary it was written as
                let shown = e
                    .to_string()
                    .replace(&tmp.display().to_string(), &a.output.display().to_string());
                Failure::run(shown)
            })
    })?;
    staged.commit()?;
    outln!(
        "merge: {} points from {} parts -> {}",
        table.rows.len(),
        a.parts.len(),
        a.output.display()
    );
    Ok(EXIT_OK)
}
