//! The clock's rows of a log made as its samples arrive (see [`super`]).

use super::{Out, ROWS};
use crate::error::{Error, LogProblem, Result};
use crate::io::schema::ANGLES;
use crate::log::Series;
use crate::log::align::{self, AlignOptions, Dropped};

/// The clock's rows made as samples arrive, as [`align`](crate::log::align()) makes them from
/// whole series.
pub(in crate::log) struct Aligner {
    signals: Vec<Signal>,
    clock: usize,
    hold: bool,
    turn: f64,
    per_radian: f64,
    origin: i64,
    /// `origin` is the clock's first sample, still to arrive.
    origin_to_come: bool,
    /// The clock's next row: the index of its sample.
    row: usize,
    /// Every sample has arrived.
    done: bool,
    /// Rows kept so far.
    kept: usize,
}

/// One signal's samples not yet passed by the rows.
struct Signal {
    ours: String,
    signal: String,
    radians: bool,
    angle: bool,
    /// The index of `times[0]` among all the signal's samples.
    base: usize,
    times: Vec<i64>,
    values: Vec<f64>,
    first: Option<i64>,
    last: Option<i64>,
    /// Unwrapping: the last raw value and the offset added to it.
    previous: f64,
    offset: f64,
    /// The index of the last sample at or before the last row kept.
    k: usize,
    /// Rows dropped before its first sample and after its last.
    start: usize,
    end: usize,
}

impl Signal {
    /// The value at `t`, a row's time within the signal's span whose samples around it
    /// have arrived.
    #[inline]
    fn at(&mut self, t: i64, hold: bool) -> f64 {
        let len = self.base + self.times.len();
        while self.k + 1 < len && self.times[self.k + 1 - self.base] <= t {
            self.k += 1;
        }
        let at = self.k - self.base;
        let (t0, v0) = (self.times[at], self.values[at]);
        if hold || t == t0 || self.k + 1 == len {
            return v0;
        }
        let (t1, v1) = (self.times[at + 1], self.values[at + 1]);
        let f = (t - t0) as f64 / (t1 - t0) as f64;
        v0 + (v1 - v0) * f
    }

    /// Forgets the samples before `from` once they are many.
    fn trim(&mut self, from: usize) {
        let n = from - self.base;
        if n >= 4 * ROWS && 2 * n >= self.times.len() {
            self.times.drain(..n);
            self.values.drain(..n);
            self.base = from;
        }
    }
}

impl Aligner {
    /// An aligner of `series`: their samples already there, checked and prepared
    /// ([`align::prepare`]) when `whole`; else none yet, to be [`Aligner::push`]ed (then,
    /// with [`AlignOptions::from_clock_start`], `t` counts from the clock's first sample
    /// pushed).
    pub(in crate::log) fn new(
        series: Vec<Series>,
        options: &AlignOptions,
        whole: bool,
    ) -> Result<Self> {
        let clock = align::clock_of(&series, &options.clock)?;
        let turn = options.turn.unwrap_or(std::f64::consts::TAU);
        let signals = series
            .into_iter()
            .map(|s| Signal {
                angle: ANGLES.contains(&s.ours.as_str()),
                ours: s.ours,
                signal: s.signal,
                radians: s.radians,
                base: 0,
                first: s.times.first().copied(),
                last: s.times.last().copied(),
                times: s.times,
                values: s.values,
                previous: 0.0,
                offset: 0.0,
                k: 0,
                start: 0,
                end: 0,
            })
            .collect::<Vec<_>>();
        let origin = match (options.from_clock_start, signals[clock].first) {
            (true, Some(t)) => t,
            _ => 0,
        };
        Ok(Aligner {
            signals,
            clock,
            hold: options.hold,
            turn,
            per_radian: turn / std::f64::consts::TAU,
            origin,
            origin_to_come: options.from_clock_start && !whole,
            row: 0,
            done: whole,
            kept: 0,
        })
    }

    /// The table's names and the clock's signal.
    pub(in crate::log) fn heads(&self) -> (Vec<String>, String) {
        let names = std::iter::once(crate::io::schema::TIME.to_string())
            .chain(self.signals.iter().map(|s| s.ours.clone()))
            .collect();
        (names, self.signals[self.clock].signal.clone())
    }

