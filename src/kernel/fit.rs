//! A relaxation kernel from a datasheet (SPEC §1, §5 `fit`): the loss factor and/or the
//! dynamic-to-static stiffness ratio at one or more frequencies, fitted by as many kernel
//! terms as the data need, with the instantaneous stiffness kept physical.
//!
//! # What is fitted
//!
//! For a kernel of terms `Rᵢ(t) = Aᵢ e^{−βᵢt} t^{αᵢ−1}` with `Iᵢ = Aᵢ Γ(αᵢ) βᵢ^{−αᵢ}` (its
//! `∫Rᵢ`), `F(ω) = Σ Iᵢ (1 − iω/βᵢ)^{−αᵢ}` and `I = Σ Iᵢ`:
//!
//! * loss factor `η(ω) = Im F / (1 − Re F)`,
//! * dynamic-to-static ratio `r(ω) = |1 − F(ω)| / (1 − I)`,
//! * instantaneous-to-static ratio `c0 / static = 1 / (1 − I)`.
//!
//! **The bound.** A fitted material keeps `c0/static ≤ B` (`max_instant_to_static`, default
//! [`DEFAULT_MAX_INSTANT_TO_STATIC`]), i.e. `I ≤ 1 − 1/B`. Every parametrisation below maps
//! all of ℝⁿ into the admissible set with the sum's `I` under that bound, so no optimiser step
//! can leave it: the total is `I = (1 − 1/B) σ(p₀)` (σ the logistic function) and the terms'
//! shares are positive.
//!
//! **The datasheet's range.** The data are targets; so is the datasheet's curve *between* them:
//! three points per interval between neighbouring data of a quantity, where any value within
//! the two data's range is met and a value outside misses by its distance from it (a flat
//! datasheet must stay flat to the tolerance, a rising one must not ripple). A datasheet at a
//! single frequency is fitted under a stated assumption ([`Assumption`]): the loss factor is
//! constant over [`SINGLE_FREQUENCY_DECADES`] decade either side (the ratio, if given, is a
//! target at its own frequency only); a single-frequency datasheet without a loss factor is
//! refused (nothing fixes the shape of the relaxation).
//!
//! **Term by term.** The fit tries, in order, and stops at the first whose worst relative
//! misfit over the targets is within [`TARGET_MISFIT`] (2 %) with its `∫R` clear of the bound
//! (below 95 % of `1 − 1/B`: a fit that leans on the bound is set by the bound, not by the
//! data — a flat loss factor from one fractional term with `α → 0` is one — and is taken only
//! when no fit within the target stays clear of it):
//!
//! 1. one Rzhanitsyn–Koltunov term (`α = σ(p₁)`, `β = e^{p₂}`, `I = (1 − 1/B) σ(p₀)`), held to
//!    the data and assumed points (its loss factor and ratio are smooth with one maximum, so
//!    between data it does what a smooth curve through them does) — the kernel a datasheet of
//!    one such material gives back exactly;
//! 2. `n = 1, 2, …, `[`MAX_TERMS`] Maxwell (Prony, `α = 1`) terms with rates `βᵢ = e^{pᵢ}`
//!    and shares `softmax(q)` of `I` — a broad relaxation spectrum, which a loss factor flat
//!    over a band needs — held to every target; each `n` starts from spectra spread evenly in
//!    `log β` over the targets' frequencies and from the best `n − 1` fit plus a term at its
//!    worst target.
//!
//! Each fit minimises the sum of squared relative residuals `(model/target − 1)²` with the
//! Nelder–Mead simplex of the `argmin` crate from several starts, restarted to polish. Should
//! no candidate come within [`MAX_MISFIT`] (5 %), the worst relative misfit itself is
//! minimised from the best one (a minimax polish) before the datasheet is refused with the
//! best kernel and its misfit ([`FitError::Misfit`]).

use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::neldermead::NelderMead;
use num_complex::Complex64;

use super::{gamma, KernelError, KernelTerm, RelaxationKernel};
use crate::output::number::sig;

mod targets;
use targets::{targets, Target};

/// The largest worst-case relative misfit a fitted kernel may have (5 %).
pub const MAX_MISFIT: f64 = 0.05;

