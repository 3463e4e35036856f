//! Segments of the speed programme and what each tracking window is judged as (SPEC §7,
//! issue 19 point 2): operation against `limit_db` and the zones, passage against the optional
//! `passage_limit_db`.
//!
//! # Segments
//!
//! The programme ([`Rotor`]) over `[0, duration]` splits at its points into **run-up**
//! (speed rising), **hold** (constant) and **coast-down** (falling) segments; consecutive
//! pieces of the same kind are one segment (a run-up of two slopes is one run-up). A constant
//! speed (`speed_hz` or `--speed`) is one hold over the whole run; a `run_up` is a run-up then,
//! if the run lasts longer than the ramp, a hold at its final speed. A hold at rest (0 Hz) is
//! no segment: nothing turns and there is no window.
//!
//! # Roles of a window
//!
//! A window (centre `t_c`, mean speed `f`) spans `W` revolutions, `t_c ± W / (2f)` (exact at a
//! hold, where the speed is constant). It is
//!
//! * **operation** when it lies wholly inside a hold whose speed is inside `band_hz` (any hold
//!   without a band) — and, for a hold that starts at t = 0 (a constant-speed run: it is
//!   switched on at full speed), when it starts at or after the settle time `t_settle` of
//!   `validate`'s rule ([`crate::steady::settle_time_at`]: the free modes of the start from rest
//!   and the missing kernel pre-history have decayed below a quarter of the 1e−3 tolerance).
//!   Windows of such a hold before `t_settle` are the **switch-on transient**: reported with
//!   their peak, never judged as operation;
//! * **passage** otherwise: on a ramp (through the resonances on the way up or down) or
//!   straddling a segment boundary. Its peak is reported as the transient peak and judged only
//!   against `passage_limit_db` when the case gives one.
//!
//! **No hold in the band.** When no window is operation by the rule above, the operating level
//! is taken from the ramp's windows inside `band_hz` (the whole run's windows without a band),
//! and the verdict says so ("taken from the ramp's in-band windows: no hold in the band"); a
//! constant-speed run that ends before `t_settle` is judged on its unsettled windows and says
//! "not settled". A ramp is quasi-steady only when it is slow against the modes it passes; that
//! judgement (the error bar of the tracking resolution) is not made here.

use crate::model::Rotor;
pub use crate::model::{Segment, SegmentKind};

/// The programme's points over `[0, duration]`: `(t, f)` with increasing t, the last at
/// `duration` (module docs).
fn breakpoints(rotor: &Rotor, duration: f64) -> Vec<(f64, f64)> {
    let mut pts = rotor.points();
    pts.retain(|&(t, _)| t < duration);
    // the end of the run, on the programme
    pts.push((duration, rotor.speed_hz(duration)));
    pts
}

/// The segments of `rotor` over `[0, duration]` (module docs).
///
/// ```
/// use rheodyn::evaluation::segments::{SegmentKind, segments};
/// use rheodyn::model::{Rotor, SpeedProfile};
/// let p = SpeedProfile::new(&[(0.0, 0.0), (5.0, 30.0), (8.0, 30.0), (12.0, 0.0)]).unwrap();
/// let s = segments(&Rotor::Profile(p), 12.0);
/// let kinds: Vec<_> = s.iter().map(|s| s.kind).collect();
/// assert_eq!(kinds, [SegmentKind::RunUp, SegmentKind::Hold, SegmentKind::CoastDown]);
/// assert_eq!((s[1].t0, s[1].t1), (5.0, 8.0));
/// ```
pub fn segments(rotor: &Rotor, duration: f64) -> Vec<Segment> {
    let pts = breakpoints(rotor, duration);
    let mut out: Vec<Segment> = Vec::new();
    for w in pts.windows(2) {
        let ((t0, f0), (t1, f1)) = (w[0], w[1]);
        if t1 <= t0 {
            continue;
        }
        let kind = SegmentKind::between(f0, f1);
        if kind == SegmentKind::Hold && f0 == 0.0 {
            continue;
        }
        match out.last_mut() {
            Some(last) if last.kind == kind && last.t1 == t0 => {
                last.t1 = t1;
                last.f1 = f1;
            }
            _ => out.push(Segment {
                kind,
                t0,
                t1,
                f0,
                f1,
            }),
        }
    }
    out
}

/// What a tracking window is judged as (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Steady operation: judged by `limit_db` and the zones.
    Operation,
    /// The switch-on transient of a hold that starts at t = 0, before it has settled.
    SwitchOn,
    /// A passage (a ramp, or across a segment boundary).
    Passage,
}

/// Where the operating level comes from (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OperatingSource {
    /// Holds (in the band with a band); `settled_from_s`: the settle time of a hold switched
    /// on at t = 0, when there is one.
    Holds {
        /// Operation of a hold starting at t = 0 is judged from this time (s).
        settled_from_s: Option<f64>,
    },
    /// No hold window: the ramp's windows in the band (the whole run's without a band).
    Ramp,
    /// A constant-speed run that ends before its settle time (s): its unsettled windows.
    Unsettled {
        /// The settle time (s).
        settle_s: f64,
    },
}

