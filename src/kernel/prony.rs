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
//! frequency band `[f_lo, f_hi]`, for export to FE. Method: `n` relaxation times
//! log-spaced over `[1/(2π f_hi c), c/(2π f_lo)]` (the band's time scales, widened by a factor
//! `c` chosen from 1, 2, 4, 10, 30 for the smallest misfit); then the moduli `g ≥ 0` by
//! non-negative least squares (Lawson–Hanson) on the relative residual
//! `(Σ gᵢ/(1 − iωτᵢ) − F(ω)) / |F(ω)|` (real and imaginary parts) at
//! [`FIT_SAMPLES`] log-spaced frequencies of the band. Terms whose `g` comes out 0 are
//! dropped. The reported misfit is `max |F_prony(ω) − F(ω)| / |F(ω)|` over
//! [`CHECK_SAMPLES`] log-spaced frequencies of the band (other points than the fit's).

use num_complex::Complex64;

use nalgebra::{DMatrix, DVector};

use super::{KernelError, KernelTerm, RelaxationKernel, MAX_TERMS};

/// Frequencies of the band at which a Prony fit is solved.
pub const FIT_SAMPLES: usize = 240;

/// Frequencies of the band at which a Prony fit's misfit is measured.
pub const CHECK_SAMPLES: usize = 2001;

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
    /// The number of terms asked for is not 1 to [`MAX_TERMS`].
    #[error("a Prony fit needs 1 to {max} terms, got {count}")]
    Terms {
        /// Terms asked for.
        count: usize,
        /// [`MAX_TERMS`].
        max: usize,
    },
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

/// A Prony series fitted to a kernel over a frequency band ([`fit_prony`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PronyFit {
    /// The series (terms with `g = 0` dropped, so possibly fewer than asked for).
    pub series: PronySeries,
    /// `max |F_prony(ω) − F(ω)| / |F(ω)|` over the band.
    pub misfit: f64,
    /// Lower end of the band (Hz).
    pub f_lo: f64,
    /// Upper end of the band (Hz).
    pub f_hi: f64,
}

/// `n` log-spaced frequencies (Hz) of `[f_lo, f_hi]`, ends included.
fn band(f_lo: f64, f_hi: f64, n: usize) -> impl Iterator<Item = f64> {
    let r = (f_hi / f_lo).ln();
    (0..n).map(move |i| {
        if n == 1 {
            (f_lo * f_hi).sqrt()
        } else {
            f_lo * (r * i as f64 / (n - 1) as f64).exp()
        }
    })
}

/// The kernel as a Prony series of (at most) `n_terms` terms over `[f_lo, f_hi]` Hz, with its
/// misfit in `F` over the band (the method is in the module documentation).
pub fn fit_prony(
    kernel: &RelaxationKernel,
    f_lo: f64,
    f_hi: f64,
    n_terms: usize,
) -> Result<PronyFit, PronyError> {
    if !(f_lo.is_finite() && f_hi.is_finite() && f_lo > 0.0 && f_hi > f_lo) {
        return Err(PronyError::Band { f_lo, f_hi });
    }
    if n_terms == 0 || n_terms > MAX_TERMS {
        return Err(PronyError::Terms {
            count: n_terms,
            max: MAX_TERMS,
        });
    }
    if !kernel.is_hereditary() {
        return Err(PronyError::Elastic);
    }
    let two_pi = 2.0 * std::f64::consts::PI;
    let omegas: Vec<f64> = band(f_lo, f_hi, FIT_SAMPLES).map(|f| two_pi * f).collect();
    let targets: Vec<Complex64> = omegas
        .iter()
        .map(|&w| kernel.fourier(Complex64::new(w, 0.0)))
        .collect();
    let mut best: Option<(f64, Vec<f64>, Vec<f64>)> = None;
    for widen in [1.0, 2.0, 4.0, 10.0, 30.0] {
        let tau: Vec<f64> = band(f_lo / widen, f_hi * widen, n_terms)
            .map(|f| 1.0 / (two_pi * f))
            .collect();
        let rows = 2 * omegas.len();
        let mut m = DMatrix::zeros(rows, n_terms);
        let mut rhs = DVector::zeros(rows);
        for (i, (&w, &t)) in omegas.iter().zip(&targets).enumerate() {
            let scale = 1.0 / t.norm();
            for (j, &tj) in tau.iter().enumerate() {
                let c = Complex64::new(1.0, 0.0) / Complex64::new(1.0, -w * tj);
                m[(2 * i, j)] = c.re * scale;
                m[(2 * i + 1, j)] = c.im * scale;
            }
            rhs[2 * i] = t.re * scale;
            rhs[2 * i + 1] = t.im * scale;
        }
        let g = nnls(&m, &rhs);
        let misfit = band_misfit(kernel, &g, &tau, f_lo, f_hi);
        if best.as_ref().is_none_or(|b| misfit < b.0) {
            best = Some((misfit, g, tau));
        }
    }
    let (misfit, g, tau) = best.expect("at least one widening tried");
    let (g, tau): (Vec<f64>, Vec<f64>) = g.iter().zip(&tau).filter(|(g, _)| **g > 0.0).unzip();
    let series = PronySeries::new(g, tau).map_err(|e| PronyError::Fitted(Box::new(e)))?;
    Ok(PronyFit {
        series,
        misfit,
        f_lo,
        f_hi,
    })
}

