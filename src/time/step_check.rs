//! Is the time step fine enough for the forcing and the modes? (issue 10, item 7)
//!
//! A uniform step h samples a harmonic of frequency f at `1/(f h)` steps per period. At or
//! above the Nyquist limit, `f h ≥ 1/2`, the forcing is aliased: the sampled load is that of a
//! lower frequency and the run computes the response to a different excitation — refused
//! ([`StepError::AboveNyquist`]). The forcing frequency is `order × speed`, over the whole
//! speed programme (its largest speed) and every load order of the model ([`Model::orders`]).
//!
//! Below that the trapezoidal (Newmark average acceleration) rule stays stable but its
//! frequency error grows as `δ ≈ (ω h)²/12`: about 0.8 % at 20 steps per period, 16× the
//! amplitude error at 5 steps. Fewer than [`MIN_STEPS_PER_PERIOD`] steps per period of the
//! forcing or of the highest elastic natural frequency of the model gives a warning naming
//! the mode (its dominant coordinate), the frequency and the steps per period.

use crate::model::{Model, Rotor};
use crate::settings::TimeStep;

/// Fewer steps per period than this draws a warning.
pub const MIN_STEPS_PER_PERIOD: f64 = 20.0;

/// A step that aliases the forcing.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    #[error("the forcing of order {order} at rotor speed {speed_hz} Hz is at {f_hz} Hz, at or above the Nyquist frequency 1/(2·dt) = {nyquist_hz} Hz of dt = {dt} s: the sampled load would be a different, aliased one; use dt < {max_dt:.4e} s (at least 20 steps per period: dt <= {good_dt:.4e} s)")]
    /// `order × speed × dt ≥ 1/2` (or the forcing frequency is not finite).
    AboveNyquist {
        /// The highest load order.
        order: u32,
        /// The largest rotor speed of the programme (Hz).
        speed_hz: f64,
        /// The forcing frequency `order × speed` (Hz).
        f_hz: f64,
        /// `1/(2·dt)` (Hz).
        nyquist_hz: f64,
        /// The step (s).
        dt: f64,
        /// The largest step below the Nyquist limit (s).
        max_dt: f64,
        /// The step of [`MIN_STEPS_PER_PERIOD`] steps per period (s).
        good_dt: f64,
    },
}

/// What the step resolves.
#[derive(Debug, Clone, PartialEq)]
pub struct StepCheck {
    /// Steps per period of the highest forcing frequency (∞ without loads or speed).
    pub forcing_steps_per_period: f64,
    /// Steps per period of the highest elastic natural frequency (∞ without stiffness).
    pub mode_steps_per_period: f64,
    /// One sentence per under-resolved frequency (empty when all have ≥ 20 steps).
    pub warnings: Vec<String>,
}

/// The largest rotor speed of a programme.
pub fn max_speed_hz(rotor: &Rotor) -> f64 {
    rotor.max_speed_hz()
}

