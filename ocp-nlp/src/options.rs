//! Solver options: one struct, a doc line and Ipopt's default per field, validated before the
//! solve with a typed error. The SQP's own settings ([`SqpOptions`]) live here too, so that
//! this module depends on neither algorithm.

use serde::{Deserialize, Serialize};
use std::sync::{Arc, Mutex};

use crate::NlpError;

/// The error for option `name` with value `value`, which `reason` says is invalid.
fn invalid(name: &'static str, value: f64, reason: &'static str) -> Result<(), NlpError> {
    Err(NlpError::InvalidOption {
        name,
        value: value.to_string(),
        reason,
    })
}

/// Which NLP algorithm `solve` runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Algorithm {
    /// Primal-dual interior point with a filter line search (Wächter & Biegler 2006).
    #[default]
    InteriorPoint,
    /// Line-search SQP with convex QP subproblems.
    Sqp,
}

/// Barrier parameter update rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MuStrategy {
    /// Fiacco–McCormick: decrease mu once the barrier problem is solved to `barrier_tol_factor * mu`.
    #[default]
    Monotone,
    /// Free mu from the LOQO rule each iteration, safeguarded by a monotone mode when the
    /// KKT error stops decreasing (Nocedal, Wächter & Waltz 2009).
    Adaptive,
}

/// NLP scaling method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScalingMethod {
    /// No automatic scaling (only `obj_scaling_factor`).
    None,
    /// Scale f and each g_i so that their gradients at the start are at most
    /// `nlp_scaling_max_gradient` in max norm.
    #[default]
    GradientBased,
}

/// Linear solver for the KKT systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LinearSolverChoice {
    /// Dense Bunch–Kaufman up to `dense_max_dim` rows, sparse LDLᵀ above. The unpivoted
    /// LDLᵀ stays the sparse default by measurement: against `SparseLblt`, run side by side
    /// on the same machine, it took fewer or as many iterations (brachistochrone CGL
    /// N + 1 = 35: 52 against 55; `thesis itee` 100 against 119; wafer case 1 39 against
    /// 40, case 2 38 against 38; 6-axis 18 against 22) at a third to a quarter of the time.
    #[default]
    Auto,
    /// faer's sparse LDLᵀ with AMD ordering.
    SparseLdlt,
    /// Sparse LBLᵀ with AMD ordering, Bunch–Kaufman 1x1/2x2 pivoting inside the supernodes
    /// (faer's intranode LBLᵀ) and static pivoting with refined solves where a supernode
    /// cannot pivot: factorises KKT matrices whose zero diagonals defeat the unpivoted
    /// LDLᵀ, without `delta_c` (see [`crate::linalg::SparseLblt`]).
    SparseLblt,
    /// faer's dense Bunch–Kaufman.
    DenseBunchKaufman,
}

/// The barrier parameter a warm-started interior-point solve starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WarmStartMu {
    /// `mu_init`, as Ipopt's `warm_start_init_point` (which leaves choosing a small `mu_init`
    /// to the caller).
    MuInit,
    /// The average complementarity `s'z / (number of bounds)` of the warm point, kept
    /// within [the termination floor, `mu_init`]; the bound multipliers are raised to at
    /// least `min(warm_start_mult_bound_push, mu / s)` and the distances to the bounds
    /// pushed (by `warm_start_bound_push`) to at most `mu / z`, so that a previous optimum
    /// restarts near the central path of its final mu. A warm point outside its bounds (a
    /// constraint added since, violated) or without bound multipliers falls back to
    /// `MuInit`.
    #[default]
    Complementarity,
}

/// Where the iteration log goes when `print_level > 0`.
#[derive(Clone, Default)]
pub enum Output {
    /// Standard error.
    #[default]
    Stderr,
    /// Appended to a shared string buffer (for tests and GUIs).
    Buffer(Arc<Mutex<String>>),
}

impl std::fmt::Debug for Output {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Output::Stderr => write!(f, "Stderr"),
            Output::Buffer(_) => write!(f, "Buffer(..)"),
        }
    }
}

