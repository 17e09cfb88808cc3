//! A log's rows made while the command already converts the first ones: the rows of
//! [`align`](crate::log::align()), the same numbers, made a batch at a time as the command
//! reads the streamed rows of a [`Table`], on the thread that reads them (a command reads
//! its input on a thread of its own: the log is decoded there, as a CSV file is parsed).
//!
//! A data log whose wanted records are in time order, and a bag whose wanted topics'
//! messages are, are decoded and aligned at once: a row of the clock is made as soon as every
//! signal has a sample at or after its time (or the log has ended), so the decoding runs
//! beside the command instead of before it. Any other log is read whole first, as before,
//! and only the alignment runs beside the command.
//!
//! What is told about the log stays what reading it whole tells, in the same order: when
//! anything stops the rows early (a problem in the log, or the command's own error), the
//! log is read whole once more, and its error, if it has one, is the error
//! ([`RowClock::settle`]); its warnings (a cut, dropped rows) are told only when reading it
//! whole would have told them, before the command's error.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicI64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use super::Series;
use super::align::{self, AlignOptions, Dropped};
use crate::error::{Error, Result};
use crate::io::Table;
use crate::io::table::Batches;

mod aligner;

pub(super) use aligner::Aligner;

/// Rows per batch handed to the command.
const ROWS: usize = 1024;

/// A log's warnings, told once each is certain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Told<'a> {
    /// The log is cut short inside the record at this byte; the records before are read.
    Cut {
        /// The record's offset.
        at: u64,
    },
    /// Rows of the clock were dropped at the ends (possibly none).
    Dropped {
        /// The signal whose times are the rows.
        clock: &'a str,
        /// The rows dropped, per signal that dropped any.
        dropped: &'a [Dropped],
    },
}

/// What a streamed log tells, on whichever thread knows it.
pub type Tell = Box<dyn FnMut(Told<'_>) + Send>;

/// A log's rows, streamed.
#[derive(Debug)]
pub struct Streamed {
    /// `t` (seconds) and one column per signal: a streamed table, read once.
    pub table: Table,
    /// The signal whose times are the rows.
    pub clock: String,
    /// Each row's time, what they count from, and the log's own verdict.
    pub rows: RowClock,
}

/// The times of the rows made so far, what they count from, and the log's verdict once the
/// rows stop.
#[derive(Clone)]
pub struct RowClock {
    made: Arc<Made>,
    rows: Arc<Mutex<dyn Rows>>,
}

/// What is known of the rows made so far, shared by the rows' maker and the [`RowClock`].
#[derive(Default)]
struct Made {
    /// `t` of every row handed over.
    times: Mutex<Vec<f64>>,
    /// What `t` counts from, ns.
    origin: AtomicI64,
}

impl std::fmt::Debug for RowClock {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let rows = lock(&self.made.times).len();
        write!(f, "RowClock({rows} rows)")
    }
}

fn lock<T: ?Sized>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

impl RowClock {
    /// The time `t` (seconds) of row `row` (0-based), if it was handed over.
    pub fn time(&self, row: usize) -> Option<f64> {
        lock(&self.made.times).get(row).copied()
    }

    /// What `t` counts from, ns (as [`super::Aligned::origin`]): known once the first row
    /// is handed over (a bag's clock's first sample may come only then), 0 before.
    pub fn origin(&self) -> i64 {
        self.made.origin.load(Ordering::Relaxed)
    }

    /// The log's own error if it has one: what reading the log whole reports before any row
    /// is converted, and so what a command's error gives way to. When the command stopped
    /// reading before the rows ended, the log is read whole now to know it. Once: later calls
    /// give `None`.
    pub fn settle(&self) -> Option<Error> {
        lock(&self.rows).settle()
    }
}

/// The rows of a streamed log, made when they are asked for.
trait Rows: Send {
    /// The next batch (row-major), or the error that ends the rows; None after the last.
    fn next(&mut self) -> Option<Result<Vec<f64>>>;
    /// See [`RowClock::settle`].
    fn settle(&mut self) -> Option<Error>;
}

/// A streamed table's batches: asked of the rows' maker by the thread reading the table.
struct Pulled(Arc<Mutex<dyn Rows>>);

impl Batches for Pulled {
    fn next(&mut self) -> Option<Result<Vec<f64>>> {
        lock(&self.0).next()
    }
}

/// The batches made, on their way to the command.
pub(super) struct Out {
    made: Arc<Made>,
    /// Batches made and not yet read, then the error that ends them.
    ready: VecDeque<Result<Vec<f64>>>,
    batch: Vec<f64>,
    width: usize,
}

impl Out {
    fn new(made: Arc<Made>, width: usize) -> Out {
        Out {
            made,
            ready: VecDeque::new(),
            batch: Vec::with_capacity(ROWS * width),
            width,
        }
    }

    /// Hands the batch over when it is full, or now with `now`; false while a batch waits to
    /// be read: then the rows pause, to go on once it has been.
    fn flush(&mut self, now: bool) -> bool {
        if !self.batch.is_empty() && (now || self.batch.len() >= ROWS * self.width) {
            let batch = std::mem::replace(&mut self.batch, Vec::with_capacity(ROWS * self.width));
            lock(&self.made.times).extend(batch.iter().step_by(self.width).copied());
            self.ready.push_back(Ok(batch));
        }
        self.ready.is_empty()
    }

