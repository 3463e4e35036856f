//! Report-ready layout of every plot kind (issue 25, item 3): each test renders one kind with
//! `rheodyn` and holds it to the checker of `svg_layout` (on the canvas, no overlaps, off the
//! data, units on every axis title), plus what the kind itself must show.

use crate::cli_common::Work;
use crate::svg_layout::*;
use crate::text_boxes::num;
/// Paths of panel `id`: (stroke colour, dashed).
fn panel_paths(doc: &roxmltree::Document<'_>, id: &str) -> Vec<(String, bool)> {
    doc.descendants()
        .find(|n| n.attribute("id") == Some(id))
        .unwrap_or_else(|| panic!("no {id}"))
        .descendants()
        .filter(|n| n.has_tag_name("path"))
        .map(|p| {
            (
                p.attribute("stroke").expect("stroke").to_owned(),
                p.attribute("stroke-dasharray").is_some(),
            )
        })
        .collect()
}

/// The data → pixel map of a panel's axis from its first and last tick labels (`class`
/// `xticks` with `x`, `yticks` with `y` less the 4 px baseline offset).
fn tick_scale(doc: &roxmltree::Document<'_>, panel: &str, class: &str) -> impl Fn(f64) -> f64 {
    let (coord, off) = if class == "xticks" {
        ("x", 0.0)
    } else {
        ("y", 4.0)
    };
    let ticks: Vec<(f64, f64)> = doc
        .descendants()
        .find(|n| n.attribute("id") == Some(panel))
        .expect("panel")
        .descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .flat_map(|g| g.descendants().filter(|n| n.has_tag_name("text")))
        .map(|t| {
            let v: f64 = t
                .text()
                .expect("tick")
                .replace('\u{2212}', "-")
                .parse()
                .expect("tick value");
            (v, num(t, coord) - off)
        })
        .collect();
    assert!(ticks.len() >= 3, "{class}: {ticks:?}");
    let (a, b) = (ticks[0], ticks[ticks.len() - 1]);
    move |v| a.1 + (v - a.0) / (b.0 - a.0) * (b.1 - a.1)
}

fn number_after(line: &str, key: &str) -> f64 {
    line.split(key)
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap_or_else(|| panic!("{key} in {line}"))
        .trim_end_matches(',')
        .parse()
        .unwrap_or_else(|e| panic!("{key} in {line}: {e}"))
}

#[test]
fn run_up_plot_of_a_real_run() {
    let w = Work::new();
    let (_, svg, l) = plot_of(
        &w,
        &[
            "simulate",
            "cases/paper_machine_startup.toml",
            "--quiet",
            "--duration",
            "32",
            "--plot",
            "s.svg",
            "-o",
            "s.h5",
        ],
        "s.svg",
    );
    assert_eq!(l.legends.len(), 2, "levels and strokes");
    assert!(l.has_text("limit 46 dB") && l.has_text("band 48–51.25 Hz"));
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let titles = axis_titles(&doc);
    for t in [
        "rotor speed, Hz",
        "x level, dB re 2.8e-4 m/s², peak acceleration",
        "stroke amplitude, mm",
        "time, s",
    ] {
        assert!(titles.iter().any(|x| x == t), "{t} in {titles:?}");
    }
}

#[test]
fn run_up_plot_with_a_long_title_and_banner() {
    use rheodyn::output::runup_plot::{render_run_up_svg, RunUpPlot, TrackedCurve};
    let tracked: Vec<(f64, f64)> = (0..=200)
        .map(|i| (i as f64 * 0.25, 20.0 + i as f64 * 0.1))
        .collect();
    let plot = RunUpPlot {
        title: "a very long case title that an engineer wrote to say everything about the machine, its foundation and the absorbers".repeat(2),
        banner: Some("INCOMPLETE (run stopped at t = 12.5 s: stopped by the user, the rest of the programme was not run)".into()),
        level_label: "x level, dB re 2.8e-4 m/s², peak acceleration".into(),
        vertical_axis: "x".into(),
        order: 1,
        points: vec![TrackedCurve {
            name: "paw1".into(),
            peak: tracked.last().copied(),
            tracked,
            ..TrackedCurve::default()
        }],
        band_hz: Some((48.0, 51.25)),
        limit_db: Some(30.0),
        ..RunUpPlot::default()
    };
    let l = check_layout(&render_run_up_svg(&plot));
    let title = l.of_class("title");
    assert_eq!(title.len(), 2, "wrapped: {title:?}");
    assert!(title[1].text.ends_with('…'), "cut: {title:?}");
}

