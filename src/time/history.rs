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
//!   `φ_a(z) = ∫₀¹ e^{−zu}(1−u) du`, `φ_b(z) = ∫₀¹ e^{−zu} u du` (the quadrature lives with
//!   the kernel: [`crate::kernel::soe::ExponentialSum::tail_coefficients`]). Since `R > 0` and the sum has relative error ≤ tol on `[δ, T]`, the tail error
//!   is at most `tol ∫_δ^t R |y|`.
//!   The window is [`DEFAULT_WINDOW`] = 32 steps: the local sum then costs about as much as the
//!   ≈ 60–75 exponentials, and a longer window saves only ~2 terms per doubling. Memory is
//!   `2 (n0 + 1) r` values for the (mirrored) ring buffer plus `3K + K r` for the K exponentials, all
//!   allocated at construction; `push` and `integral_without_newest` never allocate.
//!   The fit horizon is `T = (horizon_steps + 1) h`; beyond it the tail accuracy is not
//!   guaranteed (the merged slowest exponential drifts as `(λ_c s)²`).

use crate::kernel::soe::{ExponentialSum, FitError};
use crate::kernel::weights::ProductWeights;
use crate::kernel::RelaxationKernel;
pub use crate::settings::HistoryMethod;
use crate::settings::{TimeStep, Tolerance};
use crate::simd::Kernels;

/// Default local window of [`FastHistory`], in steps.
pub const DEFAULT_WINDOW: usize = 32;

