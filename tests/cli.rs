//! End-to-end tests of the `rheodyn` command line (SPEC §5–§6): every command is run as a
//! child process in a temporary working directory holding a copy of `cases/`, so that the
//! `out/<case-stem>.<ext>` defaults land there.
//!
//! Covered: `check` on every shipped case; bad input (exit 2, message naming file:line:column
//! and key, nothing written and an existing output kept); the `response`, `modes` and `tune`
//! tables (CSV column layout, HDF5, SVG); the `simulate` HDF5 layout and CSV; interruption
//! by SIGTERM / SIGINT (exit 130, readable partial file); numerical blow-up (exit 3).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

use assert_cmd::prelude::*;
use hdf5::types::{VarLenAscii, VarLenUnicode};
use std::process::Command;
use tempfile::TempDir;

const CASES: [&str; 4] = [
    "paper_machine",
    "paper_machine_3dof",
    "sdof",
    "two_mass_absorber",
];

const EXIT_BAD_INPUT: i32 = 2;
const EXIT_INTERRUPTED: i32 = 130;

/// A temporary working directory with `cases/*.toml` copied in.
struct Work {
    dir: TempDir,
}

impl Work {
    fn new() -> Work {
        let dir = tempfile::tempdir().expect("tempdir");
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
        fs::create_dir(dir.path().join("cases")).expect("mkdir cases");
        for c in CASES {
            let name = format!("{c}.toml");
            fs::copy(src.join(&name), dir.path().join("cases").join(&name)).expect("copy case");
        }
        Work { dir }
    }

    fn path(&self, rel: &str) -> PathBuf {
        self.dir.path().join(rel)
    }

    fn read(&self, rel: &str) -> String {
        fs::read_to_string(self.path(rel)).unwrap_or_else(|e| panic!("read {rel}: {e}"))
    }

    fn write(&self, rel: &str, text: &str) {
        let p = self.path(rel);
        if let Some(d) = p.parent() {
            fs::create_dir_all(d).expect("mkdir");
        }
        fs::write(p, text).expect("write");
    }

    /// `rheodyn ARGS` in the working directory; the output, whatever the status.
    fn run(&self, args: &[&str]) -> Output {
        Command::cargo_bin("rheodyn")
            .expect("binary")
            .current_dir(self.dir.path())
            .args(args)
            .stdin(Stdio::null())
            .output()
            .expect("run rheodyn")
    }

    /// `rheodyn ARGS`, which must succeed; its stdout.
    fn ok(&self, args: &[&str]) -> String {
        let out = self.run(args);
        assert!(
            out.status.success(),
            "rheodyn {args:?} failed with {:?}\nstdout:\n{}\nstderr:\n{}",
            out.status.code(),
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).expect("UTF-8 stdout")
    }

    /// `rheodyn ARGS`, which must exit with `status`; its stderr.
    fn fails(&self, args: &[&str], status: i32) -> String {
        let out = self.run(args);
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        assert_eq!(
            out.status.code(),
            Some(status),
            "rheodyn {args:?}: exit status\nstdout:\n{}\nstderr:\n{stderr}",
            String::from_utf8_lossy(&out.stdout)
        );
        assert!(
            !stderr.contains("panicked"),
            "rheodyn {args:?} panicked:\n{stderr}"
        );
        stderr
    }

    /// Names of the files in directory `rel` (hidden temporaries included), sorted.
    fn listing(&self, rel: &str) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(self.path(rel))
            .map(|rd| {
                rd.map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        v.sort();
        v
    }
}

// ------------------------------------------------------------------------------- helpers

fn csv_table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("header line")
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .filter(|l| !l.is_empty())
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (header, rows)
}

fn num(s: &str) -> f64 {
    s.parse()
        .unwrap_or_else(|e| panic!("not a number: {s:?}: {e}"))
}

/// Is `s` a plain decimal number (optionally signed, with a fraction)?
fn is_number(s: &str) -> bool {
    s.parse::<f64>().is_ok_and(f64::is_finite) && !s.is_empty()
}

