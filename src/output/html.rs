//! The HTML report of a run (`simulate … --report FILE.html`): one self-contained file that a
//! browser opens with no network and no script, to send as the run's report.
//!
//! What it holds, top to bottom:
//! 1. the case title and, for a run that did not finish, a red `INCOMPLETE …` banner (the file
//!    is then written as `<stem>.incomplete.html`, like the plot);
//! 2. **the verdict** (the `/summary` attribute `verdict`, SPEC §7) in a box;
//! 3. **the criteria** (level reference, band, limit, zones, window, operating source,
//!    coverage) and **summary tables**: per load order the peak level, the band peak, the
//!    judged operating level with its speed and margin and the peak velocity, per observed
//!    point and axis; the overall levels with the judged zone; absorber strokes against their
//!    clearance (mm); foundation forces (N); the programme's segments. An axis whose level is
//!    round-off against the loudest axis of its table
//!    ([`crate::frequency::negligible::structurally_zero`]) reads `zero (not excited)`, as in
//!    the printed summary; its cells keep their values as data (`data-key`, `data-value`);
//! 4. **the figures** ([`Figure`]: the run-up plot, the Campbell diagram, the waterfall; each an
//!    SVG embedded as a `data:image/svg+xml;base64` image, so that the element ids of one
//!    figure can never clash with another's);
//! 5. the summary as printed by `simulate`, **every `/summary` attribute** (key and value),
//!    the **case file** as run and the **provenance** (the trace's root attributes: software,
//!    version, created_utc, command line, step, scheme, history …).
//!
//! **Numbers are checkable.** Every number or text taken from `/summary` sits in an element
//! with `data-key` (the attribute's name in `/summary`) and `data-value` (its exact value:
//! the shortest decimal that reads back to the same `f64`, `NaN` for a missing figure, the
//! string itself for text); a displayed number also has `data-digits` (decimals shown) and,
//! when shown in other units than stored, `data-scale` (displayed = value × scale, e.g. 1000
//! for strokes in mm). The report's tables are built from [`RunUpSummary::attrs`], the very
//! list `/summary` is written from, and `tests/report_check.py` reads them back in a real
//! browser against the trace's `/summary`.

use std::fmt::Write as _;

use base64::Engine as _;

use super::svg::xml_escape;
use super::AttrValue;
use crate::evaluation::summary::OverallSummary;
use crate::evaluation::RunUpSummary;

/// One figure of the report: an SVG document and its caption.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Figure {
    /// Element id of the figure (`runup`, `campbell`, `waterfall` …).
    pub id: String,
    /// The caption under it.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// Everything the report shows (module docs).
#[derive(Debug, Clone)]
pub struct RunReport<'a> {
    /// The case title.
    pub title: String,
    /// The state of a run that did not finish (`INCOMPLETE (run stopped at …)`); `None` when
    /// complete.
    pub banner: Option<String>,
    /// The run's summary (`/summary`).
    pub summary: &'a RunUpSummary,
    /// The summary as `simulate` prints it.
    pub printed_summary: String,
    /// The figures, in order.
    pub figures: Vec<Figure>,
    /// The case file's name as given.
    pub case_name: String,
    /// The case file as run.
    pub case_text: String,
    /// The trace's root attributes.
    pub provenance: Vec<(String, AttrValue)>,
}

/// The exact text of a value for `data-value`.
fn exact(v: &AttrValue) -> String {
    match v {
        AttrValue::Str(s) => s.clone(),
        AttrValue::F64(x) if x.is_nan() => "NaN".into(),
        AttrValue::F64(x) if x.is_infinite() => {
            if *x > 0.0 { "Infinity" } else { "-Infinity" }.into()
        }
        AttrValue::F64(x) => ryu::Buffer::new().format_finite(*x).to_owned(),
        AttrValue::U64(n) => n.to_string(),
        AttrValue::Bool(b) => b.to_string(),
    }
}

/// How one table cell shows a `/summary` attribute.
#[derive(Debug, Clone, Copy)]
struct Show {
    /// Decimals of a number.
    digits: usize,
    /// Displayed = value × scale.
    scale: f64,
}

