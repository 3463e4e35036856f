//! End-to-end tests of the `rheodyn` result tables (SPEC §6): the `response` CSV column layout,
//! HDF5 and SVG, the `modes` CSV, the `tune` CSV, plot and optimum line. Every command runs as a
//! child process in a temporary working directory holding a copy of `cases/`
//! (`tests/it/cli_common`).

use crate::cli_common;
use crate::common::minimax;

use cli_common::*;

// ------------------------------------------------------------------------------ response

/// The SPEC §6 `response` columns (without phases) for a case.
fn response_columns(absorbers: &[(&str, usize)], points: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = ["f_hz"]
        .iter()
        .map(|s| s.to_string())
        .chain(["x", "y", "z"].iter().map(|a| format!("body.{a}.amp_m")))
        .chain(
            ["rx", "ry", "rz"]
                .iter()
                .map(|a| format!("body.{a}.amp_rad")),
        )
        .collect();
    for (a, stages) in absorbers {
        for k in 1..=*stages {
            v.push(format!("{a}.{k}.amp_m"));
        }
    }
    for p in points {
        for ax in ["x", "y", "z"] {
            v.push(format!("{p}.{ax}.amp_m"));
            v.push(format!("{p}.{ax}.level_db"));
        }
    }
    v
}

/// The derived `response` columns (SPEC §6, after the others): support forces along every
/// axis with a spring (`supports`: name, axes), the foundation along those axes, every
/// absorber stage's stroke, every observed point's RMS velocity.
fn derived_columns(
    supports: &[(&str, &[&str])],
    absorbers: &[(&str, usize)],
    points: &[&str],
) -> Vec<String> {
    let mut v = Vec::new();
    let mut axes = std::collections::BTreeSet::new();
    for (s, ax) in supports {
        for a in *ax {
            v.push(format!("{s}.{a}.force_n"));
            axes.insert(*a);
        }
    }
    v.extend(axes.iter().map(|a| format!("foundation.{a}.force_n")));
    for (a, stages) in absorbers {
        v.extend((1..=*stages).map(|k| format!("{a}.{k}.stroke_m")));
    }
    for p in points {
        v.extend(["x", "y", "z"].map(|a| format!("{p}.{a}.vel_mm_s_rms")));
    }
    v
}

fn check_response_header(header: &[String], expected: &[String], derived: &[String]) {
    assert!(
        header.len() >= expected.len() + derived.len(),
        "header too short: {header:?}"
    );
    assert_eq!(
        &header[..expected.len()],
        expected,
        "SPEC §6 columns in order"
    );
    let phases_end = header.len() - derived.len();
    for h in &header[expected.len()..phases_end] {
        assert!(h.ends_with(".phase_deg"), "extra column {h} is not a phase");
    }
    assert_eq!(
        &header[phases_end..],
        derived,
        "derived columns last, in order"
    );
    let mut seen = std::collections::HashSet::new();
    assert!(header.iter().all(|h| seen.insert(h)), "duplicate columns");
}

