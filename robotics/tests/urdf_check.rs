//! The URDF loader refuses robots no rigid-body model has, naming the link or joint: one
//! reproducer per defect (each of these URDFs used to load, as a shorter chain or with NaN
//! dynamics), the warning for links past the tip, and deeply nested text.

use robotics::model::Chain;
use robotics::urdf_check::{UrdfProblem, UrdfWarning, MAX_URDF_DEPTH};
use robotics::RoboticsError;

/// A 3-joint arm `base -> l1 -> l2 -> l3`, with a fixed `tool` on l3.
const ARM: &str = r#"<robot name="arm">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="2"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.2 0 0" rpy="0 0 0"/><mass value="1.5"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0.1 0 0" rpy="0 0 0"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><origin xyz="0 0 0.3" rpy="0 0 0"/>
    <parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/></joint>
  <joint name="j2" type="revolute"><origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="l1"/><child link="l2"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="80" velocity="2"/></joint>
  <joint name="j3" type="revolute"><origin xyz="0.4 0 0" rpy="0 0 0"/>
    <parent link="l2"/><child link="l3"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/></joint>
  <joint name="jt" type="fixed"><origin xyz="0.2 0 0" rpy="0 0 0"/>
    <parent link="l3"/><child link="tool"/></joint>
</robot>"#;

fn problem(xml: &str, tip: &str) -> (String, UrdfProblem) {
    match Chain::from_urdf_str(xml, tip) {
        Err(RoboticsError::InvalidUrdf { item, problem }) => (item, problem),
        other => panic!("expected an invalid-URDF error, got {other:?}"),
    }
}

#[test]
fn the_arm_loads_without_warnings() {
    let (chain, warnings) = Chain::from_urdf_str_checked(ARM, "tool").unwrap();
    assert_eq!(chain.dof(), 3);
    assert!(warnings.is_empty(), "{warnings:?}");
}

