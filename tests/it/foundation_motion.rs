//! Foundation motion in the time domain (issue 21): a one-degree-of-freedom body on a standard
//! linear solid (α = 1) mount under a half-sine base pulse, against the independent DOP853
//! solution of the equivalent three-parameter ODE (`tests/reference/sls_half_sine.py`, checked
//! there against the residues of its rational Laplace transform to 2e−12).

use rheodyn::channel::{position, ChannelId, Dof, Quantity};
use rheodyn::model::{Case, Model, Rotor};
use rheodyn::settings::{HistoryMethod, TimeSettings, TimeStep};
use rheodyn::time::simulate_in_memory;

const CASE: &str = "tests/reference/sls_half_sine.toml";

/// `(t, absolute acceleration, deflection)` of the reference grid (every 1e−4 s).
fn reference() -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string("tests/reference/sls_half_sine.csv").unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

/// The largest errors of the mass's absolute acceleration and the mount's deflection on the
/// reference grid, relative to each one's peak, at step `dt`.
fn errors(dt: f64, history: HistoryMethod) -> (f64, f64) {
    let case = Case::load(std::path::Path::new(CASE)).unwrap();
    let model = Model::build(&case).unwrap();
    let settings = TimeSettings::new(TimeStep::new(dt).unwrap(), 0.25, history, 1).unwrap();
    let (channels, trace, sol) =
        simulate_in_memory(&model, Rotor::Constant { speed_hz: 0.0 }, settings).unwrap();
    assert_eq!(sol.stop, rheodyn::time::StopReason::Completed);
    let acc = position(
        &channels,
        ChannelId::point(0, Quantity::Acceleration, Dof::X),
    )
    .unwrap();
    let defl = position(&channels, ChannelId::support_deflection(0, Dof::X)).unwrap();
    let (acc, defl) = (trace.column(acc), trace.column(defl));
    let per = (1e-4 / dt).round() as usize;
    let r = reference();
    let peak_a = r.iter().map(|x| x[1].abs()).fold(0.0, f64::max);
    let peak_d = r.iter().map(|x| x[2].abs()).fold(0.0, f64::max);
    let (mut ea, mut ed) = (0.0f64, 0.0f64);
    for (k, x) in r.iter().enumerate() {
        ea = ea.max((acc[k * per] - x[1]).abs() / peak_a);
        ed = ed.max((defl[k * per] - x[2]).abs() / peak_d);
    }
    (ea, ed)
}

#[test]
fn a_half_sine_base_pulse_on_a_standard_linear_solid_matches_the_ode_at_order_two() {
    let steps = [1e-4, 5e-5, 2.5e-5];
    let e: Vec<(f64, f64)> = steps
        .iter()
        .map(|&h| errors(h, HistoryMethod::Direct))
        .collect();
    for (h, (ea, ed)) in steps.iter().zip(&e) {
        eprintln!("dt {h:e}: acceleration {ea:.3e}, deflection {ed:.3e} of the peak");
    }
    for w in e.windows(2) {
        let (pa, pd) = ((w[0].0 / w[1].0).log2(), (w[0].1 / w[1].1).log2());
        eprintln!("observed order: acceleration {pa:.3}, deflection {pd:.3}");
        assert!(
            (pa - 2.0).abs() < 0.1 && (pd - 2.0).abs() < 0.1,
            "orders {pa}, {pd}"
        );
    }
    let (ea, ed) = e[2];
    assert!(ea < 1e-4 && ed < 1e-4, "fine step: {ea:e}, {ed:e}");
}

/// The general six-degree-of-freedom machine (`tests/reference/frf_general.toml`) with
/// harmonic foundation motions added: a rigid rocking `ry` at order 1 and a motion of two
/// supports only along x at order 2.
fn general_with_base() -> Case {
    Case::parse(
        std::path::Path::new("frf_general_base.toml"),
        &general_with_base_text(),
    )
    .unwrap()
}

/// The text of [`general_with_base`].
fn general_with_base_text() -> String {
    let mut text = std::fs::read_to_string("tests/reference/frf_general.toml").unwrap();
    text.push_str(
        r#"
[[base]]
name = "rocking"
axis = "ry"
kind = "harmonic"
accel_m_s2 = 0.8
order = 1
phase_deg = 20.0

[[base]]
name = "rail"
axis = "x"
kind = "harmonic"
accel_m_s2 = 1.5
order = 2
supports = ["s2", "s4"]
"#,
    );
    text
}