#[test]
fn response_plot_pairs_bare_and_absorbers_and_marks_band_and_limit() {
    let w = Work::new();
    let (_, svg, l) = plot_of(
        &w,
        &[
            "response",
            "cases/paper_machine.toml",
            "-o",
            "r.csv",
            "--plot",
            "r.svg",
            "--bare",
        ],
        "r.svg",
    );
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    // two observed points, the x and z axes move (y is not excited)
    let panels: Vec<&str> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("panel"))
        .filter_map(|n| n.attribute("id"))
        .collect();
    assert_eq!(panels, ["panel0", "panel1"]);
    for id in &panels {
        let paths = panel_paths(&doc, id);
        let mut colours: Vec<&str> = paths.iter().map(|p| p.0.as_str()).collect();
        colours.sort_unstable();
        colours.dedup();
        assert_eq!(colours.len(), 2, "one colour per observed point: {paths:?}");
        for c in &colours {
            let styles: Vec<bool> = paths.iter().filter(|p| p.0 == *c).map(|p| p.1).collect();
            assert_eq!(styles.len(), 2, "{c}: {paths:?}");
            assert!(
                styles.contains(&true) && styles.contains(&false),
                "{c}: solid and dashed"
            );
        }
    }
    // the legend says it once; one legend for both panels
    let said = |t: &str| l.texts.iter().filter(|x| x.text == t).count();
    assert_eq!(said("solid: with absorbers"), 1);
    assert_eq!(said("dashed: bare (no absorbers)"), 1);
    assert_eq!(l.legends.len(), 1);
    // the band 48–51.25 Hz (order 1: excitation = rotor speed) and the 46 dB limit, where the
    // axes put them
    for id in &panels {
        let sx = tick_scale(&doc, id, "xticks");
        let sy = tick_scale(&doc, id, "yticks");
        let p = doc
            .descendants()
            .find(|n| n.attribute("id") == Some(*id))
            .expect("panel");
        let band = p
            .descendants()
            .find(|n| n.attribute("class") == Some("band"))
            .expect("band");
        assert!((num(band, "x") - sx(48.0)).abs() < 0.11);
        assert!((num(band, "x") + num(band, "width") - sx(51.25)).abs() < 0.2);
        let limit = p
            .descendants()
            .find(|n| n.attribute("class") == Some("limit"))
            .expect("limit");
        assert!((num(limit, "y1") - sy(46.0)).abs() < 0.11);
    }
    assert!(l.has_text("band 48–51.25 Hz") && l.has_text("limit 46 dB"));
    let labels: Vec<&str> = l
        .of_class("axis-label")
        .iter()
        .map(|t| t.text.as_str())
        .collect();
    assert!(labels.contains(&"excitation frequency, Hz"), "{labels:?}");
    assert!(
        labels.contains(&"x level, dB re 2.8e-4 m/s², peak acceleration"),
        "{labels:?}"
    );
}

#[test]
fn response_plot_without_bare_and_without_absorbers() {
    let w = Work::new();
    let (_, svg, l) = plot_of(
        &w,
        &[
            "response",
            "cases/paper_machine.toml",
            "-o",
            "r.csv",
            "--plot",
            "r.svg",
        ],
        "r.svg",
    );
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    assert!(
        panel_paths(&doc, "panel0").iter().all(|p| !p.1),
        "no dashed"
    );
    assert!(!l.has_text("dashed: bare (no absorbers)"));
    // a case without absorbers, bare asked for: the same curves, said so
    let (_, _, l) = plot_of(
        &w,
        &[
            "response",
            "cases/sdof.toml",
            "-o",
            "s.csv",
            "--plot",
            "s.svg",
            "--bare",
        ],
        "s.svg",
    );
    assert!(
        l.has_text("solid: the case (no absorbers)"),
        "{:?}",
        l.texts
    );
}

