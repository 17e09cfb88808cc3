//! `omnidrive check` without a trajectory: what a person needs to see to trust a robot file
//! before trusting any number computed from it.

use std::fmt;

use omnidrive::Convention;
use omnidrive::drive::feedforward::{WheelFeedforward, feedforward_constants};
use omnidrive::drive::top_speed::{TopSpeed, TopSpeeds};
use omnidrive::model::{Conditioning, Robot};

use super::{fixed, name_width, number};

/// A printable summary of a validated robot.
pub struct RobotReport<'a> {
    robot: &'a Robot,
    conditioning: Conditioning,
}

impl<'a> RobotReport<'a> {
    /// The report for `robot`.
    pub fn new(robot: &'a Robot) -> Self {
        RobotReport {
            robot,
            conditioning: robot.conditioning(),
        }
    }
}

impl fmt::Display for RobotReport<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let width = name_width(self.robot.wheels().iter().map(|w| w.name.as_str()));
        self.wheels(f, width)?;
        writeln!(f)?;
        self.conditioning(f)?;
        self.body(f)?;
        if self.robot.wheels().iter().any(|w| w.motor.is_some()) {
            writeln!(f)?;
            self.motors(f, width)?;
            writeln!(f)?;
            feedforward_table(f, width, &feedforward_constants(self.robot))?;
        }
        writeln!(f)?;
        self.top_speeds(f)?;
        writeln!(f)?;
        self.unit_motions(f, width)
    }
}

