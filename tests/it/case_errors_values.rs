//! The case-file loader's validation rules (SPEC §1, §5), part 2: forces, rotor, response,
//! time, levels, evaluation, wrong types (part 1: `case_errors.rs`; the valid variants that
//! must load: `case_valid_variants.rs`). One test per rule, each checking that the diagnostic
//! names the file, the line and column of the offending text, the key, and says what would be
//! valid.
//!
//! Every invalid case is `cases/paper_machine.toml` with a small edit. In the replacement text a
//! `‸` marks where the error must be located; it is removed before parsing.

use crate::common;

use std::path::Path;

use common::case_edits::*;
use common::catalogue::PAPER_MACHINE;
use rheodyn::model::{Axis, Case, Evaluation, Model};

// ---- forces -------------------------------------------------------------------------------

#[test]
fn unknown_force_kind() {
    rejects(
        &[(REAR, "name = \"bearing-rear\"\nkind = ‸\"harmonik\"\nat = [0.0, 0.0, -0.3]\ndirection = \"x\"\namplitude = 7.524")],
        "force[2].kind",
        &["unknown force kind \"harmonik\"", "did you mean \"harmonic\"?", "\"unbalance\""],
    );
}

#[test]
fn harmonic_with_axis() {
    rejects(
        &[(REAR, &format!("{REAR}\naxis = ‸\"z\""))],
        "force[2].axis",
        &[
            "`axis` is not used by kind = \"harmonic\"",
            "`direction` and `amplitude`",
        ],
    );
}

#[test]
fn harmonic_without_direction_or_amplitude() {
    rejects(
        &[
            (
                "[[force]]\nname = \"bearing-rear\"",
                "‸[[force]]\nname = \"bearing-rear\"",
            ),
            ("direction = \"x\"\namplitude = 7.524", "amplitude = 7.524"),
        ],
        "force[2].direction",
        &["missing", "\"x\", \"y\", \"z\" or a vector"],
    );
    rejects(
        &[(REAR, "name = \"bearing-rear\"\nkind = \"harmonic\"\nat = [0.0, 0.0, -0.3]\ndirection = \"x\"\namplitude = ‸-1.0")],
        "force[2].amplitude",
        &["finite and >= 0 N"],
    );
}

const UNBALANCE: &str =
    "name = \"bearing-rear\"\nkind = \"unbalance\"\nat = [0.0, 0.0, -0.3]\naxis = \"z\"";

#[test]
fn unbalance_without_mass_radius() {
    rejects(
        &[
            (
                "[[force]]\nname = \"bearing-rear\"",
                "‸[[force]]\nname = \"bearing-rear\"",
            ),
            (REAR, UNBALANCE),
        ],
        "force[2].mass_radius",
        &["missing", "mass × radius in kg·m"],
    );
    rejects(
        &[(
            REAR,
            &format!("{UNBALANCE}\nmass_radius = 1e-4\namplitude = ‸7.5"),
        )],
        "force[2].amplitude",
        &[
            "not used by kind = \"unbalance\"",
            "`axis`, `mass_radius` and optionally `reference`",
        ],
    );
}

#[test]
fn reference_parallel_to_the_unbalance_axis() {
    rejects(
        &[(
            REAR,
            &format!("{UNBALANCE}\nmass_radius = 1e-4\nreference = ‸[0.0, 0.0, -2.0]"),
        )],
        "force[2].reference",
        &["parallel to the rotor axis", "component normal to the axis"],
    );
    rejects(
        &[(
            REAR,
            &format!("{UNBALANCE}\nmass_radius = 1e-4\nreference = ‸\"z\""),
        )],
        "force[2].reference",
        &["parallel"],
    );
}

#[test]
fn order_and_phase_ranges() {
    rejects(
        &[(REAR, &format!("{REAR}\norder = ‸0"))],
        "force[2].order",
        &["whole number from 1 to 1000"],
    );
    rejects(
        &[(REAR, &format!("{REAR}\nphase_deg = ‸inf"))],
        "force[2].phase_deg",
        &["finite"],
    );
}

// ---- rotor, response, time, levels --------------------------------------------------------

#[test]
fn rotor_with_both_speed_and_run_up() {
    rejects(
        &[(
            RUN_UP,
            "speed_hz = 50.0\nrun_up = ‸{ from_hz = 46.0, to_hz = 53.0, duration_s = 30.0 }",
        )],
        "rotor.run_up",
        &["exactly one speed programme, not both `speed_hz` and `run_up`"],
    );
}

