//! A gyro against the wheels: whether it is read in the unit it was logged in.

use std::f64::consts::TAU;

use crate::path::HeadingUnit;

/// Radians per degree.
const DEGREE: f64 = std::f64::consts::PI / 180.0;

/// The gyro against the wheels over every interval, each gyro change taken, by whole turns,
/// nearest the wheels' (as odometry takes it), once as read and once in the other unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroFit {
    /// Radians per unit of the file as read, and in the other unit.
    scales: (f64, f64),
    /// Σ|Δφ| of the wheels, rad.
    pub wheels: f64,
    /// Σ|Δgyro − Δφ| with the gyro as read (what odometry uses), rad.
    pub misfit: f64,
    /// Σ|Δgyro − Δφ| with the gyro in the other unit, rad.
    pub misfit_other: f64,
    /// Σ|Δgyro| in the other unit, rad.
    pub gyro_other: f64,
}

impl GyroFit {
    /// No interval yet, for a gyro read in `unit`: the other unit is degrees for radians
    /// and radians for degrees.
    pub(super) fn new(unit: HeadingUnit) -> Self {
        let other = match unit {
            HeadingUnit::Radians => DEGREE,
            HeadingUnit::Degrees => 1.0,
        };
        GyroFit {
            scales: (unit.scale(), other),
            wheels: 0.0,
            misfit: 0.0,
            misfit_other: 0.0,
            gyro_other: 0.0,
        }
    }

    /// One interval: the wheels turned `wheels` (rad), the gyro `read` (rad, in the unit it
    /// is read in). Returns the gyro's change as odometry uses it (rad).
    pub(super) fn add(&mut self, wheels: f64, read: f64) -> f64 {
        let nearest = |d: f64| d + TAU * ((wheels - d) / TAU).round();
        let used = nearest(read);
        let other = nearest(read / self.scales.0 * self.scales.1);
        self.wheels += wheels.abs();
        self.misfit += (used - wheels).abs();
        self.misfit_other += (other - wheels).abs();
        self.gyro_other += other.abs();
        used
    }

    /// See [`super::OdometrySummary::gyro_unit_suspect`]: the gyro as read misses the wheels by half
    /// their turning or more, and in the other unit by a quarter of that at most.
    pub(super) fn suspect(&self) -> Option<f64> {
        let wrong = self.wheels >= 0.5
            && self.misfit >= 0.5 * self.wheels
            && self.misfit_other <= 0.25 * self.misfit;
        wrong.then(|| self.gyro_other / self.wheels * (self.scales.0 / self.scales.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A gyro in degrees read as radians, and one in radians read as degrees, are suspects;
    /// one read right is not, even spinning nearly a turn between rows.
    #[test]
    fn a_gyro_is_suspect_when_the_other_unit_explains_the_wheels() {
        let run = |unit: HeadingUnit, read_per_row: f64, wheels_per_row: f64| {
            let mut fit = GyroFit::new(unit);
            for _ in 0..10 {
                fit.add(wheels_per_row, read_per_row);
            }
            fit.suspect()
        };
        let turn = 0.99 * TAU;
        // As read (radians), the wrapped change −0.01 turn is a 0.99 turn forward.
        assert_eq!(run(HeadingUnit::Radians, turn - TAU, turn), None);
        let deg = run(HeadingUnit::Radians, 0.2f64.to_degrees(), 0.2).unwrap();
        assert!((deg - 1.0 / DEGREE).abs() < 1e-9, "{deg}");
        let rad = run(HeadingUnit::Degrees, 0.2 * DEGREE, 0.2).unwrap();
        assert!((rad - DEGREE).abs() < 1e-12, "{rad}");
        assert_eq!(run(HeadingUnit::Degrees, 0.2, 0.2), None);
        // Too little turning to tell.
        assert_eq!(run(HeadingUnit::Radians, 0.04f64.to_degrees(), 0.04), None);
    }
}
