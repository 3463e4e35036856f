//! End-to-end tests of the `rheodyn` command line (SPEC §5–§6): every command is run as a
//! child process in a temporary working directory holding a copy of `cases/`, so that the
//! `out/<case-stem>.<ext>` defaults land there.
//!
//! This file: `check` on every shipped case; bad input (exit 2, message naming file:line:column
//! and key, nothing written and an existing output kept); the `response`, `modes` and `tune`
//! tables (CSV column layout, HDF5, SVG); the `simulate` HDF5 layout and CSV. How a run ends
//! (a signal, progress lines, a blow-up) is in `cli_run_end`, the file against the SPEC §6
//! layout in `spec_layout`.

use crate::cli_common;

use std::path::Path;

use hdf5::types::VarLenUnicode;

use cli_common::*;
// --------------------------------------------------------------------------------- check

#[test]
fn check_every_shipped_case() {
    let w = Work::new();
    // (case, coordinates, materials with their ∫R when pinned)
    type Expect<'a> = (&'a str, &'a [&'a str], &'a [(&'a str, &'a str)]);
    let one_mass: &[&str] = &[
        "x", "y", "z", "rx", "ry", "rz", "A1.1", "A2.1", "A3.1", "A4.1",
    ];
    let two_mass: &[&str] = &[
        "x", "y", "z", "rx", "ry", "rz", "A1.1", "A1.2", "A2.1", "A2.2", "A3.1", "A3.2", "A4.1",
        "A4.2",
    ];
    let paper_materials: &[(&str, &str)] = &[("mount", "0.128364"), ("absorber", "0.023414")];
    let expect: [Expect; 9] = [
        ("paper_machine_startup", one_mass, paper_materials),
        ("paper_machine_startup_two_mass", two_mass, paper_materials),
        (
            "instrument_shock",
            &["x", "y", "z", "rx", "ry", "rz"],
            &[("elastomer", "0.293024")],
        ),
        (
            "paper_machine",
            &[
                "x", "y", "z", "rx", "ry", "rz", "A1.1", "A2.1", "A3.1", "A4.1",
            ],
            &[("mount", "0.128364"), ("absorber", "0.023414")],
        ),
        (
            "paper_machine_3dof",
            &["x", "ry", "rz", "A1.1", "A2.1", "A3.1", "A4.1"],
            &[("mount", "0.128364"), ("absorber", "0.023414")],
        ),
        ("sdof", &["x"], &[("spring", "")]),
        ("sdof_multi_term", &["x"], &[("spring", "0.266470")]),
        (
            "skid_datasheet",
            &["x", "y", "z", "rx", "ry", "rz", "DE.1"],
            &[("mount", ""), ("absorber_rubber", "0.120000")],
        ),
        (
            "two_mass_absorber",
            &[
                "x", "y", "z", "rx", "ry", "rz", "A1.1", "A1.2", "A2.1", "A2.2", "A3.1", "A3.2",
                "A4.1", "A4.2",
            ],
            &[("mount", "0.128364"), ("absorber", "0.023414")],
        ),
    ];
    // the list covers every case shipped in cases/ (a new case cannot be left out)
    let mut shipped: Vec<String> =
        std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("cases"))
            .expect("cases/")
            .filter_map(|e| {
                let p = e.expect("entry").path();
                (p.extension()? == "toml")
                    .then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
            })
            .collect();
    shipped.sort();
    let mut listed: Vec<String> = expect.iter().map(|e| e.0.to_string()).collect();
    listed.sort();
    assert_eq!(
        listed, shipped,
        "check_every_shipped_case must list every cases/*.toml"
    );
    for (case, coords, materials) in expect {
        let out = w.ok(&["check", &format!("cases/{case}.toml")]);
        let ctx = format!("check {case}:\n{out}");
        assert!(
            out.contains(&format!(
                "coordinates ({}): {}",
                coords.len(),
                coords.join(", ")
            )),
            "{ctx}"
        );
        assert!(out.contains("body: mass "), "{ctx}");
        assert!(out.contains(" kg"), "{ctx}");
        assert!(out.contains("materials:"), "{ctx}");
        for (m, integral) in materials {
            let line = out
                .lines()
                .find(|l| l.trim_start().starts_with(&format!("{m}: ")))
                .unwrap_or_else(|| panic!("material {m} not listed\n{ctx}"));
            assert!(line.contains("∫R"), "{line}");
            let value = line.rsplit("= ").next().expect("value");
            assert!(is_number(value), "∫R value {value:?} in {line}");
            let v = num(value);
            assert!(v > 0.0 && v < 1.0, "0 < ∫R < 1: {line}");
            if !integral.is_empty() {
                assert_eq!(value, *integral, "{line}");
            }
        }
        // elastic natural frequencies: one row per coordinate, positive and finite
        let header = out
            .lines()
            .position(|l| l.starts_with("elastic natural frequencies"))
            .unwrap_or_else(|| panic!("no elastic natural frequencies\n{ctx}"));
        let rows: Vec<&str> = out.lines().skip(header + 2).take(coords.len()).collect();
        for (i, r) in rows.iter().enumerate() {
            let f: Vec<&str> = r.split_whitespace().collect();
            assert_eq!(f[0], (i + 1).to_string(), "mode number in {r:?}\n{ctx}");
            assert!(num(f[1]) > 0.0 && num(f[2]) > 0.0, "{r:?}");
            assert!(coords.contains(&f[3]), "dominant coordinate in {r:?}");
        }
        let next = out.lines().nth(header + 2 + coords.len()).unwrap_or("");
        assert!(
            !next
                .trim_start()
                .starts_with(&(coords.len() + 1).to_string()),
            "more elastic modes than coordinates\n{ctx}"
        );
    }

    // the paper machine in detail
    let out = w.ok(&["check", "cases/paper_machine.toml"]);
    assert!(out.contains("body: mass 350 kg"), "{out}");
    assert!(
        out.contains("absorber masses: 36 kg in 4 absorbers; total moving mass 386 kg"),
        "{out}"
    );
    assert!(
        out.contains("mount: rzhanitsyn-koltunov A = 0.01, alpha = 0.1, beta = 0.05"),
        "{out}"
    );
    let stages: Vec<&str> = out
        .lines()
        .filter(|l| l.trim_start().starts_with("stage 1:"))
        .collect();
    assert_eq!(stages.len(), 4, "{out}");
    for s in stages {
        assert!(
            s.contains("mass 9 kg, stiffness 9.013889e5 N/m (from tuned_hz = 50 Hz)"),
            "{s}"
        );
    }
    // the two-mass chains: two stages per absorber
    let out = w.ok(&["check", "cases/two_mass_absorber.toml"]);
    assert_eq!(
        out.matches("(from tuned_hz = 70.71 Hz)").count(),
        8,
        "{out}"
    );
    // a single spring: f = √(k/m)/2π = √(1e5/100)/2π = 5.0329 Hz
    let out = w.ok(&["check", "cases/sdof.toml"]);
    let row = out
        .lines()
        .find(|l| l.split_whitespace().next() == Some("1"))
        .expect("mode row");
    assert_eq!(row.split_whitespace().nth(1), Some("5.0329"), "{out}");
}

