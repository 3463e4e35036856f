//! The frequency domain at 200 absorbers (issue 23, item 4): a response sweep, the hereditary
//! modes and a tuning of `benches/cases/abs200.toml` (the paper machine with 200 small
//! absorbers, 206 coordinates), all through the arrow elimination of the absorber chains
//! (`src/frequency/arrow.rs`). One thread. Run: `cargo bench --bench many_absorbers`.
//!
//! A model keeps its hereditary and elastic modes once computed (`Model`'s cache), so the
//! modes are timed on a freshly assembled model each time (the assembly is not timed).

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use rheodyn::frequency::{complex_modes, solve_response, ModeSettings};
use rheodyn::model::{Case, Model};
use rheodyn::plan::{TuneOptions, TunePlan};

fn abs200() -> Case {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/cases/abs200.toml");
    Case::load(&path).expect("the bench case loads")
}

fn bench(c: &mut Criterion) {
    let case = abs200();
    let model = Model::build(&case).expect("the model assembles");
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
        b.iter_batched(
            || Model::build(&case).expect("the model assembles"),
            |fresh| complex_modes(&fresh, &ModeSettings::default()).expect("modes"),
            BatchSize::PerIteration,
        )
    });
    g.throughput(Throughput::Elements(1));
    g.bench_function("tune band 48-51.25 Hz", |b| {
        let options = TuneOptions {
            band_hz: (48.0, 51.25),
            ..TuneOptions::default()
        };
        b.iter(|| {
            one.install(|| {
                TunePlan::with_model(&case, &model, options.clone())
                    .expect("the tuning plan")
                    .solve()
                    .expect("a tuning")
            })
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
