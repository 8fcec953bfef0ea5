//! Serial-chain robot models: joints, links, inertials, named fixed frames; built from URDF or
//! from a standard Denavit–Hartenberg table.
//!
//! Conventions (URDF's): the frame of link `i` is the frame of joint `i`; at `q_i = 0` it sits at
//! `origin_i` in the frame of link `i-1` (link `-1` is the base), and the joint moves it by a
//! rotation about (revolute) or a translation along (prismatic) the unit `axis_i`, given in the
//! joint frame. So `T_{i-1,i}(q_i) = origin_i · Motion(axis_i, q_i)`.

use crate::error::RoboticsError;
use crate::spatial::{Mat3, Transform, Vec3};

/// Revolute or prismatic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis (angle in rad).
    Revolute,
    /// Translation along the axis (in m).
    Prismatic,
}

/// Position and velocity limits of a joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position bound (rad or m); `-inf` if none.
    pub lower: f64,
    /// Upper position bound; `+inf` if none.
    pub upper: f64,
    /// Speed bound (rad/s or m/s); `+inf` if none.
    pub velocity: f64,
    /// Effort bound (N m or N); `+inf` if none.
    pub effort: f64,
}

impl Default for JointLimits {
    fn default() -> Self {
        JointLimits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        }
    }
}

/// One moving joint of the chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Name (URDF joint name or `joint_i`).
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Pose of the joint frame in the parent link frame at `q = 0`.
    pub origin: Transform<f64>,
    /// Unit axis in the joint frame.
    pub axis: [f64; 3],
    /// Limits.
    pub limits: JointLimits,
}

/// Mass properties of a rigid body: mass, centre of mass and rotational inertia about the
/// centre of mass, both in the link frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Inertial {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: [f64; 3],
    /// Inertia tensor about the centre of mass, link axes (kg m²).
    pub inertia: [[f64; 3]; 3],
}

impl Inertial {
    /// A massless body.
    pub fn zero() -> Self {
        Inertial {
            mass: 0.0,
            com: [0.0; 3],
            inertia: [[0.0; 3]; 3],
        }
    }

    /// A body with principal inertias along the frame axes.
    pub fn diagonal(mass: f64, com: [f64; 3], ixx: f64, iyy: f64, izz: f64) -> Self {
        Inertial {
            mass,
            com,
            inertia: [[ixx, 0.0, 0.0], [0.0, iyy, 0.0], [0.0, 0.0, izz]],
        }
    }

    /// The same body described in another frame: `t` is the pose of this body's frame there.
    pub fn transformed(&self, t: &Transform<f64>) -> Inertial {
        let c = t.apply(&Vec3::new(self.com[0], self.com[1], self.com[2]));
        let r = &t.rot;
        let i = r.mul_mat(&Mat3 { m: self.inertia }).mul_mat(&r.transpose());
        Inertial {
            mass: self.mass,
            com: [c.x, c.y, c.z],
            inertia: i.m,
        }
    }

    /// The rigid union of two bodies given in the same frame (parallel-axis theorem).
    pub fn combined(&self, o: &Inertial) -> Inertial {
        let m = self.mass + o.mass;
        if m <= 0.0 {
            return Inertial::zero();
        }
        let mut com = [0.0; 3];
        for (k, c) in com.iter_mut().enumerate() {
            *c = (self.mass * self.com[k] + o.mass * o.com[k]) / m;
        }
        let mut inertia = [[0.0; 3]; 3];
        for body in [self, o] {
            let d = [
                body.com[0] - com[0],
                body.com[1] - com[1],
                body.com[2] - com[2],
            ];
            let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            for a in 0..3 {
                for b in 0..3 {
                    let delta = if a == b { 1.0 } else { 0.0 };
                    inertia[a][b] += body.inertia[a][b] + body.mass * (d2 * delta - d[a] * d[b]);
                }
            }
        }
        Inertial {
            mass: m,
            com,
            inertia,
        }
    }
}

/// A link: the rigid body moved by one joint, with everything fixed to it lumped in.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// Name (URDF link name or `link_i`).
    pub name: String,
    /// Mass properties in the link frame.
    pub inertial: Inertial,
}

/// A named frame fixed to a link (or to the base), e.g. the flange or a tool centre point.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Name.
    pub name: String,
    /// Index of the link it is fixed to; `None` for the base.
    pub link: Option<usize>,
    /// Its pose in that link's frame.
    pub transform: Transform<f64>,
}

/// A serial kinematic chain with its mass properties.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Robot name.
    pub name: String,
    /// Name of the base (root) link.
    pub base_name: String,
    /// Pose of the base frame in the world.
    pub base: Transform<f64>,
    /// Moving joints, base to tip.
    pub joints: Vec<Joint>,
    /// `links[i]` is moved by `joints[i]`.
    pub links: Vec<Link>,
    /// Named fixed frames.
    pub frames: Vec<Frame>,
    /// Gravitational acceleration in the world frame (m/s²).
    pub gravity: [f64; 3],
}

