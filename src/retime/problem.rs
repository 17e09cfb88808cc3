//! What the passes solve on: the path's grid and every point's wheel terms (SPEC 10's limit
//! model along the path), shared by `retime` and the solver's own timing ([`super::bench`]).

use super::bounds::Bounds;
use super::grid::Grid;
use super::lines::{Lines, PointLines};
use crate::drive::{Dynamics, Kinematics, PathTerms, STANDSTILL};
use crate::error::{Error, Result, RetimeProblem};
use crate::frame::WorldTwist;
use crate::model::{Convention, Robot};

/// The least ρ (m) that turns a spin into path length: a robot whose wheels all sit at its
/// centre still gives a spin in place a length.
const LEAST_RHO: f64 = 1e-9;

/// A path ready for the passes.
pub struct Problem {
    /// The grid of the poses.
    pub grid: Grid,
    /// The robot's torque map (`None` without mass).
    pub dynamics: Option<Dynamics>,
    /// Every point's wheel terms, per segment.
    pub terms: Terms,
}

impl Problem {
    /// The grid of `poses` for `robot` and its wheel terms.
    pub fn new(robot: &Robot, poses: &[[f64; 3]]) -> Result<Problem> {
        let grid = Grid::new(poses, robot.max_distance().max(LEAST_RHO))
            .ok_or(Error::retime(RetimeProblem::NoPath))?;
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
pub fn caps(terms: &Terms, bounds: &Bounds) -> Vec<Vec<f64>> {
    (0..terms.segments())
        .map(|seg| terms.points(seg).map(|t| bounds.speed_cap(t)).collect())
        .collect()
}

/// Every point's wheel terms, per segment, each point's wheels side by side in one block (a
/// point's terms are read together, a few times per pass).
pub struct Terms {
    /// Wheels of the robot (at least one).
    wheels: usize,
    /// Per segment, its points' terms in order.
    segments: Vec<Vec<PathTerms>>,
}

impl Terms {
    /// The wheel terms of point `k` of segment `seg`.
    pub fn point(&self, seg: usize, k: usize) -> &[PathTerms] {
        &self.segments[seg][k * self.wheels..(k + 1) * self.wheels]
    }

    /// The wheel terms of every point of segment `seg`, in order.
    pub fn points(&self, seg: usize) -> std::slice::ChunksExact<'_, PathTerms> {
        self.segments[seg].chunks_exact(self.wheels)
    }

    /// Segments.
    pub fn segments(&self) -> usize {
        self.segments.len()
    }
}

/// Every point's wheel terms.
fn point_terms(grid: &Grid, kinematics: &Kinematics, dynamics: Option<&Dynamics>) -> Terms {
    let n = kinematics.len().max(1);
    let mut w = vec![0.0; n];
    let segments = grid
        .segments
        .iter()
        .map(|seg| {
            let mut all = vec![PathTerms::default(); seg.points.len() * n];
            for (j, out) in all.chunks_exact_mut(n).enumerate() {
                let pose = grid.poses[seg.points[j]];
                match dynamics {
                    Some(d) => d.path_terms(kinematics, pose, (seg.q1[j], seg.q2[j]), out),
                    None => {
                        kinematics.wheel_speeds(pose[2], WorldTwist(seg.q1[j]), &mut w);
                        for (o, &w) in out.iter_mut().zip(&w) {
                            o.speed = w;
                        }
                    }
                }
            }
            all
        })
        .collect();
    Terms {
        wheels: n,
        segments,
    }
}

impl PointLines {
    /// The lines of every point of `terms` under `bounds` at the robot's aim.
    pub fn new(terms: &Terms, bounds: &Bounds) -> PointLines {
        let mut all = PointLines::none();
        if !bounds.has_lines() {
            return all;
        }
        let mut l = Lines::default();
        for seg in 0..terms.segments() {
            all.start_segment(terms.points(seg).len());
            for point in terms.points(seg) {
                let are_lines = bounds.lines(point, 1.0, &mut l);
                all.push(&l, are_lines);
            }
        }
        all
    }
}
