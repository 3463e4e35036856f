//! Memory histories against closed forms (linear and harmonic y) and fast against direct.

use crate::common;
use common::lower_gamma;

use num_complex::Complex64;
use rheodyn::kernel::RelaxationKernel;
use rheodyn::settings::HistoryMethod;
use rheodyn::settings::TimeStep;
use rheodyn::time::history::{HistoryState, MaterialHistory};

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

/// `∫₀ᵗ e^{−zs} s^{α−1} ds = t^α e^{−zt} Σ (zt)ⁿ/(α)_{n+1}` for complex z (|zt| moderate).
fn complex_moment(alpha: f64, z: Complex64, t: f64) -> Complex64 {
    let w = z * t;
    let mut term = Complex64::new(1.0 / alpha, 0.0);
    let mut sum = term;
    for n in 1..400 {
        term = term * w / (alpha + n as f64);
        sum += term;
        if term.norm() < 1e-20 * sum.norm() && n as f64 > w.norm() {
            break;
        }
    }
    t.powf(alpha) * (-w).exp() * sum
}

/// Full memory integral of step n+1 from a history holding y_0 … y_n and the newest y_{n+1}.
fn full(h: &mut MaterialHistory, st: &HistoryState, newest: &[f64], out: &mut [f64]) {
    h.integral_without_newest(st, out);
    let w0 = h.newest_weight();
    for (o, y) in out.iter_mut().zip(newest) {
        *o += w0 * y;
    }
}

#[test]
fn direct_history_is_exact_for_linear_data() {
    // ∫₀ᵗ R(t−τ)(c0 + c1 τ) dτ = (c0 + c1 t) A β^{−α} γ(α, βt) − c1 A β^{−α−1} γ(α+1, βt)
    let (c0, c1) = ([1.5, -0.3], [-2.0, 0.7]);
    for &(alpha, beta, step) in &[
        (0.05, 0.05, 1e-2),
        (0.1, 2.0, 5e-3),
        (0.5, 1.0, 1e-2),
        (0.999, 0.3, 2e-2),
        (1.0, 3.0, 1e-2),
    ] {
        let a = 0.01;
        let k = rk(a, alpha, beta);
        for method in [HistoryMethod::Direct, HistoryMethod::fast(1e-10).unwrap()] {
            let n_steps = 800;
            let mut hist =
                MaterialHistory::new(&k, TimeStep::new(step).unwrap(), 2, method, n_steps).unwrap();
            let mut st = hist.start();
            let mut out = [0.0; 2];
            let mut worst: f64 = 0.0;
            for n in 0..n_steps {
                let t = n as f64 * step;
                hist.push(&mut st, &[c0[0] + c1[0] * t, c0[1] + c1[1] * t]);
                let t1 = t + step;
                let newest = [c0[0] + c1[0] * t1, c0[1] + c1[1] * t1];
                full(&mut hist, &st, &newest, &mut out);
                let g0 = a * beta.powf(-alpha) * lower_gamma(alpha, beta * t1);
                let g1 = a * beta.powf(-alpha - 1.0) * lower_gamma(alpha + 1.0, beta * t1);
                for d in 0..2 {
                    let exact = (c0[d] + c1[d] * t1) * g0 - c1[d] * g1;
                    let scale = (c0[d].abs() + c1[d].abs() * t1) * g0;
                    let bound = match method {
                        HistoryMethod::Direct => 1e-13 * scale,
                        // the tail error is at most tol ∫R|y| ≤ tol · scale
                        HistoryMethod::Fast(tolerance) => tolerance.get() * scale + 1e-13 * scale,
                    };
                    let e = (out[d] - exact).abs();
                    worst = worst.max(e / scale);
                    assert!(
                        e <= bound,
                        "{method:?} α={alpha} t={t1}: {} vs exact {exact} (err {e:e})",
                        out[d]
                    );
                }
            }
            println!("{method:?} α={alpha}: worst error / scale = {worst:e}");
        }
    }
}

