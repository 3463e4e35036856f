//! Tests of the run-up plot on synthetic data: a single-degree-of-freedom resonance passed on
//! a ramp from rest and held. The geometry is read back from the drawn document (the tick
//! labels give the axes' pixel scales), so the checks are what a reader of the figure sees.

use super::*;

/// Peak acceleration level (dB re 2.8e-4 m/s²) of a unit force on an SDOF oscillator
/// (natural frequency `fn_hz`, damping ratio `zeta`, static compliance 1e-6 m/N) at `f` Hz.
fn sdof_level(f: f64, fn_hz: f64, zeta: f64, gain_db: f64) -> f64 {
    let r = f / fn_hz;
    let x = 1e-6 / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt();
    let w = 2.0 * std::f64::consts::PI * f;
    20.0 * (w * w * x / 2.8e-4).log10() + gain_db
}

/// A run-up 0 → 51.25 Hz then a hold: one tracked value per 0.05 Hz, the hold revisiting
/// 51.25 Hz 40 times while the level settles; the steady state on 5…60 Hz.
fn resonance_plot(strokes: Vec<StrokeCurve>) -> RunUpPlot {
    let points = [("paw1", 18.79, 0.0), ("paw3", 24.0, -4.0)]
        .iter()
        .map(|&(name, fn_hz, gain)| {
            // the passage lags: the tracked resonance sits 0.4 Hz higher and 2 dB lower
            let mut tracked: Vec<(f64, f64)> = (0..=1025)
                .map(|i| {
                    let f = i as f64 * 0.05;
                    (f, sdof_level(f, fn_hz + 0.4, 0.08, gain - 2.0))
                })
                .collect();
            let end = sdof_level(51.25, fn_hz, 0.05, gain);
            tracked.extend((1..=40).map(|k| (51.25, end + 0.5 * (-(k as f64) / 8.0).exp())));
            // 30 s up, then a value every 0.25 s
            let time_s = (0..tracked.len())
                .map(|i| {
                    if i <= 1025 {
                        i as f64 * 30.0 / 1025.0
                    } else {
                        30.0 + (i - 1025) as f64 * 0.25
                    }
                })
                .collect();
            let steady = (0..=550)
                .map(|i| {
                    let f = 5.0 + i as f64 * 0.1;
                    (f, sdof_level(f, fn_hz, 0.05, gain))
                })
                .collect();
            let peak = TrackedCurve::peak_of(&tracked);
            TrackedCurve {
                name: name.to_owned(),
                tracked,
                time_s,
                steady,
                peak,
            }
        })
        .collect();
    RunUpPlot {
        title: "rotor-converter start-up".to_owned(),
        banner: None,
        level_label: "x level, dB re 2.8e-4 m/s² (peak)".to_owned(),
        vertical_axis: "x".to_owned(),
        loudest: None,
        order: 1,
        points,
        band_hz: Some((48.0, 51.25)),
        limit_db: Some(46.0),
        strokes,
    }
}

fn stroke_curves(clearance_m: Option<f64>) -> Vec<StrokeCurve> {
    (1..=4)
        .map(|k| StrokeCurve {
            name: format!("A{k}.1"),
            tracked: (0..=1025)
                .map(|i| {
                    let f = i as f64 * 0.05;
                    let r = f / 50.0;
                    let a = 1e-5 * k as f64 * r * r / ((1.0 - r * r).powi(2) + 0.01).sqrt();
                    (f, a)
                })
                .collect(),
            clearance_m,
        })
        .collect()
}

fn parse(svg: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("not XML: {e}\n{svg}"))
}

fn attr(n: roxmltree::Node<'_, '_>, name: &str) -> f64 {
    n.attribute(name)
        .unwrap_or_else(|| panic!("no {name} on {n:?}"))
        .parse()
        .unwrap_or_else(|e| panic!("{name} of {n:?}: {e}"))
}

fn panel<'a, 'i>(doc: &'a roxmltree::Document<'i>, id: &str) -> roxmltree::Node<'a, 'i> {
    doc.descendants()
        .find(|n| n.attribute("id") == Some(id))
        .unwrap_or_else(|| panic!("no panel {id}"))
}

fn with_class<'a, 'i>(
    root: roxmltree::Node<'a, 'i>,
    class: &'a str,
) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> + 'a {
    root.descendants()
        .filter(move |n| n.attribute("class") == Some(class))
}

