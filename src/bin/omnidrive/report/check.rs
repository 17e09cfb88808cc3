//! `omnidrive check` with a trajectory: the limit table.

use std::fmt;

use omnidrive::check::{BusReport, LimitReport, WheelPeaks};
use omnidrive::drive::limits::Limit;
use omnidrive::path::Form;

use super::{factor_up, fixed, name_width, number};

/// A limit report as a table.
pub struct LimitTable<'a>(pub &'a LimitReport);

impl fmt::Display for LimitTable<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let width = name_width(self.0.wheels.iter().map(|w| w.name.as_str()));
        self.peaks(f, width)?;
        if !self.0.feedforward.is_empty() {
            writeln!(f)?;
            super::robot::feedforward_table(f, width, &self.0.feedforward)?;
        }
        writeln!(f)?;
        self.limits(f, width)?;
        if let Some(bus) = &self.0.bus {
            writeln!(f)?;
            BusLines(bus).fmt(f)?;
        }
        self.verdict(f)
    }
}

/// An optional value with `p` decimals, `-` without one.
fn opt(v: Option<f64>, p: usize) -> String {
    v.map_or("-".to_string(), |v| fixed(v, p))
}

/// The peaks row's verdict: on the limits the row shows (max_speed, max_torque) and on no
/// other, `-` where it shows neither (the other limits have rows of their own below, and a
/// `NO` beside two `-` would read as a speed or torque exceeded).
fn shown_verdict(w: &WheelPeaks) -> &'static str {
    let mut shown = w
        .limits
        .iter()
        .filter(|l| matches!(l.limit, Limit::Speed | Limit::Torque))
        .peekable();
    if shown.peek().is_none() {
        "-"
    } else if shown.any(|l| l.exceeded) {
        "NO"
    } else {
        "yes"
    }
}

/// A limit's own slowdown with 4 decimals, rounded up; `none helps` where no slowdown keeps it
/// (its `-` read as a missing number beside the `NO` that judges it).
fn slowdown(k: Option<f64>) -> String {
    k.map_or("none helps".to_string(), |k| factor_up(k, 4))
}

impl LimitTable<'_> {
    /// Each wheel's peak speed and torque against its own limits.
    fn peaks(&self, f: &mut fmt::Formatter<'_>, width: usize) -> fmt::Result {
        writeln!(
            f,
            "{:<width$}  {:>12} {:>8} {:>10}  {:>12} {:>8} {:>10}  {:>6}",
            "wheel", "peak |ω|", "at t", "max_speed", "peak |T|", "at t", "max_torque", "ok"
        )?;
        for w in &self.0.wheels {
            writeln!(
                f,
                "{:<width$}  {:>12} {:>8} {:>10}  {:>12} {:>8} {:>10}  {:>6}",
                w.name,
                fixed(w.peak_speed, 4),
                fixed(w.peak_speed_t, 3),
                opt(w.max_speed, 3),
                opt(w.peak_torque, 4),
                opt(w.peak_torque_t, 3),
                opt(w.max_torque, 3),
                shown_verdict(w)
            )?;
        }
        Ok(())
    }

    /// Each wheel's limits: value, peak ratio, its time and the slowdown it needs.
    fn limits(&self, f: &mut fmt::Formatter<'_>, width: usize) -> fmt::Result {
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
                    Limit::Current | Limit::SupplyCurrent => "A",
                    Limit::Traction => "μ",
                    Limit::Lift => "N",
                    Limit::Brownout => "V",
                };
                let ratio = if l.peak_ratio.is_finite() {
                    fixed(l.peak_ratio, 4)
                } else {
                    "inf".into()
                };
                writeln!(
                    f,
                    "{:<width$}  {:<8} {:>12} {:>12} {:>8} {:>10}  {:>6}",
                    w.name,
                    l.limit.name(),
                    format!("{} {unit}", number(l.value)),
                    ratio,
                    fixed(l.peak_t, 3),
                    slowdown(l.slowdown),
                    if l.exceeded { "NO" } else { "yes" }
                )?;
            }
        }
        Ok(())
    }

    /// Whether every limit holds, and the slowdown that would make them.
    fn verdict(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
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
                    .chain(
                        self.0
                            .bus
                            .iter()
                            .filter_map(|b| b.brownout_limit.as_ref())
                            .filter(|l| l.slowdown == Some(k))
                            .map(|_| "the bus's brownout".to_string()),
                    )
                    .collect();
                let k = factor_up(k, 6);
                let set_by = binding.join(", ");
                // A twist file's times alone do not slow it down: its speeds must shrink too.
                let speeds = match self.0.form {
                    Some(Form::WorldTwist) => Some("vx, vy and omega"),
                    Some(Form::BodyTwist) => Some("vx_body, vy_body and omega"),
                    Some(Form::Pose) | None => None,
                };
                match speeds {
                    None => writeln!(
                        f,
                        "slowdown: run the path {k} times slower (t → {k}·t) to stay within every limit (set by {set_by})"
                    ),
                    Some(speeds) => writeln!(
                        f,
                        "slowdown: run the path {k} times slower to stay within every limit (set by {set_by}): in this twist file divide {speeds} by {k} and multiply t by {k} (scaling t alone changes no speed), or give it to `omnidrive retime`"
                    ),
                }
            }
            Some(_) => writeln!(f, "slowdown: 1 (no slowdown needed)"),
            None => writeln!(
                f,
                "slowdown: none helps — a limit is broken even at rest (rolling resistance above a limit, or a wheel that lifts)"
            ),
        }
    }
}

