//! The plans' rules beyond each command's table of refusals (`plans.rs`): one validator per
//! rule (the case file and the command line refuse a bad step with the same rule text);
//! `sweep`'s points planned as their commands; the step scheme from the case or the option;
//! the extrapolated scheme's finest level counted against the direct history's limit.

use crate::cli_common;
use crate::plans::{flag, load, PAPER, SDOF};

use std::path::Path;

use cli_common::*;
use rheodyn::model::Case;
use rheodyn::plan::{
    HistoryChoice, PlanError, ResponseOptions, ResponsePlan, SimulateOptions, SimulatePlan,
};
use rheodyn::settings::{HistoryMethod, SettingsError, TimeSettings, TimeStep};

/// One validator of the step: the case's `dt = 0` and `--dt 0` say the same rule, the
/// rule of [`TimeStep::new`].
#[test]
fn a_bad_step_in_the_case_and_on_the_command_line_breaks_the_same_rule() {
    let w = Work::new();
    let rule = TimeStep::new(0.0).expect_err("refused").rule();
    let (text, _, _) = edited_paper("dt = 1e-4", "dt = 0.0");
    w.write("bad.toml", &text);
    let from_case = w.fails(&["simulate", "bad.toml"], EXIT_BAD_INPUT);
    let from_flag = w.fails(&["simulate", PAPER, "--dt", "0"], EXIT_BAD_INPUT);
    assert!(
        from_case.contains(rule) && from_case.contains("`time.dt`"),
        "{from_case}"
    );
    assert!(
        from_flag.contains(&format!("--dt 0: {rule}")),
        "{from_flag}"
    );
    // and in the library
    let e = Case::parse(Path::new("bad.toml"), &text).expect_err("refused");
    assert!(e.to_string().contains(rule), "{e}");
    let case = load(PAPER);
    let e = SimulatePlan::new(
        &case,
        SimulateOptions {
            dt: Some(0.0),
            ..SimulateOptions::default()
        },
    )
    .expect_err("refused");
    assert!(e.to_string().contains(rule), "{e}");
    // the same for `every` and the duration: one bound, case and settings alike
    let h = TimeStep::new(1e-3).expect("step");
    for (every, ok) in [
        (0, false),
        (1, true),
        (1_000_000_000, true),
        (1_000_000_001, false),
    ] {
        assert_eq!(
            TimeSettings::new(h, 0.1, HistoryMethod::Direct, every).is_ok(),
            ok,
            "every {every}"
        );
    }
    assert_eq!(
        TimeSettings::new(h, 0.0, HistoryMethod::Direct, 1),
        Err(SettingsError::Duration(0.0))
    );
    let (text, _, _) = edited_paper("every = 10", "every = 1000000001");
    let e = Case::parse(Path::new("bad.toml"), &text).expect_err("refused");
    assert!(
        e.to_string().contains(SettingsError::Every(0).rule()),
        "{e}"
    );
}