#[test]
fn response_band_of_order_k_is_k_times_the_speed_band() {
    use rheodyn::output::response_plot::{AxisResponse, PointResponse, ResponsePlot};
    let f: Vec<f64> = (0..=400).map(|i| 20.0 + i as f64 * 0.25).collect();
    let level = |f0: f64| {
        f.iter()
            .map(|&x| 60.0 - ((x - f0) / 3.0).powi(2).min(60.0))
            .collect()
    };
    let plot = ResponsePlot {
        title: "order 2 of a long-named machine on its foundation, with every absorber tuned to twice the speed — case 17".into(),
        levels: "dB re 1e-6 m/s^2, rms acceleration".into(),
        order: 2,
        frequencies_hz: f.clone(),
        axes: vec![AxisResponse {
            axis: "z".into(),
            points: vec![PointResponse {
                name: "bearing_housing_drive_end".into(),
                level_db: level(70.0),
                bare_db: Some(level(90.0)),
            }],
        }],
        band_hz: Some((48.0, 51.25)),
        limit_db: Some(50.0),
        has_absorbers: true,
    };
    let svg = plot.render();
    let l = check_layout(&svg);
    assert!(
        l.has_text("band 96–102.5 Hz = 2 × 48–51.25 Hz speed"),
        "{:?}",
        l.texts
    );
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let sx = tick_scale(&doc, "panel0", "xticks");
    let band = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("band"))
        .expect("band");
    assert!((num(band, "x") - sx(96.0)).abs() < 0.11);
    assert!((num(band, "x") + num(band, "width") - sx(102.5)).abs() < 0.2);
    assert!(l.has_text("z level, dB re 1e-6 m/s², rms acceleration"));
}

#[test]
fn tune_plot_marks_the_optimum_the_limit_and_the_searched_range() {
    let w = Work::new();
    let (out, svg, l) = plot_of(
        &w,
        &[
            "tune",
            "cases/paper_machine.toml",
            "--band",
            "48:51.25",
            "-o",
            "t.csv",
            "--plot",
            "t.svg",
        ],
        "t.svg",
    );
    let line = out
        .lines()
        .find(|l| l.starts_with("optimum:"))
        .expect("optimum line");
    let (hz, db) = (
        number_after(line, "optimum:"),
        number_after(line, "max level"),
    );
    let label = format!("optimum {hz:.2} Hz, {db:.2} dB");
    assert!(l.has_text(&label), "{label} in {:?}", l.texts);
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let (sx, sy) = (
        tick_scale(&doc, "panel0", "xticks"),
        tick_scale(&doc, "panel0", "yticks"),
    );
    let dot = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("optimum"))
        .expect("optimum dot");
    assert!((num(dot, "cx") - sx(hz)).abs() < 0.2, "x of the optimum");
    assert!((num(dot, "cy") - sy(db)).abs() < 0.2, "y of the optimum");
    let limit = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("limit"))
        .expect("limit line");
    assert!((num(limit, "y1") - sy(46.0)).abs() < 0.11);
    // the x axis is the searched range: its ends are the curve's ends
    let curve = out
        .lines()
        .find(|l| l.starts_with("curve:"))
        .expect("curve");
    let range = curve
        .split(" tunings ")
        .nth(1)
        .and_then(|s| s.split(" Hz").next())
        .expect("range");
    let (lo, hi) = range.split_once("..").expect("lo..hi");
    let (lo, hi): (f64, f64) = (lo.parse().expect("lo"), hi.parse().expect("hi"));
    let frame = l.data[0];
    assert!((sx(lo) - frame.x0).abs() < 0.5 && (sx(hi) - frame.x1).abs() < 0.5);
    assert!(l.has_text("limit 46 dB"));
}

#[test]
fn tune_plot_of_velocity_has_no_acceleration_limit() {
    let w = Work::new();
    let (_, _, l) = plot_of(
        &w,
        &[
            "tune",
            "cases/paper_machine.toml",
            "--band",
            "48:51.25",
            "--quantity",
            "velocity",
            "--mistune",
            "0.02",
            "-o",
            "t.csv",
            "--plot",
            "t.svg",
        ],
        "t.svg",
    );
    assert!(!l.has_text("limit 46 dB"));
    assert!(l
        .texts
        .iter()
        .any(|t| t.text.contains("dB re 1e-9 m/s, peak velocity")));
    assert!(l.texts.iter().any(|t| t.class == "robust-label"));
}

