use super::*;
use crate::output::runup_plot::text_boxes::assert_text_apart;

/// Level (dB) on the way up at `f` Hz: a resonance at 12 Hz.
fn up_level(f: f64) -> f64 {
    sdof_level(f.max(0.5), 12.0, 0.08, 0.0)
}

/// Level on the way down: 6 dB below the way up (the coast-down is told apart by its values).
fn down_level(f: f64) -> f64 {
    up_level(f) - 6.0
}

/// Up 0 → 30 Hz in 60 values over 12 s, held 20 values (0.2 s apart) settling from +1 dB,
/// down 30 → 0.5 Hz in 60 values; the steady state on 0.5…30 Hz.
fn profile_plot() -> RunUpPlot {
    let mut tracked = Vec::new();
    let mut time_s = Vec::new();
    for i in 1..=60 {
        let f = 0.5 * i as f64;
        tracked.push((f, up_level(f)));
        time_s.push(0.2 * i as f64);
    }
    for k in 1..=20 {
        tracked.push((30.0, up_level(30.0) + (-(k as f64) / 4.0).exp()));
        time_s.push(12.0 + 0.2 * k as f64);
    }
    for i in 1..=59 {
        let f = 30.0 - 0.5 * i as f64;
        tracked.push((f, down_level(f)));
        time_s.push(16.0 + 0.2 * i as f64);
    }
    let steady: Vec<(f64, f64)> = (0..=295)
        .map(|i| {
            let f = 0.5 + 0.1 * i as f64;
            (f, up_level(f))
        })
        .collect();
    let peak = tracked.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
    RunUpPlot {
        title: "hold and coast-down".to_owned(),
        level_label: "z level, dB re 2.8e-4 m/s² (peak)".to_owned(),
        vertical_axis: "z".to_owned(),
        order: 1,
        points: vec![TrackedCurve {
            name: "p".to_owned(),
            tracked,
            time_s,
            steady,
            peak,
        }],
        band_hz: Some((28.0, 30.0)),
        limit_db: Some(60.0),
        ..RunUpPlot::default()
    }
}

#[test]
fn directions_and_holds_from_consecutive_speeds() {
    let t = [
        (0.0, 0.0),
        (1.0, 0.0),
        (2.0, 0.0),
        (2.0, 0.0),
        (2.0, 0.0),
        (1.5, 0.0),
        (1.5, 0.0),
    ];
    use Direction::{Down, Hold, Up};
    assert_eq!(directions(&t), vec![Up, Up, Hold, Hold, Down, Hold]);
    assert_eq!(holds(&t), vec![(2, 4), (5, 6)]);
    assert!(holds(&t[..3]).is_empty());
    assert!(directions(&[]).is_empty());
}

