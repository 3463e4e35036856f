//! The verdict an engineer signs (issue 19 points 1–3): coverage of the band, operation vs
//! passage, overall levels — against independent references.

use std::path::Path;

use rheodyn::evaluation::overall::band_rms;
use rheodyn::evaluation::RunUp;
use rheodyn::time::{Integrator, StepObserver, StepSignals};
use rheodyn::{solve_response, Case, HistoryMethod, Model, Rotor, TimeSettings, TimeStep};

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
        run_up: RunUp::new(model, &case.evaluation, &integ),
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
    let o = &model.observers[0];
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
    let level_fd = model.levels.level_db(w * w * amax);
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
