//! The arrow-structured step solve (`rheodyn::time::arrow`, used above 16 coordinates) against
//! the dense fused product on the same models: machines with many one- and two-stage absorbers
//! on oblique axes. Both integrate the same equations with different (but equivalent) memory
//! factors and solves, so the trajectories agree to round-off (measured: 5e−13 of the peak
//! over 3000 steps).

use crate::common;

use common::catalogue::{case_from, PAPER_MACHINE};
use rheodyn::model::{Model, Rotor};
use rheodyn::settings::HistoryMethod;
use rheodyn::settings::{TimeSettings, TimeStep, Tolerance};
use rheodyn::time::{Integrator, StepSolve};

/// The paper machine with `extra` more absorbers: two-stage chains on oblique axes, spread
/// over the body, some viscous, all on the absorber material.
pub(crate) fn many_absorbers(extra: usize) -> String {
    let mut t = PAPER_MACHINE.to_string();
    for i in 0..extra {
        let a = i as f64;
        t += &format!(
            "[[absorber]]\nname = \"X{i}\"\nat = [{:.3}, {:.3}, {:.3}]\naxis = [1.0, {:.3}, {:.3}]\nmass = [{:.3}, {:.3}]\ntuned_hz = [{:.3}, {:.3}]\ndamping = [{:.3}, 0.0]\nmaterial = \"absorber\"\n",
            -0.25 + 0.05 * (a * 0.7).sin(),
            0.2 * (a * 1.3).cos(),
            0.35 * (a * 0.9).sin(),
            0.3 * (a * 0.5).sin(),
            0.2 * (a * 0.8).cos(),
            0.5 + 0.1 * a,
            0.3 + 0.05 * a,
            45.0 + a,
            60.0 + 2.0 * a,
            if i % 3 == 0 { 0.5 } else { 0.0 },
        );
    }
    t
}

fn run(model: &Model, solve: StepSolve, history: HistoryMethod, steps: usize) -> Vec<f64> {
    run_timed(model, solve, history, steps).0
}

/// The trajectory and the wall time of the stepping alone (s).
fn run_timed(
    model: &Model,
    solve: StepSolve,
    history: HistoryMethod,
    steps: usize,
) -> (Vec<f64>, f64) {
    let mut integ = Integrator::new_with(
        model,
        Rotor::Constant { speed_hz: 49.5 },
        TimeSettings::new(
            TimeStep::new(2e-5).expect("step"),
            steps as f64 * 2e-5,
            history,
            1,
        )
        .expect("time settings"),
        solve,
    )
    .expect("integrator");
    let mut s = integ.initial_state();
    let mut out = Vec::with_capacity(steps * model.dim());
    let t0 = std::time::Instant::now();
    for _ in 0..steps {
        assert!(integ.step(&mut s));
        out.extend(s.q.iter());
    }
    (out, t0.elapsed().as_secs_f64())
}

/// The largest difference of two trajectories and the peak of the first.
fn difference(dense: &[f64], arrow: &[f64]) -> (f64, f64) {
    let peak = dense.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = dense
        .iter()
        .zip(arrow)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    (diff, peak)
}

#[test]
fn arrow_solve_matches_the_dense_product() {
    for (extra, history) in [
        (12, HistoryMethod::Fast(Tolerance::DEFAULT)),
        (5, HistoryMethod::Direct),
    ] {
        let case = case_from("many_absorbers.toml", &many_absorbers(extra));
        let model = Model::build(&case).expect("the model assembles");
        assert!(model.dim() > 16, "{} coordinates", model.dim());
        let steps = 3000;
        let dense = run(&model, StepSolve::Dense, history, steps);
        let arrow = run(&model, StepSolve::Auto, history, steps);
        let (diff, peak) = difference(&dense, &arrow);
        eprintln!(
            "{} coordinates, {history:?}: max |arrow − dense| = {diff:.3e} of peak {peak:.3e}",
            model.dim()
        );
        assert!(peak > 0.0);
        assert!(diff <= 1e-10 * peak, "{diff:e} of {peak:e}");
    }
}

/// The benchmark cases with 50 and 200 small absorbers, both solves over the same steps: they
/// agree, and the wall time of the stepping of each is printed (measured here, never asserted):
/// `cargo test --release --test it -- arrow_solve:: --ignored --nocapture`.
#[test]
#[ignore]
fn many_absorber_benchmark_cases() {
    for file in ["abs50.toml", "abs200.toml"] {
        let path = format!("{}/benches/cases/{file}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).expect("benchmark case");
        let model = Model::build(&case_from(file, &text)).expect("the model assembles");
        let steps = 100_000;
        let history = HistoryMethod::Fast(Tolerance::DEFAULT);
        let (dense, t_dense) = run_timed(&model, StepSolve::Dense, history, steps);
        let (arrow, t_arrow) = run_timed(&model, StepSolve::Auto, history, steps);
        let (diff, peak) = difference(&dense, &arrow);
        eprintln!(
            "{file}: {} coordinates, {steps} steps: dense {:.2} µs/step, arrow {:.2} µs/step; max difference {:.1e} of peak",
            model.dim(),
            1e6 * t_dense / steps as f64,
            1e6 * t_arrow / steps as f64,
            diff / peak
        );
        assert!(diff <= 1e-10 * peak, "{diff:e} of {peak:e}");
    }
}
