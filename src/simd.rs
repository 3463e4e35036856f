//! The hot inner loops of the time domain, in one place, with one run-time dispatch.
//!
//! Each kernel is written once, generic over whether it uses fused multiply-adds
//! (`const FMA: bool`), and compiled twice: a portable instance (plain `a + b·c`, whatever the
//! processor) and, on x86_64, an instance inside a `#[target_feature(enable = "avx2,fma")]`
//! function, where the fixed-length loops vectorise to 256-bit FMA instructions. [`Kernels`]
//! is the choice between them, made once ([`Kernels::detect`]) and carried by the fast history
//! and the integrator; every call goes through its methods, the only `unsafe` in the crate.
//!
//! The two instances compute the same sums in the same order; they differ only in the
//! rounding of the fused multiply-adds (one rounding instead of two per term), so they agree
//! to round-off (the tests below run both, whatever processor detection would pick).
//!
//! **Forcing the portable path:** the environment variable `RHEODYN_SIMD=off` (also `0`,
//! `false`, `no`, `scalar`, `portable`) makes [`Kernels::detect`] choose the portable kernels
//! even where AVX2 and FMA exist (read once per process), so that CI can run them on any
//! machine.

use std::sync::OnceLock;

/// Column padding of the integrator's fused update (fixed-length inner loops vectorise).
pub(crate) const PAD: usize = 16;

/// Which instance of the kernels to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Kernels {
    avx2_fma: bool,
}

impl Kernels {
    /// The portable kernels (any processor).
    pub(crate) const PORTABLE: Kernels = Kernels { avx2_fma: false };

    /// The fastest kernels this processor runs, unless `RHEODYN_SIMD=off` (module docs).
    pub(crate) fn detect() -> Kernels {
        static CHOICE: OnceLock<Kernels> = OnceLock::new();
        *CHOICE.get_or_init(|| {
            let forced_off = std::env::var("RHEODYN_SIMD").is_ok_and(|v| {
                matches!(
                    v.trim().to_ascii_lowercase().as_str(),
                    "off" | "0" | "false" | "no" | "scalar" | "portable"
                )
            });
            if forced_off {
                Kernels::PORTABLE
            } else {
                Kernels::vector().unwrap_or(Kernels::PORTABLE)
            }
        })
    }

    /// The AVX2 + FMA kernels, if this processor has both.
    pub(crate) fn vector() -> Option<Kernels> {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return Some(Kernels { avx2_fma: true });
            }
        }
        None
    }

    /// Whether these are the vector kernels.
    #[cfg(test)]
    pub(crate) fn is_vector(self) -> bool {
        self.avx2_fma
    }
}

