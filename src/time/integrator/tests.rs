use crate::model::{Case, LoadShape, Model};
use crate::settings::{HistoryMethod, TimeSettings, TimeStep};
use crate::time::{simulate_in_memory, StopReason};

/// The integrator still detects a blow-up when a model bypasses `Model::build`'s guards (an
/// unbalance of 1e305 kg·m set in the built model): it stops at the first step, with the
/// time. A unit test: only the crate itself can build a model past its guards.
#[test]
fn the_integrator_stops_at_a_blow_up_of_a_model_built_past_the_guards() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper_machine.toml");
    let case = Case::load(&path).expect("paper case");
    // past Model::build's check: its loads made unbalances of 1e305 kg·m afterwards
    let mut model = Model::build(&case).expect("paper model");
    for l in &mut model.loads {
        l.shape = match l.shape.clone() {
            LoadShape::Harmonic { vector, .. } => LoadShape::Unbalance {
                v2: nalgebra::DVector::zeros(vector.len()),
                v1: vector,
                mass_radius: 1e305,
            },
            other => other,
        };
    }
    let settings = TimeSettings::new(
        TimeStep::new(1e-4).expect("step"),
        0.01,
        HistoryMethod::fast(1e-10).expect("tolerance"),
        1,
    )
    .expect("settings");
    let (_, trace, sol) = simulate_in_memory(
        &model,
        crate::model::Rotor::Constant { speed_hz: 50.0 },
        settings,
    )
    .expect("integrator");
    match sol.stop {
        StopReason::BlowUp { t } => assert!((t - 1e-4).abs() < 1e-12, "at the first step: {t}"),
        other => panic!("expected a blow-up, got {other:?}"),
    }
    assert!(trace.rows() >= 1 && sol.steps_taken <= 1, "stopped at once");
}

/// `K = L Lᵀ` with as many columns as `K` has positive eigenvalues, whatever the units of `K`:
/// a rank-2 matrix of four coordinates scaled from 1e−9 to 1e9 keeps its two columns (the
/// threshold `n ε λ_max` is relative), and a zero stiffness gives no memory coordinate.
#[test]
fn the_memory_factor_keeps_the_rank_of_the_stiffness_at_any_scale() {
    use nalgebra::{DMatrix, DVector};
    let u = DVector::from_vec(vec![1.0, -0.3, 0.7, 0.2]);
    let w = DVector::from_vec(vec![0.1, 0.9, -0.4, 0.5]);
    let k1 = &u * u.transpose() + &w * w.transpose();
    for scale in [1e-9, 1e-3, 1.0, 1e3, 1e9] {
        let k = &k1 * scale;
        let l = super::low_rank_factor(&k);
        assert_eq!(l.ncols(), 2, "rank of K at scale {scale}");
        let err = (&l * l.transpose() - &k).abs().max();
        assert!(err < 1e-14 * scale, "L Lᵀ − K = {err:e} at scale {scale}");
    }
    assert_eq!(super::low_rank_factor(&DMatrix::zeros(3, 3)).ncols(), 0);
}

