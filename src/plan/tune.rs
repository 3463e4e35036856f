//! The plan of `tune`: band, search range, quantity and channels of a minimax tuning (rules
//! in [`super`]).
//!
//! What a tuning found is stated against three references ([`TunePlan::findings`],
//! [`TuneFindings`]), every one the band maximum of the same objective (the judged channels,
//! quantity, load order and band as the optimum, [`band_maximum`]):
//! * **sensitivity**: the optimum with every absorber detuned together by `−x` and by `+x`
//!   for each `x` of [`SENSITIVITY_DETUNINGS`] (±1 %, ±2 %; [`detuned_pair`]), the worse
//!   side named, and how far it is above the bare machine ([`TuneFindings::above_bare_db`]);
//! * **the bare machine**: the case without its absorbers ([`Case::without_absorbers`]);
//! * **the case's own tuning**: the case as given (every absorber at its own `tuned_hz` or
//!   stiffness), with its reference tuning.
//!
//! The case's own tuning or the optimum is *worse than no absorbers* when its band maximum is
//! more than [`WORSE_DB`] above the bare machine's ([`TuneFindings::own_worse_than_bare_db`],
//! [`TuneFindings::optimum_worse_than_bare_db`]).

use std::borrow::Cow;

use super::{build, check_order, PlanError, PlanModel, PlanOption};
use crate::frequency::robust::{
    detuned_pair, robust_tune, unreachable_channels, without, RobustTuning,
};
use crate::frequency::tuning::{
    band_maximum, tune, BandMaximum, Objective, Quantity, TuneSettings, TuningResult,
};
use crate::frequency::vary::{tune_with_damping, DampedOptimum};
use crate::model::{one_of, Axis, Case, CaseError, Model};

/// `(LO, HI)` in Hz.
pub type Band = (f64, f64);

/// The options of a tuning.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneOptions {
    /// Rotor speed band `(LO, HI)` (Hz) over which the largest level is minimised (required:
    /// the default `(0, 0)` is refused).
    pub band_hz: Band,
    /// Range of the reference tuning (first absorber, first stage) searched (Hz); `None`: the
    /// reference tuning × `[0.9·LO, 1.1·HI]` / band centre.
    pub search_hz: Option<Band>,
    /// Load order (default 1).
    pub order: u32,
    /// The quantity judged: `displacement`, `velocity` or `acceleration` (default).
    pub quantity: String,
    /// Observed channels judged, comma-separated: `point.axis`, `point` (its vertical axis) or
    /// `*.axis`; `None`: the vertical axis of every observed point.
    pub channels: Option<String>,
    /// Also find the tuning minimising the worst band maximum over ± this relative common
    /// detuning of all absorbers ([`TunePlan::robust`]).
    pub mistune: Option<f64>,
    /// Also optimise a common damping ratio of every absorber stage ([`TunePlan::damping`]).
    pub vary_damping: bool,
}

impl Default for TuneOptions {
    fn default() -> Self {
        TuneOptions {
            band_hz: (0.0, 0.0),
            search_hz: None,
            order: 1,
            quantity: "acceleration".into(),
            channels: None,
            mistune: None,
            vary_damping: false,
        }
    }
}

/// The objective of a run: the chosen channels without those the tuning cannot reach.
#[derive(Debug, Clone)]
pub struct Judged {
    /// The tuning settings with that objective.
    pub settings: TuneSettings,
    /// Chosen channels the tuning cannot move (band maximum flat over the search).
    pub unreachable: Vec<(usize, usize)>,
    /// The others.
    pub reachable: Vec<(usize, usize)>,
}

/// What a tuning found.
#[derive(Debug, Clone)]
pub struct TuneOutcome {
    /// The objective judged.
    pub judged: Judged,
    /// The curve and optimum.
    pub result: TuningResult,
    /// Whether there is an optimum: not when every chosen channel is unreachable or the
    /// objective is flat over the search.
    pub has_optimum: bool,
}

/// The common relative detunings of every absorber at which the optimum is always reported
/// (±1 %, ±2 %; module docs).
pub const SENSITIVITY_DETUNINGS: [f64; 2] = [0.01, 0.02];

