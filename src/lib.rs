//! rheodyn: a rigid body (six degrees of freedom) on hereditary viscoelastic mounts with
//! dynamic vibration absorbers, in the time and the frequency domain (see `SPEC.md`).
//!
//! # The face
//!
//! A [`model::Case`] is a validated case file ([`model::Case::load`], [`model::Case::parse`]); a [`model::Model`] is its
//! assembled equations of motion ([`model::Model::build`], the one check of the assembled matrices),
//! carrying everything the results are named and judged by (coordinate and absorber labels,
//! the level reference, the load orders), so that every computation needs only the model:
//!
//! * frequency domain: [`frequency::solve_response`] and [`frequency::ResponseTable`] (amplitudes, levels),
//!   [`frequency::complex_modes`] (complex natural frequencies), [`frequency::tune`] (minimax absorber tuning);
//! * time domain: [`time::Integrator`] with [`settings::TimeSettings`] ([`settings::TimeStep`], [`settings::HistoryMethod`]),
//!   or [`time::simulate_in_memory`] for a run kept in memory;
//! * cross-validation: [`steady::validate_models`], [`steady::validate_at`] (time domain against frequency domain, SPEC §4).
//!
//! Every command of the binary is a [`plan`]: its options ([`plan::SimulateOptions`],
//! [`plan::ValidateOptions`], [`plan::ResponseOptions`], [`plan::TuneOptions`],
//! [`plan::ModesOptions`]) are checked against the case once, by `XxxPlan::new`, which holds
//! every guard of the command and refuses with a [`plan::PlanError`] naming the option; the
//! plan then runs with the functions above. The command line only maps its flags to these
//! options, so a library user gets the same guards.
//!
//! Every item has one path, its module's (`rheodyn::model::Case`, `rheodyn::plan::SimulatePlan`):
//! the crate root re-exports nothing, and a module whose files are one concept re-exports its
//! files' items (`frequency::tune`, not `frequency::tuning::tune`). [`model::Case`] and
//! [`model::Model`] are sealed: their fields are read through accessors (`case.absorbers()`,
//! `model.observers()`), so what [`model::Case::parse`] validated and [`model::Model::build`]
//! checked cannot be changed afterwards; a changed case is a re-validated text
//! ([`study::parse_with`] with `--set` overrides).
//!
//! Errors are typed: [`model::CaseError`] (with a [`model::Diagnostic`]: file, line, column, key),
//! [`settings::SettingsError`], [`time::IntegratorError`], [`frequency::ModesError`], [`steady::ValidateError`].
//!
//! ```
//! use rheodyn::frequency::{ResponseTable, solve_response};
//! use rheodyn::model::{Case, Model};
//! let case = Case::load(std::path::Path::new("cases/paper_machine.toml"))?;
//! let model = Model::build(&case)?;
//! let freqs = [49.0, 50.0, 51.0];
//! let q = solve_response(&model, &freqs, 1);
//! let table = ResponseTable::new(&model, &freqs, &q, 1);
//! let level = table.column("paw1.x.level_db").expect("an observed point");
//! assert!(level.iter().all(|l| l.is_finite()));
//! # Ok::<(), rheodyn::model::CaseError>(())
//! ```
//!
//! # Modules
//!
//! * [`model`]: case file → validated [`model::Case`] → matrices ([`model::Model`]);
//! * [`settings`]: the time-domain vocabulary, validated at construction;
//! * [`kernel`]: relaxation kernels, Fourier images, product-integration weights and every
//!   other quadrature of the kernel, sums of exponentials;
//! * [`frequency`]: the dynamic stiffness `D(ω)`, response, natural frequencies, tuning;
//! * [`time`]: the step-by-step integrator with direct and fast histories;
//! * [`plan`]: every command's options, guards and run, checked once against the case;
//! * [`steady`]: steady-state harmonic fit of a time history and cross-validation;
//! * [`evaluation`]: run-up evaluation: order tracking from every step and the summary (SPEC §7);
//! * [`study`]: design studies: `--set` overrides, grids and seeded Monte Carlo draws of a
//!   case, the parallel, resumable, sharded sweep and its result tables (`.h5` tables with
//!   feature `hdf5`);
//! * [`channel`]: what a result channel is ([`channel::ChannelId`]: element, quantity, axis,
//!   measure, tracked order) and how it is written ([`channel::Channel`]: HDF5 path, CSV name, units),
//!   derived in one place for every trace, tracking, response and compared channel; the
//!   channel table of SPEC §6;
//! * [`output`]: CSV, HDF5 (feature `hdf5`, default) and SVG exporters.
//!
//! # Features
//!
//! * `hdf5` (default): the HDF5 exporter, which links libhdf5;
//! * `cli` (default): the `rheodyn` binary (implies `hdf5`).
//!
//! `cargo build --lib --no-default-features` needs no C library.
//!
//! # Environment
//!
//! `RHEODYN_SIMD=off` makes the fast history and the integrator use their portable (scalar)
//! kernels even where AVX2 and FMA are available (read once per process).

pub mod channel;
pub mod evaluation;
pub mod frequency;
pub mod kernel;
pub mod model;
pub mod output;
pub mod plan;
pub mod settings;
mod simd;
pub mod steady;
pub mod study;
pub mod time;
