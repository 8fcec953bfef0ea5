//! Sphere models for collision avoidance: spheres fixed on links, obstacle spheres, a workspace
//! box and self-collision pairs, and their path constraints (5.10), (5.36e)-(5.36f),
//! (5.41c)-(5.41e) as functions of the link poses, generic over the scalar.
//!
//! A distance condition `‖c_j - c_k‖ ≥ r_j + r_k + ε` is returned in the squared form
//! `‖c_j - c_k‖² ≥ (r_j + r_k + ε)²`: the same set (both sides are non-negative), but smooth
//! everywhere, where the norm is not differentiable at coincident centres. The workspace
//! condition keeps the *whole* sphere inside the box with margin ε:
//! `lo + r_j + ε ≤ c_j ≤ hi - r_j - ε` per bounded axis.

use crate::error::RoboticsError;
use crate::kinematics::link_poses;
use crate::model::Chain;
use crate::scalar::Scalar;
use crate::spatial::{Transform, Vec3};

/// A sphere fixed in the world.
#[derive(Clone, Debug, PartialEq)]
pub struct Sphere {
    /// Centre (m).
    pub center: [f64; 3],
    /// Radius (m).
    pub radius: f64,
}

/// A sphere fixed on a link.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkSphere {
    /// A label for reports.
    pub name: String,
    /// Index of the link.
    pub link: usize,
    /// Centre in link coordinates (m).
    pub center: [f64; 3],
    /// Radius (m).
    pub radius: f64,
    /// Whether it is checked against the obstacles and the workspace box (a base turret that
    /// cannot leave its place need not be).
    pub check_environment: bool,
}

/// An axis-aligned box that the robot spheres must stay inside; infinite bounds leave an axis
/// free (a planar robot's z).
#[derive(Clone, Debug, PartialEq)]
pub struct WorkspaceBox {
    /// Lower corner (m).
    pub lower: [f64; 3],
    /// Upper corner (m).
    pub upper: [f64; 3],
}

/// Robot spheres, obstacles, workspace and self-collision pairs, with the clearance ε.
#[derive(Clone, Debug, PartialEq)]
pub struct SphereModel {
    /// Spheres on the robot's links.
    pub robot: Vec<LinkSphere>,
    /// Obstacle spheres.
    pub obstacles: Vec<Sphere>,
    /// Workspace box, if any.
    pub workspace: Option<WorkspaceBox>,
    /// Pairs of indices into `robot` that must not collide.
    pub self_pairs: Vec<(usize, usize)>,
    /// Clearance ε (m).
    pub epsilon: f64,
}

/// Constraint values `lower ≤ values ≤ upper`, with a label per row.
#[derive(Clone, Debug)]
pub struct ConstraintSet<T> {
    /// Values.
    pub values: Vec<T>,
    /// Lower bounds (`-inf` if none).
    pub lower: Vec<f64>,
    /// Upper bounds (`+inf` if none).
    pub upper: Vec<f64>,
    /// Row labels.
    pub labels: Vec<String>,
}

impl<T> Default for ConstraintSet<T> {
    fn default() -> Self {
        ConstraintSet {
            values: Vec::new(),
            lower: Vec::new(),
            upper: Vec::new(),
            labels: Vec::new(),
        }
    }
}

impl ConstraintSet<ocp_ad::Expr> {
    /// Adds every row to `ocp` as a path constraint named by its label (the sphere rows
    /// (5.10), (5.36e)-(5.36f), (5.41c)-(5.41e) of the planning problems).
    pub fn add_as_path(&self, ocp: &mut ocp_core::Ocp) {
        for (((e, lo), hi), label) in self
            .values
            .iter()
            .zip(&self.lower)
            .zip(&self.upper)
            .zip(&self.labels)
        {
            ocp.path(e, (*lo, *hi)).named(label);
        }
    }
}

impl<T> ConstraintSet<T> {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.values.len()
    }
    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
    /// Adds a row.
    pub fn push(&mut self, value: T, lower: f64, upper: f64, label: String) {
        self.values.push(value);
        self.lower.push(lower);
        self.upper.push(upper);
        self.labels.push(label);
    }
    /// Appends another set.
    pub fn extend(&mut self, o: ConstraintSet<T>) {
        self.values.extend(o.values);
        self.lower.extend(o.lower);
        self.upper.extend(o.upper);
        self.labels.extend(o.labels);
    }
}

impl ConstraintSet<f64> {
    /// Largest bound violation (0 if all rows hold).
    pub fn max_violation(&self) -> f64 {
        let mut v: f64 = 0.0;
        for ((x, lo), hi) in self.values.iter().zip(&self.lower).zip(&self.upper) {
            v = v.max(lo - x).max(x - hi);
        }
        v
    }
}

/// Smallest clearances (m): surface distance minus ε would be the margin left; these are the
/// plain surface distances (negative: penetration).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clearances {
    /// Smallest distance between a robot sphere and an obstacle sphere (`+inf` if none).
    pub obstacle: f64,
    /// Smallest distance between the spheres of a self-collision pair (`+inf` if none).
    pub self_collision: f64,
    /// Smallest distance from a robot sphere to a face of the workspace box (`+inf` if none).
    pub workspace: f64,
}

impl Clearances {
    /// The smallest of the three.
    pub fn min(&self) -> f64 {
        self.obstacle.min(self.self_collision).min(self.workspace)
    }
}

