//! Datasheet inputs (SPEC §1, §5; issue 11): a material fitted to loss factors and
//! dynamic-to-static ratios, and springs given by `static_stiffness` or `dynamic_stiffness`
//! instead of the instantaneous `c0`. One loader test per rule (located diagnostics, as in
//! `case_errors.rs`), then the equivalences: a case written this way is the case written with
//! the equivalent `c0` and `A, α, β` (matrices and a response to 1e−9), and a fitted case
//! reproduces its datasheet within the misfit it reports.
//!
//! References are independent of the code under test: the closed form
//! `F(ω) = I (1 − iω/β)^{−α}`, `I = A Γ(α) β^{−α}`, evaluated here with tabulated Γ values.

use crate::common;

use common::case_edits::*;
use common::catalogue::PAPER_MACHINE;
use num_complex::Complex64;
use rheodyn::frequency::solve_response;
use rheodyn::model::{Case, Model};
use std::path::Path;

/// Γ(0.1), Γ(0.05), Γ(0.25) (tabulated).
const GAMMA_0_1: f64 = 9.513_507_698_668_732;
const GAMMA_0_05: f64 = 19.470_085_311_255_51;
const GAMMA_0_25: f64 = 3.625_609_908_221_908;

/// `1 − F(ω)` of `R = A e^{−βt} t^{α−1}` with `Γ(α)` given.
fn one_minus_f(a: f64, alpha: f64, beta: f64, gamma: f64, hz: f64) -> Complex64 {
    let i = a * gamma * beta.powf(-alpha);
    let w = 2.0 * std::f64::consts::PI * hz;
    1.0 - i * (Complex64::new(1.0, -w / beta)).powf(-alpha)
}

const PAW1: &str =
    "[[support]]\nname = \"paw1\"\nat = [-0.25, 0.2, 0.35]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]";
const PAW1_HEAD: &str = "[[support]]\nname = \"paw1\"\nat = [-0.25, 0.2, 0.35]";
const FIT: &str = "fit = { hz = [10.0, 50.0, 100.0], loss_factor = [0.02, 0.017, 0.015] }";

// ---- fit rules ----------------------------------------------------------------------------

#[test]
fn fit_and_parameters_both() {
    rejects(
        &[(
            MOUNT,
            &format!("[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nA = ‸0.01\n{FIT}"),
        )],
        "materials.mount.A",
        &["either `A`, `alpha`, `beta` or `fit", "not both"],
    );
}

