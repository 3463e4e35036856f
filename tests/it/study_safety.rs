//! Study tables never lie (issue 22, items 1, 4, 6, 7, 8 and the study parts of 13; SPEC §6
//! "output files never lie", §8): a sweep claims its table and incomplete file like every
//! output; an HDF5 sweep's incomplete file is HDF5 and resumes; `--resume` leaves out only a
//! torn last row (and computes it again, saying so) and refuses a table of another shard
//! layout; `merge` tells files apart by identity, refuses rows that are not whole (naming file
//! and line) and an unusable output as bad input; duplicate `[[vary]]` keys and a case that
//! is not TOML are refused without echoing foreign text; a column of no figures is a float
//! column in HDF5.
//!
//! Every wait on a running sweep is on the event asserted (a file, a row), with a generous
//! deadline as a failure guard only.

use crate::cli_common;

use std::fs;
use std::os::unix::fs::PermissionsExt;
use std::time::Duration;

use cli_common::*;

/// A fast study: `check` over 12 absorber masses (one `coordinates` figure per point).
const FAST: &str = "case = \"cases/paper_machine.toml\"\ncommand = \"check\"\n[[vary]]\nkey = \"absorber[*].mass\"\nrange = { from = 6.0, to = 12.0, points = 12 }\n";

/// Another fast study (other columns: `modes`' figures).
const OTHER: &str = "case = \"cases/paper_machine.toml\"\ncommand = \"modes\"\n[[vary]]\nkey = \"absorber[*].tuned_hz\"\nvalues = [[49.0], [50.0]]\n";

/// A slow study: each point a fine response grid (seconds on one thread).
const SLOW: &str = "case = \"cases/paper_machine.toml\"\ncommand = \"response\"\nargs = [\"--from\", \"40\", \"--to\", \"60\", \"--points\", \"150000\"]\n[[vary]]\nkey = \"absorber[*].tuned_hz\"\nrange = { from = 49.0, to = 51.0, points = 6 }\n";

const LONG: Duration = Duration::from_secs(300);

fn rows(w: &Work, rel: &str) -> (Vec<String>, Vec<Vec<String>>) {
    csv_table(&w.read(rel))
}

/// Rows of an HDF5 table that is being written (None while it cannot be read).
fn h5_rows(path: &std::path::Path) -> Option<usize> {
    let f = hdf5::File::open(path).ok()?;
    let n = f.attr("rows").ok()?.read_scalar::<u64>().ok()?;
    Some(n as usize)
}

// ------------------------------------------------------------------------------ item 1

#[test]
fn a_sweep_is_refused_while_another_run_holds_its_table_or_incomplete_file() {
    let w = Work::new();
    w.write("s.toml", FAST);
    w.write("o/rr.csv", "an earlier table that must survive\n");
    // this test process holds the claim, as a running `response -o o/rr.csv` would
    for held in ["o/rr.csv", "o/rr.incomplete.csv"] {
        let lock = rheodyn::output::OutputLock::acquire(&w.path(held)).expect("claim");
        let e = w.fails(&["sweep", "s.toml", "-o", "o/rr.csv"], EXIT_BAD_INPUT);
        assert!(
            e.contains(held)
                && e.contains("being written by another run")
                && e.contains(&format!("pid {}", std::process::id())),
            "names the path and the holder:\n{e}"
        );
        drop(lock);
        assert_eq!(w.read("o/rr.csv"), "an earlier table that must survive\n");
        assert!(!w.path("o/rr.incomplete.csv").exists(), "nothing written");
    }
    // released: the sweep runs
    w.ok(&["sweep", "s.toml", "-o", "o/rr.csv", "--quiet"]);
    assert_eq!(rows(&w, "o/rr.csv").1.len(), 12);
}

