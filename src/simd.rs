//! The hot inner loops of the time domain, in one place, with one run-time dispatch.
//!
//! Each kernel is written once, generic over whether it uses fused multiply-adds
//! (`const FMA: bool`), and compiled twice: a portable instance (plain `a + b·c`, whatever the
//! processor) and, on x86_64, an instance inside a `#[target_feature(enable = "avx2,fma")]`
//! function, where the fixed-length loops vectorise to 256-bit FMA instructions. [`Kernels`]
//! is the choice between them, made once ([`Kernels::detect`]) and carried by the fast history
//! and the integrator; every call goes through its methods, the only `unsafe` in the crate.
//!
//! Three kernels, the ones a step spends most in, have their vector instance written with
//! the AVX2 intrinsics instead ([`Kernels::tail_push`], [`Kernels::window_sums`],
//! [`Kernels::padded_product`]): compiled from the generic bodies, the autovectoriser
//! interleaved a tail push's coordinates with shuffles and kept the product's partial sums on
//! the stack (`perf annotate`), and each ran at about half the speed. The intrinsics read and
//! write only exact chunks of slices (each `unsafe` block says which), and keep the generic
//! body's order of summation.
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
/// or the other (the hand-written instances dispatch the same way, below).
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
    /// `acc[i·m + j] += φ_i y_j` for every basis value `φ_i` and channel `j` (`m = y.len()`;
    /// the order tracker's per-step sums, [`crate::evaluation::tracking`]).
    fn outer_accumulate = outer_accumulate_body(acc: &mut [f64], y: &[f64], phi: &[f64]) -> ();
}

impl Kernels {
    /// The fast history's tail push ([`crate::time::history`]): for every coordinate `d` and
    /// term `k`, `u_{d,k} ← g_k u_{d,k} + v_d` with `v_d = ring[d·stride + at]`, and
    /// `out[d] = Σ_k e_k u_{d,k}` (`u` in the layout of [`tail_index`], `g.len() = e.len()`
    /// a multiple of [`TAIL_BLOCK`], `out.len()` the number of coordinates).
    ///
    /// The vector instance is written with the AVX2 intrinsics (`tail_push_avx2`): compiled
    /// from the generic body, the autovectoriser interleaves the coordinates of a group with
    /// shuffles and runs at about half the speed.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn tail_push(
        self,
        u: &mut [f64],
        g: &[f64],
        e: &[f64],
        ring: &[f64],
        stride: usize,
        at: usize,
        out: &mut [f64],
    ) {
        tail_push_check(u, g, e, ring, stride, at, out);
        #[cfg(target_arch = "x86_64")]
        if self.avx2_fma {
            // SAFETY: a `Kernels` with `avx2_fma` set is only made by `Kernels::vector`, after
            // AVX2 and FMA were detected on this processor.
            return unsafe { tail_push_avx2(u, g, e, ring, stride, at, out) };
        }
        tail_push_body::<false>(u, g, e, ring, stride, at, out)
    }
}

impl Kernels {
    /// The fast history's memory integrals ([`crate::time::history`]): for every coordinate
    /// `d`, `out[d] = Σ_i w_i ring[d·stride + start + i] + tail[d]` (the window's dot and the
    /// tail's sum). The vector instance is written with the intrinsics, for the reason of
    /// [`Kernels::tail_push`].
    #[inline]
    pub(crate) fn window_sums(
        self,
        w: &[f64],
        ring: &[f64],
        stride: usize,
        start: usize,
        tail: &[f64],
        out: &mut [f64],
    ) {
        let dim = out.len();
        assert!(
            tail.len() == dim && (dim == 0 || (dim - 1) * stride + start + w.len() <= ring.len())
        );
        #[cfg(target_arch = "x86_64")]
        if self.avx2_fma {
            // SAFETY: as for `tail_push`.
            return unsafe { window_sums_avx2(w, ring, stride, start, tail, out) };
        }
        window_sums_body::<false>(w, ring, stride, start, tail, out)
    }
}