#[test]
fn response_csv_layout() {
    let w = Work::new();
    let abs1 = [("A1", 1), ("A2", 1), ("A3", 1), ("A4", 1)];
    let abs2 = [("A1", 2), ("A2", 2), ("A3", 2), ("A4", 2)];
    let xyz: &[&str] = &["x", "y", "z"];
    let paws = [("paw1", xyz), ("paw2", xyz), ("paw3", xyz), ("paw4", xyz)];
    let spring: [(&str, &[&str]); 1] = [("spring", &["x"])];
    for (case, supports, absorbers, points) in [
        ("paper_machine", &paws[..], &abs1[..], &["paw1", "paw3"][..]),
        (
            "paper_machine_3dof",
            &paws[..],
            &abs1[..],
            &["paw1", "paw3"][..],
        ),
        (
            "two_mass_absorber",
            &paws[..],
            &abs2[..],
            &["paw1", "paw3"][..],
        ),
        ("sdof", &spring[..], &[][..], &["mass"][..]),
    ] {
        let out = w.ok(&[
            "response",
            &format!("cases/{case}.toml"),
            "--from",
            "10",
            "--to",
            "60",
            "--points",
            "51",
            "-o",
            &format!("{case}.csv"),
        ]);
        assert!(out.contains("levels: "), "{out}");
        let (header, rows) = csv_table(&w.read(&format!("{case}.csv")));
        check_response_header(
            &header,
            &response_columns(absorbers, points),
            &derived_columns(supports, absorbers, points),
        );
        assert_eq!(rows.len(), 51, "{case}: rows = --points");
        for r in &rows {
            assert_eq!(r.len(), header.len(), "{case}: ragged row");
            for (v, h) in r.iter().zip(&header) {
                let x = num(v);
                if h.ends_with("level_db") {
                    assert!(!x.is_nan(), "{case} {h}: {v}");
                } else {
                    assert!(x.is_finite(), "{case} {h}: {v}");
                }
            }
        }
        assert_eq!(num(&rows[0][0]), 10.0);
        assert_eq!(num(&rows[50][0]), 60.0);
        assert!((num(&rows[1][0]) - 11.0).abs() < 1e-12);
        let f: Vec<f64> = rows.iter().map(|r| num(&r[0])).collect();
        assert!(f.windows(2).all(|p| p[1] > p[0]), "increasing grid");
    }

    // the paper machine: the absorbers tuned to 50 Hz make an antiresonance there
    let (header, rows) = csv_table(&w.read("paper_machine.csv"));
    let col = header
        .iter()
        .position(|h| h == "paw1.x.level_db")
        .expect("col");
    let at = |f: f64| {
        rows.iter()
            .find(|r| num(&r[0]) == f)
            .map(|r| num(&r[col]))
            .expect("row")
    };
    assert!(
        at(50.0) < at(40.0) && at(50.0) < at(60.0),
        "antiresonance at 50 Hz"
    );

    // defaults: the case's [response] grid, out/<stem>.csv
    let out = w.ok(&["response", "cases/sdof.toml"]);
    assert!(out.contains("out/sdof.csv"), "{out}");
    let (_, rows) = csv_table(&w.read("out/sdof.csv"));
    assert_eq!(rows.len(), 951);
    assert_eq!(num(&rows[0][0]), 0.5);
    assert_eq!(num(&rows[950][0]), 10.0);

    // --points 1: from_hz alone
    w.ok(&[
        "response",
        "cases/paper_machine.toml",
        "--from",
        "47.5",
        "--to",
        "52",
        "--points",
        "1",
        "-o",
        "one.csv",
    ]);
    let (_, rows) = csv_table(&w.read("one.csv"));
    assert_eq!(rows.len(), 1);
    assert_eq!(num(&rows[0][0]), 47.5);

    // an existing output is replaced by a successful run, with no temporary left behind
    w.write("out/paper_machine.csv", SENTINEL);
    w.ok(&["response", "cases/paper_machine.toml", "--points", "3"]);
    let (_, rows) = csv_table(&w.read("out/paper_machine.csv"));
    assert_eq!(rows.len(), 3);
    assert_eq!(w.listing("out"), ["paper_machine.csv", "sdof.csv"]);
}

