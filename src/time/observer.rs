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
