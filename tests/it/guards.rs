//! Guards against silently wrong numbers at the command line (issue 10, items 7, 8 and 10):
//! the time step against the forcing and the modes, extreme magnitudes, the duration, and
//! negative numbers reaching the validators. Each test starts from the reproduction of the
//! issue (which used to "complete" with exit 0).

use crate::cli_common;

use cli_common::*;

/// Item 7. Before: `--dt 0.05` completed with amplitudes 16× wrong, `--speed 20000` at dt 1e−4
/// forced above Nyquist, `speed_hz = 1e300` completed. Now all three are refused (exit 2)
/// before anything is written.
#[test]
fn a_step_at_or_above_nyquist_is_refused() {
    let w = Work::new();
    for (args, says) in [
        (
            vec![
                "simulate",
                "cases/paper_machine.toml",
                "--dt",
                "0.05",
                "--duration",
                "20",
            ],
            "at rotor speed 53 Hz is at 53 Hz, at or above the Nyquist frequency 1/(2·dt) = 10 Hz",
        ),
        (
            vec![
                "simulate",
                "cases/paper_machine.toml",
                "--speed",
                "20000",
                "--duration",
                "0.1",
            ],
            "at or above the Nyquist frequency 1/(2·dt) = 5000 Hz",
        ),
        (
            vec![
                "validate",
                "cases/paper_machine.toml",
                "--at",
                "50",
                "--dt",
                "0.01",
            ],
            "Nyquist",
        ),
    ] {
        let (stdout, e) = w.expect(&args, EXIT_BAD_INPUT);
        assert!(e.contains(says), "{args:?}:\n{e}");
        assert!(!stdout.contains("completed"), "{stdout}");
    }
    let text = std::fs::read_to_string(w.path("cases/paper_machine.toml"))
        .expect("case")
        .replace(
            "run_up = { from_hz = 46.0, to_hz = 53.0, duration_s = 30.0 }",
            "speed_hz = 1e300",
        );
    w.write("fast.toml", &text);
    let (stdout, e) = w.expect(
        &["simulate", "fast.toml", "--duration", "0.01"],
        EXIT_BAD_INPUT,
    );
    assert!(e.contains("`rotor.speed_hz`"), "{e}");
    assert!(!stdout.contains("completed"));
    assert_eq!(w.listing(""), ["cases", "fast.toml"], "nothing written");
}

/// Item 7, warnings: fewer than 20 steps per period of the forcing or of the highest mode is
/// said on stderr (mode, frequency, steps per period) and stored in the trace's attributes.
#[test]
fn a_coarse_step_warns_naming_the_mode_and_the_trace_records_it() {
    let w = Work::new();
    // the highest elastic frequency as `check` lists it
    let (check, _) = w.expect(&["check", "cases/paper_machine.toml"], 0);
    let listed: Vec<f64> = check
        .lines()
        .skip_while(|l| !l.starts_with("elastic natural frequencies"))
        .skip(2)
        .map_while(|l| l.split_whitespace().nth(1).and_then(|x| x.parse().ok()))
        .collect();
    let fmax = listed.iter().copied().fold(0.0, f64::max);
    assert!(listed.len() == 10 && fmax > 50.0, "{listed:?}");
    let dt = 2e-3;
    let (_, e) = w.expect(
        &[
            "simulate",
            "cases/paper_machine.toml",
            "--dt",
            "2e-3",
            "--duration",
            "1",
            "-o",
            "coarse.h5",
            "--quiet",
        ],
        0,
    );
    let mode = format!("{:.1} steps per period", 1.0 / (fmax * dt));
    assert!(e.contains("warning: the highest mode (mode 10"), "{e}");
    assert!(
        e.contains(&format!("{fmax:.4} Hz")) && e.contains(&mode),
        "{e}"
    );
    let forcing = format!("{:.1} steps per period", 1.0 / (53.0 * dt));
    assert!(
        e.contains("the forcing of order 1 at 53 Hz") && e.contains(&forcing),
        "{e}"
    );
    let f = open_h5(&w.path("coarse.h5"));
    let stored = str_attr(&f, "step_warnings");
    assert!(
        stored.contains(&mode) && stored.contains(&forcing),
        "{stored}"
    );
    let spp = f
        .attr("steps_per_period_forcing")
        .and_then(|a| a.read_scalar::<f64>())
        .expect("attr");
    assert!((spp - 1.0 / (53.0 * dt)).abs() < 1e-9);
    // the default step has no warning, and says so
    w.expect(
        &[
            "simulate",
            "cases/paper_machine.toml",
            "--duration",
            "0.1",
            "-o",
            "fine.h5",
            "-q",
        ],
        0,
    );
    assert_eq!(
        str_attr(&open_h5(&w.path("fine.h5")), "step_warnings"),
        "none"
    );
}

