//! Materials of several kernel terms and Prony series (issue 20 items 1–2; SPEC §1 "several
//! terms", §5): what the case keys make, what they refuse (file, line:column, key, the
//! formula), what `check` prints, the Prony fit for FE export, and `validate` on a
//! three-term case.

use crate::common;

use common::case_edits::*;
use num_complex::Complex64;
use rheodyn::kernel::prony::{fit_prony, PronySeries};
use rheodyn::kernel::{KernelTerm, RelaxationKernel};

const TERMS: &str = "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nterms = [{ A = 0.004, alpha = 0.1, beta = 0.05 }, { A = 0.5, alpha = 0.5, beta = 40.0 }, { A = 30.0, alpha = 1.0, beta = 400.0 }]";

fn mount(case: &rheodyn::model::Case) -> &rheodyn::model::Material {
    case.materials().iter().find(|m| m.name == "mount").unwrap()
}

fn three() -> RelaxationKernel {
    crate::common::catalogue::three_term_kernel()
}

#[test]
fn terms_and_prony_make_their_kernels() {
    let c = accepts(&[(MOUNT, TERMS)]);
    assert_eq!(mount(&c).kernel, three());
    // the single-term keys are the one-term case
    let one = accepts(&[(
        MOUNT,
        "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nterms = [{ A = 0.01, alpha = 0.1, beta = 0.05 }]",
    )]);
    assert_eq!(mount(&one).kernel, mount(&accepts(&[])).kernel);
    // Prony: Aᵢ = gᵢ/τᵢ, αᵢ = 1, βᵢ = 1/τᵢ exactly
    let p = accepts(&[(
        MOUNT,
        "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nprony = { g = [0.2, 0.1], tau_s = [0.01, 2.0] }",
    )]);
    let m = mount(&p);
    assert_eq!(
        m.kernel.terms(),
        &[
            KernelTerm {
                a: 0.2 / 0.01,
                alpha: 1.0,
                beta: 1.0 / 0.01
            },
            KernelTerm {
                a: 0.1 / 2.0,
                alpha: 1.0,
                beta: 1.0 / 2.0
            },
        ]
    );
    let series = m.prony.as_ref().expect("the series is kept");
    assert_eq!(
        (series.g(), series.tau_s()),
        (&[0.2, 0.1][..], &[0.01, 2.0][..])
    );
    assert!((m.kernel.integral() - 0.3).abs() < 1e-15);
    // F = Σ gᵢ/(1 − iωτᵢ)
    for w in [0.0, 3.0, 300.0] {
        let f = m.kernel.fourier(Complex64::new(w, 0.0));
        let e = 0.2 / Complex64::new(1.0, -w * 0.01) + 0.1 / Complex64::new(1.0, -w * 2.0);
        assert!((f - e).norm() <= 1e-15 * e.norm().max(1.0), "{f} vs {e}");
    }
}

#[test]
fn inadmissible_terms_are_refused_with_the_formula() {
    let d = rejects(
        &[(
            MOUNT,
            "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nterms = ‸[{ A = 0.01, alpha = 0.1, beta = 0.05 }, { A = 0.9, alpha = 1.0, beta = 1.0 }]",
        )],
        "materials.mount.terms",
        &["∫R = Σ Aᵢ·Γ(αᵢ)·βᵢ^(−αᵢ)", "0.01·Γ(0.1)·0.05^(−0.1) + 0.9·Γ(1)·1^(−1)", "1.028", "must be < 1"],
    );
    let _ = d;
    for (bad, key, says) in [
        (
            "{ A = 0.01, alpha = ‸1.5, beta = 0.05 }",
            "materials.mount.terms[1].alpha",
            "0 < alpha <= 1",
        ),
        (
            "{ A = ‸-0.01, alpha = 0.5, beta = 0.05 }",
            "materials.mount.terms[1].A",
            "A must be finite and > 0",
        ),
        (
            "{ A = 0.01, alpha = 0.5, beta = ‸0.0 }",
            "materials.mount.terms[1].beta",
            "beta must be finite and > 0",
        ),
        (
            "‸{ A = 0.01, alpha = 0.5 }",
            "materials.mount.terms[1].beta",
            "missing",
        ),
    ] {
        rejects(
            &[(
                MOUNT,
                &format!("[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nterms = [{{ A = 0.01, alpha = 0.1, beta = 0.05 }}, {bad}]"),
            )],
            key,
            &[says],
        );
    }
    rejects(
        &[(MOUNT, "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nA = ‸0.01\nterms = [{ A = 0.01, alpha = 0.1, beta = 0.05 }]")],
        "materials.mount.A",
        &["not both"],
    );
}

