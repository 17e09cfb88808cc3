//! A robot log (WPILib `.wpilog`, ROS 2 bag) read into a table of our columns, as the CLI
//! reads it for every command: the mapped signals (or a bag topic's trajectory) on one clock.

use std::path::Path;

use omnidrive::io::Table;
use omnidrive::log::{self, AlignOptions, Clock, Stamp, Want, bag};
use omnidrive::planner::Format;
use omnidrive::{Error, Result};

/// The log keywords: `clock`, `hold`, `topic`, `log_time`.
#[derive(Default, Clone)]
pub struct LogKw {
    pub clock: Option<String>,
    pub hold: Option<bool>,
    pub topic: Option<String>,
    pub log_time: Option<bool>,
}

fn refused(text: String) -> Error {
    Error::Io(std::io::Error::new(std::io::ErrorKind::InvalidInput, text))
}

/// The table of a log at `path`: `map` gives (our name, signal) pairs; `turn` is a full turn
/// in the heading's unit. A log whose path is geometry only (a Path without stamps) is
/// refused: it has no timing to convert.
pub fn read(
    path: &Path,
    format: Format,
    map: &[(String, String)],
    kw: &LogKw,
    turn: f64,
    said: &mut crate::input::Said,
) -> Result<Table> {
    let wants: Vec<Want> = map.iter().map(|(o, s)| Want::new(o, s)).collect();
    if let Some((ours, _)) = map.iter().find(|(o, _)| o == "t") {
        return Err(refused(format!(
            "map {ours}=…: a log's times are its own timestamps; map its other columns"
        )));
    }
    let stamp = if kw.log_time.unwrap_or(false) {
        Stamp::Log
    } else {
        Stamp::Header
    };
    let series = if format == Format::Wpilog {
        if wants.is_empty() {
            return Err(refused(
                "a data log needs its entries mapped (map={\"x\": \"/Pose.translation.x\", …}); \
                 `omnidrive inspect` lists them"
                    .into(),
            ));
        }
        let read = log::wpilog::read(&std::fs::read(path)?, &wants)?;
        if let Some(at) = read.truncated_at {
            said.push(format!("{}: {}", path.display(), log::cut_words(at)));
        }
        read.series
    } else {
        let bag = bag::Bag::open(path)?;
        for damage in bag.damage() {
            said.push(format!("{}: {damage}", path.display()));
        }
        let mut series = Vec::new();
        if let Some(topic) = &kw.topic {
            let trajectory = bag.trajectory(topic, stamp)?;
            if !trajectory.timed {
                return Err(refused(format!(
                    "{topic}: the path has no stamps (geometry only): `omnidrive retime` times it"
                )));
            }
            series = trajectory.series;
        } else if wants.is_empty() {
            return Err(refused(
                "a bag needs a topic (topic=\"/odom\") or its signals mapped; `omnidrive \
                 inspect` lists them"
                    .into(),
            ));
        }
        series.extend(bag.series(&wants, stamp)?);
        series
    };
    // A rotation's angle (radians by its type) is given in the heading unit by align.
    let clock = kw.clock.clone().map_or(Clock::First, Clock::Of);
    let options = AlignOptions {
        clock,
        hold: kw.hold.unwrap_or(false),
        turn: Some(turn),
        from_clock_start: format == Format::Bag,
    };
    let aligned = log::align(series, &options)?;
    for words in aligned.dropped_words() {
        said.push(format!("{}: {words}", path.display()));
    }
    Ok(aligned.table)
}
