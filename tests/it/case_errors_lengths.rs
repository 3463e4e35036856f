//! The case-file loader, part 4 (issue 22, items 12 and 13): every fixed-length array key
//! refuses a wrong length — longer as well as shorter, serde's `[f64; 3]` used to keep the
//! first three values of `stiffness = [1e5, 0, 0, 1]` and drop the rest — naming the file,
//! line:column, the key, the expected length and the given one; and names (which become CSV
//! headers, HDF5 groups and file names) refuse control characters and every other character
//! outside the documented set.

use crate::common;

use common::case_edits::*;

/// The array `‸[..]` of `n` values written in place of `from` (which must occur once).
fn values(n: usize) -> String {
    let v: Vec<String> = (0..n).map(|i| format!("{}.5", i + 1)).collect();
    format!("[{}]", v.join(", "))
}

/// Every fixed-length key of the schema: (anchor, replacement with `{}` for the array, key,
/// expected length). The anchors are unique in the paper machine.
fn fixed_keys() -> Vec<(&'static str, &'static str, &'static str, usize)> {
    vec![
        (INERTIA, "inertia = ‸{}", "body.inertia", 3),
        (
            INERTIA,
            "inertia = [26.0, 26.0, 14.6]\ncentre_of_mass = ‸{}",
            "body.centre_of_mass",
            3,
        ),
        (
            "name = \"paw1\"\nat = [-0.25, 0.2, 0.35]\nstiffness",
            "name = \"paw1\"\nat = ‸{}\nstiffness",
            "support[1].at",
            3,
        ),
        (
            "name = \"paw2\"\nat = [-0.25, -0.2, 0.35]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]",
            "name = \"paw2\"\nat = [-0.25, -0.2, 0.35]\nstiffness = ‸{}",
            "support[2].stiffness",
            3,
        ),
        (
            "name = \"paw2\"\nat = [-0.25, -0.2, 0.35]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]",
            "name = \"paw2\"\nat = [-0.25, -0.2, 0.35]\nstatic_stiffness = ‸{}",
            "support[2].static_stiffness",
            3,
        ),
        (
            "name = \"paw2\"\nat = [-0.25, -0.2, 0.35]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]",
            "name = \"paw2\"\nat = [-0.25, -0.2, 0.35]\ndynamic_stiffness = { hz = 50.0, value = ‸{} }",
            "support[2].dynamic_stiffness.value",
            3,
        ),
        (
            "name = \"paw3\"\nat = [-0.25, 0.2, -0.35]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]",
            "name = \"paw3\"\nat = [-0.25, 0.2, -0.35]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]\ndamping = ‸{}",
            "support[3].damping",
            3,
        ),
        (
            "[[absorber]]\nname = \"A1\"",
            "[[torsion]]\nstiffness = ‸{}\n\n[[absorber]]\nname = \"A1\"",
            "torsion[1].stiffness",
            3,
        ),
        (
            "[[absorber]]\nname = \"A1\"",
            "[[torsion]]\nstiffness = [1.0, 1.0, 1.0]\ndamping = ‸{}\n\n[[absorber]]\nname = \"A1\"",
            "torsion[1].damping",
            3,
        ),
        (A2, "name = \"A2\"\nat = ‸{}\naxis = \"x\"\nmass = [9.0]\ntuned_hz = [50.0]", "absorber[2].at", 3),
        (A2, "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = ‸{}\nmass = [9.0]\ntuned_hz = [50.0]", "absorber[2].axis", 3),
        (REAR, "name = \"bearing-rear\"\nkind = \"harmonic\"\nat = ‸{}\ndirection = \"x\"\namplitude = 7.524", "force[2].at", 3),
        (REAR, "name = \"bearing-rear\"\nkind = \"harmonic\"\nat = [0.0, 0.0, -0.3]\ndirection = ‸{}\namplitude = 7.524", "force[2].direction", 3),
        (
            REAR,
            "name = \"bearing-rear\"\nkind = \"unbalance\"\nat = [0.0, 0.0, -0.3]\naxis = ‸{}\nmass_radius = 1e-4",
            "force[2].axis",
            3,
        ),
        (
            REAR,
            "name = \"bearing-rear\"\nkind = \"unbalance\"\nat = [0.0, 0.0, -0.3]\naxis = \"z\"\nmass_radius = 1e-4\nreference = ‸{}",
            "force[2].reference",
            3,
        ),
        (
            "name = \"paw3\"\nat = [-0.25, 0.2, -0.35]\n\n[response]",
            "name = \"paw3\"\nat = ‸{}\n\n[response]",
            "observe[2].at",
            3,
        ),
        (
            "band_hz = [48.0, 51.25]",
            "band_hz = ‸{}",
            "evaluation.band_hz",
            2,
        ),
        (
            "band_hz = [48.0, 51.25]",
            "band_hz = [48.0, 51.25]\nzones_mm_s = ‸{}",
            "evaluation.zones_mm_s",
            3,
        ),
        (
            "band_hz = [48.0, 51.25]",
            "band_hz = [48.0, 51.25]\noverall_range_hz = ‸{}",
            "evaluation.overall_range_hz",
            2,
        ),
    ]
}

