//! `simulate --checkpoint-every` / `--continue` (SPEC §9): a run killed (SIGKILL) or stopped
//! (SIGINT) after a checkpoint, then continued, writes the same trace, tracking rows and
//! summary, bit for bit, as the run that was never stopped; a continuation of another case or
//! with other flags, or from a missing or damaged checkpoint, is refused with exit 2 and
//! changes nothing.
//!
//! Every wait is on the event asserted: the checkpoint file appearing (polled), the child's
//! end.

use crate::cli_common;

use std::time::Duration;

use cli_common::*;

const LONG: Duration = Duration::from_secs(300);

/// A run long enough that the first checkpoint comes well before the end (300 000 steps,
/// one checkpoint every 25 000: never a step where the run asks for a stop, every 128 steps,
/// before 400 000 — so a stopped run always holds rows past its last checkpoint, however late
/// the signal lands on a loaded machine; at 20 000, step 80 000 was both).
fn args<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "simulate",
        "cases/two_mass_absorber.toml",
        "--duration",
        "30",
        "--every",
        "100",
        "-q",
        "-o",
        out,
    ];
    v.extend_from_slice(extra);
    v
}

/// Start the checkpointed run, wait for its first checkpoint, stop it with `how` and wait
/// for its end; the exit status.
fn interrupted(w: &Work, out: &str, checkpoint: &str, how: &str) -> Option<i32> {
    let mut child = w.spawn(&args(out, &["--checkpoint-every", "2.5"]));
    wait_for(&mut child, checkpoint, LONG, || w.path(checkpoint).exists());
    if how == "KILL" {
        child.kill().expect("SIGKILL");
    } else {
        signal(&child, how);
    }
    finish(child, LONG).status.code()
}

/// Every float dataset of two HDF5 files, bit for bit, and the `/summary` attributes.
fn same_h5(a: &std::path::Path, b: &std::path::Path) {
    let (fa, fb) = (open_h5(a), open_h5(b));
    let names = all_datasets(&fa);
    assert_eq!(names, all_datasets(&fb));
    assert!(
        names.iter().any(|n| n.starts_with("/tracking/")),
        "{names:?}"
    );
    let mut compared = 0;
    for n in names.iter().filter(|n| n.as_str() != "/input/case.toml") {
        let (x, y) = (dataset(&fa, n), dataset(&fb, n));
        assert!(!x.is_empty(), "{n} empty");
        let bits = |v: &[f64]| v.iter().map(|z| z.to_bits()).collect::<Vec<_>>();
        assert!(bits(&x) == bits(&y), "{n} differs");
        compared += 1;
    }
    assert!(compared > 100, "{compared} datasets");
    let (sa, sb) = (
        fa.group("summary").expect("/summary"),
        fb.group("summary").expect("/summary"),
    );
    let attrs = sa.attr_names().expect("attrs");
    assert_eq!(attrs, sb.attr_names().expect("attrs"));
    assert!(attrs.len() > 5, "{attrs:?}");
    for name in &attrs {
        let (x, y) = (sa.attr(name).unwrap(), sb.attr(name).unwrap());
        if let (Ok(p), Ok(q)) = (x.read_scalar::<f64>(), y.read_scalar::<f64>()) {
            assert_eq!(p.to_bits(), q.to_bits(), "/summary {name}");
        } else {
            assert_eq!(str_attr(&sa, name), str_attr(&sb, name), "/summary {name}");
        }
    }
    for f in [&fa, &fb] {
        assert!(bool_attr(f, "complete"));
        assert!(
            f.attr("stop_reason").is_err(),
            "no stop_reason in a complete file"
        );
    }
    assert_eq!(
        u64_attr(&fa, "steps_written"),
        u64_attr(&fb, "steps_written")
    );
}

#[test]
fn killed_hdf5_run_continued_equals_the_uninterrupted_run() {
    let w = Work::new();
    let code = interrupted(&w, "k.h5", "k.checkpoint", "KILL");
    assert_eq!(code, None, "killed by a signal");
    assert!(
        !w.path("k.h5").exists(),
        "a killed run has no complete file"
    );
    assert!(w.path("k.incomplete.h5").exists());
    let out = w.ok(&args("k.h5", &["--checkpoint-every", "2.5", "--continue"]));
    assert!(
        out.contains("continued from the checkpoint at step"),
        "{out}"
    );
    assert!(out.contains("completed"), "{out}");
    assert!(!w.path("k.checkpoint").exists(), "checkpoint removed");
    assert!(!w.path("k.incomplete.h5").exists());
    w.ok(&args("u.h5", &[]));
    same_h5(&w.path("k.h5"), &w.path("u.h5"));
    let f = open_h5(&w.path("k.h5"));
    assert!(str_attr(&f, "continued_command_line").contains("--continue"));
    assert!(!str_attr(&f, "command_line").contains("--continue"));
}

