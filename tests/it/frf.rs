//! FRFs per unit force (issue 21 item 3, SPEC §1): `response --input POINT:AXIS` and
//! `rheodyn::frequency::frf`.
//!
//! * against an independent model: the numpy re-derivation of `D(ω)` and the channels from the
//!   case file and SPEC alone (`tests/reference/frequency_channels.py --input`, committed
//!   tables `tests/reference/frf_general_*.csv` of the general six-DOF machine
//!   `tests/reference/frf_general.toml`: centre of mass off G, full inertia, three materials,
//!   a skew absorber and a two-mass chain): receptance, mobility and accelerance of every
//!   observed point and axis and the force transmissibility to 1e−8;
//! * reciprocity `H_ij = H_ji` (D is complex symmetric) to 1e−12 over every pair of observed
//!   points and axes;
//! * the quasi-static limit: at ω → 0 the inertia and damping forces vanish, so the supports
//!   carry the whole unit force: the transmissibility along the input axis → 1, across it → 0;
//! * the command: its CSV columns are the library's table, and a bad `--input` is refused
//!   (exit 2) before anything is written.

use std::f64::consts::PI;

use num_complex::Complex64;
use rheodyn::channel::{Dof, Quantity};
use rheodyn::frequency::frf::{solve_frf, ForceInput};
use rheodyn::model::{Case, Model};

use crate::cli_common::{csv_table, num, Work, EXIT_BAD_INPUT};
use crate::common::channel_table as reference;

