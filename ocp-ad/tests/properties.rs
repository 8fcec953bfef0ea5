//! Property tests on random expression DAGs over all elementary functions.
//!
//! A random "recipe" (a list of operations on earlier nodes) is evaluated generically over
//! `Scalar`: on `f64` (reference values), `Dual` (forward mode), `HyperDual` (exact second
//! derivatives) and `Expr` (the graph that is compiled and differentiated symbolically).
//! Arguments are mapped into the domains of the functions (`ln(a² + 0.5)`,
//! `asin(0.9 tanh a)`, ...), and large intermediate values are squashed with `tanh`, so every
//! case is finite; points near a kink (abs, sign, min, max, select, the atan2 cut) are skipped
//! for finite differences.

#![allow(clippy::needless_range_loop)] // index loops mirror the matrix notation

use ocp_ad::{
    gradient, hessian, jacobian, jvp, substitute, vjp, Dual, Expr, Function, HyperDual, Scalar,
};
use proptest::prelude::*;

#[derive(Clone, Debug)]
struct Step {
    op: u8,
    a: usize,
    b: usize,
    c: usize,
    n: i32,
    k: f64,
}

const N_OPS: u8 = 28;

#[derive(Clone, Debug)]
struct Recipe {
    n_in: usize,
    steps: Vec<Step>,
    /// Indices of nodes used as outputs.
    outputs: Vec<usize>,
}

fn recipe() -> impl Strategy<Value = (Recipe, Vec<f64>)> {
    (1usize..=3, 1usize..=24).prop_flat_map(|(n_in, n_steps)| {
        let step = (
            0..N_OPS,
            any::<usize>(),
            any::<usize>(),
            any::<usize>(),
            -2i32..=3,
            -2.0f64..2.0,
        )
            .prop_map(|(op, a, b, c, n, k)| Step { op, a, b, c, n, k });
        (
            prop::collection::vec(step, n_steps),
            prop::collection::vec(any::<usize>(), 1..=3),
            prop::collection::vec(-1.5f64..1.5, n_in),
        )
            .prop_map(move |(steps, outs, x)| {
                let total = n_in + steps.len();
                let outputs = outs.iter().map(|o| o % total).collect();
                (
                    Recipe {
                        n_in,
                        steps,
                        outputs,
                    },
                    x,
                )
            })
    })
}

/// Evaluate the recipe; `squash[i]` applies tanh to node `i`. Returns all node values.
fn run<T: Scalar>(r: &Recipe, x: &[T], squash: &[bool]) -> Vec<T> {
    let mut v: Vec<T> = x.to_vec();
    for (i, s) in r.steps.iter().enumerate() {
        let m = v.len();
        let (a, b, c) = (&v[s.a % m], &v[s.b % m], &v[s.c % m]);
        let q = || a.square() + 0.5; // > 0
        let e = match s.op {
            0 => a.sin(),
            1 => a.cos(),
            2 => a.tanh().tan(),
            3 => (a.tanh() * 0.9).asin(),
            4 => (a.tanh() * 0.9).acos(),
            5 => a.atan(),
            6 => a.sinh(),
            7 => a.cosh(),
            8 => a.tanh(),
            9 => a.exp(),
            10 => q().ln(),
            11 => q().sqrt(),
            12 => a.abs(),
            13 => a.sign() * b.clone(),
            14 => {
                if s.n < 0 {
                    q().powi(s.n)
                } else {
                    a.powi(s.n)
                }
            }
            15 => q().powf(s.k),
            16 => q().pow(&b.sin()),
            17 => a.clone() + b.clone(),
            18 => a.clone() - b.clone(),
            19 => a.clone() * b.clone(),
            20 => a.clone() / (b.square() + 0.5),
            21 => a.atan2(b),
            22 => a.min(b),
            23 => a.max(b),
            24 => T::select(c, a, b),
            25 => a.clone() * s.k,
            26 => a.clone() + s.k,
            _ => -a.clone(),
        };
        let e = if squash[i] { e.tanh() } else { e };
        v.push(e);
    }
    v
}

