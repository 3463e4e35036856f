//! Complex natural frequencies of the hereditary model (SPEC §2): the roots of
//! `det D(ω) = 0` with `D(ω) = K − iωC − ω²M − Σ_m F_m(ω) K_m`, time factor `e^{−iωt}`
//! (decaying roots have `Im ω < 0`).
//!
//! Method: homotopy from the elastic problem. With `D_t(ω) = K − t·iωC − ω²M − t·Σ F_m K_m`,
//! `t = 0` is the elastic eigenproblem `K v = ω² M v` (exact starting roots and shapes), `t = 1`
//! the hereditary one. Each mode is followed in small steps of `t` by Newton's method on the
//! bordered system `D_t(ω) v = 0`, `cᴴ v = 1` (c = the mode's previous shape):
//! `[[D, D'v], [cᴴ, 0]] [δv; δω] = −[D v; cᴴv − 1]`. A step is accepted only if Newton
//! converges and the new shape is the continuation of the old one (MAC ≥ 0.9), never by
//! nearest frequency; otherwise the step is halved. At a semisimple repeated root (symmetric
//! machines) that system is singular; such a mode is followed again with its shape held
//! M-orthogonal to the other elastic shapes of its frequency (slack unknowns keep it square). Two modes are the same root when their
//! frequencies agree and their shapes are parallel; that is reported as an error, never twice.
//! Each root is checked: `σ_min(D(ω)) / σ_max(D(ω)) < 1e−10` (SPEC §2), certified without a
//! singular value decomposition by the bound ([`root_residual`])
//!
//! `ρ(ω, v) = ‖D(ω) v‖₂ / (‖v‖₂ · max_j ‖D(ω) e_j‖₂) ≥ σ_min(D) / σ_max(D)`
//!
//! (`σ_min ≤ ‖D v‖/‖v‖` for every v, and the largest column norm is at most `σ_max`), with v
//! the converged shape: `ρ < 1e−10` implies the SPEC condition, and a frequency that is not a
//! root, where every `‖D v‖/‖v‖ ≥ σ_min` is not small, is rejected. The bound costs one
//! product with `D`; the exact ratio is [`residual`] (dense SVD, O(n³)).
//!
//! Cost: for a model of arrow shape (absorbers couple only to the body, [`super::arrow`]) each
//! Newton step eliminates the absorber chains from the bordered system (its border row and
//! column join the body block in the hub of the elimination) and costs O(n); `D_t` and
//! `∂D_t/∂ω` are built in blocks, O(n). The elastic start (`K v = ω² M v`, dense symmetric
//! eigenproblem, O(n³)) is done once. Other models use the dense bordered LU (O(n³) a step).

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::arrow::{self, ArrowModel, Blocks};
use super::dynamic::{dynamic_stiffness_at, dynamic_stiffness_derivative_at};
use crate::model::Model;

/// One complex natural frequency.
#[derive(Debug, Clone)]
pub struct ComplexMode {
    /// `ω = ω_R + iω_I` (rad/s), `ω_R ≥ 0`.
    pub omega: Complex64,
    /// The elastic (kernels off) frequency it started from, Hz.
    pub elastic_hz: f64,
    /// Mode shape (normalised to unit Euclidean norm, largest component real).
    pub shape: DVector<Complex64>,
    /// Coordinate holding the largest share of the modal kinetic energy.
    pub dominant: usize,
    /// The root check `ρ = ‖D(ω) v‖ / (‖v‖ max_j ‖D(ω) e_j‖)` at the shape v, an upper bound
    /// of `σ_min / σ_max` of `D(ω)` (module docs); for a single coordinate `|D(ω)|` relative
    /// to the magnitudes of its terms ([`residual`]).
    pub residual: f64,
}

impl ComplexMode {
    /// Natural frequency `ω_R/2π` (Hz).
    pub fn f_hz(&self) -> f64 {
        self.omega.re / (2.0 * std::f64::consts::PI)
    }
    /// `−Im ω` (1/s).
    pub fn decay(&self) -> f64 {
        -self.omega.im
    }
    /// `−Im ω / |ω|`.
    pub fn damping_ratio(&self) -> f64 {
        if self.omega.norm() == 0.0 {
            0.0
        } else {
            -self.omega.im / self.omega.norm()
        }
    }
}

