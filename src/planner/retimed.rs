//! A planner's file as `retime` takes it, and a retiming back as a Choreo trajectory: a
//! PathPlanner path's points as states and its constraints as retime's options, a Choreo
//! trajectory's own speeds at its ends, and the rows of a retiming with the input's
//! waypoints and splits as a [`choreo::Written`].

use super::pathplanner::{Constraints, Path};
use super::{Timed, choreo};
use crate::drive::{Dynamics, STANDSTILL};
use crate::frame::Pose;
use crate::model::{Convention, Robot};
use crate::path::State;
use crate::retime::{LimitZone, PlannerLimits, RetimeOptions, TimedRow};

/// Times this close (s) are the same waypoint's: below Choreo's 1e-5 s rounding, above a
/// double's resolution of the times of a match.
const SAME_TIME: f64 = 1e-9;

impl Path {
    /// Its points as states for [`crate::retime::retime_states`] (with `timed` false): their
    /// poses, and times that only order them (a path has no timing).
    pub fn states(&self) -> Vec<(State, u64)> {
        self.points
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let state = State {
                    t: i as f64,
                    pose: Pose([p.x, p.y, p.heading]),
                    ..State::default()
                };
                (state, i as u64)
            })
            .collect()
    }

    /// `options` with the path's own constraints: its global ones, and its constraint zones
    /// as runs of points, each with `options.planner`'s limits where those are tighter; its
    /// start and goal speeds, except where `kept` (start, end) says the options' own speed
    /// is to be kept.
    pub fn retime_options(&self, mut options: RetimeOptions, kept: (bool, bool)) -> RetimeOptions {
        let own = options.planner;
        options.planner = tighter(own, limits(&self.global));
        // Runs of points whose constraints are not the global ones: PathPlanner's zones, as
        // the points resolved them.
        let mut zones: Vec<LimitZone> = Vec::new();
        for (i, p) in self.points.iter().enumerate() {
            if p.constraints == self.global {
                continue;
            }
            let here = tighter(own, limits(&p.constraints));
            match zones.last_mut() {
                Some(z) if z.to + 1 == i && z.limits == here => z.to = i,
                _ => zones.push(LimitZone {
                    from: i,
                    to: i,
                    limits: here,
                }),
            }
        }
        options.zones = zones;
        if !kept.0 {
            options.start_speed = self.start_speed;
        }
        if !kept.1 {
            options.end_speed = self.end_speed;
        }
        options
    }

    /// The index of the point at each waypoint (the first at or past its position).
    pub fn waypoint_points(&self) -> Vec<usize> {
        let last = self.points.len().saturating_sub(1);
        (0..self.waypoints.len())
            .map(|k| {
                // A waypoint position reached but for rounding.
                let at = k as f64 - 1e-9;
                self.points
                    .partition_point(|p| p.waypoint_pos < at)
                    .min(last)
            })
            .collect()
    }
}

/// The planner limits of a PathPlanner path's constraints: their numbers, none where
/// infinite (the reader makes `unlimited` global constraints infinite; a zone's `unlimited`
/// flag is ignored and its numbers used, as PathPlannerLib does).
fn limits(c: &Constraints) -> PlannerLimits {
    let finite = |v: f64| v.is_finite().then_some(v);
    PlannerLimits {
        max_velocity: finite(c.max_velocity),
        max_acceleration: finite(c.max_acceleration),
        max_angular_velocity: finite(c.max_angular_velocity),
        max_angular_acceleration: finite(c.max_angular_acceleration),
    }
}

/// Each of `a`'s and `b`'s limits, the tighter where both set one.
fn tighter(a: PlannerLimits, b: PlannerLimits) -> PlannerLimits {
    let min = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, y) => x.or(y),
    };
    PlannerLimits {
        max_velocity: min(a.max_velocity, b.max_velocity),
        max_acceleration: min(a.max_acceleration, b.max_acceleration),
        max_angular_velocity: min(a.max_angular_velocity, b.max_angular_velocity),
        max_angular_acceleration: min(a.max_angular_acceleration, b.max_angular_acceleration),
    }
}

impl Timed {
    /// `options` with the trajectory's own speeds at its ends ([`Timed::end_speeds`]),
    /// except where `kept` (start, end) says the options' own speed is to be kept.
    pub fn retime_options(&self, mut options: RetimeOptions, kept: (bool, bool)) -> RetimeOptions {
        let (start, end) = self.end_speeds();
        if !kept.0 {
            options.start_speed = start;
        }
        if !kept.1 {
            options.end_speed = end;
        }
        options
    }

    /// The times of the waypoints within the states read (a split holds only some), to
    /// Choreo's rounding.
    pub fn waypoints(&self) -> Vec<f64> {
        let (first, last) = match (self.states.first(), self.states.last()) {
            (Some(a), Some(b)) => (a.0.t, b.0.t),
            _ => return Vec::new(),
        };
        self.trajectory
            .waypoints
            .iter()
            .copied()
            .filter(|&w| w >= first - SAME_TIME && w <= last + SAME_TIME)
            .collect()
    }

