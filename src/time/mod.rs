//! Time domain (SPEC §3): Newmark average acceleration with product-integration of every
//! memory term, the rotor programme and loads, and the memory histories.

mod arrow;
pub mod derived;
pub mod history;
pub mod integrator;
pub mod rotor;

pub use derived::DerivedQuantities;
pub use history::HistoryMethod;
pub use integrator::{
    Integrator, IntegratorError, IntegratorSettings, MemoryTrace, Progress, Solution, State,
    StepObserver, StepSolve, StopReason, TraceChannel,
};

/// Run a model with the given settings, keeping every written row in memory.
pub fn simulate_in_memory(
    model: &crate::model::Model,
    rotor: crate::model::Rotor,
    settings: IntegratorSettings,
) -> Result<(Vec<TraceChannel>, MemoryTrace, Solution), IntegratorError> {
    let integ = Integrator::new(model, rotor, settings)?;
    let channels = integ.channels();
    let mut trace = MemoryTrace::default();
    let sol = integ.run(&mut trace);
    Ok((channels, trace, sol))
}

/// Index of a channel by its HDF5 path.
pub fn channel_index(channels: &[TraceChannel], path: &str) -> Option<usize> {
    channels.iter().position(|c| c.path == path)
}
