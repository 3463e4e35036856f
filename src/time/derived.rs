//! Derived quantities of the time domain (SPEC §1), computed in-stream from the state and the
//! very memory integral the step used.
//!
//! * **Support force** on the foundation of support element e (one support, one body axis):
//!   `f_e = c0_e [Δ_e − ∫₀ᵗ R(t−τ) Δ_e(τ) dτ] + d_e Δ̇_e`, `Δ_e = b_eᵀ q`. The integrator keeps
//!   the memory of material m in reduced coordinates `y_m = L_mᵀ q` (`K_m = L_m L_mᵀ`). Since
//!   `c0_e b_e b_eᵀ` is a summand of `K_m`, `b_e` lies in the span of `L_m`:
//!   `b_e = L_m z_e` with `z_e = (L_mᵀ L_m)⁻¹ L_mᵀ b_e`, so
//!   `∫R Δ_e = z_eᵀ ∫R y_m = z_eᵀ (W_0 y_{n+1} + H_{n+1})` with the `W_0` and history sum `H`
//!   of the step ([`Integrator::memory_integral`]). Elastic elements have no memory term.
//! * **Foundation force** along body axis a: the sum of the support forces along a.
//! * **Stroke** of absorber stage k: `s_k − s_{k−1}`, `s_0 = nᵀB(p) q_body` (the attachment
//!   point along the absorber axis) — minus the stage's elongation, `−b_eᵀ q`.
//!
//! * **Foundation motion** ([`super::foundation`]): with `[[base]]` entries the elongation is
//!   relative, `Δ_e = b_eᵀ q − Σ_i g_ei u_i`, so `f_e` gains `−g_ei (c0_e [u_i − R_m ∗ u_i] +
//!   d_e u̇_i)` from the foundation's step signals.
//! * **Deflection** of support element e (when the model reports deflections,
//!   [`Model::reports_deflection`]): `Δ_e` itself, body end minus foundation end.
//!
//! All of them are linear in `x = [q; v; ∫R_1 y_1; …; u; u̇; ü; R_1 ∗ u; …]`, so a step
//! evaluates them as one product `P x` (column by column over the non-zero columns of `P`),
//! built once.

use nalgebra::{DMatrix, DVector};

use super::integrator::{Integrator, State};
use crate::model::{ElementKind, Model, BODY_DOFS};
use crate::simd::{Kernels, PAD};

/// One support element's force law in the integrator's memory coordinates.
#[derive(Debug, Clone)]
struct ElementForce {
    /// Non-zeros of `b_e`.
    b: Vec<(usize, f64)>,
    stiffness: f64,
    damping: f64,
    /// Material index and `z_e` (`b_e = L_m z_e`).
    memory: Option<(usize, Vec<f64>)>,
    /// `(foundation entry, g_e)` of every foundation motion that moves it.
    base: Vec<(usize, f64)>,
}

/// Support forces, foundation forces and absorber strokes of a running integration.
#[derive(Debug, Clone)]
pub struct DerivedQuantities {
    /// `<support>.<axis>` of every support element.
    pub force_names: Vec<String>,
    /// Body axes (0..3) along which at least one support acts, ascending.
    pub foundation_axes: Vec<usize>,
    /// `<absorber>.<k>` of every absorber stage with a spring.
    pub stroke_names: Vec<String>,
    forces: Vec<ElementForce>,
    /// For each entry of `foundation_axes`, the support elements along it.
    foundation: Vec<Vec<usize>>,
    /// Non-zeros of `−b_e` of every stage.
    strokes: Vec<Vec<(usize, f64)>>,
    /// Whether the support deflections follow the strokes (one per support element).
    pub deflections: bool,
    /// Foundation entries and hereditary materials (the width of its step signals).
    bases: usize,
    materials: usize,
    memory: Vec<Vec<f64>>,
    /// The whole map as one product `out = P x`, `x = [q; v; ∫R_1 y_1; …]`: the indices of
    /// the non-zero columns of `P` in `x`, and `P` in blocks of [`PAD`] rows, each over its
    /// own non-zero columns (positions in `columns`), column-major with columns padded to
    /// `PAD` (the integrator's fused product kernel). A block of absorber strokes has the
    /// columns of its absorbers and the body only, so the map is `O(n)`, not `O(n²)`.
    columns: Vec<usize>,
    blocks: Vec<(Vec<usize>, Vec<f64>)>,
    /// `x` over the non-zero columns; the memory integrals of every material, concatenated.
    gathered: Vec<f64>,
    /// `x` over one block's columns.
    block_x: Vec<f64>,
    integrals: Vec<f64>,
    kernels: Kernels,
}

