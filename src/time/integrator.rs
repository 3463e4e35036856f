//! Step-by-step integrator of `M q̈ + C q̇ + K q − Σ_m K_m ∫₀ᵗ R_m(t−τ) q(τ) dτ = f(t)`
//! (SPEC §3), body at rest at t = 0.
//!
//! * Newmark average acceleration (γ = 1/2, β = 1/4):
//!   `q_{n+1} = q_n + h v_n + h²/4 (a_n + a_{n+1})`, `v_{n+1} = v_n + h/2 (a_n + a_{n+1})`.
//! * Memory in reduced coordinates: `K_m = L_m L_mᵀ` (eigen-factorisation, rank r_m), so
//!   `K_m ∫R q = L_m ∫R y_m` with `y_m = L_mᵀ q` — each material keeps the history of only
//!   r_m numbers. The product-trapezoidal integral at `t_{n+1}` is `W_0 y_{n+1} + H_{n+1}`
//!   ([`super::history`]); `W_0` goes into the effective stiffness
//!   `K_eff = K − Σ_m W_0^m K_m + 4M/h² + 2C/h`, inverted once (explicitly: `K_eff` is
//!   dominated by `4M/h²`, condition ≈ 1 + K h²/4M, so `K_eff⁻¹` is as accurate as a
//!   factorisation and folds the solve into the update below);
//!   `K_eff q_{n+1} = f_{n+1} + Σ_m L_m H^m_{n+1} + M(4q_n/h² + 4v_n/h + a_n) + C(2q_n/h + v_n)`.
//!   With `f = Σ_i c_i(t) V_i` (load shapes times rotor-dependent coefficients) the whole
//!   right-hand side and the solve are one precomputed product
//!   `q_{n+1} = K_eff⁻¹ [4M/h² + 2C/h, 4M/h + C, M, L_1 … L_m, V_1 …] [q_n; v_n; a_n; H; c]`.
//!   It is evaluated as the increment `Δ = q_{n+1} − q_n`, whose q-block is
//!   `K_eff⁻¹(4M/h² + 2C/h) − I = −K_eff⁻¹ K'` (`K' = K − Σ_m W_0^m K_m`) computed as that
//!   product: `q_{n+1} = q_n + Δ`, `a_{n+1} = 4Δ/h² − 4v_n/h − a_n`. Forming `q_{n+1}` whole
//!   and differencing would leave round-off couplings of relative size ε between coordinates
//!   in the near-identity block, amplified by `4/h²` into spurious forces — visible at small
//!   steps in coordinates that symmetry keeps at rest.
//! * After the step, `y_m = L_mᵀ q_{n+1}` of every material is pushed to its history: one
//!   product per material, or, when the materials' ranks add up to at most 16 (the column
//!   padding), one product of the stacked factors `[L_1ᵀ; L_2ᵀ; …]` for all of them (the same
//!   sums row by row, so the same numbers bit for bit; the paper case: ranks 6 + 4).
//! * Models with more than 16 coordinates (the column padding) and the arrow structure of
//!   absorber chains on a body are stepped by the arrow-structured solve (the crate-private
//!   `time::arrow`: Schur complement of the chains) instead of the dense product.
//! * Initial acceleration `a_0 = M⁻¹ f(0)`.
//!
//! The step works in place on buffers sized once ([`Integrator::new`]); outputs go to a
//! [`StepObserver`] every `every` steps, so memory does not grow with the run.
//!
//! # Solver and state (SPEC §9)
//!
//! The [`Integrator`] is the solver: the model, `K_eff⁻¹` and the fused update, the history
//! weights, the settings and scratch space — nothing in it changes from step to step but the
//! scratch, which every step overwrites before reading. Everything that evolves is a
//! [`State`]: step index, time, `q`, `v`, `a` and every material's history state
//! ([`super::history::HistoryState`]); [`Integrator::step`] advances a `&mut State`. (The rotor
//! phase is not accumulated: it is the exact integral of the programme at `t`.) A state is
//! serialisable; [`Integrator::run_to`] runs from the initial state or from a given one up to a
//! step and hands the state back, so a run can be checkpointed ([`super::checkpoint`]) and
//! continued later, by another process, with the same rows bit for bit as [`Integrator::run`].

use nalgebra::{DMatrix, DVector};