/// The data-to-pixel map of an axis, from its first and last drawn tick labels.
fn tick_scale(
    root: roxmltree::Node<'_, '_>,
    class: &str,
    coord: &str,
    yoffset: f64,
) -> impl Fn(f64) -> f64 {
    let ticks: Vec<(f64, f64)> = with_class(root, class)
        .flat_map(|g| g.descendants().filter(|n| n.has_tag_name("text")))
        .map(|t| {
            let v: f64 = t
                .text()
                .expect("tick text")
                .replace('\u{2212}', "-")
                .parse()
                .expect("tick value");
            (v, attr(t, coord) - yoffset)
        })
        .collect();
    assert!(ticks.len() >= 3, "{class}: {ticks:?}");
    let (a, b) = (ticks[0], ticks[ticks.len() - 1]);
    move |v| a.1 + (v - a.0) / (b.0 - a.0) * (b.1 - a.1)
}

/// Every number in a path's data.
fn path_numbers(d: &str) -> Vec<f64> {
    d.split(|c: char| c.is_ascii_alphabetic() || c == ' ')
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap_or_else(|e| panic!("{s:?} in path: {e}")))
        .collect()
}

#[test]
fn document_is_xml_and_every_coordinate_is_finite() {
    let mut plot = resonance_plot(stroke_curves(Some(2e-4)));
    // what a start from rest and a broken channel produce
    plot.points[0].tracked.insert(0, (0.0, f64::NEG_INFINITY));
    plot.points[1].tracked.push((f64::NAN, 40.0));
    plot.points[1].steady.push((61.0, f64::INFINITY));
    plot.strokes[2].tracked.push((51.25, f64::NAN));
    let svg = render_run_up_svg(&plot);
    let doc = parse(&svg);
    assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
    let geometric = [
        "x", "y", "x1", "x2", "y1", "y2", "cx", "cy", "r", "width", "height",
    ];
    let mut checked = 0;
    for n in doc.descendants().filter(|n| n.is_element()) {
        for a in n.attributes() {
            if geometric.contains(&a.name()) && a.value() != "100%" {
                assert!(attr(n, a.name()).is_finite(), "{n:?}");
                checked += 1;
            }
        }
        if let Some(d) = n.attribute("d") {
            assert!(path_numbers(d).iter().all(|v| v.is_finite()));
        }
    }
    assert!(checked > 100, "{checked}");
}

#[test]
fn one_solid_and_one_dashed_path_per_point_in_its_colour() {
    let plot = resonance_plot(Vec::new());
    let svg = render_run_up_svg(&plot);
    let doc = parse(&svg);
    let levels = panel(&doc, "levels");
    let paths: Vec<_> = levels
        .descendants()
        .filter(|n| n.has_tag_name("path"))
        .collect();
    assert_eq!(paths.len(), 2 * plot.points.len());
    for (j, _) in plot.points.iter().enumerate() {
        let colour = PALETTE[j];
        let mine: Vec<_> = paths
            .iter()
            .filter(|p| p.attribute("stroke") == Some(colour))
            .collect();
        let dashed = mine
            .iter()
            .filter(|p| p.attribute("stroke-dasharray").is_some())
            .count();
        assert_eq!((mine.len(), dashed), (2, 1), "point {j}");
    }
    // the legend names each curve
    for name in [
        "paw1 tracked",
        "paw1 steady state",
        "paw3 tracked",
        "band 48–51.25 Hz",
    ] {
        assert!(svg.contains(&format!(">{name}<")), "{name}");
    }
}

#[test]
fn band_spans_its_speeds_and_axis_covers_the_programme() {
    let plot = resonance_plot(Vec::new());
    let svg = render_run_up_svg(&plot);
    let doc = parse(&svg);
    let levels = panel(&doc, "levels");
    let sx = tick_scale(levels, "xticks", "x", 0.0);
    let band = with_class(levels, "band").next().expect("band rect");
    let (x, w) = (attr(band, "x"), attr(band, "width"));
    assert!((x - sx(48.0)).abs() < 0.11, "{x} vs {}", sx(48.0));
    assert!(
        (x + w - sx(51.25)).abs() < 0.11,
        "{} vs {}",
        x + w,
        sx(51.25)
    );
    // the frame runs from rest to just beyond the top speed (a hold there is not drawn on it)
    let frame = levels
        .children()
        .rfind(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("none"))
        .expect("frame");
    let (fx, fw) = (attr(frame, "x"), attr(frame, "width"));
    assert!((fx - sx(0.0)).abs() < 0.11);
    let right = fx + fw;
    assert!(
        right > sx(51.25) + 5.0 && right < sx(51.25 * 1.02),
        "{right}"
    );
}

