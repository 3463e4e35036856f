//! Axes of every plot: 1-2-5 ticks ([`nice_step`], [`nice_ticks`]) and their labels, the
//! linear data-to-pixel [`Scale`], and the light grid.

use super::*;

/// Step of "nice" ticks (1, 2 or 5 × 10ⁿ) giving about `target` intervals over `span`.
pub fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span.abs() / target.max(1) as f64;
    if !raw.is_finite() || raw <= 0.0 {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    let frac = raw / mag;
    let nice = if frac <= 1.0 {
        1.0
    } else if frac <= 2.0 {
        2.0
    } else if frac <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// Axis bounds widened to whole ticks and the ticks: `(lo, hi, ticks)`.
pub fn nice_ticks(min: f64, max: f64, target: usize) -> (f64, f64, Vec<f64>) {
    let (mut min, mut max) = if min.is_finite() && max.is_finite() && min <= max {
        (min, max)
    } else {
        (0.0, 1.0)
    };
    if max - min <= f64::EPSILON * max.abs().max(min.abs()).max(f64::MIN_POSITIVE) {
        let pad = if min == 0.0 { 1.0 } else { 0.1 * min.abs() };
        min -= pad;
        max += pad;
    }
    let step = nice_step(max - min, target);
    let lo = (min / step).floor() * step;
    let hi = (max / step).ceil() * step;
    let n = ((hi - lo) / step).round() as usize;
    let ticks = (0..=n)
        .map(|i| {
            let v = lo + i as f64 * step;
            if v.abs() < step * 1e-9 {
                0.0
            } else {
                v
            }
        })
        .collect();
    (lo, hi, ticks)
}

/// Tick label for `v` on an axis with tick spacing `step`.
pub fn tick_label(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".to_owned();
    }
    let big = v.abs().max(step.abs());
    if (1e-3..1e6).contains(&step.abs()) && big < 1e6 {
        let decimals = (-step.abs().log10().floor()).max(0.0) as usize;
        format!("{v:.decimals$}")
    } else {
        // Mantissa digits enough to tell neighbouring ticks apart.
        let exp = v.abs().log10().floor();
        let digits = (exp - step.abs().log10().floor()).clamp(0.0, 15.0) as usize;
        let s = format!("{v:.digits$e}");
        s.replace("e-", "e\u{2212}")
    }
}

/// Linear map of `[d0, d1]` (data) onto `[p0, p1]` (pixels).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scale {
    pub(crate) d0: f64,
    pub(crate) d1: f64,
    pub(crate) p0: f64,
    pub(crate) p1: f64,
}

impl Scale {
    /// The pixel coordinate of `v`.
    pub(crate) fn map(&self, v: f64) -> f64 {
        let t = (v - self.d0) / (self.d1 - self.d0);
        // Clamp far-off values so coordinates stay printable.
        (self.p0 + t * (self.p1 - self.p0)).clamp(-1e6, 1e6)
    }
}

/// `(min, max)` of the finite values (`(inf, -inf)` when there are none).
pub(crate) fn finite_range<'a>(values: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

/// Light grid lines at the ticks, across the frame `[sx.p0, sx.p1] × [sy.p1, sy.p0]`.
pub(crate) fn grid(o: &mut String, sx: Scale, sy: Scale, xticks: &[f64], yticks: &[f64]) {
    let (x0, x1, bottom, top) = (sx.p0, sx.p1, sy.p0, sy.p1);
    let _ = writeln!(
        o,
        r#"<g class="grid" stroke="{GRID_COLOUR}" stroke-width="1">"#
    );
    for &t in xticks {
        let px = sx.map(t);
        let _ = writeln!(
            o,
            r#"<line x1="{px:.1}" y1="{top}" x2="{px:.1}" y2="{bottom}"/>"#
        );
    }
    for &t in yticks {
        let py = sy.map(t);
        let _ = writeln!(
            o,
            r#"<line x1="{x0}" y1="{py:.1}" x2="{x1}" y2="{py:.1}"/>"#
        );
    }
    let _ = writeln!(o, "</g>");
}

/// Tick labels of a y axis, right-aligned left of the frame edge `x0`.
pub(crate) fn y_tick_labels(o: &mut String, x0: f64, sy: Scale, yticks: &[f64], ystep: f64) {
    tick_labels(o, "end", yticks, ystep, |t| (x0 - 6.0, sy.map(t) + 4.0));
}

/// Tick labels of an x axis, centred below the frame edge `bottom`.
pub(crate) fn x_tick_labels(o: &mut String, bottom: f64, sx: Scale, xticks: &[f64], xstep: f64) {
    tick_labels(o, "middle", xticks, xstep, |t| (sx.map(t), bottom + 18.0));
}

/// Tick labels anchored at `at(tick)` (pixels).
fn tick_labels(
    o: &mut String,
    anchor: &str,
    ticks: &[f64],
    step: f64,
    at: impl Fn(f64) -> (f64, f64),
) {
    let _ = writeln!(o, r#"<g text-anchor="{anchor}">"#);
    for &t in ticks {
        let (x, y) = at(t);
        let _ = writeln!(
            o,
            r#"<text x="{x:.1}" y="{y:.1}">{}</text>"#,
            xml_escape(&tick_label(t, step))
        );
    }
    let _ = writeln!(o, "</g>");
}
