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

mod fit;
mod settle;
mod step;
mod validate;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

pub use fit::{fit_harmonics, FitResult, HarmonicFit};
pub use settle::CannotSettle;
pub use step::choose_step;
pub use validate::{validate_at, validate_models};

use crate::channel::Channel;
use crate::model::{Coordinate, Model, BODY_DOFS};
use crate::settings::{HistoryMethod, TimeStep};
use crate::time::IntegratorError;

/// Parameters of a validation run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidateSettings {
    /// Required agreement, relative to the largest amplitude at the speed (SPEC default 0.01).
    /// The step and the settle time are chosen from it (each error budget `tol/4`).
    pub tolerance: f64,
    /// Time step; `None` chooses it from the speed and the tolerance (module docs).
    pub dt: Option<TimeStep>,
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
            history: HistoryMethod::default(),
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
    /// The settings are out of range.
    Settings(String),
    #[error("the case has no loads: nothing to compare")]
    /// The case has no loads (or the two models' orders differ).
    NoLoads,
    #[error("the steady response is zero at {speed_hz} Hz: nothing to compare")]
    /// The steady response is zero.
    NoResponse {
        /// Rotor speed (Hz).
        speed_hz: f64,
    },
    #[error("D(ω) is singular at {f_hz} Hz (an undamped resonance hit exactly)")]
    /// `D(ω)` is singular.
    Singular {
        /// Excitation frequency (Hz).
        f_hz: f64,
    },
    #[error("mode at {f_hz} Hz is excited by the loads but undamped (decay {decay} 1/s): the transient never dies out, there is no steady state to compare")]
    /// An excited mode does not decay.
    Undamped {
        /// Its frequency (Hz).
        f_hz: f64,
        /// Its decay rate (1/s).
        decay: f64,
    },
    #[error("time domain: {0}")]
    /// The integrator could not be built.
    Integrator(#[from] IntegratorError),
    #[error("time domain: the state became non-finite at t = {t} s")]
    /// The time-domain state became non-finite.
    BlowUp {
        /// Time (s).
        t: f64,
    },
    #[error("{0}")]
    /// The transient outlives the simulated-time limit: the case cannot be validated at
    /// that speed (decided before any step is taken).
    CannotSettle(#[from] Box<CannotSettle>),
}

/// One channel at one order: time-domain fit against the frequency domain.
#[derive(Debug, Clone)]
pub struct ChannelComparison {
    /// `body.x`, `body.ry`, `A1.1` (absorber A1, mass 1), `paw1.x` (observed point, axis);
    /// units `m` or `rad`.
    pub channel: Channel,
    /// Load order.
    pub order: u32,
    /// Complex amplitudes, `q(t) = Re(Q e^{−iωt})`.
    pub time: Complex64,
    /// Frequency-domain complex amplitude.
    pub frequency: Complex64,
    /// `|Q̃ − Q| · w / A_ref` (w = 1, or L for rotations).
    pub error: f64,
}

impl ChannelComparison {
    /// The channel's name, e.g. `paw1.x`.
    pub fn name(&self) -> &str {
        self.channel.name()
    }
    /// `|Q̃|` of the time-domain fit.
    pub fn time_amplitude(&self) -> f64 {
        self.time.norm()
    }
    /// `|Q|` of the frequency domain.
    pub fn frequency_amplitude(&self) -> f64 {
        self.frequency.norm()
    }
    /// Phase in degrees, `−arg Q` (the `response` CSV convention: `q = |Q| cos(ωt + phase)`).
    pub fn time_phase_deg(&self) -> f64 {
        -self.time.arg().to_degrees()
    }
    /// Phase of the frequency domain in degrees.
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
    /// Rotor speed (Hz).
    pub speed_hz: f64,
    /// Load orders compared.
    pub orders: Vec<u32>,
    /// Time step used (s) and whether it was chosen by the rule.
    pub dt: f64,
    /// Whether the step was chosen by the rule (not given).
    pub dt_chosen: bool,
    /// Sensitivity `S` of the step rule (largest over orders).
    pub sensitivity: f64,
    /// The settle-time estimate and the fit start.
    pub settle: SettleEstimate,
    /// Fit window: whole rotor periods and its length (s).
    pub window_periods: usize,
    /// Length of the fit window (s).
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
    /// The length scale `L` of rotations (m).
    pub length_scale: f64,
    /// Every channel at every order.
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

/// The compared channels of a model, their weights in the error, and the linear map from `q`.
pub(crate) struct Channels {
    pub(crate) channels: Vec<Channel>,
    /// Weight in the error (1, or L for rotations).
    pub(crate) weight: Vec<f64>,
    /// m × n.
    pub(crate) map: DMatrix<f64>,
}

impl Channels {
    pub(crate) fn new(model: &Model) -> Channels {
        let n = model.dim();
        let length = model.length_scale;
        let mut channels = Vec::new();
        let mut weight = Vec::new();
        let mut rows: Vec<Vec<f64>> = Vec::new();
        for (i, c) in model.coordinates.iter().enumerate() {
            let mut r = vec![0.0; n];
            r[i] = 1.0;
            rows.push(r);
            match c {
                Coordinate::Body(d) => {
                    let dof = BODY_DOFS[*d];
                    let rot = *d >= 3;
                    channels.push(Channel::flat(
                        format!("body.{dof}"),
                        if rot { "rad" } else { "m" },
                        format!("body {dof}"),
                    ));
                    weight.push(if rot { length } else { 1.0 });
                }
                Coordinate::AbsorberMass { .. } => {
                    channels.push(Channel::flat(
                        model.names[i].clone(),
                        "m",
                        format!("absorber mass {}", model.names[i]),
                    ));
                    weight.push(1.0);
                }
            }
        }
        for o in &model.observers {
            for (ax, axis) in ["x", "y", "z"].iter().enumerate() {
                channels.push(Channel::flat(
                    format!("{}.{axis}", o.name),
                    "m",
                    format!("point {} along {axis}", o.name),
                ));
                weight.push(1.0);
                rows.push((0..n).map(|c| o.map[(ax, c)]).collect());
            }
        }
        let m = rows.len();
        let map = DMatrix::from_fn(m, n, |r, c| rows[r][c]);
        Channels {
            channels,
            weight,
            map,
        }
    }
    pub(crate) fn len(&self) -> usize {
        self.channels.len()
    }
    pub(crate) fn complex(&self, q: &DVector<Complex64>) -> DVector<Complex64> {
        self.map.map(|x| Complex64::new(x, 0.0)) * q
    }
}
