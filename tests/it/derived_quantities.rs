//! Support forces, foundation forces and absorber strokes (SPEC §1 derived quantities) in both
//! engines, against references written independently of the model code:
//! * frequency domain: the classic two-mass system (hereditary main spring, hereditary and
//!   viscous absorber) solved in closed form by hand;
//! * time domain: the force of a hereditary, viscous single-DOF spring against a direct hand
//!   convolution of the sampled piecewise-linear elongation with the kernel (composite
//!   Simpson on the substitution `s = u^{1/α}`, which removes the weak singularity) on a small
//!   run;
//! * a physical invariant: at steady state the foundation force balances the applied loads
//!   minus the inertia of every mass, in the time-domain fit of the paper machine.

use std::f64::consts::PI;

use crate::common;
use num_complex::Complex64;

use common::catalogue::{paper_machine, RkParams, Sdof, TwoMass};
use common::kernel_image::fourier;
use rheodyn::frequency::Channels;
use rheodyn::frequency::FrequencyWorkspace;
use rheodyn::model::{Model, Rotor};
use rheodyn::settings::HistoryMethod;
use rheodyn::settings::{TimeSettings, TimeStep, Tolerance};
use rheodyn::steady::{validate_at, ValidateSettings};
use rheodyn::time::{DerivedQuantities, Integrator};

fn params(a: f64, alpha: f64, beta: f64) -> RkParams {
    RkParams { a, alpha, beta }
}

fn channel(ch: &Channels, y: &nalgebra::DVector<Complex64>, name: &str) -> Complex64 {
    let j = ch
        .index(name)
        .unwrap_or_else(|| panic!("no channel {name} in {:?}", ch.channels));
    y[j]
}

#[test]
fn two_mass_forces_and_stroke_against_closed_form() {
    let k1p = params(0.02, 0.2, 0.1);
    let k2p = params(0.005, 0.1, 0.05);
    let sys = TwoMass {
        kernel1: Some(k1p),
        kernel2: Some(k2p),
        damping2: 3.0,
        ..TwoMass::classic()
    };
    let case = sys.case();
    let model = Model::build(&case).expect("the model assembles");
    let ch = Channels::new(&model);
    let mut ws = FrequencyWorkspace::new(&model);
    for f in [5.0, 11.5, 12.0, 12.5, 20.0] {
        let w = 2.0 * PI * f;
        // by hand: c2 from the tuning rule m2 ω_t² = c2 Re[1 − F2(ω_t)]
        let wt = 2.0 * PI * sys.tuned_hz;
        // the kernel images from the mpmath table (tests/it/common/kernel_image.rs)
        let c2 = sys.m2 * wt * wt / (1.0 - fourier(Some(k2p), sys.tuned_hz)).re;
        let z1 = sys.k1 * (1.0 - fourier(Some(k1p), f));
        let z2 = c2 * (1.0 - fourier(Some(k2p), f)) - Complex64::i() * w * sys.damping2;
        // [z1 + z2 − ω²m1, −z2; −z2, z2 − ω²m2] X = [iF, 0]
        let a11 = z1 + z2 - w * w * sys.m1;
        let a22 = z2 - w * w * sys.m2;
        let det = a11 * a22 - z2 * z2;
        let load = Complex64::i() * sys.force;
        let x1 = load * a22 / det;
        let x2 = load * z2 / det;
        let q = ws.solve(&model, f, 1).expect("solve");
        let y = ch.complex(&model, w, &q);
        let scale_x = x1.norm().max(x2.norm());
        let close = |a: Complex64, b: Complex64, scale: f64, what: &str| {
            assert!(
                (a - b).norm() <= 1e-11 * scale,
                "{f} Hz {what}: {a} against {b}"
            );
        };
        close(channel(&ch, &y, "body.x"), x1, scale_x, "body.x");
        close(channel(&ch, &y, "T.1"), x2, scale_x, "T.1");
        close(channel(&ch, &y, "T.1.stroke"), x2 - x1, scale_x, "stroke");
        let force = z1 * x1;
        close(
            channel(&ch, &y, "support1.x.force"),
            force,
            force.norm(),
            "force",
        );
        close(
            channel(&ch, &y, "foundation.x.force"),
            force,
            force.norm(),
            "found.",
        );
        // the foundation takes the load minus the inertia of both masses
        let balance = load + w * w * (sys.m1 * x1 + sys.m2 * x2);
        close(force, balance, force.norm(), "balance");
    }
}

