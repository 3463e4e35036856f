//! The catalogue of reference problems shared by tests and benchmarks.
//!
//! Each entry is a case (as TOML text, so it exercises the real loader) with the parameters
//! its closed form or independent reference needs. The shipped cases under `cases/` are here
//! too, embedded at compile time, so tests and benchmarks never depend on the working directory.

use std::path::Path;

use crate::model::{Case, CaseError};

/// `cases/paper_machine.toml` (the seed paper's rotor-converter).
pub const PAPER_MACHINE: &str = include_str!("../cases/paper_machine.toml");

/// `cases/paper_machine_3dof.toml`: the seed's simplified vertical model (`dofs = [x, ry, rz]`).
pub const PAPER_MACHINE_3DOF: &str = include_str!("../cases/paper_machine_3dof.toml");

/// `cases/two_mass_absorber.toml`: each absorber split into a two-mass chain (6 + 3 kg).
pub const TWO_MASS_ABSORBER: &str = include_str!("../cases/two_mass_absorber.toml");

/// Parse catalogue text (a catalogue entry that does not parse is a bug: panic with context).
pub fn case_from(name: &str, text: &str) -> Case {
    Case::parse(Path::new(name), text)
        .unwrap_or_else(|e| panic!("catalogue case {name} is invalid: {e}"))
}

/// Parse catalogue text, keeping the error (for loader tests).
pub fn try_case(name: &str, text: &str) -> Result<Case, CaseError> {
    Case::parse(Path::new(name), text)
}

/// The paper machine as a validated case.
pub fn paper_machine() -> Case {
    case_from("cases/paper_machine.toml", PAPER_MACHINE)
}

/// The paper machine reduced to the seed's simplified vertical model `dofs = [x, ry, rz]`.
pub fn paper_machine_3dof() -> Case {
    case_from("cases/paper_machine_3dof.toml", PAPER_MACHINE_3DOF)
}

/// The paper machine with two-mass absorbers.
pub fn two_mass_absorber() -> Case {
    case_from("cases/two_mass_absorber.toml", TWO_MASS_ABSORBER)
}

/// A Rzhanitsyn–Koltunov kernel's parameters (`alpha = 1`: exponential kernel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RkParams {
    pub a: f64,
    pub alpha: f64,
    pub beta: f64,
}

impl RkParams {
    fn toml(&self, name: &str) -> String {
        format!("[materials.{name}]\nkernel = \"rzhanitsyn-koltunov\"\nA = {:e}\nalpha = {:e}\nbeta = {:e}\n", self.a, self.alpha, self.beta)
    }
}

/// Single degree of freedom: mass `m` on a support of stiffness `c0` (optionally hereditary
/// and viscous `d`) along x, body reduced to `dofs = ["x"]`, a harmonic force `F sin(Φ)`
/// along x at G with the rotor at `speed_hz`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sdof {
    pub mass: f64,
    pub stiffness: f64,
    pub damping: f64,
    pub kernel: Option<RkParams>,
    pub force: f64,
    pub speed_hz: f64,
}

impl Sdof {
    /// The reference body of `tests/reference/sdof_rk_*`: 100 kg, 1e5 N/m, A = 0.05, α = 0.3,
    /// β = 0.5, 100 N at 3 Hz.
    pub fn reference() -> Sdof {
        Sdof {
            mass: 100.0,
            stiffness: 1e5,
            damping: 0.0,
            kernel: Some(RkParams {
                a: 0.05,
                alpha: 0.3,
                beta: 0.5,
            }),
            force: 100.0,
            speed_hz: 3.0,
        }
    }

