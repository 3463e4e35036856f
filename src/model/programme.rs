//! The rotor speed programme (SPEC §1): the speed `f(t)` (Hz) and the phase
//! `Φ(t) = 2π ∫₀ᵗ f dt` (rad), integrated exactly — no quadrature.
//!
//! * **constant** `speed_hz = f₀`: `f = f₀`, `Φ = 2π f₀ t`;
//! * **run-up** `{ from_hz = f₀, to_hz = f₁, duration_s = T }`: a linear ramp, then held. A
//!   start from rest is `f₀ = 0`; a run-down (coast-down) is `f₁ < f₀` — the same ramp;
//! * **profile** `[[t₀ = 0, f₀], [t₁, f₁], …, [t_n, f_n]]`: piecewise linear through the points,
//!   held at `f_n` after `t_n` (run-up, hold, coast-down).
//!
//! On a segment `t_i ≤ t < t_{i+1}`, with `τ = t − t_i` and `h_i = t_{i+1} − t_i`:
//!
//! `f = f_i + (f_{i+1} − f_i) τ / h_i`,
//! `Φ = Φ_i + 2π [f_i τ + (f_{i+1} − f_i) τ² / (2 h_i)]` (the exact integral of the linear `f`),
//!
//! `Φ_0 = 0` and `Φ_{i+1}` the same formula at `τ = h_i` (so Φ and f are continuous at every
//! breakpoint); after the last point `Φ = Φ_n + 2π f_n (t − t_n)`. A run-up is the two-point
//! profile `[[0, f₀], [T, f₁]]` evaluated by the very same segment formulas, so the two give
//! bit-identical speeds and phases. Before t = 0 (never asked by a run) the first speed is
//! held.
//!
//! Cost per call: a binary search over the breakpoints (`O(log n)`), one for both speed and
//! phase ([`Rotor::at`]); the integrator asks once per step.

use std::f64::consts::PI;

/// Rotor speed programme (`[rotor]`).
#[derive(Debug, Clone, PartialEq)]
pub enum Rotor {
    /// A constant speed.
    Constant {
        /// Rotor speed (Hz).
        speed_hz: f64,
    },
    /// A linear ramp from `from_hz` to `to_hz` over `duration_s`, then held (`to_hz < from_hz`
    /// is a run-down).
    RunUp {
        /// Start speed (Hz, ≥ 0; 0 = from rest).
        from_hz: f64,
        /// Final speed (Hz, ≥ 0).
        to_hz: f64,
        /// Ramp duration (s).
        duration_s: f64,
    },
    /// Piecewise linear through points, held after the last.
    Profile(SpeedProfile),
}

/// What a segment of the speed programme does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentKind {
    /// Speed rising.
    RunUp,
    /// Speed constant.
    Hold,
    /// Speed falling (a coast-down or run-down).
    CoastDown,
}

impl SegmentKind {
    /// `run-up`, `hold`, `coast-down`.
    pub fn name(self) -> &'static str {
        match self {
            SegmentKind::RunUp => "run-up",
            SegmentKind::Hold => "hold",
            SegmentKind::CoastDown => "coast-down",
        }
    }

    /// The kind of a straight piece from `f0` to `f1` (Hz).
    pub fn between(f0: f64, f1: f64) -> SegmentKind {
        if f1 > f0 {
            SegmentKind::RunUp
        } else if f1 < f0 {
            SegmentKind::CoastDown
        } else {
            SegmentKind::Hold
        }
    }
}

/// A segment of the speed programme, from `(t0, f0)` to `(t1, f1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Ramp up, hold or ramp down.
    pub kind: SegmentKind,
    /// Start time (s).
    pub t0: f64,
    /// End time (s); `f64::INFINITY` for the final hold of [`Rotor::segments`].
    pub t1: f64,
    /// Speed at the start (Hz).
    pub f0: f64,
    /// Speed at the end (Hz); equal to `f0` for a hold.
    pub f1: f64,
}

impl Segment {
    /// The straight piece from `(t0, f0)` to `(t1, f1)`.
    pub fn between(t0: f64, f0: f64, t1: f64, f1: f64) -> Segment {
        Segment {
            kind: SegmentKind::between(f0, f1),
            t0,
            t1,
            f0,
            f1,
        }
    }

