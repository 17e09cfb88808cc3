//! The verification of a timing: the rows are judged exactly as `omnidrive check` would judge
//! the file they make, so that what retime writes passes it.

use crate::convert::{Converter, Options};
use crate::drive::Split;
use crate::drive::battery::{Bus, brownout_ratio, supply_ratio, voltage_ratio};
use crate::drive::limits::{Limit, WheelLimits, WheelState, wheel_states};
use std::ops::Range;

use crate::error::Result;
use crate::io::pipeline::join;
use crate::model::{Battery, Robot};
use crate::path::{Form, PathOptions, Sample, State, StateBuilder};
use crate::tolerance::{LIMIT, STATIC_LIFT_ROOM};

/// `check` with the default options, reporting the rows where some limit is above the aim.
pub struct Checker<'a> {
    robot: &'a Robot,
    converter: Converter,
    limits: Vec<WheelLimits>,
    /// A row whose largest ratio to a limit is above this is reported.
    above: f64,
    /// The battery where it sags (SPEC 12), with the factor that makes its brownout ratio
    /// meet the aim (`above`'s 1 − M) exactly at V_bus = brownout·(1 + M): (1 + M)·(1 − M).
    sag: Option<(Battery, f64)>,
}

/// The rows above the aim (0-based, with their largest ratio to a limit) and the largest
/// ratio of all the rows judged.
pub type Verdicts = (Vec<(usize, f64)>, f64);

impl<'a> Checker<'a> {
    /// The checker reporting rows above `above` of some limit (1: what `check` rejects),
    /// with a brownout aimed at brownout·(1 + `margin`).
    pub fn new(robot: &'a Robot, above: f64, margin: f64) -> Result<Self> {
        let limits = WheelLimits::of(robot);
        Ok(Checker {
            robot,
            converter: Converter::new(robot, Options::default())?,
            sag: robot
                .battery_model()
                .filter(|b| b.sags())
                .map(|b| (*b, (1.0 + margin) * (1.0 - margin))),
            limits,
            above,
        })
    }

    /// A wheel's ratio to `limit` in state `st`, its voltage and supply current at the bus
    /// `bus` where it sags (else at V_b, as [`WheelLimits::ratio`] judges them).
    fn ratio(
        &self,
        l: &WheelLimits,
        st: &WheelState,
        limit: Limit,
        bus: Option<&Bus>,
    ) -> Option<f64> {
        match (limit, bus) {
            (Limit::Voltage | Limit::SupplyCurrent, Some(bus)) if l.has(limit) => {
                let (amps, volts) = l.electrics(st)?;
                Some(match limit {
                    Limit::Voltage => voltage_ratio(bus, volts),
                    _ => supply_ratio(bus, (volts, amps), l.supply_limit()?),
                })
            }
            _ => l.ratio(limit, st),
        }
    }

    /// A wheel's largest ratio to a limit: [`WheelLimits::worst_ratio`], with the bus `bus`
    /// where it sags.
    fn worst(&self, l: &WheelLimits, st: &WheelState, bus: Option<&Bus>) -> f64 {
        if bus.is_none() {
            return l.worst_ratio(st);
        }
        Limit::ALL
            .iter()
            .filter_map(|&k| self.ratio(l, st, k, bus))
            .fold(0.0, f64::max)
    }

    /// A wheel's largest ratio to a limit (`worst`, all limits) as the repairs judge it: a
    /// wheel whose static load alone (at rest) is above the aim of the lift limit is judged
    /// against that static part instead (what no timing changes is not subject to the
    /// margin; [`super::bounds`] keeps the load at the static one there), [`STATIC_LIFT_ROOM`]
    /// of the fair load above it for `check`'s derivatives.
    fn judged(&self, l: &WheelLimits, st: &WheelState, worst: f64, bus: Option<&Bus>) -> f64 {
        let Some(lift) = l.ratio(Limit::Lift, st).filter(|_| l.lift) else {
            return worst;
        };
        let at_rest = 1.0 - st.static_load / l.fair_load;
        let own = self.above.max((at_rest + STATIC_LIFT_ROOM).min(LIMIT));
        if own <= self.above || lift < worst {
            return worst;
        }
        Limit::ALL
            .iter()
            .filter_map(|&k| {
                let r = self.ratio(l, st, k, bus)?;
                Some(if k == Limit::Lift {
                    r * self.above / own
                } else {
                    r
                })
            })
            .fold(0.0, f64::max)
    }

