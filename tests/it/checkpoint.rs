//! A run checkpointed and continued equals the uninterrupted run bit for bit (SPEC §9):
//! every trace row, every tracking row, the run-up summary and the final state, for both
//! history methods, on cases with hereditary materials and absorbers (a constant speed and a
//! run-up), with checkpoints inside tracking windows; and states of another run refused.

use std::path::Path;

use rheodyn::evaluation::{RunUp, RunUpState};
use rheodyn::model::{Case, Model, Rotor};
use rheodyn::settings::{HistoryMethod, Scheme, TimeSettings, TimeStep};
use rheodyn::time::checkpoint::{decode, encode, Fingerprint};
use rheodyn::time::{Integrator, State, StateError, StepObserver, StepSignals, StopReason};

/// Every written row, every tracking row, fed by every step.
struct Keep {
    run_up: RunUp,
    rows: Vec<f64>,
    tracking: Vec<f64>,
    /// Time of every tracking row's window centre.
    windows: Vec<f64>,
}

impl StepObserver for Keep {
    fn record(&mut self, row: &[f64]) -> Result<(), String> {
        self.rows.extend_from_slice(row);
        Ok(())
    }
    fn every_step(&self) -> bool {
        true
    }
    fn step(&mut self, s: &StepSignals<'_>) -> Result<(), String> {
        if let Some(r) = self.run_up.step(s) {
            self.windows.push(r[0]);
            self.tracking.extend_from_slice(r);
        }
        Ok(())
    }
}

