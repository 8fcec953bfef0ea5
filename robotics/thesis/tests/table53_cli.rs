//! `thesis table53` on part of the grid: progress lines, the table, and the JSON cells with the
//! raw and verified results of each (N + 1, μ, init).

use std::process::Command;

#[test]
fn table53_subgrid_prints_progress_and_writes_verified_cells() {
    let dir = std::env::temp_dir().join(format!("table53_cli_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("t.json");
    let out = Command::new(env!("CARGO_BIN_EXE_thesis"))
        .args([
            "table53", "--knots", "8", "--knots", "11", "--mu", "0.3", "--json",
        ])
        .arg(&json)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("[4/4]"), "{stdout}");
    assert!(stdout.contains("| 11 |"), "{stdout}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 4);
    for c in cells {
        assert!(c["status"].as_str().unwrap().starts_with("Solved"), "{c}");
        assert_eq!(c["verified_passes_dense"], true, "{c}");
        let (raw, ver) = (
            c["tf"].as_f64().unwrap(),
            c["verified_tf"].as_f64().unwrap(),
        );
        // Verification only tightens: never faster than the raw knot solution.
        assert!(ver >= raw - 1e-3, "{c}");
        // The same optimum from both starts.
        let other = cells
            .iter()
            .find(|o| o["knots"] == c["knots"] && o["init"] != c["init"])
            .unwrap();
        assert!(
            (other["tf"].as_f64().unwrap() - raw).abs() < 1e-3,
            "{c} {other}"
        );
    }
    // N + 1 = 11 has a knot at mid-motion, where the arm passes the obstacle: its raw solution
    // is already safe; N + 1 = 8's cuts through the obstacle between knots.
    for c in cells {
        let k = c["knots"].as_u64().unwrap();
        assert_eq!(c["raw_passes_dense"], k == 11, "{c}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn table53_rejects_bad_arguments_without_a_panic() {
    let out = Command::new(env!("CARGO_BIN_EXE_thesis"))
        .args(["table53", "--knots", "1", "--mu", "0.3"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    // A cell with too few knots reports its error instead of a result.
    assert!(
        stdout.contains("error") || !out.status.success(),
        "{stdout}{stderr}"
    );
}