/// The window sums with AVX2 + FMA: per coordinate, blocks of eight taps into two 4-wide
/// sums, in the order of [`dot_body`] (the remainder last, one by one).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn window_sums_avx2(
    w: &[f64],
    ring: &[f64],
    stride: usize,
    start: usize,
    tail: &[f64],
    out: &mut [f64],
) {
    use std::arch::x86_64::*;
    let n = w.len();
    let window = |d: usize| &ring[d * stride + start..d * stride + start + n];
    // one block of eight taps into the two sums
    macro_rules! taps {
        ($wb:expr, $xb:expr, $lo:ident, $hi:ident) => {{
            let (wb, xb): (&[f64], &[f64]) = ($wb, $xb);
            assert!(wb.len() == 8 && xb.len() == 8);
            // SAFETY: `wb` and `xb` hold eight values each (asserted), read as two runs of
            // four from their starts.
            unsafe {
                $lo = _mm256_fmadd_pd(
                    _mm256_loadu_pd(wb.as_ptr()),
                    _mm256_loadu_pd(xb.as_ptr()),
                    $lo,
                );
                $hi = _mm256_fmadd_pd(
                    _mm256_loadu_pd(wb.as_ptr().add(4)),
                    _mm256_loadu_pd(xb.as_ptr().add(4)),
                    $hi,
                );
            }
        }};
    }
    let finish = |lo, hi, x: &[f64], t: f64| {
        let mut sum = pair_sum(lo, hi);
        let rest = n - n % 8;
        for (a, b) in w[rest..].iter().zip(&x[rest..]) {
            sum += a * b;
        }
        sum + t
    };
    // coordinates two at a time (four independent sums), each summed as alone
    let dim = out.len();
    let z = _mm256_setzero_pd();
    let mut d = 0;
    while d < dim {
        let x0 = window(d);
        let (mut lo0, mut hi0) = (z, z);
        if d + 1 < dim {
            let x1 = window(d + 1);
            let (mut lo1, mut hi1) = (z, z);
            for ((wb, xb0), xb1) in w
                .chunks_exact(8)
                .zip(x0.chunks_exact(8))
                .zip(x1.chunks_exact(8))
            {
                taps!(wb, xb0, lo0, hi0);
                taps!(wb, xb1, lo1, hi1);
            }
            out[d] = finish(lo0, hi0, x0, tail[d]);
            out[d + 1] = finish(lo1, hi1, x1, tail[d + 1]);
            d += 2;
        } else {
            for (wb, xb0) in w.chunks_exact(8).zip(x0.chunks_exact(8)) {
                taps!(wb, xb0, lo0, hi0);
            }
            out[d] = finish(lo0, hi0, x0, tail[d]);
            d += 1;
        }
    }
}

/// `((a0+a4)+(a1+a5)) + ((a2+a6)+(a3+a7))` of the lanes `a0..a3` of `lo` and `a4..a7` of
/// `hi`: the portable bodies' order of an eight-accumulator sum.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn pair_sum(lo: std::arch::x86_64::__m256d, hi: std::arch::x86_64::__m256d) -> f64 {
    use std::arch::x86_64::*;
    let s = _mm256_add_pd(lo, hi);
    let mut lanes = [0.0f64; 4];
    // SAFETY: `lanes` holds four values.
    unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), s) };
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3])
}

/// The sizes every instance of the tail push relies on.
fn tail_push_check(
    u: &[f64],
    g: &[f64],
    e: &[f64],
    ring: &[f64],
    stride: usize,
    at: usize,
    out: &[f64],
) {
    let (kp, dim) = (g.len(), out.len());
    assert!(kp % TAIL_BLOCK == 0 && e.len() == kp && u.len() == dim * kp);
    assert!(dim == 0 || (dim - 1) * stride + at < ring.len());
}