/// Hand-made documents with the defects of the response and tune plots before issue 25:
/// each must be refused.
#[test]
fn the_check_refuses_the_old_defects() {
    let head = r##"<svg xmlns="http://www.w3.org/2000/svg" width="900" height="400" font-size="12">
<clipPath id="c"><rect x="85" y="45" width="790" height="250"/></clipPath>
<rect x="85" y="45" width="790" height="250" fill="none" stroke="#333"/>"##;
    let cases = [
        // a title wider than the canvas, centred: clipped on both sides
        (
            r#"<text x="450" y="28" text-anchor="middle" font-size="16" font-weight="bold">rotor-converter on four paws, absorbers tuned to 50 Hz — dB re 2.8e-4 m/s^2, peak acceleration</text>"#,
            "canvas",
        ),
        // a rotated y label longer than the panel: off the canvas, over the title's line
        (
            r#"<text x="18" y="170" text-anchor="middle" font-size="13" transform="rotate(-90 18 170)">max level, dB re 2.8e-4 m/s^2, peak acceleration</text>"#,
            "canvas",
        ),
        // two texts on one another (a y label into a note)
        (
            r#"<text x="18" y="170" text-anchor="middle" font-size="13" transform="rotate(-90 18 170)">level, dB re 1 m/s², peak acceleration</text><text x="4" y="40">note</text>"#,
            "overlap",
        ),
        // a legend over the curves
        (
            r#"<g class="legend"><rect x="650" y="53" width="210" height="40" fill="white"/><text x="690" y="67">paw1 (with absorbers)</text></g>"#,
            "the plot area",
        ),
        // a title line reaching into the plot area
        (
            r#"<text class="title" x="450" y="52" text-anchor="middle" font-size="16">title</text>"#,
            "reaches into",
        ),
        // an axis without units
        (
            r#"<text x="18" y="170" text-anchor="middle" font-size="13" transform="rotate(-90 18 170)">level along x, dB</text>"#,
            "no units",
        ),
    ];
    for (body, what) in cases {
        let svg = format!("{head}{body}</svg>");
        let err = std::panic::catch_unwind(|| check_layout(&svg)).expect_err(what);
        let msg = err.downcast_ref::<String>().cloned().unwrap_or_default();
        assert!(msg.contains(what), "{what}: {msg}");
    }
    // and a clean one passes
    check_layout(&format!(
        r#"{head}<text x="480" y="28" text-anchor="middle" font-size="16">title</text></svg>"#
    ));
}

/// `PLOT_LAYOUT_FILES=a.svg:b.svg cargo test --release --test it -- --ignored plot_layout::files`:
/// the check on any plots (e.g. those of another branch).
#[test]
#[ignore = "on the files named by PLOT_LAYOUT_FILES"]
fn files() {
    let files = std::env::var("PLOT_LAYOUT_FILES").expect("PLOT_LAYOUT_FILES");
    let mut failed = Vec::new();
    for f in files.split(':').filter(|f| !f.is_empty()) {
        let svg = std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{f}: {e}"));
        if let Err(e) = std::panic::catch_unwind(|| check_layout(&svg)) {
            let msg = e.downcast_ref::<String>().cloned().unwrap_or_default();
            eprintln!("{f}: {msg}");
            failed.push(f.to_owned());
        } else {
            eprintln!("{f}: layout ok");
        }
    }
    assert!(failed.is_empty(), "layout refused: {failed:?}");
}

