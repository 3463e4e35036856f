//! SPEC §6 "Output files never lie and never corrupt", end to end with real processes
//! (issue 10, items 1, 3–6): two writers of one path, interruption of every command by real
//! signals, closed and full standard streams, unusable output paths. The full-disk cases need
//! a small real file system and run as root: `tests/it/disk_full.rs`; the names a live run
//! claims and what an interrupted run leaves of its plots and tables (issue 22, items 2 and 3):
//! `tests/it/output_live_run.rs`.

use crate::cli_common;

use std::fs;
use std::io::BufRead;
use std::process::Stdio;
use std::time::Duration;

use cli_common::*;

pub(crate) const LONG: Duration = Duration::from_secs(120);

/// Item 1: `simulate … -o same.h5` twice at once. Before: both printed `completed` and the
/// file was corrupt ("filter returned failure during read"). Now the second is refused at
/// start (exit 2) naming the first (pid, start time, command line); the first completes.
#[test]
fn a_second_writer_of_the_same_path_is_refused_and_the_first_completes() {
    let w = Work::new();
    let first = w.spawn_guarded(&[
        "simulate",
        "cases/paper_machine.toml",
        "--duration",
        "300",
        "-o",
        "same.h5",
        "--quiet",
    ]);
    let mut first = first;
    // synchronise on the first run's trace existing: it holds the claim from then on
    wait_for(&mut first, "the first run's trace", LONG, || {
        w.path("same.incomplete.h5").exists()
    });
    let (stdout, e) = w.expect(
        &[
            "simulate",
            "cases/paper_machine.toml",
            "--duration",
            "200",
            "--speed",
            "50",
            "-o",
            "same.h5",
            "--quiet",
        ],
        EXIT_BAD_INPUT,
    );
    assert!(stdout.is_empty(), "nothing printed as done: {stdout}");
    assert!(e.contains("same.h5 is being written by another run"), "{e}");
    assert!(
        e.contains(&format!("pid {}", first.id())),
        "names the pid: {e}"
    );
    assert!(e.contains("started 20"), "names the start time: {e}");
    assert!(
        e.contains("command line:") && e.contains("--duration 300"),
        "names the command line: {e}"
    );
    assert!(
        first.try_wait().expect("try_wait").is_none(),
        "the first run is still going (the refusal raced nothing)"
    );
    let out = finish(first.take(), Duration::from_secs(600));
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("completed"));
    let f = open_h5(&w.path("same.h5"));
    assert!(bool_attr(&f, "complete"));
    let n = u64_attr(&f, "steps_written");
    let t = dataset(&f, "time");
    assert_eq!(t.len() as u64, n);
    assert!((t[t.len() - 1] - 300.0).abs() < 1e-6, "ran to 300 s");
    // every dataset reads back (the corruption showed as filter failures on read)
    for p in ["observe/paw1/acceleration/x", "absorbers/A1/1/displacement"] {
        let d = dataset(&f, p);
        assert_eq!(d.len() as u64, n);
        assert!(d.iter().all(|v| v.is_finite()), "{p}");
    }
    assert_eq!(
        w.listing(""),
        ["cases", "same.h5"],
        "no incomplete file, lock or temporary left"
    );
}

/// What an interrupted command must leave: the earlier file at its output path untouched,
/// no temporary or lock file (for `simulate`: its partial trace as `<stem>.incomplete.h5`).
struct Interruption {
    command: &'static str,
    args: Vec<String>,
    /// The output path (an earlier file is put there first), if any.
    output: Option<&'static str>,
    /// What to wait for before the signal.
    event: Event,
}