/// A band maximum more than this above the bare machine's is worse than no absorbers (dB):
/// half the 0.01 dB to which levels are printed.
pub const WORSE_DB: f64 = 0.005;

/// The optimum's band maximum with every absorber detuned together by `−detuning` and by
/// `+detuning`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Detuned {
    /// The relative common detuning (e.g. 0.02 for ±2 %).
    pub detuning: f64,
    /// The band maximum at the optimum × (1 − detuning) (dB).
    pub minus_db: f64,
    /// The band maximum at the optimum × (1 + detuning) (dB).
    pub plus_db: f64,
}

impl Detuned {
    /// The worse of the two sides (dB).
    pub fn worst_db(&self) -> f64 {
        self.minus_db.max(self.plus_db)
    }
    /// The worse side's signed detuning: `−detuning` or `+detuning` (`+` on a tie).
    pub fn worst_side(&self) -> f64 {
        if self.minus_db > self.plus_db {
            -self.detuning
        } else {
            self.detuning
        }
    }
}

/// The optimum against detuning, the bare machine and the case's own tuning (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct TuneFindings {
    /// The optimum's reference tuning (Hz).
    pub optimum_hz: f64,
    /// Its band maximum (dB).
    pub optimum_db: f64,
    /// At each of [`SENSITIVITY_DETUNINGS`], in that order.
    pub detuned: Vec<Detuned>,
    /// The band maximum of the case without absorbers.
    pub bare: BandMaximum,
    /// The case's own reference tuning (first absorber, first stage; Hz).
    pub own_hz: f64,
    /// The band maximum of the case as given.
    pub own: BandMaximum,
}

impl TuneFindings {
    /// The case's own band maximum minus the bare machine's (dB; > 0: worse than none).
    pub fn own_excess_db(&self) -> f64 {
        self.own.level_db - self.bare.level_db
    }
    /// The optimum's band maximum minus the bare machine's (dB).
    pub fn optimum_excess_db(&self) -> f64 {
        self.optimum_db - self.bare.level_db
    }
    /// How much a band maximum `level_db` of the same objective is above the bare machine's
    /// (dB), if by more than [`WORSE_DB`] (e.g. a [`Detuned::worst_db`]).
    pub fn above_bare_db(&self, level_db: f64) -> Option<f64> {
        Some(level_db - self.bare.level_db).filter(|&e| e > WORSE_DB)
    }
    /// How much the case's own tuning is worse than no absorbers (dB), if by more than
    /// [`WORSE_DB`].
    pub fn own_worse_than_bare_db(&self) -> Option<f64> {
        self.above_bare_db(self.own.level_db)
    }
    /// How much the optimum is worse than no absorbers (dB), if by more than [`WORSE_DB`].
    pub fn optimum_worse_than_bare_db(&self) -> Option<f64> {
        self.above_bare_db(self.optimum_db)
    }
}

/// A checked tuning.
#[derive(Debug, Clone)]
pub struct TunePlan<'a> {
    case: &'a Case,
    model: PlanModel<'a>,
    band: Band,
    search: Band,
    order: u32,
    quantity: Quantity,
    channels: Vec<(usize, usize)>,
    mistune: Option<f64>,
    vary_damping: bool,
}

/// The default search range: the reference tuning scaled by `[0.9·LO, 1.1·HI] / ((LO+HI)/2)`.
pub fn default_search(case: &Case, band: Band) -> Band {
    let mid = 0.5 * (band.0 + band.1);
    let r = case.reference_tuning_hz().unwrap_or(mid);
    (r * 0.9 * band.0 / mid, r * 1.1 * band.1 / mid)
}

/// The rule of a band or search range.
pub const RANGE_RULE: &str = "expected LO:HI in Hz with 0 < LO < HI, e.g. 48:51.25";

fn check_range(option: PlanOption, (lo, hi): Band) -> Result<Band, PlanError> {
    if lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo {
        Ok((lo, hi))
    } else {
        Err(PlanError::invalid(option, format!("{lo}:{hi}"), RANGE_RULE))
    }
}

