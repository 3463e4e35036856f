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

/// How a channel's relative step error `x` scales with the step `h` at `ω`, for a channel of
/// sensitivity `S` (module docs, "Prediction"), per scheme ([`crate::settings::Scheme`]).
///
/// * Newmark: `x = S u/12`, `u = (ωh)²`.
/// * Extrapolated: the discrete steady state is an even function of `h` (the warp
///   `ω̂/ω − 1 = tan θ/θ − 1 = u/12 + u²/120 + …`, `θ = ωh/2`, and the memory's
///   `sinc² θ = 1 − u/12 + u²/360 − …`), so the combination's `h²` cancels and its `h⁴`
///   term is left, times the weights' residual factor `γ = Σ w_i 16^{−i}`
///   ([`crate::time::extrapolation::Extrapolation::residual_factor`]). That term has a part
///   linear in the perturbation — at most `S u²/80` (the inertia's `(1+δ)² − 1` has
///   `2/120 + 1/144` per `2δ`; the memory's `1/360` is smaller) — and the second-order part
///   of the first perturbation, at most `(S u/12)²` (a one-pole response `1/(a + bδ)` has
///   `½ y''/y = (b/a)² = S²`): `x = γ u² (S/80 + S²/144)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepErrorModel {
    /// Order 2.
    Newmark,
    /// Order 4 with the residual factor `γ` of the combination.
    Extrapolated {
        /// `|Σ w_i 16^{−i}|`.
        residual: f64,
    },
}

impl StepErrorModel {
    /// The model of an integrator's scheme.
    pub fn of(integ: &crate::time::Integrator) -> StepErrorModel {
        match integ.extrapolation() {
            None => StepErrorModel::Newmark,
            Some(e) => StepErrorModel::Extrapolated {
                residual: e.residual_factor(4.0).abs(),
            },
        }
    }

    /// The model of the extrapolation of `model` (for a validation's prediction).
    pub fn extrapolated(model: &Model) -> StepErrorModel {
        let e = crate::time::extrapolation::Extrapolation::for_model(model);
        StepErrorModel::Extrapolated {
            residual: e.residual_factor(4.0).abs(),
        }
    }

    /// The predicted relative error `x` of a channel of sensitivity `s` at `omega`, step `h`.
    pub fn relative(self, s: f64, omega: f64, h: f64) -> f64 {
        let u = (omega * h).powi(2);
        match self {
            StepErrorModel::Newmark => s * u / 12.0,
            StepErrorModel::Extrapolated { residual } => {
                residual * u * u * (s / 80.0 + s * s / 144.0)
            }
        }
    }

    /// The step `h` whose predicted relative error is `x` (the inverse of [`Self::relative`]).
    pub fn step_for(self, s: f64, omega: f64, x: f64) -> f64 {
        let u = match self {
            StepErrorModel::Newmark => 12.0 * x / s,
            StepErrorModel::Extrapolated { residual } => {
                (x / (residual * (s / 80.0 + s * s / 144.0))).sqrt()
            }
        };
        u.sqrt() / omega
    }

    /// The order of the error in `h` (2 or 4): the step-doubling estimate of the error at
    /// `h` is `|Y_h − Y_2h| / (2^order − 1)`.
    pub fn order(self) -> i32 {
        match self {
            StepErrorModel::Newmark => 2,
            StepErrorModel::Extrapolated { .. } => 4,
        }
    }
}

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

/// The predicted step (module docs) for the step-error budget `budget`, by the scheme's
/// error model.
pub fn predict_step(
    speed_hz: f64,
    orders: &[u32],
    sens: &[Vec<f64>],
    budget: f64,
    model: StepErrorModel,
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
                h = h.min(model.step_for(s, omega, budget));
            }
        }
    }
    let m = (1.0 / (speed_hz * h)).ceil().min(2e7) as usize;
    best.steps_per_period = m + m % 2;
    best
}

/// Estimated step error of the fine run from the fine (`h`) and coarse (`2h`) amplitudes
/// (`[channel][order]`): the largest `|Y_h − Y_2h| / (divisor · den)` (`divisor = 2^p − 1`
/// for a scheme of order p: 3 for Newmark, 15 extrapolated), its channel and order index.
pub fn step_error_estimate(
    fine: &[Vec<Complex64>],
    coarse: &[Vec<Complex64>],
    den: &[Vec<f64>],
    divisor: f64,
) -> (f64, usize, usize) {
    let mut worst = (0.0f64, 0, 0);
    for (j, (f, c)) in fine.iter().zip(coarse).enumerate() {
        for (k, (a, b)) in f.iter().zip(c).enumerate() {
            let e = (a - b).norm() / (divisor * den[k][j]);
            if e > worst.0 || e.is_nan() {
                worst = (e, j, k);
            }
        }
    }
    worst
}
