//! The numeric sink: `Converter::run_columns` gives the very doubles `Converter::run` writes as
//! text, for every shipped robot × trajectory with every column group the robot can give, and
//! from a planner's states as from their text.

use std::path::Path;

use omnidrive::convert::{Emit, Reading};
use omnidrive::io::Table;
use omnidrive::path::HeadingUnit;
use omnidrive::{Converter, Options, PathOptions, Robot};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn shipped(folder: &str, ext: &str) -> Vec<std::path::PathBuf> {
    let mut paths: Vec<_> = std::fs::read_dir(root().join(folder))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    paths.sort();
    paths
}

/// The numbers of a CSV text, column by column, and its header.
fn parse(text: &[u8]) -> Table {
    let text = std::str::from_utf8(text).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut columns = vec![Vec::new(); names.len()];
    for line in lines {
        for (column, cell) in columns.iter_mut().zip(line.split(',')) {
            column.push(cell.parse::<f64>().unwrap());
        }
    }
    Table::new(names, columns)
}

/// Every column group `robot` can give.
fn all_groups(robot: &Robot) -> Emit {
    let mass = robot.body().is_some();
    Emit {
        state: true,
        electrical: mass && robot.wheels().iter().all(|w| w.motor.is_some()),
        loads: mass,
    }
}

fn assert_bit_equal(columns: &Table, text: &Table, what: &str) {
    assert_eq!(columns.names(), text.names(), "{what}");
    assert!(columns.rows() > 2, "{what}: {} rows", columns.rows());
    for ((name, a), b) in columns
        .names()
        .iter()
        .zip(columns.columns())
        .zip(text.columns())
    {
        let bits = |c: &[f64]| c.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(a), bits(b), "{what}: column {name}");
    }
}

#[test]
fn columns_are_the_csv_numbers_bit_for_bit() {
    let mut pairs = 0;
    for robot_path in shipped("robots", "yaml") {
        let robot = Robot::from_yaml(&std::fs::read_to_string(&robot_path).unwrap()).unwrap();
        for traj in shipped("trajectories", "csv") {
            let name = traj.file_stem().unwrap().to_string_lossy().to_string();
            let heading_unit = if name.ends_with("_deg") {
                HeadingUnit::Degrees
            } else {
                HeadingUnit::Radians
            };
            let options = Options {
                emit: all_groups(&robot),
                path: PathOptions {
                    heading_unit,
                    ..PathOptions::default()
                },
                ..Options::default()
            };
            let converter = Converter::new(&robot, options).unwrap();
            let text = std::fs::read(&traj).unwrap();
            let mut csv = Vec::new();
            let what = format!("{} × {name}", robot_path.display());
            let Ok(written) = converter.run(text.as_slice(), &mut csv) else {
                // A path the robot cannot follow fails both ways, with one message.
                let a = converter.run(text.as_slice(), Vec::new()).unwrap_err();
                let b = converter
                    .run_columns(text.as_slice(), Reading::ThisThread)
                    .unwrap_err();
                assert_eq!(a.to_string(), b.to_string(), "{what}");
                continue;
            };
            for reading in [Reading::OwnThread, Reading::ThisThread] {
                let (columns, summary) = converter.run_columns(text.as_slice(), reading).unwrap();
                assert_eq!(summary, written, "{what}");
                assert_bit_equal(&columns, &parse(&csv), &what);
            }
            pairs += 1;
        }
    }
    assert!(pairs >= 30, "{pairs} robot × trajectory pairs converted");
}

#[test]
fn a_planners_states_give_the_columns_of_their_text() {
    let robot = Robot::from_yaml(include_str!("../robots/omni4_dc.yaml")).unwrap();
    let options = Options {
        emit: all_groups(&robot),
        ..Options::default()
    };
    let converter = Converter::new(&robot, options).unwrap();
    let text = include_str!("../trajectories/s_curve.csv");
    let states = omnidrive::path::read::states(
        text.as_bytes(),
        b',',
        &Default::default(),
        PathOptions::default(),
    )
    .unwrap();
    let mut csv = Vec::new();
    let written = converter.run_states(&states, &mut csv).unwrap();
    let (columns, summary) = converter.run_states_columns(&states).unwrap();
    assert_eq!(summary, written);
    assert_bit_equal(&columns, &parse(&csv), "omni4_dc × s_curve states");
    let e = converter.run_states_columns(&[]).unwrap_err().to_string();
    assert_eq!(
        e,
        converter
            .run_states(&[], Vec::new())
            .unwrap_err()
            .to_string()
    );
}
