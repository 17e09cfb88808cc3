//! The limit check of a path (`omnidrive check --robot R.yaml TRAJ.csv`, SPEC 10): per wheel
//! and per limit the peak ratio to the limit and when it occurs, whether every limit holds,
//! and the least uniform slowdown that makes them all hold.
//!
//! The physics of one wheel at one state is [`crate::drive::limits`]; this module walks the
//! path through [`Converter::visit`] (or [`Converter::visit_states`], on states already read)
//! and keeps the peaks.

use crate::io::Source;

use serde::{Serialize, Serializer};

mod bus;

use bus::{BusPeaks, Target};
pub use bus::{BusReport, WheelDraw};

use crate::convert::Converter;
use crate::drive::Split;
use crate::drive::feedforward::{WheelFeedforward, feedforward_constants};
use crate::drive::limits::{Limit, WheelLimits, WheelState, wheel_states};
use crate::error::Result;
use crate::model::Robot;
use crate::path::{Form, HeadingSpan, State};
use crate::tolerance::LIMIT;

/// One limit of one wheel along the path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitPeak {
    /// Which limit.
    pub limit: Limit,
    /// Its value (rad/s, N·m, V, A; μ for traction; 0 N for lift).
    pub value: f64,
    /// The largest ratio to the limit (> 1: exceeded); null when infinite (traction of a
    /// wheel that lifts).
    #[serde(serialize_with = "finite_or_null")]
    pub peak_ratio: f64,
    /// Time of the peak, s.
    pub peak_t: f64,
    /// Time of the first sample where the limit is broken, s (null where it holds).
    pub first_exceeded_t: Option<f64>,
    /// The limit is broken somewhere.
    pub exceeded: bool,
    /// The least slowdown this limit alone needs; null when none helps.
    #[serde(serialize_with = "option_finite_or_null")]
    pub slowdown: Option<f64>,
}

/// Peaks and limits of one wheel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelPeaks {
    /// Wheel name.
    pub name: String,
    /// max |ω_i|, rad/s.
    pub peak_speed: f64,
    /// Time of the speed peak, s.
    pub peak_speed_t: f64,
    /// max |T_i|, N·m (null without mass).
    pub peak_torque: Option<f64>,
    /// Time of the torque peak, s.
    pub peak_torque_t: Option<f64>,
    /// The speed limit, if any.
    pub max_speed: Option<f64>,
    /// The torque limit, if any.
    pub max_torque: Option<f64>,
    /// Every limit the wheel has, in the order speed, torque, voltage, current, traction, lift.
    pub limits: Vec<LimitPeak>,
    /// Every limit of this wheel holds along the path.
    pub within_limits: bool,
    /// The least slowdown this wheel alone needs (null: none helps).
    pub slowdown: Option<f64>,
}

/// The limit check of a whole path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitReport {
    /// Every limit of every wheel holds.
    pub within_limits: bool,
    /// The least k ≥ 1 such that the path run k′ times slower keeps every limit for every
    /// k′ ≥ k; null when no k suffices (a limit broken at rest).
    pub slowdown: Option<f64>,
    /// Samples checked.
    pub samples: u64,
    /// Per wheel.
    pub wheels: Vec<WheelPeaks>,
    /// Each wheel's feedforward constants k_V and k_S (SPEC 13), for the wheels with a motor;
    /// not in the JSON without motors.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub feedforward: Vec<WheelFeedforward>,
    /// The bus (SPEC 12), when the robot file gives `battery` as a map; not in the JSON
    /// otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bus: Option<BusReport>,
    /// The trajectory's form, when the report read it from a file (a twist file is slowed
    /// down by scaling its speeds too, not its times alone); not in the JSON.
    #[serde(skip)]
    pub form: Option<Form>,
    /// How far and how fast the heading turned: a heading in degrees read as radians shows
    /// here; not in the JSON.
    #[serde(skip)]
    pub heading: HeadingSpan,
}

pub(crate) fn finite_or_null<S: Serializer>(v: &f64, s: S) -> std::result::Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_f64(*v)
    } else {
        s.serialize_none()
    }
}

fn option_finite_or_null<S: Serializer>(
    v: &Option<f64>,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    match v {
        Some(v) if v.is_finite() => s.serialize_f64(*v),
        _ => s.serialize_none(),
    }
}

/// The limit value a report shows for `limit`.
fn limit_value(l: &WheelLimits, limit: Limit) -> f64 {
    match limit {
        Limit::Speed => l.max_speed.unwrap_or(f64::NAN),
        Limit::Torque => l.max_torque.unwrap_or(f64::NAN),
        Limit::Voltage => l.motor.as_ref().map_or(f64::NAN, |(_, v)| *v),
        Limit::Current => l
            .motor
            .as_ref()
            .and_then(|(m, _)| m.total_current_limit())
            .unwrap_or(f64::NAN),
        Limit::SupplyCurrent => l.supply_limit().unwrap_or(f64::NAN),
        Limit::Traction => l.friction.unwrap_or(f64::NAN),
        Limit::Lift => 0.0,
        Limit::Brownout => f64::NAN,
    }
}

