//! Opcodes Pyomo does not write (minus, less, min/max lists, atan2, the x^c / x^2 / c^x forms,
//! `s`/`l` constants, logical conditions, defined variables with linear parts, dual starts),
//! in hand-written .nl files checked against values computed here with f64 arithmetic.

use ocp_ad::Function;
use ocp_nlp::ampl::{read_nl, NlModel, ReadOptions};

const X: [f64; 3] = [0.7, -1.3, 2.1];

/// A text .nl file with 3 variables, no constraints, one objective `body` (lines of the
/// objective's expression tree), and the given V segments (defined variables 3, 4, ...).
fn objective_file(defined: &[&str], body: &str) -> String {
    let mut s = String::new();
    s += "g3 1 1 0\n 3 0 1 0 0\n 0 1\n 0 0\n 0 3 0\n 0 0 0 1\n 0 0 0 0 0\n 0 3\n 0 0\n";
    s += &format!(" 0 0 {} 0 0\n", defined.len());
    for d in defined {
        s += d;
    }
    s += "O0 0\n";
    s += body;
    s += "b\n3\n3\n3\nG0 3\n0 0\n1 0\n2 0\n";
    s
}

fn model(defined: &[&str], body: &str) -> NlModel {
    let text = objective_file(defined, body);
    read_nl(text.as_bytes(), &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn value(body: &str) -> f64 {
    value_with(&[], body)
}

fn value_with(defined: &[&str], body: &str) -> f64 {
    let m = model(defined, body);
    let f = Function::new("f", &m.x, &[&m.objectives[0].expr]).unwrap();
    f.eval(&X).unwrap()[0]
}

fn assert_close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-14 * (1.0 + b.abs()),
        "{what}: {a} vs {b}"
    );
}

#[test]
fn arithmetic_and_power_forms() {
    let [x0, x1, x2] = X;
    assert_close(value("o1\nv0\nv1\n"), x0 - x1, "minus");
    assert_close(value("o3\nv2\nv1\n"), x2 / x1, "div");
    assert_close(value("o16\nv2\n"), -x2, "neg");
    assert_close(
        value("o5\nv1\nn3\n"),
        x1.powi(3),
        "pow, integer exponent, negative base",
    );
    assert_close(value("o5\nv2\nv0\n"), x2.powf(x0), "pow, variable exponent");
    assert_close(value("o76\nv2\nn1.5\n"), x2.powf(1.5), "x^c");
    assert_close(value("o77\nv1\n"), x1 * x1, "x^2");
    assert_close(value("o78\nn2\nv1\n"), 2f64.powf(x1), "c^x");
    assert_close(value("o0\ns3\nl-4\n"), -1.0, "short and long constants");
    assert_close(value("o15\nv1\n"), x1.abs(), "abs");
}

#[test]
fn lists_less_and_atan2() {
    let [x0, x1, x2] = X;
    assert_close(value("o6\nv0\nv1\n"), x0 - x1, "less, positive");
    assert_close(value("o6\nv1\nv0\n"), 0.0, "less, clipped");
    assert_close(value("o11\n3\nv0\nv1\nv2\n"), x1, "minlist");
    assert_close(value("o12\n3\nv0\nv1\nv2\n"), x2, "maxlist");
    assert_close(value("o54\n3\nv0\nv1\nv2\n"), x0 + x1 + x2, "sumlist");
    assert_close(value("o48\nv1\nv0\n"), x1.atan2(x0), "atan2(y, x)");
}

#[test]
fn elementary_functions() {
    let [x0, _, x2] = X;
    type Case = (u32, fn(f64) -> f64, f64);
    let cases: [Case; 17] = [
        (37, f64::tanh, x0),
        (38, f64::tan, x0),
        (39, f64::sqrt, x2),
        (40, f64::sinh, x0),
        (41, f64::sin, x0),
        (42, f64::log10, x2),
        (43, f64::ln, x2),
        (44, f64::exp, x0),
        (45, f64::cosh, x0),
        (46, f64::cos, x0),
        (47, f64::atanh, x0),
        (49, f64::atan, x2),
        (50, f64::asinh, x0),
        (51, f64::asin, x0),
        (52, f64::acosh, x2),
        (53, f64::acos, x0),
        (50, f64::asinh, -x2),
    ];
    for (op, f, arg) in cases {
        let v = if arg == x0 {
            "v0"
        } else if arg == x2 {
            "v2"
        } else {
            "o16\nv2"
        };
        let got = value(&format!("o{op}\n{v}\n"));
        assert!(
            (got - f(arg)).abs() <= 1e-12 * (1.0 + f(arg).abs()),
            "opcode {op}: {got} vs {}",
            f(arg)
        );
    }
}

