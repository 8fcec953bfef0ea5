//! Writing the app's outputs: one place that names the path in every I/O error. Every file
//! is written to a temporary file beside it and renamed into place, so a killed run leaves
//! either the old file or the new one, never a torn one; a report directory is built beside
//! its destination and swapped in at the end ([`replace_dir`]); output paths are checked
//! before the work that fills them ([`check_output_file`]).

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{Result, ThesisError};

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ThesisError + '_ {
    move |source| ThesisError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// An output path found unusable before the work: nothing was computed yet.
fn bad_output(path: &Path) -> impl FnOnce(std::io::Error) -> ThesisError + '_ {
    move |source| ThesisError::OutputPath {
        path: path.to_path_buf(),
        source,
    }
}

/// `path` with its file name turned into the hidden sibling `.NAME.TAG-PID`.
fn sibling(path: &Path, tag: &str) -> PathBuf {
    let name = path
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.{tag}-{}", std::process::id()))
}

/// Creates `dir` and its parents.
pub fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(io(dir))
}

/// Writes `text` to `path` through a temporary file beside it and a rename.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    let tmp = sibling(path, "tmp");
    if let Err(e) = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path)) {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(path)(e));
    }
    Ok(())
}

/// Writes `value` to `path` as pretty-printed JSON (through a temporary file and a rename).
pub fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    write_text(path, &serde_json::to_string_pretty(value)?)
}

/// Checks, before a run, that a file can be written at `path`: its directory exists and is
/// writable (probed with a temporary file, removed again) and `path` is not a directory.
pub fn check_output_file(path: &Path) -> Result<()> {
    if path.is_dir() {
        return Err(bad_output(path)(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "is a directory; give a file name",
        )));
    }
    let probe = sibling(path, "probe");
    std::fs::write(&probe, b"").map_err(bad_output(path))?;
    std::fs::remove_file(&probe).map_err(bad_output(path))
}

/// Creates the plot directory `dir` before a run and checks that it is writable.
pub fn check_output_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(bad_output(dir))?;
    check_output_file(&dir.join("plot"))
}

/// Checks, before a run, that the optional output file can be written (see
/// [`check_output_file`]).
pub fn check_output(path: Option<&Path>) -> Result<()> {
    path.map_or(Ok(()), check_output_file)
}

/// Fills `dir` as `build` does, but builds it in a temporary directory beside `dir` and swaps
/// it in only when `build` succeeds: a failed or killed run leaves the old `dir` whole (and
/// the new files in the hidden `.DIR.tmp-PID`, removed on failure), a finished one leaves only
/// the new files.
///
/// What a killed run left beside `dir` is cleared first ([`recover_leftovers`]): a kill during
/// the swap itself (between its two renames) leaves the old report as `.DIR.old-PID` and no
/// `DIR`, and the next run puts it back before building. `dir` must end in a name (not `.`,
/// `..` or `/`).
pub fn replace_dir<T>(dir: &Path, build: impl FnOnce(&Path) -> Result<T>) -> Result<T> {
    if dir.file_name().is_none() {
        return Err(ThesisError::InvalidArgument {
            what: "the output directory",
            expected: "a path ending in a directory name (not `.`, `..` or `/`)",
            got: dir.display().to_string(),
        });
    }
    if let Some(parent) = dir.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(bad_output(parent))?;
    }
    if dir.exists() && !dir.is_dir() {
        return Err(bad_output(dir)(std::io::Error::new(
            std::io::ErrorKind::NotADirectory,
            "exists and is not a directory; give a directory",
        )));
    }
    recover_leftovers(dir)?;
    let tmp = sibling(dir, "tmp");
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp).map_err(bad_output(&tmp))?;
    }
    std::fs::create_dir_all(&tmp).map_err(bad_output(&tmp))?;
    let value = match build(&tmp) {
        Ok(v) => v,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp);
            return Err(e);
        }
    };
    // Swap: the old report moves aside whole, the new one takes its name, the old one goes.
    let old = sibling(dir, "old");
    if dir.exists() {
        if old.exists() {
            std::fs::remove_dir_all(&old).map_err(io(&old))?;
        }
        std::fs::rename(dir, &old).map_err(io(dir))?;
    }
    if let Err(e) = std::fs::rename(&tmp, dir) {
        let _ = std::fs::rename(&old, dir);
        return Err(io(dir)(e));
    }
    if old.exists() {
        std::fs::remove_dir_all(&old).map_err(io(&old))?;
    }
    Ok(value)
}

