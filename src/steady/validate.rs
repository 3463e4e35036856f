//! The cross-validation run at one speed: frequency-domain reference, step, settle time,
//! consecutive fit windows during one time-domain run, and the per-channel comparison.

use std::f64::consts::PI;

use nalgebra::DVector;
use num_complex::Complex64;

use super::run::{newmark_steps_per_step, steady_run, steady_runs, RunPlan};
use super::settle::{check_fits, settle_time};
use super::step::{
    frequency_response, predict_step, sensitivities, step_error_estimate, StepErrorModel,
    MAX_REFINEMENTS,
};
use super::{
    ChannelComparison, Channels, SpeedReport, StepReport, ValidateError, ValidateSettings,
    ValidateStart,
};
use crate::model::Model;
use crate::settings::{HistoryMethod, Scheme, TimeStep};

/// Validate a model at one constant speed: the same model in both engines.
///
/// ```
/// use rheodyn::steady::{ValidateSettings, validate_at};
/// use rheodyn::model::{Case, Model};
/// let model = Model::build(&Case::load(std::path::Path::new("cases/sdof.toml"))?)?;
/// let report = validate_at(&model, 3.0, &ValidateSettings::default())?;
/// assert!(report.max_error <= 1e-3, "{}", report.max_error);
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
    let tol = crate::settings::AgreementTolerance::new(settings.tolerance)
        .map_err(|e| ValidateError::Settings(e.to_string()))?
        .get();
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
    let ch = Channels::new(fmodel);
    let tch = Channels::new(tmodel);
    if tmodel.names != fmodel.names || tch.channels != ch.channels {
        return Err(ValidateError::Settings(
            "the two cases have different coordinates, observed points, supports or absorbers"
                .into(),
        ));
    }
    let orders = fmodel.orders.clone();
    if orders.is_empty() || tmodel.orders != orders {
        return Err(ValidateError::NoLoads);
    }
    let step_budget = tol / 2.0;
    let settle_budget = tol / 4.0;

    // reference: the frequency domain, and the error denominators from it
    let qf = frequency_response(fmodel, speed_hz, &orders)?;
    let yf = channel_response(fmodel, &ch, speed_hz, &orders, &qf);
    if yf.iter().all(|y| y.iter().all(|z| z.norm() == 0.0)) {
        return Err(ValidateError::NoResponse { speed_hz });
    }
    let den = ch.denominators(&yf);

    // step, settle time and windows: from the model that is simulated
    let qt = frequency_response(tmodel, speed_hz, &orders)?;
    let yt = channel_response(tmodel, &tch, speed_hz, &orders, &qt);
    let den_t = tch.denominators(&yt);
    let sens = sensitivities(tmodel, &tch, speed_hz, &orders, &qt, &den_t);
    let error_model = match settings.scheme {
        Scheme::Newmark => StepErrorModel::Newmark,
        Scheme::Extrapolated => StepErrorModel::extrapolated(tmodel),
    };
    // Newmark steps per step of the scheme (1, or Σ 2^i over the extrapolation's levels)
    let per_step = newmark_steps_per_step(tmodel, settings.scheme);
    let predicted = predict_step(speed_hz, &orders, &sens, step_budget, error_model);
    let period = 1.0 / speed_hz;
    let mut h = settings
        .dt
        .map_or(period / predicted.steps_per_period as f64, TimeStep::get);
    // the least work of the first two runs (at 2h and at h over two fit windows; a start from
    // rest's settle time comes on top), before the settle time's modes and any step (issue
    // 22, item 11): sharing their levels, the two take `per_step + 1/2` Newmark steps a step h
    if let Some(limit) = settings.max_steps {
        let duration_s = 2.0 * ((settings.window_s / period).ceil().max(20.0)) * period;
        let steps = (per_step as f64 + 0.5) * duration_s / h;
        if steps.is_nan() || steps > limit {
            return Err(ValidateError::TooMuchWork {
                speed_hz,
                steps,
                dt: h,
                duration_s,
                limit,
            });
        }
    }
    let den_min: Vec<f64> = (0..tch.len())
        .map(|j| den_t.iter().map(|d| d[j]).fold(f64::INFINITY, f64::min))
        .collect();
    let mut settle = settle_time(
        tmodel,
        &tch,
        speed_hz,
        &orders,
        &qt,
        &den_min,
        settle_budget,
    )?;
    // the steady start where the runs can have one (module docs, "Start")
    let start = match settings.start {
        ValidateStart::Steady
            if tmodel.bases().is_empty() && matches!(settings.history, HistoryMethod::Fast(_)) =>
        {
            ValidateStart::Steady
        }
        _ => ValidateStart::Rest,
    };
    let window_periods = ((settings.window_s / period).ceil() as usize).max(20);
    let window_s = window_periods as f64 * period;
    if let Some(t) = settings.settle_s {
        if !(t.is_finite() && t >= 0.0) {
            return Err(ValidateError::Settings(format!(
                "settle time {t} s: must be finite and >= 0"
            )));
        }
        settle.t_settle = t;
    } else if start == ValidateStart::Steady {
        settle.t_settle = 0.0;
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
    let decay_window = settle
        .slowest_decay
        .filter(|d| *d > 0.0)
        .map_or(1.0 - (-1.0f64).exp(), |d| -(-d * window_s).exp_m1());
    // the confirmation watches the channels within 60 dB of the largest of their kind
    let den_confirm: Vec<Vec<f64>> = den_t
        .iter()
        .zip(&yt)
        .map(|(dk, yk)| {
            dk.iter()
                .zip(yk.iter())
                .map(|(&d, y)| if y.norm() >= d { d } else { f64::INFINITY })
                .collect()
        })
        .collect();
    let plan_at = |dt: f64| RunPlan {
        speed_hz,
        orders: &orders,
        dt,
        t_start,
        window_s,
        max_t,
        decay_window,
        den: &den_confirm,
        budget: settle_budget,
        history: settings.history,
        steady_start: start == ValidateStart::Steady,
        scheme: settings.scheme,
    };

    // the step: the run at h and the run at 2h (sharing levels), halving h while the estimate
    // is too large
    let (mut coarse, mut fine, mut total_steps) = steady_runs(tmodel, &tch, &plan_at(h), progress)?;
    let mut refinements = 0;
    let divisor = f64::from((1 << error_model.order()) - 1);
    let (mut estimate, mut est_j, _) = step_error_estimate(
        &fine.fit.amplitudes,
        &coarse.fit.amplitudes,
        &den_t,
        divisor,
    );
    while settings.dt.is_none() && estimate > step_budget && refinements < MAX_REFINEMENTS {
        h *= 0.5;
        refinements += 1;
        coarse = fine;
        fine = steady_run(tmodel, &tch, &plan_at(h), progress)?;
        total_steps += fine.steps * per_step;
        (estimate, est_j, _) = step_error_estimate(
            &fine.fit.amplitudes,
            &coarse.fit.amplitudes,
            &den_t,
            divisor,
        );
    }

    let mut channels = Vec::with_capacity(ch.len() * orders.len());
    let mut max_error = 0.0f64;
    for (k, (&order, yk)) in orders.iter().zip(&yf).enumerate() {
        for j in 0..ch.len() {
            let zt = fine.fit.amplitudes[j][k];
            let err = (zt - yk[j]).norm() / den[k][j];
            max_error = max_error.max(err);
            channels.push(ChannelComparison {
                channel: ch.channels[j].clone(),
                kind: ch.kinds[j],
                order,
                time: zt,
                frequency: yk[j],
                denominator: den[k][j],
                error: err,
            });
        }
    }
    let fit_residual = (0..ch.len())
        .map(|j| fine.fit.rms_residual[j] / den_min[j])
        .fold(0.0, f64::max);
    Ok(SpeedReport {
        speed_hz,
        orders,
        dt: h,
        dt_chosen: settings.dt.is_none(),
        step: StepReport {
            dt: h,
            dt_chosen: settings.dt.is_none(),
            sensitivity: predicted.sensitivity,
            sensitivity_channel: tch.name(predicted.channel).to_owned(),
            predicted_steps_per_period: predicted.steps_per_period,
            refinements,
            estimated_error: estimate,
            estimated_channel: tch.name(est_j).to_owned(),
            budget: step_budget,
            total_steps,
            scheme: settings.scheme,
            newmark_steps_per_step: per_step,
        },
        settle,
        start,
        window_periods,
        window_s,
        duration_s: fine.t_end,
        residual_transient: fine.residual_transient.max(coarse.residual_transient),
        settled: fine.settled && coarse.settled,
        fit_residual,
        channels,
        max_error,
        steps: fine.steps,
    })
}

