//! `omnidrive plot` draws every limit that decides the answer, read back from the SVG: the
//! traction envelope ±μ·N_i where the robot has `wheel_friction`, the motor's free speed,
//! readable ticks on a constant panel, a title naming the robot when reading standard input,
//! and limit labels where no curve passes.

mod common;

use common::*;
use std::fs;

/// One `<text>` of the SVG: its top-left corner, its font size (px) and its text.
#[derive(Debug, Clone)]
struct Text {
    x: f64,
    y: f64,
    size: f64,
    text: String,
}

/// One `<polyline>`: its stroke colour and width, and its points.
#[derive(Debug, Clone)]
struct Line {
    stroke: String,
    width: String,
    points: Vec<(f64, f64)>,
}

/// The value of `name="…"` in a tag.
fn attribute<'a>(tag: &'a str, name: &str) -> &'a str {
    let key = format!("{name}=\"");
    let at = if tag.starts_with(&key) {
        key.len()
    } else {
        tag.find(&format!(" {key}")).expect(name) + key.len() + 1
    };
    &tag[at..at + tag[at..].find('"').unwrap()]
}

fn texts(svg: &str) -> Vec<Text> {
    svg.split("<text ")
        .skip(1)
        .map(|part| {
            let tag = &part[..part.find('>').unwrap()];
            let body = &part[part.find('>').unwrap() + 1..part.find("</text>").unwrap()];
            Text {
                x: attribute(tag, "x").parse().unwrap(),
                y: attribute(tag, "y").parse().unwrap(),
                size: attribute(tag, "font-size").parse().unwrap(),
                text: body.trim().to_string(),
            }
        })
        .collect()
}

fn lines(svg: &str) -> Vec<Line> {
    svg.split("<polyline ")
        .skip(1)
        .map(|part| {
            let tag = &part[..part.find("/>").unwrap()];
            let points = attribute(tag, "points")
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            Line {
                stroke: attribute(tag, "stroke").to_string(),
                width: attribute(tag, "stroke-width").to_string(),
                points,
            }
        })
        .collect()
}

/// The rows (px) of the panel titled `title`: from its caption to the next panel's caption.
fn panel(svg: &str, title: &str) -> (f64, f64) {
    let captions: Vec<Text> = texts(svg)
        .into_iter()
        .filter(|t| t.x == 500.0)
        .skip(1) // the plot's own title
        .collect();
    let k = captions
        .iter()
        .position(|t| t.text == title)
        .unwrap_or_else(|| panic!("no panel {title:?}"));
    let end = captions.get(k + 1).map_or(f64::INFINITY, |t| t.y);
    (captions[k].y, end)
}

/// The y axis' tick labels of a panel: (value, row of its middle), top to bottom.
fn ticks(svg: &str, (top, bottom): (f64, f64)) -> Vec<(String, f64)> {
    let ticks = svg
        .split("<text ")
        .skip(1)
        .filter(|part| part.contains("text-anchor=\"end\""))
        .map(|part| {
            let tag = &part[..part.find('>').unwrap()];
            let body = &part[part.find('>').unwrap() + 1..part.find("</text>").unwrap()];
            let y: f64 = attribute(tag, "y").parse().unwrap();
            (body.trim().to_string(), y)
        })
        .filter(|(_, y)| *y > top && *y < bottom);
    let mut ticks: Vec<(String, f64)> = ticks.collect();
    ticks.sort_by(|a, b| a.1.total_cmp(&b.1));
    ticks
}

/// The pixel row of `value` on a panel, from its tick labels (a linear axis).
fn row_of(svg: &str, rows: (f64, f64), value: f64) -> f64 {
    let ticks = ticks(svg, rows);
    let (a, b) = (&ticks[0], &ticks[ticks.len() - 1]);
    let (va, vb) = (a.0.parse::<f64>().unwrap(), b.0.parse::<f64>().unwrap());
    a.1 + (value - va) * (b.1 - a.1) / (vb - va)
}

/// Whether the polyline segment from `a` to `b` passes through the box (x0, y0, x1, y1).
fn crosses((x0, y0, x1, y1): (f64, f64, f64, f64), a: (f64, f64), b: (f64, f64)) -> bool {
    // Sampled finely enough for pixel boxes: the segments are at most a panel long.
    (0..=2000).any(|k| {
        let s = k as f64 / 2000.0;
        let (x, y) = (a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1));
        x >= x0 && x <= x1 && y >= y0 && y <= y1
    })
}

