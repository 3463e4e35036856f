use rheodyn::catalogue::paper_machine;
use rheodyn::frequency::tuning::*;
use rheodyn::frequency::*;
use rheodyn::model::Model;
fn main() {
    let case = paper_machine();
    let bare = case.without_absorbers();
    let mb = Model::build(&bare);
    let modes = complex_modes(&mb, &ModeSettings::default()).unwrap();
    for m in &modes {
        println!(
            "bare mode {:.4} Hz decay {:.4} zeta {:.5} dom {}",
            m.f_hz(),
            m.decay(),
            m.damping_ratio(),
            mb.names[m.dominant]
        );
    }
    let s = TuneSettings::default();
    let mut ws = FrequencyWorkspace::new(&mb);
    println!(
        "bare 50 Hz: {:?}",
        max_level_at(&bare, &mb, &mut ws, 50.0, 1)
    );
    let m = Model::build(&case);
    let mut ws = FrequencyWorkspace::new(&m);
    for f in [48.0, 50.0, 51.25] {
        println!("tuned50 {f}: {:?}", max_level_at(&case, &m, &mut ws, f, 1));
    }
    let modes = complex_modes(&m, &ModeSettings::default()).unwrap();
    for md in &modes {
        println!(
            "mode {:.4} Hz decay {:.4} dom {}",
            md.f_hz(),
            md.decay(),
            m.names[md.dominant]
        );
    }
    let c515 = case.retuned(51.5);
    let m515 = Model::build(&c515);
    println!(
        "tuned51.5 band max: {:?}",
        band_maximum(&c515, &m515, 48.0, 51.25, 1, &s)
    );
    println!(
        "tuned50 band max: {:?}",
        band_maximum(&case, &m, 48.0, 51.25, 1, &s)
    );
    let t0 = std::time::Instant::now();
    let r = tune(&case, (48.0, 51.25), (49.0, 53.0), 1, &s);
    println!(
        "optimum {} {:?} in {:?}",
        r.optimum_hz,
        r.optimum,
        t0.elapsed()
    );
}
