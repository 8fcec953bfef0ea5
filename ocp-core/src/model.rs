//! The builder ([`Ocp`]) and the validated problem it produces ([`Model`]).

use std::borrow::Borrow;
use std::collections::HashMap;

use ocp_ad::{Expr, Function};

use crate::bounds::{Bounds, IntoBounds};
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
    /// The time derivative `d/dt e(t)` of a path expression, made by [`Ocp::der`].
    Derivative,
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

/// A time derivative `d = d/dt e(x, u, p, t)` introduced by [`Ocp::der`].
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

/// Where a path constraint holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum At {
    /// On the whole interval `[t0, tf]`.
    Path,
    /// Only at `t0`.
    Start,
    /// Only at `tf`.
    End,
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
    /// The expression (in symbols from [`Ocp::initial_value`], [`Ocp::final_value`], ...).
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

/// The builder of an optimal control problem
///
/// ```text
/// min  phi(x(t0), x(tf), t0, tf, p) + int_t0^tf L(x, u, p, t) dt
/// s.t. x' = f(x, u, p, t),  c_lo <= c(x, u, p, t) <= c_hi,  b_lo <= b(x(t0), x(tf), t0, tf, p) <= b_hi
/// ```
///
/// Builder methods never fail on the spot: mistakes are recorded and [`Ocp::build`] returns the
/// first of them as a typed [`ModelError`].
#[derive(Debug, Clone)]
pub struct Ocp {
    name: String,
    vars: Vec<Variable>,
    by_symbol: HashMap<Expr, usize>,
    derivatives: Vec<Derivative>,
    t: Expr,
    t0: Expr,
    tf: Expr,
    t0_kind: Time,
    tf_kind: Option<Time>,
    dynamics: Option<Vec<Expr>>,
    path: Vec<PathConstraint>,
    boundary: Vec<BoundaryConstraint>,
    endpoints: Vec<(Expr, usize, bool)>,
    mayer: Expr,
    lagrange: Expr,
    errors: Vec<ModelError>,
}

impl Ocp {
    /// An empty problem with `t0 = 0` fixed and no final time yet.
    pub fn new(name: &str) -> Self {
        Ocp {
            name: name.to_string(),
            vars: Vec::new(),
            by_symbol: HashMap::new(),
            derivatives: Vec::new(),
            t: Expr::symbol("t"),
            t0: Expr::symbol("t0"),
            tf: Expr::symbol("tf"),
            t0_kind: Time::Fixed(0.0),
            tf_kind: None,
            dynamics: None,
            path: Vec::new(),
            boundary: Vec::new(),
            endpoints: Vec::new(),
            mayer: Expr::constant(0.0),
            lagrange: Expr::constant(0.0),
            errors: Vec::new(),
        }
    }

