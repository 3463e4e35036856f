//! `simulate --checkpoint-every SECONDS` and `simulate --continue` (SPEC §9).
//!
//! * `--checkpoint-every S`: every `S` seconds of simulated time (rounded to whole steps, at
//!   least one), after the trace rows and tracking rows up to that step are flushed, the run
//!   writes `<output-stem>.checkpoint` beside the output, atomically (a temporary sibling
//!   renamed over it): the integrator's [`State`], the run-up evaluation's [`RunUpState`],
//!   the `--plot` curves so far, the rows written and — for a CSV trace — the byte length of
//!   the trace (and of its tracking CSV) at that point. The bytes carry the header of
//!   [`rheodyn::time::checkpoint`]: format version and the fingerprint of the case text (with
//!   its `--set`s), the time settings, the speed programme, the output format and whether
//!   `--plot` is given.
//! * `--continue` (same case and flags) reads that checkpoint, reopens
//!   `<stem>.incomplete.<ext>`, cuts it back to the rows the checkpoint recorded (HDF5:
//!   datasets resized; CSV: file truncated to the recorded length) and carries on to the end;
//!   then it finishes like an uninterrupted run — the complete file renamed into place, the
//!   checkpoint removed — and the datasets equal those of the run that was never stopped, bit
//!   for bit. A missing, foreign (another case, another flag) or corrupt checkpoint, or a
//!   missing trace, is refused with exit 2 before anything is written.
//! * A run without `--continue` removes a checkpoint left at its output (it starts over).
//! * What differs in a continued file: the root attributes `created_utc` and `command_line`
//!   are the first run's; `continued_utc` and `continued_command_line` record the last
//!   continuation.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::super::simulate_plot::PlotCollector;
use super::{Args, CliObserver, TrackingCsv, TrackingOut};
use crate::cli::Failure;
use rheodyn::channel::Channel;
use rheodyn::evaluation::{RunUp, RunUpState};
use rheodyn::model::{Case, Rotor};
use rheodyn::output::{self, AttrValue, ChannelSink, CsvSink, Hdf5Sink};
use rheodyn::settings::TimeSettings;
use rheodyn::time::checkpoint::{decode, encode, Fingerprint};
use rheodyn::time::{Integrator, Solution, State, StopReason};

/// The checkpoint of an output: `<stem>.checkpoint` beside it.
pub fn checkpoint_path(out: &Path) -> PathBuf {
    out.with_extension("checkpoint")
}

/// Where the trace stood at the checkpoint.
#[derive(Debug, Serialize, Deserialize)]
pub enum TraceMark {
    /// HDF5: rows of the trace and of the `/tracking` table.
    Hdf5 {
        /// Trace rows.
        rows: u64,
        /// Tracking rows.
        tracking_rows: u64,
    },
    /// CSV: bytes and rows of the trace and of the tracking CSV (when there is one).
    Csv {
        /// Trace bytes.
        bytes: u64,
        /// Trace rows.
        rows: u64,
        /// Tracking CSV bytes and rows.
        tracking: Option<(u64, u64)>,
    },
}

/// What a checkpoint holds.
#[derive(Serialize, Deserialize)]
pub struct Saved {
    /// The integrator's state.
    pub state: State,
    /// Order tracking and summary.
    pub run_up: RunUpState,
    /// The `--plot` curves so far.
    pub plot: Option<PlotCollector>,
    /// Where the trace stood.
    pub trace: TraceMark,
}

/// The checkpoints of one run.
pub struct Checkpoints {
    /// `<stem>.checkpoint`.
    pub path: PathBuf,
    /// Steps between checkpoints (`--checkpoint-every`).
    pub every: Option<usize>,
    fingerprint: Fingerprint,
}

impl Checkpoints {
    /// The checkpoints of a run of `case` with `settings` under `rotor`, writing `out` as
    /// `ext`; `--checkpoint-every` checked (exit 2).
    pub fn new(
        case: &Case,
        a: &Args,
        settings: &TimeSettings,
        rotor: &Rotor,
        every_steps: Option<usize>,
        ext: &str,
        out: &Path,
    ) -> Result<Checkpoints, Failure> {
        let every = every_steps;
        let plot = if a.plot.is_some() { "plot" } else { "no plot" };
        Ok(Checkpoints {
            path: checkpoint_path(out),
            every,
            fingerprint: Fingerprint::of_run(case.text(), settings, rotor, &[ext, plot]),
        })
    }

