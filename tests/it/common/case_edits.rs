//! Edits of the paper machine for the loader tests (`tests/it/case_errors*.rs`): apply a few text
//! replacements, mark where the error must be located with `‸`, and check the diagnostic.

use std::path::Path;

use super::catalogue::PAPER_MACHINE;
use nalgebra::Vector3;
use rheodyn::model::{Case, Diagnostic, Model};

pub const FILE: &str = "cases/paper_machine.toml";
pub const MARK: char = '‸';

/// The paper machine with `edits` applied (each `from` must occur exactly once), the marker
/// removed, and the (line, column) of the marker if there was one.
pub fn edited(edits: &[(&str, &str)]) -> (String, Option<(usize, usize)>) {
    let mut text = PAPER_MACHINE.to_string();
    for (from, to) in edits {
        assert_eq!(
            text.matches(from).count(),
            1,
            "edit anchor {from:?} must occur exactly once"
        );
        text = text.replacen(from, to, 1);
    }
    let loc = text.find(MARK).map(|o| {
        let before = &text[..o];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().unwrap().chars().count() + 1;
        (line, column)
    });
    (text.replace(MARK, ""), loc)
}

/// Load as the command line does: validate the case, then assemble (and check) its model.
pub fn parse(text: &str) -> Result<Case, rheodyn::model::CaseError> {
    let case = Case::parse(Path::new(FILE), text)?;
    Model::build(&case)?;
    Ok(case)
}

/// Apply `edits`, expect an error located at the marker with `key`, whose message contains
/// every fragment of `says`.
pub fn rejects(edits: &[(&str, &str)], key: &str, says: &[&str]) -> Diagnostic {
    let (text, loc) = edited(edits);
    let err = match parse(&text) {
        Ok(_) => panic!("the edited case must be rejected: {edits:?}"),
        Err(e) => e,
    };
    let d = err
        .diagnostic()
        .expect("a content error has a diagnostic")
        .clone();
    let shown = err.to_string();
    assert_eq!(d.file, Path::new(FILE), "{shown}");
    assert_eq!(d.key, key, "key of: {shown}");
    match loc {
        Some((line, column)) => {
            let l = d
                .location
                .clone()
                .unwrap_or_else(|| panic!("no location: {shown}"));
            assert_eq!((l.line, l.column), (line, column), "location of: {shown}");
            assert!(
                shown.starts_with(&format!("{FILE}:{line}:{column}: `{key}`: ")),
                "display: {shown}"
            );
        }
        None if key.is_empty() => assert!(shown.starts_with(&format!("{FILE}: ")), "{shown}"),
        None => assert!(shown.starts_with(&format!("{FILE}: `{key}`: ")), "{shown}"),
    }
    for s in says {
        assert!(
            d.message.contains(s),
            "message should contain {s:?}: {shown}"
        );
    }
    d
}

pub fn accepts(edits: &[(&str, &str)]) -> Case {
    let (text, _) = edited(edits);
    let case = parse(&text).unwrap_or_else(|e| panic!("must load: {e}"));
    let m = Model::build(&case).expect("the model assembles");
    assert!(m
        .mass()
        .iter()
        .chain(m.stiffness().iter())
        .all(|x| x.is_finite()));
    case
}

pub fn close(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    (a - b).norm() < 1e-12
}

// Anchors that occur once in the paper machine.
pub const BODY: &str = "mass = 350.0\ninertia = [26.0, 26.0, 14.6]";
pub const INERTIA: &str = "inertia = [26.0, 26.0, 14.6]";
pub const MOUNT: &str =
    "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nA = 0.01\nalpha = 0.1\nbeta = 0.05";
pub const A2: &str =
    "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]\ntuned_hz = [50.0]";
pub const REAR: &str = "name = \"bearing-rear\"\nkind = \"harmonic\"\nat = [0.0, 0.0, -0.3]\ndirection = \"x\"\namplitude = 7.524";
pub const RUN_UP: &str = "run_up = { from_hz = 46.0, to_hz = 53.0, duration_s = 30.0 }";
pub const RESPONSE: &str = "from_hz = 5.0\nto_hz = 60.0\npoints = 2201";
