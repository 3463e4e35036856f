//! Absorber tuning by minimax (SPEC §2): move the tuning of all absorbers together (the
//! reference tuning, [`Case::retuned`]) and find the tuning that minimises the largest level
//! over a band of excitation frequencies at the observed points (every point, every axis).
//!
//! The band maximum `L_max(f_t) = max_{f ∈ band} max_{points, axes} L(f)` is found reliably:
//! levels on a grid fine enough to resolve the narrowest resonance (step ≤ band/400), plus the
//! band edges and the real parts of every complex natural frequency inside the band as
//! candidates; every local maximum is then refined by golden-section search between its grid
//! neighbours. The outer minimisation samples the search range (the reported curve) and refines
//! the best sample by golden-section search on its bracket.

use super::modes::{complex_modes, ModeSettings};
pub(crate) use super::objective::{Objective, Quantity};
use super::response::FrequencyWorkspace;
use crate::model::{Case, CaseError, Model};

/// Parameters of the tuning search (defaults in [`TuneSettings::default`]).
#[derive(Debug, Clone)]
pub struct TuneSettings {
    /// What is minimised: which observed channels, which quantity (default: every point and
    /// axis, acceleration level).
    pub objective: Objective,
    /// Grid points over the band (default 401) before refinement.
    pub band_points: usize,
    /// Samples of the search range for the reported curve (default 81).
    pub curve_points: usize,
    /// Relative tolerance of golden-section refinements in frequency (default 1e−9).
    pub rel_tol: f64,
}

impl Default for TuneSettings {
    fn default() -> Self {
        TuneSettings {
            objective: Objective::default(),
            band_points: 401,
            curve_points: 81,
            rel_tol: 1e-9,
        }
    }
}

/// The largest level over a band and where it is.
#[derive(Debug, Clone, PartialEq)]
pub struct BandMaximum {
    /// The largest level (dB).
    pub level_db: f64,
    /// Excitation frequency where it occurs (Hz).
    pub f_hz: f64,
    /// Observed point and axis (0 = x, 1 = y, 2 = z).
    pub point: usize,
    /// Axis of that point (0 = x, 1 = y, 2 = z).
    pub axis: usize,
}

/// Largest acceleration level over all observed points and axes at one excitation
/// frequency, for the loads of `order`.
pub fn max_level_at(
    model: &Model,
    ws: &mut FrequencyWorkspace,
    f_hz: f64,
    order: u32,
) -> (f64, usize, usize) {
    Objective::default().max_level_at(model, ws, f_hz, order)
}

/// `n ≥ 2` evenly spaced values from `lo` to `hi` inclusive.
pub(crate) fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let n = n.max(2);
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// Golden-section search for the maximum of `g` on `[a, b]`.
pub(crate) fn golden_max(
    mut a: f64,
    mut b: f64,
    rel_tol: f64,
    mut g: impl FnMut(f64) -> f64,
) -> (f64, f64) {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let mut x1 = b - r * (b - a);
    let mut x2 = a + r * (b - a);
    let (mut g1, mut g2) = (g(x1), g(x2));
    while (b - a) > rel_tol * (a.abs() + b.abs()) {
        if g1 < g2 {
            a = x1;
            x1 = x2;
            g1 = g2;
            x2 = a + r * (b - a);
            g2 = g(x2);
        } else {
            b = x2;
            x2 = x1;
            g2 = g1;
            x1 = b - r * (b - a);
            g1 = g(x1);
        }
    }
    if g1 > g2 {
        (x1, g1)
    } else {
        (x2, g2)
    }
}

