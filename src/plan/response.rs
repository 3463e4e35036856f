//! The plan of `response`: the frequency grid and the load order (rules in [`super`]).

use std::borrow::Cow;

use super::{build, check_order, PlanError, PlanModel};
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
    check_order(case, o.order)?;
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
