//! Timings of the thesis problems through the public pipeline (model -> transcription ->
//! interior point), raw knot setting (no refinement): the wafer robot at N + 1 = 20 (both test
//! cases) and the 6-axis robot at N + 1 = 12, μ = 0.3 (intuitive and naive starts). Prints the
//! build (transcription with derivatives) and solve times, iterations and t_f; the baseline of
//! each ratio is the wafer case 1 total.
//!
//! Run: `cargo bench -p thesis --bench ocp_examples`.

use std::time::Instant;

use ocp_core::Model;
use ocp_transcribe::{Grid, Method, TranscribedNlp};
use robotics::sixaxis::{sixaxis_middle, sixaxis_ocp, Init, SixAxisSettings};
use robotics::wafer::{wafer_case, wafer_ocp};

fn run(name: &str, model: Model, knots: usize, baseline: &mut Option<f64>) {
    let t = Instant::now();
    let grid = Grid::new(Method::ChebyshevLobatto, knots).expect("grid");
    let mut nlp = TranscribedNlp::new(&model, grid, &[], None).expect("transcription");
    let build = t.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let res = ocp_nlp::solve(&mut nlp, &ocp_nlp::Options::default()).expect("solve");
    let solve = t1.elapsed().as_secs_f64();
    let total = t.elapsed().as_secs_f64();
    let tf = nlp
        .layout
        .tf_col
        .map(|c| nlp.physical(&res.x, c))
        .unwrap_or(f64::NAN);
    let base = *baseline.get_or_insert(total);
    println!(
        "{name:<34} {:?} tf {tf:.4} s, {:3} iterations, build {:7.1} ms, solve {:7.1} ms, total {:7.1} ms ({:.2} x)",
        res.status,
        res.stats.iterations,
        build * 1e3,
        solve * 1e3,
        total * 1e3,
        total / base
    );
}

fn main() {
    let mut baseline = None;
    for case in [1, 2] {
        let (q0, qf) = wafer_case(case).expect("case");
        let t = Instant::now();
        let model = wafer_ocp(q0, qf, 0.0)
            .expect("wafer")
            .ocp
            .build()
            .expect("model");
        let m = t.elapsed().as_secs_f64();
        println!("wafer case {case}: model {:.1} ms", m * 1e3);
        run(
            &format!("wafer case {case}, N+1 = 20"),
            model,
            20,
            &mut baseline,
        );
    }
    for (label, init) in [
        ("intuitive", Init::Intuitive(sixaxis_middle())),
        ("naive", Init::Naive),
    ] {
        let s = SixAxisSettings {
            init,
            ..Default::default()
        };
        let t = Instant::now();
        let model = sixaxis_ocp(&s)
            .expect("sixaxis")
            .ocp
            .build()
            .expect("model");
        let m = t.elapsed().as_secs_f64();
        println!("six-axis {label}: model {:.1} ms", m * 1e3);
        run(
            &format!("six-axis {label}, N+1 = 12, mu 0.3"),
            model,
            12,
            &mut baseline,
        );
    }
}
