//! Relaxation kernels of the hereditary law and everything derived from them.
//!
//! The force of a hereditary element with elongation `Δ(t)` is
//! `−c0 [Δ(t) − ∫₀ᵗ R(t−τ) Δ(τ) dτ]` (SPEC §1). The kernels are
//!
//! * `elastic`: `R ≡ 0`;
//! * a sum of Rzhanitsyn–Koltunov terms (SPEC §1, "several terms"):
//!   `R(t) = Σᵢ Aᵢ e^{−βᵢt} t^{αᵢ−1}`, each term with `Aᵢ > 0`, `0 < αᵢ ≤ 1`, `βᵢ > 0`
//!   (an `αᵢ = 1` term is an exponential, i.e. a Maxwell/Prony term; one term with `α = 1` is
//!   the standard linear solid). One term is the classic single Rzhanitsyn–Koltunov kernel.
//!
//! Closed forms used here (each a sum over the terms):
//! * `∫₀^∞ R = Σᵢ Aᵢ Γ(αᵢ) βᵢ^{−αᵢ}` (must be `< 1` for a stable, positive long-term modulus);
//! * Fourier image with time factor `e^{−iωt}`:
//!   `F(ω) = ∫₀^∞ R(s) e^{iωs} ds = Σᵢ Aᵢ Γ(αᵢ) (βᵢ − iω)^{−αᵢ}` (principal branch), valid by
//!   analytic continuation for complex ω with `Im ω > −minᵢ βᵢ`;
//!   `1 − F = 1 − Γᶜ − iΓˢ` with `Γᶜ = ∫R cos ωs`, `Γˢ = ∫R sin ωs` (the seed's eq. 5).
//!
//! A kernel is validated once, at construction ([`RelaxationKernel::from_terms`]): every
//! hereditary kernel in the crate has admissible terms and `∫R < 1`. It stays `Copy`: the
//! terms live in a fixed-capacity array of at most [`MAX_TERMS`] terms ([`KernelTerms`]).
//!
//! Submodules: [`weights`] (product-integration weights of the kernel against hat functions),
//! [`soe`] (one sum-of-exponentials approximation of the whole kernel's tail for the fast
//! history), [`prony`] (Prony series `g`, `τ` as FE material cards write them, both ways).

pub mod fit;
pub mod prony;
pub mod soe;
pub mod special;
pub mod weights;

use num_complex::Complex64;

pub(crate) use special::gamma;

/// The largest number of terms a kernel may have.
pub const MAX_TERMS: usize = 16;

/// The margin below 1 that `∫R` must keep: above the rounding of Γ (Γ(1) evaluates to
/// 1 − 2.2e-16, which would let `A = β`, `α = 1`, i.e. `∫R = 1` and a zero long-term
/// stiffness, through).
pub const INTEGRAL_MARGIN: f64 = 1e-12;

/// One term `A e^{−βt} t^{α−1}` of a relaxation kernel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KernelTerm {
    /// Amplitude `A > 0` (units s^−α).
    pub a: f64,
    /// Singularity exponent, `0 < α ≤ 1` (1: an exponential term).
    pub alpha: f64,
    /// Decay rate `β > 0` (1/s).
    pub beta: f64,
}

impl KernelTerm {
    /// `A e^{−βt} t^{α−1}` for `t > 0`.
    pub fn value(&self, t: f64) -> f64 {
        self.a * (-self.beta * t).exp() * t.powf(self.alpha - 1.0)
    }

    /// `∫₀^∞ = A Γ(α) β^{−α}`.
    pub fn integral(&self) -> f64 {
        if self.alpha == 1.0 {
            return self.a / self.beta;
        }
        self.a * gamma(self.alpha) * self.beta.powf(-self.alpha)
    }

    /// `A Γ(α) (β − iω)^{−α}`.
    pub fn fourier(&self, omega: Complex64) -> Complex64 {
        let z = Complex64::new(self.beta, 0.0) - Complex64::i() * omega;
        if self.alpha == 1.0 {
            return self.a / z;
        }
        self.a * gamma(self.alpha) * z.powf(-self.alpha)
    }

