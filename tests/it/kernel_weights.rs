//! Product-trapezoidal weights against independent references: mpmath (tanh-sinh at 50 digits,
//! cross-checked against incomplete-gamma closed forms at 80 digits, see
//! `tests/reference/weights_mpmath.py`), the total-integral identity and the α = 1 closed form.

use crate::common;
use common::lower_gamma;

use rheodyn::kernel::weights::{interval_weights, ProductWeights};
use rheodyn::kernel::RelaxationKernel;

fn rk(a: f64, alpha: f64, beta: f64) -> RelaxationKernel {
    RelaxationKernel::single(a, alpha, beta).unwrap()
}

/// A kernel `A e^{−βs} s^{α−1}` for the linear algebra of weights and histories, where
/// `∫R < 1` does not matter: when `A` itself is not admissible (the references tabulate
/// such kernels), the kernel of `A/2^k` and the factor `2^k` to scale the (linear, exactly
/// scaled by a power of two) results back.
fn rk_linear(a: f64, alpha: f64, beta: f64) -> (RelaxationKernel, f64) {
    let mut f = 1.0;
    loop {
        if let Ok(k) = RelaxationKernel::single(a / f, alpha, beta) {
            return (k, f);
        }
        f *= 2.0;
    }
}

#[test]
fn weights_match_mpmath_reference() {
    let text = include_str!("../reference/weights_mpmath.csv");
    let mut rows = 0;
    let mut worst: f64 = 0.0;
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|v| v.trim().parse().unwrap()).collect();
        let (alpha, beta, a, h, j, ea, eb) = (f[0], f[1], f[2], f[3], f[4] as usize, f[5], f[6]);
        let (k, scale) = rk_linear(a, alpha, beta);
        let (wa, wb) = interval_weights(&k, h, j);
        let (wa, wb) = (scale * wa, scale * wb);
        let ra = (wa - ea).abs() / ea;
        let rb = (wb - eb).abs() / eb;
        worst = worst.max(ra).max(rb);
        assert!(
            ra < 1e-14 && rb < 1e-14,
            "α={alpha} βh={} j={j}: a={wa:e} (ref {ea:e}, rel {ra:e}), b={wb:e} (ref {eb:e}, rel {rb:e})",
            beta * h
        );
        rows += 1;
    }
    assert!(rows > 200, "only {rows} reference rows");
    println!("{rows} rows, worst relative error {worst:e}");
}

#[test]
fn weights_sum_to_the_kernel_integral() {
    // Σ_{j<n} (a_j + b_j) = ∫₀^{nh} R = A β^{−α} γ(α, βnh)
    for &alpha in &[0.01, 0.05, 0.1, 0.5, 0.9, 0.999, 1.0] {
        for &(beta, h, n) in &[
            (0.05, 1e-3, 1000usize),
            (2.0, 0.01, 500),
            (1e-6, 0.1, 100),
            (40.0, 0.01, 300),
        ] {
            let (k, scale) = rk_linear(0.01, alpha, beta);
            let w = ProductWeights::new(&k, h, n);
            let s: f64 = scale * w.a.iter().zip(&w.b).map(|(a, b)| a + b).sum::<f64>();
            let exact = 0.01 * beta.powf(-alpha) * lower_gamma(alpha, beta * h * n as f64);
            let r = (s - exact).abs() / exact;
            assert!(
                r < 1e-13,
                "α={alpha} β={beta} h={h} n={n}: Σ={s:e} vs {exact:e} (rel {r:e})"
            );
        }
    }
}

/// The α = 1 weights in closed form: `a_j = A h e^{−xj} (x − 1 + e^{−x})/x²`,
/// `b_j = A h e^{−xj} (1 − (1+x)e^{−x})/x²`, `x = βh`.
fn exponential_weights(a: f64, h: f64, x: f64, j: usize) -> (f64, f64) {
    let e = (-x * j as f64).exp();
    (
        a * h * e * (x - 1.0 + (-x).exp()) / (x * x),
        a * h * e * (1.0 - (1.0 + x) * (-x).exp()) / (x * x),
    )
}

