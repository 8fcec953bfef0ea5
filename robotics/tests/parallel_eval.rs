//! The transcribed NLP evaluates its knot functions on two threads when the work pays for
//! it; its values, Jacobian and Hessian must be bit-for-bit those of one thread (the refinement
//! and the μ = 0 cells of Table 5.3 are sensitive to rounding, and results must not depend on
//! the machine's core count).

use ocp_nlp::NlpProblem;
use ocp_transcribe::{CheckPoint, Grid, Method, TranscribedNlp};
use robotics::sixaxis::{sixaxis_ocp, SixAxisSettings};

/// Constraints, Jacobian and Hessian at the start, with every multiplier nonzero, on a pool of
/// `threads`; and the number of evaluation parts the NLP chose.
fn evaluate(threads: usize) -> (usize, Vec<f64>, Vec<f64>, Vec<f64>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let model = sixaxis_ocp(&SixAxisSettings::default())
            .unwrap()
            .ocp
            .build()
            .unwrap();
        let grid = Grid::new(Method::ChebyshevLobatto, 12).unwrap();
        // Check points on a torque-rate row and a sphere row between knots.
        let cps = [
            CheckPoint {
                s: 0.37,
                c: 1,
                bound: false,
            },
            CheckPoint {
                s: 0.61,
                c: 14,
                bound: false,
            },
        ];
        let mut nlp = TranscribedNlp::new(&model, grid, &cps, None).unwrap();
        let (n, m) = (nlp.n(), nlp.m());
        let mut x = vec![0.0; n];
        nlp.initial_point(&mut x);
        let mut g = vec![0.0; m];
        nlp.constraints(&x, &mut g).unwrap();
        let mut jac = vec![0.0; nlp.jacobian_structure().len()];
        nlp.jacobian_values(&x, &mut jac).unwrap();
        let lambda: Vec<f64> = (0..m).map(|i| 0.1 + (i % 7) as f64 * 0.3).collect();
        let mut hess = vec![0.0; nlp.hessian_structure().len()];
        nlp.hessian_values(&x, 0.7, &lambda, &mut hess).unwrap();
        (nlp.evaluation_parts(), g, jac, hess)
    })
}

#[test]
fn two_threads_evaluate_the_nlp_bit_for_bit_as_one() {
    let (p1, g1, j1, h1) = evaluate(1);
    let (p2, g2, j2, h2) = evaluate(2);
    assert_eq!((p1, p2), (1, 2), "the 6-axis NLP is split on two threads");
    let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
    assert!(same(&g1, &g2), "constraint values differ");
    assert!(same(&j1, &j2), "Jacobian values differ");
    assert!(same(&h1, &h2), "Hessian values differ");
    assert!(h1.iter().any(|&v| v != 0.0));
}
