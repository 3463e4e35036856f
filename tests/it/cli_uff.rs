//! End-to-end tests of the UFF exports (src/output/uff.rs): `response -o .uff` (dataset 58
//! complex acceleration spectra), `modes -o .uff` (dataset 55 mode shapes), `simulate
//! --orders .csv|.uff` (order tracks against rpm), each against the full-precision CSV of
//! the same case, and every bad path refused (exit 2, nothing written). The pyuff round trip
//! of the same files is tests/uff_check.py (.ci/run).

use crate::cli_common;

use cli_common::*;

/// The datasets of a UFF file: the lines between each `    -1` pair.
fn datasets(text: &str) -> Vec<Vec<&str>> {
    let mut out = Vec::new();
    let mut cur: Option<Vec<&str>> = None;
    for l in text.lines() {
        if l == "    -1" {
            match cur.take() {
                Some(d) => out.push(d),
                None => cur = Some(Vec::new()),
            }
        } else if let Some(d) = &mut cur {
            d.push(l);
        }
    }
    assert!(cur.is_none(), "an unclosed dataset");
    out
}

fn field(line: &str, from: usize, width: usize) -> &str {
    line.get(from..(from + width).min(line.len()))
        .unwrap_or("")
        .trim()
}

#[test]
fn response_uff_is_the_complex_acceleration_of_the_csv_amplitude_and_phase() {
    let w = Work::new();
    let case = "cases/paper_machine.toml";
    let grid = ["--from", "45", "--to", "55", "--points", "21"];
    w.ok(&[&["response", case, "-o", "r.csv"][..], &grid].concat());
    let out = w.ok(&[&["response", case, "-o", "r.uff"][..], &grid].concat());
    assert!(out.contains("r.uff"), "{out}");
    let (header, rows) = csv_table(&w.read("r.csv"));
    let col = |name: &str| {
        let i = header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"));
        rows.iter().map(|r| num(&r[i])).collect::<Vec<f64>>()
    };
    let f = col("f_hz");
    let text = w.read("r.uff");
    let sets = datasets(&text);
    // paw1, paw3 along x, y, z, then G's six body coordinates
    let expected: Vec<(u32, i32, String, String)> = ["paw1", "paw3"]
        .iter()
        .enumerate()
        .flat_map(|(p, n)| {
            ["x", "y", "z"].iter().enumerate().map(move |(d, a)| {
                (
                    p as u32 + 1,
                    d as i32 + 1,
                    format!("{n}.{a}.amp_m"),
                    format!("{n}.{a}.phase_deg"),
                )
            })
        })
        .chain(
            ["x", "y", "z", "rx", "ry", "rz"]
                .iter()
                .enumerate()
                .map(|(d, a)| {
                    let unit = if a.starts_with('r') {
                        "amp_rad"
                    } else {
                        "amp_m"
                    };
                    (
                        1000,
                        d as i32 + 1,
                        format!("body.{a}.{unit}"),
                        format!("body.{a}.phase_deg"),
                    )
                }),
        )
        .collect();
    assert_eq!(sets.len(), expected.len());
    for (s, (node, dir, amp, phase)) in sets.iter().zip(&expected) {
        assert_eq!(s[0], "    58");
        // record 6: function type 12 (spectrum), load case = order 1, response node, dir
        let r6 = s[6];
        assert_eq!(field(r6, 0, 5), "12");
        assert_eq!(field(r6, 20, 10), "1");
        assert_eq!(field(r6, 41, 10).parse::<u32>().unwrap(), *node);
        assert_eq!(field(r6, 51, 4).parse::<i32>().unwrap(), *dir);
        // record 7: complex double, 21 values, even spacing 45 + 0.5 i
        let r7 = s[7];
        assert_eq!(
            [field(r7, 0, 10), field(r7, 10, 10), field(r7, 20, 10)],
            ["6", "21", "1"]
        );
        assert_eq!(num(field(r7, 30, 13)), 45.0);
        assert_eq!(num(field(r7, 43, 13)), 0.5);
        let values: Vec<f64> = s[12..]
            .iter()
            .flat_map(|l| (0..l.len() / 20).map(move |i| num(field(l, 20 * i, 20))))
            .collect();
        assert_eq!(values.len(), 42);
        let (a, ph) = (col(amp), col(phase));
        for i in 0..f.len() {
            let w2 = (2.0 * std::f64::consts::PI * f[i]).powi(2);
            let (re, im) = (
                -w2 * a[i] * ph[i].to_radians().cos(),
                -w2 * a[i] * ph[i].to_radians().sin(),
            );
            let scale = re.hypot(im);
            let err = (values[2 * i] - re).hypot(values[2 * i + 1] - im);
            assert!(
                err <= 1e-12 * scale,
                "{amp} at {} Hz: {err:e} of {scale:e}",
                f[i]
            );
        }
    }
}

