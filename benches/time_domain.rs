//! Time-domain throughput, memory and fast-vs-direct agreement on the paper case.
//!
//! Run: `cargo bench --bench time_domain` (about 10 minutes on 2 cores; `-- quick` skips the
//! 1e7-step and the 1e5-step agreement runs). `-- tracking` runs only the criterion group
//! `simulate_tracking_paper_machine`: the same run-up with the derived channels and order
//! tracking of every step (SPEC §7) against a plain trace, and prints the medians and ratio. Every configuration runs in a child process
//! (this same binary, re-executed) so that its peak resident memory (VmHWM) is its own;
//! each is repeated and the median is reported.

use std::process::Command;
use std::time::Instant;

use criterion::Criterion;
use rheodyn::evaluation::RunUp;
use rheodyn::model::{Case, Model};
use rheodyn::settings::{HistoryMethod, TimeSettings, TimeStep};
use rheodyn::time::{Integrator, StepObserver, StepSignals};

mod common;

/// The shipped paper machine (`cases/paper_machine.toml`).
fn paper_machine() -> rheodyn::model::Case {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper_machine.toml");
    rheodyn::model::Case::load(&path).expect("the shipped case loads")
}

/// Keeps the largest |value| per channel: no memory growth.
struct Peak(Vec<f64>);
impl StepObserver for Peak {
    fn record(&mut self, row: &[f64]) -> Result<(), String> {
        if self.0.len() != row.len() {
            self.0 = vec![0.0; row.len()];
        }
        for (p, x) in self.0.iter_mut().zip(row) {
            *p = p.max(x.abs());
        }
        Ok(())
    }
}

/// Records every `stride`-th row's body and absorber displacements (for agreement).
struct Sampled(Vec<f64>);
impl StepObserver for Sampled {
    fn record(&mut self, row: &[f64]) -> Result<(), String> {
        // body displacements (columns 3..9) and the four absorber masses (21..25)
        self.0.extend_from_slice(&row[3..9]);
        self.0.extend_from_slice(&row[21..25]);
        Ok(())
    }
}

/// The paper machine at a constant 50 Hz, its kernels' α set to `alpha`, or every material
/// elastic (`memoryless`).
fn case_with_alpha(alpha: Option<f64>, memoryless: bool) -> Case {
    let c = paper_machine();
    let text = common::edit_paper_case(c.text(), alpha, memoryless, Some(50.0));
    Case::parse(c.path(), &text).expect("the edited paper machine validates")
}

fn vmhwm_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0)
}

fn child(spec: &str) {
    let parts: Vec<&str> = spec.split(',').collect();
    let (method, steps): (&str, usize) = (parts[0], parts[1].parse().expect("steps"));
    let methods = ["direct", "fast", "memoryless", "one-exponential"];
    assert!(
        methods.contains(&method),
        "RHEODYN_BENCH_CHILD: unknown method {method:?}, expected one of {methods:?}"
    );
    // "one-exponential": both kernels at α = 1 (R = A e^{−βs}, one exponential each), so the
    // fast history is its window, one tail term (padded to a block) and the memory's products
    let one = (method == "one-exponential").then_some(1.0);
    let case = case_with_alpha(one, method == "memoryless");
    let model = Model::build(&case).expect("the model assembles");
    let history = if method == "direct" {
        HistoryMethod::Direct
    } else {
        HistoryMethod::fast(1e-10).unwrap()
    };
    let dt = 1e-4;
    let settings =
        TimeSettings::new(TimeStep::new(dt).unwrap(), steps as f64 * dt, history, 10).unwrap();
    let t0 = Instant::now();
    let integ = Integrator::new(&model, case.rotor().cloned().expect("[rotor]"), settings)
        .expect("integrator");
    let setup = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let sol = integ.run(&mut Peak(Vec::new()));
    let run = t1.elapsed().as_secs_f64();
    println!(
        "{} {} {} {}",
        sol.steps_taken as f64 / run,
        vmhwm_kb(),
        setup,
        if sol.history_terms.is_empty() {
            "none".to_string()
        } else {
            sol.history_terms
                .iter()
                .map(|t| t.to_string())
                .collect::<Vec<_>>()
                .join("+")
        }
    );
}

fn measure(spec: &str, repeats: usize) -> (f64, u64, f64, String) {
    let exe = std::env::current_exe().expect("exe");
    let mut rates = Vec::new();
    let (mut mem, mut setup, mut terms) = (0, 0.0, String::new());
    for _ in 0..repeats {
        let out = Command::new(&exe)
            .env("RHEODYN_BENCH_CHILD", spec)
            .output()
            .expect("child");
        let text = String::from_utf8_lossy(&out.stdout);
        let f: Vec<&str> = text.split_whitespace().collect();
        rates.push(f[0].parse::<f64>().expect("rate"));
        mem = f[1].parse().expect("mem");
        setup = f[2].parse().expect("setup");
        terms = f[3].to_string();
    }
    rates.sort_by(f64::total_cmp);
    (rates[rates.len() / 2], mem, setup, terms)
}