    /// The lowest and highest speed of the segment (Hz).
    pub fn speed_span(&self) -> (f64, f64) {
        (self.f0.min(self.f1), self.f0.max(self.f1))
    }

    /// When the segment's speed is `speed_hz` (s), if it is ever: a ramp on its straight line
    /// (ends included; exact for a segment of [`Rotor::segments`], one straight piece); a hold
    /// never (it does not pass).
    pub fn time_at(&self, speed_hz: f64) -> Option<f64> {
        let (lo, hi) = self.speed_span();
        if self.kind == SegmentKind::Hold || speed_hz < lo || speed_hz > hi {
            return None;
        }
        let t = self.t0 + (speed_hz - self.f0) * (self.t1 - self.t0) / (self.f1 - self.f0);
        Some(t.clamp(self.t0, self.t1))
    }
}

/// A valid piecewise-linear speed profile (module docs): at least two points, first time 0,
/// strictly increasing times, finite speeds ≥ 0, not all zero.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedProfile {
    t: Vec<f64>,
    hz: Vec<f64>,
    /// `Φ(t_i)`.
    phase: Vec<f64>,
}

/// Why points are not a speed profile (`point` counts from 1).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// Fewer than two points.
    #[error("a profile needs at least two points [t_s, hz] (a start and an end), got {count}")]
    TooFewPoints {
        /// How many were given.
        count: usize,
    },
    /// A point is not `[t_s, hz]` of finite numbers.
    #[error("point {point} must be two finite numbers [t_s, hz], got {given}")]
    NotAPoint {
        /// Which point (from 1).
        point: usize,
        /// What it holds, as written.
        given: String,
    },
    /// The first time is not 0.
    #[error("the first point's time must be 0 s (the programme starts at t = 0), got {t_s}")]
    FirstNotAtZero {
        /// The first time (s).
        t_s: f64,
    },
    /// A time is not after the previous one.
    #[error("point {point}: the times must increase strictly, but t = {t_s} s is not after the previous point's {previous_s} s")]
    NotIncreasing {
        /// Which point (from 1).
        point: usize,
        /// Its time (s).
        t_s: f64,
        /// The previous point's time (s).
        previous_s: f64,
    },
    /// A negative speed.
    #[error("point {point}: the speed must be >= 0 Hz (0 = at rest), got {hz}")]
    NegativeSpeed {
        /// Which point (from 1).
        point: usize,
        /// Its speed (Hz).
        hz: f64,
    },
    /// Every speed is zero: the rotor never turns.
    #[error("every speed is 0 Hz: the rotor never turns (give at least one speed > 0)")]
    NeverTurns,
}

/// `f` on a segment from `(t0, f0)` to `(t1, f1)` at `t`.
#[inline]
fn segment_speed(t0: f64, f0: f64, t1: f64, f1: f64, t: f64) -> f64 {
    f0 + (f1 - f0) * (t - t0) / (t1 - t0)
}

/// `Φ` on a segment from `(t0, f0, Φ0)` to `(t1, f1)` at `t` (exact integral of the linear f).
#[inline]
fn segment_phase(t0: f64, f0: f64, phi0: f64, t1: f64, f1: f64, t: f64) -> f64 {
    let tau = t - t0;
    phi0 + 2.0 * PI * (f0 * tau + 0.5 * (f1 - f0) * tau * tau / (t1 - t0))
}

impl SpeedProfile {
    /// The profile through `points` `(t_s, hz)`, checked (struct docs).
    pub fn new(points: &[(f64, f64)]) -> Result<SpeedProfile, ProfileError> {
        if points.len() < 2 {
            return Err(ProfileError::TooFewPoints {
                count: points.len(),
            });
        }
        for (i, &(t, f)) in points.iter().enumerate() {
            if !(t.is_finite() && f.is_finite()) {
                return Err(ProfileError::NotAPoint {
                    point: i + 1,
                    given: format!("[{t}, {f}]"),
                });
            }
        }
        if points[0].0 != 0.0 {
            return Err(ProfileError::FirstNotAtZero { t_s: points[0].0 });
        }
        for (i, w) in points.windows(2).enumerate() {
            if w[1].0 <= w[0].0 {
                return Err(ProfileError::NotIncreasing {
                    point: i + 2,
                    t_s: w[1].0,
                    previous_s: w[0].0,
                });
            }
        }
        if let Some(i) = points.iter().position(|p| p.1 < 0.0) {
            return Err(ProfileError::NegativeSpeed {
                point: i + 1,
                hz: points[i].1,
            });
        }
        if points.iter().all(|p| p.1 == 0.0) {
            return Err(ProfileError::NeverTurns);
        }
        let t: Vec<f64> = points.iter().map(|p| p.0).collect();
        let hz: Vec<f64> = points.iter().map(|p| p.1).collect();
        let mut phase = vec![0.0; t.len()];
        for i in 1..t.len() {
            phase[i] = segment_phase(t[i - 1], hz[i - 1], phase[i - 1], t[i], hz[i], t[i]);
        }
        Ok(SpeedProfile { t, hz, phase })
    }

