//! `rheodyn response CASE [--from --to --points --order K] [-o FILE.csv|.h5] [--plot FILE.svg [--bare]]`

use std::path::PathBuf;

use super::export::{check_extension, write_table};
use super::{default_output, load, Failure, EXIT_OK};
use rheodyn::frequency::negligible::structurally_zero;
use rheodyn::frequency::{solve_response, ResponseTable};
use rheodyn::model::{Case, Model};
use rheodyn::output::number::sig;
use rheodyn::output::{self, AttrValue, Panel, Plot, Series};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The case file.
    pub case: PathBuf,
    /// Lowest excitation frequency, Hz (default: the case's [response] from_hz).
    #[arg(long, allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// Highest excitation frequency, Hz.
    #[arg(long, allow_negative_numbers = true)]
    pub to: Option<f64>,
    /// Number of grid points (from..to inclusive).
    #[arg(long)]
    pub points: Option<usize>,
    /// Load order to respond to (loads of other orders are left out).
    #[arg(long, default_value_t = 1)]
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

fn grid(case: &Case, a: &Args) -> Result<Vec<f64>, Failure> {
    let mut g = case.response;
    if let Some(f) = a.from {
        g.from_hz = f;
    }
    if let Some(t) = a.to {
        g.to_hz = t;
    }
    if let Some(p) = a.points {
        g.points = p;
    }
    if !(g.from_hz.is_finite() && g.from_hz > 0.0 && g.to_hz.is_finite() && g.to_hz >= g.from_hz) {
        return Err(Failure::bad_input(format!(
            "--from {} --to {}: need 0 < from <= to (Hz)",
            g.from_hz, g.to_hz
        )));
    }
    if g.points == 0 || g.points > 10_000_000 {
        return Err(Failure::bad_input(format!(
            "--points {}: need 1 to 10000000 points",
            g.points
        )));
    }
    Ok(g.frequencies())
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let (case, model) = load(&a.case)?;
    let freqs = grid(&case, a)?;
    let orders = case.orders();
    if !orders.contains(&a.order) {
        return Err(Failure::bad_input(format!(
            "--order {}: the case has no loads of that order; orders present: {orders:?}",
            a.order
        )));
    }
    let out = default_output(&case, a.output.as_ref(), "csv");
    check_extension(&out, &["csv", "h5"], "-o")?;
    if let Some(p) = &a.plot {
        check_extension(p, &["svg"], "--plot")?;
    }
    let q = solve_response(&model, &freqs, a.order);
    let table = ResponseTable::new(&model, &freqs, &q, a.order);
    let channels = table.channels();
    let columns: Vec<Vec<f64>> = table.columns.iter().map(|c| c.values.clone()).collect();
    let mut attrs = output::standard_attrs();
    attrs.push((
        "level_reference_accel".into(),
        AttrValue::F64(case.levels.reference_accel),
    ));
    attrs.push((
        "level_amplitude".into(),
        AttrValue::Str(if case.levels.peak { "peak" } else { "rms" }.into()),
    ));
    attrs.push(("order".into(), AttrValue::U64(a.order as u64)));
    write_table(&out, &channels, &columns, &attrs, &case.text)?;
    println!(
        "response: {} frequencies {}..{} Hz, order {} -> {}",
        freqs.len(),
        sig(freqs[0], 8),
        sig(freqs[freqs.len() - 1], 8),
        a.order,
        out.display()
    );
    println!("levels: {}", case.levels.describe());
    // levels are 20 log10 of amplitudes: compare amplitudes through the levels
    let level_max = |name: &str| {
        table
            .column(name)
            .unwrap_or(&[])
            .iter()
            .copied()
            .filter(|l| l.is_finite())
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let mut loudest = f64::NEG_INFINITY;
    for o in &case.observers {
        for ax in ["x", "y", "z"] {
            loudest = loudest.max(level_max(&format!("{}.{ax}.level_db", o.name)));
        }
    }
    let amplitude = |db: f64| {
        if db.is_finite() {
            10f64.powf(db / 20.0)
        } else {
            0.0
        }
    };
    for o in &case.observers {
        for ax in ["x", "y", "z"] {
            let name = format!("{}.{ax}.level_db", o.name);
            let col = table.column(&name).unwrap_or(&[]);
            if structurally_zero(amplitude(level_max(&name)), amplitude(loudest)) {
                println!(
                    "  {}.{ax}: zero (not excited / not a degree of freedom)",
                    o.name
                );
                continue;
            }
            if let Some((i, l)) = col
                .iter()
                .enumerate()
                .filter(|(_, l)| l.is_finite())
                .max_by(|x, y| x.1.total_cmp(y.1))
            {
                println!("  {}.{ax}: max {l:.2} dB at {:.4} Hz", o.name, freqs[i]);
            }
        }
    }
    if let Some(p) = &a.plot {
        let bare = a
            .bare
            .then(|| {
                // the bare body of a valid case assembles (its matrices are part of the case's)
                let m = Model::build(&case.without_absorbers()).map_err(Failure::from)?;
                let qb = solve_response(&m, &freqs, a.order);
                Ok::<_, Failure>(ResponseTable::new(&m, &freqs, &qb, a.order))
            })
            .transpose()?;
        let mut panels = Vec::new();
        for ax in ["x", "y", "z"] {
            let mut series = Vec::new();
            for o in &case.observers {
                let name = format!("{}.{ax}.level_db", o.name);
                if let Some(y) = table.column(&name) {
                    series.push(Series {
                        label: format!(
                            "{} ({})",
                            o.name,
                            if case.absorbers.is_empty() {
                                "no absorbers"
                            } else {
                                "with absorbers"
                            }
                        ),
                        x: freqs.clone(),
                        y: y.to_vec(),
                    });
                }
                if let Some(y) = bare.as_ref().and_then(|b| b.column(&name)) {
                    series.push(Series {
                        label: format!("{} (bare, no absorbers)", o.name),
                        x: freqs.clone(),
                        y: y.to_vec(),
                    });
                }
            }
            // skip an axis that never moves: all levels −∞, or only round-off
            let top = series
                .iter()
                .flat_map(|s| s.y.iter())
                .copied()
                .filter(|v| v.is_finite())
                .fold(f64::NEG_INFINITY, f64::max);
            if !structurally_zero(amplitude(top), amplitude(loudest)) {
                panels.push(Panel {
                    y_label: format!("level along {ax}, dB"),
                    series,
                });
            }
        }
        let plot = Plot {
            title: format!("{} — {}", case.title, case.levels.describe()),
            x_label: "excitation frequency, Hz".into(),
            panels,
        };
        output::write_svg(&plot, p).map_err(|e| Failure::run(e.to_string()))?;
        println!("plot -> {}", p.display());
    }
    Ok(EXIT_OK)
}
