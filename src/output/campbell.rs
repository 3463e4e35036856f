//! The Campbell diagram of `modes --campbell` (issue 25 item 1), as a hand-written SVG
//! document: natural frequencies against rotor speed, the order lines of the loads, and where
//! they meet.
//!
//! Drawn, with the rotor speed `s` (Hz) on the x axis (rpm = 60 s on a secondary axis along
//! the top) and frequency `f` (Hz) on the y axis:
//! - **Natural frequencies**: every complex mode of positive frequency
//!   ([`crate::frequency::ComplexMode::f_hz`]) as a horizontal line. The model has no
//!   gyroscopic terms (the rotor is a load, not a spinning inertia: SPEC §1), so no natural
//!   frequency depends on the speed and every line is straight and level. The damping of a
//!   mode is shown by its line width, `w = 1 + 3 ζ/ζ_max` px (ζ the damping ratio, ζ_max the
//!   largest of the modes drawn), and in its label, `mode n: f Hz, ζ %`, right of the frame
//!   (spread apart with a leader line where modes crowd).
//! - **Order lines** `f = k s` for every load order `k` present, each with its ±[`MARGIN`]
//!   wedge `(1 − M) k s ≤ f ≤ (1 + M) k s` lightly shaded: the interference test of
//!   [`crate::frequency::interference`], `f_n/((1 + M) k) ≤ s ≤ f_n/((1 − M) k)`, is the same
//!   condition, so a mode line inside a wedge at a speed the machine operates at is an
//!   interference.
//! - **Operating speeds**: `[evaluation] band_hz` shaded; every hold of the programme above
//!   0 Hz as a dashed vertical line.
//! - **Interference points** ([`crate::frequency::interference::Interference`], judged against
//!   the holds and the band): an open red circle at `(s*, f_n)`, `s*` the speed of the range
//!   closest to coincidence `k s = f_n`.
//! - **Passages** ([`crate::frequency::interference::Passage`], a ramp of the programme
//!   crossing a mode, expected): a filled diamond at the coincidence `(f_n/k, f_n)`.
//!
//! Ranges: speed from 0 to the largest speed of `[rotor]` and of the band (without either,
//! to 1.2 × the highest mode ÷ the lowest order), rounded up to a tick; frequency from 0 to
//! 1.1 × the highest mode or the lowest order line at the top speed, whichever is higher,
//! rounded up to a tick. Order lines leave through the top or right edge and are clipped
//! there; each is labelled `k×` near where it leaves. Title, labels and legend lie inside the
//! canvas; the legend is right of the mode labels, off the data.

use std::fmt::Write as _;

use super::figure::{self, LegendEntry, Swatch, BAND_FILL};
use super::svg::{nice_step, nice_ticks, tick_label, xml_escape, Scale, PALETTE};
use crate::frequency::interference::{campbell, operating_ranges, Interference, Passage, MARGIN};
use crate::frequency::ComplexMode;
use crate::model::Rotor;

/// One natural frequency as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct CampbellMode {
    /// Mode number (from 1, as `modes` lists it).
    pub number: usize,
    /// Natural frequency, Hz.
    pub f_hz: f64,
    /// Damping ratio ζ.
    pub damping_ratio: f64,
}

/// An order line `f = k s` from the origin to where it leaves the plotted ranges (data
/// coordinates: rotor speed Hz, frequency Hz).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderLine {
    /// The load order k.
    pub order: u32,
    /// Its end: `(s, k s)` on the top or right edge.
    pub end: (f64, f64),
}

/// Everything the Campbell diagram draws (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct CampbellPlot {
    /// Case title.
    pub title: String,
    /// The natural frequencies of positive frequency, in mode order.
    pub modes: Vec<CampbellMode>,
    /// The load orders present, ascending.
    pub orders: Vec<u32>,
    /// `[evaluation] band_hz` (rotor speed, Hz).
    pub band_hz: Option<(f64, f64)>,
    /// The speeds of the programme's holds above 0 Hz (Hz).
    pub hold_speeds_hz: Vec<f64>,
    /// The largest speed of the programme (Hz), if it has one.
    pub programme_max_hz: Option<f64>,
    /// Interference points (holds and band), by range, order, mode.
    pub interferences: Vec<Interference>,
    /// Crossings on the programme's ramps, by order and time.
    pub passages: Vec<Passage>,
}

const LEFT: f64 = 80.0;
const PLOT_WIDTH: f64 = 640.0;
const PLOT_HEIGHT: f64 = 420.0;
const TOP: f64 = 96.0;
const BOTTOM: f64 = 60.0;
const LABEL_GAP: f64 = 14.0;
const LABEL_FONT: f64 = 12.0;
const INTERFERENCE: &str = "#c00000";
const PASSAGE: &str = "#222222";
const ORDER: &str = "#333333";
const HOLD: &str = "#7a5c00";

