//! The slip per wheel: each wheel's residual ω_i − (J₀·u)_i, and which wheel, if any, the
//! log blames.
//!
//! The residual r = ω − J₀·J₀⁺·ω = P·ω lies in the space no rigid motion reaches (P, the
//! projector onto it, symmetric and idempotent). With one wheel's sign flipped, ω' = ω −
//! 2ω_i·e_i, the residual is r − 2ω_i·P·e_i and its square ‖r‖² − 4ω_i·r_i + 4ω_i²·P_ii
//! (as r·P·e_i = r_i): what each wheel's flip would leave costs O(1) per wheel and row. An
//! encoder or motor wired backwards leaves a large slip that one flip removes; on a
//! four-wheel mecanum or X drive every wheel's residual has the same size (P has rank 1 and
//! equal diagonal), so only the flip can tell the wheel.

/// A wheel dominates when its residual's RMS is over this many times the next largest.
pub const DOMINANCE: f64 = 3.0;

/// Slip below this fraction of the wheels' RMS speed is not blamed on any wheel: encoder
/// quantisation and timing jitter leave that much on a sound robot.
pub const FLOOR: f64 = 0.01;

/// A flip explains the log when it leaves under this fraction of the slip's RMS, and under
/// 1/[`DOMINANCE`] of what the next best flip leaves.
pub const EXPLAINS: f64 = 0.1;

/// The slip of every row so far, per wheel and with each wheel flipped.
#[derive(Debug, Clone, PartialEq)]
pub struct SlipFit {
    names: Vec<String>,
    /// P_ii of each wheel.
    diagonal: Vec<f64>,
    rows: u64,
    /// Σ r_i² over the rows, per wheel.
    residual: Vec<f64>,
    /// Σ ‖r‖² with each wheel's sign flipped.
    flipped: Vec<f64>,
    /// Σ ‖r‖² and Σ ‖ω‖².
    total: f64,
    speed: f64,
}

/// The wheel a log blames.
#[derive(Debug, Clone, PartialEq)]
pub struct SlipSuspect {
    /// The wheel's name.
    pub wheel: String,
    /// The RMS of its residual and the next largest wheel's, rad/s.
    pub rms: (f64, f64),
    /// Whether its residual dominates the others' (RMS over 3 times the next largest).
    pub dominant: bool,
    /// The RMS slip (rad/s) as read.
    pub slip: f64,
    /// The RMS slip (rad/s) with this wheel's sign flipped, when that explains the log
    /// (under a tenth of the slip as read, and under a third of any other wheel's flip).
    pub flipped: Option<f64>,
}

/// The blame in words: the wheel's residual against the others', and whether flipping its
/// sign explains the log (what `odometry` warns).
impl std::fmt::Display for SlipSuspect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::io::number;
        write!(f, "the wheels slip {} rad/s (RMS)", number(self.slip))?;
        if self.dominant {
            write!(
                f,
                ", most of it wheel '{}''s ({} rad/s against {} for the next wheel): is it \
                 slipping, or its radius or position wrong?",
                self.wheel,
                number(self.rms.0),
                number(self.rms.1)
            )?;
        }
        if let Some(flipped) = self.flipped {
            write!(
                f,
                "; with wheel '{}''s sign flipped it would be {} rad/s: flipping it explains \
                 the log (an encoder or motor wired backwards?)",
                self.wheel,
                number(flipped)
            )?;
        }
        Ok(())
    }
}

impl SlipFit {
    /// No row yet, for wheels `names` whose P_ii are `diagonal`.
    pub(super) fn new(names: Vec<String>, diagonal: Vec<f64>) -> Self {
        let n = names.len();
        SlipFit {
            names,
            diagonal,
            rows: 0,
            residual: vec![0.0; n],
            flipped: vec![0.0; n],
            total: 0.0,
            speed: 0.0,
        }
    }

    /// One row: the wheel speeds `omega` and their residuals `r` (rad/s).
    pub(super) fn add(&mut self, omega: &[f64], r: &[f64]) {
        let total: f64 = r.iter().map(|v| v * v).sum();
        self.rows += 1;
        self.total += total;
        self.speed += omega.iter().map(|v| v * v).sum::<f64>();
        for i in 0..r.len() {
            self.residual[i] += r[i] * r[i];
            let w = omega[i];
            // Rounding can take a flip that removes all of the slip a hair below zero.
            let flipped = total - 4.0 * w * r[i] + 4.0 * w * w * self.diagonal[i];
            self.flipped[i] += flipped.max(0.0);
        }
    }

    /// The wheel the log blames: one whose residual dominates, or whose sign flipped
    /// explains the slip; `None` for slip under 1% of the wheels' RMS speed.
    pub fn suspect(&self) -> Option<SlipSuspect> {
        let n = self.names.len();
        if self.rows == 0 || n < 2 {
            return None;
        }
        let rows = self.rows as f64;
        let rms = |s: f64| (s / rows).sqrt();
        let slip = rms(self.total);
        if slip <= FLOOR * rms(self.speed / n as f64) || slip == 0.0 {
            return None;
        }
        let by_residual = ranked(&self.residual);
        let by_flip = ranked(&self.flipped);
        let (best, second) = (by_flip[0], by_flip[1]);
        let explains = rms(self.flipped[best]) < EXPLAINS * slip
            && rms(self.flipped[best]) * DOMINANCE <= rms(self.flipped[second]);
        let (top, next) = (by_residual[n - 1], by_residual[n - 2]);
        let dominant = rms(self.residual[top]) > DOMINANCE * rms(self.residual[next]);
        let wheel = match (explains, dominant) {
            (true, _) => best,
            (false, true) => top,
            (false, false) => return None,
        };
        let others = (0..n).filter(|&j| j != wheel).map(|j| self.residual[j]);
        Some(SlipSuspect {
            wheel: self.names[wheel].clone(),
            rms: (rms(self.residual[wheel]), rms(others.fold(0.0, f64::max))),
            dominant: dominant && wheel == top,
            slip,
            flipped: explains.then(|| rms(self.flipped[best])),
        })
    }
}

/// The indices of `values` from the smallest to the largest.
fn ranked(values: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fit(rows: &[([f64; 4], [f64; 4])]) -> SlipFit {
        let names = ["a", "b", "c", "d"].map(String::from).to_vec();
        let mut fit = SlipFit::new(names, vec![0.75; 4]);
        for (omega, r) in rows {
            fit.add(omega, r);
        }
        fit
    }

    #[test]
    fn a_wheel_over_three_times_the_next_dominates_and_noise_blames_none() {
        let omega = [10.0, 10.0, 10.0, 10.0];
        let s = fit(&[(omega, [0.1, 0.1, 2.0, 0.1]); 5]).suspect().unwrap();
        assert_eq!((s.wheel.as_str(), s.dominant), ("c", true));
        assert!((s.rms.0 - 2.0).abs() < 1e-12 && (s.rms.1 - 0.1).abs() < 1e-12);
        // Three times the next is not enough to blame it.
        assert_eq!(fit(&[(omega, [0.5, 0.5, 1.5, 0.5])]).suspect(), None);
        // Under 1% of the wheel speeds: no wheel is blamed, however uneven.
        assert_eq!(fit(&[(omega, [0.0, 0.0, 0.09, 0.0])]).suspect(), None);
        assert_eq!(fit(&[]).suspect(), None);
    }
}
