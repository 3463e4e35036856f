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
        transposed_product(kernels, &self.lt, self.lt_stride, q, &mut self.y);
    }
}

/// `y = Lᵀ q` for `Lᵀ` stored as by [`MaterialMemory::transposed_factor`] (`stride` rows per
/// column, `y.len()` of them used): one padded product when `stride = PAD`, an axpy sweep over
/// the columns otherwise.
fn transposed_product(kernels: Kernels, lt: &[f64], stride: usize, q: &[f64], y: &mut [f64]) {
    let r = y.len();
    if stride == PAD {
        let out = kernels.padded_product(lt, q);
        y.copy_from_slice(&out[..r]);
    } else {
        y.fill(0.0);
        for (col, qi) in lt.chunks_exact(stride).zip(q) {
            for (yi, c) in y.iter_mut().zip(col) {
                *yi += c * qi;
            }
        }
    }
}

/// `[L_1, L_2, …]`: the factors side by side (n × Σ r_m), so that `Lᵀ q` of the result is
/// every material's `y_m = L_mᵀ q` one after the other.
pub(super) fn stacked_columns(factors: &[&DMatrix<f64>]) -> DMatrix<f64> {
    let columns: Vec<_> = factors.iter().flat_map(|l| l.column_iter()).collect();
    DMatrix::from_columns(&columns)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `y = Lᵀ q` through the stored factor equals nalgebra's product, for a factor of at most
    /// `PAD` columns (the padded product, both kernel instances) and of more (the sweep).
    #[test]
    fn reduced_coordinates_are_the_transposed_factor_times_q() {
        for (n, r) in [(10, 6), (10, 1), (16, 16), (40, 17), (30, 25)] {
            let l = DMatrix::from_fn(n, r, |i, j| ((i * 7 + j * 13) % 11) as f64 / 3.0 - 1.5);
            let q: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let exact = l.transpose() * nalgebra::DVector::from_column_slice(&q);
            let (lt, stride) = MaterialMemory::transposed_factor(&l);
            assert_eq!(stride, if r <= PAD { PAD } else { r });
            for kernels in [Kernels::detect(), Kernels::PORTABLE] {
                let mut y = vec![f64::NAN; r];
                transposed_product(kernels, &lt, stride, &q, &mut y);
                for (a, b) in y.iter().zip(exact.iter()) {
                    assert!(
                        (a - b).abs() <= 1e-14 * (1.0 + b.abs()),
                        "n {n} r {r}: {a} vs {b}"
                    );
                }
            }
        }
    }

    /// All materials' `y_m` from the stacked factor are, bit for bit, the products of each
    /// material's own factor (each row's sum runs over the same columns in the same order).
    #[test]
    fn stacked_factor_gives_every_material_its_own_product() {
        let n = 10;
        let factors: Vec<DMatrix<f64>> = [6, 1, 4]
            .iter()
            .enumerate()
            .map(|(m, &r)| {
                DMatrix::from_fn(n, r, |i, j| {
                    ((i * 7 + j * 13 + m * 5) % 11) as f64 / 3.0 - 1.5
                })
            })
            .collect();
        let refs: Vec<&DMatrix<f64>> = factors.iter().collect();
        let stacked = stacked_columns(&refs);
        assert_eq!((stacked.nrows(), stacked.ncols()), (n, 11));
        let (lt, stride) = MaterialMemory::transposed_factor(&stacked);
        assert_eq!(stride, PAD);
        let q: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        for kernels in [Kernels::detect(), Kernels::PORTABLE] {
            let all = kernels.padded_product(&lt, &q);
            let mut at = 0;
            for l in &factors {
                let (own, own_stride) = MaterialMemory::transposed_factor(l);
                let mut y = vec![f64::NAN; l.ncols()];
                transposed_product(kernels, &own, own_stride, &q, &mut y);
                assert_eq!(&all[at..at + l.ncols()], &y[..]);
                at += l.ncols();
            }
        }
    }
}
