//! Records: sampled accelerations integrated against closed forms and exact piecewise-linear
//! references, the rest-drift baseline, and reading them from files.

use super::*;

/// The half-sine's acceleration (closed form) for a pulse starting at `t0`, for sampling.
fn half_sine_accel(t: f64, t0: f64) -> f64 {
    let tau = t - t0;
    if (0.0..=D).contains(&tau) {
        A * (PI * tau / D).sin()
    } else {
        0.0
    }
}

/// Largest error (v over A·D, u over A·D²) of a record of the half-sine starting at `t0`,
/// sampled every `h`, at times off and on the grid over `[0, end]`.
fn half_sine_record_error(h: f64, t0: f64, end: f64) -> f64 {
    let n = (end / h).round() as usize + 1;
    let samples = (0..n).map(|k| half_sine_accel(k as f64 * h, t0)).collect();
    let rec = Record::from_samples("hs.csv".into(), "x", h, samples, Drift::None).unwrap();
    let mut worst: f64 = 0.0;
    for i in 0..=3000 {
        let t = end * i as f64 / 3000.0;
        let m = rec.motion(t);
        let (v, u) = half_sine_ref(t - t0);
        worst = worst
            .max((m.velocity - v).abs() / (A * D))
            .max((m.displacement - u).abs() / (A * D * D));
    }
    worst
}

#[test]
fn record_of_a_half_sine_converges_at_second_order() {
    // the pulse's ends on the samples of both grids (kinks between samples would add an
    // O(h²) term whose constant depends on where they fall)
    let (t0, end) = (4.0 * D, 8.0 * D);
    let h = D / 16.0;
    let e1 = half_sine_record_error(h, t0, end);
    let e2 = half_sine_record_error(h / 2.0, t0, end);
    let order = (e1 / e2).log2();
    // leading term: the trapezoid rule, Δv ≈ (h²/12)·∫ä = (h/D)²·(π/6)·AD, carried into u
    assert!(e2 < 5e-3, "error {e2} at h = {}", h / 2.0);
    assert!(
        (1.9..2.1).contains(&order),
        "observed order {order} (errors {e1}, {e2})"
    );
}

/// A piecewise-linear acceleration with kinks at samples: `a0 + Σ m_j R(t − t_j)`, with its
/// exact velocity `a0 t + Σ m_j R²/2` and displacement `a0 t²/2 + Σ m_j R³/6`.
struct Kinked {
    h: f64,
}

impl Kinked {
    const A0: f64 = 0.5;
    const KINKS: [(usize, f64); 5] = [(0, 3.0), (17, -8.0), (40, 12.0), (41, -9.0), (77, 5.0)];

    fn at(&self, t: f64) -> (f64, f64, f64) {
        let (mut a, mut v, mut u) = (Self::A0, Self::A0 * t, Self::A0 * t * t / 2.0);
        for (j, m) in Self::KINKS {
            let x = ramp(t - j as f64 * self.h);
            a += m * x;
            v += m * x * x / 2.0;
            u += m * x.powi(3) / 6.0;
        }
        (a, v, u)
    }

    fn samples(&self, n: usize, offset: f64) -> Vec<f64> {
        (0..n)
            .map(|k| self.at(k as f64 * self.h).0 + offset)
            .collect()
    }
}

const N: usize = 101;

#[test]
fn record_of_a_piecewise_linear_acceleration_is_integrated_exactly() {
    let sig = Kinked { h: 0.01 };
    let rec = Record::from_samples(
        "pl.csv".into(),
        "x",
        sig.h,
        sig.samples(N, 0.0),
        Drift::None,
    )
    .unwrap();
    let end = (N - 1) as f64 * sig.h;
    close(rec.end_s(), end, 0.0, "end");
    for i in 0..=300 {
        let t = (0.0037 * i as f64).min(end);
        let (a, v, u) = sig.at(t);
        let m = rec.motion(t);
        close(m.acceleration, a, 1e-13, &format!("a at {t}"));
        close(m.velocity, v, 1e-13, &format!("v at {t}"));
        close(m.displacement, u, 1e-13, &format!("u at {t}"));
    }
    // after the end: no acceleration, the end velocity kept
    let (_, ve, ue) = sig.at(end);
    for t in [end + 1e-3, end + 0.5, end + 3.0] {
        let m = rec.motion(t);
        close(m.acceleration, 0.0, 0.0, "a after the end");
        close(m.velocity, ve, 1e-13, "v after the end");
        close(
            m.displacement,
            ue + ve * (t - end),
            1e-12,
            "u after the end",
        );
    }
    assert_eq!(rec.motion(-0.1), Motion::default());
}

