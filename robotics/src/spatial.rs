//! Rigid transforms over the 3-vectors and 3x3 matrices of `ocp_ad::linalg` (re-exported
//! here as [`Vec3`] and [`Mat3`]), generic over the scalar.
//!
//! The robot code works with pairs of 3-vectors (Featherstone's spatial vectors split into their
//! angular and linear parts) rather than 6x6 matrices: it is fewer operations, and with symbolic
//! scalars it keeps the expression graphs small. Constants (`f64`) stay `f64` where a geometric
//! quantity is fixed (joint axes, link offsets), so no symbolic multiplication by 0 or 1 is made.

pub use ocp_ad::linalg::{Mat3, Vec3};

use crate::scalar::Scalar;

/// Rotation matrix of URDF roll-pitch-yaw angles: `Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn rpy_matrix(rpy: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// A rigid transform `x -> rot x + pos` (the pose of a frame in its parent).
#[derive(Clone, Debug, PartialEq)]
pub struct Transform<T> {
    /// Rotation: columns are the frame's axes in the parent.
    pub rot: Mat3<T>,
    /// Position of the frame's origin in the parent.
    pub pos: Vec3<T>,
}

impl<T: Scalar> Transform<T> {
    /// The identity.
    pub fn identity() -> Self {
        Transform {
            rot: Mat3::identity(),
            pos: Vec3::zero(),
        }
    }
    /// A constant transform.
    pub fn from_f64(t: &Transform<f64>) -> Self {
        Transform {
            rot: Mat3::from_f64(t.rot.m),
            pos: Vec3::from_f64([t.pos.x, t.pos.y, t.pos.z]),
        }
    }
    /// Composition `self * o` (o expressed in self's frame).
    pub fn compose(&self, o: &Self) -> Self {
        Transform {
            rot: self.rot.mul_mat(&o.rot),
            pos: &self.pos + &self.rot.mul_vec(&o.pos),
        }
    }
    /// Image of a point.
    pub fn apply(&self, p: &Vec3<T>) -> Vec3<T> {
        &self.pos + &self.rot.mul_vec(p)
    }
    /// The inverse transform.
    pub fn inverse(&self) -> Self {
        let rt = self.rot.transpose();
        let pos = -rt.mul_vec(&self.pos);
        Transform { rot: rt, pos }
    }
}

impl Transform<f64> {
    /// A constant transform from a translation and URDF roll-pitch-yaw angles.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Transform {
            rot: Mat3 { m: rpy_matrix(rpy) },
            pos: Vec3::new(xyz[0], xyz[1], xyz[2]),
        }
    }
    /// Rotation about z by `theta`, then translation (the standard-DH building blocks).
    pub fn rot_z(theta: f64) -> Self {
        Transform {
            rot: Mat3::rot_axis(Vec3::new(0.0, 0.0, 1.0), theta),
            pos: Vec3::zero(),
        }
    }
    /// Rotation about x by `alpha`.
    pub fn rot_x(alpha: f64) -> Self {
        Transform {
            rot: Mat3::rot_axis(Vec3::new(1.0, 0.0, 0.0), alpha),
            pos: Vec3::zero(),
        }
    }
    /// Pure translation.
    pub fn translation(p: [f64; 3]) -> Self {
        Transform {
            rot: Mat3::identity(),
            pos: Vec3::new(p[0], p[1], p[2]),
        }
    }
}