fn open_h5(p: &Path) -> hdf5::File {
    hdf5::File::open(p).unwrap_or_else(|e| panic!("open {}: {e}", p.display()))
}

fn str_attr(loc: &hdf5::Location, name: &str) -> String {
    let a = loc
        .attr(name)
        .unwrap_or_else(|e| panic!("attribute {name}: {e}"));
    if let Ok(s) = a.read_scalar::<VarLenAscii>() {
        return s.as_str().to_owned();
    }
    a.read_scalar::<VarLenUnicode>()
        .unwrap_or_else(|e| panic!("string attribute {name}: {e}"))
        .as_str()
        .to_owned()
}

fn u64_attr(loc: &hdf5::Location, name: &str) -> u64 {
    loc.attr(name)
        .and_then(|a| a.read_scalar::<u64>())
        .unwrap_or_else(|e| panic!("u64 attribute {name}: {e}"))
}

fn f64_attr(loc: &hdf5::Location, name: &str) -> f64 {
    loc.attr(name)
        .and_then(|a| a.read_scalar::<f64>())
        .unwrap_or_else(|e| panic!("f64 attribute {name}: {e}"))
}

fn bool_attr(loc: &hdf5::Location, name: &str) -> bool {
    loc.attr(name)
        .and_then(|a| a.read_scalar::<bool>())
        .unwrap_or_else(|e| panic!("bool attribute {name}: {e}"))
}

fn dataset(f: &hdf5::File, name: &str) -> Vec<f64> {
    f.dataset(name)
        .and_then(|d| d.read_raw::<f64>())
        .unwrap_or_else(|e| panic!("dataset {name}: {e}"))
}

/// Every 1-D float dataset below `group` (recursively), by path.
fn all_datasets(f: &hdf5::File) -> Vec<String> {
    fn walk(g: &hdf5::Group, prefix: &str, out: &mut Vec<String>) {
        for name in g.member_names().expect("members") {
            let path = format!("{prefix}/{name}");
            if let Ok(sub) = g.group(&name) {
                walk(&sub, &path, out);
            } else {
                out.push(path);
            }
        }
    }
    let mut v = Vec::new();
    walk(f, "", &mut v);
    v.sort();
    v
}

/// The paper machine with `from` (occurring exactly once) replaced by `to`; the 1-based line and
/// column where `to` starts.
fn edited_paper(from: &str, to: &str) -> (String, usize, usize) {
    let text =
        fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper_machine.toml"))
            .expect("paper case");
    assert_eq!(text.matches(from).count(), 1, "anchor {from:?}");
    let at = text.find(from).expect("anchor");
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (text.replacen(from, to, 1), line, column)
}

const SENTINEL: &str = "sentinel: must not be overwritten\n";

// --------------------------------------------------------------------------------- check

#[test]
fn check_every_shipped_case() {
    let w = Work::new();
    // (case, coordinates, materials with their ∫R when pinned)
    type Expect<'a> = (&'a str, &'a [&'a str], &'a [(&'a str, &'a str)]);
    let expect: [Expect; 4] = [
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
        (
            "two_mass_absorber",
            &[
                "x", "y", "z", "rx", "ry", "rz", "A1.1", "A1.2", "A2.1", "A2.2", "A3.1", "A3.2",
                "A4.1", "A4.2",
            ],
            &[("mount", "0.128364"), ("absorber", "0.023414")],
        ),
    ];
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

// ------------------------------------------------------------------------------ response

/// The SPEC §6 `response` columns (without phases) for a case.
fn response_columns(absorbers: &[(&str, usize)], points: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = ["f_hz"]
        .iter()
        .map(|s| s.to_string())
        .chain(["x", "y", "z"].iter().map(|a| format!("body.{a}.amp_m")))
        .chain(
            ["rx", "ry", "rz"]
                .iter()
                .map(|a| format!("body.{a}.amp_rad")),
        )
        .collect();
    for (a, stages) in absorbers {
        for k in 1..=*stages {
            v.push(format!("{a}.{k}.amp_m"));
        }
    }
    for p in points {
        for ax in ["x", "y", "z"] {
            v.push(format!("{p}.{ax}.amp_m"));
            v.push(format!("{p}.{ax}.level_db"));
        }
    }
    v
}

