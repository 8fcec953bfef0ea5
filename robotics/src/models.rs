//! The robots of the thesis examples, with the data documented in `robotics/models/README.md`:
//! the FANUC M-16iB/20-class 6-axis robot (from the shipped URDF and drive TOML, or from its
//! DH table) and the planar 3-joint wafer-handling robot, with their sphere models.
//!
//! The inertial, gear-ratio and rotor-inertia values of the 6-axis robot and the whole wafer
//! robot geometry are **estimates** (no official figures exist); the limits are the thesis's
//! Tables 5.1 and 5.2.

use std::f64::consts::FRAC_PI_3;

use crate::collision::{LinkSphere, Sphere, SphereModel, WorkspaceBox};
use crate::drives::Drives;
use crate::error::RoboticsError;
use crate::kinematics::link_poses;
use crate::model::{Chain, DhRow, Inertial, Joint, JointKind, JointLimits, Link, GRAVITY};
use crate::scalar::Scalar;
use crate::spatial::{Mat3, Transform, Vec3};

/// The shipped URDF of the M-16iB/20-class robot (with the 10 kg payload link).
pub const M16IB20_URDF: &str = include_str!("../models/m16ib20.urdf");
/// The shipped drive data (gear ratios, rotor inertias, Table 5.2 limits).
pub const M16IB20_DRIVES: &str = include_str!("../models/m16ib20_drives.toml");

/// The M-16iB/20-class robot from the shipped URDF, chain `base_link` to `tool0`, with the
/// 10 kg payload of Chapter 5 lumped into link 6. Frames: `flange`, `tool0`, `payload`, and
/// every URDF link name.
pub fn m16ib20() -> Result<Chain, RoboticsError> {
    Chain::from_urdf_str(M16IB20_URDF, "tool0")
}

/// The same robot without the payload.
pub fn m16ib20_without_payload() -> Result<Chain, RoboticsError> {
    let mut robot = urdf_rs::read_from_string(M16IB20_URDF)?;
    robot.links.retain(|l| l.name != "payload");
    robot.joints.retain(|j| j.child.link != "payload");
    Chain::from_urdf(&robot, "tool0")
}

/// The shipped drive data of the M-16iB/20-class robot.
pub fn m16ib20_drives() -> Result<Drives, RoboticsError> {
    Drives::from_toml_str(M16IB20_DRIVES)
}

/// The rotation from DH frame 6 (ROS `tool0`) to the flange frame:
/// `flange = T06 · [[0,0,1],[0,-1,0],[1,0,0]]`.
pub const TOOL0_TO_FLANGE: [[f64; 3]; 3] = [[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]];

/// The M-16iB/20-class robot from its standard DH table (`models/README.md`):
/// `θ_i = s_i q_i + offset_i`, s = (1, 1, -1, -1, -1, -1), a = (0.150, 0.770, 0.100, 0, 0, 0),
/// α = (-90, 0, -90, 90, -90, 0) deg, d = (0.525, 0, 0, 0.740, 0, 0.100),
/// offset = (0, -90, 0, 0, 0, 0) deg, with the same joint angles as the URDF. The link
/// inertials are the URDF model's, re-expressed in the DH link frames (each DH frame is fixed
/// to the same body as the URDF link frame), so the two models have the same dynamics.
/// Frames: `dh_0` .. `dh_6`, `dh_tip` (= `tool0`) and `flange`.
pub fn m16ib20_dh() -> Result<Chain, RoboticsError> {
    let deg = std::f64::consts::PI / 180.0;
    let a = [0.150, 0.770, 0.100, 0.0, 0.0, 0.0];
    let alpha = [-90.0, 0.0, -90.0, 90.0, -90.0, 0.0];
    let d = [0.525, 0.0, 0.0, 0.740, 0.0, 0.100];
    let offset = [0.0, -90.0, 0.0, 0.0, 0.0, 0.0];
    let sign = [1.0, 1.0, -1.0, -1.0, -1.0, -1.0];
    let urdf = m16ib20()?;
    let rows: Vec<DhRow> = (0..6)
        .map(|i| DhRow {
            kind: JointKind::Revolute,
            a: a[i],
            alpha: alpha[i] * deg,
            d: d[i],
            theta: offset[i] * deg,
            sign: sign[i],
            inertial: Inertial::zero(),
            limits: urdf.joints[i].limits,
        })
        .collect();
    let mut dh = Chain::from_dh("fanuc_m16ib20_dh", &rows)?;
    // Each DH link frame and the URDF link frame are fixed to the same body, so the relative
    // pose found at q = 0 holds at every q; carry the inertials over through it.
    let zero = vec![0.0; 6];
    let pu = link_poses(&urdf, &zero)?;
    let pd = link_poses(&dh, &zero)?;
    for i in 0..6 {
        let rel = pd[i].inverse().compose(&pu[i]);
        dh.links[i].inertial = urdf.links[i].inertial.transformed(&rel);
        dh.joints[i].name = urdf.joints[i].name.clone();
    }
    let tip = dh.frame("dh_tip")?.transform.clone();
    let flange = tip.compose(&Transform {
        rot: Mat3 { m: TOOL0_TO_FLANGE },
        pos: Vec3::zero(),
    });
    dh.add_frame("flange", 5, flange);
    Ok(dh)
}

