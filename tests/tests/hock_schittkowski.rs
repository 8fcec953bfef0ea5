//! The Hock–Schittkowski collection: the transcribed data (f(x*) = f*, x* feasible) and both
//! solvers from the published starts.

// Index loops read like the KKT formulas.
#![allow(clippy::needless_range_loop)]

use tests::hs::{evaluate, problems, HsProblem, Kind};

/// The worst constraint and bound violation of `x`, relative to the size of the terms.
fn violation(p: &HsProblem, x: &[f64]) -> f64 {
    let (_, g, g_l, g_u) = evaluate(p, x);
    let mut v: f64 = 0.0;
    for i in 0..g.len() {
        let scale = 1.0f64
            .max(g_l[i].abs().min(1e10))
            .max(g_u[i].abs().min(1e10));
        v = v.max((g_l[i] - g[i]).max(g[i] - g_u[i]).max(0.0) / scale);
    }
    for j in 0..x.len() {
        v = v.max((p.x_l[j] - x[j]).max(x[j] - p.x_u[j]).max(0.0));
    }
    v
}

#[test]
fn the_collection_spans_the_problem_classes() {
    let ps = problems();
    assert!(ps.len() >= 45, "{} problems", ps.len());
    for kind in [
        Kind::Unconstrained,
        Kind::Bounds,
        Kind::Equality,
        Kind::Inequality,
        Kind::Mixed,
    ] {
        let count = ps.iter().filter(|p| p.kind() == kind).count();
        assert!(
            count >= 1 || kind == Kind::Unconstrained,
            "{kind:?}: {count}"
        );
    }
    assert!(
        ps.iter()
            .filter(|p| p.note.is_some_and(|n| n.contains("degenerate")))
            .count()
            >= 4
    );
    let mut numbers: Vec<u32> = ps.iter().map(|p| p.number).collect();
    numbers.sort_unstable();
    numbers.dedup();
    assert_eq!(numbers.len(), ps.len(), "a problem is listed twice");
    for n in 1..=30 {
        assert!(numbers.contains(&n), "HS {n} missing");
    }
}

#[test]
fn published_solutions_are_feasible_and_attain_f_star() {
    let mut bad = Vec::new();
    for p in problems() {
        assert_eq!(p.x_star.len(), p.n(), "{}", p.name());
        assert_eq!(p.x_l.len(), p.n(), "{}", p.name());
        assert_eq!(p.x_u.len(), p.n(), "{}", p.name());
        let (f, _, _, _) = evaluate(&p, &p.x_star);
        let f_err = (f - p.f_star).abs() / p.f_star.abs().max(1.0);
        let viol = violation(&p, &p.x_star);
        if !(f_err <= p.data_tol && viol <= 10.0 * p.data_tol) {
            bad.push(format!(
                "{}: f(x*) = {f:.10e}, f* = {:.10e} (rel err {f_err:.1e}), violation {viol:.1e}",
                p.name(),
                p.f_star
            ));
        }
    }
    assert!(bad.is_empty(), "data errors:\n{}", bad.join("\n"));
}

use ocp_nlp::sqp::{SqpHessian, SqpOptions};
use ocp_nlp::{solve, Algorithm, NlpProblem, Options, Solution, SymbolicNlp};

/// A problem where a solver, from the published start, converges to a point other than the
/// published `x*`: a different local optimum (checked by its KKT conditions and the value
/// the solver is known to reach), or a degenerate problem without multipliers.
struct Other {
    number: u32,
    f_other: f64,
    why: &'static str,
}

const fn other(number: u32, f_other: f64, why: &'static str) -> Other {
    Other {
        number,
        f_other,
        why,
    }
}

/// HS 13 has no KKT point at x* (the cusp (1, 0) violates every constraint qualification):
/// solvers approach f* only as far as their tolerances on a non-KKT point allow.
const HS13_TOL: f64 = 1e-2;

/// Where Ipopt-style interior points go (Ipopt itself, CasADi 3.7, reaches the same points:
/// `tests/data/ipopt_hs.json`).
const IPM_OTHER: &[Other] = &[
    other(2, 4.941_229_35, "the start lies in the basin of the local minimum at x1 < 0 on the bound x2 = 1.5"),
    other(20, 40.198_728_5, "local minimum at (-0.5, sqrt(3)/2) on the bound x1 >= -0.5"),
    other(44, -13.0, "bilinear objective: the vertex (0, 0, 3, 0)... family of local minima; f = -13 at (3, 0, 4, 0)"),
    other(55, 20.0 / 3.0, "local minimum x = (1, 2, 0, 0, 0, 2) - 1/3 shifts; exp(x1 x4) makes the polytope problem nonconvex"),
    other(57, 0.030_647_619_0, "local minimum of the least-squares fit on the constraint 0.49 x2 - x1 x2 >= 0.09"),
    other(97, 4.071_24, "bilinear constraints: local minimum with x1 at zero"),
    other(98, 4.071_24, "bilinear constraints: local minimum with x1 at zero"),
];

