//! The verdict an engineer signs (issue 19 points 1–3): coverage of the band, operation vs
//! passage, overall levels — against independent references.

use std::path::Path;

use rheodyn::evaluation::overall::band_rms;
use rheodyn::evaluation::RunUp;
use rheodyn::frequency::solve_response;
use rheodyn::model::{Case, Model, Rotor};
use rheodyn::settings::{HistoryMethod, TimeSettings, TimeStep};
use rheodyn::time::{Integrator, StepObserver, StepSignals};

struct Keep {
    run_up: RunUp,
    vel: Vec<(usize, f64)>,
    raw: Vec<(f64, f64)>,
}

impl StepObserver for Keep {
    fn record(&mut self, _row: &[f64]) -> Result<(), String> {
        Ok(())
    }
    fn every_step(&self) -> bool {
        true
    }
    fn step(&mut self, s: &StepSignals<'_>) -> Result<(), String> {
        let v = self.vel.iter().map(|&(j, c)| c * s.basis[j]).sum();
        self.raw.push((s.t, v));
        self.run_up.step(s);
        Ok(())
    }
}

fn run(case: &Case, model: &Model, rotor: Rotor, dt: f64, duration: f64, vel: &str) -> Keep {
    let settings = TimeSettings::new(
        TimeStep::new(dt).unwrap(),
        duration,
        HistoryMethod::fast(1e-10).unwrap(),
        1000,
    )
    .unwrap();
    let integ = Integrator::new(model, rotor, settings).unwrap();
    let ch = integ.channels();
    let map = integ.trace_map();
    let mut k = Keep {
        run_up: RunUp::new(model, &case.evaluation(), &integ),
        vel: map[ch.iter().position(|c| c.path == vel).expect(vel)].clone(),
        raw: Vec::new(),
    };
    integ.run(&mut k);
    k
}

/// The ISO range cuts a component outside it, keeps one inside: a 5 Hz and a 30 Hz sinusoid
/// of equal amplitude, range 10–1000 Hz, gives the 30 Hz one's A/√2 alone; range 2–1000 both.
#[test]
fn overall_range_excludes_a_component_outside_it() {
    let h = 1e-3;
    let n = 2000;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * h;
            2.0 * (2.0 * std::f64::consts::PI * 5.0 * t).sin()
                + 2.0 * (2.0 * std::f64::consts::PI * 30.0 * t + 0.4).cos()
        })
        .collect();
    let one = 2.0 / 2f64.sqrt();
    let cut = band_rms(&x, h, 10.0, 1000.0);
    assert!((cut / one - 1.0).abs() < 5e-3, "{cut} vs {one}");
    let both = band_rms(&x, h, 2.0, 1000.0);
    assert!(
        (both / (2.0 * one * one).sqrt() - 1.0).abs() < 5e-3,
        "{both}"
    );
}

/// A constant-speed run on sdof: the switch-on transient is reported apart; the operating
/// level (judged from the settle time) equals the frequency domain's to 0.05 dB; the overall
/// velocity equals the RMS of the velocity trace over the last window (mean removed) to 1 %
/// and amplitude/√2 of the frequency domain's velocity to 0.5 %.
#[test]
fn constant_speed_operation_is_judged_settled_against_the_frequency_domain() {
    let case = Case::load(Path::new("cases/sdof.toml")).unwrap();
    let model = Model::build(&case).unwrap();
    let f = 3.0;
    let settle = rheodyn::steady::settle_time_at(&model, f, 1e-3)
        .unwrap()
        .t_settle;
    let duration = settle + 12.0;
    let k = run(
        &case,
        &model,
        Rotor::Constant { speed_hz: f },
        2e-3,
        duration,
        "observe/mass/velocity/x",
    );
    let s = k.run_up.summary();
    assert!(matches!(
        s.operating,
        rheodyn::evaluation::segments::OperatingSource::Holds { settled_from_s: Some(t) } if (t - settle).abs() < 1e-9
    ));
    let q = solve_response(&model, &[f], 1);
    let o = &model.observers()[0];
    let w = 2.0 * std::f64::consts::PI * f;
    let xa: Vec<f64> = (0..3)
        .map(|a| {
            (0..model.dim())
                .map(|j| o.map[(a, j)] * q[0][j])
                .sum::<num_complex::Complex64>()
                .norm()
        })
        .collect();
    let (ax, amax) = xa
        .iter()
        .enumerate()
        .fold((0, 0.0), |m, (i, &v)| if v > m.1 { (i, v) } else { m });
    let level_fd = model.levels().level_db(w * w * amax);
    let name = ["x", "y", "z"][ax];
    let a = s.orders[0].axes.iter().find(|a| a.axis == name).unwrap();
    let op = a.operating_level_db.unwrap();
    assert!(op.t - 4.0 / f >= settle - 0.1, "judged from {} s", op.t);
    assert!(
        (op.value - level_fd).abs() < 0.05,
        "{} vs {level_fd}",
        op.value
    );
    // the overall velocity of the last window (the operating maximum is within a settled hold)
    let ov = s.overall.iter().find(|a| a.axis == name).unwrap();
    let v_fd = 1e3 * w * amax / 2f64.sqrt();
    let vo = ov.velocity_mm_s.unwrap();
    assert!(
        (vo.value / v_fd - 1.0).abs() < 5e-3,
        "{} vs {v_fd}",
        vo.value
    );
    if name == "x" {
        // RMS of the written velocity over the window around vo.t (8 revolutions), mean removed
        let half = 4.0 / f;
        let win: Vec<f64> = k
            .raw
            .iter()
            .filter(|(t, _)| (t - vo.t).abs() < half)
            .map(|p| p.1)
            .collect();
        let m = win.iter().sum::<f64>() / win.len() as f64;
        let rms =
            1e3 * (win.iter().map(|v| (v - m).powi(2)).sum::<f64>() / win.len() as f64).sqrt();
        assert!((vo.value / rms - 1.0).abs() < 0.01, "{} vs {rms}", vo.value);
    }
}

