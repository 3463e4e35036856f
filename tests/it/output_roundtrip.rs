//! Round trips through the output layer: CSV, HDF5 (values, layout, attributes, interrupted
//! runs, a killed writer process) and SVG.
//!
//! The SPEC §6 layout of a real `simulate` file is checked against the SPEC's own list in
//! `tests/it/spec_layout.rs`; a file's life (reopened at a mark, valid from its creation,
//! many attributes, killed at its start) in `tests/it/output_lifecycle.rs`.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};

use crate::cli_common;

use cli_common::str_attr;
use hdf5::filters::Filter;
use hdf5::types::{VarLenAscii, VarLenUnicode};
use rheodyn::channel::Channel;
use rheodyn::output::DEFAULT_CHUNK_ROWS;
use rheodyn::output::{
    standard_attrs, write_svg, AttrValue, ChannelSink, CsvSink, Hdf5Sink, OutputError, Panel, Plot,
    RunStatus, Series,
};

fn value(row: usize, col: usize) -> f64 {
    // Varied magnitudes and signs; exact bit patterns are compared.
    let t = row as f64 * 1e-3;
    ((col + 1) as f64 * 7.3 * t).sin() * 10f64.powi(-(col as i32 % 9)) + col as f64 * 1e-17
}

pub(crate) fn rows(from: usize, to: usize, ncol: usize) -> Vec<f64> {
    (from..to)
        .flat_map(|r| (0..ncol).map(move |c| value(r, c)))
        .collect()
}

// ---------------------------------------------------------------------------------------- CSV

#[test]
fn csv_roundtrip_exact() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("out/response.csv");
    let channels = vec![
        Channel::new("f_hz", "f_hz", "Hz", "frequency"),
        Channel::new("body/x", "body.x.amp_m", "m", "amplitude x"),
        Channel::new("paw/z", "paw,1.z.level_db", "dB", "level"),
    ];
    let special = [
        0.1,
        -0.0,
        1e-300,
        5e-324,
        f64::MAX,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        123456789.125,
    ];
    let mut data = rows(0, 50, 3);
    data.extend_from_slice(&special);
    let mut sink = CsvSink::create(&path).expect("create");
    sink.start(&channels, &[]).expect("start");
    sink.append(&data[..30]).expect("append");
    sink.flush().expect("flush");
    sink.append(&data[30..]).expect("append");
    assert!(sink.append(&[1.0]).is_err(), "ragged row must be rejected");
    assert!(!path.exists(), "atomic CSV appears only at finish");
    sink.finish(&RunStatus::complete(53)).expect("finish");

    let text = std::fs::read_to_string(&path).expect("read");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(r#"f_hz,body.x.amp_m,"paw,1.z.level_db""#)
    );
    let back: Vec<f64> = lines
        .flat_map(|l| {
            l.split(',')
                .map(|f| f.parse::<f64>().expect("number"))
                .collect::<Vec<_>>()
        })
        .collect();
    assert_eq!(back.len(), data.len());
    for (a, b) in back.iter().zip(&data) {
        assert!(
            a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
            "{a} != {b}"
        );
    }
    assert!(
        !text.lines().skip(1).any(|l| l.contains('e')),
        "no exponent notation"
    );
    assert!(text.contains(",nan\ninf,-inf,123456789.125\n") && !text.contains("NaN"));
    assert_eq!(
        std::fs::read_dir(path.parent().expect("dir"))
            .expect("ls")
            .count(),
        1
    );
}

#[test]
fn csv_failed_run_keeps_existing_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("t.csv");
    std::fs::write(&path, "old\n").expect("write");
    let ch = [Channel::new("a", "a", "", "")];
    {
        let mut sink = CsvSink::create(&path).expect("create");
        sink.start(&ch, &[]).expect("start");
        sink.append(&[1.0]).expect("append");
        // dropped without finish
    }
    let mut sink = CsvSink::create(&path).expect("create");
    sink.start(&ch, &[]).expect("start");
    sink.finish(&RunStatus::stopped(0, "error"))
        .expect("finish");
    assert_eq!(std::fs::read_to_string(&path).expect("read"), "old\n");
    assert_eq!(
        std::fs::read_dir(dir.path()).expect("ls").count(),
        1,
        "temporaries removed"
    );

    // streaming: rows survive a drop
    let mut sink = CsvSink::create_streaming(&path).expect("create");
    sink.start(&ch, &[]).expect("start");
    sink.append(&[2.5, 3.0]).expect("append");
    drop(sink);
    assert_eq!(std::fs::read_to_string(&path).expect("read"), "a\n2.5\n3\n");
}

