//! The interior-point solver on problems that go wrong: infeasible, unbounded, failing
//! evaluations, degenerate constraints; plus the user callback, limits, warm start, options.
#![allow(clippy::needless_range_loop)]

mod common;

use std::sync::{Arc, Mutex};

use common::*;
use ocp_nlp::{BoundError, NlpError, Options, Output, Status, WarmStart};

/// Logging on request, and the soft restoration / filter reset heuristics switchable from the
/// environment (for comparisons while developing).
fn env_opts() -> Options {
    let mut o = Options {
        print_level: if std::env::var("OCP_NLP_LOG").is_ok() {
            5
        } else {
            0
        },
        ..Options::default()
    };
    if std::env::var("OCP_NLP_NO_SOFT").is_ok() {
        o.soft_resto_pderror_reduction_factor = 0.0;
    }
    if std::env::var("OCP_NLP_NO_RESET").is_ok() {
        o.max_filter_resets = 0;
    }
    o
}

/// x1^2 + x2^2 <= 1 and x1 + x2 >= 3 cannot both hold (max of x1 + x2 on the disk is sqrt 2).
fn infeasible_disk() -> Dense {
    Dense {
        n: 2,
        m: 2,
        x_l: vec![f64::NEG_INFINITY; 2],
        x_u: vec![f64::INFINITY; 2],
        g_l: vec![f64::NEG_INFINITY, 3.0],
        g_u: vec![1.0, f64::INFINITY],
        x0: vec![0.0, 0.0],
        f: Box::new(|x| Ok((x[0] - x[1]).powi(2))),
        grad: Box::new(|x, g| {
            g[0] = 2.0 * (x[0] - x[1]);
            g[1] = -2.0 * (x[0] - x[1]);
            Ok(())
        }),
        g: Box::new(|x, g| {
            g[0] = x[0] * x[0] + x[1] * x[1];
            g[1] = x[0] + x[1];
            Ok(())
        }),
        jac: Box::new(|x, v| {
            v[0] = 2.0 * x[0];
            v[1] = 2.0 * x[1];
            v[2] = 1.0;
            v[3] = 1.0;
            Ok(())
        }),
        hess: Box::new(|_, s, l, v| {
            v[0] = 2.0 * s + 2.0 * l[0];
            v[1] = -2.0 * s;
            v[2] = 2.0 * s + 2.0 * l[0];
            Ok(())
        }),
        iterations_seen: 0,
    }
}

#[test]
fn infeasible_problem_reports_local_infeasibility() {
    let opts = env_opts();
    let sol = ocp_nlp::solve(&mut infeasible_disk(), &opts).unwrap();
    report("infeasible_problem_reports_local_infeasibility", &sol);
    assert_eq!(sol.status, Status::LocallyInfeasible);
    // The l1-infeasibility is stationary on the diagonal, near the disk's edge at 45 degrees.
    assert!((sol.x[0] - sol.x[1]).abs() < 1e-3, "{:?}", sol.x);
    assert!(sol.constraint_violation > 0.5);
    // Ipopt 3.14 detects the infeasibility after 24 iterations; we take 40 (21 without the
    // soft restoration and filter reset heuristics, which Ipopt also has by default).
    assert!(sol.stats.iterations <= 50, "{}", sol.stats.iterations);
}

#[test]
fn unbounded_problem_diverges() {
    // min -x1 - x2 s.t. x1 - x2 = 0, x >= 0: unbounded along (1, 1).
    let mut p = Dense {
        n: 2,
        m: 1,
        x_l: vec![0.0; 2],
        x_u: vec![f64::INFINITY; 2],
        g_l: vec![0.0],
        g_u: vec![0.0],
        x0: vec![1.0, 1.0],
        f: Box::new(|x| Ok(-x[0] - x[1])),
        grad: Box::new(|_, g| {
            g.fill(-1.0);
            Ok(())
        }),
        g: Box::new(|x, g| {
            g[0] = x[0] - x[1];
            Ok(())
        }),
        jac: Box::new(|_, v| {
            v[0] = 1.0;
            v[1] = -1.0;
            Ok(())
        }),
        hess: Box::new(|_, _, _, v| {
            v.fill(0.0);
            Ok(())
        }),
        iterations_seen: 0,
    };
    let opts = env_opts();
    let sol = ocp_nlp::solve(&mut p, &opts).unwrap();
    report("unbounded_problem_diverges", &sol);
    assert_eq!(sol.status, Status::Diverging, "{:?}", sol.x);
    assert!(sol.objective < -1e19);
    // Ipopt 3.14 stops with Diverging_Iterates after 5 iterations at f = -4.44e20.
    assert!(sol.stats.iterations <= 10, "{}", sol.stats.iterations);
}

