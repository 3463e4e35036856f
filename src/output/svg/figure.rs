//! [`Plot`]: panels stacked vertically on one x axis, in the house style (`super`).
//!
//! Layout, top to bottom: the title and note ([`super::title_block`]), then per panel its
//! heading, the frame ([`PANEL_HEIGHT`] px high, [`super::PLOT_WIDTH`] wide) with grid, tick
//! labels on both axes and the rotated y label, and its legend right of the frame (a panel
//! moves down below a taller legend above it); the x axis title under the last panel.
//! Inside a frame: the bands shaded, the series (dashed and dotted ones under the solid
//! ones; earlier colours drawn wider so that coinciding curves stay visible), the labelled
//! horizontal lines ([`Level`]), then the markers with labels placed clear of the other
//! labels and, where possible, of the curves. Every curve is clipped to its frame.
//!
//! Axes: x spans [`Plot::x_range`] exactly (ticks inside it) when given, else the series'
//! x values widened to whole ticks. Each panel's y axis spans the values shown (series
//! within the x range, lines, markers), at most [`Panel::y_span`] below the highest when
//! given, with 15 % headroom for marker labels (5 % without markers).

use std::fmt::Write as _;

use super::{
    axis_title, band, finite_range, frame_end, frame_start, heading, legend, legend_width,
    level_line, line_width, markers, nice_step, nice_ticks, path_data, polylines, title_block,
    LegendEntry, MarkerSpec, Scale, Series, Swatch, DASH, DOTS, LEFT, LEGEND_GAP, LIMIT_COLOUR,
    PALETTE, PANEL_GAP, PLOT_WIDTH, TITLE_BASELINE,
};

/// Height of a panel's frame (px).
pub const PANEL_HEIGHT: f64 = 300.0;

/// How a line is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// Solid.
    #[default]
    Solid,
    /// Dashed ([`super::DASH`]).
    Dashed,
    /// Dotted ([`super::DOTS`]), slightly wider.
    Dotted,
}

/// A shaded range of x (the operating band).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Band {
    /// Lower end (data).
    pub lo: f64,
    /// Upper end (data).
    pub hi: f64,
}

/// A labelled horizontal line (a limit, a reference level).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Level {
    /// Where (data).
    pub y: f64,
    /// Drawn at its left end, just above it.
    pub label: String,
    /// Line and label colour (empty: [`super::LIMIT_COLOUR`]).
    pub colour: &'static str,
    /// Dashed rather than solid.
    pub dashed: bool,
    /// SVG class of the line (the label's is `<class>-label`); empty: `level`.
    pub class: &'static str,
}

/// A marked point with a label.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Marker {
    /// Position (data).
    pub x: f64,
    /// Position (data).
    pub y: f64,
    /// Label, placed beside the dot.
    pub label: String,
    /// Dot and label colour (empty: [`super::LIMIT_COLOUR`]).
    pub colour: &'static str,
    /// SVG class of the dot (the label's is `<class>-label`); empty: `marker`.
    pub class: &'static str,
}

/// One panel: a y axis and what is drawn on it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Bold heading above the frame (empty: none).
    pub heading: String,
    /// y-axis title, with units.
    pub y_label: String,
    /// The lines of the panel.
    pub series: Vec<Series>,
    /// Shaded x ranges.
    pub bands: Vec<Band>,
    /// Labelled horizontal lines.
    pub levels: Vec<Level>,
    /// Marked points.
    pub markers: Vec<Marker>,
    /// The legend right of the panel; empty: [`Panel::legend_from_series`], one entry per
    /// labelled series (none when no series is labelled).
    pub legend: Vec<LegendEntry>,
    /// The y axis reaches at most this far below the highest value shown.
    pub y_span: Option<f64>,
}

/// A figure: panels stacked vertically sharing the x axis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Plot {
    /// Title above the top panel.
    pub title: String,
    /// A grey line under the title (empty: none).
    pub note: String,
    /// x-axis title below the bottom panel, with units.
    pub x_label: String,
    /// The x axis exactly (`None`: around the data).
    pub x_range: Option<(f64, f64)>,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// The colour of series `j` of a panel.
fn colour_index(s: &Series, j: usize) -> usize {
    s.colour.unwrap_or(j) % PALETTE.len()
}

