//! `omnidrive check` with a trajectory: the limit table.

use std::fmt;

use omnidrive::drive::limits::Limit;
use omnidrive::tools::limits::LimitReport;

use super::{name_width, number};

/// A limit report as a table.
pub struct LimitTable<'a>(pub &'a LimitReport);

impl fmt::Display for LimitTable<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let opt = |v: Option<f64>, p: usize| v.map_or("-".to_string(), |v| format!("{v:.p$}"));
        let width = name_width(self.0.wheels.iter().map(|w| w.name.as_str()));
        writeln!(
            f,
            "{:<width$}  {:>12} {:>8} {:>10}  {:>12} {:>8} {:>10}  {:>6}",
            "wheel", "peak |ω|", "at t", "max_speed", "peak |T|", "at t", "max_torque", "ok"
        )?;
        for w in &self.0.wheels {
            writeln!(
                f,
                "{:<width$}  {:>12.4} {:>8.3} {:>10}  {:>12} {:>8} {:>10}  {:>6}",
                w.name,
                w.peak_speed,
                w.peak_speed_t,
                opt(w.max_speed, 3),
                opt(w.peak_torque, 4),
                opt(w.peak_torque_t, 3),
                opt(w.max_torque, 3),
                if w.within_limits { "yes" } else { "NO" }
            )?;
        }
        writeln!(f)?;
        writeln!(
            f,
            "{:<width$}  {:<8} {:>12} {:>12} {:>8} {:>10}  {:>6}",
            "wheel", "limit", "value", "peak ratio", "at t", "slowdown", "ok"
        )?;
        for w in &self.0.wheels {
            for l in &w.limits {
                let unit = match l.limit {
                    Limit::Speed => "rad/s",
                    Limit::Torque => "N·m",
                    Limit::Voltage => "V",
                    Limit::Current => "A",
                    Limit::Traction => "μ",
                    Limit::Lift => "N",
                };
                let ratio = if l.peak_ratio.is_finite() {
                    format!("{:.4}", l.peak_ratio)
                } else {
                    "inf".into()
                };
                writeln!(
                    f,
                    "{:<width$}  {:<8} {:>12} {:>12} {:>8.3} {:>10}  {:>6}",
                    w.name,
                    l.limit.name(),
                    format!("{} {unit}", number(l.value)),
                    ratio,
                    l.peak_t,
                    opt(l.slowdown, 4),
                    if l.exceeded { "NO" } else { "yes" }
                )?;
            }
        }
        let verdict = if self.0.within_limits {
            "every wheel within its limits"
        } else {
            "a limit is exceeded"
        };
        writeln!(f, "{} samples: {verdict}", self.0.samples)?;
        match self.0.slowdown {
            Some(k) if k > 1.0 => {
                let binding: Vec<String> = self
                    .0
                    .wheels
                    .iter()
                    .flat_map(|w| {
                        w.limits
                            .iter()
                            .filter(move |l| l.slowdown == Some(k))
                            .map(move |l| format!("{} {}", w.name, l.limit.name()))
                    })
                    .collect();
                writeln!(
                    f,
                    "slowdown: run the path {k:.6} times slower (t → {k:.6}·t) to stay within every limit (set by {})",
                    binding.join(", ")
                )
            }
            Some(_) => writeln!(f, "slowdown: 1 (no slowdown needed)"),
            None => writeln!(
                f,
                "slowdown: none helps — a limit is broken even at rest (rolling resistance above a limit, or a wheel that lifts)"
            ),
        }
    }
}