#[test]
fn response_hdf5_and_plot() {
    let w = Work::new();
    let case = "cases/paper_machine.toml";
    let grid = ["--from", "45", "--to", "55", "--points", "21"];
    let mut a = vec!["response", case, "-o", "r.csv"];
    a.extend(grid);
    w.ok(&a);
    let mut a = vec!["response", case, "-o", "r.h5", "--plot", "r.svg", "--bare"];
    a.extend(grid);
    let out = w.ok(&a);
    assert!(out.contains("r.h5") && out.contains("r.svg"), "{out}");

    let (header, rows) = csv_table(&w.read("r.csv"));
    let f = open_h5(&w.path("r.h5"));
    for (c, name) in header.iter().enumerate() {
        let d = dataset(&f, name);
        assert_eq!(d.len(), 21, "{name}");
        for (r, row) in rows.iter().enumerate() {
            let x = num(&row[c]);
            assert!(
                d[r] == x || (d[r].is_nan() && x.is_nan()),
                "{name}[{r}]: h5 {} vs csv {x}",
                d[r]
            );
        }
        let ds = f.dataset(name).expect("dataset");
        assert!(!str_attr(&ds, "units").is_empty(), "{name} units");
        assert!(!str_attr(&ds, "long_name").is_empty(), "{name} long_name");
    }
    // the derived columns carry their units; the RMS velocity is 1000·ω·amplitude/√2
    for (name, units) in [
        ("paw1.x.force_n", "N"),
        ("foundation.x.force_n", "N"),
        ("A1.1.stroke_m", "m"),
        ("paw3.x.vel_mm_s_rms", "mm/s"),
    ] {
        assert_eq!(str_attr(&f.dataset(name).expect(name), "units"), units);
    }
    let (v, a) = (
        dataset(&f, "paw3.x.vel_mm_s_rms"),
        dataset(&f, "paw3.x.amp_m"),
    );
    for ((v, a), f_hz) in v.iter().zip(&a).zip(dataset(&f, "f_hz")) {
        let want = 1000.0 * 2.0 * std::f64::consts::PI * f_hz * a / 2f64.sqrt();
        assert!((v - want).abs() <= 1e-12 * want, "{f_hz} Hz: {v} vs {want}");
    }
    assert!(bool_attr(&f, "complete"));
    assert_eq!(str_attr(&f, "software"), "rheodyn");
    assert_eq!(u64_attr(&f, "order"), 1);
    assert_eq!(f64_attr(&f, "level_reference_accel"), 2.8e-4);
    assert_eq!(str_attr(&f, "level_amplitude"), "peak");
    drop(f);

    let svg = w.read("r.svg");
    assert!(svg.starts_with("<?xml") || svg.starts_with("<svg"), "SVG");
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("bare"), "the --bare overlay is labelled");
    assert!(svg.contains("paw1"));

    // without --bare there is no overlay
    let mut a = vec!["response", case, "-o", "r2.csv", "--plot", "r2.svg"];
    a.extend(grid);
    w.ok(&a);
    assert!(!w.read("r2.svg").contains("bare"));
    assert!(
        !w.path("out").exists(),
        "-o and --plot given: nothing in out/"
    );
}

// --------------------------------------------------------------------------------- modes

#[test]
fn modes_csv() {
    let w = Work::new();
    let out = w.ok(&["modes", "cases/paper_machine.toml", "-o", "m.csv"]);
    assert!(out.contains("m.csv"), "{out}");
    let (header, rows) = csv_table(&w.read("m.csv"));
    assert_eq!(
        header,
        ["mode", "f_hz", "decay_1_per_s", "damping_ratio", "dominant"]
    );
    let coords = [
        "x", "y", "z", "rx", "ry", "rz", "A1.1", "A2.1", "A3.1", "A4.1",
    ];
    assert_eq!(rows.len(), coords.len(), "one mode per coordinate");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), 5);
        assert_eq!(r[0], (i + 1).to_string());
        let (f, decay, zeta) = (num(&r[1]), num(&r[2]), num(&r[3]));
        assert!(f > 0.0 && f.is_finite(), "{r:?}");
        assert!(decay > 0.0 && decay.is_finite(), "decay > 0: {r:?}");
        assert!(zeta > 0.0 && zeta < 1.0, "{r:?}");
        // named by the largest kinetic-energy shares, largest first: "x 88 %", "A1.1 25 % − …"
        let lead = r[4].split_whitespace().next().expect("a name");
        assert!(coords.contains(&lead), "{r:?}");
        assert!(r[4].contains(" %"), "{r:?}");
    }
    // three absorber modes of four identical absorbers are told apart by their pattern
    let names: Vec<&str> = rows[6..9].iter().map(|r| r[4].as_str()).collect();
    assert!(
        names[0] != names[1] && names[1] != names[2] && names[0] != names[2],
        "{names:?}"
    );
    // the shapes beside it: one row per mode, the largest coordinate normalised to 1 (real)
    let (header, shapes) = csv_table(&w.read("m.shapes.csv"));
    assert_eq!(&header[..4], ["mode", "f_hz", "x.re", "x.im"]);
    assert!(header.contains(&"A4.1.im".to_string()) && header.contains(&"paw3.z.re".to_string()));
    assert_eq!(header.len(), 2 + 2 * (coords.len() + 2 * 3));
    assert_eq!(shapes.len(), rows.len());
    for (s, r) in shapes.iter().zip(&rows) {
        assert_eq!(s[0], r[0]);
        assert_eq!(num(&s[1]), num(&r[1]));
        let amp: Vec<f64> = (0..coords.len())
            .map(|c| num(&s[2 + 2 * c]).hypot(num(&s[3 + 2 * c])))
            .collect();
        let big = amp.iter().copied().fold(0.0, f64::max);
        assert!((big - 1.0).abs() < 1e-12, "{s:?}");
    }
    // default output name; the 1-DOF case
    w.ok(&["modes", "cases/sdof.toml"]);
    let (header, rows) = csv_table(&w.read("out/sdof.modes.csv"));
    assert_eq!(header.len(), 5);
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0][4], "x 100 %");
    let f = num(&rows[0][1]);
    assert!(f > 4.0 && f < 5.1, "near the elastic 5.03 Hz: {f}");
}

