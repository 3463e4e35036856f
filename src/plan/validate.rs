//! The plan of `validate`: speeds and settings of a cross-validation (rules in [`super`]).

use std::borrow::Cow;

use super::{build, check_speed, PlanError, PlanModel, PlanOption, WorkEstimate};
use crate::model::{Case, Model, Rotor};
use crate::settings::{check_duration, AgreementTolerance, Scheme, TimeStep};
use crate::steady::{validate_models, SpeedReport, ValidateError, ValidateSettings, ValidateStart};
use crate::study::headline::{validate_speeds, ValidateSummary};
use crate::time::step_check::check_step;

/// The options of a validation.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidateOptions {
    /// Rotor speeds (Hz); `None`: the case's (module docs of [`super`]).
    pub at_hz: Option<Vec<f64>>,
    /// Largest accepted error of every channel, relative to its own amplitude (default 1e−3).
    pub tolerance: f64,
    /// Time step (s); `None`: chosen per speed from the tolerance.
    pub dt: Option<f64>,
    /// Longest simulated time per speed (s, default 300).
    pub max_duration_s: f64,
    /// Step scheme of the time domain (default [`Scheme::Extrapolated`]: order 4, the step
    /// rule's own; [`Scheme::Newmark`] is the order-2 reference).
    pub scheme: Scheme,
    /// Where the time-domain runs start (default [`ValidateStart::Steady`]: each on its own
    /// harmonic steady state, fitted from `t = 0`; [`crate::steady`] "Start").
    pub start: ValidateStart,
}

impl Default for ValidateOptions {
    fn default() -> Self {
        ValidateOptions {
            at_hz: None,
            tolerance: 1e-3,
            dt: None,
            max_duration_s: 300.0,
            scheme: Scheme::Extrapolated,
            start: ValidateStart::Steady,
        }
    }
}

/// A checked validation: its speeds, settings and the warnings of a given step.
#[derive(Debug, Clone)]
pub struct ValidatePlan<'a> {
    model: PlanModel<'a>,
    speeds: Vec<f64>,
    settings: ValidateSettings,
    warnings: Vec<String>,
}

/// The default speeds of a case: its constant `speed_hz`; for a run-up or a profile the
/// lowest, middle and highest speed of the programme above 0 Hz; without `[rotor]` the ends
/// and middle of `[evaluation] band_hz`; `None` with neither.
pub fn default_speeds(case: &Case) -> Option<Vec<f64>> {
    let (lo, hi) = match (&case.rotor, case.evaluation.band_hz) {
        (Some(Rotor::Constant { speed_hz }), _) => return Some(vec![*speed_hz]),
        (Some(r), _) => r.speed_range(),
        (None, Some(band)) => band,
        (None, None) => return None,
    };
    let mut v: Vec<f64> = [lo, 0.5 * (lo + hi), hi]
        .into_iter()
        .filter(|&f| f > 0.0)
        .collect();
    v.dedup();
    Some(v)
}

fn list(v: &[f64]) -> String {
    v.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}

fn plan_of(case: &Case, o: &ValidateOptions) -> Result<(Vec<f64>, ValidateSettings), PlanError> {
    let speeds = match &o.at_hz {
        Some(v) => {
            if v.is_empty() {
                return Err(PlanError::invalid(
                    PlanOption::At,
                    "",
                    "no speed given; expected speeds in Hz > 0, e.g. 45,50,55",
                ));
            }
            for &f in v {
                check_speed(PlanOption::At, f, &list(v)).map_err(|_| {
                    PlanError::invalid(
                        PlanOption::At,
                        list(v),
                        format!("`{f}` is not a speed; expected comma-separated speeds in Hz > 0, e.g. 45,50,55"),
                    )
                })?;
            }
            v.clone()
        }
        None => default_speeds(case).ok_or_else(|| PlanError::NoSpeeds {
            path: case.path.clone(),
        })?,
    };
    let tolerance = AgreementTolerance::new(o.tolerance)
        .map_err(|e| PlanError::invalid(PlanOption::Tolerance, o.tolerance, e.rule()))?;
    let dt =
        o.dt.map(|h| TimeStep::new(h).map_err(|e| PlanError::invalid(PlanOption::Dt, h, e.rule())))
            .transpose()?;
    let max_duration = check_duration(o.max_duration_s)
        .map_err(|e| PlanError::invalid(PlanOption::MaxDuration, o.max_duration_s, e.rule()))?;
    if let Some(b) = case.bases.iter().find(|b| !b.follows_rotor()) {
        return Err(PlanError::Base {
            message: format!(
                "{}: [[base]] \"{}\" is not a harmonic motion at a rotor order: validate compares steady harmonic responses at rotor orders, so it takes [[base]] kind = \"harmonic\" with `order` only (pulses, records and fixed `hz` motions run in simulate)",
                case.path.display(),
                b.name
            ),
        });
    }
    if case.forces.is_empty() && case.bases.is_empty() {
        return Err(PlanError::NoForce {
            path: case.path.clone(),
        });
    }
    Ok((
        speeds,
        ValidateSettings {
            tolerance: tolerance.get(),
            dt,
            max_duration,
            scheme: o.scheme,
            start: o.start,
            ..ValidateSettings::default()
        },
    ))
}

