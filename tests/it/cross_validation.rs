//! Cross-validation of the two engines (SPEC §4): the time-domain integrator, run from rest at
//! constant speed until the transient has died out and fitted by least squares over whole
//! periods, against the frequency-domain complex-stiffness response — on the paper machine
//! (6-DOF and 3-DOF) at its resonance and in its operating band, on randomly generated
//! machines, and a negative control (a kernel parameter perturbed in one engine only).
//!
//! Every channel (body coordinates, absorber masses, observed points, support and foundation
//! forces, strokes) is judged relative to itself, floored at 1e−3 of the largest channel of its
//! kind (SPEC §4). The step is predicted per channel so that the Newmark error is about `tol/2`
//! and verified from a second run at twice the step (see `rheodyn::steady::step`): the
//! measured errors sit just below `tol/2` by design, and tightening the tolerance tightens them
//! (`convergence_under_step_refinement`).
//!
//! Measured errors are printed; `cargo test --release --test it -- cross_validation:: --nocapture`
//! shows them. The heavier suite: `-- --ignored`.

use crate::common;

use std::time::Instant;

use common::catalogue::{
    paper_machine, paper_machine_3dof, random_machine, two_mass_absorber, RandomMachineOptions,
};
use proptest::prelude::*;
use rheodyn::frequency::{complex_modes, ModeSettings};
use rheodyn::model::{Case, Model, BODY_DOFS};
use rheodyn::steady::{
    validate_at, validate_models, SpeedReport, ValidateError, ValidateSettings, ValidateStart,
};

/// The agreement the suite requires of every channel (SPEC §4 per-channel error).
const TOL: f64 = 1e-3;

/// The assembled model of a case (the validation runs on models).
fn model(case: &Case) -> Model {
    Model::build(case).expect("the model assembles")
}

fn settings(tol: f64) -> ValidateSettings {
    ValidateSettings {
        tolerance: tol,
        ..ValidateSettings::default()
    }
}

fn report(label: &str, r: &SpeedReport, started: Instant) {
    let w = r.worst().expect("channels");
    eprintln!(
        "{label} at {:.4} Hz: max error {:.3e} ({} order {}), dt {:.3e} s (estimated step error {:.2e} at {}), fit from {:.2} s, simulated {:.2} s, residual transient {:.1e}, {:.1} s wall",
        r.speed_hz,
        r.max_error,
        w.name(),
        w.order,
        r.dt,
        r.step.estimated_error,
        r.step.estimated_channel,
        r.settle.t_settle,
        r.duration_s,
        r.residual_transient,
        started.elapsed().as_secs_f64()
    );
}

fn check(label: &str, case: &Case, speed: f64, tol: f64) -> SpeedReport {
    let t0 = Instant::now();
    let r = validate_at(&model(case), speed, &settings(tol))
        .unwrap_or_else(|e| panic!("{label} at {speed} Hz: {e}"));
    report(label, &r, t0);
    assert!(
        r.settled,
        "{label} at {speed} Hz: transient not confirmed dead"
    );
    assert!(
        r.max_error <= tol,
        "{label} at {speed} Hz: max error {:e} > {tol:e} ({:?})",
        r.max_error,
        r.worst()
    );
    assert!(
        r.step.estimated_error <= r.step.budget,
        "{label} at {speed} Hz: step error estimate {:e} above its budget",
        r.step.estimated_error
    );
    // every channel within 60 dB of the largest of its kind agrees relative to itself
    for c in r.channels.iter().filter(|c| c.within_60_db()) {
        let rel = (c.time - c.frequency).norm() / c.frequency_amplitude();
        assert!(
            rel <= tol,
            "{label} at {speed} Hz: {} off by {rel:e}",
            c.name()
        );
    }
    r
}

/// The vertical (x-dominant) complex mode of a case.
fn vertical_mode_hz(case: &Case) -> f64 {
    let model = Model::build(case).expect("the model assembles");
    let modes = complex_modes(&model, &ModeSettings::default()).expect("modes");
    modes
        .iter()
        .find(|m| model.names()[m.dominant] == BODY_DOFS[0])
        .expect("a vertical mode")
        .f_hz()
}

