//! Campbell-style interference: a natural frequency `f_n` is excited when some load order k
//! at a rotor speed `s` of a speed range gives `k·s` within ±[`MARGIN`] of it, i.e. when
//! `[f_n / ((1 + MARGIN) k), f_n / ((1 − MARGIN) k)]` meets the speed range.
//!
//! Which speeds count ([`campbell`]): the machine *operates* at the holds of its speed
//! programme and in `[evaluation] band_hz`; it only *passes* the speeds of a ramp.
//! * The programme splits into segments ([`Rotor::segments`]): a constant `speed_hz` is one
//!   hold; a run-up (or run-down) is one ramp, then a hold at its final speed; a profile is a
//!   ramp between each two points of different speeds, a hold between two points of the same
//!   speed, and a hold at its last speed. A hold at 0 Hz excites nothing and is left out.
//! * **Interference** ([`Interference`]) is judged only against the operating ranges
//!   ([`operating_ranges`]): every hold's speed and the band.
//! * **Passages** ([`Passage`]): every time `t` at which a ramp's order-k excitation `k·f(t)`
//!   crosses a natural frequency, `f(t) = f_n / k`, on the segment's straight line
//!   `t = t_i + (f_n/k − f_i) (t_{i+1} − t_i) / (f_{i+1} − f_i)` (for a run-up from rest at
//!   rate `r`, `t = f_n / (k r)`), ends included. Passing through a mode on the way is
//!   expected, not a warning.

use super::modes::ComplexMode;
use crate::model::Rotor;
pub use crate::model::{Segment, SegmentKind};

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

/// The speed ranges the machine operates in (module docs): every hold of the programme above
/// 0 Hz, named by its speed and times, and `[evaluation] band_hz`, as rotor speeds (Hz).
pub fn operating_ranges(
    rotor: Option<&Rotor>,
    band_hz: Option<(f64, f64)>,
) -> Vec<(String, (f64, f64))> {
    let mut out = Vec::new();
    if let Some(r) = rotor {
        for s in r.segments() {
            if s.kind != SegmentKind::Hold || s.f0 <= 0.0 {
                continue;
            }
            let name = if matches!(r, Rotor::Constant { .. }) {
                "the constant speed".to_string()
            } else if s.t1.is_infinite() {
                format!(
                    "the hold from t = {} s",
                    crate::output::number::sig(s.t0, 6)
                )
            } else {
                format!(
                    "the hold at t = {}–{} s",
                    crate::output::number::sig(s.t0, 6),
                    crate::output::number::sig(s.t1, 6)
                )
            };
            out.push((name, (s.f0, s.f0)));
        }
    }
    if let Some(b) = band_hz {
        out.push(("[evaluation] band_hz".to_string(), b));
    }
    out
}

/// A ramp of the programme passing through a natural frequency with one load order.
#[derive(Debug, Clone, PartialEq)]
pub struct Passage {
    /// Index of the mode (from 0).
    pub mode: usize,
    /// Its natural frequency (Hz).
    pub f_hz: f64,
    /// The load order.
    pub order: u32,
    /// Run-up or coast-down.
    pub kind: SegmentKind,
    /// When `order × speed` equals the natural frequency (s).
    pub t_s: f64,
    /// The rotor speed then, `f_hz / order` (Hz).
    pub speed_hz: f64,
}

/// Every crossing of a positive natural frequency by `order × speed` on the ramps of
/// `segments`, by order, then time.
pub fn passages(modes: &[ComplexMode], orders: &[u32], segments: &[Segment]) -> Vec<Passage> {
    let mut out = Vec::new();
    for &k in orders {
        let mut of_order = Vec::new();
        for (i, m) in modes.iter().enumerate() {
            let f = m.f_hz();
            if f <= 0.0 {
                continue;
            }
            let s = f / f64::from(k);
            for seg in segments {
                if let Some(t) = seg.time_at(s) {
                    of_order.push(Passage {
                        mode: i,
                        f_hz: f,
                        order: k,
                        kind: seg.kind,
                        t_s: t,
                        speed_hz: s,
                    });
                }
            }
        }
        of_order.sort_by(|a, b| a.t_s.total_cmp(&b.t_s).then(a.mode.cmp(&b.mode)));
        // a mode at a breakpoint between two ramps of the same direction is one passage
        of_order.dedup_by(|b, a| a.mode == b.mode && a.kind == b.kind && a.t_s == b.t_s);
        out.extend(of_order);
    }
    out
}

/// The modes a speed programme passes and those it operates near (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Campbell {
    /// Crossings on the ramps ([`passages`]): expected, not warnings.
    pub passages: Vec<Passage>,
    /// Modes within ±[`MARGIN`] of an order × speed of a hold or of the band
    /// ([`interferences`] over [`operating_ranges`]).
    pub interferences: Vec<Interference>,
}

/// The passages and interferences of `modes` for the load `orders` of a case, its speed
/// programme `rotor` and its `[evaluation] band_hz` (module docs).
pub fn campbell(
    modes: &[ComplexMode],
    orders: &[u32],
    rotor: Option<&Rotor>,
    band_hz: Option<(f64, f64)>,
) -> Campbell {
    let segments = rotor.map(Rotor::segments).unwrap_or_default();
    Campbell {
        passages: passages(modes, orders, &segments),
        interferences: interferences(modes, orders, &operating_ranges(rotor, band_hz)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::SpeedProfile;

    #[test]
    fn a_profile_splits_into_ramps_and_holds() {
        let p = SpeedProfile::new(&[(0.0, 0.0), (20.0, 50.0), (40.0, 50.0), (50.0, 0.0)])
            .expect("profile");
        let s = Rotor::Profile(p).segments();
        let kinds: Vec<SegmentKind> = s.iter().map(|s| s.kind).collect();
        use SegmentKind::*;
        assert_eq!(kinds, [RunUp, Hold, CoastDown, Hold]);
        assert_eq!((s[1].t0, s[1].t1, s[1].f0), (20.0, 40.0, 50.0));
        assert!(s[3].t1.is_infinite() && s[3].f0 == 0.0);
        // 10 Hz on the way up at 20·10/50 = 4 s, on the way down at 40 + 10·40/50 = 48 s
        assert_eq!(s[0].time_at(10.0), Some(4.0));
        assert_eq!(s[2].time_at(10.0), Some(48.0));
        assert_eq!(s[1].time_at(50.0), None);
        // the hold at 0 Hz is no operating range; the hold at 50 Hz is
        let r = operating_ranges(
            Some(&Rotor::Profile(
                SpeedProfile::new(&[(0.0, 0.0), (20.0, 50.0), (40.0, 50.0), (50.0, 0.0)]).unwrap(),
            )),
            None,
        );
        assert_eq!(r.len(), 1, "{r:?}");
        assert_eq!(r[0].1, (50.0, 50.0));
    }

    #[test]
    fn a_constant_speed_is_one_hold() {
        let s = Rotor::Constant { speed_hz: 30.0 }.segments();
        assert_eq!(s.len(), 1);
        assert_eq!(s[0].kind, SegmentKind::Hold);
        assert_eq!((s[0].t0, s[0].f0), (0.0, 30.0));
        assert!(s[0].t1.is_infinite());
    }
}
