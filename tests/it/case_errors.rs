//! The case-file loader's validation rules (SPEC §1, §5), part 1: unknown keys, body,
//! materials, absorbers and names (part 2: `case_errors_values.rs`). One test per rule, each checking that
//! the diagnostic names the file, the line and column of the offending text, the key, and says
//! what would be valid; then the valid variants that must load.
//!
//! Every invalid case is `cases/paper_machine.toml` with a small edit. In the replacement text a
//! `‸` marks where the error must be located; it is removed before parsing.

use crate::common;

use common::case_edits::*;

#[test]
fn the_paper_machine_loads() {
    let c = accepts(&[]);
    assert_eq!(c.absorbers().len(), 4);
    assert_eq!(c.forces().len(), 2);
}

// ---- unknown keys, every level ------------------------------------------------------------

#[test]
fn unknown_top_level_key() {
    rejects(
        &[("title =", "‸titel =")],
        "titel",
        &["unknown key `titel`", "did you mean `title`?", "`body`"],
    );
}

#[test]
fn unknown_key_in_body() {
    rejects(
        &[(
            INERTIA,
            "inertia = [26.0, 26.0, 14.6]\n‸centre_of_mas = [0.0, 0.0, 0.0]",
        )],
        "centre_of_mas",
        &["did you mean `centre_of_mass`?", "`dofs`"],
    );
}

#[test]
fn unknown_key_in_material() {
    rejects(
        &[("alpha = 0.1\n", "alpha = 0.1\n‸betta = 0.05\n")],
        "betta",
        &["did you mean `beta`?", "`A`, `alpha`, `beta`"],
    );
}

#[test]
fn unknown_key_in_support() {
    rejects(
        &[(
            "name = \"paw2\"",
            "name = \"paw2\"\n‸stifness = [1.0, 1.0, 1.0]",
        )],
        "stifness",
        &["did you mean `stiffness`?"],
    );
}

#[test]
fn unknown_key_in_absorber() {
    rejects(
        &[("name = \"A3\"", "name = \"A3\"\n‸tuned_Hz = [50.0]")],
        "tuned_Hz",
        &["did you mean `tuned_hz`?"],
    );
}

#[test]
fn unknown_key_in_force() {
    rejects(
        &[(REAR, &format!("{REAR}\n‸phase = 10.0"))],
        "phase",
        &["did you mean `phase_deg`?"],
    );
}

#[test]
fn unknown_key_in_rotor() {
    rejects(
        &[("[rotor]\n", "[rotor]\n‸speed = 50.0\n")],
        "speed",
        &["did you mean `speed_hz`?", "`run_up`"],
    );
}

#[test]
fn unknown_key_in_run_up() {
    rejects(
        &[(
            RUN_UP,
            "run_up = { from_hz = 46.0, ‸to_h = 53.0, duration_s = 30.0 }",
        )],
        "to_h",
        &["unknown key `to_h`", "did you mean `to_hz`?"],
    );
}

#[test]
fn unknown_key_in_response() {
    rejects(
        &[("points = 2201", "‸point = 2201")],
        "point",
        &["did you mean `points`?"],
    );
}

#[test]
fn unknown_key_in_time() {
    rejects(
        &[("every = 10", "every = 10\n‸tolerence = 1e-9")],
        "tolerence",
        &["did you mean `tolerance`?"],
    );
}

#[test]
fn unknown_key_in_levels() {
    rejects(
        &[("reference_accel = 2.8e-4", "‸reference_acel = 2.8e-4")],
        "reference_acel",
        &["did you mean `reference_accel`?"],
    );
}

#[test]
fn unknown_key_in_observe_and_torsion() {
    rejects(
        &[(
            "name = \"paw3\"\nat = [-0.25, 0.2, -0.35]\n\n[response]",
            "name = \"paw3\"\n‸a = [-0.25, 0.2, -0.35]\n\n[response]",
        )],
        "a",
        &["did you mean `at`?"],
    );
    rejects(
        &[("[[absorber]]\nname = \"A1\"", "[[torsion]]\nstiffness = [0.0, 0.0, 0.0]\n‸materal = \"mount\"\n\n[[absorber]]\nname = \"A1\"")],
        "materal",
        &["did you mean `material`?"],
    );
}

