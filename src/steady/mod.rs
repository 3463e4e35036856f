//! Steady state of a constant-speed time history and its cross-validation against the
//! frequency domain (SPEC §4).
//!
//! # What is compared
//!
//! At a constant rotor speed `f` the loads of order `k` are harmonics of `ω_k = k·2π·f`, so
//! after the transient every channel tends to
//!
//! `y(t) = Σ_k (a_k cos ω_k t + b_k sin ω_k t) + c + d·τ`,  `τ = (t − t_mid) / T_w`,
//!
//! and with the frequency domain's time factor `e^{−iω t}` (`q(t) = Re(Q e^{−iωt})`) the
//! fitted complex amplitude is `Q̃_k = a_k + i b_k`. The constant `c` and the linear drift `d·τ`
//! (τ is the time from the middle of the fit window in window lengths) absorb the slow,
//! non-oscillatory creep of the kernel's branch cut (the `t^{−α−1}`-type and `e^{−βt}` tails of
//! a start from rest); they are fitted but not compared. The channels — body coordinates,
//! absorber masses, observed points, support and foundation forces, absorber strokes — their
//! kinds and the per-channel error `|Q̃_k − Q_k| / max(|Q_k|, 1e−3 · largest of the kind)`
//! (amplitude *and* phase) are defined in [`channels`].
//!
//! # Error budget
//!
//! The tolerance `tol` is split: the estimated step error `ε_h = tol/2` ([`step_rule`]), the
//! residual transient `ε_t = tol/4` (below), and `tol/4` left for everything else (the fast
//! history's kernel error, 1e−10; round-off of the fit; the inaccuracy of the two estimates).
//! Every budget is relative to each channel's own error denominator.
//!
//! # Fit
//!
//! Least squares over whole rotor periods (the common period of every order): the normal
//! equations `AᵀA x = Aᵀy` are accumulated step by step during the run, so no time history is
//! stored; with whole periods sampled uniformly the harmonic columns are nearly orthogonal and
//! `AᵀA` is well conditioned. A window is `N` whole rotor periods with `N/f ≥ 1 s` and
//! `N ≥ 20` ([`ValidateSettings::window_s`]).
//!
//! # Settle time
//!
//! The transient of a start from rest is the sum of the free modes, each decaying at
//! `σ_j = −Im ω_j` ([`crate::frequency::complex_modes`]), plus the slow creep (absorbed by
//! `c + d·τ`). The initial amplitude of mode j is estimated from the elastic M-orthonormal
//! mode shapes `φ_j`: the transient must cancel the steady state at t = 0, so
//! `c_j = sqrt((φ_jᵀM q_ss(0))² + (φ_jᵀM q̇_ss(0)/ω_j)²)` and its relative size in channel i
//! (row `r_i`, denominator `den_i`, the smallest over orders) is `r_ij = c_j |r_i φ_j| / den_i`.
//! The fit starts at
//!
//! `t_settle = max_ij ln(3 r_ij / ε_t) / σ_j`
//!
//! (modes with `3 r_ij ≤ ε_t` in every channel, e.g. absorber modes that the loads cannot
//! excite by symmetry, are skipped), and at least the kernel-memory time `t_m`: a start from
//! rest lacks the pre-history `∫_t^∞ R(s) q_ss(t−s) ds ≈ Q R(t)/(−iω)`, a slow
//! (non-oscillatory) forcing of relative size `R(t)/ω`, so `t_m` is the first t with
//! `R_m(t)/ω_min ≤ ε_t` for every material (it is small: 0.3 s for the paper mount; what is
//! left of the creep is absorbed by `c + d·τ`). An excited mode with no decay has no steady
//! state ([`ValidateError::Undamped`]). The start is rounded up to whole periods.
//! **Confirmation:** consecutive windows are fitted; a residual transient of relative size `ε`
//! decaying at `σ` changes the fit between two windows by about `ε (1 − e^{−σ T_w})`, so the
//! residual is estimated as `change / (1 − e^{−σ_min T_w})` (σ_min over the participating
//! modes; the change per channel relative to its denominator) and the run goes on, window after
//! window, until that is below `ε_t` or the duration limit is reached (then the report says
//! `settled = false`). The confirmation watches the channels within 60 dB of the largest of
//! their kind: a channel far below that floor (a rotation that a symmetric load cannot excite)
//! carries only round-off, which wanders from window to window without decaying; it is still
//! compared, against the floor.
//!
//! # Step
//!
//! Predicted per channel from Newmark's period error and verified from the runs at `h` and
//! `2h` ([`step_rule`]); the compared time-domain amplitudes are those of the run at `h`.