    /// The problem's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    fn add_var(&mut self, name: &str, kind: Kind) -> Expr {
        if self.vars.iter().any(|v| v.name == name) || ["t", "t0", "tf"].contains(&name) {
            self.errors
                .push(ModelError::DuplicateName(name.to_string()));
        }
        let symbol = Expr::symbol(name);
        self.by_symbol.insert(symbol.clone(), self.vars.len());
        self.vars.push(Variable {
            name: name.to_string(),
            symbol: symbol.clone(),
            kind,
            bounds: Bounds::FREE,
            initial: Bounds::FREE,
            final_: Bounds::FREE,
            scale: 1.0,
            guess: None,
        });
        symbol
    }

    /// A new state.
    pub fn state(&mut self, name: &str) -> Expr {
        self.add_var(name, Kind::State)
    }

    /// New states, e.g. `let [x, v] = ocp.states(["x", "v"]);`.
    pub fn states<const N: usize>(&mut self, names: [&str; N]) -> [Expr; N] {
        names.map(|n| self.state(n))
    }

    /// A new control.
    pub fn control(&mut self, name: &str) -> Expr {
        self.add_var(name, Kind::Control)
    }

    /// New controls.
    pub fn controls<const N: usize>(&mut self, names: [&str; N]) -> [Expr; N] {
        names.map(|n| self.control(n))
    }

    /// A new static parameter (one value for the whole trajectory).
    pub fn parameter(&mut self, name: &str) -> Expr {
        self.add_var(name, Kind::Parameter)
    }

    /// The time `t` for path expressions.
    pub fn time(&self) -> Expr {
        self.t.clone()
    }

    /// The initial time symbol (fixed at 0 unless set otherwise).
    pub fn initial_time(&self) -> Expr {
        self.t0.clone()
    }

    /// The final time symbol.
    pub fn final_time(&self) -> Expr {
        self.tf.clone()
    }

    /// Fixes the initial time.
    pub fn fixed_initial_time(&mut self, t0: f64) -> Expr {
        self.t0_kind = Time::Fixed(t0);
        self.t0.clone()
    }

    /// Makes the initial time a decision variable with bounds and a guess.
    pub fn free_initial_time(&mut self, bounds: impl IntoBounds, guess: f64) -> Expr {
        self.t0_kind = Time::Free {
            bounds: bounds.into_bounds(),
            guess,
        };
        self.t0.clone()
    }

    /// Fixes the final time.
    pub fn fixed_final_time(&mut self, tf: f64) -> Expr {
        self.tf_kind = Some(Time::Fixed(tf));
        self.tf.clone()
    }

    /// Makes the final time a decision variable with (finite) bounds and a guess.
    pub fn free_final_time(&mut self, bounds: impl IntoBounds, guess: f64) -> Expr {
        self.tf_kind = Some(Time::Free {
            bounds: bounds.into_bounds(),
            guess,
        });
        self.tf.clone()
    }

    /// Sets the dynamics `x' = f(x, u, p, t)`, one expression per state in declaration order.
    pub fn dynamics<I>(&mut self, f: I)
    where
        I: IntoIterator,
        I::Item: Borrow<Expr>,
    {
        self.dynamics = Some(f.into_iter().map(|e| e.borrow().clone()).collect());
    }

    fn var_of(&mut self, e: &Expr, context: &str) -> Option<usize> {
        match self.by_symbol.get(e) {
            Some(&i) => Some(i),
            None => {
                self.errors.push(ModelError::NotAVariable {
                    context: context.to_string(),
                    expr: e.to_string(),
                });
                None
            }
        }
    }

    /// Bounds on a variable (state, control, parameter or derivative), at every knot.
    pub fn bounds(&mut self, var: &Expr, bounds: impl IntoBounds) {
        if let Some(i) = self.var_of(var, "bounds") {
            self.vars[i].bounds = bounds.into_bounds();
        }
    }

    fn endpoint_values<I, E, B>(&mut self, values: I, at_final: bool)
    where
        I: IntoIterator<Item = (E, B)>,
        E: Borrow<Expr>,
        B: IntoBounds,
    {
        let context = if at_final { "final" } else { "initial" };
        for (e, b) in values {
            if let Some(i) = self.var_of(e.borrow(), context) {
                if self.vars[i].kind == Kind::Parameter {
                    self.errors.push(ModelError::NotAVariable {
                        context: format!("{context} (parameters have no endpoints)"),
                        expr: self.vars[i].name.clone(),
                    });
                    continue;
                }
                let b = b.into_bounds();
                if at_final {
                    self.vars[i].final_ = b;
                } else {
                    self.vars[i].initial = b;
                }
            }
        }
    }

    /// Values (or bounds) at `t0`: `ocp.initial([(&x, 0.0), (&v, 0.0)])`.
    pub fn initial<I, E, B>(&mut self, values: I)
    where
        I: IntoIterator<Item = (E, B)>,
        E: Borrow<Expr>,
        B: IntoBounds,
    {
        self.endpoint_values(values, false)
    }

    /// Values (or bounds) at `tf`: `ocp.final_([(&x, 1.0), (&v, 0.0)])`.
    pub fn final_<I, E, B>(&mut self, values: I)
    where
        I: IntoIterator<Item = (E, B)>,
        E: Borrow<Expr>,
        B: IntoBounds,
    {
        self.endpoint_values(values, true)
    }

    /// A path constraint `lo <= expr <= hi` on the whole interval.
    pub fn path(&mut self, expr: &Expr, bounds: impl IntoBounds) {
        self.path_constraint(expr, bounds, At::Path);
    }

    /// A constraint on a path expression at `t0` only (e.g. `der(torque) = 0` at the start).
    pub fn path_at_start(&mut self, expr: &Expr, bounds: impl IntoBounds) {
        self.path_constraint(expr, bounds, At::Start);
    }

    /// A constraint on a path expression at `tf` only.
    pub fn path_at_end(&mut self, expr: &Expr, bounds: impl IntoBounds) {
        self.path_constraint(expr, bounds, At::End);
    }

    /// A path constraint with an explicit place.
    pub fn path_constraint(&mut self, expr: &Expr, bounds: impl IntoBounds, at: At) {
        let name = format!("c{}", self.path.len());
        self.path.push(PathConstraint {
            name,
            expr: expr.clone(),
            bounds: bounds.into_bounds(),
            at,
        });
    }

    /// Renames the last path constraint (for reports).
    pub fn name_last_path(&mut self, name: &str) {
        if let Some(c) = self.path.last_mut() {
            c.name = name.to_string();
        }
    }

    /// A boundary constraint in endpoint values ([`Ocp::initial_value`], [`Ocp::final_value`]),
    /// `t0`, `tf` and parameters.
    pub fn boundary(&mut self, expr: &Expr, bounds: impl IntoBounds) {
        let name = format!("b{}", self.boundary.len());
        self.boundary.push(BoundaryConstraint {
            name,
            expr: expr.clone(),
            bounds: bounds.into_bounds(),
        });
    }

    fn endpoint(&mut self, var: &Expr, at_final: bool) -> Expr {
        let context = if at_final {
            "final_value"
        } else {
            "initial_value"
        };
        let Some(i) = self.var_of(var, context) else {
            return Expr::constant(f64::NAN);
        };
        if self.vars[i].kind == Kind::Parameter {
            return var.clone();
        }
        if let Some((s, _, _)) = self
            .endpoints
            .iter()
            .find(|(_, j, f)| *j == i && *f == at_final)
        {
            return s.clone();
        }
        let name = format!(
            "{}({})",
            if at_final { "final" } else { "initial" },
            self.vars[i].name
        );
        let s = Expr::symbol(&name);
        self.endpoints.push((s.clone(), i, at_final));
        s
    }

    /// The value of a state, control or derivative at `t0`, for boundary expressions and the
    /// Mayer cost.
    pub fn initial_value(&mut self, var: &Expr) -> Expr {
        self.endpoint(var, false)
    }

    /// The value of a state, control or derivative at `tf`.
    pub fn final_value(&mut self, var: &Expr) -> Expr {
        self.endpoint(var, true)
    }

    /// The time derivative `d/dt expr` of a path expression (in states, controls, parameters,
    /// earlier derivatives and `t`): a new path symbol that can be bounded, used in path
    /// constraints and costs, and fixed at the ends with [`Ocp::initial`] / [`Ocp::final_`].
    pub fn der(&mut self, expr: &Expr) -> Expr {
        if let Some(d) = self.derivatives.iter().find(|d| d.of == *expr) {
            return self.vars[d.variable].symbol.clone();
        }
        let k = self.derivatives.len();
        let name = if expr.is_symbol() {
            format!("der_{}", expr.name().unwrap_or_default())
        } else {
            format!("der{k}")
        };
        let name = if self.vars.iter().any(|v| v.name == name) {
            format!("der{k}")
        } else {
            name
        };
        let d = self.add_var(&name, Kind::Derivative);
        let variable = self.vars.len() - 1;
        self.derivatives.push(Derivative {
            of: expr.clone(),
            value: Expr::symbol(&format!("w_{name}")),
            variable,
        });
        d
    }

    /// Adds a Mayer (endpoint) term to the cost, in endpoint values, `t0`, `tf` and parameters.
    pub fn minimize(&mut self, phi: Expr) {
        self.mayer = &self.mayer + &phi;
    }

    /// Adds a Lagrange term `int_t0^tf L dt` to the cost, `L` a path expression.
    pub fn minimize_integral(&mut self, l: Expr) {
        self.lagrange = &self.lagrange + &l;
    }

    /// Sets the initial guess of a variable.
    pub fn guess(&mut self, var: &Expr, guess: Guess) {
        if let Some(i) = self.var_of(var, "guess") {
            self.vars[i].guess = Some(guess);
        }
    }

    /// Sets the typical magnitude of a variable (the NLP works with `value / scale`).
    pub fn scale(&mut self, var: &Expr, scale: f64) {
        if let Some(i) = self.var_of(var, "scale") {
            self.vars[i].scale = scale;
        }
    }

    /// Validates the problem and returns its indexed form.
    pub fn build(&self) -> Result<Model, ModelError> {
        if let Some(e) = self.errors.first() {
            return Err(e.clone());
        }
        let tf_kind = self.tf_kind.ok_or(ModelError::NoFinalTime)?;
        for (which, kind) in [("t0", self.t0_kind), ("tf", tf_kind)] {
            match kind {
                Time::Fixed(v) if !v.is_finite() => {
                    return Err(ModelError::NotFinite {
                        what: format!("fixed {which}"),
                    })
                }
                Time::Free { bounds, guess } => {
                    check_bounds(which, &bounds)?;
                    if !bounds.is_finite() {
                        return Err(ModelError::FreeTimeUnbounded {
                            which: which.to_string(),
                        });
                    }
                    if !guess.is_finite() {
                        return Err(ModelError::NotFinite {
                            what: format!("guess of {which}"),
                        });
                    }
                }
                _ => {}
            }
        }
        let t0_max = match self.t0_kind {
            Time::Fixed(v) => v,
            Time::Free { bounds, .. } => bounds.hi,
        };
        let tf_min = match tf_kind {
            Time::Fixed(v) => v,
            Time::Free { bounds, .. } => bounds.lo,
        };
        if tf_min <= t0_max {
            return Err(ModelError::TimeOrder { t0_max, tf_min });
        }
        for v in &self.vars {
            check_bounds(&v.name, &v.bounds)?;
            check_bounds(&format!("initial value of {}", v.name), &v.initial)?;
            check_bounds(&format!("final value of {}", v.name), &v.final_)?;
            if !(v.scale.is_finite() && v.scale > 0.0) {
                return Err(ModelError::NotFinite {
                    what: format!("scale of {} (must be positive and finite)", v.name),
                });
            }
            if let Some(g) = &v.guess {
                g.validate().map_err(|reason| ModelError::InvalidGuess {
                    variable: v.name.clone(),
                    reason,
                })?;
            }
        }
        let n_states = self.vars.iter().filter(|v| v.kind == Kind::State).count();
        let dynamics = self.dynamics.clone().ok_or(ModelError::NoDynamics)?;
        if dynamics.len() != n_states {
            return Err(ModelError::DynamicsLength {
                expected: n_states,
                got: dynamics.len(),
            });
        }
        for c in &self.path {
            check_bounds(&format!("path constraint {}", c.name), &c.bounds)?;
        }
        for c in &self.boundary {
            check_bounds(&format!("boundary constraint {}", c.name), &c.bounds)?;
        }

        let of = |k: Kind| -> Vec<Variable> {
            self.vars.iter().filter(|v| v.kind == k).cloned().collect()
        };
        let states = of(Kind::State);
        let controls = of(Kind::Control);
        let parameters = of(Kind::Parameter);
        let der_vars = of(Kind::Derivative);
        // Derivative k is the k-th derivative variable (they are created together).
        let derivatives: Vec<Derivative> = self
            .derivatives
            .iter()
            .enumerate()
            .map(|(k, d)| Derivative {
                of: d.of.clone(),
                value: d.value.clone(),
                variable: k,
            })
            .collect();

        // Grid variables: states, derivative pseudo-states, controls, derivative values.
        let mut grid_names = Vec::new();
        grid_names.extend(states.iter().map(|v| v.symbol.clone()));
        grid_names.extend(controls.iter().map(|v| v.symbol.clone()));
        grid_names.extend(der_vars.iter().map(|v| v.symbol.clone()));
        let grid_of = |i: usize| -> Option<usize> {
            let s = &self.vars[i].symbol;
            grid_names.iter().position(|g| g == s)
        };

        let endpoints: Vec<Endpoint> = self
            .endpoints
            .iter()
            .filter_map(|(s, i, f)| {
                grid_of(*i).map(|g| Endpoint {
                    symbol: s.clone(),
                    grid_index: g,
                    at_final: *f,
                })
            })
            .collect();

        let model = Model {
            name: self.name.clone(),
            states,
            controls,
            parameters,
            der_vars,
            derivatives,
            t: self.t.clone(),
            t0: self.t0.clone(),
            tf: self.tf.clone(),
            t0_kind: self.t0_kind,
            tf_kind,
            dynamics,
            path: self.path.clone(),
            boundary: self.boundary.clone(),
            endpoints,
            mayer: self.mayer.clone(),
            lagrange: self.lagrange.clone(),
        };
        model.check_symbols()?;
        Ok(model)
    }
}

