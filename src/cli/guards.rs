//! Guards of `simulate` (and `validate --dt`) against settings that give silently wrong
//! numbers (issue 10, items 7 and 10): a duration that is not a whole number of steps, and a
//! step that aliases the forcing or under-resolves it or the highest mode
//! ([`rheodyn::time::step_check`]).

use std::path::Path;

use super::Failure;
use rheodyn::model::{Model, Rotor};
use rheodyn::output::AttrValue;
use rheodyn::settings::TimeStep;
use rheodyn::time::step_check::{check_step, StepCheck};

/// The run covers exactly `duration`: at least one step, and a whole number of them.
pub fn whole_steps(duration: f64, dt: f64) -> Result<(), Failure> {
    let n = duration / dt;
    if n < 1.0 - 1e-9 {
        return Err(Failure::bad_input(format!(
            "--duration {duration} s is shorter than one time step (--dt {dt} s): nothing would be simulated; give a duration of at least one step"
        )));
    }
    if (n - n.round()).abs() > 1e-6 {
        // 12 significant decimals: no binary round-off in the suggestion
        let short = |x: f64| {
            let s = 10f64.powi(11 - x.abs().log10().floor() as i32);
            (x * s).round() / s
        };
        let (lo, hi) = (short(n.floor() * dt), short(n.ceil() * dt));
        return Err(Failure::bad_input(format!(
            "--duration {duration} s is not a whole number of time steps of --dt {dt} s ({n:.4} steps): the run would not end at the duration; use --duration {lo} or {hi}, or a step that divides it"
        )));
    }
    Ok(())
}

/// Refuse a step at or above the Nyquist limit of the forcing (exit 2); print the warnings of
/// an under-resolved forcing or mode on stderr.
pub fn step(case: &Path, model: &Model, rotor: &Rotor, dt: TimeStep) -> Result<StepCheck, Failure> {
    let check = check_step(model, rotor, dt)
        .map_err(|e| Failure::bad_input(format!("{}: {e}", case.display())))?;
    for w in &check.warnings {
        errln!("warning: {w}");
    }
    Ok(check)
}

/// The step check as trace attributes: `step_warnings` ("none" or the sentences joined by
/// "; "), `steps_per_period_forcing`, `steps_per_period_highest_mode`.
pub fn step_attrs(check: &StepCheck) -> Vec<(String, AttrValue)> {
    vec![
        (
            "step_warnings".into(),
            AttrValue::Str(if check.warnings.is_empty() {
                "none".into()
            } else {
                check.warnings.join("; ")
            }),
        ),
        (
            "steps_per_period_forcing".into(),
            AttrValue::F64(check.forcing_steps_per_period),
        ),
        (
            "steps_per_period_highest_mode".into(),
            AttrValue::F64(check.mode_steps_per_period),
        ),
    ]
}
