//! The tune plot of `tune --plot`: the minimax objective against the absorbers' tuning.
//!
//! Drawn (in the house style of `super::svg`), one panel:
//! - the curve `T ↦ max_{f ∈ band} L(T, f)`: the largest level over the rotor speed band of
//!   the judged channels (the tuning's quantity and reference, peak/RMS as the case's
//!   levels) against the reference tuning `T` of all absorbers (first absorber, first
//!   stage; the others keep their ratios to it), over exactly the searched range;
//! - the optimum marked: a dot and "`optimum <Hz> Hz, <dB> dB`"; the case's own tuning and,
//!   with `--mistune`, the robust optimum marked the same way;
//! - the bare machine's band maximum (no absorbers) as a dashed reference line, and the
//!   case's `[evaluation] limit_db` as a labelled line when the levels are the case's
//!   (acceleration; a displacement or velocity level is not comparable to it);
//! - the band, the order, the channels and the searched range in the title and note; the
//!   legend right of the panel.
//!
//! [`TunePlot`] holds what is drawn; [`TunePlot::new`] fills it from a solved tuning;
//! [`TunePlot::render`] draws it.

use crate::frequency::objective::Quantity;
use crate::frequency::robust::RobustTuning;
use crate::model::Case;
use crate::plan::{TuneFindings, TuneOutcome, TunePlan};

use super::svg::{
    fmt_num, render_svg, units_text, LegendEntry, Level, LineStyle, Marker, Panel, Plot, Series,
    Swatch, LIMIT_COLOUR, PALETTE,
};

/// The bare machine's reference line.
const BARE_COLOUR: &str = "#7f7f7f";
/// The case's own tuning.
const OWN_COLOUR: &str = "#555555";

/// Everything `tune --plot` draws (module docs).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TunePlot {
    /// Case title.
    pub title: String,
    /// The levels' reference, e.g. "dB re 2.8e-4 m/s^2, peak acceleration".
    pub levels: String,
    /// Load order.
    pub order: u32,
    /// The rotor speed band (Hz) whose largest level is minimised.
    pub band_hz: (f64, f64),
    /// The searched range of the reference tuning (Hz).
    pub search_hz: (f64, f64),
    /// The judged channels (`paw1.x`).
    pub channels: Vec<String>,
    /// `(tuned_hz, max_level_db)` over the search.
    pub curve: Vec<(f64, f64)>,
    /// `(tuned_hz, max_level_db)` of the optimum.
    pub optimum: (f64, f64),
    /// `(tuned_hz, max_level_db)` of the case's own tuning.
    pub own: Option<(f64, f64)>,
    /// Band maximum of the bare machine (no absorbers), dB.
    pub bare_db: Option<f64>,
    /// `[evaluation] limit_db`, when comparable to the levels.
    pub limit_db: Option<f64>,
    /// `(tuned_hz, max_level_db, mistune)` of the robust optimum.
    pub robust: Option<(f64, f64, f64)>,
}

impl TunePlot {
    /// The plot of a solved tuning of `plan` on `case` (`robust`: with `--mistune`).
    pub fn new(
        case: &Case,
        plan: &TunePlan<'_>,
        outcome: &TuneOutcome,
        found: &TuneFindings,
        robust: Option<&RobustTuning>,
    ) -> TunePlot {
        let r = &outcome.result;
        let name = |&(p, ax): &(usize, usize)| {
            format!("{}.{}", case.observers()[p].name, ["x", "y", "z"][ax])
        };
        let quantity = plan.quantity();
        TunePlot {
            title: case.title().to_owned(),
            levels: quantity.describe(&case.levels()),
            order: plan.order(),
            band_hz: plan.band(),
            search_hz: plan.search(),
            channels: plan.channels().iter().map(name).collect(),
            curve: r.curve.clone(),
            optimum: (r.optimum_hz, r.optimum.level_db),
            own: Some((found.own_hz, found.own.level_db)),
            bare_db: Some(found.bare.level_db),
            limit_db: case
                .evaluation()
                .limit_db
                .filter(|_| quantity == Quantity::Acceleration),
            robust: robust.map(|b| (b.robust_hz, b.robust_level_db, b.mistune)),
        }
    }

