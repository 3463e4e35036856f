//! Physical invariants of the assembled model.

use super::*;
use nalgebra::DMatrix;
use nalgebra::DVector;
use std::path::Path;

fn parse(text: &str) -> Case {
    Case::parse(Path::new("test.toml"), text).unwrap_or_else(|e| panic!("case should parse: {e}"))
}

const BASE: &str = r#"
[body]
mass = 350.0
inertia = [[26.0, 1.0, 0.5], [1.0, 24.0, -0.3], [0.5, -0.3, 14.6]]
centre_of_mass = [0.05, -0.02, 0.1]
[materials.mount]
kernel = "rzhanitsyn-koltunov"
A = 0.01
alpha = 0.1
beta = 0.05
[[support]]
name = "p1"
at = [-0.25, 0.2, 0.35]
stiffness = [1.3e6, 6e5, 6e5]
damping = [10.0, 0.0, 5.0]
material = "mount"
[[support]]
name = "p2"
at = [-0.25, -0.2, -0.35]
stiffness = [1.3e6, 6e5, 6e5]
[[torsion]]
stiffness = [1e3, 0.0, 2e3]
material = "mount"
[[absorber]]
name = "A1"
at = [-0.25, 0.2, 0.35]
axis = [1.0, 0.5, 0.0]
mass = [9.0, 3.0]
tuned_hz = [50.0, 60.0]
material = "mount"
"#;

fn is_spd(m: &DMatrix<f64>) -> bool {
    (m - m.transpose()).abs().max() <= 1e-12 * m.abs().max() && m.clone().cholesky().is_some()
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let m = Model::build(&parse(BASE)).expect("the model assembles");
    assert_eq!(m.dim(), 8, "6 body coordinates + 2 absorber masses");
    assert!(is_spd(&m.mass), "M must be SPD:\n{}", m.mass);
    assert!(
        (&m.stiffness - m.stiffness.transpose()).abs().max() < 1e-6,
        "K symmetric"
    );
    assert!(
        (&m.damping - m.damping.transpose()).abs().max() < 1e-12,
        "C symmetric"
    );
}

#[test]
fn kinetic_energy_of_a_rigid_motion_matches_the_point_masses() {
    // With absorbers removed: a body moving with translation velocity v and angular velocity w
    // has T = ½ M0 |v + w×c|² + ½ wᵀ J_c w.
    let case = parse(BASE).without_absorbers();
    let m = Model::build(&case).expect("the model assembles");
    let q = DVector::from_vec(vec![0.3, -0.2, 0.1, 0.05, -0.07, 0.02]);
    let t = 0.5 * (q.transpose() * &m.mass * &q)[(0, 0)];
    let v = Vector3::new(q[0], q[1], q[2]);
    let w = Vector3::new(q[3], q[4], q[5]);
    let vc = v + w.cross(&case.body.centre_of_mass);
    let expect = 0.5 * case.body.mass * vc.norm_squared()
        + 0.5 * (w.transpose() * case.body.inertia * w)[(0, 0)];
    assert!(
        (t - expect).abs() < 1e-12 * expect,
        "T = {t}, expected {expect}"
    );
}

#[test]
fn rigid_translation_of_an_unsupported_body_stores_no_energy() {
    // Absorbers alone (no supports/torsion): moving the body and all absorber masses together
    // along the absorber axis stretches no spring.
    let mut case = parse(BASE);
    case.supports.clear();
    case.torsions.clear();
    let m = Model::build(&case).expect("the model assembles");
    let n = case.absorbers[0].axis;
    let mut q = DVector::zeros(m.dim());
    for i in 0..3 {
        q[i] = 0.01 * n[i];
    }
    let s = 0.01; // each absorber mass moves as the body along its axis
    q[6] = s;
    q[7] = s;
    let e = 0.5 * (q.transpose() * &m.stiffness * &q)[(0, 0)];
    let scale = m.stiffness.abs().max() * q.norm_squared();
    assert!(
        e.abs() < 1e-14 * scale,
        "elastic energy of a rigid translation: {e}"
    );
    // and a rigid rotation of a body with no supports moves the absorber attachment only across
    // its axis component: energy equals that of the relative stage-1 elongation, not zero
    let mut qr = DVector::zeros(m.dim());
    qr[5] = 0.01;
    let e_rot = 0.5 * (qr.transpose() * &m.stiffness * &qr)[(0, 0)];
    let d = n.dot(&(point_map(&case.absorbers[0].at) * qr.rows(0, 6)));
    let k1 = case.absorbers[0].stages[0].stiffness;
    assert!(
        (e_rot - 0.5 * k1 * d * d).abs() < 1e-12 * e_rot.max(1e-300),
        "{e_rot} vs {}",
        0.5 * k1 * d * d
    );
}

