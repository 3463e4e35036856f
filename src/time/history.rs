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
//! # Weights and state
//!
//! A history is two things (SPEC §9: the state is separate from the solver): the immutable
//! weights ([`DirectHistory`], [`FastHistory`], [`MaterialHistory`]: built once from the
//! kernel and the step) and the values that evolve as the run goes ([`DirectState`],
//! [`FastState`], [`HistoryState`]: started by `start`, advanced by `push`). The state is
//! `serde`-serialisable and holds every number the next `push` and `integral_without_newest`
//! read, so a history continued from a deserialised state gives bit for bit the sums of one
//! that was never interrupted.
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
//!   The window is [`DEFAULT_WINDOW`] = 16 steps: halving it adds only ~2 exponentials (the
//!   sum covers one more octave of `[δ, T]`), which the padding to eight terms often absorbs
//!   (paper case, 1e6 steps at 1e−10: 62 → 64 terms, both 64 padded), while the window's dot
//!   per coordinate halves; the bare step against a memoryless one went from 2.83× at 32 steps
//!   to 2.57× at 16 (BENCHMARKS.md, "Current figures"). Memory is
//!   `2 (n0 + 1) r` values for the (mirrored) ring buffer plus `5K + K r` for the K exponentials, all
//!   allocated by `new` and `start`; `push` and `integral_without_newest` never allocate.
//!   The fit horizon is `T = (horizon_steps + 1) h`; beyond it the tail accuracy is not
//!   guaranteed (the merged slowest exponential drifts as `(λ_c s)²`).
//!
//! # The tail's push
//!
//! The recursion above costs three multiply-adds and a sum per term and coordinate. It is run
//! in an equivalent form of two: with `v_m = y_{m−n0}` (the value an interval leaving the
//! window ends on), `S_k(n) = T_k(n) − c^a_k v_{n+1}` obeys
//! `S_k(n) = g_k S_k(n−1) + e_k v_n`, `g_k = e^{−z_k}`, `e_k = g_k c^a_k + c^b_k`, and the state
//! kept is `u_k = S_k / e_k`:
//!
//! `u_k(n) = g_k u_k(n−1) + v_n`, `Σ_k T_k(n) = Σ_k e_k u_k(n) + (Σ_k c^a_k) v_{n+1}`,
//!
//! one multiply-add for the state and one for the sum; `v_{n+1}` is the window's oldest value,
//! so `Σ_k c^a_k` is added to its weight. The first interval to leave (`n = n0`) starts the
//! states at `u_k = (c^b_k / e_k) y_0` (`T_k = c^a_k y_1 + c^b_k y_0`). A term with `e_k = 0`
//! (underflowed) adds nothing and is left at zero. The states are stored in groups of four
//! coordinates, block by block of eight terms (`crate::simd`), the number of terms padded
//! with `g = e = 0`; the vector instance pushes two coordinates at a time.
//!
//! # Harmonic steady state
//!
//! Both parts are linear and shift-invariant, so a sampled harmonic `y_m = Y e^{−iθm}`
//! (`θ = ωh`) pushed for ever gives the memory integral `S(θ) Y e^{−iθ(n+1)}` at step `n+1`,
//! and each tail recursion the steady state `T_k(n) = τ_k e^{−iθn}`,
//! `τ_k (1 − e^{−z_k} e^{iθ}) = Y e^{iθ n0} (c^a_k e^{−iθ} + c^b_k)`
//! ([`FastHistory::harmonic_symbol`], [`FastHistory::harmonic_state`]). As `h → 0`, `S(ωh)`
//! tends to the kernel's transform `∫₀^∞ R(s) e^{iωs} ds` (the frequency domain's) with the
//! quadrature's `O(h²)`; for a finite step it is the memory of the discrete scheme, exactly —
//! what a run started on it keeps (`validate`'s steady start, [`crate::steady`]).

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use crate::kernel::soe::{ExponentialSum, FitError};
use crate::kernel::weights::ProductWeights;
use crate::kernel::RelaxationKernel;
pub(crate) use crate::settings::HistoryMethod;
use crate::settings::{TimeStep, Tolerance};
use crate::simd::{tail_index, Kernels, TAIL_BLOCK};