/// What an observer is handed by a run of 10 steps writing every 4th: the rows of steps 0, 4,
/// 8 and the last, 10, at `t = n h`; every step (0 … 10) only to an observer that asks for
/// them — not to one that leaves [`StepObserver::every_step`] at its default; and the rows
/// counted alike by [`Solution::rows_written`] and [`MemoryTrace::rows`]; the final state holds
/// the 11 values `y_0 … y_10` of the spring's direct history.
#[test]
fn an_observer_gets_every_kth_row_and_the_last_and_every_step_only_when_it_asks() {
    use crate::time::{Integrator, MemoryTrace, StepObserver, StepSignals};
    #[derive(Default)]
    struct RowsOnly {
        rows: Vec<f64>,
        steps: Vec<f64>,
    }
    impl StepObserver for RowsOnly {
        fn record(&mut self, row: &[f64]) -> Result<(), String> {
            self.rows.push(row[0]);
            Ok(())
        }
        fn step(&mut self, s: &StepSignals<'_>) -> Result<(), String> {
            self.steps.push(s.t);
            Ok(())
        }
    }
    #[derive(Default)]
    struct EveryStep(RowsOnly);
    impl StepObserver for EveryStep {
        fn record(&mut self, row: &[f64]) -> Result<(), String> {
            self.0.record(row)
        }
        fn every_step(&self) -> bool {
            true
        }
        fn step(&mut self, s: &StepSignals<'_>) -> Result<(), String> {
            self.0.step(s)
        }
    }
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/sdof.toml");
    let case = Case::load(&path).expect("sdof case");
    let model = Model::build(&case).expect("sdof model");
    let rotor = case.rotor().cloned().expect("[rotor]");
    let h = 1e-3;
    let settings = TimeSettings::new(
        TimeStep::new(h).expect("step"),
        10.0 * h,
        HistoryMethod::Direct,
        4,
    )
    .expect("settings");
    let at = |steps: &[usize]| steps.iter().map(|&n| n as f64 * h).collect::<Vec<_>>();
    let run = |o: &mut dyn StepObserver| {
        let sol = Integrator::new(&model, rotor.clone(), settings)
            .expect("integrator")
            .run(o);
        assert_eq!(sol.stop, StopReason::Completed);
        assert_eq!(sol.steps_taken, 10);
        sol
    };
    let mut rows_only = RowsOnly::default();
    let sol = run(&mut rows_only);
    assert_eq!(rows_only.rows, at(&[0, 4, 8, 10]));
    assert!(
        rows_only.steps.is_empty(),
        "steps handed to an observer that did not ask"
    );
    assert_eq!(sol.rows_written, 4);
    // the direct history of the one hereditary spring holds y_0 … y_10
    let histories = sol.final_state.histories();
    assert_eq!(histories.len(), model.hereditary().len());
    assert!(histories.iter().all(|hs| hs.len() == 11), "{histories:?}");
    let mut every = EveryStep::default();
    run(&mut every);
    assert_eq!(every.0.rows, at(&[0, 4, 8, 10]));
    assert_eq!(every.0.steps, at(&(0..=10).collect::<Vec<_>>()));
    let mut trace = MemoryTrace::default();
    let sol = run(&mut trace);
    assert_eq!((trace.rows(), sol.rows_written), (4, 4));
    assert_eq!(trace.column(0), at(&[0, 4, 8, 10]));
}

/// Which solve steps a model (module docs): the arrow-structured solve for a machine of more
/// than `PAD` = 16 coordinates under [`StepSolve::Auto`]; the dense product at 16 or fewer and
/// always under [`StepSolve::Dense`] — the reference `tests/it/arrow_solve.rs` compares the
/// arrow solve with, which would compare it with itself otherwise. The paper machine has 10
/// coordinates; three two-stage absorbers more make 16, four make 18.
#[test]
fn the_arrow_solve_steps_machines_above_the_padding_and_never_the_dense_reference() {
    use crate::simd::PAD;
    use crate::time::{Integrator, StepSolve};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let paper = std::fs::read_to_string(dir.join("cases/paper_machine.toml")).expect("paper case");
    let with_absorbers = |extra: usize| {
        let mut text = paper.clone();
        for i in 0..extra {
            text += &format!(
                "[[absorber]]\nname = \"X{i}\"\nat = [-0.25, 0.1, {:.2}]\naxis = \"y\"\nmass = [0.5, 0.3]\ntuned_hz = [{}, {}]\nmaterial = \"absorber\"\n",
                0.1 * i as f64,
                45 + i,
                60 + 2 * i
            );
        }
        let case = Case::parse(&dir.join("paper_machine_more.toml"), &text).expect("case");
        Model::build(&case).expect("model")
    };
    let settings = TimeSettings::new(
        TimeStep::new(1e-4).expect("step"),
        1e-3,
        HistoryMethod::Direct,
        1,
    )
    .expect("settings");
    // (absorbers more, coordinates, arrow solve under Auto)
    for (extra, dim, auto_arrow) in [(0, 10, false), (3, PAD, false), (4, 18, true)] {
        let model = with_absorbers(extra);
        assert_eq!(model.dim(), dim, "{extra} absorbers more");
        for solve in [StepSolve::Auto, StepSolve::Dense] {
            let rotor = crate::model::Rotor::Constant { speed_hz: 50.0 };
            let integ = Integrator::new_with(&model, rotor, settings, solve).expect("integrator");
            let arrow = solve == StepSolve::Auto && auto_arrow;
            assert_eq!(integ.arrow.is_some(), arrow, "{dim} coordinates, {solve:?}");
        }
    }
}
