//! Conditioning of an assembled model, part of [`Model::build`]'s one check: values that are
//! each finite can still be meaningless together, or beyond what f64 arithmetic resolves. (The
//! physical admissibility of the inertia, the triangle inequality of its principal moments, is
//! a rule of the loader's body validation: it has a place in the file.)
//!
//! * **Magnitudes** ([`check`]): masses, stiffnesses, damping, loads and speeds must lie in
//!   the range of machines this model is for, with wide margins — masses 1e−6 … 1e9 kg,
//!   principal moments ≤ 1e12 kg·m², stiffnesses ≤ 1e14 N/m (N·m/rad), damping ≤ 1e12 N·s/m,
//!   force amplitudes ≤ 1e9 N, unbalances ≤ 1e4 kg·m, rotor speeds ≤ 1e5 Hz. Beyond them
//!   the integrator's effective stiffness `K + M/(βh²)` overflows (mass 1e300: blow-up at the
//!   first step) or a level is meaningless (force 1e300 N: 6052 dB).
//! * **Spread of natural frequencies**: for every coordinate i that carries stiffness, its
//!   own frequency `ω_i = √(K_ii / M_ii)` (a cheap, O(n), estimate of the range of the modes).
//!   If `max ω_i / min ω_i > 1e6`, the stiffness matrix spans more than 1e12 and `D(ω)` at the
//!   low frequencies has a condition number beyond 1e12: a frequency-domain solve keeps fewer
//!   than 4 digits (support stiffness 1e300 gave an all-zero response) and a time step that
//!   resolves the high mode costs 1e6 steps per low period. The message names the coordinate
//!   at each end and the key that makes it extreme.

use super::{Case, CaseError, Coordinate, ForceKind, Model, Rotor};

/// Largest accepted ratio of the coordinates' own natural frequencies.
const MAX_FREQUENCY_SPREAD: f64 = 1e6;

/// One magnitude of the case with its key and accepted range.
struct Magnitude {
    key: String,
    value: f64,
    min: f64,
    max: f64,
    what: &'static str,
}

fn magnitudes(case: &Case) -> Vec<Magnitude> {
    let mut v = Vec::new();
    let mut push = |key: String, value: f64, min: f64, max: f64, what: &'static str| {
        v.push(Magnitude {
            key,
            value,
            min,
            max,
            what,
        })
    };
    push(
        "body.mass".into(),
        case.body.mass,
        1e-6,
        1e9,
        "kg (a body mass)",
    );
    let eig = case.body.inertia.symmetric_eigen().eigenvalues;
    push(
        "body.inertia".into(),
        eig.max(),
        0.0,
        1e12,
        "kg·m² (a principal moment)",
    );
    // (key prefix, stiffness, damping, units) of every support and torsion set
    let springs = case
        .supports
        .iter()
        .enumerate()
        .map(|(i, s)| {
            (
                format!("support[{}]", i + 1),
                s.stiffness,
                s.damping,
                "N/m",
                "N·s/m",
            )
        })
        .chain(case.torsions.iter().enumerate().map(|(i, t)| {
            (
                format!("torsion[{}]", i + 1),
                t.stiffness,
                t.damping,
                "N·m/rad",
                "N·m·s/rad",
            )
        }));
    for (key, stiffness, damping, k_units, d_units) in springs {
        for k in stiffness {
            push(format!("{key}.stiffness"), k, 0.0, 1e14, k_units);
        }
        for d in damping {
            push(format!("{key}.damping"), d, 0.0, 1e12, d_units);
        }
    }
    for (i, a) in case.absorbers.iter().enumerate() {
        for s in &a.stages {
            push(format!("absorber[{}].mass", i + 1), s.mass, 1e-6, 1e9, "kg");
            push(
                format!("absorber[{}].stiffness", i + 1),
                s.stiffness,
                0.0,
                1e14,
                "N/m (given, or derived from tuned_hz)",
            );
            push(
                format!("absorber[{}].damping", i + 1),
                s.damping,
                0.0,
                1e12,
                "N·s/m",
            );
        }
    }
    for (i, f) in case.forces.iter().enumerate() {
        match f.kind {
            ForceKind::Harmonic { amplitude, .. } => push(
                format!("force[{}].amplitude", i + 1),
                amplitude.abs(),
                0.0,
                1e9,
                "N",
            ),
            ForceKind::Unbalance { mass_radius, .. } => push(
                format!("force[{}].mass_radius", i + 1),
                mass_radius.abs(),
                0.0,
                1e4,
                "kg·m",
            ),
        }
    }
    match &case.rotor {
        None => {}
        Some(Rotor::Constant { speed_hz }) => {
            push("rotor.speed_hz".into(), *speed_hz, 0.0, 1e5, "Hz");
        }
        Some(Rotor::RunUp { from_hz, to_hz, .. }) => {
            push("rotor.run_up.from_hz".into(), *from_hz, 0.0, 1e5, "Hz");
            push("rotor.run_up.to_hz".into(), *to_hz, 0.0, 1e5, "Hz");
        }
        Some(Rotor::Profile(p)) => {
            for (i, (_, hz)) in p.points().enumerate() {
                push(format!("rotor.profile[{}]", i + 1), hz, 0.0, 1e5, "Hz");
            }
        }
    }
    v
}

