//! A log's rows made while the command already converts the first ones: the rows of
//! [`align`](crate::log::align()), the same numbers, handed over in batches from a thread of their
//! own as the streamed rows of a [`Table`].
//!
//! A data log whose wanted records are in time order is decoded and aligned at once: a row
//! of the clock is made as soon as every signal has a sample at or after its time (or the
//! log has ended), so the decoding runs beside the command instead of before it. Any other
//! log (records out of order, a bag) is read whole first, as before, and only the alignment
//! runs beside the command.
//!
//! What is told about the log stays what reading it whole tells, in the same order: when
//! anything stops the rows early (a problem in the log, or the command's own error), the
//! log is read whole once more, and its error, if it has one, is the error
//! ([`RowClock::settle`]); its warnings (a cut, dropped rows) are told only when reading it
//! whole would have told them, before the command's error.

use std::sync::atomic::{AtomicI64, Ordering};
use std::sync::{Arc, Mutex, PoisonError, mpsc};

use super::Series;
use super::align::{self, AlignOptions, Dropped};
use crate::error::{Error, Result};
use crate::io::Table;
use crate::io::pipeline::AHEAD;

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
#[derive(Clone, Default)]
pub struct RowClock(Arc<Shared>);

#[derive(Default)]
struct Shared {
    /// `t` of every row handed over.
    times: Mutex<Vec<f64>>,
    /// What `t` counts from, ns.
    origin: AtomicI64,
    /// The log's own error, found when the rows stopped early.
    error: Mutex<Option<Error>>,
    /// The thread making the rows.
    producer: Mutex<Option<std::thread::JoinHandle<()>>>,
}

impl std::fmt::Debug for RowClock {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let rows = lock(&self.0.times).len();
        write!(f, "RowClock({rows} rows)")
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

impl RowClock {
    /// The time `t` (seconds) of row `row` (0-based), if it was handed over.
    pub fn time(&self, row: usize) -> Option<f64> {
        lock(&self.0.times).get(row).copied()
    }

    /// What `t` counts from, ns (as [`super::Aligned::origin`]): known once the first row
    /// is handed over (a bag's clock's first sample may come only then), 0 before.
    pub fn origin(&self) -> i64 {
        self.0.origin.load(Ordering::Relaxed)
    }

    /// Set by the rows' thread before it hands over the first row.
    pub(super) fn set_origin(&self, origin: i64) {
        self.0.origin.store(origin, Ordering::Relaxed);
    }

    /// Waits for the rows' thread to end (a command that stopped reading lets it end), and
    /// gives the log's own error if it has one: what reading the log whole reports before
    /// any row is converted, and so what a command's error gives way to. Once: later calls
    /// give `None`.
    pub fn settle(&self) -> Option<Error> {
        let producer = lock(&self.0.producer).take();
        if let Some(handle) = producer
            && let Err(panic) = handle.join()
        {
            std::panic::resume_unwind(panic);
        }
        lock(&self.0.error).take()
    }
}

/// Where batches go: to a thread reading them a few ahead, or (no thread) all kept.
enum Tx {
    Ahead(mpsc::SyncSender<Result<Vec<f64>>>),
    All(mpsc::Sender<Result<Vec<f64>>>),
}

impl Tx {
    fn send(&self, batch: Result<Vec<f64>>) -> bool {
        match self {
            Tx::Ahead(tx) => tx.send(batch).is_ok(),
            Tx::All(tx) => tx.send(batch).is_ok(),
        }
    }
}

/// The batches on their way to the command.
pub(super) struct Out {
    tx: Tx,
    clock: RowClock,
    batch: Vec<f64>,
    width: usize,
    /// The command stopped reading.
    hung_up: bool,
}

impl Out {
    fn new(tx: Tx, clock: RowClock, width: usize) -> Out {
        Out {
            tx,
            clock,
            batch: Vec::with_capacity(ROWS * width),
            width,
            hung_up: false,
        }
    }

    /// Hands the batch over when it is full, or now with `now`; false once the command has
    /// stopped reading.
    fn flush(&mut self, now: bool) -> bool {
        if self.hung_up {
            return false;
        }
        if self.batch.is_empty() || (!now && self.batch.len() < ROWS * self.width) {
            return true;
        }
        let batch = std::mem::replace(&mut self.batch, Vec::with_capacity(ROWS * self.width));
        lock(&self.clock.0.times).extend(batch.iter().step_by(self.width).copied());
        if !self.tx.send(Ok(batch)) {
            self.hung_up = true;
        }
        !self.hung_up
    }

    /// Ends the rows with `e` (unless the command has stopped reading).
    fn fail(&mut self, e: Error) {
        if !self.hung_up {
            self.tx.send(Err(e));
        }
    }

    /// The command stopped reading.
    pub(super) fn hung_up(&self) -> bool {
        self.hung_up
    }
}

/// Starts `produce` on a thread of its own, handing its rows (`names.len()` numbers each) to
/// the streamed table, a few batches ahead of the command. When no thread can be spawned,
/// `produce` runs here, and every row is made before the first is read.
pub(super) fn spawn<P>(names: Vec<String>, clock: String, produce: P) -> Streamed
where
    P: FnOnce(&mut Out, &RowClock) + Send + 'static,
{
    let rows = RowClock::default();
    let width = names.len();
    let produce = Arc::new(Mutex::new(Some(produce)));
    let (tx, rx) = mpsc::sync_channel(AHEAD);
    let (there, shared) = (Arc::clone(&produce), rows.clone());
    let spawned = std::thread::Builder::new().spawn(move || {
        if let Some(produce) = lock(&there).take() {
            produce(&mut Out::new(Tx::Ahead(tx), shared.clone(), width), &shared);
        }
    });
    let rx = match spawned {
        Ok(handle) => {
            *lock(&rows.0.producer) = Some(handle);
            rx
        }
        Err(_) => {
            let (tx, rx) = mpsc::channel();
            if let Some(produce) = lock(&produce).take() {
                produce(&mut Out::new(Tx::All(tx), rows.clone(), width), &rows);
            }
            rx
        }
    };
    Streamed {
        table: Table::streamed(names, rx),
        clock,
        rows,
    }
}

/// `series` read whole, aligned on a thread of their own: the errors of [`align`](crate::log::align())
/// come here, before any row, and the dropped rows are told now.
pub fn stream(mut series: Vec<Series>, options: &AlignOptions, mut tell: Tell) -> Result<Streamed> {
    align::prepare(&mut series, options)?;
    let clock = align::clock_of(&series, &options.clock)?;
    let (_, _, dropped) = align::covered(&series, clock)?;
    tell(Told::Dropped {
        clock: &series[clock].signal,
        dropped: &dropped,
    });
    let mut aligner = Aligner::new(series, options, true)?;
    let (names, clock) = aligner.heads();
    Ok(spawn(names, clock, move |out, _| {
        if aligner.rows(out) {
            out.flush(true);
        }
    }))
}

/// The rows stopped early: `whole` reads the log whole (telling what it tells), and its
/// error, if it has one, is the log's verdict ([`RowClock::settle`]); `own` is the problem
/// that stopped the rows, if one did, handed to the command as its error.
pub(super) fn settle_whole(
    out: &mut Out,
    rows: &RowClock,
    own: Option<Error>,
    whole: impl FnOnce() -> Result<()>,
) {
    if let Err(e) = whole() {
        *lock(&rows.0.error) = Some(e);
    }
    if let Some(own) = own {
        out.fail(own);
    }
}
