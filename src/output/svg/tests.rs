use super::*;

#[test]
fn nice_steps_are_1_2_5() {
    assert_eq!(nice_step(10.0, 5), 2.0);
    assert_eq!(nice_step(1.0, 10), 0.1);
    assert_eq!(nice_step(3.0, 6), 0.5);
    assert!((nice_step(7e-6, 5) - 2e-6).abs() < 1e-20);
    let (lo, hi, t) = nice_ticks(48.0, 51.25, 8);
    assert_eq!((lo, hi), (48.0, 51.5));
    assert_eq!(t.len(), 8);
    let (lo, hi, t) = nice_ticks(-0.3, 0.7, 5);
    assert_eq!((lo, hi), (-0.4, 0.8));
    assert!(t.contains(&0.0));
    // degenerate and empty ranges
    let (lo, hi, _) = nice_ticks(2.0, 2.0, 5);
    assert!(lo < 2.0 && hi > 2.0);
    let (lo, hi, _) = nice_ticks(f64::INFINITY, f64::NEG_INFINITY, 5);
    assert_eq!((lo, hi), (0.0, 1.0));
}

#[test]
fn tick_labels() {
    assert_eq!(tick_label(48.5, 0.5), "48.5");
    assert_eq!(tick_label(50.0, 10.0), "50");
    assert_eq!(tick_label(0.0, 1e-6), "0");
    assert_eq!(tick_label(2e-6, 1e-6), "2e\u{2212}6");
    assert_eq!(tick_label(1.5e-6, 5e-7), "1.5e\u{2212}6");
}

#[test]
fn text_is_fitted_by_the_width_model() {
    // fits at 16 px bold: 20 chars x 0.65 x 16 = 208 px
    let f = fit_text("a title of 20 chars.", 300.0, (13.0, 16.0), true, 2);
    assert_eq!((f.size, f.lines.len()), (16.0, 1));
    // too long for one line even at 14 px: split after the colon, not mid-phrase
    let t = "rotor-converter on four paws, absorbers tuned to 50 Hz: largest level over the band";
    let f = fit_text(t, 500.0, (13.0, 16.0), true, 2);
    assert_eq!(
        f.lines[0],
        "rotor-converter on four paws, absorbers tuned to 50 Hz:"
    );
    for l in &f.lines {
        assert!(text_width(l, f.size, true) <= 500.0 + 1e-9, "{l}");
    }
    assert!(f.size >= 13.0);
    // far too long: two lines at the smallest size, the second cut with an ellipsis
    let long = "word ".repeat(100);
    let f = fit_text(&long, 300.0, (13.0, 16.0), true, 2);
    assert_eq!((f.size, f.lines.len()), (13.0, 2));
    assert!(f.lines[1].ends_with('…'));
    for l in &f.lines {
        assert!(text_width(l, 13.0, true) <= 300.0 + 1e-9, "{l}");
    }
}

#[test]
fn escape() {
    assert_eq!(xml_escape(r#"a<b>&"c'"#), "a&lt;b&gt;&amp;&quot;c&apos;");
}

#[test]
fn nan_breaks_line_and_decimation_keeps_extremes() {
    let s = Series {
        label: "s".into(),
        x: vec![0.0, 1.0, 2.0, 3.0, 4.0],
        y: vec![0.0, 1.0, f64::NAN, 3.0, 4.0],
        ..Series::default()
    };
    let sx = Scale {
        d0: 0.0,
        d1: 4.0,
        p0: 0.0,
        p1: 400.0,
    };
    let sy = Scale {
        d0: 0.0,
        d1: 4.0,
        p0: 400.0,
        p1: 0.0,
    };
    let lines = polylines(&s, sx, sy);
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0].len(), 2);
    // many points in one pixel column: first, max, min, last kept
    let x: Vec<f64> = (0..1000).map(|i| i as f64 * 1e-6).collect();
    let y: Vec<f64> = (0..1000).map(|i| ((i * 7919) % 1000) as f64).collect();
    let s = Series {
        x,
        y,
        ..Series::default()
    };
    let sy = Scale {
        d0: 0.0,
        d1: 1000.0,
        p0: 1000.0,
        p1: 0.0,
    };
    let lines = polylines(&s, sx, sy);
    assert_eq!(lines.len(), 1);
    assert!(lines[0].len() <= 4);
    let ys: Vec<f64> = lines[0].iter().map(|p| p.1).collect();
    assert!(ys.contains(&sy.map(999.0)) && ys.contains(&sy.map(0.0)));
}
