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

use std::io::{Read, Write};

use crate::drive::Kinematics;
use crate::error::{Error, Result};
use crate::frame::{arc, to_world};
use crate::io::csv_out::finite_row;
use crate::io::pipeline::pipeline;
use crate::io::{Columns, CsvIn, RowWriter, parse_cell};
use crate::model::{Convention, Robot};

use crate::path::integrate::check_increasing;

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
    pub start: [f64; 3],
    /// Exact arc or trapezoid.
    pub integration: Integration,
    /// Radians per unit of the `gyro` column.
    pub gyro_scale: f64,
    /// Field delimiter of input and output.
    pub delimiter: u8,
    /// Column map and time unit of the input.
    pub columns: Columns,
}

impl Default for OdometryOptions {
    fn default() -> Self {
        OdometryOptions {
            start: [0.0; 3],
            integration: Integration::ExactArc,
            gyro_scale: 1.0,
            delimiter: b',',
            columns: Columns::default(),
        }
    }
}

/// What a run of odometry found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OdometrySummary {
    /// Rows written.
    pub rows: u64,
    /// With a gyro: how well it explains the wheels' turning in the unit it is read in and in
    /// the other one.
    pub gyro: Option<GyroFit>,
}

impl OdometrySummary {
    /// The gyro read in the other unit (degrees for radians, radians for degrees) explains the
    /// wheels' turning far better than in the unit it was read in, the wheels having turned
    /// at least half a radian: its unit is likely not the one it was read in. Returns how far
    /// the gyro turns as read, as a multiple of the wheels' turning (about 180/π or π/180).
    pub fn gyro_unit_suspect(&self) -> Option<f64> {
        self.gyro?.suspect()
    }
}

/// J₀ and its pseudo-inverse for one robot.
pub struct Odometry {
    kinematics: Kinematics,
    /// Rows of J₀⁺ (3×N).
    pinv: [Vec<f64>; 3],
    wheels: Vec<String>,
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

mod columns;
mod gyro;

pub use gyro::GyroFit;

/// The previous row, as far as the next interval needs it.
struct Previous {
    t: f64,
    line: u64,
    pose: [f64; 3],
    /// Speeds: the row's body twist and its world velocity; positions: unused.
    twist: [f64; 3],
    world: [f64; 2],
    /// Positions: the row's wheel angles.
    angles: Vec<f64>,
    gyro: Option<f64>,
    /// (sin φ, cos φ) of the row's heading.
    sc: (f64, f64),
}

impl Odometry {
    /// Prepares `robot` (corrected convention).
    pub fn new(robot: &Robot) -> Self {
        Odometry {
            kinematics: Kinematics::new(robot, Convention::Corrected),
            pinv: robot.matrices(Convention::Corrected).j0_pinv.clone(),
            wheels: robot.wheels.iter().map(|w| w.name.clone()).collect(),
        }
    }

