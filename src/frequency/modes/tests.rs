//! The mode tracking against the dense method, the root check's bound, and the modes a
//! model keeps.

use super::*;
use crate::frequency::arrow::tests::many_absorbers;

#[test]
fn the_arrow_tracking_finds_the_modes_of_the_dense_tracking() {
    // 50 more absorbers (one- and two-stage, oblique, some viscous): 77 coordinates
    let model = many_absorbers(50, false);
    let s = ModeSettings::default();
    let arrow = complex_modes(&model, &s).expect("arrow modes");
    let dense = complex_modes_dense(&model, &s).expect("dense modes");
    assert_eq!(arrow.len(), model.dim());
    assert_eq!(arrow.len(), dense.len());
    for (i, (a, d)) in arrow.iter().zip(&dense).enumerate() {
        let scale = d.omega.norm().max(1.0);
        assert!(
            (a.omega - d.omega).norm() <= 1e-10 * scale,
            "mode {i}: {} vs {}",
            a.omega,
            d.omega
        );
        assert!((&a.shape - &d.shape).norm() <= 1e-8, "mode {i} shape");
        assert_eq!(a.dominant, d.dominant, "mode {i}");
    }
}

#[test]
fn the_default_modes_are_searched_once_per_model_and_kept() {
    let model = many_absorbers(10, false);
    let n = model.dim();
    let s = ModeSettings::default();
    let mut calls = 0;
    let first = complex_modes_observed(&model, &s, &mut |_, _| calls += 1).expect("modes");
    assert_eq!(
        calls,
        n + 1,
        "a search: a call before each mode and one at the end"
    );
    let mut again = Vec::new();
    let kept = complex_modes_observed(&model, &s, &mut |d, t| again.push((d, t))).expect("modes");
    assert_eq!(again, vec![(n, n)], "no search the second time");
    for (a, b) in first.iter().zip(&kept) {
        assert_eq!(
            (a.omega, &a.shape, a.dominant),
            (b.omega, &b.shape, b.dominant)
        );
    }
    // a clone keeps them; other settings search again
    let mut cloned = 0;
    complex_modes_observed(&model.clone(), &s, &mut |_, _| cloned += 1).expect("modes");
    assert_eq!(cloned, 1);
    let other = ModeSettings { min_mac: 0.8, ..s };
    let mut searched = 0;
    complex_modes_observed(&model, &other, &mut |_, _| searched += 1).expect("modes");
    assert_eq!(searched, n + 1);
    // the kept elastic modes are the eigenproblem's
    let (f, v) = model.elastic_modes();
    let (f0, v0) = model.elastic_modes_with(&model.stiffness);
    assert_eq!((f, v), (f0, v0));
}

#[test]
fn the_root_check_bounds_the_singular_value_ratio_and_rejects_a_wrong_root() {
    let model = many_absorbers(10, false);
    let modes = complex_modes(&model, &ModeSettings::default()).expect("modes");
    for m in modes.iter().filter(|m| m.omega.norm() > 0.0) {
        let exact = residual(&model, m.omega);
        let bound = root_residual(&model, m.omega, &m.shape);
        assert!(
            bound >= exact && bound < 1e-10,
            "{}: {bound:e} vs {exact:e}",
            m.omega
        );
        // 1e-4 off the root (far more than Newton's error), with the root's own shape:
        // σ_min/σ_max is no longer small, and neither is the bound
        let off = m.omega * (1.0 + 1e-4);
        let exact = residual(&model, off);
        let bound = root_residual(&model, off, &m.shape);
        assert!(exact > 1e-10, "{}: {exact:e}", m.omega);
        assert!(bound >= exact, "{}: {bound:e} vs {exact:e}", m.omega);
    }
}
