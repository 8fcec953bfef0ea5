//! Serial chains from URDF text (parsed with the `urdf-rs` crate).
//!
//! The chain runs from the URDF's root link to a chosen tip link. Links attached by fixed
//! joints (flange, tool frames, payloads) are lumped into the moving link they hang from, and
//! each becomes a named [`Frame`]. A moving joint that branches off the chain is an error:
//! silently dropping its mass would give wrong dynamics; past the tip, moving subtrees are
//! left out with a warning. The data is checked first (see [`crate::urdf_check`]).

use std::collections::HashMap;

use crate::error::RoboticsError;
use crate::model::{Chain, Frame, Inertial, Joint, JointKind, JointLimits, Link, GRAVITY};
use crate::spatial::Transform;
use crate::urdf_check::{check_depth, check_robot, UrdfWarning};

fn pose(p: &urdf_rs::Pose) -> Transform<f64> {
    Transform::from_xyz_rpy(p.xyz.0, p.rpy.0)
}

fn inertial(l: &urdf_rs::Link) -> Inertial {
    let i = &l.inertial.inertia;
    let local = Inertial {
        mass: l.inertial.mass.value,
        com: [0.0; 3],
        inertia: [
            [i.ixx, i.ixy, i.ixz],
            [i.ixy, i.iyy, i.iyz],
            [i.ixz, i.iyz, i.izz],
        ],
    };
    local.transformed(&pose(&l.inertial.origin))
}

fn finite_or(v: f64, default: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        default
    }
}

struct Builder<'a> {
    children: HashMap<&'a str, Vec<&'a urdf_rs::Joint>>,
    links: HashMap<&'a str, &'a urdf_rs::Link>,
    chain: Chain,
    warnings: Vec<UrdfWarning>,
}

impl<'a> Builder<'a> {
    /// Lumps the link `name` (pose `acc` in moving link `at`) and its fixed subtree, skipping
    /// `on_path` (the next link of the chain, handled by the caller). Below the tip
    /// (`on_path` is `None` and `tip` set) a moving joint's subtree is left out with a warning;
    /// elsewhere a moving side branch is an error. Walks with an explicit stack (pre-order, as
    /// a recursion would), so a long fixed subtree cannot overflow the call stack.
    fn lump(
        &mut self,
        name: &'a str,
        at: Option<usize>,
        acc: &Transform<f64>,
        on_path: Option<&str>,
        tip: bool,
    ) -> Result<(), RoboticsError> {
        let mut stack: Vec<(&'a str, Transform<f64>)> = vec![(name, acc.clone())];
        while let Some((name, acc)) = stack.pop() {
            let link = self.links.get(name).copied();
            if let (Some(i), Some(l)) = (at, link) {
                let body = inertial(l).transformed(&acc);
                self.chain.links[i].inertial = self.chain.links[i].inertial.combined(&body);
            }
            self.chain.frames.push(Frame {
                name: name.to_string(),
                link: at,
                transform: acc.clone(),
            });
            let kids: Vec<&'a urdf_rs::Joint> =
                self.children.get(name).cloned().unwrap_or_default();
            let mut next = Vec::new();
            for j in kids {
                if Some(j.child.link.as_str()) == on_path {
                    continue;
                }
                if j.joint_type != urdf_rs::JointType::Fixed {
                    if tip {
                        self.drop_subtree(j);
                        continue;
                    }
                    return Err(RoboticsError::data(
                        format!("moving joint `{}` (at link `{name}`)", j.name),
                        "branches off the serial chain",
                    ));
                }
                next.push((j.child.link.as_str(), acc.compose(&pose(&j.origin))));
            }
            stack.extend(next.into_iter().rev());
        }
        Ok(())
    }

    /// Records a warning for every link below the moving joint `j` (past the tip).
    fn drop_subtree(&mut self, j: &'a urdf_rs::Joint) {
        let mut stack = vec![j.child.link.as_str()];
        while let Some(n) = stack.pop() {
            self.warnings.push(UrdfWarning::OffChain {
                link: n.to_string(),
                joint: j.name.clone(),
            });
            for k in self.children.get(n).into_iter().flatten().rev() {
                stack.push(k.child.link.as_str());
            }
        }
    }
}

impl Chain {
    /// A serial chain from URDF text, from the root link to the link `tip`; the warnings of
    /// [`Chain::from_urdf_str_checked`] are dropped.
    pub fn from_urdf_str(xml: &str, tip: &str) -> Result<Chain, RoboticsError> {
        Ok(Self::from_urdf_str_checked(xml, tip)?.0)
    }

    /// A serial chain from URDF text, from the root link to the link `tip`, with the warnings
    /// about the model (links left off the chain). Text nested deeper than
    /// [`MAX_URDF_DEPTH`](crate::urdf_check::MAX_URDF_DEPTH) is refused before parsing; the data
    /// is checked as [`Chain::from_urdf_checked`] does.
    pub fn from_urdf_str_checked(
        xml: &str,
        tip: &str,
    ) -> Result<(Chain, Vec<UrdfWarning>), RoboticsError> {
        check_depth(xml)?;
        let robot = urdf_rs::read_from_string(xml)?;
        Self::from_urdf_checked(&robot, tip)
    }

