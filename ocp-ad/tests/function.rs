//! Compiled functions: evaluation, errors, register reuse, derivatives of a known example.

use ocp_ad::{
    gradient, hessian, jacobian, jvp, vjp, AdError, Dual, Expr, Function, HyperDual, Scalar,
};

fn assert_send_sync<T: Send + Sync>() {}

#[test]
fn function_is_send_sync() {
    assert_send_sync::<Function>();
    assert_send_sync::<ocp_ad::SparseFunction>();
}

fn example() -> (Expr, Expr, Function) {
    let x = Expr::symbol("x");
    let y = Expr::symbol("y");
    let f = (x.sin() * &y + 2.0 * &x).exp() / (1.0 + &y * &y);
    let fun = Function::new("f", &[&x, &y], &[&f, &(&x * &y)]).unwrap();
    (x, y, fun)
}

fn f_ref(x: f64, y: f64) -> f64 {
    (x.sin() * y + 2.0 * x).exp() / (1.0 + y * y)
}

#[test]
fn eval_matches_hand_written() {
    let (_, _, fun) = example();
    assert_eq!((fun.n_in(), fun.n_out()), (2, 2));
    let out = fun.eval(&[0.3, 1.2]).unwrap();
    assert!((out[0] - f_ref(0.3, 1.2)).abs() < 1e-14);
    assert!((out[1] - 0.36).abs() < 1e-15);
    // Reused workspace, many points.
    let mut ws = fun.workspace::<f64>();
    let mut o = [0.0; 2];
    for k in 0..100 {
        let (x, y) = (0.01 * k as f64, 1.0 - 0.02 * k as f64);
        fun.eval_into(&[x, y], &mut o, &mut ws).unwrap();
        assert!((o[0] - f_ref(x, y)).abs() <= 1e-14 * f_ref(x, y).abs());
        assert_eq!(o[1], x * y);
    }
}

#[test]
fn function_can_be_shared_across_threads() {
    let (_, _, fun) = example();
    let fun = std::sync::Arc::new(fun);
    let handles: Vec<_> = (0..2)
        .map(|t| {
            let f = fun.clone();
            std::thread::spawn(move || f.eval(&[0.1 * t as f64, 0.5]).unwrap()[0])
        })
        .collect();
    for (t, h) in handles.into_iter().enumerate() {
        assert!((h.join().unwrap() - f_ref(0.1 * t as f64, 0.5)).abs() < 1e-14);
    }
}

#[test]
fn typed_errors_never_panics() {
    let (x, y, fun) = example();
    assert!(matches!(
        fun.eval(&[1.0]),
        Err(AdError::InputLength {
            expected: 2,
            got: 1,
            ..
        })
    ));
    let mut ws = fun.workspace::<f64>();
    let mut o = [0.0; 3];
    assert!(matches!(
        fun.eval_into(&[1.0, 2.0], &mut o, &mut ws),
        Err(AdError::OutputLength {
            expected: 2,
            got: 3,
            ..
        })
    ));
    let other = Function::new("g", &[&x, &y], &[&(&x + &y), &(&x - &y)]).unwrap();
    let mut ws2 = other.workspace::<f64>();
    let mut o2 = [0.0; 2];
    assert!(matches!(
        fun.eval_into(&[1.0, 2.0], &mut o2, &mut ws2),
        Err(AdError::WorkspaceMismatch { .. })
    ));
    let z = Expr::symbol("zeta");
    let e = Function::new("h", &[&x], &[&x, &(&x * &z)]).unwrap_err();
    assert_eq!(
        e,
        AdError::UnknownSymbol {
            function: "h".into(),
            name: "zeta".into(),
            output: 1
        }
    );
    assert!(e.to_string().contains("zeta"));
    assert!(matches!(
        Function::new("h", &[&x, &(&x + 1.0)], &[&x]),
        Err(AdError::NotASymbol { index: 1, .. })
    ));
    assert!(matches!(
        Function::new("h", &[&x, &x], &[&x]),
        Err(AdError::DuplicateInput {
            first: 0,
            second: 1,
            ..
        })
    ));
}

#[test]
fn outputs_may_be_inputs_or_constants() {
    let x = Expr::symbol("x");
    let f = Function::new("id", &[&x], &[x.clone(), Expr::constant(3.5), x.clone()]).unwrap();
    assert_eq!(f.eval(&[2.0]).unwrap(), vec![2.0, 3.5, 2.0]);
    let empty = Function::new::<Expr, Expr>("e", &[], &[]).unwrap();
    assert!(empty.eval::<f64>(&[]).unwrap().is_empty());
}