// ---------------------------------------------------------------------------------------------
// The paper machine, as shipped.

/// 18.79 Hz is the vertical natural frequency of the *bare* body on its mounts (the paper's
/// Ω₁); with the four absorbers on, the case's own vertical mode is lower (≈ 17.77 Hz, the
/// absorbers add mass below their tuning): both are tested, the latter is the sharpest
/// resonance of the shipped case.
#[test]
fn paper_machine_6dof() {
    let case = paper_machine();
    let bare = vertical_mode_hz(&case.without_absorbers());
    let own = vertical_mode_hz(&case);
    eprintln!("paper 6-DOF: bare vertical mode {bare:.4} Hz, with absorbers {own:.4} Hz");
    assert!((bare - 18.79).abs() < 0.01);
    for f in [own, 18.79, 48.0, 49.5, 50.0, 51.25] {
        check("paper 6-DOF", &case, f, TOL);
    }
}

#[test]
fn paper_machine_3dof_form() {
    let case = paper_machine_3dof();
    let own = vertical_mode_hz(&case);
    for f in [own, 18.79, 48.0, 50.0, 51.25] {
        let r = check("paper 3-DOF", &case, f, TOL);
        // the reduced model compares only its kept body coordinates
        assert!(r.channels.iter().all(|c| !c.name().starts_with("body.y")));
    }
}

/// The two-mass absorber case (each absorber a 6 + 3 kg chain, `cases/two_mass_absorber.toml`):
/// time against frequency domain at its own vertical mode and in the operating band, every
/// channel (both stages' masses and strokes included) to the suite's tolerance.
#[test]
fn two_mass_absorber_case() {
    let case = two_mass_absorber();
    let own = vertical_mode_hz(&case);
    for f in [own, 49.5] {
        let r = check("two-mass absorbers", &case, f, TOL);
        assert!(
            r.channels.iter().any(|c| c.name() == "A1.2.stroke"),
            "second stages compared"
        );
    }
}

/// At the paws' antiresonance (50 Hz, absorbers tuned there) the paw amplitude is tiny and the
/// absorber masses carry the response; the paws' own small amplitude and phase still agree to
/// the tolerance relative to themselves (the metric of SPEC §4), and so does the force on the
/// foundation.
#[test]
fn antiresonance_is_resolved() {
    let case = paper_machine();
    let r = validate_at(&model(&case), 50.0, &settings(TOL)).expect("validate");
    let paw = r
        .channels
        .iter()
        .find(|c| c.name() == "paw1.x")
        .expect("paw1.x");
    let abs = r
        .channels
        .iter()
        .find(|c| c.name() == "A1.1")
        .expect("A1.1");
    eprintln!(
        "50 Hz: paw1.x {:.4e} m (freq {:.4e}), A1.1 {:.4e} m (freq {:.4e})",
        paw.time_amplitude(),
        paw.frequency_amplitude(),
        abs.time_amplitude(),
        abs.frequency_amplitude()
    );
    assert!(paw.frequency_amplitude() < 0.01 * abs.frequency_amplitude());
    let rel = (paw.time - paw.frequency).norm() / paw.frequency_amplitude();
    assert!(rel <= TOL, "paw1.x relative to itself: {rel:e}");
    assert!(paw.level_difference_db().abs() < 0.01);
    let found = r
        .channels
        .iter()
        .find(|c| c.name() == "foundation.x.force")
        .expect("foundation.x.force");
    let rel = (found.time - found.frequency).norm() / found.frequency_amplitude();
    assert!(rel <= TOL, "foundation.x relative to itself: {rel:e}");
}

