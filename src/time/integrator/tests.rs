use crate::model::{Case, LoadShape, Model};
use crate::settings::{HistoryMethod, TimeSettings, TimeStep};
use crate::time::{simulate_in_memory, StopReason};

/// A case of the crate (path relative to its root) and its model.
fn case_and_model(rel: &str) -> (Case, Model) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    let case = Case::load(&path).expect("case");
    let model = Model::build(&case).expect("model");
    (case, model)
}

/// Direct-history settings: step `h` (s), `duration` (s), every `every`-th row written.
fn direct(h: f64, duration: f64, every: usize) -> TimeSettings {
    TimeSettings::new(
        TimeStep::new(h).expect("step"),
        duration,
        HistoryMethod::Direct,
        every,
    )
    .expect("settings")
}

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
    let (case, model) = case_and_model("cases/sdof.toml");
    let rotor = case.rotor().cloned().expect("[rotor]");
    let h = 1e-3;
    let settings = direct(h, 10.0 * h, 4);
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
    let settings = direct(1e-4, 1e-3, 1);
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

/// What the integrator reports of itself against what it was built from, on the SDOF (one
/// hereditary spring, one coordinate): the settings and duration given; `L_m` with
/// `L Lᵀ = K_m`; under the fast history the number of exponentials and the achieved kernel
/// error of a history built alone from the same kernel, step and tolerance (several terms,
/// `0 < error ≤ 1e−10`) and the same as the run's [`crate::time::Solution`] reports; under the
/// direct history no exponential and no error; no foundation signals without `[[base]]`.
#[test]
fn the_integrator_reports_the_settings_factor_and_histories_it_was_built_from() {
    use crate::time::history::MaterialHistory;
    use crate::time::{Integrator, MemoryTrace};
    let (case, model) = case_and_model("cases/sdof.toml");
    let rotor = case.rotor().cloned().expect("[rotor]");
    let spring = &model.hereditary()[0];
    let fast = HistoryMethod::fast(1e-10).expect("tolerance");
    for method in [fast, HistoryMethod::Direct] {
        let settings = TimeSettings::new(TimeStep::new(1e-3).expect("step"), 0.02, method, 5)
            .expect("settings");
        let integ = Integrator::new(&model, rotor.clone(), settings).expect("integrator");
        assert_eq!(integ.settings(), settings);
        assert_eq!(integ.duration(), 0.02);
        let l = integ.memory_factor(0);
        assert_eq!(l.shape(), (1, 1), "rank of a one-coordinate spring");
        let k = spring.stiffness[(0, 0)];
        assert!(
            ((l * l.transpose())[(0, 0)] - k).abs() < 1e-12 * k,
            "L Lᵀ = K"
        );
        let alone = MaterialHistory::new(
            &spring.kernel,
            settings.dt(),
            1,
            method,
            settings.steps() + 1,
        )
        .expect("history");
        let (terms, error) = (alone.terms(), alone.kernel_error());
        if method == fast {
            assert!(terms >= 2, "{terms} exponentials");
            assert!(error > 0.0 && error <= 1e-10, "kernel error {error:e}");
        } else {
            assert_eq!((terms, error), (0, 0.0));
        }
        assert_eq!(integ.history_terms(), vec![terms], "{method:?}");
        assert_eq!(integ.kernel_errors(), vec![error], "{method:?}");
        assert!(integ.foundation_signals().is_empty());
        let sol = integ.run(&mut MemoryTrace::default());
        assert_eq!(
            (sol.history_terms, sol.kernel_error),
            (vec![terms], vec![error])
        );
    }
}

