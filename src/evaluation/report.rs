//! The run-up summary as an engineer reads it: a one-line verdict, the segments of the
//! programme (kind, time and speed span, windows, peak level and overall velocity), the
//! switch-on transient and the coverage of the band, a compact table per order (peak, the
//! judged operating level and its margin, velocities), the overall levels per point and axis
//! with the judged zone, the absorber strokes against their clearance and the foundation forces
//! ([`RunUpSummary::verdict`], the `Display` of [`RunUpSummary`]); and as the attributes of
//! `/summary` in HDF5 ([`RunUpSummary::attrs`]).
//!
//! An observed axis whose largest tracked acceleration is round-off
//! ([`crate::frequency::negligible::structurally_zero`] against the order's loudest axis) is
//! printed `zero (not excited)`, not as a level; so is one in the overall table whose largest
//! overall velocity is round-off against the loudest axis's.

use std::fmt;

use super::segments::OperatingSource;
use super::summary::{AxisSummary, Extreme, OrderSummary, OverallSummary, Peak, RunUpSummary};
use crate::frequency::negligible::structurally_zero;
use crate::output::AttrValue;

mod attrs;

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

    /// The one-line verdict: within the limit or not, by how much, and where — of steady
    /// operation only ([`super::segments`]); a band not run in full reads `NOT COVERED: …, so no
    /// pass` (never "within the limit") with the uncovered speeds and their steady-state maximum
    /// ([`super::coverage`]); then where the operating level comes from and the passage peak
    /// against `passage_limit_db`.
    pub fn verdict(&self) -> String {
        if let (true, Some(s)) = (self.orders.is_empty(), &self.shock) {
            return format!(
                "no verdict of levels (no rotor loads to track); deflection: {}",
                s.deflection_verdict()
                    .unwrap_or_else(|| "no support has a max_deflection_m to judge".into())
            );
        }
        if self.windows == 0 {
            return format!(
                "no verdict: {}{}",
                self.not_tracked(),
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
        let cov = self.coverage.as_ref().filter(|c| !c.complete());
        let scope = match cov {
            Some(c) if !c.covered.is_empty() => format!(
                "over the covered {} Hz of the band {}",
                c.covered_text(),
                self.scope().trim_start_matches("in the band ")
            ),
            _ => self.scope(),
        };
        // the error bar; UNDECIDED within it (issue 19 point 4, super::accuracy)
        let acc = self.accuracy.as_ref();
        let bar = acc
            .filter(|_| self.evaluation.limit_db.is_some())
            .and_then(|a| a.error_bar())
            .map(|b| format!(" {b}"))
            .unwrap_or_default();
        let undecided = acc.and_then(|a| a.state) == Some(super::accuracy::VerdictState::Undecided);
        let mut verdict = match (self.evaluation.limit_db, cov) {
            (Some(limit), _) if undecided => {
                let m = limit - p.value;
                format!(
                    "UNDECIDED {scope}: loudest {at}, {:.2} dB {} the {limit} dB limit{bar}: {}",
                    m.abs(),
                    if m >= 0.0 { "under" } else { "over" },
                    acc.map(|a| a.remedy()).unwrap_or_default()
                )
            }
            (Some(limit), Some(c)) if p.value <= limit => format!(
                "NOT COVERED: the band was not run in full (not run: {} Hz), so no pass; within the limit {scope}: loudest {at}, {:.2} dB under the {limit} dB limit{bar}",
                c.uncovered_text(),
                limit - p.value
            ),
            (Some(limit), _) if p.value <= limit => format!(
                "WITHIN THE LIMIT {scope}: loudest {at}, {:.2} dB under the {limit} dB limit{bar}",
                limit - p.value
            ),
            (Some(limit), _) => format!(
                "OVER THE LIMIT {scope}: loudest {at}, {:.2} dB over the {limit} dB limit{bar}",
                p.value - limit
            ),
            (None, _) => format!("loudest {scope}: {at} (no [evaluation] limit_db to judge against)"),
        };
        if let Some(c) = cov {
            if undecided || self.evaluation.limit_db.is_none_or(|l| p.value > l) {
                verdict += &format!("; not run: {} Hz", c.uncovered_text());
            }
            if let Some(m) = &c.steady_state_max {
                verdict += &format!(
                    "; steady state there (frequency domain, not simulated): up to {:.2} dB (order {} {} at {:.2} Hz)",
                    m.level_db, m.order, m.channel, m.speed_hz
                );
            }
        }
        verdict += &match self.operating {
            OperatingSource::Holds { settled_from_s: Some(ts) } => format!(
                "; operation judged from t = {ts:.2} s, settled"
            ),
            OperatingSource::Holds { settled_from_s: None } => String::new(),
            OperatingSource::Ramp => format!(
                "; operating level taken from the ramp's windows {}: no hold {}",
                if self.banded() { "in the band" } else { "over the run" },
                if self.banded() { "in the band" } else { "in the run" }
            ),
            OperatingSource::Unsettled { settle_s } => format!(
                "; not settled: the run ends before the settle time t = {settle_s:.2} s, so the level judged includes the switch-on transient"
            ),
        };
        verdict + &self.passage_text()
    }

    /// "not tracked: shorter than one window (8 revolutions = 1.33 s at 6 Hz)".
    pub fn not_tracked(&self) -> String {
        let w = self.evaluation.window_rev;
        let f = self.final_speed_hz;
        if f > 0.0 {
            format!(
                "not tracked: shorter than one window ({w} revolutions = {:.2} s at {} Hz)",
                f64::from(w) / f,
                super::coverage::short(f)
            )
        } else {
            format!(
                "not tracked: shorter than one window ({w} revolutions; the rotor ends at rest)"
            )
        }
    }

    /// The passage's transient peak (and its own limit), or empty.
    fn passage_text(&self) -> String {
        let Some((p, name)) = &self.passage else {
            return String::new();
        };
        let judged = match self.evaluation.passage_limit_db {
            Some(l) if p.value <= l => {
                format!(", within the {l} dB passage limit by {:.2} dB", l - p.value)
            }
            Some(l) => format!(", OVER the {l} dB passage limit by {:.2} dB", p.value - l),
            None => " (not judged: no passage_limit_db)".into(),
        };
        format!(
            "; passage peak {:.2} dB ({name} at {:.2} Hz, t = {:.2} s){judged}",
            p.value, p.speed_hz, p.t
        )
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
            .chain(self.shock.iter().flat_map(|s| s.warnings()))
            .collect()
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
    let not_excited = o.not_excited();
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
    write!(
        f,
        "  {:<w$} {:>19} {:>9} {:>19}",
        "point", "peak dB", "t s", "operation dB"
    )?;
    if s.evaluation.limit_db.is_some() {
        write!(f, " {:>9}", "margin")?;
    }
    writeln!(f, " {:>19} {:>19}", "peak vel", "operation vel")?;
    for (i, a) in o.axes.iter().enumerate() {
        let name = if a.vertical {
            format!("{} (v)", a.name())
        } else {
            a.name()
        };
        let zero = not_excited[i];
        if s.windows == 0 {
            writeln!(f, "  {name:<w$} {}", s.not_tracked())?;
            continue;
        }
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
        write!(f, " {:>19}", at(a.operating_level_db, 2))?;
        if s.evaluation.limit_db.is_some() {
            write!(f, " {margin:>9}")?;
        }
        writeln!(
            f,
            " {:>19} {:>19}",
            at(a.velocity_mm_s, 3),
            at(a.operating_velocity_mm_s, 3)
        )?;
    }
    Ok(())
}

fn segment_lines(f: &mut fmt::Formatter<'_>, s: &RunUpSummary) -> fmt::Result {
    writeln!(
        f,
        "segments (operation: holds{}; passage: ramps and boundaries):",
        if s.banded() { " in the band" } else { "" }
    )?;
    for g in &s.segments {
        let seg = &g.segment;
        write!(
            f,
            "  {:<10} t {:.2}-{:.2} s, {:.2}-{:.2} Hz, {} windows",
            seg.kind.name(),
            seg.t0,
            seg.t1,
            seg.f0,
            seg.f1,
            g.windows
        )?;
        if let Some((p, name)) = &g.peak_level_db {
            write!(
                f,
                "; peak {:.2} dB ({name} at {:.2} Hz, t = {:.2} s)",
                p.value, p.speed_hz, p.t
            )?;
        }
        if let Some((p, name)) = &g.peak_overall_mm_s {
            write!(f, "; overall {:.3} mm/s ({name})", p.value)?;
        }
        writeln!(f)?;
    }
    if let Some((p, name)) = &s.switch_on {
        let from = match s.operating {
            OperatingSource::Holds {
                settled_from_s: Some(t),
            } => format!("operation is judged from t = {t:.2} s, settled"),
            OperatingSource::Unsettled { settle_s } => {
                format!("the run ends before it settles (t = {settle_s:.2} s)")
            }
            _ => "operation is judged once settled".into(),
        };
        writeln!(
            f,
            "switch-on transient: {:.2} dB at t = {:.2} s ({name}), not judged: {from}",
            p.value, p.t
        )?;
    }
    if let Some(c) = &s.coverage {
        if c.complete() {
            writeln!(
                f,
                "coverage: the band {} Hz was run in full",
                super::coverage::ranges_text(&[c.band_hz])
            )?;
        } else {
            write!(
                f,
                "coverage: {}; not run: {} Hz",
                if c.covered.is_empty() {
                    "none of the band was run".to_string()
                } else {
                    format!("covered {} Hz", c.covered_text())
                },
                c.uncovered_text()
            )?;
            if let Some(m) = &c.steady_state_max {
                write!(
                    f,
                    "; steady state there (frequency domain, not simulated): max {:.2} dB (order {} {} at {:.2} Hz)",
                    m.level_db, m.order, m.channel, m.speed_hz
                )?;
            }
            writeln!(f)?;
        }
    }
    Ok(())
}

fn overall_table(f: &mut fmt::Formatter<'_>, s: &RunUpSummary) -> fmt::Result {
    if s.overall.is_empty() {
        return Ok(());
    }
    let range = match (s.evaluation.overall_range_hz, s.overall_range_hz) {
        (Some((lo, hi)), _) => format!("{lo}-{hi} Hz (overall_range_hz)"),
        _ => "ISO 20816 10-1000 Hz (2-1000 Hz below 10 Hz rotor speed)".into(),
    };
    writeln!(
        f,
        "overall (every order and the transient, {range}) of steady operation; the zones judge these:"
    )?;
    let w = s
        .overall
        .iter()
        .map(|a| a.name().len() + 4)
        .max()
        .unwrap_or(8)
        .max(8);
    writeln!(
        f,
        "  {:<w$} {:>21} {:>9} {:>19} {:>4} {:>21}",
        "point", "velocity mm/s RMS", "t s", "level dB", "zone", "run max mm/s"
    )?;
    // an axis the machine does not move (the lateral axis of a symmetric machine)
    let not_excited = OverallSummary::not_excited(&s.overall);
    for (i, a) in s.overall.iter().enumerate() {
        let name = if a.vertical {
            format!("{} (v)", a.name())
        } else {
            a.name()
        };
        if s.windows == 0 {
            writeln!(f, "  {name:<w$} {}", s.not_tracked())?;
            continue;
        }
        if not_excited[i] {
            writeln!(f, "  {name:<w$} zero (not excited)")?;
            continue;
        }
        writeln!(
            f,
            "  {name:<w$} {:>21} {:>9} {:>19} {:>4} {:>21}",
            at(a.velocity_mm_s, 3),
            a.velocity_mm_s
                .map_or_else(|| "-".into(), |p| format!("{:.2}", p.t)),
            at(a.level_db, 2),
            a.zone.map_or('-', |z| z),
            at(a.run_velocity_mm_s, 3)
        )?;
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
        if let (true, Some(s)) = (self.orders.is_empty(), &self.shock) {
            // no rotor loads (a shock or a fixed-frequency foundation motion): no order is
            // tracked, the shock and deflection summary is the answer
            writeln!(f, "verdict: {}", self.verdict())?;
            write!(f, "{s}")?;
            for w in self.warnings() {
                writeln!(f, "warning: {w}")?;
            }
            return Ok(());
        }
        writeln!(f, "verdict: {}", self.verdict())?;
        if let Some(w) = self.accuracy.as_ref().and_then(|a| a.windows_line()) {
            writeln!(f, "{w}")?; // issue 19 point 4
        }
        writeln!(
            f,
            "order tracking: {} windows of {} revolutions over {} steps; (v) = vertical axis",
            self.windows, self.evaluation.window_rev, self.steps
        )?;
        segment_lines(f, self)?;
        for o in &self.orders {
            order_table(f, self, o)?;
        }
        overall_table(f, self)?;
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
        if let Some(s) = &self.shock {
            write!(f, "{s}")?;
        }
        for w in self.warnings() {
            writeln!(f, "warning: {w}")?;
        }
        Ok(())
    }
}