/// Why mode tracking failed.
#[derive(Debug, thiserror::Error)]
pub enum ModesError {
    #[error("mode {mode} (elastic {elastic_hz:.4} Hz) could not be followed to the hereditary model: the continuation step fell below {min_step:e} at t = {t:.6}")]
    /// A mode could not be followed from the elastic to the hereditary model.
    Lost {
        /// Index of the mode (elastic order, from 0).
        mode: usize,
        /// Its elastic frequency (Hz).
        elastic_hz: f64,
        /// Homotopy parameter where the continuation stopped.
        t: f64,
        /// The smallest step allowed.
        min_step: f64,
    },
    #[error("modes {a} and {b} converged to the same root {omega} rad/s with parallel shapes")]
    /// Two modes converged to the same root.
    Duplicate {
        /// Index of the first mode.
        a: usize,
        /// Index of the second mode.
        b: usize,
        /// The common root (rad/s).
        omega: Complex64,
    },
    #[error("root of mode {mode} at {omega} rad/s has residual ‖D v‖/(‖v‖ max_j ‖D e_j‖) = {residual:e} ≥ 1e-10 (a bound of σmin/σmax)")]
    /// A converged root fails the residual check.
    Residual {
        /// Index of the mode.
        mode: usize,
        /// The root (rad/s).
        omega: Complex64,
        /// The root check `ρ` there ([`ComplexMode::residual`]).
        residual: f64,
    },
}

/// Parameters of the mode tracking (documented defaults in [`ModeSettings::default`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeSettings {
    /// First continuation step in `t` (default 1/16).
    pub initial_step: f64,
    /// Smallest step before a mode is declared lost (default 1e−6).
    pub min_step: f64,
    /// Newton iterations per step (default 30).
    pub max_newton: usize,
    /// Shape continuity threshold (MAC) for accepting a step (default 0.9).
    pub min_mac: f64,
}

impl Default for ModeSettings {
    fn default() -> Self {
        ModeSettings {
            initial_step: 1.0 / 16.0,
            min_step: 1e-6,
            max_newton: 30,
            min_mac: 0.9,
        }
    }
}

fn d_t(model: &Model, t: f64, w: Complex64) -> DMatrix<Complex64> {
    let mut d = DMatrix::zeros(model.dim(), model.dim());
    dynamic_stiffness_at(model, t, w, &mut d);
    d
}

fn d_t_prime(model: &Model, t: f64, w: Complex64) -> DMatrix<Complex64> {
    let mut d = DMatrix::zeros(model.dim(), model.dim());
    dynamic_stiffness_derivative_at(model, t, w, &mut d);
    d
}

/// Modal assurance criterion `|aᴴb|² / (|a|²|b|²)`.
pub fn mac(a: &DVector<Complex64>, b: &DVector<Complex64>) -> f64 {
    let ab = a.dotc(b).norm_sqr();
    let d = a.norm_squared() * b.norm_squared();
    if d == 0.0 {
        0.0
    } else {
        ab / d
    }
}

/// What the tracking solves with: the arrow blocks of the model ([`super::arrow`]) when it has
/// that shape, else its dense matrices.
struct Solver<'a> {
    model: &'a Model,
    arrow: Option<ArrowModel>,
    /// `D_t` and `∂D_t/∂ω` in blocks, allocated once.
    buffers: std::cell::RefCell<Option<(Blocks<Complex64>, Blocks<Complex64>)>>,
    /// `max(‖K‖_F, 1)`, the scale of Newton's last-resort residual test.
    k_norm: f64,
}