#[test]
fn rest_drift_brings_an_offset_record_to_rest_by_the_stated_baseline() {
    let sig = Kinked { h: 0.01 };
    let c = 0.37;
    let path = PathBuf::from("drift.csv");
    let rest =
        Record::from_samples(path.clone(), "x", sig.h, sig.samples(N, c), Drift::Rest).unwrap();
    let none = Record::from_samples(path, "x", sig.h, sig.samples(N, c), Drift::None).unwrap();
    let tt = (N - 1) as f64 * sig.h;
    // as recorded, exactly: the kinked signal plus c t, c t²/2
    let raw = |t: f64| {
        let (a, v, u) = sig.at(t);
        (a + c, v + c * t, u + c * t * t / 2.0)
    };
    let (_, vv, uu) = raw(tt);
    let c0 = 2.0 * (3.0 * uu - vv * tt) / (tt * tt);
    let c1 = 6.0 * (vv * tt - 2.0 * uu) / (tt * tt * tt);
    close(rest.baseline().0, c0, 1e-12, "c0");
    close(rest.baseline().1, c1, 1e-12, "c1");
    assert_eq!(none.baseline(), (0.0, 0.0));

    let end = rest.motion(tt);
    close(end.velocity, 0.0, 1e-12, "v(T)");
    close(end.displacement, 0.0, 1e-12, "u(T)");
    for i in 0..=250 {
        let t = (0.0041 * i as f64).min(tt);
        let (a, v, u) = raw(t);
        let (ac, vc, uc) = (
            c0 + c1 * t,
            c0 * t + c1 * t * t / 2.0,
            c0 * t * t / 2.0 + c1 * t.powi(3) / 6.0,
        );
        let m = rest.motion(t);
        close(m.acceleration, a - ac, 1e-12, &format!("a at {t}"));
        close(m.velocity, v - vc, 1e-12, &format!("v at {t}"));
        close(m.displacement, u - uc, 1e-12, &format!("u at {t}"));
        // the same against the record integrated as recorded
        let n = none.motion(t);
        close(
            m.velocity,
            n.velocity - vc,
            1e-12,
            &format!("v vs none at {t}"),
        );
        close(
            m.displacement,
            n.displacement - uc,
            1e-12,
            &format!("u vs none at {t}"),
        );
    }
    for t in [tt + 0.01, tt + 10.0] {
        let m = rest.motion(t);
        assert_eq!((m.velocity, m.acceleration), (0.0, 0.0));
        close(m.displacement, 0.0, 1e-12, "u after the end");
    }
}

#[test]
fn rest_drift_of_a_constant_record_removes_the_constant() {
    let rec =
        Record::from_samples("c.csv".into(), "z", 0.002, vec![2.5; 500], Drift::Rest).unwrap();
    close(rec.baseline().0, 2.5, 1e-12, "c0");
    close(rec.baseline().1, 0.0, 1e-12, "c1");
    for t in [0.0, 0.1234, 0.5, 0.998, 2.0] {
        let m = rec.motion(t);
        close(m.acceleration, 0.0, 1e-12, "a");
        close(m.velocity, 0.0, 1e-12, "v");
        close(m.displacement, 0.0, 1e-12, "u");
    }
}

#[test]
fn from_samples_refuses_what_is_not_a_record() {
    let p = PathBuf::from("given/path.csv");
    let cases = [
        (0.0, vec![0.0, 1.0], "interval"),
        (f64::NAN, vec![0.0, 1.0], "interval"),
        (0.01, vec![1.0], "at least 2"),
        (0.01, vec![0.0, 1.0, f64::NAN], "sample 3"),
        (0.01, vec![0.0, f64::INFINITY], "sample 2"),
    ];
    for (h, s, want) in cases {
        let e = Record::from_samples(p.clone(), "x", h, s, Drift::Rest).unwrap_err();
        assert_eq!(e.path, p);
        let text = e.to_string();
        assert!(
            text.starts_with("given/path.csv: ") && text.contains(want),
            "{text}"
        );
    }
}