#[test]
fn rotor_with_neither_speed_nor_run_up() {
    rejects(
        &[
            (
                "[rotor]\n# run-up through the converter's operating band 48-51.25 Hz\n",
                "‸[rotor]\n",
            ),
            (RUN_UP, ""),
        ],
        "rotor",
        &[
            "no speed programme",
            "`speed_hz = 50.0`",
            "`run_up = {",
            "`profile = [[",
        ],
    );
    // forces but no [rotor] at all: valid (only `simulate` needs a programme)
    let c = accepts(&[
        (
            "[rotor]\n# run-up through the converter's operating band 48-51.25 Hz\n",
            "",
        ),
        (RUN_UP, ""),
    ]);
    assert_eq!(c.rotor().cloned(), None);
    assert_eq!(c.speed_hz(), None);
}

#[test]
fn rotor_speeds_must_be_positive() {
    rejects(
        &[(RUN_UP, "speed_hz = ‸0.0")],
        "rotor.speed_hz",
        &["finite number > 0"],
    );
    rejects(
        &[(
            RUN_UP,
            "run_up = { from_hz = 46.0, to_hz = 53.0, duration_s = ‸-30.0 }",
        )],
        "rotor.run_up.duration_s",
        &["finite number > 0"],
    );
}

#[test]
fn response_to_below_from() {
    rejects(
        &[(RESPONSE, "from_hz = 5.0\nto_hz = ‸4.0\npoints = 2201")],
        "response.to_hz",
        &["to_hz = 4 must be >= from_hz = 5"],
    );
    // only from_hz given, above the default to_hz = 100: located at from_hz
    rejects(
        &[(RESPONSE, "from_hz = ‸500.0")],
        "response.to_hz",
        &["to_hz = 100 must be >= from_hz = 500"],
    );
}

#[test]
fn response_points_zero() {
    rejects(
        &[(RESPONSE, "from_hz = 5.0\nto_hz = 60.0\npoints = ‸0")],
        "response.points",
        &["whole number from 1 to 10000000, got 0"],
    );
}

#[test]
fn unknown_history_and_time_ranges() {
    rejects(
        &[("history = \"fast\"", "history = ‸\"fats\"")],
        "time.history",
        &[
            "unknown history \"fats\"",
            "did you mean \"fast\"?",
            "\"direct\"",
        ],
    );
    rejects(
        &[(
            "history = \"fast\"",
            "history = \"fast\"\nscheme = ‸\"extrapolate\"",
        )],
        "time.scheme",
        &[
            "unknown scheme \"extrapolate\"",
            "did you mean \"extrapolated\"?",
            "\"newmark\"",
        ],
    );
    rejects(
        &[("dt = 1e-4", "dt = ‸0.0")],
        "time.dt",
        &["the time step must be finite and > 0 s, got 0"],
    );
    rejects(
        &[("every = 10", "every = ‸0")],
        "time.every",
        &["whole number >= 1"],
    );
    rejects(
        &[("every = 10", "tolerance = ‸1.5")],
        "time.tolerance",
        &["1e-15 < tolerance < 0.1"],
    );
}

#[test]
fn unknown_amplitude_in_levels() {
    rejects(
        &[("amplitude = \"peak\"", "amplitude = ‸\"Peak\"")],
        "levels.amplitude",
        &[
            "unknown amplitude \"Peak\"",
            "did you mean \"peak\"?",
            "\"rms\"",
        ],
    );
    rejects(
        &[("reference_accel = 2.8e-4", "reference_accel = ‸-2.8e-4")],
        "levels.reference_accel",
        &["finite number > 0"],
    );
}

// ---- wrong types --------------------------------------------------------------------------

#[test]
fn string_where_a_number_is_expected() {
    rejects(
        &[("mass = 350.0", "mass = ‸\"350\"")],
        "mass",
        &["invalid type: string \"350\"", "expected a number"],
    );
    rejects(
        &[(
            RUN_UP,
            "run_up = { from_hz = ‸\"46\", to_hz = 53.0, duration_s = 30.0 }",
        )],
        "from_hz",
        &["expected a number"],
    );
    rejects(&[("A = 0.01", "A = ‸true")], "A", &["expected a number"]);
    rejects(
        &[(
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]",
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [‸\"9\"]",
        )],
        "mass",
        &["expected a number"],
    );
}

#[test]
fn float_where_a_whole_number_is_expected() {
    rejects(
        &[("points = 2201", "points = ‸2201.5")],
        "points",
        &["expected a whole number (integer)"],
    );
}

#[test]
fn number_where_a_string_or_array_is_expected() {
    rejects(
        &[("history = \"fast\"", "history = ‸1")],
        "history",
        &["expected a string"],
    );
    rejects(
        &[(
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]",
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = ‸9.0",
        )],
        "mass",
        &["expected an array"],
    );
}

