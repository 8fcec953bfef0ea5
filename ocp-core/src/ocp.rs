//! The builder of an optimal control problem ([`Ocp`]); [`Ocp::build`] validates it into a
//! [`Model`].

use std::borrow::Borrow;
use std::collections::HashMap;

use ocp_ad::Expr;

use crate::bounds::{Bounds, IntoBounds};
use crate::error::ModelError;
use crate::guess::Guess;
use crate::model::{
    At, BoundaryConstraint, Derivative, Endpoint, FixedParameter, Kind, Model, PathConstraint,
    Time, Variable,
};

/// The builder of an optimal control problem
///
/// ```text
/// min  phi(x(t0), x(tf), t0, tf, p) + int_t0^tf L(x, u, p, t) dt
/// s.t. x' = f(x, u, p, t),  c_lo <= c(x, u, p, t) <= c_hi,  b_lo <= b(x(t0), x(tf), t0, tf, p) <= b_hi
/// ```
///
/// Builder methods never fail on the spot: mistakes are recorded and [`Ocp::build`] returns the
/// first of them as a typed [`ModelError`].
///
/// ```
/// use ocp_core::Ocp;
/// let mut ocp = Ocp::new("double_integrator");
/// let [x, v] = ocp.states(["x", "v"]);
/// let u = ocp.control("u");
/// let tf = ocp.free_final_time(0.1..=10.0, 2.0);
/// ocp.ode(&x, v.clone());
/// ocp.ode(&v, u.clone());
/// ocp.bounds(&u, -1..=1);
/// ocp.initial([(&x, 0.0), (&v, 0.0)]);
/// ocp.final_([(&x, 1.0), (&v, 0.0)]);
/// ocp.point(0.5, &x, 0.5).named("halfway");
/// ocp.minimize(tf);
/// let model = ocp.build().unwrap();
/// assert_eq!(model.path[0].name, "halfway");
/// ```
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
    /// Equations given one by one with [`Ocp::ode`]: (variable index, right-hand side).
    odes: Vec<(usize, Expr)>,
    /// Values of the fixed parameters: (variable index, value).
    fixed: Vec<(usize, f64)>,
    path: Vec<PathConstraint>,
    boundary: Vec<BoundaryConstraint>,
    endpoints: Vec<(Expr, usize, bool)>,
    mayer: Expr,
    lagrange: Expr,
    errors: Vec<ModelError>,
}

/// Which list a [`Constraint`] handle points into.
#[derive(Debug, Clone, Copy)]
enum ConstraintList {
    Path,
    Boundary,
}

/// A handle to a constraint just added, to name it for reports:
/// `ocp.path(&speed, ..=2.0).named("speed limit")`.
#[derive(Debug)]
pub struct Constraint<'a> {
    ocp: &'a mut Ocp,
    list: ConstraintList,
    index: usize,
}

