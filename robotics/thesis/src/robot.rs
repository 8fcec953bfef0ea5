//! `thesis robot FILE.urdf`: loads and checks a URDF and describes the serial chain it gives
//! (joints, axes, limits, link masses, total mass), the quickest check of a model before
//! planning with it.

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use robotics::model::{Chain, JointKind};
use serde::Serialize;

use crate::error::{Result, ThesisError};

/// One moving joint of the inspected chain and the link it moves.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointRow {
    /// Joint name.
    pub name: String,
    /// `revolute` or `prismatic`.
    pub kind: &'static str,
    /// Unit axis in the joint frame.
    pub axis: [f64; 3],
    /// Lower position limit (rad or m); `null` in JSON if none.
    pub lower: Option<f64>,
    /// Upper position limit; `null` if none.
    pub upper: Option<f64>,
    /// Speed limit (rad/s or m/s); `null` if none.
    pub velocity: Option<f64>,
    /// Effort limit (N m or N); `null` if none.
    pub effort: Option<f64>,
    /// The link it moves.
    pub link: String,
    /// That link's mass with everything fixed to it lumped in (kg).
    pub mass_kg: f64,
}

/// What `thesis robot` prints (and writes with `--json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobotSummary {
    /// The URDF file.
    pub file: PathBuf,
    /// Robot name.
    pub name: String,
    /// Root link.
    pub base: String,
    /// Tip link of the chain.
    pub tip: String,
    /// Moving joints, base to tip.
    pub joints: Vec<JointRow>,
    /// Sum of the moving links' masses (the base is not moved, so not counted) (kg).
    pub total_mass_kg: f64,
    /// Warnings of the loader (links left off the chain).
    pub warnings: Vec<String>,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The default tip: the leaf link with the most moving joints above it, then the most fixed
/// ones, then the first in the file. `None` if the text does not parse (the loader then says
/// why).
fn default_tip(xml: &str) -> Option<String> {
    let robot = urdf_robot(xml)?;
    let parent: HashMap<&str, &urdf_rs::Joint> = robot
        .joints
        .iter()
        .map(|j| (j.child.link.as_str(), j))
        .collect();
    let parents: HashSet<&str> = robot
        .joints
        .iter()
        .map(|j| j.parent.link.as_str())
        .collect();
    let mut best: Option<(usize, usize, &str)> = None;
    for l in robot
        .links
        .iter()
        .filter(|l| !parents.contains(l.name.as_str()))
    {
        let (mut moving, mut fixed, mut cur) = (0, 0, l.name.as_str());
        while let Some(j) = parent.get(cur) {
            if j.joint_type == urdf_rs::JointType::Fixed {
                fixed += 1;
            } else {
                moving += 1;
            }
            cur = j.parent.link.as_str();
            if moving + fixed > robot.joints.len() {
                break;
            }
        }
        if best.is_none_or(|(m, f, _)| (moving, fixed) > (m, f)) {
            best = Some((moving, fixed, l.name.as_str()));
        }
    }
    best.map(|(_, _, n)| n.to_string())
}

fn urdf_robot(xml: &str) -> Option<urdf_rs::Robot> {
    robotics::urdf_check::check_depth(xml).ok()?;
    urdf_rs::read_from_string(xml).ok()
}

/// Loads and checks the URDF at `path` and describes its chain to `tip` (default: see
/// `default_tip`). An unreadable or invalid file is [`ThesisError::InvalidRobot`] or
/// [`ThesisError::Read`].
pub fn inspect_robot(path: &Path, tip: Option<&str>) -> Result<RobotSummary> {
    let xml = std::fs::read_to_string(path).map_err(|source| ThesisError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let tip = match tip {
        Some(t) => t.to_string(),
        None => default_tip(&xml).unwrap_or_default(),
    };
    let (chain, warnings): (Chain, _) =
        Chain::from_urdf_str_checked(&xml, &tip).map_err(|source| ThesisError::InvalidRobot {
            path: path.to_path_buf(),
            source,
        })?;
    let joints: Vec<JointRow> = chain
        .joints
        .iter()
        .zip(&chain.links)
        .map(|(j, l)| JointRow {
            name: j.name.clone(),
            kind: match j.kind {
                JointKind::Revolute => "revolute",
                JointKind::Prismatic => "prismatic",
            },
            axis: j.axis,
            lower: finite(j.limits.lower),
            upper: finite(j.limits.upper),
            velocity: finite(j.limits.velocity),
            effort: finite(j.limits.effort),
            link: l.name.clone(),
            mass_kg: l.inertial.mass,
        })
        .collect();
    Ok(RobotSummary {
        file: path.to_path_buf(),
        name: chain.name.clone(),
        base: chain.base_name.clone(),
        tip,
        total_mass_kg: joints.iter().map(|j| j.mass_kg).sum(),
        joints,
        warnings: warnings.iter().map(|w| w.to_string()).collect(),
    })
}

fn num(v: Option<f64>) -> String {
    v.map_or("-".to_string(), |x| format!("{x:.4}"))
}

/// The chain as a text table (warnings not included: the app prints them to stderr).
pub fn robot_text(s: &RobotSummary) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "robot `{}`: {} moving joints from `{}` to `{}`",
        s.name,
        s.joints.len(),
        s.base,
        s.tip
    );
    let _ = writeln!(
        t,
        "{:>2}  {:<16} {:<9} {:<22} {:>9} {:>9} {:>9} {:>9}  {:<16} {:>9}",
        "#", "joint", "type", "axis", "lower", "upper", "velocity", "effort", "link", "mass (kg)"
    );
    for (i, j) in s.joints.iter().enumerate() {
        let axis = format!("[{:.3}, {:.3}, {:.3}]", j.axis[0], j.axis[1], j.axis[2]);
        let _ = writeln!(
            t,
            "{:>2}  {:<16} {:<9} {:<22} {:>9} {:>9} {:>9} {:>9}  {:<16} {:>9.4}",
            i + 1,
            j.name,
            j.kind,
            axis,
            num(j.lower),
            num(j.upper),
            num(j.velocity),
            num(j.effort),
            j.link,
            j.mass_kg
        );
    }
    let _ = writeln!(
        t,
        "total mass of the moving links: {:.4} kg (fixed links lumped into the link they hang from)",
        s.total_mass_kg
    );
    t
}
