//! The run-up summary (SPEC §7): what the tracked levels, velocities, strokes and foundation
//! forces reach, where, and how that compares with the case's `[evaluation]` criteria.
//!
//! * **Level** of an observed point along an axis: `L = 20 log10(a / a0)` of the tracked
//!   order-k acceleration amplitude `a`, RMS (`a/√2`) or peak as the case's `[levels]` says
//!   ([`LevelReference::level_db`]).
//! * **Velocity**: the tracked order-k velocity amplitude as RMS in mm/s, `1000 · v / √2`.
//! * **Band maxima**: the largest of each over the windows whose mean rotor speed lies in
//!   `band_hz` (inclusive).
//! * **Margin** to `limit_db`: `limit − L_max` over the band (the whole run without a band);
//!   positive is under the limit.
//! * **Velocity zone** of the band's (the run's) largest velocity by `zones_mm_s`
//!   `[z1, z2, z3]`: A for `v ≤ z1`, B for `v ≤ z2`, C for `v ≤ z3`, D above.
//! * **Stroke** of every absorber stage and **foundation force** per axis: the largest
//!   `|value|` over every step of the run (what the end stops and the foundation see: every
//!   order and the transient together), and the largest tracked order-k amplitude.
//!   Stroke margin: `clearance_m − max |stroke|` (negative: the stops are hit).

use serde::{Deserialize, Serialize};

use crate::channel::{Channel, ChannelId, ChannelIndex, Dof, Quantity};
use crate::model::{Evaluation, LevelReference, Model, BODY_DOFS};
use crate::time::StepSignals;

use super::tracking::{OrderTracker, RunUpStateError};

/// The largest value of a quantity and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// The value (units of the quantity).
    pub value: f64,
    /// Rotor speed there (Hz).
    pub speed_hz: f64,
    /// Time there (s).
    pub t: f64,
}

/// A running maximum.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Running(Option<Peak>);

impl Running {
    fn offer(&mut self, value: f64, speed_hz: f64, t: f64) {
        if value.is_finite() && self.0.is_none_or(|p| value > p.value) {
            self.0 = Some(Peak { value, speed_hz, t });
        }
    }
}

/// One observed point along one axis at one order.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisSummary {
    /// The tracked channel: the point's acceleration along the axis (its level and, with
    /// [`crate::channel::Quantity::Velocity`], its velocity); look summaries up by it.
    pub id: ChannelId,
    /// Observed point.
    pub point: String,
    /// Axis name (`x`, `y`, `z`).
    pub axis: String,
    /// Whether this is the case's vertical axis.
    pub vertical: bool,
    /// Largest tracked level over the run (dB, the case's reference).
    pub level_db: Option<Peak>,
    /// Largest tracked velocity over the run (mm/s RMS).
    pub velocity_mm_s: Option<Peak>,
    /// Largest tracked level inside `band_hz` (dB).
    pub band_level_db: Option<Peak>,
    /// Largest tracked velocity inside `band_hz` (mm/s RMS).
    pub band_velocity_mm_s: Option<Peak>,
    /// Largest tracked acceleration amplitude over the run (m/s²): tells round-off from a
    /// level.
    pub acceleration: Option<Peak>,
    /// `limit_db − level` over the band (over the run without a band).
    pub margin_db: Option<f64>,
    /// Velocity zone A–D of the band's (the run's) largest velocity.
    pub zone: Option<char>,
}

impl AxisSummary {
    /// `<point>.<axis>`.
    pub fn name(&self) -> String {
        format!("{}.{}", self.point, self.axis)
    }

    /// The judged level: the band's maximum with a band, the run's without.
    pub fn judged_level(&self, banded: bool) -> Option<Peak> {
        if banded {
            self.band_level_db
        } else {
            self.level_db
        }
    }

    /// The judged velocity: the band's maximum with a band, the run's without.
    pub fn judged_velocity(&self, banded: bool) -> Option<Peak> {
        if banded {
            self.band_velocity_mm_s
        } else {
            self.velocity_mm_s
        }
    }
}

