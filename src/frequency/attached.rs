//! The observed response and `ln|det D(ω)|` of a model whose absorber chains each hang from
//! the body by one attachment: O(chains) a frequency, with the body block alone factorised
//! (the tuning's band maximum evaluates these thousands of times, [`super::tuning`]).
//!
//! In the arrow form of [`super::arrow`], a chain c attached by one element (its first
//! stage's spring and damper at one body point along one axis) couples to the body through
//! rank-one blocks: every matrix X of `K`, `C`, `M`, `K_m` has `X_cb = α_X e₁ uᵀ` and
//! `X_bc = X_cbᵀ` with one body vector u per chain, so
//!
//! `D_cb(ω) = γ_c(ω) e₁ uᵀ`, `γ_c = Σ_X a_X(ω) α_X`, `a = (1, −iω, −ω², −F_m(ω))`,
//!
//! and the Schur complement onto the body is
//! `S(ω) = D_bb − Σ_c σ_c u_c u_cᵀ`, `σ_c = γ_c² (D_cc⁻¹)₁₁`: nb × nb (nb ≤ 6), one scalar a
//! chain. With every load and every observed point on the body (zero on the chains'
//! coordinates), the observed response is `Q_b = S⁻¹ F̂_b` and
//! `ln|det D| = Σ_c ln|det D_cc| + ln|det S|`. Its derivative, for Newton's method on
//! `det D = 0` ([`AttachedModel::log_det_derivative`]), is
//! `Σ_c tr(D_cc⁻¹ D_cc') + tr(S⁻¹ S')`, `S' = D_bb' − Σ_c σ_c' u_c u_cᵀ`,
//! `σ_c' = 2 γ_c γ_c' (D_cc⁻¹)₁₁ − γ_c² (D_cc⁻¹ D_cc' D_cc⁻¹)₁₁`.
//!
//! The elimination of a chain is the arrow solve's (the same pivot and the same growth test,
//! `max|D_bc| · max|D_cc⁻¹ D_cb| ≤ 10³ max|D_bb|`); where a chain fails it (driven at its own
//! fixed-base resonance) the frequency is left to the arrow solve, which keeps that chain in
//! its hub. A model of another shape has no [`AttachedModel`].

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::arrow::{ArrowModel, MAX_GROWTH};
use crate::model::{LoadShape, Model};

type C64 = Complex64;

/// One matrix's part in a chain: `X_cc` (row-major, len ≤ 2) and `α_X`.
#[derive(Debug, Clone, Copy)]
struct Term {
    /// Index of X in [`matrices`].
    x: usize,
    cc: [f64; 4],
    alpha: f64,
}

/// One chain: the matrices that touch it, and its body vector's `u uᵀ`.
#[derive(Debug, Clone)]
struct Chain {
    /// Number of masses (1 or 2).
    len: usize,
    terms: Vec<Term>,
    /// `max_j u_j²`.
    u_max_sq: f64,
}

/// The blocks of a model whose chains hang by one attachment each (module docs).
#[derive(Debug, Clone)]
pub(crate) struct AttachedModel {
    nb: usize,
    /// `X_bb` per matrix X: `K`, `C`, `M`, then every `K_m`.
    bb: Vec<DMatrix<f64>>,
    chains: Vec<Chain>,
    /// `u uᵀ` of every chain, column-major, one after the other (nb² each).
    uu: Vec<f64>,
}

/// The matrices of `model` in the order of the coefficients of [`coefficients`].
fn matrices(model: &Model) -> Vec<&DMatrix<f64>> {
    [&model.stiffness, &model.damping, &model.mass]
        .into_iter()
        .chain(model.hereditary.iter().map(|h| &h.stiffness))
        .collect()
}

