//! Curves: each series decimated per pixel column into polylines (first, minimum, maximum and
//! last point of every column, in their order: the drawn envelope is exact) broken at
//! non-finite points, their SVG path data, and the line widths of coinciding curves.

use super::*;

/// Line width of curve `j` of `n` colours: earlier curves wider (2.4 px down to 1.4 px), so
/// that coinciding curves (symmetric paws or absorbers) all stay visible.
pub(crate) fn line_width(j: usize, n: usize) -> f64 {
    if n > 1 {
        1.4 + (n - 1 - j.min(n - 1)) as f64 / (n - 1) as f64
    } else {
        1.6
    }
}

/// A pixel column's (index, px, py) of first, top-most, bottom-most and last point.
type Bucket = (i64, [(usize, f64, f64); 4]);

/// Decimate one series into polylines (pixel coordinates), broken at non-finite points.
pub(crate) fn polylines(s: &Series, sx: Scale, sy: Scale) -> Vec<Vec<(f64, f64)>> {
    let mut lines = Vec::new();
    let mut line: Vec<(f64, f64)> = Vec::new();
    // Current bucket: pixel column and indices (into the pixel points) of first/min/max/last.
    let mut bucket: Option<Bucket> = None;
    let flush = |bucket: &mut Option<Bucket>, line: &mut Vec<(f64, f64)>| {
        if let Some((_, pts)) = bucket.take() {
            let mut pts = pts.to_vec();
            pts.sort_by_key(|p| p.0);
            pts.dedup_by_key(|p| p.0);
            line.extend(pts.iter().map(|p| (p.1, p.2)));
        }
    };
    for (i, (&x, &y)) in s.x.iter().zip(&s.y).enumerate() {
        if !(x.is_finite() && y.is_finite()) {
            flush(&mut bucket, &mut line);
            if !line.is_empty() {
                lines.push(std::mem::take(&mut line));
            }
            continue;
        }
        let (px, py) = (sx.map(x), sy.map(y));
        let col = px.floor() as i64;
        let p = (i, px, py);
        match &mut bucket {
            Some((c, pts)) if *c == col => {
                // pts = [first, min-y (smallest pixel y = largest value), max, last]
                if py < pts[1].2 {
                    pts[1] = p;
                }
                if py > pts[2].2 {
                    pts[2] = p;
                }
                pts[3] = p;
            }
            _ => {
                flush(&mut bucket, &mut line);
                bucket = Some((col, [p; 4]));
            }
        }
    }
    flush(&mut bucket, &mut line);
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// SVG path data (`M x y L x y …`) of pixel polylines; a lone point becomes a dot-sized
/// segment so that it shows.
pub(crate) fn path_data(lines: &[Vec<(f64, f64)>]) -> String {
    let mut d = String::new();
    for line in lines {
        for (i, (px, py)) in line.iter().enumerate() {
            let _ = write!(d, "{}{px:.1} {py:.1}", if i == 0 { "M" } else { "L" });
        }
        if line.len() == 1 {
            let _ = write!(d, "h0.1");
        }
    }
    d
}
