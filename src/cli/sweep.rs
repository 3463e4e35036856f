//! `rheodyn sweep STUDY [-o FILE.csv] [--jobs N] [--shard I/N | --shard slurm] [--resume]`
//!
//! The study's `args` are parsed by the command's own options (so a study accepts exactly
//! what the command does, and computes its figures with the same functions); the sweep itself
//! is [`rheodyn::study::sweep`]. Exit 0 when every point ran, 3 when any point failed (its error
//! is in its row) or a row could not be written, 2 for bad input, 130 when interrupted (every
//! finished row is kept in `<stem>.incomplete.<ext>`; `--resume` carries on). The table and
//! its incomplete file are claimed before any work (SPEC §6): a second run writing either is
//! refused (exit 2, naming it).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

use clap::Parser;

use super::{response, simulate, tune, validate};
use super::{Cli, Command, Failure, EXIT_INTERRUPTED, EXIT_OK, EXIT_RUN_FAILED};
use rheodyn::model::{Case, Model};
use rheodyn::output::number::sig;
use rheodyn::plan::{
    ModesOptions, ModesPlan, PlanError, ResponsePlan, SimulatePlan, TunePlan, ValidatePlan,
    WorkEstimate,
};
use rheodyn::study::headline::{level_maxima, run_up_columns, run_up_figures, AXES};
use rheodyn::study::{check_output, incomplete_path};
use rheodyn::study::{
    parse_with, sweep, Headline, Plan, Progress, Shard, Study, SweepError, SweepOptions,
};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The study file (SPEC §8).
    pub study: PathBuf,
    /// Result table (default out/<study-stem>.csv).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Points run at once (default: every core).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run the points with index mod N = I (`I/N`), or take I and N from a Slurm job array
    /// (`slurm`: SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_COUNT).
    #[arg(long)]
    pub shard: Option<String>,
    /// Skip the points already in the output (or its .incomplete.csv) with the same hash.
    #[arg(long)]
    pub resume: bool,
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

fn channel_columns(model: &Model, suffix: &str) -> Vec<String> {
    model
        .observers()
        .iter()
        .flat_map(|o| AXES.map(|ax| format!("{}.{ax}.{suffix}", o.name)))
        .collect()
}

/// A command with its options, and the model of the base case the columns are made from.
struct CommandHeadline {
    command: Command,
    base: Model,
}

/// A refused point's message, naming the flags as the command does.
fn msg(e: PlanError) -> String {
    e.describe(super::flag)
}

impl Headline for CommandHeadline {
    fn columns(&self) -> Vec<String> {
        let c = &self.base;
        match &self.command {
            Command::Check(_) => vec!["coordinates".into()],
            Command::Response(_) => {
                let mut v = channel_columns(c, "max_level_db");
                v.push("max_level_db".into());
                v
            }
            Command::Modes(_) => (1..=c.dim()).map(|k| format!("mode{k}.f_hz")).collect(),
            Command::Tune(_) => vec!["optimum_hz".into(), "max_level_db".into()],
            Command::Validate(_) => vec!["max_error".into(), "settled".into()],
            Command::Simulate(_) => run_up_columns(c),
            Command::Sweep(_) | Command::Merge(_) => Vec::new(),
        }
    }

    fn evaluate(&self, case: &Case, model: &Model) -> Result<Vec<f64>, String> {
        match &self.command {
            Command::Check(_) => Ok(vec![model.dim() as f64]),
            Command::Response(a) => {
                let plan =
                    ResponsePlan::with_model(case, model, response::options(a)).map_err(msg)?;
                let m = level_maxima(model, &plan.solve());
                let top = m
                    .iter()
                    .map(|m| m.level_db)
                    .fold(f64::NEG_INFINITY, f64::max);
                Ok(m.iter().map(|m| m.level_db).chain([top]).collect())
            }
            Command::Modes(_) => {
                let modes = ModesPlan::with_model(model, ModesOptions::default())
                    .solve()
                    .map_err(|e| e.to_string())?;
                let mut f: Vec<f64> = modes.iter().map(|m| m.f_hz()).collect();
                f.resize(self.base.dim().max(f.len()), f64::NAN);
                Ok(f)
            }
            Command::Tune(a) => {
                // what `tune` prints: the optimum of the reachable chosen channels, or none
                // (NaN) when the objective is insensitive to the tuning
                let options = tune::options(a).map_err(|f| f.message)?;
                let plan = TunePlan::with_model(case, model, options).map_err(msg)?;
                let o = plan.solve().map_err(|e| e.to_string())?;
                Ok(if o.has_optimum {
                    vec![o.result.optimum_hz, o.result.optimum.level_db]
                } else {
                    vec![f64::NAN, f64::NAN]
                })
            }
            Command::Validate(a) => {
                let options = validate::options(a).map_err(|f| f.message)?;
                let plan = ValidatePlan::with_model(case, model, options).map_err(msg)?;
                let s = plan
                    .run(&mut |_, _, _| {}, &mut |_| {})
                    .map_err(|(f, e)| format!("at {f} Hz: {e}"))?;
                Ok(vec![s.max_error, if s.settled { 1.0 } else { 0.0 }])
            }
            Command::Simulate(a) => {
                // the same plan as `simulate` (its step guard included; warnings are the
                // command's, not a study row's); a stop request ends the point
                let plan =
                    SimulatePlan::with_model(case, model, simulate::options(a)).map_err(msg)?;
                let summary = plan
                    .run_summary(&super::signals::stop_requested)
                    .map_err(|e| e.to_string())?;
                Ok(run_up_figures(model, &summary))
            }
            Command::Sweep(_) | Command::Merge(_) => {
                Err("a study cannot run sweep or merge".into())
            }
        }
    }
}

