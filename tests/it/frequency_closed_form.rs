//! Frequency-domain response against closed forms derived by hand, with the kernel image
//! `F(ω)` from mpmath (`tests/reference/kernel_fourier_mpmath.py`), never from rheodyn's
//! `RelaxationKernel::fourier`. The tolerances are round-off: a 1- or 2-coordinate complex
//! solve with the condition of the system near resonance (≲ 1e3 here) on a kernel image that
//! rheodyn evaluates to a few ulp.

use crate::common;

use common::catalogue::{RkParams, Sdof, TwoMass};
use common::kernel_image::fourier;
use num_complex::Complex64;
use rheodyn::frequency::{solve_response, ResponseTable};
use rheodyn::model::Model;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// The reference oscillator with viscous damping 300 N s/m and a stiffer-memory kernel
/// (A = 0.1, α = 0.7, β = 2: in the mpmath table).
fn damped_sdof() -> Sdof {
    Sdof {
        damping: 300.0,
        kernel: Some(RkParams {
            a: 0.1,
            alpha: 0.7,
            beta: 2.0,
        }),
        ..Sdof::reference()
    }
}

#[test]
fn single_degree_of_freedom_matches_its_closed_form() {
    for sdof in [
        Sdof {
            kernel: None,
            ..Sdof::reference()
        },
        Sdof::reference(),
        damped_sdof(),
        Sdof {
            kernel: Some(RkParams {
                a: 1.0,
                alpha: 1.0,
                beta: 4.0,
            }),
            ..Sdof::reference()
        },
    ] {
        let case = sdof.case();
        let model = Model::build(&case).expect("the model assembles");
        let freqs: Vec<f64> = (0..200).map(|i| 0.1 + 0.05 * i as f64).collect();
        let q = solve_response(&model, &freqs, 1);
        for (f, qi) in freqs.iter().zip(&q) {
            let x = sdof.amplitude(*f);
            assert!(
                (qi[0] - x).norm() <= 1e-12 * x.norm(),
                "{f} Hz: rheodyn {} vs closed form {x} ({sdof:?})",
                qi[0]
            );
        }
        // the table's level column: 20 log10(ω² |X| / √2 / 1e-6) by default (ISO 1683, rms)
        let table = ResponseTable::new(&model, &freqs, &q, 1);
        let lv = table.column("mass.x.level_db").expect("level column");
        for (i, f) in freqs.iter().enumerate() {
            let w = TWO_PI * f;
            let expect = 20.0
                * (w * w * sdof.amplitude(*f).norm() / std::f64::consts::SQRT_2 / 1e-6).log10();
            assert!(
                (lv[i] - expect).abs() < 1e-10,
                "level at {f} Hz: {} vs {expect}",
                lv[i]
            );
        }
    }
}

/// `[[k1' + k2' − ω²m1, −k2'], [−k2', k2' − ω²m2]] X = [F i, 0]` with `k' = k(1 − F(ω)) − iωd`
/// at `ω = 2π f_hz`, `k2` from the tuning rule `m2 ω_t² = k2 Re[1 − F2(ω_t)]`.
fn two_mass_closed_form(t: &TwoMass, f_hz: f64) -> (Complex64, Complex64) {
    let w = TWO_PI * f_hz;
    let f2 = fourier(t.kernel2, f_hz);
    let wt = TWO_PI * t.tuned_hz;
    let k2 = t.m2 * wt * wt / (1.0 - fourier(t.kernel2, t.tuned_hz)).re;
    let k1p = t.k1 * (1.0 - fourier(t.kernel1, f_hz));
    let k2p = k2 * (1.0 - f2) - Complex64::i() * w * t.damping2;
    let det = (k1p + k2p - w * w * t.m1) * (k2p - w * w * t.m2) - k2p * k2p;
    let f = Complex64::i() * t.force;
    (f * (k2p - w * w * t.m2) / det, f * k2p / det)
}

#[test]
fn two_mass_absorber_matches_its_closed_form() {
    let hereditary = TwoMass {
        kernel1: Some(RkParams {
            a: 0.01,
            alpha: 0.1,
            beta: 0.05,
        }),
        kernel2: Some(RkParams {
            a: 0.001,
            alpha: 0.05,
            beta: 0.025,
        }),
        damping2: 2.0,
        ..TwoMass::classic()
    };
    for t in [TwoMass::classic(), hereditary] {
        let case = t.case();
        let model = Model::build(&case).expect("the model assembles");
        let freqs: Vec<f64> = (0..300).map(|i| 2.0 + 0.1 * i as f64).collect();
        let q = solve_response(&model, &freqs, 1);
        for (f, qi) in freqs.iter().zip(&q) {
            let (x1, x2) = two_mass_closed_form(&t, *f);
            let scale = x1.norm().max(x2.norm());
            assert!(
                (qi[0] - x1).norm() <= 1e-11 * scale && (qi[1] - x2).norm() <= 1e-11 * scale,
                "{f} Hz: ({}, {}) vs ({x1}, {x2})",
                qi[0],
                qi[1]
            );
        }
    }
}

