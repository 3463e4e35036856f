//! `rheodyn modes CASE [-o FILE.csv|FILE.uff] [--campbell FILE.svg]`: complex natural
//! frequencies; `.uff` writes the complex mode shapes at the observed points and G as
//! universal-file dataset 55 ([`rheodyn::output::uff::mode_shapes`]) instead of the two
//! tables; with `--campbell`, the Campbell diagram ([`rheodyn::output::campbell`]) and its
//! interference points and passages listed.

use std::path::PathBuf;

use super::export::check_extension;
use super::{default_output, Failure, EXIT_OK};
use rheodyn::frequency::participation::{mode_label, normalised_shape};
use rheodyn::frequency::ComplexMode;
use rheodyn::model::Model;
use rheodyn::output::campbell::CampbellPlot;
use rheodyn::output::number::sig;
use rheodyn::plan::{ModesOptions, ModesPlan};

#[derive(clap::Args, Debug)]
pub struct Args {
    pub case: PathBuf,
    #[command(flatten)]
    pub set: super::SetArgs,
    /// Output CSV (default out/<case-stem>.modes.csv); the normalised complex shapes go to
    /// `<stem>.shapes.csv` beside it. `.uff`: the complex mode shapes as UFF55 (one file).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Campbell diagram (SVG): natural frequencies with their damping against rotor speed,
    /// the order lines of the loads, interference points and passages, the band.
    #[arg(long, value_name = "FILE.svg")]
    pub campbell: Option<PathBuf>,
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let (case, model) = super::check::load_for_modes(&a.case, &a.set)?;
    let out = default_output(&case, a.output.as_ref(), "modes.csv");
    let kind = check_extension(&out, &["csv", "uff"], "-o")?;
    let uff = kind == "uff";
    if let Some(c) = &a.campbell {
        check_extension(c, &["svg"], "--campbell")?;
    }
    let shapes_out = shapes_path(&out);
    let _claims = super::claim::claim_all(
        std::iter::once(out.as_path())
            .chain((!uff).then_some(shapes_out.as_path()))
            .chain(a.campbell.as_deref()),
    )?;
    let modes = ModesPlan::with_model(&model, ModesOptions::default())
        .solve()
        .map_err(|e| Failure::run(e.to_string()))?;
    outln!(
        "complex natural frequencies of {} (time factor e^(-iωt); decay = −Im ω):",
        case.title()
    );
    outln!(
        "{:>4} {:>12} {:>14} {:>14} {:>12} {:>10}  participation (kinetic energy)",
        "mode",
        "f_hz",
        "decay_1_per_s",
        "damping_ratio",
        "elastic_hz",
        "residual"
    );
    for (i, m) in modes.iter().enumerate() {
        outln!(
            "{:>4} {:>12.5} {:>14.6} {:>14.6e} {:>12.5} {:>10}  {}",
            i + 1,
            m.f_hz(),
            m.decay(),
            m.damping_ratio(),
            m.elastic_hz,
            // an exact zero is "0", not "0.0e0"
            if m.residual == 0.0 {
                "0".to_string()
            } else {
                format!("{:.1e}", m.residual)
            },
            mode_label(&model, m)
        );
    }
    let figure = a.campbell.as_ref().map(|_| {
        CampbellPlot::new(
            case.title(),
            &modes,
            &case.orders(),
            case.rotor(),
            case.evaluation().band_hz,
        )
    });
    if uff {
        let mut text = String::new();
        let shapes = rheodyn::output::uff::mode_shapes(&model, case.title(), &modes)
            .map_err(|e| Failure::run(e.to_string()))?;
        for m in &shapes {
            rheodyn::output::uff::write_55(&mut text, m)
                .map_err(|e| Failure::run(format!("{}: {e}", out.display())))?;
        }
        let mut staged = super::claim::Staged::new();
        staged.stage_bytes(&out, text.as_bytes())?;
        if let (Some(path), Some(f)) = (&a.campbell, &figure) {
            staged.stage_bytes(path, f.render().as_bytes())?;
        }
        staged.commit()?;
        outln!(
            "mode shapes (UFF55: observed points nodes 1..{}, G node {}; largest coordinate 1) -> {}",
            model.observers().len(),
            rheodyn::output::uff::BODY_NODE,
            out.display()
        );
        if let (Some(path), Some(f)) = (&a.campbell, &figure) {
            print_campbell(f);
            outln!("Campbell diagram -> {}", path.display());
        }
        return Ok(EXIT_OK);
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
            mode_label(&model, m),
        ])
        .map_err(row_failed)?;
    }
    let text = w
        .into_inner()
        .map_err(|e| Failure::run(format!("{}: {e}", out.display())))?;
    let shapes = shapes_csv(&model, &modes)
        .map_err(|e| Failure::run(format!("{}: {e}", shapes_out.display())))?;
    // both tables beside their paths first, then renamed into place together: an
    // interruption leaves both earlier files as they were
    let mut staged = super::claim::Staged::new();
    staged.stage_bytes(&out, &text)?;
    staged.stage_bytes(&shapes_out, &shapes)?;
    if let (Some(path), Some(f)) = (&a.campbell, &figure) {
        staged.stage_bytes(path, f.render().as_bytes())?;
    }
    staged.commit()?;
    outln!("-> {}", out.display());
    outln!(
        "shapes (normalised: largest coordinate = 1, real; body m and rad, absorber masses and observed points m) -> {}",
        shapes_out.display()
    );
    if let (Some(path), Some(f)) = (&a.campbell, &figure) {
        print_campbell(f);
        outln!("Campbell diagram -> {}", path.display());
    }
    Ok(EXIT_OK)
}

