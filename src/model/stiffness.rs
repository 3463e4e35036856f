//! The three ways a spring's stiffness may be written (SPEC §1, §5) and the instantaneous
//! stiffness `c0` each one means, for a spring of a material with kernel `R`:
//!
//! * `stiffness` — `c0` itself (the instantaneous, unrelaxed stiffness);
//! * `static_stiffness` — the relaxed stiffness `c0 (1 − ∫R)`, so `c0 = k_s / (1 − ∫R)`;
//! * `dynamic_stiffness = { hz, value }` — `|c0 [1 − F(ω)]|` at `ω = 2π hz`, so
//!   `c0 = k_d / |1 − F(ω)|`.
//!
//! For an elastic spring (`R ≡ 0`) all three are `c0`.

use crate::kernel::RelaxationKernel;

/// How a stiffness was written in the case.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum StiffnessForm {
    /// `stiffness`: the instantaneous stiffness `c0`.
    #[default]
    Instantaneous,
    /// `static_stiffness`: the relaxed stiffness `c0 (1 − ∫R)`.
    Static,
    /// `dynamic_stiffness`: `|c0 [1 − F(2π hz)]|` at this frequency (Hz).
    Dynamic {
        /// The frequency of the datum (Hz).
        hz: f64,
    },
}

impl StiffnessForm {
    /// The factor `s` with `written = s · c0`: 1, `1 − ∫R` or `|1 − F(2π hz)|`.
    pub fn factor(self, kernel: &RelaxationKernel) -> f64 {
        match self {
            StiffnessForm::Instantaneous => 1.0,
            StiffnessForm::Static => 1.0 - kernel.integral(),
            StiffnessForm::Dynamic { hz } => kernel
                .complex_modulus(2.0 * std::f64::consts::PI * hz)
                .norm(),
        }
    }

    /// The instantaneous stiffness `c0` of a written value.
    pub fn instantaneous(self, kernel: &RelaxationKernel, written: f64) -> f64 {
        written / self.factor(kernel)
    }

    /// The case key of this form.
    pub fn key(self) -> &'static str {
        match self {
            StiffnessForm::Instantaneous => "stiffness",
            StiffnessForm::Static => "static_stiffness",
            StiffnessForm::Dynamic { .. } => "dynamic_stiffness",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_values_are_what_the_kernel_makes_of_c0() {
        let k = RelaxationKernel::single(0.01, 0.1, 0.05).unwrap();
        let c0 = 1.2951e6;
        // static: the ω → 0 limit of c0 |1 − F|, i.e. c0 (1 − ∫R)
        let ks = c0 * k.complex_modulus(0.0).norm();
        assert!((StiffnessForm::Static.instantaneous(&k, ks) / c0 - 1.0).abs() < 1e-14);
        let w = 2.0 * std::f64::consts::PI * 50.0;
        let kd = c0 * k.complex_modulus(w).norm();
        let back = StiffnessForm::Dynamic { hz: 50.0 }.instantaneous(&k, kd);
        assert!((back / c0 - 1.0).abs() < 1e-14);
        for f in [
            StiffnessForm::Instantaneous,
            StiffnessForm::Static,
            StiffnessForm::Dynamic { hz: 50.0 },
        ] {
            assert_eq!(f.instantaneous(&RelaxationKernel::Elastic, c0), c0);
        }
    }
}
