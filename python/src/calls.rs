//! One function per command: the options of a Python call turned into the command's plan
//! ([`rheodyn::plan`]: every guard of the command line, checked once) and its run, with the
//! result as plain Rust data (no Python types here; `lib.rs` converts).
//!
//! The only glue is the Python side of the words: keyword names ([`keyword`]) and the
//! `history` string.

use rheodyn::channel::Channel;
use rheodyn::evaluation::{RunUp, RunUpSummary};
use rheodyn::frequency::participation::mode_label;
use rheodyn::frequency::robust::RobustTuning;
use rheodyn::frequency::vary::DampedOptimum;
use rheodyn::frequency::ResponseTable;
use rheodyn::model::{Case, Model};
use rheodyn::plan::{
    HistoryChoice, ModesOptions, ModesPlan, PlanError, PlanOption, ResponseOptions, ResponsePlan,
    SimulateOptions, SimulatePlan, TuneOptions, TunePlan, ValidateOptions, ValidatePlan,
};
use rheodyn::settings::TimeSettings;
use rheodyn::steady::SpeedReport;
use rheodyn::study::headline::ValidateSummary;
use rheodyn::time::{Progress, StepObserver, StepSignals, StopReason};

/// The Python keyword of a plan option.
pub fn keyword(o: PlanOption) -> &'static str {
    match o {
        PlanOption::Dt => "dt",
        PlanOption::Duration => "duration",
        PlanOption::History => "history",
        PlanOption::Tolerance => "tolerance",
        PlanOption::Every => "every",
        PlanOption::Speed => "speed_hz",
        PlanOption::At => "at",
        PlanOption::MaxDuration => "max_duration",
        PlanOption::From => "from_hz",
        PlanOption::To => "to_hz",
        PlanOption::Points => "points",
        PlanOption::Order => "order",
        PlanOption::Band => "band",
        PlanOption::Search => "search",
        PlanOption::Quantity => "quantity",
        PlanOption::Channel => "channels",
        PlanOption::Mistune => "mistune",
        PlanOption::CheckpointEvery => "checkpoint_every",
        PlanOption::Input => "input",
        PlanOption::Base => "base",
    }
}

