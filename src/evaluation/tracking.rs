//! Order tracking of a running trace (SPEC §7), from every step.
//!
//! # The fit
//!
//! For a window of `W` whole revolutions of the rotor, every channel `y` is fitted by least
//! squares over every step `t_n` in the window, jointly for the load orders `k` present:
//!
//! `y(t_n) ≈ Σ_k [a_k cos(kΦ_n) + b_k sin(kΦ_n)] + c + d (t_n − t_c)`,
//!
//! `Φ` the rotor phase, `t_c` the mean time of the window's steps. With one order this is
//! SPEC §7's `a cos(kΦ) + b sin(kΦ) + c + d (t − t_c)`; with several, fitting them together
//! keeps one order from leaking into another while the speed changes (over whole revolutions
//! at a constant speed the orders are orthogonal, and the joint fit is the separate one). The
//! order-k amplitude is `√(a_k² + b_k²)`; with the frequency domain's time factor `e^{−iωt}`
//! (SPEC §2) the complex amplitude is `Y = a + i b` (`Re(Y e^{−ikΦ}) = a cos kΦ + b sin kΦ`),
//! so the phase is `−arg Y = −atan2(b, a)` in degrees, as `response` writes it:
//! `y ≈ |Y| cos(kΦ + phase)`. At a constant speed `kΦ = ωt` (ω the order-k excitation
//! frequency), and a settled response is exactly `Re(Y e^{−iωt})`: the fit returns the
//! frequency-domain amplitude and phase.
//!
//! # Revolutions and windows
//!
//! Steps are grouped in blocks, one per revolution: block j holds the steps with
//! `2πj ≤ Φ < 2π(j + 1)`. When a block is complete (the first step of the next revolution
//! arrives), the window of the last `W` complete blocks is fitted — so windows are centred on
//! every revolution (on every revolution boundary for even `W`) once the rotor has turned W
//! revolutions. Before that (and for as long as the rotor stands still) there is no window. At
//! a hold every revolution gives a window; a coast-down to rest ends with its last complete
//! revolution.
//!
//! # Adaptive windows
//!
//! With a [`WindowRule`] (what [`super::RunUp`] sets, from the model's complex modes) the
//! window fitted when a revolution completes is the last `n ≤ W` complete revolutions, `n` the
//! largest whose predicted smear ([`super::accuracy::smear_db`]: the window average of the
//! quasi-steady one-pole response over the window's excitation span `k (f_hi − f_lo)`, at every
//! tracked order k and mode) is at most `max_smear_db`, and at least `min_rev` (so the fit still
//! separates the order from its trend `c + d t`). While fewer than W revolutions are complete
//! and those within the rule could still grow, nothing is fitted (so at a constant speed the
//! windows are exactly the fixed ones: the smear of a zero span is zero). [`Adapted`] records
//! the windows shortened and where; [`WindowSpan`] the span of every window fitted.
//!
//! # Cost
//!
//! With the basis `φ = [cos k₁Φ, sin k₁Φ, …, 1]` (q functions) and `τ = t − t_b` measured
//! from the block's first step `t_b`, each block keeps per channel `Σ y φ_i` and `Σ y τ` —
//! q + 1 multiply-adds per step and channel — and, shared by every channel, the Gram sums
//! `Σ φ_i φ_j`, `Σ φ_i τ`, `Σ τ²`. A window's normal equations are the sums over its blocks
//! with the time shift applied exactly: with `δ_b = t_b − t_c`, `t − t_c = τ + δ_b`, so
//! `Σ y (t − t_c) = Σ y τ + δ_b Σ y`, `Σ φ_i (t − t_c) = Σ φ_i τ + δ_b Σ φ_i`,
//! `Σ (t − t_c)² = Σ τ² + 2δ_b Σ τ + δ_b² N`. Times are always relative to the block
//! (accumulation) or the window centre (solve), so the sums keep their precision in long runs.
//! The Gram is factorised (Cholesky) once per window and solved for every channel at once:
//! O(channels · W) per revolution.

