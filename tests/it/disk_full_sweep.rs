//! A sweep on a full disk, on a real small file system (issue 22, item 6; SPEC §6 "that
//! includes a full disk", §8 `--resume`). Each test mounts its own tmpfs and therefore needs
//! root; they are ignored by a plain `cargo test` and run by `.ci/run` (as root) with
//!
//!     RHEODYN_PYTHON=<python with h5py> cargo test --release --test it -- disk_full --ignored
//!
//! They fail loudly — never skip — when the tmpfs cannot be mounted.
//!
//! Before: the disk filled in the middle of a row; after freeing space `--resume` exited 2
//! ("row 33 has 5 fields"). Now: the sweep exits 3 naming the incomplete file and the OS
//! error, and `--resume` leaves out the torn last row, says so, computes it again and ends
//! with the table a sweep on a roomy disk writes, byte for byte.

use crate::cli_common;

use std::fs;
use std::io::Write;

use cli_common::*;

/// A `check` study of 1000 points: rows of ~70 bytes, ~75 KB in all.
const MANY: &str = "case = \"cases/paper_machine.toml\"\ncommand = \"check\"\n[[vary]]\nkey = \"absorber[*].mass\"\nrange = { from = 6.0, to = 12.0, points = 1000 }\n";

const PAGE: u64 = 4096;

/// Fill the file system of `dir` with `dir/filler` up to the last page, then give back
/// `pages` pages.
fn fill_leaving(dir: &std::path::Path, pages: u64) {
    let path = dir.join("filler");
    let mut f = fs::File::create(&path).expect("filler");
    let block = vec![0x55u8; PAGE as usize];
    let mut len = 0u64;
    loop {
        match f.write(&block) {
            Ok(0) | Err(_) => break,
            Ok(n) => len += n as u64,
        }
    }
    drop(f);
    let full = len - len % PAGE;
    assert!(full > pages * PAGE, "the disk holds {full} bytes");
    let f = fs::OpenOptions::new()
        .write(true)
        .open(&path)
        .expect("filler");
    f.set_len(full - pages * PAGE).expect("truncate");
    f.sync_all().expect("sync");
}

#[test]
#[ignore = "needs root: mounts a tmpfs (run by .ci/run)"]
fn a_sweep_that_fills_the_disk_resumes_past_its_torn_last_row() {
    let (disk, w) = on_small_disk("1m");
    w.write("many.toml", MANY);
    // the table a roomy disk gets
    w.ok(&[
        "sweep",
        "many.toml",
        "-o",
        "ref.csv",
        "--jobs",
        "1",
        "--quiet",
    ]);
    let reference = w.read("ref.csv");
    assert!(
        reference.len() as u64 > 6 * PAGE,
        "the table outgrows the room left"
    );
    // room for the lock file and a few pages of rows
    fill_leaving(&disk.dir, 4);
    let (stdout, e) = w.expect(
        &[
            "sweep",
            "many.toml",
            "-o",
            "disk/t.csv",
            "--jobs",
            "1",
            "--quiet",
        ],
        EXIT_RUN_FAILED,
    );
    assert!(
        e.contains("disk/t.incomplete.csv") && e.contains("No space left on device"),
        "names the file and the OS error:\n{e}"
    );
    assert!(
        !stdout.contains("computed ->"),
        "no table reported: {stdout}"
    );
    assert!(!w.path("disk/t.csv").exists(), "no table");
    let torn = fs::read(w.path("disk/t.incomplete.csv")).expect("incomplete");
    assert!(
        torn.len() as u64 >= 2 * PAGE,
        "rows were written before the disk filled"
    );
    assert!(
        !torn.ends_with(b"\n"),
        "the disk filled in the middle of a row (the case this test is about)"
    );
    let whole = torn.iter().filter(|&&b| b == b'\n').count() - 1;
    // the whole rows are the reference's first rows (points run in order on one job)
    assert!(reference.as_bytes().starts_with(&torn));
    // space freed: --resume leaves the torn row out, says so, and computes it again
    fs::remove_file(disk.dir.join("filler")).expect("free the space");
    let out = w.run(&[
        "sweep",
        "many.toml",
        "-o",
        "disk/t.csv",
        "--jobs",
        "1",
        "--resume",
        "--quiet",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stdout}{stderr}");
    assert!(
        stderr.contains("disk/t.incomplete.csv")
            && stderr.contains(&format!("line {}", whole + 2))
            && stderr.contains("cut short")
            && stderr.contains("computed again"),
        "says which row was left out:\n{stderr}"
    );
    assert!(
        stdout.contains(&format!(
            "{whole} kept from an earlier run, {} computed, 0 failed",
            1000 - whole
        )),
        "{stdout}"
    );
    assert_eq!(w.read("disk/t.csv"), reference);
    assert_eq!(
        w.listing("disk"),
        ["t.csv"],
        "no lock, temporary or incomplete file"
    );
}

/// `merge` onto a full disk: exit 3 naming the output path asked for (not the hidden
/// temporary the table was being written as) and the OS error; nothing left on the disk.
#[test]
#[ignore = "needs root: mounts a tmpfs (run by .ci/run)"]
fn a_merge_that_fills_the_disk_names_its_output_and_leaves_nothing() {
    let (disk, w) = on_small_disk("1m");
    w.write("many.toml", MANY);
    for k in 0..2 {
        w.ok(&[
            "sweep",
            "many.toml",
            "-o",
            &format!("p{k}.csv"),
            "--shard",
            &format!("{k}/2"),
            "--jobs",
            "1",
            "--quiet",
        ]);
    }
    // room for the lock file and a page or two: the merged table (~75 KB) cannot fit
    fill_leaving(&disk.dir, 3);
    let (stdout, e) = w.expect(
        &["merge", "disk/m.csv", "p0.csv", "p1.csv"],
        EXIT_RUN_FAILED,
    );
    assert!(
        e.contains("disk/m.csv: No space left on device"),
        "names the output and the OS error:\n{e}"
    );
    assert!(!e.contains(".tmp"), "no hidden temporary named:\n{e}");
    assert!(!stdout.contains("points from"), "{stdout}");
    assert_eq!(w.listing("disk"), ["filler"], "no table, lock or temporary");
}