fn check_response_header(header: &[String], expected: &[String]) {
    assert!(
        header.len() >= expected.len(),
        "header too short: {header:?}"
    );
    assert_eq!(
        &header[..expected.len()],
        expected,
        "SPEC §6 columns in order"
    );
    for h in &header[expected.len()..] {
        assert!(h.ends_with(".phase_deg"), "extra column {h} is not a phase");
    }
    let mut seen = std::collections::HashSet::new();
    assert!(header.iter().all(|h| seen.insert(h)), "duplicate columns");
}

#[test]
fn response_csv_layout() {
    let w = Work::new();
    let abs1 = [("A1", 1), ("A2", 1), ("A3", 1), ("A4", 1)];
    let abs2 = [("A1", 2), ("A2", 2), ("A3", 2), ("A4", 2)];
    for (case, absorbers, points) in [
        ("paper_machine", &abs1[..], &["paw1", "paw3"][..]),
        ("paper_machine_3dof", &abs1[..], &["paw1", "paw3"][..]),
        ("two_mass_absorber", &abs2[..], &["paw1", "paw3"][..]),
        ("sdof", &[][..], &["mass"][..]),
    ] {
        let out = w.ok(&[
            "response",
            &format!("cases/{case}.toml"),
            "--from",
            "10",
            "--to",
            "60",
            "--points",
            "51",
            "-o",
            &format!("{case}.csv"),
        ]);
        assert!(out.contains("levels: "), "{out}");
        let (header, rows) = csv_table(&w.read(&format!("{case}.csv")));
        check_response_header(&header, &response_columns(absorbers, points));
        assert_eq!(rows.len(), 51, "{case}: rows = --points");
        for r in &rows {
            assert_eq!(r.len(), header.len(), "{case}: ragged row");
            for (v, h) in r.iter().zip(&header) {
                let x = num(v);
                if h.ends_with("level_db") {
                    assert!(!x.is_nan(), "{case} {h}: {v}");
                } else {
                    assert!(x.is_finite(), "{case} {h}: {v}");
                }
            }
        }
        assert_eq!(num(&rows[0][0]), 10.0);
        assert_eq!(num(&rows[50][0]), 60.0);
        assert!((num(&rows[1][0]) - 11.0).abs() < 1e-12);
        let f: Vec<f64> = rows.iter().map(|r| num(&r[0])).collect();
        assert!(f.windows(2).all(|p| p[1] > p[0]), "increasing grid");
    }

    // the paper machine: the absorbers tuned to 50 Hz make an antiresonance there
    let (header, rows) = csv_table(&w.read("paper_machine.csv"));
    let col = header
        .iter()
        .position(|h| h == "paw1.x.level_db")
        .expect("col");
    let at = |f: f64| {
        rows.iter()
            .find(|r| num(&r[0]) == f)
            .map(|r| num(&r[col]))
            .expect("row")
    };
    assert!(
        at(50.0) < at(40.0) && at(50.0) < at(60.0),
        "antiresonance at 50 Hz"
    );

    // defaults: the case's [response] grid, out/<stem>.csv
    let out = w.ok(&["response", "cases/sdof.toml"]);
    assert!(out.contains("out/sdof.csv"), "{out}");
    let (_, rows) = csv_table(&w.read("out/sdof.csv"));
    assert_eq!(rows.len(), 951);
    assert_eq!(num(&rows[0][0]), 0.5);
    assert_eq!(num(&rows[950][0]), 10.0);

    // --points 1: from_hz alone
    w.ok(&[
        "response",
        "cases/paper_machine.toml",
        "--from",
        "47.5",
        "--to",
        "52",
        "--points",
        "1",
        "-o",
        "one.csv",
    ]);
    let (_, rows) = csv_table(&w.read("one.csv"));
    assert_eq!(rows.len(), 1);
    assert_eq!(num(&rows[0][0]), 47.5);

    // an existing output is replaced by a successful run, with no temporary left behind
    w.write("out/paper_machine.csv", SENTINEL);
    w.ok(&["response", "cases/paper_machine.toml", "--points", "3"]);
    let (_, rows) = csv_table(&w.read("out/paper_machine.csv"));
    assert_eq!(rows.len(), 3);
    assert_eq!(w.listing("out"), ["paper_machine.csv", "sdof.csv"]);
}

