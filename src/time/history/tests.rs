use super::*;

/// The fast history run with the vector kernels and with the portable ones gives the same
/// memory integrals to round-off, step after step (whatever path detection would pick).
#[test]
fn vector_and_portable_fast_histories_agree() {
    let Some(vector) = Kernels::vector() else {
        eprintln!("SKIPPED: this processor has no AVX2+FMA, only the portable path exists");
        return;
    };
    let kernel = RelaxationKernel::single(0.01, 0.1, 0.05).unwrap();
    let h = TimeStep::new(1e-4).unwrap();
    let (dim, steps) = (3, 3000);
    let make = |k| {
        FastHistory::new(&kernel, h, dim, Tolerance::DEFAULT, steps)
            .unwrap()
            .with_kernels(k)
    };
    let (v, p) = (make(vector), make(Kernels::PORTABLE));
    let (mut sv, mut sp) = (v.start(), p.start());
    let (mut iv, mut ip) = (vec![0.0; dim], vec![0.0; dim]);
    let mut worst: f64 = 0.0;
    for n in 0..steps {
        let t = n as f64 * 1e-4;
        let y: Vec<f64> = (0..dim)
            .map(|d| (2.0 * std::f64::consts::PI * (50.0 + d as f64) * t).sin() + 0.1 * d as f64)
            .collect();
        v.push(&mut sv, &y);
        p.push(&mut sp, &y);
        v.integral_without_newest(&sv, &mut iv);
        p.integral_without_newest(&sp, &mut ip);
        // Σ_j |W_j| |y| ≤ ∫R · max|y| ≤ 1.3 (∫R < 1, |y| ≤ 1.2): the scale of the sums
        for (a, b) in iv.iter().zip(&ip) {
            worst = worst.max((a - b).abs());
        }
    }
    // each step rounds every tail state once more (fused or not) and the slowest states
    // barely decay, so the difference may grow by ε of the scale per step at worst
    assert!(vector.is_vector());
    let bound = (steps + 100) as f64 * f64::EPSILON * 1.3;
    assert!(worst <= bound, "paths differ by {worst:e} > {bound:e}");
    println!("vector vs portable fast history over {steps} steps: {worst:e}");
}
