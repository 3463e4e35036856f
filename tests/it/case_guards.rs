//! Guards against cases that are valid value by value but physically impossible or
//! numerically hopeless (issue 10, items 8 and 9), in the style of `tests/it/case_errors.rs`:
//! the paper machine with one edit, the diagnostic's file, line:column (where the value has
//! one), key and message checked. The impossible inertia is a rule of the loader (it has a
//! place in the file); magnitudes and conditioning are checked by `Model::build`, the one check
//! of the assembled model.

use crate::common;

use std::path::Path;

use common::catalogue::PAPER_MACHINE;
use rheodyn::model::{Case, CaseError, Diagnostic, Model};

const FILE: &str = "cases/paper_machine.toml";

fn edited(from: &str, to: &str) -> String {
    assert_eq!(PAPER_MACHINE.matches(from).count(), 1, "anchor {from:?}");
    PAPER_MACHINE.replacen(from, to, 1)
}

/// The error of loading `text` and building its model: the loader's, else `Model::build`'s.
fn rejected(text: &str) -> (Diagnostic, String) {
    let e: CaseError = match Case::parse(Path::new(FILE), text) {
        Err(e) => e,
        Ok(case) => Model::build(&case).expect_err("must be rejected"),
    };
    (e.diagnostic().expect("diagnostic").clone(), e.to_string())
}

/// Loads and builds.
fn accepted(text: &str, what: &str) {
    let case = Case::parse(Path::new(FILE), text).unwrap_or_else(|e| panic!("{what}: {e}"));
    Model::build(&case).unwrap_or_else(|e| panic!("{what}: {e}"));
}

fn line_col(text: &str, needle: &str) -> (usize, usize) {
    let o = text.find(needle).expect("needle");
    let before = &text[..o];
    (
        before.matches('\n').count() + 1,
        before.rsplit('\n').next().unwrap_or("").chars().count() + 1,
    )
}

/// Item 9. Before: `inertia = [1, 1, 14.6]` loaded (exit 0). Now: `body.inertia` at its
/// line:col, with the inequality that fails.
#[test]
fn principal_moments_must_satisfy_the_triangle_inequality() {
    let text = edited("inertia = [26.0, 26.0, 14.6]", "inertia = [1.0, 1.0, 14.6]");
    // a loader rule: Case::parse itself refuses it
    assert!(Case::parse(Path::new(FILE), &text).is_err());
    let (d, shown) = rejected(&text);
    assert_eq!(d.key, "body.inertia");
    let (line, col) = line_col(&text, "[1.0, 1.0, 14.6]");
    let l = d.location.expect("located");
    assert_eq!((l.line, l.column), (line, col), "{shown}");
    assert!(
        shown.starts_with(&format!("{FILE}:{line}:{col}: `body.inertia`: ")),
        "{shown}"
    );
    assert!(
        d.message
            .contains("1.460000e1 > 1.000000e0 + 1.000000e0 = 2.000000e0"),
        "{shown}"
    );
    // a full matrix is judged by its eigenvalues: rotating [1, 1, 14.6] about z by 45° keeps
    // the moments (a diagonal-looking check of its entries would miss it)
    let full = edited(
        "inertia = [26.0, 26.0, 14.6]",
        "inertia = [[7.8, -6.8, 0.0], [-6.8, 7.8, 0.0], [0.0, 0.0, 1.0]]",
    );
    let (d, shown) = rejected(&full);
    assert_eq!(d.key, "body.inertia");
    assert!(
        d.message.contains("1.460000e1 > 1.000000e0 + 1.000000e0"),
        "{shown}"
    );
    // the limit (a flat body, J3 = J1 + J2) and the shipped machine ([26, 26, 14.6]) load
    let flat = edited(
        "inertia = [26.0, 26.0, 14.6]",
        "inertia = [26.0, 11.4, 14.6]",
    );
    accepted(&flat, "a flat body is possible");
    accepted(PAPER_MACHINE, "the paper machine");
}

/// Item 8. Before: mass 1e300 blew up at the first step, support stiffness 1e300 gave an
/// all-zero response with exit 0, amplitude 1e300 gave 6052 dB. Now each is refused, naming
/// the key.
#[test]
fn extreme_magnitudes_are_refused_naming_the_key() {
    for (from, to, key) in [
        ("mass = 350.0", "mass = 1e300", "body.mass"),
        // the first support's stiffness (replacen: the first occurrence)
        (
            "stiffness = [1.2951e6, 6.0e5, 6.0e5]",
            "stiffness = [1e300, 6.0e5, 6.0e5]",
            "support[1].stiffness",
        ),
        (
            "amplitude = 7.414",
            "amplitude = 1e300",
            "force[1].amplitude",
        ),
        (
            "run_up = { from_hz = 46.0, to_hz = 53.0, duration_s = 30.0 }",
            "speed_hz = 1e300",
            "rotor.speed_hz",
        ),
    ] {
        let anchor_ok = PAPER_MACHINE.matches(from).count() >= 1;
        assert!(anchor_ok, "{from:?}");
        let text = PAPER_MACHINE.replacen(from, to, 1);
        let (d, shown) = rejected(&text);
        assert_eq!(d.key, key, "{shown}");
        assert!(d.message.contains("outside the range"), "{shown}");
    }
}

/// Item 8, the assembled model: magnitudes each in range whose combination spreads the
/// coordinates' own natural frequencies over more than 1e6 (a 1 mg absorber tuned to 1e8 Hz
/// on a 20 Hz body). Named: the key that makes the high end.
#[test]
fn an_ill_conditioned_assembled_model_is_refused() {
    let text = PAPER_MACHINE
        .replacen("mass = [9.0]", "mass = [1e-6]", 1)
        .replacen("tuned_hz = [50.0]", "tuned_hz = [1e8]", 1);
    let (d, shown) = rejected(&text);
    assert_eq!(d.key, "absorber[1].stiffness (or tuned_hz)", "{shown}");
    assert!(d.message.contains("ill-conditioned"), "{shown}");
    assert!(d.message.contains("A1.1"), "names the coordinate: {shown}");
    // every shipped case passes the same checks (they run in Model::build)
    let mut built = 0;
    for e in std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("cases")).expect("cases/")
    {
        let p = e.expect("entry").path();
        if p.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let case = Case::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        Model::build(&case).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        built += 1;
    }
    assert!(built >= 6, "every shipped case was built ({built})");
}
