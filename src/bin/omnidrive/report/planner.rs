//! `omnidrive check` on a planner's trajectory: where each broken limit first breaks, in the
//! planner's terms (time, distance along the path, the waypoint before it), and how long the
//! trajectory must take beside how long the planner made it.

use std::fmt;

use omnidrive::Robot;
use omnidrive::check::LimitReport;
use omnidrive::path::{PathOptions, State};
use omnidrive::planner::Timed;
use omnidrive::retime::{RetimeOptions, retime_states};
use serde_json::{Value, json};

use super::fixed;

/// What the planner's file says about its trajectory, beside the limit check.
pub struct PlannerContext {
    /// "Choreo", for the lines.
    pub planner: &'static str,
    /// The trajectory's name in the file.
    pub name: String,
    /// The split read, if one was.
    pub split: Option<usize>,
    /// Its samples' times and their distance along the path (m, of the reference point).
    pub along: Vec<(f64, f64)>,
    /// The waypoints' times, s.
    pub waypoints: Vec<f64>,
    /// What `retime` makes of the same geometry: its duration, or why none.
    pub retimed: Result<f64, String>,
}

impl PlannerContext {
    /// The context of the trajectory `timed` of `planner` for `robot`, retimed with the
    /// path options it was read with.
    pub fn new(planner: &'static str, timed: &Timed, robot: &Robot, path: &PathOptions) -> Self {
        // As `retime` would time it: at the trajectory's own speeds at its ends.
        let path_only = RetimeOptions {
            path: *path,
            ..RetimeOptions::default()
        };
        let options = timed.retime_options(path_only, (false, false));
        let (start_speed, end_speed) = (options.start_speed, options.end_speed);
        let retimed = retime_states(robot, &timed.states, true, options)
            .map(|r| r.summary.duration)
            .map_err(|e| {
                // The speeds at the ends are the trajectory's own, not an option of check's.
                if start_speed > 0.0 || end_speed > 0.0 {
                    format!(
                        "none from the trajectory's own speeds at its ends ({} and {} m/s)",
                        super::number(start_speed),
                        super::number(end_speed)
                    )
                } else {
                    crate::flags::message(&e)
                }
            });
        PlannerContext {
            planner,
            name: timed.trajectory.name.clone(),
            split: timed.split,
            along: PlannerContext::along(&timed.states),
            waypoints: timed.waypoints(),
            retimed,
        }
    }

    /// The same as JSON, beside the limit report's own fields.
    pub fn json(&self, report: &LimitReport) -> Value {
        let duration = self.duration();
        let breaks: Vec<Value> = self
            .broken(report)
            .into_iter()
            .map(|b| {
                json!({
                    "wheel": b.wheel,
                    "limit": b.limit,
                    "first_exceeded_t": b.t,
                    "distance": self.distance_at(b.t),
                    "after_waypoint": self.waypoint_before(b.t).map(|(i, _)| i),
                    "peak_ratio": b.ratio.is_finite().then_some(b.ratio),
                    "peak_t": b.peak_t,
                })
            })
            .collect();
        json!({
            "planner": self.planner,
            "name": self.name,
            "split": self.split,
            "duration": duration,
            "length": self.along.last().map_or(0.0, |a| a.1),
            "waypoints": self.waypoints,
            "breaks": breaks,
            "slowed_duration": report.slowdown.map(|k| k * duration),
            "retimed_duration": self.retimed.as_ref().ok(),
            "retime_error": self.retimed.as_ref().err(),
        })
    }

