//! What a mode is, in the engineer's words: the share of its kinetic energy carried by each
//! coordinate (body translations and rotations, absorber masses), and its normalised shape.
//!
//! For a complex shape `v` the kinetic-energy fraction of coordinate i is
//! `p_i = Re(v̄_i (M v)_i) / Re(vᴴ M v)`; the fractions sum to 1 (a coordinate coupled through
//! an off-diagonal mass term may have a small negative share). A mode is named by its largest
//! shares, e.g. `x 62 % + A1.1 20 %`: the largest, then the next ones of at least 5 %, four at
//! most; a coordinate moving in antiphase to the largest is marked `−` (`A1.1 25 % − A2.1 25 %`),
//! so that modes of equal shares (identical absorbers) are told apart by their pattern; and
//! when no body coordinate is named, the largest body share follows in brackets
//! (`[body: ry 0.4 %]`, or `[body at rest]` below a share of 1e−9), which says how the
//! absorbers' motion reaches the body.

use nalgebra::DVector;
use num_complex::Complex64;

use super::modes::ComplexMode;
use crate::model::{Coordinate, Model};

/// The smallest share named after the largest one.
pub const NAMED_SHARE: f64 = 0.05;

/// Kinetic-energy fraction of every coordinate of a shape.
pub fn energy_fractions(model: &Model, shape: &DVector<Complex64>) -> Vec<f64> {
    // `M v` in one pass over the real mass matrix, column by column (no complex copy of `M`:
    // at 1000 absorbers that copy and its product were a third of `check`)
    let mut mv = vec![Complex64::new(0.0, 0.0); model.dim()];
    for (column, &vj) in model.mass.column_iter().zip(shape.iter()) {
        if vj == Complex64::new(0.0, 0.0) {
            continue;
        }
        for (o, &mij) in mv.iter_mut().zip(column.iter()) {
            *o += vj * mij;
        }
    }
    let parts: Vec<f64> = (0..model.dim())
        .map(|i| (shape[i].conj() * mv[i]).re)
        .collect();
    let total: f64 = parts.iter().sum();
    if total > 0.0 {
        parts.iter().map(|p| p / total).collect()
    } else {
        vec![0.0; parts.len()]
    }
}

/// `(coordinate, share)` of a shape's largest kinetic-energy shares, largest first: the
/// largest, then those ≥ [`NAMED_SHARE`], four at most.
pub fn largest_shares(model: &Model, shape: &DVector<Complex64>) -> Vec<(usize, f64)> {
    largest_of(&energy_fractions(model, shape))
}

/// [`largest_shares`] of the fractions `p`.
fn largest_of(p: &[f64]) -> Vec<(usize, f64)> {
    // largest first; shares equal to 1e−9 (identical absorbers) in coordinate order, so that
    // the name of a mode does not depend on round-off
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by_key(|&i| (-(p[i] * 1e9).round() as i64, i));
    order
        .into_iter()
        .enumerate()
        .take_while(|&(k, i)| k == 0 || p[i] >= NAMED_SHARE)
        .take(4)
        .map(|(_, i)| (i, p[i]))
        .collect()
}

/// The mode's name by its largest shares: `x 62 % + A1.1 20 %`.
pub fn mode_label(model: &Model, mode: &ComplexMode) -> String {
    shape_label(model, &mode.shape)
}

/// The name of a shape by its largest shares (see the module documentation).
pub fn shape_label(model: &Model, shape: &DVector<Complex64>) -> String {
    let p = energy_fractions(model, shape);
    let shares = largest_of(&p);
    let Some(&(lead, _)) = shares.first() else {
        return String::new();
    };
    let mut s = String::new();
    for (k, &(i, share)) in shares.iter().enumerate() {
        // antiphase to the leading coordinate: Re(v_i v̄_lead) < 0
        let anti = (shape[i] * shape[lead].conj()).re < 0.0;
        if k > 0 {
            s.push_str(if anti { " − " } else { " + " });
        }
        s.push_str(&format!("{} {}", model.names[i], percent(share)));
    }
    let body = |i: usize| matches!(model.coordinates[i], Coordinate::Body(_));
    if !shares.iter().any(|&(i, _)| body(i)) {
        if let Some(b) = (0..p.len())
            .filter(|&i| body(i))
            .max_by(|&a, &b| p[a].total_cmp(&p[b]))
        {
            // below 1e−9 the body's share is round-off: the body does not move
            if p[b] < 1e-9 {
                s.push_str(" [body at rest]");
            } else {
                s.push_str(&format!(" [body: {} {}]", model.names[b], percent(p[b])));
            }
        }
    }
    s
}