// ----------------------------------------------------------------------------- bad input

/// The stderr of a rejected case must name the file, line:column and the key.
fn assert_located(stderr: &str, file: &str, line: usize, column: usize, key: &str) {
    assert!(
        stderr.contains(&format!("{file}:{line}:{column}")),
        "message must name {file}:{line}:{column}:\n{stderr}"
    );
    assert!(
        stderr.contains(&format!("`{key}`")),
        "message must name the key {key}:\n{stderr}"
    );
}

#[test]
fn bad_input_response_keeps_existing_output() {
    let w = Work::new();
    w.write("out/paper_machine.csv", SENTINEL);
    // a broken copy with the same stem, so its default output is the sentinel too
    let (text, line, column) = edited_paper(
        "stiffness = [1.2951e6, 6.0e5, 6.0e5]\nmaterial = \"mount\"\n[[support]]\nname = \"paw2\"",
        "stifness = [1.2951e6, 6.0e5, 6.0e5]\nmaterial = \"mount\"\n[[support]]\nname = \"paw2\"",
    );
    w.write("bad/paper_machine.toml", &text);
    let e = w.fails(&["response", "bad/paper_machine.toml"], EXIT_BAD_INPUT);
    // unknown keys are named bare (serde reports the field, not its table path)
    assert_located(&e, "bad/paper_machine.toml", line, column, "stifness");
    assert!(e.contains("stiffness"), "nearest valid key suggested:\n{e}");

    // an invalid value: α outside (0, 1]
    let (text, line, _) = edited_paper("alpha = 0.1", "alpha = 1.5");
    w.write("bad/paper_machine.toml", &text);
    let e = w.fails(&["response", "bad/paper_machine.toml"], EXIT_BAD_INPUT);
    assert!(
        e.contains(&format!("bad/paper_machine.toml:{line}:")),
        "{e}"
    );
    assert!(e.contains("`materials.mount.alpha`"), "{e}");

    let case = "cases/paper_machine.toml";
    for (args, says) in [
        (vec!["--points", "0"], "--points 0"),
        (vec!["--order", "7"], "--order 7"),
        (vec!["-o", "x.txt"], "x.txt"),
        (vec!["--from", "60", "--to", "5"], "--from 60 --to 5"),
        (vec!["--from=-5"], "--from -5"),
        (vec!["--from", "-5", "--to", "-1"], "--from -5 --to -1"),
        (vec!["--from", "nan"], "--from NaN"),
        (vec!["--plot", "x.png"], "x.png"),
        (vec!["-o", "x.txt", "--plot", "x.png"], "x.txt"),
        (vec!["--bare"], "--plot"), // clap: --bare requires --plot
        (vec!["--points", "many"], "--points"), // clap: not a number
    ] {
        let mut a = vec!["response", case];
        a.extend(&args);
        let e = w.fails(&a, EXIT_BAD_INPUT);
        assert!(
            e.contains(says),
            "{args:?}: message should mention {says:?}:\n{e}"
        );
    }
    for (args, out) in [
        (
            vec!["response", case, "--points", "0", "-o", "r.csv"],
            "r.csv",
        ),
        (vec!["response", case, "--order", "7", "-o", "r.h5"], "r.h5"),
        (
            vec!["response", case, "-o", "r.csv", "--plot", "r.png"],
            "r.csv",
        ),
    ] {
        w.fails(&args, EXIT_BAD_INPUT);
        assert!(!w.path(out).exists(), "{args:?} created {out}");
    }
    assert_eq!(w.read("out/paper_machine.csv"), SENTINEL);
    assert_eq!(w.listing("out"), ["paper_machine.csv"]);
    assert!(!w.path("x.txt").exists() && !w.path("x.png").exists());
    let top = w.listing(".");
    assert_eq!(top, ["bad", "cases", "out"], "stray files: {top:?}");
}