/// The box a label's glyphs take: an em high below its top, 0.65 em per character (wider than
/// a sans-serif font's digits and letters).
fn glyphs(t: &Text) -> (f64, f64, f64, f64) {
    let width = 0.65 * t.size * t.text.chars().count() as f64;
    (t.x, t.y, t.x + width, t.y + t.size)
}

/// The SVG `plot` writes for `args` in `dir` (standard output).
fn plotted(dir: &std::path::Path, args: &[&str], stdin: Option<&[u8]>) -> String {
    let out = omnidrive(dir, args, stdin);
    assert!(out.status.success(), "{}", text(&out.stderr));
    text(&out.stdout)
}

/// A folder with the README's figure eight converted for `robot` with every column, as
/// `wheels.csv`, and the robot's file as `robot.yaml` after `edit`.
fn converted(robot: &str, edit: impl Fn(String) -> String) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let yaml = std::fs::read_to_string(root().join("robots").join(robot)).unwrap();
    std::fs::write(dir.path().join("robot.yaml"), edit(yaml)).unwrap();
    write_eight(&dir.path().join("eight.csv"));
    let args = [
        "convert",
        "--robot",
        "robot.yaml",
        "eight.csv",
        "--emit",
        "state,electrical,loads",
        "-o",
        "wheels.csv",
    ];
    let out = omnidrive(dir.path(), &args, None);
    assert!(out.status.success(), "{}", text(&out.stderr));
    dir
}

/// The grey dashed lines of the limits within `rows`, as the pixel rows they run along.
fn limit_rows(svg: &str, (top, bottom): (f64, f64), colour: &str) -> Vec<f64> {
    lines(svg)
        .into_iter()
        .filter(|l| l.stroke == colour && l.width == "1")
        .filter(|l| l.points.iter().all(|p| p.1 > top && p.1 < bottom))
        .filter(|l| l.points.iter().all(|p| p.1 == l.points[0].1))
        .map(|l| l.points[0].1)
        .collect()
}

const GREY: &str = "#5A5A5A";

#[test]
fn the_traction_envelope_is_drawn_where_the_robot_gives_wheel_friction() {
    // omni4_dc: μ = 0.9 and every wheel on M·g/4 (no centre of mass given), so one envelope
    // at ±0.9·14·9.80665/4 N, grey like the other limits.
    let dir = converted("omni4_dc.yaml", |y| y);
    let svg = plotted(
        dir.path(),
        &["plot", "--robot", "robot.yaml", "wheels.csv"],
        None,
    );
    assert!(
        texts(&svg).iter().any(|t| t.text == "±μ·N"),
        "its legend entry"
    );
    let rows = panel(&svg, "Traction");
    let grip = 0.9 * 14.0 * 9.80665 / 4.0;
    let drawn = limit_rows(&svg, rows, GREY);
    for want in [row_of(&svg, rows, grip), row_of(&svg, rows, -grip)] {
        assert!(
            drawn.iter().any(|r| (r - want).abs() <= 1.0),
            "no envelope at row {want} among {drawn:?}"
        );
    }
    // Without wheel_friction: neither the envelope nor its entry.
    let dir = converted("omni4_dc.yaml", |y| y.replace("wheel_friction: 0.9", ""));
    let svg = plotted(
        dir.path(),
        &["plot", "--robot", "robot.yaml", "wheels.csv"],
        None,
    );
    assert!(!svg.contains("±μ·N"));
    assert!(limit_rows(&svg, panel(&svg, "Traction"), GREY).is_empty());
}

#[test]
fn each_wheel_on_its_own_load_gets_its_envelope_in_its_colour() {
    // mecanum_frc: the centre of mass off the middle and high: four different loads.
    let robot = root().join("robots/mecanum_frc.yaml").display().to_string();
    let traj = root()
        .join("trajectories/frc_mecanum_example.traj")
        .display()
        .to_string();
    let svg = plotted(root(), &["plot", "--robot", &robot, &traj], None);
    let (top, bottom) = panel(&svg, "Traction");
    assert!(svg.contains("±μ·N"));
    // The thin (1 px) dashes in each wheel's colour, the tab10 palette in the file's order.
    for colour in ["#1F77B4", "#FF7F0E", "#2CA02C", "#D62728"] {
        let pieces = lines(&svg)
            .into_iter()
            .filter(|l| l.stroke == colour && l.width == "1")
            .filter(|l| l.points.iter().all(|p| p.1 > top && p.1 < bottom))
            .count();
        assert!(pieces > 20, "{colour}: {pieces} dashes of an envelope");
    }
}

