//! Sum-of-exponentials approximation of the kernel tail (SPEC §3, `fast` history).
//!
//! On `s ∈ [δ, T]` the kernel is replaced by
//!
//! `R(s) = A e^{−βs} s^{α−1} ≈ Σ_k w_k e^{−μ_k s}`, `μ_k = λ_k + β`,
//!
//! with relative error at most `tol`. The factor `e^{−βs}` is common to both sides, so the relative
//! error is that of approximating `s^{α−1}` by `Σ_k (w_k/A) e^{−λ_k s}`.
//!
//! **Method** (Beylkin & Monzón, "Approximation by exponential sums revisited", Appl. Comput.
//! Harmon. Anal. 28 (2010) 131–149; analysed for `t^{−β}` by W. McLean, "Exponential sum
//! approximations for t^{−β}", in *Contemporary Computational Mathematics*, Springer 2018,
//! 911–930, doi:10.1007/978-3-319-72456-0_40, arXiv:1606.00123). With `a = 1 − α ∈ (0, 1)`,
//!
//! `s^{α−1} = (1/Γ(a)) ∫_{−∞}^{∞} e^{a x − e^x s} dx` (`λ = e^x`),
//!
//! discretised by the trapezoidal rule `x_k = x_top − kΔx`:
//! `s^{α−1} ≈ (Δx/Γ(a)) Σ_k λ_k^{a} e^{−λ_k s}`. Error budget (each part ≤ tol/4):
//!
//! * **discretisation**: by Poisson summation the relative error is exactly
//!   `|Σ_{m≠0} Γ(a − 2πim/Δx) s^{−2πim/Δx}| / Γ(a) ≤ 2|Γ(a + iy)|/Γ(a)` (dominant `m = ±1`,
//!   `y = 2π/Δx`), independent of s; bounded with Stirling's
//!   `|Γ(a+iy)| ≤ 1.1 √(2π) y^{a−1/2} e^{−πy/2}` (y ≥ 1), which fixes Δx (≈ 0.39 at 1e−10);
//! * **upper truncation** at `λ_top = z/δ`: the neglected tail relative to `s^{α−1}` at `s = δ` is
//!   `Γ(a, z)/Γ(a) ≤ z^{−α} e^{−z}/Γ(a)`, which fixes z (≈ 25 at 1e−10);
//! * **small-λ end**: all nodes `λ_k ≤ λ_c` (infinitely many, geometric in k) are merged into one
//!   term carrying their zeroth and first moments exactly,
//!   `M_p = Δx Σ_{λ_k ≤ λ_c} λ_k^{a+p} = Δx λ_c^{a+p} / (1 − e^{−(a+p)Δx})`,
//!   weight `M_0/Γ(a)`, rate `M_1/M_0`. Its error is at most `M_2 s²/2`, i.e. relative
//!   `M_2 T^{2+a} / (2Γ(a))` at `s = T`; λ_c is the largest node satisfying the budget
//!   (λ_c T ≈ 1e−4…1e−3). This makes α near 1 (slowly decaying `λ^{−α}` weight) cheap.
//! * α = 1 exactly is the single term `w = A`, `μ = β`; the elastic kernel gives no terms.
//!
//! The result is verified: `achieved_error` is the measured maximum relative error on 4096
//! log-spaced points of `[δ, T]` (endpoints included); if it exceeds `tol` the budget is
//! tightened tenfold and the fit repeated (at most four times), otherwise an error is returned.
//! Jiang, Zhang, Zhang & Zhang (Commun. Comput. Phys. 21 (2017) 650–678) use Gauss–Jacobi plus
//! dyadic Gauss–Legendre instead; the log-trapezoidal rule needs fewer nodes per decade.

use super::special::gamma;
use super::RelaxationKernel;
use crate::settings::Tolerance;

/// Number of log-spaced sample points on which the achieved error is measured.
const SAMPLES: usize = 4096;

/// `R(s) ≈ Σ_k weights[k] e^{−rates[k] s}` on `[δ, T]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ExponentialSum {
    /// `w_k` (includes the amplitude A).
    pub weights: Vec<f64>,
    /// `μ_k = λ_k + β`.
    pub rates: Vec<f64>,
    /// Measured maximum relative error on a dense log-spaced sample of `[δ, T]`.
    pub achieved_error: f64,
}

impl ExponentialSum {
    /// Number of exponentials.
    pub fn len(&self) -> usize {
        self.weights.len()
    }