#[test]
fn bad_input_simulate_keeps_existing_output() {
    let w = Work::new();
    w.write("out/paper_machine.h5", SENTINEL);
    let (text, line, _) = edited_paper("dt = 1e-4", "dt = -1e-4");
    w.write("bad/paper_machine.toml", &text);
    let e = w.fails(&["simulate", "bad/paper_machine.toml"], EXIT_BAD_INPUT);
    assert!(
        e.contains(&format!("bad/paper_machine.toml:{line}:")),
        "{e}"
    );
    assert!(e.contains("`time.dt`"), "{e}");
    let (text, line, column) = edited_paper("every = 10", "evry = 10");
    w.write("bad/paper_machine.toml", &text);
    let e = w.fails(&["simulate", "bad/paper_machine.toml"], EXIT_BAD_INPUT);
    assert_located(&e, "bad/paper_machine.toml", line, column, "evry");

    let case = "cases/paper_machine.toml";
    for (args, says) in [
        (vec!["--dt=-1"], "--dt -1"),
        (
            vec!["--dt", "-1"],
            "--dt -1: the time step must be finite and > 0",
        ),
        (vec!["--dt", "0"], "--dt 0"),
        (vec!["--dt", "inf"], "--dt inf"),
        (vec!["--duration", "0"], "--duration 0"),
        (vec!["--duration=-3"], "--duration -3"),
        (vec!["--every", "0"], "--every 0"),
        (vec!["--tolerance", "2"], "--tolerance 2"),
        (vec!["--speed", "0"], "--speed 0"),
        (vec!["--speed", "-50"], "--speed -50"),
        (vec!["--history", "slow"], "slow"),
        (vec!["--dt", "1e-12", "--duration", "1e6"], "1e10"),
        (vec!["-o", "x.txt"], "x.txt"),
        (vec!["-o", "x"], "unsupported file type"),
        (vec!["--plot", "x.png"], "x.png"),
    ] {
        let mut a = vec!["simulate", case];
        a.extend(&args);
        let e = w.fails(&a, EXIT_BAD_INPUT);
        assert!(
            e.contains(says),
            "{args:?}: message should mention {says:?}:\n{e}"
        );
    }
    for (args, out) in [
        (vec!["simulate", case, "--dt=-1", "-o", "s.h5"], "s.h5"),
        (
            vec!["simulate", case, "--duration", "0", "-o", "s.csv"],
            "s.csv",
        ),
        (
            vec!["simulate", case, "-o", "s.h5", "--plot", "s.png"],
            "s.h5",
        ),
    ] {
        w.fails(&args, EXIT_BAD_INPUT);
        assert!(!w.path(out).exists(), "{args:?} created {out}");
    }
    assert_eq!(w.read("out/paper_machine.h5"), SENTINEL);
    assert_eq!(w.listing("out"), ["paper_machine.h5"]);
    assert_eq!(w.listing("."), ["bad", "cases", "out"]);
}

