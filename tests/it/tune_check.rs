//! Issue 19, points 6 and 7: `tune` states what it found (the optimum at ±1 % and ±2 % common
//! detuning, the bare machine and the case's own tuning, with a warning when worse than no
//! absorbers) and `check` tells passing through a mode on a ramp (one line per order, with
//! the crossing times) from operating near one (a warning only at holds and in the band).
//!
//! References: the band maxima from `ResponsePlan` responses of re-parsed case texts (every
//! absorber's `tuned_hz` written into the text, the absorbers cut out of it) on a fine grid;
//! the crossing times from the closed form `t = f_n / (k r)` of a linear run-up from rest at
//! rate `r`.

use crate::cli_common;
use crate::common;

use cli_common::*;
use common::catalogue::case_from;
use rheodyn::plan::SENSITIVITY_DETUNINGS;
use rheodyn::plan::{ResponseOptions, ResponsePlan, TuneOptions, TunePlan};

const STARTUP: &str = include_str!("../../cases/paper_machine_startup.toml");
/// Every absorber of the start-up case is tuned by this line (all four at 50 Hz).
const TUNING_LINE: &str = "tuned_hz = [50.0]";
/// The run-up of the start-up case: 0 → 51.25 Hz in 30 s (Hz/s).
const RAMP_RATE: f64 = 51.25 / 30.0;
const BAND: (f64, f64) = (48.0, 51.25);

/// The start-up case with every absorber tuned to `hz` (written into the text).
fn tuned_text(hz: f64) -> String {
    assert_eq!(STARTUP.matches(TUNING_LINE).count(), 4);
    STARTUP.replace(TUNING_LINE, &format!("tuned_hz = [{hz:.15e}]"))
}

/// The start-up case with its absorbers cut out of the text.
fn bare_text() -> String {
    let i = STARTUP.find("[[absorber]]").expect("absorbers");
    let j = STARTUP.find("[[force]]").expect("forces");
    format!("{}{}", &STARTUP[..i], &STARTUP[j..])
}