#[test]
fn modes_uff_holds_one_shape_per_mode_at_the_points_and_g() {
    let w = Work::new();
    let case = "cases/paper_machine.toml";
    w.ok(&["modes", case, "-o", "m.modes.csv"]);
    let mut before = w.listing(".");
    let out = w.ok(&["modes", case, "-o", "m.uff"]);
    assert!(out.contains("m.uff"), "{out}");
    before.push("m.uff".into());
    before.sort();
    assert_eq!(w.listing("."), before, "a .uff output is one file");
    let (_, modes) = csv_table(&w.read("m.modes.csv"));
    let (sh, shapes) = csv_table(&w.read("m.shapes.csv"));
    let text = w.read("m.uff");
    let sets = datasets(&text);
    assert_eq!(sets.len(), modes.len());
    let at = |name: &str| sh.iter().position(|h| h == name).unwrap();
    for (m, s) in sets.iter().enumerate() {
        assert_eq!(s[0], "    55");
        assert_eq!(field(s[7], 30, 10).parse::<usize>().unwrap(), m + 1);
        // eigenvalue: −decay + i 2π f
        let decay = num(&modes[m][2]);
        let f = num(&modes[m][1]);
        let (re, im) = (num(field(s[8], 0, 13)), num(field(s[8], 13, 13)));
        let lam = decay.hypot(2.0 * std::f64::consts::PI * f);
        assert!(
            (re + decay).abs() <= 1e-9 * lam
                && (im - 2.0 * std::f64::consts::PI * f).abs() <= 1e-9 * lam
        );
        // nodes 1 (paw1), 2 (paw3), 1000 (G): conj of the normalised shape
        let nodes: Vec<&str> = s[9..].iter().step_by(2).map(|l| l.trim()).collect();
        assert_eq!(nodes, ["1", "2", "1000"]);
        for (k, prefix) in ["paw1.", "paw3.", ""].iter().enumerate() {
            let line = s[10 + 2 * k];
            for (a, ax) in ["x", "y", "z"].iter().enumerate() {
                let re = num(field(line, 26 * a, 13));
                let im = num(field(line, 26 * a + 13, 13));
                let want_re = num(&shapes[m][at(&format!("{prefix}{ax}.re"))]);
                let want_im = -num(&shapes[m][at(&format!("{prefix}{ax}.im"))]);
                assert!(
                    (re - want_re).abs() <= 1e-9 && (im - want_im).abs() <= 1e-9,
                    "mode {m} {prefix}{ax}"
                );
            }
        }
    }
}

