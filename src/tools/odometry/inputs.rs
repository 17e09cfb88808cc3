//! Which columns of a wheel file odometry reads, and the refusals and suggestions when they
//! are not there.

use std::io::Read;

use super::{Odometry, Source};
use crate::error::{Error, MapProblem, Result};
use crate::io::schema::{POSITION_PREFIX, TIME};
use crate::io::suggest::suggest;
use crate::io::{Columns, CsvIn, WheelGroup};

/// The gyro column odometry reads besides the wheels.
pub(super) const GYRO: &str = "gyro";

impl Odometry {
    /// The time column and the wheel columns of `reader`: positions when every `pos_<name>`
    /// is there, else speeds; otherwise an error naming every missing column (the positions'
    /// when some are there or the file seems to hold positions under other names) and the
    /// `--map` that would read likely ones.
    pub(super) fn columns<R: Read>(
        &self,
        reader: &CsvIn<R>,
    ) -> Result<(usize, Source, Vec<usize>)> {
        let names = |prefix: &str| -> Vec<String> {
            self.wheels.iter().map(|w| format!("{prefix}{w}")).collect()
        };
        let (pos, omega) = (names(POSITION_PREFIX), names(WheelGroup::Omega.prefix()));
        let found = |names: &[String]| -> Vec<Option<usize>> {
            names.iter().map(|n| reader.find(n)).collect()
        };
        let (pos_cols, omega_cols) = (found(&pos), found(&omega));
        let t = reader.find(TIME);
        let complete = |cols: &[Option<usize>]| cols.iter().copied().collect::<Option<Vec<_>>>();
        let chosen = match (complete(&pos_cols), complete(&omega_cols)) {
            (Some(cols), _) => Some((Source::Positions, cols)),
            (None, Some(cols)) => Some((Source::Speeds, cols)),
            _ => None,
        };
        if let (Some(t), Some((source, cols))) = (t, chosen.clone()) {
            return Ok((t, source, cols));
        }
        let mut missing: Vec<String> = Vec::new();
        if t.is_none() {
            missing.push(TIME.into());
        }
        if chosen.is_none() {
            let absent = |names: &'_ [String], cols: &[Option<usize>]| -> Vec<String> {
                names
                    .iter()
                    .zip(cols)
                    .filter(|(_, c)| c.is_none())
                    .map(|(n, _)| n.clone())
                    .collect()
            };
            let by_other_names = suggest(
                &pos.iter().map(String::as_str).collect::<Vec<_>>(),
                reader.names(),
            )
            .is_some();
            let wheels = if pos_cols.iter().any(Option::is_some) || by_other_names {
                absent(&pos, &pos_cols)
            } else {
                absent(&omega, &omega_cols)
            };
            missing.extend(wheels);
        }
        let missing: Vec<&str> = missing.iter().map(String::as_str).collect();
        Err(reader.missing(
            &missing,
            &format!(
                "odometry needs t and, for every wheel, omega_<name> or pos_<name>: {}",
                self.wheels.join(", ")
            ),
        ))
    }

    /// Refuses a `--map` of a name odometry never reads, and of a wheel column for a wheel
    /// the robot does not have.
    pub(super) fn check_map(&self, columns: &Columns) -> Result<()> {
        columns.refuse_unread(
            |name| {
                [TIME, GYRO].contains(&name)
                    || name.starts_with(WheelGroup::Omega.prefix())
                    || name.starts_with(POSITION_PREFIX)
            },
            "t, omega_<wheel> or pos_<wheel>, gyro",
        )?;
        for (ours, theirs) in columns.pairs() {
            let wheel = WheelGroup::Omega
                .wheel_of(ours)
                .or(ours.strip_prefix(POSITION_PREFIX));
            if let Some(w) = wheel
                && !self.wheels.iter().any(|n| n == w)
            {
                return Err(Error::map_entry(
                    format!("{ours}={theirs}"),
                    MapProblem::NoWheel {
                        wheel: w.to_string(),
                        wheels: self.wheels.clone(),
                    },
                ));
            }
        }
        Ok(())
    }
}
