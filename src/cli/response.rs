//! `rheodyn response CASE [--from --to --points --order K] [-o FILE.csv|.h5|.uff] [--plot FILE.svg [--bare]]`
//!
//! `.uff`: the complex acceleration spectra of every observed point and axis and of G's
//! body coordinates as universal-file dataset 58 ([`rheodyn::output::uff::response_spectra`]).

use std::path::PathBuf;

use super::claim::Staged;
use super::export::{check_extension, stage_table};
use super::{default_output, load, Failure, EXIT_OK};
use num_complex::Complex64;
use rheodyn::channel::{Channel, Dof};
use rheodyn::frequency::base_motion::solve_base_motion;
use rheodyn::frequency::frf::peak;
use rheodyn::frequency::negligible::structurally_zero;
use rheodyn::frequency::Column;
use rheodyn::model::Model;
use rheodyn::output::frf_plot::{frf_plot, transmissibility_plot};
use rheodyn::output::number::sig;
use rheodyn::output::response_plot::ResponsePlot;
use rheodyn::output::{self, uff, AttrValue};
use rheodyn::plan::{BaseMotionPlan, FrfPlan, ResponseOptions, ResponsePlan};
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
    /// Output file: .csv, .h5 or .uff (UFF58 complex acceleration spectra; default
    /// out/<case-stem>.csv).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Also plot the levels as SVG.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// With --plot: overlay the same body without absorbers.
    #[arg(long, requires = "plot")]
    pub bare: bool,
    /// FRFs per unit force instead of the response to the case's loads: 1 N at the observed
    /// point POINT along AXIS (x, y, z); the table holds the receptance, mobility and
    /// accelerance of every observed point and axis (magnitude and phase) and the force
    /// transmissibility (default output out/<case-stem>.frf.csv).
    #[arg(long, value_name = "POINT:AXIS", conflicts_with = "base")]
    pub input: Option<String>,
    /// The response to a unit harmonic foundation motion instead (1 m along x, y, z or 1 rad
    /// about rx, ry, rz through G): motion transmissibility of every observed point and axis,
    /// deflection and force of every support element, foundation force (magnitude and phase;
    /// default output out/<case-stem>.base.csv).
    #[arg(long, value_name = "AXIS")]
    pub base: Option<String>,
    /// With -o FILE.uff: write binary UFF 58b (every value an IEEE double, read back exactly)
    /// instead of ASCII 58 (13-column abscissa fields).
    #[arg(long)]
    pub uff_binary: bool,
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
    if let Some(input) = &a.input {
        return run_frf(a, &case, &model, input);
    }
    if let Some(dof) = &a.base {
        return run_base(a, &case, &model, dof);
    }
    let plan = ResponsePlan::with_model(&case, &model, options(a))?;
    let freqs = plan.frequencies().to_vec();
    let (out, kind, _claims) = claim_outputs(a, &case, "csv", &["csv", "h5", "uff"])?;
    let (table, q) = plan.solve_with_amplitudes();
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
    if kind == "uff" {
        let bytes = uff_bytes(a, &case, &plan, &q)?;
        staged.stage_bytes(&out, &bytes)?;
    } else {
        stage_table(&mut staged, &out, &channels, &columns, &attrs, case.text())?;
    }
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