/// Where the SQP (exact Hessian) goes.
const SQP_OTHER: &[Other] = &[
    other(2, 4.941_229_32, "as the interior point: the basin of the local minimum at x1 < 0"),
    other(16, 23.144_660_9, "local minimum (-0.5, sqrt(0.5)) where x1 + x2^2 >= 0 meets the bound x1 >= -0.5; the start (-2, 1) is projected onto that bound"),
    other(20, 40.198_729_8, "as the interior point: local minimum at (-0.5, sqrt(3)/2)"),
    other(55, 20.0 / 3.0, "as the interior point"),
];

/// Where the SQP with damped BFGS goes, and the two problems it does not solve.
const BFGS_OTHER: &[Other] = &[
    other(16, 23.144_660_9, "as the exact-Hessian SQP"),
    other(20, 40.198_729_8, "as the exact-Hessian SQP"),
    other(55, 20.0 / 3.0, "as the exact-Hessian SQP"),
    other(
        97,
        4.071_246_4,
        "bilinear constraints: local minimum with x1 at zero",
    ),
    other(
        98,
        4.071_246_4,
        "bilinear constraints: local minimum with x1 at zero",
    ),
];
const BFGS_SKIP: &[(u32, &str)] = &[
    (46, "singular minimum (quartic and sextic terms): BFGS converges only linearly, f = 6e-12 after 3000 iterations"),
    (61, "the start x = 0 is a stationary point of the violation (x2, x3 enter squared): without second derivatives the SQP reports local infeasibility"),
];

/// The KKT residuals of `sol` computed from the model (not the solver's own report):
/// (stationarity relative to the gradient, primal violation relative to the Jacobian row,
/// complementarity relative to the multiplier, with sign errors counted in full).
fn kkt(nlp: &mut SymbolicNlp, sol: &Solution) -> (f64, f64, f64) {
    let (n, m) = (nlp.n(), nlp.m());
    let (mut x_l, mut x_u, mut g_l, mut g_u) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; m], vec![0.0; m]);
    nlp.bounds(&mut x_l, &mut x_u, &mut g_l, &mut g_u);
    let x = &sol.x;
    let mut r = vec![0.0; n];
    nlp.gradient(x, &mut r).expect("gradient at the solution");
    let scale = r.iter().fold(1.0f64, |a, v| a.max(v.abs()));
    let mut g = vec![0.0; m];
    nlp.constraints(x, &mut g)
        .expect("constraints at the solution");
    let pattern = nlp.jacobian_structure();
    let mut jac = vec![0.0; pattern.len()];
    nlp.jacobian_values(x, &mut jac)
        .expect("Jacobian at the solution");
    // Row scales (as gradient-based NLP scaling would): violations are relative to them.
    let mut row_scale = vec![1.0f64; m];
    for (k, &(i, j)) in pattern.iter().enumerate() {
        r[j] += jac[k] * sol.lambda[i];
        row_scale[i] = row_scale[i].max(jac[k].abs());
    }
    let mut primal: f64 = 0.0;
    let mut compl: f64 = 0.0;
    for j in 0..n {
        r[j] += sol.z_u[j] - sol.z_l[j];
        primal = primal.max(x_l[j] - x[j]).max(x[j] - x_u[j]);
        compl = compl.max(-sol.z_l[j]).max(-sol.z_u[j]);
        if x_l[j].is_finite() {
            compl = compl.max(sol.z_l[j] * (x[j] - x_l[j]) / sol.z_l[j].abs().max(1.0));
        } else {
            compl = compl.max(sol.z_l[j].abs());
        }
        if x_u[j].is_finite() {
            compl = compl.max(sol.z_u[j] * (x_u[j] - x[j]) / sol.z_u[j].abs().max(1.0));
        } else {
            compl = compl.max(sol.z_u[j].abs());
        }
    }
    for i in 0..m {
        primal = primal.max((g_l[i] - g[i]).max(g[i] - g_u[i]) / row_scale[i]);
        let l = sol.lambda[i];
        if g_l[i] == g_u[i] {
            continue;
        }
        // Ipopt's signs: lambda > 0 at an active upper bound, < 0 at an active lower bound.
        let c = if l > 0.0 {
            if g_u[i].is_finite() {
                l * (g_u[i] - g[i]).abs()
            } else {
                l
            }
        } else if g_l[i].is_finite() {
            -l * (g[i] - g_l[i]).abs()
        } else {
            -l
        };
        compl = compl.max(c / l.abs().max(1.0));
    }
    let stat = r.iter().fold(0.0f64, |a, v| a.max(v.abs())) / scale;
    (stat, primal.max(0.0), compl)
}

