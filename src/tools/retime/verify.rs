//! The verification of a timing: the rows are judged exactly as `omnidrive check` would judge
//! the file they make, so that what retime writes passes it.

use crate::convert::{Converter, Options};
use crate::drive::Split;
use crate::drive::limits::{WheelLimits, WheelState, wheel_states};
use std::ops::Range;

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
    ///
    /// A long file is judged in two halves on two threads. A state needs only the samples of
    /// its derivative window (the heading is never unwrapped: the rows turn less than π from
    /// one to the next), so each half is read with a window's worth of rows of the other one
    /// around it and keeps only its own rows' verdicts: the same verdicts as one pass.
    pub fn broken(&self, rows: &[[f64; 4]]) -> Result<Vec<(usize, f64)>> {
        let w = PathOptions::default().stencil.window();
        let mid = rows.len() / 2;
        if rows.len() < SPLIT {
            return self.broken_in(rows, 0..rows.len());
        }
        let (first, second) = std::thread::scope(|scope| {
            let second = std::thread::Builder::new()
                .spawn_scoped(scope, || self.broken_in(rows, mid..rows.len()))
                .ok();
            let first = self.broken_in(rows, 0..mid);
            let second = match second {
                Some(h) => h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)),
                None => self.broken_in(rows, mid..rows.len()),
            };
            (first, second)
        });
        let (mut first, second) = (first?, second?);
        debug_assert!(w < mid);
        first.extend(second);
        Ok(first)
    }

    /// [`Checker::broken`] for the rows in `keep`, read with a derivative window of rows
    /// around them.
    fn broken_in(&self, rows: &[[f64; 4]], keep: Range<usize>) -> Result<Vec<(usize, f64)>> {
        let w = PathOptions::default().stencil.window();
        let from = keep.start.saturating_sub(w);
        let to = (keep.end + w).min(rows.len());
        let n = self.robot.wheels.len();
        let (mut splits, mut states) = (vec![Split::default(); n], vec![WheelState::default(); n]);
        let (mut omega, mut torque) = (vec![0.0; n], vec![0.0; n]);
        let has_mass = self.robot.body.is_some();
        let mut builder = StateBuilder::new(Form::Pose, PathOptions::default());
        let mut broken = Vec::new();
        let mut judge = |ready: &[(State, u64)]| {
            for (s, line) in ready {
                let row = *line as usize - 2;
                if !keep.contains(&row) {
                    continue;
                }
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
                    .map(|(st, l)| l.worst_ratio(st))
                    .fold(0.0, f64::max);
                if worst > 1.0 || !worst.is_finite() {
                    broken.push((row, worst));
                }
            }
        };
        for (k, r) in rows.iter().enumerate().take(to).skip(from) {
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

/// Rows from which a check runs on two threads.
const SPLIT: usize = 4000;

#[cfg(test)]
mod tests {
    use super::*;

    /// Judged in two halves on two threads, a long file gets the verdicts of one pass.
    #[test]
    fn two_halves_judge_as_one_pass() {
        let robot = Robot::from_yaml(include_str!("../../../robots/omni4.yaml")).unwrap();
        let check = Checker::new(&robot).unwrap();
        let rows: Vec<[f64; 4]> = (0..SPLIT + 501)
            .map(|k| {
                let t = k as f64 * 0.002;
                [
                    t,
                    0.25 * (4.0 * t).sin(),
                    0.1 * (3.0 * t).sin(),
                    0.5 * t.sin(),
                ]
            })
            .collect();
        let split = check.broken(&rows).unwrap();
        let whole = check.broken_in(&rows, 0..rows.len()).unwrap();
        assert_eq!(split, whole);
        let mid = rows.len() / 2;
        assert!(split.iter().any(|b| b.0 < mid) && split.iter().any(|b| b.0 >= mid));
        assert!(split.len() < rows.len(), "some rows keep the limits");
    }
}