/// `response --input POINT:AXIS`: the FRF table (and its plot), staged and renamed into place
/// together.
fn run_frf(
    a: &Args,
    case: &rheodyn::model::Case,
    model: &Model,
    input: &str,
) -> Result<i32, Failure> {
    let plan = FrfPlan::with_model(case, model, &options(a), input)?;
    let (out, ext, _claims) = claim_outputs(a, case, "frf.csv", &["csv", "h5", "uff"])?;
    let table = plan.solve();
    // UFF58 FRFs (function type 4): the accelerance of every observed point and axis
    let uff_bytes = (ext == "uff")
        .then(|| {
            uff::frf_functions(model, case.title(), &table)
                .and_then(|f| uff::functions_58(&f, uff::Encoding::binary_if(a.uff_binary)))
                .map_err(|e| Failure::run(e.to_string()))
        })
        .transpose()?;
    let bare = bare_model(a, case)?
        .map(|m| Ok::<_, Failure>(FrfPlan::with_model(case, &m, &options(a), input)?.solve()))
        .transpose()?;
    write_transfer(
        a,
        case,
        &out,
        table.columns(model),
        [
            ("input".into(), AttrValue::Str(plan.input().name(model))),
            (
                "frf".into(),
                AttrValue::Str(
                    "per newton of a unit harmonic force at the input (time factor e^(-iwt)): receptance m/N, mobility (m/s)/N, accelerance (m/s2)/N, force transmissibility 1".into(),
                ),
            ),
        ],
        uff_bytes,
        || frf_plot(model, case.title(), &table, bare.as_ref()),
    )?;
    print_header(
        &format!("FRFs of a unit force at {}", plan.input().name(model)),
        plan.frequencies(),
        &out,
    );
    let freqs = plan.frequencies();
    // the largest receptance of every point and axis, and where
    print_peaks(
        model,
        &table.receptance,
        "not excited by this input",
        |_, k, top| format!("max receptance {} m/N at {:.4} Hz", sig(top, 5), freqs[k]),
    );
    if let Some(p) = &a.plot {
        outln!("plot -> {}", p.display());
    }
    Ok(EXIT_OK)
}

/// `response --base AXIS`: the unit-foundation-motion table (and its plot), staged and renamed
/// into place together.
fn run_base(
    a: &Args,
    case: &rheodyn::model::Case,
    model: &Model,
    dof: &str,
) -> Result<i32, Failure> {
    let plan = BaseMotionPlan::with_model(case, model, &options(a), dof)?;
    let (out, _, _claims) = claim_outputs(a, case, "base.csv", &["csv", "h5"])?;
    let table = plan.solve();
    let bare =
        bare_model(a, case)?.map(|m| solve_base_motion(case, &m, plan.frequencies(), plan.input()));
    write_transfer(
        a,
        case,
        &out,
        table.columns(model),
        [
            ("base".into(), AttrValue::Str(dof.to_string())),
            (
                "per".into(),
                AttrValue::Str(
                    "per unit harmonic foundation motion (1 m, or 1 rad about G at rest; time factor e^(-iwt)): absolute point displacement, support deflection (body end minus foundation end), support force".into(),
                ),
            ),
        ],
        None,
        || transmissibility_plot(model, case.title(), &table, bare.as_ref()),
    )?;
    print_header(
        &format!("unit foundation motion along {dof}"),
        plan.frequencies(),
        &out,
    );
    let freqs = plan.frequencies();
    print_peaks(
        model,
        &table.transmissibility,
        "not moved by this foundation motion",
        |v, k, top| {
            format!(
                "max transmissibility {} ({:+.2} dB) at {:.4} Hz; {} at {} Hz",
                sig(top, 5),
                20.0 * top.log10(),
                freqs[k],
                sig(v[v.len() - 1].norm(), 5),
                sig(freqs[freqs.len() - 1], 8)
            )
        },
    );
    if let Some(p) = &a.plot {
        outln!("plot -> {}", p.display());
    }
    Ok(EXIT_OK)
}

/// The table's path (`-o`, default `out/<case-stem>.<default>`) and kind among `allowed`, and
/// `--plot`'s, checked and claimed before any work.
fn claim_outputs(
    a: &Args,
    case: &rheodyn::model::Case,
    default: &str,
    allowed: &[&str],
) -> Result<(PathBuf, String, Vec<super::claim::Claim>), Failure> {
    let out = default_output(case, a.output.as_ref(), default);
    let ext = check_extension(&out, allowed, "-o")?;
    if a.uff_binary && ext != "uff" {
        return Err(Failure::bad_input(format!(
            "--uff-binary: -o {} is no UFF file; give -o FILE.uff{}",
            out.display(),
            if allowed.contains(&"uff") {
                ""
            } else {
                " (this response has no UFF form: CSV or HDF5 only)"
            }
        )));
    }
    if let Some(p) = &a.plot {
        check_extension(p, &["svg"], "--plot")?;
    }
    let claims = super::claim::claim_all(std::iter::once(out.as_path()).chain(a.plot.as_deref()))?;
    Ok((out, ext, claims))
}

