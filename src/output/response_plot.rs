//! The response plot of `response --plot [--bare]`: steady-state levels against excitation
//! frequency, one panel per translation that moves.
//!
//! Drawn (in the house style of `super::svg`):
//! - per axis (`x`, `y`, `z`) that moves, a panel of the level `L = 20 log10(a/a0)` (the
//!   case's reference and peak/RMS convention) of the acceleration of every observed point
//!   against the excitation frequency `f = k · f_rot` of the order-`k` loads; an axis whose
//!   largest level is structurally zero (round-off of the loudest level) is left out;
//! - with `--bare`, the same body without absorbers: each observed point keeps one colour,
//!   solid with absorbers and dashed bare, and the legend says so once;
//! - the case's `[evaluation] band_hz` shaded: the band is of rotor speed, so on the
//!   excitation-frequency axis it is `k × band` (stated in the legend for `k ≠ 1`);
//! - the case's `[evaluation] limit_db` as a labelled horizontal line;
//! - the legend right of the panels (one legend, the panels share it).
//!
//! [`ResponsePlot`] holds what is drawn; [`ResponsePlot::new`] fills it from a solved
//! response (and solves the bare body when asked); [`ResponsePlot::render`] draws it.

use crate::channel::{ChannelId, Dof, Quantity};
use crate::frequency::negligible::structurally_zero;
use crate::frequency::ResponseTable;
use crate::model::{Case, CaseError, Model};
use crate::plan::ResponsePlan;

use super::svg::{
    fmt_num, render_svg, units_text, Band, LegendEntry, Level, LineStyle, Panel, Plot, Series,
    Swatch, LIMIT_COLOUR, PALETTE,
};

/// Colour of the legend's style entries (solid: with absorbers, dashed: bare).
const STYLE_COLOUR: &str = "#555555";

/// Everything `response --plot` draws (module docs).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ResponsePlot {
    /// Case title.
    pub title: String,
    /// The levels' reference, e.g. "dB re 2.8e-4 m/s^2, peak acceleration".
    pub levels: String,
    /// Load order `k` (excitation frequency = k × rotor speed).
    pub order: u32,
    /// Excitation frequencies (Hz), ascending.
    pub frequencies_hz: Vec<f64>,
    /// The axes that move, in x, y, z order.
    pub axes: Vec<AxisResponse>,
    /// `[evaluation] band_hz`, rotor speed (Hz).
    pub band_hz: Option<(f64, f64)>,
    /// `[evaluation] limit_db`.
    pub limit_db: Option<f64>,
    /// Whether the case has absorbers.
    pub has_absorbers: bool,
}

/// The levels of every observed point along one axis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AxisResponse {
    /// Axis name (`"x"`).
    pub axis: String,
    /// One per observed point.
    pub points: Vec<PointResponse>,
}

/// The level of one observed point along one axis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PointResponse {
    /// Observed point name.
    pub name: String,
    /// Level (dB) at each frequency, the case as given.
    pub level_db: Vec<f64>,
    /// Level (dB) of the body without absorbers (`None`: not drawn).
    pub bare_db: Option<Vec<f64>>,
}

