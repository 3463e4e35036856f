use super::*;
use crate::evaluation::waterfall::Waterfall;
use crate::model::LevelReference;
use std::f64::consts::PI;

use crate::output::runup_plot::text_boxes;

/// A run-up 2 → 42 Hz over 20 s with orders 1 (amplitude 1 m/s²) and 2 (0.1 m/s²).
fn run_up() -> WaterfallPlot {
    let h = 1e-3;
    let mut w = Waterfall::new(h, 1.0, 120.0, None).unwrap();
    let mut cut1 = Vec::new();
    for i in 0..20_000 {
        let t = i as f64 * h;
        let phi = 2.0 * PI * (2.0 * t + t * t);
        w.push(t, 2.0 + 2.0 * t, phi.cos() + 0.1 * (2.0 * phi).cos());
        if i % 500 == 0 {
            cut1.push((2.0 + 2.0 * t, 1.0));
        }
    }
    let cut2: Vec<(f64, f64)> = cut1.iter().map(|&(s, _)| (s, 0.1)).collect();
    let scale = LevelScale::Acceleration(LevelReference {
        reference_accel: 1e-3,
        peak: true,
    });
    WaterfallPlot::new(
        "test run-up",
        "observe/p/acceleration/x",
        &w.finish(),
        &scale,
        &[1, 2],
        &[(1, cut1), (2, cut2)],
        "overall 10–1000 Hz",
        Some((30.0, 35.0)),
    )
}

#[test]
fn the_loudest_cells_follow_order_one_and_the_scale_is_in_the_case_reference() {
    let p = run_up();
    // 1 m/s² peak re 1e-3 m/s² peak: 60 dB at order 1, 40 dB at order 2
    assert_eq!(p.colour_top_db(), 60.0);
    let (nx, ny) = (100, 120);
    let (s0, s1) = (0.0, 50.0);
    let cells = p.cells(nx, ny, s0, s1);
    let f_max = p.frequency_max();
    assert_eq!(f_max, 120.0);
    for (i, col) in cells.iter().enumerate() {
        let s = s0 + (i as f64 + 0.5) * (s1 - s0) / nx as f64;
        if !(8.0..40.0).contains(&s) {
            continue;
        }
        let (r, v) = col
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap();
        let f = (r as f64 + 0.5) * f_max / ny as f64;
        // the window speed is within ±0.25 Hz of the column centre, the row 1 Hz wide
        assert!((f - s).abs() < 2.0, "column at {s} Hz peaks at {f} Hz");
        assert!(*v > 57.0 && *v <= 60.01, "{v}");
        // order 2 near 40 dB
        let r2 = ((2.0 * s) / f_max * ny as f64) as usize;
        let v2 = col[r2.saturating_sub(2)..(r2 + 3).min(ny)]
            .iter()
            .fold(f64::NEG_INFINITY, |a, &b| a.max(b));
        assert!(v2 > 36.0 && v2 < 40.5, "order 2 at {s} Hz: {v2}");
    }
}

#[test]
fn document_is_report_ready() {
    let p = run_up();
    let svg = p.render();
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    // order lines of slope k in pixel terms: (Δf/Δs) = k × (map height / f_max) / (width / span)
    for n in doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("order"))
    {
        let a = |s: &str| n.attribute(s).unwrap().parse::<f64>().unwrap();
        let k: f64 = a("data-order");
        let (s0, s1, _) = p.speed_axis();
        let px_per_hz_x = PLOT_WIDTH / (s1 - s0);
        let px_per_hz_y = MAP_HEIGHT / p.frequency_max();
        let slope = -(a("y2") - a("y1")) / px_per_hz_y / ((a("x2") - a("x1")) / px_per_hz_x);
        assert!((slope - k).abs() < 0.01 * k, "order {k}: {slope}");
    }
    assert_eq!(
        doc.descendants()
            .filter(|n| n.attribute("class") == Some("cut"))
            .count(),
        2
    );
    let boxes = text_boxes::assert_text_apart(&svg);
    for want in [
        "order 1 (tracked)",
        "order 2 (tracked)",
        "rotor speed, Hz",
        "frequency, Hz",
    ] {
        assert!(boxes.iter().any(|b| b.text == want), "{want}");
    }
    assert!(boxes
        .iter()
        .any(|b| b.text == "amplitude level, dB re 0.001 m/s² (peak)"));
    // bounded: a 20 s run is well under a megabyte
    assert!(svg.len() < 1_000_000, "{}", svg.len());
}
