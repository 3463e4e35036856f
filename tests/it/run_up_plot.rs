//! `simulate --plot` on real runs (issue 19, point 5): the start-up case, a profile with a
//! hold and a coast-down, and a band whose loudest channel is horizontal. Every `<text>` box
//! of the written SVG is estimated from its attributes (the width model in
//! `src/output/runup_plot/text_boxes.rs`, 0.6 em per character, 0.65 em bold) and must
//! neither meet another nor leave the canvas.

use crate::cli_common::Work;
use crate::text_boxes::assert_text_apart;

fn plot(w: &Work, extra: &[&str], name: &str) -> (String, String) {
    let svg = format!("{name}.svg");
    let h5 = format!("{name}.h5");
    let mut args = vec!["simulate", "cases/paper_machine_startup.toml", "--quiet"];
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--plot", &svg, "-o", &h5]);
    let out = w.ok(&args);
    (out, w.read(&svg))
}

fn doc_texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(str::to_owned))
        .collect()
}

fn has_class(svg: &str, class: &str) -> bool {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    let found = doc
        .descendants()
        .any(|n| n.attribute("class") == Some(class));
    found
}

#[test]
fn start_up_plot_keeps_its_text_apart() {
    let w = Work::new();
    let (_, svg) = plot(&w, &[], "startup");
    assert_text_apart(&svg);
    // a run-up then a hold: no coast-down; the hold against time
    assert!(!has_class(&svg, "coast-down"));
    assert!(has_class(&svg, "hold"));
    let texts = doc_texts(&svg);
    assert!(texts.iter().any(|t| t == "x axis (vertical)"), "{texts:?}");
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("x axis during the hold at 51.25 Hz")),
        "{texts:?}"
    );
}

#[test]
fn hold_and_coast_down_are_told_apart() {
    let w = Work::new();
    let (_, svg) = plot(
        &w,
        &[
            "--set",
            "rotor.profile=[[0,0],[8,30],[11,30],[16,0]]",
            "--duration",
            "16",
        ],
        "profile",
    );
    assert_text_apart(&svg);
    assert!(has_class(&svg, "coast-down") && has_class(&svg, "hold"));
    let texts = doc_texts(&svg);
    assert!(
        texts.iter().any(|t| t == "coast-down (tracked)"),
        "{texts:?}"
    );
    assert!(
        texts.iter().any(|t| t.contains("during the hold at 30 Hz")),
        "{texts:?}"
    );
    // the hold panel's time axis spans the hold (8…11 s), not the run
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let holds = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("holds"))
        .expect("hold panel");
    let ticks: Vec<f64> = holds
        .descendants()
        .filter(|n| n.attribute("class") == Some("xticks"))
        .flat_map(|g| g.descendants().filter(|n| n.has_tag_name("text")))
        .map(|t| t.text().expect("tick").parse().expect("number"))
        .collect();
    let (lo, hi) = (ticks[0], ticks[ticks.len() - 1]);
    assert!(
        (7.0..=8.5).contains(&lo) && (10.9..=12.0).contains(&hi),
        "{ticks:?}"
    );
}

#[test]
fn the_verdicts_horizontal_loudest_axis_is_drawn() {
    let w = Work::new();
    let (out, svg) = plot(
        &w,
        &[
            "--set",
            "rotor.profile=[[0,0],[15,30]]",
            "--set",
            "evaluation.band_hz=[22,25]",
            "--duration",
            "15",
        ],
        "horizontal",
    );
    assert_text_apart(&svg);
    // the verdict names its loudest channel; the plot draws that channel's axis
    let verdict = out
        .lines()
        .find(|l| l.starts_with("verdict:"))
        .expect("verdict");
    let channel = verdict
        .split("loudest ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .expect("loudest channel");
    let axis = channel.rsplit('.').next().expect("axis");
    assert_ne!(
        axis, "x",
        "this case's loudest in 22-25 Hz is horizontal: {verdict}"
    );
    let texts = doc_texts(&svg);
    let heading = format!("{axis} axis: the verdict's loudest channel, {channel}");
    assert!(texts.contains(&heading), "{heading} in {texts:?}");
    assert!(has_class(&svg, "peak-label"));
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    assert!(doc
        .descendants()
        .any(|n| n.attribute("id") == Some("levels-loudest")));
}