impl ResponsePlot {
    /// The plot of the solved response `table` of `plan` on `case`; with `bare`, the same
    /// body without absorbers is solved on the same frequencies and overlaid. Fails only when
    /// the bare body does not assemble.
    pub fn new(
        case: &Case,
        plan: &ResponsePlan,
        table: &ResponseTable,
        bare: bool,
    ) -> Result<ResponsePlot, CaseError> {
        let bare = if bare {
            let m = Model::build(&case.without_absorbers())?;
            Some(plan.solve_for(&m))
        } else {
            None
        };
        let columns = table.columns_by_id();
        let bare_columns = bare.as_ref().map(ResponseTable::columns_by_id);
        let amplitude = |db: f64| {
            if db.is_finite() {
                10f64.powf(db / 20.0)
            } else {
                0.0
            }
        };
        let top = |v: &[f64]| {
            v.iter()
                .copied()
                .filter(|x| x.is_finite())
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let mut axes = Vec::new();
        for axis in Dof::TRANSLATIONS {
            let mut points = Vec::new();
            for (p, o) in case.observers().iter().enumerate() {
                let id = ChannelId::point(p, Quantity::Acceleration, axis).level();
                let Some(y) = columns.get(&id) else {
                    continue;
                };
                points.push(PointResponse {
                    name: o.name.clone(),
                    level_db: y.to_vec(),
                    bare_db: bare_columns
                        .as_ref()
                        .and_then(|b| b.get(&id))
                        .map(|v| v.to_vec()),
                });
            }
            axes.push((axis, points));
        }
        // the loudest level of every point and axis (with absorbers and bare)
        let loudest = axes
            .iter()
            .flat_map(|(_, ps)| ps)
            .flat_map(|p| {
                [
                    top(&p.level_db),
                    p.bare_db.as_deref().map_or(f64::NEG_INFINITY, top),
                ]
            })
            .fold(f64::NEG_INFINITY, f64::max);
        let axes = axes
            .into_iter()
            .filter(|(_, ps)| {
                // an axis that never moves: all levels −∞, or only round-off
                let t = ps
                    .iter()
                    .flat_map(|p| {
                        [
                            top(&p.level_db),
                            p.bare_db.as_deref().map_or(f64::NEG_INFINITY, top),
                        ]
                    })
                    .fold(f64::NEG_INFINITY, f64::max);
                !ps.is_empty() && !structurally_zero(amplitude(t), amplitude(loudest))
            })
            .map(|(axis, points)| AxisResponse {
                axis: axis.name().to_owned(),
                points,
            })
            .collect();
        let e = case.evaluation();
        Ok(ResponsePlot {
            title: case.title().to_owned(),
            levels: case.levels().describe(),
            order: plan.order(),
            frequencies_hz: plan.frequencies().to_vec(),
            axes,
            band_hz: e.band_hz,
            limit_db: e.limit_db,
            has_absorbers: !case.absorbers().is_empty(),
        })
    }

    /// Whether the bare body is drawn.
    pub fn has_bare(&self) -> bool {
        self.axes
            .iter()
            .flat_map(|a| &a.points)
            .any(|p| p.bare_db.is_some())
    }

    /// The band on the excitation-frequency axis: `order × band_hz`.
    pub fn band_excitation_hz(&self) -> Option<(f64, f64)> {
        let k = f64::from(self.order);
        self.band_hz
            .filter(|b| b.0.is_finite() && b.1.is_finite())
            .map(|(a, b)| (k * a.min(b), k * a.max(b)))
    }

    /// The figure (module docs).
    pub fn figure(&self) -> Plot {
        let bare = self.has_bare();
        let k = self.order;
        let (with, without) = if self.has_absorbers {
            ("with absorbers", "bare (no absorbers)")
        } else {
            ("the case (no absorbers)", "bare (no absorbers)")
        };
        let mut legend = Vec::new();
        let names: Vec<&str> = self
            .axes
            .iter()
            .flat_map(|a| a.points.iter().map(|p| p.name.as_str()))
            .fold(Vec::new(), |mut v, n| {
                if !v.contains(&n) {
                    v.push(n);
                }
                v
            });
        for (j, n) in names.iter().enumerate() {
            legend.push(LegendEntry::new(
                Swatch::Line(PALETTE[j % PALETTE.len()]),
                n.to_string(),
            ));
        }
        if bare {
            legend.push(LegendEntry::new(
                Swatch::Line(STYLE_COLOUR),
                format!("solid: {with}"),
            ));
            legend.push(LegendEntry::new(
                Swatch::Dashed(STYLE_COLOUR),
                format!("dashed: {without}"),
            ));
        }
        let band = self.band_excitation_hz();
        if let (Some((a, b)), Some((r0, r1))) = (band, self.band_hz) {
            legend.push(LegendEntry::new(
                Swatch::Band,
                if k == 1 {
                    format!("band {}–{} Hz", fmt_num(a), fmt_num(b))
                } else {
                    format!(
                        "band {}–{} Hz = {k} × {}–{} Hz speed",
                        fmt_num(a),
                        fmt_num(b),
                        fmt_num(r0.min(r1)),
                        fmt_num(r0.max(r1))
                    )
                },
            ));
        }
        let limit = self.limit_db.filter(|l| l.is_finite());
        if let Some(l) = limit {
            legend.push(LegendEntry::new(
                Swatch::Line(LIMIT_COLOUR),
                format!("limit {} dB", fmt_num(l)),
            ));
        }
        let levels = units_text(&self.levels);
        let panels = self
            .axes
            .iter()
            .enumerate()
            .map(|(i, a)| {
                let mut series = Vec::new();
                for p in &a.points {
                    let j = names.iter().position(|n| *n == p.name).unwrap_or(0);
                    // (the legend is the first panel's, given below)
                    series.push(Series {
                        label: String::new(),
                        x: self.frequencies_hz.clone(),
                        y: p.level_db.clone(),
                        colour: Some(j),
                        style: LineStyle::Solid,
                    });
                    if let Some(b) = &p.bare_db {
                        series.push(Series {
                            label: String::new(),
                            x: self.frequencies_hz.clone(),
                            y: b.clone(),
                            colour: Some(j),
                            style: LineStyle::Dashed,
                        });
                    }
                }
                Panel {
                    heading: format!("{} axis", a.axis),
                    y_label: format!("{} level, {levels}", a.axis),
                    series,
                    bands: band
                        .map(|(lo, hi)| vec![Band { lo, hi }])
                        .unwrap_or_default(),
                    levels: limit
                        .map(|l| {
                            vec![Level {
                                y: l,
                                label: format!("limit {} dB", fmt_num(l)),
                                class: "limit",
                                ..Level::default()
                            }]
                        })
                        .unwrap_or_default(),
                    // one legend for every panel: on the first
                    legend: if i == 0 { legend.clone() } else { Vec::new() },
                    ..Panel::default()
                }
            })
            .collect();
        Plot {
            title: self.title.clone(),
            note: if k == 1 {
                "steady-state response to the order-1 loads (excitation frequency = rotor speed)"
                    .to_owned()
            } else {
                format!(
                    "steady-state response to the order-{k} loads (excitation frequency = {k} × rotor speed)"
                )
            },
            x_label: "excitation frequency, Hz".to_owned(),
            x_range: None,
            panels,
        }
    }

    /// The SVG document.
    pub fn render(&self) -> String {
        render_svg(&self.figure())
    }
}
