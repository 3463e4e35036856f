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

/// Number of log-spaced points on which the share of each exponential is bounded (pruning).
const PRUNE_SAMPLES: usize = 1024;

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
            let mut longest = 1;
            for t in terms {
                if t.alpha == 1.0 {
                    weights.push(t.a);
                    rates.push(t.beta);
                    continue;
                }
                let (w, lam) = trapezoid_nodes(t.alpha, delta, t_max, target);
                longest = longest.max(w.len());
                weights.extend(w.iter().map(|w| t.a * w));
                rates.extend(lam.iter().map(|l| l + t.beta));
            }
            let err = measured_error(&weights, &rates, kernel, delta, t_max);
            if err <= tol {
                if terms.len() > 1 {
                    let pruned = prune(&weights, &rates, kernel, delta, t_max, tol, err);
                    let (w, m) = match &pruned {
                        Some(p) => (&p.weights[..], &p.rates[..]),
                        None => (&weights[..], &rates[..]),
                    };
                    if let Some(reduced) = reduce(w, m, kernel, delta, t_max, tol, longest) {
                        return Ok(reduced);
                    }
                    if let Some(pruned) = pruned {
                        return Ok(pruned);
                    }
                }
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

/// The largest number of exponentials one term of the kernel needs alone (a lower bound for
/// the sum of all of them).
#[cfg(test)]
fn single_term_count(terms: &[super::KernelTerm], delta: f64, t_max: f64, target: f64) -> usize {
    terms
        .iter()
        .map(|t| {
            if t.alpha == 1.0 {
                1
            } else {
                trapezoid_nodes(t.alpha, delta, t_max, target).0.len()
            }
        })
        .max()
        .unwrap_or(0)
}

/// The sum of several terms without the exponentials that matter nowhere on `[δ, T]` against
/// the whole kernel: with `c_k = max_s w_k e^{−μ_k s} / R(s)` (on [`PRUNE_SAMPLES`]
/// log-spaced points), the exponentials of smallest `c_k` are dropped while `Σ c_k` stays
/// within the error left (`tol − err`); typically the slow nodes of a fast-decaying term,
/// negligible where a slower term dominates. The result is measured again and kept only if
/// it meets `tol`.
fn prune(
    weights: &[f64],
    rates: &[f64],
    kernel: &RelaxationKernel,
    delta: f64,
    t_max: f64,
    tol: f64,
    err: f64,
) -> Option<ExponentialSum> {
    let beta_min = kernel
        .terms()
        .iter()
        .map(|t| t.beta)
        .fold(f64::INFINITY, f64::min);
    let ratio = (t_max / delta).ln();
    let samples: Vec<(f64, f64)> = (0..PRUNE_SAMPLES)
        .map(|i| {
            let s = delta * (ratio * i as f64 / (PRUNE_SAMPLES - 1) as f64).exp();
            (s, scaled_kernel(kernel, beta_min, s))
        })
        .collect();
    let mut share: Vec<(f64, usize)> = weights
        .iter()
        .zip(rates)
        .enumerate()
        .map(|(k, (w, m))| {
            let c = samples
                .iter()
                .map(|&(s, e)| w * (-(m - beta_min) * s).exp() / e)
                .fold(0.0, f64::max);
            (c, k)
        })
        .collect();
    share.sort_by(|a, b| a.0.total_cmp(&b.0));
    let budget = 0.5 * (tol - err);
    let mut used = 0.0;
    let mut drop = vec![false; weights.len()];
    for &(c, k) in &share {
        if used + c > budget {
            break;
        }
        used += c;
        drop[k] = true;
    }
    if !drop.iter().any(|d| *d) {
        return None;
    }
    let (w, m): (Vec<f64>, Vec<f64>) = weights
        .iter()
        .zip(rates)
        .zip(&drop)
        .filter(|(_, d)| !**d)
        .map(|((w, m), _)| (*w, *m))
        .unzip();
    let achieved = measured_error(&w, &m, kernel, delta, t_max);
    (achieved <= tol).then_some(ExponentialSum {
        weights: w,
        rates: m,
        achieved_error: achieved,
    })
}

/// Samples of `[δ, T]` on which [`reduce`] weighs the sum (log-spaced).
const REDUCE_SAMPLES: usize = 1024;

/// A sum compressed to fewer exponentials. The terms' own sums overlap (nodes of different
/// terms with nearby rates), so their union is redundant (four fractional terms: 231
/// exponentials, where one term alone needs 59). (One fractional term's own nodes are
/// redundant too — the paper mount at 1e−10 on `[3.2 ms, 100 s]`: 62 nodes, 41 suffice — but
/// compressing them costs 0.15 s per material for ~4 % of a step, so a single term keeps its
/// quadrature.) Scaled by `e^{β_min s}` (rates
/// `ν_k = μ_k − β_min ≥ 0`), the sum is the impulse response `bᵀ e^{−diag(ν) s} b` of a
/// symmetric system with `b_k = √w_k`; its state along the trajectory, weighted for the
/// *relative* error on `[δ, T]`, gives the rows of `G_ik = √(q_i) b_k e^{−ν_k s_i} / R(s_i)`
/// (`q_i = s_i Δln s`, [`REDUCE_SAMPLES`] log-spaced points). The right singular vectors
/// `V_r` of its `r` largest singular values span what matters (proper orthogonal
/// decomposition: for a symmetric system the two Gramians coincide, so this is a time-limited,
/// relatively weighted balanced truncation). The Galerkin projection
/// `A_r = −V_rᵀ diag(ν) V_r`, diagonalised `A_r = −U diag(ν') Uᵀ`, gives `r` rates
/// `ν'_j + β_min`, all within the original ones (eigenvalues of a compression); the weights
/// are then refitted to them by least squares on the relative error ([`refit_weights`]: the
/// projected weights `(Uᵀ V_rᵀ b)_j²` alone miss by 1e−3, the refitted ones reach 1e−11). The
/// smallest `r` (bisection on `[min_rank, n − 1]`) whose sum meets `tol` on the points every
/// sum is measured on and between them (the least squares sees only the former) is kept;
/// `None` when none does (the fit then keeps the sum it had). The least squares floor is near
/// 1e−12 over four decades of `[δ, T]` and near 1e−9 over six (a one-hour horizon at a 1 ms
/// window): there a tolerance of 1e−10 keeps the union.
fn reduce(
    weights: &[f64],
    rates: &[f64],
    kernel: &RelaxationKernel,
    delta: f64,
    t_max: f64,
    tol: f64,
    min_rank: usize,
) -> Option<ExponentialSum> {
    use nalgebra::{DMatrix, DVector, SymmetricEigen};
    let n = weights.len();
    if n < 8 {
        return None;
    }
    let beta_min = kernel
        .terms()
        .iter()
        .map(|t| t.beta)
        .fold(f64::INFINITY, f64::min);
    let nu: Vec<f64> = rates.iter().map(|m| (m - beta_min).max(0.0)).collect();
    let b: Vec<f64> = weights.iter().map(|w| w.max(0.0).sqrt()).collect();
    let ratio = (t_max / delta).ln();
    let dl = ratio / (REDUCE_SAMPLES - 1) as f64;
    let g = DMatrix::from_fn(REDUCE_SAMPLES, n, |i, k| {
        let s = delta * (dl * i as f64).exp();
        (s * dl).sqrt() * b[k] * (-nu[k] * s).exp() / scaled_kernel(kernel, beta_min, s)
    });
    let svd = g.svd(false, true);
    let v_t = svd.v_t?;
    // singular values in decreasing order, with their rows of Vᵀ
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&i, &j| svd.singular_values[j].total_cmp(&svd.singular_values[i]));
    let try_rank = |r: usize| -> Option<ExponentialSum> {
        let vr = DMatrix::from_fn(n, r, |k, j| v_t[(order[j], k)]);
        let a_r = vr.transpose() * DMatrix::from_diagonal(&DVector::from_vec(nu.clone())) * &vr;
        let b_r = vr.transpose() * DVector::from_vec(b.clone());
        let eig = SymmetricEigen::new(a_r);
        let c = eig.eigenvectors.transpose() * b_r;
        let m: Vec<f64> = eig
            .eigenvalues
            .iter()
            .map(|l| l.max(0.0) + beta_min)
            .collect();
        let w0: Vec<f64> = c.iter().map(|x| x * x).collect();
        let w = refit_weights(&m, kernel, delta, t_max, beta_min).unwrap_or(w0);
        // measured on the common points and between them (the refit's least squares sees
        // only the former: between them a low rank can miss by 50× the tolerance)
        let achieved = [0.0, 0.5, std::f64::consts::FRAC_1_SQRT_2]
            .iter()
            .map(|&o| measured_error_at(&w, &m, kernel, delta, t_max, o))
            .fold(0.0, f64::max);
        (achieved <= tol).then_some(ExponentialSum {
            weights: w,
            rates: m,
            achieved_error: achieved,
        })
    };
    // the shortest rank that meets the tolerance, by bisection on [min_rank, n − 1] (from the
    // longest one-term sum: below it the tries cost setup time for little; a larger rank
    // keeps more of the sum, so success is monotone in practice; every sum returned is
    // measured, so a rank where it is not costs only optimality)
    let (mut lo, mut hi) = (min_rank.max(4), n - 1);
    let mut best = None;
    while lo <= hi {
        let mid = (lo + hi) / 2;
        match try_rank(mid) {
            Some(sum) => {
                best = Some(sum);
                hi = mid - 1;
            }
            None => lo = mid + 1,
        }
    }
    best
}

