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
use std::path::Path;
use std::process::Command;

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

// ------------------------------------------ issue 22 item 5: nearly full disks, HDF5 trace

/// Bytes free for an unprivileged file on the file system of `dir`.
fn free_bytes(dir: &Path) -> u64 {
    let c = std::ffi::CString::new(dir.as_os_str().as_encoded_bytes()).expect("path");
    // SAFETY: an all-zero statvfs is valid; statvfs fills it for a NUL-terminated path.
    let mut s: libc::statvfs = unsafe { std::mem::zeroed() };
    let r = unsafe { libc::statvfs(c.as_ptr(), &mut s) };
    assert_eq!(r, 0, "statvfs {}", dir.display());
    s.f_bavail as u64 * s.f_frsize as u64
}

/// Fill the file system of `dir` with a file `filler` until `free` bytes are left.
fn fill_to(dir: &Path, free: u64) {
    let have = free_bytes(dir);
    assert!(have > free, "only {have} bytes free");
    fs::write(dir.join("filler"), vec![0u8; (have - free) as usize]).expect("fill");
    let left = free_bytes(dir);
    assert!(left.abs_diff(free) <= 8192, "{left} bytes left, not {free}");
}

/// h5py's view of a trace left on a full disk: it opens; `complete` is false; `stop_reason`
/// says the disk was full; `steps_written` rows in `/time` (or, when not even the datasets
/// fitted, no datasets and `steps_written = 0`). Prints `rows has_time`.
fn h5py_full_disk_view(file: &Path) -> (u64, bool) {
    let probe = "import sys, h5py\nf = h5py.File(sys.argv[1], 'r')\nassert not f.attrs['complete']\nwhy = str(f.attrs['stop_reason'])\nassert 'disk full' in why and 'No space left' in why, why\nn = int(f.attrs['steps_written'])\nif 'time' in f:\n    assert f['time'].shape == (n,), (f['time'].shape, n)\n    assert 'input' in f and 'observe' in f and 'tracking' in f\nelse:\n    assert n == 0 and len(f.keys()) == 0, list(f.keys())\nprint(n, 'time' in f)\n";
    let out = Command::new(python())
        .args(["-c", probe])
        .arg(file)
        .output()
        .expect("run python");
    assert!(
        out.status.success(),
        "h5py probe of {}: {}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let s = String::from_utf8_lossy(&out.stdout).into_owned();
    let mut it = s.split_whitespace();
    let n = it.next().and_then(|x| x.parse().ok()).expect("rows");
    (n, it.next() == Some("True"))
}

#[test]
#[ignore = "needs root: mounts 3 MB tmpfs (run by .ci/run)"]
fn simulate_on_a_nearly_full_disk_leaves_an_honest_readable_file() {
    // issue 22 item 5: with 8–20 KB free `t.incomplete.h5` was unreadable; with 24–200 KB
    // free it opened without /time and `stop_reason` said "output closed before the run
    // finished". Now: exit 3 naming the path and the OS error, nothing completed, the earlier
    // file untouched, no temporary left, and the file h5py opens says the disk was full —
    // with the whole skeleton and `steps_written` rows, or (when not even the datasets fit)
    // no datasets and 0 rows.
    let mut with_time = 0;
    for kb in [8u64, 16, 24, 64, 128, 200] {
        let (disk, w) = on_small_disk("3m");
        fill_to(&disk.dir, kb * 1024);
        w.write("disk/t.h5", "earlier\n");
        let (stdout, e) = w.expect(
            &[
                "simulate",
                "cases/paper_machine.toml",
                "--duration",
                "5",
                "-o",
                "disk/t.h5",
                "--quiet",
            ],
            EXIT_RUN_FAILED,
        );
        assert!(
            e.contains("disk/t.incomplete.h5") && e.contains("No space left on device"),
            "{kb} KB free: names the path and the OS error:\n{e}"
        );
        assert!(!stdout.contains("completed"), "{kb} KB: {stdout}");
        assert_eq!(w.read("disk/t.h5"), "earlier\n");
        let listing = w.listing("disk");
        if listing.iter().any(|f| f == "t.incomplete.h5") {
            let (n, has_time) = h5py_full_disk_view(&w.path("disk/t.incomplete.h5"));
            with_time += usize::from(has_time);
            eprintln!("{kb} KB free: {n} rows, /time {has_time}");
        } else {
            eprintln!("{kb} KB free: no file");
        }
        for f in &listing {
            assert!(
                ["filler", "t.h5", "t.incomplete.h5"].contains(&f.as_str()),
                "{kb} KB free: no temporary or lock left: {listing:?}"
            );
        }
    }
    assert!(with_time > 0, "with 200 KB free the skeleton fits");
}

#[test]
#[ignore = "needs root: mounts a 2 MB tmpfs (run by .ci/run)"]
fn simulate_on_a_2mb_disk_keeps_the_rows_that_fit() {
    // issue 22 item 5: a 2 MB disk filled before the first block of 4096 rows and kept 0 rows
    // of a run that computed thousands; the reservation now shrinks to the rows that fit.
    let n = simulate_to_a_full_disk("2m", "30");
    assert!(
        n > 100 && n < 4096,
        "part of the first block kept: {n} rows"
    );
}

#[test]
#[ignore = "needs root: mounts a 4 MB tmpfs (run by .ci/run)"]
fn a_disk_filling_mid_run_keeps_the_tracking_and_says_what_the_summary_lacks() {
    // issue 22 item 5: filling mid-run, the file had 4096 rows but /tracking was empty, and
    // /summary reported 50 windows up to t = 8.19 s. Now the tracking windows computed are
    // kept, and /summary says the file lacks part of the run it describes.
    let (_disk, w) = on_small_disk("4m");
    let args = [
        "simulate",
        "cases/paper_machine.toml",
        "--duration",
        "30",
        "-o",
        "disk/t.h5",
        "--quiet",
    ];
    let n = check_full_disk_trace(&w, "disk", &args, 1e-3);
    let f = open_h5(&w.path("disk/t.incomplete.h5"));
    let t = dataset(&f, "time");
    let tt = dataset(&f, "tracking/order1/time");
    assert!(
        !tt.is_empty(),
        "tracking windows kept ({n} rows to t = {})",
        t[t.len() - 1]
    );
    assert!(tt.iter().all(|x| x.is_finite()));
    assert!(
        tt.windows(2).all(|p| p[1] > p[0]),
        "windows in time order: {tt:?}"
    );
    let amp = dataset(&f, "tracking/order1/observe/paw1/acceleration/x/amplitude");
    assert_eq!(amp.len(), tt.len());
    let summary = f.group("summary").expect("/summary");
    let note = str_attr(&summary, "not_in_file");
    assert!(
        note.contains(&format!("first {n} rows")) && note.contains("disk filled"),
        "{note}"
    );
}
