//! Run-up evaluation (SPEC §7, issue 9): order tracking against independent references.
//!
//! * the tracker on a synthetic signal whose order content is known exactly;
//! * at a settled constant speed, tracked amplitudes and phases against the frequency domain;
//! * on a slow ramp away from resonance, tracked amplitudes against the steady-state closed
//!   form, within a tolerance derived from the ramp rate;
//! * a fast passage through a resonance against an independent ODE solve (α = 1 kernel).

use std::f64::consts::PI;
use std::path::Path;

use num_complex::Complex64;
use rheodyn::channel::Channel;
use rheodyn::evaluation::{OrderTracker, RunUp};
use rheodyn::frequency::solve_response;
use rheodyn::frequency::Channels;
use rheodyn::model::{Case, Model, Rotor};
use rheodyn::settings::{HistoryMethod, TimeSettings, TimeStep};
use rheodyn::time::{Integrator, StepObserver, StepSignals};

/// Keeps every tracking row and, optionally, every step's value of one trace channel (its
/// combination of the step's signals).
struct Keep {
    run_up: RunUp,
    rows: Vec<Vec<f64>>,
    channel: Option<Vec<(usize, f64)>>,
    raw: Vec<(f64, f64, f64)>,
}

impl StepObserver for Keep {
    fn record(&mut self, _row: &[f64]) -> Result<(), String> {
        Ok(())
    }
    fn every_step(&self) -> bool {
        true
    }
    fn step(&mut self, s: &StepSignals<'_>) -> Result<(), String> {
        if let Some(c) = &self.channel {
            let v = c.iter().map(|&(j, x)| x * s.basis[j]).sum();
            self.raw.push((s.t, s.speed_hz, v));
        }
        if let Some(r) = self.run_up.step(s) {
            self.rows.push(r.to_vec());
        }
        Ok(())
    }
}

fn run(
    model: &Model,
    case: &Case,
    rotor: Rotor,
    dt: f64,
    duration: f64,
    raw: Option<&str>,
) -> Keep {
    let settings = TimeSettings::new(
        TimeStep::new(dt).unwrap(),
        duration,
        HistoryMethod::fast(1e-10).unwrap(),
        1000,
    )
    .unwrap();
    let integ = Integrator::new(model, rotor, settings).unwrap();
    let channels = integ.channels();
    let map = integ.trace_map();
    let mut keep = Keep {
        run_up: RunUp::new(model, &case.evaluation(), &integ),
        rows: Vec::new(),
        channel: raw.map(|p| map[channels.iter().position(|c| c.path == p).expect(p)].clone()),
        raw: Vec::new(),
    };
    let sol = integ.run(&mut keep);
    assert_eq!(sol.stop, rheodyn::time::StopReason::Completed);
    keep
}

// ------------------------------------------------------------------- (d) synthetic signal