#[test]
fn failing_evaluations_at_trial_points_are_cut_back() {
    // min exp(x) - 2x (optimum x = ln 2) from x = -3: the first Newton step goes to x ~ 36,
    // where this model refuses to evaluate (as if outside its domain).
    let fails = Arc::new(Mutex::new(0usize));
    let f1 = fails.clone();
    let f2 = fails.clone();
    let mut p = Dense::unconstrained(
        1,
        vec![-3.0],
        Box::new(move |x| {
            if x[0] > 2.0 {
                *f1.lock().unwrap() += 1;
                return Ok(f64::NAN);
            }
            Ok(x[0].exp() - 2.0 * x[0])
        }),
        Box::new(move |x, g| {
            if x[0] > 2.0 {
                *f2.lock().unwrap() += 1;
                return Err(nan_error());
            }
            g[0] = x[0].exp() - 2.0;
            Ok(())
        }),
        Box::new(|x, s, _, v| {
            v[0] = s * x[0].exp();
            Ok(())
        }),
    );
    let sol = ocp_nlp::solve(&mut p, &Options::default()).unwrap();
    report("failing_evaluations_at_trial_points_are_cut_back", &sol);
    assert_eq!(sol.status, Status::Solved);
    assert!((sol.x[0] - 2f64.ln()).abs() < 1e-8);
    assert!(
        *fails.lock().unwrap() > 0,
        "the test must exercise failing evaluations"
    );
}

#[test]
fn dependent_equality_constraints_are_regularised() {
    // min x1^2 + x2^2 s.t. x1 + x2 = 1 and 2 x1 + 2 x2 = 2 (rank-deficient Jacobian).
    let mut p = Dense {
        n: 2,
        m: 2,
        x_l: vec![f64::NEG_INFINITY; 2],
        x_u: vec![f64::INFINITY; 2],
        g_l: vec![1.0, 2.0],
        g_u: vec![1.0, 2.0],
        x0: vec![3.0, -1.0],
        f: Box::new(|x| Ok(x[0] * x[0] + x[1] * x[1])),
        grad: Box::new(|x, g| {
            g[0] = 2.0 * x[0];
            g[1] = 2.0 * x[1];
            Ok(())
        }),
        g: Box::new(|x, g| {
            g[0] = x[0] + x[1];
            g[1] = 2.0 * x[0] + 2.0 * x[1];
            Ok(())
        }),
        jac: Box::new(|_, v| {
            v.copy_from_slice(&[1.0, 1.0, 2.0, 2.0]);
            Ok(())
        }),
        hess: Box::new(|_, s, _, v| {
            v.copy_from_slice(&[2.0 * s, 0.0, 2.0 * s]);
            Ok(())
        }),
        iterations_seen: 0,
    };
    let sol = ocp_nlp::solve(&mut p, &Options::default()).unwrap();
    report("dependent_equality_constraints_are_regularised", &sol);
    assert!(sol.status.is_success(), "{:?}", sol.status);
    assert!(
        (sol.x[0] - 0.5).abs() < 1e-6 && (sol.x[1] - 0.5).abs() < 1e-6,
        "{:?}",
        sol.x
    );
    // Multipliers are not unique, but lambda1 + 2 lambda2 = -1 must hold.
    assert!(
        (sol.lambda[0] + 2.0 * sol.lambda[1] + 1.0).abs() < 1e-5,
        "{:?}",
        sol.lambda
    );
}