#[test]
fn io_errors_are_errors_not_panics() {
    let dir = tempfile::tempdir().expect("tempdir");
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, "x").expect("write");
    let bad = blocker.join("sub/out.h5");
    let e = Hdf5Sink::create(&bad, None).expect_err("must fail");
    assert!(e.to_string().contains("sub"), "{e}");
    assert!(matches!(
        CsvSink::create(&blocker.join("a.csv")),
        Err(OutputError::Io { .. })
    ));
    let plot = Plot {
        title: "t".into(),
        x_label: "x".into(),
        panels: vec![],
        ..Plot::default()
    };
    assert!(write_svg(&plot, &blocker.join("p.svg")).is_err());
}

// --------------------------------------------------------------------------------------- HDF5

pub(crate) fn test_channels() -> Vec<Channel> {
    vec![
        Channel::new("time", "time", "s", "time"),
        Channel::new("rotor/speed_hz", "rotor.speed_hz", "Hz", "rotor speed"),
        Channel::new("body/displacement/x", "body.x", "m", "body displacement x"),
        Channel::new(
            "body/acceleration/z",
            "body.az",
            "m s⁻²",
            "body acceleration z (µ-level)",
        ),
    ]
}

#[test]
fn hdf5_roundtrip_layout_and_attributes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("out/sim.h5");
    let toml = "[body]\nmass = 1200.0 # kg, Ü\n";
    let channels = test_channels();
    let nc = channels.len();
    let mut sink = Hdf5Sink::create(&path, Some(toml)).expect("create");
    let mut attrs = standard_attrs();
    attrs.push(("dt_s".into(), AttrValue::F64(1e-4)));
    attrs.push(("every".into(), AttrValue::U64(10)));
    attrs.push(("history".into(), "fast".into()));
    attrs.push(("tolerance".into(), AttrValue::F64(1e-10)));
    sink.start(&channels, &attrs).expect("start");
    assert!(
        sink.start(&channels, &attrs).is_err(),
        "second start rejected"
    );
    let total = 3 * DEFAULT_CHUNK_ROWS + 123;
    let cuts = [0, 1, 1000, 4096, 4097, 9000, 9001, total];
    for w in cuts.windows(2) {
        sink.append(&rows(w[0], w[1], nc)).expect("append");
        sink.flush().expect("flush");
        // In the writing process the file must be reopened with the writer's locking flag.
        let f = hdf5::File::with_options()
            .with_fapl(|fapl| fapl.file_locking(false))
            .open(&path)
            .expect("reopen while writing");
        assert_eq!(
            f.attr("steps_written")
                .expect("attr")
                .read_scalar::<u64>()
                .expect("u64"),
            w[1] as u64
        );
        assert_eq!(f.dataset("time").expect("time").shape(), vec![w[1]]);
    }
    sink.set_attr("every", AttrValue::U64(20))
        .expect("overwrite");
    sink.set_attr("every", AttrValue::U64(10))
        .expect("overwrite");
    sink.set_attr("history", AttrValue::Str("fast".into()))
        .expect("overwrite");
    sink.set_attr("note", AttrValue::F64(1.0)).expect("attr");
    sink.set_attr("note", AttrValue::Str("retyped".into()))
        .expect("retype attr");
    sink.finish(&RunStatus {
        complete: true,
        stop_reason: None,
        steps_written: total as u64,
    })
    .expect("finish");
    assert!(
        sink.append(&rows(0, 1, nc)).is_err(),
        "append after finish rejected"
    );

    let f = hdf5::File::open(&path).expect("open");
    for (c, ch) in channels.iter().enumerate() {
        let ds = f.dataset(&ch.path).expect("dataset");
        assert_eq!(ds.shape(), vec![total]);
        assert!(ds.is_chunked() && ds.is_resizable());
        assert_eq!(ds.chunk(), Some(vec![DEFAULT_CHUNK_ROWS]));
        let filters = ds.filters();
        assert!(
            filters.contains(&Filter::Shuffle) && filters.contains(&Filter::Deflate(1)),
            "{filters:?}"
        );
        assert_eq!(
            filters.iter().position(|f| *f == Filter::Shuffle),
            Some(0),
            "shuffle before deflate"
        );
        assert_eq!(
            ds.dtype().expect("dtype"),
            hdf5::Datatype::from_type::<f64>().expect("f64")
        );
        let back = ds.read_raw::<f64>().expect("read");
        for (r, v) in back.iter().enumerate() {
            assert_eq!(v.to_bits(), value(r, c).to_bits(), "{} row {r}", ch.path);
        }
        let units = ds.attr("units").expect("units");
        let units: VarLenAscii = units.read_scalar().expect("units is ASCII");
        assert_eq!(
            units.as_str(),
            if c == 3 { "m s-2" } else { ch.units.as_str() }
        );
        let ln: VarLenAscii = ds
            .attr("long_name")
            .expect("long_name")
            .read_scalar()
            .expect("ASCII");
        assert!(ln.as_str().is_ascii());
    }
    assert_eq!(
        VarLenAscii::from_ascii("body acceleration z (u-level)").expect("ascii"),
        f.dataset("body/acceleration/z")
            .expect("ds")
            .attr("long_name")
            .expect("a")
            .read_scalar::<VarLenAscii>()
            .expect("s")
    );
    assert!(f
        .attr("complete")
        .expect("complete")
        .read_scalar::<bool>()
        .expect("bool"));
    assert_eq!(
        f.attr("steps_written")
            .expect("attr")
            .read_scalar::<u64>()
            .expect("u64"),
        total as u64
    );
    assert!(
        f.attr("stop_reason").is_err(),
        "no stop_reason on a clean run"
    );
    assert_eq!(
        f.attr("every")
            .expect("every")
            .read_scalar::<u64>()
            .expect("u64"),
        10
    );
    assert_eq!(
        f.attr("dt_s")
            .expect("dt")
            .read_scalar::<f64>()
            .expect("f64"),
        1e-4
    );
    assert_eq!(str_attr(&f, "history"), "fast");
    assert_eq!(str_attr(&f, "note"), "retyped");
    assert_eq!(str_attr(&f, "software"), "rheodyn");
    assert_eq!(str_attr(&f, "version"), env!("CARGO_PKG_VERSION"));
    assert_eq!(str_attr(&f, "created_utc").len(), 20);
    let case = f.dataset("input/case.toml").expect("case.toml");
    assert!(case.is_scalar());
    assert_eq!(
        case.read_scalar::<VarLenUnicode>()
            .expect("string")
            .as_str(),
        toml
    );
}

