//! The band maximum with the in-band roots found alone, against the one with every mode
//! followed from the elastic start, and against a resonance too narrow for its grid.

use super::*;
use crate::frequency::complex_modes;
use crate::model::Case;

/// The paper machine with `extra` more absorbers (the pattern of
/// `scripts/many_absorbers.py`: 40–60 Hz, every third a two-stage chain; with `light` elastic
/// and lightly damped, 2e−3 N·s/m a stage, instead of the paper's absorber material) and
/// `more` TOML.
fn case_with(extra: usize, light: bool, more: &str) -> Case {
    let mut t = std::fs::read_to_string("cases/paper_machine.toml").expect("paper case");
    for i in 0..extra {
        let a = i as f64;
        let (x, y, z) = (-0.25, 0.2 * (1.3 * a).cos(), 0.35 * (0.9 * a).sin());
        let f = 40.0 + 20.0 * ((a * 0.618034) % 1.0);
        let m = 0.1 + 0.05 * ((a * 0.414214) % 1.0);
        let (mass, tuned, damping) = if i % 3 == 2 {
            (
                format!("[{m:.4}, {:.4}]", 0.5 * m),
                format!("[{f:.4}, {:.4}]", 1.3 * f),
                "[0.002, 0.002]",
            )
        } else {
            (format!("[{m:.4}]"), format!("[{f:.4}]"), "[0.002]")
        };
        let damping = if light {
            format!("damping = {damping}")
        } else {
            "material = \"absorber\"".to_string()
        };
        t += &format!(
            "\n[[absorber]]\nname = \"X{i}\"\nat = [{x:.4}, {y:.4}, {z:.4}]\naxis = \"x\"\nmass = {mass}\ntuned_hz = {tuned}\n{damping}\n"
        );
    }
    t += more;
    Case::parse(std::path::Path::new("many.toml"), &t).expect("generated case")
}

#[test]
fn the_band_maximum_is_that_with_every_mode_as_candidate() {
    let s = TuneSettings::default();
    for (case, t) in [46.0, 49.0, 50.4, 52.5, 55.0]
        .into_iter()
        .flat_map(|t| [(case_with(60, false, ""), t), (case_with(60, true, ""), t)])
    {
        let m = Model::build(&case.retuned(t)).expect("model");
        let new = band_maximum(&m, 48.0, 51.25, 1, &s);
        let all = band_maximum_all_modes(&m, 48.0, 51.25, 1, &s);
        assert!(
            (new.level_db - all.level_db).abs() <= 1e-9,
            "tuned {t} Hz: {new:?} vs {all:?}"
        );
        assert!((new.f_hz - all.f_hz).abs() <= 1e-6, "{new:?} vs {all:?}");
        assert_eq!((new.point, new.axis), (all.point, all.axis));
    }
}

/// Every root the grid's `ln|det D|` leads to is a root of the mode tracking, and every
/// tracked root inside the band whose resonance is narrower than three grid steps
/// (half-power half-width `−Im ω / 2π`) is among them: those are the ones the grid alone could
/// miss.
#[test]
fn the_in_band_roots_include_every_narrow_root_of_the_mode_tracking() {
    let case = case_with(60, true, "");
    let (lo, hi) = (48.0, 51.25);
    let grid = linspace(lo, hi, 401);
    let step = (hi - lo) / 400.0;
    let mut narrow_total = 0;
    for t in [44.0, 48.5, 50.0, 51.5, 56.0] {
        let m = Model::build(&case.retuned(t)).expect("model");
        let mut ws = FrequencyWorkspace::new(&m);
        let obj = Objective::default();
        let log_det: Vec<f64> = grid
            .iter()
            .map(|&f| obj.max_level_and_log_det_at(&m, &mut ws, f, 1).1)
            .collect();
        let found = in_band_roots(&m, &mut ws, &grid, &log_det, lo, hi);
        let modes = complex_modes(&m, &ModeSettings::default()).expect("modes");
        for r in &found {
            assert!(
                modes
                    .iter()
                    .any(|o| (o.omega - r).norm() <= 1e-8 * r.norm()),
                "tuned {t} Hz: {r} is no tracked root"
            );
        }
        let in_band: Vec<_> = modes
            .iter()
            .filter(|o| o.f_hz() > lo && o.f_hz() < hi)
            .collect();
        for o in &in_band {
            let width = o.decay() / (2.0 * PI);
            let hit = found
                .iter()
                .any(|r| (o.omega - r).norm() <= 1e-8 * r.norm());
            if width < 3.0 * step {
                narrow_total += 1;
                assert!(
                    hit,
                    "tuned {t} Hz: narrow root {} ({width:e} Hz) missed",
                    o.omega
                );
            }
        }
        eprintln!(
            "tuned {t} Hz: {} of {} in-band roots found",
            found.len(),
            in_band.len()
        );
    }
    assert!(narrow_total > 0, "no narrow root tested");
}

