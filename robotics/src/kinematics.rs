//! Forward kinematics, velocities and accelerations, geometric Jacobians.
//!
//! Everything is in the world frame unless a name says otherwise, and generic over the scalar.
//! The recursions are the classical ones (e.g. Siciliano et al., *Robotics*, Sec. 3.1 and 7.5):
//! for a revolute joint with world axis `z_i` through the link origin `o_i`,
//! `ω_i = ω_{i-1} + z_i q̇_i`, `ω̇_i = ω̇_{i-1} + z_i q̈_i + ω_{i-1} × z_i q̇_i`,
//! `v_i = v_{i-1} + ω_{i-1} × r`, `a_i = a_{i-1} + ω̇_{i-1} × r + ω_{i-1} × (ω_{i-1} × r)` with
//! `r = o_i - o_{i-1}`; a prismatic joint adds `z_i q̇_i` to `v_i` and
//! `z_i q̈_i + 2 ω_{i-1} × z_i q̇_i` to `a_i` and leaves ω unchanged.

use crate::error::RoboticsError;
use crate::model::{Chain, JointKind};
use crate::scalar::Scalar;
use crate::spatial::{Mat3, Transform, Vec3};

/// Pose of link `i` in link `i-1` (the base for `i = 0`) at joint value `q_i`.
pub fn joint_transform<T: Scalar>(chain: &Chain, i: usize, qi: &T) -> Transform<T> {
    let j = &chain.joints[i];
    let o = Transform::<T>::from_f64(&j.origin);
    // URDF origins usually have rpy = 0: skip the product with the identity.
    let identity = j.origin.rot == Mat3::<f64>::identity();
    match j.kind {
        JointKind::Revolute if identity => Transform {
            rot: Mat3::rot_axis(Vec3::from(j.axis), qi),
            pos: o.pos,
        },
        JointKind::Revolute => Transform {
            rot: o.rot.mul_mat(&Mat3::rot_axis(Vec3::from(j.axis), qi)),
            pos: o.pos,
        },
        JointKind::Prismatic => {
            let shift = o.rot.mul_vec(&Vec3::const_times(j.axis, qi));
            Transform {
                pos: o.pos + shift,
                rot: o.rot,
            }
        }
    }
}

/// World poses of every link (`result[i]` for link `i`).
pub fn link_poses<T: Scalar>(chain: &Chain, q: &[T]) -> Result<Vec<Transform<T>>, RoboticsError> {
    chain.check_len("q", q.len())?;
    let mut poses = Vec::with_capacity(q.len());
    let mut t = Transform::<T>::from_f64(&chain.base);
    for (i, qi) in q.iter().enumerate() {
        t = t.compose(&joint_transform(chain, i, qi));
        poses.push(t.clone());
    }
    Ok(poses)
}

/// World pose of a frame fixed to link `link` (`None`: the base) at `local` in it.
pub fn pose_on<T: Scalar>(
    chain: &Chain,
    poses: &[Transform<T>],
    link: Option<usize>,
    local: &Transform<f64>,
) -> Transform<T> {
    let parent = match link {
        Some(i) => poses[i].clone(),
        None => Transform::from_f64(&chain.base),
    };
    parent.compose(&Transform::from_f64(local))
}

/// World pose of the named frame at `q`.
pub fn frame_pose<T: Scalar>(
    chain: &Chain,
    q: &[T],
    frame: &str,
) -> Result<Transform<T>, RoboticsError> {
    let f = chain.frame(frame)?;
    let poses = link_poses(chain, q)?;
    Ok(pose_on(chain, &poses, f.link, &f.transform))
}

/// World position of the point `p` (link coordinates) on link `link`.
pub fn point_position<T: Scalar>(
    chain: &Chain,
    q: &[T],
    link: usize,
    p: [f64; 3],
) -> Result<Vec3<T>, RoboticsError> {
    check_link(chain, link)?;
    let poses = link_poses(chain, q)?;
    Ok(poses[link].apply(&Vec3::from_f64(p)))
}

fn check_link(chain: &Chain, link: usize) -> Result<(), RoboticsError> {
    if link >= chain.dof() {
        return Err(RoboticsError::UnknownLink(format!("#{link}")));
    }
    Ok(())
}

