//! The case-file loader's validation rules (SPEC §1, §5): one test per rule, each checking that
//! the diagnostic names the file, the line and column of the offending text, the key, and says
//! what would be valid; then the valid variants that must load.
//!
//! Every invalid case is `cases/paper_machine.toml` with a small edit. In the replacement text a
//! `‸` marks where the error must be located; it is removed before parsing.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use rheodyn::catalogue::PAPER_MACHINE;
use rheodyn::model::{Case, Diagnostic, ForceKind, Model, Rotor, StageTuning};

const FILE: &str = "cases/paper_machine.toml";
const MARK: char = '‸';

/// The paper machine with `edits` applied (each `from` must occur exactly once), the marker
/// removed, and the (line, column) of the marker if there was one.
fn edited(edits: &[(&str, &str)]) -> (String, Option<(usize, usize)>) {
    let mut text = PAPER_MACHINE.to_string();
    for (from, to) in edits {
        assert_eq!(
            text.matches(from).count(),
            1,
            "edit anchor {from:?} must occur exactly once"
        );
        text = text.replacen(from, to, 1);
    }
    let loc = text.find(MARK).map(|o| {
        let before = &text[..o];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().unwrap().chars().count() + 1;
        (line, column)
    });
    (text.replace(MARK, ""), loc)
}

fn parse(text: &str) -> Result<Case, rheodyn::model::CaseError> {
    Case::parse(Path::new(FILE), text)
}

/// Apply `edits`, expect an error located at the marker with `key`, whose message contains
/// every fragment of `says`.
fn rejects(edits: &[(&str, &str)], key: &str, says: &[&str]) -> Diagnostic {
    let (text, loc) = edited(edits);
    let err = match parse(&text) {
        Ok(_) => panic!("the edited case must be rejected: {edits:?}"),
        Err(e) => e,
    };
    let d = err
        .diagnostic()
        .expect("a content error has a diagnostic")
        .clone();
    let shown = err.to_string();
    assert_eq!(d.file, Path::new(FILE), "{shown}");
    assert_eq!(d.key, key, "key of: {shown}");
    match loc {
        Some((line, column)) => {
            let l = d
                .location
                .clone()
                .unwrap_or_else(|| panic!("no location: {shown}"));
            assert_eq!((l.line, l.column), (line, column), "location of: {shown}");
            assert!(
                shown.starts_with(&format!("{FILE}:{line}:{column}: `{key}`: ")),
                "display: {shown}"
            );
        }
        None if key.is_empty() => assert!(shown.starts_with(&format!("{FILE}: ")), "{shown}"),
        None => assert!(shown.starts_with(&format!("{FILE}: `{key}`: ")), "{shown}"),
    }
    for s in says {
        assert!(
            d.message.contains(s),
            "message should contain {s:?}: {shown}"
        );
    }
    d
}

fn accepts(edits: &[(&str, &str)]) -> Case {
    let (text, _) = edited(edits);
    let case = parse(&text).unwrap_or_else(|e| panic!("must load: {e}"));
    let m = Model::build(&case);
    assert!(m
        .mass
        .iter()
        .chain(m.stiffness.iter())
        .all(|x| x.is_finite()));
    case
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    (a - b).norm() < 1e-12
}

// Anchors that occur once in the paper machine.
const BODY: &str = "mass = 350.0\ninertia = [26.0, 26.0, 14.6]";
const INERTIA: &str = "inertia = [26.0, 26.0, 14.6]";
const MOUNT: &str =
    "[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nA = 0.01\nalpha = 0.1\nbeta = 0.05";
const A2: &str =
    "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]\ntuned_hz = [50.0]";
const REAR: &str = "name = \"bearing-rear\"\nkind = \"harmonic\"\nat = [0.0, 0.0, -0.3]\ndirection = \"x\"\namplitude = 7.524";
const RUN_UP: &str = "run_up = { from_hz = 46.0, to_hz = 53.0, duration_s = 30.0 }";
const RESPONSE: &str = "from_hz = 5.0\nto_hz = 60.0\npoints = 2201";

