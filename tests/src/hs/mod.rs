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

mod bounded_and_equality;
mod inequality;

/// The problems of the collection used here.
pub fn problems() -> Vec<HsProblem> {
    let mut all = bounded_and_equality::problems();
    all.extend(inequality::problems());
    all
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
