//! The .sol writer: the layout AMPL's and Pyomo's readers expect.

use ocp_nlp::ampl::{solve_result_num, write_sol, SolFile};
use ocp_nlp::Status;

#[test]
fn sol_file_layout() {
    let mut buf = Vec::new();
    write_sol(
        &mut buf,
        &SolFile {
            message: "ocp-nlp: Optimal Solution Found\n12 iterations",
            options: &[1, 1, 0],
            vbtol: None,
            n_cons: 2,
            duals: Some(&[0.5, -0.25]),
            n_vars: 3,
            primals: Some(&[1.0, 2.5, -3e-20]),
            objno: 1,
            solve_result_num: solve_result_num(Status::Solved),
        },
    )
    .unwrap();
    let text = String::from_utf8(buf).unwrap();
    let want = "ocp-nlp: Optimal Solution Found\n12 iterations\n\nOptions\n3\n1\n1\n0\n\
                2\n2\n3\n3\n0.5\n-0.25\n1.0\n2.5\n-3e-20\nobjno 1 0\n";
    assert_eq!(text, want);
}

#[test]
fn vbtol_and_missing_duals() {
    let mut buf = Vec::new();
    write_sol(
        &mut buf,
        &SolFile {
            message: "Options",
            options: &[3, 3, 0],
            vbtol: Some(1e-5),
            n_cons: 1,
            duals: None,
            n_vars: 1,
            primals: Some(&[f64::INFINITY]),
            objno: 0,
            solve_result_num: solve_result_num(Status::MaxIterations),
        },
    )
    .unwrap();
    let text = String::from_utf8(buf).unwrap();
    // The message cannot end the message block early; vbtol follows the options; no duals.
    assert_eq!(
        text,
        " Options\n\nOptions\n3\n3\n3\n0\n1e-5\n1\n0\n1\n1\nInfinity\nobjno 0 400\n"
    );
}

#[test]
fn solve_result_numbers_are_in_ampl_ranges() {
    let range = |s| solve_result_num(s) / 100;
    assert_eq!(range(Status::Solved), 0);
    assert_eq!(range(Status::SolvedToAcceptableLevel), 0);
    assert_eq!(range(Status::LocallyInfeasible), 2);
    assert_eq!(range(Status::Diverging), 3);
    assert_eq!(range(Status::MaxIterations), 4);
    assert_eq!(range(Status::MaxTime), 4);
    assert_eq!(range(Status::Failed), 5);
    assert_eq!(range(Status::EvaluationError), 5);
}