#[test]
fn coast_down_is_dotted_and_on_its_own_values() {
    let plot = profile_plot();
    let svg = render_run_up_svg(&plot);
    let doc = parse(&svg);
    let levels = panel(&doc, "levels");
    let sx = tick_scale(levels, "xticks", "x", 0.0);
    let sy = tick_scale(levels, "yticks", "y", 4.0);
    // pixel → data by the tick scales
    let (a, b) = (sx(0.0), sx(1.0));
    let f_of = |px: f64| (px - a) / (b - a);
    let (c, d) = (sy(0.0), sy(1.0));
    let db_of = |py: f64| (py - c) / (d - c);
    let vertices = |class: &str| -> Vec<(f64, f64)> {
        let p = with_class(levels, class)
            .next()
            .unwrap_or_else(|| panic!("{class}"));
        let v = path_numbers(p.attribute("d").expect("d"));
        v.chunks(2).map(|q| (f_of(q[0]), db_of(q[1]))).collect()
    };
    let down = vertices("coast-down");
    // the whole coast-down, from the hold's last value to 0.5 Hz, one vertex per value
    assert_eq!(down.len(), 60, "{down:?}");
    let hold_end = plot.points[0].tracked[79].1;
    assert!((down[0].0 - 30.0).abs() < 0.01 && (down[0].1 - hold_end).abs() < 0.01);
    // (a vertex is rounded to 0.1 px: < 0.005 Hz, < 0.03 dB; the values lie on 0.5 Hz)
    let on_grid = |f: f64| {
        let g = (2.0 * f).round() / 2.0;
        assert!((f - g).abs() < 0.01, "{f} Hz off the tracked speeds");
        g
    };
    for &(f, db) in &down[1..] {
        let g = on_grid(f);
        assert!(
            (db - down_level(g)).abs() < 0.05,
            "{f} Hz: {db} vs {}",
            down_level(g)
        );
    }
    // the solid line carries the run-up and the hold only
    for (f, db) in vertices("tracked") {
        let g = on_grid(f);
        assert!(
            g == 30.0 || (db - up_level(g)).abs() < 0.05,
            "{f} Hz: {db} vs {}",
            up_level(g)
        );
    }
    let dotted = with_class(levels, "coast-down").next().expect("path");
    assert_eq!(dotted.attribute("stroke-dasharray"), Some(DOTS));
    assert_eq!(dotted.attribute("stroke"), Some(PALETTE[0]));
    assert!(svg.contains(">coast-down (tracked)<"), "legend entry");
    assert!(svg.contains("coast-down dotted"), "subtitle");
    // a run-up alone has no coast-down
    let svg = render_run_up_svg(&resonance_plot(Vec::new()));
    assert!(!svg.contains("coast-down"));
    assert_text_apart(&svg);
}

#[test]
fn hold_level_is_drawn_against_time() {
    let plot = profile_plot();
    let svg = render_run_up_svg(&plot);
    look_at("runup_hold_coast", &svg);
    let doc = parse(&svg);
    let holds = panel(&doc, "holds");
    let st = tick_scale(holds, "xticks", "x", 0.0);
    let sy = tick_scale(holds, "yticks", "y", 4.0);
    let (a, b) = (st(0.0), st(1.0));
    let (c, d) = (sy(0.0), sy(1.0));
    let line = with_class(holds, "hold").next().expect("hold line");
    let v = path_numbers(line.attribute("d").expect("d"));
    let drawn: Vec<(f64, f64)> = v
        .chunks(2)
        .map(|q| ((q[0] - a) / (b - a), (q[1] - c) / (d - c)))
        .collect();
    // the hold: the last run-up value (index 59) and the 20 held ones, at their times
    let p = &plot.points[0];
    assert_eq!(drawn.len(), 21, "{drawn:?}");
    for (k, &(t, db)) in drawn.iter().enumerate() {
        assert!(
            (t - p.time_s[59 + k]).abs() < 0.01,
            "{t} vs {}",
            p.time_s[59 + k]
        );
        assert!((db - p.tracked[59 + k].1).abs() < 0.01);
    }
    // the settling is readable: the 1 dB decay spans tens of pixels
    let ys: Vec<f64> = v.iter().skip(1).step_by(2).copied().collect();
    let span = ys.iter().fold(f64::NEG_INFINITY, |m, &y| m.max(y))
        - ys.iter().fold(f64::INFINITY, |m, &y| m.min(y));
    assert!(span > 40.0, "{span} px");
    // the steady state at the hold speed, dashed, across the hold
    let steady = with_class(holds, "hold-steady").next().expect("steady");
    let s = path_numbers(steady.attribute("d").expect("d"));
    assert!(((s[1] - c) / (d - c) - up_level(30.0)).abs() < 0.01);
    assert!(
        ((s[0] - a) / (b - a) - 12.0).abs() < 0.01 && ((s[2] - a) / (b - a) - 16.0).abs() < 0.01
    );
    let heading = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("heading"))
        .filter_map(|n| n.text())
        .find(|t| t.contains("hold"))
        .expect("hold heading");
    assert!(
        heading.contains("z axis") && heading.contains("30 Hz"),
        "{heading}"
    );
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    assert_text_apart(&svg);
}

