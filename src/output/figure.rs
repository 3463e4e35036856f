//! Drawing pieces shared by the Campbell diagram ([`super::campbell`]) and the waterfall
//! ([`super::waterfall_plot`]): the document frame, a panel's axes, a legend box and labels
//! spread along an edge.
//!
//! Text widths follow the run-up plot's width model (0.6 em per character, 0.65 em bold;
//! 0.8 em above and 0.25 em below the baseline), so the same text-box test applies.

use std::fmt::Write as _;

use super::svg::{grid, x_tick_labels, xml_escape, y_tick_labels, Scale};

/// Band fill of the operating speed band (the run-up plot's).
pub(crate) const BAND_FILL: &str = "#f2c14e";

/// Width (px) of `text` at `size` px.
pub(crate) fn text_width(text: &str, size: f64, bold: bool) -> f64 {
    (if bold { 0.65 } else { 0.6 }) * size * text.chars().count() as f64
}

/// The whole document: white background, the body, the root font.
pub(crate) fn document(width: f64, height: f64, body: &str) -> String {
    let (width, height) = (width.ceil(), height.ceil());
    let mut doc = String::with_capacity(body.len() + 400);
    let _ = writeln!(
        doc,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="Helvetica, Arial, sans-serif" font-size="12">"#
    );
    let _ = writeln!(doc, r#"<rect width="100%" height="100%" fill="white"/>"#);
    doc.push_str(body);
    doc.push_str("</svg>\n");
    doc
}

/// A bold title centred at `(x, y)`, its size lowered (not below 11 px) to fit `width`.
pub(crate) fn title(o: &mut String, x: f64, y: f64, width: f64, text: &str) {
    let size = 16f64
        .min(width / (0.65 * text.chars().count().max(1) as f64))
        .max(11.0);
    let _ = writeln!(
        o,
        r#"<text class="title" x="{x:.1}" y="{y:.1}" text-anchor="middle" font-size="{size:.1}" font-weight="bold">{}</text>"#,
        xml_escape(text)
    );
}

/// A grey sub-title line centred at `(x, y)`.
pub(crate) fn subtitle(o: &mut String, x: f64, y: f64, text: &str) {
    let _ = writeln!(
        o,
        r##"<text class="subtitle" x="{x:.1}" y="{y:.1}" text-anchor="middle" font-size="12" fill="#444">{}</text>"##,
        xml_escape(text)
    );
}

/// Clip path `clip-<id>`, grid, tick labels of a panel (x tick labels only when
/// `x_labels`).
pub(crate) fn axes(
    o: &mut String,
    id: &str,
    (sx, sy): (Scale, Scale),
    (xticks, xstep): (&[f64], f64),
    (yticks, ystep): (&[f64], f64),
    x_labels: bool,
) {
    let (x0, x1, bottom, top) = (sx.p0, sx.p1, sy.p0, sy.p1);
    let _ = writeln!(
        o,
        r#"<clipPath id="clip-{id}"><rect x="{x0}" y="{top}" width="{}" height="{}"/></clipPath>"#,
        x1 - x0,
        bottom - top
    );
    grid(o, sx, sy, xticks, yticks);
    let _ = writeln!(o, r#"<g class="yticks">"#);
    y_tick_labels(o, x0, sy, yticks, ystep);
    let _ = writeln!(o, "</g>");
    if x_labels {
        let _ = writeln!(o, r#"<g class="xticks">"#);
        x_tick_labels(o, bottom, sx, xticks, xstep);
        let _ = writeln!(o, "</g>");
    }
}

/// The frame rectangle and the y label rotated at `x = label_x`.
pub(crate) fn frame(o: &mut String, sx: Scale, sy: Scale, label_x: f64, y_label: &str) {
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
        r#"<text class="ylabel" x="{label_x:.1}" y="{ymid:.1}" text-anchor="middle" font-size="13" transform="rotate(-90 {label_x:.1} {ymid:.1})">{}</text>"#,
        xml_escape(y_label)
    );
}

/// The x axis title centred below a panel whose frame ends at `bottom`.
pub(crate) fn x_title(o: &mut String, sx: Scale, bottom: f64, text: &str) {
    let _ = writeln!(
        o,
        r#"<text class="xlabel" x="{:.1}" y="{:.1}" text-anchor="middle" font-size="13">{}</text>"#,
        (sx.p0 + sx.p1) / 2.0,
        bottom + 40.0,
        xml_escape(text)
    );
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Swatch {
    /// A line of this colour, width and dash pattern (`""`: solid).
    Line(String, f64, &'static str),
    /// A filled box of this colour and opacity.
    Fill(String, f64),
    /// A circle marker (open, this stroke colour).
    Circle(String),
    /// A diamond marker (filled, this colour).
    Diamond(String),
}

/// A legend row.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegendEntry {
    pub(crate) swatch: Swatch,
    pub(crate) label: String,
}

/// Height of a legend row, px.
pub(crate) const LEGEND_ROW: f64 = 18.0;

/// The width a legend of `entries` needs.
pub(crate) fn legend_width(entries: &[LegendEntry]) -> f64 {
    48.0 + entries
        .iter()
        .map(|e| text_width(&e.label, 12.0, false))
        .fold(0.0, f64::max)
}

/// A circle marker at `(x, y)`.
pub(crate) fn circle(o: &mut String, x: f64, y: f64, colour: &str) {
    let _ = writeln!(
        o,
        r#"<circle cx="{x:.1}" cy="{y:.1}" r="6" fill="none" stroke="{colour}" stroke-width="2"/>"#
    );
}

/// A filled diamond marker at `(x, y)`.
pub(crate) fn diamond(o: &mut String, x: f64, y: f64, colour: &str) {
    let r = 4.5;
    let _ = writeln!(
        o,
        r#"<path d="M{:.1} {y:.1}L{x:.1} {:.1}L{:.1} {y:.1}L{x:.1} {:.1}Z" fill="{colour}" stroke="white" stroke-width="0.8"/>"#,
        x - r,
        y - r,
        x + r,
        y + r
    );
}

/// The legend box with its top-left corner at `(lx, ly)`; returns its bottom.
pub(crate) fn legend(o: &mut String, entries: &[LegendEntry], lx: f64, ly: f64) -> f64 {
    if entries.is_empty() {
        return ly;
    }
    let w = legend_width(entries);
    let h = 8.0 + LEGEND_ROW * entries.len() as f64;
    let _ = writeln!(
        o,
        r##"<g class="legend"><rect x="{lx:.1}" y="{ly:.1}" width="{w:.1}" height="{h:.1}" fill="white" stroke="#999"/>"##
    );
    for (row, e) in entries.iter().enumerate() {
        let yy = ly + 17.0 + LEGEND_ROW * row as f64;
        let (a, b, mid) = (lx + 8.0, lx + 34.0, yy - 4.0);
        match &e.swatch {
            Swatch::Line(c, width, dash) => {
                let _ = writeln!(
                    o,
                    r#"<line x1="{a:.1}" y1="{mid:.1}" x2="{b:.1}" y2="{mid:.1}" stroke="{c}" stroke-width="{width}"{}/>"#,
                    if dash.is_empty() {
                        String::new()
                    } else {
                        format!(r#" stroke-dasharray="{dash}""#)
                    }
                );
            }
            Swatch::Fill(c, opacity) => {
                let _ = writeln!(
                    o,
                    r#"<rect x="{a:.1}" y="{:.1}" width="{:.1}" height="12" fill="{c}" fill-opacity="{opacity}"/>"#,
                    mid - 6.0,
                    b - a
                );
            }
            Swatch::Circle(c) => circle(o, (a + b) / 2.0, mid, c),
            Swatch::Diamond(c) => diamond(o, (a + b) / 2.0, mid, c),
        }
        let _ = writeln!(
            o,
            r#"<text x="{:.1}" y="{yy:.1}">{}</text>"#,
            lx + 40.0,
            xml_escape(&e.label)
        );
    }
    let _ = writeln!(o, "</g>");
    ly + h
}

/// Baselines for labels wanted at `wanted` (px, any order), at least `gap` apart and within
/// `[lo, hi]`, each as near its wish as the others allow (same order as `wanted`).
pub(crate) fn spread(wanted: &[f64], gap: f64, lo: f64, hi: f64) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..wanted.len()).collect();
    idx.sort_by(|&a, &b| wanted[a].total_cmp(&wanted[b]));
    let mut y: Vec<f64> = idx.iter().map(|&i| wanted[i].clamp(lo, hi)).collect();
    // push down, then back up from the bottom: a stack that fits stays within [lo, hi]
    for i in 1..y.len() {
        y[i] = y[i].max(y[i - 1] + gap);
    }
    if let Some(last) = y.last_mut() {
        *last = last.min(hi);
    }
    for i in (0..y.len().saturating_sub(1)).rev() {
        y[i] = y[i].min(y[i + 1] - gap);
    }
    let mut out = vec![0.0; wanted.len()];
    for (k, &i) in idx.iter().enumerate() {
        out[i] = y[k];
    }
    out
}

/// A number in up to `sig` significant digits, no trailing zeros.
pub(crate) fn num(v: f64, sig: usize) -> String {
    super::number::sig(v, sig)
}

#[cfg(test)]
mod tests {
    use super::spread;

    #[test]
    fn spread_keeps_order_gap_and_bounds() {
        let y = spread(&[100.0, 101.0, 50.0, 102.0], 10.0, 0.0, 200.0);
        assert_eq!(y[2], 50.0);
        let mut s = [y[0], y[1], y[3]];
        s.sort_by(f64::total_cmp);
        assert!(
            s[1] - s[0] >= 10.0 - 1e-9 && s[2] - s[1] >= 10.0 - 1e-9,
            "{y:?}"
        );
        let y = spread(&[195.0, 199.0, 200.0], 10.0, 0.0, 200.0);
        assert!(y.iter().all(|&v| v <= 200.0), "{y:?}");
        assert!(
            (y[2] - 200.0).abs() < 1e-9 && (y[0] - 180.0).abs() < 1e-9,
            "{y:?}"
        );
    }
}