    /// What `t` counts from, told before the first row is handed over.
    fn set_origin(&self, origin: i64) {
        self.made.origin.store(origin, Ordering::Relaxed);
    }
}

/// The samples of a log, handed to the rows a part at a time.
pub(super) trait Feed: Send + 'static {
    /// Pushes the next part of the samples to `aligner` (a chunk, some thousands of records);
    /// false once every sample has been pushed. An error is the one that stops the rows.
    fn feed(&mut self, aligner: &mut Aligner) -> Result<bool>;
    /// The rows stopped early: the log read whole, telling what that tells (but what was told
    /// before the first row); its error, if it has one.
    fn whole(&mut self, tell: &mut Tell) -> Option<Error>;
}

/// How far the rows are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// Samples are still to be pushed.
    Feeding,
    /// Every sample has been pushed; the last rows are still to be made.
    Ending,
    /// The rows have ended, or stopped.
    Ended,
}

/// A log's rows made from its feed, a batch at a time.
struct Maker<F> {
    feed: F,
    aligner: Aligner,
    out: Out,
    tell: Tell,
    /// The clock's signal.
    clock: String,
    /// The dropped rows were told before the first row (a log read whole).
    dropped_told: bool,
    phase: Phase,
    /// The log's own error, found when the rows stopped early.
    verdict: Option<Error>,
}

impl<F: Feed> Maker<F> {
    /// The rows stop with the error `own`: the log's verdict is that of reading it whole.
    fn fail(&mut self, own: Error) {
        self.verdict = self.feed.whole(&mut self.tell);
        self.out.ready.push_back(Err(own));
        self.phase = Phase::Ended;
    }

    /// Every sample has been pushed and the rows made: the last batch, then the rows dropped
    /// at the ends told (unless they were, before the first row), or the problem that leaves
    /// no row.
    fn last(&mut self) {
        match self.aligner.last(&mut self.out) {
            Ok(dropped) => {
                if !self.dropped_told {
                    (self.tell)(Told::Dropped {
                        clock: &self.clock,
                        dropped: &dropped,
                    });
                }
                self.phase = Phase::Ended;
            }
            Err(e) => self.fail(e),
        }
    }
}

impl<F: Feed> Rows for Maker<F> {
    fn next(&mut self) -> Option<Result<Vec<f64>>> {
        loop {
            if let Some(batch) = self.out.ready.pop_front() {
                return Some(batch);
            }
            if self.phase == Phase::Ended {
                return None;
            }
            // The rows the samples pushed so far make, a batch at a time.
            if !self.aligner.rows(&mut self.out) {
                continue;
            }
            if self.phase == Phase::Ending {
                self.last();
                continue;
            }
            match self.feed.feed(&mut self.aligner) {
                Ok(true) => {}
                Ok(false) => match self.aligner.end() {
                    Ok(()) => self.phase = Phase::Ending,
                    Err(e) => self.fail(e),
                },
                Err(e) => self.fail(e),
            }
        }
    }

    fn settle(&mut self) -> Option<Error> {
        if self.phase != Phase::Ended {
            // The command stopped reading: what reading whole would have said first.
            self.phase = Phase::Ended;
            self.out.ready.clear();
            return self.feed.whole(&mut self.tell);
        }
        self.verdict.take()
    }
}

/// The streamed rows that `aligner` makes of the samples `feed` pushes, made when the
/// command reads them; `dropped_told`: the dropped rows were told already.
pub(super) fn pulled<F: Feed>(
    feed: F,
    aligner: Aligner,
    tell: Tell,
    dropped_told: bool,
) -> Streamed {
    let (names, clock) = aligner.heads();
    let made = Arc::new(Made::default());
    let rows: Arc<Mutex<dyn Rows>> = Arc::new(Mutex::new(Maker {
        feed,
        aligner,
        out: Out::new(Arc::clone(&made), names.len()),
        tell,
        clock: clock.clone(),
        dropped_told,
        phase: Phase::Feeding,
        verdict: None,
    }));
    Streamed {
        table: Table::streamed(names, Box::new(Pulled(Arc::clone(&rows)))),
        clock,
        rows: RowClock { made, rows },
    }
}

/// The feed of series read whole: every sample is in the aligner already.
struct Whole;

impl Feed for Whole {
    fn feed(&mut self, _: &mut Aligner) -> Result<bool> {
        Ok(false)
    }

    fn whole(&mut self, _: &mut Tell) -> Option<Error> {
        // Read, checked and told before the first row.
        None
    }
}

/// `series` read whole, aligned as the command reads the rows: the errors of
/// [`align`](crate::log::align()) come here, before any row, and the dropped rows are told
/// now.
pub fn stream(mut series: Vec<Series>, options: &AlignOptions, mut tell: Tell) -> Result<Streamed> {
    align::prepare(&mut series, options)?;
    let clock = align::clock_of(&series, &options.clock)?;
    let (_, _, dropped) = align::covered(&series, clock)?;
    tell(Told::Dropped {
        clock: &series[clock].signal,
        dropped: &dropped,
    });
    let aligner = Aligner::new(series, options, true)?;
    Ok(pulled(Whole, aligner, tell, true))
}