/// The remaining error is Newmark's O((ωh)²): a ten times tighter tolerance (step ≈ √10
/// smaller) gives a ten times smaller error.
#[test]
fn convergence_under_step_refinement() {
    let case = paper_machine();
    let coarse = check("paper 6-DOF tol 1e-3", &case, 18.79, 1e-3);
    let fine = check("paper 6-DOF tol 1e-4", &case, 18.79, 1e-4);
    let ratio = coarse.max_error / fine.max_error;
    eprintln!(
        "dt {:.3e} -> {:.3e}: error {:.3e} -> {:.3e} (ratio {ratio:.2})",
        coarse.dt, fine.dt, coarse.max_error, fine.max_error
    );
    assert!(ratio > 5.0, "error ratio {ratio}");
}

/// A fit of a start from rest started too early (at t = 0, in the middle of the transient) is
/// caught by the consecutive-window confirmation: the run goes on, window after window, until
/// the fits stop changing, and then agrees.
#[test]
fn premature_start_is_extended_by_the_window_check() {
    let case = paper_machine();
    let s = ValidateSettings {
        settle_s: Some(0.0),
        start: ValidateStart::Rest,
        ..settings(TOL)
    };
    let t0 = Instant::now();
    let r = validate_at(&model(&case), 18.79, &s).expect("validate");
    report("paper 6-DOF, fit from t = 0", &r, t0);
    assert!(r.settled);
    assert!(r.max_error <= TOL, "{:e}", r.max_error);
    // the windows carried the run well past the two windows it would have needed
    assert!(r.duration_s > 5.0, "stopped at {} s", r.duration_s);
}

/// The steady start changes where the runs start, not where they end: at the paper case's
/// vertical mode and at the absorbers' antiresonance the time-domain amplitudes of the
/// default start (every level on its own steady state, fitted from t = 0) and of a start
/// from rest (fitted after the settle rule's tens of seconds) agree per channel within the
/// residual-transient budget of both (`tol/4` each; measured 8e−8), the steady start
/// simulating a tenth of the time or less (2.3 s against 33 s at 17.77 Hz).
#[test]
fn the_steady_start_and_the_start_from_rest_reach_the_same_steady_state() {
    let case = paper_machine();
    let m = model(&case);
    for speed in [17.77, 50.0] {
        let steady = validate_at(&m, speed, &settings(TOL)).expect("steady start");
        let rest = validate_at(
            &m,
            speed,
            &ValidateSettings {
                start: ValidateStart::Rest,
                ..settings(TOL)
            },
        )
        .expect("start from rest");
        assert_eq!(
            (steady.start, rest.start),
            (ValidateStart::Steady, ValidateStart::Rest)
        );
        assert!(steady.settled && rest.settled);
        assert_eq!(steady.dt, rest.dt, "the same step at {speed} Hz");
        let mut worst = 0.0f64;
        for (a, b) in steady.channels.iter().zip(&rest.channels) {
            assert_eq!(a.channel, b.channel);
            worst = worst.max((a.time - b.time).norm() / a.denominator);
        }
        eprintln!(
            "{speed} Hz: steady start {} s simulated, from rest {} s; time amplitudes differ by {worst:.2e}",
            steady.duration_s, rest.duration_s
        );
        assert!(worst <= TOL / 2.0, "{speed} Hz: {worst:e}");
        assert!(steady.settle.t_settle == 0.0 && rest.settle.t_settle > 10.0);
        assert!(10.0 * steady.duration_s <= rest.duration_s);
    }
}

// ---------------------------------------------------------------------------------------------
// Negative control.

