//! Motor limits along a path (`omnidrive check --robot R.yaml TRAJ.csv`): the peak speed and
//! torque of every wheel, whether each limit holds, and the least slowdown that makes them hold.
//!
//! Running the same path k times slower (t → k·t) divides every wheel speed by k and the
//! inertial part of every torque (cart and wheel inertia) by k², and leaves rolling resistance
//! as it is (the wheels turn the same way). So wheel i at one sample needs
//! k ≥ |ω_i| / max_speed_i and |I_i/k² + R_i| ≤ max_torque_i, i.e.
//! k ≥ √(|I_i| / (max_torque_i − sign(I_i)·R_i)); no k helps when |R_i| > max_torque_i.

use std::io::Read;

use serde::Serialize;

use crate::convert::Converter;
use crate::error::Result;
use crate::model::Robot;

/// Peaks and limits of one wheel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelPeaks {
    /// Wheel name.
    pub name: String,
    /// max |ω_i|, rad/s, and when.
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
    /// The least k ≥ 1 such that the path run k times slower keeps every wheel within its
    /// limits; null when rolling resistance alone exceeds a torque limit.
    pub slowdown: Option<f64>,
    /// Samples checked.
    pub samples: u64,
    /// Per wheel.
    pub wheels: Vec<WheelPeaks>,
}

/// Converts the path from `input` with `converter` (built for `robot`) and checks the limits.
pub fn check_limits<R: Read + Send>(
    robot: &Robot,
    converter: &Converter,
    input: R,
) -> Result<LimitReport> {
    let mut wheels: Vec<WheelPeaks> = robot
        .wheels
        .iter()
        .map(|w| WheelPeaks {
            name: w.name.clone(),
            peak_speed: 0.0,
            peak_speed_t: 0.0,
            peak_torque: None,
            peak_torque_t: None,
            max_speed: w.max_speed,
            max_torque: w.max_torque,
            within_limits: true,
            slowdown: Some(1.0),
        })
        .collect();
    let dynamics = converter.dynamics();
    let samples = converter.visit(input, |s, omega, torque| {
        for (i, w) in wheels.iter_mut().enumerate() {
            let speed = omega[i].abs();
            if speed > w.peak_speed {
                (w.peak_speed, w.peak_speed_t) = (speed, s.t);
            }
            let mut need = w.max_speed.map_or(1.0, |m| speed / m);
            if let (Some(d), Some(&t)) = (dynamics, torque.get(i)) {
                if w.peak_torque.is_none_or(|p| t.abs() > p) {
                    (w.peak_torque, w.peak_torque_t) = (Some(t.abs()), Some(s.t));
                }
                if let Some(limit) = w.max_torque {
                    let rolling = d.resistance_torque(i, omega[i]);
                    need = need.max(torque_slowdown(t - rolling, rolling, limit));
                }
            }
            w.slowdown = w.slowdown.map(|k| k.max(need)).filter(|k| k.is_finite());
        }
        Ok(())
    })?;
    for w in &mut wheels {
        let speed_ok = w.max_speed.is_none_or(|m| w.peak_speed <= m);
        let torque_ok = match (w.max_torque, w.peak_torque) {
            (Some(m), Some(p)) => p <= m,
            _ => true,
        };
        w.within_limits = speed_ok && torque_ok;
    }
    let slowdown = wheels
        .iter()
        .try_fold(1.0f64, |k, w| w.slowdown.map(|s| k.max(s)));
    Ok(LimitReport {
        within_limits: wheels.iter().all(|w| w.within_limits),
        slowdown,
        samples,
        wheels,
    })
}

/// The least k ≥ 1 (or ∞) with |inertial/k² + rolling| ≤ limit.
fn torque_slowdown(inertial: f64, rolling: f64, limit: f64) -> f64 {
    if rolling.abs() > limit {
        return f64::INFINITY;
    }
    if inertial == 0.0 {
        return 1.0;
    }
    let room = limit - inertial.signum() * rolling;
    if room <= 0.0 {
        return f64::INFINITY;
    }
    (inertial.abs() / room).sqrt().max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_slowdown_solves_the_quadratic_law() {
        // |8/k² + 1| ≤ 3  →  k = 2.
        assert_eq!(torque_slowdown(8.0, 1.0, 3.0), 2.0);
        // |−8/k² + 1| ≤ 3 → 8/k² ≤ 4 → k = √2.
        assert!((torque_slowdown(-8.0, 1.0, 3.0) - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(torque_slowdown(1.0, 0.5, 3.0), 1.0);
        assert_eq!(torque_slowdown(1.0, 3.5, 3.0), f64::INFINITY);
    }
}