/// The points and axes of one load order.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderSummary {
    /// Load order k.
    pub order: u32,
    /// Per observed point (case order), the vertical axis first, then the others in x, y, z order.
    pub axes: Vec<AxisSummary>,
}

/// One absorber stage or one foundation axis: a largest value over every step and the
/// largest tracked amplitude per order.
#[derive(Debug, Clone, PartialEq)]
pub struct Extreme {
    /// The trace channel: [`ChannelId::stroke`] or [`ChannelId::foundation_force`]; look
    /// extremes up by it.
    pub id: ChannelId,
    /// `<absorber>.<k>` or the axis (`x`, `y`, `z`).
    pub name: String,
    /// Largest `|value|` over every step.
    pub max: Option<Peak>,
    /// Largest tracked amplitude per order (the order of [`RunUpSummary::orders`]).
    pub tracked: Vec<Option<Peak>>,
    /// The stage's end-stop clearance (m); `None` for forces.
    pub clearance_m: Option<f64>,
}

impl Extreme {
    /// `clearance − max |stroke|` (m), when a clearance is given.
    pub fn margin_m(&self) -> Option<f64> {
        Some(self.clearance_m? - self.max?.value)
    }
}

/// The run-up summary (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct RunUpSummary {
    /// How levels are referred.
    pub levels: LevelReference,
    /// The criteria judged against.
    pub evaluation: Evaluation,
    /// Tracking windows fitted.
    pub windows: u64,
    /// Per load order.
    pub orders: Vec<OrderSummary>,
    /// Per absorber stage with a spring.
    pub strokes: Vec<Extreme>,
    /// Per body axis along which a support acts.
    pub foundation: Vec<Extreme>,
    /// Steps seen.
    pub steps: u64,
    /// The error bars and the verdict's state ([`super::accuracy`]; set by
    /// [`super::RunUp::summary`]).
    pub accuracy: Option<super::accuracy::Accuracy>,
}

/// Velocity zone by the boundaries `[A/B, B/C, C/D]`.
pub fn zone(v_mm_s: f64, bounds: &[f64; 3]) -> char {
    match bounds.iter().position(|&b| v_mm_s <= b) {
        Some(0) => 'A',
        Some(1) => 'B',
        Some(2) => 'C',
        _ => 'D',
    }
}

#[derive(Debug, Clone)]
struct AxisTrack {
    id: ChannelId,
    point: String,
    axis: usize,
    acc: Option<usize>,
    vel: Option<usize>,
    level: Running,
    velocity: Running,
    band_level: Running,
    band_velocity: Running,
    accel: Running,
}

#[derive(Debug, Clone)]
struct ExtremeTrack {
    id: ChannelId,
    name: String,
    /// The channel as a combination of the step's signals.
    combo: Vec<(usize, f64)>,
    tracked: Vec<(Option<usize>, Running)>,
    max: Running,
    clearance_m: Option<f64>,
}

/// Builds a [`RunUpSummary`] from the steps and the tracking rows of a run.
#[derive(Debug, Clone)]
pub struct SummaryBuilder {
    levels: LevelReference,
    evaluation: Evaluation,
    vertical: usize,
    orders: Vec<u32>,
    /// Per order: time column of the tracking row, and the axes.
    axes: Vec<(Option<usize>, Vec<AxisTrack>)>,
    strokes: Vec<ExtremeTrack>,
    foundation: Vec<ExtremeTrack>,
    windows: u64,
    steps: u64,
}

/// What a [`SummaryBuilder`] has accumulated: every running maximum and the counts
/// (serialisable, to continue a run bit for bit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryState {
    /// Per order, per axis: level, velocity, band level, band velocity, acceleration.
    axes: Vec<Vec<[Running; 5]>>,
    /// Strokes then foundation axes: the maximum and the tracked maxima per order.
    extremes: Vec<(Running, Vec<Running>)>,
    windows: u64,
    steps: u64,
}

