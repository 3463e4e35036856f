//! Every command's guards are its library plan's (`rheodyn::plan`): for each command, a
//! table of bad options that the binary refuses with exit 2 and the library refuses naming
//! the same option, with the same text (the library's message with the flags for its option
//! names); options the library accepts, the binary accepts and runs. One validator per rule,
//! `sweep`'s points, the step scheme and the direct history's limit: `plans_rules.rs`.

use crate::cli_common;

use std::path::Path;

use cli_common::*;
use rheodyn::model::Case;
use rheodyn::plan::{
    HistoryChoice, PlanError, PlanOption, ResponseOptions, ResponsePlan, SimulateOptions,
    SimulatePlan, TuneOptions, TunePlan, ValidateOptions, ValidatePlan,
};
use rheodyn::settings::SettingsError;

pub(crate) const PAPER: &str = "cases/paper_machine.toml";
pub(crate) const SDOF: &str = "cases/sdof.toml";

/// The command line's flag of each option (written out here, independently of the binary).
pub(crate) fn flag(o: PlanOption) -> String {
    use PlanOption as O;
    match o {
        O::Dt => "--dt",
        O::Duration => "--duration",
        O::History => "--history",
        O::Tolerance => "--tolerance",
        O::Every => "--every",
        O::Speed => "--speed",
        O::At => "--at",
        O::MaxDuration => "--max-duration",
        O::From => "--from",
        O::To => "--to",
        O::Points => "--points",
        O::Order => "--order",
        O::Band => "--band",
        O::Search => "--search",
        O::Quantity => "--quantity",
        O::Channel => "--channel",
        O::Mistune => "--mistune",
        O::CheckpointEvery => "--checkpoint-every",
        O::Input => "--input",
        O::Base => "--base",
    }
    .into()
}

pub(crate) fn load(path: &str) -> Case {
    Case::load(Path::new(path)).expect("a valid case")
}

/// The binary refuses `args` with exit 2 and prints exactly the library's refusal `e` with
/// the flags; `e` names `option` (`None`: a refusal of the case).
fn same_refusal(w: &Work, args: &[&str], e: PlanError, option: Option<PlanOption>) {
    assert_eq!(e.option(), option, "{args:?}: {e}");
    let stderr = w.fails(args, EXIT_BAD_INPUT);
    let says = format!("error: {}", e.describe(flag));
    assert!(
        stderr.lines().any(|l| l == says),
        "{args:?}: the binary should say\n{says}\nbut said\n{stderr}"
    );
    // and the library's own words name the option by its field
    if let Some(o) = option {
        let own = e.to_string();
        assert!(own.contains(o.name()), "{own}");
    }
}

fn simulate(o: SimulateOptions) -> PlanError {
    let case = load(PAPER);
    SimulatePlan::new(&case, o).expect_err("refused")
}

