//! A Rzhanitsyn–Koltunov kernel from a datasheet (SPEC §1, §5 `fit`): the loss factor and the
//! dynamic-to-static stiffness ratio at a few frequencies.
//!
//! With `F(ω) = A Γ(α) (β − iω)^{−α}` and `I = ∫₀^∞ R = A Γ(α) β^{−α}`,
//!
//! * loss factor `η(ω) = Im F / (1 − Re F)`,
//! * dynamic-to-static ratio `r(ω) = |1 − F(ω)| / (1 − I)`.
//!
//! Both depend on `(I, α, ω/β)` only: `F(ω) = I (1 − iω/β)^{−α}`. The fit therefore works in
//! the parametrisation `α = σ(p₁)`, `β = e^{p₂}`, `I = (1 − 10⁻⁹) σ(p₃)` (σ the logistic
//! function), which maps all of ℝ³ onto the admissible set `0 < α < 1`, `β > 0`, `0 < I < 1`
//! — the bounds cannot be violated — and `A = I β^α / Γ(α)`. It minimises the sum of squared
//! *relative* residuals `(model/data − 1)²` over every datum with the Nelder–Mead simplex
//! method of the `argmin` crate from a grid of starts (α, β relative to the data's
//! frequencies, I), then restarts from the best point to polish. Should the least-squares
//! optimum miss some datum by more than [`MAX_MISFIT`], the worst relative misfit itself is
//! then minimised from there (a minimax polish) before the fit is refused. The worst relative
//! misfit is reported.

use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::neldermead::NelderMead;
use num_complex::Complex64;

use super::{gamma, RelaxationKernel};
use crate::output::number::sig;

/// The largest worst-case relative misfit a fitted kernel may have (5 %).
pub const MAX_MISFIT: f64 = 0.05;

/// Datasheet values of a material: frequencies and, at each, the loss factor and/or the
/// dynamic-to-static ratio (either list may be absent; the given ones have one value per
/// frequency).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Datasheet {
    /// Frequencies (Hz), finite and > 0.
    pub hz: Vec<f64>,
    /// Loss factor `η` at each frequency (> 0), if given.
    pub loss_factor: Option<Vec<f64>>,
    /// Dynamic-to-static stiffness ratio at each frequency (> 0), if given.
    pub dynamic_to_static: Option<Vec<f64>>,
}

/// What one datum is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Loss factor `η`.
    LossFactor,
    /// Dynamic-to-static ratio.
    DynamicToStatic,
}

impl Quantity {
    /// The datasheet key of this quantity.
    pub fn key(self) -> &'static str {
        match self {
            Quantity::LossFactor => "loss_factor",
            Quantity::DynamicToStatic => "dynamic_to_static",
        }
    }

    /// The quantity of a kernel at `hz`.
    pub fn of(self, kernel: &RelaxationKernel, hz: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * hz;
        match self {
            Quantity::LossFactor => kernel.loss_factor(w),
            Quantity::DynamicToStatic => kernel.dynamic_to_static(w),
        }
    }
}

/// One datum and the fitted kernel's value there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitPoint {
    /// Frequency (Hz).
    pub hz: f64,
    /// Which quantity.
    pub quantity: Quantity,
    /// The datasheet value.
    pub data: f64,
    /// The fitted kernel's value.
    pub fitted: f64,
}

impl FitPoint {
    /// `|fitted / data − 1|`.
    pub fn misfit(&self) -> f64 {
        (self.fitted / self.data - 1.0).abs()
    }
}

/// A fitted kernel and how well it reproduces the data.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The kernel (always admissible: `0 < α ≤ 1`, `β > 0`, `∫R < 1`).
    pub kernel: RelaxationKernel,
    /// Every datum with the fitted value.
    pub points: Vec<FitPoint>,
    /// The worst relative misfit `max |fitted/data − 1|`.
    pub worst_misfit: f64,
}

/// Why a datasheet could not be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// The best admissible kernel misses some datum by more than [`MAX_MISFIT`].
    #[error("no admissible Rzhanitsyn–Koltunov kernel (0 < alpha <= 1, beta > 0, ∫R < 1) reproduces the data to {:.0} %: the best (A = {}, alpha = {}, beta = {}) misses {quantity} at {hz} Hz by {:.1} % (data {data}, kernel {})", MAX_MISFIT * 100.0, sig(*a, 4), sig(*alpha, 4), sig(*beta, 4), worst * 100.0, sig(*fitted, 4))]
    Misfit {
        /// The best kernel's `A`.
        a: f64,
        /// Its `α`.
        alpha: f64,
        /// Its `β`.
        beta: f64,
        /// Its worst relative misfit.
        worst: f64,
        /// Where: frequency (Hz).
        hz: f64,
        /// Where: which quantity (its key).
        quantity: &'static str,
        /// The datum there.
        data: f64,
        /// The kernel's value there.
        fitted: f64,
    },
}