#[test]
fn toml_syntax_errors_are_located() {
    rejects(
        &[("mass = 350.0", "mass = 350.0\n‸mass = 3.0")],
        "mass",
        &["duplicate key `mass`"],
    );
    let (text, _) = edited(&[("points = 2201", "points = 2201 2202")]);
    let e = parse(&text).unwrap_err();
    let d = e.diagnostic().unwrap();
    assert_eq!(d.location.as_ref().unwrap().line, 112, "{e}");
    assert!(e.to_string().starts_with(&format!("{FILE}:112:")), "{e}");
}

// ---- found by tests/it/case_fuzz.rs ---------------------------------------------------------

#[test]
fn values_that_overflow_together_are_rejected() {
    // each value is finite, but the point enters the mass matrix squared
    rejects(
        &[(
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]",
            "name = \"A2\"\nat = [-1e308, -0.2, 0.35]",
        )],
        "",
        &["the assembled mass matrix overflows", "check the units"],
    );
    rejects(
        &[(A2, "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]\ntuned_hz = [1e200]")],
        "",
        &["the assembled stiffness matrix overflows"],
    );
}

#[test]
fn a_file_cut_short_says_what_is_expected() {
    let text = &PAPER_MACHINE[..PAPER_MACHINE.find("at = [0.0, 0.0, -0.3]").unwrap() + 4];
    let e = parse(text).unwrap_err();
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("{FILE}:94:5: `at`: ")),
        "{shown}"
    );
    assert!(
        shown.contains("incomplete TOML") && shown.contains("a value after `=`"),
        "{shown}"
    );
}

// ---- vertical axis, evaluation, absorber clearance (SPEC §5) ------------------------------

#[test]
fn vertical_axis_is_one_of_x_y_z() {
    rejects(
        &[("vertical = \"x\"", "vertical = ‸\"X\"")],
        "body.vertical",
        &[
            "unknown vertical axis \"X\"",
            "did you mean \"x\"?",
            "\"z\"",
        ],
    );
    rejects(
        &[("vertical = \"x\"", "vertical = ‸\"up\"")],
        "body.vertical",
        &["unknown vertical axis \"up\"", "\"x\", \"y\", \"z\""],
    );
    rejects(
        &[("vertical = \"x\"", "vertical = ‸3")],
        "vertical",
        &["string"],
    );
    assert_eq!(accepts(&[]).body().vertical, Axis::X);
    let default = accepts(&[("vertical = \"x\"\n", "")]);
    assert_eq!(
        default.body().vertical,
        Axis::Z,
        "the default vertical axis is z"
    );
    let y = accepts(&[("vertical = \"x\"", "vertical = \"y\"")]);
    assert_eq!(y.body().vertical, Axis::Y);
}

#[test]
fn evaluation_band_is_an_increasing_pair_from_zero() {
    for bad in [
        "[51.25, 48.0]",
        "[48.0, 48.0]",
        "[-1.0, 5.0]",
        "[48.0]",
        "[1.0, 2.0, 3.0]",
        "[48.0, inf]",
        "[nan, 50.0]",
    ] {
        rejects(
            &[("band_hz = [48.0, 51.25]", &format!("band_hz = ‸{bad}"))],
            "evaluation.band_hz",
            &["[lo, hi]", "0 <= lo < hi"],
        );
    }
    let c = accepts(&[("band_hz = [48.0, 51.25]", "band_hz = [0.0, 51.25]")]);
    assert_eq!(c.evaluation().band_hz, Some((0.0, 51.25)));
    assert_eq!(accepts(&[]).evaluation().band_hz, Some((48.0, 51.25)));
}

#[test]
fn evaluation_limit_must_be_finite() {
    for bad in ["inf", "-inf", "nan"] {
        rejects(
            &[("limit_db = 46.0", &format!("limit_db = ‸{bad}"))],
            "evaluation.limit_db",
            &["finite number of dB"],
        );
    }
    rejects(
        &[("limit_db = 46.0", "limit_db = ‸\"46\"")],
        "limit_db",
        &["expected a number"],
    );
    assert_eq!(accepts(&[]).evaluation().limit_db, Some(46.0));
    let c = accepts(&[("limit_db = 46.0", "limit_db = -3.5")]);
    assert_eq!(c.evaluation().limit_db, Some(-3.5));
}