/// Pose, velocity and acceleration of one link in the world frame.
#[derive(Clone, Debug)]
pub struct LinkMotion<T> {
    /// Pose.
    pub pose: Transform<T>,
    /// Angular velocity ω.
    pub omega: Vec3<T>,
    /// Angular acceleration ω̇.
    pub omega_dot: Vec3<T>,
    /// Velocity of the link origin.
    pub velocity: Vec3<T>,
    /// (Classical) acceleration of the link origin.
    pub acceleration: Vec3<T>,
}

impl<T: Scalar> LinkMotion<T> {
    /// Velocity of the point `p` (link coordinates) of this link.
    pub fn point_velocity(&self, p: [f64; 3]) -> Vec3<T> {
        let r = self.pose.rot.mul_vec(&Vec3::from_f64(p));
        &self.velocity + &self.omega.cross(&r)
    }

    /// Acceleration of the point `p` (link coordinates) of this link:
    /// `a_o + ω̇ × r + ω × (ω × r)`.
    pub fn point_acceleration(&self, p: [f64; 3]) -> Vec3<T> {
        let r = self.pose.rot.mul_vec(&Vec3::from_f64(p));
        &self.acceleration + &self.omega_dot.cross(&r) + self.omega.cross(&self.omega.cross(&r))
    }

    /// Angular velocity in the link's own frame (e.g. the tool-frame ω of (6.17)).
    pub fn omega_local(&self) -> Vec3<T> {
        self.pose.rot.tmul_vec(&self.omega)
    }
}