#[test]
fn four_peaks_at_one_speed_keep_their_labels_apart() {
    let mut plot = resonance_plot(stroke_curves(Some(2e-4)));
    let base = plot.points[0].clone();
    plot.points = (0..4)
        .map(|j| {
            let shift = 0.05 * j as f64;
            let gain = [0.0, 0.3, -0.2, 0.1][j];
            let tracked: Vec<(f64, f64)> = base
                .tracked
                .iter()
                .map(|&(f, db)| {
                    (
                        f,
                        sdof_level(f, 19.19 + shift, 0.08, gain - 2.0).min(db + 40.0),
                    )
                })
                .collect();
            let peak = TrackedCurve::peak_of(&tracked);
            TrackedCurve {
                name: format!("paw{}", j + 1),
                tracked,
                peak,
                ..base.clone()
            }
        })
        .collect();
    let peaks: Vec<(f64, f64)> = plot.points.iter().filter_map(|p| p.peak).collect();
    let fs: Vec<f64> = peaks.iter().map(|p| p.0).collect();
    assert!(fs[3] - fs[0] < 0.3, "peaks at nearly one speed: {fs:?}");
    let svg = render_run_up_svg(&plot);
    look_at("runup_four_peaks", &svg);
    let boxes = assert_text_apart(&svg);
    // every peak keeps its label, inside the levels frame
    let doc = parse(&svg);
    let levels = panel(&doc, "levels");
    let frame = levels
        .children()
        .rfind(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("none"))
        .expect("frame");
    let (fx, fy) = (attr(frame, "x"), attr(frame, "y"));
    let (fw, fh) = (attr(frame, "width"), attr(frame, "height"));
    for (f, db) in peaks {
        let text = format!("{db:.1} dB at {f:.2} Hz");
        let b = boxes
            .iter()
            .find(|b| b.text == text)
            .unwrap_or_else(|| panic!("{text}"));
        assert!(
            b.x0 >= fx && b.x1 <= fx + fw && b.y0 >= fy && b.y1 <= fy + fh,
            "{b:?}"
        );
    }
    assert_eq!(with_class(levels, "peak-label").count(), 4);
}

#[test]
fn the_loudest_horizontal_axis_gets_a_panel_of_its_own() {
    let mut plot = resonance_plot(stroke_curves(Some(2e-4)));
    let mut y_points = plot.points.clone();
    for p in &mut y_points {
        for q in &mut p.tracked {
            q.1 += 3.0;
        }
        p.peak = p.peak.map(|(f, db)| (f, db + 3.0));
    }
    plot.loudest = Some(AxisLevels {
        axis: "y".to_owned(),
        channel: "paw3.y".to_owned(),
        level_label: "y level, dB re 2.8e-4 m/s² (peak)".to_owned(),
        points: y_points.clone(),
    });
    let svg = render_run_up_svg(&plot);
    look_at("runup_loudest_y", &svg);
    assert_text_apart(&svg);
    let doc = parse(&svg);
    let y = panel(&doc, "levels-loudest");
    let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
    assert!(texts.contains(&"x axis (vertical)"), "{texts:?}");
    assert!(
        texts.contains(&"y axis: the verdict's loudest channel, paw3.y"),
        "{texts:?}"
    );
    assert!(y
        .descendants()
        .any(|t| t.text() == Some("y level, dB re 2.8e-4 m/s² (peak)")));
    // its peaks are the y axis's, on the y panel's scale
    let sy = tick_scale(y, "yticks", "y", 4.0);
    let markers: Vec<_> = with_class(y, "peak").collect();
    assert_eq!(markers.len(), 2);
    for (m, p) in markers.iter().zip(&y_points) {
        let (_, db) = p.peak.expect("peak");
        assert!((attr(*m, "cy") - sy(db)).abs() < 0.11);
    }
    // the hold panel shows the judged (y) axis
    let heading = texts
        .iter()
        .find(|t| t.contains("hold"))
        .expect("hold heading");
    assert!(heading.starts_with("y axis"), "{heading}");
    // the panels stack without overlapping frames
    let frames: Vec<(f64, f64)> = ["levels", "levels-loudest", "strokes", "holds"]
        .iter()
        .map(|id| {
            let f = panel(&doc, id)
                .children()
                .rfind(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("none"))
                .expect("frame");
            (attr(f, "y"), attr(f, "y") + attr(f, "height"))
        })
        .collect();
    for w in frames.windows(2) {
        assert!(w[0].1 + 30.0 < w[1].0, "{frames:?}");
    }
}