/// Weights of the rates `m` by least squares on the relative error `Σ w_k e^{−m_k s}/R(s) − 1`
/// at `4·`[`REDUCE_SAMPLES`] log-spaced points of `[δ, T]` (SVD, singular values below 1e−15
/// of the largest dropped). The weights may have either sign.
fn refit_weights(
    m: &[f64],
    kernel: &RelaxationKernel,
    delta: f64,
    t_max: f64,
    beta_min: f64,
) -> Option<Vec<f64>> {
    use nalgebra::{DMatrix, DVector};
    let rows = 4 * REDUCE_SAMPLES;
    let ratio = (t_max / delta).ln();
    let s_at = |i: usize| delta * (ratio * i as f64 / (rows - 1) as f64).exp();
    let a = DMatrix::from_fn(rows, m.len(), |i, k| {
        let s = s_at(i);
        (-(m[k] - beta_min) * s).exp() / scaled_kernel(kernel, beta_min, s)
    });
    let y = DVector::from_element(rows, 1.0);
    let svd = a.svd(true, true);
    let x = svd.solve(&y, 1e-15).ok()?;
    Some(x.iter().copied().collect())
}

/// `e^{β_min s} R(s)`.
fn scaled_kernel(kernel: &RelaxationKernel, beta_min: f64, s: f64) -> f64 {
    kernel
        .terms()
        .iter()
        .map(|t| t.a * (-(t.beta - beta_min) * s).exp() * s.powf(t.alpha - 1.0))
        .sum()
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
    measured_error_at(w, rates, kernel, delta, t_max, 0.0)
}