/// The non-zeros of `scale · b`.
fn sparse(b: &DVector<f64>, scale: f64) -> Vec<(usize, f64)> {
    b.iter()
        .enumerate()
        .filter(|(_, x)| **x != 0.0)
        .map(|(i, x)| (i, scale * x))
        .collect()
}

/// `z = (LᵀL)⁻¹ Lᵀ b` (least squares; exact when b is in the span of L).
fn reduced_coordinates(l: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
    let ltl = l.transpose() * l;
    let ltb = l.transpose() * b;
    match ltl.clone().cholesky() {
        Some(c) => c.solve(&ltb),
        None => ltl
            .pseudo_inverse(f64::EPSILON)
            .map(|p| p * ltb)
            .unwrap_or_else(|_| DVector::zeros(l.ncols())),
    }
}

impl DerivedQuantities {
    /// The derived quantities of `model` as stepped by `integ` (its memory factors).
    pub fn new(model: &Model, integ: &Integrator) -> DerivedQuantities {
        let factors: Vec<&DMatrix<f64>> = (0..model.hereditary.len())
            .map(|m| integ.memory_factor(m))
            .collect();
        Self::from_factors(model, &factors)
    }

    /// The derived quantities of `model` for memory factors `L_m` (`K_m = L_m L_mᵀ`, the
    /// order of [`Model::hereditary`]).
    pub fn from_factors(model: &Model, factors: &[&DMatrix<f64>]) -> DerivedQuantities {
        let mut out = DerivedQuantities {
            force_names: Vec::new(),
            foundation_axes: Vec::new(),
            stroke_names: Vec::new(),
            forces: Vec::new(),
            foundation: Vec::new(),
            strokes: Vec::new(),
            deflections: model.reports_deflection(),
            bases: model.bases.len(),
            materials: factors.len(),
            memory: factors.iter().map(|l| vec![0.0; l.ncols()]).collect(),
            columns: Vec::new(),
            blocks: Vec::new(),
            gathered: Vec::new(),
            block_x: Vec::new(),
            integrals: Vec::new(),
            kernels: Kernels::detect(),
        };
        let mut by_axis: [Vec<usize>; 3] = Default::default();
        for (k, e) in model.elements.iter().enumerate() {
            let base = model.foundation_terms_of(k);
            match e.kind {
                ElementKind::Support { axis, .. } => {
                    by_axis[axis].push(out.forces.len());
                    out.force_names.push(e.name.clone());
                    out.forces.push(ElementForce {
                        b: sparse(&e.b, 1.0),
                        stiffness: e.stiffness,
                        damping: e.damping,
                        memory: e.hereditary.map(|m| {
                            (m, reduced_coordinates(factors[m], &e.b).as_slice().to_vec())
                        }),
                        base,
                    });
                }
                ElementKind::AbsorberStage { .. } => {
                    out.stroke_names.push(e.name.clone());
                    out.strokes.push(sparse(&e.b, -1.0));
                }
                ElementKind::Torsion { .. } => {}
            }
        }
        for (axis, list) in by_axis.into_iter().enumerate() {
            if !list.is_empty() {
                out.foundation_axes.push(axis);
                out.foundation.push(list);
            }
        }
        out.build_product(model.dim());
        out
    }

    /// Every output as a combination of `x = [q; v; ∫R_1 y_1; …]` (the order of
    /// [`Self::evaluate`]): `(index in x, coefficient)` over the non-zeros.
    pub fn linear_rows(&self) -> Vec<Vec<(usize, f64)>> {
        let rows = self.len();
        let mut out = vec![Vec::new(); rows];
        for (b, (cols, block)) in self.blocks.iter().enumerate() {
            for (c, &g) in cols.iter().enumerate() {
                for r in b * PAD..((b + 1) * PAD).min(rows) {
                    let x = block[c * PAD + r % PAD];
                    if x != 0.0 {
                        out[r].push((self.columns[g], x));
                    }
                }
            }
        }
        for o in &mut out {
            o.sort_by_key(|&(j, _)| j);
        }
        out
    }

