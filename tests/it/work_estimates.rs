//! Issue 22, item 11: no work is silent for long. The long commands estimate their work
//! before they start (`rheodyn::plan::cost`): `check` at 3000 absorbers (minutes of hereditary
//! modes since the arrow elimination of issue 23; 200 absorbers took 61 s before it, now about a
//! second) says so on stderr before it starts, at 30 000 absorbers (days) it is refused with
//! exit 2, the estimate and how to reduce it; `validate --tolerance 1e-12` (days of time
//! steps) is refused, or warned about at one speed; the hereditary modes report their progress
//! to an observer (the progress bar of `check`). Cases with many absorbers are generated here.

use std::io::{BufRead, BufReader};
use std::time::{Duration, Instant};

use crate::cli_common::*;
use crate::common::catalogue::paper_machine;
use rheodyn::frequency::{complex_modes, complex_modes_observed, ModeSettings};
use rheodyn::model::Model;
use rheodyn::plan::{PlanError, ValidateOptions, ValidatePlan};
use rheodyn::settings::Scheme;

#[test]
fn check_refuses_thirty_thousand_absorbers_at_once() {
    let w = Work::new();
    w.write("huge.toml", &heavy_case(30_000));
    let t0 = Instant::now();
    let (stdout, stderr) = w.expect(&["check", "huge.toml"], EXIT_BAD_INPUT);
    assert!(t0.elapsed() < Duration::from_secs(30), "{:?}", t0.elapsed());
    assert!(
        stdout.is_empty(),
        "refused before anything is printed: {stdout}"
    );
    for s in [
        "huge.toml",
        "the hereditary modes of 30010 coordinates: about",
        "days",
        "coordinates³",
        "refused before any work",
        "fewer absorbers",
    ] {
        assert!(stderr.contains(s), "{s:?} in: {stderr}");
    }
}

#[test]
fn check_at_three_thousand_absorbers_says_how_long_before_it_starts() {
    // minutes of modes: the first line on stderr is the estimate
    let w = Work::new();
    w.write("many.toml", &heavy_case(3000));
    let mut child = w.spawn(&["check", "many.toml"]);
    let mut first = String::new();
    BufReader::new(child.stderr.take().expect("stderr"))
        .read_line(&mut first)
        .expect("read stderr");
    let _ = child.kill();
    let _ = child.wait();
    assert!(
        first.starts_with("warning: the hereditary modes of 3010 coordinates: about "),
        "{first}"
    );
    assert!(first.contains("coordinates³"), "{first}");
    // a small case says nothing of the kind
    let (_, stderr) = w.expect(&["check", "cases/paper_machine.toml"], 0);
    assert!(!stderr.contains("about"), "{stderr}");
}

#[test]
fn the_modes_report_their_progress_to_an_observer() {
    let case = paper_machine();
    let model = Model::build(&case).expect("model");
    let mut calls = Vec::new();
    let modes = complex_modes_observed(&model, &ModeSettings::default(), &mut |d, t| {
        calls.push((d, t))
    })
    .expect("modes");
    let n = model.dim();
    assert_eq!(modes.len(), n);
    // one call before each mode and one at the end, in order, each of the same total
    let expected: Vec<(usize, usize)> = (0..=n).map(|d| (d, n)).collect();
    assert_eq!(calls, expected);
    // the observed search is the search (on a model of its own: a model keeps its modes)
    let fresh = Model::build(&case).expect("model");
    let plain = complex_modes(&fresh, &ModeSettings::default()).expect("modes");
    for (a, b) in modes.iter().zip(&plain) {
        assert_eq!(a.omega, b.omega);
    }
}