#[test]
fn the_paper_machine_loads() {
    let c = accepts(&[]);
    assert_eq!(c.absorbers.len(), 4);
    assert_eq!(c.forces.len(), 2);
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
        "inertia",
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
        &[(&format!("[body]\n{BODY}\n"), "")],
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

// ---- forces -------------------------------------------------------------------------------

#[test]
fn unknown_force_kind() {
    rejects(
        &[(REAR, "name = \"bearing-rear\"\nkind = ‸\"harmonik\"\nat = [0.0, 0.0, -0.3]\ndirection = \"x\"\namplitude = 7.524")],
        "force[2].kind",
        &["unknown force kind \"harmonik\"", "did you mean \"harmonic\"?", "\"unbalance\""],
    );
}

#[test]
fn harmonic_with_axis() {
    rejects(
        &[(REAR, &format!("{REAR}\naxis = ‸\"z\""))],
        "force[2].axis",
        &[
            "`axis` is not used by kind = \"harmonic\"",
            "`direction` and `amplitude`",
        ],
    );
}

#[test]
fn harmonic_without_direction_or_amplitude() {
    rejects(
        &[
            (
                "[[force]]\nname = \"bearing-rear\"",
                "‸[[force]]\nname = \"bearing-rear\"",
            ),
            ("direction = \"x\"\namplitude = 7.524", "amplitude = 7.524"),
        ],
        "force[2].direction",
        &["missing", "\"x\", \"y\", \"z\" or a vector"],
    );
    rejects(
        &[(REAR, "name = \"bearing-rear\"\nkind = \"harmonic\"\nat = [0.0, 0.0, -0.3]\ndirection = \"x\"\namplitude = ‸-1.0")],
        "force[2].amplitude",
        &["finite and >= 0 N"],
    );
}

const UNBALANCE: &str =
    "name = \"bearing-rear\"\nkind = \"unbalance\"\nat = [0.0, 0.0, -0.3]\naxis = \"z\"";

#[test]
fn unbalance_without_mass_radius() {
    rejects(
        &[
            (
                "[[force]]\nname = \"bearing-rear\"",
                "‸[[force]]\nname = \"bearing-rear\"",
            ),
            (REAR, UNBALANCE),
        ],
        "force[2].mass_radius",
        &["missing", "mass × radius in kg·m"],
    );
    rejects(
        &[(
            REAR,
            &format!("{UNBALANCE}\nmass_radius = 1e-4\namplitude = ‸7.5"),
        )],
        "force[2].amplitude",
        &[
            "not used by kind = \"unbalance\"",
            "`axis`, `mass_radius` and optionally `reference`",
        ],
    );
}

#[test]
fn reference_parallel_to_the_unbalance_axis() {
    rejects(
        &[(
            REAR,
            &format!("{UNBALANCE}\nmass_radius = 1e-4\nreference = ‸[0.0, 0.0, -2.0]"),
        )],
        "force[2].reference",
        &["parallel to the rotor axis", "component normal to the axis"],
    );
    rejects(
        &[(
            REAR,
            &format!("{UNBALANCE}\nmass_radius = 1e-4\nreference = ‸\"z\""),
        )],
        "force[2].reference",
        &["parallel"],
    );
}

#[test]
fn order_and_phase_ranges() {
    rejects(
        &[(REAR, &format!("{REAR}\norder = ‸0"))],
        "force[2].order",
        &["whole number from 1 to 1000"],
    );
    rejects(
        &[(REAR, &format!("{REAR}\nphase_deg = ‸inf"))],
        "force[2].phase_deg",
        &["finite"],
    );
}

// ---- rotor, response, time, levels --------------------------------------------------------

#[test]
fn rotor_with_both_speed_and_run_up() {
    rejects(
        &[(
            RUN_UP,
            "speed_hz = 50.0\nrun_up = ‸{ from_hz = 46.0, to_hz = 53.0, duration_s = 30.0 }",
        )],
        "rotor.run_up",
        &["either `speed_hz` or `run_up`, not both"],
    );
}

#[test]
fn rotor_with_neither_speed_nor_run_up() {
    rejects(
        &[
            (
                "[rotor]\n# run-up through the converter's operating band 48-51.25 Hz\n",
                "‸[rotor]\n",
            ),
            (RUN_UP, ""),
        ],
        "rotor",
        &["give `speed_hz = ..` or `run_up = { from_hz = .., to_hz = .., duration_s = .. }`"],
    );
    // forces but no [rotor] at all
    rejects(
        &[
            (
                "[rotor]\n# run-up through the converter's operating band 48-51.25 Hz\n",
                "",
            ),
            (RUN_UP, ""),
        ],
        "rotor",
        &["no [rotor] table", "`speed_hz`"],
    );
}

#[test]
fn rotor_speeds_must_be_positive() {
    rejects(
        &[(RUN_UP, "speed_hz = ‸0.0")],
        "rotor.speed_hz",
        &["finite number > 0"],
    );
    rejects(
        &[(
            RUN_UP,
            "run_up = { from_hz = 46.0, to_hz = 53.0, duration_s = ‸-30.0 }",
        )],
        "rotor.run_up.duration_s",
        &["finite number > 0"],
    );
}

#[test]
fn response_to_below_from() {
    rejects(
        &[(RESPONSE, "from_hz = 5.0\nto_hz = ‸4.0\npoints = 2201")],
        "response.to_hz",
        &["to_hz = 4 must be >= from_hz = 5"],
    );
    // only from_hz given, above the default to_hz = 100: located at from_hz
    rejects(
        &[(RESPONSE, "from_hz = ‸500.0")],
        "response.to_hz",
        &["to_hz = 100 must be >= from_hz = 500"],
    );
}

#[test]
fn response_points_zero() {
    rejects(
        &[(RESPONSE, "from_hz = 5.0\nto_hz = 60.0\npoints = ‸0")],
        "response.points",
        &["whole number from 1 to 10000000, got 0"],
    );
}

#[test]
fn unknown_history_and_time_ranges() {
    rejects(
        &[("history = \"fast\"", "history = ‸\"fats\"")],
        "time.history",
        &[
            "unknown history \"fats\"",
            "did you mean \"fast\"?",
            "\"direct\"",
        ],
    );
    rejects(
        &[("dt = 1e-4", "dt = ‸0.0")],
        "time.dt",
        &["finite number > 0"],
    );
    rejects(
        &[("every = 10", "every = ‸0")],
        "time.every",
        &["whole number >= 1"],
    );
    rejects(
        &[("every = 10", "tolerance = ‸1.5")],
        "time.tolerance",
        &["1e-15 < tolerance < 0.1"],
    );
}

#[test]
fn unknown_amplitude_in_levels() {
    rejects(
        &[("amplitude = \"peak\"", "amplitude = ‸\"Peak\"")],
        "levels.amplitude",
        &[
            "unknown amplitude \"Peak\"",
            "did you mean \"peak\"?",
            "\"rms\"",
        ],
    );
    rejects(
        &[("reference_accel = 2.8e-4", "reference_accel = ‸-2.8e-4")],
        "levels.reference_accel",
        &["finite number > 0"],
    );
}

// ---- wrong types --------------------------------------------------------------------------

#[test]
fn string_where_a_number_is_expected() {
    rejects(
        &[("mass = 350.0", "mass = ‸\"350\"")],
        "mass",
        &["invalid type: string \"350\"", "expected a number"],
    );
    rejects(
        &[(
            RUN_UP,
            "run_up = { from_hz = ‸\"46\", to_hz = 53.0, duration_s = 30.0 }",
        )],
        "from_hz",
        &["expected a number"],
    );
    rejects(&[("A = 0.01", "A = ‸true")], "A", &["expected a number"]);
    rejects(
        &[(
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]",
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [‸\"9\"]",
        )],
        "mass",
        &["expected a number"],
    );
}

#[test]
fn float_where_a_whole_number_is_expected() {
    rejects(
        &[("points = 2201", "points = ‸2201.5")],
        "points",
        &["expected a whole number (integer)"],
    );
}

#[test]
fn number_where_a_string_or_array_is_expected() {
    rejects(
        &[("history = \"fast\"", "history = ‸1")],
        "history",
        &["expected a string"],
    );
    rejects(
        &[(
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]",
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = ‸9.0",
        )],
        "mass",
        &["expected an array"],
    );
}