use super::arrow::{sparse, sparse_memory_factor, ArrowUpdate, Sparse};
use super::derived::DerivedQuantities;
use super::extrapolation::Extrapolation;
use super::foundation::FoundationDrive;
use super::history::{HistoryError, MaterialHistory};
pub use super::observer::{
    MemoryTrace, Progress, Solution, StepObserver, StepSignals, StopReason, PROGRESS_EVERY,
};
use super::rotor;
pub use super::state::{State, StateError};
use crate::model::{Model, Rotor};
use crate::settings::{Scheme, TimeSettings, TimeStep};
use crate::simd::{Kernels, PAD};

mod drive;
mod memory;
mod outputs;
mod steady_start;

pub(crate) use memory::low_rank_factor;
use memory::{stacked_columns, MaterialMemory};
pub use steady_start::SteadyStartError;

/// How the step solves for `q_{n+1}`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepSolve {
    /// The dense fused product up to `PAD` coordinates, the arrow-structured solve above
    /// (the crate-private `time::arrow`) when the model has that structure.
    Auto,
    /// Always the dense fused product (the reference for the arrow solve).
    Dense,
}

/// Problem-derived constants and scratch buffers for stepping.
#[derive(Debug)]
pub struct Integrator<'m> {
    model: &'m Model,
    rotor: Rotor,
    settings: TimeSettings,
    /// `U = K_eff⁻¹ [−K', 4M/h + C, M, L_1, …, L_m, V_1, …]`, column-major n × cols:
    /// `q_{n+1} − q_n = U [q_n; v_n; a_n; H_1; …; c_1(t); …]` with the load coefficients `c_i`.
    update: Vec<f64>,
    /// The inner-loop kernels (vector or portable, [`crate::simd`]).
    kernels: Kernels,
    /// Rows per stored column of `update` (`PAD` for models of up to `PAD` coordinates).
    stride: usize,
    /// The input vector of `update`.
    input: Vec<f64>,
    /// Offset of the load coefficients in `input`.
    load_offset: usize,
    q_new: Vec<f64>,
    memories: Vec<MaterialMemory>,
    /// `[L_1ᵀ; L_2ᵀ; …]` (all materials' factors stacked, `Σ r_m ≤ PAD` rows, each of the n
    /// columns padded to `PAD` rows) when the step is the dense fused product: every
    /// material's `y_m = L_mᵀ q` is then one [`Kernels::padded_product`], row for row the
    /// same sums as one product per material.
    stacked_factor: Option<Vec<f64>>,
    /// The arrow-structured solve, used instead of `update` when present.
    arrow: Option<ArrowUpdate>,
    f: DVector<f64>,
    row: Vec<f64>,
    body_index: [Option<usize>; 6],
    /// Non-zeros of `B(r)` per observed point and axis (coordinates, factor).
    observed: Vec<[Sparse; 3]>,
    /// Support forces, foundation forces and strokes (SPEC §1), unless switched off.
    derived: Option<DerivedQuantities>,
    /// `[q; v; a; ∫R_1 y_1; …]` of the last step ([`StepSignals`]).
    basis: Vec<f64>,
    /// The extrapolated scheme's finer levels `h/2^i` (empty for Newmark) and the weights of
    /// all levels, this one first ([`super::extrapolation`]).
    finer: Vec<Integrator<'m>>,
    extrapolation: Option<Extrapolation>,
    /// The foundation motions (`[[base]]`), their load coefficients at `foundation_offset`
    /// of the update input ([`super::foundation`]).
    foundation: Option<FoundationDrive>,
    foundation_offset: usize,
}

/// Error building an integrator.
#[derive(Debug, thiserror::Error)]
pub enum IntegratorError {
    #[error("history of material {material}: {source}")]
    /// A material's history could not be built.
    History {
        /// Material name.
        material: String,
        /// What failed.
        source: HistoryError,
    },
    #[error("the effective stiffness is singular")]
    /// `K_eff` is singular or its inverse is not finite.
    Singular,
}

impl<'m> Integrator<'m> {
    /// An integrator of `model` under `rotor`: weights, sums of exponentials, `K_eff⁻¹` and the fused update, all sized once.
    pub fn new(
        model: &'m Model,
        rotor: Rotor,
        settings: TimeSettings,
    ) -> Result<Self, IntegratorError> {
        Self::new_with(model, rotor, settings, StepSolve::Auto)
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.settings.dt().get()
    }

    /// The speed programme.
    pub fn rotor(&self) -> &Rotor {
        &self.rotor
    }

