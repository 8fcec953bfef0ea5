//! Small 3-D vectors, rotation matrices and rigid transforms, generic over the scalar.
//!
//! The robot code works with pairs of 3-vectors (Featherstone's spatial vectors split into their
//! angular and linear parts) rather than 6x6 matrices: it is fewer operations, and with symbolic
//! scalars it keeps the expression graphs small. Constants (`f64`) stay `f64` where a geometric
//! quantity is fixed (joint axes, link offsets), so no symbolic multiplication by 0 or 1 is made.

use crate::scalar::Scalar;

/// A 3-vector.
#[derive(Clone, Debug, PartialEq)]
pub struct Vec3<T> {
    /// x component.
    pub x: T,
    /// y component.
    pub y: T,
    /// z component.
    pub z: T,
}

impl<T: Scalar> Vec3<T> {
    /// A vector from its components.
    pub fn new(x: T, y: T, z: T) -> Self {
        Vec3 { x, y, z }
    }
    /// The zero vector.
    pub fn zero() -> Self {
        Vec3::new(T::zero(), T::zero(), T::zero())
    }
    /// A constant vector.
    pub fn from_f64(v: [f64; 3]) -> Self {
        Vec3::new(T::from(v[0]), T::from(v[1]), T::from(v[2]))
    }
    /// The numeric components, if numeric.
    pub fn to_f64(&self) -> Option<[f64; 3]> {
        Some([self.x.to_f64()?, self.y.to_f64()?, self.z.to_f64()?])
    }
    /// Component `i` (0, 1, 2).
    pub fn get(&self, i: usize) -> &T {
        match i {
            0 => &self.x,
            1 => &self.y,
            _ => &self.z,
        }
    }
    /// Sum.
    pub fn add(&self, o: &Self) -> Self {
        Vec3::new(
            self.x.clone() + o.x.clone(),
            self.y.clone() + o.y.clone(),
            self.z.clone() + o.z.clone(),
        )
    }
    /// Difference.
    pub fn sub(&self, o: &Self) -> Self {
        Vec3::new(
            self.x.clone() - o.x.clone(),
            self.y.clone() - o.y.clone(),
            self.z.clone() - o.z.clone(),
        )
    }
    /// Negation.
    pub fn neg(&self) -> Self {
        Vec3::new(-self.x.clone(), -self.y.clone(), -self.z.clone())
    }
    /// Product with a scalar.
    pub fn scale(&self, s: &T) -> Self {
        Vec3::new(
            self.x.clone() * s.clone(),
            self.y.clone() * s.clone(),
            self.z.clone() * s.clone(),
        )
    }
    /// Product with a constant.
    pub fn scale_f64(&self, s: f64) -> Self {
        Vec3::new(self.x.clone() * s, self.y.clone() * s, self.z.clone() * s)
    }
    /// Dot product.
    pub fn dot(&self, o: &Self) -> T {
        self.x.clone() * o.x.clone() + self.y.clone() * o.y.clone() + self.z.clone() * o.z.clone()
    }
    /// Cross product.
    pub fn cross(&self, o: &Self) -> Self {
        Vec3::new(
            self.y.clone() * o.z.clone() - self.z.clone() * o.y.clone(),
            self.z.clone() * o.x.clone() - self.x.clone() * o.z.clone(),
            self.x.clone() * o.y.clone() - self.y.clone() * o.x.clone(),
        )
    }
    /// Squared Euclidean norm.
    pub fn norm_squared(&self) -> T {
        self.dot(self)
    }
    /// Euclidean norm.
    pub fn norm(&self) -> T {
        self.norm_squared().sqrt()
    }
    /// `s * c` where `c` is a constant vector; zero components of `c` give exact zeros.
    pub fn const_times(c: [f64; 3], s: &T) -> Self {
        let f = |v: f64| {
            if v == 0.0 {
                T::zero()
            } else if v == 1.0 {
                s.clone()
            } else if v == -1.0 {
                -s.clone()
            } else {
                s.clone() * v
            }
        };
        Vec3::new(f(c[0]), f(c[1]), f(c[2]))
    }
}

/// A 3x3 matrix, stored by rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Mat3<T> {
    /// Entries `m[row][col]`.
    pub m: [[T; 3]; 3],
}