/// `a_X(ω)` (or, with `derivative`, `a_X'(ω)`) of `D(ω) = Σ_X a_X X` (module docs).
fn coefficients(model: &Model, w: C64, derivative: bool) -> Vec<C64> {
    let i = C64::i();
    let mut a = if derivative {
        vec![C64::new(0.0, 0.0), -i, -2.0 * w]
    } else {
        vec![C64::new(1.0, 0.0), -i * w, -w * w]
    };
    a.extend(model.hereditary.iter().map(|h| {
        if derivative {
            -h.kernel.fourier_derivative(w)
        } else {
            -h.kernel.fourier(w)
        }
    }));
    a
}

/// `Σ_X a_X X` of the body blocks.
fn combine(a: &[C64], x: &[DMatrix<f64>]) -> DMatrix<C64> {
    let mut out = DMatrix::<C64>::zeros(x[0].nrows(), x[0].ncols());
    for (ak, xk) in a.iter().zip(x) {
        for (o, v) in out.iter_mut().zip(xk.iter()) {
            if *v != 0.0 {
                *o += ak * v;
            }
        }
    }
    out
}

/// `ln|z|` of a product accumulated in pieces (of squared magnitudes), so that a product
/// over many chains neither overflows nor underflows.
#[derive(Debug, Clone, Copy)]
struct LogProduct {
    mantissa: f64,
    log: f64,
}

impl LogProduct {
    fn new() -> Self {
        LogProduct {
            mantissa: 1.0,
            log: 0.0,
        }
    }
    fn mul_sq(&mut self, x_sq: f64) {
        self.mantissa *= x_sq;
        if !(1e-100..=1e100).contains(&self.mantissa) {
            self.log += self.mantissa.ln();
            self.mantissa = 1.0;
        }
    }
    fn ln(self) -> f64 {
        0.5 * (self.log + self.mantissa.ln())
    }
}

/// One chain's block at one frequency: `det D_cc`, `D_cc⁻¹` (row-major) and `γ`.
struct Block {
    len: usize,
    det: C64,
    inv: [C64; 4],
    gamma: C64,
}

impl Chain {
    /// `D_cc` (row-major) and `γ` at coefficients `a` (at `a'`: their derivatives).
    fn parts(&self, a: &[C64]) -> ([C64; 4], C64) {
        let zero = C64::new(0.0, 0.0);
        let mut cc = [zero; 4];
        let mut gamma = zero;
        for t in &self.terms {
            let ak = a[t.x];
            for (o, v) in cc.iter_mut().zip(t.cc) {
                *o += ak * v;
            }
            gamma += ak * t.alpha;
        }
        (cc, gamma)
    }

    fn block(&self, a: &[C64]) -> Block {
        let (cc, gamma) = self.parts(a);
        let one = C64::new(1.0, 0.0);
        let zero = C64::new(0.0, 0.0);
        let (det, inv) = if self.len == 1 {
            (cc[0], [one / cc[0], zero, zero, zero])
        } else {
            let det = cc[0] * cc[3] - cc[1] * cc[2];
            let r = one / det;
            (det, [cc[3] * r, -cc[1] * r, -cc[2] * r, cc[0] * r])
        };
        Block {
            len: self.len,
            det,
            inv,
            gamma,
        }
    }
}

impl Block {
    /// `max_i |(D_cc⁻¹)_{i1}|²`.
    fn inv_column_max_sq(&self) -> f64 {
        if self.len == 1 {
            self.inv[0].norm_sqr()
        } else {
            self.inv[0].norm_sqr().max(self.inv[2].norm_sqr())
        }
    }
}