/// Why a call failed.
#[derive(Debug)]
pub enum Failure {
    /// The plan refused the options or the case (nothing was computed).
    Plan(PlanError),
    /// A Python-side option that is not a plan option's value (the `history` string).
    Option {
        /// The keyword.
        option: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The computation failed (a retuned case that does not assemble, modes that do not
    /// converge, a speed that cannot be validated).
    Run(String),
    /// The run was stopped by the caller's progress hook (Ctrl-C, an exception).
    Stopped,
}

impl From<PlanError> for Failure {
    fn from(e: PlanError) -> Self {
        Failure::Plan(e)
    }
}

// ---------------------------------------------------------------------------------------------
// response

/// The response table `rheodyn response` writes.
pub fn response(case: &Case, model: &Model, o: ResponseOptions) -> Result<ResponseTable, Failure> {
    Ok(ResponsePlan::with_model(case, model, o)?.solve())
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
    let modes = ModesPlan::with_model(model, ModesOptions::default())
        .solve()
        .map_err(|e| Failure::Run(e.to_string()))?;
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

/// What `rheodyn tune` prints and writes.
#[derive(Debug, Clone)]
pub struct TuneOutcome {
    /// The band (Hz).
    pub band: (f64, f64),
    /// The search range (Hz).
    pub search: (f64, f64),
    /// The judged channels `(point, axis)`.
    pub channels: Vec<(usize, usize)>,
    /// The plan's outcome: objective (unreachable channels), curve, optimum.
    pub outcome: rheodyn::plan::TuneOutcome,
    /// The robust tuning, when `mistune` was given (and there is an optimum).
    pub robust: Option<RobustTuning>,
    /// The optimum with a common damping ratio, when asked for (and there is an optimum).
    pub damping: Option<DampedOptimum>,
}

/// Minimax tuning over a band: `rheodyn tune`.
pub fn tune(case: &Case, model: &Model, o: TuneOptions) -> Result<TuneOutcome, Failure> {
    let plan = TunePlan::with_model(case, model, o)?;
    let run = |e: rheodyn::model::CaseError| Failure::Run(e.to_string());
    let outcome = plan.solve().map_err(run)?;
    let (robust, damping) = if outcome.has_optimum {
        (
            plan.robust(&outcome).map_err(run)?,
            plan.damping(&outcome).map_err(run)?,
        )
    } else {
        (None, None)
    };
    Ok(TuneOutcome {
        band: plan.band(),
        search: plan.search(),
        channels: plan.channels().to_vec(),
        outcome,
        robust,
        damping,
    })
}

// ---------------------------------------------------------------------------------------------
// simulate

/// `history` as the plan's choice.
pub fn history(h: Option<&str>) -> Result<Option<HistoryChoice>, Failure> {
    match h {
        None => Ok(None),
        Some("fast") => Ok(Some(HistoryChoice::Fast)),
        Some("direct") => Ok(Some(HistoryChoice::Direct)),
        Some(other) => Err(Failure::Option {
            option: "history",
            message: format!("history {other:?}: expected \"fast\" or \"direct\""),
        }),
    }
}

/// A run kept in memory: the trace, the tracking rows, the SPEC §7 summary.
#[derive(Debug)]
pub struct SimulateOutcome {
    /// The trace channels (CSV names as `rheodyn simulate -o x.csv` writes them).
    pub channels: Vec<Channel>,
    /// The kept rows, row after row.
    pub rows: Vec<f64>,
    /// The tracking channels (`tracking/order1/…`).
    pub tracking_channels: Vec<Channel>,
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
    o: SimulateOptions,
    hook: &mut dyn FnMut(&Progress) -> bool,
) -> Result<SimulateOutcome, Failure> {
    let plan = SimulatePlan::with_model(case, model, o)?;
    let integ = plan
        .integrator()
        .map_err(|e| Failure::Run(format!("{}: {e}", case.path().display())))?;
    let channels = integ.channels();
    let run_up = RunUp::new(model, &case.evaluation(), &integ);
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
        settings: plan.settings(),
        warnings: plan.warnings().to_vec(),
    })
}

/// Wall-clock pacing of a hook: `due()` is true at most every `period`.
#[derive(Debug)]
pub struct Pace {
    last: std::time::Instant,
    period: std::time::Duration,
}

impl Pace {
    /// A pace of `period`, the first due one period from now.
    pub fn new(period: std::time::Duration) -> Pace {
        Pace {
            last: std::time::Instant::now(),
            period,
        }
    }

    /// Whether a period has passed since the last time this returned true.
    pub fn due(&mut self) -> bool {
        if self.last.elapsed() >= self.period {
            self.last = std::time::Instant::now();
            true
        } else {
            false
        }
    }
}

// ---------------------------------------------------------------------------------------------
// validate

/// What `rheodyn validate` reports: per speed, and over all of them.
#[derive(Debug)]
pub struct ValidateOutcome {
    /// The speeds validated (Hz).
    pub speeds: Vec<f64>,
    /// One report per speed.
    pub reports: Vec<SpeedReport>,
    /// Largest error and whether every transient settled.
    pub summary: ValidateSummary,
    /// Warnings of a given step.
    pub warnings: Vec<String>,
}

/// Time domain against frequency domain at constant speeds (`rheodyn validate`);
/// `progress(i, t, t_end)` for speed `i`.
pub fn validate(
    case: &Case,
    model: &Model,
    o: ValidateOptions,
    progress: &mut dyn FnMut(usize, f64, f64),
) -> Result<ValidateOutcome, Failure> {
    let plan = ValidatePlan::with_model(case, model, o)?;
    let mut reports = Vec::new();
    let summary = plan
        .run(progress, &mut |r| reports.push(r.clone()))
        .map_err(|(f, e)| Failure::Run(format!("{} at {f} Hz: {e}", case.path().display())))?;
    Ok(ValidateOutcome {
        speeds: plan.speeds().to_vec(),
        reports,
        summary,
        warnings: plan.warnings().to_vec(),
    })
}
