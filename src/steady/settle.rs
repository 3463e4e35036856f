//! The settle-time estimate (module docs of [`super`], "Settle time"): when the free modes
//! excited by a start from rest and the missing kernel pre-history have died out, in every
//! channel relative to its own error denominator.
//!
//! When the transient outlives the simulated-time limit, a case cannot be validated at that
//! speed: said plainly before any step is taken (issue 10, item 12), instead of a run that
//! ends "NOT settled" and reads as a disagreement. The fit needs the settle time `t_settle`
//! (the slowest excited mode j takes `ln(3 r_j / ε_t) / σ_j`) plus two fit windows to confirm;
//! if that is beyond `max_duration`, the answer ([`CannotSettle`]) is "cannot be validated
//! here, because mode j decays at σ_j", with the duration that would do.

use std::f64::consts::PI;

use nalgebra::DVector;
use num_complex::Complex64;

use super::{Channels, SettleEstimate, ValidateError};
use crate::frequency::{complex_modes, ModeSettings};
use crate::model::Model;

/// Settle-time estimate from the modes (module docs). `q` are the steady amplitudes per order,
/// `den_min` each channel's smallest error denominator over the orders.
pub(super) fn settle_time(
    model: &Model,
    ch: &Channels,
    speed_hz: f64,
    orders: &[u32],
    q: &[DVector<Complex64>],
    den_min: &[f64],
    budget: f64,
) -> Result<SettleEstimate, ValidateError> {
    let n = model.dim();
    // steady state at t = 0: q = Σ Re Q_k, q̇ = Σ ω_k Im Q_k
    let mut q0 = DVector::<f64>::zeros(n);
    let mut v0 = DVector::<f64>::zeros(n);
    for (k, qk) in orders.iter().zip(q) {
        let w = 2.0 * PI * *k as f64 * speed_hz;
        for i in 0..n {
            q0[i] += qk[i].re;
            v0[i] += w * qk[i].im;
        }
    }
    let (elastic_hz, shapes) = model.elastic_modes();
    let modes = complex_modes(model, &ModeSettings::default()).ok();
    let mq0 = &model.mass * &q0;
    let mv0 = &model.mass * &v0;
    let mut t_settle = 0.0f64;
    let mut slowest: Option<(f64, f64)> = None;
    for j in 0..n {
        let phi = shapes.column(j);
        let wj = 2.0 * PI * elastic_hz[j];
        let eta = phi.dot(&mq0);
        let deta = phi.dot(&mv0);
        let c = if wj > 0.0 {
            (eta * eta + (deta / wj).powi(2)).sqrt()
        } else {
            eta.abs() + deta.abs()
        };
        let phi_c = DVector::from_iterator(n, phi.iter().map(|&x| Complex64::new(x, 0.0)));
        let y = ch.complex(model, wj, &phi_c);
        let peak = (0..ch.len())
            .map(|i| y[i].norm() / den_min[i])
            .fold(0.0, f64::max);
        let r = 3.0 * c * peak;
        if r <= budget {
            continue;
        }
        let (decay, f) = match &modes {
            Some(m) => (m[j].decay(), m[j].f_hz()),
            // without complex modes: a conservative guess, confirmed by the windows
            None => (0.1, elastic_hz[j]),
        };
        if decay <= 1e-12 * (2.0 * PI * f).max(1.0) {
            return Err(ValidateError::Undamped { f_hz: f, decay });
        }
        let t = (r / budget).ln() / decay;
        t_settle = t_settle.max(t);
        if slowest.is_none_or(|(d, _)| decay < d) {
            slowest = Some((decay, f));
        }
    }
    // kernel memory: the missing pre-history `∫_t^∞ R(s) q_ss(t−s) ds ≈ Q R(t)/(−iω)` is a
    // slow forcing of relative size R(t)/ω (absorbed by c + d·τ; required small anyway)
    let w_min = 2.0 * PI * speed_hz * orders.first().copied().unwrap_or(1) as f64;
    let mut memory_s = 0.0f64;
    for h in &model.hereditary {
        let small = |t: f64| h.kernel.value(t) / w_min <= budget;
        if small(1e-3) {
            continue;
        }
        let (mut lo, mut hi) = (1e-3, 1.0);
        while !small(hi) && hi < 1e6 {
            lo = hi;
            hi *= 2.0;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if small(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        memory_s = memory_s.max(hi);
    }
    Ok(SettleEstimate {
        t_settle: t_settle.max(memory_s),
        slowest_decay: slowest.map(|s| s.0),
        slowest_hz: slowest.map(|s| s.1),
        modal_s: t_settle,
        memory_s,
    })
}

/// The refusal to validate at a speed whose transient outlives the limit, with the figures that
/// explain it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot be validated at {speed_hz} Hz within {max_s} s of simulated time: the slowest excited mode ({f_hz:.4} Hz) decays at only {decay:.4} 1/s, so its transient needs {settle_s:.0} s to fall below the tolerance, plus {windows_s:.2} s of fit windows to confirm it; give --max-duration {needed_s:.0} or more, or validate at another speed")]
pub struct CannotSettle {
    /// Rotor speed (Hz).
    pub speed_hz: f64,
    /// Frequency of the slowest excited mode (Hz).
    pub f_hz: f64,
    /// Its decay rate σ (1/s).
    pub decay: f64,
    /// Settle time the transient needs (s).
    pub settle_s: f64,
    /// Two fit windows (s).
    pub windows_s: f64,
    /// The simulated-time limit (s).
    pub max_s: f64,
    /// The limit that would do (s), rounded up.
    pub needed_s: f64,
}

/// `Err` when the settle time and two windows of `window_s` do not fit in `max_s` (s).
pub(super) fn check_fits(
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
