//! `rheodyn validate CASE [--at F1,F2,…] [--tolerance T] [--dt S]`: time domain against
//! frequency domain at constant speeds (SPEC §4).
//!
//! For each speed: the chosen step and its estimated error, then a table of every compared
//! channel and order grouped by kind (fitted time-domain amplitude and phase,
//! frequency-domain amplitude and phase, level difference in dB for observed points, the
//! per-channel error of SPEC §4), then the worst channel; the last line is exactly
//! `max error <value>`. Exit status
//! 1 when the largest error is above the tolerance or a transient could not be confirmed to
//! have died out, 0 otherwise, 2 for bad input, 4 when the case cannot be validated at a
//! speed (its transient outlives `--max-duration`; said before any step is taken).
//!
//! Default speeds: the case's constant `speed_hz`; for a run-up or a profile the lowest,
//! middle and highest speed of the programme (a speed of 0 Hz — a start from rest or a stop —
//! is left out: there is nothing to compare at rest); without `[rotor]` the ends and middle of
//! `[evaluation] band_hz`; with neither, `--at` is required (exit 2). The step is chosen per
//! speed from the tolerance (see [`rheodyn::steady`]) unless `--dt` is given.

use std::io::IsTerminal;
use std::path::PathBuf;

use super::{load, Failure, EXIT_DISAGREE, EXIT_OK, EXIT_RUN_FAILED};
use rheodyn::plan::{ValidateOptions, ValidatePlan};
use rheodyn::settings::Scheme;
use rheodyn::steady::{SpeedReport, ValidateError, ValidateStart};