impl AttachedModel {
    /// The blocks of `model` (arrow-shaped as `arrow`) if every chain has one or two masses
    /// and hangs by one attachment, and every load and observed point lies on the body
    /// (module docs); else `None`.
    pub fn new(model: &Model, arrow: &ArrowModel) -> Option<AttachedModel> {
        let (nb, n) = (arrow.pattern.nb, arrow.pattern.n);
        let on_body = |v: &DVector<f64>| v.iter().skip(nb).all(|x| *x == 0.0);
        for l in &model.loads {
            let ok = match &l.shape {
                LoadShape::Harmonic { vector, .. } => on_body(vector),
                LoadShape::Unbalance { v1, v2, .. } => on_body(v1) && on_body(v2),
            };
            if !ok {
                return None;
            }
        }
        for o in &model.observers {
            if (nb..n).any(|c| (0..3).any(|r| o.map[(r, c)] != 0.0)) {
                return None;
            }
        }
        let mats = matrices(model);
        let bb = mats
            .iter()
            .map(|x| x.view((0, 0), (nb, nb)).into_owned())
            .collect();
        let mut chains = Vec::with_capacity(arrow.pattern.chains.len());
        let mut uu = Vec::with_capacity(arrow.pattern.chains.len() * nb * nb);
        for &(first, len) in &arrow.pattern.chains {
            if len > 2 {
                return None;
            }
            // the coupling rows: only the first mass's, symmetric, all along one vector
            let mut rows: Vec<DVector<f64>> = Vec::with_capacity(mats.len());
            for x in &mats {
                for i in 0..len {
                    for j in 0..nb {
                        let v = x[(first + i, j)];
                        if v != x[(j, first + i)] || (i > 0 && v != 0.0) {
                            return None;
                        }
                    }
                }
                rows.push(DVector::from_fn(nb, |j, _| x[(first, j)]));
            }
            let amax = |v: &DVector<f64>| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let lead = rows
                .iter()
                .max_by(|a, b| amax(a).total_cmp(&amax(b)))
                .expect("K, C and M at least");
            if amax(lead) == 0.0 {
                return None;
            }
            let u = lead / lead.norm();
            let mut terms = Vec::new();
            for (k, (r, x)) in rows.iter().zip(&mats).enumerate() {
                let alpha = r.dot(&u);
                if amax(&(r - &u * alpha)) > 1e-13 * amax(r) {
                    return None;
                }
                let mut cc = [0.0; 4];
                for i in 0..len {
                    for j in 0..len {
                        cc[i * len + j] = x[(first + i, first + j)];
                    }
                }
                if alpha != 0.0 || cc.iter().any(|v| *v != 0.0) {
                    terms.push(Term { x: k, cc, alpha });
                }
            }
            uu.extend((&u * u.transpose()).iter());
            chains.push(Chain {
                len,
                terms,
                u_max_sq: u.iter().fold(0.0f64, |m, x| m.max(x * x)),
            });
        }
        Some(AttachedModel { nb, bb, chains, uu })
    }

    /// The chains' blocks at coefficients `a` and `S(ω)` with `Σ_c ln|det D_cc|`, or `None`
    /// where a chain fails the growth test (module docs).
    fn schur(&self, a: &[C64]) -> Option<(DMatrix<C64>, f64)> {
        let nb2 = self.nb * self.nb;
        let s_bb = combine(a, &self.bb);
        let scale_sq = s_bb.iter().fold(0.0f64, |m, z| m.max(z.norm_sqr()));
        let limit = MAX_GROWTH * MAX_GROWTH * scale_sq;
        let (mut re, mut im) = (vec![0.0; nb2], vec![0.0; nb2]);
        let mut det = LogProduct::new();
        for (c, uu) in self.chains.iter().zip(self.uu.chunks_exact(nb2)) {
            let b = c.block(a);
            let g2 = b.gamma.norm_sqr() * c.u_max_sq;
            let growth_sq = g2 * g2 * b.inv_column_max_sq();
            if !(growth_sq.is_finite() && growth_sq <= limit) {
                return None;
            }
            det.mul_sq(b.det.norm_sqr());
            let sigma = b.gamma * b.gamma * b.inv[0];
            for ((r, i), x) in re.iter_mut().zip(im.iter_mut()).zip(uu) {
                *r += sigma.re * x;
                *i += sigma.im * x;
            }
        }
        let mut s = s_bb;
        for (k, o) in s.iter_mut().enumerate() {
            *o -= C64::new(re[k], im[k]);
        }
        Some((s, det.ln()))
    }