const PLAIN: Show = Show {
    digits: 2,
    scale: 1.0,
};

impl RunReport<'_> {
    /// The HTML document.
    pub fn render(&self) -> String {
        let attrs = self.summary.attrs();
        let lookup = |key: &str| attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v);
        let cell = |key: &str, show: Show| -> String {
            match lookup(key) {
                None => "<td>–</td>".into(),
                Some(v) => {
                    let shown = match v {
                        AttrValue::F64(x) if x.is_finite() => {
                            format!("{:.*}", show.digits, x * show.scale)
                        }
                        AttrValue::F64(_) => "–".into(),
                        other => exact(other),
                    };
                    let numeric = matches!(v, AttrValue::F64(x) if x.is_finite());
                    let mut extra = String::new();
                    if numeric {
                        let _ = write!(extra, r#" data-digits="{}""#, show.digits);
                        if show.scale != 1.0 {
                            let _ = write!(extra, r#" data-scale="{}""#, show.scale);
                        }
                    }
                    format!(
                        r#"<td class="{}" data-key="{}" data-value="{}"{extra}>{}</td>"#,
                        if numeric { "num" } else { "text" },
                        xml_escape(key),
                        xml_escape(&exact(v)),
                        xml_escape(&shown)
                    )
                }
            }
        };
        // a cell of an axis that does not move (structurally zero): its value kept as data, the
        // text `text` instead of a round-off number
        let quiet = |key: &str, text: &str| -> String {
            match lookup(key) {
                None => "<td>–</td>".into(),
                Some(v) => format!(
                    r#"<td class="zero" data-key="{}" data-value="{}">{}</td>"#,
                    xml_escape(key),
                    xml_escape(&exact(v)),
                    xml_escape(text)
                ),
            }
        };
        let mut o = String::new();
        let _ = writeln!(o, "<!DOCTYPE html>");
        let _ = writeln!(o, r#"<html lang="en"><head><meta charset="utf-8">"#);
        let _ = writeln!(
            o,
            r#"<meta name="viewport" content="width=device-width, initial-scale=1">"#
        );
        let _ = writeln!(
            o,
            "<title>{} — rheodyn report</title>",
            xml_escape(&self.title)
        );
        let _ = writeln!(o, "<style>{STYLE}</style></head><body>");
        if let Some(b) = &self.banner {
            let _ = writeln!(o, r#"<p class="banner" id="banner">{}</p>"#, xml_escape(b));
        }
        let _ = writeln!(o, "<h1>{}</h1>", xml_escape(&self.title));
        let _ = writeln!(
            o,
            r#"<p class="meta">rheodyn run report of <code>{}</code>{}</p>"#,
            xml_escape(&self.case_name),
            self.provenance
                .iter()
                .find(|(k, _)| k == "created_utc")
                .map(|(_, v)| format!(", created {}", xml_escape(&exact(v))))
                .unwrap_or_default()
        );
        // the verdict
        let _ = writeln!(o, r#"<section id="verdict"><h2>Verdict</h2>"#);
        if let Some(v) = lookup("verdict") {
            let _ = writeln!(
                o,
                r#"<p class="verdict" data-key="verdict" data-value="{0}">{0}</p>"#,
                xml_escape(&exact(v))
            );
        }
        let _ = writeln!(o, "</section>");

        // criteria
        let _ = writeln!(o, r#"<section id="criteria"><h2>Criteria</h2><table>"#);
        for (label, key) in [
            ("level reference", "level_reference"),
            ("velocity", "velocity"),
            ("band from, Hz", "band_lo_hz"),
            ("band to, Hz", "band_hi_hz"),
            ("limit, dB", "limit_db"),
            ("passage limit, dB", "passage_limit_db"),
            ("velocity zones A/B, B/C, C/D, mm/s", "zones_mm_s"),
            ("tracking window, revolutions", "window_rev"),
            ("tracking windows", "windows"),
            ("operating level from", "operating_source"),
            ("settled from, s", "settled_from_s"),
            ("band covered, Hz", "covered_hz"),
            ("band not covered, Hz", "uncovered_hz"),
        ] {
            if lookup(key).is_some() {
                let _ = writeln!(
                    o,
                    "<tr><th>{}</th>{}</tr>",
                    xml_escape(label),
                    cell(key, PLAIN)
                );
            }
        }
        let _ = writeln!(o, "</table></section>");

        // per order (none without rotor loads: a shock or a fixed-frequency foundation motion)
        let tracked = !self.summary.orders.is_empty();
        if tracked {
            let level = self.summary.levels.describe();
            let _ = writeln!(o, r#"<section id="orders"><h2>Levels per order</h2>"#);
            let _ = writeln!(
                o,
                "<p>level = {}; velocity = tracked order velocity, mm/s RMS; speeds are rotor speeds</p>",
                xml_escape(&level)
            );
            let banded = self.summary.evaluation.band_hz.is_some();
            let limited = self.summary.evaluation.limit_db.is_some();
            for ord in &self.summary.orders {
                let _ = writeln!(
                    o,
                    r#"<table class="order" id="order{0}"><caption>order {0}</caption><tr><th>point.axis</th><th>peak, dB</th><th>at, Hz</th>{1}<th>operation, dB</th><th>at, Hz</th>{2}<th>peak velocity, mm/s</th></tr>"#,
                    ord.order,
                    if banded { "<th>band peak, dB</th>" } else { "" },
                    if limited { "<th>margin, dB</th>" } else { "" },
                );
                let not_excited = ord.not_excited();
                for (a, &zero) in ord.axes.iter().zip(&not_excited) {
                    let k = format!("order{}.{}", ord.order, a.name());
                    let mut row = format!("<tr><th>{}</th>", xml_escape(&a.name()));
                    if zero {
                        // as the printed summary: zero (not excited), not a round-off level
                        let mut keys = vec![
                            format!("{k}.peak_level_db"),
                            format!("{k}.peak_level_db_speed_hz"),
                        ];
                        if banded {
                            keys.push(format!("{k}.band_peak_level_db"));
                        }
                        keys.push(format!("{k}.operating_level_db"));
                        keys.push(format!("{k}.operating_level_db_speed_hz"));
                        if limited {
                            keys.push(format!("{k}.margin_db"));
                        }
                        keys.push(format!("{k}.peak_velocity_mm_s"));
                        for (i, key) in keys.iter().enumerate() {
                            row += &quiet(key, if i == 0 { "zero (not excited)" } else { "" });
                        }
                        let _ = writeln!(o, "{row}</tr>");
                        continue;
                    }
                    row += &cell(&format!("{k}.peak_level_db"), PLAIN);
                    row += &cell(&format!("{k}.peak_level_db_speed_hz"), PLAIN);
                    if banded {
                        row += &cell(&format!("{k}.band_peak_level_db"), PLAIN);
                    }
                    row += &cell(&format!("{k}.operating_level_db"), PLAIN);
                    row += &cell(&format!("{k}.operating_level_db_speed_hz"), PLAIN);
                    if limited {
                        row += &cell(&format!("{k}.margin_db"), PLAIN);
                    }
                    row += &cell(
                        &format!("{k}.peak_velocity_mm_s"),
                        Show {
                            digits: 3,
                            scale: 1.0,
                        },
                    );
                    let _ = writeln!(o, "{row}</tr>");
                }
                let _ = writeln!(o, "</table>");
            }
            let _ = writeln!(o, "</section>");
        }

        // overall levels and zones
        if tracked && !self.summary.overall.is_empty() {
            let _ = writeln!(
                o,
                r#"<section id="overall"><h2>Overall levels (every order) and zones</h2><table><tr><th>point.axis</th><th>operation velocity, mm/s RMS</th><th>at, Hz</th><th>operation level, dB</th><th>run's largest velocity, mm/s RMS</th><th>zone</th></tr>"#
            );
            let not_excited = OverallSummary::not_excited(&self.summary.overall);
            for (a, &zero) in self.summary.overall.iter().zip(&not_excited) {
                let k = a.name();
                if zero {
                    let keys = [
                        "overall_velocity_mm_s",
                        "overall_velocity_mm_s_speed_hz",
                        "overall_level_db",
                        "run_overall_velocity_mm_s",
                        "zone",
                    ];
                    let cells: String = keys
                        .iter()
                        .enumerate()
                        .map(|(i, f)| {
                            quiet(
                                &format!("{k}.{f}"),
                                if i == 0 { "zero (not excited)" } else { "" },
                            )
                        })
                        .collect();
                    let _ = writeln!(o, "<tr><th>{}</th>{cells}</tr>", xml_escape(&k));
                    continue;
                }
                let v3 = Show {
                    digits: 3,
                    scale: 1.0,
                };
                let _ = writeln!(
                    o,
                    "<tr><th>{}</th>{}{}{}{}{}</tr>",
                    xml_escape(&k),
                    cell(&format!("{k}.overall_velocity_mm_s"), v3),
                    cell(&format!("{k}.overall_velocity_mm_s_speed_hz"), PLAIN),
                    cell(&format!("{k}.overall_level_db"), PLAIN),
                    cell(&format!("{k}.run_overall_velocity_mm_s"), v3),
                    cell(&format!("{k}.zone"), PLAIN)
                );
            }
            let _ = writeln!(o, "</table></section>");
        }

        // strokes and foundation forces
        if !self.summary.strokes.is_empty() || !self.summary.foundation.is_empty() {
            let _ = writeln!(
                o,
                r#"<section id="extremes"><h2>Absorber strokes and foundation forces</h2>"#
            );
            let mm = Show {
                digits: 3,
                scale: 1000.0,
            };
            if !self.summary.strokes.is_empty() {
                let _ = writeln!(
                    o,
                    r#"<table id="strokes"><tr><th>stage</th><th>largest |stroke|, mm</th><th>at, Hz</th><th>clearance, mm</th><th>margin, mm</th></tr>"#
                );
                for e in &self.summary.strokes {
                    let k = &e.name;
                    let _ = writeln!(
                        o,
                        "<tr><th>{}</th>{}{}{}{}</tr>",
                        xml_escape(k),
                        cell(&format!("{k}.max_stroke_m"), mm),
                        cell(&format!("{k}.max_stroke_m_speed_hz"), PLAIN),
                        cell(&format!("{k}.clearance_m"), mm),
                        cell(&format!("{k}.stroke_margin_m"), mm)
                    );
                }
                let _ = writeln!(o, "</table>");
            }
            if !self.summary.foundation.is_empty() {
                let _ = writeln!(
                    o,
                    r#"<table id="foundation"><tr><th>foundation axis</th><th>largest |force|, N</th><th>at, Hz</th></tr>"#
                );
                for e in &self.summary.foundation {
                    let k = format!("foundation.{}", e.name);
                    let _ = writeln!(
                        o,
                        "<tr><th>{}</th>{}{}</tr>",
                        xml_escape(&e.name),
                        cell(
                            &format!("{k}.max_force_n"),
                            Show {
                                digits: 3,
                                scale: 1.0
                            }
                        ),
                        cell(&format!("{k}.max_force_n_speed_hz"), PLAIN)
                    );
                }
                let _ = writeln!(o, "</table>");
            }
            let _ = writeln!(o, "</section>");
        }

        // shock and deflection (a case with foundation motion or allowed deflections)
        if let Some(sh) = &self.summary.shock {
            let _ = writeln!(o, r#"<section id="shock"><h2>Shock and deflection</h2>"#);
            if sh.deflection_verdict().is_some() {
                let _ = writeln!(
                    o,
                    r#"<table id="deflection-verdict"><tr><th>deflection</th>{}</tr></table>"#,
                    cell("deflection_verdict", PLAIN)
                );
            }
            let mm = Show {
                digits: 3,
                scale: 1000.0,
            };
            let _ = writeln!(
                o,
                r#"<table id="shock-accelerations"><tr><th>point.axis</th><th>largest |absolute acceleration|, m/s²</th><th>at, s</th></tr>"#
            );
            for a in &sh.accelerations {
                let k = format!("shock.{}", a.name);
                let _ = writeln!(
                    o,
                    "<tr><th>{}</th>{}{}</tr>",
                    xml_escape(&a.name),
                    cell(
                        &format!("{k}.accel_max_m_s2"),
                        Show {
                            digits: 3,
                            scale: 1.0
                        }
                    ),
                    cell(
                        &format!("{k}.accel_t_s"),
                        Show {
                            digits: 4,
                            scale: 1.0
                        }
                    )
                );
            }
            let _ = writeln!(o, "</table>");
            let _ = writeln!(
                o,
                r#"<table id="deflections"><tr><th>support element</th><th>largest |deflection|, mm</th><th>at, s</th><th>allowed, mm</th><th>margin, mm</th></tr>"#
            );
            for d in &sh.deflections {
                let k = format!("deflection.{}", d.name);
                let _ = writeln!(
                    o,
                    "<tr><th>{}</th>{}{}{}{}</tr>",
                    xml_escape(&d.name),
                    cell(&format!("{k}.max_m"), mm),
                    cell(
                        &format!("{k}.t_s"),
                        Show {
                            digits: 4,
                            scale: 1.0
                        }
                    ),
                    cell(&format!("{k}.allowed_m"), mm),
                    cell(&format!("{k}.margin_m"), mm)
                );
            }
            let _ = writeln!(o, "</table>");
            if !sh.spectra.is_empty() {
                let _ = writeln!(
                    o,
                    r#"<table id="srs"><tr><th>point.axis</th><th>shock response spectrum maximum, m/s²</th><th>at, Hz</th></tr>"#
                );
                for (name, _) in &sh.spectra {
                    let k = format!("srs.{name}");
                    let _ = writeln!(
                        o,
                        "<tr><th>{}</th>{}{}</tr>",
                        xml_escape(name),
                        cell(
                            &format!("{k}.max_m_s2"),
                            Show {
                                digits: 3,
                                scale: 1.0
                            }
                        ),
                        cell(
                            &format!("{k}.at_hz"),
                            Show {
                                digits: 2,
                                scale: 1.0
                            }
                        )
                    );
                }
                let _ = writeln!(o, "</table>");
            }
            let _ = writeln!(o, "</section>");
        }

        // segments
        if !self.summary.segments.is_empty() {
            let _ = writeln!(
                o,
                r#"<section id="segments"><h2>The programme as run</h2><table><tr><th>segment</th><th>kind</th><th>from, s</th><th>to, s</th><th>speed from, Hz</th><th>speed to, Hz</th><th>windows</th><th>peak level, dB</th></tr>"#
            );
            for i in 0..self.summary.segments.len() {
                let k = format!("segment{i}");
                let _ = writeln!(
                    o,
                    "<tr><th>{}</th>{}{}{}{}{}{}{}</tr>",
                    i + 1,
                    cell(&format!("{k}.kind"), PLAIN),
                    cell(&format!("{k}.t_start_s"), PLAIN),
                    cell(&format!("{k}.t_end_s"), PLAIN),
                    cell(&format!("{k}.speed_start_hz"), PLAIN),
                    cell(&format!("{k}.speed_end_hz"), PLAIN),
                    cell(&format!("{k}.windows"), PLAIN),
                    cell(&format!("{k}.peak_level_db"), PLAIN)
                );
            }
            let _ = writeln!(o, "</table></section>");
        }

        // figures
        if !self.figures.is_empty() {
            let _ = writeln!(o, r#"<section id="figures"><h2>Figures</h2>"#);
            for (i, f) in self.figures.iter().enumerate() {
                let (w, h) = svg_size(&f.svg);
                let data = base64::engine::general_purpose::STANDARD.encode(f.svg.as_bytes());
                let _ = writeln!(
                    o,
                    r#"<figure id="fig-{id}"><img src="data:image/svg+xml;base64,{data}" width="{w}" height="{h}" alt="{cap}"><figcaption>Figure {n}. {cap}</figcaption></figure>"#,
                    id = xml_escape(&f.id),
                    cap = xml_escape(&f.caption),
                    n = i + 1
                );
            }
            let _ = writeln!(o, "</section>");
        }

        // the printed summary, every attribute, the case, the provenance
        let _ = writeln!(
            o,
            r#"<section id="printed"><h2>Summary as printed</h2><pre>{}</pre></section>"#,
            xml_escape(&self.printed_summary)
        );
        let _ = writeln!(
            o,
            r#"<section id="attributes"><h2>Every /summary attribute</h2><details><summary>{} attributes</summary><table>"#,
            attrs.len()
        );
        for (k, v) in &attrs {
            let _ = writeln!(
                o,
                r#"<tr><th>{0}</th><td class="all" data-key="{0}" data-value="{1}">{1}</td></tr>"#,
                xml_escape(k),
                xml_escape(&exact(v))
            );
        }
        let _ = writeln!(o, "</table></details></section>");
        let _ = writeln!(
            o,
            r#"<section id="case"><h2>Case file <code>{}</code></h2><pre>{}</pre></section>"#,
            xml_escape(&self.case_name),
            xml_escape(&self.case_text)
        );
        let _ = writeln!(o, r#"<section id="provenance"><h2>Provenance</h2><table>"#);
        for (k, v) in &self.provenance {
            let _ = writeln!(
                o,
                r#"<tr><th>{0}</th><td class="prov" data-attr="{0}">{1}</td></tr>"#,
                xml_escape(k),
                xml_escape(&exact(v))
            );
        }
        let _ = writeln!(o, "</table></section>\n</body></html>");
        o
    }
}

/// The `width` and `height` of an SVG document's root element (900 × 600 when absent).
fn svg_size(svg: &str) -> (f64, f64) {
    let root = svg.find("<svg").map_or("", |i| {
        &svg[i..svg[i..].find('>').map_or(svg.len(), |j| i + j)]
    });
    let get = |name: &str| {
        let pat = format!(" {name}=\"");
        root.find(&pat).and_then(|i| {
            let rest = &root[i + pat.len()..];
            rest[..rest.find('"')?]
                .trim_end_matches("px")
                .parse::<f64>()
                .ok()
        })
    };
    (
        get("width").unwrap_or(900.0),
        get("height").unwrap_or(600.0),
    )
}

const STYLE: &str = "body{font-family:Helvetica,Arial,sans-serif;max-width:1000px;margin:1.5em auto;padding:0 1em;color:#222}\
h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}\
.meta{color:#555}.banner{color:#fff;background:#c62828;font-weight:bold;padding:.5em .8em}\
.verdict{font-size:1.1em;font-weight:bold;background:#f3f6fa;border-left:5px solid #1f77b4;padding:.6em .8em}\
table{border-collapse:collapse;margin:.6em 0 1em}th,td{border:1px solid #ddd;padding:.25em .55em;text-align:left;vertical-align:top}\
td.num{text-align:right;font-variant-numeric:tabular-nums}caption{text-align:left;font-weight:bold;padding:.3em 0}\
figure{margin:1em 0}figure img{max-width:100%;height:auto;border:1px solid #eee}figcaption{color:#444;font-size:.95em}\
pre{background:#f7f7f7;padding:.6em;overflow-x:auto;font-size:.85em}td.all,td.prov{font-family:monospace;word-break:break-all}";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_values_read_back() {
        for x in [0.1, 1.0 / 3.0, -2.5e-300, 44.431_234_567_89] {
            let s = exact(&AttrValue::F64(x));
            assert_eq!(s.parse::<f64>().unwrap(), x);
        }
        assert_eq!(exact(&AttrValue::F64(f64::NAN)), "NaN");
        assert_eq!(exact(&AttrValue::U64(7)), "7");
    }

    #[test]
    fn svg_size_reads_the_root_element() {
        let svg = r#"<?xml version="1.0"?><svg xmlns="http://www.w3.org/2000/svg" width="900" height="655.5" viewBox="0 0 900 655.5"><rect width="3" height="4"/></svg>"#;
        assert_eq!(svg_size(svg), (900.0, 655.5));
        assert_eq!(svg_size("<p/>"), (900.0, 600.0));
    }
}