    /// A serial chain from a parsed URDF, from the root link to the link `tip`; the warnings of
    /// [`Chain::from_urdf_checked`] are dropped.
    pub fn from_urdf(robot: &urdf_rs::Robot, tip: &str) -> Result<Chain, RoboticsError> {
        Ok(Self::from_urdf_checked(robot, tip)?.0)
    }

    /// A serial chain from a parsed URDF, from the root link to the link `tip`, with warnings.
    ///
    /// Errors ([`RoboticsError::InvalidUrdf`], naming the link or joint): duplicate names, a
    /// joint whose parent or child link does not exist, links not connected to the root,
    /// non-finite origins or axes, negative or NaN masses, inertias that are not positive
    /// semi-definite or break the triangle inequality, reversed or NaN position limits,
    /// negative or NaN velocity and effort limits. Warnings: links hanging from the tip through
    /// a moving joint, which are not on the chain (their mass is left out).
    pub fn from_urdf_checked(
        robot: &urdf_rs::Robot,
        tip: &str,
    ) -> Result<(Chain, Vec<UrdfWarning>), RoboticsError> {
        check_robot(robot)?;
        let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
        let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
        for j in &robot.joints {
            if parent_joint.insert(j.child.link.as_str(), j).is_some() {
                return Err(RoboticsError::data(
                    format!("link `{}`", j.child.link),
                    "has two parent joints",
                ));
            }
            children.entry(j.parent.link.as_str()).or_default().push(j);
        }
        let links: HashMap<&str, &urdf_rs::Link> =
            robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
        if !links.contains_key(tip) {
            return Err(RoboticsError::UnknownLink(tip.to_string()));
        }
        // Path from the tip up to the root.
        let mut path: Vec<&urdf_rs::Joint> = Vec::new();
        let mut cur = tip;
        while let Some(j) = parent_joint.get(cur) {
            if path.len() > robot.joints.len() {
                return Err(RoboticsError::data(
                    format!("joint `{}`", j.name),
                    "closes a cycle in the joint graph",
                ));
            }
            path.push(j);
            cur = j.parent.link.as_str();
        }
        path.reverse();
        let root = cur;
        let mut b = Builder {
            children,
            links,
            warnings: Vec::new(),
            chain: Chain {
                name: robot.name.clone(),
                base_name: root.to_string(),
                base: Transform::identity(),
                joints: Vec::new(),
                links: Vec::new(),
                frames: Vec::new(),
                gravity: GRAVITY,
            },
        };
        // Walk down: `at` is the current moving link, `acc` the pose of the current URDF link
        // in it.
        let mut at: Option<usize> = None;
        let mut acc = Transform::identity();
        let mut link_name = root;
        for j in &path {
            let next = Some(j.child.link.as_str());
            // Lump the current link's fixed side branches (not the next link on the path).
            b.lump(link_name, at, &acc, next, false)?;
            let origin = acc.compose(&pose(&j.origin));
            let kind = match j.joint_type {
                urdf_rs::JointType::Fixed => None,
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    Some(JointKind::Revolute)
                }
                urdf_rs::JointType::Prismatic => Some(JointKind::Prismatic),
                ref other => {
                    return Err(RoboticsError::UnsupportedJoint {
                        name: j.name.clone(),
                        kind: format!("{other:?}"),
                    })
                }
            };
            match kind {
                None => acc = origin,
                Some(kind) => {
                    let a = j.axis.xyz.0;
                    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
                    if n.is_nan() || n <= 0.0 {
                        return Err(RoboticsError::data(
                            format!("joint `{}`", j.name),
                            "has a zero axis",
                        ));
                    }
                    let continuous = j.joint_type == urdf_rs::JointType::Continuous;
                    let l = &j.limit;
                    let limits = JointLimits {
                        lower: if continuous {
                            f64::NEG_INFINITY
                        } else {
                            l.lower
                        },
                        upper: if continuous { f64::INFINITY } else { l.upper },
                        velocity: finite_or(l.velocity, f64::INFINITY),
                        effort: finite_or(l.effort, f64::INFINITY),
                    };
                    b.chain.joints.push(Joint {
                        name: j.name.clone(),
                        kind,
                        origin,
                        axis: [a[0] / n, a[1] / n, a[2] / n],
                        limits,
                    });
                    b.chain.links.push(Link {
                        name: j.child.link.clone(),
                        inertial: Inertial::zero(),
                    });
                    at = Some(b.chain.links.len() - 1);
                    acc = Transform::identity();
                }
            }
            link_name = j.child.link.as_str();
        }
        // The tip link and everything fixed below it.
        b.lump(link_name, at, &acc, None, true)?;
        Ok((b.chain, b.warnings))
    }
}
