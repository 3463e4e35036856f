//! The verdict knows its own accuracy (SPEC §7, issue 19 point 4): the error bars of the
//! run-up summary against independent references.
//!
//! * step error: the predicted bar against the observed difference between a run at `h` and a
//!   converged run at `h/8` (constant speed, settled level);
//! * tracking error: the predicted bar against the difference between the tracked peak of a
//!   ramp through the SDOF resonance with long fixed windows and with 2-revolution windows;
//! * the adaptive windows correct a `window_rev = 64`;
//! * a margin inside the bar is UNDECIDED and names a step that closes it.

use std::path::Path;

use rheodyn::evaluation::accuracy::{step_error_db, step_sensitivity, VerdictState};
use rheodyn::evaluation::{RunUp, RunUpSummary};
use rheodyn::model::{Case, Evaluation, Model, Rotor};
use rheodyn::settings::{HistoryMethod, Scheme, TimeSettings, TimeStep};
use rheodyn::time::{Integrator, StepObserver, StepSignals};

struct Keep {
    run_up: RunUp,
    last: Option<Vec<f64>>,
}

impl StepObserver for Keep {
    fn record(&mut self, _row: &[f64]) -> Result<(), String> {
        Ok(())
    }
    fn every_step(&self) -> bool {
        true
    }
    fn step(&mut self, s: &StepSignals<'_>) -> Result<(), String> {
        if let Some(r) = self.run_up.step(s) {
            self.last = Some(r.to_vec());
        }
        Ok(())
    }
}

fn sdof() -> (Case, Model) {
    let case = Case::load(Path::new("cases/sdof.toml")).unwrap();
    let model = Model::build(&case).unwrap();
    (case, model)
}

/// Run and return the summary and the last tracking row; `fixed` drops the adaptive rule.
fn run(
    model: &Model,
    ev: &Evaluation,
    rotor: Rotor,
    dt: f64,
    duration: f64,
    fixed: bool,
) -> (RunUpSummary, Vec<f64>) {
    run_with(model, ev, rotor, dt, duration, fixed, Scheme::Newmark)
}

/// [`run`] with a step scheme.
fn run_with(
    model: &Model,
    ev: &Evaluation,
    rotor: Rotor,
    dt: f64,
    duration: f64,
    fixed: bool,
    scheme: Scheme,
) -> (RunUpSummary, Vec<f64>) {
    let settings = TimeSettings::new(
        TimeStep::new(dt).unwrap(),
        duration,
        HistoryMethod::fast(1e-10).unwrap(),
        1_000_000,
    )
    .unwrap()
    .with_scheme(scheme);
    let integ = Integrator::new(model, rotor, settings).unwrap();
    let mut run_up = RunUp::new(model, ev, &integ);
    if fixed {
        run_up = run_up.fixed_windows();
    }
    let mut keep = Keep { run_up, last: None };
    let sol = integ.run(&mut keep);
    assert_eq!(sol.stop, rheodyn::time::StopReason::Completed);
    (keep.run_up.summary(), keep.last.expect("a window"))
}

fn db(a: f64) -> f64 {
    20.0 * a.log10()
}

/// The step part of the error bar brackets the step error actually made: at a constant
/// speed, settled (20 s, the SDOF's transient decays in a few seconds), the tracked
/// acceleration amplitude at `h` against the same at `h/8` (whose own step error is 1/64 of
/// it, O(h²)). The prediction is first order with the sensitivity a sum of moduli (an upper
/// bound of the first-order term), so it must be ≥ the observed difference and, being the
/// same O(h²) term, within a factor 10 of it. Checked at three speeds (below, near and above
/// the 5 Hz resonance) and two steps.
#[test]
fn step_error_bar_brackets_the_observed_step_error() {
    let (case, model) = sdof();
    let ev = case.evaluation();
    for speed in [3.0, 4.8, 7.0] {
        for per_period in [16.0, 32.0] {
            let h = 1.0 / (speed * per_period);
            let (coarse, row_c) = run(
                &model,
                &ev,
                Rotor::Constant { speed_hz: speed },
                h,
                20.0,
                false,
            );
            let (_, row_f) = run(
                &model,
                &ev,
                Rotor::Constant { speed_hz: speed },
                h / 8.0,
                20.0,
                false,
            );
            let (id, i) = mass_x_amplitude(&case, &model, &coarse, speed);
            let observed = (db(row_c[i]) - db(row_f[i])).abs();
            let s = step_sensitivity(&model, id, 1, speed).unwrap();
            let predicted = step_error_db(s, 2.0 * std::f64::consts::PI * speed, h);
            assert!(
                predicted >= observed && predicted <= 10.0 * observed,
                "{speed} Hz, {per_period} steps/period: predicted {predicted} dB, observed {observed} dB"
            );
            // the summary carries the same prediction for its judged figure's speed
            let acc = coarse.accuracy.as_ref().unwrap();
            let e = acc.verdict.unwrap();
            assert!((e.speed_hz - speed).abs() < 1e-9);
            assert!((e.step_db - predicted).abs() < 1e-12);
            assert_eq!(e.tracking_db, 0.0, "a constant speed does not smear");
        }
    }
}