    /// The dense form of the map (fields `columns`, `blocks`): rows in the order of [`Self::evaluate`].
    fn build_product(&mut self, n: usize) {
        let rows = self.len();
        let offsets: Vec<usize> = self
            .memory
            .iter()
            .scan(2 * n, |o, m| {
                let at = *o;
                *o += m.len();
                Some(at)
            })
            .collect();
        let memories = self.memory.iter().map(Vec::len).sum::<usize>();
        let nb = self.bases;
        // the foundation's signals [u; u̇; ü; R_1 ∗ u; …] after the memory integrals
        let (u_at, v_at, i_at) = (
            2 * n + memories,
            2 * n + memories + nb,
            2 * n + memories + 3 * nb,
        );
        let width = 2 * n + memories + nb * (3 + self.materials);
        let mut p = vec![vec![0.0; rows]; width];
        let nf = self.forces.len();
        for (r, e) in self.forces.iter().enumerate() {
            let mut put = |col: usize, x: f64| {
                p[col][r] += x;
                for (k, list) in self.foundation.iter().enumerate() {
                    if list.contains(&r) {
                        p[col][nf + k] += x;
                    }
                }
            };
            for &(i, b) in &e.b {
                put(i, e.stiffness * b);
                put(n + i, e.damping * b);
            }
            if let Some((m, z)) = &e.memory {
                for (j, zj) in z.iter().enumerate() {
                    put(offsets[*m] + j, -e.stiffness * zj);
                }
            }
            for &(i, g) in &e.base {
                put(u_at + i, -e.stiffness * g);
                put(v_at + i, -e.damping * g);
                if let Some((m, _)) = &e.memory {
                    put(i_at + m * nb + i, e.stiffness * g);
                }
            }
        }
        let off = nf + self.foundation.len();
        for (r, b) in self.strokes.iter().enumerate() {
            for &(i, x) in b {
                p[i][off + r] += x;
            }
        }
        if self.deflections {
            let off = off + self.strokes.len();
            for (r, e) in self.forces.iter().enumerate() {
                for &(i, b) in &e.b {
                    p[i][off + r] += b;
                }
                for &(i, g) in &e.base {
                    p[u_at + i][off + r] -= g;
                }
            }
        }
        self.columns = (0..width)
            .filter(|&j| p[j].iter().any(|x| *x != 0.0))
            .collect();
        self.blocks = (0..rows.div_ceil(PAD))
            .map(|b| {
                let in_block =
                    |j: usize| (b * PAD..((b + 1) * PAD).min(rows)).any(|r| p[j][r] != 0.0);
                let cols: Vec<usize> = (0..self.columns.len())
                    .filter(|&g| in_block(self.columns[g]))
                    .collect();
                let block = cols
                    .iter()
                    .flat_map(|&g| (b * PAD..(b + 1) * PAD).map(move |r| (g, r)))
                    .map(|(g, r)| p[self.columns[g]].get(r).copied().unwrap_or(0.0))
                    .collect();
                (cols, block)
            })
            .collect();
        self.gathered = vec![0.0; self.columns.len()];
        self.block_x = vec![0.0; self.blocks.iter().map(|(c, _)| c.len()).max().unwrap_or(0)];
        self.integrals = vec![0.0; width - 2 * n];
    }

    /// `foundation.<axis>` names, in the order of [`Self::foundation_axes`].
    pub fn foundation_names(&self) -> Vec<String> {
        self.foundation_axes
            .iter()
            .map(|&a| format!("foundation.{}", BODY_DOFS[a]))
            .collect()
    }

    /// Number of values [`Self::evaluate`] writes: forces, foundation axes, strokes, then the
    /// deflections when reported.
    pub fn len(&self) -> usize {
        let deflections = if self.deflections {
            self.forces.len()
        } else {
            0
        };
        self.forces.len() + self.foundation.len() + self.strokes.len() + deflections
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// After a step of `integ` to state `s`: the support forces, then the foundation forces,
    /// then the strokes, then the deflections when reported, into `out` (length [`Self::len`]).
    pub fn evaluate(&mut self, integ: &Integrator, s: &State, out: &mut [f64]) {
        self.evaluate_from(
            |m, buf| integ.memory_integral(m, buf),
            s,
            integ.foundation_signals(),
            out,
        );
    }

    /// [`Self::evaluate`] with the memory integrals `∫R_m y_m` of the step given by
    /// `integral(m, out)` and the foundation's step signals `base` (empty without `[[base]]`;
    /// the integrator calls this on itself while stepping).
    pub fn evaluate_from(
        &mut self,
        integral: impl Fn(usize, &mut [f64]),
        s: &State,
        base: &[f64],
        out: &mut [f64],
    ) {
        let n = s.q.len();
        let mut at = 0;
        for m in 0..self.memory.len() {
            let r = self.memory[m].len();
            integral(m, &mut self.integrals[at..at + r]);
            at += r;
        }
        self.integrals[at..].copy_from_slice(base);
        let (q, v) = (s.q.as_slice(), s.v.as_slice());
        for (x, &j) in self.gathered.iter_mut().zip(&self.columns) {
            *x = if j < n {
                q[j]
            } else if j < 2 * n {
                v[j - n]
            } else {
                self.integrals[j - 2 * n]
            };
        }
        for (chunk, (cols, block)) in out.chunks_mut(PAD).zip(&self.blocks) {
            let x = &mut self.block_x[..cols.len()];
            for (x, &g) in x.iter_mut().zip(cols) {
                *x = self.gathered[g];
            }
            let y = self.kernels.padded_product(block, x);
            chunk.copy_from_slice(&y[..chunk.len()]);
        }
    }
}