impl<'a> Solver<'a> {
    fn new(model: &'a Model, use_arrow: bool) -> Solver<'a> {
        let arrow = if use_arrow {
            ArrowModel::new(model)
        } else {
            None
        };
        let buffers = arrow
            .as_ref()
            .map(|a| (Blocks::zeros(&a.pattern), Blocks::zeros(&a.pattern)));
        Solver {
            model,
            arrow,
            buffers: std::cell::RefCell::new(buffers),
            k_norm: model.stiffness.norm().max(1.0),
        }
    }

    /// `D_t(ω) v`.
    fn apply(&self, t: f64, w: Complex64, v: &DVector<Complex64>) -> DVector<Complex64> {
        match &self.arrow {
            Some(a) => {
                let mut b = self.buffers.borrow_mut();
                let (d, _) = b.as_mut().expect("buffers of the arrow blocks");
                a.dynamic_at(self.model, t, w, d);
                d.mul(&a.pattern, v)
            }
            None => d_t(self.model, t, w) * v,
        }
    }

    /// `D_t(ω)⁻¹ r` (`None` if `D_t(ω)` is singular).
    fn solve(&self, t: f64, w: Complex64, r: &DVector<Complex64>) -> Option<DVector<Complex64>> {
        match &self.arrow {
            Some(a) => {
                let mut b = self.buffers.borrow_mut();
                let (d, _) = b.as_mut().expect("buffers of the arrow blocks");
                a.dynamic_at(self.model, t, w, d);
                arrow::solve(&a.pattern, d, r)
            }
            None => d_t(self.model, t, w).lu().solve(r),
        }
    }

    /// `M v`.
    fn mass_mul(&self, v: &DVector<Complex64>) -> DVector<Complex64> {
        match &self.arrow {
            Some(a) => a.mass_mul(v),
            None => self.model.mass.map(|x| Complex64::new(x, 0.0)) * v,
        }
    }

    /// The root check `ρ(ω, v)` of the module docs (for one coordinate, [`residual`]).
    fn root_residual(&self, w: Complex64, v: &DVector<Complex64>) -> f64 {
        if self.model.dim() == 1 {
            return residual(self.model, w);
        }
        let (dv, col) = match &self.arrow {
            Some(a) => {
                let mut b = self.buffers.borrow_mut();
                let (d, _) = b.as_mut().expect("buffers of the arrow blocks");
                a.dynamic_at(self.model, 1.0, w, d);
                (d.mul(&a.pattern, v), d.max_column_norm(&a.pattern))
            }
            None => {
                let d = d_t(self.model, 1.0, w);
                let col = d.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
                (d * v, col)
            }
        };
        let den = v.norm() * col;
        if den == 0.0 {
            0.0
        } else {
            dv.norm() / den
        }
    }

    /// One Newton step's correction: the bordered system `[[D, U], [W, 0]] x = rhs`.
    fn bordered_step(
        &self,
        t: f64,
        w: Complex64,
        v: &DVector<Complex64>,
        slack: &DVector<Complex64>,
        c: &DVector<Complex64>,
        fixed: &[DVector<Complex64>],
    ) -> Option<DVector<Complex64>> {
        let model = self.model;
        let n = model.dim();
        let m = fixed.len();
        let mut buffers = self.buffers.borrow_mut();
        let (dv, dpv, dense) = match (&self.arrow, buffers.as_mut()) {
            (Some(a), Some((d, dp))) => {
                a.dynamic_at(model, t, w, d);
                a.derivative_at(model, t, w, dp);
                (d.mul(&a.pattern, v), dp.mul(&a.pattern, v), Err(&*d))
            }
            _ => {
                let d = d_t(model, t, w);
                let dp = d_t_prime(model, t, w);
                (&d * v, &dp * v, Ok(d))
            }
        };
        let mut r = dv;
        for (k, e) in fixed.iter().enumerate() {
            r += e * slack[k];
        }
        let mut rhs = DVector::<Complex64>::zeros(n + 1 + m);
        for i in 0..n {
            rhs[i] = -r[i];
        }
        rhs[n] = -(c.dotc(v) - 1.0);
        for (k, e) in fixed.iter().enumerate() {
            rhs[n + 1 + k] = -e.dotc(v);
        }
        match dense {
            Err(d) => {
                let a = self.arrow.as_ref().expect("the arrow blocks");
                let cols: Vec<DVector<Complex64>> =
                    std::iter::once(dpv).chain(fixed.iter().cloned()).collect();
                let rows: Vec<DVector<Complex64>> = std::iter::once(c.conjugate())
                    .chain(fixed.iter().map(|e| e.conjugate()))
                    .collect();
                arrow::solve_bordered(
                    &a.pattern,
                    d,
                    &cols,
                    &rows,
                    &DMatrix::zeros(1 + m, 1 + m),
                    &rhs,
                )
            }
            Ok(d) => {
                let mut j = DMatrix::<Complex64>::zeros(n + 1 + m, n + 1 + m);
                j.view_mut((0, 0), (n, n)).copy_from(&d);
                for r in 0..n {
                    j[(r, n)] = dpv[r];
                    j[(n, r)] = c[r].conj();
                    for (k, e) in fixed.iter().enumerate() {
                        j[(r, n + 1 + k)] = e[r];
                        j[(n + 1 + k, r)] = e[r].conj();
                    }
                }
                j.lu().solve(&rhs)
            }
        }
    }

    /// Newton on the bordered system at homotopy parameter `t`. `fixed` holds vectors `e_k`
    /// the shape must stay orthogonal to (`e_kᴴ v = 0`, with slack unknowns `s_k` in
    /// `D v + E s = 0`): this keeps the system regular at a semisimple repeated root, where
    /// the plain bordered matrix is singular because the shape may slide within the
    /// eigenspace.
    fn newton(
        &self,
        t: f64,
        w0: Complex64,
        v0: &DVector<Complex64>,
        fixed: &[DVector<Complex64>],
        max_iter: usize,
    ) -> Option<(Complex64, DVector<Complex64>)> {
        let n = self.model.dim();
        let m = fixed.len();
        let c = v0.clone() / v0.dotc(v0);
        let mut w = w0;
        let mut v = v0.clone();
        let mut slack = DVector::<Complex64>::zeros(m);
        let scale = w0.norm().max(1.0);
        for _ in 0..max_iter {
            let step = self.bordered_step(t, w, &v, &slack, &c, fixed)?;
            for r in 0..n {
                v[r] += step[r];
            }
            w += step[n];
            for k in 0..m {
                slack[k] += step[n + 1 + k];
            }
            if !w.re.is_finite() || !w.im.is_finite() {
                return None;
            }
            if step[n].norm() <= 4.0 * f64::EPSILON * scale
                && step.rows(0, n).norm() <= 1e-13 * v.norm()
            {
                return Some((w, v));
            }
        }
        // accept a converged-enough iterate only if the residual is tiny
        let r = self.apply(t, w, &v).norm() / (v.norm() * self.k_norm);
        (r < 1e-13).then_some((w, v))
    }

    /// Follow one mode from `t = 0` to `t = 1`; `Err(t)` where the step became too small.
    fn follow(
        &self,
        settings: &ModeSettings,
        w0: Complex64,
        v0: DVector<Complex64>,
        fixed: &[DVector<Complex64>],
    ) -> Result<(Complex64, DVector<Complex64>), f64> {
        let (mut t, mut h) = (0.0f64, settings.initial_step);
        let (mut w, mut v) = (w0, v0);
        while t < 1.0 {
            let tn = (t + h).min(1.0);
            match self.newton(tn, w, &v, fixed, settings.max_newton) {
                Some((wn, vn)) if mac(&vn, &v) >= settings.min_mac && wn.re > 0.0 => {
                    t = tn;
                    w = wn;
                    v = vn;
                    h = (h * 1.5).min(0.25);
                }
                _ => {
                    h *= 0.5;
                    if h < settings.min_step {
                        return Err(t);
                    }
                }
            }
        }
        Ok((w, v))
    }
}

/// The root check `ρ(ω, v) = ‖D(ω) v‖ / (‖v‖ max_j ‖D(ω) e_j‖)` of the module docs, an upper
/// bound of `σ_min / σ_max` of `D(ω)` for any `v ≠ 0` (for a single coordinate, [`residual`]).
/// O(n) for a model of arrow shape.
pub fn root_residual(model: &Model, w: Complex64, v: &DVector<Complex64>) -> f64 {
    Solver::new(model, true).root_residual(w, v)
}

/// Complex natural frequencies near given ones, each found alone, without following every
/// mode from the elastic start ([`complex_modes`]): the in-band candidates of the tuning's
/// band maximum ([`super::tuning`]). From a start ω₀, the shape of one inverse iteration
/// `v₀ = D(ω₀)⁻¹ r` (r a fixed pseudo-random vector: near a root, `D⁻¹` amplifies its shape
/// above every other) and Newton's method on the bordered system of the module docs at
/// `t = 1`; a converged root must pass the root check of [`complex_modes`] (`ρ < 1e−10`).
/// O(n) a Newton step for a model of arrow shape.
pub(crate) struct RootSearch<'a> {
    solver: Solver<'a>,
    settings: ModeSettings,
    probe: DVector<Complex64>,
}