fn perturbed(case: &Case, material: &str, f: impl Fn(&mut f64, &mut f64, &mut f64)) -> Case {
    let m = case
        .materials()
        .iter()
        .find(|m| m.name == material)
        .expect("material");
    let [rheodyn::kernel::KernelTerm {
        mut a,
        mut alpha,
        mut beta,
    }] = *m.kernel.terms()
    else {
        panic!("{material} is not one Rzhanitsyn–Koltunov term")
    };
    f(&mut a, &mut alpha, &mut beta);
    // the same springs, another kernel: every absorber's stiffness pinned at the case's own
    // (its `tuned_hz` would re-derive it from the perturbed kernel), the material's parameters
    // replaced in its table; the text is validated like any case
    let mut text = String::new();
    let mut absorbers = case.absorbers().iter();
    let mut in_material = false;
    for line in case.text().lines() {
        if line.starts_with('[') {
            in_material = line.trim() == format!("[materials.{material}]");
        }
        let t = line.trim_start();
        let replaced = if t.starts_with("tuned_hz =") {
            let stiffness: Vec<String> = absorbers
                .next()
                .expect("one tuned_hz line per absorber")
                .stages
                .iter()
                .map(|s| format!("{:?}", s.stiffness))
                .collect();
            format!("stiffness = [{}]", stiffness.join(", "))
        } else if in_material && t.starts_with("A =") {
            format!("A = {a:?}")
        } else if in_material && t.starts_with("alpha =") {
            format!("alpha = {alpha:?}")
        } else if in_material && t.starts_with("beta =") {
            format!("beta = {beta:?}")
        } else {
            line.to_string()
        };
        text.push_str(&replaced);
        text.push('\n');
    }
    let c = Case::parse(case.path(), &text).expect("the perturbed case validates");
    assert!(
        c.absorbers().iter().zip(case.absorbers()).all(|(x, y)| x
            .stages
            .iter()
            .zip(&y.stages)
            .all(|(p, q)| p.stiffness == q.stiffness)),
        "the springs are the case's"
    );
    c
}

/// A kernel parameter changed by a few percent in the time domain only must fail validation;
/// the same runs with both engines on the original case pass.
#[test]
fn negative_control_kernel_perturbed_in_one_engine() {
    let case = paper_machine();
    let s = settings(TOL);
    for (what, time_case) in [
        (
            "mount alpha +3%",
            perturbed(&case, "mount", |_, alpha, _| *alpha *= 1.03),
        ),
        (
            "mount A +3%",
            perturbed(&case, "mount", |a, _, _| *a *= 1.03),
        ),
        (
            "absorber A +3%",
            perturbed(&case, "absorber", |a, _, _| *a *= 1.03),
        ),
    ] {
        let speed = if what.starts_with("absorber") {
            50.0
        } else {
            18.79
        };
        let t0 = Instant::now();
        let r = validate_models(&model(&time_case), &model(&case), speed, &s, &mut |_, _| {})
            .expect("validate");
        report(&format!("negative control ({what})"), &r, t0);
        assert!(
            r.max_error > TOL,
            "{what}: validation did not notice (max error {:e})",
            r.max_error
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Random machines.

fn random_check(
    seed: u64,
    opt: &RandomMachineOptions,
    tol: f64,
    max_duration: f64,
) -> Result<(), TestCaseError> {
    let (case, speed) = random_machine(seed, opt);
    let t0 = Instant::now();
    let s = ValidateSettings {
        max_duration,
        ..settings(tol)
    };
    let r = validate_at(&model(&case), speed, &s)
        .map_err(|e| TestCaseError::fail(format!("seed {seed}: {e}")))?;
    report(
        &format!(
            "random seed {seed} ({} coordinates, orders {:?})",
            Model::build(&case).expect("the model assembles").dim(),
            r.orders
        ),
        &r,
        t0,
    );
    prop_assert!(r.settled, "seed {}: transient not confirmed dead", seed);
    prop_assert!(
        r.max_error <= tol,
        "seed {}: max error {:e} > {:e}\n{}",
        seed,
        r.max_error,
        tol,
        case.text()
    );
    Ok(())
}

proptest! {
    // the same 16 machines every run (fixed seed), failures persisted beside this file
    #![proptest_config(ProptestConfig {
        max_shrink_iters: 8,
        ..common::reproducible::config(16)
    })]

    /// Random inertia (full matrix) and centre of mass, 3–4 supports, torsion springs, one-
    /// and two-stage absorbers on oblique axes, two hereditary materials and elastic elements,
    /// harmonic and unbalance loads of orders 1 and 2, light viscous damping (ζ = 0.02), random
    /// speeds 5–40 Hz.
    #[test]
    fn random_machines_agree(seed in any::<u64>()) {
        random_check(seed, &RandomMachineOptions::default(), TOL, 300.0)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        max_shrink_iters: 0,
        ..common::reproducible::config(64)
    })]

    /// The heavier version: purely hereditary damping (no viscous damping, no elastic
    /// elements: transients decaying at 0.02–1 1/s, settle times up to minutes), four times as
    /// many machines.
    #[test]
    #[ignore]
    fn random_machines_agree_heavy(seed in any::<u64>()) {
        let opt = RandomMachineOptions { damping_ratio: 0.0, ..RandomMachineOptions::default() };
        random_check(seed, &opt, TOL, 900.0)?;
    }

    /// The heavier version, second part: light viscous damping at a ten times tighter
    /// tolerance.
    #[test]
    #[ignore]
    fn random_machines_agree_tight(seed in any::<u64>()) {
        random_check(seed, &RandomMachineOptions::default(), 1e-4, 300.0)?;
    }
}

