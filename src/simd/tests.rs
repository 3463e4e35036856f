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
fn window_sums_paths_agree_to_round_off() {
    for n in [0, 1, 7, 8, 9, 31, 32, 33, 75] {
        let w = numbers(1 + n as u64, n);
        // three coordinates' windows at a stride, other values around them
        let (dims, stride, start) = (3, n + 5, 2);
        let ring = numbers(100 + n as u64, dims * stride);
        let tail = numbers(200 + n as u64, dims);
        let mut outs = Vec::new();
        for (name, k) in pairs() {
            let mut out = vec![f64::NAN; dims];
            k.window_sums(&w, &ring, stride, start, &tail, &mut out);
            outs.push(out);
            for d in 0..dims {
                let x = &ring[d * stride + start..d * stride + start + n];
                let magnitude: f64 =
                    w.iter().zip(x).map(|(a, b)| (a * b).abs()).sum::<f64>() + tail[d].abs();
                let exact: f64 = w.iter().zip(x).map(|(a, b)| a * b).sum::<f64>() + tail[d];
                let fma_body = dot_body::<true>(&w, x) + tail[d];
                agree(fma_body, exact, n + 1, magnitude, "FMA body vs naive sum");
                agree(outs.last().unwrap()[d], exact, n + 1, magnitude, name);
                agree(outs.last().unwrap()[d], fma_body, n + 1, magnitude, name);
            }
        }
    }
}

#[test]
fn tail_push_paths_agree_to_round_off_in_every_group_size() {
    for (dim, kp) in [(1, 8), (2, 16), (3, 8), (4, 64), (5, 24), (6, 64), (9, 8)] {
        let g: Vec<f64> = numbers(3, kp).iter().map(|v| 0.5 + 0.5 * v.abs()).collect();
        let e = numbers(4, kp);
        // v_d = ring[d·stride + at] of a ring with other values around
        let (stride, at) = (5, 2);
        let ring = numbers(5, dim * stride);
        let v: Vec<f64> = (0..dim).map(|d| ring[d * stride + at]).collect();
        let u0 = numbers(6, dim * kp);
        // the layout is a permutation of 0 .. dim·kp
        let mut seen = vec![false; dim * kp];
        for d in 0..dim {
            for k in 0..kp {
                let i = tail_index(d, k, dim, kp);
                assert!(!seen[i], "({d}, {k}) shares position {i}");
                seen[i] = true;
            }
        }
        let new = |d: usize, k: usize| g[k] * u0[tail_index(d, k, dim, kp)] + v[d];
        let mut fma_out = vec![0.0; dim];
        tail_push_body::<true>(&mut u0.clone(), &g, &e, &ring, stride, at, &mut fma_out);
        for (name, kern) in pairs() {
            let mut u = u0.clone();
            let mut out = vec![f64::NAN; dim];
            kern.tail_push(&mut u, &g, &e, &ring, stride, at, &mut out);
            for d in 0..dim {
                let mut magnitude = 0.0;
                for k in 0..kp {
                    let x = new(d, k);
                    let scale = (g[k] * u0[tail_index(d, k, dim, kp)]).abs() + v[d].abs();
                    agree(u[tail_index(d, k, dim, kp)], x, 1, scale, name);
                    magnitude += (e[k] * x).abs() + e[k].abs() * scale;
                }
                let want: f64 = (0..kp).map(|k| e[k] * new(d, k)).sum();
                agree(out[d], want, 2 * kp, magnitude, name);
                agree(out[d], fma_out[d], 2 * kp, magnitude, name);
            }
        }
    }
}

#[test]
fn padded_product_paths_agree_to_round_off() {
    // odd and even numbers of columns; values of x past the columns take no part
    for cols in [1, 2, 40, 41] {
        let u = numbers(7, cols * PAD);
        let x = numbers(8, cols + 3);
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
