//! The working directory, runner and readers shared by the tests that run `rheodyn` as a real
//! child process (`tests/it/cli.rs`, `tests/it/cli_tables.rs`, `tests/it/output_safety.rs`,
//! `tests/it/disk_full.rs`, `tests/it/guards.rs`, …).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use hdf5::types::{VarLenAscii, VarLenUnicode};
use tempfile::TempDir;

pub mod disk;
pub use disk::*;

pub const CASES: [&str; 9] = [
    "instrument_shock",
    "paper_machine",
    "paper_machine_3dof",
    "paper_machine_startup",
    "paper_machine_startup_two_mass",
    "sdof",
    "sdof_multi_term",
    "skid_datasheet",
    "two_mass_absorber",
];

/// A `simulate` no machine finishes before a test signals or inspects it: the paper machine
/// for 20000 s (2e8 steps, ~8e5 steps/s here), every 100th step written; then `rest`.
pub fn long_simulate<'a>(rest: &[&'a str]) -> Vec<&'a str> {
    let run = [
        "simulate",
        "cases/paper_machine.toml",
        "--duration",
        "20000",
        "--every",
        "100",
    ];
    run.iter().chain(rest).copied().collect()
}

/// A `response` whose table takes a second or more to write (the sdof case at 1e6
/// frequencies); then `rest`.
pub fn long_response<'a>(rest: &[&'a str]) -> Vec<&'a str> {
    let run = ["response", "cases/sdof.toml", "--points", "1000000"];
    run.iter().chain(rest).copied().collect()
}

pub const EXIT_BAD_INPUT: i32 = 2;
pub const EXIT_RUN_FAILED: i32 = 3;
pub const EXIT_CANNOT_VALIDATE: i32 = 4;
pub const EXIT_INTERRUPTED: i32 = 130;

/// The `rheodyn` binary under test.
pub fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_rheodyn"))
}

/// A working directory (`dir`) with the shipped `cases/*.toml` ([`CASES`]) copied in.
pub struct Work {
    pub dir: PathBuf,
    _tmp: TempDir,
}

impl Work {
    /// In a fresh temporary directory.
    pub fn new() -> Work {
        let tmp = tempfile::tempdir().expect("tempdir");
        let w = Work {
            dir: tmp.path().to_owned(),
            _tmp: tmp,
        };
        w.copy_cases();
        w
    }

    fn copy_cases(&self) {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases");
        fs::create_dir_all(self.dir.join("cases")).expect("mkdir cases");
        for c in CASES {
            let name = format!("{c}.toml");
            fs::copy(src.join(&name), self.dir.join("cases").join(&name)).expect("copy case");
        }
    }

    pub fn path(&self, rel: &str) -> PathBuf {
        self.dir.join(rel)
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

    /// `rheodyn ARGS` in the working directory, stdin closed, not yet started.
    pub fn command(&self, args: &[&str]) -> Command {
        let mut c = Command::new(bin());
        c.current_dir(&self.dir).args(args).stdin(Stdio::null());
        c
    }

    /// `rheodyn ARGS` in the working directory; the output, whatever the status.
    pub fn run(&self, args: &[&str]) -> Output {
        self.command(args).output().expect("run rheodyn")
    }

    /// `rheodyn ARGS`, which must exit with `status`; (stdout, stderr). Never a panic.
    pub fn expect(&self, args: &[&str], status: i32) -> (String, String) {
        let out = self.run(args);
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        assert_eq!(
            out.status.code(),
            Some(status),
            "rheodyn {args:?}\nstdout:\n{stdout}\nstderr:\n{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
        (stdout, stderr)
    }

    /// `rheodyn ARGS` started in the background with stdout and stderr piped.
    pub fn spawn(&self, args: &[&str]) -> Child {
        self.command(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn rheodyn")
    }

    /// [`Self::spawn`], killed if the test ends (panics) before it is [`Guarded::take`]n.
    pub fn spawn_guarded(&self, args: &[&str]) -> Guarded {
        Guarded::new(self.spawn(args))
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
        self.expect(args, status).1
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

// ------------------------------------------------------------------------ child processes

/// A child process that is killed (SIGKILL) and reaped when dropped, also when the test
/// panics first: a failing test never leaves a long run behind to load the machine (and so
/// make the next tests' timing worse). [`Guarded::take`] hands the child on (to [`finish`]).
pub struct Guarded(Option<Child>);

impl Guarded {
    /// Guard `child`.
    pub fn new(child: Child) -> Guarded {
        Guarded(Some(child))
    }

    /// The child, no longer guarded.
    pub fn take(mut self) -> Child {
        self.0.take().expect("guarded child")
    }
}

impl std::ops::Deref for Guarded {
    type Target = Child;
    fn deref(&self) -> &Child {
        self.0.as_ref().expect("guarded child")
    }
}

impl std::ops::DerefMut for Guarded {
    fn deref_mut(&mut self) -> &mut Child {
        self.0.as_mut().expect("guarded child")
    }
}

impl Drop for Guarded {
    fn drop(&mut self) {
        if let Some(c) = &mut self.0 {
            // (std never signals a child it has already reaped)
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// Wait until `cond()` holds (polling), failing if `child` ends first or after `limit`.
pub fn wait_for(child: &mut Child, what: &str, limit: Duration, mut cond: impl FnMut() -> bool) {
    let t0 = Instant::now();
    while !cond() {
        if let Some(st) = child.try_wait().expect("try_wait") {
            let out = child.stdout.take().map(std::io::read_to_string);
            let err = child.stderr.take().map(std::io::read_to_string);
            panic!("rheodyn ended ({st:?}) before {what}\nstdout: {out:?}\nstderr: {err:?}");
        }
        assert!(t0.elapsed() < limit, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Send `signal` ("INT", "TERM") to the child.
pub fn signal(child: &Child, signal: &str) {
    let st = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .expect("kill");
    assert!(st.success(), "kill -{signal}");
}

/// Wait for the child to end (at most `limit`); its output.
pub fn finish(mut child: Child, limit: Duration) -> Output {
    let t0 = Instant::now();
    while child.try_wait().expect("try_wait").is_none() {
        if t0.elapsed() > limit {
            let _ = child.kill();
            panic!("rheodyn did not end within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.wait_with_output().expect("output")
}

/// A case of the paper machine with `n` extra small absorbers: heavy work for every command
/// (about 6 + 4 + n coordinates).
pub fn heavy_case(n: usize) -> String {
    let mut text =
        fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper_machine.toml"))
            .expect("paper case");
    for i in 0..n {
        text += &format!(
            "\n[[absorber]]\nname = \"X{i}\"\nat = [{:.3}, {:.3}, 0.35]\naxis = \"x\"\nmass = [0.1]\ntuned_hz = [{:.3}]\nmaterial = \"absorber\"\n",
            -0.25 + 0.5 * (i % 7) as f64 / 6.0,
            0.2 - 0.4 * (i % 5) as f64 / 4.0,
            40.0 + i as f64 * 0.05
        );
    }
    text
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
