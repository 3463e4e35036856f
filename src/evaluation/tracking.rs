//! Order tracking of a running trace (SPEC §7), from every step.
//!
//! # The fit
//!
//! For load order k and a window of `W` whole revolutions of the rotor, every channel `y` is
//! fitted by least squares over every step `t_n` in the window:
//!
//! `y(t_n) ≈ a cos(kΦ_n) + b sin(kΦ_n) + c + d (t_n − t_c)`,
//!
//! `Φ` the rotor phase, `t_c` the mean time of the window's steps. The order-k amplitude is
//! `√(a² + b²)`; with the frequency domain's time factor `e^{−iωt}` (SPEC §2) the complex
//! amplitude is `Y = a + i b` (`Re(Y e^{−ikΦ}) = a cos kΦ + b sin kΦ`), so the phase is
//! `−arg Y = −atan2(b, a)` in degrees, as `response` writes it: `y ≈ |Y| cos(kΦ + phase)`.
//! At a constant speed `kΦ = ωt` (ω the order-k excitation frequency), and a settled response
//! is exactly `Re(Y e^{−iωt})`: the fit returns the frequency-domain amplitude and phase.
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
//! # Cost
//!
//! Per step and channel four multiply-adds: each block keeps, with `τ = t − t_b` measured from
//! its first step `t_b`,
//! `Σ y cos kΦ`, `Σ y sin kΦ` (per order), `Σ y`, `Σ y τ`, and per order one shared Gram
//! (`Σ cos²`, `Σ cos·sin`, `Σ sin²`, `Σ cos`, `Σ sin`, `Σ cos·τ`, `Σ sin·τ`) and `N`, `Σ τ`,
//! `Σ τ²`. A window's normal equations are the sums over its blocks with the time shift applied
//! exactly: with `δ_b = t_b − t_c`, `t − t_c = τ + δ_b`, so `Σ y (t − t_c) = Σ y τ + δ_b Σ y`,
//! `Σ cos·(t − t_c) = Σ cos·τ + δ_b Σ cos`, `Σ (t − t_c)² = Σ τ² + 2δ_b Σ τ + δ_b² N`. Times are
//! always relative to the block (accumulation) or the window centre (solve), so the sums keep
//! their precision in long runs. The 4 × 4 Gram is factorised (Cholesky) once per window and
//! order and solved for every channel: O(channels · W) per revolution.

use std::collections::VecDeque;
use std::f64::consts::PI;

use nalgebra::{Matrix4, Vector4};

use crate::channel::Channel;

/// The Gram sums of one order over one block.
#[derive(Debug, Clone, Copy, Default)]
struct OrderGram {
    cc: f64,
    cs: f64,
    ss: f64,
    c: f64,
    s: f64,
    ct: f64,
    st: f64,
}

/// The sums of one revolution.
#[derive(Debug, Clone)]
struct Block {
    /// Revolution index `⌊Φ / 2π⌋`.
    rev: u64,
    /// Time of the first step (s).
    t0: f64,
    n: f64,
    /// `Σ τ`, `Σ τ²`, `Σ speed`.
    tau: f64,
    tau2: f64,
    speed: f64,
    gram: Vec<OrderGram>,
    /// `Σ y`, `Σ y τ` per channel.
    y1: Vec<f64>,
    yt: Vec<f64>,
    /// `Σ y cos kΦ`, `Σ y sin kΦ` per order, per channel.
    yc: Vec<Vec<f64>>,
    ys: Vec<Vec<f64>>,
}

impl Block {
    fn new(orders: usize, channels: usize) -> Block {
        Block {
            rev: 0,
            t0: 0.0,
            n: 0.0,
            tau: 0.0,
            tau2: 0.0,
            speed: 0.0,
            gram: vec![OrderGram::default(); orders],
            y1: vec![0.0; channels],
            yt: vec![0.0; channels],
            yc: vec![vec![0.0; channels]; orders],
            ys: vec![vec![0.0; channels]; orders],
        }
    }

    fn reset(&mut self, rev: u64, t0: f64) {
        self.rev = rev;
        self.t0 = t0;
        self.n = 0.0;
        self.tau = 0.0;
        self.tau2 = 0.0;
        self.speed = 0.0;
        self.gram.iter_mut().for_each(|g| *g = OrderGram::default());
        for v in [&mut self.y1, &mut self.yt] {
            v.fill(0.0);
        }
        for v in self.yc.iter_mut().chain(self.ys.iter_mut()) {
            v.fill(0.0);
        }
    }
}

/// Where the tracker finds time, speed and phase in a trace row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RowLayout {
    /// Column of the time (s).
    pub time: usize,
    /// Column of the rotor speed (Hz).
    pub speed_hz: usize,
    /// Column of the rotor phase Φ (rad).
    pub phase_rad: usize,
}

