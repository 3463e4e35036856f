//! The dynamic stiffness `D(ω)`, the one core the response, the natural frequencies and the
//! steady-state cross-validation all use (SPEC §2):
//!
//! `D_t(ω) = K − t·iωC − ω²M − t·Σ_m F_m(ω) K_m`,  `F_m(ω) = A Γ(α) (β − iω)^{−α}`,
//!
//! with `t = 1` the hereditary model's `D(ω) = Σ_m [1 − F_m(ω)] K_m + K_elastic − iωC − ω²M`
//! and `t = 0` the elastic one (the homotopy parameter of [`super::modes`]); and its
//! derivative `∂D_t/∂ω = −t·iC − 2ωM − t·Σ_m F_m'(ω) K_m`. ω may be complex (natural
//! frequencies have `Im ω < 0`).

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::kernel::RelaxationKernel;
use crate::model::Model;

/// `D_t(ω)` written into `out` (n × n); `t = 1` is the hereditary model.
pub fn dynamic_stiffness_at(model: &Model, t: f64, omega: Complex64, out: &mut DMatrix<Complex64>) {
    // (iω)·t once: for t = 1 exactly iω, so D(ω) is computed as it always was
    let iwt = Complex64::i() * omega * t;
    let w2 = omega * omega;
    let n = model.dim();
    for c in 0..n {
        for r in 0..n {
            out[(r, c)] = Complex64::new(model.stiffness[(r, c)], 0.0)
                - iwt * model.damping[(r, c)]
                - w2 * model.mass[(r, c)];
        }
    }
    subtract_memory(model, out, |kernel| kernel.fourier(omega) * t);
}

/// `out −= Σ_m g(R_m) K_m`, skipping the zero entries of each `K_m`.
fn subtract_memory(
    model: &Model,
    out: &mut DMatrix<Complex64>,
    g: impl Fn(&RelaxationKernel) -> Complex64,
) {
    let n = model.dim();
    for h in &model.hereditary {
        let f = g(&h.kernel);
        for c in 0..n {
            for r in 0..n {
                let k = h.stiffness[(r, c)];
                if k != 0.0 {
                    out[(r, c)] -= f * k;
                }
            }
        }
    }
}

/// `∂D_t/∂ω` written into `out` (n × n).
pub fn dynamic_stiffness_derivative_at(
    model: &Model,
    t: f64,
    omega: Complex64,
    out: &mut DMatrix<Complex64>,
) {
    let n = model.dim();
    for c in 0..n {
        for r in 0..n {
            out[(r, c)] =
                -Complex64::i() * t * model.damping[(r, c)] - 2.0 * omega * model.mass[(r, c)];
        }
    }
    subtract_memory(model, out, |kernel| kernel.fourier_derivative(omega) * t);
}

/// `D(ω)` of the hereditary model into `out`.
pub fn dynamic_stiffness_into(model: &Model, omega: Complex64, out: &mut DMatrix<Complex64>) {
    dynamic_stiffness_at(model, 1.0, omega, out);
}

/// `D(ω)` (allocating).
///
/// ```
/// use num_complex::Complex64;
/// use rheodyn::frequency::dynamic_stiffness;
/// use rheodyn::model::{Case, Model};
/// let model = Model::build(&Case::load(std::path::Path::new("cases/sdof.toml"))?)?;
/// // at ω = 0 the memory term is ∫R: D(0) = K − Σ_m (∫R_m) K_m, the relaxed stiffness
/// let d = dynamic_stiffness(&model, Complex64::new(0.0, 0.0));
/// let relaxed = model.relaxed_stiffness();
/// assert!((d[(0, 0)].re - relaxed[(0, 0)]).abs() < 1e-9 * relaxed[(0, 0)]);
/// # Ok::<(), rheodyn::model::CaseError>(())
/// ```
pub fn dynamic_stiffness(model: &Model, omega: Complex64) -> DMatrix<Complex64> {
    let mut d = DMatrix::zeros(model.dim(), model.dim());
    dynamic_stiffness_at(model, 1.0, omega, &mut d);
    d
}

/// `dD/dω = −iC − 2ωM − Σ_m F_m'(ω) K_m` (allocating): the sensitivity of the dynamic
/// stiffness to frequency (Newton's method on `det D = 0`, `super::modes`, uses it at every
/// homotopy step).
///
/// ```
/// use num_complex::Complex64;
/// use rheodyn::frequency::{dynamic_stiffness, dynamic_stiffness_derivative};
/// use rheodyn::model::{Case, Model};
/// let model = Model::build(&Case::load(std::path::Path::new("cases/paper_machine.toml"))?)?;
/// // against a central difference of D at a complex frequency
/// let (w, h) = (Complex64::new(2.0 * std::f64::consts::PI * 50.0, -3.0), 1e-3);
/// let fd = (dynamic_stiffness(&model, w + h) - dynamic_stiffness(&model, w - h))
///     / Complex64::new(2.0 * h, 0.0);
/// let d = dynamic_stiffness_derivative(&model, w);
/// assert!((d - &fd).norm() <= 1e-6 * fd.norm());
/// # Ok::<(), rheodyn::model::CaseError>(())
/// ```
pub fn dynamic_stiffness_derivative(model: &Model, omega: Complex64) -> DMatrix<Complex64> {
    let mut d = DMatrix::zeros(model.dim(), model.dim());
    dynamic_stiffness_derivative_at(model, 1.0, omega, &mut d);
    d
}

/// The memory part `Σ_m F_m(ω) K_m` of `D(ω)` (allocating).
pub fn memory_stiffness(model: &Model, omega: Complex64) -> DMatrix<Complex64> {
    let mut m = DMatrix::zeros(model.dim(), model.dim());
    subtract_memory(model, &mut m, |kernel| -kernel.fourier(omega));
    m
}