#[test]
fn hdf5_drop_without_finish_leaves_readable_incomplete_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("dropped.h5");
    let channels = test_channels();
    let n = DEFAULT_CHUNK_ROWS + 904;
    {
        let mut sink = Hdf5Sink::create(&path, None).expect("create");
        sink.start(&channels, &standard_attrs()).expect("start");
        sink.append(&rows(0, n, channels.len())).expect("append");
        assert_eq!(sink.rows_appended(), n as u64);
    }
    let f = hdf5::File::open(&path).expect("readable");
    assert!(!f
        .attr("complete")
        .expect("complete")
        .read_scalar::<bool>()
        .expect("bool"));
    assert_eq!(
        f.attr("steps_written")
            .expect("attr")
            .read_scalar::<u64>()
            .expect("u64"),
        n as u64
    );
    assert!(!str_attr(&f, "stop_reason").is_empty());
    let x = f
        .dataset("body/displacement/x")
        .expect("ds")
        .read_raw::<f64>()
        .expect("read");
    assert_eq!(x.len(), n);
    assert_eq!(x[n - 1].to_bits(), value(n - 1, 2).to_bits());
}

#[test]
fn hdf5_stopped_run_records_reason() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("stopped.h5");
    let channels = test_channels();
    let mut sink = Hdf5Sink::create(&path, None)
        .expect("create")
        .with_chunk_rows(16);
    sink.start(&channels, &[]).expect("start");
    sink.append(&rows(0, 100, channels.len())).expect("append");
    sink.finish(&RunStatus::stopped(100, "interrupted (SIGINT)"))
        .expect("finish");
    drop(sink);
    let f = hdf5::File::open(&path).expect("open");
    assert!(!f
        .attr("complete")
        .expect("complete")
        .read_scalar::<bool>()
        .expect("bool"));
    assert_eq!(str_attr(&f, "stop_reason"), "interrupted (SIGINT)");
    let ds = f.dataset("time").expect("time");
    assert_eq!(ds.chunk(), Some(vec![16]));
    assert_eq!(ds.shape(), vec![100]);
}