fn agreement(alpha: f64, steps: usize) -> f64 {
    let case = case_with_alpha(Some(alpha), false);
    let model = Model::build(&case).expect("the model assembles");
    let run = |history| {
        let settings = TimeSettings::new(
            TimeStep::new(1e-4).unwrap(),
            steps as f64 * 1e-4,
            history,
            10,
        )
        .unwrap();
        let mut s = Sampled(Vec::new());
        Integrator::new(&model, case.rotor().cloned().expect("[rotor]"), settings)
            .expect("integrator")
            .run(&mut s);
        s.0
    };
    let d = run(HistoryMethod::Direct);
    let f = run(HistoryMethod::fast(1e-10).unwrap());
    let peak = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    d.iter()
        .zip(&f)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
        / peak
}

/// Peak of every written row and the run-up evaluation of every step (what `simulate` does
/// besides writing the file).
struct Tracked(Peak, RunUp);
impl StepObserver for Tracked {
    fn record(&mut self, row: &[f64]) -> Result<(), String> {
        self.0.record(row)
    }
    fn every_step(&self) -> bool {
        true
    }
    fn step(&mut self, s: &StepSignals<'_>) -> Result<(), String> {
        self.1.step(s);
        Ok(())
    }
}

const TRACKING_GROUP: &str = "simulate_tracking_paper_machine";

/// The paper machine's run-up (46 → 53 Hz in 30 s) for 2e5 steps of 1e-4 s, fast history,
/// every 10th row observed: a plain trace (state and observed points, no derived channels)
/// against the full trace with support/foundation forces and strokes plus order tracking of
/// every step.
fn tracking_bench(c: &mut Criterion) {
    let case = paper_machine();
    let model = Model::build(&case).expect("the model assembles");
    let rotor = case
        .rotor()
        .cloned()
        .expect("the paper machine has a run-up");
    let steps = 200_000usize;
    let settings = TimeSettings::new(
        TimeStep::new(1e-4).unwrap(),
        steps as f64 * 1e-4,
        HistoryMethod::fast(1e-10).unwrap(),
        10,
    )
    .unwrap();
    let mut g = c.benchmark_group(TRACKING_GROUP);
    g.sample_size(10);
    g.throughput(criterion::Throughput::Elements(steps as u64));
    g.bench_function("plain trace", |b| {
        b.iter(|| {
            Integrator::new(&model, rotor.clone(), settings)
                .expect("integrator")
                .without_derived()
                .run(&mut Peak(Vec::new()))
        })
    });
    g.bench_function("derived + tracking", |b| {
        b.iter(|| {
            let integ = Integrator::new(&model, rotor.clone(), settings).expect("integrator");
            let run_up = RunUp::new(&model, &case.evaluation(), &integ);
            integ.run(&mut Tracked(Peak(Vec::new()), run_up))
        })
    });
    g.finish();
}

/// The fast history's cost per step (push + memory integral of a 6-vector, dt = 1e-4 s,
/// 1e5-step horizon, tolerance 1e-10) of a one-term material against four-term ones (issue 20:
/// a four-term material ≤ 1.3× a one-term one): the paper mount's kernel; four terms of one
/// fractional and three exponential (Prony) terms; four fractional terms. Prints the number of
/// exponentials of each. Run: `cargo bench --bench time_domain -- terms`.
fn terms_bench(c: &mut Criterion) {
    use rheodyn::kernel::{KernelTerm, RelaxationKernel};
    use rheodyn::settings::Tolerance;
    use rheodyn::time::history::FastHistory;
    let t = |a, alpha, beta| KernelTerm { a, alpha, beta };
    let materials = [
        ("one term", vec![t(0.01, 0.1, 0.05)]),
        (
            "four terms, one fractional",
            vec![
                t(0.01, 0.1, 0.05),
                t(10.0, 1.0, 100.0),
                t(3.0, 1.0, 30.0),
                t(0.5, 1.0, 5.0),
            ],
        ),
        (
            "four terms, all fractional",
            vec![
                t(0.002, 0.1, 0.05),
                t(0.003, 0.2, 0.5),
                t(0.01, 0.3, 5.0),
                t(0.02, 0.5, 20.0),
            ],
        ),
    ];
    let dim = 6;
    let mut group = c.benchmark_group("fast_history_terms");
    for (name, terms) in materials {
        let kernel = RelaxationKernel::from_terms(terms).expect("admissible");
        let h = FastHistory::new(
            &kernel,
            TimeStep::new(1e-4).unwrap(),
            dim,
            Tolerance::DEFAULT,
            100_000,
        )
        .expect("fits");
        println!("{name}: {} exponentials", h.terms());
        let mut st = h.start();
        let mut out = vec![0.0; dim];
        let mut n = 0usize;
        group.bench_function(name, |b| {
            b.iter(|| {
                let y: Vec<f64> = (0..dim).map(|d| ((n + d) as f64 * 1e-3).sin()).collect();
                h.push(&mut st, &y);
                h.integral_without_newest(&st, &mut out);
                n += 1;
                std::hint::black_box(&out);
            })
        });
    }
    group.finish();
}

