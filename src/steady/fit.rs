//! The least-squares harmonic fit (module docs of [`super`], "Fit"): normal equations
//! accumulated sample by sample, so no time history is stored.

use nalgebra::DMatrix;
use num_complex::Complex64;

/// Least-squares fit of `Σ_k (a_k cos ω_k t + b_k sin ω_k t) + c + d·τ` to several channels,
/// accumulated sample by sample through the normal equations.
#[derive(Debug, Clone)]
pub struct HarmonicFit {
    omegas: Vec<f64>,
    t_mid: f64,
    t_len: f64,
    ata: DMatrix<f64>,
    aty: DMatrix<f64>,
    yty: Vec<f64>,
    basis: Vec<f64>,
    samples: usize,
}

/// The solution of a [`HarmonicFit`].
#[derive(Debug, Clone)]
pub struct FitResult {
    /// `amplitudes[channel][order] = a + i b` (`Re(Q e^{−iωt})` convention).
    pub amplitudes: Vec<Vec<Complex64>>,
    /// Constant and drift (per window length) of each channel.
    pub constant: Vec<f64>,
    /// Drift of each channel per window length.
    pub drift: Vec<f64>,
    /// RMS residual of each channel.
    pub rms_residual: Vec<f64>,
}

impl HarmonicFit {
    /// A fit of `channels` channels at circular frequencies `omegas` over the window
    /// `[t_start, t_start + t_len]` (τ is measured from its middle, in window lengths).
    pub fn new(omegas: &[f64], channels: usize, t_start: f64, t_len: f64) -> HarmonicFit {
        let p = 2 * omegas.len() + 2;
        HarmonicFit {
            omegas: omegas.to_vec(),
            t_mid: t_start + 0.5 * t_len,
            t_len: t_len.max(f64::MIN_POSITIVE),
            ata: DMatrix::zeros(p, p),
            aty: DMatrix::zeros(p, channels),
            yty: vec![0.0; channels],
            basis: vec![0.0; p],
            samples: 0,
        }
    }

    /// Add one sample of every channel at time `t`.
    pub fn add(&mut self, t: f64, y: &[f64]) {
        let p = self.basis.len();
        for (k, w) in self.omegas.iter().enumerate() {
            let (s, c) = (w * t).sin_cos();
            self.basis[2 * k] = c;
            self.basis[2 * k + 1] = s;
        }
        self.basis[p - 2] = 1.0;
        self.basis[p - 1] = (t - self.t_mid) / self.t_len;
        for c in 0..p {
            let bc = self.basis[c];
            for r in c..p {
                self.ata[(r, c)] += self.basis[r] * bc;
            }
        }
        for (j, &yj) in y.iter().enumerate() {
            for r in 0..p {
                self.aty[(r, j)] += self.basis[r] * yj;
            }
            self.yty[j] += yj * yj;
        }
        self.samples += 1;
    }

    /// Number of samples added.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Solve the normal equations (Cholesky, falling back to LU); `None` if singular (too few
    /// samples).
    pub fn solve(&self) -> Option<FitResult> {
        let p = self.basis.len();
        let mut ata = self.ata.clone();
        for c in 0..p {
            for r in c + 1..p {
                ata[(c, r)] = ata[(r, c)];
            }
        }
        let x = match ata.clone().cholesky() {
            Some(ch) => ch.solve(&self.aty),
            None => ata.clone().lu().solve(&self.aty)?,
        };
        if !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        let m = self.aty.ncols();
        let no = self.omegas.len();
        let mut out = FitResult {
            amplitudes: Vec::with_capacity(m),
            constant: Vec::with_capacity(m),
            drift: Vec::with_capacity(m),
            rms_residual: Vec::with_capacity(m),
        };
        for j in 0..m {
            let xj = x.column(j);
            out.amplitudes.push(
                (0..no)
                    .map(|k| Complex64::new(xj[2 * k], xj[2 * k + 1]))
                    .collect(),
            );
            out.constant.push(xj[p - 2]);
            out.drift.push(xj[p - 1]);
            // ‖y − A x‖² = yᵀy − 2 xᵀAᵀy + xᵀAᵀA x
            let aty = self.aty.column(j);
            let ax = &ata * xj;
            let rss = self.yty[j] - 2.0 * xj.dot(&aty) + xj.dot(&ax);
            out.rms_residual
                .push((rss.max(0.0) / self.samples.max(1) as f64).sqrt());
        }
        Some(out)
    }
}

/// Fit sampled data directly (`times[i]`, `values[i]`): the complex amplitudes at `omegas`,
/// the constant and the drift.
pub fn fit_harmonics(times: &[f64], values: &[f64], omegas: &[f64]) -> Option<FitResult> {
    let (t0, t1) = (*times.first()?, *times.last()?);
    let mut fit = HarmonicFit::new(omegas, 1, t0, t1 - t0);
    for (t, y) in times.iter().zip(values) {
        fit.add(*t, &[*y]);
    }
    fit.solve()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn fit_recovers_harmonics_constant_and_drift() {
        let (w1, w2) = (2.0 * PI * 7.0, 2.0 * PI * 14.0);
        let n = 7000;
        let times: Vec<f64> = (0..=n).map(|i| 2.0 + i as f64 * 1e-4).collect();
        let q1 = Complex64::new(0.3, -1.2);
        let q2 = Complex64::new(-0.05, 0.4);
        let vals: Vec<f64> = times
            .iter()
            .map(|&t| {
                (q1 * Complex64::from_polar(1.0, -w1 * t)).re
                    + (q2 * Complex64::from_polar(1.0, -w2 * t)).re
                    + 0.7
                    + 0.01 * (t - 2.35)
            })
            .collect();
        let r = fit_harmonics(&times, &vals, &[w1, w2]).unwrap();
        assert!((r.amplitudes[0][0] - q1).norm() < 1e-10);
        assert!((r.amplitudes[0][1] - q2).norm() < 1e-10);
        assert!((r.constant[0] - 0.7).abs() < 1e-10);
        assert!((r.drift[0] - 0.01 * 0.7).abs() < 1e-10);
        assert!(r.rms_residual[0] < 1e-6);
    }
}
