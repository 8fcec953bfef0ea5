//! From an [`NlModel`] to a solvable [`SymbolicNlp`], and from a [`Solution`] back to AMPL's
//! terms (the objective in its own sense, duals in AMPL's sign convention).

use crate::result::Solution;
use crate::symbolic::SymbolicNlp;

use super::error::NlError;
use super::model::{NlModel, ObjectiveSense};

impl NlModel {
    /// The NLP `min ±f_objno(x) s.t. g_L <= g(x) <= g_U, x_L <= x <= x_U` from the file's
    /// starting point, with derivatives compiled by ocp-ad. `objno` counts from 1 as in AMPL
    /// (0: no objective, a feasibility problem); a maximisation is solved as the minimisation
    /// of `-f`.
    pub fn to_nlp(&self, objno: usize) -> Result<SymbolicNlp, NlError> {
        let f = self
            .objective_to_minimize(objno)
            .ok_or_else(|| NlError::Model {
                message: format!(
                    "objno={objno}, but the file has {} objectives",
                    self.objectives.len()
                ),
            })?;
        let err = |e: crate::symbolic::SymbolicNlpError| NlError::Model {
            message: e.to_string(),
        };
        SymbolicNlp::new(&self.x, &f, &self.constraints)
            .map_err(err)?
            .with_bounds(&self.x_lower, &self.x_upper)
            .map_err(err)?
            .with_constraint_bounds(&self.g_lower, &self.g_upper)
            .map_err(err)?
            .with_start(&self.x0)
            .map_err(err)
    }

    /// The sense of objective `objno` (minimise for `objno = 0`).
    pub fn sense(&self, objno: usize) -> ObjectiveSense {
        self.objective(objno)
            .map_or(ObjectiveSense::Minimize, |(_, s)| s)
    }

    /// The objective value of `sol` in the model's own sense (undoing the negation of a
    /// maximisation).
    pub fn ampl_objective(&self, objno: usize, sol: &Solution) -> f64 {
        match self.sense(objno) {
            ObjectiveSense::Minimize => sol.objective,
            ObjectiveSense::Maximize => -sol.objective,
        }
    }

    /// The constraint duals of `sol` in AMPL's convention, `∇f = Σ y_i ∇g_i + (bound terms)`
    /// for the model's own objective. The solver minimises `±f + λ'g`, so `y = -λ` for a
    /// minimisation and `y = λ` for a maximisation.
    pub fn ampl_duals(&self, objno: usize, sol: &Solution) -> Vec<f64> {
        let s = match self.sense(objno) {
            ObjectiveSense::Minimize => -1.0,
            ObjectiveSense::Maximize => 1.0,
        };
        sol.lambda.iter().map(|l| s * l).collect()
    }
}
