//! From samples to the cart's state, streaming (SPEC 3).
//!
//! Samples arrive one at a time. The heading is unwrapped (pose form) or the pose integrated by
//! the trapezoid rule (twist forms, equation 4.8) as each sample comes in; derivatives need the
//! samples around it, so a sample's state is released once the window W centred on it is
//! complete (or, in the last W/2 samples, at the end of the file). Only W samples are held.

use std::collections::VecDeque;
use std::f64::consts::{PI, TAU};

use crate::derivative::Stencil;
use crate::error::{Error, Result, num};
use crate::kinematics::to_world;
use crate::trajectory::{Form, Sample};

/// The world-frame state of the cart at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// Time, s.
    pub t: f64,
    /// x, y (m) and heading φ (rad, unwrapped or integrated).
    pub pose: [f64; 3],
    /// ẋ, ẏ (m/s), φ̇ (rad/s).
    pub vel: [f64; 3],
    /// ẍ, ÿ (m/s²), φ̈ (rad/s²).
    pub acc: [f64; 3],
}

/// How samples become states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathOptions {
    /// Derivative rule.
    pub stencil: Stencil,
    /// Start pose for the twist forms: x, y (m), φ (rad).
    pub start: [f64; 3],
    /// Factor taking the file's heading unit to radians (1 or π/180).
    pub heading_scale: f64,
    /// Unwrap jumps of the heading larger than π (pose form).
    pub unwrap: bool,
}