    pub fn toml(&self) -> String {
        let mut t = format!(
            "title = \"single degree of freedom\"\n[body]\nmass = {:e}\ninertia = [1.0, 1.0, 1.0]\ndofs = [\"x\"]\n",
            self.mass
        );
        if let Some(k) = &self.kernel {
            t += &k.toml("spring");
        }
        t += &format!(
            "[[support]]\nname = \"spring\"\nat = [0.0, 0.0, 0.0]\nstiffness = [{:e}, 0.0, 0.0]\ndamping = [{:e}, 0.0, 0.0]\n{}",
            self.stiffness,
            self.damping,
            if self.kernel.is_some() { "material = \"spring\"\n" } else { "" }
        );
        t += &format!(
            "[[force]]\nname = \"drive\"\nkind = \"harmonic\"\nat = [0.0, 0.0, 0.0]\ndirection = \"x\"\namplitude = {:e}\n[rotor]\nspeed_hz = {:e}\n[[observe]]\nname = \"mass\"\nat = [0.0, 0.0, 0.0]\n",
            self.force, self.speed_hz
        );
        t
    }

    pub fn case(&self) -> Case {
        case_from("sdof.toml", &self.toml())
    }

    /// Closed form: `X = F / (c0 (1 − F_R(ω)) − iωd − ω² m)` for `F sin ωt`, returned as the
    /// complex amplitude of `x(t) = Re(X e^{−iωt})` (force amplitude `F·i`).
    pub fn amplitude(&self, omega: f64) -> num_complex::Complex64 {
        use num_complex::Complex64;
        let fr = self.kernel.map_or(Complex64::new(0.0, 0.0), |k| {
            crate::kernel::RelaxationKernel::RzhanitsynKoltunov {
                a: k.a,
                alpha: k.alpha,
                beta: k.beta,
            }
            .fourier(Complex64::new(omega, 0.0))
        });
        let d = self.stiffness * (1.0 - fr)
            - Complex64::i() * omega * self.damping
            - omega * omega * self.mass;
        Complex64::i() * self.force / d
    }
}

/// Classic two-mass system: main mass `m1` on spring `k1` (hereditary optional) along x, a
/// one-stage absorber `m2` on `k2` (tuned by `tuned_hz`, optional kernel), harmonic force on
/// the main mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoMass {
    pub m1: f64,
    pub k1: f64,
    pub kernel1: Option<RkParams>,
    pub m2: f64,
    pub tuned_hz: f64,
    pub damping2: f64,
    pub kernel2: Option<RkParams>,
    pub force: f64,
    pub speed_hz: f64,
}

impl TwoMass {
    pub fn classic() -> TwoMass {
        TwoMass {
            m1: 100.0,
            k1: 4e5,
            kernel1: None,
            m2: 5.0,
            tuned_hz: 12.0,
            damping2: 0.0,
            kernel2: None,
            force: 50.0,
            speed_hz: 12.0,
        }
    }

    pub fn toml(&self) -> String {
        let mut t = format!(
            "[body]\nmass = {:e}\ninertia = [1.0, 1.0, 1.0]\ndofs = [\"x\"]\n",
            self.m1
        );
        if let Some(k) = &self.kernel1 {
            t += &k.toml("main");
        }
        if let Some(k) = &self.kernel2 {
            t += &k.toml("absorber");
        }
        t += &format!(
            "[[support]]\nat = [0.0, 0.0, 0.0]\nstiffness = [{:e}, 0.0, 0.0]\n{}",
            self.k1,
            if self.kernel1.is_some() {
                "material = \"main\"\n"
            } else {
                ""
            }
        );
        t += &format!(
            "[[absorber]]\nname = \"T\"\nat = [0.0, 0.0, 0.0]\naxis = \"x\"\nmass = [{:e}]\ntuned_hz = [{:e}]\ndamping = [{:e}]\n{}",
            self.m2,
            self.tuned_hz,
            self.damping2,
            if self.kernel2.is_some() { "material = \"absorber\"\n" } else { "" }
        );
        t += &format!(
            "[[force]]\nkind = \"harmonic\"\nat = [0.0, 0.0, 0.0]\ndirection = \"x\"\namplitude = {:e}\n[rotor]\nspeed_hz = {:e}\n[[observe]]\nname = \"main\"\nat = [0.0, 0.0, 0.0]\n",
            self.force, self.speed_hz
        );
        t
    }

    pub fn case(&self) -> Case {
        case_from("two_mass.toml", &self.toml())
    }
}
