//! The Hock–Schittkowski test problems as ocp-ad expressions.
//!
//! Sources: W. Hock, K. Schittkowski, *Test Examples for Nonlinear Programming Codes*,
//! Lecture Notes in Economics and Mathematical Systems 187, Springer 1981 ("HS81"), and
//! K. Schittkowski, *More Test Examples for Nonlinear Programming Codes*, LNEMS 282,
//! Springer 1987 ("S87"). Each problem is written in the book's form
//!
//! ```text
//! min f(x)  s.t.  g_j(x) >= 0,  h_j(x) = 0,  x_L <= x <= x_U
//! ```
//!
//! with its published start `x0`, optimal value `f*` and solution `x*` (as printed, so
//! to the printed digits; where the book gives a closed form it is used here).

// Data are written as printed in the books, digit groups included.
#![allow(clippy::inconsistent_digit_grouping, clippy::unreadable_literal)]

use std::f64::consts::{PI, SQRT_2};

use ocp_ad::Expr;
use ocp_nlp::{SymbolicNlp, SymbolicNlpError};

/// `f`, the inequalities `g(x) >= 0` and the equalities `h(x) = 0`.
pub struct Model {
    /// The objective.
    pub f: Expr,
    /// Inequalities `g_j(x) >= 0`.
    pub ge: Vec<Expr>,
    /// Equalities `h_j(x) = 0`.
    pub eq: Vec<Expr>,
}

/// Which kind of constraints a problem has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// No constraints, no bounds.
    Unconstrained,
    /// Bounds only.
    Bounds,
    /// Equalities only (and perhaps bounds).
    Equality,
    /// Inequalities only (and perhaps bounds).
    Inequality,
    /// Both.
    Mixed,
}

/// One Hock–Schittkowski problem.
pub struct HsProblem {
    /// The problem's number in HS81/S87.
    pub number: u32,
    /// Published start.
    pub x0: Vec<f64>,
    /// Lower bounds (`-inf` where none).
    pub x_l: Vec<f64>,
    /// Upper bounds (`+inf` where none).
    pub x_u: Vec<f64>,
    /// Published optimal value.
    pub f_star: f64,
    /// Published solution.
    pub x_star: Vec<f64>,
    /// Tolerance of the data check `f(x*) = f*`, `x*` feasible (relative; the printed
    /// digits of `x*` limit it).
    pub data_tol: f64,
    /// Why the problem is special (degenerate, several local optima, badly scaled), if it is.
    pub note: Option<&'static str>,
    /// Where the data comes from.
    pub source: &'static str,
    model: fn(&[Expr]) -> Model,
}

impl HsProblem {
    fn new(number: u32, x0: &[f64], model: fn(&[Expr]) -> Model) -> Self {
        let n = x0.len();
        Self {
            number,
            x0: x0.to_vec(),
            x_l: vec![f64::NEG_INFINITY; n],
            x_u: vec![f64::INFINITY; n],
            f_star: f64::NAN,
            x_star: Vec::new(),
            data_tol: 1e-6,
            note: None,
            source: if number <= 119 { "HS81" } else { "S87" },
            model,
        }
    }
    fn lo(mut self, lo: &[f64]) -> Self {
        self.x_l = lo.to_vec();
        self
    }
    fn hi(mut self, hi: &[f64]) -> Self {
        self.x_u = hi.to_vec();
        self
    }
    fn opt(mut self, f_star: f64, x_star: &[f64]) -> Self {
        self.f_star = f_star;
        self.x_star = x_star.to_vec();
        self
    }
    fn tol(mut self, tol: f64) -> Self {
        self.data_tol = tol;
        self
    }
    fn note(mut self, note: &'static str) -> Self {
        self.note = Some(note);
        self
    }

    /// The name, `hs001` style.
    pub fn name(&self) -> String {
        format!("hs{:03}", self.number)
    }
    /// Number of variables.
    pub fn n(&self) -> usize {
        self.x0.len()
    }
    /// The model on fresh symbols `x_0 .. x_{n-1}`.
    pub fn model(&self) -> (Vec<Expr>, Model) {
        let x = Expr::symbols("x", self.n());
        let m = (self.model)(&x);
        (x, m)
    }
    /// The kind of constraints.
    pub fn kind(&self) -> Kind {
        let (_, m) = self.model();
        let bounded = self.x_l.iter().chain(&self.x_u).any(|b| b.is_finite());
        match (m.ge.is_empty(), m.eq.is_empty()) {
            (true, true) if bounded => Kind::Bounds,
            (true, true) => Kind::Unconstrained,
            (true, false) => Kind::Equality,
            (false, true) => Kind::Inequality,
            (false, false) => Kind::Mixed,
        }
    }
    /// The constraint expressions `(g, g_l, g_u)`: inequalities first, then equalities.
    pub fn constraints(&self) -> (Vec<Expr>, Expr, Vec<Expr>, Vec<f64>, Vec<f64>) {
        let (x, m) = self.model();
        let n_ge = m.ge.len();
        let g: Vec<Expr> = m.ge.into_iter().chain(m.eq).collect();
        let g_l = vec![0.0; g.len()];
        let g_u: Vec<f64> = (0..g.len())
            .map(|i| if i < n_ge { f64::INFINITY } else { 0.0 })
            .collect();
        (x, m.f, g, g_l, g_u)
    }
    /// The problem as an NLP from the published start.
    pub fn nlp(&self) -> Result<SymbolicNlp, SymbolicNlpError> {
        let (x, f, g, g_l, g_u) = self.constraints();
        SymbolicNlp::new(&x, &f, &g)?
            .with_bounds(&self.x_l, &self.x_u)?
            .with_constraint_bounds(&g_l, &g_u)?
            .with_start(&self.x0)
    }
}

fn m(f: Expr, ge: Vec<Expr>, eq: Vec<Expr>) -> Model {
    Model { f, ge, eq }
}

fn sq(e: Expr) -> Expr {
    e.powi(2)
}

const INF: f64 = f64::INFINITY;
const NINF: f64 = f64::NEG_INFINITY;

/// Rosenbrock's function, the objective of several problems.
fn rosen(x: &[Expr]) -> Expr {
    100.0 * sq(&x[1] - x[0].powi(2)) + sq(1.0 - &x[0])
}

/// The data of HS 57.
const HS57_A: [f64; 44] = [
    8., 8., 10., 10., 10., 10., 12., 12., 12., 12., 14., 14., 14., 16., 16., 16., 18., 18., 20.,
    20., 20., 22., 22., 22., 24., 24., 24., 26., 26., 26., 28., 28., 30., 30., 30., 32., 32., 34.,
    36., 36., 38., 38., 40., 42.,
];
const HS57_B: [f64; 44] = [
    0.49, 0.49, 0.48, 0.47, 0.48, 0.47, 0.46, 0.46, 0.45, 0.43, 0.45, 0.43, 0.43, 0.44, 0.43, 0.43,
    0.46, 0.45, 0.42, 0.42, 0.43, 0.41, 0.41, 0.40, 0.42, 0.40, 0.40, 0.41, 0.40, 0.41, 0.41, 0.40,
    0.40, 0.40, 0.38, 0.41, 0.40, 0.40, 0.41, 0.38, 0.40, 0.40, 0.39, 0.39,
];

/// The cost coefficients of HS 111 and HS 112.
const HS111_C: [f64; 10] = [
    -6.089, -17.164, -34.054, -5.914, -24.721, -14.986, -24.1, -10.708, -26.662, -22.179,
];

/// The published solution of HS 111.
const HS111_X_STAR: [f64; 10] = [
    -3.201_212,
    -1.912_060,
    -0.244_441_3,
    -6.537_489,
    -0.723_152_4,
    -7.267_738,
    -3.596_711,
    -4.017_769,
    -3.287_462,
    -2.335_582,
];