/// Default local window of [`FastHistory`], in steps.
pub const DEFAULT_WINDOW: usize = 16;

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

/// The evolving part of a [`DirectHistory`]: every value pushed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DirectState {
    /// `y_0 … y_{count−1}`, each `dim` values.
    values: Vec<f64>,
    count: usize,
}

impl DirectState {
    /// Number of values pushed.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether nothing was pushed.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
}

/// Full-sum history (the reference): the weights; the values are a [`DirectState`].
#[derive(Debug, Clone)]
pub struct DirectHistory {
    kernel: RelaxationKernel,
    h: f64,
    dim: usize,
    horizon_steps: usize,
    weights: ProductWeights,
    /// `W_j = a_j + b_{j−1}` for `j ≥ 1` (index j; entry 0 unused).
    node: Vec<f64>,
}

impl DirectHistory {
    /// History of a `dim`-vector with step `h`; weights are precomputed for `horizon_steps`.
    pub fn new(kernel: &RelaxationKernel, h: TimeStep, dim: usize, horizon_steps: usize) -> Self {
        let h = h.get();
        let mut d = DirectHistory {
            kernel: *kernel,
            h,
            dim,
            horizon_steps,
            weights: ProductWeights::new(kernel, h, 1),
            node: vec![0.0],
        };
        d.ensure_intervals(horizon_steps + 1);
        d
    }

    /// An empty state (nothing pushed), with room for the horizon.
    pub fn start(&self) -> DirectState {
        DirectState {
            values: Vec::with_capacity((self.horizon_steps + 1) * self.dim),
            count: 0,
        }
    }

    /// Whether `st` can be a state of this history (its values are whole `dim`-vectors).
    pub fn fits(&self, st: &DirectState) -> bool {
        st.values.len() == st.count * self.dim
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

    /// Append `y_n` to `st`.
    pub fn push(&self, st: &mut DirectState, y: &[f64]) {
        assert_eq!(y.len(), self.dim);
        st.values.extend_from_slice(y);
        st.count += 1;
    }

    /// `Σ_{j=1}^{n+1} W_j y_{n+1−j}` after `y_0 … y_n` were pushed to `st` (zero if none);
    /// extends the weights when `st` holds more values than the horizon.
    pub fn integral_without_newest(&mut self, st: &DirectState, out: &mut [f64]) {
        assert_eq!(out.len(), self.dim);
        out.fill(0.0);
        if st.count == 0 {
            return;
        }
        let n = st.count - 1;
        self.ensure_intervals(n + 1);
        let dim = self.dim;
        for j in 1..=n {
            let w = self.node[j];
            let y = &st.values[(n + 1 - j) * dim..(n + 2 - j) * dim];
            for (o, v) in out.iter_mut().zip(y) {
                *o += w * v;
            }
        }
        let w = self.weights.b[n];
        for (o, v) in out.iter_mut().zip(&st.values[..dim]) {
            *o += w * v;
        }
    }

    /// `W_0 = a_0`.
    pub fn newest_weight(&self) -> f64 {
        self.weights.a[0]
    }
}

/// The evolving part of a [`FastHistory`]: the window of the last values and the tail's
/// exponential accumulators.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FastState {
    /// Mirrored ring of the last `n0 + 1` values, coordinate-major: `y_m[d]` is stored at
    /// `d·2c + (m mod c)` and again at `d·2c + (m mod c) + c` (c = n0 + 1), so the window is
    /// always one contiguous slice per coordinate.
    ring: Vec<f64>,
    /// The tail's scaled states `u_{d,k}` (module docs, "The tail's push"), in the grouped
    /// layout of the vector push (`crate::simd::tail_index`, `K` padded to a multiple of 8).
    tail: Vec<f64>,
    /// `Σ_k e_k u_{d,k}`, kept up to date by `push`.
    tail_sum: Vec<f64>,
    count: usize,
}

impl FastState {
    /// Number of values pushed.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether nothing was pushed.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
}