#[test]
fn simulate_refusals_are_the_plans() {
    let w = Work::new();
    let o = SimulateOptions::default;
    let dt = |d: f64| SimulateOptions { dt: Some(d), ..o() };
    let dur = |d: f64| SimulateOptions {
        duration_s: Some(d),
        ..o()
    };
    let table: Vec<(Vec<&str>, SimulateOptions, PlanOption)> = vec![
        (vec!["--dt", "0"], dt(0.0), PlanOption::Dt),
        (vec!["--dt=-1"], dt(-1.0), PlanOption::Dt),
        (vec!["--dt", "NaN"], dt(f64::NAN), PlanOption::Dt),
        (vec!["--dt", "inf"], dt(f64::INFINITY), PlanOption::Dt),
        (vec!["--duration", "0"], dur(0.0), PlanOption::Duration),
        (vec!["--duration=-3"], dur(-3.0), PlanOption::Duration),
        // not a whole number of steps of 1e-4 s; shorter than one step
        (
            vec!["--duration", "0.00015"],
            dur(0.00015),
            PlanOption::Duration,
        ),
        (vec!["--duration", "5e-5"], dur(5e-5), PlanOption::Duration),
        (
            vec!["--dt", "1e-12", "--duration", "1e6"],
            SimulateOptions {
                dt: Some(1e-12),
                duration_s: Some(1e6),
                ..o()
            },
            PlanOption::Duration,
        ),
        (
            vec!["--every", "0"],
            SimulateOptions {
                every: Some(0),
                ..o()
            },
            PlanOption::Every,
        ),
        (
            vec!["--every", "1000000001"],
            SimulateOptions {
                every: Some(1_000_000_001),
                ..o()
            },
            PlanOption::Every,
        ),
        (
            vec!["--tolerance", "1e-15"],
            SimulateOptions {
                tolerance: Some(1e-15),
                ..o()
            },
            PlanOption::Tolerance,
        ),
        (
            vec!["--tolerance", "0.1"],
            SimulateOptions {
                tolerance: Some(0.1),
                ..o()
            },
            PlanOption::Tolerance,
        ),
        // 2.01e6 steps of the direct history
        (
            vec!["--history", "direct", "--duration", "201"],
            SimulateOptions {
                history: Some(HistoryChoice::Direct),
                duration_s: Some(201.0),
                ..o()
            },
            PlanOption::History,
        ),
        (
            vec!["--speed", "0"],
            SimulateOptions {
                speed_hz: Some(0.0),
                ..o()
            },
            PlanOption::Speed,
        ),
        (
            vec!["--speed", "-50"],
            SimulateOptions {
                speed_hz: Some(-50.0),
                ..o()
            },
            PlanOption::Speed,
        ),
        // at or above the Nyquist limit of the forcing (53 Hz at 0.05 s)
        (
            vec!["--dt", "0.05", "--duration", "20"],
            SimulateOptions {
                dt: Some(0.05),
                duration_s: Some(20.0),
                ..o()
            },
            PlanOption::Dt,
        ),
    ];
    for (flags, options, option) in table {
        let mut args = vec!["simulate", PAPER, "-o", "never.h5"];
        args.extend(&flags);
        let e = simulate(options);
        same_refusal(&w, &args, e, Some(option));
    }
    assert!(!w.path("never.h5").exists());
    let e = simulate(dt(f64::NAN));
    assert!(
        matches!(&e, PlanError::Invalid { rule, .. } if rule == SettingsError::TimeStep(0.0).rule()),
        "{e:?}"
    );
    assert!(matches!(
        simulate(dur(0.00015)),
        PlanError::NotWholeSteps { .. }
    ));
    assert!(matches!(
        simulate(dur(5e-5)),
        PlanError::ShorterThanStep { .. }
    ));
    assert!(matches!(
        simulate(SimulateOptions {
            dt: Some(0.05),
            duration_s: Some(20.0),
            ..o()
        }),
        PlanError::Aliased { .. }
    ));

    // a case without [rotor] needs a speed
    let text = std::fs::read_to_string(SDOF)
        .expect("case")
        .replace("[rotor]\nspeed_hz = 3.0\n", "");
    w.write("norotor.toml", &text);
    let case = Case::parse(Path::new("norotor.toml"), &text).expect("valid without [rotor]");
    let e = SimulatePlan::new(&case, o()).expect_err("no programme");
    assert!(matches!(e, PlanError::NoRotor { .. }), "{e:?}");
    same_refusal(&w, &["simulate", "norotor.toml"], e, None);
    let plan = SimulatePlan::new(
        &case,
        SimulateOptions {
            speed_hz: Some(3.0),
            ..o()
        },
    )
    .expect("a constant speed is a programme");
    assert_eq!(plan.rotor().max_speed_hz(), 3.0);
}

#[test]
fn simulate_options_the_plan_accepts_the_binary_runs() {
    let w = Work::new();
    let case = load(SDOF);
    let o = SimulateOptions::default;
    // sdof: dt 5e-4 s
    let table: Vec<(Vec<&str>, SimulateOptions, usize)> = vec![
        (
            vec!["--duration", "0.0015"],
            SimulateOptions {
                duration_s: Some(0.0015),
                ..o()
            },
            3,
        ),
        // exactly one step
        (
            vec!["--dt", "1e-3", "--duration", "1e-3"],
            SimulateOptions {
                dt: Some(1e-3),
                duration_s: Some(1e-3),
                ..o()
            },
            1,
        ),
        (
            vec!["--duration", "0.005", "--every", "1000000000"],
            SimulateOptions {
                duration_s: Some(0.005),
                every: Some(1_000_000_000),
                ..o()
            },
            10,
        ),
        (
            vec!["--duration", "0.005", "--tolerance", "0.09"],
            SimulateOptions {
                duration_s: Some(0.005),
                tolerance: Some(0.09),
                ..o()
            },
            10,
        ),
        (
            vec!["--duration", "0.005", "--history", "direct"],
            SimulateOptions {
                duration_s: Some(0.005),
                history: Some(HistoryChoice::Direct),
                ..o()
            },
            10,
        ),
        (
            vec!["--duration", "0.005", "--speed", "2"],
            SimulateOptions {
                duration_s: Some(0.005),
                speed_hz: Some(2.0),
                ..o()
            },
            10,
        ),
    ];
    for (i, (flags, options, steps)) in table.into_iter().enumerate() {
        let plan = SimulatePlan::new(&case, options).expect("accepted");
        assert_eq!(plan.settings().steps(), steps, "{flags:?}");
        let out = format!("ok{i}.csv");
        let mut args = vec!["simulate", SDOF, "-q", "-o", &out];
        args.extend(&flags);
        let stdout = w.ok(&args);
        assert!(
            stdout.contains(&format!("simulate: {steps} steps")),
            "{flags:?}:\n{stdout}"
        );
        assert!(w.path(&out).exists(), "{out}");
    }
}