/// The fit adds terms until its worst relative misfit over the datasheet's range is within
/// this (2 %), or [`MAX_TERMS`] are used.
pub const TARGET_MISFIT: f64 = 0.02;

/// A fit whose `∫R` is above this share of the bound `1 − 1/B` leans on the bound.
const BOUND_MARGIN: f64 = 0.95;

/// The most Maxwell terms a fit uses.
pub const MAX_TERMS: usize = 6;

/// Default of `max_instant_to_static`: the instantaneous stiffness of a fitted material is at
/// most 5× its static (relaxed) stiffness. Elastomer mounts have dynamic-to-static ratios of
/// 1.1–2 over the structural band (up to about 3 for highly damped compounds); 5 leaves room
/// for the stiffening beyond the datasheet's range, while the glassy stiffness of rubber
/// (10³× the static one, reached only far above any forcing) stays out of the model, where it
/// would create modes nobody excites and cost a tiny time step.
pub const DEFAULT_MAX_INSTANT_TO_STATIC: f64 = 5.0;

/// A single-frequency datasheet's loss factor is assumed constant over this many decades
/// either side of its frequency.
pub const SINGLE_FREQUENCY_DECADES: f64 = 1.0;

/// Datasheet values of a material: frequencies and, at each, the loss factor and/or the
/// dynamic-to-static ratio (either list may be absent; the given ones have one value per
/// frequency).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Datasheet {
    /// Frequencies (Hz), finite and > 0.
    pub hz: Vec<f64>,
    /// Loss factor `η` at each frequency (> 0), if given.
    pub loss_factor: Option<Vec<f64>>,
    /// Dynamic-to-static stiffness ratio at each frequency (> 0), if given.
    pub dynamic_to_static: Option<Vec<f64>>,
}

/// What one datum is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Loss factor `η`.
    LossFactor,
    /// Dynamic-to-static ratio.
    DynamicToStatic,
}

impl Quantity {
    /// The datasheet key of this quantity.
    pub fn key(self) -> &'static str {
        match self {
            Quantity::LossFactor => "loss_factor",
            Quantity::DynamicToStatic => "dynamic_to_static",
        }
    }

    /// The quantity of a kernel at `hz`.
    pub fn of(self, kernel: &RelaxationKernel, hz: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * hz;
        match self {
            Quantity::LossFactor => kernel.loss_factor(w),
            Quantity::DynamicToStatic => kernel.dynamic_to_static(w),
        }
    }
}

/// One datum and the fitted kernel's value there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitPoint {
    /// Frequency (Hz).
    pub hz: f64,
    /// Which quantity.
    pub quantity: Quantity,
    /// The datasheet value.
    pub data: f64,
    /// The fitted kernel's value.
    pub fitted: f64,
}

impl FitPoint {
    /// `|fitted / data − 1|`.
    pub fn misfit(&self) -> f64 {
        (self.fitted / self.data - 1.0).abs()
    }
}

/// What a fit assumed beyond the data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Assumption {
    /// A single-frequency datasheet: its loss factor is taken as constant over `decades`
    /// decades either side of `hz`.
    ConstantLossFactor {
        /// The datasheet's frequency (Hz).
        hz: f64,
        /// Decades either side.
        decades: f64,
    },
}

impl std::fmt::Display for Assumption {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Assumption::ConstantLossFactor { hz, decades } => {
                let k = 10f64.powf(decades);
                write!(
                    f,
                    "a datasheet at one frequency: its loss factor is assumed constant over {} decade either side, {}–{} Hz",
                    sig(decades, 3),
                    sig(hz / k, 4),
                    sig(hz * k, 4)
                )
            }
        }
    }
}

/// A fitted kernel and how well it reproduces the data.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The kernel (always admissible: `0 < αᵢ ≤ 1`, `βᵢ > 0`, `∫R ≤ 1 − 1/B`).
    pub kernel: RelaxationKernel,
    /// Every datum with the fitted value.
    pub points: Vec<FitPoint>,
    /// The worst relative misfit at the data, `max |fitted/data − 1|`.
    pub worst_misfit: f64,
    /// The worst relative misfit over the datasheet's range: the data, the curve between
    /// them and any assumed points (≥ [`worst_misfit`](Self::worst_misfit)).
    pub range_misfit: f64,
    /// The bound `B` on `c0/static` the fit kept.
    pub max_instant_to_static: f64,
    /// What the fit assumed beyond the data, if anything.
    pub assumption: Option<Assumption>,
}

