//! The complex dynamic stiffness `D(ω)` in arrow form, and its bordered solve in O(n).
//!
//! Every absorber chain (its masses `s_1 … s_K`, K = the absorber's stages) couples only to
//! the body coordinates and within itself ([`crate::model`]), so each of `K`, `C`, `M` and
//! `K_m`, and hence `D_t(ω) = K − t·iωC − ω²M − t·Σ_m F_m(ω) K_m` and `∂D_t/∂ω`
//! ([`super::dynamic`]), is an arrow matrix: a body block `D_bb` (nb × nb, nb ≤ 6), per chain
//! c a diagonal block `D_cc` (K × K) and the couplings `D_cb`, `D_bc`; no chain touches
//! another. [`ArrowModel`] holds the real blocks of `K`, `C`, `M`, `K_m` once, so `D_t(ω)` in
//! blocks ([`Blocks`]) costs O(n) per frequency instead of the O(n²) of the dense matrix.
//!
//! [`solve_bordered`] solves the bordered system (p ≥ 0 border rows and columns, dense)
//!
//! `[[D, U], [W, Z]] [x; y] = [f; g]`   (U: n × p, W: p × n, Z: p × p)
//!
//! by eliminating the chains (the Schur complement onto the hub of body and border
//! unknowns): for each eliminated chain c, with `J_cH = [D_cb, U_c]` and `J_Hc = [D_bc; W_c]`,
//!
//! `G_c = D_cc⁻¹ J_cH`, `t_c = D_cc⁻¹ f_c`,
//! `S = [[D_bb, U_b], [W_b, Z]] − Σ_c J_Hc G_c`,  `S [x_b; y] = [f_b; g] − Σ_c J_Hc t_c`,
//! `x_c = t_c − G_c [x_b; y]`,
//!
//! O(n (nb + p)²) in all: p = 0 is the frequency response `D(ω) Q = F̂`
//! ([`super::response`]), p = 1 (+ slack) the Newton step of the mode tracking
//! ([`super::modes`]). Eliminating a chain is Gaussian elimination with the chain's block as
//! pivot, stable only while that pivot is not small: a chain whose elimination would grow the
//! hub, `max|D_bc| · max|D_cc⁻¹ D_cb| > 10³ · max|D_bb|` (an absorber driven at its own
//! fixed-base resonance, where `D_cc → 0` — at the root of a mode in which the body stands
//! still, `D_cc` is exactly singular), is kept in the hub instead and solved there with
//! partial pivoting, so the solve stays as accurate as the dense LU. The hub is `nb + p`
//! unknowns plus the kept chains' masses, usually a handful.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::model::Model;

type C64 = Complex64;

/// The largest pivot growth `max|D_bc| · max|D_cc⁻¹ D_cb| / max|D_bb|` of an eliminated chain
/// (module docs).
pub(crate) const MAX_GROWTH: f64 = 1e3;

/// The arrow pattern: `nb` body coordinates first, then the chains `(first, len)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Pattern {
    /// Body coordinates (they come first).
    pub nb: usize,
    /// Absorber chains `(first coordinate, number of masses)`, in coordinate order.
    pub chains: Vec<(usize, usize)>,
    /// All coordinates.
    pub n: usize,
}

impl Pattern {
    /// The pattern of the model's coordinates, if the body coordinates come first and every
    /// absorber's masses are contiguous.
    fn of(model: &Model) -> Option<Pattern> {
        let (nb, chains) = model.absorber_chains()?;
        Some(Pattern {
            nb,
            chains,
            n: model.dim(),
        })
    }

    /// Whether `a` has no entry coupling two different chains.
    fn holds(&self, a: &DMatrix<f64>) -> bool {
        let chain_of = self.chain_index();
        for c in self.nb..self.n {
            for r in self.nb..self.n {
                if chain_of[r] != chain_of[c] && a[(r, c)] != 0.0 {
                    return false;
                }
            }
        }
        true
    }

    /// The chain of every coordinate (`usize::MAX` for the body).
    fn chain_index(&self) -> Vec<usize> {
        let mut of = vec![usize::MAX; self.n];
        for (ci, &(first, len)) in self.chains.iter().enumerate() {
            of[first..first + len].fill(ci);
        }
        of
    }
}

/// One matrix in the arrow pattern: the body block, and per chain its diagonal block and its
/// couplings to the body.
#[derive(Debug, Clone)]
pub(crate) struct Blocks<T: nalgebra::Scalar> {
    /// `A_bb` (nb × nb).
    pub bb: DMatrix<T>,
    /// `A_cc` per chain (len × len).
    pub cc: Vec<DMatrix<T>>,
    /// `A_cb` per chain (len × nb).
    pub cb: Vec<DMatrix<T>>,
    /// `A_bc` per chain (nb × len).
    pub bc: Vec<DMatrix<T>>,
}