    /// The points `(t_s, hz)`.
    pub fn points(&self) -> impl ExactSizeIterator<Item = (f64, f64)> + '_ {
        self.t.iter().copied().zip(self.hz.iter().copied())
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Always false: a profile has at least two points.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Speed (Hz) and phase (rad) at `t` (module docs).
    pub fn at(&self, t: f64) -> (f64, f64) {
        let n = self.t.len() - 1;
        if t >= self.t[n] {
            return (
                self.hz[n],
                self.phase[n] + 2.0 * PI * self.hz[n] * (t - self.t[n]),
            );
        }
        if t < 0.0 {
            return (self.hz[0], 2.0 * PI * self.hz[0] * t);
        }
        // the segment i with t_i <= t < t_{i+1}
        let i = self.t.partition_point(|&x| x <= t) - 1;
        let (t0, f0, t1, f1) = (self.t[i], self.hz[i], self.t[i + 1], self.hz[i + 1]);
        (
            segment_speed(t0, f0, t1, f1, t),
            segment_phase(t0, f0, self.phase[i], t1, f1, t),
        )
    }
}

impl Rotor {
    /// Speed (Hz) and phase Φ (rad) at `t`, exact (module docs).
    pub fn at(&self, t: f64) -> (f64, f64) {
        match self {
            Rotor::Constant { speed_hz } => (*speed_hz, 2.0 * PI * speed_hz * t),
            &Rotor::RunUp {
                from_hz,
                to_hz,
                duration_s,
            } => {
                // the two-point profile [[0, from_hz], [duration_s, to_hz]], same formulas
                if t >= duration_s {
                    let end = segment_phase(0.0, from_hz, 0.0, duration_s, to_hz, duration_s);
                    (to_hz, end + 2.0 * PI * to_hz * (t - duration_s))
                } else if t < 0.0 {
                    (from_hz, 2.0 * PI * from_hz * t)
                } else {
                    (
                        segment_speed(0.0, from_hz, duration_s, to_hz, t),
                        segment_phase(0.0, from_hz, 0.0, duration_s, to_hz, t),
                    )
                }
            }
            Rotor::Profile(p) => p.at(t),
        }
    }

    /// The programme's points `(t, f)`, in time order: a constant speed is `(0, f)`; a
    /// `run_up` its two ends; a profile its points. The speed is linear between two points
    /// and held after the last.
    pub fn points(&self) -> Vec<(f64, f64)> {
        match self {
            Rotor::Constant { speed_hz } => vec![(0.0, *speed_hz)],
            &Rotor::RunUp {
                from_hz,
                to_hz,
                duration_s,
            } => vec![(0.0, from_hz), (duration_s, to_hz)],
            Rotor::Profile(p) => p.points().collect(),
        }
    }

