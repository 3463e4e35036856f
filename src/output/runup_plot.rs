//! The run-up plot of `simulate --plot` (SPEC §7), as a hand-written SVG document.
//!
//! Panels, top to bottom, each headed by the axis it shows:
//! - **Levels, vertical axis**: the tracked order level L(f) = 20 log10(a/a0) against rotor
//!   speed f for every observed point, in time order, with the frequency-domain steady-state
//!   curve of the same point dashed in the same colour; the operating band shaded; the limit
//!   as a labelled horizontal line; the peak of each tracked curve marked with a dot and
//!   "`<dB> dB at <Hz> Hz`". The direction of the speed decides the line style: where the
//!   tracked speed rises or holds (run-up, hold) the line is solid, where it falls (a
//!   coast-down, found from consecutive tracked speeds) it is dotted, and the legend has a
//!   "coast-down" entry, so a coast-down drawn over the run-up is told apart.
//! - **Levels, the verdict's loudest axis** ([`RunUpPlot::loudest`]), drawn the same way,
//!   only when the loudest judged channel is not on the vertical axis.
//! - **Strokes** (only when there are strokes): the tracked stroke amplitude of every absorber
//!   stage in mm against rotor speed (a coast-down dotted, as above), with the end-stop
//!   clearance as a dashed line.
//! - **Holds** (only when a tracked curve has times and a hold, i.e. consecutive tracked
//!   values at one speed): on a speed axis a hold is one vertical line, so its level over
//!   time is drawn in a panel of its own against time (s): the tracked level of every point
//!   during the hold(s) (the loudest axis when it is drawn, else the vertical one), with the
//!   steady state at the hold speed dashed, and the limit.
//!
//! Ranges: the speed axis spans the tracked speeds (the programme's), its lower end rounded
//! down to a tick, a small margin beyond the top speed; the steady-state curve is drawn over
//! the programme's speeds only. The level axis spans the levels shown, with a floor of
//! [`LEVEL_SPAN_DB`] below the loudest so that a curve starting near rest (−∞ dB at zero
//! speed) does not flatten the rest. The stroke axis starts at zero and includes the
//! clearance unless it exceeds [`CLEARANCE_ON_SCALE`] × the largest stroke, in which case the
//! clearance is stated in a note instead of squashing the curves. Legends sit right of the
//! panels, never over the curves. Non-finite values are skipped (they break a line).
//!
//! Text never overlaps other text and stays on the canvas, by the width model of
//! the layout (0.6 em per character, 0.65 em bold; 0.8 em above and 0.25 em below the
//! baseline): peak labels are placed beside their marker at the nearest position clear of
//! every other label, marker and fixed text (and, where possible, of the curves), with a
//! leader line when placed away from it; panels move down below a tall legend; clearance
//! labels and notes shift clear of one another. Drawing primitives (ticks, scales,
//! decimated polylines) are shared with `super::svg`.

use std::fmt::Write as _;
use std::path::Path;

use super::svg::{
    axis_title, band, document, fit_text, fmt_num, frame_end, frame_start, heading, legend,
    legend_width, level_line, line_width, markers, nice_step, nice_ticks, path_data, polylines,
    text_box, title_block, xml_escape, Anchor, LegendEntry, MarkerSpec, Rect, Scale, Series,
    Swatch, DASH, DOTS, HALO, LEFT, LEGEND_GAP, LIMIT_COLOUR, PALETTE, PLOT_WIDTH, TITLE_BASELINE,
};
use super::{write_atomic, OutputError};

mod axes;
mod panels;
use axes::{level_axis, speed_axis, stroke_axis};
use panels::{hold_panel, stroke_panel};

/// Everything `simulate --plot` draws (SPEC §7, module docs).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunUpPlot {
    /// Case title.
    pub title: String,
    /// A line drawn above the title, bold and red, at the title's size: the state of a run
    /// that did not finish (`INCOMPLETE (run stopped at t = … s: reason)`); `None` for a
    /// complete run.
    pub banner: Option<String>,
    /// y label of the vertical axis, e.g. "x level, dB re 2.8e-4 m/s² (peak)".
    pub level_label: String,
    /// Name of the vertical axis (`"x"`), for the panel heading; empty: "vertical axis".
    pub vertical_axis: String,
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
    /// The axis of the verdict's loudest channel, when it is not the vertical one.
    pub loudest: Option<AxisLevels>,
}

/// The levels of every observed point along one (non-vertical) axis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AxisLevels {
    /// Axis name (`"y"`).
    pub axis: String,
    /// The verdict's loudest channel on it (`"paw2.y"`).
    pub channel: String,
    /// y label, e.g. "y level, dB re 2.8e-4 m/s² (peak)".
    pub level_label: String,
    /// One per observed point.
    pub points: Vec<TrackedCurve>,
}

