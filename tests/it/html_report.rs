//! `simulate --report FILE.html` (issue 25 item 5): the report's numbers equal the trace's
//! `/summary` (read back from the HDF5 file, not from the code that wrote them), its run-up
//! figure is the `--plot` SVG itself, the Campbell diagram and the waterfall are embedded, it is self-contained (no link out of the file, no script),
//! and a bad `--report` path is refused before any work. The same checks in a real headless
//! browser: `tests/report_check.py` (run by `.ci/run`); the interrupted run's marked partial
//! report: `output_safety::an_interrupted_simulate_keeps_the_earlier_plot_and_marks_its_partial_plot`.

use std::collections::BTreeMap;

use base64::Engine as _;
use hdf5::types::TypeDescriptor;

use crate::cli_common::{open_h5, str_attr, Work, EXIT_BAD_INPUT};

/// The `/summary` attributes as the text the report must carry in `data-value`.
fn summary_attrs(path: &std::path::Path) -> BTreeMap<String, String> {
    let f = open_h5(path);
    let g = f.group("summary").expect("/summary");
    let mut out = BTreeMap::new();
    for name in g.attr_names().expect("names") {
        let a = g.attr(&name).expect("attr");
        let desc = a.dtype().and_then(|t| t.to_descriptor()).expect("dtype");
        let text = match desc {
            TypeDescriptor::Float(_) => {
                let x: f64 = a.read_scalar().expect("f64");
                if x.is_nan() {
                    "NaN".to_string()
                } else {
                    format!("{x:?}")
                }
            }
            TypeDescriptor::Unsigned(_) => a.read_scalar::<u64>().expect("u64").to_string(),
            TypeDescriptor::Boolean => a.read_scalar::<bool>().expect("bool").to_string(),
            _ => str_attr(&g, &name),
        };
        out.insert(name, text);
    }
    out
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// The value of attribute `name` in the tag text `tag`.
fn tag_attr(tag: &str, name: &str) -> Option<String> {
    let pat = format!(" {name}=\"");
    let i = tag.find(&pat)? + pat.len();
    let j = tag[i..].find('"')?;
    Some(unescape(&tag[i..i + j]))
}

/// Every element with `data-key`: (key, data-value, data-digits, data-scale, shown text).
type Cell = (String, String, Option<usize>, f64, String);

fn cells(html: &str) -> Vec<Cell> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find(" data-key=\"") {
        let start = rest[..i].rfind('<').expect("a tag");
        let end = i + rest[i..].find('>').expect("tag end");
        let tag = &rest[start..end];
        let text_end = end + 1 + rest[end + 1..].find('<').expect("text end");
        let text = unescape(&rest[end + 1..text_end]);
        out.push((
            tag_attr(tag, "data-key").expect("key"),
            tag_attr(tag, "data-value").expect("value"),
            tag_attr(tag, "data-digits").map(|d| d.parse().expect("digits")),
            tag_attr(tag, "data-scale").map_or(1.0, |s| s.parse().expect("scale")),
            text,
        ));
        rest = &rest[text_end..];
    }
    out
}

