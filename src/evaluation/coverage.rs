//! Coverage of `band_hz` by the run (SPEC §7, issue 19 point 1): the verdict judges only the
//! speeds the run covered.
//!
//! * **Covered speeds** of a segment: from the lowest to the highest mean speed of its
//!   tracking windows (the tracked speeds), extended to the speed of its boundary with a
//!   neighbouring segment that has windows too (windows are a revolution apart, so the speeds
//!   between the two last windows are run); the run covers the union over its segments.
//! * **Uncovered** parts of the band: the band minus the covered speeds, each named
//!   `lo-hi` Hz ("not run: 29.6-40 Hz"). A band that is not covered in full is never judged
//!   "within the limit": the verdict says which part was judged and which was not run.
//! * **Steady state over the uncovered parts** (labelled as such, never mixed with tracked
//!   figures): the frequency-domain response ([`crate::frequency::solve_response`] of the model
//!   at the order's excitation `k·f`) on a grid of [`STEADY_GRID`] speeds per uncovered
//!   interval (both ends included), the largest acceleration level over every order, observed
//!   point and axis (`20 log10(|a|/a0)`, the case's reference: `a = ω² |map · Q|`).

use nalgebra::DVector;
use num_complex::Complex64;

use crate::model::Model;

/// Speeds per uncovered interval of the steady-state maximum (both ends included).
pub const STEADY_GRID: usize = 801;

/// The largest steady-state level over the uncovered speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyMax {
    /// Level (dB, the case's reference).
    pub level_db: f64,
    /// Rotor speed (Hz).
    pub speed_hz: f64,
    /// Load order.
    pub order: u32,
    /// `<point>.<axis>`.
    pub channel: String,
}

/// How the run covers `band_hz`.
#[derive(Debug, Clone, PartialEq)]
pub struct Coverage {
    /// The band.
    pub band_hz: (f64, f64),
    /// The covered part of the band (Hz), ascending and disjoint.
    pub covered: Vec<(f64, f64)>,
    /// The parts of the band the run did not reach (Hz), ascending and disjoint.
    pub uncovered: Vec<(f64, f64)>,
    /// The steady-state maximum over the uncovered parts (`None` when all is covered).
    pub steady_state_max: Option<SteadyMax>,
}

impl Coverage {
    /// Whether the whole band was run.
    pub fn complete(&self) -> bool {
        self.uncovered.is_empty()
    }

    /// `29.6-40` for every uncovered interval, joined by `, `.
    pub fn uncovered_text(&self) -> String {
        ranges_text(&self.uncovered)
    }

    /// The covered part, likewise.
    pub fn covered_text(&self) -> String {
        ranges_text(&self.covered)
    }
}

/// `a-b, c-d` (Hz values as given, up to 4 decimals; a single speed `a`).
pub fn ranges_text(r: &[(f64, f64)]) -> String {
    r.iter()
        .map(|(a, b)| {
            if a == b {
                short(*a)
            } else {
                format!("{}-{}", short(*a), short(*b))
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// `x` with up to 4 decimals, trailing zeros dropped (`29.6`, `40`).
pub fn short(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// Speed intervals `(lo, hi)` (Hz), ascending and disjoint.
pub type Ranges = Vec<(f64, f64)>;

/// Union of intervals, ascending and disjoint.
pub fn union(mut r: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    r.retain(|(a, b)| a.is_finite() && b.is_finite() && a <= b);
    r.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (a, b) in r {
        match out.last_mut() {
            Some(l) if a <= l.1 => l.1 = l.1.max(b),
            _ => out.push((a, b)),
        }
    }
    out
}

/// The band `(lo, hi)` split into its covered and uncovered parts by `covered` (module docs).
///
/// ```
/// use rheodyn::evaluation::coverage::split_band;
/// let (c, u) = split_band((29.0, 40.0), &[(3.0, 29.6)]);
/// assert_eq!(c, [(29.0, 29.6)]);
/// assert_eq!(u, [(29.6, 40.0)]);
/// ```
pub fn split_band(band: (f64, f64), covered: &[(f64, f64)]) -> (Ranges, Ranges) {
    let (lo, hi) = band;
    let inside: Vec<(f64, f64)> = union(covered.to_vec())
        .into_iter()
        .filter_map(|(a, b)| {
            let (a, b) = (a.max(lo), b.min(hi));
            (a <= b).then_some((a, b))
        })
        .collect();
    let mut gaps = Vec::new();
    let mut at = lo;
    for &(a, b) in &inside {
        if a > at {
            gaps.push((at, a));
        }
        at = at.max(b);
    }
    if at < hi {
        gaps.push((at, hi));
    }
    (inside, gaps)
}

/// The largest steady-state acceleration level of `model` over `ranges` of rotor speed
/// (module docs); `None` without loads, observed points or ranges.
pub fn steady_state_max(model: &Model, ranges: &[(f64, f64)]) -> Option<SteadyMax> {
    let mut best: Option<SteadyMax> = None;
    for &(lo, hi) in ranges {
        let speeds: Vec<f64> = (0..STEADY_GRID)
            .map(|i| lo + (hi - lo) * i as f64 / (STEADY_GRID - 1) as f64)
            .filter(|&f| f > 0.0)
            .collect();
        for &k in &model.orders {
            let freqs: Vec<f64> = speeds.iter().map(|&f| k as f64 * f).collect();
            let q = crate::frequency::solve_response(model, &freqs, k);
            for ((&f, &fe), qf) in speeds.iter().zip(&freqs).zip(&q) {
                let w = 2.0 * std::f64::consts::PI * fe;
                for o in &model.observers {
                    let x: DVector<Complex64> = o.map.map(|v| Complex64::new(v, 0.0)) * qf;
                    for (a, z) in x.iter().enumerate() {
                        let l = model.levels.level_db(w * w * z.norm());
                        if l.is_finite() && best.as_ref().is_none_or(|b| l > b.level_db) {
                            best = Some(SteadyMax {
                                level_db: l,
                                speed_hz: f,
                                order: k,
                                channel: format!("{}.{}", o.name, crate::model::BODY_DOFS[a]),
                            });
                        }
                    }
                }
            }
        }
    }
    best
}