use std::collections::VecDeque;
use std::f64::consts::PI;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::channel::{position, Channel, ChannelId, Measure, Quantity};
use crate::simd::Kernels;

/// The sums of one revolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Block {
    /// Revolution index `⌊Φ / 2π⌋`.
    rev: u64,
    /// Time of the first step (s).
    t0: f64,
    /// `Σ speed`.
    speed: f64,
    /// Lowest and highest speed of the block's steps.
    lo: f64,
    hi: f64,
    /// `Σ φ_i φ_j`, q × q row-major (the last basis function is 1: `Σ φ_i`, N).
    ff: Vec<f64>,
    /// `Σ φ_i τ` (the last: `Σ τ`).
    ft: Vec<f64>,
    /// `Σ τ²`.
    tt: f64,
    /// `Σ y φ_i`, basis-major: `yf[i * m + j]` for channel j; then `Σ y τ` (`i = q`).
    yf: Vec<f64>,
}

impl Block {
    fn new(q: usize, channels: usize) -> Block {
        Block {
            rev: 0,
            t0: 0.0,
            speed: 0.0,
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
            ff: vec![0.0; q * q],
            ft: vec![0.0; q],
            tt: 0.0,
            yf: vec![0.0; (q + 1) * channels],
        }
    }

    fn reset(&mut self, rev: u64, t0: f64) {
        self.rev = rev;
        self.t0 = t0;
        self.speed = 0.0;
        self.lo = f64::INFINITY;
        self.hi = f64::NEG_INFINITY;
        self.tt = 0.0;
        for v in [&mut self.ff, &mut self.ft, &mut self.yf] {
            v.fill(0.0);
        }
    }

    /// Number of steps (`Σ 1·1`).
    fn n(&self) -> f64 {
        self.ff[self.ff.len() - 1]
    }

    /// `Σ τ`.
    fn tau(&self) -> f64 {
        self.ft[self.ft.len() - 1]
    }
}

/// The order tracker (module docs). Channels are linear combinations of the signals given
/// at every step (the integrator's state and memory integrals, [`crate::time::StepSignals`]);
/// the signals they use are fitted and the channels' fits are the same combinations of theirs
/// (least squares is linear in the data).
///
/// ```
/// use rheodyn::evaluation::OrderTracker;
/// use rheodyn::channel::Channel;
/// // one signal at 10 Hz, y = 2 cos(Φ + 0.3); the channel is the signal itself
/// let ch = vec![Channel::nested("y", "m", "y")];
/// let mut tr = OrderTracker::new(ch, vec![vec![(0, 1.0)]], &[1], 4);
/// let (h, f) = (1e-3, 10.0);
/// let mut last = None;
/// for n in 0..1000 {
///     let t = n as f64 * h;
///     let phi = 2.0 * std::f64::consts::PI * f * t;
///     if let Some(row) = tr.step(t, f, phi, &[2.0 * (phi + 0.3).cos()]) {
///         last = Some(row.to_vec());
///     }
/// }
/// let row = last.unwrap(); // time, speed, amplitude, phase
/// assert!((row[2] - 2.0).abs() < 1e-12 && (row[3] - 0.3f64.to_degrees()).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct OrderTracker {
    orders: Vec<u32>,
    window_rev: usize,
    /// The signals fitted (indices into the step's signals).
    columns: Vec<usize>,
    /// The tracked channels and their combinations of the fitted signals
    /// (position in `columns`, coefficient).
    channels: Vec<Channel>,
    combos: Vec<Vec<(usize, f64)>>,
    current: Option<Block>,
    done: VecDeque<Block>,
    spare: Vec<Block>,
    values: Vec<f64>,
    /// The basis at the current step, then τ.
    phi: Vec<f64>,
    kernels: Kernels,
    out: Vec<f64>,
    windows: u64,
    /// The adaptive-window rule (`None`: always `window_rev`).
    rule: Option<WindowRule>,
    /// The span of the last fitted window.
    last: Option<WindowSpan>,
    /// What the rule did so far.
    adapted: Option<Adapted>,
}

