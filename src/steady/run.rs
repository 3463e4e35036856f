//! One time-domain run to the steady state at one step: from rest, fitted over consecutive
//! windows until the transient is confirmed to have died out (see the module docs of
//! [`super`], "Settle time"), every channel judged against its own error denominator.

use std::f64::consts::PI;

use super::channels::{Channels, Sampler};
use super::{FitResult, HarmonicFit, ValidateError};
use crate::model::{Model, Rotor};
use crate::settings::{HistoryMethod, Scheme, TimeSettings, TimeStep};
use crate::time::extrapolation::Extrapolation;
use crate::time::{Integrator, State};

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
    /// Step scheme: Newmark, or the extrapolated one (every level fitted over the same
    /// windows, the fits combined with the extrapolation's weights: the fit is linear in the
    /// samples, so this is the fit of the extrapolated signal).
    pub scheme: Scheme,
}

/// One level of the run: Newmark at `h/2^i`, its own samples and fit.
struct Level<'m> {
    integ: Integrator<'m>,
    state: State,
    sampler: Sampler,
    fit: Option<HarmonicFit>,
    /// Steps of this level per coarse step, `2^i`.
    substeps: usize,
    weight: f64,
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

/// The fits of every level over the window just ended, combined with the levels' weights
/// (amplitudes, constants and drifts; the residual is the finest level's).
fn combined_fit(levels: &mut [Level]) -> Option<FitResult> {
    let mut out: Option<FitResult> = None;
    for l in levels.iter_mut() {
        let r = l.fit.take()?.solve()?;
        match &mut out {
            None => {
                let mut r = r;
                scale(&mut r, l.weight);
                out = Some(r);
            }
            Some(acc) => {
                for (a, b) in acc.amplitudes.iter_mut().zip(&r.amplitudes) {
                    for (x, y) in a.iter_mut().zip(b) {
                        *x += l.weight * y;
                    }
                }
                for (a, b) in acc.constant.iter_mut().zip(&r.constant) {
                    *a += l.weight * b;
                }
                for (a, b) in acc.drift.iter_mut().zip(&r.drift) {
                    *a += l.weight * b;
                }
                acc.rms_residual = r.rms_residual;
            }
        }
    }
    out
}

/// A fit's amplitudes, constants and drifts times `w`.
fn scale(r: &mut FitResult, w: f64) {
    r.amplitudes.iter_mut().flatten().for_each(|z| *z *= w);
    r.constant.iter_mut().for_each(|x| *x *= w);
    r.drift.iter_mut().for_each(|x| *x *= w);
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
    let weights = match plan.scheme {
        Scheme::Newmark => vec![1.0],
        Scheme::Extrapolated => Extrapolation::for_model(model).weights().to_vec(),
    };
    let mut levels = Vec::with_capacity(weights.len());
    for (i, &weight) in weights.iter().enumerate() {
        let substeps = 1usize << i;
        let dt = TimeStep::new(h / substeps as f64)
            .map_err(|e| ValidateError::Settings(e.to_string()))?;
        let integ = Integrator::new(model, Rotor::Constant { speed_hz }, time.with_dt(dt))?;
        let sampler = ch.sampler(model, &integ);
        let mut integ = integ;
        let state = integ.initial_state();
        levels.push(Level {
            integ,
            state,
            sampler,
            fit: None,
            substeps,
            weight,
        });
    }
    let omegas: Vec<f64> = plan
        .orders
        .iter()
        .map(|&k| 2.0 * PI * k as f64 * plan.speed_hz)
        .collect();
    let m = ch.len();
    let mut y = vec![0.0; m];
    let mut fitting = false;
    let mut previous: Option<FitResult> = None;
    let mut last: Option<(FitResult, f64)> = None;
    let mut residual_transient = f64::INFINITY;
    let mut settled = false;
    let mut planned_end = (first_boundary + 2 * window_steps) as f64 * h;
    let mut step = 0usize;
    let mut t = 0.0;
    while step < max_steps {
        if step == first_boundary
            || (step > first_boundary && (step - first_boundary).is_multiple_of(window_steps))
        {
            if fitting {
                fitting = false;
                let r = combined_fit(&mut levels);
                if let (Some(prev), Some(cur)) = (&previous, &r) {
                    residual_transient = window_change(prev, cur, plan.den) / plan.decay_window;
                }
                if let Some(cur) = r {
                    last = Some((cur.clone(), t));
                    previous = Some(cur);
                }
                if residual_transient <= plan.budget {
                    settled = true;
                    break;
                }
                planned_end = (t + plan.window_s).min(max_steps as f64 * h);
            }
            if step + window_steps <= max_steps {
                fitting = true;
                for l in &mut levels {
                    l.fit = Some(HarmonicFit::new(&omegas, m, t, plan.window_s));
                }
            }
        }
        for l in &mut levels {
            for _ in 0..l.substeps {
                if !l.integ.step(&mut l.state) {
                    return Err(ValidateError::BlowUp { t: l.state.t });
                }
                if let Some(f) = &mut l.fit {
                    l.sampler.sample(&l.integ, &l.state, &mut y);
                    f.add(l.state.t, &y);
                }
            }
        }
        step += 1;
        t = levels[0].state.t;
        if step.is_multiple_of(4096) {
            progress(t, planned_end);
        }
    }
    if !settled && fitting {
        // the last window may have ended exactly at the limit
        if let Some(cur) = combined_fit(&mut levels) {
            if let Some(prev) = &previous {
                residual_transient = window_change(prev, &cur, plan.den) / plan.decay_window;
                settled = residual_transient <= plan.budget;
            }
            last = Some((cur, t));
        }
    }
    progress(t, t);
    let (fit, t_end) = last.ok_or_else(|| {
        ValidateError::Settings(format!(
            "no fit window fits in {} s (window {} s)",
            plan.max_t, plan.window_s
        ))
    })?;
    Ok(SteadyRun {
        fit,
        t_end,
        steps: step,
        residual_transient,
        settled,
    })
}