#[test]
fn registers_are_reused() {
    let x = Expr::symbol("x");
    let mut e = x.clone();
    for _ in 0..1000 {
        e = e.sin() * &e;
    }
    let f = Function::new("chain", &[&x], &[&e]).unwrap();
    assert_eq!(f.n_instructions(), 2000);
    assert!(f.n_registers() <= 4, "registers: {}", f.n_registers());
    let mut v = 0.7f64;
    for _ in 0..1000 {
        v *= v.sin();
    }
    assert!((f.eval(&[0.7]).unwrap()[0] - v).abs() <= 1e-12 * v.abs());
}

#[test]
fn eval_on_duals_and_expressions() {
    let (_, _, fun) = example();
    let h = 1e-6;
    let d = fun.eval(&[Dual::var(0.3), Dual::new(1.2, 0.0)]).unwrap();
    let fd = (f_ref(0.3 + h, 1.2) - f_ref(0.3 - h, 1.2)) / (2.0 * h);
    assert!((d[0].du - fd).abs() < 1e-7 * fd.abs());
    assert_eq!(d[1].du, 1.2);
    let s = [Expr::symbol("a"), Expr::symbol("b")];
    let e = fun.eval(&s).unwrap();
    assert!((e[0].eval_tree(&s, &[0.3, 1.2]).unwrap() - f_ref(0.3, 1.2)).abs() < 1e-14);
    let hd = fun
        .eval(&[HyperDual::new(0.3, 1.0, 1.0, 0.0), HyperDual::constant(1.2)])
        .unwrap();
    let fdd = (f_ref(0.3 + 1e-4, 1.2) - 2.0 * f_ref(0.3, 1.2) + f_ref(0.3 - 1e-4, 1.2)) / 1e-8;
    assert!((hd[0].e12 - fdd).abs() < 1e-5 * fdd.abs());
    assert_eq!(hd[0].to_f64(), Some(f_ref(0.3, 1.2)));
}

#[test]
fn jacobian_and_hessian_of_the_example() {
    let (_, _, fun) = example();
    let jac = fun.jacobian().unwrap();
    assert_eq!(
        (jac.pattern.nrows, jac.pattern.ncols, jac.pattern.nnz()),
        (2, 2, 4)
    );
    assert_eq!(jac.pattern.cols, vec![0, 0, 1, 1]);
    assert_eq!(jac.pattern.rows, vec![0, 1, 0, 1]);
    let (x, y) = (0.3, 1.2);
    let j = jac.eval_dense(&[x, y]).unwrap();
    let h = 1e-6;
    let dfx = (f_ref(x + h, y) - f_ref(x - h, y)) / (2.0 * h);
    let dfy = (f_ref(x, y + h) - f_ref(x, y - h)) / (2.0 * h);
    assert!((j[0][0] - dfx).abs() < 1e-8 * dfx.abs());
    assert!((j[0][1] - dfy).abs() < 1e-8 * dfy.abs().max(1.0));
    assert_eq!((j[1][0], j[1][1]), (y, x));

    let hess = fun.hessian_of_weighted_sum().unwrap();
    assert_eq!(hess.function.n_in(), 4);
    assert_eq!(hess.pattern.nnz(), 3); // lower triangle of a dense 2x2
    assert!(hess
        .pattern
        .rows
        .iter()
        .zip(&hess.pattern.cols)
        .all(|(r, c)| r >= c));
    // Weights (0, 1): Hessian of x*y is [[0, 1], [1, 0]], lower triangle has (1,0) = 1 only.
    let hv = hess.eval_dense(&[x, y, 0.0, 1.0]).unwrap();
    assert_eq!(hv, vec![vec![0.0, 0.0], vec![1.0, 0.0]]);
    // Weights (2, 0): 2 ∇²f against hyper-duals.
    let hv = hess.eval_dense(&[x, y, 2.0, 0.0]).unwrap();
    let f = |a: HyperDual, b: HyperDual| fun.eval(&[a, b]).unwrap()[0];
    let hxx = f(HyperDual::new(x, 1.0, 1.0, 0.0), HyperDual::constant(y)).e12;
    let hyx = f(
        HyperDual::new(x, 0.0, 1.0, 0.0),
        HyperDual::new(y, 1.0, 0.0, 0.0),
    )
    .e12;
    let hyy = f(HyperDual::constant(x), HyperDual::new(y, 1.0, 1.0, 0.0)).e12;
    assert!((hv[0][0] - 2.0 * hxx).abs() < 1e-12 * hxx.abs());
    assert!((hv[1][0] - 2.0 * hyx).abs() < 1e-12 * hyx.abs().max(1.0));
    assert!((hv[1][1] - 2.0 * hyy).abs() < 1e-12 * hyy.abs().max(1.0));
}

