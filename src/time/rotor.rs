//! The loads that follow the rotor phase (SPEC §1).
//!
//! `Φ(t) = 2π ∫₀ᵗ f_rot dt` of the speed programme, integrated exactly per segment (constant,
//! run-up, piecewise-linear profile: [`crate::model::Rotor`]); one look-up per step gives
//! both speed and phase.
//! Loads: harmonic `F sin(kΦ + ν)·v`; unbalance `U Ω² [cos(kΦ+ν) v1 + sin(kΦ+ν) v2]` with
//! `Ω = 2π k f_rot(t)`.

use std::f64::consts::PI;

use crate::model::{LoadShape, Model, Rotor};

/// Rotor speed (Hz) at time t ([`Rotor::at`]).
pub fn speed_hz(rotor: &Rotor, t: f64) -> f64 {
    rotor.speed_hz(t)
}

/// Rotor phase Φ(t) (rad), exact ([`Rotor::at`]).
pub fn phase(rotor: &Rotor, t: f64) -> f64 {
    rotor.phase(t)
}

/// The load shape vectors `V_i`, in the order of [`load_coefficients`]: one per harmonic
/// load, two (`v1`, `v2`) per unbalance.
pub fn load_vectors(model: &Model) -> Vec<&nalgebra::DVector<f64>> {
    let mut v = Vec::new();
    for l in &model.loads {
        match &l.shape {
            LoadShape::Harmonic { vector, .. } => v.push(vector),
            LoadShape::Unbalance { v1, v2, .. } => {
                v.push(v1);
                v.push(v2);
            }
        }
    }
    v
}

/// The coefficients `c_i(t)` with `f(t) = Σ_i c_i V_i` ([`load_vectors`]), written into `out`.
pub fn load_coefficients(model: &Model, rotor: &Rotor, t: f64, out: &mut [f64]) {
    let (f, phi) = rotor.at(t);
    let mut i = 0;
    for l in &model.loads {
        let arg = l.order as f64 * phi + l.phase_rad;
        match &l.shape {
            LoadShape::Harmonic { amplitude, .. } => {
                out[i] = amplitude * arg.sin();
                i += 1;
            }
            LoadShape::Unbalance { mass_radius, .. } => {
                let w = 2.0 * PI * l.order as f64 * f;
                let u = mass_radius * w * w;
                let (sn, cs) = arg.sin_cos();
                out[i] = u * cs;
                out[i + 1] = u * sn;
                i += 2;
            }
        }
    }
}

/// `f(t) = Σ_i c_i(t) V_i` of all loads (every order), written into `out`.
pub fn loads_into(model: &Model, rotor: &Rotor, t: f64, out: &mut [f64]) {
    let vectors = load_vectors(model);
    let mut c = vec![0.0; vectors.len()];
    load_coefficients(model, rotor, t, &mut c);
    out.iter_mut().for_each(|x| *x = 0.0);
    for (ci, v) in c.iter().zip(vectors) {
        for (o, x) in out.iter_mut().zip(v.iter()) {
            *o += ci * x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_up_phase_is_the_integral_of_the_speed() {
        let r = Rotor::RunUp {
            from_hz: 46.0,
            to_hz: 53.0,
            duration_s: 30.0,
        };
        // closed form at the end of the ramp: 2π (46·30 + 7·30/2) = 2π·1485
        assert!((phase(&r, 30.0) - 2.0 * PI * 1485.0).abs() < 1e-9);
        assert!((phase(&r, 40.0) - 2.0 * PI * (1485.0 + 530.0)).abs() < 1e-9);
        // derivative of the phase is 2π f(t) (central difference, away from the kink)
        for &t in &[0.5, 7.3, 29.0, 35.0] {
            let h = 1e-5;
            let d = (phase(&r, t + h) - phase(&r, t - h)) / (2.0 * h);
            assert!(
                (d - 2.0 * PI * speed_hz(&r, t)).abs() < 1e-5,
                "t = {t}: Φ' = {d}"
            );
        }
        // composite Simpson of 2π f(t) on [0, 12] equals the closed form (f is linear: exact)
        let n = 1000;
        let h = 12.0 / n as f64;
        let mut s = 0.0;
        for i in 0..=n {
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            s += w * 2.0 * PI * speed_hz(&r, i as f64 * h);
        }
        assert!((s * h / 3.0 - phase(&r, 12.0)).abs() < 1e-9 * phase(&r, 12.0));
    }
}
