//! Benchmark: the cost of building and compiling symbolic derivatives of rigid-body dynamics,
//! the set-up cost of the time-optimal robot planners (a knot function, its Jacobian and its
//! Lagrangian Hessian are compiled once per model).
//!
//! The model is a 6-joint serial chain with recursive Newton–Euler inverse dynamics (RNEA,
//! spatial vectors as pairs of 3-vectors in link coordinates), written once over `Scalar`:
//! * **torque-rate form** (the planner with `q̈` as a state): outputs the motor torque
//!   `τ(q, q̇, q̈)` and its exact time derivative `τ̇ = jvp(τ; q̇, q̈, q⃛)`, inputs
//!   `(q, q̇, q̈, q⃛)` (24);
//! * **forward-dynamics form** (the planner with the torque as a state): `q̈ = M⁻¹ (τ - h)` by
//!   a symbolic LDLᵀ solve, `q⃛ = jvp(q̈; q̇, q̈, τ̇)` and the cost `Σ q⃛ᵢ²`, whose Hessian is
//!   the large one.
//!
//! For each: the time to build the expressions, to compile them (`Function::new`), the
//! symbolic Jacobian / Hessian alone, the drop of the Hessian's expression graph, and
//! `Function::jacobian` / `hessian_of_weighted_sum` (rebuild + derivative + compile + drop),
//! with tape sizes. Each figure is the minimum over a few
//! runs (the machine is shared). Run with `cargo bench -p ocp-ad --bench derivatives`.

use std::time::Instant;

use ocp_ad::linalg::{Mat3, Vec3};
use ocp_ad::{Expr, Function, Scalar};

const AXES: [usize; 6] = [2, 1, 1, 0, 1, 0];
/// Joint origins in the parent link (m).
const ORIGINS: [[f64; 3]; 6] = [
    [0.0, 0.0, 0.525],
    [0.15, 0.0, 0.0],
    [0.0, 0.0, 0.77],
    [0.0, 0.0, 0.1],
    [0.74, 0.0, 0.0],
    [0.1, 0.0, 0.0],
];
const MASS: [f64; 6] = [60.0, 35.0, 30.0, 8.0, 5.0, 11.0];
const COM: [[f64; 3]; 6] = [
    [0.0, 0.02, -0.1],
    [0.0, 0.0, 0.35],
    [0.05, 0.0, 0.04],
    [0.3, 0.0, 0.0],
    [0.02, 0.0, 0.0],
    [0.06, 0.0, 0.02],
];
const INERTIA: [[f64; 3]; 6] = [
    [1.5, 1.4, 0.9],
    [1.2, 1.1, 0.3],
    [0.4, 0.5, 0.4],
    [0.05, 0.2, 0.2],
    [0.02, 0.02, 0.02],
    [0.06, 0.07, 0.05],
];
const ROTOR: [f64; 6] = [1.1e-3, 1.1e-3, 6.0e-4, 1.0e-4, 1.0e-4, 1.0e-4];
const GEAR: [f64; 6] = [160.0, 160.0, 130.0, 100.0, 100.0, 60.0];

#[derive(Clone)]
struct Sv<T> {
    ang: Vec3<T>,
    lin: Vec3<T>,
}

impl<T: Scalar> Sv<T> {
    fn zero() -> Self {
        Sv {
            ang: Vec3::zero(),
            lin: Vec3::zero(),
        }
    }
    fn add(&self, o: &Self) -> Self {
        Sv {
            ang: &self.ang + &o.ang,
            lin: &self.lin + &o.lin,
        }
    }
    fn cross_motion(&self, m: &Self) -> Self {
        Sv {
            ang: self.ang.cross(&m.ang),
            lin: self.ang.cross(&m.lin) + self.lin.cross(&m.ang),
        }
    }
    fn cross_force(&self, f: &Self) -> Self {
        Sv {
            ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin),
            lin: self.ang.cross(&f.lin),
        }
    }
}

