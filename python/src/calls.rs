//! One function per command: the options of a Python call turned into ONE call of the
//! library, and its result as plain Rust data (no Python types here; `lib.rs` converts).
//!
//! The checks of the options are those of the command line, worded with the Python keyword
//! names. Until the library has its command plans (`rheodyn::plan`, issue 24), the few
//! checks the command line makes before calling the library are repeated here, each marked
//! `until plan::…`; with the plans they become one `…Plan::new(&case, options)` call.

use std::time::Instant;

use rheodyn::evaluation::{RunUp, RunUpSummary};
use rheodyn::frequency::participation::mode_label;
use rheodyn::frequency::robust::{unreachable_channels, without};
use rheodyn::frequency::tuning::{tune as tune_case, Objective, Quantity, TuneSettings};
use rheodyn::frequency::{complex_modes, solve_response, ModeSettings, ResponseTable};
use rheodyn::model::{Case, Model, Rotor};
use rheodyn::settings::{HistoryMethod, TimeSettings, TimeStep, Tolerance};
use rheodyn::steady::{SpeedReport, ValidateSettings};
use rheodyn::study::headline::{validate_speeds, ValidateSummary};
use rheodyn::time::step_check::check_step;
use rheodyn::time::{Integrator, Progress, StepObserver, StepSignals, StopReason};

/// A bad option of a call (a Python `ValueError`): the keyword and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct OptionError {
    /// The keyword argument, e.g. `points`.
    pub option: &'static str,
    /// `points=0: need 1 to 10000000 points`.
    pub message: String,
}

fn bad<T>(option: &'static str, message: String) -> Result<T, Failure> {
    Err(Failure::Option(OptionError { option, message }))
}

/// Why a call failed.
#[derive(Debug)]
pub enum Failure {
    /// A bad option (nothing was computed).
    Option(OptionError),
    /// The computation failed (a retuned case that does not assemble, modes that do not
    /// converge, a speed that cannot be validated).
    Run(String),
    /// The run was stopped by the caller's progress hook (Ctrl-C, an exception).
    Stopped,
}

// ---------------------------------------------------------------------------------------------
// response

/// The options of `Case.response`.
#[derive(Debug, Clone, Copy, Default)]
pub struct ResponseOptions {
    /// Lowest frequency (Hz); default the case's `[response] from_hz`.
    pub from_hz: Option<f64>,
    /// Highest frequency (Hz).
    pub to_hz: Option<f64>,
    /// Grid points.
    pub points: Option<usize>,
    /// Load order.
    pub order: u32,
}

/// The response table `rheodyn response` writes.
pub fn response(case: &Case, model: &Model, o: ResponseOptions) -> Result<ResponseTable, Failure> {
    // until plan::ResponsePlan: the grid and order checks of `rheodyn response`
    let mut g = case.response;
    if let Some(f) = o.from_hz {
        g.from_hz = f;
    }
    if let Some(t) = o.to_hz {
        g.to_hz = t;
    }
    if let Some(p) = o.points {
        g.points = p;
    }
    if !(g.from_hz.is_finite() && g.from_hz > 0.0) {
        return bad(
            "from_hz",
            format!(
                "from_hz={} to_hz={}: need 0 < from_hz <= to_hz (Hz)",
                g.from_hz, g.to_hz
            ),
        );
    }
    if !(g.to_hz.is_finite() && g.to_hz >= g.from_hz) {
        return bad(
            "to_hz",
            format!(
                "from_hz={} to_hz={}: need 0 < from_hz <= to_hz (Hz)",
                g.from_hz, g.to_hz
            ),
        );
    }
    if g.points == 0 || g.points > 10_000_000 {
        return bad(
            "points",
            format!("points={}: need 1 to 10000000 points", g.points),
        );
    }
    check_order(case, o.order)?;
    let freqs = g.frequencies();
    let q = solve_response(model, &freqs, o.order);
    Ok(ResponseTable::new(model, &freqs, &q, o.order))
}

fn check_order(case: &Case, order: u32) -> Result<(), Failure> {
    let orders = case.orders();
    if orders.contains(&order) {
        Ok(())
    } else {
        bad(
            "order",
            format!(
                "order={order}: the case has no loads of that order; orders present: {orders:?}"
            ),
        )
    }
}

