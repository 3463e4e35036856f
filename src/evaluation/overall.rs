//! Overall (broadband) levels from the signal itself (SPEC §7, issue 19 point 3): per observed
//! point and axis, the overall RMS velocity (mm/s) and the overall acceleration level over each
//! window — every order and the transient together — in the ISO 20816 frequency range. The
//! velocity zones judge this overall value (the per-order tables stay, unzoned).
//!
//! # Windows
//!
//! The same windows as order tracking's fixed rule (`super::tracking`): steps are grouped by
//! revolution `⌊Φ/2π⌋`, and when a revolution completes, the last `W = window_rev` complete
//! revolutions are one window (centre: the mean time of its steps; speed: their mean speed).
//!
//! # Method
//!
//! For each window and channel (the point's velocity and acceleration along the axis, built
//! from the step's signals exactly as the trace channel is):
//!
//! 1. remove the mean and the linear trend (least squares over the window's samples `x_n`);
//! 2. multiply by the periodic Hann window `w_n = ½ (1 − cos 2πn/N)`, `n = 0 … N−1`, and
//!    zero-pad to `M = 2^⌈log₂ N⌉`;
//! 3. FFT (`realfft`: real input, the half spectrum `k = 0 … M/2`, each bin but `0` and `M/2`
//!    standing for itself and its mirror `M − k`): `X_k = Σ_n w_n x_n e^{−2πi kn/M}`, bin
//!    frequency `|f_k| = min(k, M−k)/(M h)` (h the time step);
//! 4. mean square in the range: `x²_rms = Σ_{lo ≤ |f_k| ≤ hi} |X_k|² / (M Σ_n w_n²)` — Parseval
//!    (`Σ_k |X_k|² = M Σ_n (w_n x_n)²`) with the Hann power correction `Σ w²` (`Σ (w x)² ≈
//!    mean(x²) Σ w²`, exact for a sinusoid with a whole number of cycles in the window above
//!    one cycle). Both signs of frequency are summed, so a sinusoid `A cos ωt` in the range gives
//!    `A/√2`. Hann's leakage falls off as the sixth power of the distance in bins, so a
//!    component three bins (3/window length) or more outside the range is excluded to ~1e−4 of
//!    its energy, one inside is kept likewise.
//!
//! **Range**: `[evaluation] overall_range_hz = [lo, hi]` when given; otherwise ISO 20816:
//! 10–1000 Hz, or 2–1000 Hz for a window whose rotor speed is below 10 Hz (600 rpm). Bins above
//! the Nyquist frequency `1/(2h)` do not exist: the range is cut there.
//!
//! **Figures**: overall velocity `1000 · v_rms` (mm/s RMS); overall acceleration level
//! `20 log10(a_rms / a0)` with the case's RMS reference, `20 log10(√2 a_rms / a0)` (the
//! equivalent sine's peak) with a peak reference.

use std::f64::consts::PI;

use num_complex::Complex64;

use crate::channel::{ChannelId, ChannelIndex, Dof, Quantity};
use crate::model::{Evaluation, Model};
use crate::time::StepSignals;

/// ISO 20816's range (Hz) at a rotor speed (Hz): 10–1000, or 2–1000 below 10 Hz (600 rpm).
pub fn iso_range_hz(speed_hz: f64) -> (f64, f64) {
    if speed_hz < 10.0 {
        (2.0, 1000.0)
    } else {
        (10.0, 1000.0)
    }
}

