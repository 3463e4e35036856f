//! rheodyn: a rigid body (six degrees of freedom) on hereditary viscoelastic mounts with
//! dynamic vibration absorbers, in the time and the frequency domain (see `SPEC.md`).
//!
//! * [`model`]: case file → validated [`model::Case`] → matrices ([`model::Model`]);
//! * [`kernel`]: relaxation kernels, Fourier images, product-integration weights,
//!   sums of exponentials;
//! * [`frequency`]: complex-stiffness response, natural frequencies, absorber tuning.

pub mod catalogue;
pub mod cli;
pub mod frequency;
pub mod kernel;
pub mod model;