// ---- body ---------------------------------------------------------------------------------

#[test]
fn body_mass_must_be_finite_and_positive() {
    for bad in ["0.0", "-350.0", "nan", "inf", "-inf"] {
        rejects(
            &[("mass = 350.0", &format!("mass = ‸{bad}"))],
            "body.mass",
            &["the body mass (kg) must be a finite number > 0"],
        );
    }
}

#[test]
fn absorber_masses_must_be_finite_and_positive() {
    for bad in ["0.0", "-9.0", "nan", "inf"] {
        rejects(
            &[(A2, &format!("name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = ‸[{bad}]\ntuned_hz = [50.0]"))],
            "absorber[2].mass",
            &["every stage mass must be finite and > 0 kg"],
        );
    }
    rejects(
        &[(
            A2,
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = ‸[]\ntuned_hz = []",
        )],
        "absorber[2].mass",
        &["one mass per stage"],
    );
}

#[test]
fn inertia_must_be_symmetric() {
    rejects(
        &[(
            INERTIA,
            "inertia = ‸[[26.0, 1.0, 0.0], [0.0, 26.0, 0.0], [0.0, 0.0, 14.6]]",
        )],
        "body.inertia",
        &["must be symmetric"],
    );
}

#[test]
fn inertia_must_be_positive_definite() {
    rejects(
        &[(INERTIA, "inertia = ‸[1, 1, -1]")],
        "body.inertia",
        &[
            "positive definite",
            "all principal moments > 0",
            "-1.000000e0",
        ],
    );
    // symmetric, positive diagonal, eigenvalues 3, 1, -1
    rejects(
        &[(
            INERTIA,
            "inertia = ‸[[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
        )],
        "body.inertia",
        &["positive definite", "-1.000000e0"],
    );
    rejects(
        &[(INERTIA, "inertia = ‸[26.0, 0.0, 14.6]")],
        "body.inertia",
        &["positive definite"],
    );
    rejects(
        &[(INERTIA, "inertia = ‸[26.0, nan, 14.6]")],
        "body.inertia",
        &["finite"],
    );
}

#[test]
fn inertia_of_the_wrong_shape() {
    rejects(
        &[(INERTIA, "inertia = ‸[26.0, 26.0]")],
        "body.inertia",
        &["[Jx, Jy, Jz]", "3×3"],
    );
}

#[test]
fn unknown_and_duplicate_dofs() {
    rejects(
        &[(
            INERTIA,
            "inertia = [26.0, 26.0, 14.6]\ndofs = [\"x\", ‸\"rw\"]",
        )],
        "body.dofs",
        &[
            "unknown coordinate \"rw\"",
            "did you mean",
            "\"rx\", \"ry\", \"rz\"",
        ],
    );
    rejects(
        &[(
            INERTIA,
            "inertia = [26.0, 26.0, 14.6]\ndofs = [\"x\", \"ry\", ‸\"x\"]",
        )],
        "body.dofs",
        &["\"x\" is listed twice"],
    );
    rejects(
        &[(INERTIA, "inertia = [26.0, 26.0, 14.6]\ndofs = ‸[]")],
        "body.dofs",
        &["at least one"],
    );
}

#[test]
fn missing_body_and_body_mass() {
    rejects(
        &[(&format!("[body]\n{BODY}\nvertical = \"x\"\n"), "")],
        "body",
        &["no [body] table", "`mass` and `inertia`"],
    );
    rejects(
        &[("[body]\nmass = 350.0\n", "‸[body]\n")],
        "body.mass",
        &["missing", "kg"],
    );
}

// ---- materials ----------------------------------------------------------------------------

#[test]
fn alpha_outside_zero_one() {
    for bad in ["0.0", "-0.1", "1.5", "nan"] {
        rejects(
            &[("alpha = 0.1\n", &format!("alpha = ‸{bad}\n"))],
            "materials.mount.alpha",
            &["0 < alpha <= 1"],
        );
    }
    // alpha = 1 (the exponential kernel) is valid
    accepts(&[("alpha = 0.1\nbeta = 0.05", "alpha = 1.0\nbeta = 0.05")]);
}

