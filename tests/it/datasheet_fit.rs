//! Fits that stay physical (issue 20, item 3): a datasheet fitted by as many kernel terms as it
//! needs with `c0/static ≤ max_instant_to_static`, single-frequency datasheets under a stated
//! assumption, refusals with the best kernel, and what `check` prints of a fitted material
//! (c0/static, the highest hereditary mode, the warnings).
//!
//! References are independent of the code under test: the loss factor and ratio of the fitted
//! terms from the closed form `F = Σ Aᵢ Γ(αᵢ) (βᵢ − iω)^{−αᵢ}` with Γ evaluated here (Lanczos),
//! and the single-oscillator root of `−m ω² + c0 [1 − F(ω)] = 0` by Newton's method here.

use crate::cli_common::*;
use crate::common::catalogue::PAPER_MACHINE;

use num_complex::Complex64;
use rheodyn::frequency::{complex_modes, ModeSettings};
use rheodyn::kernel::fit::{Assumption, Fit};
use rheodyn::kernel::{KernelTerm, RelaxationKernel};
use rheodyn::model::{Case, Model};
use std::path::Path;

const SDOF: &str = include_str!("../../cases/sdof.toml");
const SDOF_KERNEL: &str = "A = 0.05\nalpha = 0.3\nbeta = 0.5";
const MOUNT_KERNEL: &str = "A = 0.01\nalpha = 0.1\nbeta = 0.05";
/// The sdof case's elastic frequency √(1e5/100)/2π.
const SDOF_ELASTIC_HZ: f64 = 5.032_921_210_448_704;

/// Γ(x) for x > 0 (Lanczos, g = 7, nine coefficients; ~1e-15 relative).
fn gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        return std::f64::consts::PI / ((std::f64::consts::PI * x).sin() * gamma(1.0 - x));
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    (2.0 * std::f64::consts::PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}

/// `F(ω)` and `∫R` of terms, by the closed form.
fn image(terms: &[KernelTerm], hz: f64) -> (Complex64, f64) {
    let w = 2.0 * std::f64::consts::PI * hz;
    let mut f = Complex64::new(0.0, 0.0);
    let mut int = 0.0;
    for t in terms {
        let g = if t.alpha == 1.0 { 1.0 } else { gamma(t.alpha) };
        f += t.a * g * Complex64::new(t.beta, -w).powf(-t.alpha);
        int += t.a * g * t.beta.powf(-t.alpha);
    }
    (f, int)
}

/// (loss factor, dynamic-to-static ratio) at `hz`.
fn eta_ratio(terms: &[KernelTerm], hz: f64) -> (f64, f64) {
    let (f, int) = image(terms, hz);
    let m = 1.0 - f;
    (-m.im / m.re, m.norm() / (1.0 - int))
}

fn instant_to_static(terms: &[KernelTerm]) -> f64 {
    1.0 / (1.0 - image(terms, 1.0).1)
}

fn load(text: &str) -> Case {
    Case::parse(Path::new("case.toml"), text).unwrap_or_else(|e| panic!("{e}"))
}

fn fitted<'a>(case: &'a Case, name: &str) -> (&'a RelaxationKernel, &'a Fit) {
    let m = case
        .materials()
        .iter()
        .find(|m| m.name == name)
        .expect("the material");
    (
        &m.kernel,
        m.fit.as_ref().expect("a fitted material keeps its fit"),
    )
}

fn paper_with(fit: &str) -> String {
    assert!(PAPER_MACHINE.contains(MOUNT_KERNEL));
    PAPER_MACHINE.replace(MOUNT_KERNEL, fit)
}

fn sdof_with(fit: &str) -> String {
    assert!(SDOF.contains(SDOF_KERNEL));
    SDOF.replace(SDOF_KERNEL, fit)
}