impl Blocks<f64> {
    /// The blocks of a dense matrix that [`Pattern::holds`].
    fn of(p: &Pattern, a: &DMatrix<f64>) -> Blocks<f64> {
        let nb = p.nb;
        Blocks {
            bb: a.view((0, 0), (nb, nb)).into_owned(),
            cc: p
                .chains
                .iter()
                .map(|&(f, l)| a.view((f, f), (l, l)).into_owned())
                .collect(),
            cb: p
                .chains
                .iter()
                .map(|&(f, l)| a.view((f, 0), (l, nb)).into_owned())
                .collect(),
            bc: p
                .chains
                .iter()
                .map(|&(f, l)| a.view((0, f), (nb, l)).into_owned())
                .collect(),
        }
    }
}

impl Blocks<C64> {
    /// Zero blocks of the pattern.
    pub fn zeros(p: &Pattern) -> Blocks<C64> {
        let nb = p.nb;
        Blocks {
            bb: DMatrix::zeros(nb, nb),
            cc: p
                .chains
                .iter()
                .map(|&(_, l)| DMatrix::zeros(l, l))
                .collect(),
            cb: p
                .chains
                .iter()
                .map(|&(_, l)| DMatrix::zeros(l, nb))
                .collect(),
            bc: p
                .chains
                .iter()
                .map(|&(_, l)| DMatrix::zeros(nb, l))
                .collect(),
        }
    }

    /// `self = base + Σ_k a_k A_k` (entry by entry, in the order of the dense
    /// [`super::dynamic`], skipping zero entries of the `A_k`).
    fn combine(&mut self, base: &[(C64, &Blocks<f64>)], sparse: &[(C64, &Blocks<f64>)]) {
        #[derive(Clone, Copy)]
        enum Part {
            Bb,
            Cc(usize),
            Cb(usize),
            Bc(usize),
        }
        fn part(b: &Blocks<f64>, p: Part) -> &DMatrix<f64> {
            match p {
                Part::Bb => &b.bb,
                Part::Cc(c) => &b.cc[c],
                Part::Cb(c) => &b.cb[c],
                Part::Bc(c) => &b.bc[c],
            }
        }
        let mut bs: Vec<(C64, &[f64])> = Vec::with_capacity(base.len());
        let mut ss: Vec<(C64, &[f64])> = Vec::with_capacity(sparse.len());
        let mut one = |out: &mut DMatrix<C64>, p: Part| {
            bs.clear();
            bs.extend(base.iter().map(|(a, m)| (*a, part(m, p).as_slice())));
            ss.clear();
            ss.extend(sparse.iter().map(|(a, m)| (*a, part(m, p).as_slice())));
            let out = out.as_mut_slice();
            let (a0, m0) = bs[0];
            for (o, x) in out.iter_mut().zip(m0) {
                *o = C64::new(*x, 0.0) * a0;
            }
            for (a, m) in &bs[1..] {
                for (o, x) in out.iter_mut().zip(*m) {
                    *o += *a * *x;
                }
            }
            for (a, m) in &ss {
                for (o, x) in out.iter_mut().zip(*m) {
                    if *x != 0.0 {
                        *o -= *a * *x;
                    }
                }
            }
        };
        one(&mut self.bb, Part::Bb);
        for c in 0..self.cc.len() {
            one(&mut self.cc[c], Part::Cc(c));
            one(&mut self.cb[c], Part::Cb(c));
            one(&mut self.bc[c], Part::Bc(c));
        }
    }

    /// `A x`.
    pub fn mul(&self, p: &Pattern, x: &DVector<C64>) -> DVector<C64> {
        let nb = p.nb;
        let xb = x.rows(0, nb);
        let mut out = DVector::zeros(p.n);
        out.rows_mut(0, nb).copy_from(&(&self.bb * xb));
        for (c, &(f, l)) in p.chains.iter().enumerate() {
            let xc = x.rows(f, l);
            let ob = &self.bc[c] * xc;
            for i in 0..nb {
                out[i] += ob[i];
            }
            let oc = &self.cc[c] * xc + &self.cb[c] * xb;
            out.rows_mut(f, l).copy_from(&oc);
        }
        out
    }