/// A signal made of exactly the fitted functions is recovered to round-off, whatever the
/// speed programme (here a hold at rest, a quadratic ramp of the phase, two orders at once).
#[test]
fn tracker_recovers_known_order_content_exactly() {
    // two signals, and three channels: each signal, and a combination of both (the fit of a
    // combination is the same combination of the fits)
    let ch = vec![
        Channel::nested("y1", "m", "y1"),
        Channel::nested("y2", "N", "y2"),
        Channel::nested("y3", "N", "0.5 y1 - 2 y2"),
    ];
    let combos = vec![vec![(0, 1.0)], vec![(1, 1.0)], vec![(0, 0.5), (1, -2.0)]];
    let mut tr = OrderTracker::new(ch, combos, &[1, 2], 8);
    let h = 1e-4;
    // at rest for 0.5 s, then 0 → 60 Hz at 20 Hz/s
    let phase = |t: f64| {
        let r = (t - 0.5).max(0.0);
        2.0 * PI * 10.0 * r * r
    };
    let speed = |t: f64| 20.0 * (t - 0.5).max(0.0);
    // y1 = 2.5 cos(Φ − 0.7) + 0.3 cos(2Φ + 1.1) + 4 + 0.8 t
    // y2 = −1.5 sin(Φ) + 7 sin(2Φ + 0.2) − 3 + 2 t
    let signal = |t: f64, p: f64| {
        [
            2.5 * (p - 0.7).cos() + 0.3 * (2.0 * p + 1.1).cos() + 4.0 + 0.8 * t,
            -1.5 * p.sin() + 7.0 * (2.0 * p + 0.2).sin() - 3.0 + 2.0 * t,
        ]
    };
    let mut rows = Vec::new();
    let mut first_window = None;
    for n in 0..30_000 {
        let t = n as f64 * h;
        let p = phase(t);
        let y = signal(t, p);
        if let Some(r) = tr.step(t, speed(t), p, &y) {
            first_window.get_or_insert(p);
            rows.push(r.to_vec());
        }
    }
    // a window once the rotor has turned 8 whole revolutions (plus the step that starts the
    // 9th block), then one per revolution: Φ(3 s) = 2π·62.5 → blocks 0..61 complete
    let p0 = first_window.unwrap();
    assert!(
        (p0 / (2.0 * PI) - 8.0).abs() < 0.01,
        "first window at Φ = {p0}"
    );
    assert_eq!(rows.len(), 62 - 8 + 1);
    // row layout: per order [time, speed, (amp, phase) per channel]; y = A cos(kΦ + phase)
    // expected (A, phase°): order 1: y1 (2.5, −0.7 rad), y2 −1.5 sin Φ = 1.5 cos(Φ + π/2);
    // order 2: y1 (0.3, 1.1 rad), y2 7 sin(2Φ + 0.2) = 7 cos(2Φ + 0.2 − π/2)
    let c = |a: f64, ph: f64| Complex64::from_polar(a, -ph);
    let mix = |x: Complex64, y: Complex64| {
        let z = 0.5 * x - 2.0 * y;
        (z.norm(), -z.arg())
    };
    let want = [
        [
            (2.5, -0.7),
            (1.5, PI / 2.0),
            mix(c(2.5, -0.7), c(1.5, PI / 2.0)),
        ],
        [
            (0.3, 1.1),
            (7.0, 0.2 - PI / 2.0),
            mix(c(0.3, 1.1), c(7.0, 0.2 - PI / 2.0)),
        ],
    ];
    // tolerance: the sums hold up to 2.5e4 terms of size ≤ 10 and the window's Gram has a
    // condition number below 1e3 (cos, sin, 1 and t are near-orthogonal over whole
    // revolutions): round-off ≤ 1e4 · 1e3 · ε ≈ 2e-9 relative; a wrong fit is off by O(1)
    let mut worst = 0.0f64;
    for r in &rows {
        for (o, w) in want.iter().enumerate() {
            let b = o * 8;
            for (j, &(a, ph)) in w.iter().enumerate() {
                let amp = r[b + 2 + 2 * j];
                let deg = r[b + 3 + 2 * j];
                let got = Complex64::from_polar(amp, -deg.to_radians());
                let exp = Complex64::from_polar(a, -ph);
                worst = worst.max((got - exp).norm() / a);
            }
        }
        // the window's time is the mean time of its steps, its speed their mean speed
        assert!(r[0] > 0.5 && r[1] > 0.0 && r[8] == r[0] && r[9] == r[1]);
    }
    eprintln!(
        "synthetic: largest relative error {worst:e} over {} windows",
        rows.len()
    );
    assert!(worst < 2e-9, "largest relative error {worst:e}");
    // the last window: its mean speed is the speed at its mean time (a linear ramp)
    let last = rows.last().unwrap();
    assert!((last[1] - speed(last[0])).abs() < 1e-9 * last[1]);
}

// ------------------------------------------------------- (a) settled constant-speed hold

/// A well-damped machine: a 100 kg body on two hereditary paws with viscous damping and one
/// damped absorber, vertical x (only x kept), driven at 25 Hz.
const WELL_DAMPED: &str = r#"
title = "well-damped body, one absorber"
[body]
mass = 100.0
inertia = [10.0, 10.0, 10.0]
dofs = ["x"]
vertical = "x"
[materials.mount]
kernel = "rzhanitsyn-koltunov"
A = 1.0
alpha = 0.5
beta = 5.0
[[support]]
name = "paw1"
at = [0.0, 0.2, 0.0]
stiffness = [5.2e5, 0.0, 0.0]
damping = [300.0, 0.0, 0.0]
material = "mount"
[[support]]
name = "paw2"
at = [0.0, -0.2, 0.0]
stiffness = [5.2e5, 0.0, 0.0]
damping = [300.0, 0.0, 0.0]
material = "mount"
[[absorber]]
name = "A1"
at = [0.0, 0.0, 0.0]
axis = "x"
mass = [5.0]
tuned_hz = [30.0]
damping = [190.0]
[[force]]
name = "drive"
kind = "harmonic"
at = [0.0, 0.0, 0.0]
direction = "x"
amplitude = 100.0
phase_deg = 20.0
[rotor]
speed_hz = 25.0
[[observe]]
name = "top"
at = [0.0, 0.0, 0.3]
"#;

