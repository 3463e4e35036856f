//! The plan of `response`: the frequency grid and the load order (rules in [`super`]).

use std::borrow::Cow;

use super::{build, check_order, PlanError, PlanModel};
use crate::frequency::base_motion::{solve_base_motion, BaseInput, BaseMotionTable};
use crate::frequency::frf::{solve_frf, ForceInput, FrfTable};
use crate::frequency::{solve_response, ResponseTable};
use crate::model::{Case, Model, ResponseGrid};
use nalgebra::DVector;
use num_complex::Complex64;

/// The options of a response; `None` is the case's `[response]` value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResponseOptions {
    /// Lowest excitation frequency (Hz).
    pub from_hz: Option<f64>,
    /// Highest excitation frequency (Hz).
    pub to_hz: Option<f64>,
    /// Number of grid points (from..to inclusive).
    pub points: Option<usize>,
    /// Load order responded to (loads of other orders are left out); default 1.
    pub order: u32,
}

impl Default for ResponseOptions {
    fn default() -> Self {
        ResponseOptions {
            from_hz: None,
            to_hz: None,
            points: None,
            order: 1,
        }
    }
}

/// A checked response: its grid and order.
#[derive(Debug, Clone)]
pub struct ResponsePlan<'a> {
    model: PlanModel<'a>,
    grid: ResponseGrid,
    frequencies: Vec<f64>,
    order: u32,
}

fn grid_of(case: &Case, o: &ResponseOptions) -> Result<ResponseGrid, PlanError> {
    let grid = grid_alone(case, o)?;
    check_order(case, o.order)?;
    Ok(grid)
}

/// The grid of the options (the case's `[response]` where an option is `None`).
fn grid_alone(case: &Case, o: &ResponseOptions) -> Result<ResponseGrid, PlanError> {
    let g = case.response;
    let from_hz = o.from_hz.unwrap_or(g.from_hz);
    let to_hz = o.to_hz.unwrap_or(g.to_hz);
    let points = i64::try_from(o.points.unwrap_or(g.points)).unwrap_or(i64::MAX);
    let grid = ResponseGrid::new(from_hz, to_hz, points).map_err(|error| PlanError::Grid {
        from_hz,
        to_hz,
        points,
        error,
    })?;
    Ok(grid)
}

impl<'a> ResponsePlan<'a> {
    /// The plan of a response of `case` (its model built here).
    pub fn new(case: &Case, options: ResponseOptions) -> Result<ResponsePlan<'static>, PlanError> {
        let grid = grid_of(case, &options)?;
        Ok(ResponsePlan::finish(build(case)?, grid, options.order))
    }

    /// [`ResponsePlan::new`] with the case's model already built.
    pub fn with_model(
        case: &Case,
        model: &'a Model,
        options: ResponseOptions,
    ) -> Result<ResponsePlan<'a>, PlanError> {
        let grid = grid_of(case, &options)?;
        Ok(ResponsePlan::finish(
            Cow::Borrowed(model),
            grid,
            options.order,
        ))
    }

    fn finish(model: PlanModel<'a>, grid: ResponseGrid, order: u32) -> ResponsePlan<'a> {
        ResponsePlan {
            model,
            frequencies: grid.frequencies(),
            grid,
            order,
        }
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// The grid.
    pub fn grid(&self) -> ResponseGrid {
        self.grid
    }
    /// The excitation frequencies (Hz).
    pub fn frequencies(&self) -> &[f64] {
        &self.frequencies
    }
    /// The load order.
    pub fn order(&self) -> u32 {
        self.order
    }
    /// The response table over the grid.
    pub fn solve(&self) -> ResponseTable {
        self.solve_for(&self.model)
    }
    /// The response table over the grid and the complex coordinate amplitudes it is made of
    /// (`q[i]` at frequency `i`, time factor `e^{−iωt}`, SPEC §2): what the UFF export
    /// ([`crate::output::uff::response_spectra`]) writes.
    pub fn solve_with_amplitudes(&self) -> (ResponseTable, Vec<DVector<Complex64>>) {
        let q = solve_response(&self.model, &self.frequencies, self.order);
        let table = ResponseTable::new(&self.model, &self.frequencies, &q, self.order);
        (table, q)
    }
    /// The response table of another model of the same coordinates (e.g. the bare body of
    /// [`Case::without_absorbers`]) over the same grid and order.
    pub fn solve_for(&self, model: &Model) -> ResponseTable {
        let q = solve_response(model, &self.frequencies, self.order);
        ResponseTable::new(model, &self.frequencies, &q, self.order)
    }
}

/// A checked FRF (per unit force, [`crate::frequency::frf`]): its grid and input. An FRF
/// needs no load of the case (`order` of the options is not used).
#[derive(Debug, Clone)]
pub struct FrfPlan<'a> {
    model: &'a Model,
    frequencies: Vec<f64>,
    input: ForceInput,
}

impl<'a> FrfPlan<'a> {
    /// The plan of the FRFs of a unit force at `input` (`POINT:AXIS`, an observed point and
    /// x, y or z) over the grid of `options`.
    pub fn with_model(
        case: &Case,
        model: &'a Model,
        options: &ResponseOptions,
        input: &str,
    ) -> Result<FrfPlan<'a>, PlanError> {
        let grid = grid_alone(case, options)?;
        let input = ForceInput::parse(model, input).map_err(|e| PlanError::Invalid {
            option: super::PlanOption::Input,
            value: input.to_string(),
            rule: e.to_string(),
        })?;
        Ok(FrfPlan {
            model,
            frequencies: grid.frequencies(),
            input,
        })
    }

    /// The excitation frequencies (Hz).
    pub fn frequencies(&self) -> &[f64] {
        &self.frequencies
    }

    /// The input.
    pub fn input(&self) -> ForceInput {
        self.input
    }

    /// The FRF table over the grid.
    pub fn solve(&self) -> FrfTable {
        solve_frf(self.model, &self.frequencies, self.input)
    }
}

/// A checked response to a unit harmonic foundation motion ([`crate::frequency::base_motion`]):
/// its grid and foundation coordinate. It needs no load of the case.
#[derive(Debug, Clone)]
pub struct BaseMotionPlan<'a> {
    case: &'a Case,
    model: &'a Model,
    frequencies: Vec<f64>,
    input: BaseInput,
}

impl<'a> BaseMotionPlan<'a> {
    /// The plan of the responses to 1 m (or 1 rad) of foundation motion along `dof`
    /// (`x`, `y`, `z`, `rx`, `ry`, `rz`) over the grid of `options`.
    pub fn with_model(
        case: &'a Case,
        model: &'a Model,
        options: &ResponseOptions,
        dof: &str,
    ) -> Result<BaseMotionPlan<'a>, PlanError> {
        let grid = grid_alone(case, options)?;
        let input = BaseInput::parse(dof).map_err(|e| PlanError::Invalid {
            option: super::PlanOption::Base,
            value: dof.to_string(),
            rule: e.to_string(),
        })?;
        Ok(BaseMotionPlan {
            case,
            model,
            frequencies: grid.frequencies(),
            input,
        })
    }

    /// The excitation frequencies (Hz).
    pub fn frequencies(&self) -> &[f64] {
        &self.frequencies
    }

    /// The input.
    pub fn input(&self) -> BaseInput {
        self.input
    }

    /// The table over the grid.
    pub fn solve(&self) -> BaseMotionTable {
        solve_base_motion(self.case, self.model, &self.frequencies, self.input)
    }
}
