//! Dual and hyper-dual numbers on their own, against closed-form derivatives.

use ocp_ad::{Dual, HyperDual, Scalar};

/// A function on duals and its derivative in closed form.
type Case = (fn(Dual) -> Dual, fn(f64) -> f64);

#[test]
fn dual_numbers_give_exact_first_derivatives() {
    // f(x) = x^3 sin(x) / (1 + x^2), f'(x) in closed form.
    let f = |x: Dual| x.powi(3) * x.sin() / (x * x + 1.0);
    let x = 0.7;
    let d = f(Dual::var(x));
    let u = x.powi(3) * x.sin();
    let du = 3.0 * x * x * x.sin() + x.powi(3) * x.cos();
    let v = 1.0 + x * x;
    let exact = (du * v - u * 2.0 * x) / (v * v);
    assert!((d.re - u / v).abs() < 1e-15);
    assert!((d.du - exact).abs() < 1e-14);
    // Elementary functions.
    let cases: [Case; 8] = [
        (|x| x.tan(), |x| 1.0 / x.cos().powi(2)),
        (|x| x.asin(), |x| 1.0 / (1.0 - x * x).sqrt()),
        (|x| x.acos(), |x| -1.0 / (1.0 - x * x).sqrt()),
        (|x| x.atan(), |x| 1.0 / (1.0 + x * x)),
        (|x| x.tanh(), |x| 1.0 - x.tanh().powi(2)),
        (|x| x.ln(), |x| 1.0 / x),
        (|x| x.sqrt(), |x| 0.5 / x.sqrt()),
        (|x| x.powf(2.5), |x| 2.5 * x.powf(1.5)),
    ];
    for (k, (f, df)) in cases.iter().enumerate() {
        let x = 0.3 + 0.05 * k as f64;
        assert!((f(Dual::var(x)).du - df(x)).abs() < 1e-14, "case {k}");
    }
    // atan2 away from the axes, in all four quadrants.
    for (y, x) in [(0.3, 0.8), (0.5, -0.4), (-0.6, -0.2), (-0.1, 0.9)] {
        let r = Dual::var(y).atan2(&Dual::new(x, 0.0));
        assert!((r.re - f64::atan2(y, x)).abs() < 1e-15);
        assert!((r.du - x / (x * x + y * y)).abs() < 1e-14);
        let r = Dual::new(y, 0.0).atan2(&Dual::var(x));
        assert!((r.du + y / (x * x + y * y)).abs() < 1e-14);
    }
}

#[test]
fn hyper_duals_give_exact_second_derivatives() {
    // f(x, y) = sin(x) y^2 + exp(x y): f_xy = 2 y cos(x) + exp(xy) (1 + xy).
    let f = |x: HyperDual, y: HyperDual| x.sin() * y * y + (x * y).exp();
    let (x, y) = (0.4, -0.9);
    let h = f(
        HyperDual::new(x, 1.0, 0.0, 0.0),
        HyperDual::new(y, 0.0, 1.0, 0.0),
    );
    let fxy = 2.0 * y * x.cos() + (x * y).exp() * (1.0 + x * y);
    assert!((h.e12 - fxy).abs() < 1e-14);
    assert!((h.e1 - (x.cos() * y * y + y * (x * y).exp())).abs() < 1e-14);
    // f_xx = -sin(x) y^2 + y^2 exp(xy)
    let h = f(HyperDual::new(x, 1.0, 1.0, 0.0), HyperDual::constant(y));
    assert!((h.e12 - (-x.sin() * y * y + y * y * (x * y).exp())).abs() < 1e-14);
    // Second derivatives of elementary functions.
    let second = |f: fn(HyperDual) -> HyperDual, x: f64| f(HyperDual::new(x, 1.0, 1.0, 0.0)).e12;
    let x = 0.45;
    assert!((second(|v| v.sqrt(), x) + 0.25 * x.powf(-1.5)).abs() < 1e-13);
    assert!((second(|v| v.ln(), x) + 1.0 / (x * x)).abs() < 1e-13);
    assert!((second(|v| v.asin(), x) - x / (1.0 - x * x).powf(1.5)).abs() < 1e-13);
    assert!((second(|v| v.atan(), x) + 2.0 * x / (1.0 + x * x).powi(2)).abs() < 1e-13);
    assert!((second(|v| v.powi(4), x) - 12.0 * x * x).abs() < 1e-13);
    assert!((second(|v| 1.0 / v, x) - 2.0 / x.powi(3)).abs() < 1e-12);
    assert!((second(|v| v.cosh(), x) - x.cosh()).abs() < 1e-13);
    // pow with a variable exponent: d²/dx² x^x = x^x ((ln x + 1)^2 + 1/x)
    let xx = second(|v| v.pow(&v), x);
    let exact = x.powf(x) * ((x.ln() + 1.0).powi(2) + 1.0 / x);
    assert!((xx - exact).abs() < 1e-12);
}

#[test]
fn nonsmooth_functions_follow_the_documented_conventions() {
    assert_eq!(Dual::var(0.0).sign().re, 0.0);
    assert_eq!(Dual::var(-2.0).abs().du, -1.0);
    let (a, b) = (Dual::new(1.0, 1.0), Dual::new(2.0, 5.0));
    assert_eq!(a.min(&b), a);
    assert_eq!(a.max(&b), b);
    assert_eq!(Dual::select(&Dual::from(-1.0), &a, &b), b);
    assert_eq!(0.0f64.sign(), 0.0);
    assert_eq!(Scalar::to_f64(&Dual::new(3.0, 1.0)), Some(3.0));
}

#[test]
fn extreme_integer_powers_do_not_overflow() {
    let x = ocp_ad::Expr::symbol("x");
    let e = x.powi(i32::MIN);
    let g = ocp_ad::gradient(&e, std::slice::from_ref(&x));
    assert!(!g[0].is_zero());
    let d = Dual::var(1.0).powi(i32::MIN);
    assert_eq!(d.re, 1.0);
    assert_eq!(d.du, f64::from(i32::MIN));
}
