//! Small dense linear algebra generic over [`Scalar`]: [`Vec3`], [`Mat3`] (with the elementary
//! rotations) and the dynamic [`Vector`] and [`Matrix`], so that kinematics reads like the maths
//! and runs on `f64`, duals or expressions alike.

use std::borrow::Borrow;
use std::ops::{Add, Index, IndexMut, Mul, Neg, Sub};

use crate::{AdError, Scalar};

/// A 3-vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3<T> {
    /// First component.
    pub x: T,
    /// Second component.
    pub y: T,
    /// Third component.
    pub z: T,
}

impl<T: Scalar> Vec3<T> {
    /// `(x, y, z)`.
    pub fn new(x: T, y: T, z: T) -> Self {
        Vec3 { x, y, z }
    }
    /// The zero vector.
    pub fn zero() -> Self {
        Vec3::new(T::zero(), T::zero(), T::zero())
    }
    /// A vector of numbers converted to `T`.
    pub fn from_f64(v: [f64; 3]) -> Self {
        Vec3::new(T::from(v[0]), T::from(v[1]), T::from(v[2]))
    }
    /// The components as an array.
    pub fn to_array(&self) -> [T; 3] {
        [self.x.clone(), self.y.clone(), self.z.clone()]
    }
    /// The numeric components, if numeric (`None` for a symbolic entry).
    pub fn to_f64(&self) -> Option<[f64; 3]> {
        Some([self.x.to_f64()?, self.y.to_f64()?, self.z.to_f64()?])
    }
    /// `s v` for a number `s`.
    pub fn scale_f64(&self, s: f64) -> Vec3<T> {
        Vec3::new(self.x.clone() * s, self.y.clone() * s, self.z.clone() * s)
    }
    /// `s c` for a constant vector `c`: zero components of `c` give exact zeros and `±1`
    /// components `±s`, so expression graphs carry no multiplications by 0 or 1.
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
    /// Euclidean inner product.
    pub fn dot(&self, o: &Vec3<T>) -> T {
        self.x.clone() * o.x.clone() + self.y.clone() * o.y.clone() + self.z.clone() * o.z.clone()
    }
    /// Cross product `self x o`.
    pub fn cross(&self, o: &Vec3<T>) -> Vec3<T> {
        Vec3::new(
            self.y.clone() * o.z.clone() - self.z.clone() * o.y.clone(),
            self.z.clone() * o.x.clone() - self.x.clone() * o.z.clone(),
            self.x.clone() * o.y.clone() - self.y.clone() * o.x.clone(),
        )
    }
    /// `|v|^2`.
    pub fn norm_squared(&self) -> T {
        self.dot(self)
    }
    /// `|v|`.
    pub fn norm(&self) -> T {
        self.norm_squared().sqrt()
    }
    /// `s v`.
    pub fn scale(&self, s: &T) -> Vec3<T> {
        Vec3::new(
            self.x.clone() * s.clone(),
            self.y.clone() * s.clone(),
            self.z.clone() * s.clone(),
        )
    }
    /// Component-wise map.
    pub fn map<U, F: Fn(&T) -> U>(&self, f: F) -> Vec3<U> {
        Vec3 {
            x: f(&self.x),
            y: f(&self.y),
            z: f(&self.z),
        }
    }
}

impl<T> From<[T; 3]> for Vec3<T> {
    fn from([x, y, z]: [T; 3]) -> Self {
        Vec3 { x, y, z }
    }
}

impl<T> Index<usize> for Vec3<T> {
    type Output = T;
    /// Components 0, 1, 2; panics on a larger index, like a slice.
    fn index(&self, i: usize) -> &T {
        match i {
            0 => &self.x,
            1 => &self.y,
            2 => &self.z,
            _ => panic!("Vec3 index {i} out of range"),
        }
    }
}

impl<T> IndexMut<usize> for Vec3<T> {
    fn index_mut(&mut self, i: usize) -> &mut T {
        match i {
            0 => &mut self.x,
            1 => &mut self.y,
            2 => &mut self.z,
            _ => panic!("Vec3 index {i} out of range"),
        }
    }
}

