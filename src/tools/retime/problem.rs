//! What the passes solve on: the path's grid and every point's wheel terms (SPEC 10's limit
//! model along the path), shared by `retime` and the solver's own timing ([`super::bench`]).

use super::bounds::Bounds;
use super::grid::Grid;
use crate::drive::{Dynamics, Kinematics, PathTerms, STANDSTILL};
use crate::error::{Error, Result};
use crate::model::{Convention, Robot};

/// A path ready for the passes.
pub struct Problem {
    /// The grid of the poses.
    pub grid: Grid,
    /// The robot's torque map (`None` without mass).
    pub dynamics: Option<Dynamics>,
    /// Every point's wheel terms, per segment.
    pub terms: Vec<Vec<Vec<PathTerms>>>,
}

impl Problem {
    /// The grid of `poses` for `robot` and its wheel terms.
    pub fn new(robot: &Robot, poses: &[[f64; 3]]) -> Result<Problem> {
        let grid =
            Grid::new(poses, robot.max_distance().max(1e-9)).ok_or_else(|| Error::Retime {
                problem: "every pose is the same: there is no path to time".into(),
            })?;
        let kinematics = Kinematics::new(robot, Convention::Corrected);
        let dynamics = Dynamics::new(robot, Convention::Corrected, STANDSTILL);
        let terms = point_terms(&grid, &kinematics, dynamics.as_ref());
        Ok(Problem {
            grid,
            dynamics,
            terms,
        })
    }
}

/// The speed² cap of every point under `bounds`.
pub fn caps(terms: &[Vec<Vec<PathTerms>>], bounds: &Bounds) -> Vec<Vec<f64>> {
    terms
        .iter()
        .map(|seg| seg.iter().map(|t| bounds.speed_cap(t)).collect())
        .collect()
}

/// Every point's wheel terms, per segment.
pub fn point_terms(
    grid: &Grid,
    kinematics: &Kinematics,
    dynamics: Option<&Dynamics>,
) -> Vec<Vec<Vec<PathTerms>>> {
    let n = kinematics.len();
    grid.segments
        .iter()
        .map(|seg| {
            (0..seg.points.len())
                .map(|j| {
                    let pose = grid.poses[seg.points[j]];
                    let mut out = vec![PathTerms::default(); n];
                    match dynamics {
                        Some(d) => d.path_terms(kinematics, pose, (seg.q1[j], seg.q2[j]), &mut out),
                        None => {
                            let mut w = vec![0.0; n];
                            kinematics.wheel_speeds(pose[2], seg.q1[j], &mut w);
                            for (o, w) in out.iter_mut().zip(w) {
                                o.speed = w;
                            }
                        }
                    }
                    out
                })
                .collect()
        })
        .collect()
}
