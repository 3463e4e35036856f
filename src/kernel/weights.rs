//! Product-trapezoidal weights of the relaxation kernel (SPEC §3).
//!
//! The memory integral at `t_n = n h` with `y` interpolated piecewise linearly on the grid is
//!
//! `I_n = ∫₀^{t_n} R(s) y(t_n − s) ds = Σ_{j=0}^{n−1} [a_j y_{n−j} + b_j y_{n−j−1}]`,
//!
//! with, on the interval `s ∈ [jh, (j+1)h]`,
//!
//! * `a_j = ∫ R(s) ((j+1)h − s)/h ds` (weight of the newer point `y_{n−j}`),
//! * `b_j = ∫ R(s) (s − jh)/h ds` (weight of the older point `y_{n−j−1}`).
//!
//! Node weights: `W_0 = a_0`, `W_j = a_j + b_{j−1}` (`1 ≤ j ≤ n−1`), `W_n = b_{n−1}`.
//!
//! For `R(s) = A e^{−βs} s^{α−1}`, with `s = h (j + u)`, `u ∈ [0, 1]` and `x = βh`:
//!
//! `a_j = A h^α e^{−xj} ∫₀¹ e^{−xu} (j+u)^{α−1} (1−u) du`,
//! `b_j = A h^α e^{−xj} ∫₀¹ e^{−xu} (j+u)^{α−1} u du`.
//!
//! * `j = 0` (weakly singular): positive-term series from
//!   `∫₀¹ e^{−xu} u^{c−1} du = e^{−x} Σ_{n≥0} xⁿ / (c)_{n+1}` (`(c)_k` the rising factorial):
//!   `a_0 = A h^α e^{−x} Σ_n (n+1) xⁿ / (α)_{n+2}` and `b_0 = A h^α e^{−x} Σ_n xⁿ / (α+1)_{n+1}`.
//!   Every term is positive, so there is no cancellation at any `x` (the difference
//!   `1/(α)_{n+1} − 1/(α+1)_{n+1} = (n+1)/(α)_{n+2}` is taken analytically). For `x > 600`
//!   (where the partial products would overflow, and the ≈ x terms that matter cost O(x)) the
//!   incomplete gamma functions are complete to the double, `Γ(c, x) < x^{c−1} e^{−x}`:
//!   `a_0 = A h^α Γ(α) x^{−α} (1 − α/x)`, `b_0 = A h^α α Γ(α) x^{−α−1}`. (Summed in logarithms,
//!   as before, the series lost `≈ x ε` and, cut at 100 000 terms, half its value past
//!   `x ≈ 1e5`.)
//! * `j ≥ 1`: the integrand is analytic on `[0, 1]` (branch point at `u = −j`), so Gauss–Legendre
//!   with the linear factor inside converges geometrically; with 20 points the error at `j = 1`
//!   is below `(3+√8)^{−40} ≈ 1e−31` times the integrand scale. For `x > 4` the unit interval is
//!   split into `⌈x/4⌉` panels so that `e^{−xu}` is resolved. The moments are never
//!   differenced, so the weights keep full relative accuracy for large `j` (tested to `j = 10⁶`).
//!
//! The weights are linear in `R`: a kernel of several terms has, on every interval, the sum
//! of its terms' weights, each computed as above (exact against that term's own weak
//! singularity `s^{αᵢ−1}`). The elastic kernel has all weights zero.

use super::special::{gamma, gauss_legendre};
use super::{KernelTerm, RelaxationKernel};

/// Number of Gauss–Legendre points per panel for `j ≥ 1`.
const GL_POINTS: usize = 20;

