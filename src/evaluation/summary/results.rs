//! What a run-up summary holds (module docs of [`super`]): per observed point, axis and order,
//! the band maxima, operating levels and margins, zones, segments, coverage, strokes and
//! foundation forces, and the whole [`RunUpSummary`].

use super::*;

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
    /// Largest tracked level of steady operation ([`crate::evaluation::segments`]; what `limit_db`
    /// judges).
    pub operating_level_db: Option<Peak>,
    /// Largest tracked velocity of steady operation (mm/s RMS).
    pub operating_velocity_mm_s: Option<Peak>,
    /// Largest tracked level of the passages (ramps, segment boundaries; dB).
    pub passage_level_db: Option<Peak>,
    /// Largest tracked level of the switch-on transient of a constant-speed run (dB).
    pub switch_on_level_db: Option<Peak>,
    /// `limit_db − level` of steady operation.
    pub margin_db: Option<f64>,
    /// Velocity zone A–D of this order's operating velocity alone (the judged zone is the
    /// overall one, [`OverallSummary::zone`]).
    pub zone: Option<char>,
}

impl AxisSummary {
    /// `<point>.<axis>`.
    pub fn name(&self) -> String {
        format!("{}.{}", self.point, self.axis)
    }

    /// The judged level: steady operation's maximum ([`crate::evaluation::segments`]; in the band with a
    /// band). `banded` is kept for the callers; the operating level already honours the band.
    pub fn judged_level(&self, banded: bool) -> Option<Peak> {
        let _ = banded;
        self.operating_level_db
    }

    /// The judged velocity: steady operation's maximum, likewise.
    pub fn judged_velocity(&self, banded: bool) -> Option<Peak> {
        let _ = banded;
        self.operating_velocity_mm_s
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

/// One segment of the programme as run ([`crate::evaluation::segments`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentSummary {
    /// The segment.
    pub segment: Segment,
    /// Tracking windows centred in it.
    pub windows: u64,
    /// The covered speeds (lowest and highest window speed, Hz).
    pub covered_hz: Option<(f64, f64)>,
    /// Its largest tracked level over every order, point and axis, and that channel
    /// (`order<k> <point>.<axis>`).
    pub peak_level_db: Option<(Peak, String)>,
    /// Its largest overall velocity (mm/s RMS) over every point and axis, and that channel.
    pub peak_overall_mm_s: Option<(Peak, String)>,
}

/// The overall levels of one observed point along one axis ([`crate::evaluation::overall`]).
#[derive(Debug, Clone, PartialEq)]
pub struct OverallSummary {
    /// The point's acceleration channel along the axis.
    pub id: ChannelId,
    /// Observed point.
    pub point: String,
    /// Axis name.
    pub axis: String,
    /// Whether this is the case's vertical axis.
    pub vertical: bool,
    /// Largest overall RMS velocity of steady operation (mm/s).
    pub velocity_mm_s: Option<Peak>,
    /// Largest overall acceleration level of steady operation (dB, the case's reference).
    pub level_db: Option<Peak>,
    /// Largest overall RMS velocity over every window of the run (mm/s).
    pub run_velocity_mm_s: Option<Peak>,
    /// Velocity zone A–D of the operating overall velocity: the judged zone.
    pub zone: Option<char>,
}

/// Per value (`None`: no window), whether it is round-off against the largest of them
/// ([`crate::frequency::negligible::structurally_zero`]): an axis the machine does not move.
fn not_excited(values: impl Iterator<Item = Option<f64>> + Clone) -> Vec<bool> {
    let loudest = values.clone().flatten().fold(0.0, f64::max);
    values
        .map(|v| v.is_none_or(|v| crate::frequency::negligible::structurally_zero(v, loudest)))
        .collect()
}

impl OrderSummary {
    /// Per axis (in `axes` order), whether its largest tracked acceleration is round-off
    /// against the order's loudest axis: printed `zero (not excited)`, not as a level.
    pub fn not_excited(&self) -> Vec<bool> {
        not_excited(self.axes.iter().map(|a| a.acceleration.map(|p| p.value)))
    }
}

impl OverallSummary {
    /// Per overall axis of `overall` (in its order), whether its largest overall velocity is
    /// round-off against the loudest axis's: printed `zero (not excited)`.
    pub fn not_excited(overall: &[OverallSummary]) -> Vec<bool> {
        not_excited(overall.iter().map(|a| a.run_velocity_mm_s.map(|p| p.value)))
    }

    /// `<point>.<axis>`.
    pub fn name(&self) -> String {
        format!("{}.{}", self.point, self.axis)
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
    /// The error bars and the verdict's state ([`crate::evaluation::accuracy`]; set by
    /// [`crate::evaluation::RunUp::summary`]).
    pub accuracy: Option<crate::evaluation::accuracy::Accuracy>,
    /// The programme's segments as run.
    pub segments: Vec<SegmentSummary>,
    /// Where the operating level comes from.
    pub operating: OperatingSource,
    /// The loudest tracked level of the switch-on transient (and its channel).
    pub switch_on: Option<(Peak, String)>,
    /// The loudest tracked level of the passages (and its channel).
    pub passage: Option<(Peak, String)>,
    /// How the run covers `band_hz` (`None` without a band).
    pub coverage: Option<Coverage>,
    /// Overall levels per observed point and axis.
    pub overall: Vec<OverallSummary>,
    /// The overall frequency range (Hz) of the last window (`None`: no window).
    pub overall_range_hz: Option<(f64, f64)>,
    /// The speed the run ends at (Hz) and the step (s): for "shorter than one window".
    pub final_speed_hz: f64,
    /// The shock and deflection summary (set by [`crate::evaluation::RunUp::summary`] for a model with
    /// foundation motion or allowed deflections).
    pub shock: Option<crate::evaluation::shock_summary::ShockSummary>,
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