#[test]
fn toml_syntax_errors_are_located() {
    rejects(
        &[("mass = 350.0", "mass = 350.0\n‸mass = 3.0")],
        "mass",
        &["duplicate key `mass`"],
    );
    let (text, _) = edited(&[("points = 2201", "points = 2201 2202")]);
    let e = parse(&text).unwrap_err();
    let d = e.diagnostic().unwrap();
    assert_eq!(d.location.as_ref().unwrap().line, 111, "{e}");
    assert!(e.to_string().starts_with(&format!("{FILE}:111:")), "{e}");
}

// ---- valid variants -----------------------------------------------------------------------

#[test]
fn full_inertia_matrix_loads() {
    let c = accepts(&[(
        INERTIA,
        "inertia = [[26.0, 0.5, -0.2], [0.5, 26.0, 0.1], [-0.2, 0.1, 14.6]]",
    )]);
    let j = Matrix3::new(26.0, 0.5, -0.2, 0.5, 26.0, 0.1, -0.2, 0.1, 14.6);
    assert_eq!(c.body.inertia, j);
    let p = accepts(&[]);
    assert_eq!(
        p.body.inertia,
        Matrix3::from_diagonal(&Vector3::new(26.0, 26.0, 14.6))
    );
}

#[test]
fn centre_of_mass_and_reduced_dofs_load() {
    let c = accepts(&[(INERTIA, "inertia = [26.0, 26.0, 14.6]\ncentre_of_mass = [0.1, 0.0, -0.02]\ndofs = [\"rz\", \"x\", \"ry\"]")]);
    assert_eq!(c.body.centre_of_mass, Vector3::new(0.1, 0.0, -0.02));
    assert_eq!(c.body.dofs, vec![0, 4, 5]);
}