fn keep(model: &Model, case: &Case, integ: &Integrator) -> Keep {
    Keep {
        run_up: RunUp::new(model, &case.evaluation(), integ),
        rows: Vec::new(),
        tracking: Vec::new(),
        windows: Vec::new(),
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// The state's bytes: equal bytes are equal bits of every number in it.
fn state_bytes(fp: &Fingerprint, s: &State) -> Vec<u8> {
    encode(fp, s).expect("encode")
}

struct Setup {
    case: Case,
    model: Model,
    rotor: Rotor,
    settings: TimeSettings,
}

fn setup(case: &str, rotor: Rotor, dt: f64, duration: f64, history: HistoryMethod) -> Setup {
    let case = Case::load(Path::new(case)).expect("case");
    let model = Model::build(&case).expect("model");
    let settings =
        TimeSettings::new(TimeStep::new(dt).unwrap(), duration, history, 7).expect("time settings");
    Setup {
        case,
        model,
        rotor,
        settings,
    }
}

/// Run straight, then in legs ending at `cuts` — each leg's state and run-up state through
/// checkpoint bytes into a fresh integrator and a fresh evaluation — and compare.
fn straight_equals_continued(s: &Setup, cuts: &[usize]) {
    let fp = Fingerprint::of_run(s.case.text(), &s.settings, &s.rotor, &[]);
    let straight_integ = Integrator::new(&s.model, s.rotor.clone(), s.settings).unwrap();
    let mut straight = keep(&s.model, &s.case, &straight_integ);
    let sol = straight_integ.run(&mut straight);
    assert_eq!(sol.stop, StopReason::Completed);
    assert_eq!(sol.final_state.step, s.settings.steps());
    assert!(
        straight.windows.len() >= 3,
        "{} tracking windows: too few to test",
        straight.windows.len()
    );

    let (mut rows, mut tracking) = (Vec::new(), Vec::new());
    let mut carried: Option<(Vec<u8>, Vec<u8>)> = None;
    let mut last = None;
    for &until in cuts.iter().chain([&s.settings.steps()]) {
        // a new integrator and a new evaluation for every leg: nothing carries over but bytes
        let mut integ = Integrator::new(&s.model, s.rotor.clone(), s.settings).unwrap();
        let mut obs = keep(&s.model, &s.case, &integ);
        let from = carried.take().map(|(state, run_up)| {
            let state: State = decode(&state, &fp).expect("decode state");
            let run_up: RunUpState = decode(&run_up, &fp).expect("decode run-up");
            obs.run_up.restore(run_up).expect("restore run-up");
            state
        });
        let at = from.as_ref().map_or(0, |st| st.step);
        let leg = integ
            .run_to(from, until, &mut obs)
            .expect("a state of this run");
        assert_eq!(leg.stop, StopReason::Completed);
        assert_eq!(leg.final_state.step, until);
        // a checkpoint inside a tracking window: the first window fitted after the cut ends
        // after it and starts before it (its centre is less than half a window, 4 of the
        // 8 revolutions the windows are apart by one of, past the cut)
        if let (Some(&first), true) = (obs.windows.first(), at > 0) {
            let t_cut = at as f64 * s.settings.dt().get();
            let revolution = straight.windows[1] - straight.windows[0];
            assert!(
                first - 4.0 * revolution < t_cut,
                "cut at {t_cut} s, next window centre {first} s"
            );
        }
        rows.extend_from_slice(&obs.rows);
        tracking.extend_from_slice(&obs.tracking);
        carried = Some((
            state_bytes(&fp, &leg.final_state),
            encode(&fp, &obs.run_up.state()).expect("encode run-up"),
        ));
        last = Some((leg, obs));
    }
    let (leg, obs) = last.expect("a leg");
    assert_eq!(rows.len(), straight.rows.len());
    assert!(bits(&rows) == bits(&straight.rows), "trace rows differ");
    assert!(
        bits(&tracking) == bits(&straight.tracking),
        "tracking rows differ"
    );
    assert_eq!(
        format!("{:?}", obs.run_up.summary()),
        format!("{:?}", straight.run_up.summary()),
        "summary differs"
    );
    assert!(
        state_bytes(&fp, &leg.final_state) == state_bytes(&fp, &sol.final_state),
        "final states differ"
    );
}

#[test]
fn two_mass_absorber_continues_bit_for_bit_with_both_histories() {
    for history in [HistoryMethod::Direct, HistoryMethod::fast(1e-8).unwrap()] {
        // 50 Hz at dt 1e-4: 200 steps a revolution, 8-revolution windows of 1600 steps; the
        // cuts are off every revolution boundary
        let s = setup(
            "cases/two_mass_absorber.toml",
            Rotor::Constant { speed_hz: 50.0 },
            1e-4,
            0.45,
            history,
        );
        assert!(!s.model.hereditary().is_empty() && !s.model.absorbers().is_empty());
        straight_equals_continued(&s, &[1, 1733, 2950]);
    }
}

#[test]
fn paper_machine_run_up_continues_bit_for_bit_with_both_histories() {
    for history in [HistoryMethod::Direct, HistoryMethod::fast(1e-8).unwrap()] {
        let s = setup(
            "cases/paper_machine_startup.toml",
            Rotor::RunUp {
                from_hz: 45.0,
                to_hz: 52.0,
                duration_s: 0.5,
            },
            1e-4,
            0.4,
            history,
        );
        assert!(!s.model.hereditary().is_empty() && !s.model.absorbers().is_empty());
        straight_equals_continued(&s, &[2011]);
    }
}

#[test]
fn sdof_continues_bit_for_bit() {
    let s = setup(
        "cases/sdof.toml",
        Rotor::Constant { speed_hz: 20.0 },
        5e-4,
        1.0,
        HistoryMethod::fast(1e-10).unwrap(),
    );
    straight_equals_continued(&s, &[3, 999, 1001]);
}

/// The extrapolated scheme's state holds its finer levels: a run continued from checkpoint
/// bytes is the uninterrupted one bit for bit, and a Newmark state is refused by it.
#[test]
fn extrapolated_scheme_continues_bit_for_bit() {
    for history in [HistoryMethod::Direct, HistoryMethod::fast(1e-8).unwrap()] {
        let mut s = setup(
            "cases/two_mass_absorber.toml",
            Rotor::Constant { speed_hz: 50.0 },
            2e-4,
            0.3,
            history,
        );
        s.settings = s.settings.with_scheme(Scheme::Extrapolated);
        straight_equals_continued(&s, &[1, 733, 1001]);
        let mut newmark = Integrator::new(
            &s.model,
            s.rotor.clone(),
            s.settings.with_scheme(Scheme::Newmark),
        )
        .unwrap();
        let plain = newmark.initial_state();
        let ext = Integrator::new(&s.model, s.rotor.clone(), s.settings).unwrap();
        assert!(
            matches!(
                ext.check_state(&plain),
                Err(StateError::Levels { found: 0, .. })
            ),
            "{:?}",
            ext.check_state(&plain)
        );
    }
}

/// A state that this run cannot reach is refused with the reason, never stepped: another
/// history method, another model, a step past the end, a time off the step's.
#[test]
fn foreign_states_are_refused() {
    let fast = setup(
        "cases/two_mass_absorber.toml",
        Rotor::Constant { speed_hz: 50.0 },
        1e-4,
        0.01,
        HistoryMethod::fast(1e-8).unwrap(),
    );
    let direct = setup(
        "cases/two_mass_absorber.toml",
        Rotor::Constant { speed_hz: 50.0 },
        1e-4,
        0.01,
        HistoryMethod::Direct,
    );
    let mut fi = Integrator::new(&fast.model, fast.rotor.clone(), fast.settings).unwrap();
    let mut di = Integrator::new(&direct.model, direct.rotor.clone(), direct.settings).unwrap();
    let mut sink = rheodyn::time::MemoryTrace::default();
    let ds = di.run_to(None, 10, &mut sink).unwrap().final_state;
    assert!(matches!(
        fi.run_to(Some(ds.clone()), 20, &mut sink),
        Err(StateError::History { .. })
    ));
    assert_eq!(di.check_state(&ds), Ok(()));
    let mut late = ds.clone();
    late.t = 11.0 * 1e-4;
    assert!(matches!(
        di.check_state(&late),
        Err(StateError::Step { .. })
    ));
    let mut past = ds.clone();
    past.step = direct.settings.steps() + 1;
    assert!(matches!(
        di.check_state(&past),
        Err(StateError::Step { .. })
    ));
    let sdof = setup(
        "cases/sdof.toml",
        Rotor::Constant { speed_hz: 20.0 },
        1e-4,
        0.01,
        HistoryMethod::Direct,
    );
    let si = Integrator::new(&sdof.model, sdof.rotor.clone(), sdof.settings).unwrap();
    assert!(matches!(
        si.check_state(&ds),
        Err(StateError::Coordinates { .. })
    ));
}