/// Item 10. Before: `--dt 1 --duration 0.5` simulated to 1.0 s; `--dt -1e-4` was "unexpected
/// argument '-1'". Now the duration is honoured or refused, and negative numbers get the
/// validators' messages.
#[test]
fn the_duration_is_honoured_or_refused_and_negative_numbers_reach_the_validators() {
    let w = Work::new();
    for (args, says) in [
        (
            vec!["simulate", "cases/paper_machine.toml", "--dt", "1", "--duration", "0.5"],
            "--duration 0.5 s is shorter than one time step (--dt 1 s)",
        ),
        (
            vec!["simulate", "cases/paper_machine.toml", "--dt", "3e-4", "--duration", "1"],
            "is not a whole number of time steps of --dt 0.0003 s (3333.3333 steps); use --duration 0.9999 or 1.0002",
        ),
        (
            vec!["simulate", "cases/paper_machine.toml", "--dt", "-1e-4"],
            "--dt -0.0001: the time step must be finite and > 0 s",
        ),
        (
            vec!["simulate", "cases/paper_machine.toml", "--speed", "-50"],
            "--speed -50: must be finite and > 0 Hz",
        ),
        (
            vec!["validate", "cases/paper_machine.toml", "--dt", "-1e-4"],
            "--dt -0.0001: the time step must be finite and > 0 s",
        ),
        (
            vec!["response", "cases/paper_machine.toml", "--from", "-5"],
            "--from -5 --to 60: need 0 < from <= to (Hz)",
        ),
        (
            vec!["tune", "cases/paper_machine.toml", "--band", "-48:51"],
            "--band -48:51: expected LO:HI in Hz with 0 < LO < HI",
        ),
    ] {
        let (_, e) = w.expect(&args, EXIT_BAD_INPUT);
        assert!(e.contains(says.split("; use").next().unwrap_or(says)), "{args:?}:\n{e}");
        assert!(!e.contains("unexpected argument"), "{e}");
    }
    // a duration that is a whole number of steps ends exactly there
    w.expect(
        &[
            "simulate",
            "cases/paper_machine.toml",
            "--dt",
            "1e-3",
            "--duration",
            "0.5",
            "--every",
            "1",
            "-o",
            "half.h5",
            "-q",
        ],
        0,
    );
    let t = dataset(&open_h5(&w.path("half.h5")), "time");
    assert_eq!(t.len(), 501);
    assert!((t[500] - 0.5).abs() < 1e-12, "{}", t[500]);
}

/// Item 8 at the command line (before: a body mass of 1e300 kg blew up at the first step,
/// exit 3): refused by the loader for every command, naming the key, nothing written.
#[test]
fn extreme_magnitudes_are_refused_by_every_command() {
    let w = Work::new();
    let text = std::fs::read_to_string(w.path("cases/paper_machine.toml"))
        .expect("case")
        .replace("mass = 350.0", "mass = 1e300");
    w.write("heavy_body.toml", &text);
    for cmd in ["check", "simulate", "response", "modes"] {
        let (_, e) = w.expect(&[cmd, "heavy_body.toml"], EXIT_BAD_INPUT);
        assert!(e.contains("`body.mass`: 1e300 kg"), "{cmd}: {e}");
    }
    assert_eq!(w.listing(""), ["cases", "heavy_body.toml"]);
}

