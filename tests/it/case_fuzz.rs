//! Property tests of the case loader: arbitrary input never panics, mutated versions of the
//! paper machine either load into a model with finite matrices or fail with a located message
//! that starts with the file name.
//!
//! Every property runs 256 cases from one fixed seed (`common::reproducible`: the same cases
//! every run, failures persisted in `tests/it/case_fuzz.proptest-regressions`); the
//! random-text properties guard against panics in the parser, the paper-machine properties
//! reach the schema, the value validators and the model builder — how often each outcome occurs
//! is measured and required by `the_fuzz_properties_reach_the_validators`.

use crate::common;

use std::path::Path;

use common::catalogue::PAPER_MACHINE;
use proptest::prelude::*;
use rheodyn::model::{Case, LoadShape, Model};

const FILE: &str = "cases/fuzzed.toml";

/// How far a fuzzed text got.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Outcome {
    /// Not TOML at all: rejected by the TOML parser.
    NotToml,
    /// TOML, rejected by the schema, the value validators or the model builder.
    Rejected,
    /// Loaded into a model.
    Accepted,
}

/// Load (parse, then assemble: the library's two checks); on error the message must be
/// non-empty and start with the file name, and a location must lie inside the text. On success
/// the model must have finite matrices.
fn check(text: &str) -> Result<(), TestCaseError> {
    load(text).map(|_| ())
}

fn load(text: &str) -> Result<Outcome, TestCaseError> {
    let toml = text.parse::<toml::Table>().is_ok();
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
            prop_assert!(m.mass().iter().all(finite), "mass matrix {}", m.mass());
            prop_assert!(
                m.stiffness().iter().all(finite),
                "stiffness {}",
                m.stiffness()
            );
            prop_assert!(m.damping().iter().all(finite), "damping {}", m.damping());
            for h in m.hereditary() {
                prop_assert!(h.stiffness.iter().all(finite));
            }
            for o in m.observers() {
                prop_assert!(o.map.iter().all(finite));
            }
            for l in m.loads() {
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
            return Ok(Outcome::Accepted);
        }
    }
    Ok(if toml {
        Outcome::Rejected
    } else {
        Outcome::NotToml
    })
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

/// Every number of the paper machine scaled by a factor from 0.2 to 5 or its sign flipped
/// (the structure stays valid, so these exercise the value validators and the model builder).
fn scaled_numbers() -> impl Strategy<Value = Vec<(usize, f64)>> {
    proptest::collection::vec(
        (
            any::<usize>(),
            prop_oneof![4 => 0.2f64..5.0, 1 => -5.0f64..-0.2],
        ),
        1..4,
    )
}

fn scale_numbers(reps: &[(usize, f64)]) -> String {
    let mut text = PAPER_MACHINE.to_string();
    for (i, f) in reps {
        let nums = numbers(&text);
        let s = nums[i % nums.len()].clone();
        let v: f64 = text[s.clone()].parse().expect("a number of the case");
        let is_int = !text[s.clone()].contains(['.', 'e', 'E']);
        let new = if is_int {
            format!("{}", (v * f).round() as i64)
        } else {
            format!("{:e}", v * f)
        };
        text = format!("{}{}{}", &text[..s.start], new, &text[s.end..]);
    }
    text
}

fn mutated(muts: &[Mutation]) -> String {
    let mut text = PAPER_MACHINE.to_string();
    for m in muts {
        text = apply(&text, m);
    }
    text
}

fn replaced(reps: &[(usize, String)]) -> String {
    let mut text = PAPER_MACHINE.to_string();
    for (i, r) in reps {
        text = apply(&text, &Mutation::ReplaceNumber(*i, r.clone()));
    }
    text
}

const CASES: u32 = 256;

/// TOML-looking lines: keys, numbers, strings, arrays, table headers.
const TOML_LIKE: &str =
    "([a-z_]{1,8} = (-?[0-9.e]{1,6}|\"[a-z]{0,5}\"|\\[[0-9., -]{0,12}\\]|nan|inf)\n|\\[{1,2}[a-z.]{1,10}\\]{1,2}\n){0,12}";

