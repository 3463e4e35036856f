//! Every command is a plan: its options ([`SimulateOptions`], [`ValidateOptions`],
//! [`ResponseOptions`], [`TuneOptions`], [`ModesOptions`]: plain data in the engineer's words,
//! `None` = the case's value) are checked against the case once, when the plan is made
//! (`XxxPlan::new`), and the plan then runs with the library's own functions. The command line
//! only maps its flags to these options and a [`PlanError`] to a message naming the flag
//! ([`PlanError::describe`]); a library or Python user gets the same guards.
//!
//! # The rules, command by command
//!
//! Each rule has one validator (named in brackets), which the case file's checks use too.
//!
//! * `simulate` ([`SimulatePlan`]):
//!   - `dt`: finite and > 0 s ([`TimeStep::new`](crate::settings::TimeStep::new));
//!   - `duration_s`: finite and > 0 s ([`check_duration`](crate::settings::check_duration)),
//!     at least one step and a whole number of steps of `dt` (to 1e−6 of a step);
//!   - `every`: 1 to 1e9 ([`check_every`](crate::settings::check_every));
//!   - `tolerance`: `1e−15 < tol < 0.1` ([`Tolerance::new`](crate::settings::Tolerance::new));
//!   - at most 1e10 steps; `history = direct` at most 2e6 steps (O(N²) work);
//!   - `speed_hz`: finite and > 0 Hz; without it the case needs a `[rotor]` programme;
//!   - the step below the Nyquist limit of the forcing of every load order over the speed
//!     programme ([`check_step`](crate::time::step_check::check_step)); fewer than 20 steps
//!     per period of the forcing or of the highest mode is a warning ([`SimulatePlan::warnings`]).
//! * `validate` ([`ValidatePlan`]):
//!   - `at_hz`: speeds finite and > 0 Hz, at least one; default the case's constant speed,
//!     the lowest, middle and highest speed of its programme above 0 Hz, or without `[rotor]`
//!     the ends and middle of `[evaluation] band_hz`; with neither, `at_hz` is required;
//!   - `tolerance`: `0 < tol < 1` ([`AgreementTolerance::new`](crate::settings::AgreementTolerance::new));
//!   - `dt` (if given): as for `simulate`, and below the Nyquist limit at every speed;
//!   - `max_duration_s`: finite and > 0 s ([`check_duration`](crate::settings::check_duration));
//!   - the case needs a `[[force]]`.
//! * `response` ([`ResponsePlan`]):
//!   - `from_hz`, `to_hz`, `points`: `0 < from <= to` (finite), 1 to 1e7 points
//!     ([`ResponseGrid::new`](crate::model::ResponseGrid::new));
//!   - `order`: the case has loads of that order.
//! * `tune` ([`TunePlan`]):
//!   - `band_hz`, `search_hz`: `0 < LO < HI` (finite); default search: the reference tuning
//!     scaled by `[0.9·LO, 1.1·HI] / band centre`;
//!   - the case needs an `[[observe]]` point and an `[[absorber]]`;
//!   - `order`: the case has loads of that order;
//!   - `quantity`: `displacement`, `velocity` or `acceleration`;
//!   - `channels`: `point.axis`, `point` (its vertical axis) or `*.axis`, comma-separated,
//!     naming observed points; default the vertical axis of every observed point;
//!   - `mistune`: `0 < M < 0.5`.
//! * `modes` ([`ModesPlan`]): no option; the case assembles.
//!
//! The work of the long commands is estimated before they start ([`cost`]: the hereditary
//! modes' `n² + n³`, a validation's planned time steps): a validation estimated above
//! [`REFUSE_SECONDS`] is refused ([`PlanError::TooMuchWork`]), one above [`WARN_SECONDS`]
//! is warned about.
//!
//! Warnings are data ([`SimulatePlan::warnings`], [`ValidatePlan::warnings`]); nothing here
//! prints.

pub mod cost;
pub(crate) mod modes;
pub(crate) mod response;
pub(crate) mod simulate;
pub(crate) mod tune;
pub(crate) mod validate;

