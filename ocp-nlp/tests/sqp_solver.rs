//! The SQP solver on hand-written problems with exact derivatives (no AD).

mod common;

use common::Dense;

use ocp_nlp::sqp::{SqpHessian, SqpOptions};
use ocp_nlp::{
    solve, solve_warm, Algorithm, BoundError, EvalError, EvalResult, NlpError, NlpProblem, Options,
    Status, WarmStart,
};

type F = fn(&[f64]) -> EvalResult<f64>;
type V = fn(&[f64], &mut [f64]) -> EvalResult;
type H = fn(&[f64], f64, &[f64], &mut [f64]) -> EvalResult;

/// The problem data as plain function pointers; boxed into the shared [`Dense`] of
/// `tests/common`.
struct DenseFns {
    n: usize,
    m: usize,
    x_l: Vec<f64>,
    x_u: Vec<f64>,
    g_l: Vec<f64>,
    g_u: Vec<f64>,
    x0: Vec<f64>,
    f: F,
    grad: V,
    g: V,
    jac: V,
    hess: H,
}

impl From<DenseFns> for Dense {
    fn from(d: DenseFns) -> Dense {
        Dense {
            n: d.n,
            m: d.m,
            x_l: d.x_l,
            x_u: d.x_u,
            g_l: d.g_l,
            g_u: d.g_u,
            x0: d.x0,
            f: Box::new(d.f),
            grad: Box::new(d.grad),
            g: Box::new(d.g),
            jac: Box::new(d.jac),
            hess: Box::new(d.hess),
            iterations_seen: 0,
        }
    }
}

const INF: f64 = f64::INFINITY;

fn none(_: &[f64], _: &mut [f64]) -> EvalResult {
    Ok(())
}

/// Hock-Schittkowski 71 (the Ipopt tutorial problem), f* = 17.0140173.
fn hs071() -> Dense {
    Dense::from(DenseFns {
        n: 4,
        m: 2,
        x_l: vec![1.0; 4],
        x_u: vec![5.0; 4],
        g_l: vec![25.0, 40.0],
        g_u: vec![INF, 40.0],
        x0: vec![1.0, 5.0, 5.0, 1.0],
        f: |x| Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]),
        grad: |x, g| {
            g[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
            g[1] = x[0] * x[3];
            g[2] = x[0] * x[3] + 1.0;
            g[3] = x[0] * (x[0] + x[1] + x[2]);
            Ok(())
        },
        g: |x, g| {
            g[0] = x[0] * x[1] * x[2] * x[3];
            g[1] = x.iter().map(|v| v * v).sum();
            Ok(())
        },
        jac: |x, j| {
            j[0] = x[1] * x[2] * x[3];
            j[1] = x[0] * x[2] * x[3];
            j[2] = x[0] * x[1] * x[3];
            j[3] = x[0] * x[1] * x[2];
            for k in 0..4 {
                j[4 + k] = 2.0 * x[k];
            }
            Ok(())
        },
        hess: |x, s, l, h| {
            // order: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3)
            h[0] = s * 2.0 * x[3] + 2.0 * l[1];
            h[1] = s * x[3] + l[0] * x[2] * x[3];
            h[2] = 2.0 * l[1];
            h[3] = s * x[3] + l[0] * x[1] * x[3];
            h[4] = l[0] * x[0] * x[3];
            h[5] = 2.0 * l[1];
            h[6] = s * (2.0 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];
            h[7] = s * x[0] + l[0] * x[0] * x[2];
            h[8] = s * x[0] + l[0] * x[0] * x[1];
            h[9] = 2.0 * l[1];
            Ok(())
        },
    })
}

fn rosenbrock() -> Dense {
    Dense::from(DenseFns {
        n: 2,
        m: 0,
        x_l: vec![-INF; 2],
        x_u: vec![INF; 2],
        g_l: vec![],
        g_u: vec![],
        x0: vec![-1.2, 1.0],
        f: |x| Ok(100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2)),
        grad: |x, g| {
            g[0] = -400.0 * x[0] * (x[1] - x[0] * x[0]) - 2.0 * (1.0 - x[0]);
            g[1] = 200.0 * (x[1] - x[0] * x[0]);
            Ok(())
        },
        g: none,
        jac: none,
        hess: |x, s, _, h| {
            h[0] = s * (1200.0 * x[0] * x[0] - 400.0 * x[1] + 2.0);
            h[1] = s * (-400.0 * x[0]);
            h[2] = s * 200.0;
            Ok(())
        },
    })
}