/// With `--plot --bare`: the case's body without absorbers.
fn bare_model(a: &Args, case: &rheodyn::model::Case) -> Result<Option<Model>, Failure> {
    (a.plot.is_some() && a.bare)
        .then(|| Model::build(&case.without_absorbers()).map_err(Failure::from))
        .transpose()
}

/// Stage a per-unit-input table at `out` (its UFF text when given, else CSV or HDF5 with the
/// standard attributes and `attrs`) and, with `--plot`, the figure `plot` draws; rename both
/// into place together.
fn write_transfer(
    a: &Args,
    case: &rheodyn::model::Case,
    out: &std::path::Path,
    columns: Vec<Column>,
    attrs: [(String, AttrValue); 2],
    uff_bytes: Option<Vec<u8>>,
    plot: impl FnOnce() -> output::Plot,
) -> Result<(), Failure> {
    let mut staged = Staged::new();
    match uff_bytes {
        Some(bytes) => staged.stage_bytes(out, &bytes)?,
        None => {
            let (channels, values): (Vec<Channel>, Vec<Vec<f64>>) =
                columns.into_iter().map(|c| (c.channel, c.values)).unzip();
            let mut all = output::standard_attrs();
            all.extend(attrs);
            stage_table(&mut staged, out, &channels, &values, &all, case.text())?;
        }
    }
    if let Some(p) = &a.plot {
        staged.stage_bytes(p, output::render_svg(&plot()).as_bytes())?;
    }
    staged.commit()
}

/// `response: <what> over <n> frequencies <from>..<to> Hz -> <out>`.
fn print_header(what: &str, freqs: &[f64], out: &std::path::Path) {
    outln!(
        "response: {what} over {} frequencies {}..{} Hz -> {}",
        freqs.len(),
        sig(freqs[0], 8),
        sig(freqs[freqs.len() - 1], 8),
        out.display()
    );
}

/// One line per observed point and axis: its peak by `line(values, index, peak)`, or `zero
/// (<zero>)` where the peak is round-off of the loudest.
fn print_peaks(
    model: &Model,
    rows: &[(usize, Dof, Vec<Complex64>)],
    zero: &str,
    line: impl Fn(&[Complex64], usize, f64) -> String,
) {
    let loudest = rows.iter().map(|(_, _, v)| peak(v).1).fold(0.0, f64::max);
    for (p, axis, v) in rows {
        let name = format!("{}.{}", model.observers()[*p].name, axis.name());
        let (k, top) = peak(v);
        if structurally_zero(top, loudest) {
            outln!("  {name}: zero ({zero})");
        } else {
            outln!("  {name}: {}", line(v, k, top));
        }
    }
}

/// The UFF58 bytes of a response (ASCII or 58b by `--uff-binary`): one complex acceleration
/// spectrum per observed point and axis, then per body coordinate of G.
fn uff_bytes(
    a: &Args,
    case: &rheodyn::model::Case,
    plan: &ResponsePlan,
    q: &[nalgebra::DVector<num_complex::Complex64>],
) -> Result<Vec<u8>, Failure> {
    uff::response_spectra(
        plan.model(),
        case.title(),
        plan.frequencies(),
        q,
        plan.order(),
    )
    .and_then(|f| uff::functions_58(&f, uff::Encoding::binary_if(a.uff_binary)))
    .map_err(|e| Failure::run(e.to_string()))
}
