//! Checks of URDF data before a chain is built from it: nesting depth of the text, names,
//! numbers (origins, masses, inertias, limits) and the link tree.
//!
//! Every check names the element (link or joint) and says what is wrong and what is expected,
//! so a misspelt link or a NaN mass is an error instead of a shorter chain or NaN dynamics.

use std::collections::{HashMap, HashSet};

use crate::error::RoboticsError;

/// Deepest element nesting accepted in URDF text. A URDF needs about six levels
/// (`robot > link > visual > geometry > mesh`); the XML parser under `urdf-rs` recurses over
/// the element tree, so deeper text is refused before it is parsed.
pub const MAX_URDF_DEPTH: usize = 64;

/// What is wrong with one element of a URDF.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum UrdfProblem {
    /// The text nests elements deeper than [`MAX_URDF_DEPTH`].
    #[error("elements nest {depth} deep at line {line}, more than the {limit} allowed; a URDF needs about 6 levels")]
    TooDeep {
        /// The depth reached.
        depth: usize,
        /// The line where it was reached.
        line: usize,
        /// The limit.
        limit: usize,
    },
    /// A second link or joint with the same name.
    #[error("the name is used twice; give every link and every joint its own name")]
    DuplicateName,
    /// A joint names a parent or child link that the robot does not have.
    #[error("{role} link `{link}` is not a link of the robot; check its spelling")]
    UnknownLink {
        /// `parent` or `child`.
        role: &'static str,
        /// The link name given.
        link: String,
    },
    /// A link that is not connected to the root link through joints.
    #[error("is not connected to the root link `{root}` (a misspelt joint parent, a cycle, or a second tree)")]
    NotConnected {
        /// The root link.
        root: String,
    },
    /// Every link has a parent joint: the joints form a cycle.
    #[error("every link has a parent joint, so there is no root; the joints form a cycle")]
    NoRoot,
    /// A number that must be finite is NaN or infinite.
    #[error("{what} is {value}; give a finite number")]
    NotFinite {
        /// Which number (e.g. `origin xyz`).
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A negative or NaN mass.
    #[error("mass is {0}; give a mass >= 0 kg")]
    BadMass(f64),
    /// An inertia tensor with a negative principal moment.
    #[error("inertia is not positive semi-definite (principal moments {moments:?} kg m²); check the signs of ixx..izz and the size of the products ixy, ixz, iyz")]
    InertiaNotPsd {
        /// Principal moments, ascending.
        moments: [f64; 3],
    },
    /// Principal moments that no rigid body has (`I1 + I2 < I3`).
    #[error("principal moments {moments:?} kg m² break the triangle inequality (the two smaller must sum to at least the largest); no rigid body has them")]
    InertiaTriangle {
        /// Principal moments, ascending.
        moments: [f64; 3],
    },
    /// A position limit that is NaN, or lower above upper.
    #[error("limit lower = {lower} is above upper = {upper}; swap them or fix the values")]
    ReversedLimits {
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A negative or NaN velocity or effort limit.
    #[error("{what} limit is {value}; give a limit >= 0 (omit it for none)")]
    NegativeLimit {
        /// `velocity` or `effort`.
        what: &'static str,
        /// Its value.
        value: f64,
    },
}

/// A URDF that loads but has something the user should know about.
#[derive(Clone, Debug, PartialEq)]
pub enum UrdfWarning {
    /// A link hanging from the tip through a moving joint: not on the chain, its mass left out.
    OffChain {
        /// The link.
        link: String,
        /// The moving joint past the tip that it hangs from.
        joint: String,
    },
}

impl std::fmt::Display for UrdfWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            UrdfWarning::OffChain { link, joint } => write!(
                f,
                "link `{link}` is not on the chain to the tip (it hangs from moving joint `{joint}` past the tip); its mass is left out"
            ),
        }
    }
}

fn invalid(item: String, problem: UrdfProblem) -> RoboticsError {
    RoboticsError::InvalidUrdf { item, problem }
}

