//! Prony series as FE material cards write them (SPEC §5 `prony`), both ways.
//!
//! A Prony series gives the relaxation modulus relative to the instantaneous one,
//!
//! `G(t)/G₀ = 1 − Σᵢ gᵢ (1 − e^{−t/τᵢ})`, `gᵢ > 0`, `τᵢ > 0`, `Σ gᵢ < 1`
//!
//! (Abaqus `*VISCOELASTIC, TIME=PRONY`, ANSYS `TB,PRONY`). Under the hereditary law a unit
//! elongation step relaxes as `1 − ∫₀ᵗ R`, so the series is exactly the kernel of `αᵢ = 1`
//! terms `R(t) = Σᵢ (gᵢ/τᵢ) e^{−t/τᵢ}`, i.e. `Aᵢ = gᵢ/τᵢ`, `βᵢ = 1/τᵢ`, with
//! `∫R = Σ gᵢ` ([`PronySeries::kernel`]).
//!
//! The reverse, [`fit_prony`], represents any kernel by a Prony series over a stated
//! frequency band, for export to FE.

use num_complex::Complex64;

use super::{KernelError, KernelTerm, RelaxationKernel, MAX_TERMS};

/// A Prony series `g`, `τ` (validated: equal lengths, 1 to [`MAX_TERMS`] terms, `gᵢ > 0`,
/// `τᵢ > 0`, all finite, `Σ gᵢ < 1`).
#[derive(Debug, Clone, PartialEq)]
pub struct PronySeries {
    g: Vec<f64>,
    tau_s: Vec<f64>,
}

/// Why numbers are not a Prony series, or a kernel has no Prony fit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PronyError {
    /// `g` and `tau_s` differ in length.
    #[error("g has {g} values but tau_s has {tau}: one relative modulus per relaxation time")]
    Lengths {
        /// Length of `g`.
        g: usize,
        /// Length of `tau_s`.
        tau: usize,
    },
    /// No terms, or more than [`MAX_TERMS`].
    #[error("a Prony series needs 1 to {max} terms, got {count}")]
    Count {
        /// Number of terms.
        count: usize,
        /// [`MAX_TERMS`].
        max: usize,
    },
    /// A relative modulus is not finite and > 0.
    #[error("g[{index}] must be finite and > 0, got {value}")]
    Modulus {
        /// Index from 0.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A relaxation time is not finite and > 0.
    #[error("tau_s[{index}] must be finite and > 0 (s), got {value}")]
    Time {
        /// Index from 0.
        index: usize,
        /// The value.
        value: f64,
    },
    /// `Σ g ≥ 1`: the long-term modulus `G∞ = G₀ (1 − Σ g)` would not be positive.
    #[error(
        "Σ g = {sum} must be < 1 (the long-term modulus G∞/G₀ = 1 − Σ g would not be positive)"
    )]
    Sum {
        /// `Σ gᵢ`.
        sum: f64,
    },
    /// The frequency band of a fit is not `0 < f_lo < f_hi` (finite).
    #[error("a Prony fit needs a band 0 < f_lo < f_hi (Hz), got {f_lo}, {f_hi}")]
    Band {
        /// Lower end (Hz).
        f_lo: f64,
        /// Upper end (Hz).
        f_hi: f64,
    },
    /// The kernel has no memory: nothing to fit.
    #[error("an elastic kernel has no Prony series")]
    Elastic,
    /// The fitted series is not admissible.
    #[error("the fitted Prony series is not admissible: {0}")]
    Fitted(Box<PronyError>),
}

impl PronySeries {
    /// A validated series.
    pub fn new(g: Vec<f64>, tau_s: Vec<f64>) -> Result<PronySeries, PronyError> {
        if g.len() != tau_s.len() {
            return Err(PronyError::Lengths {
                g: g.len(),
                tau: tau_s.len(),
            });
        }
        if g.is_empty() || g.len() > MAX_TERMS {
            return Err(PronyError::Count {
                count: g.len(),
                max: MAX_TERMS,
            });
        }
        for (index, &value) in g.iter().enumerate() {
            if !(value.is_finite() && value > 0.0) {
                return Err(PronyError::Modulus { index, value });
            }
        }
        for (index, &value) in tau_s.iter().enumerate() {
            if !(value.is_finite() && value > 0.0) {
                return Err(PronyError::Time { index, value });
            }
        }
        let sum: f64 = g.iter().sum();
        if sum >= 1.0 - super::INTEGRAL_MARGIN {
            return Err(PronyError::Sum { sum });
        }
        Ok(PronySeries { g, tau_s })
    }

    /// Relative moduli `gᵢ`.
    pub fn g(&self) -> &[f64] {
        &self.g
    }

    /// Relaxation times `τᵢ` (s).
    pub fn tau_s(&self) -> &[f64] {
        &self.tau_s
    }

    /// `G(t)/G₀ = 1 − Σ gᵢ (1 − e^{−t/τᵢ})`.
    pub fn relaxation(&self, t: f64) -> f64 {
        1.0 - self
            .g
            .iter()
            .zip(&self.tau_s)
            .map(|(g, tau)| g * -(-t / tau).exp_m1())
            .sum::<f64>()
    }

    /// The exactly equivalent kernel: terms `Aᵢ = gᵢ/τᵢ`, `αᵢ = 1`, `βᵢ = 1/τᵢ`.
    pub fn kernel(&self) -> Result<RelaxationKernel, KernelError> {
        RelaxationKernel::from_terms(
            self.g
                .iter()
                .zip(&self.tau_s)
                .map(|(g, tau)| KernelTerm {
                    a: g / tau,
                    alpha: 1.0,
                    beta: 1.0 / tau,
                })
                .collect(),
        )
    }

    /// `F(ω) = Σ gᵢ / (1 − iωτᵢ)`, the Fourier image of the equivalent kernel.
    pub fn fourier(&self, omega: f64) -> Complex64 {
        self.g
            .iter()
            .zip(&self.tau_s)
            .map(|(g, tau)| g / Complex64::new(1.0, -omega * tau))
            .sum()
    }
}
