//! Frequency response functions per unit force (SPEC §1 "FRF per unit force"; issue 21 item 3):
//! what a hammer or shaker test measures, to compare with it.
//!
//! A unit harmonic force `n e^{−iωt}` (1 N along the body axis `n` at the input point `r_in`)
//! enters as `g = [B(r_in)ᵀ n; 0]`; the response is `D(ω) Q = g`, and at an output point
//! `r_out` along axis `a`:
//! * **receptance** `H(ω) = (B(r_out) Q)_a`, m/N (the dynamic compliance);
//! * **mobility** `−iω H`, (m/s)/N (the time factor `e^{−iωt}` makes `d/dt` a factor `−iω`);
//! * **accelerance** `−ω² H`, (m/s²)/N (the inertance);
//! * **force transmissibility** along body axis a: the total force of the supports on the
//!   foundation per newton applied, `T_a(ω) = Σ_{e along a} (c0_e [1 − F_m(ω)] − iω d_e) b_eᵀ Q`
//!   (dimensionless; the same rows as the `foundation.<axis>.force_n` column of a response).
//!
//! `D(ω)` is complex symmetric (M, C and every `K_m` are symmetric and `F_m` is a scalar per
//! material), so the FRFs are reciprocal: the receptance from input (i, a) to output (j, b)
//! equals that from (j, b) to (i, a).
//!
//! Inputs and outputs are observed points (`[[observe]]`): where a test puts its hammer and
//! accelerometers. Columns are found by [`ChannelId`] (`Measure::Frf` magnitude,
//! `Measure::FrfPhase` phase in degrees, of `Quantity::Displacement` = receptance,
//! `Velocity` = mobility, `Acceleration` = accelerance at a point, `Force` = transmissibility
//! at the foundation).

use nalgebra::DVector;
use num_complex::Complex64;
use rayon::prelude::*;

use super::channels::Channels;
use super::response::{Column, FrequencyWorkspace};
use crate::channel::{ChannelId, ChannelKind, Dof, Measure, Quantity};
use crate::model::Model;

/// Where the unit force acts: an observed point (its index in the case's `[[observe]]`) and a
/// body axis (x, y or z).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ForceInput {
    /// Index of the observed point.
    pub point: usize,
    /// The force's direction.
    pub axis: Dof,
}

/// Why an input cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrfError {
    /// No observed point of that name.
    #[error("no observed point \"{name}\"; valid: {valid}")]
    UnknownPoint {
        /// The name given.
        name: String,
        /// The case's observed points.
        valid: String,
    },
    /// Not a translation axis.
    #[error("axis \"{0}\" is not a direction of force; valid: x, y, z")]
    Axis(String),
    /// Not a foundation coordinate.
    #[error("\"{0}\" is not a coordinate of foundation motion; valid: x, y, z, rx, ry, rz")]
    BaseAxis(String),
    /// Not `POINT:AXIS`.
    #[error("\"{0}\" is not POINT:AXIS (an observed point and x, y or z, e.g. paw1:x)")]
    Syntax(String),
}