#[test]
fn an_undamped_elastic_absorber_holds_its_attachment_point_still_at_the_tuned_frequency() {
    let t = TwoMass::classic();
    let model = Model::build(&t.case()).expect("the model assembles");
    let q = solve_response(&model, &[t.tuned_hz, t.tuned_hz * 1.05], 1);
    // at tuning the main mass stands still and the absorber force balances the load:
    // k2 X2 = −F (so |X2| = F / k2)
    let k2 = t.m2 * (TWO_PI * t.tuned_hz).powi(2);
    assert!(
        q[0][0].norm() < 1e-12 * q[1][0].norm(),
        "main mass at tuning {} vs off-tuning {}",
        q[0][0].norm(),
        q[1][0].norm()
    );
    assert!((q[0][1].norm() - t.force / k2).abs() < 1e-12 * t.force / k2);
}

/// The unbalance's sense of rotation (SPEC §1): `U Ω² [cos(Φ+ν) e₁ + sin(Φ+ν) e₂]`,
/// `e₂ = axis × e₁`. On a body free in x and y only, with equal elastic springs `k` in x and y at
/// G and the rotor along z with reference x (e₁ = x, e₂ = z × x = y), the complex amplitudes
/// (e^{−iωt}: cos ↔ 1, sin ↔ i) are by hand `X = U Ω² / (k − m ω²)` and `Y = i X`: y lags x by a
/// quarter turn, the force turns from +x to +y. The rotor axis reversed (−z) turns it the other
/// way, `Y = −i X`. Round-off only: 1e−13 relative.
#[test]
fn unbalance_turns_from_e1_towards_axis_cross_e1() {
    let (m, k, u, f_rot) = (100.0, 1e5, 0.01, 3.0);
    for (axis, sense) in [("\"z\"", 1.0), ("[0.0, 0.0, -1.0]", -1.0)] {
        let text = format!(
            "[body]\nmass = {m:e}\ninertia = [1.0, 1.0, 1.0]\ndofs = [\"x\", \"y\"]\n\
             [[support]]\nat = [0.0, 0.0, 0.0]\nstiffness = [{k:e}, {k:e}, 0.0]\n\
             [[force]]\nname = \"rotor\"\nkind = \"unbalance\"\nat = [0.0, 0.0, 0.0]\naxis = {axis}\nmass_radius = {u:e}\nreference = \"x\"\n\
             [rotor]\nspeed_hz = {f_rot:e}\n[[observe]]\nname = \"g\"\nat = [0.0, 0.0, 0.0]\n"
        );
        let case = common::catalogue::case_from("unbalance.toml", &text);
        let model = Model::build(&case).expect("the model assembles");
        for f in [1.0, 3.0, 7.5] {
            let w = TWO_PI * f;
            let x = Complex64::new(u * w * w / (k - m * w * w), 0.0);
            let y = Complex64::i() * sense * x;
            let q = &solve_response(&model, &[f], 1)[0];
            assert!(
                (q[0] - x).norm() <= 1e-13 * x.norm() && (q[1] - y).norm() <= 1e-13 * x.norm(),
                "axis {axis} at {f} Hz: ({}, {}) against ({x}, {y})",
                q[0],
                q[1]
            );
        }
    }
}

/// A load's phase (SPEC §2): `F sin(Φ + ν)` has the complex amplitude `F i e^{−iν}`, an
/// unbalance `U Ω² [cos(Φ+ν) e₁ + sin(Φ+ν) e₂]` has `U Ω² e^{−iν} (e₁ + i e₂)`. By hand on the
/// body free in x and y with equal springs (as above), ν = 30°: `X = F i e^{−iν} / (k − m ω²)`
/// for a harmonic load along x, and `X = U Ω² e^{−iν} / (k − m ω²)`, `Y = i X` for the
/// unbalance. Round-off only: 1e−13 relative.
#[test]
fn load_phase_enters_as_e_to_the_minus_i_nu() {
    let (m, k, f_rot) = (100.0, 1e5, 3.0);
    let nu = 30f64.to_radians();
    let e = Complex64::from_polar(1.0, -nu);
    let body = format!(
        "[body]\nmass = {m:e}\ninertia = [1.0, 1.0, 1.0]\ndofs = [\"x\", \"y\"]\n\
         [[support]]\nat = [0.0, 0.0, 0.0]\nstiffness = [{k:e}, {k:e}, 0.0]\n\
         [rotor]\nspeed_hz = {f_rot:e}\n[[observe]]\nname = \"g\"\nat = [0.0, 0.0, 0.0]\n"
    );
    let harmonic = "[[force]]\nname = \"h\"\nkind = \"harmonic\"\nat = [0.0, 0.0, 0.0]\ndirection = \"x\"\namplitude = 7.0\nphase_deg = 30.0\n";
    let unbalance = "[[force]]\nname = \"u\"\nkind = \"unbalance\"\nat = [0.0, 0.0, 0.0]\naxis = \"z\"\nmass_radius = 0.01\nreference = \"x\"\nphase_deg = 30.0\n";
    for f in [1.0, 7.5] {
        let w = TWO_PI * f;
        let d = k - m * w * w;
        for (load, x, y) in [
            (
                harmonic,
                Complex64::i() * e * 7.0 / d,
                Complex64::new(0.0, 0.0),
            ),
            (
                unbalance,
                e * 0.01 * w * w / d,
                Complex64::i() * e * 0.01 * w * w / d,
            ),
        ] {
            let case = common::catalogue::case_from("phase.toml", &format!("{body}{load}"));
            let model = Model::build(&case).expect("the model assembles");
            let q = &solve_response(&model, &[f], 1)[0];
            assert!(
                (q[0] - x).norm() <= 1e-13 * x.norm() && (q[1] - y).norm() <= 1e-13 * x.norm(),
                "{load} at {f} Hz: ({}, {}) against ({x}, {y})",
                q[0],
                q[1]
            );
        }
    }
}