#[test]
fn structural_sparsity_is_exact() {
    let x = Expr::symbols("x", 4);
    // f = x0^2 + x1 x2 + sin(x3): Hessian lower triangle has (0,0), (2,1), (3,3).
    let f = x[0].square() + &x[1] * &x[2] + x[3].sin();
    let h = hessian(&f, &x);
    let p: Vec<(usize, usize)> = h.entries.iter().map(|e| (e.0, e.1)).collect();
    assert_eq!(p, vec![(0, 0), (2, 1), (3, 3)]);
    assert_eq!(h.get(0, 0).as_constant(), Some(2.0));
    // A linear map has a constant Jacobian and an empty Hessian.
    let g = [&x[0] + 2.0 * &x[1], 3.0 * &x[3] - &x[0]];
    let j = jacobian(&g, &x);
    assert_eq!(j.nnz(), 4);
    assert!(j.entries.iter().all(|e| e.2.as_constant().is_some()));
    assert_eq!(hessian(&(&g[0] + &g[1]), &x).nnz(), 0);
    // x - x cancels structurally.
    assert_eq!(
        gradient(&(&x[0] - &x[0] + &x[1]), &x)[0].as_constant(),
        Some(0.0)
    );
}

#[test]
fn jvp_and_vjp_agree_with_jacobian() {
    let x = Expr::symbols("x", 3);
    let y = [
        x[0].sin() * &x[1],
        x[2].exp() + x[0].atan2(&x[2]),
        x[1].powf(1.5),
    ];
    let v = [
        Expr::constant(0.5),
        Expr::constant(-1.0),
        Expr::constant(2.0),
    ];
    let j = jacobian(&y, &x).to_dense();
    let jv = jvp(&y, &x, &v);
    let wj = vjp(&y, &x, &v);
    let pt = [0.4, 1.3, 0.7];
    for i in 0..3 {
        let mut s_jv = 0.0;
        let mut s_wj = 0.0;
        for k in 0..3 {
            let vk = v[k].as_constant().unwrap();
            s_jv += j[i][k].eval_tree(&x, &pt).unwrap() * vk;
            s_wj += j[k][i].eval_tree(&x, &pt).unwrap() * vk;
        }
        assert!((jv[i].eval_tree(&x, &pt).unwrap() - s_jv).abs() < 1e-13);
        assert!((wj[i].eval_tree(&x, &pt).unwrap() - s_wj).abs() < 1e-13);
    }
}

#[test]
fn substitute_and_symbolic_call() {
    let x = Expr::symbol("x");
    let y = Expr::symbol("y");
    let e = x.sin() * &y + &x;
    let s = ocp_ad::substitute(
        std::slice::from_ref(&e),
        std::slice::from_ref(&y),
        &[Expr::constant(0.0)],
    )
    .unwrap();
    assert_eq!(s[0], x); // sin(x) * 0 + x folds to x
    let t = Expr::symbol("t");
    let s = ocp_ad::substitute(
        std::slice::from_ref(&e),
        std::slice::from_ref(&x),
        &[t.square()],
    )
    .unwrap();
    assert_eq!(s[0], t.square().sin() * &y + t.square());
    assert!(ocp_ad::substitute(std::slice::from_ref(&e), std::slice::from_ref(&x), &[]).is_err());
    let f = Function::new("f", &[&x, &y], &[&e]).unwrap();
    let c = f.call(&[t.clone(), Expr::constant(2.0)]).unwrap();
    assert_eq!(c[0], t.sin() * 2.0 + &t);
}

#[test]
fn sparsity_positions_and_column_pointers() {
    let p = ocp_ad::Sparsity {
        nrows: 3,
        ncols: 3,
        rows: vec![0, 2, 1, 0, 2],
        cols: vec![0, 0, 1, 2, 2],
    };
    assert_eq!(p.col_ptrs(), vec![0, 2, 3, 5]);
    assert_eq!(p.position(2, 0), Some(1));
    assert_eq!(p.position(1, 1), Some(2));
    assert_eq!(p.position(2, 2), Some(4));
    assert_eq!(p.position(1, 0), None);
    let unsorted = ocp_ad::Sparsity {
        nrows: 2,
        ncols: 2,
        rows: vec![1, 0],
        cols: vec![1, 0],
    };
    assert_eq!(unsorted.position(0, 0), Some(1));
    assert_eq!(unsorted.position(0, 1), None);
}
