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
//! a start from rest); they are fitted but not compared. The channels are every kept body
//! coordinate, every absorber mass and every observed point along x, y, z. Each channel's
//! error at order k is the complex difference `|Q̃_k − Q_k|` (amplitude *and* phase) divided
//! by the **largest amplitude at that speed**, over all channels and orders, so that
//! antiresonances do not blow it up. Rotations enter scaled by a length `L` (the largest
//! distance from G of a support, absorber, force or observed point, at least 1 cm) so that
//! radians and metres are commensurate.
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
//! `c_j = sqrt((φ_jᵀM q_ss(0))² + (φ_jᵀM q̇_ss(0)/ω_j)²)` and its largest channel amplitude is
//! `r_j = c_j · max_i |w_i φ_ij| / A_ref`. The fit starts at
//!
//! `t_settle = max_j ln(3 r_j / ε_t) / σ_j`,  `ε_t = tol/4`
//!
//! (modes with `3 r_j ≤ ε_t`, e.g. absorber modes that the loads cannot excite by symmetry,
//! are skipped), and at least the kernel-memory time `t_m`: a start from rest lacks the
//! pre-history `∫_t^∞ R(s) q_ss(t−s) ds ≈ Q R(t)/(−iω)`, a slow (non-oscillatory) forcing of
//! relative size `R(t)/ω`, so `t_m` is the first t with `R_m(t)/ω_min ≤ ε_t` for every
//! material (it is small: 0.3 s for the paper mount; what is left of the creep is absorbed by
//! `c + d·τ`). An excited mode with no decay has no steady state ([`ValidateError::Undamped`]).
//! The start is rounded up to whole periods. **Confirmation:** consecutive windows are fitted;
//! a residual transient of relative size `ε` decaying at `σ` changes the fit between two
//! windows by about `ε (1 − e^{−σ T_w})`, so the residual is estimated as
//! `change / (1 − e^{−σ_min T_w})` (σ_min over the participating modes) and the run goes on,
//! window after window, until that is below `ε_t` or the duration limit is reached (then the
//! report says `settled = false`).
//!
//! # Step
//!
//! Newmark's average acceleration rule is the trapezoidal rule: a sampled harmonic
//! `q_n = Q e^{−iωnh}` has exactly `q̇ = −iω̂ q`, `q̈ = −ω̂² q` with
//! `ω̂ = (2/h) tan(ωh/2) = ω (1 + δ)`, `δ ≈ (ωh)²/12` — the discrete steady state is the
//! frequency-domain one with inertia and damping evaluated at ω̂ (no amplitude decay, no
//! accumulating phase error: the phase error per radian of the free motion is the same δ). The
//! product-trapezoidal memory integral of the piecewise-linear interpolant scales `F(ω)` by
//! `sinc²(ωh/2) ≈ 1 − δ`. To first order the amplitude error is therefore `S δ` with the
//! sensitivity
//!
//! `S = max_i w_i (|[D⁻¹ (iC + 2ωM) ω Q]_i| + |[D⁻¹ Σ_m F_m K_m Q]_i|) / A_ref`,
//!
//! computed from the model at each order (large near a resonance: `S ≈ 1/ζ`). The step is the
//! largest `h = 1/(f m)` (m whole steps per rotor period, so every window is sampled exactly
//! periodically) with `S_k (ω_k h)²/12 ≤ tol/4` for every order k, and at least 16 steps per
//! period of the highest harmonic.

pub mod settle_limit;

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::frequency::{complex_modes, dynamic_stiffness, ModeSettings};
use crate::model::{Case, Coordinate, Model, Rotor, BODY_DOFS};
use crate::time::{HistoryMethod, Integrator, IntegratorError, IntegratorSettings};

/// Parameters of a validation run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidateSettings {
    /// Required agreement, relative to the largest amplitude at the speed (SPEC default 0.01).
    /// The step and the settle time are chosen from it (each error budget `tol/4`).
    pub tolerance: f64,
    /// Time step (s); `None` chooses it from the speed and the tolerance (module docs).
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
            tolerance: 0.01,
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
    #[error("{0}")]
    CannotSettle(#[from] Box<settle_limit::CannotSettle>),
}

/// One channel at one order: time-domain fit against the frequency domain.
#[derive(Debug, Clone)]
pub struct ChannelComparison {
    /// `body.x`, `body.ry`, `A1.1` (absorber A1, mass 1), `paw1.x` (observed point, axis).
    pub name: String,
    /// `m` or `rad`.
    pub units: &'static str,
    pub order: u32,
    /// Complex amplitudes, `q(t) = Re(Q e^{−iωt})`.
    pub time: Complex64,
    pub frequency: Complex64,
    /// `|Q̃ − Q| · w / A_ref` (w = 1, or L for rotations).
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
    /// The modal part of the rule, `max_j ln(3 r_j/ε_t)/σ_j` (s).
    pub modal_s: f64,
    /// The kernel-memory part: the first t with `R_m(t)/ω_min ≤ ε_t` for every material (s).
    pub memory_s: f64,
}