#[derive(clap::Args, Debug)]
pub struct Args {
    pub case: PathBuf,
    #[command(flatten)]
    pub set: super::SetArgs,
    /// Rotor speeds (Hz), comma-separated, e.g. 45,50,55 (default: the case's constant speed,
    /// or the lowest, middle and highest of its run-up or profile above 0 Hz; without [rotor],
    /// the ends and middle of [evaluation] band_hz).
    #[arg(long, allow_hyphen_values = true)]
    pub at: Option<String>,
    /// Largest accepted error of every channel, relative to its own amplitude (floored at
    /// 1e-3 of the largest channel of its kind).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub tolerance: f64,
    /// Time step (s); default: chosen from the speed and the tolerance.
    #[arg(long, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Longest simulated time per speed (s).
    #[arg(long, default_value_t = 300.0, allow_hyphen_values = true)]
    pub max_duration: f64,
    /// Step scheme of the time domain: extrapolated (order 4: Newmark at h, h/2, h/4 combined
    /// by Richardson extrapolation) or newmark (order 2, the reference).
    #[arg(long, default_value = "extrapolated", value_parser = ["extrapolated", "newmark"])]
    pub scheme: String,
    /// Where the time-domain runs start: steady (each level on its own harmonic steady state,
    /// with every material's past in its history, fitted from t = 0 until the transient the
    /// start left is confirmed gone) or rest (from rest, fitted after the settle rule's time).
    /// A case with [[base]] motions or the direct history starts from rest.
    #[arg(long, default_value = "steady", value_parser = ["steady", "rest"])]
    pub start: String,
    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

/// Parse `F1,F2,…` into numbers (their rule is the plan's).
pub fn parse_speeds(s: &str) -> Result<Vec<f64>, Failure> {
    s.split(',')
        .map(str::trim)
        .map(|item| {
            item.parse().map_err(|_| {
                Failure::bad_input(format!(
                    "--at {s}: `{item}` is not a speed; expected comma-separated speeds in Hz > 0, e.g. 45,50,55"
                ))
            })
        })
        .collect()
}

/// The options of a validation, from the flags.
pub fn options(a: &Args) -> Result<ValidateOptions, Failure> {
    Ok(ValidateOptions {
        at_hz: a.at.as_deref().map(parse_speeds).transpose()?,
        tolerance: a.tolerance,
        dt: a.dt,
        max_duration_s: a.max_duration,
        scheme: Scheme::from_name(&a.scheme).unwrap_or_default(),
        start: ValidateStart::from_name(&a.start).unwrap_or_default(),
    })
}

pub fn run(a: &Args) -> Result<i32, Failure> {
    let (case, model) = load(&a.case, &a.set)?;
    let plan = ValidatePlan::with_model(&case, &model, options(a)?)?;
    for w in plan.warnings() {
        errln!("warning: {w}");
    }
    let speeds = plan.speeds();
    let bar = (!a.quiet && std::io::stdout().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(1000 * speeds.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {percent:>3}% {msg} ETA {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    outln!(
        "validate {}: time domain ({}, product integration, fast history) against the frequency domain",
        a.case.display(),
        match plan.settings().scheme {
            Scheme::Newmark => "Newmark, order 2",
            Scheme::Extrapolated => "Newmark at h, h/2, ... extrapolated, order 4",
        }
    );
    outln!(
        "error = |Q_time - Q_freq| / max(|Q_freq|, 1e-3 x largest channel of the same kind); tolerance {}",
        a.tolerance
    );
    let mut on_progress = |i: usize, t: f64, t_end: f64| {
        if let Some(b) = &bar {
            let frac = (t / t_end.max(1e-12)).clamp(0.0, 1.0);
            b.set_position(1000 * i as u64 + (1000.0 * frac) as u64);
            b.set_message(format!("{} Hz: t = {t:.2} / {t_end:.2} s", speeds[i]));
        }
    };
    let mut on_report = |r: &SpeedReport| {
        if let Some(b) = &bar {
            b.suspend(|| print_report(r));
        } else {
            print_report(r);
        }
    };
    let summary = match plan.run(&mut on_progress, &mut on_report) {
        Ok(s) => s,
        Err((f, e)) => {
            if let Some(b) = &bar {
                b.finish_and_clear();
            }
            let status = match e {
                ValidateError::BlowUp { .. } => EXIT_RUN_FAILED,
                ValidateError::CannotSettle(_) => super::EXIT_CANNOT_VALIDATE,
                _ => super::EXIT_BAD_INPUT,
            };
            return Err(Failure {
                status,
                message: format!("{} at {f} Hz: {e}", a.case.display()),
            });
        }
    };
    let (worst, all_settled) = (summary.max_error, summary.settled);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let ok = summary.agrees(a.tolerance);
    outln!(
        "{}: largest error {:.3e} {} tolerance {}{}",
        if ok { "agreement" } else { "DISAGREEMENT" },
        worst,
        if worst <= a.tolerance { "<=" } else { ">" },
        a.tolerance,
        if all_settled {
            ""
        } else {
            "; a transient was not confirmed to have died out"
        }
    );
    outln!("max error {worst:.3e}");
    Ok(if ok { EXIT_OK } else { EXIT_DISAGREE })
}

fn print_report(r: &rheodyn::steady::SpeedReport) {
    use rheodyn::channel::ChannelKind;
    let st = &r.step;
    outln!();
    outln!(
        "speed {} Hz: dt {:.4e} s ({}, {:.0} steps/period{}; rule predicted {} steps/period, S = {:.3e} at {}; halved {} times), estimated step error {:.3e} at {} (budget {:.1e}), {} Newmark steps in all",
        r.speed_hz,
        r.dt,
        if r.dt_chosen { "chosen" } else { "given" },
        1.0 / (r.dt * r.speed_hz),
        if st.newmark_steps_per_step > 1 {
            format!(", {} Newmark steps each", st.newmark_steps_per_step)
        } else {
            String::new()
        },
        st.predicted_steps_per_period,
        st.sensitivity,
        st.sensitivity_channel,
        st.refinements,
        st.estimated_error,
        st.estimated_channel,
        st.budget,
        st.total_steps
    );
    outln!(
        "  {}fit from {:.2} s over {} periods ({:.3} s), simulated {:.2} s ({} steps)",
        match r.start {
            ValidateStart::Steady => "started on the scheme's own steady state; ",
            ValidateStart::Rest => "started from rest; ",
        },
        r.settle.t_settle,
        r.window_periods,
        r.window_s,
        r.duration_s,
        r.steps
    );
    if let (Some(d), Some(fm)) = (r.settle.slowest_decay, r.settle.slowest_hz) {
        outln!(
            "  slowest excited mode: {fm:.4} Hz, decay {d:.4} 1/s; settle rule{}: modes {:.2} s, kernel memory {:.2} s",
            if r.start == ValidateStart::Steady { " (of a start from rest, not needed)" } else { "" },
            r.settle.modal_s, r.settle.memory_s
        );
    }
    outln!(
        "  residual transient {:.2e} ({}), fit residual {:.2e} (relative to each channel)",
        r.residual_transient,
        if r.settled { "settled" } else { "NOT settled" },
        r.fit_residual,
    );
    outln!(
        "  {:<24} {:>5} {:>13} {:>13} {:>10} {:>10} {:>9} {:>10}",
        "channel",
        "order",
        "amp_time",
        "amp_freq",
        "ph_time",
        "ph_freq",
        "diff_dB",
        "error"
    );
    for kind in ChannelKind::ALL {
        let mut rows = r.channels.iter().filter(|c| c.kind == kind).peekable();
        if rows.peek().is_none() {
            continue;
        }
        outln!("  -- {} [{}]", kind.describe(), kind.units());
        for c in rows {
            let db = if kind == ChannelKind::ObservedPoint {
                format!("{:.5}", c.level_difference_db())
            } else {
                String::new()
            };
            outln!(
                "  {:<24} {:>5} {:>13.6e} {:>13.6e} {:>10.3} {:>10.3} {:>9} {:>10.2e}{}",
                c.name(),
                c.order,
                c.time_amplitude(),
                c.frequency_amplitude(),
                c.time_phase_deg(),
                c.frequency_phase_deg(),
                db,
                c.error,
                if c.within_60_db() { "" } else { "  (floor)" }
            );
        }
    }
    if let Some(w) = r.worst() {
        outln!(
            "  speed {} Hz: max error {:.3e} ({} order {}, {:.6e} against {:.6e} {})",
            r.speed_hz,
            r.max_error,
            w.name(),
            w.order,
            w.time_amplitude(),
            w.frequency_amplitude(),
            w.units()
        );
    }
}