/// With Newmark, the order-2 reference, whose work at 1e−12 is hours (the default extrapolated
/// scheme's, order 4, is far less: `extrapolated_validation_at_1e_12_is_estimated_from_its_own_order`).
#[test]
fn validate_at_a_tolerance_of_1e_12_says_how_long_or_is_refused_before_any_step() {
    // before: > 100 s of silence; now the estimate (hours) is the first line on stderr
    let w = Work::new();
    let out = w.run(&[
        "validate",
        "cases/paper_machine.toml",
        "--tolerance",
        "1e-12",
        "--scheme",
        "newmark",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let first = stderr.lines().next().unwrap_or_default();
    assert!(
        first.starts_with("warning: the validation at 3 speeds (10 coordinates): about "),
        "{stderr}"
    );
    assert!(
        first.contains(" h (") && first.contains("time steps"),
        "{stderr}"
    );
    assert!(
        first.contains("to reduce it: a larger tolerance"),
        "{stderr}"
    );
    // eight speeds: days, refused with exit 2 before any step, naming the flags that help
    let t0 = Instant::now();
    let stderr = w.fails(
        &[
            "validate",
            "cases/paper_machine.toml",
            "--tolerance",
            "1e-12",
            "--at",
            "46,47,48,49,50,51,52,53",
            "--scheme",
            "newmark",
        ],
        EXIT_BAD_INPUT,
    );
    assert!(t0.elapsed() < Duration::from_secs(60), "{:?}", t0.elapsed());
    for s in [
        "the validation at 8 speeds (10 coordinates): about",
        "time steps",
        "refused before any work",
        "--tolerance",
        "--dt",
        "--max-duration",
        "--at",
    ] {
        assert!(stderr.contains(s), "{s:?} in: {stderr}");
    }
}

/// The extrapolated scheme's work estimate follows its own step rule (order 4) and counts every
/// level's Newmark steps: at 1e−12 its step at 50 Hz is far larger than Newmark's 1e−9 s cap.
#[test]
fn extrapolated_validation_at_1e_12_is_estimated_from_its_own_order() {
    let case = paper_machine();
    let plan = |scheme| {
        ValidatePlan::new(
            &case,
            ValidateOptions {
                at_hz: Some(vec![50.0]),
                tolerance: 1e-12,
                scheme,
                ..ValidateOptions::default()
            },
        )
        .expect("one speed is planned")
    };
    let (ext, newmark) = (plan(Scheme::Extrapolated), plan(Scheme::Newmark));
    assert!(
        ext.work().seconds < newmark.work().seconds / 10.0,
        "{} against {}",
        ext.work(),
        newmark.work()
    );
    assert!(
        !ext.work().count.contains("dt down to 1.000e-9 s"),
        "{}",
        ext.work()
    );
}

/// With Newmark (see above).
#[test]
fn a_long_validation_is_warned_about_and_a_short_one_is_not() {
    let case = paper_machine();
    // one speed at 1e-12: hours (a warning, the plan is made)
    let plan = ValidatePlan::new(
        &case,
        ValidateOptions {
            at_hz: Some(vec![50.0]),
            tolerance: 1e-12,
            scheme: Scheme::Newmark,
            ..ValidateOptions::default()
        },
    )
    .expect("one speed is warned about, not refused");
    let work = plan.work();
    assert!(work.is_long() && !work.is_refused(), "{work}");
    assert!(
        plan.warnings()
            .iter()
            .any(|w| w.contains("about") && w.contains(" h (")),
        "{:?}",
        plan.warnings()
    );
    // the step the estimate rests on is the step the validation takes at that tolerance: the
    // rule's 2e7 steps per period at 50 Hz (predict_step's cap)
    assert!(
        work.count.contains("dt down to 1.000e-9 s at 50 Hz"),
        "{work}"
    );
    // the default tolerance: seconds, no warning
    let plan = ValidatePlan::new(
        &case,
        ValidateOptions {
            at_hz: Some(vec![50.0]),
            ..ValidateOptions::default()
        },
    )
    .expect("plan");
    assert!(!plan.work().is_long(), "{}", plan.work());
    assert!(plan.warnings().is_empty(), "{:?}", plan.warnings());
    // eight speeds at 1e-12: refused, naming the options that reduce the work
    let e = ValidatePlan::new(
        &case,
        ValidateOptions {
            at_hz: Some((46..=53).map(f64::from).collect()),
            tolerance: 1e-12,
            scheme: Scheme::Newmark,
            ..ValidateOptions::default()
        },
    )
    .expect_err("days of work are refused");
    assert!(matches!(e, PlanError::TooMuchWork { .. }), "{e}");
    assert!(e.to_string().contains("tolerance"), "{e}");
}

#[test]
fn a_sweep_of_a_hundred_million_points_says_how_long_its_checks_take_before_them() {
    // before: `sweep` of a 10⁸-point grid spent more than 30 s checking its points with no
    // output at all; now, within the first second of checking, stderr says how long the
    // checks take (measured on the first points) and how to reduce them
    let w = Work::new();
    w.write(
        "big.toml",
        "case = \"cases/paper_machine.toml\"\ncommand = \"check\"\n[[vary]]\nkey = \"absorber[*].mass\"\nrange = { from = 6.0, to = 12.0, points = 10000 }\n[[vary]]\nkey = \"absorber[*].tuned_hz\"\nrange = { from = 49.0, to = 51.0, points = 10000 }\n",
    );
    let mut child = w.spawn(&["sweep", "big.toml", "-o", "o/big.csv"]);
    let mut first = String::new();
    BufReader::new(child.stderr.take().expect("stderr"))
        .read_line(&mut first)
        .expect("read stderr");
    let _ = child.kill();
    let _ = child.wait();
    // a warning (hours) or, on a slow machine, the refusal (more than 12 h)
    assert!(
        first.starts_with("warning: big.toml: checking every one of the 100000000 grid points before any work: about ")
            || first.starts_with("error: big.toml: checking every one of the 100000000 grid points"),
        "{first}"
    );
    for s in ["ms a point, measured on the first", "fewer points"] {
        assert!(first.contains(s), "{s:?} in {first}");
    }
    assert!(!w.path("o/big.csv").exists(), "nothing written");
    // a small study says nothing of the kind
    w.write(
        "small.toml",
        "case = \"cases/paper_machine.toml\"\ncommand = \"check\"\n[[vary]]\nkey = \"absorber[*].mass\"\nrange = { from = 6.0, to = 12.0, points = 3 }\n",
    );
    let (_, stderr) = w.expect(&["sweep", "small.toml", "-o", "o/small.csv", "--quiet"], 0);
    assert!(!stderr.contains("grid points"), "{stderr}");
}

#[test]
fn modes_refuses_thirty_thousand_absorbers_like_check() {
    let w = Work::new();
    w.write("huge.toml", &heavy_case(30_000));
    let (stdout, stderr) = w.expect(&["modes", "huge.toml", "-o", "m.csv"], EXIT_BAD_INPUT);
    assert!(stdout.is_empty(), "{stdout}");
    assert!(
        stderr.contains("the hereditary modes of 30010 coordinates: about")
            && stderr.contains("refused before any work"),
        "{stderr}"
    );
    assert!(!w.path("m.csv").exists() && !w.path("m.shapes.csv").exists());
}