/// The result at one speed.
#[derive(Debug, Clone)]
pub struct SpeedReport {
    pub speed_hz: f64,
    pub orders: Vec<u32>,
    /// Time step used (s) and whether it was chosen by the rule.
    pub dt: f64,
    pub dt_chosen: bool,
    /// Sensitivity `S` of the step rule (largest over orders).
    pub sensitivity: f64,
    pub settle: SettleEstimate,
    /// Fit window: whole rotor periods and its length (s).
    pub window_periods: usize,
    pub window_s: f64,
    /// Total simulated time (s); the compared fit is the last window.
    pub duration_s: f64,
    /// Estimated residual transient in the last fit (relative), from consecutive windows.
    pub residual_transient: f64,
    /// Whether that estimate came below `tolerance/4` within the duration limit.
    pub settled: bool,
    /// RMS of the fit residual relative to `A_ref` (largest over channels).
    pub fit_residual: f64,
    /// Largest amplitude at this speed (m; rotations × L), and L (m).
    pub reference_amplitude: f64,
    pub length_scale: f64,
    pub channels: Vec<ChannelComparison>,
    /// Largest channel error.
    pub max_error: f64,
    /// Number of integration steps.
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

/// The compared channels of a model: names, units, and the linear map from `q`.
struct Channels {
    names: Vec<String>,
    units: Vec<&'static str>,
    /// Weight in the error (1, or L for rotations).
    weight: Vec<f64>,
    /// m × n.
    map: DMatrix<f64>,
}

impl Channels {
    fn new(model: &Model, length: f64) -> Channels {
        let n = model.dim();
        let mut names = Vec::new();
        let mut units = Vec::new();
        let mut weight = Vec::new();
        let mut rows: Vec<Vec<f64>> = Vec::new();
        for (i, c) in model.coordinates.iter().enumerate() {
            let mut r = vec![0.0; n];
            r[i] = 1.0;
            rows.push(r);
            match c {
                Coordinate::Body(d) => {
                    names.push(format!("body.{}", BODY_DOFS[*d]));
                    let rot = *d >= 3;
                    units.push(if rot { "rad" } else { "m" });
                    weight.push(if rot { length } else { 1.0 });
                }
                Coordinate::AbsorberMass { .. } => {
                    names.push(model.names[i].clone());
                    units.push("m");
                    weight.push(1.0);
                }
            }
        }
        for o in &model.observers {
            for (ax, axis) in ["x", "y", "z"].iter().enumerate() {
                names.push(format!("{}.{axis}", o.name));
                units.push("m");
                weight.push(1.0);
                rows.push((0..n).map(|c| o.map[(ax, c)]).collect());
            }
        }
        let m = rows.len();
        let map = DMatrix::from_fn(m, n, |r, c| rows[r][c]);
        Channels {
            names,
            units,
            weight,
            map,
        }
    }
    fn len(&self) -> usize {
        self.names.len()
    }
    fn complex(&self, q: &DVector<Complex64>) -> DVector<Complex64> {
        self.map.map(|x| Complex64::new(x, 0.0)) * q
    }
}

/// The length scale `L` (m): the largest distance from G of any support, absorber, force or
/// observed point, at least 0.01 m.
pub fn length_scale(case: &Case) -> f64 {
    case.supports
        .iter()
        .map(|s| s.at.norm())
        .chain(case.absorbers.iter().map(|a| a.at.norm()))
        .chain(case.forces.iter().map(|f| f.at.norm()))
        .chain(case.observers.iter().map(|o| o.at.norm()))
        .fold(0.01, f64::max)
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

/// Largest weighted channel amplitude over all orders.
fn reference_amplitude(ch: &Channels, q: &[DVector<Complex64>]) -> f64 {
    q.iter()
        .flat_map(|qk| {
            let y = ch.complex(qk);
            (0..ch.len())
                .map(|i| y[i].norm() * ch.weight[i])
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

/// Sensitivity `S` of the step rule at one order (module docs).
fn sensitivity(model: &Model, ch: &Channels, omega: f64, q: &DVector<Complex64>, aref: f64) -> f64 {
    let w = Complex64::new(omega, 0.0);
    let d = dynamic_stiffness(model, w);
    let lu = d.lu();
    let n = model.dim();
    let inertia = DMatrix::from_fn(n, n, |r, c| {
        (Complex64::i() * model.damping[(r, c)] + 2.0 * omega * model.mass[(r, c)]) * omega
    });
    let mut memory = DMatrix::<Complex64>::zeros(n, n);
    for h in &model.hereditary {
        let f = h.kernel.fourier(w);
        memory += h.stiffness.map(|k| f * k);
    }
    let (Some(d1), Some(d2)) = (lu.solve(&(inertia * q)), lu.solve(&(memory * q))) else {
        return f64::INFINITY;
    };
    let (y1, y2) = (ch.complex(&d1), ch.complex(&d2));
    (0..ch.len())
        .map(|i| (y1[i].norm() + y2[i].norm()) * ch.weight[i] / aref)
        .fold(0.0, f64::max)
}

/// The step rule (module docs): `h = 1/(f m)` with whole `m`, and the largest sensitivity.
pub fn choose_step(
    model: &Model,
    length: f64,
    speed_hz: f64,
    tolerance: f64,
) -> Result<(f64, f64), ValidateError> {
    let orders = model_orders(model);
    if orders.is_empty() {
        return Err(ValidateError::NoLoads);
    }
    let ch = Channels::new(model, length);
    let q = frequency_response(model, speed_hz, &orders)?;
    let aref = reference_amplitude(&ch, &q);
    if aref <= 0.0 || !aref.is_finite() {
        return Err(ValidateError::NoResponse { speed_hz });
    }
    let kmax = *orders.last().expect("orders is not empty") as f64;
    let mut h = 1.0 / (16.0 * kmax * speed_hz);
    let mut smax = 0.0f64;
    for (k, qk) in orders.iter().zip(&q) {
        let omega = 2.0 * PI * *k as f64 * speed_hz;
        let s = sensitivity(model, &ch, omega, qk, aref);
        smax = smax.max(s);
        if s > 0.0 {
            h = h.min((3.0 * tolerance / s).sqrt() / omega);
        }
    }
    let m = (1.0 / (speed_hz * h)).ceil().min(1e6);
    Ok((1.0 / (speed_hz * m), smax))
}

/// Settle-time estimate from the modes (module docs). `q` are the steady amplitudes per order.
fn settle_time(
    model: &Model,
    ch: &Channels,
    speed_hz: f64,
    orders: &[u32],
    q: &[DVector<Complex64>],
    aref: f64,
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
        let y = &ch.map * phi;
        let peak = (0..ch.len())
            .map(|i| y[i].abs() * ch.weight[i])
            .fold(0.0, f64::max);
        let r = 3.0 * c * peak / aref;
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
    if tmodel.names != fmodel.names
        || tmodel
            .observers
            .iter()
            .map(|o| &o.name)
            .ne(fmodel.observers.iter().map(|o| &o.name))
    {
        return Err(ValidateError::Settings(
            "the two cases have different coordinates or observed points".into(),
        ));
    }
    let orders = model_orders(&fmodel);
    if orders.is_empty() || model_orders(&tmodel) != orders {
        return Err(ValidateError::NoLoads);
    }
    let length = length_scale(freq_case);
    let ch = Channels::new(&fmodel, length);
    let budget = tol / 4.0;

    // reference: the frequency domain
    let qf = frequency_response(&fmodel, speed_hz, &orders)?;
    let aref = reference_amplitude(&ch, &qf);
    if aref <= 0.0 || !aref.is_finite() {
        return Err(ValidateError::NoResponse { speed_hz });
    }

    // step, settle time and windows: from the model that is simulated
    let (h_rule, sens) = choose_step(&tmodel, length, speed_hz, tol)?;
    let h = settings.dt.unwrap_or(h_rule);
    let qt = frequency_response(&tmodel, speed_hz, &orders)?;
    let aref_t = reference_amplitude(&ch, &qt).max(f64::MIN_POSITIVE);
    let mut settle = settle_time(&tmodel, &ch, speed_hz, &orders, &qt, aref_t, budget)?;
    let period = 1.0 / speed_hz;
    let window_periods = ((settings.window_s / period).ceil() as usize).max(20);
    let window_s = window_periods as f64 * period;
    if let Some(t) = settings.settle_s {
        if !(t.is_finite() && t >= 0.0) {
            return Err(ValidateError::Settings(format!(
                "settle time {t} s: must be finite and >= 0"
            )));
        }
        settle.t_settle = t;
    } else {
        settle_limit::check(&settle, speed_hz, window_s, settings.max_duration)?;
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
    let window_steps = ((window_s / h).round() as usize).max(1);
    let first_boundary = (t_start / h).round() as usize;
    let max_steps = (max_t / h).ceil() as usize;
    if max_steps as f64 > 2e9 {
        return Err(ValidateError::Settings(format!(
            "{max_t} s at dt {h} s is more than 2e9 steps"
        )));
    }

    let mut integ = Integrator::new(
        &tmodel,
        Rotor::Constant { speed_hz },
        IntegratorSettings {
            dt: h,
            duration: max_steps as f64 * h,
            history: settings.history,
            every: 1,
        },
    )?;
    let omegas: Vec<f64> = orders
        .iter()
        .map(|&k| 2.0 * PI * k as f64 * speed_hz)
        .collect();
    let m = ch.len();
    let mut s = integ.initial_state();
    let mut y = vec![0.0; m];
    let mut fit: Option<HarmonicFit> = None;
    let mut previous: Option<FitResult> = None;
    // largest change of any weighted channel amplitude between two consecutive windows,
    // relative to the reference amplitude
    let window_change = |prev: &FitResult, cur: &FitResult| -> f64 {
        let mut change = 0.0f64;
        for j in 0..m {
            for k in 0..orders.len() {
                change = change.max(
                    (prev.amplitudes[j][k] - cur.amplitudes[j][k]).norm() * ch.weight[j] / aref,
                );
            }
        }
        change
    };
    let mut last: Option<(FitResult, f64)> = None;
    let mut residual_transient = f64::INFINITY;
    let mut settled = false;
    let decay_window = settle
        .slowest_decay
        .filter(|d| *d > 0.0)
        .map_or(1.0 - (-1.0f64).exp(), |d| -(-d * window_s).exp_m1());
    let mut planned_end = (first_boundary + 2 * window_steps) as f64 * h;
    while s.step < max_steps {
        if s.step == first_boundary
            || (s.step > first_boundary && (s.step - first_boundary).is_multiple_of(window_steps))
        {
            if let Some(f) = fit.take() {
                let r = f.solve();
                if let (Some(prev), Some(cur)) = (&previous, &r) {
                    residual_transient = window_change(prev, cur) / decay_window;
                }
                if let Some(cur) = r {
                    last = Some((cur.clone(), s.t));
                    previous = Some(cur);
                }
                if residual_transient <= budget {
                    settled = true;
                    break;
                }
                planned_end = (s.t + window_s).min(max_steps as f64 * h);
            }
            if s.step + window_steps <= max_steps {
                fit = Some(HarmonicFit::new(&omegas, m, s.t, window_s));
            }
        }
        if !integ.step(&mut s) {
            return Err(ValidateError::BlowUp { t: s.t });
        }
        if let Some(f) = &mut fit {
            for (j, yj) in y.iter_mut().enumerate() {
                *yj = ch.map.row(j).dot(&s.q.transpose());
            }
            f.add(s.t, &y);
        }
        if s.step.is_multiple_of(4096) {
            progress(s.t, planned_end);
        }
    }
    if !settled {
        // the last window may have ended exactly at the limit
        if let Some(f) = fit.take() {
            if let Some(cur) = f.solve() {
                if let Some(prev) = &previous {
                    residual_transient = window_change(prev, &cur) / decay_window;
                    settled = residual_transient <= budget;
                }
                last = Some((cur, s.t));
            }
        }
    }
    progress(s.t, s.t);
    let (fitres, t_end) = last.ok_or_else(|| {
        ValidateError::Settings(format!(
            "no fit window fits in {max_t} s (window {window_s} s)"
        ))
    })?;

    let mut channels = Vec::with_capacity(m * orders.len());
    let mut max_error = 0.0f64;
    let mut fit_residual = 0.0f64;
    for (k, (&order, qk)) in orders.iter().zip(&qf).enumerate() {
        let yf = ch.complex(qk);
        for j in 0..m {
            let zt = fitres.amplitudes[j][k];
            let err = (zt - yf[j]).norm() * ch.weight[j] / aref;
            max_error = max_error.max(err);
            channels.push(ChannelComparison {
                name: ch.names[j].clone(),
                units: ch.units[j],
                order,
                time: zt,
                frequency: yf[j],
                error: err,
            });
        }
    }
    for j in 0..m {
        fit_residual = fit_residual.max(fitres.rms_residual[j] * ch.weight[j] / aref);
    }
    Ok(SpeedReport {
        speed_hz,
        orders,
        dt: h,
        dt_chosen: settings.dt.is_none(),
        sensitivity: sens,
        settle,
        window_periods,
        window_s,
        duration_s: t_end,
        residual_transient,
        settled,
        fit_residual,
        reference_amplitude: aref,
        length_scale: length,
        channels,
        max_error,
        steps: s.step,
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