/// Local window plus sum-of-exponentials tail: the weights and coefficients; the values are a
/// [`FastState`].
#[derive(Debug, Clone)]
pub struct FastHistory {
    dim: usize,
    n0: usize,
    /// `a_j`, `b_j`, `j < n0`.
    a: Vec<f64>,
    b: Vec<f64>,
    /// Window weights in slice order: `local_rev[i] = L_{n0 − i}`.
    local_rev: Vec<f64>,
    /// The weights the window's dot uses: `local_rev` with `Σ_k c^a_k` added to the oldest
    /// value's (module docs, "The tail's push").
    window: Vec<f64>,
    /// The inner-loop kernels (vector or portable, [`crate::simd`]).
    kernels: Kernels,
    terms: usize,
    /// `terms` rounded up to a multiple of [`TAIL_BLOCK`]; the extra terms have
    /// `g = e = 0` and add nothing.
    padded: usize,
    /// `g_k = e^{−z_k}` (padded).
    decay: Vec<f64>,
    /// `e_k = g_k c^a_k + c^b_k` (padded).
    inflow: Vec<f64>,
    /// `c^b_k / e_k`: the first push's `u_{d,k} = (c^b_k / e_k) y_0` (padded; 0 where `e_k = 0`).
    first: Vec<f64>,
    ca: Vec<f64>,
    cb: Vec<f64>,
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
        let padded = terms.div_ceil(TAIL_BLOCK) * TAIL_BLOCK;
        let pad = |v: Vec<f64>| {
            let mut v = v;
            v.resize(padded, 0.0);
            v
        };
        let inflow: Vec<f64> = (0..terms)
            .map(|k| tail.decay[k] * tail.ca[k] + tail.cb[k])
            .collect();
        let first: Vec<f64> = (0..terms)
            .map(|k| {
                if inflow[k] != 0.0 {
                    tail.cb[k] / inflow[k]
                } else {
                    0.0
                }
            })
            .collect();
        let mut window = local_rev.clone();
        window[0] += tail.ca.iter().sum::<f64>();
        Ok(FastHistory {
            dim,
            n0,
            a: w.a,
            b: w.b,
            local_rev,
            window,
            kernels: Kernels::detect(),
            terms,
            padded,
            decay: pad(tail.decay),
            inflow: pad(inflow),
            first: pad(first),
            ca: tail.ca,
            cb: tail.cb,
            kernel_error: soe.achieved_error,
        })
    }

    /// An empty state (nothing pushed).
    pub fn start(&self) -> FastState {
        FastState {
            ring: vec![0.0; 2 * (self.n0 + 1) * self.dim],
            tail: vec![0.0; self.padded * self.dim],
            tail_sum: vec![0.0; self.dim],
            count: 0,
        }
    }

    /// Whether `st` can be a state of this history (window, terms and dimension).
    pub fn fits(&self, st: &FastState) -> bool {
        st.ring.len() == 2 * (self.n0 + 1) * self.dim
            && st.tail.len() == self.padded * self.dim
            && st.tail_sum.len() == self.dim
    }

    /// `y_m[d]` (m within the last n0 + 1 values).
    fn value(&self, st: &FastState, m: usize, d: usize) -> f64 {
        let c = self.n0 + 1;
        st.ring[d * 2 * c + m % c]
    }

    /// Append `y_n` to `st`, updating the exponential tail if an interval left the window.
    pub fn push(&self, st: &mut FastState, y: &[f64]) {
        assert_eq!(y.len(), self.dim);
        let n = st.count;
        let c = self.n0 + 1;
        let s = n % c;
        for (d, v) in y.iter().enumerate() {
            st.ring[d * 2 * c + s] = *v;
            st.ring[d * 2 * c + s + c] = *v;
        }
        st.count += 1;
        if n == self.n0 {
            // the first interval leaves the window: u_{d,k} = (c^b_k / e_k) y_0
            for d in 0..self.dim {
                let y0 = self.value(st, 0, d);
                let mut sum = 0.0;
                for k in 0..self.padded {
                    let u = self.first[k] * y0;
                    st.tail[tail_index(d, k, self.dim, self.padded)] = u;
                    sum += self.inflow[k] * u;
                }
                st.tail_sum[d] = sum;
            }
        } else if n > self.n0 {
            // u_{d,k} ← g_k u_{d,k} + y_{n−n0}[d]
            self.kernels.tail_push(
                &mut st.tail,
                &self.decay,
                &self.inflow,
                &st.ring,
                2 * c,
                (n - self.n0) % c,
                &mut st.tail_sum,
            );
        }
    }

    /// `Σ_{j=1}^{n+1} W_j y_{n+1−j}` after `y_0 … y_n` were pushed to `st` (zero if none).
    pub fn integral_without_newest(&self, st: &FastState, out: &mut [f64]) {
        assert_eq!(out.len(), self.dim);
        if st.count == 0 {
            out.fill(0.0);
            return;
        }
        let n = st.count - 1;
        if n < self.n0 {
            // start-up: all intervals local, y_0 carries the end weight b_n
            for (d, o) in out.iter_mut().enumerate() {
                let mut acc = self.b[n] * self.value(st, 0, d);
                for j in 1..=n {
                    acc += (self.a[j] + self.b[j - 1]) * self.value(st, n + 1 - j, d);
                }
                *o = acc;
            }
            return;
        }
        // y_{n+1−n0} … y_n are contiguous in the upper copy, ending at (n mod c) + c
        let c = self.n0 + 1;
        let start = n % c + c + 1 - self.n0;
        self.kernels
            .window_sums(&self.window, &st.ring, 2 * c, start, &st.tail_sum, out);
    }

    /// `W_0 = a_0`.
    pub fn newest_weight(&self) -> f64 {
        self.a[0]
    }

    /// The memory symbol of a sampled harmonic (module docs, "Harmonic steady state"): with
    /// `y_m = Y e^{−iθm}` pushed for ever (`θ = ωh`), the memory integral of step `n+1` is
    /// `S(θ) Y e^{−iθ(n+1)}`,
    ///
    /// `S(θ) = a_0 + Σ_{j=1}^{n0} L_j e^{iθj} + Σ_k e^{iθ(n0+1)} (c^a_k e^{−iθ} + c^b_k) / (1 − e^{−z_k} e^{iθ})`,
    ///
    /// the window's weights `L_j` and the steady states of the tail recursions.
    pub fn harmonic_symbol(&self, theta: f64) -> Complex64 {
        let mut s = Complex64::new(self.a[0], 0.0);
        for j in 1..=self.n0 {
            s += self.local_rev[self.n0 - j] * Complex64::from_polar(1.0, theta * j as f64);
        }
        let shift = Complex64::from_polar(1.0, theta * (self.n0 + 1) as f64);
        for k in 0..self.terms {
            s += shift * self.tail_factor(k, theta);
        }
        s
    }

    /// `(c^a_k e^{−iθ} + c^b_k) / (1 − e^{−z_k} e^{iθ})`: tail k's steady state per unit
    /// harmonic, but for the shift `e^{iθ n0}` (module docs, "Harmonic steady state").
    fn tail_factor(&self, k: usize, theta: f64) -> Complex64 {
        (self.ca[k] * Complex64::from_polar(1.0, -theta) + self.cb[k])
            / (1.0 - self.decay[k] * Complex64::from_polar(1.0, theta))
    }

    /// The state of a history that has held the harmonics `y_m = Σ Re(Y e^{−iθm})` for ever
    /// (`(θ, Y)` per harmonic, `Y` per coordinate), the last value pushed being `y_0`: the
    /// window holds `y_{−n0} … y_0`, each tail its recursion's steady state
    /// `T_k = Re(Y e^{iθ n0} (c^a_k e^{−iθ} + c^b_k) / (1 − e^{−z_k} e^{iθ}))`. It counts
    /// `n0 + 1` values pushed (so that the window path runs), whatever the step of the run.
    pub fn harmonic_state(&self, harmonics: &[(f64, Vec<Complex64>)]) -> FastState {
        let mut st = self.start();
        let c = self.n0 + 1;
        let (dim, kp) = (self.dim, self.padded);
        for (theta, y) in harmonics {
            assert_eq!(y.len(), self.dim);
            let shift = Complex64::from_polar(1.0, theta * self.n0 as f64);
            for (d, &yd) in y.iter().enumerate() {
                for p in 0..c {
                    // position p holds y_{p − n0}
                    let v =
                        (yd * Complex64::from_polar(1.0, -theta * (p as f64 - self.n0 as f64))).re;
                    st.ring[d * 2 * c + p] += v;
                    st.ring[d * 2 * c + p + c] += v;
                }
                // u_k = (T_k − c^a_k y_{1−n0}) / e_k: the tail's newest end is the window's
                // oldest value, y_{1−n0} = Re(Y e^{iθ(n0−1)})
                let oldest = (yd * Complex64::from_polar(1.0, theta * (self.n0 as f64 - 1.0))).re;
                for k in 0..self.terms {
                    if self.inflow[k] != 0.0 {
                        let tk = (yd * shift * self.tail_factor(k, *theta)).re;
                        st.tail[tail_index(d, k, dim, kp)] +=
                            (tk - self.ca[k] * oldest) / self.inflow[k];
                    }
                }
            }
        }
        for d in 0..dim {
            st.tail_sum[d] = (0..kp)
                .map(|k| self.inflow[k] * st.tail[tail_index(d, k, dim, kp)])
                .sum();
        }
        st.count = c;
        st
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
}