/// A small undamped absorber (elastic, 0.05 kg at a paw, tuned to 49.2 Hz: its root's only
/// damping is the body's, through its weak coupling) resonates midway between two points of a
/// coarse band grid (41 points over 3.25 Hz): its half-power half-width is a thousandth of the
/// grid step, and there the grid alone is tens of dB below its peak (the grid's neighbours
/// show no local maximum). The band maximum finds it — the level at the root's real part,
/// the peak of so narrow a resonance — and equals the one with every mode as candidate.
#[test]
fn a_narrow_resonance_between_grid_points_is_not_missed() {
    let narrow = "\n[[absorber]]\nname = \"N\"\nat = [-0.25, 0.2, 0.35]\naxis = \"x\"\nmass = [0.05]\ntuned_hz = [49.2]\ndamping = [0.0]\n";
    let model = Model::build(&case_with(0, false, narrow)).expect("model");
    let modes = complex_modes(&model, &ModeSettings::default()).expect("modes");
    let root = modes
        .iter()
        .filter(|m| m.f_hz() > 48.5 && m.f_hz() < 51.0)
        .min_by(|a, b| a.decay().total_cmp(&b.decay()))
        .expect("the narrow root");
    let (f_r, width) = (root.f_hz(), root.decay() / (2.0 * PI));
    let s = TuneSettings {
        band_points: 41,
        ..TuneSettings::default()
    };
    // a band of 3.25 Hz whose grid puts f_r midway between points 20 and 21
    let step = 3.25 / 40.0;
    let lo = f_r - 20.5 * step;
    let hi = lo + 3.25;
    assert!(
        width < 2e-3 * step,
        "half-width {width:e} Hz, grid step {step} Hz"
    );
    let mut ws = FrequencyWorkspace::new(&model);
    let grid = linspace(lo, hi, s.band_points);
    let vals: Vec<(f64, usize, usize)> = grid
        .iter()
        .map(|&f| s.objective.max_level_at(&model, &mut ws, f, 1))
        .collect();
    let grid_only = maximum_over(&model, &mut ws, grid, vals, &[], 1, &s);
    let at_root = s.objective.max_level_at(&model, &mut ws, f_r, 1).0;
    // the peak, on a grid fine against the resonance's width
    let fine = linspace(f_r - 20.0 * width, f_r + 20.0 * width, 4001)
        .into_iter()
        .map(|f| s.objective.max_level_at(&model, &mut ws, f, 1).0)
        .fold(f64::NEG_INFINITY, f64::max);
    let b = band_maximum(&model, lo, hi, 1, &s);
    let all = band_maximum_all_modes(&model, lo, hi, 1, &s);
    eprintln!(
        "root {f_r} Hz, half-width {width:e} Hz; grid only {:.3} dB; band maximum {:.3} dB at {} Hz; at the root {at_root:.3} dB; fine peak {fine:.3} dB",
        grid_only.level_db, b.level_db, b.f_hz
    );
    assert!(
        fine > grid_only.level_db + 10.0,
        "the grid alone must miss it"
    );
    assert!(b.level_db >= at_root && b.level_db > fine - 1e-3, "{b:?}");
    assert!((b.f_hz - f_r).abs() < 2.0 * width, "{b:?}");
    assert!(
        (b.level_db - all.level_db).abs() <= 1e-9,
        "{b:?} vs {all:?}"
    );
}
