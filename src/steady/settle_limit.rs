//! When the transient outlives the simulated-time limit, a case cannot be validated at that
//! speed: said plainly before any step is taken (issue 10, item 12), instead of a run that
//! ends "NOT settled" and reads as a disagreement.
//!
//! The fit needs the settle time `t_settle` (module docs of [`super`]: the slowest excited
//! mode j takes `ln(3 r_j / ε_t) / σ_j`) plus two fit windows to confirm; if that is beyond
//! `max_duration`, the answer is "cannot be validated here, because mode j decays at σ_j",
//! with the duration that would do.

use super::SettleEstimate;

/// The refusal, with the figures that explain it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot be validated at {speed_hz} Hz within {max_s} s of simulated time: the slowest excited mode ({f_hz:.4} Hz) decays at only {decay:.4} 1/s, so its transient needs {settle_s:.0} s to fall below the tolerance, plus {windows_s:.2} s of fit windows to confirm it; give --max-duration {needed_s:.0} or more, or validate at another speed")]
pub struct CannotSettle {
    pub speed_hz: f64,
    pub f_hz: f64,
    pub decay: f64,
    pub settle_s: f64,
    pub windows_s: f64,
    pub max_s: f64,
    pub needed_s: f64,
}

/// `Err` when the settle time and two windows of `window_s` do not fit in `max_s`.
pub fn check(
    settle: &SettleEstimate,
    speed_hz: f64,
    window_s: f64,
    max_s: f64,
) -> Result<(), Box<CannotSettle>> {
    let needed = settle.t_settle + 2.0 * window_s;
    if needed <= max_s {
        return Ok(());
    }
    Err(Box::new(CannotSettle {
        speed_hz,
        f_hz: settle.slowest_hz.unwrap_or(f64::NAN),
        decay: settle.slowest_decay.unwrap_or(f64::NAN),
        settle_s: settle.t_settle,
        windows_s: 2.0 * window_s,
        max_s,
        needed_s: needed.ceil(),
    }))
}