    /// The reference point's speeds at the ends of the states read: a split of a Choreo
    /// trajectory (or a whole one) that starts or ends moving is retimed to join its
    /// neighbours.
    pub fn end_speeds(&self) -> (f64, f64) {
        let speed = |s: &State| s.vel[0].hypot(s.vel[1]);
        match (self.states.first(), self.states.last()) {
            (Some(a), Some(b)) => (speed(&a.0), speed(&b.0)),
            _ => (0.0, 0.0),
        }
    }
}

/// What a retimed Choreo trajectory keeps of its input: its waypoints and split starts, as
/// increasing indices of the input's states.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Marks {
    /// The states at the waypoints.
    pub waypoints: Vec<usize>,
    /// The first state of each split (0 first).
    pub splits: Vec<usize>,
}

impl Marks {
    /// A path's own ends as its only waypoints, one split: `states` states.
    pub fn ends(states: usize) -> Marks {
        Marks {
            waypoints: vec![0, states.saturating_sub(1)],
            splits: vec![0],
        }
    }

    /// A PathPlanner path's waypoints.
    pub fn of_path(path: &Path) -> Marks {
        Marks {
            waypoints: path.waypoint_points(),
            splits: vec![0],
        }
    }

    /// A Choreo trajectory's waypoints (those within the split read) and split starts.
    pub fn of_trajectory(t: &Timed) -> Marks {
        let times: Vec<f64> = t.states.iter().map(|(s, _)| s.t).collect();
        let (first, last) = (times[0], times[times.len() - 1]);
        let waypoints = t
            .trajectory
            .waypoints
            .iter()
            .filter(|&&w| w >= first - 1e-9 && w <= last + 1e-9)
            .map(|&w| {
                times
                    .partition_point(|&s| s < w - 1e-9)
                    .min(times.len() - 1)
            })
            .collect();
        let splits = match t.split {
            Some(_) => vec![0],
            None => t.trajectory.splits.clone(),
        };
        Marks { waypoints, splits }
    }
}

/// The rows of a retiming of the poses `input` for `robot` as a Choreo trajectory named
/// `name` (Choreo keeps it equal to the file's stem), the input's `marks` where the rows
/// reach them; with why the module forces are zeros where they are.
pub fn choreo_of(
    robot: &Robot,
    name: &str,
    input: &[[f64; 3]],
    rows: &[TimedRow],
    marks: &Marks,
) -> (choreo::Written, Option<choreo::NoForces>) {
    let rho = robot.max_distance();
    let waypoints = marks_in_rows(input, &marks.waypoints, rows, rho)
        .into_iter()
        .map(|j| rows[j].t)
        .collect();
    let splits = marks_in_rows(input, &marks.splits, rows, rho);
    let map = choreo::ModuleMap::of(robot);
    let dynamics = Dynamics::new(robot, Convention::Corrected, STANDSTILL);
    let samples = rows
        .iter()
        .map(|r| {
            let s = State {
                t: r.t,
                pose: r.pose,
                vel: r.vel,
                acc: r.acc,
            };
            let forces = dynamics
                .as_ref()
                .map_or(([0.0; 4], [0.0; 4]), |d| map.forces(d, &s));
            choreo::Sample::of(&s, forces)
        })
        .collect();
    let written = choreo::Written {
        name: name.to_string(),
        samples,
        waypoints,
        splits,
        config: choreo::Config::of(robot),
    };
    (written, map.note())
}