    /// The largest Euclidean norm of a column, `max_j ‖A e_j‖ ≤ σ_max(A)`.
    pub fn max_column_norm(&self, p: &Pattern) -> f64 {
        let nb = p.nb;
        let mut body = vec![0.0; nb];
        for j in 0..nb {
            body[j] = self.bb.column(j).norm_squared();
        }
        let mut best: f64 = 0.0;
        for c in 0..p.chains.len() {
            for j in 0..nb {
                body[j] += self.cb[c].column(j).norm_squared();
            }
            for j in 0..self.cc[c].ncols() {
                best = best
                    .max(self.cc[c].column(j).norm_squared() + self.bc[c].column(j).norm_squared());
            }
        }
        body.into_iter().fold(best, f64::max).sqrt()
    }

    /// The dense matrix (tests and the non-arrow fallback).
    #[cfg(test)]
    pub fn to_dense(&self, p: &Pattern) -> DMatrix<C64> {
        let nb = p.nb;
        let mut a = DMatrix::zeros(p.n, p.n);
        a.view_mut((0, 0), (nb, nb)).copy_from(&self.bb);
        for (c, &(f, l)) in p.chains.iter().enumerate() {
            a.view_mut((f, f), (l, l)).copy_from(&self.cc[c]);
            a.view_mut((f, 0), (l, nb)).copy_from(&self.cb[c]);
            a.view_mut((0, f), (nb, l)).copy_from(&self.bc[c]);
        }
        a
    }
}

/// The real blocks of `K`, `C`, `M` and every `K_m` of an arrow-shaped model (module docs).
#[derive(Debug, Clone)]
pub(crate) struct ArrowModel {
    /// The pattern.
    pub pattern: Pattern,
    k: Blocks<f64>,
    c: Blocks<f64>,
    m: Blocks<f64>,
    km: Vec<Blocks<f64>>,
}

impl ArrowModel {
    /// The blocks of `model`, or `None` when its matrices are not arrow-shaped.
    pub fn new(model: &Model) -> Option<ArrowModel> {
        let p = Pattern::of(model)?;
        let mats = std::iter::once(&model.stiffness)
            .chain([&model.damping, &model.mass])
            .chain(model.hereditary.iter().map(|h| &h.stiffness));
        for a in mats {
            if !p.holds(a) {
                return None;
            }
        }
        Some(ArrowModel {
            k: Blocks::of(&p, &model.stiffness),
            c: Blocks::of(&p, &model.damping),
            m: Blocks::of(&p, &model.mass),
            km: model
                .hereditary
                .iter()
                .map(|h| Blocks::of(&p, &h.stiffness))
                .collect(),
            pattern: p,
        })
    }

    /// `D_t(ω)` into `out` ([`super::dynamic::dynamic_stiffness_at`] in blocks).
    pub fn dynamic_at(&self, model: &Model, t: f64, omega: C64, out: &mut Blocks<C64>) {
        let iwt = C64::i() * omega * t;
        let w2 = omega * omega;
        let f: Vec<C64> = model
            .hereditary
            .iter()
            .map(|h| h.kernel.fourier(omega) * t)
            .collect();
        let sparse: Vec<(C64, &Blocks<f64>)> = f.iter().copied().zip(&self.km).collect();
        out.combine(
            &[
                (C64::new(1.0, 0.0), &self.k),
                (-iwt, &self.c),
                (-w2, &self.m),
            ],
            &sparse,
        );
    }

    /// `∂D_t/∂ω` into `out` ([`super::dynamic::dynamic_stiffness_derivative_at`] in blocks).
    pub fn derivative_at(&self, model: &Model, t: f64, omega: C64, out: &mut Blocks<C64>) {
        let f: Vec<C64> = model
            .hereditary
            .iter()
            .map(|h| h.kernel.fourier_derivative(omega) * t)
            .collect();
        let sparse: Vec<(C64, &Blocks<f64>)> = f.iter().copied().zip(&self.km).collect();
        out.combine(
            &[(-C64::i() * t, &self.c), (-2.0 * omega, &self.m)],
            &sparse,
        );
    }

    /// `M x`, complex.
    pub fn mass_mul(&self, x: &DVector<C64>) -> DVector<C64> {
        let mut mc = Blocks::zeros(&self.pattern);
        mc.combine(&[(C64::new(1.0, 0.0), &self.m)], &[]);
        mc.mul(&self.pattern, x)
    }
}

/// `max |a_ij|²`.
fn max_abs_sq(a: &DMatrix<C64>) -> f64 {
    a.iter().fold(0.0, |m, z| m.max(z.norm_sqr()))
}