    /// The body part of `D(ω)⁻¹ F̂` for a load vector `f` (over all coordinates, zero on the
    /// chains), and `ln|det D(ω)|`; `None` where the arrow solve must take over.
    pub fn solve_log_det(
        &self,
        model: &Model,
        w: f64,
        f: &DVector<C64>,
    ) -> Option<(DVector<C64>, f64)> {
        let a = coefficients(model, C64::new(w, 0.0), false);
        let (s, log_det_chains) = self.schur(&a)?;
        let lu = s.lu();
        let u = lu.u();
        let log_det =
            log_det_chains + 0.5 * (0..self.nb).map(|i| u[(i, i)].norm_sqr().ln()).sum::<f64>();
        let q = lu.solve(&f.rows(0, self.nb).into_owned())?;
        (log_det.is_finite() && q.iter().all(|z| z.re.is_finite() && z.im.is_finite()))
            .then_some((q, log_det))
    }

    /// `d ln det D / dω` at complex ω (module docs); `None` where a chain fails the growth
    /// test or a block is singular.
    pub fn log_det_derivative(&self, model: &Model, w: C64) -> Option<C64> {
        let nb2 = self.nb * self.nb;
        let a = coefficients(model, w, false);
        let ad = coefficients(model, w, true);
        let (s, _) = self.schur(&a)?;
        let mut sd = combine(&ad, &self.bb);
        let mut trace = C64::new(0.0, 0.0);
        for (c, uu) in self.chains.iter().zip(self.uu.chunks_exact(nb2)) {
            let b = c.block(&a);
            let (ccd, gammad) = c.parts(&ad);
            let inv = b.inv;
            // m = D_cc⁻¹ D_cc', and (D_cc⁻¹ D_cc' D_cc⁻¹)₁₁
            let (tr, idi) = if b.len == 1 {
                let m = inv[0] * ccd[0];
                (m, m * inv[0])
            } else {
                let m = [
                    inv[0] * ccd[0] + inv[1] * ccd[2],
                    inv[0] * ccd[1] + inv[1] * ccd[3],
                    inv[2] * ccd[0] + inv[3] * ccd[2],
                    inv[2] * ccd[1] + inv[3] * ccd[3],
                ];
                (m[0] + m[3], m[0] * inv[0] + m[1] * inv[2])
            };
            trace += tr;
            let sigmad = 2.0 * b.gamma * gammad * inv[0] - b.gamma * b.gamma * idi;
            for (o, x) in sd.iter_mut().zip(uu) {
                *o -= sigmad * x;
            }
        }
        let x = s.lu().solve(&sd)?;
        let g = trace + x.trace();
        (g.re.is_finite() && g.im.is_finite()).then_some(g)
    }

