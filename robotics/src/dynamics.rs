//! Rigid-body dynamics of a serial chain, generic over the scalar:
//! `M(q) q̈ + C(q, q̇) q̇ + G(q) = τ` (5.38a), with motor rotor inertia and gear ratios as (6.2),
//! `[M(q) + R J_m R] q̈ + C(q, q̇) q̇ + G(q) = R τ_m`.
//!
//! Inverse dynamics is Featherstone's recursive Newton–Euler algorithm (RNEA, *Rigid Body
//! Dynamics Algorithms*, Table 5.1) and the mass matrix his composite-rigid-body algorithm
//! (CRBA, Table 6.2), both in link coordinates with spatial vectors kept as pairs of 3-vectors
//! (angular, linear). Gravity enters as a fictitious base acceleration `-g`.

use crate::error::RoboticsError;
use crate::kinematics::joint_transform;
use crate::model::{Chain, JointKind};
use crate::scalar::Scalar;
use crate::spatial::{Mat3, Transform, Vec3};

/// A spatial motion or force vector: (angular, linear) for motion, (moment, force) for force.
#[derive(Clone, Debug)]
struct Spatial<T> {
    ang: Vec3<T>,
    lin: Vec3<T>,
}

impl<T: Scalar> Spatial<T> {
    fn zero() -> Self {
        Spatial {
            ang: Vec3::zero(),
            lin: Vec3::zero(),
        }
    }
    fn add(&self, o: &Self) -> Self {
        Spatial {
            ang: &self.ang + &o.ang,
            lin: &self.lin + &o.lin,
        }
    }
    /// Motion cross product `self ×m m`.
    fn cross_motion(&self, m: &Self) -> Self {
        Spatial {
            ang: self.ang.cross(&m.ang),
            lin: self.ang.cross(&m.lin) + self.lin.cross(&m.ang),
        }
    }
    /// Force cross product `self ×* f`.
    fn cross_force(&self, f: &Self) -> Self {
        Spatial {
            ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin),
            lin: self.ang.cross(&f.lin),
        }
    }
}

/// Pose of link i in its parent: `E` (link axes in the parent) and `r` (origin in the parent).
/// Motion parent -> child: `ω_c = Eᵀ ω_p`, `v_c = Eᵀ (v_p + ω_p × r)`.
fn motion_to_child<T: Scalar>(x: &Transform<T>, m: &Spatial<T>) -> Spatial<T> {
    Spatial {
        ang: x.rot.tmul_vec(&m.ang),
        lin: x.rot.tmul_vec(&(&m.lin + &m.ang.cross(&x.pos))),
    }
}

/// Force child -> parent: `f_p = E f_c`, `n_p = E n_c + r × f_p`.
fn force_to_parent<T: Scalar>(x: &Transform<T>, f: &Spatial<T>) -> Spatial<T> {
    let lin = x.rot.mul_vec(&f.lin);
    Spatial {
        ang: x.rot.mul_vec(&f.ang) + x.pos.cross(&lin),
        lin,
    }
}

/// Rigid-body inertia about a frame's origin: mass `m`, first moment `h = m c`, rotational
/// inertia `i_o` about the origin. Sums of bodies in one frame add component-wise.
#[derive(Clone, Debug)]
struct BodyInertia<T> {
    m: T,
    h: Vec3<T>,
    i_o: Mat3<T>,
}

impl<T: Scalar> BodyInertia<T> {
    fn of_link(chain: &Chain, i: usize) -> Self {
        let b = &chain.links[i].inertial;
        let c = b.com;
        let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        let mut i_o = b.inertia;
        for a in 0..3 {
            for k in 0..3 {
                let delta = if a == k { 1.0 } else { 0.0 };
                i_o[a][k] += b.mass * (c2 * delta - c[a] * c[k]);
            }
        }
        BodyInertia {
            m: T::from(b.mass),
            h: Vec3::from_f64([b.mass * c[0], b.mass * c[1], b.mass * c[2]]),
            i_o: Mat3::from_f64(i_o),
        }
    }

