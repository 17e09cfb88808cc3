//! The way back (`omnidrive odometry`): wheel speeds or encoder positions (and a gyro) → body
//! twist → path.
//!
//! The body twist that best explains the wheels is u = J₀⁺·ω (least squares, the
//! pseudo-inverse built once per robot); from encoder positions the same map takes each
//! interval's angle changes Δθ to the body's displacement J₀⁺·Δθ. Each interval is then
//! integrated with the SE(2) exponential of that displacement (the exact arc of
//! ros2_controllers and WPILib), or with the trapezoid rule convert uses for twist files
//! ([`Integration::Trapezoid`]). A `gyro` column replaces each interval's heading change; the
//! wheels still give the translation. What no rigid motion explains, ‖ω − J₀·u‖, is the
//! `slip`: zero for consistent wheels, and for N > 3 a sign of slipping or mis-configured
//! wheels (for N = 3 every set of wheel speeds is some rigid motion).

use crate::io::Source as Input;
use std::io::{Read, Write};

use crate::drive::Kinematics;
use crate::error::Result;
use crate::frame::{BodyTwist, Pose};
use crate::io::pipeline::pipeline;
use crate::io::{Columns, CsvIn, RowWriter, TimeUnit};
use crate::model::{Convention, Robot};
use crate::path::HeadingUnit;

/// Output columns.
pub const COLUMNS: [&str; 8] = ["t", "x", "y", "phi", "dx", "dy", "dphi", "slip"];

/// How each interval between two rows is integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integration {
    /// The SE(2) exponential of the interval's body displacement: exact for a constant twist.
    #[default]
    ExactArc,
    /// Heading, then world velocity, by the trapezoid rule (SPEC 3, as convert integrates
    /// twist files): for round trips with convert.
    Trapezoid,
}

/// How to read and integrate a wheel file.
#[derive(Debug, Clone, PartialEq)]
pub struct OdometryOptions {
    /// Pose at the first row: x, y, φ in radians.
    pub start: Pose,
    /// Exact arc or trapezoid.
    pub integration: Integration,
    /// The unit of the `gyro` column.
    pub gyro_unit: HeadingUnit,
    /// Field delimiter of input and output.
    pub delimiter: u8,
    /// Column map and time unit of the input.
    pub columns: Columns,
    /// Write `slip_<wheel>` after `slip`: each wheel's residual ω_i − (J₀·u)_i, rad/s.
    pub emit_slip: bool,
}

impl Default for OdometryOptions {
    fn default() -> Self {
        OdometryOptions {
            start: Pose([0.0; 3]),
            integration: Integration::ExactArc,
            gyro_unit: HeadingUnit::Radians,
            delimiter: b',',
            columns: Columns::default(),
            emit_slip: false,
        }
    }
}

/// What a run of odometry found.
#[derive(Debug, Clone, PartialEq)]
pub struct OdometrySummary {
    /// Rows written.
    pub rows: u64,
    /// With a gyro: how well it explains the wheels' turning in the unit it is read in and in
    /// the other one.
    pub gyro: Option<GyroFit>,
    /// The wheels were positions: each row's dx, dy, dphi are over the interval ending at it
    /// (the chord over its length), not at the row (speeds).
    pub from_positions: bool,
    /// The slip per wheel, and with each wheel's sign flipped ([`SlipFit::suspect`]).
    pub slip: SlipFit,
}

impl OdometrySummary {
    /// The gyro read in the other unit (degrees for radians, radians for degrees) explains the
    /// wheels' turning far better than in the unit it was read in, the wheels having turned
    /// at least half a radian: its unit is likely not the one it was read in. Returns how far
    /// the gyro turns as read, as a multiple of the wheels' turning (about 180/π or π/180).
    pub fn gyro_unit_suspect(&self) -> Option<f64> {
        self.gyro?.suspect()
    }