impl Constraint<'_> {
    /// Gives the constraint a name (reports, tolerances by name, the solution's multipliers).
    pub fn named(self, name: &str) -> Self {
        let slot = match self.list {
            ConstraintList::Path => &mut self.ocp.path[self.index].name,
            ConstraintList::Boundary => &mut self.ocp.boundary[self.index].name,
        };
        *slot = name.to_string();
        self
    }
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
            odes: Vec::new(),
            fixed: Vec::new(),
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

    /// `n` new states named `name[0]` .. `name[n-1]`, e.g. the joint angles `q` of a robot.
    pub fn state_vec(&mut self, name: &str, n: usize) -> Vec<Expr> {
        (0..n)
            .map(|i| self.state(&format!("{name}[{i}]")))
            .collect()
    }

    /// A new control.
    pub fn control(&mut self, name: &str) -> Expr {
        self.add_var(name, Kind::Control)
    }

    /// New controls.
    pub fn controls<const N: usize>(&mut self, names: [&str; N]) -> [Expr; N] {
        names.map(|n| self.control(n))
    }

    /// `n` new controls named `name[0]` .. `name[n-1]`.
    pub fn control_vec(&mut self, name: &str, n: usize) -> Vec<Expr> {
        (0..n)
            .map(|i| self.control(&format!("{name}[{i}]")))
            .collect()
    }

    /// A new static parameter: one value for the whole trajectory, chosen by the optimiser.
    pub fn parameter(&mut self, name: &str) -> Expr {
        self.add_var(name, Kind::Parameter)
    }

    /// A fixed parameter: a known value (a mass, a speed, a target), not a decision variable.
    /// A prepared solve changes it between solves without deriving anything again.
    pub fn fixed_parameter(&mut self, name: &str, value: f64) -> Expr {
        let symbol = self.add_var(name, Kind::FixedParameter);
        if !value.is_finite() {
            self.errors.push(ModelError::NotFinite {
                what: format!("value of the fixed parameter {name}"),
            });
        }
        self.fixed.push((self.vars.len() - 1, value));
        symbol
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

    /// The equation `x' = rhs(x, u, p, t)` of the state `x`. One per state, in any order; a
    /// state without one, or with two, is an error of [`Ocp::build`] naming it.
    pub fn ode(&mut self, x: &Expr, rhs: Expr) {
        let Some(i) = self.var_of(x, "ode") else {
            return;
        };
        if self.vars[i].kind != Kind::State {
            self.errors.push(ModelError::NotAState {
                context: "ode".to_string(),
                name: self.vars[i].name.clone(),
            });
            return;
        }
        self.odes.push((i, rhs));
    }

    /// Sets the dynamics `x' = f(x, u, p, t)` at once, one expression per state in declaration
    /// order (the alternative to [`Ocp::ode`]).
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

    /// The variable behind `e`, if it may carry bounds, guesses and scales (not a fixed
    /// parameter: that is a value).
    fn decision_var_of(&mut self, e: &Expr, context: &str) -> Option<usize> {
        let i = self.var_of(e, context)?;
        if self.vars[i].kind == Kind::FixedParameter {
            self.errors.push(ModelError::FixedParameterMisuse {
                context: context.to_string(),
                name: self.vars[i].name.clone(),
            });
            return None;
        }
        Some(i)
    }

    /// Bounds on a variable (state, control, parameter or derivative), at every knot:
    /// `ocp.bounds(&u, -1.0..=1.0)`, `ocp.bounds(&u, -1..=1)`, `ocp.bounds(&v, ..=2.0)`.
    pub fn bounds(&mut self, var: &Expr, bounds: impl IntoBounds) {
        if let Some(i) = self.decision_var_of(var, "bounds") {
            self.vars[i].bounds = bounds.into_bounds();
        }
    }

    /// Values (or bounds) at one end: of a variable (its endpoint bounds), or of any path
    /// expression (a constraint at that end).
    fn endpoint_values<I, E, B>(&mut self, values: I, at: At)
    where
        I: IntoIterator<Item = (E, B)>,
        E: Borrow<Expr>,
        B: IntoBounds,
    {
        let context = if at == At::Final { "final" } else { "initial" };
        for (e, b) in values {
            let e = e.borrow();
            if !e.is_symbol() {
                self.path_constraint(e, b, at);
                continue;
            }
            let Some(i) = self.decision_var_of(e, context) else {
                continue;
            };
            if self.vars[i].kind == Kind::Parameter {
                self.errors.push(ModelError::NotAVariable {
                    context: format!("{context} (parameters have no endpoints)"),
                    expr: self.vars[i].name.clone(),
                });
                continue;
            }
            let b = b.into_bounds();
            if at == At::Final {
                self.vars[i].final_ = b;
            } else {
                self.vars[i].initial = b;
            }
        }
    }

    /// Values (or bounds) at `t0`: `ocp.initial([(&x, 0.0), (&v, 0.0)])`. A variable gets
    /// endpoint bounds; any other path expression (`&v - &u`) becomes a constraint at `t0`.
    pub fn initial<I, E, B>(&mut self, values: I)
    where
        I: IntoIterator<Item = (E, B)>,
        E: Borrow<Expr>,
        B: IntoBounds,
    {
        self.endpoint_values(values, At::Initial)
    }

    /// Values (or bounds) at `tf`: `ocp.final_([(&x, 1.0), (&v, 0.0)])`, as [`Ocp::initial`].
    pub fn final_<I, E, B>(&mut self, values: I)
    where
        I: IntoIterator<Item = (E, B)>,
        E: Borrow<Expr>,
        B: IntoBounds,
    {
        self.endpoint_values(values, At::Final)
    }

    /// A path constraint `lo <= expr <= hi` on the whole interval.
    pub fn path(&mut self, expr: &Expr, bounds: impl IntoBounds) -> Constraint<'_> {
        self.path_constraint(expr, bounds, At::Path)
    }

    /// A constraint `lo <= expr <= hi` on a path expression at the single time
    /// `t0 + s (tf - t0)`, `s` in `[0, 1]`: a waypoint, an interior event. `s = 0` and `s = 1`
    /// are the two ends ([`At::Initial`], [`At::Final`]).
    pub fn point(&mut self, s: f64, expr: &Expr, bounds: impl IntoBounds) -> Constraint<'_> {
        let at = if s == 0.0 {
            At::Initial
        } else if s == 1.0 {
            At::Final
        } else {
            if !(s > 0.0 && s < 1.0) {
                self.errors.push(ModelError::InvalidPoint { s });
            }
            At::Point(s)
        };
        self.path_constraint(expr, bounds, at)
    }

    /// A constraint on a path expression with an explicit place.
    pub fn path_constraint(
        &mut self,
        expr: &Expr,
        bounds: impl IntoBounds,
        at: At,
    ) -> Constraint<'_> {
        let index = self.path.len();
        self.path.push(PathConstraint {
            name: format!("c{index}"),
            expr: expr.clone(),
            bounds: bounds.into_bounds(),
            at,
        });
        Constraint {
            ocp: self,
            list: ConstraintList::Path,
            index,
        }
    }

    /// A boundary constraint in endpoint values ([`Ocp::initial_value`], [`Ocp::final_value`]),
    /// `t0`, `tf` and parameters.
    pub fn boundary(&mut self, expr: &Expr, bounds: impl IntoBounds) -> Constraint<'_> {
        let index = self.boundary.len();
        self.boundary.push(BoundaryConstraint {
            name: format!("b{index}"),
            expr: expr.clone(),
            bounds: bounds.into_bounds(),
        });
        Constraint {
            ocp: self,
            list: ConstraintList::Boundary,
            index,
        }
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
        if matches!(self.vars[i].kind, Kind::Parameter | Kind::FixedParameter) {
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
        if let Some(i) = self.decision_var_of(var, "guess") {
            self.vars[i].guess = Some(guess);
        }
    }

    /// A whole trajectory guess from arrays: the absolute `times` (increasing) and, for each
    /// variable listed, its values at those times (piecewise linear in between), e.g. a
    /// previous solution or a simulation: `ocp.guess_trajectory(&t, [(&x, &xs), (&u, &us)])`.
    pub fn guess_trajectory<I, E, V>(&mut self, times: &[f64], values: I)
    where
        I: IntoIterator<Item = (E, V)>,
        E: Borrow<Expr>,
        V: AsRef<[f64]>,
    {
        for (var, v) in values {
            self.guess(var.borrow(), Guess::samples(times, v.as_ref()));
        }
    }

    /// Sets the typical magnitude of a variable (the NLP works with `value / scale`).
    pub fn scale(&mut self, var: &Expr, scale: f64) {
        if let Some(i) = self.decision_var_of(var, "scale") {
            self.vars[i].scale = scale;
        }
    }

    /// Validates the problem and returns its indexed form.
    pub fn build(&self) -> Result<Model, ModelError> {
        if let Some(e) = self.errors.first() {
            return Err(e.clone());
        }
        let tf_kind = self.tf_kind.ok_or(ModelError::NoFinalTime)?;
        self.check_times(tf_kind)?;
        self.check_variables()?;
        let dynamics = self.dynamics_in_state_order()?;
        for c in &self.path {
            check_bounds(&format!("path constraint {}", c.name), &c.bounds)?;
        }
        for c in &self.boundary {
            check_bounds(&format!("boundary constraint {}", c.name), &c.bounds)?;
        }
        let model = self.indexed_model(tf_kind, dynamics);
        model.check_symbols()?;
        Ok(model)
    }

    /// Finite fixed times, finite bounds and guesses of free ones, `t0 < tf` always.
    fn check_times(&self, tf_kind: Time) -> Result<(), ModelError> {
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
        Ok(())
    }

    /// Bounds, scales and guesses of every variable.
    fn check_variables(&self) -> Result<(), ModelError> {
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
        Ok(())
    }

    /// The dynamics, one per state in declaration order, from `dynamics([...])` or from the
    /// `ode` equations.
    fn dynamics_in_state_order(&self) -> Result<Vec<Expr>, ModelError> {
        let states: Vec<usize> = (0..self.vars.len())
            .filter(|&i| self.vars[i].kind == Kind::State)
            .collect();
        match (&self.dynamics, self.odes.is_empty()) {
            (Some(_), false) => Err(ModelError::MixedDynamics),
            (None, true) => Err(ModelError::NoDynamics),
            (Some(f), true) if f.len() != states.len() => Err(ModelError::DynamicsLength {
                expected: states.len(),
                got: f.len(),
            }),
            (Some(f), true) => Ok(f.clone()),
            (None, false) => states
                .iter()
                .map(|&i| {
                    let state = || self.vars[i].name.clone();
                    let mut eqs = self.odes.iter().filter(|(j, _)| *j == i);
                    match (eqs.next(), eqs.next()) {
                        (Some((_, rhs)), None) => Ok(rhs.clone()),
                        (None, _) => Err(ModelError::MissingOde { state: state() }),
                        (Some(_), Some(_)) => Err(ModelError::DuplicateOde { state: state() }),
                    }
                })
                .collect(),
        }
    }

    /// The indexed form: variables by kind in declaration order, endpoints by grid index.
    fn indexed_model(&self, tf_kind: Time, dynamics: Vec<Expr>) -> Model {
        let of = |k: Kind| -> Vec<Variable> {
            self.vars.iter().filter(|v| v.kind == k).cloned().collect()
        };
        let states = of(Kind::State);
        let controls = of(Kind::Control);
        let parameters = of(Kind::Parameter);
        let der_vars = of(Kind::Derivative);
        let fixed_parameters = self
            .fixed
            .iter()
            .map(|&(i, value)| FixedParameter {
                name: self.vars[i].name.clone(),
                symbol: self.vars[i].symbol.clone(),
                value,
            })
            .collect();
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

        // Grid variables: states, controls, derivative values.
        let grid_symbols: Vec<&Expr> = states
            .iter()
            .chain(&controls)
            .chain(&der_vars)
            .map(|v| &v.symbol)
            .collect();
        let endpoints: Vec<Endpoint> = self
            .endpoints
            .iter()
            .filter_map(|(s, i, f)| {
                let symbol = &self.vars[*i].symbol;
                grid_symbols
                    .iter()
                    .position(|g| *g == symbol)
                    .map(|g| Endpoint {
                        symbol: s.clone(),
                        grid_index: g,
                        at_final: *f,
                    })
            })
            .collect();

        Model {
            name: self.name.clone(),
            states,
            controls,
            parameters,
            fixed_parameters,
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
        }
    }
}

fn check_bounds(what: &str, b: &Bounds) -> Result<(), ModelError> {
    if b.lo.is_nan() || b.hi.is_nan() {
        return Err(ModelError::NotFinite {
            what: format!("bounds of {what} (NaN)"),
        });
    }
    if b.lo > b.hi || b.lo == f64::INFINITY || b.hi == f64::NEG_INFINITY {
        return Err(ModelError::EmptyBounds {
            what: what.to_string(),
            lo: b.lo,
            hi: b.hi,
        });
    }
    Ok(())
}