#[test]
fn response_hdf5_and_plot() {
    let w = Work::new();
    let case = "cases/paper_machine.toml";
    let grid = ["--from", "45", "--to", "55", "--points", "21"];
    let mut a = vec!["response", case, "-o", "r.csv"];
    a.extend(grid);
    w.ok(&a);
    let mut a = vec!["response", case, "-o", "r.h5", "--plot", "r.svg", "--bare"];
    a.extend(grid);
    let out = w.ok(&a);
    assert!(out.contains("r.h5") && out.contains("r.svg"), "{out}");

    let (header, rows) = csv_table(&w.read("r.csv"));
    let f = open_h5(&w.path("r.h5"));
    for (c, name) in header.iter().enumerate() {
        let d = dataset(&f, name);
        assert_eq!(d.len(), 21, "{name}");
        for (r, row) in rows.iter().enumerate() {
            let x = num(&row[c]);
            assert!(
                d[r] == x || (d[r].is_nan() && x.is_nan()),
                "{name}[{r}]: h5 {} vs csv {x}",
                d[r]
            );
        }
        let ds = f.dataset(name).expect("dataset");
        assert!(!str_attr(&ds, "units").is_empty(), "{name} units");
        assert!(!str_attr(&ds, "long_name").is_empty(), "{name} long_name");
    }
    assert!(bool_attr(&f, "complete"));
    assert_eq!(str_attr(&f, "software"), "rheodyn");
    assert_eq!(u64_attr(&f, "order"), 1);
    assert_eq!(f64_attr(&f, "level_reference_accel"), 2.8e-4);
    assert_eq!(str_attr(&f, "level_amplitude"), "peak");
    drop(f);

    let svg = w.read("r.svg");
    assert!(svg.starts_with("<?xml") || svg.starts_with("<svg"), "SVG");
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("bare"), "the --bare overlay is labelled");
    assert!(svg.contains("paw1"));

    // without --bare there is no overlay
    let mut a = vec!["response", case, "-o", "r2.csv", "--plot", "r2.svg"];
    a.extend(grid);
    w.ok(&a);
    assert!(!w.read("r2.svg").contains("bare"));
    assert!(
        !w.path("out").exists(),
        "-o and --plot given: nothing in out/"
    );
}

// --------------------------------------------------------------------------------- modes

#[test]
fn modes_csv() {
    let w = Work::new();
    let out = w.ok(&["modes", "cases/paper_machine.toml", "-o", "m.csv"]);
    assert!(out.contains("m.csv"), "{out}");
    let (header, rows) = csv_table(&w.read("m.csv"));
    assert_eq!(
        header,
        ["mode", "f_hz", "decay_1_per_s", "damping_ratio", "dominant"]
    );
    let coords = [
        "x", "y", "z", "rx", "ry", "rz", "A1.1", "A2.1", "A3.1", "A4.1",
    ];
    assert_eq!(rows.len(), coords.len(), "one mode per coordinate");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), 5);
        assert_eq!(r[0], (i + 1).to_string());
        let (f, decay, zeta) = (num(&r[1]), num(&r[2]), num(&r[3]));
        assert!(f > 0.0 && f.is_finite(), "{r:?}");
        assert!(decay > 0.0 && decay.is_finite(), "decay > 0: {r:?}");
        assert!(zeta > 0.0 && zeta < 1.0, "{r:?}");
        assert!(coords.contains(&r[4].as_str()), "{r:?}");
    }
    // default output name; the 1-DOF case
    w.ok(&["modes", "cases/sdof.toml"]);
    let (header, rows) = csv_table(&w.read("out/sdof.modes.csv"));
    assert_eq!(header.len(), 5);
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0][4], "x");
    let f = num(&rows[0][1]);
    assert!(f > 4.0 && f < 5.1, "near the elastic 5.03 Hz: {f}");
}