/// The tail push with AVX2 + FMA: per coordinate and block of eight terms, two 4-wide
/// multiply-adds for the states and two for the sums, in the order of [`tail_push_body`]
/// (lane `i` of the two sums is term `i` of every block), so that both instances differ only
/// in the fused rounding.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn tail_push_avx2(
    u: &mut [f64],
    g: &[f64],
    e: &[f64],
    ring: &[f64],
    stride: usize,
    at: usize,
    out: &mut [f64],
) {
    use std::arch::x86_64::*;
    for (group, ug, og) in tail_groups(u, out, g.len()) {
        let size = og.len();
        // one block of eight terms of one coordinate: the states and the two sums
        macro_rules! push {
            ($ud:expr, $gb:expr, $eb:expr, $v:expr, $lo:ident, $hi:ident) => {{
                let (ud, gb, eb): (&mut [f64], &[f64], &[f64]) = ($ud, $gb, $eb);
                assert!(ud.len() == TAIL_BLOCK && gb.len() == TAIL_BLOCK && eb.len() == TAIL_BLOCK);
                // SAFETY: `ud`, `gb` and `eb` hold TAIL_BLOCK = 8 values each (asserted),
                // read and written as two runs of four from their starts.
                unsafe {
                    let x0 = _mm256_fmadd_pd(
                        _mm256_loadu_pd(gb.as_ptr()),
                        _mm256_loadu_pd(ud.as_ptr()),
                        $v,
                    );
                    let x1 = _mm256_fmadd_pd(
                        _mm256_loadu_pd(gb.as_ptr().add(4)),
                        _mm256_loadu_pd(ud.as_ptr().add(4)),
                        $v,
                    );
                    _mm256_storeu_pd(ud.as_mut_ptr(), x0);
                    _mm256_storeu_pd(ud.as_mut_ptr().add(4), x1);
                    $lo = _mm256_fmadd_pd(_mm256_loadu_pd(eb.as_ptr()), x0, $lo);
                    $hi = _mm256_fmadd_pd(_mm256_loadu_pd(eb.as_ptr().add(4)), x1, $hi);
                }
            }};
        }
        let blocks = || g.chunks_exact(TAIL_BLOCK).zip(e.chunks_exact(TAIL_BLOCK));
        // coordinates two at a time (four independent sums hide the multiply-add latency),
        // each with the same two sums as alone
        let mut d = 0;
        while d < size {
            let v0 = _mm256_set1_pd(ring[(group * GROUP + d) * stride + at]);
            let z = _mm256_setzero_pd();
            let (mut lo0, mut hi0) = (z, z);
            if d + 1 < size {
                let v1 = _mm256_set1_pd(ring[(group * GROUP + d + 1) * stride + at]);
                let (mut lo1, mut hi1) = (z, z);
                for (ub, (gb, eb)) in ug.chunks_exact_mut(TAIL_BLOCK * size).zip(blocks()) {
                    let (u0, u1) =
                        ub[d * TAIL_BLOCK..(d + 2) * TAIL_BLOCK].split_at_mut(TAIL_BLOCK);
                    push!(u0, gb, eb, v0, lo0, hi0);
                    push!(u1, gb, eb, v1, lo1, hi1);
                }
                og[d] = pair_sum(lo0, hi0);
                og[d + 1] = pair_sum(lo1, hi1);
                d += 2;
            } else {
                for (ub, (gb, eb)) in ug.chunks_exact_mut(TAIL_BLOCK * size).zip(blocks()) {
                    push!(
                        &mut ub[d * TAIL_BLOCK..(d + 1) * TAIL_BLOCK],
                        gb,
                        eb,
                        v0,
                        lo0,
                        hi0
                    );
                }
                og[d] = pair_sum(lo0, hi0);
                d += 1;
            }
        }
    }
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

/// Terms per vector of the tail push (four `f64` in a 256-bit register).
const LANES: usize = 4;

/// The tail's number of terms is padded to a multiple of this (two vectors a pass, so that
/// each coordinate has two independent sums).
pub(crate) const TAIL_BLOCK: usize = 2 * LANES;

/// Coordinates pushed together: one load of `g` and `e` serves all of them.
const GROUP: usize = 4;

/// Where term `k` of coordinate `d` is stored in a tail state of `dim` coordinates and `kp`
/// terms (a multiple of [`TAIL_BLOCK`]): the coordinates in groups of [`GROUP`] (the last one
/// smaller), each group block-major, `[block of TAIL_BLOCK terms][coordinate][term]`, so that
/// a pass of the push reads one contiguous run.
pub(crate) fn tail_index(d: usize, k: usize, dim: usize, kp: usize) -> usize {
    let first = d / GROUP * GROUP;
    let size = GROUP.min(dim - first);
    first * kp + (k / TAIL_BLOCK) * TAIL_BLOCK * size + (d - first) * TAIL_BLOCK + k % TAIL_BLOCK
}

/// `a·b + c`, fused or not.
#[inline(always)]
fn mul_add<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// The groups of a tail state of `kp` terms a coordinate: `(index, states, sums)`, in the
/// layout of [`tail_index`].
fn tail_groups<'a>(
    u: &'a mut [f64],
    out: &'a mut [f64],
    kp: usize,
) -> impl Iterator<Item = (usize, &'a mut [f64], &'a mut [f64])> {
    u.chunks_mut(GROUP * kp)
        .zip(out.chunks_mut(GROUP))
        .enumerate()
        .map(|(group, (ug, og))| (group, ug, og))
}

