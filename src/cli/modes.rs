//! `rheodyn modes CASE [-o FILE.csv]`: complex natural frequencies.

use std::path::PathBuf;

use super::export::check_extension;
use super::{default_output, load, Failure, EXIT_OK};
use rheodyn::frequency::{complex_modes, ModeSettings};
use rheodyn::output;

#[derive(clap::Args, Debug)]
pub struct Args {
    pub case: PathBuf,
    #[command(flatten)]
    pub set: super::SetArgs,
    /// Output CSV (default out/<case-stem>.modes.csv).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let (case, model) = load(&a.case, &a.set)?;
    let out = default_output(&case, a.output.as_ref(), "modes.csv");
    check_extension(&out, &["csv"], "-o")?;
    let _claim = super::claim::claim(&out)?;
    let modes =
        complex_modes(&model, &ModeSettings::default()).map_err(|e| Failure::run(e.to_string()))?;
    outln!(
        "complex natural frequencies of {} (time factor e^(-iωt); decay = −Im ω):",
        case.title
    );
    outln!(
        "{:>4} {:>12} {:>14} {:>14} {:>12} {:>10}  dominant",
        "mode",
        "f_hz",
        "decay_1_per_s",
        "damping_ratio",
        "elastic_hz",
        "residual"
    );
    for (i, m) in modes.iter().enumerate() {
        outln!(
            "{:>4} {:>12.5} {:>14.6} {:>14.6e} {:>12.5} {:>10.1e}  {}",
            i + 1,
            m.f_hz(),
            m.decay(),
            m.damping_ratio(),
            m.elastic_hz,
            m.residual,
            model.names[m.dominant]
        );
    }
    // numbers in Rust's shortest round-trip form; `dominant` quoted by the csv crate if needed
    let mut w = csv::Writer::from_writer(Vec::new());
    let row_failed = |e: csv::Error| Failure::run(format!("{}: {e}", out.display()));
    w.write_record(["mode", "f_hz", "decay_1_per_s", "damping_ratio", "dominant"])
        .map_err(row_failed)?;
    for (i, m) in modes.iter().enumerate() {
        w.write_record([
            (i + 1).to_string(),
            m.f_hz().to_string(),
            m.decay().to_string(),
            m.damping_ratio().to_string(),
            model.names[m.dominant].clone(),
        ])
        .map_err(row_failed)?;
    }
    let text = w
        .into_inner()
        .map_err(|e| Failure::run(format!("{}: {e}", out.display())))?;
    let _tmp = super::claim::temporary(&out);
    output::write_atomic(&out, &text).map_err(|e| Failure::run(e.to_string()))?;
    outln!("-> {}", out.display());
    Ok(EXIT_OK)
}
