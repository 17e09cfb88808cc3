//! The verification of a timing: the rows are judged exactly as `omnidrive check` would judge
//! the file they make, so that what retime writes passes it.

use crate::convert::{Converter, Options};
use crate::drive::Split;
use crate::drive::limits::{Limit, WheelLimits, WheelState, wheel_states};
use crate::error::Result;
use crate::model::Robot;
use crate::path::{Form, PathOptions, Sample, State, StateBuilder};

/// `check` with the default options, reporting the rows where some limit is broken.
pub struct Checker<'a> {
    robot: &'a Robot,
    converter: Converter,
    limits: Vec<WheelLimits>,
}

impl<'a> Checker<'a> {
    pub fn new(robot: &'a Robot) -> Result<Self> {
        Ok(Checker {
            robot,
            converter: Converter::new(robot, Options::default())?,
            limits: WheelLimits::of(robot),
        })
    }

    /// The 0-based rows (t, x, y, φ) where a limit is exceeded, with the largest ratio to a
    /// limit there: the states `check` would compute from the file these rows make (numbers
    /// are written in their shortest round-trip form, so reading them back gives these values).
    pub fn broken(&self, rows: &[[f64; 4]]) -> Result<Vec<(usize, f64)>> {
        let n = self.robot.wheels.len();
        let (mut splits, mut states) = (vec![Split::default(); n], vec![WheelState::default(); n]);
        let (mut omega, mut torque) = (vec![0.0; n], vec![0.0; n]);
        let has_mass = self.robot.body.is_some();
        let mut builder = StateBuilder::new(Form::Pose, PathOptions::default());
        let mut broken = Vec::new();
        let mut judge = |ready: &[(State, u64)]| {
            for (s, line) in ready {
                self.converter.commands(s, &mut omega, &mut torque);
                let torque = if has_mass { &torque[..] } else { &[][..] };
                wheel_states(
                    self.converter.drive(),
                    s,
                    (&omega, torque),
                    &mut splits,
                    &mut states,
                );
                let worst = states
                    .iter()
                    .zip(&self.limits)
                    .flat_map(|(st, l)| Limit::ALL.iter().filter_map(|&k| l.ratio(k, st)))
                    .fold(0.0, f64::max);
                if worst > 1.0 || !worst.is_finite() {
                    broken.push((*line as usize - 2, worst));
                }
            }
        };
        for (k, r) in rows.iter().enumerate() {
            let sample = Sample {
                t: r[0],
                values: [r[1], r[2], r[3]],
            };
            judge(builder.push(sample, k as u64 + 2)?);
        }
        judge(builder.finish()?);
        Ok(broken)
    }
}
