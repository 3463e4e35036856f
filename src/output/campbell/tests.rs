use super::*;
use crate::frequency::interference::SegmentKind;
use nalgebra::DVector;
use num_complex::Complex64;
use std::f64::consts::PI;

use crate::output::runup_plot::text_boxes;

/// A mode of natural frequency `f` Hz and damping ratio `z` (ω = |ω| (√(1−ζ²) − iζ)).
fn mode(f: f64, z: f64) -> ComplexMode {
    let re = 2.0 * PI * f;
    let norm = re / (1.0 - z * z).sqrt();
    ComplexMode {
        omega: Complex64::new(re, -z * norm),
        elastic_hz: f,
        shape: DVector::from_element(1, Complex64::new(1.0, 0.0)),
        dominant: 0,
        residual: 0.0,
    }
}

const MODES: [(f64, f64); 4] = [(20.0, 0.01), (45.0, 0.02), (100.0, 0.005), (118.0, 0.03)];

fn rotor() -> Rotor {
    Rotor::RunUp {
        from_hz: 0.0,
        to_hz: 60.0,
        duration_s: 30.0,
    }
}

fn plot() -> CampbellPlot {
    let modes: Vec<ComplexMode> = MODES.iter().map(|&(f, z)| mode(f, z)).collect();
    CampbellPlot::new(
        "test machine",
        &modes,
        &[1, 2],
        Some(&rotor()),
        Some((40.0, 55.0)),
    )
}

/// Brute force over a fine grid of each range: some speed `s` with `|f/(k s) − 1| ≤ 0.1`.
fn expected_interferences() -> Vec<(usize, u32, (f64, f64))> {
    let ranges = [(60.0, 60.0), (40.0, 55.0)];
    let mut out = Vec::new();
    for &(lo, hi) in &ranges {
        for k in [1u32, 2] {
            for (i, &(f, _)) in MODES.iter().enumerate() {
                let hit = (0..=10_000).any(|j| {
                    let s: f64 = lo + (hi - lo) * j as f64 / 10_000.0;
                    (f / (f64::from(k) * s) - 1.0).abs() <= 0.1
                });
                if hit {
                    out.push((i, k, (lo, hi)));
                }
            }
        }
    }
    out
}

#[test]
fn interference_points_are_the_modes_near_an_order_at_an_operating_speed() {
    let p = plot();
    let got: Vec<(usize, u32, (f64, f64))> = p
        .interferences
        .iter()
        .map(|i| (i.mode, i.order, i.speeds))
        .collect();
    let want = expected_interferences();
    // by hand: 45 Hz (1×, band), 100 and 118 Hz (2×, band), 118 Hz (2× at the 60 Hz hold)
    assert_eq!(want.len(), 4, "{want:?}");
    assert_eq!(got, want);
    // the marker sits at the coincidence speed when it is in the range
    let band45 = &p.interferences[p.interferences.iter().position(|i| i.mode == 1).unwrap()];
    assert!((band45.speed_hz - 45.0).abs() < 1e-12 && band45.detuning.abs() < 1e-12);
    // passages: t = f/(k r), r = 2 Hz/s, every f/k below 60 Hz
    let mut t: Vec<(u32, f64)> = p.passages.iter().map(|x| (x.order, x.t_s)).collect();
    t.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let want_t = [
        (1, 10.0),
        (1, 22.5),
        (2, 5.0),
        (2, 11.25),
        (2, 25.0),
        (2, 29.5),
    ];
    assert_eq!(t.len(), want_t.len(), "{t:?}");
    for (a, b) in t.iter().zip(&want_t) {
        assert!(a.0 == b.0 && (a.1 - b.1).abs() < 1e-9, "{a:?} vs {b:?}");
    }
    assert!(p.passages.iter().all(|x| x.kind == SegmentKind::RunUp));
}

fn parse(svg: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(svg).expect("SVG is XML")
}

fn attr(n: roxmltree::Node<'_, '_>, name: &str) -> f64 {
    n.attribute(name)
        .unwrap_or_else(|| panic!("{name}"))
        .parse()
        .expect(name)
}