/// `sweep` evaluates its points through the same plans: a point the plan refuses fails with
/// the plan's message (the flags named as the command names them), and an accepted point's
/// figures are those of the plan run in the library.
#[test]
fn a_sweep_point_is_planned_as_its_command() {
    let w = Work::new();
    let study = |args: &str| {
        format!(
            "case = \"cases/sdof.toml\"\ncommand = \"response\"\nargs = [{args}]\n[[vary]]\nkey = \"materials.spring.A\"\nvalues = [0.04, 0.05]\n"
        )
    };
    w.write("bad.toml", &study("\"--order\", \"7\""));
    w.fails(
        &["sweep", "bad.toml", "-o", "bad.csv", "-q"],
        EXIT_RUN_FAILED,
    );
    let (header, rows) = csv_table(&w.read("bad.csv"));
    let error = header
        .iter()
        .position(|h| h == "error")
        .expect("error column");
    let case = load(SDOF);
    let e = ResponsePlan::new(
        &case,
        ResponseOptions {
            order: 7,
            ..ResponseOptions::default()
        },
    )
    .expect_err("refused");
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r[error], e.describe(flag), "{r:?}");
    }
    // an accepted point: its largest level is the plan's (point 1, A = 0.05, is the case)
    w.write("ok.toml", &study("\"--points\", \"11\""));
    w.ok(&["sweep", "ok.toml", "-o", "ok.csv", "-q"]);
    let (header, rows) = csv_table(&w.read("ok.csv"));
    let col = header
        .iter()
        .position(|h| h == "max_level_db")
        .expect("max_level_db");
    let table = ResponsePlan::new(
        &case,
        ResponseOptions {
            points: Some(11),
            ..ResponseOptions::default()
        },
    )
    .expect("accepted")
    .solve();
    let top = case
        .observers()
        .iter()
        .flat_map(|o| ["x", "y", "z"].map(|ax| format!("{}.{ax}.level_db", o.name)))
        .filter_map(|name| table.column(&name).map(<[f64]>::to_vec))
        .flatten()
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(top.is_finite(), "{top}");
    let swept = num(&rows[1][col]);
    assert!(
        (swept - top).abs() <= 1e-9 * top.abs().max(1.0),
        "sweep {swept} against the plan {top}"
    );
}

/// The step scheme: the case's `[time] scheme`, replaced by the option; the CLI runs it and
/// says so in its summary line and its attributes (`scheme`, `extrapolation_exponents`).
#[test]
fn the_scheme_comes_from_the_case_or_the_option() {
    use rheodyn::settings::Scheme;
    let text = std::fs::read_to_string("cases/sdof.toml").unwrap().replace(
        "history = \"fast\"",
        "history = \"fast\"\nscheme = \"extrapolated\"",
    );
    let case = Case::parse(Path::new("sdof_extrapolated.toml"), &text).expect("a valid case");
    assert_eq!(case.time().scheme(), Scheme::Extrapolated);
    let plan = SimulatePlan::new(&case, SimulateOptions::default()).unwrap();
    assert_eq!(plan.settings().scheme(), Scheme::Extrapolated);
    let integ = plan.integrator().unwrap();
    let e = integ.extrapolation().expect("three levels");
    assert_eq!(e.levels(), 3);
    assert!(
        (e.exponents()[1] - 2.3).abs() < 1e-12,
        "{:?}",
        e.exponents()
    );
    let plan = SimulatePlan::new(
        &case,
        SimulateOptions {
            scheme: Some(Scheme::Newmark),
            ..SimulateOptions::default()
        },
    )
    .unwrap();
    assert_eq!(plan.settings().scheme(), Scheme::Newmark);
    assert!(plan.integrator().unwrap().extrapolation().is_none());
    // the binary: the summary line names the levels
    let w = Work::new();
    let out = w.run(&[
        "simulate",
        "cases/sdof.toml",
        "--scheme",
        "extrapolated",
        "--duration",
        "0.5",
        "-o",
        "x.csv",
        "-q",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(
        stdout.contains("extrapolated over 3 levels h/1..h/4: 7 Newmark steps each"),
        "{stdout}"
    );
}

/// The extrapolated scheme's finest level counts for the direct history's limit: 5e5 coarse
/// steps of the sdof case (three levels, the finest at h/4: 2e6 steps) pass, 6e5 (2.4e6 at the
/// finest) are refused like a direct Newmark run of 2.4e6 steps.
#[test]
fn the_direct_limit_counts_the_finest_level_of_the_extrapolated_scheme() {
    use rheodyn::settings::Scheme;
    let case = load("cases/sdof.toml");
    let plan = |duration_s: f64| {
        SimulatePlan::new(
            &case,
            SimulateOptions {
                dt: Some(1e-4),
                duration_s: Some(duration_s),
                history: Some(HistoryChoice::Direct),
                scheme: Some(Scheme::Extrapolated),
                ..SimulateOptions::default()
            },
        )
    };
    assert!(plan(50.0).is_ok());
    match plan(60.0) {
        Err(PlanError::DirectTooLong { steps }) => assert_eq!(steps, 2.4e6),
        other => panic!("{other:?}"),
    }
}