// ---------------------------------------------------------------------------------------------
// modes

/// One row of the modes CSV of `rheodyn modes`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeRow {
    /// From 1.
    pub mode: usize,
    /// Damped natural frequency (Hz).
    pub f_hz: f64,
    /// Decay rate −Im ω (1/s).
    pub decay_1_per_s: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// The dominant coordinates (participation).
    pub dominant: String,
}

/// The complex natural frequencies, as the rows of `rheodyn modes -o x.csv`.
pub fn modes(model: &Model) -> Result<Vec<ModeRow>, Failure> {
    let modes =
        complex_modes(model, &ModeSettings::default()).map_err(|e| Failure::Run(e.to_string()))?;
    Ok(modes
        .iter()
        .enumerate()
        .map(|(i, m)| ModeRow {
            mode: i + 1,
            f_hz: m.f_hz(),
            decay_1_per_s: m.decay(),
            damping_ratio: m.damping_ratio(),
            dominant: mode_label(model, m),
        })
        .collect())
}

// ---------------------------------------------------------------------------------------------
// tune

/// The options of `Case.tune`.
#[derive(Debug, Clone)]
pub struct TuneOptions {
    /// Rotor speed band (Hz).
    pub band: (f64, f64),
    /// Range of the reference tuning searched (Hz); default as `rheodyn tune`.
    pub search: Option<(f64, f64)>,
    /// Load order.
    pub order: u32,
    /// `displacement`, `velocity` or `acceleration`.
    pub quantity: String,
}

/// What `rheodyn tune` prints and writes.
#[derive(Debug, Clone)]
pub struct TuneOutcome {
    /// The band and search range used (Hz).
    pub band: (f64, f64),
    /// The search range (Hz).
    pub search: (f64, f64),
    /// The judged channels `(point, axis)`.
    pub channels: Vec<(usize, usize)>,
    /// Chosen channels the tuning cannot move (left out of the objective).
    pub unreachable: Vec<(usize, usize)>,
    /// Whether there is an optimum (the objective is not flat over the search).
    pub has_optimum: bool,
    /// The library's result (curve, optimum, spread).
    pub result: rheodyn::frequency::tuning::TuningResult,
}

fn range(option: &'static str, r: (f64, f64)) -> Result<(f64, f64), Failure> {
    if r.0.is_finite() && r.1.is_finite() && r.0 > 0.0 && r.1 > r.0 {
        Ok(r)
    } else {
        bad(
            option,
            format!(
                "{option}=({}, {}): expected (LO, HI) in Hz with 0 < LO < HI, e.g. (48, 51.25)",
                r.0, r.1
            ),
        )
    }
}

/// Minimax tuning over a band: `rheodyn tune --band LO:HI [--search LO:HI] [--order K]
/// [--quantity Q]`.
pub fn tune(case: &Case, model: &Model, o: &TuneOptions) -> Result<TuneOutcome, Failure> {
    // until plan::TunePlan: the checks, default search and judged objective of `rheodyn tune`
    let band = range("band", o.band)?;
    let search = match o.search {
        Some(s) => range("search", s)?,
        None => {
            let mid = 0.5 * (band.0 + band.1);
            let r = case.reference_tuning_hz().unwrap_or(mid);
            (r * 0.9 * band.0 / mid, r * 1.1 * band.1 / mid)
        }
    };
    if case.observers.is_empty() {
        return Err(Failure::Run(format!("{}: the case has no [[observe]] point: the levels to minimise are those of the observed points", case.path.display())));
    }
    if case.absorbers.is_empty() {
        return Err(Failure::Run(format!(
            "{}: the case has no [[absorber]] to tune",
            case.path.display()
        )));
    }
    check_order(case, o.order)?;
    let quantity = Quantity::from_name(&o.quantity).ok_or_else(|| {
        Failure::Option(OptionError {
            option: "quantity",
            message: format!(
                "quantity={:?}: expected \"displacement\", \"velocity\" or \"acceleration\"",
                o.quantity
            ),
        })
    })?;
    let vertical = case.body.vertical.index();
    let channels: Vec<(usize, usize)> = (0..case.observers.len()).map(|p| (p, vertical)).collect();
    let mut settings = TuneSettings {
        objective: Objective {
            channels: Some(channels.clone()),
            quantity,
        },
        ..TuneSettings::default()
    };
    let k = f64::from(o.order);
    let unreachable = unreachable_channels(
        case,
        (band.0 * k, band.1 * k),
        search,
        o.order,
        &settings,
        9,
    );
    let reachable = channels.iter().any(|c| !unreachable.contains(c));
    if reachable {
        settings.objective = without(&settings.objective, model, &unreachable);
    }
    let result = tune_case(case, band, search, o.order, &settings)
        .map_err(|e| Failure::Run(e.to_string()))?;
    Ok(TuneOutcome {
        band,
        search,
        has_optimum: reachable && !result.is_flat(),
        channels,
        unreachable,
        result,
    })
}

