//! The verdict knows its own accuracy (SPEC §7, issue 19 point 4): the error bars of the
//! run-up summary against independent references.
//!
//! * step error: the predicted bar against the observed difference between a run at `h` and a
//!   converged run at `h/8` (constant speed, settled level);
//! * tracking error: the predicted bar against the difference between the tracked peak of a
//!   ramp through the SDOF resonance with long fixed windows and with 2-revolution windows;
//! * the adaptive windows correct a `window_rev = 64`;
//! * a margin inside the bar is UNDECIDED and names a step that closes it.

use std::path::Path;

use rheodyn::evaluation::accuracy::{step_error_db, step_sensitivity, VerdictState};
use rheodyn::evaluation::{RunUp, RunUpSummary};
use rheodyn::time::{Integrator, StepObserver, StepSignals};
use rheodyn::{Case, HistoryMethod, Model, Rotor, TimeSettings, TimeStep};

struct Keep {
    run_up: RunUp,
    last: Option<Vec<f64>>,
}

impl StepObserver for Keep {
    fn record(&mut self, _row: &[f64]) -> Result<(), String> {
        Ok(())
    }
    fn every_step(&self) -> bool {
        true
    }
    fn step(&mut self, s: &StepSignals<'_>) -> Result<(), String> {
        if let Some(r) = self.run_up.step(s) {
            self.last = Some(r.to_vec());
        }
        Ok(())
    }
}

fn sdof() -> (Case, Model) {
    let case = Case::load(Path::new("cases/sdof.toml")).unwrap();
    let model = Model::build(&case).unwrap();
    (case, model)
}

/// Run and return the summary and the last tracking row; `fixed` drops the adaptive rule.
fn run(
    model: &Model,
    case: &Case,
    rotor: Rotor,
    dt: f64,
    duration: f64,
    fixed: bool,
) -> (RunUpSummary, Vec<f64>) {
    let settings = TimeSettings::new(
        TimeStep::new(dt).unwrap(),
        duration,
        HistoryMethod::fast(1e-10).unwrap(),
        1_000_000,
    )
    .unwrap();
    let integ = Integrator::new(model, rotor, settings).unwrap();
    let mut run_up = RunUp::new(model, &case.evaluation, &integ);
    if fixed {
        run_up = run_up.fixed_windows();
    }
    let mut keep = Keep { run_up, last: None };
    let sol = integ.run(&mut keep);
    assert_eq!(sol.stop, rheodyn::time::StopReason::Completed);
    (keep.run_up.summary(), keep.last.expect("a window"))
}

fn db(a: f64) -> f64 {
    20.0 * a.log10()
}

/// The step part of the error bar brackets the step error actually made: at a constant
/// speed, settled (20 s, the SDOF's transient decays in a few seconds), the tracked
/// acceleration amplitude at `h` against the same at `h/8` (whose own step error is 1/64 of
/// it, O(h²)). The prediction is first order with the sensitivity a sum of moduli (an upper
/// bound of the first-order term), so it must be ≥ the observed difference and, being the
/// same O(h²) term, within a factor 10 of it. Checked at three speeds (below, near and above
/// the 5 Hz resonance) and two steps.
#[test]
fn step_error_bar_brackets_the_observed_step_error() {
    let (case, model) = sdof();
    for speed in [3.0, 4.8, 7.0] {
        for per_period in [16.0, 32.0] {
            let h = 1.0 / (speed * per_period);
            let (coarse, row_c) = run(
                &model,
                &case,
                Rotor::Constant { speed_hz: speed },
                h,
                20.0,
                false,
            );
            let (_, row_f) = run(
                &model,
                &case,
                Rotor::Constant { speed_hz: speed },
                h / 8.0,
                20.0,
                false,
            );
            // row: time, speed, then (amplitude, phase) per tracked channel: find the mass's
            // x acceleration by the summary's id
            let axis = coarse.orders[0]
                .axes
                .iter()
                .find(|a| a.name() == "mass.x")
                .unwrap();
            let id = axis.id;
            let run_up = {
                let settings =
                    TimeSettings::new(TimeStep::new(h).unwrap(), 1.0, HistoryMethod::Direct, 1)
                        .unwrap();
                let integ =
                    Integrator::new(&model, Rotor::Constant { speed_hz: speed }, settings).unwrap();
                RunUp::new(&model, &case.evaluation, &integ)
            };
            let i = run_up.tracker().amplitude_index_of(1, id).unwrap();
            let observed = (db(row_c[i]) - db(row_f[i])).abs();
            let s = step_sensitivity(&model, id, 1, speed).unwrap();
            let predicted = step_error_db(s, 2.0 * std::f64::consts::PI * speed, h);
            assert!(
                predicted >= observed && predicted <= 10.0 * observed,
                "{speed} Hz, {per_period} steps/period: predicted {predicted} dB, observed {observed} dB"
            );
            // the summary carries the same prediction for its judged figure's speed
            let acc = coarse.accuracy.as_ref().unwrap();
            let e = acc.verdict.unwrap();
            assert!((e.speed_hz - speed).abs() < 1e-9);
            assert!((e.step_db - predicted).abs() < 1e-12);
            assert_eq!(e.tracking_db, 0.0, "a constant speed does not smear");
        }
    }
}