/// The channels of `given` (module docs of [`super`]).
pub fn parse_channels(case: &Case, given: Option<&str>) -> Result<Vec<(usize, usize)>, PlanError> {
    let vertical = case.body.vertical.index();
    let Some(given) = given else {
        return Ok((0..case.observers.len()).map(|p| (p, vertical)).collect());
    };
    let names: Vec<&str> = case.observers.iter().map(|o| o.name.as_str()).collect();
    let mut out = Vec::new();
    for item in given.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (point, axis) = match item.rsplit_once('.') {
            Some((p, a)) => (p, Some(a)),
            None => (item, None),
        };
        let axis = match axis {
            None => vertical,
            Some(a) => Axis::from_name(a).map(|a| a.index()).ok_or_else(|| {
                PlanError::invalid(
                    PlanOption::Channel,
                    item,
                    format!("unknown axis \"{a}\": x, y or z"),
                )
            })?,
        };
        let points: Vec<usize> = if point == "*" {
            (0..names.len()).collect()
        } else {
            vec![names.iter().position(|n| *n == point).ok_or_else(|| {
                PlanError::invalid(
                    PlanOption::Channel,
                    item,
                    format!("no observed point \"{point}\": {}", one_of(point, &names)),
                )
            })?]
        };
        for p in points {
            if !out.contains(&(p, axis)) {
                out.push((p, axis));
            }
        }
    }
    if out.is_empty() {
        return Err(PlanError::invalid(
            PlanOption::Channel,
            given,
            format!(
                "no channel given; e.g. {}.{}",
                names.first().unwrap_or(&"point"),
                case.body.vertical.name()
            ),
        ));
    }
    Ok(out)
}

impl<'a> TunePlan<'a> {
    /// The plan of a tuning of `case` (its model built here).
    pub fn new(case: &'a Case, options: TuneOptions) -> Result<TunePlan<'a>, PlanError> {
        Self::check(&options)?;
        Self::finish(case, build(case)?, options)
    }

    /// [`TunePlan::new`] with the case's model already built.
    pub fn with_model(
        case: &'a Case,
        model: &'a Model,
        options: TuneOptions,
    ) -> Result<TunePlan<'a>, PlanError> {
        Self::check(&options)?;
        Self::finish(case, Cow::Borrowed(model), options)
    }

    fn check(o: &TuneOptions) -> Result<(), PlanError> {
        check_range(PlanOption::Band, o.band_hz)?;
        if let Some(s) = o.search_hz {
            check_range(PlanOption::Search, s)?;
        }
        Ok(())
    }

    fn finish(
        case: &'a Case,
        model: PlanModel<'a>,
        o: TuneOptions,
    ) -> Result<TunePlan<'a>, PlanError> {
        let band = o.band_hz;
        let search = o.search_hz.unwrap_or_else(|| default_search(case, band));
        if case.observers.is_empty() {
            return Err(PlanError::NoObserver {
                path: case.path.clone(),
            });
        }
        if case.absorbers.is_empty() {
            return Err(PlanError::NoAbsorber {
                path: case.path.clone(),
            });
        }
        check_order(case, o.order)?;
        let quantity = Quantity::from_name(&o.quantity).ok_or_else(|| {
            PlanError::invalid(
                PlanOption::Quantity,
                &o.quantity,
                "expected displacement, velocity or acceleration",
            )
        })?;
        let channels = parse_channels(case, o.channels.as_deref())?;
        if let Some(m) = o.mistune {
            if !(m.is_finite() && m > 0.0 && m < 0.5) {
                return Err(PlanError::invalid(
                    PlanOption::Mistune,
                    m,
                    "expected a relative detuning 0 < M < 0.5, e.g. 0.02 for ±2 %",
                ));
            }
        }
        Ok(TunePlan {
            case,
            model,
            band,
            search,
            order: o.order,
            quantity,
            channels,
            mistune: o.mistune,
            vary_damping: o.vary_damping,
        })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// The rotor speed band (Hz).
    pub fn band(&self) -> Band {
        self.band
    }
    /// The searched range of the reference tuning (Hz).
    pub fn search(&self) -> Band {
        self.search
    }
    /// The load order.
    pub fn order(&self) -> u32 {
        self.order
    }
    /// The quantity judged.
    pub fn quantity(&self) -> Quantity {
        self.quantity
    }
    /// The chosen channels `(observed point, axis)`.
    pub fn channels(&self) -> &[(usize, usize)] {
        &self.channels
    }
    /// The relative common detuning of the robust tuning, if asked for.
    pub fn mistune(&self) -> Option<f64> {
        self.mistune
    }

