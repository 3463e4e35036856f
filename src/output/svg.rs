//! Hand-written SVG line plots: one or more panels stacked vertically, sharing the x axis.
//!
//! Each [`Panel`] has its own y axis with "nice" 1-2-5 ticks, a light grid and a legend;
//! series get distinct colours (a ten-colour palette, repeated with dashes beyond ten).
//! Non-finite points break the line. Long traces are decimated per pixel column, keeping
//! for every run of consecutive points falling in one column its first, minimum, maximum
//! and last point (in their original order), so the drawn envelope is exact and a
//! 10⁶-point trace costs a few thousand path vertices. All text is XML-escaped. The file is
//! written atomically (see [`write_atomic`]).

use std::fmt::Write as _;
use std::path::Path;

use super::{write_atomic, OutputError};

/// One line: `y` against `x` (same length; extra values of the longer one are ignored).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
}

/// One panel: a y axis and its series.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// y-axis label.
    pub y_label: String,
    /// The lines of the panel.
    pub series: Vec<Series>,
}

/// A figure: panels stacked vertically sharing the x axis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Plot {
    /// Title above the top panel.
    pub title: String,
    /// x-axis label below the bottom panel.
    pub x_label: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

const WIDTH: f64 = 900.0;
const PANEL_HEIGHT: f64 = 250.0;
const PANEL_GAP: f64 = 20.0;
const MARGIN_LEFT: f64 = 85.0;
const MARGIN_RIGHT: f64 = 25.0;
const MARGIN_TOP: f64 = 45.0;
const MARGIN_BOTTOM: f64 = 55.0;
/// The line colours, in order (series beyond ten repeat them dashed).
pub(crate) const PALETTE: [&str; 10] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// Write `plot` as an SVG file at `path` (atomically; the parent directory is created).
pub fn write_svg(plot: &Plot, path: &Path) -> Result<(), OutputError> {
    write_atomic(path, render_svg(plot).as_bytes())
}

/// Escape `s` for XML text and attribute values.
pub fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Characters not allowed in XML 1.0.
            c if (c as u32) < 0x20 && !matches!(c, '\t' | '\n' | '\r') => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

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

/// A pixel column's (index, px, py) of first, top-most, bottom-most and last point.
type Bucket = (i64, [(usize, f64, f64); 4]);

