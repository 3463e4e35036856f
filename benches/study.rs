//! Study points per second at 1 and 2 jobs: a small Monte Carlo of the paper machine (48
//! points, every absorber detuned, `response` over 48–51.25 Hz at 400 frequencies), run by the
//! library sweep exactly as `rheodyn sweep` runs it (rows written and flushed to a CSV).
//! Run: `cargo bench --bench study`.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rheodyn::frequency::{solve_response, ResponseTable};
use rheodyn::model::{Case, Model};
use rheodyn::study::headline::level_maxima;
use rheodyn::study::Silent;
use rheodyn::study::{sweep, Headline, Plan, Shard, Study, SweepOptions};

/// The `response` headline: the largest level of every observed axis over the grid.
struct BandMaxima(Vec<f64>);

impl Headline for BandMaxima {
    fn columns(&self) -> Vec<String> {
        (1..=6).map(|k| format!("channel{k}")).collect()
    }
    fn evaluate(&self, _case: &Case, model: &Model) -> Result<Vec<f64>, String> {
        let q = solve_response(model, &self.0, 1);
        let t = ResponseTable::new(model, &self.0, &q, 1);
        Ok(level_maxima(model, &t).iter().map(|m| m.level_db).collect())
    }
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("tempdir");
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper_machine.toml");
    let path = dir.path().join("bench.toml");
    std::fs::write(
        &path,
        format!(
            "case = {:?}\ncommand = \"response\"\n[random]\nsamples = 48\nseed = 1\n[[random.perturb]]\nkey = \"absorber[*].tuned_hz\"\nrelative_sd = 0.01\n",
            case.display().to_string()
        ),
    )
    .expect("study");
    let study = Study::load(&path).expect("study");
    let plan = Plan::new(&study).expect("plan");
    let freqs: Vec<f64> = (0..400).map(|i| 48.0 + 3.25 * i as f64 / 399.0).collect();
    let headline = BandMaxima(freqs);
    let stop = AtomicBool::new(false);
    let mut g = c.benchmark_group("study_points");
    g.throughput(Throughput::Elements(plan.total));
    g.sample_size(20);
    for jobs in [1, 2] {
        let opts = SweepOptions {
            output: dir.path().join(format!("out{jobs}.csv")),
            shard: Shard::ALL,
            jobs,
            resume: false,
        };
        g.bench_function(format!("{jobs} jobs"), |b| {
            b.iter(|| {
                let o = sweep(&study, &plan, &headline, &opts, &Silent, &stop).expect("sweep");
                assert_eq!(o.computed, plan.total);
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
