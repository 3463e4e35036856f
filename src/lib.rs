//! rheodyn: a rigid body (six degrees of freedom) on hereditary viscoelastic mounts with
//! dynamic vibration absorbers, in the time and the frequency domain. See `SPEC.md`.

pub mod kernel;
pub mod output;