/// The RMS of `x` (samples every `h` s) in the frequency range `[lo, hi]` Hz by the module's
/// method (detrend, Hann, zero-padded FFT, Parseval with the Hann power correction).
///
/// ```
/// use rheodyn::evaluation::overall::band_rms;
/// let h = 1e-3;
/// let x: Vec<f64> = (0..1000)
///     .map(|n| 3.0 * (2.0 * std::f64::consts::PI * 30.0 * n as f64 * h).cos() + 0.7 + 2.0 * n as f64 * h)
///     .collect();
/// let r = band_rms(&x, h, 10.0, 1000.0);
/// assert!((r / (3.0 / 2f64.sqrt()) - 1.0).abs() < 1e-3, "{r}");
/// ```
pub fn band_rms(x: &[f64], h: f64, lo: f64, hi: f64) -> f64 {
    let n = x.len();
    if n < 3 {
        return f64::NAN;
    }
    let nf = n as f64;
    let tm = 0.5 * (nf - 1.0);
    let m = n.next_power_of_two();
    SPECTRA.with(|cell| {
        let sp = &mut *cell.borrow_mut();
        if sp.windows.len() > WINDOWS_KEPT {
            sp.windows.clear();
        }
        let window = sp.windows.entry(n).or_insert_with(|| {
            let hann: Vec<f64> = (0..n)
                .map(|i| 0.5 * (1.0 - (2.0 * PI * i as f64 / nf).cos()))
                .collect();
            let power = hann.iter().map(|w| w * w).sum();
            let centred: Vec<f64> = (0..n).map(|i| i as f64 - tm).collect();
            // Σ (i − t_m)² = n (n² − 1) / 12, summed as the direct sum does
            let spread = centred.iter().map(|d| d * d).sum();
            Window {
                hann,
                centred,
                power,
                spread,
            }
        });
        // least-squares mean and slope against the centred index (Σ d_i = 0, so
        // Σ d_i (x_i − x̄) = Σ d_i x_i)
        let (sx, sxt) = sum_and_moment(x, &window.centred);
        let xm = sx / nf;
        let slope = sxt / window.spread;
        let plan = sp.planner.plan_fft_forward(m);
        sp.input.clear();
        sp.input.resize(m, 0.0);
        for (((y, &v), &w), &d) in sp
            .input
            .iter_mut()
            .zip(x)
            .zip(&window.hann)
            .zip(&window.centred)
        {
            *y = w * (v - xm - slope * d);
        }
        sp.output.resize(m / 2 + 1, Complex64::new(0.0, 0.0));
        sp.scratch
            .resize(plan.get_scratch_len(), Complex64::new(0.0, 0.0));
        if plan
            .process_with_scratch(&mut sp.input, &mut sp.output, &mut sp.scratch)
            .is_err()
        {
            return f64::NAN;
        }
        let df = 1.0 / (m as f64 * h);
        let hi = hi.min(0.5 / h);
        // the bins with lo ≤ k df ≤ hi; k and M − k (both signs of frequency) have |f| = k df,
        // so the half spectrum counts twice, except k = 0 and k = M/2 (their own mirrors)
        let first = (lo / df).ceil().max(0.0) as usize;
        let end = if hi >= 0.0 {
            ((hi / df).floor() as usize + 1).min(m / 2 + 1)
        } else {
            0
        };
        // the bins strictly between 0 and M/2 twice (four partial sums), those two once
        let a = first.clamp(1, m / 2);
        let inner = &sp.output[a..end.clamp(a, m / 2)];
        let mut part = [0.0f64; 4];
        let chunks = inner.chunks_exact(4);
        let rest: f64 = chunks.remainder().iter().map(|z| z.norm_sqr()).sum();
        for c in chunks {
            for (p, z) in part.iter_mut().zip(c) {
                *p += z.norm_sqr();
            }
        }
        let mut sum = 2.0 * ((part[0] + part[1]) + (part[2] + part[3]) + rest);
        if first == 0 && end > 0 {
            sum += sp.output[0].norm_sqr();
        }
        if first <= m / 2 && end > m / 2 {
            sum += sp.output[m / 2].norm_sqr();
        }
        (sum / (m as f64 * window.power)).sqrt()
    })
}

/// `(Σ x_i, Σ d_i x_i)` with eight partial sums each (independent lanes, so that the loop
/// vectorises instead of waiting on one addition after another).
fn sum_and_moment(x: &[f64], d: &[f64]) -> (f64, f64) {
    let (mut s, mut t) = ([0.0f64; 8], [0.0f64; 8]);
    let (xc, dc) = (x.chunks_exact(8), d.chunks_exact(8));
    let (xr, dr) = (xc.remainder(), dc.remainder());
    for (xb, db) in xc.zip(dc) {
        for i in 0..8 {
            s[i] += xb[i];
            t[i] += db[i] * xb[i];
        }
    }
    let (mut sx, mut sxt) = (s.iter().sum::<f64>(), t.iter().sum::<f64>());
    for (v, e) in xr.iter().zip(dr) {
        sx += v;
        sxt += e * v;
    }
    (sx, sxt)
}

/// What [`band_rms`] keeps of a window length `n`: the periodic Hann window, the centred
/// index `i − (n−1)/2` the trend is fitted against, `Σ w²` and `Σ (i − (n−1)/2)²`.
struct Window {
    hann: Vec<f64>,
    centred: Vec<f64>,
    power: f64,
    spread: f64,
}

