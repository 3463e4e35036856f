//! The arrow factorisation against the dense matrices and LU solves it replaces.

use super::*;
use crate::frequency::dynamic::{dynamic_stiffness_at, dynamic_stiffness_derivative_at};
use crate::model::Case;

/// The paper machine with `extra` more absorbers, spread over the body on oblique axes,
/// every third a two-stage chain, some viscous; `elastic` absorbers have no material.
pub(crate) fn many_absorbers(extra: usize, elastic: bool) -> Model {
    let mut t = std::fs::read_to_string("cases/paper_machine.toml").expect("paper case");
    for i in 0..extra {
        let a = i as f64;
        let (mass, tuned) = if i % 3 == 2 {
            (
                format!("[{:.3}, {:.3}]", 0.1 + 0.01 * a, 0.05 + 0.003 * a),
                format!("[{:.3}, {:.3}]", 40.0 + 0.37 * a, 55.0 + 0.5 * a),
            )
        } else {
            (
                format!("[{:.3}]", 0.1 + 0.01 * a),
                format!("[{:.3}]", 40.0 + 0.37 * a),
            )
        };
        let damping = if i % 3 == 2 {
            format!("[{:.3}, 0.0]", 0.5)
        } else if i % 4 == 0 {
            "[0.3]".to_string()
        } else {
            "[0.0]".to_string()
        };
        t += &format!(
            "[[absorber]]\nname = \"X{i}\"\nat = [{:.3}, {:.3}, {:.3}]\naxis = [1.0, {:.3}, {:.3}]\nmass = {mass}\ntuned_hz = {tuned}\ndamping = {damping}\n{}\n",
            -0.25 + 0.05 * (a * 0.7).sin(),
            0.2 * (a * 1.3).cos(),
            0.35 * (a * 0.9).sin(),
            0.3 * (a * 0.5).sin(),
            0.2 * (a * 0.8).cos(),
            if elastic { "" } else { "material = \"absorber\"" },
        );
    }
    let case = Case::parse(std::path::Path::new("many.toml"), &t).expect("generated case");
    Model::build(&case).expect("model")
}

/// Deterministic pseudo-random complex numbers in the unit square.
fn noise(seed: u64, n: usize) -> DVector<C64> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    DVector::from_fn(n, |_, _| C64::new(next(), next()))
}

fn rel(a: &DVector<C64>, b: &DVector<C64>) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn the_blocks_are_the_dense_dynamic_stiffness_and_its_derivative() {
    let model = many_absorbers(30, false);
    let a = ArrowModel::new(&model).expect("arrow shaped");
    assert_eq!(a.pattern.nb, 6);
    assert_eq!(
        a.pattern.chains.iter().map(|c| c.1).sum::<usize>() + 6,
        model.dim()
    );
    let mut b = Blocks::zeros(&a.pattern);
    let n = model.dim();
    for (t, w) in [(1.0, C64::new(300.0, -2.0)), (0.37, C64::new(120.0, 0.5))] {
        let mut d = DMatrix::zeros(n, n);
        dynamic_stiffness_at(&model, t, w, &mut d);
        a.dynamic_at(&model, t, w, &mut b);
        assert!((b.to_dense(&a.pattern) - &d).norm() <= 1e-14 * d.norm());
        let x = noise(3, n);
        assert!(rel(&b.mul(&a.pattern, &x), &(&d * &x)) <= 1e-14);
        let col = d.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
        assert!((b.max_column_norm(&a.pattern) - col).abs() <= 1e-14 * col);
        dynamic_stiffness_derivative_at(&model, t, w, &mut d);
        a.derivative_at(&model, t, w, &mut b);
        assert!((b.to_dense(&a.pattern) - &d).norm() <= 1e-14 * d.norm());
    }
}