#[test]
fn two_sweeps_to_one_table_the_second_is_refused_and_changes_nothing() {
    let w = Work::new();
    // 40 slow points: the first sweep is still running whatever the load (it is stopped)
    w.write("slow.toml", &SLOW.replace("points = 6", "points = 40"));
    w.write("other.toml", OTHER);
    let mut first = w.spawn(&["sweep", "slow.toml", "-o", "o/am.csv", "--jobs", "1"]);
    // the first sweep has claimed its table once its incomplete file exists
    let incomplete = w.path("o/am.incomplete.csv");
    wait_for(
        &mut first,
        "the first sweep's incomplete file",
        LONG,
        || incomplete.exists(),
    );
    let before = fs::read(&incomplete).expect("incomplete");
    let e = w.fails(
        &["sweep", "other.toml", "-o", "o/am.csv", "--jobs", "1"],
        EXIT_BAD_INPUT,
    );
    assert!(
        e.contains("o/am") && e.contains(&format!("pid {}", first.id())),
        "names the path and the first sweep:\n{e}"
    );
    // the incomplete name is no output name at all (it is the first table's partial result)
    let e = w.fails(
        &[
            "sweep",
            "other.toml",
            "-o",
            "o/am.incomplete.csv",
            "--jobs",
            "1",
        ],
        EXIT_BAD_INPUT,
    );
    assert!(
        e.contains("o/am.incomplete.csv") && e.contains("partial result"),
        "{e}"
    );
    // a response to the table is refused too (its claim meets the sweep's)
    let e = w.fails(
        &["response", "cases/paper_machine.toml", "-o", "o/am.csv"],
        EXIT_BAD_INPUT,
    );
    assert!(e.contains(&format!("pid {}", first.id())), "{e}");
    assert!(
        !w.path("o/am.csv").exists(),
        "no table written by the refused runs"
    );
    let after = fs::read(&incomplete).expect("incomplete");
    assert!(
        after.starts_with(&before),
        "the first sweep's rows are its own"
    );
    signal(&first, "TERM");
    let out = finish(first, LONG);
    assert_eq!(out.status.code(), Some(EXIT_INTERRUPTED));
    let (h, _) = rows(&w, "o/am.incomplete.csv");
    assert!(
        h.iter().any(|c| c == "max_level_db"),
        "the incomplete file is the first study's: {h:?}"
    );
}

// ------------------------------------------------------------------------------ item 4