/// The extrapolated scheme's step part of the error bar (`StepErrorModel::Extrapolated`,
/// order 4) brackets its step error too: the tracked acceleration at `h` against the same
/// scheme at `h/4` (1/256 of the error), at the same three speeds and steps per period;
/// 45 s, so that what is left of the transient (e^{−17}) is below the order-4 error. The
/// bar bounds the two parts of the `h⁴` term (linear and quadratic in the perturbation)
/// separately, by moduli, and they can partly cancel: within a factor 20 of the observed
/// (measured 1.7–12×), where Newmark's one-part bar is within 10.
#[test]
fn extrapolated_step_error_bar_brackets_the_observed_step_error() {
    let (case, model) = sdof();
    let ev = case.evaluation();
    for speed in [3.0, 4.8, 7.0] {
        for per_period in [16.0, 32.0] {
            let h = 1.0 / (speed * per_period);
            let rotor = Rotor::Constant { speed_hz: speed };
            let go = |dt| {
                run_with(
                    &model,
                    &ev,
                    rotor.clone(),
                    dt,
                    45.0,
                    false,
                    Scheme::Extrapolated,
                )
            };
            let ((coarse, row_c), (_, row_f)) = (go(h), go(h / 4.0));
            let (_, i) = mass_x_amplitude(&case, &model, &coarse, speed);
            let observed = (db(row_c[i]) - db(row_f[i])).abs();
            let e = coarse.accuracy.as_ref().unwrap().verdict.unwrap();
            let newmark = step_error_db(e.sensitivity, 2.0 * std::f64::consts::PI * speed, h);
            eprintln!("{speed} Hz, {per_period}: predicted {} dB, observed {observed} dB, Newmark's bar {newmark} dB", e.step_db);
            assert!(
                e.step_db >= observed && e.step_db <= 20.0 * observed,
                "{speed} Hz, {per_period} steps/period: predicted {} dB, observed {observed} dB",
                e.step_db
            );
            assert!(
                e.step_db < newmark / 10.0,
                "order 4 is far below order 2's bar"
            );
        }
    }
}

/// The mass's x acceleration in a tracking row (time, speed, then amplitude and phase per
/// tracked channel): its summary id and the index of its order-1 amplitude.
fn mass_x_amplitude(
    case: &Case,
    model: &Model,
    summary: &RunUpSummary,
    speed: f64,
) -> (rheodyn::channel::ChannelId, usize) {
    let axis = summary.orders[0]
        .axes
        .iter()
        .find(|a| a.name() == "mass.x")
        .unwrap();
    let settings =
        TimeSettings::new(TimeStep::new(1e-3).unwrap(), 1.0, HistoryMethod::Direct, 1).unwrap();
    let integ = Integrator::new(model, Rotor::Constant { speed_hz: speed }, settings).unwrap();
    let run_up = RunUp::new(model, &case.evaluation(), &integ);
    let i = run_up.tracker().amplitude_index_of(1, axis.id).unwrap();
    (axis.id, i)
}

/// The SDOF's mode: (frequency, half-power bandwidth) in Hz, from the complex modes.
fn sdof_pole(model: &Model) -> (f64, f64) {
    let modes = rheodyn::frequency::complex_modes(model, &Default::default()).unwrap();
    let m = modes.iter().find(|m| m.f_hz() > 0.0).unwrap();
    (m.f_hz(), 2.0 * m.decay() / (2.0 * std::f64::consts::PI))
}