#[test]
fn a_must_be_positive() {
    for bad in ["0.0", "-0.01", "inf"] {
        rejects(
            &[("A = 0.01", &format!("A = ‸{bad}"))],
            "materials.mount.A",
            &["A must be finite and > 0"],
        );
    }
}

#[test]
fn beta_must_be_positive() {
    for bad in ["0.0", "-0.05", "nan"] {
        rejects(
            &[("beta = 0.05", &format!("beta = ‸{bad}"))],
            "materials.mount.beta",
            &["beta must be finite and > 0", "A·Γ(α)·β^(−α)"],
        );
    }
}

#[test]
fn kernel_integral_must_be_below_one() {
    // 0.9·Γ(0.1)·0.05^(−0.1) = 0.9·9.513508·1.349283 = 11.55
    let d = rejects(
        &[(MOUNT, "‸[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nA = 0.9\nalpha = 0.1\nbeta = 0.05")],
        "materials.mount",
        &["A·Γ(alpha)·beta^(−alpha)", "= 11.55", "must be < 1", "lower A or raise beta"],
    );
    assert!(d.message.contains("9.513508"), "{}", d.message);
    // exactly at the limit: alpha = 1, A = beta → ∫R = 1
    rejects(
        &[(MOUNT, "‸[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nA = 0.5\nalpha = 1.0\nbeta = 0.5")],
        "materials.mount",
        &["= 1.000000 must be < 1"],
    );
}

#[test]
fn unknown_kernel() {
    rejects(
        &[(
            "kernel = \"rzhanitsyn-koltunov\"\nA = 0.01",
            "kernel = ‸\"rzhanitsyn-koltunow\"\nA = 0.01",
        )],
        "materials.mount.kernel",
        &[
            "unknown kernel",
            "did you mean \"rzhanitsyn-koltunov\"?",
            "\"elastic\"",
        ],
    );
}

#[test]
fn elastic_material_takes_no_parameters() {
    rejects(
        &[(
            "kernel = \"rzhanitsyn-koltunov\"\nA = 0.01",
            "kernel = \"elastic\"\nA = ‸0.01",
        )],
        "materials.mount.A",
        &["no kernel parameters"],
    );
}

#[test]
fn support_names_that_would_collide_in_the_force_columns() {
    // `foundation.<axis>.force_n` holds the totals; a support of that name would duplicate them
    rejects(
        &[(
            "name = \"paw2\"\nat = [-0.25, -0.2, 0.35]",
            "name = ‸\"foundation\"\nat = [-0.25, -0.2, 0.35]",
        )],
        "support[2].name",
        &["\"foundation\" is reserved"],
    );
    // a '.' would split the column name `<support>.<axis>.force_n`
    rejects(
        &[(
            "name = \"paw2\"\nat = [-0.25, -0.2, 0.35]",
            "name = ‸\"paw.2\"\nat = [-0.25, -0.2, 0.35]",
        )],
        "support[2].name",
        &["without spaces, '.' or '/'"],
    );
}

#[test]
fn undefined_material_suggests_the_nearest() {
    rejects(
        &[("name = \"paw2\"\nat = [-0.25, -0.2, 0.35]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]\nmaterial = \"mount\"",
           "name = \"paw2\"\nat = [-0.25, -0.2, 0.35]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]\nmaterial = ‸\"mounts\"")],
        "support[2].material",
        &["material \"mounts\" is not defined", "did you mean \"mount\"?", "\"absorber\", \"mount\""],
    );
    rejects(
        &[
            (
                "tuned_hz = [50.0]\nmaterial = \"absorber\"\n[[absorber]]\nname = \"A3\"",
                "tuned_hz = [50.0]\n[[absorber]]\nname = \"A3\"",
            ),
            (A2, &format!("{A2}\nmaterial = ‸\"absorbr\"")),
        ],
        "absorber[2].material",
        &["did you mean \"absorber\"?"],
    );
}

// ---- absorbers ----------------------------------------------------------------------------