#[test]
fn bad_prony_series_are_refused() {
    let base = |g: &str, tau: &str| {
        format!("[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nprony = {{ g = {g}, tau_s = {tau} }}")
    };
    for (g, tau, key, says) in [
        (
            "‸[0.6, 0.5]",
            "[0.1, 1.0]",
            "materials.mount.prony.g",
            "Σ g = 1.1 must be < 1",
        ),
        (
            "[0.2, ‸0.0]",
            "[0.1, 1.0]",
            "materials.mount.prony.g",
            "g[1] must be finite and > 0",
        ),
        (
            "[0.2, 0.1]",
            "[0.1, ‸-1.0]",
            "materials.mount.prony.tau_s",
            "tau_s[1] must be finite and > 0",
        ),
        (
            "[0.2, 0.1]",
            "‸[0.1]",
            "materials.mount.prony.tau_s",
            "g has 2 values but tau_s has 1",
        ),
    ] {
        rejects(&[(MOUNT, &base(g, tau))], key, &[says]);
    }
}

/// The kernel as a Prony series over a band: the reported misfit is what the series' own
/// kernel gives against the original at frequencies of the band (checked here off the
/// fit's points), it shrinks with more terms, and a Prony kernel is fitted back closely.
#[test]
fn fit_prony_reports_its_misfit_over_the_band() {
    let k = three();
    let (lo, hi) = (1.0, 100.0);
    let mut last = f64::INFINITY;
    for n in [3, 6, 10] {
        let fit = fit_prony(&k, lo, hi, n).unwrap();
        let pk = fit.series.kernel().unwrap();
        let mut worst: f64 = 0.0;
        for i in 0..=97 {
            let f = lo * (hi / lo).powf((i as f64 + 0.37) / 98.0).min(hi);
            let w = 2.0 * std::f64::consts::PI * f;
            let e = k.fourier(Complex64::new(w, 0.0));
            worst = worst.max((pk.fourier(Complex64::new(w, 0.0)) - e).norm() / e.norm());
        }
        println!(
            "{n} terms: misfit {:.3e} (independent {worst:.3e}), Σg {}",
            fit.misfit,
            fit.series.g().iter().sum::<f64>()
        );
        assert!(
            worst <= fit.misfit * 1.05 + 1e-12,
            "{worst} > {}",
            fit.misfit
        );
        assert!(
            fit.misfit < last,
            "{n} terms: {} not below {last}",
            fit.misfit
        );
        last = fit.misfit;
    }
    assert!(last < 0.01, "10 terms over two decades miss by {last}");
    let sls = PronySeries::new(vec![0.25], vec![0.02])
        .unwrap()
        .kernel()
        .unwrap();
    let back = fit_prony(&sls, 1.0, 100.0, 4).unwrap();
    assert!(back.misfit < 1e-3, "{}", back.misfit);
    assert!(fit_prony(&k, 10.0, 1.0, 4).is_err());
    assert!(fit_prony(&RelaxationKernel::Elastic, 1.0, 10.0, 4).is_err());
}

fn rheodyn(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rheodyn"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run rheodyn");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn check_prints_every_term_and_the_prony_series() {
    let (status, out, err) = rheodyn(&["check", "cases/sdof_multi_term.toml", "--prony", "1,100"]);
    assert_eq!(status, 0, "{out}\n{err}");
    assert!(out.contains("spring: 3 terms"), "{out}");
    assert!(
        out.contains("term 2: A = 0.5, alpha = 0.5, beta = 40"),
        "{out}"
    );
    assert!(out.contains("∫R = Σ Aᵢ·Γ(αᵢ)·βᵢ^(−αᵢ) = 0.266470"), "{out}");
    assert!(out.contains("Prony series over 1 to 100 Hz"), "{out}");
    assert!(
        out.contains("    g = [") && out.contains("    tau_s = ["),
        "{out}"
    );
    // the Prony source of a material
    let dir = std::env::temp_dir().join(format!("rheodyn-multi-term-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(format!("{}/cases/sdof.toml", env!("CARGO_MANIFEST_DIR")))
        .unwrap()
        .replace(
            "A = 0.05\nalpha = 0.3\nbeta = 0.5",
            "prony = { g = [0.2, 0.1], tau_s = [0.01, 2.0] }",
        );
    let path = dir.join("prony.toml");
    std::fs::write(&path, text).unwrap();
    let (status, out, err) = rheodyn(&["check", path.to_str().unwrap()]);
    assert_eq!(status, 0, "{out}\n{err}");
    assert!(
        out.contains("from the Prony series g = [0.2, 0.1], tau_s = [0.01, 2] s"),
        "{out}"
    );
    assert!(
        out.contains("term 1: A = 20, alpha = 1, beta = 100"),
        "{out}"
    );
    for bad in ["1", "10,1", "a,b", "0,5"] {
        let (status, _, err) = rheodyn(&["check", "cases/sdof_multi_term.toml", "--prony", bad]);
        assert_eq!(status, 2, "--prony {bad}: {err}");
        assert!(err.contains("--prony"), "{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn validate_agrees_on_a_three_term_case() {
    let (status, out, err) = rheodyn(&["validate", "cases/sdof_multi_term.toml", "--at", "3"]);
    assert_eq!(status, 0, "{out}\n{err}");
    let last = out.lines().last().unwrap();
    let e: f64 = last.strip_prefix("max error ").unwrap().parse().unwrap();
    assert!(e <= 1e-3, "{out}");
}