    /// Whether the sum is empty (elastic kernel).
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// `Σ_k w_k e^{−μ_k s}`.
    pub fn eval(&self, s: f64) -> f64 {
        self.weights
            .iter()
            .zip(&self.rates)
            .map(|(w, m)| w * (-m * s).exp())
            .sum()
    }

    /// Fit the kernel on `[delta, t_max]` with relative error ≤ `tol`.
    pub fn fit(
        kernel: &RelaxationKernel,
        delta: f64,
        t_max: f64,
        tolerance: Tolerance,
    ) -> Result<ExponentialSum, FitError> {
        let tol = tolerance.get();
        if !(delta > 0.0 && t_max > delta && delta.is_finite() && t_max.is_finite()) {
            return Err(FitError::Interval { delta, t_max });
        }
        if !kernel.is_hereditary() {
            return Ok(ExponentialSum {
                weights: vec![],
                rates: vec![],
                achieved_error: 0.0,
            });
        }
        let terms = kernel.terms();
        for t in terms {
            if !(t.alpha > 0.0 && t.alpha <= 1.0) {
                return Err(FitError::Exponent { alpha: t.alpha });
            }
        }
        let worst_alpha = terms
            .iter()
            .map(|t| t.alpha)
            .filter(|&a| a < 1.0)
            .fold(1.0, f64::min);
        let mut target = tol;
        for _ in 0..4 {
            let (mut weights, mut rates) = (Vec::new(), Vec::new());
            for t in terms {
                if t.alpha == 1.0 {
                    weights.push(t.a);
                    rates.push(t.beta);
                    continue;
                }
                let (w, lam) = trapezoid_nodes(t.alpha, delta, t_max, target);
                weights.extend(w.iter().map(|w| t.a * w));
                rates.extend(lam.iter().map(|l| l + t.beta));
            }
            let err = measured_error(&weights, &rates, kernel, delta, t_max);
            if err <= tol {
                return Ok(ExponentialSum {
                    weights,
                    rates,
                    achieved_error: err,
                });
            }
            target /= 10.0;
        }
        Err(FitError::NotReached {
            tol,
            delta,
            t_max,
            alpha: worst_alpha,
        })
    }
}

/// Why a sum of exponentials could not be fitted.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum FitError {
    /// The interval is not `0 < δ < T` (finite).
    #[error("sum of exponentials needs 0 < δ < T, got δ = {delta}, T = {t_max}")]
    Interval {
        /// Start of the interval (s).
        delta: f64,
        /// End of the interval (s).
        t_max: f64,
    },
    /// The kernel exponent is outside `(0, 1]`.
    #[error("kernel exponent α must be in (0, 1], got {alpha}")]
    Exponent {
        /// The exponent α.
        alpha: f64,
    },
    /// The measured error stayed above the tolerance after four tightenings.
    #[error("sum of exponentials did not reach relative error {tol} on [{delta}, {t_max}] (α = {alpha})")]
    NotReached {
        /// The tolerance.
        tol: f64,
        /// Start of the interval (s).
        delta: f64,
        /// End of the interval (s).
        t_max: f64,
        /// The exponent α.
        alpha: f64,
    },
}

/// The recursion coefficients of the exponential tail of a product-trapezoidal memory
/// integral on a grid of step `h`, for intervals older than a window of `n0` steps (SPEC §3):
/// with `z_k = μ_k h`, the tail `T_k(n+1) = e^{−z_k} T_k(n) + c^a_k y_{n+1−n0} + c^b_k y_{n−n0}`
/// integrates the linear interpolant exactly against `w_k e^{−μ_k s}`, with
/// `c^a_k = w_k h e^{−z_k n0} φ_a(z_k)`, `c^b_k = w_k h e^{−z_k n0} φ_b(z_k)`
/// ([`linear_exponential_integrals`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TailCoefficients {
    /// `e^{−z_k}`.
    pub decay: Vec<f64>,
    /// `c^a_k` (weight of the newer end of the interval leaving the window).
    pub ca: Vec<f64>,
    /// `c^b_k` (weight of its older end).
    pub cb: Vec<f64>,
}

impl ExponentialSum {
    /// The tail recursion coefficients on a grid of step `h` beyond a window of `n0` steps.
    pub fn tail_coefficients(&self, h: f64, n0: usize) -> TailCoefficients {
        let terms = self.len();
        let mut c = TailCoefficients {
            decay: vec![0.0; terms],
            ca: vec![0.0; terms],
            cb: vec![0.0; terms],
        };
        for k in 0..terms {
            let z = self.rates[k] * h;
            let (pa, pb) = linear_exponential_integrals(z);
            let w = self.weights[k] * h * (-z * n0 as f64).exp();
            c.decay[k] = (-z).exp();
            c.ca[k] = w * pa;
            c.cb[k] = w * pb;
        }
        c
    }
}

