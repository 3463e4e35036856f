//! A run started on its own harmonic steady state (`validate`'s steady start).
//!
//! At a constant speed the loads of order `k` are `f(t) = Re(F_k e^{−iω_k t})`, sampled at
//! `t_n = n h`. The scheme is linear and shift-invariant, so it has an exact harmonic steady
//! state `q_n = Re(Q̂_k e^{−iθn})`, `θ = ω_k h`, and this is it:
//!
//! * Newmark's average-acceleration rule (the trapezoidal rule of `q̇ = v`, `v̇ = a`) gives
//!   `v = −iω̂ q`, `a = −ω̂² q` exactly, `ω̂ = (2/h) tan(θ/2)`;
//! * each material's memory integral is `S_m(θ) y` ([`crate::time::history::FastHistory::harmonic_symbol`]:
//!   the product-trapezoidal window and the exponential tails, as the run evaluates them);
//! * so the equilibrium `M a + C v + K q − Σ_m L_m I_m = f` of every step is
//!
//!   `D̂(ω) Q̂ = F`,  `D̂(ω) = K − iω̂ C − ω̂² M − Σ_m S_m(θ) L_m L_mᵀ`,
//!
//!   the frequency domain's `D(ω)` with the discrete scheme's inertia, damping and memory.
//!
//! The state is `q_0 = Σ_k Re Q̂_k`, `v_0`, `a_0` likewise, and every history as if it had
//! held `y_m = L_mᵀ q_m` for ever ([`crate::time::history::FastHistory::harmonic_state`]);
//! each finer level of the extrapolated scheme starts on its own. A run from this state stays
//! on the harmonic to round-off (`tests`: the SDOF on the three-term spring and the paper
//! machine). It is an initial condition only: the steady state a run tends to does not depend
//! on where it starts, so any error here is a transient that decays at the modes' rates.
//! `D̂` is solved densely (`O(n³)` once per order and level: seconds at 1000 absorbers).

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use super::{Integrator, State};
use crate::frequency::load_amplitudes;
use crate::model::Rotor;

/// Why a run cannot start on its harmonic steady state.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SteadyStartError {
    /// The speed changes: there is no harmonic steady state.
    #[error("a steady start needs a constant speed")]
    NotConstantSpeed,
    /// The direct history sums from `t = 0` only.
    #[error("a steady start needs the fast history (the direct history's sum starts at t = 0)")]
    DirectHistory,
    /// Foundation motions (`[[base]]`) are not built into the steady start.
    #[error("a steady start is not built for foundation motions ([[base]])")]
    Foundation,
    /// `D̂(ω)` is singular.
    #[error("the discrete dynamic stiffness is singular at {f_hz} Hz")]
    Singular {
        /// Frequency of the order (Hz).
        f_hz: f64,
    },
}

