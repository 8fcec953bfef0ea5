//! How much memory a transcription will need, estimated from the model's sizes and the
//! options before anything of that size is allocated, and the default limit.
//!
//! The estimate counts the buffers that grow with the grid: the grid's operators (dense for
//! Chebyshev–Lobatto: `(N + 1)^2` differentiation entries), the NLP's vectors, the nonzeros of
//! its Jacobian and Hessian (pattern, values, scatter coefficients and the solver's copies) and
//! the check points' interpolated rows, times [`SOLVER_FACTOR`] for the linear solver's
//! matrices and factor. Measured peaks (`ocp solve`, resident set) are 0.7 to 1.3 times the
//! estimate: brachistochrone trapezoidal 20 000 / 50 000 knots 202 / 495 MB (estimates 300 /
//! 750 MB), Hermite–Simpson 20 000 knots 439 MB (600 MB), Chebyshev–Lobatto 400 knots 137 MB
//! (108 MB). It is an estimate: a problem just under the limit may still need more.

use ocp_core::{At, Model};

use crate::error::TranscribeError;
use crate::grid::Method;
use crate::options::{OptionsError, SolverOptions, Transcription};

/// Bytes per Jacobian or Hessian nonzero: its pattern entry, value, scatter coefficient and
/// the NLP solver's copies.
const BYTES_PER_NONZERO: u128 = 64;
/// Bytes per NLP variable or constraint row: bounds, scales, iterate, multipliers and the
/// solver's work vectors.
const BYTES_PER_ENTRY: u128 = 160;
/// Bytes per entry of a grid operator row (`(column, coefficient)`).
const BYTES_PER_ROW_ENTRY: u128 = 16;
/// The linear solver's KKT matrix and factor, relative to the transcription's own buffers
/// (measured: 2 to 3.7 times).
const SOLVER_FACTOR: u128 = 3;
/// Bytes per Hessian scatter entry of a check point (`(a, b, index)`).
const BYTES_PER_SCATTER: u128 = 24;
/// The default of [`SolverOptions::max_memory`]: half the machine's memory, else 4 GiB (the
/// one default of every memory limit in the workspace).
pub use ocp_nlp::memory::{default_max_memory, human_bytes};

/// The estimated peak of the transcription buffers of `model` with `tr` and `check_points`
/// check points, in bytes (saturating: never overflows).
pub fn estimate_bytes(model: &Model, tr: &Transcription, check_points: u128) -> u128 {
    let knots = tr.knots as u128;
    let points = match tr.method {
        Method::HermiteSimpson => (2 * knots).saturating_sub(1),
        _ => knots,
    };
    let ns = model.states.len() as u128;
    let nc = model.controls.len() as u128;
    let nd = model.der_vars.len() as u128;
    let np = model.parameters.len() as u128;
    let npath = model.path.len() as u128;
    let nz = ns + nc + 2 * nd;
    // A grid point's functions read its variables, the parameters and the two times.
    let inputs = nz + np + 2;
    let rows_per_point = ns + npath + 2 * nd;
    let n = points * nz + np + 2;
    let m = points * rows_per_point + check_points + model.boundary.len() as u128;
    // The length of an interpolation row and of an operator row.
    let (row, operator) = match tr.method {
        // The mesh method's rows are at most as long (an interval's points).
        Method::ChebyshevLobatto | Method::Mesh => (points, points),
        Method::Trapezoidal => (2, 3),
        Method::HermiteSimpson => (4, 3),
    };
    let sat = |a: u128, b: u128| a.saturating_mul(b);
    // Grid operators: defect and differentiation rows.
    let grid = sat(sat(2 * points, operator), BYTES_PER_ROW_ENTRY);
    // Jacobian: the functions' blocks at each point, the operator rows of every state's
    // defects and derivative definitions, a check point's interpolated row.
    let jac = sat(points, sat(rows_per_point, inputs))
        .saturating_add(sat(sat(ns + nd, points), operator))
        .saturating_add(sat(check_points, sat(row, nz)));
    // Hessian: a block per point.
    let hess = sat(points, sat(inputs, inputs));
    let own = sat(jac.saturating_add(hess), BYTES_PER_NONZERO)
        .saturating_add(grid)
        .saturating_add(sat(n.saturating_add(m), BYTES_PER_ENTRY));
    // A check point's constraint, through its interpolated row, scatters each second
    // derivative of the constraint to `row^2` entries (one assumed per constraint).
    let scatter = sat(sat(check_points, sat(row, row)), BYTES_PER_SCATTER);
    sat(own, SOLVER_FACTOR).saturating_add(scatter)
}

/// The equally spaced check points `opts.check_points` adds on `model` (one set per
/// whole-interval path constraint).
pub(crate) fn uniform_check_points(model: &Model, opts: &SolverOptions) -> u128 {
    let whole = model.path.iter().filter(|p| p.at == At::Path).count() as u128;
    whole.saturating_mul(opts.check_points as u128)
}

/// Refuses a transcription whose estimate exceeds `opts.max_memory` (`check_points` are those
/// it will impose).
pub(crate) fn check(
    model: &Model,
    tr: &Transcription,
    check_points: u128,
    opts: &SolverOptions,
) -> Result<(), TranscribeError> {
    let estimate = estimate_bytes(model, tr, check_points);
    if estimate <= opts.max_memory as u128 {
        return Ok(());
    }
    Err(TranscribeError::TooLarge {
        method: tr.method.name(),
        knots: tr.knots,
        check_points: u64::try_from(check_points).unwrap_or(u64::MAX),
        estimate: u64::try_from(estimate).unwrap_or(u64::MAX),
        limit: opts.max_memory,
    })
}

/// A vector of `n` zeros, an error instead of an abort when the memory is not there.
pub(crate) fn try_zeros(n: usize, what: &'static str) -> Result<Vec<f64>, TranscribeError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| TranscribeError::OutOfMemory {
            what,
            bytes: (n as u64).saturating_mul(8),
        })?;
    v.resize(n, 0.0);
    Ok(v)
}

/// Parses a size: a number of bytes with an optional suffix `K`, `M`, `G`, `T` (powers of
/// 1024; `KB`, `KiB`, ... too), e.g. `2G`, `500M`, `1.5G`, `1048576`.
pub fn parse_bytes(s: &str) -> Result<u64, OptionsError> {
    ocp_nlp::memory::parse_bytes(s).ok_or_else(|| OptionsError::Size {
        value: s.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_their_suffixes() {
        assert_eq!(parse_bytes("2G").unwrap(), 2 << 30);
        assert_eq!(parse_bytes("500M").unwrap(), 500 << 20);
        assert_eq!(parse_bytes("1.5k").unwrap(), 1536);
        assert_eq!(parse_bytes("4096").unwrap(), 4096);
        assert!(parse_bytes("lots").is_err());
        assert!(parse_bytes("-1G").is_err());
        assert!(parse_bytes("2X").is_err());
    }

    #[test]
    fn the_default_limit_is_some_memory() {
        assert!(default_max_memory() >= 1 << 20);
    }
}