/// `φ_a(z) = ∫₀¹ e^{−zu}(1−u) du = (z − 1 + e^{−z})/z²`,
/// `φ_b(z) = ∫₀¹ e^{−zu} u du = (1 − (1+z) e^{−z})/z²`, stable for all `z ≥ 0`: the Taylor
/// series `Σ (−z)ⁿ/(n!(n+1)(n+2))`, `Σ (−z)ⁿ/(n!(n+2))` for `z < 1`, `expm1` forms otherwise.
pub fn linear_exponential_integrals(z: f64) -> (f64, f64) {
    if z < 1.0 {
        let (mut sa, mut sb) = (0.0, 0.0);
        let mut p = 1.0; // (−z)ⁿ/n!
        for n in 0..30 {
            let nf = n as f64;
            sa += p / ((nf + 1.0) * (nf + 2.0));
            sb += p / (nf + 2.0);
            p *= -z / (nf + 1.0);
        }
        (sa, sb)
    } else {
        let em = (-z).exp_m1(); // e^{−z} − 1
        let z2 = z * z;
        ((z + em) / z2, (-em - z * (-z).exp()) / z2)
    }
}

/// Weights (for `A = 1`) and rates `λ_k` approximating `s^{α−1}` within `target` (a priori).
fn trapezoid_nodes(alpha: f64, delta: f64, t_max: f64, target: f64) -> (Vec<f64>, Vec<f64>) {
    let a = 1.0 - alpha;
    let ga = gamma(a);
    let part = target / 4.0;
    // discretisation: 2·1.1·√(2π) y^{a−1/2} e^{−πy/2} / Γ(a) ≤ part, y = 2π/Δx
    let mut y: f64 = 1.0;
    while 2.2
        * (2.0 * std::f64::consts::PI).sqrt()
        * y.powf(a - 0.5)
        * (-std::f64::consts::PI * y / 2.0).exp()
        / ga
        > part
    {
        y += 0.05;
    }
    let dx = 2.0 * std::f64::consts::PI / y;
    // upper truncation: z^{−α} e^{−z} / Γ(a) ≤ part/2 (sum vs integral margin)
    let mut z: f64 = 1.0;
    while z.powf(-alpha) * (-z).exp() / ga > part / 2.0 {
        z += 0.1;
    }
    let x_top = (z / delta).ln() + dx;
    // merge bound at λ_c: M₂ T^{2+a}/(2Γ(a)) with M₂ = Δx λ_c^{2+a}/(1 − e^{−(2+a)Δx})
    let merge_bound = |lc: f64| {
        let m2 = dx * lc.powf(2.0 + a) / (-(-(2.0 + a) * dx).exp_m1());
        m2 * t_max.powf(2.0 + a) / (2.0 * ga)
    };
    let (mut w, mut lam) = (Vec::new(), Vec::new());
    let mut k = 0usize;
    loop {
        let lk = (x_top - k as f64 * dx).exp();
        if merge_bound(lk) <= part {
            let m0 = dx * lk.powf(a) / (-(-a * dx).exp_m1());
            let m1 = dx * lk.powf(1.0 + a) / (-(-(1.0 + a) * dx).exp_m1());
            w.push(m0 / ga);
            lam.push(m1 / m0);
            break;
        }
        w.push(dx * lk.powf(a) / ga);
        lam.push(lk);
        k += 1;
    }
    (w, lam)
}

