//! A study killed midway (SIGTERM) keeps every finished row and exits 130; rerun with
//! `--resume` it ends with every point exactly once, and the points finished before the kill
//! are not recomputed. The proof of "not recomputed" does not rely on timing: a figure of a
//! finished row is altered in the incomplete file before resuming, and the alteration
//! survives into the final table (a recomputed row would carry the true figure again); the
//! sweep's own count of computed points agrees.

use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use assert_cmd::prelude::*;

fn read_csv(p: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::ReaderBuilder::new()
        .flexible(true)
        .from_path(p)
        .unwrap();
    let h: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .filter_map(Result::ok)
        .map(|x| x.iter().map(str::to_string).collect::<Vec<String>>())
        .filter(|x: &Vec<String>| x.len() == h.len())
        .collect();
    (h, rows)
}

#[test]
fn killed_study_resumes_without_recomputing_finished_points() {
    let dir = tempfile::tempdir().unwrap();
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper_machine.toml");
    let study = dir.path().join("slow.toml");
    // 8 points of a fine response grid: each takes a noticeable time on one thread
    fs::write(
        &study,
        format!(
            "case = {:?}\ncommand = \"response\"\nargs = [\"--from\", \"40\", \"--to\", \"60\", \"--points\", \"150000\"]\n[[vary]]\nkey = \"absorber[*].tuned_hz\"\nrange = {{ from = 49.0, to = 51.0, points = 8 }}\n",
            case.display().to_string()
        ),
    )
    .unwrap();
    let run = |extra: &[&str]| {
        let mut c = Command::cargo_bin("rheodyn").unwrap();
        c.args([
            "sweep",
            study.to_str().unwrap(),
            "-o",
            "slow.csv",
            "--jobs",
            "1",
        ])
        .args(extra)
        .current_dir(dir.path())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
        c
    };
    let mut child = run(&[]).spawn().unwrap();
    let incomplete = dir.path().join("slow.incomplete.csv");
    // wait for two finished rows (an event in the file), then SIGTERM
    let t0 = Instant::now();
    loop {
        if incomplete.exists() && read_csv(&incomplete).1.len() >= 2 {
            break;
        }
        if let Some(st) = child.try_wait().unwrap() {
            panic!("the sweep ended before two rows were written: {st:?}");
        }
        assert!(t0.elapsed() < Duration::from_secs(120), "no rows written");
        std::thread::sleep(Duration::from_millis(5));
    }
    let st = Command::new("kill")
        .arg("-TERM")
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(st.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        !dir.path().join("slow.csv").exists(),
        "no complete table after a kill"
    );
    let (h, before) = read_csv(&incomplete);
    let k = before.len();
    assert!((2..8).contains(&k), "{k} rows finished before the kill");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains(&format!("{k} computed")) && stdout.contains("interrupted"),
        "{stdout}"
    );

    // alter a figure of the first finished row: only a recomputation could restore it
    let level = h.iter().position(|c| c == "max_level_db").unwrap();
    let text = fs::read_to_string(&incomplete).unwrap();
    let victim = before[0].clone();
    let mut altered = victim.clone();
    altered[level] = "12345".into();
    let text = text.replacen(&victim.join(","), &altered.join(","), 1);
    fs::write(&incomplete, text).unwrap();

    let out = run(&["--resume"]).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains(&format!(
            "{k} kept from an earlier run, {} computed, 0 failed",
            8 - k
        )),
        "{stdout}"
    );
    assert!(!incomplete.exists());
    let (h2, after) = read_csv(&dir.path().join("slow.csv"));
    assert_eq!(h2, h);
    let points: Vec<String> = after.iter().map(|r| r[0].clone()).collect();
    assert_eq!(
        points,
        (0..8).map(|i| i.to_string()).collect::<Vec<_>>(),
        "every point exactly once, in order"
    );
    let kept = after.iter().find(|r| r[0] == victim[0]).unwrap();
    assert_eq!(
        kept[level], "12345",
        "the finished point was not recomputed"
    );
    for b in &before[1..] {
        assert_eq!(after.iter().find(|r| r[0] == b[0]).unwrap(), b);
    }

    // an uninterrupted run gives the same table (but for the altered figure)
    let fresh = dir.path().join("fresh.csv");
    let o = Command::cargo_bin("rheodyn")
        .unwrap()
        .args([
            "sweep",
            study.to_str().unwrap(),
            "-o",
            fresh.to_str().unwrap(),
            "--jobs",
            "2",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success());
    let (_, full) = read_csv(&fresh);
    for (a, f) in after.iter().zip(&full) {
        if a[0] == victim[0] {
            assert_eq!(f, &victim);
        } else {
            assert_eq!(a, f);
        }
    }

    // a resume against a changed study is refused, not silently mixed
    fs::write(
        &study,
        fs::read_to_string(&study)
            .unwrap()
            .replace("points = 8", "points = 9"),
    )
    .unwrap();
    fs::copy(dir.path().join("slow.csv"), &incomplete).unwrap();
    let o = run(&["--resume"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("of another study"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