#[test]
fn axis_vectors_are_normalised() {
    let c = accepts(&[(
        "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"",
        "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = [3.0, 0.0, -4.0]",
    )]);
    assert!(close(&c.absorbers[1].axis, &Vector3::new(0.6, 0.0, -0.8)));
    assert!(close(&c.absorbers[0].axis, &Vector3::x()));
    let c = accepts(&[(REAR, "name = \"bearing-rear\"\nkind = \"harmonic\"\nat = [0.0, 0.0, -0.3]\ndirection = [0.0, 2.0, 0.0]\namplitude = 7.524")]);
    match &c.forces[1].kind {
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
    let s = &c.absorbers[1].stages;
    assert_eq!(s.len(), 2);
    assert_eq!((s[0].mass, s[1].mass), (4.5, 3.0));
    assert_eq!((s[0].damping, s[1].damping), (1.0, 2.0));
    assert_eq!(s[0].tuning, StageTuning::TunedHz(48.0));
    assert_eq!(s[1].tuning, StageTuning::TunedHz(52.0));
    assert!(s[0].stiffness > 0.0 && s[1].stiffness > 0.0);
    assert!((c.stage_tuned_hz(&c.absorbers[1], &s[1]) - 52.0).abs() < 1e-9);
    // 6 body coordinates + 1 + 2 + 1 + 1 absorber masses
    assert_eq!(Model::build(&c).dim(), 11);

    let c = accepts(&[(A2, "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [4.5, 3.0]\nstiffness = [4e5, 3e5]")]);
    let s = &c.absorbers[1].stages;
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
    match &c.forces[1].kind {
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
    let f = &c.forces[1];
    assert_eq!(f.order, 2);
    assert!((f.phase_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert_eq!(c.forces[0].order, 1);
    assert_eq!(c.forces[0].phase_rad, 0.0);
    assert_eq!(c.orders(), vec![1, 2]);
}

#[test]
fn run_up_and_constant_speed_load() {
    let c = accepts(&[]);
    assert_eq!(
        c.rotor,
        Rotor::RunUp {
            from_hz: 46.0,
            to_hz: 53.0,
            duration_s: 30.0
        }
    );
    assert_eq!(c.speed_hz(), 53.0);
    let c = accepts(&[(RUN_UP, "speed_hz = 49.5")]);
    assert_eq!(c.rotor, Rotor::Constant { speed_hz: 49.5 });
    // a run-up down is allowed (from > to)
    let c = accepts(&[(
        RUN_UP,
        "run_up = { from_hz = 53.0, to_hz = 46.0, duration_s = 10.0 }",
    )]);
    assert!(matches!(c.rotor, Rotor::RunUp { from_hz, .. } if from_hz == 53.0));
}

#[test]
fn levels_rms_and_peak_load() {
    let c = accepts(&[]);
    assert!(c.levels.peak);
    assert_eq!(c.levels.reference_accel, 2.8e-4);
    let c = accepts(&[("amplitude = \"peak\"", "amplitude = \"rms\"")]);
    assert!(!c.levels.peak);
    let c = accepts(&[(
        "[levels]\nreference_accel = 2.8e-4\namplitude = \"peak\"\n",
        "",
    )]);
    assert!(!c.levels.peak);
    assert_eq!(c.levels.reference_accel, 1e-6);
}

#[test]
fn response_and_time_settings_load() {
    let c = accepts(&[]);
    assert_eq!(
        (c.response.from_hz, c.response.to_hz, c.response.points),
        (5.0, 60.0, 2201)
    );
    assert_eq!((c.time.dt, c.time.duration, c.time.every), (1e-4, 40.0, 10));
    let c = accepts(&[(RESPONSE, "from_hz = 50.0\nto_hz = 50.0\npoints = 1")]);
    assert_eq!(c.response.frequencies(), vec![50.0]);
}

// ---- found by tests/case_fuzz.rs ---------------------------------------------------------

#[test]
fn values_that_overflow_together_are_rejected() {
    // each value is finite, but the point enters the mass matrix squared
    rejects(
        &[(
            "name = \"A2\"\nat = [-0.25, -0.2, 0.35]",
            "name = \"A2\"\nat = [-1e308, -0.2, 0.35]",
        )],
        "",
        &["the assembled mass matrix overflows", "check the units"],
    );
    rejects(
        &[(A2, "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = \"x\"\nmass = [9.0]\ntuned_hz = [1e200]")],
        "",
        &["the assembled stiffness matrix overflows"],
    );
}

#[test]
fn a_file_cut_short_says_what_is_expected() {
    let text = &PAPER_MACHINE[..PAPER_MACHINE.find("at = [0.0, 0.0, -0.3]").unwrap() + 4];
    let e = parse(text).unwrap_err();
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("{FILE}:93:5: `at`: ")),
        "{shown}"
    );
    assert!(
        shown.contains("incomplete TOML") && shown.contains("a value after `=`"),
        "{shown}"
    );
}