/// The largest vertical (x) acceleration level of paw1 and paw3 over the band, on a grid of
/// step 0.5 mHz (6501 points). A resonance of damping ratio ζ ≥ 5e−4 near 50 Hz is 2ζf ≥
/// 0.05 Hz wide at half power; half a step off its peak the level is at most
/// 10 lg(1 + (2.5e−4 / (ζ f))²) ≈ 4e−4 dB lower: the grid maximum is within 1e−3 dB below the
/// true one.
fn grid_band_max(text: &str) -> f64 {
    let case = case_from("startup-variant.toml", text);
    let plan = ResponsePlan::new(
        &case,
        ResponseOptions {
            from_hz: Some(BAND.0),
            to_hz: Some(BAND.1),
            points: Some(6501),
            order: 1,
        },
    )
    .expect("response plan");
    let t = plan.solve();
    ["paw1.x.level_db", "paw3.x.level_db"]
        .iter()
        .flat_map(|c| t.column(c).expect("level column").to_vec())
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The library's band maxima lie at or above the grid's (they are refined maxima) and within
/// 0.01 dB of it (the grid's own error is below 1e−3 dB, see [`grid_band_max`]).
fn assert_band_max(what: &str, library: f64, grid: f64) {
    assert!(
        library >= grid - 1e-6 && library - grid < 0.01,
        "{what}: library {library} dB, grid {grid} dB"
    );
}

#[test]
fn detuned_bare_and_own_band_maxima_agree_with_a_fine_grid_of_reparsed_cases() {
    let case = case_from("cases/paper_machine_startup.toml", STARTUP);
    let plan = TunePlan::new(
        &case,
        TuneOptions {
            band_hz: BAND,
            ..TuneOptions::default()
        },
    )
    .expect("tune plan");
    let outcome = plan.solve().expect("tune");
    assert!(outcome.has_optimum);
    assert!(outcome.judged.unreachable.is_empty());
    let found = plan.findings(&outcome).expect("findings");
    let opt = outcome.result.optimum_hz;
    assert_eq!(found.optimum_hz, opt);
    assert_band_max("optimum", found.optimum_db, grid_band_max(&tuned_text(opt)));

    let bare = grid_band_max(&bare_text());
    assert_eq!(found.detuned.len(), SENSITIVITY_DETUNINGS.len());
    for (d, &m) in found.detuned.iter().zip(&SENSITIVITY_DETUNINGS) {
        assert_eq!(d.detuning, m);
        let minus = grid_band_max(&tuned_text(opt * (1.0 - m)));
        let plus = grid_band_max(&tuned_text(opt * (1.0 + m)));
        assert_band_max(&format!("−{m}"), d.minus_db, minus);
        assert_band_max(&format!("+{m}"), d.plus_db, plus);
        // the worse side, named
        assert_eq!(d.worst_side(), if minus > plus { -m } else { m }, "{d:?}");
        assert_eq!(d.worst_db(), d.minus_db.max(d.plus_db));
        // a minimax optimum: detuning either way is no better than the optimum
        assert!(
            d.worst_db() > found.optimum_db,
            "{d:?} vs {}",
            found.optimum_db
        );
        // above the bare machine, by the grid's difference
        let worst = minus.max(plus);
        match found.above_bare_db(d.worst_db()) {
            Some(e) => assert!(worst > bare && (e - (worst - bare)).abs() < 0.01, "{d:?}"),
            None => assert!(worst <= bare + 0.01, "{d:?} bare {bare}"),
        }
    }
    // the optimum is fragile: 2 % off, it is worse than no absorbers; 1 % off, it is not
    assert!(found.above_bare_db(found.detuned[1].worst_db()).is_some());
    assert!(found.above_bare_db(found.detuned[0].worst_db()).is_none());
    // ±2 % is at least as bad as ±1 % on its worse side here (the band maximum grows away
    // from the optimum)
    assert!(found.detuned[1].worst_db() >= found.detuned[0].worst_db());

    assert_band_max("bare", found.bare.level_db, bare);
    // the case as given: every absorber at 50 Hz
    assert_eq!(found.own_hz, 50.0);
    let own = grid_band_max(STARTUP);
    assert_band_max("own", found.own.level_db, own);
    // 50 Hz absorbers help over 48–51.25 Hz: no warning; the optimum helps more
    assert!(own < bare, "own {own} bare {bare}");
    assert_eq!(found.own_worse_than_bare_db(), None);
    assert_eq!(found.optimum_worse_than_bare_db(), None);
    assert!((found.own_excess_db() - (own - bare)).abs() < 0.01);
}

#[test]
fn absorbers_tuned_into_the_band_are_worse_than_none_and_the_excess_is_the_difference() {
    // all four absorbers at 46 Hz: an absorber mode moves into 48–51.25 Hz
    let case = case_from("detuned.toml", &tuned_text(46.0));
    let plan = TunePlan::new(
        &case,
        TuneOptions {
            band_hz: BAND,
            ..TuneOptions::default()
        },
    )
    .expect("tune plan");
    let outcome = plan.solve().expect("tune");
    let found = plan.findings(&outcome).expect("findings");
    let (own, bare) = (
        grid_band_max(&tuned_text(46.0)),
        grid_band_max(&bare_text()),
    );
    assert_band_max("own", found.own.level_db, own);
    assert_band_max("bare", found.bare.level_db, bare);
    assert_eq!(found.own_hz, 46.0);
    let excess = found.own_worse_than_bare_db().expect("worse than bare");
    assert!(excess > 1.0, "{excess}");
    assert!(
        (excess - (own - bare)).abs() < 0.01,
        "{excess} vs {own} − {bare}"
    );
}

/// The number after `key` in `line` (up to the next space).
fn number_after(line: &str, key: &str) -> f64 {
    let rest = line
        .split(key)
        .nth(1)
        .unwrap_or_else(|| panic!("no {key:?} in {line}"));
    let token: String = rest
        .trim_start()
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-')
        .collect();
    token
        .parse()
        .unwrap_or_else(|_| panic!("no number after {key:?} in {line}"))
}

fn line_starting<'a>(out: &'a str, start: &str) -> &'a str {
    out.lines()
        .find(|l| l.trim_start().starts_with(start))
        .unwrap_or_else(|| panic!("no line starting {start:?}\n{out}"))
}