#[test]
fn if_then_else_with_every_condition() {
    let [x0, x1, x2] = X;
    // if COND then 1 else 2
    let ite = |cond: &str| value(&format!("o35\n{cond}n1\nn2\n"));
    let b = |c: bool| if c { 1.0 } else { 2.0 };
    assert_eq!(ite("o22\nv0\nv1\n"), b(x0 < x1), "lt");
    assert_eq!(ite("o23\nv1\nv0\n"), b(x1 <= x0), "le");
    assert_eq!(ite("o23\nv0\nv0\n"), b(true), "le at equality");
    assert_eq!(ite("o24\nv0\nv0\n"), b(true), "eq");
    assert_eq!(ite("o24\nv0\nv1\n"), b(false), "eq false");
    assert_eq!(ite("o28\nv0\nv0\n"), b(true), "ge at equality");
    assert_eq!(ite("o29\nv0\nv0\n"), b(false), "gt at equality");
    assert_eq!(ite("o29\nv2\nv0\n"), b(x2 > x0), "gt");
    assert_eq!(ite("o30\nv0\nv1\n"), b(true), "ne");
    assert_eq!(ite("o34\no22\nv0\nv1\n"), b(x0 >= x1), "not");
    assert_eq!(ite("o20\no22\nv0\nv1\no22\nv1\nv0\n"), b(true), "or");
    assert_eq!(ite("o21\no22\nv0\nv1\no22\nv1\nv0\n"), b(false), "and");
    assert_eq!(
        ite("o70\n3\nn1\no29\nv2\nv0\no28\nv0\nv1\n"),
        b(true),
        "andlist"
    );
    assert_eq!(ite("o71\n2\nn0\no22\nv2\nv0\n"), b(false), "orlist");
    // The branches are expressions, and the derivative is that of the branch taken.
    let m = model(&[], "o35\no22\nv1\nv0\no2\nv0\nv2\no5\nv0\nn2\n");
    let f = Function::new("f", &m.x, &[&m.objectives[0].expr]).unwrap();
    let jac = f.jacobian().unwrap();
    let dense = jac.eval_dense(&X).unwrap();
    assert_close(dense[0][0], x2, "d/dx0 of x0 x2 on the taken branch");
}

#[test]
fn defined_variables_with_linear_parts() {
    let [x0, x1, x2] = X;
    // v3 = 1.5 x0 - x2 + x0 x1 ; v4 = v3^2 + x1 (its linear part) ; f = v4 * v3
    let v3 = "V3 2 0\n0 1.5\n2 -1\no2\nv0\nv1\n";
    let v4 = "V4 1 0\n1 1\no5\nv3\nn2\n";
    let d3 = 1.5 * x0 - x2 + x0 * x1;
    let d4 = d3 * d3 + x1;
    assert_close(
        value_with(&[v3, v4], "o2\nv4\nv3\n"),
        d4 * d3,
        "defined variables",
    );
}

#[test]
fn dual_starts_sense_and_bounds() {
    let text = "g3 1 1 0\n 2 2 1 1 1\n 1 1\n 0 0\n 2 2 2\n 0 0 0 1\n 0 0 0 0 0\n 3 2\n 0 0\n \
                0 0 0 0 0\nC0\no2\nv0\nv1\nC1\nn0\nO0 1\no5\nv0\nn2\nd2\n0 0.25\n1 -3\nx1\n1 4\n\
                r\n0 -1 1\n4 2.5\nb\n1 10\n2 -7\nk1\n2\nJ0 2\n0 0\n1 0\nJ1 1\n0 1\nG0 2\n0 0\n1 3\n";
    let m = read_nl(text.as_bytes(), &ReadOptions::default()).unwrap();
    assert_eq!(
        m.objectives[0].sense,
        ocp_nlp::ampl::ObjectiveSense::Maximize
    );
    assert_eq!(m.lambda0, vec![0.25, -3.0]);
    assert!(m.duals_given);
    assert_eq!(m.x0, vec![0.0, 4.0]);
    assert_eq!(m.g_lower, vec![-1.0, 2.5]);
    assert_eq!(m.g_upper, vec![1.0, 2.5]);
    assert_eq!(m.x_lower, vec![f64::NEG_INFINITY, -7.0]);
    assert_eq!(m.x_upper, vec![10.0, f64::INFINITY]);
    let f = Function::new("f", &m.x, &[&m.objectives[0].expr, &m.constraints[1]]).unwrap();
    // f = x0^2 + 3 x1 ; g1 = x0
    assert_eq!(f.eval(&[2.0, 5.0]).unwrap(), vec![19.0, 2.0]);
    let minimized = m.objective_to_minimize(1).unwrap();
    let g = Function::new("g", &m.x, &[&minimized]).unwrap();
    assert_eq!(g.eval(&[2.0, 5.0]).unwrap(), vec![-19.0]);
}