pub use cost::{duration, modes_work, WorkEstimate, REFUSE_SECONDS, WARN_SECONDS};
pub use modes::{ModesOptions, ModesPlan};
pub use response::{BaseMotionPlan, FrfPlan, ResponseOptions, ResponsePlan};
pub use simulate::{
    programme, whole_steps, HistoryChoice, SimulateOptions, SimulatePlan, SimulateRunError,
    MAX_DIRECT_STEPS, MAX_STEPS,
};
pub use tune::{
    default_search, parse_channels, Band, Detuned, Judged, TuneFindings, TuneOptions, TuneOutcome,
    TunePlan, RANGE_RULE, SENSITIVITY_DETUNINGS, WORSE_DB,
};
pub use validate::{default_speeds, ValidateOptions, ValidatePlan};

use std::path::PathBuf;

use crate::model::{Case, CaseError, GridError};
use crate::time::step_check::StepError;

/// An option of a command, in the library's words (the field of its options struct).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlanOption {
    /// The time step (s).
    Dt,
    /// The simulated duration (s).
    Duration,
    /// The history evaluation (fast or direct).
    History,
    /// The fast-history tolerance (`simulate`) or the agreement tolerance (`validate`).
    Tolerance,
    /// The output decimation.
    Every,
    /// A constant rotor speed (Hz).
    Speed,
    /// The speeds of a validation (Hz).
    At,
    /// The longest simulated time per speed of a validation (s).
    MaxDuration,
    /// The lowest frequency of a response grid (Hz).
    From,
    /// The highest frequency of a response grid (Hz).
    To,
    /// The number of frequencies of a response grid.
    Points,
    /// The load order.
    Order,
    /// The rotor speed band of a tuning (Hz).
    Band,
    /// The searched range of the reference tuning (Hz).
    Search,
    /// The quantity a tuning judges.
    Quantity,
    /// The observed channels a tuning judges.
    Channel,
    /// The relative common detuning of a robust tuning.
    Mistune,
    /// The simulated time between two checkpoints of a run (s).
    CheckpointEvery,
    /// The input point and direction of a unit force (an FRF: `POINT:AXIS`).
    Input,
    /// The foundation coordinate of a unit harmonic foundation motion.
    Base,
}

impl PlanOption {
    /// The option's name in the library: its field in the options struct.
    pub fn name(self) -> &'static str {
        match self {
            PlanOption::Dt => "dt",
            PlanOption::Duration => "duration_s",
            PlanOption::History => "history",
            PlanOption::Tolerance => "tolerance",
            PlanOption::Every => "every",
            PlanOption::Speed => "speed_hz",
            PlanOption::At => "at_hz",
            PlanOption::MaxDuration => "max_duration_s",
            PlanOption::From => "from_hz",
            PlanOption::To => "to_hz",
            PlanOption::Points => "points",
            PlanOption::Order => "order",
            PlanOption::Band => "band_hz",
            PlanOption::Search => "search_hz",
            PlanOption::Quantity => "quantity",
            PlanOption::Channel => "channels",
            PlanOption::Mistune => "mistune",
            PlanOption::CheckpointEvery => "checkpoint_every_s",
            PlanOption::Input => "input",
            PlanOption::Base => "base",
        }
    }
}

