//! A case with forces and no `[rotor]` (SPEC §1: only `simulate` needs a speed programme):
//! `check`, `response`, `modes`, `tune` and `validate` run on it; `simulate` and a `sweep` of
//! `simulate` refuse it with one sentence naming `[rotor]` and `--speed` (exit 2, nothing
//! written) and `--speed HZ` runs it; `check` prints each kind of programme.

use crate::cli_common;

use cli_common::*;

const PAPER: &str = include_str!("../../cases/paper_machine.toml");
const SDOF: &str = include_str!("../../cases/sdof.toml");
const RUN_UP: &str = "[rotor]\n# run-up through the converter's operating band 48-51.25 Hz\nrun_up = { from_hz = 46.0, to_hz = 53.0, duration_s = 30.0 }\n";

/// `text` with `from` (occurring exactly once) replaced by `to`.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "anchor {from:?}");
    text.replacen(from, to, 1)
}

/// A work directory with `paper.toml` (the paper machine, forces, no [rotor]) and `sdof.toml`
/// (the single degree of freedom, no [rotor]).
fn work() -> Work {
    let w = Work::new();
    w.write("paper.toml", &edit(PAPER, RUN_UP, ""));
    w.write("sdof.toml", &edit(SDOF, "[rotor]\nspeed_hz = 3.0\n", ""));
    w
}

#[test]
fn check_response_modes_and_tune_run_without_a_rotor() {
    let w = work();
    let out = w.ok(&["check", "paper.toml"]);
    assert!(
        out.contains("rotor: no [rotor] (simulate needs a speed programme or --speed HZ"),
        "{out}"
    );
    w.ok(&["response", "paper.toml", "-o", "r.csv"]);
    let (h, rows) = csv_table(&w.read("r.csv"));
    assert_eq!(h[0], "f_hz");
    assert_eq!(rows.len(), 2201);
    w.ok(&["modes", "paper.toml", "-o", "m.csv"]);
    assert!(w
        .read("m.csv")
        .starts_with("mode,f_hz,decay_1_per_s,damping_ratio,dominant"));
    let out = w.ok(&["tune", "paper.toml", "--band", "48:51.25", "-o", "t.csv"]);
    assert!(out.contains("optimum: "), "{out}");
    // the same figures as the case with its run-up: the programme plays no part in them
    let with = w.ok(&[
        "tune",
        "cases/paper_machine.toml",
        "--band",
        "48:51.25",
        "-o",
        "t2.csv",
    ]);
    let line = |s: &str| {
        s.lines()
            .find(|l| l.starts_with("optimum: "))
            .map(str::to_owned)
    };
    assert_eq!(line(&out), line(&with));
}

#[test]
fn validate_without_a_rotor_takes_at_or_the_band_and_else_asks_for_at() {
    let w = work();
    let out = w.ok(&["validate", "sdof.toml", "--at", "3", "-q"]);
    assert!(out.contains("speed 3 Hz"), "{out}");
    assert!(
        out.lines().last().unwrap_or("").starts_with("max error "),
        "{out}"
    );
    let e = w.fails(&["validate", "sdof.toml", "-q"], EXIT_BAD_INPUT);
    assert!(
        e.contains("sdof.toml: the case has no [rotor] and no [evaluation] band_hz")
            && e.contains("--at"),
        "{e}"
    );
    // with an operating band: its ends and middle
    w.write(
        "sdof_band.toml",
        &format!(
            "{}\n[evaluation]\nband_hz = [2.5, 3.5]\n",
            w.read("sdof.toml")
        ),
    );
    let out = w.ok(&["validate", "sdof_band.toml", "-q"]);
    for f in ["speed 2.5 Hz", "speed 3 Hz", "speed 3.5 Hz"] {
        assert!(out.contains(f), "{f} in\n{out}");
    }
    // a programme from rest: its middle and top speed (nothing to compare at 0 Hz)
    let out = w.ok(&[
        "validate",
        "sdof.toml",
        "-q",
        "--set",
        "rotor.profile=[[0,0],[1,3],[2,2]]",
    ]);
    let speeds: Vec<&str> = out.lines().filter(|l| l.starts_with("speed ")).collect();
    assert_eq!(speeds.len(), 2, "{out}");
    assert!(speeds[0].starts_with("speed 1.5 Hz:") && speeds[1].starts_with("speed 3 Hz:"));
}

#[test]
fn simulate_without_a_rotor_needs_speed_and_writes_nothing_else() {
    let w = work();
    let e = w.fails(&["simulate", "sdof.toml", "-o", "s.h5"], EXIT_BAD_INPUT);
    assert_eq!(
        e.trim(),
        "error: sdof.toml: the case has no [rotor] speed programme: add a [rotor] table (speed_hz, run_up or profile) or run at a constant speed with --speed HZ"
    );
    assert!(!w.path("s.h5").exists() && !w.path("s.incomplete.h5").exists());
    assert!(!w.path("out").exists(), "nothing written");
    w.ok(&[
        "simulate",
        "sdof.toml",
        "--speed",
        "3",
        "--duration",
        "0.2",
        "-o",
        "s.h5",
    ]);
    let f = open_h5(&w.path("s.h5"));
    assert!(bool_attr(&f, "complete"));
    let speed = dataset(&f, "rotor/speed_hz");
    assert!(!speed.is_empty() && speed.iter().all(|&s| s == 3.0));
}

