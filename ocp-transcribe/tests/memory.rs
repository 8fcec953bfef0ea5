//! Transcriptions too large for the memory limit are refused before anything is allocated.

mod common;

use ocp_transcribe::prelude::*;
use ocp_transcribe::TranscribeError;

#[test]
fn a_transcription_over_max_memory_is_refused_naming_estimate_and_limit() {
    let model = common::problem("double_integrator_vlimit.toml");
    let opts = SolverOptions {
        max_memory: 1 << 20,
        ..SolverOptions::default()
    };
    let started = std::time::Instant::now();
    let err = ocp_transcribe::solve(&model, &Transcription::chebyshev_lobatto(10_000_000), &opts)
        .unwrap_err();
    assert!(started.elapsed().as_secs_f64() < 1.0);
    match &err {
        TranscribeError::TooLarge {
            knots,
            estimate,
            limit,
            ..
        } => {
            assert_eq!(*knots, 10_000_000);
            assert_eq!(*limit, 1 << 20);
            assert!(estimate > limit);
        }
        e => panic!("expected TooLarge, got {e}"),
    }
    assert!(err.to_string().contains("1.0 MiB"), "{err}");
    let many = SolverOptions {
        check_points: 1_000_000_000,
        ..SolverOptions::default()
    };
    let err = ocp_transcribe::solve(&model, &Transcription::trapezoidal(41), &many).unwrap_err();
    assert!(matches!(err, TranscribeError::TooLarge { .. }), "{err}");
}

#[test]
fn a_prepared_solve_checks_the_memory_too() {
    let model = common::problem("double_integrator_vlimit.toml");
    let opts = SolverOptions {
        max_memory: 1 << 20,
        ..SolverOptions::default()
    };
    let err =
        ocp_transcribe::PreparedSolve::new(&model, &Transcription::trapezoidal(10_000_000), &opts);
    assert!(matches!(err, Err(TranscribeError::TooLarge { .. })));
}

#[test]
fn a_zero_memory_limit_is_an_options_error() {
    let opts = SolverOptions {
        max_memory: 0,
        ..SolverOptions::default()
    };
    assert_eq!(opts.validate().unwrap_err().option(), "max_memory");
}

#[test]
fn the_estimate_grows_with_the_knots_and_is_quadratic_for_chebyshev() {
    let model = common::problem("brachistochrone.toml");
    let est = |tr: Transcription| ocp_transcribe::memory::estimate_bytes(&model, &tr, 0);
    let (c1, c2) = (
        est(Transcription::chebyshev_lobatto(100)),
        est(Transcription::chebyshev_lobatto(1000)),
    );
    assert!(c2 > 50 * c1, "{c1} {c2}");
    let (t1, t2) = (
        est(Transcription::trapezoidal(1000)),
        est(Transcription::trapezoidal(10_000)),
    );
    assert!(t2 > 9 * t1 && t2 < 11 * t1, "{t1} {t2}");
}
