//! `omnidrive diff` on two folders of golden files, and `--bless`, on a temporary tree.

mod common;

use std::fs;
use std::path::Path;
use std::process::Output;

use common::text;

fn omnidrive(dir: &Path, args: &[&str]) -> Output {
    common::omnidrive(dir, args, None)
}

fn write(root: &Path, rel: &str, content: &str) {
    let path = root.join(rel);
    fs::create_dir_all(path.parent().unwrap()).unwrap();
    fs::write(path, content).unwrap();
}

const WHEELS: &str = "t,omega_a,omega_b\n0,1,2\n0.1,1.5,2.5\n0.2,2,3\n";

/// `expected/` and `actual/`: one file equal, one with a cell off by 1e-3, one plot whose
/// bytes differ, one file on each side only.
fn tree() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "expected/same.csv", WHEELS);
    write(d, "actual/same.csv", &WHEELS.replace("1.5", "1.50"));
    write(d, "expected/sub/off.csv", WHEELS);
    write(d, "actual/sub/off.csv", &WHEELS.replace("2.5", "2.501"));
    write(d, "expected/sub/plot.svg", "<svg/>");
    write(d, "actual/sub/plot.svg", "<svg />");
    write(d, "expected/gone.csv", WHEELS);
    write(d, "actual/deep/er/new.csv", WHEELS);
    dir
}

#[test]
fn folders_pair_files_by_relative_path_one_line_each_and_a_total() {
    let dir = tree();
    let out = omnidrive(dir.path(), &["diff", "expected", "actual"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let want = "\
deep/er/new.csv: only in the actual folder
gone.csv: only in the expected folder
same.csv: equal (9 cells)
sub/off.csv: 1 of 9 cells differ, the first at line 3, column 'omega_b' (|a - e| = 0.001)
sub/plot.svg: bytes differ
4 of 5 files differ
";
    assert_eq!(text(&out.stdout), want);
    // A per-column tolerance accepts the cell; the other differences remain.
    let out = omnidrive(
        dir.path(),
        &["diff", "expected", "actual", "--tol", "omega_b=1e-3"],
    );
    assert!(
        text(&out.stdout).contains("sub/off.csv: equal (9 cells)"),
        "{}",
        text(&out.stdout)
    );
    assert!(text(&out.stdout).ends_with("3 of 5 files differ\n"));
    // The same folder on both sides is equal.
    let out = omnidrive(dir.path(), &["diff", "expected", "expected"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(text(&out.stdout).ends_with("0 of 4 files differ\n"));
}

#[test]
fn folder_options_naming_no_column_of_any_table_are_usage_errors() {
    let dir = tree();
    let out = omnidrive(dir.path(), &["diff", "expected", "actual", "--tol", "z=1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("--tol names 'z', a column no table of either folder has"),
        "{}",
        text(&out.stderr)
    );
    let out = omnidrive(dir.path(), &["diff", "expected", "actual/same.csv"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("expected: is a folder, and actual/same.csv is not"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn bless_writes_the_differing_and_new_files_and_names_each() {
    let dir = tree();
    let d = dir.path();
    let out = omnidrive(d, &["diff", "expected", "actual", "--bless"]);
    // Only gone.csv is left different: the actual folder lacks it, and bless deletes nothing.
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    for name in ["deep/er/new.csv", "sub/off.csv", "sub/plot.svg"] {
        let line = format!("blessed expected/{name} (from actual/{name})");
        assert!(err.contains(&line), "{line} in {err}");
        let blessed = fs::read(d.join("expected").join(name)).unwrap();
        assert_eq!(blessed, fs::read(d.join("actual").join(name)).unwrap());
    }
    assert_eq!(err.matches("blessed").count(), 3, "{err}");
    // An equal file is not rewritten: the expected text stays as it was.
    assert_eq!(
        fs::read_to_string(d.join("expected/same.csv")).unwrap(),
        WHEELS
    );
    assert!(d.join("expected/gone.csv").exists());
    // No temporary file is left beside the blessed ones.
    let left: Vec<_> = fs::read_dir(d.join("expected/sub"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
    fs::remove_file(d.join("expected/gone.csv")).unwrap();
    let out = omnidrive(d, &["diff", "expected", "actual"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    // Without --bless nothing is written.
    write(d, "actual/sub/off.csv", WHEELS);
    let out = omnidrive(d, &["diff", "expected", "actual", "-q"]);
    assert_eq!(out.status.code(), Some(1));
    assert_ne!(
        fs::read_to_string(d.join("expected/sub/off.csv")).unwrap(),
        WHEELS
    );
}

#[test]
fn bless_of_two_files_and_its_refusal_on_standard_input() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "e.csv", WHEELS);
    write(d, "a.csv", &WHEELS.replace("2.5", "9"));
    let out = omnidrive(d, &["diff", "e.csv", "a.csv", "--bless"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("1 of 9 cells differ"));
    assert!(text(&out.stderr).contains("blessed e.csv (from a.csv)"));
    assert_eq!(
        fs::read_to_string(d.join("e.csv")).unwrap(),
        WHEELS.replace("2.5", "9")
    );
    let out = omnidrive(d, &["diff", "e.csv", "-", "--bless"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--bless writes the actual file"));
}

/// Guards the time column against being dropped by `--columns`.
#[test]
fn columns_keep_time_unless_no_time() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(d, "e.csv", WHEELS);
    write(d, "a.csv", &WHEELS.replace("0.2,", "0.25,"));
    let out = omnidrive(d, &["diff", "e.csv", "a.csv", "--columns", "omega_a"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stdout).starts_with("line 4, column 't': expected 0.2, actual 0.25"),
        "{}",
        text(&out.stdout)
    );
    let out = omnidrive(
        d,
        &[
            "diff",
            "e.csv",
            "a.csv",
            "--columns",
            "omega_a",
            "--no-time",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    let out = omnidrive(
        d,
        &["diff", "e.csv", "a.csv", "--columns", "t", "--no-time"],
    );
    assert_eq!(out.status.code(), Some(2));
}