    /// The root of `det D` Newton's method converges to from real `omega0` (rad/s), if it
    /// converges (steps below 1e−13 of |ω| within 50 iterations) to one with `Re ω > 0`.
    pub fn root_near(&self, model: &Model, omega0: f64) -> Option<C64> {
        let mut w = C64::new(omega0, 0.0);
        for _ in 0..50 {
            let g = self.log_det_derivative(model, w)?;
            let mut step = -C64::new(1.0, 0.0) / g;
            // no step longer than a tenth of the frequency (far from a root the derivative
            // can be small)
            let cap = 0.1 * w.norm();
            if step.norm() > cap {
                step *= cap / step.norm();
            }
            w += step;
            if !(w.re.is_finite() && w.im.is_finite()) || w.re <= 0.0 {
                return None;
            }
            if step.norm() <= 1e-13 * w.norm() {
                return Some(w);
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frequency::arrow::tests::many_absorbers;
    use crate::frequency::response::load_amplitudes;
    use crate::frequency::{complex_modes, ModeSettings};

    #[test]
    fn the_attached_solve_agrees_with_the_arrow_solve_and_the_dense_determinant() {
        let model = many_absorbers(30, false);
        let arrow = ArrowModel::new(&model).expect("arrow");
        let att = AttachedModel::new(&model, &arrow).expect("one attachment per chain");
        let mut d = super::super::arrow::Blocks::zeros(&arrow.pattern);
        for f in [7.3, 18.0, 44.4, 50.0, 61.7] {
            let w = 2.0 * std::f64::consts::PI * f;
            let load = load_amplitudes(&model, w, 1);
            let (qb, ld) = att.solve_log_det(&model, w, &load).expect("attached");
            arrow.dynamic_at(&model, 1.0, C64::new(w, 0.0), &mut d);
            let (q, ld_arrow) =
                super::super::arrow::solve_log_det(&arrow.pattern, &d, &load).expect("arrow solve");
            let qa = q.rows(0, qb.len()).into_owned();
            assert!((&qb - &qa).norm() <= 1e-10 * qa.norm(), "{f} Hz");
            let dense = d.to_dense(&arrow.pattern);
            let lu = dense.lu();
            let u = lu.u();
            let ld_dense: f64 = (0..model.dim()).map(|i| u[(i, i)].norm().ln()).sum();
            assert!(
                (ld - ld_dense).abs() <= 1e-9 * ld_dense.abs().max(1.0),
                "{f} Hz: {ld} vs {ld_dense}"
            );
            assert!(
                (ld_arrow - ld_dense).abs() <= 1e-9 * ld_dense.abs().max(1.0),
                "{f} Hz"
            );
        }
    }

    #[test]
    fn the_derivative_of_ln_det_is_that_of_finite_differences_and_newton_finds_the_modes() {
        let model = many_absorbers(30, false);
        let arrow = ArrowModel::new(&model).expect("arrow");
        let att = AttachedModel::new(&model, &arrow).expect("one attachment per chain");
        let w = C64::new(2.0 * std::f64::consts::PI * 47.0, -3.0);
        let h = 1e-4;
        let ld = |w: C64| {
            let a = coefficients(&model, w, false);
            let (s, l) = att.schur(&a).expect("schur");
            // the phase too: d ln det = d(ln|det| + i arg det)
            let det = s.determinant();
            let mut prod = C64::new(1.0, 0.0);
            for c in &att.chains {
                prod *= c.block(&a).det;
                prod /= prod.norm();
            }
            (l + det.norm().ln(), (det * prod).arg())
        };
        let (lp, ap) = ld(w + h);
        let (lm, am) = ld(w - h);
        let fd = C64::new((lp - lm) / (2.0 * h), (ap - am) / (2.0 * h));
        let g = att.log_det_derivative(&model, w).expect("derivative");
        assert!((g - fd).norm() <= 1e-5 * g.norm(), "{g} vs {fd}");
        // Newton from each lightly damped mode's real part lands on a root of the mode
        // tracking (that mode's, or a neighbour's closer to the real axis)
        let modes = complex_modes(&model, &ModeSettings::default()).expect("modes");
        let mut own = 0;
        let light: Vec<_> = modes
            .iter()
            .filter(|m| m.f_hz() > 30.0 && m.decay() < 2.0)
            .collect();
        for m in &light {
            let r = att.root_near(&model, m.omega.re).expect("a root");
            let nearest = modes
                .iter()
                .map(|o| (r - o.omega).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(nearest <= 1e-9 * r.norm(), "{r}: {nearest:e} from a mode");
            own += usize::from((r - m.omega).norm() <= 1e-9 * r.norm());
        }
        assert!(
            light.len() > 10 && own * 10 >= light.len() * 8,
            "{own} of {}",
            light.len()
        );
    }
}