    /// The step the next leg of the run goes to from `step`: the next checkpoint, or the end.
    pub fn next_stop(&self, step: usize, steps: usize) -> usize {
        match self.every {
            Some(k) => (step / k + 1).saturating_mul(k).min(steps),
            None => steps,
        }
    }

    /// The checkpoint to continue from (exit 2 when missing, foreign or corrupt).
    pub fn read(&self) -> Result<Saved, Failure> {
        let p = self.path.display();
        let bytes = std::fs::read(&self.path).map_err(|e| {
            Failure::bad_input(if e.kind() == std::io::ErrorKind::NotFound {
                format!("--continue: there is no checkpoint {p} to continue from (run simulate with --checkpoint-every first)")
            } else {
                format!("--continue: cannot read the checkpoint {p}: {e}")
            })
        })?;
        decode(&bytes, &self.fingerprint)
            .map_err(|e| Failure::bad_input(format!("--continue: {p}: {e}; nothing was written")))
    }

    /// Flush the trace (and tracking rows) and write the checkpoint of `state` atomically.
    pub fn write(&self, obs: &mut CliObserver<'_>, state: &State) -> Result<(), String> {
        obs.sink
            .set_attr("steps_written", AttrValue::U64(obs.rows))
            .and_then(|()| obs.sink.flush())
            .map_err(|e| e.to_string())?;
        let trace = match &mut obs.tracking {
            Some(TrackingOut::Csv(csv)) => {
                csv.sink.flush().map_err(|e| e.to_string())?;
                TraceMark::Csv {
                    bytes: obs.sink.bytes_written().unwrap_or(0),
                    rows: obs.rows,
                    tracking: Some((csv.sink.bytes_written().unwrap_or(0), obs.tracking_rows)),
                }
            }
            _ => match obs.sink.bytes_written() {
                Some(bytes) => TraceMark::Csv {
                    bytes,
                    rows: obs.rows,
                    tracking: None,
                },
                None => TraceMark::Hdf5 {
                    rows: obs.rows,
                    tracking_rows: obs.tracking_rows,
                },
            },
        };
        let saved = SavedRef {
            state,
            run_up: obs.run_up.state(),
            plot: obs.plot.as_ref(),
            trace,
        };
        let bytes = encode(&self.fingerprint, &saved).map_err(|e| e.to_string())?;
        output::write_atomic(&self.path, &bytes).map_err(|e| e.to_string())
    }
}

/// [`Saved`] by reference (the same encoding).
#[derive(Serialize)]
struct SavedRef<'a> {
    state: &'a State,
    run_up: RunUpState,
    plot: Option<&'a PlotCollector>,
    trace: TraceMark,
}

/// The root attributes a continuation sets.
pub fn continued_attrs() -> Vec<(String, AttrValue)> {
    let command_line: Vec<String> = std::env::args_os()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    vec![
        (
            "continued_utc".into(),
            AttrValue::Str(output::utc_now_iso8601()),
        ),
        (
            "continued_command_line".into(),
            AttrValue::Str(command_line.join(" ")),
        ),
    ]
}

/// A checkpoint read and checked against this run, its evaluation restored.
pub struct Resumed {
    state: State,
    trace: TraceMark,
}

/// Where a continued run starts: the state and the rows already written.
pub struct Start {
    /// The checkpoint's state.
    pub state: State,
    /// Trace rows written.
    pub rows: u64,
    /// Tracking rows written.
    pub tracking_rows: u64,
}

/// Read the checkpoint, check it against this run and restore the evaluation (`run_up`) and
/// the `--plot` curves from it; the trace files must exist. Exit 2, nothing written, on any
/// mismatch.
pub fn prepare(
    checkpoints: &Checkpoints,
    integ: &Integrator<'_>,
    run_up: &mut RunUp,
    plot: &mut Option<PlotCollector>,
    writing: &Path,
    tracking_writing: Option<&Path>,
) -> Result<Resumed, Failure> {
    let saved = checkpoints.read()?;
    let p = checkpoints.path.display();
    let refuse =
        |what: String| Failure::bad_input(format!("--continue: {p}: {what}; nothing was written"));
    integ
        .check_state(&saved.state)
        .map_err(|e| refuse(e.to_string()))?;
    run_up
        .restore(saved.run_up)
        .map_err(|e| refuse(e.to_string()))?;
    match (plot.as_mut(), saved.plot) {
        (None, _) => {}
        (Some(fresh), Some(curves)) if fresh.same_layout(&curves) => *fresh = curves,
        (Some(_), _) => return Err(refuse("its --plot curves do not fit this run".into())),
    }
    let tracking = match &saved.trace {
        TraceMark::Csv {
            tracking: Some(_), ..
        } => tracking_writing,
        _ => None,
    };
    for file in std::iter::once(writing).chain(tracking) {
        if !file.is_file() {
            return Err(refuse(format!(
                "the trace it continues, {}, is missing",
                file.display()
            )));
        }
    }
    Ok(Resumed {
        state: saved.state,
        trace: saved.trace,
    })
}