impl RobotReport<'_> {
    /// The robot's name and model, and each wheel's geometry as the file wrote it.
    fn wheels(&self, f: &mut fmt::Formatter<'_>, width: usize) -> fmt::Result {
        let r = self.robot;
        let model = r.model().name();
        writeln!(
            f,
            "robot {}: model {model}, {} wheels",
            r.name().unwrap_or("(unnamed)"),
            r.wheels().len()
        )?;
        writeln!(f)?;
        writeln!(
            f,
            "{:<width$}  {:>9}  {:>9}  {:>13}  {:>12}  {:>10}  as written",
            "wheel", "x [m]", "y [m]", "rolling [deg]", "roller [deg]", "radius [m]"
        )?;
        for w in r.wheels() {
            writeln!(
                f,
                "{:<width$}  {:>9.4}  {:>9.4}  {:>13.2}  {:>12.2}  {:>10.4}  {}",
                w.name,
                w.position[0],
                w.position[1],
                normal_degrees(w.direction),
                w.roller.to_degrees(),
                w.radius,
                w.as_written
            )?;
        }
        Ok(())
    }

    /// How well J₀ is conditioned.
    fn conditioning(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let c = self.conditioning;
        writeln!(
            f,
            "J0: rank {} of 3, condition number {:.4} (singular values {:.4}, {:.4}, {:.4})",
            c.rank,
            c.condition_number,
            c.singular_values[0],
            c.singular_values[1],
            c.singular_values[2]
        )
    }

    /// The mass and what it brings: inertia, rolling resistance, loads, friction.
    fn body(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Some(b) = self.robot.body() else {
            return writeln!(f, "no mass given: kinematics only, no torques");
        };
        writeln!(
            f,
            "mass {} kg, body inertia {} kg·m²{}, rolling resistance {} m, gravity {} m/s²",
            number(b.mass()),
            number(b.inertia()),
            if b.inertia_is_default() {
                " (default ½·M·max R²)"
            } else {
                ""
            },
            number(b.rolling_resistance()),
            number(b.gravity())
        )?;
        if b.load_model() {
            writeln!(
                f,
                "normal loads: centre of mass at ({}, {}) m, {} m above the floor",
                number(b.center_of_mass()[0]),
                number(b.center_of_mass()[1]),
                number(b.com_height())
            )?;
        }
        if let Some(mu) = b.wheel_friction() {
            writeln!(f, "wheel friction μ = {}", number(mu))?;
        }
        Ok(())
    }

    /// Each wheel's motor as the wheel feels it: free speed, stall torque and the force at
    /// the current limit at the battery voltage.
    fn motors(&self, f: &mut fmt::Formatter<'_>, width: usize) -> fmt::Result {
        let r = self.robot;
        writeln!(f, "motors, as the wheel feels them at the battery voltage:")?;
        writeln!(
            f,
            "{:<width$}  {:<16} {:>7} {:>7}  {:>14}  {:>14}  {:>16}",
            "wheel",
            "motor",
            "gear",
            "V_b [V]",
            "free ω [rad/s]",
            "stall T [N·m]",
            "F at limit [N]"
        )?;
        for (i, w) in r.wheels().iter().enumerate() {
            let (Some(m), Some(vb)) = (&w.motor, r.battery_for(i)) else {
                writeln!(f, "{:<width$}  (no motor)", w.name)?;
                continue;
            };
            let at_limit = m
                .torque_at_current_limit()
                .map_or("-".to_string(), |t| number(t / w.radius));
            let motor = if m.count() > 1 {
                format!("{} × {}", m.count(), m.kind())
            } else {
                m.kind().to_string()
            };
            writeln!(
                f,
                "{:<width$}  {:<16} {:>7} {:>7}  {:>14}  {:>14}  {:>16}",
                w.name,
                motor,
                number(m.gear_ratio()),
                number(vb),
                number(m.free_speed(vb)),
                number(m.stall_torque(vb)),
                at_limit
            )?;
        }
        writeln!(
            f,
            "(constants from WPILib; the model counts the free current as friction, k_t = τ_stall/(I_stall − I_free), as FRC gearing calculators do; \
             WPILib's DCMotor, K_t = τ_stall/I_stall, draws n·I_free·(s − τ_m/(n·τ_stall)) less: a NEO at 10.71:1 and 40 A pushes 135.3 N, not 139.2 N, at a 6-inch wheel)"
        )
    }

    /// How fast the chassis can go straight, sideways, diagonally and spinning before a wheel
    /// reaches its speed limit, and which wheels reach it.
    fn top_speeds(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let t = TopSpeeds::of(self.robot);
        let motions = [
            ("+x fwd", &t.forward, "m/s"),
            ("+y left", &t.left, "m/s"),
            ("+x+y diagonal", &t.diagonal, "m/s"),
            ("+phi spin ccw", &t.spin, "rad/s"),
        ];
        if motions.iter().all(|(_, s, _)| s.is_none()) {
            return writeln!(
                f,
                "top speeds: none (no wheel gives max_speed or a motor, so nothing bounds the wheel speeds)"
            );
        }
        writeln!(
            f,
            "top speeds, where the first wheel reaches its speed limit (max_speed, or the motor's free speed at V_b), unloaded:"
        )?;
        writeln!(f, "{:<14}  {:>14}  set by", "motion", "top speed")?;
        let names = |s: &TopSpeed| {
            let w = self.robot.wheels();
            let names: Vec<&str> = s.binding.iter().map(|&i| w[i].name.as_str()).collect();
            names.join(", ")
        };
        for (motion, speed, unit) in motions {
            match speed {
                Some(s) => writeln!(
                    f,
                    "{motion:<14}  {:>14}  {}",
                    format!("{} {unit}", fixed(s.speed, 4)),
                    names(s)
                )?,
                None => writeln!(
                    f,
                    "{motion:<14}  {:>14}  (no wheel with a speed limit turns)",
                    "no limit"
                )?,
            }
        }
        Ok(())
    }

    /// The wheel speeds for unit motions, to check the signs against the real robot.
    fn unit_motions(&self, f: &mut fmt::Formatter<'_>, width: usize) -> fmt::Result {
        let r = self.robot;
        writeln!(
            f,
            "wheel speeds [rad/s] for unit motions at heading 0 (check the signs on the real robot):"
        )?;
        writeln!(
            f,
            "{:<width$}  {:>14}  {:>14}  {:>16}",
            "wheel", "+x 1 m/s fwd", "+y 1 m/s left", "+phi 1 rad/s ccw"
        )?;
        for (w, row) in r.wheels().iter().zip(&r.matrices(Convention::Corrected).j0) {
            writeln!(
                f,
                "{:<width$}  {:>14.4}  {:>14.4}  {:>16.4}",
                w.name, row[0], row[1], row[2]
            )?;
        }
        Ok(())
    }
}

/// Each wheel's k_V and k_S (SPEC 13), as WPILib's `SimpleMotorFeedforward` takes them at
/// the rim.
pub(super) fn feedforward_table(
    f: &mut fmt::Formatter<'_>,
    width: usize,
    wheels: &[WheelFeedforward],
) -> fmt::Result {
    writeln!(
        f,
        "feedforward at the rim, WPILib SimpleMotorFeedforward's kS and kV (per sample: convert --emit feedforward):"
    )?;
    writeln!(
        f,
        "{:<width$}  {:>14}  {:>8}",
        "wheel", "k_V [V/(m/s)]", "k_S [V]"
    )?;
    for w in wheels {
        writeln!(
            f,
            "{:<width$}  {:>14}  {:>8}",
            w.name,
            number(w.kv),
            number(w.ks)
        )?;
    }
    Ok(())
}

/// An angle in degrees folded into (−180, 180].
fn normal_degrees(rad: f64) -> f64 {
    let d = rad.to_degrees().rem_euclid(360.0);
    if d > 180.0 { d - 360.0 } else { d }
}
