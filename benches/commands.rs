//! Whole commands on the real binary (issue 23, items 2, 3, 4 and 6), timed by the child's CPU
//! time (user + system, from `wait4`), which a busy second core disturbs far less than the
//! wall clock. Every group prints its ratios from the medians of this one run.
//!
//! * `simulate_paper_machine`: the evaluated `simulate` (derived channels, order tracking,
//!   the HDF5 file) of `cases/paper_machine.toml` against the same case with every material
//!   `kernel = "elastic"` (the memoryless floor): the case's 40 s run-up written every 10th
//!   step (its own `every`), and `--duration 100 --every 1000` (1e6 steps, few rows). The
//!   issue's bar: fast / elastic ≤ 1.5× in both.
//! * `abs200_commands`: `check`, `modes`, `tune --band 48:51.25` and `validate --at 49.5` of
//!   `benches/cases/abs200.toml` (the paper machine with 200 absorbers, 206 coordinates), one
//!   thread (`RAYON_NUM_THREADS=1`). The targets: `check` ≤ 2 s, `modes` ≤ 2 s, `tune`
//!   ≤ 10 s, `validate` of one speed ≤ 60 s of CPU.
//!
//! Run: `cargo bench --bench commands` (about 4 minutes; `-- simulate` or `-- abs200` runs one
//! group).

use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::Criterion;

mod common;

fn manifest(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The CPU time of the binary run with `args` in `dir`.
fn cpu_time(args: &[&str], dir: &Path) -> Duration {
    common::run_child(env!("CARGO_BIN_EXE_rheodyn"), args, dir, true).cpu
}

/// Time `args` as the benchmark `name` of the group.
fn bench_command(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    args: &[&str],
    dir: &Path,
) {
    g.bench_function(name, |b| {
        b.iter_custom(|iters| (0..iters).map(|_| cpu_time(args, dir)).sum())
    });
}

fn simulate_group(c: &mut Criterion, dir: &Path) {
    let fast = manifest("cases/paper_machine.toml");
    let text = std::fs::read_to_string(&fast).expect("the paper case");
    let elastic = dir.join("paper_machine_elastic.toml");
    std::fs::write(&elastic, common::edit_paper_case(&text, None, true, None))
        .expect("write the elastic case");
    let (fast, elastic) = (fast.to_str().unwrap(), elastic.to_str().unwrap());
    let mut g = c.benchmark_group(SIMULATE);
    g.sample_size(10);
    let long = ["--duration", "100", "--every", "1000"];
    for (label, case) in [("fast", fast), ("elastic", elastic)] {
        let args = ["simulate", case, "-o", "run.h5", "--quiet"];
        bench_command(&mut g, &format!("{label}, every 10"), &args, dir);
        let args: Vec<&str> = args.iter().chain(&long).copied().collect();
        bench_command(
            &mut g,
            &format!("{label}, 1e6 steps every 1000"),
            &args,
            dir,
        );
    }
    g.finish();
    for run in ["every 10", "1e6 steps every 1000"] {
        if let (Some(f), Some(e)) = (
            common::criterion_median(SIMULATE, &format!("fast, {run}")),
            common::criterion_median(SIMULATE, &format!("elastic, {run}")),
        ) {
            println!(
                "simulate, {run}: fast {:.3} s, elastic {:.3} s CPU: fast / elastic {:.2}x (bar 1.5x)",
                f,
                e,
                f / e
            );
        }
    }
}

fn abs200_group(c: &mut Criterion, dir: &Path) {
    let case = manifest("benches/cases/abs200.toml");
    let case = case.to_str().unwrap();
    let mut g = c.benchmark_group(ABS200);
    g.sample_size(10);
    let commands: [(&str, Vec<&str>, f64); 4] = [
        ("check", vec!["check", case], 2.0),
        ("modes", vec!["modes", case, "-o", "m.csv"], 2.0),
        (
            "tune",
            vec!["tune", case, "--band", "48:51.25", "-o", "t.csv"],
            10.0,
        ),
        (
            "validate",
            vec!["validate", case, "--at", "49.5", "-q"],
            60.0,
        ),
    ];
    for (name, args, _) in &commands {
        bench_command(&mut g, name, args, dir);
    }
    g.finish();
    for (name, _, target) in &commands {
        if let Some(t) = common::criterion_median(ABS200, name) {
            println!(
                "abs200 {name}: {t:.2} s CPU, {:.2} of the target {target} s",
                t / target
            );
        }
    }
}

const SIMULATE: &str = "simulate_paper_machine";
const ABS200: &str = "abs200_commands";

fn main() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut c = Criterion::default().configure_from_args();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let only = |g: &str| {
        !args.iter().any(|a| a == "simulate" || a == "abs200") || args.iter().any(|a| a == g)
    };
    if only("simulate") {
        simulate_group(&mut c, dir.path());
    }
    if only("abs200") {
        abs200_group(&mut c, dir.path());
    }
    c.final_summary();
}
