//! Benchmark: forward kinematics of a 6-joint serial chain (a product of rotation matrices)
//! and its Jacobian, compiled tape against the same code hand-written in Rust, plus the time to
//! build and compile the Jacobian and the Lagrangian Hessian.
//!
//! Outputs of the kinematics: end-effector position `p` (3) and orientation `R` (9), as
//! functions of the joint angles `q` (6). Baselines in the same process:
//! * value: the generic kinematics code run on `f64` (the hand-written function);
//! * Jacobian: a hand-written geometric Jacobian (`∂p/∂q_i = ω_i × (p - o_i)`,
//!   `∂R/∂q_i = [ω_i]× R`), and the generic code on `Dual` (6 forward sweeps).
//!
//! Run with `cargo bench -p ocp-ad --bench kinematics`.

use std::hint::black_box;
use std::time::Instant;

use ocp_ad::linalg::{Mat3, Vec3};
use ocp_ad::{Dual, Expr, Function, Scalar};

const AXES: [usize; 6] = [2, 1, 1, 0, 1, 0];
const LINKS: [[f64; 3]; 6] = [
    [0.0, 0.0, 0.3],
    [0.0, 0.0, 0.4],
    [0.35, 0.0, 0.0],
    [0.1, 0.0, 0.0],
    [0.0, 0.0, 0.08],
    [0.05, 0.0, 0.0],
];

fn rot<T: Scalar>(axis: usize, q: &T) -> Mat3<T> {
    match axis {
        0 => Mat3::rot_x(q),
        1 => Mat3::rot_y(q),
        _ => Mat3::rot_z(q),
    }
}

/// Forward kinematics, generic over the scalar: `R = Π R_i(q_i)`, `p = Σ R_{0..i} l_i`.
fn fk<T: Scalar>(q: &[T]) -> (Vec3<T>, Mat3<T>) {
    let mut r = Mat3::identity();
    let mut p = Vec3::zero();
    for i in 0..6 {
        r = &r * &rot(AXES[i], &q[i]);
        p = p + &r * &Vec3::from_f64(LINKS[i]);
    }
    (p, r)
}

fn fk_flat<T: Scalar>(q: &[T], out: &mut [T]) {
    let (p, r) = fk(q);
    out[..3].clone_from_slice(&p.to_array());
    for i in 0..3 {
        for j in 0..3 {
            out[3 + 3 * i + j] = r.m[i][j].clone();
        }
    }
}

/// Hand-written geometric Jacobian, dense 12 x 6 row-major into `jac`.
fn jacobian_by_hand(q: &[f64], jac: &mut [f64; 72]) {
    let mut r = Mat3::<f64>::identity();
    let mut p = Vec3::<f64>::zero();
    let mut omega = [Vec3::<f64>::zero(); 6];
    let mut origin = [Vec3::<f64>::zero(); 6];
    for i in 0..6 {
        origin[i] = p;
        omega[i] = r.column(AXES[i]);
        r = r * rot(AXES[i], &q[i]);
        p = p + r * Vec3::from_f64(LINKS[i]);
    }
    for i in 0..6 {
        let dp = omega[i].cross(&(p - origin[i]));
        let dr = Mat3::skew(&omega[i]) * r;
        jac[i] = dp.x;
        jac[6 + i] = dp.y;
        jac[12 + i] = dp.z;
        for a in 0..3 {
            for b in 0..3 {
                jac[(3 + 3 * a + b) * 6 + i] = dr.m[a][b];
            }
        }
    }
}