// ---- files ----

fn write(dir: &tempfile::TempDir, name: &str, text: &[u8]) -> PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn read_takes_the_named_column_scaled_past_comments_blank_lines_and_crlf() {
    let dir = tempfile::tempdir().unwrap();
    let text = "\u{feff}# floor record\r\n\r\n t_s , x , z\r\n# units m/s²\r\n0,1,junk\r\n0.5, 2 ,\r\n\r\n1.0,-3,9\r\n";
    let p = write(&dir, "floor.csv", text.as_bytes());
    let rec = Record::read(&p, "x", 9.81, Drift::None).unwrap();
    assert_eq!(rec.samples(), &[9.81, 2.0 * 9.81, -3.0 * 9.81]);
    assert_eq!((rec.interval_s(), rec.end_s()), (0.5, 1.0));
    assert_eq!(rec.path(), p.as_path());
    assert_eq!(rec.column(), "x");
    assert_eq!(rec.drift(), Drift::None);
    assert_eq!(rec.last_line(), Some(8));
    // the interval is t_last/(N − 1): a file's rounding within 1e-6 is accepted
    let p = write(&dir, "round.csv", b"t_s,x\n0,0\n0.1000000001,1\n0.2,2\n");
    let rec = Record::read(&p, "x", 1.0, Drift::Rest).unwrap();
    assert_eq!(rec.interval_s(), 0.1);
}

/// Read `text` as `name` and return the error, checking the file and line it names.
fn read_err(name: &str, text: &[u8], column: &str, line: Option<usize>) -> RecordError {
    let dir = tempfile::tempdir().unwrap();
    let p = write(&dir, name, text);
    let e = Record::read(&p, column, 1.0, Drift::Rest).expect_err(name);
    assert_eq!(e.path, p, "{e}");
    assert_eq!(e.line, line, "{e}");
    let shown = e.to_string();
    let prefix = match line {
        Some(l) => format!("{}:{l}:", p.display()),
        None => format!("{}:", p.display()),
    };
    assert!(shown.starts_with(&prefix), "{shown} (want {prefix})");
    e
}

fn says(e: &RecordError, parts: &[&str]) {
    for part in parts {
        assert!(e.message.contains(part), "`{}` lacks `{part}`", e.message);
    }
}