#[test]
fn peak_marker_sits_on_the_peak_and_on_the_curve() {
    let plot = resonance_plot(Vec::new());
    let svg = render_run_up_svg(&plot);
    let doc = parse(&svg);
    let levels = panel(&doc, "levels");
    let sx = tick_scale(levels, "xticks", "x", 0.0);
    // y tick labels are drawn 4 px below their grid line
    let sy = tick_scale(levels, "yticks", "y", 4.0);
    let markers: Vec<_> = with_class(levels, "peak").collect();
    assert_eq!(markers.len(), 2);
    let solid: Vec<_> = with_class(levels, "tracked").collect();
    for (j, p) in plot.points.iter().enumerate() {
        let (f, db) = p.peak.expect("peak");
        let m = markers[j];
        assert_eq!(m.attribute("fill"), Some(PALETTE[j]));
        let (cx, cy) = (attr(m, "cx"), attr(m, "cy"));
        assert!((cx - sx(f)).abs() < 0.11, "{cx} vs {}", sx(f));
        assert!((cy - sy(db)).abs() < 0.11, "{cy} vs {}", sy(db));
        // the marker is the highest vertex of the point's solid line
        let ys = path_numbers(solid[j].attribute("d").expect("d"));
        let top = ys
            .iter()
            .skip(1)
            .step_by(2)
            .fold(f64::INFINITY, |a, &b| a.min(b));
        assert!((top - cy).abs() < 0.06, "{top} vs {cy}");
    }
    // its label states the figures
    let (f, db) = plot.points[0].peak.expect("peak");
    let label = format!("{db:.1} dB at {f:.2} Hz");
    assert!(with_class(levels, "peak-label").any(|t| t.text() == Some(label.as_str())));
    // the two labels do not overlap (same text height, boxes from the layout estimate)
    let ys: Vec<f64> = with_class(levels, "peak-label")
        .map(|t| attr(t, "y"))
        .collect();
    let xs: Vec<f64> = with_class(levels, "peak-label")
        .map(|t| attr(t, "x"))
        .collect();
    assert!((ys[0] - ys[1]).abs() >= 12.0 || (xs[0] - xs[1]).abs() >= 130.0);
}

#[test]
fn level_floor_is_sixty_db_below_the_loudest_and_limit_is_drawn() {
    let plot = resonance_plot(Vec::new());
    let svg = render_run_up_svg(&plot);
    let doc = parse(&svg);
    let levels = panel(&doc, "levels");
    let ticks: Vec<f64> = with_class(levels, "yticks")
        .flat_map(|g| g.descendants().filter(|n| n.has_tag_name("text")))
        .map(|t| {
            t.text()
                .expect("text")
                .replace('\u{2212}', "-")
                .parse()
                .expect("tick")
        })
        .collect();
    let loudest = plot
        .points
        .iter()
        .filter_map(|p| p.peak)
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    let step = ticks[1] - ticks[0];
    let (lo, hi) = (ticks[0], ticks[ticks.len() - 1]);
    // the curves start at -100 dB near rest; the axis does not follow them down
    assert!(
        lo >= loudest - LEVEL_SPAN_DB - 0.1 * LEVEL_SPAN_DB - step,
        "{lo} {loudest}"
    );
    assert!(lo <= loudest - LEVEL_SPAN_DB, "{lo} {loudest}");
    assert!(hi > loudest, "{hi} {loudest}");
    let sy = tick_scale(levels, "yticks", "y", 4.0);
    let limit = with_class(levels, "limit").next().expect("limit line");
    assert!((attr(limit, "y1") - sy(46.0)).abs() < 0.11);
    assert!(levels
        .descendants()
        .any(|t| t.text() == Some("limit 46 dB")));
}

#[test]
fn no_strokes_no_second_panel() {
    let plot = resonance_plot(Vec::new());
    let svg = render_run_up_svg(&plot);
    let doc = parse(&svg);
    assert!(!doc
        .descendants()
        .any(|n| n.attribute("id") == Some("strokes")));
    // stages without any tracked value count as none
    let mut empty = resonance_plot(stroke_curves(Some(1e-3)));
    for s in &mut empty.strokes {
        s.tracked.clear();
    }
    assert_eq!(render_run_up_svg(&empty), svg);
    let with = render_run_up_svg(&resonance_plot(stroke_curves(None)));
    let h = |s: &str| attr(parse(s).root_element(), "height");
    assert!(h(&with) > h(&svg) + STROKE_HEIGHT);
}

