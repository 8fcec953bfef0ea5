//! The `ocp` command end to end: summary, JSON fields, CSV, SVG plots, error exit codes.

mod common;

use std::process::{Command, Output};

fn problems() -> std::path::PathBuf {
    common::problem_path("")
}

/// `ocp solve FILE ARGS..`: its exit status and output.
fn ocp_solve(file: &std::path::Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ocp"))
        .arg("solve")
        .arg(file)
        .args(args)
        .output()
        .unwrap()
}

/// Whether the solve succeeded: exit 0 (verified) or 4 (solved, not verified).
fn solved(out: &Output) -> bool {
    matches!(out.status.code(), Some(0 | 4))
}

/// The last line of the standard output.
fn last_line(out: &Output) -> String {
    let text = String::from_utf8_lossy(&out.stdout);
    text.lines().last().unwrap_or("").to_string()
}

#[test]
fn a_raw_cart_pole_exits_4_with_the_reason_on_the_last_line() {
    let out = ocp_solve(
        &common::problem_path("cart_pole.toml"),
        &["--no-refine", "--knots", "12"],
    );
    let last = last_line(&out);
    assert_eq!(out.status.code(), Some(4), "{last}");
    assert!(
        last.starts_with("NOT VERIFIED (") && last.contains("re-simulated"),
        "{last}"
    );
}

#[test]
fn the_default_solve_refines_the_mesh_to_the_exact_bang_bang_optimum() {
    let dir = out_dir("default");
    let json = dir.join("di.json");
    let out = ocp_solve(
        &common::problem_path("double_integrator.toml"),
        &["--json", path(&json)],
    );
    assert_eq!(out.status.code(), Some(0), "{}", last_line(&out));
    assert_eq!(last_line(&out), "VERIFIED");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["verified"], true);
    assert!((v["tf"].as_f64().unwrap() - 2.0).abs() < 2e-6);
    assert!(v["mesh"].as_array().unwrap().len() > 1);
    assert!(v["mesh_history"].as_array().unwrap().len() > 1);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_smooth_problem_verifies_with_exit_0() {
    let out = ocp_solve(&common::problem_path("lq_smooth.toml"), &["--no-refine"]);
    assert_eq!(out.status.code(), Some(0), "{}", last_line(&out));
    assert_eq!(last_line(&out), "VERIFIED");
}

/// A test's temporary path as an argument (the temporary directory's paths are UTF-8).
fn path(p: &std::path::Path) -> &str {
    p.to_str().unwrap()
}

