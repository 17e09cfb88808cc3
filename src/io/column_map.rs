//! Files that do not use our column names or count time in seconds: a column map
//! `NAME=COLUMN` and a time unit (the CLI's `--map`, `--time-unit`), applied once where a file
//! is opened ([`super::CsvIn::open`]). The suggestion of a map when a column we need is
//! missing is [`super::suggest`].

use super::schema::{MAPPABLE as NAMES, WHEEL_PREFIXES as PREFIXES};
use crate::error::{Error, Field, MapProblem, OptionProblem, Result};

/// The unit of a file's time column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TimeUnit {
    /// Seconds (the default).
    #[default]
    S,
    /// Milliseconds.
    Ms,
    /// Microseconds.
    Us,
    /// Nanoseconds.
    Ns,
}

impl TimeUnit {
    /// Parses `s`, `ms`, `us` or `ns`.
    pub fn parse(text: &str) -> Result<TimeUnit> {
        match text {
            "s" => Ok(TimeUnit::S),
            "ms" => Ok(TimeUnit::Ms),
            "us" | "µs" => Ok(TimeUnit::Us),
            "ns" => Ok(TimeUnit::Ns),
            _ => Err(Error::option(
                Field::TimeUnit,
                OptionProblem::Unknown {
                    text: text.to_string(),
                    expected: &["s", "ms", "us", "ns"],
                },
            )),
        }
    }

    /// The unit as [`TimeUnit::parse`] reads it: `ms`.
    pub fn name(self) -> &'static str {
        match self {
            TimeUnit::S => "s",
            TimeUnit::Ms => "ms",
            TimeUnit::Us => "us",
            TimeUnit::Ns => "ns",
        }
    }

    /// A time in this unit, in seconds: divided by an exact power of ten, so a whole number
    /// of milliseconds becomes the same double as the decimal text of its seconds.
    pub fn seconds(self, t: f64) -> f64 {
        match self {
            TimeUnit::S => t,
            TimeUnit::Ms => t / 1e3,
            TimeUnit::Us => t / 1e6,
            TimeUnit::Ns => t / 1e9,
        }
    }
}

/// Where a file's times count from.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TimeOrigin {
    /// As the file writes them (the default).
    #[default]
    File,
    /// From the first row's time, which becomes 0.
    First,
}

impl TimeOrigin {
    /// The origin as the command line names it: `file` or `first`.
    pub fn name(self) -> &'static str {
        match self {
            TimeOrigin::File => "file",
            TimeOrigin::First => "first",
        }
    }
}

/// How a file's header is read: which file column stands for which of our names, and the
/// unit of `t`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Columns {
    /// (our name, the file's column), at most once each.
    map: Vec<(String, String)>,
    /// Unit of the time column.
    pub time_unit: TimeUnit,
    /// Where a text's times count from (a table's rows count from their own origin).
    pub time_origin: TimeOrigin,
}