fn close(f: f64, target: f64, tol: f64) -> bool {
    (f - target).abs() <= tol * target.abs().max(1.0)
}

/// Solves every problem from its published start and collects what is wrong.
fn check_collection(opts: &Options, others: &[Other], skip: &[(u32, &str)]) -> Vec<String> {
    let mut bad = Vec::new();
    for p in problems() {
        if skip.iter().any(|s| s.0 == p.number) {
            continue;
        }
        let mut nlp = p.nlp().expect("the HS models compile");
        let sol = match solve(&mut nlp, opts) {
            Ok(sol) => sol,
            Err(e) => {
                bad.push(format!("{}: setup error {e}", p.name()));
                continue;
            }
        };
        let reached = sol.status.is_success();
        if p.number == 13 {
            if !(reached && close(sol.objective, p.f_star, HS13_TOL)) {
                bad.push(format!("hs013: {:?} f = {}", sol.status, sol.objective));
            }
            continue;
        }
        if reached && close(sol.objective, p.f_star, 1e-6) {
            continue;
        }
        match others.iter().find(|o| o.number == p.number) {
            Some(o) => {
                let (stat, primal, compl) = kkt(&mut nlp, &sol);
                // The solvers stop on scaled errors (tol 1e-8); unscaled residuals of an
                // Ipopt-style iterate near a bilinear vertex are ~1e-6.
                let kkt_ok = stat <= 1e-5 && primal <= 1e-5 && compl <= 1e-5;
                if !(reached && close(sol.objective, o.f_other, 1e-5) && kkt_ok) {
                    bad.push(format!(
                        "{}: {:?} f = {:.10e}, expected f* = {:.10e} or the other optimum {:.10e} ({}); KKT residuals {stat:.1e} {primal:.1e} {compl:.1e}",
                        p.name(), sol.status, sol.objective, p.f_star, o.f_other, o.why
                    ));
                }
            }
            None => bad.push(format!(
                "{}: {:?} after {} iterations, f = {:.10e}, f* = {:.10e}",
                p.name(),
                sol.status,
                sol.stats.iterations,
                sol.objective,
                p.f_star
            )),
        }
    }
    bad
}

#[test]
fn interior_point_reaches_f_star_from_the_published_starts() {
    let bad = check_collection(&Options::default(), IPM_OTHER, &[]);
    assert!(bad.is_empty(), "interior point:\n{}", bad.join("\n"));
}

#[test]
fn sqp_reaches_f_star_from_the_published_starts() {
    let opts = Options {
        algorithm: Algorithm::Sqp,
        ..Options::default()
    };
    let bad = check_collection(&opts, SQP_OTHER, &[]);
    assert!(bad.is_empty(), "SQP:\n{}", bad.join("\n"));
}

#[test]
fn sqp_with_damped_bfgs_reaches_f_star_from_the_published_starts() {
    let opts = Options {
        algorithm: Algorithm::Sqp,
        sqp: SqpOptions {
            hessian: SqpHessian::DampedBfgs,
            ..SqpOptions::default()
        },
        ..Options::default()
    };
    let bad = check_collection(&opts, BFGS_OTHER, BFGS_SKIP);
    assert!(bad.is_empty(), "SQP (BFGS):\n{}", bad.join("\n"));
}

#[test]
fn sqp_warm_started_from_the_interior_point_solution_finishes_in_a_few_iterations() {
    use ocp_nlp::{solve_warm, WarmStart};
    let sqp = Options {
        algorithm: Algorithm::Sqp,
        ..Options::default()
    };
    let mut slow = Vec::new();
    for p in problems() {
        let mut nlp = p.nlp().expect("the HS models compile");
        let cold = solve(&mut nlp, &Options::default()).expect("valid problem");
        if cold.status != ocp_nlp::Status::Solved || p.number == 13 {
            continue;
        }
        let warm = WarmStart {
            x: cold.x.clone(),
            lambda: cold.lambda.clone(),
            z_l: cold.z_l.clone(),
            z_u: cold.z_u.clone(),
        };
        let sol = solve_warm(&mut nlp, &sqp, &warm).expect("valid warm start");
        // 1e-5: the interior point stops up to ~1e-6 (unscaled) infeasible on HS 97/98,
        // which the SQP then removes, moving f in the sixth digit.
        let same = (sol.objective - cold.objective).abs() <= 1e-5 * cold.objective.abs().max(1.0);
        if !(sol.status.is_success() && same && sol.stats.iterations <= 5) {
            slow.push(format!(
                "{}: {:?} in {} iterations, f = {} vs {}",
                p.name(),
                sol.status,
                sol.stats.iterations,
                sol.objective,
                cold.objective
            ));
        }
    }
    assert!(slow.is_empty(), "{}", slow.join("\n"));
}