/// The root near the elastic one of `−m ω² + c0 [1 − F(ω)] = 0` (Newton, derivative by a
/// central difference).
fn sdof_root(m: f64, c0: f64, terms: &[KernelTerm]) -> Complex64 {
    let d = |w: Complex64| {
        let mut f = Complex64::new(0.0, 0.0);
        for t in terms {
            let g = if t.alpha == 1.0 { 1.0 } else { gamma(t.alpha) };
            f += t.a * g * (Complex64::new(t.beta, 0.0) - Complex64::i() * w).powf(-t.alpha);
        }
        -m * w * w + c0 * (1.0 - f)
    };
    let mut w = Complex64::new((c0 / m).sqrt(), 0.0);
    for _ in 0..100 {
        let h = 1e-6 * w.norm();
        let step = d(w) * 2.0 * h / (d(w + h) - d(w - h));
        w -= step;
        if step.norm() < 1e-14 * w.norm() {
            break;
        }
    }
    w
}

/// The rows `(mode, f_hz, …)` of a table of `check` that starts after `header`.
fn table(out: &str, header: &str) -> Vec<Vec<f64>> {
    let start = out
        .lines()
        .position(|l| l.starts_with(header))
        .unwrap_or_else(|| panic!("no {header:?} in\n{out}"));
    out.lines()
        .skip(start + 2)
        .take_while(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|w| w.parse::<usize>().is_ok())
        })
        .map(|l| {
            l.split_whitespace()
                .take(3)
                .map(|w| w.parse().expect("a number"))
                .collect()
        })
        .collect()
}

/// The number after `key` on the first line containing it.
fn value_after(out: &str, key: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| l.contains(key))
        .unwrap_or_else(|| panic!("no {key:?} in\n{out}"));
    num(line
        .split(key)
        .nth(1)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap())
}

#[test]
fn constant_loss_factor_fits_within_two_percent_over_its_range_within_the_bound() {
    let case = load(&paper_with(
        "fit = { hz = [10, 20, 30], loss_factor = [0.1, 0.1, 0.1] }",
    ));
    let (kernel, fit) = fitted(&case, "mount");
    let terms = kernel.terms();
    // at every datum and over the range between them
    for k in 0..=40 {
        let hz = 10.0 * 3f64.powf(f64::from(k) / 40.0);
        let (eta, _) = eta_ratio(terms, hz);
        assert!(
            (eta / 0.1 - 1.0).abs() <= 0.02,
            "η({hz} Hz) = {eta} (terms {terms:?})"
        );
    }
    for p in &fit.points {
        assert!(p.misfit() <= 0.02 && p.misfit() <= fit.worst_misfit + 1e-12);
        let (eta, _) = eta_ratio(terms, p.hz);
        assert!((eta - p.fitted).abs() < 1e-9 * eta, "{p:?} vs {eta}");
    }
    // c0/static within the default bound, and what the fit reports
    let r = instant_to_static(terms);
    assert!(r > 1.0 && r <= 5.0 * (1.0 + 1e-12), "c0/static {r}");
    assert_eq!(fit.max_instant_to_static, 5.0);
    assert!((fit.instant_to_static() / r - 1.0).abs() < 1e-9);
    // a flat loss factor over a factor 3 in frequency needs no relaxation far from it: the
    // stiffness lost is a modest share of the bound, not the bound (81 000× before issue 20)
    assert!(r < 2.0, "c0/static {r}");
}

