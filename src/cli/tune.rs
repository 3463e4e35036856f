//! `rheodyn tune CASE --band LO:HI [--search LO:HI] [-o FILE.csv] [--plot FILE.svg]`
//!
//! Every figure (the curve, the references, the robust and damped optima) is computed before
//! any file is written; the curve and the plot are then staged and renamed into place
//! together ([`super::claim::Staged`]), so an interrupted tuning leaves both paths as they
//! were.

use std::path::PathBuf;

use super::claim::Staged;
use super::export::{check_extension, stage_table};
use super::{default_output, load, Failure, EXIT_OK};
use rheodyn::channel::Channel;
use rheodyn::frequency::robust::FLAT_DB;
use rheodyn::frequency::vary::{ZETA_MAX, ZETA_MIN};
use rheodyn::output::number::sig;
use rheodyn::output::tune_plot::TunePlot;
use rheodyn::output::{self, AttrValue};
use rheodyn::plan::RANGE_RULE;
use rheodyn::plan::{TuneFindings, TuneOptions, TunePlan};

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
    /// Observed channels to judge, comma-separated: `point.axis` (`paw1.x`), `point` (its
    /// vertical axis, `[body] vertical`) or `*.axis` (every point along that axis). Default:
    /// the vertical axis of every observed point.
    #[arg(long)]
    pub channel: Option<String>,
    /// The quantity judged: displacement (dB re 1e-12 m), velocity (dB re 1e-9 m/s) or
    /// acceleration (dB re the case's reference).
    #[arg(long, default_value = "acceleration")]
    pub quantity: String,
    /// Also find the tuning minimising the worst band maximum over ± this relative common
    /// detuning of all absorbers (e.g. 0.02 for ±2 %).
    #[arg(long, allow_hyphen_values = true)]
    pub mistune: Option<f64>,
    /// Also optimise a second variable with the tuning: `damping` (a common damping ratio of
    /// every absorber stage, 1e-4 to 0.3).
    #[arg(long, value_parser = ["damping"])]
    pub vary: Option<String>,
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Parse `LO:HI` into two numbers (their rule is the plan's).
pub fn parse_range(s: &str, flag: &str) -> Result<(f64, f64), Failure> {
    let bad = || Failure::bad_input(format!("{flag} {s}: {RANGE_RULE}"));
    let (lo, hi) = s.split_once(':').ok_or_else(bad)?;
    Ok((
        lo.trim().parse().map_err(|_| bad())?,
        hi.trim().parse().map_err(|_| bad())?,
    ))
}

/// The options of a tuning, from the flags.
pub fn options(a: &Args) -> Result<TuneOptions, Failure> {
    Ok(TuneOptions {
        band_hz: parse_range(&a.band, "--band")?,
        search_hz: a
            .search
            .as_deref()
            .map(|s| parse_range(s, "--search"))
            .transpose()?,
        order: a.order,
        quantity: a.quantity.clone(),
        channels: a.channel.clone(),
        mistune: a.mistune,
        vary_damping: a.vary.is_some(),
    })
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let (case, model) = load(&a.case, &a.set)?;
    let p = TunePlan::with_model(&case, &model, options(a)?)?;
    let (band, search, quantity) = (p.band(), p.search(), p.quantity());
    let out = default_output(&case, a.output.as_ref(), "tune.csv");
    check_extension(&out, &["csv"], "-o")?;
    if let Some(pl) = &a.plot {
        check_extension(pl, &["svg"], "--plot")?;
    }
    let _claims = super::claim::claim_all(std::iter::once(out.as_path()).chain(a.plot.as_deref()))?;
    let name =
        |&(p, ax): &(usize, usize)| format!("{}.{}", case.observers()[p].name, ["x", "y", "z"][ax]);
    let outcome = p.solve()?;
    let (j, r, has_optimum) = (&outcome.judged, &outcome.result, outcome.has_optimum);
    let (unreachable, channels) = (&j.unreachable, p.channels());
    outln!("levels: {}", quantity.describe(&case.levels()));
    outln!(
        "channels: {}",
        channels.iter().map(name).collect::<Vec<_>>().join(", ")
    );
    if !unreachable.is_empty() {
        outln!(
            "left out, the tuning cannot reach them (band maximum varies by < {} dB over the search): {}",
            FLAT_DB,
            unreachable.iter().map(name).collect::<Vec<_>>().join(", ")
        );
    }
    let channels_out = [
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
            &format!(
                "largest level over the band, {}",
                quantity.describe(&case.levels())
            ),
        ),
    ];
    let cols = vec![
        r.curve.iter().map(|c| c.0).collect::<Vec<_>>(),
        r.curve.iter().map(|c| c.1).collect(),
    ];
    let band_text = format!("{}:{}", sig(band.0, 8), sig(band.1, 8));
    let found = p.findings(&outcome)?;
    // the slow parts (robust and damped optima) before any file is written
    let robust = if has_optimum {
        p.robust(&outcome)?
    } else {
        None
    };
    let damping = if has_optimum {
        p.damping(&outcome)?
    } else {
        None
    };
    let mut attrs = output::standard_attrs();
    attrs.push(("band".into(), AttrValue::Str(a.band.clone())));
    let mut staged = Staged::new();
    stage_table(&mut staged, &out, &channels_out, &cols, &attrs, case.text())?;
    // (no plot when there is no optimum, as before: the plot marks the optimum's curve)
    let plot_path = a.plot.as_ref().filter(|_| has_optimum);
    if let Some(pl) = plot_path {
        let plot = TunePlot::new(&case, &p, &outcome, &found, robust.as_ref());
        staged.stage_bytes(pl, plot.render().as_bytes())?;
    }
    staged.commit()?;
    outln!(
        "curve: {} tunings {}..{} Hz -> {}",
        r.curve.len(),
        sig(search.0, 6),
        sig(search.1, 6),
        out.display()
    );
    let references = format!(
        "  bare machine (no absorbers): {:.2} dB; the case's own tuning ({:.4} Hz): {:.2} dB",
        found.bare.level_db, found.own_hz, found.own.level_db
    );
    let own_warning = |found: &TuneFindings| {
        if let Some(e) = found.own_worse_than_bare_db() {
            errln!(
                "warning: the case's own tuning ({:.4} Hz) is {:.2} dB worse than no absorbers at all ({:.2} dB against {:.2} dB bare)",
                found.own_hz,
                e,
                found.own.level_db,
                found.bare.level_db
            );
        }
    };
    if !has_optimum {
        outln!(
            "no optimum: the largest level over {band_text} varies by {} dB (< {FLAT_DB} dB) over tunings {}..{} Hz: {} is insensitive to the tuning (choose other --channel or --quantity, or another --search)",
            sig(r.spread_db, 2),
            sig(search.0, 6),
            sig(search.1, 6),
            if j.reachable.is_empty() { "every chosen channel" } else { "the objective" }
        );
        outln!("{references}");
        own_warning(&found);
        return Ok(EXIT_OK);
    }
    let point = case
        .observers()
        .get(r.optimum.point)
        .map_or("-", |o| o.name.as_str());
    let axis = ["x", "y", "z"][r.optimum.axis];
    // exactly the SPEC §6 line (scripts parse it); the worst point goes on its own line
    outln!(
        "optimum: {:.4} Hz, max level {:.2} dB over {band_text}",
        r.optimum_hz,
        r.optimum.level_db
    );
    outln!(
        "  largest level at the optimum: {point}.{axis} at {:.4} Hz",
        r.optimum.f_hz
    );
    let pct = |x: f64| {
        format!(
            "{}{} %",
            if x < 0.0 { "−" } else { "+" },
            sig(100.0 * x.abs(), 3)
        )
    };
    outln!(
        "  {}",
        found
            .detuned
            .iter()
            .enumerate()
            .map(|(i, d)| format!(
                "at ±{} %{}: {:.2} dB (worst at {}{})",
                sig(100.0 * d.detuning, 3),
                if i == 0 {
                    " common detuning of every absorber"
                } else {
                    ""
                },
                d.worst_db(),
                pct(d.worst_side()),
                found
                    .above_bare_db(d.worst_db())
                    .map_or(String::new(), |e| format!(
                        "; {e:.2} dB above the bare machine"
                    ))
            ))
            .collect::<Vec<_>>()
            .join("; ")
    );
    outln!("{references}");
    own_warning(&found);
    if let Some(e) = found.optimum_worse_than_bare_db() {
        errln!(
            "warning: the optimum ({:.4} Hz) is {:.2} dB worse than no absorbers at all ({:.2} dB against {:.2} dB bare): no tuning searched ({}..{} Hz) helps over {band_text}",
            found.optimum_hz,
            e,
            found.optimum_db,
            found.bare.level_db,
            sig(search.0, 6),
            sig(search.1, 6)
        );
    }
    if let Some(rb) = robust {
        let m = rb.mistune;
        outln!(
            "robust optimum: {:.4} Hz, max level {:.2} dB over {band_text}",
            rb.robust_hz,
            rb.robust_level_db
        );
        outln!(
            "  worst case over ±{} % common detuning: robust {:.4} Hz {:.2} dB nominal, {:.2} dB worst; nominal {:.4} Hz {:.2} dB nominal, {:.2} dB worst",
            sig(100.0 * m, 3),
            rb.robust_hz,
            rb.robust_level_db,
            rb.robust_worst_db,
            rb.nominal_hz,
            r.optimum.level_db,
            rb.nominal_worst_db
        );
    }
    if let Some(d) = damping {
        match d.damping_ratio {
            Some(z) => outln!(
                "optimum with damping: {:.4} Hz, damping ratio {} (every absorber stage), max level {:.2} dB over {band_text}",
                d.tuned_hz,
                sig(z, 3),
                d.level_db
            ),
            None => outln!(
                "optimum with damping: none better than the case's own damping (ratios {}–{} searched)",
                sig(ZETA_MIN, 2),
                sig(ZETA_MAX, 2)
            ),
        }
    }
    if let Some(pl) = plot_path {
        outln!("plot -> {}", pl.display());
    }
    Ok(EXIT_OK)
}
