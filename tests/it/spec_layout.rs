//! A `rheodyn simulate` file against the SPEC §6 layout block, read from `shared/SPEC.md`
//! itself: every per-step dataset of the list, expanded for the case, with its units.

use crate::cli_common::*;

/// The SPEC §6 `simulate` layout block (`shared/SPEC.md` beside the clone as in CI, or in
/// `$RHEODYN_SHARED_DIR`; a missing SPEC is a failure), its per-step lines expanded for a case: dataset path → units
/// (empty where the SPEC gives none). Tracking, summary, input and root lines are written by
/// the command, not by the integrator's channels, and are left out.
fn spec_step_layout(
    supports: &[&str],
    absorbers: &[(&str, usize)],
    points: &[&str],
) -> Vec<(String, String)> {
    let spec = std::env::var_os("RHEODYN_SHARED_DIR")
        .map_or_else(
            || std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared"),
            std::path::PathBuf::from,
        )
        .join("SPEC.md");
    let text = std::fs::read_to_string(&spec)
        .unwrap_or_else(|e| panic!("the contract {} is not readable: {e}", spec.display()));
    let block = text
        .split("**`simulate` HDF5**")
        .nth(1)
        .and_then(|t| t.split("```").nth(1))
        .expect("the SPEC §6 simulate HDF5 block");
    let mut out = Vec::new();
    let mut last_set: Vec<String> = Vec::new();
    for line in block.lines().map(str::trim).filter(|l| l.starts_with('/')) {
        let (paths, units) = match line.split_once("  ") {
            Some((p, u)) => (p.trim(), u.trim()),
            None => (line, ""),
        };
        if ["/input", "/tracking", "/summary"]
            .iter()
            .any(|p| paths.starts_with(p))
            || paths == "/"
        {
            continue;
        }
        // units before any parenthesised remark: "m   (k = stage, from 1)" → "m"
        let units = units.split('(').next().unwrap_or("").trim();
        let units: Vec<&str> = if units.is_empty() {
            vec![]
        } else {
            units.split(", ").collect()
        };
        for (k, path) in paths.split(", ").enumerate() {
            let path = path.trim_start_matches('/');
            // {a,b,c} expands; {…} repeats the previous set
            let (head, set, tail) = match path.split_once('{') {
                Some((h, rest)) => {
                    let (inner, t) = rest.split_once('}').expect("closing brace");
                    if inner != "…" {
                        last_set = inner.split(',').map(str::to_owned).collect();
                    }
                    (h, last_set.clone(), t)
                }
                None => (path, vec![String::new()], ""),
            };
            for (j, leaf) in set.iter().enumerate() {
                let unit = units
                    .get(if set.len() > 1 { j } else { k })
                    .or(units.first())
                    .copied()
                    .unwrap_or("");
                let generic = format!("{head}{leaf}{tail}");
                let names: Vec<(String, Vec<usize>)> = if generic.starts_with("absorbers/") {
                    absorbers
                        .iter()
                        .map(|(n, s)| (n.to_string(), (1..=*s).collect()))
                        .collect()
                } else if generic.starts_with("observe/") {
                    points.iter().map(|n| (n.to_string(), vec![0])).collect()
                } else if generic.starts_with("supports/") {
                    supports.iter().map(|n| (n.to_string(), vec![0])).collect()
                } else {
                    vec![(String::new(), vec![0])]
                };
                for (name, stages) in names {
                    for st in stages {
                        let p = generic
                            .replace("<name>", &name)
                            .replace("<k>", &st.to_string());
                        out.push((p, unit.to_owned()));
                    }
                }
            }
        }
    }
    out
}

/// A `rheodyn simulate` file of the paper machine has exactly the per-step datasets of the SPEC
/// §6 list (expanded for its supports, absorbers and observed points), each of the run's
/// length and with the SPEC's units, plus `/input/case.toml` and the SPEC's root attributes;
/// kept at `$RHEODYN_KEEP_H5` when set (e.g. for `tests/h5py_check.py`).
#[test]
fn spec_layout_file() {
    let w = Work::new();
    w.ok(&[
        "simulate",
        "cases/paper_machine.toml",
        "--duration",
        "0.05",
        "--dt",
        "1e-3",
        "--every",
        "1",
        "--speed",
        "50",
        "-o",
        "layout.h5",
        "--quiet",
    ]);
    let path = w.path("layout.h5");
    if let Some(keep) = std::env::var_os("RHEODYN_KEEP_H5") {
        std::fs::copy(&path, keep).expect("keep the file");
    }
    let expected = spec_step_layout(
        &["paw1", "paw2", "paw3", "paw4"],
        &[("A1", 1), ("A2", 1), ("A3", 1), ("A4", 1)],
        &["paw1", "paw3"],
    );
    assert!(
        expected.len() > 60,
        "the SPEC block expands to {} paths",
        expected.len()
    );
    let f = open_h5(&path);
    let n = u64_attr(&f, "steps_written") as usize;
    assert_eq!(n, 51);
    let missing: Vec<&str> = expected
        .iter()
        .map(|(p, _)| p.as_str())
        .filter(|p| f.dataset(p).is_err())
        .collect();
    assert!(missing.is_empty(), "SPEC §6 datasets missing: {missing:?}");
    for (p, unit) in &expected {
        let ds = f.dataset(p).expect("dataset");
        assert_eq!(ds.shape(), vec![n], "/{p}");
        if !unit.is_empty() {
            assert_eq!(&str_attr(&ds, "units"), unit, "/{p} units");
        }
    }
    assert!(f.dataset("input/case.toml").is_ok(), "/input/case.toml");
    for a in [
        "software",
        "version",
        "format_version",
        "created_utc",
        "command_line",
        "dt_s",
        "every",
        "history",
        "tolerance",
        "steps_written",
        "complete",
    ] {
        assert!(f.attr(a).is_ok(), "root attribute {a}");
    }
    // nothing per step beyond the SPEC's list
    let mut found = Vec::new();
    for top in [
        "time",
        "rotor",
        "body",
        "absorbers",
        "observe",
        "supports",
        "foundation",
    ] {
        collect_datasets(&f, top, &mut found);
    }
    let mut spec: Vec<String> = expected.into_iter().map(|(p, _)| p).collect();
    found.sort_unstable();
    spec.sort_unstable();
    assert_eq!(
        found, spec,
        "the per-step datasets are exactly the SPEC's list"
    );
}

fn collect_datasets(f: &hdf5::File, path: &str, out: &mut Vec<String>) {
    if f.dataset(path).is_ok() {
        out.push(path.to_owned());
    } else if let Ok(g) = f.group(path) {
        for name in g.member_names().expect("members") {
            collect_datasets(f, &format!("{path}/{name}"), out);
        }
    }
}