/// The tail push, a group of coordinates at a time.
#[inline(always)]
fn tail_push_body<const FMA: bool>(
    u: &mut [f64],
    g: &[f64],
    e: &[f64],
    ring: &[f64],
    stride: usize,
    at: usize,
    out: &mut [f64],
) {
    for (group, ug, og) in tail_groups(u, out, g.len()) {
        let ring = &ring[group * GROUP * stride + at..];
        match og.len() {
            4 => tail_push_group::<FMA, 4>(ug, g, e, ring, stride, og),
            3 => tail_push_group::<FMA, 3>(ug, g, e, ring, stride, og),
            2 => tail_push_group::<FMA, 2>(ug, g, e, ring, stride, og),
            _ => tail_push_group::<FMA, 1>(ug, g, e, ring, stride, og),
        }
    }
}

/// The tail push of `D` coordinates: per block of [`TAIL_BLOCK`] terms, `g` and `e` are read
/// once for all of them; each coordinate keeps two vector sums (the block's two halves).
#[inline(always)]
fn tail_push_group<const FMA: bool, const D: usize>(
    u: &mut [f64],
    g: &[f64],
    e: &[f64],
    ring: &[f64],
    stride: usize,
    out: &mut [f64],
) {
    let v: [f64; D] = std::array::from_fn(|d| ring[d * stride]);
    let mut acc = [[0.0f64; TAIL_BLOCK]; D];
    let (g, e) = (g.chunks_exact(TAIL_BLOCK), e.chunks_exact(TAIL_BLOCK));
    for d in 0..D {
        let ad = &mut acc[d];
        let vd = v[d];
        for ((ub, gb), eb) in u
            .chunks_exact_mut(TAIL_BLOCK * D)
            .zip(g.clone())
            .zip(e.clone())
        {
            let ud = &mut ub[d * TAIL_BLOCK..(d + 1) * TAIL_BLOCK];
            for i in 0..TAIL_BLOCK {
                let x = mul_add::<FMA>(gb[i], ud[i], vd);
                ud[i] = x;
                ad[i] = mul_add::<FMA>(eb[i], x, ad[i]);
            }
        }
    }
    for (o, a) in out.iter_mut().zip(&acc) {
        *o = ((a[0] + a[4]) + (a[1] + a[5])) + ((a[2] + a[6]) + (a[3] + a[7]));
    }
}