impl CampbellPlot {
    /// The diagram of `modes` (complex modes, as `modes` solves them) for the load `orders`
    /// of a case, its speed programme `rotor` and `[evaluation] band_hz`: the interference
    /// points and passages are [`campbell`]'s.
    pub fn new(
        title: &str,
        modes: &[ComplexMode],
        orders: &[u32],
        rotor: Option<&Rotor>,
        band_hz: Option<(f64, f64)>,
    ) -> CampbellPlot {
        let c = campbell(modes, orders, rotor, band_hz);
        let hold_speeds_hz = operating_ranges(rotor, None)
            .into_iter()
            .map(|(_, (lo, _))| lo)
            .collect();
        CampbellPlot {
            title: title.to_string(),
            modes: modes
                .iter()
                .enumerate()
                .filter(|(_, m)| m.f_hz() > 0.0 && m.f_hz().is_finite())
                .map(|(i, m)| CampbellMode {
                    number: i + 1,
                    f_hz: m.f_hz(),
                    damping_ratio: m.damping_ratio(),
                })
                .collect(),
            orders: orders.to_vec(),
            band_hz,
            hold_speeds_hz,
            programme_max_hz: rotor.map(Rotor::max_speed_hz),
            interferences: c.interferences,
            passages: c.passages,
        }
    }

    /// The plotted speed range `(0, s_max)` before rounding to ticks (module docs).
    fn speed_extent(&self) -> f64 {
        let mut hi = self.programme_max_hz.unwrap_or(0.0);
        if let Some((_, b)) = self.band_hz {
            hi = hi.max(b);
        }
        if self.programme_max_hz.is_none() {
            let f_max = self.modes.iter().map(|m| m.f_hz).fold(0.0, f64::max);
            let k_min = self.orders.iter().copied().min().unwrap_or(1).max(1);
            hi = hi.max(1.2 * f_max / f64::from(k_min));
        }
        if hi > 0.0 && hi.is_finite() {
            hi
        } else {
            1.0
        }
    }

    /// The axes: `(speed ticks, frequency ticks)`, each starting at 0.
    fn ranges(&self) -> (Vec<f64>, Vec<f64>) {
        let s_max = self.speed_extent();
        let (_, _, xt) = nice_ticks(0.0, s_max, 8);
        let s_top = *xt.last().unwrap_or(&s_max);
        let f_mode = self.modes.iter().map(|m| m.f_hz).fold(0.0, f64::max);
        let k_min = f64::from(self.orders.iter().copied().min().unwrap_or(1).max(1));
        let f_max = (1.1 * f_mode).max(k_min * s_max.min(s_top));
        let f_max = if f_max > 0.0 { f_max } else { 1.0 };
        let (_, _, yt) = nice_ticks(0.0, f_max, 8);
        (xt, yt)
    }

    /// The plotted ranges `(speed Hz, frequency Hz)`, each from 0.
    pub fn extent(&self) -> (f64, f64) {
        let (xt, yt) = self.ranges();
        (*xt.last().unwrap_or(&1.0), *yt.last().unwrap_or(&1.0))
    }

    /// The order lines as drawn: from the origin to the edge of the plotted ranges.
    pub fn order_lines(&self) -> Vec<OrderLine> {
        let (s_top, f_top) = self.extent();
        self.orders
            .iter()
            .map(|&k| {
                let kf = f64::from(k.max(1));
                let s = s_top.min(f_top / kf);
                OrderLine {
                    order: k,
                    end: (s, kf * s),
                }
            })
            .collect()
    }

    fn legend_entries(&self) -> Vec<LegendEntry> {
        let mut v = vec![LegendEntry {
            swatch: Swatch::Line(PALETTE[0].into(), 2.0, ""),
            label: "natural frequency (width ∝ ζ)".into(),
        }];
        if !self.orders.is_empty() {
            v.push(LegendEntry {
                swatch: Swatch::Line(ORDER.into(), 1.5, "6 3"),
                label: "order line f = k × speed".into(),
            });
            v.push(LegendEntry {
                swatch: Swatch::Fill("#888888".into(), 0.25),
                label: format!("±{} % of the order line", figure::num(100.0 * MARGIN, 2)),
            });
        }
        if let Some((lo, hi)) = self.band_hz {
            v.push(LegendEntry {
                swatch: Swatch::Fill(BAND_FILL.into(), 0.45),
                label: format!("band {}–{} Hz", figure::num(lo, 6), figure::num(hi, 6)),
            });
        }
        if !self.hold_speeds_hz.is_empty() {
            v.push(LegendEntry {
                swatch: Swatch::Line(HOLD.into(), 1.5, "2 3"),
                label: "hold speed of the programme".into(),
            });
        }
        if !self.interferences.is_empty() {
            v.push(LegendEntry {
                swatch: Swatch::Circle(INTERFERENCE.into()),
                label: "interference (hold or band)".into(),
            });
        }
        if !self.passages.is_empty() {
            v.push(LegendEntry {
                swatch: Swatch::Diamond(PASSAGE.into()),
                label: "passed on a ramp (expected)".into(),
            });
        }
        v
    }

