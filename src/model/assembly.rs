//! Assembly of the equations of motion from a validated [`Case`] (the module docs of
//! [`super`] state them): mass, stiffness, damping and hereditary stiffness matrices over the
//! kept coordinates, load shapes, observer maps, and the labels the results are named by.

use super::cache::ModelCache;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::{point_map, skew, Axis, Case, CaseError, ForceKind, LevelReference, BODY_DOFS};
use crate::kernel::RelaxationKernel;

/// What a generalised coordinate is.
#[derive(Debug, Clone, PartialEq)]
pub enum Coordinate {
    /// Body coordinate, index into [`BODY_DOFS`].
    Body(usize),
    /// Absorber mass: absorber index, stage index (from 0).
    AbsorberMass {
        /// Absorber index, in case order.
        absorber: usize,
        /// Stage index, from 0.
        stage: usize,
    },
}

/// What a spring element connects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElementKind {
    /// A support along one body axis.
    Support {
        /// Index into the case's supports.
        support: usize,
        /// Body axis (0..3).
        axis: usize,
    },
    /// A torsion spring about one body axis.
    Torsion {
        /// Body axis (0..3).
        axis: usize,
    },
    /// One stage of an absorber.
    AbsorberStage {
        /// Index into the case's absorbers.
        absorber: usize,
        /// Stage, from 0.
        stage: usize,
    },
}

/// One massless spring element.
#[derive(Debug, Clone)]
pub struct Element {
    /// E.g. `paw1.x`, `torsion1.rz`, `A1.1`.
    pub name: String,
    /// What it connects.
    pub kind: ElementKind,
    /// Index into [`Model::hereditary`] of the material whose memory this element carries
    /// (`None`: elastic, or no stiffness).
    pub hereditary: Option<usize>,
    /// `Δ = bᵀ q` over the kept coordinates.
    pub b: DVector<f64>,
    /// Instantaneous stiffness `c0` (N/m or N·m/rad).
    pub stiffness: f64,
    /// Viscous damping `d` (N·s/m or N·m·s/rad).
    pub damping: f64,
    /// Material index into [`Case::materials`]; `None` = elastic.
    pub material: Option<usize>,
}

/// The stiffness of one hereditary material: `K_m` and its kernel.
#[derive(Debug, Clone)]
pub struct HereditaryStiffness {
    /// Name of the material.
    pub material: String,
    /// Its relaxation kernel.
    pub kernel: RelaxationKernel,
    /// `K_m = Σ_{e∈m} c0_e b_e b_eᵀ`.
    pub stiffness: DMatrix<f64>,
}

/// A load vector shape: how a unit force enters `f`.
#[derive(Debug, Clone)]
pub enum LoadShape {
    /// `f = F sin(order·Φ + ν) · vector`.
    Harmonic {
        /// `[B(r)ᵀ d; 0]` for the unit direction `d`.
        vector: DVector<f64>,
        /// Amplitude `F` (N).
        amplitude: f64,
    },
    /// `f = U Ω² [cos(order·Φ+ν) v1 + sin(order·Φ+ν) v2]`.
    Unbalance {
        /// `[B(r)ᵀ e₁; 0]`.
        v1: DVector<f64>,
        /// `[B(r)ᵀ e₂; 0]`.
        v2: DVector<f64>,
        /// `U` = mass × radius (kg·m).
        mass_radius: f64,
    },
}

/// A load of the model.
#[derive(Debug, Clone)]
pub struct Load {
    /// Name of the force.
    pub name: String,
    /// Order `k`: the load follows `k·Φ`.
    pub order: u32,
    /// Phase `ν` (rad).
    pub phase_rad: f64,
    /// How it enters `f`.
    pub shape: LoadShape,
}

/// An observed point: `d = map · q`.
#[derive(Debug, Clone)]
pub struct Observer {
    /// Name of the point.
    pub name: String,
    /// Position from G (m).
    pub at: Vector3<f64>,
    /// 3 × n.
    pub map: DMatrix<f64>,
}