// ---------------------------------------------------------------------------------------------
// simulate

/// The options of `Case.simulate` (each `None`: the case's `[time]`, `[rotor]`).
#[derive(Debug, Clone, Default)]
pub struct SimulateOptions {
    /// Time step (s).
    pub dt: Option<f64>,
    /// Simulated duration (s).
    pub duration: Option<f64>,
    /// Keep every N-th step.
    pub every: Option<usize>,
    /// A constant rotor speed (Hz) instead of the case's programme.
    pub speed_hz: Option<f64>,
    /// `fast` or `direct`.
    pub history: Option<String>,
    /// Relative kernel tolerance of the fast history.
    pub tolerance: Option<f64>,
}

/// A run kept in memory: the trace, the tracking rows, the SPEC §7 summary.
#[derive(Debug)]
pub struct SimulateOutcome {
    /// The trace channels (CSV names as `rheodyn simulate -o x.csv` writes them).
    pub channels: Vec<rheodyn::channel::Channel>,
    /// The kept rows, row after row.
    pub rows: Vec<f64>,
    /// The tracking channels (`tracking/order1/…`).
    pub tracking_channels: Vec<rheodyn::channel::Channel>,
    /// The tracking rows, row after row.
    pub tracking: Vec<f64>,
    /// The summary (what `/summary` of the trace holds: [`RunUpSummary::attrs`]).
    pub summary: RunUpSummary,
    /// Why the run stopped.
    pub stop: StopReason,
    /// Steps taken.
    pub steps: usize,
    /// Time reached (s).
    pub t: f64,
    /// The settings that ran.
    pub settings: TimeSettings,
    /// Warnings of the step check (under-resolved forcing or modes).
    pub warnings: Vec<String>,
}

/// The observer of an in-memory run: rows, tracking, summary, and the caller's hook.
struct Collect<'h> {
    rows: Vec<f64>,
    tracking: Vec<f64>,
    run_up: RunUp,
    hook: &'h mut dyn FnMut(&Progress) -> bool,
    stopped: bool,
}

impl StepObserver for Collect<'_> {
    fn record(&mut self, row: &[f64]) -> Result<(), String> {
        self.rows.extend_from_slice(row);
        Ok(())
    }

    fn every_step(&self) -> bool {
        true
    }

    fn step(&mut self, s: &StepSignals<'_>) -> Result<(), String> {
        if let Some(tracked) = self.run_up.step(s) {
            self.tracking.extend_from_slice(tracked);
        }
        Ok(())
    }

    fn progress(&mut self, p: &Progress) -> Option<StopReason> {
        if (self.hook)(p) {
            None
        } else {
            self.stopped = true;
            Some(StopReason::Interrupted("stopped by the caller".into()))
        }
    }
}