#[test]
fn the_motors_free_speed_is_drawn_and_labelled_on_the_speed_panel() {
    // omni4_dc's motor: 30 rad/s free at 12 V through 1:1.
    let dir = converted("omni4_dc.yaml", |y| y);
    let svg = plotted(
        dir.path(),
        &["plot", "--robot", "robot.yaml", "wheels.csv"],
        None,
    );
    assert!(texts(&svg).iter().any(|t| t.text == "free speed ±30"));
    let rows = panel(&svg, "Wheel speeds");
    let drawn = limit_rows(&svg, rows, GREY);
    for want in [row_of(&svg, rows, 30.0), row_of(&svg, rows, -30.0)] {
        assert!(
            drawn.iter().any(|r| (r - want).abs() <= 1.0),
            "no free-speed line at row {want} among {drawn:?}"
        );
    }
    // A robot without motors has none.
    let dir = tempfile::tempdir().unwrap();
    let csv = "t,omega_a,omega_b,omega_c\n0,0,0,0\n1,1,2,3\n";
    let robot = root().join("robots/mecanum.yaml").display().to_string();
    let svg = plotted(
        dir.path(),
        &["plot", "--robot", &robot],
        Some(csv.as_bytes()),
    );
    assert!(svg.contains("Wheel speeds") && !svg.contains("free speed"));
}

#[test]
fn a_constant_panel_has_distinct_readable_ticks() {
    // omni4_dc has no load model: every normal load is M·g/4 = 34.3232750 N along the path;
    // and a hand-written constant column far from 0.
    let dir = converted("omni4_dc.yaml", |y| y);
    let eight = plotted(dir.path(), &["plot", "wheels.csv"], None);
    let csv = "t,omega_a\n0,34.323275\n1,34.323275\n2,34.323275\n";
    let constant = plotted(dir.path(), &["plot"], Some(csv.as_bytes()));
    for (svg, title) in [(&eight, "Normal loads"), (&constant, "Wheel speeds")] {
        let ticks = ticks(svg, panel(svg, title));
        assert!(ticks.len() >= 3, "{title}: {ticks:?}");
        let values: Vec<f64> = ticks.iter().map(|t| t.0.parse().unwrap()).collect();
        for pair in values.windows(2) {
            assert!(pair[0] > pair[1], "{title}: ticks not distinct: {ticks:?}");
        }
        // Readable: a few digits each, evenly spaced.
        assert!(ticks.iter().all(|t| t.0.len() <= 5), "{title}: {ticks:?}");
        let step = values[0] - values[1];
        for pair in values.windows(2) {
            assert!(
                ((pair[0] - pair[1]) - step).abs() < 1e-9,
                "{title}: {ticks:?}"
            );
        }
        // The value is within the axis, near its middle.
        assert!(
            values[values.len() - 1] < 34.32 && values[0] > 34.33,
            "{ticks:?}"
        );
    }
}

#[test]
fn a_plot_of_standard_input_is_titled_by_the_robots_name_and_file() {
    let dir = converted("omni4_dc.yaml", |y| y);
    let csv = std::fs::read(dir.path().join("wheels.csv")).unwrap();
    let title = |args: &[&str], stdin: Option<&[u8]>| {
        texts(&plotted(dir.path(), args, stdin))[0].text.clone()
    };
    assert_eq!(
        title(&["plot", "--robot", "robot.yaml"], Some(&csv)),
        "standard input, robot x-drive-dc (robot.yaml)"
    );
    let unnamed = std::fs::read_to_string(dir.path().join("robot.yaml"))
        .unwrap()
        .replace("name: x-drive-dc", "");
    std::fs::write(dir.path().join("unnamed.yaml"), unnamed).unwrap();
    assert_eq!(
        title(&["plot", "--robot", "unnamed.yaml", "-"], Some(&csv)),
        "standard input, robot unnamed.yaml"
    );
    assert_eq!(title(&["plot"], Some(&csv)), "standard input");
    // A file keeps its name; --title wins.
    assert_eq!(
        title(&["plot", "--robot", "robot.yaml", "wheels.csv"], None),
        "wheels.csv"
    );
    assert_eq!(title(&["plot", "--title", "T"], Some(&csv)), "T");
}

