//! Waterfall (order analysis) of one channel of a run (issue 25 item 2): the amplitude
//! spectrum of the signal in consecutive windows, each tagged with its mean rotor speed, for
//! `simulate --waterfall` ([`crate::output::waterfall_plot`] draws it).
//!
//! # Windows
//!
//! The samples are the written rows (every `every`-th step: sample interval `h = dt · every`).
//! A window is `N = round(T/h)` consecutive samples, `T` the window length (`simulate` uses
//! [`WINDOW_S`] = 1 s, or a quarter of the run when that is shorter), so the bins are
//! `Δf = 1/(N h)` apart (1 Hz at 1 s); consecutive windows overlap by 50 % (a new window
//! every `⌊N/2⌋` samples). Each window's time and speed are the means over its samples.
//!
//! # Spectrum
//!
//! 1. remove the window's mean;
//! 2. multiply by the periodic Hann window `w_n = ½ (1 − cos 2πn/N)`, `n = 0 … N−1`;
//! 3. FFT (`realfft`, length N, no zero padding): `X_k = Σ_n w_n x_n e^{−2πi kn/N}`,
//!    `k = 0 … ⌊N/2⌋`, bin frequency `k Δf`;
//! 4. amplitude `A_k = 2 |X_k| / Σ_n w_n` (`Σ w_n = N/2`, the coherent gain): a sinusoid
//!    `A cos(2π f t + φ)` with `f` on a bin shows `A` at that bin; between two bins the
//!    largest of them shows between `A` and `0.85 A` (Hann's scalloping loss, at most
//!    1.42 dB), and the leakage of one component falls off as the third power of the distance
//!    in bins.
//!
//! Only the bins up to a chosen frequency (`max_hz`, at most the Nyquist frequency `1/(2h)`)
//! are kept, as `f32`.
//!
//! **Overall**: each window also carries the RMS of its samples in a frequency range by
//! [`super::overall::band_rms`] (detrended, Hann, Parseval with the power correction): the
//! case's `[evaluation] overall_range_hz`, or ISO 20816's 10–1000 Hz (2–1000 Hz below 10 Hz
//! rotor speed), cut at the Nyquist frequency — the overall level of the verdict
//! ([`super::overall`]) of this channel, over the waterfall's windows.
//!
//! # Memory
//!
//! At most [`MAX_WINDOWS`] spectra are kept: when a run has more, every second kept window is
//! dropped and from then on only every second window is computed (the stride doubles, as
//! often as needed), so a run of any length keeps at most `MAX_WINDOWS × (max_hz/Δf + 1)`
//! values, spread evenly over the run.

use std::sync::Arc;

use num_complex::Complex64;
use realfft::{RealFftPlanner, RealToComplex};

use super::overall::{band_rms, iso_range_hz};
use crate::model::LevelReference;

/// Window length of `simulate --waterfall` (s): 1 Hz resolution.
pub const WINDOW_S: f64 = 1.0;

/// The most spectra a waterfall keeps (module docs, memory).
pub const MAX_WINDOWS: usize = 400;

/// Why a waterfall cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WaterfallError {
    /// The sample interval or window length is not positive and finite.
    #[error("the sample interval ({h_s} s) and window length ({window_s} s) must be positive and finite")]
    NotPositive {
        /// Sample interval, s.
        h_s: f64,
        /// Window length, s.
        window_s: f64,
    },
    /// The window holds fewer than 8 samples.
    #[error("a window of {window_s} s holds {samples} samples of {h_s} s: at least 8 are needed")]
    TooShort {
        /// Window length, s.
        window_s: f64,
        /// Sample interval, s.
        h_s: f64,
        /// Samples per window.
        samples: usize,
    },
}

/// One window's spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowSpectrum {
    /// Mean time of the window's samples, s.
    pub t_s: f64,
    /// Mean rotor speed over the window, Hz.
    pub speed_hz: f64,
    /// Amplitude (the channel's units, peak) of bins `0, Δf, 2Δf, …` up to `max_hz`.
    pub amplitude: Vec<f32>,
    /// RMS of the window in the overall range (module docs), the channel's units.
    pub overall_rms: f64,
}