    /// The label of the optimum: "`optimum <Hz> Hz, <dB> dB`" (two decimals, as `tune`
    /// prints the level).
    pub fn optimum_label(&self) -> String {
        format!("optimum {:.2} Hz, {:.2} dB", self.optimum.0, self.optimum.1)
    }

    /// The figure (module docs).
    pub fn figure(&self) -> Plot {
        let (b0, b1) = self.band_hz;
        let band = format!("{}–{} Hz", fmt_num(b0), fmt_num(b1));
        let (s0, s1) = self.search_hz;
        let mut legend = vec![
            LegendEntry::new(
                Swatch::Line(PALETTE[0]),
                format!("largest level over {band}"),
            ),
            LegendEntry::new(Swatch::Dot(PALETTE[1]), "optimum (minimax)"),
        ];
        let mut markers = vec![Marker {
            x: self.optimum.0,
            y: self.optimum.1,
            label: self.optimum_label(),
            colour: PALETTE[1],
            class: "optimum",
        }];
        if let Some((hz, db, m)) = self.robust {
            legend.push(LegendEntry::new(
                Swatch::Dot(PALETTE[2]),
                format!("robust optimum (±{} % detuning)", fmt_num(100.0 * m)),
            ));
            markers.push(Marker {
                x: hz,
                y: db,
                label: format!("robust {hz:.2} Hz, {db:.2} dB"),
                colour: PALETTE[2],
                class: "robust",
            });
        }
        if let Some((hz, db)) = self.own {
            legend.push(LegendEntry::new(
                Swatch::Dot(OWN_COLOUR),
                "the case's own tuning",
            ));
            markers.push(Marker {
                x: hz,
                y: db,
                label: format!("case {hz:.2} Hz, {db:.2} dB"),
                colour: OWN_COLOUR,
                class: "own",
            });
        }
        let mut levels = Vec::new();
        if let Some(b) = self.bare_db.filter(|b| b.is_finite()) {
            legend.push(LegendEntry::new(
                Swatch::Dashed(BARE_COLOUR),
                "bare machine (no absorbers)",
            ));
            levels.push(Level {
                y: b,
                label: format!("bare {b:.2} dB"),
                colour: BARE_COLOUR,
                dashed: true,
                class: "bare",
            });
        }
        if let Some(l) = self.limit_db.filter(|l| l.is_finite()) {
            legend.push(LegendEntry::new(
                Swatch::Line(LIMIT_COLOUR),
                format!("limit {} dB", fmt_num(l)),
            ));
            levels.push(Level {
                y: l,
                label: format!("limit {} dB", fmt_num(l)),
                class: "limit",
                ..Level::default()
            });
        }
        let panel = Panel {
            heading: String::new(),
            y_label: format!("largest level in the band, {}", units_text(&self.levels)),
            series: vec![Series {
                label: format!("largest level over {band}"),
                x: self.curve.iter().map(|c| c.0).collect(),
                y: self.curve.iter().map(|c| c.1).collect(),
                colour: Some(0),
                style: LineStyle::Solid,
            }],
            levels,
            markers,
            legend,
            ..Panel::default()
        };
        Plot {
            title: format!(
                "{}: largest level over the band {band} against the absorber tuning",
                self.title
            ),
            note: format!(
                "order {}; channels {}; searched {}–{} Hz ({} tunings)",
                self.order,
                self.channels.join(", "),
                fmt_num(s0),
                fmt_num(s1),
                self.curve.len()
            ),
            x_label: "reference tuning of the absorbers, Hz".to_owned(),
            x_range: Some((s0.min(s1), s0.max(s1))),
            panels: vec![panel],
        }
    }

    /// The SVG document.
    pub fn render(&self) -> String {
        render_svg(&self.figure())
    }
}