    /// Body twist u = J₀⁺·ω and the slip ‖ω − J₀·u‖.
    pub fn body_twist(&self, omega: &[f64], scratch: &mut [f64]) -> ([f64; 3], f64) {
        let dot = |r: &[f64]| r.iter().zip(omega).map(|(a, b)| a * b).sum::<f64>();
        let u = [dot(&self.pinv[0]), dot(&self.pinv[1]), dot(&self.pinv[2])];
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
    pub fn run<R: Read + Send, W: Write>(
        &self,
        input: R,
        output: W,
        options: &OdometryOptions,
    ) -> Result<OdometrySummary> {
        self.check_map(&options.columns)?;
        let mut reader = CsvIn::open(input, options.delimiter, &options.columns)?;
        let (t_col, source, wheel_cols) = self.columns(&reader)?;
        let gyro_col = reader.find("gyro");
        let used: Vec<usize> = std::iter::once(t_col)
            .chain(wheel_cols.iter().copied())
            .chain(gyro_col)
            .collect();
        let reads: Vec<&str> = used.iter().map(|&c| reader.names()[c].as_str()).collect();
        reader.check_used(&used, &reads.join(", "))?;
        let labels: Vec<String> = reader.labels().to_vec();
        let time_unit = reader.time_unit();

        let mut writer = RowWriter::new(output, None, options.delimiter);
        writer.header(&COLUMNS.map(String::from))?;
        let n = wheel_cols.len();
        let (mut scratch, mut delta) = (vec![0.0; n], vec![0.0; n]);
        let mut previous: Option<Previous> = None;
        // With positions or a gyro the first row waits for the first interval, whose twist
        // (positions) or heading rate (gyro) it takes.
        let delayed = source == Source::Positions || gyro_col.is_some();
        let mut first: Option<([f64; 8], u64)> = None;
        let mut rows = 0;
        let mut fit = gyro_col.map(|_| GyroFit::new(options.gyro_scale));
        let mut write = |values: [f64; 8], line: u64| -> Result<()> {
            finite_row(&values, &COLUMNS, line, "")?;
            rows += 1;
            Ok(writer.row(&values)?)
        };
        let start_sc = options.start[2].sin_cos();
        let mut row = |line: u64, t: f64, values: &[f64], gyro: Option<f64>| -> Result<()> {
            let gyro = gyro.map(|g| g * options.gyro_scale);
            let Some(prev) = previous.as_mut() else {
                let pose = options.start;
                let (twist, world, slip) = match source {
                    Source::Speeds => {
                        let (u, slip) = self.body_twist(values, &mut scratch);
                        (u, to_world(start_sc, [u[0], u[1]]), slip)
                    }
                    Source::Positions => ([0.0; 3], [0.0; 2], 0.0),
                };
                let out = [
                    t, pose[0], pose[1], pose[2], world[0], world[1], twist[2], slip,
                ];
                if delayed {
                    first = Some((out, line));
                } else {
                    write(out, line)?;
                }
                previous = Some(Previous {
                    t,
                    line,
                    pose,
                    twist,
                    world,
                    angles: values.to_vec(),
                    gyro,
                    sc: start_sc,
                });
                return Ok(());
            };
            check_increasing(t, line, prev.t, prev.line)?;
            let dt = t - prev.t;
            let p = prev.pose;
            // The interval's body displacement (dx, dy, dθ) and the row's outputs.
            let (displacement, twist, slip) = match source {
                Source::Speeds => {
                    let (u, slip) = self.body_twist(values, &mut scratch);
                    let d = [0, 1, 2].map(|k| 0.5 * (prev.twist[k] + u[k]) * dt);
                    (d, u, slip)
                }
                Source::Positions => {
                    for ((d, v), a) in delta.iter_mut().zip(values).zip(&prev.angles) {
                        *d = v - a;
                    }
                    let (d, slip) = self.body_twist(&delta, &mut scratch);
                    (d, d.map(|v| v / dt), slip / dt)
                }
            };
            // The gyro's heading change, by whole turns the one nearest the wheels': a gyro
            // that wraps at ±180° and one that counts on both read right. (The gyro is in
            // radians as read; the fit also tries the other one.)
            let dphi = match (gyro, prev.gyro, fit.as_mut()) {
                (Some(g), Some(g0), Some(fit)) => fit.add(displacement[2], g - g0),
                _ => displacement[2],
            };
            let phi = p[2] + dphi;
            let sc = phi.sin_cos();
            let (xy, world) = match (options.integration, source) {
                (Integration::ExactArc, _) => {
                    let step = to_world(prev.sc, arc([displacement[0], displacement[1], dphi]));
                    let world = to_world(sc, [twist[0], twist[1]]);
                    ([p[0] + step[0], p[1] + step[1]], world)
                }
                (Integration::Trapezoid, Source::Speeds) => {
                    let world = to_world(sc, [twist[0], twist[1]]);
                    let xy = [0, 1].map(|k| p[k] + 0.5 * (prev.world[k] + world[k]) * dt);
                    (xy, world)
                }
                (Integration::Trapezoid, Source::Positions) => {
                    let v = [twist[0], twist[1]];
                    let (a, b) = (to_world(prev.sc, v), to_world(sc, v));
                    let xy = [0, 1].map(|k| p[k] + 0.5 * (a[k] + b[k]) * dt);
                    (xy, v)
                }
            };
            let pose = [xy[0], xy[1], phi];
            let world = if source == Source::Positions {
                [(pose[0] - p[0]) / dt, (pose[1] - p[1]) / dt]
            } else {
                world
            };
            let rate = if gyro.is_some() { dphi / dt } else { twist[2] };
            if let Some((mut values, line0)) = first.take() {
                if source == Source::Positions {
                    values[4..].copy_from_slice(&[world[0], world[1], rate, slip]);
                } else {
                    values[6] = rate;
                }
                write(values, line0)?;
            }
            write(
                [t, pose[0], pose[1], pose[2], world[0], world[1], rate, slip],
                line,
            )?;
            prev.t = t;
            prev.line = line;
            prev.pose = pose;
            prev.twist = twist;
            prev.world = world;
            prev.angles.copy_from_slice(values);
            prev.gyro = gyro;
            prev.sc = sc;
            Ok(())
        };
        // Parsing on a second thread, integrating here: batches of rows, each t, the wheels
        // and the gyro (when there is one).
        let stride = 1 + n + usize::from(gyro_col.is_some());
        let mut record = crate::io::Record::default();
        let produce = |send: &mut dyn FnMut(Rows) -> bool| -> Result<()> {
            loop {
                let mut batch = Rows {
                    lines: Vec::with_capacity(ROWS_PER_BATCH),
                    data: Vec::with_capacity(ROWS_PER_BATCH * stride),
                };
                while batch.lines.len() < ROWS_PER_BATCH {
                    let Some(line) = reader.next_record(&mut record)? else {
                        send(batch);
                        return Ok(());
                    };
                    let cell = |c: usize| parse_cell(&record[c], line, &labels[c]);
                    batch.data.push(time_unit.seconds(cell(t_col)?));
                    for &c in &wheel_cols {
                        batch.data.push(cell(c)?);
                    }
                    if let Some(c) = gyro_col {
                        batch.data.push(cell(c)?);
                    }
                    batch.lines.push(line);
                }
                if !send(batch) {
                    return Ok(());
                }
            }
        };
        pipeline(produce, &mut |batch: Rows| {
            for (&line, cells) in batch.lines.iter().zip(batch.data.chunks_exact(stride)) {
                let gyro = gyro_col.map(|_| cells[1 + n]);
                row(line, cells[0], &cells[1..1 + n], gyro)?;
            }
            Ok(())
        })?;
        if previous.is_none() {
            return Err(Error::TooShort {
                samples: 0,
                needed: 1,
                reason: "odometry integrates the rows of the file",
            });
        }
        if first.is_some() {
            return Err(Error::TooShort {
                samples: 1,
                needed: 2,
                reason: if source == Source::Positions {
                    "encoder positions give a motion only between two rows"
                } else {
                    "a gyro gives a heading rate only between two rows"
                },
            });
        }
        writer.finish()?;
        Ok(OdometrySummary { rows, gyro: fit })
    }
}