#[test]
fn validate_refusals_are_the_plans() {
    let w = Work::new();
    let case = load(PAPER);
    let o = ValidateOptions::default;
    let table: Vec<(Vec<&str>, ValidateOptions, PlanOption)> = vec![
        (
            vec!["--tolerance", "0"],
            ValidateOptions {
                tolerance: 0.0,
                ..o()
            },
            PlanOption::Tolerance,
        ),
        (
            vec!["--tolerance", "1"],
            ValidateOptions {
                tolerance: 1.0,
                ..o()
            },
            PlanOption::Tolerance,
        ),
        (
            vec!["--at", "45,0"],
            ValidateOptions {
                at_hz: Some(vec![45.0, 0.0]),
                ..o()
            },
            PlanOption::At,
        ),
        (
            vec!["--at=-5"],
            ValidateOptions {
                at_hz: Some(vec![-5.0]),
                ..o()
            },
            PlanOption::At,
        ),
        (
            vec!["--dt", "0"],
            ValidateOptions {
                dt: Some(0.0),
                ..o()
            },
            PlanOption::Dt,
        ),
        (
            vec!["--max-duration", "0"],
            ValidateOptions {
                max_duration_s: 0.0,
                ..o()
            },
            PlanOption::MaxDuration,
        ),
        // Nyquist at 50 Hz with dt 0.01 s
        (
            vec!["--at", "50", "--dt", "0.01"],
            ValidateOptions {
                at_hz: Some(vec![50.0]),
                dt: Some(0.01),
                ..o()
            },
            PlanOption::Dt,
        ),
    ];
    for (flags, options, option) in table {
        let mut args = vec!["validate", PAPER, "-q"];
        args.extend(&flags);
        let e = ValidatePlan::new(&case, options).expect_err("refused");
        same_refusal(&w, &args, e, Some(option));
    }
    // the default speeds of a run-up: lowest, middle, highest
    let plan = ValidatePlan::new(&case, o()).expect("default speeds");
    assert_eq!(plan.speeds(), [46.0, 49.5, 53.0]);
}

#[test]
fn validate_options_the_plan_accepts_the_binary_runs() {
    let w = Work::new();
    let case = load(SDOF);
    let options = ValidateOptions {
        at_hz: Some(vec![3.0]),
        tolerance: 0.5,
        ..ValidateOptions::default()
    };
    let plan = ValidatePlan::new(&case, options).expect("accepted");
    assert_eq!(plan.speeds(), [3.0]);
    let stdout = w.ok(&["validate", SDOF, "--at", "3", "--tolerance", "0.5", "-q"]);
    assert!(stdout.contains("agreement"), "{stdout}");
}

