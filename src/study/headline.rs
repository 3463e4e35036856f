//! The headline figures of each command, computed by the same functions whether the command
//! runs by hand or as a study point (SPEC §8):
//!
//! * `response`: the largest level of every observed point and axis over the response grid
//!   ([`level_maxima`]; the command prints `<point>.<axis>: max L dB at f Hz`);
//! * `validate`: the largest error over the speeds and whether every transient settled
//!   ([`validate_speeds`]);
//! * `simulate`: the run-up summary's figures (SPEC §7, [`run_up_columns`],
//!   [`run_up_figures`]);
//! * `tune` ([`crate::frequency::tune`]) and `modes` ([`crate::frequency::complex_modes`])
//!   report what their library functions return.

use crate::channel::{ChannelId, Dof, Quantity};
use crate::evaluation::{Peak, RunUpSummary};
use crate::frequency::ResponseTable;
use crate::model::{ElementKind, Model, BODY_DOFS};
use crate::steady::{validate_models, SpeedReport, ValidateError, ValidateSettings};

/// The three body axes, in column order.
pub const AXES: [&str; 3] = ["x", "y", "z"];

/// The largest level of one observed point along one axis.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelMaximum {
    /// `<point>.<axis>`.
    pub channel: String,
    /// The largest level, dB; `-inf` when the axis never moves.
    pub level_db: f64,
    /// The frequency of the largest level, Hz (NaN when the axis never moves).
    pub f_hz: f64,
}

/// For every observed point and axis (case order, x y z), the largest finite level of the
/// response table and its frequency.
pub fn level_maxima(model: &Model, table: &ResponseTable) -> Vec<LevelMaximum> {
    // columns by id, built once: a look-up per observed point and axis stays O(1), so the
    // maxima of N points cost O(N) (issue 10, item 11)
    let columns = table.columns_by_id();
    let freqs = columns.get(&ChannelId::FREQUENCY).copied().unwrap_or(&[]);
    let mut out = Vec::new();
    for (p, o) in model.observers.iter().enumerate() {
        for (axis, ax) in Dof::TRANSLATIONS.into_iter().zip(AXES) {
            let col = columns
                .get(&ChannelId::point(p, Quantity::Acceleration, axis).level())
                .copied()
                .unwrap_or(&[]);
            let best = col
                .iter()
                .enumerate()
                .filter(|(_, l)| l.is_finite())
                .max_by(|x, y| x.1.total_cmp(y.1));
            out.push(LevelMaximum {
                channel: format!("{}.{ax}", o.name),
                level_db: best.map_or(f64::NEG_INFINITY, |b| *b.1),
                f_hz: best.map_or(f64::NAN, |b| freqs.get(b.0).copied().unwrap_or(f64::NAN)),
            });
        }
    }
    out
}

/// The result of validating at several speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidateSummary {
    /// Largest error over every speed and channel.
    pub max_error: f64,
    /// Whether every transient was confirmed to have died out.
    pub settled: bool,
}

impl ValidateSummary {
    /// Whether the domains agree: every error within `tolerance` and every transient settled.
    pub fn agrees(&self, tolerance: f64) -> bool {
        self.max_error <= tolerance && self.settled
    }
}

/// Validate at every speed in turn; `progress(i, t, t_end)` for speed `i`, `report` after each
/// speed. An error names the speed it happened at.
pub fn validate_speeds(
    model: &Model,
    speeds: &[f64],
    settings: &ValidateSettings,
    progress: &mut dyn FnMut(usize, f64, f64),
    report: &mut dyn FnMut(&SpeedReport),
) -> Result<ValidateSummary, (f64, ValidateError)> {
    let mut s = ValidateSummary {
        max_error: 0.0,
        settled: true,
    };
    for (i, &f) in speeds.iter().enumerate() {
        let r = validate_models(model, model, f, settings, &mut |t, te| progress(i, t, te))
            .map_err(|e| (f, e))?;
        report(&r);
        s.max_error = s.max_error.max(r.max_error);
        s.settled &= r.settled;
    }
    Ok(s)
}

/// The columns of a `simulate` point (SPEC §7 summary figures): per observed point, along the
/// vertical axis, the largest tracked level (dB, the case's reference; inside `band_hz` when
/// the case has one), the largest tracked velocity (mm/s RMS, likewise) and the zone of the
/// overall velocity of steady operation (1 = A … 4 = D, the summary's judged zone); then the margin to `limit_db` over every point and axis (NaN without a
/// limit), the largest stroke of any absorber stage (m, over every step) and the largest
/// foundation force per axis with a support (N, over every step). With several load orders a
/// point's figure is its largest over the orders.
pub fn run_up_columns(model: &Model) -> Vec<String> {
    let v = BODY_DOFS[model.vertical.index()];
    let mut c: Vec<String> = model
        .observers
        .iter()
        .flat_map(|o| {
            ["peak_level_db", "peak_vel_mm_s", "zone"].map(|f| format!("{}.{v}.{f}", o.name))
        })
        .collect();
    c.push("margin_db".into());
    c.push("max_stroke_m".into());
    c.extend(
        foundation_axes(model)
            .into_iter()
            .map(|a| format!("foundation.{}.max_force_n", BODY_DOFS[a])),
    );
    c
}

/// Body axes along which some support acts, ascending.
fn foundation_axes(model: &Model) -> Vec<usize> {
    let mut axes: Vec<usize> = model
        .elements
        .iter()
        .filter_map(|e| match e.kind {
            ElementKind::Support { axis, .. } => Some(axis),
            _ => None,
        })
        .collect();
    axes.sort_unstable();
    axes.dedup();
    axes
}

/// The figures of [`run_up_columns`] from a run's summary.
pub fn run_up_figures(model: &Model, summary: &RunUpSummary) -> Vec<f64> {
    let banded = summary.evaluation.band_hz.is_some();
    let vertical = Dof::from(model.vertical);
    let value = |p: Option<Peak>| p.map_or(f64::NAN, |p| p.value);
    let mut out = Vec::new();
    for p in 0..model.observers.len() {
        let id = ChannelId::point(p, Quantity::Acceleration, vertical);
        let axes = summary
            .orders
            .iter()
            .flat_map(|os| os.axes.iter())
            .filter(|a| a.id == id);
        let (mut level, mut vel) = (f64::NAN, f64::NAN);
        for a in axes {
            level = level.max(value(a.judged_level(banded)));
            vel = vel.max(value(a.judged_velocity(banded)));
        }
        // the judged zone: of the overall velocity of steady operation (every order and the
        // transient together, issue 19 point 3), as the summary's overall table gives it
        let zone = summary
            .overall
            .iter()
            .find(|o| o.id == id)
            .and_then(|o| o.zone)
            .map_or(f64::NAN, |z| f64::from(z as u8 - b'A' + 1));
        out.extend([level, vel, zone]);
    }
    let loudest = summary.loudest().map(|(_, _, p)| p.value);
    out.push(
        summary
            .evaluation
            .limit_db
            .zip(loudest)
            .map_or(f64::NAN, |(l, p)| l - p),
    );
    out.push(
        summary
            .strokes
            .iter()
            .map(|e| value(e.max))
            .fold(f64::NAN, f64::max),
    );
    for a in foundation_axes(model) {
        out.push(
            summary
                .foundation
                .iter()
                .find(|e| e.id == ChannelId::foundation_force(Dof::TRANSLATIONS[a]))
                .map_or(f64::NAN, |e| value(e.max)),
        );
    }
    out
}
