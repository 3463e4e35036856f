//! The run-up summary and the response headline find every channel by id (issue 24): each
//! figure is recomputed here from the channels looked up by their SPEC §6 names (an
//! independent route: the layout as SPEC writes it) and must agree — a channel the id route
//! missed or confused would show as a `None`, a NaN or a different value.

use std::path::Path;

use rheodyn::channel::Channel;
use rheodyn::channel::{ChannelId, Dof, Quantity};
use rheodyn::evaluation::RunUp;
use rheodyn::frequency::{solve_response, ResponseTable};
use rheodyn::model::{Case, Model, Rotor};
use rheodyn::settings::TimeStep;
use rheodyn::settings::{HistoryMethod, TimeSettings};
use rheodyn::study::headline::{level_maxima, run_up_columns, run_up_figures};
use rheodyn::time::{channel_index, Integrator, StepObserver, StepSignals};

/// Keeps every tracking row and every step's value of chosen trace channels.
struct Keep {
    run_up: RunUp,
    rows: Vec<Vec<f64>>,
    combos: Vec<Vec<(usize, f64)>>,
    /// Per chosen channel, the largest |value| over every step.
    max: Vec<f64>,
}

impl StepObserver for Keep {
    fn record(&mut self, _row: &[f64]) -> Result<(), String> {
        Ok(())
    }
    fn every_step(&self) -> bool {
        true
    }
    fn step(&mut self, s: &StepSignals<'_>) -> Result<(), String> {
        for (m, c) in self.max.iter_mut().zip(&self.combos) {
            let v: f64 = c.iter().map(|&(j, x)| x * s.basis[j]).sum();
            *m = m.max(v.abs());
        }
        if let Some(r) = self.run_up.step(s) {
            self.rows.push(r.to_vec());
        }
        Ok(())
    }
}

fn column_max(rows: &[Vec<f64>], c: usize) -> f64 {
    rows.iter().map(|r| r[c]).fold(f64::NEG_INFINITY, f64::max)
}

fn by_path(channels: &[Channel], path: &str) -> usize {
    channels
        .iter()
        .position(|c| c.path == path)
        .unwrap_or_else(|| panic!("no channel {path}"))
}

/// Relative agreement to round-off (the same numbers, reached by two routes).
fn same(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12 * b.abs().max(1e-300),
        "{what}: summary {a}, by name {b}"
    );
}