enum Event {
    /// The first line on stdout.
    FirstLine,
    /// A file exists.
    File(&'static str),
}

fn interrupt(w: &Work, it: &Interruption, sig: &str) {
    let earlier = format!("an earlier result of {} that must survive\n", it.command);
    if let Some(o) = it.output {
        w.write(o, &earlier);
    }
    let mut args: Vec<&str> = vec![it.command];
    args.extend(it.args.iter().map(String::as_str));
    let mut child = w.spawn_guarded(&args);
    match it.event {
        Event::FirstLine => {
            let mut line = String::new();
            let mut r = std::io::BufReader::new(child.stdout.take().expect("stdout"));
            r.read_line(&mut line).expect("first line");
            assert!(!line.is_empty(), "{} printed nothing", it.command);
            // keep reading so that the child never blocks on a full pipe
            std::thread::spawn(move || std::io::copy(&mut r, &mut std::io::sink()));
        }
        Event::File(f) => wait_for(&mut child, f, LONG, || w.path(f).exists()),
    }
    assert!(
        child.try_wait().expect("try_wait").is_none(),
        "{}: the work must still be going when the signal comes",
        it.command
    );
    signal(&child, sig);
    let out = finish(child.take(), Duration::from_secs(60));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(EXIT_INTERRUPTED),
        "{} on SIG{sig}: {:?}\nstderr:\n{stderr}",
        it.command,
        out.status
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    // simulate reports on stdout how its run ended; the others say it on stderr
    let said = if it.command == "simulate" {
        String::from_utf8_lossy(&out.stdout).into_owned()
    } else {
        stderr.clone().into_owned()
    };
    assert!(said.contains("interrupted"), "{}: {said}", it.command);
    if let Some(o) = it.output {
        assert_eq!(
            fs::read_to_string(w.path(o)).expect("earlier file"),
            earlier,
            "{}: the earlier file at the output path is untouched",
            it.command
        );
        fs::remove_file(w.path(o)).expect("rm");
    }
    let mut left = w.listing("");
    left.retain(|n| n != "cases" && n != "heavy.toml");
    if it.command == "simulate" {
        assert_eq!(left, ["trace.incomplete.h5"], "only the partial trace");
        let f = open_h5(&w.path("trace.incomplete.h5"));
        assert!(!bool_attr(&f, "complete"));
        assert!(str_attr(&f, "stop_reason").contains("signal"));
        fs::remove_file(w.path("trace.incomplete.h5")).expect("rm");
    } else {
        assert!(
            left.is_empty(),
            "{} on SIG{sig} left {left:?} (temporary or lock files)",
            it.command
        );
    }
}

/// Item 5 (and 3 for the write-and-rename commands). Before: only `simulate` honoured
/// SIGTERM; `validate`, `response`, `tune` died with 143 (and `response` left its hidden
/// temporary file, up to 2.2 GB). Now every command exits 130 on SIGINT and on SIGTERM and
/// cleans up. The work is made long with a 500-absorber machine; the signal is sent after an
/// event (a first line on stdout, or the command's lock or trace file existing).
#[test]
fn every_command_exits_130_on_sigint_and_sigterm_and_cleans_up() {
    let w = Work::new();
    w.write("heavy.toml", &heavy_case(500));
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let cases = [
        Interruption {
            command: "check",
            args: s(&["heavy.toml"]),
            output: None,
            event: Event::FirstLine,
        },
        Interruption {
            command: "validate",
            args: s(&["heavy.toml", "--at", "50", "--quiet"]),
            output: None,
            event: Event::FirstLine,
        },
        Interruption {
            command: "response",
            args: s(&["heavy.toml", "--points", "2000", "-o", "r.csv"]),
            output: Some("r.csv"),
            event: Event::File(".r.csv.lock"),
        },
        Interruption {
            command: "modes",
            args: s(&["heavy.toml", "-o", "m.csv"]),
            output: Some("m.csv"),
            event: Event::File(".m.csv.lock"),
        },
        Interruption {
            command: "tune",
            args: s(&["heavy.toml", "--band", "48:51.25", "-o", "t.csv"]),
            output: Some("t.csv"),
            event: Event::File(".t.csv.lock"),
        },
        Interruption {
            command: "simulate",
            args: s(&[
                "cases/paper_machine.toml",
                "--duration",
                "3000",
                "-o",
                "trace.h5",
                "--quiet",
            ]),
            output: Some("trace.h5"),
            event: Event::File("trace.incomplete.h5"),
        },
    ];
    for it in &cases {
        for sig in ["INT", "TERM"] {
            interrupt(&w, it, sig);
        }
    }
}

/// The temporary file of a write-and-rename output is removed when a signal ends the command
/// *while it writes* (synchronised on the temporary file itself). Before: `response` left it.
#[test]
fn an_interrupted_response_leaves_no_temporary_file() {
    let w = Work::new();
    w.write("r.csv", "earlier\n");
    // a long table: the CSV of 1e6 frequencies takes a second or more to write
    let mut child = w.spawn_guarded(&long_response(&["-o", "r.csv"]));
    let pid = child.id();
    let tmp = format!(".r.csv.{pid}.tmp");
    wait_for(&mut child, "the temporary file", LONG, || {
        w.path(&tmp).exists()
    });
    signal(&child, "TERM");
    let out = finish(child.take(), Duration::from_secs(60));
    assert_eq!(out.status.code(), Some(EXIT_INTERRUPTED));
    assert_eq!(w.listing(""), ["cases", "r.csv"]);
    assert_eq!(
        fs::read_to_string(w.path("r.csv")).expect("r.csv"),
        "earlier\n"
    );
}

/// Item 4. Before: every command panicked (exit 101, a backtrace) when stdout or stderr could
/// not be written. Now a closed pipe ends the command quietly with its own status, a full
/// stdout is a run failure (exit 3) with a message, a full stderr never panics.
#[test]
fn closed_or_full_standard_streams_never_panic() {
    let w = Work::new();
    // `rheodyn check case.toml | head -1`, as a user types it
    let sh = std::process::Command::new("sh")
        .current_dir(&w.dir)
        .arg("-c")
        .arg(format!(
            "'{}' check cases/paper_machine.toml | head -1",
            bin().display()
        ))
        .output()
        .expect("sh");
    let stderr = String::from_utf8_lossy(&sh.stderr);
    assert!(
        !stderr.contains("panicked") && stderr.is_empty(),
        "{stderr}"
    );
    assert!(String::from_utf8_lossy(&sh.stdout).starts_with("case: "));

    // deterministically closed: the reading end is gone before the command starts
    for args in [
        vec!["check", "cases/paper_machine.toml"],
        vec!["modes", "cases/sdof.toml", "-o", "m.csv"],
        vec!["response", "cases/sdof.toml", "-o", "r.csv"],
        vec![
            "simulate",
            "cases/sdof.toml",
            "--duration",
            "0.5",
            "-o",
            "s.h5",
        ],
    ] {
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(reader);
        let out = w
            .command(&args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .expect("run");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?} with stdout closed:\n{stderr}"
        );
        assert!(stderr.is_empty(), "{args:?}: quiet, no panic:\n{stderr}");
    }
    // the files were still written in full
    assert!(bool_attr(&open_h5(&w.path("s.h5")), "complete"));