impl<'a> RootSearch<'a> {
    /// The search on `model` (its arrow blocks built once).
    pub fn new(model: &'a Model) -> RootSearch<'a> {
        let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
        let probe = DVector::from_fn(model.dim(), |_, _| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            Complex64::new(0.5 + (s >> 11) as f64 / (1u64 << 53) as f64, 0.0)
        });
        RootSearch {
            solver: Solver::new(model, true),
            settings: ModeSettings::default(),
            probe,
        }
    }

    /// The root Newton's method converges to from `omega0` (rad/s, `D(omega0)` regular), if
    /// it converges to one with `Re ω > 0` that passes the root check.
    pub fn root_near(&self, omega0: f64) -> Option<Complex64> {
        let w0 = Complex64::new(omega0, 0.0);
        let v = self.solver.solve(1.0, w0, &self.probe)?;
        let norm = v.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        let (w, v) = self.solver.newton(
            1.0,
            w0,
            &(v / Complex64::new(norm, 0.0)),
            &[],
            self.settings.max_newton,
        )?;
        (w.re > 0.0 && self.solver.root_residual(w, &v) < 1e-10).then_some(w)
    }
}

/// `σ_min / σ_max` of `D(ω)` of the full hereditary model, by a dense singular value
/// decomposition (O(n³): the reference of [`root_residual`], which the tracking uses). For a single coordinate that ratio
/// is always 1, so there it is `|D(ω)|` relative to the sum of the magnitudes of its terms,
/// `|K| + |ω||C| + |ω|²|M| + Σ|F_m||K_m|`.
pub fn residual(model: &Model, w: Complex64) -> f64 {
    let d = d_t(model, 1.0, w);
    if model.dim() == 1 {
        let scale = model.stiffness[(0, 0)].abs()
            + w.norm() * model.damping[(0, 0)].abs()
            + w.norm_sqr() * model.mass[(0, 0)].abs()
            + model
                .hereditary
                .iter()
                .map(|h| h.kernel.fourier(w).norm() * h.stiffness[(0, 0)].abs())
                .sum::<f64>();
        return if scale == 0.0 {
            0.0
        } else {
            d[(0, 0)].norm() / scale
        };
    }
    let s = d.svd(false, false).singular_values;
    let max = s.max();
    if max == 0.0 {
        0.0
    } else {
        s.min() / max
    }
}