pub mod channels;
mod run;
pub mod step_rule;

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

pub use channels::{ChannelKind, Channels, KIND_FLOOR};

use crate::frequency::{complex_modes, ModeSettings};
use crate::model::{Case, Model};
use crate::time::{HistoryMethod, IntegratorError};

/// Parameters of a validation run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidateSettings {
    /// Required agreement of every channel, relative to its own amplitude (floored at 1e−3 of
    /// the largest of its kind; SPEC default 1e−3). The step and the settle time are chosen
    /// from it (budgets in the module docs).
    pub tolerance: f64,
    /// Time step (s); `None` chooses it from the speed and the tolerance ([`step_rule`]).
    /// A given step is not refined, but its error is still estimated from `2·dt`.
    pub dt: Option<f64>,
    /// History evaluation of the time domain (default fast, 1e−10).
    pub history: HistoryMethod,
    /// Least length of a fit window (s); the window is whole rotor periods, at least 20.
    pub window_s: f64,
    /// Longest simulated time (s) before giving up on the confirmation (default 300 s).
    pub max_duration: f64,
    /// Start of the first fit window (s); `None` (default): the settle-time rule. A start that
    /// is too early is caught by the consecutive-window confirmation, which runs on.
    pub settle_s: Option<f64>,
}

impl Default for ValidateSettings {
    fn default() -> Self {
        ValidateSettings {
            tolerance: 1e-3,
            dt: None,
            history: HistoryMethod::Fast { tolerance: 1e-10 },
            window_s: 1.0,
            max_duration: 300.0,
            settle_s: None,
        }
    }
}

