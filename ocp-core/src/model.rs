//! The validated problem ([`Model`]) that [`Ocp::build`](crate::Ocp::build) produces, and the
//! pieces it is made of.

use ocp_ad::{Expr, Function};

use crate::bounds::Bounds;
use crate::error::ModelError;
use crate::guess::Guess;

/// What a variable of the problem is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// A state `x(t)`, with dynamics.
    State,
    /// A control `u(t)`.
    Control,
    /// A static parameter `p`.
    Parameter,
    /// The time derivative `d/dt e(t)` of a path expression, made by [`Ocp::der`](crate::Ocp::der).
    Derivative,
    /// A known value, not a decision variable, that can change between solves
    /// ([`Ocp::fixed_parameter`](crate::Ocp::fixed_parameter)).
    FixedParameter,
}

/// One scalar variable of the problem.
#[derive(Debug, Clone)]
pub struct Variable {
    /// Its name (unique in the problem).
    pub name: String,
    /// The symbol standing for it in expressions.
    pub symbol: Expr,
    /// What it is.
    pub kind: Kind,
    /// Simple bounds, imposed at every knot.
    pub bounds: Bounds,
    /// Bounds on the value at `t0` (states, controls, derivatives).
    pub initial: Bounds,
    /// Bounds on the value at `tf` (states, controls, derivatives).
    pub final_: Bounds,
    /// Typical magnitude: the NLP works with `value / scale`.
    pub scale: f64,
    /// Initial guess, if given.
    pub guess: Option<Guess>,
}

/// A time derivative `d = d/dt e(x, u, p, t)` introduced by [`Ocp::der`](crate::Ocp::der).
///
/// Each transcription realises it its own way; they all introduce `w = e` at the knots as an
/// algebraic pseudo-state (`value`) and `d` as its derivative through a differentiation matrix.
#[derive(Debug, Clone)]
pub struct Derivative {
    /// The expression differentiated.
    pub of: Expr,
    /// Symbol of the pseudo-state `w = e` at the knots.
    pub value: Expr,
    /// Index of the derivative variable `d` in [`Model::derivatives`]' variables.
    pub variable: usize,
}

/// How the initial or final time is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Time {
    /// A fixed value.
    Fixed(f64),
    /// A decision variable with bounds and an initial guess.
    Free {
        /// Bounds (must be finite).
        bounds: Bounds,
        /// Initial guess.
        guess: f64,
    },
}

impl Time {
    /// The fixed value, or the guess of a free time.
    pub fn guess(&self) -> f64 {
        match *self {
            Time::Fixed(v) => v,
            Time::Free { guess, .. } => guess,
        }
    }

    /// True for a free time.
    pub fn is_free(&self) -> bool {
        matches!(self, Time::Free { .. })
    }
}

/// Where a constraint on a path expression holds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum At {
    /// On the whole interval `[t0, tf]`.
    Path,
    /// Only at `t0`.
    #[serde(alias = "start")]
    Initial,
    /// Only at `tf`.
    #[serde(alias = "end")]
    Final,
    /// Only at `t0 + s (tf - t0)`, the fraction `s` in `(0, 1)` of the horizon (a waypoint, an
    /// interior event).
    Point(f64),
}

/// A constraint `lo <= expr <= hi` on path expressions.
#[derive(Debug, Clone)]
pub struct PathConstraint {
    /// A name for reports.
    pub name: String,
    /// The expression in states, controls, parameters, derivatives, `t`, `t0`, `tf`.
    pub expr: Expr,
    /// Its bounds.
    pub bounds: Bounds,
    /// Where it holds.
    pub at: At,
}

/// A boundary constraint `lo <= expr <= hi` in endpoint values, `t0`, `tf` and parameters.
#[derive(Debug, Clone)]
pub struct BoundaryConstraint {
    /// A name for reports.
    pub name: String,
    /// The expression (in symbols from [`Ocp::initial_value`](crate::Ocp::initial_value),
    /// [`Ocp::final_value`](crate::Ocp::final_value), ...).
    pub expr: Expr,
    /// Its bounds.
    pub bounds: Bounds,
}

/// An endpoint symbol: the value of a grid variable at `t0` or `tf`.
#[derive(Debug, Clone)]
pub struct Endpoint {
    /// The symbol used in boundary expressions.
    pub symbol: Expr,
    /// Which variable (index into [`Model::grid`]).
    pub grid_index: usize,
    /// `false` for `t0`, `true` for `tf`.
    pub at_final: bool,
}

