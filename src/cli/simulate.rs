//! `rheodyn simulate CASE [--dt --duration --history --every --speed HZ] [-o FILE.h5|.csv] [--plot FILE.svg]`
//!
//! The trace is streamed to the sink as the run goes (flushed at least every 2 s of wall time);
//! Ctrl-C and SIGTERM stop the run cleanly, a non-finite state stops it with the time; every
//! stop leaves a readable file with `complete = false` and `stop_reason`.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use super::export::check_extension;
use super::{default_output, load, Failure, EXIT_INTERRUPTED, EXIT_OK, EXIT_RUN_FAILED};
use rheodyn::model::Case;
use rheodyn::model::Rotor;
use rheodyn::output::{
    self, lock, AttrValue, Channel, ChannelSink, CsvSink, Hdf5Sink, Panel, Plot, RunStatus, Series,
};
use rheodyn::settings::{HistoryMethod, TimeSettings, TimeStep, Tolerance};
use rheodyn::study::headline::PeakLevels;
use rheodyn::time::{Integrator, Progress, StepObserver, StopReason};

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
    /// Run at this constant rotor speed (Hz) instead of the case's programme.
    #[arg(long, allow_hyphen_values = true)]
    pub speed: Option<f64>,
    /// Output: .h5 (default out/<case-stem>.h5) or .csv (short runs).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Plot the observed points' vertical (x) acceleration and the rotor speed.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// No progress output.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

/// Min/max envelope of a few channels in a fixed number of time buckets (bounded memory).
struct Envelope {
    channels: Vec<usize>,
    duration: f64,
    buckets: usize,
    min: Vec<f64>,
    max: Vec<f64>,
}

impl Envelope {
    fn new(channels: Vec<usize>, duration: f64, buckets: usize) -> Self {
        let n = channels.len() * buckets;
        Envelope {
            channels,
            duration,
            buckets,
            min: vec![f64::INFINITY; n],
            max: vec![f64::NEG_INFINITY; n],
        }
    }
    fn add(&mut self, t: f64, row: &[f64]) {
        let b = ((t / self.duration.max(f64::MIN_POSITIVE)) * self.buckets as f64) as usize;
        let b = b.min(self.buckets - 1);
        for (k, &c) in self.channels.iter().enumerate() {
            let i = k * self.buckets + b;
            self.min[i] = self.min[i].min(row[c]);
            self.max[i] = self.max[i].max(row[c]);
        }
    }
    fn series(&self, k: usize, label: String) -> Series {
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for b in 0..self.buckets {
            let i = k * self.buckets + b;
            if self.min[i].is_finite() {
                let t = (b as f64 + 0.5) / self.buckets as f64 * self.duration;
                x.extend([t, t]);
                y.extend([self.min[i], self.max[i]]);
            }
        }
        Series { label, x, y }
    }
}

struct CliObserver<'a> {
    sink: &'a mut dyn ChannelSink,
    rows: u64,
    last_flush: Instant,
    last_line: Instant,
    start: Instant,
    bar: Option<indicatif::ProgressBar>,
    quiet: bool,
    envelope: Option<Envelope>,
    peaks: PeakLevels,
}

impl StepObserver for CliObserver<'_> {
    fn record(&mut self, row: &[f64]) -> Result<(), String> {
        if let Some(e) = &mut self.envelope {
            e.add(row[0], row);
        }
        self.sink.append(row).map_err(|e| e.to_string())?;
        self.peaks.add(row);
        self.rows += 1;
        Ok(())
    }

    fn progress(&mut self, p: &Progress) -> Option<StopReason> {
        if self.last_flush.elapsed() >= Duration::from_secs(2) {
            if let Err(e) = self
                .sink
                .set_attr("steps_written", AttrValue::U64(self.rows))
                .and_then(|_| self.sink.flush())
            {
                return Some(StopReason::RecordFailed(e.to_string()));
            }
            self.last_flush = Instant::now();
        }
        let rate = p.step as f64 / self.start.elapsed().as_secs_f64().max(1e-9);
        if let Some(bar) = &self.bar {
            bar.set_position(p.step as u64);
            bar.set_message(format!(
                "t = {:.3} s, rotor {:.3} Hz, {:.0} steps/s",
                p.t, p.speed_hz, rate
            ));
        } else if !self.quiet && self.last_line.elapsed() >= Duration::from_secs(5) {
            let eta = (p.steps - p.step) as f64 / rate.max(1e-9);
            errln!(
                "simulate: t = {:.3} / {} s, rotor {:.3} Hz, {:.0} steps/s, ETA {:.0} s",
                p.t,
                p.duration,
                p.speed_hz,
                rate,
                eta
            );
            self.last_line = Instant::now();
        }
        if super::signals::stop_requested() {
            return Some(StopReason::Interrupted("signal (Ctrl-C or SIGTERM)".into()));
        }
        None
    }
}