#[test]
fn stage_arrays_of_unequal_length() {
    let two = "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [4.5, 4.5]";
    rejects(
        &[(A2, &format!("{two}\ntuned_hz = ‸[50.0]"))],
        "absorber[2].tuned_hz",
        &[
            "`tuned_hz` has 1 values but `mass` has 2 stages",
            "one value per stage",
        ],
    );
    rejects(
        &[(A2, &format!("{two}\nstiffness = ‸[1e6, 1e6, 1e6]"))],
        "absorber[2].stiffness",
        &["`stiffness` has 3 values but `mass` has 2 stages"],
    );
    rejects(
        &[(
            A2,
            &format!("{two}\ntuned_hz = [50.0, 60.0]\ndamping = ‸[1.0]"),
        )],
        "absorber[2].damping",
        &["`damping` has 1 values but `mass` has 2 stages"],
    );
}

#[test]
fn tuned_hz_and_stiffness_both_or_neither() {
    rejects(
        &[(A2, &format!("{A2}\nstiffness = ‸[1e6]"))],
        "absorber[2].stiffness",
        &["either `tuned_hz` or `stiffness`, not both"],
    );
    rejects(
        &[
            (
                "[[absorber]]\nname = \"A2\"",
                "‸[[absorber]]\nname = \"A2\"",
            ),
            (
                A2,
                "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]",
            ),
        ],
        "absorber[2].tuned_hz",
        &[
            "missing",
            "`tuned_hz = [..]` (Hz) or `stiffness = [..]` (N/m)",
        ],
    );
}

#[test]
fn tuned_hz_and_stiffness_must_be_positive() {
    for bad in ["0.0", "-50.0", "nan", "inf"] {
        rejects(
            &[("name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]\ntuned_hz = [50.0]",
               &format!("name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]\ntuned_hz = ‸[{bad}]"))],
            "absorber[2].tuned_hz",
            &["finite and > 0 Hz"],
        );
    }
    rejects(
        &[(A2, "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]\nstiffness = ‸[0.0]")],
        "absorber[2].stiffness",
        &["finite and > 0 N/m"],
    );
    rejects(
        &[(A2, &format!("{A2}\ndamping = ‸[-1.0]"))],
        "absorber[2].damping",
        &[">= 0"],
    );
}

#[test]
fn zero_and_unknown_axis() {
    rejects(
        &[(
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"",
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = ‸[0.0, 0.0, 0.0]",
        )],
        "absorber[2].axis",
        &["must be finite and non-zero"],
    );
    rejects(
        &[(
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"",
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = ‸\"X\"",
        )],
        "absorber[2].axis",
        &[
            "unknown axis \"X\"",
            "did you mean \"x\"?",
            "or a vector [x, y, z]",
        ],
    );
    rejects(
        &[(REAR, "name = \"bearing-rear\"\nkind = \"harmonic\"\nat = [0.0, 0.0, -0.3]\ndirection = ‸[0.0, 0.0, 0.0]\namplitude = 7.524")],
        "force[2].direction",
        &["non-zero"],
    );
    rejects(
        &[(
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"",
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = ‸3",
        )],
        "axis",
        &["an axis name (\"x\", \"y\" or \"z\") or a vector [x, y, z]"],
    );
}

// ---- names --------------------------------------------------------------------------------

#[test]
fn duplicate_absorber_names() {
    rejects(
        &[("name = \"A2\"", "name = ‸\"A1\"")],
        "absorber[2].name",
        &[
            "\"A1\" is already used by absorber[1]",
            "names must be unique",
        ],
    );
}

#[test]
fn duplicate_force_names() {
    rejects(
        &[("name = \"bearing-rear\"", "name = ‸\"bearing-front\"")],
        "force[2].name",
        &["\"bearing-front\" is already used by force[1]", "unique"],
    );
}

#[test]
fn duplicate_observe_names() {
    rejects(
        &[(
            "name = \"paw3\"\nat = [-0.25, 0.2, -0.35]\n\n[response]",
            "name = ‸\"paw1\"\nat = [-0.25, 0.2, -0.35]\n\n[response]",
        )],
        "observe[2].name",
        &["\"paw1\" is already used by observe[1]"],
    );
}

#[test]
fn duplicate_support_names() {
    rejects(
        &[("name = \"paw2\"", "name = ‸\"paw1\"")],
        "support[2].name",
        &["\"paw1\" is already used by support[1]"],
    );
}

#[test]
fn invalid_names() {
    rejects(
        &[("name = \"A2\"", "name = ‸\"A 2\"")],
        "absorber[2].name",
        &["without spaces, '.' or '/'"],
    );
}
