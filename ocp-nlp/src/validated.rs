//! The one validation of an NLP: [`ValidatedNlp`] reads a problem's dimensions, bounds,
//! derivative patterns and starting point once, checks them against one rule set, and is the
//! problem both the interior-point and the SQP solver consume.
//!
//! The rules:
//! - a bound of magnitude at least [`INFINITE_BOUND`] (1e19, Ipopt's `nlp_lower_bound_inf` and
//!   `nlp_upper_bound_inf`) is absent, and is stored as `-inf` / `+inf`;
//! - no bound is NaN, `lower <= upper`, and a pair is not `[+inf, +inf]` or `[-inf, -inf]`
//!   ([`BoundError`]); `lower == upper` fixes a variable or makes a row an equality;
//! - every Jacobian entry lies in the `m x n` matrix and every Hessian entry in the `n x n`
//!   one ([`NlpError::PatternOutOfRange`]); a Hessian entry above the diagonal is taken as
//!   its mirror image below it (the matrix is symmetric);
//! - the starting point, and a warm start's multipliers, are finite and of the problem's
//!   lengths.

use crate::error::{BoundError, BoundOn, Matrix, NlpError};
use crate::problem::NlpProblem;
use crate::WarmStart;

/// Bounds of at least this magnitude are infinite (Ipopt's `nlp_upper_bound_inf`).
pub const INFINITE_BOUND: f64 = 1e19;

/// Which bounds a variable or constraint row has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundKind {
    /// Neither bound.
    Free,
    /// A lower bound only.
    Lower,
    /// An upper bound only.
    Upper,
    /// Both bounds, `lower < upper`.
    Range,
    /// `lower == upper`: a fixed variable or an equality row.
    Fixed,
}

impl BoundKind {
    /// True if there is a (finite) lower bound.
    pub fn has_lower(self) -> bool {
        matches!(self, BoundKind::Lower | BoundKind::Range | BoundKind::Fixed)
    }

    /// True if there is a (finite) upper bound.
    pub fn has_upper(self) -> bool {
        matches!(self, BoundKind::Upper | BoundKind::Range | BoundKind::Fixed)
    }
}

/// `v` with magnitudes of at least [`INFINITE_BOUND`] made infinite.
pub fn normalize_bound(v: f64) -> f64 {
    if v >= INFINITE_BOUND {
        f64::INFINITY
    } else if v <= -INFINITE_BOUND {
        f64::NEG_INFINITY
    } else {
        v
    }
}

/// The kind of the bound pair `[lower, upper]` of item `index`, or why it is invalid.
pub fn classify_bounds(
    on: BoundOn,
    index: usize,
    lower: f64,
    upper: f64,
) -> Result<BoundKind, BoundError> {
    let (l, u) = (normalize_bound(lower), normalize_bound(upper));
    if l.is_nan() || u.is_nan() {
        return Err(BoundError::NaN {
            on,
            index,
            lower,
            upper,
        });
    }
    if l > u {
        return Err(BoundError::LowerAboveUpper {
            on,
            index,
            lower,
            upper,
        });
    }
    if l == f64::INFINITY || u == f64::NEG_INFINITY {
        return Err(BoundError::NoFiniteValue {
            on,
            index,
            lower,
            upper,
        });
    }
    Ok(match (l.is_finite(), u.is_finite()) {
        (false, false) => BoundKind::Free,
        (true, false) => BoundKind::Lower,
        (false, true) => BoundKind::Upper,
        (true, true) if l == u => BoundKind::Fixed,
        (true, true) => BoundKind::Range,
    })
}

/// Classifies every pair `[lower[k], upper[k]]` (see [`classify_bounds`]).
pub fn classify_all(
    on: BoundOn,
    lower: &[f64],
    upper: &[f64],
) -> Result<Vec<BoundKind>, BoundError> {
    lower
        .iter()
        .zip(upper)
        .enumerate()
        .map(|(k, (&l, &u))| classify_bounds(on, k, l, u))
        .collect()
}