#[test]
fn simulate_orders_are_the_tracking_table_against_rpm() {
    let w = Work::new();
    let case = "cases/paper_machine.toml";
    let run = [
        "simulate",
        case,
        "--duration",
        "0.3",
        "-o",
        "t.csv",
        "--quiet",
    ];
    w.ok(&[&run[..], &["--orders", "o.csv"]].concat());
    let (th, trows) = csv_table(&w.read("t.tracking.csv"));
    let (oh, orows) = csv_table(&w.read("o.csv"));
    assert_eq!(&oh[..4], ["order", "time_s", "speed_hz", "rpm"]);
    assert!(
        !orows.is_empty() && orows.len() == trows.len(),
        "one order: a row per window"
    );
    for (o, t) in orows.iter().zip(&trows) {
        assert_eq!(o[0], "1");
        assert_eq!(num(&o[1]), num(&t[0]));
        assert_eq!(num(&o[2]), num(&t[1]));
        assert_eq!(num(&o[3]), 60.0 * num(&t[1]));
        // every amplitude and phase equal to the tracking table's `order1.<name>.…`
        for (j, h) in oh.iter().enumerate().skip(4) {
            let i = th
                .iter()
                .position(|x| *x == format!("order1.{h}"))
                .unwrap_or_else(|| panic!("{h}"));
            assert_eq!(num(&o[j]), num(&t[i]), "{h}");
        }
    }
    w.ok(&[&run[..], &["--orders", "o.uff"]].concat());
    let text = w.read("o.uff");
    let sets = datasets(&text);
    assert!(!sets.is_empty());
    for s in &sets {
        // general function against rpm (19), z axis order (20) = 1, uneven or even abscissa
        assert_eq!(field(s[6], 0, 5), "0");
        assert_eq!(field(s[8], 0, 10), "19");
        assert_eq!(field(s[11], 0, 10), "20");
        assert_eq!(num(field(s[7], 56, 13)), 1.0);
        assert_eq!(field(s[7], 10, 10).parse::<usize>().unwrap(), orows.len());
    }
    // binary 58b: the rpm of every window the CSV's double, the track to 1e-12
    w.ok(&[&run[..], &["--orders", "ob.uff", "--uff-binary"]].concat());
    let rpm: Vec<f64> = orows.iter().map(|r| num(&r[3])).collect();
    let tracks = binary_datasets(&std::fs::read(w.path("ob.uff")).unwrap());
    assert!(!tracks.is_empty());
    for (_, records, values) in &tracks {
        let name = records[0].trim().trim_end_matches(" order 1");
        let j = oh
            .iter()
            .position(|h| *h == format!("{name}.amplitude"))
            .unwrap_or_else(|| panic!("{name}"));
        assert_eq!(values.len(), 3 * rpm.len());
        for (i, r) in orows.iter().enumerate() {
            assert_eq!(values[3 * i], rpm[i], "{name} rpm {i}");
            let (amp, ph) = (num(&r[j]), num(&r[j + 1]).to_radians());
            let err =
                (values[3 * i + 1] - amp * ph.cos()).hypot(values[3 * i + 2] - amp * ph.sin());
            assert!(
                err <= 1e-12 * amp.max(1e-300),
                "{name} window {i}: {err:e} of {amp:e}"
            );
        }
    }
}

#[test]
fn bad_uff_paths_are_refused_before_any_work() {
    let w = Work::new();
    let case = "cases/paper_machine.toml";
    let sim = |more: &[&'static str]| {
        let mut v = vec!["simulate", case, "--duration", "0.1", "-o", "t.h5"];
        v.extend_from_slice(more);
        v
    };
    for args in [
        vec!["response", case, "-o", "r.uf"],
        vec!["modes", case, "-o", "m.txt"],
        sim(&["--orders", "o.txt"]),
        sim(&["--orders", "o.uff", "--continue"]),
        // --uff-binary encodes a UFF output: refused without one
        vec!["response", case, "-o", "r.csv", "--uff-binary"],
        vec![
            "response",
            case,
            "--base",
            "z",
            "-o",
            "b.csv",
            "--uff-binary",
        ],
        sim(&["--uff-binary"]),
        sim(&["--orders", "o.csv", "--uff-binary"]),
    ] {
        let before = w.listing(".");
        let err = w.fails(&args, 2);
        assert!(
            err.contains("--orders") || err.contains("-o"),
            "{args:?}: {err}"
        );
        if args.contains(&"--uff-binary") {
            assert!(
                err.contains("--uff-binary")
                    && (err.contains("FILE.uff") || err.contains("no UFF form")),
                "{args:?}: {err}"
            );
        }
        assert_eq!(w.listing("."), before, "{args:?} wrote something");
    }
    let err = w.fails(&["response", case, "-o", "r.uf"], 2);
    assert!(
        err.contains(".uff"),
        "the valid extensions are named: {err}"
    );
}

