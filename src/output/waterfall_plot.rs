//! The waterfall of `simulate --waterfall` (issue 25 item 2), as a hand-written SVG
//! document: the spectra of [`crate::evaluation::waterfall`] as a colour map against rotor
//! speed, and below it the order cuts and the overall level on the same speed axis.
//!
//! Panels, top to bottom:
//! - **Spectrum map**: x = mean rotor speed of each window (Hz), y = frequency (Hz), colour =
//!   the amplitude level in dB ([`crate::evaluation::waterfall::LevelScale`]: the case's levels
//!   reference for an acceleration). The map is drawn on a grid of cells (about 4 px of speed ×
//!   2 px of frequency); a cell shows the largest level of the windows whose speed falls in its
//!   column and of the bins in its row (a run that holds a speed or passes it twice shows the
//!   loudest window there); a column with no window takes the nearest column's (between the
//!   lowest and highest speed of the windows only). The colour scale spans [`DYNAMIC_RANGE_DB`]
//!   below the loudest cell rounded up to 10 dB (lower levels take the lowest colour), with a
//!   colour bar and its units right of the map. Every load order `k` present is overlaid as a
//!   white dashed line `f = k s` labelled `k×`.
//! - **Order cuts and overall**: the tracked level of the same channel at every load order
//!   (the order tracker's `/tracking/order<k>` amplitude, in the same dB) against the window
//!   speed, and the overall level (dashed black: `√2 × RMS` in the overall range, in dB, per
//!   waterfall window); the operating band shaded. The level axis spans the curves, with a
//!   floor [`DYNAMIC_RANGE_DB`] below the loudest.
//!
//! A subtitle states the window, overlap and scaling. Title, labels, colour bar and legend lie
//! inside the canvas and off the data (the legend right of the lower panel).

use std::fmt::Write as _;

use super::figure::{self, LegendEntry, Swatch, BAND_FILL};
use super::svg::{nice_step, nice_ticks, path_data, polylines, xml_escape, Scale, Series, PALETTE};
use crate::evaluation::waterfall::{LevelScale, Spectra};

/// Range of the colour scale and floor of the level axis below the loudest, dB.
pub const DYNAMIC_RANGE_DB: f64 = 60.0;

/// Everything the waterfall draws (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct WaterfallPlot {
    /// Case title.
    pub title: String,
    /// The channel's HDF5 path (SPEC §6), e.g. `observe/paw1/acceleration/x`.
    pub channel: String,
    /// The dB scale, e.g. "dB re 0.00028 m/s² (peak)".
    pub level_label: String,
    /// How the spectra were taken (window, resolution, overlap, scaling).
    pub method: String,
    /// Bin spacing, Hz.
    pub df_hz: f64,
    /// Per window: mean rotor speed (Hz) and the level (dB) of bins `0, Δf, …`.
    pub columns: Vec<(f64, Vec<f32>)>,
    /// The load orders present.
    pub orders: Vec<u32>,
    /// Per order: the tracked level (dB) against rotor speed, in time order.
    pub order_cuts: Vec<(u32, Vec<(f64, f64)>)>,
    /// The overall level (dB) against rotor speed, one per window, in time order.
    pub overall: Vec<(f64, f64)>,
    /// What the overall level covers, e.g. "overall 10–1000 Hz".
    pub overall_label: String,
    /// `[evaluation] band_hz`.
    pub band_hz: Option<(f64, f64)>,
}

