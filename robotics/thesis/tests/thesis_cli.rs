//! The `thesis` command: `wafer --no-refine` writes its JSON result and the plots;
//! bad arguments fail with a message instead of a panic.

use std::path::Path;

mod svgcheck;
use std::process::Command;

/// Runs `thesis ARGS JSON --plot DIR`, checks that it succeeds, and returns the JSON it wrote.
fn run_thesis(args: &[&str], json: &Path, dir: &Path) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_thesis"))
        .args(args)
        .arg(json)
        .arg("--plot")
        .arg(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap()
}

#[test]
fn thesis_wafer_writes_json_and_plots() {
    let dir = std::env::temp_dir().join(format!("thesis_cli_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("w.json");
    let v = run_thesis(
        &["wafer", "--case", "2", "--no-refine", "--json"],
        &json,
        &dir,
    );
    for key in [
        "status",
        "objective",
        "tf",
        "iterations",
        "solve_time_s",
        "total_time_s",
        "max_violation_knots",
        "max_violation_dense",
        "min_clearance_dense_m",
        "peak",
        "baseline_tf",
        "knots",
        "times",
        "q",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for key in [
        "joint_velocity_ratio",
        "joint_acceleration_ratio",
        "joint_jerk_ratio",
        "wafer_acceleration_ratio",
    ] {
        assert!(v["peak"][key].as_f64().unwrap() > 0.0);
    }
    assert_eq!(v["knots"].as_u64(), Some(20));
    assert_eq!(v["q"].as_array().unwrap().len(), 20);
    assert!(v["tf"].as_f64().unwrap() < v["baseline_tf"].as_f64().unwrap());
    for (f, number) in [
        ("fig5_11_wafer2_path.svg", "5.11"),
        ("fig5_12_wafer2_profiles.svg", "5.12"),
        ("fig5_11_wafer2_clearance.svg", "5.11"),
    ] {
        let text = std::fs::read_to_string(dir.join(f)).unwrap();
        let fig = svgcheck::check_svg(f, &text);
        assert_eq!(fig.number, number, "{f}");
        assert!(
            fig.unit_labels.iter().any(|l| l == "t [s]" || l == "x [m]"),
            "{f}"
        );
    }
    let bad = Command::new(env!("CARGO_BIN_EXE_thesis"))
        .args(["wafer", "--case", "7"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("case 7"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn thesis_sixaxis_writes_the_issue_json() {
    let json = std::env::temp_dir().join(format!("thesis_six_{}.json", std::process::id()));
    let dir = std::env::temp_dir().join(format!("thesis_six_plots_{}", std::process::id()));
    let v = run_thesis(
        &["sixaxis", "--knots", "8", "--no-refine", "--json"],
        &json,
        &dir,
    );
    for key in [
        "status",
        "tf",
        "iterations",
        "max_violation_dense",
        "min_clearance_dense_m",
        "active",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for key in ["obstacle", "self", "workspace"] {
        assert!(
            v["clearance_dense_m"][key].as_f64().is_some(),
            "missing clearance {key}"
        );
    }
    for key in [
        "joint_velocity_ratio",
        "motor_torque_ratio",
        "torque_rate_ratio",
    ] {
        assert_eq!(v["peak"][key].as_array().unwrap().len(), 6);
    }
    assert_eq!(v["knots"].as_u64(), Some(8));
    for (f, number) in [
        ("fig5_16_sixaxis_path.svg", "5.16"),
        ("fig5_17_sixaxis_profiles.svg", "5.17"),
    ] {
        let svg = std::fs::read_to_string(dir.join(f)).unwrap();
        let fig = svgcheck::check_svg(f, &svg);
        assert_eq!(fig.number, number, "{f}");
        assert!(fig.texts.iter().any(|t| t.contains("N+1 = 8")), "{f}");
    }
    let _ = std::fs::remove_file(&json);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn thesis_itee_writes_the_issue_json() {
    let json = std::env::temp_dir().join(format!("thesis_itee_{}.json", std::process::id()));
    let dir = std::env::temp_dir().join(format!("thesis_itee_plots_{}", std::process::id()));
    let v = run_thesis(&["itee", "--knots", "15", "--json"], &json, &dir);
    for key in [
        "status",
        "objective",
        "iterations",
        "solve_time_s",
        "total_time_s",
        "tf",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(v["max_violation_dense"].as_f64().unwrap() <= 1e-3);
    let methods = v["methods"].as_array().unwrap();
    let get = |name: &str| {
        methods
            .iter()
            .find(|m| m["name"] == name)
            .unwrap_or_else(|| panic!("missing method {name}"))
    };
    let (reference, itee) = (get("reference"), get("ITEE-optimal"));
    let res = |m: &serde_json::Value| m["residual_tip_accel_mps2"].as_f64().unwrap();
    assert!(res(itee) < 0.01 * res(reference));
    assert_eq!(itee["motion_time_s"], reference["motion_time_s"]);
    // Table 5.2 ratios per method; the optimised motions keep the limits.
    for name in ["ITEE-optimal", "robust ITEE"] {
        let m = get(name);
        assert_eq!(m["limits"]["within_limits"], true, "{name}");
        assert_eq!(m["motion_time_s"], reference["motion_time_s"]);
    }
    assert_eq!(get("ZTD-IS (ZVD)")["limits"]["within_limits"], false);
    // The robustness study: every method at ±10% and ±20% of the model frequency.
    let rob = v["robustness"].as_array().unwrap();
    assert_eq!(rob.len(), methods.len());
    for r in rob {
        let f: Vec<f64> = r["frequency_ratio"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        for want in [0.8, 0.9, 1.1, 1.2] {
            assert!(f.iter().any(|x| (x - want).abs() < 1e-12));
        }
        assert_eq!(
            r["residual_tip_accel_mps2"].as_array().unwrap().len(),
            f.len()
        );
    }
    for (f, number) in [
        ("fig6_4_reference.svg", "6.4"),
        ("fig6_5_reference_acceleration.svg", "6.5"),
        ("fig6_6_optimized_acceleration.svg", "6.6"),
        ("fig6_7_acceleration_all.svg", "6.7"),
        ("fig6_8_joint_velocity.svg", "6.8"),
        ("fig6_9_deformation.svg", "6.9"),
        ("fig6_10_tip_acceleration.svg", "6.10"),
        ("fig6_10_robustness.svg", "6.10"),
    ] {
        let svg = std::fs::read_to_string(dir.join(f)).unwrap();
        assert_eq!(svgcheck::check_svg(f, &svg).number, number, "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&json);
}

/// Runs `thesis robot ARGS`: (exit code, stdout, stderr).
fn thesis_robot(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_thesis"))
        .arg("robot")
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn thesis_robot_describes_a_urdf_and_refuses_an_invalid_one() {
    let dir = std::env::temp_dir().join(format!("thesis_robot_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/m16ib20.urdf");
    let json = dir.join("robot.json");
    let (code, out, err) = thesis_robot(&[urdf, "--json", json.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        out.contains("6 moving joints from `base_link` to `tool0`"),
        "{out}"
    );
    assert!(
        out.contains("joint_6") && out.contains("total mass"),
        "{out}"
    );
    assert!(err.is_empty(), "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["joints"].as_array().unwrap().len(), 6);
    assert_eq!(v["joints"][0]["upper"].as_f64(), Some(2.9671));
    // Links 1..6 with the 10 kg payload lumped into link 6: 90 + 35 + 25 + 17 + 2.7 + 0.6 + 10.
    let total = v["total_mass_kg"].as_f64().unwrap();
    assert!((total - 180.3).abs() < 1e-9, "{total}");

    // A tip part-way: the links past it are named in warnings on stderr.
    let (code, out, err) = thesis_robot(&[urdf, "--tip", "link_3"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("3 moving joints"), "{out}");
    assert!(
        err.contains("warning: link `link_4`") && err.contains("payload"),
        "{err}"
    );

    // A misspelt child link: exit 2, the joint and the link named.
    let text = std::fs::read_to_string(urdf)
        .unwrap()
        .replace(r#"<child link="link_4"/>"#, r#"<child link="link4"/>"#);
    let bad = dir.join("bad.urdf");
    std::fs::write(&bad, text).unwrap();
    let (code, _, err) = thesis_robot(&[bad.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("joint `joint_4`") && err.contains("link4"),
        "{err}"
    );
    let (code, _, err) = thesis_robot(&[dir.join("missing.urdf").to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_output_paths_fail_before_the_solve() {
    let dir = std::env::temp_dir().join(format!("thesis_outputs_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a_file");
    std::fs::write(&file, "x").unwrap();
    let missing = dir.join("no_such_dir").join("w.json");
    let under_file = file.join("plots");
    for args in [
        vec!["wafer", "--no-refine", "--json", missing.to_str().unwrap()],
        vec!["wafer", "--no-refine", "--json", dir.to_str().unwrap()],
        vec![
            "wafer",
            "--no-refine",
            "--plot",
            under_file.to_str().unwrap(),
        ],
        vec![
            "sixaxis",
            "--no-refine",
            "--json",
            missing.to_str().unwrap(),
        ],
        vec![
            "table53",
            "--knots",
            "8",
            "--mu",
            "0.3",
            "--json",
            missing.to_str().unwrap(),
        ],
        vec!["all", "--out", file.to_str().unwrap()],
    ] {
        let t = std::time::Instant::now();
        let out = Command::new(env!("CARGO_BIN_EXE_thesis"))
            .args(&args)
            .output()
            .unwrap();
        let (stdout, stderr) = (
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr),
        );
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        // Nothing solved: no summary line, and the error names the path.
        assert!(stdout.is_empty(), "{args:?} solved first: {stdout}");
        assert!(stderr.contains(dir.to_str().unwrap()), "{args:?}: {stderr}");
        assert!(t.elapsed().as_secs_f64() < 5.0, "{args:?}");
    }
    // The file given as `--out` is untouched, and no temporary file is left beside it.
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, [std::ffi::OsString::from("a_file")]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failed_run_leaves_no_empty_plot_directory() {
    let dir = std::env::temp_dir().join(format!("thesis_failed_plots_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_thesis"))
        .args(["sixaxis", "--no-refine", "--init", "no-such-init", "--plot"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_ne!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("no-such-init"), "{stderr}");
    assert!(!dir.exists(), "an empty plot directory was left behind");
}
