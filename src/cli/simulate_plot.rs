//! `simulate --plot`: the run-up plot (SPEC §7) filled from the tracking rows as they come
//! and, at the end, the frequency-domain steady state over the speeds the run tracked.
//!
//! Shown: the lowest load order (every case has one; with several orders the others are in
//! `/tracking`), the vertical axis of every observed point and, when the verdict's loudest
//! judged channel is along another axis, that axis too (at the shown order; the rows of
//! every translational axis are kept, the axis is chosen after the run from the summary);
//! level `L = 20 log10(a/a0)` of the tracked acceleration amplitude (the case's reference)
//! with the time of each tracking row; the steady state at the same order, `ResponseTable`
//! level at excitation frequency `k · f_rot`, on 400 speeds spanning the tracked speeds;
//! strokes as tracked amplitudes.

use rheodyn::channel::{ChannelId, Dof, Quantity};
use rheodyn::evaluation::OrderTracker;
use rheodyn::frequency::{solve_response, ResponseTable};
use rheodyn::model::Model;
use rheodyn::output::runup_plot::{AxisLevels, RunUpPlot, StrokeCurve, TrackedCurve};

/// Speeds of the steady-state curve.
const STEADY_POINTS: usize = 400;

/// (speed Hz, value) in time order.
type Curve = Vec<(f64, f64)>;

/// One observed point along one axis: channel, amplitude index, curve.
type AxisCurve = (ChannelId, usize, Curve);

/// Collects the plotted curves from the tracking rows (serialisable: a continued run carries
/// on with the curves of its checkpoint).
#[derive(serde::Serialize, serde::Deserialize)]
pub struct PlotCollector {
    order: u32,
    /// Tracking-row index of the order's time; its speed is the next.
    time: usize,
    /// Time of every row.
    times: Vec<f64>,
    /// (name, per translational axis x, y, z) per observed point's acceleration.
    points: Vec<(String, [Option<AxisCurve>; 3])>,
    /// (name, amplitude index, clearance, curve) per absorber stage.
    strokes: Vec<(String, usize, Option<f64>, Curve)>,
}

impl PlotCollector {
    /// The curves of `model` in the rows of `tracker`; `None` when nothing is tracked.
    pub fn new(model: &Model, tracker: &OrderTracker) -> Option<PlotCollector> {
        let order = *tracker.orders().first()?;
        let points = model
            .observers()
            .iter()
            .enumerate()
            .map(|(p, o)| {
                let axes = Dof::TRANSLATIONS.map(|d| {
                    let id = ChannelId::point(p, Quantity::Acceleration, d);
                    let i = tracker.amplitude_index_of(order, id)?;
                    Some((id, i, Vec::new()))
                });
                (o.name.clone(), axes)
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
            time: tracker.time_index(order)?,
            times: Vec::new(),
            points,
            strokes,
        })
    }

    /// Whether `other` collects the same curves from the same tracking-row columns (a
    /// checkpoint's collector fits this run).
    pub fn same_layout(&self, other: &PlotCollector) -> bool {
        type Layout = Vec<(String, Vec<Option<(ChannelId, usize)>>)>;
        let points = |c: &PlotCollector| -> Layout {
            c.points
                .iter()
                .map(|(n, axes)| {
                    let cols = axes.iter().map(|a| a.as_ref().map(|(id, i, _)| (*id, *i)));
                    (n.clone(), cols.collect())
                })
                .collect()
        };
        let strokes = |c: &PlotCollector| -> Vec<(String, usize)> {
            c.strokes
                .iter()
                .map(|(n, i, _, _)| (n.clone(), *i))
                .collect()
        };
        (self.order, self.time) == (other.order, other.time)
            && points(self) == points(other)
            && strokes(self) == strokes(other)
    }

    /// A tracking row.
    ///
    /// A row whose window centre is not later than the last one drawn is left out of the plot
    /// (it stays in the file): an adaptive window that grows back moves its centre back in time,
    /// and drawn against speed that would read as a coast-down.
    pub fn add(&mut self, model: &Model, row: &[f64]) {
        if self.times.last().is_some_and(|&t| row[self.time] <= t) {
            return;
        }
        let f = row[self.time + 1];
        self.times.push(row[self.time]);
        for (_, axes) in &mut self.points {
            for (_, i, c) in axes.iter_mut().flatten() {
                c.push((f, model.levels().level_db(row[*i])));
            }
        }
        for (_, i, _, c) in &mut self.strokes {
            c.push((f, row[*i]));
        }
    }

    /// The plot, with the steady state solved over the tracked speeds; `loudest` is the
    /// verdict's loudest judged channel (`RunUpSummary::loudest`): its name and axis, drawn
    /// as a panel of its own when it is not the vertical axis.
    pub fn plot(
        self,
        model: &Model,
        title: &str,
        band: Option<(f64, f64)>,
        limit: Option<f64>,
        loudest: Option<(String, Dof)>,
    ) -> RunUpPlot {
        let vertical = Dof::from(model.vertical());
        let speeds = self
            .points
            .iter()
            .flat_map(|p| p.1.iter().flatten())
            .next()
            .map_or(&[][..], |a| a.2.as_slice());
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
        let times = self.times;
        let curves = |dof: Dof| -> Vec<TrackedCurve> {
            self.points
                .iter()
                .filter_map(|(name, axes)| {
                    let (id, _, tracked) = axes[dof.index()].as_ref()?;
                    let steady = columns.get(&id.level()).map_or_else(Vec::new, |l| {
                        grid.iter().copied().zip(l.iter().copied()).collect()
                    });
                    let peak = TrackedCurve::peak_of(tracked);
                    Some(TrackedCurve {
                        name: name.clone(),
                        tracked: tracked.clone(),
                        time_s: times.clone(),
                        steady,
                        peak,
                    })
                })
                .collect()
        };
        let label = |d: Dof| {
            format!(
                "{} level, {}",
                d.name(),
                model.levels().describe().replace("m/s^2", "m/s²")
            )
        };
        let other = loudest
            .filter(|(_, d)| *d != vertical && d.index() < 3)
            .map(|(channel, d)| AxisLevels {
                axis: d.name().to_owned(),
                channel,
                level_label: label(d),
                points: curves(d),
            })
            .filter(|a| !a.points.is_empty());
        RunUpPlot {
            title: title.to_string(),
            banner: None,
            level_label: label(vertical),
            vertical_axis: vertical.name().to_owned(),
            order: self.order,
            points: curves(vertical),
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
            loudest: other,
        }
    }
}
