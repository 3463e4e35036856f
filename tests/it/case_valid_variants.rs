//! The valid variants of a case file that must load (SPEC §1, §5), each `cases/paper_machine.toml`
//! with a small edit, checked in the model it builds: a full inertia matrix, the centre of mass
//! and reduced degrees of freedom, normalised axis vectors, two-stage absorbers, unbalance
//! references, orders and phases, run-up and constant speed, levels, response and time
//! settings. The rules that refuse a case are in `case_errors.rs` and `case_errors_values.rs`.

use crate::common;

use common::case_edits::*;
use nalgebra::{Matrix3, Vector3};
use rheodyn::model::{ForceKind, Model, Rotor, StageTuning};

// ---- valid variants -----------------------------------------------------------------------

#[test]
fn full_inertia_matrix_loads() {
    let c = accepts(&[(
        INERTIA,
        "inertia = [[26.0, 0.5, -0.2], [0.5, 26.0, 0.1], [-0.2, 0.1, 14.6]]",
    )]);
    let j = Matrix3::new(26.0, 0.5, -0.2, 0.5, 26.0, 0.1, -0.2, 0.1, 14.6);
    assert_eq!(c.body().inertia, j);
    let p = accepts(&[]);
    assert_eq!(
        p.body().inertia,
        Matrix3::from_diagonal(&Vector3::new(26.0, 26.0, 14.6))
    );
}

#[test]
fn centre_of_mass_and_reduced_dofs_load() {
    let c = accepts(&[(INERTIA, "inertia = [26.0, 26.0, 14.6]\ncentre_of_mass = [0.1, 0.0, -0.02]\ndofs = [\"rz\", \"x\", \"ry\"]")]);
    assert_eq!(c.body().centre_of_mass, Vector3::new(0.1, 0.0, -0.02));
    assert_eq!(c.body().dofs, vec![0, 4, 5]);
}

#[test]
fn axis_vectors_are_normalised() {
    let c = accepts(&[(
        "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"",
        "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = [3.0, 0.0, -4.0]",
    )]);
    assert!(close(&c.absorbers()[1].axis, &Vector3::new(0.6, 0.0, -0.8)));
    assert!(close(&c.absorbers()[0].axis, &Vector3::x()));
    let c = accepts(&[(REAR, "name = \"bearing-rear\"\nkind = \"harmonic\"\nat = [0.0, 0.0, -0.3]\ndirection = [0.0, 2.0, 0.0]\namplitude = 7.524")]);
    match &c.forces()[1].kind {
        ForceKind::Harmonic {
            direction,
            amplitude,
        } => {
            assert!(close(direction, &Vector3::y()));
            assert_eq!(*amplitude, 7.524);
        }
        k => panic!("{k:?}"),
    }
}

#[test]
fn two_stage_absorbers_load() {
    let c = accepts(&[(A2, "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [4.5, 3.0]\ntuned_hz = [48.0, 52.0]\ndamping = [1.0, 2.0]")]);
    let s = &c.absorbers()[1].stages;
    assert_eq!(s.len(), 2);
    assert_eq!((s[0].mass, s[1].mass), (4.5, 3.0));
    assert_eq!((s[0].damping, s[1].damping), (1.0, 2.0));
    assert_eq!(s[0].tuning, StageTuning::TunedHz(48.0));
    assert_eq!(s[1].tuning, StageTuning::TunedHz(52.0));
    assert!(s[0].stiffness > 0.0 && s[1].stiffness > 0.0);
    assert!((c.stage_tuned_hz(&c.absorbers()[1], &s[1]) - 52.0).abs() < 1e-9);
    // 6 body coordinates + 1 + 2 + 1 + 1 absorber masses
    assert_eq!(Model::build(&c).expect("the model assembles").dim(), 11);

    let c = accepts(&[(A2, "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [4.5, 3.0]\nstiffness = [4e5, 3e5]")]);
    let s = &c.absorbers()[1].stages;
    assert_eq!((s[0].stiffness, s[1].stiffness), (4e5, 3e5));
    assert_eq!(s[1].tuning, StageTuning::Stiffness);
    assert_eq!((s[0].damping, s[1].damping), (0.0, 0.0));
}

fn unbalance_e1(axis: &str, reference: Option<&str>) -> (Vector3<f64>, Vector3<f64>) {
    let mut text = format!("name = \"bearing-rear\"\nkind = \"unbalance\"\nat = [0.0, 0.0, -0.3]\naxis = {axis}\nmass_radius = 2e-4");
    if let Some(r) = reference {
        text.push_str(&format!("\nreference = {r}"));
    }
    let c = accepts(&[(REAR, &text)]);
    match &c.forces()[1].kind {
        ForceKind::Unbalance {
            axis,
            e1,
            mass_radius,
        } => {
            assert_eq!(*mass_radius, 2e-4);
            assert!((axis.norm() - 1.0).abs() < 1e-12);
            assert!((e1.norm() - 1.0).abs() < 1e-12);
            assert!(axis.dot(e1).abs() < 1e-12);
            (*axis, *e1)
        }
        k => panic!("{k:?}"),
    }
}