struct Stopper(Dense, usize);
impl ocp_nlp::NlpProblem for Stopper {
    fn n(&self) -> usize {
        self.0.n()
    }
    fn m(&self) -> usize {
        self.0.m()
    }
    fn bounds(&self, a: &mut [f64], b: &mut [f64], c: &mut [f64], d: &mut [f64]) {
        self.0.bounds(a, b, c, d)
    }
    fn initial_point(&self, x: &mut [f64]) {
        self.0.initial_point(x)
    }
    fn objective(&mut self, x: &[f64]) -> ocp_nlp::EvalResult<f64> {
        self.0.objective(x)
    }
    fn gradient(&mut self, x: &[f64], g: &mut [f64]) -> ocp_nlp::EvalResult {
        self.0.gradient(x, g)
    }
    fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> ocp_nlp::EvalResult {
        self.0.constraints(x, g)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.0.jacobian_structure()
    }
    fn jacobian_values(&mut self, x: &[f64], v: &mut [f64]) -> ocp_nlp::EvalResult {
        self.0.jacobian_values(x, v)
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        self.0.hessian_structure()
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        s: f64,
        l: &[f64],
        v: &mut [f64],
    ) -> ocp_nlp::EvalResult {
        self.0.hessian_values(x, s, l, v)
    }
    fn intermediate(&mut self, info: &ocp_nlp::IterationInfo) -> bool {
        info.iter < self.1
    }
}

#[test]
fn user_callback_stops_the_solve() {
    let sol = ocp_nlp::solve(&mut Stopper(hs071(), 3), &Options::default()).unwrap();
    report("user_callback_stops_the_solve", &sol);
    assert_eq!(sol.status, Status::UserStop);
    assert_eq!(sol.stats.iterations, 3);
    assert_eq!(sol.x.len(), 4);
}

#[test]
fn iteration_limit_is_reported() {
    let opts = Options {
        max_iter: 2,
        ..Options::default()
    };
    let sol = ocp_nlp::solve(&mut rosenbrock(), &opts).unwrap();
    report("iteration_limit_is_reported", &sol);
    assert_eq!(sol.status, Status::MaxIterations);
    assert_eq!(sol.stats.iterations, 2);
}

#[test]
fn warm_start_from_the_solution_converges_quickly() {
    let cold = ocp_nlp::solve(&mut hs071(), &Options::default()).unwrap();
    let warm = WarmStart {
        x: cold.x.clone(),
        lambda: cold.lambda.clone(),
        z_l: cold.z_l.clone(),
        z_u: cold.z_u.clone(),
    };
    let opts = Options {
        mu_init: 1e-6,
        ..Options::default()
    };
    let sol = ocp_nlp::solve_warm(&mut hs071(), &opts, &warm).unwrap();
    report("warm_start_from_the_solution_converges_quickly", &sol);
    assert_eq!(sol.status, Status::Solved);
    assert!((sol.objective - cold.objective).abs() < 1e-7);
    assert!(
        sol.stats.iterations < cold.stats.iterations,
        "warm {} vs cold {}",
        sol.stats.iterations,
        cold.stats.iterations
    );
}

#[test]
fn log_goes_to_a_buffer_and_is_silent_by_default() {
    let buf = Arc::new(Mutex::new(String::new()));
    let opts = Options {
        print_level: 5,
        output: Output::Buffer(buf.clone()),
        ..Options::default()
    };
    let sol = ocp_nlp::solve(&mut hs071(), &opts).unwrap();
    report("log_goes_to_a_buffer_and_is_silent_by_default", &sol);
    let log = buf.lock().unwrap().clone();
    assert!(log.contains("iter    objective    inf_pr   inf_du"));
    assert!(log.contains("EXIT: Optimal Solution Found."));
    let lines = log
        .lines()
        .filter(|l| l.trim_start().starts_with(char::is_numeric))
        .count();
    assert_eq!(lines, sol.stats.iterations + 1);
    let quiet = Arc::new(Mutex::new(String::new()));
    let opts = Options {
        output: Output::Buffer(quiet.clone()),
        ..Options::default()
    };
    ocp_nlp::solve(&mut hs071(), &opts).unwrap();
    assert!(quiet.lock().unwrap().is_empty());
}

