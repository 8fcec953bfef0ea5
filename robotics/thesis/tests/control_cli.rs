//! `thesis control --json OUT --plot DIR`: the JSON has the contract's keys and the study's
//! claims hold in it (Table 3.1 modes, exact tracking, the second iteration's error, the
//! zero-time-delay settling); the figures are drawn.

use std::process::Command;

#[test]
fn thesis_control_writes_the_contract_json_and_figure_data() {
    let dir = std::env::temp_dir().join(format!("thesis_control_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("control.json");
    let plots = dir.join("plots");
    let out = Command::new(env!("CARGO_BIN_EXE_thesis"))
        .args(["control", "--json"])
        .arg(&json)
        .arg("--plot")
        .arg(&plots)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let table31 = [3.7, 4.7, 5.9, 4.3, 4.4, 4.4];
    let f = v["plant"]["joint_frequencies_hz"].as_array().unwrap();
    let z = v["plant"]["damping_ratios"].as_array().unwrap();
    assert_eq!((f.len(), z.len()), (6, 6));
    for (fi, t) in f.iter().zip(table31) {
        assert!((fi.as_f64().unwrap() / t - 1.0).abs() < 0.10, "{f:?}");
    }
    for key in ["duration_s", "peak_tcp_speed_mps", "peak_tcp_accel_mps2"] {
        assert!(
            v["reference"][key].as_f64().unwrap() > 0.0,
            "reference.{key}"
        );
    }
    let names: Vec<&str> = v["controllers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "feedforward_pid",
            "backstepping_exact",
            "backstepping_nominal",
            "neuroadaptive"
        ]
    );
    let max_err = |i: usize| v["controllers"][i]["max_error_norm_mm"].as_f64().unwrap();
    for c in v["controllers"].as_array().unwrap() {
        for k in ["rms_error_mm", "max_error_mm"] {
            for a in ["x", "y", "z"] {
                assert!(c[k][a].as_f64().unwrap() >= 0.0, "{k}.{a}");
            }
        }
        assert!(c["peak_motor_torque_ratio"].as_f64().unwrap() > 0.0);
    }
    assert!(max_err(1) < 0.01, "exact backstepping {} mm", max_err(1));
    assert!(max_err(3) <= max_err(0).min(max_err(2)) / 3.0);
    assert_eq!(v["rbf"]["neurons"], 50);
    assert_eq!(v["rbf"]["input_dim"], 42);
    assert_eq!(v["rbf"]["pca_components"], 2);
    assert!(v["rbf"]["explained_variance"].as_f64().unwrap() > 0.5);
    assert_eq!(
        v["identification"]["frequencies_hz"]
            .as_array()
            .unwrap()
            .len(),
        6
    );
    assert_eq!(
        v["identification"]["damping_ratios"]
            .as_array()
            .unwrap()
            .len(),
        6
    );
    let s = &v["settling"];
    let over = |k: &str| s[k]["overshoot_mm"].as_f64().unwrap();
    assert!(over("ztd_si") <= 2.0 / 3.0 * over("unshaped"));
    assert!(s["ztd_si"]["delay_s"].as_f64().unwrap() <= 0.0);
    assert!(s["conventional_si"]["delay_s"].as_f64().unwrap() > 0.17);
    assert!(s["path_deviation_mm"].as_f64().unwrap() < 1e-3);
    for k in ["unshaped", "ztd_si", "conventional_si"] {
        assert!(s[k]["settling_time_s"].as_f64().unwrap() > 0.0, "{k}");
    }
    for f in [
        "fig2_3_reference.svg",
        "fig2_6_error_x.svg",
        "fig3_12_settling_z.svg",
    ] {
        assert!(plots.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
