//! Frequency points per second of `response` on the paper case, one thread and all threads.
//! Run: `cargo bench --bench response`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rheodyn::frequency::solve_response;
use rheodyn::model::Model;

/// The shipped paper machine (`cases/paper_machine.toml`).
fn paper_machine() -> rheodyn::model::Case {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper_machine.toml");
    rheodyn::model::Case::load(&path).expect("the shipped case loads")
}

fn bench(c: &mut Criterion) {
    let case = paper_machine();
    let model = Model::build(&case).expect("the model assembles");
    let freqs: Vec<f64> = (0..20_000)
        .map(|i| 5.0 + 55.0 * i as f64 / 19_999.0)
        .collect();
    let mut g = c.benchmark_group("response_paper_machine");
    g.throughput(Throughput::Elements(freqs.len() as u64));
    g.sample_size(20);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    g.bench_function("1 thread", |b| {
        b.iter(|| one.install(|| solve_response(&model, &freqs, 1)))
    });
    let all = rayon::ThreadPoolBuilder::new().build().expect("pool");
    g.bench_function(format!("{} threads", all.current_num_threads()), |b| {
        b.iter(|| all.install(|| solve_response(&model, &freqs, 1)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
