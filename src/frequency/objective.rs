//! What `tune` minimises (SPEC §2 absorber tuning): the largest level, over a band, of a set
//! of observed channels (point and axis) in one quantity.
//!
//! For a displacement amplitude `|d|` at circular frequency ω the quantity's amplitude is
//! `|d| ω^p` (p = 0 displacement, 1 velocity, 2 acceleration), and its level
//! `20 log10(a / a0)` with the case's amplitude convention (peak or RMS) and the ISO 1683
//! references: acceleration the case's `[levels] reference_accel` (default 1e−6 m/s²),
//! velocity 1e−9 m/s, displacement 1e−12 m.

use nalgebra::DVector;
use num_complex::Complex64;

use super::response::FrequencyWorkspace;
use crate::model::{LevelReference, Model};

/// Which motion is judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Quantity {
    /// Displacement (dB re 1e−12 m).
    Displacement,
    /// Velocity (dB re 1e−9 m/s).
    Velocity,
    /// Acceleration (dB re the case's reference).
    #[default]
    Acceleration,
}

impl Quantity {
    /// `displacement`, `velocity` or `acceleration`.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Displacement => "displacement",
            Quantity::Velocity => "velocity",
            Quantity::Acceleration => "acceleration",
        }
    }

    /// The quantity of a name.
    pub fn from_name(s: &str) -> Option<Quantity> {
        [
            Quantity::Displacement,
            Quantity::Velocity,
            Quantity::Acceleration,
        ]
        .into_iter()
        .find(|q| q.name() == s)
    }

    /// The level reference of this quantity for a case's levels (same peak/RMS convention).
    pub fn reference(self, levels: &LevelReference) -> LevelReference {
        LevelReference {
            reference_accel: match self {
                Quantity::Displacement => 1e-12,
                Quantity::Velocity => 1e-9,
                Quantity::Acceleration => levels.reference_accel,
            },
            peak: levels.peak,
        }
    }

    /// A statement of the level's reference.
    pub fn describe(self, levels: &LevelReference) -> String {
        let r = self.reference(levels);
        let unit = match self {
            Quantity::Displacement => "m",
            Quantity::Velocity => "m/s",
            Quantity::Acceleration => "m/s^2",
        };
        format!(
            "dB re {:e} {unit}, {} {}",
            r.reference_accel,
            if r.peak { "peak" } else { "rms" },
            self.name()
        )
    }

    /// `ω^p`.
    fn factor(self, omega: f64) -> f64 {
        match self {
            Quantity::Displacement => 1.0,
            Quantity::Velocity => omega,
            Quantity::Acceleration => omega * omega,
        }
    }
}

/// The channels and quantity of the objective.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Objective {
    /// `(observed point, axis 0..3)`; `None` = every point along every axis.
    pub channels: Option<Vec<(usize, usize)>>,
    /// The quantity judged.
    pub quantity: Quantity,
}

impl Objective {
    /// The channels of a model this objective judges.
    pub fn channels_of(&self, model: &Model) -> Vec<(usize, usize)> {
        match &self.channels {
            Some(c) => c.clone(),
            None => (0..model.observers.len())
                .flat_map(|p| (0..3).map(move |a| (p, a)))
                .collect(),
        }
    }

    /// Level of every judged channel at one excitation frequency for the loads of `order`
    /// (`None` where `D(ω)` is singular).
    pub fn levels_at(
        &self,
        model: &Model,
        ws: &mut FrequencyWorkspace,
        f_hz: f64,
        order: u32,
    ) -> Option<Vec<f64>> {
        let (q, _) = ws.observed_log_det(model, f_hz, order)?;
        Some(self.levels_of(model, f_hz, &q))
    }

    /// Level of every judged channel of the response `q` at excitation frequency `f_hz`
    /// (`q` over all coordinates, or over the body coordinates alone, which hold every
    /// observed point: [`FrequencyWorkspace::observed_log_det`]).
    fn levels_of(&self, model: &Model, f_hz: f64, q: &DVector<Complex64>) -> Vec<f64> {
        let w = 2.0 * std::f64::consts::PI * f_hz;
        let reference = self.quantity.reference(&model.levels);
        self.channels_of(model)
            .into_iter()
            .map(|(p, ax)| {
                let map = &model.observers[p].map;
                let mut d = Complex64::new(0.0, 0.0);
                for (c, qc) in q.iter().enumerate() {
                    d += qc * map[(ax, c)];
                }
                reference.level_db(d.norm() * self.quantity.factor(w))
            })
            .collect()
    }

    /// The largest of `levels` and its `(point, axis)`.
    fn max_of(&self, model: &Model, levels: Vec<f64>) -> (f64, usize, usize) {
        let mut best = (f64::NEG_INFINITY, 0, 0);
        for ((p, a), l) in self.channels_of(model).into_iter().zip(levels) {
            if l > best.0 {
                best = (l, p, a);
            }
        }
        best
    }

    /// [`Objective::max_level_at`], and `ln|det D(ω)|` there from the same factorisation
    /// (`−∞` where `D` is singular: the level is then `+∞`).
    pub(crate) fn max_level_and_log_det_at(
        &self,
        model: &Model,
        ws: &mut FrequencyWorkspace,
        f_hz: f64,
        order: u32,
    ) -> ((f64, usize, usize), f64) {
        match ws.observed_log_det(model, f_hz, order) {
            Some((q, log_det)) => (self.max_of(model, self.levels_of(model, f_hz, &q)), log_det),
            None => ((f64::INFINITY, 0, 0), f64::NEG_INFINITY),
        }
    }

    /// The largest judged level at one excitation frequency and its `(point, axis)`.
    pub fn max_level_at(
        &self,
        model: &Model,
        ws: &mut FrequencyWorkspace,
        f_hz: f64,
        order: u32,
    ) -> (f64, usize, usize) {
        self.max_level_and_log_det_at(model, ws, f_hz, order).0
    }
}
