//! One run of odometry, row by row: the previous row, the first row while it waits for the
//! first interval, the gyro fit and the writer, with one method per step of an interval.

use std::io::Write;

use super::{COLUMNS, GyroFit, Integration, Odometry, OdometryOptions, SlipFit, Source};
use crate::error::{Error, Result};
use crate::frame::{BodyTwist, arc, to_world};
use crate::io::RowWriter;
use crate::io::csv_out::finite_row;
use crate::path::integrate::check_increasing;

/// An output row: t, x, y, phi, dx, dy, dphi, slip.
type Out = [f64; 8];

/// The previous row, as far as the next interval needs it.
struct Previous {
    t: f64,
    line: u64,
    pose: [f64; 3],
    /// Speeds: the row's body twist and its world velocity; positions: unused.
    twist: BodyTwist,
    world: [f64; 2],
    /// Positions: the row's wheel angles.
    angles: Vec<f64>,
    gyro: Option<f64>,
    /// (sin φ, cos φ) of the row's heading.
    sc: (f64, f64),
}

/// What one interval moved: the body displacement (dx, dy, dθ), the row's body twist and
/// slip.
struct Motion {
    displacement: [f64; 3],
    twist: BodyTwist,
    slip: f64,
}

/// The integration of one wheel file, written as it goes.
pub(super) struct Track<'a, W: Write> {
    odometry: &'a Odometry,
    options: &'a OdometryOptions,
    source: Source,
    writer: RowWriter<W>,
    scratch: Vec<f64>,
    delta: Vec<f64>,
    previous: Option<Box<Previous>>,
    /// With positions or a gyro the first row waits for the first interval, whose twist
    /// (positions) or heading rate (gyro) it takes.
    delayed: bool,
    first: Option<(Out, u64)>,
    rows: u64,
    fit: Option<GyroFit>,
    slip: SlipFit,
    /// The residual of each wheel at the row (rad/s), and at the waiting first row.
    residual: Vec<f64>,
    first_residual: Vec<f64>,
    /// The row written (reused).
    out: Vec<f64>,
}

impl<'a, W: Write> Track<'a, W> {
    /// Before the first row of `n` wheel columns from `source`, with a gyro or not; the
    /// header is already out.
    pub(super) fn new(
        odometry: &'a Odometry,
        options: &'a OdometryOptions,
        (source, n, gyro): (Source, usize, bool),
        writer: RowWriter<W>,
    ) -> Self {
        Track {
            odometry,
            options,
            source,
            writer,
            scratch: vec![0.0; n],
            delta: vec![0.0; n],
            previous: None,
            delayed: source == Source::Positions || gyro,
            first: None,
            rows: 0,
            fit: gyro.then(|| GyroFit::new(options.gyro_unit)),
            slip: SlipFit::new(odometry.wheels.clone(), odometry.diagonal.clone()),
            residual: vec![0.0; n],
            first_residual: vec![0.0; n],
            out: Vec::with_capacity(COLUMNS.len() + n),
        }
    }

    /// Writes a row, with the residuals of the row (or, `first`, of the waiting first row)
    /// when they are emitted.
    fn write(&mut self, values: Out, line: u64, first: bool) -> Result<()> {
        finite_row(&values, &COLUMNS, line, crate::error::Suspect::Nothing)?;
        self.rows += 1;
        if !self.options.emit_slip {
            return Ok(self.writer.row(&values)?);
        }
        self.out.clear();
        self.out.extend_from_slice(&values);
        let residual = if first {
            &self.first_residual
        } else {
            &self.residual
        };
        self.out.extend_from_slice(residual);
        Ok(self.writer.row(&self.out)?)
    }

    /// The residuals of wheel speeds `omega` (rad/s, or angle changes over `dt` s), whose
    /// fitted J₀·u is in the scratch, kept for the row and added to the slip fit.
    fn residuals(&mut self, omega: &mut [f64], dt: f64) {
        for ((r, w), fitted) in self
            .residual
            .iter_mut()
            .zip(omega.iter_mut())
            .zip(&self.scratch)
        {
            *r = (*w - fitted) / dt;
            *w /= dt;
        }
        self.slip.add(omega, &self.residual);
    }

    /// One row of the file: its line, t (s), the wheel values and the gyro as read.
    pub(super) fn row(
        &mut self,
        line: u64,
        t: f64,
        values: &[f64],
        gyro: Option<f64>,
    ) -> Result<()> {
        let gyro = gyro.map(|g| g * self.options.gyro_unit.scale());
        let Some(mut prev) = self.previous.take() else {
            return self.start(line, t, values, gyro);
        };
        self.interval(&mut prev, line, t, values, gyro)?;
        self.previous = Some(prev);
        Ok(())
    }

    /// The first row: at the start pose, written now or when the first interval is in.
    fn start(&mut self, line: u64, t: f64, values: &[f64], gyro: Option<f64>) -> Result<()> {
        let pose = self.options.start.0;
        let start_sc = pose[2].sin_cos();
        let (twist, world, slip) = match self.source {
            Source::Speeds => {
                let (u, slip) = self.odometry.body_twist(values, &mut self.scratch);
                self.delta.copy_from_slice(values);
                let mut omega = std::mem::take(&mut self.delta);
                self.residuals(&mut omega, 1.0);
                self.delta = omega;
                self.first_residual.copy_from_slice(&self.residual);
                (u, to_world(start_sc, [u[0], u[1]]), slip)
            }
            Source::Positions => (BodyTwist::default(), [0.0; 2], 0.0),
        };
        let out = [
            t, pose[0], pose[1], pose[2], world[0], world[1], twist[2], slip,
        ];
        if self.delayed {
            self.first = Some((out, line));
        } else {
            self.write(out, line, false)?;
        }
        self.previous = Some(Box::new(Previous {
            t,
            line,
            pose,
            twist,
            world,
            angles: values.to_vec(),
            gyro,
            sc: start_sc,
        }));
        Ok(())
    }

