//! The state of a run (SPEC §9), apart from the solver that steps it
//! ([`super::Integrator`]): every number that evolves, serialisable, and the reasons a state
//! is refused by a run it does not belong to.

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::history::HistoryState;

/// The state of a run (SPEC §9): every number that evolves and that the next step reads —
/// step index, time, `q`, `v`, `a` and the memory history of every hereditary material
/// (the direct history's past values, or the fast history's window and exponential
/// accumulators). The [`super::Integrator`] holds only what is fixed for the run (model, `K_eff⁻¹`,
/// weights, settings) and scratch space, and steps a `&mut State`.
///
/// The state is `serde`-serialisable: stepped on after a round trip through any format that
/// keeps `f64` bits (the checkpoints of [`super::checkpoint`]), it gives bit for bit the run
/// that was never interrupted, on a processor that takes the same inner-loop path
/// (the vector and the portable inner-loop kernels round differently). A deserialised state is
/// checked against the integrator by [`super::Integrator::check_state`] before it is stepped.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct State {
    /// Step index n.
    pub step: usize,
    /// Time `t_n = n h` (s).
    pub t: f64,
    /// Displacements `q_n`.
    #[serde(with = "dvector")]
    pub q: DVector<f64>,
    /// Velocities `v_n`.
    #[serde(with = "dvector")]
    pub v: DVector<f64>,
    /// Accelerations `a_n`.
    #[serde(with = "dvector")]
    pub a: DVector<f64>,
    /// The history of every hereditary material (the order of [`crate::model::Model::hereditary`]).
    pub(super) histories: Vec<HistoryState>,
    /// The extrapolated scheme's finer levels (`h/2`, `h/4`, …), in lockstep with this one
    /// (empty for Newmark). With them, `q`, `v`, `a` above are the coarse level's own; the
    /// combined values are those of the rows and the step signals.
    #[serde(default)]
    pub(super) finer: Vec<State>,
}

impl State {
    /// The history state of every hereditary material (the order of [`crate::model::Model::hereditary`]).
    pub fn histories(&self) -> &[HistoryState] {
        &self.histories
    }
}

/// `DVector<f64>` as a plain sequence of `f64` (serde).
mod dvector {
    use nalgebra::DVector;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &DVector<f64>, s: S) -> Result<S::Ok, S::Error> {
        v.as_slice().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<DVector<f64>, D::Error> {
        Ok(DVector::from_vec(Vec::<f64>::deserialize(d)?))
    }
}

/// Why a state cannot be stepped by an integrator ([`super::Integrator::check_state`]): it is not
/// one this integrator's run can reach.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StateError {
    /// `q`, `v` or `a` has another length than the model's coordinates.
    #[error("the state has {found} coordinates, the model {expected}")]
    Coordinates {
        /// Length found.
        found: usize,
        /// The model's coordinates.
        expected: usize,
    },
    /// The step index is past the run's last step, or the time is not the step's.
    #[error(
        "the state at step {step}, t = {t} s is not a step of this run ({steps} steps of {dt} s)"
    )]
    Step {
        /// Step index of the state.
        step: usize,
        /// Time of the state (s).
        t: f64,
        /// Steps of the run.
        steps: usize,
        /// Time step of the run (s).
        dt: f64,
    },
    /// Another number of material histories than the model's hereditary materials.
    #[error("the state has {found} material histories, the model {expected} hereditary materials")]
    Materials {
        /// Histories found.
        found: usize,
        /// The model's hereditary materials.
        expected: usize,
    },
    /// Another number of extrapolation levels than the run's scheme, or a level not at the
    /// coarse step's time.
    #[error("the state has {found} extrapolation levels, the run {expected}")]
    Levels {
        /// Finer levels found.
        found: usize,
        /// The run's finer levels.
        expected: usize,
    },
    /// A history of another method, window, number of exponentials or dimension, or holding
    /// another number of values than the step's.
    #[error("the history of material {material} does not fit this run (another history method, tolerance or length)")]
    History {
        /// Material name.
        material: String,
    },
}
