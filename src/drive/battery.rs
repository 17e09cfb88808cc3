//! The bus between the battery and the motor controllers (SPEC 12): the power the wheels'
//! motors draw, the bus voltage the battery's resistance leaves them, and the limits that
//! couple the wheels through it (every motor's voltage at the bus, the supply current, the
//! brownout).
//!
//! The controllers are ideal switches: wheel i's motors draw V_i·I_i from the bus, so the
//! battery gives P = Σ V_i·I_i at V_bus = V_b − R_b·I_b with I_b = P/V_bus, that is
//! V_bus = (V_b + √(V_b² − 4·R_b·P))/2, the larger root. V_bus ≥ v (for V_b/2 ≤ v ≤ V_b) is
//! then P ≤ v·(V_b − v)/R_b: every bus limit is a bound on the power at one sample, which is
//! what a retimer needs ([`power_for_bus`]).
//!
//! Under a uniform slowdown (t → k·t) P is no monotonic function of 1/k, so the least k that
//! keeps these limits is found by a scan and a bisection ([`least_slowdown`]), not by roots.

use crate::model::Battery;
use crate::tolerance::ROUNDING_GUARD;

/// The bus at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bus {
    /// P = Σ V_i·I_i, W: what the motors draw (negative when they brake and feed back).
    pub power: f64,
    /// V_bus, V; `None` when the battery cannot deliver P (V_b² < 4·R_b·P).
    pub voltage: Option<f64>,
}

impl Bus {
    /// The bus of `battery` at the wheels' draws `(V_i, I_i)` (all n motors of each wheel).
    pub fn of(battery: &Battery, draws: impl IntoIterator<Item = (f64, f64)>) -> Bus {
        let power = power(draws);
        Bus {
            power,
            voltage: bus_voltage(battery, power),
        }
    }

    /// I_b = P/V_bus, A; `None` where the bus is infeasible.
    pub fn battery_current(&self) -> Option<f64> {
        self.voltage.map(|v| self.power / v)
    }
}

/// P = Σ V_i·I_i, W.
pub fn power(draws: impl IntoIterator<Item = (f64, f64)>) -> f64 {
    draws.into_iter().map(|(v, i)| v * i).sum()
}

/// V_bus = (V_b + √(V_b² − 4·R_b·P))/2 (exactly V_b when R_b = 0); `None` when the root is
/// imaginary: the battery cannot deliver `power`.
pub fn bus_voltage(battery: &Battery, power: f64) -> Option<f64> {
    let (vb, rb) = (battery.voltage(), battery.resistance());
    if rb == 0.0 {
        return Some(vb);
    }
    let discriminant = vb * vb - 4.0 * rb * power;
    (discriminant >= 0.0).then(|| 0.5 * (vb + discriminant.sqrt()))
}

/// The most power (W) the bus delivers while V_bus ≥ `floor`: v·(V_b − v)/R_b at
/// v = max(floor, V_b/2) (below V_b/2 the larger root never goes); infinite when R_b = 0 and
/// floor ≤ V_b, and −∞ (nothing keeps it) when floor > V_b.
///
/// A retimer keeps V_bus ≥ brownout·(1 + M) as P(s̈) ≤ `power_for_bus(b, brownout·(1 + M))`,
/// and |V_i| ≤ V_bus as |V_i| ≤ V_b and P(s̈) ≤ `power_for_bus(b, |V_i|)`: at a point with ṡ
/// fixed each I_i is affine in s̈, so P is a convex quadratic in s̈ and each bound keeps an
/// interval of s̈.
pub fn power_for_bus(battery: &Battery, floor: f64) -> f64 {
    let (vb, rb) = (battery.voltage(), battery.resistance());
    if floor > vb {
        return f64::NEG_INFINITY;
    }
    if rb == 0.0 {
        return f64::INFINITY;
    }
    let v = floor.max(0.5 * vb);
    v * (vb - v) / rb
}

/// |V_i| / V_bus: a motor's voltage ratio at the bus (infinite where infeasible).
pub fn voltage_ratio(bus: &Bus, volts: f64) -> f64 {
    bus.voltage.map_or(f64::INFINITY, |v| volts.abs() / v)
}

/// |V_i·I_i| / V_bus / (n·supply_current_limit): a wheel's supply current ratio.
pub fn supply_ratio(bus: &Bus, (volts, amps): (f64, f64), total_limit: f64) -> f64 {
    bus.voltage
        .map_or(f64::INFINITY, |v| (volts * amps).abs() / v / total_limit)
}

/// brownout / V_bus (0 without a brownout, infinite where infeasible).
pub fn brownout_ratio(battery: &Battery, bus: &Bus) -> f64 {
    match (battery.brownout(), bus.voltage) {
        (None, Some(_)) => 0.0,
        (Some(b), Some(v)) => b / v,
        (_, None) => f64::INFINITY,
    }
}

/// How many steps of x = 1/k the slowdown scan tries in (0, 1] before it bisects.
const SCAN_STEPS: u32 = 64;

/// The relative accuracy of the slowdown's bisection (SPEC 12: 1e-9), with a tenth to spare.
const BISECTED: f64 = 1e-10;

