//! Studies end to end (SPEC §6 `--set`, `sweep`, `merge`; §8): every row equals the command
//! run by hand with the same `--set` overrides; shards merged are byte-identical to the
//! unsharded table; merge refuses missing, repeated and foreign points; the same seed gives
//! the same draws for any shard split; `--set` and study-file errors name what is wrong.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use assert_cmd::prelude::*;
use tempfile::TempDir;

const EXIT_BAD_INPUT: i32 = 2;
const EXIT_RUN_FAILED: i32 = 3;

fn cases() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases")
}

fn rheodyn(args: &[&str], dir: &Path) -> Output {
    Command::cargo_bin("rheodyn")
        .expect("binary")
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run rheodyn")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}
fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A study file in a temporary directory, its case the shipped paper machine.
fn study(dir: &TempDir, name: &str, body: &str) -> PathBuf {
    let p = dir.path().join(name);
    let case = cases().join("paper_machine.toml");
    fs::write(
        &p,
        format!("case = {:?}\n{body}", case.display().to_string()),
    )
    .unwrap();
    p
}

fn read_csv(p: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(p).unwrap();
    let h = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(str::to_string).collect())
        .collect();
    (h, rows)
}

fn col(h: &[String], name: &str) -> usize {
    h.iter()
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("no column {name} in {h:?}"))
}

fn sweep(dir: &TempDir, study: &Path, out: &str, extra: &[&str]) -> Output {
    let mut args = vec!["sweep", study.to_str().unwrap(), "-o", out];
    args.extend_from_slice(extra);
    rheodyn(&args, dir.path())
}

#[test]
fn tune_grid_rows_equal_hand_runs() {
    let dir = tempfile::tempdir().unwrap();
    let s = study(
        &dir,
        "grid.toml",
        "command = \"tune\"\nargs = [\"--band\", \"48:51.25\"]\n[[vary]]\nkey = \"absorber[*].mass\"\nvalues = [[6.0], [12.0]]\n[[vary]]\nkey = \"materials.absorber.A\"\nrange = { from = 0.001, to = 0.002, points = 2 }\n",
    );
    let o = sweep(&dir, &s, "grid.csv", &["--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (h, rows) = read_csv(&dir.path().join("grid.csv"));
    assert_eq!(rows.len(), 4);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0], i.to_string());
        let mass = &r[col(&h, "absorber[*].mass")];
        let a = &r[col(&h, "materials.absorber.A")];
        // first [[vary]] outermost
        assert_eq!(mass, ["[6.0]", "[12.0]"][i / 2]);
        assert_eq!(a, ["0.001", "0.002"][i % 2]);
        let case = cases().join("paper_machine.toml");
        let hand = rheodyn(
            &[
                "tune",
                case.to_str().unwrap(),
                "--band",
                "48:51.25",
                "-o",
                "hand.csv",
                "--set",
                &format!("absorber[*].mass={mass}"),
                "--set",
                &format!("materials.absorber.A={a}"),
            ],
            dir.path(),
        );
        assert!(hand.status.success(), "{}", stderr(&hand));
        let opt: f64 = r[col(&h, "optimum_hz")].parse().unwrap();
        let lvl: f64 = r[col(&h, "max_level_db")].parse().unwrap();
        let line = format!("optimum: {opt:.4} Hz, max level {lvl:.2} dB over 48:51.25");
        assert!(
            stdout(&hand).contains(&line),
            "row {i}: `{line}` not in\n{}",
            stdout(&hand)
        );
    }
    // different masses give different optima: the overrides reached the computation
    assert_ne!(
        rows[0][col(&h, "optimum_hz")],
        rows[2][col(&h, "optimum_hz")]
    );
}