/// `response --input` and `--base` (issue 21): the FRF and transmissibility plots keep the
/// house layout, and bare vs with absorbers are paired by colour, the bare dashed.
#[test]
fn frf_and_transmissibility_plots_keep_the_layout() {
    let w = Work::new();
    for (flag, value) in [("--input", "paw1:x"), ("--base", "x")] {
        let (_, svg, _) = plot_of(
            &w,
            &[
                "response",
                "cases/paper_machine.toml",
                flag,
                value,
                "--from",
                "5",
                "--to",
                "60",
                "--points",
                "400",
                "-o",
                "t.csv",
                "--plot",
                "t.svg",
                "--bare",
            ],
            "t.svg",
        );
        let doc = roxmltree::Document::parse(&svg).expect("xml");
        let paths = panel_paths(&doc, "panel0");
        assert!(!paths.is_empty(), "{flag}: curves drawn");
        // every bare (dashed) curve has a solid one of the same colour
        for (colour, dashed) in &paths {
            if *dashed {
                assert!(
                    paths.iter().any(|(c, d)| c == colour && !d),
                    "{flag}: dashed {colour} has no solid partner"
                );
            }
        }
        assert!(
            paths.iter().any(|(_, d)| *d),
            "{flag}: the bare body is drawn"
        );
    }
}

/// The Campbell diagram and the waterfall (issue 25 items 1–2) in the same check.
#[test]
fn campbell_and_waterfall_keep_the_layout() {
    let w = Work::new();
    let (out, _, _) = plot_of(
        &w,
        &[
            "modes",
            "cases/paper_machine_startup.toml",
            "-o",
            "m.csv",
            "--campbell",
            "c.svg",
        ],
        "c.svg",
    );
    assert!(out.contains("Campbell diagram -> c.svg"), "{out}");
    let (out, _, _) = plot_of(
        &w,
        &[
            "simulate",
            "cases/paper_machine_startup.toml",
            "--duration",
            "6",
            "-o",
            "s.h5",
            "--waterfall",
            "wf.svg",
            "--quiet",
        ],
        "wf.svg",
    );
    assert!(out.contains("waterfall -> wf.svg"), "{out}");
}

/// The shock response spectrum plot (`output::srs_plot`) of spectra computed at every step of
/// a simulated switch-on (the paper machine's rotor started at 25 Hz from rest: the observed
/// points' accelerations) keeps the layout: log–log axes labelled at 1-2-5 values, m/s² on the left
/// and g on the right, one legend entry per spectrum. `SRS_PLOT_SVG=<file>` also writes it
/// there, to look at.
#[test]
fn shock_response_spectrum_plot_keeps_the_layout() {
    use rheodyn::evaluation::shock::{default_frequencies, ShockSpectrum, ShockSpectrumBuilder};
    use rheodyn::model::{Case, Model, Rotor};
    use rheodyn::output::srs_plot::ShockSpectrumPlot;
    use rheodyn::settings::{HistoryMethod, TimeSettings, TimeStep};
    use rheodyn::time::{channel_index, simulate_in_memory};
    let case = Case::load(std::path::Path::new("cases/paper_machine.toml")).expect("case");
    let model = Model::build(&case).expect("model");
    let dt = 1e-4;
    let settings = TimeSettings::new(
        TimeStep::new(dt).expect("dt"),
        0.6,
        HistoryMethod::Direct,
        1,
    )
    .expect("settings");
    let (channels, trace, _) =
        simulate_in_memory(&model, Rotor::Constant { speed_hz: 25.0 }, settings).expect("run");
    let time = trace.column(channel_index(&channels, "time").expect("time"));
    let mut spectra: Vec<(String, ShockSpectrum)> = Vec::new();
    for c in channels
        .iter()
        .filter(|c| c.path.starts_with("observe/") && c.path.contains("/acceleration/"))
    {
        let a = trace.column(channel_index(&channels, &c.path).expect("channel"));
        let mut b = ShockSpectrumBuilder::new(default_frequencies(dt), 0.05, dt).expect("srs");
        for (t, a) in time.iter().zip(&a) {
            b.push(*t, *a);
        }
        let label = c.path["observe/".len()..].replace("/acceleration/", ".");
        spectra.push((label, b.finish()));
    }
    assert!(spectra.len() >= 3, "{spectra:?}");
    let refs: Vec<(String, &ShockSpectrum)> = spectra.iter().map(|(l, s)| (l.clone(), s)).collect();
    let plot = ShockSpectrumPlot::new(case.title(), &refs);
    let svg = plot.render();
    if let Ok(p) = std::env::var("SRS_PLOT_SVG") {
        plot.write(std::path::Path::new(&p)).expect("write");
    }
    let layout = check_layout(&svg);
    let title: String = layout
        .of_class("title")
        .iter()
        .map(|t| t.text.clone())
        .collect();
    assert!(
        title.ends_with("shock response spectrum (maximax, ζ = 5 %)"),
        "{title}"
    );
    assert!(layout.has_text("natural frequency, Hz"));
    assert!(layout.has_text("peak absolute acceleration, m/s²"));
    assert!(layout.has_text("peak absolute acceleration, g"));
    for tick in ["10", "20", "50", "100", "200", "500", "1000"] {
        assert!(layout.has_text(tick), "x tick {tick}");
    }
    let doc = roxmltree::Document::parse(&svg).expect("xml");
    // the lateral (y) axis is not excited by the machine's load: its spectra are
    // round-off, left out and named in the note
    let zero: Vec<&str> = spectra
        .iter()
        .map(|(l, _)| l.as_str())
        .filter(|l| l.ends_with(".y"))
        .collect();
    assert_eq!(
        panel_paths(&doc, "panel0").len(),
        spectra.len() - zero.len()
    );
    let note: String = layout
        .of_class("subtitle")
        .iter()
        .map(|t| t.text.clone())
        .collect();
    assert!(
        note.contains(&format!("zero (round-off): {}", zero.join(", "))),
        "{note}"
    );
    for (l, _) in spectra.iter().filter(|(l, _)| !l.ends_with(".y")) {
        assert!(
            layout
                .texts
                .iter()
                .any(|t| t.role == Role::Legend && &t.text == l),
            "{l}"
        );
    }
    // the x axis is logarithmic: 10 → 100 as wide as 100 → 1000
    let x_of = |v: &str| {
        doc.descendants()
            .filter(|n| n.attribute("class") == Some("xticks"))
            .flat_map(|g| g.descendants().filter(|n| n.has_tag_name("text")))
            .find(|t| t.text() == Some(v))
            .map(|t| num(t, "x"))
            .unwrap_or_else(|| panic!("x tick {v}"))
    };
    let (a, b) = (x_of("100") - x_of("10"), x_of("1000") - x_of("100"));
    assert!(a > 100.0 && (a - b).abs() < 0.2, "{a} {b}");
}

