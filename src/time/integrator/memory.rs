//! A material's memory in the integrator's reduced coordinates `y = Lᵀ q`: the factor
//! `K_m = L Lᵀ` (`L` of the rank of `K_m`), the history of `y`, and the memory integral of a
//! step.

use nalgebra::DMatrix;

use crate::simd::{Kernels, PAD};
use crate::time::arrow::Sparse;
use crate::time::history::MaterialHistory;

#[derive(Debug)]
pub(super) struct MaterialMemory {
    /// n × r with `K_m = L Lᵀ`.
    pub(super) l: DMatrix<f64>,
    /// `Lᵀ`, r × n column-major, each column padded with zeros to `lt_stride` rows
    /// ([`PAD`] when `r ≤ PAD`, so that `y = Lᵀ q` is one [`Kernels::padded_product`]).
    pub(super) lt: Vec<f64>,
    /// Rows per stored column of `lt`.
    pub(super) lt_stride: usize,
    pub(super) history: MaterialHistory,
    /// Non-zeros of each column of `L` (the arrow solve).
    pub(super) cols: Vec<Sparse>,
    pub(super) y: Vec<f64>,
    /// Offset of this material's `H` in the update input.
    pub(super) offset: usize,
}

impl MaterialMemory {
    /// `Lᵀ` of an n × r factor, column-major, its columns padded to [`PAD`] rows when
    /// `r ≤ PAD` (otherwise r): `(lt, stride)`.
    pub(super) fn transposed_factor(l: &DMatrix<f64>) -> (Vec<f64>, usize) {
        let r = l.ncols();
        let stride = if r <= PAD { PAD } else { r };
        let mut lt = Vec::with_capacity(stride * l.nrows());
        for i in 0..l.nrows() {
            lt.extend(l.row(i).iter());
            lt.extend(std::iter::repeat_n(0.0, stride - r));
        }
        (lt, stride)
    }

    /// `y = Lᵀ q` (the reduced coordinates of this material).
    pub(super) fn reduce_coordinates(&mut self, kernels: Kernels, q: &[f64]) {
        let r = self.y.len();
        if self.lt_stride == PAD {
            let out = kernels.padded_product(&self.lt, q);
            self.y.copy_from_slice(&out[..r]);
        } else {
            // an axpy sweep over the columns of Lᵀ
            self.y.fill(0.0);
            for (col, qi) in self.lt.chunks_exact(r).zip(q) {
                for (y, c) in self.y.iter_mut().zip(col) {
                    *y += c * qi;
                }
            }
        }
    }
}

/// `K = L Lᵀ` with L of the rank of K (eigenvalues below `n ε λ_max` dropped).
pub(crate) fn low_rank_factor(k: &DMatrix<f64>) -> DMatrix<f64> {
    let n = k.nrows();
    let eig = ((k + k.transpose()) * 0.5).symmetric_eigen();
    let max = eig.eigenvalues.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let keep: Vec<usize> = (0..n)
        .filter(|&i| eig.eigenvalues[i] > (n as f64) * f64::EPSILON * max)
        .collect();
    DMatrix::from_fn(n, keep.len(), |r, c| {
        eig.eigenvectors[(r, keep[c])] * eig.eigenvalues[keep[c]].sqrt()
    })
}

/// `W_0 y_{n+1} + H_{n+1}` of one material, `H` as it stands in the step's input.
pub(super) fn memory_integral(mem: &MaterialMemory, input: &[f64], out: &mut [f64]) {
    let w0 = mem.history.newest_weight();
    let h = &input[mem.offset..mem.offset + mem.y.len()];
    for ((o, y), hj) in out.iter_mut().zip(&mem.y).zip(h) {
        *o = w0 * y + hj;
    }
}
