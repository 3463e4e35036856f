//! The `--plot` of `response --input` (FRFs per unit force, [`crate::frequency::frf`]): one
//! panel per force-free translation axis that responds, the accelerance magnitude of every
//! observed point along that axis in dB re 1 (m/s²)/N, `20 log10 |−ω² H|`, against
//! excitation frequency; with the bare body (no absorbers) overlaid, `… (bare)`, when given.
//! An axis whose accelerance is zero at every frequency (not a degree of freedom, or not
//! coupled to the input) is left out.

use super::svg::{Panel, Plot, Series};
use crate::channel::Quantity;
use crate::frequency::frf::FrfTable;
use crate::frequency::negligible::structurally_zero;
use crate::model::Model;

/// The FRF figure (module docs).
pub fn frf_plot(model: &Model, title: &str, table: &FrfTable, bare: Option<&FrfTable>) -> Plot {
    let db = |v: Vec<num_complex::Complex64>| -> Vec<f64> {
        v.iter()
            .map(|z| {
                let m = z.norm();
                if m > 0.0 {
                    20.0 * m.log10()
                } else {
                    f64::NEG_INFINITY
                }
            })
            .collect()
    };
    // the loudest accelerance anywhere: an axis at round-off of it is not excited
    let loudest = table
        .receptance
        .iter()
        .filter_map(|(p, a, _)| table.point(*p, *a, Quantity::Acceleration))
        .flat_map(|v| v.into_iter().map(|z| z.norm()))
        .filter(|m| m.is_finite())
        .fold(0.0, f64::max);
    let mut panels = Vec::new();
    for axis in crate::channel::Dof::TRANSLATIONS {
        let mut series = Vec::new();
        for (p, a, _) in table.receptance.iter().filter(|(_, a, _)| *a == axis) {
            let name = &model.observers()[*p].name;
            let with = if model.absorbers().is_empty() {
                ""
            } else {
                " (with absorbers)"
            };
            for (t, suffix) in [(Some(table), with), (bare, " (bare)")] {
                if let Some(v) = t.and_then(|t| t.point(*p, *a, Quantity::Acceleration)) {
                    let top = v
                        .iter()
                        .map(|z| z.norm())
                        .filter(|m| m.is_finite())
                        .fold(0.0, f64::max);
                    let y = db(v);
                    if !structurally_zero(top, loudest) {
                        series.push(Series {
                            label: format!("{name}{suffix}"),
                            x: table.frequencies.clone(),
                            y,
                        });
                    }
                }
            }
        }
        if !series.is_empty() {
            panels.push(Panel {
                y_label: format!("accelerance along {}, dB re 1 (m/s²)/N", axis.name()),
                series,
            });
        }
    }
    Plot {
        title: format!(
            "{title} — FRF, unit force at {}",
            table.input.name(model).replace(':', " along ")
        ),
        x_label: "excitation frequency, Hz".into(),
        panels,
    }
}