macro_rules! vec3_op {
    ($tr:ident, $m:ident) => {
        impl<T: Scalar> $tr<&Vec3<T>> for &Vec3<T> {
            type Output = Vec3<T>;
            fn $m(self, o: &Vec3<T>) -> Vec3<T> {
                Vec3::new(
                    self.x.clone().$m(o.x.clone()),
                    self.y.clone().$m(o.y.clone()),
                    self.z.clone().$m(o.z.clone()),
                )
            }
        }
        impl<T: Scalar> $tr<Vec3<T>> for Vec3<T> {
            type Output = Vec3<T>;
            fn $m(self, o: Vec3<T>) -> Vec3<T> {
                (&self).$m(&o)
            }
        }
        impl<T: Scalar> $tr<&Vec3<T>> for Vec3<T> {
            type Output = Vec3<T>;
            fn $m(self, o: &Vec3<T>) -> Vec3<T> {
                (&self).$m(o)
            }
        }
        impl<T: Scalar> $tr<Vec3<T>> for &Vec3<T> {
            type Output = Vec3<T>;
            fn $m(self, o: Vec3<T>) -> Vec3<T> {
                self.$m(&o)
            }
        }
    };
}
vec3_op!(Add, add);
vec3_op!(Sub, sub);

impl<T: Scalar> Neg for Vec3<T> {
    type Output = Vec3<T>;
    fn neg(self) -> Vec3<T> {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}
impl<T: Scalar> Neg for &Vec3<T> {
    type Output = Vec3<T>;
    fn neg(self) -> Vec3<T> {
        -self.clone()
    }
}

/// A 3x3 matrix, row-major: `m[i][j]` is row i, column j.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mat3<T> {
    /// Rows.
    pub m: [[T; 3]; 3],
}

