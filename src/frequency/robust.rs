//! Tuning that survives detuning, and channels tuning cannot reach (SPEC §2 "tune").
//!
//! * **Mistuning.** Real absorbers are off their nominal tuning (manufacture, temperature,
//!   ageing). With `L(t)` the band maximum at reference tuning `t` and a common relative
//!   detuning `|δ| ≤ m`, the worst case is `W(t) = max_{|δ|≤m} L(t (1 + δ))`. The robust
//!   optimum minimises `W`. `W` is evaluated on [`WORST_POINTS`] detunings spread evenly over
//!   `[−m, m]` (ends included). Every sample of the search is screened with
//!   [`SCREEN_POINTS`] detunings, the best few and the nominal optimum are evaluated in full,
//!   and the robust optimum is the best of those — the nominal optimum among them, so its
//!   worst case is never above the nominal one's.
//! * **Reach.** A channel whose band maximum varies by less than [`FLAT_DB`] over the search
//!   range is insensitive to the tuning (the absorbers cannot influence it): it cannot be
//!   tuned, and if it holds the band maximum the objective is flat and any "optimum" would be
//!   arbitrary.

use rayon::prelude::*;

use super::objective::Objective;
use super::response::FrequencyWorkspace;
use super::tuning::{linspace, TuneSettings};
use crate::model::{Case, Model};

/// A band maximum that varies less than this over the search is flat (dB).
pub const FLAT_DB: f64 = 0.1;
/// Detunings at which the worst case of a candidate is evaluated in full.
pub const WORST_POINTS: usize = 41;
/// Detunings at which every sample of the search is screened.
pub const SCREEN_POINTS: usize = 9;

/// The worst band maximum of tuning `t` over common detuning `|δ| ≤ mistune`.
pub fn worst_case(eval: &(dyn Fn(f64) -> f64 + Sync), t: f64, mistune: f64, points: usize) -> f64 {
    linspace(-mistune, mistune, points)
        .into_par_iter()
        .map(|d| eval(t * (1.0 + d)))
        .reduce(|| f64::NEG_INFINITY, f64::max)
}

/// The band maxima of tuning `t` detuned by `−m` and by `+m` (common relative detuning of
/// every absorber): `(eval(t (1 − m)), eval(t (1 + m)))`, the two ends of [`worst_case`]'s
/// interval.
pub fn detuned_pair(eval: &(dyn Fn(f64) -> f64 + Sync), t: f64, m: f64) -> (f64, f64) {
    rayon::join(|| eval(t * (1.0 - m)), || eval(t * (1.0 + m)))
}

/// A robust tuning against the nominal one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustTuning {
    /// The relative common detuning allowed (e.g. 0.02).
    pub mistune: f64,
    /// The nominal optimum (Hz) and its worst case (dB).
    pub nominal_hz: f64,
    /// Worst case of the nominal optimum (dB).
    pub nominal_worst_db: f64,
    /// The robust optimum (Hz).
    pub robust_hz: f64,
    /// Its band maximum at nominal tuning (dB).
    pub robust_level_db: f64,
    /// Its worst case (dB), ≤ `nominal_worst_db`.
    pub robust_worst_db: f64,
}

/// The tuning minimising the worst case over `±mistune`, among the samples `candidates` of the
/// search and the nominal optimum `nominal_hz`.
pub fn robust_tuning(
    eval: &(dyn Fn(f64) -> f64 + Sync),
    candidates: &[f64],
    nominal_hz: f64,
    mistune: f64,
) -> RobustTuning {
    let mut screened: Vec<(f64, f64)> = candidates
        .iter()
        .map(|&t| (t, worst_case(eval, t, mistune, SCREEN_POINTS)))
        .collect();
    screened.sort_by(|a, b| a.1.total_cmp(&b.1));
    let nominal_worst_db = worst_case(eval, nominal_hz, mistune, WORST_POINTS);
    let mut best = (nominal_hz, nominal_worst_db);
    for &(t, _) in screened.iter().take(5) {
        let w = worst_case(eval, t, mistune, WORST_POINTS);
        if w < best.1 {
            best = (t, w);
        }
    }
    RobustTuning {
        mistune,
        nominal_hz,
        nominal_worst_db,
        robust_hz: best.0,
        robust_level_db: eval(best.0),
        robust_worst_db: best.1,
    }
}

/// Channels of the objective whose band maximum (on the band grid) varies by less than
/// [`FLAT_DB`] over `samples` tunings spread over the search range: tuning cannot reach them.
/// `band` is in excitation frequency (Hz).
pub fn unreachable_channels(
    case: &Case,
    band: (f64, f64),
    search: (f64, f64),
    order: u32,
    settings: &TuneSettings,
    samples: usize,
) -> Vec<(usize, usize)> {
    let n = samples.max(2);
    let nb = settings.band_points.max(3);
    let band_grid = linspace(band.0, band.1, nb);
    let per_tuning: Vec<Vec<f64>> = linspace(search.0, search.1, n)
        .into_par_iter()
        .map(|t| {
            let model = Model::assemble(&case.retuned(t));
            let mut ws = FrequencyWorkspace::new(&model);
            let mut maxima: Vec<f64> = Vec::new();
            for &f in &band_grid {
                let levels = settings
                    .objective
                    .levels_at(&model, &mut ws, f, order)
                    .unwrap_or_default();
                if maxima.is_empty() {
                    maxima = levels;
                } else {
                    for (m, l) in maxima.iter_mut().zip(levels) {
                        *m = m.max(l);
                    }
                }
            }
            maxima
        })
        .collect();
    let model = Model::assemble(case);
    let chans = settings.objective.channels_of(&model);
    chans
        .into_iter()
        .enumerate()
        .filter(|&(c, _)| {
            let v: Vec<f64> = per_tuning
                .iter()
                .filter_map(|m| m.get(c).copied())
                .collect();
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            hi - lo < FLAT_DB
        })
        .map(|(_, ch)| ch)
        .collect()
}

/// The objective without the given channels.
pub fn without(objective: &Objective, model: &Model, drop: &[(usize, usize)]) -> Objective {
    Objective {
        channels: Some(
            objective
                .channels_of(model)
                .into_iter()
                .filter(|c| !drop.contains(c))
                .collect(),
        ),
        quantity: objective.quantity,
    }
}

/// [`robust_tuning`] of a case: the band maximum over `band` (rotor speeds, Hz; the loads of
/// `order` excite at `order ×` the speed) as a function of the reference tuning, candidates
/// every sample of the search, `nominal_hz` the nominal optimum. Fails only if a detuned case
/// does not assemble (checked at both ends of the detuned search range).
pub fn robust_tune(
    case: &Case,
    band: (f64, f64),
    search: (f64, f64),
    order: u32,
    settings: &TuneSettings,
    nominal_hz: f64,
    mistune: f64,
) -> Result<RobustTuning, crate::model::CaseError> {
    let k = f64::from(order);
    let band = (band.0 * k, band.1 * k);
    Model::build(&case.retuned(search.0 * (1.0 - mistune)))?;
    Model::build(&case.retuned(search.1 * (1.0 + mistune)))?;
    let eval = |t: f64| {
        let m = Model::assemble(&case.retuned(t));
        super::tuning::band_maximum(&m, band.0, band.1, order, settings).level_db
    };
    let candidates = linspace(search.0, search.1, settings.curve_points.max(3));
    Ok(robust_tuning(&eval, &candidates, nominal_hz, mistune))
}
