//! Time-domain integrator against references that are not the code under test.

use crate::common;

use common::catalogue::{paper_machine, RkParams, Sdof};
use rheodyn::model::Model;
use rheodyn::settings::{HistoryMethod, Scheme, TimeSettings, TimeStep};
use rheodyn::time::{channel_index, simulate_in_memory};

fn read_reference(name: &str) -> Vec<(f64, f64)> {
    let path = format!("{}/tests/reference/{name}.csv", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .skip(1)
        .map(|l| {
            let (t, x) = l.split_once(',').expect("t,x");
            (t.parse().expect("t"), x.parse().expect("x"))
        })
        .collect()
}

/// Displacement of the SDOF body at every written step, with direct history.
fn sdof_trace(
    s: &Sdof,
    dt: f64,
    duration: f64,
    every: usize,
    history: HistoryMethod,
) -> Vec<(f64, f64)> {
    let case = s.case();
    let model = Model::build(&case).expect("the model assembles");
    let (ch, trace, sol) = simulate_in_memory(
        &model,
        case.rotor().cloned().expect("the case has a [rotor]"),
        TimeSettings::new(TimeStep::new(dt).unwrap(), duration, history, every).unwrap(),
    )
    .expect("integrator");
    assert_eq!(sol.stop, rheodyn::time::StopReason::Completed);
    let it = channel_index(&ch, "time").unwrap();
    let ix = channel_index(&ch, "body/displacement/x").unwrap();
    trace.column(it).into_iter().zip(trace.column(ix)).collect()
}

fn max_error(run: &[(f64, f64)], reference: &[(f64, f64)]) -> (f64, f64) {
    let peak = reference.iter().fold(0.0f64, |m, r| m.max(r.1.abs()));
    let mut err = 0.0f64;
    for (t, x) in reference {
        let i = run
            .binary_search_by(|p| p.0.total_cmp(t))
            .unwrap_or_else(|i| i.min(run.len() - 1));
        let (tr, xr) = run[i];
        assert!((tr - t).abs() < 1e-9, "output time {tr} vs reference {t}");
        err = err.max((xr - x).abs());
    }
    (err, peak)
}

#[test]
fn memoryless_limit_matches_the_exact_elastic_solution() {
    // m x'' + k x = F sin ωt from rest: x = F/(k − mω²) (sin ωt − (ω/ω0) sin ω0 t)
    let s = Sdof {
        kernel: None,
        ..Sdof::reference()
    };
    let (w, w0) = (
        2.0 * std::f64::consts::PI * s.speed_hz,
        (s.stiffness / s.mass).sqrt(),
    );
    let exact: Vec<(f64, f64)> = (0..=200)
        .map(|i| {
            let t = 0.01 * i as f64;
            (
                t,
                s.force / (s.stiffness - s.mass * w * w)
                    * ((w * t).sin() - w / w0 * (w0 * t).sin()),
            )
        })
        .collect();
    let mut errs = Vec::new();
    for dt in [1e-3, 5e-4, 2.5e-4] {
        let run = sdof_trace(&s, dt, 2.0, 1, HistoryMethod::Direct);
        let (e, peak) = max_error(&run, &exact);
        errs.push(e / peak);
    }
    let order = (errs[1] / errs[2]).log2();
    assert!(
        errs[2] < 2e-4,
        "relative error at dt = 2.5e-4: {:e}",
        errs[2]
    );
    assert!(
        (order - 2.0).abs() < 0.1,
        "observed order {order} (errors {errs:?})"
    );
}

fn check_against_laplace(name: &str, s: Sdof, dts: [f64; 3], duration: f64, finest_tol: f64) {
    let reference = read_reference(name);
    let mut errs = Vec::new();
    for dt in dts {
        let run = sdof_trace(&s, dt, duration, 1, HistoryMethod::Direct);
        let (e, peak) = max_error(&run, &reference);
        errs.push(e / peak);
    }
    let order = (errs[1] / errs[2]).log2();
    assert!(
        errs[2] < finest_tol,
        "{name}: relative error at dt = {}: {:e} (ladder {errs:?})",
        dts[2],
        errs[2]
    );
    assert!(
        (order - 2.0).abs() < 0.15,
        "{name}: observed order {order} (errors {errs:?})"
    );
}

#[test]
fn weakly_singular_sdof_matches_the_inverse_laplace_transform() {
    check_against_laplace(
        "sdof_rk_sine",
        Sdof::reference(),
        [1e-3, 5e-4, 2.5e-4],
        4.0,
        2e-4,
    );
}

#[test]
fn weakly_singular_sdof_step_response_matches_the_inverse_laplace_transform() {
    // a step load: f = F for t > 0 is a harmonic load with phase 90° at zero speed... use a
    // constant speed so low that sin(Φ + 90°) stays 1 within 1e-12 over 4 s
    let case = step_case();
    let model = Model::build(&case).expect("the model assembles");
    let reference = read_reference("sdof_rk_step");
    let mut errs = Vec::new();
    for dt in [1e-3, 5e-4, 2.5e-4] {
        let (ch, trace, _) = simulate_in_memory(
            &model,
            case.rotor().cloned().expect("the case has a [rotor]"),
            TimeSettings::new(TimeStep::new(dt).unwrap(), 4.0, HistoryMethod::Direct, 1).unwrap(),
        )
        .unwrap();
        let run: Vec<(f64, f64)> = trace
            .column(channel_index(&ch, "time").unwrap())
            .into_iter()
            .zip(trace.column(channel_index(&ch, "body/displacement/x").unwrap()))
            .collect();
        let (e, peak) = max_error(&run, &reference);
        errs.push(e / peak);
    }
    // the load jumps at t = 0 (a_0 = F/m): still second order
    let order = (errs[1] / errs[2]).log2();
    assert!(
        errs[2] < 2e-4 && (order - 2.0).abs() < 0.2,
        "step: errors {errs:?}, order {order}"
    );
}

#[test]
fn damped_sdof_with_alpha_07_matches_the_inverse_laplace_transform() {
    let s = damped_sdof();
    check_against_laplace("sdof_damped_sine", s, [1e-3, 5e-4, 2.5e-4], 4.0, 2e-4);
}

#[test]
fn exponential_kernel_sdof_matches_the_equivalent_ode() {
    let s = exponential_sdof();
    check_against_laplace("sdof_exp_sine", s, [1e-3, 5e-4, 2.5e-4], 4.0, 2e-4);
}

#[test]
fn paper_mount_sdof_at_50_hz_matches_the_inverse_laplace_transform() {
    let s = paper_mount_sdof();
    check_against_laplace("sdof_paper_sine", s, [1e-4, 5e-5, 2.5e-5], 0.5, 2e-4);
}

#[test]
fn six_dof_body_with_absorbers_and_exponential_kernels_matches_the_equivalent_ode() {
    // the paper machine with both kernels replaced by exponential ones, at constant 50 Hz
    let text = common::catalogue::PAPER_MACHINE
        .replace("alpha = 0.1\nbeta = 0.05", "alpha = 1.0\nbeta = 5.0")
        .replace("alpha = 0.05\nbeta = 0.025", "alpha = 1.0\nbeta = 20.0")
        .replace("A = 0.01", "A = 2.0")
        .replace("A = 0.001", "A = 4.0")
        .replace(
            "run_up = { from_hz = 46.0, to_hz = 53.0, duration_s = 30.0 }",
            "speed_hz = 48.0",
        );
    let case = common::catalogue::case_from("paper_exp.toml", &text);
    let model = Model::build(&case).expect("the model assembles");
    let duration = 0.2;
    // the equivalent ODE, built from the case text by separate code (tests/it/common), RK4 at 1e-5 s
    let ode = common::ode_reference::OdeMachine::from_case(&text, 48.0);
    assert_eq!(ode.dim(), model.dim());
    let reference = ode.rk4(1e-5, 20_000);
    let peak = reference
        .iter()
        .flatten()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    // every coordinate at the common output times (multiples of 4e-4 s)
    let runs: Vec<Vec<f64>> = [4e-4f64, 2e-4, 1e-4]
        .iter()
        .map(|&dt| {
            let every = (4e-4 / dt).round() as usize;
            let (ch, trace, _) = simulate_in_memory(
                &model,
                case.rotor().cloned().expect("the case has a [rotor]"),
                TimeSettings::new(
                    TimeStep::new(dt).unwrap(),
                    duration,
                    HistoryMethod::Direct,
                    every,
                )
                .unwrap(),
            )
            .unwrap();
            let mut v = Vec::new();
            for name in model.names() {
                let path = if model.names().iter().position(|n| n == name).unwrap() < 6 {
                    format!("body/displacement/{name}")
                } else {
                    let (a, k) = name.rsplit_once('.').unwrap();
                    format!("absorbers/{a}/{k}/displacement")
                };
                v.extend(trace.column(channel_index(&ch, &path).unwrap()));
            }
            v
        })
        .collect();
    let rows = runs[0].len() / model.dim();
    // coordinate-major like the runs; the reference step is 1e-5 s, the outputs every 4e-4 s
    let exact: Vec<f64> = (0..model.dim())
        .flat_map(|i| (0..rows).map(move |r| (r, i)))
        .map(|(r, i)| reference[r * 40][i])
        .collect();
    let err = |v: &[f64]| {
        v.iter()
            .zip(&exact)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
            / peak
    };
    let errs: Vec<f64> = runs.iter().map(|r| err(r)).collect();
    let order = (errs[1] / errs[2]).log2();
    // Richardson extrapolation of the two finest runs removes the h² term: what remains must
    // be far below the raw error if both engines solve the same equations
    let extrapolated: Vec<f64> = runs[2]
        .iter()
        .zip(&runs[1])
        .map(|(f, c)| (4.0 * f - c) / 3.0)
        .collect();
    let e_rich = err(&extrapolated);
    assert!(
        (order - 2.0).abs() < 0.15,
        "observed order {order} (errors {errs:?})"
    );
    assert!(
        errs[2] < 3e-3 && e_rich < 0.03 * errs[2],
        "errors {errs:?}, Richardson-extrapolated {e_rich:e}"
    );
}

#[test]
fn paper_machine_and_two_stage_absorbers_converge_at_second_order() {
    // self-convergence on a step ladder: e(h) = |q_h − q_{h/2}| at common times
    for text in [
        common::catalogue::PAPER_MACHINE.to_string(),
        common::catalogue::PAPER_MACHINE.replace(
            "mass = [9.0]\ntuned_hz = [50.0]",
            "mass = [6.0, 3.0]\ntuned_hz = [50.0, 55.0]",
        ),
    ] {
        let case = common::catalogue::case_from(
            "ladder.toml",
            &text.replace(
                "run_up = { from_hz = 46.0, to_hz = 53.0, duration_s = 30.0 }",
                "run_up = { from_hz = 46.0, to_hz = 53.0, duration_s = 0.1 }",
            ),
        );
        let model = Model::build(&case).expect("the model assembles");
        let runs: Vec<Vec<f64>> = [4e-4f64, 2e-4, 1e-4, 5e-5]
            .iter()
            .map(|&dt| {
                let every = (4e-4 / dt).round() as usize;
                let (ch, trace, _) = simulate_in_memory(
                    &model,
                    case.rotor().cloned().expect("the case has a [rotor]"),
                    TimeSettings::new(
                        TimeStep::new(dt).unwrap(),
                        0.1,
                        HistoryMethod::Direct,
                        every,
                    )
                    .unwrap(),
                )
                .unwrap();
                let mut v = Vec::new();
                for c in ch
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| c.path.contains("displacement"))
                    .map(|(i, _)| i)
                {
                    v.extend(trace.column(c));
                }
                v
            })
            .collect();
        let diff = |a: &Vec<f64>, b: &Vec<f64>| {
            a.iter()
                .zip(b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        };
        let (d1, d2, d3) = (
            diff(&runs[0], &runs[1]),
            diff(&runs[1], &runs[2]),
            diff(&runs[2], &runs[3]),
        );
        let (o1, o2) = ((d1 / d2).log2(), (d2 / d3).log2());
        assert!(
            (o2 - 2.0).abs() < 0.1 && (o1 - 2.0).abs() < 0.2,
            "observed orders {o1:.3}, {o2:.3} (differences {d1:e}, {d2:e}, {d3:e})"
        );
    }
}

#[test]
fn fast_history_agrees_with_direct_on_the_paper_case_for_alpha_from_005_to_1() {
    // 1.5e4 steps here; the 1e5-step comparison is in `cargo bench --bench time_domain`
    for alpha in [0.05, 0.1, 0.5, 0.9, 1.0] {
        let base = paper_machine();
        let mut sets = vec!["rotor.speed_hz=50.0".to_string()];
        for m in base.materials() {
            if m.kernel.is_hereditary() {
                sets.push(format!("materials.{}.alpha={alpha:?}", m.name));
            }
        }
        let case = common::catalogue::with_set(&base, &sets);
        let model = Model::build(&case).expect("the model assembles");
        let run = |history| {
            let (ch, trace, sol) = simulate_in_memory(
                &model,
                case.rotor().cloned().expect("the case has a [rotor]"),
                TimeSettings::new(TimeStep::new(1e-4).unwrap(), 1.5, history, 5).unwrap(),
            )
            .unwrap();
            assert_eq!(sol.stop, rheodyn::time::StopReason::Completed);
            let cols: Vec<usize> = ch
                .iter()
                .enumerate()
                .filter(|(_, c)| c.path.contains("displacement"))
                .map(|(i, _)| i)
                .collect();
            cols.iter()
                .flat_map(|&c| trace.column(c))
                .collect::<Vec<f64>>()
        };
        let d = run(HistoryMethod::Direct);
        let f = run(HistoryMethod::fast(1e-10).unwrap());
        let peak = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let diff = d
            .iter()
            .zip(&f)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        eprintln!(
            "alpha = {alpha}: max |fast − direct| / peak = {:.2e}",
            diff / peak
        );
        // the fit's 1e-10 kernel tolerance gives at most 7.0e-13 of the peak here (α = 0.1 and
        // 0.05, measured; 7.2e-13 with RHEODYN_SIMD=off); 3e-12 leaves a 4× margin, so a fit
        // five times worse than its tolerance fails
        assert!(
            diff <= 3e-12 * peak,
            "alpha = {alpha}: fast and direct differ by {:e} of the peak",
            diff / peak
        );
    }
}

/// The extrapolated scheme (`time::extrapolation`): a run of `s` at `dt`, every output time of
/// the reference written, and the displacement and support force of the body.
fn extrapolated_trace(s: &Sdof, dt: f64, duration: f64, out_dt: f64) -> (Vec<f64>, Vec<f64>) {
    let case = s.case();
    let model = Model::build(&case).expect("the model assembles");
    let every = (out_dt / dt).round() as usize;
    let settings = TimeSettings::new(
        TimeStep::new(dt).unwrap(),
        duration,
        HistoryMethod::Fast(rheodyn::settings::Tolerance::DEFAULT),
        every,
    )
    .unwrap()
    .with_scheme(Scheme::Extrapolated);
    let (ch, trace, sol) = simulate_in_memory(
        &model,
        case.rotor().cloned().expect("the case has a [rotor]"),
        settings,
    )
    .expect("integrator");
    assert_eq!(sol.stop, rheodyn::time::StopReason::Completed);
    (
        trace.column(channel_index(&ch, "body/displacement/x").unwrap()),
        trace.column(channel_index(&ch, "supports/spring/force/x").unwrap()),
    )
}

/// Order ≥ 3 (the scheme's 4, module docs of `time::extrapolation`) of the extrapolated scheme
/// with the fast history against the exact inverse-Laplace solution, at three steps; and the
/// support force, a derived channel through the memory integral, at the same order against a
/// run at a quarter of the finest step.
fn check_extrapolated(name: &str, s: Sdof, dts: [f64; 3], duration: f64) {
    let reference = read_reference(name);
    let out_dt = reference[1].0 - reference[0].0;
    let peak = reference.iter().fold(0.0f64, |m, r| m.max(r.1.abs()));
    let runs: Vec<_> = dts
        .iter()
        .chain(&[dts[2] / 4.0])
        .map(|&dt| extrapolated_trace(&s, dt, duration, out_dt))
        .collect();
    let errs: Vec<f64> = runs[..3]
        .iter()
        .map(|(x, _)| {
            assert_eq!(x.len(), reference.len());
            x.iter()
                .zip(&reference)
                .fold(0.0f64, |e, (x, r)| e.max((x - r.1).abs()))
                / peak
        })
        .collect();
    let orders = [(errs[0] / errs[1]).log2(), (errs[1] / errs[2]).log2()];
    assert!(
        orders.iter().all(|&o| o >= 3.0),
        "{name}: orders {orders:?} (errors {errs:?})"
    );
    // Newmark at the finest step, for the record of what the scheme buys
    let newmark = sdof_trace(
        &s,
        dts[2],
        duration,
        (out_dt / dts[2]).round() as usize,
        HistoryMethod::Direct,
    );
    let (e_newmark, _) = max_error(&newmark, &reference);
    assert!(
        errs[2] < e_newmark / peak / 30.0,
        "{name}: extrapolated {:e} against Newmark {:e} at the same step",
        errs[2],
        e_newmark / peak
    );
    let fine = &runs[3].1;
    let fpeak = fine.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let ferrs: Vec<f64> = runs[..3]
        .iter()
        .map(|(_, f)| {
            f.iter()
                .zip(fine)
                .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()))
                / fpeak
        })
        .collect();
    let forders = [(ferrs[0] / ferrs[1]).log2(), (ferrs[1] / ferrs[2]).log2()];
    eprintln!(
        "{name}: errors {errs:?} orders {orders:.2?} (Newmark at the finest step {:.2e}); support force orders {forders:.2?}",
        e_newmark / peak
    );
    assert!(
        forders.iter().all(|&o| o >= 3.0),
        "{name}: support force orders {forders:?} (errors {ferrs:?})"
    );
}

