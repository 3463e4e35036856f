//! The layout checker of every plot kind (issue 25, item 3), from the SVG alone; its tests
//! are in `plot_layout`.
//!
//! [`check_layout`] reads a rendered document and estimates the box of every `<text>` from
//! its attributes by the width model of `crate::text_boxes` (`src/output/runup_plot/
//! text_boxes.rs`, the run-up plot's, independent of the renderers' code: a character
//! advances 0.6 em, 0.65 em bold; the box reaches 0.8 em above the baseline and 0.25 em below
//! it; `font-size`, `font-weight` and `text-anchor` inherited from the nearest element that
//! sets them; `transform="rotate(-90 cx cy)"` turns the box about `(cx, cy)`). It asserts:
//! 1. every text box lies on the canvas (the root's `width` × `height`);
//! 2. no two text boxes share interior;
//! 3. off the data: the data regions are the panels' plot areas (the `<rect>`s of the
//!    clip paths the curves are drawn through, and the frames); titles, notes, headings,
//!    axis titles (by class) and every text anchored outside every data region (tick
//!    labels) do not reach into one; every legend (a `g.legend`: its box and texts) meets no data region and
//!    lies right of the plot areas beside it; every `<path>` is drawn through a clip path.
//!
//! 4. units on every axis title: a level states its reference (`dB re …`), any other title
//!    ends in `, <unit>` ([`has_units`]).
//!
//! Labels anchored inside a plot area (limit lines, peaks, the optimum) belong to the data
//! and are only held to 1 and 2. One call per plot kind: [`plot_of`] runs `rheodyn` with a
//! `--plot` (or any flag writing an SVG) and returns the checked document, so a new plot kind
//! (Campbell, waterfall) is one more test calling it.

use crate::cli_common::Work;
use crate::text_boxes::{num, text_box, text_of};

/// An axis-aligned box (pixels).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    /// Shared interior beyond `tol` px.
    fn meets(&self, o: &Rect, tol: f64) -> bool {
        self.x0 + tol < o.x1 && o.x0 + tol < self.x1 && self.y0 + tol < o.y1 && o.y0 + tol < self.y1
    }
    fn contains(&self, x: f64, y: f64) -> bool {
        (self.x0..=self.x1).contains(&x) && (self.y0..=self.y1).contains(&y)
    }
}

/// Where a text sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// In a legend group.
    Legend,
    /// Anchored inside a data region (labels on the data).
    OnData,
    /// Anchored outside every data region.
    Outside,
}

/// One `<text>`.
#[derive(Debug, Clone, PartialEq)]
pub struct TextBox {
    pub text: String,
    pub class: String,
    pub role: Role,
    pub rect: Rect,
}

/// What [`check_layout`] found.
#[derive(Debug, Clone)]
pub struct Layout {
    pub texts: Vec<TextBox>,
    /// The plot areas.
    pub data: Vec<Rect>,
    /// The legend boxes.
    pub legends: Vec<Rect>,
}

impl Layout {
    /// The texts of class `class`.
    pub fn of_class(&self, class: &str) -> Vec<&TextBox> {
        self.texts.iter().filter(|t| t.class == class).collect()
    }
    /// Whether some text is exactly `text`.
    pub fn has_text(&self, text: &str) -> bool {
        self.texts.iter().any(|t| t.text == text)
    }
}

fn rect_of(n: roxmltree::Node<'_, '_>) -> Rect {
    let (x, y) = (num(n, "x"), num(n, "y"));
    Rect {
        x0: x,
        y0: y,
        x1: x + num(n, "width"),
        y1: y + num(n, "height"),
    }
}

fn in_legend(n: roxmltree::Node<'_, '_>) -> bool {
    n.ancestors()
        .any(|a| a.attribute("class") == Some("legend"))
}

/// The box of a `<text>` by the width model (module docs, `crate::text_boxes`).
fn text_rect(t: roxmltree::Node<'_, '_>, text: &str) -> Rect {
    let [x0, y0, x1, y1] = text_box(t, text);
    Rect { x0, y0, x1, y1 }
}

