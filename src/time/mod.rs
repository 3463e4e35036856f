//! Time domain (SPEC §3): Newmark average acceleration with product-integration of every
//! memory term, the rotor programme and loads, and the memory histories; and the extrapolated
//! scheme over it ([`extrapolation`], order 4).
//!
//! The solver ([`Integrator`], fixed for a run) is separate from the run's state ([`State`],
//! serialisable): [`Integrator::run_to`] continues a state, [`checkpoint`] turns states into
//! checkpoint bytes that are refused by another run, so a checkpointed run continued is the
//! uninterrupted run bit for bit (SPEC §9).

mod arrow;
pub mod checkpoint;
pub(crate) mod derived;
pub mod extrapolation;
mod foundation;
pub mod history;
pub(crate) mod integrator;
mod observer;
pub mod rotor;
mod state;
pub mod step_check;
mod trace;

pub(crate) use crate::settings::TimeSettings;
pub use derived::DerivedQuantities;
pub use integrator::{
    Integrator, IntegratorError, MemoryTrace, Progress, Solution, State, StateError,
    SteadyStartError, StepObserver, StepSignals, StepSolve, StopReason,
};

use crate::channel::Channel;

/// Run a model with the given settings, keeping every written row in memory.
///
/// ```
/// use rheodyn::time::{channel_index, simulate_in_memory};
/// use rheodyn::model::{Case, Model, Rotor};
/// use rheodyn::settings::{HistoryMethod, TimeSettings, TimeStep};
/// let case = Case::load(std::path::Path::new("cases/sdof.toml"))?;
/// let model = Model::build(&case)?;
/// let settings = TimeSettings::new(TimeStep::new(1e-3)?, 0.1, HistoryMethod::Direct, 1)?;
/// let (channels, trace, solution) =
///     simulate_in_memory(&model, Rotor::Constant { speed_hz: 10.0 }, settings)?;
/// assert_eq!(solution.stop, rheodyn::time::StopReason::Completed);
/// let t = channel_index(&channels, "time").unwrap();
/// assert_eq!(trace.column(t).len(), 101);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn simulate_in_memory(
    model: &crate::model::Model,
    rotor: crate::model::Rotor,
    settings: TimeSettings,
) -> Result<(Vec<Channel>, MemoryTrace, Solution), IntegratorError> {
    let integ = Integrator::new(model, rotor, settings)?;
    let channels = integ.channels();
    let mut trace = MemoryTrace::default();
    let sol = integ.run(&mut trace);
    Ok((channels, trace, sol))
}

/// Index of a channel by its HDF5 path (a convenience for users; the library looks channels
/// up by id, [`crate::channel::position`]).
pub fn channel_index(channels: &[Channel], path: &str) -> Option<usize> {
    channels.iter().position(|c| c.path == path)
}