impl SummaryBuilder {
    /// What the builder has accumulated ([`Self::restore`] continues from it).
    pub fn state(&self) -> SummaryState {
        SummaryState {
            axes: self
                .axes
                .iter()
                .map(|(_, list)| {
                    list.iter()
                        .map(|a| [a.level, a.velocity, a.band_level, a.band_velocity, a.accel])
                        .collect()
                })
                .collect(),
            extremes: self
                .strokes
                .iter()
                .chain(&self.foundation)
                .map(|e| (e.max, e.tracked.iter().map(|(_, r)| *r).collect()))
                .collect(),
            windows: self.windows,
            steps: self.steps,
        }
    }

    /// Continue from `state` (of a builder of the same model, evaluation and tracker).
    pub fn restore(&mut self, state: SummaryState) -> Result<(), RunUpStateError> {
        let axes_fit = state.axes.len() == self.axes.len()
            && state
                .axes
                .iter()
                .zip(&self.axes)
                .all(|(s, (_, a))| s.len() == a.len());
        let extremes: Vec<&mut ExtremeTrack> = self
            .strokes
            .iter_mut()
            .chain(&mut self.foundation)
            .collect();
        let extremes_fit = state.extremes.len() == extremes.len()
            && state
                .extremes
                .iter()
                .zip(&extremes)
                .all(|((_, t), e)| t.len() == e.tracked.len());
        if !(axes_fit && extremes_fit) {
            return Err(RunUpStateError {
                what: "the summary's maxima are of other points, orders or stages",
            });
        }
        for (e, (max, tracked)) in extremes.into_iter().zip(state.extremes) {
            e.max = max;
            for ((_, r), s) in e.tracked.iter_mut().zip(tracked) {
                *r = s;
            }
        }
        for ((_, list), s) in self.axes.iter_mut().zip(state.axes) {
            for (a, [level, velocity, band_level, band_velocity, accel]) in list.iter_mut().zip(s) {
                (a.level, a.velocity, a.band_level, a.band_velocity, a.accel) =
                    (level, velocity, band_level, band_velocity, accel);
            }
        }
        self.windows = state.windows;
        self.steps = state.steps;
        Ok(())
    }

    /// A summary of `model` judged by `evaluation`, for a trace of `trace` channels with
    /// their combinations `map` of the step's signals ([`crate::time::Integrator::trace_map`]),
    /// tracked by `tracker`.
    pub fn new(
        model: &Model,
        evaluation: &Evaluation,
        trace: &[Channel],
        map: &[Vec<(usize, f64)>],
        tracker: &OrderTracker,
    ) -> SummaryBuilder {
        let vertical = model.vertical.index();
        let mut axis_order = vec![vertical];
        axis_order.extend((0..3).filter(|&a| a != vertical));
        let axes = tracker
            .orders()
            .iter()
            .map(|&k| {
                let list = model
                    .observers
                    .iter()
                    .enumerate()
                    .flat_map(|(p, o)| {
                        axis_order.iter().map(move |&a| {
                            let ax = Dof::TRANSLATIONS[a];
                            AxisTrack {
                                id: ChannelId::point(p, Quantity::Acceleration, ax),
                                point: o.name.clone(),
                                axis: a,
                                acc: tracker.amplitude_index_of(
                                    k,
                                    ChannelId::point(p, Quantity::Acceleration, ax),
                                ),
                                vel: tracker.amplitude_index_of(
                                    k,
                                    ChannelId::point(p, Quantity::Velocity, ax),
                                ),
                                level: Running::default(),
                                velocity: Running::default(),
                                band_level: Running::default(),
                                band_velocity: Running::default(),
                                accel: Running::default(),
                            }
                        })
                    })
                    .collect();
                (tracker.time_index(k), list)
            })
            .collect();
        let index = ChannelIndex::new(trace);
        let extreme = |id: ChannelId, name: String, clearance_m: Option<f64>| {
            let column = index.get(id)?;
            Some(ExtremeTrack {
                id,
                tracked: tracker
                    .orders()
                    .iter()
                    .map(|&k| (tracker.amplitude_index_of(k, id), Running::default()))
                    .collect(),
                name,
                combo: map[column].clone(),
                max: Running::default(),
                clearance_m,
            })
        };
        let mut strokes = Vec::new();
        for (ai, a) in model.absorbers.iter().enumerate() {
            for k in 1..=a.stages {
                strokes.extend(extreme(
                    ChannelId::stroke(ai, k - 1),
                    format!("{}.{k}", a.name),
                    a.clearance_m,
                ));
            }
        }
        let foundation = Dof::TRANSLATIONS
            .iter()
            .filter_map(|&ax| extreme(ChannelId::foundation_force(ax), ax.name().to_string(), None))
            .collect();
        SummaryBuilder {
            levels: model.levels,
            evaluation: *evaluation,
            vertical,
            orders: tracker.orders().to_vec(),
            axes,
            strokes,
            foundation,
            windows: 0,
            steps: 0,
        }
    }