/// Defines, for each kernel body `fn body<const FMA: bool>(…)`, its AVX2 + FMA instance (in
/// `mod avx2`, compiled with those target features) and the [`Kernels`] method that runs one
/// or the other: the only dispatch and the only `unsafe` of the crate.
macro_rules! kernels {
    ($($(#[$doc:meta])* fn $name:ident = $body:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        impl Kernels {
            $(
                $(#[$doc])*
                #[inline]
                pub(crate) fn $name(self, $($arg: $ty),*) -> $ret {
                    #[cfg(target_arch = "x86_64")]
                    if self.avx2_fma {
                        // SAFETY: a `Kernels` with `avx2_fma` set is only made by
                        // `Kernels::vector`, after AVX2 and FMA were detected on this processor.
                        return unsafe { avx2::$name($($arg),*) };
                    }
                    $body::<false>($($arg),*)
                }
            )*
        }

        /// The AVX2 + FMA instances: the generic bodies compiled with those features enabled.
        #[cfg(target_arch = "x86_64")]
        mod avx2 {
            use super::*;
            $(
                #[target_feature(enable = "avx2,fma")]
                pub(super) fn $name($($arg: $ty),*) -> $ret {
                    $body::<true>($($arg),*)
                }
            )*
        }
    };
}

kernels! {
    /// `t_k ← g_k t_k + ca_k yn + cb_k yo` for every term, returning `Σ_k t_k` (the fast
    /// history's exponential tail update, [`crate::time::history`]).
    fn tail_update = tail_update_body(
        st: &mut [f64], g: &[f64], ca: &[f64], cb: &[f64], yn: f64, yo: f64
    ) -> f64;
    /// `Σ w_i x_i` (the fast history's local window).
    fn dot = dot_body(w: &[f64], x: &[f64]) -> f64;
    /// `U x` for `U` stored as columns of [`PAD`] rows (the integrator's fused step).
    fn padded_product = padded_product_body(update: &[f64], x: &[f64]) -> [f64; PAD];
    /// `acc[i·m + j] += φ_i y_j` for every basis value `φ_i` and channel `j` (`m = y.len()`;
    /// the order tracker's per-step sums, [`crate::evaluation::tracking`]).
    fn outer_accumulate = outer_accumulate_body(acc: &mut [f64], y: &[f64], phi: &[f64]) -> ();
}

/// The outer-product accumulation: one elementwise multiply-add pass per basis value.
#[inline(always)]
fn outer_accumulate_body<const FMA: bool>(acc: &mut [f64], y: &[f64], phi: &[f64]) {
    let m = y.len();
    for (row, &p) in acc.chunks_exact_mut(m).zip(phi) {
        for (a, &v) in row.iter_mut().zip(y) {
            *a = if FMA { p.mul_add(v, *a) } else { *a + p * v };
        }
    }
}

/// The tail update: an elementwise pass (vectorises fully) and a sum with eight independent
/// accumulators.
#[inline(always)]
fn tail_update_body<const FMA: bool>(
    st: &mut [f64],
    g: &[f64],
    ca: &[f64],
    cb: &[f64],
    yn: f64,
    yo: f64,
) -> f64 {
    let n = st.len();
    let (g, ca, cb) = (&g[..n], &ca[..n], &cb[..n]);
    for k in 0..n {
        st[k] = if FMA {
            g[k].mul_add(st[k], ca[k].mul_add(yn, cb[k] * yo))
        } else {
            g[k] * st[k] + ca[k] * yn + cb[k] * yo
        };
    }
    sum8(st)
}

/// Sum with eight independent accumulators (two AVX registers, vertical adds only).
#[inline(always)]
fn sum8(x: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let c8 = x.chunks_exact(8);
    let rest = c8.remainder();
    for c in c8 {
        for i in 0..8 {
            acc[i] += c[i];
        }
    }
    let mut s = ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
    for v in rest {
        s += v;
    }
    s
}

/// `Σ w_i x_i` with eight accumulators.
#[inline(always)]
fn dot_body<const FMA: bool>(w: &[f64], x: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let (w8, x8) = (w.chunks_exact(8), x.chunks_exact(8));
    let (wr, xr) = (w8.remainder(), x8.remainder());
    for (w, x) in w8.zip(x8) {
        for i in 0..8 {
            acc[i] = if FMA {
                w[i].mul_add(x[i], acc[i])
            } else {
                acc[i] + w[i] * x[i]
            };
        }
    }
    let mut sum = ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
    for (w, x) in wr.iter().zip(xr) {
        sum += w * x;
    }
    sum
}

/// `U x` for columns of `PAD` rows, with four interleaved partial sums.
#[inline(always)]
fn padded_product_body<const FMA: bool>(update: &[f64], x: &[f64]) -> [f64; PAD] {
    let mut acc = [[0.0f64; PAD]; 4];
    for (j, (col, xj)) in update.chunks_exact(PAD).zip(x.iter()).enumerate() {
        let a = &mut acc[j & 3];
        for i in 0..PAD {
            a[i] = if FMA {
                col[i].mul_add(*xj, a[i])
            } else {
                a[i] + col[i] * xj
            };
        }
    }
    let mut out = [0.0; PAD];
    for i in 0..PAD {
        out[i] = (acc[0][i] + acc[1][i]) + (acc[2][i] + acc[3][i]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random numbers in [−1, 1) (SplitMix64).
    fn numbers(seed: u64, n: usize) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
                let mut z = s;
                z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                z ^= z >> 31;
                (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    /// Both instances where this processor has AVX2 + FMA, else the portable one alone (and
    /// the FMA body run directly, which is the same arithmetic without the vector units).
    fn pairs() -> Vec<(&'static str, Kernels)> {
        let mut v = vec![("portable", Kernels::PORTABLE)];
        match Kernels::vector() {
            Some(k) => v.push(("avx2+fma", k)),
            None => eprintln!("this processor has no AVX2+FMA: only the portable kernels run"),
        }
        v
    }

    /// `|a − b| ≤ (n + 8) ε Σ|terms|`: the worst-case bound on the difference of two
    /// orderings and roundings (fused or not) of a sum of `n` products.
    fn agree(a: f64, b: f64, n: usize, magnitude: f64, what: &str) {
        assert!(
            (a - b).abs() <= (n + 8) as f64 * f64::EPSILON * magnitude,
            "{what}: {a:e} vs {b:e} (magnitude {magnitude:e})"
        );
    }

    #[test]
    fn dot_paths_agree_to_round_off() {
        for n in [0, 1, 7, 8, 9, 31, 32, 33, 75] {
            let w = numbers(1 + n as u64, n);
            let x = numbers(100 + n as u64, n);
            let magnitude: f64 = w.iter().zip(&x).map(|(a, b)| (a * b).abs()).sum::<f64>();
            let exact: f64 = w.iter().zip(&x).map(|(a, b)| a * b).sum();
            let fma_body = dot_body::<true>(&w, &x);
            agree(fma_body, exact, n, magnitude, "FMA body vs naive sum");
            for (name, k) in pairs() {
                agree(k.dot(&w, &x), exact, n, magnitude, name);
                agree(k.dot(&w, &x), fma_body, n, magnitude, name);
            }
        }
    }

    #[test]
    fn tail_update_paths_agree_to_round_off() {
        for n in [1, 8, 13, 56, 68] {
            let g: Vec<f64> = numbers(3, n).iter().map(|v| 0.5 + 0.5 * v.abs()).collect();
            let ca = numbers(4, n);
            let cb = numbers(5, n);
            let st0 = numbers(6, n);
            let (yn, yo) = (0.37, -1.25);
            let expect: Vec<f64> = (0..n)
                .map(|k| g[k] * st0[k] + ca[k] * yn + cb[k] * yo)
                .collect();
            let magnitude: f64 = (0..n)
                .map(|k| (g[k] * st0[k]).abs() + (ca[k] * yn).abs() + (cb[k] * yo).abs())
                .sum();
            let mut results = Vec::new();
            for (name, k) in pairs() {
                let mut st = st0.clone();
                let sum = k.tail_update(&mut st, &g, &ca, &cb, yn, yo);
                for (s, e) in st.iter().zip(&expect) {
                    agree(*s, *e, 3, magnitude, name);
                }
                agree(sum, expect.iter().sum(), 3 * n, magnitude, name);
                results.push(sum);
            }
            let mut st = st0.clone();
            let fma = tail_update_body::<true>(&mut st, &g, &ca, &cb, yn, yo);
            for r in results {
                agree(r, fma, 3 * n, magnitude, "vector vs portable");
            }
        }
    }

    #[test]
    fn padded_product_paths_agree_to_round_off() {
        let cols = 41;
        let u = numbers(7, cols * PAD);
        let x = numbers(8, cols);
        let mut expect = [0.0; PAD];
        let mut magnitude = [0.0; PAD];
        for (j, col) in u.chunks_exact(PAD).enumerate() {
            for i in 0..PAD {
                expect[i] += col[i] * x[j];
                magnitude[i] += (col[i] * x[j]).abs();
            }
        }
        let fma = padded_product_body::<true>(&u, &x);
        for (name, k) in pairs() {
            let got = k.padded_product(&u, &x);
            for i in 0..PAD {
                agree(got[i], expect[i], cols, magnitude[i], name);
                agree(got[i], fma[i], cols, magnitude[i], name);
            }
        }
    }

    #[test]
    fn outer_accumulate_paths_agree_to_round_off() {
        let (m, q) = (37, 5);
        let y = numbers(9, m);
        let phi = numbers(10, q);
        let start = numbers(11, m * q);
        for (name, k) in pairs() {
            let mut acc = start.clone();
            k.outer_accumulate(&mut acc, &y, &phi);
            for i in 0..q {
                for j in 0..m {
                    let want = start[i * m + j] + phi[i] * y[j];
                    let scale = start[i * m + j].abs() + (phi[i] * y[j]).abs();
                    agree(acc[i * m + j], want, 2, scale, name);
                }
            }
        }
    }

    #[test]
    fn the_portable_path_can_be_forced() {
        assert!(!Kernels::PORTABLE.is_vector());
        // `detect` honours RHEODYN_SIMD=off: the process-wide choice is read once, so check
        // it against the environment this test process was started with
        let off = std::env::var("RHEODYN_SIMD").is_ok_and(|v| v.eq_ignore_ascii_case("off"));
        if off {
            assert_eq!(Kernels::detect(), Kernels::PORTABLE);
        } else {
            assert_eq!(
                Kernels::detect(),
                Kernels::vector().unwrap_or(Kernels::PORTABLE)
            );
        }
    }
}