/// `max |Σ gᵢ/(1 − iωτᵢ) − F(ω)| / |F(ω)|` on [`CHECK_SAMPLES`] points of the band.
fn band_misfit(kernel: &RelaxationKernel, g: &[f64], tau: &[f64], f_lo: f64, f_hi: f64) -> f64 {
    band(f_lo, f_hi, CHECK_SAMPLES)
        .map(|f| {
            let w = 2.0 * std::f64::consts::PI * f;
            let exact = kernel.fourier(Complex64::new(w, 0.0));
            let p: Complex64 = g
                .iter()
                .zip(tau)
                .map(|(g, t)| g / Complex64::new(1.0, -w * t))
                .sum();
            (p - exact).norm() / exact.norm()
        })
        .fold(0.0, f64::max)
}

/// Least squares `min ‖M x − b‖` subject to `x ≥ 0` (Lawson & Hanson, *Solving Least Squares
/// Problems*, 1974, ch. 23), the unconstrained sub-problems by SVD.
fn nnls(m: &DMatrix<f64>, b: &DVector<f64>) -> Vec<f64> {
    let n = m.ncols();
    let mut x = DVector::zeros(n);
    let mut passive = vec![false; n];
    let tol = 1e-12 * m.norm() * b.norm();
    let solve_passive = |passive: &[bool]| -> DVector<f64> {
        let idx: Vec<usize> = (0..n).filter(|&j| passive[j]).collect();
        let sub = m.select_columns(&idx);
        let z = sub
            .svd(true, true)
            .solve(b, 1e-14)
            .unwrap_or_else(|_| DVector::zeros(idx.len()));
        let mut full = DVector::zeros(n);
        for (k, &j) in idx.iter().enumerate() {
            full[j] = z[k];
        }
        full
    };
    for _ in 0..(3 * n + 10) {
        let w = m.transpose() * (b - m * &x);
        let candidate = (0..n)
            .filter(|&j| !passive[j] && w[j] > tol)
            .max_by(|&i, &j| w[i].total_cmp(&w[j]));
        let Some(j) = candidate else { break };
        passive[j] = true;
        loop {
            let z = solve_passive(&passive);
            if (0..n).all(|k| !passive[k] || z[k] > 0.0) {
                x = z;
                break;
            }
            // step back to the boundary and release the variables that reached zero
            let mut alpha = 1.0f64;
            for k in 0..n {
                if passive[k] && z[k] <= 0.0 {
                    alpha = alpha.min(x[k] / (x[k] - z[k]));
                }
            }
            x = &x + (&z - &x) * alpha;
            for k in 0..n {
                if passive[k] && x[k] <= 1e-300 {
                    passive[k] = false;
                    x[k] = 0.0;
                }
            }
        }
    }
    x.iter().copied().collect()
}