fn sphere(name: &str, link: usize, center: [f64; 3], radius: f64, env: bool) -> LinkSphere {
    LinkSphere {
        name: name.to_string(),
        link,
        center,
        radius,
        check_environment: env,
    }
}

/// The sphere model of the 6-axis robot for Chapter 5 (`models/README.md`, URDF link frames), in
/// the scenario of the Chapter 5 example: one obstacle of radius 0.25 m at (1.15, 0, 0.35),
/// workspace x ∈ [-1, 2], y ∈ [-1.5, 1.5], z ∈ [0.10, 2.50] m, ε = 0.01 m.
/// Self-collision pairs: the link 6, link 5 and link 4 spheres against the link 1 sphere and
/// the first link 2 sphere.
pub fn m16ib20_spheres() -> SphereModel {
    let robot = vec![
        sphere("link1", 0, [0.05, 0.0, -0.10], 0.22, false),
        sphere("link2a", 1, [0.0, 0.0, 0.154], 0.13, true),
        sphere("link2b", 1, [0.0, 0.0, 0.385], 0.13, true),
        sphere("link2c", 1, [0.0, 0.0, 0.6545], 0.13, true),
        sphere("link3", 2, [0.0, 0.0, 0.10], 0.15, true),
        sphere("link4a", 3, [0.259, 0.0, 0.0], 0.11, true),
        sphere("link4b", 3, [0.518, 0.0, 0.0], 0.11, true),
        sphere("link5", 4, [0.0, 0.0, 0.0], 0.09, true),
        sphere("payload", 5, [0.10, 0.0, 0.0], 0.11, true),
    ];
    let mut self_pairs = Vec::new();
    for a in [8, 7, 5, 6] {
        for b in [0, 1] {
            self_pairs.push((a, b));
        }
    }
    SphereModel {
        robot,
        obstacles: vec![Sphere {
            center: [1.15, 0.0, 0.35],
            radius: 0.25,
        }],
        workspace: Some(WorkspaceBox {
            lower: [-1.0, -1.5, 0.10],
            upper: [2.0, 1.5, 2.50],
        }),
        self_pairs,
        epsilon: 0.01,
    }
}

/// Link lengths of the wafer robot: shoulder–elbow, elbow–wrist, wrist–wafer centre (m).
pub const WAFER_LINKS: [f64; 3] = [0.30, 0.30, 0.20];
/// Wafer radius (m): a 300 mm wafer.
pub const WAFER_RADIUS: f64 = 0.15;

/// Kinematic limits of the wafer robot, Table 5.1.
#[derive(Clone, Debug, PartialEq)]
pub struct WaferLimits {
    /// Joint speed (rad/s).
    pub velocity: [f64; 3],
    /// Joint acceleration (rad/s²).
    pub acceleration: [f64; 3],
    /// Joint jerk (rad/s³).
    pub jerk: [f64; 3],
    /// Wafer-centre acceleration in x and in y (m/s²): 100 mg.
    pub wafer_acceleration: f64,
}

/// Table 5.1.
pub const WAFER_LIMITS: WaferLimits = WaferLimits {
    velocity: [4.2, 8.4, 6.3],
    acceleration: [8.4, 16.8, 12.6],
    jerk: [10.0, 10.0, 10.0],
    wafer_acceleration: 0.981,
};