/// `∫_a^b e^{−βs} s^{α−1} g(s) ds` with `s = u^{1/α}`: `(1/α) ∫ e^{−β u^{1/α}} g(u^{1/α}) du`,
/// composite Simpson on 2·`n` panels.
fn singular_integral(alpha: f64, beta: f64, a: f64, b: f64, g: impl Fn(f64) -> f64) -> f64 {
    let (ua, ub) = (a.powf(alpha), b.powf(alpha));
    let n = 64;
    let du = (ub - ua) / (2 * n) as f64;
    let f = |u: f64| {
        let s = u.powf(1.0 / alpha);
        (-beta * s).exp() * g(s)
    };
    let mut sum = f(ua) + f(ub);
    for i in 1..2 * n {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(ua + i as f64 * du);
    }
    sum * du / 3.0 / alpha
}

#[test]
fn time_domain_support_force_is_the_hand_convolution() {
    let kp = params(0.05, 0.3, 0.5);
    let sys = Sdof {
        damping: 40.0,
        kernel: Some(kp),
        speed_hz: 5.0,
        ..Sdof::reference()
    };
    let model = Model::build(&sys.case()).expect("the model assembles");
    let h = 2e-3;
    let steps = 150;
    for history in [
        HistoryMethod::Direct,
        HistoryMethod::Fast(Tolerance::new(1e-12).expect("tolerance")),
    ] {
        let mut integ = Integrator::new(
            &model,
            Rotor::Constant {
                speed_hz: sys.speed_hz,
            },
            TimeSettings::new(
                TimeStep::new(h).expect("step"),
                steps as f64 * h,
                history,
                1,
            )
            .expect("time settings"),
        )
        .expect("integrator");
        let mut derived = DerivedQuantities::new(&model, &integ);
        assert_eq!(derived.force_names, ["spring.x"]);
        assert_eq!(derived.foundation_names(), ["foundation.x"]);
        let mut s = integ.initial_state();
        let mut xs = vec![0.0];
        let mut out = vec![0.0; derived.len()];
        let mut worst = 0.0f64;
        let mut peak = 0.0f64;
        for n in 1..=steps {
            assert!(integ.step(&mut s));
            derived.evaluate(&integ, &s, &mut out);
            xs.push(s.q[0]);
            // Δ piecewise linear on the grid; s = t_n − τ, interval j covers s ∈ [jh, (j+1)h]
            let mut memory = 0.0;
            for j in 0..n {
                let (xa, xb) = (xs[n - j], xs[n - j - 1]);
                let (sa, sb) = (j as f64 * h, (j + 1) as f64 * h);
                memory += kp.a
                    * singular_integral(kp.alpha, kp.beta, sa, sb, |x| {
                        xa + (xb - xa) * (x - sa) / h
                    });
            }
            let hand = sys.stiffness * (s.q[0] - memory) + sys.damping * s.v[0];
            worst = worst.max((out[0] - hand).abs());
            peak = peak.max(hand.abs());
            assert_eq!(out[0], out[1], "foundation total of one support");
        }
        eprintln!("{history:?}: max |f − hand| = {worst:.3e} of peak {peak:.3e} N");
        assert!(worst <= 1e-9 * peak, "{history:?}: {worst:e} of {peak:e}");
    }
}

#[test]
fn foundation_balances_loads_minus_inertia_in_the_time_domain() {
    let case = paper_machine();
    let model = Model::build(&case).expect("the model assembles");
    let speed = 18.79;
    let w = 2.0 * PI * speed;
    let r = validate_at(&model, speed, &ValidateSettings::default()).expect("validate");
    let get = |name: &str| {
        r.channels
            .iter()
            .find(|c| c.name() == name)
            .unwrap_or_else(|| panic!("{name}"))
            .time
    };
    // x: body translation along x carries M0 and every absorber mass moves along x itself
    let m0 = case.body().mass;
    let mut inertia = Complex64::new(m0 * w * w, 0.0) * get("body.x");
    for a in case.absorbers() {
        inertia += Complex64::new(a.stages[0].mass * w * w, 0.0) * get(&format!("{}.1", a.name));
    }
    let loads: f64 = case
        .forces()
        .iter()
        .map(|f| match &f.kind {
            rheodyn::model::ForceKind::Harmonic {
                direction,
                amplitude,
            } => direction.x * amplitude,
            _ => 0.0,
        })
        .sum();
    let balance = Complex64::i() * loads + inertia;
    let found = get("foundation.x.force");
    let rel = (found - balance).norm() / found.norm();
    eprintln!(
        "{speed} Hz: foundation.x {:.6e} N, loads − inertia {:.6e} N, relative difference {rel:.2e}",
        found.norm(),
        balance.norm()
    );
    assert!(rel < 1e-3, "{rel:e}");
    assert_eq!(model.dim(), 10);
}