#[test]
fn unbalance_default_reference() {
    // the coordinate axis with the smallest component along the rotor axis, first on a tie
    assert!(close(&unbalance_e1("\"z\"", None).1, &Vector3::x()));
    assert!(close(&unbalance_e1("\"x\"", None).1, &Vector3::y()));
    assert!(close(&unbalance_e1("\"y\"", None).1, &Vector3::x()));
    assert!(close(
        &unbalance_e1("[1.0, 1.0, 0.0]", None).1,
        &Vector3::z()
    ));
    assert!(close(
        &unbalance_e1("[0.0, -1.0, 1.0]", None).1,
        &Vector3::x()
    ));
    // all equal: x, projected onto the plane normal to the axis
    let (a, e1) = unbalance_e1("[1.0, 1.0, 1.0]", None);
    assert!(close(&a, &(Vector3::new(1.0, 1.0, 1.0) / 3f64.sqrt())));
    assert!(close(&e1, &(Vector3::new(2.0, -1.0, -1.0) / 6f64.sqrt())));
    // tie between y and z (|0.6| each): y, projected
    let (a, e1) = unbalance_e1("[0.8, 0.6, -0.6]", None);
    let y = Vector3::y();
    assert!(close(&e1, &(y - a * a.dot(&y)).normalize()));
}

#[test]
fn unbalance_explicit_reference() {
    let (_, e1) = unbalance_e1("\"z\"", Some("\"y\""));
    assert!(close(&e1, &Vector3::y()));
    // projected onto the plane normal to the axis and normalised
    let (_, e1) = unbalance_e1("\"z\"", Some("[0.0, 3.0, 4.0]"));
    assert!(close(&e1, &Vector3::y()));
    let (_, e1) = unbalance_e1("[1.0, 0.0, 1.0]", Some("\"x\""));
    assert!(close(&e1, &(Vector3::new(1.0, 0.0, -1.0) / 2f64.sqrt())));
}

#[test]
fn order_and_phase_load() {
    let c = accepts(&[(REAR, &format!("{REAR}\norder = 2\nphase_deg = 90.0"))]);
    let f = &c.forces()[1];
    assert_eq!(f.order, 2);
    assert!((f.phase_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert_eq!(c.forces()[0].order, 1);
    assert_eq!(c.forces()[0].phase_rad, 0.0);
    assert_eq!(c.orders(), vec![1, 2]);
}

#[test]
fn run_up_and_constant_speed_load() {
    let c = accepts(&[]);
    assert_eq!(
        c.rotor().cloned(),
        Some(Rotor::RunUp {
            from_hz: 46.0,
            to_hz: 53.0,
            duration_s: 30.0
        })
    );
    assert_eq!(c.speed_hz(), Some(53.0));
    let c = accepts(&[(RUN_UP, "speed_hz = 49.5")]);
    assert_eq!(c.rotor().cloned(), Some(Rotor::Constant { speed_hz: 49.5 }));
    // a run-up down is allowed (from > to)
    let c = accepts(&[(
        RUN_UP,
        "run_up = { from_hz = 53.0, to_hz = 46.0, duration_s = 10.0 }",
    )]);
    assert!(matches!(c.rotor().cloned(), Some(Rotor::RunUp { from_hz, .. }) if from_hz == 53.0));
}

#[test]
fn levels_rms_and_peak_load() {
    let c = accepts(&[]);
    assert!(c.levels().peak);
    assert_eq!(c.levels().reference_accel, 2.8e-4);
    let c = accepts(&[("amplitude = \"peak\"", "amplitude = \"rms\"")]);
    assert!(!c.levels().peak);
    let c = accepts(&[(
        "[levels]\nreference_accel = 2.8e-4\namplitude = \"peak\"\n",
        "",
    )]);
    assert!(!c.levels().peak);
    assert_eq!(c.levels().reference_accel, 1e-6);
}

#[test]
fn response_and_time_settings_load() {
    let c = accepts(&[]);
    assert_eq!(
        (
            c.response().from_hz,
            c.response().to_hz,
            c.response().points
        ),
        (5.0, 60.0, 2201)
    );
    assert_eq!(
        (c.time().dt().get(), c.time().duration(), c.time().every()),
        (1e-4, 40.0, 10)
    );
    let c = accepts(&[(RESPONSE, "from_hz = 50.0\nto_hz = 50.0\npoints = 1")]);
    assert_eq!(c.response().frequencies(), vec![50.0]);
}
