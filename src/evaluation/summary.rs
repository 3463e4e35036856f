//! The run-up summary (SPEC §7): what the tracked levels, velocities, strokes and foundation
//! forces reach, where, and how that compares with the case's `[evaluation]` criteria.
//!
//! * **Level** of an observed point along an axis: `L = 20 log10(a / a0)` of the tracked
//!   order-k acceleration amplitude `a`, RMS (`a/√2`) or peak as the case's `[levels]` says
//!   ([`LevelReference::level_db`]).
//! * **Velocity**: the tracked order-k velocity amplitude as RMS in mm/s, `1000 · v / √2`.
//! * **Band maxima**: the largest of each over the windows whose mean rotor speed lies in
//!   `band_hz` (inclusive).
//! * **Operating level**: the largest over the windows of steady operation
//!   ([`super::segments`]: holds in the band, a constant-speed run once settled; the ramp's
//!   in-band windows when there is no hold in the band). **Margin** to `limit_db`:
//!   `limit − L_max` of operation; positive is under the limit. Passage and switch-on peaks are
//!   kept apart.
//! * **Velocity zone** by `zones_mm_s` `[z1, z2, z3]` (A for `v ≤ z1`, B for `v ≤ z2`, C for
//!   `v ≤ z3`, D above): the judged zone is that of the operating *overall* velocity per point
//!   and axis ([`super::overall`]); [`AxisSummary::zone`] is one order's alone.
//! * **Coverage** of the band ([`super::coverage`]).
//! * **Stroke** of every absorber stage and **foundation force** per axis: the largest
//!   `|value|` over every step of the run (what the end stops and the foundation see: every
//!   order and the transient together), and the largest tracked order-k amplitude.
//!   Stroke margin: `clearance_m − max |stroke|` (negative: the stops are hit).

use serde::{Deserialize, Serialize};

use crate::channel::{Channel, ChannelId, ChannelIndex, Dof, Quantity};
use crate::model::{Evaluation, LevelReference, Model, Rotor, BODY_DOFS};
use crate::time::StepSignals;

use super::coverage::{split_band, steady_state_max, Coverage};
use super::overall::OverallBuilder;
use super::segments::{segments, Classifier, OperatingSource, Role, Segment, SegmentKind};
use super::tracking::{OrderTracker, RunUpStateError};

mod results;
pub use results::{
    zone, AxisSummary, Extreme, OrderSummary, OverallSummary, RunUpSummary, SegmentSummary,
};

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
    /// Per [`Role`] (operation, switch-on, passage) and the passages in the band: level and
    /// velocity.
    by_role: [(Running, Running); 4],
}