    // > /dev/full: a run failure with a message naming the error
    let full = || {
        fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full")
    };
    let out = w
        .command(&["check", "cases/paper_machine.toml"])
        .stdout(full())
        .stderr(Stdio::piped())
        .output()
        .expect("run");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(EXIT_RUN_FAILED), "{stderr}");
    assert!(
        stderr.contains("cannot write to standard output: No space left on device"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");

    // 2> /dev/full: the status of the command, never 101
    for (args, status) in [
        (vec!["check", "cases/missing.toml"], EXIT_BAD_INPUT),
        (vec!["check", "cases/paper_machine.toml"], 0),
        (vec!["nonsense"], EXIT_BAD_INPUT),
    ] {
        let out = w
            .command(&args)
            .stdout(Stdio::null())
            .stderr(full())
            .output()
            .expect("run");
        assert_eq!(out.status.code(), Some(status), "{args:?} 2>/dev/full");
    }
    // both full: a success cannot be reported, so it is a run failure
    let out = w
        .command(&["check", "cases/paper_machine.toml"])
        .stdout(full())
        .stderr(full())
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(EXIT_RUN_FAILED));
}

/// Item 6. Before: an unusable output path was found only after the work (exit 3 with raw
/// HDF5 library text). Now: exit 2 before any work, one plain sentence naming the path.
#[test]
fn unusable_output_paths_are_refused_before_any_work() {
    let w = Work::new();
    fs::create_dir(w.path("existing_dir.h5")).expect("mkdir");
    fs::create_dir(w.path("d.csv")).expect("mkdir");
    fs::create_dir(w.path("busy.incomplete.h5")).expect("mkdir");
    w.write("afile", "x");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "simulate",
                "cases/paper_machine.toml",
                "-o",
                "existing_dir.h5",
            ],
            "cannot write existing_dir.h5: it is a directory.",
        ),
        // the name simulate writes under until complete
        (
            vec!["simulate", "cases/paper_machine.toml", "-o", "busy.h5"],
            "cannot write busy.incomplete.h5: it is a directory.",
        ),
        (
            vec!["response", "cases/paper_machine.toml", "-o", "d.csv"],
            "cannot write d.csv: it is a directory.",
        ),
        (
            vec![
                "tune",
                "cases/paper_machine.toml",
                "--band",
                "48:51",
                "-o",
                "d.csv",
            ],
            "cannot write d.csv: it is a directory.",
        ),
        (
            vec!["modes", "cases/paper_machine.toml", "-o", "afile/m.csv"],
            "cannot write afile/m.csv: afile is a file, not a directory.",
        ),
        (
            vec![
                "simulate",
                "cases/paper_machine.toml",
                "-o",
                "afile/sub/t.h5",
            ],
            "cannot write afile/sub/t.h5: afile is a file, not a directory.",
        ),
        (
            vec![
                "response",
                "cases/paper_machine.toml",
                "--plot",
                "afile/x.svg",
            ],
            "cannot write afile/x.svg: afile is a file, not a directory.",
        ),
        // a directory where files cannot be created, also for root
        (
            vec!["modes", "cases/paper_machine.toml", "-o", "/proc/m.csv"],
            "cannot write /proc/m.csv: files cannot be created in its directory",
        ),
    ];
    for (args, sentence) in cases {
        let (stdout, e) = w.expect(&args, EXIT_BAD_INPUT);
        assert!(
            stdout.is_empty(),
            "{args:?}: no work done, nothing printed: {stdout}"
        );
        assert!(e.contains(sentence), "{args:?}:\n{e}");
        assert_eq!(e.lines().count(), 1, "one sentence: {e}");
        assert!(!e.contains("H5"), "no HDF5 library text: {e}");
    }
    let mut left = w.listing("");
    left.sort();
    assert_eq!(
        left,
        [
            "afile",
            "busy.incomplete.h5",
            "cases",
            "d.csv",
            "existing_dir.h5"
        ],
        "nothing written"
    );
    assert!(w.listing("d.csv").is_empty() && w.listing("existing_dir.h5").is_empty());
}
