//! `rheodyn merge OUT PART…`: join the result tables of a study's shards in point order.
//! Refuses (exit 2, naming them) missing, repeated or foreign points; nothing is written then.

use std::path::PathBuf;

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

pub fn run(a: &Args) -> Result<i32, Failure> {
    rheodyn::study::check_output(&a.output).map_err(|e| Failure::bad_input(e.to_string()))?;
    if a.parts.contains(&a.output) {
        return Err(Failure::bad_input(format!(
            "{}: the output is also one of the parts",
            a.output.display()
        )));
    }
    // an unreadable or foreign part is bad input
    let table = merge(&a.parts).map_err(|e| Failure::bad_input(e.to_string()))?;
    table
        .write(&a.output)
        .map_err(|e: TableError| Failure::run(e.to_string()))?;
    outln!(
        "merge: {} points from {} parts -> {}",
        table.rows.len(),
        a.parts.len(),
        a.output.display()
    );
    Ok(EXIT_OK)
}
