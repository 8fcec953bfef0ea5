//! End-to-end timings of the thesis's robot problems through the public pipeline
//! (`Ocp::solve`: model build, knot-function derivatives, NLP solves, dense verification and
//! the check-point refinement): the wafer robot (target total < 50 ms per case,
//! verified) and the 6-axis robot at N + 1 = 12, μ = 0.3, intuitive start (target
//! < 100 ms). Prints per run the phases, the iterations per refinement round, and the ratio of
//! the best total to the wafer case 1 raw total measured in the same process (the baseline).
//!
//! `cargo bench -p tests --bench robot_timing`

use std::time::Instant;

use ocp_core::Ocp;
use ocp_transcribe::{OcpSolution, Solve, SolverOptions, Transcription};
use robotics::flexible::Payload;
use robotics::itee::chapter6_reference;
use robotics::itee::IteeSettings;
use robotics::sixaxis::{sixaxis_middle, sixaxis_ocp, Init, SixAxisSettings};
use robotics::wafer::{wafer_case, wafer_ocp};
use thesis::ch6::solve_itee;
use thesis::sixaxis::sixaxis_options;
use thesis::wafer::wafer_options;

/// Best of `reps` end-to-end solves (model construction included) and the last solution.
fn time(
    reps: usize,
    make: &dyn Fn() -> Ocp,
    knots: usize,
    opts: &SolverOptions,
) -> (f64, OcpSolution) {
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..reps {
        let t = Instant::now();
        let ocp = make();
        let sol = match ocp.solve(&Transcription::chebyshev_lobatto(knots), opts) {
            Ok(s) => s,
            Err(e) => panic!("solve failed: {e}"),
        };
        best = best.min(t.elapsed().as_secs_f64());
        last = Some(sol);
    }
    (best, last.expect("at least one repetition"))
}

fn report(name: &str, best: f64, sol: &OcpSolution, base: f64) {
    let t = &sol.timings;
    let rounds: Vec<String> = sol
        .rounds
        .iter()
        .map(|r| format!("{}({}cp)", r.iterations, r.check_points))
        .collect();
    println!(
        "{name:<28} {:?} tf {:.4} s, {:3} it [{}], dense viol {:.1e}, total {:6.1} ms \
         (build {:5.1}, deriv {:5.1}, solve {:6.1}) {:5.2} x",
        sol.status,
        sol.tf,
        sol.iterations,
        rounds.join(" "),
        sol.verification.max_violation_dense,
        best * 1e3,
        t.build_s * 1e3,
        t.derivatives_s * 1e3,
        t.solve_s * 1e3,
        best / base
    );
}

fn main() {
    let reps = std::env::args()
        .skip(1)
        .find_map(|a| a.parse::<usize>().ok())
        .unwrap_or(5);
    // An optional word selects the runs whose name contains it (e.g. `sixaxis`), for profiling.
    let only = std::env::args()
        .skip(1)
        .find(|a| a.parse::<usize>().is_err() && !a.starts_with('-'))
        .unwrap_or_default();
    let run = |name: &str| name.contains(only.as_str());
    let wafer = |case: u8| {
        move || {
            let (q0, qf) = wafer_case(case).expect("wafer case");
            wafer_ocp(q0, qf, 0.0).expect("wafer model").ocp
        }
    };
    let six = || {
        sixaxis_ocp(&SixAxisSettings {
            mu: 0.3,
            init: Init::Intuitive(sixaxis_middle()),
            ..Default::default()
        })
        .expect("6-axis model")
        .ocp
    };
    // The baseline always runs, so that every ratio has its reference from this process.
    let (base, sol) = time(reps, &wafer(1), 20, &wafer_options(false));
    report("wafer 1 raw (baseline)", base, &sol, base);
    for case in [1u8, 2] {
        if case == 2 && run("wafer 2 raw") {
            let (b, s) = time(reps, &wafer(2), 20, &wafer_options(false));
            report("wafer 2 raw", b, &s, base);
        }
        let name = format!("wafer {case} verified");
        if run(&name) {
            let (b, s) = time(reps, &wafer(case), 20, &wafer_options(true));
            report(&name, b, &s, base);
        }
    }
    // The 6-axis runs with the settings `thesis sixaxis` and `thesis table53` use.
    if run("sixaxis 12/0.3 raw") {
        let (b, s) = time(reps, &six, 12, &sixaxis_options(false));
        report("sixaxis 12/0.3 raw", b, &s, base);
    }
    if run("sixaxis 12/0.3 verified") {
        let (b, s) = time(reps, &six, 12, &sixaxis_options(true));
        report("sixaxis 12/0.3 verified", b, &s, base);
    }
    // The nominal ITEE problem of Chapter 6 at the thesis's N + 1 = 15 (target solve
    // < 50 ms), from the S-curve reference, with the settings of `thesis itee`.
    if run("itee 15") {
        let (_, sc, reference) = chapter6_reference(0.01).expect("chapter 6 reference");
        let settings = IteeSettings::nominal(Payload::default(), sc.duration());
        let mut best = f64::INFINITY;
        let mut last = None;
        for _ in 0..reps.min(3) {
            let t = Instant::now();
            let sol = solve_itee(&settings, &reference, 15).expect("ITEE solve");
            best = best.min(t.elapsed().as_secs_f64());
            last = Some(sol);
        }
        report("itee 15", best, &last.expect("one run"), base);
    }
}