/// The per-thread FFT plans (by length), the [`Window`]s by length and the buffers of
/// [`band_rms`]: sized once, reused by every window (a run-up's windows differ in length by a
/// step or a few as the speed changes).
struct Spectra {
    planner: realfft::RealFftPlanner<f64>,
    windows: std::collections::HashMap<usize, Window>,
    input: Vec<f64>,
    output: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

/// Window lengths whose [`Window`] [`band_rms`] keeps (~26 kB each at 1600 samples).
const WINDOWS_KEPT: usize = 512;

thread_local! {
    static SPECTRA: std::cell::RefCell<Spectra> = std::cell::RefCell::new(Spectra {
        planner: realfft::RealFftPlanner::new(),
        windows: std::collections::HashMap::new(),
        input: Vec::new(),
        output: Vec::new(),
        scratch: Vec::new(),
    });
}

/// A channel as a combination of the step's signals (index, coefficient).
type Combo = Vec<(usize, f64)>;

/// One window's overall figures, per point and axis (the order of [`OverallBuilder::axes`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OverallWindow {
    /// Centre time (s).
    pub t: f64,
    /// Mean rotor speed (Hz).
    pub speed_hz: f64,
    /// The range used (Hz).
    pub range_hz: (f64, f64),
    /// Overall RMS velocity (mm/s) per axis.
    pub velocity_mm_s: Vec<f64>,
    /// Overall RMS acceleration (m/s²) per axis.
    pub accel_rms: Vec<f64>,
}

/// Computes the overall figures of every window from the steps (module docs).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OverallBuilder {
    window_rev: usize,
    range_hz: Option<(f64, f64)>,
    /// Per point and axis: (channel id of the acceleration, combo of velocity, combo of
    /// acceleration).
    axes: Vec<(ChannelId, Combo, Combo)>,
    /// Per axis: observed point and axis index.
    where_: Vec<(usize, usize)>,
    /// Per complete or current revolution: its index, the steps' times and speeds, and per
    /// axis the velocity and acceleration samples.
    revs: std::collections::VecDeque<Rev>,
    h: f64,
    last: Option<OverallWindow>,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct Rev {
    index: i64,
    t: Vec<f64>,
    speed: Vec<f64>,
    vel: Vec<Vec<f64>>,
    acc: Vec<Vec<f64>>,
}

impl OverallBuilder {
    /// For `model`'s observed points in a trace of `index` with the combinations `map`
    /// ([`crate::time::Integrator::trace_map`]), steps of `h` s, judged by `evaluation`.
    pub fn new(
        model: &Model,
        evaluation: &Evaluation,
        index: &ChannelIndex,
        map: &[Vec<(usize, f64)>],
        h: f64,
    ) -> OverallBuilder {
        let vertical = model.vertical.index();
        let mut axis_order = vec![vertical];
        axis_order.extend((0..3).filter(|&a| a != vertical));
        let mut axes = Vec::new();
        let mut where_ = Vec::new();
        for p in 0..model.observers.len() {
            for &a in &axis_order {
                let ax = Dof::TRANSLATIONS[a];
                let acc = ChannelId::point(p, Quantity::Acceleration, ax);
                let vel = ChannelId::point(p, Quantity::Velocity, ax);
                if let (Some(ci), Some(vi)) = (index.get(acc), index.get(vel)) {
                    axes.push((acc, map[vi].clone(), map[ci].clone()));
                    where_.push((p, a));
                }
            }
        }
        OverallBuilder {
            window_rev: evaluation.window_rev.max(1) as usize,
            range_hz: evaluation.overall_range_hz,
            axes,
            where_,
            revs: Default::default(),
            h,
            last: None,
        }
    }

    /// The acceleration channel, observed point and axis index of every axis, in window order.
    pub fn axes(&self) -> Vec<(ChannelId, usize, usize)> {
        self.axes
            .iter()
            .zip(&self.where_)
            .map(|(a, &(p, x))| (a.0, p, x))
            .collect()
    }

    /// A step; the window's figures when it completes one.
    pub fn step(&mut self, s: &StepSignals<'_>) -> Option<&OverallWindow> {
        if self.axes.is_empty() {
            return None;
        }
        let index = (s.phase_rad / (2.0 * PI)).floor() as i64;
        let mut done = false;
        if self.revs.back().is_none_or(|r| r.index != index) {
            // the revolution at the back is complete: a window when there are W of them
            if self.revs.len() >= self.window_rev {
                self.last = Some(self.window());
                done = true;
            }
            let n = self.axes.len();
            self.revs.push_back(Rev {
                index,
                t: Vec::new(),
                speed: Vec::new(),
                vel: vec![Vec::new(); n],
                acc: vec![Vec::new(); n],
            });
            while self.revs.len() > self.window_rev {
                self.revs.pop_front();
            }
        }
        let r = self.revs.back_mut().expect("a revolution");
        r.t.push(s.t);
        r.speed.push(s.speed_hz);
        for (i, (_, v, a)) in self.axes.iter().enumerate() {
            r.vel[i].push(v.iter().map(|&(j, c)| c * s.basis[j]).sum());
            r.acc[i].push(a.iter().map(|&(j, c)| c * s.basis[j]).sum());
        }
        if done {
            self.last.as_ref()
        } else {
            None
        }
    }

