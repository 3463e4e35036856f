//! The seed paper's results (Safarov & Teshaev 2023, section 2) on `cases/paper_machine.toml`.
//!
//! The paper does not publish the geometry or inertia; the case reconstructs them and sets the
//! vertical paw stiffness so that the bare vertical natural frequency is the paper's 18.79 Hz.
//! The paper's printed figures are shown beside rheodyn's (the README table); what is asserted
//! is rheodyn's own figures against independent references, at tolerances set by those
//! references' error:
//! - levels: the numpy model of `tests/reference/frequency_channels.py` (tables
//!   `paper_machine_channels.csv`, `paper_machine_bare_channels.csv`), which agrees with
//!   rheodyn's solve to 1e−10 in amplitude (`tests/it/frequency_reference.rs`), i.e. 8.7e−10 dB:
//!   1e−8 dB is asserted (ten times that);
//! - the bare vertical mode: the mpmath root of the decoupled vertical oscillator
//!   (`tests/reference/sdof_roots_mpmath.csv`, 30 digits);
//! - the optimal tuning: the independent minimax search of `tests/it/common/minimax.rs`.

use crate::common;

use std::collections::HashMap;
use std::f64::consts::PI;

use common::catalogue::{paper_machine, paper_machine_3dof, two_mass_absorber};
use common::minimax;
use rheodyn::frequency::{band_maximum, max_level_at, tune, TuneSettings};
use rheodyn::frequency::{complex_modes, FrequencyWorkspace, ModeSettings};
use rheodyn::model::{Model, BODY_DOFS};

fn level(case: &rheodyn::model::Case, f: f64) -> f64 {
    let m = Model::build(case).expect("the model assembles");
    let mut ws = FrequencyWorkspace::new(&m);
    max_level_at(&m, &mut ws, f, 1).0
}

