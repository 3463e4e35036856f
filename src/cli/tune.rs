//! `rheodyn tune CASE --band LO:HI [--search LO:HI] [-o FILE.csv] [--plot FILE.svg]`

use std::path::PathBuf;

use super::export::{check_extension, write_table};
use super::{default_output, load, Failure, EXIT_OK};
use rheodyn::frequency::robust::{robust_tune, unreachable_channels, without, FLAT_DB};
use rheodyn::frequency::tuning::{tune, Objective, Quantity, TuneSettings, TuningResult};
use rheodyn::frequency::vary::{tune_with_damping, ZETA_MAX, ZETA_MIN};
use rheodyn::model::{Case, Model};
use rheodyn::output::number::sig;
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

/// What a tuning run judges, checked against the case.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Rotor speed band (Hz).
    pub band: Band,
    /// Range of the reference tuning searched (Hz).
    pub search: Band,
    /// The quantity judged.
    pub quantity: Quantity,
    /// The chosen channels `(observed point, axis)`.
    pub channels: Vec<(usize, usize)>,
}

/// The objective of a run: the chosen channels without those the tuning cannot reach.
#[derive(Debug, Clone)]
pub struct Judged {
    /// The tuning settings with that objective.
    pub settings: TuneSettings,
    /// Chosen channels the tuning cannot move (band maximum flat over the search).
    pub unreachable: Vec<(usize, usize)>,
    /// The others.
    pub reachable: Vec<(usize, usize)>,
}

/// The band, search range, quantity and channels of a run, with the case checked for what
/// tuning needs.
pub fn plan(case: &Case, a: &Args) -> Result<Plan, Failure> {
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
    let quantity = Quantity::from_name(&a.quantity).ok_or_else(|| {
        Failure::bad_input(format!(
            "--quantity {}: expected displacement, velocity or acceleration",
            a.quantity
        ))
    })?;
    let channels = parse_channels(case, a.channel.as_deref())?;
    if let Some(m) = a.mistune {
        if !(m.is_finite() && m > 0.0 && m < 0.5) {
            return Err(Failure::bad_input(format!(
                "--mistune {m}: expected a relative detuning 0 < M < 0.5, e.g. 0.02 for ±2 %"
            )));
        }
    }
    Ok(Plan {
        band,
        search,
        quantity,
        channels,
    })
}

/// The objective: channels the tuning cannot move are left out (they would make the optimum
/// arbitrary).
pub fn judged(case: &Case, model: &Model, p: &Plan, order: u32) -> Judged {
    let mut settings = TuneSettings {
        objective: Objective {
            channels: Some(p.channels.clone()),
            quantity: p.quantity,
        },
        ..TuneSettings::default()
    };
    let k = f64::from(order);
    let unreachable = unreachable_channels(
        case,
        (p.band.0 * k, p.band.1 * k),
        p.search,
        order,
        &settings,
        9,
    );
    let reachable: Vec<(usize, usize)> = p
        .channels
        .iter()
        .copied()
        .filter(|c| !unreachable.contains(c))
        .collect();
    if !reachable.is_empty() {
        settings.objective = without(&settings.objective, model, &unreachable);
    }
    Judged {
        settings,
        unreachable,
        reachable,
    }
}

