//! The frequency-domain column of `validate` against an independent model: a numpy
//! re-derivation of `D(ω)`, the load vector and every compared channel (coordinates, observed
//! points, support and foundation forces, strokes) from the case file and SPEC alone
//! (`tests/reference/frequency_channels.py`, committed tables
//! `tests/reference/*_channels.csv`; the command that made them is in the script's header).
//! Agreement is required to 1e−10 of each channel's error denominator (its own amplitude,
//! floored at 1e−3 of the largest of its kind); a channel that is zero by symmetry (body.rz
//! of the symmetric machine: round-off in both models) to 1e−15 of the largest coordinate
//! amplitude (the scale of the solvers' round-off) instead.

use std::collections::HashMap;
use std::f64::consts::PI;

use num_complex::Complex64;
mod common;

use common::catalogue::{paper_machine, two_mass_absorber};
use rheodyn::frequency::FrequencyWorkspace;
use rheodyn::model::{Case, Model};
use rheodyn::steady::Channels;

fn reference(file: &str) -> Vec<(f64, HashMap<String, Complex64>)> {
    let path = format!("{}/tests/reference/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("reference table");
    let mut out: Vec<(f64, HashMap<String, Complex64>)> = Vec::new();
    for line in text.lines().skip(1) {
        let v: Vec<&str> = line.split(',').collect();
        let f: f64 = v[0].parse().expect("f_hz");
        let z = Complex64::new(v[2].parse().expect("re"), v[3].parse().expect("im"));
        if out.last().is_none_or(|(g, _)| *g != f) {
            out.push((f, HashMap::new()));
        }
        out.last_mut().expect("row").1.insert(v[1].to_string(), z);
    }
    out
}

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
        assert_eq!(rows.len(), ch.len(), "{file} at {f} Hz: channel count");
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
