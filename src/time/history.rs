//! Memory histories of hereditary materials in reduced coordinates (SPEC §3).
//!
//! A material keeps the history of a vector `y ∈ R^r` sampled at `t_m = m h`. After
//! `push`ing `y_0 … y_n`, the integrator needs for step `n+1` the product-trapezoidal memory
//! integral (see [`crate::kernel::weights`])
//!
//! `I_{n+1} = ∫₀^{t_{n+1}} R(t_{n+1}−τ) y(τ) dτ = Σ_{j=0}^{n+1} W_j y_{n+1−j}`,
//! `W_0 = a_0`, `W_j = a_j + b_{j−1}` (1 ≤ j ≤ n), `W_{n+1} = b_n`,
//!
//! split into the part known before the step, `integral_without_newest = Σ_{j≥1} W_j y_{n+1−j}`,
//! and `newest_weight() = W_0 = a_0`, which the integrator puts into its effective stiffness.
//!
//! * [`DirectHistory`] stores every `y` and evaluates the full sum (O(N) per step): the reference.
//! * [`FastHistory`] keeps the exact weights on the last `n0` intervals (`s < δ = n0 h`) and
//!   replaces `R` on `[δ, t]` by a sum of exponentials `Σ_k w_k e^{−μ_k s}`
//!   ([`crate::kernel::soe`]). The tail
//!   `T_k(n+1) = Σ_{j=n0}^{n} ∫_{jh}^{(j+1)h} w_k e^{−μ_k s} y_lin(t_{n+1}−s) ds`
//!   obeys, with `z_k = μ_k h`, the exact recursion (the linear interpolant is integrated exactly)
//!
//!   `T_k(n+1) = e^{−z_k} T_k(n) + c^a_k y_{n+1−n0} + c^b_k y_{n−n0}`,
//!   `c^a_k = w_k h e^{−z_k n0} φ_a(z_k)`, `c^b_k = w_k h e^{−z_k n0} φ_b(z_k)`,
//!
//!   `φ_a(z) = ∫₀¹ e^{−zu}(1−u) du = (z − 1 + e^{−z})/z²`,
//!   `φ_b(z) = ∫₀¹ e^{−zu} u du = (1 − (1+z) e^{−z})/z²`
//!   (Taylor series `Σ (−z)ⁿ/(n!(n+1)(n+2))`, `Σ (−z)ⁿ/(n!(n+2))` for `z < 1`, `expm1` forms
//!   otherwise). Since `R > 0` and the sum has relative error ≤ tol on `[δ, T]`, the tail error
//!   is at most `tol ∫_δ^t R |y|`.
//!   The window is [`DEFAULT_WINDOW`] = 32 steps: the local sum then costs about as much as the
//!   ≈ 60–75 exponentials, and a longer window saves only ~2 terms per doubling. Memory is
//!   `(n0 + 1) r` values for the ring buffer plus `3K + K r` for the K exponentials, all
//!   allocated at construction; `push` and `integral_without_newest` never allocate.
//!   The fit horizon is `T = (horizon_steps + 1) h`; beyond it the tail accuracy is not
//!   guaranteed (the merged slowest exponential drifts as `(λ_c s)²`).

use crate::kernel::soe::ExponentialSum;
use crate::kernel::weights::ProductWeights;
use crate::kernel::RelaxationKernel;

/// Default local window of [`FastHistory`], in steps.
pub const DEFAULT_WINDOW: usize = 32;

/// Which history evaluation to use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HistoryMethod {
    /// Full sum over all past steps.
    Direct,
    /// Local exact window plus sum-of-exponentials tail with the given relative tolerance.
    Fast {
        /// Relative error of the kernel approximation on the tail (default 1e−10).
        tolerance: f64,
    },
}

/// `φ_a(z) = ∫₀¹ e^{−zu}(1−u) du`, `φ_b(z) = ∫₀¹ e^{−zu} u du`, stable for all `z ≥ 0`.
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