fn check_bounds(what: &str, b: &Bounds) -> Result<(), ModelError> {
    if b.lo.is_nan() || b.hi.is_nan() {
        return Err(ModelError::NotFinite {
            what: format!("bounds of {what} (NaN)"),
        });
    }
    if b.lo > b.hi {
        return Err(ModelError::EmptyBounds {
            what: what.to_string(),
            lo: b.lo,
            hi: b.hi,
        });
    }
    if b.lo == f64::INFINITY || b.hi == f64::NEG_INFINITY {
        return Err(ModelError::EmptyBounds {
            what: what.to_string(),
            lo: b.lo,
            hi: b.hi,
        });
    }
    Ok(())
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
    /// Static parameters.
    pub parameters: Vec<Variable>,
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

    /// Symbols a path expression may use: grid variables, parameters, `t`, `t0`, `tf`.
    pub fn path_symbols(&self) -> Vec<Expr> {
        let mut s: Vec<Expr> = self.grid().map(|v| v.symbol.clone()).collect();
        s.extend(self.parameters.iter().map(|v| v.symbol.clone()));
        s.extend([self.t.clone(), self.t0.clone(), self.tf.clone()]);
        s
    }

    /// Symbols an endpoint expression may use: endpoint values, parameters, `t0`, `tf`.
    pub fn boundary_symbols(&self) -> Vec<Expr> {
        let mut s: Vec<Expr> = self.endpoints.iter().map(|e| e.symbol.clone()).collect();
        s.extend(self.parameters.iter().map(|v| v.symbol.clone()));
        s.extend([self.t0.clone(), self.tf.clone()]);
        s
    }

    /// A variable by name.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.grid().chain(&self.parameters).find(|v| v.name == name)
    }

    fn check_symbols(&self) -> Result<(), ModelError> {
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
        // Dynamics: no derivative variables (they would make the system implicit).
        let mut dyn_in: Vec<Expr> = self
            .states
            .iter()
            .chain(&self.controls)
            .chain(&self.parameters)
            .map(|v| v.symbol.clone())
            .collect();
        dyn_in.extend([self.t.clone(), self.t0.clone(), self.tf.clone()]);
        check("dynamics", &dyn_in, &self.dynamics)?;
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
            check(
                &format!("boundary constraint {}", c.name),
                &bnd_in,
                std::slice::from_ref(&c.expr),
            )?;
        }
        check("Mayer cost", &bnd_in, std::slice::from_ref(&self.mayer))?;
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