#[test]
fn removing_the_absorbers_gives_the_bare_model() {
    let case = parse(BASE);
    let full = Model::build(&case).expect("the model assembles");
    let bare = Model::build(&case.without_absorbers()).expect("the model assembles");
    // bare stiffness = full stiffness on the body block minus absorber stage-1 springs
    let a = &case.absorbers[0];
    let nb = a.axis.transpose() * point_map(&a.at);
    let k1 = a.stages[0].stiffness;
    let mut kb = full.stiffness.view((0, 0), (6, 6)).into_owned();
    kb -= nb.transpose() * nb * k1;
    assert!((kb - &bare.stiffness).abs().max() < 1e-9 * bare.stiffness.abs().max());
    let carried: f64 = a.stages.iter().map(|s| s.mass).sum();
    let mut mb = full.mass.view((0, 0), (6, 6)).into_owned();
    let bp = point_map(&a.at);
    mb -= bp.transpose() * (Matrix3::identity() - a.axis * a.axis.transpose()) * bp * carried;
    assert!((mb - &bare.mass).abs().max() < 1e-12 * bare.mass.abs().max());
}

#[test]
fn reduced_model_equals_the_full_model_where_coordinates_decouple() {
    // Paper layout with vertical (x) paw springs only: x, ry, rz decouple from y, z, rx.
    let text = r#"
[body]
mass = 350.0
inertia = [26.0, 26.0, 14.6]
[[support]]
at = [-0.25, 0.2, 0.35]
stiffness = [1.3e6, 0.0, 0.0]
[[support]]
at = [-0.25, -0.2, 0.35]
stiffness = [1.3e6, 0.0, 0.0]
[[support]]
at = [-0.25, 0.2, -0.35]
stiffness = [1.3e6, 0.0, 0.0]
[[support]]
at = [-0.25, -0.2, -0.35]
stiffness = [1.1e6, 0.0, 0.0]
[[absorber]]
# at x = 0 the carried absorber mass couples only y with rx and z with rx (all dropped)
at = [0.0, 0.2, 0.35]
axis = "x"
mass = [9.0]
tuned_hz = [50.0]
"#;
    let full = Model::build(&parse(text)).expect("the model assembles");
    let red_text = text.replace(
        "inertia = [26.0, 26.0, 14.6]",
        "inertia = [26.0, 26.0, 14.6]\ndofs = [\"x\", \"ry\", \"rz\"]",
    );
    let red = Model::build(&parse(&red_text)).expect("the model assembles");
    assert_eq!(red.dim(), 4);
    let keep = [0usize, 4, 5, 6];
    for (r, &fr) in keep.iter().enumerate() {
        for (c, &fc) in keep.iter().enumerate() {
            assert_eq!(red.mass[(r, c)], full.mass[(fr, fc)]);
            assert_eq!(red.stiffness[(r, c)], full.stiffness[(fr, fc)]);
        }
        // decoupling: the dropped coordinates have no stiffness or mass coupling to the kept
        for d in [1usize, 2, 3] {
            assert_eq!(
                full.stiffness[(fr, d)],
                0.0,
                "K couples {} to {}",
                full.names[fr],
                full.names[d]
            );
            assert_eq!(
                full.mass[(fr, d)],
                0.0,
                "M couples {} to {}",
                full.names[fr],
                full.names[d]
            );
        }
    }
    // so the kept natural frequencies are a subset of the full ones
    let (f_red, _) = red.elastic_modes();
    let (f_full, _) = full.elastic_modes();
    for f in f_red {
        assert!(
            f_full.iter().any(|g| (g - f).abs() < 1e-9 * f.max(1.0)),
            "{f} Hz of the 3-DOF model not among {f_full:?}"
        );
    }
}

#[test]
fn parallel_absorbers_at_one_point_act_as_one_of_the_summed_mass() {
    // Two identical absorbers of mass m at one point, same tuning, move identically: the
    // elastic modes equal those of one absorber of mass 2m (same tuning) plus one mode where
    // the two move in antiphase at exactly the tuned frequency of one (body at rest).
    let one = r#"
[body]
mass = 100.0
inertia = [2.0, 2.0, 2.0]
dofs = ["x"]
[[support]]
at = [0.0, 0.0, 0.0]
stiffness = [1e6, 0.0, 0.0]
[[absorber]]
name = "big"
at = [0.0, 0.0, 0.0]
axis = "x"
mass = [10.0]
tuned_hz = [15.0]
"#;
    let two = one.replace(
        "name = \"big\"\nat = [0.0, 0.0, 0.0]\naxis = \"x\"\nmass = [10.0]",
        "name = \"a\"\nat = [0.0, 0.0, 0.0]\naxis = \"x\"\nmass = [5.0]",
    ) + "[[absorber]]\nname = \"b\"\nat = [0.0, 0.0, 0.0]\naxis = \"x\"\nmass = [5.0]\ntuned_hz = [15.0]\n";
    let (f1, _) = Model::build(&parse(one))
        .expect("the model assembles")
        .elastic_modes();
    let (f2, _) = Model::build(&parse(&two))
        .expect("the model assembles")
        .elastic_modes();
    assert_eq!(f2.len(), 3);
    let mut expect = f1.clone();
    expect.push(15.0);
    expect.sort_by(f64::total_cmp);
    for (a, b) in f2.iter().zip(&expect) {
        assert!(
            (a - b).abs() < 1e-9 * b,
            "parallel absorbers: {f2:?} vs {expect:?}"
        );
    }
}

