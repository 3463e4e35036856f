//! A result file's life through the output layer: a CSV or HDF5 trace reopened at a mark and
//! continued (`simulate --continue`) equals one written straight; an HDF5 file is valid from
//! its creation on (it appears at its path only once its skeleton is flushed, a `simulate`
//! killed at its start leaves a valid file or none) and stores many attributes densely
//! (issue 22).

use std::path::Path;

use crate::cli_common;
use crate::output_roundtrip::{rows, test_channels};
use cli_common::str_attr;
use rheodyn::channel::Channel;
use rheodyn::output::DEFAULT_CHUNK_ROWS;
use rheodyn::output::{standard_attrs, AttrValue, ChannelSink, CsvSink, Hdf5Sink, RunStatus};

// ------------------------------------------------------------------- continued at a mark

/// A streaming CSV reopened at the length and rows it had after a flush (`simulate
/// --continue`) drops the rows written after that mark and continues: the file equals one
/// written straight; a mark the file cannot hold (longer, or not at a line end) is refused
/// and the file is unchanged.
#[test]
fn csv_reopened_at_a_mark_equals_the_straight_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let channels = test_channels();
    let nc = channels.len();
    let straight = dir.path().join("straight.csv");
    let mut s = CsvSink::create_streaming(&straight).expect("create");
    s.start(&channels, &[]).expect("start");
    s.append(&rows(0, 100, nc)).expect("append");
    s.finish(&RunStatus::complete(100)).expect("finish");

    let path = dir.path().join("cut.csv");
    let mut s = CsvSink::create_streaming(&path).expect("create");
    s.start(&channels, &[]).expect("start");
    s.append(&rows(0, 40, nc)).expect("append");
    s.flush().expect("flush");
    let bytes = s.bytes_written().expect("a CSV sink counts its bytes");
    s.append(&rows(40, 55, nc)).expect("append");
    s.flush().expect("flush");
    drop(s);
    let before = std::fs::read(&path).expect("read");
    assert!(before.len() as u64 > bytes);
    for (b, why) in [(before.len() as u64 + 1, "longer"), (bytes - 2, "mid-line")] {
        assert!(
            CsvSink::reopen_streaming(&path, nc, b, 40).is_err(),
            "{why} mark accepted"
        );
        assert!(
            std::fs::read(&path).expect("read") == before,
            "{why}: file changed"
        );
    }
    let mut s = CsvSink::reopen_streaming(&path, nc, bytes, 40).expect("reopen");
    assert_eq!(s.rows_written(), 40);
    s.append(&rows(40, 100, nc)).expect("append");
    s.finish(&RunStatus::complete(100)).expect("finish");
    assert!(std::fs::read(&path).unwrap() == std::fs::read(&straight).unwrap());
}

/// An HDF5 trace and a further table reopened at the rows they had after a flush drop the
/// rows after it and continue: every dataset equals the straight values, the file is
/// complete without the stop reason of the interrupted writer; a mark past the rows stored
/// is refused, the datasets unchanged.
#[test]
fn hdf5_reopened_at_a_mark_continues_bit_for_bit() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("cut.h5");
    let channels = test_channels();
    let nc = channels.len();
    let table = vec![
        Channel::new("tracking/time", "t", "s", "window time"),
        Channel::new("tracking/amplitude", "a", "m", "amplitude"),
    ];
    let mark = DEFAULT_CHUNK_ROWS + 904;
    let mut s = Hdf5Sink::create(&path, None).expect("create");
    s.start(&channels, &standard_attrs()).expect("start");
    let id = s
        .add_table(&table)
        .expect("table")
        .expect("HDF5 holds tables");
    s.append(&rows(0, mark, nc)).expect("append");
    s.append_table(id, &rows(0, 7, 2)).expect("table rows");
    s.flush().expect("flush");
    s.append(&rows(mark, mark + 2000, nc)).expect("append");
    s.append_table(id, &rows(7, 11, 2)).expect("table rows");
    s.flush().expect("flush");
    drop(s); // an interrupted writer: stop_reason set, complete = false
    let too_many = [(&table[..], 7u64)];
    assert!(Hdf5Sink::reopen(&path, &channels, (mark + 5000) as u64, &too_many, 4096).is_err());
    {
        let f = hdf5::File::open(&path).expect("open");
        assert_eq!(
            cli_common::dataset(&f, "time").len(),
            mark + 2000,
            "unchanged"
        );
    }
    let tables = [(&table[..], 7u64)];
    let mut s = Hdf5Sink::reopen(&path, &channels, mark as u64, &tables, DEFAULT_CHUNK_ROWS)
        .expect("reopen");
    s.append(&rows(mark, 3 * DEFAULT_CHUNK_ROWS + 5, nc))
        .expect("append");
    s.append_table(0, &rows(7, 12, 2)).expect("table rows");
    let total = 3 * DEFAULT_CHUNK_ROWS + 5;
    s.finish(&RunStatus::complete(total as u64))
        .expect("finish");
    let f = hdf5::File::open(&path).expect("open");
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let want = rows(0, total, nc);
    for (c, ch) in channels.iter().enumerate() {
        let got = cli_common::dataset(&f, &ch.path);
        let col: Vec<f64> = want.iter().skip(c).step_by(nc).copied().collect();
        assert!(bits(&got) == bits(&col), "{}", ch.path);
    }
    let want = rows(0, 12, 2);
    for (c, ch) in table.iter().enumerate() {
        let got = cli_common::dataset(&f, &ch.path);
        let col: Vec<f64> = want.iter().skip(c).step_by(2).copied().collect();
        assert!(bits(&got) == bits(&col), "{}", ch.path);
    }
    assert!(cli_common::bool_attr(&f, "complete"));
    assert_eq!(cli_common::u64_attr(&f, "steps_written"), total as u64);
    assert!(
        f.attr("stop_reason").is_err(),
        "the old stop reason removed"
    );
}