/// The speed programme of a run: `--speed HZ` (constant), else the case's `[rotor]`; a case
/// without one needs `--speed`.
pub fn programme(case: &Case, speed: Option<f64>) -> Result<Rotor, Failure> {
    match speed {
        Some(s) if !(s.is_finite() && s > 0.0) => Err(Failure::bad_input(format!(
            "--speed {s}: must be finite and > 0 Hz"
        ))),
        Some(s) => Ok(Rotor::Constant { speed_hz: s }),
        None => case.rotor.clone().ok_or_else(|| {
            Failure::bad_input(format!(
                "{}: the case has no [rotor] speed programme: add a [rotor] table (speed_hz, run_up or profile) or run at a constant speed with --speed HZ",
                case.path.display()
            ))
        }),
    }
}

/// The time settings, the tolerance a fast history would use and the rotor programme of a
/// run: the case's, with the command's options over them, checked.
pub fn plan(case: &Case, a: &Args) -> Result<(TimeSettings, Tolerance, Rotor), Failure> {
    let ts = case.time;
    let dt = match a.dt {
        None => ts.dt(),
        Some(d) => TimeStep::new(d).map_err(|_| {
            Failure::bad_input(format!("--dt {d}: the time step must be finite and > 0 s"))
        })?,
    };
    let duration = a.duration.unwrap_or(ts.duration());
    if !(duration.is_finite() && duration > 0.0) {
        return Err(Failure::bad_input(format!(
            "--duration {duration}: must be finite and > 0 s"
        )));
    }
    let every = a.every.unwrap_or(ts.every());
    if every == 0 {
        return Err(Failure::bad_input(
            "--every 0: write every N-th step with N >= 1",
        ));
    }
    // the tolerance a fast run uses: --tolerance, else the case's, else the default
    let tolerance = match a.tolerance {
        Some(t) => Tolerance::new(t).map_err(|_| {
            Failure::bad_input(format!("--tolerance {t}: need 1e-15 < tolerance < 0.1"))
        })?,
        None => match ts.history() {
            HistoryMethod::Fast(t) => t,
            HistoryMethod::Direct => Tolerance::DEFAULT,
        },
    };
    let history = match a.history.as_deref() {
        Some("direct") => HistoryMethod::Direct,
        Some(_) => HistoryMethod::Fast(tolerance),
        None => match ts.history() {
            HistoryMethod::Direct => HistoryMethod::Direct,
            HistoryMethod::Fast(_) => HistoryMethod::Fast(tolerance),
        },
    };
    super::guards::whole_steps(duration, dt.get())?;
    let steps = (duration / dt.get()).round();
    if steps > 1e10 {
        return Err(Failure::bad_input(format!(
            "--duration / --dt = {steps:e} steps: at most 1e10"
        )));
    }
    if history == HistoryMethod::Direct && steps > 2e6 {
        return Err(Failure::bad_input(format!(
            "--history direct with {steps:e} steps: the direct history costs O(N²) work and O(N) memory; use --history fast (the default) for runs over 2e6 steps"
        )));
    }
    let rotor = programme(case, a.speed)?;
    let settings = TimeSettings::new(dt, duration, history, every)
        .map_err(|e| Failure::bad_input(format!("{}: {e}", a.case.display())))?;
    Ok((settings, tolerance, rotor))
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let (case, model) = load(&a.case, &a.set)?;
    let (settings, tolerance, rotor) = plan(&case, a)?;
    let (dt, duration, every, history) = (
        settings.dt(),
        settings.duration(),
        settings.every(),
        settings.history(),
    );
    let step = super::guards::step(&a.case, &model, &rotor, dt)?;
    let out = default_output(&case, a.output.as_ref(), "h5");
    let ext = check_extension(&out, &["h5", "csv"], "-o")?;
    if let Some(p) = &a.plot {
        check_extension(p, &["svg"], "--plot")?;
    }
    let integ = Integrator::new(&model, rotor, settings)
        .map_err(|e| Failure::bad_input(format!("{}: {e}", a.case.display())))?;
    let channels: Vec<Channel> = integ.channels();
    let terms = integ.history_terms();

    // the output paths are claimed (usable, not written by another run) before any work
    let _claims = super::claim::claim_all(std::iter::once(out.as_path()).chain(a.plot.as_deref()))?;
    let writing = lock::incomplete_path(&out);
    lock::check_usable(&writing).map_err(|e| Failure::bad_input(format!("{e}.")))?;
    // stop cleanly on Ctrl-C / SIGTERM from here on (before the output exists)
    let _cooperation = super::signals::cooperate();
    // the run can start: only now is the output created, as <stem>.incomplete.<ext> until
    // it is complete (an earlier file at the path is untouched until then)
    let mut sink: Box<dyn ChannelSink> = if ext == "h5" {
        Box::new(
            Hdf5Sink::create(&writing, Some(&case.text))
                .map_err(|e| Failure::run(e.to_string()))?
                .with_chunk_rows(output::hdf5::chunk_rows_for(channels.len())),
        )
    } else {
        Box::new(CsvSink::create_streaming(&writing).map_err(|e| Failure::run(e.to_string()))?)
    };
    let mut attrs = output::standard_attrs();
    attrs.push(("dt_s".into(), AttrValue::F64(dt.get())));
    attrs.push(("every".into(), AttrValue::U64(every as u64)));
    attrs.push(("history".into(), AttrValue::Str(history.name().into())));
    attrs.push(("tolerance".into(), AttrValue::F64(tolerance.get())));
    attrs.push(("steps_written".into(), AttrValue::U64(0)));
    attrs.extend(super::guards::step_attrs(&step));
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
                .hereditary
                .iter()
                .map(|h| h.material.clone())
                .collect::<Vec<_>>()
                .join(","),
        ),
    ));
    sink.start(&channels, &attrs)
        .map_err(|e| Failure::run(e.to_string()))?;

    let bar = (!a.quiet && std::io::stdout().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(settings.steps() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% {msg} ETA {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let envelope = a.plot.as_ref().map(|_| {
        let mut idx: Vec<usize> = channels
            .iter()
            .enumerate()
            .filter(|(_, c)| c.path.starts_with("observe/") && c.path.ends_with("acceleration/x"))
            .map(|(i, _)| i)
            .collect();
        idx.push(1); // rotor speed
        Envelope::new(idx, duration, 2000)
    });
    let started = Instant::now();
    let mut obs = CliObserver {
        sink: sink.as_mut(),
        rows: 0,
        last_flush: Instant::now(),
        last_line: Instant::now(),
        start: started,
        bar,
        quiet: a.quiet,
        envelope,
        peaks: PeakLevels::new(&integ.channels()),
    };
    let sol = integ.run(&mut obs);
    if let Some(b) = &obs.bar {
        b.finish_and_clear();
    }
    let rows = obs.rows;
    let envelope = obs.envelope.take();
    let peaks = obs.peaks.levels(&case.levels);
    let status = match &sol.stop {
        StopReason::Completed => RunStatus::complete(rows),
        other => RunStatus::stopped(rows, other.describe()),
    };
    let mut finish = sink.finish(&status);
    let rows = sink.rows_stored();
    drop(sink);
    // only a complete trace takes the output path; anything else stays <stem>.incomplete.<ext>
    let complete = status.complete && finish.is_ok();
    if complete {
        finish = output::commit(&writing, &out);
    }
    let out = if complete && finish.is_ok() {
        out
    } else {
        writing
    };
    let elapsed = started.elapsed().as_secs_f64();
    outln!(
        "simulate: {} steps (dt {} s, {} history{}), {} rows -> {} in {:.2} s ({:.0} steps/s): {}",
        sol.steps_taken,
        dt,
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
        sol.steps_taken as f64 / elapsed.max(1e-9),
        match &finish {
            Ok(()) => sol.stop.describe(),
            Err(_) => "failed: the trace could not be completed (complete = false)".into(),
        }
    );
    if let Err(e) = finish {
        return Err(Failure::run(e.to_string()));
    }
    // the headline of a study point (SPEC §7's run-up summary is not built yet)
    outln!(
        "peak acceleration levels over the written rows ({}):",
        case.levels.describe()
    );
    let loudest = peaks.iter().map(|p| p.1).fold(0.0, f64::max);
    for (name, acc, level) in &peaks {
        if rheodyn::frequency::negligible::structurally_zero(*acc, loudest) {
            // round-off of a channel that symmetry keeps still: no level to report
            outln!("  {name}: zero (not excited / not a degree of freedom)");
        } else {
            outln!("  {name}: peak {acc:.6e} m/s², {level:.2} dB");
        }
    }
    if let (Some(p), Some(env)) = (&a.plot, envelope) {
        let names: Vec<String> = channels
            .iter()
            .filter(|c| c.path.starts_with("observe/") && c.path.ends_with("acceleration/x"))
            .map(|c| c.path.split('/').nth(1).unwrap_or("").to_string())
            .collect();
        let accel = Panel {
            y_label: "vertical (x) acceleration, m/s²".into(),
            series: names
                .iter()
                .enumerate()
                .map(|(k, n)| env.series(k, format!("{n} (min/max envelope)")))
                .collect(),
        };
        let speed = Panel {
            y_label: "rotor speed, Hz".into(),
            series: vec![env.series(names.len(), "rotor speed".into())],
        };
        let plot = Plot {
            title: case.title.clone(),
            x_label: "time, s".into(),
            panels: vec![accel, speed],
        };
        let _tmp = super::claim::temporary(p);
        output::write_svg(&plot, p).map_err(|e| Failure::run(e.to_string()))?;
        outln!("plot -> {}", p.display());
    }
    Ok(match sol.stop {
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
    })
}