/// The speed span of one fitted window.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WindowSpan {
    /// Window centre: the mean time of its steps (s), as in the tracking row.
    pub t: f64,
    /// Revolutions fitted.
    pub revolutions: u32,
    /// Lowest rotor speed over the window's steps (Hz).
    pub speed_lo_hz: f64,
    /// Highest rotor speed over the window's steps (Hz).
    pub speed_hi_hz: f64,
}

/// The adaptive-window rule (module docs, "Adaptive windows"): a window of the last
/// `n ≤ window_rev` revolutions, n the largest whose predicted smear
/// ([`super::accuracy::smear_db`] over the modes `poles` at every tracked order) is at most
/// `max_smear_db`, and at least `min_rev`.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowRule {
    /// Fewest revolutions of a window (≥ 1; 2 lets the fit tell the order from the trend).
    pub min_rev: u32,
    /// The largest predicted smear of a window (dB).
    pub max_smear_db: f64,
    /// The modes (frequency, half-power bandwidth).
    pub poles: Vec<super::accuracy::ModePole>,
}

/// What the adaptive-window rule did: the windows it shortened.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Adapted {
    /// Windows shortened below `window_rev`.
    pub windows: u64,
    /// Fewest and most revolutions of a shortened window.
    pub min_rev: u32,
    /// Most revolutions of a shortened window.
    pub max_rev: u32,
    /// Centre times of the first and the last shortened window (s).
    pub t_first: f64,
    /// See `t_first`.
    pub t_last: f64,
    /// Speed span (Hz) the full `window_rev` would have had at the worst shortened window.
    pub full_span_hz: f64,
    /// Its predicted smear (dB) with `window_rev`.
    pub full_smear_db: f64,
    /// The mode (Hz) that decides it.
    pub mode_hz: f64,
}

/// What an [`OrderTracker`] has accumulated: the open revolution, the complete ones of the
/// next window and the count of windows (serialisable, to continue a run bit for bit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackerState {
    current: Option<Block>,
    done: Vec<Block>,
    windows: u64,
    /// The span of the last window and what the adaptive rule did so far.
    last: Option<WindowSpan>,
    adapted: Option<Adapted>,
}

/// A [`TrackerState`] or [`crate::evaluation::RunUpState`] of another tracker or summary
/// (other orders, channels, window or case).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the run-up evaluation state does not fit this run ({what})")]
pub struct RunUpStateError {
    /// What does not fit.
    pub what: &'static str,
}

impl OrderTracker {
    /// What the tracker has accumulated ([`Self::restore`] continues from it).
    pub fn state(&self) -> TrackerState {
        TrackerState {
            current: self.current.clone(),
            done: self.done.iter().cloned().collect(),
            windows: self.windows,
            last: self.last,
            adapted: self.adapted,
        }
    }

    /// Continue from `state` (of a tracker of the same orders, channels and window): the
    /// following steps give the rows, bit for bit, of the tracker `state` was taken from.
    pub fn restore(&mut self, state: TrackerState) -> Result<(), RunUpStateError> {
        let q = self.phi.len() - 1;
        let m = self.columns.len();
        let fits = |b: &Block| b.ff.len() == q * q && b.ft.len() == q && b.yf.len() == (q + 1) * m;
        if state.done.len() > self.window_rev {
            return Err(RunUpStateError {
                what: "more complete revolutions than a window",
            });
        }
        if !state.current.iter().chain(&state.done).all(fits) {
            return Err(RunUpStateError {
                what: "the tracker's sums have other sizes",
            });
        }
        self.current = state.current;
        self.done = state.done.into();
        self.windows = state.windows;
        self.last = state.last;
        self.adapted = state.adapted;
        Ok(())
    }