/// The assembled model over the kept coordinates.
#[derive(Debug, Clone)]
pub struct Model {
    /// What each kept coordinate is.
    pub(crate) coordinates: Vec<Coordinate>,
    /// Names of the coordinates: `x … rz`, `<absorber>.<k>`.
    pub(crate) names: Vec<String>,
    /// `M` over the kept coordinates.
    pub(crate) mass: DMatrix<f64>,
    /// `K` over all elements (instantaneous stiffness).
    pub(crate) stiffness: DMatrix<f64>,
    /// `C` over all elements.
    pub(crate) damping: DMatrix<f64>,
    /// `K_m` of every hereditary material in use.
    pub(crate) hereditary: Vec<HereditaryStiffness>,
    /// Every spring element with a nonzero stiffness or damping.
    pub(crate) elements: Vec<Element>,
    /// The loads in case order.
    pub(crate) loads: Vec<Load>,
    /// The observed points in case order.
    pub(crate) observers: Vec<Observer>,
    /// Absorbers in case order: name, number of stages, end-stop clearance.
    pub(crate) absorbers: Vec<AbsorberLabel>,
    /// How levels in dB are referred.
    pub(crate) levels: LevelReference,
    /// The distinct load orders, ascending.
    pub(crate) orders: Vec<u32>,
    /// The vertical body axis.
    pub(crate) vertical: Axis,
    /// The foundation motions (`[[base]]`).
    pub(crate) bases: Vec<super::BaseLoad>,
    /// Each support's allowed deflection (`max_deflection_m`), case order.
    pub(crate) deflection_limits: Vec<Option<f64>>,
    /// Results of the model alone, computed on first use ([`ModelCache`]).
    pub(crate) cache: ModelCache,
}

/// Read access: the fields are the validated model's, so they cannot be changed from
/// outside the crate (a changed case is a new one: `study::load_with` with overrides).
impl Model {
    /// What each kept coordinate is.
    pub fn coordinates(&self) -> &[Coordinate] {
        &self.coordinates
    }
    /// The arrow structure of the coordinates: the number `nb` of body coordinates, when they
    /// come first, and each absorber's masses as a chain `(first, len)` of consecutive
    /// coordinates after them (an absorber couples only to the body and its own masses);
    /// `None` when a body coordinate follows an absorber's.
    pub fn absorber_chains(&self) -> Option<(usize, Vec<(usize, usize)>)> {
        let nb = self
            .coordinates
            .iter()
            .take_while(|c| matches!(c, Coordinate::Body(_)))
            .count();
        let mut chains: Vec<(usize, usize)> = Vec::new();
        let mut current = None;
        for (i, c) in self.coordinates.iter().enumerate().skip(nb) {
            match c {
                Coordinate::AbsorberMass { absorber, .. } => {
                    if current == Some(*absorber) {
                        chains.last_mut().expect("a chain is open").1 += 1;
                    } else {
                        chains.push((i, 1));
                        current = Some(*absorber);
                    }
                }
                Coordinate::Body(_) => return None,
            }
        }
        Some((nb, chains))
    }
    /// Names of the coordinates: `x … rz`, `<absorber>.<k>`.
    pub fn names(&self) -> &[String] {
        &self.names
    }
    /// `M` over the kept coordinates.
    pub fn mass(&self) -> &DMatrix<f64> {
        &self.mass
    }
    /// `K` over all elements (instantaneous stiffness).
    pub fn stiffness(&self) -> &DMatrix<f64> {
        &self.stiffness
    }
    /// `C` over all elements.
    pub fn damping(&self) -> &DMatrix<f64> {
        &self.damping
    }
    /// `K_m` of every hereditary material in use.
    pub fn hereditary(&self) -> &[HereditaryStiffness] {
        &self.hereditary
    }
    /// Every spring element with a nonzero stiffness or damping.
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }
    /// The loads in case order.
    pub fn loads(&self) -> &[Load] {
        &self.loads
    }
    /// The observed points in case order.
    pub fn observers(&self) -> &[Observer] {
        &self.observers
    }
    /// Absorbers in case order: name, number of stages, end-stop clearance.
    pub fn absorbers(&self) -> &[AbsorberLabel] {
        &self.absorbers
    }
    /// How levels in dB are referred.
    pub fn levels(&self) -> LevelReference {
        self.levels
    }
    /// The distinct load orders, ascending.
    pub fn orders(&self) -> &[u32] {
        &self.orders
    }
    /// The vertical body axis.
    pub fn vertical(&self) -> Axis {
        self.vertical
    }
    /// The foundation motions (`[[base]]`) as they load the body.
    pub fn bases(&self) -> &[super::BaseLoad] {
        &self.bases
    }
    /// `(foundation entry, g_e)` of every foundation motion that moves element `k` (the
    /// element's foundation terms, [`super::BaseLoad::terms`]).
    pub fn foundation_terms_of(&self, k: usize) -> Vec<(usize, f64)> {
        self.bases
            .iter()
            .enumerate()
            .filter_map(|(i, b)| b.terms.iter().find(|t| t.0 == k).map(|t| (i, t.1)))
            .collect()
    }
    /// Each support's allowed deflection (`max_deflection_m`), case order.
    pub fn deflection_limits(&self) -> &[Option<f64>] {
        &self.deflection_limits
    }
    /// Whether the model reports support deflections: it has a foundation motion, or a
    /// support with an allowed deflection.
    pub fn reports_deflection(&self) -> bool {
        !self.bases.is_empty() || self.deflection_limits.iter().any(Option::is_some)
    }
}

