//! `ocp.Expr`: symbolic expressions with Python operators, and the elementary functions
//! `ocp.sin`, `ocp.cos`, ... that accept an expression or a number.

use ocp_ad::Expr;
use pyo3::basic::CompareOp;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

/// A symbolic expression in the variables of a problem (states, controls, parameters, time).
///
/// Built from the variables a `Problem` returns with `+ - * / **`, unary minus, `abs()` and
/// the functions of the `ocp` module; numbers may be on either side. Expressions are
/// hash-consed: structurally equal expressions are the same node, so `==` compares
/// structure (it returns a bool, never a constraint) and expressions can be dict keys.
/// `<`, `<=`, `>`, `>=` are not defined (bounds go through `Problem.path(expr, lower,
/// upper)`) and raise `TypeError`.
#[pyclass(name = "Expr", module = "ocp", unsendable)]
#[derive(Clone)]
pub struct PyExpr {
    /// The expression.
    pub expr: Expr,
}

impl PyExpr {
    /// Wraps `expr`.
    pub fn new(expr: Expr) -> PyExpr {
        PyExpr { expr }
    }
}

/// An operand of an arithmetic operator or function: an expression or a real number
/// (anything with `__float__`, e.g. `int`, `float`, `numpy.float64`).
#[derive(FromPyObject)]
pub enum Operand {
    /// An expression.
    Expr(PyExpr),
    /// A number.
    Number(f64),
}

impl Operand {
    /// The operand as an expression (a number becomes a constant).
    pub fn into_expr(self) -> Expr {
        match self {
            Operand::Expr(e) => e.expr,
            Operand::Number(v) => Expr::constant(v),
        }
    }
}