fn swatch(s: &Series, j: usize) -> Swatch {
    let c = PALETTE[colour_index(s, j)];
    match s.style {
        LineStyle::Solid => Swatch::Line(c),
        LineStyle::Dashed => Swatch::Dashed(c),
        LineStyle::Dotted => Swatch::Dotted(c),
    }
}

impl Panel {
    /// One legend entry per labelled series, in its colour and style.
    pub fn legend_from_series(&self) -> Vec<LegendEntry> {
        self.series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.label.is_empty())
            .map(|(j, s)| LegendEntry::new(swatch(s, j), s.label.clone()))
            .collect()
    }
}

/// `(lo, hi, ticks, step)` of the x axis.
fn x_axis(plot: &Plot) -> (f64, f64, Vec<f64>, f64) {
    if let Some((a, b)) = plot
        .x_range
        .filter(|r| r.0.is_finite() && r.1.is_finite() && r.1 > r.0)
    {
        let step = nice_step(b - a, 8);
        let first = (a / step - 1e-9).ceil() as i64;
        let last = (b / step + 1e-9).floor() as i64;
        let ticks = (first..=last).map(|i| i as f64 * step).collect();
        return (a, b, ticks, step);
    }
    let xs = plot
        .panels
        .iter()
        .flat_map(|p| p.series.iter())
        .flat_map(|s| s.x.iter().take(s.y.len()));
    let (xmin, xmax) = finite_range(xs);
    let (lo, hi, ticks) = nice_ticks(xmin, xmax, 8);
    let step = if ticks.len() > 1 {
        ticks[1] - ticks[0]
    } else {
        1.0
    };
    (lo, hi, ticks, step)
}

/// `(lo, hi, ticks)` of a panel's y axis over `[xlo, xhi]`.
fn y_axis(p: &Panel, xlo: f64, xhi: f64) -> (f64, f64, Vec<f64>) {
    let series = p.series.iter().flat_map(|s| {
        s.x.iter()
            .zip(&s.y)
            .filter(|(x, _)| (xlo..=xhi).contains(*x))
            .map(|(_, y)| y)
    });
    let shown: Vec<f64> = series
        .copied()
        .chain(p.levels.iter().map(|l| l.y))
        .chain(p.markers.iter().map(|m| m.y))
        .collect();
    let (lo, hi) = finite_range(shown.iter());
    if lo > hi {
        return nice_ticks(0.0, 1.0, 6);
    }
    let lo = p.y_span.map_or(lo, |s| lo.max(hi - s));
    let span = (hi - lo).max(f64::MIN_POSITIVE.max(1e-9 * hi.abs()));
    let head = if p.markers.is_empty() { 0.05 } else { 0.15 };
    nice_ticks(lo - 0.02 * span, hi + head * span, 6)
}

