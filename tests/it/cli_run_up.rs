//! The run-up summary judges the absorber strokes against their end-stop clearance (SPEC §7):
//! a warning line for every stage whose largest stroke exceeds `clearance_m`, none when the
//! clearance holds, and the same figures in `/summary`.

use crate::cli_common;

use cli_common::*;

/// The start-up case run to 12 s (through the mount resonances) with a clearance set on every
/// absorber; returns stdout and the trace.
fn start_up_with_clearance(w: &Work, clearance_m: f64, out: &str) -> (String, hdf5::File) {
    let set = format!("absorber[*].clearance_m={clearance_m:e}");
    let stdout = w.ok(&[
        "simulate",
        "cases/paper_machine_startup.toml",
        "--duration",
        "12",
        "--set",
        &set,
        "-o",
        out,
        "--quiet",
    ]);
    let f = open_h5(&w.path(out));
    (stdout, f)
}

#[test]
fn strokes_past_the_clearance_are_warned_and_stored() {
    let w = Work::new();
    // the largest stroke of every stage from the written rows (every 10th step): the summary's
    // maximum is over every step, so it is at least this and, at 10 steps of 1e-4 s against a
    // ≈ 19 Hz stroke period, at most 1 − cos(2π·19·5e-4) ≈ 0.36 % above it
    let (_, f) = start_up_with_clearance(&w, 1.0, "wide.h5");
    let stages = ["A1/1", "A2/1", "A3/1", "A4/1"];
    let written: Vec<f64> = stages
        .iter()
        .map(|s| {
            dataset(&f, &format!("absorbers/{s}/stroke"))
                .iter()
                .fold(0.0f64, |m, x| m.max(x.abs()))
        })
        .collect();
    let summary = f.group("summary").expect("/summary");
    for (s, &rows_max) in stages.iter().zip(&written) {
        let name = s.replace('/', ".");
        let max = f64_attr(&summary, &format!("{name}.max_stroke_m"));
        assert!(
            max >= rows_max && max <= rows_max * 1.004,
            "{name}: summary {max} vs written rows {rows_max}"
        );
    }
    // a clearance of 1 m holds: no warning, positive margins
    let (wide_out, _) = start_up_with_clearance(&w, 1.0, "wide2.h5");
    assert!(!wide_out.contains("warning:"), "{wide_out}");
    // a clearance just under the smallest stage's largest stroke is exceeded by every stage
    let smallest = written.iter().copied().fold(f64::INFINITY, f64::min);
    let tight = 0.9 * smallest;
    let (out, f) = start_up_with_clearance(&w, tight, "tight.h5");
    for s in stages {
        let name = s.replace('/', ".");
        let line = out
            .lines()
            .find(|l| l.starts_with(&format!("warning: absorber stage {name}:")))
            .unwrap_or_else(|| panic!("no warning for {name}:\n{out}"));
        assert!(line.contains("the end stops are hit"), "{line}");
        let summary = f.group("summary").expect("/summary");
        let max = f64_attr(&summary, &format!("{name}.max_stroke_m"));
        let margin = f64_attr(&summary, &format!("{name}.stroke_margin_m"));
        assert!(
            (margin - (tight - max)).abs() <= 1e-12 * max,
            "{name}: margin {margin} vs clearance {tight} − stroke {max}"
        );
    }
}