impl RowLayout {
    /// The integrator's layout: time, speed, phase first (SPEC §6).
    pub const TRACE: RowLayout = RowLayout {
        time: 0,
        speed_hz: 1,
        phase_rad: 2,
    };
}

/// The order tracker of a trace (module docs).
///
/// ```
/// use rheodyn::evaluation::{OrderTracker, RowLayout};
/// use rheodyn::Channel;
/// // a synthetic trace: [time, speed, phase, y] at 10 Hz, y = 2 cos(Φ + 0.3)
/// let ch = [Channel::nested("y", "m", "y")];
/// let mut tr = OrderTracker::new(&ch, &[3], &[1], 4, RowLayout::TRACE);
/// let (h, f) = (1e-3, 10.0);
/// let mut last = None;
/// for n in 0..1000 {
///     let t = n as f64 * h;
///     let phi = 2.0 * std::f64::consts::PI * f * t;
///     if let Some(row) = tr.step(&[t, f, phi, 2.0 * (phi + 0.3).cos()]) {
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
    layout: RowLayout,
    /// Trace columns tracked, and their channels.
    columns: Vec<usize>,
    channels: Vec<Channel>,
    current: Option<Block>,
    done: VecDeque<Block>,
    spare: Vec<Block>,
    values: Vec<f64>,
    trig: Vec<(f64, f64)>,
    out: Vec<f64>,
    windows: u64,
}

impl OrderTracker {
    /// Track the trace columns `columns` (channels `trace[columns[i]]`) at the given load
    /// orders over windows of `window_rev` revolutions (at least 1).
    pub fn new(
        trace: &[Channel],
        columns: &[usize],
        orders: &[u32],
        window_rev: u32,
        layout: RowLayout,
    ) -> OrderTracker {
        OrderTracker {
            orders: orders.to_vec(),
            window_rev: window_rev.max(1) as usize,
            layout,
            columns: columns.to_vec(),
            channels: columns.iter().map(|&c| trace[c].clone()).collect(),
            current: None,
            done: VecDeque::new(),
            spare: Vec::new(),
            values: vec![0.0; columns.len()],
            trig: vec![(0.0, 0.0); orders.len()],
            out: vec![0.0; orders.len() * (2 + 2 * columns.len())],
            windows: 0,
        }
    }

    /// The orders tracked, ascending as given.
    pub fn orders(&self) -> &[u32] {
        &self.orders
    }

    /// The tracked trace channels.
    pub fn tracked(&self) -> &[Channel] {
        &self.channels
    }

    /// Windows fitted so far.
    pub fn windows(&self) -> u64 {
        self.windows
    }

    /// The channels of a tracking row (SPEC §6): per order k, `tracking/order<k>/time`,
    /// `…/speed_hz`, then for every tracked channel `…/<path>/amplitude` and `…/phase_deg`.
    pub fn channels(&self) -> Vec<Channel> {
        let mut v = Vec::with_capacity(self.out.len());
        for &k in &self.orders {
            let g = format!("tracking/order{k}");
            v.push(Channel::nested(
                format!("{g}/time"),
                "s",
                format!("order {k} tracking window centre (mean time of its steps)"),
            ));
            v.push(Channel::nested(
                format!("{g}/speed_hz"),
                "Hz",
                format!("order {k} tracking window mean rotor speed"),
            ));
            for c in &self.channels {
                v.push(Channel::nested(
                    format!("{g}/{}/amplitude", c.path),
                    &c.units,
                    format!("order {k} amplitude of {}", c.long_name),
                ));
                v.push(Channel::nested(
                    format!("{g}/{}/phase_deg", c.path),
                    "deg",
                    format!(
                        "order {k} phase of {} (y = A cos(k Phi + phase))",
                        c.long_name
                    ),
                ));
            }
        }
        v
    }

    /// Index in a tracking row of order `k`'s amplitude of the tracked channel at `path`
    /// (the phase follows it); `None` if either is not tracked.
    pub fn amplitude_index(&self, order: u32, path: &str) -> Option<usize> {
        let o = self.orders.iter().position(|&k| k == order)?;
        let j = self.channels.iter().position(|c| c.path == path)?;
        Some(o * (2 + 2 * self.channels.len()) + 2 + 2 * j)
    }

    /// Index in a tracking row of order `k`'s window time (speed follows it).
    pub fn time_index(&self, order: u32) -> Option<usize> {
        let o = self.orders.iter().position(|&k| k == order)?;
        Some(o * (2 + 2 * self.channels.len()))
    }