/// Render `plot` as an SVG document (module docs).
pub(super) fn render(plot: &Plot) -> String {
    let empty = [Panel::default()];
    let panels: &[Panel] = if plot.panels.is_empty() {
        &empty
    } else {
        &plot.panels
    };
    let legends: Vec<Vec<LegendEntry>> = panels
        .iter()
        .map(|p| {
            if p.legend.is_empty() {
                p.legend_from_series()
            } else {
                p.legend.clone()
            }
        })
        .collect();
    let (x0, x1) = (LEFT, LEFT + PLOT_WIDTH);
    let has_legend = legends.iter().any(|l| !l.is_empty());
    let legend_w = legend_width(legends.iter().flatten());
    let width = if has_legend {
        x1 + LEGEND_GAP + legend_w + 12.0
    } else {
        x1 + 24.0
    }
    .ceil();
    let cx = (x0 + x1) / 2.0;
    let avail = 2.0 * (cx - 12.0).min(width - 12.0 - cx);
    let mut o = String::new();
    let mut top = title_block(&mut o, &plot.title, &plot.note, cx, avail, TITLE_BASELINE);
    let (xlo, xhi, xticks, xstep) = x_axis(plot);
    let sx = Scale {
        d0: xlo,
        d1: xhi,
        p0: x0,
        p1: x1,
    };
    let mut bottom = top;
    for (k, (p, entries)) in panels.iter().zip(&legends).enumerate() {
        if !p.heading.is_empty() {
            heading(&mut o, x0, top, &p.heading);
        }
        bottom = top + PANEL_HEIGHT;
        let (ylo, yhi, yticks) = y_axis(p, xlo, xhi);
        let sy = Scale {
            d0: ylo,
            d1: yhi,
            p0: bottom,
            p1: top,
        };
        let id = format!("panel{k}");
        let _ = writeln!(o, r#"<g class="panel" id="{id}">"#);
        frame_start(&mut o, &id, sx, sy, &xticks, &yticks, xstep);
        for b in &p.bands {
            band(&mut o, (b.lo, b.hi), sx, sy);
        }
        let mut drawn = series(&mut o, &id, p, sx, sy);
        // labels of markers keep off the horizontal lines too
        for l in p.levels.iter().filter(|l| l.y.is_finite()) {
            let py = sy.map(l.y);
            drawn.extend((0..=(PLOT_WIDTH / 3.0) as usize).map(|i| (x0 + 3.0 * i as f64, py)));
        }
        let mut obstacles = Vec::new();
        for l in &p.levels {
            level_line(
                &mut o,
                if l.class.is_empty() { "level" } else { l.class },
                l.y,
                &l.label,
                if l.colour.is_empty() {
                    LIMIT_COLOUR
                } else {
                    l.colour
                },
                l.dashed,
                (sx, sy),
                &mut obstacles,
            );
        }
        // markers by class, each group placed clear of the ones before
        let mut classes: Vec<&str> = Vec::new();
        for m in &p.markers {
            let c = if m.class.is_empty() {
                "marker"
            } else {
                m.class
            };
            if !classes.contains(&c) {
                classes.push(c);
            }
        }
        for c in classes {
            let specs: Vec<MarkerSpec<'_>> = p
                .markers
                .iter()
                .filter(|m| {
                    (if m.class.is_empty() {
                        "marker"
                    } else {
                        m.class
                    }) == c
                })
                .map(|m| MarkerSpec {
                    x: m.x,
                    y: m.y,
                    label: &m.label,
                    colour: if m.colour.is_empty() {
                        LIMIT_COLOUR
                    } else {
                        m.colour
                    },
                })
                .collect();
            markers(&mut o, c, &specs, (sx, sy), &drawn, &mut obstacles);
        }
        frame_end(&mut o, sx, sy, &p.y_label);
        let _ = writeln!(o, "</g>");
        let legend_bottom = legend(&mut o, entries, x1 + LEGEND_GAP, top, legend_w);
        let next_heading = panels.get(k + 1).is_some_and(|n| !n.heading.is_empty());
        let gap = if next_heading {
            PANEL_GAP
        } else {
            PANEL_GAP - 12.0
        };
        top = (bottom + gap).max(legend_bottom + 28.0);
    }
    axis_title(&mut o, sx, bottom, &plot.x_label);
    let height = (bottom + super::BOTTOM).ceil();
    super::document(width, height, &o)
}

/// The series of panel `p` (clipped to its frame), dashed and dotted under solid; returns
/// every drawn vertex (pixels).
fn series(o: &mut String, id: &str, p: &Panel, sx: Scale, sy: Scale) -> Vec<(f64, f64)> {
    let n = p
        .series
        .iter()
        .enumerate()
        .map(|(j, s)| colour_index(s, j) + 1)
        .max()
        .unwrap_or(0);
    let _ = writeln!(
        o,
        r#"<g clip-path="url(#clip-{id})" fill="none" stroke-linejoin="round">"#
    );
    let mut drawn = Vec::new();
    for solid in [false, true] {
        for (j, s) in p.series.iter().enumerate() {
            if (s.style == LineStyle::Solid) != solid {
                continue;
            }
            let c = colour_index(s, j);
            let lines = polylines(s, sx, sy);
            drawn.extend(lines.iter().flatten().copied());
            let d = path_data(&lines);
            if d.is_empty() {
                continue;
            }
            let w = line_width(c, n);
            let (class, style, w) = match s.style {
                LineStyle::Solid => ("solid", String::new(), w),
                LineStyle::Dashed => ("dashed", format!(r#" stroke-dasharray="{DASH}""#), w),
                LineStyle::Dotted => (
                    "dotted",
                    format!(r#" stroke-dasharray="{DOTS}" stroke-linecap="round""#),
                    w + 1.4,
                ),
            };
            let _ = writeln!(
                o,
                r#"<path class="{class}" stroke="{}" stroke-width="{w:.2}"{style} d="{d}"/>"#,
                PALETTE[c]
            );
        }
    }
    let _ = writeln!(o, "</g>");
    drawn
}