/// An NLP's data, checked once against the rules of this module: what both solvers read
/// instead of asking the problem again.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidatedNlp {
    pub(crate) n: usize,
    pub(crate) m: usize,
    /// Variable bounds, infinite where absent.
    pub(crate) x_l: Vec<f64>,
    pub(crate) x_u: Vec<f64>,
    /// Constraint bounds, infinite where absent.
    pub(crate) g_l: Vec<f64>,
    pub(crate) g_u: Vec<f64>,
    pub(crate) x_kind: Vec<BoundKind>,
    pub(crate) g_kind: Vec<BoundKind>,
    /// Jacobian pattern `(row, col)`, in range.
    pub(crate) jac: Vec<(usize, usize)>,
    /// Hessian pattern, lower triangle (`row >= col`), in range.
    pub(crate) hess: Vec<(usize, usize)>,
    /// The finite starting point: the warm start's `x`, or the problem's initial point.
    pub(crate) x0: Vec<f64>,
}

impl ValidatedNlp {
    /// Reads and checks the problem's data and the starting point (`warm`'s if given, else
    /// [`NlpProblem::initial_point`]); the error names the first offending item.
    pub fn new<P: NlpProblem + ?Sized>(
        problem: &P,
        warm: Option<&WarmStart>,
    ) -> Result<Self, NlpError> {
        let (n, m) = (problem.n(), problem.m());
        let (mut x_l, mut x_u) = (vec![f64::NEG_INFINITY; n], vec![f64::INFINITY; n]);
        let (mut g_l, mut g_u) = (vec![f64::NEG_INFINITY; m], vec![f64::INFINITY; m]);
        problem.bounds(&mut x_l, &mut x_u, &mut g_l, &mut g_u);
        let x_kind = classify_all(BoundOn::Variable, &x_l, &x_u)?;
        let g_kind = classify_all(BoundOn::Constraint, &g_l, &g_u)?;
        for v in [&mut x_l, &mut x_u, &mut g_l, &mut g_u] {
            v.iter_mut().for_each(|b| *b = normalize_bound(*b));
        }
        let jac = problem.jacobian_structure();
        check_pattern(Matrix::Jacobian, &jac, m, n)?;
        let mut hess = problem.hessian_structure();
        check_pattern(Matrix::Hessian, &hess, n, n)?;
        for e in &mut hess {
            *e = (e.0.max(e.1), e.0.min(e.1));
        }
        let x0 = start_point(problem, warm, n, m)?;
        Ok(ValidatedNlp {
            n,
            m,
            x_l,
            x_u,
            g_l,
            g_u,
            x_kind,
            g_kind,
            jac,
            hess,
            x0,
        })
    }

    /// Number of variables `n`.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of constraints `m`.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Variable bounds `(x_L, x_U)`, infinite where absent.
    pub fn variable_bounds(&self) -> (&[f64], &[f64]) {
        (&self.x_l, &self.x_u)
    }

    /// Constraint bounds `(g_L, g_U)`, infinite where absent.
    pub fn constraint_bounds(&self) -> (&[f64], &[f64]) {
        (&self.g_l, &self.g_u)
    }

    /// The kind of each variable's bounds.
    pub fn variable_kinds(&self) -> &[BoundKind] {
        &self.x_kind
    }

    /// The kind of each constraint row's bounds.
    pub fn constraint_kinds(&self) -> &[BoundKind] {
        &self.g_kind
    }

    /// The Jacobian pattern `(row, col)`, as the problem gave it.
    pub fn jacobian_pattern(&self) -> &[(usize, usize)] {
        &self.jac
    }

    /// The Hessian pattern as its lower triangle (`row >= col`).
    pub fn hessian_pattern(&self) -> &[(usize, usize)] {
        &self.hess
    }

    /// The starting point.
    pub fn start(&self) -> &[f64] {
        &self.x0
    }
}

/// Every entry of `pattern` lies in the `rows x cols` matrix.
fn check_pattern(
    matrix: Matrix,
    pattern: &[(usize, usize)],
    rows: usize,
    cols: usize,
) -> Result<(), NlpError> {
    match pattern.iter().position(|&(r, c)| r >= rows || c >= cols) {
        None => Ok(()),
        Some(entry) => Err(NlpError::PatternOutOfRange {
            matrix,
            entry,
            row: pattern[entry].0,
            col: pattern[entry].1,
            rows,
            cols,
        }),
    }
}