/// At a settled hold every tracked order-1 amplitude and phase is the frequency domain's
/// (SPEC §7): observed displacement, velocity, acceleration, support and foundation forces,
/// stroke, body and absorber coordinates.
#[test]
fn settled_hold_tracks_the_frequency_domain() {
    let case = Case::parse(Path::new("well_damped.toml"), WELL_DAMPED).unwrap();
    let model = Model::build(&case).unwrap();
    let f = 25.0;
    let w = 2.0 * PI * f;
    // 3 s: the slowest mode (15 Hz, ζ ≈ 0.08) decays as e^{−t/0.13 s}, so by the last window
    // (t ≈ 2.8 s) its transient is ~e^{−21} of the response; the memory's creep decays as
    // e^{−β t} t^{α−1} (β = 5/s) to ~1e-6 and the fit's drift terms absorb most of that
    let keep = run(
        &model,
        &case,
        Rotor::Constant { speed_hz: f },
        5e-5,
        3.0,
        None,
    );
    let last = keep.rows.last().expect("tracking rows");
    let tracker = keep.run_up.tracker();
    assert!((last[1] - f).abs() < 1e-12);
    let q = &solve_response(&model, &[f], 1)[0];
    let ch = Channels::new(&model);
    let y = ch.complex(&model, w, q);
    let freq = |name: &str| y[ch.index(name).unwrap_or_else(|| panic!("{name}"))];
    let minus_iw = Complex64::new(0.0, -w);
    let pairs: Vec<(&str, Complex64)> = vec![
        ("body/displacement/x", freq("body.x")),
        ("absorbers/A1/1/displacement", freq("A1.1")),
        ("observe/top/displacement/x", freq("top.x")),
        ("observe/top/velocity/x", minus_iw * freq("top.x")),
        (
            "observe/top/acceleration/x",
            minus_iw * minus_iw * freq("top.x"),
        ),
        ("supports/paw1/force/x", freq("paw1.x.force")),
        ("supports/paw2/force/x", freq("paw2.x.force")),
        ("foundation/force/x", freq("foundation.x.force")),
        ("absorbers/A1/1/stroke", freq("A1.1.stroke")),
    ];
    // Newmark's period error at ωh = 2π·30 Hz·5e-5 s is (ωh)²/12 ≈ 7e-6: the 1e-3 of the
    // issue's bar is 100× above what the step leaves, so a wrong force law, sign or phase
    // convention (errors of O(1) or of the loss factor ≈ 0.1) cannot pass
    for (path, want) in pairs {
        let i = tracker.amplitude_index(1, path).expect(path);
        let got = Complex64::from_polar(last[i], -last[i + 1].to_radians());
        let err = (got - want).norm() / want.norm();
        eprintln!("hold: {path}: |tracked - frequency| / |frequency| = {err:.2e}");
        assert!(
            err <= 1e-3,
            "{path}: tracked {got} vs frequency domain {want}: {err:e}"
        );
    }
    // the summary reads the same amplitudes: level of the observed acceleration at the hold
    let s = keep.run_up.summary();
    let top = s.orders[0].axes.iter().find(|a| a.axis == "x").unwrap();
    assert!(top.vertical);
    let a = (w * w * freq("top.x").norm()) / std::f64::consts::SQRT_2;
    let level = 20.0 * (a / 1e-6).log10();
    // the peak over the run is at least the settled level and, with a transient this damped,
    // no more than 0.5 dB above it
    let peak = top.level_db.unwrap().value;
    assert!(
        peak >= level - 1e-3 * 8.7 && peak < level + 0.5,
        "{peak} vs {level}"
    );
}

// ---------------------------------------------- single resonance, α = 1 (an ODE reference)