impl Default for PathOptions {
    fn default() -> Self {
        PathOptions {
            stencil: Stencil::default(),
            start: [0.0; 3],
            heading_scale: 1.0,
            unwrap: true,
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Slot {
    t: f64,
    pose: [f64; 3],
    /// World twist (twist forms only).
    vel: [f64; 3],
    line: u64,
}

/// Running state of numpy.unwrap, one sample at a time.
#[derive(Debug, Clone, Copy, Default)]
pub struct Unwrapper {
    previous: Option<f64>,
    correction: f64,
}

impl Unwrapper {
    /// The unwrapped value of the next sample `p` (radians), numpy.unwrap semantics.
    pub fn next(&mut self, p: f64) -> f64 {
        if let Some(prev) = self.previous {
            let dd = p - prev;
            // numpy computes the correction everywhere and keeps it where |dd| ≥ π; computing
            // it only there gives the same numbers without a remainder per sample.
            if dd.abs() >= PI {
                let mut ddmod = (dd + PI).rem_euclid(TAU) - PI;
                if ddmod == -PI && dd > 0.0 {
                    ddmod = PI;
                }
                self.correction += ddmod - dd;
            }
        }
        self.previous = Some(p);
        p + self.correction
    }
}

/// Fails unless `t` (on `line`) comes strictly after the previous sample's `prev_t`.
pub fn check_increasing(t: f64, line: u64, prev_t: f64, prev_line: u64) -> Result<()> {
    if t > prev_t {
        return Ok(());
    }
    Err(Error::Row {
        line,
        problem: format!(
            "t = {} does not increase (previous sample, line {prev_line}, has t = {})",
            num(t),
            num(prev_t)
        ),
    })
}

/// Trapezoid integration of a twist into a pose (SPEC 3, document equation 4.8), one sample
/// at a time: first the heading, then the world velocity (rotated from the body frame at the
/// new heading when the twist is a body twist), then x and y.
#[derive(Debug, Clone, Copy)]
pub struct Integrator {
    start: [f64; 3],
    /// Time, pose and world twist of the previous sample.
    previous: Option<(f64, [f64; 3], [f64; 3])>,
}

impl Integrator {
    /// Starts at pose `start` (x, y, φ in radians) at the first sample.
    pub fn new(start: [f64; 3]) -> Self {
        Integrator {
            start,
            previous: None,
        }
    }

    /// The pose and world twist at time `t`, given the velocity `v` (body frame if `body`)
    /// and heading rate `omega` there.
    pub fn next(&mut self, t: f64, v: [f64; 2], omega: f64, body: bool) -> ([f64; 3], [f64; 3]) {
        let phi = match self.previous {
            None => self.start[2],
            Some((t0, p, w)) => p[2] + 0.5 * (w[2] + omega) * (t - t0),
        };
        let [vx, vy] = if body { to_world(phi.sin_cos(), v) } else { v };
        let (x, y) = match self.previous {
            None => (self.start[0], self.start[1]),
            Some((t0, p, w)) => {
                let dt = t - t0;
                (p[0] + 0.5 * (w[0] + vx) * dt, p[1] + 0.5 * (w[1] + vy) * dt)
            }
        };
        let (pose, twist) = ([x, y, phi], [vx, vy, omega]);
        self.previous = Some((t, pose, twist));
        (pose, twist)
    }
}

/// Turns a stream of samples into a stream of states.
pub struct StateBuilder {
    form: Form,
    options: PathOptions,
    slots: VecDeque<Slot>,
    count: u64,
    unwrap: Unwrapper,
    integrator: Integrator,
    times: Vec<f64>,
    d1: Vec<f64>,
    d2: Vec<f64>,
}

impl StateBuilder {
    /// A builder for samples of the given form.
    pub fn new(form: Form, options: PathOptions) -> Self {
        let w = options.stencil.window();
        StateBuilder {
            form,
            options,
            slots: VecDeque::with_capacity(w + 1),
            count: 0,
            unwrap: Unwrapper::default(),
            integrator: Integrator::new(options.start),
            times: vec![0.0; w],
            d1: vec![0.0; w],
            d2: vec![0.0; w],
        }
    }

    /// Takes the next sample (from line `line`) and hands every state that became complete
    /// to `emit`, with the line of the sample it belongs to.
    pub fn push<F>(&mut self, sample: Sample, line: u64, emit: &mut F) -> Result<()>
    where
        F: FnMut(&State, u64) -> Result<()> + ?Sized,
    {
        let slot = self.prepare(sample, line)?;
        self.slots.push_back(slot);
        self.count += 1;
        let w = self.options.stencil.window();
        let half = w / 2;
        if self.slots.len() > w {
            self.slots.pop_front();
            self.emit_at(half, emit)?;
        } else if self.slots.len() == w {
            for j in 0..=half {
                self.emit_at(j, emit)?;
            }
        }
        Ok(())
    }

    /// Ends the stream: emits the last states, or fails when there were too few samples.
    pub fn finish<F>(&mut self, emit: &mut F) -> Result<u64>
    where
        F: FnMut(&State, u64) -> Result<()> + ?Sized,
    {
        let w = self.options.stencil.window();
        if self.count < w as u64 {
            return Err(Error::TooShort {
                samples: self.count,
                needed: w,
            });
        }
        for j in w / 2 + 1..w {
            self.emit_at(j, emit)?;
        }
        Ok(self.count)
    }

    fn prepare(&mut self, s: Sample, line: u64) -> Result<Slot> {
        if let Some(p) = self.slots.back() {
            check_increasing(s.t, line, p.t, p.line)?;
        }
        let scale = self.options.heading_scale;
        let [a, b, c] = s.values;
        let (pose, vel) = match self.form {
            Form::Pose => {
                let phi = c * scale;
                let phi = if self.options.unwrap {
                    self.unwrap.next(phi)
                } else {
                    phi
                };
                ([a, b, phi], [0.0; 3])
            }
            Form::WorldTwist => self.integrator.next(s.t, [a, b], c * scale, false),
            Form::BodyTwist => self.integrator.next(s.t, [a, b], c * scale, true),
        };
        Ok(Slot {
            t: s.t,
            pose,
            vel,
            line,
        })
    }

    fn emit_at<F>(&mut self, j: usize, emit: &mut F) -> Result<()>
    where
        F: FnMut(&State, u64) -> Result<()> + ?Sized,
    {
        for (t, slot) in self.times.iter_mut().zip(&self.slots) {
            *t = slot.t;
        }
        self.options
            .stencil
            .weights(&self.times, j, &mut self.d1, &mut self.d2);
        let here = self.slots[j];
        let mut state = State {
            t: here.t,
            pose: here.pose,
            ..State::default()
        };
        match self.form {
            Form::Pose => {
                for ((slot, w1), w2) in self.slots.iter().zip(&self.d1).zip(&self.d2) {
                    for c in 0..3 {
                        state.vel[c] += w1 * slot.pose[c];
                        state.acc[c] += w2 * slot.pose[c];
                    }
                }
            }
            Form::WorldTwist | Form::BodyTwist => {
                state.vel = here.vel;
                for (slot, w1) in self.slots.iter().zip(&self.d1) {
                    for c in 0..3 {
                        state.acc[c] += w1 * slot.vel[c];
                    }
                }
            }
        }
        emit(&state, here.line)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwrap_follows_numpy() {
        // numpy.unwrap([0, 3, -3, 0.5, 7]) = [0, 3, 3.28318531, 0.5, 0.71681469]
        let mut u = Unwrapper::default();
        let got: Vec<f64> = [0.0, 3.0, -3.0, 0.5, 7.0]
            .iter()
            .map(|&p| u.next(p))
            .collect();
        let want = [0.0, 3.0, -3.0 + TAU, 0.5, 7.0 - TAU];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{got:?}");
        }
    }
}