#[test]
fn extrapolated_scheme_is_fourth_order_at_alpha_005() {
    let s = Sdof {
        kernel: Some(RkParams {
            a: 0.02,
            alpha: 0.05,
            beta: 0.5,
        }),
        ..Sdof::reference()
    };
    check_extrapolated("sdof_a005_sine", s, [2.5e-3, 1.25e-3, 6.25e-4], 4.0);
}

#[test]
fn extrapolated_scheme_is_fourth_order_at_alpha_01_on_the_paper_mount() {
    let s = paper_mount_sdof();
    check_extrapolated("sdof_paper_sine", s, [5e-4, 2.5e-4, 1.25e-4], 0.5);
}

#[test]
fn extrapolated_scheme_is_fourth_order_at_alpha_03() {
    check_extrapolated(
        "sdof_rk_sine",
        Sdof::reference(),
        [2.5e-3, 1.25e-3, 6.25e-4],
        4.0,
    );
}

#[test]
fn extrapolated_scheme_is_fourth_order_at_alpha_07_with_damping() {
    let s = damped_sdof();
    check_extrapolated("sdof_damped_sine", s, [2.5e-3, 1.25e-3, 6.25e-4], 4.0);
}

#[test]
fn extrapolated_scheme_is_fourth_order_at_alpha_1() {
    let s = exponential_sdof();
    check_extrapolated("sdof_exp_sine", s, [2.5e-3, 1.25e-3, 6.25e-4], 4.0);
}