    /// Every broken limit, first broken first.
    fn broken<'a>(&self, report: &'a LimitReport) -> Vec<Broken<'a>> {
        let mut broken: Vec<Broken<'a>> = report
            .wheels
            .iter()
            .flat_map(|w| {
                w.limits.iter().filter_map(move |l| {
                    l.first_exceeded_t.map(|t| Broken {
                        t,
                        wheel: &w.name,
                        limit: l.limit.name(),
                        ratio: l.peak_ratio,
                        peak_t: l.peak_t,
                    })
                })
            })
            .collect();
        broken.sort_by(|a, b| a.t.total_cmp(&b.t));
        broken
    }

    /// The distance travelled at each state's time (the reference point's path length).
    fn along(states: &[(State, u64)]) -> Vec<(f64, f64)> {
        let mut d = 0.0;
        let mut last: Option<[f64; 2]> = None;
        states
            .iter()
            .map(|(s, _)| {
                let p = [s.pose[0], s.pose[1]];
                if let Some(q) = last {
                    d += (p[0] - q[0]).hypot(p[1] - q[1]);
                }
                last = Some(p);
                (s.t, d)
            })
            .collect()
    }

    /// The distance along the path at time `t` (at the sample at or before it).
    fn distance_at(&self, t: f64) -> f64 {
        let i = self.along.partition_point(|&(ts, _)| ts <= t);
        self.along[i.saturating_sub(1)].1
    }

    /// The 0-based index and time of the last waypoint at or before `t`.
    fn waypoint_before(&self, t: f64) -> Option<(usize, f64)> {
        let i = self.waypoints.partition_point(|&w| w <= t);
        i.checked_sub(1).map(|i| (i, self.waypoints[i]))
    }

    /// The trajectory's duration, s.
    fn duration(&self) -> f64 {
        match (self.along.first(), self.along.last()) {
            (Some(a), Some(b)) => b.0 - a.0,
            _ => 0.0,
        }
    }
}

/// A broken limit of a wheel: where it first breaks, and its peak.
struct Broken<'a> {
    t: f64,
    wheel: &'a str,
    limit: &'static str,
    ratio: f64,
    peak_t: f64,
}

/// The planner's lines of a check.
pub struct PlannerLines<'a>(pub &'a LimitReport, pub &'a PlannerContext);

impl fmt::Display for PlannerLines<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (report, c) = (self.0, self.1);
        let split = c.split.map_or(String::new(), |k| format!(", split {k}"));
        let duration = c.duration();
        writeln!(
            f,
            "{} trajectory \"{}\"{split}: {} s, {} m, {} waypoints",
            c.planner,
            c.name,
            fixed(duration, 3),
            fixed(c.along.last().map_or(0.0, |a| a.1), 3),
            c.waypoints.len()
        )?;
        for b in c.broken(report) {
            let after = match c.waypoint_before(b.t) {
                Some((i, tw)) => format!(", after waypoint {i} (t = {} s)", fixed(tw, 3)),
                None => String::new(),
            };
            let ratio = if b.ratio.is_finite() {
                format!("{}×", fixed(b.ratio, 3))
            } else {
                "a lifting wheel".into()
            };
            writeln!(
                f,
                "  {} {}: broken from t = {} s, {} m along the path{after}; peak {ratio} the limit at t = {} s",
                b.wheel,
                b.limit,
                fixed(b.t, 3),
                fixed(c.distance_at(b.t), 3),
                fixed(b.peak_t, 3),
            )?;
        }
        match report.slowdown {
            Some(k) if k > 1.0 => write!(
                f,
                "slowed down {}×: {} s instead of the trajectory's {} s",
                super::factor_up(k, 4),
                fixed(k * duration, 3),
                fixed(duration, 3)
            )?,
            Some(_) => write!(
                f,
                "the trajectory's {} s keep every limit",
                fixed(duration, 3)
            )?,
            None => write!(
                f,
                "no slowdown of the trajectory's timing keeps every limit"
            )?,
        }
        match &c.retimed {
            Ok(d) => writeln!(
                f,
                "; retimed for this robot: {} s ({}× the trajectory's; `omnidrive retime -o FAST.traj`)",
                fixed(*d, 3),
                fixed(d / duration, 3)
            ),
            Err(why) => writeln!(f, "; retime finds no timing: {why}"),
        }
    }
}
