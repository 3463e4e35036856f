//! Campbell-style interference: a natural frequency `f_n` is excited when some load order k
//! at a rotor speed `s` of a speed range gives `k·s` within ±[`MARGIN`] of it, i.e. when
//! `[f_n / ((1 + MARGIN) k), f_n / ((1 − MARGIN) k)]` meets the speed range.
//!
//! Which speeds count ([`campbell`]): the machine *operates* at the holds of its speed
//! programme and in `[evaluation] band_hz`; it only *passes* the speeds of a ramp.
//! * The programme splits into segments ([`programme_segments`]): a constant `speed_hz` is one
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

/// What a segment of the speed programme does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentKind {
    /// The speed rises.
    RunUp,
    /// The speed falls (a coast-down or run-down).
    CoastDown,
    /// The speed is constant.
    Hold,
}

impl SegmentKind {
    /// `run-up`, `coast-down` or `hold`.
    pub fn name(self) -> &'static str {
        match self {
            SegmentKind::RunUp => "run-up",
            SegmentKind::CoastDown => "coast-down",
            SegmentKind::Hold => "hold",
        }
    }
}

/// A straight piece of the speed programme, from `(from_s, from_hz)` to `(to_s, to_hz)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Ramp up, ramp down or hold.
    pub kind: SegmentKind,
    /// Start time (s).
    pub from_s: f64,
    /// End time (s); `f64::INFINITY` for the final hold (held to the end of any run).
    pub to_s: f64,
    /// Speed at the start (Hz).
    pub from_hz: f64,
    /// Speed at the end (Hz); equal to `from_hz` for a hold.
    pub to_hz: f64,
}

impl Segment {
    fn new(from_s: f64, from_hz: f64, to_s: f64, to_hz: f64) -> Segment {
        let kind = if to_hz > from_hz {
            SegmentKind::RunUp
        } else if to_hz < from_hz {
            SegmentKind::CoastDown
        } else {
            SegmentKind::Hold
        };
        Segment {
            kind,
            from_s,
            to_s,
            from_hz,
            to_hz,
        }
    }

    /// When the segment's speed is `speed_hz` (s), if it is ever (a ramp: on its line, ends
    /// included; a hold: never, it does not pass).
    pub fn time_at(&self, speed_hz: f64) -> Option<f64> {
        let (lo, hi) = (self.from_hz.min(self.to_hz), self.from_hz.max(self.to_hz));
        if self.kind == SegmentKind::Hold || speed_hz < lo || speed_hz > hi {
            return None;
        }
        let t = self.from_s
            + (speed_hz - self.from_hz) * (self.to_s - self.from_s) / (self.to_hz - self.from_hz);
        Some(t.clamp(self.from_s, self.to_s))
    }
}

/// The segments of a speed programme, in time order (module docs).
pub fn programme_segments(rotor: &Rotor) -> Vec<Segment> {
    let points: Vec<(f64, f64)> = match rotor {
        Rotor::Constant { speed_hz } => vec![(0.0, *speed_hz)],
        &Rotor::RunUp {
            from_hz,
            to_hz,
            duration_s,
        } => vec![(0.0, from_hz), (duration_s, to_hz)],
        Rotor::Profile(p) => p.points().collect(),
    };
    let mut out: Vec<Segment> = Vec::new();
    for w in points.windows(2) {
        let s = Segment::new(w[0].0, w[0].1, w[1].0, w[1].1);
        // two holds in a row at the same speed are one
        match out.last_mut() {
            Some(last) if last.kind == SegmentKind::Hold && s.kind == SegmentKind::Hold => {
                last.to_s = s.to_s;
            }
            _ => out.push(s),
        }
    }
    let &(t_end, f_end) = points.last().expect("a programme has a point");
    match out.last_mut() {
        Some(last) if last.kind == SegmentKind::Hold => last.to_s = f64::INFINITY,
        _ => out.push(Segment::new(t_end, f_end, f64::INFINITY, f_end)),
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
        for s in programme_segments(r) {
            if s.kind != SegmentKind::Hold || s.from_hz <= 0.0 {
                continue;
            }
            let name = if matches!(r, Rotor::Constant { .. }) {
                "the constant speed".to_string()
            } else if s.to_s.is_infinite() {
                format!(
                    "the hold from t = {} s",
                    crate::output::number::sig(s.from_s, 6)
                )
            } else {
                format!(
                    "the hold at t = {}–{} s",
                    crate::output::number::sig(s.from_s, 6),
                    crate::output::number::sig(s.to_s, 6)
                )
            };
            out.push((name, (s.from_hz, s.from_hz)));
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
    let segments = rotor.map(programme_segments).unwrap_or_default();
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
        let s = programme_segments(&Rotor::Profile(p));
        let kinds: Vec<SegmentKind> = s.iter().map(|s| s.kind).collect();
        use SegmentKind::*;
        assert_eq!(kinds, [RunUp, Hold, CoastDown, Hold]);
        assert_eq!((s[1].from_s, s[1].to_s, s[1].from_hz), (20.0, 40.0, 50.0));
        assert!(s[3].to_s.is_infinite() && s[3].from_hz == 0.0);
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
        let s = programme_segments(&Rotor::Constant { speed_hz: 30.0 });
        assert_eq!(s.len(), 1);
        assert_eq!(s[0].kind, SegmentKind::Hold);
        assert_eq!((s[0].from_s, s[0].from_hz), (0.0, 30.0));
        assert!(s[0].to_s.is_infinite());
    }
}
