//! Case file → validated [`Case`] → the matrices of the equations of motion (SPEC §1).
//!
//! Coordinates `q = [u_x, u_y, u_z, r_x, r_y, r_z, s_1 … s_S]` (body translation of G, small
//! rotations, then one absolute displacement per absorber mass along its axis). A body point at
//! `r` moves `d(r) = B(r) q_body`, `B(r) = [I₃, −[r]×]`.
//!
//! * Mass: `M_body = [[M0 I, −M0[c]×], [M0[c]×, J_c + M0 [c]×ᵀ[c]×]]`, plus for each absorber
//!   mass `m` at `p` with axis `n`: `m` on its own coordinate and `m B(p)ᵀ (I − n nᵀ) B(p)` on
//!   the body block (it is carried across its axis).
//! * Elements: elongation `Δ_e = b_eᵀ q`; supports `b = [B(a)ᵀ n; 0]`, torsion `b = e_{3+i}`,
//!   absorber stage 1 `Δ = nᵀB(p) q_body − s_1`, stage k `Δ = s_{k−1} − s_k`.
//! * `K_m = Σ_{e∈m} c0_e b_e b_eᵀ` (hereditary materials), `K = Σ_e c0_e b_e b_eᵀ`,
//!   `C = Σ_e d_e b_e b_eᵀ`, so that
//!   `M q̈ + C q̇ + K q − Σ_m K_m ∫₀ᵗ R_m(t−τ) q(τ) dτ = f(t)`.
//! * Loads: a force `F` at `r` enters as `f = [B(r)ᵀ F; 0]`.
//! * Reduction: `[body] dofs` keeps the listed body coordinates (and every absorber
//!   coordinate); the others are held at zero, i.e. rows and columns are deleted.

pub mod case;
pub mod error;

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

pub use case::{
    Absorber, AbsorberStage, Body, Case, Force, ForceKind, HistoryChoice, LevelReference, Material,
    ObservePoint, ResponseGrid, Rotor, StageTuning, Support, TimeSettings, Torsion, BODY_DOFS,
};
pub use error::{CaseError, Diagnostic};

use crate::kernel::RelaxationKernel;

/// `[r]×`, the cross-product matrix: `[r]× v = r × v`.
pub fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

/// `B(r) = [I₃, −[r]×]` (3×6): displacement of the body point `r` from the body coordinates.
pub fn point_map(r: &Vector3<f64>) -> nalgebra::Matrix3x6<f64> {
    let mut b = nalgebra::Matrix3x6::zeros();
    b.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&Matrix3::identity());
    b.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(r)));
    b
}

/// What a generalised coordinate is.
#[derive(Debug, Clone, PartialEq)]
pub enum Coordinate {
    /// Body coordinate, index into [`BODY_DOFS`].
    Body(usize),
    /// Absorber mass: absorber index, stage index (from 0).
    AbsorberMass { absorber: usize, stage: usize },
}

/// What a spring element connects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElementKind {
    /// Support `support` (index into the case's supports) along body axis `axis` (0..3).
    Support { support: usize, axis: usize },
    /// Torsion spring about body axis `axis` (0..3).
    Torsion { axis: usize },
    /// Stage `stage` (from 0) of absorber `absorber`.
    AbsorberStage { absorber: usize, stage: usize },
}

/// One massless spring element.
#[derive(Debug, Clone)]
pub struct Element {
    /// E.g. `paw1.x`, `torsion1.rz`, `A1.1`.
    pub name: String,
    pub kind: ElementKind,
    /// Index into [`Model::hereditary`] of the material whose memory this element carries
    /// (`None`: elastic, or no stiffness).
    pub hereditary: Option<usize>,
    /// `Δ = bᵀ q` over the kept coordinates.
    pub b: DVector<f64>,
    pub stiffness: f64,
    pub damping: f64,
    pub material: Option<usize>,
}

/// The stiffness of one hereditary material: `K_m` and its kernel.
#[derive(Debug, Clone)]
pub struct HereditaryStiffness {
    pub material: String,
    pub kernel: RelaxationKernel,
    pub stiffness: DMatrix<f64>,
}

/// A load vector shape: how a unit force enters `f`.
#[derive(Debug, Clone)]
pub enum LoadShape {
    /// `f = F sin(order·Φ + ν) · vector`.
    Harmonic {
        vector: DVector<f64>,
        amplitude: f64,
    },
    /// `f = U Ω² [cos(order·Φ+ν) v1 + sin(order·Φ+ν) v2]`.
    Unbalance {
        v1: DVector<f64>,
        v2: DVector<f64>,
        mass_radius: f64,
    },
}

/// A load of the model.
#[derive(Debug, Clone)]
pub struct Load {
    pub name: String,
    pub order: u32,
    pub phase_rad: f64,
    pub shape: LoadShape,
}

/// An observed point: `d = map · q`.
#[derive(Debug, Clone)]
pub struct Observer {
    pub name: String,
    pub at: Vector3<f64>,
    /// 3 × n.
    pub map: DMatrix<f64>,
}

