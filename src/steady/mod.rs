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
//! (amplitude *and* phase) are defined in `channels` (one [`Channel`] each).
//!
//! # Error budget
//!
//! The tolerance `tol` is split: the estimated step error `ε_h = tol/2` (`step`), the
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
//! # Start
//!
//! By default ([`ValidateStart::Steady`]) every level of every run starts on its own harmonic
//! steady state — the discrete scheme's, with each material's whole past in its fast history
//! ([`crate::time::Integrator::steady_state`]: `D̂(ω) Q̂ = F` with Newmark's `ω̂` and the
//! histories' memory symbols) — and the fit starts at `t = 0`. This is an initial condition
//! only: a linear scheme's steady state does not depend on where it starts, and whatever
//! transient the start leaves (none, to round-off, when the integrator does what `D̂`
//! says) is measured by the confirmation above, which runs on until it is within `ε_t`, as
//! after a start from rest. So the comparison with the frequency domain is as independent as
//! before; what goes is the settle time a start from rest needs — the lightly damped modes
//! near the speed (57 s at 200 absorbers, of 63 s simulated). A start from rest
//! ([`ValidateStart::Rest`], `validate --start rest`) fits from the settle rule's time; it is
//! also what a run with the direct history or with foundation motions gets (the direct sum
//! starts at `t = 0`; the foundation's histories have no steady start built).
//!
//! # Step
//!
//! Predicted per channel from the scheme's error model (Newmark's period error, order 2; the
//! extrapolated scheme's `h⁴` residual, order 4: `step::StepErrorModel`) and verified from
//! the runs at `h` and `2h` (`step`); the compared time-domain amplitudes are those of the run
//! at `h`. With the extrapolated scheme every level (`h/2^i`) is fitted over the same windows
//! and the fits are combined with the extrapolation's weights — the fit is linear in the
//! samples, so that is the fit of the extrapolated signal (`run`).

pub(crate) mod channels;
mod fit;
mod run;
mod settle;
pub(crate) mod step;
mod validate;

use num_complex::Complex64;

pub(crate) use channels::{ChannelKind, Channels};
pub use channels::{Sampler, KIND_FLOOR};
pub use fit::{fit_harmonics, FitResult, HarmonicFit};
pub use settle::CannotSettle;
pub use step::{predict_step, sensitivities, step_error_estimate, StepPrediction, MAX_REFINEMENTS};
pub use validate::{settle_time_at, validate_at, validate_models};

use crate::channel::Channel;
use crate::settings::{HistoryMethod, Scheme, TimeStep};
use crate::time::IntegratorError;

/// Parameters of a validation run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidateSettings {
    /// Required agreement of every channel, relative to its own amplitude (floored at 1e−3 of
    /// the largest of its kind; SPEC default 1e−3). The step and the settle time are chosen
    /// from it (budgets in the module docs).
    pub tolerance: f64,
    /// Time step; `None` chooses it from the speed and the tolerance (`step`). A given step
    /// is not refined, but its error is still estimated from `2·dt`.
    pub dt: Option<TimeStep>,
    /// History evaluation of the time domain (default fast, 1e−10).
    pub history: HistoryMethod,
    /// Step scheme of the time domain (default Newmark; the extrapolated scheme is order 4,
    /// its step predicted and verified at that order: `step`).
    pub scheme: Scheme,
    /// Least length of a fit window (s); the window is whole rotor periods, at least 20.
    pub window_s: f64,
    /// Longest simulated time (s) before giving up on the confirmation (default 300 s).
    pub max_duration: f64,
    /// Start of the first fit window (s); `None` (default): the settle-time rule. A start that
    /// is too early is caught by the consecutive-window confirmation, which runs on.
    pub settle_s: Option<f64>,
    /// Most time steps the first two runs of a speed (at `2·dt` and at `dt`, over two fit
    /// windows at least: the settle time comes on top) may take; more is
    /// [`ValidateError::TooMuchWork`], said before the settle time's modes and any step. `None` (default): no limit. `Some(0.0)` only plans: it returns the
    /// work of the speed in that error (the cost model of [`crate::plan::ValidatePlan`]).
    pub max_steps: Option<f64>,
    /// Where the time-domain runs start (default [`ValidateStart::Steady`]).
    pub start: ValidateStart,
}

/// Where the time-domain runs of a validation start (module docs, "Start").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ValidateStart {
    /// On each run's own harmonic steady state ([`crate::time::Integrator::steady_state`]),
    /// fitted from `t = 0`, when the run can (the fast history, no foundation motion); from
    /// rest otherwise.
    #[default]
    Steady,
    /// From rest, fitted from the settle rule's time.
    Rest,
}

impl ValidateStart {
    /// Every start, by name.
    pub const ALL: [ValidateStart; 2] = [ValidateStart::Steady, ValidateStart::Rest];