/// Solve `[[D, U], [W, Z]] [x; y] = rhs` (module docs): `cols` are the columns of `U`,
/// `rows` the rows of `W` (each over the n coordinates, unconjugated), `corner` is `Z`
/// (p × p), `rhs` has `n + p` entries. `None` if the system is singular.
pub(crate) fn solve_bordered(
    p: &Pattern,
    d: &Blocks<C64>,
    cols: &[DVector<C64>],
    rows: &[DVector<C64>],
    corner: &DMatrix<C64>,
    rhs: &DVector<C64>,
) -> Option<DVector<C64>> {
    solve_bordered_det(p, d, cols, rows, corner, rhs, None)
}

/// [`solve_bordered`], and `ln|det|` of the whole bordered matrix into `log_det` when given:
/// the determinant is that of the hub times those of the eliminated chains' blocks
/// (`det [[A, B], [C, E]] = det A · det(E − C A⁻¹ B)`, one chain at a time), each taken in
/// logarithms so that a product over many chains cannot overflow.
fn solve_bordered_det(
    p: &Pattern,
    d: &Blocks<C64>,
    cols: &[DVector<C64>],
    rows: &[DVector<C64>],
    corner: &DMatrix<C64>,
    rhs: &DVector<C64>,
    log_det: Option<&mut f64>,
) -> Option<DVector<C64>> {
    let (nb, n, pb) = (p.nb, p.n, cols.len());
    let mut log_det_chains = 0.0;
    let r = nb + pb;
    let zero = C64::new(0.0, 0.0);
    let scale_sq = max_abs_sq(&d.bb);
    // J_cH (len × r) entry (i, j) and J_Hc (r × len) entry (j, i) of chain `ci`
    let jch = |ci: usize, first: usize, i: usize, j: usize| {
        if j < nb {
            d.cb[ci][(i, j)]
        } else {
            cols[j - nb][first + i]
        }
    };
    let jhc = |ci: usize, first: usize, j: usize, i: usize| {
        if j < nb {
            d.bc[ci][(j, i)]
        } else {
            rows[j - nb][first + i]
        }
    };
    // eliminate every chain whose pivot is safe (module docs); keep the others in the hub.
    // G_c (len × r, row-major) and t_c of the eliminated chains, one buffer for all
    let mut g_all: Vec<C64> = Vec::with_capacity(n * r);
    let mut t_all: Vec<C64> = Vec::with_capacity(n);
    let mut at: Vec<Option<usize>> = Vec::with_capacity(p.chains.len());
    let mut kept_len = 0;
    let mut inv2 = DMatrix::<C64>::zeros(0, 0);
    for (ci, &(first, len)) in p.chains.iter().enumerate() {
        // D_cc⁻¹ (a scalar for a one-mass absorber)
        let inv = |i: usize, k: usize, inv2: &DMatrix<C64>| {
            if len == 1 {
                C64::new(1.0, 0.0) / d.cc[ci][(0, 0)]
            } else {
                inv2[(i, k)]
            }
        };
        if len > 1 {
            match d.cc[ci].clone().try_inverse() {
                Some(m) => inv2 = m,
                None => {
                    kept_len += len;
                    at.push(None);
                    continue;
                }
            }
        }
        let start = g_all.len();
        let mut gmax: f64 = 0.0;
        for i in 0..len {
            for j in 0..r {
                let mut z = zero;
                for k in 0..len {
                    z += inv(i, k, &inv2) * jch(ci, first, k, j);
                }
                if j < nb {
                    // a NaN (0/0: a pivot that vanished exactly) is unbounded growth
                    let zn = z.norm_sqr();
                    gmax = if zn.is_nan() {
                        f64::INFINITY
                    } else {
                        gmax.max(zn)
                    };
                }
                g_all.push(z);
            }
        }
        // squared: max|D_bc|² · max|G_c|² ≤ (10³ max|D_bb|)²
        let growth_sq = max_abs_sq(&d.bc[ci]) * gmax;
        if !(growth_sq.is_finite() && growth_sq <= MAX_GROWTH * MAX_GROWTH * scale_sq) {
            g_all.truncate(start);
            kept_len += len;
            at.push(None);
            continue;
        }
        at.push(Some(t_all.len()));
        if log_det.is_some() {
            log_det_chains += if len == 1 {
                d.cc[ci][(0, 0)].norm().ln()
            } else {
                d.cc[ci].determinant().norm().ln()
            };
        }
        for i in 0..len {
            let mut z = zero;
            for k in 0..len {
                z += inv(i, k, &inv2) * rhs[first + k];
            }
            t_all.push(z);
        }
    }
    // the hub: body, kept chains, border
    let h = nb + kept_len + pb;
    let red = |j: usize| if j < nb { j } else { nb + kept_len + (j - nb) };
    let mut s = DMatrix::<C64>::zeros(h, h);
    let mut sr = DVector::<C64>::zeros(h);
    s.view_mut((0, 0), (nb, nb)).copy_from(&d.bb);
    for i in 0..nb {
        sr[i] = rhs[i];
        for k in 0..pb {
            s[(i, red(nb + k))] = cols[k][i];
            s[(red(nb + k), i)] = rows[k][i];
        }
    }
    for k in 0..pb {
        sr[red(nb + k)] = rhs[n + k];
        for l in 0..pb {
            s[(red(nb + k), red(nb + l))] = corner[(k, l)];
        }
    }
    let mut offset = vec![usize::MAX; p.chains.len()];
    let mut o = nb;
    let mut g_at = 0;
    for (ci, &(first, len)) in p.chains.iter().enumerate() {
        match at[ci] {
            None => {
                offset[ci] = o;
                s.view_mut((o, o), (len, len)).copy_from(&d.cc[ci]);
                s.view_mut((o, 0), (len, nb)).copy_from(&d.cb[ci]);
                s.view_mut((0, o), (nb, len)).copy_from(&d.bc[ci]);
                for i in 0..len {
                    sr[o + i] = rhs[first + i];
                    for k in 0..pb {
                        s[(o + i, red(nb + k))] = cols[k][first + i];
                        s[(red(nb + k), o + i)] = rows[k][first + i];
                    }
                }
                o += len;
            }
            Some(t_at) => {
                let g = &g_all[g_at..g_at + len * r];
                let t = &t_all[t_at..t_at + len];
                g_at += len * r;
                // S −= J_Hc G_c, rhs −= J_Hc t_c
                for row in 0..r {
                    let mut a = [zero; 4];
                    let mut any = false;
                    for i in 0..len.min(4) {
                        a[i] = jhc(ci, first, row, i);
                        any |= a[i] != zero;
                    }
                    if len > 4 {
                        any = true;
                    }
                    if !any {
                        continue;
                    }
                    let ai = |i: usize| if i < 4 { a[i] } else { jhc(ci, first, row, i) };
                    let mut acc_t = zero;
                    for i in 0..len {
                        acc_t += ai(i) * t[i];
                    }
                    let rr = red(row);
                    sr[rr] -= acc_t;
                    for col in 0..r {
                        let mut acc = zero;
                        for i in 0..len {
                            acc += ai(i) * g[i * r + col];
                        }
                        s[(rr, red(col))] -= acc;
                    }
                }
            }
        }
    }
    let lu = s.lu();
    if let Some(ld) = log_det {
        let u = lu.u();
        *ld = log_det_chains + (0..h).map(|i| u[(i, i)].norm().ln()).sum::<f64>();
    }
    let z = lu.solve(&sr)?;
    let mut out = DVector::<C64>::zeros(n + pb);
    let zr: Vec<C64> = (0..r).map(|j| z[red(j)]).collect();
    out.rows_mut(0, nb).copy_from(&z.rows(0, nb));
    for k in 0..pb {
        out[n + k] = z[red(nb + k)];
    }
    let mut g_at = 0;
    for (ci, &(first, len)) in p.chains.iter().enumerate() {
        match at[ci] {
            None => {
                for i in 0..len {
                    out[first + i] = z[offset[ci] + i];
                }
            }
            Some(t_at) => {
                let g = &g_all[g_at..g_at + len * r];
                g_at += len * r;
                for i in 0..len {
                    let mut x = t_all[t_at + i];
                    for (j, zj) in zr.iter().enumerate() {
                        x -= g[i * r + j] * zj;
                    }
                    out[first + i] = x;
                }
            }
        }
    }
    out.iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(out)
}

/// Solve `D x = f` ([`solve_bordered`] without border).
pub(crate) fn solve(p: &Pattern, d: &Blocks<C64>, f: &DVector<C64>) -> Option<DVector<C64>> {
    solve_bordered(p, d, &[], &[], &DMatrix::zeros(0, 0), f)
}

/// Solve `D x = f` and `ln|det D|` ([`solve`] with the determinant of
/// [`solve_bordered_det`]); the determinant is finite wherever the solve succeeds.
pub(crate) fn solve_log_det(
    p: &Pattern,
    d: &Blocks<C64>,
    f: &DVector<C64>,
) -> Option<(DVector<C64>, f64)> {
    let mut ld = f64::NAN;
    let x = solve_bordered_det(p, d, &[], &[], &DMatrix::zeros(0, 0), f, Some(&mut ld))?;
    Some((x, ld))
}

#[cfg(test)]
pub(crate) mod tests;