    /// The label of mode `m`: `mode n: f Hz, ζ %`.
    pub fn mode_label(m: &CampbellMode) -> String {
        format!(
            "mode {}: {} Hz, ζ {} %",
            m.number,
            figure::num(m.f_hz, 4),
            figure::num(100.0 * m.damping_ratio, 2)
        )
    }

    /// The SVG document (no file I/O).
    pub fn render(&self) -> String {
        let (xt, yt) = self.ranges();
        let (s_top, f_top) = self.extent();
        let (x0, x1) = (LEFT, LEFT + PLOT_WIDTH);
        let (top, bottom) = (TOP, TOP + PLOT_HEIGHT);
        let sx = Scale {
            d0: 0.0,
            d1: s_top,
            p0: x0,
            p1: x1,
        };
        let sy = Scale {
            d0: 0.0,
            d1: f_top,
            p0: bottom,
            p1: top,
        };
        let xstep = nice_step(s_top, 8);
        let ystep = if yt.len() > 1 { yt[1] - yt[0] } else { 1.0 };
        let labels: Vec<String> = self.modes.iter().map(Self::mode_label).collect();
        let label_w = labels
            .iter()
            .map(|l| figure::text_width(l, LABEL_FONT, false))
            .fold(0.0, f64::max);
        let label_x = x1 + 28.0;
        let entries = self.legend_entries();
        let legend_x = label_x + label_w + 24.0;
        let subtitle = "natural frequencies (no gyroscopic terms: level lines) against rotor speed, order lines of the loads";
        let width = (legend_x + figure::legend_width(&entries) + 12.0)
            .max(figure::text_width(subtitle, 12.0, false) + 24.0);

        let mut o = String::new();
        figure::title(
            &mut o,
            width / 2.0,
            26.0,
            width - 24.0,
            &format!("Campbell diagram: {}", self.title),
        );
        figure::subtitle(&mut o, width / 2.0, 46.0, subtitle);
        figure::axes(
            &mut o,
            "campbell",
            (sx, sy),
            (&xt, xstep),
            (&yt, ystep),
            true,
        );
        // secondary speed axis along the top, rpm
        let (_, _, rt) = nice_ticks(0.0, 60.0 * s_top, 8);
        let rstep = if rt.len() > 1 { rt[1] - rt[0] } else { 1.0 };
        let _ = writeln!(o, r##"<g class="rpm" text-anchor="middle" fill="#444">"##);
        for &r in rt.iter().filter(|&&r| r <= 60.0 * s_top * (1.0 + 1e-9)) {
            let px = sx.map(r / 60.0);
            let _ = writeln!(
                o,
                r##"<line x1="{px:.1}" y1="{top}" x2="{px:.1}" y2="{:.1}" stroke="#333"/><text x="{px:.1}" y="{:.1}">{}</text>"##,
                top - 5.0,
                top - 9.0,
                xml_escape(&tick_label(r, rstep))
            );
        }
        let _ = writeln!(o, "</g>");
        let _ = writeln!(
            o,
            r##"<text class="xlabel-rpm" x="{:.1}" y="{:.1}" text-anchor="middle" font-size="13" fill="#444">rotor speed, rpm</text>"##,
            (x0 + x1) / 2.0,
            top - 28.0
        );

        let _ = writeln!(o, r#"<g clip-path="url(#clip-campbell)">"#);
        // band, holds
        if let Some((lo, hi)) = self.band_hz {
            let (a, b) = (sx.map(lo.min(hi)), sx.map(lo.max(hi)));
            let _ = writeln!(
                o,
                r#"<rect class="band" x="{a:.1}" y="{top}" width="{:.1}" height="{PLOT_HEIGHT}" fill="{BAND_FILL}" fill-opacity="0.35"/>"#,
                (b - a).max(1.0)
            );
        }
        for &h in &self.hold_speeds_hz {
            let px = sx.map(h);
            let _ = writeln!(
                o,
                r#"<line class="hold" x1="{px:.1}" y1="{top}" x2="{px:.1}" y2="{bottom}" stroke="{HOLD}" stroke-width="1.5" stroke-dasharray="2 3"/>"#
            );
        }
        // the ±MARGIN wedges of the order lines, then the lines
        for line in self.order_lines() {
            let k = f64::from(line.order.max(1));
            // the wedge's edges f = (1 ± M) k s, to the edges of the plotted range
            let edge = |g: f64| {
                let s = s_top.min(f_top / (k * g));
                (sx.map(s), sy.map(k * g * s))
            };
            let (lo_e, hi_e) = (edge(1.0 - MARGIN), edge(1.0 + MARGIN));
            let corner = if hi_e.0 < x1 - 0.5 && lo_e.1 > top + 0.5 {
                format!(" L{x1:.1} {top:.1}")
            } else {
                String::new()
            };
            let _ = writeln!(
                o,
                r##"<path class="margin" d="M{x0:.1} {bottom:.1} L{:.1} {:.1}{corner} L{:.1} {:.1} Z" fill="#888888" fill-opacity="0.18"/>"##,
                hi_e.0, hi_e.1, lo_e.0, lo_e.1
            );
        }
        // natural frequencies: width by damping
        let z_max = self
            .modes
            .iter()
            .map(|m| m.damping_ratio)
            .fold(0.0, f64::max);
        for (j, m) in self.modes.iter().enumerate() {
            let py = sy.map(m.f_hz);
            let w = 1.0
                + 3.0
                    * if z_max > 0.0 {
                        m.damping_ratio / z_max
                    } else {
                        0.0
                    };
            let _ = writeln!(
                o,
                r#"<line class="mode" data-f-hz="{}" x1="{x0}" y1="{py:.2}" x2="{x1}" y2="{py:.2}" stroke="{}" stroke-width="{w:.2}"/>"#,
                m.f_hz,
                PALETTE[j % PALETTE.len()]
            );
        }
        for line in self.order_lines() {
            let (ex, ey) = (sx.map(line.end.0), sy.map(line.end.1));
            let _ = writeln!(
                o,
                r#"<line class="order" data-order="{}" x1="{x0}" y1="{bottom}" x2="{ex:.2}" y2="{ey:.2}" stroke="{ORDER}" stroke-width="1.5" stroke-dasharray="6 3"/>"#,
                line.order
            );
        }
        for p in &self.passages {
            figure::diamond(&mut o, sx.map(p.speed_hz), sy.map(p.f_hz), PASSAGE);
        }
        for i in &self.interferences {
            let _ = write!(
                o,
                r#"<g class="interference" data-mode="{}" data-order="{}">"#,
                i.mode + 1,
                i.order
            );
            figure::circle(&mut o, sx.map(i.speed_hz), sy.map(i.f_hz), INTERFERENCE);
            let _ = writeln!(o, "</g>");
        }
        let _ = writeln!(o, "</g>");
        // order labels just inside the frame where each line leaves it
        let _ = writeln!(
            o,
            r#"<g class="order-labels" font-size="12" font-weight="bold" fill="{ORDER}">"#
        );
        for line in self.order_lines() {
            let (ex, ey) = (sx.map(line.end.0), sy.map(line.end.1));
            let text = format!("{}×", line.order);
            let (x, y, anchor) = if ey <= top + 1.0 {
                // leaves through the top: label left of the exit, below the edge
                (ex - 6.0, top + 16.0, "end")
            } else {
                (x1 - 6.0, ey - 8.0, "end")
            };
            let _ = writeln!(
                o,
                r#"<text x="{x:.1}" y="{y:.1}" text-anchor="{anchor}" stroke="white" stroke-width="3" paint-order="stroke">{}</text>"#,
                xml_escape(&text)
            );
        }
        let _ = writeln!(o, "</g>");
        figure::frame(&mut o, sx, sy, 26.0, "frequency, Hz");
        figure::x_title(&mut o, sx, bottom, "rotor speed, Hz");

        // mode labels right of the frame, spread apart, with leaders
        let wanted: Vec<f64> = self.modes.iter().map(|m| sy.map(m.f_hz) + 4.0).collect();
        let placed = figure::spread(&wanted, LABEL_GAP, top + 10.0, bottom + 4.0);
        let _ = writeln!(o, r#"<g class="mode-labels" font-size="{LABEL_FONT}">"#);
        for (j, (label, &y)) in labels.iter().zip(&placed).enumerate() {
            let colour = PALETTE[j % PALETTE.len()];
            let _ = writeln!(
                o,
                r#"<path d="M{x1:.1} {:.1} L{:.1} {:.1} L{:.1} {:.1}" fill="none" stroke="{colour}" stroke-width="1"/><text x="{label_x:.1}" y="{y:.1}" fill="{colour}">{}</text>"#,
                wanted[j] - 4.0,
                x1 + 10.0,
                wanted[j] - 4.0,
                label_x - 3.0,
                y - 4.0,
                xml_escape(label)
            );
        }
        let _ = writeln!(o, "</g>");
        let legend_bottom = figure::legend(&mut o, &entries, legend_x, top);
        let height = (bottom + BOTTOM).max(legend_bottom + 12.0);
        figure::document(width, height, &o)
    }
}

#[cfg(test)]
mod tests;
