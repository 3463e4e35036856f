//! `check`'s descriptions of the case in words: the stiffness form of a datasheet, a
//! foundation motion, the speed programme, a row of three numbers.

use rheodyn::model::{Rotor, StiffnessForm};
use rheodyn::output::number::sig;

pub(super) fn row3<'a>(v: impl Iterator<Item = &'a f64>) -> String {
    v.map(|x| sig(*x, 6)).collect::<Vec<_>>().join(" ")
}

pub(super) fn describe_form(f: StiffnessForm) -> String {
    match f {
        StiffnessForm::Instantaneous => "stiffness (instantaneous c0)".into(),
        StiffnessForm::Static => "static_stiffness (relaxed, c0 (1 − ∫R))".into(),
        StiffnessForm::Dynamic { hz } => {
            format!("dynamic_stiffness at {} Hz (|c0 [1 − F]|)", sig(hz, 6))
        }
    }
}

/// A `[[base]]` entry in words: `shock: half-sine 294.2 m/s² for 0.011 s from 0.05 s along z
/// under every support`.
pub(super) fn describe_base(case: &rheodyn::model::Case, b: &rheodyn::model::BaseMotion) -> String {
    use rheodyn::model::base_signal::PulseShape;
    use rheodyn::model::{BaseSignal, HarmonicRate, BODY_DOFS};
    let units = if b.dof >= 3 { "rad/s²" } else { "m/s²" };
    let what = match &b.signal {
        BaseSignal::Harmonic {
            accel_m_s2,
            rate,
            phase_rad,
        } => format!(
            "harmonic {} {units} at {}, phase {}°",
            sig(*accel_m_s2, 6),
            match rate {
                HarmonicRate::Order(k) => format!("rotor order {k}"),
                HarmonicRate::Hz(f) => format!("{} Hz", sig(*f, 6)),
            },
            sig(phase_rad.to_degrees(), 6)
        ),
        BaseSignal::Pulse(p) => format!(
            "{} {} {units} for {} s from {} s (velocity change {} {})",
            match p.shape {
                PulseShape::HalfSine => "half-sine".to_string(),
                PulseShape::Sawtooth => "terminal-peak sawtooth".to_string(),
                PulseShape::Trapezoid { rise_s } =>
                    format!("trapezoid (rise {} s)", sig(rise_s, 4)),
            },
            sig(p.peak_m_s2, 6),
            sig(p.duration_s, 6),
            sig(p.start_s, 6),
            sig(p.velocity_change(), 6),
            if b.dof >= 3 { "rad/s" } else { "m/s" }
        ),
        BaseSignal::Record(r) => format!(
            "record {} column {} ({} samples every {} s to {} s, drift {:?})",
            r.path().display(),
            r.column(),
            r.samples().len(),
            sig(r.interval_s(), 6),
            sig(r.end_s(), 6),
            r.drift()
        ),
    };
    let under = match &b.supports {
        None => "under every support".to_string(),
        Some(s) => format!(
            "under {}",
            s.iter()
                .map(|&i| case.supports()[i].name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    format!("{}: {what} along {} {under}", b.name, BODY_DOFS[b.dof])
}

/// The speed programme in words: `constant 50 Hz`, `run-up 0 → 51.25 Hz in 30 s, then held`,
/// `profile of 3 points, 0 s 0 Hz → 20 s 50 Hz → 40 s 0 Hz, then held; speeds 0..50 Hz`, or
/// what to give without one.
pub(super) fn describe_rotor(rotor: Option<&Rotor>) -> String {
    match rotor {
        None => {
            "no [rotor] (simulate needs a speed programme or --speed HZ; the other commands do not)"
                .into()
        }
        Some(Rotor::Constant { speed_hz }) => format!("constant {} Hz", sig(*speed_hz, 6)),
        Some(Rotor::RunUp {
            from_hz,
            to_hz,
            duration_s,
        }) => format!(
            "{} {} → {} Hz in {} s, then held",
            if to_hz < from_hz {
                "run-down"
            } else {
                "run-up"
            },
            sig(*from_hz, 6),
            sig(*to_hz, 6),
            sig(*duration_s, 6)
        ),
        Some(r @ Rotor::Profile(p)) => {
            // every point of a short profile; the first and last four of a long one
            let pts: Vec<String> = p
                .points()
                .map(|(t, f)| format!("{} s {} Hz", sig(t, 6), sig(f, 6)))
                .collect();
            let shown = if pts.len() <= 8 {
                pts.join(" → ")
            } else {
                format!(
                    "{} → … ({} points) … → {}",
                    pts[..4].join(" → "),
                    pts.len() - 8,
                    pts[pts.len() - 4..].join(" → ")
                )
            };
            let (lo, hi) = r.speed_range();
            format!(
                "profile of {} points, {shown}, then held; speeds {}..{} Hz",
                p.len(),
                sig(lo, 6),
                sig(hi, 6)
            )
        }
    }
}