/// Refuses text whose elements nest deeper than [`MAX_URDF_DEPTH`], without recursion.
pub fn check_depth(xml: &str) -> Result<(), RoboticsError> {
    let b = xml.as_bytes();
    let (mut i, mut depth, mut line) = (0usize, 0usize, 1usize);
    while i < b.len() {
        match b[i] {
            b'\n' => line += 1,
            b'<' if b[i..].starts_with(b"<!--") => {
                let end = xml[i..].find("-->").map_or(b.len(), |k| i + k + 3);
                line += b[i..end].iter().filter(|&&c| c == b'\n').count();
                i = end;
                continue;
            }
            b'<' if matches!(b.get(i + 1), Some(b'?' | b'!')) => {}
            b'<' if b.get(i + 1) == Some(&b'/') => depth = depth.saturating_sub(1),
            b'<' => {
                // An opening tag: find its end outside quoted attribute values.
                let mut j = i + 1;
                let mut quote = None;
                while j < b.len() {
                    match (b[j], quote) {
                        (b'\n', _) => line += 1,
                        (q @ (b'"' | b'\''), None) => quote = Some(q),
                        (q, Some(open)) if q == open => quote = None,
                        (b'>', None) => break,
                        _ => {}
                    }
                    j += 1;
                }
                if b.get(j.wrapping_sub(1)) != Some(&b'/') {
                    depth += 1;
                    if depth > MAX_URDF_DEPTH {
                        return Err(invalid(
                            "text".to_string(),
                            UrdfProblem::TooDeep {
                                depth,
                                line,
                                limit: MAX_URDF_DEPTH,
                            },
                        ));
                    }
                }
                i = j + 1;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    Ok(())
}

fn finite(item: &str, what: &'static str, v: &[f64]) -> Result<(), RoboticsError> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(&value) => Err(invalid(
            item.to_string(),
            UrdfProblem::NotFinite { what, value },
        )),
        None => Ok(()),
    }
}

/// Eigenvalues of a symmetric 3x3 matrix, ascending (closed form).
fn sym_eigenvalues(a: [[f64; 3]; 3]) -> [f64; 3] {
    let p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    let q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
    let mut e = if p1 == 0.0 {
        [a[0][0], a[1][1], a[2][2]]
    } else {
        let p2 = (a[0][0] - q).powi(2) + (a[1][1] - q).powi(2) + (a[2][2] - q).powi(2) + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        let mut b = a;
        for (k, row) in b.iter_mut().enumerate() {
            for v in row.iter_mut() {
                *v /= p;
            }
            row[k] -= q / p;
        }
        let det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1])
            - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
            + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
        let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
        let hi = q + 2.0 * p * phi.cos();
        let lo = q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
        [lo, 3.0 * q - hi - lo, hi]
    };
    e.sort_by(f64::total_cmp);
    e
}

fn check_link(l: &urdf_rs::Link) -> Result<(), RoboticsError> {
    let item = format!("link `{}`", l.name);
    let inl = &l.inertial;
    finite(&item, "inertial origin xyz", &inl.origin.xyz.0)?;
    finite(&item, "inertial origin rpy", &inl.origin.rpy.0)?;
    let m = inl.mass.value;
    if m.is_nan() || m < 0.0 {
        return Err(invalid(item, UrdfProblem::BadMass(m)));
    }
    finite(&item, "mass", &[m])?;
    let i = &inl.inertia;
    finite(
        &item,
        "inertia",
        &[i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz],
    )?;
    let moments = sym_eigenvalues([
        [i.ixx, i.ixy, i.ixz],
        [i.ixy, i.iyy, i.iyz],
        [i.ixz, i.iyz, i.izz],
    ]);
    // Relative tolerance for the rounding of the decimals in the file.
    let tol = 1e-6 * moments.iter().map(|v| v.abs()).sum::<f64>();
    if moments[0] < -tol {
        return Err(invalid(item, UrdfProblem::InertiaNotPsd { moments }));
    }
    if moments[0] + moments[1] < moments[2] - tol {
        return Err(invalid(item, UrdfProblem::InertiaTriangle { moments }));
    }
    Ok(())
}

