//! What an `.nl` file describes, as ocp-ad expressions.

use ocp_ad::Expr;

use super::header::NlHeader;

/// Minimise or maximise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObjectiveSense {
    /// `O i 0`.
    Minimize,
    /// `O i 1`.
    Maximize,
}

/// One objective: its sense and its full expression (nonlinear tree plus `G` linear part).
#[derive(Debug, Clone)]
pub struct NlObjective {
    /// Minimise or maximise.
    pub sense: ObjectiveSense,
    /// The objective function of the variables [`NlModel::x`].
    pub expr: Expr,
}

/// The problem of an `.nl` file:
///
/// ```text
/// min/max f_k(x)   s.t.   g_L <= g(x) <= g_U,   x_L <= x <= x_U
/// ```
///
/// with `x` as ocp-ad symbols (`x0`, `x1`, ... in the file's variable order), every objective
/// and constraint body as an expression (nonlinear tree plus linear part), and the defined
/// variables of `V` segments as shared sub-expressions of them.
#[derive(Debug, Clone)]
pub struct NlModel {
    /// The header counts and options.
    pub header: NlHeader,
    /// The variables, as symbols.
    pub x: Vec<Expr>,
    /// The objectives, in file order (AMPL's `objno` counts them from 1).
    pub objectives: Vec<NlObjective>,
    /// The constraint bodies `g_i(x)`.
    pub constraints: Vec<Expr>,
    /// The defined variables (`V` segments), as expressions of `x`.
    pub defined: Vec<Expr>,
    /// Variable lower bounds (`-inf` when absent).
    pub x_lower: Vec<f64>,
    /// Variable upper bounds (`+inf` when absent).
    pub x_upper: Vec<f64>,
    /// Constraint lower bounds.
    pub g_lower: Vec<f64>,
    /// Constraint upper bounds.
    pub g_upper: Vec<f64>,
    /// The starting point (`x` segment; 0 where not given, as AMPL does).
    pub x0: Vec<f64>,
    /// Initial multipliers (`d` segment; 0 where not given).
    pub lambda0: Vec<f64>,
    /// True when the file has a `d` segment.
    pub duals_given: bool,
}

impl NlModel {
    /// Number of variables.
    pub fn n(&self) -> usize {
        self.x.len()
    }

    /// Number of constraints.
    pub fn m(&self) -> usize {
        self.constraints.len()
    }

    /// The objective chosen by AMPL's `objno` (1-based; 0 means none: a feasibility problem),
    /// with its sense; `None` when `objno` exceeds the number of objectives.
    pub fn objective(&self, objno: usize) -> Option<(Expr, ObjectiveSense)> {
        if objno == 0 {
            return Some((Expr::constant(0.0), ObjectiveSense::Minimize));
        }
        self.objectives
            .get(objno - 1)
            .map(|o| (o.expr.clone(), o.sense))
    }

    /// The objective of `objno` in minimisation form (negated for `Maximize`).
    pub fn objective_to_minimize(&self, objno: usize) -> Option<Expr> {
        self.objective(objno).map(|(e, s)| match s {
            ObjectiveSense::Minimize => e,
            ObjectiveSense::Maximize => -e,
        })
    }

    /// AMPL's default objective number: 1 if there is an objective, else 0.
    pub fn default_objno(&self) -> usize {
        usize::from(!self.objectives.is_empty())
    }
}