/// The largest level over `[lo, hi]` (Hz of excitation) of a model.
pub fn band_maximum(
    model: &Model,
    lo: f64,
    hi: f64,
    order: u32,
    settings: &TuneSettings,
) -> BandMaximum {
    let mut ws = FrequencyWorkspace::new(model);
    let n = settings.band_points.max(3);
    let mut grid = linspace(lo, hi, n);
    if let Ok(modes) = complex_modes(model, &ModeSettings::default()) {
        for m in modes {
            // resonance peaks lie near the real parts of the roots (excitation frequency axis)
            let f = m.f_hz();
            if f > lo && f < hi {
                grid.push(f);
            }
        }
    }
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let vals: Vec<(f64, usize, usize)> = grid
        .iter()
        .map(|&f| settings.objective.max_level_at(model, &mut ws, f, order))
        .collect();
    let mut best = BandMaximum {
        level_db: f64::NEG_INFINITY,
        f_hz: lo,
        point: 0,
        axis: 0,
    };
    for i in 0..grid.len() {
        let v = vals[i].0;
        let left = if i > 0 {
            vals[i - 1].0
        } else {
            f64::NEG_INFINITY
        };
        let right = if i + 1 < grid.len() {
            vals[i + 1].0
        } else {
            f64::NEG_INFINITY
        };
        let (f, l) = if v >= left && v >= right && i > 0 && i + 1 < grid.len() {
            golden_max(grid[i - 1], grid[i + 1], settings.rel_tol, |f| {
                settings.objective.max_level_at(model, &mut ws, f, order).0
            })
        } else {
            (grid[i], v)
        };
        let (l, f) = if l >= v { (l, f) } else { (v, grid[i]) };
        if l > best.level_db {
            let (_, p, a) = settings.objective.max_level_at(model, &mut ws, f, order);
            best = BandMaximum {
                level_db: l,
                f_hz: f,
                point: p,
                axis: a,
            };
        }
    }
    best
}

/// Result of a tuning search.
#[derive(Debug, Clone)]
pub struct TuningResult {
    /// `(tuned_hz, max_level_db)` over the search range.
    pub curve: Vec<(f64, f64)>,
    /// The optimal reference tuning (Hz).
    pub optimum_hz: f64,
    /// The band maximum at the optimum.
    pub optimum: BandMaximum,
    /// Largest minus smallest band maximum over the curve (dB): below
    /// [`super::robust::FLAT_DB`] the objective is insensitive to tuning and the optimum is
    /// arbitrary.
    pub spread_db: f64,
}

impl TuningResult {
    /// Whether the band maximum is flat over the search (insensitive to tuning).
    pub fn is_flat(&self) -> bool {
        self.spread_db < super::robust::FLAT_DB
    }
}

/// Minimax tuning of all absorbers together over a band of rotor speeds (Hz); the loads of
/// `order` excite at `order ×` the speed. Fails only if a retuned case does not assemble.
pub fn tune(
    case: &Case,
    band: (f64, f64),
    search: (f64, f64),
    order: u32,
    settings: &TuneSettings,
) -> Result<TuningResult, CaseError> {
    let band = (band.0 * order as f64, band.1 * order as f64);
    use rayon::prelude::*;
    // A retuned case differs from the valid one only in its stage stiffnesses
    // c0 = m ω_t² / Re[1 − F(ω_t)], with 1 − ∫R ≤ Re[1 − F] ≤ 1 + ∫R: finite and positive,
    // and largest at the top of the search range. The assembled model is checked at both ends
    // of the range; every tuning searched lies between them.
    Model::build(&case.retuned(search.0))?;
    Model::build(&case.retuned(search.1))?;
    let eval = |ft: f64| {
        let m = Model::assemble(&case.retuned(ft));
        band_maximum(&m, band.0, band.1, order, settings)
    };
    let n = settings.curve_points.max(3);
    let ts = linspace(search.0, search.1, n);
    let levels: Vec<f64> = ts.par_iter().map(|&t| eval(t).level_db).collect();
    let ib = (0..n)
        .min_by(|&a, &b| levels[a].total_cmp(&levels[b]))
        .unwrap_or(0);
    let (a, b) = (ts[ib.saturating_sub(1)], ts[(ib + 1).min(n - 1)]);
    let (opt, _) = golden_max(a, b, settings.rel_tol.max(1e-7), |t| -eval(t).level_db);
    let opt = if eval(opt).level_db <= levels[ib] {
        opt
    } else {
        ts[ib]
    };
    let mut curve: Vec<(f64, f64)> = ts.into_iter().zip(levels).collect();
    let optimum = eval(opt);
    curve.push((opt, optimum.level_db));
    curve.sort_by(|x, y| x.0.total_cmp(&y.0));
    let hi = curve.iter().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max);
    let lo = curve.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
    Ok(TuningResult {
        curve,
        optimum_hz: opt,
        optimum,
        spread_db: hi - lo,
    })
}