#[test]
fn tune_prints_sensitivity_bare_and_own_and_warns_when_the_own_tuning_is_worse_than_none() {
    let w = Work::new();
    let tune = |extra: &[&str]| {
        let mut args = vec![
            "tune",
            "cases/paper_machine_startup.toml",
            "--band",
            "48:51.25",
            "-o",
            "t.csv",
        ];
        args.extend_from_slice(extra);
        w.expect(&args, 0)
    };
    // the case's own 50 Hz tuning helps: the lines, no warning
    let (out, err) = tune(&[]);
    let opt = line_starting(&out, "optimum:");
    assert!(opt.ends_with(" dB over 48:51.25"), "SPEC §6 line: {opt}");
    let sens = line_starting(&out, "at ±1 % common detuning of every absorber:");
    assert!(sens.contains("; at ±2 %: "), "{sens}");
    assert!(
        sens.contains("(worst at −1 %)") || sens.contains("(worst at +1 %)"),
        "{sens}"
    );
    let refs = line_starting(&out, "bare machine (no absorbers):");
    assert!(
        refs.contains("the case's own tuning (50.0000 Hz): "),
        "{refs}"
    );
    let bare = number_after(refs, "(no absorbers):");
    let own = number_after(refs, "(50.0000 Hz):");
    // each detuning's worst level, marked when above the bare machine (by the difference)
    for item in sens.split("; at ") {
        let x = number_after(item, "±");
        let level = number_after(item, ": ");
        let paren = item
            .split(" (worst at ")
            .nth(1)
            .unwrap_or_else(|| panic!("{sens}"));
        if level > bare + 0.01 {
            assert!(paren.contains("dB above the bare machine"), "±{x}: {sens}");
            let e = number_after(paren, "; ");
            assert!((e - (level - bare)).abs() <= 0.011, "{sens}");
        } else {
            assert!(!paren.contains("above the bare machine"), "±{x}: {sens}");
        }
    }
    // on this case 2 % off the optimum is above the bare machine (the library test shows it)
    assert!(
        sens.split("; at ±2 %")
            .nth(1)
            .unwrap()
            .contains("above the bare machine"),
        "{sens}"
    );
    assert!(own < bare, "{refs}");
    assert!(!err.contains("warning:"), "{err}");
    // the CSV keeps its SPEC §6 columns
    assert!(w
        .read("t.csv")
        .lines()
        .any(|l| l == "tuned_hz,max_level_db"));

    // every absorber at 46 Hz: worse than none, by the printed difference
    let (out, err) = tune(&["--set", "absorber[*].tuned_hz=[46.0]"]);
    let refs = line_starting(&out, "bare machine (no absorbers):");
    let bare = number_after(refs, "(no absorbers):");
    let own = number_after(refs, "(46.0000 Hz):");
    let warn = line_starting(&err, "warning: the case's own tuning (46.0000 Hz) is ");
    let excess = number_after(warn, "(46.0000 Hz) is");
    assert!(warn.contains("dB worse than no absorbers at all"), "{warn}");
    assert!(
        (excess - (own - bare)).abs() <= 0.011,
        "{excess} vs {own} − {bare}"
    );
    assert!(excess > 1.0, "{warn}");
    assert!(!err.contains("warning: the optimum"), "{err}");

    // absorbers searched only at 49–50 Hz for a band above them, 52–54 Hz: their upper split
    // mode lies in the band whatever the tuning, so even the optimum is worse than none
    let (out, err) = w.expect(
        &[
            "tune",
            "cases/paper_machine_startup.toml",
            "--band",
            "52:54",
            "--search",
            "49:50",
            "-o",
            "t.csv",
        ],
        0,
    );
    let opt = line_starting(&out, "optimum:");
    let (opt_hz, opt_db) = (
        number_after(opt, "optimum:"),
        number_after(opt, "max level"),
    );
    let refs = line_starting(&out, "bare machine (no absorbers):");
    let bare = number_after(refs, "(no absorbers):");
    let warn = line_starting(&err, "warning: the optimum (");
    assert!(warn.contains(&format!("({opt_hz:.4} Hz) is ")), "{warn}");
    let excess = number_after(warn, "Hz) is");
    assert!(
        (excess - (opt_db - bare)).abs() <= 0.011 && excess > 1.0,
        "{warn}\n{out}"
    );
    assert!(
        warn.contains("no tuning searched (49..50 Hz) helps over 52:54"),
        "{warn}"
    );
}