impl PartialEq for Output {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Output::Stderr, Output::Stderr) => true,
            (Output::Buffer(a), Output::Buffer(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

/// All solver options. Defaults are Ipopt's where the meaning is the same.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Options {
    /// Algorithm to run (default interior point).
    pub algorithm: Algorithm,
    /// Verbosity: 0 silent (default), >= 5 one line per iteration plus a summary.
    pub print_level: u8,
    /// Destination of the log (not serialised; default stderr).
    #[serde(skip)]
    pub output: Output,

    // ---- termination ----
    /// Tolerance on the scaled optimality error (Ipopt `tol`, 1e-8).
    pub tol: f64,
    /// Maximum number of iterations (3000).
    pub max_iter: usize,
    /// Maximum wall time in seconds (1e20).
    pub max_wall_time: f64,
    /// Absolute tolerance on the unscaled dual infeasibility (1).
    pub dual_inf_tol: f64,
    /// Absolute tolerance on the unscaled constraint violation (1e-4).
    pub constr_viol_tol: f64,
    /// Absolute tolerance on the unscaled complementarity (1e-4).
    pub compl_inf_tol: f64,
    /// Acceptable tolerance on the scaled optimality error (1e-6).
    pub acceptable_tol: f64,
    /// Consecutive acceptable iterations needed to stop at the acceptable level (15; 0 disables).
    pub acceptable_iter: usize,
    /// Acceptable unscaled constraint violation (1e-2).
    pub acceptable_constr_viol_tol: f64,
    /// Acceptable unscaled dual infeasibility (1e10).
    pub acceptable_dual_inf_tol: f64,
    /// Acceptable unscaled complementarity (1e-2).
    pub acceptable_compl_inf_tol: f64,
    /// Iterates with a component above this in absolute value are declared diverging (1e20).
    pub diverging_iterates_tol: f64,

    // ---- barrier parameter ----
    /// Barrier parameter update rule (monotone).
    pub mu_strategy: MuStrategy,
    /// Initial barrier parameter (0.1).
    pub mu_init: f64,
    /// Smallest barrier parameter (1e-11).
    pub mu_min: f64,
    /// Largest barrier parameter in the adaptive strategy (1e5).
    pub mu_max: f64,
    /// Factor on the initial average complementarity bounding the adaptive mu (1000).
    pub mu_max_fact: f64,
    /// Linear decrease factor kappa_mu of the monotone update (0.2).
    pub mu_linear_decrease_factor: f64,
    /// Superlinear decrease power theta_mu of the monotone update (1.5).
    pub mu_superlinear_decrease_power: f64,
    /// kappa_epsilon: the barrier problem is solved when its error is below this times mu (10).
    pub barrier_tol_factor: f64,
    /// Lower bound tau_min on the fraction-to-the-boundary parameter (0.99).
    pub tau_min: f64,
    /// Sufficient KKT-error reduction required in the free adaptive mode (0.9999).
    pub adaptive_mu_kkterror_red_fact: f64,
    /// Number of past iterations whose KKT errors the free mode compares against (4).
    pub adaptive_mu_kkterror_red_iters: usize,
    /// Initial monotone mu as a factor of the average complementarity (0.8).
    pub adaptive_mu_monotone_init_factor: f64,

    // ---- initial point ----
    /// Absolute push of the start away from the bounds, kappa_1 (1e-2).
    pub bound_push: f64,
    /// Relative push of the start towards the interval's interior, kappa_2 (1e-2).
    pub bound_frac: f64,
    /// Like `bound_push` for the slacks of inequalities (1e-2).
    pub slack_bound_push: f64,
    /// Like `bound_frac` for the slacks of inequalities (1e-2).
    pub slack_bound_frac: f64,
    /// Initial value of the bound multipliers (1).
    pub bound_mult_init_val: f64,
    /// Least-squares constraint multipliers larger than this are discarded (set to 0) (1e3).
    pub constr_mult_init_max: f64,
    /// Relative relaxation of all bounds (1e-8).
    pub bound_relax_factor: f64,
    /// `bound_push` and `bound_frac` used in a warm start (1e-3).
    pub warm_start_bound_push: f64,
    /// Smallest bound multiplier accepted from a warm start (1e-3).
    pub warm_start_mult_bound_push: f64,
    /// The barrier parameter of a warm start (not an Ipopt option; default the warm point's
    /// average complementarity, at most `mu_init`).
    pub warm_start_mu: WarmStartMu,

    // ---- safeguards and line search ----
    /// kappa_Sigma: bound multipliers are kept within this factor of mu / slack (1e10).
    pub kappa_sigma: f64,
    /// theta_max = this * max(1, theta_0) (1e4).
    pub theta_max_fact: f64,
    /// theta_min = this * max(1, theta_0) (1e-4).
    pub theta_min_fact: f64,
    /// Armijo constant eta_phi (1e-8).
    pub eta_phi: f64,
    /// delta of the switching condition (1).
    pub delta: f64,
    /// s_phi of the switching condition (2.3).
    pub s_phi: f64,
    /// s_theta of the switching condition (1.1).
    pub s_theta: f64,
    /// gamma_theta of the filter margins (1e-5).
    pub gamma_theta: f64,
    /// gamma_phi of the filter margins (1e-8).
    pub gamma_phi: f64,
    /// gamma_alpha, the safety factor of the minimal step (0.05).
    pub alpha_min_frac: f64,
    /// Maximum number of second-order corrections per iteration (4).
    pub max_soc: usize,
    /// kappa_soc: required constraint-violation reduction of each correction (0.99).
    pub kappa_soc: f64,
    /// Consecutive line searches whose last rejection was by the filter before the filter is
    /// reset (5).
    pub filter_reset_trigger: usize,
    /// Maximum number of filter resets (5; 0 disables them).
    pub max_filter_resets: usize,
    /// Trial points whose (barrier) objective grows by more than this many orders of magnitude
    /// are rejected (5).
    pub obj_max_inc: f64,

    // ---- restoration ----
    /// Soft restoration: a damped primal-dual step is accepted when the line search fails if
    /// it reduces the primal-dual error to this fraction (0.9999; 0 disables it).
    pub soft_resto_pderror_reduction_factor: f64,
    /// Maximum consecutive soft restoration steps before the restoration phase (10).
    pub max_soft_resto_iters: usize,
    /// kappa_resto: restoration ends when theta falls below this fraction of its start (0.9).
    pub required_infeasibility_reduction: f64,
    /// rho: penalty on the l1 violation in the restoration problem (1000).
    pub resto_penalty_parameter: f64,
    /// Weight of the proximity term, multiplied by sqrt(mu) (1).
    pub resto_proximity_weight: f64,

    // ---- inertia correction ----
    /// First trial delta_w (1e-4).
    pub first_hessian_perturbation: f64,
    /// Smallest delta_w (1e-20).
    pub min_hessian_perturbation: f64,
    /// Largest delta_w before the step is declared impossible (1e20).
    pub max_hessian_perturbation: f64,
    /// Increase factor of delta_w when no previous perturbation is known (100).
    pub perturb_inc_fact_first: f64,
    /// Increase factor of delta_w (8).
    pub perturb_inc_fact: f64,
    /// Decrease factor applied to the last delta_w (1/3).
    pub perturb_dec_fact: f64,
    /// delta_c base value (1e-8).
    pub jacobian_regularization_value: f64,
    /// delta_c = value * mu^exponent (0.25).
    pub jacobian_regularization_exponent: f64,

    // ---- scaling and linear algebra ----
    /// NLP scaling method (gradient based).
    pub nlp_scaling_method: ScalingMethod,
    /// Target max-norm of scaled gradients (100).
    pub nlp_scaling_max_gradient: f64,
    /// Smallest automatic scaling factor (1e-8).
    pub nlp_scaling_min_value: f64,
    /// User factor on the objective, applied before automatic scaling (1).
    pub obj_scaling_factor: f64,
    /// KKT linear solver (auto).
    pub linear_solver: LinearSolverChoice,
    /// Largest KKT dimension factorised densely by `Auto` (not an Ipopt option; 64). Measured
    /// (benches/scaling.rs): on sparse problems the sparse LDLᵀ is faster from ~20 rows on,
    /// but below ~64 rows both take < 50 us per iteration and the pivoted dense
    /// factorisation is the more robust one on dense, degenerate small problems.
    pub dense_max_dim: usize,
    /// Maximum iterative refinement steps per KKT solve (10).
    pub max_refinement_steps: usize,
    /// Iterative refinement stops below this relative residual (1e-10).
    pub residual_ratio_max: f64,

    // ---- SQP (used when `algorithm` is `Sqp`) ----
    /// Settings of the SQP solver only; the termination options above apply to it too.
    pub sqp: SqpOptions,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            algorithm: Algorithm::InteriorPoint,
            print_level: 0,
            output: Output::Stderr,
            tol: 1e-8,
            max_iter: 3000,
            max_wall_time: 1e20,
            dual_inf_tol: 1.0,
            constr_viol_tol: 1e-4,
            compl_inf_tol: 1e-4,
            acceptable_tol: 1e-6,
            acceptable_iter: 15,
            acceptable_constr_viol_tol: 1e-2,
            acceptable_dual_inf_tol: 1e10,
            acceptable_compl_inf_tol: 1e-2,
            diverging_iterates_tol: 1e20,
            mu_strategy: MuStrategy::Monotone,
            mu_init: 0.1,
            mu_min: 1e-11,
            mu_max: 1e5,
            mu_max_fact: 1e3,
            mu_linear_decrease_factor: 0.2,
            mu_superlinear_decrease_power: 1.5,
            barrier_tol_factor: 10.0,
            tau_min: 0.99,
            adaptive_mu_kkterror_red_fact: 0.9999,
            adaptive_mu_kkterror_red_iters: 4,
            adaptive_mu_monotone_init_factor: 0.8,
            bound_push: 1e-2,
            bound_frac: 1e-2,
            slack_bound_push: 1e-2,
            slack_bound_frac: 1e-2,
            bound_mult_init_val: 1.0,
            constr_mult_init_max: 1e3,
            bound_relax_factor: 1e-8,
            warm_start_bound_push: 1e-3,
            warm_start_mult_bound_push: 1e-3,
            warm_start_mu: WarmStartMu::Complementarity,
            kappa_sigma: 1e10,
            theta_max_fact: 1e4,
            theta_min_fact: 1e-4,
            eta_phi: 1e-8,
            delta: 1.0,
            s_phi: 2.3,
            s_theta: 1.1,
            gamma_theta: 1e-5,
            gamma_phi: 1e-8,
            alpha_min_frac: 0.05,
            max_soc: 4,
            kappa_soc: 0.99,
            obj_max_inc: 5.0,
            filter_reset_trigger: 5,
            max_filter_resets: 5,
            soft_resto_pderror_reduction_factor: 0.9999,
            max_soft_resto_iters: 10,
            required_infeasibility_reduction: 0.9,
            resto_penalty_parameter: 1000.0,
            resto_proximity_weight: 1.0,
            first_hessian_perturbation: 1e-4,
            min_hessian_perturbation: 1e-20,
            max_hessian_perturbation: 1e20,
            perturb_inc_fact_first: 100.0,
            perturb_inc_fact: 8.0,
            perturb_dec_fact: 1.0 / 3.0,
            jacobian_regularization_value: 1e-8,
            jacobian_regularization_exponent: 0.25,
            nlp_scaling_method: ScalingMethod::GradientBased,
            nlp_scaling_max_gradient: 100.0,
            nlp_scaling_min_value: 1e-8,
            obj_scaling_factor: 1.0,
            linear_solver: LinearSolverChoice::Auto,
            dense_max_dim: 64,
            max_refinement_steps: 10,
            residual_ratio_max: 1e-10,
            sqp: SqpOptions::default(),
        }
    }
}