    /// The 0-based rows (t, x, y, φ) where a limit is exceeded, with the largest ratio to a
    /// limit there: the states `check` would compute from the file these rows make (numbers
    /// are written in their shortest round-trip form, so reading them back gives these values).
    pub fn broken(&self, rows: &[[f64; 4]]) -> Result<Verdicts> {
        self.broken_at(rows, std::slice::from_ref(&(0..rows.len())))
    }

    /// [`Checker::broken`] for the rows in `ranges` only (sorted, disjoint), in order.
    ///
    /// Many rows are judged in two halves on two threads. A state needs only the samples of
    /// its derivative window (the heading is never unwrapped: the rows turn less than π from
    /// one to the next), so each range is read with a window's worth of rows around it and
    /// keeps only its own rows' verdicts: the same verdicts as one pass over the whole file.
    pub fn broken_at(&self, rows: &[[f64; 4]], ranges: &[Range<usize>]) -> Result<Verdicts> {
        let total: usize = ranges.iter().map(|r| r.len()).sum();
        let judge = |ranges: &[Range<usize>]| -> Result<Verdicts> {
            let (mut broken, mut peak) = (Vec::new(), 0.0f64);
            for r in ranges {
                let (b, p) = self.broken_in(rows, r.clone())?;
                broken.extend(b);
                peak = peak.max(p);
            }
            Ok((broken, peak))
        };
        if total < SPLIT {
            return judge(ranges);
        }
        // The first half of the rows, splitting the range where the half ends.
        let (mut first, mut second) = (Vec::new(), Vec::new());
        let mut seen = 0;
        for r in ranges {
            let cut = (r.start + (total / 2).saturating_sub(seen)).min(r.end);
            if cut > r.start {
                first.push(r.start..cut);
            }
            if cut < r.end {
                second.push(cut..r.end);
            }
            seen += r.len();
        }
        let (second, first) = join(|| judge(&second), || judge(&first));
        let ((mut first, p1), (second, p2)) = (first?, second?);
        first.extend(second);
        Ok((first, p1.max(p2)))
    }

    /// Per limit kind (in [`Limit::ALL`]'s order), the largest ratio of any wheel in the wheel
    /// states `states`, the bus's where it sags, the brownout's scaled to meet the aim at
    /// brownout·(1 + M); 0 for a kind no wheel has.
    pub fn ratios(&self, states: &[WheelState]) -> [f64; Limit::ALL.len()] {
        let bus = self.bus(states);
        std::array::from_fn(|j| {
            let kind = Limit::ALL[j];
            if kind == Limit::Brownout {
                return match (&self.sag, &bus) {
                    (Some((b, scale)), Some(bus)) if b.brownout().is_some() => {
                        brownout_ratio(b, bus) * scale
                    }
                    _ => 0.0,
                };
            }
            states
                .iter()
                .zip(&self.limits)
                .filter_map(|(st, l)| self.ratio(l, st, kind, bus.as_ref()))
                .fold(0.0, f64::max)
        })
    }

    /// The bus of one row's wheel states where it sags (`None`: the wheels' own ratios judge
    /// it at V_b, the supply current included).
    fn bus(&self, states: &[WheelState]) -> Option<Bus> {
        let (battery, _) = self.sag.as_ref()?;
        let draws = states.iter().zip(&self.limits).map(|(st, l)| {
            l.electrics(st)
                .map_or((0.0, 0.0), |(amps, volts)| (volts, amps))
        });
        Some(Bus::of(battery, draws))
    }