/// Rows of `check`'s hereditary table: (mode number, f_hz).
fn hereditary_modes(out: &str) -> Vec<(usize, f64)> {
    let start = out
        .lines()
        .position(|l| l.starts_with("hereditary natural frequencies"))
        .unwrap_or_else(|| panic!("no hereditary table\n{out}"));
    out.lines()
        .skip(start + 2)
        .take_while(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit()))
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            (f[0].parse().unwrap(), f[1].parse().unwrap())
        })
        .collect()
}

/// The items `F Hz at t = T s` of a passage line: (F, T).
fn passage_items(line: &str) -> Vec<(f64, f64)> {
    line.split("): ")
        .nth(1)
        .unwrap_or_else(|| panic!("{line}"))
        .split(", ")
        .map(|item| {
            let (f, t) = item
                .split_once(" Hz at t = ")
                .unwrap_or_else(|| panic!("{item}"));
            (
                f.parse().unwrap(),
                t.trim_end_matches(" s").parse().unwrap(),
            )
        })
        .collect()
}

fn interference_warnings(out: &str) -> Vec<&str> {
    out.lines()
        .filter(|l| l.contains("warning: interference: mode "))
        .collect()
}

/// `check` of a start-up from rest: the modes below the top speed on one passage line of
/// order `k` with times `f_n / (k r)`; `modes` from the hereditary table.
fn assert_passage_line(out: &str, k: u32, modes: &[(usize, f64)], top_hz: f64) {
    let line = line_starting(out, &format!("passed on the run-up, order {k} "));
    assert_eq!(
        out.lines()
            .filter(|l| l.starts_with(&format!("passed on the run-up, order {k} ")))
            .count(),
        1,
        "{out}"
    );
    let items = passage_items(line);
    let below: Vec<f64> = modes
        .iter()
        .map(|m| m.1)
        .filter(|&f| f <= f64::from(k) * top_hz)
        .collect();
    assert_eq!(items.len(), below.len(), "{line}\n{below:?}");
    for ((f, t), f_n) in items.iter().zip(&below) {
        // the line prints f to 5 digits and t to 1 ms; the table f to 0.1 mHz
        assert!((f - f_n).abs() <= 5e-5 * f_n, "{f} vs {f_n}");
        let closed = f_n / (f64::from(k) * RAMP_RATE);
        assert!(
            (t - closed).abs() < 1e-3,
            "{f_n} Hz: t = {t}, closed form {closed}"
        );
    }
}

#[test]
fn check_puts_the_modes_passed_on_the_run_up_on_one_line_and_warns_only_near_the_hold_and_band() {
    let w = Work::new();
    let out = w.ok(&["check", "cases/paper_machine_startup.toml"]);
    let modes = hereditary_modes(&out);
    assert_eq!(modes.len(), 10, "{out}");
    assert_passage_line(&out, 1, &modes, 51.25);
    assert!(!out.contains("coast-down"), "{out}");
    // the mount modes (8.9–23.8 Hz) are only passed: no warning; the absorber modes (50–54.8
    // Hz) lie within ±10 % of the hold at 51.25 Hz and of the band 48–51.25 Hz
    let warned = interference_warnings(&out);
    for (n, f) in &modes {
        let is_warned = warned
            .iter()
            .any(|l| l.contains(&format!("interference: mode {n} at ")));
        let near = (f / 51.25 - 1.0).abs() <= 0.10 || (*f >= 48.0 * 0.9 && *f <= 51.25 * 1.1);
        assert_eq!(is_warned, near, "mode {n} at {f} Hz\n{out}");
    }
    for l in &warned {
        assert!(l.contains("the hold from t = 30 s at 51.25 Hz"), "{l}");
        assert!(l.contains("[evaluation] band_hz 48–51.25 Hz"), "{l}");
        assert!(!l.contains("run-up"), "{l}");
    }
}