impl WaterfallPlot {
    /// The map's columns from `spectra` in the dB of `scale`, the overall level of each
    /// window; `order_cuts` are the tracked amplitudes `(order, [(speed Hz, amplitude)])` in
    /// the channel's units.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        title: &str,
        channel: &str,
        spectra: &Spectra,
        scale: &LevelScale,
        orders: &[u32],
        order_cuts: &[(u32, Vec<(f64, f64)>)],
        overall_label: &str,
        band_hz: Option<(f64, f64)>,
    ) -> WaterfallPlot {
        WaterfallPlot {
            title: title.to_string(),
            channel: channel.to_string(),
            level_label: scale.describe(),
            method: format!(
                "Hann windows of {} s (Δf = {} Hz, {} samples), 50 % overlap{}, amplitude spectrum (coherent gain corrected, peak)",
                figure::num(spectra.window_s, 4),
                figure::num(spectra.df_hz, 4),
                spectra.samples,
                if spectra.stride > 1 {
                    format!(", every {}th window drawn", spectra.stride)
                } else {
                    String::new()
                }
            ),
            df_hz: spectra.df_hz,
            columns: spectra
                .windows
                .iter()
                .map(|w| {
                    let db = w
                        .amplitude
                        .iter()
                        .map(|&a| scale.amplitude_db(f64::from(a)) as f32)
                        .collect();
                    (w.speed_hz, db)
                })
                .collect(),
            orders: orders.to_vec(),
            order_cuts: order_cuts
                .iter()
                .map(|(k, c)| {
                    let c = c.iter().map(|&(s, a)| (s, scale.amplitude_db(a))).collect();
                    (*k, c)
                })
                .collect(),
            overall: spectra
                .windows
                .iter()
                .map(|w| (w.speed_hz, scale.rms_db(w.overall_rms)))
                .collect(),
            overall_label: overall_label.to_string(),
            band_hz,
        }
    }

    /// The speed range drawn `(lo, hi, ticks)`: from the lowest speed rounded down to a tick
    /// to 2 % beyond the highest.
    fn speed_axis(&self) -> (f64, f64, Vec<f64>) {
        let speeds = self
            .columns
            .iter()
            .map(|c| c.0)
            .chain(self.order_cuts.iter().flat_map(|c| c.1.iter().map(|p| p.0)));
        let (lo, hi) = speeds
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                (l.min(v), h.max(v))
            });
        let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
        let (t0, t1, ticks) = nice_ticks(lo, hi, 8);
        let end = if hi > lo {
            (hi + 0.02 * (hi - lo)).min(t1)
        } else {
            t1
        };
        let ticks = ticks
            .into_iter()
            .filter(|&t| t <= end * (1.0 + 1e-12))
            .collect();
        (t0, end, ticks)
    }

    /// The frequency range drawn: 0 to the highest bin.
    pub fn frequency_max(&self) -> f64 {
        let bins = self.columns.iter().map(|c| c.1.len()).max().unwrap_or(1);
        (bins.saturating_sub(1) as f64 * self.df_hz).max(self.df_hz)
    }

    /// The top of the colour scale: the loudest finite level rounded up to 10 dB.
    pub fn colour_top_db(&self) -> f64 {
        let m = self
            .columns
            .iter()
            .flat_map(|c| c.1.iter())
            .filter(|v| v.is_finite())
            .fold(f32::NEG_INFINITY, |a, &b| a.max(b));
        if m.is_finite() {
            (f64::from(m) / 10.0).ceil() * 10.0
        } else {
            0.0
        }
    }

    /// The map's cells: `cells[column][row]` (row 0 at the bottom, frequency 0), the level of
    /// each cell (NaN: no window) for `nx` speed columns over `[s0, s1]` and `ny` rows over
    /// `[0, f_max]` (module docs).
    pub fn cells(&self, nx: usize, ny: usize, s0: f64, s1: f64) -> Vec<Vec<f64>> {
        let f_max = self.frequency_max();
        let mut cells = vec![vec![f64::NAN; ny]; nx];
        let col = |s: f64| {
            (((s - s0) / (s1 - s0)) * nx as f64)
                .floor()
                .clamp(0.0, nx as f64 - 1.0) as usize
        };
        for (s, db) in &self.columns {
            if !s.is_finite() {
                continue;
            }
            let c = &mut cells[col(*s)];
            for (r, cell) in c.iter_mut().enumerate() {
                let (fa, fb) = (
                    f_max * r as f64 / ny as f64,
                    f_max * (r + 1) as f64 / ny as f64,
                );
                let (ka, kb) = (
                    (fa / self.df_hz).ceil() as usize,
                    (fb / self.df_hz).ceil() as usize,
                );
                let mut v = f64::NEG_INFINITY;
                for k in ka..kb.max(ka + 1).min(db.len()) {
                    v = v.max(f64::from(db[k]));
                }
                if kb <= ka {
                    let k = (((fa + fb) / 2.0 / self.df_hz).round() as usize).min(db.len() - 1);
                    v = f64::from(db[k]);
                }
                if cell.is_nan() || v > *cell {
                    *cell = v;
                }
            }
        }
        // empty columns between the first and last filled: the nearest filled column's
        let filled: Vec<usize> = (0..nx).filter(|&i| !cells[i][0].is_nan()).collect();
        if let (Some(&a), Some(&b)) = (filled.first(), filled.last()) {
            for i in a..=b {
                if cells[i][0].is_nan() {
                    let j = filled
                        .iter()
                        .copied()
                        .min_by_key(|&j| j.abs_diff(i))
                        .unwrap_or(i);
                    cells[i] = cells[j].clone();
                }
            }
        }
        cells
    }

    fn legend_entries(&self) -> Vec<LegendEntry> {
        let mut v: Vec<LegendEntry> = self
            .order_cuts
            .iter()
            .enumerate()
            .map(|(j, (k, _))| LegendEntry {
                swatch: Swatch::Line(PALETTE[j % PALETTE.len()].into(), 2.0, ""),
                label: format!("order {k} (tracked)"),
            })
            .collect();
        if !self.overall.is_empty() {
            v.push(LegendEntry {
                swatch: Swatch::Line("#000000".into(), 2.0, "6 3"),
                label: self.overall_label.clone(),
            });
        }
        if let Some((lo, hi)) = self.band_hz {
            v.push(LegendEntry {
                swatch: Swatch::Fill(BAND_FILL.into(), 0.45),
                label: format!("band {}–{} Hz", figure::num(lo, 6), figure::num(hi, 6)),
            });
        }
        v
    }

    /// The SVG document (no file I/O).
    pub fn render(&self) -> String {
        let (s0, s1, xt) = self.speed_axis();
        let xstep = nice_step(s1 - s0, 8);
        let (x0, x1) = (LEFT, LEFT + PLOT_WIDTH);
        let sx = Scale {
            d0: s0,
            d1: s1,
            p0: x0,
            p1: x1,
        };
        let entries = self.legend_entries();
        // the legend right of the lower panel, the colour bar (about 100 px) right of the map
        let legend_x = x1 + 16.0;
        let subtitle = format!("{}: {}", self.channel, self.method);
        // wide enough for the legend, the colour bar and the subtitle
        let width = ((legend_x + figure::legend_width(&entries)).max(x1 + 100.0) + 12.0)
            .max(figure::text_width(&subtitle, 12.0, false) + 24.0);
        let mut o = String::new();
        figure::title(
            &mut o,
            width / 2.0,
            26.0,
            width - 24.0,
            &format!("Waterfall: {}", self.title),
        );
        figure::subtitle(&mut o, width / 2.0, 46.0, &subtitle);

        // the map
        let (top, bottom) = (MAP_TOP, MAP_TOP + MAP_HEIGHT);
        let f_max = self.frequency_max();
        let (_, f_hi, yt) = nice_ticks(0.0, f_max, 8);
        let yt: Vec<f64> = yt
            .into_iter()
            .filter(|&t| t <= f_max * (1.0 + 1e-9))
            .collect();
        let _ = f_hi;
        let sy = Scale {
            d0: 0.0,
            d1: f_max,
            p0: bottom,
            p1: top,
        };
        heading(
            &mut o,
            x0,
            top,
            "spectrum of each window against its mean rotor speed",
        );
        let ystep = if yt.len() > 1 { yt[1] - yt[0] } else { 1.0 };
        let _ = writeln!(
            o,
            r##"<rect x="{x0}" y="{top}" width="{PLOT_WIDTH}" height="{MAP_HEIGHT}" fill="#f4f4f4"/>"##
        );
        let nx = (PLOT_WIDTH / CELL_W).round() as usize;
        let ny = (MAP_HEIGHT / CELL_H).round() as usize;
        let cells = self.cells(nx, ny, s0, s1);
        let c_top = self.colour_top_db();
        let c_bot = c_top - DYNAMIC_RANGE_DB;
        let (cw, ch) = (PLOT_WIDTH / nx as f64, MAP_HEIGHT / ny as f64);
        let _ = writeln!(o, r#"<g class="map" shape-rendering="crispEdges">"#);
        for (i, col) in cells.iter().enumerate() {
            let px = x0 + i as f64 * cw;
            // runs of one colour in a column are one rectangle
            let mut r = 0;
            while r < ny {
                let v = col[r];
                if v.is_nan() {
                    r += 1;
                    continue;
                }
                let q = quantised(v, c_bot, c_top);
                let mut e = r + 1;
                while e < ny && !col[e].is_nan() && quantised(col[e], c_bot, c_top) == q {
                    e += 1;
                }
                let py = bottom - e as f64 * ch;
                let _ = writeln!(
                    o,
                    r#"<rect x="{px:.2}" y="{py:.2}" width="{:.2}" height="{:.2}" fill="{}"/>"#,
                    cw + 0.05,
                    (e - r) as f64 * ch + 0.05,
                    colour(q)
                );
                r = e;
            }
        }
        let _ = writeln!(o, "</g>");
        figure::axes(&mut o, "map", (sx, sy), (&xt, xstep), (&yt, ystep), true);
        // grid drawn over the map would hide it: only the frame and the order lines on top
        let _ = writeln!(o, r#"<g clip-path="url(#clip-map)">"#);
        for &k in &self.orders {
            let kf = f64::from(k.max(1));
            let (a, b) = (s0.max(0.0), s1.min(f_max / kf));
            if b <= a {
                continue;
            }
            let _ = writeln!(
                o,
                r#"<line class="order" data-order="{k}" x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="white" stroke-width="1.5" stroke-dasharray="6 4"/>"#,
                sx.map(a),
                sy.map(kf * a),
                sx.map(b),
                sy.map(kf * b)
            );
        }
        let _ = writeln!(o, "</g>");
        let _ = writeln!(
            o,
            r##"<g class="order-labels" font-size="12" font-weight="bold" fill="#111111" stroke="white" stroke-width="3" paint-order="stroke">"##
        );
        for &k in &self.orders {
            let kf = f64::from(k.max(1));
            let b = s1.min(f_max / kf);
            if b <= s0.max(0.0) {
                continue;
            }
            let (ex, ey) = (sx.map(b), sy.map(kf * b));
            let (x, y) = if ey <= top + 1.0 {
                (ex - 6.0, top + 16.0)
            } else {
                (x1 - 6.0, ey - 8.0)
            };
            let _ = writeln!(
                o,
                r#"<text x="{x:.1}" y="{y:.1}" text-anchor="end">{k}×</text>"#
            );
        }
        let _ = writeln!(o, "</g>");
        figure::frame(&mut o, sx, sy, 26.0, "frequency, Hz");
        // colour bar
        let (bx, bw) = (x1 + 18.0, 16.0);
        let _ = writeln!(o, r#"<g class="colour-bar">"#);
        let steps = 60;
        for i in 0..steps {
            let v = c_bot + (i as f64 + 0.5) * DYNAMIC_RANGE_DB / steps as f64;
            let y = bottom - (i + 1) as f64 * MAP_HEIGHT / steps as f64;
            let _ = writeln!(
                o,
                r#"<rect x="{bx}" y="{y:.2}" width="{bw}" height="{:.2}" fill="{}"/>"#,
                MAP_HEIGHT / steps as f64 + 0.05,
                colour(quantised(v, c_bot, c_top))
            );
        }
        let _ = writeln!(
            o,
            r##"<rect x="{bx}" y="{top}" width="{bw}" height="{MAP_HEIGHT}" fill="none" stroke="#333"/>"##
        );
        let _ = writeln!(o, r#"<g text-anchor="start">"#);
        let mut v = c_bot;
        while v <= c_top + 1e-9 {
            let y = bottom - (v - c_bot) / DYNAMIC_RANGE_DB * MAP_HEIGHT;
            let _ = writeln!(
                o,
                r##"<line x1="{:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#333"/><text x="{:.1}" y="{:.1}">{}</text>"##,
                bx + bw,
                bx + bw + 4.0,
                bx + bw + 6.0,
                y + 4.0,
                figure::num(v, 4)
            );
            v += 10.0;
        }
        let _ = writeln!(o, "</g>");
        let lx = bx + bw + 48.0;
        let ymid = (top + bottom) / 2.0;
        let _ = writeln!(
            o,
            r#"<text x="{lx:.1}" y="{ymid:.1}" text-anchor="middle" font-size="13" transform="rotate(-90 {lx:.1} {ymid:.1})">{}</text></g>"#,
            xml_escape(&format!("amplitude level, {}", self.level_label))
        );

        // order cuts and overall
        let top2 = bottom + CUT_GAP;
        let bottom2 = top2 + CUT_HEIGHT;
        heading(
            &mut o,
            x0,
            top2,
            "order cuts (tracked) and overall level against rotor speed",
        );
        let levels = self
            .order_cuts
            .iter()
            .flat_map(|c| c.1.iter().map(|p| p.1))
            .chain(self.overall.iter().map(|p| p.1))
            .filter(|v| v.is_finite());
        let (lmin, lmax) = levels.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let (lmin, lmax) = if lmin.is_finite() {
            (lmin.max(lmax - DYNAMIC_RANGE_DB), lmax)
        } else {
            (0.0, 1.0)
        };
        let (l0, l1, lt) = nice_ticks(lmin, lmax, 6);
        let sy2 = Scale {
            d0: l0,
            d1: l1,
            p0: bottom2,
            p1: top2,
        };
        let lstep = if lt.len() > 1 { lt[1] - lt[0] } else { 1.0 };
        figure::axes(&mut o, "cuts", (sx, sy2), (&xt, xstep), (&lt, lstep), true);
        let _ = writeln!(o, r#"<g clip-path="url(#clip-cuts)">"#);
        if let Some((lo, hi)) = self.band_hz {
            let (a, b) = (sx.map(lo.min(hi)), sx.map(lo.max(hi)));
            let _ = writeln!(
                o,
                r#"<rect class="band" x="{a:.1}" y="{top2}" width="{:.1}" height="{CUT_HEIGHT}" fill="{BAND_FILL}" fill-opacity="0.35"/>"#,
                (b - a).max(1.0)
            );
        }
        for (j, (k, c)) in self.order_cuts.iter().enumerate() {
            let d = path_data(&polylines(&series(c), sx, sy2));
            let _ = writeln!(
                o,
                r#"<path class="cut" data-order="{k}" d="{d}" fill="none" stroke="{}" stroke-width="2"/>"#,
                PALETTE[j % PALETTE.len()]
            );
        }
        let d = path_data(&polylines(&series(&self.overall), sx, sy2));
        let _ = writeln!(
            o,
            r#"<path class="overall" d="{d}" fill="none" stroke="black" stroke-width="2" stroke-dasharray="6 3"/>"#
        );
        let _ = writeln!(o, "</g>");
        figure::frame(
            &mut o,
            sx,
            sy2,
            26.0,
            &format!("level, {}", self.level_label),
        );
        figure::x_title(&mut o, sx, bottom2, "rotor speed, Hz");
        figure::legend(&mut o, &entries, legend_x, top2);
        figure::document(width, bottom2 + BOTTOM, &o)
    }
}

const LEFT: f64 = 80.0;
const PLOT_WIDTH: f64 = 700.0;
const MAP_TOP: f64 = 88.0;
const MAP_HEIGHT: f64 = 340.0;
const CUT_GAP: f64 = 72.0;
const CUT_HEIGHT: f64 = 230.0;
const BOTTOM: f64 = 58.0;
const CELL_W: f64 = 4.0;
const CELL_H: f64 = 2.0;
/// Colours of the map.
const LEVELS: usize = 48;

fn heading(o: &mut String, x0: f64, top: f64, text: &str) {
    let _ = writeln!(
        o,
        r#"<text class="heading" x="{x0}" y="{:.1}" font-size="13" font-weight="bold">{}</text>"#,
        top - 8.0,
        xml_escape(text)
    );
}

fn series(points: &[(f64, f64)]) -> Series {
    Series {
        label: String::new(),
        x: points.iter().map(|p| p.0).collect(),
        y: points.iter().map(|p| p.1).collect(),
        ..Series::default()
    }
}

/// The colour index (0 … LEVELS − 1) of a level on the scale `[lo, hi]`.
fn quantised(v: f64, lo: f64, hi: f64) -> usize {
    let t = ((v - lo) / (hi - lo)).clamp(0.0, 1.0);
    ((t * LEVELS as f64).floor() as usize).min(LEVELS - 1)
}

/// A perceptually ordered dark-blue → teal → yellow map (viridis' anchor colours, linearly
/// interpolated) at index `q`.
fn colour(q: usize) -> String {
    const ANCHORS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = (q as f64 + 0.5) / LEVELS as f64 * (ANCHORS.len() - 1) as f64;
    let i = (t.floor() as usize).min(ANCHORS.len() - 2);
    let u = t - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |x: f64, y: f64| (x + u * (y - x)).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

#[cfg(test)]
mod tests;