fn normalise(v: &DVector<Complex64>) -> DVector<Complex64> {
    let (imax, _) = v.iter().enumerate().fold((0, 0.0), |(bi, bv), (i, z)| {
        if z.norm() > bv {
            (i, z.norm())
        } else {
            (bi, bv)
        }
    });
    let phase = v[imax] / v[imax].norm();
    let norm = v.norm();
    v.map(|z| z / phase / norm)
}

/// Every complex natural frequency, one per elastic mode, ascending by elastic frequency.
/// With the default settings they are computed once per model and kept (the model's cache:
/// `validate` asks them at every speed).
pub fn complex_modes(
    model: &Model,
    settings: &ModeSettings,
) -> Result<Vec<ComplexMode>, ModesError> {
    complex_modes_observed(model, settings, &mut |_, _| {})
}

/// [`complex_modes`] reporting its progress: `progress(done, total)` before each mode is
/// followed and once at the end (`done == total`, the number of modes); the work of each mode
/// is about the same (`crate::plan::modes_work` estimates the whole).
pub fn complex_modes_observed(
    model: &Model,
    settings: &ModeSettings,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Vec<ComplexMode>, ModesError> {
    let cache = &model.cache.hereditary_modes;
    let default = *settings == ModeSettings::default();
    if let (true, Some(modes)) = (default, cache.get()) {
        progress(modes.len(), modes.len());
        return Ok(modes.clone());
    }
    let modes = track(&Solver::new(model, true), settings, progress)?;
    if default {
        let _ = cache.set(modes.clone());
    }
    Ok(modes)
}

/// [`complex_modes`] by the dense bordered LU whatever the model's shape (the reference of
/// the arrow solve).
#[cfg(test)]
pub(crate) fn complex_modes_dense(
    model: &Model,
    settings: &ModeSettings,
) -> Result<Vec<ComplexMode>, ModesError> {
    track(&Solver::new(model, false), settings, &mut |_, _| {})
}

fn track(
    solver: &Solver,
    settings: &ModeSettings,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Vec<ComplexMode>, ModesError> {
    let model = solver.model;
    let (elastic_hz, shapes) = model.elastic_modes();
    let n = model.dim();
    let fmax = elastic_hz.iter().copied().fold(0.0, f64::max);
    let mut out: Vec<ComplexMode> = Vec::with_capacity(n);
    for (j, &f0) in elastic_hz.iter().enumerate() {
        progress(j, elastic_hz.len());
        let v0 =
            DVector::from_iterator(n, shapes.column(j).iter().map(|x| Complex64::new(*x, 0.0)));
        let w0 = Complex64::new(2.0 * std::f64::consts::PI * f0, 0.0);
        // a rigid-body mode: its eigenvalue ω² is round-off, below n·ε·ω²_max
        if (2.0 * std::f64::consts::PI * f0).powi(2)
            <= (n as f64) * f64::EPSILON * (2.0 * std::f64::consts::PI * fmax).powi(2) * 16.0
        {
            // D(0) = K is singular, the root stays at ω = 0 (checked like every other root)
            let res = solver.root_residual(Complex64::new(0.0, 0.0), &v0);
            if res >= 1e-10 {
                return Err(ModesError::Residual {
                    mode: j + 1,
                    omega: Complex64::new(0.0, 0.0),
                    residual: res,
                });
            }
            out.push(ComplexMode {
                omega: Complex64::new(0.0, 0.0),
                elastic_hz: f0,
                shape: normalise(&v0),
                dominant: model.dominant_coordinate(v0.map(|z| z.re).as_slice()),
                residual: res,
            });
            continue;
        }
        // follow the mode alone; should that fail (a repeated root), follow it again kept
        // M-orthogonal to the elastic shapes of the modes that share its frequency
        let (w, v) = match solver.follow(settings, w0, v0.clone(), &[]) {
            Ok(r) => r,
            Err(t) => {
                let mass = model.mass.map(|x| Complex64::new(x, 0.0));
                let fixed: Vec<DVector<Complex64>> = (0..n)
                    .filter(|&i| i != j && (elastic_hz[i] - f0).abs() <= 1e-6 * f0)
                    .map(|i| {
                        &mass
                            * DVector::from_iterator(
                                n,
                                shapes.column(i).iter().map(|x| Complex64::new(*x, 0.0)),
                            )
                    })
                    .collect();
                if fixed.is_empty() {
                    return Err(ModesError::Lost {
                        mode: j + 1,
                        elastic_hz: f0,
                        t,
                        min_step: settings.min_step,
                    });
                }
                solver
                    .follow(settings, w0, v0, &fixed)
                    .map_err(|t| ModesError::Lost {
                        mode: j + 1,
                        elastic_hz: f0,
                        t,
                        min_step: settings.min_step,
                    })?
            }
        };
        let shape = normalise(&v);
        let energy: Vec<f64> = {
            let mv = solver.mass_mul(&shape);
            (0..n).map(|i| (shape[i].conj() * mv[i]).norm()).collect()
        };
        let dominant = (0..n)
            .max_by(|&a, &b| energy[a].total_cmp(&energy[b]))
            .unwrap_or(0);
        let res = solver.root_residual(w, &shape);
        if res >= 1e-10 {
            return Err(ModesError::Residual {
                mode: j + 1,
                omega: w,
                residual: res,
            });
        }
        out.push(ComplexMode {
            omega: w,
            elastic_hz: f0,
            shape,
            dominant,
            residual: res,
        });
    }
    progress(elastic_hz.len(), elastic_hz.len());
    for a in 0..out.len() {
        for b in a + 1..out.len() {
            let (wa, wb) = (out[a].omega, out[b].omega);
            if wa.norm() > 0.0
                && (wa - wb).norm() <= 1e-8 * wa.norm()
                && mac(&out[a].shape, &out[b].shape) > 0.99
            {
                return Err(ModesError::Duplicate {
                    a: a + 1,
                    b: b + 1,
                    omega: wa,
                });
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