/// The foundation signals `[u; u̇; ü; R ∗ u]` the last step used, on the one-mass mount under
/// a half-sine base pulse (`tests/reference/sls_half_sine.toml`: A = 150 m/s², D = 11 ms from
/// t₀ = 10 ms; `R(s) = 40 e^{−100 s}` 1/s): after 150 steps of 1e−4 s, at t = 15 ms inside the
/// pulse, the motion's closed forms `ü = A sin ωτ`, `u̇ = A/ω (1 − cos ωτ)`,
/// `u = A/ω (τ − sin(ωτ)/ω)` (`ω = π/D`, `τ = t − t₀`) and the memory integral of the
/// piecewise-linear interpolant of the sampled `u`, by hand: on each step
/// `∫ A_R e^{−β(t−τ)} (u_i + (u_{i+1} − u_i)(τ − τ_i)/h) dτ` in closed form.
#[test]
fn the_foundation_signals_are_the_base_motion_and_its_memory_integral_at_the_last_step() {
    use crate::time::Integrator;
    use std::f64::consts::PI;
    let (_, model) = case_and_model("tests/reference/sls_half_sine.toml");
    let h = 1e-4;
    let settings = direct(h, 0.02, 1);
    let mut integ = Integrator::new(
        &model,
        crate::model::Rotor::Constant { speed_hz: 0.0 },
        settings,
    )
    .expect("integrator");
    let (a, d, t0) = (150.0, 0.011, 0.01);
    let w = PI / d;
    let u = |t: f64| {
        let tau = t - t0;
        if tau <= 0.0 {
            0.0
        } else {
            a / w * (tau - (w * tau).sin() / w)
        }
    };
    let mut s = integ.initial_state();
    for _ in 0..150 {
        assert!(integ.step(&mut s));
    }
    let t = s.t;
    assert_eq!(t.to_bits(), (150.0 * h).to_bits());
    let tau = t - t0;
    let (ar, beta) = (40.0, 100.0);
    // ∫_{τ_i}^{τ_i+h} e^{−β(t−τ)} dτ and ∫ e^{−β(t−τ)} (τ − τ_i)/h dτ
    let conv: f64 = (0..150)
        .map(|i| {
            let (ti, tj) = (i as f64 * h, (i + 1) as f64 * h);
            let (ei, ej) = ((-beta * (t - ti)).exp(), (-beta * (t - tj)).exp());
            let e0 = (ej - ei) / beta;
            let e1 = (ej * (h / beta - 1.0 / (beta * beta)) + ei / (beta * beta)) / h;
            ar * (u(ti) * (e0 - e1) + u(tj) * e1)
        })
        .sum();
    let expected = [
        u(t),
        a / w * (1.0 - (w * tau).cos()),
        a * (w * tau).sin(),
        conv,
    ];
    let got = integ.foundation_signals();
    assert_eq!(
        got.len(),
        4,
        "[u, u̇, ü, R ∗ u] of one base and one material: {got:?}"
    );
    for (k, (g, e)) in got.iter().zip(&expected).enumerate() {
        assert!(
            (g - e).abs() <= 1e-10 * e.abs(),
            "signal {k}: {g:e} against {e:e}"
        );
    }
}

/// Which states [`crate::time::Integrator::check_state`] takes, on the one-mass mount under a
/// half-sine base pulse (`tests/reference/sls_half_sine.toml`: the mount's history and the
/// foundation motion's, two histories): every state of a run of 20 steps, the initial and
/// the last (step = steps) included; not the state one step past the end at that step's own
/// time (a `Step` error), nor a state without the foundation motion's history (`Materials`,
/// found 1, expected 2).
#[test]
fn check_state_takes_every_state_of_a_run_with_a_foundation_motion_and_no_other() {
    use crate::time::{Integrator, StateError};
    let (_, model) = case_and_model("tests/reference/sls_half_sine.toml");
    let h = 1e-4;
    let settings = direct(h, 20.0 * h, 1);
    let steps = settings.steps();
    assert_eq!(steps, 20);
    let rotor = crate::model::Rotor::Constant { speed_hz: 0.0 };
    let mut integ = Integrator::new(&model, rotor, settings).expect("integrator");
    let mut s = integ.initial_state();
    assert_eq!(
        s.histories.len(),
        2,
        "the mount's and the foundation motion's"
    );
    assert_eq!(integ.check_state(&s), Ok(()), "the initial state");
    for _ in 0..steps {
        assert!(integ.step(&mut s));
        assert_eq!(
            integ.check_state(&s),
            Ok(()),
            "the state of step {}",
            s.step
        );
    }
    let mut past = s.clone();
    assert!(integ.step(&mut past));
    assert_eq!(past.t.to_bits(), ((steps + 1) as f64 * h).to_bits());
    assert!(
        matches!(integ.check_state(&past), Err(StateError::Step { step, .. }) if step == steps + 1),
        "{:?}",
        integ.check_state(&past)
    );
    let mut lost = s.clone();
    lost.histories.pop();
    assert_eq!(
        integ.check_state(&lost),
        Err(StateError::Materials {
            found: 1,
            expected: 2
        })
    );
}