impl Columns {
    /// Parses a column map, `NAME=COLUMN[,NAME=COLUMN…]` (several CLI `--map` may be joined
    /// with commas). NAME must be one of ours and appear once. A file's column may stand for
    /// one name only (`Columns::rename` refuses it twice), but a log's entry may stand for
    /// several (`x=/Odometry/Robot,y=/Odometry/Robot`: each takes its own field).
    pub fn with_map(mut self, text: &str) -> Result<Columns> {
        for pair in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let bad = |problem| Error::map_entry(pair, problem);
            let Some((ours, theirs)) = pair.split_once('=') else {
                return Err(bad(MapProblem::NotAPair));
            };
            let (ours, theirs) = (ours.trim(), theirs.trim());
            if theirs.is_empty() {
                return Err(bad(MapProblem::EmptyColumn));
            }
            if !NAMES.contains(&ours)
                && !PREFIXES
                    .iter()
                    .any(|p| ours.len() > p.len() && ours.starts_with(p))
            {
                return Err(bad(MapProblem::NotOurs {
                    name: ours.to_string(),
                }));
            }
            if self.map.iter().any(|(o, _)| o == ours) {
                return Err(bad(MapProblem::MappedTwice {
                    name: ours.to_string(),
                }));
            }
            self.map.push((ours.to_string(), theirs.to_string()));
        }
        Ok(self)
    }

    /// The mapped pairs (our name, the file's column).
    pub fn pairs(&self) -> impl Iterator<Item = (&str, &str)> {
        self.map.iter().map(|(o, t)| (o.as_str(), t.as_str()))
    }

    /// Refuses a mapped NAME that the command never reads (`reads` is false for it; `what`
    /// lists what it reads), before the header is looked at: `--map gyro=x` for a trajectory
    /// would otherwise take `x` away and blame a missing `x`.
    pub(crate) fn refuse_unread(&self, reads: impl Fn(&str) -> bool, what: &str) -> Result<()> {
        match self.pairs().find(|(ours, _)| !reads(ours)) {
            None => Ok(()),
            Some((ours, theirs)) => Err(Error::map_entry(
                format!("{ours}={theirs}"),
                MapProblem::NotRead {
                    name: ours.to_string(),
                    reads: what.to_string(),
                },
            )),
        }
    }

    /// The names a header stands for: a mapped column takes our name, a column that has one
    /// of the mapped names itself is set aside (renamed to nothing), every other keeps its
    /// own. Fails when a mapped column is not in the header.
    pub(crate) fn rename(&self, header: &[String]) -> Result<Vec<String>> {
        for (k, (ours, theirs)) in self.pairs().enumerate() {
            if let Some((o, _)) = self.pairs().take(k).find(|(_, t)| *t == theirs) {
                return Err(Error::map_entry(
                    format!("{ours}={theirs}"),
                    MapProblem::ColumnTaken {
                        column: theirs.to_string(),
                        by: o.to_string(),
                    },
                ));
            }
        }
        for (ours, theirs) in self.pairs() {
            if !header.iter().any(|h| h == theirs) {
                return Err(Error::map_entry(
                    format!("{ours}={theirs}"),
                    MapProblem::NoColumn {
                        column: theirs.to_string(),
                        header: header.to_vec(),
                    },
                ));
            }
        }
        Ok(header
            .iter()
            .map(|h| {
                if let Some((ours, _)) = self.pairs().find(|(_, t)| t == h) {
                    ours.to_string()
                } else if self.pairs().any(|(o, _)| o == h) {
                    String::new()
                } else {
                    h.clone()
                }
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(names: &[&str]) -> Vec<String> {
        names.iter().map(|n| n.to_string()).collect()
    }

    #[test]
    fn a_map_renames_and_sets_aside() {
        let c = Columns::default().with_map("phi=yaw_deg, t=time").unwrap();
        let h = header(&["time", "x", "y", "phi", "yaw_deg"]);
        assert_eq!(c.rename(&h).unwrap(), header(&["t", "x", "y", "", "phi"]));
        let swap = Columns::default().with_map("x=y,y=x").unwrap();
        assert_eq!(
            swap.rename(&header(&["t", "x", "y"])).unwrap(),
            header(&["t", "y", "x"])
        );
        let e = c.rename(&header(&["t", "x"])).unwrap_err().to_string();
        assert!(e.contains("no column 'yaw_deg'"), "{e}");
    }

    #[test]
    fn names_a_command_never_reads_are_refused_by_name() {
        let c = Columns::default().with_map("t=time,gyro=x").unwrap();
        let e = c
            .refuse_unread(|n| n != "gyro", "t, x, y, phi")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "Columns::map gyro=x: this command does not read 'gyro' (it reads t, x, y, phi)"
        );
        assert!(c.refuse_unread(|_| true, "").is_ok());
    }

    #[test]
    fn bad_maps_are_refused() {
        for (text, says) in [
            ("phi", "expected NAME=COLUMN"),
            ("phy=yaw", "not a column omnidrive reads"),
            ("x=a,x=b", "mapped twice"),
            ("x=", "empty"),
            ("omega_=w", "not a column"),
        ] {
            let e = Columns::default().with_map(text).unwrap_err().to_string();
            assert!(e.contains(says), "{text}: {e}");
        }
        assert!(Columns::default().with_map("pos_fl=enc0").is_ok());
        // One column of a file for two names is refused where a header is read.
        let shared = Columns::default().with_map("x=a,y=a").unwrap();
        let e = shared.rename(&header(&["t", "a"])).unwrap_err().to_string();
        assert!(e.contains("already mapped"), "{e}");
    }

    #[test]
    fn times_are_divided_by_an_exact_power_of_ten() {
        assert_eq!(TimeUnit::Ms.seconds(1500.0), 1.5);
        assert_eq!(
            TimeUnit::Ns.seconds(12_500_000.0),
            "0.0125".parse::<f64>().unwrap()
        );
    }
}
