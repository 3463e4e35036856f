//! The time-domain vocabulary shared by the case file, the integrator, the histories and the
//! cross-validation, each value validated once, when it is constructed (SPEC §3, §5):
//!
//! * [`TimeStep`]: the uniform step `h` (finite, > 0 s);
//! * [`HistoryMethod`]: `direct`, or `fast` with a [`Tolerance`] (the relative error of the
//!   sum-of-exponentials kernel on the tail, `1e−15 < tol < 0.1`);
//! * [`TimeSettings`]: step, duration (finite, > 0 s, [`check_duration`]), history and output
//!   decimation (1 to 1e9, [`check_every`]) of one run;
//! * [`AgreementTolerance`]: the agreement the cross-validation requires (`0 < tol < 1`).
//!
//! These are the only checks of these rules: the case's `[time]` table, the command plans
//! ([`crate::plan`]) and the cross-validation call them and keep their text
//! ([`SettingsError::rule`]) in their located messages.
//!
//! Whoever holds one of these values holds a valid one: the integrator and the histories do not
//! check them again. Every check returns a [`SettingsError`] that the case loader and the
//! command line turn into their located messages.

use std::fmt;

/// A value of the time-domain settings that is out of range. Its text is the rule
/// ([`SettingsError::rule`]) followed by the value (`, got …`).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SettingsError {
    /// The time step is not finite and > 0.
    #[error("{rule}, got {0}", rule = self.rule())]
    TimeStep(f64),
    /// The fast-history tolerance is outside `(1e−15, 0.1)`.
    #[error("{rule}, got {0}", rule = self.rule())]
    Tolerance(f64),
    /// The duration is not finite and > 0.
    #[error("{rule}, got {0}", rule = self.rule())]
    Duration(f64),
    /// The output decimation is outside `1..=1e9`.
    #[error("{rule}, got {0}", rule = self.rule())]
    Every(i64),
    /// The agreement tolerance of the cross-validation is outside `(0, 1)`.
    #[error("{rule}, got {0}", rule = self.rule())]
    Agreement(f64),
}

impl SettingsError {
    /// The rule that was broken, without the value.
    pub fn rule(&self) -> &'static str {
        match self {
            SettingsError::TimeStep(_) => "the time step must be finite and > 0 s",
            SettingsError::Tolerance(_) => {
                "the fast-history tolerance must satisfy 1e-15 < tolerance < 0.1"
            }
            SettingsError::Duration(_) => "the duration must be finite and > 0 s",
            SettingsError::Every(_) => {
                "every must be a whole number >= 1 (write every N-th step, N at most 1e9)"
            }
            SettingsError::Agreement(_) => "the agreement tolerance must satisfy 0 < tolerance < 1",
        }
    }
}

/// The largest output decimation `every` (write every N-th step).
pub const MAX_EVERY: u64 = 1_000_000_000;

/// A simulated duration (s), if it is finite and > 0: the one check of a duration.
pub fn check_duration(duration: f64) -> Result<f64, SettingsError> {
    if duration.is_finite() && duration > 0.0 {
        Ok(duration)
    } else {
        Err(SettingsError::Duration(duration))
    }
}

/// An output decimation, if it is `1..=`[`MAX_EVERY`]: the one check of `every`.
pub fn check_every(every: i64) -> Result<usize, SettingsError> {
    if (1..=MAX_EVERY as i64).contains(&every) {
        Ok(every as usize)
    } else {
        Err(SettingsError::Every(every))
    }
}

/// The agreement required of every channel by the cross-validation (`rheodyn validate`),
/// relative to its own amplitude: `0 < tol < 1`.
///
/// ```
/// use rheodyn::settings::AgreementTolerance;
/// assert_eq!(AgreementTolerance::new(1e-3).unwrap().get(), 1e-3);
/// assert!(AgreementTolerance::new(0.0).is_err());
/// assert!(AgreementTolerance::new(1.0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct AgreementTolerance(f64);