#[test]
fn bad_input_tune_and_modes_keep_existing_output() {
    let w = Work::new();
    w.write("out/paper_machine.tune.csv", SENTINEL);
    w.write("out/paper_machine.modes.csv", SENTINEL);
    w.write("out/sdof.tune.csv", SENTINEL);
    let case = "cases/paper_machine.toml";
    for (args, says) in [
        (vec!["--band", "52:48"], "--band 52:48"),
        (vec!["--band", "abc"], "--band abc"),
        (vec!["--band", "48:"], "--band 48:"),
        (vec!["--band", "0:5"], "--band 0:5"),
        (
            vec!["--band", "48:51.25", "--search", "53:49"],
            "--search 53:49",
        ),
        (vec!["--band", "48:51.25", "--order", "7"], "--order 7"),
        (vec!["--band", "48:51.25", "-o", "t.h5"], "t.h5"),
        (vec!["--band", "48:51.25", "--plot", "t.png"], "t.png"),
        (vec![], "--band"), // clap: required
    ] {
        let mut a = vec!["tune", case];
        a.extend(&args);
        let e = w.fails(&a, EXIT_BAD_INPUT);
        assert!(
            e.contains(says),
            "{args:?}: message should mention {says:?}:\n{e}"
        );
    }
    // nothing to tune
    let e = w.fails(
        &["tune", "cases/sdof.toml", "--band", "2:4"],
        EXIT_BAD_INPUT,
    );
    assert!(e.contains("absorber"), "{e}");
    // broken case
    let (text, line, _) = edited_paper(
        "tuned_hz = [50.0]\nmaterial = \"absorber\"\n[[absorber]]\nname = \"A2\"",
        "tuned_hz = [-50.0]\nmaterial = \"absorber\"\n[[absorber]]\nname = \"A2\"",
    );
    w.write("bad/paper_machine.toml", &text);
    let e = w.fails(
        &["tune", "bad/paper_machine.toml", "--band", "48:51.25"],
        EXIT_BAD_INPUT,
    );
    assert!(
        e.contains(&format!("bad/paper_machine.toml:{line}:")),
        "{e}"
    );
    assert!(e.contains("`absorber[1].tuned_hz`"), "{e}");

    // modes
    let e = w.fails(&["modes", "bad/paper_machine.toml"], EXIT_BAD_INPUT);
    assert!(
        e.contains(&format!("bad/paper_machine.toml:{line}:")),
        "{e}"
    );
    let e = w.fails(&["modes", case, "-o", "m.h5"], EXIT_BAD_INPUT);
    assert!(e.contains("m.h5"), "{e}");
    let e = w.fails(&["modes", case, "-o", "m.txt"], EXIT_BAD_INPUT);
    assert!(e.contains("m.txt"), "{e}");
    // check rejects the broken case too
    let e = w.fails(&["check", "bad/paper_machine.toml"], EXIT_BAD_INPUT);
    assert!(
        e.contains(&format!("bad/paper_machine.toml:{line}:")),
        "{e}"
    );

    for f in [
        "paper_machine.tune.csv",
        "paper_machine.modes.csv",
        "sdof.tune.csv",
    ] {
        assert_eq!(w.read(&format!("out/{f}")), SENTINEL, "{f}");
    }
    assert_eq!(
        w.listing("out"),
        [
            "paper_machine.modes.csv",
            "paper_machine.tune.csv",
            "sdof.tune.csv"
        ]
    );
    assert_eq!(w.listing("."), ["bad", "cases", "out"]);
}