#[test]
fn harmonic_foundation_motion_time_and_frequency_agree_per_channel() {
    let case = general_with_base();
    let model = Model::build(&case).unwrap();
    let s = rheodyn::steady::ValidateSettings::default();
    let r = rheodyn::steady::validate_at(&model, 23.0, &s).unwrap();
    let w = r.worst().unwrap();
    eprintln!(
        "general machine, foundation motion at 23 Hz: max error {:.3e} ({} order {})",
        r.max_error,
        w.name(),
        w.order
    );
    assert!(r.settled && r.max_error <= 1e-3, "{:e}", r.max_error);
    // the deflections are among the compared channels, and they are not zero
    let defl: Vec<_> = r
        .channels
        .iter()
        .filter(|c| c.name().ends_with(".deflection"))
        .collect();
    assert_eq!(defl.len(), 2 * 12, "12 support elements at two orders");
    assert!(defl.iter().any(|c| c.frequency_amplitude() > 1e-7));
}

/// A harmonic `[[base]]` load is the per-unit foundation motion of `response --base`
/// (`frequency::base_motion`, its own right-hand side, checked against numpy to 1e−10) times
/// the motion's amplitude `U = −A/ω² · i e^{−iν}`: every support deflection and observed point.
#[test]
fn a_harmonic_base_load_is_the_unit_foundation_motion_scaled() {
    use num_complex::Complex64;
    use rheodyn::frequency::base_motion::{solve_base_motion, BaseInput};
    let text = std::fs::read_to_string("tests/reference/frf_general.toml").unwrap()
        + "\n[[base]]\naxis = \"ry\"\nkind = \"harmonic\"\naccel_m_s2 = 0.8\norder = 1\nphase_deg = 20.0\n";
    let case = Case::parse(std::path::Path::new("g.toml"), &text).unwrap();
    let model = Model::build(&case).unwrap();
    let freqs = [7.0, 23.0, 61.0];
    let unit = solve_base_motion(&case, &model, &freqs, BaseInput::parse("ry").unwrap());
    let ch = rheodyn::frequency::Channels::new(&model);
    let mut ws = rheodyn::frequency::FrequencyWorkspace::new(&model);
    for (k, &f) in freqs.iter().enumerate() {
        let w = 2.0 * std::f64::consts::PI * f;
        let u = Complex64::i() * Complex64::from_polar(1.0, -20f64.to_radians()) * (-0.8 / (w * w));
        let q = ws.solve(&model, f, 1).unwrap();
        let y = ch.complex_loaded(&model, w, 1, &q);
        for (p, dof, v) in &unit.transmissibility {
            let id = ChannelId::point(*p, Quantity::Displacement, *dof).harmonic();
            let got = y[ch.position(id).unwrap()];
            assert!(
                (got - v[k] * u).norm() <= 1e-12 * (v[k] * u).norm().max(1e-30),
                "{f} Hz point {p} {dof:?}: {got} vs {}",
                v[k] * u
            );
        }
        for (s, dof, v) in &unit.deflection {
            let id = ChannelId::support_deflection(*s, *dof).harmonic();
            let got = y[ch.position(id).unwrap()];
            let want = v[k] * u;
            assert!(
                (got - want).norm() <= 1e-10 * want.norm().max(1e-12 * u.norm()),
                "{f} Hz support {s} {dof:?}: {got} vs {want}"
            );
        }
    }
}