/// The datasets 58b of a binary UFF file, decoded by hand from the dataset description (not
/// by the writer's code): per dataset its identifier line, the 11 ASCII records and the
/// payload as little-endian doubles, checking the frame (byte count, closing tag right after).
fn binary_datasets(bytes: &[u8]) -> Vec<(String, Vec<String>, Vec<f64>)> {
    let mut out = Vec::new();
    let mut at = 0;
    let line = |at: &mut usize| {
        let end = *at
            + bytes[*at..]
                .iter()
                .position(|b| *b == b'\n')
                .expect("a line");
        let l = String::from_utf8(bytes[*at..end].to_vec()).expect("ASCII records");
        *at = end + 1;
        l
    };
    while at < bytes.len() {
        assert_eq!(line(&mut at), "    -1");
        let id = line(&mut at);
        // I6,A1,I6,I6,I12,I12,I6,I6,I12,I12
        assert_eq!(id.len(), 79, "{id:?}");
        assert_eq!(&id[..7], "    58b");
        assert_eq!(field(&id, 7, 6), "1", "little endian");
        assert_eq!(field(&id, 13, 6), "2", "IEEE 754");
        assert_eq!(field(&id, 19, 12), "11", "11 ASCII lines");
        let n: usize = field(&id, 31, 12).parse().unwrap();
        let records: Vec<String> = (0..11).map(|_| line(&mut at)).collect();
        let payload = &bytes[at..at + n];
        at += n;
        assert_eq!(
            &bytes[at..at + 7],
            b"    -1\n",
            "the closing tag follows the values"
        );
        at += 7;
        let values = payload
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        out.push((id, records, values));
    }
    out
}

#[test]
fn binary_58b_holds_every_value_as_the_csv_double_and_the_ascii_records() {
    let w = Work::new();
    let case = "cases/paper_machine.toml";
    // a grid of thirds: no abscissa value is a short decimal
    let grid = ["--from", "45", "--to", "55", "--points", "31"];
    w.ok(&[&["response", case, "-o", "r.csv"][..], &grid].concat());
    w.ok(&[&["response", case, "-o", "a.uff"][..], &grid].concat());
    w.ok(&[
        &["response", case, "-o", "b.uff", "--uff-binary"][..],
        &grid,
    ]
    .concat());
    let (header, rows) = csv_table(&w.read("r.csv"));
    let col = |name: &str| {
        let i = header.iter().position(|h| h == name).unwrap();
        rows.iter().map(|r| num(&r[i])).collect::<Vec<f64>>()
    };
    let f = col("f_hz");
    let ascii = w.read("a.uff");
    let ascii = datasets(&ascii);
    let binary = binary_datasets(&std::fs::read(w.path("b.uff")).unwrap());
    assert_eq!(binary.len(), ascii.len());
    let names = ["paw1", "paw3"];
    for (k, ((_, records, values), a)) in binary.iter().zip(&ascii).enumerate() {
        // records 1-6 and 8-11 as in the ASCII dataset; record 7 uneven, no min/increment
        for r in (0..11).filter(|r| *r != 6) {
            assert_eq!(records[r], a[r + 1], "dataset {k} record {}", r + 1);
        }
        let r7 = &records[6];
        assert_eq!(
            [field(r7, 0, 10), field(r7, 10, 10), field(r7, 20, 10)],
            ["6", "31", "0"]
        );
        // (x, re, im) per frequency: x the CSV's double exactly
        assert_eq!(values.len(), 3 * f.len());
        for (i, fi) in f.iter().enumerate() {
            assert_eq!(values[3 * i], *fi, "dataset {k} abscissa {i}");
        }
        if k < 6 {
            let (p, ax) = (names[k / 3], ["x", "y", "z"][k % 3]);
            let (amp, ph) = (
                col(&format!("{p}.{ax}.amp_m")),
                col(&format!("{p}.{ax}.phase_deg")),
            );
            for i in 0..f.len() {
                let w2 = (2.0 * std::f64::consts::PI * f[i]).powi(2);
                let (re, im) = (
                    -w2 * amp[i] * ph[i].to_radians().cos(),
                    -w2 * amp[i] * ph[i].to_radians().sin(),
                );
                let err = (values[3 * i + 1] - re).hypot(values[3 * i + 2] - im);
                assert!(
                    err <= 1e-12 * re.hypot(im),
                    "{p}.{ax} at {} Hz: {err:e}",
                    f[i]
                );
            }
        }
    }
    // the ASCII abscissa of the same grid is rounded to its 13 columns (uneven, per value)
    let x_ascii = num(field(ascii[0][12], 0, 13));
    assert_eq!(field(ascii[0][7], 20, 10), "0");
    assert!((x_ascii - f[0]).abs() <= 5e-10 * f[0]);
}