/// A profile up, held, down: run-up, hold and coast-down with the programme's time and speed
/// spans; operation is the hold; the passage peak lies on a ramp; every window is in one
/// segment.
#[test]
fn profile_splits_into_run_up_hold_and_coast_down() {
    let case = Case::load(Path::new("cases/sdof.toml")).unwrap();
    let model = Model::build(&case).unwrap();
    let p = rheodyn::model::SpeedProfile::new(&[(0.0, 0.0), (5.0, 30.0), (8.0, 30.0), (12.0, 0.0)])
        .unwrap();
    let k = run(
        &case,
        &model,
        Rotor::Profile(p),
        5e-4,
        12.0,
        "observe/mass/velocity/x",
    );
    let s = k.run_up.summary();
    use rheodyn::evaluation::segments::{OperatingSource, SegmentKind};
    let got: Vec<_> = s
        .segments
        .iter()
        .map(|g| {
            (
                g.segment.kind,
                g.segment.t0,
                g.segment.t1,
                g.segment.f0,
                g.segment.f1,
            )
        })
        .collect();
    assert_eq!(
        got,
        [
            (SegmentKind::RunUp, 0.0, 5.0, 0.0, 30.0),
            (SegmentKind::Hold, 5.0, 8.0, 30.0, 30.0),
            (SegmentKind::CoastDown, 8.0, 12.0, 30.0, 0.0)
        ]
    );
    assert_eq!(s.segments.iter().map(|g| g.windows).sum::<u64>(), s.windows);
    assert!(s.segments.iter().all(|g| g.windows > 0));
    assert_eq!(
        s.operating,
        OperatingSource::Holds {
            settled_from_s: None
        }
    );
    // operation: windows wholly inside the hold (8 revolutions at 30 Hz = 0.267 s)
    let op = s.orders[0]
        .axes
        .iter()
        .find(|a| a.axis == "x")
        .unwrap()
        .operating_level_db
        .unwrap();
    assert!(
        op.t >= 5.0 + 4.0 / 30.0 - 0.01 && op.t <= 8.0 - 4.0 / 30.0 + 0.01,
        "{}",
        op.t
    );
    assert_eq!(op.speed_hz, 30.0);
    let (pp, _) = s.passage.clone().unwrap();
    assert!(
        pp.t < 5.0 + 4.0 / 30.0 || pp.t > 8.0 - 4.0 / 30.0,
        "{}",
        pp.t
    );
    let attrs = s.attrs();
    let get = |k: &str| {
        attrs
            .iter()
            .find(|(n, _)| n == k)
            .map(|(_, v)| format!("{v:?}"))
    };
    assert!(get("segment2.kind").unwrap().contains("coast-down"));
    assert!(get("segment1.t_end_s").unwrap().contains("8.0"));
}

