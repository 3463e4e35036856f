//! The seed paper's results (Safarov & Teshaev 2023, section 2) on `cases/paper_machine.toml`.
//!
//! The paper does not publish the geometry or inertia; the case reconstructs them and sets the
//! vertical paw stiffness so that the bare vertical natural frequency is the paper's 18.79 Hz.
//! Everything else is computed, never fitted: the bands below are how far the reconstruction
//! may honestly differ from the printed figures (see the README table for the values).

mod common;

use common::catalogue::{paper_machine, paper_machine_3dof, two_mass_absorber};
use rheodyn::frequency::tuning::{band_maximum, max_level_at, tune, TuneSettings};
use rheodyn::frequency::{complex_modes, FrequencyWorkspace, ModeSettings};
use rheodyn::model::{Model, BODY_DOFS};

fn level(case: &rheodyn::model::Case, f: f64) -> f64 {
    let m = Model::build(case).expect("the model assembles");
    let mut ws = FrequencyWorkspace::new(&m);
    max_level_at(&m, &mut ws, f, 1).0
}

#[test]
fn shipped_case_is_the_shared_one() {
    let shared =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/cases/paper_machine.toml");
    match std::fs::read_to_string(&shared) {
        Ok(text) => assert_eq!(
            text,
            common::catalogue::PAPER_MACHINE,
            "cases/paper_machine.toml must be exactly {}",
            shared.display()
        ),
        Err(e) => eprintln!(
            "SKIPPED the comparison with the shared case: {} is not readable ({e})",
            shared.display()
        ),
    }
    // the 3-DOF case is the same machine with dofs = [x, ry, rz]
    let (a, b) = (paper_machine(), paper_machine_3dof());
    assert_eq!(b.body.dofs, vec![0, 4, 5]);
    assert_eq!(
        (&a.supports, &a.absorbers, &a.forces, &a.materials),
        (&b.supports, &b.absorbers, &b.forces, &b.materials)
    );
}

#[test]
fn vertical_natural_frequency_on_the_mounts() {
    let bare = paper_machine().without_absorbers();
    let model = Model::build(&bare).expect("the model assembles");
    let modes = complex_modes(&model, &ModeSettings::default()).unwrap();
    let x = modes
        .iter()
        .find(|m| model.names[m.dominant] == BODY_DOFS[0])
        .expect("a vertical mode");
    eprintln!(
        "paper: Ω1 = 18.79 Hz; rheodyn: {:.4} Hz (decay {:.4} 1/s)",
        x.f_hz(),
        x.decay()
    );
    assert!(
        (x.f_hz() - 18.79).abs() < 0.01,
        "vertical mode at {} Hz",
        x.f_hz()
    );
}

#[test]
fn levels_without_and_with_absorbers_tuned_to_50_hz() {
    let case = paper_machine();
    let bare50 = level(&case.without_absorbers(), 50.0);
    let (l48, l50, l5125) = (level(&case, 48.0), level(&case, 50.0), level(&case, 51.25));
    eprintln!("paper: 45.5 dB bare at 50 Hz; rheodyn {bare50:.2} dB");
    eprintln!("paper: tuned 50 Hz: 37.5 dB at 48 Hz, 42.5 dB at 51.25 Hz; rheodyn {l48:.2}, {l5125:.2} dB; at 50 Hz {l50:.2} dB");
    assert!((bare50 - 45.5).abs() < 1.0, "bare level at 50 Hz {bare50}");
    assert!((l48 - 37.5).abs() < 1.0, "level at 48 Hz {l48}");
    assert!((l5125 - 42.5).abs() < 1.0, "level at 51.25 Hz {l5125}");
    // at the tuning the paws practically stand still: 40 dB (100×) below the bare level
    assert!(l50 < bare50 - 40.0, "level at 50 Hz {l50} vs bare {bare50}");
}

#[test]
fn absorbers_tuned_to_51_5_hz_keep_the_band_below_40_db() {
    let case = paper_machine().retuned(51.5);
    let m = Model::build(&case).expect("the model assembles");
    let b = band_maximum(&m, 48.0, 51.25, 1, &TuneSettings::default());
    eprintln!(
        "paper: tuned 51.5 Hz, at most 40 dB over 48–51.25 Hz; rheodyn {:.2} dB at {:.3} Hz",
        b.level_db, b.f_hz
    );
    assert!(b.level_db <= 40.0, "{b:?}");
}

#[test]
fn optimal_tuning_for_the_operating_band() {
    let case = paper_machine();
    let r = tune(
        &case,
        (48.0, 51.25),
        (47.0, 54.0),
        1,
        &TuneSettings::default(),
    )
    .expect("tune");
    eprintln!(
        "paper: optimum 50.6–50.7 Hz; rheodyn {:.3} Hz, max level {:.2} dB",
        r.optimum_hz, r.optimum.level_db
    );
    // minimax: at the optimum the two band edges are (nearly) equal and no tuning on the
    // curve is better
    let l_lo = level(&case.retuned(r.optimum_hz), 48.0);
    let l_hi = level(&case.retuned(r.optimum_hz), 51.25);
    assert!((l_lo - l_hi).abs() < 0.05, "edges {l_lo} vs {l_hi}");
    assert!(r.curve.iter().all(|c| c.1 >= r.optimum.level_db - 1e-9));
    assert!(
        (r.optimum_hz - 50.65).abs() < 0.5,
        "optimum {} Hz",
        r.optimum_hz
    );
    assert!(r.optimum.level_db < 40.0);
}

#[test]
fn two_mass_absorbers_compared_with_one_mass_absorbers() {
    let s = TuneSettings::default();
    let one = tune(&paper_machine(), (48.0, 51.25), (47.0, 54.0), 1, &s).expect("tune");
    let tm = two_mass_absorber();
    let rf = tm.reference_tuning_hz().unwrap();
    let two = tune(&tm, (48.0, 51.25), (rf * 0.93, rf * 1.08), 1, &s).expect("tune");
    let bare = paper_machine().without_absorbers();
    let bare_max = band_maximum(
        &Model::build(&bare).expect("the model assembles"),
        48.0,
        51.25,
        1,
        &s,
    )
    .level_db;
    eprintln!(
        "bare max {bare_max:.2} dB; one-mass optimum {:.3} Hz -> {:.2} dB (−{:.2} dB); two-mass optimum {:.3} Hz -> {:.2} dB (−{:.2} dB)",
        one.optimum_hz, one.optimum.level_db, bare_max - one.optimum.level_db, two.optimum_hz, two.optimum.level_db, bare_max - two.optimum.level_db
    );
    // both reduce the band maximum substantially; the chain is supported end to end
    assert!(one.optimum.level_db < bare_max - 5.0 && two.optimum.level_db < bare_max - 5.0);
}