#[test]
fn every_fixed_length_key_refuses_one_more_value() {
    // item 12: `stiffness = [1e5, 0, 0, 1]` used to load as [1e5, 0, 0]
    for (from, to, key, n) in fixed_keys() {
        let to = to.replace("{}", &values(n + 1));
        let says = if key.starts_with("evaluation.") {
            // the evaluation's pairs and triples keep their rule's message, with the count
            format!("got {} values", n + 1)
        } else {
            format!("expected exactly {n} values")
        };
        rejects(&[(from, &to)], key, &[&says, &format!("got {}", n + 1)]);
    }
}

#[test]
fn every_fixed_length_key_refuses_one_value_fewer() {
    for (from, to, key, n) in fixed_keys() {
        let to = to.replace("{}", &values(n - 1));
        let says = if key.starts_with("evaluation.") {
            format!("got {} value", n - 1)
        } else {
            format!("expected exactly {n} values")
        };
        rejects(&[(from, &to)], key, &[&says, &format!("got {}", n - 1)]);
    }
}

#[test]
fn the_right_lengths_still_load() {
    // the same edits with the right length are valid cases: the refusals above are about length
    let c = accepts(&[(
        "name = \"paw2\"\nat = [-0.25, -0.2, 0.35]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]",
        "name = \"paw2\"\nat = [-0.25, -0.2, 0.35]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]\ndamping = [1.0, 2.0, 3.0]",
    ), (
        A2,
        "name = \"A2\"\nat = [-0.25, -0.2, 0.35]\naxis = [2.0, 0.0, 0.0]\nmass = [9.0]\ntuned_hz = [50.0]",
    )]);
    assert_eq!(c.supports()[1].damping, [1.0, 2.0, 3.0]);
    assert_eq!(c.absorbers()[1].axis, nalgebra::Vector3::x());
}

#[test]
fn the_paper_s_stiffness_with_a_fourth_value_is_refused() {
    // the reproduction of the issue, verbatim
    rejects(
        &[(
            "name = \"paw1\"\nat = [-0.25, 0.2, 0.35]\nstiffness = [1.2951e6, 6.0e5, 6.0e5]",
            "name = \"paw1\"\nat = [-0.25, 0.2, 0.35]\nstiffness = ‸[1e5, 0, 0, 1]",
        )],
        "support[1].stiffness",
        &[
            "expected exactly 3 values",
            "got 4 values: [100000.0, 0.0, 0.0, 1.0]",
        ],
    );
}

#[test]
fn a_three_million_element_array_is_refused_with_a_short_message() {
    let huge = format!("[{}]", vec!["0.5"; 3_000_000].join(","));
    for (from, to, key) in [
        (
            "name = \"paw1\"\nat = [-0.25, 0.2, 0.35]\nstiffness",
            format!("name = \"paw1\"\nat = ‸{huge}\nstiffness"),
            "support[1].at",
        ),
        (
            INERTIA,
            format!("inertia = [26.0, 26.0, 14.6]\ncentre_of_mass = ‸{huge}"),
            "body.centre_of_mass",
        ),
    ] {
        let d = rejects(
            &[(from, &to)],
            key,
            &["expected exactly 3 values", "got 3000000", "2999994 more"],
        );
        assert!(d.message.len() < 400, "{}", d.message);
    }
}

