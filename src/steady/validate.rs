//! The cross-validation run at one speed: frequency-domain reference, step, settle time,
//! consecutive fit windows during one time-domain run, and the per-channel comparison.

use std::f64::consts::PI;

use super::fit::{FitResult, HarmonicFit};
use super::settle::{check_fits, settle_time};
use super::step::{choose_step, frequency_response, reference_amplitude};
use super::{ChannelComparison, Channels, SpeedReport, ValidateError, ValidateSettings};
use crate::model::{Model, Rotor};
use crate::settings::{TimeSettings, TimeStep};
use crate::time::Integrator;

/// Validate a model at one constant speed: the same model in both engines.
///
/// ```
/// use rheodyn::steady::{validate_at, ValidateSettings};
/// use rheodyn::{Case, Model};
/// let model = Model::build(&Case::load(std::path::Path::new("cases/sdof.toml"))?)?;
/// let report = validate_at(&model, 3.0, &ValidateSettings::default())?;
/// assert!(report.max_error <= 0.01, "{}", report.max_error);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn validate_at(
    model: &Model,
    speed_hz: f64,
    settings: &ValidateSettings,
) -> Result<SpeedReport, ValidateError> {
    validate_models(model, model, speed_hz, settings, &mut |_, _| {})
}

/// Validate with the time domain run on `tmodel` and the frequency domain on `fmodel`
/// (identical for a real validation; different for negative controls). `progress(t, t_end)`
/// is called about every 4096 steps with the simulated time and the current planned end.
pub fn validate_models(
    tmodel: &Model,
    fmodel: &Model,
    speed_hz: f64,
    settings: &ValidateSettings,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<SpeedReport, ValidateError> {
    let tol = settings.tolerance;
    if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
        return Err(ValidateError::Settings(format!(
            "tolerance {tol}: need 0 < tolerance < 1"
        )));
    }
    if !(speed_hz.is_finite() && speed_hz > 0.0) {
        return Err(ValidateError::Settings(format!(
            "speed {speed_hz} Hz: must be finite and > 0"
        )));
    }
    if !(settings.window_s.is_finite() && settings.window_s > 0.0) {
        return Err(ValidateError::Settings(format!(
            "window {} s: must be finite and > 0",
            settings.window_s
        )));
    }
    if tmodel.names != fmodel.names
        || tmodel
            .observers
            .iter()
            .map(|o| &o.name)
            .ne(fmodel.observers.iter().map(|o| &o.name))
    {
        return Err(ValidateError::Settings(
            "the two cases have different coordinates or observed points".into(),
        ));
    }
    let orders = fmodel.orders.clone();
    if orders.is_empty() || tmodel.orders != orders {
        return Err(ValidateError::NoLoads);
    }
    let length = fmodel.length_scale;
    let ch = Channels::new(fmodel);
    let budget = tol / 4.0;

    // reference: the frequency domain
    let qf = frequency_response(fmodel, speed_hz, &orders)?;
    let aref = reference_amplitude(&ch, &qf);
    if aref <= 0.0 || !aref.is_finite() {
        return Err(ValidateError::NoResponse { speed_hz });
    }

    // step, settle time and windows: from the model that is simulated
    let (h_rule, sens) = choose_step(tmodel, speed_hz, tol)?;
    let h = settings.dt.map_or(h_rule, TimeStep::get);
    let qt = frequency_response(tmodel, speed_hz, &orders)?;
    let aref_t = reference_amplitude(&ch, &qt).max(f64::MIN_POSITIVE);
    let mut settle = settle_time(tmodel, &ch, speed_hz, &orders, &qt, aref_t, budget)?;
    let period = 1.0 / speed_hz;
    let window_periods = ((settings.window_s / period).ceil() as usize).max(20);
    let window_s = window_periods as f64 * period;
    if let Some(t) = settings.settle_s {
        if !(t.is_finite() && t >= 0.0) {
            return Err(ValidateError::Settings(format!(
                "settle time {t} s: must be finite and >= 0"
            )));
        }
        settle.t_settle = t;
    } else {
        check_fits(&settle, speed_hz, window_s, settings.max_duration)?;
    }
    let settle_periods = if settle.t_settle.is_finite() {
        (settle.t_settle / period).ceil()
    } else {
        f64::INFINITY
    };
    let max_t = settings.max_duration.max(2.0 * window_s);
    let t_start = (settle_periods * period)
        .min(max_t - 2.0 * window_s)
        .max(0.0);
    settle.t_settle = t_start;
    let window_steps = ((window_s / h).round() as usize).max(1);
    let first_boundary = (t_start / h).round() as usize;
    let max_steps = (max_t / h).ceil() as usize;
    if max_steps as f64 > 2e9 {
        return Err(ValidateError::Settings(format!(
            "{max_t} s at dt {h} s is more than 2e9 steps"
        )));
    }

    let dt = TimeStep::new(h).map_err(|e| ValidateError::Settings(e.to_string()))?;
    let time = TimeSettings::new(dt, max_steps as f64 * h, settings.history, 1)
        .map_err(|e| ValidateError::Settings(e.to_string()))?;
    let mut integ = Integrator::new(tmodel, Rotor::Constant { speed_hz }, time)?;
    let omegas: Vec<f64> = orders
        .iter()
        .map(|&k| 2.0 * PI * k as f64 * speed_hz)
        .collect();
    let m = ch.len();
    let mut s = integ.initial_state();
    let mut y = vec![0.0; m];
    let mut fit: Option<HarmonicFit> = None;
    let mut previous: Option<FitResult> = None;
    // largest change of any weighted channel amplitude between two consecutive windows,
    // relative to the reference amplitude
    let window_change = |prev: &FitResult, cur: &FitResult| -> f64 {
        let mut change = 0.0f64;
        for j in 0..m {
            for k in 0..orders.len() {
                change = change.max(
                    (prev.amplitudes[j][k] - cur.amplitudes[j][k]).norm() * ch.weight[j] / aref,
                );
            }
        }
        change
    };
    let mut last: Option<(FitResult, f64)> = None;
    let mut residual_transient = f64::INFINITY;
    let mut settled = false;
    let decay_window = settle
        .slowest_decay
        .filter(|d| *d > 0.0)
        .map_or(1.0 - (-1.0f64).exp(), |d| -(-d * window_s).exp_m1());
    let mut planned_end = (first_boundary + 2 * window_steps) as f64 * h;
    while s.step < max_steps {
        if s.step == first_boundary
            || (s.step > first_boundary && (s.step - first_boundary).is_multiple_of(window_steps))
        {
            if let Some(f) = fit.take() {
                let r = f.solve();
                if let (Some(prev), Some(cur)) = (&previous, &r) {
                    residual_transient = window_change(prev, cur) / decay_window;
                }
                if let Some(cur) = r {
                    last = Some((cur.clone(), s.t));
                    previous = Some(cur);
                }
                if residual_transient <= budget {
                    settled = true;
                    break;
                }
                planned_end = (s.t + window_s).min(max_steps as f64 * h);
            }
            if s.step + window_steps <= max_steps {
                fit = Some(HarmonicFit::new(&omegas, m, s.t, window_s));
            }
        }
        if !integ.step(&mut s) {
            return Err(ValidateError::BlowUp { t: s.t });
        }
        if let Some(f) = &mut fit {
            for (j, yj) in y.iter_mut().enumerate() {
                *yj = ch.map.row(j).dot(&s.q.transpose());
            }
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
                    residual_transient = window_change(prev, &cur) / decay_window;
                    settled = residual_transient <= budget;
                }
                last = Some((cur, s.t));
            }
        }
    }
    progress(s.t, s.t);
    let (fitres, t_end) = last.ok_or_else(|| {
        ValidateError::Settings(format!(
            "no fit window fits in {max_t} s (window {window_s} s)"
        ))
    })?;

    let mut channels = Vec::with_capacity(m * orders.len());
    let mut max_error = 0.0f64;
    let mut fit_residual = 0.0f64;
    for (k, (&order, qk)) in orders.iter().zip(&qf).enumerate() {
        let yf = ch.complex(qk);
        for j in 0..m {
            let zt = fitres.amplitudes[j][k];
            let err = (zt - yf[j]).norm() * ch.weight[j] / aref;
            max_error = max_error.max(err);
            channels.push(ChannelComparison {
                channel: ch.channels[j].clone(),
                order,
                time: zt,
                frequency: yf[j],
                error: err,
            });
        }
    }
    for j in 0..m {
        fit_residual = fit_residual.max(fitres.rms_residual[j] * ch.weight[j] / aref);
    }
    Ok(SpeedReport {
        speed_hz,
        orders,
        dt: h,
        dt_chosen: settings.dt.is_none(),
        sensitivity: sens,
        settle,
        window_periods,
        window_s,
        duration_s: t_end,
        residual_transient,
        settled,
        fit_residual,
        reference_amplitude: aref,
        length_scale: length,
        channels,
        max_error,
        steps: s.step,
    })
}