/// A known value in the problem's expressions: not a decision variable, and free to change
/// between solves of the same transcription.
#[derive(Debug, Clone)]
pub struct FixedParameter {
    /// Its name (unique in the problem).
    pub name: String,
    /// The symbol standing for it in expressions.
    pub symbol: Expr,
    /// Its value.
    pub value: f64,
}

/// A validated optimal control problem, ready for transcription.
#[derive(Debug, Clone)]
pub struct Model {
    /// The problem's name.
    pub name: String,
    /// States in declaration order.
    pub states: Vec<Variable>,
    /// Controls in declaration order.
    pub controls: Vec<Variable>,
    /// Static parameters (decision variables).
    pub parameters: Vec<Variable>,
    /// Fixed parameters (known values), in declaration order.
    pub fixed_parameters: Vec<FixedParameter>,
    /// Derivative variables (`d = d/dt e`), in order of creation.
    pub der_vars: Vec<Variable>,
    /// Their definitions (`derivatives[k]` defines `der_vars[k]`).
    pub derivatives: Vec<Derivative>,
    /// The time symbol.
    pub t: Expr,
    /// The initial time symbol.
    pub t0: Expr,
    /// The final time symbol.
    pub tf: Expr,
    /// How `t0` is given.
    pub t0_kind: Time,
    /// How `tf` is given.
    pub tf_kind: Time,
    /// The dynamics, one per state.
    pub dynamics: Vec<Expr>,
    /// Path constraints.
    pub path: Vec<PathConstraint>,
    /// Boundary constraints.
    pub boundary: Vec<BoundaryConstraint>,
    /// Endpoint symbols used in boundary expressions and the Mayer cost.
    pub endpoints: Vec<Endpoint>,
    /// The Mayer cost (0 if none).
    pub mayer: Expr,
    /// The Lagrange integrand (0 if none).
    pub lagrange: Expr,
}

impl Model {
    /// The variables defined on the time grid, in the order the transcription stores them at a
    /// knot: states, controls, derivative values.
    pub fn grid(&self) -> impl Iterator<Item = &Variable> {
        self.states
            .iter()
            .chain(&self.controls)
            .chain(&self.der_vars)
    }

    /// Number of grid variables.
    pub fn n_grid(&self) -> usize {
        self.states.len() + self.controls.len() + self.der_vars.len()
    }

    /// Symbols a path expression may use: grid variables, parameters, `t`, `t0`, `tf`, then the
    /// fixed parameters.
    pub fn path_symbols(&self) -> Vec<Expr> {
        let mut s: Vec<Expr> = self.grid().map(|v| v.symbol.clone()).collect();
        s.extend(self.parameters.iter().map(|v| v.symbol.clone()));
        s.extend([self.t.clone(), self.t0.clone(), self.tf.clone()]);
        s.extend(self.fixed_parameter_symbols());
        s
    }

    /// Symbols the dynamics may use: states, controls, parameters, `t`, `t0`, `tf`, then the
    /// fixed parameters (no derivative variables: they would make the system implicit).
    pub fn dynamics_symbols(&self) -> Vec<Expr> {
        let mut s: Vec<Expr> = self
            .states
            .iter()
            .chain(&self.controls)
            .chain(&self.parameters)
            .map(|v| v.symbol.clone())
            .collect();
        s.extend([self.t.clone(), self.t0.clone(), self.tf.clone()]);
        s.extend(self.fixed_parameter_symbols());
        s
    }

    /// Symbols an endpoint expression may use: endpoint values, parameters, `t0`, `tf`, then the
    /// fixed parameters.
    pub fn boundary_symbols(&self) -> Vec<Expr> {
        let mut s: Vec<Expr> = self.endpoints.iter().map(|e| e.symbol.clone()).collect();
        s.extend(self.parameters.iter().map(|v| v.symbol.clone()));
        s.extend([self.t0.clone(), self.tf.clone()]);
        s.extend(self.fixed_parameter_symbols());
        s
    }