    /// The start's name (`steady`, `rest`).
    pub fn name(self) -> &'static str {
        match self {
            ValidateStart::Steady => "steady",
            ValidateStart::Rest => "rest",
        }
    }

    /// The start of a name.
    pub fn from_name(name: &str) -> Option<ValidateStart> {
        ValidateStart::ALL.into_iter().find(|s| s.name() == name)
    }
}

impl Default for ValidateSettings {
    fn default() -> Self {
        ValidateSettings {
            tolerance: 1e-3,
            dt: None,
            history: HistoryMethod::default(),
            scheme: Scheme::Newmark,
            window_s: 1.0,
            max_duration: 300.0,
            settle_s: None,
            max_steps: None,
            start: ValidateStart::Steady,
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
    #[error("time domain: {0}")]
    /// A run could not start on its steady state.
    SteadyStart(#[from] crate::time::SteadyStartError),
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
    #[error("the validation at {speed_hz} Hz would take at least {steps:.3e} time steps (dt {dt:.4e} s over {duration_s:.4} s simulated, at 2·dt and at dt, before the settle time), more than the limit of {limit:.3e}")]
    /// The first runs of a speed would take more steps than
    /// [`ValidateSettings::max_steps`] (decided before any step is taken).
    TooMuchWork {
        /// Rotor speed (Hz).
        speed_hz: f64,
        /// Steps of the runs at `2·dt` and at `dt` over two fit windows (the least the speed
        /// takes).
        steps: f64,
        /// The step (s).
        dt: f64,
        /// Simulated time of each run (s): two fit windows.
        duration_s: f64,
        /// The limit.
        limit: f64,
    },
}

/// One channel at one order: time-domain fit against the frequency domain.
#[derive(Debug, Clone)]
pub struct ChannelComparison {
    /// `body.x`, `body.ry`, `A1.1` (absorber A1, mass 1), `paw1.x` (observed point, axis),
    /// `paw1.x.force` (support, axis), `foundation.x.force`, `A1.1.stroke`; units `m`, `rad`
    /// or `N`.
    pub channel: Channel,
    /// The kind it is judged within (`channels`).
    pub kind: ChannelKind,
    /// Load order.
    pub order: u32,
    /// Complex amplitudes, `q(t) = Re(Q e^{−iωt})`.
    pub time: Complex64,
    /// Frequency-domain complex amplitude.
    pub frequency: Complex64,
    /// `max(|Q_freq|, 1e−3 · largest of the kind)`.
    pub denominator: f64,
    /// `|Q_time − Q_freq| / denominator`.
    pub error: f64,
}

impl ChannelComparison {
    /// The channel's name, e.g. `paw1.x`.
    pub fn name(&self) -> &str {
        self.channel.name()
    }
    /// The channel's units.
    pub fn units(&self) -> &str {
        &self.channel.units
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
    /// Time step used (s).
    pub dt: f64,
    /// Whether it was chosen by the rule (not given).
    pub dt_chosen: bool,
    /// Largest per-channel sensitivity `S` of the prediction.
    pub sensitivity: f64,
    /// The channel of that sensitivity.
    pub sensitivity_channel: String,
    /// Steps per period first predicted.
    pub predicted_steps_per_period: usize,
    /// How many times the verification halved the step.
    pub refinements: usize,
    /// Estimated step error `max |Y_h − Y_2h| / (3 den)`.
    pub estimated_error: f64,
    /// The channel of that estimate.
    pub estimated_channel: String,
    /// Its budget (`tol/2`).
    pub budget: f64,
    /// Newmark steps of every run (the 2h runs and every extrapolation level included).
    pub total_steps: usize,
    /// The step scheme.
    pub scheme: Scheme,
    /// Newmark steps per step of the scheme (1; `Σ 2^i` over the extrapolation's levels).
    pub newmark_steps_per_step: usize,
}

/// The result at one speed.
#[derive(Debug, Clone)]
pub struct SpeedReport {
    /// Rotor speed (Hz).
    pub speed_hz: f64,
    /// Load orders compared.
    pub orders: Vec<u32>,
    /// Time step used (s).
    pub dt: f64,
    /// Whether the step was chosen by the rule (not given).
    pub dt_chosen: bool,
    /// How the step was predicted, verified and refined.
    pub step: StepReport,
    /// The settle-time estimate and the fit start (`t_settle = 0` for a steady start).
    pub settle: SettleEstimate,
    /// Where the runs started (a [`ValidateStart::Steady`] asked of a run that cannot start
    /// so is [`ValidateStart::Rest`] here).
    pub start: ValidateStart,
    /// Fit window: whole rotor periods.
    pub window_periods: usize,
    /// Length of the fit window (s).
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
    /// Every channel at every order.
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
