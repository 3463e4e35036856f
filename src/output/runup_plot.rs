//! The run-up plot of `simulate --plot` (SPEC §7), as a hand-written SVG document.
//!
//! Top panel: the tracked order level L(f) = 20 log10(a/a0) of the vertical axis against rotor
//! speed f for every observed point, a solid polyline in time order (a hold or a coast-down
//! revisits speeds), with the frequency-domain steady-state curve of the same point dashed in
//! the same colour; the operating band shaded; the limit as a labelled horizontal line; the
//! peak of each tracked curve marked with a dot and "`<dB> dB at <Hz> Hz`". Bottom panel (only
//! when there are strokes): the tracked stroke amplitude of every absorber stage in mm against
//! rotor speed, with the end-stop clearance as a dashed line.
//!
//! Ranges: the speed axis spans the tracked speeds (the programme's), its lower end rounded
//! down to a tick, a small margin beyond the top speed; the steady-state curve is drawn over
//! the programme's speeds only. The level axis spans the levels
//! shown, with a floor of [`LEVEL_SPAN_DB`] below the loudest so that a curve starting near
//! rest (−∞ dB at zero speed) does not flatten the rest. The stroke axis starts at zero and
//! includes the clearance unless it exceeds [`CLEARANCE_ON_SCALE`] × the largest stroke, in
//! which case the clearance is stated in a note instead of squashing the curves. Legends sit
//! right of the panels, never over the curves. Non-finite values are skipped (they break a
//! line). Drawing primitives (ticks, scales, decimated polylines) are shared with
//! `super::svg`.

use std::fmt::Write as _;
use std::path::Path;

use super::svg::{
    grid, nice_step, path_data, polylines, x_tick_labels, xml_escape, y_tick_labels, Scale, Series,
    PALETTE,
};
use super::{write_atomic, OutputError};

mod axes;
use axes::{level_axis, speed_axis, stroke_axis};

/// Everything `simulate --plot` draws (SPEC §7): top panel, tracked order level of the
/// vertical axis against rotor speed per observed point, with the frequency-domain
/// steady-state curve dashed in the same colour; band shaded; limit line; peak marked. Bottom
/// panel: absorber strokes (tracked amplitude) against rotor speed, with clearance lines.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunUpPlot {
    /// Case title.
    pub title: String,
    /// y label, e.g. "x level, dB re 2.8e-4 m/s² (peak)".
    pub level_label: String,
    /// Tracked order shown.
    pub order: u32,
    /// One per observed point (vertical axis).
    pub points: Vec<TrackedCurve>,
    /// `[evaluation] band_hz`.
    pub band_hz: Option<(f64, f64)>,
    /// `[evaluation] limit_db`.
    pub limit_db: Option<f64>,
    /// One per absorber stage (may be empty: no panel).
    pub strokes: Vec<StrokeCurve>,
}

/// The tracked and steady-state level of one observed point.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrackedCurve {
    /// Observed point name.
    pub name: String,
    /// (rotor speed Hz, level dB), in time order.
    pub tracked: Vec<(f64, f64)>,
    /// (rotor speed Hz, steady-state level dB), ascending speed.
    pub steady: Vec<(f64, f64)>,
    /// (speed Hz, dB) of the largest tracked level.
    pub peak: Option<(f64, f64)>,
}

/// The tracked stroke of one absorber stage.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StrokeCurve {
    /// `"<absorber>.<k>"`.
    pub name: String,
    /// (rotor speed Hz, stroke amplitude in m), time order.
    pub tracked: Vec<(f64, f64)>,
    /// End-stop clearance of the stage, m.
    pub clearance_m: Option<f64>,
}

/// The level axis reaches at most this far (dB) below the loudest level shown.
pub const LEVEL_SPAN_DB: f64 = 60.0;
/// A clearance larger than this multiple of the largest stroke is stated, not drawn.
pub const CLEARANCE_ON_SCALE: f64 = 5.0;

const LEFT: f64 = 80.0;
const PLOT_WIDTH: f64 = 700.0;
const TOP: f64 = 72.0;
const LEVEL_HEIGHT: f64 = 340.0;
const STROKE_GAP: f64 = 48.0;
const STROKE_HEIGHT: f64 = 210.0;
const BOTTOM: f64 = 58.0;
const LEGEND_GAP: f64 = 16.0;
const LEGEND_ROW: f64 = 18.0;
/// Approximate advance of a 12 px Helvetica character, for layout.
const CHAR_W: f64 = 6.8;
const BAND_FILL: &str = "#f2c14e";
const LIMIT_COLOUR: &str = "#222222";
const DASH: &str = "7 4";