/// Standard gravity, pointing down the world z axis.
pub const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// One row of a standard Denavit–Hartenberg table:
/// `T_{i-1,i} = Rz(θ) Tz(d) Tx(a) Rx(α)` with `θ = sign q + offset` (revolute) or
/// `d = sign q + offset` (prismatic).
#[derive(Clone, Debug, PartialEq)]
pub struct DhRow {
    /// Revolute (θ varies) or prismatic (d varies).
    pub kind: JointKind,
    /// Link length a (m).
    pub a: f64,
    /// Link twist α (rad).
    pub alpha: f64,
    /// Link offset d (m); for a prismatic joint, the constant part of d.
    pub d: f64,
    /// Joint angle θ (rad); for a revolute joint, the constant part of θ.
    pub theta: f64,
    /// +1 or -1: the joint variable's sign relative to the DH variable.
    pub sign: f64,
    /// Mass properties given in DH frame i.
    pub inertial: Inertial,
    /// Limits of the joint variable q.
    pub limits: JointLimits,
}

impl Chain {
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Index of the link with this name.
    pub fn link_index(&self, name: &str) -> Result<usize, RoboticsError> {
        self.links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| RoboticsError::UnknownLink(name.to_string()))
    }

    /// The named fixed frame.
    pub fn frame(&self, name: &str) -> Result<&Frame, RoboticsError> {
        self.frames
            .iter()
            .find(|f| f.name == name)
            .ok_or_else(|| RoboticsError::UnknownFrame(name.to_string()))
    }

    /// Adds (or replaces) a named frame fixed to link `link`.
    pub fn add_frame(&mut self, name: &str, link: usize, transform: Transform<f64>) {
        self.frames.retain(|f| f.name != name);
        self.frames.push(Frame {
            name: name.to_string(),
            link: Some(link),
            transform,
        });
    }

    /// Lumps a rigid body (a payload), given in the frame of link `link`, into that link.
    pub fn attach_body(&mut self, link: usize, body: &Inertial) -> Result<(), RoboticsError> {
        let l = self
            .links
            .get_mut(link)
            .ok_or_else(|| RoboticsError::UnknownLink(format!("#{link}")))?;
        l.inertial = l.inertial.combined(body);
        Ok(())
    }

    /// Checks that a vector has one entry per joint.
    pub fn check_len(&self, what: &'static str, len: usize) -> Result<(), RoboticsError> {
        if len != self.dof() {
            return Err(RoboticsError::Dimension {
                what,
                got: len,
                expected: self.dof(),
            });
        }
        Ok(())
    }

    /// A chain from a standard DH table. DH frame `n` becomes the frame named `"dh_tip"`, and
    /// each DH frame `i` the frame `"dh_i"` (fixed to link `i-1` of this crate's convention).
    ///
    /// DH puts joint `i`'s axis on `z_{i-1}`, so joint `i`'s frame here is DH frame `i-1`
    /// rotated (revolute) or shifted (prismatic) by the joint's constant part:
    /// origin_i = A_{i-1} · B_i with B_i = Rz(θ_i) for a revolute and Rz(θ_i) Tz(d_i) for a
    /// prismatic joint, A = Tz(d) Tx(a) Rx(α) (revolute) or Tx(a) Rx(α) (prismatic), axis
    /// `sign · z`.
    pub fn from_dh(name: &str, rows: &[DhRow]) -> Result<Chain, RoboticsError> {
        let mut joints = Vec::with_capacity(rows.len());
        let mut links = Vec::with_capacity(rows.len());
        let mut frames = vec![Frame {
            name: "dh_0".to_string(),
            link: None,
            transform: Transform::identity(),
        }];
        let mut prev_after = Transform::identity();
        for (i, row) in rows.iter().enumerate() {
            if row.sign != 1.0 && row.sign != -1.0 {
                return Err(RoboticsError::data(
                    format!("DH row {i}"),
                    "sign must be +1 or -1",
                ));
            }
            let (before, after) = match row.kind {
                JointKind::Revolute => (
                    Transform::rot_z(row.theta),
                    Transform::translation([0.0, 0.0, row.d])
                        .compose(&Transform::translation([row.a, 0.0, 0.0]))
                        .compose(&Transform::rot_x(row.alpha)),
                ),
                JointKind::Prismatic => (
                    Transform::rot_z(row.theta).compose(&Transform::translation([0.0, 0.0, row.d])),
                    Transform::translation([row.a, 0.0, 0.0]).compose(&Transform::rot_x(row.alpha)),
                ),
            };
            joints.push(Joint {
                name: format!("joint_{}", i + 1),
                kind: row.kind,
                origin: prev_after.compose(&before),
                axis: [0.0, 0.0, row.sign],
                limits: row.limits,
            });
            links.push(Link {
                name: format!("link_{}", i + 1),
                inertial: row.inertial.transformed(&after),
            });
            frames.push(Frame {
                name: format!("dh_{}", i + 1),
                link: Some(i),
                transform: after.clone(),
            });
            prev_after = after;
        }
        if let Some(last) = frames.last().cloned() {
            frames.push(Frame {
                name: "dh_tip".to_string(),
                ..last
            });
        }
        Ok(Chain {
            name: name.to_string(),
            base_name: "dh_0".to_string(),
            base: Transform::identity(),
            joints,
            links,
            frames,
            gravity: GRAVITY,
        })
    }
}