    /// `I v`: `(I_o ω + h × v, m v - h × ω)`.
    fn apply(&self, v: &Spatial<T>) -> Spatial<T> {
        Spatial {
            ang: self.i_o.mul_vec(&v.ang) + self.h.cross(&v.lin),
            lin: v.lin.scale(&self.m) - self.h.cross(&v.ang),
        }
    }

    /// The same body described in the parent frame (`x`: pose of this frame in the parent):
    /// `h_p = m r + E h`, `I_p = E I_o Eᵀ - [r]×[E h]× - [E h]×[r]× - m [r]×[r]×`.
    fn to_parent(&self, x: &Transform<T>) -> Self {
        let eh = x.rot.mul_vec(&self.h);
        let r = &x.pos;
        let sr = Mat3::skew(r);
        let seh = Mat3::skew(&eh);
        let rot_i = x.rot.mul_mat(&self.i_o).mul_mat(&x.rot.transpose());
        let mut i_p = rot_i - sr.mul_mat(&seh) - seh.mul_mat(&sr);
        let srr = sr.mul_mat(&sr);
        for a in 0..3 {
            for k in 0..3 {
                i_p.m[a][k] -= srr.m[a][k].clone() * self.m.clone();
            }
        }
        BodyInertia {
            m: self.m.clone(),
            h: r.scale(&self.m) + eh,
            i_o: i_p,
        }
    }

    fn add(&self, o: &Self) -> Self {
        BodyInertia {
            m: self.m.clone() + o.m.clone(),
            h: &self.h + &o.h,
            i_o: &self.i_o + &o.i_o,
        }
    }
}

/// Motion subspace `S_i` of joint i in its link frame, scaled by `s`.
fn subspace<T: Scalar>(chain: &Chain, i: usize, s: &T) -> Spatial<T> {
    let j = &chain.joints[i];
    let a = Vec3::const_times(j.axis, s);
    match j.kind {
        JointKind::Revolute => Spatial {
            ang: a,
            lin: Vec3::zero(),
        },
        JointKind::Prismatic => Spatial {
            ang: Vec3::zero(),
            lin: a,
        },
    }
}

/// `S_iᵀ f`.
fn project<T: Scalar>(chain: &Chain, i: usize, f: &Spatial<T>) -> T {
    let j = &chain.joints[i];
    let v = match j.kind {
        JointKind::Revolute => &f.ang,
        JointKind::Prismatic => &f.lin,
    };
    let mut out: Option<T> = None;
    for (k, &a) in j.axis.iter().enumerate() {
        if a != 0.0 {
            let term = if a == 1.0 {
                v[k].clone()
            } else {
                v[k].clone() * a
            };
            out = Some(match out {
                Some(o) => o + term,
                None => term,
            });
        }
    }
    out.unwrap_or_else(T::zero)
}

fn joint_transforms<T: Scalar>(chain: &Chain, q: &[T]) -> Vec<Transform<T>> {
    q.iter()
        .enumerate()
        .map(|(i, qi)| joint_transform(chain, i, qi))
        .collect()
}

/// Recursive Newton–Euler inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + g_scale · G(q)`;
/// `with_gravity = false` drops the gravity term.
pub fn rnea<T: Scalar>(
    chain: &Chain,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    with_gravity: bool,
) -> Result<Vec<T>, RoboticsError> {
    let n = chain.dof();
    chain.check_len("q", q.len())?;
    chain.check_len("qd", qd.len())?;
    chain.check_len("qdd", qdd.len())?;
    let xs = joint_transforms(chain, q);
    // Base: at rest, accelerating upwards at -g (expressed in the base frame).
    let mut a_prev = Spatial::zero();
    if with_gravity {
        let g = Mat3::<f64>::from_f64(chain.base.rot.m).tmul_vec(&Vec3::new(
            chain.gravity[0],
            chain.gravity[1],
            chain.gravity[2],
        ));
        a_prev.lin = Vec3::from_f64([-g.x, -g.y, -g.z]);
    }
    let mut v_prev = Spatial::zero();
    let mut forces = Vec::with_capacity(n);
    for i in 0..n {
        let vj = subspace(chain, i, &qd[i]);
        let v = motion_to_child(&xs[i], &v_prev).add(&vj);
        let a = motion_to_child(&xs[i], &a_prev)
            .add(&subspace(chain, i, &qdd[i]))
            .add(&v.cross_motion(&vj));
        let inertia = BodyInertia::of_link(chain, i);
        let f = inertia.apply(&a).add(&v.cross_force(&inertia.apply(&v)));
        forces.push(f);
        v_prev = v;
        a_prev = a;
    }
    let mut tau = vec![T::zero(); n];
    for i in (0..n).rev() {
        tau[i] = project(chain, i, &forces[i]);
        if i > 0 {
            let fp = force_to_parent(&xs[i], &forces[i]);
            forces[i - 1] = forces[i - 1].add(&fp);
        }
    }
    Ok(tau)
}

