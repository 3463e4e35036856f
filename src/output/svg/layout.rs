//! Text boxes and the placement of the peak labels.
//!
//! Width model (also what the tests check the rendered document against): a character
//! advances 0.6 em (0.65 em bold), which is at or above Helvetica's and Arial's advance for
//! digits, lower-case letters and the usual symbols; a line of text reaches 0.8 em above its
//! baseline and 0.25 em below it.

/// An axis-aligned box in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    pub(crate) x0: f64,
    pub(crate) y0: f64,
    pub(crate) x1: f64,
    pub(crate) y1: f64,
}

impl Rect {
    /// Whether the two boxes share interior (touching edges do not count).
    pub(crate) fn hits(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// Grown by `d` on every side.
    pub(crate) fn grown(&self, d: f64) -> Rect {
        Rect {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }
}

/// Advance of one character, em.
pub(crate) const EM_PER_CHAR: f64 = 0.6;
/// Advance of one bold character, em.
pub(crate) const EM_PER_BOLD_CHAR: f64 = 0.65;
/// Height above the baseline, em.
pub(crate) const ASCENT: f64 = 0.8;
/// Depth below the baseline, em.
pub(crate) const DESCENT: f64 = 0.25;

/// Where text is anchored (SVG `text-anchor`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Anchor {
    Start,
    End,
}

impl Anchor {
    pub(crate) fn svg(self) -> &'static str {
        match self {
            Anchor::Start => "start",
            Anchor::End => "end",
        }
    }
}

/// Width (px) of `text` at `size` px.
pub(crate) fn text_width(text: &str, size: f64, bold: bool) -> f64 {
    let em = if bold { EM_PER_BOLD_CHAR } else { EM_PER_CHAR };
    em * size * text.chars().count() as f64
}

/// The box of `text` at baseline `(x, y)`.
pub(crate) fn text_box(text: &str, x: f64, y: f64, size: f64, anchor: Anchor, bold: bool) -> Rect {
    let w = text_width(text, size, bold);
    let x0 = match anchor {
        Anchor::Start => x,
        Anchor::End => x - w,
    };
    Rect {
        x0,
        y0: y - ASCENT * size,
        x1: x0 + w,
        y1: y + DESCENT * size,
    }
}

/// A label to place near the marker at `(px, py)`: the baseline and anchor chosen.
pub(crate) struct Placed {
    pub(crate) x: f64,
    pub(crate) y: f64,
    pub(crate) anchor: Anchor,
    pub(crate) rect: Rect,
}

/// Place a `size`-px bold label for the marker at `(px, py)` inside `frame`, clear of
/// `obstacles` (other labels, markers, fixed texts) by 2 px: beside the marker, right
/// preferred, at the baseline nearest to just above it; a position where the label would
/// cover a drawn curve vertex costs as much as 400 px of distance, so labels go to clear
/// space when there is any. `None` when no position inside the frame is clear of the
/// obstacles.
pub(crate) fn place_label(
    text: &str,
    size: f64,
    (px, py): (f64, f64),
    frame: Rect,
    obstacles: &[Rect],
    drawn: &[(f64, f64)],
) -> Option<Placed> {
    let w = text_width(text, size, true);
    let preferred = py - 7.0;
    let mut best: Option<(f64, Placed)> = None;
    for (anchor, x, side_cost) in [(Anchor::Start, px + 8.0, 0.0), (Anchor::End, px - 8.0, 6.0)] {
        let (l, r) = match anchor {
            Anchor::Start => (x, x + w),
            _ => (x - w, x),
        };
        if l < frame.x0 + 3.0 || r > frame.x1 - 3.0 {
            continue;
        }
        let column: Vec<f64> = drawn
            .iter()
            .filter(|v| v.0 >= l - 2.0 && v.0 <= r + 2.0)
            .map(|v| v.1)
            .collect();
        let top = frame.y0 + ASCENT * size + 3.0;
        let bottom = frame.y1 - DESCENT * size - 3.0;
        let mut y = top;
        while y <= bottom {
            let rect = text_box(text, x, y, size, anchor, true);
            let clear = !obstacles.iter().any(|o| o.grown(2.0).hits(&rect));
            if clear {
                let covers = column
                    .iter()
                    .any(|&v| v >= rect.y0 - 1.0 && v <= rect.y1 + 1.0);
                let cost = (y - preferred).abs() + side_cost + if covers { 400.0 } else { 0.0 };
                if best.as_ref().is_none_or(|b| cost < b.0) {
                    best = Some((cost, Placed { x, y, anchor, rect }));
                }
            }
            y += 1.0;
        }
    }
    best.map(|b| b.1)
}
