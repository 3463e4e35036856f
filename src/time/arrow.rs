//! The step's solve for models with many absorbers, exploiting their arrow structure.
//!
//! Every absorber chain (its masses `s_1 … s_K`) couples only to the body coordinates and
//! within itself, so the effective stiffness of the step is an arrow matrix
//!
//! `K_eff = [[A_bb, A_b1, …, A_bC], [A_1b, A_11, 0, …], …, [A_Cb, 0, …, A_CC]]`
//!
//! (b: the kept body coordinates, c: one chain). The step solves for the increment
//! `Δ = q_{n+1} − q_n` ([`super::integrator`]): with the right-hand side
//! `r = −K' q_n + (4M/h + C) v_n + M a_n + Σ_m L_m H_m + Σ_i c_i(t) V_i`
//! (`K' = K − Σ_m W_0^m K_m`) assembled from sparse matrices, the solve of `K_eff Δ = r` is by
//! the Schur complement of the chains:
//!
//! `t_c = A_cc⁻¹ r_c`, `S = A_bb − Σ_c A_bc A_cc⁻¹ A_cb`,
//! `Δ_b = S⁻¹ (r_b − Σ_c A_bc t_c)`, `Δ_c = t_c − (A_cc⁻¹ A_cb) Δ_b`,
//!
//! all precomputed except the vectors, so a step costs O(n) instead of the O(n²) of the dense
//! fused product (`n` = 6 + absorber masses). The memory factors `L_m` must be sparse for this
//! to pay ([`sparse_memory_factor`]): a material whose elements touch only body coordinates
//! keeps its eigen-factor of the body block; any other is factored element by element,
//! `L_m = [√c0_e b_e]` (`K_m = Σ_e c0_e b_e b_eᵀ = L_m L_mᵀ`).

use nalgebra::{DMatrix, DVector};

use crate::model::Model;

/// Non-zeros of a column or row: `(index, value)`.
pub(crate) type Sparse = Vec<(usize, f64)>;

/// The non-zeros of a vector.
pub(crate) fn sparse(v: impl Iterator<Item = f64>) -> Sparse {
    v.enumerate().filter(|(_, x)| *x != 0.0).collect()
}

/// A sparse matrix by rows.
#[derive(Debug)]
struct Rows(Vec<Sparse>);

impl Rows {
    fn from_dense(a: &DMatrix<f64>) -> Rows {
        Rows(
            (0..a.nrows())
                .map(|r| sparse(a.row(r).iter().copied()))
                .collect(),
        )
    }
    /// `out += A x`.
    fn mul_add(&self, x: &[f64], out: &mut [f64]) {
        for (o, row) in out.iter_mut().zip(&self.0) {
            *o += row.iter().map(|&(c, a)| a * x[c]).sum::<f64>();
        }
    }
}

/// One absorber chain of the Schur solve.
#[derive(Debug)]
struct Chain {
    first: usize,
    len: usize,
    /// `A_cc⁻¹` (len × len).
    inv: DMatrix<f64>,
    /// `A_cc⁻¹ A_cb` (len × nb).
    g: DMatrix<f64>,
    /// `A_bc` (nb × len).
    a_bc: DMatrix<f64>,
}

/// The arrow-structured solve of one step (module docs).
#[derive(Debug)]
pub(crate) struct ArrowUpdate {
    nb: usize,
    p_q: Rows,
    p_v: Rows,
    p_a: Rows,
    chains: Vec<Chain>,
    schur_inv: DMatrix<f64>,
    loads: Vec<Sparse>,
    rhs: Vec<f64>,
    t: Vec<f64>,
}

/// The chains of absorber coordinates `(first, len)`, if the body coordinates come first
/// (and there are some).
fn chains_of(model: &Model) -> Option<(usize, Vec<(usize, usize)>)> {
    model.absorber_chains().filter(|(nb, _)| *nb > 0)
}

/// Whether `K_eff` has no coupling between different chains.
fn is_arrow(keff: &DMatrix<f64>, nb: usize, chains: &[(usize, usize)]) -> bool {
    let n = keff.nrows();
    chains.iter().all(|&(first, len)| {
        (first..first + len).all(|i| {
            (nb..n)
                .filter(|j| !(first..first + len).contains(j))
                .all(|j| keff[(i, j)] == 0.0 && keff[(j, i)] == 0.0)
        })
    })
}

