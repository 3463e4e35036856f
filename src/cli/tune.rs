//! `rheodyn tune CASE --band LO:HI [--search LO:HI] [-o FILE.csv] [--plot FILE.svg]`

use std::path::PathBuf;

use super::export::{check_extension, write_table};
use super::{default_output, load, Failure, EXIT_OK};
use rheodyn::frequency::tuning::{tune, TuneSettings};
use rheodyn::model::Case;
use rheodyn::output::{self, AttrValue, Channel, Panel, Plot, Series};

#[derive(clap::Args, Debug)]
pub struct Args {
    pub case: PathBuf,
    #[command(flatten)]
    pub set: super::SetArgs,
    /// Rotor speed band LO:HI (Hz) over which the largest level is minimised.
    #[arg(long, allow_hyphen_values = true)]
    pub band: String,
    /// Range LO:HI (Hz) of the reference tuning (first absorber, first stage) to search
    /// (default: the current reference tuning × [0.9·LO, 1.1·HI] / band centre).
    #[arg(long, allow_hyphen_values = true)]
    pub search: Option<String>,
    /// Load order (default 1).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub order: u32,
    /// Output CSV of the curve (default out/<case-stem>.tune.csv).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Parse `LO:HI` with `0 < LO < HI`.
pub fn parse_range(s: &str, flag: &str) -> Result<(f64, f64), Failure> {
    let bad = || {
        Failure::bad_input(format!(
            "{flag} {s}: expected LO:HI in Hz with 0 < LO < HI, e.g. 48:51.25"
        ))
    };
    let (lo, hi) = s.split_once(':').ok_or_else(bad)?;
    let (lo, hi): (f64, f64) = (
        lo.trim().parse().map_err(|_| bad())?,
        hi.trim().parse().map_err(|_| bad())?,
    );
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Err(bad());
    }
    Ok((lo, hi))
}

/// Default search range: the reference tuning scaled by `[0.9·LO, 1.1·HI] / ((LO+HI)/2)`.
pub fn default_search(case: &rheodyn::model::Case, band: (f64, f64)) -> (f64, f64) {
    let mid = 0.5 * (band.0 + band.1);
    let r = case.reference_tuning_hz().unwrap_or(mid);
    (r * 0.9 * band.0 / mid, r * 1.1 * band.1 / mid)
}

/// `(LO, HI)` in Hz.
pub type Band = (f64, f64);

/// The band and search range of a run, with the case checked for what tuning needs.
pub fn plan(case: &Case, a: &Args) -> Result<(Band, Band), Failure> {
    let band = parse_range(&a.band, "--band")?;
    let search = match &a.search {
        Some(s) => parse_range(s, "--search")?,
        None => default_search(case, band),
    };
    if case.observers.is_empty() {
        return Err(Failure::bad_input(format!("{}: the case has no [[observe]] point: the levels to minimise are those of the observed points", a.case.display())));
    }
    if case.absorbers.is_empty() {
        return Err(Failure::bad_input(format!(
            "{}: the case has no [[absorber]] to tune",
            a.case.display()
        )));
    }
    if !case.orders().contains(&a.order) {
        return Err(Failure::bad_input(format!(
            "--order {}: the case has no loads of that order; orders present: {:?}",
            a.order,
            case.orders()
        )));
    }
    Ok((band, search))
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let (case, _model) = load(&a.case, &a.set)?;
    let (band, search) = plan(&case, a)?;
    let out = default_output(&case, a.output.as_ref(), "tune.csv");
    check_extension(&out, &["csv"], "-o")?;
    if let Some(p) = &a.plot {
        check_extension(p, &["svg"], "--plot")?;
    }
    let _claims = super::claim::claim_all(std::iter::once(out.as_path()).chain(a.plot.as_deref()))?;
    let r = tune(&case, band, search, a.order, &TuneSettings::default())?;
    let channels = [
        Channel::new(
            "tuned_hz",
            "tuned_hz",
            "Hz",
            "reference tuning of all absorbers",
        ),
        Channel::new(
            "max_level_db",
            "max_level_db",
            "dB",
            &format!("largest level over the band, {}", case.levels.describe()),
        ),
    ];
    let cols = vec![
        r.curve.iter().map(|c| c.0).collect::<Vec<_>>(),
        r.curve.iter().map(|c| c.1).collect(),
    ];
    let mut attrs = output::standard_attrs();
    attrs.push(("band".into(), AttrValue::Str(a.band.clone())));
    let tmp = super::claim::temporary(&out);
    write_table(&out, &channels, &cols, &attrs, &case.text)?;
    drop(tmp);
    let axis = ["x", "y", "z"][r.optimum.axis];
    let point = case
        .observers
        .get(r.optimum.point)
        .map_or("-", |o| o.name.as_str());
    outln!("levels: {}", case.levels.describe());
    outln!(
        "curve: {} tunings {}..{} Hz -> {}",
        r.curve.len(),
        search.0,
        search.1,
        out.display()
    );
    // exactly the SPEC §6 line (scripts parse it); the worst point goes on its own line
    outln!(
        "optimum: {:.4} Hz, max level {:.2} dB over {}:{}",
        r.optimum_hz,
        r.optimum.level_db,
        band.0,
        band.1
    );
    outln!(
        "  largest level at the optimum: {point}.{axis} at {:.4} Hz",
        r.optimum.f_hz
    );
    if let Some(p) = &a.plot {
        let plot = Plot {
            title: format!(
                "{}: largest level over {}–{} Hz",
                case.title, band.0, band.1
            ),
            x_label: "absorber tuning, Hz".into(),
            panels: vec![Panel {
                y_label: format!("max level, {}", case.levels.describe()),
                series: vec![Series {
                    label: "max level over the band".into(),
                    x: cols[0].clone(),
                    y: cols[1].clone(),
                }],
            }],
        };
        let _tmp = super::claim::temporary(p);
        output::write_svg(&plot, p).map_err(|e| Failure::run(e.to_string()))?;
        outln!("plot -> {}", p.display());
    }
    Ok(EXIT_OK)
}