#[test]
fn interrupted_csv_run_continued_equals_the_uninterrupted_run() {
    let w = Work::new();
    let code = interrupted(&w, "c.csv", "c.checkpoint", "INT");
    assert_eq!(code, Some(EXIT_INTERRUPTED));
    assert!(w.path("c.incomplete.csv").exists());
    assert!(w.path("c.tracking.incomplete.csv").exists());
    // the stopped run's rows go past its last checkpoint (it stops at a progress check, every
    // 128 steps, never at a checkpoint, every 25 000): the continuation cuts them back
    let rows = w.read("c.incomplete.csv").lines().count() - 1;
    assert!(!((rows - 1) * 100).is_multiple_of(25_000), "{rows} rows");
    w.ok(&args("c.csv", &["--continue"]));
    assert!(!w.path("c.checkpoint").exists());
    assert!(!w.path("c.incomplete.csv").exists());
    // a fresh run starts over: a checkpoint left at its output is removed
    std::fs::write(w.path("u.checkpoint"), b"left by an earlier run").expect("write");
    w.ok(&args("u.csv", &[]));
    assert!(!w.path("u.checkpoint").exists());
    let (a, b) = (w.read("c.csv"), w.read("u.csv"));
    assert_eq!(a.lines().count(), 3002, "header and 3001 rows");
    assert!(a == b, "CSV traces differ");
    let (ta, tb) = (w.read("c.tracking.csv"), w.read("u.tracking.csv"));
    assert!(ta.lines().count() > 100);
    assert!(ta == tb, "tracking CSVs differ");
}

/// Refusals first; then the checkpoint put back is continued, and the run stopped by SIGINT
/// (rows flushed past its checkpoint) ends equal to the uninterrupted one.
#[test]
fn foreign_missing_and_damaged_checkpoints_are_refused_changing_nothing() {
    let w = Work::new();
    let e = w.fails(&args("r.h5", &["--continue"]), EXIT_BAD_INPUT);
    assert!(
        e.contains("no checkpoint") && e.contains("r.checkpoint"),
        "{e}"
    );
    assert!(!w.path("r.incomplete.h5").exists() && !w.path("r.h5").exists());
    let e = w.fails(&args("r.h5", &["--checkpoint-every", "0"]), EXIT_BAD_INPUT);
    assert!(e.contains("--checkpoint-every"), "{e}");

    assert_eq!(
        interrupted(&w, "r.h5", "r.checkpoint", "INT"),
        Some(EXIT_INTERRUPTED)
    );
    let rows = u64_attr(&open_h5(&w.path("r.incomplete.h5")), "steps_written");
    assert!(
        !((rows - 1) * 100).is_multiple_of(25_000),
        "{rows} rows: past the last checkpoint"
    );
    let trace = std::fs::read(w.path("r.incomplete.h5")).expect("trace");
    let checkpoint = std::fs::read(w.path("r.checkpoint")).expect("checkpoint");
    let unchanged = || {
        assert!(std::fs::read(w.path("r.incomplete.h5")).unwrap() == trace);
        assert!(!w.path("r.h5").exists());
    };
    // another --dt, --tolerance, --speed, case text (--set)
    for extra in [
        &["--continue", "--dt", "5e-5"][..],
        &["--continue", "--tolerance", "1e-6"][..],
        &["--continue", "--speed", "50"][..],
        &["--continue", "--set", "absorber[*].mass=[6.5, 3.0]"][..],
    ] {
        let e = w.fails(&args("r.h5", extra), EXIT_BAD_INPUT);
        assert!(
            e.contains("another run") && e.contains("nothing was written"),
            "{extra:?}: {e}"
        );
        unchanged();
    }
    let e = w.fails(
        &[
            "simulate",
            "cases/sdof.toml",
            "-q",
            "-o",
            "r.h5",
            "--continue",
        ],
        EXIT_BAD_INPUT,
    );
    assert!(e.contains("another run"), "{e}");
    unchanged();
    // damaged: cut short, and one payload byte flipped
    std::fs::write(w.path("r.checkpoint"), &checkpoint[..checkpoint.len() - 9]).expect("write");
    let e = w.fails(&args("r.h5", &["--continue"]), EXIT_BAD_INPUT);
    assert!(e.contains("corrupt"), "{e}");
    let mut flipped = checkpoint.clone();
    let at = flipped.len() - 100;
    flipped[at] ^= 0x10;
    std::fs::write(w.path("r.checkpoint"), &flipped).expect("write");
    let e = w.fails(&args("r.h5", &["--continue"]), EXIT_BAD_INPUT);
    assert!(e.contains("corrupt"), "{e}");
    std::fs::write(w.path("r.checkpoint"), b"not a checkpoint at all").expect("write");
    let e = w.fails(&args("r.h5", &["--continue"]), EXIT_BAD_INPUT);
    assert!(e.contains("not a rheodyn checkpoint"), "{e}");
    unchanged();
    // the checkpoint restored: the continuation completes
    std::fs::write(w.path("r.checkpoint"), &checkpoint).expect("write");
    w.ok(&args("r.h5", &["--continue"]));
    assert!(w.path("r.h5").exists() && !w.path("r.checkpoint").exists());
    // and cuts the rows past the checkpoint back: the same file as a run never stopped
    w.ok(&args("u.h5", &[]));
    same_h5(&w.path("r.h5"), &w.path("u.h5"));
}