/// A share as a percentage with sensible precision (`62 %`, `0.4 %`, `3e-5 %`).
fn percent(share: f64) -> String {
    let pct = 100.0 * share;
    if pct.abs() >= 1.0 {
        format!("{pct:.0} %")
    } else {
        format!("{} %", crate::output::number::sig(pct, 1))
    }
}

/// Parts of a normalised shape below this are round-off (see [`normalised_shape`]).
pub const SHAPE_ROUNDOFF: f64 = 1e-12;

fn clean(z: Complex64) -> Complex64 {
    let c = |x: f64| if x.abs() < SHAPE_ROUNDOFF { 0.0 } else { x };
    Complex64::new(c(z.re), c(z.im))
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
/// (m), in that order. Real and imaginary parts below [`SHAPE_ROUNDOFF`] are round-off of the
/// eigensolution (a coordinate the mode does not move, e.g. by symmetry) and are written as 0.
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
            value: clean(v[i] / scale),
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
                value: clean(d / scale),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Case;

    /// The paper machine with a full inertia matrix and an offset centre of mass, so that the
    /// mass matrix couples translations and rotations (off-diagonal terms).
    fn coupled_model() -> Model {
        let path = std::path::Path::new("cases/paper_machine.toml");
        let text = std::fs::read_to_string(path).expect("the shipped case");
        let plain = "inertia = [26.0, 26.0, 14.6]";
        assert!(text.contains(plain));
        let text = text.replace(
            plain,
            "inertia = [[26.0, 0.5, -0.2], [0.5, 26.0, 0.1], [-0.2, 0.1, 14.6]]\n\
             centre_of_mass = [0.1, 0.0, -0.02]",
        );
        Model::build(&Case::parse(path, &text).expect("case")).expect("model")
    }

    /// `p_i = Re(v̄_i Σ_j M_ij v_j) / Σ_k Re(v̄_k Σ_j M_kj v_j)`, entry by entry.
    fn fractions_by_entries(model: &Model, v: &DVector<Complex64>) -> Vec<f64> {
        let n = model.dim();
        let part = |i: usize| {
            let mut s = Complex64::new(0.0, 0.0);
            for j in 0..n {
                s += Complex64::new(model.mass[(i, j)], 0.0) * v[j];
            }
            (v[i].conj() * s).re
        };
        let parts: Vec<f64> = (0..n).map(part).collect();
        let total: f64 = parts.iter().sum();
        parts.iter().map(|p| p / total).collect()
    }

    #[test]
    fn energy_fractions_are_the_entrywise_shares_and_sum_to_one() {
        let model = coupled_model();
        let n = model.dim();
        assert!(
            (0..n).any(|i| (0..n).any(|j| i != j && model.mass[(i, j)] != 0.0)),
            "the test needs a coupled mass matrix"
        );
        // complex shapes with some coordinates at rest (the columns the product skips)
        for seed in 0..4u32 {
            let v = DVector::from_fn(n, |i, _| {
                let k = (i as u32 * 7 + seed * 13) % 11;
                if k.is_multiple_of(4) {
                    Complex64::new(0.0, 0.0)
                } else {
                    Complex64::new(k as f64 - 5.0, (k * k) as f64 / 7.0 - 3.0)
                }
            });
            let p = energy_fractions(&model, &v);
            let r = fractions_by_entries(&model, &v);
            for (a, b) in p.iter().zip(&r) {
                assert!((a - b).abs() <= 1e-14, "{a} against {b}");
            }
            assert!((p.iter().sum::<f64>() - 1.0).abs() <= 1e-14);
        }
        // a shape moving one absorber mass only (its mass is diagonal): all its energy there
        let a = n - 1;
        let v = DVector::from_fn(n, |i, _| {
            if i == a {
                Complex64::new(0.3, -0.4)
            } else {
                Complex64::new(0.0, 0.0)
            }
        });
        let p = energy_fractions(&model, &v);
        assert_eq!(p[a], 1.0);
        assert!(p.iter().enumerate().all(|(i, &x)| i == a || x == 0.0));
    }
}