#[test]
fn tuned_stiffness_satisfies_the_tuning_condition() {
    let case = parse(BASE);
    let a = &case.absorbers[0];
    let k = case.material_kernel(a.material);
    for (s, f) in a.stages.iter().zip([50.0, 60.0]) {
        let w = 2.0 * std::f64::consts::PI * f;
        let lhs = s.mass * w * w;
        let rhs = s.stiffness * k.complex_modulus(w).re;
        assert!(
            (lhs - rhs).abs() < 1e-12 * lhs,
            "m ω² = {lhs}, c0 Re[1−F] = {rhs}"
        );
        assert!((case.stage_tuned_hz(a, s) - f).abs() < 1e-12 * f);
    }
    let r = case.retuned(55.0);
    assert!((r.reference_tuning_hz().unwrap() - 55.0).abs() < 1e-12);
    assert!((r.stage_tuned_hz(&r.absorbers[0], &r.absorbers[0].stages[1]) - 66.0).abs() < 1e-9);
}

#[test]
fn load_vectors_do_the_virtual_work_of_the_force_at_its_point() {
    // fᵀq = F·d(r) for any rigid motion, with d(r) = u + θ × r computed by the cross product
    // (independent of point_map), and an unbalance rotates from e₁ towards axis × e₁
    let text = format!(
        "{BASE}[[force]]\nname = \"h\"\nkind = \"harmonic\"\nat = [0.1, -0.3, 0.2]\ndirection = [1.0, 2.0, -0.5]\namplitude = 3.0\n\
         [[force]]\nname = \"u\"\nkind = \"unbalance\"\nat = [-0.2, 0.1, 0.4]\naxis = \"z\"\nmass_radius = 0.01\n[rotor]\nspeed_hz = 10.0\n"
    );
    let case = parse(&text);
    let model = Model::build(&case).expect("the model assembles");
    let (u, th) = (
        Vector3::new(0.3, -0.1, 0.2),
        Vector3::new(0.05, 0.02, -0.04),
    );
    let mut q = DVector::zeros(model.dim());
    for i in 0..3 {
        q[i] = u[i];
        q[3 + i] = th[i];
    }
    let (LoadShape::Harmonic { vector, amplitude }, ForceKind::Harmonic { direction, .. }) =
        (&model.loads[0].shape, &case.forces[0].kind)
    else {
        panic!("harmonic")
    };
    let r = case.forces[0].at;
    let work = amplitude * vector.dot(&q);
    let expect = (direction * *amplitude).dot(&(u + th.cross(&r)));
    assert!((work - expect).abs() < 1e-14, "{work} vs {expect}");
    // unbalance about z with the default reference: e₁ = x, e₂ = z × x = y
    let LoadShape::Unbalance { v1, v2, .. } = &model.loads[1].shape else {
        panic!("unbalance")
    };
    let r = case.forces[1].at;
    for (v, e) in [(v1, Vector3::x()), (v2, Vector3::y())] {
        let expect = e.dot(&(u + th.cross(&r)));
        assert!(
            (v.dot(&q) - expect).abs() < 1e-15,
            "{} vs {expect}",
            v.dot(&q)
        );
    }
    // at Φ = 0 the force is U Ω² e₁, a quarter turn later U Ω² e₂
    let mut c = vec![0.0; 3];
    crate::time::rotor::load_coefficients(&model, case.rotor.as_ref().unwrap(), 0.0, &mut c);
    let uw2 = 0.01 * (2.0 * std::f64::consts::PI * 10.0f64).powi(2);
    assert!((c[1] - uw2).abs() < 1e-12 && c[2].abs() < 1e-12, "{c:?}");
    crate::time::rotor::load_coefficients(&model, case.rotor.as_ref().unwrap(), 0.025, &mut c);
    assert!(c[1].abs() < 1e-9 && (c[2] - uw2).abs() < 1e-9, "{c:?}");
}
