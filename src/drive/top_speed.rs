//! The chassis's top speeds: how fast the robot can go along one direction of its body twist
//! before a wheel reaches its speed limit. `omnidrive check` without a trajectory prints them
//! for +x, +y, the diagonal and a spin in place, so that a robot file's limits can be judged
//! against what the team knows of the real robot before any path is checked.
//!
//! The wheel speeds are linear in the body twist (ω = J₀·u), so the twist s·d turns wheel i at
//! s·|(J₀·d)_i|, and the largest s that keeps every wheel within its limit is the least
//! ω_max,i / |(J₀·d)_i| over the wheels that turn. A wheel's limit is
//! [`WheelLimits::speed_limit`]: `max_speed`, or the motors' free speed at V_b. These are the
//! speeds unloaded: rolling resistance asks some torque even at constant speed, which the
//! motor's voltage limit then pays for, so a motor-limited robot tops out a little lower.

use std::f64::consts::FRAC_1_SQRT_2;

use super::limits::WheelLimits;
use crate::model::{Convention, Robot};

/// A wheel turning less than this share of what its row of J₀ would give from the
/// direction's components one by one is rounding, not turning: the X-drive's diagonal leaves
/// two wheels at 1e-17 rad/s per m/s, which must not read as a top speed of 1e18 m/s.
const TURNS: f64 = 1e-12;

/// Wheels whose own top speed is within this share of the least are at their limit too (the
/// four wheels of a symmetric base, computed by different roundings).
const TIE: f64 = 1e-9;

/// The fastest twist along one direction and the wheels that set it.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct TopSpeed {
    /// The largest s such that the body twist s·d keeps every wheel within its speed limit:
    /// m/s for a unit direction of travel, rad/s for d = (0, 0, 1).
    pub speed: f64,
    /// The wheels (their indices) at their limit there, in the robot's order.
    pub binding: Vec<usize>,
}

/// The fastest body twist along `direction` d = (vx, vy, φ̇) for the wheel rows `j0` (ω = J₀·u)
/// and each wheel's speed limit (`None`: unlimited): the largest s with
/// |(J₀·s·d)_i| ≤ limit_i for every wheel. `None` when no limited wheel turns along d, so
/// that nothing bounds the speed.
pub fn top_speed(j0: &[[f64; 3]], limits: &[Option<f64>], direction: [f64; 3]) -> Option<TopSpeed> {
    let each: Vec<Option<f64>> = j0
        .iter()
        .zip(limits)
        .map(|(row, limit)| {
            let rate: f64 = row.iter().zip(direction).map(|(j, d)| j * d).sum();
            let scale: f64 = row.iter().zip(direction).map(|(j, d)| (j * d).abs()).sum();
            let limit = (*limit)?;
            (rate.abs() > TURNS * scale).then(|| limit / rate.abs())
        })
        .collect();
    let speed = each.iter().flatten().copied().reduce(f64::min)?;
    let binding = each
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_some_and(|s| s <= speed * (1.0 + TIE)))
        .map(|(i, _)| i)
        .collect();
    Some(TopSpeed { speed, binding })
}

/// The robot's top speeds along the four motions a person checks first.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct TopSpeeds {
    /// Straight ahead, +x, m/s.
    pub forward: Option<TopSpeed>,
    /// Sideways to the left, +y, m/s.
    pub left: Option<TopSpeed>,
    /// Along the diagonal forward and left, (1, 1)/√2, m/s.
    pub diagonal: Option<TopSpeed>,
    /// Spinning in place counter-clockwise, rad/s.
    pub spin: Option<TopSpeed>,
}