    /// Track `channels`, channel i being `Σ c·signal_j` over `combos[i]` = `(j, c)`, at the
    /// given load orders over windows of `window_rev` revolutions (at least 1).
    pub fn new(
        channels: Vec<Channel>,
        combos: Vec<Vec<(usize, f64)>>,
        orders: &[u32],
        window_rev: u32,
    ) -> OrderTracker {
        let mut columns: Vec<usize> = combos.iter().flatten().map(|&(j, _)| j).collect();
        columns.sort_unstable();
        columns.dedup();
        let channels_len = channels.len();
        let combos: Vec<Vec<(usize, f64)>> = combos
            .iter()
            .map(|c| {
                c.iter()
                    .map(|&(j, x)| (columns.binary_search(&j).expect("a used signal"), x))
                    .collect()
            })
            .collect();
        OrderTracker {
            orders: orders.to_vec(),
            window_rev: window_rev.max(1) as usize,
            combos,
            channels,
            current: None,
            done: VecDeque::new(),
            spare: Vec::new(),
            values: vec![0.0; columns.len()],
            phi: vec![0.0; 2 * orders.len() + 2],
            kernels: Kernels::detect(),
            out: vec![0.0; orders.len() * (2 + 2 * channels_len)],
            windows: 0,
            columns,
            rule: None,
            last: None,
            adapted: None,
        }
    }

    /// Adapt the windows by `rule` (module docs, "Adaptive windows").
    pub fn with_rule(mut self, rule: WindowRule) -> OrderTracker {
        self.rule = Some(rule);
        self
    }

    /// Drop the adaptive-window rule: every window `window_rev` revolutions.
    pub fn without_rule(mut self) -> OrderTracker {
        self.rule = None;
        self
    }

    /// The adaptive-window rule, if any.
    pub fn rule(&self) -> Option<&WindowRule> {
        self.rule.as_ref()
    }

    /// The longest window (revolutions).
    pub fn window_rev(&self) -> u32 {
        self.window_rev as u32
    }

    /// The last tracking row ([`Self::channels`]; zeros before the first window).
    pub fn row(&self) -> &[f64] {
        &self.out
    }

    /// The span of the last fitted window.
    pub fn last_span(&self) -> Option<WindowSpan> {
        self.last
    }

    /// The windows the rule shortened so far (`None`: none).
    pub fn adapted(&self) -> Option<Adapted> {
        self.adapted
    }

