//! `thesis control --json OUT --plot DIR`: the JSON has the contract's keys and the study's
//! claims hold in it (Table 3.1 modes, exact tracking, the second iteration's error, the
//! zero-time-delay settling); the figures are drawn.

use std::process::Command;

mod svgcheck;

/// The figures `--plot` draws, with the thesis figure each mirrors.
const FIGURES: [(&str, &str); 12] = [
    ("fig2_3_reference.svg", "2.3"),
    ("fig2_4_tcp_acceleration.svg", "2.4"),
    ("fig2_5_manifold.svg", "2.5"),
    ("fig2_6_error_x.svg", "2.6"),
    ("fig2_7_error_y.svg", "2.7"),
    ("fig2_8_error_z.svg", "2.8"),
    ("fig3_8_joint_velocities.svg", "3.8"),
    ("fig3_9_fit.svg", "3.9"),
    ("fig3_10_frequency_distribution.svg", "3.10"),
    ("fig3_12_commands_and_motions.svg", "3.12"),
    ("fig3_13_settling_z.svg", "3.13"),
    ("fig3_14_settling_y.svg", "3.14"),
];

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
    let table31_damping = [0.11, 0.12, 0.07, 0.14, 0.23, 0.14];
    for (zi, t) in z.iter().zip(table31_damping) {
        assert!((zi.as_f64().unwrap() / t - 1.0).abs() < 0.25, "{z:?}");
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
    let id = &v["identification"];
    for j in 0..6 {
        let rel = |a: &str, b: &str| id[a][j].as_f64().unwrap() / id[b][j].as_f64().unwrap() - 1.0;
        let (df, dz) = (
            rel("frequencies_hz", "plant_frequencies_hz"),
            rel("damping_ratios", "plant_damping_ratios"),
        );
        assert!(
            df.abs() < 0.05 && dz.abs() < 0.15,
            "joint {}: {df} {dz}",
            j + 1
        );
    }
    let norms = v["rbf"]["max_weight_norms"].as_array().unwrap();
    assert!(norms.iter().all(|w| w.as_f64().unwrap().is_finite()));
    let s = &v["settling"];
    let over = |k: &str| s[k]["overshoot_mm"].as_f64().unwrap();
    assert!(over("ztd_si") <= 2.0 / 3.0 * over("unshaped"));
    let peak = |k: &str| s[k]["peak_excursion_mm"].as_f64().unwrap();
    assert!(peak("ztd_si") <= 2.0 / 3.0 * peak("unshaped"));
    assert!(s["ztd_si"]["delay_s"].as_f64().unwrap() <= 0.0);
    assert!(s["conventional_si"]["delay_s"].as_f64().unwrap() > 0.17);
    assert!(s["path_deviation_mm"].as_f64().unwrap() < 1e-3);
    for k in ["unshaped", "ztd_si", "conventional_si"] {
        assert!(s[k]["settling_time_s"].as_f64().unwrap() > 0.0, "{k}");
    }
    let written: Vec<String> = std::fs::read_dir(&plots)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(written.len(), FIGURES.len(), "{written:?}");
    for (f, number) in FIGURES {
        let text = std::fs::read_to_string(plots.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        let fig = svgcheck::check_svg(f, &text);
        assert_eq!(fig.number, number, "{f}");
        assert!(
            fig.texts
                .iter()
                .any(|t| t.starts_with(&format!("Fig. {number} analogue"))),
            "{f}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
