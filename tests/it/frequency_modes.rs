//! Complex natural frequencies against independent solves.

use crate::common;

use common::catalogue::{paper_machine, RkParams, Sdof};
use num_complex::Complex64;
use rheodyn::frequency::{complex_modes, solve_response, ModeSettings};
use rheodyn::model::Model;

/// The root of `m ω² = c0 (1 − F(ω)) − iωd` from mpmath's Newton iteration at 30 digits
/// (`tests/reference/kernel_fourier_mpmath.py`).
fn sdof_root(s: &Sdof) -> Complex64 {
    common::kernel_image::sdof_root(s.mass, s.stiffness, s.damping, s.kernel)
}

#[test]
fn single_degree_of_freedom_root_matches_an_independent_solve() {
    for s in [
        Sdof::reference(),
        Sdof {
            damping: 500.0,
            kernel: Some(RkParams {
                a: 0.1,
                alpha: 0.7,
                beta: 2.0,
            }),
            ..Sdof::reference()
        },
        Sdof {
            kernel: Some(RkParams {
                a: 2.0,
                alpha: 1.0,
                beta: 4.0,
            }),
            ..Sdof::reference()
        },
    ] {
        let model = Model::build(&s.case()).expect("the model assembles");
        let modes = complex_modes(&model, &ModeSettings::default()).expect("modes");
        assert_eq!(modes.len(), 1);
        let expect = sdof_root(&s);
        assert!(
            (modes[0].omega - expect).norm() < 1e-12 * expect.norm(),
            "{} vs {expect}",
            modes[0].omega
        );
        assert!(
            modes[0].omega.im < 0.0,
            "a hereditary mode must decay: {}",
            modes[0].omega
        );
        assert!(modes[0].residual < 1e-10);
    }
}

#[test]
fn vanishing_memory_gives_the_elastic_eigenvalues() {
    let base = paper_machine();
    let sets: Vec<String> = base
        .materials()
        .iter()
        .filter_map(|m| match *m.kernel.terms() {
            [t] => Some(format!("materials.{}.A={:?}", m.name, t.a * 1e-9)),
            _ => None,
        })
        .collect();
    let case = common::catalogue::with_set(&base, &sets);
    let model = Model::build(&case).expect("the model assembles");
    let (elastic, _) = model.elastic_modes();
    let modes = complex_modes(&model, &ModeSettings::default()).expect("modes");
    // one root per elastic mode: a lost or extra root is a failure, not hidden by a zip
    assert_eq!(
        modes.len(),
        elastic.len(),
        "{modes:?} vs elastic {elastic:?}"
    );
    for (m, f) in modes.iter().zip(&elastic) {
        assert!(
            (m.f_hz() - f).abs() < 1e-7 * f,
            "A→0: {} Hz vs elastic {f} Hz",
            m.f_hz()
        );
        assert!(m.decay().abs() < 1e-6 * m.omega.norm());
    }
}

#[test]
fn paper_machine_modes_are_distinct_roots_with_tiny_residuals() {
    let model = Model::build(&paper_machine()).expect("the model assembles");
    let modes = complex_modes(&model, &ModeSettings::default()).expect("modes");
    assert_eq!(modes.len(), model.dim());
    for (i, m) in modes.iter().enumerate() {
        assert!(m.residual < 1e-10, "mode {i}: residual {}", m.residual);
        assert!(
            m.omega.im < 0.0 && m.omega.re > 0.0,
            "mode {i}: {}",
            m.omega
        );
        for (j, o) in modes.iter().enumerate().skip(i + 1) {
            assert!(
                (m.omega - o.omega).norm() > 1e-6 * m.omega.norm(),
                "modes {i} and {j} coincide"
            );
        }
    }
}