#[test]
fn hdf5_misuse_is_an_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut sink = Hdf5Sink::create(&dir.path().join("m.h5"), None).expect("create");
    assert!(sink.append(&[1.0]).is_err(), "append before start");
    assert!(sink.start(&[], &[]).is_err(), "no channels");
    let dup = [
        Channel::new("a", "a", "", ""),
        Channel::new("a", "b", "", ""),
    ];
    assert!(sink.start(&dup, &[]).is_err(), "duplicate paths");
    let ch = test_channels();
    sink.start(&ch, &[]).expect("start");
    assert!(sink.append(&[1.0, 2.0, 3.0]).is_err(), "ragged");
    sink.finish(&RunStatus::complete(0)).expect("finish");
    assert!(
        sink.finish(&RunStatus::complete(0)).is_err(),
        "double finish"
    );
}

/// Child side of `hdf5_killed_writer_leaves_flushed_rows`, which runs it (`--ignored --exact`)
/// with `RHEODYN_CHILD_H5` set: ignored in every other run, and a failure when run without it.
#[test]
#[ignore = "the child process of hdf5_killed_writer_leaves_flushed_rows, run by it"]
fn child_writer_process() {
    let path = std::env::var("RHEODYN_CHILD_H5").expect(
        "RHEODYN_CHILD_H5 names the file to write: this is the child of hdf5_killed_writer_leaves_flushed_rows, run it through that test",
    );
    let channels = test_channels();
    let nc = channels.len();
    let mut sink = Hdf5Sink::create(Path::new(&path), Some("a = 1\n")).expect("create");
    sink.start(&channels, &standard_attrs()).expect("start");
    sink.append(&rows(0, 5000, nc)).expect("append");
    sink.flush().expect("flush");
    println!("FLUSHED 5000");
    // More rows, two of them whole chunks written to the file, never flushed.
    sink.append(&rows(5000, 5000 + 2 * DEFAULT_CHUNK_ROWS + 7, nc))
        .expect("append");
    println!("UNFLUSHED");
    // Wait to be killed; give up (without finishing) after a minute so nothing hangs.
    std::thread::sleep(std::time::Duration::from_secs(60));
    std::process::exit(3);
}

#[test]
fn hdf5_killed_writer_leaves_flushed_rows() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("killed.h5");
    let exe = std::env::current_exe().expect("test binary");
    // the harness names a test by its module path without the crate (`output_roundtrip::…`
    // in the one integration-test binary), and `--exact` wants that full name
    let child_test = match module_path!().split_once("::") {
        Some((_, module)) => format!("{module}::child_writer_process"),
        None => "child_writer_process".to_owned(),
    };
    let mut child = Command::new(exe)
        .args([
            "--exact",
            child_test.as_str(),
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("RHEODYN_CHILD_H5", &path)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("spawn child");
    let stdout = child.stdout.take().expect("stdout");
    let mut lines = BufReader::new(stdout).lines();
    let mut wait_for = |tag: &str| loop {
        match lines.next() {
            Some(Ok(l)) if l.contains(tag) => break,
            Some(Ok(_)) => continue,
            other => panic!("child ended before {tag}: {other:?}"),
        }
    };
    let check = |p: &Path, at_least: usize| {
        let f = hdf5::File::open(p).expect("readable by another process");
        assert!(!f
            .attr("complete")
            .expect("complete")
            .read_scalar::<bool>()
            .expect("bool"));
        assert_eq!(
            f.attr("steps_written")
                .expect("attr")
                .read_scalar::<u64>()
                .expect("u64"),
            5000
        );
        for (c, ch) in test_channels().iter().enumerate() {
            let v = f
                .dataset(&ch.path)
                .expect("ds")
                .read_raw::<f64>()
                .expect("read");
            assert!(v.len() >= at_least, "{}: {} rows", ch.path, v.len());
            for (r, x) in v.iter().enumerate().take(5000) {
                assert_eq!(x.to_bits(), value(r, c).to_bits());
            }
        }
    };
    wait_for("FLUSHED");
    check(&path, 5000); // the writer is alive and holds the file open
    wait_for("UNFLUSHED");
    child.kill().expect("SIGKILL");
    let _ = child.wait();
    check(&path, 5000);
}

// ---------------------------------------------------------------------------------------- SVG

/// Minimal well-formedness: every tag closed in order, attribute quotes balanced.
fn assert_balanced(svg: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find('<') {
        let j = rest[i..].find('>').expect("unterminated tag") + i;
        let tag = &rest[i + 1..j];
        assert_eq!(tag.matches('"').count() % 2, 0, "quotes in <{tag}>");
        assert!(!tag.contains('<'), "'<' inside a tag");
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(
                stack.pop().as_deref(),
                Some(name.trim()),
                "closing </{name}>"
            );
        } else if !tag.ends_with('/') && !tag.starts_with('?') && !tag.starts_with('!') {
            stack.push(tag.split_whitespace().next().expect("tag name").to_owned());
        }
        rest = &rest[j + 1..];
    }
    assert!(stack.is_empty(), "unclosed {stack:?}");
    // text between tags has no raw '&' that is not an entity
    for (k, _) in svg.match_indices('&') {
        let ent = &svg[k..(k + 6).min(svg.len())];
        assert!(
            ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"]
                .iter()
                .any(|e| ent.starts_with(e)),
            "raw & at {k}"
        );
    }
}