/// The key that sets coordinate `i`'s mass.
fn mass_key(model: &Model, i: usize) -> String {
    match model.coordinates[i] {
        Coordinate::Body(d) if d < 3 => "body.mass".into(),
        Coordinate::Body(_) => "body.inertia".into(),
        Coordinate::AbsorberMass { absorber, .. } => format!("absorber[{}].mass", absorber + 1),
    }
}

/// The key of the element contributing most stiffness to coordinate `i`.
fn stiffness_key(case: &Case, model: &Model, i: usize) -> String {
    let e = model
        .elements
        .iter()
        .max_by(|a, b| (a.stiffness * a.b[i] * a.b[i]).total_cmp(&(b.stiffness * b.b[i] * b.b[i])));
    let Some(e) = e else {
        return "support".into();
    };
    let owner = e.name.split('.').next().unwrap_or("");
    if let Some(k) = case.supports.iter().position(|s| s.name == owner) {
        return format!("support[{}].stiffness", k + 1);
    }
    if let Some(k) = case.absorbers.iter().position(|a| a.name == owner) {
        return format!("absorber[{}].stiffness (or tuned_hz)", k + 1);
    }
    if let Some(k) = case.torsions.iter().position(|t| t.name == owner) {
        return format!("torsion[{}].stiffness", k + 1);
    }
    e.name.clone()
}

/// Check the magnitudes and the spread of natural frequencies (module docs); the error names
/// the offending key.
pub(super) fn check(case: &Case, model: &Model) -> Result<(), CaseError> {
    let fail =
        |key: &str, msg: String| Err(CaseError::invalid(&case.path, &case.text, None, key, msg));
    for m in magnitudes(case) {
        if m.value > m.max || (m.value > 0.0 && m.value < m.min) {
            return fail(
                &m.key,
                format!(
                    "{:e} {} is outside the range this model is meant for ({}): such magnitudes overflow the computation or give meaningless levels; check the units (SI: kg, m, N/m, N, Hz)",
                    m.value,
                    m.what,
                    if m.min > 0.0 {
                        format!("{:e} to {:e}", m.min, m.max)
                    } else {
                        format!("at most {:e}", m.max)
                    }
                ),
            );
        }
    }
    let n = model.dim();
    let own: Vec<(usize, f64)> = (0..n)
        .filter(|&i| model.stiffness[(i, i)] > 0.0 && model.mass[(i, i)] > 0.0)
        .map(|i| (i, (model.stiffness[(i, i)] / model.mass[(i, i)]).sqrt()))
        .collect();
    let lo = own.iter().min_by(|a, b| a.1.total_cmp(&b.1));
    let hi = own.iter().max_by(|a, b| a.1.total_cmp(&b.1));
    if let (Some(&(il, wl)), Some(&(ih, wh))) = (lo, hi) {
        if wh > MAX_FREQUENCY_SPREAD * wl {
            // the end further from the geometric middle of the others is the odd one
            let mid = {
                let mut logs: Vec<f64> = own.iter().map(|x| x.1.ln()).collect();
                logs.sort_by(f64::total_cmp);
                logs[logs.len() / 2]
            };
            let key = if wh.ln() - mid >= mid - wl.ln() {
                stiffness_key(case, model, ih)
            } else {
                mass_key(model, il)
            };
            let name = |i: usize| model.names[i].clone();
            let hz = |w: f64| w / (2.0 * std::f64::consts::PI);
            return fail(
                &key,
                format!(
                    "the assembled model is ill-conditioned: the natural frequencies of its coordinates spread from {:.4e} Hz ({}) to {:.4e} Hz ({}), a ratio of {:.1e} above {:e}; no time step and no frequency-domain solve resolves both ends in f64; check this value and its units",
                    hz(wl), name(il), hz(wh), name(ih), wh / wl, MAX_FREQUENCY_SPREAD
                ),
            );
        }
    }
    Ok(())
}
