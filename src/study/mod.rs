//! Design studies (SPEC §6 `--set`, `sweep`, `merge`; §8): many variants of one case.
//!
//! * `overrides`: `--set KEY=VALUE` applied to the case TOML before validation;
//! * `file`: the study file (`case`, `command`, `args`, `[[vary]]`, `[random]`);
//! * `points`: grid expansion, seeded draws, the stable point index, hashes;
//! * `shard`: `--shard I/N` and Slurm job arrays;
//! * `table`: result rows (CSV), the incomplete file, `merge`; `h5`: the same as HDF5
//!   (feature `hdf5`);
//! * `run`: the parallel, resumable sweep over a shard's points;
//! * [`headline`]: each command's headline figures, shared with the commands themselves.
//!
//! This layer knows nothing of the command line: a command's options are parsed by the
//! binary, which hands the sweep a [`run::Headline`] evaluator.

pub(crate) mod file;
#[cfg(feature = "hdf5")]
pub mod h5;
pub mod headline;
pub(crate) mod overrides;
pub(crate) mod points;
pub(crate) mod run;
pub(crate) mod shard;
pub(crate) mod table;

pub use file::{Study, StudyError};
pub use overrides::{load_with, parse_with, KeyPath, LoadError, Override, OverrideError};
pub use points::{Plan, Point};
pub use run::{
    check_output, sweep, Headline, Progress, Silent, SweepError, SweepOptions, SweepOutcome,
};
pub use shard::Shard;
pub use table::{incomplete_path, is_h5, merge, Table, TableError};