/// The assembled model over the kept coordinates.
#[derive(Debug, Clone)]
pub struct Model {
    pub coordinates: Vec<Coordinate>,
    /// Names of the coordinates: `x … rz`, `<absorber>.<k>`.
    pub names: Vec<String>,
    pub mass: DMatrix<f64>,
    /// `K` over all elements (instantaneous stiffness).
    pub stiffness: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    pub hereditary: Vec<HereditaryStiffness>,
    pub elements: Vec<Element>,
    pub loads: Vec<Load>,
    pub observers: Vec<Observer>,
}

impl Model {
    /// Assemble the matrices of a validated case.
    pub fn build(case: &Case) -> Model {
        let n_abs: usize = case.absorbers.iter().map(|a| a.stages.len()).sum();
        let nfull = 6 + n_abs;
        let mut keep: Vec<usize> = case.body.dofs.clone();
        keep.extend(6..nfull);
        let mut coordinates: Vec<Coordinate> = case
            .body
            .dofs
            .iter()
            .map(|&i| Coordinate::Body(i))
            .collect();
        let mut names: Vec<String> = case
            .body
            .dofs
            .iter()
            .map(|&i| BODY_DOFS[i].to_string())
            .collect();
        for (ai, a) in case.absorbers.iter().enumerate() {
            for k in 0..a.stages.len() {
                coordinates.push(Coordinate::AbsorberMass {
                    absorber: ai,
                    stage: k,
                });
                names.push(format!("{}.{}", a.name, k + 1));
            }
        }
        let reduce_v =
            |v: &DVector<f64>| DVector::from_iterator(keep.len(), keep.iter().map(|&i| v[i]));

        // mass
        let mut m = DMatrix::<f64>::zeros(nfull, nfull);
        let b = &case.body;
        let c = skew(&b.centre_of_mass);
        let mut mb = DMatrix::<f64>::zeros(6, 6);
        mb.view_mut((0, 0), (3, 3))
            .copy_from(&(Matrix3::identity() * b.mass));
        mb.view_mut((0, 3), (3, 3)).copy_from(&(-c * b.mass));
        mb.view_mut((3, 0), (3, 3)).copy_from(&(c * b.mass));
        mb.view_mut((3, 3), (3, 3))
            .copy_from(&(b.inertia + c.transpose() * c * b.mass));
        m.view_mut((0, 0), (6, 6)).copy_from(&mb);
        let mut idx = 6;
        for a in &case.absorbers {
            let bp = point_map(&a.at);
            let carried = bp.transpose() * (Matrix3::identity() - a.axis * a.axis.transpose()) * bp;
            for s in &a.stages {
                m[(idx, idx)] = s.mass;
                let mut blk = m.view_mut((0, 0), (6, 6));
                blk += carried * s.mass;
                idx += 1;
            }
        }

        // elements over the full coordinates
        let mut elements = Vec::new();
        let mut push = |name: String,
                        kind: ElementKind,
                        bfull: DVector<f64>,
                        k: f64,
                        d: f64,
                        mat: Option<usize>| {
            if k > 0.0 || d > 0.0 {
                elements.push(Element {
                    name,
                    kind,
                    hereditary: None,
                    b: reduce_v(&bfull),
                    stiffness: k,
                    damping: d,
                    material: mat,
                });
            }
        };
        for (si, s) in case.supports.iter().enumerate() {
            let bp = point_map(&s.at);
            for i in 0..3 {
                let mut bf = DVector::zeros(nfull);
                for j in 0..6 {
                    bf[j] = bp[(i, j)];
                }
                push(
                    format!("{}.{}", s.name, BODY_DOFS[i]),
                    ElementKind::Support {
                        support: si,
                        axis: i,
                    },
                    bf,
                    s.stiffness[i],
                    s.damping[i],
                    s.material,
                );
            }
        }
        for t in &case.torsions {
            for i in 0..3 {
                let mut bf = DVector::zeros(nfull);
                bf[3 + i] = 1.0;
                push(
                    format!("{}.{}", t.name, BODY_DOFS[3 + i]),
                    ElementKind::Torsion { axis: i },
                    bf,
                    t.stiffness[i],
                    t.damping[i],
                    t.material,
                );
            }
        }
        let mut idx = 6;
        for (ai, a) in case.absorbers.iter().enumerate() {
            let nb = a.axis.transpose() * point_map(&a.at);
            for (k, s) in a.stages.iter().enumerate() {
                let mut bf = DVector::zeros(nfull);
                if k == 0 {
                    for j in 0..6 {
                        bf[j] = nb[j];
                    }
                } else {
                    bf[idx - 1] = 1.0;
                }
                bf[idx] = -1.0;
                push(
                    format!("{}.{}", a.name, k + 1),
                    ElementKind::AbsorberStage {
                        absorber: ai,
                        stage: k,
                    },
                    bf,
                    s.stiffness,
                    s.damping,
                    a.material,
                );
                idx += 1;
            }
        }

        let n = keep.len();
        let mass = DMatrix::from_fn(n, n, |r, c| m[(keep[r], keep[c])]);
        let mut stiffness = DMatrix::zeros(n, n);
        let mut damping = DMatrix::zeros(n, n);
        let mut hereditary: Vec<HereditaryStiffness> = Vec::new();
        for e in &mut elements {
            let bbt = &e.b * e.b.transpose();
            stiffness += &bbt * e.stiffness;
            damping += &bbt * e.damping;
            if let Some(mi) = e.material {
                let mat = &case.materials[mi];
                if !mat.kernel.is_hereditary() || e.stiffness == 0.0 {
                    continue;
                }
                match hereditary.iter().position(|h| h.material == mat.name) {
                    Some(hi) => {
                        hereditary[hi].stiffness += &bbt * e.stiffness;
                        e.hereditary = Some(hi);
                    }
                    None => {
                        e.hereditary = Some(hereditary.len());
                        hereditary.push(HereditaryStiffness {
                            material: mat.name.clone(),
                            kernel: mat.kernel,
                            stiffness: bbt * e.stiffness,
                        });
                    }
                }
            }
        }

        let loads = case
            .forces
            .iter()
            .map(|f| {
                let bt = point_map(&f.at).transpose();
                let lift = |v: &Vector3<f64>| {
                    let g = bt * v;
                    let mut full = DVector::zeros(nfull);
                    for j in 0..6 {
                        full[j] = g[j];
                    }
                    reduce_v(&full)
                };
                let shape = match &f.kind {
                    ForceKind::Harmonic {
                        direction,
                        amplitude,
                    } => LoadShape::Harmonic {
                        vector: lift(direction),
                        amplitude: *amplitude,
                    },
                    ForceKind::Unbalance {
                        axis,
                        e1,
                        mass_radius,
                    } => {
                        let e2 = axis.cross(e1);
                        LoadShape::Unbalance {
                            v1: lift(e1),
                            v2: lift(&e2),
                            mass_radius: *mass_radius,
                        }
                    }
                };
                Load {
                    name: f.name.clone(),
                    order: f.order,
                    phase_rad: f.phase_rad,
                    shape,
                }
            })
            .collect();

        let observers = case
            .observers
            .iter()
            .map(|o| {
                let bp = point_map(&o.at);
                let map = DMatrix::from_fn(
                    3,
                    n,
                    |r, c| if keep[c] < 6 { bp[(r, keep[c])] } else { 0.0 },
                );
                Observer {
                    name: o.name.clone(),
                    at: o.at,
                    map,
                }
            })
            .collect();

        Model {
            coordinates,
            names,
            mass,
            stiffness,
            damping,
            hereditary,
            elements,
            loads,
            observers,
        }
    }

