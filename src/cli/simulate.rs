//! `rheodyn simulate CASE [--dt --duration --history --every --speed HZ] [-o FILE.h5|.csv] [--plot FILE.svg]
//! [--waterfall FILE.svg [--waterfall-channel PATH]] (`super::simulate_waterfall`)
//! [--checkpoint-every SECONDS] [--continue]`
//!
//! The trace is streamed to the sink as the run goes (flushed at least every 2 s of wall time);
//! Ctrl-C and SIGTERM stop the run cleanly, a non-finite state stops it with the time; every
//! stop leaves a readable file with `complete = false` and `stop_reason`. Every name the run
//! writes (trace, tracking CSV, plot, checkpoint, each with its `<stem>.incomplete.<ext>`) is
//! claimed before any work ([`super::claim`]). A complete run renames its trace, tracking
//! CSV and `--plot` into place together; any other run leaves every file at those paths as it
//! was and writes its partial plot to `<plot-stem>.incomplete.svg`, `INCOMPLETE` in a red
//! line above its title. With
//! `--checkpoint-every` the run can be continued from its last checkpoint by `--continue`
//! ([`checkpoint`]).

mod checkpoint;
mod flags;
mod observer;
mod outputs;

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use super::claim::Staged;
use super::simulate_plot::PlotCollector;
use super::simulate_waterfall::{choose_channel, WaterfallCollector};
use super::{default_output, load, Failure, EXIT_INTERRUPTED, EXIT_OK, EXIT_RUN_FAILED};
use observer::{CliObserver, TrackingCsv, TrackingOut, FLUSH_EVERY};
use rheodyn::channel::Channel;
use rheodyn::evaluation::RunUp;
use rheodyn::output::html::RunReport;
use rheodyn::output::orders::OrderTracks;
use rheodyn::output::runup_plot::render_run_up_svg;
use rheodyn::output::{self, AttrValue, ChannelSink, CsvSink, Hdf5Sink, RunStatus};
use rheodyn::plan::{HistoryChoice, SimulateOptions, SimulatePlan};
use rheodyn::settings::Scheme;
use rheodyn::time::StopReason;