/// Gauss–Legendre rule mapped to `[0, 1]`, reused across intervals.
#[derive(Debug, Clone)]
struct UnitRule {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl UnitRule {
    fn new() -> Self {
        let (x, w) = gauss_legendre(GL_POINTS);
        UnitRule {
            nodes: x.iter().map(|x| 0.5 * (x + 1.0)).collect(),
            weights: w.iter().map(|w| 0.5 * w).collect(),
        }
    }
}

/// `(Σ_n (n+1) xⁿ/(α)_{n+2}, Σ_n xⁿ/(α+1)_{n+1})`, each multiplied by `e^{−x}`:
/// the integrals `∫₀¹ e^{−xu} u^{α−1} (1−u) du` and `∫₀¹ e^{−xu} u^{α} du`.
fn first_interval_integrals(alpha: f64, x: f64) -> (f64, f64) {
    let max_terms = 100_000;
    if x <= 600.0 {
        // term_a(n) = (n+1) xⁿ/(α)_{n+2}, term_b(n) = xⁿ/(α+1)_{n+1}
        let mut pa = 1.0 / (alpha * (alpha + 1.0)); // xⁿ/(α)_{n+2} at n = 0
        let mut pb = 1.0 / (alpha + 1.0);
        let (mut sa, mut sb) = (pa, pb);
        for n in 1..max_terms {
            let nf = n as f64;
            pa *= x / (alpha + nf + 1.0);
            pb *= x / (alpha + nf + 1.0);
            let ta = (nf + 1.0) * pa;
            sa += ta;
            sb += pb;
            if ta <= 1e-17 * sa && pb <= 1e-17 * sb && nf > x {
                break;
            }
        }
        let e = (-x).exp();
        (e * sa, e * sb)
    } else {
        // ∫₀¹ e^{−xu} u^{c−1} du = x^{−c} (Γ(c) − Γ(c, x)) with 0 < Γ(c, x) < x^{c−1} e^{−x},
        // below e^{−590} of Γ(c) here (c ≤ 2): the complete gamma function, to the double
        let g = gamma(alpha);
        let xa = x.powf(-alpha);
        (g * xa * (1.0 - alpha / x), alpha * g * xa / x)
    }
}

/// `(∫₀¹ e^{−xu}(j+u)^{α−1}(1−u) du, ∫₀¹ e^{−xu}(j+u)^{α−1} u du)` for `j ≥ 1` by composite
/// Gauss–Legendre.
fn later_interval_integrals(rule: &UnitRule, alpha: f64, x: f64, j: usize) -> (f64, f64) {
    let panels = if x > 4.0 {
        (x / 4.0).ceil().min(1e5) as usize
    } else {
        1
    };
    let jf = j as f64;
    let width = 1.0 / panels as f64;
    let (mut sa, mut sb) = (0.0, 0.0);
    for p in 0..panels {
        let u0 = p as f64 * width;
        for (v, w) in rule.nodes.iter().zip(&rule.weights) {
            let u = u0 + width * v;
            let f = w * width * (-x * u).exp() * (jf + u).powf(alpha - 1.0);
            sa += f * (1.0 - u);
            sb += f * u;
        }
    }
    (sa, sb)
}

fn interval_weights_with(
    rule: &UnitRule,
    kernel: &RelaxationKernel,
    h: f64,
    j: usize,
) -> (f64, f64) {
    let (mut sa, mut sb) = (0.0, 0.0);
    for t in kernel.terms() {
        let (a, b) = term_interval_weights(rule, t, h, j);
        sa += a;
        sb += b;
    }
    (sa, sb)
}

/// `(a_j, b_j)` of one term `A e^{−βs} s^{α−1}`.
fn term_interval_weights(rule: &UnitRule, term: &KernelTerm, h: f64, j: usize) -> (f64, f64) {
    let KernelTerm { a, alpha, beta } = *term;
    let x = beta * h;
    let scale = a * h.powf(alpha);
    if j == 0 {
        let (ia, ib) = first_interval_integrals(alpha, x);
        (scale * ia, scale * ib)
    } else {
        let (ia, ib) = later_interval_integrals(rule, alpha, x, j);
        let e = (-x * j as f64).exp();
        (scale * e * ia, scale * e * ib)
    }
}

/// The interval weights `(a_j, b_j)` of interval `j` (`s ∈ [jh, (j+1)h]`).
pub fn interval_weights(kernel: &RelaxationKernel, h: f64, j: usize) -> (f64, f64) {
    interval_weights_with(&UnitRule::new(), kernel, h, j)
}

/// Interval weights `a_j`, `b_j` for `j = 0 … count−1`.
#[derive(Debug, Clone, PartialEq)]
pub struct ProductWeights {
    /// `a_j`: weight of the newer end `y_{n−j}` of interval j.
    pub a: Vec<f64>,
    /// `b_j`: weight of the older end `y_{n−j−1}` of interval j.
    pub b: Vec<f64>,
}

impl ProductWeights {
    /// Weights of the first `count` intervals.
    pub fn new(kernel: &RelaxationKernel, h: f64, count: usize) -> Self {
        let mut w = ProductWeights {
            a: Vec::with_capacity(count),
            b: Vec::with_capacity(count),
        };
        w.extend_to(kernel, h, count);
        w
    }

    /// Append weights until `count` intervals are present (no-op if already there).
    pub fn extend_to(&mut self, kernel: &RelaxationKernel, h: f64, count: usize) {
        let rule = UnitRule::new();
        for j in self.a.len()..count {
            let (aj, bj) = interval_weights_with(&rule, kernel, h, j);
            self.a.push(aj);
            self.b.push(bj);
        }
    }

    /// Number of intervals held.
    pub fn len(&self) -> usize {
        self.a.len()
    }

    /// Whether no interval is held.
    pub fn is_empty(&self) -> bool {
        self.a.is_empty()
    }

    /// Node weight `W_j` of the sum for step `n` (`0 ≤ j ≤ n`, `n ≤ len()`).
    pub fn node_weight(&self, j: usize, n: usize) -> f64 {
        assert!(j <= n && n <= self.a.len() && n >= 1);
        let aj = if j < n { self.a[j] } else { 0.0 };
        let bj = if j >= 1 { self.b[j - 1] } else { 0.0 };
        aj + bj
    }
}
