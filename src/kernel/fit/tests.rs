use super::*;

fn sheet_of(k: &RelaxationKernel, hz: &[f64]) -> Datasheet {
    let w = |h: f64| 2.0 * std::f64::consts::PI * h;
    Datasheet {
        hz: hz.to_vec(),
        loss_factor: Some(hz.iter().map(|&h| k.loss_factor(w(h))).collect()),
        dynamic_to_static: Some(hz.iter().map(|&h| k.dynamic_to_static(w(h))).collect()),
    }
}

/// `η` of a kernel's terms by the closed form `F = Σ A Γ(α) (β − iω)^{−α}` (`A/(β − iω)`
/// for a Maxwell term).
fn eta_of(k: &RelaxationKernel, hz: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * hz;
    let f: Complex64 = k
        .terms()
        .iter()
        .map(|t| {
            if t.alpha == 1.0 {
                t.a / Complex64::new(t.beta, -w)
            } else {
                t.a * gamma(t.alpha) * Complex64::new(t.beta, -w).powf(-t.alpha)
            }
        })
        .sum();
    f.im / (1.0 - f.re)
}

#[test]
fn a_flat_loss_factor_is_fitted_over_its_range_clear_of_the_bound() {
    for eta in [0.03, 0.1, 0.25] {
        let sheet = Datasheet {
            hz: vec![10.0, 20.0, 30.0],
            loss_factor: Some(vec![eta; 3]),
            dynamic_to_static: None,
        };
        let fit = fit_datasheet(&sheet, DEFAULT_MAX_INSTANT_TO_STATIC).unwrap();
        for k in 0..=30 {
            let hz = 10.0 * 3f64.powf(f64::from(k) / 30.0);
            let e = eta_of(&fit.kernel, hz);
            assert!(
                (e / eta - 1.0).abs() <= TARGET_MISFIT,
                "η = {eta}: {e} at {hz} Hz"
            );
        }
        assert!(fit.range_misfit <= TARGET_MISFIT && fit.worst_misfit <= fit.range_misfit);
        let r = fit.instant_to_static();
        assert!(
            r < BOUND_MARGIN * DEFAULT_MAX_INSTANT_TO_STATIC,
            "η = {eta}: c0/static {r}"
        );
        assert!(fit.assumption.is_none());
    }
}

#[test]
fn every_point_of_the_parametrisations_is_admissible_within_the_bound() {
    // a deterministic spread of points, far out included
    let mut x = 0.123_f64;
    let mut next = || {
        x = (x * 3.7 + 0.31).fract();
        60.0 * (x - 0.5)
    };
    for b in [1.05, 2.0, 5.0, 100.0] {
        let max = 1.0 - 1.0 / b;
        for family in [
            Family::Fractional,
            Family::Maxwell(1),
            Family::Maxwell(3),
            Family::Maxwell(6),
        ] {
            let n = match family {
                Family::Fractional => 3,
                Family::Maxwell(n) => 2 * n,
            };
            for _ in 0..200 {
                let p: Vec<f64> = (0..n).map(|_| next()).collect();
                let terms = family.terms(&p, max);
                let total: f64 = terms.iter().map(|t| t.integral).sum();
                assert!(total <= max * (1.0 + 1e-12), "{family:?} {p:?}: ∫R {total}");
                for t in &terms {
                    assert!(t.alpha > 0.0 && t.alpha <= 1.0 && t.beta > 0.0);
                    assert!(t.integral >= 0.0);
                }
            }
        }
    }
}

#[test]
fn a_single_frequency_needs_the_loss_factor_and_a_bound_above_one() {
    let ratio_only = Datasheet {
        hz: vec![10.0],
        loss_factor: None,
        dynamic_to_static: Some(vec![1.3]),
    };
    assert_eq!(
        fit_datasheet(&ratio_only, 5.0),
        Err(FitError::SingleFrequencyNeedsLossFactor)
    );
    let sheet = Datasheet {
        hz: vec![10.0],
        loss_factor: Some(vec![0.1]),
        dynamic_to_static: None,
    };
    for b in [1.0, 0.5, f64::NAN, f64::INFINITY] {
        assert!(matches!(fit_datasheet(&sheet, b), Err(FitError::Bound(_))));
    }
    let fit = fit_datasheet(&sheet, 5.0).unwrap();
    assert_eq!(
        fit.assumption,
        Some(Assumption::ConstantLossFactor {
            hz: 10.0,
            decades: SINGLE_FREQUENCY_DECADES
        })
    );
    // held over the assumed decade either side, to the misfit it reports
    for k in -4..=4 {
        let hz = 10.0 * 10f64.powf(f64::from(k) / 4.0);
        let e = eta_of(&fit.kernel, hz);
        assert!(
            (e / 0.1 - 1.0).abs() <= fit.range_misfit + 1e-9,
            "{e} at {hz} Hz"
        );
    }
}

#[test]
fn recovers_a_known_kernel_from_its_own_datasheet() {
    // admissible kernels (∫R = 0.22 and 0.54), one slow and one fast against the data
    for truth in [
        RelaxationKernel::single(0.05, 0.25, 0.5).unwrap(),
        RelaxationKernel::single(5.0, 0.6, 80.0).unwrap(),
    ] {
        let sheet = sheet_of(&truth, &[5.0, 10.0, 20.0, 50.0, 100.0, 200.0]);
        let fit = fit_datasheet(&sheet, DEFAULT_MAX_INSTANT_TO_STATIC)
            .expect("data from an admissible kernel fits");
        assert!(fit.worst_misfit < 1e-6, "{fit:?}");
        let (t, t0) = (fit.kernel.terms(), truth.terms()[0]);
        assert_eq!(t.len(), 1, "one term gives the data back: {fit:?}");
        let (a, alpha, beta) = (t[0].a, t[0].alpha, t[0].beta);
        let (a0, al0, b0) = (t0.a, t0.alpha, t0.beta);
        assert!((alpha - al0).abs() < 1e-3 * al0, "{alpha} vs {al0}");
        assert!((beta / b0 - 1.0).abs() < 1e-2, "{beta} vs {b0}");
        assert!((a / a0 - 1.0).abs() < 1e-2, "{a} vs {a0}");
        // and the fit reproduces the data within the misfit it reports
        for p in &fit.points {
            assert!(p.misfit() <= fit.worst_misfit);
        }
    }
}

#[test]
fn refuses_data_no_kernel_reproduces() {
    // a loss factor that falls and rises again by a factor 50 cannot come from one
    // Rzhanitsyn–Koltunov kernel (its loss factor has a single maximum)
    let sheet = Datasheet {
        hz: vec![10.0, 50.0, 100.0],
        loss_factor: Some(vec![0.5, 0.01, 0.5]),
        dynamic_to_static: None,
    };
    match fit_datasheet(&sheet, DEFAULT_MAX_INSTANT_TO_STATIC) {
        Err(FitError::Misfit { worst, .. }) => assert!(worst > MAX_MISFIT),
        Ok(f) => panic!("must be refused, got {f:?}"),
        Err(e) => panic!("refused for the wrong reason: {e}"),
    }
    // a dynamic stiffness below the static one: |1 − F| ≥ 1 − ∫R for this kernel
    let sheet = Datasheet {
        hz: vec![10.0, 50.0, 100.0],
        loss_factor: None,
        dynamic_to_static: Some(vec![0.5, 0.6, 0.7]),
    };
    assert!(fit_datasheet(&sheet, DEFAULT_MAX_INSTANT_TO_STATIC).is_err());
}