/// Pose, velocity and acceleration of every link; `qdd` may be zero for velocities only.
/// With (q̇, q̈) replaced by path derivatives (q', q''), the same recursion gives the path
/// derivatives x', x'' of any point.
pub fn link_motions<T: Scalar>(
    chain: &Chain,
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> Result<Vec<LinkMotion<T>>, RoboticsError> {
    chain.check_len("qd", qd.len())?;
    chain.check_len("qdd", qdd.len())?;
    let poses = link_poses(chain, q)?;
    let base = Transform::<T>::from_f64(&chain.base);
    let mut prev = LinkMotion {
        pose: base,
        omega: Vec3::zero(),
        omega_dot: Vec3::zero(),
        velocity: Vec3::zero(),
        acceleration: Vec3::zero(),
    };
    let mut out = Vec::with_capacity(chain.dof());
    for (i, pose) in poses.into_iter().enumerate() {
        let j = &chain.joints[i];
        // Joint axis in the world: the link frame's rotation times the (link-frame) axis.
        let z = pose.rot.mul_vec(&Vec3::from_f64(j.axis));
        let r = &pose.pos - &prev.pose.pos;
        let mut velocity = &prev.velocity + &prev.omega.cross(&r);
        let mut acceleration = &prev.acceleration
            + &prev.omega_dot.cross(&r)
            + prev.omega.cross(&prev.omega.cross(&r));
        let (omega, omega_dot) = match j.kind {
            JointKind::Revolute => (
                &prev.omega + &z.scale(&qd[i]),
                &prev.omega_dot + &z.scale(&qdd[i]) + prev.omega.cross(&z).scale(&qd[i]),
            ),
            JointKind::Prismatic => {
                velocity = velocity + z.scale(&qd[i]);
                acceleration = acceleration
                    + z.scale(&qdd[i])
                    + prev.omega.cross(&z).scale(&(qd[i].clone() * 2.0));
                (prev.omega.clone(), prev.omega_dot.clone())
            }
        };
        let m = LinkMotion {
            pose,
            omega,
            omega_dot,
            velocity,
            acceleration,
        };
        out.push(m.clone());
        prev = m;
    }
    Ok(out)
}

/// Acceleration of the point `p` (link coordinates) on link `link`, `J q̈ + J̇ q̇`
/// (e.g. the wafer-centre acceleration of (5.36d) or the TCP acceleration of (6.17)).
pub fn point_acceleration<T: Scalar>(
    chain: &Chain,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    link: usize,
    p: [f64; 3],
) -> Result<Vec3<T>, RoboticsError> {
    check_link(chain, link)?;
    Ok(link_motions(chain, q, qd, qdd)?[link].point_acceleration(p))
}

/// Angular velocity of link `link` expressed in that link's frame (the tool-frame angular
/// velocity ω of (6.8)-(6.17) when `link` carries the tool).
pub fn angular_velocity_local<T: Scalar>(
    chain: &Chain,
    q: &[T],
    qd: &[T],
    link: usize,
) -> Result<Vec3<T>, RoboticsError> {
    check_link(chain, link)?;
    let zeros = vec![T::zero(); chain.dof()];
    Ok(link_motions(chain, q, qd, &zeros)?[link].omega_local())
}

/// A geometric Jacobian: column `j` maps q̇_j to the point's linear velocity and the link's
/// angular velocity (world frame).
#[derive(Clone, Debug)]
pub struct Jacobian<T> {
    /// Linear-velocity columns.
    pub linear: Vec<Vec3<T>>,
    /// Angular-velocity columns.
    pub angular: Vec<Vec3<T>>,
}

impl<T: Scalar> Jacobian<T> {
    /// `J q̇`: (linear, angular) velocity.
    pub fn apply(&self, qd: &[T]) -> (Vec3<T>, Vec3<T>) {
        let mut v = Vec3::zero();
        let mut w = Vec3::zero();
        for (j, qdj) in qd.iter().enumerate() {
            v = v + self.linear[j].scale(qdj);
            w = w + self.angular[j].scale(qdj);
        }
        (v, w)
    }

    /// The first `m` rows (at most 6) of the stacked matrix `[linear; angular]`, row by row:
    /// `m = 3` the position Jacobian, `m = 6` the whole one.
    pub fn rows(&self, m: usize) -> Vec<Vec<T>> {
        (0..m.min(6))
            .map(|r| {
                let part = if r < 3 { &self.linear } else { &self.angular };
                part.iter().map(|col| col[r % 3].clone()).collect()
            })
            .collect()
    }
}

/// The geometric Jacobian of the point `p` (link coordinates) on link `link`:
/// revolute column `(z_j × (p - o_j), z_j)`, prismatic `(z_j, 0)`, zero for joints after `link`.
pub fn jacobian<T: Scalar>(
    chain: &Chain,
    q: &[T],
    link: usize,
    p: [f64; 3],
) -> Result<Jacobian<T>, RoboticsError> {
    check_link(chain, link)?;
    let poses = link_poses(chain, q)?;
    let point = poses[link].apply(&Vec3::from_f64(p));
    let mut jac = Jacobian {
        linear: vec![Vec3::zero(); chain.dof()],
        angular: vec![Vec3::zero(); chain.dof()],
    };
    for (j, pose) in poses.iter().enumerate().take(link + 1) {
        let z = pose.rot.mul_vec(&Vec3::from_f64(chain.joints[j].axis));
        match chain.joints[j].kind {
            JointKind::Revolute => {
                jac.linear[j] = z.cross(&(&point - &pose.pos));
                jac.angular[j] = z;
            }
            JointKind::Prismatic => jac.linear[j] = z,
        }
    }
    Ok(jac)
}

/// Motion of a tool point expressed in the tool (link) frame: what the flexible end-effector
/// model (6.8)-(6.17) needs (`ẍ₁ = ẍ · i`, `ω₂`, `ω₃`, and the off-direction speeds of (6.21b)).
#[derive(Clone, Debug)]
pub struct ToolMotion<T> {
    /// Velocity of the point, tool-frame components.
    pub velocity: Vec3<T>,
    /// Acceleration of the point, tool-frame components.
    pub acceleration: Vec3<T>,
    /// Angular velocity of the tool frame, tool-frame components.
    pub omega: Vec3<T>,
}

/// The motion of the point `p` of link `link` in that link's frame, at `(q, q̇, q̈)`.
pub fn tool_motion<T: Scalar>(
    chain: &Chain,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    link: usize,
    p: [f64; 3],
) -> Result<ToolMotion<T>, RoboticsError> {
    check_link(chain, link)?;
    let m = &link_motions(chain, q, qd, qdd)?[link];
    let r = &m.pose.rot;
    Ok(ToolMotion {
        velocity: r.tmul_vec(&m.point_velocity(p)),
        acceleration: r.tmul_vec(&m.point_acceleration(p)),
        omega: m.omega_local(),
    })
}
