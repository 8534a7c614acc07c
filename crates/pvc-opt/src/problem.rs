//! The user's problem: a path, the constraints along it, and the boundary speeds.
//!
//! Built with a small builder: `Problem::new(path).with(model).with(limits)
//! .boundary_speeds(0.0, 0.0)`. Nothing is evaluated until [`crate::solve::solve`].

use std::sync::Arc;

use pvc_core::path::PathEval;

use crate::model_error::ModelError;
use crate::rows::{Constraint, GridRows};
use crate::solve::Discretisation;

/// A path, its constraints and boundary speeds `ṡ(s0)`, `ṡ(sf)` (1/s, rest by default).
#[derive(Clone)]
pub struct Problem {
    path: Arc<dyn PathEval + Send + Sync>,
    constraints: Vec<Arc<dyn Constraint>>,
    sd_start: f64,
    sd_end: f64,
    invalid: Option<(String, ModelError)>,
}

impl std::fmt::Debug for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<&str> = self.constraints.iter().map(|c| c.name()).collect();
        f.debug_struct("Problem")
            .field("dof", &self.path.dof())
            .field("s_range", &self.path.s_range())
            .field("constraints", &names)
            .field("sd_start", &self.sd_start)
            .field("sd_end", &self.sd_end)
            .finish()
    }
}

impl Problem {
    /// A problem on `path` with no constraint yet, from rest to rest.
    pub fn new(path: Arc<dyn PathEval + Send + Sync>) -> Self {
        Self { path, constraints: Vec::new(), sd_start: 0.0, sd_end: 0.0, invalid: None }
    }

    /// Adds a constraint (model or limit), checked by its [`Constraint::validate`]; an
    /// inconsistent one is reported by [`crate::solve::solve`] as `SolveError::Model`.
    pub fn with(self, c: impl Constraint + 'static) -> Self {
        self.with_shared(Arc::new(c))
    }

    /// Adds a shared constraint, checked like [`with`](Self::with).
    pub fn with_shared(mut self, c: Arc<dyn Constraint>) -> Self {
        if self.invalid.is_none() {
            if let Err(e) = c.validate() {
                self.invalid = Some((c.name().to_string(), e));
            }
        }
        self.constraints.push(c);
        self
    }

    /// Path speeds `ṡ` at the start and end in 1/s (`b_0 = sd_start²`, `b_N = sd_end²`).
    pub fn boundary_speeds(mut self, sd_start: f64, sd_end: f64) -> Self {
        self.sd_start = sd_start;
        self.sd_end = sd_end;
        self
    }

    /// The path.
    pub fn path(&self) -> &(dyn PathEval + Send + Sync) {
        &*self.path
    }

    /// The path, shared.
    pub fn path_arc(&self) -> Arc<dyn PathEval + Send + Sync> {
        self.path.clone()
    }

    /// The constraints in the order they were added.
    pub fn constraints(&self) -> &[Arc<dyn Constraint>] {
        &self.constraints
    }

    /// Boundary speeds `(ṡ_start, ṡ_end)` in 1/s.
    pub fn boundary(&self) -> (f64, f64) {
        (self.sd_start, self.sd_end)
    }

    /// The first model error found when constraints were added, with the constraint's name.
    pub fn model_error(&self) -> Option<&(String, ModelError)> {
        self.invalid.as_ref()
    }

    /// Rows of all constraints on the grid `s` (see [`crate::rows`] for the discretisation).
    /// Call after checking dimensions (`solve` does): a constraint for more joints than the
    /// path has sees NaN derivatives.
    pub fn grid_rows(&self, s: &[f64]) -> GridRows {
        GridRows::build(&*self.path, &self.constraint_refs(), s)
    }

    /// [`grid_rows`](Self::grid_rows) for the discretisation `d` (the second order's
    /// polytopes: [`crate::second_order`]).
    pub fn grid_rows_for(&self, s: &[f64], d: Discretisation) -> GridRows {
        match d {
            Discretisation::FirstOrder => self.grid_rows(s),
            Discretisation::SecondOrder => {
                crate::second_order::grid_rows(&*self.path, &self.constraint_refs(), s, None)
            }
        }
    }

    /// The constraints, borrowed.
    pub(crate) fn constraint_refs(&self) -> Vec<&dyn Constraint> {
        self.constraints.iter().map(|c| &**c).collect()
    }
}