proptest! {
    #![proptest_config(common::reproducible::config(CASES))]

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
        text in TOML_LIKE
    ) {
        check(&text)?;
    }

    #[test]
    fn mutated_paper_machine_never_panics(muts in proptest::collection::vec(mutation(), 1..5)) {
        check(&mutated(&muts))?;
    }

    /// Only numbers changed (the structure stays valid), so many of these reach validation
    /// and the model builder.
    #[test]
    fn paper_machine_with_replaced_numbers(
        reps in proptest::collection::vec((any::<usize>(), replacement()), 1..4)
    ) {
        check(&replaced(&reps))?;
    }

    /// Numbers scaled within their order of magnitude or negated: most load, the rest are
    /// refused by the value validators (negative masses, ∫R ≥ 1, …).
    #[test]
    fn paper_machine_with_scaled_numbers(reps in scaled_numbers()) {
        check(&scale_numbers(&reps))?;
    }
}

/// Draw the cases of a property from the same fixed seed and count the outcomes.
fn outcomes<S: Strategy>(strategy: S, text: impl Fn(&S::Value) -> String) -> [usize; 3] {
    use proptest::strategy::ValueTree;
    let mut runner = common::reproducible::runner(CASES);
    let mut n = [0; 3];
    for _ in 0..CASES {
        let v = strategy.new_tree(&mut runner).expect("a value").current();
        match load(&text(&v)).expect("the property holds") {
            Outcome::NotToml => n[0] += 1,
            Outcome::Rejected => n[1] += 1,
            Outcome::Accepted => n[2] += 1,
        }
    }
    n
}

/// The measured reach of each property (not TOML / rejected by a validator / loaded, of 256):
/// the text properties stop in the TOML parser (their job: no panic on any input); the
/// paper-machine properties must reach the validators and the model builder often.
#[test]
fn the_fuzz_properties_reach_the_validators() {
    let bytes = outcomes(proptest::collection::vec(any::<u8>(), 0..512), |b| {
        String::from_utf8_lossy(b).into_owned()
    });
    let unicode = outcomes("\\PC*", |t: &String| t.clone());
    let toml_like = outcomes(TOML_LIKE, |t: &String| t.clone());
    let mutated = outcomes(proptest::collection::vec(mutation(), 1..5), |m| mutated(m));
    let replaced = outcomes(
        proptest::collection::vec((any::<usize>(), replacement()), 1..4),
        |r| replaced(r),
    );
    let scaled = outcomes(scaled_numbers(), |r| scale_numbers(r));
    for (name, n) in [
        ("arbitrary_bytes", bytes),
        ("arbitrary_unicode", unicode),
        ("toml_like_text", toml_like),
        ("mutated_paper_machine", mutated),
        ("paper_machine_with_replaced_numbers", replaced),
        ("paper_machine_with_scaled_numbers", scaled),
    ] {
        eprintln!(
            "{name}: not TOML {}, rejected by a validator {}, loaded {} (of {CASES})",
            n[0], n[1], n[2]
        );
    }
    // the structure-keeping properties reach the validators in most cases, both ways
    for (name, n) in [("replaced", replaced), ("scaled", scaled)] {
        assert!(n[0] == 0, "{name}: every case is TOML ({n:?})");
        assert!(
            n[1] >= CASES as usize / 10,
            "{name}: too few refused ({n:?})"
        );
        assert!(
            n[2] >= CASES as usize / 10,
            "{name}: too few loaded ({n:?})"
        );
    }
    assert!(
        mutated[1] + mutated[2] >= CASES as usize / 4,
        "mutated: {mutated:?}"
    );
}

#[test]
fn the_unmutated_case_loads_and_builds() {
    check(PAPER_MACHINE).unwrap();
    assert!(numbers(PAPER_MACHINE).len() > 50);
}
