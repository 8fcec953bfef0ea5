//! Model construction: URDF features beyond the shipped robot (rpy origins, prismatic and
//! continuous joints, fixed side branches lumped, moving branches rejected) and DH tables with
//! prismatic joints, signs and offsets.

use robotics::dynamics::{inverse_dynamics, mass_matrix};
use robotics::kinematics::{frame_pose, link_poses};
use robotics::model::{Chain, DhRow, Inertial, JointKind, JointLimits};
use robotics::spatial::Transform;

const ARM: &str = r#"<?xml version="1.0"?>
<robot name="test_arm">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0.1 0 0" rpy="0 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <link name="b"><inertial><origin xyz="0 0 0.2" rpy="0 0 0"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="camera"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.5"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="continuous">
    <origin xyz="0 0 0.5" rpy="0 0 1.5707963267948966"/>
    <parent link="base"/><child link="a"/><axis xyz="0 0 2"/>
  </joint>
  <joint name="j2" type="prismatic">
    <origin xyz="0.3 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.4" effort="100" velocity="0.5"/>
  </joint>
  <joint name="cam" type="fixed">
    <origin xyz="0 0.05 0" rpy="0 0 0"/>
    <parent link="a"/><child link="camera"/>
  </joint>
  <joint name="tipj" type="fixed">
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <parent link="b"/><child link="tip"/>
  </joint>
</robot>"#;

#[test]
fn urdf_with_rpy_prismatic_continuous_and_fixed_branches() {
    let chain = Chain::from_urdf_str(ARM, "tip").unwrap();
    assert_eq!(chain.dof(), 2);
    assert_eq!(chain.joints[0].kind, JointKind::Revolute);
    assert_eq!(chain.joints[0].axis, [0.0, 0.0, 1.0], "axis normalised");
    assert!(
        chain.joints[0].limits.lower.is_infinite(),
        "continuous: no limits"
    );
    assert_eq!(chain.joints[1].kind, JointKind::Prismatic);
    assert_eq!(chain.joints[1].limits.upper, 0.4);
    // The camera (fixed to link a) is lumped into link a: 2 + 0.5 kg.
    assert!((chain.links[0].inertial.mass - 2.5).abs() < 1e-12);
    let com = chain.links[0].inertial.com;
    assert!((com[0] - 0.08).abs() < 1e-12 && (com[1] - 0.01).abs() < 1e-12);
    // Tip pose by hand: base -> (0,0,0.5) yaw 90° + q1 about z -> (0.3,0,0) roll 90° -> slide d
    // along the new z -> (0, 0, 0.25).
    let (q1, d) = (0.4f64, 0.15);
    let tip = frame_pose(&chain, &[q1, d], "tip").unwrap();
    let yaw = std::f64::consts::FRAC_PI_2 + q1;
    let t = Transform::from_xyz_rpy([0.0, 0.0, 0.5], [0.0, 0.0, yaw])
        .compose(&Transform::from_xyz_rpy(
            [0.3, 0.0, 0.0],
            [std::f64::consts::FRAC_PI_2, 0.0, 0.0],
        ))
        .compose(&Transform::translation([0.0, 0.0, d + 0.25]));
    for i in 0..3 {
        assert!((tip.pos[i] - t.pos[i]).abs() < 1e-12);
        for j in 0..3 {
            assert!((tip.rot.m[i][j] - t.rot.m[i][j]).abs() < 1e-12);
        }
    }
    assert!(frame_pose(&chain, &[q1, d], "camera").is_ok());
    // Prismatic dynamics: the roll makes the slider axis horizontal, so it carries no gravity
    // load, and its mass-matrix entry is the mass it moves (1 kg): τ2 = 1 kg · 2 m/s².
    let m = mass_matrix(&chain, &[0.0, 0.1]).unwrap();
    assert!((m[1][1] - 1.0).abs() < 1e-12, "{m:?}");
    let tau = inverse_dynamics(&chain, &[0.0, 0.1], &[0.0, 0.0], &[0.0, 2.0]).unwrap();
    assert!((tau[1] - 2.0).abs() < 1e-12);
}

#[test]
fn urdf_errors_name_the_problem() {
    let branch = ARM.replace(
        r#"<joint name="cam" type="fixed">"#,
        r#"<joint name="cam" type="revolute"><limit lower="0" upper="1" effort="1" velocity="1"/>"#,
    );
    let e = Chain::from_urdf_str(&branch, "tip")
        .unwrap_err()
        .to_string();
    assert!(e.contains("cam"), "{e}");
    let floating = ARM.replace(r#"type="prismatic""#, r#"type="floating""#);
    let e = Chain::from_urdf_str(&floating, "tip")
        .unwrap_err()
        .to_string();
    assert!(e.contains("j2"), "{e}");
}

#[test]
fn dh_table_with_a_prismatic_joint_signs_and_offsets() {
    // A planar RP arm in DH form: θ1 = -q1 + 0.3, then a slider along z1 with d2 = q2 + 0.1.
    let rows = vec![
        DhRow {
            kind: JointKind::Revolute,
            a: 0.5,
            alpha: std::f64::consts::FRAC_PI_2,
            d: 0.2,
            theta: 0.3,
            sign: -1.0,
            inertial: Inertial::diagonal(1.0, [-0.25, 0.0, 0.0], 0.01, 0.02, 0.02),
            limits: JointLimits::default(),
        },
        DhRow {
            kind: JointKind::Prismatic,
            a: 0.0,
            alpha: 0.0,
            d: 0.1,
            theta: 0.0,
            sign: 1.0,
            inertial: Inertial::diagonal(0.5, [0.0, 0.0, -0.05], 0.001, 0.001, 0.001),
            limits: JointLimits::default(),
        },
    ];
    let chain = Chain::from_dh("rp", &rows).unwrap();
    let (q1, q2) = (0.7f64, 0.25);
    let t = Transform::rot_z(-q1 + 0.3)
        .compose(&Transform::translation([0.0, 0.0, 0.2]))
        .compose(&Transform::translation([0.5, 0.0, 0.0]))
        .compose(&Transform::rot_x(std::f64::consts::FRAC_PI_2))
        .compose(&Transform::translation([0.0, 0.0, q2 + 0.1]));
    let tip = frame_pose(&chain, &[q1, q2], "dh_tip").unwrap();
    for i in 0..3 {
        assert!((tip.pos[i] - t.pos[i]).abs() < 1e-12);
        for j in 0..3 {
            assert!((tip.rot.m[i][j] - t.rot.m[i][j]).abs() < 1e-12);
        }
    }
    // The DH-frame inertial lands at the same world point: link 1's COM is at the middle of a.
    let poses = link_poses(&chain, &[q1, q2]).unwrap();
    let c = poses[0].apply(&robotics::spatial::Vec3::new(
        chain.links[0].inertial.com[0],
        chain.links[0].inertial.com[1],
        chain.links[0].inertial.com[2],
    ));
    let expect = Transform::rot_z(-q1 + 0.3).apply(&robotics::spatial::Vec3::new(0.25, 0.0, 0.2));
    for i in 0..3 {
        assert!((c[i] - expect[i]).abs() < 1e-12);
    }
    let bad = vec![DhRow {
        sign: 2.0,
        ..rows[0].clone()
    }];
    assert!(Chain::from_dh("bad", &bad).is_err());
}