/// HS 95-98 share objective and constraints; `b` is the right-hand side.
fn hs95_family(x: &[Expr], b: [f64; 4]) -> Model {
    let f = 4.3 * &x[0] + 31.8 * &x[1] + 63.3 * &x[2] + 15.8 * &x[3] + 68.5 * &x[4] + 4.7 * &x[5];
    let g1 = 17.1 * &x[0]
        + 38.2 * &x[1]
        + 204.2 * &x[2]
        + 212.3 * &x[3]
        + 623.4 * &x[4]
        + 1495.5 * &x[5]
        - 169.0 * &x[0] * &x[2]
        - 3580.0 * &x[2] * &x[4]
        - 3810.0 * &x[3] * &x[4]
        - 18500.0 * &x[3] * &x[5]
        - 24300.0 * &x[4] * &x[5]
        - b[0];
    let g2 = 17.9 * &x[0]
        + 36.8 * &x[1]
        + 113.9 * &x[2]
        + 169.7 * &x[3]
        + 337.8 * &x[4]
        + 1385.2 * &x[5]
        - 139.0 * &x[0] * &x[2]
        - 2450.0 * &x[3] * &x[4]
        - 16600.0 * &x[3] * &x[5]
        - 17200.0 * &x[4] * &x[5]
        - b[1];
    let g3 = -273.0 * &x[1] - 70.0 * &x[3] - 819.0 * &x[4] + 26000.0 * &x[3] * &x[4] - b[2];
    let g4 = 159.9 * &x[0] - 311.0 * &x[1] + 587.0 * &x[3] + 391.0 * &x[4] + 2198.0 * &x[5]
        - 14000.0 * &x[0] * &x[5]
        - b[3];
    m(f, vec![g1, g2, g3, g4], vec![])
}

const HS95_HI: [f64; 6] = [0.31, 0.046, 0.068, 0.042, 0.028, 0.0134];

/// x* of HS 97/98: x1 from the active first constraint, x5 and x6 at their upper bounds.
fn hs97_x_star() -> Vec<f64> {
    let (x5, x6) = (0.028, 0.0134);
    let x1 = (32.97 - 623.4 * x5 - 1495.5 * x6 + 24300.0 * x5 * x6) / 17.1;
    vec![x1, 0.0, 0.0, 0.0, x5, x6]
}

/// HS 86's data.
const HS86_E: [f64; 5] = [-15., -27., -36., -18., -12.];
const HS86_C: [[f64; 5]; 5] = [
    [30., -20., -10., 32., -10.],
    [-20., 39., -6., -31., 32.],
    [-10., -6., 10., -6., -10.],
    [32., -31., -6., 39., -20.],
    [-10., 32., -10., -20., 30.],
];
const HS86_D: [f64; 5] = [4., 8., 10., 6., 2.];
const HS86_A: [[f64; 5]; 10] = [
    [-16., 2., 0., 1., 0.],
    [0., -2., 0., 0.4, 2.],
    [-3.5, 0., 2., 0., 0.],
    [0., -2., 0., -4., -1.],
    [0., -9., -2., 1., -2.8],
    [2., 0., -4., 0., 0.],
    [-1., -1., -1., -1., -1.],
    [-1., -2., -3., -2., -1.],
    [1., 2., 3., 4., 5.],
    [1., 1., 1., 1., 1.],
];
const HS86_B: [f64; 10] = [-40., -2., -0.25, -4., -4., -1., -40., -60., 5., 1.];

fn sum(v: impl IntoIterator<Item = Expr>) -> Expr {
    v.into_iter().fold(Expr::from(0.0), |a, b| a + b)
}