impl RelaxationKernel {
    /// Loss factor `η(ω) = Im F / (1 − Re F)` at a real circular frequency (0 for elastic).
    pub fn loss_factor(&self, omega: f64) -> f64 {
        let f = self.fourier(Complex64::new(omega, 0.0));
        f.im / (1.0 - f.re)
    }

    /// Dynamic-to-static ratio `|1 − F(ω)| / (1 − ∫R)` at a real circular frequency.
    pub fn dynamic_to_static(&self, omega: f64) -> f64 {
        self.complex_modulus(omega).norm() / (1.0 - self.integral())
    }
}

fn logistic(p: f64) -> f64 {
    1.0 / (1.0 + (-p).exp())
}

/// The kernel of a point of the unconstrained parametrisation.
fn kernel_of(p: &[f64]) -> RelaxationKernel {
    let alpha = logistic(p[0]).max(1e-6);
    let beta = p[1].exp();
    let integral = (1.0 - 1e-9) * logistic(p[2]);
    // an inadmissible point (β over- or underflowing) is the elastic kernel: a 100 % misfit
    RelaxationKernel::single(integral * beta.powf(alpha) / gamma(alpha), alpha, beta)
        .unwrap_or(RelaxationKernel::Elastic)
}

struct Problem<'a> {
    data: &'a [(f64, Quantity, f64)],
    /// Minimise the worst relative residual instead of the sum of squares.
    minimax: bool,
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, p: &Vec<f64>) -> Result<f64, ArgminError> {
        if !p.iter().all(|x| x.is_finite() && x.abs() < 700.0) {
            return Ok(f64::INFINITY);
        }
        let k = kernel_of(p);
        let residuals = self.data.iter().map(|&(hz, q, d)| q.of(&k, hz) / d - 1.0);
        let s: f64 = if self.minimax {
            residuals.map(f64::abs).fold(0.0, f64::max)
        } else {
            residuals.map(|r| r * r).sum()
        };
        Ok(if s.is_finite() { s } else { f64::INFINITY })
    }
}

/// Nelder–Mead from `start` with a simplex of size `step`; the best point and its cost.
fn minimise(problem: Problem<'_>, start: [f64; 3], step: f64) -> Option<(Vec<f64>, f64)> {
    let mut simplex = vec![start.to_vec()];
    for i in 0..3 {
        let mut v = start.to_vec();
        v[i] += step;
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex).with_sd_tolerance(1e-14).ok()?;
    let res = Executor::new(problem, solver)
        .configure(|s| s.max_iters(3000))
        .run()
        .ok()?;
    let state = res.state();
    let best = state.get_best_param()?.clone();
    Some((best, state.get_best_cost()))
}