    /// The objective: channels the tuning cannot move are left out (they would make the
    /// optimum arbitrary).
    pub fn judged(&self) -> Judged {
        let mut settings = TuneSettings {
            objective: Objective {
                channels: Some(self.channels.clone()),
                quantity: self.quantity,
            },
            ..TuneSettings::default()
        };
        let k = f64::from(self.order);
        let unreachable = unreachable_channels(
            self.case,
            (self.band.0 * k, self.band.1 * k),
            self.search,
            self.order,
            &settings,
            9,
        );
        let reachable: Vec<(usize, usize)> = self
            .channels
            .iter()
            .copied()
            .filter(|c| !unreachable.contains(c))
            .collect();
        if !reachable.is_empty() {
            settings.objective = without(&settings.objective, &self.model, &unreachable);
        }
        Judged {
            settings,
            unreachable,
            reachable,
        }
    }

    /// The tuning and whether it has an optimum.
    pub fn solve(&self) -> Result<TuneOutcome, CaseError> {
        let judged = self.judged();
        let result = tune(
            self.case,
            self.band,
            self.search,
            self.order,
            &judged.settings,
        )?;
        let has_optimum = !(judged.reachable.is_empty() || result.is_flat());
        Ok(TuneOutcome {
            judged,
            result,
            has_optimum,
        })
    }

    /// The band maximum of the judged objective of `outcome` for another model of the case
    /// (same channels, quantity, order and band).
    fn band_maximum_of(&self, outcome: &TuneOutcome, model: &Model) -> BandMaximum {
        let k = f64::from(self.order);
        band_maximum(
            model,
            self.band.0 * k,
            self.band.1 * k,
            self.order,
            &outcome.judged.settings,
        )
    }

    /// What `outcome` found against detuning, the bare machine and the case's own tuning
    /// (module docs). Fails only if a detuned or the bare case does not assemble.
    pub fn findings(&self, outcome: &TuneOutcome) -> Result<TuneFindings, CaseError> {
        let opt = outcome.result.optimum_hz;
        for m in SENSITIVITY_DETUNINGS {
            Model::build(&self.case.retuned(opt * (1.0 - m)))?;
            Model::build(&self.case.retuned(opt * (1.0 + m)))?;
        }
        let bare_model = Model::build(&self.case.without_absorbers())?;
        let eval = |t: f64| {
            self.band_maximum_of(outcome, &Model::assemble(&self.case.retuned(t)))
                .level_db
        };
        let detuned = SENSITIVITY_DETUNINGS
            .iter()
            .map(|&m| {
                let (minus_db, plus_db) = detuned_pair(&eval, opt, m);
                Detuned {
                    detuning: m,
                    minus_db,
                    plus_db,
                }
            })
            .collect();
        Ok(TuneFindings {
            optimum_hz: opt,
            optimum_db: outcome.result.optimum.level_db,
            detuned,
            bare: self.band_maximum_of(outcome, &bare_model),
            own_hz: self.case.reference_tuning_hz().unwrap_or(f64::NAN),
            own: self.band_maximum_of(outcome, &self.model),
        })
    }

    /// The robust tuning about the optimum of `outcome`, when `mistune` was given.
    pub fn robust(&self, outcome: &TuneOutcome) -> Result<Option<RobustTuning>, CaseError> {
        self.mistune
            .map(|m| {
                robust_tune(
                    self.case,
                    self.band,
                    self.search,
                    self.order,
                    &outcome.judged.settings,
                    outcome.result.optimum_hz,
                    m,
                )
            })
            .transpose()
    }

    /// The tuning with a common damping ratio about the optimum of `outcome`, when
    /// `vary_damping` was asked for.
    pub fn damping(&self, outcome: &TuneOutcome) -> Result<Option<DampedOptimum>, CaseError> {
        if !self.vary_damping {
            return Ok(None);
        }
        tune_with_damping(
            self.case,
            self.band,
            self.search,
            self.order,
            &outcome.judged.settings,
            (outcome.result.optimum_hz, outcome.result.optimum.level_db),
        )
        .map(Some)
    }
}