// ---------------------------------------------------------------------------------- tune

/// Parse `optimum: <tuned_hz> Hz, max level <dB> dB over <band>` (SPEC §6).
fn parse_optimum(line: &str) -> Option<(f64, f64, String)> {
    let rest = line.strip_prefix("optimum: ")?;
    let (hz, rest) = rest.split_once(" Hz, max level ")?;
    let (db, band) = rest.split_once(" dB over ")?;
    Some((hz.parse().ok()?, db.parse().ok()?, band.to_string()))
}

#[test]
fn tune_csv_plot_and_optimum_line() {
    let w = Work::new();
    let out = w.ok(&[
        "tune",
        "cases/paper_machine.toml",
        "--band",
        "48:51.25",
        "--search",
        "49:53",
        "-o",
        "t.csv",
        "--plot",
        "t.svg",
    ]);
    let lines: Vec<&str> = out.lines().filter(|l| l.starts_with("optimum:")).collect();
    assert_eq!(lines.len(), 1, "{out}");
    let (hz, db, band) = parse_optimum(lines[0])
        .unwrap_or_else(|| panic!("optimum line not in the SPEC §6 format: {:?}", lines[0]));
    assert_eq!(band, "48:51.25", "exactly `over <band>`: {:?}", lines[0]);
    assert!((49.0..=53.0).contains(&hz), "{hz}");
    assert!(db.is_finite());

    let (header, rows) = csv_table(&w.read("t.csv"));
    assert_eq!(header, ["tuned_hz", "max_level_db"]);
    assert!(rows.len() >= 2);
    let curve: Vec<(f64, f64)> = rows.iter().map(|r| (num(&r[0]), num(&r[1]))).collect();
    assert!(
        curve.windows(2).all(|p| p[1].0 > p[0].0),
        "increasing tunings"
    );
    assert!(curve.first().expect("first").0 >= 49.0 - 1e-9);
    assert!(curve.last().expect("last").0 <= 53.0 + 1e-9);
    // the optimum and the curve against the independent minimax search (tests/it/common/minimax.rs,
    // converged to 1e-8 Hz): the printed optimum to its printed digits (0.0001 Hz, 0.01 dB: half
    // a unit of each, plus 1e-5 for the two searches), every curve row to 1e-6 dB (both band
    // maxima refined to 1e-9 Hz on the same curve), and no row better than the optimum
    let case = rheodyn::model::Case::parse(
        std::path::Path::new("cases/paper_machine.toml"),
        include_str!("../../cases/paper_machine.toml"),
    )
    .expect("the paper machine");
    let (t_ind, l_ind) = minimax::minimax(&case, (48.0, 51.25), (49.0, 53.0));
    assert!(
        (hz - t_ind).abs() <= 5e-5 + 1e-5,
        "optimum {hz} Hz vs {t_ind} Hz"
    );
    assert!(
        (db - l_ind).abs() <= 5e-3 + 1e-5,
        "optimum {db} dB vs {l_ind} dB"
    );
    for (t, l) in curve.iter().step_by(10) {
        let g = minimax::band_max(&case.retuned(*t), (48.0, 51.25)).0;
        assert!((l - g).abs() < 1e-6, "curve at {t} Hz: {l} vs {g} dB");
        assert!(
            g >= l_ind - 1e-6,
            "{t} Hz ({g} dB) better than the optimum {l_ind} dB"
        );
    }
    let svg = w.read("t.svg");
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(!w.path("out").exists());
}