fn out_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("ocp-cli-test-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn solve_writes_json_csv_and_plots() {
    let dir = out_dir("ok");
    let json = dir.join("out.json");
    let csv = dir.join("out.csv");
    let plots = dir.join("plots");
    let (json_s, csv_s, plots_s) = (path(&json), path(&csv), path(&plots));
    let out = ocp_solve(
        &problems().join("double_integrator.toml"),
        &[
            "--no-refine",
            "--knots",
            "16",
            "--method",
            "chebyshev-lobatto",
            "--json",
            json_s,
            "--csv",
            csv_s,
            "--plot",
            plots_s,
        ],
    );
    assert!(solved(&out), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("status             Solved"), "{stdout}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    let mut want = vec![
        "status",
        "objective",
        "tf",
        "iterations",
        "timings",
        "verified",
        "reason",
        "max_defect_resimulated",
        "max_violation_knots",
        "max_violation_dense",
        "defect_resimulated",
        "mesh",
        "mesh_history",
        "knots",
        "times",
        "states",
        "controls",
    ];
    let mut got = keys.clone();
    want.sort();
    got.sort();
    assert_eq!(got, want);
    assert_eq!(v["status"], "solved");
    assert!((v["tf"].as_f64().unwrap() - 2.0).abs() < 3e-2);
    assert_eq!(v["knots"], 16);
    assert_eq!(v["times"].as_array().unwrap().len(), 16);
    assert_eq!(v["states"]["x"].as_array().unwrap().len(), 16);
    assert_eq!(v["controls"]["u"].as_array().unwrap().len(), 16);
    for k in ["build_s", "derivatives_s", "solve_s", "total_s"] {
        assert!(v["timings"][k].as_f64().unwrap() >= 0.0);
    }
    let csv = std::fs::read_to_string(&csv).unwrap();
    assert!(csv.starts_with("t,x,v,u\n"));
    assert_eq!(csv.lines().count(), 17);
    for name in ["x", "v", "u"] {
        let svg = std::fs::read_to_string(plots.join(format!("{name}.svg"))).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<circle").count(), 16);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The positions of `"name":` keys in a JSON text, in order of `names`.
fn key_positions(text: &str, names: &[&str]) -> Vec<usize> {
    names
        .iter()
        .map(|n| text.find(&format!("\"{n}\":")).unwrap())
        .collect()
}

#[test]
fn the_summary_lists_states_and_controls_in_declaration_order() {
    // x, y, v: not alphabetical.
    let dir = out_dir("order");
    let json = dir.join("out.json");
    let out = ocp_solve(
        &problems().join("brachistochrone.toml"),
        &["--knots", "10", "--json", path(&json)],
    );
    assert!(solved(&out));
    let text = std::fs::read_to_string(&json).unwrap();
    let states = &text[text.find("\"states\"").unwrap()..];
    let at = key_positions(states, &["x", "y", "v", "controls", "theta"]);
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{states}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn every_method_runs_from_the_command_line() {
    for method in ["trapezoidal", "hermite-simpson"] {
        let out = ocp_solve(
            &problems().join("bryson_denham.toml"),
            &[
                "--method",
                method,
                "--knots",
                "21",
                "--refine",
                "--tolerance",
                "1e-4",
            ],
        );
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(solved(&out), "{method}: {stdout}");
        assert!(stdout.contains("refinement"), "{stdout}");
    }
}

#[test]
fn bad_files_exit_with_a_located_error() {
    let dir = out_dir("bad");
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "[time]\ntf = 1.0\n[[states]]\nname = \"x\"\n[dynamics]\nx = \"2 * * x\"\n",
    )
    .unwrap();
    let out = ocp_solve(&bad, &[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml:6:10:"), "{err}");
    let out = ocp_solve(
        &problems().join("double_integrator.toml"),
        &["--method", "euler"],
    );
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}

/// `ocp solve FILE --refine --tolerance 1e-3 --json DIR/NAME EXTRA..`: its JSON.
fn refined_json(
    dir: &std::path::Path,
    file: &std::path::Path,
    extra: &[&str],
    name: &str,
) -> serde_json::Value {
    refined_run(dir, file, extra, name).0
}

/// [`refined_json`] and the printed report.
fn refined_run(
    dir: &std::path::Path,
    file: &std::path::Path,
    extra: &[&str],
    name: &str,
) -> (serde_json::Value, String) {
    let json = dir.join(name);
    let mut args = vec![
        "--refinement",
        "check-points",
        "--tolerance",
        "1e-3",
        "--json",
        path(&json),
    ];
    args.extend(extra);
    let out = ocp_solve(file, &args);
    assert!(solved(&out), "{}", String::from_utf8_lossy(&out.stderr));
    let value = serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    (value, String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The problem file with `line` added to its `[solve]` table, written into `dir`.
fn with_hint(dir: &std::path::Path, file: &std::path::Path, line: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(file).unwrap();
    let text = if text.contains("[solve]") {
        text.replace("[solve]", &format!("[solve]\n{line}"))
    } else {
        format!("{text}\n[solve]\n{line}\n")
    };
    let hinted = dir.join("hinted.toml");
    std::fs::write(&hinted, text).unwrap();
    hinted
}

/// `--round-tol` (and the `[solve]` hint `round_tol`): the refinement rounds at the loose
/// tolerance, then a polish at the full one (a last solve on the check points of the round
/// that verified); the same verified result as plain `--refine`; a bad value is an error
/// naming the option. (Whether it saves iterations depends on the problem: it does on the
/// wafer robot, see `robotics::wafer_options`, not on this file.)
#[test]
fn round_tol_polishes_the_verified_round() {
    let dir = out_dir("round-tol");
    let jerk = problems().join("triple_integrator_jerk.toml");
    let plain = refined_json(&dir, &jerk, &[], "plain.json");
    let (loose, report) = refined_run(&dir, &jerk, &["--round-tol", "1e-4"], "loose.json");
    let check_points = |line: &str| {
        let rest = &line[line.find("check points ").unwrap() + "check points ".len()..];
        rest[..rest.find(',').unwrap()].to_string()
    };
    let rounds: Vec<String> = report
        .lines()
        .filter(|l| l.trim_start().starts_with("round "))
        .map(check_points)
        .collect();
    assert!(rounds.len() >= 2, "{report}");
    assert_eq!(
        rounds[rounds.len() - 1],
        rounds[rounds.len() - 2],
        "{report}"
    );
    assert!(loose["max_violation_dense"].as_f64().unwrap() <= 1e-3);
    assert!(loose["max_violation_knots"].as_f64().unwrap() <= 1e-6);
    let tf = |v: &serde_json::Value| v["tf"].as_f64().unwrap();
    assert!((tf(&loose) - tf(&plain)).abs() < 1e-3 * tf(&plain));
    // The hint in the file does the same.
    let it = |v: &serde_json::Value| v["iterations"].as_u64().unwrap();
    let hinted = with_hint(&dir, &jerk, "round_tol = 1e-4");
    assert_eq!(
        it(&refined_json(&dir, &hinted, &[], "hinted.json")),
        it(&loose)
    );
    let out = ocp_solve(&jerk, &["--round-tol=-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--round-tol"));
    std::fs::remove_dir_all(&dir).ok();
}

/// `--bound-peak-fraction` (and the hint `bound_peak_fraction`): the lesser overshoots of the
/// bang-bang jerk checked in the same round, fewer iterations for the same verified motion
/// time; a value outside [0, 1] is an error naming the option.
#[test]
fn bound_peak_fraction_checks_the_lesser_overshoots_together() {
    let dir = out_dir("bound-peak-fraction");
    let jerk = problems().join("triple_integrator_jerk.toml");
    let plain = refined_json(&dir, &jerk, &[], "plain.json");
    let together = refined_json(&dir, &jerk, &["--bound-peak-fraction", "0.25"], "bpf.json");
    let it = |v: &serde_json::Value| v["iterations"].as_u64().unwrap();
    let tf = |v: &serde_json::Value| v["tf"].as_f64().unwrap();
    assert!(
        it(&together) < it(&plain),
        "{} vs {}",
        it(&together),
        it(&plain)
    );
    assert!(together["max_violation_dense"].as_f64().unwrap() <= 1e-3);
    assert!((tf(&together) - tf(&plain)).abs() < 1e-3 * tf(&plain));
    let hinted = with_hint(&dir, &jerk, "bound_peak_fraction = 0.25");
    assert_eq!(
        it(&refined_json(&dir, &hinted, &[], "hinted.json")),
        it(&together)
    );
    let out = ocp_solve(&jerk, &["--bound-peak-fraction", "1.5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--bound-peak-fraction"));
    std::fs::remove_dir_all(&dir).ok();
}

/// `ocp solve FILE ARGS..` that must fail at once: its exit status and stderr, and the time.
fn refused(file: &str, args: &[&str]) -> (Option<i32>, String, std::time::Duration) {
    let started = std::time::Instant::now();
    let out = ocp_solve(&problems().join(file), args);
    let elapsed = started.elapsed();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        elapsed,
    )
}

#[test]
fn ten_million_knots_are_refused_within_a_second() {
    for method in ["chebyshev-lobatto", "trapezoidal", "hermite-simpson"] {
        let (code, err, elapsed) = refused(
            "double_integrator_vlimit.toml",
            &["--method", method, "--knots", "10000000"],
        );
        assert_eq!(code, Some(1), "{method}: {err}");
        assert!(err.contains("10000000 knots"), "{err}");
        assert!(
            err.contains("--max-memory") && err.contains("reduce"),
            "{err}"
        );
        assert!(elapsed.as_secs_f64() < 1.0, "{method}: {elapsed:?}");
    }
}

#[test]
fn a_solve_that_fails_removes_the_plot_directory_it_created_but_never_an_earlier_one() {
    let dir = out_dir("plotfail");
    let fresh = dir.join("new-plots");
    let earlier = dir.join("earlier-plots");
    std::fs::create_dir_all(&earlier).unwrap();
    for plots in [&fresh, &earlier] {
        let out = ocp_solve(
            &problems().join("double_integrator.toml"),
            &["--knots", "10000000", "--plot", path(plots)],
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains("10000000 knots"), "{err}");
    }
    assert!(
        !fresh.exists(),
        "the failed run left {} behind",
        fresh.display()
    );
    assert!(
        earlier.is_dir(),
        "the failed run removed the user's directory"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_billion_check_points_are_refused_within_a_second() {
    let (code, err, elapsed) = refused("double_integrator_vlimit.toml", &["--check-points", "1e9"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("1000000000 check points"), "{err}");
    assert!(elapsed.as_secs_f64() < 1.0, "{elapsed:?}");
}

#[test]
fn max_memory_takes_a_size_and_rejects_a_bad_one() {
    let (code, err, _) = refused("double_integrator.toml", &["--max-memory", "100K"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("over the limit of 100.0 KiB"), "{err}");
    let (code, err, _) = refused("double_integrator.toml", &["--max-memory", "lots"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("--max-memory") && err.contains("500M"),
        "{err}"
    );
    let ok = ocp_solve(
        &problems().join("double_integrator.toml"),
        &["--max-memory", "2G"],
    );
    assert!(solved(&ok), "{}", String::from_utf8_lossy(&ok.stderr));
}

/// The files in `dir` whose name starts with a dot (temporary copies and probes).
fn hidden_files(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect()
}

#[test]
fn a_bad_output_path_is_refused_before_the_solve() {
    let dir = out_dir("badpath");
    let missing = dir.join("no-such-dir").join("out.json");
    let plot_file = dir.join("plots-is-a-file");
    std::fs::write(&plot_file, "x").unwrap();
    let cases: [(&[&str], &str); 4] = [
        (&["--json", path(&missing)], "--json"),
        (&["--csv", path(&missing)], "--csv"),
        (&["--json", path(&dir)], "is a directory"),
        (&["--plot", path(&plot_file)], "--plot"),
    ];
    for (args, expect) in cases {
        // Ten million trapezoidal knots would take minutes: the path is checked first.
        let mut all = vec!["--method", "trapezoidal", "--knots", "2000000"];
        all.extend_from_slice(args);
        let (code, err, elapsed) = refused("double_integrator.toml", &all);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(
            err.contains(expect) && err.contains("nothing was solved"),
            "{err}"
        );
        assert!(elapsed.as_secs_f64() < 1.0, "{args:?}: {elapsed:?}");
    }
    assert!(!dir.join("no-such-dir").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_write_failure_after_a_good_solve_exits_3_and_keeps_the_other_outputs() {
    let dir = out_dir("writefail");
    let json = dir.join("out.json");
    let plots = dir.join("plots");
    // A directory where the plot of `x` goes: its rename fails after the solve.
    std::fs::create_dir_all(plots.join("x.svg")).unwrap();
    let out = ocp_solve(
        &problems().join("double_integrator.toml"),
        &[
            "--knots",
            "12",
            "--json",
            path(&json),
            "--plot",
            path(&plots),
        ],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("status             Solved"));
    assert!(
        err.contains("x.svg") && err.contains("the solve finished"),
        "{err}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["status"], "solved");
    assert!(
        hidden_files(&plots).is_empty(),
        "{:?}",
        hidden_files(&plots)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn outputs_replace_earlier_files_whole_and_leave_no_temporary_files() {
    let dir = out_dir("rename");
    let json = dir.join("out.json");
    let csv = dir.join("out.csv");
    std::fs::write(&json, "an earlier, longer file ".repeat(1000)).unwrap();
    let out = ocp_solve(
        &problems().join("double_integrator.toml"),
        &[
            "--no-refine",
            "--knots",
            "12",
            "--json",
            path(&json),
            "--csv",
            path(&csv),
        ],
    );
    assert!(solved(&out), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["knots"], 12);
    assert!(std::fs::read_to_string(&csv)
        .unwrap()
        .starts_with("t,x,v,u\n"));
    assert!(hidden_files(&dir).is_empty(), "{:?}", hidden_files(&dir));
    std::fs::remove_dir_all(&dir).ok();
}