/// The interference points and passages of the diagram, one table each.
fn print_campbell(f: &CampbellPlot) {
    let pct = sig(100.0 * rheodyn::frequency::interference::MARGIN, 2);
    if f.interferences.is_empty() {
        outln!("interference points (order × speed within ±{pct} % of a natural frequency at a hold or in the band): none");
    } else {
        outln!("interference points (order × speed within ±{pct} % of a natural frequency at a hold or in the band):");
        outln!(
            "{:>4} {:>12} {:>6} {:>12} {:>10} {:>11}  range",
            "mode",
            "f_hz",
            "order",
            "speed_hz",
            "speed_rpm",
            "detuning_%"
        );
        for x in &f.interferences {
            outln!(
                "{:>4} {:>12} {:>6} {:>12} {:>10} {:>11}  {}",
                x.mode + 1,
                sig(x.f_hz, 7),
                x.order,
                sig(x.speed_hz, 7),
                sig(60.0 * x.speed_hz, 6),
                sig(100.0 * x.detuning, 3),
                x.range
            );
        }
    }
    if f.passages.is_empty() {
        outln!("passages (a ramp's order × speed crossing a natural frequency): none");
    } else {
        outln!("passages (a ramp's order × speed crossing a natural frequency; expected):");
        outln!(
            "{:>4} {:>12} {:>6} {:>12} {:>10} {:>10}  ramp",
            "mode",
            "f_hz",
            "order",
            "speed_hz",
            "speed_rpm",
            "t_s"
        );
        for p in &f.passages {
            outln!(
                "{:>4} {:>12} {:>6} {:>12} {:>10} {:>10}  {}",
                p.mode + 1,
                sig(p.f_hz, 7),
                p.order,
                sig(p.speed_hz, 7),
                sig(60.0 * p.speed_hz, 6),
                sig(p.t_s, 6),
                p.kind.name()
            );
        }
    }
}

/// `<dir>/<stem>.shapes.csv` for `<dir>/<stem>.modes.csv` (or `<stem>.csv`).
fn shapes_path(out: &std::path::Path) -> PathBuf {
    let name = out
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let stem = name
        .strip_suffix(".modes.csv")
        .or_else(|| name.strip_suffix(".csv"))
        .unwrap_or(&name);
    out.with_file_name(format!("{stem}.shapes.csv"))
}

/// One row per mode: `mode,f_hz`, then `<component>.re,<component>.im` for every coordinate
/// and every observed point along x, y, z.
fn shapes_csv(model: &Model, modes: &[ComplexMode]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["mode".to_string(), "f_hz".to_string()];
    if let Some(m) = modes.first() {
        for c in normalised_shape(model, m) {
            header.push(format!("{}.re", c.name));
            header.push(format!("{}.im", c.name));
        }
    }
    w.write_record(&header)?;
    for (i, m) in modes.iter().enumerate() {
        let mut row = vec![(i + 1).to_string(), m.f_hz().to_string()];
        for c in normalised_shape(model, m) {
            row.push(format!("{:e}", c.value.re));
            row.push(format!("{:e}", c.value.im));
        }
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
