//! Issue 22, item 13: every write to standard output is checked. `rheodyn --help > /dev/full`
//! used to exit 0 (clap printed the help and its write error was dropped); now help, version
//! and every command's printout that cannot be written are a failure (exit 3) said on stderr,
//! while a closed pipe (`| head -1`) still ends quietly with the command's own status.

use std::fs;
use std::process::Stdio;

use crate::cli_common::*;

fn full() -> fs::File {
    fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .expect("/dev/full")
}

/// `rheodyn ARGS > /dev/full` must fail with exit 3 and say why on stderr, never panic.
fn refuses_full_stdout(w: &Work, args: &[&str]) {
    let out = w
        .command(args)
        .stdout(full())
        .stderr(Stdio::piped())
        .output()
        .expect("run");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(EXIT_RUN_FAILED),
        "rheodyn {args:?} > /dev/full:\n{stderr}"
    );
    assert!(
        stderr.contains("cannot write to standard output: No space left on device"),
        "rheodyn {args:?} > /dev/full:\n{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

const COMMANDS: [&str; 8] = [
    "check", "response", "modes", "simulate", "tune", "validate", "sweep", "merge",
];

#[test]
fn help_and_version_to_a_full_device_fail() {
    let w = Work::new();
    refuses_full_stdout(&w, &["--help"]);
    refuses_full_stdout(&w, &["-h"]);
    refuses_full_stdout(&w, &["--version"]);
    refuses_full_stdout(&w, &["help"]);
    for c in COMMANDS {
        refuses_full_stdout(&w, &[c, "--help"]);
        refuses_full_stdout(&w, &["help", c]);
    }
}

#[test]
fn help_still_prints_and_ends_quietly_on_a_closed_pipe() {
    let w = Work::new();
    let help = w.ok(&["--help"]);
    for c in COMMANDS {
        assert!(help.contains(c), "{help}");
    }
    assert!(w.ok(&["--version"]).starts_with("rheodyn "));
    // the reading end is gone before the command starts: exit 0, nothing on stderr
    for args in [
        vec!["--help"],
        vec!["simulate", "--help"],
        vec!["--version"],
    ] {
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(reader);
        let out = w
            .command(&args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .expect("run");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
    // a usage error is still exit 2 on stderr
    assert!(w
        .fails(&["--no-such-flag"], EXIT_BAD_INPUT)
        .contains("--no-such-flag"));
}

#[test]
fn every_command_s_printout_to_a_full_device_fails() {
    let w = Work::new();
    for args in [
        vec!["check", "cases/sdof.toml"],
        vec!["modes", "cases/sdof.toml", "-o", "o/m.csv"],
        vec![
            "response",
            "cases/sdof.toml",
            "--points",
            "11",
            "-o",
            "o/r.csv",
        ],
        vec![
            "simulate",
            "cases/sdof.toml",
            "--duration",
            "0.1",
            "-o",
            "o/s.h5",
        ],
        vec![
            "tune",
            "cases/paper_machine.toml",
            "--band",
            "48:51.25",
            "-o",
            "o/t.csv",
        ],
        vec!["validate", "cases/sdof.toml"],
    ] {
        refuses_full_stdout(&w, &args);
    }
}
