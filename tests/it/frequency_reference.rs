//! The frequency-domain column of `validate` against an independent model: a numpy
//! re-derivation of `D(ω)`, the load vector and every compared channel (coordinates, observed
//! points, support and foundation forces, strokes) from the case file and SPEC alone
//! (`tests/reference/frequency_channels.py`, committed tables
//! `tests/reference/*_channels.csv`; the command that made them is in the script's header).
//! Agreement is required to 1e−10 of each channel's error denominator (its own amplitude,
//! floored at 1e−3 of the largest of its kind); a channel that is zero by symmetry (body.rz
//! of the symmetric machine: round-off in both models) to 1e−15 of the largest coordinate
//! amplitude (the scale of the solvers' round-off) instead.
//!
//! The derived columns of `response` (SPEC §6: `<support>.<axis>.force_n`,
//! `foundation.<axis>.force_n`, `<absorber>.<k>.stroke_m`, `<point>.<axis>.vel_mm_s_rms`) are
//! checked against the same tables: the moduli of the numpy forces and strokes, and
//! `1000 |v| / √2` of the numpy velocity amplitude `v = −iω B(r) Q`.

use std::f64::consts::PI;

use crate::common;
use num_complex::Complex64;

use common::catalogue::{paper_machine, two_mass_absorber};
use common::channel_table as reference;
use rheodyn::frequency::Channels;
use rheodyn::frequency::{solve_response, FrequencyWorkspace, ResponseTable};
use rheodyn::model::{Case, Model};

fn compare(case: &Case, file: &str) {
    let model = Model::build(case).expect("the model assembles");
    let ch = Channels::new(&model);
    let mut ws = FrequencyWorkspace::new(&model);
    let table = reference(file);
    assert!(!table.is_empty());
    for (f, rows) in &table {
        let q = ws.solve(&model, *f, 1).expect("solve");
        let y = ch.complex(&model, 2.0 * PI * f, &q);
        let den = ch.denominators(std::slice::from_ref(&y));
        // every compared channel (the velocities are the `response` columns' test, below)
        let compared = rows.keys().filter(|k| !k.ends_with(".velocity")).count();
        assert_eq!(compared, ch.len(), "{file} at {f} Hz: channel count");
        // the scale of the solver's round-off: the largest coordinate amplitude
        let qmax = q.iter().map(|z| z.norm()).fold(0.0, f64::max);
        let mut worst = (0.0f64, String::new());
        for j in 0..ch.len() {
            let name = ch.name(j);
            let r = rows
                .get(name)
                .unwrap_or_else(|| panic!("{file}: no reference for {name}"));
            let diff = (y[j] - r).norm();
            if ch.units(j) != "N" && diff <= 1e-15 * qmax {
                continue;
            }
            let e = diff / den[0][j];
            if e > worst.0 {
                worst = (e, name.to_owned());
            }
        }
        eprintln!("{file} at {f} Hz: worst {:.2e} ({})", worst.0, worst.1);
        assert!(
            worst.0 < 1e-10,
            "{file} at {f} Hz: {} off by {:e}",
            worst.1,
            worst.0
        );
    }
}

#[test]
fn paper_machine_channels_match_the_numpy_model() {
    compare(&paper_machine(), "paper_machine_channels.csv");
}

#[test]
fn two_mass_absorber_channels_match_the_numpy_model() {
    compare(&two_mass_absorber(), "two_mass_absorber_channels.csv");
}

/// The response table's derived columns at the reference frequencies against the numpy
/// model. Tolerance: 1e−10 of the largest value of the same quantity at that frequency plus
/// 1e−10 of the value itself, the bound of the channel test above: both models are
/// double-precision LU solves of the same D(ω), and their difference is round-off (the
/// worst seen is printed); any wrong factor (√2, 1000, ω, a missing damping or memory term)
/// errs by far more. Channels that are zero by symmetry (y forces of the symmetric machine)
/// are round-off in both models and fall under the first term.
fn compare_response_columns(case: &Case, file: &str) {
    let model = Model::build(case).expect("the model assembles");
    let table = reference(file);
    let freqs: Vec<f64> = table.iter().map(|(f, _)| *f).collect();
    let q = solve_response(&model, &freqs, 1);
    let t = ResponseTable::new(&model, &freqs, &q, 1);
    let cols = t.columns_by_name();
    // the columns after the SPEC ones, in order: forces, foundation, strokes, velocities
    let names: Vec<&str> = t.columns.iter().map(|c| c.name()).collect();
    let first_derived = names
        .iter()
        .position(|n| n.ends_with(".force_n"))
        .expect("force columns");
    assert!(names[..first_derived].iter().all(|n| !n.ends_with("_rms")));
    let derived = &names[first_derived..];
    let kind = |n: &str| {
        if n.starts_with("foundation.") {
            1
        } else if n.ends_with(".force_n") {
            0
        } else if n.ends_with(".stroke_m") {
            2
        } else if n.ends_with(".vel_mm_s_rms") {
            3
        } else {
            panic!("unexpected derived column {n}")
        }
    };
    assert!(
        derived.windows(2).all(|w| kind(w[0]) <= kind(w[1])),
        "derived column order: {derived:?}"
    );
    let mut checked = 0;
    let mut worst = 0.0f64;
    for (i, (f, rows)) in table.iter().enumerate() {
        let w = 2.0 * PI * f;
        // (column, expected value) of every derived column
        let mut expected: Vec<(String, f64)> = Vec::new();
        for (name, z) in rows {
            if let Some(base) = name.strip_suffix(".velocity") {
                expected.push((
                    format!("{base}.vel_mm_s_rms"),
                    1000.0 * z.norm() / 2f64.sqrt(),
                ));
                // the velocity is −iω times the displacement in the reference too
                let d = rows[base];
                assert!((z - Complex64::new(0.0, -w) * d).norm() <= 1e-12 * z.norm().max(1e-300));
            } else if let Some(base) = name.strip_suffix(".force") {
                expected.push((format!("{base}.force_n"), z.norm()));
            } else if let Some(base) = name.strip_suffix(".stroke") {
                expected.push((format!("{base}.stroke_m"), z.norm()));
            }
        }
        assert_eq!(
            expected.len(),
            derived.len(),
            "{file}: every derived column has a reference"
        );
        let scale = |suffix: &str| {
            expected
                .iter()
                .filter(|(n, _)| n.ends_with(suffix))
                .map(|(_, v)| *v)
                .fold(0.0, f64::max)
        };
        for (name, want) in &expected {
            let suffix = &name[name.rfind('.').expect("suffix")..];
            let got = cols
                .get(name.as_str())
                .unwrap_or_else(|| panic!("{file}: no column {name}"))[i];
            let tol = 1e-10 * (scale(suffix) + want);
            worst = worst.max((got - want).abs() / (scale(suffix) + want));
            assert!(
                (got - want).abs() <= tol,
                "{file} at {f} Hz: {name} = {got:e}, numpy {want:e}"
            );
            checked += 1;
        }
    }
    assert!(checked > 0);
    eprintln!("{file}: {checked} derived values agree, worst {worst:.2e} of the tolerance's scale");
}

#[test]
fn paper_machine_response_force_stroke_and_velocity_columns_match_the_numpy_model() {
    compare_response_columns(&paper_machine(), "paper_machine_channels.csv");
}

#[test]
fn two_mass_absorber_response_force_stroke_and_velocity_columns_match_the_numpy_model() {
    compare_response_columns(&two_mass_absorber(), "two_mass_absorber_channels.csv");
}