impl<T: Scalar> Mat3<T> {
    /// The identity.
    pub fn identity() -> Self {
        let (o, z) = (T::one(), T::zero());
        Mat3 {
            m: [
                [o.clone(), z.clone(), z.clone()],
                [z.clone(), o.clone(), z.clone()],
                [z.clone(), z, o],
            ],
        }
    }
    /// The zero matrix.
    pub fn zero() -> Self {
        Mat3::from_fn(|_, _| T::zero())
    }
    /// `m[i][j] = f(i, j)`.
    pub fn from_fn<F: Fn(usize, usize) -> T>(f: F) -> Self {
        Mat3 {
            m: [
                [f(0, 0), f(0, 1), f(0, 2)],
                [f(1, 0), f(1, 1), f(1, 2)],
                [f(2, 0), f(2, 1), f(2, 2)],
            ],
        }
    }
    /// From three rows.
    pub fn from_rows(rows: [[T; 3]; 3]) -> Self {
        Mat3 { m: rows }
    }
    /// A matrix of numbers converted to `T`.
    pub fn from_f64(a: [[f64; 3]; 3]) -> Self {
        Mat3 {
            m: a.map(|r| r.map(T::from)),
        }
    }
    /// The numeric entries, if numeric (`None` for a symbolic entry).
    pub fn to_f64(&self) -> Option<[[f64; 3]; 3]> {
        let mut a = [[0.0; 3]; 3];
        for (i, row) in self.m.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                a[i][j] = v.to_f64()?;
            }
        }
        Some(a)
    }
    /// From three column vectors.
    pub fn from_columns(c0: &Vec3<T>, c1: &Vec3<T>, c2: &Vec3<T>) -> Self {
        let c = [c0, c1, c2];
        Mat3::from_fn(|i, j| c[j][i].clone())
    }
    /// Rotation by `angle` about the x axis.
    pub fn rot_x(angle: impl Borrow<T>) -> Self {
        let (s, c) = (angle.borrow().sin(), angle.borrow().cos());
        let (o, z) = (T::one(), T::zero());
        Mat3::from_rows([
            [o, z.clone(), z.clone()],
            [z.clone(), c.clone(), -s.clone()],
            [z, s, c],
        ])
    }
    /// Rotation by `angle` about the y axis.
    pub fn rot_y(angle: impl Borrow<T>) -> Self {
        let (s, c) = (angle.borrow().sin(), angle.borrow().cos());
        let (o, z) = (T::one(), T::zero());
        Mat3::from_rows([
            [c.clone(), z.clone(), s.clone()],
            [z.clone(), o, z.clone()],
            [-s, z, c],
        ])
    }
    /// Rotation by `angle` about the z axis.
    pub fn rot_z(angle: impl Borrow<T>) -> Self {
        let (s, c) = (angle.borrow().sin(), angle.borrow().cos());
        let (o, z) = (T::one(), T::zero());
        Mat3::from_rows([
            [c.clone(), -s.clone(), z.clone()],
            [s, c, z.clone()],
            [z.clone(), z, o],
        ])
    }
    /// Rotation by `angle` about a fixed `axis` (normalised here), Rodrigues' formula entry by
    /// entry, `R_ij = k_i k_j + (δ_ij - k_i k_j) cos(a) + [k]×_ij sin(a)`, with the terms whose
    /// constant factor is 0 omitted and factors 1 not multiplied, so that a coordinate axis gives
    /// the familiar matrix of three trigonometric entries and expression graphs stay sparse.
    /// A zero axis gives the identity.
    pub fn rot_axis(axis: Vec3<f64>, angle: impl Borrow<T>) -> Self {
        let n = axis.norm();
        if n == 0.0 || !n.is_finite() {
            return Mat3::identity();
        }
        let k = [axis.x / n, axis.y / n, axis.z / n];
        let skew = Mat3::<f64>::skew(&Vec3::from(k)).m;
        let (c, s) = (angle.borrow().cos(), angle.borrow().sin());
        Mat3::from_fn(|i, j| {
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
        })
    }
    /// The cross-product matrix: `skew(v) w = v x w`.
    pub fn skew(v: &Vec3<T>) -> Self {
        let z = T::zero();
        Mat3::from_rows([
            [z.clone(), -v.z.clone(), v.y.clone()],
            [v.z.clone(), z.clone(), -v.x.clone()],
            [-v.y.clone(), v.x.clone(), z],
        ])
    }
    /// Transpose.
    pub fn transpose(&self) -> Self {
        Mat3::from_fn(|i, j| self.m[j][i].clone())
    }
    /// Column `j` (0..3).
    pub fn column(&self, j: usize) -> Vec3<T> {
        Vec3::new(
            self.m[0][j].clone(),
            self.m[1][j].clone(),
            self.m[2][j].clone(),
        )
    }
    /// Row `i` (0..3).
    pub fn row(&self, i: usize) -> Vec3<T> {
        Vec3::new(
            self.m[i][0].clone(),
            self.m[i][1].clone(),
            self.m[i][2].clone(),
        )
    }
    /// `s M`.
    pub fn scale(&self, s: &T) -> Self {
        Mat3::from_fn(|i, j| self.m[i][j].clone() * s.clone())
    }
    /// Trace.
    pub fn trace(&self) -> T {
        self.m[0][0].clone() + self.m[1][1].clone() + self.m[2][2].clone()
    }
    /// `M v`.
    pub fn mul_vec(&self, v: &Vec3<T>) -> Vec3<T> {
        let r = |i: usize| {
            self.m[i][0].clone() * v.x.clone()
                + self.m[i][1].clone() * v.y.clone()
                + self.m[i][2].clone() * v.z.clone()
        };
        Vec3::new(r(0), r(1), r(2))
    }
    /// `Mᵀ v`, without forming the transpose.
    pub fn tmul_vec(&self, v: &Vec3<T>) -> Vec3<T> {
        let c = |j: usize| {
            self.m[0][j].clone() * v.x.clone()
                + self.m[1][j].clone() * v.y.clone()
                + self.m[2][j].clone() * v.z.clone()
        };
        Vec3::new(c(0), c(1), c(2))
    }
    /// `A B`.
    pub fn mul_mat(&self, b: &Mat3<T>) -> Mat3<T> {
        Mat3::from_fn(|i, j| {
            self.m[i][0].clone() * b.m[0][j].clone()
                + self.m[i][1].clone() * b.m[1][j].clone()
                + self.m[i][2].clone() * b.m[2][j].clone()
        })
    }
}

impl<T> Index<(usize, usize)> for Mat3<T> {
    type Output = T;
    fn index(&self, (i, j): (usize, usize)) -> &T {
        &self.m[i][j]
    }
}
impl<T> IndexMut<(usize, usize)> for Mat3<T> {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut T {
        &mut self.m[i][j]
    }
}