fn settings(hessian: SqpHessian) -> Options {
    Options {
        algorithm: Algorithm::Sqp,
        sqp: SqpOptions {
            hessian,
            ..SqpOptions::default()
        },
        print_level: if std::env::var_os("SQP_LOG").is_some() {
            5
        } else {
            0
        },
        ..Options::default()
    }
}

const BOTH: [SqpHessian; 2] = [SqpHessian::Exact, SqpHessian::DampedBfgs];

#[test]
fn hs071_reaches_the_published_optimum() {
    for h in BOTH {
        let sol = solve(&mut hs071(), &settings(h)).unwrap();
        assert_eq!(sol.status, Status::Solved, "{h:?}");
        assert!(
            (sol.objective - 17.014_017_3).abs() < 1e-6,
            "{h:?}: {}",
            sol.objective
        );
        let x_star = [1.0, 4.742_999_6, 3.821_149_9, 1.379_408_3];
        for (a, b) in sol.x.iter().zip(x_star) {
            assert!((a - b).abs() < 1e-6, "{h:?}: {:?}", sol.x);
        }
        // Ipopt's multipliers of this problem: lambda = (-0.55229366, 0.16146856), z_l[0] = 1.08787121
        assert!(
            (sol.lambda[0] + 0.552_293_66).abs() < 1e-6,
            "{:?}",
            sol.lambda
        );
        assert!(
            (sol.lambda[1] - 0.161_468_56).abs() < 1e-6,
            "{:?}",
            sol.lambda
        );
        assert!((sol.z_l[0] - 1.087_871_21).abs() < 1e-6, "{:?}", sol.z_l);
        if h == SqpHessian::Exact {
            assert!(sol.stats.iterations <= 15, "{}", sol.stats.iterations);
        }
    }
}

#[test]
fn rosenbrock_from_the_classic_start() {
    for h in BOTH {
        let sol = solve(&mut rosenbrock(), &settings(h)).unwrap();
        assert_eq!(sol.status, Status::Solved, "{h:?}");
        assert!(sol.objective < 1e-14, "{h:?}: {}", sol.objective);
        assert!((sol.x[0] - 1.0).abs() < 1e-6 && (sol.x[1] - 1.0).abs() < 1e-6);
    }
}

#[test]
fn warm_start_at_the_solution_takes_no_steps() {
    let mut p = hs071();
    let cold = solve(&mut p, &settings(SqpHessian::Exact)).unwrap();
    let warm = solve_warm(
        &mut p,
        &settings(SqpHessian::Exact),
        &WarmStart {
            x: cold.x.clone(),
            lambda: cold.lambda.clone(),
            z_l: cold.z_l.clone(),
            z_u: cold.z_u.clone(),
        },
    )
    .unwrap();
    assert_eq!(warm.status, Status::Solved);
    assert!(warm.stats.iterations <= 1, "{}", warm.stats.iterations);
    assert!((warm.objective - cold.objective).abs() < 1e-10);
}

/// x1^2 + x2^2 <= 1 and x1 >= 2 cannot both hold: the l1 violation
/// max(0, x1^2 + x2^2 - 1) + max(0, 2 - x1) has its minimum 1 at (1, 0).
fn infeasible() -> Dense {
    Dense::from(DenseFns {
        n: 2,
        m: 2,
        x_l: vec![-INF; 2],
        x_u: vec![INF; 2],
        g_l: vec![-INF, 2.0],
        g_u: vec![1.0, INF],
        x0: vec![-0.5, 2.0],
        f: |x| Ok(x[0] + x[1]),
        grad: |_, g| {
            g[0] = 1.0;
            g[1] = 1.0;
            Ok(())
        },
        g: |x, g| {
            g[0] = x[0] * x[0] + x[1] * x[1];
            g[1] = x[0];
            Ok(())
        },
        jac: |x, j| {
            j[0] = 2.0 * x[0];
            j[1] = 2.0 * x[1];
            j[2] = 1.0;
            j[3] = 0.0;
            Ok(())
        },
        hess: |_, _, l, h| {
            h[0] = 2.0 * l[0];
            h[1] = 0.0;
            h[2] = 2.0 * l[0];
            Ok(())
        },
    })
}

