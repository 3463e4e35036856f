//! The extrapolated scheme ([`crate::settings::Scheme::Extrapolated`]): Newmark's rule run in
//! lockstep at `h, h/2, …, h/2^L` and combined by Richardson extrapolation over the exponents
//! of its error expansion.
//!
//! # The error expansion
//!
//! Newmark's average-acceleration rule is the trapezoidal rule of the first-order system; on
//! an ODE with a smooth solution its global error has the expansion `c₂h² + c₄h⁴ + …` (the
//! rule is symmetric: only even powers). The memory integral `∫₀ᵗ R(t−τ) y(τ) dτ` is
//! integrated by product integration: the kernel exactly, against the piecewise-linear
//! interpolant of `y` ([`crate::kernel::weights`]). Its error is `∫ R(t−τ) (y − I_h y)(τ) dτ`;
//! on each step `y − I_h y = ½ y''(τ_i) (τ − τ_i)(τ − τ_{i+1}) + O(h³)`. Away from the weak
//! singularity at `τ = t` the sum over the steps is a Riemann sum of a smooth integrand: `h²`
//! and even powers. For the term `A e^{−βs} s^{α−1}` the steps near `τ = t` contribute
//! `h^{α+1} Σ_k ∫_k^{k+1} σ^{α−1} (σ−k)(σ−k−1) dσ · h² y''(t)/2` minus the Riemann sum's
//! share of the same steps; the difference converges (its terms decay like `k^{α−3}`) and
//! leaves a term `h^{2+α}` (the generalised Euler–Maclaurin, or Navot, expansion of a product
//! rule with an algebraic endpoint singularity). So the global error of a start from rest
//! under a smooth load is
//!
//! `e(h) = c₂ h² + Σ_j c_{2+α_j} h^{2+α_j} + c₄ h⁴ + …`
//!
//! over the distinct fractional exponents `α_j < 1` of the case's kernels (`α = 1` is the
//! smooth exponential kernel: no extra term). Plain Richardson on `h²` alone leaves
//! `h^{2+α}`: order 2.05 at α = 0.05 — it does not suffice, as the issue said. Eliminating
//! `h²` and every `h^{2+α_j}` leaves `h⁴`: observed order 4.0 on the exact inverse-Laplace
//! solutions for α = 0.05, 0.1, 0.3, 0.7 and 1 (`tests/it/time_domain.rs`,
//! `extrapolated_*`).
//!
//! # The combination
//!
//! With the exponents `p_1 = 2 < p_2 < … < p_L` and the runs `Y_i` at `h/2^i` (`i = 0…L`),
//! `Y = Σ_i w_i Y_i` with `Σ w_i = 1` and `Σ_i w_i 2^{−i p_k} = 0` for every k (a Vandermonde
//! system in `2^{−i p}`, solved once). Every written channel — displacements, velocities,
//! accelerations, observed points, support forces with their memory integrals, strokes — is
//! linear in the state, so the combination of the rows is the combination of the channels:
//! all at the same order. The levels are synchronised at the coarse steps (`t = n h`
//! exactly: `2^i n · h/2^i` rounds as `n h`), where rows and the run-up evaluation's signals
//! are formed. The cost is `Σ 2^i` coarse steps (7 for one fractional exponent).
//!
//! # Where it stops holding
//!
//! * Fractional exponents closer than [`MERGE_BELOW`] are merged (their mean eliminates both
//!   to within their difference; two nearly equal columns would make the weights explode).
//!   At most [`MAX_FRACTIONAL`] fractional exponents are eliminated, the smallest ones; the
//!   next `h^{2+α}` then limits the order to `2 + α`.
//! * The expansion needs a solution smooth to fourth order. A start from rest under a load
//!   that is smooth for `t > 0` has one even when the load jumps at `t = 0`: the solution
//!   starts as `f(0) t²/2m` and the memory integral of that adds `t^{4+α}` terms only (the
//!   step response is order 4.0, `extrapolated_step_response_order`). An initial
//!   displacement `q_0` would not: `∫R q_0 ~ t^α` puts `t^{2+α}` into the solution itself,
//!   a local error near `t = 0` that no uniform-step combination removes (the order falls to
//!   `2 + α`). rheodyn starts every run at rest, so this would apply only to a prescribed
//!   displacement that jumps. Corners of the speed programme (the end of a ramp) make the
//!   load's second derivative jump; the expansion then holds on each side of the corner, and
//!   what a corner costs is measured only through the run-up verdict (`tests/it/verdict.rs`).
//! * Each level must resolve what the load excites; the coarse level's step check
//!   ([`super::step_check`]) applies as for Newmark. The combination amplifies nothing
//!   (`Σ|w_i|` is printed in the run's attributes as `extrapolation_gain`), so round-off
//!   stays at `Σ|w_i|` times that of one run.