    /// [`Checker::broken`] for the rows in `keep`, read with a derivative window of rows
    /// around them.
    fn broken_in(&self, rows: &[[f64; 4]], keep: Range<usize>) -> Result<Verdicts> {
        let w = PathOptions::default().stencil.window();
        let from = keep.start.saturating_sub(w);
        let to = (keep.end + w).min(rows.len());
        let n = self.robot.wheels().len();
        let (mut splits, mut states) = (vec![Split::default(); n], vec![WheelState::default(); n]);
        let (mut omega, mut torque) = (vec![0.0; n], vec![0.0; n]);
        let has_mass = self.robot.body().is_some();
        let mut builder = StateBuilder::new(Form::Pose, PathOptions::default());
        let (mut broken, mut peak) = (Vec::new(), 0.0f64);
        let mut judge = |ready: &[(State, u64)]| {
            for (s, line) in ready {
                let row = *line as usize - 2;
                if !keep.contains(&row) {
                    continue;
                }
                self.converter.commands(s, &mut omega, &mut torque);
                let torque = if has_mass { &torque[..] } else { &[][..] };
                wheel_states(
                    self.converter.dynamics(),
                    s,
                    (&omega, torque),
                    &mut splits,
                    &mut states,
                );
                let (mut worst, mut judged) = (0.0f64, 0.0f64);
                let bus = self.bus(&states);
                for (st, l) in states.iter().zip(&self.limits) {
                    let w = self.worst(l, st, bus.as_ref());
                    worst = worst.max(w);
                    judged = judged.max(self.judged(l, st, w, bus.as_ref()));
                }
                if let (Some((battery, scale)), Some(bus)) = (&self.sag, &bus) {
                    let r = brownout_ratio(battery, bus);
                    worst = worst.max(r);
                    judged = judged.max(r * scale);
                }
                peak = if worst.is_nan() {
                    f64::INFINITY
                } else {
                    peak.max(worst)
                };
                if judged > self.above || !worst.is_finite() {
                    broken.push((row, judged));
                }
            }
        };
        for (k, r) in rows.iter().enumerate().take(to).skip(from) {
            let sample = Sample {
                t: r[0],
                values: [r[1], r[2], r[3]],
            };
            judge(builder.push(sample, k as u64 + 2)?);
        }
        judge(builder.finish()?);
        Ok((broken, peak))
    }
}

/// Rows from which a check runs on two threads.
const SPLIT: usize = 4000;

#[cfg(test)]
mod tests {
    use super::*;

    /// Judged in two halves on two threads, or range by range, a long file gets the verdicts
    /// of one pass.
    #[test]
    fn two_halves_judge_as_one_pass() {
        let robot = Robot::from_yaml(include_str!("../../robots/omni4.yaml")).unwrap();
        let check = Checker::new(&robot, LIMIT, 0.0).unwrap();
        let rows: Vec<[f64; 4]> = (0..SPLIT + 501)
            .map(|k| {
                let t = k as f64 * 0.002;
                [
                    t,
                    0.25 * (4.0 * t).sin(),
                    0.1 * (3.0 * t).sin(),
                    0.5 * t.sin(),
                ]
            })
            .collect();
        let (split, peak) = check.broken(&rows).unwrap();
        let (whole, whole_peak) = check.broken_in(&rows, 0..rows.len()).unwrap();
        assert_eq!(split, whole);
        assert_eq!(peak, whole_peak);
        assert!(peak > 1.0 && split.iter().any(|b| b.1 == peak));
        let mid = rows.len() / 2;
        assert!(split.iter().any(|b| b.0 < mid) && split.iter().any(|b| b.0 >= mid));
        assert!(split.len() < rows.len(), "some rows keep the limits");
        // Some ranges, then the rows between them: together the verdicts of one pass.
        let ranges = [3..700, 701..702, 2200..rows.len() - 5];
        let mut parts = check.broken_at(&rows, &ranges).unwrap().0;
        assert!(
            parts
                .iter()
                .all(|b| ranges.iter().any(|r| r.contains(&b.0)))
        );
        let rest = [0..3, 700..701, 702..2200, rows.len() - 5..rows.len()];
        parts.extend(check.broken_at(&rows, &rest).unwrap().0);
        parts.sort_by_key(|b| b.0);
        assert_eq!(parts, whole);
    }
}