impl Integrator<'_> {
    /// The state of step 0 of a run that has been on its harmonic steady state for ever
    /// (module docs of `time::integrator::steady_start`).
    pub fn steady_state(&self) -> Result<State, SteadyStartError> {
        let Rotor::Constant { speed_hz } = self.rotor else {
            return Err(SteadyStartError::NotConstantSpeed);
        };
        if !self.model.bases().is_empty() {
            return Err(SteadyStartError::Foundation);
        }
        let model = self.model;
        let h = self.dt();
        let n = model.dim();
        let mut q = DVector::<f64>::zeros(n);
        let mut v = DVector::<f64>::zeros(n);
        let mut a = DVector::<f64>::zeros(n);
        let factors: Vec<DMatrix<Complex64>> = self
            .memories
            .iter()
            .map(|m| m.l.map(|x| Complex64::new(x, 0.0)))
            .collect();
        let mut harmonics: Vec<Vec<(f64, Vec<Complex64>)>> = vec![Vec::new(); self.memories.len()];
        for &k in &model.orders {
            let omega = 2.0 * PI * k as f64 * speed_hz;
            let theta = omega * h;
            let w = 2.0 / h * (0.5 * theta).tan();
            let iw = Complex64::new(0.0, w);
            let mut d = DMatrix::from_fn(n, n, |r, c| {
                Complex64::new(model.stiffness[(r, c)] - w * w * model.mass[(r, c)], 0.0)
                    - iw * model.damping[(r, c)]
            });
            // K_m = L_m L_mᵀ (to round-off: the factor is of K_m's rank), added as K_m: O(n²)
            for (m, hs) in self.memories.iter().zip(&model.hereditary) {
                let s = m
                    .history
                    .harmonic_symbol(theta)
                    .ok_or(SteadyStartError::DirectHistory)?;
                for c in 0..n {
                    for r in 0..n {
                        let k = hs.stiffness[(r, c)];
                        if k != 0.0 {
                            d[(r, c)] -= s * k;
                        }
                    }
                }
            }
            let f = load_amplitudes(model, omega, k);
            let singular = SteadyStartError::Singular {
                f_hz: k as f64 * speed_hz,
            };
            let qk = d.lu().solve(&f).ok_or(singular)?;
            if !qk.iter().all(|z| z.is_finite()) {
                return Err(singular);
            }
            for i in 0..n {
                q[i] += qk[i].re;
                v[i] += (-iw * qk[i]).re;
                a[i] += (-w * w * qk[i]).re;
            }
            for (hm, l) in harmonics.iter_mut().zip(&factors) {
                let y = l.transpose() * &qk;
                hm.push((theta, y.iter().copied().collect()));
            }
        }
        let histories = self
            .memories
            .iter()
            .zip(&harmonics)
            .map(|(m, hm)| {
                m.history
                    .harmonic_state(hm)
                    .ok_or(SteadyStartError::DirectHistory)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let finer = self
            .finer
            .iter()
            .map(|f| f.steady_state())
            .collect::<Result<Vec<_>, _>>()?;
        Ok(State {
            step: 0,
            t: 0.0,
            q,
            v,
            a,
            histories,
            finer,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frequency::FrequencyWorkspace;
    use crate::model::{Case, Model};
    use crate::settings::{HistoryMethod, Scheme, TimeSettings, TimeStep};

    fn model(name: &str) -> Model {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
        Model::build(&Case::load(&path).expect("case")).expect("model")
    }

    fn integrator(model: &Model, speed_hz: f64, h: f64, scheme: Scheme) -> Integrator<'_> {
        let settings = TimeSettings::new(
            TimeStep::new(h).expect("step"),
            2.0,
            HistoryMethod::default(),
            1,
        )
        .expect("settings")
        .with_scheme(scheme);
        Integrator::new(model, Rotor::Constant { speed_hz }, settings).expect("integrator")
    }

    /// One order: `Q̂ = q_0 + i v_0/ω̂` (`v = Re(−iω̂ Q̂) = ω̂ Im Q̂`).
    fn amplitude(s: &State, w_hat: f64) -> Vec<Complex64> {
        s.q.iter()
            .zip(s.v.iter())
            .map(|(&q, &v)| Complex64::new(q, v / w_hat))
            .collect()
    }

    /// The SDOF on the three-term spring, started on its steady state, stays on the harmonic
    /// `Re(Q̂ e^{−iθn})` that its first state defines, step after step, to round-off; the
    /// same model started from rest is far from it (so the comparison can fail).
    #[test]
    fn a_run_started_on_its_steady_state_stays_on_its_harmonic() {
        let m = model("cases/sdof_multi_term.toml");
        let (f, h) = (3.0, 1.0 / (3.0 * 32.0));
        let theta = 2.0 * PI * f * h;
        let w_hat = 2.0 / h * (0.5 * theta).tan();
        let mut integ = integrator(&m, f, h, Scheme::Newmark);
        let mut s = integ.steady_state().expect("steady start");
        let mut rest = integ.initial_state();
        let q = amplitude(&s, w_hat)[0];
        let (mut worst, mut rest_worst) = (0.0f64, 0.0f64);
        for n in 1..=500 {
            assert!(integ.step(&mut s) && integ.step(&mut rest));
            let expect = (q * Complex64::from_polar(1.0, -theta * n as f64)).re;
            worst = worst.max((s.q[0] - expect).abs() / q.norm());
            rest_worst = rest_worst.max((rest.q[0] - expect).abs() / q.norm());
        }
        assert!(worst < 1e-12, "steady start drifts by {worst:e}");
        assert!(rest_worst > 1e-2, "from rest: {rest_worst:e}");
    }

    /// The paper machine (four mounts, four absorbers, its two bearing forces of order 1 and
    /// a third force of order 2) and the extrapolated scheme's four levels: after whole rotor
    /// periods every level's coordinates, velocities and accelerations are back where they
    /// started, to round-off.
    #[test]
    fn every_level_of_the_paper_machine_comes_back_after_whole_periods() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/paper_machine.toml");
        let text = std::fs::read_to_string(&path).expect("the paper case");
        let second = "[[force]]\nname = \"second\"\nkind = \"harmonic\"\nat = [0.0, 0.1, 0.0]\n\
                      direction = \"y\"\namplitude = 5.0\norder = 2\n\n[rotor]";
        // viscous damping in the mounts too (D̂ has its −iω̂C)
        let text = text.replacen("[rotor]", second, 1).replace(
            "material = \"mount\"",
            "material = \"mount\"\ndamping = [400.0, 400.0, 400.0]",
        );
        let case = Case::parse(&path, &text).expect("case");
        let m = Model::build(&case).expect("model");
        assert_eq!(m.orders(), &[1, 2]);
        let f = 49.5;
        let h = 1.0 / (f * 40.0);
        let mut integ = integrator(&m, f, h, Scheme::Extrapolated);
        let s0 = integ.steady_state().expect("steady start");
        assert!(!s0.finer.is_empty());
        let mut s = s0.clone();
        for _ in 0..(7 * 40) {
            assert!(integ.step(&mut s));
        }
        for (a, b) in std::iter::once((&s0, &s)).chain(s0.finer.iter().zip(&s.finer)) {
            for (x, y) in [(&a.q, &b.q), (&a.v, &b.v), (&a.a, &b.a)] {
                let scale = x.amax();
                assert!(scale > 0.0);
                let err = (x - y).amax() / scale;
                assert!(err < 1e-10, "after 7 periods: {err:e} of {scale:e}");
            }
        }
    }

    /// The discrete steady state tends to the frequency domain's (kernel transforms in
    /// closed form, `D(ω)` with the exact inertia) at the scheme's order 2: the error falls by
    /// 4 per halving of the step.
    #[test]
    fn the_discrete_steady_state_tends_to_the_frequency_domain_at_order_two() {
        let m = model("cases/sdof_multi_term.toml");
        let f = 3.0;
        let exact = FrequencyWorkspace::new(&m)
            .solve(&m, f, 1)
            .expect("response")[0];
        let errors: Vec<f64> = [16.0, 32.0, 64.0]
            .iter()
            .map(|per| {
                let h = 1.0 / (f * per);
                let w_hat = 2.0 / h * (PI * f * h).tan();
                let integ = integrator(&m, f, h, Scheme::Newmark);
                let s = integ.steady_state().expect("steady start");
                (amplitude(&s, w_hat)[0] - exact).norm() / exact.norm()
            })
            .collect();
        for w in errors.windows(2) {
            let ratio = w[0] / w[1];
            assert!((3.6..4.4).contains(&ratio), "{errors:?}: ratio {ratio}");
        }
    }

    /// An undamped elastic SDOF driven exactly at the scheme's own resonance
    /// (`K = ω̂² M` to the bit) has no steady state: refused as singular at the order's
    /// frequency.
    #[test]
    fn a_drive_at_the_discrete_resonance_is_refused_as_singular() {
        let (f, h) = (3.0, 1e-3);
        let w = 2.0 / h * (0.5 * (2.0 * PI * f * h)).tan();
        let k = w * w * 100.0;
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/sdof.toml");
        let text: String = std::fs::read_to_string(&path)
            .expect("the SDOF case")
            .lines()
            .filter(|l| {
                !["A =", "alpha =", "beta ="]
                    .iter()
                    .any(|p| l.starts_with(p))
            })
            .map(|l| match l {
                l if l.starts_with("kernel =") => "kernel = \"elastic\"".to_string(),
                l if l.starts_with("stiffness =") => format!("stiffness = [{k:?}, 0.0, 0.0]"),
                l => l.to_string(),
            })
            .collect::<Vec<_>>()
            .join("\n");
        let m = Model::build(&Case::parse(&path, &text).expect("case")).expect("model");
        assert_eq!(m.stiffness[(0, 0)] - w * w * m.mass[(0, 0)], 0.0);
        let integ = integrator(&m, f, h, Scheme::Newmark);
        assert_eq!(
            integ.steady_state().unwrap_err(),
            SteadyStartError::Singular { f_hz: 3.0 }
        );
        // a hair off the resonance it has one
        let integ = integrator(&m, f * (1.0 + 1e-9), h, Scheme::Newmark);
        assert!(integ.steady_state().is_ok());
    }

    /// What has no steady state, or no steady start, is refused with the reason.
    #[test]
    fn a_direct_history_or_a_changing_speed_is_refused() {
        let m = model("cases/sdof_multi_term.toml");
        let settings =
            TimeSettings::new(TimeStep::new(1e-3).unwrap(), 1.0, HistoryMethod::Direct, 1).unwrap();
        let integ = Integrator::new(&m, Rotor::Constant { speed_hz: 3.0 }, settings).unwrap();
        assert_eq!(
            integ.steady_state().unwrap_err(),
            SteadyStartError::DirectHistory
        );
        let settings = TimeSettings::new(
            TimeStep::new(1e-3).unwrap(),
            1.0,
            HistoryMethod::default(),
            1,
        )
        .unwrap();
        let ramp = Rotor::RunUp {
            from_hz: 1.0,
            to_hz: 3.0,
            duration_s: 1.0,
        };
        let integ = Integrator::new(&m, ramp, settings).unwrap();
        assert_eq!(
            integ.steady_state().unwrap_err(),
            SteadyStartError::NotConstantSpeed
        );
    }
}