/// Check step `dt` against the forcing of the model's load orders under `rotor` and the modes
/// of `model`.
pub fn check_step(model: &Model, rotor: &Rotor, dt: TimeStep) -> Result<StepCheck, StepError> {
    let dt = dt.get();
    let speed = max_speed_hz(rotor);
    let order = model.orders.iter().copied().max().unwrap_or(0);
    let f_force = order as f64 * speed;
    if f_force * dt >= 0.5 || !f_force.is_finite() {
        return Err(StepError::AboveNyquist {
            order,
            speed_hz: speed,
            f_hz: f_force,
            nyquist_hz: 0.5 / dt,
            dt,
            max_dt: 0.5 / f_force,
            good_dt: 1.0 / (MIN_STEPS_PER_PERIOD * f_force),
        });
    }
    let mut warnings = Vec::new();
    let forcing_steps_per_period = 1.0 / (f_force * dt);
    if forcing_steps_per_period < MIN_STEPS_PER_PERIOD {
        warnings.push(format!(
            "the forcing of order {order} at {speed} Hz ({f_force:.4} Hz) has {forcing_steps_per_period:.1} steps per period at dt = {dt} s (fewer than {MIN_STEPS_PER_PERIOD}): amplitudes are off by about {:.1} %; use dt <= {:.3e} s",
            100.0 * (2.0 * std::f64::consts::PI / forcing_steps_per_period).powi(2) / 12.0,
            1.0 / (MIN_STEPS_PER_PERIOD * f_force)
        ));
    }
    let (freqs, shapes) = model.elastic_modes();
    let top = freqs
        .iter()
        .enumerate()
        .filter(|(_, f)| f.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1));
    let mut mode_steps_per_period = f64::INFINITY;
    if let Some((j, &f)) = top.filter(|(_, f)| **f > 0.0) {
        mode_steps_per_period = 1.0 / (f * dt);
        if mode_steps_per_period < MIN_STEPS_PER_PERIOD {
            let col: Vec<f64> = shapes.column(j).iter().copied().collect();
            let dominant = &model.names[model.dominant_coordinate(&col)];
            warnings.push(format!(
                "the highest mode (mode {}, dominant {dominant}) at {f:.4} Hz has {mode_steps_per_period:.1} steps per period at dt = {dt} s (fewer than {MIN_STEPS_PER_PERIOD}): its motion is under-resolved; use dt <= {:.3e} s",
                j + 1,
                1.0 / (MIN_STEPS_PER_PERIOD * f)
            ));
        }
    }
    Ok(StepCheck {
        forcing_steps_per_period,
        mode_steps_per_period,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Case;

    fn paper() -> Model {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/paper_machine.toml");
        Model::build(&Case::load(std::path::Path::new(path)).unwrap()).unwrap()
    }

    fn step(dt: f64) -> TimeStep {
        TimeStep::new(dt).unwrap()
    }

    /// The paper machine with its loads at `orders`.
    fn with_orders(orders: &[u32]) -> Model {
        Model {
            orders: orders.to_vec(),
            ..paper()
        }
    }

    #[test]
    fn nyquist_is_refused_over_the_whole_programme() {
        let m = with_orders(&[1]);
        // run-up to 53 Hz: 53 · 0.01 = 0.53 ≥ 0.5 although the start (46 Hz) is below
        let r = Rotor::RunUp {
            from_hz: 46.0,
            to_hz: 53.0,
            duration_s: 30.0,
        };
        assert!(matches!(
            check_step(&m, &r, step(0.01)),
            Err(StepError::AboveNyquist { .. })
        ));
        // a profile whose fastest speed (53 Hz) is a middle point, not an end
        let p = crate::model::SpeedProfile::new(&[(0.0, 0.0), (10.0, 53.0), (20.0, 40.0)]);
        let p = Rotor::Profile(p.unwrap());
        assert!(check_step(&m, &p, step(0.01)).is_err());
        assert!(check_step(&m, &p, step(0.009)).is_ok());
        // order 2 doubles the forcing frequency
        let c = Rotor::Constant { speed_hz: 30.0 };
        assert!(check_step(&m, &c, step(0.01)).is_ok());
        assert!(check_step(&with_orders(&[1, 2]), &c, step(0.01)).is_err());
        // exactly at the limit is refused
        assert!(check_step(&m, &Rotor::Constant { speed_hz: 50.0 }, step(0.01)).is_err());
    }

    #[test]
    fn coarse_steps_warn_with_mode_frequency_and_steps() {
        let m = with_orders(&[1]);
        let (f, _) = m.elastic_modes();
        let fmax = f.iter().copied().fold(0.0, f64::max);
        let c = Rotor::Constant { speed_hz: 50.0 };
        let fine = check_step(&m, &c, step(1e-4)).unwrap();
        assert!(fine.warnings.is_empty(), "{:?}", fine.warnings);
        assert!((fine.forcing_steps_per_period - 200.0).abs() < 1e-9);
        // dt = 1/(10·fmax): 10 steps per period of the highest mode, 1/(50·dt) of the forcing
        let dt = 1.0 / (10.0 * fmax);
        let coarse = check_step(&m, &c, step(dt)).unwrap();
        assert!((coarse.mode_steps_per_period - 10.0).abs() < 1e-9);
        let w = coarse.warnings.join("\n");
        assert!(
            w.contains("highest mode") && w.contains("10.0 steps per period"),
            "{w}"
        );
        assert!(w.contains(&format!("{fmax:.4} Hz")), "{w}");
    }
}
