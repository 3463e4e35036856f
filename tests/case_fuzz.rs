//! Property tests of the case loader: arbitrary input never panics, mutated versions of the
//! paper machine either load into a model with finite matrices or fail with a located message
//! that starts with the file name.
//!
//! The default case count (256 per property) keeps this file well under 30 s in release. For a
//! longer run: `PROPTEST_CASES=20000 cargo test --release --test case_fuzz`.

mod common;

use std::path::Path;

use common::catalogue::PAPER_MACHINE;
use proptest::prelude::*;
use rheodyn::model::{Case, LoadShape, Model};

const FILE: &str = "cases/fuzzed.toml";

/// Load (parse, then assemble: the library's two checks); on error the message must be
/// non-empty and start with the file name, and a location must lie inside the text. On success
/// the model must have finite matrices.
fn check(text: &str) -> Result<(), TestCaseError> {
    match Case::parse(Path::new(FILE), text).and_then(|case| Model::build(&case)) {
        Err(e) => {
            let shown = e.to_string();
            prop_assert!(shown.starts_with(FILE), "{shown}");
            let d = e.diagnostic().expect("parse errors carry a diagnostic");
            prop_assert!(!d.message.trim().is_empty(), "{shown}");
            if let Some(l) = &d.location {
                prop_assert!(l.line >= 1 && l.column >= 1, "{shown}");
                prop_assert!(l.line <= text.split('\n').count(), "{shown}");
            }
        }
        Ok(m) => {
            let finite = |x: &f64| x.is_finite();
            prop_assert!(m.mass.iter().all(finite), "mass matrix {}", m.mass);
            prop_assert!(m.stiffness.iter().all(finite), "stiffness {}", m.stiffness);
            prop_assert!(m.damping.iter().all(finite), "damping {}", m.damping);
            for h in &m.hereditary {
                prop_assert!(h.stiffness.iter().all(finite));
            }
            for o in &m.observers {
                prop_assert!(o.map.iter().all(finite));
            }
            for l in &m.loads {
                let ok = match &l.shape {
                    LoadShape::Harmonic { vector, amplitude } => {
                        amplitude.is_finite() && vector.iter().all(finite)
                    }
                    LoadShape::Unbalance {
                        v1,
                        v2,
                        mass_radius,
                    } => mass_radius.is_finite() && v1.iter().chain(v2.iter()).all(finite),
                };
                prop_assert!(ok && l.phase_rad.is_finite(), "load {:?}", l);
            }
        }
    }
    Ok(())
}

/// Byte ranges of the numbers in `text` (outside words such as `paw1`).
fn numbers(text: &str) -> Vec<std::ops::Range<usize>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts =
            b[i].is_ascii_digit() || (b[i] == b'-' && i + 1 < b.len() && b[i + 1].is_ascii_digit());
        let after_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && !after_word {
            let s = i;
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_digit()
                    || matches!(b[i], b'.' | b'e' | b'E')
                    || (matches!(b[i], b'-' | b'+') && matches!(b[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            out.push(s..i);
        } else {
            i += 1;
        }
    }
    out
}

#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    ReplaceNumber(usize, String),
    InsertChar(usize, char),
    Truncate(usize),
}

fn replacement() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("0.0".to_string()),
        Just("-0.0".to_string()),
        Just("-1".to_string()),
        Just("-1e308".to_string()),
        Just("1e308".to_string()),
        Just("1.7976931348623157e308".to_string()),
        Just("1e300".to_string()),
        Just("1e-320".to_string()),
        Just("nan".to_string()),
        Just("-nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("9223372036854775807".to_string()),
        Just("-9223372036854775808".to_string()),
        Just("\"1.0\"".to_string()),
        Just("[]".to_string()),
        Just("true".to_string()),
        any::<f64>().prop_map(|x| format!("{x:e}")),
        any::<i64>().prop_map(|x| x.to_string()),
        (-1e3f64..1e3).prop_map(|x| format!("{x:?}")),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => any::<usize>().prop_map(Mutation::DeleteLine),
        1 => any::<usize>().prop_map(Mutation::DuplicateLine),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        4 => (any::<usize>(), replacement()).prop_map(|(i, r)| Mutation::ReplaceNumber(i, r)),
        1 => (
            any::<usize>(),
            prop_oneof![
                Just('['),
                Just(']'),
                Just('{'),
                Just('"'),
                Just('='),
                Just(','),
                Just('#'),
                Just('\n'),
                Just('.'),
                Just('\''),
                any::<char>()
            ]
        )
            .prop_map(|(i, c)| Mutation::InsertChar(i, c)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<&str> = text.split('\n').collect();
    let n = lines.len();
    match m {
        Mutation::DeleteLine(i) => {
            lines.remove(i % n);
            lines.join("\n")
        }
        Mutation::DuplicateLine(i) => {
            lines.insert(i % n, lines[i % n]);
            lines.join("\n")
        }
        Mutation::SwapLines(a, b) => {
            lines.swap(a % n, b % n);
            lines.join("\n")
        }
        Mutation::ReplaceNumber(i, r) => {
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_string();
            }
            let s = nums[i % nums.len()].clone();
            format!("{}{}{}", &text[..s.start], r, &text[s.end..])
        }
        Mutation::InsertChar(i, c) => {
            let mut at = i % (text.len() + 1);
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            format!("{}{}{}", &text[..at], c, &text[at..])
        }
        Mutation::Truncate(i) => {
            let mut at = i % (text.len() + 1);
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            text[..at].to_string()
        }
    }
}

proptest! {
    // no failure files (tests/ has no lib.rs for them); PROPTEST_CASES still applies
    #![proptest_config(ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn arbitrary_unicode_never_panics(text in "\\PC*") {
        check(&text)?;
    }

    #[test]
    fn toml_like_text_never_panics(
        text in "([a-z_]{1,8} = (-?[0-9.e]{1,6}|\"[a-z]{0,5}\"|\\[[0-9., -]{0,12}\\]|nan|inf)\n|\\[{1,2}[a-z.]{1,10}\\]{1,2}\n){0,12}"
    ) {
        check(&text)?;
    }

    #[test]
    fn mutated_paper_machine_never_panics(muts in proptest::collection::vec(mutation(), 1..5)) {
        let mut text = PAPER_MACHINE.to_string();
        for m in &muts {
            text = apply(&text, m);
        }
        check(&text)?;
    }

    /// Only numbers changed (the structure stays valid), so many of these reach validation
    /// and the model builder.
    #[test]
    fn paper_machine_with_replaced_numbers(
        reps in proptest::collection::vec((any::<usize>(), replacement()), 1..4)
    ) {
        let mut text = PAPER_MACHINE.to_string();
        for (i, r) in reps {
            text = apply(&text, &Mutation::ReplaceNumber(i, r));
        }
        check(&text)?;
    }
}

#[test]
fn the_unmutated_case_loads_and_builds() {
    check(PAPER_MACHINE).unwrap();
    assert!(numbers(PAPER_MACHINE).len() > 50);
}