fn rot<T: Scalar>(axis: usize, q: &T) -> Mat3<T> {
    match axis {
        0 => Mat3::rot_x(q),
        1 => Mat3::rot_y(q),
        _ => Mat3::rot_z(q),
    }
}

fn unit<T: Scalar>(axis: usize, s: &T) -> Vec3<T> {
    let mut v = Vec3::zero();
    v[axis] = s.clone();
    v
}

/// `I v` for a body with mass `m`, first moment `h = m c` and inertia `i_o` about the origin.
fn inertia_apply<T: Scalar>(i: usize, v: &Sv<T>) -> Sv<T> {
    let m = MASS[i];
    let c = COM[i];
    let h = Vec3::<T>::from_f64([m * c[0], m * c[1], m * c[2]]);
    let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    let i_o = Mat3::<T>::from_fn(|a, k| {
        let d = if a == k { INERTIA[i][a] + m * c2 } else { 0.0 };
        T::from(d - m * c[a] * c[k])
    });
    Sv {
        ang: &i_o * &v.ang + h.cross(&v.lin),
        lin: v.lin.scale(&T::from(m)) - h.cross(&v.ang),
    }
}

/// RNEA: `τ = M(q) q̈ + C(q, q̇) q̇ + G(q)` (gravity optional).
fn rnea<T: Scalar>(q: &[T], qd: &[T], qdd: &[T], gravity: bool) -> Vec<T> {
    let xs: Vec<(Mat3<T>, Vec3<T>)> = (0..6)
        .map(|i| (rot(AXES[i], &q[i]), Vec3::from_f64(ORIGINS[i])))
        .collect();
    let mut v_prev = Sv::<T>::zero();
    let mut a_prev = Sv::<T>::zero();
    if gravity {
        a_prev.lin = Vec3::from_f64([0.0, 0.0, 9.81]);
    }
    let mut forces = Vec::with_capacity(6);
    let mut vs = Vec::with_capacity(6);
    for i in 0..6 {
        let (e, r) = &xs[i];
        let et = e.transpose();
        let to_child = |m: &Sv<T>| Sv {
            ang: &et * &m.ang,
            lin: &et * &(&m.lin + &m.ang.cross(r)),
        };
        let vj = Sv {
            ang: unit(AXES[i], &qd[i]),
            lin: Vec3::zero(),
        };
        let v = to_child(&v_prev).add(&vj);
        let a = to_child(&a_prev)
            .add(&Sv {
                ang: unit(AXES[i], &qdd[i]),
                lin: Vec3::zero(),
            })
            .add(&v.cross_motion(&vj));
        let f = inertia_apply(i, &a).add(&v.cross_force(&inertia_apply(i, &v)));
        forces.push(f);
        vs.push(v.clone());
        v_prev = v;
        a_prev = a;
    }
    let mut tau = vec![T::zero(); 6];
    for i in (0..6).rev() {
        tau[i] = forces[i].ang[AXES[i]].clone();
        if i > 0 {
            let (e, r) = &xs[i];
            let lin = e * &forces[i].lin;
            let fp = Sv {
                ang: e * &forces[i].ang + r.cross(&lin),
                lin,
            };
            forces[i - 1] = forces[i - 1].add(&fp);
        }
    }
    tau
}

/// Motor-side torque scaled by the gear: `R J_m R q̈ + τ`.
fn scaled_motor_torque<T: Scalar>(q: &[T], qd: &[T], qdd: &[T]) -> Vec<T> {
    let tau = rnea(q, qd, qdd, true);
    (0..6)
        .map(|i| qdd[i].clone() * (GEAR[i] * GEAR[i] * ROTOR[i]) + tau[i].clone())
        .collect()
}