impl ForceInput {
    /// `POINT:AXIS` (e.g. `paw1:x`) against the model's observed points.
    pub fn parse(model: &Model, text: &str) -> Result<ForceInput, FrfError> {
        let (name, axis) = text
            .rsplit_once(':')
            .ok_or_else(|| FrfError::Syntax(text.to_string()))?;
        let point = model
            .observers()
            .iter()
            .position(|o| o.name == name)
            .ok_or_else(|| FrfError::UnknownPoint {
                name: name.to_string(),
                valid: if model.observers().is_empty() {
                    "none: the case has no [[observe]] point".into()
                } else {
                    model
                        .observers()
                        .iter()
                        .map(|o| o.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                },
            })?;
        let axis = match axis {
            "x" => Dof::X,
            "y" => Dof::Y,
            "z" => Dof::Z,
            other => return Err(FrfError::Axis(other.to_string())),
        };
        Ok(ForceInput { point, axis })
    }

    /// `g = [B(r_in)ᵀ n; 0]`: the generalised force of 1 N.
    pub fn load_vector(&self, model: &Model) -> DVector<Complex64> {
        let map = &model.observers()[self.point].map;
        let row = map.row(self.axis as usize);
        DVector::from_iterator(model.dim(), row.iter().map(|&v| Complex64::new(v, 0.0)))
    }

    /// `<point>:<axis>`.
    pub fn name(&self, model: &Model) -> String {
        format!(
            "{}:{}",
            model.observers()[self.point].name,
            self.axis.name()
        )
    }
}

/// The FRFs of one input at every frequency (module docs).
#[derive(Debug, Clone)]
pub struct FrfTable {
    /// The input.
    pub input: ForceInput,
    /// Excitation frequencies (Hz).
    pub frequencies: Vec<f64>,
    /// Receptance (m/N) of every observed point and axis: `(point, axis, values)`.
    pub receptance: Vec<(usize, Dof, Vec<Complex64>)>,
    /// Force transmissibility of every foundation axis along which a support acts.
    pub transmissibility: Vec<(Dof, Vec<Complex64>)>,
}

/// Solve the FRFs of `input` at `freqs` (Hz), in parallel. A singular `D` (an undamped
/// resonance hit exactly) gives non-finite values for that frequency.
pub fn solve_frf(model: &Model, freqs: &[f64], input: ForceInput) -> FrfTable {
    let g = input.load_vector(model);
    let ch = Channels::new(model);
    let picked: Vec<usize> = (0..ch.len())
        .filter(|&j| {
            matches!(
                ch.kinds[j],
                ChannelKind::ObservedPoint | ChannelKind::FoundationForce
            )
        })
        .collect();
    let rows: Vec<Vec<Complex64>> = freqs
        .par_iter()
        .map_init(
            || FrequencyWorkspace::new(model),
            |ws, &f| {
                let w = 2.0 * std::f64::consts::PI * f;
                match ws.solve_rhs(model, f, &g) {
                    Some(q) => {
                        let y = ch.complex(model, w, &q);
                        picked.iter().map(|&j| y[j]).collect()
                    }
                    None => vec![Complex64::new(f64::INFINITY, 0.0); picked.len()],
                }
            },
        )
        .collect();
    let column = |k: usize| rows.iter().map(|r| r[k]).collect::<Vec<_>>();
    let mut receptance = Vec::new();
    let mut transmissibility = Vec::new();
    for (k, &j) in picked.iter().enumerate() {
        let id = ch.ids[j];
        let axis = id.axis.expect("points and foundation axes have an axis");
        match id.element {
            crate::channel::Element::Point(p) => receptance.push((p, axis, column(k))),
            _ => transmissibility.push((axis, column(k))),
        }
    }
    FrfTable {
        input,
        frequencies: freqs.to_vec(),
        receptance,
        transmissibility,
    }
}

/// The columns of a table of complex values per unit input: `f_hz`, then for every
/// `(id, values)` the magnitude (measure `m.0`) and the phase in degrees (`m.1`).
pub(crate) fn transfer_columns(
    model: &Model,
    frequencies: &[f64],
    m: (Measure, Measure),
    rows: impl IntoIterator<Item = (ChannelId, Vec<Complex64>)>,
) -> Vec<Column> {
    let mut out = vec![Column::of(
        model,
        ChannelId::FREQUENCY,
        frequencies.to_vec(),
    )];
    for (id, v) in rows {
        out.push(Column::of(
            model,
            id.measured(m.0),
            v.iter().map(|z| z.norm()).collect(),
        ));
        out.push(Column::of(
            model,
            id.measured(m.1),
            v.iter().map(|z| z.arg().to_degrees()).collect(),
        ));
    }
    out
}

/// The largest finite magnitude of `v` and its index (`(0, 0.0)` when there is none).
pub fn peak(v: &[Complex64]) -> (usize, f64) {
    v.iter()
        .map(|z| z.norm())
        .enumerate()
        .filter(|(_, m)| m.is_finite())
        .fold((0, 0.0), |acc, (k, m)| if m > acc.1 { (k, m) } else { acc })
}

/// The factor that turns a receptance into `quantity` per newton at circular frequency ω:
/// 1 (displacement), `−iω` (velocity: mobility), `−ω²` (acceleration: accelerance).
pub fn derivative_factor(quantity: Quantity, omega: f64) -> Complex64 {
    match quantity {
        Quantity::Velocity => Complex64::new(0.0, -omega),
        Quantity::Acceleration => Complex64::new(-omega * omega, 0.0),
        _ => Complex64::new(1.0, 0.0),
    }
}

impl FrfTable {
    /// The FRF of observed point `point` along `axis` as `quantity` per newton (receptance,
    /// mobility, accelerance: module docs), complex, one per frequency.
    pub fn point(&self, point: usize, axis: Dof, quantity: Quantity) -> Option<Vec<Complex64>> {
        let (_, _, h) = self
            .receptance
            .iter()
            .find(|(p, a, _)| *p == point && *a == axis)?;
        Some(
            self.frequencies
                .iter()
                .zip(h)
                .map(|(f, h)| h * derivative_factor(quantity, 2.0 * std::f64::consts::PI * f))
                .collect(),
        )
    }

    /// The table's columns (magnitude, then phase in degrees): `f_hz`; per observed point and
    /// axis receptance, mobility and accelerance; per foundation axis the force
    /// transmissibility (names: [`crate::channel`], `Measure::Frf` / `Measure::FrfPhase`).
    pub fn columns(&self, model: &Model) -> Vec<Column> {
        let points = self.receptance.iter().flat_map(|(p, axis, _)| {
            [
                Quantity::Displacement,
                Quantity::Velocity,
                Quantity::Acceleration,
            ]
            .map(|q| {
                let v = self.point(*p, *axis, q).expect("a receptance of the table");
                (ChannelId::point(*p, q, *axis), v)
            })
        });
        let foundation = self
            .transmissibility
            .iter()
            .map(|(axis, v)| (ChannelId::foundation_force(*axis), v.clone()));
        transfer_columns(
            model,
            &self.frequencies,
            (Measure::Frf, Measure::FrfPhase),
            points.chain(foundation),
        )
    }
}
