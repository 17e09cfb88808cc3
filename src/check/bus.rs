//! The bus part of the limit check (SPEC 12), for a robot whose file gives `battery` as a map:
//! the lowest bus voltage, where and which wheels draw there, the brownout limit and margin,
//! and, where the battery sags, the slowdown of every bus-coupled limit by
//! [`least_slowdown`] (the sag is no power of 1/k).

use serde::Serialize;

use super::{LimitPeak, finite_or_null};
use crate::drive::battery::{
    Bus, brownout_ratio, bus_voltage, least_slowdown, plainly_within, supply_ratio, voltage_ratio,
};
use crate::drive::limits::{Limit, WheelLimits, WheelState};
use crate::model::{Battery, Robot};
use crate::tolerance::LIMIT;

/// One wheel's draw on the bus at one sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelDraw {
    /// Wheel name.
    pub name: String,
    /// V_i·I_i, W (all n motors; negative: it brakes and feeds back).
    pub power: f64,
    /// The share of the battery current it draws, V_i·I_i/V_bus, A.
    pub supply_current: f64,
}

/// The bus along the path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BusReport {
    /// V_b, the open-circuit voltage, V.
    pub voltage: f64,
    /// R_b, Ω.
    pub resistance: f64,
    /// The brownout voltage, V (null without).
    pub brownout: Option<f64>,
    /// The lowest bus voltage, V (null where the battery cannot deliver the power somewhere).
    pub lowest_voltage: Option<f64>,
    /// Time of the lowest bus voltage, s.
    pub lowest_t: f64,
    /// P there, W.
    pub lowest_power: f64,
    /// The battery current there, A.
    pub lowest_battery_current: Option<f64>,
    /// Every wheel's draw there, the largest first.
    pub drawing: Vec<WheelDraw>,
    /// The first time the battery cannot deliver the power (V_b² < 4·R_b·P), s.
    pub infeasible_t: Option<f64>,
    /// The largest battery current, A, and its time, s.
    pub peak_battery_current: f64,
    /// Time of the largest battery current, s.
    pub peak_battery_current_t: f64,
    /// The lowest V_bus − brownout, V (null without a brownout or where infeasible).
    #[serde(serialize_with = "option_finite")]
    pub brownout_margin: Option<f64>,
    /// The brownout limit (V_bus ≥ brownout), with a brownout.
    pub brownout_limit: Option<LimitPeak>,
    /// The slowdown the path needs with R_b = 0 (the bus at V_b), every other limit the same.
    #[serde(serialize_with = "option_finite")]
    pub slowdown_without_sag: Option<f64>,
}

fn option_finite<S: serde::Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(v) => finite_or_null(v, s),
        None => s.serialize_none(),
    }
}

/// A bus-coupled limit of one sample, for [`Sag::slowdown`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Target {
    /// Wheel i's |V_i| ≤ V_bus.
    Voltage(usize),
    /// Wheel i's |V_i·I_i|/V_bus ≤ n·supply_current_limit.
    Supply(usize),
    /// V_bus ≥ brownout.
    Brownout,
}

/// The bus of one robot, sample by sample.
pub(super) struct BusPeaks {
    battery: Battery,
    names: Vec<String>,
    report: BusReport,
    /// The bus at the current sample and every wheel's (V_i, I_i) there.
    pub(super) bus: Bus,
    pub(super) draws: Vec<(f64, f64)>,
    /// Bounds of every wheel's (|V_i|, |I_i|) over every slower run of the current sample, and
    /// the lowest bus they allow (`None`: no bound).
    bounds: Vec<(f64, f64)>,
    lowest_bound: Option<f64>,
    /// The largest slowdown with R_b = 0 so far (`None`: none helps).
    pub(super) flat: Option<f64>,
}

impl BusPeaks {
    /// The bus of `robot`, if its file gives `battery` as a map.
    pub(super) fn new(robot: &Robot) -> Option<BusPeaks> {
        let battery = *robot.battery_model()?;
        let n = robot.wheels().len();
        Some(BusPeaks {
            battery,
            names: robot.wheels().iter().map(|w| w.name.clone()).collect(),
            report: BusReport {
                voltage: battery.voltage(),
                resistance: battery.resistance(),
                brownout: battery.brownout(),
                lowest_voltage: Some(f64::INFINITY),
                lowest_t: 0.0,
                lowest_power: 0.0,
                lowest_battery_current: None,
                drawing: Vec::new(),
                infeasible_t: None,
                peak_battery_current: 0.0,
                peak_battery_current_t: 0.0,
                brownout_margin: None,
                brownout_limit: battery.brownout().map(|b| LimitPeak {
                    limit: Limit::Brownout,
                    value: b,
                    peak_ratio: f64::NEG_INFINITY,
                    peak_t: 0.0,
                    first_exceeded_t: None,
                    exceeded: false,
                    slowdown: Some(1.0),
                }),
                slowdown_without_sag: Some(1.0),
            },
            bus: Bus {
                power: 0.0,
                voltage: Some(battery.voltage()),
            },
            draws: vec![(0.0, 0.0); n],
            bounds: vec![(0.0, 0.0); n],
            lowest_bound: None,
            flat: Some(1.0),
        })
    }

    /// Whether the bus sags (R_b > 0): its limits then couple the wheels.
    pub(super) fn sags(&self) -> bool {
        self.battery.sags()
    }