/// Loading port on the lower wall: wafer centre (0, -0.25), heading -90°, arm folded.
pub const WAFER_PORT_LOWER: [f64; 3] = [-3.0582, 2.9747, -1.4874];
/// Right port: wafer centre (0.50, 0), heading 0° (test case 1's target):
/// (-π/3, 2π/3, -π/3), printed as (-1.0472, 2.0944, -1.0472) in `models/README.md`.
pub const WAFER_PORT_RIGHT: [f64; 3] = [-FRAC_PI_3, 2.0 * FRAC_PI_3, -FRAC_PI_3];
/// Left port: wafer centre (-0.50, 0), heading 180° (test case 2's target):
/// (-4π/3, 2π/3, -π/3), printed as (-4.1888, 2.0944, -1.0472).
pub const WAFER_PORT_LEFT: [f64; 3] = [-4.0 * FRAC_PI_3, 2.0 * FRAC_PI_3, -FRAC_PI_3];

/// The planar wafer-handling robot: three revolute joints about z at the base, elbow and wrist;
/// frame `wafer` at the wafer centre on link 3. Massless (the thesis plans it kinematically).
pub fn wafer_robot() -> Chain {
    let joint = |i: usize, x: f64| Joint {
        name: format!("joint_{}", i + 1),
        kind: JointKind::Revolute,
        origin: Transform::translation([x, 0.0, 0.0]),
        axis: [0.0, 0.0, 1.0],
        limits: JointLimits {
            velocity: WAFER_LIMITS.velocity[i],
            ..JointLimits::default()
        },
    };
    let mut chain = Chain {
        name: "wafer_robot".to_string(),
        base_name: "base".to_string(),
        base: Transform::identity(),
        joints: vec![
            joint(0, 0.0),
            joint(1, WAFER_LINKS[0]),
            joint(2, WAFER_LINKS[1]),
        ],
        links: (1..=3)
            .map(|i| Link {
                name: format!("link_{i}"),
                inertial: Inertial::zero(),
            })
            .collect(),
        frames: Vec::new(),
        gravity: GRAVITY,
    };
    chain.add_frame(
        "wafer",
        2,
        Transform::translation([WAFER_LINKS[2], 0.0, 0.0]),
    );
    chain
}

/// Wafer-centre position (x, y, 0) at `q`.
pub fn wafer_centre<T: Scalar>(q: &[T]) -> Result<Vec3<T>, RoboticsError> {
    crate::kinematics::point_position(&wafer_robot(), q, 2, [WAFER_LINKS[2], 0.0, 0.0])
}

/// Wafer-centre acceleration (5.36d), `J q̈ + J̇ q̇` of the wafer centre.
pub fn wafer_acceleration<T: Scalar>(
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> Result<Vec3<T>, RoboticsError> {
    crate::kinematics::point_acceleration(&wafer_robot(), q, qd, qdd, 2, [WAFER_LINKS[2], 0.0, 0.0])
}

/// The wafer robot's sphere model: link 1 at 0.075 and 0.225 m (r 0.08), link 2 at 0.075 and
/// 0.225 m (r 0.07), the blade at 0, 0.06, 0.12 m from the wrist (r 0.05), the wafer at 0.20 m
/// (r 0.15); corner spheres of radius 0.30 at (±0.70, ±0.45); workspace x ∈ [-0.70, 0.70],
/// y ∈ [-0.45, 0.45]; no self-collision pairs; ε = 0.005 m.
pub fn wafer_spheres() -> SphereModel {
    let robot = vec![
        sphere("link1a", 0, [0.075, 0.0, 0.0], 0.08, true),
        sphere("link1b", 0, [0.225, 0.0, 0.0], 0.08, true),
        sphere("link2a", 1, [0.075, 0.0, 0.0], 0.07, true),
        sphere("link2b", 1, [0.225, 0.0, 0.0], 0.07, true),
        sphere("blade0", 2, [0.0, 0.0, 0.0], 0.05, true),
        sphere("blade1", 2, [0.06, 0.0, 0.0], 0.05, true),
        sphere("blade2", 2, [0.12, 0.0, 0.0], 0.05, true),
        sphere("wafer", 2, [WAFER_LINKS[2], 0.0, 0.0], WAFER_RADIUS, true),
    ];
    let obstacles = [(0.70, 0.45), (0.70, -0.45), (-0.70, 0.45), (-0.70, -0.45)]
        .into_iter()
        .map(|(x, y)| Sphere {
            center: [x, y, 0.0],
            radius: 0.30,
        })
        .collect();
    SphereModel {
        robot,
        obstacles,
        workspace: Some(WorkspaceBox {
            lower: [-0.70, -0.45, f64::NEG_INFINITY],
            upper: [0.70, 0.45, f64::INFINITY],
        }),
        self_pairs: Vec::new(),
        epsilon: 0.005,
    }
}