#[test]
fn a_misspelt_child_link_is_an_error_not_a_shorter_chain() {
    let xml = ARM.replace(r#"<child link="l2"/>"#, r#"<child link="l_2"/>"#);
    let (item, p) = problem(&xml, "tool");
    assert_eq!(item, "joint `j2`");
    assert_eq!(
        p,
        UrdfProblem::UnknownLink {
            role: "child",
            link: "l_2".into()
        }
    );
    let msg = Chain::from_urdf_str(&xml, "tool").unwrap_err().to_string();
    assert!(
        msg.contains("j2") && msg.contains("l_2") && msg.contains("spelling"),
        "{msg}"
    );
}

#[test]
fn a_misspelt_parent_link_is_an_error() {
    let xml = ARM.replace(r#"<parent link="l2"/>"#, r#"<parent link="L2"/>"#);
    let (item, _) = problem(&xml, "tool");
    assert_eq!(item, "joint `j3`");
}

#[test]
fn a_link_off_the_tree_is_an_error() {
    let xml = ARM.replace(
        r#"<link name="tool"/>"#,
        r#"<link name="tool"/><link name="stray"/>"#,
    );
    let (item, p) = problem(&xml, "tool");
    assert_eq!(item, "link `stray`");
    assert!(matches!(p, UrdfProblem::NotConnected { .. }), "{p:?}");
}

#[test]
fn nan_and_infinite_origins_are_errors() {
    let xml = ARM.replace(
        r#"<origin xyz="0 0 0.2" rpy="0 0 0"/>"#,
        r#"<origin xyz="0 NaN 0.2" rpy="0 0 0"/>"#,
    );
    let (item, p) = problem(&xml, "tool");
    assert_eq!(item, "joint `j2`");
    assert!(
        matches!(
            p,
            UrdfProblem::NotFinite {
                what: "origin xyz",
                ..
            }
        ),
        "{p:?}"
    );
    let xml = ARM.replace(
        r#"<origin xyz="0.4 0 0" rpy="0 0 0"/>"#,
        r#"<origin xyz="0.4 0 0" rpy="0 inf 0"/>"#,
    );
    let (item, p) = problem(&xml, "tool");
    assert_eq!(item, "joint `j3`");
    assert!(
        matches!(
            p,
            UrdfProblem::NotFinite {
                what: "origin rpy",
                ..
            }
        ),
        "{p:?}"
    );
    let xml = ARM.replace(
        r#"<origin xyz="0.2 0 0" rpy="0 0 0"/><mass"#,
        r#"<origin xyz="inf 0 0" rpy="0 0 0"/><mass"#,
    );
    let (item, _) = problem(&xml, "tool");
    assert_eq!(item, "link `l2`");
}

#[test]
fn nan_and_negative_masses_are_errors() {
    for bad in ["NaN", "-1.5"] {
        let xml = ARM.replace(
            r#"<mass value="1.5"/>"#,
            &format!(r#"<mass value="{bad}"/>"#),
        );
        let (item, p) = problem(&xml, "tool");
        assert_eq!(item, "link `l2`");
        assert!(matches!(p, UrdfProblem::BadMass(_)), "{p:?}");
    }
}

#[test]
fn negative_indefinite_and_impossible_inertias_are_errors() {
    let l1 = r#"<inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>"#;
    // A negative moment, a product too large for the moments (indefinite), and moments
    // (0.01, 0.01, 0.05) that break I1 + I2 >= I3.
    for (bad, psd) in [
        (
            r#"<inertia ixx="-0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>"#,
            false,
        ),
        (
            r#"<inertia ixx="0.02" ixy="0.05" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>"#,
            false,
        ),
        (
            r#"<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.05"/>"#,
            true,
        ),
    ] {
        let (item, p) = problem(&ARM.replace(l1, bad), "tool");
        assert_eq!(item, "link `l1`");
        if psd {
            assert!(matches!(p, UrdfProblem::InertiaTriangle { .. }), "{p:?}");
        } else {
            assert!(matches!(p, UrdfProblem::InertiaNotPsd { .. }), "{p:?}");
        }
    }
    let nan = ARM.replace(l1, &l1.replace(r#"iyz="0""#, r#"iyz="NaN""#));
    assert!(matches!(
        problem(&nan, "tool").1,
        UrdfProblem::NotFinite {
            what: "inertia",
            ..
        }
    ));
}

#[test]
fn reversed_and_nan_limits_are_errors() {
    let lim = r#"<limit lower="-2" upper="2" effort="80" velocity="2"/>"#;
    for bad in [
        r#"<limit lower="2" upper="-2" effort="80" velocity="2"/>"#,
        r#"<limit lower="NaN" upper="2" effort="80" velocity="2"/>"#,
    ] {
        let (item, p) = problem(&ARM.replace(lim, bad), "tool");
        assert_eq!(item, "joint `j2`");
        assert!(matches!(p, UrdfProblem::ReversedLimits { .. }), "{p:?}");
    }
}

#[test]
fn negative_and_nan_velocity_and_effort_limits_are_errors() {
    let lim = r#"<limit lower="-2" upper="2" effort="80" velocity="2"/>"#;
    for (bad, what) in [
        (
            r#"<limit lower="-2" upper="2" effort="80" velocity="-2"/>"#,
            "velocity",
        ),
        (
            r#"<limit lower="-2" upper="2" effort="80" velocity="NaN"/>"#,
            "velocity",
        ),
        (
            r#"<limit lower="-2" upper="2" effort="-80" velocity="2"/>"#,
            "effort",
        ),
    ] {
        let (item, p) = problem(&ARM.replace(lim, bad), "tool");
        assert_eq!(item, "joint `j2`");
        assert!(
            matches!(p, UrdfProblem::NegativeLimit { what: w, .. } if w == what),
            "{p:?}"
        );
    }
}

#[test]
fn duplicate_link_and_joint_names_are_errors() {
    let xml = ARM.replace(
        r#"<link name="tool"/>"#,
        r#"<link name="tool"/><link name="l1"/>"#,
    );
    assert_eq!(
        problem(&xml, "tool"),
        ("link `l1`".into(), UrdfProblem::DuplicateName)
    );
    let xml = ARM.replace(r#"<joint name="j3""#, r#"<joint name="j1""#);
    assert_eq!(
        problem(&xml, "tool"),
        ("joint `j1`".into(), UrdfProblem::DuplicateName)
    );
}

#[test]
fn links_past_the_tip_are_left_out_with_a_warning() {
    let (chain, warnings) = Chain::from_urdf_str_checked(ARM, "l2").unwrap();
    assert_eq!(chain.dof(), 2);
    let off: Vec<&str> = warnings
        .iter()
        .map(|w| match w {
            UrdfWarning::OffChain { link, joint } => {
                assert_eq!(joint, "j3");
                link.as_str()
            }
        })
        .collect();
    assert_eq!(off, ["l3", "tool"]);
    assert!(warnings[0].to_string().contains("not on the chain"));
}

#[test]
fn deeply_nested_xml_is_refused_without_overflowing_the_stack() {
    // 100k nested elements inside a link: the XML tree under urdf-rs is recursive, so this
    // used to overflow the stack (an abort, not an error).
    let n = 100_000;
    let deep = format!("{}{}", "<a>".repeat(n), "</a>".repeat(n));
    let xml = ARM.replace(
        r#"<link name="tool"/>"#,
        &format!(r#"<link name="tool">{deep}</link>"#),
    );
    let (item, p) = problem(&xml, "tool");
    assert_eq!(item, "text");
    assert!(
        matches!(p, UrdfProblem::TooDeep { depth, line: 9, limit } if depth == MAX_URDF_DEPTH + 1 && limit == MAX_URDF_DEPTH),
        "{p:?}"
    );
    // Comments, declarations and self-closing tags do not count as nesting.
    let ok = format!(
        "<?xml version=\"1.0\"?>\n<!-- <<<< -->\n{}",
        ARM.replace("<link name=\"base\"/>", "<link name=\"base\"/><!-- x -->")
    );
    assert!(Chain::from_urdf_str(&ok, "tool").is_ok());
}
