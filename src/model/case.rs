//! The case file (SPEC §5): TOML → raw tables → a validated [`Case`] in engineering terms.
//!
//! Parsing is strict: unknown keys are errors that suggest the nearest valid key, and every
//! physical requirement of SPEC §1 is checked here, so the model builder never sees an invalid
//! case. Every error is a [`CaseError::Invalid`] naming file, line, column and key.

use std::collections::{BTreeMap, HashMap};
use std::ops::Range;
use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use toml::Spanned;

use super::error::{nearest, one_of, CaseError};
use crate::kernel::RelaxationKernel;

/// The six body coordinates, in the order of `q`.
pub const BODY_DOFS: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

// ---------------------------------------------------------------------------------------------
// Raw tables, exactly as in the file.

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCase {
    title: Option<String>,
    levels: Option<RawLevels>,
    body: Option<Spanned<RawBody>>,
    #[serde(default)]
    materials: BTreeMap<String, Spanned<RawMaterial>>,
    #[serde(default)]
    support: Vec<Spanned<RawSupport>>,
    #[serde(default)]
    torsion: Vec<Spanned<RawTorsion>>,
    #[serde(default)]
    absorber: Vec<Spanned<RawAbsorber>>,
    #[serde(default)]
    force: Vec<Spanned<RawForce>>,
    rotor: Option<Spanned<RawRotor>>,
    #[serde(default)]
    observe: Vec<Spanned<RawObserve>>,
    response: Option<Spanned<RawResponse>>,
    time: Option<Spanned<RawTime>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLevels {
    reference_accel: Option<Spanned<f64>>,
    amplitude: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum RawInertia {
    Principal([f64; 3]),
    Full([[f64; 3]; 3]),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBody {
    mass: Option<Spanned<f64>>,
    inertia: Option<Spanned<RawInertia>>,
    centre_of_mass: Option<Spanned<[f64; 3]>>,
    dofs: Option<Spanned<Vec<Spanned<String>>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
struct RawMaterial {
    kernel: Spanned<String>,
    #[serde(rename = "A")]
    a: Option<Spanned<f64>>,
    alpha: Option<Spanned<f64>>,
    beta: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum RawAxis {
    Name(String),
    Vector([f64; 3]),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSupport {
    name: Option<Spanned<String>>,
    at: Spanned<[f64; 3]>,
    stiffness: Spanned<[f64; 3]>,
    damping: Option<Spanned<[f64; 3]>>,
    material: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTorsion {
    name: Option<String>,
    stiffness: Spanned<[f64; 3]>,
    damping: Option<Spanned<[f64; 3]>>,
    material: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAbsorber {
    name: Option<Spanned<String>>,
    at: Spanned<[f64; 3]>,
    axis: Spanned<RawAxis>,
    mass: Spanned<Vec<f64>>,
    tuned_hz: Option<Spanned<Vec<f64>>>,
    stiffness: Option<Spanned<Vec<f64>>>,
    damping: Option<Spanned<Vec<f64>>>,
    material: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawForce {
    name: Option<Spanned<String>>,
    kind: Spanned<String>,
    at: Spanned<[f64; 3]>,
    direction: Option<Spanned<RawAxis>>,
    amplitude: Option<Spanned<f64>>,
    axis: Option<Spanned<RawAxis>>,
    mass_radius: Option<Spanned<f64>>,
    reference: Option<Spanned<RawAxis>>,
    phase_deg: Option<Spanned<f64>>,
    order: Option<Spanned<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRunUp {
    from_hz: Spanned<f64>,
    to_hz: Spanned<f64>,
    duration_s: Spanned<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRotor {
    speed_hz: Option<Spanned<f64>>,
    run_up: Option<Spanned<RawRunUp>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObserve {
    name: Option<Spanned<String>>,
    at: Spanned<[f64; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawResponse {
    from_hz: Option<Spanned<f64>>,
    to_hz: Option<Spanned<f64>>,
    points: Option<Spanned<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTime {
    dt: Option<Spanned<f64>>,
    duration: Option<Spanned<f64>>,
    history: Option<Spanned<String>>,
    tolerance: Option<Spanned<f64>>,
    every: Option<Spanned<i64>>,
}

// ---------------------------------------------------------------------------------------------
// The validated case.

/// How levels in dB are referred (SPEC §2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevelReference {
    /// Reference acceleration `a0` in m/s².
    pub reference_accel: f64,
    /// `true`: the level uses the peak amplitude; `false` (ISO 1683 default): RMS = peak/√2.
    pub peak: bool,
}

impl Default for LevelReference {
    fn default() -> Self {
        LevelReference {
            reference_accel: 1e-6,
            peak: false,
        }
    }
}

impl LevelReference {
    /// `20 log10(a / a0)` of an acceleration *amplitude* `a` (peak), per this reference.
    pub fn level_db(&self, accel_amplitude: f64) -> f64 {
        let a = if self.peak {
            accel_amplitude
        } else {
            accel_amplitude / std::f64::consts::SQRT_2
        };
        20.0 * (a / self.reference_accel).log10()
    }

    /// A human statement of the reference, for every level output.
    pub fn describe(&self) -> String {
        format!(
            "dB re {:e} m/s^2, {} acceleration",
            self.reference_accel,
            if self.peak { "peak" } else { "rms" }
        )
    }
}

/// The rigid body.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub mass: f64,
    /// Inertia about the centre of mass, body axes (kg·m²).
    pub inertia: Matrix3<f64>,
    /// Centre of mass from the reference point G (m).
    pub centre_of_mass: Vector3<f64>,
    /// Kept body coordinates (indices into [`BODY_DOFS`], ascending).
    pub dofs: Vec<usize>,
}

/// A hereditary (or elastic) material.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    pub name: String,
    pub kernel: RelaxationKernel,
}

/// A support (mount, paw) at a body point: three axial springs along x, y, z.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    pub name: String,
    pub at: Vector3<f64>,
    pub stiffness: [f64; 3],
    pub damping: [f64; 3],
    /// Index into [`Case::materials`]; `None` = elastic.
    pub material: Option<usize>,
}

/// Torsion springs about the body axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Torsion {
    pub name: String,
    pub stiffness: [f64; 3],
    pub damping: [f64; 3],
    pub material: Option<usize>,
}

/// How a stage's stiffness was given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StageTuning {
    /// From `tuned_hz`: `m ω_t² = c0 Re[1 − F(ω_t)]`.
    TunedHz(f64),
    /// Given directly as `stiffness`.
    Stiffness,
}

/// One stage of an absorber chain: a mass on a spring to the previous mass (or the body).
#[derive(Debug, Clone, PartialEq)]
pub struct AbsorberStage {
    pub mass: f64,
    /// Instantaneous stiffness `c0` (N/m), derived from `tuned_hz` when that was given.
    pub stiffness: f64,
    pub damping: f64,
    pub tuning: StageTuning,
}

/// A dynamic vibration absorber: a chain of masses along `axis` attached at `at`.
#[derive(Debug, Clone, PartialEq)]
pub struct Absorber {
    pub name: String,
    pub at: Vector3<f64>,
    /// Unit vector.
    pub axis: Vector3<f64>,
    pub stages: Vec<AbsorberStage>,
    pub material: Option<usize>,
}

/// What a force is.
#[derive(Debug, Clone, PartialEq)]
pub enum ForceKind {
    /// `F sin(order·Φ + ν)` along the unit `direction`.
    Harmonic {
        direction: Vector3<f64>,
        amplitude: f64,
    },
    /// `U Ω² [cos(order·Φ+ν) e₁ + sin(order·Φ+ν) e₂]`, `e₂ = axis × e₁`.
    Unbalance {
        axis: Vector3<f64>,
        e1: Vector3<f64>,
        mass_radius: f64,
    },
}

/// A rotor load applied at a body point.
#[derive(Debug, Clone, PartialEq)]
pub struct Force {
    pub name: String,
    pub at: Vector3<f64>,
    pub kind: ForceKind,
    pub phase_rad: f64,
    pub order: u32,
}

/// Rotor speed programme.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rotor {
    Constant {
        speed_hz: f64,
    },
    RunUp {
        from_hz: f64,
        to_hz: f64,
        duration_s: f64,
    },
}

/// A body point whose motion is reported.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservePoint {
    pub name: String,
    pub at: Vector3<f64>,
}

/// The frequency grid of `rheodyn response`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResponseGrid {
    pub from_hz: f64,
    pub to_hz: f64,
    pub points: usize,
}

impl ResponseGrid {
    /// The grid frequencies: linear from `from_hz` to `to_hz` inclusive; one point is `from_hz`.
    pub fn frequencies(&self) -> Vec<f64> {
        if self.points == 1 {
            return vec![self.from_hz];
        }
        let n = self.points - 1;
        (0..self.points)
            .map(|i| {
                if i == n {
                    self.to_hz
                } else {
                    self.from_hz + (self.to_hz - self.from_hz) * i as f64 / n as f64
                }
            })
            .collect()
    }
}

/// History evaluation of the time integrator (SPEC §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HistoryChoice {
    Direct,
    Fast,
}

/// Defaults of `rheodyn simulate`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeSettings {
    pub dt: f64,
    pub duration: f64,
    pub history: HistoryChoice,
    pub tolerance: f64,
    pub every: usize,
}

/// A validated case.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub path: PathBuf,
    pub text: String,
    pub title: String,
    pub levels: LevelReference,
    pub body: Body,
    pub materials: Vec<Material>,
    pub supports: Vec<Support>,
    pub torsions: Vec<Torsion>,
    pub absorbers: Vec<Absorber>,
    pub forces: Vec<Force>,
    pub rotor: Rotor,
    pub observers: Vec<ObservePoint>,
    pub response: ResponseGrid,
    pub time: TimeSettings,
}

impl Case {
    /// Read and validate a case file.
    pub fn load(path: &Path) -> Result<Case, CaseError> {
        let text = std::fs::read_to_string(path).map_err(|source| CaseError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Case::parse(path, &text)
    }

    /// Validate case text; `path` is used in messages only.
    pub fn parse(path: &Path, text: &str) -> Result<Case, CaseError> {
        let raw: RawCase = toml::from_str(text).map_err(|e| {
            CaseError::invalid(
                path,
                text,
                e.span(),
                key_of_toml_error(text, e.span()),
                improve_toml_message(e.message()),
            )
        })?;
        let case = Validator { path, text }.case(raw)?;
        finite_model(&case)?;
        Ok(case)
    }

    /// Whether the case has at least one hereditary material in use.
    pub fn material_kernel(&self, material: Option<usize>) -> RelaxationKernel {
        material.map_or(RelaxationKernel::Elastic, |m| self.materials[m].kernel)
    }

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

    /// The rotor speed to use at constant speed (`speed_hz`, or the run-up's final speed).
    pub fn speed_hz(&self) -> f64 {
        match self.rotor {
            Rotor::Constant { speed_hz } => speed_hz,
            Rotor::RunUp { to_hz, .. } => to_hz,
        }
    }

    /// The distinct load orders present, ascending.
    pub fn orders(&self) -> Vec<u32> {
        let mut o: Vec<u32> = self.forces.iter().map(|f| f.order).collect();
        o.sort_unstable();
        o.dedup();
        o
    }

    /// The file stem, for default output names.
    pub fn stem(&self) -> String {
        self.path
            .file_stem()
            .map_or_else(|| "case".into(), |s| s.to_string_lossy().into_owned())
    }
}

/// Values that are each valid can still overflow when combined (a point at 1e300 m enters the
/// mass matrix squared): the case is accepted only if its assembled model is finite.
fn finite_model(case: &Case) -> Result<(), CaseError> {
    let m = super::Model::build(case);
    let finite = |x: &f64| x.is_finite();
    let loads_finite = m.loads.iter().all(|l| {
        l.phase_rad.is_finite()
            && match &l.shape {
                super::LoadShape::Harmonic { vector, amplitude } => {
                    amplitude.is_finite() && vector.iter().all(finite)
                }
                super::LoadShape::Unbalance {
                    v1,
                    v2,
                    mass_radius,
                } => mass_radius.is_finite() && v1.iter().chain(v2.iter()).all(finite),
            }
    });
    let what = if !m.mass.iter().all(finite) {
        "mass matrix"
    } else if !m.stiffness.iter().all(finite)
        || !m.hereditary.iter().all(|h| h.stiffness.iter().all(finite))
    {
        "stiffness matrix"
    } else if !m.damping.iter().all(finite) {
        "damping matrix"
    } else if !loads_finite {
        "load vectors"
    } else if !m.observers.iter().all(|o| o.map.iter().all(finite)) {
        "observer maps"
    } else if m.mass.clone().cholesky().is_none() {
        return Err(CaseError::invalid(
            &case.path,
            &case.text,
            None,
            "body.inertia",
            "the assembled mass matrix is not positive definite: the inertia about the centre of mass is too small against body.mass·|centre_of_mass|² to be represented in f64; give the inertia in kg·m² about the centre of mass",
        ));
    } else {
        return super::conditioning::check(case, &m);
    };
    Err(CaseError::invalid(
        &case.path,
        &case.text,
        None,
        "",
        format!("the assembled {what} overflows (an entry is infinite or NaN): every value is valid on its own, but together they exceed the range of f64; check the units (SI: kg, m, kg·m², N/m, Hz) and use realistic magnitudes"),
    ))
}

/// `c0 = m ω_t² / Re[1 − F(ω_t)]` (SPEC §2).
pub fn tuned_stiffness(kernel: &RelaxationKernel, mass: f64, tuned_hz: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * tuned_hz;
    mass * w * w / kernel.complex_modulus(w).re
}

/// Find the key an error span points into (best effort: the key of the value or the unknown key
/// at the span, else the key on that line).
fn key_of_toml_error(text: &str, span: Option<Range<usize>>) -> String {
    let Some(span) = span else {
        return String::new();
    };
    let start = span.start.min(text.len());
    let mut s = start;
    while s > 0 && !text.is_char_boundary(s) {
        s -= 1;
    }
    let line_start = text[..s].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[s..].find('\n').map_or(text.len(), |i| s + i);
    let is_key = |c: &char| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.');
    // a value (also inside an inline table, `run_up = { from_hz = "46" }`): the key before it
    if let Some(b) = text[line_start..s].trim_end().strip_suffix('=') {
        let b = b.trim_end();
        let n = b.chars().rev().take_while(is_key).count();
        if n > 0 {
            return b[b.len() - n..].to_string();
        }
    }
    // an unknown key: the span starts at the key itself
    let here: String = text[s..line_end].chars().take_while(is_key).collect();
    if !here.is_empty() && text[s + here.len()..line_end].trim_start().starts_with('=') {
        return here;
    }
    let line = &text[line_start..line_end];
    match line.split_once('=') {
        Some((k, _)) if !k.trim_start().starts_with('[') => k.trim().to_string(),
        _ => line
            .trim()
            .trim_matches(|c| c == '[' || c == ']')
            .to_string(),
    }
}

/// Add a "did you mean" to serde's unknown-field messages and explain untagged enums.
fn improve_toml_message(message: &str) -> String {
    if let Some(rest) = message.strip_prefix("unknown field `") {
        if let Some((field, tail)) = rest.split_once('`') {
            let valid: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
            let list = valid
                .iter()
                .map(|v| format!("`{v}`"))
                .collect::<Vec<_>>()
                .join(", ");
            return match nearest(field, valid.iter().copied()) {
                Some(s) => {
                    format!("unknown key `{field}`: did you mean `{s}`? valid keys here: {list}")
                }
                None if valid.is_empty() => {
                    format!("unknown key `{field}`: no keys are valid here")
                }
                None => format!("unknown key `{field}`; valid keys here: {list}"),
            };
        }
    }
    if message.contains("RawAxis") {
        return "expected an axis name (\"x\", \"y\" or \"z\") or a vector [x, y, z]".into();
    }
    if message.contains("RawInertia") {
        return "expected principal moments [Jx, Jy, Jz] or a full 3×3 matrix [[..], [..], [..]] (kg·m²)".into();
    }
    // serde's type names mean nothing to a user: say what would be valid in TOML terms
    let mut m = message.trim_end().to_string();
    if m.is_empty() {
        // the TOML parser gives no message when the input ends inside a statement
        return "incomplete TOML here (the file may be cut short): expected `key = value`, with a value after `=`, or a [table] header".into();
    }
    for (rust, toml) in [
        ("expected f64", "expected a number"),
        ("expected i64", "expected a whole number (integer)"),
        ("expected a sequence", "expected an array [..]"),
    ] {
        m = m.replace(rust, toml);
    }
    m
}

struct Validator<'a> {
    path: &'a Path,
    text: &'a str,
}

type Res<T> = Result<T, CaseError>;

impl Validator<'_> {
    fn err<T>(&self, span: Option<Range<usize>>, key: &str, msg: impl Into<String>) -> Res<T> {
        Err(CaseError::invalid(self.path, self.text, span, key, msg))
    }

    fn positive(&self, v: &Spanned<f64>, key: &str, what: &str) -> Res<f64> {
        let x = *v.get_ref();
        if !(x.is_finite() && x > 0.0) {
            return self.err(
                Some(v.span()),
                key,
                format!("{what} must be a finite number > 0, got {x}"),
            );
        }
        Ok(x)
    }

    fn finite3(&self, v: &Spanned<[f64; 3]>, key: &str) -> Res<Vector3<f64>> {
        let a = *v.get_ref();
        if a.iter().any(|x| !x.is_finite()) {
            return self.err(
                Some(v.span()),
                key,
                format!("all three components must be finite, got {a:?}"),
            );
        }
        Ok(Vector3::from(a))
    }

    fn non_negative3(&self, v: &Spanned<[f64; 3]>, key: &str, what: &str) -> Res<[f64; 3]> {
        let a = *v.get_ref();
        if a.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
            return self.err(
                Some(v.span()),
                key,
                format!("{what} must be finite and >= 0 (0 = none), got {a:?}"),
            );
        }
        Ok(a)
    }

    fn name(&self, given: Option<&Spanned<String>>, key: &str, default: String) -> Res<String> {
        let Some(s) = given else { return Ok(default) };
        let n = s.get_ref().trim();
        if n.is_empty() || n.contains(['/', '.']) || n.chars().any(char::is_whitespace) {
            return self.err(
                Some(s.span()),
                key,
                format!("name \"{n}\" is not valid: use a non-empty name without spaces, '.' or '/' (it becomes a column and an HDF5 group)"),
            );
        }
        Ok(n.to_string())
    }

    /// Names of the tables `[[table]]` must be unique; a duplicate is reported at its own entry.
    fn unique(&self, names: &[(String, Range<usize>)], table: &str) -> Res<()> {
        let mut seen = HashMap::new();
        for (i, (n, span)) in names.iter().enumerate() {
            if let Some(first) = seen.insert(n.as_str(), i) {
                return self.err(
                    Some(span.clone()),
                    &format!("{table}[{}].name", i + 1),
                    format!(
                        "name \"{n}\" is already used by {table}[{}]: names must be unique",
                        first + 1
                    ),
                );
            }
        }
        Ok(())
    }

    fn axis(&self, v: &Spanned<RawAxis>, key: &str) -> Res<Vector3<f64>> {
        match v.get_ref() {
            RawAxis::Name(n) => match n.as_str() {
                "x" => Ok(Vector3::x()),
                "y" => Ok(Vector3::y()),
                "z" => Ok(Vector3::z()),
                other => self.err(
                    Some(v.span()),
                    key,
                    format!(
                        "unknown axis \"{other}\": {}, or a vector [x, y, z]",
                        one_of(other, &["x", "y", "z"])
                    ),
                ),
            },
            RawAxis::Vector(a) => {
                let n = Vector3::from(*a);
                let norm = n.norm();
                if !(norm.is_finite() && norm > 0.0) {
                    return self.err(
                        Some(v.span()),
                        key,
                        format!("axis vector {a:?} must be finite and non-zero"),
                    );
                }
                Ok(n / norm)
            }
        }
    }

    fn material(
        &self,
        m: Option<&Spanned<String>>,
        names: &[String],
        key: &str,
    ) -> Res<Option<usize>> {
        let Some(m) = m else { return Ok(None) };
        match names.iter().position(|n| n == m.get_ref()) {
            Some(i) => Ok(Some(i)),
            None => {
                let valid: Vec<&str> = names.iter().map(String::as_str).collect();
                let hint = if valid.is_empty() {
                    "no [materials.*] tables are defined".to_string()
                } else {
                    one_of(m.get_ref(), &valid)
                };
                self.err(
                    Some(m.span()),
                    key,
                    format!("material \"{}\" is not defined: {hint}", m.get_ref()),
                )
            }
        }
    }

    fn case(&self, raw: RawCase) -> Res<Case> {
        let levels = self.levels(raw.levels)?;
        let Some(body) = raw.body else {
            return self.err(
                None,
                "body",
                "the case has no [body] table: give at least `mass` and `inertia`",
            );
        };
        let body = self.body(body)?;

        let mut materials = Vec::new();
        for (name, m) in &raw.materials {
            materials.push(self.material_def(name, m)?);
        }
        let mat_names: Vec<String> = materials
            .iter()
            .map(|m: &Material| m.name.clone())
            .collect();

        let mut supports = Vec::new();
        let mut names = Vec::new();
        for (i, s) in raw.support.iter().enumerate() {
            let key = format!("support[{}]", i + 1);
            let r = s.get_ref();
            let name = match &r.name {
                Some(n) if !n.get_ref().trim().is_empty() => n.get_ref().trim().to_string(),
                _ => format!("support{}", i + 1),
            };
            // a duplicate is reported at its `name` value (at the table when the name is a default)
            names.push((
                name.clone(),
                r.name.as_ref().map_or(s.span(), Spanned::span),
            ));
            supports.push(Support {
                name,
                at: self.finite3(&r.at, &format!("{key}.at"))?,
                stiffness: self.non_negative3(
                    &r.stiffness,
                    &format!("{key}.stiffness"),
                    "stiffness (N/m)",
                )?,
                damping: match &r.damping {
                    Some(d) => {
                        self.non_negative3(d, &format!("{key}.damping"), "damping (N·s/m)")?
                    }
                    None => [0.0; 3],
                },
                material: self.material(
                    r.material.as_ref(),
                    &mat_names,
                    &format!("{key}.material"),
                )?,
            });
        }
        self.unique(&names, "support")?;

        let mut torsions = Vec::new();
        for (i, t) in raw.torsion.iter().enumerate() {
            let key = format!("torsion[{}]", i + 1);
            let r = t.get_ref();
            torsions.push(Torsion {
                name: r
                    .name
                    .clone()
                    .unwrap_or_else(|| format!("torsion{}", i + 1)),
                stiffness: self.non_negative3(
                    &r.stiffness,
                    &format!("{key}.stiffness"),
                    "torsion stiffness (N·m/rad)",
                )?,
                damping: match &r.damping {
                    Some(d) => self.non_negative3(
                        d,
                        &format!("{key}.damping"),
                        "torsion damping (N·m·s/rad)",
                    )?,
                    None => [0.0; 3],
                },
                material: self.material(
                    r.material.as_ref(),
                    &mat_names,
                    &format!("{key}.material"),
                )?,
            });
        }

        let mut absorbers = Vec::new();
        let mut names = Vec::new();
        for (i, a) in raw.absorber.iter().enumerate() {
            let ab = self.absorber(i, a, &materials, &mat_names)?;
            let span = a.get_ref().name.as_ref().map_or(a.span(), Spanned::span);
            names.push((ab.name.clone(), span));
            absorbers.push(ab);
        }
        self.unique(&names, "absorber")?;

        let mut forces = Vec::new();
        let mut names = Vec::new();
        for (i, f) in raw.force.iter().enumerate() {
            let force = self.force(i, f)?;
            let span = f.get_ref().name.as_ref().map_or(f.span(), Spanned::span);
            names.push((force.name.clone(), span));
            forces.push(force);
        }
        self.unique(&names, "force")?;

        let rotor = match raw.rotor {
            None if forces.is_empty() => Rotor::Constant { speed_hz: 50.0 },
            None => return self.err(None, "rotor", "the case has forces but no [rotor] table: give `speed_hz` or `run_up = { from_hz, to_hz, duration_s }`"),
            Some(r) => self.rotor(&r)?,
        };

        let mut observers = Vec::new();
        let mut names = Vec::new();
        for (i, o) in raw.observe.iter().enumerate() {
            let key = format!("observe[{}]", i + 1);
            let r = o.get_ref();
            let name = self.name(
                r.name.as_ref(),
                &format!("{key}.name"),
                format!("point{}", i + 1),
            )?;
            if name == "body" {
                return self.err(
                    r.name.as_ref().map(Spanned::span),
                    &format!("{key}.name"),
                    "the name \"body\" is reserved (its columns would collide with the body coordinates body.x…body.rz): choose another name",
                );
            }
            names.push((
                name.clone(),
                r.name.as_ref().map_or(o.span(), Spanned::span),
            ));
            observers.push(ObservePoint {
                name,
                at: self.finite3(&r.at, &format!("{key}.at"))?,
            });
        }
        self.unique(&names, "observe")?;

        let response = self.response(raw.response.as_ref())?;
        let time = self.time(raw.time.as_ref(), &rotor)?;

        Ok(Case {
            path: self.path.to_path_buf(),
            text: self.text.to_string(),
            title: raw.title.unwrap_or_else(|| self.path.display().to_string()),
            levels,
            body,
            materials,
            supports,
            torsions,
            absorbers,
            forces,
            rotor,
            observers,
            response,
            time,
        })
    }

    fn levels(&self, raw: Option<RawLevels>) -> Res<LevelReference> {
        let mut l = LevelReference::default();
        let Some(raw) = raw else { return Ok(l) };
        if let Some(r) = &raw.reference_accel {
            l.reference_accel = self.positive(
                r,
                "levels.reference_accel",
                "the reference acceleration (m/s²)",
            )?;
        }
        if let Some(a) = &raw.amplitude {
            l.peak = match a.get_ref().as_str() {
                "peak" => true,
                "rms" => false,
                other => {
                    return self.err(
                        Some(a.span()),
                        "levels.amplitude",
                        format!(
                            "unknown amplitude \"{other}\": {}",
                            one_of(other, &["rms", "peak"])
                        ),
                    )
                }
            };
        }
        Ok(l)
    }

    fn body(&self, b: Spanned<RawBody>) -> Res<Body> {
        let span = b.span();
        let b = b.into_inner();
        let Some(mass) = &b.mass else {
            return self.err(
                Some(span),
                "body.mass",
                "missing: the body mass in kg (finite, > 0)",
            );
        };
        let mass = self.positive(mass, "body.mass", "the body mass (kg)")?;
        let Some(inertia) = &b.inertia else {
            return self.err(
                Some(span),
                "body.inertia",
                "missing: principal moments [Jx, Jy, Jz] or a full 3×3 matrix (kg·m²)",
            );
        };
        let j = match inertia.get_ref() {
            RawInertia::Principal(p) => Matrix3::from_diagonal(&Vector3::from(*p)),
            RawInertia::Full(m) => Matrix3::from_fn(|r, c| m[r][c]),
        };
        let key = "body.inertia";
        if j.iter().any(|x| !x.is_finite()) {
            return self.err(
                Some(inertia.span()),
                key,
                "all inertia entries must be finite",
            );
        }
        let scale = j.abs().max();
        if (j - j.transpose()).abs().max() > 8.0 * f64::EPSILON * scale {
            return self.err(
                Some(inertia.span()),
                key,
                format!(
                    "the inertia matrix must be symmetric, got {:?}",
                    j.as_slice()
                ),
            );
        }
        let eig = j.symmetric_eigen().eigenvalues;
        let min = eig.min();
        if min.is_nan() || min <= 8.0 * f64::EPSILON * scale {
            return self.err(
                Some(inertia.span()),
                key,
                format!("the inertia must be positive definite (all principal moments > 0); its eigenvalues are {:.6e}, {:.6e}, {:.6e}", eig[0], eig[1], eig[2]),
            );
        }
        if let Some(msg) = super::conditioning::inertia_violation([eig[0], eig[1], eig[2]]) {
            return self.err(Some(inertia.span()), key, msg);
        }
        let centre_of_mass = match &b.centre_of_mass {
            Some(c) => self.finite3(c, "body.centre_of_mass")?,
            None => Vector3::zeros(),
        };
        let dofs = match &b.dofs {
            None => (0..6).collect(),
            Some(list) => {
                let mut v = Vec::new();
                for d in list.get_ref() {
                    match BODY_DOFS.iter().position(|n| n == d.get_ref()) {
                        Some(i) if v.contains(&i) => {
                            return self.err(
                                Some(d.span()),
                                "body.dofs",
                                format!("coordinate \"{}\" is listed twice", d.get_ref()),
                            )
                        }
                        Some(i) => v.push(i),
                        None => {
                            return self.err(
                                Some(d.span()),
                                "body.dofs",
                                format!(
                                    "unknown coordinate \"{}\": {}",
                                    d.get_ref(),
                                    one_of(d.get_ref(), &BODY_DOFS)
                                ),
                            )
                        }
                    }
                }
                if v.is_empty() {
                    return self.err(
                        Some(list.span()),
                        "body.dofs",
                        "at least one body coordinate must be kept",
                    );
                }
                v.sort_unstable();
                v
            }
        };
        Ok(Body {
            mass,
            inertia: j,
            centre_of_mass,
            dofs,
        })
    }

    fn material_def(&self, name: &str, m: &Spanned<RawMaterial>) -> Res<Material> {
        let key = format!("materials.{name}");
        let r = m.get_ref();
        let kernel = match r.kernel.get_ref().as_str() {
            "elastic" => {
                for (v, k) in [(&r.a, "A"), (&r.alpha, "alpha"), (&r.beta, "beta")] {
                    if let Some(v) = v {
                        return self.err(Some(v.span()), &format!("{key}.{k}"), "an elastic material has no kernel parameters: remove the key or use kernel = \"rzhanitsyn-koltunov\"");
                    }
                }
                RelaxationKernel::Elastic
            }
            "rzhanitsyn-koltunov" => {
                let get = |v: &Option<Spanned<f64>>, k: &str| -> Res<Spanned<f64>> {
                    v.clone().ok_or_else(|| CaseError::invalid(self.path, self.text, Some(m.span()), format!("{key}.{k}"), "missing: the Rzhanitsyn–Koltunov kernel needs `A`, `alpha` and `beta` (R = A e^(−βt) t^(α−1))".to_string()))
                };
                let (a, alpha, beta) = (
                    get(&r.a, "A")?,
                    get(&r.alpha, "alpha")?,
                    get(&r.beta, "beta")?,
                );
                let av = *a.get_ref();
                if !(av.is_finite() && av > 0.0) {
                    return self.err(
                        Some(a.span()),
                        &format!("{key}.A"),
                        format!("A must be finite and > 0, got {av}"),
                    );
                }
                let al = *alpha.get_ref();
                if !(al > 0.0 && al <= 1.0) {
                    return self.err(
                        Some(alpha.span()),
                        &format!("{key}.alpha"),
                        format!("alpha must satisfy 0 < alpha <= 1, got {al}"),
                    );
                }
                let be = *beta.get_ref();
                if !(be.is_finite() && be > 0.0) {
                    return self.err(Some(beta.span()), &format!("{key}.beta"), format!("beta must be finite and > 0 (the kernel must be integrable: ∫R = A·Γ(α)·β^(−α)), got {be}"));
                }
                let k = RelaxationKernel::RzhanitsynKoltunov {
                    a: av,
                    alpha: al,
                    beta: be,
                };
                let int = k.integral();
                // a margin above the rounding of Γ (Γ(1) evaluates to 1 − 2.2e-16, which let
                // A = β, α = 1, i.e. ∫R = 1 and a zero long-term stiffness, through)
                if int.is_nan() || int >= 1.0 - 1e-12 {
                    return self.err(
                        Some(m.span()),
                        &key,
                        format!("∫R = A·Γ(alpha)·beta^(−alpha) = {av}·{:.6}·{be}^(−{al}) = {int:.6} must be < 1 (the long-term stiffness would not be positive): lower A or raise beta", crate::kernel::gamma(al)),
                    );
                }
                k
            }
            other => {
                return self.err(
                    Some(r.kernel.span()),
                    &format!("{key}.kernel"),
                    format!(
                        "unknown kernel \"{other}\": {}",
                        one_of(other, &["rzhanitsyn-koltunov", "elastic"])
                    ),
                );
            }
        };
        Ok(Material {
            name: name.to_string(),
            kernel,
        })
    }

    fn absorber(
        &self,
        i: usize,
        a: &Spanned<RawAbsorber>,
        materials: &[Material],
        mat_names: &[String],
    ) -> Res<Absorber> {
        let key = format!("absorber[{}]", i + 1);
        let r = a.get_ref();
        let name = self.name(
            r.name.as_ref(),
            &format!("{key}.name"),
            format!("absorber{}", i + 1),
        )?;
        let at = self.finite3(&r.at, &format!("{key}.at"))?;
        let axis = self.axis(&r.axis, &format!("{key}.axis"))?;
        let material = self.material(r.material.as_ref(), mat_names, &format!("{key}.material"))?;
        let kernel = material.map_or(RelaxationKernel::Elastic, |m| materials[m].kernel);
        let masses = r.mass.get_ref();
        if masses.is_empty() {
            return self.err(
                Some(r.mass.span()),
                &format!("{key}.mass"),
                "give one mass per stage, e.g. [9.0] or [4.5, 4.5] (kg)",
            );
        }
        if let Some(m) = masses.iter().find(|m| !(m.is_finite() && **m > 0.0)) {
            return self.err(
                Some(r.mass.span()),
                &format!("{key}.mass"),
                format!("every stage mass must be finite and > 0 kg, got {m}"),
            );
        }
        let n = masses.len();
        let check_len = |v: &Spanned<Vec<f64>>, k: &str| -> Res<()> {
            if v.get_ref().len() != n {
                return self.err(
                    Some(v.span()),
                    &format!("{key}.{k}"),
                    format!(
                        "`{k}` has {} values but `mass` has {n} stages: give one value per stage",
                        v.get_ref().len()
                    ),
                );
            }
            Ok(())
        };
        let tunings: Vec<(f64, StageTuning)> = match (&r.tuned_hz, &r.stiffness) {
            (Some(_), Some(s)) => return self.err(Some(s.span()), &format!("{key}.stiffness"), "give either `tuned_hz` or `stiffness`, not both"),
            (None, None) => return self.err(Some(a.span()), &format!("{key}.tuned_hz"), "missing: give `tuned_hz = [..]` (Hz) or `stiffness = [..]` (N/m), one value per stage"),
            (Some(t), None) => {
                check_len(t, "tuned_hz")?;
                let mut v = Vec::new();
                for (f, m) in t.get_ref().iter().zip(masses) {
                    if !(f.is_finite() && *f > 0.0) {
                        return self.err(Some(t.span()), &format!("{key}.tuned_hz"), format!("tuning frequencies must be finite and > 0 Hz, got {f}"));
                    }
                    v.push((tuned_stiffness(&kernel, *m, *f), StageTuning::TunedHz(*f)));
                }
                v
            }
            (None, Some(s)) => {
                check_len(s, "stiffness")?;
                if let Some(k) = s.get_ref().iter().find(|k| !(k.is_finite() && **k > 0.0)) {
                    return self.err(Some(s.span()), &format!("{key}.stiffness"), format!("stage stiffness must be finite and > 0 N/m, got {k}"));
                }
                s.get_ref().iter().map(|k| (*k, StageTuning::Stiffness)).collect()
            }
        };
        let damping = match &r.damping {
            Some(d) => {
                check_len(d, "damping")?;
                if let Some(x) = d.get_ref().iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
                    return self.err(
                        Some(d.span()),
                        &format!("{key}.damping"),
                        format!("stage damping must be finite and >= 0 N·s/m, got {x}"),
                    );
                }
                d.get_ref().clone()
            }
            None => vec![0.0; n],
        };
        let stages = masses
            .iter()
            .zip(tunings)
            .zip(damping)
            .map(|((m, (k, t)), d)| AbsorberStage {
                mass: *m,
                stiffness: k,
                damping: d,
                tuning: t,
            })
            .collect();
        Ok(Absorber {
            name,
            at,
            axis,
            stages,
            material,
        })
    }

    fn force(&self, i: usize, f: &Spanned<RawForce>) -> Res<Force> {
        let key = format!("force[{}]", i + 1);
        let r = f.get_ref();
        let name = self.name(
            r.name.as_ref(),
            &format!("{key}.name"),
            format!("force{}", i + 1),
        )?;
        let at = self.finite3(&r.at, &format!("{key}.at"))?;
        let phase_deg = match &r.phase_deg {
            Some(p) if !p.get_ref().is_finite() => {
                return self.err(
                    Some(p.span()),
                    &format!("{key}.phase_deg"),
                    "the phase must be finite (degrees)",
                )
            }
            Some(p) => *p.get_ref(),
            None => 0.0,
        };
        let order = match &r.order {
            Some(o) if !(1..=1000).contains(o.get_ref()) => {
                return self.err(
                    Some(o.span()),
                    &format!("{key}.order"),
                    format!(
                        "order must be a whole number from 1 to 1000, got {}",
                        o.get_ref()
                    ),
                )
            }
            Some(o) => *o.get_ref() as u32,
            None => 1,
        };
        let not_for = |v: Option<Range<usize>>, k: &str, kind: &str, hint: &str| -> Res<()> {
            match v {
                Some(s) => self.err(
                    Some(s),
                    &format!("{key}.{k}"),
                    format!("`{k}` is not used by kind = \"{kind}\" ({hint})"),
                ),
                None => Ok(()),
            }
        };
        let kind = match r.kind.get_ref().as_str() {
            "harmonic" => {
                let hint = "a harmonic force takes `direction` and `amplitude`";
                not_for(r.axis.as_ref().map(Spanned::span), "axis", "harmonic", hint)?;
                not_for(
                    r.mass_radius.as_ref().map(Spanned::span),
                    "mass_radius",
                    "harmonic",
                    hint,
                )?;
                not_for(
                    r.reference.as_ref().map(Spanned::span),
                    "reference",
                    "harmonic",
                    hint,
                )?;
                let Some(d) = &r.direction else {
                    return self.err(Some(f.span()), &format!("{key}.direction"), "missing: the direction of a harmonic force (\"x\", \"y\", \"z\" or a vector)");
                };
                let Some(amp) = &r.amplitude else {
                    return self.err(
                        Some(f.span()),
                        &format!("{key}.amplitude"),
                        "missing: the amplitude of a harmonic force in N",
                    );
                };
                let amplitude = *amp.get_ref();
                if !(amplitude.is_finite() && amplitude >= 0.0) {
                    return self.err(
                        Some(amp.span()),
                        &format!("{key}.amplitude"),
                        format!("the amplitude must be finite and >= 0 N, got {amplitude}"),
                    );
                }
                ForceKind::Harmonic {
                    direction: self.axis(d, &format!("{key}.direction"))?,
                    amplitude,
                }
            }
            "unbalance" => {
                let hint = "an unbalance takes `axis`, `mass_radius` and optionally `reference`";
                not_for(
                    r.direction.as_ref().map(Spanned::span),
                    "direction",
                    "unbalance",
                    hint,
                )?;
                not_for(
                    r.amplitude.as_ref().map(Spanned::span),
                    "amplitude",
                    "unbalance",
                    hint,
                )?;
                let Some(ax) = &r.axis else {
                    return self.err(
                        Some(f.span()),
                        &format!("{key}.axis"),
                        "missing: the rotor axis of an unbalance (\"x\", \"y\", \"z\" or a vector)",
                    );
                };
                let Some(u) = &r.mass_radius else {
                    return self.err(
                        Some(f.span()),
                        &format!("{key}.mass_radius"),
                        "missing: the unbalance mass × radius in kg·m",
                    );
                };
                let mass_radius = *u.get_ref();
                if !(mass_radius.is_finite() && mass_radius >= 0.0) {
                    return self.err(
                        Some(u.span()),
                        &format!("{key}.mass_radius"),
                        format!("mass_radius must be finite and >= 0 kg·m, got {mass_radius}"),
                    );
                }
                let axis = self.axis(ax, &format!("{key}.axis"))?;
                let e1 = match &r.reference {
                    Some(rf) => {
                        let v = self.axis(rf, &format!("{key}.reference"))?;
                        let p = v - axis * axis.dot(&v);
                        if p.norm() < 1e-9 {
                            return self.err(Some(rf.span()), &format!("{key}.reference"), "the reference direction is parallel to the rotor axis: it must have a component normal to the axis");
                        }
                        p.normalize()
                    }
                    None => default_reference(&axis),
                };
                ForceKind::Unbalance {
                    axis,
                    e1,
                    mass_radius,
                }
            }
            other => {
                return self.err(
                    Some(r.kind.span()),
                    &format!("{key}.kind"),
                    format!(
                        "unknown force kind \"{other}\": {}",
                        one_of(other, &["harmonic", "unbalance"])
                    ),
                )
            }
        };
        Ok(Force {
            name,
            at,
            kind,
            phase_rad: phase_deg.to_radians(),
            order,
        })
    }

    fn rotor(&self, r: &Spanned<RawRotor>) -> Res<Rotor> {
        let raw = r.get_ref();
        match (&raw.speed_hz, &raw.run_up) {
            (Some(_), Some(u)) => self.err(
                Some(u.span()),
                "rotor.run_up",
                "give either `speed_hz` or `run_up`, not both",
            ),
            (None, None) => self.err(
                Some(r.span()),
                "rotor",
                "give `speed_hz = ..` or `run_up = { from_hz = .., to_hz = .., duration_s = .. }`",
            ),
            (Some(s), None) => Ok(Rotor::Constant {
                speed_hz: self.positive(s, "rotor.speed_hz", "the rotor speed (Hz)")?,
            }),
            (None, Some(u)) => {
                let u = u.get_ref();
                Ok(Rotor::RunUp {
                    from_hz: self.positive(
                        &u.from_hz,
                        "rotor.run_up.from_hz",
                        "the start speed (Hz)",
                    )?,
                    to_hz: self.positive(&u.to_hz, "rotor.run_up.to_hz", "the final speed (Hz)")?,
                    duration_s: self.positive(
                        &u.duration_s,
                        "rotor.run_up.duration_s",
                        "the run-up duration (s)",
                    )?,
                })
            }
        }
    }

    fn response(&self, r: Option<&Spanned<RawResponse>>) -> Res<ResponseGrid> {
        let mut g = ResponseGrid {
            from_hz: 1.0,
            to_hz: 100.0,
            points: 991,
        };
        let Some(r) = r else { return Ok(g) };
        let raw = r.get_ref();
        if let Some(f) = &raw.from_hz {
            g.from_hz = self.positive(f, "response.from_hz", "the lowest frequency (Hz)")?;
        }
        if let Some(f) = &raw.to_hz {
            g.to_hz = self.positive(f, "response.to_hz", "the highest frequency (Hz)")?;
        }
        if let Some(p) = &raw.points {
            if !(1..=10_000_000).contains(p.get_ref()) {
                return self.err(
                    Some(p.span()),
                    "response.points",
                    format!(
                        "points must be a whole number from 1 to 10000000, got {}",
                        p.get_ref()
                    ),
                );
            }
            g.points = *p.get_ref() as usize;
        }
        if g.to_hz < g.from_hz {
            // point at the value given in the file (to_hz, else from_hz)
            let at = raw
                .to_hz
                .as_ref()
                .or(raw.from_hz.as_ref())
                .map(Spanned::span);
            return self.err(
                at,
                "response.to_hz",
                format!("to_hz = {} must be >= from_hz = {}", g.to_hz, g.from_hz),
            );
        }
        Ok(g)
    }

    fn time(&self, t: Option<&Spanned<RawTime>>, rotor: &Rotor) -> Res<TimeSettings> {
        let mut s = TimeSettings {
            dt: 1e-4,
            duration: match rotor {
                Rotor::RunUp { duration_s, .. } => duration_s + 10.0,
                Rotor::Constant { .. } => 10.0,
            },
            history: HistoryChoice::Fast,
            tolerance: 1e-10,
            every: 10,
        };
        let Some(t) = t else { return Ok(s) };
        let raw = t.get_ref();
        if let Some(v) = &raw.dt {
            s.dt = self.positive(v, "time.dt", "the time step (s)")?;
        }
        if let Some(v) = &raw.duration {
            s.duration = self.positive(v, "time.duration", "the simulated duration (s)")?;
        }
        if let Some(h) = &raw.history {
            s.history = match h.get_ref().as_str() {
                "fast" => HistoryChoice::Fast,
                "direct" => HistoryChoice::Direct,
                other => {
                    return self.err(
                        Some(h.span()),
                        "time.history",
                        format!(
                            "unknown history \"{other}\": {}",
                            one_of(other, &["fast", "direct"])
                        ),
                    )
                }
            };
        }
        if let Some(v) = &raw.tolerance {
            let x = *v.get_ref();
            if !(x.is_finite() && x > 1e-15 && x < 0.1) {
                return self.err(Some(v.span()), "time.tolerance", format!("tolerance must satisfy 1e-15 < tolerance < 0.1 (relative kernel error of the fast history, default 1e-10), got {x}"));
            }
            s.tolerance = x;
        }
        if let Some(v) = &raw.every {
            if !(1..=1_000_000_000).contains(v.get_ref()) {
                return self.err(
                    Some(v.span()),
                    "time.every",
                    format!("every must be a whole number >= 1, got {}", v.get_ref()),
                );
            }
            s.every = *v.get_ref() as usize;
        }
        Ok(s)
    }
}

/// Default `e₁` of an unbalance: the coordinate axis with the smallest component along the
/// rotor axis (the first on a tie), projected onto the plane normal to it.
pub fn default_reference(axis: &Vector3<f64>) -> Vector3<f64> {
    let mut best = 0;
    for i in 1..3 {
        if axis[i].abs() < axis[best].abs() {
            best = i;
        }
    }
    let e = Vector3::ith(best, 1.0);
    (e - axis * axis.dot(&e)).normalize()
}
