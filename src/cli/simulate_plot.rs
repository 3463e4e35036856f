//! `simulate --plot`: the run-up plot (SPEC §7) filled from the tracking rows as they come
//! and, at the end, the frequency-domain steady state over the speeds the run tracked.
//!
//! Shown: the lowest load order (every case has one; with several orders the others are in
//! `/tracking`), the vertical axis of every observed point; level `L = 20 log10(a/a0)` of the
//! tracked acceleration amplitude (the case's reference); the steady state at the same order,
//! `ResponseTable` level at excitation frequency `k · f_rot`, on 400 speeds spanning the
//! tracked speeds; strokes as tracked amplitudes.

use rheodyn::channel::{ChannelId, Dof, Quantity};
use rheodyn::evaluation::OrderTracker;
use rheodyn::frequency::{solve_response, ResponseTable};
use rheodyn::model::{Model, BODY_DOFS};
use rheodyn::output::runup_plot::{RunUpPlot, StrokeCurve, TrackedCurve};

/// Speeds of the steady-state curve.
const STEADY_POINTS: usize = 400;

/// (speed Hz, value) in time order.
type Curve = Vec<(f64, f64)>;

/// Collects the plotted curves from the tracking rows (serialisable: a continued run carries
/// on with the curves of its checkpoint).
#[derive(serde::Serialize, serde::Deserialize)]
pub struct PlotCollector {
    order: u32,
    /// Tracking-row index of the order's speed.
    speed: usize,
    /// (name, channel, amplitude index, curve) per observed point's vertical acceleration.
    points: Vec<(String, ChannelId, usize, Curve)>,
    /// (name, amplitude index, clearance, curve) per absorber stage.
    strokes: Vec<(String, usize, Option<f64>, Curve)>,
}

impl PlotCollector {
    /// The curves of `model` in the rows of `tracker`; `None` when nothing is tracked.
    pub fn new(model: &Model, tracker: &OrderTracker) -> Option<PlotCollector> {
        let order = *tracker.orders().first()?;
        let vertical = Dof::from(model.vertical());
        let points = model
            .observers()
            .iter()
            .enumerate()
            .filter_map(|(p, o)| {
                let id = ChannelId::point(p, Quantity::Acceleration, vertical);
                let i = tracker.amplitude_index_of(order, id)?;
                Some((o.name.clone(), id, i, Vec::new()))
            })
            .collect();
        let strokes = model
            .absorbers()
            .iter()
            .enumerate()
            .flat_map(|(ai, a)| {
                (1..=a.stages).filter_map(move |k| {
                    let i = tracker.amplitude_index_of(order, ChannelId::stroke(ai, k - 1))?;
                    Some((format!("{}.{k}", a.name), i, a.clearance_m, Vec::new()))
                })
            })
            .collect();
        Some(PlotCollector {
            order,
            speed: tracker.time_index(order)? + 1,
            points,
            strokes,
        })
    }

    /// Whether `other` collects the same curves from the same tracking-row columns (a
    /// checkpoint's collector fits this run).
    pub fn same_layout(&self, other: &PlotCollector) -> bool {
        let points = |c: &PlotCollector| -> Vec<(String, usize)> {
            c.points
                .iter()
                .map(|(n, _, i, _)| (n.clone(), *i))
                .collect()
        };
        let strokes = |c: &PlotCollector| -> Vec<(String, usize)> {
            c.strokes
                .iter()
                .map(|(n, i, _, _)| (n.clone(), *i))
                .collect()
        };
        (self.order, self.speed) == (other.order, other.speed)
            && points(self) == points(other)
            && strokes(self) == strokes(other)
    }

    /// A tracking row.
    pub fn add(&mut self, model: &Model, row: &[f64]) {
        let f = row[self.speed];
        for (_, _, i, c) in &mut self.points {
            c.push((f, model.levels().level_db(row[*i])));
        }
        for (_, i, _, c) in &mut self.strokes {
            c.push((f, row[*i]));
        }
    }

    /// The plot, with the steady state solved over the tracked speeds.
    pub fn plot(
        self,
        model: &Model,
        title: &str,
        band: Option<(f64, f64)>,
        limit: Option<f64>,
    ) -> RunUpPlot {
        let v = BODY_DOFS[model.vertical().index()];
        let speeds = self.points.first().map_or(&[][..], |p| p.3.as_slice());
        let (lo, hi) = speeds
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p.0), h.max(p.0))
            });
        let grid: Vec<f64> = if lo.is_finite() && hi > lo {
            (0..STEADY_POINTS)
                .map(|i| lo + (hi - lo) * i as f64 / (STEADY_POINTS - 1) as f64)
                .collect()
        } else if lo.is_finite() {
            vec![lo]
        } else {
            Vec::new()
        };
        let k = f64::from(self.order);
        let excitation: Vec<f64> = grid.iter().map(|f| k * f).collect();
        let q = solve_response(model, &excitation, self.order);
        let table = ResponseTable::new(model, &excitation, &q, self.order);
        let columns = table.columns_by_id();
        let points = self
            .points
            .into_iter()
            .map(|(name, id, _, tracked)| {
                let steady = columns.get(&id.level()).map_or_else(Vec::new, |l| {
                    grid.iter().copied().zip(l.iter().copied()).collect()
                });
                let peak = tracked
                    .iter()
                    .copied()
                    .filter(|p| p.1.is_finite())
                    .max_by(|a, b| a.1.total_cmp(&b.1));
                TrackedCurve {
                    name,
                    tracked,
                    steady,
                    peak,
                }
            })
            .collect();
        RunUpPlot {
            title: title.to_string(),
            level_label: format!(
                "{v} level, {}",
                model.levels().describe().replace("m/s^2", "m/s²")
            ),
            order: self.order,
            points,
            band_hz: band,
            limit_db: limit,
            strokes: self
                .strokes
                .into_iter()
                .map(|(name, _, clearance_m, tracked)| StrokeCurve {
                    name,
                    tracked,
                    clearance_m,
                })
                .collect(),
        }
    }
}