#[test]
fn the_report_carries_the_summary_of_its_trace_and_the_run_up_plot() {
    let w = Work::new();
    let out = w.ok(&[
        "simulate",
        "cases/paper_machine_startup.toml",
        "--duration",
        "34",
        "-o",
        "s.h5",
        "--plot",
        "s.svg",
        "--report",
        "s.html",
        "--quiet",
    ]);
    assert!(out.contains("report -> s.html"), "{out}");
    let html = w.read("s.html");
    let summary = summary_attrs(&w.path("s.h5"));
    assert!(summary.len() > 100, "{}", summary.len());
    let cells = cells(&html);
    let mut seen = std::collections::BTreeSet::new();
    let mut shown_numbers = 0;
    for (key, value, digits, scale, text) in &cells {
        let expected = summary
            .get(key)
            .unwrap_or_else(|| panic!("{key}: in the report, not in /summary"));
        if expected.parse::<f64>().is_ok() && value != "NaN" {
            // the exact value: the same f64
            assert_eq!(
                value.parse::<f64>().expect("number"),
                expected.parse::<f64>().unwrap(),
                "{key}"
            );
        } else {
            assert_eq!(value, expected, "{key}");
        }
        if let Some(d) = digits {
            let x: f64 = expected.parse().expect("a number");
            assert_eq!(text, &format!("{:.*}", *d, x * scale), "{key} as shown");
            shown_numbers += 1;
        }
        seen.insert(key.clone());
    }
    for key in summary.keys() {
        assert!(seen.contains(key), "{key}: in /summary, not in the report");
    }
    assert!(shown_numbers > 50, "{shown_numbers} numbers in the tables");
    // the verdict is shown first
    let verdict = &summary["verdict"];
    assert!(verdict.starts_with("WITHIN THE LIMIT"), "{verdict}");
    let at = html.find("class=\"verdict\"").expect("the verdict box");
    assert!(at < html.find("id=\"orders\"").expect("the tables"));
    // the run-up figure is the --plot file itself
    let marker = "src=\"data:image/svg+xml;base64,";
    let i = html.find(marker).expect("an embedded figure") + marker.len();
    let j = i + html[i..].find('"').expect("end");
    let svg = base64::engine::general_purpose::STANDARD
        .decode(&html[i..j])
        .expect("base64");
    assert_eq!(String::from_utf8(svg).expect("utf-8"), w.read("s.svg"));
    assert!(html.contains(r#"<figure id="fig-runup">"#));
    // the Campbell diagram and the waterfall (issue 25 item 5), each a decodable SVG
    for id in ["campbell", "waterfall"] {
        let at = html
            .find(&format!(r#"<figure id="fig-{id}">"#))
            .unwrap_or_else(|| panic!("figure {id}"));
        let i = at + html[at..].find(marker).expect("its image") + marker.len();
        let j = i + html[i..].find('"').expect("end");
        let svg = base64::engine::general_purpose::STANDARD
            .decode(&html[i..j])
            .expect("base64");
        let svg = String::from_utf8(svg).expect("utf-8");
        roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{id}: {e}"));
        assert!(svg.contains("<svg"), "{id}");
    }
    // self-contained: no script, no link out of the file
    assert!(!html.contains("<script"), "no script");
    for attr in [" src=\"", " href=\""] {
        for (k, _) in html.match_indices(attr) {
            let rest = &html[k + attr.len()..];
            assert!(
                rest.starts_with("data:") || rest.starts_with('#'),
                "a link out of the file: {}",
                &rest[..rest.len().min(60)]
            );
        }
    }
    // the case as run and the provenance
    assert!(html.contains("run up from rest to its top speed"));
    assert!(html.contains(r#"data-attr="dt_s""#) && html.contains(r#"data-attr="command_line""#));
    assert!(html.contains(r#"<td class="prov" data-attr="complete">true</td>"#));
}

#[test]
fn a_bad_report_path_is_refused_before_any_work() {
    let w = Work::new();
    let e = w.fails(
        &[
            "simulate",
            "cases/sdof.toml",
            "--duration",
            "0.1",
            "-o",
            "s.h5",
            "--report",
            "s.pdf",
        ],
        EXIT_BAD_INPUT,
    );
    assert!(
        e.contains("--report s.pdf: unsupported file type \"pdf\"; valid: .html"),
        "{e}"
    );
    let e = w.fails(
        &[
            "simulate",
            "cases/sdof.toml",
            "--duration",
            "0.1",
            "-o",
            "s.h5",
            "--report",
            "r.incomplete.html",
        ],
        EXIT_BAD_INPUT,
    );
    assert!(e.contains("a name ending in .incomplete"), "{e}");
    assert_eq!(w.listing(""), ["cases"], "nothing written");
}