#[test]
fn svg_plot_labels_balance_and_decimation() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("plots/run.svg");
    let n = 1_000_000;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 1e-5).collect();
    let mut y1: Vec<f64> = t
        .iter()
        .map(|&t| (2.0 * std::f64::consts::PI * 49.0 * t).sin() * 1e-6)
        .collect();
    y1[500_000] = f64::NAN;
    let y2: Vec<f64> = t
        .iter()
        .map(|&t| (2.0 * std::f64::consts::PI * 3.0 * t).cos() * 2e-6)
        .collect();
    let speed: Vec<f64> = t.iter().map(|&t| 48.0 + 0.3 * t).collect();
    let plot = Plot {
        title: "Run-up <48 & 51 Hz>".into(),
        x_label: "time, s".into(),
        panels: vec![
            Panel {
                y_label: "displacement, m".into(),
                series: vec![
                    Series {
                        label: "body.x".into(),
                        x: t.clone(),
                        y: y1,
                        ..Series::default()
                    },
                    Series {
                        label: "paw \"A\".z".into(),
                        x: t.clone(),
                        y: y2,
                        ..Series::default()
                    },
                ],
                ..Panel::default()
            },
            Panel {
                y_label: "speed, Hz".into(),
                series: vec![Series {
                    label: "rotor".into(),
                    x: t,
                    y: speed,
                    ..Series::default()
                }],
                ..Panel::default()
            },
        ],
        ..Plot::default()
    };
    write_svg(&plot, &path).expect("write svg");
    let svg = std::fs::read_to_string(&path).expect("read");
    assert!(svg.starts_with("<svg"));
    assert!(svg.trim_end().ends_with("</svg>"));
    for label in [
        "Run-up &lt;48 &amp; 51 Hz&gt;",
        "time, s",
        "displacement, m",
        "speed, Hz",
        "body.x",
        "paw &quot;A&quot;.z",
        "rotor",
    ] {
        assert!(svg.contains(label), "missing {label}");
    }
    assert_balanced(&svg);
    let size = std::fs::metadata(&path).expect("meta").len();
    assert!(size < 300_000, "SVG is {size} bytes");
    // the NaN split the first series into two subpaths
    let first_path = svg.split("<path ").nth(1).expect("a path");
    assert_eq!(
        first_path
            .split(" d=\"")
            .nth(1)
            .and_then(|d| d.split('"').next())
            .expect("d")
            .matches('M')
            .count(),
        2
    );
    eprintln!("1e6-point x 3 series SVG: {size} bytes");
}

#[test]
fn svg_degenerate_inputs() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("empty.svg");
    let plot = Plot {
        title: String::new(),
        x_label: String::new(),
        panels: vec![
            Panel {
                y_label: "none".into(),
                series: vec![],
                ..Panel::default()
            },
            Panel {
                y_label: "flat".into(),
                series: vec![Series {
                    label: "c".into(),
                    x: vec![1.0],
                    y: vec![5.0],
                    ..Series::default()
                }],
                ..Panel::default()
            },
            Panel {
                y_label: "all nan".into(),
                series: vec![Series {
                    label: String::new(),
                    x: vec![0.0, 1.0],
                    y: vec![f64::NAN; 2],
                    ..Series::default()
                }],
                ..Panel::default()
            },
        ],
        ..Plot::default()
    };
    write_svg(&plot, &path).expect("write");
    let svg = std::fs::read_to_string(&path).expect("read");
    assert_balanced(&svg);
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
}