/// Full-sum history (the reference).
#[derive(Debug, Clone)]
pub struct DirectHistory {
    kernel: RelaxationKernel,
    h: f64,
    dim: usize,
    weights: ProductWeights,
    /// `W_j = a_j + b_{j−1}` for `j ≥ 1` (index j; entry 0 unused).
    node: Vec<f64>,
    values: Vec<f64>,
    count: usize,
}

impl DirectHistory {
    /// History of a `dim`-vector with step `h`; weights are precomputed for `horizon_steps`.
    pub fn new(kernel: &RelaxationKernel, h: f64, dim: usize, horizon_steps: usize) -> Self {
        let mut d = DirectHistory {
            kernel: *kernel,
            h,
            dim,
            weights: ProductWeights::new(kernel, h, 1),
            node: vec![0.0],
            values: Vec::with_capacity((horizon_steps + 1) * dim),
            count: 0,
        };
        d.ensure_intervals(horizon_steps + 1);
        d
    }

    fn ensure_intervals(&mut self, count: usize) {
        if self.weights.len() >= count {
            return;
        }
        self.weights.extend_to(&self.kernel, self.h, count);
        for j in self.node.len()..count {
            self.node.push(self.weights.a[j] + self.weights.b[j - 1]);
        }
    }

    /// Append `y_n`.
    pub fn push(&mut self, y: &[f64]) {
        assert_eq!(y.len(), self.dim);
        self.values.extend_from_slice(y);
        self.count += 1;
    }

    /// `Σ_{j=1}^{n+1} W_j y_{n+1−j}` after `y_0 … y_n` were pushed (zero if none).
    pub fn integral_without_newest(&mut self, out: &mut [f64]) {
        assert_eq!(out.len(), self.dim);
        out.fill(0.0);
        if self.count == 0 {
            return;
        }
        let n = self.count - 1;
        self.ensure_intervals(n + 1);
        let dim = self.dim;
        for j in 1..=n {
            let w = self.node[j];
            let y = &self.values[(n + 1 - j) * dim..(n + 2 - j) * dim];
            for (o, v) in out.iter_mut().zip(y) {
                *o += w * v;
            }
        }
        let w = self.weights.b[n];
        for (o, v) in out.iter_mut().zip(&self.values[..dim]) {
            *o += w * v;
        }
    }

    /// `W_0 = a_0`.
    pub fn newest_weight(&self) -> f64 {
        self.weights.a[0]
    }

    /// Number of values pushed.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether nothing was pushed.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
}

/// Local window plus sum-of-exponentials tail.
#[derive(Debug, Clone)]
pub struct FastHistory {
    dim: usize,
    n0: usize,
    /// `a_j`, `b_j`, `j < n0`.
    a: Vec<f64>,
    b: Vec<f64>,
    /// `L_j = a_j + b_{j−1}` (1 ≤ j < n0), `L_{n0} = b_{n0−1}` (index j; entry 0 unused).
    local: Vec<f64>,
    /// Ring buffer of the last `n0 + 1` values, `y_m` in slot `m mod (n0+1)`.
    ring: Vec<f64>,
    terms: usize,
    decay: Vec<f64>,
    ca: Vec<f64>,
    cb: Vec<f64>,
    /// Tail state, terms-contiguous per coordinate: `state[d·K + k]`.
    state: Vec<f64>,
    /// `Σ_k state[d·K + k]`, kept up to date by `push`.
    tail_sum: Vec<f64>,
    count: usize,
    kernel_error: f64,
}

impl FastHistory {
    /// Fast history with the default window.
    pub fn new(
        kernel: &RelaxationKernel,
        h: f64,
        dim: usize,
        tolerance: f64,
        horizon_steps: usize,
    ) -> Result<Self, String> {
        Self::with_window(kernel, h, dim, tolerance, horizon_steps, DEFAULT_WINDOW)
    }