/// The peak tracked level of the mass (dB) and its error bar of a linear ramp 4 → 6 Hz over
/// `ramp_s`, windows of `window_rev`.
fn ramp_peak(
    model: &Model,
    case: &Case,
    ramp_s: f64,
    window_rev: u32,
    fixed: bool,
) -> (f64, RunUpSummary) {
    let mut ev = case.evaluation();
    ev.window_rev = window_rev;
    let rotor = Rotor::RunUp {
        from_hz: 4.0,
        to_hz: 6.0,
        duration_s: ramp_s,
    };
    let (s, _) = run(model, &ev, rotor, 1e-3, ramp_s, fixed);
    let l = s.orders[0]
        .axes
        .iter()
        .find(|a| a.name() == "mass.x")
        .unwrap()
        .level_db
        .unwrap()
        .value;
    (l, s)
}

/// The tracking part of the error bar brackets the smear actually made: a ramp through the
/// SDOF resonance at a rate where 32 revolutions span about one half-power bandwidth (r ≈ 1:
/// a predicted smear of ~2 dB), tracked with fixed 32-revolution windows, against the same run
/// tracked with 2-revolution windows (which span 1/16 of it: their own smear is ~1/256 of it,
/// r² scaling). The prediction assumes the quasi-steady response; the real passage at this
/// rate is already a little broader and lower (2πζW/r ≈ 6 decay times per bandwidth), so its
/// smear is less: the bar must be ≥ the observed difference and within a factor 10 of it.
#[test]
fn tracking_error_bar_brackets_the_smear_of_a_long_window() {
    let (case, model) = sdof();
    let (fn_hz, b) = sdof_pole(&model);
    for r in [0.5, 1.0] {
        // span of W revolutions at f_n: α W / f_n = r B
        let alpha = r * b * fn_hz / 16.0;
        let ramp_s = 2.0 / alpha;
        assert!(ramp_s < 200.0, "{ramp_s} s: bandwidth {b} Hz");
        let (l32, s32) = ramp_peak(&model, &case, ramp_s, 16, true);
        let (l2, _) = ramp_peak(&model, &case, ramp_s, 2, true);
        let e = s32.accuracy.as_ref().unwrap().verdict.unwrap();
        let observed = l2 - l32;
        assert!(
            observed > 0.0,
            "a long window lowers the peak: {l2} vs {l32}"
        );
        assert!(
            e.tracking_db >= observed && e.tracking_db <= 10.0 * observed,
            "r = {r}: predicted {} dB, observed {observed} dB (2 rev {l2}, 32 rev {l32}; span {} Hz over {} rev)",
            e.tracking_db,
            e.span_hz,
            e.revolutions
        );
        assert_eq!(e.revolutions, 16);
        assert!(e.mode_hz.is_some_and(|f| (f - fn_hz).abs() < 1e-9));
    }
}

/// `window_rev = 64` on the same passage (r ≈ 2 at the resonance with fixed windows) is
/// corrected by the adaptive rule: the tracked peak is the 2-revolution peak to within its
/// (small) stated tracking error, where fixed 64-revolution windows lose dBs; the summary says
/// it shortened the windows, near the SDOF's mode.
#[test]
fn adaptive_windows_correct_a_long_window_rev() {
    let (case, model) = sdof();
    let (fn_hz, b) = sdof_pole(&model);
    let ramp_s = 2.0 / (b * fn_hz / 64.0);
    let (l64, _) = ramp_peak(&model, &case, ramp_s, 64, true);
    let (la, sa) = ramp_peak(&model, &case, ramp_s, 64, false);
    let (l2, _) = ramp_peak(&model, &case, ramp_s, 2, true);
    let acc = sa.accuracy.as_ref().unwrap();
    let e = acc.verdict.unwrap();
    eprintln!(
        "fixed 64 {l64}, adapted {la} ±{}, 2 rev {l2}",
        e.tracking_db
    );
    assert!(l2 - l64 > 1.0, "fixed 64 revolutions smear: {l64} vs {l2}");
    assert!(
        (la - l2).abs() <= e.tracking_db.max(0.02) + 0.05,
        "adapted {la} dB vs 2-revolution {l2} dB, stated ±{}",
        e.tracking_db
    );
    assert!(e.revolutions < 64 && e.revolutions >= 2);
    let a = acc.adapted.unwrap();
    assert!((a.mode_hz - fn_hz).abs() < 1e-9);
    let text = sa.to_string();
    assert!(
        text.contains("tracking windows: 64 revolutions, shortened to"),
        "{text}"
    );
}

