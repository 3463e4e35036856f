//! What a run hands out as it goes and when it stops (the argmin/hyperfine pattern: progress
//! is an observer the solver calls): the [`StepObserver`] with the signals of every step and
//! the written rows, the [`Progress`] reports through which it can stop the run, the
//! [`StopReason`] and the [`Solution`] with its counters and final [`State`].

use super::state::State;

/// Steps between two calls of [`StepObserver::progress`].
pub const PROGRESS_EVERY: usize = 128;

/// Why a run stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// Reached the requested duration ([`super::Integrator::run`]) or step ([`super::Integrator::run_to`]).
    Completed,
    /// The observer asked to stop (Ctrl-C, SIGTERM).
    Interrupted(String),
    /// The state became non-finite at this time.
    BlowUp {
        /// Time (s).
        t: f64,
    },
    /// The observer failed to record (I/O).
    RecordFailed(String),
}

impl StopReason {
    /// A human statement of the reason (`completed`, `interrupted: …`, …).
    pub fn describe(&self) -> String {
        match self {
            StopReason::Completed => "completed".into(),
            StopReason::Interrupted(why) => format!("interrupted: {why}"),
            StopReason::BlowUp { t } => {
                format!("numerical blow-up: the state became non-finite at t = {t} s")
            }
            StopReason::RecordFailed(e) => format!("output failed: {e}"),
        }
    }
}

/// Progress report passed to the observer.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    /// Simulated time (s).
    pub t: f64,
    /// Duration of the run (s).
    pub duration: f64,
    /// Steps taken.
    pub step: usize,
    /// Steps of the whole run.
    pub steps: usize,
    /// Rotor speed now (Hz).
    pub speed_hz: f64,
}

/// Receives written rows and progress; lets the caller stop the run.
pub trait StepObserver {
    /// A written row (values in the order of [`super::Integrator::channels`]).
    fn record(&mut self, row: &[f64]) -> Result<(), String>;
    /// Whether the observer wants every step ([`StepObserver::step`]), not only the written
    /// rows (order tracking, SPEC §7). Asked once, at the start of the run.
    fn every_step(&self) -> bool {
        false
    }
    /// Every step from `t = 0`, as the signals every trace channel is a linear combination of
    /// ([`super::Integrator::trace_map`]); called only when [`StepObserver::every_step`], on a written
    /// step before [`StepObserver::record`]. An error stops the run
    /// ([`StopReason::RecordFailed`]).
    fn step(&mut self, _signals: &StepSignals<'_>) -> Result<(), String> {
        Ok(())
    }
    /// Called every 128 steps (`PROGRESS_EVERY`); return `Some(reason)` to stop the run
    /// ([`StopReason::Interrupted`] or [`StopReason::RecordFailed`]). Often enough that a stop
    /// asked for is answered within a fraction of a second even where a step is slow (a
    /// trace of 200 observed points: 0.6 ms a step, 80 ms between calls), so an observer
    /// that does more than read a flag limits its own work.
    fn progress(&mut self, _p: &Progress) -> Option<StopReason> {
        None
    }
}

/// One step as the signals of [`super::Integrator::trace_map`]: every channel of a written row
/// after time, speed and phase is `Σ c_i basis_i` over its combination.
#[derive(Debug, Clone, Copy)]
pub struct StepSignals<'a> {
    /// Time (s).
    pub t: f64,
    /// Rotor speed (Hz).
    pub speed_hz: f64,
    /// Rotor phase Φ (rad).
    pub phase_rad: f64,
    /// `[q; v; a; ∫R_1 y_1; …]` (the memory integrals of every hereditary material, in the
    /// integrator's reduced coordinates, as the step used them).
    pub basis: &'a [f64],
}

/// A observer keeping every row in memory (short runs, tests, validation).
#[derive(Debug, Default, Clone)]
pub struct MemoryTrace {
    /// Values per row.
    pub width: usize,
    /// The rows, row-major.
    pub data: Vec<f64>,
}

impl MemoryTrace {
    /// Number of rows recorded.
    pub fn rows(&self) -> usize {
        self.data.len().checked_div(self.width).unwrap_or(0)
    }
    /// Column `c` as a vector.
    pub fn column(&self, c: usize) -> Vec<f64> {
        self.data.chunks_exact(self.width).map(|r| r[c]).collect()
    }
}

impl StepObserver for MemoryTrace {
    fn record(&mut self, row: &[f64]) -> Result<(), String> {
        self.width = row.len();
        self.data.extend_from_slice(row);
        Ok(())
    }
}

/// Result of a run.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Why the run stopped.
    pub stop: StopReason,
    /// The step index reached (the steps taken since t = 0).
    pub steps_taken: usize,
    /// Rows handed to the observer.
    pub rows_written: usize,
    /// The state at the stop.
    pub final_state: State,
    /// Sum-of-exponential terms per hereditary material (0 for direct).
    pub history_terms: Vec<usize>,
    /// Achieved relative kernel error per material (0 for direct).
    pub kernel_error: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each reason is stated with its detail — the signal, the time of the blow-up, the
    /// failed write — and the four statements differ (the CLI prints them as the run's status).
    #[test]
    fn stop_reasons_are_stated_with_their_detail() {
        let said = [
            StopReason::Completed.describe(),
            StopReason::Interrupted("SIGTERM".into()).describe(),
            StopReason::BlowUp { t: 0.125 }.describe(),
            StopReason::RecordFailed("No space left on device".into()).describe(),
        ];
        assert_eq!(said[0], "completed");
        assert!(
            said[1].contains("interrupted") && said[1].contains("SIGTERM"),
            "{}",
            said[1]
        );
        assert!(
            said[2].contains("blow-up") && said[2].contains("t = 0.125 s"),
            "{}",
            said[2]
        );
        assert!(
            said[3].contains("failed") && said[3].contains("No space left on device"),
            "{}",
            said[3]
        );
        for (i, a) in said.iter().enumerate() {
            assert!(said[i + 1..].iter().all(|b| b != a), "{said:?}");
        }
    }

    /// A trace of three known rows of three values: three rows, and each column the values
    /// recorded in it; a trace nothing was recorded to has no rows.
    #[test]
    fn a_memory_trace_gives_back_the_rows_and_columns_recorded() {
        let mut trace = MemoryTrace::default();
        assert_eq!(trace.rows(), 0);
        for i in 0..3 {
            let x = i as f64;
            trace.record(&[0.5 * x, 10.0 + x, -x]).expect("in memory");
        }
        assert_eq!(trace.rows(), 3);
        assert_eq!(trace.column(0), vec![0.0, 0.5, 1.0]);
        assert_eq!(trace.column(1), vec![10.0, 11.0, 12.0]);
        assert_eq!(trace.column(2), vec![0.0, -1.0, -2.0]);
    }
}
