//! One time-domain run to the steady state at one step: from rest, fitted over consecutive
//! windows until the transient is confirmed to have died out (see the module docs of
//! [`super`], "Settle time"), every channel judged against its own error denominator.

use std::f64::consts::PI;

use super::channels::Channels;
use super::{FitResult, HarmonicFit, ValidateError};
use crate::model::{Model, Rotor};
use crate::settings::{HistoryMethod, TimeSettings, TimeStep};
use crate::time::Integrator;

/// What the run is asked to do.
pub(crate) struct RunPlan<'a> {
    /// Rotor speed (Hz).
    pub speed_hz: f64,
    /// Load orders fitted.
    pub orders: &'a [u32],
    /// Time step (s), `1/(f m)`.
    pub dt: f64,
    /// Start of the first window (s, whole periods) and window length (s, whole periods).
    pub t_start: f64,
    pub window_s: f64,
    /// Longest simulated time (s).
    pub max_t: f64,
    /// `1 − e^{−σ_min T_w}`: how much of a residual transient one window removes.
    pub decay_window: f64,
    /// Error denominators `den[order][channel]` of the confirmed channels (infinite for the
    /// channels more than 60 dB below the largest of their kind: their round-off does not
    /// decay and would hold the run up for ever; they are still compared).
    pub den: &'a [Vec<f64>],
    /// Residual-transient budget (relative to each channel's denominator).
    pub budget: f64,
    /// History evaluation of the time domain.
    pub history: HistoryMethod,
}

/// The result of a run.
pub(crate) struct SteadyRun {
    pub fit: FitResult,
    pub t_end: f64,
    pub steps: usize,
    pub residual_transient: f64,
    pub settled: bool,
}

/// Largest change of a channel between two consecutive windows, relative to its denominator.
fn window_change(prev: &FitResult, cur: &FitResult, den: &[Vec<f64>]) -> f64 {
    let mut change = 0.0f64;
    for (j, (p, c)) in prev.amplitudes.iter().zip(&cur.amplitudes).enumerate() {
        for (k, (a, b)) in p.iter().zip(c).enumerate() {
            change = change.max((a - b).norm() / den[k][j]);
        }
    }
    change
}

/// Run from rest at `plan.dt`, fitting consecutive windows until the residual transient is
/// within the budget or the duration limit is reached.
pub(crate) fn steady_run(
    model: &Model,
    ch: &Channels,
    plan: &RunPlan,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<SteadyRun, ValidateError> {
    let h = plan.dt;
    let window_steps = ((plan.window_s / h).round() as usize).max(1);
    let first_boundary = (plan.t_start / h).round() as usize;
    let max_steps = (plan.max_t / h).ceil() as usize;
    if max_steps as f64 > 2e9 {
        return Err(ValidateError::Settings(format!(
            "{} s at dt {h} s is more than 2e9 steps",
            plan.max_t
        )));
    }
    let dt = TimeStep::new(h).map_err(|e| ValidateError::Settings(e.to_string()))?;
    let time = TimeSettings::new(dt, max_steps as f64 * h, plan.history, 1)
        .map_err(|e| ValidateError::Settings(e.to_string()))?;
    let speed_hz = plan.speed_hz;
    let mut integ = Integrator::new(model, Rotor::Constant { speed_hz }, time)?;
    let omegas: Vec<f64> = plan
        .orders
        .iter()
        .map(|&k| 2.0 * PI * k as f64 * plan.speed_hz)
        .collect();
    let m = ch.len();
    let mut sampler = ch.sampler(model, &integ);
    let mut s = integ.initial_state();
    let mut y = vec![0.0; m];
    let mut fit: Option<HarmonicFit> = None;
    let mut previous: Option<FitResult> = None;
    let mut last: Option<(FitResult, f64)> = None;
    let mut residual_transient = f64::INFINITY;
    let mut settled = false;
    let mut planned_end = (first_boundary + 2 * window_steps) as f64 * h;
    while s.step < max_steps {
        if s.step == first_boundary
            || (s.step > first_boundary && (s.step - first_boundary).is_multiple_of(window_steps))
        {
            if let Some(f) = fit.take() {
                let r = f.solve();
                if let (Some(prev), Some(cur)) = (&previous, &r) {
                    residual_transient = window_change(prev, cur, plan.den) / plan.decay_window;
                }
                if let Some(cur) = r {
                    last = Some((cur.clone(), s.t));
                    previous = Some(cur);
                }
                if residual_transient <= plan.budget {
                    settled = true;
                    break;
                }
                planned_end = (s.t + plan.window_s).min(max_steps as f64 * h);
            }
            if s.step + window_steps <= max_steps {
                fit = Some(HarmonicFit::new(&omegas, m, s.t, plan.window_s));
            }
        }
        if !integ.step(&mut s) {
            return Err(ValidateError::BlowUp { t: s.t });
        }
        if let Some(f) = &mut fit {
            sampler.sample(&integ, &s, &mut y);
            f.add(s.t, &y);
        }
        if s.step.is_multiple_of(4096) {
            progress(s.t, planned_end);
        }
    }
    if !settled {
        // the last window may have ended exactly at the limit
        if let Some(f) = fit.take() {
            if let Some(cur) = f.solve() {
                if let Some(prev) = &previous {
                    residual_transient = window_change(prev, &cur, plan.den) / plan.decay_window;
                    settled = residual_transient <= plan.budget;
                }
                last = Some((cur, s.t));
            }
        }
    }
    progress(s.t, s.t);
    let (fit, t_end) = last.ok_or_else(|| {
        ValidateError::Settings(format!(
            "no fit window fits in {} s (window {} s)",
            plan.max_t, plan.window_s
        ))
    })?;
    Ok(SteadyRun {
        fit,
        t_end,
        steps: s.step,
        residual_transient,
        settled,
    })
}