/// The SRS plot of half-sine pulses at two dampings (each legend entry then states its ζ),
/// of one NaN spectrum, and of none: the layout holds, nothing panics.
#[test]
fn shock_response_spectrum_plot_of_pulses_and_of_nothing() {
    use rheodyn::evaluation::shock::{default_frequencies, ShockSpectrum};
    use rheodyn::output::srs_plot::ShockSpectrumPlot;
    let dt = 1e-5;
    let pulse: Vec<f64> = (0..8000)
        .map(|k| k as f64 * dt)
        .map(|t| {
            if t < 5e-3 {
                500.0 * (std::f64::consts::PI * t / 5e-3).sin()
            } else {
                0.0
            }
        })
        .collect();
    let f = default_frequencies(dt);
    let s0 = ShockSpectrum::of_samples(&pulse, dt, f.clone(), 0.0).expect("srs");
    let s5 = ShockSpectrum::of_samples(&pulse, dt, f.clone(), 0.05).expect("srs");
    let plot = ShockSpectrumPlot::new(
        "",
        &[
            ("half-sine 500 m/s², 5 ms".to_owned(), &s0),
            ("half-sine 500 m/s², 5 ms".to_owned(), &s5),
        ],
    );
    let svg = plot.render();
    if let Ok(p) = std::env::var("SRS_PULSE_PLOT_SVG") {
        plot.write(std::path::Path::new(&p)).expect("write");
    }
    let layout = check_layout(&svg);
    assert!(layout.has_text("Shock response spectrum (maximax)"));
    assert!(layout.has_text("half-sine 500 m/s², 5 ms (ζ = 0 %)"));
    assert!(layout.has_text("half-sine 500 m/s², 5 ms (ζ = 5 %)"));
    let nan = ShockSpectrum::of_samples(&[0.0, f64::NAN], dt, f, 0.05).expect("srs");
    for spectra in [vec![("nan".to_owned(), &nan)], vec![]] {
        let svg = ShockSpectrumPlot::new("t", &spectra).render();
        check_layout(&svg);
    }
}
