//! `modes --campbell` and `simulate --waterfall` on shipped cases (issue 25 items 1, 2): the
//! interference points listed against an independent count from the modes table, valid
//! report-ready SVG (every text box apart and on the canvas), the channel choice and its
//! errors (exit 2, nothing written).

use crate::cli_common::{csv_table, num, Work};
use crate::text_boxes::assert_text_apart;

fn class_count(svg: &str, class: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    let n = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .count();
    n
}

/// The rows of the stdout table headed by the line starting with `head`.
fn table<'a>(out: &'a str, head: &str) -> Vec<Vec<&'a str>> {
    out.lines()
        .skip_while(|l| !l.starts_with(head))
        .skip(2)
        .take_while(|l| l.starts_with(' '))
        .map(|l| l.split_whitespace().collect())
        .collect()
}

#[test]
fn campbell_of_the_paper_machine_lists_every_mode_near_the_operating_speeds() {
    let w = Work::new();
    let out = w.ok(&[
        "modes",
        "cases/paper_machine.toml",
        "-o",
        "pm.modes.csv",
        "--campbell",
        "pm.campbell.svg",
    ]);
    // independent: every mode f with |f/s − 1| ≤ 0.1 for some s of the 53 Hz hold or of the
    // band 48–51.25 Hz (order 1, the only order), by a fine scan of the speeds
    let (_, rows) = csv_table(&w.read("pm.modes.csv"));
    let mut want = Vec::new();
    for (lo, hi) in [(53.0, 53.0), (48.0, 51.25)] {
        for r in &rows {
            let f = num(&r[1]);
            let hit = (0..=20_000).any(|j| {
                let s: f64 = lo + (hi - lo) * f64::from(j) / 20_000.0;
                (f / s - 1.0).abs() <= 0.1
            });
            if hit {
                want.push((r[0].clone(), lo));
            }
        }
    }
    let got: Vec<(String, f64)> = table(&out, "interference points")
        .iter()
        .map(|r| {
            let lo = if r[6] == "the" { 53.0 } else { 48.0 };
            (r[0].to_string(), lo)
        })
        .collect();
    assert_eq!(got, want, "{out}");
    assert_eq!(got.len(), 8, "modes 7–10 at the hold and in the band");
    // passages on the 46 → 53 Hz run-up: the modes between, at t = 30 (f − 46)/7 s
    let passages = table(&out, "passages");
    let between: Vec<&Vec<String>> = rows
        .iter()
        .filter(|r| (46.0..=53.0).contains(&num(&r[1])))
        .collect();
    assert_eq!(passages.len(), between.len(), "{out}");
    for (p, r) in passages.iter().zip(&between) {
        let t = 30.0 * (num(&r[1]) - 46.0) / 7.0;
        assert!((num(p[5]) - t).abs() < 1e-3 * t, "{p:?} vs {t}");
    }
    let svg = w.read("pm.campbell.svg");
    assert_text_apart(&svg);
    assert_eq!(class_count(&svg, "mode"), rows.len());
    assert_eq!(class_count(&svg, "order"), 1);
    assert_eq!(class_count(&svg, "interference"), 8);
    assert!(out.contains("Campbell diagram -> pm.campbell.svg"));
}

#[test]
fn a_short_start_up_writes_a_waterfall_and_a_second_order_gets_its_own_line_and_cut() {
    let w = Work::new();
    let startup = w.read("cases/paper_machine_startup.toml");
    w.write(
        "two_orders.toml",
        &format!("{startup}\n[[force]]\nname = \"magnetic\"\nkind = \"harmonic\"\nat = [0.0, 0.0, 0.0]\ndirection = \"x\"\namplitude = 5.0\norder = 2\n"),
    );
    let out = w.ok(&[
        "simulate",
        "two_orders.toml",
        "--quiet",
        "--duration",
        "6",
        "-o",
        "run.h5",
        "--waterfall",
        "run.wf.svg",
    ]);
    assert!(out.contains("waterfall -> run.wf.svg"), "{out}");
    let svg = w.read("run.wf.svg");
    let boxes = assert_text_apart(&svg);
    assert_eq!(class_count(&svg, "order"), 2);
    assert_eq!(class_count(&svg, "cut"), 2);
    assert!(boxes.iter().any(|b| b
        .text
        .starts_with("observe/paw1/acceleration/x: Hann windows of 1 s")));
    // the Campbell diagram of the same case draws both order lines
    let out = w.ok(&[
        "modes",
        "two_orders.toml",
        "-o",
        "m.csv",
        "--campbell",
        "m.svg",
    ]);
    assert!(out.contains("passages"), "{out}");
    assert_eq!(class_count(&w.read("m.svg"), "order"), 2);
}

#[test]
fn the_waterfall_channel_is_a_trace_path_and_a_wrong_one_writes_nothing() {
    let w = Work::new();
    let err = w.fails(
        &[
            "simulate",
            "cases/paper_machine_startup.toml",
            "--quiet",
            "--duration",
            "2",
            "-o",
            "bad.h5",
            "--waterfall",
            "bad.svg",
            "--waterfall-channel",
            "observe/paw9/acceleration/x",
        ],
        2,
    );
    assert!(
        err.contains("no trace channel `observe/paw9/acceleration/x`"),
        "{err}"
    );
    assert!(
        err.contains("observe/paw3/acceleration/y"),
        "the valid paths are listed: {err}"
    );
    assert!(!w.path("bad.h5").exists() && !w.path("bad.svg").exists());
    assert!(
        w.listing(".").iter().all(|f| !f.starts_with("bad")),
        "{:?}",
        w.listing(".")
    );
    // a wrong extension is refused the same way
    w.fails(
        &[
            "simulate",
            "cases/paper_machine_startup.toml",
            "--quiet",
            "--duration",
            "2",
            "-o",
            "bad.h5",
            "--waterfall",
            "bad.png",
        ],
        2,
    );
    // another channel, with a leading slash: the velocity of the second point along y
    w.ok(&[
        "simulate",
        "cases/paper_machine_startup.toml",
        "--quiet",
        "--duration",
        "2",
        "-o",
        "good.h5",
        "--waterfall",
        "good.svg",
        "--waterfall-channel",
        "/observe/paw3/velocity/y",
    ]);
    let svg = w.read("good.svg");
    assert_text_apart(&svg);
    assert!(
        svg.contains("observe/paw3/velocity/y: Hann windows of 0.5 s"),
        "a quarter of the 2 s run"
    );
    assert!(svg.contains("dB re 1 m s-1 (peak)"));
}