impl Fit {
    /// The fitted material's instantaneous-to-static stiffness ratio `1/(1 − ∫R)` (≤ the bound).
    pub fn instant_to_static(&self) -> f64 {
        1.0 / (1.0 - self.kernel.integral())
    }
}

/// Why a datasheet could not be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// The best admissible kernel misses some datum by more than [`MAX_MISFIT`].
    #[error("no admissible Rzhanitsyn–Koltunov kernel (up to {MAX_TERMS} terms, each 0 < alpha <= 1 and beta > 0, with c0/static = 1/(1 − ∫R) <= max_instant_to_static = {}) reproduces the data to {:.0} %: the best ({}; c0/static {}) misses {quantity} at {} Hz by {:.1} % (data {}, kernel {})", sig(*bound, 4), MAX_MISFIT * 100.0, describe_terms(terms), sig(1.0 / (1.0 - terms.iter().map(KernelTerm::integral).sum::<f64>()), 4), sig(*hz, 6), worst * 100.0, sig(*data, 6), sig(*fitted, 4))]
    Misfit {
        /// The best kernel's terms.
        terms: Vec<KernelTerm>,
        /// The bound on `c0/static`.
        bound: f64,
        /// Its worst relative misfit.
        worst: f64,
        /// Where: frequency (Hz).
        hz: f64,
        /// Where: which quantity (its key).
        quantity: &'static str,
        /// The datasheet's value there (interpolated between data, or assumed).
        data: f64,
        /// The kernel's value there.
        fitted: f64,
    },
    /// A single-frequency datasheet needs its loss factor.
    #[error("a datasheet at a single frequency needs its `loss_factor` (assumed constant over a decade either side): the dynamic-to-static ratio alone does not fix the relaxation")]
    SingleFrequencyNeedsLossFactor,
    /// `max_instant_to_static` must be finite and > 1.
    #[error("max_instant_to_static must be finite and > 1 (c0 ≥ static for any kernel), got {0}")]
    Bound(f64),
    /// The fitted terms do not make a kernel (not expected: every fit is admissible).
    #[error("the fitted terms are not a kernel: {0}")]
    Kernel(#[from] KernelError),
}

/// `A = …, alpha = …, beta = …` per term.
fn describe_terms(terms: &[KernelTerm]) -> String {
    let list: Vec<String> = terms
        .iter()
        .map(|t| {
            format!(
                "A = {}, alpha = {}, beta = {}",
                sig(t.a, 4),
                sig(t.alpha, 4),
                sig(t.beta, 4)
            )
        })
        .collect();
    format!(
        "{} term{}: {}",
        terms.len(),
        if terms.len() == 1 { "" } else { "s" },
        list.join("; ")
    )
}

impl RelaxationKernel {
    /// Loss factor `η(ω) = Im F / (1 − Re F)` at a real circular frequency (0 for elastic).
    pub fn loss_factor(&self, omega: f64) -> f64 {
        let f = self.fourier(Complex64::new(omega, 0.0));
        f.im / (1.0 - f.re)
    }

    /// Dynamic-to-static ratio `|1 − F(ω)| / (1 − ∫R)` at a real circular frequency.
    pub fn dynamic_to_static(&self, omega: f64) -> f64 {
        self.complex_modulus(omega).norm() / (1.0 - self.integral())
    }
}

/// One term as the fit holds it: `α`, `β` and its integral `I = A Γ(α) β^{−α}`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Term {
    alpha: f64,
    beta: f64,
    integral: f64,
}

impl Term {
    fn a(&self) -> f64 {
        self.integral * self.beta.powf(self.alpha) / gamma(self.alpha)
    }
}

fn logistic(p: f64) -> f64 {
    1.0 / (1.0 + (-p).exp())
}

fn logit(x: f64) -> f64 {
    (x / (1.0 - x)).ln()
}

/// The two families of kernels the fit tries.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Family {
    /// One Rzhanitsyn–Koltunov term: `p = [I, α, ln β]` (3 parameters).
    Fractional,
    /// `n` Maxwell terms: `p = [I, ln β₁ … ln βₙ, q₁ … q_{n−1}]` (2n parameters).
    Maxwell(usize),
}