#[test]
fn damping_ratio_of_an_isolated_mode_matches_the_half_power_bandwidth() {
    let s = Sdof {
        kernel: Some(RkParams {
            a: 0.01,
            alpha: 0.1,
            beta: 0.05,
        }),
        ..Sdof::reference()
    };
    let model = Model::build(&s.case()).expect("the model assembles");
    let mode = &complex_modes(&model, &ModeSettings::default()).expect("modes")[0];
    let fr = mode.f_hz();
    // fine response grid around the resonance; half-power points by linear interpolation
    let freqs: Vec<f64> = (0..20001)
        .map(|i| fr * (0.9 + 0.2 * i as f64 / 20000.0))
        .collect();
    let amp: Vec<f64> = solve_response(&model, &freqs, 1)
        .iter()
        .map(|q| q[0].norm())
        .collect();
    let (ip, peak) = amp
        .iter()
        .enumerate()
        .fold((0, 0.0), |b, (i, a)| if *a > b.1 { (i, *a) } else { b });
    let half = peak / 2f64.sqrt();
    let cross = |range: Box<dyn Iterator<Item = usize>>| -> f64 {
        for i in range {
            let (a0, a1) = (amp[i], amp[i + 1]);
            if (a0 - half) * (a1 - half) <= 0.0 {
                return freqs[i] + (half - a0) / (a1 - a0) * (freqs[i + 1] - freqs[i]);
            }
        }
        panic!("no half-power crossing");
    };
    let f1 = cross(Box::new((0..ip).rev()));
    let f2 = cross(Box::new(ip..freqs.len() - 1));
    let zeta_bw = (f2 - f1) / (2.0 * freqs[ip]);
    let zeta = mode.damping_ratio();
    assert!(
        (zeta_bw - zeta).abs() < 0.02 * zeta,
        "half-power ζ = {zeta_bw:.6e}, root ζ = {zeta:.6e}"
    );
}

#[test]
fn unsupported_directions_give_rigid_body_modes_at_zero() {
    // paws with vertical springs only: y, z and rx are free (three rigid-body modes)
    let text = common::catalogue::PAPER_MACHINE.replace(
        "stiffness = [1.2951e6, 6.0e5, 6.0e5]",
        "stiffness = [1.2951e6, 0.0, 0.0]",
    );
    let case = common::catalogue::case_from("vertical_only.toml", &text);
    let model = Model::build(&case).expect("the model assembles");
    let modes = complex_modes(&model, &ModeSettings::default()).expect("modes");
    assert_eq!(modes.len(), model.dim());
    let rigid: Vec<_> = modes.iter().filter(|m| m.omega.norm() == 0.0).collect();
    assert_eq!(
        rigid.len(),
        3,
        "rigid modes: {:?}",
        modes.iter().map(|m| m.f_hz()).collect::<Vec<_>>()
    );
    for m in &modes {
        assert!(
            m.residual < 1e-10,
            "{} Hz: residual {}",
            m.f_hz(),
            m.residual
        );
    }
    // the elastic ones are those of the vertically supported body: all decaying
    assert!(modes
        .iter()
        .filter(|m| m.omega.norm() > 0.0)
        .all(|m| m.omega.im < 0.0));
}

#[test]
fn symmetric_machine_with_repeated_roots_is_followed_without_duplicates() {
    // square paw layout and equal lateral stiffness: the y and z modes coincide
    let text = common::catalogue::PAPER_MACHINE
        .replace(
            "inertia = [26.0, 26.0, 14.6]",
            "inertia = [26.0, 20.0, 20.0]",
        )
        .replace("0.2, 0.35]", "0.3, 0.3]")
        .replace("-0.2, 0.35]", "-0.3, 0.3]")
        .replace("0.2, -0.35]", "0.3, -0.3]")
        .replace("-0.2, -0.35]", "-0.3, -0.3]");
    let case = common::catalogue::case_from("square.toml", &text);
    let model = Model::build(&case).expect("the model assembles");
    let (elastic, _) = model.elastic_modes();
    let repeated = elastic
        .windows(2)
        .any(|w| (w[1] - w[0]).abs() < 1e-9 * w[1]);
    let modes =
        complex_modes(&model, &ModeSettings::default()).expect("modes of a symmetric machine");
    assert_eq!(modes.len(), model.dim());
    for m in &modes {
        assert!(
            m.residual < 1e-10,
            "{} Hz: residual {}",
            m.f_hz(),
            m.residual
        );
    }
    eprintln!(
        "repeated elastic frequencies present: {repeated}; roots {:?}",
        modes.iter().map(|m| m.f_hz()).collect::<Vec<_>>()
    );
    assert!(
        repeated,
        "the square layout must produce repeated elastic frequencies"
    );
    // a repeated root is reported once per mode, with independent shapes
    for (i, a) in modes.iter().enumerate() {
        for b in modes.iter().skip(i + 1) {
            if (a.omega - b.omega).norm() < 1e-9 * a.omega.norm() {
                let m = rheodyn::frequency::mac(&a.shape, &b.shape);
                assert!(
                    m < 0.5,
                    "two roots at {} Hz with parallel shapes (MAC {m})",
                    a.f_hz()
                );
            }
        }
    }
}
