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

use nalgebra::{DMatrix, DVector};

use super::integrator::{Integrator, State};
use crate::model::{ElementKind, Model, BODY_DOFS};

/// One support element's force law in the integrator's memory coordinates.
#[derive(Debug, Clone)]
struct ElementForce {
    /// Non-zeros of `b_e`.
    b: Vec<(usize, f64)>,
    stiffness: f64,
    damping: f64,
    /// Material index and `z_e` (`b_e = L_m z_e`).
    memory: Option<(usize, DVector<f64>)>,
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
    memory: Vec<Vec<f64>>,
}

/// The non-zeros of `scale · b`.
fn sparse(b: &DVector<f64>, scale: f64) -> Vec<(usize, f64)> {
    b.iter()
        .enumerate()
        .filter(|(_, x)| **x != 0.0)
        .map(|(i, x)| (i, scale * x))
        .collect()
}

/// `Σ x_i v_i` over the non-zeros `x`.
fn sparse_dot(x: &[(usize, f64)], v: &DVector<f64>) -> f64 {
    x.iter().map(|&(i, a)| a * v[i]).sum()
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
            memory: factors.iter().map(|l| vec![0.0; l.ncols()]).collect(),
        };
        let mut by_axis: [Vec<usize>; 3] = Default::default();
        for e in &model.elements {
            match e.kind {
                ElementKind::Support { axis, .. } => {
                    by_axis[axis].push(out.forces.len());
                    out.force_names.push(e.name.clone());
                    out.forces.push(ElementForce {
                        b: sparse(&e.b, 1.0),
                        stiffness: e.stiffness,
                        damping: e.damping,
                        memory: e
                            .hereditary
                            .map(|m| (m, reduced_coordinates(factors[m], &e.b))),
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
        out
    }

    /// `foundation.<axis>` names, in the order of [`Self::foundation_axes`].
    pub fn foundation_names(&self) -> Vec<String> {
        self.foundation_axes
            .iter()
            .map(|&a| format!("foundation.{}", BODY_DOFS[a]))
            .collect()
    }

    /// Number of values [`Self::evaluate`] writes: forces, foundation axes, strokes.
    pub fn len(&self) -> usize {
        self.forces.len() + self.foundation.len() + self.strokes.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// After a step of `integ` to state `s`: the support forces, then the foundation forces,
    /// then the strokes into `out` (length [`Self::len`]).
    pub fn evaluate(&mut self, integ: &Integrator, s: &State, out: &mut [f64]) {
        self.evaluate_from(|m, buf| integ.memory_integral(m, buf), s, out);
    }

    /// [`Self::evaluate`] with the memory integrals `∫R_m y_m` of the step given by
    /// `integral(m, out)` (the integrator calls this on itself while stepping).
    pub fn evaluate_from(
        &mut self,
        integral: impl Fn(usize, &mut [f64]),
        s: &State,
        out: &mut [f64],
    ) {
        for (m, buf) in self.memory.iter_mut().enumerate() {
            integral(m, buf);
        }
        let nf = self.forces.len();
        for (o, e) in out.iter_mut().zip(&self.forces) {
            let delta = sparse_dot(&e.b, &s.q);
            let rate = sparse_dot(&e.b, &s.v);
            let memory = e.memory.as_ref().map_or(0.0, |(m, z)| {
                z.iter().zip(&self.memory[*m]).map(|(a, b)| a * b).sum()
            });
            *o = e.stiffness * (delta - memory) + e.damping * rate;
        }
        for (k, list) in self.foundation.iter().enumerate() {
            out[nf + k] = list.iter().map(|&i| out[i]).sum();
        }
        let off = nf + self.foundation.len();
        for (o, b) in out[off..].iter_mut().zip(&self.strokes) {
            *o = sparse_dot(b, &s.q);
        }
    }
}
