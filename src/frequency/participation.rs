//! What a mode is, in the engineer's words: the share of its kinetic energy carried by each
//! coordinate (body translations and rotations, absorber masses), and its normalised shape.
//!
//! For a complex shape `v` the kinetic-energy fraction of coordinate i is
//! `p_i = Re(v̄_i (M v)_i) / Re(vᴴ M v)`; the fractions sum to 1 (a coordinate coupled through
//! an off-diagonal mass term may have a small negative share). A mode is named by its largest
//! shares, e.g. `x 62 % + A1.1 20 %`: the largest, then the next ones of at least 5 %, three at
//! most.

use nalgebra::DVector;
use num_complex::Complex64;

use super::modes::ComplexMode;
use crate::model::Model;

/// The smallest share named after the largest one.
pub const NAMED_SHARE: f64 = 0.05;

/// Kinetic-energy fraction of every coordinate of a shape.
pub fn energy_fractions(model: &Model, shape: &DVector<Complex64>) -> Vec<f64> {
    let mv = model.mass.map(|x| Complex64::new(x, 0.0)) * shape;
    let parts: Vec<f64> = (0..model.dim()).map(|i| (shape[i].conj() * mv[i]).re).collect();
    let total: f64 = parts.iter().sum();
    if total > 0.0 {
        parts.iter().map(|p| p / total).collect()
    } else {
        vec![0.0; parts.len()]
    }
}

/// `(coordinate, share)` of a shape's largest kinetic-energy shares, largest first: the
/// largest, then those ≥ [`NAMED_SHARE`], three at most.
pub fn largest_shares(model: &Model, shape: &DVector<Complex64>) -> Vec<(usize, f64)> {
    let p = energy_fractions(model, shape);
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| p[b].total_cmp(&p[a]));
    order
        .into_iter()
        .enumerate()
        .take_while(|&(k, i)| k == 0 || p[i] >= NAMED_SHARE)
        .take(3)
        .map(|(_, i)| (i, p[i]))
        .collect()
}

/// The mode's name by its largest shares: `x 62 % + A1.1 20 %`.
pub fn mode_label(model: &Model, mode: &ComplexMode) -> String {
    largest_shares(model, &mode.shape)
        .into_iter()
        .map(|(i, s)| format!("{} {:.0} %", model.names[i], 100.0 * s))
        .collect::<Vec<_>>()
        .join(" + ")
}

/// A named component of a mode shape.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeComponent {
    /// `x`, `rx`, `A1.1` (coordinates) or `paw1.x` (an observed point along an axis).
    pub name: String,
    /// The normalised complex amplitude.
    pub value: Complex64,
}

/// The shape of a mode normalised so that its largest coordinate is `1` (real): every
/// coordinate (body: m and rad; absorber masses: m), then every observed point along x, y, z
/// (m), in that order.
pub fn normalised_shape(model: &Model, mode: &ComplexMode) -> Vec<ShapeComponent> {
    let v = &mode.shape;
    let big = v
        .iter()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap_or(Complex64::new(1.0, 0.0));
    let scale = if big.norm() > 0.0 {
        big
    } else {
        Complex64::new(1.0, 0.0)
    };
    let mut out: Vec<ShapeComponent> = (0..model.dim())
        .map(|i| ShapeComponent {
            name: model.names[i].clone(),
            value: v[i] / scale,
        })
        .collect();
    for o in &model.observers {
        for (ax, axis) in ["x", "y", "z"].iter().enumerate() {
            let mut d = Complex64::new(0.0, 0.0);
            for c in 0..model.dim() {
                d += v[c] * o.map[(ax, c)];
            }
            out.push(ShapeComponent {
                name: format!("{}.{axis}", o.name),
                value: d / scale,
            });
        }
    }
    out
}
