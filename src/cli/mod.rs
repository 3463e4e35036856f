//! The command line (SPEC §6). Library errors are typed; they become messages and exit
//! statuses here: 0 success, 1 `validate` found a disagreement, 2 bad input (nothing written),
//! 3 a run that started and failed (I/O, numerical blow-up), 4 `validate` cannot validate the
//! case at a speed (its transient outlives `--max-duration`), 130 interrupted.

#[macro_use]
pub(crate) mod stdout;
mod check;
mod claim;
mod export;
mod merge;
mod modes;
mod response;
mod signals;
mod simulate;
mod simulate_plot;
mod simulate_waterfall;
mod sweep;
mod tune;
mod validate;

use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand};

use rheodyn::model::{Case, CaseError, Model};
use rheodyn::plan::{PlanError, PlanOption};
use rheodyn::study::{LoadError, Override};

/// Exit statuses.
pub const EXIT_OK: i32 = 0;
pub const EXIT_DISAGREE: i32 = 1;
pub const EXIT_BAD_INPUT: i32 = 2;
pub const EXIT_RUN_FAILED: i32 = 3;
/// `validate`: the case cannot be validated at a speed (its transient outlives the limit).
pub const EXIT_CANNOT_VALIDATE: i32 = 4;
pub const EXIT_INTERRUPTED: i32 = 130;

#[derive(Parser, Debug)]
#[command(
    name = "rheodyn",
    version,
    about = "Rigid body on hereditary viscoelastic mounts with dynamic vibration absorbers"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Validate a case and print the model: coordinates, masses, materials, absorbers, elastic modes.
    Check(check::Args),
    /// Steady-state response over a frequency grid: amplitudes and levels in dB.
    Response(response::Args),
    /// Complex natural frequencies of the hereditary model.
    Modes(modes::Args),
    /// Time-domain run (run-up or constant speed), streamed to HDF5 or CSV.
    Simulate(simulate::Args),
    /// Minimax tuning of all absorbers over a speed band.
    Tune(tune::Args),
    /// Time domain against frequency domain at constant speeds (steady-state fit).
    Validate(validate::Args),
    /// Run one command over the variants of a case described by a study file (SPEC §8).
    Sweep(sweep::Args),
    /// Join the result tables of a study's shards in point order.
    Merge(merge::Args),
}

/// `--set KEY=VALUE` (repeatable), shared by every command that reads a case.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct SetArgs {
    /// Override a case value before validation: a dotted key with 1-based indices or `*` and
    /// a TOML value, e.g. --set absorber[2].tuned_hz=[50.5] --set materials.mount.A=0.012.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl SetArgs {
    /// The parsed overrides (exit 2 naming the bad one).
    pub fn overrides(&self) -> Result<Vec<Override>, Failure> {
        self.set
            .iter()
            .map(|s| Override::parse(s).map_err(|e| Failure::bad_input(e.to_string())))
            .collect()
    }
}

/// An error at the command-line edge, with its exit status.
#[derive(Debug)]
pub struct Failure {
    pub status: i32,
    pub message: String,
}

impl Failure {
    pub fn bad_input(message: impl Into<String>) -> Failure {
        Failure {
            status: EXIT_BAD_INPUT,
            message: message.into(),
        }
    }
    pub fn run(message: impl Into<String>) -> Failure {
        Failure {
            status: EXIT_RUN_FAILED,
            message: message.into(),
        }
    }
}

impl From<CaseError> for Failure {
    fn from(e: CaseError) -> Self {
        Failure::bad_input(e.to_string())
    }
}

/// The flag of a plan's option.
pub(crate) fn flag(o: PlanOption) -> String {
    match o {
        PlanOption::Dt => "--dt",
        PlanOption::Duration => "--duration",
        PlanOption::History => "--history",
        PlanOption::Tolerance => "--tolerance",
        PlanOption::Every => "--every",
        PlanOption::Speed => "--speed",
        PlanOption::At => "--at",
        PlanOption::MaxDuration => "--max-duration",
        PlanOption::From => "--from",
        PlanOption::To => "--to",
        PlanOption::Points => "--points",
        PlanOption::Order => "--order",
        PlanOption::Band => "--band",
        PlanOption::Search => "--search",
        PlanOption::Quantity => "--quantity",
        PlanOption::Channel => "--channel",
        PlanOption::Mistune => "--mistune",
        PlanOption::CheckpointEvery => "--checkpoint-every",
        PlanOption::Input => "--input",
        PlanOption::Base => "--base",
    }
    .to_string()
}

/// A refused plan: exit 2, the message naming the flags.
impl From<PlanError> for Failure {
    fn from(e: PlanError) -> Self {
        Failure::bad_input(e.describe(flag))
    }
}

impl From<LoadError> for Failure {
    fn from(e: LoadError) -> Self {
        Failure::bad_input(e.to_string())
    }
}

/// Load and validate a case with its `--set` overrides (exit 2 on any problem).
pub(crate) fn load(path: &Path, set: &SetArgs) -> Result<(Case, Model), Failure> {
    Ok(rheodyn::study::load_with(path, &set.overrides()?)?)
}

/// `out/<case-stem>.<ext>` unless given.
pub(crate) fn default_output(case: &Case, given: Option<&PathBuf>, ext: &str) -> PathBuf {
    given
        .cloned()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{}.{ext}", case.stem())))
}

/// Run the command line; returns the exit status.
pub fn main() -> i32 {
    signals::install();
    stdout::finish(run_command())
}

fn run_command() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) if e.use_stderr() => {
            // a usage error: exit 2 whether or not stderr can take the message
            let _ = e.print();
            return EXIT_BAD_INPUT;
        }
        Err(e) => {
            // `--help`, `--version`: stdout like every other output, so that a stdout that
            // cannot be written (`> /dev/full`) is a failure (exit 3, said on stderr) by
            // `stdout::finish`, and a closed pipe (`| head -1`) ends quietly
            let rendered = e.render();
            let shown = if std::io::IsTerminal::is_terminal(&std::io::stdout()) {
                rendered.ansi().to_string()
            } else {
                rendered.to_string()
            };
            stdout::text(stdout::Stream::Out, &shown);
            return EXIT_OK;
        }
    };
    let result = match cli.command {
        Command::Check(a) => check::run(&a),
        Command::Response(a) => response::run(&a),
        Command::Modes(a) => modes::run(&a),
        Command::Simulate(a) => simulate::run(&a),
        Command::Tune(a) => tune::run(&a),
        Command::Validate(a) => validate::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::Merge(a) => merge::run(&a),
    };
    match result {
        Ok(status) => status,
        Err(f) => {
            errln!("error: {}", f.message);
            f.status
        }
    }
}