impl AgreementTolerance {
    /// A tolerance, if `0 < tol < 1`.
    pub fn new(tol: f64) -> Result<AgreementTolerance, SettingsError> {
        if tol.is_finite() && tol > 0.0 && tol < 1.0 {
            Ok(AgreementTolerance(tol))
        } else {
            Err(SettingsError::Agreement(tol))
        }
    }

    /// The tolerance.
    pub fn get(self) -> f64 {
        self.0
    }
}

/// The uniform time step `h` of a run (s): finite and > 0.
///
/// ```
/// use rheodyn::settings::TimeStep;
/// assert_eq!(TimeStep::new(1e-4).unwrap().get(), 1e-4);
/// assert!(TimeStep::new(0.0).is_err());
/// assert!(TimeStep::new(f64::NAN).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct TimeStep(f64);

impl TimeStep {
    /// A step of `h` seconds, if `h` is finite and > 0.
    pub fn new(h: f64) -> Result<TimeStep, SettingsError> {
        if h.is_finite() && h > 0.0 {
            Ok(TimeStep(h))
        } else {
            Err(SettingsError::TimeStep(h))
        }
    }

    /// The step in seconds.
    pub fn get(self) -> f64 {
        self.0
    }
}

impl fmt::Display for TimeStep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

/// Relative error of the fast history's sum of exponentials on the tail: `1e−15 < tol < 0.1`.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct Tolerance(f64);

impl Tolerance {
    /// The default, 1e−10.
    pub const DEFAULT: Tolerance = Tolerance(1e-10);

    /// A tolerance, if `1e−15 < tol < 0.1`.
    pub fn new(tol: f64) -> Result<Tolerance, SettingsError> {
        if tol.is_finite() && tol > 1e-15 && tol < 0.1 {
            Ok(Tolerance(tol))
        } else {
            Err(SettingsError::Tolerance(tol))
        }
    }

    /// The tolerance.
    pub fn get(self) -> f64 {
        self.0
    }
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance::DEFAULT
    }
}

/// Which history evaluation the integrator uses (SPEC §3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HistoryMethod {
    /// The full sum over all past steps: O(N) work per step, the reference.
    Direct,
    /// The exact local window plus a sum-of-exponentials tail with this relative tolerance.
    Fast(Tolerance),
}

impl HistoryMethod {
    /// `fast` with a tolerance, if it is valid.
    ///
    /// ```
    /// use rheodyn::settings::HistoryMethod;
    /// assert!(HistoryMethod::fast(1e-10).is_ok());
    /// assert!(HistoryMethod::fast(0.5).is_err());
    /// ```
    pub fn fast(tolerance: f64) -> Result<HistoryMethod, SettingsError> {
        Tolerance::new(tolerance).map(HistoryMethod::Fast)
    }

    /// The case-file name, `"direct"` or `"fast"`.
    pub fn name(&self) -> &'static str {
        match self {
            HistoryMethod::Direct => "direct",
            HistoryMethod::Fast(_) => "fast",
        }
    }

    /// The fast history's tolerance, `None` for direct.
    pub fn tolerance(&self) -> Option<f64> {
        match self {
            HistoryMethod::Direct => None,
            HistoryMethod::Fast(t) => Some(t.get()),
        }
    }
}

impl Default for HistoryMethod {
    fn default() -> Self {
        HistoryMethod::Fast(Tolerance::DEFAULT)
    }
}

/// The step scheme of a run (the case's `[time] scheme`, `simulate --scheme`).
///
/// * `newmark`: Newmark's average-acceleration rule with the product-trapezoidal memory
///   integral, order 2 — the reference ([`crate::time::Integrator`]).
/// * `extrapolated`: the same rule run in lockstep at `h`, `h/2`, `h/4` (more levels for
///   kernels with several fractional exponents) and combined by Richardson extrapolation over
///   the exponents of its error expansion, `h²`, `h^{2+α}` of every fractional term, so the
///   next term, `h⁴`, leads: order 4 on smooth solutions ([`crate::time::extrapolation`]
///   derives it and says where it stops holding).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scheme {
    /// Order 2, one level (the reference).
    #[default]
    Newmark,
    /// Richardson extrapolation of Newmark over `h, h/2, h/4, …`.
    Extrapolated,
}