impl TopSpeeds {
    /// The unit twists of the four motions: +x, +y, the diagonal and a spin.
    pub const DIRECTIONS: [[f64; 3]; 4] = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.0],
        [0.0, 0.0, 1.0],
    ];

    /// The top speeds of `robot` from its wheels' [`WheelLimits::speed_limit`] and its J₀
    /// with the corrected equations.
    pub fn of(robot: &Robot) -> TopSpeeds {
        let limits: Vec<Option<f64>> = WheelLimits::of(robot)
            .iter()
            .map(WheelLimits::speed_limit)
            .collect();
        let j0 = &robot.matrices(Convention::Corrected).j0;
        let [forward, left, diagonal, spin] = Self::DIRECTIONS.map(|d| top_speed(j0, &limits, d));
        TopSpeeds {
            forward,
            left,
            diagonal,
            spin,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// omni4_dc is an X-drive: wheels at R = 0.26 m on the diagonals, r = 0.0508 m, each
    /// rolling at 45° to the body axes, and a 1:1 motor whose free speed at its 12 V battery
    /// is its datasheet's 286.4788976 rpm = 30 rad/s (free_speed = k_v·(V − R·I_free)/G with
    /// k_v taken at that very corner). Driving +x at v turns every wheel at v·cos 45°/r, so
    /// v_max = 30 · 0.0508 / 0.70711 = 2.15526 m/s, and +y the same. Along the diagonal one
    /// pair rolls straight along it (v/r) and the other stands: 30 · 0.0508 = 1.524 m/s, set
    /// by one pair alone. Spinning, every wheel rolls R/r per rad/s:
    /// 30 · 0.0508 / 0.26 = 5.86154 rad/s.
    #[test]
    fn the_x_drive_is_slower_along_its_diagonal_by_hand() {
        let robot = Robot::from_yaml(include_str!("../../robots/omni4_dc.yaml")).unwrap();
        let t = TopSpeeds::of(&robot);
        let close = |s: &Option<TopSpeed>, want: f64| {
            let got = s.as_ref().unwrap().speed;
            assert!((got - want).abs() <= 1e-9 * want, "{got} against {want}");
        };
        close(&t.forward, 30.0 * 0.0508 / FRAC_1_SQRT_2);
        close(&t.left, 30.0 * 0.0508 / FRAC_1_SQRT_2);
        close(&t.diagonal, 1.524);
        close(&t.spin, 30.0 * 0.0508 / 0.26);
        assert_eq!(t.forward.unwrap().binding, [0, 1, 2, 3]);
        assert_eq!(t.diagonal.unwrap().binding.len(), 2);
    }

    /// A robot whose wheels have neither max_speed nor a motor has no top speed.
    #[test]
    fn nothing_bounds_a_robot_without_speed_limits() {
        let robot = Robot::from_yaml(include_str!("../../robots/mecanum.yaml")).unwrap();
        assert_eq!(
            TopSpeeds::of(&robot),
            TopSpeeds {
                forward: None,
                left: None,
                diagonal: None,
                spin: None
            }
        );
    }

    /// omni4 gives both max_speed (30 rad/s) and Falcon 500s at 8.45:1 (free 79.06 rad/s at
    /// 12 V): the lower one, max_speed, is the wheel's limit.
    #[test]
    fn a_direction_no_wheel_turns_along_has_no_top_speed() {
        // Both wheels roll along x: sideways they do not turn at all (a rate of exactly 0,
        // which is not a turning wheel, whatever the threshold's scale).
        let j0 = [[10.0, 0.0, 0.0], [20.0, 0.0, 0.0]];
        let limits = [Some(1.0), Some(1.0)];
        assert_eq!(top_speed(&j0, &limits, [0.0, 1.0, 0.0]), None);
        let speed = top_speed(&j0, &limits, [1.0, 0.0, 0.0]).unwrap();
        assert_eq!((speed.speed, speed.binding), (0.05, vec![1]));
        // A rate of 2e-11 rad/s per unit from entries of 1000 is rounding, not turning: it is
        // judged against the row's own size (2000), not an absolute number.
        let rounded = [[1000.0, -1000.0 + 2e-11, 0.0]];
        assert_eq!(top_speed(&rounded, &[Some(1.0)], [1.0, 1.0, 0.0]), None);
    }

    #[test]
    fn the_lower_of_max_speed_and_the_free_speed_is_the_limit() {
        let robot = Robot::from_yaml(include_str!("../../robots/omni4.yaml")).unwrap();
        for l in WheelLimits::of(&robot) {
            let (m, v) = l.motor.as_ref().unwrap();
            assert!(m.free_speed(*v) > 79.0, "{}", m.free_speed(*v));
            assert_eq!(l.speed_limit(), Some(30.0));
        }
    }

    fn rows() -> impl Strategy<Value = Vec<[f64; 3]>> {
        prop::collection::vec(prop::array::uniform3(-30.0..30.0f64), 3..7)
    }

    fn limits(n: usize) -> impl Strategy<Value = Vec<Option<f64>>> {
        prop::collection::vec(prop::option::weighted(0.8, 1.0..100.0f64), n)
    }

    fn rows_and_limits() -> impl Strategy<Value = (Vec<[f64; 3]>, Vec<Option<f64>>)> {
        rows().prop_flat_map(|j| {
            let n = j.len();
            (Just(j), limits(n))
        })
    }

    /// A symmetric mecanum base in the general dialect: contact points (±a, ±b), every wheel
    /// rolling along x, rollers at ±δ as a mecanum X.
    fn mecanum(a: f64, b: f64, r: f64, delta: f64, max_speed: f64) -> Robot {
        let wheel = |x: f64, y: f64, d: f64| {
            format!(
                "  - {{radius: {r}, position: [{x}, {y}], direction: 0, roller: {d}, max_speed: {max_speed}}}\n"
            )
        };
        let yaml = format!(
            "model: general\nangle_unit: deg\nwheels:\n{}{}{}{}",
            wheel(a, b, -delta),
            wheel(a, -b, delta),
            wheel(-a, b, delta),
            wheel(-a, -b, -delta)
        );
        Robot::from_yaml(&yaml).unwrap()
    }

    proptest! {
        /// At the top speed no wheel is above its limit and every binding wheel is exactly at
        /// it; any faster and a binding wheel is above.
        #[test]
        fn at_the_top_speed_the_binding_wheels_are_at_their_limit(
            (j0, limits) in rows_and_limits(),
            d in prop::array::uniform3(-2.0..2.0f64),
        ) {
            let Some(top) = top_speed(&j0, &limits, d) else {
                // Nothing bounds it: every limited wheel stands along d.
                for (row, l) in j0.iter().zip(&limits) {
                    let rate: f64 = row.iter().zip(d).map(|(j, d)| j * d).sum();
                    let scale: f64 = row.iter().zip(d).map(|(j, d)| (j * d).abs()).sum();
                    prop_assert!(l.is_none() || rate.abs() <= TURNS * scale);
                }
                return Ok(());
            };
            prop_assert!(!top.binding.is_empty());
            for (i, (row, l)) in j0.iter().zip(&limits).enumerate() {
                let omega: f64 = row.iter().zip(d).map(|(j, d)| j * d * top.speed).sum();
                if let Some(l) = l {
                    prop_assert!(omega.abs() <= l * (1.0 + 1e-12), "wheel {i}: {omega} above {l}");
                    if top.binding.contains(&i) {
                        prop_assert!((omega.abs() - l).abs() <= 1e-9 * l, "wheel {i}: {omega} not at {l}");
                        let faster: f64 = row.iter().zip(d).map(|(j, d)| j * d * top.speed * 1.001).sum();
                        prop_assert!(faster.abs() > *l);
                    }
                } else {
                    prop_assert!(!top.binding.contains(&i));
                }
            }
        }

        /// Limits k times higher give speeds k times higher, set by the same wheels; a
        /// direction c times longer gives a speed c times lower.
        #[test]
        fn the_top_speed_scales_with_the_limits_and_against_the_direction(
            (j0, limits) in rows_and_limits(),
            d in prop::array::uniform3(-2.0..2.0f64),
            k in 0.01..100.0f64,
            c in 0.01..100.0f64,
        ) {
            let base = top_speed(&j0, &limits, d);
            let scaled: Vec<Option<f64>> = limits.iter().map(|l| l.map(|l| k * l)).collect();
            let faster = top_speed(&j0, &scaled, d);
            let longer = top_speed(&j0, &limits, d.map(|x| c * x));
            match (base, faster, longer) {
                (None, None, None) => {}
                (Some(b), Some(f), Some(l)) => {
                    prop_assert!((f.speed - k * b.speed).abs() <= 1e-12 * f.speed);
                    prop_assert!((l.speed - b.speed / c).abs() <= 1e-12 * l.speed);
                    prop_assert_eq!(&f.binding, &b.binding);
                    prop_assert_eq!(&l.binding, &b.binding);
                }
                (b, f, l) => prop_assert!(false, "{b:?}, {f:?}, {l:?}"),
            }
        }

        /// A symmetric mecanum base with rollers at ±δ: a wheel turns (vx + vy·tan δ)/r and
        /// (a·tan δ + b)·φ̇/r in size, so forward it tops out at ω_max·r, sideways tan δ times
        /// slower, along the diagonal at √2·ω_max·r/(1 + tan δ), and spinning at
        /// ω_max·r/(a·tan δ + b).
        #[test]
        fn a_mecanum_base_tops_out_as_its_geometry_says(
            a in 0.1..0.5f64,
            b in 0.1..0.5f64,
            r in 0.02..0.1f64,
            delta in 15.0..75.0f64,
            max_speed in 5.0..80.0f64,
        ) {
            let t = TopSpeeds::of(&mecanum(a, b, r, delta, max_speed));
            let tan = delta.to_radians().tan();
            let want = [
                max_speed * r,
                max_speed * r / tan,
                2f64.sqrt() * max_speed * r / (1.0 + tan),
                max_speed * r / (a * tan + b),
            ];
            for (got, want) in [t.forward, t.left, t.diagonal, t.spin].into_iter().zip(want) {
                let got = got.unwrap();
                prop_assert!((got.speed - want).abs() <= 1e-9 * want, "{} against {want}", got.speed);
            }
        }
    }
}
