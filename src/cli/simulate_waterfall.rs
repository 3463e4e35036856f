//! `simulate --waterfall FILE.svg [--waterfall-channel PATH]`: the waterfall of one trace
//! channel ([`rheodyn::evaluation::waterfall`], drawn by [`rheodyn::output::waterfall_plot`])
//! collected from the written rows, with the order cuts of the same channel from the tracking
//! rows.
//!
//! Channel: `PATH` is a trace channel's HDF5 path (SPEC §6, e.g.
//! `observe/paw1/acceleration/y`; a leading `/` is allowed); default the first observed
//! point's acceleration along the case's vertical axis. Window: [`WINDOW_S`] (1 s, 1 Hz
//! bins), or a quarter of the run when that is shorter; spectra up to
//! `min(Nyquist, 1.5 × highest order × highest programme speed)`.

use rheodyn::channel::{position, Channel, ChannelId, Dof, Quantity};
use rheodyn::evaluation::waterfall::{LevelScale, Waterfall, WINDOW_S};
use rheodyn::evaluation::OrderTracker;
use rheodyn::model::{Evaluation, Model, Rotor};
use rheodyn::output::number::sig;
use rheodyn::output::waterfall_plot::WaterfallPlot;

use super::Failure;

/// An order, its tracking-row columns of speed and amplitude, and the (speed, amplitude) so far.
type OrderCut = (u32, usize, usize, Vec<(f64, f64)>);

/// Collects the waterfall's samples and order cuts during a run.
pub struct WaterfallCollector {
    waterfall: Waterfall,
    /// Row columns of time, speed and the channel.
    columns: (usize, usize, usize),
    channel: Channel,
    /// Per order: its tracking-row column of the speed and of the channel's amplitude.
    cuts: Vec<OrderCut>,
    overall_label: String,
}

/// The trace channel of `--waterfall-channel` (or the default), as a position in `channels`;
/// exit 2 naming the valid paths when it is not one.
pub fn choose_channel(
    model: &Model,
    channels: &[Channel],
    path: Option<&str>,
) -> Result<usize, Failure> {
    let valid = || {
        channels
            .iter()
            .filter(|c| c.id.is_some_and(|i| i != ChannelId::TIME))
            .map(|c| c.path.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    match path {
        Some(p) => {
            let p = p.trim_start_matches('/');
            rheodyn::time::channel_index(channels, p)
                .filter(|&i| channels[i].id != Some(ChannelId::TIME))
                .ok_or_else(|| {
                    Failure::bad_input(format!(
                        "--waterfall-channel: no trace channel `{p}`; valid (SPEC §6 HDF5 paths): {}",
                        valid()
                    ))
                })
        }
        None => {
            let id = ChannelId::point(0, Quantity::Acceleration, Dof::from(model.vertical()));
            position(channels, id).ok_or_else(|| {
                Failure::bad_input(format!(
                    "--waterfall: the case has no observed point ([[observe]]) for the default channel; give --waterfall-channel, one of: {}",
                    valid()
                ))
            })
        }
    }
}

impl WaterfallCollector {
    /// For channel `column` of `channels`, rows every `h` s of a run of `duration` s
    /// following `rotor`, order cuts from `tracker`'s rows.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        channels: &[Channel],
        column: usize,
        h: f64,
        duration: f64,
        rotor: &Rotor,
        tracker: &OrderTracker,
        evaluation: &Evaluation,
    ) -> Result<WaterfallCollector, Failure> {
        let window = WINDOW_S.min(duration / 4.0);
        let k_max = tracker.orders().iter().copied().max().unwrap_or(1).max(1);
        let nyquist = 0.5 / h;
        let top = 1.5 * f64::from(k_max) * rotor.max_speed_hz();
        let max_hz = if top > 0.0 { top.min(nyquist) } else { nyquist };
        let waterfall = Waterfall::new(h, window, max_hz, evaluation.overall_range_hz)
            .map_err(|e| Failure::bad_input(format!("--waterfall: {e}")))?;
        let col = |id| {
            position(channels, id)
                .ok_or_else(|| Failure::run(format!("the trace has no {id:?} channel")))
        };
        let channel = channels[column].clone();
        let cuts = channel
            .id
            .into_iter()
            .flat_map(|id| {
                tracker.orders().iter().filter_map(move |&k| {
                    let speed = tracker.time_index(k)? + 1;
                    Some((k, speed, tracker.amplitude_index_of(k, id)?, Vec::new()))
                })
            })
            .collect();
        let overall_label = match evaluation.overall_range_hz {
            Some((lo, hi)) => format!("overall {}–{} Hz", sig(lo, 4), sig(hi.min(nyquist), 4)),
            None if nyquist < 1000.0 => {
                format!("overall ISO 20816, to {} Hz (Nyquist)", sig(nyquist, 4))
            }
            None => "overall ISO 20816 10–1000 Hz".to_string(),
        };
        Ok(WaterfallCollector {
            waterfall,
            columns: (col(ChannelId::TIME)?, col(ChannelId::ROTOR_SPEED)?, column),
            channel,
            cuts,
            overall_label,
        })
    }

    /// A written row of the trace.
    pub fn record(&mut self, row: &[f64]) {
        let (t, s, c) = self.columns;
        self.waterfall.push(row[t], row[s], row[c]);
    }

    /// A tracking row.
    pub fn tracked(&mut self, row: &[f64]) {
        for (_, s, a, cut) in &mut self.cuts {
            cut.push((row[*s], row[*a]));
        }
    }

    /// The figure (`title` prefixed with the run's state when it did not finish).
    pub fn plot(
        self,
        model: &Model,
        title: &str,
        orders: &[u32],
        band: Option<(f64, f64)>,
    ) -> WaterfallPlot {
        let scale = match self.channel.id {
            Some(id) if id.quantity == Quantity::Acceleration => {
                LevelScale::Acceleration(model.levels())
            }
            _ => LevelScale::Units(self.channel.units.clone()),
        };
        let cuts: Vec<(u32, Vec<(f64, f64)>)> =
            self.cuts.into_iter().map(|(k, _, _, c)| (k, c)).collect();
        WaterfallPlot::new(
            title,
            &self.channel.path,
            &self.waterfall.finish(),
            &scale,
            orders,
            &cuts,
            &self.overall_label,
            band,
        )
    }
}
