//! The speed programme of `[rotor]` (SPEC §1, §5): `speed_hz`, a run-up from rest or down, a
//! piecewise-linear `profile`; every error with file, line:column, the key (`rotor.profile[3]`,
//! points counted from 1) and what would be valid; `--set` overrides of the programme; a
//! profile through a run-up's two points runs the identical trace; the default duration.
//!
//! Every invalid case is `cases/paper_machine.toml` with its run-up replaced; a `‸` marks where
//! the error must be located.

use crate::common;

use std::path::Path;

use common::case_edits::*;
use common::catalogue::PAPER_MACHINE;
use rheodyn::model::{Model, Rotor};
use rheodyn::settings::{HistoryMethod, TimeSettings, TimeStep};
use rheodyn::study::{parse_with, LoadError, Override};
use rheodyn::time::simulate_in_memory;

const PROFILE_RULES: &str = "the first at t_s = 0, times strictly increasing, speeds >= 0 Hz";

#[test]
fn a_profile_loads_with_its_points_and_default_duration() {
    // integers are numbers too (as typed on a command line)
    let c = accepts(&[
        (
            RUN_UP,
            "profile = [[0, 0], [20.0, 50.0], [40, 50], [60.0, 0.0]]",
        ),
        ("duration = 40.0\n", ""),
    ]);
    let Some(Rotor::Profile(p)) = &c.rotor() else {
        panic!("a profile: {:?}", c.rotor())
    };
    let pts: Vec<(f64, f64)> = p.points().collect();
    assert_eq!(pts, [(0.0, 0.0), (20.0, 50.0), (40.0, 50.0), (60.0, 0.0)]);
    // default duration: the last change of speed plus a 10 s hold
    assert_eq!(c.time().duration(), 70.0);
    assert_eq!(c.speed_hz(), Some(0.0));
    // a run-up's default is its end plus 10 s too
    let c = accepts(&[("duration = 40.0\n", "")]);
    assert_eq!(c.time().duration(), 40.0);
}

#[test]
fn a_run_up_may_start_from_rest_or_run_down_to_rest() {
    let c = accepts(&[(
        RUN_UP,
        "run_up = { from_hz = 0.0, to_hz = 51.25, duration_s = 30.0 }",
    )]);
    assert!(matches!(c.rotor().cloned(), Some(Rotor::RunUp { from_hz, .. }) if from_hz == 0.0));
    let c = accepts(&[(
        RUN_UP,
        "run_up = { from_hz = 50.0, to_hz = 0.0, duration_s = 20.0 }",
    )]);
    assert_eq!(c.rotor().map(Rotor::speed_range), Some((0.0, 50.0)));
    rejects(
        &[(
            RUN_UP,
            "run_up = { from_hz = ‸-1.0, to_hz = 50.0, duration_s = 30.0 }",
        )],
        "rotor.run_up.from_hz",
        &["finite number >= 0 (0 = at rest), got -1"],
    );
    rejects(
        &[(
            RUN_UP,
            "run_up = { from_hz = 0.0, to_hz = ‸0.0, duration_s = 30.0 }",
        )],
        "rotor.run_up.to_hz",
        &["never turns", "a speed > 0 at one end"],
    );
}