/// Extracts an expression argument (an `Expr` or a number) of a `Problem` method, with a
/// `TypeError` naming the argument otherwise.
pub fn expr_arg(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Expr> {
    value
        .extract::<Operand>()
        .map(Operand::into_expr)
        .map_err(|_| {
            PyTypeError::new_err(format!(
                "{what} must be an ocp.Expr or a number, not {}",
                type_name(value)
            ))
        })
}

/// The Python type name of `value`, for error messages.
pub fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// `base ** p` with the cheapest form: squares and integer powers by multiplication.
fn power(base: &Expr, p: Operand) -> Expr {
    match p {
        Operand::Number(2.0) => base.square(),
        Operand::Number(v) if v.fract() == 0.0 && v.abs() <= 64.0 => base.powi(v as i32),
        Operand::Number(0.5) => base.sqrt(),
        Operand::Number(v) => base.powf(v),
        Operand::Expr(e) => base.pow(&e.expr),
    }
}

#[pymethods]
impl PyExpr {
    /// A constant expression of value `value`.
    #[staticmethod]
    fn constant(value: f64) -> PyExpr {
        PyExpr::new(Expr::constant(value))
    }

    /// The value of a constant expression, else None.
    fn as_constant(&self) -> Option<f64> {
        self.expr.as_constant()
    }

    /// The name of a symbol (a variable), else None.
    #[getter]
    fn name(&self) -> Option<String> {
        self.expr.name()
    }

    fn __add__(&self, other: Operand) -> PyExpr {
        PyExpr::new(&self.expr + &other.into_expr())
    }

    fn __radd__(&self, other: Operand) -> PyExpr {
        PyExpr::new(&other.into_expr() + &self.expr)
    }

    fn __sub__(&self, other: Operand) -> PyExpr {
        PyExpr::new(&self.expr - &other.into_expr())
    }

    fn __rsub__(&self, other: Operand) -> PyExpr {
        PyExpr::new(&other.into_expr() - &self.expr)
    }

    fn __mul__(&self, other: Operand) -> PyExpr {
        PyExpr::new(&self.expr * &other.into_expr())
    }

    fn __rmul__(&self, other: Operand) -> PyExpr {
        PyExpr::new(&other.into_expr() * &self.expr)
    }

    fn __truediv__(&self, other: Operand) -> PyExpr {
        PyExpr::new(&self.expr / &other.into_expr())
    }

    fn __rtruediv__(&self, other: Operand) -> PyExpr {
        PyExpr::new(&other.into_expr() / &self.expr)
    }

    fn __pow__(&self, other: Operand, modulo: Option<Bound<'_, PyAny>>) -> PyResult<PyExpr> {
        if modulo.is_some() {
            return Err(PyTypeError::new_err(
                "pow(expr, p, modulo): an expression has no modulo power",
            ));
        }
        Ok(PyExpr::new(power(&self.expr, other)))
    }

    fn __rpow__(&self, other: Operand, modulo: Option<Bound<'_, PyAny>>) -> PyResult<PyExpr> {
        if modulo.is_some() {
            return Err(PyTypeError::new_err(
                "pow(x, expr, modulo): an expression has no modulo power",
            ));
        }
        Ok(PyExpr::new(other.into_expr().pow(&self.expr)))
    }

    fn __neg__(&self) -> PyExpr {
        PyExpr::new(-&self.expr)
    }

    fn __pos__(&self) -> PyExpr {
        self.clone()
    }

    fn __abs__(&self) -> PyExpr {
        PyExpr::new(self.expr.abs())
    }

    fn __richcmp__(&self, other: &Bound<'_, PyAny>, op: CompareOp) -> PyResult<PyObject> {
        let py = other.py();
        let same = match other.extract::<PyRef<PyExpr>>() {
            Ok(o) => o.expr == self.expr,
            Err(_) => match other.extract::<f64>() {
                Ok(v) => self.expr.as_constant() == Some(v),
                Err(_) => false,
            },
        };
        match op {
            CompareOp::Eq => Ok(same.into_pyobject(py)?.to_owned().into_any().unbind()),
            CompareOp::Ne => Ok((!same).into_pyobject(py)?.to_owned().into_any().unbind()),
            _ => Err(PyTypeError::new_err(
                "ocp.Expr has no ordering: write a bound as Problem.path(expr, lower, upper) \
                 or Problem.bounds(variable, lower, upper)",
            )),
        }
    }

    fn __hash__(&self) -> u64 {
        self.expr.id()
    }

    fn __bool__(&self) -> PyResult<bool> {
        Err(PyTypeError::new_err(
            "the truth value of an ocp.Expr is undefined (it is symbolic): compare with == \
             for structural identity, or use Problem.path for a constraint",
        ))
    }

    fn __float__(&self) -> PyResult<f64> {
        self.expr.as_constant().ok_or_else(|| {
            PyTypeError::new_err(format!(
                "float(expr): {} is not a constant expression",
                self.expr
            ))
        })
    }

    fn __repr__(&self) -> String {
        format!("Expr({})", self.expr)
    }

    fn __str__(&self) -> String {
        self.expr.to_string()
    }

    /// numpy defers to the reflected operators (`numpy.float64(2) * x` is an `Expr`).
    #[classattr]
    fn __array_ufunc__() -> Option<i32> {
        None
    }
}

/// Applies `f` to an expression, or `g` to a number (the result is then a float).
fn unary(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    name: &str,
    f: fn(&Expr) -> Expr,
    g: fn(f64) -> f64,
) -> PyResult<PyObject> {
    match x.extract::<Operand>() {
        Ok(Operand::Expr(e)) => Ok(Py::new(py, PyExpr::new(f(&e.expr)))?.into_any()),
        Ok(Operand::Number(v)) => Ok(g(v).into_pyobject(py)?.into_any().unbind()),
        Err(_) => Err(PyTypeError::new_err(format!(
            "ocp.{name}() takes an ocp.Expr or a number, not {}",
            type_name(x)
        ))),
    }
}

macro_rules! unary_fn {
    ($name:ident, $doc:literal, $f:expr, $g:expr) => {
        #[doc = $doc]
        #[pyfunction]
        pub fn $name(py: Python<'_>, x: &Bound<'_, PyAny>) -> PyResult<PyObject> {
            unary(py, x, stringify!($name), $f, $g)
        }
    };
}

unary_fn!(sin, "sin(x): the sine.", Expr::sin, f64::sin);
unary_fn!(cos, "cos(x): the cosine.", Expr::cos, f64::cos);
unary_fn!(tan, "tan(x): the tangent.", Expr::tan, f64::tan);
unary_fn!(asin, "asin(x): the arc sine.", Expr::asin, f64::asin);
unary_fn!(acos, "acos(x): the arc cosine.", Expr::acos, f64::acos);
unary_fn!(atan, "atan(x): the arc tangent.", Expr::atan, f64::atan);
unary_fn!(sinh, "sinh(x): the hyperbolic sine.", Expr::sinh, f64::sinh);
unary_fn!(
    cosh,
    "cosh(x): the hyperbolic cosine.",
    Expr::cosh,
    f64::cosh
);
unary_fn!(
    tanh,
    "tanh(x): the hyperbolic tangent.",
    Expr::tanh,
    f64::tanh
);
unary_fn!(exp, "exp(x): the exponential.", Expr::exp, f64::exp);
unary_fn!(log, "log(x): the natural logarithm.", Expr::ln, f64::ln);
unary_fn!(sqrt, "sqrt(x): the square root.", Expr::sqrt, f64::sqrt);
unary_fn!(fabs, "fabs(x): the absolute value.", Expr::abs, f64::abs);
unary_fn!(
    sign,
    "sign(x): -1, 0 or 1.",
    Expr::sign,
    |v: f64| if v == 0.0 { 0.0 } else { v.signum() }
);
unary_fn!(square, "square(x): x * x.", Expr::square, |v: f64| v * v);

/// Applies a binary function to two operands: a float if both are numbers.
fn binary(
    py: Python<'_>,
    a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    name: &str,
    f: fn(&Expr, &Expr) -> Expr,
    g: fn(f64, f64) -> f64,
) -> PyResult<PyObject> {
    let arg = |x: &Bound<'_, PyAny>| {
        x.extract::<Operand>().map_err(|_| {
            PyTypeError::new_err(format!(
                "ocp.{name}() takes ocp.Expr or numbers, not {}",
                type_name(x)
            ))
        })
    };
    match (arg(a)?, arg(b)?) {
        (Operand::Number(x), Operand::Number(y)) => {
            Ok(g(x, y).into_pyobject(py)?.into_any().unbind())
        }
        (x, y) => Ok(Py::new(py, PyExpr::new(f(&x.into_expr(), &y.into_expr())))?.into_any()),
    }
}