/// The largest observed-point level (dB, peak re 2.8e−4 m/s², the case's reference) at `f_hz`
/// from a numpy table of complex amplitudes.
fn numpy_level(file: &str, f_hz: f64) -> f64 {
    let path = format!("{}/tests/reference/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("reference table");
    let mut amp: HashMap<String, f64> = HashMap::new();
    for line in text.lines().skip(1) {
        let v: Vec<&str> = line.split(',').collect();
        if v[0].parse::<f64>().expect("f_hz") == f_hz {
            let (re, im): (f64, f64) = (v[2].parse().expect("re"), v[3].parse().expect("im"));
            amp.insert(v[1].to_owned(), re.hypot(im));
        }
    }
    let w = 2.0 * PI * f_hz;
    let top = ["paw1", "paw3"]
        .iter()
        .flat_map(|p| ["x", "y", "z"].map(|a| amp[&format!("{p}.{a}")]))
        .fold(0.0, f64::max);
    20.0 * (w * w * top / 2.8e-4).log10()
}

/// Agreement of a level with the numpy model: 10 × the 8.7e−10 dB that the 1e−10 amplitude
/// agreement of the two solves allows.
const LEVEL_TOL_DB: f64 = 1e-8;

/// The project's `shared/` directory: beside the clone (as CI has it, `.ci/run`), or where
/// `$RHEODYN_SHARED_DIR` says (a checkout elsewhere).
fn shared_dir() -> std::path::PathBuf {
    std::env::var_os("RHEODYN_SHARED_DIR").map_or_else(
        || std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared"),
        std::path::PathBuf::from,
    )
}

#[test]
fn shipped_case_is_the_shared_one() {
    // a missing shared case is a failure, not a skip
    let shared = shared_dir().join("cases/paper_machine.toml");
    let text = std::fs::read_to_string(&shared).unwrap_or_else(|e| {
        panic!(
            "the shared case {} is not readable ({e}): cases/paper_machine.toml must be compared with it",
            shared.display()
        )
    });
    assert_eq!(
        text,
        common::catalogue::PAPER_MACHINE,
        "cases/paper_machine.toml must be exactly {}",
        shared.display()
    );
    // the 3-DOF case is the same machine with dofs = [x, ry, rz]
    let (a, b) = (paper_machine(), paper_machine_3dof());
    assert_eq!(b.body().dofs, vec![0, 4, 5]);
    assert_eq!(
        (a.supports(), a.absorbers(), a.forces(), a.materials()),
        (b.supports(), b.absorbers(), b.forces(), b.materials())
    );
}

/// The paws are symmetric about G, so the bare body's vertical (x) translation is decoupled:
/// `350 ω² = 4 c0 (1 − F(ω))`, solved with mpmath at 30 digits. The mode solver's roots satisfy
/// `σ_min/σ_max < 1e−10` (SPEC §2); 1e−9 relative is asserted.
#[test]
fn vertical_natural_frequency_on_the_mounts() {
    let bare = paper_machine().without_absorbers();
    let model = Model::build(&bare).expect("the model assembles");
    let modes = complex_modes(&model, &ModeSettings::default()).unwrap();
    let x = modes
        .iter()
        .find(|m| model.names()[m.dominant] == BODY_DOFS[0])
        .expect("a vertical mode");
    let root = common::kernel_image::sdof_root(
        350.0,
        4.0 * 1.2951e6,
        0.0,
        Some(common::catalogue::RkParams {
            a: 0.01,
            alpha: 0.1,
            beta: 0.05,
        }),
    );
    eprintln!(
        "paper: Ω1 = 18.79 Hz; rheodyn: {:.6} Hz (decay {:.6} 1/s); mpmath {:.6} Hz",
        x.f_hz(),
        x.decay(),
        root.re / (2.0 * PI)
    );
    assert!(
        (x.omega - root).norm() < 1e-9 * root.norm(),
        "vertical mode {} vs mpmath {root}",
        x.omega
    );
    // the case was built for the paper's 18.79 Hz (its stiffness has 5 digits)
    assert!((x.f_hz() - 18.79).abs() < 1e-3, "{} Hz", x.f_hz());
}

#[test]
fn levels_without_and_with_absorbers_tuned_to_50_hz() {
    let case = paper_machine();
    let bare50 = level(&case.without_absorbers(), 50.0);
    let (l48, l50, l5125) = (level(&case, 48.0), level(&case, 50.0), level(&case, 51.25));
    eprintln!("paper: 45.5 dB bare at 50 Hz; rheodyn {bare50:.4} dB");
    eprintln!("paper: tuned 50 Hz: 37.5 dB at 48 Hz, 42.5 dB at 51.25 Hz; rheodyn {l48:.4}, {l5125:.4} dB; at 50 Hz {l50:.4} dB");
    for (what, got, file, f) in [
        (
            "bare at 50 Hz",
            bare50,
            "paper_machine_bare_channels.csv",
            50.0,
        ),
        ("tuned, 48 Hz", l48, "paper_machine_channels.csv", 48.0),
        ("tuned, 50 Hz", l50, "paper_machine_channels.csv", 50.0),
        (
            "tuned, 51.25 Hz",
            l5125,
            "paper_machine_channels.csv",
            51.25,
        ),
    ] {
        let want = numpy_level(file, f);
        assert!(
            (got - want).abs() < LEVEL_TOL_DB,
            "{what}: rheodyn {got} dB, numpy model {want} dB"
        );
    }
    // at the tuning the paws practically stand still: 40 dB (100×) below the bare level
    assert!(l50 < bare50 - 40.0, "level at 50 Hz {l50} vs bare {bare50}");
}

#[test]
fn absorbers_tuned_to_51_5_hz_keep_the_band_below_40_db() {
    let case = paper_machine().retuned(51.5);
    let m = Model::build(&case).expect("the model assembles");
    let b = band_maximum(&m, 48.0, 51.25, 1, &TuneSettings::default());
    let (want, at) = minimax::band_max(&case, (48.0, 51.25));
    eprintln!(
        "paper: tuned 51.5 Hz, at most 40 dB over 48–51.25 Hz; rheodyn {:.4} dB at {:.4} Hz; independent {want:.4} dB at {at:.4} Hz",
        b.level_db, b.f_hz
    );
    // both band maxima are refined to 1e−9 Hz on the same smooth curve: equal to 1e−6 dB
    assert!(
        (b.level_db - want).abs() < 1e-6,
        "{b:?} vs {want} dB at {at} Hz"
    );
    assert!(b.level_db <= 40.0, "{b:?}");
}

/// The optimum of `tune` against the independent minimax search (`tests/it/common/minimax.rs`).
/// Both searches stop at ≤ 1e−8 Hz in the tuning; at the minimax optimum the band maximum is
/// V-shaped with slopes of a few dB/Hz, so the two optima agree to ~1e−7 Hz and ~1e−7 dB:
/// 1e−5 Hz and 1e−5 dB are asserted (100×). No tuning on `tune`'s curve may be better than the
/// independent optimum, the curve's levels recomputed independently.
#[test]
fn optimal_tuning_for_the_operating_band() {
    let case = paper_machine();
    let band = (48.0, 51.25);
    let r = tune(&case, band, (47.0, 54.0), 1, &TuneSettings::default()).expect("tune");
    let (t_ind, l_ind) = minimax::minimax(&case, band, (47.0, 54.0));
    eprintln!(
        "paper: optimum 50.6–50.7 Hz; rheodyn {:.6} Hz, max level {:.6} dB; independent {t_ind:.6} Hz, {l_ind:.6} dB",
        r.optimum_hz, r.optimum.level_db
    );
    assert!(
        (r.optimum_hz - t_ind).abs() < 1e-5,
        "optimum {} vs {t_ind} Hz",
        r.optimum_hz
    );
    assert!(
        (r.optimum.level_db - l_ind).abs() < 1e-5,
        "level {} vs {l_ind} dB",
        r.optimum.level_db
    );
    for (t, l) in r.curve.iter().step_by(8) {
        let g = minimax::band_max(&case.retuned(*t), band).0;
        assert!((l - g).abs() < 1e-6, "curve at {t} Hz: {l} vs {g} dB");
        assert!(
            g >= l_ind - 1e-6,
            "{t} Hz ({g} dB) better than the optimum {l_ind} dB"
        );
    }
    // minimax: at the optimum the band's two edges are equal
    let (l_lo, l_hi) = (
        level(&case.retuned(r.optimum_hz), 48.0),
        level(&case.retuned(r.optimum_hz), 51.25),
    );
    assert!((l_lo - l_hi).abs() < 1e-4, "edges {l_lo} vs {l_hi}");
    assert!(r.optimum.level_db < 40.0);
}

/// The two-mass chain (6 + 3 kg, the same 9 kg per paw) against the one-mass absorbers, both at
/// their own optimum: compared with each other, and each optimum confirmed by the independent
/// minimax search (tolerances as in `optimal_tuning_for_the_operating_band`).
#[test]
fn two_mass_absorbers_compared_with_one_mass_absorbers() {
    let s = TuneSettings::default();
    let band = (48.0, 51.25);
    let one = tune(&paper_machine(), band, (47.0, 54.0), 1, &s).expect("tune");
    let tm = two_mass_absorber();
    let rf = tm.reference_tuning_hz().unwrap();
    let search = (rf * 0.93, rf * 1.08);
    let two = tune(&tm, band, search, 1, &s).expect("tune");
    let bare = paper_machine().without_absorbers();
    let bare_max = minimax::band_max(&bare, band).0;
    let (t_two, l_two) = minimax::minimax(&tm, band, search);
    let (_, l_one) = minimax::minimax(&paper_machine(), band, (47.0, 54.0));
    eprintln!(
        "bare max {bare_max:.3} dB; one-mass optimum {:.4} Hz -> {:.3} dB; two-mass optimum {:.4} Hz -> {:.3} dB (independent {t_two:.4} Hz, {l_two:.3} dB)",
        one.optimum_hz, one.optimum.level_db, two.optimum_hz, two.optimum.level_db
    );
    assert!((two.optimum_hz - t_two).abs() < 1e-5 * rf / 50.0);
    assert!((two.optimum.level_db - l_two).abs() < 1e-5);
    let bm = band_maximum(
        &Model::build(&bare).expect("the model assembles"),
        48.0,
        51.25,
        1,
        &s,
    );
    assert!(
        (bm.level_db - bare_max).abs() < 1e-6,
        "bare {} vs {bare_max}",
        bm.level_db
    );
    // both reduce the band maximum substantially; at the same 9 kg per paw the 6 + 3 kg chain
    // is 0.62 dB worse than the single mass at its best (its second mode is out of the band),
    // the difference confirmed by the independent searches
    assert!(one.optimum.level_db < bare_max - 5.0 && two.optimum.level_db < bare_max - 5.0);
    let worse = two.optimum.level_db - one.optimum.level_db;
    eprintln!(
        "two-mass minus one-mass optimum level: {worse:.4} dB (independent {:.4} dB)",
        l_two - l_one
    );
    assert!(
        (worse - (l_two - l_one)).abs() < 2e-5,
        "{worse} vs {} dB",
        l_two - l_one
    );
    assert!(worse > 0.3, "the chain against the single mass: {worse} dB");
}
