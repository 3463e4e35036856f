//! Test support (also included by `tests/it/run_up_plot.rs`): the box of every `<text>` of a
//! rendered SVG document, estimated from its attributes alone, and the check that no two
//! boxes intersect and every box lies on the canvas.
//!
//! Width model, independent of the renderer's layout code and deliberately conservative:
//! a character advances 0.6 em (0.65 em in bold), at or above Helvetica's and Arial's
//! advance for digits, lower-case letters, spaces and the usual symbols; the box reaches
//! 0.8 em above the baseline and 0.25 em below it. `font-size`, `font-weight` and
//! `text-anchor` are inherited from the nearest element that sets them (the root's
//! `font-size` is the default); a `transform="rotate(-90 cx cy)"` turns the box about
//! `(cx, cy)`.

/// A `<text>` element's text and estimated box `[x0, x1] × [y0, y1]` (pixels).
#[derive(Debug, Clone, PartialEq)]
pub struct TextBox {
    pub text: String,
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

fn inherited<'a>(n: roxmltree::Node<'a, '_>, name: &str) -> Option<&'a str> {
    n.ancestors()
        .filter(|a| a.is_element())
        .find_map(|a| a.attribute(name))
}

fn num(n: roxmltree::Node<'_, '_>, name: &str) -> f64 {
    n.attribute(name)
        .unwrap_or_else(|| panic!("no {name} on {n:?}"))
        .parse()
        .unwrap_or_else(|e| panic!("{name} of {n:?}: {e}"))
}

/// The box of every `<text>` element with text.
pub fn text_boxes(doc: &roxmltree::Document<'_>) -> Vec<TextBox> {
    let mut out = Vec::new();
    for t in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let text: String = t
            .descendants()
            .filter(|n| n.is_text())
            .filter_map(|n| n.text())
            .collect();
        if text.trim().is_empty() {
            continue;
        }
        let size: f64 = inherited(t, "font-size")
            .unwrap_or("16")
            .parse()
            .expect("font-size");
        let bold = inherited(t, "font-weight") == Some("bold");
        let w = text.chars().count() as f64 * size * if bold { 0.65 } else { 0.6 };
        let (x, y) = (num(t, "x"), num(t, "y"));
        let x0 = match inherited(t, "text-anchor").unwrap_or("start") {
            "middle" => x - w / 2.0,
            "end" => x - w,
            _ => x,
        };
        let (mut bx0, mut by0, mut bx1, mut by1) = (x0, y - 0.8 * size, x0 + w, y + 0.25 * size);
        if let Some(tr) = t.attribute("transform") {
            let args: Vec<f64> = tr
                .trim_start_matches("rotate(")
                .trim_end_matches(')')
                .split([' ', ','])
                .filter(|s| !s.is_empty())
                .map(|s| s.parse().expect("rotate argument"))
                .collect();
            assert!(
                tr.starts_with("rotate(") && args.len() == 3 && args[0] == -90.0,
                "unexpected transform {tr}"
            );
            let (cx, cy) = (args[1], args[2]);
            // rotation by −90° (SVG's y points down): (x, y) → (cx + (y − cy), cy − (x − cx))
            let r = |px: f64, py: f64| (cx + (py - cy), cy - (px - cx));
            let (a, b) = (r(bx0, by0), r(bx1, by1));
            (bx0, bx1) = (a.0.min(b.0), a.0.max(b.0));
            (by0, by1) = (a.1.min(b.1), a.1.max(b.1));
        }
        out.push(TextBox {
            text,
            x0: bx0,
            y0: by0,
            x1: bx1,
            y1: by1,
        });
    }
    out
}

/// Panics naming the pair when two text boxes intersect or a box leaves the canvas
/// (the root's `width` × `height`); returns the boxes.
pub fn assert_text_apart(svg: &str) -> Vec<TextBox> {
    let doc = roxmltree::Document::parse(svg).expect("SVG is XML");
    let root = doc.root_element();
    let (w, h) = (num(root, "width"), num(root, "height"));
    let boxes = text_boxes(&doc);
    for b in &boxes {
        assert!(
            b.x0 >= 0.0 && b.y0 >= 0.0 && b.x1 <= w && b.y1 <= h,
            "{b:?} leaves the {w} × {h} canvas"
        );
    }
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            let apart = a.x1 <= b.x0 || b.x1 <= a.x0 || a.y1 <= b.y0 || b.y1 <= a.y0;
            assert!(apart, "text boxes overlap:\n  {a:?}\n  {b:?}");
        }
    }
    boxes
}