    /// Number of kept coordinates.
    pub fn dim(&self) -> usize {
        self.coordinates.len()
    }

    /// Index of a body coordinate (0..6) among the kept ones.
    pub fn body_index(&self, dof: usize) -> Option<usize> {
        self.coordinates
            .iter()
            .position(|c| *c == Coordinate::Body(dof))
    }

    /// Index of an absorber mass among the kept coordinates.
    pub fn absorber_index(&self, absorber: usize, stage: usize) -> Option<usize> {
        self.coordinates
            .iter()
            .position(|c| *c == Coordinate::AbsorberMass { absorber, stage })
    }

    /// `K_∞ = K − Σ_m (∫R_m) K_m`: the long-term (fully relaxed) stiffness.
    pub fn relaxed_stiffness(&self) -> DMatrix<f64> {
        let mut k = self.stiffness.clone();
        for h in &self.hereditary {
            k -= &h.stiffness * h.kernel.integral();
        }
        k
    }

    /// Elastic natural frequencies (Hz, ascending) and M-orthonormal mode shapes of
    /// `K v = ω² M v` with a given stiffness (e.g. [`Model::stiffness`]); negative round-off
    /// eigenvalues of rigid-body modes are clamped to 0.
    pub fn elastic_modes_with(&self, k: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
        let n = self.dim();
        let l = self
            .mass
            .clone()
            .cholesky()
            .expect("M is symmetric positive definite by validation")
            .unpack();
        let linv = l
            .clone()
            .try_inverse()
            .expect("Cholesky factor is invertible");
        let a = &linv * k * linv.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let eig = a.symmetric_eigen();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let freqs = order
            .iter()
            .map(|&i| eig.eigenvalues[i].max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
            .collect();
        let shapes_y = DMatrix::from_fn(n, n, |r, c| eig.eigenvectors[(r, order[c])]);
        let shapes = linv.transpose() * shapes_y;
        (freqs, shapes)
    }

    /// Elastic modes with the instantaneous stiffness `K` (kernels switched off, `F_m = 0`).
    pub fn elastic_modes(&self) -> (Vec<f64>, DMatrix<f64>) {
        self.elastic_modes_with(&self.stiffness)
    }

    /// The coordinate holding the largest share of a mode's kinetic energy `v_i (M v)_i`.
    pub fn dominant_coordinate(&self, shape: &[f64]) -> usize {
        let v = DVector::from_column_slice(shape);
        let mv = &self.mass * &v;
        (0..self.dim())
            .max_by(|&i, &j| (v[i] * mv[i]).abs().total_cmp(&(v[j] * mv[j]).abs()))
            .unwrap_or(0)
    }
}

#[cfg(test)]
mod tests;
