//! The step rule (module docs of [`super`], "Step"): the largest `h = 1/(f m)` whose
//! first-order amplitude error `S (ωh)²/12` stays within a quarter of the tolerance.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::{Channels, ValidateError};
use crate::frequency::dynamic::{dynamic_stiffness, memory_stiffness};
use crate::frequency::FrequencyWorkspace;
use crate::model::Model;

/// Frequency-domain complex amplitudes `Q_k` (coordinates) at every order.
pub(super) fn frequency_response(
    model: &Model,
    speed_hz: f64,
    orders: &[u32],
) -> Result<Vec<DVector<Complex64>>, ValidateError> {
    let mut ws = FrequencyWorkspace::new(model);
    orders
        .iter()
        .map(|&k| {
            let f = k as f64 * speed_hz;
            ws.solve(model, f, k)
                .filter(|q| q.iter().all(|z| z.re.is_finite() && z.im.is_finite()))
                .ok_or(ValidateError::Singular { f_hz: f })
        })
        .collect()
}

/// Largest weighted channel amplitude over all orders.
pub(super) fn reference_amplitude(ch: &Channels, q: &[DVector<Complex64>]) -> f64 {
    q.iter()
        .flat_map(|qk| {
            let y = ch.complex(qk);
            (0..ch.len())
                .map(|i| y[i].norm() * ch.weight[i])
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

/// Sensitivity `S` of the step rule at one order (module docs).
fn sensitivity(model: &Model, ch: &Channels, omega: f64, q: &DVector<Complex64>, aref: f64) -> f64 {
    let w = Complex64::new(omega, 0.0);
    let d = dynamic_stiffness(model, w);
    let lu = d.lu();
    let n = model.dim();
    let inertia = DMatrix::from_fn(n, n, |r, c| {
        (Complex64::i() * model.damping[(r, c)] + 2.0 * omega * model.mass[(r, c)]) * omega
    });
    let memory = memory_stiffness(model, w);
    let (Some(d1), Some(d2)) = (lu.solve(&(inertia * q)), lu.solve(&(memory * q))) else {
        return f64::INFINITY;
    };
    let (y1, y2) = (ch.complex(&d1), ch.complex(&d2));
    (0..ch.len())
        .map(|i| (y1[i].norm() + y2[i].norm()) * ch.weight[i] / aref)
        .fold(0.0, f64::max)
}

/// The step rule (module docs): `h = 1/(f m)` with whole `m`, and the largest sensitivity.
pub fn choose_step(
    model: &Model,
    speed_hz: f64,
    tolerance: f64,
) -> Result<(f64, f64), ValidateError> {
    let orders = &model.orders;
    if orders.is_empty() {
        return Err(ValidateError::NoLoads);
    }
    let ch = Channels::new(model);
    let q = frequency_response(model, speed_hz, orders)?;
    let aref = reference_amplitude(&ch, &q);
    if aref <= 0.0 || !aref.is_finite() {
        return Err(ValidateError::NoResponse { speed_hz });
    }
    let kmax = *orders.last().expect("orders is not empty") as f64;
    let mut h = 1.0 / (16.0 * kmax * speed_hz);
    let mut smax = 0.0f64;
    for (k, qk) in orders.iter().zip(&q) {
        let omega = 2.0 * PI * *k as f64 * speed_hz;
        let s = sensitivity(model, &ch, omega, qk, aref);
        smax = smax.max(s);
        if s > 0.0 {
            h = h.min((3.0 * tolerance / s).sqrt() / omega);
        }
    }
    let m = (1.0 / (speed_hz * h)).ceil().min(1e6);
    Ok((1.0 / (speed_hz * m), smax))
}