#[test]
fn infeasible_problem_is_locally_infeasible() {
    for h in BOTH {
        let sol = solve(&mut infeasible(), &settings(h)).unwrap();
        assert_eq!(sol.status, Status::LocallyInfeasible, "{h:?}: {:?}", sol.x);
        let l1 = (sol.g[0] - 1.0).max(0.0) + (2.0 - sol.g[1]).max(0.0);
        assert!(
            (1.0 - 1e-6..=1.01).contains(&l1),
            "{h:?}: l1 violation {l1} at {:?}",
            sol.x
        );
    }
}

#[test]
fn unbounded_problem_diverges() {
    // min -x1 - x2 s.t. x1 - x2 = 0
    let mut p = Dense::from(DenseFns {
        n: 2,
        m: 1,
        x_l: vec![-INF; 2],
        x_u: vec![INF; 2],
        g_l: vec![0.0],
        g_u: vec![0.0],
        x0: vec![0.0, 0.0],
        f: |x| Ok(-x[0] - x[1]),
        grad: |_, g| {
            g[0] = -1.0;
            g[1] = -1.0;
            Ok(())
        },
        g: |x, g| {
            g[0] = x[0] - x[1];
            Ok(())
        },
        jac: |_, j| {
            j[0] = 1.0;
            j[1] = -1.0;
            Ok(())
        },
        hess: |_, _, _, h| {
            h.fill(0.0);
            Ok(())
        },
    });
    for h in BOTH {
        let sol = solve(&mut p, &settings(h)).unwrap();
        assert_eq!(sol.status, Status::Diverging, "{h:?}: {:?}", sol.x);
    }
}

#[test]
fn evaluation_error_at_a_trial_point_is_survived() {
    // min x - 2 ln x: the full Newton step from x = 10 lands at x = -30, outside the domain.
    let mut p = Dense::from(DenseFns {
        n: 1,
        m: 0,
        x_l: vec![-INF],
        x_u: vec![INF],
        g_l: vec![],
        g_u: vec![],
        x0: vec![10.0],
        f: |x| {
            if x[0] <= 0.0 {
                Err(EvalError(format!("ln({}) undefined", x[0])))
            } else {
                Ok(x[0] - 2.0 * x[0].ln())
            }
        },
        grad: |x, g| {
            g[0] = 1.0 - 2.0 / x[0];
            Ok(())
        },
        g: none,
        jac: none,
        hess: |x, s, _, h| {
            h[0] = s * 2.0 / (x[0] * x[0]);
            Ok(())
        },
    });
    for h in BOTH {
        let sol = solve(&mut p, &settings(h)).unwrap();
        assert_eq!(sol.status, Status::Solved, "{h:?}");
        assert!((sol.x[0] - 2.0).abs() < 1e-7, "{h:?}: {:?}", sol.x);
    }
}

#[test]
fn evaluation_error_at_the_start_is_reported() {
    let mut p = rosenbrock();
    p.f = Box::new(|_| Err(EvalError("no".into())));
    let sol = solve(&mut p, &settings(SqpHessian::Exact)).unwrap();
    assert_eq!(sol.status, Status::EvaluationError);
}

#[test]
fn bad_data_is_a_typed_error() {
    let opts = settings(SqpHessian::Exact);
    let mut p = hs071();
    p.x_l[2] = 6.0;
    let err = solve(&mut p, &opts).unwrap_err();
    assert!(
        matches!(
            err,
            NlpError::Bounds(BoundError::LowerAboveUpper { index: 2, .. })
        ),
        "{err}"
    );
    let warm = WarmStart {
        x: vec![1.0; 3],
        lambda: vec![0.0; 2],
        z_l: vec![0.0; 4],
        z_u: vec![0.0; 4],
    };
    let err = solve_warm(&mut hs071(), &opts, &warm).unwrap_err();
    assert!(
        matches!(err, NlpError::DimensionMismatch { what: "x", .. }),
        "{err}"
    );
    let bad = Options {
        sqp: SqpOptions {
            armijo: 0.7,
            ..SqpOptions::default()
        },
        ..opts
    };
    let err = solve(&mut hs071(), &bad).unwrap_err();
    assert!(err.to_string().contains("sqp.armijo"), "{err}");
}