#[test]
fn a_full_inertia_matrix_needs_three_rows_of_three() {
    rejects(
        &[(
            INERTIA,
            "inertia = ‸[[26.0, 0.0, 0.0], [0.0, 26.0, 0.0], [0.0, 0.0, 14.6, 1.0]]",
        )],
        "body.inertia",
        &["expected exactly 3 values", "row 3", "got 4"],
    );
    rejects(
        &[(
            INERTIA,
            "inertia = ‸[[26.0, 0.0, 0.0], [0.0, 26.0, 0.0], [0.0, 0.0, 14.6], [0.0, 0.0, 0.0]]",
        )],
        "body.inertia",
        &["expected exactly 3 rows", "got 4 rows"],
    );
    let c = accepts(&[(
        INERTIA,
        "inertia = [[26.0, 0.0, 0.0], [0.0, 26.0, 0.0], [0.0, 0.0, 14.6]]",
    )]);
    assert_eq!(c.body().inertia[(2, 2)], 14.6);
}

// ---- item 13: names ----------------------------------------------------------------------

#[test]
fn a_nul_or_other_control_character_in_a_name_is_refused_at_load() {
    // item 13: `name = "A\u00001"` passed `check` and failed `simulate` after it started
    for (escaped, code) in [
        ("\\u0000", "U+0000"),
        ("\\u0007", "U+0007"),
        ("\\u001b", "U+001B"),
        ("\\u007f", "U+007F"),
    ] {
        rejects(
            &[("name = \"A1\"", &format!("name = ‸\"A{escaped}1\""))],
            "absorber[1].name",
            &[code, "control character", "ASCII letter", "'_' or '-'"],
        );
    }
    for (from, key) in [
        ("name = \"paw2\"", "support[2].name"),
        (
            "name = \"paw3\"\nat = [-0.25, 0.2, -0.35]\n\n[response]",
            "observe[2].name",
        ),
        ("name = \"bearing-rear\"", "force[2].name"),
    ] {
        let to = from.replacen("name = \"", "name = ‸\"x\\u0000", 1);
        rejects(&[(from, &to)], key, &["U+0000"]);
    }
    // a torsion's name was not checked at all
    rejects(
        &[(
            "[[absorber]]\nname = \"A1\"",
            "[[torsion]]\nname = ‸\"t\\u00001\"\nstiffness = [1.0, 1.0, 1.0]\n\n[[absorber]]\nname = \"A1\"",
        )],
        "torsion[1].name",
        &["U+0000"],
    );
}

#[test]
fn names_outside_the_documented_characters_are_refused() {
    for bad in ["A,1", "A\\\"1", "A:1", "A;1", "A#1", "ä1", "A*1", "A\\\\1"] {
        rejects(
            &[("name = \"A1\"", &format!("name = ‸\"{bad}\""))],
            "absorber[1].name",
            &[
                "is not valid",
                "ASCII letter (A–Z, a–z), a digit (0–9), '_' or '-'",
            ],
        );
    }
    let long = "a".repeat(65);
    rejects(
        &[("name = \"A1\"", &format!("name = ‸\"{long}\""))],
        "absorber[1].name",
        &["65 characters", "1 to 64 characters"],
    );
    // what the documented set allows loads
    let c = accepts(&[(
        "name = \"A1\"",
        &format!("name = \"Stage_1-front{}\"", "a".repeat(40)),
    )]);
    assert!(c.absorbers()[0].name.starts_with("Stage_1-front"));
}

#[test]
fn a_control_character_in_the_title_or_a_material_name_is_refused() {
    rejects(
        &[("title = \"rotor", "title = ‸\"\\u0000rotor")],
        "title",
        &["U+0000", "control character"],
    );
    let (text, _) = edited(&[(MOUNT, "[materials.\"mo\\u0001unt\"]\nkernel = \"elastic\"\n[materials.mount]\nkernel = \"rzhanitsyn-koltunov\"\nA = 0.01\nalpha = 0.1\nbeta = 0.05")]);
    let e = parse(&text).expect_err("a control character in a material name is refused");
    let d = e.diagnostic().expect("a content error").clone();
    assert!(d.key.starts_with("materials.mo"), "{e}");
    assert!(
        d.message.contains("U+0001") && d.message.contains("control character"),
        "{e}"
    );
    assert!(d.location.is_some(), "{e}");
}