/// atan2(y, x): the angle of the point (x, y), in (-pi, pi].
#[pyfunction]
pub fn atan2(py: Python<'_>, y: &Bound<'_, PyAny>, x: &Bound<'_, PyAny>) -> PyResult<PyObject> {
    binary(py, y, x, "atan2", Expr::atan2, f64::atan2)
}

/// fmin(a, b): the smaller of two values.
#[pyfunction]
pub fn fmin(py: Python<'_>, a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>) -> PyResult<PyObject> {
    binary(py, a, b, "fmin", Expr::min, f64::min)
}

/// fmax(a, b): the larger of two values.
#[pyfunction]
pub fn fmax(py: Python<'_>, a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>) -> PyResult<PyObject> {
    binary(py, a, b, "fmax", Expr::max, f64::max)
}

/// pow(a, b): a ** b.
#[pyfunction]
pub fn pow(py: Python<'_>, a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>) -> PyResult<PyObject> {
    binary(py, a, b, "pow", Expr::pow, f64::powf)
}

/// Registers `Expr` and the functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyExpr>()?;
    for f in [
        wrap_pyfunction!(sin, m)?,
        wrap_pyfunction!(cos, m)?,
        wrap_pyfunction!(tan, m)?,
        wrap_pyfunction!(asin, m)?,
        wrap_pyfunction!(acos, m)?,
        wrap_pyfunction!(atan, m)?,
        wrap_pyfunction!(sinh, m)?,
        wrap_pyfunction!(cosh, m)?,
        wrap_pyfunction!(tanh, m)?,
        wrap_pyfunction!(exp, m)?,
        wrap_pyfunction!(log, m)?,
        wrap_pyfunction!(sqrt, m)?,
        wrap_pyfunction!(fabs, m)?,
        wrap_pyfunction!(sign, m)?,
        wrap_pyfunction!(square, m)?,
        wrap_pyfunction!(atan2, m)?,
        wrap_pyfunction!(fmin, m)?,
        wrap_pyfunction!(fmax, m)?,
        wrap_pyfunction!(pow, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