/// The tracked and steady-state level of one observed point.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TrackedCurve {
    /// Observed point name.
    pub name: String,
    /// (rotor speed Hz, level dB), in time order.
    pub tracked: Vec<(f64, f64)>,
    /// Time (s) of each tracked value (same length as `tracked`; empty: not known, and no
    /// hold panel).
    pub time_s: Vec<f64>,
    /// (rotor speed Hz, steady-state level dB), ascending speed.
    pub steady: Vec<(f64, f64)>,
    /// (speed Hz, dB) of the largest tracked level ([`TrackedCurve::peak_of`]).
    pub peak: Option<(f64, f64)>,
}

impl TrackedCurve {
    /// The (speed Hz, dB) of the largest finite level of `tracked` (`None` if there is none):
    /// what [`TrackedCurve::peak`] marks.
    pub fn peak_of(tracked: &[(f64, f64)]) -> Option<(f64, f64)> {
        tracked
            .iter()
            .copied()
            .filter(|p| p.1.is_finite())
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }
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

/// Which way the speed goes between two consecutive tracked values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Rising speed (run-up).
    Up,
    /// The same speed (hold).
    Hold,
    /// Falling speed (coast-down).
    Down,
}

/// The direction between each pair of consecutive tracked values (`tracked.len() − 1`
/// entries): speeds within 1e-6 of the largest speed of each other are a hold.
pub fn directions(tracked: &[(f64, f64)]) -> Vec<Direction> {
    let top = tracked
        .iter()
        .map(|p| p.0.abs())
        .filter(|f| f.is_finite())
        .fold(0.0, f64::max);
    let eps = 1e-6 * top.max(1e-3);
    tracked
        .windows(2)
        .map(|w| {
            let d = w[1].0 - w[0].0;
            if d > eps {
                Direction::Up
            } else if d < -eps {
                Direction::Down
            } else {
                Direction::Hold
            }
        })
        .collect()
}

