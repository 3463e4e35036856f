//! The run-up summary as an engineer reads it: a one-line verdict, then a compact table per
//! order, the absorber strokes against their clearance and the foundation forces
//! ([`RunUpSummary::verdict`], the `Display` of [`RunUpSummary`]); and as the attributes of
//! `/summary` in HDF5 ([`RunUpSummary::attrs`]).
//!
//! An observed axis whose largest tracked acceleration is round-off
//! ([`crate::frequency::negligible::structurally_zero`] against the order's loudest axis) is
//! printed `zero (not excited)`, not as a level.

use std::fmt;

use super::summary::{AxisSummary, Extreme, OrderSummary, Peak, RunUpSummary};
use crate::frequency::negligible::structurally_zero;
use crate::output::AttrValue;

impl RunUpSummary {
    /// Whether levels are judged inside a band.
    fn banded(&self) -> bool {
        self.evaluation.band_hz.is_some()
    }

    /// Where levels are judged, in words.
    pub fn scope(&self) -> String {
        match self.evaluation.band_hz {
            Some((lo, hi)) => format!("in the band {lo}-{hi} Hz"),
            None => "over the whole run".into(),
        }
    }

    /// The loudest judged level over every order, point and axis: (order, axis, peak).
    pub fn loudest(&self) -> Option<(u32, &AxisSummary, Peak)> {
        let banded = self.banded();
        self.orders
            .iter()
            .flat_map(|o| {
                o.axes
                    .iter()
                    .filter_map(move |a| a.judged_level(banded).map(|p| (o.order, a, p)))
            })
            .max_by(|x, y| x.2.value.total_cmp(&y.2.value))
    }

    /// The one-line verdict: within the limit or not, by how much, and where.
    pub fn verdict(&self) -> String {
        if self.windows == 0 {
            return format!(
                "no verdict: no tracking window (the rotor turned fewer than {} revolutions{})",
                self.evaluation.window_rev,
                if self.orders.is_empty() {
                    "; or the case has no loads"
                } else {
                    ""
                }
            );
        }
        let Some((order, a, p)) = self.loudest() else {
            return format!("no verdict: no tracking window {}", self.scope());
        };
        let which = if self.orders.len() > 1 {
            format!("order {order} ")
        } else {
            String::new()
        };
        let at = format!(
            "{which}{} {:.2} dB at {:.2} Hz (t = {:.2} s)",
            a.name(),
            p.value,
            p.speed_hz,
            p.t
        );
        // with a band, say so when the run goes over the limit outside it (a passage
        // through a resonance on the way up)
        let outside = match (self.evaluation.band_hz, self.evaluation.limit_db) {
            (Some(_), Some(limit)) => self
                .orders
                .iter()
                .flat_map(|o| o.axes.iter())
                .filter_map(|a| a.level_db.map(|p| (a, p)))
                .max_by(|x, y| x.1.value.total_cmp(&y.1.value))
                .filter(|(_, q)| q.value > limit)
                .map(|(a, q)| {
                    format!(
                        "; outside the band the level reaches {:.2} dB ({} at {:.2} Hz, t = {:.2} s)",
                        q.value,
                        a.name(),
                        q.speed_hz,
                        q.t
                    )
                })
                .unwrap_or_default(),
            _ => String::new(),
        };
        // the error bar; UNDECIDED within it (issue 19 point 4, super::accuracy)
        let acc = self.accuracy.as_ref();
        let bar = acc
            .filter(|_| self.evaluation.limit_db.is_some())
            .and_then(|a| a.error_bar())
            .map(|b| format!(" {b}"))
            .unwrap_or_default();
        if let (Some(a), Some(limit)) = (acc, self.evaluation.limit_db) {
            if a.state == Some(super::accuracy::VerdictState::Undecided) {
                let m = limit - p.value;
                return format!(
                    "UNDECIDED {}: loudest {at}, {:.2} dB {} the {limit} dB limit{bar}: {}",
                    self.scope(),
                    m.abs(),
                    if m >= 0.0 { "under" } else { "over" },
                    a.remedy()
                ) + &outside;
            }
        }
        let verdict = match self.evaluation.limit_db {
            Some(limit) if p.value <= limit => format!(
                "WITHIN THE LIMIT {}: loudest {at}, {:.2} dB under the {limit} dB limit",
                self.scope(),
                limit - p.value
            ),
            Some(limit) => format!(
                "OVER THE LIMIT {}: loudest {at}, {:.2} dB over the {limit} dB limit",
                self.scope(),
                p.value - limit
            ),
            None => format!(
                "loudest {}: {at} (no [evaluation] limit_db to judge against)",
                self.scope()
            ),
        };
        verdict + &bar + &outside
    }