// ---------------------------------------------------------------------------------- tune

/// Parse `optimum: <tuned_hz> Hz, max level <dB> dB over <band>` (SPEC §6).
fn parse_optimum(line: &str) -> Option<(f64, f64, String)> {
    let rest = line.strip_prefix("optimum: ")?;
    let (hz, rest) = rest.split_once(" Hz, max level ")?;
    let (db, band) = rest.split_once(" dB over ")?;
    Some((hz.parse().ok()?, db.parse().ok()?, band.to_string()))
}

#[test]
fn tune_csv_plot_and_optimum_line() {
    let w = Work::new();
    let out = w.ok(&[
        "tune",
        "cases/paper_machine.toml",
        "--band",
        "48:51.25",
        "--search",
        "49:53",
        "-o",
        "t.csv",
        "--plot",
        "t.svg",
    ]);
    let lines: Vec<&str> = out.lines().filter(|l| l.starts_with("optimum:")).collect();
    assert_eq!(lines.len(), 1, "{out}");
    let (hz, db, band) = parse_optimum(lines[0])
        .unwrap_or_else(|| panic!("optimum line not in the SPEC §6 format: {:?}", lines[0]));
    assert_eq!(band, "48:51.25", "exactly `over <band>`: {:?}", lines[0]);
    assert!((49.0..=53.0).contains(&hz), "{hz}");
    assert!(db.is_finite());

    let (header, rows) = csv_table(&w.read("t.csv"));
    assert_eq!(header, ["tuned_hz", "max_level_db"]);
    assert!(rows.len() >= 2);
    let curve: Vec<(f64, f64)> = rows.iter().map(|r| (num(&r[0]), num(&r[1]))).collect();
    assert!(
        curve.windows(2).all(|p| p[1].0 > p[0].0),
        "increasing tunings"
    );
    assert!(curve.first().expect("first").0 >= 49.0 - 1e-9);
    assert!(curve.last().expect("last").0 <= 53.0 + 1e-9);
    // the optimum is no worse than every tuning on the curve (to the printed precision)
    let min = curve.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
    assert!(
        db <= min + 0.01,
        "optimum {db} dB vs curve minimum {min} dB"
    );
    let svg = w.read("t.svg");
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(!w.path("out").exists());
}

// ------------------------------------------------------------------------------ simulate

fn channel_paths(observers: &[&str], absorbers: &[&str]) -> Vec<String> {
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
        for kind in ["displacement", "acceleration"] {
            for ax in ["x", "y", "z"] {
                v.push(format!("/observe/{o}/{kind}/{ax}"));
            }
        }
    }
    v
}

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
    let expected = channel_paths(&["paw1", "paw3"], &["A1/1", "A2/1", "A3/1", "A4/1"]);
    let mut sorted = expected.clone();
    sorted.push("/input/case.toml".into());
    sorted.sort();
    assert_eq!(all_datasets(&f), sorted, "SPEC §6 layout");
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

// --------------------------------------------------------------------------- interruption

