//! Hand-written SVG plots: the house style and the pieces every plot of rheodyn is drawn
//! with, and [`Plot`], a figure of panels stacked vertically sharing the x axis.
//!
//! **One style for every plot** (the run-up plot of `simulate --plot`, the response and tune
//! plots, and whatever is added): Helvetica/Arial, 12 px text, a bold 16 px title (at least
//! 13 px; wrapped onto two lines or cut with "…" when it would not fit the canvas), a 12 px
//! grey note under it, 13 px axis titles, 1-2-5 ticks with a light grid, a ten-colour
//! palette ([`PALETTE`]), the operating band shaded in [`BAND_FILL`], limits as labelled
//! horizontal lines, panels [`PLOT_WIDTH`] px wide from x = [`LEFT`], and the legend right
//! of the panels, never over the data. Shared here: the text width model (`layout`: 0.6 em
//! per character, 0.65 em bold, 0.8 em above and 0.25 em below the baseline) and text
//! fitting (`fit_text`), the title block, panel frames with their rotated y label (wrapped
//! onto two lines when longer than the panel), legends, labelled horizontal lines and
//! labelled markers (placed clear of other text and of the curves).
//!
//! **Lines**: non-finite points break the line. Long traces are decimated per pixel column,
//! keeping for every run of consecutive points falling in one column its first, minimum,
//! maximum and last point (in their original order), so the drawn envelope is exact and a
//! 10⁶-point trace costs a few thousand path vertices. All text is XML-escaped. The file is
//! written atomically (see [`write_atomic`]).
//!
//! Classes a reader (or a test) can find: `title`, `subtitle`, `heading`, `axis-label`,
//! `frame` (the plot area of a panel; every curve is clipped to it), `legend` (a group),
//! `xticks`/`yticks` (groups of tick labels), `band`, and the labelled lines and markers'
//! own classes (`limit`, `limit-label`, …).

use std::fmt::Write as _;
use std::path::Path;

use super::{write_atomic, OutputError};

mod axes;
mod figure;
pub(crate) mod layout;
mod lines;
pub(crate) use axes::{finite_range, grid, x_tick_labels, y_tick_labels, Scale};
pub use axes::{nice_step, nice_ticks, tick_label};
pub use figure::{Band, Level, LineStyle, Marker, Panel, Plot};
pub(crate) use layout::{place_label, text_box, text_width, Anchor, Rect};
pub(crate) use lines::{line_width, path_data, polylines};

/// One line: `y` against `x` (same length; extra values of the longer one are ignored).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text (a [`Panel`] without an explicit legend lists the labelled series).
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Index into [`PALETTE`]; `None`: the series' position in its panel.
    pub colour: Option<usize>,
    /// Solid, dashed or dotted.
    pub style: LineStyle,
}

/// The font of every plot.
pub const FONT_FAMILY: &str = "Helvetica, Arial, sans-serif";
/// Text size (px): tick labels, legends, notes, headings, labels on the data.
pub const FONT_SIZE: f64 = 12.0;
/// Title size (px), shrunk down to [`TITLE_MIN_SIZE`] to fit.
pub const TITLE_SIZE: f64 = 16.0;
/// The smallest title size (px).
pub const TITLE_MIN_SIZE: f64 = 13.0;
/// Axis title size (px).
pub const LABEL_SIZE: f64 = 13.0;
/// The smallest axis title size (px), two lines.
pub const LABEL_MIN_SIZE: f64 = 11.0;
/// Left edge of the panels (px): room for the y label and tick labels.
pub const LEFT: f64 = 80.0;
/// Width of the panels (px).
pub const PLOT_WIDTH: f64 = 700.0;
/// Between the panels and the legend (px).
pub const LEGEND_GAP: f64 = 16.0;
/// One legend row (px).
pub const LEGEND_ROW: f64 = 18.0;
/// Below the last panel's frame: tick labels and the axis title (px).
pub const BOTTOM: f64 = 58.0;
/// Baseline of the first title line (px).
pub const TITLE_BASELINE: f64 = 26.0;
/// From the last title line's baseline to the note's (px).
pub const NOTE_GAP: f64 = 22.0;
/// From the note's baseline to the top of the first panel (its heading in between) (px).
pub const HEADING_ROOM: f64 = 24.0;
/// Between a panel and the next one's heading (px).
pub const PANEL_GAP: f64 = 48.0;
/// The line colours, in order.
pub const PALETTE: [&str; 10] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];
/// The operating band's shade.
pub const BAND_FILL: &str = "#f2c14e";
/// Limits, clearances and other reference lines.
pub const LIMIT_COLOUR: &str = "#222222";
/// Notes and secondary text.
pub const NOTE_COLOUR: &str = "#444";
/// Panel headings.
pub const HEADING_COLOUR: &str = "#333";
/// Panel frames.
pub const FRAME_COLOUR: &str = "#333";
/// Grid lines.
pub const GRID_COLOUR: &str = "#e0e0e0";
/// Dashes of a dashed line.
pub const DASH: &str = "7 4";
/// Dots of a dotted line.
pub const DOTS: &str = "0.1 4.5";
/// White outline behind text drawn over curves.
pub(crate) const HALO: &str = r#"stroke="white" stroke-width="3" paint-order="stroke""#;

