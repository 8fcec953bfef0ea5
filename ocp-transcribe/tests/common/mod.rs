//! Scaffolding shared by the integration tests and the bench: the example problems, the
//! double integrator, the brachistochrone and the every-feature model built in Rust, a seeded
//! random sequence.
#![allow(dead_code)] // every test binary uses a part

use std::path::PathBuf;

use ocp_ad::Expr;
use ocp_core::{load, Model, Ocp};

/// The path of an example problem file (`examples/problems/FILE`).
pub fn problem_path(file: &str) -> PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/problems")
        .join(file)
}

/// The model of an example problem file.
pub fn problem(file: &str) -> Model {
    load(&problem_path(file))
        .unwrap_or_else(|e| panic!("{e}"))
        .ocp
        .build()
        .unwrap()
}

/// The minimum-time double integrator, rest to rest over `d = 1` with `|u| <= 1` (the optimum
/// is bang-bang, `tf = 2 sqrt(d) = 2`), as a builder with its variables.
pub struct DoubleIntegrator {
    pub ocp: Ocp,
    pub x: Expr,
    pub v: Expr,
    pub u: Expr,
}

pub fn double_integrator(name: &str) -> DoubleIntegrator {
    let mut ocp = Ocp::new(name);
    let [x, v] = ocp.states(["x", "v"]);
    let u = ocp.control("u");
    let tf = ocp.free_final_time(0.1..=10.0, 2.0);
    ocp.dynamics([&v, &u]);
    ocp.bounds(&u, -1.0..=1.0);
    ocp.initial([(&x, 0.0), (&v, 0.0)]);
    ocp.final_([(&x, 1.0), (&v, 0.0)]);
    ocp.minimize(tf);
    DoubleIntegrator { ocp, x, v, u }
}

/// The brachistochrone from (0, 0) at rest to x = 2, y = 1 (y downwards) in minimum time,
/// `theta` in `[0, pi]`, `tf` free in `[0.1, 5]` from `tf_guess`: the builder with its
/// states `[x, y, v]` and control `theta`, no guesses.
pub struct Brachistochrone {
    pub ocp: Ocp,
    pub states: [Expr; 3],
    pub theta: Expr,
}

pub fn brachistochrone(tf_guess: f64) -> Brachistochrone {
    let mut ocp = Ocp::new("brachistochrone");
    let [x, y, v] = ocp.states(["x", "y", "v"]);
    let theta = ocp.control("theta");
    let tf = ocp.free_final_time(0.1..=5.0, tf_guess);
    ocp.dynamics([&v * theta.sin(), &v * theta.cos(), 9.81 * theta.cos()]);
    ocp.bounds(&theta, 0.0..=std::f64::consts::PI);
    ocp.bounds(&v, 0.0..);
    ocp.initial([(&x, 0.0), (&y, 0.0), (&v, 0.0)]);
    ocp.final_([(&x, 2.0), (&y, 1.0)]);
    ocp.minimize(tf);
    Brachistochrone {
        ocp,
        states: [x, y, v],
        theta,
    }
}

/// The start of the model of the derivative and check-point tests, which uses every feature:
/// states `x, v`, control `u`, parameter `p`, time `t`, free `tf`, dynamics in all of them,
/// the path constraint 0 `x^2 + v <= 3`, and the derivative `j = der(u x)`.
pub struct Everything {
    pub ocp: Ocp,
    pub x: Expr,
    pub v: Expr,
    pub u: Expr,
    pub p: Expr,
    pub t: Expr,
    pub tf: Expr,
    pub j: Expr,
}

pub fn everything(name: &str) -> Everything {
    let mut ocp = Ocp::new(name);
    let [x, v] = ocp.states(["x", "v"]);
    let u = ocp.control("u");
    let p = ocp.parameter("p");
    let t = ocp.time();
    let tf = ocp.free_final_time(0.5..=5.0, 2.0);
    ocp.dynamics([v.clone(), &u - &p * x.sin() + 0.1 * &t]);
    ocp.path(&(x.square() + &v), ..=3.0);
    let j = ocp.der(&(&u * &x));
    Everything {
        ocp,
        x,
        v,
        u,
        p,
        t,
        tf,
        j,
    }
}

/// A linear congruential sequence in `[0, 1)`.
pub fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64) / ((1u64 << 53) as f64)
}