fn interrupt_with(signal: &str) {
    let w = Work::new();
    // the trace is written as <stem>.incomplete.h5 until complete (SPEC §6)
    let out = w.path("long.incomplete.h5");
    let mut child = Command::new(assert_cmd::cargo::cargo_bin("rheodyn"))
        .current_dir(w.dir.path())
        .args([
            "simulate",
            "cases/paper_machine.toml",
            "--duration",
            "400",
            "--history",
            "fast",
            "-o",
            "long.h5",
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    let t0 = Instant::now();
    while !out.exists() {
        if let Some(st) = child.try_wait().expect("try_wait") {
            panic!("simulate ended before writing: {st:?}");
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "no output file");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(1500));
    assert!(
        child.try_wait().expect("try_wait").is_none(),
        "the 400 s run must still be going"
    );
    let st = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .expect("kill");
    assert!(st.success());
    // the run stops within a few seconds
    let t1 = Instant::now();
    while child.try_wait().expect("try_wait").is_none() {
        if t1.elapsed() > Duration::from_secs(30) {
            let _ = child.kill();
            panic!("simulate did not stop on SIG{signal}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let output = child.wait_with_output().expect("output");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(
        output.status.code(),
        Some(EXIT_INTERRUPTED),
        "SIG{signal}: {:?}\nstdout:\n{stdout}\nstderr:\n{stderr}",
        output.status
    );
    assert!(stdout.contains("interrupted"), "{stdout}");

    let f = open_h5(&out);
    assert!(!bool_attr(&f, "complete"), "complete = false");
    let why = str_attr(&f, "stop_reason");
    assert!(why.contains("signal"), "stop_reason: {why}");
    let n = u64_attr(&f, "steps_written");
    let time = dataset(&f, "time");
    assert!(n > 0, "some rows written");
    assert_eq!(time.len() as u64, n, "steps_written = dataset length");
    for p in channel_paths(&["paw1", "paw3"], &["A1/1"]) {
        let d = dataset(&f, &p);
        assert_eq!(d.len() as u64, n, "{p}");
        assert!(
            d.iter().all(|x| x.is_finite()),
            "{p}: no unwritten (NaN) rows"
        );
    }
    assert!(time.windows(2).all(|p| p[1] > p[0]));
    assert!(time[time.len() - 1] < 400.0);
}

#[test]
fn simulate_interrupted_by_sigterm() {
    interrupt_with("TERM");
}

#[test]
fn simulate_interrupted_by_sigint() {
    interrupt_with("INT");
}

// ----------------------------------------------------------------------------- blow-up

/// One mass on an elastic spring, driven by an unbalance whose force `U Ω²` overflows.
fn blow_up_case(mass_radius: &str) -> String {
    format!(
        r#"title = "unbalance overflowing f64"

[body]
mass = 100.0
inertia = [1.0, 1.0, 1.0]
dofs = ["x"]

[[support]]
name = "spring"
at = [0.0, 0.0, 0.0]
stiffness = [1.0e5, 0.0, 0.0]

[[force]]
name = "rotor"
kind = "unbalance"
at = [0.0, 0.0, 0.0]
axis = "z"
mass_radius = {mass_radius}

[rotor]
speed_hz = 50.0

[[observe]]
name = "mass"
at = [0.0, 0.0, 0.0]

[time]
dt = 5e-4
duration = 1.0
every = 1
"#
    )
}

#[test]
fn simulate_numerical_blow_up() {
    // Issue 10 (items 7, 8): the two inputs that used to blow up at the first step (exit 3)
    // are now refused before the run (exit 2), naming the key or the step limit; a blow-up
    // of a model built past the loader is tested in tests/guards.rs.
    let w = Work::new();
    // finite on its own, U·Ω² = 1e305·(2π·50)² overflows: outside the range of unbalances
    w.write("cases/overflow.toml", &blow_up_case("1e305"));
    let e = w.fails(&["simulate", "cases/overflow.toml"], EXIT_BAD_INPUT);
    assert!(e.contains("`force[1].mass_radius`"), "{e}");
    // a sane unbalance at an absurd speed: far above the Nyquist frequency of the step
    w.write("cases/sdof_unbalance.toml", &blow_up_case("0.01"));
    let e = w.fails(
        &[
            "simulate",
            "cases/sdof_unbalance.toml",
            "--speed",
            "1e200",
            "-o",
            "fast.h5",
        ],
        EXIT_BAD_INPUT,
    );
    assert!(e.contains("Nyquist"), "{e}");
    assert!(!w.path("fast.h5").exists() && !w.path("fast.incomplete.h5").exists());
    // the same case runs fine at a sane speed
    w.ok(&[
        "simulate",
        "cases/sdof_unbalance.toml",
        "--duration",
        "0.1",
        "-o",
        "sane.h5",
    ]);
    assert!(bool_attr(&open_h5(&w.path("sane.h5")), "complete"));
}