/// `q̈ = [M + R J_m R]⁻¹ (τ - h)`: mass matrix column by column from RNEA, LDLᵀ solve.
fn forward_dynamics(q: &[Expr], qd: &[Expr], tau: &[Expr]) -> Vec<Expr> {
    let zero = vec![Expr::zero(); 6];
    let mut m = vec![vec![Expr::zero(); 6]; 6];
    for j in 0..6 {
        let mut e = zero.clone();
        e[j] = Expr::one();
        let col = rnea(q, &zero, &e, false);
        for i in 0..6 {
            m[i][j] = col[i].clone();
        }
        m[j][j] += GEAR[j] * GEAR[j] * ROTOR[j];
    }
    let h = rnea(q, qd, &zero, true);
    let b: Vec<Expr> = (0..6).map(|i| &tau[i] - &h[i]).collect();
    let mut l = vec![vec![Expr::zero(); 6]; 6];
    let mut d: Vec<Expr> = Vec::new();
    for j in 0..6 {
        let mut dj = m[j][j].clone();
        for k in 0..j {
            dj -= &l[j][k] * &l[j][k] * &d[k];
        }
        for i in j + 1..6 {
            let mut s = m[i][j].clone();
            for k in 0..j {
                s -= &l[i][k] * &l[j][k] * &d[k];
            }
            l[i][j] = s / &dj;
        }
        d.push(dj);
    }
    let mut x = b;
    for i in 0..6 {
        for k in 0..i {
            let t = &l[i][k] * &x[k];
            x[i] -= t;
        }
    }
    for i in 0..6 {
        x[i] = &x[i] / &d[i];
    }
    for i in (0..6).rev() {
        for k in i + 1..6 {
            let t = &l[k][i] * &x[k];
            x[i] -= t;
        }
    }
    x
}

/// Minimum over `runs` of each phase, in seconds.
#[derive(Default, Clone, Copy)]
struct Phases {
    build: f64,
    compile: f64,
    sym_jac: f64,
    sym_jac_compile: f64,
    sym_hess: f64,
    sym_hess_compile: f64,
    drop_hess: f64,
    fn_jac: f64,
    fn_hess: f64,
}

struct Sizes {
    f: usize,
    jac_nnz: usize,
    jac: usize,
    hess_nnz: usize,
    hess: usize,
}

fn min_into(acc: &mut f64, t: f64) {
    *acc = acc.min(t);
}

/// Times one model: `make` builds (inputs, outputs).
fn run(name: &str, runs: usize, make: impl Fn() -> (Vec<Expr>, Vec<Expr>)) -> (Phases, Sizes) {
    let inf = f64::INFINITY;
    let mut p = Phases {
        build: inf,
        compile: inf,
        sym_jac: inf,
        sym_jac_compile: inf,
        sym_hess: inf,
        sym_hess_compile: inf,
        drop_hess: inf,
        fn_jac: inf,
        fn_hess: inf,
    };
    let mut sizes = None;
    for _ in 0..runs {
        let t = Instant::now();
        let (x, y) = make();
        min_into(&mut p.build, t.elapsed().as_secs_f64());

        let t = Instant::now();
        let f = Function::new(name, &x, &y).expect("compiles");
        min_into(&mut p.compile, t.elapsed().as_secs_f64());

        let t = Instant::now();
        let j = ocp_ad::jacobian(&y, &x);
        min_into(&mut p.sym_jac, t.elapsed().as_secs_f64());
        let t = Instant::now();
        let jf = Function::new("jac", &x, &j.values()).expect("compiles");
        min_into(&mut p.sym_jac_compile, t.elapsed().as_secs_f64());
        drop((j, jf));

        let w = Expr::symbols("w", y.len());
        let l: Expr = y.iter().zip(&w).map(|(yk, wk)| yk * wk).sum();
        let t = Instant::now();
        let h = ocp_ad::hessian(&l, &x);
        min_into(&mut p.sym_hess, t.elapsed().as_secs_f64());
        let inputs: Vec<Expr> = x.iter().chain(&w).cloned().collect();
        let t = Instant::now();
        let hf = Function::new("hess", &inputs, &h.values()).expect("compiles");
        min_into(&mut p.sym_hess_compile, t.elapsed().as_secs_f64());
        drop(hf);
        let t = Instant::now();
        drop((h, l, w));
        min_into(&mut p.drop_hess, t.elapsed().as_secs_f64());
        drop((x, y));

        let t = Instant::now();
        let jac = f.jacobian().expect("jacobian");
        min_into(&mut p.fn_jac, t.elapsed().as_secs_f64());
        let t = Instant::now();
        let hess = f.hessian_of_weighted_sum().expect("hessian");
        min_into(&mut p.fn_hess, t.elapsed().as_secs_f64());
        sizes = Some(Sizes {
            f: f.n_instructions(),
            jac_nnz: jac.pattern.nnz(),
            jac: jac.function.n_instructions(),
            hess_nnz: hess.pattern.nnz(),
            hess: hess.function.n_instructions(),
        });
    }
    (p, sizes.expect("runs > 0"))
}