/// A time-domain run kept in memory (`rheodyn simulate`, without a file): `hook` is called
/// about every 1000 steps and returns `false` to stop the run ([`Failure::Stopped`]).
pub fn simulate(
    case: &Case,
    model: &Model,
    o: &SimulateOptions,
    hook: &mut dyn FnMut(&Progress) -> bool,
) -> Result<SimulateOutcome, Failure> {
    // until plan::SimulatePlan: the checks of `rheodyn simulate`
    let ts = case.time;
    let dt = match o.dt {
        None => ts.dt(),
        Some(d) => TimeStep::new(d).or_else(|_| {
            bad(
                "dt",
                format!("dt={d}: the time step must be finite and > 0 s"),
            )
        })?,
    };
    let duration = o.duration.unwrap_or(ts.duration());
    if !(duration.is_finite() && duration > 0.0) {
        return bad(
            "duration",
            format!("duration={duration}: must be finite and > 0 s"),
        );
    }
    let every = o.every.unwrap_or(ts.every());
    if every == 0 {
        return bad("every", "every=0: keep every N-th step with N >= 1".into());
    }
    let tolerance = match o.tolerance {
        Some(t) => Tolerance::new(t).or_else(|_| {
            bad(
                "tolerance",
                format!("tolerance={t}: need 1e-15 < tolerance < 0.1"),
            )
        })?,
        None => match ts.history() {
            HistoryMethod::Fast(t) => t,
            HistoryMethod::Direct => Tolerance::DEFAULT,
        },
    };
    let history = match o.history.as_deref() {
        Some("direct") => HistoryMethod::Direct,
        Some("fast") => HistoryMethod::Fast(tolerance),
        Some(h) => {
            return bad(
                "history",
                format!("history={h:?}: expected \"fast\" or \"direct\""),
            )
        }
        None => match ts.history() {
            HistoryMethod::Direct => HistoryMethod::Direct,
            HistoryMethod::Fast(_) => HistoryMethod::Fast(tolerance),
        },
    };
    let n = duration / dt.get();
    if n < 1.0 - 1e-9 || (n - n.round()).abs() > 1e-6 {
        return bad(
            "duration",
            format!(
                "duration={duration}: not a whole number (>= 1) of time steps of dt={} s ({n:.4} steps)",
                dt.get()
            ),
        );
    }
    if n.round() > 1e10 {
        return bad(
            "duration",
            format!("duration/dt = {:e} steps: at most 1e10", n.round()),
        );
    }
    if history == HistoryMethod::Direct && n.round() > 2e6 {
        return bad(
            "history",
            format!("history=\"direct\" with {:e} steps: the direct history costs O(N²) work and O(N) memory; use \"fast\" for runs over 2e6 steps", n.round()),
        );
    }
    let rotor = match o.speed_hz {
        Some(s) if !(s.is_finite() && s > 0.0) => {
            return bad(
                "speed_hz",
                format!("speed_hz={s}: must be finite and > 0 Hz"),
            )
        }
        Some(s) => Rotor::Constant { speed_hz: s },
        None => case.rotor.clone().ok_or_else(|| Failure::Option(OptionError {
            option: "speed_hz",
            message: format!("{}: the case has no [rotor] speed programme: add a [rotor] table or run at a constant speed with speed_hz=…", case.path.display()),
        }))?,
    };
    let settings = TimeSettings::new(dt, duration, history, every).map_err(|e| {
        Failure::Option(OptionError {
            option: "duration",
            message: format!("{}: {e}", case.path.display()),
        })
    })?;
    let step = check_step(model, &rotor, dt).map_err(|e| {
        Failure::Option(OptionError {
            option: "dt",
            message: format!("{}: {e}", case.path.display()),
        })
    })?;
    // the library call: the integrator, observed by the run-up evaluation
    let integ = Integrator::new(model, rotor, settings).map_err(|e| {
        Failure::Option(OptionError {
            option: "dt",
            message: format!("{}: {e}", case.path.display()),
        })
    })?;
    let channels = integ.channels();
    let run_up = RunUp::new(model, &case.evaluation, &integ);
    let tracking_channels = run_up.tracker().channels();
    let mut obs = Collect {
        rows: Vec::new(),
        tracking: Vec::new(),
        run_up,
        hook,
        stopped: false,
    };
    let sol = integ.run(&mut obs);
    if obs.stopped {
        return Err(Failure::Stopped);
    }
    Ok(SimulateOutcome {
        channels,
        summary: obs.run_up.summary(),
        rows: obs.rows,
        tracking_channels,
        tracking: obs.tracking,
        stop: sol.stop,
        steps: sol.steps_taken,
        t: sol.final_state.t,
        settings,
        warnings: step.warnings,
    })
}

/// Wall-clock pacing of a hook: `due()` is true at most every `period`.
#[derive(Debug)]
pub struct Pace {
    last: Instant,
    period: std::time::Duration,
}

impl Pace {
    /// A pace of `period`, the first due one period from now.
    pub fn new(period: std::time::Duration) -> Pace {
        Pace {
            last: Instant::now(),
            period,
        }
    }