/// The tuning of a run and whether it has an optimum (not when every chosen channel is
/// unreachable or the objective is flat over the search): what `run` prints and a study row
/// records.
pub fn solve(
    case: &Case,
    model: &Model,
    p: &Plan,
    order: u32,
) -> Result<(Judged, TuningResult, bool), Failure> {
    let j = judged(case, model, p, order);
    let r = tune(case, p.band, p.search, order, &j.settings)?;
    let has_optimum = !(j.reachable.is_empty() || r.is_flat());
    Ok((j, r, has_optimum))
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let (case, model) = load(&a.case, &a.set)?;
    let p = plan(&case, a)?;
    let (band, search, quantity) = (p.band, p.search, p.quantity);
    let out = default_output(&case, a.output.as_ref(), "tune.csv");
    check_extension(&out, &["csv"], "-o")?;
    if let Some(pl) = &a.plot {
        check_extension(pl, &["svg"], "--plot")?;
    }
    let _claims = super::claim::claim_all(std::iter::once(out.as_path()).chain(a.plot.as_deref()))?;
    let name =
        |&(p, ax): &(usize, usize)| format!("{}.{}", case.observers[p].name, ["x", "y", "z"][ax]);
    let (j, r, has_optimum) = solve(&case, &model, &p, a.order)?;
    let (settings, unreachable, channels) = (&j.settings, &j.unreachable, &p.channels);
    outln!("levels: {}", quantity.describe(&case.levels));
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
                quantity.describe(&case.levels)
            ),
        ),
    ];
    let cols = vec![
        r.curve.iter().map(|c| c.0).collect::<Vec<_>>(),
        r.curve.iter().map(|c| c.1).collect(),
    ];
    let mut attrs = output::standard_attrs();
    attrs.push(("band".into(), AttrValue::Str(a.band.clone())));
    let tmp = super::claim::temporary(&out);
    write_table(&out, &channels_out, &cols, &attrs, &case.text)?;
    drop(tmp);
    outln!(
        "curve: {} tunings {}..{} Hz -> {}",
        r.curve.len(),
        sig(search.0, 6),
        sig(search.1, 6),
        out.display()
    );
    let band_text = format!("{}:{}", sig(band.0, 8), sig(band.1, 8));
    if !has_optimum {
        outln!(
            "no optimum: the largest level over {band_text} varies by {} dB (< {FLAT_DB} dB) over tunings {}..{} Hz: {} is insensitive to the tuning (choose other --channel or --quantity, or another --search)",
            sig(r.spread_db, 2),
            sig(search.0, 6),
            sig(search.1, 6),
            if j.reachable.is_empty() { "every chosen channel" } else { "the objective" }
        );
        return Ok(EXIT_OK);
    }
    let point = case
        .observers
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
    if let Some(m) = a.mistune {
        let rb = robust_tune(&case, band, search, a.order, settings, r.optimum_hz, m)?;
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
    if a.vary.is_some() {
        let d = tune_with_damping(
            &case,
            band,
            search,
            a.order,
            settings,
            (r.optimum_hz, r.optimum.level_db),
        )?;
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

/// `--channel`: `point.axis`, `point` (its vertical axis) or `*.axis`, comma-separated;
/// default the vertical axis of every observed point.
fn parse_channels(case: &Case, given: Option<&str>) -> Result<Vec<(usize, usize)>, Failure> {
    let vertical = case.body.vertical.index();
    let Some(given) = given else {
        return Ok((0..case.observers.len()).map(|p| (p, vertical)).collect());
    };
    let names: Vec<&str> = case.observers.iter().map(|o| o.name.as_str()).collect();
    let mut out = Vec::new();
    for item in given.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (point, axis) = match item.rsplit_once('.') {
            Some((p, a)) => (p, Some(a)),
            None => (item, None),
        };
        let axis = match axis {
            None => vertical,
            Some(a) => rheodyn::model::Axis::from_name(a)
                .map(|a| a.index())
                .ok_or_else(|| {
                    Failure::bad_input(format!("--channel {item}: unknown axis \"{a}\": x, y or z"))
                })?,
        };
        let points: Vec<usize> = if point == "*" {
            (0..names.len()).collect()
        } else {
            vec![names.iter().position(|n| *n == point).ok_or_else(|| {
                Failure::bad_input(format!(
                    "--channel {item}: no observed point \"{point}\": {}",
                    rheodyn::model::one_of(point, &names)
                ))
            })?]
        };
        for p in points {
            if !out.contains(&(p, axis)) {
                out.push((p, axis));
            }
        }
    }
    if out.is_empty() {
        return Err(Failure::bad_input(format!(
            "--channel {given}: no channel given; e.g. --channel {}.{}",
            names.first().unwrap_or(&"point"),
            case.body.vertical.name()
        )));
    }
    Ok(out)
}
