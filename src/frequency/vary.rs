//! Tuning with the absorbers' damping as a second variable (`tune --vary damping`): minimise
//! the band maximum `L(t, ζ)` over the reference tuning `t` in the search range and a common
//! damping ratio `ζ ∈ [ZETA_MIN, ZETA_MAX]` of every absorber stage, its viscous damping set to
//! `d = 2 ζ √(c0 m)` (c0 the stage's instantaneous stiffness at that tuning).
//!
//! The bounds are kept by the parametrisation `t = lo + (hi − lo) σ(p₁)`,
//! `ζ = exp(ln ZETA_MIN + (ln ZETA_MAX − ln ZETA_MIN) σ(p₂))` (σ the logistic function), and
//! the minimum is found with the Nelder–Mead method of the `argmin` crate from three starts
//! (the nominal optimum with ζ small, middling, large); the nominal optimum with the case's
//! own damping is kept if nothing beats it, so the result is never worse than `tune` alone.

use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::neldermead::NelderMead;

use super::tuning::{band_maximum, TuneSettings};
use crate::model::{Case, CaseError, Model};

/// Smallest damping ratio searched.
pub const ZETA_MIN: f64 = 1e-4;
/// Largest damping ratio searched.
pub const ZETA_MAX: f64 = 0.3;

/// The optimum over tuning and damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedOptimum {
    /// Reference tuning (Hz).
    pub tuned_hz: f64,
    /// Common damping ratio of every absorber stage; `None` if the case's own damping won.
    pub damping_ratio: Option<f64>,
    /// Band maximum there (dB).
    pub level_db: f64,
}

/// The case retuned to `t` with every absorber stage damped to ratio `zeta`.
pub fn damped(case: &Case, t: f64, zeta: f64) -> Case {
    let mut c = case.retuned(t);
    for a in &mut c.absorbers {
        for s in &mut a.stages {
            s.damping = 2.0 * zeta * (s.stiffness * s.mass).sqrt();
        }
    }
    c
}

fn logistic(p: f64) -> f64 {
    1.0 / (1.0 + (-p).exp())
}

fn logit(x: f64) -> f64 {
    (x / (1.0 - x)).ln()
}

#[derive(Clone, Copy)]
struct Problem<'a> {
    case: &'a Case,
    band: (f64, f64),
    search: (f64, f64),
    order: u32,
    settings: &'a TuneSettings,
}

impl Problem<'_> {
    fn point(&self, p: &[f64]) -> (f64, f64) {
        let t = self.search.0 + (self.search.1 - self.search.0) * logistic(p[0]);
        let (l0, l1) = (ZETA_MIN.ln(), ZETA_MAX.ln());
        (t, (l0 + (l1 - l0) * logistic(p[1])).exp())
    }
    fn level(&self, t: f64, zeta: f64) -> f64 {
        let m = Model::assemble(&damped(self.case, t, zeta));
        band_maximum(&m, self.band.0, self.band.1, self.order, self.settings).level_db
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> Result<f64, ArgminError> {
        let (t, z) = self.point(p);
        Ok(self.level(t, z))
    }
}

/// Minimise the band maximum over tuning and damping; `nominal` is `tune`'s optimum
/// `(tuned_hz, level_db)` with the case's own damping. `band` is in rotor speed (Hz).
pub fn tune_with_damping(
    case: &Case,
    band: (f64, f64),
    search: (f64, f64),
    order: u32,
    settings: &TuneSettings,
    nominal: (f64, f64),
) -> Result<DampedOptimum, CaseError> {
    let k = f64::from(order);
    // the heaviest damping at the stiffest tuning assembles if any does
    Model::build(&damped(case, search.1, ZETA_MAX))?;
    let problem = Problem {
        case,
        band: (band.0 * k, band.1 * k),
        search,
        order,
        settings,
    };
    let mut best = DampedOptimum {
        tuned_hz: nominal.0,
        damping_ratio: None,
        level_db: nominal.1,
    };
    let x = ((nominal.0 - search.0) / (search.1 - search.0)).clamp(1e-3, 1.0 - 1e-3);
    for z in [0.3, 0.5, 0.8] {
        let start = vec![logit(x), logit(z)];
        let simplex = vec![
            start.clone(),
            vec![start[0] + 0.3, start[1]],
            vec![start[0], start[1] + 0.8],
        ];
        let Ok(solver) = NelderMead::new(simplex).with_sd_tolerance(1e-6) else {
            continue;
        };
        let Ok(res) = Executor::new(problem, solver)
            .configure(|s| s.max_iters(200))
            .run()
        else {
            continue;
        };
        let state = res.state();
        if let Some(p) = state.get_best_param() {
            let level = state.get_best_cost();
            if level < best.level_db {
                let (t, z) = problem.point(p);
                best = DampedOptimum {
                    tuned_hz: t,
                    damping_ratio: Some(z),
                    level_db: level,
                };
            }
        }
    }
    Ok(best)
}