/// A load that jumps at t = 0 (module docs of `time::extrapolation`, "Where it stops
/// holding"): the solution starts as `F t²/2m`, the memory adds `t^{4+α}` only, so the
/// expansion holds to `h⁴` and the order stays 4 (measured 4.005) — against the exact step
/// response, 20 000 times more accurate than Newmark at the same step.
#[test]
fn extrapolated_step_response_order() {
    let case = step_case();
    let model = Model::build(&case).expect("the model assembles");
    let reference = read_reference("sdof_rk_step");
    let peak = reference.iter().fold(0.0f64, |m, r| m.max(r.1.abs()));
    let run = |dt: f64, scheme: Scheme| {
        let settings = TimeSettings::new(
            TimeStep::new(dt).unwrap(),
            4.0,
            HistoryMethod::Direct,
            (0.01 / dt).round() as usize,
        )
        .unwrap()
        .with_scheme(scheme);
        let (ch, trace, _) =
            simulate_in_memory(&model, case.rotor().cloned().unwrap(), settings).unwrap();
        let x = trace.column(channel_index(&ch, "body/displacement/x").unwrap());
        x.iter()
            .zip(&reference)
            .fold(0.0f64, |e, (x, r)| e.max((x - r.1).abs()))
            / peak
    };
    let dts = [2e-3, 1e-3, 5e-4];
    let errs: Vec<f64> = dts.iter().map(|&h| run(h, Scheme::Extrapolated)).collect();
    let newmark = run(dts[2], Scheme::Newmark);
    let orders = [(errs[0] / errs[1]).log2(), (errs[1] / errs[2]).log2()];
    eprintln!("step response: extrapolated errors {errs:?} orders {orders:?}, Newmark {newmark:e}");
    assert!(
        errs[2] < newmark / 100.0,
        "{errs:?} against Newmark {newmark:e}"
    );
    assert!(orders.iter().all(|&o| o >= 3.0), "orders {orders:?}");
}

