//! Absorber tuning physics (SPEC §2): a stage tuned to `f_t` has the instantaneous stiffness
//! that makes `m ω_t² = c0 Re[1 − F(ω_t)]`, ω_t = 2π f_t (each stage alone on a fixed base), and
//! a stage given by its stiffness has the tuned frequency that solves the same equation. The
//! tuning of a whole case moves together ([`Case::retuned`], what `rheodyn tune` varies).

use super::{Absorber, AbsorberStage, Case, StageTuning};
use crate::kernel::RelaxationKernel;

/// `c0 = m ω_t² / Re[1 − F(ω_t)]` (SPEC §2).
pub fn tuned_stiffness(kernel: &RelaxationKernel, mass: f64, tuned_hz: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * tuned_hz;
    mass * w * w / kernel.complex_modulus(w).re
}

impl Case {
    /// The tuned frequency of every absorber stage (Hz): given, or implied by the stiffness
    /// (`m ω_t² = c0 Re[1 − F(ω_t)]`, solved by fixed-point iteration).
    pub fn stage_tuned_hz(&self, absorber: &Absorber, stage: &AbsorberStage) -> f64 {
        match stage.tuning {
            StageTuning::TunedHz(f) => f,
            StageTuning::Stiffness => {
                let k = self.material_kernel(absorber.material);
                let mut w = (stage.stiffness / stage.mass).sqrt();
                for _ in 0..100 {
                    let w_new = (stage.stiffness * k.complex_modulus(w).re / stage.mass).sqrt();
                    if (w_new - w).abs() <= 1e-15 * w {
                        w = w_new;
                        break;
                    }
                    w = w_new;
                }
                w / (2.0 * std::f64::consts::PI)
            }
        }
    }

    /// The reference tuning of the case: the tuned frequency of the first absorber's first stage.
    pub fn reference_tuning_hz(&self) -> Option<f64> {
        let a = self.absorbers.first()?;
        Some(self.stage_tuned_hz(a, &a.stages[0]))
    }

    /// The same case with every absorber stage's tuning scaled so that the reference tuning
    /// becomes `tuned_hz` (all absorbers move together; SPEC §2 "tune"). Stages keep their
    /// ratios to the reference; each stiffness is set from its new tuned frequency.
    pub fn retuned(&self, tuned_hz: f64) -> Case {
        let mut c = self.clone();
        let Some(reference) = self.reference_tuning_hz() else {
            return c;
        };
        let scale = tuned_hz / reference;
        for (ai, a) in self.absorbers.iter().enumerate() {
            let kernel = self.material_kernel(a.material);
            for (si, s) in a.stages.iter().enumerate() {
                let f = self.stage_tuned_hz(a, s) * scale;
                let st = &mut c.absorbers[ai].stages[si];
                st.stiffness = tuned_stiffness(&kernel, st.mass, f);
                st.tuning = StageTuning::TunedHz(f);
            }
        }
        c
    }

    /// The same case without absorbers (the "bare" body).
    pub fn without_absorbers(&self) -> Case {
        let mut c = self.clone();
        c.absorbers.clear();
        c
    }
}