#[test]
fn missing_case_and_unknown_flags() {
    let w = Work::new();
    for cmd in ["check", "response", "modes", "simulate"] {
        let e = w.fails(&[cmd, "cases/nope.toml"], EXIT_BAD_INPUT);
        assert!(e.contains("cases/nope.toml"), "{cmd}: {e}");
    }
    let e = w.fails(
        &["tune", "cases/nope.toml", "--band", "48:51"],
        EXIT_BAD_INPUT,
    );
    assert!(e.contains("cases/nope.toml"), "{e}");
    // a directory is not a case file
    w.fails(&["check", "cases"], EXIT_BAD_INPUT);
    // clap errors
    let e = w.fails(
        &["response", "cases/paper_machine.toml", "--frobnicate"],
        EXIT_BAD_INPUT,
    );
    assert!(e.contains("--frobnicate"), "{e}");
    w.fails(&["frobnicate"], EXIT_BAD_INPUT);
    w.fails(&[], EXIT_BAD_INPUT);
    w.fails(&["response"], EXIT_BAD_INPUT);
    // --help and --version are not errors
    assert!(w.ok(&["--help"]).contains("simulate"));
    assert!(w.ok(&["--version"]).contains(env!("CARGO_PKG_VERSION")));
    assert!(!w.path("out").exists());
}

// ------------------------------------------------------------------------------ simulate

/// The trace datasets of SPEC §6 for a case whose supports act along x, y and z.
pub(crate) fn channel_paths(
    observers: &[&str],
    absorbers: &[&str],
    supports: &[&str],
) -> Vec<String> {
    let mut v = vec![
        "/time".to_string(),
        "/rotor/speed_hz".into(),
        "/rotor/phase_rad".into(),
    ];
    for kind in ["displacement", "velocity", "acceleration"] {
        for d in ["x", "y", "z", "rx", "ry", "rz"] {
            v.push(format!("/body/{kind}/{d}"));
        }
    }
    for a in absorbers {
        v.push(format!("/absorbers/{a}/displacement"));
    }
    for o in observers {
        for kind in ["displacement", "velocity", "acceleration"] {
            for ax in ["x", "y", "z"] {
                v.push(format!("/observe/{o}/{kind}/{ax}"));
            }
        }
    }
    for s in supports {
        for ax in ["x", "y", "z"] {
            v.push(format!("/supports/{s}/force/{ax}"));
        }
    }
    if !supports.is_empty() {
        for ax in ["x", "y", "z"] {
            v.push(format!("/foundation/force/{ax}"));
        }
    }
    for a in absorbers {
        v.push(format!("/absorbers/{a}/stroke"));
    }
    v
}