#[test]
fn fit_needs_frequencies() {
    rejects(
        &[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nfit = ‸{ loss_factor = [0.02, 0.017, 0.015] }")],
        "materials.mount.fit.hz",
        &["missing", "`hz = [..]`"],
    );
    rejects(
        &[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nfit = { hz = ‸[10.0, -50.0, 100.0], loss_factor = [0.02, 0.017, 0.015] }")],
        "materials.mount.fit.hz",
        &["finite and > 0 Hz", "-50"],
    );
}

#[test]
fn fit_needs_a_list_per_frequency() {
    rejects(
        &[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nfit = ‸{ hz = [10.0, 50.0, 100.0] }")],
        "materials.mount.fit",
        &["`loss_factor = [..]` and/or `dynamic_to_static = [..]`"],
    );
    rejects(
        &[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nfit = { hz = [10.0, 50.0, 100.0], loss_factor = ‸[0.02, 0.017] }")],
        "materials.mount.fit.loss_factor",
        &["`loss_factor` has 2 values but `hz` has 3"],
    );
    rejects(
        &[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nfit = { hz = [10.0, 50.0, 100.0], dynamic_to_static = ‸[1.1, 0.0, 1.2] }")],
        "materials.mount.fit.dynamic_to_static",
        &["finite and > 0"],
    );
}

#[test]
fn fit_at_one_frequency_needs_its_loss_factor() {
    // issue 20: one frequency is enough (the loss factor is assumed constant over a decade
    // either side), but not without the loss factor
    rejects(
        &[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nfit = ‸{ hz = [10.0], dynamic_to_static = [1.3] }")],
        "materials.mount.fit.loss_factor",
        &["a single frequency needs its `loss_factor`", "constant over a decade"],
    );
    accepts(&[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nfit = { hz = [10.0], loss_factor = [0.1] }")]);
    rejects(
        &[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nfit = { hz = ‸[10.0, 50.0, 10.0], loss_factor = [0.02, 0.017, 0.015] }")],
        "materials.mount.fit.hz",
        &["distinct", "10 Hz is given twice"],
    );
    rejects(
        &[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nfit = { hz = ‸[], loss_factor = [] }")],
        "materials.mount.fit.hz",
        &["at least one datasheet frequency"],
    );
}

#[test]
fn max_instant_to_static_rules() {
    for bad in ["1.0", "0.5", "nan", "inf"] {
        rejects(
            &[(MOUNT, &format!("[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\n{FIT}\nmax_instant_to_static = ‸{bad}"))],
            "materials.mount.max_instant_to_static",
            &["finite and > 1"],
        );
    }
    // a given kernel is checked against it: the mount's c0/static is 1/(1 − 0.128364) = 1.1473
    rejects(
        &[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nA = 0.01\nalpha = 0.1\nbeta = 0.05\nmax_instant_to_static = ‸1.1")],
        "materials.mount.max_instant_to_static",
        &["c0/static = 1/(1 − ∫R) = 1.14727", "exceeds max_instant_to_static = 1.1"],
    );
    accepts(&[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nA = 0.01\nalpha = 0.1\nbeta = 0.05\nmax_instant_to_static = 1.2")]);
    // an elastic material has none
    rejects(
        &[(
            MOUNT,
            "[materials.mount]\nkernel = \"elastic\"\nmax_instant_to_static = ‸2.0",
        )],
        "materials.mount.max_instant_to_static",
        &["an elastic material has c0/static = 1"],
    );
}

#[test]
fn fit_of_an_elastic_material() {
    rejects(
        &[(
            MOUNT,
            &format!(
                "[materials.mount]\nkernel = \"elastic\"\nfit = ‸{}",
                &FIT[6..]
            ),
        )],
        "materials.mount.fit",
        &["elastic material has nothing to fit"],
    );
}

#[test]
fn fit_refused_when_no_kernel_reproduces_the_data() {
    // a loss factor that falls and rises again by a factor 50: one Rzhanitsyn–Koltunov kernel
    // has a single maximum of its loss factor
    let d = rejects(
        &[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nfit = ‸{ hz = [10.0, 50.0, 100.0], loss_factor = [0.5, 0.01, 0.5] }")],
        "materials.mount.fit",
        &["no admissible Rzhanitsyn–Koltunov kernel", "to 5 %", "misses loss_factor", "the best (", "c0/static", "max_instant_to_static = 5"],
    );
    // the misfit is stated, and it is above 5 %
    let pct: f64 = d
        .message
        .split(" by ")
        .nth(1)
        .and_then(|s| s.split(" %").next())
        .and_then(|s| s.parse().ok())
        .expect("the misfit in %");
    assert!(pct > 5.0, "{}", d.message);
}

// ---- stiffness forms ------------------------------------------------------------------------

#[test]
fn support_stiffness_exactly_one_form() {
    rejects(
        &[(
            PAW1,
            &format!("{PAW1}\nstatic_stiffness = ‸[1.0e6, 5.0e5, 5.0e5]"),
        )],
        "support[1].static_stiffness",
        &["exactly one of `stiffness`", "`stiffness` is given too"],
    );
    rejects(
        &[(
            PAW1,
            &format!("{PAW1}\ndynamic_stiffness = ‸{{ hz = 50.0, value = [1.0e6, 5.0e5, 5.0e5] }}"),
        )],
        "support[1].dynamic_stiffness",
        &["exactly one of"],
    );
    rejects(
        &[
            ("[[support]]\nname = \"paw1\"", "‸[[support]]\nname = \"paw1\""),
            ("at = [-0.25, 0.2, 0.35]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]\nmaterial = \"mount\"\n[[support]]\nname = \"paw2\"", "at = [-0.25, 0.2, 0.35]\nmaterial = \"mount\"\n[[support]]\nname = \"paw2\""),
        ],
        "support[1].stiffness",
        &["missing", "static_stiffness", "dynamic_stiffness"],
    );
}

#[test]
fn support_stiffness_forms_values() {
    rejects(
        &[(
            PAW1,
            &format!("{PAW1_HEAD}\nstatic_stiffness = ‸[1.0e6, -5.0e5, 5.0e5]"),
        )],
        "support[1].static_stiffness",
        &["finite and >= 0"],
    );
    rejects(
        &[(
            PAW1,
            &format!(
                "{PAW1_HEAD}\ndynamic_stiffness = {{ hz = ‸0.0, value = [1.0e6, 5.0e5, 5.0e5] }}"
            ),
        )],
        "support[1].dynamic_stiffness.hz",
        &["finite and > 0 Hz"],
    );
    rejects(
        &[(
            PAW1,
            &format!(
                "{PAW1_HEAD}\ndynamic_stiffness = {{ hz = 50.0, value = ‸[1.0e6, 5.0e5, -1.0] }}"
            ),
        )],
        "support[1].dynamic_stiffness.value",
        &["finite and >= 0"],
    );
}

#[test]
fn absorber_stiffness_forms() {
    rejects(
        &[(A2, &format!("{A2}\nstatic_stiffness = ‸[9.0e5]"))],
        "absorber[2].static_stiffness",
        &["either `tuned_hz` or `stiffness`, not both"],
    );
    let head = "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]";
    rejects(
        &[(A2, &format!("{head}\nstatic_stiffness = [9.0e5]\ndynamic_stiffness = ‸{{ hz = 50.0, value = [9.0e5] }}"))],
        "absorber[2].dynamic_stiffness",
        &["exactly one of", "`static_stiffness` is given too"],
    );
    rejects(
        &[(A2, &format!("{head}\nstatic_stiffness = ‸[9.0e5, 9.0e5]"))],
        "absorber[2].static_stiffness",
        &["has 2 values but `mass` has 1 stages"],
    );
    rejects(
        &[(
            A2,
            &format!("{head}\ndynamic_stiffness = {{ hz = 50.0, value = ‸[0.0] }}"),
        )],
        "absorber[2].dynamic_stiffness.value",
        &["finite and > 0 N/m"],
    );
}

// ---- equivalences ----------------------------------------------------------------------------

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale
}

/// Matrices and a response (30, 50, 52.9 Hz) of two cases agree to `tol` relative.
fn same_model(a: &Case, b: &Case, tol: f64) {
    let (ma, mb) = (Model::build(a).unwrap(), Model::build(b).unwrap());
    for (x, y) in [
        (ma.mass(), mb.mass()),
        (ma.stiffness(), mb.stiffness()),
        (ma.damping(), mb.damping()),
    ] {
        let s = x.amax().max(1e-300);
        for (p, q) in x.iter().zip(y.iter()) {
            assert!(rel(*p, *q, s) <= tol, "{p} vs {q}");
        }
    }
    assert_eq!(ma.hereditary().len(), mb.hereditary().len());
    for (h, g) in ma.hereditary().iter().zip(mb.hereditary()) {
        let s = h.stiffness.amax();
        for (p, q) in h.stiffness.iter().zip(g.stiffness.iter()) {
            assert!(rel(*p, *q, s) <= tol, "K_m: {p} vs {q}");
        }
    }
    let f = [30.0, 50.0, 52.9];
    let (qa, qb) = (solve_response(&ma, &f, 1), solve_response(&mb, &f, 1));
    for (ra, rb) in qa.iter().zip(&qb) {
        let s = ra.iter().map(|z| z.norm()).fold(0.0, f64::max);
        for (p, q) in ra.iter().zip(rb) {
            assert!((p - q).norm() <= tol * s, "response {p} vs {q}");
        }
    }
}

fn load(text: &str) -> Case {
    Case::parse(Path::new(FILE), text).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn static_and_dynamic_stiffness_reproduce_the_c0_case() {
    let c0 = [1.2951e6, 6.0e5, 6.0e5];
    let reference = load(PAPER_MACHINE);
    // mount: A = 0.01, α = 0.1, β = 0.05
    let relaxed = 1.0 - 0.01 * GAMMA_0_1 * 0.05f64.powf(-0.1);
    let ks: Vec<String> = c0.iter().map(|c| format!("{:e}", c * relaxed)).collect();
    let text = PAPER_MACHINE.replace(
        "stiffness = [1.2951e6, 6.0e5, 6.0e5]",
        &format!("static_stiffness = [{}]", ks.join(", ")),
    );
    same_model(&reference, &load(&text), 1e-9);
    let dynamic = one_minus_f(0.01, 0.1, 0.05, GAMMA_0_1, 50.0).norm();
    let kd: Vec<String> = c0.iter().map(|c| format!("{:e}", c * dynamic)).collect();
    let text = PAPER_MACHINE.replace(
        "stiffness = [1.2951e6, 6.0e5, 6.0e5]",
        &format!(
            "dynamic_stiffness = {{ hz = 50.0, value = [{}] }}",
            kd.join(", ")
        ),
    );
    same_model(&reference, &load(&text), 1e-9);
    // absorber stages: c0 = 9.0e5 N/m against its static and dynamic forms (A = 0.001,
    // α = 0.05, β = 0.025)
    let given = |form: &str| PAPER_MACHINE.replace("tuned_hz = [50.0]", form);
    let reference = load(&given("stiffness = [9.0e5]"));
    let relaxed = 1.0 - 0.001 * GAMMA_0_05 * 0.025f64.powf(-0.05);
    let text = given(&format!("static_stiffness = [{:e}]", 9.0e5 * relaxed));
    same_model(&reference, &load(&text), 1e-9);
    let dynamic = one_minus_f(0.001, 0.05, 0.025, GAMMA_0_05, 48.0).norm();
    let text = given(&format!(
        "dynamic_stiffness = {{ hz = 48.0, value = [{:e}] }}",
        9.0e5 * dynamic
    ));
    same_model(&reference, &load(&text), 1e-9);
}

/// A datasheet generated from `A = 0.05, α = 0.25, β = 0.5` by the closed form.
fn datasheet() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let hz = vec![5.0, 10.0, 20.0, 50.0, 100.0];
    let i = 0.05 * GAMMA_0_25 * 0.5f64.powf(-0.25);
    let mut eta = Vec::new();
    let mut ratio = Vec::new();
    for &h in &hz {
        let m = one_minus_f(0.05, 0.25, 0.5, GAMMA_0_25, h);
        eta.push(-m.im / m.re);
        ratio.push(m.norm() / (1.0 - i));
    }
    (hz, eta, ratio)
}

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[test]
fn a_fitted_case_recovers_the_kernel_reproduces_its_datasheet_and_the_parameter_case() {
    let (hz, eta, ratio) = datasheet();
    let text = PAPER_MACHINE.replace(
        "A = 0.01\nalpha = 0.1\nbeta = 0.05",
        &format!(
            "fit = {{ hz = [{}], loss_factor = [{}], dynamic_to_static = [{}] }}",
            list(&hz),
            list(&eta),
            list(&ratio)
        ),
    );
    let fitted = load(&text);
    let mount = fitted
        .materials()
        .iter()
        .find(|m| m.name == "mount")
        .unwrap();
    let fit = mount.fit.as_ref().expect("a fitted material keeps its fit");
    let [rheodyn::kernel::KernelTerm { a, alpha, beta }] = *mount.kernel.terms() else {
        panic!("a fitted kernel is one Rzhanitsyn–Koltunov term")
    };
    // recovers the kernel the data came from
    assert!((alpha / 0.25 - 1.0).abs() < 1e-3, "alpha {alpha}");
    assert!((beta / 0.5 - 1.0).abs() < 1e-2, "beta {beta}");
    assert!((a / 0.05 - 1.0).abs() < 1e-2, "A {a}");
    assert!(fit.worst_misfit < 1e-4, "{}", fit.worst_misfit);
    // reproduces its datasheet within the reported misfit: the closed form F = I (1 − iω/β)^−α
    // at the fitted α, β and I = ∫R (Γ of the fitted α is not tabulated, so I is the kernel's)
    let i = mount.kernel.integral();
    for (k, &h) in hz.iter().enumerate() {
        let w = 2.0 * std::f64::consts::PI * h;
        let f = i * Complex64::new(1.0, -w / beta).powf(-alpha);
        let m = 1.0 - f;
        let (e, r) = (-m.im / m.re, m.norm() / (1.0 - i));
        assert!(
            (e / eta[k] - 1.0).abs() <= fit.worst_misfit + 1e-12,
            "eta at {h}"
        );
        assert!(
            (r / ratio[k] - 1.0).abs() <= fit.worst_misfit + 1e-12,
            "ratio at {h}"
        );
    }
    // and is the case written with those parameters
    let written = PAPER_MACHINE.replace(
        "A = 0.01\nalpha = 0.1\nbeta = 0.05",
        &format!("A = {a}\nalpha = {alpha}\nbeta = {beta}"),
    );
    same_model(&fitted, &load(&written), 1e-9);
    // the same with the loss factors alone (three numbers)
    let text = PAPER_MACHINE.replace(
        "A = 0.01\nalpha = 0.1\nbeta = 0.05",
        &format!(
            "fit = {{ hz = [{}], loss_factor = [{}] }}",
            list(&hz[1..4]),
            list(&eta[1..4])
        ),
    );
    let m = load(&text);
    let fit = m
        .materials()
        .iter()
        .find(|m| m.name == "mount")
        .unwrap()
        .fit
        .clone()
        .unwrap();
    assert!(fit.worst_misfit <= 0.05 && fit.points.len() == 3);
}