#[test]
fn invalid_options_and_data_are_typed_errors() {
    let opts = Options {
        tol: -1.0,
        ..Options::default()
    };
    match ocp_nlp::solve(&mut hs071(), &opts) {
        Err(NlpError::InvalidOption { name, .. }) => assert_eq!(name, "tol"),
        other => panic!("{other:?}"),
    }
    let mut p = hs071();
    p.x_l[2] = 6.0;
    assert!(matches!(
        ocp_nlp::solve(&mut p, &Options::default()),
        Err(NlpError::Bounds(BoundError::LowerAboveUpper {
            index: 2,
            ..
        }))
    ));
    let mut p = hs071();
    p.x0[1] = f64::NAN;
    assert!(matches!(
        ocp_nlp::solve(&mut p, &Options::default()),
        Err(NlpError::NonFiniteStart {
            what: "x",
            index: 1
        })
    ));
    let json = serde_json::to_string(&Options::default()).unwrap();
    let back: Options = serde_json::from_str(&json).unwrap();
    assert_eq!(back, Options::default());
}

#[test]
fn evaluation_error_at_the_start_is_a_status() {
    let mut p = rosenbrock();
    p.f = Box::new(|_| Err(nan_error()));
    let sol = ocp_nlp::solve(&mut p, &Options::default()).unwrap();
    report("evaluation_error_at_the_start_is_a_status", &sol);
    assert_eq!(sol.status, Status::EvaluationError);
}

#[test]
fn licq_failure_at_a_single_feasible_point() {
    // Two unit disks touching at (1, 0): the only feasible point, where the constraint
    // gradients (2, 0) and (-2, 0) are parallel (LICQ and MFCQ fail, no multipliers exist).
    let mut p = Dense {
        n: 2,
        m: 2,
        x_l: vec![f64::NEG_INFINITY; 2],
        x_u: vec![f64::INFINITY; 2],
        g_l: vec![f64::NEG_INFINITY; 2],
        g_u: vec![1.0, 1.0],
        x0: vec![0.5, 0.5],
        f: Box::new(|x| Ok(x[0] + x[1])),
        grad: Box::new(|_, g| {
            g.fill(1.0);
            Ok(())
        }),
        g: Box::new(|x, g| {
            g[0] = x[0] * x[0] + x[1] * x[1];
            g[1] = (x[0] - 2.0).powi(2) + x[1] * x[1];
            Ok(())
        }),
        jac: Box::new(|x, v| {
            v.copy_from_slice(&[2.0 * x[0], 2.0 * x[1], 2.0 * (x[0] - 2.0), 2.0 * x[1]]);
            Ok(())
        }),
        hess: Box::new(|_, _, l, v| {
            v.copy_from_slice(&[2.0 * (l[0] + l[1]), 0.0, 2.0 * (l[0] + l[1])]);
            Ok(())
        }),
        iterations_seen: 0,
    };
    let opts = env_opts();
    let sol = ocp_nlp::solve(&mut p, &opts).unwrap();
    report("licq_failure_at_a_single_feasible_point", &sol);
    assert!(sol.status.is_success(), "{:?}", sol.status);
    assert!(
        (sol.x[0] - 1.0).abs() < 1e-3 && sol.x[1].abs() < 1e-3,
        "{:?}",
        sol.x
    );
    assert!((sol.objective - 1.0).abs() < 1e-3);
}

/// Maratos' example: min 2 (x1^2 + x2^2 - 1) - x1 s.t. x1^2 + x2^2 = 1 from a point on the
/// circle; full Newton steps increase both f and theta, so without second-order corrections
/// the line search must backtrack.
fn maratos() -> Dense {
    let t: f64 = 0.8;
    Dense {
        n: 2,
        m: 1,
        x_l: vec![f64::NEG_INFINITY; 2],
        x_u: vec![f64::INFINITY; 2],
        g_l: vec![1.0],
        g_u: vec![1.0],
        x0: vec![t.cos(), t.sin()],
        f: Box::new(|x| Ok(2.0 * (x[0] * x[0] + x[1] * x[1] - 1.0) - x[0])),
        grad: Box::new(|x, g| {
            g[0] = 4.0 * x[0] - 1.0;
            g[1] = 4.0 * x[1];
            Ok(())
        }),
        g: Box::new(|x, g| {
            g[0] = x[0] * x[0] + x[1] * x[1];
            Ok(())
        }),
        jac: Box::new(|x, v| {
            v[0] = 2.0 * x[0];
            v[1] = 2.0 * x[1];
            Ok(())
        }),
        hess: Box::new(|_, s, l, v| {
            v.copy_from_slice(&[4.0 * s + 2.0 * l[0], 0.0, 4.0 * s + 2.0 * l[0]]);
            Ok(())
        }),
        iterations_seen: 0,
    }
}