    /// Warning lines: every absorber stage whose largest stroke exceeds its clearance.
    pub fn warnings(&self) -> Vec<String> {
        self.strokes
            .iter()
            .filter_map(|s| {
                let m = s.margin_m()?;
                (m < 0.0).then(|| {
                    format!(
                        "absorber stage {}: stroke {:.4} mm exceeds its clearance {} mm by {:.4} mm at {:.2} Hz (t = {:.2} s): the end stops are hit",
                        s.name,
                        1e3 * s.max.map_or(f64::NAN, |p| p.value),
                        1e3 * s.clearance_m.unwrap_or(f64::NAN),
                        -1e3 * m,
                        s.max.map_or(f64::NAN, |p| p.speed_hz),
                        s.max.map_or(f64::NAN, |p| p.t),
                    )
                })
            })
            .collect()
    }

    /// The attributes of `/summary` (SPEC §7): `verdict`, the criteria, then per order, point
    /// and axis `order<k>.<point>.<axis>.<figure>`, per stage `<absorber>.<k>.<figure>`, per
    /// foundation axis `foundation.<axis>.<figure>`. Missing figures (no window) are NaN.
    pub fn attrs(&self) -> Vec<(String, AttrValue)> {
        let mut v: Vec<(String, AttrValue)> = vec![
            ("verdict".into(), self.verdict().into()),
            ("level_reference".into(), self.levels.describe().into()),
            (
                "velocity".into(),
                "tracked order velocity amplitude as RMS, mm/s".into(),
            ),
            (
                "window_rev".into(),
                AttrValue::U64(u64::from(self.evaluation.window_rev)),
            ),
            ("windows".into(), AttrValue::U64(self.windows)),
            (
                "orders".into(),
                self.orders
                    .iter()
                    .map(|o| o.order.to_string())
                    .collect::<Vec<_>>()
                    .join(",")
                    .into(),
            ),
            (
                "zones_mm_s".into(),
                format!("{:?}", self.evaluation.zones_mm_s).into(),
            ),
        ];
        if let Some((lo, hi)) = self.evaluation.band_hz {
            v.push(("band_lo_hz".into(), lo.into()));
            v.push(("band_hi_hz".into(), hi.into()));
        }
        if let Some(l) = self.evaluation.limit_db {
            v.push(("limit_db".into(), l.into()));
        }
        let peak = |v: &mut Vec<(String, AttrValue)>, key: String, p: Option<Peak>| {
            let p = p.unwrap_or(Peak {
                value: f64::NAN,
                speed_hz: f64::NAN,
                t: f64::NAN,
            });
            v.push((key.clone(), p.value.into()));
            v.push((format!("{key}_speed_hz"), p.speed_hz.into()));
            v.push((format!("{key}_time_s"), p.t.into()));
        };
        for o in &self.orders {
            for a in &o.axes {
                let k = format!("order{}.{}", o.order, a.name());
                peak(&mut v, format!("{k}.peak_level_db"), a.level_db);
                peak(&mut v, format!("{k}.peak_velocity_mm_s"), a.velocity_mm_s);
                if self.banded() {
                    peak(&mut v, format!("{k}.band_peak_level_db"), a.band_level_db);
                    peak(
                        &mut v,
                        format!("{k}.band_peak_velocity_mm_s"),
                        a.band_velocity_mm_s,
                    );
                }
                if let Some(m) = a.margin_db {
                    v.push((format!("{k}.margin_db"), m.into()));
                }
                if let Some(z) = a.zone {
                    v.push((format!("{k}.zone"), z.to_string().into()));
                }
            }
        }
        for (list, prefix, what) in [
            (&self.strokes, "", "stroke_m"),
            (&self.foundation, "foundation.", "force_n"),
        ] {
            for e in list {
                let k = format!("{prefix}{}", e.name);
                peak(&mut v, format!("{k}.max_{what}"), e.max);
                for (o, t) in self.orders.iter().zip(&e.tracked) {
                    peak(&mut v, format!("order{}.{k}.tracked_{what}", o.order), *t);
                }
                if let Some(c) = e.clearance_m {
                    v.push((format!("{k}.clearance_m"), c.into()));
                }
                if let Some(m) = e.margin_m() {
                    v.push((format!("{k}.stroke_margin_m"), m.into()));
                }
            }
        }
        if let Some(a) = &self.accuracy {
            v.extend(a.attrs(self)); // issue 19 point 4
        }
        v
    }
}

/// `12.34 @ 50.12 Hz` or `–`.
fn at(p: Option<Peak>, digits: usize) -> String {
    p.map_or_else(
        || "-".into(),
        |p| format!("{:.*} @ {:.2}", digits, p.value, p.speed_hz),
    )
}