#[test]
fn exponential_kernel_has_closed_form_weights() {
    let (a, h) = (0.3, 0.01);
    for &beta in &[100.0, 250.0, 500.0] {
        let x: f64 = beta * h;
        let k = rk(a, 1.0, beta);
        for &j in &[0usize, 1, 2, 7, 30] {
            let (wa, wb) = interval_weights(&k, h, j);
            let (ea, eb) = exponential_weights(a, h, x, j);
            assert!(
                (wa - ea).abs() < 2e-15 * ea,
                "βh={x} j={j}: a {wa:e} vs {ea:e}"
            );
            assert!(
                (wb - eb).abs() < 2e-15 * eb,
                "βh={x} j={j}: b {wb:e} vs {eb:e}"
            );
        }
    }
}

/// Past `βh = 4` the later intervals' integrand `e^{−xu}` is resolved by `⌈x/4⌉` panels of
/// Gauss–Legendre: at `βh` = 4.5 … 5000 the α = 1 weights of intervals 1, 2 and 7 (where
/// `e^{−xj}` is still a normal double) keep the closed form ([`exponential_weights`]) to 1e−13 (one panel alone is 5e−12 off at
/// `βh = 50`; `⌈(x mod 4)⌉` panels give none at `βh = 500`).
#[test]
fn later_interval_weights_at_large_step_rates_match_the_exponential_closed_form() {
    let (a, h) = (0.3, 0.01);
    for &x in &[4.5f64, 9.0, 50.0, 500.0, 5000.0] {
        let beta = x / h;
        let k = rk(a, 1.0, beta);
        for &j in &[1usize, 2, 7] {
            if (-x * j as f64).exp() < 1e-300 {
                continue;
            }
            let (wa, wb) = interval_weights(&k, h, j);
            let (ea, eb) = exponential_weights(a, h, x, j);
            assert!(
                (wa - ea).abs() < 1e-13 * ea,
                "βh={x} j={j}: a {wa:e} vs {ea:e}"
            );
            assert!(
                (wb - eb).abs() < 1e-13 * eb,
                "βh={x} j={j}: b {wb:e} vs {eb:e}"
            );
        }
    }
}

/// The weights hold the intervals asked for, and extending them appends the same weights a
/// table built at once has.
#[test]
fn product_weights_hold_the_intervals_asked_for() {
    let (k, h) = (rk(0.05, 0.3, 0.5), 1e-3);
    let none = ProductWeights::new(&k, h, 0);
    assert_eq!((none.len(), none.is_empty()), (0, true));
    let mut w = ProductWeights::new(&k, h, 3);
    assert_eq!((w.len(), w.is_empty()), (3, false));
    w.extend_to(&k, h, 7);
    w.extend_to(&k, h, 5); // already there: no change
    assert_eq!(w.len(), 7);
    assert_eq!(w, ProductWeights::new(&k, h, 7));
    assert_eq!((w.a[6], w.b[6]), interval_weights(&k, h, 6));
}

#[test]
fn node_weights_and_elastic_kernel() {
    let k = rk(0.01, 0.1, 0.05);
    let w = ProductWeights::new(&k, 1e-3, 10);
    assert_eq!(w.node_weight(0, 5), w.a[0]);
    assert_eq!(w.node_weight(3, 5), w.a[3] + w.b[2]);
    assert_eq!(w.node_weight(5, 5), w.b[4]);
    let e = ProductWeights::new(&RelaxationKernel::Elastic, 1e-3, 10);
    assert!(e.a.iter().chain(&e.b).all(|&v| v == 0.0));
}