/// Channel amplitudes `y[k]` of coordinate amplitudes `q[k]` at every order.
fn channel_response(
    model: &Model,
    ch: &Channels,
    speed_hz: f64,
    orders: &[u32],
    q: &[DVector<Complex64>],
) -> Vec<DVector<Complex64>> {
    orders
        .iter()
        .zip(q)
        .map(|(&k, qk)| ch.complex_loaded(model, 2.0 * PI * k as f64 * speed_hz, k, qk))
        .collect()
}

/// The time (s) from which a start from rest at the constant `speed_hz` is settled, by the
/// very rule [`validate_models`] uses to start its fit ([`super`] "Settle time": the modal part
/// `max ln(3 r/ε_t)/σ` and the kernel-memory part, with `ε_t = tolerance/4`, rounded up to whole
/// rotor periods). `simulate`'s summary judges a constant-speed run from here
/// ([`crate::evaluation::segments`]).
///
/// ```
/// use rheodyn::steady::settle_time_at;
/// use rheodyn::model::{Case, Model};
/// let model = Model::build(&Case::load(std::path::Path::new("cases/sdof.toml"))?)?;
/// let s = settle_time_at(&model, 3.0, 1e-3)?;
/// assert!(s.t_settle > 0.0 && (s.t_settle * 3.0 - (s.t_settle * 3.0).round()).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn settle_time_at(
    model: &Model,
    speed_hz: f64,
    tolerance: f64,
) -> Result<super::SettleEstimate, ValidateError> {
    let tol = crate::settings::AgreementTolerance::new(tolerance)
        .map_err(|e| ValidateError::Settings(e.to_string()))?
        .get();
    if !(speed_hz.is_finite() && speed_hz > 0.0) {
        return Err(ValidateError::Settings(format!(
            "speed {speed_hz} Hz: must be finite and > 0"
        )));
    }
    let orders = model.orders.clone();
    if orders.is_empty() {
        return Err(ValidateError::NoLoads);
    }
    let ch = Channels::new(model);
    let q = frequency_response(model, speed_hz, &orders)?;
    let y = channel_response(model, &ch, speed_hz, &orders, &q);
    let den = ch.denominators(&y);
    let den_min: Vec<f64> = (0..ch.len())
        .map(|j| den.iter().map(|d| d[j]).fold(f64::INFINITY, f64::min))
        .collect();
    let mut s = settle_time(model, &ch, speed_hz, &orders, &q, &den_min, tol / 4.0)?;
    let period = 1.0 / speed_hz;
    if s.t_settle.is_finite() {
        s.t_settle = (s.t_settle / period).ceil() * period;
    }
    Ok(s)
}