/// Seconds per call: the minimum over 20 rounds of `n / 20` calls (the machine is shared, so
/// the minimum is the least disturbed estimate).
fn time<F: FnMut()>(n: usize, mut f: F) -> f64 {
    f(); // warm up
    let per_round = (n / 20).max(1);
    (0..20)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..per_round {
                f();
            }
            t.elapsed().as_secs_f64() / per_round as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let n = 200_000;
    let q0 = [0.3, -0.5, 0.8, 0.1, -1.2, 0.7];

    // ---- build and compile (timed once, median of a few runs)
    let mut build = Vec::new();
    let mut result = None;
    for _ in 0..7 {
        let t = Instant::now();
        let q = Expr::symbols("q", 6);
        let mut out = vec![Expr::constant(0.0); 12];
        fk_flat(&q, &mut out);
        let f = Function::new("fk", &q, &out).expect("fk compiles");
        let t_f = t.elapsed();
        let jac = f.jacobian().expect("jacobian");
        let t_j = t.elapsed();
        let hess = f.hessian_of_weighted_sum().expect("hessian");
        let t_h = t.elapsed();
        build.push((t_f.as_secs_f64(), t_j.as_secs_f64(), t_h.as_secs_f64()));
        result = Some((f, jac, hess));
    }
    build.sort_by(|a, b| a.2.total_cmp(&b.2));
    let (bf, bj, bh) = build[build.len() / 2];
    let (f, jac, hess) = result.expect("built");
    println!("6-joint chain: fk tape {} instructions / {} registers; jacobian nnz {} ({} instr); lagrangian hessian nnz {} ({} instr)",
        f.n_instructions(), f.n_registers(), jac.pattern.nnz(), jac.function.n_instructions(),
        hess.pattern.nnz(), hess.function.n_instructions());
    println!(
        "build+compile: fk {:.2} ms, + jacobian {:.2} ms, + hessian {:.2} ms (total, target < 50 ms)",
        bf * 1e3,
        (bj - bf) * 1e3,
        bh * 1e3
    );

    // ---- check that tape and baselines agree
    let mut ws = f.workspace::<f64>();
    let mut out = [0.0; 12];
    let mut out_ref = [0.0; 12];
    f.eval_into(&q0, &mut out, &mut ws).expect("eval");
    fk_flat(&q0, &mut out_ref);
    let err = out
        .iter()
        .zip(&out_ref)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let mut jws = jac.function.workspace::<f64>();
    let mut jv = vec![0.0; jac.pattern.nnz()];
    jac.function
        .eval_into(&q0, &mut jv, &mut jws)
        .expect("jac eval");
    let mut jh = [0.0; 72];
    jacobian_by_hand(&q0, &mut jh);
    let mut jerr: f64 = 0.0;
    for k in 0..jv.len() {
        jerr = jerr.max((jv[k] - jh[jac.pattern.rows[k] * 6 + jac.pattern.cols[k]]).abs());
    }
    println!("max |tape - hand| value {err:.1e}, jacobian {jerr:.1e}");
    assert!(err < 1e-13 && jerr < 1e-13);

    // ---- timings
    let mut q = q0;
    let t_tape = time(n, || {
        q[0] += 1e-9;
        f.eval_into(black_box(&q), &mut out, &mut ws).expect("eval");
        black_box(&out);
    });
    let t_hand = time(n, || {
        q[0] += 1e-9;
        fk_flat(black_box(&q), &mut out_ref);
        black_box(&out_ref);
    });
    let t_jtape = time(n, || {
        q[0] += 1e-9;
        jac.function
            .eval_into(black_box(&q), &mut jv, &mut jws)
            .expect("eval");
        black_box(&jv);
    });
    let t_jhand = time(n, || {
        q[0] += 1e-9;
        jacobian_by_hand(black_box(&q), &mut jh);
        black_box(&jh);
    });
    let mut dout = [Dual::default(); 12];
    let mut jdual = [0.0; 72];
    let t_jdual = time(n / 6, || {
        q[0] += 1e-9;
        let qb = black_box(&q);
        for i in 0..6 {
            let qd: [Dual; 6] =
                std::array::from_fn(|k| Dual::new(qb[k], if k == i { 1.0 } else { 0.0 }));
            fk_flat(&qd, &mut dout);
            for r in 0..12 {
                jdual[r * 6 + i] = dout[r].du;
            }
        }
        black_box(&jdual);
    });
    let mut hws = hess.function.workspace::<f64>();
    let mut hin = [0.0; 18];
    hin[..6].copy_from_slice(&q0);
    for (k, w) in hin[6..].iter_mut().enumerate() {
        *w = 0.1 * (k as f64 + 1.0);
    }
    let mut hv = vec![0.0; hess.pattern.nnz()];
    let t_htape = time(n / 4, || {
        hin[0] += 1e-9;
        hess.function
            .eval_into(black_box(&hin), &mut hv, &mut hws)
            .expect("eval");
        black_box(&hv);
    });

    println!(
        "fk value:    tape {:8.1} ns   hand-written {:8.1} ns   ratio {:.2} (target <= 2)",
        t_tape * 1e9,
        t_hand * 1e9,
        t_tape / t_hand
    );
    println!("fk jacobian: tape {:8.1} ns   hand geometric {:6.1} ns   ratio {:.2};  dual forward {:8.1} ns ratio {:.2}",
        t_jtape * 1e9, t_jhand * 1e9, t_jtape / t_jhand, t_jdual * 1e9, t_jtape / t_jdual);
    println!(
        "lagrangian hessian (lower, {} nnz): tape {:8.1} ns",
        hess.pattern.nnz(),
        t_htape * 1e9
    );
}