    /// The window of the last `W` complete revolutions (every one kept, before the new one).
    fn window(&self) -> OverallWindow {
        let revs: Vec<&Rev> = self.revs.iter().collect();
        let n: usize = revs.iter().map(|r| r.t.len()).sum();
        let t = revs.iter().flat_map(|r| r.t.iter()).sum::<f64>() / n as f64;
        let speed = revs.iter().flat_map(|r| r.speed.iter()).sum::<f64>() / n as f64;
        let range = self.range_hz.unwrap_or_else(|| iso_range_hz(speed));
        // one buffer for every axis' samples in turn
        let mut x = Vec::with_capacity(n);
        let (lo, hi) = range;
        let mut rms = |i: usize, acc: bool| -> f64 {
            x.clear();
            for r in &revs {
                x.extend_from_slice(if acc { &r.acc[i] } else { &r.vel[i] });
            }
            band_rms(&x, self.h, lo, hi)
        };
        let velocity_mm_s = (0..self.axes.len()).map(|i| 1e3 * rms(i, false)).collect();
        let accel_rms = (0..self.axes.len()).map(|i| rms(i, true)).collect();
        OverallWindow {
            t,
            speed_hz: speed,
            range_hz: range,
            velocity_mm_s,
            accel_rms,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The module's formula evaluated term by term (a direct DFT of the detrended, windowed,
    /// zero-padded samples over every bin of both signs): the reference for the FFT path.
    fn band_rms_direct(x: &[f64], h: f64, lo: f64, hi: f64) -> f64 {
        let n = x.len();
        let nf = n as f64;
        let tm = 0.5 * (nf - 1.0);
        let xm = x.iter().sum::<f64>() / nf;
        let stt: f64 = (0..n).map(|i| (i as f64 - tm).powi(2)).sum();
        let sxt: f64 = (0..n).map(|i| (i as f64 - tm) * (x[i] - xm)).sum();
        let slope = sxt / stt;
        let m = n.next_power_of_two();
        let w: Vec<f64> = (0..n)
            .map(|i| 0.5 * (1.0 - (2.0 * PI * i as f64 / nf).cos()))
            .collect();
        let y: Vec<f64> = (0..n)
            .map(|i| w[i] * (x[i] - xm - slope * (i as f64 - tm)))
            .collect();
        let hi = hi.min(0.5 / h);
        let mut sum = 0.0;
        for k in 0..m {
            let f = k.min(m - k) as f64 / (m as f64 * h);
            if f < lo || f > hi {
                continue;
            }
            let z: Complex64 = y
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    v * Complex64::from_polar(1.0, -2.0 * PI * (k * i % m) as f64 / m as f64)
                })
                .sum();
            sum += z.norm_sqr();
        }
        (sum / (m as f64 * w.iter().map(|v| v * v).sum::<f64>())).sqrt()
    }

    #[test]
    fn band_rms_equals_the_direct_sum_over_the_bins() {
        let h = 1e-3;
        // a broadband signal: tones in and out of the range, a trend, a deterministic
        // pseudo-random part; lengths that pad (300 -> 512) and that do not (256)
        for n in [300usize, 256, 37] {
            let x: Vec<f64> = (0..n)
                .map(|i| {
                    let t = i as f64 * h;
                    3.0 * (2.0 * PI * 30.0 * t).cos()
                        + 0.5 * (2.0 * PI * 4.0 * t).sin()
                        + 0.2 * (2.0 * PI * 450.0 * t).cos()
                        + 0.7
                        + 2.0 * t
                        + ((i * 7919 % 101) as f64 / 101.0 - 0.5)
                })
                .collect();
            for (lo, hi) in [(10.0, 1000.0), (2.0, 1000.0), (0.0, 100.0), (50.0, 200.0)] {
                let fast = band_rms(&x, h, lo, hi);
                let direct = band_rms_direct(&x, h, lo, hi);
                assert!(
                    (fast - direct).abs() <= 1e-12 * direct.max(1e-300),
                    "n = {n}, [{lo}, {hi}]: {fast} vs {direct}"
                );
            }
        }
    }
}
