//! Campbell-style interference: a natural frequency `f_n` is excited when some load order k
//! at a rotor speed `s` of the operating band or of the rotor's speed programme gives
//! `k·s` within ±[`MARGIN`] of it, i.e. when `[f_n / ((1 + MARGIN) k), f_n / ((1 − MARGIN) k)]`
//! meets the speed range.

use super::modes::ComplexMode;

/// Relative distance between a natural frequency and an order × speed that counts as
/// interference (±10 %).
pub const MARGIN: f64 = 0.10;

/// One natural frequency near an order × speed of a range.
#[derive(Debug, Clone, PartialEq)]
pub struct Interference {
    /// Index of the mode (from 0).
    pub mode: usize,
    /// Its natural frequency (Hz).
    pub f_hz: f64,
    /// The load order.
    pub order: u32,
    /// Which range (e.g. "the operating band" or "the run-up's speeds").
    pub range: String,
    /// The range of rotor speeds (Hz).
    pub speeds: (f64, f64),
    /// The speed in the range closest to coincidence `k·s = f_n` (Hz).
    pub speed_hz: f64,
    /// `(f_n − k·s) / (k·s)` at that speed.
    pub detuning: f64,
}

/// Every mode of positive frequency within ±[`MARGIN`] of `order × speed` for some speed of
/// some named range `(name, (lo, hi))`, by range, then order, then mode.
pub fn interferences(
    modes: &[ComplexMode],
    orders: &[u32],
    ranges: &[(String, (f64, f64))],
) -> Vec<Interference> {
    let mut out = Vec::new();
    for (name, (lo, hi)) in ranges {
        for &k in orders {
            let k_f = f64::from(k);
            for (i, m) in modes.iter().enumerate() {
                let f = m.f_hz();
                if f <= 0.0 {
                    continue;
                }
                let (s_lo, s_hi) = (f / ((1.0 + MARGIN) * k_f), f / ((1.0 - MARGIN) * k_f));
                if s_hi < *lo || s_lo > *hi {
                    continue;
                }
                let s = (f / k_f).clamp(*lo, *hi);
                if s <= 0.0 {
                    continue;
                }
                out.push(Interference {
                    mode: i,
                    f_hz: f,
                    order: k,
                    range: name.clone(),
                    speeds: (*lo, *hi),
                    speed_hz: s,
                    detuning: (f - k_f * s) / (k_f * s),
                });
            }
        }
    }
    out
}
