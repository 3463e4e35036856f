//! End-to-end tests of how a `rheodyn simulate` run ends (SPEC §6), as a child process in a
//! temporary working directory (see `cli`): interruption by SIGTERM / SIGINT (exit 130, a
//! readable partial file marked incomplete), the progress line off a terminal and `--quiet`,
//! and a numerical blow-up stopped with a clear message.

use crate::cli::{channel_paths, PAWS};
use crate::cli_common::*;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

// --------------------------------------------------------------------------- interruption

fn interrupt_with(signal: &str) {
    let w = Work::new();
    // the trace is written as <stem>.incomplete.h5 until complete (SPEC §6)
    let out = w.path("long.incomplete.h5");
    // killed if an assertion fails first (no 20000 s run left behind)
    let mut child = Guarded::new(
        Command::new(assert_cmd::cargo::cargo_bin("rheodyn"))
            .current_dir(&w.dir)
            .args(long_simulate(&["--history", "fast", "-o", "long.h5"]))
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn"),
    );
    let t0 = Instant::now();
    while !out.exists() {
        if let Some(st) = child.try_wait().expect("try_wait") {
            panic!("simulate ended before writing: {st:?}");
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "no output file");
        std::thread::sleep(Duration::from_millis(20));
    }
    // the run is under way once its first rows reach the file (the file grows at a flush,
    // at least every few seconds: SPEC §6): signal then, whatever the machine's speed
    let created = std::fs::metadata(&out).expect("metadata").len();
    while std::fs::metadata(&out).map_or(created, |m| m.len()) <= created {
        if let Some(st) = child.try_wait().expect("try_wait") {
            panic!("simulate ended before its first flush: {st:?}");
        }
        assert!(t0.elapsed() < Duration::from_secs(120), "no rows flushed");
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(
        child.try_wait().expect("try_wait").is_none(),
        "the 20000 s run must still be going"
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
    let output = child.take().wait_with_output().expect("output");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(
        output.status.code(),
        Some(EXIT_INTERRUPTED),
        "SIG{signal}: {:?}\nstdout:\n{stdout}\nstderr:\n{stderr}",
        output.status
    );
    assert!(stdout.contains("interrupted"), "{stdout}");
    // the signal is answered at once (issue 22 item 10), from the signal thread, before the
    // stop flag is raised: the line is there whenever the run stopped on the signal
    assert!(
        stderr.contains(
            "signal received (SIGINT or SIGTERM): stopping, writing what was computed as an \
             incomplete result"
        ),
        "no acknowledgement of the signal:\n{stderr}"
    );

    let f = open_h5(&out);
    assert!(!bool_attr(&f, "complete"), "complete = false");
    let why = str_attr(&f, "stop_reason");
    assert!(why.contains("signal"), "stop_reason: {why}");
    let n = u64_attr(&f, "steps_written");
    let time = dataset(&f, "time");
    assert!(n > 0, "some rows written");
    assert_eq!(time.len() as u64, n, "steps_written = dataset length");
    for p in channel_paths(&["paw1", "paw3"], &["A1/1"], &PAWS) {
        let d = dataset(&f, &p);
        assert_eq!(d.len() as u64, n, "{p}");
        assert!(
            d.iter().all(|x| x.is_finite()),
            "{p}: no unwritten (NaN) rows"
        );
    }
    assert!(time.windows(2).all(|p| p[1] > p[0]));
    assert!(time[time.len() - 1] < 20000.0);
    // the tracking rows up to the stop are there too, readable and complete rows. The signal
    // comes when the file first grows, which on a loaded machine can be before the rotor has
    // turned one window (8 revolutions from 46 Hz: 0.174 s); assert what holds either way: rows
    // exactly when the trace reached the end of the first window (issue 22, item 0)
    let tt = dataset(&f, "tracking/order1/time");
    let ta = dataset(&f, "tracking/order1/observe/paw1/acceleration/x/amplitude");
    // (within 10 ms: the last trace row is written every 10th step, the window ends on a step)
    let first_window_s = 8.0 / 46.0;
    let reached = time[time.len() - 1];
    assert!(
        (tt.is_empty() || reached > first_window_s - 0.01)
            && (!tt.is_empty() || reached < first_window_s + 0.01),
        "tracking rows exactly when the run reached the first window's end ({first_window_s} s); stopped at {reached} s with {} rows",
        tt.len()
    );
    assert_eq!(tt.len(), ta.len());
    assert!(tt.iter().chain(&ta).all(|x| x.is_finite()));
    if let Some(last) = tt.last() {
        assert!(*last < reached);
    }
    // and the summary of the part run: a verdict once the run has reached the band (48 Hz),
    // and a statement that it has none before (the signal comes at the first flush, whose
    // simulated time depends on the machine's speed)
    let s = f.group("summary").expect("/summary");
    let verdict = str_attr(&s, "verdict");
    let speeds = dataset(&f, "tracking/order1/speed_hz");
    if speeds.iter().any(|&v| v >= 48.0) {
        assert!(verdict.contains(" dB at "), "{verdict}");
    } else if let Some(last) = speeds.last() {
        assert_eq!(
            verdict, "no verdict: no tracking window in the band 48-51.25 Hz",
            "stopped at {last} Hz"
        );
    } else {
        // stopped before the first window's end (issue 19, point 5)
        assert!(
            verdict
                .starts_with("no verdict: not tracked: shorter than one window (8 revolutions = "),
            "{verdict}"
        );
    }
}

#[test]
fn simulate_interrupted_by_sigterm() {
    interrupt_with("TERM");
}

#[test]
fn simulate_interrupted_by_sigint() {
    interrupt_with("INT");
}

/// Off a terminal, `simulate` prints a progress line to stderr every few seconds (SPEC §6:
/// a progress bar only on a terminal); `--quiet` prints none. Two identical 20000 s runs start
/// together, the quiet one first; once the other has printed its first line, the quiet one has
/// run at least as long and must have printed nothing (both are then stopped by SIGINT).
#[test]
fn simulate_progress_line_off_a_terminal_and_quiet() {
    use std::io::{BufRead, BufReader, Read};
    let w = Work::new();
    let spawn = |out: &str, quiet: bool| {
        let mut args = vec![
            "simulate",
            "cases/paper_machine.toml",
            "--duration",
            "20000",
            "--every",
            "1000",
            "-o",
            out,
        ];
        if quiet {
            args.push("--quiet");
        }
        Guarded::new(
            Command::new(assert_cmd::cargo::cargo_bin("rheodyn"))
                .current_dir(&w.dir)
                .args(&args)
                .stdin(Stdio::null())
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .expect("spawn"),
        )
    };
    let mut quiet = spawn("quiet.h5", true);
    let mut loud = spawn("loud.h5", false);
    let mut lines = BufReader::new(loud.stderr.take().expect("stderr")).lines();
    let line = loop {
        match lines.next() {
            Some(Ok(l)) if l.starts_with("simulate: t = ") => break l,
            Some(Ok(_)) => continue,
            other => panic!("no progress line on stderr: {other:?}"),
        }
    };
    // simulate: t = <t> / 20000 s, rotor <hz> Hz, <n> steps/s, ETA <s> s
    let rest = line.strip_prefix("simulate: t = ").expect("prefix");
    let (t, rest) = rest.split_once(" / 20000 s, rotor ").expect("t / duration");
    let (hz, rest) = rest.split_once(" Hz, ").expect("rotor speed");
    let (rate, eta) = rest.split_once(" steps/s, ETA ").expect("rate and ETA");
    let t: f64 = t.parse().expect("t");
    assert!(t > 0.0 && t < 20000.0, "{line}");
    assert!(hz.parse::<f64>().expect("Hz") >= 0.0, "{line}");
    assert!(rate.parse::<f64>().expect("rate") > 0.0, "{line}");
    assert!(
        eta.strip_suffix(" s")
            .expect("ETA unit")
            .parse::<f64>()
            .expect("ETA")
            >= 0.0,
        "{line}"
    );
    assert!(
        quiet.try_wait().expect("try_wait").is_none()
            && loud.try_wait().expect("try_wait").is_none(),
        "both 20000 s runs still going"
    );
    for c in [&*quiet, &*loud] {
        let st = Command::new("kill")
            .args(["-INT", &c.id().to_string()])
            .status()
            .expect("kill");
        assert!(st.success());
    }
    let st = loud.wait().expect("wait");
    assert_eq!(st.code(), Some(EXIT_INTERRUPTED));
    let out = quiet.take().wait_with_output().expect("output");
    assert_eq!(out.status.code(), Some(EXIT_INTERRUPTED));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !stderr.contains("simulate: t ="),
        "--quiet printed progress:\n{stderr}"
    );
    let mut loud_out = String::new();
    loud.stdout
        .take()
        .expect("stdout")
        .read_to_string(&mut loud_out)
        .expect("read");
    for text in [
        &loud_out,
        &String::from_utf8_lossy(&out.stdout).into_owned(),
    ] {
        assert!(
            !text.contains('\r') && !text.contains('\u{1b}'),
            "no progress bar off a terminal: {text:?}"
        );
    }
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
    // of a model built past the loader is tested in tests/it/guards.rs.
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
