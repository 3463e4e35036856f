//! The run-up plot's lower panels: the absorbers' strokes against speed with their clearance,
//! and the levels against time at each hold of the programme.

use super::*;

/// The strokes panel; returns its bottom.
pub(super) fn stroke_panel(
    o: &mut String,
    plot: &RunUpPlot,
    top: f64,
    sx: Scale,
    (xticks, xstep): (&[f64], f64),
) -> f64 {
    let x1 = sx.p1;
    let bottom = top + STROKE_HEIGHT;
    let axis = stroke_axis(&plot.strokes);
    let sy = Scale {
        d0: axis.lo,
        d1: axis.hi,
        p0: bottom,
        p1: top,
    };
    let _ = writeln!(o, r#"<g class="panel" id="strokes">"#);
    frame_start(o, "strokes", sx, sy, xticks, &axis.ticks, xstep);
    let _ = writeln!(
        o,
        r#"<g clip-path="url(#clip-strokes)" fill="none" stroke-linejoin="round">"#
    );
    for (j, s) in plot.strokes.iter().enumerate() {
        let colour = PALETTE[j % PALETTE.len()];
        let width = line_width(j, plot.strokes.len());
        let mm: Vec<(f64, f64)> = s.tracked.iter().map(|&(f, a)| (f, a * 1e3)).collect();
        let dirs = directions(&mm);
        for (class, down) in [("stroke", false), ("stroke coast-down", true)] {
            let data = pairs_where(&mm, &dirs, |d| (d == Direction::Down) == down);
            let d = path_data(&polylines(&series(&data), sx, sy));
            if d.is_empty() {
                continue;
            }
            let (style, w) = if down {
                (
                    format!(r#" stroke-dasharray="{DOTS}" stroke-linecap="round""#),
                    width + 1.4,
                )
            } else {
                (String::new(), width)
            };
            let _ = writeln!(
                o,
                r#"<path class="{class}" stroke="{colour}" stroke-width="{w:.2}"{style} d="{d}"/>"#
            );
        }
    }
    let _ = writeln!(o, "</g>");
    let mut placed: Vec<Rect> = Vec::new();
    for c in &axis.clearances {
        level_line(
            o,
            "clearance",
            c.mm,
            &c.label,
            c.colour,
            true,
            (sx, sy),
            &mut placed,
        );
    }
    if let Some(note) = &axis.note {
        let mut y = top + 16.0;
        while placed.iter().any(|r| {
            r.grown(2.0)
                .hits(&text_box(note, x1 - 6.0, y, 12.0, Anchor::End, false))
        }) {
            y += 4.0;
        }
        let _ = writeln!(
            o,
            r#"<text class="note" x="{:.1}" y="{y:.1}" text-anchor="end" fill="{LIMIT_COLOUR}" {HALO}>{}</text>"#,
            x1 - 6.0,
            xml_escape(note)
        );
    }
    frame_end(o, sx, sy, "stroke amplitude, mm");
    let _ = writeln!(o, "</g>");
    bottom
}

/// Linear interpolation of the ascending `curve` at `f` (`None` outside it).
pub(super) fn interpolate(curve: &[(f64, f64)], f: f64) -> Option<f64> {
    let tol = 1e-9 * f.abs().max(1.0);
    let (first, last) = (curve.first()?, curve.last()?);
    if (f - first.0).abs() <= tol {
        return Some(first.1).filter(|v| v.is_finite());
    }
    if (f - last.0).abs() <= tol {
        return Some(last.1).filter(|v| v.is_finite());
    }
    let i = curve.iter().position(|p| p.0 >= f).filter(|&i| i > 0)?;
    let (a, b) = (curve[i - 1], curve[i]);
    let t = (f - a.0) / (b.0 - a.0);
    Some(a.1 + t * (b.1 - a.1)).filter(|v| v.is_finite())
}

/// The level during the holds against time (module docs); returns its bottom, `None` when
/// there is no hold with known times.
pub(super) fn hold_panel(
    o: &mut String,
    plot: &RunUpPlot,
    points: &[TrackedCurve],
    axis: &str,
    top: f64,
    x0: f64,
    x1: f64,
) -> Option<f64> {
    // (point, hold ranges) with times
    let held: Vec<(usize, Vec<(usize, usize)>)> = points
        .iter()
        .enumerate()
        .filter(|(_, p)| p.time_s.len() == p.tracked.len())
        .map(|(j, p)| (j, holds(&p.tracked)))
        .filter(|(_, h)| !h.is_empty())
        .collect();
    if held.is_empty() {
        return None;
    }
    let mut ts = Vec::new();
    let mut levels = Vec::new();
    let mut speeds: Vec<f64> = Vec::new();
    for (j, hs) in &held {
        let p = &points[*j];
        for &(a, b) in hs {
            ts.extend_from_slice(&p.time_s[a..=b]);
            levels.extend(p.tracked[a..=b].iter().map(|q| q.1));
            let f = p.tracked[a].0;
            if let Some(s) = interpolate(&p.steady, f) {
                levels.push(s);
            }
            if !speeds
                .iter()
                .any(|g| (g - f).abs() <= 1e-6 * f.abs().max(1.0))
            {
                speeds.push(f);
            }
        }
    }
    let fin = |v: &Vec<f64>| {
        v.iter()
            .filter(|x| x.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                (l.min(x), h.max(x))
            })
    };
    let (t0, t1) = fin(&ts);
    let (l0, l1) = fin(&levels);
    if !(t0.is_finite() && l0.is_finite()) {
        return None;
    }
    let (mut l0, mut l1) = (l0, l1);
    if let Some(l) = plot.limit_db.filter(|l| l.is_finite()) {
        if l >= l0 - 10.0 && l <= l1 + 10.0 {
            (l0, l1) = (l0.min(l), l1.max(l));
        }
    }
    let span = (l1 - l0).max(1.0);
    let (ylo, yhi, yticks) = nice_ticks(l0 - 0.05 * span, l1 + 0.1 * span, 5);
    let (tlo, thi, tticks) = nice_ticks(t0, t1, 8);
    let tstep = if tticks.len() > 1 {
        tticks[1] - tticks[0]
    } else {
        1.0
    };
    let bottom = top + HOLD_HEIGHT;
    let sx = Scale {
        d0: tlo,
        d1: thi,
        p0: x0,
        p1: x1,
    };
    let sy = Scale {
        d0: ylo,
        d1: yhi,
        p0: bottom,
        p1: top,
    };
    let at: Vec<String> = speeds.iter().map(|f| fmt_num(*f)).collect();
    let axis_name = if axis.is_empty() { "vertical" } else { axis };
    heading(
        o,
        x0,
        top,
        &format!(
            "{axis_name} axis during the hold{} at {} Hz, against time (dashed: steady state)",
            if speeds.len() > 1 { "s" } else { "" },
            at.join(", ")
        ),
    );
    let _ = writeln!(o, r#"<g class="panel" id="holds">"#);
    frame_start(o, "holds", sx, sy, &tticks, &yticks, tstep);
    let _ = writeln!(
        o,
        r#"<g clip-path="url(#clip-holds)" fill="none" stroke-linejoin="round">"#
    );
    let n = points.len();
    for (j, hs) in &held {
        let p = &points[*j];
        let colour = PALETTE[j % PALETTE.len()];
        let width = line_width(*j, n);
        let mut data = Vec::new();
        let mut steady = Vec::new();
        for &(a, b) in hs {
            data.extend((a..=b).map(|i| (p.time_s[i], p.tracked[i].1)));
            data.push((f64::NAN, f64::NAN));
            if let Some(s) = interpolate(&p.steady, p.tracked[a].0) {
                steady.extend([(p.time_s[a], s), (p.time_s[b], s), (f64::NAN, f64::NAN)]);
            }
        }
        let d = path_data(&polylines(&series(&steady), sx, sy));
        if !d.is_empty() {
            let _ = writeln!(
                o,
                r#"<path class="hold-steady" stroke="{colour}" stroke-width="{width:.2}" stroke-dasharray="{DASH}" d="{d}"/>"#
            );
        }
        let d = path_data(&polylines(&series(&data), sx, sy));
        if !d.is_empty() {
            let _ = writeln!(
                o,
                r#"<path class="hold" stroke="{colour}" stroke-width="{width:.2}" d="{d}"/>"#
            );
        }
    }
    let _ = writeln!(o, "</g>");
    let mut obstacles = Vec::new();
    limit_line(o, plot.limit_db, sx, sy, &mut obstacles);
    // the level's full label (with its reference), on the held axis
    let label = plot.level_label.replacen(
        &plot.vertical_axis,
        axis,
        usize::from(!plot.vertical_axis.is_empty()),
    );
    frame_end(o, sx, sy, &label);
    axis_title(o, sx, bottom, "time, s");
    let _ = writeln!(o, "</g>");
    Some(bottom)
}