impl Options {
    /// Sets the convergence tolerance `tol` and raises `acceptable_tol` to at least `tol` (an
    /// acceptable point is never held to a stricter tolerance than an optimal one).
    pub fn set_tol(&mut self, tol: f64) {
        self.tol = tol;
        self.acceptable_tol = self.acceptable_tol.max(tol);
    }

    /// Checks every field (the SQP's too); the error names the first offending option.
    pub fn validate(&self) -> Result<(), NlpError> {
        for (name, v) in self.positive_fields() {
            if v.is_nan() || v <= 0.0 {
                return invalid(name, v, "must be positive");
            }
        }
        for (name, v) in self.nonnegative_fields() {
            if v.is_nan() || v < 0.0 {
                return invalid(name, v, "must be non-negative");
            }
        }
        for (name, v) in self.unit_interval_fields() {
            if !(v > 0.0 && v < 1.0) {
                return invalid(name, v, "must lie in (0, 1)");
            }
        }
        self.validate_ranges()?;
        self.sqp.validate()
    }

    /// The fields that must be positive.
    fn positive_fields(&self) -> [(&'static str, f64); 35] {
        [
            ("tol", self.tol),
            ("max_wall_time", self.max_wall_time),
            ("dual_inf_tol", self.dual_inf_tol),
            ("constr_viol_tol", self.constr_viol_tol),
            ("compl_inf_tol", self.compl_inf_tol),
            ("acceptable_tol", self.acceptable_tol),
            (
                "acceptable_constr_viol_tol",
                self.acceptable_constr_viol_tol,
            ),
            ("acceptable_dual_inf_tol", self.acceptable_dual_inf_tol),
            ("acceptable_compl_inf_tol", self.acceptable_compl_inf_tol),
            ("diverging_iterates_tol", self.diverging_iterates_tol),
            ("mu_init", self.mu_init),
            ("mu_min", self.mu_min),
            ("mu_max", self.mu_max),
            ("mu_max_fact", self.mu_max_fact),
            ("barrier_tol_factor", self.barrier_tol_factor),
            ("bound_push", self.bound_push),
            ("slack_bound_push", self.slack_bound_push),
            ("bound_mult_init_val", self.bound_mult_init_val),
            ("warm_start_bound_push", self.warm_start_bound_push),
            (
                "warm_start_mult_bound_push",
                self.warm_start_mult_bound_push,
            ),
            ("kappa_sigma", self.kappa_sigma),
            ("theta_max_fact", self.theta_max_fact),
            ("theta_min_fact", self.theta_min_fact),
            ("delta", self.delta),
            ("s_phi", self.s_phi),
            ("s_theta", self.s_theta),
            ("obj_max_inc", self.obj_max_inc),
            ("resto_penalty_parameter", self.resto_penalty_parameter),
            (
                "first_hessian_perturbation",
                self.first_hessian_perturbation,
            ),
            ("min_hessian_perturbation", self.min_hessian_perturbation),
            ("max_hessian_perturbation", self.max_hessian_perturbation),
            ("nlp_scaling_max_gradient", self.nlp_scaling_max_gradient),
            ("nlp_scaling_min_value", self.nlp_scaling_min_value),
            ("obj_scaling_factor", self.obj_scaling_factor),
            ("residual_ratio_max", self.residual_ratio_max),
        ]
    }

    /// The fields that must be non-negative.
    fn nonnegative_fields(&self) -> [(&'static str, f64); 9] {
        [
            ("bound_relax_factor", self.bound_relax_factor),
            (
                "soft_resto_pderror_reduction_factor",
                self.soft_resto_pderror_reduction_factor,
            ),
            ("resto_proximity_weight", self.resto_proximity_weight),
            (
                "jacobian_regularization_value",
                self.jacobian_regularization_value,
            ),
            (
                "jacobian_regularization_exponent",
                self.jacobian_regularization_exponent,
            ),
            ("eta_phi", self.eta_phi),
            ("gamma_theta", self.gamma_theta),
            ("gamma_phi", self.gamma_phi),
            ("alpha_min_frac", self.alpha_min_frac),
        ]
    }

    /// The fields that must lie in the open interval (0, 1).
    fn unit_interval_fields(&self) -> [(&'static str, f64); 8] {
        [
            ("mu_linear_decrease_factor", self.mu_linear_decrease_factor),
            ("tau_min", self.tau_min),
            ("kappa_soc", self.kappa_soc),
            (
                "required_infeasibility_reduction",
                self.required_infeasibility_reduction,
            ),
            ("perturb_dec_fact", self.perturb_dec_fact),
            (
                "adaptive_mu_kkterror_red_fact",
                self.adaptive_mu_kkterror_red_fact,
            ),
            (
                "adaptive_mu_monotone_init_factor",
                self.adaptive_mu_monotone_init_factor,
            ),
            ("eta_phi", self.eta_phi),
        ]
    }

    /// The fields with their own ranges, and the relations between fields.
    fn validate_ranges(&self) -> Result<(), NlpError> {
        if !(self.bound_frac > 0.0 && self.bound_frac <= 0.5) {
            return invalid("bound_frac", self.bound_frac, "must lie in (0, 0.5]");
        }
        if !(self.slack_bound_frac > 0.0 && self.slack_bound_frac <= 0.5) {
            return invalid(
                "slack_bound_frac",
                self.slack_bound_frac,
                "must lie in (0, 0.5]",
            );
        }
        if !(self.mu_superlinear_decrease_power > 1.0 && self.mu_superlinear_decrease_power < 2.0) {
            return invalid(
                "mu_superlinear_decrease_power",
                self.mu_superlinear_decrease_power,
                "must lie in (1, 2)",
            );
        }
        if self.perturb_inc_fact.is_nan() || self.perturb_inc_fact <= 1.0 {
            return invalid("perturb_inc_fact", self.perturb_inc_fact, "must exceed 1");
        }
        if self.perturb_inc_fact_first.is_nan() || self.perturb_inc_fact_first <= 1.0 {
            return invalid(
                "perturb_inc_fact_first",
                self.perturb_inc_fact_first,
                "must exceed 1",
            );
        }
        if self.acceptable_tol < self.tol {
            return invalid("acceptable_tol", self.acceptable_tol, "must be >= tol");
        }
        if self.mu_min > self.mu_init {
            return invalid("mu_min", self.mu_min, "must be <= mu_init");
        }
        if self.min_hessian_perturbation > self.max_hessian_perturbation {
            return invalid(
                "min_hessian_perturbation",
                self.min_hessian_perturbation,
                "must be <= max_hessian_perturbation",
            );
        }
        if self.adaptive_mu_kkterror_red_iters == 0 {
            return invalid("adaptive_mu_kkterror_red_iters", 0.0, "must be >= 1");
        }
        Ok(())
    }
}

/// How the SQP builds the Hessian `B` of its QP subproblems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SqpHessian {
    /// The exact Hessian of the Lagrangian, convexified (see the module documentation).
    #[default]
    Exact,
    /// A dense damped-BFGS approximation (Powell's damping); for small problems or when
    /// second derivatives are unavailable or expensive.
    DampedBfgs,
}

/// Settings of the SQP solver only (`Options::sqp`); the termination options of
/// [`Options`] (`tol`, `acceptable_*`, `max_iter`, `max_wall_time`, `bound_push`,
/// `diverging_iterates_tol`, `print_level`, `output`) apply to the SQP as well.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SqpOptions {
    /// Exact (convexified) Hessian or damped BFGS. Default exact.
    pub hessian: SqpHessian,
    /// Tolerance handed to clarabel for the QP subproblems. Default 1e-10.
    pub qp_tol: f64,
    /// Armijo constant of the merit line search. Default 1e-4.
    pub armijo: f64,
    /// Initial l1 penalty parameter `nu`. Default 1.
    pub penalty_init: f64,
    /// Largest penalty parameter. Default 1e10.
    pub penalty_max: f64,
    /// Second-order correction when the full step is rejected. Default true.
    pub second_order_correction: bool,
}

impl Default for SqpOptions {
    fn default() -> Self {
        Self {
            hessian: SqpHessian::Exact,
            qp_tol: 1e-10,
            armijo: 1e-4,
            penalty_init: 1.0,
            penalty_max: 1e10,
            second_order_correction: true,
        }
    }
}

impl SqpOptions {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), NlpError> {
        for (name, v) in [
            ("sqp.qp_tol", self.qp_tol),
            ("sqp.penalty_init", self.penalty_init),
            ("sqp.penalty_max", self.penalty_max),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return invalid(name, v, "must be finite and > 0");
            }
        }
        if !(self.armijo > 0.0 && self.armijo < 0.5) {
            return invalid("sqp.armijo", self.armijo, "must be in (0, 0.5)");
        }
        Ok(())
    }
}