/// The labels of one absorber in the model.
#[derive(Debug, Clone, PartialEq)]
pub struct AbsorberLabel {
    /// Name of the absorber.
    pub name: String,
    /// Number of stages (masses).
    pub stages: usize,
    /// End-stop clearance of every stage (m), if given.
    pub clearance_m: Option<f64>,
}

impl Model {
    /// Assemble the matrices of a validated case, and check them: this is the one check of the
    /// assembled model. Values that are each valid can still overflow when combined (a point at
    /// 1e300 m enters the mass matrix squared), and a mass matrix can be positive definite on
    /// paper but not in f64; and magnitudes outside the range of machines the model is for, or
    /// natural frequencies of its coordinates spread beyond what f64 resolves (`conditioning`),
    /// are rejected too. Each is a [`CaseError::Invalid`] naming the case file and the key.
    ///
    /// ```
    /// use rheodyn::model::{Case, Model};
    /// let case = Case::load(std::path::Path::new("cases/two_mass_absorber.toml"))?;
    /// let model = Model::build(&case)?;
    /// assert_eq!(model.dim(), model.names().len());
    /// assert!(model.mass().clone().cholesky().is_some());
    /// # Ok::<(), rheodyn::model::CaseError>(())
    /// ```
    pub fn build(case: &Case) -> Result<Model, CaseError> {
        let model = Model::assemble(case);
        model.check(case)?;
        Ok(model)
    }