/// The waterfall of a run: every kept window's spectrum (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Spectra {
    /// Window length, s.
    pub window_s: f64,
    /// Samples per window.
    pub samples: usize,
    /// Bin spacing `Δf = 1/(N h)`, Hz.
    pub df_hz: f64,
    /// Every `stride`-th window is kept (1 unless the run had more than [`MAX_WINDOWS`]).
    pub stride: usize,
    /// The kept windows, in time order.
    pub windows: Vec<WindowSpectrum>,
}

/// Computes the waterfall from the samples as they come (module docs).
pub struct Waterfall {
    h: f64,
    n: usize,
    hop: usize,
    bins: usize,
    overall_range_hz: Option<(f64, f64)>,
    x: Vec<f64>,
    t: Vec<f64>,
    speed: Vec<f64>,
    fft: Arc<dyn RealToComplex<f64>>,
    hann: Vec<f64>,
    coherent: f64,
    input: Vec<f64>,
    output: Vec<Complex64>,
    scratch: Vec<Complex64>,
    /// Windows completed so far (kept or not).
    count: usize,
    stride: usize,
    windows: Vec<WindowSpectrum>,
}

impl std::fmt::Debug for Waterfall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Waterfall")
            .field("h", &self.h)
            .field("n", &self.n)
            .field("bins", &self.bins)
            .field("windows", &self.windows.len())
            .finish_non_exhaustive()
    }
}

impl Waterfall {
    /// For samples every `h_s` s, windows of `window_s` s, bins up to `max_hz` (cut at the
    /// Nyquist frequency), the overall range `overall_range_hz` (`None`: ISO 20816's).
    pub fn new(
        h_s: f64,
        window_s: f64,
        max_hz: f64,
        overall_range_hz: Option<(f64, f64)>,
    ) -> Result<Waterfall, WaterfallError> {
        if !(h_s > 0.0 && h_s.is_finite() && window_s > 0.0 && window_s.is_finite()) {
            return Err(WaterfallError::NotPositive { h_s, window_s });
        }
        let n = (window_s / h_s).round() as usize;
        if n < 8 {
            return Err(WaterfallError::TooShort {
                window_s,
                h_s,
                samples: n,
            });
        }
        let df = 1.0 / (n as f64 * h_s);
        let top = if max_hz.is_finite() && max_hz > 0.0 {
            ((max_hz / df).floor() as usize).min(n / 2)
        } else {
            n / 2
        };
        let hann: Vec<f64> = (0..n)
            .map(|i| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos()))
            .collect();
        let coherent = hann.iter().sum();
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
        Ok(Waterfall {
            h: h_s,
            n,
            hop: (n / 2).max(1),
            bins: top + 1,
            overall_range_hz,
            x: Vec::with_capacity(n),
            t: Vec::with_capacity(n),
            speed: Vec::with_capacity(n),
            scratch: fft.make_scratch_vec(),
            input: fft.make_input_vec(),
            output: fft.make_output_vec(),
            fft,
            hann,
            coherent,
            count: 0,
            stride: 1,
            windows: Vec::new(),
        })
    }

    /// Samples per window.
    pub fn samples(&self) -> usize {
        self.n
    }

    /// Bin spacing, Hz.
    pub fn df_hz(&self) -> f64 {
        1.0 / (self.n as f64 * self.h)
    }

    /// One sample: time (s), rotor speed (Hz), the channel's value.
    pub fn push(&mut self, t: f64, speed_hz: f64, value: f64) {
        self.x.push(value);
        self.t.push(t);
        self.speed.push(speed_hz);
        if self.x.len() < self.n {
            return;
        }
        if self.count.is_multiple_of(self.stride) {
            let w = self.window();
            self.windows.push(w);
            if self.windows.len() >= MAX_WINDOWS {
                // keep windows 0, 2, 4, … (of the kept ones): every (2 stride)-th of the run
                let mut i = 0;
                self.windows.retain(|_| {
                    i += 1;
                    i % 2 == 1
                });
                self.stride *= 2;
            }
        }
        self.count += 1;
        self.x.drain(..self.hop);
        self.t.drain(..self.hop);
        self.speed.drain(..self.hop);
    }

    fn window(&mut self) -> WindowSpectrum {
        let n = self.n as f64;
        let mean = self.x.iter().sum::<f64>() / n;
        for ((o, &x), &w) in self.input.iter_mut().zip(&self.x).zip(&self.hann) {
            *o = w * (x - mean);
        }
        let ok = self
            .fft
            .process_with_scratch(&mut self.input, &mut self.output, &mut self.scratch)
            .is_ok();
        let amplitude = (0..self.bins)
            .map(|k| {
                if !ok {
                    return f32::NAN;
                }
                // bin 0 (and N/2 for even N) is its own mirror: no factor 2
                let twice = if k == 0 || 2 * k == self.n { 1.0 } else { 2.0 };
                (twice * self.output[k].norm() / self.coherent) as f32
            })
            .collect();
        let speed_hz = self.speed.iter().sum::<f64>() / n;
        let (lo, hi) = self
            .overall_range_hz
            .unwrap_or_else(|| iso_range_hz(speed_hz));
        WindowSpectrum {
            t_s: self.t.iter().sum::<f64>() / n,
            speed_hz,
            amplitude,
            overall_rms: band_rms(&self.x, self.h, lo, hi),
        }
    }

    /// The kept windows (module docs); samples after the last full window are not used.
    pub fn finish(self) -> Spectra {
        Spectra {
            window_s: self.n as f64 * self.h,
            samples: self.n,
            df_hz: self.df_hz(),
            stride: self.stride,
            windows: self.windows,
        }
    }
}

