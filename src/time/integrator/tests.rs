use crate::model::{Case, LoadShape, Model};
use crate::settings::{HistoryMethod, TimeSettings, TimeStep};
use crate::time::{simulate_in_memory, StopReason};

/// The integrator still detects a blow-up when a model bypasses `Model::build`'s guards (an
/// unbalance of 1e305 kg·m set in the built model): it stops at the first step, with the
/// time. A unit test: only the crate itself can build a model past its guards.
#[test]
fn the_integrator_stops_at_a_blow_up_of_a_model_built_past_the_guards() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper_machine.toml");
    let case = Case::load(&path).expect("paper case");
    // past Model::build's check: its loads made unbalances of 1e305 kg·m afterwards
    let mut model = Model::build(&case).expect("paper model");
    for l in &mut model.loads {
        l.shape = match l.shape.clone() {
            LoadShape::Harmonic { vector, .. } => LoadShape::Unbalance {
                v2: nalgebra::DVector::zeros(vector.len()),
                v1: vector,
                mass_radius: 1e305,
            },
            other => other,
        };
    }
    let settings = TimeSettings::new(
        TimeStep::new(1e-4).expect("step"),
        0.01,
        HistoryMethod::fast(1e-10).expect("tolerance"),
        1,
    )
    .expect("settings");
    let (_, trace, sol) = simulate_in_memory(
        &model,
        crate::model::Rotor::Constant { speed_hz: 50.0 },
        settings,
    )
    .expect("integrator");
    match sol.stop {
        StopReason::BlowUp { t } => assert!((t - 1e-4).abs() < 1e-12, "at the first step: {t}"),
        other => panic!("expected a blow-up, got {other:?}"),
    }
    assert!(trace.rows() >= 1 && sol.steps_taken <= 1, "stopped at once");
}
