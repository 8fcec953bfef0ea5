//! The Hock–Schittkowski collection: the transcribed data (f(x*) = f*, x* feasible) and both
//! solvers from the published starts.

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