/// A run with foundation motion cut at two steps and continued from its serialised state
/// (the foundation's histories travel in the state with the materials') gives the rows of
/// the uninterrupted run bit for bit.
#[test]
fn a_run_with_foundation_motion_continues_from_its_state_bit_for_bit() {
    use rheodyn::time::{Integrator, MemoryTrace, State};
    let case = Case::load(std::path::Path::new("cases/instrument_shock.toml")).unwrap();
    let model = Model::build(&case).unwrap();
    let settings = TimeSettings::new(
        TimeStep::new(1e-4).unwrap(),
        0.12,
        HistoryMethod::Fast(rheodyn::settings::Tolerance::new(1e-10).unwrap()),
        1,
    )
    .unwrap();
    let rotor = Rotor::Constant { speed_hz: 0.0 };
    let mut straight = MemoryTrace::default();
    Integrator::new(&model, rotor.clone(), settings)
        .unwrap()
        .run(&mut straight);
    let mut legs = MemoryTrace::default();
    let mut from: Option<State> = None;
    for until in [400, 700, settings.steps()] {
        let mut integ = Integrator::new(&model, rotor.clone(), settings).unwrap();
        let state = from.take().map(|s| {
            let back = postcard_round_trip(&s);
            integ.check_state(&back).expect("a state of this run");
            back
        });
        from = Some(integ.run_to(state, until, &mut legs).unwrap().final_state);
    }
    assert_eq!(straight.rows(), legs.rows());
    let same = straight
        .data
        .iter()
        .zip(&legs.data)
        .all(|(a, b)| a.to_bits() == b.to_bits());
    assert!(same, "the continued run differs from the uninterrupted one");
}

/// The state through the checkpoints' binary format (postcard) and back.
fn postcard_round_trip(s: &rheodyn::time::State) -> rheodyn::time::State {
    postcard::from_bytes(&postcard::to_stdvec(s).unwrap()).unwrap()
}

