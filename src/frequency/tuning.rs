//! Absorber tuning by minimax (SPEC §2): move the tuning of all absorbers together (the
//! reference tuning, [`Case::retuned`]) and find the tuning that minimises the largest level
//! over a band of excitation frequencies at the observed points (every point, every axis).
//!
//! The band maximum `L_max(f_t) = max_{f ∈ band} max_{points, axes} L(f)` is found reliably:
//! levels on a grid fine enough to resolve the narrowest resonance (step ≤ band/400), plus the
//! band edges and the real parts of the complex natural frequencies inside the band as
//! candidates; every local maximum is then refined by golden-section search between its grid
//! neighbours. The outer minimisation samples the search range (the reported curve) and refines
//! the best sample by golden-section search on its bracket.
//!
//! **The in-band roots alone.** A resonance the grid can miss is one narrower than its step,
//! i.e. a root `ω_r = a − ib` of `det D` with `b` below the step, near the real axis. Along the
//! real axis `ln|det D(ω)| = ln|ω − ω_r| + (smooth)` has a dip of depth `ln b` at `a` whatever
//! the load and the observed points (the determinant does not see them), so the grid point
//! nearest such a root is a local minimum of the grid's `ln|det D|`, which the grid's solves
//! give at no extra cost (the determinant of the factorisation). Newton's method on
//! `det D = 0` from each of those minima finds the roots; only those with real part inside the
//! band become candidates. This replaces following every one of the n modes from the elastic
//! start (`complex_modes`, O(n²) a tuning, ≈ 1 s at 276 coordinates) with a few Newton steps a
//! dip: a broad root (b of several grid steps) that leaves no dip is resolved by the grid
//! itself. The dip argument is for an isolated root: two narrow roots within about a grid step
//! of each other can share one dip, and Newton then finds one of them (the tests compare the
//! roots found with the full tracking, `tuning/tests.rs`). Where the model's absorber chains hang by one attachment each (every model of
//! [`Model::build`] with one- and two-mass absorbers), levels and determinant come from the
//! body's Schur complement alone ([`super::attached`]), O(chains) a frequency.

use std::f64::consts::PI;

use num_complex::Complex64;

use super::modes::RootSearch;
#[cfg(test)]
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

/// The largest level over `[lo, hi]` (Hz of excitation) of a model (module docs).
pub fn band_maximum(
    model: &Model,
    lo: f64,
    hi: f64,
    order: u32,
    settings: &TuneSettings,
) -> BandMaximum {
    let mut ws = FrequencyWorkspace::new(model);
    let grid = linspace(lo, hi, settings.band_points.max(3));
    let (vals, log_det): (Vec<(f64, usize, usize)>, Vec<f64>) = grid
        .iter()
        .map(|&f| {
            settings
                .objective
                .max_level_and_log_det_at(model, &mut ws, f, order)
        })
        .unzip();
    let roots = in_band_roots(model, &mut ws, &grid, &log_det, lo, hi);
    let candidates: Vec<f64> = roots.iter().map(|w| w.re / (2.0 * PI)).collect();
    maximum_over(model, &mut ws, grid, vals, &candidates, order, settings)
}

/// The complex natural frequencies with real part inside `(lo, hi)` (Hz) that the grid's
/// `ln|det D|` points to (module docs): Newton's method from every local minimum of
/// `ln|det D|` over the grid, on `det D` itself where the model's chains hang by one
/// attachment each ([`super::attached`]), else (or should that not converge) on the bordered
/// system of the mode tracking ([`RootSearch`]); each root once.
fn in_band_roots(
    model: &Model,
    ws: &mut FrequencyWorkspace,
    grid: &[f64],
    log_det: &[f64],
    lo: f64,
    hi: f64,
) -> Vec<Complex64> {
    let mut search: Option<RootSearch> = None;
    let n = grid.len();
    let mut roots: Vec<Complex64> = Vec::new();
    for i in 0..n {
        let d = log_det[i];
        let dip =
            d.is_finite() && (i == 0 || d <= log_det[i - 1]) && (i + 1 == n || d <= log_det[i + 1]);
        if !dip {
            continue;
        }
        let w0 = 2.0 * PI * grid[i];
        let root = ws
            .attached(model)
            .and_then(|a| a.root_near(model, w0))
            .or_else(|| {
                search
                    .get_or_insert_with(|| RootSearch::new(model))
                    .root_near(w0)
            });
        let Some(w) = root else {
            continue;
        };
        let f = w.re / (2.0 * PI);
        if f > lo && f < hi && !roots.iter().any(|r| (r - w).norm() <= 1e-8 * w.norm()) {
            roots.push(w);
        }
    }
    roots
}

/// The band maximum from the levels `vals` on `grid` (ascending) and the candidate
/// frequencies `candidates` (evaluated here): every local maximum of the merged points is
/// refined by golden-section search between its neighbours.
fn maximum_over(
    model: &Model,
    ws: &mut FrequencyWorkspace,
    grid: Vec<f64>,
    vals: Vec<(f64, usize, usize)>,
    candidates: &[f64],
    order: u32,
    settings: &TuneSettings,
) -> BandMaximum {
    let lo = grid[0];
    let mut points: Vec<(f64, (f64, usize, usize))> = grid.into_iter().zip(vals).collect();
    for &f in candidates {
        points.push((f, settings.objective.max_level_at(model, ws, f, order)));
    }
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    points.dedup_by(|a, b| a.0 == b.0);
    let (grid, vals): (Vec<f64>, Vec<(f64, usize, usize)>) = points.into_iter().unzip();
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
                settings.objective.max_level_at(model, ws, f, order).0
            })
        } else {
            (grid[i], v)
        };
        let (l, f) = if l >= v { (l, f) } else { (v, grid[i]) };
        if l > best.level_db {
            let (_, p, a) = settings.objective.max_level_at(model, ws, f, order);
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

/// The band maximum with the real parts of every complex natural frequency inside the band
/// as candidates, all n modes followed from the elastic start ([`complex_modes`]): what
/// [`band_maximum`] did before it found the in-band roots alone (the reference of its tests).
#[cfg(test)]
pub(crate) fn band_maximum_all_modes(
    model: &Model,
    lo: f64,
    hi: f64,
    order: u32,
    settings: &TuneSettings,
) -> BandMaximum {
    let mut ws = FrequencyWorkspace::new(model);
    let grid = linspace(lo, hi, settings.band_points.max(3));
    let vals: Vec<(f64, usize, usize)> = grid
        .iter()
        .map(|&f| settings.objective.max_level_at(model, &mut ws, f, order))
        .collect();
    let candidates: Vec<f64> = complex_modes(model, &ModeSettings::default())
        .map(|modes| {
            modes
                .iter()
                .map(|m| m.f_hz())
                .filter(|&f| f > lo && f < hi)
                .collect()
        })
        .unwrap_or_default();
    maximum_over(model, &mut ws, grid, vals, &candidates, order, settings)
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

#[cfg(test)]
mod tests;
