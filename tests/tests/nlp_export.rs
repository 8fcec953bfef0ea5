//! The exported NLP DAG (`TranscribedNlp::symbolic_nlp`, read by `scripts/ipopt_nlp.py`) is
//! the NLP ocp-nlp solves: after a JSON round trip, `Function`s rebuilt from its expressions
//! give the same objective, constraints and Jacobian as `TranscribedNlp` at the start point
//! and at a perturbed point, and the bounds and start point are identical.

use ocp_ad::{Expr, Function};
use ocp_core::Ocp;
use ocp_nlp::NlpProblem;
use ocp_transcribe::{first_round, symbolic_nlp_for, NlpDag, SolverOptions, Transcription};
use robotics::wafer::{wafer_case, wafer_ocp};
use thesis::wafer::wafer_options;

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0),
        "{what}: exported {a} vs ocp-nlp {b}"
    );
}

/// Plain interpretation of the node list, as the Python script reads it.
fn eval_nodes(d: &NlpDag, x: &[f64]) -> Vec<f64> {
    use ocp_transcribe::DagNode::*;
    let mut v: Vec<f64> = Vec::with_capacity(d.nodes.len());
    for node in &d.nodes {
        let y = match *node {
            Const(c) => c,
            Var(k) => x[k],
            Neg(a) => -v[a],
            Sin(a) => v[a].sin(),
            Cos(a) => v[a].cos(),
            Tan(a) => v[a].tan(),
            Asin(a) => v[a].asin(),
            Acos(a) => v[a].acos(),
            Atan(a) => v[a].atan(),
            Sinh(a) => v[a].sinh(),
            Cosh(a) => v[a].cosh(),
            Tanh(a) => v[a].tanh(),
            Exp(a) => v[a].exp(),
            Ln(a) => v[a].ln(),
            Sqrt(a) => v[a].sqrt(),
            Abs(a) => v[a].abs(),
            Sign(a) => {
                if v[a] > 0.0 {
                    1.0
                } else if v[a] < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            }
            Add(a, b) => v[a] + v[b],
            Sub(a, b) => v[a] - v[b],
            Mul(a, b) => v[a] * v[b],
            Div(a, b) => v[a] / v[b],
            Pow(a, b) => v[a].powf(v[b]),
            Atan2(a, b) => v[a].atan2(v[b]),
            Min(a, b) => v[a].min(v[b]),
            Max(a, b) => v[a].max(v[b]),
            Powi(a, k) => v[a].powi(k),
            Select(c, a, b) => {
                if v[c] > 0.0 {
                    v[a]
                } else {
                    v[b]
                }
            }
        };
        v.push(y);
    }
    v
}