#[test]
fn direct_history_converges_at_second_order_for_harmonic_data() {
    // ∫₀ᵗ R(s) sin(ω(t−s)) ds = Im[e^{iωt} A ∫₀ᵗ e^{−(β+iω)s} s^{α−1} ds]
    let (a, beta, omega, t_end) = (0.2, 0.5, 2.0 * std::f64::consts::PI, 1.0);
    for &alpha in &[0.05, 0.1, 0.5, 0.95, 1.0] {
        let (k, scale) = rk_linear(a, alpha, beta);
        let exact = (Complex64::new(0.0, omega * t_end).exp()
            * a
            * complex_moment(alpha, Complex64::new(beta, omega), t_end))
        .im;
        let mut errs = vec![];
        for &n in &[20usize, 40, 80, 160, 320, 640] {
            let h = t_end / n as f64;
            let mut hist =
                MaterialHistory::new(&k, TimeStep::new(h).unwrap(), 1, HistoryMethod::Direct, n)
                    .unwrap();
            let mut st = hist.start();
            for m in 0..n {
                hist.push(&mut st, &[(omega * m as f64 * h).sin()]);
            }
            let mut out = [0.0];
            full(&mut hist, &st, &[(omega * t_end).sin()], &mut out);
            errs.push((scale * out[0] - exact).abs());
        }
        let orders: Vec<f64> = errs.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
        println!("α={alpha}: exact {exact:.15e}, errors {errs:?}, orders {orders:.3?}");
        for &p in &orders[2..] {
            assert!(
                (p - 2.0).abs() < 0.1,
                "α={alpha}: observed orders {orders:?}"
            );
        }
    }
}

/// Deterministic smooth multi-dimensional signal: offset plus three sinusoids per coordinate.
struct Signal {
    c: Vec<[f64; 7]>,
}