/// A memory factor `L_m` (n × r, `K_m = L_m L_mᵀ`) that is sparse for the arrow solve
/// (module docs).
pub(crate) fn sparse_memory_factor(model: &Model, material: usize) -> DMatrix<f64> {
    let n = model.dim();
    let nb = chains_of(model).map_or(n, |(nb, _)| nb);
    let elements: Vec<_> = model
        .elements
        .iter()
        .filter(|e| e.hereditary == Some(material))
        .collect();
    let body_only = elements
        .iter()
        .all(|e| e.b.iter().skip(nb).all(|x| *x == 0.0));
    if body_only {
        let k = &model.hereditary[material].stiffness;
        let kb = k.view((0, 0), (nb, nb)).into_owned();
        let lb = super::integrator::low_rank_factor(&kb);
        DMatrix::from_fn(n, lb.ncols(), |r, c| if r < nb { lb[(r, c)] } else { 0.0 })
    } else {
        DMatrix::from_fn(n, elements.len(), |r, c| {
            elements[c].stiffness.sqrt() * elements[c].b[r]
        })
    }
}

impl ArrowUpdate {
    /// The solve for `keff`, or `None` when the model is not arrow-shaped.
    pub(crate) fn new(
        model: &Model,
        keff: &DMatrix<f64>,
        kprime: &DMatrix<f64>,
        h: f64,
        shapes: &[&DVector<f64>],
    ) -> Option<ArrowUpdate> {
        let (nb, spans) = chains_of(model)?;
        if !is_arrow(keff, nb, &spans) {
            return None;
        }
        let m = &model.mass;
        let c = &model.damping;
        let mut schur = keff.view((0, 0), (nb, nb)).into_owned();
        let mut chains = Vec::with_capacity(spans.len());
        for &(first, len) in &spans {
            let inv = keff
                .view((first, first), (len, len))
                .into_owned()
                .try_inverse()?;
            let a_cb = keff.view((first, 0), (len, nb)).into_owned();
            let a_bc = keff.view((0, first), (nb, len)).into_owned();
            let g = &inv * &a_cb;
            schur -= &a_bc * &g;
            chains.push(Chain {
                first,
                len,
                inv,
                g,
                a_bc,
            });
        }
        let schur_inv = schur.try_inverse()?;
        if schur_inv.iter().any(|x| !x.is_finite()) {
            return None;
        }
        let n = model.dim();
        Some(ArrowUpdate {
            nb,
            p_q: Rows::from_dense(&(-kprime)),
            p_v: Rows::from_dense(&(m * (4.0 / h) + c)),
            p_a: Rows::from_dense(m),
            chains,
            schur_inv,
            loads: shapes.iter().map(|v| sparse(v.iter().copied())).collect(),
            rhs: vec![0.0; n],
            t: vec![0.0; n],
        })
    }

    /// The increment `Δ = K_eff⁻¹ r` into `out`; `memory` yields each material's sparse factor columns
    /// and its history sums `H`, `coefs` the load coefficients.
    pub(crate) fn solve<'a>(
        &mut self,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        memory: impl Iterator<Item = (&'a [Sparse], &'a [f64])>,
        coefs: &[f64],
        out: &mut [f64],
    ) {
        let r = &mut self.rhs;
        r.fill(0.0);
        self.p_q.mul_add(q, r);
        self.p_v.mul_add(v, r);
        self.p_a.mul_add(a, r);
        for (cols, hs) in memory {
            for (col, hk) in cols.iter().zip(hs) {
                for &(i, l) in col {
                    r[i] += l * hk;
                }
            }
        }
        for (shape, ck) in self.loads.iter().zip(coefs) {
            for &(i, x) in shape {
                r[i] += x * ck;
            }
        }
        let nb = self.nb;
        for ch in &self.chains {
            let rc = &r[ch.first..ch.first + ch.len];
            for i in 0..ch.len {
                self.t[ch.first + i] = (0..ch.len).map(|j| ch.inv[(i, j)] * rc[j]).sum();
            }
        }
        let (rb, _) = r.split_at_mut(nb);
        for ch in &self.chains {
            let tc = &self.t[ch.first..ch.first + ch.len];
            for (b, rbb) in rb.iter_mut().enumerate() {
                *rbb -= tc
                    .iter()
                    .enumerate()
                    .map(|(j, t)| ch.a_bc[(b, j)] * t)
                    .sum::<f64>();
            }
        }
        let (ob, os) = out.split_at_mut(nb);
        for (b, o) in ob.iter_mut().enumerate() {
            *o = rb
                .iter()
                .enumerate()
                .map(|(j, x)| self.schur_inv[(b, j)] * x)
                .sum();
        }
        for ch in &self.chains {
            for i in 0..ch.len {
                let g: f64 = ob.iter().enumerate().map(|(b, x)| ch.g[(i, b)] * x).sum();
                os[ch.first - nb + i] = self.t[ch.first + i] - g;
            }
        }
    }
}