// ------------------------------------------- issue 22: valid from creation, many attributes

/// The HDF5 object header of `loc`: (attributes, header messages). A header message per
/// attribute means compact storage, which HDF5 scans linearly on every attribute it adds.
fn header_counts(loc: &hdf5::Location) -> (u64, u32) {
    let mut info = hdf5_sys::h5o::H5O_info1_t::default();
    // SAFETY: a valid open object id and a zeroed, correctly sized info struct to fill.
    #[allow(deprecated)]
    let r = unsafe { hdf5_sys::h5o::H5Oget_info1(loc.id(), &mut info) };
    assert!(r >= 0, "H5Oget_info");
    (info.num_attrs, info.hdr.nmesgs)
}

#[test]
fn hdf5_many_group_attributes_are_stored_densely() {
    // issue 22 item 10: with 200 observed points /summary has ~15 000 attributes; in the
    // earliest file format each is a message of the group's object header, and adding one
    // scans all the others (plus the writer read every name before each): writing them took
    // time in n^2 (62 s at 200 points). Now the file format keeps them in dense, name-indexed
    // storage (a handful of header messages whatever their number) and the writer reads the
    // names present once per batch.
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("many.h5");
    let channels = test_channels();
    let n = 6000;
    let attrs: Vec<(String, AttrValue)> = (0..n)
        .map(|i| match i % 3 {
            0 => (
                format!("p{i}.x.max_level_db"),
                AttrValue::F64(i as f64 * 0.5),
            ),
            1 => (format!("p{i}.x.zone"), AttrValue::Str(format!("zone {i}"))),
            _ => (format!("p{i}.x.count"), AttrValue::U64(i as u64)),
        })
        .collect();
    let mut sink = Hdf5Sink::create(&path, None).expect("create");
    sink.start(&channels, &standard_attrs()).expect("start");
    sink.append(&rows(0, 10, channels.len())).expect("append");
    sink.set_group_attrs("summary", &attrs).expect("summary");
    // a second batch overwrites some and adds others
    sink.set_group_attrs(
        "summary",
        &[
            ("p0.x.max_level_db".to_owned(), AttrValue::F64(-1.0)),
            ("extra".to_owned(), AttrValue::U64(7)),
        ],
    )
    .expect("summary again");
    sink.finish(&RunStatus::complete(10)).expect("finish");
    let f = hdf5::File::open(&path).expect("open");
    let g = f.group("summary").expect("/summary");
    let (num, msgs) = header_counts(&g);
    assert_eq!(num, n as u64 + 1, "every attribute is there");
    assert!(
        msgs < 32,
        "{num} attributes in {msgs} header messages: stored in the header, not densely"
    );
    // and they read back
    assert_eq!(
        g.attr("p0.x.max_level_db")
            .expect("a")
            .read_scalar::<f64>()
            .expect("f64"),
        -1.0
    );
    assert_eq!(
        g.attr("p3.x.max_level_db")
            .expect("a")
            .read_scalar::<f64>()
            .expect("f64"),
        1.5
    );
    assert_eq!(str_attr(&g, "p4.x.zone"), "zone 4");
    assert_eq!(
        g.attr("p5999.x.count")
            .expect("a")
            .read_scalar::<u64>()
            .expect("u64"),
        5999
    );
    assert_eq!(
        g.attr("extra")
            .expect("a")
            .read_scalar::<u64>()
            .expect("u64"),
        7
    );
}

