//! Hock–Schittkowski problems: unconstrained, bound-constrained and equality-constrained.

use super::*;

/// The problems of this part, in the collection's order.
pub(super) fn problems() -> Vec<HsProblem> {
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
    ]
}