impl Signal {
    fn new(dim: usize, seed: u64) -> Self {
        let mut s = seed;
        let mut rnd = move || {
            // xorshift64*
            s ^= s >> 12;
            s ^= s << 25;
            s ^= s >> 27;
            (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
        };
        let c = (0..dim)
            .map(|_| {
                let mut v = [0.0; 7];
                v[0] = 2.0 * rnd() - 1.0;
                for i in 0..3 {
                    v[1 + 2 * i] = 2.0 * std::f64::consts::PI * 50.0 * rnd(); // up to 50 Hz
                    v[2 + 2 * i] = 2.0 * std::f64::consts::PI * rnd();
                }
                v
            })
            .collect();
        Signal { c }
    }

    fn at(&self, t: f64, out: &mut [f64]) {
        for (o, v) in out.iter_mut().zip(&self.c) {
            *o = v[0]
                + (0..3)
                    .map(|i| (v[1 + 2 * i] * t + v[2 + 2 * i]).sin() / (i + 1) as f64)
                    .sum::<f64>();
        }
    }
}

fn fast_vs_direct(steps: usize) {
    let kernels: Vec<(f64, RelaxationKernel)> = [0.05, 0.1, 0.5, 0.95, 1.0]
        .iter()
        .map(|&alpha| (alpha, rk(0.01, alpha, 0.05)))
        .collect();
    fast_vs_direct_on(steps, 1e-3, &kernels);
}

/// Fast against direct on `kernels` (each with a seed for its signal): within 1e-9 of the
/// peak memory integral.
fn fast_vs_direct_on(steps: usize, h: f64, kernels: &[(f64, RelaxationKernel)]) {
    let dim = 3;
    for &(alpha, k) in kernels {
        let sig = Signal::new(dim, 0x9E37_79B9_7F4A_7C15 ^ (alpha * 1e6) as u64);
        let mut direct = MaterialHistory::new(
            &k,
            TimeStep::new(h).unwrap(),
            dim,
            HistoryMethod::Direct,
            steps,
        )
        .unwrap();
        let mut fast = MaterialHistory::new(
            &k,
            TimeStep::new(h).unwrap(),
            dim,
            HistoryMethod::fast(1e-10).unwrap(),
            steps,
        )
        .unwrap();
        assert_eq!(direct.newest_weight(), fast.newest_weight());
        let (mut sd, mut sf) = (direct.start(), fast.start());
        let (mut y, mut yn) = (vec![0.0; dim], vec![0.0; dim]);
        let (mut od, mut of) = (vec![0.0; dim], vec![0.0; dim]);
        let (mut max_val, mut max_diff): (f64, f64) = (0.0, 0.0);
        for n in 0..steps {
            sig.at(n as f64 * h, &mut y);
            direct.push(&mut sd, &y);
            fast.push(&mut sf, &y);
            sig.at((n + 1) as f64 * h, &mut yn);
            full(&mut direct, &sd, &yn, &mut od);
            full(&mut fast, &sf, &yn, &mut of);
            for d in 0..dim {
                max_val = max_val.max(od[d].abs());
                max_diff = max_diff.max((od[d] - of[d]).abs());
            }
        }
        println!(
            "α={alpha}: {} terms, kernel error {:.2e}, max |direct| {max_val:.4e}, max |fast − direct| {max_diff:.3e} (rel {:.2e})",
            fast.terms(),
            fast.kernel_error(),
            max_diff / max_val
        );
        assert!(
            max_diff <= 1e-9 * max_val,
            "α={alpha}: {max_diff:e} vs {max_val:e}"
        );
    }
}

#[test]
fn fast_history_matches_direct_over_2e4_steps() {
    fast_vs_direct(20_000);
}

/// A material of several terms (two fractional, one exponential; and a four-term Prony
/// series): one fast history against the direct sum, 1e-9 of the peak (SPEC §3).
#[test]
fn fast_history_matches_direct_on_multi_term_materials() {
    use rheodyn::kernel::prony::PronySeries;
    let three = crate::common::catalogue::three_term_kernel();
    let prony = PronySeries::new(vec![0.1, 0.15, 0.2, 0.05], vec![1e-3, 1e-2, 0.1, 1.0])
        .unwrap()
        .kernel()
        .unwrap();
    assert_eq!(prony.terms().len(), 4);
    fast_vs_direct_on(10_000, 1e-4, &[(0.31, three), (0.77, prony)]);
}

/// A Prony standard linear solid `g = 0.3`, `τ = 0.05 s` held at a unit elongation relaxes as
/// `G(t)/G₀ = 1 − g (1 − e^{−t/τ})`: `1 − ∫₀ᵗ R` from the memory integral of y ≡ 1 (which the
/// linear interpolant represents exactly), by both methods, within 1e-8.
#[test]
fn prony_standard_linear_solid_relaxes_as_its_exponential() {
    use rheodyn::kernel::prony::PronySeries;
    let (g, tau) = (0.3, 0.05);
    let series = PronySeries::new(vec![g], vec![tau]).unwrap();
    let k = series.kernel().unwrap();
    let [t] = *k.terms() else { panic!("one term") };
    assert_eq!((t.a, t.alpha, t.beta), (g / tau, 1.0, 1.0 / tau));
    let (h, steps) = (1e-3, 1000);
    for method in [HistoryMethod::Direct, HistoryMethod::fast(1e-10).unwrap()] {
        let mut hist =
            MaterialHistory::new(&k, TimeStep::new(h).unwrap(), 1, method, steps).unwrap();
        let mut st = hist.start();
        let mut out = [0.0];
        let mut worst: f64 = 0.0;
        for n in 0..steps {
            hist.push(&mut st, &[1.0]);
            full(&mut hist, &st, &[1.0], &mut out);
            let t = (n + 1) as f64 * h;
            let exact = 1.0 - g * (1.0 - (-t / tau).exp());
            assert!((series.relaxation(t) - exact).abs() < 1e-15);
            worst = worst.max((1.0 - out[0] - exact).abs());
        }
        println!("{method:?}: worst |G/G₀ − exact| {worst:e}");
        assert!(worst <= 1e-8, "{method:?}: {worst:e}");
    }
}

#[test]
#[ignore = "O(N²) direct reference on 1e5 steps: run with --ignored"]
fn fast_history_matches_direct_over_1e5_steps() {
    fast_vs_direct(100_000);
}

/// A direct history run past the horizon it was built for extends its weights on the way and
/// gives bit for bit the sums of one built for the whole run (the integrator always builds for
/// the whole run, so only this use reaches the extension); its length counts the values pushed.
#[test]
fn direct_history_past_its_horizon_matches_one_built_for_the_run() {
    use rheodyn::time::history::DirectHistory;
    let k = rk(0.05, 0.3, 0.5);
    let h = TimeStep::new(1e-2).unwrap();
    let mut short = DirectHistory::new(&k, h, 2, 4);
    let mut long = DirectHistory::new(&k, h, 2, 64);
    let (mut ss, mut sl) = (short.start(), long.start());
    assert!(ss.is_empty());
    assert_eq!(ss.len(), 0);
    let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
    for n in 0..64 {
        let t = n as f64 * 1e-2;
        let y = [(3.0 * t).sin(), 1.0 - t * t];
        short.push(&mut ss, &y);
        long.push(&mut sl, &y);
        assert_eq!(ss.len(), n + 1);
        assert!(!ss.is_empty());
        short.integral_without_newest(&ss, &mut a);
        long.integral_without_newest(&sl, &mut b);
        assert_eq!(
            a.map(f64::to_bits),
            b.map(f64::to_bits),
            "after {} values",
            n + 1
        );
    }
    assert!(b[0].abs() > 0.0 && b[1].abs() > 0.0);
}

/// What a fast history reports of itself (shown by `check` and stored with a trace): its window,
/// a sum of several exponentials whose achieved kernel error is positive (the weakly singular
/// kernel is no finite exponential sum) and within the tolerance, and the count of values; the
/// direct history has no exponentials and no kernel error.
#[test]
fn fast_history_reports_its_window_terms_error_and_length() {
    use rheodyn::settings::Tolerance;
    use rheodyn::time::history::{FastHistory, DEFAULT_WINDOW};
    let k = rk(0.01, 0.1, 0.05);
    let h = TimeStep::new(1e-4).unwrap();
    let tol = Tolerance::new(1e-10).unwrap();
    let fast = FastHistory::new(&k, h, 2, tol, 10_000).unwrap();
    let mut st = fast.start();
    assert_eq!(fast.window(), DEFAULT_WINDOW);
    assert_eq!(
        FastHistory::with_window(&k, h, 2, tol, 10_000, 7)
            .unwrap()
            .window(),
        7
    );
    assert!(fast.terms() >= 5, "{} exponentials", fast.terms());
    let e = fast.kernel_error();
    assert!(e > 0.0 && e <= 1e-10, "achieved kernel error {e:e}");
    assert!(st.is_empty());
    assert_eq!(st.len(), 0);
    for n in 0..3 {
        fast.push(&mut st, &[1.0, 2.0]);
        assert_eq!(st.len(), n + 1);
        assert!(!st.is_empty());
    }
    let m = MaterialHistory::new(&k, h, 2, HistoryMethod::Fast(tol), 10_000).unwrap();
    assert_eq!(m.terms(), fast.terms());
    assert_eq!(m.kernel_error().to_bits(), e.to_bits());
    let d = MaterialHistory::new(&k, h, 2, HistoryMethod::Direct, 10_000).unwrap();
    assert_eq!((d.terms(), d.kernel_error()), (0, 0.0));
}