fn report(name: &str, p: &Phases, s: &Sizes) {
    let ms = |t: f64| t * 1e3;
    println!(
        "{name}: tape {} instr; jacobian nnz {} ({} instr); lagrangian hessian nnz {} ({} instr)",
        s.f, s.jac_nnz, s.jac, s.hess_nnz, s.hess
    );
    println!(
        "  build {:7.2} ms | Function::new {:7.2} ms | jacobian {:7.2} + compile {:7.2} ms | hessian {:7.2} + compile {:7.2} + drop {:5.2} ms",
        ms(p.build),
        ms(p.compile),
        ms(p.sym_jac),
        ms(p.sym_jac_compile),
        ms(p.sym_hess),
        ms(p.sym_hess_compile),
        ms(p.drop_hess)
    );
    println!(
        "  Function::jacobian {:7.2} ms | Function::hessian_of_weighted_sum {:7.2} ms | knot set-up (new + jacobian + hessian) {:7.2} ms",
        ms(p.fn_jac),
        ms(p.fn_hess),
        ms(p.compile + p.fn_jac + p.fn_hess)
    );
}

fn main() {
    // `DERIV_RUNS=1 DERIV_SMALL=1` for a single run of the small case (e.g. under valgrind).
    let runs = std::env::var("DERIV_RUNS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(7);
    let small_only = std::env::var("DERIV_SMALL").is_ok();
    let (p, s) = run("torque", runs, || {
        let q = Expr::symbols("q", 6);
        let qd = Expr::symbols("qd", 6);
        let qdd = Expr::symbols("qdd", 6);
        let jerk = Expr::symbols("jerk", 6);
        let tau = scaled_motor_torque(&q, &qd, &qdd);
        let wrt: Vec<Expr> = q.iter().chain(&qd).chain(&qdd).cloned().collect();
        let dir: Vec<Expr> = qd.iter().chain(&qdd).chain(&jerk).cloned().collect();
        let rate = ocp_ad::jvp(&tau, &wrt, &dir);
        let x: Vec<Expr> = wrt.iter().chain(&jerk).cloned().collect();
        let y: Vec<Expr> = tau.iter().chain(&rate).cloned().collect();
        (x, y)
    });
    report("torque-rate form (tau, d tau/dt of RNEA)", &p, &s);

    if small_only {
        return;
    }
    let (p, s) = run("jerk_cost", runs.min(3), || {
        let q = Expr::symbols("q", 6);
        let qd = Expr::symbols("qd", 6);
        let tau = Expr::symbols("tau", 6);
        let taud = Expr::symbols("taud", 6);
        let qdd = forward_dynamics(&q, &qd, &tau);
        let wrt: Vec<Expr> = q.iter().chain(&qd).chain(&tau).cloned().collect();
        let dir: Vec<Expr> = qd.iter().chain(&qdd).chain(&taud).cloned().collect();
        let jerk = ocp_ad::jvp(&qdd, &wrt, &dir);
        let cost: Expr = jerk
            .iter()
            .zip(GEAR)
            .map(|(j, r)| j.square() * (0.3 / (r * r)))
            .sum();
        let x: Vec<Expr> = wrt.iter().chain(&taud).cloned().collect();
        (x, vec![cost])
    });
    report(
        "forward-dynamics form (jerk cost of M^-1 (tau - h))",
        &p,
        &s,
    );
}