/// Every limit label of `svg` (the texts naming a limit and its value) lies where no
/// polyline passes, off every other label and off the legends.
fn assert_labels_clear(svg: &str, labels: &[&str]) {
    let texts = texts(svg);
    let found: Vec<&Text> = texts
        .iter()
        .filter(|t| labels.iter().any(|l| t.text.starts_with(l)))
        .collect();
    assert!(!found.is_empty(), "no labels {labels:?}");
    let legends: Vec<(f64, f64, f64, f64)> = svg
        .split("<rect ")
        .skip(1)
        .map(|part| &part[..part.find("/>").unwrap()])
        .filter(|tag| tag.contains("stroke=\"#A0A0A0\""))
        .map(|tag| {
            let v = |n| attribute(tag, n).parse::<f64>().unwrap();
            (v("x"), v("y"), v("x") + v("width"), v("y") + v("height"))
        })
        .collect();
    let lines = lines(svg);
    let apart = |a: (f64, f64, f64, f64), b: (f64, f64, f64, f64)| {
        a.2 < b.0 || b.2 < a.0 || a.3 < b.1 || b.3 < a.1
    };
    for (k, t) in found.iter().enumerate() {
        let r = glyphs(t);
        for l in &lines {
            for pair in l.points.windows(2) {
                assert!(
                    !crosses(r, pair[0], pair[1]),
                    "{:?} at {r:?} covers a {} line at {pair:?}",
                    t.text,
                    l.stroke
                );
            }
        }
        for other in &found[k + 1..] {
            assert!(
                apart(r, glyphs(other)),
                "{:?} over {:?}",
                t.text,
                other.text
            );
        }
        for legend in &legends {
            assert!(apart(r, *legend), "{:?} under a legend", t.text);
        }
    }
}

#[test]
fn limit_labels_lie_where_no_curve_passes() {
    // The README's figure eight on omni4_dc: the voltage at +12 V and −12 V for long stretches.
    let dir = converted("omni4_dc.yaml", |y| y);
    let svg = plotted(
        dir.path(),
        &["plot", "--robot", "robot.yaml", "wheels.csv"],
        None,
    );
    assert_labels_clear(&svg, &["battery ±", "free speed ±"]);
    // omni4: max_speed, the free speed, max_torque and the current limit, with wheel speeds
    // written to run just above the limit (where a label on the line's left would sit) for
    // most of the time, and a torque that stays on its limit.
    let mut csv = String::from("t,omega_a,omega_b,torque_a,current_a\n");
    for k in 0..=400 {
        let t = k as f64 * 0.025;
        let a = if t < 8.0 { 33.0 } else { 0.0 };
        let b = -30.5 + t;
        csv += &format!("{t},{a},{b},0.9,{}\n", 40.0 * (t * 3.0).sin());
    }
    let robot = root().join("robots/omni4.yaml").display().to_string();
    let svg = plotted(
        dir.path(),
        &["plot", "--robot", &robot],
        Some(csv.as_bytes()),
    );
    assert_labels_clear(
        &svg,
        &[
            "max_speed ±",
            "free speed ±",
            "max_torque ±",
            "current limit ±",
        ],
    );
}

/// Values up to 1e300 in magnitude are plotted with ticks in exponent form (the review found
/// 300-digit labels, "200000000000000010500952…032.0", across the figure).
#[test]
fn a_plot_of_huge_values_has_readable_tick_labels() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("t,omega_fl,omega_fr\n");
    for i in 0..5 {
        let v = if i % 2 == 1 { 1e300 } else { 0.0 };
        csv += &format!("{},{v:e},{v:e}\n", i as f64 * 0.1);
    }
    fs::write(dir.path().join("huge.csv"), csv).unwrap();
    let out = omnidrive(dir.path(), &["plot", "huge.csv", "-o", "huge.svg"], None);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let svg = fs::read_to_string(dir.path().join("huge.svg")).unwrap();
    let longest = svg
        .split("<text")
        .skip(1)
        .filter_map(|t| t.split_once('>').and_then(|(_, r)| r.split_once("</text>")))
        .map(|(label, _)| label.trim().len())
        .max()
        .unwrap();
    assert!(longest < 40, "a label of {longest} characters");
}
