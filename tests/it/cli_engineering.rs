//! The command line tells the engineering truth (issue 11): `check` lists the hereditary
//! natural frequencies and warns of interference, unrestrained coordinates, missing loads and
//! observed points, and shows datasheet fits; `tune` optimises only what the absorbers can
//! reach, says when the objective is flat, and finds a tuning robust to mistuning; `response`
//! does not present round-off as a level.

use crate::cli_common;

use cli_common::*;

const PAPER: &str = include_str!("../../cases/paper_machine.toml");
const UNREACHABLE: &str = include_str!("../cases/unreachable_side_load.toml");

/// `rheodyn tune CASE --band 48:51.25 EXTRA…`, which must succeed; its stdout.
fn tune(w: &Work, case: &str, extra: &[&str]) -> String {
    let mut args = vec!["tune", case, "--band", "48:51.25"];
    args.extend_from_slice(extra);
    w.ok(&args)
}

/// The paper machine without its absorbers.
fn bare_paper() -> String {
    let i = PAPER.find("[[absorber]]").unwrap();
    let j = PAPER.find("[[force]]").unwrap();
    format!("{}{}", &PAPER[..i], &PAPER[j..])
}

/// The rows of the hereditary table of `check`: (f_hz, damping ratio, participation).
fn hereditary_rows(out: &str) -> Vec<(f64, f64, String)> {
    let start = out
        .lines()
        .position(|l| l.starts_with("hereditary natural frequencies"))
        .unwrap_or_else(|| panic!("no hereditary table\n{out}"));
    out.lines()
        .skip(start + 2)
        .take_while(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit()))
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            (num(f[1]), num(f[3]), f[4..].join(" "))
        })
        .collect()
}

#[test]
fn check_lists_the_hereditary_vertical_mode_of_the_bare_machine() {
    let w = Work::new();
    w.write("bare.toml", &bare_paper());
    let out = w.ok(&["check", "bare.toml"]);
    let rows = hereditary_rows(&out);
    assert_eq!(rows.len(), 6, "{out}");
    // the paper's Omega_1 = 18.79 Hz, vertical (x), with its damping ratio
    let x = rows
        .iter()
        .find(|r| r.2.starts_with("x "))
        .unwrap_or_else(|| panic!("no x mode\n{out}"));
    assert!((x.0 - 18.79).abs() < 0.005, "{x:?}");
    assert!(x.1 > 1e-3 && x.1 < 1e-2, "{x:?}");
    assert!(
        out.contains("warnings: none") || !out.contains("interference"),
        "{out}"
    );
}

#[test]
fn check_warns_of_the_mode_inside_the_run_up() {
    let w = Work::new();
    let out = w.ok(&["check", "cases/paper_machine.toml"]);
    let line = out
        .lines()
        .find(|l| l.contains("interference: mode") && l.contains("at 52.865 Hz"))
        .unwrap_or_else(|| panic!("no warning of the 52.86 Hz mode\n{out}"));
    // judged where the machine operates: the hold at the top of the run-up and the band
    assert!(
        line.contains("the hold from t = 30 s at 53 Hz (-0.25 % from order × 53 Hz)"),
        "{line}"
    );
    assert!(line.contains("[evaluation] band_hz 48–51.25 Hz"), "{line}");
    // and passed on the run-up 46 → 53 Hz in 30 s at t = 30 (52.865 − 46) / 7 = 29.42 s
    let passed = out
        .lines()
        .find(|l| l.starts_with("passed on the run-up, order 1"))
        .unwrap_or_else(|| panic!("no passage line\n{out}"));
    assert!(passed.contains("52.865 Hz at t = 29.42"), "{passed}");
    // the loss factor and ratio of each material across the loads' speeds (46 → 53 Hz)
    assert!(
        out.contains("    at 46 Hz: loss factor 0.008919, dynamic-to-static ratio 1.08614"),
        "{out}"
    );
    assert!(out.contains("    at 53 Hz: loss factor"), "{out}");
}

#[test]
fn check_warns_of_what_is_missing_or_free() {
    let w = Work::new();
    // no lateral (y) stiffness anywhere: the body is free to translate along y
    let free = PAPER.replace(
        "stiffness = [1.2951e6, 6.0e5, 6.0e5]",
        "stiffness = [1.2951e6, 0.0, 6.0e5]",
    );
    w.write("free.toml", &free);
    let out = w.ok(&["check", "free.toml"]);
    assert!(
        out.lines()
            .any(|l| l.contains("has zero frequency: the body is not restrained in y")),
        "{out}"
    );
    // no loads, no observed points
    let i = PAPER.find("[[force]]").unwrap();
    let j = PAPER.find("[rotor]").unwrap();
    let k = PAPER.find("[[observe]]").unwrap();
    let l = PAPER.find("[response]").unwrap();
    let text = format!("{}{}{}", &PAPER[..i], &PAPER[j..k], &PAPER[l..]);
    w.write("quiet.toml", &text);
    let out = w.ok(&["check", "quiet.toml"]);
    assert!(
        out.contains("warning: no loads ([[force]] or [[base]])"),
        "{out}"
    );
    assert!(
        out.contains("warning: no observed points ([[observe]])"),
        "{out}"
    );
}