/// The extrapolated scheme carries the foundation motion too (every level integrates its own
/// memory of the motion): on the half-sine pulse its deflection error falls at order 4
/// (measured 4.00: 8.5e−9 of the peak at 1e−4 s, 5.3e−10 at 5e−5 s, against Newmark's 3.3e−5).
#[test]
fn the_extrapolated_scheme_takes_the_foundation_motion() {
    let run = |dt: f64| {
        let case = Case::load(std::path::Path::new(CASE)).unwrap();
        let model = Model::build(&case).unwrap();
        let settings =
            TimeSettings::new(TimeStep::new(dt).unwrap(), 0.25, HistoryMethod::Direct, 1)
                .unwrap()
                .with_scheme(rheodyn::settings::Scheme::Extrapolated);
        let (channels, trace, _) =
            simulate_in_memory(&model, Rotor::Constant { speed_hz: 0.0 }, settings).unwrap();
        let c = position(&channels, ChannelId::support_deflection(0, Dof::X)).unwrap();
        let d = trace.column(c);
        let per = (1e-4 / dt).round() as usize;
        let r = reference();
        let peak = r.iter().map(|x| x[2].abs()).fold(0.0, f64::max);
        r.iter()
            .enumerate()
            .map(|(k, x)| (d[k * per] - x[2]).abs() / peak)
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (run(1e-4), run(5e-5));
    let newmark = errors(5e-5, HistoryMethod::Direct).1;
    eprintln!("extrapolated: {e1:.3e} at 1e-4, {e2:.3e} at 5e-5 (order {:.2}); Newmark at 5e-5: {newmark:.3e}", (e1 / e2).log2());
    assert!((e1 / e2).log2() > 3.5, "order {}", (e1 / e2).log2());
    assert!(e2 < 0.1 * newmark, "{e2:e} vs {newmark:e}");
}

/// The shock summary of a run continued from a checkpoint: its peaks are those of the
/// uninterrupted run (they travel in the run-up state), and it reports no shock response
/// spectra (their oscillators do not travel: a spectrum of the continued steps alone would
/// understate the shock).
#[test]
fn a_continued_run_keeps_the_shock_peaks_and_reports_no_partial_spectra() {
    use rheodyn::evaluation::{RunUp, RunUpState};
    use rheodyn::time::{Integrator, State, StepObserver, StepSignals};
    struct Obs(RunUp);
    impl StepObserver for Obs {
        fn record(&mut self, _row: &[f64]) -> Result<(), String> {
            Ok(())
        }
        fn every_step(&self) -> bool {
            true
        }
        fn step(&mut self, s: &StepSignals) -> Result<(), String> {
            self.0.step(s);
            Ok(())
        }
    }
    let case = Case::load(std::path::Path::new("cases/instrument_shock.toml")).unwrap();
    let model = Model::build(&case).unwrap();
    let settings =
        TimeSettings::new(TimeStep::new(1e-4).unwrap(), 0.2, HistoryMethod::Direct, 10).unwrap();
    let rotor = Rotor::Constant { speed_hz: 0.0 };
    let integ = Integrator::new(&model, rotor.clone(), settings).unwrap();
    let mut straight = Obs(RunUp::new(&model, &case.evaluation(), &integ));
    integ.run(&mut straight);
    let whole = straight.0.summary().shock.unwrap();
    assert!(!whole.spectra.is_empty());
    // first leg to 0.06 s (inside the pulse), then a new integrator and evaluation
    let mut integ = Integrator::new(&model, rotor.clone(), settings).unwrap();
    let mut first = Obs(RunUp::new(&model, &case.evaluation(), &integ));
    let state: State = integ.run_to(None, 600, &mut first).unwrap().final_state;
    let carried: RunUpState = first.0.state();
    let mut integ = Integrator::new(&model, rotor, settings).unwrap();
    let mut second = Obs(RunUp::new(&model, &case.evaluation(), &integ));
    second.0.restore(carried).unwrap();
    integ
        .run_to(Some(state), settings.steps(), &mut second)
        .unwrap();
    let continued = second.0.summary().shock.unwrap();
    assert_eq!(continued.accelerations, whole.accelerations);
    assert_eq!(continued.deflections, whole.deflections);
    assert!(continued.spectra.is_empty());
    assert!(!continued.attrs().iter().any(|(k, _)| k.starts_with("srs")));
}

/// Superposition with the rotor's loads: the general machine under a harmonic force and its
/// two harmonic foundation motions at once is, channel by channel and step by step, the sum of
/// the runs under each alone (the equations are linear and every run starts at rest). The two
/// kinds of load coefficient share the step's input, the foundation's after the rotor's; no
/// other case has both.
#[test]
fn a_force_and_the_foundation_motions_superpose() {
    let force = "\n[[force]]\nname = \"drive\"\nkind = \"harmonic\"\nat = [0.1, 0.05, 0.2]\ndirection = \"y\"\namplitude = 400.0\n";
    let general = std::fs::read_to_string("tests/reference/frf_general.toml").unwrap();
    let run = |text: String| {
        let case = Case::parse(std::path::Path::new("frf_general_loads.toml"), &text).unwrap();
        let model = Model::build(&case).unwrap();
        let settings =
            TimeSettings::new(TimeStep::new(1e-4).unwrap(), 0.05, HistoryMethod::Direct, 1)
                .unwrap();
        let (channels, trace, sol) =
            simulate_in_memory(&model, Rotor::Constant { speed_hz: 23.0 }, settings).unwrap();
        assert_eq!(sol.stop, rheodyn::time::StopReason::Completed);
        (channels, trace)
    };
    let only_force = run(general + force);
    let only_base = run(general_with_base_text());
    let both = run(general_with_base_text() + force);
    assert_eq!(both.1.rows(), 501);
    // every channel after time, speed and phase that all three runs write (the deflections
    // and the foundation's own are written only with a foundation motion)
    type Run = (Vec<rheodyn::channel::Channel>, rheodyn::time::MemoryTrace);
    let column = |(channels, trace): &Run, path: &str| {
        channels
            .iter()
            .position(|ch| ch.path == path)
            .map(|c| trace.column(c))
    };
    let mut compared = 0;
    for ch in &both.0[3..] {
        let (Some(f), Some(b), Some(s)) = (
            column(&only_force, &ch.path),
            column(&only_base, &ch.path),
            column(&both, &ch.path),
        ) else {
            continue;
        };
        compared += 1;
        let peak = s.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let worst = f
            .iter()
            .zip(&b)
            .zip(&s)
            .fold(0.0f64, |m, ((f, b), s)| m.max((s - f - b).abs()));
        assert!(
            worst <= 1e-10 * peak,
            "{}: {worst:e} of a peak {peak:e}",
            ch.path
        );
    }
    assert_eq!(
        compared,
        only_force.0.len() - 3,
        "every channel of the force's run"
    );
    // both loads move the machine
    let peaks = |t: &rheodyn::time::MemoryTrace| {
        t.data
            .chunks_exact(t.width)
            .flat_map(|r| &r[3..])
            .fold(0.0f64, |m, x| m.max(x.abs()))
    };
    assert!(peaks(&only_force.1) > 0.0 && peaks(&only_base.1) > 0.0);
}
