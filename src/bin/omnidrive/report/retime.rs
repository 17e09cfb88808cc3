//! `omnidrive retime`'s one-line summary.

use std::fmt;

use omnidrive::retime::RetimeSummary;

use super::fixed;

/// The summary line on standard error.
pub struct RetimeLine<'a>(pub &'a RetimeSummary);

impl fmt::Display for RetimeLine<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = self.0;
        write!(f, "retime: {} s (", fixed(s.duration, 3))?;
        match (s.input_duration, s.uniform) {
            (None, _) => write!(f, "the input has no timing)")?,
            (Some(d), Some(u)) => write!(
                f,
                "input {} s; uniform slowdown {} s)",
                fixed(d, 3),
                fixed(u, 3)
            )?,
            (Some(d), None) => write!(
                f,
                "input {} s; no uniform slowdown keeps the limits)",
                fixed(d, 3)
            )?,
        }
        // Only the limits that bind at a share that shows: "voltage 0 %" is not binding.
        let binding: Vec<String> = s
            .binding
            .iter()
            .map(|(limit, share)| (limit, (100.0 * share).round()))
            .filter(|(_, percent)| *percent > 0.0)
            .map(|(limit, percent)| format!("{} {percent:.0} %", limit.name()))
            .collect();
        let planner: Vec<String> = s
            .planner_binding
            .iter()
            .map(|(limit, share)| (limit, (100.0 * share).round()))
            .filter(|(_, percent)| *percent > 0.0)
            .map(|(limit, percent)| format!("{} {percent:.0} %", limit.name()))
            .collect();
        if !binding.is_empty() {
            write!(
                f,
                "; a limit binds on {:.0} % of the path ({})",
                100.0 * s.bound,
                binding.join(", ")
            )?;
        } else if s.binding.is_empty() {
            write!(f, "; no limit binds")?;
        } else {
            write!(f, "; no limit binds at 0.5 % of the path or more")?;
        }
        if !planner.is_empty() {
            write!(f, "; the planner's limits bind ({})", planner.join(", "))?;
        }
        write!(
            f,
            "; highest {:.2} % of a limit; {} rows, {} repair rounds",
            100.0 * s.peak,
            s.rows,
            s.repairs
        )?;
        if s.dropped > 0 {
            write!(
                f,
                "; {} poses dropped (repeats, or too close to the one before for their times to differ)",
                s.dropped
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use omnidrive::drive::limits::Limit;
    use omnidrive::path::HeadingSpan;
    use omnidrive::retime::PlannerLimit;

    fn summary(duration: f64, binding: Vec<(Limit, f64)>) -> RetimeSummary {
        RetimeSummary {
            duration,
            input_duration: Some(2.0),
            uniform: Some(3e17),
            bound: binding.iter().map(|b| b.1).fold(0.0, f64::max),
            binding,
            planner_binding: vec![],
            repairs: 0,
            peak: 0.995,
            dropped: 0,
            rows: 3,
            heading: HeadingSpan::default(),
        }
    }

    #[test]
    fn the_summary_keeps_tiny_durations_and_lists_only_limits_that_bind() {
        let line = RetimeLine(&summary(
            1.5344e-4,
            vec![(Limit::Torque, 0.49), (Limit::Voltage, 0.004)],
        ))
        .to_string();
        assert_eq!(
            line,
            "retime: 1.534e-4 s (input 2.000 s; uniform slowdown 3.000e17 s); a limit binds on \
             49 % of the path (torque 49 %); highest 99.50 % of a limit; 3 rows, 0 repair rounds"
        );
        let none = RetimeLine(&summary(7.16, vec![(Limit::Voltage, 0.004)])).to_string();
        assert!(
            none.starts_with("retime: 7.160 s (input 2.000 s;")
                && none.contains("; no limit binds at 0.5 % of the path or more;")
                && !none.contains("voltage"),
            "{none}"
        );
        let empty = RetimeLine(&summary(7.16, vec![])).to_string();
        assert!(empty.contains("; no limit binds;"), "{empty}");
    }

    /// A path without timing says so in place of its duration and slowdown, and the
    /// planner's limits that bind are named.
    #[test]
    fn an_untimed_path_and_the_planners_limits_that_bind_are_named() {
        let mut s = summary(3.25, vec![(Limit::Torque, 0.2)]);
        s.input_duration = None;
        s.uniform = None;
        s.planner_binding = vec![
            (PlannerLimit::Velocity, 0.61),
            (PlannerLimit::AngularAcceleration, 0.001),
        ];
        let line = RetimeLine(&s).to_string();
        assert!(
            line.starts_with(
                "retime: 3.250 s (the input has no timing); a limit binds on 20 % of the path \
                 (torque 20 %); the planner's limits bind (max velocity 61 %);"
            ),
            "{line}"
        );
    }
}