#[test]
fn check_shows_a_datasheet_fit_and_refuses_an_impossible_one() {
    let w = Work::new();
    // a datasheet from A = 0.05, α = 0.25, β = 0.5 (see case_errors_datasheet.rs)
    let fit = "fit = { hz = [10.0, 50.0, 100.0], loss_factor = [0.026074, 0.0171443, 0.014329], dynamic_to_static = [1.19934, 1.22428, 1.2323] }";
    w.write(
        "fit.toml",
        &PAPER.replace("A = 0.01\nalpha = 0.1\nbeta = 0.05", fit),
    );
    let out = w.ok(&["check", "fit.toml"]);
    let line = out
        .lines()
        .find(|l| l.contains("fitted to the datasheet (6 values): worst relative misfit"))
        .unwrap_or_else(|| panic!("{out}"));
    let pct = num(line
        .split("misfit ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap());
    assert!(pct < 0.01, "the data were rounded to 6 digits only: {line}");
    let mount = out
        .lines()
        .find(|l| l.contains("mount: rzhanitsyn-koltunov A = "))
        .unwrap();
    let a = num(mount
        .split("A = ")
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap());
    assert!((a / 0.05 - 1.0).abs() < 1e-3, "recovers A = 0.05: {mount}");
    let bad = "fit = { hz = [10.0, 50.0, 100.0], loss_factor = [0.5, 0.01, 0.5] }";
    w.write(
        "bad.toml",
        &PAPER.replace("A = 0.01\nalpha = 0.1\nbeta = 0.05", bad),
    );
    let err = w.fails(&["check", "bad.toml"], 2);
    assert!(
        err.contains("`materials.mount.fit`") && err.contains("reproduces the data to 5 %"),
        "{err}"
    );
    assert!(err.contains("misses loss_factor at"), "{err}");
}

#[test]
fn modes_names_absorber_modes_apart() {
    let w = Work::new();
    let out = w.ok(&["modes", "cases/paper_machine.toml", "-o", "m.csv"]);
    assert!(out.contains("m.shapes.csv"), "{out}");
    let (_, rows) = csv_table(&w.read("m.csv"));
    let absorber: Vec<&str> = rows
        .iter()
        .filter(|r| r[4].starts_with('A'))
        .map(|r| r[4].as_str())
        .collect();
    assert!(absorber.len() >= 3, "{absorber:?}");
    for (i, a) in absorber.iter().enumerate() {
        for b in &absorber[i + 1..] {
            assert_ne!(a, b);
        }
    }
    // the bare machine's vertical mode is all x
    assert!(rows.iter().any(|r| r[4].starts_with("x ")), "{rows:?}");
}

#[test]
fn tune_leaves_out_a_channel_the_absorbers_cannot_reach() {
    let w = Work::new();
    w.write("side.toml", UNREACHABLE);
    let both = tune(
        &w,
        "side.toml",
        &["--channel", "top.x,flank.y", "-o", "a.csv"],
    );
    assert!(
        both.contains("left out, the tuning cannot reach them (band maximum varies by < 0.1 dB over the search): flank.y"),
        "{both}"
    );
    let alone = tune(&w, "side.toml", &["--channel", "top.x", "-o", "b.csv"]);
    let optimum = |s: &str| {
        s.lines()
            .find(|l| l.starts_with("optimum: "))
            .unwrap_or_else(|| panic!("{s}"))
            .to_string()
    };
    assert_eq!(optimum(&both), optimum(&alone));
    // flank.y would hold the band maximum: a level far above top.x's
    let side = w.ok(&[
        "response",
        "side.toml",
        "--from",
        "48",
        "--to",
        "51.25",
        "--points",
        "5",
        "-o",
        "r.csv",
    ]);
    let max_of = |ch: &str| {
        let l = side
            .lines()
            .find(|l| l.trim_start().starts_with(ch))
            .unwrap();
        num(l.split("max ").nth(1).unwrap().split(' ').next().unwrap())
    };
    assert!(max_of("flank.y") > max_of("top.x") + 10.0, "{side}");
    // only the unreachable channel: no optimum is claimed
    let flat = tune(&w, "side.toml", &["--channel", "flank.y", "-o", "c.csv"]);
    assert!(flat.contains("no optimum: "), "{flat}");
    assert!(!flat.lines().any(|l| l.starts_with("optimum: ")), "{flat}");
}

#[test]
fn tune_mistune_is_no_worse_than_the_nominal_optimum() {
    let w = Work::new();
    let out = tune(
        &w,
        "cases/paper_machine.toml",
        &["--mistune", "0.02", "-o", "t.csv"],
    );
    // the SPEC §6 optimum line, then the robust one in the same form
    assert!(
        out.contains("optimum: 50.3452 Hz, max level 37.81 dB over 48:51.25"),
        "{out}"
    );
    let line = out
        .lines()
        .find(|l| l.contains("worst case over ±2 % common detuning"))
        .unwrap_or_else(|| panic!("{out}"));
    let worst: Vec<f64> = line
        .split(" dB worst")
        .filter_map(|s| s.rsplit(' ').next().filter(|x| is_number(x)).map(num))
        .collect();
    assert_eq!(worst.len(), 2, "{line}");
    let (robust, nominal) = (worst[0], worst[1]);
    assert!(robust <= nominal, "{line}");
    // the paper optimum sits at a cliff edge: −2 % detuning reaches 50.86 dB
    assert!((nominal - 50.86).abs() < 0.01, "{line}");
    assert!(robust < nominal - 5.0, "{line}");
}

#[test]
fn tune_quantity_and_channel_inputs() {
    let w = Work::new();
    let out = tune(
        &w,
        "cases/paper_machine.toml",
        &["--quantity", "velocity", "-o", "v.csv"],
    );
    assert!(
        out.contains("levels: dB re 1e-9 m/s, peak velocity"),
        "{out}"
    );
    assert!(
        out.contains("channels: paw1.x, paw3.x"),
        "the vertical axis by default\n{out}"
    );
    let err = w.fails(
        &[
            "tune",
            "cases/paper_machine.toml",
            "--band",
            "48:51.25",
            "--channel",
            "paw9.x",
        ],
        2,
    );
    assert!(err.contains("no observed point \"paw9\""), "{err}");
    let err = w.fails(
        &[
            "tune",
            "cases/paper_machine.toml",
            "--band",
            "48:51.25",
            "--quantity",
            "jerk",
        ],
        2,
    );
    assert!(
        err.contains("displacement, velocity or acceleration"),
        "{err}"
    );
}

#[test]
fn response_says_zero_for_channels_zero_by_symmetry() {
    let w = Work::new();
    let out = w.ok(&[
        "response",
        "cases/paper_machine.toml",
        "--points",
        "201",
        "-o",
        "r.csv",
    ]);
    assert!(
        out.contains("  paw1.y: zero (not excited / not a degree of freedom)"),
        "{out}"
    );
    assert!(!out.contains("-221"), "{out}");
    assert!(out.contains("  paw1.x: max 82."), "{out}");
}

/// The run-up summary's overall table says `zero (not excited)` for the lateral axis the
/// symmetric paper machine does not move (its level is round-off, about −218 dB), as the order
/// table does, and prints the levels of the axes that move; so do both tables of the HTML
/// report (which showed −195 dB and a margin of 265 dB there).
#[test]
fn simulate_overall_table_says_zero_for_an_axis_not_excited() {
    let w = Work::new();
    let out = w.ok(&[
        "simulate",
        "cases/paper_machine.toml",
        "--duration",
        "0.5",
        "-o",
        "s.csv",
        "--report",
        "s.html",
    ]);
    let table: Vec<&str> = out
        .lines()
        .skip_while(|l| !l.starts_with("overall ("))
        .skip(2)
        .take_while(|l| l.starts_with("  "))
        .collect();
    assert_eq!(table.len(), 6, "{out}");
    for l in &table {
        let name = l.split_whitespace().next().unwrap_or("");
        if name.ends_with(".y") {
            assert!(l.trim_end().ends_with("zero (not excited)"), "{l}");
        } else {
            assert!(l.contains(" @ ") && !l.contains("zero"), "{l}");
        }
    }
    // and the HTML report's tables: the row says so, its values stay in the cells' data
    let html = w.read("s.html");
    for table in ["order1", "overall"] {
        let at = html.find(&format!("id=\"{table}\"")).expect(table);
        for (axis, zero) in [("paw1.x", false), ("paw1.y", true), ("paw3.y", true)] {
            let from = html[at..]
                .find(&format!("<tr><th>{axis}</th>"))
                .unwrap_or_else(|| panic!("{table}: {axis}"));
            let row = &html[at + from..];
            let row = &row[..row.find("</tr>").expect("row end")];
            assert_eq!(
                row.contains(">zero (not excited)</td>"),
                zero,
                "{table}: {row}"
            );
            assert_eq!(row.contains("data-digits"), !zero, "{table}: {row}");
            assert!(row.contains("data-key=\""), "{table}: {row}");
        }
    }
}

#[test]
fn tune_vary_damping_is_no_worse_than_tuning_alone() {
    let w = Work::new();
    let out = tune(
        &w,
        "cases/paper_machine.toml",
        &["--vary", "damping", "-o", "d.csv"],
    );
    let nominal = out.lines().find(|l| l.starts_with("optimum: ")).unwrap();
    let nominal = num(nominal
        .split("max level ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap());
    let line = out
        .lines()
        .find(|l| l.starts_with("optimum with damping: "))
        .unwrap_or_else(|| panic!("{out}"));
    if let Some(level) = line.split("max level ").nth(1) {
        assert!(num(level.split(' ').next().unwrap()) <= nominal, "{out}");
    } else {
        assert!(
            line.contains("none better than the case's own damping"),
            "{line}"
        );
    }
    let err = w.fails(
        &[
            "tune",
            "cases/paper_machine.toml",
            "--band",
            "48:51.25",
            "--vary",
            "mass",
        ],
        2,
    );
    assert!(err.contains("damping"), "{err}");
}