// ------------------------------------------------------------------------------ orders

/// 100 kg on a damped elastic spring (1e5 N/m, 200 N·s/m) along x, with a 10 N load of order 1
/// and a 30 N load of order 2 at G.
const TWO_ORDERS: &str = "[body]\nmass = 100.0\ninertia = [1.0, 1.0, 1.0]\ndofs = [\"x\"]\n\
[[support]]\nname = \"spring\"\nat = [0.0, 0.0, 0.0]\nstiffness = [1e5, 0.0, 0.0]\ndamping = [200.0, 0.0, 0.0]\n\
[[force]]\nname = \"first\"\nkind = \"harmonic\"\nat = [0.0, 0.0, 0.0]\ndirection = \"x\"\namplitude = 10.0\n\
[[force]]\nname = \"second\"\nkind = \"harmonic\"\nat = [0.0, 0.0, 0.0]\ndirection = \"x\"\namplitude = 30.0\norder = 2\n\
[rotor]\nspeed_hz = 2.0\n[[observe]]\nname = \"g\"\nat = [0.0, 0.0, 0.0]\n";

/// By hand: `|X| = F / |k − m ω² − iωd|` at the excitation frequency `ω = 2π f_hz`.
fn two_orders_amplitude(force: f64, f_hz: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * f_hz;
    force / (1e5 - 100.0 * w * w).hypot(200.0 * w)
}

/// `response --order 2` responds to the order-2 load alone (rows are excitation frequencies),
/// `--order 1` (the default) to the order-1 load alone.
#[test]
fn response_of_order_2_is_the_order_2_load_alone() {
    let w = Work::new();
    w.write("orders.toml", TWO_ORDERS);
    for (order, force) in [("2", 30.0), ("1", 10.0)] {
        let out = format!("r{order}.csv");
        w.ok(&[
            "response",
            "orders.toml",
            "--from",
            "1",
            "--to",
            "9",
            "--points",
            "9",
            "--order",
            order,
            "-o",
            &out,
        ]);
        let (header, rows) = csv_table(&w.read(&out));
        let (fc, ac) = (
            header.iter().position(|h| h == "f_hz").expect("f_hz"),
            header
                .iter()
                .position(|h| h == "g.x.amp_m")
                .expect("g.x.amp_m"),
        );
        assert_eq!(rows.len(), 9);
        for r in &rows {
            let (f, a) = (num(&r[fc]), num(&r[ac]));
            let want = two_orders_amplitude(force, f);
            // the CSV prints 17 significant digits: round-off of the 1×1 solve
            assert!(
                (a - want).abs() <= 1e-12 * want,
                "--order {order} at {f} Hz: {a:e} against {want:e}"
            );
        }
    }
}

/// `validate` fits every order present: at 2 Hz rotor speed the order-2 load excites 4 Hz,
/// and both orders' rows agree with the hand formula (to the printed 7 digits) and between the
/// domains.
#[test]
fn validate_fits_order_2_as_well_as_order_1() {
    let w = Work::new();
    w.write("orders.toml", TWO_ORDERS);
    let out = w.ok(&["validate", "orders.toml", "--at", "2", "--quiet"]);
    for (order, force, f_exc) in [(1u32, 10.0, 2.0), (2, 30.0, 4.0)] {
        let row: Vec<&str> = out
            .lines()
            .map(str::split_whitespace)
            .map(Iterator::collect::<Vec<&str>>)
            .find(|v| v.len() >= 4 && v[0] == "g.x" && v[1] == order.to_string())
            .unwrap_or_else(|| panic!("no g.x row of order {order}:\n{out}"));
        let (a_time, a_freq) = (num(row[2]), num(row[3]));
        let want = two_orders_amplitude(force, f_exc);
        assert!(
            (a_freq - want).abs() <= 1e-6 * want,
            "order {order}: frequency domain {a_freq:e} against {want:e}\n{out}"
        );
        assert!(
            (a_time - want).abs() <= 1e-3 * want,
            "order {order}: time domain {a_time:e} against {want:e}\n{out}"
        );
    }
}
