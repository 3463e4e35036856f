//! The frequency domain at 200 absorbers (issue 23, item 4): a response sweep and the
//! hereditary modes of `benches/cases/abs200.toml` (the paper machine with 200 small
//! absorbers, 206 coordinates), both through the arrow elimination of the absorber chains
//! (`src/frequency/arrow.rs`). One thread. Run: `cargo bench --bench many_absorbers`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rheodyn::frequency::{complex_modes, solve_response, ModeSettings};
use rheodyn::model::{Case, Model};

fn abs200() -> Model {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/cases/abs200.toml");
    Model::build(&Case::load(&path).expect("the bench case loads")).expect("the model assembles")
}

fn bench(c: &mut Criterion) {
    let model = abs200();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let freqs: Vec<f64> = (0..2001).map(|i| 5.0 + 55.0 * i as f64 / 2000.0).collect();
    let mut g = c.benchmark_group("many_absorbers_200");
    g.sample_size(10);
    g.throughput(Throughput::Elements(freqs.len() as u64));
    g.bench_function("response 2001 points", |b| {
        b.iter(|| one.install(|| solve_response(&model, &freqs, 1)))
    });
    g.throughput(Throughput::Elements(model.dim() as u64));
    g.bench_function("modes", |b| {
        b.iter(|| complex_modes(&model, &ModeSettings::default()).expect("modes"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