use nalgebra::{DMatrix, DVector};

use crate::model::Model;

/// Fractional exponents closer than this are merged into their mean.
pub const MERGE_BELOW: f64 = 0.04;
/// The most fractional exponents eliminated (levels = 2 + this at most).
pub const MAX_FRACTIONAL: usize = 2;

/// The exponents and weights of the extrapolation of one model.
#[derive(Debug, Clone, PartialEq)]
pub struct Extrapolation {
    exponents: Vec<f64>,
    weights: Vec<f64>,
    order: f64,
}

impl Extrapolation {
    /// The combination that eliminates `h²` and the model's fractional exponents (module docs).
    pub fn for_model(model: &Model) -> Extrapolation {
        let alphas = model
            .hereditary()
            .iter()
            .flat_map(|h| h.kernel.terms().iter().map(|t| t.alpha));
        let (p, order) = exponents_of(alphas);
        Extrapolation {
            order,
            ..Extrapolation::with_exponents(&p)
        }
    }

    /// The combination eliminating `h^{p}` for every `p` of `exponents` (distinct, ascending
    /// after sorting): levels `h/2^i`, `i = 0 … exponents.len()`.
    pub fn with_exponents(exponents: &[f64]) -> Extrapolation {
        let mut p = exponents.to_vec();
        p.sort_by(f64::total_cmp);
        let n = p.len() + 1;
        let a = DMatrix::from_fn(n, n, |r, c| {
            if r == 0 {
                1.0
            } else {
                (2f64).powf(-(c as f64) * p[r - 1])
            }
        });
        let mut b = DVector::zeros(n);
        b[0] = 1.0;
        let w = a
            .lu()
            .solve(&b)
            .expect("distinct exponents give a regular Vandermonde system");
        Extrapolation {
            exponents: p,
            weights: w.iter().copied().collect(),
            order: 4.0,
        }
    }

    /// The eliminated exponents, ascending.
    pub fn exponents(&self) -> &[f64] {
        &self.exponents
    }
    /// The weight of each level, coarsest first.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// Number of levels (the coarse run included).
    pub fn levels(&self) -> usize {
        self.weights.len()
    }
    /// Steps of all levels per coarse step, `Σ 2^i`.
    pub fn cost(&self) -> usize {
        (1usize << self.levels()) - 1
    }
    /// `Σ |w_i|`: the factor by which the combination can amplify a level's own error or
    /// round-off.
    pub fn gain(&self) -> f64 {
        self.weights.iter().map(|w| w.abs()).sum()
    }
    /// The factor of an error term `c h^p` after the combination: `Σ_i w_i 2^{−i p}` (zero
    /// for the eliminated exponents, about 0.05 for `h⁴`).
    pub fn residual_factor(&self, p: f64) -> f64 {
        self.weights
            .iter()
            .enumerate()
            .map(|(i, w)| w * (2f64).powf(-(i as f64) * p))
            .sum()
    }
    /// The order the combination leaves: 4, or `2 + α` of the first fractional exponent not
    /// eliminated.
    pub fn order(&self) -> f64 {
        self.order
    }
}