/// A command's options or case that the command refuses (before any work).
///
/// Its text ([`PlanError::describe`]) names the options through a naming function: the
/// library's own words in `Display` ([`PlanOption::name`]), the flags at the command line.
#[derive(Debug, thiserror::Error)]
#[error("{}", self.describe(|o| o.name().to_string()))]
pub enum PlanError {
    /// An option breaks its rule: `option value: rule`.
    Invalid {
        /// The option.
        option: PlanOption,
        /// Its value as given.
        value: String,
        /// The rule it breaks.
        rule: String,
    },
    /// The response grid breaks its rules ([`crate::model::ResponseGrid::new`]).
    Grid {
        /// The lowest frequency asked for (Hz).
        from_hz: f64,
        /// The highest frequency asked for (Hz).
        to_hz: f64,
        /// The number of points asked for.
        points: i64,
        /// The rule it breaks.
        error: GridError,
    },
    /// The duration is shorter than one step: nothing would be simulated.
    ShorterThanStep {
        /// The duration (s).
        duration_s: f64,
        /// The step (s).
        dt: f64,
    },
    /// The duration is not a whole number of steps: the run would not end at it.
    NotWholeSteps {
        /// The duration (s).
        duration_s: f64,
        /// The step (s).
        dt: f64,
    },
    /// More than 1e10 steps.
    TooManySteps {
        /// `duration / dt`.
        steps: f64,
    },
    /// The direct history over more than 2e6 steps.
    DirectTooLong {
        /// `duration / dt`.
        steps: f64,
    },
    /// The step aliases the forcing ([`crate::time::step_check::check_step`]).
    Aliased {
        /// The case file.
        path: PathBuf,
        /// Why.
        error: StepError,
    },
    /// A run needs a speed programme: the case has no `[rotor]` and no constant speed is given.
    NoRotor {
        /// The case file.
        path: PathBuf,
    },
    /// A validation needs speeds: none given and the case has neither `[rotor]` nor
    /// `[evaluation] band_hz`.
    NoSpeeds {
        /// The case file.
        path: PathBuf,
    },
    /// A `[[base]]` motion cannot run as planned (a record too short or too coarse, a
    /// motion at a rotor order under a changing speed, a motion `validate` cannot compare);
    /// the message names the file, the line where there is one and what would do.
    Base {
        /// The whole message.
        message: String,
    },
    /// A validation needs loads: the case has no `[[force]]`.
    NoForce {
        /// The case file.
        path: PathBuf,
    },
    /// A tuning needs observed points: the case has no `[[observe]]`.
    NoObserver {
        /// The case file.
        path: PathBuf,
    },
    /// A tuning needs absorbers: the case has no `[[absorber]]`.
    NoAbsorber {
        /// The case file.
        path: PathBuf,
    },
    /// The case has no loads of the order asked for.
    OrderAbsent {
        /// The order asked for.
        order: u32,
        /// The orders of the case's loads.
        present: Vec<u32>,
    },
    /// The estimated work is above [`REFUSE_SECONDS`] ([`cost`]): refused before any work.
    TooMuchWork {
        /// The case file.
        path: PathBuf,
        /// The estimate, with how to reduce it.
        estimate: Box<WorkEstimate>,
        /// The options that reduce it (named in the message after `estimate.reduce`).
        options: Vec<PlanOption>,
    },
    /// The case does not assemble, or a setting built from the options does not hold
    /// (located at the case file).
    Case(#[from] CaseError),
    /// A setting built from valid options is refused by the integrator or the settings.
    Settings {
        /// The case file.
        path: PathBuf,
        /// Why.
        message: String,
    },
}

/// 12 significant decimals: no binary round-off in a suggested duration.
fn short(x: f64) -> f64 {
    let s = 10f64.powi(11 - x.abs().log10().floor() as i32);
    (x * s).round() / s
}

impl PlanError {
    /// The option the error is about (the first of a grid's), `None` for a case-level refusal.
    pub fn option(&self) -> Option<PlanOption> {
        match self {
            PlanError::Invalid { option, .. } => Some(*option),
            PlanError::Grid { error, .. } => Some(match error {
                GridError::Points(_) => PlanOption::Points,
                GridError::To(_) => PlanOption::To,
                _ => PlanOption::From,
            }),
            PlanError::ShorterThanStep { .. }
            | PlanError::NotWholeSteps { .. }
            | PlanError::TooManySteps { .. } => Some(PlanOption::Duration),
            PlanError::DirectTooLong { .. } => Some(PlanOption::History),
            PlanError::Aliased { .. } => Some(PlanOption::Dt),
            PlanError::OrderAbsent { .. } => Some(PlanOption::Order),
            _ => None,
        }
    }

