//! SPEC §6 "Output files never lie and never corrupt" while a run is live (issue 22, items 2
//! and 3), end to end with real processes: every name a run writes (each output and its
//! `<stem>.incomplete.<ext>`, the tracking CSV, the checkpoint) is claimed at its start; an
//! interrupted `simulate --plot`, `tune` or `response --plot` leaves the earlier plot and
//! table as they were, and a partial plot only under its marked `.incomplete` name.

use crate::cli_common;
use crate::output_safety::LONG;

use std::fs;
use std::io::BufRead;
use std::time::Duration;

use cli_common::*;

/// The lines of a child's stdout, read on a thread (so that the child never blocks on a full
/// pipe) and handed over as they come.
fn stdout_lines(child: &mut std::process::Child) -> std::sync::mpsc::Receiver<String> {
    let (tx, rx) = std::sync::mpsc::channel();
    let out = child.stdout.take().expect("stdout");
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(out).lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

/// Wait (at most `limit`) for a line of `lines` starting with `prefix`; the lines so far.
fn wait_for_line(
    lines: &std::sync::mpsc::Receiver<String>,
    prefix: &str,
    limit: Duration,
) -> Vec<String> {
    let t0 = std::time::Instant::now();
    let mut seen = Vec::new();
    loop {
        let left = limit.saturating_sub(t0.elapsed());
        match lines.recv_timeout(left) {
            Ok(l) => {
                let found = l.starts_with(prefix);
                seen.push(l);
                if found {
                    return seen;
                }
            }
            Err(e) => panic!("no line starting with {prefix:?} ({e:?}); stdout so far: {seen:?}"),
        }
    }
}

/// Item 2. Before: the names a run writes besides its output path were not claimed:
/// `simulate … -o o/ss.h5` running, `simulate … -o o/ss.incomplete.h5 --duration 0.1` wrote
/// the first run's partial trace (which then held 101 rows and the other's command line),
/// a CSV trace's `t.tracking.csv` could be another run's trace, and two runs whose outputs
/// differ only in extension shared `<stem>.checkpoint`. Now every name (each output and its
/// `<stem>.incomplete.<ext>`, the tracking CSV, the checkpoint) is claimed: the second run is
/// refused at start (exit 2) naming the name and the first run, an output named
/// `….incomplete.<ext>` is refused outright, and the first run's files are its own.
#[test]
fn the_incomplete_tracking_and_checkpoint_names_of_a_live_run_are_claimed() {
    let w = Work::new();
    let long = |out: &'static str| long_simulate(&["-o", out, "--quiet"]);
    let mut h5 = w.spawn_guarded(&long("o/ss.h5"));
    let mut csv = w.spawn_guarded(&long("o/t.csv"));
    // synchronised on each run's partial trace existing: its names are claimed from before
    wait_for(&mut h5, "o/ss.incomplete.h5", LONG, || {
        w.path("o/ss.incomplete.h5").exists()
    });
    wait_for(&mut csv, "o/t.tracking.incomplete.csv", LONG, || {
        w.path("o/t.tracking.incomplete.csv").exists()
    });
    let short = |out: &str| {
        w.expect(
            &[
                "simulate",
                "cases/paper_machine.toml",
                "--duration",
                "0.1",
                "-o",
                out,
                "--quiet",
            ],
            EXIT_BAD_INPUT,
        )
    };
    // the partial-result name of another output, refused by its name alone
    for out in ["o/ss.incomplete.h5", "o/t.tracking.incomplete.csv"] {
        let (stdout, e) = short(out);
        assert!(
            stdout.is_empty(),
            "{out}: nothing printed as done: {stdout}"
        );
        assert!(
            e.contains(&format!("cannot write {out}: a name ending in .incomplete")),
            "{out}: {e}"
        );
        assert!(e.contains("keeps its partial result"), "{out}: {e}");
    }
    // a name the live run writes: refused naming the name and the run (pid, command line)
    for (out, name, holder) in [
        ("o/t.tracking.csv", "o/t.tracking.csv", csv.id()),
        // o/t.h5 shares o/t.checkpoint with the CSV run
        ("o/t.h5", "o/t.checkpoint", csv.id()),
        // o/ss.csv shares o/ss.checkpoint with the HDF5 run
        ("o/ss.csv", "o/ss.checkpoint", h5.id()),
        // the same path spelled differently
        ("o/../o/ss.h5", "o/../o/ss.h5", h5.id()),
        ("./o/t.csv", "./o/t.csv", csv.id()),
    ] {
        let (stdout, e) = short(out);
        assert!(
            stdout.is_empty(),
            "{out}: nothing printed as done: {stdout}"
        );
        assert!(
            e.contains(&format!(
                "{name} is being written by another run (pid {holder},"
            )),
            "{out}: {e}"
        );
        assert!(e.contains("--duration 20000"), "{out}: {e}");
        assert_eq!(e.lines().count(), 1, "one sentence: {e}");
    }
    for c in [&mut h5, &mut csv] {
        assert!(
            c.try_wait().expect("try_wait").is_none(),
            "the first runs are still going (the refusals raced nothing)"
        );
        signal(c, "INT");
    }
    for c in [h5, csv] {
        let out = finish(c.take(), LONG);
        assert_eq!(out.status.code(), Some(EXIT_INTERRUPTED));
    }
    // each partial trace is the first run's own
    let f = open_h5(&w.path("o/ss.incomplete.h5"));
    let cl = str_attr(&f, "command_line");
    assert!(
        cl.contains("--duration 20000") && cl.contains("-o o/ss.h5"),
        "the trace of the first run: {cl}"
    );
    assert!(!bool_attr(&f, "complete"));
    let n = u64_attr(&f, "steps_written");
    assert!(n > 0);
    assert_eq!(dataset(&f, "time").len() as u64, n);
    let (header, rows) = csv_table(&w.read("o/t.incomplete.csv"));
    assert_eq!(header[0], "time");
    assert!(!rows.is_empty());
    assert_eq!(num(&rows[0][0]), 0.0, "the trace from its start");
    let (th, _) = csv_table(&w.read("o/t.tracking.incomplete.csv"));
    assert_eq!(&th[..2], ["time", "speed_hz"], "a tracking table: {th:?}");
    assert_eq!(
        w.listing("o"),
        [
            "ss.incomplete.h5",
            "t.incomplete.csv",
            "t.tracking.incomplete.csv"
        ],
        "nothing else written, no lock left"
    );
    // the frequency-domain commands refuse a partial-result name as well
    for args in [
        vec!["response", "cases/sdof.toml", "-o", "r.incomplete.csv"],
        vec!["modes", "cases/sdof.toml", "-o", "m.incomplete.csv"],
        vec![
            "tune",
            "cases/paper_machine.toml",
            "--band",
            "48:51",
            "-o",
            "t.incomplete.csv",
        ],
        vec![
            "response",
            "cases/sdof.toml",
            "-o",
            "r.csv",
            "--plot",
            "r.incomplete.svg",
        ],
    ] {
        let e = w.fails(&args, EXIT_BAD_INPUT);
        assert!(e.contains("a name ending in .incomplete"), "{args:?}: {e}");
    }
    assert!(!w.path("r.csv").exists(), "refused before any work");
}

/// Item 3 (`simulate --plot`). Before: SIGTERM replaced the earlier plot at the `--plot` path
/// with an unmarked plot of the partial run. Now the earlier plot (and trace) stay as they
/// were; the partial plot goes to `<stem>.incomplete.svg`, marked INCOMPLETE in its title;
/// a later complete run replaces the plot and removes the partial one.
#[test]
fn an_interrupted_simulate_keeps_the_earlier_plot_and_marks_its_partial_plot() {
    let w = Work::new();
    w.write("s.svg", SENTINEL);
    w.write("s.h5", SENTINEL);
    w.write("s.html", SENTINEL);
    let mut child = w.spawn_guarded(&long_simulate(&[
        "-o", "s.h5", "--plot", "s.svg", "--report", "s.html", "--quiet",
    ]));
    let trace = w.path("s.incomplete.h5");
    wait_for(&mut child, "the partial trace", LONG, || trace.exists());
    // under way once the first rows are flushed (the file grows): signal then
    let created = fs::metadata(&trace).expect("metadata").len();
    wait_for(&mut child, "the first flush", LONG, || {
        fs::metadata(&trace).map_or(created, |m| m.len()) > created
    });
    signal(&child, "TERM");
    let out = finish(child.take(), LONG);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(EXIT_INTERRUPTED),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(w.read("s.svg"), SENTINEL, "the earlier plot is untouched");
    assert_eq!(w.read("s.h5"), SENTINEL, "the earlier trace is untouched");
    let partial = w.read("s.incomplete.svg");
    assert!(
        partial.starts_with("<svg") || partial.contains("<svg"),
        "an SVG"
    );
    assert!(
        partial.contains("INCOMPLETE (run stopped at t = "),
        "marked in the picture"
    );
    assert!(partial.contains("interrupted"), "with the reason");
    assert!(
        stdout.contains("plot (incomplete, as far as the run went) -> s.incomplete.svg"),
        "{stdout}"
    );
    assert!(!stdout.contains("plot -> s.svg"), "{stdout}");
    // the report likewise: the earlier one kept, the partial one marked
    assert_eq!(
        w.read("s.html"),
        SENTINEL,
        "the earlier report is untouched"
    );
    let report = w.read("s.incomplete.html");
    assert!(
        report.contains(r#"<p class="banner" id="banner">INCOMPLETE (run stopped at t = "#),
        "marked in the report"
    );
    assert!(
        stdout.contains("report (incomplete, as far as the run went) -> s.incomplete.html"),
        "{stdout}"
    );
    assert_eq!(
        w.listing(""),
        [
            "cases",
            "s.h5",
            "s.html",
            "s.incomplete.h5",
            "s.incomplete.html",
            "s.incomplete.svg",
            "s.svg"
        ],
        "no temporary or lock file"
    );
    // a complete run replaces both and removes the partial files
    let done = w.ok(&[
        "simulate",
        "cases/paper_machine.toml",
        "--duration",
        "0.5",
        "-o",
        "s.h5",
        "--plot",
        "s.svg",
        "--report",
        "s.html",
        "--quiet",
    ]);
    assert!(done.contains("plot -> s.svg"), "{done}");
    assert!(done.contains("report -> s.html"), "{done}");
    let report = w.read("s.html");
    assert!(report.contains("<!DOCTYPE html>") && !report.contains("INCOMPLETE"));
    let plot = w.read("s.svg");
    assert!(
        plot.contains("<svg") && !plot.contains("INCOMPLETE"),
        "a complete plot"
    );
    assert!(bool_attr(&open_h5(&w.path("s.h5")), "complete"));
    assert_eq!(w.listing(""), ["cases", "s.h5", "s.html", "s.svg"]);
}

/// Item 3 (`tune`). Before: `tune … --mistune 0.02 --vary damping -o t.csv` interrupted while
/// it searched the robust and damped optima had already replaced `t.csv`, and said "nothing
/// at the output path was changed". Now every figure is computed before any file is written
/// and the curve and the plot are renamed into place together: signalled once the curve is
/// solved (its first stdout line), the command either is interrupted with both earlier files
/// as they were, or — had it finished first — has replaced both with complete ones; never
/// one of them, never a false message.
#[test]
fn an_interrupted_tune_leaves_its_curve_and_plot_as_they_were() {
    let w = Work::new();
    w.write("t.csv", SENTINEL);
    w.write("t.svg", SENTINEL);
    let mut child = w.spawn_guarded(&[
        "tune",
        "cases/paper_machine.toml",
        "--band",
        "48:51.25",
        "--mistune",
        "0.02",
        "--vary",
        "damping",
        "-o",
        "t.csv",
        "--plot",
        "t.svg",
    ]);
    let lines = stdout_lines(&mut child);
    // the curve is solved; the references and the robust and damped optima follow
    wait_for_line(&lines, "levels: ", LONG);
    signal(&child, "INT");
    let out = finish(child.take(), LONG);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let rest: Vec<String> = lines.try_iter().collect();
    match out.status.code() {
        Some(EXIT_INTERRUPTED) => {
            assert_eq!(w.read("t.csv"), SENTINEL, "the earlier curve is untouched");
            assert_eq!(w.read("t.svg"), SENTINEL, "the earlier plot is untouched");
            assert!(
                stderr.contains("nothing at the output path was changed"),
                "{stderr}"
            );
        }
        Some(0) => {
            let (header, rows) = csv_table(&w.read("t.csv"));
            assert_eq!(header, ["tuned_hz", "max_level_db"]);
            assert!(rows.len() > 10);
            assert!(w.read("t.svg").contains("<svg"));
            assert!(
                rest.iter().any(|l| l.starts_with("optimum with damping")),
                "{rest:?}"
            );
        }
        other => panic!("tune on SIGINT: {other:?}\n{stderr}"),
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(
        w.listing(""),
        ["cases", "t.csv", "t.svg"],
        "no temporary or lock"
    );
}

/// Item 3 (`response --plot`): signalled while its table is written (synchronised on the
/// temporary file), the command leaves both the table and the plot as they were — the plot is
/// not written afterwards, the table not renamed — and no temporary or lock file.
#[test]
fn a_response_interrupted_while_writing_keeps_both_its_table_and_its_plot() {
    let w = Work::new();
    w.write("r.csv", "earlier\n");
    w.write("r.svg", SENTINEL);
    let mut child = w.spawn_guarded(&long_response(&["-o", "r.csv", "--plot", "r.svg"]));
    let tmp = format!(".r.csv.{}.tmp", child.id());
    wait_for(&mut child, "the temporary file", LONG, || {
        w.path(&tmp).exists()
    });
    signal(&child, "TERM");
    let out = finish(child.take(), LONG);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(EXIT_INTERRUPTED), "{stderr}");
    assert!(
        stderr.contains("nothing at the output path was changed"),
        "{stderr}"
    );
    assert_eq!(w.read("r.csv"), "earlier\n");
    assert_eq!(w.read("r.svg"), SENTINEL);
    assert_eq!(w.listing(""), ["cases", "r.csv", "r.svg"]);
}
