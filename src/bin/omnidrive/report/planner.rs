//! `omnidrive check` on a planner's trajectory: where each broken limit first breaks, in the
//! planner's terms (time, distance along the path, the waypoint before it), and how long the
//! trajectory must take beside how long the planner made it.

use std::fmt;

use omnidrive::check::LimitReport;
use omnidrive::path::State;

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
    /// The distance travelled at each state's time (the reference point's path length).
    pub fn along(states: &[(State, u64)]) -> Vec<(f64, f64)> {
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
        let mut broken: Vec<(f64, String, &str, f64, f64)> = report
            .wheels
            .iter()
            .flat_map(|w| {
                w.limits.iter().filter_map(move |l| {
                    l.first_exceeded_t
                        .map(|t| (t, w.name.clone(), l.limit.name(), l.peak_ratio, l.peak_t))
                })
            })
            .collect();
        broken.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (t, wheel, limit, ratio, peak_t) in &broken {
            let after = match c.waypoint_before(*t) {
                Some((i, tw)) => format!(", after waypoint {i} (t = {} s)", fixed(tw, 3)),
                None => String::new(),
            };
            let ratio = if ratio.is_finite() {
                format!("{}×", fixed(*ratio, 3))
            } else {
                "a lifting wheel".into()
            };
            writeln!(
                f,
                "  {wheel} {limit}: broken from t = {} s, {} m along the path{after}; peak {ratio} the limit at t = {} s",
                fixed(*t, 3),
                fixed(c.distance_at(*t), 3),
                fixed(*peak_t, 3),
            )?;
        }
        let planner = c.planner;
        match report.slowdown {
            Some(k) if k > 1.0 => write!(
                f,
                "slowed down {}×: {} s instead of {planner}'s {} s",
                fixed(k, 4),
                fixed(k * duration, 3),
                fixed(duration, 3)
            )?,
            Some(_) => write!(f, "{planner}'s {} s keep every limit", fixed(duration, 3))?,
            None => write!(f, "no slowdown of {planner}'s timing keeps every limit")?,
        }
        match &c.retimed {
            Ok(d) => writeln!(
                f,
                "; retimed for this robot: {} s ({}× {planner}'s; `omnidrive retime -o FAST.traj`)",
                fixed(*d, 3),
                fixed(d / duration, 3)
            ),
            Err(why) => writeln!(f, "; retime finds no timing: {why}"),
        }
    }
}