/// The history of one hereditary material, by either method (static dispatch): the weights.
// the direct history holds its (Copy, fixed-capacity) kernel inline; one per material
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum MaterialHistory {
    /// Full sum.
    Direct(DirectHistory),
    /// Window plus exponential tail.
    Fast(FastHistory),
}

/// The evolving part of a [`MaterialHistory`] (of the same method).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum HistoryState {
    /// Of a [`DirectHistory`].
    Direct(DirectState),
    /// Of a [`FastHistory`].
    Fast(FastState),
}

impl HistoryState {
    /// Number of values pushed.
    pub fn len(&self) -> usize {
        match self {
            HistoryState::Direct(s) => s.len(),
            HistoryState::Fast(s) => s.len(),
        }
    }

    /// Whether nothing was pushed.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A state of the other method than its history: a state is only ever given to the history
/// that started it (the integrator checks deserialised states with [`MaterialHistory::fits`]).
const MISMATCH: &str = "a history state of the other method";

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

    /// An empty state (nothing pushed).
    pub fn start(&self) -> HistoryState {
        match self {
            MaterialHistory::Direct(d) => HistoryState::Direct(d.start()),
            MaterialHistory::Fast(f) => HistoryState::Fast(f.start()),
        }
    }

    /// Whether `st` can be a state of this history: the same method, sizes that fit.
    pub fn fits(&self, st: &HistoryState) -> bool {
        match (self, st) {
            (MaterialHistory::Direct(d), HistoryState::Direct(s)) => d.fits(s),
            (MaterialHistory::Fast(f), HistoryState::Fast(s)) => f.fits(s),
            _ => false,
        }
    }