#[test]
fn second_order_corrections_overcome_the_maratos_effect() {
    let buf = Arc::new(Mutex::new(String::new()));
    let opts = Options {
        print_level: 5,
        output: Output::Buffer(buf.clone()),
        ..Options::default()
    };
    let with = ocp_nlp::solve(&mut maratos(), &opts).unwrap();
    report("maratos_soc", &with);
    assert_eq!(with.status, Status::Solved);
    assert!(
        (with.x[0] - 1.0).abs() < 1e-7 && with.x[1].abs() < 1e-7,
        "{:?}",
        with.x
    );
    // Steps accepted after a correction are tagged with an upper-case H or F in the log.
    let log = buf.lock().unwrap().clone();
    let corrected = log
        .lines()
        .filter(|l| l.len() > 80 && matches!(l.as_bytes()[l.len() - 4], b'H' | b'F'))
        .count();
    assert!(corrected > 0, "no second-order correction in\n{log}");
    let opts = Options {
        max_soc: 0,
        ..Options::default()
    };
    let without = ocp_nlp::solve(&mut maratos(), &opts).unwrap();
    report("maratos_no_soc", &without);
    assert_eq!(without.status, Status::Solved);
    assert!(
        with.stats.n_obj < without.stats.n_obj || with.stats.iterations < without.stats.iterations
    );
}

#[test]
fn wall_time_limit_is_reported() {
    let opts = Options {
        max_wall_time: 1e-9,
        ..Options::default()
    };
    let sol = ocp_nlp::solve(&mut hs071(), &opts).unwrap();
    assert_eq!(sol.status, Status::MaxTime);
}

#[test]
fn scaling_does_not_change_the_solution() {
    // HS071 with the objective multiplied by 1e4: gradient-based scaling brings it back.
    let mut p = hs071();
    let mut f0 = std::mem::replace(&mut p.f, Box::new(|_| Ok(0.0)));
    p.f = Box::new(move |x| f0(x).map(|v| 1e4 * v));
    let mut g0 = std::mem::replace(&mut p.grad, Box::new(|_, _| Ok(())));
    p.grad = Box::new(move |x, g| {
        g0(x, g)?;
        g.iter_mut().for_each(|v| *v *= 1e4);
        Ok(())
    });
    let mut h0 = std::mem::replace(&mut p.hess, Box::new(|_, _, _, _| Ok(())));
    p.hess = Box::new(move |x, s, l, v| h0(x, 1e4 * s, l, v));
    for method in [
        ocp_nlp::ScalingMethod::GradientBased,
        ocp_nlp::ScalingMethod::None,
    ] {
        let opts = Options {
            nlp_scaling_method: method,
            ..Options::default()
        };
        let sol = ocp_nlp::solve(&mut p, &opts).unwrap();
        report("hs071_scaled_1e4", &sol);
        assert!(sol.status.is_success(), "{method:?}: {:?}", sol.status);
        assert!(
            (sol.objective - 1e4 * 17.014017289).abs() < 1e-3,
            "{}",
            sol.objective
        );
        // Multipliers are those of the scaled problem: 1e4 times Ipopt's for HS071.
        assert!(
            (sol.lambda[0] + 1e4 * 0.55229366).abs() < 1e-1,
            "{:?}",
            sol.lambda
        );
    }
}

#[test]
fn all_variables_fixed_and_free_rows() {
    // Every variable fixed: nothing to optimise, the solver must still report the point.
    let mut p = hs071();
    p.x_l = vec![1.0, 4.743, 3.82115, 1.379408];
    p.x_u = p.x_l.clone();
    p.g_l = vec![f64::NEG_INFINITY, f64::NEG_INFINITY];
    p.g_u = vec![f64::INFINITY, f64::INFINITY];
    let sol = ocp_nlp::solve(&mut p, &Options::default()).unwrap();
    assert_eq!(sol.status, Status::Solved);
    assert_eq!(sol.x, vec![1.0, 4.743, 3.82115, 1.379408]);
    // Rows without bounds (free constraints) are carried as unbounded slacks.
    let mut p = hs071();
    p.g_l[0] = f64::NEG_INFINITY;
    let sol = ocp_nlp::solve(&mut p, &Options::default()).unwrap();
    assert_eq!(sol.status, Status::Solved);
    // Without the product constraint the optimum moves: x1 = 1 and sum of squares 40 remain.
    assert!(sol.objective < 17.0140172, "{}", sol.objective);
}

