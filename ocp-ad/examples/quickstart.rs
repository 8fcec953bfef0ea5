//! The ocp-ad quick start: build an expression, compile it, evaluate it,
//! and get its sparse Jacobian and the Hessian of a weighted sum of its outputs.
//!
//! Run with `cargo run -p ocp-ad --example quickstart`.

use ocp_ad::{AdError, Dual, Expr, Function};

fn main() -> Result<(), AdError> {
    let x = Expr::symbol("x");
    let y = Expr::symbol("y");
    let f = (x.sin() * &y + 2.0 * &x).exp() / (1.0 + &y * &y);
    println!("f(x, y) = {f}");

    let fun = Function::new("f", &[&x, &y], &[&f, &(&x * &y)])?;
    let out = fun.eval(&[0.3, 1.2])?; // values
    println!(
        "F(0.3, 1.2) = {out:?}  ({} tape instructions)",
        fun.n_instructions()
    );

    let jac = fun.jacobian()?; // sparse Jacobian values + pattern
    println!(
        "Jacobian pattern (row, col): {:?}",
        jac.pattern
            .rows
            .iter()
            .zip(&jac.pattern.cols)
            .collect::<Vec<_>>()
    );
    println!("Jacobian values: {:?}", jac.function.eval(&[0.3, 1.2])?);

    let hess = fun.hessian_of_weighted_sum()?; // lower triangle of ∇²(w0 F0 + w1 F1)
    println!(
        "Hessian pattern (row, col): {:?}",
        hess.pattern
            .rows
            .iter()
            .zip(&hess.pattern.cols)
            .collect::<Vec<_>>()
    );
    println!(
        "Hessian values at w = (1, 0.5): {:?}",
        hess.function.eval(&[0.3, 1.2, 1.0, 0.5])?
    );

    // The same tape runs on dual numbers: directional derivative along (1, 0).
    let d = fun.eval(&[Dual::var(0.3), Dual::new(1.2, 0.0)])?;
    println!("dF/dx by dual numbers: [{}, {}]", d[0].du, d[1].du);

    // Errors are typed, never panics.
    if let Err(e) = fun.eval(&[1.0]) {
        println!("error: {e}");
    }
    Ok(())
}