impl Scheme {
    /// The case-file name, `"newmark"` or `"extrapolated"`.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Newmark => "newmark",
            Scheme::Extrapolated => "extrapolated",
        }
    }

    /// The scheme of a case-file name.
    pub fn from_name(name: &str) -> Option<Scheme> {
        match name {
            "newmark" => Some(Scheme::Newmark),
            "extrapolated" => Some(Scheme::Extrapolated),
            _ => None,
        }
    }

    /// Every valid name, for messages.
    pub const NAMES: [&'static str; 2] = ["newmark", "extrapolated"];
}

/// The settings of one time-domain run (the case's `[time]` table, SPEC §5), valid by
/// construction.
///
/// ```
/// use rheodyn::settings::{HistoryMethod, TimeSettings, TimeStep};
/// let s = TimeSettings::new(TimeStep::new(1e-4)?, 0.5, HistoryMethod::Direct, 10)?;
/// assert_eq!(s.steps(), 5000);
/// assert!(TimeSettings::new(TimeStep::new(1e-4)?, 0.0, HistoryMethod::Direct, 10).is_err());
/// assert!(TimeSettings::new(TimeStep::new(1e-4)?, 0.5, HistoryMethod::Direct, 0).is_err());
/// # Ok::<(), rheodyn::settings::SettingsError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeSettings {
    dt: TimeStep,
    duration: f64,
    history: HistoryMethod,
    every: usize,
    scheme: Scheme,
}

impl TimeSettings {
    /// Settings from a step, a duration (finite, > 0 s, [`check_duration`]), a history method
    /// and the output decimation `every` (1 to 1e9, [`check_every`]: every `every`-th step is
    /// written; the first, t = 0, always).
    pub fn new(
        dt: TimeStep,
        duration: f64,
        history: HistoryMethod,
        every: usize,
    ) -> Result<TimeSettings, SettingsError> {
        let duration = check_duration(duration)?;
        let every = check_every(i64::try_from(every).unwrap_or(i64::MAX))?;
        Ok(TimeSettings {
            dt,
            duration,
            history,
            every,
            scheme: Scheme::Newmark,
        })
    }

    /// The time step.
    pub fn dt(&self) -> TimeStep {
        self.dt
    }
    /// The simulated duration (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }
    /// The history evaluation.
    pub fn history(&self) -> HistoryMethod {
        self.history
    }
    /// The output decimation.
    pub fn every(&self) -> usize {
        self.every
    }
    /// The step scheme (default [`Scheme::Newmark`]).
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// Number of steps to reach the duration (rounded to the nearest whole step).
    pub fn steps(&self) -> usize {
        (self.duration / self.dt.get()).round() as usize
    }

    /// The same settings with another step.
    pub fn with_dt(self, dt: TimeStep) -> TimeSettings {
        TimeSettings { dt, ..self }
    }
    /// The same settings with another duration (finite, > 0 s).
    pub fn with_duration(self, duration: f64) -> Result<TimeSettings, SettingsError> {
        TimeSettings::new(self.dt, duration, self.history, self.every)
            .map(|s| s.with_scheme(self.scheme))
    }
    /// The same settings with another history method.
    pub fn with_history(self, history: HistoryMethod) -> TimeSettings {
        TimeSettings { history, ..self }
    }
    /// The same settings with another output decimation (1 to 1e9).
    pub fn with_every(self, every: usize) -> Result<TimeSettings, SettingsError> {
        TimeSettings::new(self.dt, self.duration, self.history, every)
            .map(|s| s.with_scheme(self.scheme))
    }
    /// The same settings with another step scheme.
    pub fn with_scheme(self, scheme: Scheme) -> TimeSettings {
        TimeSettings { scheme, ..self }
    }
}

impl Default for TimeSettings {
    /// dt 1e−4 s, 1 s, fast history at 1e−10, every 10th step.
    fn default() -> Self {
        TimeSettings {
            dt: TimeStep(1e-4),
            duration: 1.0,
            history: HistoryMethod::default(),
            every: 10,
            scheme: Scheme::Newmark,
        }
    }
}