/// Max relative error of `Σ w_k e^{−μ_k s}` against the kernel `R(s)` on log-spaced points of
/// `[δ, T]`. Both sides are scaled by `e^{β_min s}` (every rate is at least the smallest
/// decay rate `β_min`), so that the comparison stays meaningful where `R` itself would
/// underflow.
fn measured_error(
    w: &[f64],
    rates: &[f64],
    kernel: &RelaxationKernel,
    delta: f64,
    t_max: f64,
) -> f64 {
    let terms = kernel.terms();
    let beta_min = terms.iter().map(|t| t.beta).fold(f64::INFINITY, f64::min);
    let ratio = (t_max / delta).ln();
    let mut worst: f64 = 0.0;
    for i in 0..SAMPLES {
        let s = if i == SAMPLES - 1 {
            t_max
        } else {
            delta * (ratio * i as f64 / (SAMPLES - 1) as f64).exp()
        };
        let approx: f64 = w
            .iter()
            .zip(rates)
            .map(|(w, m)| w * (-(m - beta_min) * s).exp())
            .sum();
        let exact: f64 = terms
            .iter()
            .map(|t| t.a * (-(t.beta - beta_min) * s).exp() * s.powf(t.alpha - 1.0))
            .sum();
        worst = worst.max((approx - exact).abs() / exact);
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent dense check against `kernel.value` on points not on the fitting sample.
    fn check(kernel: RelaxationKernel, delta: f64, t_max: f64, tol: f64) -> (usize, f64) {
        let soe = ExponentialSum::fit(&kernel, delta, t_max, Tolerance::new(tol).unwrap()).unwrap();
        assert!(soe.achieved_error <= tol);
        let n = 20011;
        let ratio = (t_max / delta).ln();
        let mut worst: f64 = 0.0;
        for i in 0..=n {
            // irrational offsets keep these points off the fitting sample
            let f = ((i as f64 + 0.5 * std::f64::consts::SQRT_2 - 0.7) / n as f64).clamp(0.0, 1.0);
            let s = delta * (ratio * f).exp();
            let exact = kernel.value(s);
            if exact < 1e-290 {
                continue;
            }
            worst = worst.max((soe.eval(s) - exact).abs() / exact);
        }
        assert!(
            worst <= tol,
            "{kernel:?} on [{delta}, {t_max}]: independent error {worst:e} > {tol:e}"
        );
        assert!(soe.len() <= 150, "{} terms", soe.len());
        (soe.len(), worst)
    }

    #[test]
    fn sum_of_exponentials_meets_tolerance() {
        for &(a, alpha, beta) in &[
            (0.01, 0.1, 0.05),
            (0.001, 0.05, 0.025),
            (0.01, 0.05, 0.05),
            (0.01, 0.5, 0.05),
            (0.01, 0.95, 0.05),
            (0.01, 0.999, 0.05),
            // A = 0.005: ∫R = 0.51 (the relative error does not depend on A)
            (0.005, 0.01, 0.05),
        ] {
            for &(delta, t_max) in &[(1e-3, 40.0), (1e-3, 3600.0), (1e-2, 40.0), (1e-2, 3600.0)] {
                for &tol in &[1e-10, 1e-6, 1e-13] {
                    let k = RelaxationKernel::single(a, alpha, beta).unwrap();
                    let (n, e) = check(k, delta, t_max, tol);
                    println!("α={alpha} δ={delta} T={t_max} tol={tol:e}: {n} terms, error {e:.2e}");
                }
            }
        }
    }

    #[test]
    fn exponential_and_elastic_kernels_are_exact() {
        let k = RelaxationKernel::single(0.3, 1.0, 2.0).unwrap();
        let s = ExponentialSum::fit(&k, 1e-3, 100.0, Tolerance::DEFAULT).unwrap();
        assert_eq!((s.weights.clone(), s.rates.clone()), (vec![0.3], vec![2.0]));
        let e = ExponentialSum::fit(&RelaxationKernel::Elastic, 1e-3, 100.0, Tolerance::DEFAULT)
            .unwrap();
        assert!(e.is_empty());
        assert!(ExponentialSum::fit(&k, 1.0, 0.5, Tolerance::DEFAULT).is_err());
    }

    #[test]
    fn linear_exponential_integrals_match_closed_forms() {
        // closed forms are accurate for z ≥ 1; the series branch is checked against the
        // closed form at z where the latter still has ≥ 12 digits, and at z = 0 (1/2, 1/2)
        assert_eq!(linear_exponential_integrals(0.0), (0.5, 0.5));
        for &z in &[0.3f64, 0.7, 0.999, 1.0, 3.0, 40.0] {
            let (a, b) = linear_exponential_integrals(z);
            let ea = (z - 1.0 + (-z).exp()) / (z * z);
            let eb = (1.0 - (1.0 + z) * (-z).exp()) / (z * z);
            assert!(
                (a - ea).abs() < 1e-14 * ea && (b - eb).abs() < 1e-14 * eb,
                "z={z}"
            );
        }
        // small z: leading Taylor terms 1/2 − z/6, 1/2 − z/3
        let z = 1e-9;
        let (a, b) = linear_exponential_integrals(z);
        assert!((a - (0.5 - z / 6.0)).abs() < 1e-17 && (b - (0.5 - z / 3.0)).abs() < 1e-17);
    }
}