/// The extrapolated scheme's state in [`crate::time::Integrator::check_state`], on the SDOF
/// (α = 0.3: levels h, h/2, h/4): every state of 10 coarse steps is taken — the finer level
/// `i` at step `2^i n`, at the coarse time —, a state whose finest level lags one of its
/// steps (at the coarse time still) is refused as a `Levels` error, and so is one whose
/// first finer level is at another time.
#[test]
fn check_state_takes_the_extrapolated_levels_in_lockstep_only() {
    use crate::settings::Scheme;
    use crate::time::{Integrator, StateError};
    let (case, model) = case_and_model("cases/sdof.toml");
    let rotor = case.rotor().cloned().expect("[rotor]");
    let h = 1e-3;
    let settings = direct(h, 10.0 * h, 1).with_scheme(Scheme::Extrapolated);
    let mut integ = Integrator::new(&model, rotor, settings).expect("integrator");
    let mut s = integ.initial_state();
    assert_eq!(s.finer.len(), 2, "levels h/2 and h/4");
    for n in 0..=10 {
        assert_eq!(integ.check_state(&s), Ok(()), "the state of step {n}");
        assert_eq!((s.finer[0].step, s.finer[1].step), (2 * n, 4 * n));
        if n < 10 {
            assert!(integ.step(&mut s));
        }
    }
    let levels = Err(StateError::Levels {
        found: 2,
        expected: 2,
    });
    let mut lagging = s.clone();
    lagging.finer[1].step -= 1;
    assert_eq!(
        integ.check_state(&lagging),
        levels,
        "a level one step behind"
    );
    let mut late = s.clone();
    late.finer[0].t = 11.0 * h;
    assert_eq!(integ.check_state(&late), levels, "a level at another time");
}

/// [`crate::time::Integrator::step`] returns false when the new state is not finite in any
/// level of the extrapolated scheme: on the SDOF (levels h, h/2, h/4) a finer level's
/// displacement made infinite makes the step return false while the coarse level's own state
/// stays finite; the untouched state steps finite.
#[test]
fn a_step_of_the_extrapolated_scheme_is_not_finite_when_a_finer_level_is_not() {
    use crate::settings::Scheme;
    use crate::time::Integrator;
    let (case, model) = case_and_model("cases/sdof.toml");
    let rotor = case.rotor().cloned().expect("[rotor]");
    let settings = direct(1e-3, 0.01, 1).with_scheme(Scheme::Extrapolated);
    let mut integ = Integrator::new(&model, rotor, settings).expect("integrator");
    let mut s = integ.initial_state();
    assert!(integ.step(&mut s), "a step from rest is finite");
    for level in 0..s.finer.len() {
        let mut bad = s.clone();
        bad.finer[level].q[0] = f64::INFINITY;
        assert!(!integ.step(&mut bad), "level {} not finite", level + 1);
        assert!(bad.q.iter().chain(bad.a.iter()).all(|x| x.is_finite()));
    }
    assert!(integ.step(&mut s));
}

/// A step is not finite when the new acceleration is not, though the new displacement is: on
/// the SDOF (h = 1 ms) a state moving at `v_n = 1e305` m/s steps to `q_{n+1} ≈ q_n + h v_n`
/// (≈ 1e302, finite) while `a_{n+1} = 4Δ/h² − 4 v_n/h − a_n` overflows (`4 v_n/h = 4e308`
/// is past the largest double); the step returns false, and the state from rest steps finite.
#[test]
fn a_step_whose_acceleration_overflows_is_not_finite() {
    use crate::time::Integrator;
    let (case, model) = case_and_model("cases/sdof.toml");
    let rotor = case.rotor().cloned().expect("[rotor]");
    let h = 1e-3;
    let mut integ = Integrator::new(&model, rotor, direct(h, 0.01, 1)).expect("integrator");
    let rest = integ.initial_state();
    let mut fast = rest.clone();
    fast.v[0] = 1e305;
    assert!(!integ.step(&mut fast), "the acceleration overflowed");
    let q = fast.q[0];
    assert!(
        q.is_finite() && (q / (h * 1e305) - 1.0).abs() < 1e-3,
        "q = {q:e}"
    );
    assert!(!fast.a[0].is_finite(), "a = {}", fast.a[0]);
    let mut s = rest;
    assert!(integ.step(&mut s));
}
