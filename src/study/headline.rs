//! The headline figures of each command, computed by the same functions whether the command
//! runs by hand or as a study point (SPEC §8):
//!
//! * `response`: the largest level of every observed point and axis over the response grid
//!   ([`level_maxima`]; the command prints `<point>.<axis>: max L dB at f Hz`);
//! * `validate`: the largest error over the speeds and whether every transient settled
//!   ([`validate_speeds`]);
//! * `simulate`: the peak acceleration level of every observed point and axis over the written
//!   rows ([`PeakLevels`]: `L = level_db(max |a|)` with the case's reference, the largest
//!   absolute acceleration taken as the amplitude). This stands in for the run-up summary of
//!   SPEC §7, which is not built yet;
//! * `tune` ([`crate::frequency::tune`]) and `modes` ([`crate::frequency::complex_modes`])
//!   report what their library functions return.

use crate::channel::Channel;
use crate::frequency::ResponseTable;
use crate::model::{LevelReference, Model};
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
    // columns by name, built once: a look-up per observed point and axis stays O(1), so the
    // maxima of N points cost O(N) (issue 10, item 11)
    let columns = table.columns_by_name();
    let freqs = columns.get("f_hz").copied().unwrap_or(&[]);
    let mut out = Vec::new();
    for o in &model.observers {
        for ax in AXES {
            let col = columns
                .get(format!("{}.{ax}.level_db", o.name).as_str())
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

/// Largest absolute acceleration of every observed point and axis over written rows.
#[derive(Debug, Clone)]
pub struct PeakLevels {
    /// `(column in the row, "<point>.<axis>")`.
    channels: Vec<(usize, String)>,
    peak: Vec<f64>,
}

impl PeakLevels {
    /// Track the `observe/<point>/acceleration/<axis>` channels of a trace.
    pub fn new(channels: &[Channel]) -> PeakLevels {
        let channels: Vec<(usize, String)> = channels
            .iter()
            .enumerate()
            .filter_map(|(i, c)| {
                let p: Vec<&str> = c.path.split('/').collect();
                (p.len() == 4 && p[0] == "observe" && p[2] == "acceleration")
                    .then(|| (i, format!("{}.{}", p[1], p[3])))
            })
            .collect();
        let peak = vec![0.0; channels.len()];
        PeakLevels { channels, peak }
    }

    /// A written row.
    pub fn add(&mut self, row: &[f64]) {
        for (k, (i, _)) in self.channels.iter().enumerate() {
            if let Some(v) = row.get(*i) {
                self.peak[k] = self.peak[k].max(v.abs());
            }
        }
    }

    /// `(channel, peak |a| m/s², level dB)` per observed point and axis.
    pub fn levels(&self, reference: &LevelReference) -> Vec<(String, f64, f64)> {
        self.channels
            .iter()
            .zip(&self.peak)
            .map(|((_, n), &a)| (n.clone(), a, reference.level_db(a)))
            .collect()
    }
}