/// Item 12. Before: `validate` of a valid case (mount α = 1) exited 1 "NOT settled" with an
/// error of 1.8e−3, because the settle time it wanted (985 s) was above its 300 s cap. Now it
/// says plainly that the case cannot be validated at that speed within the limit, why (the
/// slowest excited mode and its decay) and what would do (exit 4); given that time it settles
/// and agrees. (A start from rest, `--start rest`; the default steady start needs no settle
/// time: next test.)
#[test]
fn validate_says_plainly_when_the_transient_outlives_the_limit() {
    let w = Work::new();
    let needed = needed_duration_of_the_exponential_mount(&w);
    assert!(needed > 300.0, "{needed}");
}

/// The same case from its steady state (the default start): every level starts on the
/// scheme's own harmonic steady state, the first two windows are confirmed settled, and the
/// case agrees — where a start from rest needed 3184 s of simulated time (the ignored test
/// below: about 10 minutes) it simulates 2 s.
#[test]
fn the_same_case_from_its_steady_state_agrees_in_two_windows() {
    let w = Work::new();
    let text = std::fs::read_to_string(w.path("cases/paper_machine.toml"))
        .expect("case")
        .replacen("alpha = 0.1", "alpha = 1.0", 1);
    w.write("exp_mount.toml", &text);
    let (stdout, _) = w.expect(&["validate", "exp_mount.toml", "--at", "50", "--quiet"], 0);
    assert!(
        stdout.contains("started on the scheme's own steady state; fit from 0.00 s over 50 periods (1.000 s), simulated 2.00 s"),
        "{stdout}"
    );
    assert!(stdout.contains("(settled)"), "{stdout}");
    assert!(stdout.contains("agreement: largest error"), "{stdout}");
}

/// `validate exp_mount.toml --at 50 --start rest --quiet` and `extra`.
fn exp_mount_from_rest<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "validate",
        "exp_mount.toml",
        "--at",
        "50",
        "--start",
        "rest",
        "--quiet",
    ];
    args.extend_from_slice(extra);
    args
}

/// The paper machine with an exponential mount kernel (α = 1, a mode decaying at 0.005 1/s)
/// at 50 Hz from rest: refused with exit 4 and the reason; returns the `--max-duration` it
/// says would do.
fn needed_duration_of_the_exponential_mount(w: &Work) -> f64 {
    let text = std::fs::read_to_string(w.path("cases/paper_machine.toml"))
        .expect("case")
        .replacen("alpha = 0.1", "alpha = 1.0", 1);
    w.write("exp_mount.toml", &text);
    let (stdout, e) = w.expect(&exp_mount_from_rest(&[]), EXIT_CANNOT_VALIDATE);
    assert!(!stdout.contains("DISAGREEMENT"), "{stdout}");
    assert!(
        e.contains("cannot be validated at 50 Hz within 300 s of simulated time"),
        "{e}"
    );
    assert!(
        e.contains("slowest excited mode (11.1778 Hz) decays at only 0.0050 1/s"),
        "{e}"
    );
    e.split("--max-duration ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .expect("the duration that would do")
}

/// The duration the refusal names does settle and agree. Heavy (about 3200 s of simulated
/// time at 3378 steps per period, twice: about 10 minutes on one core):
/// `cargo test --release --test it -- guards:: --ignored`.
#[test]
#[ignore = "heavy: ~10 min; cargo test --release --test it -- guards:: --ignored"]
fn the_duration_the_refusal_names_settles_and_agrees() {
    let w = Work::new();
    let needed = needed_duration_of_the_exponential_mount(&w);
    let limit = needed.to_string();
    let (stdout, _) = w.expect(&exp_mount_from_rest(&["--max-duration", &limit]), 0);
    assert!(
        stdout.contains("(settled)") && stdout.contains("agreement"),
        "{stdout}"
    );
}
