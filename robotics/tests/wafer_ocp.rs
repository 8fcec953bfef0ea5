//! The wafer problem builds into a valid model with the thesis's sizes.

use robotics::wafer::{wafer_case, wafer_ocp};

#[test]
fn wafer_problem_builds_with_the_thesis_sizes() {
    for case in [1, 2] {
        let (q0, qf) = wafer_case(case).unwrap();
        let w = wafer_ocp(q0, qf, 0.0).unwrap();
        let m = w.ocp.build().unwrap();
        assert_eq!(m.states.len(), 9);
        assert_eq!(m.controls.len(), 3);
        // States and controls per knot, plus t_f: 20 knots -> 241 (the thesis's count).
        assert_eq!((m.states.len() + m.controls.len()) * 20 + 1, 241);
        // 2 wafer-acceleration rows, 8 spheres x 2 workspace axes, 8 x 4 corners.
        assert_eq!(m.path.len(), 2 + 16 + 32);
    }
    assert!(wafer_case(3).is_err());
    let (q0, qf) = wafer_case(1).unwrap();
    assert!(wafer_ocp(q0, qf, 1.5).is_err());
}