#[test]
fn run_up_summary_finds_every_channel_by_id() {
    let case = Case::load(Path::new("cases/two_mass_absorber.toml")).unwrap();
    let model = Model::build(&case).unwrap();
    let settings = TimeSettings::new(
        TimeStep::new(5e-4).unwrap(),
        0.6,
        HistoryMethod::fast(1e-10).unwrap(),
        1000,
    )
    .unwrap();
    let integ = Integrator::new(&model, Rotor::Constant { speed_hz: 45.0 }, settings).unwrap();
    let trace = integ.channels();
    let map = integ.trace_map();
    // the strokes and foundation forces, by their SPEC names
    let mut extremes = Vec::new();
    for a in model.absorbers() {
        for k in 1..=a.stages {
            extremes.push(format!("absorbers/{}/{k}/stroke", a.name));
        }
    }
    for ax in ["x", "y", "z"] {
        if let Some(c) = channel_index(&trace, &format!("foundation/force/{ax}")) {
            extremes.push(trace[c].path.clone());
        }
    }
    assert!(
        model.absorbers().iter().any(|a| a.stages == 2),
        "a two-stage absorber"
    );
    let mut keep = Keep {
        run_up: RunUp::new(&model, &case.evaluation(), &integ),
        rows: Vec::new(),
        combos: extremes
            .iter()
            .map(|p| map[by_path(&trace, p)].clone())
            .collect(),
        max: vec![0.0; extremes.len()],
    };
    integ.run(&mut keep);
    let tracking = keep.run_up.tracker().channels();
    let summary = keep.run_up.summary();
    assert!(keep.rows.len() > 2, "tracking windows");
    assert_eq!(summary.orders.len(), model.orders().len());
    for (o, order) in summary.orders.iter().enumerate() {
        let k = model.orders()[o];
        assert_eq!(order.order, k);
        assert_eq!(order.axes.len(), 3 * model.observers().len());
        for (pi, p) in model.observers().iter().enumerate() {
            for (dof, ax) in Dof::TRANSLATIONS.into_iter().zip(["x", "y", "z"]) {
                let a = order
                    .axes
                    .iter()
                    .find(|a| a.point == p.name && a.axis == ax)
                    .unwrap_or_else(|| panic!("{}.{ax} in the summary", p.name));
                assert_eq!(a.id, ChannelId::point(pi, Quantity::Acceleration, dof));
                let g = format!("tracking/order{k}/observe/{}", p.name);
                let acc = column_max(
                    &keep.rows,
                    by_path(&tracking, &format!("{g}/acceleration/{ax}/amplitude")),
                );
                let vel = column_max(
                    &keep.rows,
                    by_path(&tracking, &format!("{g}/velocity/{ax}/amplitude")),
                );
                let what = format!("order {k} {}.{ax}", p.name);
                same(a.acceleration.expect("acceleration").value, acc, &what);
                same(
                    a.level_db.expect("level").value,
                    model.levels().level_db(acc),
                    &what,
                );
                same(
                    a.velocity_mm_s.expect("velocity").value,
                    1e3 * vel / std::f64::consts::SQRT_2,
                    &what,
                );
            }
        }
        let found: Vec<_> = summary.strokes.iter().chain(&summary.foundation).collect();
        assert_eq!(
            found.len(),
            extremes.len(),
            "every stroke and foundation axis"
        );
        for (e, path) in found.iter().zip(&extremes) {
            let tracked = column_max(
                &keep.rows,
                by_path(&tracking, &format!("tracking/order{k}/{path}/amplitude")),
            );
            same(e.tracked[o].expect("tracked").value, tracked, path);
        }
    }
    for ((e, path), m) in summary
        .strokes
        .iter()
        .chain(&summary.foundation)
        .zip(&extremes)
        .zip(&keep.max)
    {
        assert!(*m > 0.0, "{path} moves");
        same(e.max.expect("max").value, *m, path);
    }
    // the study figures (found in the summary by id): the vertical peaks and the foundation
    // maxima, recomputed from the by-name figures above
    let names = run_up_columns(&model);
    let figures = run_up_figures(&model, &summary);
    assert_eq!(names.len(), figures.len());
    let v = ["x", "y", "z"][model.vertical().index()];
    for p in model.observers() {
        let i = names
            .iter()
            .position(|n| *n == format!("{}.{v}.peak_level_db", p.name))
            .unwrap();
        let want = summary
            .orders
            .iter()
            .flat_map(|o| &o.axes)
            .filter(|a| a.point == p.name && a.axis == v)
            .map(|a| {
                a.judged_level(case.evaluation().band_hz.is_some())
                    .unwrap()
                    .value
            })
            .fold(f64::NEG_INFINITY, f64::max);
        same(figures[i], want, &names[i]);
        // the zone column is the zone of the overall velocity of steady operation (issue 19,
        // point 3: zones judge the overall value), counted here from the boundaries
        let j = names
            .iter()
            .position(|n| *n == format!("{}.{v}.zone", p.name))
            .unwrap();
        let overall = summary
            .overall
            .iter()
            .find(|o| o.point == p.name && o.axis == v)
            .and_then(|o| o.velocity_mm_s)
            .expect("an overall velocity of operation")
            .value;
        let bounds = case.evaluation().zones_mm_s;
        let want_zone = 1 + bounds.iter().filter(|&&b| overall > b).count();
        same(figures[j], want_zone as f64, &names[j]);
    }
    for e in &summary.foundation {
        let i = names
            .iter()
            .position(|n| *n == format!("foundation.{}.max_force_n", e.name))
            .unwrap();
        same(figures[i], e.max.unwrap().value, &names[i]);
    }
}

#[test]
fn level_maxima_find_every_point_by_id() {
    let case = Case::load(Path::new("cases/paper_machine.toml")).unwrap();
    let model = Model::build(&case).unwrap();
    let freqs: Vec<f64> = (0..200).map(|i| 30.0 + 0.15 * i as f64).collect();
    let q = solve_response(&model, &freqs, 1);
    let table = ResponseTable::new(&model, &freqs, &q, 1);
    let maxima = level_maxima(&model, &table);
    assert_eq!(maxima.len(), 3 * model.observers().len());
    let f = table.column("f_hz").unwrap();
    for m in &maxima {
        let col = table
            .column(&format!("{}.level_db", m.channel))
            .unwrap_or_else(|| panic!("{}", m.channel));
        let top = col
            .iter()
            .enumerate()
            .filter(|(_, l)| l.is_finite())
            .max_by(|a, b| a.1.total_cmp(b.1));
        match top {
            Some((i, top)) => {
                assert_eq!((m.level_db, m.f_hz), (*top, f[i]), "{}", m.channel)
            }
            // no motion at all along this axis: the machine is symmetric about y and loaded
            // along x, so its y response is exactly zero (the arrow solve keeps the zero;
            // the dense LU left round-off of 1e−22 m, a level of −300 dB)
            None => {
                assert!(m.channel.ends_with(".y"), "{}", m.channel);
                assert!(col.iter().all(|l| *l == f64::NEG_INFINITY), "{}", m.channel);
                assert!(
                    m.level_db == f64::NEG_INFINITY && m.f_hz.is_nan(),
                    "{}",
                    m.channel
                );
            }
        }
    }
    // the loaded axes have their maxima
    assert!(
        maxima.iter().filter(|m| m.level_db.is_finite()).count() >= 2 * model.observers().len()
    );
}
