//! References are closed forms written here, independently of the module's formulas.

use super::*;
use std::f64::consts::PI;

const A: f64 = 150.0;
const D: f64 = 0.011;
const T0: f64 = 0.05;

fn pulse(shape: PulseShape) -> Pulse {
    Pulse {
        shape,
        peak_m_s2: A,
        duration_s: D,
        start_s: T0,
    }
}

/// `max(x, 0)`: the ramp of the superpositions below.
fn ramp(x: f64) -> f64 {
    x.max(0.0)
}

/// (v, u) of a half-sine, piecewise by hand.
fn half_sine_ref(tau: f64) -> (f64, f64) {
    if tau <= 0.0 {
        (0.0, 0.0)
    } else if tau <= D {
        let c = A * D / PI;
        (
            c * (1.0 - (PI * tau / D).cos()),
            c * (tau - D / PI * (PI * tau / D).sin()),
        )
    } else {
        let dv = 2.0 * A * D / PI;
        (dv, A * D * D / PI + dv * (tau - D))
    }
}

/// (v, u) of a terminal-peak sawtooth.
fn sawtooth_ref(tau: f64) -> (f64, f64) {
    if tau <= 0.0 {
        (0.0, 0.0)
    } else if tau < D {
        (A * tau * tau / (2.0 * D), A * tau.powi(3) / (6.0 * D))
    } else {
        (A * D / 2.0, A * D * D / 6.0 + A * D / 2.0 * (tau - D))
    }
}

/// (a, v, u) of a trapezoid as four ramps: `a = (A/r)[R(τ) − R(τ−r) − R(τ−D+r) + R(τ−D)]`,
/// each term integrated once (`R²/2`) and twice (`R³/6`); valid at every τ.
fn trapezoid_ref(tau: f64, r: f64) -> (f64, f64, f64) {
    let terms = [(1.0, 0.0), (-1.0, r), (-1.0, D - r), (1.0, D)];
    let (mut a, mut v, mut u) = (0.0, 0.0, 0.0);
    for (sign, at) in terms {
        let x = ramp(tau - at);
        a += sign * A / r * x;
        v += sign * A / r * x * x / 2.0;
        u += sign * A / r * x.powi(3) / 6.0;
    }
    (a, v, u)
}

fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} (difference {}, tolerance {tol})",
        (got - want).abs()
    );
}

/// Times before, within and after a pulse (as τ), including the pulse's ends.
fn taus() -> Vec<f64> {
    let mut v = vec![-0.01, -1e-9, 0.0, D, 1.5 * D, 10.0 * D];
    v.extend((1..40).map(|i| D * i as f64 / 40.0 + 1e-5));
    v
}

#[test]
fn half_sine_matches_its_closed_form_integrals() {
    let p = pulse(PulseShape::HalfSine);
    for tau in taus() {
        let t = T0 + tau;
        let tau = t - T0; // the instant asked, as the pulse sees it
        let m = p.motion(t);
        let (v, u) = half_sine_ref(tau);
        let a = if (0.0..=D).contains(&tau) {
            A * (PI * tau / D).sin()
        } else {
            0.0
        };
        close(m.acceleration, a, 1e-9 * A, &format!("a at τ = {tau}"));
        close(m.velocity, v, 1e-12 * A * D, &format!("v at τ = {tau}"));
        close(
            m.displacement,
            u,
            1e-12 * A * D * D,
            &format!("u at τ = {tau}"),
        );
    }
}

#[test]
fn sawtooth_matches_its_closed_form_integrals() {
    let p = pulse(PulseShape::Sawtooth);
    for tau in taus() {
        let t = T0 + tau;
        let tau = t - T0; // the instant asked, as the pulse sees it
        let m = p.motion(t);
        let (v, u) = sawtooth_ref(tau);
        let a = if (0.0..D).contains(&tau) {
            A * tau / D
        } else {
            0.0
        };
        close(m.acceleration, a, 1e-9 * A, &format!("a at τ = {tau}"));
        close(m.velocity, v, 1e-12 * A * D, &format!("v at τ = {tau}"));
        close(
            m.displacement,
            u,
            1e-12 * A * D * D,
            &format!("u at τ = {tau}"),
        );
    }
}

#[test]
fn trapezoid_matches_a_superposition_of_ramps() {
    for r in [0.1 * D, 0.25 * D, 0.5 * D] {
        let p = pulse(PulseShape::Trapezoid { rise_s: r });
        let mut ts = taus();
        ts.extend([r, D - r, 0.5 * r, D - 0.5 * r]);
        for tau in ts {
            let t = T0 + tau;
            let tau = t - T0;
            let m = p.motion(t);
            let (a, v, u) = trapezoid_ref(tau, r);
            let what = format!("r = {r}, τ = {tau}");
            close(m.acceleration, a, 1e-9 * A, &format!("a, {what}"));
            close(m.velocity, v, 1e-11 * A * D, &format!("v, {what}"));
            close(m.displacement, u, 1e-11 * A * D * D, &format!("u, {what}"));
        }
    }
}