/// Squash flags so that all f64 node values stay below 10 in magnitude, and the distance of
/// the point to the nearest kink.
fn prepare(r: &Recipe, x: &[f64]) -> (Vec<bool>, f64) {
    let mut squash = vec![false; r.steps.len()];
    for i in 0..r.steps.len() {
        let v = run(r, x, &squash);
        if !v[r.n_in + i].is_finite() || v[r.n_in + i].abs() > 10.0 {
            squash[i] = true;
        }
    }
    let v = run(r, x, &squash);
    let mut margin = f64::INFINITY;
    let mut singular = false;
    for (i, s) in r.steps.iter().enumerate() {
        let m = r.n_in + i;
        let (a, b, c) = (v[s.a % m], v[s.b % m], v[s.c % m]);
        let d = match s.op {
            12 | 13 => a.abs(),
            21 => {
                let r = a.hypot(b);
                // atan2 is undefined at the origin (its value depends on signed zeros, which
                // simplification does not preserve).
                singular |= r < 1e-9;
                if b < 0.0 {
                    a.abs().min(r)
                } else {
                    r
                }
            }
            22 | 23 => (a - b).abs(),
            24 => c.abs(),
            _ => f64::INFINITY,
        };
        margin = margin.min(d);
    }
    (squash, if singular { -1.0 } else { margin })
}