    /// [`Integrator::new`] with a choice of the step's solve.
    pub fn new_with(
        model: &'m Model,
        rotor: Rotor,
        settings: TimeSettings,
        solve: StepSolve,
    ) -> Result<Self, IntegratorError> {
        let dt = settings.dt();
        let h = dt.get();
        let n = model.dim();
        let steps = settings.steps();
        let mut kprime = model.stiffness.clone();
        let mut keff =
            &model.stiffness + &model.mass * (4.0 / (h * h)) + &model.damping * (2.0 / h);
        let mut memories = Vec::new();
        let try_arrow = solve == StepSolve::Auto && n > PAD;
        for (mi, hs) in model.hereditary.iter().enumerate() {
            let l = if try_arrow {
                sparse_memory_factor(model, mi)
            } else {
                low_rank_factor(&hs.stiffness)
            };
            let r = l.ncols();
            let history = MaterialHistory::new(&hs.kernel, dt, r, settings.history(), steps + 1)
                .map_err(|source| IntegratorError::History {
                    material: hs.material.clone(),
                    source,
                })?;
            keff -= &hs.stiffness * history.newest_weight();
            kprime -= &hs.stiffness * history.newest_weight();
            let (lt, lt_stride) = MaterialMemory::transposed_factor(&l);
            let cols = (0..r)
                .map(|c| sparse(l.column(c).iter().copied()))
                .collect();
            memories.push(MaterialMemory {
                l,
                lt,
                lt_stride,
                history,
                cols,
                y: vec![0.0; r],
                offset: 0,
            });
        }
        let foundation = FoundationDrive::new(model, dt, settings.history(), steps + 1)
            .map_err(|(material, source)| IntegratorError::History { material, source })?;
        let mut shapes = rotor::load_vectors(model);
        let rotor_loads = shapes.len();
        shapes.extend(FoundationDrive::shapes(model));
        let arrow = if try_arrow {
            ArrowUpdate::new(model, &keff, &kprime, h, &shapes)
        } else {
            None
        };
        // K_eff is dominated by 4M/h² (condition ≈ 1 + K h²/4M), so its explicit inverse is
        // as accurate as a factorisation and lets one fused product do the whole step.
        let g = keff.try_inverse().ok_or(IntegratorError::Singular)?;
        if g.iter().any(|x| !x.is_finite()) {
            return Err(IntegratorError::Singular);
        }
        let mut blocks: Vec<DMatrix<f64>> = vec![
            -(&g * &kprime),
            &g * (&model.mass * (4.0 / h) + &model.damping),
            &g * &model.mass,
        ];
        let mut offset = 3 * n;
        for m in &mut memories {
            m.offset = offset;
            offset += m.l.ncols();
            blocks.push(&g * &m.l);
        }
        let load_offset = offset;
        let foundation_offset = load_offset + rotor_loads;
        for v in &shapes {
            let gv = &g * *v;
            blocks.push(DMatrix::from_column_slice(n, 1, gv.as_slice()));
        }
        // columns padded with zeros to PAD rows when the model is small enough
        let stride = if n <= PAD { PAD } else { n };
        let mut update = Vec::new();
        for b in &blocks {
            for c in 0..b.ncols() {
                update.extend(b.column(c).iter());
                update.extend(std::iter::repeat_n(0.0, stride - n));
            }
        }
        let cols = update.len() / stride;
        let mut body_index = [None; 6];
        for (d, slot) in body_index.iter_mut().enumerate() {
            *slot = model.body_index(d);
        }
        let factors: Vec<&DMatrix<f64>> = memories.iter().map(|m| &m.l).collect();
        let memories_width: usize = memories.iter().map(|m| m.y.len()).sum();
        let stacked_factor = (arrow.is_none() && memories.len() > 1 && memories_width <= PAD)
            .then(|| MaterialMemory::transposed_factor(&stacked_columns(&factors)).0);
        let derived = DerivedQuantities::from_factors(model, &factors);
        let foundation_width = FoundationDrive::signal_count(model);
        let observed = model
            .observers
            .iter()
            .map(|o| std::array::from_fn(|ax| sparse(o.map.row(ax).iter().copied())))
            .collect();
        let width = super::trace::channel_list(model, Some(&derived)).len();
        let (finer, extrapolation) = match settings.scheme() {
            Scheme::Newmark => (Vec::new(), None),
            Scheme::Extrapolated => {
                let e = Extrapolation::for_model(model);
                let finer = (1..e.levels())
                    .map(|i| {
                        // h/2^i is exact, and so is every level's time 2^i n · h/2^i = n h
                        let dt = TimeStep::new(h / (1u64 << i) as f64)
                            .expect("a positive step halved is positive");
                        let fine = settings.with_dt(dt).with_scheme(Scheme::Newmark);
                        Integrator::new_with(model, rotor.clone(), fine, solve)
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                (finer, Some(e))
            }
        };
        Ok(Integrator {
            model,
            rotor,
            settings,
            update,
            kernels: Kernels::detect(),
            stride,
            input: vec![0.0; cols],
            load_offset,
            q_new: vec![0.0; n],
            memories,
            stacked_factor,
            arrow,
            f: DVector::zeros(n),
            row: vec![0.0; width],
            body_index,
            observed,
            derived: Some(derived),
            basis: vec![0.0; 3 * n + memories_width + foundation_width],
            finer,
            extrapolation,
            foundation,
            foundation_offset,
        })
    }

    /// The extrapolation of the run's scheme (`None` for Newmark).
    pub fn extrapolation(&self) -> Option<&Extrapolation> {
        self.extrapolation.as_ref()
    }

    /// Number of exponentials in each hereditary material's history (0 for direct).
    pub fn history_terms(&self) -> Vec<usize> {
        self.memories.iter().map(|m| m.history.terms()).collect()
    }

    /// Achieved relative kernel error of each material's sum of exponentials (0 for direct).
    pub fn kernel_errors(&self) -> Vec<f64> {
        self.memories
            .iter()
            .map(|m| m.history.kernel_error())
            .collect()
    }

    /// `L_m` (n × r_m, `K_m = L_m L_mᵀ`) of hereditary material `m` (the order of
    /// [`Model::hereditary`]): its memory is kept in `y_m = L_mᵀ q`.
    pub fn memory_factor(&self, m: usize) -> &DMatrix<f64> {
        &self.memories[m].l
    }

    /// The state at rest at t = 0 with `a_0 = M⁻¹ f(0)`; pushes `y_0 = 0` to the histories.
    pub fn initial_state(&mut self) -> State {
        let n = self.model.dim();
        rotor::loads_into(self.model, &self.rotor, 0.0, self.f.as_mut_slice());
        let base_histories = match &mut self.foundation {
            Some(d) => d.start(self.model, &self.rotor, self.f.as_mut_slice()),
            None => Vec::new(),
        };
        let a = self
            .model
            .mass
            .clone()
            .cholesky()
            .map(|c| c.solve(&self.f))
            .unwrap_or_else(|| DVector::zeros(n));
        let mut histories = Vec::with_capacity(self.memories.len());
        for m in &mut self.memories {
            m.y.fill(0.0);
            let mut h = m.history.start();
            m.history.push(&mut h, &m.y);
            histories.push(h);
        }
        histories.extend(base_histories);
        let finer = self.finer.iter_mut().map(|f| f.initial_state()).collect();
        State {
            step: 0,
            t: 0.0,
            q: DVector::zeros(n),
            v: DVector::zeros(n),
            a,
            histories,
            finer,
        }
    }

    /// Whether `s` is a state this integrator's run can reach (a deserialised checkpoint's):
    /// the model's coordinates, a step of the run at its time (`t = n h`, to the bit), and
    /// one history per hereditary material of this run's method, window and number of
    /// exponentials, holding the step's `n + 1` values.
    pub fn check_state(&self, s: &State) -> Result<(), StateError> {
        let n = self.model.dim();
        for len in [s.q.len(), s.v.len(), s.a.len()] {
            if len != n {
                return Err(StateError::Coordinates {
                    found: len,
                    expected: n,
                });
            }
        }
        let (steps, h) = (self.settings.steps(), self.settings.dt().get());
        let t = s.step as f64 * h;
        if s.step > steps || s.t.to_bits() != t.to_bits() {
            return Err(StateError::Step {
                step: s.step,
                t: s.t,
                steps,
                dt: h,
            });
        }
        let drives = self
            .foundation
            .as_ref()
            .map_or(0, FoundationDrive::histories);
        if s.histories.len() != self.memories.len() + drives {
            return Err(StateError::Materials {
                found: s.histories.len(),
                expected: self.memories.len() + drives,
            });
        }
        if let Some(d) = &self.foundation {
            if !d.fits(&s.histories[self.memories.len()..], s.step + 1) {
                return Err(StateError::History {
                    material: "of the foundation motion".into(),
                });
            }
        }
        for ((m, hs), mat) in self
            .memories
            .iter()
            .zip(&s.histories)
            .zip(&self.model.hereditary)
        {
            if !m.history.fits(hs) || hs.len() != s.step + 1 {
                return Err(StateError::History {
                    material: mat.material.clone(),
                });
            }
        }
        if s.finer.len() != self.finer.len() {
            return Err(StateError::Levels {
                found: s.finer.len(),
                expected: self.finer.len(),
            });
        }
        for (i, (fi, fs)) in self.finer.iter().zip(&s.finer).enumerate() {
            if fs.step != s.step << (i + 1) || fs.t.to_bits() != s.t.to_bits() {
                return Err(StateError::Levels {
                    found: s.finer.len(),
                    expected: self.finer.len(),
                });
            }
            fi.check_state(fs)?;
        }
        Ok(())
    }

    /// Advance one step in place (the extrapolated scheme: every finer level `2^i` steps to
    /// the same time). Returns false if the new state is not finite.
    pub fn step(&mut self, s: &mut State) -> bool {
        let mut finite = self.own_step(s);
        for (i, (fi, fs)) in self.finer.iter_mut().zip(&mut s.finer).enumerate() {
            for _ in 0..(1usize << (i + 1)) {
                finite &= fi.own_step(fs);
            }
        }
        finite
    }

    /// This level's own step.
    fn own_step(&mut self, s: &mut State) -> bool {
        let h = self.settings.dt().get();
        let n = s.q.len();
        let t1 = (s.step + 1) as f64 * h;
        let x = &mut self.input;
        x[..n].copy_from_slice(s.q.as_slice());
        x[n..2 * n].copy_from_slice(s.v.as_slice());
        x[2 * n..3 * n].copy_from_slice(s.a.as_slice());
        for (m, hs) in self.memories.iter_mut().zip(&s.histories) {
            let r = m.y.len();
            m.history
                .integral_without_newest(hs, &mut x[m.offset..m.offset + r]);
        }
        rotor::load_coefficients(self.model, &self.rotor, t1, &mut x[self.load_offset..]);
        let nm = self.memories.len();
        if let Some(d) = &mut self.foundation {
            d.coefficients(
                self.model,
                &self.rotor,
                t1,
                &s.histories[nm..],
                &mut x[self.foundation_offset..],
            );
        }
        // Δ = U x: column-major axpy sweep over columns padded to `stride` rows, four
        // interleaved partial sums so consecutive columns do not wait on each other
        let stride = self.stride;
        let qn = &mut self.q_new;
        if let Some(ar) = &mut self.arrow {
            let x = &*x;
            let memory = self
                .memories
                .iter()
                .map(|m| (&m.cols[..], &x[m.offset..m.offset + m.y.len()]));
            ar.solve(
                s.q.as_slice(),
                s.v.as_slice(),
                s.a.as_slice(),
                memory,
                &x[self.load_offset..],
                qn,
            );
        } else if stride == PAD {
            let out = self.kernels.padded_product(&self.update, x);
            qn.copy_from_slice(&out[..n]);
        } else {
            qn.fill(0.0);
            for (col, xj) in self.update.chunks_exact(stride).zip(x.iter()) {
                for (o, c) in qn.iter_mut().zip(col) {
                    *o += c * xj;
                }
            }
        }
        // q_new holds Δ = q_{n+1} − q_n:
        // a_{n+1} = 4/h² Δ − 4/h v_n − a_n ; v_{n+1} = v_n + h/2 (a_n + a_{n+1})
        let mut finite = true;
        for (((q, v), a), &q1) in
            s.q.iter_mut()
                .zip(s.v.iter_mut())
                .zip(s.a.iter_mut())
                .zip(qn.iter())
        {
            let an = 4.0 / (h * h) * q1 - 4.0 / h * *v - *a;
            *v += 0.5 * h * (*a + an);
            *a = an;
            *q += q1;
            finite &= q.is_finite() && an.is_finite();
        }
        let sparse_factors = self.arrow.is_some();
        let stacked = self
            .stacked_factor
            .as_ref()
            .map(|lt| self.kernels.padded_product(lt, s.q.as_slice()));
        let mut at = 0;
        for (m, hs) in self.memories.iter_mut().zip(&mut s.histories) {
            let r = m.y.len();
            if let Some(y) = &stacked {
                m.y.copy_from_slice(&y[at..at + r]);
            } else if sparse_factors {
                for (y, col) in m.y.iter_mut().zip(&m.cols) {
                    *y = col.iter().map(|&(i, l)| l * s.q[i]).sum();
                }
            } else {
                m.reduce_coordinates(self.kernels, s.q.as_slice());
            }
            at += r;
            m.history.push(hs, &m.y);
        }
        if let Some(d) = &self.foundation {
            d.push(self.model, &mut s.histories[nm..]);
        }
        s.step += 1;
        s.t = t1;
        finite
    }

    /// The requested duration (s).
    pub fn duration(&self) -> f64 {
        self.settings.duration()
    }

    /// The run's time settings.
    pub fn settings(&self) -> TimeSettings {
        self.settings
    }
}

#[cfg(test)]
mod tests;