/// An undamped mode that the loads excite has no steady state: validation says so at once
/// instead of simulating for ever.
#[test]
fn undamped_mode_is_reported() {
    let case = common::catalogue::TwoMass::classic().case();
    match validate_at(&model(&case), 10.0, &settings(TOL)) {
        Err(ValidateError::Undamped { f_hz, .. }) => eprintln!("undamped mode at {f_hz} Hz"),
        other => panic!("expected ValidateError::Undamped, got {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// The command line.

fn rheodyn_validate(args: &[&str]) -> (i32, String, String) {
    let case = format!("{}/cases/paper_machine.toml", env!("CARGO_MANIFEST_DIR"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rheodyn"))
        .arg("validate")
        .arg(&case)
        .args(args)
        .output()
        .expect("run rheodyn");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn last_max_error(stdout: &str) -> f64 {
    let last = stdout.lines().last().expect("output");
    last.strip_prefix("max error ")
        .unwrap_or_else(|| panic!("last line is not `max error <value>`: {last}"))
        .parse()
        .expect("a number")
}

#[test]
fn cli_agreement_exits_0() {
    let (status, out, err) = rheodyn_validate(&["--at", "18.79"]);
    assert_eq!(status, 0, "stdout:\n{out}\nstderr:\n{err}");
    let e = last_max_error(&out);
    assert!(e <= 1e-3, "{e}");
    assert!(out.contains("estimated step error"), "{out}");
    assert!(
        out.contains("paw1.x.force") && out.contains("A1.1.stroke"),
        "{out}"
    );
    assert!(out.contains("paw1.x"), "{out}");
    // not a terminal: no progress bar on stdout or stderr
    assert!(!err.contains('%'), "{err}");
}

#[test]
fn cli_disagreement_exits_1() {
    // 26 steps per period at 18.79 Hz: Newmark's error is ~1e-1, far above 1e-4
    let (status, out, err) = rheodyn_validate(&[
        "--at",
        "18.79",
        "--dt",
        "2e-3",
        "--tolerance",
        "1e-4",
        "--scheme",
        "newmark",
    ]);
    assert_eq!(status, 1, "stdout:\n{out}\nstderr:\n{err}");
    assert!(last_max_error(&out) > 1e-4);
    assert!(out.contains("DISAGREEMENT"), "{out}");
}

#[test]
fn cli_bad_input_exits_2() {
    for args in [
        &["--at", "50,abc"][..],
        &["--at", "-3"],
        &["--at", "50", "--tolerance", "2"],
        &["--at", "50", "--dt", "0"],
    ] {
        let (status, out, err) = rheodyn_validate(args);
        assert_eq!(status, 2, "{args:?}: stdout:\n{out}\nstderr:\n{err}");
        assert!(err.contains("error:"), "{args:?}: {err}");
    }
}