    /// `i α A Γ(α) (β − iω)^{−α−1}`.
    pub fn fourier_derivative(&self, omega: Complex64) -> Complex64 {
        let z = Complex64::new(self.beta, 0.0) - Complex64::i() * omega;
        if self.alpha == 1.0 {
            return Complex64::i() * self.a / (z * z);
        }
        Complex64::i() * self.alpha * self.a * gamma(self.alpha) * z.powf(-self.alpha - 1.0)
    }

    /// Whether `A > 0`, `0 < α ≤ 1`, `β > 0` (all finite); the first violation otherwise.
    pub fn check(&self, index: usize) -> Result<(), KernelError> {
        if !(self.a.is_finite() && self.a > 0.0) {
            return Err(KernelError::Amplitude { index, a: self.a });
        }
        if !(self.alpha > 0.0 && self.alpha <= 1.0) {
            return Err(KernelError::Exponent {
                index,
                alpha: self.alpha,
            });
        }
        if !(self.beta.is_finite() && self.beta > 0.0) {
            return Err(KernelError::Decay {
                index,
                beta: self.beta,
            });
        }
        Ok(())
    }
}

/// Why terms do not make a kernel.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KernelError {
    /// No terms (the kernel without memory is [`RelaxationKernel::Elastic`]).
    #[error("a hereditary kernel needs at least one term")]
    NoTerms,
    /// More than [`MAX_TERMS`] terms.
    #[error("a kernel has at most {max} terms, got {count}")]
    TooMany {
        /// Number of terms given.
        count: usize,
        /// [`MAX_TERMS`].
        max: usize,
    },
    /// A term's amplitude is not finite and > 0.
    #[error("term {index}: A must be finite and > 0, got {a}")]
    Amplitude {
        /// Index of the term (from 0).
        index: usize,
        /// The amplitude.
        a: f64,
    },
    /// A term's exponent is outside `(0, 1]`.
    #[error("term {index}: alpha must satisfy 0 < alpha <= 1, got {alpha}")]
    Exponent {
        /// Index of the term (from 0).
        index: usize,
        /// The exponent.
        alpha: f64,
    },
    /// A term's decay rate is not finite and > 0.
    #[error("term {index}: beta must be finite and > 0 (the kernel must be integrable: ∫R = A·Γ(α)·β^(−α)), got {beta}")]
    Decay {
        /// Index of the term (from 0).
        index: usize,
        /// The decay rate.
        beta: f64,
    },
    /// `∫R ≥ 1`: the long-term stiffness would not be positive.
    #[error("∫R = Σ Aᵢ·Γ(αᵢ)·βᵢ^(−αᵢ) = {sum} = {integral:.6} must be < 1 (the long-term stiffness would not be positive): lower A or raise beta")]
    Integral {
        /// `∫R`.
        integral: f64,
        /// The sum written out with every term's numbers, e.g. `0.01·Γ(0.1)·0.05^(−0.1)`.
        sum: String,
    },
}

/// The terms of a hereditary kernel: between 1 and [`MAX_TERMS`] admissible terms with
/// `∫R < 1` (a fixed-capacity array, so that a kernel is `Copy`). Built only by
/// [`RelaxationKernel::from_terms`]; read with [`KernelTerms::as_slice`].
#[derive(Debug, Clone, Copy)]
pub struct KernelTerms {
    terms: [KernelTerm; MAX_TERMS],
    len: usize,
}

impl KernelTerms {
    /// The terms.
    pub fn as_slice(&self) -> &[KernelTerm] {
        &self.terms[..self.len]
    }
}

impl PartialEq for KernelTerms {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

/// A relaxation kernel `R(t)` of a hereditary material.
///
/// `Copy` (the terms are a fixed-capacity array of [`MAX_TERMS`]): a kernel is a small value
/// read by every element of its material, never boxed.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RelaxationKernel {
    /// No memory: `R ≡ 0`.
    Elastic,
    /// `R(t) = Σᵢ Aᵢ e^{−βᵢt} t^{αᵢ−1}` (validated terms).
    Terms(KernelTerms),
}