impl Family {
    /// The terms of a point of the unconstrained parametrisation; `max_integral = 1 − 1/B`.
    fn terms(self, p: &[f64], max_integral: f64) -> Vec<Term> {
        let total = max_integral * logistic(p[0]);
        match self {
            Family::Fractional => vec![Term {
                alpha: logistic(p[1]).max(1e-6),
                beta: p[2].exp(),
                integral: total,
            }],
            Family::Maxwell(n) => {
                // shares softmax(q₁ … q_{n−1}, 0)
                let q = |i: usize| if i + 1 < n { p[1 + n + i] } else { 0.0 };
                let top = (0..n).map(q).fold(f64::NEG_INFINITY, f64::max);
                let e: Vec<f64> = (0..n).map(|i| (q(i) - top).exp()).collect();
                let sum: f64 = e.iter().sum();
                (0..n)
                    .map(|i| Term {
                        alpha: 1.0,
                        beta: p[1 + i].exp(),
                        integral: total * e[i] / sum,
                    })
                    .collect()
            }
        }
    }
}

/// `1 − F(ω)` and `1 − I` of terms.
fn modulus(terms: &[Term], omega: f64) -> (Complex64, f64) {
    let mut f = Complex64::new(0.0, 0.0);
    let mut i = 0.0;
    for t in terms {
        let z = Complex64::new(1.0, -omega / t.beta);
        f += t.integral
            * if t.alpha == 1.0 {
                z.inv()
            } else {
                z.powf(-t.alpha)
            };
        i += t.integral;
    }
    (1.0 - f, 1.0 - i)
}

fn quantity_of(terms: &[Term], q: Quantity, omega: f64) -> f64 {
    let (m, relaxed) = modulus(terms, omega);
    match q {
        Quantity::LossFactor => -m.im / m.re,
        Quantity::DynamicToStatic => m.norm() / relaxed,
    }
}

/// The cost of a point: sum of squared relative residuals, or the worst absolute one.
struct Problem<'a> {
    targets: &'a [Target],
    family: Family,
    max_integral: f64,
    minimax: bool,
}

impl Problem<'_> {
    fn residuals<'b>(&'b self, terms: &'b [Term]) -> impl Iterator<Item = f64> + 'b {
        self.targets
            .iter()
            .filter(move |t| t.applies(self.family))
            .map(move |t| t.residual(quantity_of(terms, t.quantity, t.omega)))
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, p: &Vec<f64>) -> Result<f64, ArgminError> {
        if !p.iter().all(|x| x.is_finite() && x.abs() < 700.0) {
            return Ok(f64::INFINITY);
        }
        let terms = self.family.terms(p, self.max_integral);
        let s: f64 = if self.minimax {
            self.residuals(&terms).map(f64::abs).fold(0.0, f64::max)
        } else {
            self.residuals(&terms).map(|r| r * r).sum()
        };
        Ok(if s.is_finite() { s } else { f64::INFINITY })
    }
}

/// Nelder–Mead from `start` with a simplex of size `step`; the best point and its cost.
fn minimise(problem: Problem<'_>, start: &[f64], step: f64, iters: u64) -> Option<(Vec<f64>, f64)> {
    let mut simplex = vec![start.to_vec()];
    for i in 0..start.len() {
        let mut v = start.to_vec();
        v[i] += step;
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex).with_sd_tolerance(1e-14).ok()?;
    let res = Executor::new(problem, solver)
        .configure(|s| s.max_iters(iters))
        .run()
        .ok()?;
    let state = res.state();
    let best = state.get_best_param()?.clone();
    Some((best, state.get_best_cost()))
}

/// A candidate fit: its family, point and worst misfit over every target.
#[derive(Debug, Clone)]
struct Candidate {
    family: Family,
    p: Vec<f64>,
    worst: f64,
}

/// The worst relative misfit of terms of a family over the targets it is held to, and where.
fn worst_over(targets: &[Target], terms: &[Term], family: Family) -> (f64, usize) {
    let mut w = (0.0, 0);
    for (k, t) in targets
        .iter()
        .enumerate()
        .filter(|(_, t)| t.applies(family))
    {
        let m = t.residual(quantity_of(terms, t.quantity, t.omega)).abs();
        if m.is_nan() || m > w.0 {
            w = (if m.is_nan() { f64::INFINITY } else { m }, k);
        }
    }
    w
}