/// The window's dots of every coordinate, and their tails.
#[inline(always)]
fn window_sums_body<const FMA: bool>(
    w: &[f64],
    ring: &[f64],
    stride: usize,
    start: usize,
    tail: &[f64],
    out: &mut [f64],
) {
    let n = w.len();
    for (d, (o, t)) in out.iter_mut().zip(tail).enumerate() {
        let at = d * stride + start;
        *o = dot_body::<FMA>(w, &ring[at..at + n]) + t;
    }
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

/// `U x` for columns of `PAD` rows, with two interleaved partial sums (even and odd
/// columns), added at the end. Columns `j < min(U.len()/PAD, x.len())` take part.
#[inline(always)]
fn padded_product_body<const FMA: bool>(update: &[f64], x: &[f64]) -> [f64; PAD] {
    let cols = (update.len() / PAD).min(x.len());
    let (update, x) = (&update[..cols * PAD], &x[..cols]);
    let mut acc = [[0.0f64; PAD]; 2];
    for (j, (col, xj)) in update.chunks_exact(PAD).zip(x).enumerate() {
        let a = &mut acc[j & 1];
        for i in 0..PAD {
            a[i] = mul_add::<FMA>(col[i], *xj, a[i]);
        }
    }
    let mut out = [0.0; PAD];
    for i in 0..PAD {
        out[i] = acc[0][i] + acc[1][i];
    }
    out
}

impl Kernels {
    /// `U x` for `U` stored as columns of [`PAD`] rows (the integrator's fused step). The
    /// vector instance is written with the intrinsics: compiled from the generic body, the
    /// partial sums are kept on the stack.
    #[inline]
    pub(crate) fn padded_product(self, update: &[f64], x: &[f64]) -> [f64; PAD] {
        #[cfg(target_arch = "x86_64")]
        if self.avx2_fma {
            // SAFETY: as for `tail_push`.
            return unsafe { padded_product_avx2(update, x) };
        }
        padded_product_body::<false>(update, x)
    }
}

/// `U x` with AVX2 + FMA, in the order of [`padded_product_body`]: the even columns into
/// four 4-wide sums, the odd ones into four others (eight independent chains).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn padded_product_avx2(update: &[f64], x: &[f64]) -> [f64; PAD] {
    use std::arch::x86_64::*;
    const _: () = assert!(PAD == 16);
    let cols = (update.len() / PAD).min(x.len());
    let (update, x) = (&update[..cols * PAD], &x[..cols]);
    let z = _mm256_setzero_pd();
    let (mut e0, mut e1, mut e2, mut e3) = (z, z, z, z);
    let (mut o0, mut o1, mut o2, mut o3) = (z, z, z, z);
    let pairs = update.chunks_exact(2 * PAD);
    let last = pairs.remainder();
    for (c, xs) in pairs.zip(x.chunks_exact(2)) {
        let (xe, xo) = (_mm256_set1_pd(xs[0]), _mm256_set1_pd(xs[1]));
        // SAFETY: `c` holds 2·PAD = 32 values (exact chunks), read as eight runs of four.
        unsafe {
            let p = c.as_ptr();
            e0 = _mm256_fmadd_pd(_mm256_loadu_pd(p), xe, e0);
            e1 = _mm256_fmadd_pd(_mm256_loadu_pd(p.add(4)), xe, e1);
            e2 = _mm256_fmadd_pd(_mm256_loadu_pd(p.add(8)), xe, e2);
            e3 = _mm256_fmadd_pd(_mm256_loadu_pd(p.add(12)), xe, e3);
            o0 = _mm256_fmadd_pd(_mm256_loadu_pd(p.add(16)), xo, o0);
            o1 = _mm256_fmadd_pd(_mm256_loadu_pd(p.add(20)), xo, o1);
            o2 = _mm256_fmadd_pd(_mm256_loadu_pd(p.add(24)), xo, o2);
            o3 = _mm256_fmadd_pd(_mm256_loadu_pd(p.add(28)), xo, o3);
        }
    }
    if last.len() == PAD {
        let xe = _mm256_set1_pd(x[cols - 1]);
        // SAFETY: `last` holds PAD = 16 values, read as four runs of four.
        unsafe {
            let p = last.as_ptr();
            e0 = _mm256_fmadd_pd(_mm256_loadu_pd(p), xe, e0);
            e1 = _mm256_fmadd_pd(_mm256_loadu_pd(p.add(4)), xe, e1);
            e2 = _mm256_fmadd_pd(_mm256_loadu_pd(p.add(8)), xe, e2);
            e3 = _mm256_fmadd_pd(_mm256_loadu_pd(p.add(12)), xe, e3);
        }
    }
    let mut out = [0.0; PAD];
    // SAFETY: `out` holds PAD = 16 values, written as four runs of four.
    unsafe {
        let p = out.as_mut_ptr();
        _mm256_storeu_pd(p, _mm256_add_pd(e0, o0));
        _mm256_storeu_pd(p.add(4), _mm256_add_pd(e1, o1));
        _mm256_storeu_pd(p.add(8), _mm256_add_pd(e2, o2));
        _mm256_storeu_pd(p.add(12), _mm256_add_pd(e3, o3));
    }
    out
}

#[cfg(test)]
mod tests;
