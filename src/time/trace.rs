//! The trace of a run (SPEC §6): the channels of a written row, in order, and each channel as
//! a linear combination of the step's signals `[q; v; a; ∫R_1 y_1; …]`
//! ([`super::StepSignals`]): body coordinates, absorber masses, observed points
//! (`B(r) q`, `B(r) v`, `B(r) a`) and the derived quantities ([`super::DerivedQuantities`]),
//! all linear in the state and the memory integrals.

use super::arrow::Sparse;
use super::derived::DerivedQuantities;
use crate::channel::Channel;
use crate::model::{Coordinate, Model, BODY_DOFS};

/// The channels of a written row, in order (SPEC §6 layout).
pub(crate) fn channel_list(model: &Model, derived: Option<&DerivedQuantities>) -> Vec<Channel> {
    let ch = |path: String, units: &str, long: String| Channel::nested(path, units, long);
    let mut c = vec![
        ch("time".into(), "s", "time".into()),
        ch("rotor/speed_hz".into(), "Hz", "rotor speed".into()),
        ch("rotor/phase_rad".into(), "rad", "rotor phase".into()),
    ];
    for (kind, lin, ang) in [
        ("displacement", "m", "rad"),
        ("velocity", "m s-1", "rad s-1"),
        ("acceleration", "m s-2", "rad s-2"),
    ] {
        for (d, name) in BODY_DOFS.iter().enumerate() {
            c.push(ch(
                format!("body/{kind}/{name}"),
                if d < 3 { lin } else { ang },
                format!("body {kind} {name}"),
            ));
        }
    }
    for (i, coord) in model.coordinates.iter().enumerate() {
        if let Coordinate::AbsorberMass { .. } = coord {
            let (abs, k) = model.names[i]
                .rsplit_once('.')
                .expect("absorber coordinate names are <absorber>.<k>");
            c.push(ch(
                format!("absorbers/{abs}/{k}/displacement"),
                "m",
                format!("absorber {abs} mass {k} displacement along its axis"),
            ));
        }
    }
    for o in &model.observers {
        for (kind, units) in [
            ("displacement", "m"),
            ("velocity", "m s-1"),
            ("acceleration", "m s-2"),
        ] {
            for ax in ["x", "y", "z"] {
                c.push(ch(
                    format!("observe/{}/{kind}/{ax}", o.name),
                    units,
                    format!("point {} {kind} along {ax}", o.name),
                ));
            }
        }
    }
    let Some(d) = derived else {
        return c;
    };
    let split = |name: &str| -> (String, String) {
        let (a, b) = name
            .rsplit_once('.')
            .expect("element names are <support>.<axis> and <absorber>.<k>");
        (a.to_owned(), b.to_owned())
    };
    for name in &d.force_names {
        let (sup, ax) = split(name);
        c.push(ch(
            format!("supports/{sup}/force/{ax}"),
            "N",
            format!("force of support {sup} on the foundation along {ax}"),
        ));
    }
    for &a in &d.foundation_axes {
        let ax = BODY_DOFS[a];
        c.push(ch(
            format!("foundation/force/{ax}"),
            "N",
            format!("total force on the foundation along {ax}"),
        ));
    }
    for name in &d.stroke_names {
        let (abs, k) = split(name);
        c.push(ch(
            format!("absorbers/{abs}/{k}/stroke"),
            "m",
            format!("stroke of absorber {abs} stage {k} (s_k - s_k-1)"),
        ));
    }
    c
}

/// Per channel of [`channel_list`], its combination of the step's signals: `(index, coefficient)`;
/// empty for time, speed and phase.
pub(crate) fn trace_map(
    model: &Model,
    body_index: &[Option<usize>; 6],
    observed: &[[Sparse; 3]],
    derived: Option<&DerivedQuantities>,
) -> Vec<Vec<(usize, f64)>> {
    let n = model.dim();
    let mut map: Vec<Vec<(usize, f64)>> = vec![Vec::new(); 3];
    for k in 0..3 {
        for d in 0..6 {
            map.push(body_index[d].map_or_else(Vec::new, |i| vec![(k * n + i, 1.0)]));
        }
    }
    for (i, c) in model.coordinates.iter().enumerate() {
        if let Coordinate::AbsorberMass { .. } = c {
            map.push(vec![(i, 1.0)]);
        }
    }
    for o in observed {
        for k in 0..3 {
            for b in o {
                map.push(b.iter().map(|&(c, x)| (k * n + c, x)).collect());
            }
        }
    }
    if let Some(d) = derived {
        // the derived map acts on [q; v; integrals]: integrals sit after a in the basis
        for row in d.linear_rows() {
            map.push(
                row.into_iter()
                    .map(|(j, x)| (if j < 2 * n { j } else { j + n }, x))
                    .collect(),
            );
        }
    }
    map
}