fn general() -> Model {
    let path = format!(
        "{}/tests/reference/frf_general.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Model::build(&Case::load(std::path::Path::new(&path)).expect("case")).expect("model")
}

#[test]
fn frfs_of_the_general_machine_equal_the_independent_model() {
    let model = general();
    for (file, input) in [
        ("frf_general_p1y.csv", "p1:y"),
        ("frf_general_p3z.csv", "p3:z"),
    ] {
        let rows = reference(file);
        let freqs: Vec<f64> = rows.iter().map(|(f, _)| *f).collect();
        let table = solve_frf(
            &model,
            &freqs,
            ForceInput::parse(&model, input).expect("input"),
        );
        let mut checked = 0;
        for (k, (f, want)) in rows.iter().enumerate() {
            let w = 2.0 * PI * f;
            // the largest receptance at this frequency: the floor of the relative error
            let largest = table
                .receptance
                .iter()
                .map(|(_, _, v)| v[k].norm())
                .fold(0.0, f64::max);
            for (p, axis, _) in &table.receptance {
                let name = format!("{}.{}", model.observers()[*p].name, axis.name());
                let h_ref = want[&name];
                let v_ref = want[&format!("{name}.velocity")];
                for (q, reference) in [
                    (Quantity::Displacement, h_ref),
                    (Quantity::Velocity, v_ref),
                    (Quantity::Acceleration, h_ref * (-w * w)),
                ] {
                    let h = table.point(*p, *axis, q).expect("point")[k];
                    let scale = match q {
                        Quantity::Displacement => 1.0,
                        Quantity::Velocity => w,
                        _ => w * w,
                    };
                    let err = (h - reference).norm() / reference.norm().max(1e-6 * largest * scale);
                    assert!(
                        err <= 1e-8,
                        "{input} {name} {q:?} at {f} Hz: {h} vs {reference} ({err:.1e})"
                    );
                    checked += 1;
                }
            }
            let largest_t = table
                .transmissibility
                .iter()
                .map(|(_, v)| v[k].norm())
                .fold(0.0, f64::max);
            assert_eq!(table.transmissibility.len(), 3);
            for (axis, v) in &table.transmissibility {
                let reference = want[&format!("foundation.{}.force", axis.name())];
                let err = (v[k] - reference).norm() / reference.norm().max(1e-6 * largest_t);
                assert!(
                    err <= 1e-8,
                    "{input} T_{axis:?} at {f} Hz: {} vs {reference} ({err:.1e})",
                    v[k]
                );
                checked += 1;
            }
        }
        assert_eq!(checked, rows.len() * (3 * 3 * 3 + 3), "{file}");
    }
}

#[test]
fn frfs_are_reciprocal() {
    let model = general();
    let freqs = [2.0, 6.19643, 11.5, 22.3, 33.8, 52.0];
    let inputs: Vec<ForceInput> = (0..model.observers().len())
        .flat_map(|point| Dof::TRANSLATIONS.map(|axis| ForceInput { point, axis }))
        .collect();
    let tables: Vec<_> = inputs
        .iter()
        .map(|&i| solve_frf(&model, &freqs, i))
        .collect();
    let h = |from: usize, to: ForceInput, k: usize| {
        tables[from]
            .point(to.point, to.axis, Quantity::Displacement)
            .expect("an observed point")[k]
    };
    let mut pairs = 0;
    for k in 0..freqs.len() {
        let largest = (0..inputs.len())
            .flat_map(|i| inputs.iter().map(move |&o| (i, o)))
            .map(|(i, o)| h(i, o, k).norm())
            .fold(0.0, f64::max);
        for i in 0..inputs.len() {
            for j in 0..inputs.len() {
                let (a, b) = (h(i, inputs[j], k), h(j, inputs[i], k));
                assert!(
                    (a - b).norm() <= 1e-12 * largest,
                    "H({:?}<-{:?}) = {a}, H({:?}<-{:?}) = {b} at {} Hz",
                    inputs[j],
                    inputs[i],
                    inputs[i],
                    inputs[j],
                    freqs[k]
                );
                pairs += 1;
            }
        }
    }
    assert_eq!(pairs, freqs.len() * 81);
}

#[test]
fn at_rest_the_supports_carry_the_whole_unit_force() {
    let model = general();
    for axis in Dof::TRANSLATIONS {
        let t = solve_frf(&model, &[1e-5], ForceInput { point: 1, axis });
        for (a, v) in &t.transmissibility {
            let want = if *a == axis { 1.0 } else { 0.0 };
            assert!(
                (v[0] - Complex64::new(want, 0.0)).norm() < 1e-8,
                "input {axis:?}: T_{a:?} = {}",
                v[0]
            );
        }
    }
}

#[test]
fn response_input_writes_the_frf_table() {
    let w = Work::new();
    std::fs::copy(
        format!(
            "{}/tests/reference/frf_general.toml",
            env!("CARGO_MANIFEST_DIR")
        ),
        w.path("g.toml"),
    )
    .expect("copy");
    let out = w.ok(&[
        "response", "g.toml", "--input", "p2:x", "--from", "5", "--to", "40", "--points", "8",
        "-o", "frf.csv",
    ]);
    assert!(
        out.contains("FRFs of a unit force at p2:x over 8 frequencies"),
        "{out}"
    );
    let (header, rows) = csv_table(&w.read("frf.csv"));
    assert_eq!(rows.len(), 8);
    assert_eq!(header[0], "f_hz");
    for name in [
        "p1.x.receptance_m_n",
        "p1.x.receptance_phase_deg",
        "p3.z.mobility_m_s_n",
        "p2.y.accelerance_m_s2_n",
        "foundation.x.transmissibility",
        "foundation.z.transmissibility_phase_deg",
    ] {
        assert!(header.iter().any(|h| h == name), "{name} in {header:?}");
    }
    let model = general();
    let freqs: Vec<f64> = rows.iter().map(|r| num(&r[0])).collect();
    let table = solve_frf(
        &model,
        &freqs,
        ForceInput {
            point: 1,
            axis: Dof::X,
        },
    );
    let col = |name: &str| header.iter().position(|h| h == name).expect("column");
    for (k, r) in rows.iter().enumerate() {
        let a = table.point(2, Dof::Z, Quantity::Acceleration).expect("p3")[k];
        let shown = num(&r[col("p3.z.accelerance_m_s2_n")]);
        assert!(
            (shown - a.norm()).abs() <= 1e-12 * a.norm(),
            "{shown} vs {}",
            a.norm()
        );
        let phase = num(&r[col("p3.z.accelerance_phase_deg")]);
        assert!((phase - a.arg().to_degrees()).abs() < 1e-9);
    }
    // refused before any work
    for (input, says) in [
        (
            "p9:x",
            "--input p9:x: no observed point \"p9\"; valid: p1, p2, p3",
        ),
        (
            "p1:rx",
            "axis \"rx\" is not a direction of force; valid: x, y, z",
        ),
        ("p1", "\"p1\" is not POINT:AXIS"),
    ] {
        let e = w.fails(
            &["response", "g.toml", "--input", input, "-o", "bad.csv"],
            EXIT_BAD_INPUT,
        );
        assert!(e.contains(says), "{input}: {e}");
    }
    assert!(!w.path("bad.csv").exists());
}

/// The frequencies of the committed unit-foundation-motion references.
const BASE_FREQS: [f64; 5] = [3.0, 11.5, 19.25, 33.0, 47.5];

#[test]
fn foundation_motion_of_the_general_machine_equals_the_independent_model() {
    use rheodyn::frequency::base_motion::{solve_base_motion, BaseInput};
    let path = format!(
        "{}/tests/reference/frf_general.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let case = Case::load(std::path::Path::new(&path)).expect("case");
    let model = Model::build(&case).expect("model");
    for (file, dof) in [("base_general_ry.csv", "ry"), ("base_general_z.csv", "z")] {
        let rows = reference(file);
        let freqs: Vec<f64> = rows.iter().map(|(f, _)| *f).collect();
        assert_eq!(freqs, BASE_FREQS);
        let t = solve_base_motion(&case, &model, &freqs, BaseInput::parse(dof).expect("dof"));
        let mut worst: f64 = 0.0;
        for (k, (f, want)) in rows.iter().enumerate() {
            let mut check = |name: String, v: Complex64, kind_max: f64| {
                let r = want[&name];
                let err = (v - r).norm() / r.norm().max(1e-6 * kind_max);
                worst = worst.max(err);
                assert!(
                    err <= 1e-6,
                    "{dof} {name} at {f} Hz: {v} vs {r} ({err:.1e})"
                );
            };
            let max_of = |list: &[(usize, Dof, Vec<Complex64>)]| {
                list.iter().map(|(_, _, v)| v[k].norm()).fold(0.0, f64::max)
            };
            let (mt, md, mf) = (
                max_of(&t.transmissibility),
                max_of(&t.deflection),
                max_of(&t.force),
            );
            for (p, a, v) in &t.transmissibility {
                check(
                    format!("{}.{}", model.observers()[*p].name, a.name()),
                    v[k],
                    mt,
                );
            }
            for (s, a, v) in &t.deflection {
                check(
                    format!("{}.{}.deflection", case.supports()[*s].name, a.name()),
                    v[k],
                    md,
                );
            }
            for (s, a, v) in &t.force {
                check(
                    format!("{}.{}.force", case.supports()[*s].name, a.name()),
                    v[k],
                    mf,
                );
            }
            let mff = t
                .foundation
                .iter()
                .map(|(_, v)| v[k].norm())
                .fold(0.0, f64::max);
            for (a, v) in &t.foundation {
                check(format!("foundation.{}.force", a.name()), v[k], mff);
            }
        }
        assert!(worst < 1e-10, "{file}: worst {worst:.1e}");
    }
}

/// One mass on a hereditary spring whose foundation moves: `T = k̃ / (k̃ − ω² m)`,
/// `k̃ = c0 [1 − A Γ(α) (β − iω)^{−α}]` (cases/sdof.toml: m = 100 kg, c0 = 1e5 N/m, A = 0.05,
/// α = 0.3, β = 0.5; Γ(0.3) = 2.991568987687591), and the deflection `T − 1`.
#[test]
fn a_mass_on_a_hereditary_spring_transmits_the_closed_form() {
    use rheodyn::frequency::base_motion::{solve_base_motion, BaseInput};
    let case = Case::load(std::path::Path::new("cases/sdof.toml")).expect("case");
    let model = Model::build(&case).expect("model");
    let freqs = [0.01, 1.0, 5.0, 5.03, 7.2, 30.0];
    let t = solve_base_motion(&case, &model, &freqs, BaseInput::parse("x").expect("x"));
    let gamma_03 = 2.991_568_987_687_591;
    for (k, f) in freqs.iter().enumerate() {
        let w = 2.0 * PI * f;
        let fk = 0.05 * gamma_03 * Complex64::new(0.5, -w).powf(-0.3);
        let kt = 1e5 * (Complex64::new(1.0, 0.0) - fk);
        let want = kt / (kt - w * w * 100.0);
        let got = t.transmissibility[0].2[k];
        assert!(
            (got - want).norm() <= 1e-12 * want.norm(),
            "{f} Hz: {got} vs {want}"
        );
        let defl = t.deflection[0].2[k];
        assert!(
            (defl - (want - 1.0)).norm() <= 1e-12 * want.norm().max(1.0),
            "{f} Hz"
        );
        let force = t.force[0].2[k];
        assert!(
            (force - kt * (want - 1.0)).norm() <= 1e-12 * (kt * want).norm(),
            "{f} Hz"
        );
    }
    // below resonance the mass follows its foundation
    assert!((t.transmissibility[0].2[0] - 1.0).norm() < 1e-5);
}

#[test]
fn response_base_writes_its_table_and_refuses_a_bad_axis() {
    let w = Work::new();
    let out = w.ok(&[
        "response",
        "cases/paper_machine.toml",
        "--base",
        "x",
        "--from",
        "1",
        "--to",
        "60",
        "--points",
        "60",
        "-o",
        "b.csv",
    ]);
    assert!(
        out.contains("unit foundation motion along x over 60 frequencies"),
        "{out}"
    );
    let (header, rows) = csv_table(&w.read("b.csv"));
    assert_eq!(rows.len(), 60);
    for name in [
        "paw1.x.transmissibility",
        "paw1.x.transmissibility_phase_deg",
        "paw2.x.deflection_per_base",
        "paw4.z.force_n_per_base",
        "foundation.x.force_n_per_base",
    ] {
        assert!(header.iter().any(|h| h == name), "{name} in {header:?}");
    }
    // at 1 Hz, far below the mounts' 18.8 Hz, the paws follow the foundation
    let c = header
        .iter()
        .position(|h| h == "paw1.x.transmissibility")
        .expect("col");
    assert!((num(&rows[0][c]) - 1.0).abs() < 0.01, "{}", rows[0][c]);
    let e = w.fails(
        &[
            "response",
            "cases/paper_machine.toml",
            "--base",
            "q",
            "-o",
            "bad.csv",
        ],
        EXIT_BAD_INPUT,
    );
    assert!(
        e.contains(
            "--base q: \"q\" is not a coordinate of foundation motion; valid: x, y, z, rx, ry, rz"
        ),
        "{e}"
    );
    let e = w.fails(
        &[
            "response",
            "cases/paper_machine.toml",
            "--base",
            "x",
            "--input",
            "paw1:x",
            "-o",
            "bad.csv",
        ],
        EXIT_BAD_INPUT,
    );
    assert!(e.contains("cannot be used with"), "{e}");
    assert!(!w.path("bad.csv").exists());
}