/// The step of both schemes (issue 23, items 1 and 6): the paper machine at a constant
/// 50 Hz, 20 000 steps of 1e−4 s, fast history, the state and observed points traced every
/// 10th step; Newmark against the extrapolated scheme (the case's two fractional exponents
/// make four levels: 15 Newmark steps a step), with the fast history and every material
/// elastic. Run: `cargo bench --bench time_domain -- schemes`.
fn schemes_bench(c: &mut Criterion) {
    use rheodyn::settings::Scheme;
    let steps = 20_000usize;
    let mut g = c.benchmark_group("step_schemes");
    g.sample_size(10);
    g.throughput(criterion::Throughput::Elements(steps as u64));
    for (label, memoryless) in [("fast history", false), ("memoryless", true)] {
        let case = case_with_alpha(None, memoryless);
        let model = Model::build(&case).expect("the model assembles");
        for scheme in [Scheme::Newmark, Scheme::Extrapolated] {
            let settings = TimeSettings::new(
                TimeStep::new(1e-4).unwrap(),
                steps as f64 * 1e-4,
                HistoryMethod::fast(1e-10).unwrap(),
                10,
            )
            .unwrap()
            .with_scheme(scheme);
            let rotor = rheodyn::model::Rotor::Constant { speed_hz: 50.0 };
            g.bench_function(format!("{} {label}", scheme.name()), |b| {
                b.iter(|| {
                    Integrator::new(&model, rotor.clone(), settings)
                        .expect("integrator")
                        .without_derived()
                        .run(&mut Peak(Vec::new()))
                })
            });
        }
    }
    g.finish();
}

fn main() {
    if let Ok(spec) = std::env::var("RHEODYN_BENCH_CHILD") {
        child(&spec);
        return;
    }
    if std::env::args().skip(1).any(|a| a == "schemes") {
        let mut c = Criterion::default().configure_from_args();
        schemes_bench(&mut c);
        c.final_summary();
        return;
    }
    if std::env::args().skip(1).any(|a| a == "terms") {
        let mut c = Criterion::default().configure_from_args();
        terms_bench(&mut c);
        c.final_summary();
        return;
    }
    if std::env::args().skip(1).any(|a| a.contains("tracking")) {
        let mut c = Criterion::default().configure_from_args();
        tracking_bench(&mut c);
        c.final_summary();
        let (p, t) = (
            common::criterion_median(TRACKING_GROUP, "plain trace"),
            common::criterion_median(TRACKING_GROUP, "derived + tracking"),
        );
        if let (Some(p), Some(t)) = (p, t) {
            println!(
                "medians: plain trace {:.1} ms, derived + tracking {:.1} ms per 2e5 steps: ratio {:.2}",
                1e3 * p,
                1e3 * t,
                t / p
            );
        }
        return;
    }
    let quick = std::env::args().any(|a| a == "quick");
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    println!("paper case, constant 50 Hz, dt = 1e-4 s, every 10th step observed (not stored); median of repeats");
    println!(
        "{:<12} {:>10} {:>14} {:>12} {:>10} {:>8}",
        "history", "steps", "steps/s", "VmHWM kB", "setup s", "terms"
    );
    let mut table = Vec::new();
    let mut configs = vec![
        ("direct", 10_000usize, 3),
        ("direct", 40_000, 3),
        ("direct", 100_000, 1),
        ("fast", 100_000, 5),
        ("fast", 1_000_000, 3),
        ("memoryless", 1_000_000, 3),
    ];
    if !quick {
        configs.push(("fast", 10_000_000, 1));
        configs.push(("memoryless", 10_000_000, 1));
    }
    for (m, n, rep) in configs {
        if quick && m == "direct" && n == 100_000 {
            continue;
        }
        let (rate, mem, setup, terms) = measure(&format!("{m},{n}"), rep);
        println!("{m:<12} {n:>10} {rate:>14.0} {mem:>12} {setup:>10.4} {terms:>8}");
        table.push((m, n, rate));
    }
    let get = |m: &str, n: usize| table.iter().find(|r| r.0 == m && r.1 == n).map(|r| r.2);
    if let (Some(d), Some(f)) = (get("direct", 100_000), get("fast", 100_000)) {
        println!("fast / direct at 1e5 steps: {:.0}x", f / d);
    }
    if !quick {
        println!("fast vs direct over 1e5 steps, max |difference| / peak of body and absorber displacements:");
        for alpha in [0.05, 0.1, 0.5, 0.9, 1.0] {
            println!("  alpha = {alpha:<5} {:.2e}", agreement(alpha, 100_000));
        }
    }
}
