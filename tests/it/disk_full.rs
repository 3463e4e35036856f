//! A full disk, on a real small file system (issue 10, items 2 and 3; SPEC §6 "that includes
//! a full disk"). Each test mounts its own tmpfs and therefore needs root; they are ignored by
//! a plain `cargo test` and run by `.ci/run` (as root) with
//!
//!     RHEODYN_PYTHON=<python with h5py> cargo test --release --test it -- disk_full:: --ignored
//!
//! They fail loudly — never skip — when the tmpfs cannot be mounted or no h5py is given.
//!
//! Before: on a 2 MB tmpfs `simulate` printed `completed`, exited 3 and left an HDF5 file that
//! would not open ("addr overflow"), losing every row; the trace had truncated the earlier
//! file at the path. Now: exit 3, a message naming the path and the OS error, nothing printed
//! as completed, `<stem>.incomplete.h5` that HDF5 and h5py open with every row written before
//! the failure, `complete = false` and `stop_reason`; the earlier file is untouched.

use crate::cli_common;

use std::fs;

use cli_common::*;

/// The checks common to every full-disk trace: exit 3 with the path and the OS error, nothing
/// printed as completed, the earlier file untouched, the partial file readable with every row
/// real (time = i·dt·every, no unwritten NaN rows). Returns the rows kept.
fn check_full_disk_trace(w: &Work, disk: &str, args: &[&str], dt_every: f64) -> u64 {
    let earlier = "an earlier trace that must survive\n";
    w.write(&format!("{disk}/t.h5"), earlier);
    let (stdout, e) = w.expect(args, EXIT_RUN_FAILED);
    assert!(
        e.contains(&format!("{disk}/t.incomplete.h5")) && e.contains("No space left on device"),
        "names the path and the OS error:\n{e}"
    );
    assert!(
        !stdout.contains("completed"),
        "nothing says completed:\n{stdout}"
    );
    assert_eq!(
        fs::read_to_string(w.path(&format!("{disk}/t.h5"))).expect("earlier"),
        earlier
    );
    let file = w.path(&format!("{disk}/t.incomplete.h5"));
    let f = open_h5(&file);
    assert!(!bool_attr(&f, "complete"));
    let why = str_attr(&f, "stop_reason");
    assert!(
        why.contains("disk full") && why.contains("No space left"),
        "{why}"
    );
    let n = u64_attr(&f, "steps_written");
    assert!(n > 0, "rows written before the disk filled are kept");
    let t = dataset(&f, "time");
    assert_eq!(t.len() as u64, n);
    for (i, ti) in t.iter().enumerate() {
        assert!(
            (ti - i as f64 * dt_every).abs() <= 1e-9 * (1.0 + ti.abs()),
            "row {i}: t = {ti}"
        );
    }
    for p in [
        "body/displacement/x",
        "body/acceleration/x",
        "observe/paw1/acceleration/x",
    ] {
        let d = dataset(&f, p);
        assert_eq!(d.len() as u64, n, "{p}");
        assert!(d.iter().all(|v| v.is_finite()), "{p}: no unwritten rows");
    }
    drop(f);
    h5py_check(&file);
    assert!(
        stdout.contains(&format!("{n} rows")),
        "the summary states the rows in the file:\n{stdout}"
    );
    n
}

/// The paper machine for `duration` s to `disk/t.h5` on a tmpfs of `size`; the rows kept.
fn simulate_to_a_full_disk(size: &str, duration: &str) -> u64 {
    let (_disk, w) = on_small_disk(size);
    let args = [
        "simulate",
        "cases/paper_machine.toml",
        "--duration",
        duration,
        "-o",
        "disk/t.h5",
        "--quiet",
    ];
    let n = check_full_disk_trace(&w, "disk", &args, 1e-3);
    assert_eq!(
        w.listing("disk"),
        ["t.h5", "t.incomplete.h5"],
        "no lock or temporary"
    );
    n
}

#[test]
#[ignore = "needs root: mounts a 4 MB tmpfs (run by .ci/run)"]
fn simulate_on_a_full_4mb_disk_keeps_a_readable_incomplete_trace() {
    // the smallest disk that holds one block: with the SPEC §6 derived channels and /tracking
    // the trace has ~150 datasets, and one block of 4096 rows takes ~2.1 MB on disk (a 2 MB
    // disk fills before the first block: still a readable incomplete file, with no rows)
    let n = simulate_to_a_full_disk("4m", "30");
    assert!(n >= 4096, "at least one block of rows: {n}");
}

#[test]
#[ignore = "needs root: mounts a 40 MB tmpfs (run by .ci/run)"]
fn a_long_simulate_on_a_full_40mb_disk_keeps_every_row_flushed() {
    // a long run (3000 s) that fills 40 MB after several periodic flushes
    let n = simulate_to_a_full_disk("40m", "3000");
    // every row the file claims is checked above (`steps_written` rows in every dataset, all
    // finite, times exact); this bound only says the run filled the disk after many blocks,
    // not in its first one. How many rows fit in 40 MB depends on how often the wall-clock
    // flush rewrote a partial chunk (2 s; slower under load), seen from 143 000 to 225 000
    // rows, so the bound is ten blocks of 4096 rows rather than a count near those.
    assert!(n >= 10 * 4096, "tens of blocks kept: {n}");
}

#[test]
#[ignore = "needs root: mounts a 2 MB tmpfs (run by .ci/run)"]
fn a_csv_trace_on_a_full_disk_keeps_whole_rows() {
    let (_disk, w) = on_small_disk("2m");
    w.write("disk/t.csv", "earlier\n");
    let (stdout, e) = w.expect(
        &[
            "simulate",
            "cases/paper_machine.toml",
            "--duration",
            "30",
            "--every",
            "1",
            "-o",
            "disk/t.csv",
            "--quiet",
        ],
        EXIT_RUN_FAILED,
    );
    assert!(
        e.contains("disk/t.incomplete.csv") && e.contains("No space left on device"),
        "{e}"
    );
    assert!(!stdout.contains("completed"), "{stdout}");
    assert_eq!(
        fs::read_to_string(w.path("disk/t.csv")).expect("earlier"),
        "earlier\n"
    );
    let text = fs::read_to_string(w.path("disk/t.incomplete.csv")).expect("partial csv");
    assert!(text.ends_with('\n'), "no half-written last line");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header[0], "time");
    let mut rows = 0usize;
    for (i, l) in lines.enumerate() {
        let fields: Vec<&str> = l.split(',').collect();
        assert_eq!(fields.len(), header.len(), "row {i}: {l}");
        let t: f64 = fields[0].parse().expect("time");
        assert!((t - i as f64 * 1e-4).abs() < 1e-9, "row {i}: t = {t}");
        assert!(fields
            .iter()
            .all(|x| x.parse::<f64>().is_ok_and(f64::is_finite)));
        rows += 1;
    }
    assert!(
        rows > 1000,
        "rows written before the disk filled are kept: {rows}"
    );
    assert!(stdout.contains(&format!("{rows} rows")), "{stdout}");
}