#[test]
fn strokes_in_mm_with_the_clearance_line() {
    // largest stroke: stage 4 at 51.25 Hz
    let strokes = stroke_curves(Some(2e-4));
    let smax_mm = strokes[3]
        .tracked
        .iter()
        .map(|p| p.1 * 1e3)
        .fold(0.0, f64::max);
    let doc_text = render_run_up_svg(&resonance_plot(strokes));
    let doc = parse(&doc_text);
    let p = panel(&doc, "strokes");
    assert_eq!(with_class(p, "stroke").count(), 4);
    let sy = tick_scale(p, "yticks", "y", 4.0);
    let line = with_class(p, "clearance").next().expect("clearance line");
    assert!(line.attribute("stroke-dasharray").is_some());
    assert!((attr(line, "y1") - sy(0.2)).abs() < 0.11);
    assert!(p
        .descendants()
        .any(|t| t.text() == Some("clearance 0.2 mm")));
    // the top of stage 4's line is its largest stroke, in mm
    let d = with_class(p, "stroke")
        .nth(3)
        .expect("stage 4")
        .attribute("d");
    let ys = path_numbers(d.expect("d"));
    let top = ys
        .iter()
        .skip(1)
        .step_by(2)
        .fold(f64::INFINITY, |a, &b| a.min(b));
    assert!((top - sy(smax_mm)).abs() < 0.11, "{top} vs {}", sy(smax_mm));
}

#[test]
fn a_far_clearance_is_stated_not_drawn() {
    let doc_text = render_run_up_svg(&resonance_plot(stroke_curves(Some(5e-3))));
    let doc = parse(&doc_text);
    let p = panel(&doc, "strokes");
    assert_eq!(with_class(p, "clearance").count(), 0);
    let note = with_class(p, "note").next().expect("note").text();
    let note = note.expect("text");
    assert!(note.starts_with("clearance 5 mm off scale, ≥ "), "{note}");
    // the axis is the strokes' own
    let ticks: Vec<f64> = with_class(p, "yticks")
        .flat_map(|g| g.descendants().filter(|n| n.has_tag_name("text")))
        .map(|t| t.text().expect("text").parse().expect("tick"))
        .collect();
    assert!(*ticks.last().expect("ticks") < 1.0, "{ticks:?}");
}

#[test]
fn written_atomically() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("out/runup.svg");
    let plot = resonance_plot(stroke_curves(Some(2e-4)));
    write_run_up_svg(&plot, &path).expect("write");
    let text = std::fs::read_to_string(&path).expect("read");
    assert_eq!(text, render_run_up_svg(&plot));
    if let Ok(dir) = std::env::var("RHEODYN_PLOT_DIR") {
        // for looking at: RHEODYN_PLOT_DIR=/tmp cargo test --release --lib runup_plot
        let _ = std::fs::write(format!("{dir}/runup_synthetic.svg"), &text);
    }
}

#[test]
fn degenerate_inputs_still_give_a_finite_document() {
    let one_speed = RunUpPlot {
        points: vec![TrackedCurve {
            name: "p".to_owned(),
            tracked: vec![(50.0, 40.0), (50.0, 41.0)],
            steady: Vec::new(),
            peak: Some((50.0, 41.0)),
            ..TrackedCurve::default()
        }],
        band_hz: Some((60.0, 70.0)), // outside the speeds: not drawn
        limit_db: Some(f64::NAN),
        ..RunUpPlot::default()
    };
    for plot in [RunUpPlot::default(), one_speed] {
        let svg = render_run_up_svg(&plot);
        let doc = parse(&svg);
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
        let levels = panel(&doc, "levels");
        assert_eq!(with_class(levels, "band").count(), 0);
        assert_eq!(with_class(levels, "limit").count(), 0);
        let sx = tick_scale(levels, "xticks", "x", 0.0);
        let marker = with_class(levels, "peak").next();
        assert_eq!(marker.is_some(), !plot.points.is_empty());
        if let Some(m) = marker {
            assert!((attr(m, "cx") - sx(50.0)).abs() < 0.11);
        }
    }
}

// ---- coast-down, holds, the loudest axis, labels apart (issue 19, point 5) ----
mod profile;