#[derive(clap::Args, Debug)]
pub struct Args {
    pub case: PathBuf,
    #[command(flatten)]
    pub set: super::SetArgs,
    /// Time step, s (default: the case's [time] dt).
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Simulated duration, s.
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<f64>,
    /// History evaluation: fast (sum of exponentials) or direct (full sum).
    #[arg(long, value_parser = ["fast", "direct"])]
    pub history: Option<String>,
    /// Relative kernel tolerance of the fast history.
    #[arg(long, allow_hyphen_values = true)]
    pub tolerance: Option<f64>,
    /// Write every N-th step.
    #[arg(long, allow_hyphen_values = true)]
    pub every: Option<usize>,
    /// Step scheme: newmark (order 2, the reference) or extrapolated (Newmark at h, h/2, h/4
    /// combined by Richardson extrapolation: order 4, about 7x the steps).
    #[arg(long, value_parser = ["newmark", "extrapolated"])]
    pub scheme: Option<String>,
    /// Run at this constant rotor speed (Hz) instead of the case's programme.
    #[arg(long, allow_hyphen_values = true)]
    pub speed: Option<f64>,
    /// Output: .h5 (default out/<case-stem>.h5) or .csv (short runs).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Run-up plot: tracked level of the vertical axis against rotor speed per observed point
    /// with the steady state, band, limit and peak; absorber strokes below (SPEC §7).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// HTML report: one self-contained file (no network) with the verdict, the summary
    /// tables, the figures, the case and the provenance; `<stem>.incomplete.html` for a run
    /// that did not finish.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Waterfall (SVG): the spectrum of one channel per 1 s Hann window (50 % overlap)
    /// against rotor speed, order lines overlaid; order cuts and the overall level below.
    #[arg(long, value_name = "FILE.svg")]
    pub waterfall: Option<PathBuf>,
    /// The waterfall's channel: a trace channel's HDF5 path (SPEC §6), default the first
    /// observed point's acceleration along the vertical axis.
    #[arg(long, value_name = "PATH", requires = "waterfall")]
    pub waterfall_channel: Option<String>,
    /// No progress output.
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Write `<output-stem>.checkpoint` every SECONDS of simulated time (rounded to whole
    /// steps), after flushing the trace, so that `--continue` can carry an interrupted run on.
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub checkpoint_every: Option<f64>,
    /// Continue the interrupted run of the same case and flags from its checkpoint
    /// (`<output-stem>.checkpoint`, written by `--checkpoint-every`).
    #[arg(long = "continue")]
    pub resume: bool,
    /// Tracked orders against rotor speed: .csv (one row per order and window) or .uff
    /// (UFF58 order tracks, abscissa rpm); written when the run completes (not with
    /// --continue: the tracks are collected over the whole run).
    #[arg(long, value_name = "FILE")]
    pub orders: Option<PathBuf>,
    /// With --orders FILE.uff: write binary UFF 58b (every value an IEEE double, read back
    /// exactly) instead of ASCII 58 (13-column rpm fields).
    #[arg(long)]
    pub uff_binary: bool,
    /// Shock response spectra of the observed points (maximax absolute acceleration, damping
    /// `[evaluation] srs_damping`, default 5 %; a case with a `[[base]]` pulse or record): .csv (`frequency_hz`, then
    /// `<point>.<axis>.srs_m_s2`) or .svg (the plot); written when the run completes (not with
    /// --continue: the spectra are collected over the whole run).
    #[arg(long, value_name = "FILE")]
    pub srs: Option<PathBuf>,
}

/// The tracking CSV beside a CSV trace `out`: `<stem>.tracking.csv`.
pub fn tracking_csv_path(out: &std::path::Path) -> PathBuf {
    let stem = out
        .file_stem()
        .map_or_else(|| "simulate".into(), |s| s.to_string_lossy().into_owned());
    out.with_file_name(format!("{stem}.tracking.csv"))
}

/// The options of a run, from the flags.
pub fn options(a: &Args) -> SimulateOptions {
    SimulateOptions {
        dt: a.dt,
        duration_s: a.duration,
        history: a.history.as_deref().map(|h| match h {
            "direct" => HistoryChoice::Direct,
            _ => HistoryChoice::Fast,
        }),
        tolerance: a.tolerance,
        every: a.every.map(|e| e as u64),
        speed_hz: a.speed,
        checkpoint_every_s: a.checkpoint_every,
        scheme: a.scheme.as_deref().and_then(Scheme::from_name),
    }
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let (case, model) = load(&a.case, &a.set)?;
    let plan = SimulatePlan::with_model(&case, &model, options(a))?;
    for w in plan.warnings() {
        errln!("warning: {w}");
    }
    let (settings, tolerance) = (plan.settings(), plan.tolerance());
    let (dt, every, history) = (settings.dt(), settings.every(), settings.history());
    let out = default_output(&case, a.output.as_ref(), "h5");
    let ext = flags::check(a, &case, &out)?;
    // checkpoints (--checkpoint-every, --continue): checked before any work
    let checkpoints = checkpoint::Checkpoints::new(
        &case,
        a,
        &settings,
        plan.rotor(),
        plan.checkpoint_every_steps(),
        &ext,
        &out,
    )?;
    let mut integ = plan
        .integrator()
        .map_err(|e| Failure::bad_input(format!("{}: {e}", a.case.display())))?;
    let channels: Vec<Channel> = integ.channels();
    let terms = integ.history_terms();
    let extrapolation = integ.extrapolation().map(|e| (e.levels(), e.cost()));

    let mut run_up = RunUp::new(&model, &case.evaluation(), &integ);
    // the waterfall is collected for --waterfall and for the report (not on a continued run:
    // the spectra before the checkpoint are not kept)
    let waterfall = match a.waterfall.as_ref().or(a
        .report
        .as_ref()
        .filter(|_| !a.resume && !case.orders().is_empty()))
    {
        Some(_) => {
            let column = choose_channel(&model, &channels, a.waterfall_channel.as_deref())?;
            Some(WaterfallCollector::new(
                &channels,
                column,
                dt.get() * every as f64,
                settings.duration(),
                plan.rotor(),
                run_up.tracker(),
                &case.evaluation(),
            )?)
        }
        None => None,
    };
    // a CSV trace gets its tracking table beside it
    let tracking_csv =
        (ext == "csv" && !run_up.tracker().channels().is_empty()).then(|| tracking_csv_path(&out));

    // every name the run writes is claimed (usable, not written by another run) before any
    // work: the trace, its tracking CSV, the plot and the checkpoint, each with its
    // <stem>.incomplete.<ext>
    let _claims = super::claim::claim_all(
        std::iter::once(out.as_path())
            .chain(tracking_csv.as_deref())
            .chain(a.plot.as_deref())
            .chain(a.report.as_deref())
            .chain(a.orders.as_deref())
            .chain(a.srs.as_deref())
            .chain(a.waterfall.as_deref())
            .chain(std::iter::once(checkpoints.path.as_path())),
    )?;
    let writing = output::incomplete_path(&out);
    let tracking_writing = tracking_csv.as_deref().map(output::incomplete_path);
    // the run-up plot is drawn for --plot and for the report
    let mut plot = (a.plot.is_some() || a.report.is_some())
        .then(|| PlotCollector::new(&model, run_up.tracker()))
        .flatten();
    // --continue: the checkpoint read and checked (exit 2) before anything is written
    let resumed = if a.resume {
        Some(checkpoint::prepare(
            &checkpoints,
            &integ,
            &mut run_up,
            &mut plot,
            &writing,
            tracking_writing.as_deref(),
        )?)
    } else {
        None
    };
    // the trace's root attributes (also the report's provenance)
    let mut attrs = output::standard_attrs();
    attrs.push(("dt_s".into(), AttrValue::F64(dt.get())));
    attrs.push(("every".into(), AttrValue::U64(every as u64)));
    attrs.push(("history".into(), AttrValue::Str(history.name().into())));
    attrs.push((
        "scheme".into(),
        AttrValue::Str(settings.scheme().name().into()),
    ));
    if let Some(e) = integ.extrapolation() {
        attrs.push((
            "extrapolation_exponents".into(),
            AttrValue::Str(format!("{:?}", e.exponents())),
        ));
        attrs.push(("extrapolation_gain".into(), AttrValue::F64(e.gain())));
    }
    attrs.push(("tolerance".into(), AttrValue::F64(tolerance.get())));
    attrs.push(("steps_written".into(), AttrValue::U64(0)));
    attrs.extend(plan.step_attrs());
    attrs.push(("history_terms".into(), AttrValue::Str(format!("{terms:?}"))));
    attrs.push((
        "kernel_error".into(),
        AttrValue::Str(format!(
            "{:?}",
            integ
                .kernel_errors()
                .iter()
                .map(|e| format!("{e:.3e}"))
                .collect::<Vec<_>>()
        )),
    ));
    attrs.push((
        "materials".into(),
        AttrValue::Str(
            model
                .hereditary()
                .iter()
                .map(|h| h.material.clone())
                .collect::<Vec<_>>()
                .join(","),
        ),
    ));
    // stop cleanly on Ctrl-C / SIGTERM from here on (before the output exists)
    let _cooperation = super::signals::cooperate();
    let (mut sink, tracking, start) = if let Some(resumed) = resumed {
        checkpoint::reopen(
            resumed,
            &ext,
            &writing,
            &channels,
            tracking_writing.as_deref(),
            &run_up.tracker().channels(),
        )?
    } else {
        // a fresh run: a checkpoint left at the output belongs to an earlier run
        let _ = std::fs::remove_file(&checkpoints.path);
        // the run can start: only now is the output created, as <stem>.incomplete.<ext> until
        // it is complete (an earlier file at the path is untouched until then)
        let mut sink: Box<dyn ChannelSink> = if ext == "h5" {
            Box::new(
                Hdf5Sink::create(&writing, Some(case.text()))
                    .map_err(|e| Failure::run(e.to_string()))?
                    .with_chunk_rows(output::chunk_rows_for(channels.len())),
            )
        } else {
            Box::new(CsvSink::create_streaming(&writing).map_err(|e| Failure::run(e.to_string()))?)
        };
        sink.start(&channels, &attrs)
            .map_err(|e| Failure::run(e.to_string()))?;
        let tracking_channels = run_up.tracker().channels();
        let tracking = if tracking_channels.is_empty() {
            None
        } else if let Some(w) = &tracking_writing {
            let (csv_channels, columns) = rheodyn::channel::tracking_csv(&tracking_channels);
            let mut t = CsvSink::create_streaming(w).map_err(|e| Failure::run(e.to_string()))?;
            t.start(&csv_channels, &[])
                .map_err(|e| Failure::run(e.to_string()))?;
            Some(TrackingOut::Csv(Box::new(TrackingCsv {
                sink: t,
                row: vec![0.0; columns.len()],
                columns,
            })))
        } else {
            sink.add_table(&tracking_channels)
                .map_err(|e| Failure::run(e.to_string()))?
                .map(TrackingOut::Table)
        };
        (sink, tracking, None)
    };
    let bar = (!a.quiet && std::io::stdout().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(settings.steps() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% {msg} ETA {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let started = Instant::now();
    let mut obs = CliObserver {
        sink: sink.as_mut(),
        tracking,
        run_up,
        rows: start.as_ref().map_or(0, |s: &checkpoint::Start| s.rows),
        tracking_rows: start.as_ref().map_or(0, |s| s.tracking_rows),
        last_flush: Instant::now(),
        flush_every: FLUSH_EVERY,
        last_line: Instant::now(),
        start: started,
        bar,
        quiet: a.quiet,
        model: &model,
        plot,
        orders: a.orders.as_ref().map(|_| Vec::new()),
        waterfall,
    };
    let first_step = start.as_ref().map_or(0, |s| s.state.step);
    if let Some(b) = &obs.bar {
        b.set_position(first_step as u64);
    }
    let sol = checkpoint::run_legs(&mut integ, &checkpoints, start.map(|s| s.state), &mut obs)?;
    if let Some(b) = &obs.bar {
        b.finish_and_clear();
    }
    let rows = obs.rows;
    let plot = obs.plot.take();
    let order_tracks = obs
        .orders
        .take()
        .map(|rows| OrderTracks::new(obs.run_up.tracker(), &rows));
    let waterfall = obs.waterfall.take();
    let summary = obs.run_up.summary();
    let run_up_orders = obs.run_up.tracker().orders().to_vec();
    let tracking = obs.tracking.take();
    let status = match &sol.stop {
        StopReason::Completed => RunStatus::complete(rows),
        other => RunStatus::stopped(rows, other.describe()),
    };
    // the summary of what ran (all of it, or up to the stop) goes to /summary
    let summary_written = sink.set_group_attrs("summary", &summary.attrs());
    let mut finish = summary_written.and_then(|()| sink.finish(&status));
    let rows = sink.rows_stored();
    drop(sink);
    let tracking_finish = match tracking {
        Some(TrackingOut::Csv(mut csv)) => csv.sink.finish(&status),
        _ => Ok(()),
    };
    if finish.is_ok() {
        finish = tracking_finish;
    }
    let mut finish = finish.map_err(|e| e.to_string());
    // only a complete trace takes the output path; anything else stays <stem>.incomplete.<ext>
    // (and so do its tracking CSV and its plot)
    let complete = status.complete && finish.is_ok();
    // the plot, drawn before anything is renamed: a complete run's goes into place with the
    // trace; any other run's is the partial picture, marked so in its title, and goes to
    // <plot-stem>.incomplete.svg (an earlier plot at the path is kept)
    let banner = (!complete).then(|| {
        format!(
            "INCOMPLETE (run stopped at t = {:.3} s: {})",
            sol.final_state.t,
            match &finish {
                Ok(()) => sol.stop.describe(),
                Err(_) => "its trace could not be written to the end".into(),
            }
        )
    });
    let svg = match plot {
        Some(collected) => {
            let ev = &case.evaluation();
            let loudest = summary
                .loudest()
                .and_then(|(_, a, _)| Some((a.name(), a.id.axis?)));
            let mut figure = collected.plot(&model, case.title(), ev.band_hz, ev.limit_db, loudest);
            figure.banner.clone_from(&banner);
            Some(render_run_up_svg(&figure))
        }
        None => None,
    };
    let waterfall_svg = waterfall.map(|w| {
        let title = if complete {
            case.title().to_string()
        } else {
            format!(
                "INCOMPLETE (run stopped at t = {:.3} s) {}",
                sol.final_state.t,
                case.title()
            )
        };
        let ev = &case.evaluation();
        w.plot(&model, &title, &run_up_orders, ev.band_hz).render()
    });
    let mut waterfall_file = None;
    let report = a.report.as_ref().map(|_| {
        let mut provenance: Vec<_> = attrs
            .iter()
            .filter(|(k, _)| k != "steps_written")
            .cloned()
            .collect();
        provenance.push(("steps_written".into(), AttrValue::U64(rows)));
        provenance.push(("complete".into(), AttrValue::Bool(complete)));
        let figures = outputs::report_figures(
            &case,
            &model,
            &plan,
            &summary,
            svg.as_deref(),
            waterfall_svg.as_deref(),
        );
        RunReport {
            title: case.title().to_string(),
            banner: banner.clone(),
            summary: &summary,
            printed_summary: summary.to_string(),
            figures,
            case_name: a.case.display().to_string(),
            case_text: case.text().to_string(),
            provenance,
        }
        .render()
    });
    // the figures written beside the trace: (path, bytes)
    let extras: Vec<(&PathBuf, &str)> = [
        (a.plot.as_ref(), svg.as_deref()),
        (a.report.as_ref(), report.as_deref()),
    ]
    .into_iter()
    .filter_map(|(p, b)| Some((p?, b?)))
    .collect();
    let mut plot_file = None;
    let mut report_file = None;
    if complete {
        // the tracking CSV, the trace and the plot renamed into place together
        let mut staged = Staged::new();
        if let (Some(w), Some(t)) = (&tracking_writing, &tracking_csv) {
            staged.adopt(w, t);
        }
        staged.adopt(&writing, &out);
        for (p, bytes) in &extras {
            if finish.is_ok() {
                finish = staged
                    .stage_bytes(p, bytes.as_bytes())
                    .map_err(|f| f.message);
            }
        }
        plot_file = a.plot.clone().filter(|_| svg.is_some());
        report_file = a.report.clone();
        if let (Some(p), Some(shock), true) = (&a.srs, &summary.shock, finish.is_ok()) {
            finish = outputs::stage_srs(&mut staged, p, case.title(), shock);
        }
        if let (Some(p), Some(tracks), true) = (&a.orders, &order_tracks, finish.is_ok()) {
            finish = outputs::stage_orders(&mut staged, p, case.title(), tracks, a.uff_binary);
        }
        if let (Some(p), Some(svg), true) = (&a.waterfall, &waterfall_svg, finish.is_ok()) {
            finish = staged.stage_bytes(p, svg.as_bytes()).map_err(|f| f.message);
            waterfall_file = Some(p.clone());
        }
        if finish.is_ok() {
            finish = staged.commit().map_err(|f| f.message);
        }
    }
    if complete && finish.is_ok() {
        // the run is complete: nothing to continue any more, no partial plot to keep
        let _ = std::fs::remove_file(&checkpoints.path);
        for p in a.plot.iter().chain(&a.report) {
            let _ = std::fs::remove_file(output::incomplete_path(p));
        }
        if let Some(p) = &a.waterfall {
            let _ = std::fs::remove_file(output::incomplete_path(p));
        }
    } else {
        plot_file = None;
        report_file = None;
        for (p, bytes) in &extras {
            let partial = output::incomplete_path(p);
            let mut staged = Staged::new();
            match staged
                .stage_bytes(&partial, bytes.as_bytes())
                .and_then(|()| staged.commit_partial())
            {
                Ok(()) if Some(*p) == a.plot.as_ref() => plot_file = Some(partial),
                Ok(()) => report_file = Some(partial),
                Err(f) => errln!(
                    "warning: the partial {} was not written: {}",
                    p.display(),
                    f.message
                ),
            }
        }
    }
    if !(complete && finish.is_ok()) {
        if let (Some(p), Some(svg)) = (&a.waterfall, &waterfall_svg) {
            let partial = output::incomplete_path(p);
            let mut staged = Staged::new();
            match staged
                .stage_bytes(&partial, svg.as_bytes())
                .and_then(|()| staged.commit_partial())
            {
                Ok(()) => waterfall_file = Some(partial),
                Err(f) => errln!(
                    "warning: the partial waterfall was not written: {}",
                    f.message
                ),
            }
        }
    }
    let (out, tracking_file) = if complete && finish.is_ok() {
        (out, tracking_csv)
    } else {
        (writing, tracking_writing)
    };
    let elapsed = started.elapsed().as_secs_f64();
    if first_step > 0 {
        outln!(
            "simulate: continued from the checkpoint at step {first_step} (t = {} s)",
            first_step as f64 * dt.get()
        );
    }
    outln!(
        "simulate: {} steps (dt {} s{}, {} history{}), {} rows -> {} in {:.2} s ({:.0} steps/s): {}",
        sol.steps_taken,
        dt,
        match &extrapolation {
            Some((levels, cost)) => format!(
                ", extrapolated over {levels} levels h/1..h/{}: {cost} Newmark steps each",
                1usize << (levels - 1)
            ),
            None => String::new(),
        },
        history.name(),
        if terms.iter().any(|&t| t > 0) {
            format!(
                ", {terms:?} exponentials, kernel error {:?}",
                sol.kernel_error
                    .iter()
                    .map(|e| format!("{e:.1e}"))
                    .collect::<Vec<_>>()
            )
        } else {
            String::new()
        },
        rows,
        out.display(),
        elapsed,
        (sol.steps_taken - first_step) as f64 / elapsed.max(1e-9),
        match &finish {
            Ok(()) => sol.stop.describe(),
            Err(_) => "failed: the trace could not be written to the end (complete = false)".into(),
        }
    );
    if let Some(t) = &tracking_file {
        outln!("tracking -> {}", t.display());
    }
    if let (Some(p), true) = (&a.orders, complete && finish.is_ok()) {
        outln!("orders -> {}", p.display());
    }
    if let (Some(p), true) = (&a.srs, complete && finish.is_ok()) {
        outln!("shock response spectra -> {}", p.display());
    }
    if let Some(p) = &waterfall_file {
        outln!(
            "waterfall{} -> {}",
            if complete {
                ""
            } else {
                " (incomplete, as far as the run went)"
            },
            p.display()
        );
    }
    if let Err(e) = finish {
        if let Some(p) = &plot_file {
            outln!(
                "plot (incomplete, as far as the run went) -> {}",
                p.display()
            );
        }
        if let Some(p) = &report_file {
            outln!(
                "report (incomplete, as far as the run went) -> {}",
                p.display()
            );
        }
        return Err(Failure::run(e));
    }
    if sol.stop != StopReason::Completed {
        outln!(
            "summary of the run up to the stop at t = {:.3} s:",
            sol.final_state.t
        );
    }
    outln!("{}", summary.to_string().trim_end());
    if let Some(p) = &a.plot {
        match &plot_file {
            Some(f) if complete => outln!("plot -> {}", f.display()),
            Some(f) => outln!("plot (incomplete, as far as the run went) -> {}", f.display()),
            None if svg.is_none() => errln!(
                "warning: no plot: the case has no loads, so there is no order to track ({} not written)",
                p.display()
            ),
            None => {}
        }
    }
    match &report_file {
        Some(f) if complete => outln!("report -> {}", f.display()),
        Some(f) => outln!(
            "report (incomplete, as far as the run went) -> {}",
            f.display()
        ),
        None => {}
    }
    Ok(exit_code(&sol.stop))
}

/// The exit status of a run that stopped for `stop` (its output written).
fn exit_code(stop: &StopReason) -> i32 {
    match stop {
        StopReason::Completed => EXIT_OK,
        StopReason::Interrupted(_) => EXIT_INTERRUPTED,
        StopReason::BlowUp { t } => {
            errln!("error: numerical blow-up: the state became non-finite at t = {t} s; the file holds every step before it (complete = false)");
            EXIT_RUN_FAILED
        }
        StopReason::RecordFailed(e) => {
            errln!("error: {e}");
            EXIT_RUN_FAILED
        }
    }
}