/// The decibel scale of a waterfall's channel: an acceleration in the case's levels
/// (`20 log10(a/a0)`, [`LevelReference::level_db`]), any other channel re 1 of its units
/// (peak amplitude).
#[derive(Debug, Clone, PartialEq)]
pub enum LevelScale {
    /// An acceleration, in the case's levels.
    Acceleration(LevelReference),
    /// Another quantity, `20 log10(A / 1 unit)` of its peak amplitude `A`; the units.
    Units(String),
}

impl LevelScale {
    /// The level (dB) of a peak amplitude.
    pub fn amplitude_db(&self, amplitude: f64) -> f64 {
        match self {
            LevelScale::Acceleration(r) => r.level_db(amplitude),
            LevelScale::Units(_) => 20.0 * amplitude.log10(),
        }
    }
    /// The level (dB) of an RMS value: that of the equivalent sine's amplitude `√2 · rms` (as
    /// the verdict's overall level).
    pub fn rms_db(&self, rms: f64) -> f64 {
        self.amplitude_db(std::f64::consts::SQRT_2 * rms)
    }
    /// E.g. `dB re 2.8e-4 m/s² (peak)`.
    pub fn describe(&self) -> String {
        match self {
            LevelScale::Acceleration(r) => format!(
                "dB re {} m/s² ({})",
                crate::output::number::sig(r.reference_accel, 4),
                if r.peak { "peak" } else { "rms" }
            ),
            LevelScale::Units(u) => format!("dB re 1 {u} (peak)"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The bin and amplitude of the largest bin of a window.
    fn peak(w: &WindowSpectrum, df: f64) -> (f64, f64) {
        let (k, a) = w
            .amplitude
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap();
        (k as f64 * df, f64::from(*a))
    }

    #[test]
    fn a_sinusoid_on_a_bin_shows_its_amplitude_at_its_frequency() {
        // 1 kHz sampling, 1 s windows (1 Hz bins): 37 Hz, amplitude 2.5, offset 0.4
        let h = 1e-3;
        let mut w = Waterfall::new(h, 1.0, 200.0, Some((10.0, 100.0))).unwrap();
        assert_eq!((w.samples(), w.df_hz()), (1000, 1.0));
        for i in 0..5000 {
            let t = i as f64 * h;
            w.push(t, 12.0, 0.4 + 2.5 * (2.0 * PI * 37.0 * t + 0.3).cos());
        }
        let s = w.finish();
        // 5 s, 1 s windows every 0.5 s: 9 windows
        assert_eq!(s.windows.len(), 9);
        assert_eq!(s.windows[0].amplitude.len(), 201);
        for win in &s.windows {
            let (f, a) = peak(win, s.df_hz);
            assert_eq!(f, 37.0);
            assert!((a - 2.5).abs() < 1e-5, "{a}");
            // Hann: the neighbours hold A/2, the rest nothing (the offset removed)
            assert!((f64::from(win.amplitude[36]) - 1.25).abs() < 1e-5);
            assert!(f64::from(win.amplitude[0]) < 1e-9 && f64::from(win.amplitude[40]) < 1e-9);
            assert!((win.overall_rms - 2.5 / 2f64.sqrt()).abs() < 1e-3 * 2.5);
            assert_eq!(win.speed_hz, 12.0);
        }
        assert!((s.windows[0].t_s - 0.4995).abs() < 1e-12);
        assert!((s.windows[1].t_s - 0.9995).abs() < 1e-12);
    }

    #[test]
    fn between_bins_the_peak_is_within_the_scalloping_loss() {
        let h = 1e-3;
        let mut w = Waterfall::new(h, 1.0, 200.0, None).unwrap();
        for i in 0..2000 {
            let t = i as f64 * h;
            w.push(t, 30.0, 1.0 * (2.0 * PI * 52.5 * t).cos());
        }
        let s = w.finish();
        for win in &s.windows {
            let (f, a) = peak(win, s.df_hz);
            assert!(f == 52.0 || f == 53.0, "{f}");
            // Hann's worst case, half a bin off: 2/π · 1/(1 − 1/4)/… = 0.8488 A
            assert!((a - 0.8488).abs() < 2e-3, "{a}");
        }
    }

    #[test]
    fn a_run_up_puts_each_order_at_its_multiple_of_the_window_speed() {
        // speed s(t) = 2 + 4 t Hz over 20 s; orders 1 and 3 with amplitudes 1 and 0.5
        let h = 5e-4;
        let rate = 4.0;
        let mut w = Waterfall::new(h, 0.5, 400.0, None).unwrap();
        for i in 0..40_000 {
            let t = i as f64 * h;
            let phi = 2.0 * PI * (2.0 * t + 0.5 * rate * t * t);
            w.push(t, 2.0 + rate * t, phi.cos() + 0.5 * (3.0 * phi).cos());
        }
        let s = w.finish();
        assert!(s.windows.len() > 70);
        for win in s.windows.iter().filter(|w| w.speed_hz > 10.0) {
            for (k, amp) in [(1.0, 1.0), (3.0, 0.5)] {
                let f = k * win.speed_hz;
                // the largest bin within ±3 bins of k·speed
                let b = (f / s.df_hz).round() as usize;
                let (kb, a) = (b - 3..=b + 3)
                    .map(|j| (j, f64::from(win.amplitude[j])))
                    .max_by(|x, y| x.1.total_cmp(&y.1))
                    .unwrap();
                assert!(
                    (kb as f64 * s.df_hz - f).abs() <= s.df_hz,
                    "order {k} at {} Hz, not {f}",
                    kb as f64 * s.df_hz
                );
                // the sweep across the window (k·4·0.5 = 2k Hz) spreads the energy a little
                assert!(a > 0.6 * amp && a < 1.01 * amp, "order {k}: {a}");
            }
        }
    }

    #[test]
    fn memory_is_bounded_by_doubling_the_stride() {
        let h = 1e-3;
        let mut w = Waterfall::new(h, 0.02, 100.0, None).unwrap();
        // 0.01 s hops: 100 000 samples are ~9 999 windows
        for i in 0..100_000 {
            let t = i as f64 * h;
            w.push(t, t, (2.0 * PI * 50.0 * t).sin());
        }
        let s = w.finish();
        assert!(s.windows.len() < MAX_WINDOWS && s.windows.len() >= MAX_WINDOWS / 2 - 1);
        assert!(s.stride >= 16, "{}", s.stride);
        // evenly spread: consecutive kept windows are `stride` hops apart
        for p in s.windows.windows(2) {
            let gap = p[1].t_s - p[0].t_s;
            assert!((gap - s.stride as f64 * 0.01).abs() < 1e-9, "{gap}");
        }
        assert!(s.windows.last().unwrap().t_s > 50.0);
    }

    #[test]
    fn bad_settings_are_errors() {
        assert!(matches!(
            Waterfall::new(0.0, 1.0, 10.0, None),
            Err(WaterfallError::NotPositive { .. })
        ));
        assert!(matches!(
            Waterfall::new(0.1, 0.5, 10.0, None),
            Err(WaterfallError::TooShort { samples: 5, .. })
        ));
    }
}
