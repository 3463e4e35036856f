//! Run a run-up in the time domain and read the result in memory.
//!
//! The shipped paper machine runs up from 46 to 53 Hz in 2 s (fast history); every 10th step
//! is kept in memory, and the largest vertical acceleration of each observed point is read
//! from the trace together with the rotor speed where it occurred.
//!
//! Run: `cargo run --release --example run_up_in_memory`

use std::path::Path;

use rheodyn::model::{Case, Model, Rotor};
use rheodyn::settings::{HistoryMethod, TimeSettings, TimeStep};
use rheodyn::time::{channel_index, simulate_in_memory, StopReason};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper_machine.toml");
    let case = Case::load(&path)?;
    let model = Model::build(&case)?;
    let rotor = Rotor::RunUp {
        from_hz: 46.0,
        to_hz: 53.0,
        duration_s: 2.0,
    };
    let settings = TimeSettings::new(TimeStep::new(1e-4)?, 2.0, HistoryMethod::fast(1e-10)?, 10)?;
    let (channels, trace, solution) = simulate_in_memory(&model, rotor, settings)?;
    assert_eq!(solution.stop, StopReason::Completed);
    println!(
        "{}: {} steps, {} rows of {} channels in memory, {:?} exponentials per material",
        case.title(),
        solution.steps_taken,
        trace.rows(),
        channels.len(),
        solution.history_terms
    );

    let speed = trace.column(channel_index(&channels, "rotor/speed_hz").expect("speed"));
    let vertical = model.vertical().name();
    for o in model.observers() {
        let path = format!("observe/{}/acceleration/{vertical}", o.name);
        let c = channel_index(&channels, &path).expect("observed point");
        let a = trace.column(c);
        let (i, peak) = a
            .iter()
            .map(|x| x.abs())
            .enumerate()
            .max_by(|x, y| x.1.total_cmp(&y.1))
            .expect("rows");
        println!(
            "{path}: largest |a| {peak:.4e} {} at {:.3} Hz",
            channels[c].units, speed[i]
        );
    }
    Ok(())
}