fn outputs_of<T: Scalar>(r: &Recipe, x: &[T], squash: &[bool]) -> Vec<T> {
    let v = run(r, x, squash);
    r.outputs.iter().map(|&o| v[o].clone()).collect()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * (1.0 + a.abs().max(b.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn tape_jacobian_hessian_agree_with_references((r, x) in recipe()) {
        let (squash, margin) = prepare(&r, &x);
        prop_assume!(margin >= 0.0);
        let n = r.n_in;
        let m = r.outputs.len();
        let syms = Expr::symbols("x", n);
        let y = outputs_of(&r, &syms, &squash);
        let f = Function::new("f", &syms, &y).unwrap();

        // Values: tape = tree walk = direct f64 evaluation.
        let y_ref = outputs_of(&r, &x, &squash);
        let y_tape = f.eval(&x).unwrap();
        for k in 0..m {
            let tree = y[k].eval_tree(&syms, &x).unwrap();
            prop_assert!(close(y_tape[k], y_ref[k], 1e-12), "tape {} vs ref {}", y_tape[k], y_ref[k]);
            prop_assert!(close(tree, y_ref[k], 1e-12), "tree {} vs ref {}", tree, y_ref[k]);
        }

        // Jacobian: symbolic = duals (forward mode, one seed per input) = central differences.
        let jac = f.jacobian().unwrap();
        let jd = jac.eval_dense(&x).unwrap();
        let smooth = margin > 1e-3;
        for j in 0..n {
            let xd: Vec<Dual> = (0..n).map(|i| Dual::new(x[i], if i == j { 1.0 } else { 0.0 })).collect();
            let yd = f.eval(&xd).unwrap();
            let h = 1e-6;
            let mut xp = x.clone();
            let mut xm = x.clone();
            xp[j] += h;
            xm[j] -= h;
            let (yp, ym) = (f.eval(&xp).unwrap(), f.eval(&xm).unwrap());
            for k in 0..m {
                prop_assert!(close(jd[k][j], yd[k].du, 1e-10), "J[{k}][{j}] sym {} dual {}", jd[k][j], yd[k].du);
                if yd[k].du.abs() > 1e-12 {
                    prop_assert!(jac.pattern.position(k, j).is_some(), "J[{k}][{j}] nonzero outside pattern");
                }
                if smooth {
                    let fd = (yp[k] - ym[k]) / (2.0 * h);
                    prop_assert!(close(jd[k][j], fd, 1e-5), "J[{k}][{j}] sym {} fd {}", jd[k][j], fd);
                }
            }
        }

        // jvp (forward) columns and vjp (reverse) rows agree with the Jacobian.
        for j in 0..n {
            let v: Vec<Expr> = (0..n).map(|i| Expr::constant(f64::from(u8::from(i == j)))).collect();
            let col = ocp_ad::jvp(&y, &syms, &v);
            for k in 0..m {
                let c = col[k].eval_tree(&syms, &x).unwrap();
                prop_assert!(close(c, jd[k][j], 1e-10), "jvp ({k},{j}) {} vs {}", c, jd[k][j]);
            }
        }
        for k in 0..m {
            let w: Vec<Expr> = (0..m).map(|i| Expr::constant(f64::from(u8::from(i == k)))).collect();
            let row = ocp_ad::vjp(&y, &syms, &w);
            for j in 0..n {
                let c = row[j].eval_tree(&syms, &x).unwrap();
                prop_assert!(close(c, jd[k][j], 1e-10), "vjp ({k},{j}) {} vs {}", c, jd[k][j]);
            }
        }

        // Hessian of sum_k w_k y_k: symbolic (lower) = hyper-duals = FD of the gradient;
        // the full symbolic Hessian is symmetric.
        let w: Vec<f64> = (0..m).map(|k| 0.5 + 0.7 * k as f64).collect();
        let hess = f.hessian_of_weighted_sum().unwrap();
        let xw: Vec<f64> = x.iter().chain(&w).copied().collect();
        let hl = hess.eval_dense(&xw).unwrap();
        let lag: Expr = y.iter().zip(&w).map(|(yk, wk)| yk * *wk).sum();
        let g = gradient(&lag, &syms);
        let gf = Function::new("g", &syms, &g).unwrap();
        let hfull = Function::new("h", &syms, &jacobian(&g, &syms).values()).unwrap();
        let hfull_p = jacobian(&g, &syms).pattern();
        let hv = hfull.eval(&x).unwrap();
        let mut hdense = vec![vec![0.0; n]; n];
        for (k, v) in hv.iter().enumerate() {
            hdense[hfull_p.rows[k]][hfull_p.cols[k]] = *v;
        }
        for i in 0..n {
            for j in 0..=i {
                prop_assert!(close(hdense[i][j], hdense[j][i], 1e-10), "H not symmetric at ({i},{j})");
                prop_assert!(close(hdense[i][j], hl[i][j], 1e-12));
                let xh: Vec<HyperDual> = (0..n)
                    .map(|l| HyperDual::new(x[l], f64::from(u8::from(l == i)), f64::from(u8::from(l == j)), 0.0))
                    .collect();
                let yh = f.eval(&xh).unwrap();
                let hd: f64 = yh.iter().zip(&w).map(|(v, wk)| v.e12 * wk).sum();
                prop_assert!(close(hl[i][j], hd, 1e-9), "H[{i}][{j}] sym {} hyperdual {}", hl[i][j], hd);
                if hd.abs() > 1e-12 {
                    prop_assert!(hess.pattern.position(i, j).is_some(), "H[{i}][{j}] nonzero outside pattern");
                }
                if smooth {
                    let h = 1e-6;
                    let mut xp = x.clone();
                    let mut xm = x.clone();
                    xp[j] += h;
                    xm[j] -= h;
                    let fd = (gf.eval(&xp).unwrap()[i] - gf.eval(&xm).unwrap()[i]) / (2.0 * h);
                    prop_assert!(close(hl[i][j], fd, 1e-5), "H[{i}][{j}] sym {} fd {}", hl[i][j], fd);
                }
            }
        }
    }

    #[test]
    fn building_twice_gives_the_same_nodes((r, x) in recipe()) {
        let (squash, _) = prepare(&r, &x);
        let syms = Expr::symbols("x", r.n_in);
        let a = run(&r, &syms, &squash);
        let b = run(&r, &syms, &squash);
        for (p, q) in a.iter().zip(&b) {
            prop_assert_eq!(p, q);
            prop_assert_eq!(p.id(), q.id());
        }
        // Derivative graphs are hash-consed too.
        prop_assert_eq!(gradient(&a[a.len() - 1], &syms), gradient(&b[b.len() - 1], &syms));
    }

    #[test]
    fn hessian_rows_pruned_to_the_lower_triangle_are_the_full_sweep_entries((r, x) in recipe()) {
        // `hessian` sweeps row i only over nodes that reach x_0..x_i; the entries must be the
        // very nodes a full reverse sweep of the gradient gives (hash-consing: same node).
        let (squash, _) = prepare(&r, &x);
        let syms = Expr::symbols("x", r.n_in);
        let y = outputs_of(&r, &syms, &squash);
        let w = Expr::symbols("w", y.len());
        let l: Expr = y.iter().zip(&w).map(|(yk, wk)| yk * wk).sum();
        // Keep the gradient alive, so that `hessian` builds on the same nodes (ids order the
        // operands of commutative operations, so rebuilt nodes could differ in form).
        let g = gradient(&l, &syms);
        let h = hessian(&l, &syms);
        let full = jacobian(&g, &syms);
        let lower: Vec<_> = full.entries.iter().filter(|e| e.0 >= e.1).cloned().collect();
        prop_assert_eq!(h.entries.len(), lower.len());
        for (p, q) in h.entries.iter().zip(&lower) {
            prop_assert_eq!((p.0, p.1), (q.0, q.1));
            prop_assert_eq!(&p.2, &q.2);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn nested_jvp_and_weighted_vjp_agree_with_hyper_duals(
        (r, x) in recipe(),
        dirs in prop::collection::vec(-1.0f64..1.0, 6),
    ) {
        // Random directions u, v and weights w: jvp gives ∇y·u, jvp of that gives uᵀ∇²y v
        // (forward over forward, as the torque-rate models use it), vjp gives wᵀJ; the
        // hyper-dual x + u ε₁ + v ε₂ carries ∇y·u, ∇y·v and uᵀ∇²y v.
        let (squash, margin) = prepare(&r, &x);
        prop_assume!(margin >= 0.0);
        let n = r.n_in;
        let (u, v) = (&dirs[..n], &dirs[3..3 + n]);
        let syms = Expr::symbols("x", n);
        let y = outputs_of(&r, &syms, &squash);
        let m = y.len();
        let w: Vec<f64> = (0..m).map(|k| 0.3 + 0.4 * k as f64).collect();
        let consts = |a: &[f64]| a.iter().map(|&c| Expr::constant(c)).collect::<Vec<_>>();
        let du = jvp(&y, &syms, &consts(u));
        let duv = jvp(&du, &syms, &consts(v));
        let wj = vjp(&y, &syms, &consts(&w));
        let xh: Vec<HyperDual> = (0..n).map(|i| HyperDual::new(x[i], u[i], v[i], 0.0)).collect();
        let yh = outputs_of(&r, &xh, &squash);
        for k in 0..m {
            let d1 = du[k].eval_tree(&syms, &x).unwrap();
            prop_assert!(close(d1, yh[k].e1, 1e-10), "jvp {k}: {} vs {}", d1, yh[k].e1);
            let d2 = duv[k].eval_tree(&syms, &x).unwrap();
            prop_assert!(close(d2, yh[k].e12, 1e-9), "jvp of jvp {k}: {} vs {}", d2, yh[k].e12);
        }
        let wjv: f64 = wj.iter().zip(v).map(|(g, vi)| g.eval_tree(&syms, &x).unwrap() * vi).sum();
        let reference: f64 = yh.iter().zip(&w).map(|(yk, wk)| yk.e2 * wk).sum();
        prop_assert!(close(wjv, reference, 1e-10), "wᵀJv {} vs {}", wjv, reference);
    }

    #[test]
    fn substitute_is_evaluation_at_the_substituted_point(
        (r, x) in recipe(),
        shift in -0.5f64..0.5,
    ) {
        // x_0 -> x_0 / 2 + shift: the substituted graph at x is the original at that point.
        let mut xs = x.clone();
        xs[0] = x[0] * 0.5 + shift;
        let (squash, margin) = prepare(&r, &xs);
        prop_assume!(margin >= 0.0);
        let syms = Expr::symbols("x", r.n_in);
        let y = outputs_of(&r, &syms, &squash);
        let to = [&syms[0] * 0.5 + shift];
        let ys = substitute(&y, &syms[..1], &to).unwrap();
        let reference = outputs_of(&r, &xs, &squash);
        for k in 0..y.len() {
            let v = ys[k].eval_tree(&syms, &x).unwrap();
            prop_assert!(close(v, reference[k], 1e-12), "output {k}: {} vs {}", v, reference[k]);
        }
        // Substituting the symbols by themselves rebuilds nothing.
        prop_assert_eq!(substitute(&y, &syms, &syms).unwrap(), y);
    }

    #[test]
    fn symbolic_call_is_the_tape_on_expressions((r, x) in recipe()) {
        // `Function::call` runs the tape on expressions (fused instructions included): its
        // graph, walked or compiled again, computes what the tape computes.
        let (squash, margin) = prepare(&r, &x);
        prop_assume!(margin >= 0.0);
        let syms = Expr::symbols("x", r.n_in);
        let y = outputs_of(&r, &syms, &squash);
        let f = Function::new("f", &syms, &y).unwrap();
        let z = Expr::symbols("z", r.n_in);
        let called = f.call(&z).unwrap();
        let again = Function::new("g", &z, &called).unwrap();
        let (direct, recompiled) = (f.eval(&x).unwrap(), again.eval(&x).unwrap());
        for k in 0..y.len() {
            let walked = called[k].eval_tree(&z, &x).unwrap();
            prop_assert!(close(walked, direct[k], 1e-13), "output {k}: {} vs {}", walked, direct[k]);
            prop_assert!(close(recompiled[k], direct[k], 1e-13));
        }
    }
}

#[test]
fn heavy_sharing_compiles_to_linear_tapes() {
    // x_{k+1} = sin(x_k) x_k, 1000 steps: 2000 DAG nodes; as a tree it would have 2^1000.
    let steps = 1000;
    let x = Expr::symbol("x");
    let mut e = x.clone();
    for _ in 0..steps {
        e = e.sin() * &e;
    }
    assert_eq!(Expr::dag_size(std::slice::from_ref(&e)), 2 * steps + 1);
    let f = Function::new("chain", &[&x], &[&e]).unwrap();
    assert_eq!(f.n_instructions(), 2 * steps);
    let jac = f.jacobian().unwrap();
    let hess = f.hessian_of_weighted_sum().unwrap();
    let (nj, nh) = (
        jac.function.n_instructions(),
        hess.function.n_instructions(),
    );
    // Linear bounds: a fixed number of instructions per step (measured 4 and 11 here).
    assert!(nj <= 6 * steps, "jacobian tape {nj}");
    assert!(nh <= 15 * steps, "hessian tape {nh}");
    // The derivative graphs themselves are linear too (measured 7 and 22 nodes per step, the chain itself included).
    let g = gradient(&e, std::slice::from_ref(&x));
    let h = ocp_ad::hessian(&e, std::slice::from_ref(&x));
    let (sg, sh) = (Expr::dag_size(&g), Expr::dag_size(&h.values()));
    eprintln!("derivative DAGs: gradient {sg} hessian {sh} nodes");
    assert!(
        sg <= 8 * steps && sh <= 25 * steps,
        "gradient {sg}, hessian {sh} nodes"
    );
    // And the derivatives are right: dual numbers through the same chain.
    let mut d = Dual::var(2.0);
    let mut hd = HyperDual::new(2.0, 1.0, 1.0, 0.0);
    for _ in 0..steps {
        d = d.sin() * d;
        hd = hd.sin() * hd;
    }
    let j = jac.function.eval(&[2.0]).unwrap()[0];
    let h = hess.function.eval(&[2.0, 1.0]).unwrap()[0];
    eprintln!("tapes: jac {nj} hess {nh}; d = {} d2 = {}", d.du, hd.e12);
    assert!(d.du.abs() > 1e-8 && hd.e12.abs() > 1e-8);
    assert!(
        (j - d.du).abs() <= 1e-10 * d.du.abs().max(1e-300),
        "{j} vs {}",
        d.du
    );
    assert!(
        (h - hd.e12).abs() <= 1e-10 * hd.e12.abs().max(1e-300),
        "{h} vs {}",
        hd.e12
    );
}