    /// Speed span (lo, hi, Hz) of the last `n` complete blocks.
    fn span(&self, n: usize) -> (f64, f64) {
        self.done
            .iter()
            .rev()
            .take(n)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), b| {
                (lo.min(b.lo), hi.max(b.hi))
            })
    }

    /// The predicted smear (dB) and the deciding mode of a window of the last `n` blocks.
    fn smear(&self, rule: &WindowRule, n: usize) -> (f64, f64) {
        let (lo, hi) = self.span(n);
        let mut worst = (0.0, f64::NAN);
        for &k in &self.orders {
            let k = f64::from(k);
            for p in &rule.poles {
                let e = super::accuracy::smear_db(k * 0.5 * (lo + hi), k * (hi - lo), p);
                if e > worst.0 {
                    worst = (e, p.f_hz);
                }
            }
        }
        worst
    }

    /// The revolutions of the window to fit now, `None` to wait for more blocks.
    fn choose(&mut self) -> Option<usize> {
        let avail = self.done.len().min(self.window_rev);
        let Some(rule) = &self.rule else {
            return (avail == self.window_rev).then_some(avail);
        };
        let min = (rule.min_rev.max(1) as usize).min(self.window_rev);
        if avail < min {
            return None;
        }
        let ok = |n: usize| self.smear(rule, n).0 <= rule.max_smear_db;
        if avail < self.window_rev && ok(avail) {
            return None; // a longer window may still be within the rule
        }
        let n = (min..=avail).rev().find(|&n| ok(n)).unwrap_or(min);
        if n < self.window_rev {
            let (lo, hi) = self.span(avail);
            let (e, mode) = self.smear(rule, avail);
            let a = self.adapted.get_or_insert(Adapted {
                windows: 0,
                min_rev: n as u32,
                max_rev: n as u32,
                t_first: f64::NAN,
                t_last: f64::NAN,
                full_span_hz: 0.0,
                full_smear_db: 0.0,
                mode_hz: f64::NAN,
            });
            a.windows += 1;
            a.min_rev = a.min_rev.min(n as u32);
            a.max_rev = a.max_rev.max(n as u32);
            if e > a.full_smear_db {
                a.full_smear_db = e;
                a.full_span_hz = hi - lo;
                a.mode_hz = mode;
            }
        }
        Some(n)
    }

    /// The orders tracked, ascending as given.
    pub fn orders(&self) -> &[u32] {
        &self.orders
    }

    /// The tracked channels.
    pub fn tracked(&self) -> &[Channel] {
        &self.channels
    }

    /// Windows fitted so far.
    pub fn windows(&self) -> u64 {
        self.windows
    }

    /// The channels of a tracking row (SPEC §6, [`crate::channel`]): per order k,
    /// `tracking/order<k>/time`, `…/speed_hz`, then for every tracked channel
    /// `…/<path>/amplitude` and `…/phase_deg`.
    pub fn channels(&self) -> Vec<Channel> {
        let mut v = Vec::with_capacity(self.out.len());
        for &k in &self.orders {
            v.push(Channel::tracking_clock(k, Quantity::Time));
            v.push(Channel::tracking_clock(k, Quantity::Speed));
            for c in &self.channels {
                v.push(c.tracked(k, Measure::Amplitude));
                v.push(c.tracked(k, Measure::Phase));
            }
        }
        v
    }

    /// Index in a tracking row of order `k`'s amplitude of the tracked channel `id` (a trace
    /// channel's id; the phase follows it); `None` if either is not tracked.
    pub fn amplitude_index_of(&self, order: u32, id: ChannelId) -> Option<usize> {
        let j = position(&self.channels, id)?;
        self.amplitude_at(order, j)
    }

    /// [`Self::amplitude_index_of`] by the tracked channel's HDF5 path (a convenience for
    /// users; the library looks tracked channels up by id).
    pub fn amplitude_index(&self, order: u32, path: &str) -> Option<usize> {
        let j = self.channels.iter().position(|c| c.path == path)?;
        self.amplitude_at(order, j)
    }

    fn amplitude_at(&self, order: u32, j: usize) -> Option<usize> {
        let o = self.orders.iter().position(|&k| k == order)?;
        Some(o * (2 + 2 * self.channels.len()) + 2 + 2 * j)
    }

    /// Index in a tracking row of order `k`'s window time (speed follows it).
    pub fn time_index(&self, order: u32) -> Option<usize> {
        let o = self.orders.iter().position(|&k| k == order)?;
        Some(o * (2 + 2 * self.channels.len()))
    }

    /// Add a step (every step, in order): time (s), rotor speed (Hz), rotor phase Φ (rad)
    /// and the signals. Returns the tracking row ([`Self::channels`]) when the step completes
    /// a revolution that completes a window.
    pub fn step(&mut self, t: f64, speed: f64, phi: f64, signals: &[f64]) -> Option<&[f64]> {
        let rev = (phi / (2.0 * PI)).floor().max(0.0) as u64;
        let mut emitted = false;
        match &self.current {
            Some(b) if b.rev == rev => {}
            Some(_) => {
                let mut fresh = self
                    .spare
                    .pop()
                    .unwrap_or_else(|| Block::new(self.phi.len() - 1, self.columns.len()));
                fresh.reset(rev, t);
                let full = self.current.replace(fresh).expect("a current block");
                self.done.push_back(full);
                if self.done.len() > self.window_rev {
                    let old = self.done.pop_front().expect("a block");
                    self.spare.push(old);
                }
                if let Some(n) = self.choose() {
                    emitted = self.fit(n);
                    if emitted && n < self.window_rev {
                        let t = self.out[0];
                        if let Some(a) = &mut self.adapted {
                            if a.t_first.is_nan() {
                                a.t_first = t;
                            }
                            a.t_last = t;
                        }
                    }
                }
            }
            None => {
                let mut b = Block::new(self.phi.len() - 1, self.columns.len());
                b.reset(rev, t);
                self.current = Some(b);
            }
        }
        self.accumulate(signals, t, speed, phi);
        emitted.then_some(self.out.as_slice())
    }

    fn accumulate(&mut self, signals: &[f64], t: f64, speed: f64, phi: f64) {
        for (v, &c) in self.values.iter_mut().zip(&self.columns) {
            *v = signals[c];
        }
        for (o, &k) in self.orders.iter().enumerate() {
            let (s, c) = (k as f64 * phi).sin_cos();
            self.phi[2 * o] = c;
            self.phi[2 * o + 1] = s;
        }
        let q = self.phi.len() - 1;
        let b = self.current.as_mut().expect("a current block");
        let tau = t - b.t0;
        self.phi[q - 1] = 1.0;
        self.phi[q] = tau;
        b.speed += speed;
        b.lo = b.lo.min(speed);
        b.hi = b.hi.max(speed);
        b.tt += tau * tau;
        for i in 0..q {
            let pi = self.phi[i];
            b.ft[i] += pi * tau;
            for (f, &pj) in b.ff[i * q..(i + 1) * q].iter_mut().zip(&self.phi) {
                *f += pi * pj;
            }
        }
        // Σ y φ_i and Σ y τ of every channel: one vectorised outer-product pass
        self.kernels
            .outer_accumulate(&mut b.yf, &self.values, &self.phi);
    }

    /// Fit the window of the last `revs` complete blocks into `out`; false if it is
    /// degenerate.
    fn fit(&mut self, revs: usize) -> bool {
        let q = self.phi.len() - 1;
        let p = q + 1;
        let m = self.columns.len();
        let skip = self.done.len() - revs;
        let n: f64 = self.done.iter().skip(skip).map(Block::n).sum();
        if n < p as f64 {
            return false;
        }
        // window centre: the mean time of its steps, Σ (t_b N_b + Σ τ) / N
        let tc = self
            .done
            .iter()
            .skip(skip)
            .map(|b| b.t0 * b.n() + b.tau())
            .sum::<f64>()
            / n;
        let speed = self.done.iter().skip(skip).map(|b| b.speed).sum::<f64>() / n;
        let mut g = DMatrix::<f64>::zeros(p, p);
        let mut r = DMatrix::<f64>::zeros(p, m);
        for b in self.done.iter().skip(skip) {
            let d = b.t0 - tc;
            for i in 0..q {
                for j in 0..q {
                    g[(i, j)] += b.ff[i * q + j];
                }
                // Σ φ_i (τ + δ) = Σ φ_i τ + δ Σ φ_i (the last basis function is 1)
                g[(i, q)] += b.ft[i] + d * b.ff[i * q + q - 1];
                for j in 0..m {
                    r[(i, j)] += b.yf[i * m + j];
                }
            }
            g[(q, q)] += b.tt + 2.0 * d * b.tau() + d * d * b.n();
            for j in 0..m {
                r[(q, j)] += b.yf[q * m + j] + d * b.yf[(q - 1) * m + j];
            }
        }
        for i in 0..q {
            g[(q, i)] = g[(i, q)];
        }
        let Some(chol) = g.cholesky() else {
            return false;
        };
        let x = chol.solve(&r);
        let width = 2 + 2 * self.channels.len();
        for o in 0..self.orders.len() {
            let base = o * width;
            self.out[base] = tc;
            self.out[base + 1] = speed;
            for (j, combo) in self.combos.iter().enumerate() {
                let (mut a, mut b) = (0.0, 0.0);
                for &(u, c) in combo {
                    a += c * x[(2 * o, u)];
                    b += c * x[(2 * o + 1, u)];
                }
                self.out[base + 2 + 2 * j] = a.hypot(b);
                self.out[base + 3 + 2 * j] = -b.atan2(a).to_degrees();
            }
        }
        self.windows += 1;
        let (lo, hi) = self.span(revs);
        self.last = Some(WindowSpan {
            t: tc,
            revolutions: revs as u32,
            speed_lo_hz: lo,
            speed_hi_hz: hi,
        });
        true
    }
}

#[cfg(test)]
mod tests;