struct Fitter<'a> {
    targets: &'a [Target],
    max_integral: f64,
}

impl Fitter<'_> {
    fn problem(&self, family: Family, minimax: bool) -> Problem<'_> {
        Problem {
            targets: self.targets,
            family,
            max_integral: self.max_integral,
            minimax,
        }
    }

    fn candidate(&self, family: Family, p: Vec<f64>) -> Candidate {
        let worst = worst_over(self.targets, &family.terms(&p, self.max_integral), family).0;
        Candidate { family, p, worst }
    }

    /// Least squares from every start, then polished from the best.
    fn least_squares(&self, family: Family, starts: &[Vec<f64>]) -> Candidate {
        let iters = match family {
            Family::Fractional => 3000,
            Family::Maxwell(n) => 1500 + 1000 * n as u64,
        };
        let mut best: Option<(Vec<f64>, f64)> = None;
        for s in starts {
            if let Some(r) = minimise(self.problem(family, false), s, 0.5, iters) {
                if best.as_ref().is_none_or(|b| r.1 < b.1) {
                    best = Some(r);
                }
            }
        }
        let (mut p, mut cost) = best.unwrap_or((starts[0].clone(), f64::INFINITY));
        // polish: restart from the best point with smaller simplices (Nelder–Mead may stall)
        for step in [0.2, 0.05, 0.01] {
            if let Some(r) = minimise(self.problem(family, false), &p, step, iters) {
                if r.1 <= cost {
                    (p, cost) = r;
                }
            }
        }
        self.candidate(family, p)
    }

    /// The worst relative misfit itself minimised from a candidate.
    fn minimax(&self, c: &Candidate) -> Candidate {
        let mut best = c.clone();
        for step in [0.5, 0.1, 0.01] {
            if let Some(r) = minimise(self.problem(c.family, true), &best.p, step, 4000) {
                let cand = self.candidate(c.family, r.0);
                if cand.worst < best.worst {
                    best = cand;
                }
            }
        }
        best
    }
}

/// Fit a kernel to a datasheet (every value finite and > 0, one per frequency — the case
/// loader checks that and says where), keeping `c0/static ≤ max_instant_to_static`.
pub fn fit_datasheet(sheet: &Datasheet, max_instant_to_static: f64) -> Result<Fit, FitError> {
    let b = max_instant_to_static;
    let (terms, family, assumption) = fit_terms(sheet, b)?;
    // a term with a vanishing share (its amplitude underflowed) is left out
    let total: f64 = terms.iter().map(|t| t.integral).sum();
    let terms: Vec<Term> = terms
        .into_iter()
        .filter(|t| t.integral > 1e-12 * total && t.a() > 0.0 && t.a().is_finite())
        .collect();
    let (targets, _) = targets(sheet)?;
    let kernel_terms: Vec<KernelTerm> = terms
        .iter()
        .map(|t| KernelTerm {
            a: t.a(),
            alpha: t.alpha,
            beta: t.beta,
        })
        .collect();
    let points: Vec<FitPoint> = targets
        .iter()
        .filter(|t| t.datum)
        .map(|t| FitPoint {
            hz: t.hz,
            quantity: t.quantity,
            data: t.value,
            fitted: quantity_of(&terms, t.quantity, t.omega),
        })
        .collect();
    let worst_misfit = points.iter().map(FitPoint::misfit).fold(0.0, f64::max);
    let (range_misfit, k) = worst_over(&targets, &terms, family);
    if range_misfit.is_nan() || range_misfit > MAX_MISFIT {
        let w = targets[k];
        return Err(FitError::Misfit {
            terms: kernel_terms,
            bound: b,
            worst: range_misfit,
            hz: w.hz,
            quantity: w.quantity.key(),
            data: w.value,
            fitted: quantity_of(&terms, w.quantity, w.omega),
        });
    }
    let kernel = RelaxationKernel::from_terms(kernel_terms)?;
    // the data as the kernel itself gives them
    let points: Vec<FitPoint> = points
        .into_iter()
        .map(|p| FitPoint {
            fitted: p.quantity.of(&kernel, p.hz),
            ..p
        })
        .collect();
    let worst_misfit = points
        .iter()
        .map(FitPoint::misfit)
        .fold(worst_misfit, f64::max);
    Ok(Fit {
        kernel,
        points,
        worst_misfit,
        range_misfit: range_misfit.max(worst_misfit),
        max_instant_to_static: b,
        assumption,
    })
}