#[test]
fn constant_loss_factor_check_exits_0_with_modes_near_the_elastic_ones() {
    let w = Work::new();
    w.write(
        "flat.toml",
        &paper_with("fit = { hz = [10, 20, 30], loss_factor = [0.1, 0.1, 0.1] }"),
    );
    let out = w.ok(&["check", "flat.toml"]);
    let elastic = table(&out, "elastic natural frequencies");
    let hereditary = table(&out, "hereditary natural frequencies");
    assert_eq!(elastic.len(), 10, "{out}");
    assert_eq!(hereditary.len(), elastic.len(), "{out}");
    for (e, h) in elastic.iter().zip(&hereditary) {
        // the mounts' modes sit in the datasheet's band: the kernel softens them by |1 − F|
        // there, about 10 %, as a loss factor 0.1 with little dispersion does
        let shift = h[1] / e[1];
        assert!(
            (0.85..=1.0).contains(&shift),
            "mode {}: {} Hz against elastic {} Hz\n{out}",
            h[0],
            h[1],
            e[1]
        );
    }
    // c0/static printed for every hereditary material, within the bound for the fitted one
    let lines: Vec<&str> = out.lines().filter(|l| l.contains("c0/static = ")).collect();
    assert_eq!(lines.len(), 2, "{out}");
    // (materials are listed by name: the absorber's first, the fitted mount's second)
    assert!(
        lines[1].contains("(fitted within max_instant_to_static = 5)"),
        "{out}"
    );
    let r = value_after(lines[1], "c0/static = 1/(1 − ∫R) = ");
    assert!(r > 1.0 && r < 2.0, "{out}");
    // the highest hereditary mode
    let top = hereditary.iter().map(|r| r[1]).fold(0.0f64, f64::max);
    let line = out
        .lines()
        .find(|l| l.starts_with("highest hereditary mode"))
        .unwrap();
    let f = num(line
        .split(" at ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap());
    assert!((f / top - 1.0).abs() < 1e-3, "{line} vs {top}");
    assert!(!out.contains("more than a factor 2"), "{out}");
    assert!(!out.contains("the highest forcing frequency"), "{out}");
}

#[test]
fn low_loss_factor_keeps_the_mode_within_ten_percent_of_the_elastic_one() {
    let case = load(&sdof_with(
        "fit = { hz = [10, 20, 30], loss_factor = [0.03, 0.03, 0.03] }",
    ));
    let (kernel, fit) = fitted(&case, "spring");
    assert!(fit.worst_misfit <= 0.02, "{fit:?}");
    let model = Model::build(&case).unwrap();
    let modes = complex_modes(&model, &ModeSettings::default()).unwrap();
    assert_eq!(modes.len(), 1);
    let f = modes[0].f_hz();
    assert!(
        (f / SDOF_ELASTIC_HZ - 1.0).abs() <= 0.10,
        "hereditary mode {f} Hz against the elastic {SDOF_ELASTIC_HZ} Hz"
    );
    assert!((modes[0].elastic_hz / SDOF_ELASTIC_HZ - 1.0).abs() < 1e-9);
    // the root is the single oscillator's, solved here
    let w = sdof_root(100.0, 1e5, kernel.terms());
    assert!(
        (modes[0].omega - w).norm() < 1e-8 * w.norm(),
        "{} vs {w}",
        modes[0].omega
    );
    // and `check` says so without a warning of the fit
    let wk = Work::new();
    wk.write(
        "low.toml",
        &sdof_with("fit = { hz = [10, 20, 30], loss_factor = [0.03, 0.03, 0.03] }"),
    );
    let out = wk.ok(&["check", "low.toml"]);
    assert!(out.contains("warnings: none"), "{out}");
    let h = table(&out, "hereditary natural frequencies");
    assert!((h[0][1] / SDOF_ELASTIC_HZ - 1.0).abs() <= 0.10, "{out}");
}

#[test]
fn a_rising_loss_factor_with_its_rising_ratio_fits() {
    // η 0.10 → 0.12 while the ratio rises 1.20 → 1.33 (refused before issue 20 at 7.2 %)
    for fit in [
        "fit = { hz = [10, 100], loss_factor = [0.10, 0.12], dynamic_to_static = [1.20, 1.33] }",
        "fit = { hz = [10, 30, 100], loss_factor = [0.10, 0.11, 0.12], dynamic_to_static = [1.20, 1.27, 1.33] }",
    ] {
        let case = load(&sdof_with(fit));
        let (kernel, f) = fitted(&case, "spring");
        assert!(f.worst_misfit <= 0.05, "{fit}: {f:?}");
        for p in &f.points {
            let (eta, ratio) = eta_ratio(kernel.terms(), p.hz);
            let v = match p.quantity.key() {
                "loss_factor" => eta,
                _ => ratio,
            };
            assert!(
                (v / p.data - 1.0).abs() <= 0.05,
                "{fit}: {} at {} Hz: {v} vs {}",
                p.quantity.key(),
                p.hz,
                p.data
            );
        }
        assert!(instant_to_static(kernel.terms()) <= 5.0 * (1.0 + 1e-12));
    }
}

#[test]
fn a_single_frequency_datasheet_is_fitted_under_its_stated_assumption() {
    let text = sdof_with("fit = { hz = [10], loss_factor = [0.1], dynamic_to_static = [1.3] }");
    let case = load(&text);
    let (kernel, fit) = fitted(&case, "spring");
    assert_eq!(
        fit.assumption,
        Some(Assumption::ConstantLossFactor {
            hz: 10.0,
            decades: 1.0
        })
    );
    let terms = kernel.terms();
    let (eta, ratio) = eta_ratio(terms, 10.0);
    assert!((eta / 0.1 - 1.0).abs() <= 0.02, "η {eta}");
    assert!((ratio / 1.3 - 1.0).abs() <= 0.02, "ratio {ratio}");
    // the assumption: η constant over a decade either side, to the misfit limit
    for k in -4..=4 {
        let hz = 10.0 * 10f64.powf(f64::from(k) / 4.0);
        let (eta, _) = eta_ratio(terms, hz);
        assert!((eta / 0.1 - 1.0).abs() <= 0.05, "η({hz} Hz) = {eta}");
    }
    assert!(instant_to_static(terms) <= 5.0 * (1.0 + 1e-12));
    let w = Work::new();
    w.write("one.toml", &text);
    let out = w.ok(&["check", "one.toml"]);
    assert!(
        out.contains("assumed: a datasheet at one frequency: its loss factor is assumed constant over 1 decade either side, 1–100 Hz"),
        "{out}"
    );
}

#[test]
fn max_instant_to_static_bounds_the_fit() {
    let fit = "fit = { hz = [10, 20, 30], loss_factor = [0.1, 0.1, 0.1] }";
    for bound in [1.2, 2.0, 20.0] {
        let text = sdof_with(&format!("{fit}\nmax_instant_to_static = {bound}"));
        match Case::parse(Path::new("case.toml"), &text) {
            Ok(case) => {
                let (kernel, f) = fitted(&case, "spring");
                let r = instant_to_static(kernel.terms());
                assert!(r <= bound * (1.0 + 1e-12), "bound {bound}: c0/static {r}");
                assert_eq!(f.max_instant_to_static, bound);
                assert!(f.range_misfit <= 0.05);
            }
            // a bound too tight for the datasheet is a refusal naming the bound
            Err(e) => {
                let s = e.to_string();
                assert!(
                    s.contains("max_instant_to_static = 1.2") && s.contains("the best ("),
                    "bound {bound}: {s}"
                );
            }
        }
    }
    // a loss factor 0.1 over a factor 3 in frequency cannot come with c0/static 1.05: the
    // kernel's whole relaxation ∫R ≤ 0.048 cannot make Im F/(1 − Re F) reach 0.1 over a band
    let text = sdof_with(&format!("{fit}\nmax_instant_to_static = 1.05"));
    let Err(e) = Case::parse(Path::new("case.toml"), &text) else {
        panic!("c0/static 1.05 must be refused")
    };
    let d = e.diagnostic().unwrap();
    assert_eq!(d.key, "materials.spring.fit", "{e}");
    assert!(
        d.message
            .contains("no admissible Rzhanitsyn–Koltunov kernel")
            && d.message.contains("max_instant_to_static = 1.05")
            && d.message.contains("the best ("),
        "{e}"
    );
}

#[test]
fn check_warns_of_a_fitted_material_that_moves_a_mode_or_puts_it_far_above_the_forcing() {
    let w = Work::new();
    // a datasheet that needs all of c0/static = 5, on a spring given by its instantaneous c0:
    // in the band the spring is far softer than c0, the mode falls below half its elastic value
    let rising =
        "fit = { hz = [10, 100], loss_factor = [0.10, 0.12], dynamic_to_static = [1.20, 1.33] }";
    w.write("soft.toml", &sdof_with(rising));
    let out = w.ok(&["check", "soft.toml"]);
    let e = table(&out, "elastic natural frequencies");
    let h = table(&out, "hereditary natural frequencies");
    assert!(h[0][1] / e[0][1] < 0.5, "{out}");
    assert!(
        out.contains("mode 1 at ") && out.contains("more than a factor 2"),
        "{out}"
    );
    assert!(
        out.contains("with the fitted material spring (c0/static 5)"),
        "{out}"
    );
    // the same spring stiff enough that its elastic mode (c0 = 6.3165e6 N/m: 40 Hz) is more
    // than 10× the 3 Hz forcing: the warning names the step it costs, 1/(20 · 40 Hz)
    let c0 = 100.0 * (2.0 * std::f64::consts::PI * 40.0f64).powi(2);
    let text = sdof_with(rising).replace(
        "stiffness = [1.0e5, 0.0, 0.0]",
        &format!("stiffness = [{c0}, 0.0, 0.0]"),
    );
    w.write("stiff.toml", &text);
    let out = w.ok(&["check", "stiff.toml"]);
    let line = out
        .lines()
        .find(|l| l.contains("the highest forcing frequency 3 Hz"))
        .unwrap_or_else(|| panic!("{out}"));
    assert!(line.contains("(elastic 40 Hz"), "{line}");
    assert!(line.contains("dt <= 1.250e-3 s"), "{line}");
    // a case without a fitted material: no such warnings
    let out = w.ok(&["check", "cases/sdof.toml"]);
    assert!(out.contains("warnings: none"), "{out}");
    assert!(out.contains("highest hereditary mode: mode 1 at "), "{out}");
    assert!(out.contains("c0/static = 1/(1 − ∫R) = "), "{out}");
}

#[test]
fn an_impossible_datasheet_is_refused_with_the_best_kernel_and_its_misfit() {
    let w = Work::new();
    w.write(
        "bad.toml",
        &paper_with("fit = { hz = [10.0, 50.0, 100.0], loss_factor = [0.5, 0.01, 0.5] }"),
    );
    let err = w.fails(&["check", "bad.toml"], EXIT_BAD_INPUT);
    assert!(err.contains("`materials.mount.fit`"), "{err}");
    assert!(err.contains("reproduces the data to 5 %"), "{err}");
    // the best kernel: its terms and c0/static, then where and by how much it misses
    let best = err.split("the best (").nth(1).expect("the best kernel");
    assert!(best.contains("A = ") && best.contains("alpha = ") && best.contains("beta = "));
    let r = num(best
        .split("c0/static ")
        .nth(1)
        .unwrap()
        .split(')')
        .next()
        .unwrap());
    assert!(r > 1.0 && r <= 5.0 * (1.0 + 1e-6), "{err}");
    let pct = num(best
        .split(" by ")
        .nth(1)
        .unwrap()
        .split(" %")
        .next()
        .unwrap());
    assert!(pct > 5.0, "{err}");
}

/// The shipped `cases/skid_datasheet.toml` (issue 20, item 4): mounts from a constant-η
/// datasheet given by their static stiffness, an absorber spring from a Prony card. `check`
/// shows both materials and no warning of the fit; a short `simulate` and `response` run; and
/// the two engines agree at the running speed and at the vertical mode as on the other shipped
/// cases (every channel to 1e−3, SPEC §4).
#[test]
fn the_skid_datasheet_case_checks_runs_and_agrees_in_both_domains() {
    let w = Work::new();
    let path = "cases/skid_datasheet.toml";
    let out = w.ok(&["check", path]);
    // the mount: fitted within 2 % over its range, c0/static within the default bound
    let misfit = value_after(&out, "over its range ");
    assert!(misfit <= 2.0, "{out}");
    let r = value_after(&out, "c0/static = 1/(1 − ∫R) = ");
    assert!(r > 1.0, "{out}");
    let mount = out
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("mount: "))
        .find(|l| l.contains("c0/static = "))
        .unwrap();
    assert!(
        mount.contains("(fitted within max_instant_to_static = 5)"),
        "{mount}"
    );
    let r = num(mount
        .split("= ")
        .nth(2)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap());
    assert!(r > 1.0 && r < 2.0, "{mount}");
    // the absorber spring: the Prony series' terms A = g/τ, β = 1/τ, c0/static 1/(1 − Σg)
    assert!(out.contains("term 1: A = 4, alpha = 1, beta = 50"), "{out}");
    assert!(
        out.contains("term 2: A = 20, alpha = 1, beta = 500"),
        "{out}"
    );
    assert!(out.contains("c0/static = 1/(1 − ∫R) = 1.1364\n"), "{out}");
    // the static stiffness is c0 (1 − ∫R): c0 = 3.8e5 · c0/static
    let c0 = out
        .lines()
        .find_map(|l| l.split("support mount1: static_stiffness (relaxed, c0 (1 − ∫R)) given; instantaneous stiffness c0 = [").nth(1))
        .map(|v| num(v.split(',').next().unwrap()))
        .unwrap_or_else(|| panic!("{out}"));
    // (c0/static is printed to 5 digits)
    assert!(
        (c0 / (2.0e5 * r) - 1.0).abs() < 1e-4,
        "{c0} vs {}",
        2.0e5 * r
    );
    assert!(
        !out.contains("more than a factor 2") && !out.contains("highest forcing"),
        "{out}"
    );
    // a short simulate and the response
    w.ok(&["simulate", path, "--duration", "0.2", "-o", "s.csv", "-q"]);
    let (head, rows) = csv_table(&w.read("s.csv"));
    assert!(head.iter().any(|h| h.contains("DE")), "{head:?}");
    // every 5th step of 2e-4 s over 0.2 s
    assert!(
        rows.len() >= 200 && rows.len() <= 202,
        "{} rows",
        rows.len()
    );
    assert!(rows.iter().flatten().all(|v| num(v).is_finite()));
    w.ok(&["response", path, "-o", "r.csv"]);
    let (_, rows) = csv_table(&w.read("r.csv"));
    assert_eq!(rows.len(), 381);
    // time against frequency domain, as for the other shipped cases
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap();
    let case = load(&text);
    let model = Model::build(&case).unwrap();
    let modes = complex_modes(&model, &ModeSettings::default()).unwrap();
    let vertical = modes
        .iter()
        .find(|m| model.names()[m.dominant] == "z")
        .expect("a vertical mode")
        .f_hz();
    let settings = rheodyn::steady::ValidateSettings {
        tolerance: 1e-3,
        ..rheodyn::steady::ValidateSettings::default()
    };
    for f in [24.75, vertical] {
        let r = rheodyn::steady::validate_at(&model, f, &settings)
            .unwrap_or_else(|e| panic!("skid at {f} Hz: {e}"));
        assert!(r.settled, "skid at {f} Hz: transient not confirmed dead");
        assert!(
            r.max_error <= 1e-3,
            "skid at {f} Hz: max error {:e} ({:?})",
            r.max_error,
            r.worst()
        );
    }
}