/// Write atomically (parent directory created).
pub fn write_run_up_svg(plot: &RunUpPlot, path: &Path) -> Result<(), OutputError> {
    write_atomic(path, render_run_up_svg(plot).as_bytes())
}

/// Render to an SVG document (no file I/O).
pub fn render_run_up_svg(plot: &RunUpPlot) -> String {
    let legend_level = level_legend(plot);
    let legend_stroke = stroke_legend(&plot.strokes);
    let longest = legend_level
        .iter()
        .chain(&legend_stroke)
        .map(|e| e.label.chars().count())
        .max()
        .unwrap_or(0);
    let legend_w = 44.0 + CHAR_W * longest as f64;
    let x0 = LEFT;
    let x1 = LEFT + PLOT_WIDTH;
    let width = (x1 + LEGEND_GAP + legend_w + 12.0).ceil();
    let has_strokes = plot.strokes.iter().any(|s| !s.tracked.is_empty());
    let level_bottom = TOP + LEVEL_HEIGHT;
    let stroke_top = level_bottom + STROKE_GAP;
    let last_bottom = if has_strokes {
        stroke_top + STROKE_HEIGHT
    } else {
        level_bottom
    };
    let height = last_bottom + BOTTOM;

    let (xlo, xhi, xticks, top_hz) = speed_axis(plot);
    let xstep = nice_step(xhi - xlo, 8);
    let sx = Scale {
        d0: xlo,
        d1: xhi,
        p0: x0,
        p1: x1,
    };

    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="Helvetica, Arial, sans-serif" font-size="12">"#
    );
    let _ = writeln!(o, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        o,
        r#"<text x="{}" y="26" text-anchor="middle" font-size="16" font-weight="bold">{}</text>"#,
        (x0 + x1) / 2.0,
        xml_escape(&plot.title)
    );
    let _ = writeln!(
        o,
        r##"<text x="{}" y="48" text-anchor="middle" font-size="12" fill="#444">{}</text>"##,
        (x0 + x1) / 2.0,
        xml_escape(&format!(
            "order {}: tracked level (solid) and frequency-domain steady state (dashed)",
            plot.order
        ))
    );

    // Top panel: levels.
    let (ylo, yhi, yticks) = level_axis(plot, xlo, top_hz);
    let sy = Scale {
        d0: ylo,
        d1: yhi,
        p0: level_bottom,
        p1: TOP,
    };
    let _ = writeln!(o, r#"<g class="panel" id="levels">"#);
    frame_start(&mut o, "levels", sx, sy, &xticks, &yticks, xstep);
    if let Some((b0, b1)) = plot.band_hz.filter(|b| b.0.is_finite() && b.1.is_finite()) {
        let (b0, b1) = (b0.min(b1).max(xlo), b0.max(b1).min(xhi));
        if b1 > b0 {
            let (p0, p1) = (sx.map(b0), sx.map(b1));
            let _ = writeln!(
                o,
                r#"<rect class="band" x="{p0:.1}" y="{TOP}" width="{:.1}" height="{LEVEL_HEIGHT}" fill="{BAND_FILL}" fill-opacity="0.28"/>"#,
                p1 - p0
            );
        }
    }
    let _ = writeln!(
        o,
        r#"<g clip-path="url(#clip-levels)" fill="none" stroke-linejoin="round">"#
    );
    // Every drawn vertex (pixels), for placing the peak labels clear of the curves.
    let mut drawn: Vec<(f64, f64)> = Vec::new();
    // Dashed steady states under the solid tracked lines; points that coincide (symmetric
    // paws) stay visible because earlier lines are drawn wider.
    let n = plot.points.len();
    for (class, dash) in [("steady", true), ("tracked", false)] {
        for (j, p) in plot.points.iter().enumerate() {
            let colour = PALETTE[j % PALETTE.len()];
            let width = line_width(j, n);
            let data: Vec<(f64, f64)> = if dash {
                p.steady.iter().copied().filter(|q| q.0 <= top_hz).collect()
            } else {
                p.tracked.clone()
            };
            let lines = polylines(&series(&data), sx, sy);
            drawn.extend(lines.iter().flatten());
            let d = path_data(&lines);
            if !d.is_empty() {
                let dash = if dash {
                    format!(r#" stroke-dasharray="{DASH}""#)
                } else {
                    String::new()
                };
                let _ = writeln!(
                    o,
                    r#"<path class="{class}" stroke="{colour}" stroke-width="{width:.2}"{dash} d="{d}"/>"#
                );
            }
        }
    }
    let _ = writeln!(o, "</g>");
    if let Some(limit) = plot
        .limit_db
        .filter(|l| l.is_finite() && (ylo..=yhi).contains(l))
    {
        let py = sy.map(limit);
        let _ = writeln!(
            o,
            r#"<line class="limit" x1="{x0}" y1="{py:.1}" x2="{x1}" y2="{py:.1}" stroke="{LIMIT_COLOUR}" stroke-width="1.4"/>"#
        );
        let _ = writeln!(
            o,
            r#"<text x="{:.1}" y="{:.1}" fill="{LIMIT_COLOUR}" {HALO}>limit {} dB</text>"#,
            x0 + 6.0,
            py - 5.0,
            fmt_num(limit)
        );
    }
    peak_markers(&mut o, plot, sx, sy, &drawn);
    frame_end(&mut o, sx, sy, &plot.level_label);
    legend(&mut o, &legend_level, x1 + LEGEND_GAP, TOP, legend_w);
    if !has_strokes {
        axis_title(&mut o, sx, level_bottom);
    }
    let _ = writeln!(o, "</g>");

    // Bottom panel: strokes.
    if has_strokes {
        let axis = stroke_axis(&plot.strokes);
        let sy = Scale {
            d0: axis.lo,
            d1: axis.hi,
            p0: stroke_top + STROKE_HEIGHT,
            p1: stroke_top,
        };
        let _ = writeln!(o, r#"<g class="panel" id="strokes">"#);
        frame_start(&mut o, "strokes", sx, sy, &xticks, &axis.ticks, xstep);
        let _ = writeln!(
            o,
            r#"<g clip-path="url(#clip-strokes)" fill="none" stroke-linejoin="round">"#
        );
        for (j, s) in plot.strokes.iter().enumerate() {
            let colour = PALETTE[j % PALETTE.len()];
            let width = line_width(j, plot.strokes.len());
            let mm: Vec<(f64, f64)> = s.tracked.iter().map(|&(f, a)| (f, a * 1e3)).collect();
            let d = path_data(&polylines(&series(&mm), sx, sy));
            if !d.is_empty() {
                let _ = writeln!(
                    o,
                    r#"<path class="stroke" stroke="{colour}" stroke-width="{width:.2}" d="{d}"/>"#
                );
            }
        }
        let _ = writeln!(o, "</g>");
        for c in &axis.clearances {
            let py = sy.map(c.mm);
            let _ = writeln!(
                o,
                r#"<line class="clearance" x1="{x0}" y1="{py:.1}" x2="{x1}" y2="{py:.1}" stroke="{}" stroke-width="1.4" stroke-dasharray="{DASH}"/>"#,
                c.colour
            );
            let _ = writeln!(
                o,
                r#"<text x="{:.1}" y="{:.1}" fill="{}" {HALO}>{}</text>"#,
                x0 + 6.0,
                py - 5.0,
                c.colour,
                xml_escape(&c.label)
            );
        }
        if let Some(note) = &axis.note {
            let _ = writeln!(
                o,
                r#"<text class="note" x="{:.1}" y="{:.1}" text-anchor="end" fill="{LIMIT_COLOUR}" {HALO}>{}</text>"#,
                x1 - 6.0,
                stroke_top + 16.0,
                xml_escape(note)
            );
        }
        frame_end(&mut o, sx, sy, "stroke amplitude, mm");
        legend(
            &mut o,
            &legend_stroke,
            x1 + LEGEND_GAP,
            stroke_top,
            legend_w,
        );
        axis_title(&mut o, sx, stroke_top + STROKE_HEIGHT);
        let _ = writeln!(o, "</g>");
    }
    o.push_str("</svg>\n");
    o
}

/// White outline behind text drawn over curves.
const HALO: &str = r#"stroke="white" stroke-width="3" paint-order="stroke""#;

/// Line width of curve `j` of `n`: earlier curves wider (2.4 px down to 1.4 px), so that
/// coinciding curves (symmetric paws or absorbers) all stay visible.
fn line_width(j: usize, n: usize) -> f64 {
    if n > 1 {
        1.4 + (n - 1 - j.min(n - 1)) as f64 / (n - 1) as f64
    } else {
        1.6
    }
}

fn series(points: &[(f64, f64)]) -> Series {
    Series {
        label: String::new(),
        x: points.iter().map(|p| p.0).collect(),
        y: points.iter().map(|p| p.1).collect(),
    }
}

/// A number as an engineer writes it: at most two decimals, no trailing zeros.
fn fmt_num(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// Clip path, grid, tick labels of one panel.
fn frame_start(
    o: &mut String,
    id: &str,
    sx: Scale,
    sy: Scale,
    xticks: &[f64],
    yticks: &[f64],
    xstep: f64,
) {
    let (x0, x1, bottom, top) = (sx.p0, sx.p1, sy.p0, sy.p1);
    let _ = writeln!(
        o,
        r#"<clipPath id="clip-{id}"><rect x="{x0}" y="{top}" width="{}" height="{}"/></clipPath>"#,
        x1 - x0,
        bottom - top
    );
    grid(o, sx, sy, xticks, yticks);
    let ystep = if yticks.len() > 1 {
        yticks[1] - yticks[0]
    } else {
        1.0
    };
    let _ = writeln!(o, r#"<g class="yticks">"#);
    y_tick_labels(o, x0, sy, yticks, ystep);
    let _ = writeln!(o, r#"</g><g class="xticks">"#);
    x_tick_labels(o, bottom, sx, xticks, xstep);
    let _ = writeln!(o, "</g>");
}

/// Frame rectangle and the rotated y label.
fn frame_end(o: &mut String, sx: Scale, sy: Scale, y_label: &str) {
    let (x0, x1, bottom, top) = (sx.p0, sx.p1, sy.p0, sy.p1);
    let _ = writeln!(
        o,
        r##"<rect x="{x0}" y="{top}" width="{}" height="{}" fill="none" stroke="#333" stroke-width="1"/>"##,
        x1 - x0,
        bottom - top
    );
    let ymid = (top + bottom) / 2.0;
    let _ = writeln!(
        o,
        r#"<text x="22" y="{ymid}" text-anchor="middle" font-size="13" transform="rotate(-90 22 {ymid})">{}</text>"#,
        xml_escape(y_label)
    );
}

fn axis_title(o: &mut String, sx: Scale, bottom: f64) {
    let _ = writeln!(
        o,
        r#"<text x="{}" y="{}" text-anchor="middle" font-size="13">rotor speed, Hz</text>"#,
        (sx.p0 + sx.p1) / 2.0,
        bottom + 40.0
    );
}

/// Peak dots and their labels. A label goes right of its dot (left near the right edge),
/// raised above every curve drawn under it and above earlier labels; a label raised far from
/// its dot gets a thin leader line.
fn peak_markers(o: &mut String, plot: &RunUpPlot, sx: Scale, sy: Scale, drawn: &[(f64, f64)]) {
    const TEXT_H: f64 = 12.0;
    let mut placed: Vec<(f64, f64, f64)> = Vec::new(); // (left, right, baseline)
    let mut labels = String::new();
    for (j, p) in plot.points.iter().enumerate() {
        let Some((f, db)) = p.peak.filter(|q| q.0.is_finite() && q.1.is_finite()) else {
            continue;
        };
        if !(sx.d0..=sx.d1).contains(&f) || !(sy.d0..=sy.d1).contains(&db) {
            continue;
        }
        let colour = PALETTE[j % PALETTE.len()];
        let (px, py) = (sx.map(f), sy.map(db));
        let _ = writeln!(
            o,
            r#"<circle class="peak" cx="{px:.1}" cy="{py:.1}" r="4.5" fill="{colour}" stroke="white" stroke-width="1.2"/>"#
        );
        let text = format!("{db:.1} dB at {f:.2} Hz");
        let w = CHAR_W * text.chars().count() as f64;
        let right = px + 8.0 + w <= sx.p1 - 4.0;
        let left = if right { px + 8.0 } else { px - 8.0 - w };
        let (l, r) = (left - 3.0, left + w + 3.0);
        let highest = drawn
            .iter()
            .filter(|v| (l..=r).contains(&v.0))
            .fold(py, |a, v| a.min(v.1));
        let mut base = (py - 7.0).min(highest - 5.0);
        while let Some(b) = placed
            .iter()
            .find(|b| l < b.1 && r > b.0 && base > b.2 - TEXT_H - 3.0 && base - TEXT_H - 3.0 < b.2)
        {
            base = b.2 - TEXT_H - 4.0;
        }
        let base = base.max(sy.p1 + TEXT_H + 2.0);
        placed.push((l, r, base));
        if py - base > 22.0 {
            let lx = if right { left + 4.0 } else { left + w - 4.0 };
            let _ = writeln!(
                o,
                r#"<line class="leader" x1="{px:.1}" y1="{:.1}" x2="{lx:.1}" y2="{:.1}" stroke="{colour}" stroke-width="0.8"/>"#,
                py - 5.0,
                base + 3.0
            );
        }
        let (tx, anchor) = if right {
            (left, "start")
        } else {
            (left + w, "end")
        };
        let _ = writeln!(
            labels,
            r#"<text class="peak-label" x="{tx:.1}" y="{base:.1}" text-anchor="{anchor}" fill="{colour}" font-weight="bold" {HALO}>{}</text>"#,
            xml_escape(&text)
        );
    }
    o.push_str(&labels);
}

/// How a legend entry is drawn.
#[derive(Clone, Copy)]
enum Swatch {
    Line(&'static str),
    Dashed(&'static str),
    Band,
    Dot,
}

struct LegendEntry {
    swatch: Swatch,
    label: String,
}

fn level_legend(plot: &RunUpPlot) -> Vec<LegendEntry> {
    let mut v = Vec::new();
    for (j, p) in plot.points.iter().enumerate() {
        let colour = PALETTE[j % PALETTE.len()];
        v.push(LegendEntry {
            swatch: Swatch::Line(colour),
            label: format!("{} tracked", p.name),
        });
        if !p.steady.is_empty() {
            v.push(LegendEntry {
                swatch: Swatch::Dashed(colour),
                label: format!("{} steady state", p.name),
            });
        }
    }
    if let Some((b0, b1)) = plot.band_hz.filter(|b| b.0.is_finite() && b.1.is_finite()) {
        v.push(LegendEntry {
            swatch: Swatch::Band,
            label: format!("band {}–{} Hz", fmt_num(b0.min(b1)), fmt_num(b0.max(b1))),
        });
    }
    if let Some(l) = plot.limit_db.filter(|l| l.is_finite()) {
        v.push(LegendEntry {
            swatch: Swatch::Line(LIMIT_COLOUR),
            label: format!("limit {} dB", fmt_num(l)),
        });
    }
    if plot.points.iter().any(|p| p.peak.is_some()) {
        v.push(LegendEntry {
            swatch: Swatch::Dot,
            label: "peak of the tracked level".to_owned(),
        });
    }
    v
}

fn stroke_legend(strokes: &[StrokeCurve]) -> Vec<LegendEntry> {
    strokes
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.tracked.is_empty())
        .map(|(j, s)| LegendEntry {
            swatch: Swatch::Line(PALETTE[j % PALETTE.len()]),
            label: s.name.clone(),
        })
        .collect()
}

fn legend(o: &mut String, entries: &[LegendEntry], lx: f64, ly: f64, w: f64) {
    if entries.is_empty() {
        return;
    }
    let h = 8.0 + LEGEND_ROW * entries.len() as f64;
    let _ = writeln!(
        o,
        r##"<g class="legend"><rect x="{lx:.1}" y="{ly:.1}" width="{w:.1}" height="{h:.1}" fill="white" stroke="#999"/>"##
    );
    for (row, e) in entries.iter().enumerate() {
        let yy = ly + 17.0 + LEGEND_ROW * row as f64;
        let (a, b, mid) = (lx + 8.0, lx + 34.0, yy - 4.0);
        let _ = match e.swatch {
            Swatch::Line(c) => writeln!(
                o,
                r#"<line x1="{a:.1}" y1="{mid:.1}" x2="{b:.1}" y2="{mid:.1}" stroke="{c}" stroke-width="2"/>"#
            ),
            Swatch::Dashed(c) => writeln!(
                o,
                r#"<line x1="{a:.1}" y1="{mid:.1}" x2="{b:.1}" y2="{mid:.1}" stroke="{c}" stroke-width="2" stroke-dasharray="{DASH}"/>"#
            ),
            Swatch::Band => writeln!(
                o,
                r#"<rect x="{a:.1}" y="{:.1}" width="{:.1}" height="12" fill="{BAND_FILL}" fill-opacity="0.45"/>"#,
                mid - 6.0,
                b - a
            ),
            Swatch::Dot => writeln!(
                o,
                r##"<circle cx="{:.1}" cy="{mid:.1}" r="4.5" fill="#666"/>"##,
                (a + b) / 2.0
            ),
        };
        let _ = writeln!(
            o,
            r#"<text x="{:.1}" y="{yy:.1}">{}</text>"#,
            lx + 40.0,
            xml_escape(&e.label)
        );
    }
    let _ = writeln!(o, "</g>");
}

#[cfg(test)]
mod tests;