/// Index into `by_role`.
fn role_index(r: Role) -> usize {
    match r {
        Role::Operation => 0,
        Role::SwitchOn => 1,
        Role::Passage => 2,
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct OverallTrack {
    id: ChannelId,
    point: String,
    axis: usize,
    /// Per role as `by_role`: velocity and level; then over every window.
    by_role: [(Running, Running); 4],
    all: Running,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct SegmentTrack {
    windows: u64,
    speeds: Option<(f64, f64)>,
    level: (Running, String),
    overall: (Running, String),
}

fn offer_named(r: &mut (Running, String), v: f64, speed: f64, t: f64, name: impl Fn() -> String) {
    if v.is_finite() && r.0 .0.is_none_or(|p| v > p.value) {
        r.0.offer(v, speed, t);
        r.1 = name();
    }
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
    classifier: Classifier,
    segs: Vec<SegmentTrack>,
    /// Windows per role (`by_role` order).
    role_windows: [u64; 4],
    overall: OverallBuilder,
    overall_tracks: Vec<OverallTrack>,
    overall_range: Option<(f64, f64)>,
    /// The model, for the steady state over uncovered speeds.
    model: Box<Model>,
    final_speed_hz: f64,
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
    /// The verdict's running figures: per order and axis the maxima per window role, the
    /// segments', the windows per role, the overall levels' builder and maxima.
    verdict: VerdictState,
}

/// The part of [`SummaryState`] the verdict accumulates (issue 19: segments, roles, overall).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct VerdictState {
    by_role: Vec<Vec<[(Running, Running); 4]>>,
    segs: Vec<SegmentTrack>,
    role_windows: [u64; 4],
    overall: OverallBuilder,
    overall_tracks: Vec<OverallTrack>,
    overall_range: Option<(f64, f64)>,
    final_speed_hz: f64,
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
            verdict: VerdictState {
                by_role: self
                    .axes
                    .iter()
                    .map(|(_, list)| list.iter().map(|a| a.by_role).collect())
                    .collect(),
                segs: self.segs.clone(),
                role_windows: self.role_windows,
                overall: self.overall.clone(),
                overall_tracks: self.overall_tracks.clone(),
                overall_range: self.overall_range,
                final_speed_hz: self.final_speed_hz,
            },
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
        let v = &state.verdict;
        let verdict_fit = v.by_role.len() == self.axes.len()
            && v.by_role
                .iter()
                .zip(&self.axes)
                .all(|(s, (_, a))| s.len() == a.len())
            && v.segs.len() == self.segs.len()
            && v.overall_tracks.len() == self.overall_tracks.len();
        if !(axes_fit && extremes_fit && verdict_fit) {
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
        let v = state.verdict;
        for ((_, list), s) in self.axes.iter_mut().zip(v.by_role) {
            for (a, r) in list.iter_mut().zip(s) {
                a.by_role = r;
            }
        }
        self.segs = v.segs;
        self.role_windows = v.role_windows;
        self.overall = v.overall;
        self.overall_tracks = v.overall_tracks;
        self.overall_range = v.overall_range;
        self.final_speed_hz = v.final_speed_hz;
        Ok(())
    }

    /// A summary of `model` judged by `evaluation`, for a trace of `trace` channels with
    /// their combinations `map` of the step's signals ([`crate::time::Integrator::trace_map`]),
    /// tracked by `tracker`; the run follows `rotor` for `duration` s in steps of `h` s, and a
    /// hold switched on at t = 0 is settled from `settle_s` ([`super::segments`]).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: &Model,
        evaluation: &Evaluation,
        trace: &[Channel],
        map: &[Vec<(usize, f64)>],
        tracker: &OrderTracker,
        rotor: &Rotor,
        duration: f64,
        h: f64,
        settle_s: Option<f64>,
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
                                by_role: Default::default(),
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
        let segs = segments(rotor, duration);
        let seg_tracks = segs
            .iter()
            .map(|_| SegmentTrack {
                windows: 0,
                speeds: None,
                level: (Running::default(), String::new()),
                overall: (Running::default(), String::new()),
            })
            .collect();
        let overall = OverallBuilder::new(model, evaluation, &index, map, h);
        let overall_tracks = overall
            .axes()
            .into_iter()
            .map(|(id, p, a)| OverallTrack {
                id,
                point: model.observers[p].name.clone(),
                axis: a,
                by_role: Default::default(),
                all: Running::default(),
            })
            .collect();
        SummaryBuilder {
            classifier: Classifier::new(segs, evaluation.band_hz, evaluation.window_rev, settle_s),
            segs: seg_tracks,
            role_windows: [0; 4],
            overall,
            overall_tracks,
            overall_range: None,
            model: Box::new(model.clone()),
            final_speed_hz: rotor.speed_hz(duration),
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
        if let Some(w) = self.overall.step(s) {
            let role = role_index(self.classifier.role(w.t, w.speed_hz));
            let in_band = self.classifier.in_band(w.speed_hz);
            let seg = self.classifier.segment_of(w.t);
            self.overall_range = Some(w.range_hz);
            for (i, o) in self.overall_tracks.iter_mut().enumerate() {
                let v = w.velocity_mm_s[i];
                let l = self
                    .levels
                    .level_db(std::f64::consts::SQRT_2 * w.accel_rms[i]);
                o.all.offer(v, w.speed_hz, w.t);
                o.by_role[role].0.offer(v, w.speed_hz, w.t);
                o.by_role[role].1.offer(l, w.speed_hz, w.t);
                if role == 2 && in_band {
                    o.by_role[3].0.offer(v, w.speed_hz, w.t);
                    o.by_role[3].1.offer(l, w.speed_hz, w.t);
                }
                if let Some(k) = seg {
                    let name = || format!("{}.{}", o.point, BODY_DOFS[o.axis]);
                    offer_named(&mut self.segs[k].overall, v, w.speed_hz, w.t, name);
                }
            }
        }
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
            let role = role_index(self.classifier.role(t, speed));
            let in_band = self.classifier.in_band(speed);
            let seg = self.classifier.segment_of(t);
            if o == 0 {
                self.role_windows[role] += 1;
                if role == 2 && in_band {
                    self.role_windows[3] += 1;
                }
                if let Some(k) = seg {
                    let sg = &mut self.segs[k];
                    sg.windows += 1;
                    sg.speeds = Some(
                        sg.speeds
                            .map_or((speed, speed), |(a, b)| (a.min(speed), b.max(speed))),
                    );
                }
            }
            let order = self.orders[o];
            for a in axes.iter_mut() {
                if let Some(i) = a.acc {
                    let l = self.levels.level_db(row[i]);
                    a.level.offer(l, speed, t);
                    a.accel.offer(row[i], speed, t);
                    if inside {
                        a.band_level.offer(l, speed, t);
                    }
                    a.by_role[role].0.offer(l, speed, t);
                    if role == 2 && in_band {
                        a.by_role[3].0.offer(l, speed, t);
                    }
                    if let Some(k) = seg {
                        let name = || format!("order{order} {}.{}", a.point, BODY_DOFS[a.axis]);
                        offer_named(&mut self.segs[k].level, l, speed, t, name);
                    }
                }
                if let Some(i) = a.vel {
                    let v = 1e3 * row[i] / std::f64::consts::SQRT_2;
                    a.velocity.offer(v, speed, t);
                    if inside {
                        a.band_velocity.offer(v, speed, t);
                    }
                    a.by_role[role].1.offer(v, speed, t);
                    if role == 2 && in_band {
                        a.by_role[3].1.offer(v, speed, t);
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
        // where the operating level comes from (segments module docs)
        let hold_at_start = self
            .classifier
            .segments()
            .first()
            .is_some_and(|s| s.kind == SegmentKind::Hold && s.t0 == 0.0);
        let (operating, op) = if self.role_windows[0] > 0 {
            (
                OperatingSource::Holds {
                    settled_from_s: self.classifier.settle_s().filter(|_| hold_at_start),
                },
                0,
            )
        } else if self.role_windows[1] > 0 {
            (
                OperatingSource::Unsettled {
                    settle_s: self.classifier.settle_s().unwrap_or(f64::NAN),
                },
                1,
            )
        } else {
            (OperatingSource::Ramp, 3)
        };
        let orders: Vec<OrderSummary> = self
            .orders
            .iter()
            .zip(&self.axes)
            .map(|(&order, (_, axes))| OrderSummary {
                order,
                axes: axes
                    .iter()
                    .map(|a| {
                        let judged = a.by_role[op].0 .0;
                        let judged_v = a.by_role[op].1 .0;
                        AxisSummary {
                            operating_level_db: judged,
                            operating_velocity_mm_s: judged_v,
                            passage_level_db: a.by_role[2].0 .0,
                            switch_on_level_db: a.by_role[1].0 .0,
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
        let loudest = |pick: &dyn Fn(&AxisSummary) -> Option<Peak>| -> Option<(Peak, String)> {
            orders
                .iter()
                .flat_map(|o: &OrderSummary| {
                    o.axes.iter().filter_map(move |a| {
                        pick(a).map(|p| (p, format!("order{} {}", o.order, a.name())))
                    })
                })
                .max_by(|x, y| x.0.value.total_cmp(&y.0.value))
        };
        let switch_on = loudest(&|a| a.switch_on_level_db);
        let passage = loudest(&|a| a.passage_level_db);
        let segments = self
            .classifier
            .segments()
            .iter()
            .zip(&self.segs)
            .map(|(s, t)| SegmentSummary {
                segment: *s,
                windows: t.windows,
                covered_hz: t.speeds,
                peak_level_db: t.level.0 .0.map(|p| (p, t.level.1.clone())),
                peak_overall_mm_s: t.overall.0 .0.map(|p| (p, t.overall.1.clone())),
            })
            .collect::<Vec<_>>();
        let coverage = ev.band_hz.map(|band| {
            // windows are a revolution apart: a segment whose neighbour has windows too is
            // covered up to the speed of their common boundary (coverage module docs)
            let has = |i: usize| segments.get(i).is_some_and(|s| s.covered_hz.is_some());
            let covered: Vec<(f64, f64)> = segments
                .iter()
                .enumerate()
                .filter_map(|(i, s)| {
                    let (mut lo, mut hi) = s.covered_hz?;
                    for (near, f) in [
                        (i > 0 && has(i - 1), s.segment.f0),
                        (has(i + 1), s.segment.f1),
                    ] {
                        if near {
                            lo = lo.min(f);
                            hi = hi.max(f);
                        }
                    }
                    Some((lo, hi))
                })
                .collect();
            let (covered, uncovered) = split_band(band, &covered);
            let steady = steady_state_max(&self.model, &uncovered);
            Coverage {
                band_hz: band,
                covered,
                uncovered,
                steady_state_max: steady,
            }
        });
        let overall = self
            .overall_tracks
            .iter()
            .map(|o| {
                let v = o.by_role[op].0 .0;
                OverallSummary {
                    id: o.id,
                    point: o.point.clone(),
                    axis: BODY_DOFS[o.axis].to_string(),
                    vertical: o.axis == self.vertical,
                    velocity_mm_s: v,
                    level_db: o.by_role[op].1 .0,
                    run_velocity_mm_s: o.all.0,
                    zone: v.map(|p| zone(p.value, &ev.zones_mm_s)),
                }
            })
            .collect();
        RunUpSummary {
            segments,
            operating,
            switch_on,
            passage,
            coverage,
            overall,
            overall_range_hz: self.overall_range,
            final_speed_hz: self.final_speed_hz,
            levels: self.levels,
            evaluation: ev,
            windows: self.windows,
            orders,
            strokes: extremes(&self.strokes),
            foundation: extremes(&self.foundation),
            steps: self.steps,
            accuracy: None,
            shock: None,
        }
    }
}
