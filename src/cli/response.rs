//! `rheodyn response` (placeholder until the output sinks land).
use super::Failure;
#[derive(clap::Args, Debug)]
pub struct Args {
    pub case: std::path::PathBuf,
}
pub fn run(_a: &Args) -> Result<i32, Failure> {
    Err(Failure::run("not yet"))
}