    /// The interval from `prev` to this row: integrated, written (after the waiting first
    /// row), and kept as the next interval's start.
    fn interval(
        &mut self,
        prev: &mut Previous,
        line: u64,
        t: f64,
        values: &[f64],
        gyro: Option<f64>,
    ) -> Result<()> {
        check_increasing(t, line, prev.t, prev.line)?;
        let dt = t - prev.t;
        let p = prev.pose;
        let motion = self.motion(prev, values, dt);
        let dphi = self.heading_change(motion.displacement[2], gyro, prev.gyro);
        let phi = p[2] + dphi;
        let sc = phi.sin_cos();
        let (xy, world) = self.integrate(prev, &motion, dphi, sc, dt);
        let pose = [xy[0], xy[1], phi];
        let world = if self.source == Source::Positions {
            [(pose[0] - p[0]) / dt, (pose[1] - p[1]) / dt]
        } else {
            world
        };
        let (twist, slip) = (motion.twist, motion.slip);
        let rate = if gyro.is_some() { dphi / dt } else { twist[2] };
        if let Some((mut values, line0)) = self.first.take() {
            if self.source == Source::Positions {
                values[4..].copy_from_slice(&[world[0], world[1], rate, slip]);
            } else {
                values[6] = rate;
            }
            // Positions: the first row takes the first interval's slip, residuals too.
            self.write(values, line0, self.source == Source::Speeds)?;
        }
        self.write(
            [t, pose[0], pose[1], pose[2], world[0], world[1], rate, slip],
            line,
            false,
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
    }

    /// The interval's body displacement and the row's twist and slip: the trapezoid of the
    /// two rows' twists for speeds, J₀⁺ of the angle changes for positions.
    fn motion(&mut self, prev: &Previous, values: &[f64], dt: f64) -> Motion {
        match self.source {
            Source::Speeds => {
                let (u, slip) = self.odometry.body_twist(values, &mut self.scratch);
                self.delta.copy_from_slice(values);
                let mut omega = std::mem::take(&mut self.delta);
                self.residuals(&mut omega, 1.0);
                self.delta = omega;
                let d = [0, 1, 2].map(|k| 0.5 * (prev.twist[k] + u[k]) * dt);
                Motion {
                    displacement: d,
                    twist: u,
                    slip,
                }
            }
            Source::Positions => {
                for ((d, v), a) in self.delta.iter_mut().zip(values).zip(&prev.angles) {
                    *d = v - a;
                }
                let (d, slip) = self.odometry.body_twist(&self.delta, &mut self.scratch);
                let mut omega = std::mem::take(&mut self.delta);
                self.residuals(&mut omega, dt);
                self.delta = omega;
                Motion {
                    displacement: d.0,
                    twist: BodyTwist(d.0.map(|v| v / dt)),
                    slip: slip / dt,
                }
            }
        }
    }

    /// The interval's heading change: the wheels' `wheels`, or with a gyro its change, by
    /// whole turns the one nearest the wheels': a gyro that wraps at ±180° and one that
    /// counts on both read right. (The gyro is in radians as read; the fit also tries the
    /// other one.)
    fn heading_change(&mut self, wheels: f64, gyro: Option<f64>, before: Option<f64>) -> f64 {
        match (gyro, before, self.fit.as_mut()) {
            (Some(g), Some(g0), Some(fit)) => fit.add(wheels, g - g0),
            _ => wheels,
        }
    }

    /// The row's x, y and world velocity (speeds; positions: the translation's own) by the
    /// chosen rule, the heading turning by `dphi` to the one of `sc`.
    fn integrate(
        &self,
        prev: &Previous,
        motion: &Motion,
        dphi: f64,
        sc: (f64, f64),
        dt: f64,
    ) -> ([f64; 2], [f64; 2]) {
        let (p, d, twist) = (prev.pose, motion.displacement, motion.twist);
        match (self.options.integration, self.source) {
            (Integration::ExactArc, _) => {
                let step = to_world(prev.sc, arc([d[0], d[1], dphi]));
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
        }
    }

    /// After the last row: the rows written and the gyro fit, or an error for a file too
    /// short to integrate.
    pub(super) fn finish(self) -> Result<(u64, Option<GyroFit>, SlipFit)> {
        if self.previous.is_none() {
            return Err(Error::TooShort {
                samples: 0,
                needed: 1,
                reason: "odometry integrates the rows of the file",
            });
        }
        if self.first.is_some() {
            return Err(Error::TooShort {
                samples: 1,
                needed: 2,
                reason: if self.source == Source::Positions {
                    "encoder positions give a motion only between two rows"
                } else {
                    "a gyro gives a heading rate only between two rows"
                },
            });
        }
        self.writer.finish()?;
        Ok((self.rows, self.fit, self.slip))
    }
}