/// Why a history could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum HistoryError {
    /// The fast history's local window is empty.
    #[error("fast history window must be at least one step")]
    Window,
    /// The sum of exponentials of the tail could not be fitted.
    #[error(transparent)]
    Fit(#[from] FitError),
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
    pub fn new(kernel: &RelaxationKernel, h: TimeStep, dim: usize, horizon_steps: usize) -> Self {
        let h = h.get();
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
    /// Mirrored ring of the last `n0 + 1` values, coordinate-major: `y_m[d]` is stored at
    /// `d·2c + (m mod c)` and again at `d·2c + (m mod c) + c` (c = n0 + 1), so the window is
    /// always one contiguous slice per coordinate.
    ring: Vec<f64>,
    /// Window weights in slice order: `local_rev[i] = local[n0 − i]`.
    local_rev: Vec<f64>,
    /// The inner-loop kernels (vector or portable, [`crate::simd`]).
    kernels: Kernels,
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
        h: TimeStep,
        dim: usize,
        tolerance: Tolerance,
        horizon_steps: usize,
    ) -> Result<Self, HistoryError> {
        Self::with_window(kernel, h, dim, tolerance, horizon_steps, DEFAULT_WINDOW)
    }

    /// Fast history with a local window of `n0 ≥ 1` steps.
    pub fn with_window(
        kernel: &RelaxationKernel,
        h: TimeStep,
        dim: usize,
        tolerance: Tolerance,
        horizon_steps: usize,
        n0: usize,
    ) -> Result<Self, HistoryError> {
        if n0 == 0 {
            return Err(HistoryError::Window);
        }
        let h = h.get();
        let w = ProductWeights::new(kernel, h, n0);
        // L_0 unused, L_j = a_j + b_{j−1} (1 ≤ j < n0), L_{n0} = b_{n0−1}
        let mut local: Vec<f64> = std::iter::once(0.0)
            .chain((1..n0).map(|j| w.a[j] + w.b[j - 1]))
            .collect();
        local.push(w.b[n0 - 1]);
        let local_rev: Vec<f64> = (0..n0).map(|i| local[n0 - i]).collect();
        let delta = n0 as f64 * h;
        let t_max = ((horizon_steps + 1) as f64 * h).max(2.0 * delta);
        let soe = ExponentialSum::fit(kernel, delta, t_max, tolerance)?;
        let terms = soe.len();
        let tail = soe.tail_coefficients(h, n0);
        Ok(FastHistory {
            dim,
            n0,
            a: w.a,
            b: w.b,
            ring: vec![0.0; 2 * (n0 + 1) * dim],
            local_rev,
            kernels: Kernels::detect(),
            terms,
            decay: tail.decay,
            ca: tail.ca,
            cb: tail.cb,
            state: vec![0.0; terms * dim],
            tail_sum: vec![0.0; dim],
            count: 0,
            kernel_error: soe.achieved_error,
        })
    }

    /// `y_m[d]` (m within the last n0 + 1 values).
    fn value(&self, m: usize, d: usize) -> f64 {
        let c = self.n0 + 1;
        self.ring[d * 2 * c + m % c]
    }

    /// Append `y_n`, updating the exponential tail if an interval left the window.
    pub fn push(&mut self, y: &[f64]) {
        assert_eq!(y.len(), self.dim);
        let n = self.count;
        let c = self.n0 + 1;
        let s = n % c;
        for (d, v) in y.iter().enumerate() {
            self.ring[d * 2 * c + s] = *v;
            self.ring[d * 2 * c + s + c] = *v;
        }
        self.count += 1;
        if n >= self.n0 {
            let kt = self.terms;
            for d in 0..self.dim {
                let (yn, yo) = (self.value(n + 1 - self.n0, d), self.value(n - self.n0, d));
                let st = &mut self.state[d * kt..(d + 1) * kt];
                self.tail_sum[d] =
                    self.kernels
                        .tail_update(st, &self.decay, &self.ca, &self.cb, yn, yo);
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
            for (d, o) in out.iter_mut().enumerate() {
                let mut acc = self.b[n] * self.value(0, d);
                for j in 1..=n {
                    acc += (self.a[j] + self.b[j - 1]) * self.value(n + 1 - j, d);
                }
                *o = acc;
            }
            return;
        }
        // y_{n+1−n0} … y_n are contiguous in the upper copy, ending at (n mod c) + c
        let c = self.n0 + 1;
        let start = n % c + c + 1 - self.n0;
        for (d, o) in out.iter_mut().enumerate() {
            let base = d * 2 * c + start;
            *o = self
                .kernels
                .dot(&self.local_rev, &self.ring[base..base + self.n0])
                + self.tail_sum[d];
        }
    }

    /// `W_0 = a_0`.
    pub fn newest_weight(&self) -> f64 {
        self.a[0]
    }

    /// The same history running the given inner-loop kernels (tests compare the paths).
    #[cfg(test)]
    pub(crate) fn with_kernels(mut self, kernels: Kernels) -> Self {
        self.kernels = kernels;
        self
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
        h: TimeStep,
        dim: usize,
        method: HistoryMethod,
        horizon_steps: usize,
    ) -> Result<Self, HistoryError> {
        match method {
            HistoryMethod::Direct => Ok(MaterialHistory::Direct(DirectHistory::new(
                kernel,
                h,
                dim,
                horizon_steps,
            ))),
            HistoryMethod::Fast(tolerance) => Ok(MaterialHistory::Fast(FastHistory::new(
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

    /// The fast history run with the vector kernels and with the portable ones gives the same
    /// memory integrals to round-off, step after step (whatever path detection would pick).
    #[test]
    fn vector_and_portable_fast_histories_agree() {
        let Some(vector) = Kernels::vector() else {
            eprintln!("SKIPPED: this processor has no AVX2+FMA, only the portable path exists");
            return;
        };
        let kernel = RelaxationKernel::RzhanitsynKoltunov {
            a: 0.01,
            alpha: 0.1,
            beta: 0.05,
        };
        let h = TimeStep::new(1e-4).unwrap();
        let (dim, steps) = (3, 3000);
        let make = |k| {
            FastHistory::new(&kernel, h, dim, Tolerance::DEFAULT, steps)
                .unwrap()
                .with_kernels(k)
        };
        let (mut v, mut p) = (make(vector), make(Kernels::PORTABLE));
        let (mut iv, mut ip) = (vec![0.0; dim], vec![0.0; dim]);
        let mut worst: f64 = 0.0;
        for n in 0..steps {
            let t = n as f64 * 1e-4;
            let y: Vec<f64> = (0..dim)
                .map(|d| {
                    (2.0 * std::f64::consts::PI * (50.0 + d as f64) * t).sin() + 0.1 * d as f64
                })
                .collect();
            v.push(&y);
            p.push(&y);
            v.integral_without_newest(&mut iv);
            p.integral_without_newest(&mut ip);
            // Σ_j |W_j| |y| ≤ ∫R · max|y| ≤ 1.3 (∫R < 1, |y| ≤ 1.2): the scale of the sums
            for (a, b) in iv.iter().zip(&ip) {
                worst = worst.max((a - b).abs());
            }
        }
        // each step rounds every tail state once more (fused or not) and the slowest states
        // barely decay, so the difference may grow by ε of the scale per step at worst
        assert!(vector.is_vector());
        let bound = (steps + 100) as f64 * f64::EPSILON * 1.3;
        assert!(worst <= bound, "paths differ by {worst:e} > {bound:e}");
        println!("vector vs portable fast history over {steps} steps: {worst:e}");
    }
}