    /// The assembly without [`Model::build`]'s check, for callers that have checked a model
    /// of the same case that bounds this one (the tuning search).
    pub(crate) fn assemble(case: &Case) -> Model {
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
        // `+= b bᵀ · x` over the non-zeros of b only (an element touches a few coordinates:
        // O(1) per element, where the dense outer product is O(n²) and the assembly O(n³))
        fn add_outer(a: &mut DMatrix<f64>, nz: &[(usize, f64)], x: f64) {
            for &(c, bc) in nz {
                for &(r, br) in nz {
                    a[(r, c)] += br * bc * x;
                }
            }
        }
        for e in &mut elements {
            let nz: Vec<(usize, f64)> =
                e.b.iter()
                    .copied()
                    .enumerate()
                    .filter(|(_, x)| *x != 0.0)
                    .collect();
            add_outer(&mut stiffness, &nz, e.stiffness);
            add_outer(&mut damping, &nz, e.damping);
            if let Some(mi) = e.material {
                let mat = &case.materials[mi];
                if !mat.kernel.is_hereditary() || e.stiffness == 0.0 {
                    continue;
                }
                match hereditary.iter().position(|h| h.material == mat.name) {
                    Some(hi) => {
                        add_outer(&mut hereditary[hi].stiffness, &nz, e.stiffness);
                        e.hereditary = Some(hi);
                    }
                    None => {
                        e.hereditary = Some(hereditary.len());
                        let mut k = DMatrix::zeros(n, n);
                        add_outer(&mut k, &nz, e.stiffness);
                        hereditary.push(HereditaryStiffness {
                            material: mat.name.clone(),
                            kernel: mat.kernel,
                            stiffness: k,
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

        let bases = super::base::base_loads(case, &elements, hereditary.len(), n);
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
            absorbers: case
                .absorbers
                .iter()
                .map(|a| AbsorberLabel {
                    name: a.name.clone(),
                    stages: a.stages.len(),
                    clearance_m: a.clearance_m,
                })
                .collect(),
            levels: case.levels,
            orders: case.orders(),
            vertical: case.body.vertical,
            bases,
            cache: ModelCache::default(),
            deflection_limits: case.supports.iter().map(|s| s.max_deflection_m).collect(),
        }
    }

    /// The model is accepted only if every assembled matrix and vector is finite, `M` is
    /// positive definite as represented and the model is well conditioned.
    fn check(&self, case: &Case) -> Result<(), CaseError> {
        let m = self;
        let finite = |x: &f64| x.is_finite();
        let loads_finite = m.loads.iter().all(|l| {
            l.phase_rad.is_finite()
                && match &l.shape {
                    LoadShape::Harmonic { vector, amplitude } => {
                        amplitude.is_finite() && vector.iter().all(finite)
                    }
                    LoadShape::Unbalance {
                        v1,
                        v2,
                        mass_radius,
                    } => mass_radius.is_finite() && v1.iter().chain(v2.iter()).all(finite),
                }
        });
        let what = if !m.mass.iter().all(finite) {
            "mass matrix"
        } else if !m.stiffness.iter().all(finite)
            || !m.hereditary.iter().all(|h| h.stiffness.iter().all(finite))
        {
            "stiffness matrix"
        } else if !m.damping.iter().all(finite) {
            "damping matrix"
        } else if !loads_finite {
            "load vectors"
        } else if !m.observers.iter().all(|o| o.map.iter().all(finite)) {
            "observer maps"
        } else if m.mass.clone().cholesky().is_none() {
            return Err(CaseError::invalid(
                &case.path,
                &case.text,
                None,
                "body.inertia",
                "the assembled mass matrix is not positive definite: the inertia about the centre of mass is too small against body.mass·|centre_of_mass|² to be represented in f64; give the inertia in kg·m² about the centre of mass",
            ));
        } else {
            return super::conditioning::check(case, self);
        };
        Err(CaseError::invalid(
            &case.path,
            &case.text,
            None,
            "",
            format!("the assembled {what} overflows (an entry is infinite or NaN): every value is valid on its own, but together they exceed the range of f64; check the units (SI: kg, m, kg·m², N/m, Hz) and use realistic magnitudes"),
        ))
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

    /// Elastic modes with the instantaneous stiffness `K` (kernels switched off, `F_m = 0`);
    /// computed once per model and kept (the model never changes).
    pub fn elastic_modes(&self) -> (Vec<f64>, DMatrix<f64>) {
        self.cache
            .elastic
            .get_or_init(|| self.elastic_modes_with(&self.stiffness))
            .clone()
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
