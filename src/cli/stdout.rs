//! Standard output and standard error that never panic (SPEC §6: "a closed stdout ends a
//! command quietly, without a panic").
//!
//! `println!`/`eprintln!` panic when the stream cannot be written (exit 101). The command line
//! prints through [`outln!`] and [`errln!`] instead, which go to [`line`]:
//!
//! * a closed pipe (`rheodyn check case.toml | head -1`, `EPIPE`): everything further on that
//!   stream is discarded silently and the command goes on to its normal end (its files are
//!   still written and its exit status is unchanged);
//! * any other write error (`> /dev/full`: `ENOSPC`): the stream is given up and the error is
//!   remembered; [`finish`] turns it into a run failure (exit 3) when the command would
//!   otherwise have succeeded, and says so on stderr when stderr still works.

use std::fmt;
use std::io::{ErrorKind, Write};
use std::sync::Mutex;

/// One of the two standard streams.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    Out,
    Err,
}

#[derive(Debug, Default)]
struct State {
    /// The stream is no longer written (closed pipe or failure).
    closed: bool,
    /// The first write error other than a closed pipe.
    failure: Option<String>,
}

static OUT: Mutex<State> = Mutex::new(State {
    closed: false,
    failure: None,
});
static ERR: Mutex<State> = Mutex::new(State {
    closed: false,
    failure: None,
});

fn state(s: Stream) -> std::sync::MutexGuard<'static, State> {
    let m = match s {
        Stream::Out => &OUT,
        Stream::Err => &ERR,
    };
    m.lock().unwrap_or_else(|p| p.into_inner())
}

fn record(st: &mut State, e: std::io::Error) {
    st.closed = true;
    if e.kind() != ErrorKind::BrokenPipe && st.failure.is_none() {
        st.failure = Some(e.to_string());
    }
}

/// Write `args` and a line break to the stream (see the module docs: never panics).
pub fn line(stream: Stream, args: fmt::Arguments) {
    write(stream, |w| {
        w.write_fmt(args).and_then(|()| w.write_all(b"\n"))
    });
}

/// Write `text` as it is (no line break added) to the stream, e.g. clap's rendered `--help`
/// (see the module docs: never panics; a failure is remembered for [`finish`]).
pub fn text(stream: Stream, text: &str) {
    write(stream, |w| w.write_all(text.as_bytes()));
}

fn write(stream: Stream, f: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) {
    let mut st = state(stream);
    if st.closed {
        return;
    }
    let result = match stream {
        Stream::Out => f(&mut std::io::stdout().lock()),
        Stream::Err => f(&mut std::io::stderr().lock()),
    };
    if let Err(e) = result {
        record(&mut st, e);
    }
}

/// Flush standard output (it is line-buffered; an error surfaces here at the latest).
pub fn flush() {
    let mut st = state(Stream::Out);
    if !st.closed {
        if let Err(e) = std::io::stdout().lock().flush() {
            record(&mut st, e);
        }
    }
}

/// The exit status once the command has returned `status`: a failed (not closed) stdout or
/// stderr turns a success into a run failure (exit 3), reported on stderr when it still works.
pub fn finish(status: i32) -> i32 {
    flush();
    let out = state(Stream::Out).failure.clone();
    let err = state(Stream::Err).failure.clone();
    if let Some(e) = &out {
        line(
            Stream::Err,
            format_args!("error: cannot write to standard output: {e}"),
        );
    }
    if status == super::EXIT_OK && (out.is_some() || err.is_some()) {
        super::EXIT_RUN_FAILED
    } else {
        status
    }
}

/// `println!` that never panics (module docs).
macro_rules! outln {
    () => {
        $crate::cli::stdout::line($crate::cli::stdout::Stream::Out, format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::cli::stdout::line($crate::cli::stdout::Stream::Out, format_args!($($arg)*))
    };
}

/// `eprintln!` that never panics (module docs).
macro_rules! errln {
    ($($arg:tt)*) => {
        $crate::cli::stdout::line($crate::cli::stdout::Stream::Err, format_args!($($arg)*))
    };
}