/// [`measured_error`] on the log-spaced points moved by `offset` (a fraction of their
/// spacing): `offset > 0` gives points between those [`refit_weights`] fits on, where a sum
/// fitted by least squares shows what it does between its data.
fn measured_error_at(
    w: &[f64],
    rates: &[f64],
    kernel: &RelaxationKernel,
    delta: f64,
    t_max: f64,
    offset: f64,
) -> f64 {
    let terms = kernel.terms();
    let beta_min = terms.iter().map(|t| t.beta).fold(f64::INFINITY, f64::min);
    let ratio = (t_max / delta).ln();
    let mut worst: f64 = 0.0;
    for i in 0..SAMPLES {
        let s = if i == SAMPLES - 1 {
            t_max
        } else {
            delta * (ratio * (i as f64 + offset) / (SAMPLES - 1) as f64).exp()
        };
        let approx: f64 = w
            .iter()
            .zip(rates)
            .map(|(w, m)| w * (-(m - beta_min) * s).exp())
            .sum();
        let exact = scaled_kernel(kernel, beta_min, s);
        worst = worst.max((approx - exact).abs() / exact);
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::KernelTerm;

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
        assert!(
            soe.len() <= 150 * kernel.terms().len(),
            "{} terms",
            soe.len()
        );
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

    /// A kernel of several terms gets one sum: within the tolerance against the whole kernel
    /// on points off the fitting samples, and no longer than the terms' own sums together.
    #[test]
    fn several_terms_share_one_sum() {
        let kernels = [
            vec![
                (0.004, 0.1, 0.05),
                (0.1, 0.3, 5.0),
                (2.0, 0.6, 50.0),
                (20.0, 1.0, 500.0),
            ],
            vec![
                (0.002, 0.1, 0.05),
                (0.003, 0.2, 0.5),
                (0.01, 0.3, 5.0),
                (0.02, 0.5, 20.0),
            ],
            vec![(0.003, 0.1, 0.05), (0.003, 0.1, 0.06)],
        ];
        for terms in kernels {
            let k = RelaxationKernel::from_terms(
                terms
                    .iter()
                    .map(|&(a, alpha, beta)| KernelTerm { a, alpha, beta })
                    .collect(),
            )
            .unwrap();
            for &(delta, t_max) in &[(3.2e-3, 40.0), (3.2e-3, 3600.0)] {
                for &tol in &[1e-10, 1e-6] {
                    let union: usize = k
                        .terms()
                        .iter()
                        .map(|t| single_term_count(&[*t], delta, t_max, tol))
                        .sum();
                    let one = single_term_count(k.terms(), delta, t_max, tol);
                    let (n, e) = check(k, delta, t_max, tol);
                    println!("{terms:?} δ={delta} T={t_max} tol={tol:e}: {n} exponentials (longest term alone {one}, the terms' own sums together {union}), error {e:.2e}");
                    assert!(n <= union, "{n} exponentials, more than the terms' {union}");
                    // compressed (reduce): about as long as the longest term's own sum, so a
                    // step costs about what a one-term material's does (issue 20: ≤ 1.3×)
                    // over the four decades of a 40 s horizon (over six, at 1e-10, the least
                    // squares floor of 1e-9 keeps the union: reduce's docs)
                    let fractional = k.terms().iter().filter(|t| t.alpha < 1.0).count();
                    let extra = k.terms().len() - fractional;
                    if t_max <= 40.0 || tol >= 1e-6 {
                        assert!(
                            n as f64 <= 1.3 * (one + extra) as f64,
                            "{n} exponentials, more than 1.3 × {one} (+ {extra} exponential terms)"
                        );
                    }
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
