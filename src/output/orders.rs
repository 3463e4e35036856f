//! The tracked orders of a run against rotor speed (`simulate --orders`), from the tracking
//! rows of [`crate::evaluation::OrderTracker`] (SPEC §7): the amplitude `|Y|` and phase
//! `−arg Y` (degrees, `y ≈ |Y| cos(kΦ + phase)`) of every tracked channel for every order k,
//! at every window's time and mean rotor speed.
//!
//! - CSV ([`OrderTracks::csv`]): one row per order and window, columns `order,time_s,
//!   speed_hz,rpm`, then `<channel>.amplitude,<channel>.phase_deg` for every tracked channel
//!   (`<channel>` its trace CSV name, e.g. `paw1.accel.x`; amplitude in the channel's units).
//!   Numbers in the shortest round-trip form (exponent form below 10⁻⁴ and from 10¹⁶).
//! - UFF58 ([`OrderTracks::uff`]): per order and tracked channel of an observed point (node
//!   `p + 1`) or of the body (node [`uff::BODY_NODE`]) one order track
//!   ([`uff::order_track`]): abscissa rpm = 60 × speed (uneven spacing unless the speeds
//!   are), ordinate `|Y| e^{i·phase}` (the `e^{+iωt}` amplitude), z value k. Tracked channels
//!   of other parts (absorber strokes, support forces) have no node and are in the CSV only.

use std::fmt::Write as _;

use super::uff::{self, Axis, Function58};
use crate::channel::{Element, Quantity};
use crate::evaluation::OrderTracker;

/// `v` in the shortest round-trip form, in exponent form when small or large.
fn num(v: f64) -> String {
    if v == 0.0 || (1e-4..1e16).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// One order's track: window times, speeds and per tracked channel amplitude and phase.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderTrack {
    /// The order k.
    pub order: u32,
    /// Window times (s).
    pub time_s: Vec<f64>,
    /// Mean rotor speed of every window (Hz).
    pub speed_hz: Vec<f64>,
    /// Per tracked channel (tracker order): amplitudes.
    pub amplitude: Vec<Vec<f64>>,
    /// Per tracked channel: phases (degrees).
    pub phase_deg: Vec<Vec<f64>>,
}

/// Every order's track of a run, with the tracked channels.
#[derive(Debug, Clone)]
pub struct OrderTracks {
    /// The tracked channels (trace channels), in tracker order.
    pub channels: Vec<crate::channel::Channel>,
    /// One track per order, ascending.
    pub orders: Vec<OrderTrack>,
}

impl OrderTracks {
    /// The tracks in `rows` (every tracking row the tracker emitted, in order).
    pub fn new(tracker: &OrderTracker, rows: &[Vec<f64>]) -> OrderTracks {
        let channels = tracker.tracked().to_vec();
        let orders = tracker
            .orders()
            .iter()
            .map(|&k| {
                let t = tracker.time_index(k).expect("a tracked order");
                let col = |i: usize| rows.iter().map(|r| r[i]).collect::<Vec<f64>>();
                let idx: Vec<usize> = channels
                    .iter()
                    .map(|c| {
                        let id = c.id.expect("tracked channels are trace channels");
                        tracker
                            .amplitude_index_of(k, id)
                            .expect("a tracked channel")
                    })
                    .collect();
                OrderTrack {
                    order: k,
                    time_s: col(t),
                    speed_hz: col(t + 1),
                    amplitude: idx.iter().map(|&i| col(i)).collect(),
                    phase_deg: idx.iter().map(|&i| col(i + 1)).collect(),
                }
            })
            .collect();
        OrderTracks { channels, orders }
    }

    /// The CSV text (module docs).
    pub fn csv(&self) -> String {
        let mut s = String::from("order,time_s,speed_hz,rpm");
        for c in &self.channels {
            let _ = write!(s, ",{0}.amplitude,{0}.phase_deg", c.csv_name);
        }
        s.push('\n');
        for o in &self.orders {
            for w in 0..o.time_s.len() {
                let _ = write!(
                    s,
                    "{},{},{},{}",
                    o.order,
                    num(o.time_s[w]),
                    num(o.speed_hz[w]),
                    num(60.0 * o.speed_hz[w])
                );
                for (a, p) in o.amplitude.iter().zip(&o.phase_deg) {
                    let _ = write!(s, ",{},{}", num(a[w]), num(p[w]));
                }
                s.push('\n');
            }
        }
        s
    }

    /// The UFF58 order tracks (module docs); none for an order without a window.
    pub fn uff(&self, title: &str) -> Vec<Function58> {
        let mut out = Vec::new();
        for o in &self.orders {
            if o.time_s.is_empty() {
                continue;
            }
            let rpm: Vec<f64> = o.speed_hz.iter().map(|s| 60.0 * s).collect();
            for (j, c) in self.channels.iter().enumerate() {
                let Some(id) = c.id else { continue };
                let (node, Some(dof)) = (
                    match id.element {
                        Element::Point(p) => p as u32 + 1,
                        Element::Body => uff::BODY_NODE,
                        _ => continue,
                    },
                    id.axis,
                ) else {
                    continue;
                };
                let data_type = match id.quantity {
                    Quantity::Displacement => 8,
                    Quantity::Velocity => 11,
                    Quantity::Acceleration => 12,
                    _ => 0,
                };
                let ordinate = Axis::new(
                    data_type,
                    &format!("{:?}", id.quantity).to_lowercase(),
                    &c.units,
                );
                out.push(uff::order_track(
                    &c.csv_name,
                    title,
                    out.len() as i64 + 1,
                    o.order,
                    node,
                    uff::direction(dof),
                    ordinate,
                    rpm.clone(),
                    &o.amplitude[j],
                    &o.phase_deg[j],
                ));
            }
        }
        out
    }
}