macro_rules! mat3_mul {
    ($rhs:ty, $out:ty, $f:ident) => {
        impl<T: Scalar> Mul<&$rhs> for &Mat3<T> {
            type Output = $out;
            fn mul(self, o: &$rhs) -> $out {
                self.$f(o)
            }
        }
        impl<T: Scalar> Mul<$rhs> for Mat3<T> {
            type Output = $out;
            fn mul(self, o: $rhs) -> $out {
                self.$f(&o)
            }
        }
        impl<T: Scalar> Mul<&$rhs> for Mat3<T> {
            type Output = $out;
            fn mul(self, o: &$rhs) -> $out {
                self.$f(o)
            }
        }
        impl<T: Scalar> Mul<$rhs> for &Mat3<T> {
            type Output = $out;
            fn mul(self, o: $rhs) -> $out {
                self.$f(&o)
            }
        }
    };
}
mat3_mul!(Mat3<T>, Mat3<T>, mul_mat);
mat3_mul!(Vec3<T>, Vec3<T>, mul_vec);

macro_rules! mat3_op {
    ($tr:ident, $m:ident) => {
        impl<T: Scalar> $tr<&Mat3<T>> for &Mat3<T> {
            type Output = Mat3<T>;
            fn $m(self, o: &Mat3<T>) -> Mat3<T> {
                Mat3::from_fn(|i, j| self.m[i][j].clone().$m(o.m[i][j].clone()))
            }
        }
        impl<T: Scalar> $tr<Mat3<T>> for Mat3<T> {
            type Output = Mat3<T>;
            fn $m(self, o: Mat3<T>) -> Mat3<T> {
                (&self).$m(&o)
            }
        }
        impl<T: Scalar> $tr<&Mat3<T>> for Mat3<T> {
            type Output = Mat3<T>;
            fn $m(self, o: &Mat3<T>) -> Mat3<T> {
                (&self).$m(o)
            }
        }
        impl<T: Scalar> $tr<Mat3<T>> for &Mat3<T> {
            type Output = Mat3<T>;
            fn $m(self, o: Mat3<T>) -> Mat3<T> {
                self.$m(&o)
            }
        }
    };
}
mat3_op!(Add, add);
mat3_op!(Sub, sub);

/// A dynamic column vector.
#[derive(Clone, Debug, PartialEq)]
pub struct Vector<T> {
    /// The entries.
    pub data: Vec<T>,
}

impl<T: Scalar> Vector<T> {
    /// From entries.
    pub fn new(data: Vec<T>) -> Self {
        Vector { data }
    }
    /// `n` zeros.
    pub fn zeros(n: usize) -> Self {
        Vector {
            data: vec![T::zero(); n],
        }
    }
    /// Length.
    pub fn len(&self) -> usize {
        self.data.len()
    }
    /// True if empty.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    /// Inner product; error if the lengths differ.
    pub fn dot(&self, o: &Vector<T>) -> Result<T, AdError> {
        self.check(o, "Vector::dot")?;
        Ok(self
            .data
            .iter()
            .zip(&o.data)
            .fold(T::zero(), |acc, (a, b)| acc + a.clone() * b.clone()))
    }
    /// Euclidean norm.
    pub fn norm(&self) -> T {
        self.data
            .iter()
            .fold(T::zero(), |acc, a| acc + a.clone() * a.clone())
            .sqrt()
    }
    /// `s v`.
    pub fn scale(&self, s: &T) -> Self {
        Vector::new(self.data.iter().map(|a| a.clone() * s.clone()).collect())
    }
    /// `self + o`; error if the lengths differ.
    pub fn add(&self, o: &Vector<T>) -> Result<Self, AdError> {
        self.check(o, "Vector::add")?;
        Ok(Vector::new(
            self.data
                .iter()
                .zip(&o.data)
                .map(|(a, b)| a.clone() + b.clone())
                .collect(),
        ))
    }
    /// `self - o`; error if the lengths differ.
    pub fn sub(&self, o: &Vector<T>) -> Result<Self, AdError> {
        self.check(o, "Vector::sub")?;
        Ok(Vector::new(
            self.data
                .iter()
                .zip(&o.data)
                .map(|(a, b)| a.clone() - b.clone())
                .collect(),
        ))
    }
    fn check(&self, o: &Vector<T>, op: &'static str) -> Result<(), AdError> {
        if self.len() != o.len() {
            return Err(AdError::DimensionMismatch {
                op,
                lhs: (self.len(), 1),
                rhs: (o.len(), 1),
            });
        }
        Ok(())
    }
}

impl<T> Index<usize> for Vector<T> {
    type Output = T;
    fn index(&self, i: usize) -> &T {
        &self.data[i]
    }
}
impl<T> IndexMut<usize> for Vector<T> {
    fn index_mut(&mut self, i: usize) -> &mut T {
        &mut self.data[i]
    }
}