/// The problems of the collection used here.
pub fn problems() -> Vec<HsProblem> {
    let s2 = 2f64.sqrt();
    let s3 = 3f64.sqrt();
    let pi = std::f64::consts::PI;
    let hs8_x1 = ((25.0 + 301f64.sqrt()) / 2.0).sqrt();
    let hs56_a = (1.0f64 / 4.2).sqrt().asin();
    let hs56_b = (5.0f64 / 7.2).sqrt().asin();
    vec![
        // ---- unconstrained and bound-constrained
        HsProblem::new(1, &[-2.0, 1.0], |x| m(rosen(x), vec![], vec![]))
            .lo(&[NINF, -1.5])
            .opt(0.0, &[1.0, 1.0]),
        HsProblem::new(2, &[-2.0, 1.0], |x| m(rosen(x), vec![], vec![]))
            .lo(&[NINF, 1.5])
            .opt(0.050_426_188_0, &[1.224_370_748_7, 1.5])
            .note("the bound x2 >= 1.5 is active; a second KKT point lies at x1 < 0"),
        HsProblem::new(3, &[10.0, 1.0], |x| {
            m(&x[1] + 1e-5 * sq(&x[1] - &x[0]), vec![], vec![])
        })
        .lo(&[NINF, 0.0])
        .opt(0.0, &[0.0, 0.0]),
        HsProblem::new(4, &[1.125, 0.125], |x| {
            m((&x[0] + 1.0).powi(3) / 3.0 + &x[1], vec![], vec![])
        })
        .lo(&[1.0, 0.0])
        .opt(8.0 / 3.0, &[1.0, 0.0]),
        HsProblem::new(5, &[0.0, 0.0], |x| {
            let f = (&x[0] + &x[1]).sin() + sq(&x[0] - &x[1]) - 1.5 * &x[0] + 2.5 * &x[1] + 1.0;
            m(f, vec![], vec![])
        })
        .lo(&[-1.5, -3.0])
        .hi(&[4.0, 3.0])
        .opt(-0.5 * s3 - pi / 3.0, &[0.5 - pi / 3.0, -0.5 - pi / 3.0]),
        HsProblem::new(38, &[-3.0, -1.0, -3.0, -1.0], |x| {
            let f = 100.0 * sq(&x[1] - x[0].powi(2))
                + sq(1.0 - &x[0])
                + 90.0 * sq(&x[3] - x[2].powi(2))
                + sq(1.0 - &x[2])
                + 10.1 * (sq(&x[1] - 1.0) + sq(&x[3] - 1.0))
                + 19.8 * (&x[1] - 1.0) * (&x[3] - 1.0);
            m(f, vec![], vec![])
        })
        .lo(&[-10.0; 4])
        .hi(&[10.0; 4])
        .opt(0.0, &[1.0; 4]),
        HsProblem::new(45, &[2.0; 5], |x| {
            m(
                2.0 - x.iter().cloned().product::<Expr>() / 120.0,
                vec![],
                vec![],
            )
        })
        .lo(&[0.0; 5])
        .hi(&[1.0, 2.0, 3.0, 4.0, 5.0])
        .opt(1.0, &[1.0, 2.0, 3.0, 4.0, 5.0]),
        HsProblem::new(110, &[9.0; 10], |x| {
            let logs = sum(x
                .iter()
                .map(|xi| sq((xi - 2.0).ln()) + sq((10.0 - xi).ln())));
            let prod: Expr = x.iter().cloned().product();
            m(logs - prod.powf(0.2), vec![], vec![])
        })
        .lo(&[2.001; 10])
        .hi(&[9.999; 10])
        .opt(-45.778_469_71, &[9.350_256_55; 10])
        .tol(1e-7),
        HsProblem::new(25, &[100.0, 12.5, 3.0], |x| {
            let f = sum((1..=99).map(|i| {
                let i = i as f64;
                let u = 25.0 + (-50.0 * (0.01 * i).ln()).powf(2.0 / 3.0);
                let r = -0.01 * i + (-(u - &x[1]).pow(&x[2]) / &x[0]).exp();
                sq(r)
            }));
            m(f, vec![], vec![])
        })
        .lo(&[0.1, 0.0, 0.0])
        .hi(&[100.0, 25.6, 5.0])
        .opt(0.0, &[50.0, 25.0, 1.5]),
        // ---- equality constrained
        HsProblem::new(6, &[-1.2, 1.0], |x| {
            m(sq(1.0 - &x[0]), vec![], vec![10.0 * (&x[1] - x[0].powi(2))])
        })
        .opt(0.0, &[1.0, 1.0]),
        HsProblem::new(7, &[2.0, 2.0], |x| {
            let f = (1.0 + x[0].powi(2)).ln() - &x[1];
            m(f, vec![], vec![sq(1.0 + x[0].powi(2)) + x[1].powi(2) - 4.0])
        })
        .opt(-s3, &[0.0, s3]),
        HsProblem::new(8, &[2.0, 1.0], |x| {
            m(
                Expr::from(-1.0) + 0.0 * &x[0],
                vec![],
                vec![x[0].powi(2) + x[1].powi(2) - 25.0, &x[0] * &x[1] - 9.0],
            )
        })
        .opt(-1.0, &[hs8_x1, 9.0 / hs8_x1])
        .note("constant objective: a feasibility problem, any feasible point is optimal"),
        HsProblem::new(9, &[0.0, 0.0], |x| {
            let f = (PI * &x[0] / 12.0).sin() * (PI * &x[1] / 16.0).cos();
            m(f, vec![], vec![4.0 * &x[0] - 3.0 * &x[1]])
        })
        .opt(-0.5, &[-3.0, -4.0])
        .note("periodic: optima at (12k - 3, 16k - 4) for every integer k"),
        HsProblem::new(26, &[-2.6, 2.0, 2.0], |x| {
            let f = sq(&x[0] - &x[1]) + (&x[1] - &x[2]).powi(4);
            let h = (1.0 + x[1].powi(2)) * &x[0] + x[2].powi(4) - 3.0;
            m(f, vec![], vec![h])
        })
        .opt(0.0, &[1.0, 1.0, 1.0])
        .note("degenerate: the Hessian is singular at x*, convergence is only linear"),
        HsProblem::new(27, &[2.0, 2.0, 2.0], |x| {
            let f = 0.01 * sq(&x[0] - 1.0) + sq(&x[1] - x[0].powi(2));
            m(f, vec![], vec![&x[0] + x[2].powi(2) + 1.0])
        })
        .opt(0.04, &[-1.0, 1.0, 0.0]),
        HsProblem::new(28, &[-4.0, 1.0, 1.0], |x| {
            let f = sq(&x[0] + &x[1]) + sq(&x[1] + &x[2]);
            m(f, vec![], vec![&x[0] + 2.0 * &x[1] + 3.0 * &x[2] - 1.0])
        })
        .opt(0.0, &[0.5, -0.5, 0.5]),
        HsProblem::new(39, &[2.0; 4], |x| {
            m(
                -&x[0],
                vec![],
                vec![
                    &x[1] - x[0].powi(3) - x[2].powi(2),
                    x[0].powi(2) - &x[1] - x[3].powi(2),
                ],
            )
        })
        .opt(-1.0, &[1.0, 1.0, 0.0, 0.0]),
        HsProblem::new(40, &[0.8; 4], |x| {
            m(
                -(&x[0] * &x[1] * &x[2] * &x[3]),
                vec![],
                vec![
                    x[0].powi(3) + x[1].powi(2) - 1.0,
                    x[0].powi(2) * &x[3] - &x[2],
                    x[3].powi(2) - &x[1],
                ],
            )
        })
        .opt(
            -0.25,
            &[
                2f64.powf(-1.0 / 3.0),
                2f64.powf(-0.5),
                2f64.powf(-11.0 / 12.0),
                2f64.powf(-0.25),
            ],
        ),
        HsProblem::new(42, &[1.0; 4], |x| {
            let f = sq(&x[0] - 1.0) + sq(&x[1] - 2.0) + sq(&x[2] - 3.0) + sq(&x[3] - 4.0);
            m(
                f,
                vec![],
                vec![&x[0] - 2.0, x[2].powi(2) + x[3].powi(2) - 2.0],
            )
        })
        .opt(28.0 - 10.0 * s2, &[2.0, 2.0, 0.6 * s2, 0.8 * s2]),
        HsProblem::new(46, &[0.5 * s2, 1.75, 0.5, 2.0, 2.0], |x| {
            let f =
                sq(&x[0] - &x[1]) + sq(&x[2] - 1.0) + (&x[3] - 1.0).powi(4) + (&x[4] - 1.0).powi(6);
            let h1 = x[0].powi(2) * &x[3] + (&x[3] - &x[4]).sin() - 1.0;
            let h2 = &x[1] + x[2].powi(4) * x[3].powi(2) - 2.0;
            m(f, vec![], vec![h1, h2])
        })
        .opt(0.0, &[1.0; 5])
        .note("degenerate: the objective is flat to high order at x*, convergence is slow"),
        HsProblem::new(47, &[2.0, s2, -1.0, 2.0 - s2, 0.5], |x| {
            let f = sq(&x[0] - &x[1])
                + (&x[1] - &x[2]).powi(3)
                + (&x[2] - &x[3]).powi(4)
                + (&x[3] - &x[4]).powi(4);
            let h1 = &x[0] + x[1].powi(2) + x[2].powi(3) - 3.0;
            let h2 = &x[1] - x[2].powi(2) + &x[3] - 1.0;
            let h3 = &x[0] * &x[4] - 1.0;
            m(f, vec![], vec![h1, h2, h3])
        })
        .opt(0.0, &[1.0; 5]),
        HsProblem::new(48, &[3.0, 5.0, -3.0, 2.0, -2.0], |x| {
            let f = sq(&x[0] - 1.0) + sq(&x[1] - &x[2]) + sq(&x[3] - &x[4]);
            let h1 = sum(x.iter().cloned()) - 5.0;
            let h2 = &x[2] - 2.0 * (&x[3] + &x[4]) + 3.0;
            m(f, vec![], vec![h1, h2])
        })
        .opt(0.0, &[1.0; 5]),
        HsProblem::new(49, &[10.0, 7.0, 2.0, -3.0, 0.8], |x| {
            let f =
                sq(&x[0] - &x[1]) + sq(&x[2] - 1.0) + (&x[3] - 1.0).powi(4) + (&x[4] - 1.0).powi(6);
            let h1 = &x[0] + &x[1] + &x[2] + 4.0 * &x[3] - 7.0;
            let h2 = &x[2] + 5.0 * &x[4] - 6.0;
            m(f, vec![], vec![h1, h2])
        })
        .opt(0.0, &[1.0; 5])
        .note("degenerate: quartic and sextic terms make x* a singular minimum"),
        HsProblem::new(50, &[35.0, -31.0, 11.0, 5.0, -5.0], |x| {
            let f =
                sq(&x[0] - &x[1]) + sq(&x[1] - &x[2]) + (&x[2] - &x[3]).powi(4) + sq(&x[3] - &x[4]);
            let h1 = &x[0] + 2.0 * &x[1] + 3.0 * &x[2] - 6.0;
            let h2 = &x[1] + 2.0 * &x[2] + 3.0 * &x[3] - 6.0;
            let h3 = &x[2] + 2.0 * &x[3] + 3.0 * &x[4] - 6.0;
            m(f, vec![], vec![h1, h2, h3])
        })
        .opt(0.0, &[1.0; 5]),
        HsProblem::new(51, &[2.5, 0.5, 2.0, -1.0, 0.5], |x| {
            let f = sq(&x[0] - &x[1]) + sq(&x[1] + &x[2] - 2.0) + sq(&x[3] - 1.0) + sq(&x[4] - 1.0);
            let h1 = &x[0] + 3.0 * &x[1] - 4.0;
            let h2 = &x[2] + &x[3] - 2.0 * &x[4];
            let h3 = &x[1] - &x[4];
            m(f, vec![], vec![h1, h2, h3])
        })
        .opt(0.0, &[1.0; 5]),
        HsProblem::new(52, &[2.0; 5], |x| {
            let f = sq(4.0 * &x[0] - &x[1])
                + sq(&x[1] + &x[2] - 2.0)
                + sq(&x[3] - 1.0)
                + sq(&x[4] - 1.0);
            let h1 = &x[0] + 3.0 * &x[1];
            let h2 = &x[2] + &x[3] - 2.0 * &x[4];
            let h3 = &x[1] - &x[4];
            m(f, vec![], vec![h1, h2, h3])
        })
        .opt(
            1859.0 / 349.0,
            &[
                -33.0 / 349.0,
                11.0 / 349.0,
                180.0 / 349.0,
                -158.0 / 349.0,
                11.0 / 349.0,
            ],
        ),
        HsProblem::new(53, &[2.0; 5], |x| {
            let f = sq(&x[0] - &x[1]) + sq(&x[1] + &x[2] - 2.0) + sq(&x[3] - 1.0) + sq(&x[4] - 1.0);
            let h1 = &x[0] + 3.0 * &x[1];
            let h2 = &x[2] + &x[3] - 2.0 * &x[4];
            let h3 = &x[1] - &x[4];
            m(f, vec![], vec![h1, h2, h3])
        })
        .lo(&[-10.0; 5])
        .hi(&[10.0; 5])
        .opt(
            176.0 / 43.0,
            &[
                -33.0 / 43.0,
                11.0 / 43.0,
                27.0 / 43.0,
                -5.0 / 43.0,
                11.0 / 43.0,
            ],
        ),
        HsProblem::new(56, &[1.0, 1.0, 1.0, hs56_a, hs56_a, hs56_a, hs56_b], |x| {
            let s2 = |e: &Expr| e.sin().powi(2);
            m(
                -(&x[0] * &x[1] * &x[2]),
                vec![],
                vec![
                    &x[0] - 4.2 * s2(&x[3]),
                    &x[1] - 4.2 * s2(&x[4]),
                    &x[2] - 4.2 * s2(&x[5]),
                    &x[0] + 2.0 * &x[1] + 2.0 * &x[2] - 7.2 * s2(&x[6]),
                ],
            )
        })
        .opt(
            -3.456,
            &[
                2.4,
                1.2,
                1.2,
                (4.0f64 / 7.0).sqrt().asin(),
                (2.0f64 / 7.0).sqrt().asin(),
                (2.0f64 / 7.0).sqrt().asin(),
                pi / 2.0,
            ],
        ),
        HsProblem::new(61, &[0.0; 3], |x| {
            let f = 4.0 * x[0].powi(2) + 2.0 * x[1].powi(2) + 2.0 * x[2].powi(2) - 33.0 * &x[0]
                + 16.0 * &x[1]
                - 24.0 * &x[2];
            m(
                f,
                vec![],
                vec![
                    3.0 * &x[0] - 2.0 * x[1].powi(2) - 7.0,
                    4.0 * &x[0] - x[2].powi(2) - 11.0,
                ],
            )
        })
        .opt(
            -143.646_142_2,
            &[5.326_770_157, -2.118_998_639, 3.210_464_239],
        )
        .tol(1e-7),
        HsProblem::new(77, &[2.0; 5], |x| {
            let f = sq(&x[0] - 1.0)
                + sq(&x[0] - &x[1])
                + sq(&x[2] - 1.0)
                + (&x[3] - 1.0).powi(4)
                + (&x[4] - 1.0).powi(6);
            let h1 = x[0].powi(2) * &x[3] + (&x[3] - &x[4]).sin() - 2.0 * SQRT_2;
            let h2 = &x[1] + x[2].powi(4) * x[3].powi(2) - 8.0 - SQRT_2;
            m(f, vec![], vec![h1, h2])
        })
        .opt(
            0.241_505_128_5,
            &[1.166_172, 1.182_111, 1.380_257, 1.506_036, 0.610_920_3],
        )
        .tol(1e-5),
        HsProblem::new(78, &[-2.0, 1.5, 2.0, -1.0, -1.0], |x| {
            let f = x.iter().cloned().product::<Expr>();
            m(f, vec![], hs78_constraints(x))
        })
        .opt(
            -2.919_700_41,
            &[-1.717_143, 1.595_709, 1.827_247, -0.763_641_3, -0.763_645_0],
        )
        .tol(1e-5),
        HsProblem::new(79, &[2.0; 5], |x| {
            let f = sq(&x[0] - 1.0)
                + sq(&x[0] - &x[1])
                + sq(&x[1] - &x[2])
                + (&x[2] - &x[3]).powi(4)
                + (&x[3] - &x[4]).powi(4);
            let h1 = &x[0] + x[1].powi(2) + x[2].powi(3) - 2.0 - 3.0 * SQRT_2;
            let h2 = &x[1] - x[2].powi(2) + &x[3] + 2.0 - 2.0 * SQRT_2;
            let h3 = &x[0] * &x[4] - 2.0;
            m(f, vec![], vec![h1, h2, h3])
        })
        .opt(
            0.078_776_820_9,
            &[1.191_127, 1.362_603, 1.472_818, 1.635_017, 1.679_081],
        )
        .tol(1e-5),
        HsProblem::new(80, &[-2.0, 2.0, 2.0, -1.0, -1.0], |x| {
            let f = x.iter().cloned().product::<Expr>().exp();
            m(f, vec![], hs78_constraints(x))
        })
        .lo(&[-2.3, -2.3, -3.2, -3.2, -3.2])
        .hi(&[2.3, 2.3, 3.2, 3.2, 3.2])
        .opt(
            0.053_949_847_8,
            &[-1.717_143, 1.595_709, 1.827_247, -0.763_641_3, -0.763_645_0],
        )
        .tol(1e-5),
        HsProblem::new(81, &[-2.0, 2.0, 2.0, -1.0, -1.0], |x| {
            let f = x.iter().cloned().product::<Expr>().exp()
                - 0.5 * sq(x[0].powi(3) + x[1].powi(3) + 1.0);
            m(f, vec![], hs78_constraints(x))
        })
        .lo(&[-2.3, -2.3, -3.2, -3.2, -3.2])
        .hi(&[2.3, 2.3, 3.2, 3.2, 3.2])
        .opt(
            0.053_949_847_8,
            &[-1.717_143, 1.595_709, 1.827_247, -0.763_641_3, -0.763_645_0],
        )
        .tol(1e-5),
        HsProblem::new(111, &[-2.3; 10], |x| {
            let e: Vec<Expr> = x.iter().map(Expr::exp).collect();
            let total = sum(e.iter().cloned());
            let f = sum((0..10).map(|j| &e[j] * (HS111_C[j] + &x[j] - total.ln())));
            let h1 = &e[0] + 2.0 * &e[1] + 2.0 * &e[2] + &e[5] + &e[9] - 2.0;
            let h2 = &e[3] + 2.0 * &e[4] + &e[5] + &e[6] - 1.0;
            let h3 = &e[2] + &e[6] + &e[7] + 2.0 * &e[8] + &e[9] - 1.0;
            m(f, vec![], vec![h1, h2, h3])
        })
        .lo(&[-100.0; 10])
        .hi(&[100.0; 10])
        .opt(-47.761_090_26, &HS111_X_STAR)
        .tol(1e-5),
        HsProblem::new(112, &[0.1; 10], |x| {
            let total = sum(x.iter().cloned());
            let f = sum((0..10).map(|j| &x[j] * (HS111_C[j] + (&x[j] / &total).ln())));
            let h1 = &x[0] + 2.0 * &x[1] + 2.0 * &x[2] + &x[5] + &x[9] - 2.0;
            let h2 = &x[3] + 2.0 * &x[4] + &x[5] + &x[6] - 1.0;
            let h3 = &x[2] + &x[6] + &x[7] + 2.0 * &x[8] + &x[9] - 1.0;
            m(f, vec![], vec![h1, h2, h3])
        })
        .lo(&[1e-6; 10])
        // HS 112 is HS 111 with x = exp(y): its x* is exp of HS 111's.
        .opt(-47.761_090_26, &HS111_X_STAR.map(f64::exp))
        .tol(1e-5),
        // ---- inequality constrained
        HsProblem::new(10, &[-10.0, 10.0], |x| {
            let g = -3.0 * x[0].powi(2) + 2.0 * &x[0] * &x[1] - x[1].powi(2) + 1.0;
            m(&x[0] - &x[1], vec![g], vec![])
        })
        .opt(-1.0, &[0.0, 1.0]),
        HsProblem::new(11, &[4.9, 0.1], |x| {
            let f = sq(&x[0] - 5.0) + x[1].powi(2) - 25.0;
            m(f, vec![-x[0].powi(2) + &x[1]], vec![])
        })
        .opt(-8.498_464_223, &[1.234_772_758, 1.524_663_760]),
        HsProblem::new(12, &[0.0, 0.0], |x| {
            let f = 0.5 * x[0].powi(2) + x[1].powi(2) - &x[0] * &x[1] - 7.0 * &x[0] - 7.0 * &x[1];
            m(f, vec![25.0 - 4.0 * x[0].powi(2) - x[1].powi(2)], vec![])
        })
        .opt(-30.0, &[2.0, 3.0]),
        HsProblem::new(13, &[-2.0, -2.0], |x| {
            let f = sq(&x[0] - 2.0) + x[1].powi(2);
            m(f, vec![(1.0 - &x[0]).powi(3) - &x[1]], vec![])
        })
        .lo(&[0.0, 0.0])
        .opt(1.0, &[1.0, 0.0])
        .note("degenerate: no constraint qualification holds at x* (a cusp), no KKT multipliers"),
        HsProblem::new(15, &[-2.0, 1.0], |x| {
            m(
                rosen(x),
                vec![&x[0] * &x[1] - 1.0, &x[0] + x[1].powi(2)],
                vec![],
            )
        })
        .hi(&[0.5, INF])
        .opt(306.5, &[0.5, 2.0]),
        HsProblem::new(16, &[-2.0, 1.0], |x| {
            m(
                rosen(x),
                vec![&x[0] + x[1].powi(2), x[0].powi(2) + &x[1]],
                vec![],
            )
        })
        .lo(&[-0.5, NINF])
        .hi(&[0.5, 1.0])
        .opt(0.25, &[0.5, 0.25]),
        HsProblem::new(17, &[-2.0, 1.0], |x| {
            m(
                rosen(x),
                vec![x[1].powi(2) - &x[0], x[0].powi(2) - &x[1]],
                vec![],
            )
        })
        .lo(&[-0.5, NINF])
        .hi(&[0.5, 1.0])
        .opt(1.0, &[0.0, 0.0]),
        HsProblem::new(18, &[2.0, 2.0], |x| {
            let f = 0.01 * x[0].powi(2) + x[1].powi(2);
            m(
                f,
                vec![&x[0] * &x[1] - 25.0, x[0].powi(2) + x[1].powi(2) - 25.0],
                vec![],
            )
        })
        .lo(&[2.0, 0.0])
        .hi(&[50.0, 50.0])
        .opt(5.0, &[250f64.sqrt(), 2.5f64.sqrt()]),
        HsProblem::new(19, &[20.1, 5.84], |x| {
            let f = (&x[0] - 10.0).powi(3) + (&x[1] - 20.0).powi(3);
            m(
                f,
                vec![
                    sq(&x[0] - 5.0) + sq(&x[1] - 5.0) - 100.0,
                    -sq(&x[1] - 5.0) - sq(&x[0] - 6.0) + 82.81,
                ],
                vec![],
            )
        })
        .lo(&[13.0, 0.0])
        .hi(&[100.0, 100.0])
        .opt(-6961.813_875_6, &[14.095, 0.842_960_789]),
        HsProblem::new(20, &[-2.0, 1.0], |x| {
            m(
                rosen(x),
                vec![
                    &x[0] + x[1].powi(2),
                    x[0].powi(2) + &x[1],
                    x[0].powi(2) + x[1].powi(2) - 1.0,
                ],
                vec![],
            )
        })
        .lo(&[-0.5, NINF])
        .hi(&[0.5, INF])
        .opt(81.5 - 25.0 * s3, &[0.5, 0.5 * s3]),
        HsProblem::new(21, &[-1.0, -1.0], |x| {
            let f = 0.01 * x[0].powi(2) + x[1].powi(2) - 100.0;
            m(f, vec![10.0 * &x[0] - &x[1] - 10.0], vec![])
        })
        .lo(&[2.0, -50.0])
        .hi(&[50.0, 50.0])
        .opt(-99.96, &[2.0, 0.0]),
        HsProblem::new(22, &[2.0, 2.0], |x| {
            let f = sq(&x[0] - 2.0) + sq(&x[1] - 1.0);
            m(f, vec![2.0 - &x[0] - &x[1], &x[1] - x[0].powi(2)], vec![])
        })
        .opt(1.0, &[1.0, 1.0]),
        HsProblem::new(23, &[3.0, 1.0], |x| {
            let f = x[0].powi(2) + x[1].powi(2);
            m(
                f,
                vec![
                    &x[0] + &x[1] - 1.0,
                    x[0].powi(2) + x[1].powi(2) - 1.0,
                    9.0 * x[0].powi(2) + x[1].powi(2) - 9.0,
                    x[0].powi(2) - &x[1],
                    x[1].powi(2) - &x[0],
                ],
                vec![],
            )
        })
        .lo(&[-50.0, -50.0])
        .hi(&[50.0, 50.0])
        .opt(2.0, &[1.0, 1.0]),
        HsProblem::new(24, &[1.0, 0.5], |x| {
            let f = (sq(&x[0] - 3.0) - 9.0) * x[1].powi(3) / (27.0 * 3f64.sqrt());
            m(
                f,
                vec![
                    &x[0] / 3f64.sqrt() - &x[1],
                    &x[0] + 3f64.sqrt() * &x[1],
                    -&x[0] - 3f64.sqrt() * &x[1] + 6.0,
                ],
                vec![],
            )
        })
        .lo(&[0.0, 0.0])
        .opt(-1.0, &[3.0, s3]),
        HsProblem::new(29, &[1.0, 1.0, 1.0], |x| {
            m(
                -(&x[0] * &x[1] * &x[2]),
                vec![-x[0].powi(2) - 2.0 * x[1].powi(2) - 4.0 * x[2].powi(2) + 48.0],
                vec![],
            )
        })
        .opt(-16.0 * s2, &[4.0, 2.0 * s2, 2.0])
        .note("symmetric: the sign patterns (4, -2 sqrt2, -2) etc. are optimal too"),
        HsProblem::new(30, &[1.0, 1.0, 1.0], |x| {
            let f = x[0].powi(2) + x[1].powi(2) + x[2].powi(2);
            m(f, vec![x[0].powi(2) + x[1].powi(2) - 1.0], vec![])
        })
        .lo(&[1.0, -10.0, -10.0])
        .hi(&[10.0, 10.0, 10.0])
        .opt(1.0, &[1.0, 0.0, 0.0])
        .note("degenerate: the constraint and the bound x1 >= 1 are both active at x*"),
        HsProblem::new(31, &[1.0, 1.0, 1.0], |x| {
            let f = 9.0 * x[0].powi(2) + x[1].powi(2) + 9.0 * x[2].powi(2);
            m(f, vec![&x[0] * &x[1] - 1.0], vec![])
        })
        .lo(&[-10.0, 1.0, -10.0])
        .hi(&[10.0, 10.0, 1.0])
        .opt(6.0, &[1.0 / s3, s3, 0.0]),
        HsProblem::new(33, &[0.0, 0.0, 3.0], |x| {
            let f = (&x[0] - 1.0) * (&x[0] - 2.0) * (&x[0] - 3.0) + &x[2];
            m(
                f,
                vec![
                    x[2].powi(2) - x[0].powi(2) - x[1].powi(2),
                    x[0].powi(2) + x[1].powi(2) + x[2].powi(2) - 4.0,
                ],
                vec![],
            )
        })
        .lo(&[0.0, 0.0, 0.0])
        .hi(&[INF, INF, 5.0])
        .opt(s2 - 6.0, &[0.0, s2, s2]),
        HsProblem::new(34, &[0.0, 1.05, 2.9], |x| {
            m(-&x[0], vec![&x[1] - x[0].exp(), &x[2] - x[1].exp()], vec![])
        })
        .lo(&[0.0, 0.0, 0.0])
        .hi(&[100.0, 100.0, 10.0])
        .opt(-(10f64.ln().ln()), &[10f64.ln().ln(), 10f64.ln(), 10.0]),
        HsProblem::new(35, &[0.5, 0.5, 0.5], |x| {
            let f = 9.0 - 8.0 * &x[0] - 6.0 * &x[1] - 4.0 * &x[2]
                + 2.0 * x[0].powi(2)
                + 2.0 * x[1].powi(2)
                + x[2].powi(2)
                + 2.0 * &x[0] * &x[1]
                + 2.0 * &x[0] * &x[2];
            m(f, vec![3.0 - &x[0] - &x[1] - 2.0 * &x[2]], vec![])
        })
        .lo(&[0.0; 3])
        .opt(1.0 / 9.0, &[4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0]),
        HsProblem::new(36, &[10.0, 10.0, 10.0], |x| {
            m(
                -(&x[0] * &x[1] * &x[2]),
                vec![72.0 - &x[0] - 2.0 * &x[1] - 2.0 * &x[2]],
                vec![],
            )
        })
        .lo(&[0.0; 3])
        .hi(&[20.0, 11.0, 42.0])
        .opt(-3300.0, &[20.0, 11.0, 15.0]),
        HsProblem::new(37, &[10.0, 10.0, 10.0], |x| {
            m(
                -(&x[0] * &x[1] * &x[2]),
                vec![
                    72.0 - &x[0] - 2.0 * &x[1] - 2.0 * &x[2],
                    &x[0] + 2.0 * &x[1] + 2.0 * &x[2],
                ],
                vec![],
            )
        })
        .lo(&[0.0; 3])
        .hi(&[42.0; 3])
        .opt(-3456.0, &[24.0, 12.0, 12.0]),
        HsProblem::new(43, &[0.0; 4], |x| {
            let f = x[0].powi(2) + x[1].powi(2) + 2.0 * x[2].powi(2) + x[3].powi(2)
                - 5.0 * &x[0]
                - 5.0 * &x[1]
                - 21.0 * &x[2]
                + 7.0 * &x[3];
            let q = |a: f64, b: f64, c: f64, d: f64| {
                a * x[0].powi(2) + b * x[1].powi(2) + c * x[2].powi(2) + d * x[3].powi(2)
            };
            m(
                f,
                vec![
                    8.0 - q(1.0, 1.0, 1.0, 1.0) - &x[0] + &x[1] - &x[2] + &x[3],
                    10.0 - q(1.0, 2.0, 1.0, 2.0) + &x[0] + &x[3],
                    5.0 - q(2.0, 1.0, 1.0, 0.0) - 2.0 * &x[0] + &x[1] + &x[3],
                ],
                vec![],
            )
        })
        .opt(-44.0, &[0.0, 1.0, 2.0, -1.0]),
        HsProblem::new(44, &[0.0; 4], |x| {
            let f = &x[0] - &x[1] - &x[2] - &x[0] * &x[2] + &x[0] * &x[3] + &x[1] * &x[2]
                - &x[1] * &x[3];
            m(
                f,
                vec![
                    8.0 - &x[0] - 2.0 * &x[1],
                    12.0 - 4.0 * &x[0] - &x[1],
                    12.0 - 3.0 * &x[0] - 4.0 * &x[1],
                    8.0 - 2.0 * &x[2] - &x[3],
                    8.0 - &x[2] - 2.0 * &x[3],
                    5.0 - &x[2] - &x[3],
                ],
                vec![],
            )
        })
        .lo(&[0.0; 4])
        .opt(-15.0, &[0.0, 3.0, 0.0, 4.0])
        .note("nonconvex bilinear objective: several vertices are local minima"),
        HsProblem::new(57, &[0.42, 5.0], |x| {
            let f = sum((0..44).map(|i| {
                sq(HS57_B[i] - &x[0] - (0.49 - &x[0]) * (-(&x[1] * (HS57_A[i] - 8.0))).exp())
            }));
            m(f, vec![0.49 * &x[1] - &x[0] * &x[1] - 0.09], vec![])
        })
        .lo(&[0.4, -4.0])
        .opt(0.028_459_669_7, &[0.419_952_675, 1.284_845_629])
        .tol(1e-5),
        HsProblem::new(64, &[1.0, 1.0, 1.0], |x| {
            let f = 5.0 * &x[0]
                + 50000.0 / &x[0]
                + 20.0 * &x[1]
                + 72000.0 / &x[1]
                + 10.0 * &x[2]
                + 144000.0 / &x[2];
            m(
                f,
                vec![1.0 - 4.0 / &x[0] - 32.0 / &x[1] - 120.0 / &x[2]],
                vec![],
            )
        })
        .lo(&[1e-5; 3])
        .opt(6299.842_428, &[108.734_717_5, 85.126_139_42, 204.324_707_8])
        .tol(1e-7),
        HsProblem::new(65, &[-5.0, 5.0, 0.0], |x| {
            let f = sq(&x[0] - &x[1]) + sq(&x[0] + &x[1] - 10.0) / 9.0 + sq(&x[2] - 5.0);
            m(
                f,
                vec![48.0 - x[0].powi(2) - x[1].powi(2) - x[2].powi(2)],
                vec![],
            )
        })
        .lo(&[-4.5, -4.5, -5.0])
        .hi(&[4.5, 4.5, 5.0])
        .opt(
            0.953_528_856_7,
            &[3.650_461_821, 3.650_461_68, 4.620_417_051],
        )
        .tol(1e-6),
        HsProblem::new(66, &[0.0, 1.05, 2.9], |x| {
            m(
                0.2 * &x[2] - 0.8 * &x[0],
                vec![&x[1] - x[0].exp(), &x[2] - x[1].exp()],
                vec![],
            )
        })
        .lo(&[0.0; 3])
        .hi(&[100.0, 100.0, 10.0])
        .opt(
            0.518_163_274_1,
            &[0.184_126_487_9, 1.202_167_873, 3.327_322_322],
        )
        .tol(1e-7),
        HsProblem::new(72, &[1.0; 4], |x| {
            let f = 1.0 + sum(x.iter().cloned());
            m(
                f,
                vec![
                    0.0401 - 4.0 / &x[0] - 2.25 / &x[1] - 1.0 / &x[2] - 0.25 / &x[3],
                    0.010085 - 0.16 / &x[0] - 0.36 / &x[1] - 0.64 / &x[2] - 0.64 / &x[3],
                ],
                vec![],
            )
        })
        .lo(&[0.001; 4])
        .hi(&[4e5, 3e5, 2e5, 1e5])
        .opt(727.679_37, &[193.407_1, 179.547_5, 185.018_6, 168.706_2])
        .tol(1e-5),
        HsProblem::new(76, &[0.5; 4], |x| {
            let f = x[0].powi(2) + 0.5 * x[1].powi(2) + x[2].powi(2) + 0.5 * x[3].powi(2)
                - &x[0] * &x[2]
                + &x[2] * &x[3]
                - &x[0]
                - 3.0 * &x[1]
                + &x[2]
                - &x[3];
            m(
                f,
                vec![
                    5.0 - &x[0] - 2.0 * &x[1] - &x[2] - &x[3],
                    4.0 - 3.0 * &x[0] - &x[1] - 2.0 * &x[2] + &x[3],
                    &x[1] + 4.0 * &x[2] - 1.5,
                ],
                vec![],
            )
        })
        .lo(&[0.0; 4])
        .opt(-4.681_818_181, &[3.0 / 11.0, 23.0 / 11.0, 0.0, 6.0 / 11.0]),
        HsProblem::new(83, &[78.0, 33.0, 27.0, 27.0, 27.0], |x| {
            let f = 5.357_854_7 * x[2].powi(2) + 0.835_689_1 * &x[0] * &x[4] + 37.293_239 * &x[0]
                - 40792.141;
            let a = 85.334_407 + 0.005_685_8 * &x[1] * &x[4] + 0.000_626_2 * &x[0] * &x[3]
                - 0.002_205_3 * &x[2] * &x[4];
            let b = 80.512_49
                + 0.007_131_7 * &x[1] * &x[4]
                + 0.002_995_5 * &x[0] * &x[1]
                + 0.002_181_3 * x[2].powi(2);
            let c = 9.300_961
                + 0.004_702_6 * &x[2] * &x[4]
                + 0.001_254_7 * &x[0] * &x[2]
                + 0.001_908_5 * &x[2] * &x[3];
            m(
                f,
                vec![
                    a.clone(),
                    92.0 - a,
                    b.clone() - 90.0,
                    110.0 - b,
                    c.clone() - 20.0,
                    25.0 - c,
                ],
                vec![],
            )
        })
        .lo(&[78.0, 33.0, 27.0, 27.0, 27.0])
        .hi(&[102.0, 45.0, 45.0, 45.0, 45.0])
        .opt(
            -30665.538_67,
            &[78.0, 33.0, 29.995_256_03, 45.0, 36.775_812_90],
        )
        .tol(1e-7),
        HsProblem::new(86, &[0.0, 0.0, 0.0, 0.0, 1.0], |x| {
            let mut f = Expr::from(0.0);
            for j in 0..5 {
                f += HS86_E[j] * &x[j] + HS86_D[j] * x[j].powi(3);
                for i in 0..5 {
                    f += HS86_C[i][j] * &x[i] * &x[j];
                }
            }
            let g = (0..10)
                .map(|i| sum((0..5).map(|j| HS86_A[i][j] * &x[j])) - HS86_B[i])
                .collect();
            m(f, g, vec![])
        })
        .lo(&[0.0; 5])
        .opt(
            -32.348_678_97,
            &[0.3, 0.333_467_61, 0.4, 0.428_310_10, 0.223_964_87],
        )
        .tol(1e-6),
        HsProblem::new(93, &[5.54, 4.4, 12.02, 11.82, 0.702, 0.852], |x| {
            let p = &x[0] * &x[3] * (&x[0] + &x[1] + &x[2]);
            let q = &x[1] * &x[2] * (&x[0] + 1.57 * &x[1] + &x[3]);
            let f =
                0.0204 * &p + 0.0187 * &q + 0.0607 * &p * x[4].powi(2) + 0.0437 * &q * x[5].powi(2);
            let g1 = 0.001 * x.iter().cloned().product::<Expr>() - 2.07;
            let g2 = 1.0 - 0.00062 * &p * x[4].powi(2) - 0.00058 * &q * x[5].powi(2);
            m(f, vec![g1, g2], vec![])
        })
        .lo(&[0.0; 6])
        .opt(
            135.075_961,
            &[
                5.332_666,
                4.656_744,
                10.432_99,
                12.082_30,
                0.752_607_4,
                0.878_650_84,
            ],
        )
        .tol(1e-5),
        HsProblem::new(95, &[0.0; 6], |x| {
            hs95_family(x, [4.97, -1.88, -29.08, -78.02])
        })
        .lo(&[0.0; 6])
        .hi(&HS95_HI)
        .opt(0.015_619_514, &[0.0, 0.0, 0.0, 0.0, 0.0, 4.97 / 1495.5])
        .tol(1e-6),
        HsProblem::new(96, &[0.0; 6], |x| {
            hs95_family(x, [4.97, -1.88, -69.08, -118.02])
        })
        .lo(&[0.0; 6])
        .hi(&HS95_HI)
        .opt(0.015_619_514, &[0.0, 0.0, 0.0, 0.0, 0.0, 4.97 / 1495.5])
        .tol(1e-6),
        HsProblem::new(97, &[0.0; 6], |x| {
            hs95_family(x, [32.97, 25.12, -29.08, -78.02])
        })
        .lo(&[0.0; 6])
        .hi(&HS95_HI)
        .opt(3.135_809_1, &hs97_x_star())
        .tol(1e-6)
        .note("nonconvex bilinear constraints: other local minima exist (e.g. f = 4.0712)"),
        HsProblem::new(98, &[0.0; 6], |x| {
            hs95_family(x, [32.97, 25.12, -124.08, -173.02])
        })
        .lo(&[0.0; 6])
        .hi(&HS95_HI)
        .opt(3.135_809_1, &hs97_x_star())
        .tol(1e-6)
        .note("nonconvex bilinear constraints: other local minima exist (e.g. f = 4.0712)"),
        HsProblem::new(100, &[1.0, 2.0, 0.0, 4.0, 0.0, 1.0, 1.0], |x| {
            let f = sq(&x[0] - 10.0)
                + 5.0 * sq(&x[1] - 12.0)
                + x[2].powi(4)
                + 3.0 * sq(&x[3] - 11.0)
                + 10.0 * x[4].powi(6)
                + 7.0 * x[5].powi(2)
                + x[6].powi(4)
                - 4.0 * &x[5] * &x[6]
                - 10.0 * &x[5]
                - 8.0 * &x[6];
            m(
                f,
                vec![
                    127.0
                        - 2.0 * x[0].powi(2)
                        - 3.0 * x[1].powi(4)
                        - &x[2]
                        - 4.0 * x[3].powi(2)
                        - 5.0 * &x[4],
                    282.0 - 7.0 * &x[0] - 3.0 * &x[1] - 10.0 * x[2].powi(2) - &x[3] + &x[4],
                    196.0 - 23.0 * &x[0] - x[1].powi(2) - 6.0 * x[5].powi(2) + 8.0 * &x[6],
                    -4.0 * x[0].powi(2) - x[1].powi(2) + 3.0 * &x[0] * &x[1]
                        - 2.0 * x[2].powi(2)
                        - 5.0 * &x[5]
                        + 11.0 * &x[6],
                ],
                vec![],
            )
        })
        .opt(
            680.630_057_3,
            &[
                2.330_499,
                1.951_372,
                -0.477_541_4,
                4.365_726,
                -0.624_487_0,
                1.038_131,
                1.594_227,
            ],
        )
        .tol(1e-6),
        HsProblem::new(104, &[6.0, 3.0, 0.4, 0.2, 6.0, 6.0, 1.0, 0.5], |x| {
            let obj = 0.4 * x[0].powf(0.67) * x[6].powf(-0.67)
                + 0.4 * x[1].powf(0.67) * x[7].powf(-0.67)
                + 10.0
                - &x[0]
                - &x[1];
            let g = vec![
                1.0 - 0.0588 * &x[4] * &x[6] - 0.1 * &x[0],
                1.0 - 0.0588 * &x[5] * &x[7] - 0.1 * &x[0] - 0.1 * &x[1],
                1.0 - 4.0 * &x[2] / &x[4]
                    - 2.0 * x[2].powf(-0.71) / &x[4]
                    - 0.0588 * x[2].powf(-1.3) * &x[6],
                1.0 - 4.0 * &x[3] / &x[5]
                    - 2.0 * x[3].powf(-0.71) / &x[5]
                    - 0.0588 * x[3].powf(-1.3) * &x[7],
                obj.clone() - 0.1,
                4.2 - obj.clone(),
            ];
            m(obj, g, vec![])
        })
        .lo(&[0.1; 8])
        .hi(&[10.0; 8])
        .opt(
            3.951_163_439_6,
            &[
                6.465_114,
                2.232_709,
                0.667_397_5,
                0.595_756_4,
                5.932_676,
                5.527_235,
                1.013_322,
                0.400_668_2,
            ],
        )
        .tol(1e-5),
        HsProblem::new(
            113,
            &[2.0, 3.0, 5.0, 5.0, 1.0, 2.0, 7.0, 3.0, 6.0, 10.0],
            |x| {
                let f = x[0].powi(2) + x[1].powi(2) + &x[0] * &x[1] - 14.0 * &x[0] - 16.0 * &x[1]
                    + sq(&x[2] - 10.0)
                    + 4.0 * sq(&x[3] - 5.0)
                    + sq(&x[4] - 3.0)
                    + 2.0 * sq(&x[5] - 1.0)
                    + 5.0 * x[6].powi(2)
                    + 7.0 * sq(&x[7] - 11.0)
                    + 2.0 * sq(&x[8] - 10.0)
                    + sq(&x[9] - 7.0)
                    + 45.0;
                let g = vec![
                    105.0 - 4.0 * &x[0] - 5.0 * &x[1] + 3.0 * &x[6] - 9.0 * &x[7],
                    -10.0 * &x[0] + 8.0 * &x[1] + 17.0 * &x[6] - 2.0 * &x[7],
                    8.0 * &x[0] - 2.0 * &x[1] - 5.0 * &x[8] + 2.0 * &x[9] + 12.0,
                    -3.0 * sq(&x[0] - 2.0) - 4.0 * sq(&x[1] - 3.0) - 2.0 * x[2].powi(2)
                        + 7.0 * &x[3]
                        + 120.0,
                    -5.0 * x[0].powi(2) - 8.0 * &x[1] - sq(&x[2] - 6.0) + 2.0 * &x[3] + 40.0,
                    -0.5 * sq(&x[0] - 8.0) - 2.0 * sq(&x[1] - 4.0) - 3.0 * x[4].powi(2)
                        + &x[5]
                        + 30.0,
                    -x[0].powi(2) - 2.0 * sq(&x[1] - 2.0) + 2.0 * &x[0] * &x[1] - 14.0 * &x[4]
                        + 6.0 * &x[5],
                    3.0 * &x[0] - 6.0 * &x[1] - 12.0 * sq(&x[8] - 8.0) + 7.0 * &x[9],
                ];
                m(f, g, vec![])
            },
        )
        .opt(
            24.306_209_1,
            &[
                2.171_996,
                2.363_683,
                8.773_926,
                5.095_984,
                0.990_654_8,
                1.430_574,
                1.321_644,
                9.828_726,
                8.280_092,
                8.375_927,
            ],
        )
        .tol(1e-5),
        // ---- mixed equalities and inequalities
        HsProblem::new(14, &[2.0, 2.0], |x| {
            let f = sq(&x[0] - 2.0) + sq(&x[1] - 1.0);
            m(
                f,
                vec![-x[0].powi(2) / 4.0 - x[1].powi(2) + 1.0],
                vec![&x[0] - 2.0 * &x[1] + 1.0],
            )
        })
        .opt(
            9.0 - 23.0 * 7f64.sqrt() / 8.0,
            &[0.5 * (7f64.sqrt() - 1.0), 0.25 * (7f64.sqrt() + 1.0)],
        ),
        HsProblem::new(32, &[0.1, 0.7, 0.2], |x| {
            let f = sq(&x[0] + 3.0 * &x[1] + &x[2]) + 4.0 * sq(&x[0] - &x[1]);
            m(
                f,
                vec![6.0 * &x[1] + 4.0 * &x[2] - x[0].powi(3) - 3.0],
                vec![1.0 - &x[0] - &x[1] - &x[2]],
            )
        })
        .lo(&[0.0; 3])
        .opt(1.0, &[0.0, 0.0, 1.0]),
        HsProblem::new(41, &[2.0; 4], |x| {
            m(
                2.0 - &x[0] * &x[1] * &x[2],
                vec![],
                vec![&x[0] + 2.0 * &x[1] + 2.0 * &x[2] - &x[3]],
            )
        })
        .lo(&[0.0; 4])
        .hi(&[1.0, 1.0, 1.0, 2.0])
        .opt(52.0 / 27.0, &[2.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 2.0]),
        HsProblem::new(55, &[1.0, 2.0, 0.0, 0.0, 0.0, 2.0], |x| {
            let f = &x[0] + 2.0 * &x[1] + 4.0 * &x[4] + (&x[0] * &x[3]).exp();
            m(
                f,
                vec![],
                vec![
                    &x[0] + 2.0 * &x[1] + 5.0 * &x[4] - 6.0,
                    &x[0] + &x[1] + &x[2] - 3.0,
                    &x[3] + &x[4] + &x[5] - 2.0,
                    &x[0] + &x[3] - 1.0,
                    &x[1] + &x[4] - 2.0,
                    &x[2] + &x[5] - 2.0,
                ],
            )
        })
        .lo(&[0.0; 6])
        .hi(&[1.0, INF, INF, 1.0, INF, INF])
        .opt(
            19.0 / 3.0,
            &[0.0, 4.0 / 3.0, 5.0 / 3.0, 1.0, 2.0 / 3.0, 1.0 / 3.0],
        )
        .note("degenerate: the six equalities have rank five (linearly dependent Jacobian)"),
        HsProblem::new(60, &[2.0; 3], |x| {
            let f = sq(&x[0] - 1.0) + sq(&x[0] - &x[1]) + (&x[1] - &x[2]).powi(4);
            m(
                f,
                vec![],
                vec![&x[0] * (1.0 + x[1].powi(2)) + x[2].powi(4) - 4.0 - 3.0 * 2f64.sqrt()],
            )
        })
        .lo(&[-10.0; 3])
        .hi(&[10.0; 3])
        .opt(
            0.032_568_200_25,
            &[1.104_859_024, 1.196_674_194, 1.535_262_257],
        )
        .tol(1e-7),
        HsProblem::new(63, &[2.0; 3], |x| {
            let f = 1000.0
                - x[0].powi(2)
                - 2.0 * x[1].powi(2)
                - x[2].powi(2)
                - &x[0] * &x[1]
                - &x[0] * &x[2];
            m(
                f,
                vec![],
                vec![
                    8.0 * &x[0] + 14.0 * &x[1] + 7.0 * &x[2] - 56.0,
                    x[0].powi(2) + x[1].powi(2) + x[2].powi(2) - 25.0,
                ],
            )
        })
        .lo(&[0.0; 3])
        .opt(
            961.715_172_1,
            &[3.512_118_414, 0.216_988_174_1, 3.552_174_034],
        )
        .tol(1e-7),
        HsProblem::new(71, &[1.0, 5.0, 5.0, 1.0], |x| {
            m(
                &x[0] * &x[3] * (&x[0] + &x[1] + &x[2]) + &x[2],
                vec![&x[0] * &x[1] * &x[2] * &x[3] - 25.0],
                vec![sum(x.iter().map(|v| v.powi(2))) - 40.0],
            )
        })
        .lo(&[1.0; 4])
        .hi(&[5.0; 4])
        .opt(17.014_017_3, &[1.0, 4.742_999_6, 3.821_149_9, 1.379_408_3])
        .tol(1e-7),
        HsProblem::new(73, &[1.0; 4], |x| {
            let f = 24.55 * &x[0] + 26.75 * &x[1] + 39.0 * &x[2] + 40.5 * &x[3];
            let g1 = 2.3 * &x[0] + 5.6 * &x[1] + 11.1 * &x[2] + 1.3 * &x[3] - 5.0;
            let g2 = 12.0 * &x[0] + 11.9 * &x[1] + 41.8 * &x[2] + 52.1 * &x[3]
                - 21.0
                - 1.645
                    * (0.28 * x[0].powi(2)
                        + 0.19 * x[1].powi(2)
                        + 20.5 * x[2].powi(2)
                        + 0.62 * x[3].powi(2))
                    .sqrt();
            m(f, vec![g1, g2], vec![sum(x.iter().cloned()) - 1.0])
        })
        .lo(&[0.0; 4])
        .opt(29.894_378, &[0.635_521_6, 0.0, 0.312_701_9, 0.051_776_55])
        .tol(1e-6),
    ]
}

/// The constraints shared by HS 78, 80 and 81.
fn hs78_constraints(x: &[Expr]) -> Vec<Expr> {
    vec![
        sum(x.iter().map(|v| v.powi(2))) - 10.0,
        &x[1] * &x[2] - 5.0 * &x[3] * &x[4],
        x[0].powi(3) + x[1].powi(3) + 1.0,
    ]
}

/// Evaluates `f` and `(g, g_l, g_u)` at a point with the compiled functions (for data checks).
pub fn evaluate(p: &HsProblem, x: &[f64]) -> (f64, Vec<f64>, Vec<f64>, Vec<f64>) {
    let (xs, f, g, g_l, g_u) = p.constraints();
    let fv = ocp_ad::Function::new("f", &xs, &[f])
        .and_then(|fun| fun.eval(x))
        .map_or(f64::NAN, |v| v[0]);
    let gv = ocp_ad::Function::new("g", &xs, &g)
        .and_then(|fun| fun.eval(x))
        .unwrap_or_else(|_| vec![f64::NAN; g_l.len()]);
    (fv, gv, g_l, g_u)
}