#[test]
fn the_start_up_keeps_its_text_apart() {
    for strokes in [
        Vec::new(),
        stroke_curves(Some(2e-4)),
        stroke_curves(Some(5e-3)),
    ] {
        let svg = render_run_up_svg(&resonance_plot(strokes));
        let boxes = assert_text_apart(&svg);
        assert!(boxes.len() > 30, "{}", boxes.len());
    }
}

/// For looking at: `RHEODYN_PLOT_DIR=/tmp cargo test --release --lib runup_plot`.
fn look_at(name: &str, svg: &str) {
    if let Ok(dir) = std::env::var("RHEODYN_PLOT_DIR") {
        let _ = std::fs::write(format!("{dir}/{name}.svg"), svg);
    }
}

/// An interrupted run's plot says so on a line of its own, red and readable (not shrunk into
/// the title), above the title, with every text still apart.
#[test]
fn an_incomplete_run_is_marked_on_its_own_line_above_the_title() {
    let mut plot = resonance_plot(stroke_curves(Some(2e-4)));
    let banner =
        "INCOMPLETE (run stopped at t = 15.501 s: interrupted: signal (Ctrl-C or SIGTERM))";
    plot.banner = Some(banner.to_owned());
    let svg = render_run_up_svg(&plot);
    look_at("incomplete", &svg);
    assert_text_apart(&svg);
    let doc = parse(&svg);
    let texts: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .collect();
    let find = |s: &str| {
        *texts
            .iter()
            .find(|n| n.text() == Some(s))
            .unwrap_or_else(|| panic!("no text {s:?}"))
    };
    let (b, t) = (find(banner), find("rotor-converter start-up"));
    assert!(
        attr(b, "font-size") >= 11.0,
        "readable: {}",
        attr(b, "font-size")
    );
    assert_eq!(b.attribute("fill"), Some("#c00000"));
    assert_eq!(attr(t, "font-size"), 16.0, "the title keeps its size");
    assert!(
        attr(b, "y") + 16.0 <= attr(t, "y"),
        "above the title, a line apart"
    );
    // everything below moved down by that line: the first panel's frame too
    let plain = render_run_up_svg(&resonance_plot(stroke_curves(Some(2e-4))));
    let first_frame = |svg: &str| {
        let d = parse(svg);
        let y = d
            .descendants()
            .filter(|n| n.has_tag_name("rect") && n.attribute("stroke") == Some("#333"))
            .map(|n| attr(n, "y"))
            .fold(f64::INFINITY, f64::min);
        y
    };
    assert_eq!(first_frame(&svg), first_frame(&plain) + 24.0);
    // a reason too long for the canvas is cut, never shrunk below 11 px or off the canvas
    plot.banner = Some(format!(
        "INCOMPLETE (run stopped: {})",
        "disk full ".repeat(60)
    ));
    let svg = render_run_up_svg(&plot);
    assert_text_apart(&svg);
    let doc = parse(&svg);
    let b = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("banner"))
        .expect("banner");
    assert_eq!(attr(b, "font-size"), 11.0);
    assert!(b.text().is_some_and(|t| t.ends_with('…')));
}