    /// Add the trace row of a step (every step, in order). Returns the tracking row
    /// ([`Self::channels`]) when the step completes a revolution that completes a window.
    pub fn step(&mut self, row: &[f64]) -> Option<&[f64]> {
        let t = row[self.layout.time];
        let phi = row[self.layout.phase_rad];
        let rev = (phi / (2.0 * PI)).floor().max(0.0) as u64;
        let mut emitted = false;
        match &self.current {
            Some(b) if b.rev == rev => {}
            Some(_) => {
                let mut fresh = self
                    .spare
                    .pop()
                    .unwrap_or_else(|| Block::new(self.orders.len(), self.columns.len()));
                fresh.reset(rev, t);
                let full = self.current.replace(fresh).expect("a current block");
                self.done.push_back(full);
                if self.done.len() > self.window_rev {
                    let old = self.done.pop_front().expect("a block");
                    self.spare.push(old);
                }
                if self.done.len() == self.window_rev {
                    emitted = self.fit();
                }
            }
            None => {
                let mut b = Block::new(self.orders.len(), self.columns.len());
                b.reset(rev, t);
                self.current = Some(b);
            }
        }
        self.accumulate(row, t, phi);
        emitted.then_some(self.out.as_slice())
    }

    fn accumulate(&mut self, row: &[f64], t: f64, phi: f64) {
        for (v, &c) in self.values.iter_mut().zip(&self.columns) {
            *v = row[c];
        }
        for (tr, &k) in self.trig.iter_mut().zip(&self.orders) {
            let (s, c) = (k as f64 * phi).sin_cos();
            *tr = (c, s);
        }
        let speed = row[self.layout.speed_hz];
        let b = self.current.as_mut().expect("a current block");
        let tau = t - b.t0;
        b.n += 1.0;
        b.tau += tau;
        b.tau2 += tau * tau;
        b.speed += speed;
        for ((y1, yt), &y) in b.y1.iter_mut().zip(b.yt.iter_mut()).zip(&self.values) {
            *y1 += y;
            *yt += y * tau;
        }
        for (o, &(c, s)) in self.trig.iter().enumerate() {
            let g = &mut b.gram[o];
            g.cc += c * c;
            g.cs += c * s;
            g.ss += s * s;
            g.c += c;
            g.s += s;
            g.ct += c * tau;
            g.st += s * tau;
            for ((yc, ys), &y) in b.yc[o].iter_mut().zip(b.ys[o].iter_mut()).zip(&self.values) {
                *yc += y * c;
                *ys += y * s;
            }
        }
    }

    /// Fit the window of the complete blocks into `out`; false if it is degenerate.
    fn fit(&mut self) -> bool {
        let n: f64 = self.done.iter().map(|b| b.n).sum();
        if n < 4.0 {
            return false;
        }
        // window centre: the mean time of its steps, Σ (t_b N_b + Σ τ) / N
        let tc = self.done.iter().map(|b| b.t0 * b.n + b.tau).sum::<f64>() / n;
        let speed = self.done.iter().map(|b| b.speed).sum::<f64>() / n;
        let m = self.columns.len();
        let width = 2 + 2 * m;
        let mut any = false;
        for o in 0..self.orders.len() {
            let mut g = Matrix4::<f64>::zeros();
            for b in &self.done {
                let d = b.t0 - tc;
                let q = &b.gram[o];
                g[(0, 0)] += q.cc;
                g[(0, 1)] += q.cs;
                g[(1, 1)] += q.ss;
                g[(0, 2)] += q.c;
                g[(1, 2)] += q.s;
                g[(2, 2)] += b.n;
                g[(0, 3)] += q.ct + d * q.c;
                g[(1, 3)] += q.st + d * q.s;
                g[(2, 3)] += b.tau + d * b.n;
                g[(3, 3)] += b.tau2 + 2.0 * d * b.tau + d * d * b.n;
            }
            for r in 0..4 {
                for c in 0..r {
                    g[(r, c)] = g[(c, r)];
                }
            }
            let base = o * width;
            self.out[base] = tc;
            self.out[base + 1] = speed;
            let chol = g.cholesky();
            for j in 0..m {
                let (amp, phase) = match &chol {
                    Some(ch) => {
                        let mut r = Vector4::zeros();
                        for b in &self.done {
                            let d = b.t0 - tc;
                            r[0] += b.yc[o][j];
                            r[1] += b.ys[o][j];
                            r[2] += b.y1[j];
                            r[3] += b.yt[j] + d * b.y1[j];
                        }
                        let x = ch.solve(&r);
                        (x[0].hypot(x[1]), -x[1].atan2(x[0]).to_degrees())
                    }
                    None => (f64::NAN, f64::NAN),
                };
                self.out[base + 2 + 2 * j] = amp;
                self.out[base + 3 + 2 * j] = phase;
            }
            any |= chol.is_some();
        }
        if any {
            self.windows += 1;
        }
        any
    }
}