#[test]
fn check_warns_of_a_mode_inside_a_hold_or_the_band() {
    let w = Work::new();
    // hold at 17.5 Hz: the rx (17.09 Hz) and x (17.77 Hz) modes are within ±10 % of it
    let out = w.ok(&[
        "check",
        "cases/paper_machine_startup.toml",
        "--set",
        "rotor.run_up={ from_hz = 0.0, to_hz = 17.5, duration_s = 30.0 }",
        "--set",
        "evaluation.band_hz=[8.5, 9.5]",
    ]);
    let modes = hereditary_modes(&out);
    let warned = interference_warnings(&out);
    let warning_of = |n: usize| warned.iter().find(|l| l.contains(&format!("mode {n} at ")));
    for (n, f) in &modes {
        let in_hold = (f / 17.5 - 1.0).abs() <= 0.10;
        let in_band = *f >= 8.5 * 0.9 && *f <= 9.5 * 1.1;
        match warning_of(*n) {
            Some(l) => {
                assert!(in_hold || in_band, "mode {n} at {f} Hz warned: {l}");
                assert_eq!(
                    l.contains("the hold from t = 30 s at 17.5 Hz"),
                    in_hold,
                    "{l}"
                );
                assert_eq!(
                    l.contains("[evaluation] band_hz 8.5–9.5 Hz"),
                    in_band,
                    "{l}"
                );
            }
            None => assert!(
                !(in_hold || in_band),
                "mode {n} at {f} Hz not warned\n{out}"
            ),
        }
    }
    // the two mount modes near 17.5 Hz and the 8.95 Hz mode in the band
    assert_eq!(warned.len(), 3, "{out}");
    // the ramp to 17.5 Hz passes the modes below it, at t = f / (17.5 / 30)
    let line = line_starting(&out, "passed on the run-up, order 1 ");
    let items = passage_items(line);
    let below: Vec<f64> = modes.iter().map(|m| m.1).filter(|&f| f <= 17.5).collect();
    assert_eq!(items.len(), below.len(), "{line}");
    for ((_, t), f_n) in items.iter().zip(&below) {
        assert!((t - f_n / (17.5 / 30.0)).abs() < 1e-3, "{line}");
    }
}

#[test]
fn check_with_two_orders_gives_one_passage_line_per_order_not_a_warning_per_mode() {
    let w = Work::new();
    // an order-2 magnetic force on the start-up case
    let text = format!(
        "{STARTUP}\n[[force]]\nname = \"magnetic\"\nkind = \"harmonic\"\nat = [0.0, 0.0, 0.0]\ndirection = \"x\"\namplitude = 5.0\norder = 2\n"
    );
    w.write("two_orders.toml", &text);
    let out = w.ok(&["check", "two_orders.toml"]);
    assert!(out.contains("orders present: [1, 2]"), "{out}");
    let modes = hereditary_modes(&out);
    assert_passage_line(&out, 1, &modes, 51.25);
    assert_passage_line(&out, 2, &modes, 51.25);
    assert_eq!(
        out.lines().filter(|l| l.starts_with("passed on ")).count(),
        2,
        "{out}"
    );
    // order 2 × (48–51.25 Hz) = 96–102.5 Hz: no mode near it, so only the four order-1
    // warnings of the absorber modes remain
    let warned = interference_warnings(&out);
    assert_eq!(warned.len(), 4, "{out}");
    assert!(
        warned.iter().all(|l| l.contains("of order 1 × speed")),
        "{out}"
    );
}
