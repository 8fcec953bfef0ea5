//! Reading a solved model's joint motion: the wafer, 6-axis and ITEE models name their
//! trajectories `q{i}`, `qd{i}`, `qdd{i}` and `jerk{i}` (i = 1..=N), and the library's
//! checks and simulators take the motion as a plain function of time.

use ocp_transcribe::{Grid, OcpSolution};

use crate::error::{Result, ThesisError};

/// The trajectory names of the joint motion, in the order of [`joint_motion`]'s output.
const NAMES: [&str; 4] = ["q", "qd", "qdd", "jerk"];

/// `t -> (q, q̇, q̈, q⃛)` of `sol` for `N` joints, interpolated on `grid` (built once by the
/// caller) or, without one, by the solution's own interpolant. An error names the first
/// missing trajectory, so a wrong solution is reported instead of sampled as NaN.
pub fn joint_motion<'a, const N: usize>(
    sol: &'a OcpSolution,
    grid: Option<&'a Grid>,
) -> Result<impl Fn(f64) -> [[f64; N]; 4] + 'a> {
    let names: [[String; N]; 4] = NAMES.map(|v| std::array::from_fn(|i| format!("{v}{}", i + 1)));
    let value = move |name: &str, t: f64| match grid {
        Some(g) => sol.value_on(g, name, t),
        None => sol.value(name, t),
    };
    for name in names.iter().flatten() {
        if value(name, 0.0).is_none() {
            return Err(ThesisError::MissingTrajectory(name.clone()));
        }
    }
    Ok(move |t: f64| {
        names
            .each_ref()
            .map(|row| row.each_ref().map(|n| value(n, t).unwrap_or(f64::NAN)))
    })
}