/// Fit a Rzhanitsyn–Koltunov kernel to a datasheet (at least three numbers in all, every
/// value finite and > 0 — the case loader checks that and says where).
pub fn fit_datasheet(sheet: &Datasheet) -> Result<Fit, FitError> {
    let mut data = Vec::new();
    for (list, q) in [
        (&sheet.loss_factor, Quantity::LossFactor),
        (&sheet.dynamic_to_static, Quantity::DynamicToStatic),
    ] {
        if let Some(v) = list {
            data.extend(sheet.hz.iter().zip(v).map(|(&hz, &d)| (hz, q, d)));
        }
    }
    // starts: α over (0, 1), β from far below to far above the data's circular frequencies,
    // ∫R small to large
    let w_mid = sheet
        .hz
        .iter()
        .map(|h| (2.0 * std::f64::consts::PI * h).ln())
        .sum::<f64>()
        / sheet.hz.len().max(1) as f64;
    let mut best: Option<(Vec<f64>, f64)> = None;
    for alpha in [0.05f64, 0.2, 0.5, 0.9] {
        for lb in [-8.0, -4.0, -1.0, 1.0, 3.0] {
            for int in [0.05f64, 0.3, 0.7] {
                let start = [
                    (alpha / (1.0 - alpha)).ln(),
                    w_mid + lb,
                    (int / (1.0 - int)).ln(),
                ];
                if let Some(r) = minimise(
                    Problem {
                        data: &data,
                        minimax: false,
                    },
                    start,
                    0.5,
                ) {
                    if best.as_ref().is_none_or(|b| r.1 < b.1) {
                        best = Some(r);
                    }
                }
            }
        }
    }
    let (mut p, mut cost) = best.unwrap_or((vec![0.0, w_mid, -2.0], f64::INFINITY));
    // polish: restart from the best point with a small simplex (Nelder–Mead may stall)
    for step in [0.1, 0.01] {
        if let Some(r) = minimise(
            Problem {
                data: &data,
                minimax: false,
            },
            [p[0], p[1], p[2]],
            step,
        ) {
            if r.1 <= cost {
                (p, cost) = r;
            }
        }
    }
    // the least-squares optimum is not the minimax one: before refusing, minimise the worst
    // relative misfit itself from there (so a refusal means no kernel near it does better)
    let worst_of = |p: &[f64]| {
        let k = kernel_of(p);
        data.iter()
            .map(|&(hz, q, d)| (q.of(&k, hz) / d - 1.0).abs())
            .fold(0.0, f64::max)
    };
    if worst_of(&p) > MAX_MISFIT {
        for step in [0.5, 0.1, 0.01] {
            let problem = Problem {
                data: &data,
                minimax: true,
            };
            if let Some(r) = minimise(problem, [p[0], p[1], p[2]], step) {
                if worst_of(&r.0) < worst_of(&p) {
                    p = r.0;
                }
            }
        }
    }
    let kernel = kernel_of(&p);
    let points: Vec<FitPoint> = data
        .iter()
        .map(|&(hz, quantity, d)| FitPoint {
            hz,
            quantity,
            data: d,
            fitted: quantity.of(&kernel, hz),
        })
        .collect();
    let worst = points
        .iter()
        .copied()
        .max_by(|a, b| a.misfit().total_cmp(&b.misfit()));
    let worst_misfit = worst.map_or(0.0, |w| w.misfit());
    if worst_misfit.is_nan() || worst_misfit > MAX_MISFIT {
        let w = worst.expect("a datasheet has data");
        let (a, alpha, beta) = kernel
            .terms()
            .first()
            .map_or((0.0, 0.0, 0.0), |t| (t.a, t.alpha, t.beta));
        return Err(FitError::Misfit {
            a,
            alpha,
            beta,
            worst: worst_misfit,
            hz: w.hz,
            quantity: w.quantity.key(),
            data: w.data,
            fitted: w.fitted,
        });
    }
    Ok(Fit {
        kernel,
        points,
        worst_misfit,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sheet_of(k: &RelaxationKernel, hz: &[f64]) -> Datasheet {
        let w = |h: f64| 2.0 * std::f64::consts::PI * h;
        Datasheet {
            hz: hz.to_vec(),
            loss_factor: Some(hz.iter().map(|&h| k.loss_factor(w(h))).collect()),
            dynamic_to_static: Some(hz.iter().map(|&h| k.dynamic_to_static(w(h))).collect()),
        }
    }

    #[test]
    fn recovers_a_known_kernel_from_its_own_datasheet() {
        // admissible kernels (∫R = 0.22 and 0.54), one slow and one fast against the data
        for truth in [
            RelaxationKernel::single(0.05, 0.25, 0.5).unwrap(),
            RelaxationKernel::single(5.0, 0.6, 80.0).unwrap(),
        ] {
            let sheet = sheet_of(&truth, &[5.0, 10.0, 20.0, 50.0, 100.0, 200.0]);
            let fit = fit_datasheet(&sheet).expect("data from an admissible kernel fits");
            assert!(fit.worst_misfit < 1e-6, "{fit:?}");
            let (t, t0) = (fit.kernel.terms()[0], truth.terms()[0]);
            let (a, alpha, beta) = (t.a, t.alpha, t.beta);
            let (a0, al0, b0) = (t0.a, t0.alpha, t0.beta);
            assert!((alpha - al0).abs() < 1e-3 * al0, "{alpha} vs {al0}");
            assert!((beta / b0 - 1.0).abs() < 1e-2, "{beta} vs {b0}");
            assert!((a / a0 - 1.0).abs() < 1e-2, "{a} vs {a0}");
            // and the fit reproduces the data within the misfit it reports
            for p in &fit.points {
                assert!(p.misfit() <= fit.worst_misfit);
            }
        }
    }

    #[test]
    fn refuses_data_no_kernel_reproduces() {
        // a loss factor that falls and rises again by a factor 50 cannot come from one
        // Rzhanitsyn–Koltunov kernel (its loss factor has a single maximum)
        let sheet = Datasheet {
            hz: vec![10.0, 50.0, 100.0],
            loss_factor: Some(vec![0.5, 0.01, 0.5]),
            dynamic_to_static: None,
        };
        match fit_datasheet(&sheet) {
            Err(FitError::Misfit { worst, .. }) => assert!(worst > MAX_MISFIT),
            Ok(f) => panic!("must be refused, got {f:?}"),
        }
        // a dynamic stiffness below the static one: |1 − F| ≥ 1 − ∫R for this kernel
        let sheet = Datasheet {
            hz: vec![10.0, 50.0, 100.0],
            loss_factor: None,
            dynamic_to_static: Some(vec![0.5, 0.6, 0.7]),
        };
        assert!(fit_datasheet(&sheet).is_err());
    }
}
