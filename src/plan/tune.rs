//! The plan of `tune`: band, search range, quantity and channels of a minimax tuning (rules
//! in [`super`]).

use std::borrow::Cow;

use super::{build, check_order, PlanError, PlanModel, PlanOption};
use crate::frequency::robust::{robust_tune, unreachable_channels, without, RobustTuning};
use crate::frequency::tuning::{tune, Objective, Quantity, TuneSettings, TuningResult};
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
