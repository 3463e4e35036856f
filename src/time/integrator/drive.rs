//! Driving a run: from the initial state or a checkpointed one to a step, every step's
//! signals and every written row to the [`StepObserver`], progress reports every
//! [`PROGRESS_EVERY`] steps (through which it can stop), and the [`Solution`].

use super::{rotor, Integrator, State, StateError, PROGRESS_EVERY};
use crate::time::{Progress, Solution, StepObserver, StopReason};

impl Integrator<'_> {
    /// Run to the requested duration, writing every `every`-th step to `observer`.
    pub fn run(mut self, observer: &mut dyn StepObserver) -> Solution {
        let s = self.initial_state();
        let steps = self.settings.steps();
        self.drive(s, true, steps, observer)
    }

    /// Run from `from` to step `until` (at most the run's last step), or until the observer
    /// stops, and hand back the state reached in [`Solution::final_state`] — to checkpoint it
    /// and continue later with another call (the run is then the same, bit for bit, as one
    /// [`Integrator::run`]).
    ///
    /// `from = None` starts at the initial state and writes its row first, as `run` does;
    /// `Some(state)` continues a state this run reached before (checked by
    /// [`Integrator::check_state`]) whose step was already given to the observer: its row is
    /// not written again. Rows are written at every `every`-th step and at the run's last step,
    /// as by `run`; [`Solution::rows_written`] counts those of this call.
    /// [`StopReason::Completed`] means `until` was reached.
    pub fn run_to(
        &mut self,
        from: Option<State>,
        until: usize,
        observer: &mut dyn StepObserver,
    ) -> Result<Solution, StateError> {
        let until = until.min(self.settings.steps());
        Ok(match from {
            None => {
                let s = self.initial_state();
                self.drive(s, true, until, observer)
            }
            Some(s) => {
                self.check_state(&s)?;
                self.drive(s, false, until, observer)
            }
        })
    }

    /// Step `s` to `until`, its own row (and step signals) first when `first`.
    fn drive(
        &mut self,
        mut s: State,
        first: bool,
        until: usize,
        observer: &mut dyn StepObserver,
    ) -> Solution {
        let steps = self.settings.steps();
        let every = self.settings.every();
        let each = observer.every_step();
        let mut rows = 0;
        let mut stop = StopReason::Completed;
        if first {
            let signals = if each {
                observer.step(&self.fill_basis(&s))
            } else {
                Ok(())
            };
            let row = self.fill_row(&s).to_vec();
            if let Err(e) = signals.and_then(|()| observer.record(&row)) {
                stop = StopReason::RecordFailed(e);
            } else {
                rows += 1;
            }
        }
        while stop == StopReason::Completed && s.step < until {
            if !self.step(&mut s) {
                stop = StopReason::BlowUp { t: s.t };
                break;
            }
            let written = s.step.is_multiple_of(every) || s.step == steps;
            if each {
                if let Err(e) = observer.step(&self.fill_basis(&s)) {
                    stop = StopReason::RecordFailed(e);
                    break;
                }
            }
            if written {
                let row = self.fill_row(&s);
                if let Err(e) = observer.record(row) {
                    stop = StopReason::RecordFailed(e);
                    break;
                }
                rows += 1;
            }
            if s.step.is_multiple_of(PROGRESS_EVERY) {
                let p = Progress {
                    t: s.t,
                    duration: self.settings.duration(),
                    step: s.step,
                    steps,
                    speed_hz: rotor::speed_hz(&self.rotor, s.t),
                };
                if let Some(why) = observer.progress(&p) {
                    stop = why;
                }
            }
        }
        Solution {
            stop,
            steps_taken: s.step,
            rows_written: rows,
            final_state: s,
            history_terms: self.memories.iter().map(|m| m.history.terms()).collect(),
            kernel_error: self
                .memories
                .iter()
                .map(|m| m.history.kernel_error())
                .collect(),
        }
    }
}