/// The data → pixel map of an axis from its tick labels: `(value, pixel)` fitted by least
/// squares (exact for a linear axis).
fn tick_fit(doc: &roxmltree::Document<'_>, class: &str, coord: &str) -> (f64, f64) {
    let g = doc
        .descendants()
        .find(|n| n.attribute("class") == Some(class))
        .unwrap_or_else(|| panic!("no {class}"));
    let pts: Vec<(f64, f64)> = g
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|t| (t.text().unwrap().parse::<f64>().unwrap(), attr(t, coord)))
        .collect();
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let b = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    (b, my - b * mx)
}

#[test]
fn lines_and_markers_sit_where_the_data_says() {
    let p = plot();
    let svg = p.render();
    let doc = parse(&svg);
    // x tick labels are centred on their tick; y labels sit 4 px below it
    let (bx, ax) = tick_fit(&doc, "xticks", "x");
    let (by, ay) = tick_fit(&doc, "yticks", "y");
    let s_of = |px: f64| (px - ax) / bx;
    let f_of = |py: f64| (py + 4.0 - ay) / by;
    let modes: Vec<f64> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("mode"))
        .map(|n| f_of(attr(n, "y1")))
        .collect();
    assert_eq!(modes.len(), MODES.len());
    for (got, &(f, _)) in modes.iter().zip(&MODES) {
        assert!((got - f).abs() < 0.05, "mode line at {got} Hz, not {f}");
    }
    // order lines through the origin with slope k (Hz per Hz)
    let orders: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("order"))
        .collect();
    assert_eq!(orders.len(), 2);
    for n in orders {
        let k = attr(n, "data-order");
        let (s0, f0) = (s_of(attr(n, "x1")), f_of(attr(n, "y1")));
        let (s1, f1) = (s_of(attr(n, "x2")), f_of(attr(n, "y2")));
        assert!(
            s0.abs() < 0.05 && f0.abs() < 0.05,
            "order {k} starts at ({s0}, {f0})"
        );
        assert!(
            ((f1 - f0) / (s1 - s0) - k).abs() < 0.01 * k,
            "order {k}: slope {}",
            (f1 - f0) / (s1 - s0)
        );
        assert!(s1 > 50.0, "order {k} ends at {s1} Hz");
    }
    // one circle per interference, at (speed, f_n)
    let circles: Vec<(f64, f64)> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("interference"))
        .map(|g| {
            let c = g.descendants().find(|n| n.has_tag_name("circle")).unwrap();
            (s_of(attr(c, "cx")), f_of(attr(c, "cy")))
        })
        .collect();
    assert_eq!(circles.len(), p.interferences.len());
    for (c, i) in circles.iter().zip(&p.interferences) {
        assert!(
            (c.0 - i.speed_hz).abs() < 0.1 && (c.1 - i.f_hz).abs() < 0.1,
            "{c:?} vs {i:?}"
        );
    }
    // every text inside the canvas and apart, damping in the labels
    let boxes = text_boxes::assert_text_apart(&svg);
    for (f, z) in MODES {
        let want = format!(
            "{} Hz, ζ {} %",
            crate::output::number::sig(f, 4),
            crate::output::number::sig(100.0 * z, 2)
        );
        assert!(
            boxes.iter().any(|b| b.text.ends_with(&want)),
            "no label {want}"
        );
    }
    // the legend lies right of the frame, off the data
    let frame_right = ax + bx * p.extent().0;
    let legend = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("legend"))
        .unwrap();
    let r = legend
        .descendants()
        .find(|n| n.has_tag_name("rect"))
        .unwrap();
    assert!(attr(r, "x") > frame_right + 100.0);
}

#[test]
fn crowded_modes_keep_their_labels_apart_and_without_a_rotor_the_axis_covers_them() {
    let modes: Vec<ComplexMode> = [50.0, 50.3, 50.6, 50.9, 51.2, 52.0, 8.0]
        .iter()
        .map(|&f| mode(f, 0.001))
        .collect();
    let p = CampbellPlot::new("crowded", &modes, &[1, 3], None, None);
    // no programme, no band: 1.2 × 52 Hz ÷ order 1 → 62.4, rounded up to a tick
    let (s, f) = p.extent();
    assert!((62.4..=80.0).contains(&s), "{s}");
    assert!(f >= 1.1 * 52.0, "{f}");
    assert!(p.interferences.is_empty() && p.passages.is_empty());
    text_boxes::assert_text_apart(&p.render());
}