/// The bus of a robot whose battery is a map (SPEC 12): its lowest voltage, where and who
/// draws there, the brownout and the slowdown without the sag.
struct BusLines<'a>(&'a BusReport);

impl fmt::Display for BusLines<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let b = self.0;
        writeln!(
            f,
            "bus: battery {} V, {} Ω{}",
            number(b.voltage),
            number(b.resistance),
            b.brownout
                .map_or(String::new(), |v| format!(", brownout {} V", number(v)))
        )?;
        if let Some(t) = b.infeasible_t {
            writeln!(
                f,
                "  the battery cannot deliver the power the motors draw from t = {} s (V_b² < 4·R_b·P)",
                fixed(t, 3)
            )?;
        }
        if let Some(v) = b.lowest_voltage {
            let drawing: Vec<String> = b
                .drawing
                .iter()
                .map(|d| format!("{} {} W", d.name, fixed(d.power, 1)))
                .collect();
            writeln!(
                f,
                "  lowest bus voltage {} V at t = {} s: {} W, {} A from the battery ({})",
                fixed(v, 3),
                fixed(b.lowest_t, 3),
                fixed(b.lowest_power, 1),
                opt(b.lowest_battery_current, 1),
                drawing.join(", ")
            )?;
        }
        writeln!(
            f,
            "  peak battery current {} A at t = {} s",
            fixed(b.peak_battery_current, 1),
            fixed(b.peak_battery_current_t, 3)
        )?;
        if let Some(l) = &b.brownout_limit {
            let ratio = if l.peak_ratio.is_finite() {
                fixed(l.peak_ratio, 4)
            } else {
                "inf".into()
            };
            writeln!(
                f,
                "  brownout {} V: peak ratio {ratio} at t = {} s, margin {} V, slowdown {}  {}",
                number(l.value),
                fixed(l.peak_t, 3),
                opt(b.brownout_margin, 3),
                slowdown(l.slowdown),
                if l.exceeded { "NO" } else { "yes" }
            )?;
        }
        if b.resistance > 0.0 {
            writeln!(
                f,
                "  slowdown without the sag (R_b = 0): {}",
                b.slowdown_without_sag
                    .map_or("none helps".to_string(), |k| factor_up(k, 6))
            )?;
        }
        Ok(())
    }
}