/// Decimate one series into polylines (pixel coordinates), broken at non-finite points.
pub(crate) fn polylines(s: &Series, sx: Scale, sy: Scale) -> Vec<Vec<(f64, f64)>> {
    let mut lines = Vec::new();
    let mut line: Vec<(f64, f64)> = Vec::new();
    // Current bucket: pixel column and indices (into the pixel points) of first/min/max/last.
    let mut bucket: Option<Bucket> = None;
    let flush = |bucket: &mut Option<Bucket>, line: &mut Vec<(f64, f64)>| {
        if let Some((_, pts)) = bucket.take() {
            let mut pts = pts.to_vec();
            pts.sort_by_key(|p| p.0);
            pts.dedup_by_key(|p| p.0);
            line.extend(pts.iter().map(|p| (p.1, p.2)));
        }
    };
    for (i, (&x, &y)) in s.x.iter().zip(&s.y).enumerate() {
        if !(x.is_finite() && y.is_finite()) {
            flush(&mut bucket, &mut line);
            if !line.is_empty() {
                lines.push(std::mem::take(&mut line));
            }
            continue;
        }
        let (px, py) = (sx.map(x), sy.map(y));
        let col = px.floor() as i64;
        let p = (i, px, py);
        match &mut bucket {
            Some((c, pts)) if *c == col => {
                // pts = [first, min-y (smallest pixel y = largest value), max, last]
                if py < pts[1].2 {
                    pts[1] = p;
                }
                if py > pts[2].2 {
                    pts[2] = p;
                }
                pts[3] = p;
            }
            _ => {
                flush(&mut bucket, &mut line);
                bucket = Some((col, [p; 4]));
            }
        }
    }
    flush(&mut bucket, &mut line);
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// SVG path data (`M x y L x y …`) of pixel polylines; a lone point becomes a dot-sized
/// segment so that it shows.
pub(crate) fn path_data(lines: &[Vec<(f64, f64)>]) -> String {
    let mut d = String::new();
    for line in lines {
        for (i, (px, py)) in line.iter().enumerate() {
            let _ = write!(d, "{}{px:.1} {py:.1}", if i == 0 { "M" } else { "L" });
        }
        if line.len() == 1 {
            let _ = write!(d, "h0.1");
        }
    }
    d
}

/// Light grid lines at the ticks, across the frame `[sx.p0, sx.p1] × [sy.p1, sy.p0]`.
pub(crate) fn grid(o: &mut String, sx: Scale, sy: Scale, xticks: &[f64], yticks: &[f64]) {
    let (x0, x1, bottom, top) = (sx.p0, sx.p1, sy.p0, sy.p1);
    let _ = writeln!(o, r##"<g stroke="#e0e0e0" stroke-width="1">"##);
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

/// Render `plot` as an SVG document.
pub fn render_svg(plot: &Plot) -> String {
    let n_panels = plot.panels.len().max(1);
    let height = MARGIN_TOP
        + n_panels as f64 * PANEL_HEIGHT
        + (n_panels - 1) as f64 * PANEL_GAP
        + MARGIN_BOTTOM;
    let (x0, x1) = (MARGIN_LEFT, WIDTH - MARGIN_RIGHT);
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" viewBox="0 0 {WIDTH} {height}" font-family="Helvetica, Arial, sans-serif" font-size="12">"#
    );
    let _ = writeln!(o, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        o,
        r#"<text x="{}" y="{}" text-anchor="middle" font-size="16" font-weight="bold">{}</text>"#,
        WIDTH / 2.0,
        MARGIN_TOP / 2.0 + 6.0,
        xml_escape(&plot.title)
    );

    let all_x = plot
        .panels
        .iter()
        .flat_map(|p| p.series.iter())
        .flat_map(|s| s.x.iter().take(s.y.len()));
    let (xmin, xmax) = finite_range(all_x);
    let (xlo, xhi, xticks) = nice_ticks(xmin, xmax, 8);
    let xstep = if xticks.len() > 1 {
        xticks[1] - xticks[0]
    } else {
        1.0
    };
    let sx = Scale {
        d0: xlo,
        d1: xhi,
        p0: x0,
        p1: x1,
    };

    let empty = Panel::default();
    let panels: Vec<&Panel> = if plot.panels.is_empty() {
        vec![&empty]
    } else {
        plot.panels.iter().collect()
    };
    for (k, panel) in panels.iter().enumerate() {
        let top = MARGIN_TOP + k as f64 * (PANEL_HEIGHT + PANEL_GAP);
        let bottom = top + PANEL_HEIGHT;
        let ys = panel.series.iter().flat_map(|s| s.y.iter().take(s.x.len()));
        let (ymin, ymax) = finite_range(ys);
        let (ylo, yhi, yticks) = nice_ticks(ymin, ymax, 5);
        let ystep = if yticks.len() > 1 {
            yticks[1] - yticks[0]
        } else {
            1.0
        };
        let sy = Scale {
            d0: ylo,
            d1: yhi,
            p0: bottom,
            p1: top,
        };

        let _ = writeln!(o, r#"<g class="panel" id="panel{k}">"#);
        let _ = writeln!(
            o,
            r#"<clipPath id="clip{k}"><rect x="{x0}" y="{top}" width="{}" height="{PANEL_HEIGHT}"/></clipPath>"#,
            x1 - x0
        );
        grid(&mut o, sx, sy, &xticks, &yticks);
        y_tick_labels(&mut o, sx.p0, sy, &yticks, ystep);
        if k + 1 == panels.len() {
            x_tick_labels(&mut o, sy.p0, sx, &xticks, xstep);
            let _ = writeln!(
                o,
                r#"<text x="{}" y="{}" text-anchor="middle" font-size="13">{}</text>"#,
                (x0 + x1) / 2.0,
                bottom + 40.0,
                xml_escape(&plot.x_label)
            );
        }
        let ymid = (top + bottom) / 2.0;
        let _ = writeln!(
            o,
            r#"<text x="18" y="{ymid}" text-anchor="middle" font-size="13" transform="rotate(-90 18 {ymid})">{}</text>"#,
            xml_escape(&panel.y_label)
        );

        // Series.
        let _ = writeln!(
            o,
            r#"<g clip-path="url(#clip{k})" fill="none" stroke-width="1.2" stroke-linejoin="round">"#
        );
        for (j, s) in panel.series.iter().enumerate() {
            let colour = PALETTE[j % PALETTE.len()];
            let dash = if j >= PALETTE.len() {
                r#" stroke-dasharray="6 3""#
            } else {
                ""
            };
            let d = path_data(&polylines(s, sx, sy));
            if !d.is_empty() {
                let _ = writeln!(o, r#"<path stroke="{colour}"{dash} d="{d}"/>"#);
            }
        }
        let _ = writeln!(o, "</g>");
        // Frame.
        let _ = writeln!(
            o,
            r##"<rect x="{x0}" y="{top}" width="{}" height="{PANEL_HEIGHT}" fill="none" stroke="#333" stroke-width="1"/>"##,
            x1 - x0
        );
        // Legend.
        let labelled: Vec<(usize, &Series)> = panel
            .series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.label.is_empty())
            .collect();
        if !labelled.is_empty() {
            let longest = labelled
                .iter()
                .map(|(_, s)| s.label.chars().count())
                .max()
                .unwrap_or(0);
            let w = 34.0 + 7.0 * longest as f64;
            let h = 8.0 + 16.0 * labelled.len() as f64;
            let lx = x1 - w - 8.0;
            let ly = top + 8.0;
            let _ = writeln!(o, r#"<g class="legend">"#);
            let _ = writeln!(
                o,
                r##"<rect x="{lx:.1}" y="{ly:.1}" width="{w:.1}" height="{h:.1}" fill="white" fill-opacity="0.85" stroke="#999"/>"##
            );
            for (row, (j, s)) in labelled.iter().enumerate() {
                let colour = PALETTE[j % PALETTE.len()];
                let dash = if *j >= PALETTE.len() {
                    r#" stroke-dasharray="6 3""#
                } else {
                    ""
                };
                let yy = ly + 14.0 + 16.0 * row as f64;
                let _ = writeln!(
                    o,
                    r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}"{dash} stroke-width="2"/>"#,
                    lx + 6.0,
                    yy - 4.0,
                    lx + 26.0,
                    yy - 4.0
                );
                let _ = writeln!(
                    o,
                    r#"<text x="{:.1}" y="{yy:.1}">{}</text>"#,
                    lx + 30.0,
                    xml_escape(&s.label)
                );
            }
            let _ = writeln!(o, "</g>");
        }
        let _ = writeln!(o, "</g>");
    }
    o.push_str("</svg>\n");
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_1_2_5() {
        assert_eq!(nice_step(10.0, 5), 2.0);
        assert_eq!(nice_step(1.0, 10), 0.1);
        assert_eq!(nice_step(3.0, 6), 0.5);
        assert!((nice_step(7e-6, 5) - 2e-6).abs() < 1e-20);
        let (lo, hi, t) = nice_ticks(48.0, 51.25, 8);
        assert_eq!((lo, hi), (48.0, 51.5));
        assert_eq!(t.len(), 8);
        let (lo, hi, t) = nice_ticks(-0.3, 0.7, 5);
        assert_eq!((lo, hi), (-0.4, 0.8));
        assert!(t.contains(&0.0));
        // degenerate and empty ranges
        let (lo, hi, _) = nice_ticks(2.0, 2.0, 5);
        assert!(lo < 2.0 && hi > 2.0);
        let (lo, hi, _) = nice_ticks(f64::INFINITY, f64::NEG_INFINITY, 5);
        assert_eq!((lo, hi), (0.0, 1.0));
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick_label(48.5, 0.5), "48.5");
        assert_eq!(tick_label(50.0, 10.0), "50");
        assert_eq!(tick_label(0.0, 1e-6), "0");
        assert_eq!(tick_label(2e-6, 1e-6), "2e\u{2212}6");
        assert_eq!(tick_label(1.5e-6, 5e-7), "1.5e\u{2212}6");
    }

    #[test]
    fn escape() {
        assert_eq!(xml_escape(r#"a<b>&"c'"#), "a&lt;b&gt;&amp;&quot;c&apos;");
    }

    #[test]
    fn nan_breaks_line_and_decimation_keeps_extremes() {
        let s = Series {
            label: "s".into(),
            x: vec![0.0, 1.0, 2.0, 3.0, 4.0],
            y: vec![0.0, 1.0, f64::NAN, 3.0, 4.0],
        };
        let sx = Scale {
            d0: 0.0,
            d1: 4.0,
            p0: 0.0,
            p1: 400.0,
        };
        let sy = Scale {
            d0: 0.0,
            d1: 4.0,
            p0: 400.0,
            p1: 0.0,
        };
        let lines = polylines(&s, sx, sy);
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].len(), 2);
        // many points in one pixel column: first, max, min, last kept
        let x: Vec<f64> = (0..1000).map(|i| i as f64 * 1e-6).collect();
        let y: Vec<f64> = (0..1000).map(|i| ((i * 7919) % 1000) as f64).collect();
        let s = Series {
            label: String::new(),
            x,
            y,
        };
        let sy = Scale {
            d0: 0.0,
            d1: 1000.0,
            p0: 1000.0,
            p1: 0.0,
        };
        let lines = polylines(&s, sx, sy);
        assert_eq!(lines.len(), 1);
        assert!(lines[0].len() <= 4);
        let ys: Vec<f64> = lines[0].iter().map(|p| p.1).collect();
        assert!(ys.contains(&sy.map(999.0)) && ys.contains(&sy.map(0.0)));
    }
}