#[test]
fn profile_errors_name_the_point_and_what_is_valid() {
    rejects(
        &[(
            RUN_UP,
            "profile = [[0.0, 0.0], [20.0, 50.0], ‸[20.0, 40.0], [30.0, 0.0]]",
        )],
        "rotor.profile[3]",
        &[
            "point 3: the times must increase strictly",
            "t = 20 s is not after the previous point's 20 s",
            PROFILE_RULES,
        ],
    );
    rejects(
        &[(RUN_UP, "profile = [‸[1.0, 0.0], [20.0, 50.0]]")],
        "rotor.profile[1]",
        &["first point's time must be 0 s", "got 1"],
    );
    rejects(
        &[(RUN_UP, "profile = [[0.0, 0.0], ‸[20.0, -5.0]]")],
        "rotor.profile[2]",
        &["point 2: the speed must be >= 0 Hz", "got -5"],
    );
    rejects(
        &[(RUN_UP, "profile = [[0.0, 0.0], ‸[20.0], [30.0, 1.0]]")],
        "rotor.profile[2]",
        &[
            "a point is two numbers [t_s, hz], got 1 number:",
            PROFILE_RULES,
        ],
    );
    rejects(
        &[(RUN_UP, "profile = ‸[[0.0, 50.0]]")],
        "rotor.profile",
        &["at least two points", "got 1"],
    );
    rejects(
        &[(RUN_UP, "profile = ‸[[0.0, 0.0], [10.0, 0.0]]")],
        "rotor.profile",
        &["every speed is 0 Hz", "never turns"],
    );
    rejects(
        &[(RUN_UP, "profile = [[0.0, 0.0], ‸[10.0, nan]]")],
        "rotor.profile[2]",
        &["two finite numbers"],
    );
    rejects(
        &[(
            RUN_UP,
            "speed_hz = 50.0\nprofile = ‸[[0.0, 0.0], [10.0, 50.0]]",
        )],
        "rotor.profile",
        &["exactly one speed programme, not both `speed_hz` and `profile`"],
    );
}

fn paper_with(overrides: &[&str]) -> Result<rheodyn::model::Case, LoadError> {
    let o: Vec<Override> = overrides
        .iter()
        .map(|s| Override::parse(s).expect("override syntax"))
        .collect();
    parse_with(Path::new(FILE), PAPER_MACHINE, &o).map(|(c, _)| c)
}

#[test]
fn set_replaces_the_programme_and_names_the_override_in_errors() {
    let c = paper_with(&["rotor.profile=[[0,0],[10,50]]"]).expect("valid override");
    assert!(matches!(&c.rotor().cloned(), Some(Rotor::Profile(p)) if p.len() == 2));
    let c = paper_with(&["rotor.speed_hz=49.5"]).expect("valid override");
    assert_eq!(c.rotor().cloned(), Some(Rotor::Constant { speed_hz: 49.5 }));
    // one point of a profile
    let c = paper_with(&[
        "rotor.profile=[[0,0],[10,50],[20,50]]",
        "rotor.profile[3]=[25.0, 40.0]",
    ])
    .expect("valid override");
    let Some(Rotor::Profile(p)) = &c.rotor() else {
        panic!("profile")
    };
    assert_eq!(p.points().last(), Some((25.0, 40.0)));
    let e = paper_with(&["rotor.profile=[[0,0],[0,50]]"]).unwrap_err();
    let shown = e.to_string();
    assert!(
        shown.starts_with(
            "cases/paper_machine.toml: --set rotor.profile=[[0,0],[0,50]]: `rotor.profile[2]`: point 2: the times must increase strictly"
        ),
        "{shown}"
    );
}

#[test]
fn a_profile_through_the_run_up_points_runs_the_identical_trace() {
    let sdof = std::fs::read_to_string("cases/sdof.toml").expect("sdof case");
    let run = |programme: &str| {
        let text = sdof.replace("speed_hz = 3.0", programme);
        let case = common::catalogue::case_from("sdof_programme.toml", &text);
        let model = Model::build(&case).expect("assembles");
        let settings =
            TimeSettings::new(TimeStep::new(5e-4).unwrap(), 1.5, HistoryMethod::Direct, 1).unwrap();
        let (_, trace, sol) =
            simulate_in_memory(&model, case.rotor().cloned().expect("[rotor]"), settings)
                .expect("runs");
        assert_eq!(sol.stop, rheodyn::time::StopReason::Completed);
        trace
    };
    // from rest to 6 Hz in 1 s (through the 5.03 Hz mode), then held
    let a = run("run_up = { from_hz = 0.0, to_hz = 6.0, duration_s = 1.0 }");
    let b = run("profile = [[0.0, 0.0], [1.0, 6.0]]");
    assert_eq!(a.rows(), 3001);
    assert_eq!(a.width, b.width);
    assert!(a.data.iter().any(|x| *x != 0.0));
    // bit for bit: the same segment formulas give the same loads at every step
    assert!(
        a.data
            .iter()
            .zip(&b.data)
            .all(|(x, y)| x.to_bits() == y.to_bits()),
        "the traces differ"
    );
}