/// Classifies windows of a run (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Classifier {
    segments: Vec<Segment>,
    band: Option<(f64, f64)>,
    window_rev: f64,
    /// Settle time of a hold starting at t = 0.
    settle_s: Option<f64>,
}

impl Classifier {
    /// Windows of `window_rev` revolutions in `segments`, judged in `band`; `settle_s`: the
    /// settle time of a hold switched on at t = 0 (`None`: judged from its first window).
    pub fn new(
        segments: Vec<Segment>,
        band: Option<(f64, f64)>,
        window_rev: u32,
        settle_s: Option<f64>,
    ) -> Classifier {
        Classifier {
            segments,
            band,
            window_rev: f64::from(window_rev),
            settle_s,
        }
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The settle time of a hold switched on at t = 0.
    pub fn settle_s(&self) -> Option<f64> {
        self.settle_s
    }

    /// Whether `speed` is inside the band (always without one).
    pub fn in_band(&self, speed: f64) -> bool {
        self.band.is_none_or(|(lo, hi)| speed >= lo && speed <= hi)
    }

    /// The segment a window centred at `t` belongs to (by its centre).
    pub fn segment_of(&self, t: f64) -> Option<usize> {
        self.segments
            .iter()
            .position(|s| t >= s.t0 && t <= s.t1)
            .or_else(|| {
                // after the last segment's end (a coast-down to rest): the last one
                self.segments.iter().rposition(|s| t >= s.t0)
            })
    }

    /// The role of a window centred at `t` with mean speed `speed` (Hz) (module docs).
    pub fn role(&self, t: f64, speed: f64) -> Role {
        let Some(i) = self.segment_of(t) else {
            return Role::Passage;
        };
        let s = &self.segments[i];
        if s.kind != SegmentKind::Hold || speed <= 0.0 {
            return Role::Passage;
        }
        let half = 0.5 * self.window_rev / speed;
        // the window's centre is the mean time of its steps, within a step of the exact one
        let slack = 0.05 / speed;
        let (start, end) = (t - half, t + half);
        if start < s.t0 - slack || end > s.t1 + slack {
            return Role::Passage;
        }
        if !self.in_band(speed) {
            return Role::Passage;
        }
        if s.t0 == 0.0 {
            if let Some(ts) = self.settle_s {
                if start < ts - slack {
                    return Role::SwitchOn;
                }
            }
        }
        Role::Operation
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::SpeedProfile;

    #[test]
    fn constant_run_up_and_profile_split_as_documented() {
        let c = segments(&Rotor::Constant { speed_hz: 29.6 }, 3.0);
        assert_eq!(c.len(), 1);
        assert_eq!((c[0].kind, c[0].t0, c[0].t1), (SegmentKind::Hold, 0.0, 3.0));
        let r = Rotor::RunUp {
            from_hz: 0.0,
            to_hz: 30.0,
            duration_s: 10.0,
        };
        let s = segments(&r, 12.0);
        assert_eq!(s.len(), 2);
        assert_eq!(
            (s[0].kind, s[0].t1, s[0].f1),
            (SegmentKind::RunUp, 10.0, 30.0)
        );
        assert_eq!(
            (s[1].kind, s[1].t0, s[1].t1),
            (SegmentKind::Hold, 10.0, 12.0)
        );
        // a run that stops mid-ramp: one run-up to the speed reached
        let s = segments(&r, 5.0);
        assert_eq!(s.len(), 1);
        assert_eq!((s[0].t1, s[0].f1), (5.0, 15.0));
        // two slopes are one run-up; a hold at rest at the end is no segment
        let p = SpeedProfile::new(&[(0.0, 0.0), (2.0, 10.0), (5.0, 30.0), (7.0, 0.0)]).unwrap();
        let s = segments(&Rotor::Profile(p), 9.0);
        assert_eq!(s.len(), 2);
        assert_eq!(
            (s[0].kind, s[0].t0, s[0].t1),
            (SegmentKind::RunUp, 0.0, 5.0)
        );
        assert_eq!((s[1].kind, s[1].t1), (SegmentKind::CoastDown, 7.0));
    }

    #[test]
    fn windows_are_operation_only_inside_a_settled_hold_in_the_band() {
        let r = Rotor::RunUp {
            from_hz: 0.0,
            to_hz: 30.0,
            duration_s: 10.0,
        };
        let c = Classifier::new(segments(&r, 20.0), Some((25.0, 35.0)), 8, None);
        assert_eq!(c.role(5.0, 15.0), Role::Passage);
        // straddles the end of the ramp
        assert_eq!(c.role(10.1, 30.0), Role::Passage);
        assert_eq!(c.role(15.0, 30.0), Role::Operation);
        let c = Classifier::new(segments(&r, 20.0), Some((31.0, 35.0)), 8, None);
        assert_eq!(c.role(15.0, 30.0), Role::Passage);
        let k = Classifier::new(
            segments(&Rotor::Constant { speed_hz: 10.0 }, 5.0),
            None,
            8,
            Some(2.0),
        );
        assert_eq!(k.role(1.0, 10.0), Role::SwitchOn);
        assert_eq!(k.role(2.4, 10.0), Role::Operation);
    }
}
