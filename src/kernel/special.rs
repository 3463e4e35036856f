//! Special functions and quadrature rules shared by the kernels, weights and tests.
//!
//! * `gamma(x)`: Lanczos approximation (g = 7, n = 9, Godfrey's coefficients), with the
//!   reflection formula `Γ(x)Γ(1−x) = π / sin(πx)` below 1/2; relative error ≈ 1e−15.
//! * `gauss_legendre(n)`: nodes and weights on [−1, 1] by Newton iteration on `P_n`.
//! * `nnls` (crate-private): non-negative least squares (Prony fits, reduced exponential sums).

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

const LANCZOS_G: f64 = 7.0;
const LANCZOS: [f64; 9] = [
    0.999_999_999_999_809_9,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_1,
    -176.615_029_162_140_6,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_572e-6,
    1.505_632_735_149_311_6e-7,
];

/// The gamma function for real `x` (not a non-positive integer).
pub fn gamma(x: f64) -> f64 {
    if x < 0.5 {
        PI / ((PI * x).sin() * gamma(1.0 - x))
    } else {
        let x = x - 1.0;
        let mut s = LANCZOS[0];
        for (i, c) in LANCZOS.iter().enumerate().skip(1) {
            s += c / (x + i as f64);
        }
        let t = x + LANCZOS_G + 0.5;
        (2.0 * PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * s
    }
}

/// Gauss–Legendre nodes and weights on [−1, 1].
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        // Tricomi's initial guess, then Newton on P_n
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, dp) = legendre(n, z);
            let dz = p / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        let (_, dp) = legendre(n, z);
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    (x, w)
}

/// `(P_n(z), P_n'(z))` by the three-term recurrence.
fn legendre(n: usize, z: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, z);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
        p0 = p1;
        p1 = p2;
    }
    let dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
    (p1, dp)
}

/// Least squares `min ‖M x − b‖` subject to `x ≥ 0` (Lawson & Hanson, *Solving Least Squares
/// Problems*, 1974, ch. 23) on the columns scaled to unit norm, the unconstrained
/// sub-problems by Householder QR of the passive columns. A column that comes back
/// non-positive right after it was added (round-off at the resolution limit) is not tried
/// again.
pub(crate) fn nnls(m: &DMatrix<f64>, b: &DVector<f64>) -> Vec<f64> {
    let n = m.ncols();
    let norms: Vec<f64> = (0..n).map(|k| m.column(k).norm()).collect();
    let mut a = m.clone();
    for (k, &nk) in norms.iter().enumerate() {
        if nk > 0.0 {
            a.column_mut(k).unscale_mut(nk);
        }
    }
    let mut x = DVector::zeros(n);
    let mut passive = vec![false; n];
    let mut excluded: Vec<bool> = norms
        .iter()
        .map(|&nk| !(nk > 0.0 && nk.is_finite()))
        .collect();
    let tol = 1e-15 * b.norm();
    let solve_passive = |passive: &[bool]| -> DVector<f64> {
        let idx: Vec<usize> = (0..n).filter(|&j| passive[j]).collect();
        let qr = a.select_columns(&idx).qr();
        let mut qb = b.clone();
        qr.q_tr_mul(&mut qb);
        let z = qr
            .r()
            .solve_upper_triangular(&qb.rows(0, idx.len()).into_owned())
            .unwrap_or_else(|| DVector::zeros(idx.len()));
        let mut full = DVector::zeros(n);
        for (k, &j) in idx.iter().enumerate() {
            full[j] = z[k];
        }
        full
    };
    for _ in 0..(20 * n + 10) {
        let w = a.transpose() * (b - &a * &x);
        let candidate = (0..n)
            .filter(|&j| !passive[j] && !excluded[j] && w[j] > tol)
            .max_by(|&i, &j| w[i].total_cmp(&w[j]));
        let Some(j) = candidate else { break };
        passive[j] = true;
        let mut first = true;
        loop {
            let z = solve_passive(&passive);
            if (0..n).all(|k| !passive[k] || z[k] > 0.0) {
                x = z;
                break;
            }
            if first && z[j] <= 0.0 {
                // the new column does not help at this resolution
                passive[j] = false;
                excluded[j] = true;
                break;
            }
            first = false;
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
    x.iter()
        .zip(&norms)
        .map(|(x, nk)| if *x > 0.0 { x / nk } else { 0.0 })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_known_values() {
        // reference values from the closed forms Γ(1/2) = √π, Γ(n) = (n−1)!, and
        // Γ(0.1), Γ(0.05), Γ(0.95) from mpmath at 25 digits
        let cases = [
            (0.5, PI.sqrt()),
            (1.0, 1.0),
            (5.0, 24.0),
            (0.1, 9.513_507_698_668_732),
            (0.05, 19.470_085_311_255_51),
            (1.5, 0.886_226_925_452_758),
            (0.95, 1.031_453_317_129_032),
        ];
        for (x, g) in cases {
            let r = (gamma(x) - g).abs() / g;
            assert!(
                r < 5e-15,
                "Γ({x}) = {} but expected {g} (rel. err {r:e})",
                gamma(x)
            );
        }
    }

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in [1usize, 2, 5, 8, 16, 24] {
            let (x, w) = gauss_legendre(n);
            for deg in 0..(2 * n) {
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
                let exact = if deg % 2 == 1 {
                    0.0
                } else {
                    2.0 / (deg as f64 + 1.0)
                };
                assert!(
                    (q - exact).abs() < 1e-14 * (n as f64),
                    "n={n} deg={deg}: {q} vs {exact}"
                );
            }
        }
    }
}