    /// What a [suspect gyro unit](Self::gyro_unit_suspect) shows, as a question, and whether
    /// the gyro looks like degrees (else like radians read as degrees): each front end adds
    /// how to say the unit.
    pub fn gyro_unit_question(&self) -> Option<(String, bool)> {
        let ratio = self.gyro_unit_suspect()?;
        let degrees = ratio > 1.0;
        let unit = if degrees { "degrees" } else { "radians" };
        Some((
            format!("the gyro turns {ratio:.3} times as far as the wheels: is it in {unit}?"),
            degrees,
        ))
    }
}

/// J₀ and its pseudo-inverse for one robot.
pub struct Odometry {
    kinematics: Kinematics,
    /// Rows of J₀⁺ (3×N).
    pinv: [Vec<f64>; 3],
    wheels: Vec<String>,
    /// The diagonal of I − J₀·J₀⁺, the projector onto what no rigid motion explains.
    diagonal: Vec<f64>,
}

/// What the wheel columns hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    /// `omega_<name>`, rad/s.
    Speeds,
    /// `pos_<name>`, accumulated wheel angle, rad.
    Positions,
}

/// Rows per batch handed from the parsing thread to the integrating one.
const ROWS_PER_BATCH: usize = 1024;

/// A batch of parsed rows: their lines, and per row t, the wheel values and the gyro.
struct Rows {
    lines: Vec<u64>,
    data: Vec<f64>,
}

mod gyro;
mod inputs;
mod slip;
mod track;

pub use gyro::GyroFit;
use inputs::GYRO;
pub use slip::{SlipFit, SlipSuspect};
use track::Track;

impl Odometry {
    /// Prepares `robot` (corrected convention).
    pub fn new(robot: &Robot) -> Self {
        let kinematics = Kinematics::new(robot, Convention::Corrected);
        let pinv = robot.matrices(Convention::Corrected).j0_pinv.clone();
        let n = pinv[0].len();
        let mut column = vec![0.0; n];
        let diagonal = (0..n)
            .map(|i| {
                kinematics.apply(BodyTwist([pinv[0][i], pinv[1][i], pinv[2][i]]), &mut column);
                1.0 - column[i]
            })
            .collect();
        Odometry {
            kinematics,
            pinv,
            wheels: robot.wheels().iter().map(|w| w.name.clone()).collect(),
            diagonal,
        }
    }

    /// Body twist u = J₀⁺·ω and the slip ‖ω − J₀·u‖.
    pub fn body_twist(&self, omega: &[f64], scratch: &mut [f64]) -> (BodyTwist, f64) {
        let dot = |r: &[f64]| r.iter().zip(omega).map(|(a, b)| a * b).sum::<f64>();
        let u = BodyTwist([dot(&self.pinv[0]), dot(&self.pinv[1]), dot(&self.pinv[2])]);
        self.kinematics.apply(u, scratch);
        let slip = omega
            .iter()
            .zip(scratch.iter())
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        (u, slip)
    }

    /// Reads `t`, the wheel columns and an optional `gyro` from `input` and writes
    /// `t,x,y,phi,dx,dy,dphi,slip` to `output`. `dx, dy, dphi` are the wheels' twist in the
    /// world frame: at the row for speeds, over the interval ending at the row for positions
    /// (the first row takes the first interval's); `slip` likewise, in rad/s.
    pub fn run<S: Input<Reader: Send>, W: Write>(
        &self,
        input: S,
        output: W,
        options: &OdometryOptions,
    ) -> Result<OdometrySummary> {
        self.check_map(&options.columns)?;
        let mut reader = input.open_rows(options.delimiter, &options.columns)?;
        let used = self.used(&reader)?;
        let mut writer = RowWriter::new(output, None, options.delimiter);
        let per_wheel = self.wheels.iter().filter(|_| options.emit_slip);
        let header: Vec<String> = COLUMNS
            .iter()
            .map(|c| c.to_string())
            .chain(per_wheel.map(|w| format!("slip_{w}")))
            .collect();
        writer.header(&header)?;
        let n = used.wheels.len();
        let shape = (used.source, n, used.gyro.is_some());
        let mut track = Track::new(self, options, shape, writer);
        // Parsing on a second thread, integrating here.
        pipeline(
            |send: &mut dyn FnMut(Rows) -> bool| used.read(&mut reader, send),
            &mut |batch: Rows| {
                let stride = used.stride();
                for (&line, cells) in batch.lines.iter().zip(batch.data.chunks_exact(stride)) {
                    let gyro = used.gyro.map(|_| cells[1 + n]);
                    track.row(line, cells[0], &cells[1..1 + n], gyro)?;
                }
                Ok(())
            },
        )?;
        let (rows, gyro, slip) = track.finish()?;
        Ok(OdometrySummary {
            rows,
            gyro,
            from_positions: used.source == Source::Positions,
            slip,
        })
    }
}