/// The command's options as the study gives them (`args`), parsed by the command itself.
fn parse_command(study: &Study) -> Result<Command, Failure> {
    let mut argv = vec![
        "rheodyn".to_string(),
        study.command.clone(),
        study.case_path.display().to_string(),
    ];
    argv.extend(study.args.iter().cloned());
    let cli = Cli::try_parse_from(&argv).map_err(|e| {
        Failure::bad_input(format!(
            "{}: `args`: {}",
            study.path.display(),
            e.render().to_string().trim()
        ))
    })?;
    let refuse = |what: &str| {
        Err(Failure::bad_input(format!(
            "{}: `args`: {what} has no place in a study: a sweep writes one row per point (and --set overrides belong in [[vary]])",
            study.path.display()
        )))
    };
    let (set, files) = match &cli.command {
        Command::Check(a) => (&a.set, false),
        Command::Response(a) => (&a.set, a.output.is_some() || a.plot.is_some()),
        Command::Modes(a) => (&a.set, a.output.is_some()),
        Command::Tune(a) => (&a.set, a.output.is_some() || a.plot.is_some()),
        Command::Validate(a) => (&a.set, false),
        Command::Simulate(a) => (&a.set, a.output.is_some() || a.plot.is_some()),
        Command::Sweep(_) | Command::Merge(_) => return refuse("sweep or merge"),
    };
    if !set.set.is_empty() {
        return refuse("--set");
    }
    if files {
        return refuse("-o/--plot");
    }
    Ok(cli.command)
}

/// Points checked before the rate of [`check_grid`] is measured (or half a second, whichever
/// comes first).
const RATE_POINTS: u64 = 4096;

