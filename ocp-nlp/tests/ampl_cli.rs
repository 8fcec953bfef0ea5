//! The `ocp-nlp` executable as AMPL and Pyomo call it: `STUB -AMPL key=value`, options from
//! the environment, `.sol` and `--json` outputs, errors with a nonzero exit code.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/nl")
        .join(name)
}

/// A scratch directory of this test binary (cleaned at the start of each test that uses it).
fn scratch(test: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("ampl_cli_{test}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ocp_nlp() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_ocp-nlp"));
    c.env_remove("ocp_nlp_options")
        .env_remove("ocp-nlp_options");
    c
}

fn sol_lines(p: &Path) -> Vec<String> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect()
}

#[test]
fn ampl_mode_writes_the_sol_file_next_to_the_stub() {
    let dir = scratch("ampl");
    std::fs::copy(fixture("hs071.nl"), dir.join("hs071.nl")).unwrap();
    let stub = dir.join("hs071");
    let out = ocp_nlp()
        .arg(&stub)
        .arg("-AMPL")
        .arg("tol=1e-9")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = sol_lines(&dir.join("hs071.sol"));
    let k = lines.iter().position(|l| l == "Options").unwrap();
    assert!(lines[0].contains("Optimal Solution Found"));
    assert_eq!(&lines[k + 1..k + 5], ["3", "1", "1", "0"]);
    assert_eq!(&lines[k + 5..k + 9], ["2", "2", "4", "4"]);
    let nums: Vec<f64> = lines[k + 9..k + 15]
        .iter()
        .map(|l| l.parse().unwrap())
        .collect();
    let x_star = [1.0, 4.742_999_63, 3.821_149_98, 1.379_408_29];
    for (x, want) in nums[2..].iter().zip(x_star) {
        assert!((x - want).abs() < 1e-6, "{x} vs {want}");
    }
    assert!(
        (nums[0] - 0.552_293_66).abs() < 1e-6,
        "AMPL dual of c1: {}",
        nums[0]
    );
    assert_eq!(lines[k + 15], "objno 1 0");
}

#[test]
fn json_output_options_from_the_environment_and_both_solvers() {
    let dir = scratch("json");
    for (solver, env) in [("ipm", "max_iter=200"), ("sqp", "tol=1e-9")] {
        let json = dir.join(format!("{solver}.json"));
        let out = ocp_nlp()
            .arg(fixture("hs100.bin.nl"))
            .args(["--solver", solver, "--json"])
            .arg(&json)
            .env("ocp_nlp_options", env)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        assert_eq!(v["status"], "solved", "{solver}");
        let f = v["objective"].as_f64().unwrap();
        assert!((f - 680.630_057_374_402).abs() < 1e-4, "{solver}: {f}");
        assert!(v["iterations"].as_u64().unwrap() > 0);
        assert!(v["solve_time_s"].as_f64().unwrap() >= 0.0);
        assert_eq!(v["x"].as_array().unwrap().len(), 7);
    }
    // An iteration limit is reported as such, with solve_result_num in AMPL's 400 range.
    std::fs::copy(fixture("hs113.nl"), dir.join("hs113.nl")).unwrap();
    let json = dir.join("limit.json");
    let out = ocp_nlp()
        .arg(dir.join("hs113.nl"))
        .args(["-AMPL", "max_iter=2", "--json"])
        .arg(&json)
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["status"], "max_iterations");
    let lines = sol_lines(&dir.join("hs113.sol"));
    assert_eq!(lines.last().unwrap(), "objno 1 400");
}

#[test]
fn errors_exit_nonzero_with_a_message() {
    let dir = scratch("errors");
    let bad = dir.join("bad.nl");
    let text = std::fs::read_to_string(fixture("hs071.nl")).unwrap();
    std::fs::write(&bad, text.replacen("o2\t", "o99\t", 1)).unwrap();
    let out = ocp_nlp().arg(&bad).arg("-AMPL").output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown opcode 99") && err.contains("byte"),
        "{err}"
    );
    let out = ocp_nlp()
        .arg(fixture("hs071.nl"))
        .arg("no_such_option=1")
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown option `no_such_option`"));
    let out = ocp_nlp()
        .arg(fixture("hs071.nl"))
        .arg("tol=abc")
        .output()
        .unwrap();
    assert!(!out.status.success());
    let out = ocp_nlp().arg("-v").output().unwrap();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains(env!("CARGO_PKG_VERSION")));
}

#[test]
fn a_failed_read_leaves_no_stale_sol_file() {
    let dir = scratch("stale");
    let nl = dir.join("p.nl");
    std::fs::copy(fixture("hs071.nl"), &nl).unwrap();
    let sol = dir.join("p.sol");
    let out = ocp_nlp().arg(&nl).arg("-AMPL").output().unwrap();
    assert!(out.status.success());
    assert!(sol.exists());
    // The next run's file is cut short: it fails, and the old answer is gone.
    let text = std::fs::read(fixture("hs071.nl")).unwrap();
    std::fs::write(&nl, &text[..text.len() - 3]).unwrap();
    let out = ocp_nlp().arg(&nl).arg("-AMPL").output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(!sol.exists(), "a stale p.sol survived a failed run");
    // No temporary file is left beside the outputs.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
}

#[test]
fn exit_status_flag_gives_the_status_as_the_exit_code() {
    let dir = scratch("exit_status");
    std::fs::copy(fixture("hs113.nl"), dir.join("hs113.nl")).unwrap();
    let stub = dir.join("hs113");
    // AMPL's convention by default: exit 0 at the iteration limit, the status in the .sol.
    let out = ocp_nlp()
        .arg(&stub)
        .args(["-AMPL", "max_iter=2"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        sol_lines(&dir.join("hs113.sol")).last().unwrap(),
        "objno 1 400"
    );
    let out = ocp_nlp()
        .arg(&stub)
        .args(["-AMPL", "max_iter=2", "--exit-status"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(11));
    assert_eq!(
        sol_lines(&dir.join("hs113.sol")).last().unwrap(),
        "objno 1 400"
    );
    let out = ocp_nlp()
        .arg(&stub)
        .args(["-AMPL", "--exit-status"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn output_paths_are_checked_before_the_solve_and_write_failures_have_their_own_code() {
    let dir = scratch("outputs");
    // A typo in the --json directory: refused at once, as a bad command line.
    let out = ocp_nlp()
        .arg(fixture("hs071.nl"))
        .arg("--json")
        .arg(dir.join("no_such_dir").join("out.json"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no_such_dir") && err.contains("does not exist"),
        "{err}"
    );
    assert!(
        String::from_utf8_lossy(&out.stdout).is_empty(),
        "solved anyway"
    );
    // The target cannot be written (it is a directory): exit 3 after the solve, no temporary
    // file left.
    let target = dir.join("out.json");
    std::fs::create_dir_all(target.join("x")).unwrap();
    let out = ocp_nlp()
        .arg(fixture("hs071.nl"))
        .arg("--json")
        .arg(&target)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
}

#[test]
fn a_file_above_the_memory_limit_is_refused_with_the_option_that_raises_it() {
    let out = ocp_nlp()
        .arg(fixture("rosen_chain.nl"))
        .arg("max_memory=64K")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("above the memory limit of 64.0 KiB") && err.contains("max_memory="),
        "{err}"
    );
    let out = ocp_nlp()
        .arg(fixture("rosen_chain.nl"))
        .arg("max_memory=lots")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("expected a size in bytes"));
    let out = ocp_nlp()
        .arg(fixture("rosen_chain.nl"))
        .arg("max_memory=1G")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{out:?}");
}
