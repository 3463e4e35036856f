//! rheodyn: a rigid body (six degrees of freedom) on hereditary viscoelastic mounts with
//! dynamic vibration absorbers, in the time and the frequency domain (see `SPEC.md`).
//!
//! * [`model`]: case file → validated [`model::Case`] → matrices ([`model::Model`]);
//! * [`kernel`]: relaxation kernels, Fourier images, product-integration weights,
//!   sums of exponentials;
//! * [`frequency`]: complex-stiffness response, natural frequencies, absorber tuning;
//! * [`time`]: the step-by-step integrator with direct and fast histories;
//! * [`output`]: CSV, HDF5 and SVG exporters behind one streaming trait;
//! * [`steady`]: steady-state harmonic fit of a time history and cross-validation against the
//!   frequency domain (`rheodyn validate`);
//! * [`catalogue`]: the reference problems shared by tests and benchmarks.

pub mod catalogue;
pub mod cli;
pub mod frequency;
pub mod kernel;
pub mod model;
pub mod output;
pub mod steady;
pub mod study;
pub mod time;