const NO_TERMS: [KernelTerm; 0] = [];

impl RelaxationKernel {
    /// A kernel of the given terms: each term admissible (`A > 0`, `0 < α ≤ 1`, `β > 0`, all
    /// finite), at most [`MAX_TERMS`] of them, and `∫R = Σ Aᵢ Γ(αᵢ) βᵢ^{−αᵢ} < 1` (with the
    /// margin [`INTEGRAL_MARGIN`]).
    pub fn from_terms(terms: Vec<KernelTerm>) -> Result<RelaxationKernel, KernelError> {
        if terms.is_empty() {
            return Err(KernelError::NoTerms);
        }
        if terms.len() > MAX_TERMS {
            return Err(KernelError::TooMany {
                count: terms.len(),
                max: MAX_TERMS,
            });
        }
        for (i, t) in terms.iter().enumerate() {
            t.check(i)?;
        }
        let integral: f64 = terms.iter().map(KernelTerm::integral).sum();
        if integral.is_nan() || integral >= 1.0 - INTEGRAL_MARGIN {
            let sum = terms
                .iter()
                .map(|t| format!("{}·Γ({})·{}^(−{})", t.a, t.alpha, t.beta, t.alpha))
                .collect::<Vec<_>>()
                .join(" + ");
            return Err(KernelError::Integral { integral, sum });
        }
        let mut arr = [KernelTerm {
            a: 0.0,
            alpha: 0.0,
            beta: 0.0,
        }; MAX_TERMS];
        arr[..terms.len()].copy_from_slice(&terms);
        Ok(RelaxationKernel::Terms(KernelTerms {
            terms: arr,
            len: terms.len(),
        }))
    }

    /// The one-term kernel `A e^{−βt} t^{α−1}` (validated as [`RelaxationKernel::from_terms`]).
    pub fn single(a: f64, alpha: f64, beta: f64) -> Result<RelaxationKernel, KernelError> {
        Self::from_terms(vec![KernelTerm { a, alpha, beta }])
    }

    /// The terms (none for the elastic kernel).
    pub fn terms(&self) -> &[KernelTerm] {
        match self {
            RelaxationKernel::Elastic => &NO_TERMS,
            RelaxationKernel::Terms(t) => t.as_slice(),
        }
    }

    /// Whether the kernel has memory at all.
    pub fn is_hereditary(&self) -> bool {
        !matches!(self, RelaxationKernel::Elastic)
    }

    /// `R(t)` for `t > 0`.
    pub fn value(&self, t: f64) -> f64 {
        self.terms().iter().map(|k| k.value(t)).sum()
    }

    /// `∫₀^∞ R(t) dt = Σᵢ Aᵢ Γ(αᵢ) βᵢ^{−αᵢ}`: the relative loss of stiffness at infinitely slow
    /// loading.
    pub fn integral(&self) -> f64 {
        self.terms().iter().map(KernelTerm::integral).sum()
    }

    /// Fourier image `F(ω) = Σᵢ Aᵢ Γ(αᵢ) (βᵢ − iω)^{−αᵢ}` for a complex frequency ω
    /// (time factor `e^{−iωt}`; real ω is the steady-state case).
    pub fn fourier(&self, omega: Complex64) -> Complex64 {
        self.terms()
            .iter()
            .fold(Complex64::new(0.0, 0.0), |s, k| s + k.fourier(omega))
    }

    /// `dF/dω = Σᵢ i αᵢ Aᵢ Γ(αᵢ) (βᵢ − iω)^{−αᵢ−1}`.
    pub fn fourier_derivative(&self, omega: Complex64) -> Complex64 {
        self.terms().iter().fold(Complex64::new(0.0, 0.0), |s, k| {
            s + k.fourier_derivative(omega)
        })
    }

