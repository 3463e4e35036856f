//! The catalogue of reference problems shared by tests and benchmarks.
//!
//! Each entry is a case (as TOML text, so it exercises the real loader) with the parameters
//! its closed form or independent reference needs. The shipped cases under `cases/` are here
//! too, embedded at compile time, so tests and benchmarks never depend on the working directory.

use std::path::Path;

use rheodyn::model::Case;

/// `cases/paper_machine.toml` (the seed paper's rotor-converter).
pub const PAPER_MACHINE: &str = include_str!("../../../cases/paper_machine.toml");

/// `cases/paper_machine_3dof.toml`: the seed's simplified vertical model (`dofs = [x, ry, rz]`).
pub const PAPER_MACHINE_3DOF: &str = include_str!("../../../cases/paper_machine_3dof.toml");

/// `cases/two_mass_absorber.toml`: each absorber split into a two-mass chain (6 + 3 kg).
pub const TWO_MASS_ABSORBER: &str = include_str!("../../../cases/two_mass_absorber.toml");

/// Parse catalogue text (a catalogue entry that does not parse is a bug: panic with context).
pub fn case_from(name: &str, text: &str) -> Case {
    Case::parse(Path::new(name), text)
        .unwrap_or_else(|e| panic!("catalogue case {name} is invalid: {e}"))
}

/// `case` with `--set KEY=VALUE` overrides, validated exactly like the file (a case is
/// changed by re-validating its text, never by editing the validated value).
pub fn with_set(case: &Case, sets: &[String]) -> Case {
    let overrides: Vec<rheodyn::study::Override> = sets
        .iter()
        .map(|s| rheodyn::study::Override::parse(s).unwrap_or_else(|e| panic!("{s}: {e}")))
        .collect();
    rheodyn::study::parse_with(case.path(), case.text(), &overrides)
        .unwrap_or_else(|e| panic!("{sets:?}: {e}"))
        .0
}

/// The paper machine as a validated case.
/// The three-term kernel of `tests/reference/multi_term_mpmath.py` and
/// `cases/sdof_multi_term.toml`: two fractional terms and one exponential (Maxwell) term.
pub fn three_term_kernel() -> rheodyn::kernel::RelaxationKernel {
    use rheodyn::kernel::{KernelTerm, RelaxationKernel};
    let t = |a, alpha, beta| KernelTerm { a, alpha, beta };
    RelaxationKernel::from_terms(vec![
        t(0.004, 0.1, 0.05),
        t(0.5, 0.5, 40.0),
        t(30.0, 1.0, 400.0),
    ])
    .unwrap()
}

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

    /// Closed form: `X = F / (c0 (1 − F_R(ω)) − iωd − ω² m)` for `F sin ωt` at `ω = 2π f_hz`,
    /// returned as the complex amplitude of `x(t) = Re(X e^{−iωt})` (force amplitude `F·i`),
    /// with the kernel image from the mpmath table (`super::kernel_image`), not rheodyn's.
    pub fn amplitude(&self, f_hz: f64) -> num_complex::Complex64 {
        use num_complex::Complex64;
        let omega = 2.0 * std::f64::consts::PI * f_hz;
        let fr = super::kernel_image::fourier(self.kernel, f_hz);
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

/// A small deterministic generator (SplitMix64) for [`random_machine`].
#[derive(Debug, Clone)]
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform on [lo, hi).
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            ];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if n > 0.2 && n <= 1.0 {
                return [v[0] / n, v[1] / n, v[2] / n];
            }
        }
    }
}

fn vec3(v: [f64; 3]) -> String {
    format!("[{:e}, {:e}, {:e}]", v[0], v[1], v[2])
}

/// Options of [`random_machine`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomMachineOptions {
    /// Viscous damping ratio added to every element (0: purely hereditary damping, and then
    /// no element is elastic). Light damping makes the transients of a start from rest die
    /// out in seconds.
    pub damping_ratio: f64,
    /// Allow loads of order 2 as well as 1.
    pub second_order: bool,
    /// Allow the reduced model `dofs = ["x", "ry", "rz"]`.
    pub reduced: bool,
}

impl Default for RandomMachineOptions {
    fn default() -> Self {
        RandomMachineOptions {
            damping_ratio: 0.02,
            second_order: true,
            reduced: true,
        }
    }
}

