//! Issue 20: retime's answer at the edges: the optimum at every output rate, the margin kept as
//! `check` judges the rows written, never slower than a timing `check` already passes, the
//! margin not applied to what no timing changes, and distinct poses kept however close.

mod common;

use std::path::Path;

use common::{omnidrive, root, text};

/// Writes `contents` to `dir/name` and returns its path as text.
fn write(dir: &Path, name: &str, contents: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path.display().to_string()
}

fn robot(name: &str) -> String {
    root().join("robots").join(name).display().to_string()
}

/// Runs retime with `args`, asserting success; (the rows written, the summary line).
fn retime(dir: &Path, args: &[&str]) -> (String, String) {
    let mut all = vec!["retime"];
    all.extend_from_slice(args);
    let out = omnidrive(dir, &all, None);
    let stderr = text(&out.stderr);
    assert!(out.status.success(), "retime {args:?}: {stderr}");
    (text(&out.stdout), stderr)
}

/// The duration (last t) of a timed `t,x,y,phi` text.
fn duration(rows: &str) -> f64 {
    let (_, rows) = common::parse_csv(rows);
    rows[rows.len() - 1][0] - rows[0][0]
}

/// `check --json` of `rows` for `robot`: (within limits, the highest peak ratio of any limit).
fn check(dir: &Path, robot: &str, rows: &str) -> (bool, f64) {
    let path = write(dir, "timed.csv", rows);
    let out = omnidrive(dir, &["check", "--robot", robot, &path, "--json"], None);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", text(&out.stderr)));
    let mut peak = 0.0f64;
    for wheel in json["wheels"].as_array().unwrap() {
        for limit in wheel["limits"].as_array().unwrap() {
            peak = peak.max(limit["peak_ratio"].as_f64().unwrap());
        }
    }
    (json["within_limits"].as_bool().unwrap(), peak)
}

/// The README's figure eight at 401 poses in `dir`.
fn eight(dir: &Path) -> String {
    let path = dir.join("eight.csv");
    common::write_eight(&path);
    path.display().to_string()
}

/// The share of the path where some limit binds, from the summary line.
fn bound_share(summary: &str) -> f64 {
    let at = summary.find("a limit binds on ").expect(summary) + "a limit binds on ".len();
    let rest = &summary[at..];
    rest[..rest.find(' ').unwrap()].parse::<f64>().unwrap() / 100.0
}

/// X-drive on the figure eight: at the poses, at 100 Hz and at 1 kHz the durations agree
/// (a finer rate is never more than 0.1 % slower: the one C2 geometry and the internal grid do
/// not depend on the output), a limit binds on at least 85 % of the path, and check passes each.
#[test]
fn a_finer_output_rate_is_never_slower_and_the_limits_bind() {
    let dir = tempfile::tempdir().unwrap();
    let path = eight(dir.path());
    let omni4 = robot("omni4.yaml");
    let mut durations = Vec::new();
    for rate in [None, Some("100"), Some("1000")] {
        let mut args = vec!["--robot", &omni4, &path, "--margin", "0"];
        if let Some(r) = rate {
            args.extend(["--rate", r]);
        }
        let (rows, summary) = retime(dir.path(), &args);
        assert!(bound_share(&summary) >= 0.85, "{rate:?}: {summary}");
        let (ok, peak) = check(dir.path(), &omni4, &rows);
        assert!(ok && peak <= 1.0, "{rate:?}: peak {peak}");
        durations.push(duration(&rows));
    }
    for w in durations.windows(2) {
        assert!(w[1] <= w[0] * 1.001, "{durations:?}");
    }
    // The optimum of these limits (an independent TOPP reference on a fine grid, issue 20's
    // benchmark) is about 7.04 s; before this issue the poses gave 7.154 s and 1 kHz 7.412 s.
    assert!(durations.iter().all(|&d| d < 7.08), "{durations:?}");
}

/// `--margin M`: the rows written reach 1 − M of the binding limit as `check` judges them, to
/// a thousandth of the margin, and no more (before: 96.2 % at `--margin 0.1`).
#[test]
fn the_margin_is_kept_as_check_judges_the_rows_written() {
    let dir = tempfile::tempdir().unwrap();
    let path = eight(dir.path());
    for name in ["omni4.yaml", "omni4_dc.yaml"] {
        let robot = robot(name);
        for margin in [0.1, 0.005] {
            for rate in [None, Some("400")] {
                let m = margin.to_string();
                let mut args = vec!["--robot", &robot, &path, "--margin", &m];
                if let Some(r) = rate {
                    args.extend(["--rate", r]);
                }
                let (rows, summary) = retime(dir.path(), &args);
                let (ok, peak) = check(dir.path(), &robot, &rows);
                let aim = 1.0 - margin;
                assert!(ok, "{name} {margin} {rate:?}");
                assert!(
                    peak <= aim + 0.001 * margin + 1e-9 && peak >= aim - 0.01,
                    "{name} margin {margin} {rate:?}: check's peak {peak}; {summary}"
                );
                assert!(
                    summary.contains(&format!("highest {:.2} %", 100.0 * peak)),
                    "{summary}"
                );
            }
        }
    }
}