/// `R(t)` itself (used by the sum-of-exponentials check and the settle-time estimate): its
/// integral over [t1, t2] by composite Simpson in `u = s^α` (which removes the weak singularity:
/// `∫ R ds = ∫ (A/α) e^{−β u^{1/α}} du`) against `A β^{−α} [γ(α, βt2) − γ(α, βt1)]` from the
/// positive-series lower incomplete gamma. The integrand `e^{−β u^{1/α}}` is smooth except for a
/// `u^{1/α−2}` second derivative at `u = 0` (α > 1/2), which slows Simpson there: with 20000
/// panels the worst error is 2e−13 (α = 0.7 on [0, 0.5]); 1e−11 is asserted, relative to
/// `∫₀^{t2} R` (the reference is a difference of two partial integrals, each good to ~1e−15).
#[test]
fn kernel_value_integrates_to_the_incomplete_gamma_closed_form() {
    for (a, alpha, beta) in [
        (0.01, 0.1, 0.05),
        (0.05, 0.3, 0.5),
        (0.1, 0.7, 2.0),
        (2.0, 1.0, 4.0),
    ] {
        let k = rk(a, alpha, beta);
        for (t1, t2) in [(0.0, 0.5), (0.5, 3.0), (3.0, 10.0)] {
            let (u1, u2) = (f64::powf(t1, alpha), f64::powf(t2, alpha));
            let n = 20000;
            let hu = (u2 - u1) / n as f64;
            let g = |u: f64| {
                let s = u.powf(1.0 / alpha);
                // R(s) ds = R(s) s^{1−α} du / α
                if s == 0.0 {
                    a / alpha
                } else {
                    k.value(s) * s.powf(1.0 - alpha) / alpha
                }
            };
            let simpson = (0..=n)
                .map(|i| {
                    let w = if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    w * g(u1 + i as f64 * hu)
                })
                .sum::<f64>()
                * hu
                / 3.0;
            let whole = a * beta.powf(-alpha) * lower_gamma(alpha, beta * t2);
            let exact = whole - a * beta.powf(-alpha) * lower_gamma(alpha, beta * t1);
            assert!(
                (simpson - exact).abs() <= 1e-11 * whole,
                "A={a} α={alpha} β={beta} on [{t1}, {t2}]: ∫R = {simpson:e} vs {exact:e}"
            );
        }
    }
    assert_eq!(RelaxationKernel::Elastic.value(1.0), 0.0);
}

/// An elastic material carries no memory: the model has no hereditary group for it (only the
/// hereditary material's springs are convolved).
#[test]
fn elastic_materials_form_no_hereditary_group() {
    let text = common::catalogue::PAPER_MACHINE.replace(
        "[materials.absorber]\nkernel = \"rzhanitsyn-koltunov\"\nA = 0.001\nalpha = 0.05\nbeta = 0.025",
        "[materials.absorber]\nkernel = \"elastic\"",
    );
    assert_ne!(text, common::catalogue::PAPER_MACHINE);
    let model = rheodyn::model::Model::build(&common::catalogue::case_from("elastic.toml", &text))
        .expect("the model assembles");
    let groups: Vec<&str> = model
        .hereditary()
        .iter()
        .map(|h| h.material.as_str())
        .collect();
    assert_eq!(groups, ["mount"]);
    assert!(!RelaxationKernel::Elastic.is_hereditary() && rk(0.01, 0.1, 0.05).is_hereditary());
}

