//! The plan of `modes`: nothing to choose; the case assembles.

use std::borrow::Cow;

use super::{build, PlanError, PlanModel};
use crate::frequency::{complex_modes, ComplexMode, ModeSettings, ModesError};
use crate::model::{Case, Model};

/// The options of `modes` (none yet).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ModesOptions {}

/// The complex natural frequencies of a case, ready to solve.
#[derive(Debug, Clone)]
pub struct ModesPlan<'a> {
    model: PlanModel<'a>,
}

impl<'a> ModesPlan<'a> {
    /// The plan of `case` (its model built here).
    pub fn new(case: &Case, _options: ModesOptions) -> Result<ModesPlan<'static>, PlanError> {
        Ok(ModesPlan {
            model: build(case)?,
        })
    }
    /// [`ModesPlan::new`] with the case's model already built.
    pub fn with_model(model: &'a Model, _options: ModesOptions) -> ModesPlan<'a> {
        ModesPlan {
            model: Cow::Borrowed(model),
        }
    }
    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// Every complex natural frequency ([`complex_modes`] with the default settings).
    pub fn solve(&self) -> Result<Vec<ComplexMode>, ModesError> {
        complex_modes(&self.model, &ModeSettings::default())
    }
}