    /// The next sample of signal `s` (in time order): checked as [`align`](crate::log::align())
    /// checks a series, and prepared as it prepares one.
    #[inline]
    pub(in crate::log) fn push(&mut self, s: usize, t: i64, value: f64) -> Result<()> {
        let sig = &mut self.signals[s];
        if sig.last.is_some_and(|last| t <= last) {
            return Err(Error::Log(LogProblem::RepeatedTime {
                signal: sig.signal.clone(),
                t,
            }));
        }
        if !value.is_finite() {
            return Err(Error::Log(LogProblem::NotFinite {
                signal: sig.signal.clone(),
                t,
                value,
            }));
        }
        let mut v = value;
        if sig.radians && self.per_radian != 1.0 {
            v *= self.per_radian;
        }
        if sig.angle {
            if sig.first.is_some() {
                let step = v - sig.previous;
                sig.offset -= self.turn * (step / self.turn).round();
                sig.previous = v;
                v += sig.offset;
            } else {
                sig.previous = v;
            }
        }
        if sig.first.is_none() {
            sig.first = Some(t);
            if s == self.clock && self.origin_to_come {
                self.origin = t;
                self.origin_to_come = false;
            }
        }
        sig.last = Some(t);
        sig.times.push(t);
        sig.values.push(v);
        Ok(())
    }

    /// Makes the rows that are ready into `out`; false when it pauses with a batch to hand
    /// over (call again once it has been read).
    pub(in crate::log) fn rows(&mut self, out: &mut Out) -> bool {
        let hold = self.hold;
        loop {
            let c = &self.signals[self.clock];
            if self.row >= c.base + c.times.len() {
                break;
            }
            let t = c.times[self.row - c.base];
            if !self.done && !self.signals.iter().all(|s| s.last.is_some_and(|l| l >= t)) {
                break;
            }
            self.row += 1;
            let mut kept = true;
            for s in &mut self.signals {
                // Every signal has samples here: see `finish`.
                let (first, last) = (s.first.unwrap_or(i64::MIN), s.last.unwrap_or(i64::MAX));
                if t < first {
                    s.start += 1;
                    kept = false;
                } else if t > last {
                    s.end += 1;
                    kept = false;
                }
            }
            if !kept {
                continue;
            }
            if self.kept == 0 {
                out.set_origin(self.origin);
            }
            self.kept += 1;
            out.batch.push((t - self.origin) as f64 / 1e9);
            for s in &mut self.signals {
                out.batch.push(s.at(t, hold));
            }
            if !out.flush(false) {
                return false;
            }
        }
        let (clock, row) = (self.clock, self.row);
        for (k, s) in self.signals.iter_mut().enumerate() {
            let from = if k == clock { s.k.min(row) } else { s.k };
            s.trim(from);
        }
        true
    }

    /// Every sample has arrived (or the problem that leaves a signal without one): the rows
    /// left are made by [`Aligner::rows`] without waiting for more.
    pub(in crate::log) fn end(&mut self) -> Result<()> {
        if let Some(s) = self.signals.iter().find(|s| s.first.is_none()) {
            return Err(Error::Log(LogProblem::NoSamples {
                signal: s.signal.clone(),
            }));
        }
        self.done = true;
        Ok(())
    }

    /// The last rows have been made ([`Aligner::rows`] after [`Aligner::end`]): the last
    /// batch handed over, and the rows dropped at the ends (or the problem that leaves no
    /// row).
    pub(in crate::log) fn last(&mut self, out: &mut Out) -> Result<Vec<Dropped>> {
        out.flush(true);
        if self.kept == 0 {
            let clock = self.signals[self.clock].signal.clone();
            return Err(Error::Log(LogProblem::NoOverlap {
                late: clock.clone(),
                early: clock.clone(),
                clock,
            }));
        }
        Ok(self
            .signals
            .iter()
            .filter(|s| s.start > 0 || s.end > 0)
            .map(|s| Dropped {
                signal: s.signal.clone(),
                start: s.start,
                end: s.end,
            })
            .collect())
    }
}