/// The least k ≥ 1 such that `holds(x)` for every x = 1/k′ in (0, 1/k]: infinite when it does
/// not hold at rest (x = 0). The first x that breaks it is found on a grid of 64 steps and
/// bisected to 1e-10 relative; k is taken on the safe side (the last x that held).
///
/// A break narrower than the grid's step can be missed: the bus limits are smooth in x (P is
/// a polynomial of degree 4 in x on each piece of the gearbox's direction), so a sample that
/// breaks one only in between two of 64 steps is a corner case this accepts.
pub fn least_slowdown(mut holds: impl FnMut(f64) -> bool) -> f64 {
    if !holds(0.0) {
        return f64::INFINITY;
    }
    let mut lo = 0.0;
    for j in 1..=SCAN_STEPS {
        let x = f64::from(j) / f64::from(SCAN_STEPS);
        if holds(x) {
            lo = x;
            continue;
        }
        let mut hi = x;
        while hi - lo > BISECTED * hi {
            let mid = 0.5 * (lo + hi);
            if holds(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
            if lo == 0.0 && hi < f64::MIN_POSITIVE {
                break;
            }
        }
        return if lo > 0.0 {
            (1.0 / lo).max(1.0)
        } else {
            f64::INFINITY
        };
    }
    1.0
}

/// Whether bounds that hold for every x in [0, 1] keep `need ≤ have`: the shortcut of a scan,
/// with [`ROUNDING_GUARD`] of headroom so that it never answers differently from the scan.
pub(crate) fn plainly_within(need: f64, have: f64) -> bool {
    need <= (1.0 - ROUNDING_GUARD) * have
}

#[cfg(test)]
mod tests {
    use super::*;

    fn battery(voltage: f64, resistance: f64, brownout: Option<f64>) -> Battery {
        Battery {
            voltage,
            resistance,
            brownout,
        }
    }

    /// The larger root of V² − V_b·V + R_b·P = 0, its power balance, and no root past
    /// V_b²/(4·R_b).
    #[test]
    fn the_bus_is_the_larger_root_of_the_power_balance() {
        let b = battery(12.6, 0.018, Some(6.8));
        for p in [-3000.0, -1.0, 0.0, 1.0, 500.0, 1500.0, 2204.0] {
            let v = bus_voltage(&b, p).unwrap();
            assert!((v * v - 12.6 * v + 0.018 * p).abs() < 1e-9, "{p}: {v}");
            assert!(v >= 6.3 - 1e-12);
            let bus = Bus {
                power: p,
                voltage: Some(v),
            };
            let ib = bus.battery_current().unwrap();
            assert!((12.6 * ib - (p + 0.018 * ib * ib)).abs() <= 1e-9 * (12.6 * ib).abs().max(1.0));
            assert_eq!(v > 12.6, p < 0.0, "{p}: regeneration lifts the bus");
        }
        let most = 12.6 * 12.6 / (4.0 * 0.018);
        assert_eq!(bus_voltage(&b, most * (1.0 + 1e-9)), None);
        assert_eq!(bus_voltage(&battery(12.0, 0.0, None), 1e9), Some(12.0));
    }

    /// V_bus ≥ v exactly where P ≤ power_for_bus(v).
    #[test]
    fn the_power_for_a_bus_voltage_is_the_inverse_of_the_bus() {
        let b = battery(12.6, 0.018, Some(6.8));
        for floor in [2.0, 6.3, 6.8, 9.0, 12.0, 12.6] {
            let p = power_for_bus(&b, floor);
            let v = bus_voltage(&b, p).unwrap();
            assert!((v - floor.max(6.3)).abs() < 1e-9, "{floor}: {v}");
            assert!(bus_voltage(&b, p + 1e-3).is_none_or(|v| v < floor.max(6.3)));
        }
        assert_eq!(power_for_bus(&b, 13.0), f64::NEG_INFINITY);
        assert_eq!(power_for_bus(&b.stiff(), 6.8), f64::INFINITY);
    }

    /// The scan finds the first break in x, bisected, and nothing where nothing breaks.
    #[test]
    fn the_least_slowdown_is_the_first_break_in_one_over_k() {
        assert_eq!(least_slowdown(|_| true), 1.0);
        assert_eq!(least_slowdown(|x| x > 0.1), f64::INFINITY);
        let k = least_slowdown(|x| x <= 0.37);
        assert!((k - 1.0 / 0.37).abs() <= 1e-9 * k, "{k}");
        assert!(k >= 1.0 / 0.37);
        // A window of trouble in the middle: the first break counts, not the last.
        let k = least_slowdown(|x| !(0.2..0.3).contains(&x));
        assert!((k - 5.0).abs() <= 1e-9 * 5.0, "{k}");
        assert_eq!(least_slowdown(|x| x < 1.0 + 1e-12), 1.0);
        // A break before the first step is bisected too, not taken for one at rest.
        let k = least_slowdown(|x| x <= 1e-3);
        assert!((k - 1e3).abs() <= 1e-9 * 1e3, "{k}");
    }
}