#[test]
fn an_interrupted_hdf5_sweep_leaves_an_hdf5_incomplete_table_and_resumes() {
    let w = Work::new();
    w.write("slow.toml", SLOW);
    let mut child = w.spawn(&["sweep", "slow.toml", "-o", "o/amh.h5", "--jobs", "1"]);
    let incomplete = w.path("o/amh.incomplete.h5");
    wait_for(
        &mut child,
        "two rows in the incomplete HDF5 table",
        LONG,
        || h5_rows(&incomplete).is_some_and(|n| n >= 2),
    );
    signal(&child, "INT");
    let out = finish(child, LONG);
    assert_eq!(
        out.status.code(),
        Some(EXIT_INTERRUPTED),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // an HDF5 file, marked incomplete, whose rows read back
    let bytes = fs::read(&incomplete).expect("incomplete");
    assert!(bytes.starts_with(b"\x89HDF\r\n\x1a\n"), "an HDF5 file");
    let f = open_h5(&incomplete);
    assert!(!bool_attr(&f, "complete"));
    let why = str_attr(&f, "stop_reason");
    assert!(
        why.contains("stopped on request") && why.contains("--resume"),
        "{why}"
    );
    let kept = u64_attr(&f, "rows") as usize;
    assert!((2..6).contains(&kept), "{kept} rows");
    let points = f
        .dataset("point")
        .expect("point")
        .read_raw::<u64>()
        .expect("read");
    assert_eq!(points.len(), kept);
    let levels = dataset(&f, "max_level_db");
    assert!(levels.iter().all(|l| l.is_finite()), "{levels:?}");
    drop(f);
    // --resume continues from it: the kept rows are not computed again
    let stdout = w.ok(&[
        "sweep",
        "slow.toml",
        "-o",
        "o/amh.h5",
        "--jobs",
        "1",
        "--resume",
    ]);
    assert!(
        stdout.contains(&format!(
            "{kept} kept from an earlier run, {} computed, 0 failed",
            6 - kept
        )),
        "{stdout}"
    );
    let f = open_h5(&w.path("o/amh.h5"));
    assert!(bool_attr(&f, "complete"));
    let all = f
        .dataset("point")
        .expect("point")
        .read_raw::<u64>()
        .expect("read");
    assert_eq!(all, (0..6).collect::<Vec<u64>>());
    let final_levels = dataset(&f, "max_level_db");
    for (p, l) in points.iter().zip(&levels) {
        assert_eq!(final_levels[*p as usize], *l, "point {p} kept as it was");
    }
    assert!(
        !incomplete.exists(),
        "the incomplete file is gone once complete"
    );
}

// ------------------------------------------------------------------------------ item 6

#[test]
fn resume_leaves_out_a_torn_last_row_computes_it_again_and_says_so() {
    let w = Work::new();
    w.write("s.toml", FAST);
    w.ok(&["sweep", "s.toml", "-o", "ref.csv", "--quiet"]);
    let reference = w.read("ref.csv");
    // the incomplete file of a run stopped mid-row: 5 whole rows, the 6th cut in its middle
    let lines: Vec<&str> = reference.lines().collect();
    let mut torn = lines[..6].join("\n");
    torn.push('\n');
    torn.push_str(&lines[6][..lines[6].len() / 2]);
    w.write("o/t.incomplete.csv", &torn);
    let out = w.run(&["sweep", "s.toml", "-o", "o/t.csv", "--resume", "--quiet"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stdout}{stderr}");
    assert!(
        stdout.contains("5 kept from an earlier run, 7 computed"),
        "{stdout}"
    );
    assert!(
        stderr.contains("o/t.incomplete.csv")
            && stderr.contains("line 7")
            && stderr.contains("computed again"),
        "says which row was left out:\n{stderr}"
    );
    assert_eq!(w.read("o/t.csv"), reference);
    // a torn row whose cells are all there but whose line has no end is left out as well
    let mut unended = lines[..7].join("\n");
    unended.push('\n');
    unended.push_str(&lines[7][..lines[7].len() - 1]);
    w.write("o/u.incomplete.csv", &unended);
    let stdout = w.ok(&["sweep", "s.toml", "-o", "o/u.csv", "--resume", "--quiet"]);
    assert!(
        stdout.contains("6 kept from an earlier run, 6 computed"),
        "{stdout}"
    );
    assert_eq!(w.read("o/u.csv"), reference);
    // a malformed row in the middle was not the run's last write: an error naming the line
    let mut mid: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    mid[3] = mid[3][..mid[3].len() / 2].to_string();
    w.write("o/m.incomplete.csv", &(mid.join("\n") + "\n"));
    let e = w.fails(
        &["sweep", "s.toml", "-o", "o/m.csv", "--resume", "--quiet"],
        EXIT_BAD_INPUT,
    );
    assert!(e.contains("o/m.incomplete.csv: line 4"), "{e}");
    assert!(!w.path("o/m.csv").exists());
}

// ------------------------------------------------------------------------------ item 7

#[test]
fn resume_with_another_shard_layout_is_refused_and_loses_no_row() {
    let w = Work::new();
    w.write("s.toml", FAST);
    w.ok(&["sweep", "s.toml", "-o", "all.csv", "--quiet"]);
    let all = w.read("all.csv");
    let e = w.fails(
        &[
            "sweep", "s.toml", "-o", "all.csv", "--resume", "--shard", "0/3", "--quiet",
        ],
        EXIT_BAD_INPUT,
    );
    assert!(
        e.contains("all.csv")
            && e.contains("0/3")
            && e.contains("8 points this shard does not run"),
        "says what the file holds and what was asked:\n{e}"
    );
    assert_eq!(w.read("all.csv"), all, "every row kept");
    // a shard's table resumed as another shard
    w.ok(&[
        "sweep", "s.toml", "-o", "p1.csv", "--shard", "1/3", "--quiet",
    ]);
    let p1 = w.read("p1.csv");
    let e = w.fails(
        &[
            "sweep", "s.toml", "-o", "p1.csv", "--resume", "--shard", "0/2", "--quiet",
        ],
        EXIT_BAD_INPUT,
    );
    assert!(e.contains("p1.csv") && e.contains("0/2"), "{e}");
    assert_eq!(w.read("p1.csv"), p1);
    // the same layout resumes (nothing to compute)
    let stdout = w.ok(&[
        "sweep", "s.toml", "-o", "p1.csv", "--resume", "--shard", "1/3",
    ]);
    assert!(
        stdout.contains("4 kept from an earlier run, 0 computed"),
        "{stdout}"
    );
    assert_eq!(w.read("p1.csv"), p1);
}

// ------------------------------------------------------------------------------ item 8

/// Shards 0/3, 1/3, 2/3 of [`FAST`] in `o/`, and the unsharded table `all.csv`.
fn shards(w: &Work) {
    w.write("s.toml", FAST);
    w.ok(&["sweep", "s.toml", "-o", "all.csv", "--quiet"]);
    for i in 0..3 {
        w.ok(&[
            "sweep",
            "s.toml",
            "-o",
            &format!("o/p{i}.csv"),
            "--shard",
            &format!("{i}/3"),
            "--quiet",
        ]);
    }
}

#[test]
fn merge_refuses_an_output_that_is_a_part_however_it_is_spelled() {
    let w = Work::new();
    shards(&w);
    let p0 = w.read("o/p0.csv");
    let absolute = w.path("o/p0.csv").display().to_string();
    std::os::unix::fs::symlink(w.path("o/p0.csv"), w.path("link.csv")).expect("symlink");
    for out in ["./o/p0.csv", "o/../o/p0.csv", absolute.as_str(), "link.csv"] {
        let e = w.fails(
            &["merge", out, "o/p0.csv", "o/p1.csv", "o/p2.csv"],
            EXIT_BAD_INPUT,
        );
        assert!(e.contains("is the part o/p0.csv"), "{out}: {e}");
        assert_eq!(w.read("o/p0.csv"), p0, "{out}: part p0 unchanged");
    }
    // a part given twice, in two spellings
    for twice in ["./o/p0.csv", "o/../o/p0.csv", absolute.as_str(), "link.csv"] {
        let e = w.fails(
            &["merge", "m.csv", "o/p0.csv", twice, "o/p1.csv", "o/p2.csv"],
            EXIT_BAD_INPUT,
        );
        assert!(e.contains("are the same file"), "{twice}: {e}");
        assert!(!w.path("m.csv").exists());
    }
    w.ok(&["merge", "m.csv", "o/p0.csv", "o/p1.csv", "o/p2.csv"]);
    assert_eq!(w.read("m.csv"), w.read("all.csv"));
}

// ----------------------------------------------------------------------- item 13 (studies)

#[test]
fn merge_refuses_a_row_that_is_not_utf8_naming_file_and_line() {
    let w = Work::new();
    shards(&w);
    let p2 = fs::read(w.path("o/p2.csv")).expect("p2");
    // a trailing line of invalid UTF-8
    let mut trailing = p2.clone();
    trailing.extend_from_slice(b"\xff\xfe,\xc3\x28\n");
    fs::write(w.path("o/bad.csv"), &trailing).expect("write");
    let e = w.fails(
        &["merge", "m.csv", "o/p0.csv", "o/p1.csv", "o/bad.csv"],
        EXIT_BAD_INPUT,
    );
    assert!(
        e.contains("o/bad.csv: line 6") && e.contains("UTF-8"),
        "names file and line:\n{e}"
    );
    // one in the middle: the same error, not "missing points"
    let text = String::from_utf8(p2).expect("utf8");
    let mut mid: Vec<Vec<u8>> = text.lines().map(|l| l.as_bytes().to_vec()).collect();
    mid[2] = [b"\xff".as_slice(), &mid[2]].concat();
    let mut bytes = mid.join(&b'\n');
    bytes.push(b'\n');
    fs::write(w.path("o/bad.csv"), bytes).expect("write");
    let e = w.fails(
        &["merge", "m.csv", "o/p0.csv", "o/p1.csv", "o/bad.csv"],
        EXIT_BAD_INPUT,
    );
    assert!(
        e.contains("o/bad.csv: line 3") && e.contains("UTF-8") && !e.contains("missing points"),
        "{e}"
    );
    // a part whose last row was cut short is an unfinished shard, named as such
    let cut = &text[..text.len() - 10];
    w.write("o/cut.csv", cut);
    let e = w.fails(
        &["merge", "m.csv", "o/p0.csv", "o/p1.csv", "o/cut.csv"],
        EXIT_BAD_INPUT,
    );
    assert!(
        e.contains("o/cut.csv: line 5") && e.contains("cut short"),
        "{e}"
    );
    assert!(!w.path("m.csv").exists());
}

#[test]
fn merge_into_an_unusable_directory_is_bad_input() {
    let w = Work::new();
    shards(&w);
    let parts = ["o/p0.csv", "o/p1.csv", "o/p2.csv"];
    // /proc takes no new directories, not even from root
    let mut args = vec!["merge", "/proc/rheodyn-no-such/m.csv"];
    args.extend(parts);
    let e = w.fails(&args, EXIT_BAD_INPUT);
    assert!(e.contains("/proc/rheodyn-no-such/m.csv"), "{e}");
    // a directory without write permission (refused unless root, who may write anyway)
    fs::create_dir(w.path("ro")).expect("mkdir");
    fs::set_permissions(w.path("ro"), fs::Permissions::from_mode(0o555)).expect("chmod");
    let root = unsafe { libc::geteuid() } == 0;
    let mut args = vec!["merge", "ro/m.csv"];
    args.extend(parts);
    if !root {
        let e = w.fails(&args, EXIT_BAD_INPUT);
        assert!(e.contains("ro/m.csv"), "{e}");
    }
    fs::set_permissions(w.path("ro"), fs::Permissions::from_mode(0o755)).expect("chmod");
}

#[test]
fn a_key_varied_twice_is_refused_at_the_second_with_its_line_and_column() {
    let w = Work::new();
    let twice = "case = \"cases/paper_machine.toml\"\ncommand = \"check\"\n[[vary]]\nkey = \"absorber[*].mass\"\nvalues = [[6.0], [9.0]]\n[[vary]]\nkey = \"absorber[*].mass\"\nvalues = [[12.0]]\n";
    w.write("twice.toml", twice);
    let e = w.fails(&["sweep", "twice.toml", "-o", "t.csv"], EXIT_BAD_INPUT);
    assert!(
        e.contains("twice.toml:7:7") && e.contains("vary[2].key") && e.contains("vary[1]"),
        "the second key's line:column:\n{e}"
    );
    // overlapping keys: every absorber's mass and the first absorber's
    let overlap = "case = \"cases/paper_machine.toml\"\ncommand = \"check\"\n[[vary]]\nkey = \"absorber[*].mass\"\nvalues = [[6.0], [9.0]]\n[[vary]]\nkey = \"absorber[1].mass\"\nvalues = [[12.0]]\n";
    w.write("overlap.toml", overlap);
    let e = w.fails(&["sweep", "overlap.toml", "-o", "t.csv"], EXIT_BAD_INPUT);
    assert!(
        e.contains("overlap.toml:7:7") && e.contains("absorber[1].mass"),
        "{e}"
    );
    assert!(!w.path("t.csv").exists());
    // different keys still make a grid
    let fine = "case = \"cases/paper_machine.toml\"\ncommand = \"check\"\n[[vary]]\nkey = \"absorber[1].mass\"\nvalues = [[6.0], [9.0]]\n[[vary]]\nkey = \"absorber[2].mass\"\nvalues = [[12.0]]\n";
    w.write("fine.toml", fine);
    w.ok(&["sweep", "fine.toml", "-o", "t.csv", "--quiet"]);
    assert_eq!(rows(&w, "t.csv").1.len(), 2);
}

#[test]
fn a_case_that_is_not_toml_is_refused_without_echoing_its_text() {
    let w = Work::new();
    let secret = "SECRET-FIRST-LINE:x:0:0:do-not-echo:/root:/bin/bash";
    w.write("notes.txt", &format!("{secret}\nsecond:line\n"));
    let mut foreign = vec![w.path("notes.txt").display().to_string()];
    let passwd = fs::read_to_string("/etc/passwd").ok();
    if passwd.is_some() {
        foreign.push("/etc/passwd".into());
    }
    for case in &foreign {
        w.write("s.toml", &format!("case = {case:?}\ncommand = \"check\"\n"));
        let e = w.fails(&["sweep", "s.toml", "-o", "t.csv"], EXIT_BAD_INPUT);
        assert!(
            e.contains("s.toml:1:8") && e.contains("is not a TOML case file"),
            "{e}"
        );
        let first = if case.ends_with("passwd") {
            passwd
                .as_deref()
                .and_then(|p| p.lines().next())
                .unwrap_or("")
        } else {
            secret
        };
        assert!(!first.is_empty() && !e.contains(first), "echoed:\n{e}");
        assert!(!e.contains("second:line"), "echoed:\n{e}");
    }
}

#[test]
fn a_column_without_figures_is_a_float_column_of_nan_in_hdf5() {
    let w = Work::new();
    w.write("s.toml", FAST);
    w.ok(&["sweep", "s.toml", "-o", "t.csv", "--quiet"]);
    // the same table with no figure in its headline column (a figure no point has)
    let (h, mut r) = rows(&w, "t.csv");
    let k = h.iter().position(|c| c == "coordinates").expect("column");
    for row in &mut r {
        row[k].clear();
    }
    let text: String = std::iter::once(h.join(","))
        .chain(r.iter().map(|row| row.join(",")))
        .map(|l| l + "\n")
        .collect();
    w.write("blank.csv", &text);
    w.ok(&["merge", "blank.h5", "blank.csv"]);
    let f = open_h5(&w.path("blank.h5"));
    let ds = f.dataset("coordinates").expect("dataset");
    assert_eq!(
        ds.dtype().expect("dtype").to_descriptor().expect("type"),
        hdf5::types::TypeDescriptor::Float(hdf5::types::FloatSize::U8),
        "float64"
    );
    let v = ds.read_raw::<f64>().expect("read");
    assert_eq!(v.len(), 12);
    assert!(v.iter().all(|x| x.is_nan()));
    // the error column of a table without failures stays text
    let e = f.dataset("error").expect("error");
    assert!(matches!(
        e.dtype().expect("dtype").to_descriptor().expect("type"),
        hdf5::types::TypeDescriptor::VarLenUnicode
    ));
    drop(f);
    // and it reads back to the same table
    w.ok(&["merge", "back.csv", "blank.h5"]);
    assert_eq!(w.read("back.csv"), text);
}
