//! `rheodyn response CASE [--from --to --points --order K] [-o FILE.csv|.h5] [--plot FILE.svg [--bare]]`

use std::path::PathBuf;

use super::claim::Staged;
use super::export::{check_extension, stage_table};
use super::{default_output, load, Failure, EXIT_OK};
use rheodyn::frequency::negligible::structurally_zero;
use rheodyn::output::number::sig;
use rheodyn::output::response_plot::ResponsePlot;
use rheodyn::output::{self, AttrValue};
use rheodyn::plan::{ResponseOptions, ResponsePlan};
use rheodyn::study::headline::level_maxima;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The case file.
    pub case: PathBuf,
    #[command(flatten)]
    pub set: super::SetArgs,
    /// Lowest excitation frequency, Hz (default: the case's [response] from_hz).
    #[arg(long, allow_hyphen_values = true)]
    pub from: Option<f64>,
    /// Highest excitation frequency, Hz.
    #[arg(long, allow_hyphen_values = true)]
    pub to: Option<f64>,
    /// Number of grid points (from..to inclusive).
    #[arg(long, allow_hyphen_values = true)]
    pub points: Option<usize>,
    /// Load order to respond to (loads of other orders are left out).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub order: u32,
    /// Output file: .csv or .h5 (default out/<case-stem>.csv).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Also plot the levels as SVG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// With --plot: overlay the same body without absorbers.
    #[arg(long, requires = "plot")]
    pub bare: bool,
}

/// The options of a response, from the flags.
pub fn options(a: &Args) -> ResponseOptions {
    ResponseOptions {
        from_hz: a.from,
        to_hz: a.to,
        points: a.points,
        order: a.order,
    }
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let (case, model) = load(&a.case, &a.set)?;
    let plan = ResponsePlan::with_model(&case, &model, options(a))?;
    let freqs = plan.frequencies().to_vec();
    let out = default_output(&case, a.output.as_ref(), "csv");
    check_extension(&out, &["csv", "h5"], "-o")?;
    if let Some(p) = &a.plot {
        check_extension(p, &["svg"], "--plot")?;
    }
    let _claims = super::claim::claim_all(std::iter::once(out.as_path()).chain(a.plot.as_deref()))?;
    let table = plan.solve();
    let channels = table.channels();
    let columns: Vec<Vec<f64>> = table.columns.iter().map(|c| c.values.clone()).collect();
    let mut attrs = output::standard_attrs();
    attrs.push((
        "level_reference_accel".into(),
        AttrValue::F64(case.levels().reference_accel),
    ));
    attrs.push((
        "level_amplitude".into(),
        AttrValue::Str(if case.levels().peak { "peak" } else { "rms" }.into()),
    ));
    attrs.push(("order".into(), AttrValue::U64(a.order as u64)));
    // the table and the plot are staged beside their paths and renamed into place together
    // (an interruption leaves both as they were)
    let mut staged = Staged::new();
    stage_table(&mut staged, &out, &channels, &columns, &attrs, case.text())?;
    // levels are 20 log10 of amplitudes: compare amplitudes through the levels
    let maxima = level_maxima(&model, &table);
    let loudest = maxima
        .iter()
        .map(|m| m.level_db)
        .filter(|l| l.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    let amplitude = |db: f64| {
        if db.is_finite() {
            10f64.powf(db / 20.0)
        } else {
            0.0
        }
    };
    if let Some(p) = &a.plot {
        let plot = ResponsePlot::new(&case, &plan, &table, a.bare)?;
        staged.stage_bytes(p, plot.render().as_bytes())?;
    }
    staged.commit()?;
    outln!(
        "response: {} frequencies {}..{} Hz, order {} -> {}",
        freqs.len(),
        sig(freqs[0], 8),
        sig(freqs[freqs.len() - 1], 8),
        a.order,
        out.display()
    );
    outln!("levels: {}", case.levels().describe());
    for m in &maxima {
        if structurally_zero(amplitude(m.level_db), amplitude(loudest)) {
            outln!(
                "  {}: zero (not excited / not a degree of freedom)",
                m.channel
            );
        } else if m.level_db.is_finite() {
            outln!(
                "  {}: max {:.2} dB at {:.4} Hz",
                m.channel,
                m.level_db,
                m.f_hz
            );
        }
    }
    if let Some(p) = &a.plot {
        outln!("plot -> {}", p.display());
    }
    Ok(EXIT_OK)
}