/// The three-term kernel of `tests/reference/multi_term_mpmath.py` (two fractional terms and
/// an exponential one): its Fourier image (≤ 1e-12 of |F|) and its product-integration
/// weights (≤ 1e-12 relative) against mpmath, which computes both without rheodyn's formulas
/// (a ray quadrature and incomplete gamma functions, cross-checked).
#[test]
fn three_term_kernel_matches_mpmath_reference() {
    use num_complex::Complex64;
    let k = crate::common::catalogue::three_term_kernel();
    let text = include_str!("../reference/multi_term_mpmath.csv");
    let (mut nf, mut nw) = (0, 0);
    let (mut worst_f, mut worst_w): (f64, f64) = (0.0, 0.0);
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let x: f64 = f[1].parse().unwrap();
        let (p, q): (f64, f64) = (f[3].parse().unwrap(), f[4].parse().unwrap());
        match f[0] {
            "F" => {
                let e = Complex64::new(p, q);
                let got = k.fourier(Complex64::new(x, 0.0));
                let r = (got - e).norm() / e.norm();
                worst_f = worst_f.max(r);
                assert!(r <= 1e-12, "F({x}) = {got}, mpmath {e} (rel {r:e})");
                if x == 0.0 {
                    assert!((k.integral() - p).abs() <= 1e-12 * p);
                }
                nf += 1;
            }
            _ => {
                let j: usize = f[2].parse().unwrap();
                let (wa, wb) = interval_weights(&k, x, j);
                let (ra, rb) = ((wa - p).abs() / p, (wb - q).abs() / q);
                worst_w = worst_w.max(ra).max(rb);
                assert!(
                    ra <= 1e-12 && rb <= 1e-12,
                    "h={x} j={j}: a={wa:e} (ref {p:e}), b={wb:e} (ref {q:e})"
                );
                nw += 1;
            }
        }
    }
    assert!(nf >= 9 && nw >= 12, "{nf} F rows, {nw} weight rows");
    println!("three terms: F worst {worst_f:e} ({nf} rows), weights worst {worst_w:e} ({nw} rows)");
}

/// The first interval's weights past `x = βh = 600` (where the series' partial products
/// would overflow: the closed form), and just below, where the series is summed directly:
/// `∫₀¹ e^{−xu} u^{c−1} du = x^{−c} γ(c, x)` and `γ(c, x) = Γ(c) − Γ(c, x)` with
/// `0 < Γ(c, x) < x^{c−1} e^{−x} < e^{−590}` (c ≤ 2, x ≥ 599), so to double precision
/// `a_0 = A h^α Γ(α) x^{−α} (1 − α/x)` and `b_0 = A h^α α Γ(α) x^{−α−1}`; Γ at α = 0.05
/// (mpmath) and 1/4 (tables), both rounded to the double, 1/2 (√π) and 1. Both to 1e−14, up
/// to `x = 1e9` (β = 1e12 /s at h = 1 ms): the series summed in logarithms had lost
/// `≈ 4e−15 x` there, and half its value past `x ≈ 1e5`, where its 100 000 terms ended before
/// it converged (BENCHMARKS.md, mutation testing, session 5).
#[test]
fn first_interval_weights_at_large_step_rates_are_the_complete_gamma_limit() {
    let gammas = [
        (0.05, 19.470_085_311_255_513),
        (0.25, 3.625_609_908_221_908),
        (0.5, std::f64::consts::PI.sqrt()),
        (1.0, 1.0),
    ];
    let (a, h) = (0.01, 1e-3);
    for (alpha, g) in gammas {
        for x0 in [
            599.0, 600.0, 600.5, 601.0, 700.0, 5000.0, 1e5, 3e5, 1e7, 1e9,
        ] {
            let beta: f64 = x0 / h;
            let x = beta * h;
            let k = rk(a, alpha, beta);
            let (wa, wb) = interval_weights(&k, h, 0);
            let s = a * h.powf(alpha) * g * x.powf(-alpha);
            let (ea, eb) = (s * (1.0 - alpha / x), s * alpha / x);
            let (ra, rb) = ((wa - ea).abs() / ea, (wb - eb).abs() / eb);
            assert!(
                ra < 1e-14 && rb < 1e-14,
                "α={alpha} βh={x}: a={wa:e} (limit {ea:e}, rel {ra:e}), b={wb:e} (limit {eb:e}, rel {rb:e})"
            );
        }
    }
}