#[test]
fn read_errors_name_the_file_the_line_and_what_would_do() {
    let e = read_err("empty.csv", b"# only a comment\n\n", "x", None);
    says(&e, &["no header", "t_s,x,z"]);

    let e = read_err("noheader.csv", b"# c\n0,1\n0.1,2\n", "x", Some(2));
    says(&e, &["header", "found numbers"]);

    let e = read_err(
        "missing.csv",
        b"# c\n# c\nt_s,x,accel_z\n0,1,1\n",
        "acel_z",
        Some(3),
    );
    says(
        &e,
        &[
            "no column `acel_z`",
            "did you mean `accel_z`?",
            "`t_s`, `x`, `accel_z`",
        ],
    );
    let e = read_err("far.csv", b"t_s,x\n0,1\n", "vertical", Some(1));
    assert!(!e.message.contains("did you mean"), "{e}");

    let e = read_err("time.csv", b"t_s,x\n0,1\n", "t_s", Some(1));
    says(&e, &["time column"]);

    let e = read_err("dup.csv", b"t_s,x,x\n0,1,1\n", "x", Some(1));
    says(&e, &["more than once"]);

    let e = read_err("fields.csv", b"t_s,x,z\n0,1,2\n\n0.1,2\n", "x", Some(4));
    says(&e, &["2 field(s)", "3 columns"]);

    let e = read_err("text.csv", b"t_s,x\n0,1\n# c\n0.1,abc\n", "x", Some(4));
    assert_eq!(e.column, Some(2));
    assert!(e.to_string().contains(":4: column 2: "), "{e}");
    says(&e, &["`x`", "`abc`, not a number"]);

    let e = read_err("nan.csv", b"t_s,x\n0,1\n0.1,NaN\n", "x", Some(3));
    says(&e, &["not a finite number"]);
    let e = read_err("inf.csv", b"t_s,x\n0,1\n0.1,1\n0.2,-inf\n", "x", Some(4));
    says(&e, &["not a finite number"]);
    let e = read_err("empty_cell.csv", b"t_s,x\n0,1\n,2\n", "x", Some(3));
    assert_eq!(e.column, Some(1));
    says(&e, &["is empty"]);
    let e = read_err("utf8.csv", b"t_s,x\n0,1\n0.1,\xff\n", "x", Some(3));
    says(&e, &["UTF-8"]);

    let e = read_err("one.csv", b"t_s,x\n\n0,1\n", "x", Some(3));
    says(&e, &["1 sample(s)", "at least 2"]);
    let e = read_err("none.csv", b"t_s,x\n", "x", Some(1));
    says(&e, &["0 sample(s)"]);

    let e = read_err("start.csv", b"t_s,x\n# c\n0.1,1\n0.2,1\n", "x", Some(3));
    assert_eq!(e.column, Some(1));
    says(&e, &["starts at 0", "0.1 s"]);

    let e = read_err("back.csv", b"t_s,x\n0,1\n0.1,1\n0.1,1\n", "x", Some(4));
    says(&e, &["must increase", "line 3"]);

    let text = b"# c\nt_s,x\n0,0\n0.001,1\n\n# gap\n0.002,2\n0.0035,3\n";
    let e = read_err("uneven.csv", text, "x", Some(8));
    says(
        &e,
        &[
            "uniformly sampled",
            "0.0015 s from line 7",
            "0.001 s (lines 3–4)",
            "1e-6",
        ],
    );
}

#[test]
fn read_errors_without_a_line() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("absent.csv");
    let e = Record::read(&p, "x", 1.0, Drift::Rest).unwrap_err();
    assert_eq!((e.path.as_path(), e.line), (p.as_path(), None));
    assert!(
        e.to_string()
            .starts_with(&format!("{}: cannot read", p.display())),
        "{e}"
    );

    let p = write(&dir, "ok.csv", b"t_s,x\n0,1\n1,2\n");
    let e = Record::read(&p, "x", f64::NAN, Drift::Rest).unwrap_err();
    assert!(e.message.contains("scale"), "{e}");
    let e = Record::read(&p, "x", 1e308, Drift::Rest).unwrap_err();
    assert_eq!(e.line, Some(3), "{e}");
}

#[test]
fn check_covers_names_the_last_line() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::from("t_s,x\n");
    for k in 0..=90 {
        text += &format!("{},{}\n", k as f64 / 100.0, (k as f64).sin());
    }
    let p = write(&dir, "short.csv", text.as_bytes());
    let rec = Record::read(&p, "x", 1.0, Drift::Rest).unwrap();
    assert_eq!(rec.check_covers(0.9), Ok(()));
    assert_eq!(rec.check_covers(0.5), Ok(()));
    let e = rec.check_covers(2.0).unwrap_err();
    assert_eq!((e.path.as_path(), e.line), (p.as_path(), Some(92)));
    says(
        &e,
        &["the record ends at 0.9 s (line 92) but the run lasts 2 s"],
    );

    let rec = Record::from_samples("mem".into(), "x", 0.1, vec![0.0; 11], Drift::None).unwrap();
    let e = rec.check_covers(1.5).unwrap_err();
    says(&e, &["ends at 1 s (sample 11)"]);
}

#[test]
fn check_resolution_says_what_interval_would_do() {
    let rec =
        Record::from_samples("r.csv".into(), "x", 0.001, vec![0.0; 100], Drift::None).unwrap();
    assert_eq!(rec.check_resolution(100.0, 10.0), Ok(()));
    assert_eq!(rec.check_resolution(0.0, 10.0), Ok(()));
    let e = rec.check_resolution(100.0, 20.0).unwrap_err();
    assert_eq!(e.path, PathBuf::from("r.csv"));
    says(
        &e,
        &[
            "every 0.001 s",
            "10 samples per period",
            "100 Hz",
            "20 needed",
            "at most 0.0005 s",
        ],
    );
}