#[test]
fn response_refusals_are_the_plans_and_accepted_grids_run() {
    let w = Work::new();
    let case = load(PAPER);
    let o = ResponseOptions::default;
    let table: Vec<(Vec<&str>, ResponseOptions, PlanOption)> = vec![
        (
            vec!["--points", "0"],
            ResponseOptions {
                points: Some(0),
                ..o()
            },
            PlanOption::Points,
        ),
        (
            vec!["--points", "10000001"],
            ResponseOptions {
                points: Some(10_000_001),
                ..o()
            },
            PlanOption::Points,
        ),
        (
            vec!["--from", "60", "--to", "5"],
            ResponseOptions {
                from_hz: Some(60.0),
                to_hz: Some(5.0),
                ..o()
            },
            PlanOption::From,
        ),
        (
            vec!["--from=-5"],
            ResponseOptions {
                from_hz: Some(-5.0),
                ..o()
            },
            PlanOption::From,
        ),
        (
            vec!["--to", "NaN"],
            ResponseOptions {
                to_hz: Some(f64::NAN),
                ..o()
            },
            PlanOption::To,
        ),
        (
            vec!["--order", "7"],
            ResponseOptions { order: 7, ..o() },
            PlanOption::Order,
        ),
    ];
    for (flags, options, option) in table {
        let mut args = vec!["response", PAPER, "-o", "never.csv"];
        args.extend(&flags);
        let e = ResponsePlan::new(&case, options).expect_err("refused");
        same_refusal(&w, &args, e, Some(option));
    }
    // an FRF: the input and the grid (no load needed)
    let model = rheodyn::model::Model::build(&case).expect("model");
    for (input, options, option) in [
        ("paw7:x", o(), PlanOption::Input),
        ("paw1:w", o(), PlanOption::Input),
        (
            "paw1:x",
            ResponseOptions {
                points: Some(0),
                ..o()
            },
            PlanOption::Points,
        ),
    ] {
        let mut args = vec!["response", PAPER, "-o", "never.csv", "--input", input];
        if options.points == Some(0) {
            args.extend(["--points", "0"]);
        }
        let e = rheodyn::plan::FrfPlan::with_model(&case, &model, &options, input)
            .expect_err("refused");
        same_refusal(&w, &args, e, Some(option));
    }
    assert!(!w.path("never.csv").exists());
    for (i, (flags, options, n)) in [
        (
            vec!["--points", "1"],
            ResponseOptions {
                points: Some(1),
                ..o()
            },
            1,
        ),
        (
            vec!["--from", "50", "--to", "50", "--points", "3"],
            ResponseOptions {
                from_hz: Some(50.0),
                to_hz: Some(50.0),
                points: Some(3),
                ..o()
            },
            3,
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let plan = ResponsePlan::new(&case, options).expect("accepted");
        assert_eq!(plan.frequencies().len(), n);
        let out = format!("r{i}.csv");
        let mut args = vec!["response", PAPER, "-o", &out];
        args.extend(&flags);
        let stdout = w.ok(&args);
        assert!(
            stdout.contains(&format!("response: {n} frequencies")),
            "{stdout}"
        );
        let (_, rows) = csv_table(&w.read(&out));
        assert_eq!(rows.len(), n);
    }
}

#[test]
fn tune_refusals_are_the_plans() {
    let w = Work::new();
    let case = load(PAPER);
    let band = (48.0, 51.25);
    let o = || TuneOptions {
        band_hz: band,
        ..TuneOptions::default()
    };
    let table: Vec<(Vec<&str>, TuneOptions, PlanOption)> = vec![
        (
            vec!["--band", "52:48"],
            TuneOptions {
                band_hz: (52.0, 48.0),
                ..o()
            },
            PlanOption::Band,
        ),
        (
            vec!["--band", "0:5"],
            TuneOptions {
                band_hz: (0.0, 5.0),
                ..o()
            },
            PlanOption::Band,
        ),
        (
            vec!["--band", "48:51.25", "--search", "53:49"],
            TuneOptions {
                search_hz: Some((53.0, 49.0)),
                ..o()
            },
            PlanOption::Search,
        ),
        (
            vec!["--band", "48:51.25", "--order", "7"],
            TuneOptions { order: 7, ..o() },
            PlanOption::Order,
        ),
        (
            vec!["--band", "48:51.25", "--quantity", "jerk"],
            TuneOptions {
                quantity: "jerk".into(),
                ..o()
            },
            PlanOption::Quantity,
        ),
        (
            vec!["--band", "48:51.25", "--channel", "paw1.w"],
            TuneOptions {
                channels: Some("paw1.w".into()),
                ..o()
            },
            PlanOption::Channel,
        ),
        (
            vec!["--band", "48:51.25", "--channel", "paw9"],
            TuneOptions {
                channels: Some("paw9".into()),
                ..o()
            },
            PlanOption::Channel,
        ),
        (
            vec!["--band", "48:51.25", "--mistune", "0"],
            TuneOptions {
                mistune: Some(0.0),
                ..o()
            },
            PlanOption::Mistune,
        ),
        (
            vec!["--band", "48:51.25", "--mistune", "0.5"],
            TuneOptions {
                mistune: Some(0.5),
                ..o()
            },
            PlanOption::Mistune,
        ),
    ];
    for (flags, options, option) in table {
        let mut args = vec!["tune", PAPER, "-o", "never.csv"];
        args.extend(&flags);
        let e = TunePlan::new(&case, options).expect_err("refused");
        same_refusal(&w, &args, e, Some(option));
    }
    assert!(!w.path("never.csv").exists());
    // the case has nothing to tune
    let sdof = load(SDOF);
    let e = TunePlan::new(
        &sdof,
        TuneOptions {
            band_hz: (2.0, 4.0),
            ..TuneOptions::default()
        },
    )
    .expect_err("no absorber");
    assert!(matches!(e, PlanError::NoAbsorber { .. }), "{e:?}");
    same_refusal(&w, &["tune", SDOF, "--band", "2:4"], e, None);
    // accepted channels are the named ones, the default the vertical of every point
    let plan = TunePlan::new(
        &case,
        TuneOptions {
            channels: Some("paw1.x,*.y".into()),
            ..o()
        },
    )
    .expect("accepted");
    let points = case.observers().len();
    assert_eq!(plan.channels().len(), 1 + points);
    assert_eq!(plan.channels()[0], (0, 0));
}