impl SphereModel {
    /// Checks indices and radii against a chain.
    pub fn validate(&self, chain: &Chain) -> Result<(), RoboticsError> {
        for s in &self.robot {
            if s.link >= chain.dof() {
                return Err(RoboticsError::data(
                    format!("sphere `{}` (link #{})", s.name, s.link),
                    "is on a link the chain does not have",
                ));
            }
            if s.radius.is_nan() || s.radius < 0.0 {
                return Err(RoboticsError::data(
                    format!("sphere `{}`", s.name),
                    "has a negative radius",
                ));
            }
        }
        for &(a, b) in &self.self_pairs {
            if a >= self.robot.len() || b >= self.robot.len() || a == b {
                return Err(RoboticsError::data(
                    format!("self-collision pair ({a}, {b})"),
                    "is not a pair of distinct robot spheres",
                ));
            }
        }
        if self.epsilon.is_nan() || self.epsilon < 0.0 {
            return Err(RoboticsError::setting(
                "sphere clearance epsilon",
                ">= 0",
                self.epsilon,
            ));
        }
        Ok(())
    }

    /// World centres of the robot spheres, given the link poses.
    pub fn centres<T: Scalar>(&self, poses: &[Transform<T>]) -> Vec<Vec3<T>> {
        self.robot
            .iter()
            .map(|s| poses[s.link].apply(&Vec3::from_f64(s.center)))
            .collect()
    }

    /// Obstacle avoidance (5.10), (5.36f), (5.41e):
    /// `‖c_j - c_k^obs‖² ≥ (r_j + r_k + ε)²` for every environment-checked robot sphere j and
    /// obstacle k.
    pub fn obstacle_constraints<T: Scalar>(&self, centres: &[Vec3<T>]) -> ConstraintSet<T> {
        let mut out = ConstraintSet::default();
        for (s, c) in self.robot.iter().zip(centres) {
            if !s.check_environment {
                continue;
            }
            for (k, o) in self.obstacles.iter().enumerate() {
                let d = c - &Vec3::from_f64(o.center);
                let r = s.radius + o.radius + self.epsilon;
                out.push(
                    d.norm_squared(),
                    r * r,
                    f64::INFINITY,
                    format!("{} vs obstacle {k}", s.name),
                );
            }
        }
        out
    }

    /// Workspace bounds (5.36e), (5.41c), whole spheres inside with margin:
    /// `lo + r_j + ε ≤ c_j ≤ hi - r_j - ε` on each bounded axis.
    pub fn workspace_constraints<T: Scalar>(&self, centres: &[Vec3<T>]) -> ConstraintSet<T> {
        let mut out = ConstraintSet::default();
        let Some(b) = &self.workspace else {
            return out;
        };
        for (s, c) in self.robot.iter().zip(centres) {
            if !s.check_environment {
                continue;
            }
            for axis in 0..3 {
                let (lo, hi) = (b.lower[axis], b.upper[axis]);
                if lo.is_finite() || hi.is_finite() {
                    let m = s.radius + self.epsilon;
                    out.push(
                        c[axis].clone(),
                        lo + m,
                        hi - m,
                        format!("{} in workspace {}", s.name, ["x", "y", "z"][axis]),
                    );
                }
            }
        }
        out
    }

    /// Self-collision avoidance (5.41d): `‖c_j - c_k‖² ≥ (r_j + r_k + ε)²` for each pair.
    pub fn self_collision_constraints<T: Scalar>(&self, centres: &[Vec3<T>]) -> ConstraintSet<T> {
        let mut out = ConstraintSet::default();
        for &(a, b) in &self.self_pairs {
            let d = &centres[a] - &centres[b];
            let r = self.robot[a].radius + self.robot[b].radius + self.epsilon;
            out.push(
                d.norm_squared(),
                r * r,
                f64::INFINITY,
                format!("{} vs {}", self.robot[a].name, self.robot[b].name),
            );
        }
        out
    }

    /// All sphere constraints at configuration `q`: obstacles, then workspace, then self.
    pub fn constraints<T: Scalar>(
        &self,
        chain: &Chain,
        q: &[T],
    ) -> Result<ConstraintSet<T>, RoboticsError> {
        self.validate(chain)?;
        let poses = link_poses(chain, q)?;
        let c = self.centres(&poses);
        let mut out = self.obstacle_constraints(&c);
        out.extend(self.workspace_constraints(&c));
        out.extend(self.self_collision_constraints(&c));
        Ok(out)
    }

    /// Smallest surface distances at configuration `q` (for verification and reports).
    pub fn clearances(&self, chain: &Chain, q: &[f64]) -> Result<Clearances, RoboticsError> {
        self.validate(chain)?;
        let poses = link_poses(chain, q)?;
        let centres: Vec<[f64; 3]> = self
            .centres(&poses)
            .into_iter()
            .map(|c| [c.x, c.y, c.z])
            .collect();
        let dist = |a: &[f64; 3], b: &[f64; 3]| {
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
        };
        let mut cl = Clearances {
            obstacle: f64::INFINITY,
            self_collision: f64::INFINITY,
            workspace: f64::INFINITY,
        };
        for (s, c) in self.robot.iter().zip(&centres) {
            if !s.check_environment {
                continue;
            }
            for o in &self.obstacles {
                cl.obstacle = cl.obstacle.min(dist(c, &o.center) - s.radius - o.radius);
            }
            if let Some(b) = &self.workspace {
                for axis in 0..3 {
                    cl.workspace = cl
                        .workspace
                        .min(c[axis] - s.radius - b.lower[axis])
                        .min(b.upper[axis] - s.radius - c[axis]);
                }
            }
        }
        for &(a, b) in &self.self_pairs {
            let d = dist(&centres[a], &centres[b]) - self.robot[a].radius - self.robot[b].radius;
            cl.self_collision = cl.self_collision.min(d);
        }
        Ok(cl)
    }
}