/// Why a validation could not be run.
#[derive(Debug, thiserror::Error)]
pub enum ValidateError {
    #[error("invalid validation settings: {0}")]
    Settings(String),
    #[error("the case has no loads: nothing to compare")]
    NoLoads,
    #[error("the steady response is zero at {speed_hz} Hz: nothing to compare")]
    NoResponse { speed_hz: f64 },
    #[error("D(ω) is singular at {f_hz} Hz (an undamped resonance hit exactly)")]
    Singular { f_hz: f64 },
    #[error("mode at {f_hz} Hz is excited by the loads but undamped (decay {decay} 1/s): the transient never dies out, there is no steady state to compare")]
    Undamped { f_hz: f64, decay: f64 },
    #[error("time domain: {0}")]
    Integrator(#[from] IntegratorError),
    #[error("time domain: the state became non-finite at t = {t} s")]
    BlowUp { t: f64 },
}

/// One channel at one order: time-domain fit against the frequency domain.
#[derive(Debug, Clone)]
pub struct ChannelComparison {
    /// `body.x`, `body.ry`, `A1.1` (absorber A1, mass 1), `paw1.x` (observed point, axis),
    /// `paw1.x.force` (support, axis), `foundation.x.force`, `A1.1.stroke`.
    pub name: String,
    pub kind: ChannelKind,
    /// `m`, `rad` or `N`.
    pub units: &'static str,
    pub order: u32,
    /// Complex amplitudes, `q(t) = Re(Q e^{−iωt})`.
    pub time: Complex64,
    pub frequency: Complex64,
    /// `max(|Q_freq|, 1e−3 · largest of the kind)`.
    pub denominator: f64,
    /// `|Q_time − Q_freq| / denominator`.
    pub error: f64,
}

impl ChannelComparison {
    pub fn time_amplitude(&self) -> f64 {
        self.time.norm()
    }
    pub fn frequency_amplitude(&self) -> f64 {
        self.frequency.norm()
    }
    /// Phase in degrees, `−arg Q` (the `response` CSV convention: `q = |Q| cos(ωt + phase)`).
    pub fn time_phase_deg(&self) -> f64 {
        -self.time.arg().to_degrees()
    }
    pub fn frequency_phase_deg(&self) -> f64 {
        -self.frequency.arg().to_degrees()
    }
    /// `20 log10(|Q_time| / |Q_freq|)`: the difference of the two levels (dB).
    pub fn level_difference_db(&self) -> f64 {
        20.0 * (self.time_amplitude() / self.frequency_amplitude()).log10()
    }
    /// Whether the channel is within 60 dB of the largest of its kind (compared relative to
    /// itself).
    pub fn within_60_db(&self) -> bool {
        self.frequency_amplitude() >= self.denominator
    }
}

/// How the transient was judged to have died out.
#[derive(Debug, Clone)]
pub struct SettleEstimate {
    /// Start of the first fit window (s), whole rotor periods.
    pub t_settle: f64,
    /// Slowest decay rate among the modes the loads excite (1/s); `None` if none found.
    pub slowest_decay: Option<f64>,
    /// Frequency (Hz) of that mode.
    pub slowest_hz: Option<f64>,
    /// The modal part of the rule, `max_ij ln(3 r_ij/ε_t)/σ_j` (s).
    pub modal_s: f64,
    /// The kernel-memory part: the first t with `R_m(t)/ω_min ≤ ε_t` for every material (s).
    pub memory_s: f64,
}

/// The step of a speed: predicted, verified, refined.
#[derive(Debug, Clone)]
pub struct StepReport {
    /// Time step used (s) and whether it was chosen by the rule.
    pub dt: f64,
    pub dt_chosen: bool,
    /// Largest per-channel sensitivity `S` of the prediction and its channel.
    pub sensitivity: f64,
    pub sensitivity_channel: String,
    /// Steps per period first predicted.
    pub predicted_steps_per_period: usize,
    /// How many times the verification halved the step.
    pub refinements: usize,
    /// Estimated step error `max |Y_h − Y_2h| / (3 den)` and its channel.
    pub estimated_error: f64,
    pub estimated_channel: String,
    /// Its budget (`tol/2`).
    pub budget: f64,
    /// Steps of every run (the 2h runs included).
    pub total_steps: usize,
}

/// The result at one speed.
#[derive(Debug, Clone)]
pub struct SpeedReport {
    pub speed_hz: f64,
    pub orders: Vec<u32>,
    /// Time step used (s) and whether it was chosen by the rule.
    pub dt: f64,
    pub dt_chosen: bool,
    pub step: StepReport,
    pub settle: SettleEstimate,
    /// Fit window: whole rotor periods and its length (s).
    pub window_periods: usize,
    pub window_s: f64,
    /// Total simulated time (s) of the run at `dt`; the compared fit is its last window.
    pub duration_s: f64,
    /// Estimated residual transient in the last fit (relative to each channel's
    /// denominator), from consecutive windows.
    pub residual_transient: f64,
    /// Whether that estimate came below `tolerance/4` within the duration limit (both runs).
    pub settled: bool,
    /// RMS of the fit residual relative to the denominator (largest over channels).
    pub fit_residual: f64,
    pub channels: Vec<ChannelComparison>,
    /// Largest channel error.
    pub max_error: f64,
    /// Number of integration steps of the run at `dt`.
    pub steps: usize,
}

impl SpeedReport {
    /// The channel with the largest error.
    pub fn worst(&self) -> Option<&ChannelComparison> {
        self.channels
            .iter()
            .max_by(|a, b| a.error.total_cmp(&b.error))
    }
}

/// The distinct load orders of a model, ascending.
fn model_orders(model: &Model) -> Vec<u32> {
    let mut o: Vec<u32> = model.loads.iter().map(|l| l.order).collect();
    o.sort_unstable();
    o.dedup();
    o
}

/// Frequency-domain complex amplitudes `Q_k` (coordinates) at every order.
fn frequency_response(
    model: &Model,
    speed_hz: f64,
    orders: &[u32],
) -> Result<Vec<DVector<Complex64>>, ValidateError> {
    let mut ws = crate::frequency::FrequencyWorkspace::new(model);
    orders
        .iter()
        .map(|&k| {
            let f = k as f64 * speed_hz;
            ws.solve(model, f, k)
                .filter(|q| q.iter().all(|z| z.re.is_finite() && z.im.is_finite()))
                .ok_or(ValidateError::Singular { f_hz: f })
        })
        .collect()
}

/// Channel amplitudes `y[k]` of coordinate amplitudes `q[k]` at every order.
fn channel_response(
    model: &Model,
    ch: &Channels,
    speed_hz: f64,
    orders: &[u32],
    q: &[DVector<Complex64>],
) -> Vec<DVector<Complex64>> {
    orders
        .iter()
        .zip(q)
        .map(|(&k, qk)| ch.complex(model, 2.0 * PI * k as f64 * speed_hz, qk))
        .collect()
}

/// Settle-time estimate from the modes (module docs). `q` are the steady amplitudes per order.
fn settle_time(
    model: &Model,
    ch: &Channels,
    speed_hz: f64,
    orders: &[u32],
    q: &[DVector<Complex64>],
    den_min: &[f64],
    budget: f64,
) -> Result<SettleEstimate, ValidateError> {
    let n = model.dim();
    // steady state at t = 0: q = Σ Re Q_k, q̇ = Σ ω_k Im Q_k
    let mut q0 = DVector::<f64>::zeros(n);
    let mut v0 = DVector::<f64>::zeros(n);
    for (k, qk) in orders.iter().zip(q) {
        let w = 2.0 * PI * *k as f64 * speed_hz;
        for i in 0..n {
            q0[i] += qk[i].re;
            v0[i] += w * qk[i].im;
        }
    }
    let (elastic_hz, shapes) = model.elastic_modes();
    let modes = complex_modes(model, &ModeSettings::default()).ok();
    let mq0 = &model.mass * &q0;
    let mv0 = &model.mass * &v0;
    let mut t_settle = 0.0f64;
    let mut slowest: Option<(f64, f64)> = None;
    for j in 0..n {
        let phi = shapes.column(j);
        let wj = 2.0 * PI * elastic_hz[j];
        let eta = phi.dot(&mq0);
        let deta = phi.dot(&mv0);
        let c = if wj > 0.0 {
            (eta * eta + (deta / wj).powi(2)).sqrt()
        } else {
            eta.abs() + deta.abs()
        };
        let phi_c = DVector::from_iterator(n, phi.iter().map(|&x| Complex64::new(x, 0.0)));
        let y = ch.complex(model, wj, &phi_c);
        let peak = (0..ch.len())
            .map(|i| y[i].norm() / den_min[i])
            .fold(0.0, f64::max);
        let r = 3.0 * c * peak;
        if r <= budget {
            continue;
        }
        let (decay, f) = match &modes {
            Some(m) => (m[j].decay(), m[j].f_hz()),
            // without complex modes: a conservative guess, confirmed by the windows
            None => (0.1, elastic_hz[j]),
        };
        if decay <= 1e-12 * (2.0 * PI * f).max(1.0) {
            return Err(ValidateError::Undamped { f_hz: f, decay });
        }
        let t = (r / budget).ln() / decay;
        t_settle = t_settle.max(t);
        if slowest.is_none_or(|(d, _)| decay < d) {
            slowest = Some((decay, f));
        }
    }
    // kernel memory: the missing pre-history `∫_t^∞ R(s) q_ss(t−s) ds ≈ Q R(t)/(−iω)` is a
    // slow forcing of relative size R(t)/ω (absorbed by c + d·τ; required small anyway)
    let w_min = 2.0 * PI * speed_hz * orders.first().copied().unwrap_or(1) as f64;
    let mut memory_s = 0.0f64;
    for h in &model.hereditary {
        let small = |t: f64| h.kernel.value(t) / w_min <= budget;
        if small(1e-3) {
            continue;
        }
        let (mut lo, mut hi) = (1e-3, 1.0);
        while !small(hi) && hi < 1e6 {
            lo = hi;
            hi *= 2.0;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if small(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        memory_s = memory_s.max(hi);
    }
    Ok(SettleEstimate {
        t_settle: t_settle.max(memory_s),
        slowest_decay: slowest.map(|s| s.0),
        slowest_hz: slowest.map(|s| s.1),
        modal_s: t_settle,
        memory_s,
    })
}

/// Least-squares fit of `Σ_k (a_k cos ω_k t + b_k sin ω_k t) + c + d·τ` to several channels,
/// accumulated sample by sample through the normal equations.
#[derive(Debug, Clone)]
pub struct HarmonicFit {
    omegas: Vec<f64>,
    t_mid: f64,
    t_len: f64,
    ata: DMatrix<f64>,
    aty: DMatrix<f64>,
    yty: Vec<f64>,
    basis: Vec<f64>,
    samples: usize,
}

/// The solution of a [`HarmonicFit`].
#[derive(Debug, Clone)]
pub struct FitResult {
    /// `amplitudes[channel][order] = a + i b` (`Re(Q e^{−iωt})` convention).
    pub amplitudes: Vec<Vec<Complex64>>,
    /// Constant and drift (per window length) of each channel.
    pub constant: Vec<f64>,
    pub drift: Vec<f64>,
    /// RMS residual of each channel.
    pub rms_residual: Vec<f64>,
}

impl HarmonicFit {
    /// A fit of `channels` channels at circular frequencies `omegas` over the window
    /// `[t_start, t_start + t_len]` (τ is measured from its middle, in window lengths).
    pub fn new(omegas: &[f64], channels: usize, t_start: f64, t_len: f64) -> HarmonicFit {
        let p = 2 * omegas.len() + 2;
        HarmonicFit {
            omegas: omegas.to_vec(),
            t_mid: t_start + 0.5 * t_len,
            t_len: t_len.max(f64::MIN_POSITIVE),
            ata: DMatrix::zeros(p, p),
            aty: DMatrix::zeros(p, channels),
            yty: vec![0.0; channels],
            basis: vec![0.0; p],
            samples: 0,
        }
    }

    /// Add one sample of every channel at time `t`.
    pub fn add(&mut self, t: f64, y: &[f64]) {
        let p = self.basis.len();
        for (k, w) in self.omegas.iter().enumerate() {
            let (s, c) = (w * t).sin_cos();
            self.basis[2 * k] = c;
            self.basis[2 * k + 1] = s;
        }
        self.basis[p - 2] = 1.0;
        self.basis[p - 1] = (t - self.t_mid) / self.t_len;
        for c in 0..p {
            let bc = self.basis[c];
            for r in c..p {
                self.ata[(r, c)] += self.basis[r] * bc;
            }
        }
        for (j, &yj) in y.iter().enumerate() {
            for r in 0..p {
                self.aty[(r, j)] += self.basis[r] * yj;
            }
            self.yty[j] += yj * yj;
        }
        self.samples += 1;
    }

    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Solve the normal equations (Cholesky, falling back to LU); `None` if singular (too few
    /// samples).
    pub fn solve(&self) -> Option<FitResult> {
        let p = self.basis.len();
        let mut ata = self.ata.clone();
        for c in 0..p {
            for r in c + 1..p {
                ata[(c, r)] = ata[(r, c)];
            }
        }
        let x = match ata.clone().cholesky() {
            Some(ch) => ch.solve(&self.aty),
            None => ata.clone().lu().solve(&self.aty)?,
        };
        if !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        let m = self.aty.ncols();
        let no = self.omegas.len();
        let mut out = FitResult {
            amplitudes: Vec::with_capacity(m),
            constant: Vec::with_capacity(m),
            drift: Vec::with_capacity(m),
            rms_residual: Vec::with_capacity(m),
        };
        for j in 0..m {
            let xj = x.column(j);
            out.amplitudes.push(
                (0..no)
                    .map(|k| Complex64::new(xj[2 * k], xj[2 * k + 1]))
                    .collect(),
            );
            out.constant.push(xj[p - 2]);
            out.drift.push(xj[p - 1]);
            // ‖y − A x‖² = yᵀy − 2 xᵀAᵀy + xᵀAᵀA x
            let aty = self.aty.column(j);
            let ax = &ata * xj;
            let rss = self.yty[j] - 2.0 * xj.dot(&aty) + xj.dot(&ax);
            out.rms_residual
                .push((rss.max(0.0) / self.samples.max(1) as f64).sqrt());
        }
        Some(out)
    }
}

/// Fit sampled data directly (`times[i]`, `values[i]`): the complex amplitudes at `omegas`,
/// the constant and the drift.
pub fn fit_harmonics(times: &[f64], values: &[f64], omegas: &[f64]) -> Option<FitResult> {
    let (t0, t1) = (*times.first()?, *times.last()?);
    let mut fit = HarmonicFit::new(omegas, 1, t0, t1 - t0);
    for (t, y) in times.iter().zip(values) {
        fit.add(*t, &[*y]);
    }
    fit.solve()
}

/// Validate a case at one constant speed: the same case in both engines.
pub fn validate_at(
    case: &Case,
    speed_hz: f64,
    settings: &ValidateSettings,
) -> Result<SpeedReport, ValidateError> {
    validate_cases(case, case, speed_hz, settings, &mut |_, _| {})
}

/// Validate with the time domain run on `time_case` and the frequency domain on `freq_case`
/// (identical for a real validation; different for negative controls). `progress(t, t_end)`
/// is called about every 4096 steps with the simulated time and the current planned end.
pub fn validate_cases(
    time_case: &Case,
    freq_case: &Case,
    speed_hz: f64,
    settings: &ValidateSettings,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<SpeedReport, ValidateError> {
    let tol = settings.tolerance;
    if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
        return Err(ValidateError::Settings(format!(
            "tolerance {tol}: need 0 < tolerance < 1"
        )));
    }
    if !(speed_hz.is_finite() && speed_hz > 0.0) {
        return Err(ValidateError::Settings(format!(
            "speed {speed_hz} Hz: must be finite and > 0"
        )));
    }
    if let Some(h) = settings.dt {
        if !(h.is_finite() && h > 0.0) {
            return Err(ValidateError::Settings(format!(
                "dt {h}: must be finite and > 0 s"
            )));
        }
    }
    if !(settings.window_s.is_finite() && settings.window_s > 0.0) {
        return Err(ValidateError::Settings(format!(
            "window {} s: must be finite and > 0",
            settings.window_s
        )));
    }
    let tmodel = Model::build(time_case);
    let fmodel = Model::build(freq_case);
    let ch = Channels::new(&fmodel);
    let tch = Channels::new(&tmodel);
    if tmodel.names != fmodel.names || tch.names != ch.names {
        return Err(ValidateError::Settings(
            "the two cases have different coordinates, observed points, supports or absorbers"
                .into(),
        ));
    }
    let orders = model_orders(&fmodel);
    if orders.is_empty() || model_orders(&tmodel) != orders {
        return Err(ValidateError::NoLoads);
    }
    let step_budget = tol / 2.0;
    let settle_budget = tol / 4.0;

    // reference: the frequency domain, and the error denominators from it
    let qf = frequency_response(&fmodel, speed_hz, &orders)?;
    let yf = channel_response(&fmodel, &ch, speed_hz, &orders, &qf);
    if yf.iter().all(|y| y.iter().all(|z| z.norm() == 0.0)) {
        return Err(ValidateError::NoResponse { speed_hz });
    }
    let den = ch.denominators(&yf);

    // step, settle time and windows: from the model that is simulated
    let qt = frequency_response(&tmodel, speed_hz, &orders)?;
    let yt = channel_response(&tmodel, &tch, speed_hz, &orders, &qt);
    let den_t = tch.denominators(&yt);
    let sens = step_rule::sensitivities(&tmodel, &tch, speed_hz, &orders, &qt, &den_t);
    let predicted = step_rule::predict_step(speed_hz, &orders, &sens, step_budget);
    let period = 1.0 / speed_hz;
    let mut h = settings
        .dt
        .unwrap_or(period / predicted.steps_per_period as f64);
    let den_min: Vec<f64> = (0..tch.len())
        .map(|j| den_t.iter().map(|d| d[j]).fold(f64::INFINITY, f64::min))
        .collect();
    let mut settle = settle_time(
        &tmodel,
        &tch,
        speed_hz,
        &orders,
        &qt,
        &den_min,
        settle_budget,
    )?;
    let window_periods = ((settings.window_s / period).ceil() as usize).max(20);
    let window_s = window_periods as f64 * period;
    if let Some(t) = settings.settle_s {
        if !(t.is_finite() && t >= 0.0) {
            return Err(ValidateError::Settings(format!(
                "settle time {t} s: must be finite and >= 0"
            )));
        }
        settle.t_settle = t;
    }
    let settle_periods = if settle.t_settle.is_finite() {
        (settle.t_settle / period).ceil()
    } else {
        f64::INFINITY
    };
    let max_t = settings.max_duration.max(2.0 * window_s);
    let t_start = (settle_periods * period)
        .min(max_t - 2.0 * window_s)
        .max(0.0);
    settle.t_settle = t_start;
    let decay_window = settle
        .slowest_decay
        .filter(|d| *d > 0.0)
        .map_or(1.0 - (-1.0f64).exp(), |d| -(-d * window_s).exp_m1());
    // the confirmation watches the channels within 60 dB of the largest of their kind
    let den_confirm: Vec<Vec<f64>> = den_t
        .iter()
        .zip(&yt)
        .map(|(dk, yk)| {
            dk.iter()
                .zip(yk.iter())
                .map(|(&d, y)| if y.norm() >= d { d } else { f64::INFINITY })
                .collect()
        })
        .collect();
    let run_at = |dt: f64, progress: &mut dyn FnMut(f64, f64)| {
        let plan = run::RunPlan {
            speed_hz,
            orders: &orders,
            dt,
            t_start,
            window_s,
            max_t,
            decay_window,
            den: &den_confirm,
            budget: settle_budget,
            history: settings.history,
        };
        run::steady_run(&tmodel, &tch, &plan, progress)
    };

    // the step: the run at h and the run at 2h, halving h while the estimate is too large
    let mut coarse = run_at(2.0 * h, progress)?;
    let mut fine = run_at(h, progress)?;
    let mut total_steps = coarse.steps + fine.steps;
    let mut refinements = 0;
    let (mut estimate, mut est_j, _) =
        step_rule::step_error_estimate(&fine.fit.amplitudes, &coarse.fit.amplitudes, &den_t);
    while settings.dt.is_none()
        && estimate > step_budget
        && refinements < step_rule::MAX_REFINEMENTS
    {
        h *= 0.5;
        refinements += 1;
        coarse = fine;
        fine = run_at(h, progress)?;
        total_steps += fine.steps;
        (estimate, est_j, _) =
            step_rule::step_error_estimate(&fine.fit.amplitudes, &coarse.fit.amplitudes, &den_t);
    }

    let mut channels = Vec::with_capacity(ch.len() * orders.len());
    let mut max_error = 0.0f64;
    for (k, (&order, yk)) in orders.iter().zip(&yf).enumerate() {
        for j in 0..ch.len() {
            let zt = fine.fit.amplitudes[j][k];
            let err = (zt - yk[j]).norm() / den[k][j];
            max_error = max_error.max(err);
            channels.push(ChannelComparison {
                name: ch.names[j].clone(),
                kind: ch.kinds[j],
                units: ch.units(j),
                order,
                time: zt,
                frequency: yk[j],
                denominator: den[k][j],
                error: err,
            });
        }
    }
    let fit_residual = (0..ch.len())
        .map(|j| fine.fit.rms_residual[j] / den_min[j])
        .fold(0.0, f64::max);
    Ok(SpeedReport {
        speed_hz,
        orders,
        dt: h,
        dt_chosen: settings.dt.is_none(),
        step: StepReport {
            dt: h,
            dt_chosen: settings.dt.is_none(),
            sensitivity: predicted.sensitivity,
            sensitivity_channel: tch.names[predicted.channel].clone(),
            predicted_steps_per_period: predicted.steps_per_period,
            refinements,
            estimated_error: estimate,
            estimated_channel: tch.names[est_j].clone(),
            budget: step_budget,
            total_steps,
        },
        settle,
        window_periods,
        window_s,
        duration_s: fine.t_end,
        residual_transient: fine.residual_transient.max(coarse.residual_transient),
        settled: fine.settled && coarse.settled,
        fit_residual,
        channels,
        max_error,
        steps: fine.steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_recovers_harmonics_constant_and_drift() {
        let (w1, w2) = (2.0 * PI * 7.0, 2.0 * PI * 14.0);
        let n = 7000;
        let times: Vec<f64> = (0..=n).map(|i| 2.0 + i as f64 * 1e-4).collect();
        let q1 = Complex64::new(0.3, -1.2);
        let q2 = Complex64::new(-0.05, 0.4);
        let vals: Vec<f64> = times
            .iter()
            .map(|&t| {
                (q1 * Complex64::from_polar(1.0, -w1 * t)).re
                    + (q2 * Complex64::from_polar(1.0, -w2 * t)).re
                    + 0.7
                    + 0.01 * (t - 2.35)
            })
            .collect();
        let r = fit_harmonics(&times, &vals, &[w1, w2]).unwrap();
        assert!((r.amplitudes[0][0] - q1).norm() < 1e-10);
        assert!((r.amplitudes[0][1] - q2).norm() < 1e-10);
        assert!((r.constant[0] - 0.7).abs() < 1e-10);
        assert!((r.drift[0] - 0.01 * 0.7).abs() < 1e-10);
        assert!(r.rms_residual[0] < 1e-6);
    }
}
