//! The working directory, runner and readers shared by the command-line tests
//! (`tests/cli.rs`, `tests/cli_tables.rs`).
#![allow(dead_code)]

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};

use assert_cmd::prelude::*;
use hdf5::types::{VarLenAscii, VarLenUnicode};
use std::process::Command;
use tempfile::TempDir;

pub const CASES: [&str; 4] = [
    "paper_machine",
    "paper_machine_3dof",
    "sdof",
    "two_mass_absorber",
];

pub const EXIT_BAD_INPUT: i32 = 2;
pub const EXIT_RUN_FAILED: i32 = 3;
pub const EXIT_INTERRUPTED: i32 = 130;

/// A temporary working directory with `cases/*.toml` copied in.
pub struct Work {
    pub dir: TempDir,
}

impl Work {
    pub fn new() -> Work {
        let dir = tempfile::tempdir().expect("tempdir");
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
        fs::create_dir(dir.path().join("cases")).expect("mkdir cases");
        for c in CASES {
            let name = format!("{c}.toml");
            fs::copy(src.join(&name), dir.path().join("cases").join(&name)).expect("copy case");
        }
        Work { dir }
    }

    pub fn path(&self, rel: &str) -> PathBuf {
        self.dir.path().join(rel)
    }

    pub fn read(&self, rel: &str) -> String {
        fs::read_to_string(self.path(rel)).unwrap_or_else(|e| panic!("read {rel}: {e}"))
    }

    pub fn write(&self, rel: &str, text: &str) {
        let p = self.path(rel);
        if let Some(d) = p.parent() {
            fs::create_dir_all(d).expect("mkdir");
        }
        fs::write(p, text).expect("write");
    }

    /// `rheodyn ARGS` in the working directory; the output, whatever the status.
    pub fn run(&self, args: &[&str]) -> Output {
        Command::cargo_bin("rheodyn")
            .expect("binary")
            .current_dir(self.dir.path())
            .args(args)
            .stdin(Stdio::null())
            .output()
            .expect("run rheodyn")
    }

    /// `rheodyn ARGS`, which must succeed; its stdout.
    pub fn ok(&self, args: &[&str]) -> String {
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
    pub fn fails(&self, args: &[&str], status: i32) -> String {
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
    pub fn listing(&self, rel: &str) -> Vec<String> {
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

pub fn csv_table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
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

pub fn num(s: &str) -> f64 {
    s.parse()
        .unwrap_or_else(|e| panic!("not a number: {s:?}: {e}"))
}

/// Is `s` a plain decimal number (optionally signed, with a fraction)?
pub fn is_number(s: &str) -> bool {
    s.parse::<f64>().is_ok_and(f64::is_finite) && !s.is_empty()
}

pub fn open_h5(p: &Path) -> hdf5::File {
    hdf5::File::open(p).unwrap_or_else(|e| panic!("open {}: {e}", p.display()))
}

pub fn str_attr(loc: &hdf5::Location, name: &str) -> String {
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

pub fn u64_attr(loc: &hdf5::Location, name: &str) -> u64 {
    loc.attr(name)
        .and_then(|a| a.read_scalar::<u64>())
        .unwrap_or_else(|e| panic!("u64 attribute {name}: {e}"))
}

pub fn f64_attr(loc: &hdf5::Location, name: &str) -> f64 {
    loc.attr(name)
        .and_then(|a| a.read_scalar::<f64>())
        .unwrap_or_else(|e| panic!("f64 attribute {name}: {e}"))
}

pub fn bool_attr(loc: &hdf5::Location, name: &str) -> bool {
    loc.attr(name)
        .and_then(|a| a.read_scalar::<bool>())
        .unwrap_or_else(|e| panic!("bool attribute {name}: {e}"))
}

pub fn dataset(f: &hdf5::File, name: &str) -> Vec<f64> {
    f.dataset(name)
        .and_then(|d| d.read_raw::<f64>())
        .unwrap_or_else(|e| panic!("dataset {name}: {e}"))
}

/// Every 1-D float dataset below `group` (recursively), by path.
pub fn all_datasets(f: &hdf5::File) -> Vec<String> {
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
pub fn edited_paper(from: &str, to: &str) -> (String, usize, usize) {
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

pub const SENTINEL: &str = "sentinel: must not be overwritten\n";