/// Exports the first-round NLP of `ocp`, reads it back and compares it with the NLP.
fn check(ocp: &Ocp, knots: usize, opts: &SolverOptions, name: &str) {
    let model = ocp.build().expect("model");
    let (mut nlp, nlp_opts) =
        first_round(&model, &Transcription::chebyshev_lobatto(knots), opts).expect("NLP");
    let dag = symbolic_nlp_for(&nlp, &nlp_opts, name).expect("export");
    let text = serde_json::to_string(&dag).expect("JSON");
    let back = NlpDag::from_json(&text).expect("read back");
    assert_eq!(back, dag, "{name}: JSON round trip");
    assert_eq!(back.tol, nlp_opts.tol);
    assert_eq!(back.obj_scaling_factor, nlp_opts.obj_scaling_factor);

    let (n, m) = (nlp.n(), nlp.m());
    assert_eq!((back.n, back.m), (n, m));
    let (mut x_l, mut x_u, mut g_l, mut g_u) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; m], vec![0.0; m]);
    nlp.bounds(&mut x_l, &mut x_u, &mut g_l, &mut g_u);
    assert_eq!(back.x_l, x_l, "{name}: x_L");
    assert_eq!(back.x_u, x_u, "{name}: x_U");
    assert_eq!(back.g_l, g_l, "{name}: g_L");
    assert_eq!(back.g_u, g_u, "{name}: g_U");
    let mut x0 = vec![0.0; n];
    nlp.initial_point(&mut x0);
    assert_eq!(back.x0, x0, "{name}: x0");

    let (x, f, g) = back.to_exprs().expect("expressions");
    let mut outs: Vec<Expr> = vec![f];
    outs.extend(g);
    let fun = Function::new("exported", &x, &outs).expect("compile");
    let jac = Function::new("exported_g", &x, &outs[1..])
        .expect("compile g")
        .jacobian()
        .expect("Jacobian");
    // The start point and a perturbed one (inside the bounds' scale, away from symmetric
    // guesses that could hide a swapped variable).
    let x1: Vec<f64> = x0
        .iter()
        .enumerate()
        .map(|(i, &v)| v + 0.05 * ((i as f64 * 0.7).sin()) * v.abs().max(0.1))
        .collect();
    for (label, pt) in [("x0", &x0), ("perturbed", &x1)] {
        let y = fun.eval(pt).expect("eval");
        let nodes = eval_nodes(&back, pt);
        let f_ours = nlp.objective(pt).expect("objective");
        close(y[0], f_ours, &format!("{name} f at {label}"));
        close(
            nodes[back.f],
            f_ours,
            &format!("{name} f (nodes) at {label}"),
        );
        let mut g_ours = vec![0.0; m];
        nlp.constraints(pt, &mut g_ours).expect("constraints");
        for r in 0..m {
            close(y[1 + r], g_ours[r], &format!("{name} g[{r}] at {label}"));
            close(
                nodes[back.g[r]],
                g_ours[r],
                &format!("{name} g[{r}] (nodes) at {label}"),
            );
        }
        // Jacobians as dense matrices (the patterns may differ in explicit zeros).
        let mut dense_ours = vec![0.0; n * m];
        let pat = nlp.jacobian_structure();
        let mut vals = vec![0.0; pat.len()];
        nlp.jacobian_values(pt, &mut vals).expect("Jacobian");
        for (&(r, c), v) in pat.iter().zip(&vals) {
            dense_ours[r * n + c] += v;
        }
        let mut dense_exp = vec![0.0; n * m];
        let jv = jac.function.eval(pt).expect("Jacobian eval");
        for ((&r, &c), v) in jac.pattern.rows.iter().zip(&jac.pattern.cols).zip(&jv) {
            dense_exp[r * n + c] += v;
        }
        for (k, (a, b)) in dense_exp.iter().zip(&dense_ours).enumerate() {
            // Derivatives of differently ordered sums agree to rounding, not bit for bit.
            assert!(
                (a - b).abs() <= 1e-10 * a.abs().max(b.abs()).max(1.0),
                "{name} dg[{}]/dx[{}] at {label}: {a} vs {b}",
                k / n,
                k % n
            );
        }
    }
}

#[test]
fn wafer_case_1_export_is_the_same_nlp() {
    let (q0, qf) = wafer_case(1).expect("case");
    let ocp = wafer_ocp(q0, qf, 0.0).expect("wafer").ocp;
    check(&ocp, 20, &wafer_options(false), "wafer1");
}

/// Parameters, a free initial and final time, a derivative pseudo-state, start/end path
/// constraints, a Lagrange and a Mayer cost, and check points (interpolated inputs).
#[test]
fn parametric_free_time_export_is_the_same_nlp() {
    let mut ocp = Ocp::new("cart");
    let [x, v] = ocp.states(["x", "v"]);
    let u = ocp.control("u");
    let k = ocp.parameter("k");
    ocp.bounds(&k, 0.5..=2.0);
    let tf = ocp.free_final_time(1.5..=5.0, 2.0);
    let t0 = ocp.free_initial_time(-1.0..=1.0, 0.0);
    ocp.dynamics([v.clone(), &k * &u - 0.1 * v.sin()]);
    ocp.bounds(&u, -1.0..=1.0);
    let du = ocp.der(&u);
    ocp.bounds(&du, -5.0..=5.0);
    ocp.path(&(&x * &x + &v * &v), ..=4.0);
    ocp.initial([(&v - &u, -0.5..=0.5)]);
    ocp.point(1.0, &u, -0.2..=0.2);
    ocp.initial([(&x, 0.0), (&v, 0.0)]);
    ocp.final_([(&x, 1.0), (&v, 0.0)]);
    ocp.minimize(&tf - &t0 + 0.1 * &k * &k);
    ocp.minimize_integral(0.01 * &u * &u + 0.001 * (1.0 + &du * &du).sqrt().exp());
    let opts = SolverOptions {
        check_points: 2,
        ..Default::default()
    };
    check(&ocp, 9, &opts, "cart");
}