    /// The sample at time `t` with the wheel states `states`: its bus, the lowest so far, the
    /// brownout peak.
    pub(super) fn add(&mut self, t: f64, limits: &[WheelLimits], states: &[WheelState]) {
        for ((d, l), s) in self.draws.iter_mut().zip(limits).zip(states) {
            *d = l
                .electrics(s)
                .map_or((0.0, 0.0), |(amps, volts)| (volts, amps));
        }
        self.bus = Bus::of(&self.battery, self.draws.iter().copied());
        if self.sags() {
            for ((b, l), s) in self.bounds.iter_mut().zip(limits).zip(states) {
                *b = l.draw_bounds(s);
            }
            let most = self.bounds.iter().map(|(v, i)| v * i).sum();
            self.lowest_bound = bus_voltage(&self.battery, most);
        }
        let r = &mut self.report;
        match self.bus.voltage {
            None => {
                r.infeasible_t.get_or_insert(t);
                if r.lowest_voltage.is_some() {
                    r.lowest_voltage = None;
                    self.record_lowest(t);
                }
            }
            Some(v) if r.lowest_voltage.is_some_and(|low| v < low) => {
                r.lowest_voltage = Some(v);
                self.record_lowest(t);
            }
            Some(_) => {}
        }
        let r = &mut self.report;
        if let Some(i) = self.bus.battery_current()
            && i > r.peak_battery_current
        {
            (r.peak_battery_current, r.peak_battery_current_t) = (i, t);
        }
        if self.report.brownout_limit.is_none() {
            return;
        }
        let ratio = brownout_ratio(&self.battery, &self.bus);
        let need = self.slowdown(limits, states, Target::Brownout);
        if let Some(peak) = &mut self.report.brownout_limit {
            if ratio > peak.peak_ratio {
                (peak.peak_ratio, peak.peak_t) = (ratio, t);
            }
            if ratio > LIMIT && peak.first_exceeded_t.is_none() {
                peak.first_exceeded_t = Some(t);
            }
            peak.slowdown = peak.slowdown.map(|k| k.max(need)).filter(|k| k.is_finite());
        }
    }

    /// The lowest bus so far is the current sample's, at `t`: what it draws, largest first.
    fn record_lowest(&mut self, t: f64) {
        let r = &mut self.report;
        r.lowest_t = t;
        r.lowest_power = self.bus.power;
        r.lowest_battery_current = self.bus.battery_current();
        let v = self.bus.voltage.unwrap_or(f64::NAN);
        r.drawing = self
            .names
            .iter()
            .zip(&self.draws)
            .map(|(name, (volts, amps))| WheelDraw {
                name: name.clone(),
                power: volts * amps,
                supply_current: volts * amps / v,
            })
            .collect();
        r.drawing.sort_by(|a, b| b.power.total_cmp(&a.power));
    }

    /// The ratio of the current sample to a bus-coupled limit of wheel `i`.
    pub(super) fn ratio(&self, limit: Limit, i: usize, l: &WheelLimits) -> Option<f64> {
        let draw = self.draws[i];
        match limit {
            Limit::Voltage if self.sags() => Some(voltage_ratio(&self.bus, draw.0)),
            Limit::SupplyCurrent => Some(supply_ratio(&self.bus, draw, l.supply_limit()?)),
            _ => None,
        }
    }

    /// The least slowdown of the current sample (with states `states`) for `target`: 1 when
    /// the bounds over every slower run plainly keep it, else by [`least_slowdown`]; 1 for a
    /// bus that does not sag (the wheels' own slowdowns then hold).
    pub(super) fn slowdown(
        &self,
        limits: &[WheelLimits],
        states: &[WheelState],
        target: Target,
    ) -> f64 {
        if !self.sags() {
            return 1.0;
        }
        let plainly = self.lowest_bound.is_some_and(|low| match target {
            Target::Voltage(i) => plainly_within(self.bounds[i].0, low),
            Target::Supply(i) => limits[i].supply_limit().is_some_and(|c| {
                let (v, a) = self.bounds[i];
                plainly_within(v * a, c * low)
            }),
            Target::Brownout => self
                .battery
                .brownout()
                .is_none_or(|b| plainly_within(b, low)),
        });
        if plainly {
            return 1.0;
        }
        least_slowdown(|x| {
            let draw = |i: usize| limits[i].draw_slowed(&states[i], x);
            let bus = Bus::of(&self.battery, (0..states.len()).map(draw));
            let ratio = match target {
                Target::Voltage(i) => voltage_ratio(&bus, draw(i).0),
                Target::Supply(i) => limits[i]
                    .supply_limit()
                    .map_or(0.0, |c| supply_ratio(&bus, draw(i), c)),
                Target::Brownout => brownout_ratio(&self.battery, &bus),
            };
            ratio <= LIMIT
        })
    }

    /// The report, with the overall slowdown without the sag.
    pub(super) fn report(self) -> BusReport {
        let mut r = self.report;
        if let Some(peak) = &mut r.brownout_limit {
            peak.exceeded = peak.peak_ratio > LIMIT;
        }
        if r.infeasible_t.is_none() && r.lowest_voltage == Some(f64::INFINITY) {
            r.lowest_voltage = None;
        }
        r.brownout_margin = r.brownout.zip(r.lowest_voltage).map(|(b, v)| v - b);
        r.slowdown_without_sag = self.flat;
        r
    }
}
