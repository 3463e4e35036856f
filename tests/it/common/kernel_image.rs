//! The Rzhanitsyn–Koltunov kernel's Fourier image `F(ω) = A Γ(α) (β − iω)^{−α}` and the
//! single-oscillator roots from mpmath at 30 digits (`tests/reference/kernel_fourier_mpmath.py`,
//! committed tables `kernel_fourier_mpmath.csv` and `sdof_roots_mpmath.csv`): the closed-form
//! frequency tests take the kernel from here, never from rheodyn's `RelaxationKernel::fourier`.

use std::collections::HashMap;
use std::sync::OnceLock;

use num_complex::Complex64;

use super::catalogue::RkParams;

fn read(file: &str) -> Vec<Vec<f64>> {
    let path = format!("{}/tests/reference/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or_else(|e| panic!("{path}: {v:?}: {e}")))
                .collect()
        })
        .collect()
}

type Key = [u64; 4];

fn key(k: &RkParams, f_hz: f64) -> Key {
    [
        k.a.to_bits(),
        k.alpha.to_bits(),
        k.beta.to_bits(),
        f_hz.to_bits(),
    ]
}

fn table() -> &'static HashMap<Key, Complex64> {
    static TABLE: OnceLock<HashMap<Key, Complex64>> = OnceLock::new();
    TABLE.get_or_init(|| {
        read("kernel_fourier_mpmath.csv")
            .into_iter()
            .map(|r| {
                let k = RkParams {
                    a: r[0],
                    alpha: r[1],
                    beta: r[2],
                };
                (key(&k, r[3]), Complex64::new(r[4], r[5]))
            })
            .collect()
    })
}

/// `F(2π f_hz)` of kernel `k` (zero for an elastic spring), from the mpmath table. A kernel or
/// frequency missing from the table is a test bug: add it to the script and regenerate.
pub fn fourier(k: Option<RkParams>, f_hz: f64) -> Complex64 {
    k.map_or(Complex64::new(0.0, 0.0), |k| {
        *table().get(&key(&k, f_hz)).unwrap_or_else(|| {
            panic!("no mpmath value of F for {k:?} at {f_hz:?} Hz in kernel_fourier_mpmath.csv")
        })
    })
}

/// The complex natural frequency ω (rad/s) of `m ω² = c0 (1 − F(ω)) − iωd` from the mpmath
/// table (`A = 0`: elastic spring).
pub fn sdof_root(m: f64, c0: f64, d: f64, k: Option<RkParams>) -> Complex64 {
    let k = k.unwrap_or(RkParams {
        a: 0.0,
        alpha: 0.0,
        beta: 0.0,
    });
    read("sdof_roots_mpmath.csv")
        .into_iter()
        .find(|r| r[..6] == [m, c0, d, k.a, k.alpha, k.beta])
        .map(|r| Complex64::new(r[6], r[7]))
        .unwrap_or_else(|| panic!("no mpmath root for m {m}, c0 {c0}, d {d}, {k:?}"))
}