/// Converts the path from `input` with `converter` (built for `robot`) and checks the limits.
pub fn check_limits<S: Source<Reader: Send>>(
    robot: &Robot,
    converter: &Converter,
    input: S,
) -> Result<LimitReport> {
    let mut peaks = Peaks::new(robot);
    let (samples, form) = converter.visit(input, |s, omega, torque| {
        peaks.add(converter, s, omega, torque);
        Ok(())
    })?;
    Ok(LimitReport {
        form: Some(form),
        ..peaks.report(samples)
    })
}

/// [`check_limits`] on states already read (each with its sample's line), as `check` reads
/// them from the same input with the converter's options: the same report, without the form.
pub fn check_states(
    robot: &Robot,
    converter: &Converter,
    states: &[(State, u64)],
) -> Result<LimitReport> {
    let mut peaks = Peaks::new(robot);
    let samples = converter.visit_states(states, |s, omega, torque| {
        peaks.add(converter, s, omega, torque);
        Ok(())
    })?;
    Ok(peaks.report(samples))
}

/// The peaks and slowdowns so far, sample by sample.
struct Peaks {
    limits: Vec<WheelLimits>,
    wheels: Vec<WheelPeaks>,
    splits: Vec<Split>,
    states: Vec<WheelState>,
    heading: HeadingSpan,
    bus: Option<BusPeaks>,
    feedforward: Vec<WheelFeedforward>,
}

impl Peaks {
    fn new(robot: &Robot) -> Peaks {
        let limits = WheelLimits::of(robot);
        let wheels: Vec<WheelPeaks> = robot
            .wheels()
            .iter()
            .zip(&limits)
            .map(|(w, l)| WheelPeaks {
                name: w.name.clone(),
                peak_speed: 0.0,
                peak_speed_t: 0.0,
                peak_torque: None,
                peak_torque_t: None,
                max_speed: w.max_speed,
                max_torque: l.max_torque,
                limits: Limit::ALL
                    .iter()
                    .filter(|&&k| l.has(k))
                    .map(|&limit| LimitPeak {
                        limit,
                        value: limit_value(l, limit),
                        peak_ratio: f64::NEG_INFINITY,
                        peak_t: 0.0,
                        first_exceeded_t: None,
                        exceeded: false,
                        slowdown: Some(1.0),
                    })
                    .collect(),
                within_limits: true,
                slowdown: Some(1.0),
            })
            .collect();
        let n = robot.wheels().len();
        Peaks {
            limits,
            wheels,
            splits: vec![Split::default(); n],
            states: vec![WheelState::default(); n],
            heading: HeadingSpan::default(),
            bus: BusPeaks::new(robot),
            feedforward: feedforward_constants(robot),
        }
    }

    /// One sample: its state and the converter's wheel speeds and torques for it.
    fn add(&mut self, converter: &Converter, s: &State, omega: &[f64], torque: &[f64]) {
        self.heading.push(s);
        wheel_states(
            converter.dynamics(),
            s,
            (omega, torque),
            &mut self.splits,
            &mut self.states,
        );
        if let Some(b) = &mut self.bus {
            b.add(s.t, &self.limits, &self.states);
        }
        for (i, w) in self.wheels.iter_mut().enumerate() {
            let speed = omega[i].abs();
            if speed > w.peak_speed {
                (w.peak_speed, w.peak_speed_t) = (speed, s.t);
            }
            if let Some(&t) = torque.get(i)
                && w.peak_torque.is_none_or(|p| t.abs() > p)
            {
                (w.peak_torque, w.peak_torque_t) = (Some(t.abs()), Some(s.t));
            }
            let state = self.states[i];
            for peak in &mut w.limits {
                let l = &self.limits[i];
                let on_bus = self.bus.as_ref().and_then(|b| b.ratio(peak.limit, i, l));
                let exact = on_bus.or_else(|| l.ratio(peak.limit, &state));
                let ratio = exact.unwrap_or(0.0);
                if ratio > peak.peak_ratio {
                    (peak.peak_ratio, peak.peak_t) = (ratio, s.t);
                }
                if ratio > LIMIT && peak.first_exceeded_t.is_none() {
                    peak.first_exceeded_t = Some(s.t);
                }
                let (need, flat) = match (&mut self.bus, peak.limit) {
                    (Some(b), Limit::Voltage | Limit::SupplyCurrent) if b.sags() => {
                        let target = if peak.limit == Limit::Voltage {
                            Target::Voltage(i)
                        } else {
                            Target::Supply(i)
                        };
                        let flat = l.slowdown(peak.limit, &state, l.ratio(peak.limit, &state));
                        (b.slowdown(&self.limits, &self.states, target), flat)
                    }
                    _ => {
                        let need = l.slowdown(peak.limit, &state, exact);
                        (need, need)
                    }
                };
                peak.slowdown = peak.slowdown.map(|k| k.max(need)).filter(|k| k.is_finite());
                if let Some(b) = &mut self.bus {
                    b.flat = b.flat.map(|k| k.max(flat)).filter(|k| k.is_finite());
                }
            }
        }
    }