/// Two orders (a 2nd-order harmonic force added): the overall velocity squared is the sum of
/// the squares of the two orders' RMS velocities at a settled hold, to 1 %; the verdict's zone
/// is one per point and axis.
#[test]
fn two_orders_add_in_the_overall_velocity() {
    let text = std::fs::read_to_string("cases/sdof.toml").unwrap().replace(
        "[rotor]",
        "[[force]]\nname = \"second\"\nkind = \"harmonic\"\nat = [0.0, 0.0, 0.0]\ndirection = \"x\"\namplitude = 60.0\norder = 2\n\n[rotor]",
    );
    let case = Case::parse(Path::new("cases/sdof_two_orders.toml"), &text).unwrap();
    let model = Model::build(&case).unwrap();
    assert_eq!(model.orders(), [1, 2]);
    let f = 3.0;
    let settle = rheodyn::steady::settle_time_at(&model, f, 1e-3)
        .unwrap()
        .t_settle;
    let k = run(
        &case,
        &model,
        Rotor::Constant { speed_hz: f },
        2e-3,
        settle + 8.0,
        "observe/mass/velocity/x",
    );
    let s = k.run_up.summary();
    let v: Vec<f64> = s
        .orders
        .iter()
        .map(|o| {
            o.axes
                .iter()
                .find(|a| a.axis == "x")
                .unwrap()
                .operating_velocity_mm_s
                .unwrap()
                .value
        })
        .collect();
    assert!(v.iter().all(|&x| x > 0.0));
    let ov = s.overall.iter().find(|a| a.axis == "x").unwrap();
    let want = (v[0] * v[0] + v[1] * v[1]).sqrt();
    let got = ov.velocity_mm_s.unwrap().value;
    assert!((got / want - 1.0).abs() < 0.01, "{got} vs {want} ({v:?})");
    assert_eq!(s.overall.iter().filter(|a| a.axis == "x").count(), 1);
    assert!(ov.zone.is_some());
}

/// A run-up to 29.6 Hz judged in the band [29, 40] (the start-up case by `--set`): the verdict
/// never reads as a pass of the band, names "not run: 29.6-40 Hz", and its steady-state
/// maximum there equals the frequency domain's over the same grid, computed here.
#[test]
fn coverage_of_a_band_the_run_did_not_reach() {
    use crate::cli_common::*;
    let w = Work::new();
    let stdout = w.ok(&[
        "simulate",
        "cases/paper_machine_startup.toml",
        "--set",
        "rotor.run_up.to_hz=29.6",
        "--set",
        "rotor.run_up.duration_s=3",
        "--set",
        "evaluation.band_hz=[29.0, 40.0]",
        "--duration",
        "4",
        "-o",
        "c.h5",
        "--quiet",
    ]);
    let f = open_h5(&w.path("c.h5"));
    let s = f.group("summary").unwrap();
    let verdict = str_attr(&s, "verdict");
    assert!(verdict.starts_with("NOT COVERED"), "{verdict}");
    assert!(!verdict.contains("WITHIN THE LIMIT"), "{verdict}");
    assert!(verdict.contains("not run: 29.6-40 Hz"), "{verdict}");
    assert_eq!(str_attr(&s, "uncovered_hz"), "29.6-40");
    assert_eq!(str_attr(&s, "covered_hz"), "29-29.6");
    assert!(
        stdout.contains("coverage: covered 29-29.6 Hz; not run: 29.6-40 Hz"),
        "{stdout}"
    );
    // the reference: the frequency domain on the same grid, every order, point and axis
    let case = Case::load(Path::new("cases/paper_machine_startup.toml")).unwrap();
    let model = Model::build(&case).unwrap();
    let n = rheodyn::evaluation::coverage::STEADY_GRID;
    let speeds: Vec<f64> = (0..n)
        .map(|i| 29.6 + (40.0 - 29.6) * i as f64 / (n - 1) as f64)
        .collect();
    let mut best = f64::NEG_INFINITY;
    for &k in model.orders() {
        let freqs: Vec<f64> = speeds.iter().map(|&x| k as f64 * x).collect();
        for (fe, q) in freqs.iter().zip(solve_response(&model, &freqs, k)) {
            let w2 = (2.0 * std::f64::consts::PI * fe).powi(2);
            for o in model.observers() {
                for a in 0..3 {
                    let z: num_complex::Complex64 =
                        (0..model.dim()).map(|j| o.map[(a, j)] * q[j]).sum();
                    best = best.max(model.levels().level_db(w2 * z.norm()));
                }
            }
        }
    }
    let got = f64_attr(&s, "uncovered_steady_state_max_db");
    assert!((got - best).abs() < 1e-9, "{got} vs {best}");
}