/// Write `plot` as an SVG file at `path` (atomically; the parent directory is created).
pub fn write_svg(plot: &Plot, path: &Path) -> Result<(), OutputError> {
    write_atomic(path, render_svg(plot).as_bytes())
}

/// Render `plot` as an SVG document (no file I/O).
pub fn render_svg(plot: &Plot) -> String {
    figure::render(plot)
}

/// The SVG document of `body` on a white `width` × `height` canvas in the house font.
pub(crate) fn document(width: f64, height: f64, body: &str) -> String {
    let mut doc = String::with_capacity(body.len() + 300);
    let _ = writeln!(
        doc,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="{FONT_FAMILY}" font-size="{FONT_SIZE}">"#
    );
    let _ = writeln!(doc, r#"<rect width="100%" height="100%" fill="white"/>"#);
    doc.push_str(body);
    doc.push_str("</svg>\n");
    doc
}

/// Units as printed: `m/s^2` → `m/s²`.
pub fn units_text(s: &str) -> String {
    s.replace("m/s^2", "m/s²")
}

/// A number as an engineer writes it: at most two decimals, no trailing zeros.
pub fn fmt_num(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// Text fitted to a width: its size and lines.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Fitted {
    pub(crate) size: f64,
    pub(crate) lines: Vec<String>,
}

/// `text` fitted to `avail` px by the width model: on one line at `max` px, shrunk by up to
/// 2 px (not below `min`); else split at the space that balances the lines, on up to
/// `max_lines` lines, at the largest size in `[min, max]` that fits; else on `max_lines`
/// lines at `min` px, each cut with "…" to fit.
pub(crate) fn fit_text(
    text: &str,
    avail: f64,
    (min, max): (f64, f64),
    bold: bool,
    max_lines: usize,
) -> Fitted {
    let em = |s: &str| text_width(s, 1.0, bold);
    let size_for = |lines: &[String]| {
        let widest = lines.iter().map(|l| em(l)).fold(0.0, f64::max);
        if widest > 0.0 {
            max.min(avail / widest)
        } else {
            max
        }
    };
    let one = vec![text.to_owned()];
    if size_for(&one) >= min.max(max - 2.0) {
        return Fitted {
            size: size_for(&one),
            lines: one,
        };
    }
    if max_lines >= 2 {
        // of the splits at a space that fit at `min` or larger: one after a colon, dash or
        // semicolon first, then one after a comma, then any; the largest size among them
        let words: Vec<&str> = text.split(' ').collect();
        let rank = |w: &str| {
            if w.ends_with(':') || w.ends_with(';') || w == "—" || w == "–" {
                2
            } else if w.ends_with(',') {
                1
            } else {
                0
            }
        };
        let split = (1..words.len())
            .map(|k| {
                (
                    rank(words[k - 1]),
                    vec![words[..k].join(" "), words[k..].join(" ")],
                )
            })
            .filter(|(_, two)| size_for(two) >= min)
            .max_by(|a, b| {
                a.0.cmp(&b.0)
                    .then(size_for(&a.1).total_cmp(&size_for(&b.1)))
            })
            .map(|(_, two)| two);
        if let Some(two) = split {
            return Fitted {
                size: size_for(&two),
                lines: two,
            };
        }
    }
    // cut: as much as fits on each line at the smallest size
    let fits = ((avail / (min * em("x"))).floor() as usize).max(2);
    let mut lines = Vec::new();
    let mut rest: Vec<char> = text.chars().collect();
    for i in 0..max_lines.max(1) {
        if rest.is_empty() {
            break;
        }
        if rest.len() <= fits {
            lines.push(rest.iter().collect());
            rest.clear();
        } else if i + 1 == max_lines.max(1) {
            lines.push(rest[..fits - 1].iter().chain(['…'].iter()).collect());
            rest.clear();
        } else {
            // break at the last space that fits, else mid-word
            let cut = rest[..fits]
                .iter()
                .rposition(|&c| c == ' ')
                .filter(|&k| k > 0)
                .unwrap_or(fits);
            lines.push(rest[..cut].iter().collect::<String>().trim_end().to_owned());
            rest = rest[cut..]
                .iter()
                .copied()
                .skip_while(|&c| c == ' ')
                .collect();
        }
    }
    Fitted { size: min, lines }
}

/// The title (bold, [`TITLE_SIZE`], fitted to the canvas: [`fit_text`], two lines) centred
/// at `cx` within `avail` px, its first baseline at `y`, and the `note` (grey, 12 px, fitted
/// the same way) under it; returns the top of the first panel (a heading's room included).
pub(crate) fn title_block(
    o: &mut String,
    title: &str,
    note: &str,
    cx: f64,
    avail: f64,
    y: f64,
) -> f64 {
    let t = fit_text(title, avail, (TITLE_MIN_SIZE, TITLE_SIZE), true, 2);
    let mut baseline = y;
    for (i, line) in t.lines.iter().enumerate() {
        if i > 0 {
            baseline += 1.25 * t.size;
        }
        let _ = writeln!(
            o,
            r#"<text class="title" x="{cx:.1}" y="{baseline:.1}" text-anchor="middle" font-size="{:.1}" font-weight="bold">{}</text>"#,
            t.size,
            xml_escape(line)
        );
    }
    if !note.is_empty() {
        let n = fit_text(note, avail, (10.0, FONT_SIZE), false, 2);
        for line in &n.lines {
            baseline += NOTE_GAP.max(1.3 * n.size);
            let _ = writeln!(
                o,
                r#"<text class="subtitle" x="{cx:.1}" y="{baseline:.1}" text-anchor="middle" font-size="{:.1}" fill="{NOTE_COLOUR}">{}</text>"#,
                n.size,
                xml_escape(line)
            );
        }
    } else {
        baseline += 0.5 * NOTE_GAP;
    }
    baseline + HEADING_ROOM
}

/// The heading of the panel whose frame starts at `top` (bold, left-aligned over the frame).
pub(crate) fn heading(o: &mut String, x0: f64, top: f64, text: &str) {
    let _ = writeln!(
        o,
        r#"<text class="heading" x="{x0}" y="{:.1}" font-weight="bold" fill="{HEADING_COLOUR}">{}</text>"#,
        top - 8.0,
        xml_escape(text)
    );
}

/// Clip path (`clip-<id>`), grid and tick labels of one panel.
pub(crate) fn frame_start(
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

/// The frame rectangle and the rotated y label, centred on the panel: on one line at
/// [`LABEL_SIZE`] (or down to 2 px smaller) when it fits the panel's height plus 20 px, else
/// on two lines (down to [`LABEL_MIN_SIZE`]).
pub(crate) fn frame_end(o: &mut String, sx: Scale, sy: Scale, y_label: &str) {
    let (x0, x1, bottom, top) = (sx.p0, sx.p1, sy.p0, sy.p1);
    let _ = writeln!(
        o,
        r#"<rect class="frame" x="{x0}" y="{top}" width="{}" height="{}" fill="none" stroke="{FRAME_COLOUR}" stroke-width="1"/>"#,
        x1 - x0,
        bottom - top
    );
    let ymid = (top + bottom) / 2.0;
    let f = fit_text(
        y_label,
        bottom - top + 20.0,
        (LABEL_MIN_SIZE, LABEL_SIZE),
        false,
        2,
    );
    let xs: &[f64] = if f.lines.len() == 1 {
        &[22.0]
    } else {
        &[15.0, 15.0 + 1.2 * f.size]
    };
    for (line, &x) in f.lines.iter().zip(xs) {
        let _ = writeln!(
            o,
            r#"<text class="axis-label" x="{x:.1}" y="{ymid}" text-anchor="middle" font-size="{:.1}" transform="rotate(-90 {x:.1} {ymid})">{}</text>"#,
            f.size,
            xml_escape(line)
        );
    }
}

/// The x axis title below the frame whose bottom is `bottom`.
pub(crate) fn axis_title(o: &mut String, sx: Scale, bottom: f64, text: &str) {
    let _ = writeln!(
        o,
        r#"<text class="axis-label" x="{}" y="{}" text-anchor="middle" font-size="{LABEL_SIZE}">{}</text>"#,
        (sx.p0 + sx.p1) / 2.0,
        bottom + 40.0,
        xml_escape(text)
    );
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Swatch {
    /// A solid line in this colour.
    Line(&'static str),
    /// A dashed line.
    Dashed(&'static str),
    /// A dotted line.
    Dotted(&'static str),
    /// The band's shade.
    Band,
    /// A marker dot in this colour.
    Dot(&'static str),
}

/// One row of a legend.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    /// What is drawn before the text.
    pub swatch: Swatch,
    /// The text.
    pub label: String,
}

impl LegendEntry {
    /// An entry.
    pub fn new(swatch: Swatch, label: impl Into<String>) -> LegendEntry {
        LegendEntry {
            swatch,
            label: label.into(),
        }
    }
}

/// Width (px) of a legend box holding `entries`.
pub(crate) fn legend_width<'a>(entries: impl Iterator<Item = &'a LegendEntry>) -> f64 {
    48.0 + entries
        .map(|e| text_width(&e.label, FONT_SIZE, false))
        .fold(0.0, f64::max)
}

/// The legend box at `(lx, ly)`, `w` wide; returns its bottom (`ly` when empty).
pub(crate) fn legend(o: &mut String, entries: &[LegendEntry], lx: f64, ly: f64, w: f64) -> f64 {
    if entries.is_empty() {
        return ly;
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
            Swatch::Dotted(c) => writeln!(
                o,
                r#"<line x1="{a:.1}" y1="{mid:.1}" x2="{b:.1}" y2="{mid:.1}" stroke="{c}" stroke-width="2.4" stroke-dasharray="{DOTS}" stroke-linecap="round"/>"#
            ),
            Swatch::Band => writeln!(
                o,
                r#"<rect x="{a:.1}" y="{:.1}" width="{:.1}" height="12" fill="{BAND_FILL}" fill-opacity="0.45"/>"#,
                mid - 6.0,
                b - a
            ),
            Swatch::Dot(c) => writeln!(
                o,
                r#"<circle cx="{:.1}" cy="{mid:.1}" r="4.5" fill="{c}"/>"#,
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
    ly + h
}

/// The shaded band `[lo, hi]` (data) over the panel (clipped to the x range).
pub(crate) fn band(o: &mut String, (lo, hi): (f64, f64), sx: Scale, sy: Scale) {
    if !(lo.is_finite() && hi.is_finite()) {
        return;
    }
    let (b0, b1) = (lo.min(hi).max(sx.d0), lo.max(hi).min(sx.d1));
    if b1 > b0 {
        let (p0, p1) = (sx.map(b0), sx.map(b1));
        let _ = writeln!(
            o,
            r#"<rect class="band" x="{p0:.1}" y="{}" width="{:.1}" height="{}" fill="{BAND_FILL}" fill-opacity="0.28"/>"#,
            sy.p1,
            p1 - p0,
            sy.p0 - sy.p1
        );
    }
}

/// A horizontal line at `y` across the panel (`class`, dashed or solid) with its `label`
/// (class `<class>-label`) at the left, just above the line (below it near the frame's
/// top), moved right past the boxes in `obstacles`, then below the line; the label's box
/// joins `obstacles`. Nothing when `y` is off the axis.
#[allow(clippy::too_many_arguments)]
pub(crate) fn level_line(
    o: &mut String,
    class: &str,
    y: f64,
    label: &str,
    colour: &str,
    dashed: bool,
    (sx, sy): (Scale, Scale),
    obstacles: &mut Vec<Rect>,
) {
    if !(y.is_finite() && (sy.d0.min(sy.d1)..=sy.d0.max(sy.d1)).contains(&y)) {
        return;
    }
    let (x0, x1, top, bottom) = (sx.p0, sx.p1, sy.p1, sy.p0);
    let py = sy.map(y);
    let dash = if dashed {
        format!(r#" stroke-dasharray="{DASH}""#)
    } else {
        String::new()
    };
    let _ = writeln!(
        o,
        r#"<line class="{class}" x1="{x0}" y1="{py:.1}" x2="{x1}" y2="{py:.1}" stroke="{colour}" stroke-width="1.4"{dash}/>"#
    );
    if label.is_empty() {
        return;
    }
    let above = py - 5.0;
    let below = py + 14.0;
    let rows: [f64; 2] = if above - 0.8 * FONT_SIZE < top + 2.0 {
        [below, above]
    } else {
        [above, below]
    };
    let w = text_width(label, FONT_SIZE, false);
    let mut at = None;
    'rows: for y in rows {
        if y - 0.8 * FONT_SIZE < top + 1.0 || y + 0.25 * FONT_SIZE > bottom - 1.0 {
            continue;
        }
        let mut x = x0 + 6.0;
        while x + w <= x1 - 4.0 {
            let b = text_box(label, x, y, FONT_SIZE, Anchor::Start, false);
            match obstacles.iter().find(|r| r.grown(2.0).hits(&b)) {
                Some(r) => x = x.max(r.x1 + 12.0),
                None => {
                    at = Some((x, y));
                    break 'rows;
                }
            }
        }
    }
    let (x, y) = at.unwrap_or((x0 + 6.0, rows[0]));
    obstacles.push(text_box(label, x, y, FONT_SIZE, Anchor::Start, false));
    let _ = writeln!(
        o,
        r#"<text class="{class}-label" x="{x:.1}" y="{y:.1}" fill="{colour}" {HALO}>{}</text>"#,
        xml_escape(label)
    );
}

/// A marked point: a dot at `(x, y)` (data) and its bold label.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerSpec<'a> {
    /// Position (data).
    pub x: f64,
    /// Position (data).
    pub y: f64,
    /// Label text.
    pub label: &'a str,
    /// Dot and label colour.
    pub colour: &'a str,
}

/// Dots and their labels ([`place_label`]: beside the dot, clear of `obstacles` and, where
/// possible, of the `drawn` curve vertices); a label placed away from its dot gets a thin
/// leader line. Dots of class `class`, labels `<class>-label`; every dot and label box joins
/// `obstacles`. Markers off the axes are left out.
pub(crate) fn markers(
    o: &mut String,
    class: &str,
    marks: &[MarkerSpec<'_>],
    (sx, sy): (Scale, Scale),
    drawn: &[(f64, f64)],
    obstacles: &mut Vec<Rect>,
) {
    let frame = Rect {
        x0: sx.p0,
        y0: sy.p1,
        x1: sx.p1,
        y1: sy.p0,
    };
    let inside = |m: &&MarkerSpec<'_>| {
        m.x.is_finite()
            && m.y.is_finite()
            && (sx.d0.min(sx.d1)..=sx.d0.max(sx.d1)).contains(&m.x)
            && (sy.d0.min(sy.d1)..=sy.d0.max(sy.d1)).contains(&m.y)
    };
    let shown: Vec<&MarkerSpec<'_>> = marks.iter().filter(inside).collect();
    for m in &shown {
        let (px, py) = (sx.map(m.x), sy.map(m.y));
        obstacles.push(Rect {
            x0: px - 5.0,
            y0: py - 5.0,
            x1: px + 5.0,
            y1: py + 5.0,
        });
        let _ = writeln!(
            o,
            r#"<circle class="{class}" cx="{px:.1}" cy="{py:.1}" r="4.5" fill="{}" stroke="white" stroke-width="1.2"/>"#,
            m.colour
        );
    }
    let mut labels = String::new();
    for m in &shown {
        let (px, py) = (sx.map(m.x), sy.map(m.y));
        let Some(p) = place_label(m.label, FONT_SIZE, (px, py), frame, obstacles, drawn) else {
            continue;
        };
        obstacles.push(p.rect);
        let mid = (p.rect.y0 + p.rect.y1) / 2.0;
        if (mid - py).abs() > 16.0 {
            let lx = match p.anchor {
                Anchor::Start => p.rect.x0 + 4.0,
                _ => p.rect.x1 - 4.0,
            };
            let ly = if mid < py { p.rect.y1 } else { p.rect.y0 };
            let _ = writeln!(
                o,
                r#"<line class="leader" x1="{px:.1}" y1="{:.1}" x2="{lx:.1}" y2="{ly:.1}" stroke="{}" stroke-width="0.8"/>"#,
                if mid < py { py - 5.0 } else { py + 5.0 },
                m.colour
            );
        }
        let _ = writeln!(
            labels,
            r#"<text class="{class}-label" x="{:.1}" y="{:.1}" text-anchor="{}" fill="{}" font-weight="bold" {HALO}>{}</text>"#,
            p.x,
            p.y,
            p.anchor.svg(),
            m.colour,
            xml_escape(m.label)
        );
    }
    o.push_str(&labels);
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

#[cfg(test)]
mod tests;
