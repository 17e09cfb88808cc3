//! From samples to the cart's state, streaming (SPEC 3).
//!
//! Samples arrive one at a time. The heading is unwrapped (pose form) or the pose integrated by
//! the trapezoid rule (twist forms, equation 4.8) as each sample comes in; derivatives need the
//! samples around it, so a sample's state is released once the window W centred on it is
//! complete (or, in the last W/2 samples, at the end of the file). Only W samples are held.

use std::collections::VecDeque;

use super::derivative::{Stencil, Weights};
use super::integrate::{Integrator, Unwrapper, check_increasing};
use super::trajectory::{Form, Sample};
use crate::error::{Error, Result};
use crate::frame::{Frame, Pose, WorldAccel, WorldTwist};

/// The world-frame state of the cart at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// Time, s.
    pub t: f64,
    /// x, y (m) and heading φ (rad, unwrapped or integrated).
    pub pose: Pose,
    /// ẋ, ẏ (m/s), φ̇ (rad/s).
    pub vel: WorldTwist,
    /// ẍ, ÿ (m/s²), φ̈ (rad/s²).
    pub acc: WorldAccel,
}

/// The unit of a file's heading (pose form) or of its omega (twist forms).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HeadingUnit {
    /// Radians (rad, rad/s).
    #[default]
    Radians,
    /// Degrees (deg, deg/s).
    Degrees,
}

impl HeadingUnit {
    /// The factor taking this unit to radians (1 or π/180).
    pub fn scale(self) -> f64 {
        match self {
            HeadingUnit::Radians => 1.0,
            HeadingUnit::Degrees => 1f64.to_radians(),
        }
    }
}

/// How samples become states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathOptions {
    /// Derivative rule.
    pub stencil: Stencil,
    /// Start pose for the twist forms: x, y (m), φ (rad).
    pub start: Pose,
    /// The file's heading unit.
    pub heading_unit: HeadingUnit,
    /// Unwrap jumps of the heading larger than π (pose form).
    pub unwrap: bool,
}

impl Default for PathOptions {
    fn default() -> Self {
        PathOptions {
            stencil: Stencil::default(),
            start: Pose([0.0; 3]),
            heading_unit: HeadingUnit::Radians,
            unwrap: true,
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Slot {
    t: f64,
    pose: Pose,
    /// World twist (twist forms only).
    vel: WorldTwist,
    line: u64,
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
    weights: Weights,
    /// States that became ready in the last call, with the line of their sample.
    ready: Vec<(State, u64)>,
}

impl StateBuilder {
    /// A builder for samples of the given form.
    pub fn new(form: Form, options: PathOptions) -> Self {
        StateBuilder {
            form,
            options,
            // Nothing is sized by the window up front: the buffers grow with the samples that
            // arrive, so a window far larger than the file costs nothing before the file is
            // found too short.
            slots: VecDeque::new(),
            count: 0,
            unwrap: Unwrapper::default(),
            integrator: Integrator::new(options.start),
            times: Vec::new(),
            weights: Weights::new(options.stencil),
            ready: Vec::new(),
        }
    }

    /// Takes the next sample (from line `line`) and returns the states that became ready
    /// with it (none until the first window is full, then one, at first half a window),
    /// each with the line of its sample.
    pub fn push(&mut self, sample: Sample, line: u64) -> Result<&[(State, u64)]> {
        self.ready.clear();
        let slot = self.prepare(sample, line)?;
        self.slots.push_back(slot);
        self.count += 1;
        let w = self.options.stencil.window();
        let half = w / 2;
        if self.slots.len() > w {
            self.slots.pop_front();
            self.ready_at(half)?;
        } else if self.slots.len() == w {
            for j in 0..=half {
                self.ready_at(j)?;
            }
        }
        Ok(&self.ready)
    }

    /// Ends the stream: returns the last states, or fails when there were too few samples.
    pub fn finish(&mut self) -> Result<&[(State, u64)]> {
        self.ready.clear();
        let w = self.options.stencil.window();
        if self.count < w as u64 {
            return Err(Error::TooShort {
                samples: self.count,
                needed: w as u64,
                reason: "the derivative window",
            });
        }
        for j in w / 2 + 1..w {
            self.ready_at(j)?;
        }
        Ok(&self.ready)
    }

    /// Samples pushed so far.
    pub fn count(&self) -> u64 {
        self.count
    }

    fn prepare(&mut self, s: Sample, line: u64) -> Result<Slot> {
        if let Some(p) = self.slots.back() {
            check_increasing(s.t, line, p.t, p.line)?;
        }
        let scale = self.options.heading_unit.scale();
        let [a, b, c] = s.values;
        let (pose, vel) = match self.form {
            Form::Pose => {
                let phi = c * scale;
                let phi = if self.options.unwrap {
                    self.unwrap.next(phi)
                } else {
                    phi
                };
                (Pose([a, b, phi]), WorldTwist::default())
            }
            Form::WorldTwist => self.integrator.next(s.t, [a, b], c * scale, Frame::World),
            Form::BodyTwist => self.integrator.next(s.t, [a, b], c * scale, Frame::Body),
        };
        Ok(Slot {
            t: s.t,
            pose,
            vel,
            line,
        })
    }

    /// Differentiates at slot `j` of the window and appends its state to `ready`.
    fn ready_at(&mut self, j: usize) -> Result<()> {
        let w = self.slots.len();
        if self.times.len() != w {
            self.times.resize(w, 0.0);
        }
        for (t, slot) in self.times.iter_mut().zip(&self.slots) {
            *t = slot.t;
        }
        let here = self.slots[j];
        let stencil = self.options.stencil;
        let weights = self
            .weights
            .compute(&self.times, j)
            .map_err(|_| Error::Derivative {
                line: here.line,
                window: stencil.window(),
            })?;
        let mut state = State {
            t: here.t,
            pose: here.pose,
            ..State::default()
        };
        match self.form {
            Form::Pose => {
                for ((slot, w1), w2) in self.slots.iter().zip(weights.d1).zip(weights.d2) {
                    for c in 0..3 {
                        state.vel[c] += w1 * slot.pose[c];
                        state.acc[c] += w2 * slot.pose[c];
                    }
                }
                state.vel = WorldTwist(state.vel.0.map(|v| v * weights.k1));
                state.acc = WorldAccel(state.acc.0.map(|a| a * weights.k2));
            }
            Form::WorldTwist | Form::BodyTwist => {
                state.vel = here.vel;
                for (slot, w1) in self.slots.iter().zip(weights.d1) {
                    for c in 0..3 {
                        state.acc[c] += w1 * slot.vel[c];
                    }
                }
                state.acc = WorldAccel(state.acc.0.map(|a| a * weights.k1));
            }
        }
        self.ready.push((state, here.line));
        Ok(())
    }
}