#[test]
fn duplicate_pattern_entries_are_summed() {
    // HS071 with the Jacobian row of the sum of squares given twice as half values, and the
    // Hessian diagonal split into two entries.
    struct Split(Dense);
    impl ocp_nlp::NlpProblem for Split {
        fn n(&self) -> usize {
            4
        }
        fn m(&self) -> usize {
            2
        }
        fn bounds(&self, a: &mut [f64], b: &mut [f64], c: &mut [f64], d: &mut [f64]) {
            self.0.bounds(a, b, c, d)
        }
        fn initial_point(&self, x: &mut [f64]) {
            self.0.initial_point(x)
        }
        fn objective(&mut self, x: &[f64]) -> ocp_nlp::EvalResult<f64> {
            self.0.objective(x)
        }
        fn gradient(&mut self, x: &[f64], g: &mut [f64]) -> ocp_nlp::EvalResult {
            self.0.gradient(x, g)
        }
        fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> ocp_nlp::EvalResult {
            self.0.constraints(x, g)
        }
        fn jacobian_structure(&self) -> Vec<(usize, usize)> {
            let mut s = self.0.jacobian_structure();
            s.extend((0..4).map(|j| (1, j)));
            s
        }
        fn jacobian_values(&mut self, x: &[f64], v: &mut [f64]) -> ocp_nlp::EvalResult {
            self.0.jacobian_values(x, &mut v[..8])?;
            for j in 0..4 {
                v[4 + j] *= 0.5;
                v[8 + j] = v[4 + j];
            }
            Ok(())
        }
        fn hessian_structure(&self) -> Vec<(usize, usize)> {
            let mut s = self.0.hessian_structure();
            // Upper-triangle duplicates of two off-diagonal entries (mirrored, summed).
            s.extend([(0, 1), (2, 3)]);
            s
        }
        fn hessian_values(
            &mut self,
            x: &[f64],
            s: f64,
            l: &[f64],
            v: &mut [f64],
        ) -> ocp_nlp::EvalResult {
            self.0.hessian_values(x, s, l, &mut v[..10])?;
            v[1] *= 0.5;
            v[10] = v[1];
            v[8] *= 0.5;
            v[11] = v[8];
            Ok(())
        }
    }
    let sol = ocp_nlp::solve(&mut Split(hs071()), &Options::default()).unwrap();
    assert_eq!(sol.status, Status::Solved);
    assert!((sol.objective - 17.014017289).abs() < 1e-7);
    assert_eq!(sol.stats.iterations, 8);
}

#[test]
fn empty_problem_after_removing_fixed_variables() {
    // One fixed variable, no constraints: the interior-point problem has dimension zero.
    let mut p = rosenbrock();
    p.x_l = vec![1.0, 2.0];
    p.x_u = vec![1.0, 2.0];
    for choice in [
        ocp_nlp::LinearSolverChoice::SparseLdlt,
        ocp_nlp::LinearSolverChoice::SparseLblt,
        ocp_nlp::LinearSolverChoice::DenseBunchKaufman,
    ] {
        let opts = Options {
            linear_solver: choice,
            ..Options::default()
        };
        let sol = ocp_nlp::solve(&mut p, &opts).unwrap();
        assert_eq!(sol.status, Status::Solved, "{choice:?}");
        assert_eq!(sol.x, vec![1.0, 2.0]);
        assert!((sol.objective - 100.0).abs() < 1e-12);
        // The fixed variables' multipliers balance grad f = (-400, 200) at (1, 2):
        // z_u[0] = 400, z_l[1] = 200.
        assert!(
            (sol.z_u[0] - 400.0).abs() < 1e-9 && (sol.z_l[1] - 200.0).abs() < 1e-9,
            "{:?} {:?}",
            sol.z_l,
            sol.z_u
        );
    }
}