    /// Fast history with a local window of `n0 ≥ 1` steps.
    pub fn with_window(
        kernel: &RelaxationKernel,
        h: f64,
        dim: usize,
        tolerance: f64,
        horizon_steps: usize,
        n0: usize,
    ) -> Result<Self, String> {
        if n0 == 0 {
            return Err("fast history window must be at least one step".into());
        }
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("time step must be positive, got {h}"));
        }
        let w = ProductWeights::new(kernel, h, n0);
        // L_0 unused, L_j = a_j + b_{j−1} (1 ≤ j < n0), L_{n0} = b_{n0−1}
        let mut local: Vec<f64> = std::iter::once(0.0)
            .chain((1..n0).map(|j| w.a[j] + w.b[j - 1]))
            .collect();
        local.push(w.b[n0 - 1]);
        let delta = n0 as f64 * h;
        let t_max = ((horizon_steps + 1) as f64 * h).max(2.0 * delta);
        let soe = ExponentialSum::fit(kernel, delta, t_max, tolerance)?;
        let terms = soe.len();
        let (mut decay, mut ca, mut cb) = (vec![0.0; terms], vec![0.0; terms], vec![0.0; terms]);
        for k in 0..terms {
            let z = soe.rates[k] * h;
            let (pa, pb) = linear_exponential_integrals(z);
            let c = soe.weights[k] * h * (-z * n0 as f64).exp();
            decay[k] = (-z).exp();
            ca[k] = c * pa;
            cb[k] = c * pb;
        }
        Ok(FastHistory {
            dim,
            n0,
            a: w.a,
            b: w.b,
            local,
            ring: vec![0.0; (n0 + 1) * dim],
            terms,
            decay,
            ca,
            cb,
            state: vec![0.0; terms * dim],
            tail_sum: vec![0.0; dim],
            count: 0,
            kernel_error: soe.achieved_error,
        })
    }

    fn slot(&self, m: usize) -> &[f64] {
        let s = m % (self.n0 + 1);
        &self.ring[s * self.dim..(s + 1) * self.dim]
    }

    /// Append `y_n`, updating the exponential tail if an interval left the window.
    pub fn push(&mut self, y: &[f64]) {
        assert_eq!(y.len(), self.dim);
        let n = self.count;
        let s = n % (self.n0 + 1);
        self.ring[s * self.dim..(s + 1) * self.dim].copy_from_slice(y);
        self.count += 1;
        if n >= self.n0 {
            let (dim, kt, cap) = (self.dim, self.terms, self.n0 + 1);
            let newer = ((n + 1 - self.n0) % cap) * dim;
            let older = ((n - self.n0) % cap) * dim;
            for d in 0..dim {
                let (yn, yo) = (self.ring[newer + d], self.ring[older + d]);
                let st = &mut self.state[d * kt..(d + 1) * kt];
                // update and sum in one pass, four independent accumulators
                let mut acc = [0.0f64; 4];
                let mut st4 = st.chunks_exact_mut(4);
                let mut g4 = self.decay.chunks_exact(4);
                let mut a4 = self.ca.chunks_exact(4);
                let mut b4 = self.cb.chunks_exact(4);
                for (((t, g), ca), cb) in (&mut st4).zip(&mut g4).zip(&mut a4).zip(&mut b4) {
                    for i in 0..4 {
                        t[i] = g[i] * t[i] + ca[i] * yn + cb[i] * yo;
                        acc[i] += t[i];
                    }
                }
                let mut sum = (acc[0] + acc[1]) + (acc[2] + acc[3]);
                let rest = st4
                    .into_remainder()
                    .iter_mut()
                    .zip(g4.remainder())
                    .zip(a4.remainder())
                    .zip(b4.remainder());
                for (((t, g), ca), cb) in rest {
                    *t = g * *t + ca * yn + cb * yo;
                    sum += *t;
                }
                self.tail_sum[d] = sum;
            }
        }
    }

    /// `Σ_{j=1}^{n+1} W_j y_{n+1−j}` after `y_0 … y_n` were pushed (zero if none).
    pub fn integral_without_newest(&self, out: &mut [f64]) {
        assert_eq!(out.len(), self.dim);
        out.fill(0.0);
        if self.count == 0 {
            return;
        }
        let n = self.count - 1;
        if n < self.n0 {
            // start-up: all intervals local, y_0 carries the end weight b_n
            for j in 1..=n {
                let w = self.a[j] + self.b[j - 1];
                for (o, v) in out.iter_mut().zip(self.slot(n + 1 - j)) {
                    *o += w * v;
                }
            }
            let w = self.b[n];
            for (o, v) in out.iter_mut().zip(self.slot(0)) {
                *o += w * v;
            }
            return;
        }
        // walk the ring backwards from y_n without a modulo per entry
        let (dim, cap) = (self.dim, self.n0 + 1);
        let mut slot = n % cap;
        for &w in &self.local[1..=self.n0] {
            let v = &self.ring[slot * dim..(slot + 1) * dim];
            for (o, v) in out.iter_mut().zip(v) {
                *o += w * v;
            }
            slot = if slot == 0 { cap - 1 } else { slot - 1 };
        }
        for (o, t) in out.iter_mut().zip(&self.tail_sum) {
            *o += t;
        }
    }

    /// `W_0 = a_0`.
    pub fn newest_weight(&self) -> f64 {
        self.a[0]
    }

    /// Number of exponentials in the tail.
    pub fn terms(&self) -> usize {
        self.terms
    }

    /// Local window in steps.
    pub fn window(&self) -> usize {
        self.n0
    }

    /// Achieved relative error of the sum of exponentials on `[δ, T]`.
    pub fn kernel_error(&self) -> f64 {
        self.kernel_error
    }

    /// Number of values pushed.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether nothing was pushed.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
}