    /// The programme as straight segments, in time order: a ramp between each two points of
    /// different speeds, a hold between two of the same speed (consecutive holds are one), and
    /// a final hold at the last speed to `t1 = ∞` (held to the end of any run).
    ///
    /// ```
    /// use rheodyn::model::{Rotor, SegmentKind, SpeedProfile};
    /// let p = SpeedProfile::new(&[(0.0, 0.0), (5.0, 30.0), (8.0, 30.0), (12.0, 0.0)]).unwrap();
    /// let s = Rotor::Profile(p).segments();
    /// let kinds: Vec<_> = s.iter().map(|s| s.kind).collect();
    /// use SegmentKind::*;
    /// assert_eq!(kinds, [RunUp, Hold, CoastDown, Hold]);
    /// assert_eq!(s[0].time_at(12.0), Some(2.0));
    /// assert!(s[3].t1.is_infinite());
    /// ```
    pub fn segments(&self) -> Vec<Segment> {
        let points = self.points();
        let mut out: Vec<Segment> = Vec::new();
        for w in points.windows(2) {
            let s = Segment::between(w[0].0, w[0].1, w[1].0, w[1].1);
            match out.last_mut() {
                Some(last) if last.kind == SegmentKind::Hold && s.kind == SegmentKind::Hold => {
                    last.t1 = s.t1;
                }
                _ => out.push(s),
            }
        }
        let &(t_end, f_end) = points.last().expect("a programme has a point");
        match out.last_mut() {
            Some(last) if last.kind == SegmentKind::Hold => last.t1 = f64::INFINITY,
            _ => out.push(Segment::between(t_end, f_end, f64::INFINITY, f_end)),
        }
        out
    }

    /// Speed (Hz) at `t`.
    pub fn speed_hz(&self, t: f64) -> f64 {
        self.at(t).0
    }

    /// Phase Φ (rad) at `t`.
    pub fn phase(&self, t: f64) -> f64 {
        self.at(t).1
    }