#[test]
fn a_sweep_of_simulate_without_a_rotor_is_refused_before_any_work() {
    let w = work();
    let study = |args: &str| {
        format!(
            "case = \"sdof.toml\"\ncommand = \"simulate\"\nargs = [{args}]\n[[vary]]\nkey = \"materials.spring.A\"\nvalues = [0.04, 0.05]\n"
        )
    };
    w.write("s.toml", &study("\"--duration\", \"0.1\""));
    let e = w.fails(&["sweep", "s.toml", "-o", "s.csv", "-q"], EXIT_BAD_INPUT);
    assert!(
        e.contains("grid point 0: sdof.toml: the case has no [rotor] speed programme")
            && e.contains("--speed HZ"),
        "{e}"
    );
    assert!(!w.path("s.csv").exists() && !w.path("s.incomplete.csv").exists());
    w.write(
        "s2.toml",
        &study("\"--duration\", \"0.1\", \"--speed\", \"3\""),
    );
    w.ok(&["sweep", "s2.toml", "-o", "s2.csv", "-q"]);
    let (_, rows) = csv_table(&w.read("s2.csv"));
    assert_eq!(rows.len(), 2);
}

#[test]
fn check_prints_every_kind_of_programme() {
    let w = Work::new();
    let cases = [
        (
            "run_up = { from_hz = 0.0, to_hz = 51.25, duration_s = 30.0 }",
            "rotor: run-up 0 → 51.25 Hz in 30 s, then held",
        ),
        (
            "run_up = { from_hz = 50.0, to_hz = 0.0, duration_s = 20.0 }",
            "rotor: run-down 50 → 0 Hz in 20 s, then held",
        ),
        (
            "profile = [[0.0, 0.0], [20.0, 50.0], [40.0, 50.0], [60.0, 0.0]]",
            "rotor: profile of 4 points, 0 s 0 Hz → 20 s 50 Hz → 40 s 50 Hz → 60 s 0 Hz, then held; speeds 0..50 Hz",
        ),
    ];
    for (i, (programme, says)) in cases.iter().enumerate() {
        let name = format!("p{i}.toml");
        w.write(
            &name,
            &edit(
                PAPER,
                "run_up = { from_hz = 46.0, to_hz = 53.0, duration_s = 30.0 }",
                programme,
            ),
        );
        let out = w.ok(&["check", &name]);
        assert!(out.contains(says), "{says} in\n{out}");
    }
    // a bad point: exit 2 with file, line:column, key and what is valid
    let (text, line, column) = edited_paper(
        "run_up = { from_hz = 46.0, to_hz = 53.0, duration_s = 30.0 }",
        "profile = [[0.0, 0.0], [20.0, 50.0], [15.0, 50.0]]",
    );
    w.write("bad.toml", &text);
    let e = w.fails(&["check", "bad.toml"], EXIT_BAD_INPUT);
    // the third point starts 37 characters into `profile = [[0.0, 0.0], [20.0, 50.0], [15…`
    let at = format!(
        "bad.toml:{line}:{}: `rotor.profile[3]`: point 3:",
        column + 37
    );
    assert!(
        e.contains(&at) && e.contains("times strictly increasing"),
        "{at} in\n{e}"
    );
    // --set gives a case without [rotor] a programme
    w.write("none.toml", &edit(PAPER, RUN_UP, ""));
    let out = w.ok(&[
        "check",
        "none.toml",
        "--set",
        "rotor.profile=[[0,0],[10,50]]",
    ]);
    assert!(
        out.contains("rotor: profile of 2 points, 0 s 0 Hz → 10 s 50 Hz, then held"),
        "{out}"
    );
}

#[test]
fn response_of_a_case_with_only_time_domain_loads_says_what_it_can_answer() {
    // the shipped shock case: a half-sine pulse and a fixed-hz floor vibration, no [[force]]
    let w = Work::new();
    let before = w.listing(".");
    let err = w.fails(
        &["response", "cases/instrument_shock.toml", "-o", "r.csv"],
        2,
    );
    assert!(err.contains("no loads at a rotor order"), "{err}");
    assert!(
        err.contains("simulate") && err.contains("FRFs") && err.contains("transmissibility"),
        "what would answer instead: {err}"
    );
    assert_eq!(w.listing("."), before, "nothing written");
    // and what it points to works on the same case
    w.ok(&[
        "response",
        "cases/instrument_shock.toml",
        "--base",
        "z",
        "-o",
        "b.csv",
    ]);
}