fn check_joint(j: &urdf_rs::Joint) -> Result<(), RoboticsError> {
    let item = format!("joint `{}`", j.name);
    finite(&item, "origin xyz", &j.origin.xyz.0)?;
    finite(&item, "origin rpy", &j.origin.rpy.0)?;
    finite(&item, "axis", &j.axis.xyz.0)?;
    let l = &j.limit;
    let limited = matches!(
        j.joint_type,
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic
    );
    if limited && (l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper) {
        return Err(invalid(
            item,
            UrdfProblem::ReversedLimits {
                lower: l.lower,
                upper: l.upper,
            },
        ));
    }
    for (what, value) in [("velocity", l.velocity), ("effort", l.effort)] {
        if value.is_nan() || value < 0.0 {
            return Err(invalid(item, UrdfProblem::NegativeLimit { what, value }));
        }
    }
    Ok(())
}

/// Checks names, numbers and the tree of a parsed URDF; returns its root link.
pub fn check_robot(robot: &urdf_rs::Robot) -> Result<&str, RoboticsError> {
    let mut links = HashSet::new();
    for l in &robot.links {
        if !links.insert(l.name.as_str()) {
            return Err(invalid(
                format!("link `{}`", l.name),
                UrdfProblem::DuplicateName,
            ));
        }
        check_link(l)?;
    }
    let mut joints = HashSet::new();
    let mut children: HashMap<&str, Vec<&str>> = HashMap::new();
    let mut has_parent = HashSet::new();
    for j in &robot.joints {
        let item = || format!("joint `{}`", j.name);
        if !joints.insert(j.name.as_str()) {
            return Err(invalid(item(), UrdfProblem::DuplicateName));
        }
        for (role, link) in [("parent", &j.parent.link), ("child", &j.child.link)] {
            if !links.contains(link.as_str()) {
                return Err(invalid(
                    item(),
                    UrdfProblem::UnknownLink {
                        role,
                        link: link.clone(),
                    },
                ));
            }
        }
        check_joint(j)?;
        children
            .entry(j.parent.link.as_str())
            .or_default()
            .push(j.child.link.as_str());
        has_parent.insert(j.child.link.as_str());
    }
    let Some(root) = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .find(|n| !has_parent.contains(n))
    else {
        let item = robot
            .links
            .first()
            .map_or("robot".to_string(), |l| format!("link `{}`", l.name));
        return Err(invalid(item, UrdfProblem::NoRoot));
    };
    // Every link must be reachable from the root (walked without recursion).
    let mut seen = HashSet::from([root]);
    let mut stack = vec![root];
    while let Some(n) = stack.pop() {
        for &c in children.get(n).into_iter().flatten() {
            if seen.insert(c) {
                stack.push(c);
            }
        }
    }
    if let Some(l) = robot.links.iter().find(|l| !seen.contains(l.name.as_str())) {
        return Err(invalid(
            format!("link `{}`", l.name),
            UrdfProblem::NotConnected {
                root: root.to_string(),
            },
        ));
    }
    Ok(root)
}

#[cfg(test)]
mod tests {
    use super::sym_eigenvalues;

    #[test]
    fn eigenvalues_of_a_rotated_diagonal_tensor() {
        let (c, s) = (0.6f64, 0.8f64);
        // R diag(1, 2, 3) Rᵀ with R a rotation about z.
        let a = [
            [c * c + 2.0 * s * s, c * s - 2.0 * s * c, 0.0],
            [c * s - 2.0 * s * c, s * s + 2.0 * c * c, 0.0],
            [0.0, 0.0, 3.0],
        ];
        let e = sym_eigenvalues(a);
        for (got, want) in e.iter().zip([1.0, 2.0, 3.0]) {
            assert!((got - want).abs() < 1e-12, "{e:?}");
        }
    }
}