/// A limit inside the error bar is UNDECIDED and names a step; at that step the predicted
/// step error is under a tenth of the margin. A coarse run (12 steps a period near the SDOF
/// resonance) with the limit put 1/3 of its bar under its level.
#[test]
fn a_margin_inside_the_error_bar_is_undecided_with_a_step_named() {
    let (case, model) = sdof();
    let mut ev = case.evaluation();
    let speed = 4.8;
    let h = 1.0 / (speed * 12.0);
    let (s, _) = run(
        &model,
        &ev,
        Rotor::Constant { speed_hz: speed },
        h,
        10.0,
        false,
    );
    let e = s.accuracy.as_ref().unwrap().verdict.unwrap();
    assert!(e.step_db > 0.05, "{}", e.step_db);
    let level = s.loudest().unwrap().2.value;
    ev.limit_db = Some(level - e.total_db() / 3.0);
    let (s, _) = run(
        &model,
        &ev,
        Rotor::Constant { speed_hz: speed },
        h,
        10.0,
        false,
    );
    let acc = s.accuracy.as_ref().unwrap();
    assert_eq!(acc.state, Some(VerdictState::Undecided));
    let v = s.verdict();
    assert!(v.starts_with("UNDECIDED over the whole run"), "{v}");
    let dt = acc.remedy_dt_s.unwrap();
    assert!(v.contains(&format!("rerun with --dt {dt:e}")), "{v}");
    let margin = (ev.limit_db.unwrap() - level).abs();
    let after = step_error_db(e.sensitivity, 2.0 * std::f64::consts::PI * speed, dt);
    assert!(
        after <= margin / 10.0 && dt < h,
        "{dt} s: {after} dB vs margin {margin}"
    );
    let attrs = s.attrs();
    let get = |k: &str| {
        attrs
            .iter()
            .find(|(n, _)| n == k)
            .map(|(_, v)| format!("{v:?}"))
    };
    assert!(get("verdict_state").unwrap().contains("undecided"));
    assert!(get("verdict_error_db").is_some() && get("verdict_step_error_db").is_some());
    // well away from the bar it is decided
    ev.limit_db = Some(level + 3.0 * e.total_db());
    let (s, _) = run(
        &model,
        &ev,
        Rotor::Constant { speed_hz: speed },
        h,
        10.0,
        false,
    );
    assert_eq!(s.accuracy.unwrap().state, Some(VerdictState::Within));
}

/// The bar on the start-up (40 s simulated; ~1 min at dt 1e−4, so ignored by default:
/// `cargo test --release --test it -- accuracy::startup --ignored`): the converged run (dt
/// 1e−4) is within the limit, decided; at dt 8e−4 and 5e−4 (24 and 39 steps a period at
/// 51.25 Hz) the verdict is never a definite "over" — UNDECIDED, naming a smaller step.
#[test]
#[ignore]
fn startup_coarse_step_is_undecided_not_wrong() {
    let case = Case::load(Path::new("cases/paper_machine_startup.toml")).unwrap();
    let model = Model::build(&case).unwrap();
    let rotor = case.rotor().cloned().unwrap();
    let ev = case.evaluation();
    let (fine, _) = run(&model, &ev, rotor.clone(), 1e-4, 40.0, false);
    let acc = fine.accuracy.as_ref().unwrap();
    assert_eq!(acc.state, Some(VerdictState::Within), "{}", fine.verdict());
    for dt in [8e-4, 5e-4] {
        let (s, _) = run(&model, &ev, rotor.clone(), dt, 40.0, false);
        let acc = s.accuracy.as_ref().unwrap();
        assert_ne!(acc.state, Some(VerdictState::Over), "{}", s.verdict());
        if acc.state == Some(VerdictState::Undecided) {
            assert!(acc.remedy_dt_s.is_some_and(|h| h < dt), "{}", s.verdict());
        }
    }
}