fn order_table(f: &mut fmt::Formatter<'_>, s: &RunUpSummary, o: &OrderSummary) -> fmt::Result {
    let banded = s.banded();
    let loudest = o
        .axes
        .iter()
        .filter_map(|a| a.acceleration.map(|p| p.value))
        .fold(0.0, f64::max);
    writeln!(
        f,
        "order {}: level = {} ; velocity = mm/s RMS ; value @ rotor Hz",
        o.order,
        s.levels.describe()
    )?;
    let w = o
        .axes
        .iter()
        .map(|a| a.name().len() + 4)
        .max()
        .unwrap_or(8)
        .max(8);
    write!(f, "  {:<w$} {:>19} {:>9}", "point", "peak dB", "t s")?;
    if banded {
        write!(f, " {:>19} {:>9}", "in band dB", "margin")?;
    } else if s.evaluation.limit_db.is_some() {
        write!(f, " {:>9}", "margin")?;
    }
    write!(f, " {:>19}", "peak vel")?;
    if banded {
        write!(f, " {:>19}", "in band vel")?;
    }
    writeln!(f, " {:>4}", "zone")?;
    for a in &o.axes {
        let name = if a.vertical {
            format!("{} (v)", a.name())
        } else {
            a.name()
        };
        let zero = a
            .acceleration
            .is_none_or(|p| structurally_zero(p.value, loudest));
        if zero {
            writeln!(f, "  {name:<w$} zero (not excited)")?;
            continue;
        }
        let margin = a
            .margin_db
            .map_or_else(|| "-".into(), |m| format!("{m:+.2}"));
        write!(
            f,
            "  {name:<w$} {:>19} {:>9}",
            at(a.level_db, 2),
            a.level_db
                .map_or_else(|| "-".into(), |p| format!("{:.2}", p.t))
        )?;
        if banded {
            write!(f, " {:>19} {margin:>9}", at(a.band_level_db, 2))?;
        } else if s.evaluation.limit_db.is_some() {
            write!(f, " {margin:>9}")?;
        }
        write!(f, " {:>19}", at(a.velocity_mm_s, 3))?;
        if banded {
            write!(f, " {:>19}", at(a.band_velocity_mm_s, 3))?;
        }
        writeln!(f, " {:>4}", a.zone.map_or('-', |z| z))?;
    }
    Ok(())
}

fn extreme_line(
    f: &mut fmt::Formatter<'_>,
    s: &RunUpSummary,
    e: &Extreme,
    loudest: f64,
    scale: f64,
    unit: &str,
) -> fmt::Result {
    if e.max.is_none_or(|p| structurally_zero(p.value, loudest)) {
        return writeln!(f, "  {:<8} zero (not excited)", e.name);
    }
    write!(
        f,
        "  {:<8} max {}",
        e.name,
        e.max.map_or_else(
            || "-".into(),
            |p| format!(
                "{:.4} {unit} @ {:.2} Hz (t = {:.2} s)",
                scale * p.value,
                p.speed_hz,
                p.t
            )
        )
    )?;
    for (o, t) in s.orders.iter().zip(&e.tracked) {
        if let Some(p) = t {
            write!(
                f,
                "; order {} {:.4} {unit} @ {:.2} Hz",
                o.order,
                scale * p.value,
                p.speed_hz
            )?;
        }
    }
    if let (Some(c), Some(m)) = (e.clearance_m, e.margin_m()) {
        write!(
            f,
            "; clearance {} {unit}, margin {:.4} {unit}",
            scale * c,
            scale * m
        )?;
    }
    writeln!(f)
}

/// The largest `max` of a list.
fn largest(list: &[Extreme]) -> f64 {
    list.iter()
        .filter_map(|e| e.max.map(|p| p.value))
        .fold(0.0, f64::max)
}

impl fmt::Display for RunUpSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "verdict: {}", self.verdict())?;
        if let Some(w) = self.accuracy.as_ref().and_then(|a| a.windows_line()) {
            writeln!(f, "{w}")?; // issue 19 point 4
        }
        writeln!(
            f,
            "order tracking: {} windows of {} revolutions over {} steps; (v) = vertical axis",
            self.windows, self.evaluation.window_rev, self.steps
        )?;
        for o in &self.orders {
            order_table(f, self, o)?;
        }
        if !self.strokes.is_empty() {
            writeln!(
                f,
                "absorber strokes (largest |stroke| over every step; largest tracked amplitude):"
            )?;
            let loudest = largest(&self.strokes);
            for e in &self.strokes {
                extreme_line(f, self, e, loudest, 1e3, "mm")?;
            }
        }
        if !self.foundation.is_empty() {
            writeln!(
                f,
                "foundation force (largest |sum of support forces| over every step; largest tracked amplitude):"
            )?;
            let loudest = largest(&self.foundation);
            for e in &self.foundation {
                extreme_line(f, self, e, loudest, 1.0, "N")?;
            }
        }
        for w in self.warnings() {
            writeln!(f, "warning: {w}")?;
        }
        Ok(())
    }
}