    /// A step (every step).
    pub fn step(&mut self, s: &StepSignals<'_>) {
        self.steps += 1;
        for e in self.strokes.iter_mut().chain(self.foundation.iter_mut()) {
            let v: f64 = e.combo.iter().map(|&(j, c)| c * s.basis[j]).sum();
            e.max.offer(v.abs(), s.speed_hz, s.t);
        }
    }

    /// A tracking row ([`OrderTracker::channels`]).
    pub fn tracked(&mut self, row: &[f64]) {
        self.windows += 1;
        let band = self.evaluation.band_hz;
        for (o, (time, axes)) in self.axes.iter_mut().enumerate() {
            let Some(ti) = *time else { continue };
            let (t, speed) = (row[ti], row[ti + 1]);
            let inside = band.is_some_and(|(lo, hi)| speed >= lo && speed <= hi);
            for a in axes.iter_mut() {
                if let Some(i) = a.acc {
                    let l = self.levels.level_db(row[i]);
                    a.level.offer(l, speed, t);
                    a.accel.offer(row[i], speed, t);
                    if inside {
                        a.band_level.offer(l, speed, t);
                    }
                }
                if let Some(i) = a.vel {
                    let v = 1e3 * row[i] / std::f64::consts::SQRT_2;
                    a.velocity.offer(v, speed, t);
                    if inside {
                        a.band_velocity.offer(v, speed, t);
                    }
                }
            }
            for e in self.strokes.iter_mut().chain(self.foundation.iter_mut()) {
                if let (Some(i), r) = &mut e.tracked[o] {
                    r.offer(row[*i], speed, t);
                }
            }
        }
    }

    /// The summary so far.
    pub fn summary(&self) -> RunUpSummary {
        let ev = self.evaluation;
        let banded = ev.band_hz.is_some();
        let orders = self
            .orders
            .iter()
            .zip(&self.axes)
            .map(|(&order, (_, axes))| OrderSummary {
                order,
                axes: axes
                    .iter()
                    .map(|a| {
                        let judged = if banded { a.band_level.0 } else { a.level.0 };
                        let judged_v = if banded {
                            a.band_velocity.0
                        } else {
                            a.velocity.0
                        };
                        AxisSummary {
                            id: a.id,
                            point: a.point.clone(),
                            axis: BODY_DOFS[a.axis].to_string(),
                            vertical: a.axis == self.vertical,
                            level_db: a.level.0,
                            velocity_mm_s: a.velocity.0,
                            band_level_db: a.band_level.0,
                            band_velocity_mm_s: a.band_velocity.0,
                            acceleration: a.accel.0,
                            margin_db: ev.limit_db.zip(judged).map(|(l, p)| l - p.value),
                            zone: judged_v.map(|p| zone(p.value, &ev.zones_mm_s)),
                        }
                    })
                    .collect(),
            })
            .collect();
        let extremes = |list: &[ExtremeTrack]| -> Vec<Extreme> {
            list.iter()
                .map(|e| Extreme {
                    id: e.id,
                    name: e.name.clone(),
                    max: e.max.0,
                    tracked: e.tracked.iter().map(|(_, r)| r.0).collect(),
                    clearance_m: e.clearance_m,
                })
                .collect()
        };
        RunUpSummary {
            levels: self.levels,
            evaluation: ev,
            windows: self.windows,
            orders,
            strokes: extremes(&self.strokes),
            foundation: extremes(&self.foundation),
            steps: self.steps,
            accuracy: None,
        }
    }
}
