//! Test support (also included by the integration tests, `tests/it/main.rs`, for
//! `run_up_plot` and the layout checker `svg_layout`): the box of every `<text>` of a rendered
//! SVG document, estimated from its attributes alone, and the check that no two boxes
//! intersect and every box lies on the canvas.
//!
//! Width model, independent of the renderer's layout code and deliberately conservative:
//! a character advances 0.6 em (0.65 em in bold, `bold` or `700`), at or above Helvetica's
//! and Arial's advance for digits, lower-case letters, spaces and the usual symbols; the box
//! reaches 0.8 em above the baseline and 0.25 em below it. `font-size`, `font-weight` and
//! `text-anchor` are inherited from the nearest element that sets them (the root's
//! `font-size` is the default; a `px` suffix is allowed); a `transform="rotate(-90 cx cy)"`
//! on the element turns the box about `(cx, cy)`, and any other transform, or one on an
//! enclosing group, is refused (not modelled).

/// A `<text>` element's text and estimated box `[x0, x1] × [y0, y1]` (pixels).
#[derive(Debug, Clone, PartialEq)]
pub struct TextBox {
    pub text: String,
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

/// The value of attribute `name` on `n` or its nearest ancestor that sets it.
fn inherited<'a>(n: roxmltree::Node<'a, '_>, name: &str) -> Option<&'a str> {
    n.ancestors()
        .filter(|a| a.is_element())
        .find_map(|a| a.attribute(name))
}

/// The number in attribute `name` of `n` (a trailing `px` allowed); panics naming it.
pub fn num(n: roxmltree::Node<'_, '_>, name: &str) -> f64 {
    let v = n
        .attribute(name)
        .unwrap_or_else(|| panic!("no {name} on {n:?}"));
    v.trim_end_matches("px")
        .parse()
        .unwrap_or_else(|e| panic!("{name}={v:?} of {n:?}: {e}"))
}

/// The text of a `<text>` element (its text nodes joined).
pub fn text_of(t: roxmltree::Node<'_, '_>) -> String {
    t.descendants()
        .filter(|n| n.is_text())
        .filter_map(|n| n.text())
        .collect()
}

/// The estimated box `[x0, y0, x1, y1]` of the `<text>` element `t` holding `text`, by the
/// width model of the module docs; panics on a transform it does not model (anything but
/// `rotate(-90 cx cy)` on the element itself).
pub fn text_box(t: roxmltree::Node<'_, '_>, text: &str) -> [f64; 4] {
    let size: f64 = inherited(t, "font-size")
        .unwrap_or("16")
        .trim_end_matches("px")
        .parse()
        .expect("font-size");
    let bold = matches!(inherited(t, "font-weight"), Some("bold" | "700"));
    let w = text.chars().count() as f64 * size * if bold { 0.65 } else { 0.6 };
    let (x, y) = (num(t, "x"), num(t, "y"));
    let x0 = match inherited(t, "text-anchor").unwrap_or("start") {
        "middle" => x - w / 2.0,
        "end" => x - w,
        _ => x,
    };
    let b = [x0, y - 0.8 * size, x0 + w, y + 0.25 * size];
    assert!(
        t.ancestors()
            .skip(1)
            .all(|a| a.attribute("transform").is_none()),
        "a transformed group around {text:?}: not modelled"
    );
    let Some(tr) = t.attribute("transform") else {
        return b;
    };
    let args: Vec<f64> = tr
        .trim()
        .trim_start_matches("rotate(")
        .trim_end_matches(')')
        .split([' ', ','])
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap_or_else(|e| panic!("{tr}: {e}")))
        .collect();
    assert!(
        tr.trim().starts_with("rotate(") && args.len() == 3 && args[0] == -90.0,
        "unexpected transform {tr} on {text:?}"
    );
    let (cx, cy) = (args[1], args[2]);
    // rotation by −90° (SVG's y points down): (x, y) → (cx + (y − cy), cy − (x − cx))
    let rot = |px: f64, py: f64| (cx + (py - cy), cy - (px - cx));
    let (p, q) = (rot(b[0], b[1]), rot(b[2], b[3]));
    [p.0.min(q.0), p.1.min(q.1), p.0.max(q.0), p.1.max(q.1)]
}

/// The box of every `<text>` element with text.
pub fn text_boxes(doc: &roxmltree::Document<'_>) -> Vec<TextBox> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|t| {
            let text = text_of(t);
            if text.trim().is_empty() {
                return None;
            }
            let [x0, y0, x1, y1] = text_box(t, &text);
            Some(TextBox {
                text,
                x0,
                y0,
                x1,
                y1,
            })
        })
        .collect()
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
