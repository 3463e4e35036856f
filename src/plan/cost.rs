//! The cost model of the long commands (issue 22, item 11): an estimate of the work made
//! before it starts, so that nothing is silent for long and what would take hours is refused.
//!
//! The estimates are counts the algorithms make (time steps, coordinates, modes), turned into
//! wall seconds by rates measured on one core of a 2020s desktop (rough: a factor of a few
//! either way on other machines). The command line warns on stderr above [`WARN_SECONDS`] and
//! refuses (exit 2, with the estimate and how to reduce it) above [`REFUSE_SECONDS`].
//!
//! * hereditary modes ([`modes_work`]): one continuation per mode, each a few dozen Newton
//!   steps of O(n) through the arrow elimination of the absorber chains
//!   ([`crate::frequency`]), and once the dense elastic eigenproblem, O(n³):
//!   `≈ 8.7e-6 s × n² + 1.6e-8 s × n³` for `n` coordinates (measured on the paper machine
//!   with 200 and 1000 more absorbers, a third of them two-stage: 276 coordinates 1.0 s,
//!   1343 coordinates 54.5 s; before the arrow elimination it was `3.4e-8 s × n⁴`);
//! * a validation ([`super::ValidatePlan::work`]): per speed the hereditary modes of its
//!   settle time and the time steps of its first two runs (at `2·dt` and `dt`, over two fit
//!   windows at least), each step `≈ 2.5e-7 s × (n + 10)` (measured: the paper machine, 10
//!   coordinates, 1.7e7 steps 42 s).

use std::fmt;

/// Above this estimate (s) a command says, before it starts, how long it will take.
pub const WARN_SECONDS: f64 = 60.0;
/// Above this estimate (s, 12 h) a command is refused before any work.
pub const REFUSE_SECONDS: f64 = 12.0 * 3600.0;

/// Seconds per `n²` of the hereditary modes (the continuations).
const MODES_S_PER_N2: f64 = 8.7e-6;
/// Seconds per `n³` of the hereditary modes (the elastic start).
const MODES_S_PER_N3: f64 = 1.6e-8;
/// Seconds per time step and coordinate (plus a fixed 10) of the time domain.
const STEP_S_PER_COORDINATE: f64 = 2.5e-7;

/// An estimate of a command's work, made before it starts.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkEstimate {
    /// What is counted, e.g. `hereditary modes of 206 coordinates`.
    pub what: String,
    /// The count the estimate rests on, e.g. `206⁴ = 1.8e9` or `6.7e10 time steps`.
    pub count: String,
    /// Estimated wall time (s, one core).
    pub seconds: f64,
    /// How to make the work smaller.
    pub reduce: String,
}

impl WorkEstimate {
    /// Whether it is worth a warning ([`WARN_SECONDS`]).
    pub fn is_long(&self) -> bool {
        self.seconds > WARN_SECONDS
    }
    /// Whether it is refused ([`REFUSE_SECONDS`]).
    pub fn is_refused(&self) -> bool {
        self.seconds.is_nan() || self.seconds > REFUSE_SECONDS
    }

    /// The sentence refusing it: the estimate, the limit and how to reduce it.
    pub fn refusal(&self) -> String {
        format!(
            "{self}, more than the limit of {}: refused before any work; to reduce it: {}",
            duration(REFUSE_SECONDS),
            self.reduce
        )
    }
}

impl fmt::Display for WorkEstimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: about {} ({}; a rough estimate on one core)",
            self.what,
            duration(self.seconds),
            self.count
        )
    }
}

/// A duration in words: `40 s`, `12 min`, `3.5 h`, `32 days`.
pub fn duration(s: f64) -> String {
    if !s.is_finite() {
        "forever".into()
    } else if s < 90.0 {
        format!("{s:.0} s")
    } else if s < 5400.0 {
        format!("{:.0} min", s / 60.0)
    } else if s < 2.0 * 86400.0 {
        format!("{:.1} h", s / 3600.0)
    } else if s < 3.0e7 {
        format!("{:.0} days", s / 86400.0)
    } else {
        format!("{:.1e} years", s / 3.156e7)
    }
}

/// The hereditary modes of a model of `n` coordinates (`check`, `modes`).
pub fn modes_work(n: usize) -> WorkEstimate {
    let x = n as f64;
    WorkEstimate {
        what: format!("the hereditary modes of {n} coordinates"),
        count: format!(
            "{n}² = {:.2e} continuation work and {n}³ = {:.2e} of the elastic start: the work grows as coordinates³",
            x * x,
            x * x * x
        ),
        seconds: MODES_S_PER_N2 * x * x + MODES_S_PER_N3 * x * x * x,
        reduce: "fewer absorbers or absorber stages (every stage is a coordinate), or fewer body coordinates (`[body] dofs`)".into(),
    }
}

/// `steps` time steps of a model of `n` coordinates.
pub(crate) fn steps_seconds(steps: f64, n: usize) -> f64 {
    steps * STEP_S_PER_COORDINATE * (n as f64 + 10.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_modes_model_reproduces_its_measurements() {
        // the two measurements the rates were taken from, within a factor of 1.5
        for (n, measured) in [(276usize, 1.0), (1343, 54.5)] {
            let s = modes_work(n).seconds;
            assert!((s / measured - 1.0).abs() < 0.5, "{n}: {s} vs {measured}");
        }
        assert!(!modes_work(210).is_long());
        // 3000 absorbers: minutes, said before it starts; 30 000: days, refused
        assert!(modes_work(3010).is_long() && !modes_work(3010).is_refused());
        assert!(modes_work(30_010).is_refused());
        assert!(!modes_work(10).is_long());
    }

    #[test]
    fn durations_read_in_words() {
        assert_eq!(duration(40.0), "40 s");
        assert_eq!(duration(720.0), "12 min");
        assert_eq!(duration(3.5 * 3600.0), "3.5 h");
        assert_eq!(duration(32.0 * 86400.0), "32 days");
        assert_eq!(duration(f64::INFINITY), "forever");
    }
}