impl<'a> ValidatePlan<'a> {
    /// The plan of a validation of `case` (its model built here).
    pub fn new(case: &'a Case, options: ValidateOptions) -> Result<ValidatePlan<'a>, PlanError> {
        let (speeds, settings) = plan_of(case, &options)?;
        Self::finish(case, build(case)?, speeds, settings)
    }

    /// [`ValidatePlan::new`] with the case's model already built.
    pub fn with_model(
        case: &'a Case,
        model: &'a Model,
        options: ValidateOptions,
    ) -> Result<ValidatePlan<'a>, PlanError> {
        let (speeds, settings) = plan_of(case, &options)?;
        Self::finish(case, Cow::Borrowed(model), speeds, settings)
    }

    fn finish(
        case: &Case,
        model: PlanModel<'a>,
        speeds: Vec<f64>,
        settings: ValidateSettings,
    ) -> Result<ValidatePlan<'a>, PlanError> {
        let mut warnings = Vec::new();
        if let Some(h) = settings.dt {
            for &f in &speeds {
                let check =
                    check_step(&model, &Rotor::Constant { speed_hz: f }, h).map_err(|error| {
                        PlanError::Aliased {
                            path: case.path.clone(),
                            error,
                        }
                    })?;
                warnings.extend(check.warnings);
            }
        }
        let mut plan = ValidatePlan {
            model,
            speeds,
            settings,
            warnings,
        };
        let work = plan.work();
        if work.is_refused() {
            return Err(PlanError::TooMuchWork {
                path: case.path.clone(),
                estimate: Box::new(work),
                options: vec![
                    PlanOption::Tolerance,
                    PlanOption::Dt,
                    PlanOption::MaxDuration,
                    PlanOption::At,
                ],
            });
        }
        if work.is_long() {
            plan.warnings
                .push(format!("{work}; to reduce it: {}", work.reduce));
        }
        Ok(plan)
    }

    /// The cost model of the validation ([`super::cost`]): at every speed the hereditary modes
    /// of its settle time and the time steps of its first two runs (at `2·dt` and `dt`, over
    /// two fit windows: a lower bound, the settle time comes on top), the step chosen by the
    /// validation's own rule before any step; a speed whose plan fails is left out (its error
    /// is the run's).
    pub fn work(&self) -> WorkEstimate {
        let planning = ValidateSettings {
            max_steps: Some(0.0),
            ..self.settings
        };
        let (mut steps, mut finest) = (0.0, None::<(f64, f64)>);
        for &f in &self.speeds {
            if let Err(ValidateError::TooMuchWork { steps: n, dt, .. }) =
                validate_models(&self.model, &self.model, f, &planning, &mut |_, _| {})
            {
                steps += n;
                if finest.is_none_or(|(h, _)| dt < h) {
                    finest = Some((dt, f));
                }
            }
        }
        let n = self.model.dim();
        WorkEstimate {
            what: format!(
                "the validation at {} speed{} ({n} coordinates)",
                self.speeds.len(),
                if self.speeds.len() == 1 { "" } else { "s" }
            ),
            count: match finest {
                Some((h, f)) => format!(
                    "the modes of every speed and at least {steps:.2e} time steps, dt down to {h:.3e} s at {f} Hz"
                ),
                None => "no speed could be planned".into(),
            },
            // each speed's settle time follows the hereditary modes, then the steps
            seconds: super::cost::steps_seconds(steps, n)
                + self.speeds.len() as f64 * super::modes_work(n).seconds,
            reduce: "a larger tolerance (the chosen step grows as its square root), a given coarser step, a shorter longest duration or fewer speeds".into(),
        }
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// The speeds validated at (Hz).
    pub fn speeds(&self) -> &[f64] {
        &self.speeds
    }
    /// The settings of every speed.
    pub fn settings(&self) -> &ValidateSettings {
        &self.settings
    }
    /// The agreement tolerance.
    pub fn tolerance(&self) -> f64 {
        self.settings.tolerance
    }
    /// The warnings of a given step (under-resolved forcing or mode at a speed).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Validate at every speed in turn; `progress(i, t, t_end)` for speed `i`, `report` after
    /// each speed. An error names the speed it happened at.
    pub fn run(
        &self,
        progress: &mut dyn FnMut(usize, f64, f64),
        report: &mut dyn FnMut(&SpeedReport),
    ) -> Result<ValidateSummary, (f64, ValidateError)> {
        validate_speeds(&self.model, &self.speeds, &self.settings, progress, report)
    }
}