/// Where the input's marks (increasing indices of input poses) fall in the retimed rows: for
/// each, the row nearest its pose (turning counted at the robot's size `rho`), searched
/// forward from the row of the mark before, so that a path that comes back near itself
/// keeps its order; the ends are the ends.
fn marks_in_rows(input: &[[f64; 3]], marks: &[usize], rows: &[TimedRow], rho: f64) -> Vec<usize> {
    let last_input = input.len().saturating_sub(1);
    let mut from = 0;
    marks
        .iter()
        .map(|&m| {
            let j = match m.min(last_input) {
                0 => 0,
                m if m == last_input => rows.len() - 1,
                m => {
                    let q = input[m];
                    let apart = |r: &TimedRow| {
                        let p = r.pose.0;
                        (p[0] - q[0]).hypot(p[1] - q[1]) + rho * (p[2] - q[2]).abs()
                    };
                    (from..rows.len())
                        .min_by(|&a, &b| apart(&rows[a]).total_cmp(&apart(&rows[b])))
                        .unwrap_or(from)
                }
            };
            from = j;
            j
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = include_str!("../../trajectories/frc_mecanum_example.path");

    /// The example's constraints as retime's: 4 m/s, 3 m/s², 540°/s, 720°/s² everywhere but
    /// its zone (1.5 m/s, 2 m/s², 360°/s, 540°/s² from waypoint 2.6 to the end), a caller's
    /// tighter limit in both, a looser one in neither; its speeds unless kept.
    #[test]
    fn a_paths_constraints_are_retimes_options_and_the_tighter_limit_holds() {
        let path = super::super::pathplanner::read(EXAMPLE.as_bytes()).unwrap();
        let options = path.retime_options(RetimeOptions::default(), (false, false));
        let deg = 1f64.to_radians();
        assert_eq!(options.planner.max_velocity, Some(4.0));
        assert_eq!(options.planner.max_acceleration, Some(3.0));
        assert!((options.planner.max_angular_velocity.unwrap() - 540.0 * deg).abs() < 1e-12);
        assert_eq!(options.zones.len(), 1);
        let zone = options.zones[0];
        // To the end, but for the last point, whose position passes 3.0 by rounding (as in
        // PathPlannerLib, which gives it the global constraints too).
        let last = path.points.len() - 1;
        assert!(zone.to == last || (zone.to + 1 == last && path.points[last].waypoint_pos > 3.0));
        assert!(path.points[zone.from].waypoint_pos >= 2.6);
        assert!(path.points[zone.from - 1].waypoint_pos < 2.6);
        assert_eq!(zone.limits.max_velocity, Some(1.5));
        let flags = RetimeOptions {
            planner: PlannerLimits {
                max_velocity: Some(1.0),
                max_acceleration: Some(10.0),
                ..PlannerLimits::default()
            },
            start_speed: 0.25,
            ..RetimeOptions::default()
        };
        let both = path.retime_options(flags, (true, false));
        assert_eq!(both.planner.max_velocity, Some(1.0));
        assert_eq!(both.planner.max_acceleration, Some(3.0));
        assert_eq!(both.zones[0].limits.max_velocity, Some(1.0));
        assert_eq!(both.zones[0].limits.max_acceleration, Some(2.0));
        assert_eq!((both.start_speed, both.end_speed), (0.25, 0.0));
        assert_eq!(path.waypoint_points()[0], 0);
        assert_eq!(
            *path.waypoint_points().last().unwrap(),
            path.points.len() - 1
        );
        assert_eq!(Marks::of_path(&path).waypoints.len(), 4);
    }

    /// Two zones with the same limits apart are two stretches: the points between them keep
    /// the global limits.
    #[test]
    fn zones_with_the_same_limits_apart_stay_apart() {
        let zone = r#""constraintZones": [
    {
      "name": "Early",
      "minWaypointRelativePos": 0.5,
      "maxWaypointRelativePos": 1.0,
      "constraints": {"maxVelocity": 1.5, "maxAcceleration": 2.0, "maxAngularVelocity": 360.0,
        "maxAngularAcceleration": 540.0, "nominalVoltage": 12.0, "unlimited": false}
    },"#;
        let text = EXAMPLE.replacen("\"constraintZones\": [", zone, 1);
        assert_ne!(text, EXAMPLE);
        let path = super::super::pathplanner::read(text.as_bytes()).unwrap();
        let options = path.retime_options(RetimeOptions::default(), (false, false));
        assert_eq!(options.zones.len(), 2, "{:?}", options.zones);
        let (early, late) = (options.zones[0], options.zones[1]);
        assert_eq!(early.limits, late.limits);
        assert!(early.to + 1 < late.from);
        for p in &path.points[early.to + 1..late.from] {
            assert_eq!(p.constraints, path.global);
        }
    }

    /// A Choreo trajectory's waypoints are its samples at their times (Choreo puts one
    /// there), and a "retiming" whose rows are those very states keeps every waypoint at its
    /// own time and sample.
    #[test]
    fn waypoints_are_found_at_their_samples_and_again_in_the_rows() {
        let bytes = include_bytes!("../../tests/data/choreo/swerve.traj");
        let options = super::super::ReadOptions::default();
        let timed = super::super::read(
            bytes,
            super::super::Format::Choreo,
            options,
            Default::default(),
        )
        .unwrap()
        .timed()
        .unwrap();
        let marks = Marks::of_trajectory(&timed);
        assert_eq!(marks.waypoints, [0, 27, 54]);
        assert_eq!(marks.splits, [0]);
        let robot = Robot::from_yaml(include_str!("../../robots/mecanum_frc.yaml")).unwrap();
        let rows: Vec<TimedRow> = timed
            .states
            .iter()
            .map(|(s, _)| TimedRow {
                t: s.t,
                pose: s.pose,
                vel: s.vel,
                acc: s.acc,
            })
            .collect();
        let poses: Vec<[f64; 3]> = rows.iter().map(|r| r.pose.0).collect();
        let (written, note) = choreo_of(&robot, "again", &poses, &rows, &marks);
        assert_eq!(written.waypoints, timed.trajectory.waypoints);
        assert_eq!(written.splits, [0]);
        assert_eq!(written.name, "again");
        assert!(note.is_none());
        // Marks in the middle are matched by pose, not sent to an end (where the robot moves:
        // samples 27 to 54 span 0.35 ms at rest, their poses the same to Choreo's rounding).
        let middle = Marks {
            waypoints: vec![0, 10, 20, 54],
            splits: vec![0, 15],
        };
        let (written, _) = choreo_of(&robot, "again", &poses, &rows, &middle);
        let at = |i: usize| rows[i].t;
        assert_eq!(written.waypoints, [at(0), at(10), at(20), at(54)]);
        assert_eq!(written.splits, [0, 15]);
    }
}