/// Inverse dynamics with gravity: `τ = M(q) q̈ + C(q, q̇) q̇ + G(q)` (5.38a).
pub fn inverse_dynamics<T: Scalar>(
    chain: &Chain,
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> Result<Vec<T>, RoboticsError> {
    rnea(chain, q, qd, qdd, true)
}

/// Gravity torques `G(q)`.
pub fn gravity_torques<T: Scalar>(chain: &Chain, q: &[T]) -> Result<Vec<T>, RoboticsError> {
    let z = vec![T::zero(); q.len()];
    rnea(chain, q, &z, &z, true)
}

/// Coriolis and centrifugal torques `C(q, q̇) q̇`.
pub fn coriolis_torques<T: Scalar>(
    chain: &Chain,
    q: &[T],
    qd: &[T],
) -> Result<Vec<T>, RoboticsError> {
    let z = vec![T::zero(); q.len()];
    rnea(chain, q, qd, &z, false)
}

/// Bias torques `h = C(q, q̇) q̇ + G(q)`.
pub fn bias_torques<T: Scalar>(chain: &Chain, q: &[T], qd: &[T]) -> Result<Vec<T>, RoboticsError> {
    let z = vec![T::zero(); q.len()];
    rnea(chain, q, qd, &z, true)
}

/// The Coriolis matrix of the Christoffel symbols,
/// `C_ij = Σ_k Γ_ijk q̇_k`, `Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j - ∂M_jk/∂q_i)`, for which
/// `Ṁ - 2C` is skew-symmetric.
///
/// The Coriolis vector `c(v) = C(q, v) v` is a quadratic form in `v` whose symmetric bilinear
/// form is `B(u, v)_i = Σ Γ_ijk u_j v_k` (Γ is symmetric in j, k), so
/// `C(q, q̇) x = B(q̇, x) = [c(q̇ + x) - c(q̇ - x)] / 4`, exactly: column j costs two RNEA passes.
pub fn coriolis_matrix<T: Scalar>(
    chain: &Chain,
    q: &[T],
    qd: &[T],
) -> Result<Vec<Vec<T>>, RoboticsError> {
    let n = chain.dof();
    chain.check_len("qd", qd.len())?;
    let mut c = vec![vec![T::zero(); n]; n];
    for j in 0..n {
        let mut plus = qd.to_vec();
        let mut minus = qd.to_vec();
        plus[j] += T::one();
        minus[j] -= T::one();
        let cp = coriolis_torques(chain, q, &plus)?;
        let cm = coriolis_torques(chain, q, &minus)?;
        for i in 0..n {
            c[i][j] = (cp[i].clone() - cm[i].clone()) * 0.25;
        }
    }
    Ok(c)
}

/// The joint-space mass matrix `M(q)` by the composite-rigid-body algorithm (symmetric; both
/// triangles filled).
pub fn mass_matrix<T: Scalar>(chain: &Chain, q: &[T]) -> Result<Vec<Vec<T>>, RoboticsError> {
    let n = chain.dof();
    chain.check_len("q", q.len())?;
    let xs = joint_transforms(chain, q);
    let mut ic: Vec<BodyInertia<T>> = (0..n).map(|i| BodyInertia::of_link(chain, i)).collect();
    for i in (1..n).rev() {
        let p = ic[i].to_parent(&xs[i]);
        ic[i - 1] = ic[i - 1].add(&p);
    }
    let mut m = vec![vec![T::zero(); n]; n];
    for i in 0..n {
        let mut f = ic[i].apply(&subspace(chain, i, &T::one()));
        m[i][i] = project(chain, i, &f);
        let mut j = i;
        while j > 0 {
            f = force_to_parent(&xs[j], &f);
            j -= 1;
            let mij = project(chain, j, &f);
            m[i][j] = mij.clone();
            m[j][i] = mij;
        }
    }
    Ok(m)
}

/// Kinetic energy `½ q̇ᵀ M(q) q̇`.
pub fn kinetic_energy<T: Scalar>(chain: &Chain, q: &[T], qd: &[T]) -> Result<T, RoboticsError> {
    chain.check_len("qd", qd.len())?;
    let m = mass_matrix(chain, q)?;
    let mut e = T::zero();
    for (i, row) in m.iter().enumerate() {
        for (j, mij) in row.iter().enumerate() {
            e += mij.clone() * qd[i].clone() * qd[j].clone();
        }
    }
    Ok(e * 0.5)
}

/// Potential energy `-Σ m_i gᵀ c_i` of the links in the gravity field.
pub fn potential_energy<T: Scalar>(chain: &Chain, q: &[T]) -> Result<T, RoboticsError> {
    let poses = crate::kinematics::link_poses(chain, q)?;
    let g = Vec3::<T>::from_f64(chain.gravity);
    let mut e = T::zero();
    for (pose, link) in poses.iter().zip(&chain.links) {
        let c = pose.apply(&Vec3::from_f64(link.inertial.com));
        e -= g.dot(&c) * link.inertial.mass;
    }
    Ok(e)
}

/// Solves `A x = b` for a symmetric positive definite `A` by an LDLᵀ factorisation without
/// pivoting (valid for SPD matrices; generic over the scalar). For numeric scalars a
/// non-positive pivot is reported as an error.
pub fn solve_spd<T: Scalar>(a: &[Vec<T>], b: &[T]) -> Result<Vec<T>, RoboticsError> {
    let n = b.len();
    if a.len() != n || a.iter().any(|r| r.len() != n) {
        return Err(RoboticsError::Dimension {
            what: "matrix",
            got: a.len(),
            expected: n,
        });
    }
    let mut l = vec![vec![T::zero(); n]; n];
    let mut d: Vec<T> = Vec::with_capacity(n);
    for j in 0..n {
        let mut dj = a[j][j].clone();
        for k in 0..j {
            dj -= l[j][k].clone() * l[j][k].clone() * d[k].clone();
        }
        if let Some(v) = dj.to_f64() {
            if v.is_nan() || v <= 0.0 {
                return Err(RoboticsError::NotPositiveDefinite { index: j, value: v });
            }
        }
        for i in j + 1..n {
            let mut s = a[i][j].clone();
            for k in 0..j {
                s -= l[i][k].clone() * l[j][k].clone() * d[k].clone();
            }
            l[i][j] = s / dj.clone();
        }
        d.push(dj);
    }
    // L y = b, D z = y, Lᵀ x = z.
    let mut x = b.to_vec();
    for i in 0..n {
        for k in 0..i {
            let t = l[i][k].clone() * x[k].clone();
            x[i] -= t;
        }
    }
    for i in 0..n {
        x[i] = x[i].clone() / d[i].clone();
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            let t = l[k][i].clone() * x[k].clone();
            x[i] -= t;
        }
    }
    Ok(x)
}

/// Forward dynamics `q̈ = M(q)⁻¹ (τ - C(q, q̇) q̇ - G(q))` (5.8).
pub fn forward_dynamics<T: Scalar>(
    chain: &Chain,
    q: &[T],
    qd: &[T],
    tau: &[T],
) -> Result<Vec<T>, RoboticsError> {
    chain.check_len("tau", tau.len())?;
    let m = mass_matrix(chain, q)?;
    let h = bias_torques(chain, q, qd)?;
    let rhs: Vec<T> = tau.iter().zip(h).map(|(t, h)| t.clone() - h).collect();
    solve_spd(&m, &rhs)
}
