//! What `simulate` does with every step and tracking row ([`CliObserver`]): the trace and its
//! tracking table or CSV, periodic flushes, the progress bar or line, and the collectors of
//! the plot, the order tracks and the waterfall.

use std::time::{Duration, Instant};

use super::super::simulate_plot::PlotCollector;
use super::super::simulate_waterfall::WaterfallCollector;
use rheodyn::evaluation::RunUp;
use rheodyn::model::Model;
use rheodyn::output::{AttrValue, ChannelSink, CsvSink};
use rheodyn::time::{Progress, StepObserver, StepSignals, StopReason};

/// Where the tracking rows go (SPEC §6, §7): a table of the HDF5 trace, or a CSV file beside
/// a CSV trace (`<stem>.tracking.csv`, written as `<stem>.tracking.incomplete.csv` until
/// complete, claimed like the trace).
pub(super) enum TrackingOut {
    Table(usize),
    Csv(Box<TrackingCsv>),
}

/// The tracking CSV and the columns of the tracking row it holds (time and speed once).
pub(super) struct TrackingCsv {
    pub(super) sink: CsvSink,
    pub(super) columns: Vec<usize>,
    pub(super) row: Vec<f64>,
}

/// Shortest time between two flushes of the outputs during a run.
pub(super) const FLUSH_EVERY: Duration = Duration::from_secs(2);

pub(super) struct CliObserver<'a> {
    pub(super) sink: &'a mut dyn ChannelSink,
    pub(super) tracking: Option<TrackingOut>,
    pub(super) run_up: RunUp,
    pub(super) rows: u64,
    /// Tracking rows written.
    pub(super) tracking_rows: u64,
    pub(super) last_flush: Instant,
    /// Time between flushes: 2 s, or ten times the last flush when that took longer (a trace
    /// of thousands of channels), so that flushing stays a tenth of the run and a signal
    /// rarely waits for one in progress.
    pub(super) flush_every: Duration,
    pub(super) last_line: Instant,
    pub(super) start: Instant,
    pub(super) bar: Option<indicatif::ProgressBar>,
    pub(super) quiet: bool,
    pub(super) model: &'a Model,
    pub(super) plot: Option<PlotCollector>,
    /// Every tracking row, for `--orders`.
    pub(super) orders: Option<Vec<Vec<f64>>>,
    pub(super) waterfall: Option<WaterfallCollector>,
}

impl StepObserver for CliObserver<'_> {
    fn record(&mut self, row: &[f64]) -> Result<(), String> {
        self.sink.append(row).map_err(|e| e.to_string())?;
        if let Some(w) = &mut self.waterfall {
            w.record(row);
        }
        self.rows += 1;
        Ok(())
    }

    fn every_step(&self) -> bool {
        true
    }

    fn step(&mut self, s: &StepSignals<'_>) -> Result<(), String> {
        let Some(tracked) = self.run_up.step(s) else {
            return Ok(());
        };
        if let Some(p) = &mut self.plot {
            p.add(self.model, tracked);
        }
        if let Some(o) = &mut self.orders {
            o.push(tracked.to_vec());
        }
        if let Some(w) = &mut self.waterfall {
            w.tracked(tracked);
        }
        self.tracking_rows += 1;
        match &mut self.tracking {
            Some(TrackingOut::Table(id)) => self.sink.append_table(*id, tracked),
            Some(TrackingOut::Csv(csv)) => {
                let TrackingCsv { sink, columns, row } = csv.as_mut();
                for (o, &c) in row.iter_mut().zip(columns.iter()) {
                    *o = tracked[c];
                }
                sink.append(row)
            }
            None => Ok(()),
        }
        .map_err(|e| e.to_string())
    }

    fn progress(&mut self, p: &Progress) -> Option<StopReason> {
        if super::super::signals::stop_requested() {
            // no periodic flush now: the close that follows writes the same rows
            return Some(StopReason::Interrupted("signal (Ctrl-C or SIGTERM)".into()));
        }
        if self.last_flush.elapsed() >= self.flush_every {
            let began = Instant::now();
            if let Err(e) = self
                .sink
                .set_attr("steps_written", AttrValue::U64(self.rows))
                .and_then(|_| self.sink.flush())
                .and_then(|_| match &mut self.tracking {
                    Some(TrackingOut::Csv(csv)) => csv.sink.flush(),
                    _ => Ok(()),
                })
            {
                return Some(StopReason::RecordFailed(e.to_string()));
            }
            self.last_flush = Instant::now();
            self.flush_every = FLUSH_EVERY.max(10 * began.elapsed());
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
        None
    }
}