    /// The fixed parameters' symbols, in declaration order.
    pub fn fixed_parameter_symbols(&self) -> impl Iterator<Item = Expr> + '_ {
        self.fixed_parameters.iter().map(|p| p.symbol.clone())
    }

    /// The fixed parameters' values, in declaration order (the inputs that follow the symbols of
    /// [`Model::path_symbols`], [`Model::dynamics_symbols`] and [`Model::boundary_symbols`]).
    pub fn fixed_parameter_values(&self) -> Vec<f64> {
        self.fixed_parameters.iter().map(|p| p.value).collect()
    }

    /// A fixed parameter by name.
    pub fn fixed_parameter(&self, name: &str) -> Option<&FixedParameter> {
        self.fixed_parameters.iter().find(|p| p.name == name)
    }

    /// A variable by name.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.grid().chain(&self.parameters).find(|v| v.name == name)
    }

    pub(crate) fn check_symbols(&self) -> Result<(), ModelError> {
        let check = |context: &str, inputs: &[Expr], outputs: &[Expr]| {
            if outputs.is_empty() {
                return Ok(());
            }
            Function::new(context, inputs, outputs)
                .map(|_| ())
                .map_err(|e| ModelError::UnknownSymbol {
                    context: context.to_string(),
                    detail: e.to_string(),
                })
        };
        check("dynamics", &self.dynamics_symbols(), &self.dynamics)?;
        let path_in = self.path_symbols();
        // All path constraints in one pass (they share sub-expressions such as kinematics);
        // one by one only to name the culprit.
        let all: Vec<Expr> = self.path.iter().map(|c| c.expr.clone()).collect();
        if check("path constraints", &path_in, &all).is_err() {
            for c in &self.path {
                check(
                    &format!("path constraint {}", c.name),
                    &path_in,
                    std::slice::from_ref(&c.expr),
                )?;
            }
        }
        for (k, d) in self.derivatives.iter().enumerate() {
            // A derivative may use earlier derivatives only.
            let earlier: Vec<Expr> = path_in
                .iter()
                .filter(|s| !self.der_vars[k..].iter().any(|v| v.symbol == **s))
                .cloned()
                .collect();
            check(
                &format!("der of {}", self.der_vars[k].name),
                &earlier,
                std::slice::from_ref(&d.of),
            )?;
        }
        check(
            "Lagrange cost",
            &path_in,
            std::slice::from_ref(&self.lagrange),
        )?;
        let bnd_in = self.boundary_symbols();
        for c in &self.boundary {
            self.check_endpoint_use(&format!("boundary constraint {}", c.name), &c.expr)?;
            check(
                &format!("boundary constraint {}", c.name),
                &bnd_in,
                std::slice::from_ref(&c.expr),
            )?;
        }
        self.check_endpoint_use("the Mayer cost", &self.mayer)?;
        check("Mayer cost", &bnd_in, std::slice::from_ref(&self.mayer))?;
        Ok(())
    }

    /// An endpoint expression (Mayer cost, boundary constraint) that uses a trajectory variable
    /// or `t` itself: the commonest modelling slip, reported with its fix.
    fn check_endpoint_use(&self, context: &str, expr: &Expr) -> Result<(), ModelError> {
        let used = Expr::free_symbols(std::slice::from_ref(expr));
        if let Some(v) = self.grid().find(|v| used.contains(&v.symbol)) {
            return Err(ModelError::TrajectoryInEndpointExpr {
                context: context.to_string(),
                variable: v.name.clone(),
            });
        }
        if used.contains(&self.t) {
            return Err(ModelError::TimeInEndpointExpr {
                context: context.to_string(),
            });
        }
        Ok(())
    }

    /// The initial guess of grid variable `v` at normalised time `tau` in `[0, 1]`
    /// (given guess, else linear between fixed endpoint values, else a value inside the bounds).
    pub fn guess_value(v: &Variable, tau: f64, t0: f64, tf: f64) -> f64 {
        let b = v.bounds;
        let g = match &v.guess {
            Some(g) => g.value(tau, t0 + (tf - t0) * tau),
            None => {
                let fix = |e: &Bounds| (e.lo == e.hi).then_some(e.lo);
                match (fix(&v.initial), fix(&v.final_)) {
                    (Some(a), Some(z)) => a + (z - a) * tau,
                    (Some(a), None) => a,
                    (None, Some(z)) => z,
                    (None, None) => b.intersect(&v.initial).typical(),
                }
            }
        };
        b.clamp(g)
    }
}