/// The sinks of a continued run: the trace `writing` (and the tracking CSV) reopened and cut
/// back to the checkpoint, the continuation recorded in the root attributes.
#[allow(clippy::type_complexity)]
pub fn reopen(
    resumed: Resumed,
    ext: &str,
    writing: &Path,
    channels: &[Channel],
    tracking_writing: Option<&Path>,
    tracking_channels: &[Channel],
) -> Result<(Box<dyn ChannelSink>, Option<TrackingOut>, Option<Start>), Failure> {
    let refuse = |e: output::OutputError| {
        Failure::bad_input(format!(
            "--continue: the trace does not fit the checkpoint: {e}"
        ))
    };
    let (mut sink, tracking, rows, tracking_rows): (Box<dyn ChannelSink>, _, _, _) =
        match (ext, resumed.trace) {
            (
                "h5",
                TraceMark::Hdf5 {
                    rows,
                    tracking_rows,
                },
            ) => {
                let tables: Vec<(&[Channel], u64)> = if tracking_channels.is_empty() {
                    Vec::new()
                } else {
                    vec![(tracking_channels, tracking_rows)]
                };
                let sink = Hdf5Sink::reopen(
                    writing,
                    channels,
                    rows,
                    &tables,
                    output::chunk_rows_for(channels.len()),
                )
                .map_err(refuse)?;
                let tracking = (!tables.is_empty()).then_some(TrackingOut::Table(0));
                (Box::new(sink), tracking, rows, tracking_rows)
            }
            (
                "csv",
                TraceMark::Csv {
                    bytes,
                    rows,
                    tracking,
                },
            ) => {
                let sink = CsvSink::reopen_streaming(writing, channels.len(), bytes, rows)
                    .map_err(refuse)?;
                let (out, tracking_rows) = match (tracking, tracking_writing) {
                    (Some((tb, tr)), Some(w)) if !tracking_channels.is_empty() => {
                        let (csv_channels, columns) =
                            rheodyn::channel::tracking_csv(tracking_channels);
                        let t = CsvSink::reopen_streaming(w, csv_channels.len(), tb, tr)
                            .map_err(refuse)?;
                        let out = TrackingOut::Csv(Box::new(TrackingCsv {
                            sink: t,
                            row: vec![0.0; columns.len()],
                            columns,
                        }));
                        (Some(out), tr)
                    }
                    (None, _) if tracking_channels.is_empty() => (None, 0),
                    _ => {
                        return Err(Failure::bad_input(
                            "--continue: the checkpoint's tracking table does not fit this run",
                        ))
                    }
                };
                (Box::new(sink), out, rows, tracking_rows)
            }
            _ => {
                return Err(Failure::bad_input(format!(
                    "--continue: the checkpoint is not of a .{ext} trace"
                )))
            }
        };
    for (name, value) in continued_attrs() {
        sink.set_attr(&name, value)
            .map_err(|e| Failure::run(e.to_string()))?;
    }
    Ok((
        sink,
        tracking,
        Some(Start {
            state: resumed.state,
            rows,
            tracking_rows,
        }),
    ))
}

/// Run from `from` (the initial state when `None`) to the end in legs ending at the
/// checkpoints, writing one after each leg that ends there.
pub fn run_legs(
    integ: &mut Integrator<'_>,
    checkpoints: &Checkpoints,
    mut from: Option<State>,
    obs: &mut CliObserver<'_>,
) -> Result<Solution, Failure> {
    let steps = integ.settings().steps();
    loop {
        let at = from.as_ref().map_or(0, |s| s.step);
        let until = checkpoints.next_stop(at, steps);
        let sol = integ
            .run_to(from, until, obs)
            .map_err(|e| Failure::bad_input(format!("--continue: {e}")))?;
        if sol.stop != StopReason::Completed
            || sol.final_state.step >= steps
            || checkpoints.every.is_none()
        {
            return Ok(sol);
        }
        if let Err(e) = checkpoints.write(obs, &sol.final_state) {
            let why = format!("checkpoint {}: {e}", checkpoints.path.display());
            return Ok(Solution {
                stop: StopReason::RecordFailed(why),
                ..sol
            });
        }
        from = Some(sol.final_state);
    }
}