/// The columns of a wheel file odometry reads, and how its cells are read.
struct Used {
    t: usize,
    source: Source,
    wheels: Vec<usize>,
    gyro: Option<usize>,
    /// The file's own names of its columns, for messages.
    labels: Vec<String>,
    time_unit: TimeUnit,
}

impl Odometry {
    /// The columns of `reader` odometry reads: `t`, the wheels, an optional `gyro`; fails
    /// when one is missing or when the file has columns the map leaves unread.
    fn used<R: Read>(&self, reader: &CsvIn<R>) -> Result<Used> {
        let (t, source, wheels) = self.columns(reader)?;
        let gyro = reader.find(GYRO);
        let used: Vec<usize> = std::iter::once(t)
            .chain(wheels.iter().copied())
            .chain(gyro)
            .collect();
        let reads: Vec<&str> = used.iter().map(|&c| reader.names()[c].as_str()).collect();
        reader.check_used(&used, &reads.join(", "))?;
        Ok(Used {
            t,
            source,
            wheels,
            gyro,
            labels: reader.labels().to_vec(),
            time_unit: reader.time_unit(),
        })
    }
}

impl Used {
    /// Numbers per row in a batch: t, the wheels, the gyro when there is one.
    fn stride(&self) -> usize {
        1 + self.wheels.len() + usize::from(self.gyro.is_some())
    }

    /// Parses every row of `reader` into batches of [`ROWS_PER_BATCH`] handed to `send`
    /// (false: stop), the last one partial.
    fn read<R: Read>(
        &self,
        reader: &mut CsvIn<R>,
        send: &mut dyn FnMut(Rows) -> bool,
    ) -> Result<()> {
        let mut record = crate::io::Record::default();
        loop {
            let mut batch = Rows {
                lines: Vec::with_capacity(ROWS_PER_BATCH),
                data: Vec::with_capacity(ROWS_PER_BATCH * self.stride()),
            };
            while batch.lines.len() < ROWS_PER_BATCH {
                let Some(line) = reader.next_record(&mut record)? else {
                    send(batch);
                    return Ok(());
                };
                let cell = |c: usize| record.number(c, line, &self.labels[c]);
                batch.data.push(self.time_unit.seconds(cell(self.t)?));
                for &c in &self.wheels {
                    batch.data.push(cell(c)?);
                }
                if let Some(c) = self.gyro {
                    batch.data.push(cell(c)?);
                }
                batch.lines.push(line);
            }
            if !send(batch) {
                return Ok(());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::schema::{STATE_COLUMNS, TIME};

    /// Odometry's output reads back as a path: t, then the schema's pose and velocity names.
    #[test]
    fn output_columns_are_the_schemas_time_pose_and_velocity() {
        assert_eq!(COLUMNS[0], TIME);
        assert_eq!(COLUMNS[1..7], STATE_COLUMNS[..6]);
        assert_eq!(COLUMNS[7], "slip");
    }
}