/// The history of one hereditary material, by either method (static dispatch).
#[derive(Debug, Clone)]
pub enum MaterialHistory {
    /// Full sum.
    Direct(DirectHistory),
    /// Window plus exponential tail.
    Fast(FastHistory),
}

impl MaterialHistory {
    /// A history of a `dim`-vector with step `h`, sized for `horizon_steps` steps.
    pub fn new(
        kernel: &RelaxationKernel,
        h: f64,
        dim: usize,
        method: HistoryMethod,
        horizon_steps: usize,
    ) -> Result<Self, String> {
        match method {
            HistoryMethod::Direct => {
                if !(h > 0.0 && h.is_finite()) {
                    return Err(format!("time step must be positive, got {h}"));
                }
                Ok(MaterialHistory::Direct(DirectHistory::new(
                    kernel,
                    h,
                    dim,
                    horizon_steps,
                )))
            }
            HistoryMethod::Fast { tolerance } => Ok(MaterialHistory::Fast(FastHistory::new(
                kernel,
                h,
                dim,
                tolerance,
                horizon_steps,
            )?)),
        }
    }

    /// Append the newest value.
    pub fn push(&mut self, y: &[f64]) {
        match self {
            MaterialHistory::Direct(d) => d.push(y),
            MaterialHistory::Fast(f) => f.push(y),
        }
    }

    /// The memory integral of the next step without its newest term.
    pub fn integral_without_newest(&mut self, out: &mut [f64]) {
        match self {
            MaterialHistory::Direct(d) => d.integral_without_newest(out),
            MaterialHistory::Fast(f) => f.integral_without_newest(out),
        }
    }

    /// Weight `W_0 = a_0` of the newest value.
    pub fn newest_weight(&self) -> f64 {
        match self {
            MaterialHistory::Direct(d) => d.newest_weight(),
            MaterialHistory::Fast(f) => f.newest_weight(),
        }
    }

    /// Number of exponentials (0 for direct).
    pub fn terms(&self) -> usize {
        match self {
            MaterialHistory::Direct(_) => 0,
            MaterialHistory::Fast(f) => f.terms(),
        }
    }

    /// Achieved relative error of the kernel approximation (0 for direct).
    pub fn kernel_error(&self) -> f64 {
        match self {
            MaterialHistory::Direct(_) => 0.0,
            MaterialHistory::Fast(f) => f.kernel_error(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