/// Every grid point must be a valid case before any work (a drawn point that is not valid is
/// a failed point, recorded in its row). The check itself is work — about 0.1 ms a point, so
/// hours for a 10⁸-point grid — so it is measured on the first points (up to
/// [`RATE_POINTS`] or half a second) and said up front: a warning on stderr with the estimate
/// above [`WARN_SECONDS`](rheodyn::plan::WARN_SECONDS), refused (exit 2, nothing written)
/// above [`REFUSE_SECONDS`]; on a terminal a progress bar follows it.
fn check_grid(
    study: &Study,
    plan: &Plan,
    command: &Command,
    show_progress: bool,
) -> Result<(), Failure> {
    let grid = study.grid_points();
    let samples = study.random.as_ref().map_or(1, |r| r.samples);
    let start = std::time::Instant::now();
    let bar = (show_progress && grid > RATE_POINTS).then(|| {
        let b = indicatif::ProgressBar::new(grid);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} grid points checked, ETA {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let mut measured = false;
    for g in 0..grid {
        let p = plan.point(study, g * samples).map_err(|e| {
            Failure::bad_input(format!(
                "{}: point {}: {e}",
                study.path.display(),
                g * samples
            ))
        })?;
        let grid_only = &p.overrides[..p.grid_overrides];
        let (case, _) = parse_with(&study.case_path, &study.case_text, grid_only).map_err(|e| {
            Failure::bad_input(format!("{}: grid point {g}: {e}", study.path.display()))
        })?;
        // a simulate point without a speed programme (no [rotor], no --speed) cannot run:
        // refused before any work
        if let Command::Simulate(sa) = command {
            rheodyn::plan::programme(&case, sa.speed).map_err(|e| {
                Failure::bad_input(format!(
                    "{}: grid point {g}: {}",
                    study.path.display(),
                    msg(e)
                ))
            })?;
        }
        let done = g + 1;
        if !measured && done < grid && (done == RATE_POINTS || start.elapsed().as_secs_f64() > 0.5)
        {
            measured = true;
            let per_point = start.elapsed().as_secs_f64() / done as f64;
            let work = WorkEstimate {
                what: format!("checking every one of the {grid} grid points before any work"),
                count: format!(
                    "{} ms a point, measured on the first {done}",
                    sig(per_point * 1e3, 2)
                ),
                seconds: per_point * grid as f64,
                reduce: "fewer points in the study's [[vary]] ranges (the sweep then computes every point, which takes longer still)".into(),
            };
            if work.is_refused() {
                return Err(Failure::bad_input(format!(
                    "{}: {}",
                    study.path.display(),
                    work.refusal()
                )));
            }
            if work.is_long() {
                errln!(
                    "warning: {}: {work}; to reduce it: {}",
                    study.path.display(),
                    work.reduce
                );
            }
        }
        if let Some(b) = &bar {
            b.set_position(done);
        }
    }
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    Ok(())
}

/// A progress bar with points done, kept, failed and ETA.
#[derive(Default)]
struct Bar {
    bar: Option<indicatif::ProgressBar>,
    kept: AtomicU64,
    failed: AtomicU64,
}

impl Bar {
    fn show(&self) {
        if let Some(b) = &self.bar {
            b.set_message(format!(
                "{} kept, {} failed",
                self.kept.load(Ordering::SeqCst),
                self.failed.load(Ordering::SeqCst)
            ));
        }
    }
}

impl Progress for Bar {
    fn start(&self, to_run: u64, skipped: u64) {
        self.kept.store(skipped, Ordering::SeqCst);
        if let Some(b) = &self.bar {
            b.set_length(to_run);
        }
        self.show();
    }
    fn point_done(&self, failed: bool) {
        self.failed.fetch_add(u64::from(failed), Ordering::SeqCst);
        if let Some(b) = &self.bar {
            b.inc(1);
        }
        self.show();
    }
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let study = Study::load(&a.study).map_err(|e| Failure::bad_input(e.to_string()))?;
    let command = parse_command(&study)?;
    let (_, base) = parse_with(&study.case_path, &study.case_text, &[])?;
    let plan = Plan::new(&study)
        .map_err(|e| Failure::bad_input(format!("{}: {e}", study.path.display())))?;
    let shard = match a.shard.as_deref() {
        None => Shard::ALL,
        Some("slurm") => {
            Shard::from_slurm(|k| std::env::var(k).ok()).map_err(Failure::bad_input)?
        }
        Some(s) => Shard::parse(s).map_err(Failure::bad_input)?,
    };
    let jobs = match a.jobs {
        Some(0) => {
            return Err(Failure::bad_input(
                "--jobs 0: run at least 1 point at a time",
            ))
        }
        Some(j) => j,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let stem = a
        .study
        .file_stem()
        .map_or_else(|| "study".into(), |s| s.to_string_lossy().into_owned());
    let output = a
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{stem}.csv")));
    check_output(&output).map_err(|e| Failure::bad_input(e.to_string()))?;
    // the table and the incomplete file it is built in are claimed before any work, like
    // every output (SPEC §6): a second run writing either is refused, naming this one, and
    // changes nothing
    for p in [output.clone(), incomplete_path(&output)] {
        if let Err(rheodyn::output::OutputLockError::Unusable { reason, .. }) =
            rheodyn::output::check_usable(&p)
        {
            return Err(Failure::bad_input(format!(
                "-o {}: cannot write there: {reason}",
                output.display()
            )));
        }
    }
    let _claims = super::claim::claim_all([output.as_path()])?;
    check_grid(
        &study,
        &plan,
        &command,
        !a.quiet && std::io::stdout().is_terminal(),
    )?;
    let headline = CommandHeadline { command, base };
    // a first signal only asks the sweep to stop (finished rows are kept, exit 130); a
    // second ends the process at once ([`super::signals`])
    let _cooperation = super::signals::cooperate();
    let bar = (!a.quiet && std::io::stdout().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} points, {msg}, ETA {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let progress = Bar {
        bar,
        ..Bar::default()
    };
    progress.show();
    let opts = SweepOptions {
        output,
        shard,
        jobs,
        resume: a.resume,
    };
    let outcome = sweep(
        &study,
        &plan,
        &headline,
        &opts,
        &progress,
        super::signals::flag(),
    )
    .map_err(|e| match e {
        SweepError::BadInput(m) => Failure::bad_input(m),
        SweepError::Write(m) => Failure::run(m),
    });
    if let Some(b) = &progress.bar {
        b.finish_and_clear();
    }
    let o = outcome?;
    for n in &o.notes {
        errln!("{n}");
    }
    outln!(
        "sweep {}: {} `{}` points{}, {} selected: {} kept from an earlier run, {} computed, {} failed -> {}{}",
        a.study.display(),
        plan.total,
        study.command,
        if shard == Shard::ALL { String::new() } else { format!(" (shard {shard})") },
        o.selected,
        o.skipped,
        o.computed,
        o.failed,
        o.written.display(),
        if o.interrupted { " (interrupted: run again with --resume)" } else { "" }
    );
    Ok(if o.interrupted {
        EXIT_INTERRUPTED
    } else if o.failed > 0 {
        EXIT_RUN_FAILED
    } else {
        EXIT_OK
    })
}