/// The damped α = 0.7 body of `sdof_damped_sine`.
fn damped_sdof() -> Sdof {
    Sdof {
        damping: 200.0,
        kernel: Some(RkParams {
            a: 0.1,
            alpha: 0.7,
            beta: 2.0,
        }),
        speed_hz: 4.0,
        ..Sdof::reference()
    }
}

/// The exponential-kernel (α = 1) body of `sdof_exp_sine`.
fn exponential_sdof() -> Sdof {
    Sdof {
        kernel: Some(RkParams {
            a: 2.0,
            alpha: 1.0,
            beta: 4.0,
        }),
        ..Sdof::reference()
    }
}

/// The paper's mount under 350 kg at 50 Hz, `sdof_paper_sine`.
fn paper_mount_sdof() -> Sdof {
    Sdof {
        mass: 350.0,
        stiffness: 5.1804e6,
        damping: 0.0,
        kernel: Some(RkParams {
            a: 0.01,
            alpha: 0.1,
            beta: 0.05,
        }),
        force: 15.0,
        speed_hz: 50.0,
    }
}

/// The reference body under a step load (`sdof_rk_step`): a harmonic load at 90° phase and a
/// speed so low that sin(Φ + 90°) stays 1 within 1e−12 over 4 s.
fn step_case() -> rheodyn::model::Case {
    let s = Sdof {
        speed_hz: 1e-9,
        ..Sdof::reference()
    };
    let text = s
        .toml()
        .replace("amplitude = 1e2", "amplitude = 1e2\nphase_deg = 90.0");
    common::catalogue::case_from("step.toml", &text)
}
