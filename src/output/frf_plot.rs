//! The `--plot` of `response --input` (FRFs per unit force, [`crate::frequency::frf`]) and of
//! `response --base` (unit foundation motion, [`crate::frequency::base_motion`]): one panel per
//! translation axis that responds, against excitation frequency, of every observed point
//! along that axis:
//! * `--input`: the accelerance magnitude in dB re 1 (m/s²)/N, `20 log10 |−ω² H|`;
//! * `--base`: the motion transmissibility in dB, `20 log10 |T|` (0 dB: the point moves as
//!   much as the foundation; below 0 dB: isolation).
//!
//! With the bare body (no absorbers) overlaid, `… (bare)`, when given. An axis whose values
//! are zero or round-off of the loudest at every frequency (not a degree of freedom, or not
//! coupled to the input) is left out.

use num_complex::Complex64;

use super::svg::{LineStyle, Panel, Plot, Series};
use crate::channel::{Dof, Quantity};
use crate::frequency::base_motion::BaseMotionTable;
use crate::frequency::frf::FrfTable;
use crate::frequency::negligible::structurally_zero;
use crate::model::Model;

/// One drawn curve: its axis, legend text, colour (the observed point's), whether it is the
/// bare body's (dashed), and its complex values.
type Curve = (Dof, String, usize, bool, Vec<Complex64>);

/// The panels of `curves` (module docs), `y_label` per axis.
fn panels(freqs: &[f64], curves: Vec<Curve>, y_label: impl Fn(Dof) -> String) -> Vec<Panel> {
    let top = |v: &[Complex64]| {
        v.iter()
            .map(|z| z.norm())
            .filter(|m| m.is_finite())
            .fold(0.0, f64::max)
    };
    let loudest = curves
        .iter()
        .map(|(_, _, _, _, v)| top(v))
        .fold(0.0, f64::max);
    let mut out = Vec::new();
    for axis in Dof::TRANSLATIONS {
        let series: Vec<Series> = curves
            .iter()
            .filter(|(a, _, _, _, v)| *a == axis && !structurally_zero(top(v), loudest))
            .map(|(_, label, colour, bare, v)| Series {
                label: label.clone(),
                colour: Some(*colour),
                style: if *bare {
                    LineStyle::Dashed
                } else {
                    LineStyle::Solid
                },
                x: freqs.to_vec(),
                y: v.iter()
                    .map(|z| {
                        let m = z.norm();
                        if m > 0.0 {
                            20.0 * m.log10()
                        } else {
                            f64::NEG_INFINITY
                        }
                    })
                    .collect(),
            })
            .collect();
        if !series.is_empty() {
            out.push(Panel {
                y_label: y_label(axis),
                series,
                ..Panel::default()
            });
        }
    }
    out
}

/// "(with absorbers)" for a model with absorbers.
fn with(model: &Model) -> &'static str {
    if model.absorbers().is_empty() {
        ""
    } else {
        " (with absorbers)"
    }
}

/// The FRF figure (module docs).
pub fn frf_plot(model: &Model, title: &str, table: &FrfTable, bare: Option<&FrfTable>) -> Plot {
    let mut curves = Vec::new();
    for (p, a, _) in &table.receptance {
        let name = &model.observers()[*p].name;
        for (t, suffix) in [(Some(table), with(model)), (bare, " (bare)")] {
            if let Some(v) = t.and_then(|t| t.point(*p, *a, Quantity::Acceleration)) {
                curves.push((*a, format!("{name}{suffix}"), *p, suffix == " (bare)", v));
            }
        }
    }
    Plot {
        title: format!(
            "{title} — FRF, unit force at {}",
            table.input.name(model).replace(':', " along ")
        ),
        x_label: "excitation frequency, Hz".into(),
        panels: panels(&table.frequencies, curves, |axis| {
            format!("accelerance along {}, dB re 1 (m/s²)/N", axis.name())
        }),
        ..Plot::default()
    }
}

/// The motion-transmissibility figure (module docs).
pub fn transmissibility_plot(
    model: &Model,
    title: &str,
    table: &BaseMotionTable,
    bare: Option<&BaseMotionTable>,
) -> Plot {
    let mut curves = Vec::new();
    for (t, suffix) in [(Some(table), with(model)), (bare, " (bare)")] {
        for (p, a, v) in t.map_or(&[][..], |t| &t.transmissibility[..]) {
            let name = &model.observers()[*p].name;
            curves.push((
                *a,
                format!("{name}{suffix}"),
                *p,
                suffix == " (bare)",
                v.clone(),
            ));
        }
    }
    let input = table.input.dof;
    let unit = if input.is_rotation() { "m/rad" } else { "m/m" };
    Plot {
        title: format!(
            "{title} — motion transmissibility, foundation moving along {}",
            input.name()
        ),
        x_label: "excitation frequency, Hz".into(),
        panels: panels(&table.frequencies, curves, |axis| {
            format!("transmissibility along {}, dB re 1 {unit}", axis.name())
        }),
        ..Plot::default()
    }
}