/// Clears what killed runs of [`replace_dir`] left beside `dir`: an old report
/// `.DIR.old-PID` goes back to `DIR` when `DIR` is missing (the run was killed between the
/// swap's two renames) and is removed otherwise; a half-built `.DIR.tmp-PID` is removed.
/// Leftovers of a process still running (a parallel run into the same directory) are left
/// alone; where process ids cannot be checked (no `/proc`), nothing is touched.
pub fn recover_leftovers(dir: &Path) -> Result<()> {
    let (Some(name), Some(parent)) = (dir.file_name(), dir.parent()) else {
        return Ok(());
    };
    let parent = if parent.as_os_str().is_empty() {
        Path::new(".")
    } else {
        parent
    };
    let proc = Path::new("/proc");
    if !proc.is_dir() || !parent.is_dir() {
        return Ok(());
    }
    let name = name.to_string_lossy();
    let mut olds = Vec::new();
    for entry in std::fs::read_dir(parent).map_err(bad_output(parent))? {
        let path = entry.map_err(bad_output(parent))?.path();
        let file = path.file_name().unwrap_or_default().to_string_lossy();
        let Some(rest) = file.strip_prefix(&format!(".{name}.")) else {
            continue;
        };
        let Some((tag, pid)) = rest.split_once('-') else {
            continue;
        };
        let Ok(pid) = pid.parse::<u32>() else {
            continue;
        };
        if pid == std::process::id() || proc.join(pid.to_string()).exists() {
            continue;
        }
        match tag {
            "old" => olds.push(path),
            "tmp" => std::fs::remove_dir_all(&path).map_err(bad_output(&path))?,
            _ => {}
        }
    }
    // The newest old report is the last good one.
    olds.sort_by_key(|p| std::fs::metadata(p).and_then(|m| m.modified()).ok());
    if !dir.exists() {
        if let Some(last) = olds.pop() {
            std::fs::rename(&last, dir).map_err(bad_output(dir))?;
        }
    }
    for old in olds {
        std::fs::remove_dir_all(&old).map_err(bad_output(&old))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("thesis_files_{name}_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_new_report_replaces_the_old_one_whole() {
        let root = scratch("swap");
        let out = root.join("report");
        create_dir(&out).unwrap();
        write_text(&out.join("old_only.json"), "old").unwrap();
        write_text(&out.join("index.md"), "old").unwrap();
        // A run that fails part-way (as a kill would) leaves the old report untouched.
        let failed: Result<()> = replace_dir(&out, |tmp| {
            write_text(&tmp.join("index.md"), "half")?;
            Err(ThesisError::MissingTrajectory("x".into()))
        });
        assert!(failed.is_err());
        assert_eq!(names(&out), ["index.md", "old_only.json"]);
        assert_eq!(
            std::fs::read_to_string(out.join("index.md")).unwrap(),
            "old"
        );
        // A finished run leaves only its own files (before, old and new files mixed in DIR).
        replace_dir(&out, |tmp| write_text(&tmp.join("index.md"), "new")).unwrap();
        assert_eq!(names(&out), ["index.md"]);
        assert_eq!(
            std::fs::read_to_string(out.join("index.md")).unwrap(),
            "new"
        );
        assert_eq!(names(&root), ["report"], "no temporary directory left");
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_report_left_aside_by_a_killed_swap_is_put_back() {
        let root = scratch("recover");
        let out = root.join("report");
        // A run killed between the swap's renames: the old report aside, no `report`, and a
        // half-built directory of another dead run. Process id 4294967295 does not exist.
        let aside = root.join(".report.old-4294967295");
        create_dir(&aside).unwrap();
        write_text(&aside.join("index.md"), "last good").unwrap();
        create_dir(&root.join(".report.tmp-4294967295")).unwrap();
        let failed: Result<()> =
            replace_dir(&out, |_| Err(ThesisError::MissingTrajectory("x".into())));
        assert!(failed.is_err());
        assert_eq!(
            names(&root),
            ["report"],
            "the old report is back, nothing else"
        );
        assert_eq!(
            std::fs::read_to_string(out.join("index.md")).unwrap(),
            "last good"
        );
        // With `report` present, an old report left aside is just removed.
        create_dir(&aside).unwrap();
        replace_dir(&out, |tmp| write_text(&tmp.join("index.md"), "new")).unwrap();
        assert_eq!(names(&root), ["report"]);
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn files_are_written_whole_through_a_rename() {
        let root = scratch("write");
        let f = root.join("r.json");
        write_json(&f, &vec![1, 2, 3]).unwrap();
        write_json(&f, &vec![4]).unwrap();
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "[\n  4\n]");
        assert_eq!(names(&root), ["r.json"], "no temporary file left");
        // A file that cannot be written is an error naming it, and leaves no temporary file.
        let e = write_text(&root.join("missing").join("x.json"), "x").unwrap_err();
        assert!(e.to_string().contains("missing"), "{e}");
        assert!(check_output_file(&root.join("missing").join("x.json")).is_err());
        assert!(check_output_file(&root).is_err(), "a directory");
        check_output_file(&root.join("ok.json")).unwrap();
        assert_eq!(names(&root), ["r.json"]);
        std::fs::remove_dir_all(&root).unwrap();
    }
}