    /// Append the newest value to `st`.
    pub fn push(&self, st: &mut HistoryState, y: &[f64]) {
        match (self, st) {
            (MaterialHistory::Direct(d), HistoryState::Direct(s)) => d.push(s, y),
            (MaterialHistory::Fast(f), HistoryState::Fast(s)) => f.push(s, y),
            _ => panic!("{MISMATCH}"),
        }
    }

    /// The memory integral of the next step without its newest term, from `st`.
    pub fn integral_without_newest(&mut self, st: &HistoryState, out: &mut [f64]) {
        match (self, st) {
            (MaterialHistory::Direct(d), HistoryState::Direct(s)) => {
                d.integral_without_newest(s, out)
            }
            (MaterialHistory::Fast(f), HistoryState::Fast(s)) => f.integral_without_newest(s, out),
            _ => panic!("{MISMATCH}"),
        }
    }

    /// The memory symbol of a sampled harmonic ([`FastHistory::harmonic_symbol`]); `None` for
    /// the direct history (its sum ends at `t = 0`: a start from rest only).
    pub fn harmonic_symbol(&self, theta: f64) -> Option<Complex64> {
        match self {
            MaterialHistory::Direct(_) => None,
            MaterialHistory::Fast(f) => Some(f.harmonic_symbol(theta)),
        }
    }

    /// The state of a history that has held the harmonics for ever
    /// ([`FastHistory::harmonic_state`]); `None` for the direct history.
    pub fn harmonic_state(&self, harmonics: &[(f64, Vec<Complex64>)]) -> Option<HistoryState> {
        match self {
            MaterialHistory::Direct(_) => None,
            MaterialHistory::Fast(f) => Some(HistoryState::Fast(f.harmonic_state(harmonics))),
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
mod tests;
