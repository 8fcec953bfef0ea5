//! Numerical inverse kinematics: damped least squares (Levenberg–Marquardt) on the pose error
//! of a point fixed on a link, with the geometric Jacobian (f64).
//!
//! Error `e = (p_d - p, ω_e)` with `ω_e` the rotation vector of `R_d Rᵀ` (world frame); step
//! `(Jᵀ J + λ I) Δq = Jᵀ e`, accepted if it reduces `‖e‖`, λ adapted. Used to convert Cartesian
//! references (Chapter 6's straight TCP line) to joint space.

use crate::dynamics::solve_spd;
use crate::error::RoboticsError;
use crate::kinematics::{jacobian, link_poses};
use crate::model::Chain;
use crate::spatial::{Mat3, Vec3};

/// A target for a point fixed on a link.
#[derive(Clone, Debug, PartialEq)]
pub struct IkTarget {
    /// Link index.
    pub link: usize,
    /// The point, in link coordinates.
    pub point: [f64; 3],
    /// Desired world position of the point.
    pub position: [f64; 3],
    /// Desired world orientation of the link (columns: link axes); `None`: position only.
    pub rotation: Option<[[f64; 3]; 3]>,
}

/// Rotation vector (axis times angle) of a rotation matrix.
pub fn rotation_vector(r: &[[f64; 3]; 3]) -> [f64; 3] {
    let tr = r[0][0] + r[1][1] + r[2][2];
    let v = [r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]];
    let s = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt(); // = 2 sin(angle)
    let cos = (tr - 1.0) / 2.0;
    // atan2 keeps full precision at small angles, where acos(cos) loses half the digits.
    let angle = (s / 2.0).atan2(cos);
    if cos > -0.5 {
        // angle < 120 deg: the skew part gives the axis accurately (angle / s -> 1/2 at 0).
        let k = if s > 0.0 { angle / s } else { 0.5 };
        return [v[0] * k, v[1] * k, v[2] * k];
    }
    // Near π the skew part vanishes: the axis from the symmetric part,
    // (R + Rᵀ)/2 - cos I = (1 - cos) k kᵀ, its sign from the skew part.
    let b = |i: usize, j: usize| {
        let d = if i == j { cos } else { 0.0 };
        ((r[i][j] + r[j][i]) / 2.0 - d) / (1.0 - cos)
    };
    let i = (0..3)
        .max_by(|&a, &c| b(a, a).total_cmp(&b(c, c)))
        .unwrap_or(0);
    let ki = b(i, i).max(0.0).sqrt();
    let mut k = [0.0; 3];
    for j in 0..3 {
        k[j] = if j == i { ki } else { b(i, j) / ki };
    }
    let sign = if k[0] * v[0] + k[1] * v[1] + k[2] * v[2] < 0.0 {
        -1.0
    } else {
        1.0
    };
    [
        k[0] * angle * sign,
        k[1] * angle * sign,
        k[2] * angle * sign,
    ]
}

fn pose_error(chain: &Chain, q: &[f64], t: &IkTarget) -> Result<Vec<f64>, RoboticsError> {
    let pose = &link_poses(chain, q)?[t.link];
    let p = pose.apply(&Vec3::new(t.point[0], t.point[1], t.point[2]));
    let mut e = vec![
        t.position[0] - p.x,
        t.position[1] - p.y,
        t.position[2] - p.z,
    ];
    if let Some(rd) = t.rotation {
        let re = Mat3 { m: rd }.mul_mat(&pose.rot.transpose());
        e.extend(rotation_vector(&re.m));
    }
    Ok(e)
}

/// Solves the inverse kinematics from `q_init`: a `q` with pose error below `tol` (m and rad).
/// Fails with an error when the target is not reached in `max_iter` iterations.
pub fn inverse_kinematics(
    chain: &Chain,
    target: &IkTarget,
    q_init: &[f64],
    tol: f64,
    max_iter: usize,
) -> Result<Vec<f64>, RoboticsError> {
    chain.check_len("q_init", q_init.len())?;
    if target.link >= chain.dof() {
        return Err(RoboticsError::UnknownLink(format!("#{}", target.link)));
    }
    let n = chain.dof();
    let norm = |e: &[f64]| e.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut q = q_init.to_vec();
    let mut e = pose_error(chain, &q, target)?;
    let mut lambda = 1e-3;
    for _ in 0..max_iter {
        if norm(&e) < tol {
            return Ok(q);
        }
        let jac = jacobian(chain, &q, target.link, target.point)?;
        let rows = jac.rows(e.len());
        let mut jtj = vec![vec![0.0; n]; n];
        let mut jte = vec![0.0; n];
        for (row, er) in rows.iter().zip(&e) {
            for a in 0..n {
                jte[a] += row[a] * er;
                for b in 0..n {
                    jtj[a][b] += row[a] * row[b];
                }
            }
        }
        loop {
            let mut m = jtj.clone();
            for (a, row) in m.iter_mut().enumerate() {
                row[a] += lambda;
            }
            let dq = solve_spd(&m, &jte)?;
            let qn: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + b).collect();
            let en = pose_error(chain, &qn, target)?;
            if norm(&en) < norm(&e) {
                q = qn;
                e = en;
                lambda = (lambda * 0.3).max(1e-9);
                break;
            }
            lambda *= 10.0;
            if lambda > 1e6 {
                return Err(RoboticsError::IkStalled { error: norm(&e) });
            }
        }
    }
    if norm(&e) < tol {
        return Ok(q);
    }
    Err(RoboticsError::IkMaxIterations {
        iterations: max_iter,
        error: norm(&e),
    })
}