/// The fitted terms (the best found, within the misfit or not) and the assumption made.
#[allow(clippy::type_complexity)]
fn fit_terms(
    sheet: &Datasheet,
    b: f64,
) -> Result<(Vec<Term>, Family, Option<Assumption>), FitError> {
    if !(b.is_finite() && b > 1.0) {
        return Err(FitError::Bound(b));
    }
    let (targets, assumption) = targets(sheet)?;
    let fitter = Fitter {
        targets: &targets,
        max_integral: 1.0 - 1.0 / b,
    };
    let ln_w: Vec<f64> = targets.iter().map(|t| t.omega.ln()).collect();
    let lo = ln_w.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ln_w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mid = 0.5 * (lo + hi);
    // the share of the bound a start spends
    let shares = [0.05f64, 0.3, 0.7].map(logit);

    // 1. one Rzhanitsyn–Koltunov term
    let mut starts = Vec::new();
    for alpha in [0.05f64, 0.2, 0.5, 0.9] {
        for lb in [-8.0, -4.0, -1.0, 1.0, 3.0] {
            for &s in &shares {
                starts.push(vec![s, logit(alpha), mid + lb]);
            }
        }
    }
    let first = fitter.least_squares(Family::Fractional, &starts);
    // a fit that leans on the bound is set by the bound, not by the data: it is taken only
    // when no fit within the target stays clear of it
    let clear = |c: &Candidate| {
        let i: f64 = c
            .family
            .terms(&c.p, fitter.max_integral)
            .iter()
            .map(|t| t.integral)
            .sum();
        i < BOUND_MARGIN * fitter.max_integral
    };
    let mut accepted: Option<Candidate> = None;
    let mut leaning: Option<Candidate> = None;
    let mut consider = |c: &Candidate| {
        if c.worst <= TARGET_MISFIT {
            if clear(c) {
                accepted.get_or_insert_with(|| c.clone());
            } else {
                leaning.get_or_insert_with(|| c.clone());
            }
        }
        accepted.is_some()
    };
    let mut done = consider(&first);
    let mut best = first;
    // 2. n Maxwell terms, n = 1, 2, …
    let mut previous: Option<Candidate> = None;
    for n in 1..=MAX_TERMS {
        if done {
            break;
        }
        let family = Family::Maxwell(n);
        let mut starts = Vec::new();
        // spread evenly in ln β over the targets' frequencies, a little beyond
        let (a, z) = (lo - 0.5, hi + 0.5);
        for &s in &shares {
            let mut p = vec![s];
            p.extend((0..n).map(|i| a + (z - a) * (i as f64 + 0.5) / n as f64));
            p.extend(std::iter::repeat_n(0.0, n - 1));
            starts.push(p);
        }
        // the previous fit plus a term at its worst target
        if let Some(c) = &previous {
            let terms = c.family.terms(&c.p, fitter.max_integral);
            let (_, k) = worst_over(&targets, &terms, family);
            let m = n - 1;
            let mut p = vec![c.p[0]];
            p.extend_from_slice(&c.p[1..=m]);
            p.push(targets[k].omega.ln());
            // the old shares relative to the new term's (q = 0): the new one starts small
            let q_old: Vec<f64> = (0..m)
                .map(|i| if i + 1 < m { c.p[1 + m + i] } else { 0.0 })
                .collect();
            p.extend(q_old.iter().map(|q| q + 2.0));
            starts.push(p);
        }
        let c = fitter.least_squares(family, &starts);
        done = consider(&c);
        if c.worst < best.worst {
            best = c.clone();
        }
        previous = Some(c);
    }
    if let Some(c) = accepted.or(leaning) {
        best = c;
    }
    if best.worst > MAX_MISFIT {
        best = fitter.minimax(&best);
    }
    Ok((
        best.family.terms(&best.p, fitter.max_integral),
        best.family,
        assumption,
    ))
}

#[cfg(test)]
mod tests;
