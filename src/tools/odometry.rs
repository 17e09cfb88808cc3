//! The way back (`omnidrive odometry`): wheel speeds → body twist → path.
//!
//! The body twist that best explains the wheel speeds is u = J₀⁺·ω (least squares, the
//! pseudo-inverse built once per robot); the heading and then x, y are integrated by the same
//! trapezoid rule as twist input (SPEC 3). What no rigid motion explains, ‖ω − J₀·u‖, is the
//! `slip`: zero for consistent wheels, and for N > 3 a sign of slipping or mis-configured
//! wheels (for N = 3 every set of wheel speeds is some rigid motion).

use std::io::{Read, Write};

use crate::drive::Kinematics;
use crate::error::{Error, Result};
use crate::io::{CsvIn, RowWriter, parse_cell};
use crate::model::{Convention, Robot};
use crate::path::integrate::{Integrator, check_increasing};

/// Output columns.
pub const COLUMNS: [&str; 8] = ["t", "x", "y", "phi", "dx", "dy", "dphi", "slip"];

/// J₀ and its pseudo-inverse for one robot.
pub struct Odometry {
    kinematics: Kinematics,
    /// Rows of J₀⁺ (3×N).
    pinv: [Vec<f64>; 3],
    names: Vec<String>,
}

impl Odometry {
    /// Prepares `robot` (corrected convention).
    pub fn new(robot: &Robot) -> Self {
        Odometry {
            kinematics: Kinematics::new(robot, Convention::Corrected),
            pinv: robot.matrices(Convention::Corrected).j0_pinv.clone(),
            names: robot
                .wheels
                .iter()
                .map(|w| format!("omega_{}", w.name))
                .collect(),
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

    /// Reads `t` and `omega_<name>` for every wheel from `input` and writes
    /// `t,x,y,phi,dx,dy,dphi,slip` to `output`, integrating from `start` (x, y, φ in rad).
    pub fn run<R: Read, W: Write>(
        &self,
        input: R,
        output: W,
        start: [f64; 3],
        delimiter: u8,
    ) -> Result<u64> {
        let mut reader = CsvIn::new(input, delimiter)?;
        let find = |wanted: &str| -> Result<usize> {
            reader.find(wanted).ok_or_else(|| {
                Error::header(format!(
                    "missing column '{wanted}' (odometry needs t and omega_<name> for every wheel: {})",
                    self.names.join(", ")
                ))
            })
        };
        let t_col = find("t")?;
        let omega_cols: Vec<usize> = self.names.iter().map(|n| find(n)).collect::<Result<_>>()?;

        let mut writer = RowWriter::new(output, None, delimiter);
        writer.header(&COLUMNS.map(String::from))?;
        let n = omega_cols.len();
        let (mut omega, mut scratch) = (vec![0.0; n], vec![0.0; n]);
        let mut integrator = Integrator::new(start);
        let mut previous: Option<(f64, u64)> = None;
        let mut record = csv::ByteRecord::new();
        let mut rows = 0;
        while let Some(line) = reader.next_record(&mut record)? {
            let t = parse_cell(&record[t_col], line, "t")?;
            for (o, (&c, name)) in omega.iter_mut().zip(omega_cols.iter().zip(&self.names)) {
                *o = parse_cell(&record[c], line, name)?;
            }
            if let Some((t0, l0)) = previous {
                check_increasing(t, line, t0, l0)?;
            }
            previous = Some((t, line));
            let (u, slip) = self.body_twist(&omega, &mut scratch);
            let (pose, twist) = integrator.next(t, [u[0], u[1]], u[2], true);
            let values = [
                t, pose[0], pose[1], pose[2], twist[0], twist[1], twist[2], slip,
            ];
            if let Some(k) = values.iter().position(|v| !v.is_finite()) {
                return Err(Error::Row {
                    line,
                    problem: format!("column '{}' comes out as {}", COLUMNS[k], values[k]),
                });
            }
            writer.row(&values)?;
            rows += 1;
        }
        writer.finish()?;
        Ok(rows)
    }
}