impl<T: Scalar> Mat3<T> {
    /// The identity.
    pub fn identity() -> Self {
        Self::from_f64([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    }
    /// The zero matrix.
    pub fn zero() -> Self {
        Self::from_f64([[0.0; 3]; 3])
    }
    /// A constant matrix.
    pub fn from_f64(a: [[f64; 3]; 3]) -> Self {
        Mat3 {
            m: a.map(|r| r.map(T::from)),
        }
    }
    /// The numeric entries, if numeric.
    pub fn to_f64(&self) -> Option<[[f64; 3]; 3]> {
        let mut a = [[0.0; 3]; 3];
        for (i, row) in self.m.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                a[i][j] = v.to_f64()?;
            }
        }
        Some(a)
    }
    /// Column `j`.
    pub fn column(&self, j: usize) -> Vec3<T> {
        Vec3::new(
            self.m[0][j].clone(),
            self.m[1][j].clone(),
            self.m[2][j].clone(),
        )
    }
    /// Transpose.
    pub fn transpose(&self) -> Self {
        let m = &self.m;
        Mat3 {
            m: [
                [m[0][0].clone(), m[1][0].clone(), m[2][0].clone()],
                [m[0][1].clone(), m[1][1].clone(), m[2][1].clone()],
                [m[0][2].clone(), m[1][2].clone(), m[2][2].clone()],
            ],
        }
    }
    /// Matrix-vector product.
    pub fn mul_vec(&self, v: &Vec3<T>) -> Vec3<T> {
        let r = |i: usize| {
            self.m[i][0].clone() * v.x.clone()
                + self.m[i][1].clone() * v.y.clone()
                + self.m[i][2].clone() * v.z.clone()
        };
        Vec3::new(r(0), r(1), r(2))
    }
    /// Transposed matrix-vector product `selfᵀ v`.
    pub fn tmul_vec(&self, v: &Vec3<T>) -> Vec3<T> {
        let c = |j: usize| {
            self.m[0][j].clone() * v.x.clone()
                + self.m[1][j].clone() * v.y.clone()
                + self.m[2][j].clone() * v.z.clone()
        };
        Vec3::new(c(0), c(1), c(2))
    }
    /// Matrix product.
    pub fn mul(&self, o: &Self) -> Self {
        let e = |i: usize, j: usize| {
            self.m[i][0].clone() * o.m[0][j].clone()
                + self.m[i][1].clone() * o.m[1][j].clone()
                + self.m[i][2].clone() * o.m[2][j].clone()
        };
        Mat3 {
            m: [
                [e(0, 0), e(0, 1), e(0, 2)],
                [e(1, 0), e(1, 1), e(1, 2)],
                [e(2, 0), e(2, 1), e(2, 2)],
            ],
        }
    }
    /// Sum.
    pub fn add(&self, o: &Self) -> Self {
        let mut r = self.clone();
        for i in 0..3 {
            for j in 0..3 {
                r.m[i][j] += o.m[i][j].clone();
            }
        }
        r
    }
    /// Difference.
    pub fn sub(&self, o: &Self) -> Self {
        let mut r = self.clone();
        for i in 0..3 {
            for j in 0..3 {
                r.m[i][j] -= o.m[i][j].clone();
            }
        }
        r
    }
    /// The cross-product matrix `[v]×` (`[v]× w = v × w`).
    pub fn skew(v: &Vec3<T>) -> Self {
        Mat3 {
            m: [
                [T::zero(), -v.z.clone(), v.y.clone()],
                [v.z.clone(), T::zero(), -v.x.clone()],
                [-v.y.clone(), v.x.clone(), T::zero()],
            ],
        }
    }
    /// Rotation by `angle` about the constant unit `axis` (Rodrigues' formula,
    /// `R = I cos + [k]× sin + k kᵀ (1 - cos)`), written so that a coordinate axis gives the
    /// familiar three-nonzero-term matrix.
    pub fn rot_axis(axis: [f64; 3], angle: &T) -> Self {
        let (c, s) = (angle.cos(), angle.sin());
        let k = axis;
        let skew = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
        // Entry (i, j) = k_i k_j + (delta_ij - k_i k_j) cos + skew_ij sin, zero terms omitted.
        let entry = |i: usize, j: usize| {
            let kk = k[i] * k[j];
            let cc = if i == j { 1.0 } else { 0.0 } - kk;
            let mut e: Option<T> = (kk != 0.0).then(|| T::from(kk));
            for (coef, f) in [(cc, &c), (skew[i][j], &s)] {
                if coef != 0.0 {
                    let term = if coef == 1.0 {
                        f.clone()
                    } else {
                        f.clone() * coef
                    };
                    e = Some(match e {
                        Some(e) => e + term,
                        None => term,
                    });
                }
            }
            e.unwrap_or_else(T::zero)
        };
        Mat3 {
            m: [
                [entry(0, 0), entry(0, 1), entry(0, 2)],
                [entry(1, 0), entry(1, 1), entry(1, 2)],
                [entry(2, 0), entry(2, 1), entry(2, 2)],
            ],
        }
    }
}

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
            rot: self.rot.mul(&o.rot),
            pos: self.pos.add(&self.rot.mul_vec(&o.pos)),
        }
    }
    /// Image of a point.
    pub fn apply(&self, p: &Vec3<T>) -> Vec3<T> {
        self.pos.add(&self.rot.mul_vec(p))
    }
    /// The inverse transform.
    pub fn inverse(&self) -> Self {
        let rt = self.rot.transpose();
        let pos = rt.mul_vec(&self.pos).neg();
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
            rot: Mat3::rot_axis([0.0, 0.0, 1.0], &theta),
            pos: Vec3::zero(),
        }
    }
    /// Rotation about x by `alpha`.
    pub fn rot_x(alpha: f64) -> Self {
        Transform {
            rot: Mat3::rot_axis([1.0, 0.0, 0.0], &alpha),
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