/// `D_t(ω)`, `∂D_t/∂ω` and the memory part of a damped hereditary oscillator, written out by
/// hand at the homotopy parameters t = 1 (the model), 0.5 and 0 (elastic) used by the natural
/// frequencies: `D_t = c0 − t iωd − ω²m − t F c0`, `∂D_t/∂ω = −t i d − 2ωm − t F' c0` with
/// `F' = iα F / (β − iω)` (the derivative of `A Γ(α) (β − iω)^{−α}`) and F from mpmath.
/// Tolerance: each entry is a sum of four terms computed to a few ulp (rheodyn's F to a few
/// ulp of the mpmath value), so 1e−13 of the sum of the terms' sizes; a changed operator or a
/// dropped t moves an entry by about its smallest term, ≥ 1e−3 of that sum here.
#[test]
fn dynamic_stiffness_its_derivative_and_memory_part_by_hand() {
    use nalgebra::DMatrix;
    use rheodyn::frequency::{dynamic_stiffness, dynamic_stiffness_derivative};
    use rheodyn::frequency::{
        dynamic_stiffness_at, dynamic_stiffness_derivative_at, dynamic_stiffness_into,
        memory_stiffness,
    };
    let sdof = damped_sdof();
    let k = sdof.kernel.expect("hereditary");
    let model = Model::build(&sdof.case()).expect("the model assembles");
    let (m, c0, d) = (sdof.mass, sdof.stiffness, sdof.damping);
    let i = Complex64::i();
    let check = |what: &str, got: Complex64, want: Complex64, scale: f64| {
        assert!(
            (got - want).norm() <= 1e-13 * scale,
            "{what}: rheodyn {got} vs by hand {want}"
        );
    };
    // 0.1, 1.95 and 10.05 Hz: below, near and above the 5 Hz resonance (table frequencies)
    for n in [0, 37, 199] {
        let f = 0.1 + 0.05 * n as f64;
        let w = TWO_PI * f;
        let fw = fourier(Some(k), f);
        let dfw = i * k.alpha * fw / Complex64::new(k.beta, -w);
        let wc = Complex64::new(w, 0.0);
        // the sizes of the terms of D and of ∂D/∂ω
        let scale = c0 + w * w * m + w * d + fw.norm() * c0;
        let scale_d = d + 2.0 * w * m + dfw.norm() * c0;
        let mut got = DMatrix::zeros(1, 1);
        for t in [1.0, 0.5, 0.0] {
            let want = c0 - i * t * w * d - w * w * m - t * fw * c0;
            dynamic_stiffness_at(&model, t, wc, &mut got);
            check(&format!("D_{t} at {f} Hz"), got[(0, 0)], want, scale);
            let want = -i * t * d - 2.0 * w * m - t * dfw * c0;
            dynamic_stiffness_derivative_at(&model, t, wc, &mut got);
            check(&format!("dD_{t}/dω at {f} Hz"), got[(0, 0)], want, scale_d);
        }
        let want = c0 * (1.0 - fw) - i * w * d - w * w * m;
        check("D", dynamic_stiffness(&model, wc)[(0, 0)], want, scale);
        dynamic_stiffness_into(&model, wc, &mut got);
        check("D (into)", got[(0, 0)], want, scale);
        let want = -i * d - 2.0 * w * m - dfw * c0;
        let got_d = dynamic_stiffness_derivative(&model, wc)[(0, 0)];
        check("dD/dω", got_d, want, scale_d);
        check(
            "memory part",
            memory_stiffness(&model, wc)[(0, 0)],
            fw * c0,
            c0,
        );
    }
}
