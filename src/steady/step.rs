//! The time step of a validation (module docs of [`super`], "Step"): predicted per channel,
//! then verified from two step sizes.
//!
//! # Prediction
//!
//! Newmark's average acceleration rule is the trapezoidal rule: a sampled harmonic
//! `q_n = Q e^{−iωnh}` has exactly `q̇ = −iω̂ q`, `q̈ = −ω̂² q` with
//! `ω̂ = (2/h) tan(ωh/2) = ω (1 + δ)`, `δ ≈ (ωh)²/12` — the discrete steady state is the
//! frequency-domain one with inertia and damping evaluated at ω̂ (no amplitude decay, no
//! accumulating phase error). The product-trapezoidal memory integral of the piecewise-linear
//! interpolant scales `F(ω)` by `sinc²(ωh/2) ≈ 1 − δ`. To first order channel j (row `r_j`,
//! whose force rows carry `F` and `ω` too) is off by `S_j δ` with the per-channel sensitivity
//!
//! `S_j = (|r_j D⁻¹ (iC + 2ωM) ω Q| + |r_j D⁻¹ Σ_m F_m K_m Q| + |r_j' Q|) / den_j`,
//!
//! `den_j` the channel's own error denominator ([`super::channels`]). Near an antiresonance of
//! channel j, `den_j` is small while the perturbation is not: `S_j` grows like `1/η` of the
//! absorber. The step is the largest `h = 1/(f m)` (m whole steps per rotor period, m even so
//! that `2h` is a whole divisor too, at least 16 steps per period of the highest harmonic) with
//! `S_jk (ω_k h)²/12 ≤ ε_h` for every channel j and order k; `ε_h = tol/2`.
//!
//! # Verification
//!
//! The prediction neglects the aliasing of the memory quadrature and the higher orders, so it
//! is checked: the steady state is computed at `h` and at `2h` (same settle time and window).
//! The error is `O(h²)`, so `Q_h − Q ≈ (Q_2h − Q_h)/3` and the estimated step error is
//! `max_jk |Y_h − Y_2h| / (3 den_jk)`. While it exceeds `ε_h` the step is halved (the old run
//! becomes the `2h` run) — at most [`MAX_REFINEMENTS`] times.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::channels::Channels;
use super::ValidateError;
use crate::frequency::dynamic::{dynamic_stiffness, memory_stiffness};
use crate::frequency::FrequencyWorkspace;
use crate::model::Model;

/// How many times the step may be halved after the first verification.
pub const MAX_REFINEMENTS: usize = 3;

/// The predicted step.
#[derive(Debug, Clone)]
pub struct StepPrediction {
    /// Steps per rotor period (even).
    pub steps_per_period: usize,
    /// Largest per-channel sensitivity `S_jk`.
    pub sensitivity: f64,
    /// Its channel index.
    pub channel: usize,
    /// Its order index.
    pub order: usize,
}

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

/// Per-channel sensitivities `S_jk` (module docs); `y` are the channel amplitudes per order
/// of the coordinate amplitudes `q`, `den[k][j]` the error denominators.
pub fn sensitivities(
    model: &Model,
    ch: &Channels,
    speed_hz: f64,
    orders: &[u32],
    q: &[DVector<Complex64>],
    den: &[Vec<f64>],
) -> Vec<Vec<f64>> {
    let n = model.dim();
    orders
        .iter()
        .zip(q)
        .zip(den)
        .map(|((&k, qk), dk)| {
            let omega = 2.0 * PI * k as f64 * speed_hz;
            let w = Complex64::new(omega, 0.0);
            let lu = dynamic_stiffness(model, w).lu();
            let inertia = DMatrix::from_fn(n, n, |r, c| {
                (Complex64::i() * model.damping[(r, c)] + 2.0 * omega * model.mass[(r, c)]) * omega
            });
            let memory = memory_stiffness(model, w);
            let (rows, drows) = ch.complex_rows(model, omega);
            let (Some(d1), Some(d2)) = (lu.solve(&(inertia * qk)), lu.solve(&(memory * qk))) else {
                return vec![f64::INFINITY; ch.len()];
            };
            let (y1, y2, y3) = (&rows * d1, &rows * d2, &drows * qk);
            (0..ch.len())
                .map(|j| (y1[j].norm() + y2[j].norm() + y3[j].norm()) / dk[j])
                .collect()
        })
        .collect()
}

/// The predicted step (module docs) for the step-error budget `budget`.
pub fn predict_step(
    speed_hz: f64,
    orders: &[u32],
    sens: &[Vec<f64>],
    budget: f64,
) -> StepPrediction {
    let kmax = orders.iter().copied().max().unwrap_or(1) as f64;
    let mut h = 1.0 / (16.0 * kmax * speed_hz);
    let mut best = StepPrediction {
        steps_per_period: 0,
        sensitivity: 0.0,
        channel: 0,
        order: 0,
    };
    for (ki, (&k, sk)) in orders.iter().zip(sens).enumerate() {
        let omega = 2.0 * PI * k as f64 * speed_hz;
        for (j, &s) in sk.iter().enumerate() {
            if s > best.sensitivity {
                best.sensitivity = s;
                best.channel = j;
                best.order = ki;
            }
            if s > 0.0 {
                h = h.min((12.0 * budget / s).sqrt() / omega);
            }
        }
    }
    let m = (1.0 / (speed_hz * h)).ceil().min(2e7) as usize;
    best.steps_per_period = m + m % 2;
    best
}

/// Estimated step error of the fine run from the fine (`h`) and coarse (`2h`) amplitudes
/// (`[channel][order]`): the largest `|Y_h − Y_2h| / (3 den)`, its channel and order index.
pub fn step_error_estimate(
    fine: &[Vec<Complex64>],
    coarse: &[Vec<Complex64>],
    den: &[Vec<f64>],
) -> (f64, usize, usize) {
    let mut worst = (0.0f64, 0, 0);
    for (j, (f, c)) in fine.iter().zip(coarse).enumerate() {
        for (k, (a, b)) in f.iter().zip(c).enumerate() {
            let e = (a - b).norm() / (3.0 * den[k][j]);
            if e > worst.0 || e.is_nan() {
                worst = (e, j, k);
            }
        }
    }
    worst
}