/// A 100 kg mass on one spring with the exponential kernel `R = A e^{−βt}` (α = 1), driven by
/// `F sin Φ`: `m ẍ + c0 x − c0 w = F sin Φ`, `ẇ = A x − β w` (`w = ∫R x`). Resonance near
/// 20 Hz with loss factor `η = Im F / (1 − Re F)`.
fn single_resonance(a: f64, beta: f64) -> String {
    format!(
        r#"
title = "single resonance, exponential kernel"
[body]
mass = 100.0
inertia = [1.0, 1.0, 1.0]
dofs = ["x"]
vertical = "x"
[materials.spring]
kernel = "rzhanitsyn-koltunov"
A = {a}
alpha = 1.0
beta = {beta}
[[support]]
name = "spring"
at = [0.0, 0.0, 0.0]
stiffness = [1.6e6, 0.0, 0.0]
material = "spring"
[[force]]
name = "drive"
kind = "harmonic"
at = [0.0, 0.0, 0.0]
direction = "x"
amplitude = 100.0
[rotor]
speed_hz = 20.0
[[observe]]
name = "mass"
at = [0.0, 0.0, 0.0]
"#
    )
}

const M: f64 = 100.0;
const C0: f64 = 1.6e6;
const F0: f64 = 100.0;

/// Steady acceleration amplitude at ω, closed form from SPEC §1–2 (not rheodyn's solver):
/// `X = F / (c0 [1 − A/(β − iω)] − m ω²)` (the `i` of `F sin` does not change |X|).
fn steady_accel(a: f64, beta: f64, w: f64) -> f64 {
    let fw = Complex64::new(a, 0.0) / Complex64::new(beta, -w);
    let d = C0 * (1.0 - fw) - M * w * w;
    w * w * F0 / d.norm()
}

/// Linear ramp from f0 to f1 over T, then held: phase and speed written from SPEC §1.
fn ramp(f0: f64, f1: f64, tr: f64) -> (impl Fn(f64) -> f64, impl Fn(f64) -> f64) {
    let phase = move |t: f64| {
        let r = t.min(tr);
        2.0 * PI * (f0 * r + 0.5 * (f1 - f0) * r * r / tr + f1 * (t - r))
    };
    let speed = move |t: f64| if t >= tr { f1 } else { f0 + (f1 - f0) * t / tr };
    (phase, speed)
}