/// The starting `x`: the warm start's (all of whose vectors must have the right lengths and
/// be finite) or the problem's initial point (which must be finite).
fn start_point<P: NlpProblem + ?Sized>(
    problem: &P,
    warm: Option<&WarmStart>,
    n: usize,
    m: usize,
) -> Result<Vec<f64>, NlpError> {
    let mut x0 = vec![0.0; n];
    match warm {
        Some(ws) => {
            for (what, v, len) in [
                ("x", &ws.x, n),
                ("lambda", &ws.lambda, m),
                ("z_l", &ws.z_l, n),
                ("z_u", &ws.z_u, n),
            ] {
                if v.len() != len {
                    return Err(NlpError::DimensionMismatch {
                        what,
                        expected: len,
                        got: v.len(),
                    });
                }
                if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                    return Err(NlpError::NonFiniteStart { what, index });
                }
            }
            x0.copy_from_slice(&ws.x);
        }
        None => problem.initial_point(&mut x0),
    }
    match x0.iter().position(|x| !x.is_finite()) {
        None => Ok(x0),
        Some(index) => Err(NlpError::NonFiniteStart { what: "x", index }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::EvalResult;
    use crate::{Algorithm, Options};

    /// `min x0^2 + x1^2 s.t. x0 + x1 (row 0)`, with bounds and patterns set by the test.
    #[derive(Clone)]
    struct Toy {
        x_l: Vec<f64>,
        x_u: Vec<f64>,
        g_l: Vec<f64>,
        g_u: Vec<f64>,
        jac: Vec<(usize, usize)>,
        hess: Vec<(usize, usize)>,
        x0: Vec<f64>,
    }

    fn toy() -> Toy {
        Toy {
            x_l: vec![-1.0, f64::NEG_INFINITY],
            x_u: vec![1.0, f64::INFINITY],
            g_l: vec![1.0],
            g_u: vec![1.0],
            jac: vec![(0, 0), (0, 1)],
            hess: vec![(0, 0), (1, 1)],
            x0: vec![0.5, 0.5],
        }
    }

    impl NlpProblem for Toy {
        fn n(&self) -> usize {
            2
        }
        fn m(&self) -> usize {
            1
        }
        fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
            x_l.copy_from_slice(&self.x_l);
            x_u.copy_from_slice(&self.x_u);
            g_l.copy_from_slice(&self.g_l);
            g_u.copy_from_slice(&self.g_u);
        }
        fn initial_point(&self, x: &mut [f64]) {
            x.copy_from_slice(&self.x0);
        }
        fn objective(&mut self, x: &[f64]) -> EvalResult<f64> {
            Ok(x[0] * x[0] + x[1] * x[1])
        }
        fn gradient(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
            g[0] = 2.0 * x[0];
            g[1] = 2.0 * x[1];
            Ok(())
        }
        fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
            g[0] = x[0] + x[1];
            Ok(())
        }
        fn jacobian_structure(&self) -> Vec<(usize, usize)> {
            self.jac.clone()
        }
        fn jacobian_values(&mut self, _: &[f64], v: &mut [f64]) -> EvalResult {
            v.fill(1.0);
            Ok(())
        }
        fn hessian_structure(&self) -> Vec<(usize, usize)> {
            self.hess.clone()
        }
        fn hessian_values(&mut self, _: &[f64], s: f64, _: &[f64], v: &mut [f64]) -> EvalResult {
            v.fill(2.0 * s);
            Ok(())
        }
    }

    /// The error of `p` from the validation and from both solvers, which must agree.
    fn error_of(p: &Toy) -> NlpError {
        let err = ValidatedNlp::new(p, None).unwrap_err();
        for algorithm in [Algorithm::InteriorPoint, Algorithm::Sqp] {
            let opts = Options {
                algorithm,
                ..Options::default()
            };
            // Compared as text: a NaN bound makes the values unequal to themselves.
            let solver_err = crate::solve(&mut p.clone(), &opts).unwrap_err();
            assert_eq!(solver_err.to_string(), err.to_string());
        }
        err
    }

    #[test]
    fn bounds_of_1e19_and_beyond_are_absent() {
        let mut p = toy();
        p.x_l[1] = -1e19;
        p.x_u[1] = 5e19;
        p.g_u[0] = 1e300;
        let v = ValidatedNlp::new(&p, None).unwrap();
        assert_eq!(v.variable_bounds().0[1], f64::NEG_INFINITY);
        assert_eq!(v.variable_bounds().1[1], f64::INFINITY);
        assert_eq!(v.variable_kinds(), [BoundKind::Range, BoundKind::Free]);
        assert_eq!(v.constraint_kinds(), [BoundKind::Lower]);
        assert_eq!(normalize_bound(9.9e18), 9.9e18);
        // Both solvers treat them as absent: the same optimum as with infinite bounds.
        for algorithm in [Algorithm::InteriorPoint, Algorithm::Sqp] {
            let opts = Options {
                algorithm,
                ..Options::default()
            };
            let a = crate::solve(&mut p.clone(), &opts).unwrap();
            let mut q = p.clone();
            q.x_l[1] = f64::NEG_INFINITY;
            q.x_u[1] = f64::INFINITY;
            q.g_u[0] = f64::INFINITY;
            let b = crate::solve(&mut q, &opts).unwrap();
            assert_eq!(a.x, b.x, "{algorithm:?}");
            assert_eq!(a.stats.iterations, b.stats.iterations, "{algorithm:?}");
        }
    }

    #[test]
    fn bad_bounds_name_the_item_and_the_problem() {
        let mut p = toy();
        p.x_u[0] = f64::NAN;
        let err = error_of(&p);
        assert!(
            matches!(
                err,
                NlpError::Bounds(BoundError::NaN {
                    on: BoundOn::Variable,
                    index: 0,
                    ..
                })
            ),
            "{err}"
        );
        assert!(err.to_string().starts_with("variable 0:"), "{err}");

        let mut p = toy();
        p.g_l[0] = 2.0;
        let err = error_of(&p);
        assert!(
            matches!(
                err,
                NlpError::Bounds(BoundError::LowerAboveUpper {
                    on: BoundOn::Constraint,
                    index: 0,
                    ..
                })
            ),
            "{err}"
        );

        let mut p = toy();
        p.x_l[1] = 2e19;
        let err = error_of(&p);
        assert!(
            matches!(
                err,
                NlpError::Bounds(BoundError::NoFiniteValue {
                    on: BoundOn::Variable,
                    index: 1,
                    ..
                })
            ),
            "{err}"
        );
        assert_eq!(
            classify_bounds(BoundOn::Constraint, 3, f64::NEG_INFINITY, -1e20)
                .unwrap_err()
                .index(),
            3
        );
    }

    #[test]
    fn patterns_out_of_range_name_the_entry() {
        let mut p = toy();
        p.jac.push((1, 0));
        let err = error_of(&p);
        assert_eq!(
            err,
            NlpError::PatternOutOfRange {
                matrix: Matrix::Jacobian,
                entry: 2,
                row: 1,
                col: 0,
                rows: 1,
                cols: 2,
            }
        );
        let mut p = toy();
        p.hess = vec![(0, 2)];
        let err = error_of(&p);
        assert!(
            matches!(
                err,
                NlpError::PatternOutOfRange {
                    matrix: Matrix::Hessian,
                    entry: 0,
                    ..
                }
            ),
            "{err}"
        );
    }

    #[test]
    fn hessian_entries_above_the_diagonal_are_mirrored() {
        let mut p = toy();
        p.hess = vec![(0, 0), (0, 1), (1, 1)];
        let v = ValidatedNlp::new(&p, None).unwrap();
        assert_eq!(v.hessian_pattern(), [(0, 0), (1, 0), (1, 1)]);
    }

    #[test]
    fn starting_points_are_checked() {
        let mut p = toy();
        p.x0[1] = f64::INFINITY;
        assert_eq!(
            error_of(&p),
            NlpError::NonFiniteStart {
                what: "x",
                index: 1
            }
        );
        let warm = WarmStart {
            x: vec![0.0; 2],
            lambda: vec![0.0; 2],
            z_l: vec![0.0; 2],
            z_u: vec![0.0; 2],
        };
        assert_eq!(
            ValidatedNlp::new(&toy(), Some(&warm)).unwrap_err(),
            NlpError::DimensionMismatch {
                what: "lambda",
                expected: 1,
                got: 2
            }
        );
        let warm = WarmStart {
            lambda: vec![f64::NAN],
            ..warm
        };
        assert_eq!(
            ValidatedNlp::new(&toy(), Some(&warm)).unwrap_err(),
            NlpError::NonFiniteStart {
                what: "lambda",
                index: 0
            }
        );
        let v = ValidatedNlp::new(&toy(), None).unwrap();
        assert_eq!(v.start(), [0.5, 0.5]);
        assert_eq!((v.n(), v.m()), (2, 1));
        assert_eq!(v.jacobian_pattern(), [(0, 0), (0, 1)]);
        assert_eq!(v.constraint_bounds(), (&[1.0][..], &[1.0][..]));
    }
}