    /// Whether a period has passed since the last time this returned true.
    pub fn due(&mut self) -> bool {
        if self.last.elapsed() >= self.period {
            self.last = Instant::now();
            true
        } else {
            false
        }
    }
}

// ---------------------------------------------------------------------------------------------
// validate

/// The options of `Case.validate`.
#[derive(Debug, Clone)]
pub struct ValidateOptions {
    /// Speeds (Hz); default as `rheodyn validate`.
    pub at: Option<Vec<f64>>,
    /// Largest accepted error.
    pub tolerance: f64,
    /// Time step (s); default chosen per speed.
    pub dt: Option<f64>,
    /// Longest simulated time per speed (s).
    pub max_duration: f64,
}

/// What `rheodyn validate` reports: per speed, and over all of them.
#[derive(Debug)]
pub struct ValidateOutcome {
    /// The speeds validated (Hz).
    pub speeds: Vec<f64>,
    /// One report per speed.
    pub reports: Vec<SpeedReport>,
    /// Largest error and whether every transient settled.
    pub summary: ValidateSummary,
}

/// Time domain against frequency domain at constant speeds (`rheodyn validate`);
/// `progress(i, t, t_end)` for speed `i`.
pub fn validate(
    case: &Case,
    model: &Model,
    o: &ValidateOptions,
    progress: &mut dyn FnMut(usize, f64, f64),
) -> Result<ValidateOutcome, Failure> {
    // until plan::ValidatePlan: the checks and default speeds of `rheodyn validate`
    let speeds = match &o.at {
        Some(v) => {
            if v.is_empty() || v.iter().any(|f| !(f.is_finite() && *f > 0.0)) {
                return bad(
                    "at",
                    format!("at={v:?}: expected speeds in Hz > 0, e.g. [45, 50, 55]"),
                );
            }
            v.clone()
        }
        None => {
            let (lo, hi) = match (&case.rotor, case.evaluation.band_hz) {
                (Some(Rotor::Constant { speed_hz }), _) => (*speed_hz, *speed_hz),
                (Some(r), _) => r.speed_range(),
                (None, Some(band)) => band,
                (None, None) => return bad("at", format!("{}: the case has no [rotor] and no [evaluation] band_hz to take speeds from: give the speeds with at=[…]", case.path.display())),
            };
            let mut v: Vec<f64> = [lo, 0.5 * (lo + hi), hi]
                .into_iter()
                .filter(|&f| f > 0.0)
                .collect();
            v.dedup();
            v
        }
    };
    if !(o.tolerance.is_finite() && o.tolerance > 0.0 && o.tolerance < 1.0) {
        return bad(
            "tolerance",
            format!("tolerance={}: need 0 < tolerance < 1", o.tolerance),
        );
    }
    let dt = match o.dt {
        None => None,
        Some(h) => Some(TimeStep::new(h).or_else(|_| {
            bad(
                "dt",
                format!("dt={h}: the time step must be finite and > 0 s"),
            )
        })?),
    };
    if !(o.max_duration.is_finite() && o.max_duration > 0.0) {
        return bad(
            "max_duration",
            format!("max_duration={}: must be finite and > 0 s", o.max_duration),
        );
    }
    if case.forces.is_empty() {
        return Err(Failure::Run(format!(
            "{}: the case has no [[force]]: nothing to validate",
            case.path.display()
        )));
    }
    if let Some(h) = dt {
        for &f in &speeds {
            check_step(model, &Rotor::Constant { speed_hz: f }, h).map_err(|e| {
                Failure::Option(OptionError {
                    option: "dt",
                    message: format!("{}: {e}", case.path.display()),
                })
            })?;
        }
    }
    let settings = ValidateSettings {
        tolerance: o.tolerance,
        dt,
        max_duration: o.max_duration,
        ..ValidateSettings::default()
    };
    let mut reports = Vec::new();
    let summary = validate_speeds(model, &speeds, &settings, progress, &mut |r| {
        reports.push(r.clone())
    })
    .map_err(|(f, e)| Failure::Run(format!("{} at {f} Hz: {e}", case.path.display())))?;
    Ok(ValidateOutcome {
        speeds,
        reports,
        summary,
    })
}