/// Fine-step RK4 of the ODE from rest; (max |ẍ|, time of it).
fn ode_max_accel(a: f64, beta: f64, phase: &dyn Fn(f64) -> f64, t_end: f64, h: f64) -> (f64, f64) {
    let accel = |t: f64, s: [f64; 3]| (F0 * phase(t).sin() - C0 * s[0] + C0 * s[2]) / M;
    let deriv = |t: f64, s: [f64; 3]| [s[1], accel(t, s), a * s[0] - beta * s[2]];
    let mut s = [0.0; 3];
    let mut best = (0.0f64, 0.0);
    let n = (t_end / h).round() as usize;
    for i in 0..n {
        let t = i as f64 * h;
        let k1 = deriv(t, s);
        let add =
            |s: [f64; 3], k: [f64; 3], f: f64| [s[0] + f * k[0], s[1] + f * k[1], s[2] + f * k[2]];
        let k2 = deriv(t + h / 2.0, add(s, k1, h / 2.0));
        let k3 = deriv(t + h / 2.0, add(s, k2, h / 2.0));
        let k4 = deriv(t + h, add(s, k3, h));
        for j in 0..3 {
            s[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        let acc = accel(t + h, s).abs();
        if acc > best.0 {
            best = (acc, t + h);
        }
    }
    best
}

/// A fast passage through a lightly damped resonance: the response has no time to build up,
/// so its peak is below the steady-state peak and comes later, at a higher speed (the
/// passage effect). rheodyn's raw max |a(t)| is checked against an independent RK4 solve of
/// the ODE, and the tracked peak shows the same direction.
#[test]
fn fast_passage_lowers_the_peak_and_moves_it_up_in_speed() {
    let (a, beta) = (2.0, 50.0);
    let case = Case::parse(Path::new("single.toml"), &single_resonance(a, beta)).unwrap();
    let model = Model::build(&case).unwrap();
    // 10 → 30 Hz in 4 s (5 Hz/s): the resonance's half-power band (η ≈ 0.014 → 0.28 Hz) is
    // crossed in 0.06 s, far less than the decay time 1/(ζω) ≈ 1.1 s
    let (f0, f1, tr) = (10.0, 30.0, 4.0);
    let rotor = Rotor::RunUp {
        from_hz: f0,
        to_hz: f1,
        duration_s: tr,
    };
    let keep = run(
        &model,
        &case,
        rotor,
        1e-4,
        4.0,
        Some("observe/mass/acceleration/x"),
    );
    let (td, _, _) = *keep
        .raw
        .iter()
        .max_by(|x, y| x.2.abs().total_cmp(&y.2.abs()))
        .unwrap();
    let raw_max = keep.raw.iter().fold(0.0f64, |m, r| m.max(r.2.abs()));
    let (phase, speed) = ramp(f0, f1, tr);
    let (ode_max, ode_t) = ode_max_accel(a, beta, &phase, 4.0, 1e-5);
    // the steady-state peak over the programme's speeds (closed form on a 0.001 Hz grid)
    let (mut ss_peak, mut f_res) = (0.0, 0.0);
    for i in 0..=20_000 {
        let f = f0 + (f1 - f0) * i as f64 / 20_000.0;
        let v = steady_accel(a, beta, 2.0 * PI * f);
        if v > ss_peak {
            (ss_peak, f_res) = (v, f);
        }
    }
    // rheodyn against the ODE: Newmark's phase error is (ωh)²/12 ≈ 1.3e-5 per radian at
    // 20 Hz, h = 1e-4 s (≈ 2e-3 rad over the 160 cycles to the peak), and sampling the
    // maximum on the 1e-4 s grid misses at most 1 − cos(π·20 Hz·1e-4 s) ≈ 2e-5: 5e-3 covers
    // both with room; the passage effect itself is a 20–50 % change
    let rel = (raw_max - ode_max).abs() / ode_max;
    let tracked = keep.run_up.summary().orders[0].axes[0]
        .acceleration
        .unwrap();
    eprintln!(
        "passage: rheodyn max|a| {raw_max:.5} at {td:.4} s, ODE {ode_max:.5} at {ode_t:.4} s ({} Hz), rel {rel:.2e}; steady peak {ss_peak:.4} at {f_res:.3} Hz; tracked peak {:.4} at {:.3} Hz",
        speed(ode_t),
        tracked.value,
        tracked.speed_hz
    );
    assert!(
        rel < 5e-3,
        "rheodyn max |a| {raw_max} vs ODE {ode_max}: {rel:e}"
    );
    assert!((td - ode_t).abs() < 0.01, "max at t = {td} vs {ode_t}");
    // the passage effect, on the independent reference: lower and later (higher speed)
    assert!(
        ode_max < 0.8 * ss_peak,
        "ODE peak {ode_max} vs steady {ss_peak}"
    );
    assert!(
        speed(ode_t) > f_res + 0.05,
        "ODE peak at {} Hz vs resonance {f_res} Hz",
        speed(ode_t)
    );
    // and on the tracked order-1 level
    let s = keep.run_up.summary();
    let p = s.orders[0].axes[0].acceleration.unwrap();
    assert!(
        p.value < 0.8 * ss_peak,
        "tracked {} vs steady {ss_peak}",
        p.value
    );
    assert!(
        p.speed_hz > f_res,
        "tracked peak at {} Hz vs resonance {f_res} Hz",
        p.speed_hz
    );
}

/// On a slow ramp away from the resonance the tracked amplitude is the steady-state one, to
/// within the first correction of a swept response: for an input `e^{−iθ(t)}` with
/// `θ̇ = ω(t)`, `y ≈ e^{−iθ} [H(ω) + (i ω̇/2) H''(ω)]` (expand `θ(t − s)` to second order in
/// the convolution with the impulse response), a relative deviation `ω̇ |H''| / (2|H|)`.
#[test]
fn slow_ramp_follows_the_steady_state_curve() {
    // well damped (A = 20/s, β = 50/s: η ≈ 0.15 at resonance), 30 → 40 Hz at 0.5 Hz/s, above
    // the 20 Hz resonance
    let (a, beta) = (20.0, 50.0);
    let case = Case::parse(Path::new("single.toml"), &single_resonance(a, beta)).unwrap();
    let model = Model::build(&case).unwrap();
    let (f0, f1, tr) = (30.0, 40.0, 20.0);
    let rotor = Rotor::RunUp {
        from_hz: f0,
        to_hz: f1,
        duration_s: tr,
    };
    let keep = run(&model, &case, rotor, 1e-4, tr, None);
    let tracker = keep.run_up.tracker();
    let rate = 2.0 * PI * (f1 - f0) / tr; // ω̇
    let h = |w: f64| steady_accel(a, beta, w) / (w * w); // |X| per unit… displacement amplitude
                                                         // |H''/H| of the displacement transfer (complex second difference of the closed form)
    let transfer = |w: f64| {
        let fw = Complex64::new(a, 0.0) / Complex64::new(beta, -w);
        1.0 / (C0 * (1.0 - fw) - M * w * w)
    };
    let mut bound = 0.0f64;
    for i in 0..=100 {
        let w = 2.0 * PI * (f0 + (f1 - f0) * i as f64 / 100.0);
        let dw = 1e-2 * w;
        let h2 = (transfer(w + dw) - 2.0 * transfer(w) + transfer(w - dw)) / (dw * dw);
        bound = bound.max(rate * h2.norm() / (2.0 * transfer(w).norm()));
    }
    // twice the first correction (its own next order and the window averaging, ≈ 1e-6, are
    // far smaller) plus 1e-4 for the step: Newmark's (ωh)²/12 ≈ 5e-5 at 40 Hz
    let tol = 2.0 * bound + 1e-4;
    assert!(tol < 5e-3, "the bound {bound:e} keeps the test sharp");
    let i = tracker
        .amplitude_index(1, "observe/mass/displacement/x")
        .unwrap();
    let ia = tracker
        .amplitude_index(1, "observe/mass/acceleration/x")
        .unwrap();
    let mut worst = 0.0f64;
    let mut n = 0;
    for r in &keep.rows {
        // after the start transient: 1/(ζω) ≈ 0.1 s, so 2 s leave e^{−20} of it
        if r[0] < 2.0 {
            continue;
        }
        let w = 2.0 * PI * r[1];
        worst = worst.max((r[i] - h(w)).abs() / h(w));
        worst = worst.max((r[ia] - steady_accel(a, beta, w)).abs() / steady_accel(a, beta, w));
        n += 1;
    }
    eprintln!("slow ramp: largest deviation {worst:.2e} over {n} windows, tolerance {tol:.2e} (first correction {bound:.2e})");
    assert!(n > 500, "{n} windows");
    assert!(worst < tol, "largest deviation {worst:e} > {tol:e}");
}

/// Every channel of a written row is its combination of the step's signals
/// ([`Integrator::trace_map`]), which is what tracking fits: checked on the paper machine
/// (6 body coordinates, 4 absorbers, 2 hereditary materials) at every written row.
#[test]
fn trace_map_reproduces_every_written_row() {
    struct Check {
        map: Vec<Vec<(usize, f64)>>,
        last: Vec<f64>,
        worst: f64,
        rows: usize,
    }
    impl StepObserver for Check {
        fn every_step(&self) -> bool {
            true
        }
        fn step(&mut self, s: &StepSignals<'_>) -> Result<(), String> {
            self.last = self
                .map
                .iter()
                .map(|c| c.iter().map(|&(j, x)| x * s.basis[j]).sum())
                .collect();
            self.last[..3].copy_from_slice(&[s.t, s.speed_hz, s.phase_rad]);
            Ok(())
        }
        fn record(&mut self, row: &[f64]) -> Result<(), String> {
            for (a, b) in row.iter().zip(&self.last) {
                self.worst = self.worst.max((a - b).abs() / a.abs().max(1e-300));
            }
            self.rows += 1;
            Ok(())
        }
    }
    let case = Case::load(Path::new("cases/paper_machine.toml")).unwrap();
    let model = Model::build(&case).unwrap();
    let settings = TimeSettings::new(
        TimeStep::new(1e-4).unwrap(),
        0.2,
        HistoryMethod::fast(1e-10).unwrap(),
        7,
    )
    .unwrap();
    let integ = Integrator::new(&model, Rotor::Constant { speed_hz: 50.0 }, settings).unwrap();
    let mut c = Check {
        map: integ.trace_map(),
        last: Vec::new(),
        worst: 0.0,
        rows: 0,
    };
    assert_eq!(c.map.len(), integ.channels().len());
    integ.run(&mut c);
    assert_eq!(c.rows, 2000 / 7 + 2);
    // the same sums in a different order: round-off only (a wrong coefficient is O(1))
    assert!(c.worst < 1e-9, "largest relative difference {:e}", c.worst);
}