/// Stops after two iterations through the callback.
struct Stopper(Dense, usize);

impl NlpProblem for Stopper {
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
    fn objective(&mut self, x: &[f64]) -> EvalResult<f64> {
        self.0.objective(x)
    }
    fn gradient(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        self.0.gradient(x, g)
    }
    fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        self.0.constraints(x, g)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.0.jacobian_structure()
    }
    fn jacobian_values(&mut self, x: &[f64], v: &mut [f64]) -> EvalResult {
        self.0.jacobian_values(x, v)
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        self.0.hessian_structure()
    }
    fn hessian_values(&mut self, x: &[f64], s: f64, l: &[f64], v: &mut [f64]) -> EvalResult {
        self.0.hessian_values(x, s, l, v)
    }
    fn intermediate(&mut self, _: &ocp_nlp::IterationInfo) -> bool {
        self.1 += 1;
        self.1 < 2
    }
}

#[test]
fn the_callback_stops_the_solve() {
    let mut p = Stopper(rosenbrock(), 0);
    let sol = solve(&mut p, &settings(SqpHessian::Exact)).unwrap();
    assert_eq!(sol.status, Status::UserStop);
    assert_eq!(sol.stats.iterations, 2);
}

#[test]
fn the_log_goes_to_the_buffer() {
    let buf = std::sync::Arc::new(std::sync::Mutex::new(String::new()));
    let opts = Options {
        print_level: 5,
        output: ocp_nlp::Output::Buffer(buf.clone()),
        ..settings(SqpHessian::Exact)
    };
    let sol = solve(&mut hs071(), &opts).unwrap();
    let log = buf.lock().unwrap().clone();
    assert!(log.lines().count() > sol.stats.iterations, "{log}");
    assert!(log.contains("objective"));
}

#[test]
fn an_inconsistent_linearisation_of_a_feasible_problem_is_recovered() {
    // min x2^2 s.t. x1^2 = 1, x1 + x2 = 1, from (0, 0): the linearisation 0 * d1 = 1 has no
    // solution, so the first step comes from elastic mode / restoration. Solutions: (1, 0)
    // with f = 0 and (-1, 2) with f = 4.
    let mut p = Dense::from(DenseFns {
        n: 2,
        m: 2,
        x_l: vec![-INF; 2],
        x_u: vec![INF; 2],
        g_l: vec![1.0, 1.0],
        g_u: vec![1.0, 1.0],
        x0: vec![0.0, 0.0],
        f: |x| Ok(x[1] * x[1]),
        grad: |x, g| {
            g[0] = 0.0;
            g[1] = 2.0 * x[1];
            Ok(())
        },
        g: |x, g| {
            g[0] = x[0] * x[0];
            g[1] = x[0] + x[1];
            Ok(())
        },
        jac: |x, j| {
            j[0] = 2.0 * x[0];
            j[1] = 0.0;
            j[2] = 1.0;
            j[3] = 1.0;
            Ok(())
        },
        hess: |_, s, l, h| {
            h[0] = 2.0 * l[0];
            h[1] = 0.0;
            h[2] = 2.0 * s;
            Ok(())
        },
    });
    for h in BOTH {
        let sol = solve(&mut p, &settings(h)).unwrap();
        assert_eq!(sol.status, Status::Solved, "{h:?}: {:?}", sol.x);
        assert!(sol.constraint_violation < 1e-8, "{h:?}");
        let at_a_solution = (sol.x[0] - 1.0).abs() < 1e-6 && sol.x[1].abs() < 1e-6
            || (sol.x[0] + 1.0).abs() < 1e-6 && (sol.x[1] - 2.0).abs() < 1e-6;
        assert!(at_a_solution, "{h:?}: {:?}", sol.x);
    }
}