#[test]
fn evaluation_zones_are_three_increasing_positive_numbers() {
    for bad in [
        "[2.8, 1.4, 4.5]",
        "[1.4, 1.4, 4.5]",
        "[0.0, 2.8, 4.5]",
        "[-1.4, 2.8, 4.5]",
        "[1.4, 2.8]",
        "[1.4, 2.8, 4.5, 7.1]",
        "[1.4, 2.8, inf]",
    ] {
        rejects(
            &[(
                "limit_db = 46.0",
                &format!("limit_db = 46.0\nzones_mm_s = ‸{bad}"),
            )],
            "evaluation.zones_mm_s",
            &["three positive, strictly increasing numbers", "mm/s"],
        );
    }
    assert_eq!(
        accepts(&[]).evaluation().zones_mm_s,
        [1.4, 2.8, 4.5],
        "ISO 10816-1 default"
    );
    let c = accepts(&[(
        "limit_db = 46.0",
        "limit_db = 46.0\nzones_mm_s = [0.71, 1.8, 4.5]",
    )]);
    assert_eq!(c.evaluation().zones_mm_s, [0.71, 1.8, 4.5]);
}

#[test]
fn evaluation_window_is_a_positive_whole_number_of_revolutions() {
    for bad in ["0", "-8"] {
        rejects(
            &[(
                "limit_db = 46.0",
                &format!("limit_db = 46.0\nwindow_rev = ‸{bad}"),
            )],
            "evaluation.window_rev",
            &["whole number of revolutions", "(default 8)"],
        );
    }
    rejects(
        &[("limit_db = 46.0", "limit_db = 46.0\nwindow_rev = ‸8.5")],
        "window_rev",
        &["expected a whole number"],
    );
    assert_eq!(accepts(&[]).evaluation().window_rev, 8);
    let c = accepts(&[("limit_db = 46.0", "limit_db = 46.0\nwindow_rev = 16")]);
    assert_eq!(c.evaluation().window_rev, 16);
}

#[test]
fn evaluation_table_is_optional_and_strict() {
    rejects(
        &[("limit_db = 46.0", "‸limit = 46.0")],
        "limit",
        &["unknown key `limit`", "did you mean `limit_db`?"],
    );
    let text = PAPER_MACHINE;
    let cut = &text[..text
        .find("[evaluation]")
        .expect("the paper machine has [evaluation]")];
    let c = Case::parse(Path::new(FILE), cut).expect("a case without [evaluation] loads");
    assert_eq!(c.evaluation(), Evaluation::default());
    assert_eq!(c.evaluation().band_hz, None);
    assert_eq!(c.evaluation().limit_db, None);
}

#[test]
fn absorber_clearance_must_be_positive() {
    for bad in ["0.0", "-0.002", "inf", "nan"] {
        rejects(
            &[(A2, &format!("{A2}\nclearance_m = ‸{bad}"))],
            "absorber[2].clearance_m",
            &["clearance must be a finite number > 0 m"],
        );
    }
    let c = accepts(&[(A2, &format!("{A2}\nclearance_m = 0.002"))]);
    assert_eq!(c.absorbers()[1].clearance_m, Some(0.002));
    assert_eq!(c.absorbers()[0].clearance_m, None, "optional");
    let m = Model::build(&c).expect("the model assembles");
    assert_eq!(
        m.absorbers()[1].clearance_m,
        Some(0.002),
        "the model carries it"
    );
}

#[test]
fn evaluation_passage_limit_and_overall_range_are_checked() {
    for bad in ["inf", "nan"] {
        rejects(
            &[(
                "limit_db = 46.0",
                &format!("limit_db = 46.0\npassage_limit_db = ‸{bad}"),
            )],
            "evaluation.passage_limit_db",
            &["finite number of dB"],
        );
    }
    for bad in ["[10.0]", "[1000.0, 10.0]", "[-1.0, 10.0]", "[10.0, inf]"] {
        rejects(
            &[(
                "limit_db = 46.0",
                &format!("limit_db = 46.0\noverall_range_hz = ‸{bad}"),
            )],
            "evaluation.overall_range_hz",
            &["[lo, hi] in Hz", "ISO 20816"],
        );
    }
    assert_eq!(accepts(&[]).evaluation().passage_limit_db, None);
    assert_eq!(accepts(&[]).evaluation().overall_range_hz, None);
    let c = accepts(&[(
        "limit_db = 46.0",
        "limit_db = 46.0\npassage_limit_db = 56.0\noverall_range_hz = [2.0, 500.0]",
    )]);
    assert_eq!(c.evaluation().passage_limit_db, Some(56.0));
    assert_eq!(c.evaluation().overall_range_hz, Some((2.0, 500.0)));
    // a misspelt key is named with the suggestion
    rejects(
        &[(
            "limit_db = 46.0",
            "limit_db = 46.0\n‸pasage_limit_db = 56.0",
        )],
        "pasage_limit_db",
        &["passage_limit_db"],
    );
}
