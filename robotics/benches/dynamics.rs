//! Benchmarks of the 6-axis robot's dynamics on f64: RNEA, CRBA, forward dynamics, and the
//! same inverse dynamics compiled from an `Expr` graph (its DAG size, tape length and
//! evaluation time), with ratios against RNEA on f64 in the same process.
//!
//! Run: `cargo bench -p robotics --bench dynamics`.
#![allow(clippy::needless_range_loop)]

use std::hint::black_box;
use std::time::Instant;

use ocp_ad::{Expr, Function};
use robotics::dynamics::{forward_dynamics, inverse_dynamics, mass_matrix};
use robotics::models::m16ib20;

/// Mean time per call (ns) of `f`, over enough calls to take ~0.3 s.
fn time_ns(mut f: impl FnMut()) -> f64 {
    let mut n = 1usize;
    loop {
        let t = Instant::now();
        for _ in 0..n {
            f();
        }
        let dt = t.elapsed().as_secs_f64();
        if dt > 0.3 {
            return dt * 1e9 / n as f64;
        }
        n *= 2;
    }
}

fn main() {
    let chain = m16ib20().expect("shipped model");
    let q = [0.3, -0.4, 0.5, 0.7, -0.6, 0.9];
    let qd = [0.5, -0.3, 0.8, -1.0, 0.6, 1.2];
    let qdd = [1.0, 0.5, -0.8, 2.0, -1.5, 0.3];
    let t_rnea = time_ns(|| {
        black_box(inverse_dynamics(&chain, black_box(&q), black_box(&qd), black_box(&qdd)).ok());
    });
    let t_crba = time_ns(|| {
        black_box(mass_matrix(&chain, black_box(&q)).ok());
    });
    let t_fd = time_ns(|| {
        black_box(forward_dynamics(&chain, black_box(&q), black_box(&qd), black_box(&qdd)).ok());
    });

    // The inverse dynamics as an expression graph, compiled to a tape.
    let t0 = Instant::now();
    let qs = Expr::symbols("q", 6);
    let qds = Expr::symbols("qd", 6);
    let qdds = Expr::symbols("qdd", 6);
    let tau = inverse_dynamics(&chain, &qs, &qds, &qdds).expect("symbolic RNEA");
    let build = t0.elapsed().as_secs_f64();
    let inputs: Vec<Expr> = qs.iter().chain(&qds).chain(&qdds).cloned().collect();
    let t1 = Instant::now();
    let f = Function::new("rnea", &inputs, &tau).expect("compile");
    let compile = t1.elapsed().as_secs_f64();
    let t2 = Instant::now();
    let jac = f.jacobian().expect("jacobian");
    let jac_time = t2.elapsed().as_secs_f64();
    let x: Vec<f64> = q.iter().chain(&qd).chain(&qdd).copied().collect();
    let mut out = vec![0.0; 6];
    let mut ws = f.workspace::<f64>();
    let t_tape = time_ns(|| {
        f.eval_into(black_box(&x), &mut out, &mut ws).ok();
        black_box(&out);
    });
    let mut jout = vec![0.0; jac.pattern.rows.len()];
    let mut jws = jac.function.workspace::<f64>();
    let t_jac = time_ns(|| {
        jac.function
            .eval_into(black_box(&x), &mut jout, &mut jws)
            .ok();
        black_box(&jout);
    });
    let drives = robotics::models::m16ib20_drives().expect("shipped drives");
    let jerks = Expr::symbols("qddd", 6);
    let torque = drives
        .scaled_motor_torque(&chain, &qs, &qds, &qdds)
        .expect("torque");
    let rate = drives
        .scaled_torque_rate_expr(&chain, &qs, &qds, &qdds, &jerks)
        .expect("torque rate");
    let rate_inputs: Vec<Expr> = inputs.iter().chain(&jerks).cloned().collect();
    let f_rate = Function::new("rate", &rate_inputs, &rate).expect("compile rate");
    let m_expr: Vec<Expr> = mass_matrix(&chain, &qs)
        .expect("symbolic CRBA")
        .into_iter()
        .flatten()
        .collect();

    println!("6-axis robot (M-16iB/20 model), f64, per call:");
    println!(
        "  RNEA  inverse dynamics      {:9.0} ns  (1.00 x RNEA)",
        t_rnea
    );
    println!(
        "  CRBA  mass matrix           {:9.0} ns  ({:.2} x RNEA)",
        t_crba,
        t_crba / t_rnea
    );
    println!(
        "  forward dynamics (CRBA+LDLt){:9.0} ns  ({:.2} x RNEA)",
        t_fd,
        t_fd / t_rnea
    );
    println!("inverse dynamics as an Expr graph:");
    println!("  DAG nodes (tau, 6 outputs)  {:9}", Expr::dag_size(&tau));
    println!(
        "  DAG nodes (M(q), 36 entries){:9}",
        Expr::dag_size(&m_expr)
    );
    println!(
        "  tape instructions           {:9}  registers {}",
        f.n_instructions(),
        f.n_registers()
    );
    println!(
        "  build {:.2} ms, compile {:.2} ms, Jacobian (sym+compile) {:.2} ms",
        build * 1e3,
        compile * 1e3,
        jac_time * 1e3
    );
    println!(
        "  tape eval                   {:9.0} ns  ({:.2} x RNEA)",
        t_tape,
        t_tape / t_rnea
    );
    println!(
        "  scaled motor torque R tau_m: {} DAG nodes; its rate by jvp: {} DAG nodes, {} instructions",
        Expr::dag_size(&torque),
        Expr::dag_size(&rate),
        f_rate.n_instructions()
    );
    println!(
        "  Jacobian: {} nonzeros, {} instructions, eval {:.0} ns ({:.2} x RNEA)",
        jac.pattern.rows.len(),
        jac.function.n_instructions(),
        t_jac,
        t_jac / t_rnea
    );
}