/// A dynamic dense matrix, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix<T> {
    rows: usize,
    cols: usize,
    data: Vec<T>,
}

impl<T: Scalar> Matrix<T> {
    /// From row-major entries; error unless `data.len() == rows * cols`.
    pub fn new(rows: usize, cols: usize, data: Vec<T>) -> Result<Self, AdError> {
        if rows.checked_mul(cols) != Some(data.len()) {
            return Err(AdError::DimensionMismatch {
                op: "Matrix::new",
                lhs: (rows, cols),
                rhs: (data.len(), 1),
            });
        }
        Ok(Matrix { rows, cols, data })
    }
    /// All zeros.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Matrix {
            rows,
            cols,
            data: vec![T::zero(); rows * cols],
        }
    }
    /// The `n x n` identity.
    pub fn identity(n: usize) -> Self {
        Matrix::from_fn(n, n, |i, j| if i == j { T::one() } else { T::zero() })
    }
    /// `a[i][j] = f(i, j)`.
    pub fn from_fn<F: FnMut(usize, usize) -> T>(rows: usize, cols: usize, mut f: F) -> Self {
        let mut data = Vec::with_capacity(rows * cols);
        for i in 0..rows {
            for j in 0..cols {
                data.push(f(i, j));
            }
        }
        Matrix { rows, cols, data }
    }
    /// From a 3x3 matrix.
    pub fn from_mat3(m: &Mat3<T>) -> Self {
        Matrix::from_fn(3, 3, |i, j| m.m[i][j].clone())
    }
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.rows
    }
    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.cols
    }
    /// Shape `(rows, cols)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }
    /// Entry `(i, j)`, or `None` out of range.
    pub fn get(&self, i: usize, j: usize) -> Option<&T> {
        if i < self.rows && j < self.cols {
            self.data.get(i * self.cols + j)
        } else {
            None
        }
    }
    /// Row-major entries.
    pub fn as_slice(&self) -> &[T] {
        &self.data
    }
    /// Transpose.
    pub fn transpose(&self) -> Self {
        Matrix::from_fn(self.cols, self.rows, |i, j| self[(j, i)].clone())
    }
    /// `A B`; error unless `A.cols == B.rows`.
    pub fn matmul(&self, b: &Matrix<T>) -> Result<Self, AdError> {
        if self.cols != b.rows {
            return Err(AdError::DimensionMismatch {
                op: "Matrix::matmul",
                lhs: self.shape(),
                rhs: b.shape(),
            });
        }
        Ok(Matrix::from_fn(self.rows, b.cols, |i, j| {
            (0..self.cols).fold(T::zero(), |acc, k| {
                acc + self[(i, k)].clone() * b[(k, j)].clone()
            })
        }))
    }
    /// `A v`; error unless `A.cols == v.len()`.
    pub fn mul_vec(&self, v: &Vector<T>) -> Result<Vector<T>, AdError> {
        if self.cols != v.len() {
            return Err(AdError::DimensionMismatch {
                op: "Matrix::mul_vec",
                lhs: self.shape(),
                rhs: (v.len(), 1),
            });
        }
        Ok(Vector::new(
            (0..self.rows)
                .map(|i| {
                    (0..self.cols).fold(T::zero(), |acc, k| {
                        acc + self[(i, k)].clone() * v[k].clone()
                    })
                })
                .collect(),
        ))
    }
    /// The single entry of a 1 x 1 matrix; error otherwise.
    pub fn to_scalar(&self) -> Result<T, AdError> {
        if self.shape() != (1, 1) {
            return Err(AdError::NotScalar {
                what: "Matrix::to_scalar".into(),
                shape: self.shape(),
            });
        }
        Ok(self.data[0].clone())
    }
}

impl<T> Index<(usize, usize)> for Matrix<T> {
    type Output = T;
    /// Panics out of range, like a slice; use [`Matrix::get`] for a checked access.
    fn index(&self, (i, j): (usize, usize)) -> &T {
        assert!(i < self.rows && j < self.cols, "Matrix index out of range");
        &self.data[i * self.cols + j]
    }
}
impl<T> IndexMut<(usize, usize)> for Matrix<T> {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut T {
        assert!(i < self.rows && j < self.cols, "Matrix index out of range");
        &mut self.data[i * self.cols + j]
    }
}