/// An X-drive whose centre of mass sits `cx` ahead of its centre, with traction.
fn heavy_front(cx: f64) -> String {
    let wheels = [(-45, 45), (45, 135), (135, 225), (-135, -45)]
        .map(|(theta, alpha)| {
            format!("  - {{radius: 0.05, distance: 0.26, theta: {theta}, alpha: {alpha}}}\n")
        })
        .concat();
    format!(
        "model: omni\nangle_unit: deg\nmass: 14\nwheel_friction: 0.9\ncenter_of_mass: [{cx}, 0]\nwheels:\n{wheels}"
    )
}

/// The slow figure eight of the attacker's pass (40 s, 10 Hz).
fn slow_eight(dir: &Path) -> String {
    let path = dir.join("slow.csv");
    let out = omnidrive(
        dir,
        &[
            "gen",
            "lemniscate",
            "--radius",
            "1.5",
            "--duration",
            "40",
            "--rate",
            "10",
            "--heading",
            "tangent",
            "-o",
            path.to_str().unwrap(),
        ],
        None,
    );
    assert!(out.status.success());
    path.display().to_string()
}

/// Finding 1: a path `check` passes as it is timed is retimed, never slower than that timing
/// (it exited 2: "no timing keeps the limits at sample 177").
#[test]
fn retime_is_never_slower_than_a_timing_check_passes() {
    let dir = tempfile::tempdir().unwrap();
    let robot = write(dir.path(), "front.yaml", &heavy_front(0.17));
    let path = slow_eight(dir.path());
    let input = std::fs::read_to_string(&path).unwrap();
    assert!(
        check(dir.path(), &robot, &input).0,
        "check passes the input"
    );
    let (rows, _) = retime(dir.path(), &["--robot", &robot, &path]);
    assert!(duration(&rows) <= duration(&input), "{}", duration(&rows));
    assert!(check(dir.path(), &robot, &rows).0);
}

/// Finding 2: with the centre of mass 0.183 m ahead a wheel keeps 0.46 % of its fair load at
/// rest, less than the default margin's 0.5 %: no timing changes that, so the margin does not
/// apply to it and the path is retimed (it was refused as "broken even at rest").
#[test]
fn what_no_timing_changes_is_not_subject_to_the_margin() {
    let dir = tempfile::tempdir().unwrap();
    let robot = write(dir.path(), "front.yaml", &heavy_front(0.183));
    let path = slow_eight(dir.path());
    let (rows, summary) = retime(dir.path(), &["--robot", &robot, &path]);
    let (ok, peak) = check(dir.path(), &robot, &rows);
    assert!(ok, "{summary}");
    // The lift at rest, 1 − 0.0046: above the aim, and within a part in 10⁴ of the fair load.
    assert!(peak > 0.995 && peak < 0.9955 + 1e-4, "{peak}");
}

/// Finding 11: poses a few ulps apart are distinct poses and are written; only a repeat is
/// dropped, and the summary says how many (a 1e-12 m line was "every pose is the same").
#[test]
fn distinct_poses_are_kept_however_close_and_repeats_are_counted() {
    let dir = tempfile::tempdir().unwrap();
    let omni4 = robot("omni4.yaml");
    let tiny = write(
        dir.path(),
        "tiny.csv",
        "t,x,y,phi\n0,0,0,0\n1,5e-13,0,0\n2,1e-12,0,0\n",
    );
    let (rows, summary) = retime(dir.path(), &["--robot", &omni4, &tiny]);
    assert_eq!(rows.lines().count(), 4, "{rows}");
    assert!(!summary.contains("dropped"), "{summary}");
    let mut text = String::from("t,x,y,phi\n0,1.5,0,0\n0.1,1.5000000000000036,0,0\n");
    text += "0.2,1.5000000000000036,0,0\n";
    for k in 3..50 {
        text += &format!("{},{},0,0\n", 0.1 * k as f64, 1.5 + 0.01 * (k - 2) as f64);
    }
    let close = write(dir.path(), "close.csv", &text);
    let (rows, summary) = retime(dir.path(), &["--robot", &omni4, &close]);
    assert_eq!(rows.lines().count(), 1 + 49, "{summary}");
    assert!(summary.contains("; 1 poses dropped (repeats"), "{summary}");
    assert!(check(dir.path(), &omni4, &rows).0);
}