    /// The lowest and highest speed of the programme (Hz): a linear programme takes its
    /// extremes at its points.
    pub fn speed_range(&self) -> (f64, f64) {
        match self {
            Rotor::Constant { speed_hz } => (*speed_hz, *speed_hz),
            Rotor::RunUp { from_hz, to_hz, .. } => (from_hz.min(*to_hz), from_hz.max(*to_hz)),
            Rotor::Profile(p) => {
                p.hz.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &f| {
                        (lo.min(f), hi.max(f))
                    })
            }
        }
    }

    /// The highest speed of the programme (Hz).
    pub fn max_speed_hz(&self) -> f64 {
        self.speed_range().1
    }

    /// The speed the programme ends at and holds (Hz).
    pub fn final_speed_hz(&self) -> f64 {
        match self {
            Rotor::Constant { speed_hz } => *speed_hz,
            Rotor::RunUp { to_hz, .. } => *to_hz,
            Rotor::Profile(p) => p.hz[p.hz.len() - 1],
        }
    }

    /// When the programme reaches its final, held speed (s): 0 for a constant speed.
    pub fn settled_from_s(&self) -> f64 {
        match self {
            Rotor::Constant { .. } => 0.0,
            Rotor::RunUp { duration_s, .. } => *duration_s,
            Rotor::Profile(p) => p.t[p.t.len() - 1],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn profile(p: &[(f64, f64)]) -> Rotor {
        Rotor::Profile(SpeedProfile::new(p).expect("valid profile"))
    }

    /// `2π ∫₀ᵗ f` by the composite trapezoid rule on a grid that contains every breakpoint:
    /// f is linear between grid points, so the rule is exact up to round-off — an independent
    /// integral of the speed the programme reports.
    fn trapezoid_phase(r: &Rotor, breaks: &[f64], t: f64, per_segment: usize) -> f64 {
        let mut knots: Vec<f64> = breaks.iter().copied().filter(|&b| b < t).collect();
        knots.push(t);
        let mut s = 0.0;
        for w in knots.windows(2) {
            let h = (w[1] - w[0]) / per_segment as f64;
            for k in 0..per_segment {
                let (a, b) = (w[0] + k as f64 * h, w[0] + (k + 1) as f64 * h);
                s += 0.5 * h * (r.speed_hz(a) + r.speed_hz(b));
            }
        }
        2.0 * PI * s
    }

    #[test]
    fn profile_phase_is_the_integral_of_its_speed() {
        let pts = [
            (0.0, 0.0),
            (20.0, 50.0),
            (40.0, 50.0),
            (47.5, 12.0),
            (60.0, 0.0),
        ];
        let r = profile(&pts);
        let breaks: Vec<f64> = pts.iter().map(|p| p.0).collect();
        for &t in &[0.0, 3.3, 20.0, 29.9, 40.0, 45.0, 59.99, 60.0, 75.0] {
            let exact = r.phase(t);
            let trap = trapezoid_phase(&r, &breaks, t, 200);
            assert!(
                (exact - trap).abs() <= 1e-12 * exact.abs().max(1.0),
                "t = {t}: Φ = {exact}, trapezoid {trap}"
            );
        }
        // hand-derived: Φ(20) = 2π·50·20/2, Φ(40) = Φ(20) + 2π·50·20, Φ(60) adds the
        // two ramps down: 2π (50+12)/2·7.5 and 2π 12/2·12.5; then held at 0 Hz
        let p20 = 2.0 * PI * 500.0;
        let p40 = p20 + 2.0 * PI * 1000.0;
        let p60 = p40 + 2.0 * PI * (31.0 * 7.5 + 6.0 * 12.5);
        assert!((r.phase(20.0) - p20).abs() < 1e-9);
        assert!((r.phase(40.0) - p40).abs() < 1e-9);
        assert!((r.phase(60.0) - p60).abs() < 1e-9);
        assert_eq!(r.phase(80.0), r.phase(60.0));
        assert_eq!(r.speed_hz(80.0), 0.0);
        assert_eq!(r.speed_range(), (0.0, 50.0));
    }

    #[test]
    fn phase_and_speed_are_continuous_at_the_breakpoints() {
        let pts = [(0.0, 5.0), (1.0, 30.0), (2.5, 30.0), (4.0, 10.0)];
        let r = profile(&pts);
        for &(t, f) in &pts {
            let eps = 1e-9;
            let (fl, pl) = r.at(t - eps);
            let (fr, pr) = r.at(t + eps);
            let (f0, p0) = r.at(t);
            assert_eq!(f0, f, "speed at the point {t}");
            // one-sided limits within the change over ±eps (slope ≤ 25/1 Hz/s, f ≤ 30 Hz)
            assert!((fl - f).abs() < 30.0 * eps && (fr - f).abs() < 30.0 * eps);
            assert!((pl - p0).abs() < 2.0 * PI * 31.0 * eps * 1.01);
            assert!((pr - p0).abs() < 2.0 * PI * 31.0 * eps * 1.01);
            // the derivative of the phase is 2π f on both sides (central differences)
            let h = 1e-6;
            for s in [t - 2.0 * h, t + 2.0 * h] {
                let d = (r.phase(s + h) - r.phase(s - h)) / (2.0 * h);
                assert!((d - 2.0 * PI * r.speed_hz(s)).abs() < 1e-6 * 2.0 * PI * 30.0);
            }
        }
    }

    #[test]
    fn a_two_point_profile_is_bit_identical_to_the_run_up() {
        for (f0, f1, d) in [(0.0, 51.25, 30.0), (46.0, 53.0, 30.0), (50.0, 0.0, 12.5)] {
            let u = Rotor::RunUp {
                from_hz: f0,
                to_hz: f1,
                duration_s: d,
            };
            let p = profile(&[(0.0, f0), (d, f1)]);
            for k in 0..=4000 {
                let t = k as f64 * 1e-2;
                assert_eq!(u.at(t), p.at(t), "t = {t}");
            }
        }
    }

    #[test]
    fn run_up_from_rest_and_run_down() {
        let up = Rotor::RunUp {
            from_hz: 0.0,
            to_hz: 60.0,
            duration_s: 30.0,
        };
        assert_eq!(up.at(0.0), (0.0, 0.0));
        assert!((up.phase(30.0) - 2.0 * PI * 900.0).abs() < 1e-9);
        let down = Rotor::RunUp {
            from_hz: 50.0,
            to_hz: 0.0,
            duration_s: 10.0,
        };
        // coast-down: 2π·50·10/2 of phase, then at rest
        assert!((down.phase(10.0) - 2.0 * PI * 250.0).abs() < 1e-9);
        assert_eq!(down.phase(20.0), down.phase(10.0));
        assert_eq!(down.speed_range(), (0.0, 50.0));
        assert_eq!(down.final_speed_hz(), 0.0);
    }

    #[test]
    fn invalid_profiles_are_refused_with_the_point() {
        use ProfileError::*;
        assert_eq!(
            SpeedProfile::new(&[(0.0, 1.0)]),
            Err(TooFewPoints { count: 1 })
        );
        assert_eq!(
            SpeedProfile::new(&[(1.0, 1.0), (2.0, 1.0)]),
            Err(FirstNotAtZero { t_s: 1.0 })
        );
        assert!(matches!(
            SpeedProfile::new(&[(0.0, 1.0), (2.0, 1.0), (2.0, 3.0)]),
            Err(NotIncreasing { point: 3, .. })
        ));
        assert!(matches!(
            SpeedProfile::new(&[(0.0, 1.0), (2.0, -1.0)]),
            Err(NegativeSpeed { point: 2, .. })
        ));
        assert_eq!(
            SpeedProfile::new(&[(0.0, 0.0), (2.0, 0.0)]),
            Err(NeverTurns)
        );
        assert!(matches!(
            SpeedProfile::new(&[(0.0, 0.0), (f64::NAN, 1.0)]),
            Err(NotAPoint { point: 2, .. })
        ));
    }

    /// The summary figures and the time before the start, by hand: a profile whose extremes
    /// lie inside it (neither first nor last point), a run-up, a run-down and a constant
    /// speed. Every value is a sum or product of a few exactly representable numbers, so the
    /// speeds compare exactly and the phases to 1e−12 relative (a few roundings of 2π·x).
    #[test]
    fn summary_figures_and_the_time_before_the_start_by_hand() {
        let pts = [(0.0, 20.0), (1.0, 5.0), (3.0, 40.0), (4.0, 25.0)];
        let p = SpeedProfile::new(&pts).expect("valid profile");
        assert_eq!(p.len(), 4);
        assert!(!p.is_empty());
        assert_eq!(p.points().collect::<Vec<_>>(), pts.to_vec());
        let r = Rotor::Profile(p);
        assert_eq!(r.speed_range(), (5.0, 40.0));
        assert_eq!(r.max_speed_hz(), 40.0);
        assert_eq!(r.final_speed_hz(), 25.0);
        assert_eq!(r.settled_from_s(), 4.0);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        // mid-segment at t = 2 on [1, 3] (5 → 40 Hz): f = 5 + 35/2 = 22.5 Hz;
        // Φ(1) = 2π (20 + 5)/2 = 2π·12.5, Φ(2) = Φ(1) + 2π (5 + 35/4) = 2π·26.25
        assert_eq!(r.speed_hz(2.0), 22.5);
        assert!(close(r.phase(2.0), 2.0 * PI * 26.25), "{}", r.phase(2.0));
        // before t = 0 the first speed is held: Φ = 2π f₀ t < 0
        assert_eq!(r.speed_hz(-0.5), 20.0);
        assert!(close(r.phase(-0.5), -2.0 * PI * 10.0), "{}", r.phase(-0.5));

        let up = Rotor::RunUp {
            from_hz: 10.0,
            to_hz: 30.0,
            duration_s: 2.0,
        };
        assert_eq!(up.speed_hz(-0.25), 10.0);
        assert!(close(up.phase(-0.25), -2.0 * PI * 2.5));
        // mid-ramp t = 1: f = 20 Hz, Φ = 2π (10·1 + 20·1²/(2·2)) = 2π·15
        assert_eq!(up.speed_hz(1.0), 20.0);
        assert!(close(up.phase(1.0), 2.0 * PI * 15.0));
        // held after the ramp: Φ(2) = 2π·40, Φ(3) = 2π (40 + 30)
        assert_eq!(up.speed_hz(3.0), 30.0);
        assert!(close(up.phase(3.0), 2.0 * PI * 70.0));
        assert_eq!(up.speed_range(), (10.0, 30.0));
        assert_eq!(up.max_speed_hz(), 30.0);
        assert_eq!(up.final_speed_hz(), 30.0);
        assert_eq!(up.settled_from_s(), 2.0);
        let down = Rotor::RunUp {
            from_hz: 30.0,
            to_hz: 10.0,
            duration_s: 2.0,
        };
        assert_eq!(down.speed_range(), (10.0, 30.0));
        assert_eq!(down.max_speed_hz(), 30.0);
        assert_eq!(down.final_speed_hz(), 10.0);

        let c = Rotor::Constant { speed_hz: 7.5 };
        assert_eq!(c.speed_hz(2.0), 7.5);
        assert!(close(c.phase(2.0), 2.0 * PI * 15.0));
        assert_eq!(c.speed_range(), (7.5, 7.5));
        assert_eq!(c.max_speed_hz(), 7.5);
        assert_eq!(c.final_speed_hz(), 7.5);
        assert_eq!(c.settled_from_s(), 0.0);
    }
}
