//! Relaxation kernels of the hereditary law and everything derived from them.
//!
//! The force of a hereditary element with elongation `Δ(t)` is
//! `−c0 [Δ(t) − ∫₀ᵗ R(t−τ) Δ(τ) dτ]` (SPEC §1). The kernels are
//!
//! * `elastic`: `R ≡ 0`;
//! * Rzhanitsyn–Koltunov: `R(t) = A e^{−βt} t^{α−1}`, `0 < α ≤ 1`, `β > 0`, `A > 0`
//!   (α = 1 is the exponential kernel of the standard linear solid).
//!
//! Closed forms used here:
//! * `∫₀^∞ R = A Γ(α) β^{−α}` (must be `< 1` for a stable, positive long-term modulus);
//! * Fourier image with time factor `e^{−iωt}`:
//!   `F(ω) = ∫₀^∞ R(s) e^{iωs} ds = A Γ(α) (β − iω)^{−α}` (principal branch), valid by
//!   analytic continuation for complex ω with `Im ω > −β`;
//!   `1 − F = 1 − Γᶜ − iΓˢ` with `Γᶜ = ∫R cos ωs`, `Γˢ = ∫R sin ωs` (the seed's eq. 5).
//!
//! Submodules: [`weights`] (product-integration weights of the kernel against hat functions),
//! [`soe`] (sum-of-exponentials approximation of the kernel tail for the fast history).

pub mod fit;
pub mod soe;
pub mod special;
pub mod weights;

use num_complex::Complex64;

pub(crate) use special::gamma;

/// A relaxation kernel `R(t)` of a hereditary material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RelaxationKernel {
    /// No memory: `R ≡ 0`.
    Elastic,
    /// `R(t) = A e^{−βt} t^{α−1}`.
    RzhanitsynKoltunov {
        /// Amplitude `A > 0` (units s^−α).
        a: f64,
        /// Singularity exponent, `0 < α ≤ 1`.
        alpha: f64,
        /// Decay rate `β > 0` (1/s).
        beta: f64,
    },
}

impl RelaxationKernel {
    /// Whether the kernel has memory at all.
    pub fn is_hereditary(&self) -> bool {
        !matches!(self, RelaxationKernel::Elastic)
    }

    /// `R(t)` for `t > 0`.
    pub fn value(&self, t: f64) -> f64 {
        match *self {
            RelaxationKernel::Elastic => 0.0,
            RelaxationKernel::RzhanitsynKoltunov { a, alpha, beta } => {
                a * (-beta * t).exp() * t.powf(alpha - 1.0)
            }
        }
    }

    /// `∫₀^∞ R(t) dt = A Γ(α) β^{−α}`: the relative loss of stiffness at infinitely slow loading.
    pub fn integral(&self) -> f64 {
        match *self {
            RelaxationKernel::Elastic => 0.0,
            RelaxationKernel::RzhanitsynKoltunov { a, alpha, beta } => {
                a * gamma(alpha) * beta.powf(-alpha)
            }
        }
    }

    /// Fourier image `F(ω) = A Γ(α) (β − iω)^{−α}` for a complex frequency ω
    /// (time factor `e^{−iωt}`; real ω is the steady-state case).
    pub fn fourier(&self, omega: Complex64) -> Complex64 {
        match *self {
            RelaxationKernel::Elastic => Complex64::new(0.0, 0.0),
            RelaxationKernel::RzhanitsynKoltunov { a, alpha, beta } => {
                let z = Complex64::new(beta, 0.0) - Complex64::i() * omega;
                a * gamma(alpha) * z.powf(-alpha)
            }
        }
    }

    /// `dF/dω = i α A Γ(α) (β − iω)^{−α−1}`.
    pub fn fourier_derivative(&self, omega: Complex64) -> Complex64 {
        match *self {
            RelaxationKernel::Elastic => Complex64::new(0.0, 0.0),
            RelaxationKernel::RzhanitsynKoltunov { a, alpha, beta } => {
                let z = Complex64::new(beta, 0.0) - Complex64::i() * omega;
                Complex64::i() * alpha * a * gamma(alpha) * z.powf(-alpha - 1.0)
            }
        }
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
            let k = RelaxationKernel::RzhanitsynKoltunov { a, alpha, beta };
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
        let k = RelaxationKernel::RzhanitsynKoltunov {
            a: 0.01,
            alpha: 0.1,
            beta: 0.05,
        };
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
        let k = RelaxationKernel::RzhanitsynKoltunov {
            a,
            alpha: 1.0,
            beta,
        };
        for &w in &[0.0, 0.5, 10.0, 300.0] {
            let f = k.fourier(Complex64::new(w, 0.0));
            let e = a / Complex64::new(beta, -w);
            assert!((f - e).norm() < 1e-15 * e.norm().max(1e-300), "{f} vs {e}");
        }
    }

    #[test]
    fn derivative_matches_finite_difference() {
        let k = RelaxationKernel::RzhanitsynKoltunov {
            a: 0.01,
            alpha: 0.1,
            beta: 0.05,
        };
        let w = Complex64::new(120.0, -3.0);
        let h = 1e-4;
        let fd = (k.fourier(w + h) - k.fourier(w - h)) / (2.0 * h);
        let d = k.fourier_derivative(w);
        assert!((fd - d).norm() < 1e-8 * d.norm(), "{fd} vs {d}");
    }
}