/// The index ranges `[a, b]` (b > a) of the holds of `tracked`: maximal runs of consecutive
/// values at one speed.
pub fn holds(tracked: &[(f64, f64)]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    let dirs = directions(tracked);
    for (i, d) in dirs.iter().enumerate() {
        match (*d == Direction::Hold, start) {
            (true, None) => start = Some(i),
            (false, Some(a)) => {
                out.push((a, i));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(a) = start {
        out.push((a, dirs.len()));
    }
    out
}

/// The level axis reaches at most this far (dB) below the loudest level shown.
pub const LEVEL_SPAN_DB: f64 = 60.0;
/// A clearance larger than this multiple of the largest stroke is stated, not drawn.
pub const CLEARANCE_ON_SCALE: f64 = 5.0;

/// The line a banner takes above the title ([`RunUpPlot::banner`]).
const BANNER_LINE: f64 = 24.0;
/// The smallest font size of a banner (px).
const BANNER_MIN_SIZE: f64 = 11.0;
const LEVEL_HEIGHT: f64 = 340.0;
const STROKE_GAP: f64 = 48.0;
const STROKE_HEIGHT: f64 = 210.0;
const HOLD_HEIGHT: f64 = 200.0;
/// Below a panel with an axis title.
const TITLED_GAP: f64 = 72.0;
const BOTTOM: f64 = super::svg::BOTTOM;

/// Write atomically (parent directory created).
pub fn write_run_up_svg(plot: &RunUpPlot, path: &Path) -> Result<(), OutputError> {
    write_atomic(path, render_run_up_svg(plot).as_bytes())
}

/// Render to an SVG document (no file I/O).
pub fn render_run_up_svg(plot: &RunUpPlot) -> String {
    let legend_level = level_legend(plot);
    let legend_stroke = stroke_legend(&plot.strokes);
    let legend_w = legend_width(legend_level.iter().chain(&legend_stroke));
    let x0 = LEFT;
    let x1 = LEFT + PLOT_WIDTH;
    let width = (x1 + LEGEND_GAP + legend_w + 12.0).ceil();
    let has_strokes = plot.strokes.iter().any(|s| !s.tracked.is_empty());

    let (xlo, xhi, xticks, top_hz) = speed_axis(plot);
    let xstep = nice_step(xhi - xlo, 8);
    let sx = Scale {
        d0: xlo,
        d1: xhi,
        p0: x0,
        p1: x1,
    };

    let mut o = String::new();
    let coast = plot
        .points
        .iter()
        .chain(plot.loudest.iter().flat_map(|l| &l.points))
        .any(|p| directions(&p.tracked).contains(&Direction::Down));
    // the banner (when given) on a line of its own above the title, everything below it
    // moved down by one line
    let shift = if plot.banner.is_some() {
        BANNER_LINE
    } else {
        0.0
    };
    let cx = (x0 + x1) / 2.0;
    if let Some(banner) = &plot.banner {
        // never below 11 px: a longer line is cut (with "…") to what fits the canvas
        let f = fit_text(banner, width - 24.0, (BANNER_MIN_SIZE, 16.0), true, 1);
        let _ = writeln!(
            o,
            r##"<text class="banner" x="{:.1}" y="26" text-anchor="middle" font-size="{:.1}" font-weight="bold" fill="#c00000">{}</text>"##,
            width / 2.0,
            f.size,
            xml_escape(&f.lines[0])
        );
    }
    let avail = 2.0 * (cx - 12.0).min(width - 12.0 - cx);
    let note = format!(
        "order {}: tracked level (solid{}) and frequency-domain steady state (dashed)",
        plot.order,
        if coast { "; coast-down dotted" } else { "" }
    );
    let top = title_block(
        &mut o,
        &plot.title,
        &note,
        cx,
        avail,
        TITLE_BASELINE + shift,
    );

    // Levels of the vertical axis.
    let vertical = if plot.vertical_axis.is_empty() {
        "vertical axis".to_owned()
    } else {
        format!("{} axis (vertical)", plot.vertical_axis)
    };
    heading(&mut o, x0, top, &vertical);
    let bottom = level_panel(
        &mut o,
        "levels",
        plot,
        &plot.points,
        &plot.level_label,
        top,
        sx,
        (&xticks, xstep, top_hz),
    );
    let legend_bottom = legend(&mut o, &legend_level, x1 + LEGEND_GAP, top, legend_w);
    let mut last = bottom;
    let mut next = (bottom + STROKE_GAP).max(legend_bottom + 28.0);
    if let Some(l) = &plot.loudest {
        let top = next;
        heading(
            &mut o,
            x0,
            top,
            &format!(
                "{} axis: the verdict's loudest channel, {}",
                l.axis, l.channel
            ),
        );
        last = level_panel(
            &mut o,
            "levels-loudest",
            plot,
            &l.points,
            &l.level_label,
            top,
            sx,
            (&xticks, xstep, top_hz),
        );
        next = last + STROKE_GAP;
    }
    if has_strokes {
        let top = next;
        heading(&mut o, x0, top, "absorber strokes (tracked amplitude)");
        last = stroke_panel(&mut o, plot, top, sx, (&xticks, xstep));
        let lb = legend(&mut o, &legend_stroke, x1 + LEGEND_GAP, top, legend_w);
        next = (last + STROKE_GAP).max(lb + 28.0);
    }
    axis_title(&mut o, sx, last, "rotor speed, Hz");
    let _ = next;
    let held = plot.loudest.as_ref().map_or(&plot.points, |l| &l.points);
    let axis = plot
        .loudest
        .as_ref()
        .map_or(plot.vertical_axis.as_str(), |l| l.axis.as_str());
    if let Some(b) = hold_panel(&mut o, plot, held, axis, last + TITLED_GAP, x0, x1) {
        last = b;
    }
    let height = (last + BOTTOM).ceil();
    document(width, height, &o)
}

/// One panel of levels against speed; returns its bottom.
#[allow(clippy::too_many_arguments)]
fn level_panel(
    o: &mut String,
    id: &str,
    plot: &RunUpPlot,
    points: &[TrackedCurve],
    y_label: &str,
    top: f64,
    sx: Scale,
    (xticks, xstep, top_hz): (&[f64], f64, f64),
) -> f64 {
    let bottom = top + LEVEL_HEIGHT;
    let (ylo, yhi, yticks) = level_axis(points, plot.limit_db, sx.d0, top_hz);
    let sy = Scale {
        d0: ylo,
        d1: yhi,
        p0: bottom,
        p1: top,
    };
    let _ = writeln!(o, r#"<g class="panel" id="{id}">"#);
    frame_start(o, id, sx, sy, xticks, &yticks, xstep);
    if let Some(b) = plot.band_hz {
        band(o, b, sx, sy);
    }
    let _ = writeln!(
        o,
        r#"<g clip-path="url(#clip-{id})" fill="none" stroke-linejoin="round">"#
    );
    // Every drawn vertex (pixels), for placing the peak labels clear of the curves.
    let mut drawn: Vec<(f64, f64)> = Vec::new();
    // Dashed steady states under the solid tracked lines; points that coincide (symmetric
    // paws) stay visible because earlier lines are drawn wider.
    let n = points.len();
    for (j, p) in points.iter().enumerate() {
        let data: Vec<(f64, f64)> = p.steady.iter().copied().filter(|q| q.0 <= top_hz).collect();
        let lines = polylines(&series(&data), sx, sy);
        drawn.extend(lines.iter().flatten());
        let d = path_data(&lines);
        if !d.is_empty() {
            let _ = writeln!(
                o,
                r#"<path class="steady" stroke="{}" stroke-width="{:.2}" stroke-dasharray="{DASH}" d="{d}"/>"#,
                PALETTE[j % PALETTE.len()],
                line_width(j, n)
            );
        }
    }
    for (j, p) in points.iter().enumerate() {
        let colour = PALETTE[j % PALETTE.len()];
        let width = line_width(j, n);
        let dirs = directions(&p.tracked);
        for (class, down) in [("tracked", false), ("coast-down", true)] {
            let data = pairs_where(&p.tracked, &dirs, |d| (d == Direction::Down) == down);
            let lines = polylines(&series(&data), sx, sy);
            drawn.extend(lines.iter().flatten());
            let d = path_data(&lines);
            if d.is_empty() {
                continue;
            }
            let style = if down {
                format!(r#" stroke-dasharray="{DOTS}" stroke-linecap="round""#)
            } else {
                String::new()
            };
            let w = if down { width + 1.4 } else { width };
            let _ = writeln!(
                o,
                r#"<path class="{class}" stroke="{colour}" stroke-width="{w:.2}"{style} d="{d}"/>"#
            );
        }
    }
    let _ = writeln!(o, "</g>");
    let mut obstacles = Vec::new();
    limit_line(o, plot.limit_db, sx, sy, &mut obstacles);
    peak_markers(o, points, (sx, sy), &drawn, &mut obstacles);
    frame_end(o, sx, sy, y_label);
    let _ = writeln!(o, "</g>");
    bottom
}

/// The tracked values of the pairs whose direction passes `keep`, a NaN between runs.
fn pairs_where(
    tracked: &[(f64, f64)],
    dirs: &[Direction],
    keep: impl Fn(Direction) -> bool,
) -> Vec<(f64, f64)> {
    if tracked.len() == 1 {
        return if keep(Direction::Up) {
            tracked.to_vec()
        } else {
            Vec::new()
        };
    }
    let mut out = Vec::new();
    let mut open = false;
    for (i, &d) in dirs.iter().enumerate() {
        if keep(d) {
            if !open {
                out.push(tracked[i]);
                open = true;
            }
            out.push(tracked[i + 1]);
        } else if open {
            out.push((f64::NAN, f64::NAN));
            open = false;
        }
    }
    out
}

/// The limit line and its label ([`level_line`]), the label's box added to `obstacles`.
fn limit_line(o: &mut String, limit: Option<f64>, sx: Scale, sy: Scale, obstacles: &mut Vec<Rect>) {
    if let Some(l) = limit {
        let text = format!("limit {} dB", fmt_num(l));
        level_line(
            o,
            "limit",
            l,
            &text,
            LIMIT_COLOUR,
            false,
            (sx, sy),
            obstacles,
        );
    }
}

/// Peak dots and their labels (`super::svg::markers`: beside the dot, clear of the other
/// labels and, where possible, of the curves; a leader line when placed away from it).
/// Every dot and label box joins `obstacles`.
fn peak_markers(
    o: &mut String,
    points: &[TrackedCurve],
    (sx, sy): (Scale, Scale),
    drawn: &[(f64, f64)],
    obstacles: &mut Vec<Rect>,
) {
    let texts: Vec<(usize, f64, f64, String)> = points
        .iter()
        .enumerate()
        .filter_map(|(j, p)| {
            let (f, db) = p.peak?;
            Some((j, f, db, format!("{db:.1} dB at {f:.2} Hz")))
        })
        .collect();
    let marks: Vec<MarkerSpec<'_>> = texts
        .iter()
        .map(|(j, f, db, text)| MarkerSpec {
            x: *f,
            y: *db,
            label: text,
            colour: PALETTE[j % PALETTE.len()],
        })
        .collect();
    markers(o, "peak", &marks, (sx, sy), drawn, obstacles);
}

fn series(points: &[(f64, f64)]) -> Series {
    Series {
        x: points.iter().map(|p| p.0).collect(),
        y: points.iter().map(|p| p.1).collect(),
        ..Series::default()
    }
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
    if plot
        .points
        .iter()
        .chain(plot.loudest.iter().flat_map(|l| &l.points))
        .any(|p| directions(&p.tracked).contains(&Direction::Down))
    {
        v.push(LegendEntry {
            swatch: Swatch::Dotted("#555555"),
            label: "coast-down (tracked)".to_owned(),
        });
    }
    if plot.points.iter().any(|p| p.peak.is_some()) {
        v.push(LegendEntry {
            swatch: Swatch::Dot("#666"),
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

#[cfg(test)]
mod tests;
#[cfg(test)]
pub(crate) mod text_boxes;