    /// The complex stiffness factor `1 − F(ω)` at a real circular frequency.
    pub fn complex_modulus(&self, omega: f64) -> Complex64 {
        Complex64::new(1.0, 0.0) - self.fourier(Complex64::new(omega, 0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Γᶜ and Γˢ by direct numerical quadrature: the substitution `s = u^{1/α}` removes the
    /// singularity, `∫₀^∞ A e^{−βs} s^{α−1} g(s) ds = (A/α) ∫₀^∞ e^{−β u^{1/α}} g(u^{1/α}) du`,
    /// integrated with composite Gauss–Legendre on a fine graded grid.
    fn direct_transform(a: f64, alpha: f64, beta: f64, omega: f64) -> (f64, f64) {
        // integrate in s directly on [0, S] with s = S x^p grading (p = 1/alpha makes the
        // integrand smooth in x), then [S, ∞) is negligible when e^{-βS} is tiny.
        let s_max = 60.0 / beta;
        let p = 1.0 / alpha;
        let panels = 200_000usize;
        let (gx, gw) = special::gauss_legendre(8);
        let (mut c, mut s) = (0.0, 0.0);
        for k in 0..panels {
            let x0 = k as f64 / panels as f64;
            let x1 = (k + 1) as f64 / panels as f64;
            for (xi, wi) in gx.iter().zip(&gw) {
                let x = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * xi;
                let w = 0.5 * (x1 - x0) * wi;
                // s = S x^p, ds = S p x^{p-1} dx; s^{α-1} ds = S^α p x^{pα - 1} dx = S^α p dx
                let sv = s_max * x.powf(p);
                let f = a * (-beta * sv).exp() * s_max.powf(alpha) * p * w;
                c += f * (omega * sv).cos();
                s += f * (omega * sv).sin();
            }
        }
        (c, s)
    }

    #[test]
    fn fourier_image_matches_direct_cosine_and_sine_transforms() {
        for &(a, alpha, beta, f_hz) in &[
            (0.01, 0.1, 0.05, 50.0),
            (0.001, 0.05, 0.025, 18.79),
            (0.05, 0.5, 1.0, 3.0),
            (0.2, 1.0, 2.0, 0.7),
        ] {
            let k = RelaxationKernel::single(a, alpha, beta).unwrap();
            let omega = 2.0 * std::f64::consts::PI * f_hz;
            let f = k.fourier(Complex64::new(omega, 0.0));
            let (gc, gs) = direct_transform(a, alpha, beta, omega);
            let scale = k.integral();
            assert!(
                (f.re - gc).abs() < 1e-7 * scale && (f.im - gs).abs() < 1e-7 * scale,
                "F({f_hz} Hz) = {f} but direct Γᶜ = {gc}, Γˢ = {gs} (α = {alpha})"
            );
        }
    }

    #[test]
    fn integral_is_the_zero_frequency_image() {
        let k = RelaxationKernel::single(0.01, 0.1, 0.05).unwrap();
        let f0 = k.fourier(Complex64::new(0.0, 0.0));
        assert!((f0.re - k.integral()).abs() < 1e-15 && f0.im == 0.0);
        // paper's mount kernel: A Γ(0.1) 0.05^(-0.1) = 0.01 · 9.513507698668732 · 1.349282...
        let expect = 0.01 * 9.513_507_698_668_732 * 0.05f64.powf(-0.1);
        assert!((k.integral() - expect).abs() < 1e-15);
    }

    #[test]
    fn exponential_kernel_image_is_rational() {
        // α = 1: F = A/(β − iω)
        let (a, beta) = (0.3, 2.0);
        let k = RelaxationKernel::single(a, 1.0, beta).unwrap();
        for &w in &[0.0, 0.5, 10.0, 300.0] {
            let f = k.fourier(Complex64::new(w, 0.0));
            let e = a / Complex64::new(beta, -w);
            assert!((f - e).norm() < 1e-15 * e.norm().max(1e-300), "{f} vs {e}");
        }
    }

    #[test]
    fn derivative_matches_finite_difference() {
        let k = RelaxationKernel::single(0.01, 0.1, 0.05).unwrap();
        let w = Complex64::new(120.0, -3.0);
        let h = 1e-4;
        let fd = (k.fourier(w + h) - k.fourier(w - h)) / (2.0 * h);
        let d = k.fourier_derivative(w);
        assert!((fd - d).norm() < 1e-8 * d.norm(), "{fd} vs {d}");
    }
}