/// `2` and `2 + α` of every distinct fractional exponent (merged and capped, module docs),
/// and the order left.
fn exponents_of(alphas: impl Iterator<Item = f64>) -> (Vec<f64>, f64) {
    let mut a: Vec<f64> = alphas.filter(|&x| x < 1.0).collect();
    a.sort_by(f64::total_cmp);
    let mut groups: Vec<Vec<f64>> = Vec::new();
    for x in a {
        match groups.last_mut() {
            Some(g) if x - g[0] < MERGE_BELOW => g.push(x),
            _ => groups.push(vec![x]),
        }
    }
    let mut p = vec![2.0];
    p.extend(
        groups
            .iter()
            .take(MAX_FRACTIONAL)
            .map(|g| 2.0 + g.iter().sum::<f64>() / g.len() as f64),
    );
    let order = groups.get(MAX_FRACTIONAL).map_or(4.0, |g| 2.0 + g[0]);
    (p, order)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_weights_sum_to_one_and_cancel_every_exponent() {
        for p in [
            vec![2.0],
            vec![2.0, 2.05],
            vec![2.0, 2.3],
            vec![2.0, 2.1, 2.7],
        ] {
            let e = Extrapolation::with_exponents(&p);
            assert_eq!(e.levels(), p.len() + 1);
            let sum: f64 = e.weights().iter().sum();
            assert!((sum - 1.0).abs() < 1e-12, "{p:?}: Σw = {sum}");
            for &pk in &p {
                assert!(e.residual_factor(pk).abs() < 1e-12, "{p:?}: h^{pk} left");
            }
            assert!(e.residual_factor(4.0).abs() > 1e-3, "h⁴ is not eliminated");
        }
        // one exponent: the classical (4 Y_{h/2} − Y_h)/3
        let w = Extrapolation::with_exponents(&[2.0]).weights().to_vec();
        assert!((w[0] + 1.0 / 3.0).abs() < 1e-15 && (w[1] - 4.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn close_fractional_exponents_merge_and_too_many_are_capped() {
        let (p, order) = exponents_of([0.3, 1.0, 0.32, 0.3].into_iter());
        assert_eq!(p.len(), 2);
        assert!((p[1] - (2.0 + 0.92 / 3.0)).abs() < 1e-12);
        assert_eq!(order, 4.0);
        let (p, order) = exponents_of([0.1, 0.5, 0.8].into_iter());
        assert_eq!(p, vec![2.0, 2.1, 2.5]);
        assert!((order - 2.8).abs() < 1e-12);
        let (p, _) = exponents_of([1.0].into_iter());
        assert_eq!(p, vec![2.0]);
        // exponents exactly MERGE_BELOW apart (0.08 − 0.04 is 0.04 to the bit) are not
        // "closer than" it: two exponents, not their mean
        assert_eq!(0.08 - 0.04, MERGE_BELOW);
        let (p, _) = exponents_of([0.04, 0.08].into_iter());
        assert_eq!(p, vec![2.0, 2.04, 2.08]);
    }

    /// The combination's figures against the polynomial they are the coefficients of:
    /// `Σ_i w_i z^i = Π_k (z − z_k)/(1 − z_k)` with `z_k = 2^{−p_k}` (it is 1 at z = 1 and
    /// vanishes at every eliminated exponent), so for `p = (2, 2.3)`, with
    /// `D = (1 − z_1)(1 − z_2)`: `w = (z_1 z_2, −(z_1 + z_2), 1)/D`, the residual of `h⁴`
    /// is `(2^{−4} − z_1)(2^{−4} − z_2)/D` and the gain `Σ|w_i|`; three levels cost
    /// `1 + 2 + 4 = 7` coarse steps; the exponents come back sorted.
    #[test]
    fn the_weights_are_the_coefficients_of_the_polynomial_vanishing_at_the_exponents() {
        let e = Extrapolation::with_exponents(&[2.3, 2.0]);
        assert_eq!(e.exponents(), &[2.0, 2.3]);
        assert_eq!((e.levels(), e.cost()), (3, 7));
        assert_eq!(Extrapolation::with_exponents(&[2.0]).cost(), 3);
        let (z1, z2) = ((2f64).powf(-2.0), (2f64).powf(-2.3));
        let d = (1.0 - z1) * (1.0 - z2);
        let w = [z1 * z2 / d, -(z1 + z2) / d, 1.0 / d];
        for (got, want) in e.weights().iter().zip(&w) {
            assert!((got - want).abs() < 1e-14, "weight {got} against {want}");
        }
        assert_eq!(e.weights().len(), 3);
        let gain: f64 = w.iter().map(|x| x.abs()).sum();
        assert!(
            (e.gain() - gain).abs() < 1e-14,
            "gain {} against {gain}",
            e.gain()
        );
        let z = 1.0 / 16.0;
        let residual = (z - z1) * (z - z2) / d;
        assert!((e.residual_factor(4.0) - residual).abs() < 1e-15);
        assert_eq!(e.order(), 4.0);
    }

    /// [`Extrapolation::for_model`] on the three-term spring of `cases/sdof_multi_term.toml`
    /// (α = 0.1, 0.5 and 1): eliminates `h²`, `h^{2.1}`, `h^{2.5}` in four levels and leaves
    /// order 4; with the exponential term made fractional (α = 0.8, a third fractional
    /// exponent past [`MAX_FRACTIONAL`]) the same exponents and levels, and order 2.8.
    #[test]
    fn a_models_kernels_give_the_exponents_and_the_order_left() {
        use crate::model::{Case, Model};
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/sdof_multi_term.toml");
        let text = std::fs::read_to_string(&path).expect("case");
        for (text, order) in [
            (text.clone(), 4.0),
            (text.replace("alpha = 1.0", "alpha = 0.8"), 2.8),
        ] {
            let case = Case::parse(&path, &text).expect("case");
            let e = Extrapolation::for_model(&Model::build(&case).expect("model"));
            assert_eq!(e.exponents().len(), 3);
            for (got, want) in e.exponents().iter().zip([2.0, 2.1, 2.5]) {
                assert!((got - want).abs() < 1e-12, "exponent {got} against {want}");
            }
            assert_eq!(e.levels(), 4);
            assert!((e.order() - order).abs() < 1e-12, "order {}", e.order());
        }
    }
}