pub(crate) const PAWS: [&str; 4] = ["paw1", "paw2", "paw3", "paw4"];

#[test]
fn simulate_hdf5_layout_csv_and_plot() {
    let w = Work::new();
    let case_text = w.read("cases/paper_machine.toml");
    let out = w.ok(&[
        "simulate",
        "cases/paper_machine.toml",
        "--duration",
        "0.2",
        "-o",
        "s.h5",
        "--plot",
        "s.svg",
    ]);
    assert!(out.contains("completed"), "{out}");
    let f = open_h5(&w.path("s.h5"));
    // root attributes
    assert_eq!(str_attr(&f, "software"), "rheodyn");
    assert_eq!(str_attr(&f, "version"), env!("CARGO_PKG_VERSION"));
    assert_eq!(str_attr(&f, "format_version"), "1.0");
    let created = str_attr(&f, "created_utc");
    assert_eq!(created.len(), 20, "{created}");
    assert!(
        created.ends_with('Z') && created.as_bytes()[10] == b'T',
        "{created}"
    );
    let cl = str_attr(&f, "command_line");
    assert!(
        cl.contains("simulate") && cl.contains("cases/paper_machine.toml") && cl.contains("0.2"),
        "{cl}"
    );
    assert_eq!(f64_attr(&f, "dt_s"), 1e-4);
    assert_eq!(u64_attr(&f, "every"), 10);
    assert_eq!(str_attr(&f, "history"), "fast");
    assert_eq!(f64_attr(&f, "tolerance"), 1e-10);
    let steps = 2000u64;
    assert_eq!(u64_attr(&f, "steps_written"), steps / 10 + 1);
    assert!(bool_attr(&f, "complete"));
    assert!(
        f.attr("stop_reason").is_err(),
        "no stop_reason after a clean run"
    );
    // the case file as run
    let stored: VarLenUnicode = f
        .dataset("input/case.toml")
        .and_then(|d| d.read_scalar())
        .expect("/input/case.toml");
    assert_eq!(stored.as_str(), case_text);
    // datasets
    let time = dataset(&f, "time");
    assert_eq!(time.len() as u64, steps / 10 + 1);
    assert_eq!(time[0], 0.0);
    assert!((time[time.len() - 1] - 0.2).abs() < 1e-12);
    assert!((time[1] - 1e-3).abs() < 1e-15);
    let expected = channel_paths(&["paw1", "paw3"], &["A1/1", "A2/1", "A3/1", "A4/1"], &PAWS);
    let mut sorted = expected.clone();
    sorted.push("/input/case.toml".into());
    sorted.sort();
    let (tracking, trace): (Vec<String>, Vec<String>) = all_datasets(&f)
        .into_iter()
        .partition(|p| p.starts_with("/tracking/"));
    assert_eq!(trace, sorted, "SPEC §6 layout");
    // order tracking of every tracked channel (SPEC §6, §7): window time and speed, then an
    // amplitude and a phase per channel
    let mut want = vec![
        "/tracking/order1/speed_hz".to_string(),
        "/tracking/order1/time".into(),
    ];
    for p in &expected {
        let q = p.trim_start_matches('/');
        if ["body/velocity", "body/acceleration", "time", "rotor/"]
            .iter()
            .any(|x| q.starts_with(x))
        {
            continue;
        }
        want.push(format!("/tracking/order1/{q}/amplitude"));
        want.push(format!("/tracking/order1/{q}/phase_deg"));
    }
    want.sort();
    assert_eq!(tracking, want, "SPEC §6 /tracking layout");
    // /summary (SPEC §7) holds what the tracking rows say: the peak level of paw1.x is the
    // level of the largest tracked amplitude (peak re 2.8e-4 m/s², the case's reference), at
    // that row's speed and time
    let amp = dataset(&f, "tracking/order1/observe/paw1/acceleration/x/amplitude");
    let tt = dataset(&f, "tracking/order1/time");
    let ts = dataset(&f, "tracking/order1/speed_hz");
    assert!(!amp.is_empty() && amp.len() == tt.len() && amp.len() == ts.len());
    let (i, a) = amp
        .iter()
        .copied()
        .enumerate()
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap();
    let summary = f.group("summary").expect("/summary");
    let level = f64_attr(&summary, "order1.paw1.x.peak_level_db");
    assert!(
        (level - 20.0 * (a / 2.8e-4).log10()).abs() < 1e-9,
        "{level}"
    );
    assert_eq!(
        f64_attr(&summary, "order1.paw1.x.peak_level_db_time_s"),
        tt[i]
    );
    assert_eq!(
        f64_attr(&summary, "order1.paw1.x.peak_level_db_speed_hz"),
        ts[i]
    );
    assert_eq!(f64_attr(&summary, "limit_db"), 46.0);
    assert!(
        str_attr(&summary, "verdict").starts_with("no verdict"),
        "0.2 s from 46 Hz never reaches the band"
    );
    for p in &expected {
        let d = dataset(&f, p);
        assert_eq!(d.len(), time.len(), "{p}");
        assert!(d.iter().all(|x| x.is_finite()), "{p}");
        let ds = f.dataset(p).expect("dataset");
        assert!(!str_attr(&ds, "units").is_empty(), "{p}");
        assert!(!str_attr(&ds, "long_name").is_empty(), "{p}");
    }
    assert_eq!(
        str_attr(
            &f.dataset("observe/paw1/acceleration/x").expect("ds"),
            "units"
        ),
        "m s-2"
    );
    let speed = dataset(&f, "rotor/speed_hz");
    assert!((speed[0] - 46.0).abs() < 1e-12, "run-up from 46 Hz");
    let ax = dataset(&f, "observe/paw1/acceleration/x");
    assert!(ax.iter().any(|&a| a.abs() > 0.0), "the paw moves");
    drop(f);
    let svg = w.read("s.svg");
    assert!(svg.trim_end().ends_with("</svg>"), "SVG plot");
    assert!(svg.contains("paw1"));

    // CSV output: the same channels with dotted names
    w.ok(&[
        "simulate",
        "cases/paper_machine.toml",
        "--duration",
        "0.05",
        "--every",
        "5",
        "--history",
        "direct",
        "-o",
        "s.csv",
    ]);
    let (header, rows) = csv_table(&w.read("s.csv"));
    let dotted: Vec<String> = expected
        .iter()
        .map(|p| p.trim_start_matches('/').replace('/', "."))
        .collect();
    assert_eq!(header, dotted);
    assert_eq!(rows.len(), 500 / 5 + 1);
    assert_eq!(num(&rows[0][0]), 0.0);
    assert!((num(&rows[rows.len() - 1][0]) - 0.05).abs() < 1e-12);
    // its tracking table beside it (2.3 revolutions: no 8-revolution window yet, a header)
    let (th, trows) = csv_table(&w.read("s.tracking.csv"));
    assert_eq!(
        th[..3],
        ["time", "speed_hz", "order1.body.displacement.x.amplitude"]
    );
    assert!(trows.is_empty());
    assert!(!w.path("s.tracking.incomplete.csv").exists());

    // defaults: out/<stem>.h5, the case's [time] settings; --speed holds the rotor
    let out = w.ok(&[
        "simulate",
        "cases/sdof.toml",
        "--duration",
        "0.1",
        "--speed",
        "4",
    ]);
    assert!(out.contains("out/sdof.h5"), "{out}");
    let f = open_h5(&w.path("out/sdof.h5"));
    assert_eq!(f64_attr(&f, "dt_s"), 5e-4);
    assert_eq!(u64_attr(&f, "every"), 1);
    assert_eq!(dataset(&f, "time").len(), 201);
    assert!(dataset(&f, "rotor/speed_hz").iter().all(|&s| s == 4.0));
    assert!(bool_attr(&f, "complete"));
}