/// Check the layout of a rendered plot (module docs); panics naming what is wrong.
pub fn check_layout(svg: &str) -> Layout {
    let doc = roxmltree::Document::parse(svg).expect("SVG is XML");
    let root = doc.root_element();
    let (width, height) = (num(root, "width"), num(root, "height"));
    // data regions: the clip paths' rectangles and the frames (class, or the old unfilled
    // stroked rectangles outside legends)
    let mut data: Vec<Rect> = doc
        .descendants()
        .filter(|n| n.has_tag_name("clipPath"))
        .flat_map(|c| c.children().filter(|n| n.has_tag_name("rect")))
        .map(rect_of)
        .collect();
    data.extend(
        doc.descendants()
            .filter(|n| n.has_tag_name("rect") && !in_legend(*n))
            .filter(|n| {
                n.attribute("class") == Some("frame")
                    || (n.attribute("fill") == Some("none") && n.attribute("stroke").is_some())
            })
            .map(rect_of),
    );
    assert!(!data.is_empty(), "no plot area found");
    // every curve through a clip path (a label's leader line, in a group of class
    // `…labels`, joins the frame to its text outside it: not data)
    for p in doc.descendants().filter(|n| n.has_tag_name("path")) {
        let leader = p.ancestors().any(|a| {
            a.attribute("class")
                .is_some_and(|c| c.ends_with("labels") || c == "leaders")
        });
        assert!(
            in_legend(p) || leader || p.ancestors().any(|a| a.attribute("clip-path").is_some()),
            "a path drawn outside the clip paths: {:?} in {:?}",
            p.attribute("class"),
            p.parent_element().and_then(|e| e.attribute("class"))
        );
    }
    let mut texts = Vec::new();
    for t in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let text = text_of(t);
        if text.trim().is_empty() {
            continue;
        }
        let rect = text_rect(t, &text);
        let (ax, ay) = (num(t, "x"), num(t, "y"));
        let framing = matches!(
            t.attribute("class"),
            Some("title" | "subtitle" | "banner" | "heading" | "axis-label")
        );
        let role = if in_legend(t) {
            Role::Legend
        } else if !framing
            && t.attribute("transform").is_none()
            && data.iter().any(|d| d.contains(ax, ay))
        {
            Role::OnData
        } else {
            Role::Outside
        };
        texts.push(TextBox {
            text,
            class: t.attribute("class").unwrap_or("").to_owned(),
            role,
            rect,
        });
    }
    for b in &texts {
        let r = b.rect;
        assert!(
            r.x0 >= -0.01 && r.y0 >= -0.01 && r.x1 <= width + 0.01 && r.y1 <= height + 0.01,
            "{b:?} leaves the {width} × {height} canvas"
        );
    }
    for (i, a) in texts.iter().enumerate() {
        for b in &texts[i + 1..] {
            assert!(
                !a.rect.meets(&b.rect, 0.0),
                "text boxes overlap:\n  {a:?}\n  {b:?}"
            );
        }
    }
    for b in texts.iter().filter(|b| b.role != Role::OnData) {
        for d in &data {
            assert!(
                !b.rect.meets(d, 0.5),
                "{b:?} reaches into the plot area {d:?}"
            );
        }
    }
    // units on every axis title (lines of a wrapped one joined)
    for t in axis_titles(&doc) {
        assert!(has_units(&t), "no units on the axis title {t:?}");
    }
    // legends: their boxes off the data and right of the plot areas beside them
    let mut legends = Vec::new();
    for g in doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("legend"))
    {
        let boxes: Vec<Rect> = g
            .descendants()
            .filter(|n| n.has_tag_name("rect"))
            .map(rect_of)
            .collect();
        let mut lr = boxes.first().copied().unwrap_or(Rect {
            x0: f64::INFINITY,
            y0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y1: f64::NEG_INFINITY,
        });
        for t in g.descendants().filter(|n| n.has_tag_name("text")) {
            let r = text_rect(t, &text_of(t));
            lr = Rect {
                x0: lr.x0.min(r.x0),
                y0: lr.y0.min(r.y0),
                x1: lr.x1.max(r.x1),
                y1: lr.y1.max(r.y1),
            };
        }
        for d in &data {
            assert!(
                !lr.meets(d, 0.5),
                "the legend {lr:?} covers the plot area {d:?}"
            );
            if lr.y0 < d.y1 && d.y0 < lr.y1 {
                assert!(
                    lr.x0 >= d.x1,
                    "the legend {lr:?} is not right of the plot area {d:?}"
                );
            }
        }
        legends.push(lr);
    }
    Layout {
        texts,
        data,
        legends,
    }
}

/// The axis titles: texts of class `axis-label` and rotated texts; the lines of a wrapped
/// rotated title (same centre `y`, consecutive) joined by a space.
pub fn axis_titles(doc: &roxmltree::Document<'_>) -> Vec<String> {
    let mut out: Vec<(Option<String>, String)> = Vec::new();
    for t in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let rotated = t.attribute("transform").is_some();
        if !(rotated || t.attribute("class") == Some("axis-label")) {
            continue;
        }
        let text: String = t
            .descendants()
            .filter(|n| n.is_text())
            .filter_map(|n| n.text())
            .collect();
        let key = rotated.then(|| t.attribute("y").unwrap_or("").to_owned());
        match out.last_mut() {
            Some((k, s)) if key.is_some() && *k == key => {
                s.push(' ');
                s.push_str(&text);
            }
            _ => out.push((key, text)),
        }
    }
    out.into_iter().map(|(_, s)| s).collect()
}

/// Whether an axis title states its units: a level says its reference (`dB re …`), any
/// other title ends in `, <unit>`.
pub fn has_units(title: &str) -> bool {
    const UNITS: [&str; 13] = [
        "Hz", "s", "mm", "m", "m/s", "m/s²", "N", "rad", "rpm", "%", "kg", "g", "dB re",
    ];
    if title.contains("dB") {
        return title.contains("dB re ");
    }
    title
        .rsplit_once(", ")
        .is_some_and(|(_, unit)| UNITS.contains(&unit))
}

/// Run `rheodyn args…` in `w` (the args write the SVG `svg`), check the plot's layout;
/// returns (stdout, the document, its layout).
pub fn plot_of(w: &Work, args: &[&str], svg: &str) -> (String, String, Layout) {
    let out = w.ok(args);
    let doc = w.read(svg);
    let layout = check_layout(&doc);
    (out, doc, layout)
}