    /// The report after `samples` samples.
    fn report(self, samples: u64) -> LimitReport {
        let mut wheels = self.wheels;
        for w in &mut wheels {
            for peak in &mut w.limits {
                peak.exceeded = peak.peak_ratio > LIMIT;
            }
            w.within_limits = w.limits.iter().all(|p| !p.exceeded);
            w.slowdown = w
                .limits
                .iter()
                .try_fold(1.0f64, |k, p| p.slowdown.map(|s| k.max(s)));
        }
        let bus = self.bus.map(BusPeaks::report);
        let brownout = bus.as_ref().and_then(|b| b.brownout_limit.as_ref());
        let slowdown = wheels
            .iter()
            .map(|w| w.slowdown)
            .chain(brownout.map(|p| p.slowdown))
            .try_fold(1.0f64, |k, s| s.map(|s| k.max(s)));
        LimitReport {
            within_limits: wheels.iter().all(|w| w.within_limits)
                && brownout.is_none_or(|p| !p.exceeded)
                && bus.as_ref().is_none_or(|b| b.infeasible_t.is_none()),
            slowdown,
            samples,
            wheels,
            feedforward: self.feedforward,
            bus,
            form: None,
            heading: self.heading,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::convert::Options;
    use crate::io::Columns;
    use crate::path::PathOptions;
    use crate::path::read::states;

    /// The report on states already read is `check`'s on the file they come from, for a pose
    /// file and a twist file.
    #[test]
    fn states_already_read_give_checks_report() {
        let robot = Robot::from_yaml(include_str!("../robots/omni4_dc.yaml")).unwrap();
        let converter = Converter::new(&robot, Options::default()).unwrap();
        for text in [
            include_str!("../trajectories/s_curve.csv"),
            include_str!("../trajectories/strafe_twist.csv"),
        ] {
            let read = states(
                text.as_bytes(),
                b',',
                &Columns::default(),
                PathOptions::default(),
            )
            .unwrap();
            let from_file = check_limits(&robot, &converter, text.as_bytes()).unwrap();
            let from_states = check_states(&robot, &converter, &read).unwrap();
            assert_eq!(from_states.form, None);
            assert!(from_file.form.is_some());
            assert_eq!(
                LimitReport {
                    form: from_file.form,
                    ..from_states
                },
                from_file
            );
            assert!(from_file.samples > 100);
        }
    }

    /// A broken limit's first time is the first sample that breaks it: the samples before it
    /// keep that limit, and with it they do not.
    #[test]
    fn a_broken_limit_is_first_broken_where_its_samples_start_breaking_it() {
        let robot = Robot::from_yaml(include_str!("../robots/mecanum_frc.yaml")).unwrap();
        let converter = Converter::new(&robot, Options::default()).unwrap();
        // The S-curve run in a quarter of its time.
        let text = include_str!("../trajectories/s_curve.csv");
        let mut read = states(
            text.as_bytes(),
            b',',
            &Columns::default(),
            PathOptions::default(),
        )
        .unwrap();
        for (s, _) in &mut read {
            s.t /= 4.0;
            s.vel = crate::frame::WorldTwist(s.vel.0.map(|v| v * 4.0));
            s.acc = crate::frame::WorldAccel(s.acc.0.map(|a| a * 16.0));
        }
        let report = check_states(&robot, &converter, &read).unwrap();
        let mut broken = 0;
        for (w, wheel) in report.wheels.iter().enumerate() {
            for (l, peak) in wheel.limits.iter().enumerate() {
                assert_eq!(peak.exceeded, peak.first_exceeded_t.is_some());
                let Some(first) = peak.first_exceeded_t else {
                    continue;
                };
                broken += 1;
                assert!(first <= peak.peak_t);
                let at = read.iter().position(|(s, _)| s.t == first).unwrap();
                let before = check_states(&robot, &converter, &read[..at]).unwrap();
                let through = check_states(&robot, &converter, &read[..=at]).unwrap();
                assert!(!before.wheels[w].limits[l].exceeded);
                assert_eq!(through.wheels[w].limits[l].first_exceeded_t, Some(first));
            }
        }
        assert!(
            broken > 0,
            "the FRC robot breaks a limit on the S-curve in 2.5 s"
        );
    }
}