#[test]
fn trapezoid_without_rise_is_the_rectangular_pulse() {
    let p = pulse(PulseShape::Trapezoid { rise_s: 0.0 });
    for tau in taus() {
        let t = T0 + tau;
        let tau = t - T0; // the instant asked, as the pulse sees it
        let m = p.motion(t);
        // a = A H(τ) − A H(τ − D), once and twice integrated
        let a = if (0.0..D).contains(&tau) { A } else { 0.0 };
        let v = A * ramp(tau) - A * ramp(tau - D);
        let u = A * ramp(tau).powi(2) / 2.0 - A * ramp(tau - D).powi(2) / 2.0;
        close(m.acceleration, a, 0.0, &format!("a at τ = {tau}"));
        close(m.velocity, v, 1e-12 * A * D, &format!("v at τ = {tau}"));
        close(
            m.displacement,
            u,
            1e-12 * A * D * D,
            &format!("u at τ = {tau}"),
        );
    }
}

fn all_shapes() -> Vec<PulseShape> {
    vec![
        PulseShape::HalfSine,
        PulseShape::Sawtooth,
        PulseShape::Trapezoid { rise_s: 0.2 * D },
        PulseShape::Trapezoid { rise_s: 0.5 * D },
        PulseShape::Trapezoid { rise_s: 0.0 },
    ]
}

#[test]
fn pulses_are_continuous_at_their_ends() {
    let eps = 1e-9 * D;
    for shape in all_shapes() {
        let p = pulse(shape);
        for edge in [T0, T0 + D] {
            let (before, after) = (p.motion(edge - eps), p.motion(edge + eps));
            // |a| ≤ A and |v| ≤ A·D: a jump would be far larger than these bounds
            close(
                after.velocity,
                before.velocity,
                2.0 * A * eps * 1.001,
                &format!("v, {shape:?} at {edge}"),
            );
            close(
                after.displacement,
                before.displacement,
                2.0 * A * D * eps * 1.001,
                &format!("u, {shape:?} at {edge}"),
            );
        }
    }
}

#[test]
fn velocity_changes_are_the_stated_formulas() {
    let r = 0.3 * D;
    let cases = [
        (PulseShape::HalfSine, 2.0 * A * D / PI),
        (PulseShape::Sawtooth, A * D / 2.0),
        (PulseShape::Trapezoid { rise_s: r }, A * (D - r)),
        (PulseShape::Trapezoid { rise_s: 0.0 }, A * D),
    ];
    for (shape, dv) in cases {
        let p = pulse(shape);
        close(
            p.velocity_change(),
            dv,
            1e-12 * dv,
            &format!("ΔV of {shape:?}"),
        );
        for t in [T0 + 1.001 * D, T0 + 2.0 * D, T0 + 100.0 * D] {
            let m = p.motion(t);
            close(m.velocity, dv, 1e-12 * dv, &format!("v after {shape:?}"));
            close(m.acceleration, 0.0, 1e-9 * A, &format!("a after {shape:?}"));
        }
    }
}

/// Composite Simpson of `f` over `[a, b]` with `n` (even) panels.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n)
        .map(|i| f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    h / 3.0 * (f(a) + inner + f(b))
}

#[test]
fn simpson_of_the_acceleration_is_the_velocity_and_of_the_velocity_the_displacement() {
    for shape in all_shapes() {
        let p = pulse(shape);
        let r = match shape {
            PulseShape::Trapezoid { rise_s } => rise_s,
            _ => 0.0,
        };
        // the smooth pieces, each ended just short of its breakpoint (the sawtooth's drop)
        let mut cuts = vec![T0 - 0.3 * D, T0, T0 + r, T0 + D - r, T0 + D, T0 + 2.0 * D];
        cuts.dedup();
        for w in cuts.windows(2) {
            let (a, b) = (w[0] + 1e-12 * D, w[1] - 1e-12 * D);
            let what = format!("{shape:?} on [{a}, {b}]");
            let dv = simpson(|t| p.motion(t).acceleration, a, b, 200);
            close(
                dv,
                p.motion(b).velocity - p.motion(a).velocity,
                1e-9 * A * D,
                &format!("∫a, {what}"),
            );
            let du = simpson(|t| p.motion(t).velocity, a, b, 200);
            close(
                du,
                p.motion(b).displacement - p.motion(a).displacement,
                1e-9 * A * D * D,
                &format!("∫v, {what}"),
            );
        }
    }
}

#[test]
fn pulse_check_names_what_is_invalid() {
    assert_eq!(pulse(PulseShape::HalfSine).check(), Ok(()));
    assert_eq!(
        pulse(PulseShape::Trapezoid { rise_s: D / 2.0 }).check(),
        Ok(())
    );
    let bad = [
        (
            Pulse {
                duration_s: 0.0,
                ..pulse(PulseShape::HalfSine)
            },
            "duration_s",
        ),
        (
            Pulse {
                duration_s: f64::NAN,
                ..pulse(PulseShape::HalfSine)
            },
            "duration_s",
        ),
        (
            Pulse {
                peak_m_s2: f64::INFINITY,
                ..pulse(PulseShape::Sawtooth)
            },
            "peak_m_s2",
        ),
        (
            Pulse {
                start_s: -1.0,
                ..pulse(PulseShape::Sawtooth)
            },
            "start_s",
        ),
        (pulse(PulseShape::Trapezoid { rise_s: 0.6 * D }), "rise_s"),
        (pulse(PulseShape::Trapezoid { rise_s: -1e-3 }), "rise_s"),
    ];
    for (p, key) in bad {
        let e = p.check().expect_err(key);
        assert!(e.contains(key), "{e}");
    }
}

// records (sampled accelerations) and the files they are read from
mod records;