/// A randomly generated machine (deterministic in `seed`) for property tests: random mass,
/// full inertia matrix (a random box, rotated) and centre of mass; 3–4 supports with three
/// axial springs each; optional torsion springs; two Rzhanitsyn–Koltunov materials (random
/// α ∈ [0.1, 1], β ∈ [0.05, 2] 1/s, ∫R ∈ [0.05, 0.3]) and elastic elements mixed at random;
/// one or two absorbers of one or two stages on oblique axes (tuned by `tuned_hz` or by a
/// stiffness); harmonic and unbalance loads of order 1 (and 2); one or two observed points.
/// Returns the case TOML and a rotor speed (Hz) at which to test it.
pub fn random_machine_toml(seed: u64, opt: &RandomMachineOptions) -> (String, f64) {
    use std::fmt::Write;
    let mut g = SplitMix(seed ^ 0x005E_ED0F_DA7A);
    let mut t = String::new();
    let mass = g.range(50.0, 500.0);
    let reduced = opt.reduced && g.below(4) == 0;
    // inertia of a random box a×b×c, rotated by a random rotation
    let (a, b, c) = (g.range(0.3, 1.0), g.range(0.3, 1.0), g.range(0.3, 1.0));
    let p = [
        mass * (b * b + c * c) / 12.0,
        mass * (a * a + c * c) / 12.0,
        mass * (a * a + b * b) / 12.0,
    ];
    let axis = nalgebra::Vector3::from(g.unit());
    let rot = nalgebra::Rotation3::from_axis_angle(
        &nalgebra::Unit::new_normalize(axis),
        g.range(0.0, std::f64::consts::PI),
    );
    let j = rot.matrix() * nalgebra::Matrix3::from_diagonal(&p.into()) * rot.matrix().transpose();
    let j = (j + j.transpose()) * 0.5;
    let com = [g.range(-0.1, 0.1), g.range(-0.1, 0.1), g.range(-0.1, 0.1)];
    let _ = writeln!(t, "title = \"random machine {seed}\"");
    let _ = writeln!(t, "[body]\nmass = {mass:e}");
    let _ = writeln!(
        t,
        "inertia = [{}, {}, {}]",
        vec3([j[(0, 0)], j[(0, 1)], j[(0, 2)]]),
        vec3([j[(1, 0)], j[(1, 1)], j[(1, 2)]]),
        vec3([j[(2, 0)], j[(2, 1)], j[(2, 2)]])
    );
    let _ = writeln!(t, "centre_of_mass = {}", vec3(com));
    if reduced {
        let _ = writeln!(t, "dofs = [\"x\", \"ry\", \"rz\"]");
    }
    let materials = ["soft", "hard"];
    for m in materials {
        let alpha = g.range(0.1, 1.0);
        let beta = g.range(0.05, 2.0);
        let integral = g.range(0.05, 0.3);
        // ∫R is linear in A: measured at an A admissible for every α, β drawn (∫R < 0.03)
        let a_unit = rheodyn::kernel::RelaxationKernel::single(1e-3, alpha, beta)
            .unwrap()
            .integral()
            / 1e-3;
        let _ = writeln!(
            t,
            "[materials.{m}]\nkernel = \"rzhanitsyn-koltunov\"\nA = {:e}\nalpha = {alpha:e}\nbeta = {beta:e}",
            integral / a_unit
        );
    }
    // without viscous damping an elastic element could leave a mode undamped (no steady
    // state): then every element is hereditary
    let elastic_allowed = opt.damping_ratio > 0.0;
    let material = |g: &mut SplitMix| match g.below(5) {
        0 if elastic_allowed => String::new(),
        1 | 2 => "material = \"soft\"\n".to_string(),
        _ => "material = \"hard\"\n".to_string(),
    };
    let zeta = opt.damping_ratio;
    let n_sup = 3 + g.below(2);
    let corners = [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)];
    for (k, (sy, sz)) in corners.iter().take(n_sup).enumerate() {
        let at = [
            g.range(-0.5, -0.2),
            sy * g.range(0.15, 0.45),
            sz * g.range(0.15, 0.45),
        ];
        let mut stiff = [0.0; 3];
        let mut damp = [0.0; 3];
        for i in 0..3 {
            let f = g.range(6.0, 25.0);
            let share = mass / n_sup as f64;
            stiff[i] = share * (2.0 * std::f64::consts::PI * f).powi(2);
            damp[i] = 2.0 * zeta * (stiff[i] * share).sqrt();
        }
        let _ = write!(
            t,
            "[[support]]\nname = \"s{k}\"\nat = {}\nstiffness = {}\ndamping = {}\n{}",
            vec3(at),
            vec3(stiff),
            vec3(damp),
            material(&mut g)
        );
    }
    if g.below(2) == 0 {
        let mut stiff = [0.0; 3];
        let mut damp = [0.0; 3];
        for i in 0..3 {
            let f = g.range(3.0, 15.0);
            stiff[i] = p[i] * (2.0 * std::f64::consts::PI * f).powi(2) * 0.3;
            damp[i] = 2.0 * zeta * (stiff[i] * p[i]).sqrt();
        }
        let _ = write!(
            t,
            "[[torsion]]\nname = \"t\"\nstiffness = {}\ndamping = {}\n{}",
            vec3(stiff),
            vec3(damp),
            material(&mut g)
        );
    }
    let n_abs = 1 + g.below(2);
    for k in 0..n_abs {
        let at = [g.range(-0.4, 0.4), g.range(-0.4, 0.4), g.range(-0.4, 0.4)];
        let stages = 1 + g.below(2);
        let masses: Vec<f64> = (0..stages).map(|_| mass * g.range(0.01, 0.04)).collect();
        let tuned: Vec<f64> = (0..stages).map(|_| g.range(15.0, 50.0)).collect();
        let mass_list = masses
            .iter()
            .map(|m| format!("{m:e}"))
            .collect::<Vec<_>>()
            .join(", ");
        let damp_list = masses
            .iter()
            .zip(&tuned)
            .map(|(m, f)| format!("{:e}", 2.0 * zeta * m * 2.0 * std::f64::consts::PI * f))
            .collect::<Vec<_>>()
            .join(", ");
        let tuning = if g.below(2) == 0 {
            format!(
                "tuned_hz = [{}]",
                tuned
                    .iter()
                    .map(|f| format!("{f:e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        } else {
            format!(
                "stiffness = [{}]",
                masses
                    .iter()
                    .zip(&tuned)
                    .map(|(m, f)| format!("{:e}", m * (2.0 * std::f64::consts::PI * f).powi(2)))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        let _ = write!(
            t,
            "[[absorber]]\nname = \"a{k}\"\nat = {}\naxis = {}\nmass = [{mass_list}]\n{tuning}\ndamping = [{damp_list}]\n{}",
            vec3(at),
            vec3(g.unit()),
            material(&mut g)
        );
    }
    let n_force = 1 + g.below(3);
    for k in 0..n_force {
        let at = [g.range(-0.3, 0.3), g.range(-0.3, 0.3), g.range(-0.3, 0.3)];
        let order = if opt.second_order && g.below(3) == 0 {
            2
        } else {
            1
        };
        let phase = g.range(-180.0, 180.0);
        if g.below(2) == 0 {
            let _ = write!(
                t,
                "[[force]]\nname = \"h{k}\"\nkind = \"harmonic\"\nat = {}\ndirection = {}\namplitude = {:e}\norder = {order}\nphase_deg = {phase:e}\n",
                vec3(at),
                vec3(g.unit()),
                g.range(10.0, 100.0)
            );
        } else {
            let reference = if g.below(2) == 0 {
                format!("reference = {}\n", vec3(g.unit()))
            } else {
                String::new()
            };
            let _ = write!(
                t,
                "[[force]]\nname = \"u{k}\"\nkind = \"unbalance\"\nat = {}\naxis = {}\nmass_radius = {:e}\norder = {order}\nphase_deg = {phase:e}\n{reference}",
                vec3(at),
                vec3(g.unit()),
                g.range(1e-4, 1e-3)
            );
        }
    }
    let speed = g.range(5.0, 40.0);
    let _ = writeln!(t, "[rotor]\nspeed_hz = {speed:e}");
    for k in 0..1 + g.below(2) {
        let at = [g.range(-0.5, 0.5), g.range(-0.5, 0.5), g.range(-0.5, 0.5)];
        let _ = write!(t, "[[observe]]\nname = \"p{k}\"\nat = {}\n", vec3(at));
    }
    (t, speed)
}

/// [`random_machine_toml`] as a validated case, with its test speed.
pub fn random_machine(seed: u64, opt: &RandomMachineOptions) -> (Case, f64) {
    let (text, speed) = random_machine_toml(seed, opt);
    (
        case_from(&format!("random_machine_{seed}.toml"), &text),
        speed,
    )
}