#[test]
fn response_and_modes_rows_equal_hand_runs() {
    let dir = tempfile::tempdir().unwrap();
    let case = cases().join("paper_machine.toml");
    let s = study(
        &dir,
        "resp.toml",
        "command = \"response\"\nargs = [\"--from\", \"45\", \"--to\", \"55\", \"--points\", \"41\"]\n[[vary]]\nkey = \"absorber[2].tuned_hz\"\nvalues = [[49.0], [51.5]]\n",
    );
    let o = sweep(&dir, &s, "resp.csv", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (h, rows) = read_csv(&dir.path().join("resp.csv"));
    for r in &rows {
        let v = &r[col(&h, "absorber[2].tuned_hz")];
        let hand = rheodyn(
            &[
                "response",
                case.to_str().unwrap(),
                "--from",
                "45",
                "--to",
                "55",
                "--points",
                "41",
                "-o",
                "h.csv",
                "--set",
                &format!("absorber[2].tuned_hz={v}"),
            ],
            dir.path(),
        );
        assert!(hand.status.success(), "{}", stderr(&hand));
        let text = stdout(&hand);
        let mut top = f64::NEG_INFINITY;
        for p in ["paw1", "paw3"] {
            for ax in ["x", "y", "z"] {
                let l: f64 = r[col(&h, &format!("{p}.{ax}.max_level_db"))]
                    .parse()
                    .unwrap();
                top = top.max(l);
                let line = format!("  {p}.{ax}: max {l:.2} dB at ");
                assert!(text.contains(&line), "`{line}` not in\n{text}");
            }
        }
        assert_eq!(r[col(&h, "max_level_db")].parse::<f64>().unwrap(), top);
    }

    let s = study(
        &dir,
        "modes.toml",
        "command = \"modes\"\n[[vary]]\nkey = \"body.mass\"\nvalues = [300.0, 400.0]\n",
    );
    let o = sweep(&dir, &s, "modes.csv", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (h, rows) = read_csv(&dir.path().join("modes.csv"));
    assert_eq!(rows.len(), 2);
    for r in &rows {
        let hand = rheodyn(
            &[
                "modes",
                case.to_str().unwrap(),
                "-o",
                "m.csv",
                "--set",
                &format!("body.mass={}", r[1]),
            ],
            dir.path(),
        );
        assert!(hand.status.success(), "{}", stderr(&hand));
        // the hand run's CSV has the same frequencies, to the last bit
        let (_, mrows) = read_csv(&dir.path().join("m.csv"));
        assert_eq!(mrows.len(), 10);
        for (k, m) in mrows.iter().enumerate() {
            let a: f64 = m[1].parse().unwrap();
            let b: f64 = r[col(&h, &format!("mode{}.f_hz", k + 1))].parse().unwrap();
            assert_eq!(a, b, "mode {}", k + 1);
        }
    }
    assert_ne!(
        rows[0][col(&h, "mode1.f_hz")],
        rows[1][col(&h, "mode1.f_hz")]
    );
}

const RANDOM: &str = "command = \"response\"\nargs = [\"--from\", \"48\", \"--to\", \"51.25\", \"--points\", \"14\"]\n[[vary]]\nkey = \"absorber[*].mass\"\nvalues = [[8.0], [9.0]]\n[random]\nsamples = 7\nseed = 11\n[[random.perturb]]\nkey = \"absorber[*].tuned_hz\"\nrelative_sd = 0.01\n[[random.perturb]]\nkey = \"materials.mount.A\"\nuniform = [-0.1, 0.1]\n";

#[test]
fn shards_merge_byte_equal_and_draws_do_not_depend_on_the_split() {
    let dir = tempfile::tempdir().unwrap();
    let s = study(&dir, "mc.toml", RANDOM);
    let o = sweep(&dir, &s, "all.csv", &["--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let all = fs::read(dir.path().join("all.csv")).unwrap();
    for n in [2, 3] {
        let mut parts = Vec::new();
        for i in 0..n {
            let part = format!("s{i}of{n}.csv");
            let o = sweep(
                &dir,
                &s,
                &part,
                &["--shard", &format!("{i}/{n}"), "--jobs", "1"],
            );
            assert!(o.status.success(), "{}", stderr(&o));
            let (_, rows) = read_csv(&dir.path().join(&part));
            assert!(rows.iter().all(|r| r[0].parse::<u64>().unwrap() % n == i));
            parts.push(part);
        }
        let mut args = vec!["merge", "merged.csv"];
        args.extend(parts.iter().map(String::as_str));
        let m = rheodyn(&args, dir.path());
        assert!(m.status.success(), "{}", stderr(&m));
        assert_eq!(
            fs::read(dir.path().join("merged.csv")).unwrap(),
            all,
            "{n} shards"
        );
    }
    // the draws: 14 points × (4 tunings + A); a relative sd of 1 % and a uniform ±10 %
    let (h, rows) = read_csv(&dir.path().join("all.csv"));
    assert_eq!(rows.len(), 14);
    let mut rel = Vec::new();
    for r in &rows {
        for k in 1..=4 {
            let v = &r[col(&h, &format!("absorber[{k}].tuned_hz"))];
            let x: f64 = v.trim_matches(['[', ']']).parse().unwrap();
            rel.push(x / 50.0 - 1.0);
        }
        let a: f64 = r[col(&h, "materials.mount.A")].parse().unwrap();
        assert!((a / 0.01 - 1.0).abs() <= 0.1, "A = {a}");
        assert_eq!(r[col(&h, "status")], "ok");
    }
    let sd = (rel.iter().map(|x| x * x).sum::<f64>() / rel.len() as f64).sqrt();
    // 56 normal draws of sd 0.01: the sample sd lies within ±35 % with overwhelming odds
    assert!((0.0065..0.0135).contains(&sd), "sample relative sd {sd}");
    let distinct: std::collections::HashSet<&String> = rows
        .iter()
        .map(|r| &r[col(&h, "absorber[1].tuned_hz")])
        .collect();
    assert_eq!(distinct.len(), 14, "every point draws its own values");

    // merge refuses a missing shard, a repeated one and a foreign one (exit 2, naming them)
    let m = rheodyn(&["merge", "bad.csv", "s0of2.csv"], dir.path());
    assert_eq!(m.status.code(), Some(EXIT_BAD_INPUT));
    assert!(
        stderr(&m).contains("missing points 1, 3, 5, 7, 9, 11, 13 of 0-13"),
        "{}",
        stderr(&m)
    );
    let m = rheodyn(
        &["merge", "bad.csv", "s0of2.csv", "s1of2.csv", "s1of3.csv"],
        dir.path(),
    );
    assert_eq!(m.status.code(), Some(EXIT_BAD_INPUT));
    assert!(
        stderr(&m).contains("point 1 is repeated in s1of2.csv and s1of3.csv"),
        "{}",
        stderr(&m)
    );
    let other = study(
        &dir,
        "other.toml",
        &RANDOM.replace("seed = 11", "seed = 12"),
    );
    let o = sweep(&dir, &other, "other.csv", &["--shard", "1/2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m = rheodyn(&["merge", "bad.csv", "s0of2.csv", "other.csv"], dir.path());
    assert_eq!(m.status.code(), Some(EXIT_BAD_INPUT));
    assert!(
        stderr(&m).contains("other.csv: foreign points 1, 3, 5, 7, 9, 11, 13"),
        "{}",
        stderr(&m)
    );
    assert!(
        !dir.path().join("bad.csv").exists(),
        "a refused merge writes nothing"
    );
}

#[test]
fn failed_points_are_recorded_and_the_sweep_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    // a 200 % scatter draws negative tunings for about a third of the points
    let s = study(&dir, "wild.toml", "command = \"check\"\n[random]\nsamples = 12\nseed = 3\n[[random.perturb]]\nkey = \"absorber[1].tuned_hz\"\nrelative_sd = 2.0\n");
    let o = sweep(&dir, &s, "wild.csv", &[]);
    assert_eq!(o.status.code(), Some(EXIT_RUN_FAILED), "{}", stdout(&o));
    let (h, rows) = read_csv(&dir.path().join("wild.csv"));
    assert_eq!(rows.len(), 12);
    let mut failed = 0;
    for r in &rows {
        let x: f64 = r[col(&h, "absorber[1].tuned_hz")]
            .trim_matches(['[', ']'])
            .parse()
            .unwrap();
        if x > 0.0 {
            assert_eq!(r[col(&h, "status")], "ok");
            assert_eq!(r[col(&h, "coordinates")], "10.0");
        } else {
            failed += 1;
            assert_eq!(r[col(&h, "status")], "error");
            let e = &r[col(&h, "error")];
            assert!(
                e.contains("--set absorber[1].tuned_hz=[-")
                    && e.contains("must be finite and > 0 Hz"),
                "{e}"
            );
        }
    }
    assert!(failed > 0 && failed < 12, "{failed} failed");
    assert!(
        stdout(&o).contains(&format!("{failed} failed")),
        "{}",
        stdout(&o)
    );
}

fn set_error(args: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let case = cases().join("paper_machine.toml");
    let mut a = vec!["check", case.to_str().unwrap()];
    for s in args {
        a.extend(["--set", s]);
    }
    let o = rheodyn(&a, dir.path());
    assert_eq!(
        o.status.code(),
        Some(EXIT_BAD_INPUT),
        "{args:?}: {}",
        stdout(&o)
    );
    stderr(&o)
}

#[test]
fn set_overrides_reach_the_case_and_errors_name_them() {
    let dir = tempfile::tempdir().unwrap();
    let case = cases().join("paper_machine.toml");
    let o = rheodyn(
        &[
            "check",
            case.to_str().unwrap(),
            "--set",
            "body.mass=400",
            "--set",
            "absorber[*].mass=[8.0]",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("body: mass 400 kg"), "{}", stdout(&o));
    assert!(
        stdout(&o).contains("absorber masses: 32 kg in 4 absorbers"),
        "{}",
        stdout(&o)
    );

    // one error per rule kind: (override, what the message must say)
    let expected: [(&str, &str); 13] = [
        // a rule on a value
        ("absorber[2].tuned_hz=[-1]", "--set absorber[2].tuned_hz=[-1]: `absorber[2].tuned_hz`: tuning frequencies must be finite and > 0 Hz, got -1"),
        // a rule on a table an override broke
        ("materials.mount.A=2", "--set materials.mount.A=2: `materials.mount`: ∫R = A·Γ(alpha)·beta^(−alpha)"),
        // a choice
        ("absorber[1].axis=\"w\"", "--set absorber[1].axis=\"w\": `absorber[1].axis`: unknown axis \"w\": did you mean \"x\"?"),
        // a wrong type
        ("body.mass=\"heavy\"", "--set body.mass=\"heavy\": `body.mass`: invalid type: string \"heavy\", expected a number"),
        // an unknown key, with the nearest valid one
        ("absorber[1].tunedhz=[50.0]", "--set absorber[1].tunedhz=[50.0]: `absorber[1].tunedhz`: unknown key `tunedhz`: did you mean `tuned_hz`?"),
        // an index out of range, a path that does not exist: what exists
        ("absorber[5].mass=[1.0]", "--set absorber[5].mass=[1.0]: index 5 is out of range: `absorber` has 4 elements ([1] to [4])"),
        ("materials.mont.A=0.01", "`materials` has no `mont`: keys there: `mount`, `absorber`"),
        ("absorber[1].mass[2]=1.0", "index 2 is out of range: `absorber[1].mass` has 1 element ([1] to [1])"),
        // not TOML, no `=`, a bad index, a table set as a value, a value indexed
        ("absorber[1].mass=abc", "`abc` is not a TOML value"),
        ("body.mass", "--set body.mass: no `=`"),
        ("absorber[0].mass=[1.0]", "`[0]` is not an index: indices count from 1"),
        ("materials.mount=1", "`materials.mount` is a table: set one of its keys"),
        ("body.mass[1]=1.0", "`body.mass` is not an array: it cannot be indexed"),
    ];
    for (set, want) in expected {
        let e = set_error(&[set]);
        assert!(e.contains(want), "--set {set}: `{want}` not in {e}");
    }
    // an error the override did not cause keeps the file's own line
    let bad = dir.path().join("bad.toml");
    fs::write(
        &bad,
        fs::read_to_string(&case)
            .unwrap()
            .replace("mass = 350.0", "mass = -350.0"),
    )
    .unwrap();
    let o = rheodyn(
        &[
            "check",
            bad.to_str().unwrap(),
            "--set",
            "absorber[1].mass=[8.0]",
        ],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(EXIT_BAD_INPUT));
    assert!(
        stderr(&o).contains("bad.toml:19:8: `body.mass`"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn study_file_errors_name_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, body: &str| {
        let s = study(&dir, name, body);
        let o = sweep(&dir, &s, "x.csv", &[]);
        assert_eq!(o.status.code(), Some(EXIT_BAD_INPUT), "{body}");
        assert!(!dir.path().join("x.csv").exists());
        stderr(&o)
    };
    let e = run("a.toml", "command = \"tunes\"\n");
    assert!(
        e.contains(
            "a.toml:2:11: `command`: `tunes` is not a command a study runs: did you mean \"tune\"?"
        ),
        "{e}"
    );
    let e = run(
        "b.toml",
        "command = \"check\"\n[[vary]]\nkey = \"absorber[*].mas\"\nvalues = [[1.0]]\n",
    );
    assert!(e.contains("b.toml: grid point 0: ") && e.contains("--set absorber[*].mas=[1.0]: `absorber[1].mas`: unknown key `mas`: did you mean `mass`?"), "{e}");
    let e = run(
        "b2.toml",
        "command = \"check\"\n[[vary]]\nkey = \"absorbers[*].mass\"\nvalues = [[1.0]]\n",
    );
    assert!(e.contains("b2.toml:4:7: `vary[1].key`: `absorbers[*].mass`: the case has no `absorbers`: keys there: `title`, `levels`"), "{e}");
    let e = run(
        "c.toml",
        "command = \"check\"\n[[vary]]\nkey = \"body.mass\"\nvalues = [1.0]\nstep = 2\n",
    );
    assert!(
        e.contains("c.toml:") && e.contains("unknown key `step`"),
        "{e}"
    );
    let e = run(
        "d.toml",
        "command = \"check\"\n[[vary]]\nkey = \"body.mass\"\nvalues = [300.0, -1.0]\n",
    );
    assert!(
        e.contains("grid point 1") && e.contains("--set body.mass=-1.0: `body.mass`"),
        "{e}"
    );
    let e = run(
        "e.toml",
        "command = \"tune\"\nargs = [\"--bnd\", \"48:51\"]\n",
    );
    assert!(e.contains("e.toml: `args`:") && e.contains("--bnd"), "{e}");
    let e = run(
        "f.toml",
        "command = \"check\"\n[random]\nsamples = 0\nseed = 1\n",
    );
    assert!(
        e.contains("f.toml:4:11: `random.samples`: need 1 <= samples"),
        "{e}"
    );
    // an unusable output path: exit 2 before any point runs
    let s = study(&dir, "h.toml", "command = \"check\"\n");
    fs::write(dir.path().join("plain"), "a file, not a directory").unwrap();
    let o = sweep(&dir, &s, "plain/x.csv", &[]);
    assert_eq!(o.status.code(), Some(EXIT_BAD_INPUT));
    assert!(
        stderr(&o).contains("-o plain/x.csv: cannot write there"),
        "{}",
        stderr(&o)
    );
    // --shard slurm outside a job array
    let s = study(&dir, "g.toml", "command = \"check\"\n");
    let o = Command::cargo_bin("rheodyn")
        .unwrap()
        .args([
            "sweep",
            s.to_str().unwrap(),
            "-o",
            "x.csv",
            "--shard",
            "slurm",
        ])
        .env_remove("SLURM_ARRAY_TASK_ID")
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(EXIT_BAD_INPUT));
    assert!(
        stderr(&o).contains("SLURM_ARRAY_TASK_ID is not set"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn simulate_and_validate_rows_equal_hand_runs() {
    let dir = tempfile::tempdir().unwrap();
    let case = cases().join("paper_machine.toml");
    let s = study(&dir, "sim.toml", "command = \"simulate\"\nargs = [\"--duration\", \"0.2\", \"--speed\", \"50\"]\n[[vary]]\nkey = \"absorber[*].mass\"\nvalues = [[6.0], [9.0]]\n");
    let o = sweep(&dir, &s, "sim.csv", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (h, rows) = read_csv(&dir.path().join("sim.csv"));
    for r in &rows {
        let hand = rheodyn(
            &[
                "simulate",
                case.to_str().unwrap(),
                "--duration",
                "0.2",
                "--speed",
                "50",
                "-o",
                "s.h5",
                "--quiet",
                "--set",
                &format!("absorber[*].mass={}", r[1]),
            ],
            dir.path(),
        );
        assert!(hand.status.success(), "{}", stderr(&hand));
        // the row holds the §7 summary figures the hand run prints: per point the vertical
        // (x) level in the band (50 Hz lies in 48-51.25 Hz), and the margin of the verdict
        let out = stdout(&hand);
        for p in ["paw1", "paw3"] {
            let l: f64 = r[col(&h, &format!("{p}.x.peak_level_db"))].parse().unwrap();
            let line = out
                .lines()
                .find(|x| x.starts_with(&format!("  {p}.x (v) ")))
                .map(str::to_string)
                .unwrap_or_default();
            assert!(
                line.contains(&format!(" {l:.2} @ 50.00")),
                "{p}: {l:.2} dB is not in `{line}`"
            );
        }
        let margin: f64 = r[col(&h, "margin_db")].parse().unwrap();
        assert!(
            out.contains(&format!(", {:.2} dB under the 46 dB limit", margin)),
            "margin {margin}: {out}"
        );
    }
    assert_ne!(rows[0][2], rows[1][2]);

    let sdof = cases().join("sdof.toml");
    let s = dir.path().join("val.toml");
    fs::write(&s, format!("case = {:?}\ncommand = \"validate\"\nargs = [\"--at\", \"5\"]\n[[vary]]\nkey = \"body.mass\"\nvalues = [100.0, 130.0]\n", sdof.display().to_string())).unwrap();
    let o = sweep(&dir, &s, "val.csv", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (h, rows) = read_csv(&dir.path().join("val.csv"));
    for r in &rows {
        let hand = rheodyn(
            &[
                "validate",
                sdof.to_str().unwrap(),
                "--at",
                "5",
                "--quiet",
                "--set",
                &format!("body.mass={}", r[1]),
            ],
            dir.path(),
        );
        assert!(hand.status.success(), "{}", stderr(&hand));
        let e: f64 = r[col(&h, "max_error")].parse().unwrap();
        assert!(
            stdout(&hand).contains(&format!("max error {e:.3e}")),
            "{e}: {}",
            stdout(&hand)
        );
        assert_eq!(r[col(&h, "settled")], "1.0");
    }
}

#[test]
fn hdf5_tables_shard_merge_and_resume_like_csv() {
    let dir = tempfile::tempdir().unwrap();
    let s = study(&dir, "mc.toml", RANDOM);
    assert!(sweep(&dir, &s, "all.csv", &[]).status.success());
    assert!(sweep(&dir, &s, "all.h5", &[]).status.success());
    for i in 0..2 {
        let o = sweep(
            &dir,
            &s,
            &format!("p{i}.h5"),
            &["--shard", &format!("{i}/2")],
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    // HDF5 parts merged to CSV: byte-identical to the unsharded CSV
    let m = rheodyn(&["merge", "m.csv", "p0.h5", "p1.h5"], dir.path());
    assert!(m.status.success(), "{}", stderr(&m));
    assert_eq!(
        fs::read(dir.path().join("m.csv")).unwrap(),
        fs::read(dir.path().join("all.csv")).unwrap()
    );
    // the HDF5 table: one dataset per column, typed, complete
    let f = hdf5::File::open(dir.path().join("all.h5")).unwrap();
    assert!(f.attr("complete").unwrap().read_scalar::<bool>().unwrap());
    let (h, rows) = read_csv(&dir.path().join("all.csv"));
    let point = f.dataset("point").unwrap().read_raw::<u64>().unwrap();
    assert_eq!(point, (0..14).collect::<Vec<u64>>());
    let top = f
        .dataset("max_level_db")
        .unwrap()
        .read_raw::<f64>()
        .unwrap();
    for (r, t) in rows.iter().zip(&top) {
        assert_eq!(r[col(&h, "max_level_db")].parse::<f64>().unwrap(), *t);
    }
    // --resume reads an HDF5 table: every point is there, nothing is recomputed
    let o = sweep(&dir, &s, "all.h5", &["--resume"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("14 kept from an earlier run, 0 computed"),
        "{}",
        stdout(&o)
    );
    let m = rheodyn(&["merge", "again.csv", "all.h5"], dir.path());
    assert!(m.status.success(), "{}", stderr(&m));
    assert_eq!(
        fs::read(dir.path().join("again.csv")).unwrap(),
        fs::read(dir.path().join("all.csv")).unwrap()
    );
}
