//! The axes of the run-up plot: the speed range of the programme, the level range floored
//! below the loudest level, the stroke range and what it shows of the clearances.

use super::{
    fmt_num, RunUpPlot, StrokeCurve, TrackedCurve, CLEARANCE_ON_SCALE, LEVEL_SPAN_DB, LIMIT_COLOUR,
};
use crate::output::svg::{finite_range, nice_step, nice_ticks, PALETTE};

/// The speed axis: `(lo, hi, ticks)` over the tracked speeds (strokes included), else the
/// steady-state speeds; `lo` rounded down to a tick, `hi` up to one when that is 1–2 % of
/// the span beyond the top speed, else 1.5 % of the span beyond it (so that a hold there is not
/// drawn on the frame); the ticks inside; and the top speed, beyond which no steady state is
/// drawn.
pub(super) fn speed_axis(plot: &RunUpPlot) -> (f64, f64, Vec<f64>, f64) {
    let tracked = plot
        .points
        .iter()
        .flat_map(|p| p.tracked.iter().map(|q| &q.0))
        .chain(
            plot.strokes
                .iter()
                .flat_map(|s| s.tracked.iter().map(|q| &q.0)),
        );
    let (mut lo, mut hi) = finite_range(tracked);
    if lo > hi {
        (lo, hi) = finite_range(
            plot.points
                .iter()
                .flat_map(|p| p.steady.iter().map(|q| &q.0)),
        );
    }
    if lo > hi {
        (lo, hi) = (0.0, 1.0);
    }
    if hi - lo <= 1e-9 * hi.abs().max(1.0) {
        let pad = (0.05 * hi.abs()).max(0.5);
        (lo, hi) = (lo - pad, hi + pad);
    }
    let top = hi;
    let step = nice_step(hi - lo, 8);
    let lo = (lo / step).floor() * step;
    let up = (hi / step).ceil() * step;
    let hi = if up - hi <= 0.02 * (hi - lo) && up - hi >= 0.01 * (hi - lo) {
        up
    } else {
        hi + 0.015 * (hi - lo)
    };
    let n = ((hi - lo) / step + 1e-9).floor() as usize;
    let ticks = (0..=n).map(|i| lo + i as f64 * step).collect();
    (lo, hi, ticks, top)
}

/// The level axis: the levels shown (tracked; steady state over the programme's speeds;
/// the limit), floored at [`LEVEL_SPAN_DB`] below the loudest, with headroom for the peak
/// labels.
pub(super) fn level_axis(
    points: &[TrackedCurve],
    limit_db: Option<f64>,
    xlo: f64,
    xhi: f64,
) -> (f64, f64, Vec<f64>) {
    let shown: Vec<f64> = points
        .iter()
        .flat_map(|p| {
            p.tracked
                .iter()
                .chain(p.steady.iter().filter(|q| (xlo..=xhi).contains(&q.0)))
        })
        .map(|q| q.1)
        .chain(limit_db)
        .collect();
    let (lo, hi) = finite_range(shown.iter());
    if lo > hi {
        return nice_ticks(0.0, 1.0, 6);
    }
    let lo = lo.max(hi - LEVEL_SPAN_DB);
    let span = (hi - lo).max(1.0);
    nice_ticks(lo - 0.02 * span, hi + 0.15 * span, 6)
}

/// A clearance line of the stroke panel (mm).
pub(super) struct Clearance {
    pub(super) mm: f64,
    pub(super) colour: &'static str,
    pub(super) label: String,
}

/// The stroke axis (mm) and what it shows of the clearances.
pub(super) struct StrokeAxis {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) ticks: Vec<f64>,
    pub(super) clearances: Vec<Clearance>,
    pub(super) note: Option<String>,
}

pub(super) fn stroke_axis(strokes: &[StrokeCurve]) -> StrokeAxis {
    let (_, smax) = finite_range(strokes.iter().flat_map(|s| s.tracked.iter().map(|q| &q.1)));
    let smax_mm = if smax.is_finite() { smax * 1e3 } else { 0.0 };
    // Distinct clearances, each with the stages it applies to.
    let mut groups: Vec<(f64, Vec<usize>)> = Vec::new();
    for (j, s) in strokes.iter().enumerate() {
        let Some(c) = s.clearance_m.filter(|c| c.is_finite() && *c > 0.0) else {
            continue;
        };
        let mm = c * 1e3;
        match groups.iter_mut().find(|g| (g.0 - mm).abs() <= 1e-9 * mm) {
            Some(g) => g.1.push(j),
            None => groups.push((mm, vec![j])),
        }
    }
    let every_stage = groups.len() == 1 && groups[0].1.len() == strokes.len();
    let mut clearances = Vec::new();
    let mut off_scale = Vec::new();
    for (mm, stages) in &groups {
        let on_scale = smax_mm > 0.0 && *mm <= CLEARANCE_ON_SCALE * smax_mm;
        let whose = if every_stage {
            String::new()
        } else {
            let names: Vec<&str> = stages.iter().map(|&j| strokes[j].name.as_str()).collect();
            format!(" ({})", names.join(", "))
        };
        if on_scale {
            clearances.push(Clearance {
                mm: *mm,
                colour: if groups.len() == 1 {
                    LIMIT_COLOUR
                } else {
                    PALETTE[stages[0] % PALETTE.len()]
                },
                label: format!("clearance {} mm{whose}", fmt_num(*mm)),
            });
        } else {
            off_scale.push(format!("{} mm{whose}", fmt_num(*mm)));
        }
    }
    let note = (!off_scale.is_empty()).then(|| {
        let ratio = if smax_mm > 0.0 {
            let r = groups.iter().map(|g| g.0).fold(f64::INFINITY, f64::min) / smax_mm;
            format!(", ≥ {:.0}× the largest stroke", r.floor())
        } else {
            String::new()
        };
        format!("clearance {} off scale{ratio}", off_scale.join(", "))
    });
    let top = clearances
        .iter()
        .map(|c| c.mm)
        .fold(smax_mm, f64::max)
        .max(f64::MIN_POSITIVE);
    let (lo, hi, ticks) = nice_ticks(0.0, top * 1.08, 5);
    StrokeAxis {
        lo,
        hi,
        ticks,
        clearances,
        note,
    }
}