#[test]
fn the_arrow_solve_equals_the_dense_lu() {
    for (extra, elastic) in [(0, false), (20, false), (75, true), (150, false)] {
        let model = many_absorbers(extra, elastic);
        let a = ArrowModel::new(&model).expect("arrow shaped");
        let n = model.dim();
        let mut b = Blocks::zeros(&a.pattern);
        for (k, w) in [
            C64::new(2.0 * std::f64::consts::PI * 18.0, 0.0),
            C64::new(2.0 * std::f64::consts::PI * 50.0, 0.0),
            C64::new(2.0 * std::f64::consts::PI * 47.3, -1.5),
        ]
        .into_iter()
        .enumerate()
        {
            let d = crate::frequency::dynamic_stiffness(&model, w);
            a.dynamic_at(&model, 1.0, w, &mut b);
            let f = noise(k as u64 + 7 * extra as u64, n);
            let reference = d.clone().lu().solve(&f).expect("regular");
            let x = solve(&a.pattern, &b, &f).expect("regular");
            let e = rel(&x, &reference);
            assert!(e <= 1e-10, "{extra} absorbers at {w}: {e:e}");
            // and it solves the system to round-off
            assert!((&d * &x - &f).norm() <= 1e-12 * (d.norm() * x.norm()));
        }
    }
}

#[test]
fn the_bordered_solve_equals_the_dense_lu_of_the_bordered_matrix() {
    let model = many_absorbers(60, false);
    let a = ArrowModel::new(&model).expect("arrow shaped");
    let n = model.dim();
    let w = C64::new(2.0 * std::f64::consts::PI * 49.0, -0.7);
    let mut b = Blocks::zeros(&a.pattern);
    a.dynamic_at(&model, 1.0, w, &mut b);
    let d = b.to_dense(&a.pattern);
    for p in [1usize, 3] {
        let cols: Vec<DVector<C64>> = (0..p)
            .map(|k| noise(10 + k as u64, n) * C64::new(1e5, 0.0))
            .collect();
        let rows: Vec<DVector<C64>> = (0..p).map(|k| noise(20 + k as u64, n)).collect();
        let corner = DMatrix::from_fn(p, p, |r, c| C64::new((r + 2 * c) as f64, 0.0));
        let mut j = DMatrix::<C64>::zeros(n + p, n + p);
        j.view_mut((0, 0), (n, n)).copy_from(&d);
        for k in 0..p {
            for i in 0..n {
                j[(i, n + k)] = cols[k][i];
                j[(n + k, i)] = rows[k][i];
            }
        }
        j.view_mut((n, n), (p, p)).copy_from(&corner);
        let rhs = noise(30, n + p);
        let reference = j.lu().solve(&rhs).expect("regular");
        let x = solve_bordered(&a.pattern, &b, &cols, &rows, &corner, &rhs).expect("regular");
        let e = rel(&x, &reference);
        assert!(e <= 1e-10, "p = {p}: {e:e}");
    }
}

#[test]
fn an_absorber_at_its_own_fixed_base_resonance_stays_in_the_hub() {
    // elastic, undamped absorbers: D_cc = k − ω²m vanishes at ω² = k/m, where a plain
    // elimination divides by (nearly) zero; the chain is kept in the hub instead
    let model = many_absorbers(12, true);
    let a = ArrowModel::new(&model).expect("arrow shaped");
    let n = model.dim();
    let (first, len) = a.pattern.chains[5];
    assert_eq!(len, 1);
    let w = C64::new(
        (model.stiffness[(first, first)] / model.mass[(first, first)]).sqrt(),
        0.0,
    );
    let mut b = Blocks::zeros(&a.pattern);
    a.dynamic_at(&model, 1.0, w, &mut b);
    assert!(b.cc[5][(0, 0)].norm() <= 1e-9 * model.stiffness[(first, first)]);
    let d = b.to_dense(&a.pattern);
    let f = noise(5, n);
    let reference = d.lu().solve(&f).expect("regular");
    let x = solve(&a.pattern, &b, &f).expect("regular");
    assert!(rel(&x, &reference) <= 1e-10, "{:e}", rel(&x, &reference));
}
