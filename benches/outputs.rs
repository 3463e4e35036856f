//! Cost of many observed points (issue 10, item 11), measured on the real binary: the
//! paper machine with N extra `[[observe]]` points, generated here.
//!
//! * `response_summary/N`: `rheodyn response CASE --points 3` — the stdout summary (the largest
//!   level per point and axis) and the CSV, for N = 1000, 4000, 16000 points. Linear in N.
//! * `simulate_observed/N`: `rheodyn simulate CASE --duration 0.1 --every 1` to HDF5 for
//!   N = 100, 400, 1600 points; besides the time, the child's peak resident memory (from
//!   `wait4`) is printed, and the memory per observed point as the slope between N values.
//! * `simulate_format/{h5,csv}/N`: `rheodyn simulate CASE --duration 0.5` (`--every` of the
//!   case) to HDF5 and to CSV, for N = 25 and 200 points (issue 22 item 10: HDF5 took 62 s at
//!   200 points against 0.74 s for CSV, its `/summary` attributes written in time `n^2`).
//!   The goal: HDF5 within 2x of CSV at 200 points, and the 25 -> 200 ratio the same for both.
//!
//! Run: `cargo bench --bench outputs` (one group: `cargo bench --bench outputs -- simulate_format`).

use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

mod common;

fn case_with_points(dir: &Path, n: usize) -> PathBuf {
    let mut text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper_machine.toml"),
    )
    .expect("paper case");
    for i in 0..n {
        text += &format!(
            "\n[[observe]]\nname = \"p{i}\"\nat = [{:.3}, {:.3}, {:.3}]\n",
            -0.3 + 0.6 * (i % 13) as f64 / 12.0,
            -0.2 + 0.4 * (i % 7) as f64 / 6.0,
            0.35 * (i % 3) as f64 / 2.0
        );
    }
    let p = dir.join(format!("points{n}.toml"));
    std::fs::write(&p, text).expect("write case");
    p
}

/// Run the binary to the end; (wall time, peak resident memory in kB).
fn run(args: &[&str], dir: &Path) -> (Duration, i64) {
    let r = common::run_child(env!("CARGO_BIN_EXE_rheodyn"), args, dir, false);
    (r.wall, r.max_rss_kb)
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut g = c.benchmark_group("response_summary");
    g.sample_size(10);
    for n in [1000, 4000, 16000] {
        let case = case_with_points(dir.path(), n);
        let case = case.to_str().expect("utf-8");
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter_custom(|iters| {
                (0..iters)
                    .map(|_| {
                        run(
                            &["response", case, "--points", "3", "-o", "r.csv"],
                            dir.path(),
                        )
                        .0
                    })
                    .sum()
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("simulate_observed");
    g.sample_size(10);
    let mut peaks = Vec::new();
    for n in [100, 400, 1600] {
        let case = case_with_points(dir.path(), n);
        let case = case.to_str().expect("utf-8");
        let args = [
            "simulate",
            case,
            "--duration",
            "0.1",
            "--every",
            "1",
            "-o",
            "s.h5",
            "--quiet",
        ];
        let mut peak = 0;
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter_custom(|iters| {
                (0..iters)
                    .map(|_| {
                        let (t, kb) = run(&args, dir.path());
                        peak = peak.max(kb);
                        t
                    })
                    .sum()
            })
        });
        eprintln!("simulate_observed/{n}: peak resident memory {peak} kB");
        peaks.push((n, peak));
    }
    g.finish();

    let mut g = c.benchmark_group("simulate_format");
    g.sample_size(10);
    for n in [25, 200] {
        let case = case_with_points(dir.path(), n);
        let case = case.to_str().expect("utf-8");
        for ext in ["h5", "csv"] {
            let out = format!("f{n}.{ext}");
            let args = [
                "simulate",
                case,
                "--duration",
                "0.5",
                "-o",
                out.as_str(),
                "--quiet",
            ];
            g.bench_with_input(BenchmarkId::new(ext, n), &n, |b, _| {
                b.iter_custom(|iters| (0..iters).map(|_| run(&args, dir.path()).0).sum())
            });
        }
    }
    g.finish();
    for w in peaks.windows(2) {
        let ((n0, m0), (n1, m1)) = (w[0], w[1]);
        eprintln!(
            "simulate memory per observed point, {n0} -> {n1} points: {:.1} kB",
            (m1 - m0) as f64 / (n1 - n0) as f64
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