    /// The message, naming each option by `name` (the command line passes its flags).
    pub fn describe(&self, name: impl Fn(PlanOption) -> String) -> String {
        use PlanOption as O;
        match self {
            PlanError::Invalid {
                option,
                value,
                rule,
            } => format!("{} {value}: {rule}", name(*option)),
            PlanError::Grid {
                from_hz,
                to_hz,
                points,
                error,
            } => match error {
                GridError::Points(_) => format!(
                    "{} {points}: need 1 to {} points",
                    name(O::Points),
                    crate::model::ResponseGrid::MAX_POINTS
                ),
                _ => format!(
                    "{} {from_hz} {} {to_hz}: {}",
                    name(O::From),
                    name(O::To),
                    GridError::Reversed {
                        from_hz: *from_hz,
                        to_hz: *to_hz
                    }
                    .rule()
                ),
            },
            PlanError::ShorterThanStep { duration_s, dt } => format!(
                "{} {duration_s} s is shorter than one time step ({} {dt} s): nothing would be simulated; give a duration of at least one step",
                name(O::Duration),
                name(O::Dt)
            ),
            PlanError::NotWholeSteps { duration_s, dt } => {
                let n = duration_s / dt;
                let (lo, hi) = (short(n.floor() * dt), short(n.ceil() * dt));
                format!(
                    "{d} {duration_s} s is not a whole number of time steps of {} {dt} s ({n:.4} steps): the run would not end at the duration; use {d} {lo} or {hi}, or a step that divides it",
                    name(O::Dt),
                    d = name(O::Duration),
                )
            }
            PlanError::TooManySteps { steps } => format!(
                "{} / {} = {steps:e} steps: at most 1e10",
                name(O::Duration),
                name(O::Dt)
            ),
            PlanError::DirectTooLong { steps } => format!(
                "{h} direct with {steps:e} steps: the direct history costs O(N²) work and O(N) memory; use {h} fast (the default) for runs over 2e6 steps",
                h = name(O::History)
            ),
            PlanError::Aliased { path, error } => format!("{}: {error}", path.display()),
            PlanError::NoRotor { path } => format!(
                "{}: the case has no [rotor] speed programme: add a [rotor] table (speed_hz, run_up or profile) or run at a constant speed with {} HZ",
                path.display(),
                name(O::Speed)
            ),
            PlanError::NoSpeeds { path } => format!(
                "{}: the case has no [rotor] and no [evaluation] band_hz to take speeds from: give the speeds with {a}, e.g. {a} 45,50,55",
                path.display(),
                a = name(O::At)
            ),
            PlanError::NoForce { path } => format!(
                "{}: the case has no [[force]] and no harmonic [[base]] motion at a rotor order: nothing to validate",
                path.display()
            ),
            PlanError::Base { message } => message.clone(),
            PlanError::NoObserver { path } => format!(
                "{}: the case has no [[observe]] point: the levels to minimise are those of the observed points",
                path.display()
            ),
            PlanError::NoAbsorber { path } => {
                format!("{}: the case has no [[absorber]] to tune", path.display())
            }
            PlanError::OrderAbsent { order, present } if present.is_empty() => format!(
                "{} {order}: the case has no loads at a rotor order (no [[force]] and no harmonic [[base]] with `order`); its pulses, records and fixed-`hz` motions are time-domain loads: simulate them, or ask the frequency domain per unit input (the FRFs of a unit force at an observed point, or the transmissibility of a unit foundation motion)",
                name(O::Order)
            ),
            PlanError::OrderAbsent { order, present } => format!(
                "{} {order}: the case has no loads of that order; orders present: {present:?}",
                name(O::Order)
            ),
            PlanError::TooMuchWork {
                path,
                estimate,
                options,
            } => {
                let flags: Vec<String> = options.iter().map(|o| name(*o)).collect();
                format!(
                    "{}: {}{}",
                    path.display(),
                    estimate.refusal(),
                    if flags.is_empty() {
                        String::new()
                    } else {
                        format!(" ({})", flags.join(", "))
                    }
                )
            }
            PlanError::Case(e) => e.to_string(),
            PlanError::Settings { path, message } => format!("{}: {message}", path.display()),
        }
    }

    /// `option value: rule`.
    pub(crate) fn invalid(option: PlanOption, value: impl ToString, rule: impl ToString) -> Self {
        PlanError::Invalid {
            option,
            value: value.to_string(),
            rule: rule.to_string(),
        }
    }
}

/// The case has loads of `order`.
pub(crate) fn check_order(case: &Case, order: u32) -> Result<(), PlanError> {
    let present = case.orders();
    if present.contains(&order) {
        Ok(())
    } else {
        Err(PlanError::OrderAbsent { order, present })
    }
}

/// A rotor speed (Hz), finite and > 0.
pub(crate) fn check_speed(option: PlanOption, f: f64, value: &str) -> Result<f64, PlanError> {
    if f.is_finite() && f > 0.0 {
        Ok(f)
    } else {
        Err(PlanError::invalid(
            option,
            value,
            "must be finite and > 0 Hz",
        ))
    }
}

/// The model of a plan: built from the case, or one the caller already holds.
pub(crate) type PlanModel<'a> = std::borrow::Cow<'a, crate::model::Model>;

/// Build the model of `case`.
pub(crate) fn build(case: &Case) -> Result<PlanModel<'static>, PlanError> {
    Ok(std::borrow::Cow::Owned(crate::model::Model::build(case)?))
}