#[test]
fn hdf5_file_appears_at_its_path_only_once_its_skeleton_is_flushed() {
    // issue 22 item 9: the file was created at the path and its skeleton first flushed 2 s
    // later, so a writer killed before then left a file HDF5 cannot open. Now it is built
    // beside the path and moved there, flushed, at the first row.
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("t.h5");
    let listing = || {
        let mut v: Vec<String> = std::fs::read_dir(dir.path())
            .expect("ls")
            .map(|e| e.expect("e").file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let channels = test_channels();
    let mut sink = Hdf5Sink::create(&path, Some("a = 1\n")).expect("create");
    sink.start(&channels, &standard_attrs()).expect("start");
    sink.add_table(&[Channel::new(
        "tracking/order1/time",
        "t",
        "s",
        "window time",
    )])
    .expect("table");
    assert!(
        !path.exists(),
        "not at the path before its skeleton is flushed"
    );
    let before = listing();
    assert_eq!(before.len(), 1, "one hidden file being built: {before:?}");
    assert!(before[0].starts_with(".t.h5."), "{before:?}");
    sink.append(&rows(0, 3, channels.len())).expect("append");
    assert_eq!(listing(), ["t.h5"], "published, nothing left beside it");
    drop(sink);
    let f = hdf5::File::open(&path).expect("readable");
    assert!(f.dataset("tracking/order1/time").is_ok());
    assert!(f.dataset("input/case.toml").is_ok());
    assert_eq!(
        f.dataset("time")
            .expect("time")
            .read_raw::<f64>()
            .expect("r")
            .len(),
        3
    );

    // a sink dropped before its first row leaves nothing (an earlier file is untouched)
    std::fs::write(&path, "earlier").expect("write");
    let mut sink = Hdf5Sink::create(&path, None).expect("create");
    sink.start(&channels, &standard_attrs()).expect("start");
    drop(sink);
    assert_eq!(listing(), ["t.h5"]);
    assert_eq!(std::fs::read_to_string(&path).expect("read"), "earlier");
}

/// Check a `simulate` trace left by a killed writer: HDF5 opens it, `complete = false`, and
/// the whole skeleton is there with at least the `steps_written` rows the last flush
/// recorded, all finite at exact times.
fn check_killed_trace(p: &Path) {
    let f = hdf5::File::open(p).unwrap_or_else(|e| panic!("{} unreadable: {e}", p.display()));
    assert!(!cli_common::bool_attr(&f, "complete"));
    let n = cli_common::u64_attr(&f, "steps_written") as usize;
    let t = cli_common::dataset(&f, "time");
    assert!(t.len() >= n, "{} rows < steps_written {n}", t.len());
    for (i, ti) in t.iter().take(n).enumerate() {
        assert!((ti - i as f64 * 1e-3).abs() < 1e-9, "row {i}: {ti}");
    }
    for ds in [
        "body/displacement/x",
        "observe/paw1/acceleration/x",
        "foundation/force/z",
        "tracking/order1/time",
        "input/case.toml",
    ] {
        assert!(f.dataset(ds).is_ok(), "/{ds} missing");
    }
    let x = cli_common::dataset(&f, "observe/paw1/acceleration/x");
    assert!(x.len() >= n && x.iter().take(n).all(|v| v.is_finite()));
}

#[test]
fn simulate_killed_at_its_start_leaves_a_valid_file_or_none() {
    // issue 22 item 9: SIGKILL within the first ~2 s left an unreadable `.incomplete.h5`.
    // The moments are events, not sleeps: at once, as soon as the file exists (polled
    // without pause, three times: the window was short), and once it has grown (rows written).
    use std::time::{Duration, Instant};
    #[derive(Debug, Clone, Copy)]
    enum Moment {
        AtOnce,
        FileExists,
        FileGrew,
    }
    for moment in [
        Moment::AtOnce,
        Moment::FileExists,
        Moment::FileExists,
        Moment::FileExists,
        Moment::FileGrew,
    ] {
        let w = cli_common::Work::new();
        let mut child = w.spawn(&[
            "simulate",
            "cases/paper_machine.toml",
            "--duration",
            "60",
            "-o",
            "o/t.h5",
            "--quiet",
        ]);
        let file = w.path("o/t.incomplete.h5");
        let t0 = Instant::now();
        let mut wait = |cond: &dyn Fn() -> bool| {
            while !cond() {
                assert!(
                    child.try_wait().expect("try_wait").is_none(),
                    "{moment:?}: rheodyn ended first"
                );
                assert!(
                    t0.elapsed() < Duration::from_secs(60),
                    "{moment:?}: timed out"
                );
                std::thread::yield_now();
            }
        };
        match moment {
            Moment::AtOnce => {}
            Moment::FileExists => wait(&|| file.exists()),
            Moment::FileGrew => {
                wait(&|| file.exists());
                let size = std::fs::metadata(&file).map_or(0, |m| m.len());
                wait(&|| std::fs::metadata(&file).is_ok_and(|m| m.len() > size));
            }
        }
        child.kill().expect("SIGKILL");
        let _ = child.wait();
        match moment {
            Moment::AtOnce if !file.exists() => {}
            _ => check_killed_trace(&file),
        }
        assert!(
            !w.path("o/t.h5").exists(),
            "{moment:?}: nothing at the path"
        );
    }
}
