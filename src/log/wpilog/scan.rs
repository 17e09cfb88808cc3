//! The first pass over a data log ([`Scan::of`]): every record's header, the control and
//! schema records read. A large log is walked on two threads: this one from the first
//! record, a second one from the middle on (its results kept only when this thread's walk
//! lands on the very record the second one started from, so that they are the records this
//! thread would have read; else this thread walks on alone).
//!
//! A record's meaning depends on the Start records before it (which entry its id names), which
//! the second thread does not know: it sums each id's records between two control records
//! (count, earliest, latest, order), and keeps where each control record is ([`Tail`]). This
//! thread then replays that walk in file order: a control record read again where it lies, a
//! run of records merged by id, or read again record by record when it holds the records of
//! a schema entry (whose text is wanted) or of an id not started (an error, at its record).
//!
//! This thread's own walk sums too (a record costs a slot of a vector instead of its entry's
//! lookup), merging the sums at each control record, which it reads at once: it knows the
//! entries, so a record of a schema entry or of an id not started is read on the spot.
//! Sums are kept for ids below [`DENSE`]: a record of a larger id is read on the spot here,
//! and ends the second thread's walk (this thread walks on from it), so that the sums' memory
//! stays bounded whatever the ids, as it does for the second thread's parts ([`KEPT`]).

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

use super::records::{Control, Cut, Ids, Record, Records, control, records_start};
use super::schema::Schemas;
use super::{SCHEMA_PREFIX, Scan, Started};
use crate::error::{WpilogError, WpilogProblem};

/// Logs shorter than this are walked on one thread.
const SPLIT: usize = 1 << 22;

/// Records the second thread walks from a candidate first record before it trusts it.
const TRUST: usize = 32;

/// How far past the middle the second thread looks for its first record.
const SEARCH: usize = 1 << 20;

impl Scan {
    /// The first pass over the log in `bytes`.
    pub(super) fn of(bytes: &[u8]) -> Result<Scan, WpilogError> {
        let first = records_start(bytes)?;
        let two = std::thread::available_parallelism().is_ok_and(|n| n.get() >= 2);
        let middle =
            (two && bytes.len() - first >= SPLIT).then(|| first + (bytes.len() - first) / 2);
        Scan::split_at(bytes, first, middle).map(|(scan, _)| scan)
    }

    /// [`Scan::of`], the walk from `middle` on given to a second thread when there is one;
    /// and whether that thread's walk was kept.
    fn split_at(
        bytes: &[u8],
        first: usize,
        middle: Option<usize>,
    ) -> Result<(Scan, bool), WpilogError> {
        let mut scanner = Scanner::new(first);
        let Some(middle) = middle else {
            scanner.walk(bytes, first, usize::MAX)?;
            return Ok((scanner.scan, false));
        };
        Scanner::split(scanner, bytes, middle)
    }
}

impl Scanner {
    /// [`Scan::split_at`] from `middle`, on two threads.
    fn split(
        mut scanner: Scanner,
        bytes: &[u8],
        middle: usize,
    ) -> Result<(Scan, bool), WpilogError> {
        let first = scanner.scan.first;
        let stop = AtomicBool::new(false);
        std::thread::scope(|scope| {
            let (tx, rx) = mpsc::channel();
            let stop = &stop;
            let second = std::thread::Builder::new().spawn_scoped(scope, move || {
                let from = sync(bytes, middle);
                let _ = tx.send(from);
                from.map(|from| (Tail::walk(bytes, from, usize::MAX, stop), from))
            });
            let merged = scanner.lead(bytes, (first, middle), &rx, stop);
            if !merged? {
                return Ok((scanner.scan, false));
            }
            let tail = match second.map(std::thread::ScopedJoinHandle::join) {
                Ok(Ok(Some((tail, _)))) => tail,
                Ok(Err(panic)) => std::panic::resume_unwind(panic),
                _ => unreachable!("the first record came from the second thread"),
            };
            // Where it gave up, if it did: walk on alone from there.
            let gave_up = tail.end;
            scanner.replay(bytes, tail)?;
            if let Some(at) = gave_up {
                scanner.walk(bytes, at, usize::MAX)?;
            }
            Ok((scanner.scan, gave_up.is_none()))
        })
    }
}

/// The first pass's state: the scan so far, which entry each id names, the live names.
struct Scanner {
    scan: Scan,
    ids: Ids,
    /// How many entries of each name are started and not finished.
    live: HashMap<String, u32>,
    /// By id below [`DENSE`]: whether it names a started entry whose records are only
    /// counted (not a schema entry's), so that its records can be summed.
    summed: Vec<bool>,
}

impl Scanner {
    fn new(first: usize) -> Scanner {
        Scanner {
            scan: Scan {
                first,
                starts: Vec::new(),
                schemas: Schemas::default(),
                cut: None,
            },
            ids: Ids::default(),
            live: HashMap::new(),
            summed: Vec::new(),
        }
    }

    /// Whether the records of `id` are summed: it names a started entry whose records are
    /// only counted (not a schema entry's), below [`DENSE`].
    #[inline]
    fn is_summed(&self, id: u32) -> bool {
        self.summed.get(id as usize).is_some_and(|&s| s)
    }

    /// Whether `id` names a started entry whose records are only counted, below [`DENSE`]
    /// (never id 0, whose records are control records even if a Start names it).
    fn set_summed(&mut self, id: u32, summed: bool) {
        if id != 0 && id < DENSE {
            let i = id as usize;
            if self.summed.len() <= i {
                self.summed.resize(i + 1, false);
            }
            self.summed[i] = summed;
        }
    }

    /// This thread's walk beside the second one's, which starts at the record it sends on
    /// `from` (None: it found none) and stops at `stop`: to the middle of `span`, then to that
    /// record. True when this walk reaches it (the second walk's records are then this
    /// walk's); else this thread walks on alone to the end (or the error).
    fn lead(
        &mut self,
        bytes: &[u8],
        (first, middle): (usize, usize),
        from: &mpsc::Receiver<Option<usize>>,
        stop: &AtomicBool,
    ) -> Result<bool, WpilogError> {
        let merged = (|| {
            let Some(mut at) = self.walk(bytes, first, middle)? else {
                return Ok(false);
            };
            let from = from.recv().ok().flatten();
            if let Some(from) = from
                && at < from
            {
                match self.walk(bytes, at, from)? {
                    Some(to) => at = to,
                    None => return Ok(false),
                }
            }
            if from == Some(at) {
                return Ok(true);
            }
            // Its walk is not this one's: walk on alone.
            stop.store(true, Ordering::Relaxed);
            self.walk(bytes, at, usize::MAX)?;
            Ok(false)
        })();
        if !matches!(merged, Ok(true)) {
            stop.store(true, Ordering::Relaxed);
        }
        merged
    }

    /// Walks the records from `from`, stopping before the first that starts at or after
    /// `until`: the offset it stopped at, None when the records ended (or were cut). The
    /// records of entries only counted are summed, and the sums merged at each control
    /// record and at the end; any other record is read on the spot ([`Scanner::record`]).
    fn walk(
        &mut self,
        bytes: &[u8],
        from: usize,
        until: usize,
    ) -> Result<Option<usize>, WpilogError> {
        let mut run = Sums::new(from);
        let mut records = Records::new(bytes, from);
        let end = loop {
            if records.pos() >= until {
                break Some(records.pos());
            }
            match records.next_record() {
                Ok(Some(r)) => {
                    if self.is_summed(r.id) && run.add(r.id, r.micros) {
                        continue;
                    }
                    if r.id == 0 {
                        // The ids' entries may change: the sums so far are of the ones before.
                        self.merge(run.drain());
                    }
                    self.record(r)?;
                }
                Ok(None) => break None,
                Err(cut) => {
                    self.scan.cut = Some(cut);
                    break None;
                }
            }
        };
        self.merge(run.drain());
        Ok(end)
    }

    /// Merges the sums of records of summed ids ([`Scanner::is_summed`], each naming its
    /// entry now) into their entries.
    fn merge(&mut self, sums: impl IntoIterator<Item = (u32, Sum)>) {
        for (id, sum) in sums {
            let k = self.ids.get(id).expect("a summed id names an entry");
            self.scan.starts[k as usize].merge(&sum);
        }
    }

    /// [`Scanner::walk`] record by record, every record's entry looked up: what the tests
    /// check the summed walks against.
    #[cfg(test)]
    fn walk_each(&mut self, bytes: &[u8], from: usize) -> Result<(), WpilogError> {
        let mut records = Records::new(bytes, from);
        loop {
            match records.next_record() {
                Ok(Some(r)) => self.record(r)?,
                Ok(None) => return Ok(()),
                Err(cut) => {
                    self.scan.cut = Some(cut);
                    return Ok(());
                }
            }
        }
    }

    /// One record.
    #[inline]
    fn record(&mut self, r: Record<'_>) -> Result<(), WpilogError> {
        let at = |problem| WpilogError::at(r.offset as u64, problem);
        if r.id == 0 {
            return self.control(r);
        }
        let Some(k) = self.ids.get(r.id) else {
            return Err(at(WpilogProblem::NotStarted { id: r.id }));
        };
        let started = &mut self.scan.starts[k as usize];
        started.count += 1;
        match &mut started.span {
            Some((earliest, latest)) => {
                started.ordered &= r.micros >= *latest;
                *earliest = (*earliest).min(r.micros);
                *latest = (*latest).max(r.micros);
            }
            None => started.span = Some((r.micros, r.micros)),
        }
        if let Some(name) = &started.schema_of {
            let text = std::str::from_utf8(r.payload).map_err(|_| {
                at(WpilogProblem::BadSchema {
                    name: name.clone(),
                    why: "its text is not UTF-8".into(),
                })
                .in_entry(&started.name)
            })?;
            self.scan.schemas.add(name, text.to_owned());
        }
        Ok(())
    }

    /// A control record.
    fn control(&mut self, r: Record<'_>) -> Result<(), WpilogError> {
        let at = |problem| WpilogError::at(r.offset as u64, problem);
        match control(r.payload).map_err(at)? {
            Control::Start { id, name, kind } => {
                // An id started again without a finish ends its first entry.
                if let Some(k) = self.ids.get(id) {
                    self.live
                        .entry(self.scan.starts[k as usize].name.clone())
                        .and_modify(|n| *n -= 1);
                }
                let twin = self.live.get(name).is_some_and(|&n| n > 0);
                *self.live.entry(name.to_owned()).or_default() += 1;
                self.ids.start(id, self.scan.starts.len() as u32);
                self.set_summed(id, !name.starts_with(SCHEMA_PREFIX));
                self.scan.starts.push(Started {
                    name: name.to_owned(),
                    kind: kind.to_owned(),
                    count: 0,
                    span: None,
                    offset: r.offset,
                    schema_of: name.strip_prefix(SCHEMA_PREFIX).map(str::to_owned),
                    twin,
                    ordered: true,
                });
            }
            Control::Finish { id } => {
                if let Some(k) = self.ids.get(id) {
                    self.live
                        .entry(self.scan.starts[k as usize].name.clone())
                        .and_modify(|n| *n -= 1);
                }
                if !self.ids.finish(id) {
                    return Err(at(WpilogProblem::BadControl {
                        why: format!("it finishes entry id {id}, which is not started"),
                    }));
                }
                self.set_summed(id, false);
            }
            Control::Metadata => {}
        }
        Ok(())
    }

    /// A summed walk ([`Tail::walk`]) that starts where this thread's stopped, replayed in
    /// file order.
    fn replay(&mut self, bytes: &[u8], tail: Tail) -> Result<(), WpilogError> {
        for part in tail.parts {
            match part {
                Part::Control(offset) => {
                    if let Ok(Some(r)) = Records::new(bytes, offset).next_record() {
                        self.control(r)?;
                    }
                }
                Part::Run(run) => {
                    if run.ids.iter().all(|&(id, _)| self.is_summed(id)) {
                        self.merge(run.ids);
                    } else {
                        self.walk(bytes, run.start, run.end)?;
                    }
                }
            }
        }
        self.scan.cut = tail.cut;
        Ok(())
    }
}

impl Started {
    /// The records of `sum`, which come after those counted so far.
    fn merge(&mut self, sum: &Sum) {
        self.count += sum.count;
        match &mut self.span {
            Some((earliest, latest)) => {
                // The run's records are in order from its first on, and that is not before
                // the latest so far: so is every one of them.
                self.ordered &= sum.ordered && sum.first >= *latest;
                *earliest = (*earliest).min(sum.earliest);
                *latest = (*latest).max(sum.latest);
            }
            None => {
                self.ordered &= sum.ordered;
                self.span = Some((sum.earliest, sum.latest));
            }
        }
    }
}

/// Candidates tried after the first one trusted, for a walk that ends sooner.
const CLOSER: usize = 1 << 12;

/// The first record at or after `middle` that the second thread trusts: the record after
/// [`TRUST`] records that follow one another without reaching the end from an offset in
/// [`SEARCH`] bytes from `middle` (a guess, which only speeds the walk up when right: see
/// [`Scan::split_at`]); None when there is none.
///
/// The first such offset can lie inside a payload, its "record" a size that skips far ahead
/// before the walk falls in step with the true records (13 MB in a log of 5 M doubles): of
/// the offsets after it, up to [`CLOSER`] of them and before its walk's end, the one whose
/// walk ends first is taken. The walk from the record boundary nearest `middle` ends
/// [`TRUST`] records after it; a skip ends later, and leaves this thread its bytes to walk.
fn sync(bytes: &[u8], middle: usize) -> Option<usize> {
    let trusted = |from: usize| {
        let mut records = Records::new(bytes, from);
        for _ in 0..TRUST {
            match records.next_record() {
                // The header's top bit is spare, 0 in every writer.
                Ok(Some(r)) if bytes[r.offset] < 0x80 => {}
                _ => return None,
            }
        }
        Some(records.pos())
    };
    let end = bytes.len().min(middle.saturating_add(SEARCH));
    let (from, to) = (middle..end).find_map(|from| Some((from, trusted(from)?)))?;
    let closer = (from + CLOSER).min(to).min(end);
    Some((from + 1..closer).filter_map(trusted).fold(to, usize::min))
}

/// The second thread's walk: its records summed by id between control records.
#[derive(Debug, Default)]
struct Tail {
    parts: Vec<Part>,
    cut: Option<Cut>,
    /// Where it stopped before the records ended (a bound, the stop flag, or more than
    /// [`PARTS`] parts): the offset of the record it did not read. None: they ended (or were
    /// cut).
    end: Option<usize>,
}

/// A part of the second thread's walk.
#[derive(Debug)]
enum Part {
    /// A control record, at this offset.
    Control(usize),
    /// Records between two control records.
    Run(Run),
}

/// Records between two control records, summed by id.
#[derive(Debug)]
struct Run {
    /// The offsets of its first record and of the record after its last.
    start: usize,
    end: usize,
    /// Each id's records, in the order the ids first appear.
    ids: Vec<(u32, Sum)>,
}

/// One id's records in a run.
#[derive(Debug, Clone, Copy)]
struct Sum {
    count: u64,
    /// The first one's timestamp, µs.
    first: u64,
    earliest: u64,
    latest: u64,
    /// Each is at or after every one before it.
    ordered: bool,
}

/// Ids summed (in a vector, by id): WPILib numbers entries from 1, one more for each; a
/// larger id is read record by record.
const DENSE: u32 = 1 << 12;

/// Parts (control records, and the runs between them) a summed walk keeps at most: past
/// them it gives up, and this thread walks on alone from there. Their memory grows with the
/// control records' count, and a run of a few records saves the replay nothing.
const PARTS: usize = 1 << 14;

/// Sums (one per id and run) the second thread keeps at most, for the same reason: runs of
/// many ids between control records held by thousands.
const KEPT: usize = 1 << 20;

impl Tail {
    /// Walks the records from `from`, stopping before the first that starts at or after
    /// `until`, at `stop`, at a record of an id not below [`DENSE`], or past [`PARTS`]
    /// parts or [`KEPT`] sums.
    fn walk(bytes: &[u8], from: usize, until: usize, stop: &AtomicBool) -> Tail {
        let mut tail = Tail::default();
        let mut run = Sums::new(from);
        let mut records = Records::new(bytes, from);
        let mut kept = 0;
        for k in 0usize.. {
            let at = records.pos();
            if at >= until || (k % 4096 == 0 && stop.load(Ordering::Relaxed)) {
                tail.end = Some(at);
                break;
            }
            let r = match records.next_record() {
                Ok(Some(r)) => r,
                Ok(None) => break,
                Err(cut) => {
                    tail.cut = Some(cut);
                    break;
                }
            };
            if r.id == 0 {
                if let Some(part) = run.take(at, records.pos()) {
                    kept += part.sums();
                    tail.parts.push(part);
                }
                tail.parts.push(Part::Control(r.offset));
                if tail.parts.len() > PARTS || kept > KEPT {
                    tail.end = Some(records.pos());
                    return tail;
                }
            } else if !run.add(r.id, r.micros) {
                // This thread reads it, and walks on from it.
                tail.parts.extend(run.take(at, at));
                tail.end = Some(at);
                return tail;
            }
        }
        tail.parts.extend(run.take(records.pos(), records.pos()));
        tail
    }
}

impl Part {
    /// The sums it holds.
    fn sums(&self) -> usize {
        match self {
            Part::Control(_) => 0,
            Part::Run(run) => run.ids.len(),
        }
    }
}

/// The sums of a run being walked.
struct Sums {
    start: usize,
    /// By id below [`DENSE`] (a count of 0: none yet).
    dense: Vec<Sum>,
    /// The ids in the order they first appear.
    order: Vec<u32>,
}

impl Sums {
    fn new(start: usize) -> Sums {
        Sums {
            start,
            dense: Vec::new(),
            order: Vec::new(),
        }
    }

    /// Adds a record of `id` at `micros`; false (nothing added) for an id not below
    /// [`DENSE`].
    #[inline]
    fn add(&mut self, id: u32, micros: u64) -> bool {
        if id >= DENSE {
            return false;
        }
        let i = id as usize;
        if self.dense.len() <= i {
            self.dense.resize(i + 1, Sum::none());
        }
        let sum = &mut self.dense[i];
        if sum.count == 0 {
            self.order.push(id);
            *sum = Sum {
                count: 1,
                first: micros,
                earliest: micros,
                latest: micros,
                ordered: true,
            };
            return true;
        }
        sum.count += 1;
        sum.ordered &= micros >= sum.latest;
        sum.earliest = sum.earliest.min(micros);
        sum.latest = sum.latest.max(micros);
        true
    }

    /// The run, ending before the record at `end`; None when it has no record. The sums are
    /// then those of a new run from `next` (the vector kept: its slots of this run's ids
    /// emptied, not the whole).
    fn take(&mut self, end: usize, next: usize) -> Option<Part> {
        let start = std::mem::replace(&mut self.start, next);
        if self.order.is_empty() {
            return None;
        }
        let ids = self.drain().collect();
        Some(Part::Run(Run { start, end, ids }))
    }

    /// The sums so far, each id's with it in the order the ids first appeared; their slots
    /// emptied as they are taken.
    fn drain(&mut self) -> impl Iterator<Item = (u32, Sum)> + '_ {
        let dense = &mut self.dense;
        self.order
            .drain(..)
            .map(|id| (id, std::mem::replace(&mut dense[id as usize], Sum::none())))
    }
}

impl Sum {
    fn none() -> Sum {
        Sum {
            count: 0,
            first: 0,
            earliest: 0,
            latest: 0,
            ordered: true,
        }
    }
}

/// The tests' data log writer (the integration tests' own).
#[cfg(test)]
#[path = "../../../tests/common/datalog.rs"]
mod datalog;

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    use datalog::Log;

    /// The scan, or its error, as text; and whether the second thread's walk was kept.
    fn said(scan: Result<(Scan, bool), WpilogError>) -> (String, bool) {
        match scan {
            Ok((scan, kept)) => (format!("{scan:?}"), kept),
            Err(e) => (format!("error: {e}"), false),
        }
    }

    /// What one thread's walk and the split walk find, and whether the second thread's walk
    /// was kept; one thread's walk checked against the walk record by record.
    fn both(bytes: &[u8], middle: usize) -> (String, String, bool) {
        let first = records_start(bytes).expect("a header");
        let middle = first + middle % (bytes.len() - first).max(1);
        let (one, _) = said(Scan::split_at(bytes, first, None));
        assert_eq!(one, each(bytes), "summed and record by record");
        let (split, kept) = said(Scan::split_at(bytes, first, Some(middle)));
        (one, split, kept)
    }

    /// What the walk record by record finds (or its error), as text.
    fn each(bytes: &[u8]) -> String {
        let first = records_start(bytes).expect("a header");
        let mut scanner = Scanner::new(first);
        said(
            scanner
                .walk_each(bytes, first)
                .map(|()| (scanner.scan, false)),
        )
        .0
    }

    /// A log of many records: entries started and finished on the way (ids 4 to 6, two
    /// names), a schema entry whose records come anywhere, entries of large ids; times in
    /// order or not; and now and then a record of an id not started.
    fn log_of(events: &[(u8, u32, u64)]) -> Vec<u8> {
        let mut log = Log::new();
        log.start(1, "/a", "double").start(2, "/b", "int64");
        log.start(3, "/.schema/struct:P", "structschema");
        // Large ids: one past the sums' dense vector, and one far beyond it.
        log.start(70_000, "/big", "double")
            .start(DENSE, "/edge", "double");
        let mut live = [false; 3];
        for &(kind, id, micros) in events {
            let k = (id % 3) as usize;
            match kind {
                0 => {
                    log.double(1 + id % 2, micros, micros as f64);
                }
                1 => {
                    log.record(3, micros, b"double x");
                }
                2 => {
                    log.start(4 + k as u32, &format!("/e{}", id % 2), "double");
                    live[k] = true;
                }
                3 if live[k] => {
                    log.finish(4 + k as u32);
                    live[k] = false;
                }
                4 if live[k] => {
                    log.double(4 + k as u32, micros, 1.0);
                }
                5 => {
                    log.double(if id % 2 == 0 { 70_000 } else { DENSE }, micros, 1.0);
                }
                6 => {
                    log.double(9, micros, 1.0);
                }
                _ => {
                    log.double(2, micros, 2.0);
                }
            }
        }
        log.bytes()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// The split walk finds what one thread's walk finds, wherever the middle falls
        /// (inside a record, a header or a payload), with entries started, finished and
        /// started again, ids not started, schema records, large ids, and a cut.
        #[test]
        fn the_split_walk_is_the_walk(
            events in proptest::collection::vec(
                (prop_oneof![300 => Just(0u8), 3 => Just(1), 10 => Just(2), 5 => Just(3),
                    30 => Just(4), 10 => Just(5), 1 => Just(6)],
                 0u32..6,
                 0u64..100_000),
                0..400),
            middle in any::<usize>(),
            cut in prop_oneof![4 => Just(0usize), 1 => 1usize..20],
        ) {
            let mut bytes = log_of(&events);
            bytes.truncate(bytes.len() - cut.min(bytes.len() - 20));
            let (one, split, _) = both(&bytes, middle);
            prop_assert_eq!(one, split);
        }
    }

    /// In a log of many records in order, the second thread's walk is kept (and the scan is
    /// the one-thread scan), from the middle and from an offset inside a payload.
    #[test]
    fn a_long_log_is_walked_in_two() {
        let events: Vec<(u8, u32, u64)> = (0..20_000u64).map(|k| (0, k as u32, 10 * k)).collect();
        let bytes = log_of(&events);
        let first = records_start(&bytes).unwrap();
        // What the walks must find: /a and /b 10 000 records each, in order, every 20 µs from
        // 0 and from 10 µs.
        let (scan, _) = Scan::split_at(&bytes, first, Some(bytes.len() / 2)).unwrap();
        let found: Vec<_> = scan.starts[..2]
            .iter()
            .map(|s| (s.name.as_str(), s.count, s.span, s.ordered))
            .collect();
        assert_eq!(
            found,
            [
                ("/a", 10_000, Some((0, 199_980)), true),
                ("/b", 10_000, Some((10, 199_990)), true)
            ]
        );
        let mut records = Records::new(&bytes, first);
        let mut offsets = vec![];
        while let Ok(Some(r)) = records.next_record() {
            offsets.push(r.offset);
        }
        for middle in [bytes.len() / 2, bytes.len() / 2 + 3, bytes.len() - 1000] {
            let from = sync(&bytes, middle).expect("a first record");
            // A record of the walk from the first: the second thread's walk is kept.
            assert!(offsets.binary_search(&from).is_ok());
            let tail = Tail::walk(&bytes, from, usize::MAX, &AtomicBool::new(false));
            assert_eq!(tail.end, None, "kept");
            assert!(matches!(&tail.parts[..], [Part::Run(run)] if run.start == from));
            let (one, split, kept) = both(&bytes, middle - first);
            assert_eq!(one, split);
            assert!(kept, "the second thread's walk is kept from {middle}");
        }
    }

    /// A payload that reads as a record whose size skips far ahead onto a true record (from
    /// where the walk goes on in step): the second thread starts from the true records after
    /// it, not past the skip.
    #[test]
    fn a_skip_ahead_is_not_where_the_second_thread_starts() {
        // 2000 doubles, a record whose payload is a header (id 1, a 4-byte size, 1-byte
        // time), 2000 doubles; the size lands on the 1000th of those.
        let log_with = |size: u32| {
            let mut log = Log::new();
            log.start(1, "/a", "double").start(2, "/raw", "raw");
            for k in 0..2000u64 {
                log.double(1, 1000 + k, 1.0);
            }
            let mut fake = vec![0x0c, 1];
            fake.extend(size.to_le_bytes());
            fake.push(0);
            let at = log.0.len();
            log.record(2, 5000, &fake);
            for k in 0..2000u64 {
                log.double(1, 5000 + k, 1.0);
            }
            (log.bytes(), at)
        };
        let offsets = |bytes: &[u8]| {
            let mut records = Records::new(bytes, records_start(bytes).unwrap());
            let mut offsets = vec![];
            while let Ok(Some(r)) = records.next_record() {
                offsets.push(r.offset);
            }
            offsets
        };
        let (bytes, raw) = log_with(0);
        let all = offsets(&bytes);
        let after = all.iter().position(|&o| o == raw).unwrap() + 1;
        // The fake header is the raw record's 7-byte payload, its last bytes.
        let fake = all[after] - 7;
        assert!(fake > raw);
        let size = all[after + 1000] - fake - 7;
        let (bytes, _) = log_with(size as u32);
        assert_eq!(offsets(&bytes), all);
        // The walk from the fake header is trusted, and ends TRUST - 1 records past the skip.
        let mut skip = Records::new(&bytes, fake);
        for _ in 0..TRUST {
            assert!(matches!(skip.next_record(), Ok(Some(_))));
        }
        assert_eq!(skip.pos(), all[after + 1000 + TRUST - 1]);
        // The second thread starts TRUST records after the raw one.
        assert_eq!(sync(&bytes, fake), Some(all[after + TRUST]));
        let first = records_start(&bytes).unwrap();
        let (one, _) = said(Scan::split_at(&bytes, first, None));
        assert_eq!((one, true), said(Scan::split_at(&bytes, first, Some(fake))));
    }

    /// Which ids this thread's walk sums (the fast path, which gives the same scan as reading
    /// each record, so only this says it is taken): started entries that are not schema
    /// entries, below DENSE, until finished.
    #[test]
    fn the_ids_summed_are_the_counted_entries_started() {
        let mut log = Log::new();
        log.start(1, "/a", "double")
            .start(3, "/.schema/struct:P", "structschema");
        log.start(DENSE - 1, "/last", "double")
            .start(DENSE, "/past", "double");
        log.start(5, "/b", "double").finish(5);
        // A Start of id 0 (a damaged log): its records stay control records.
        log.start(0, "/zero", "double").metadata(1);
        let bytes = log.bytes();
        let first = records_start(&bytes).unwrap();
        let mut scanner = Scanner::new(first);
        scanner.walk(&bytes, first, usize::MAX).unwrap();
        let summed: Vec<usize> = (0..scanner.summed.len())
            .filter(|&i| scanner.summed[i])
            .collect();
        assert_eq!(summed, [1, DENSE as usize - 1]);
        assert_eq!(scanner.summed.len(), DENSE as usize);
        assert_eq!(said(Ok((scanner.scan, false))).0, each(&bytes));
    }

    /// The second thread's sums stay bounded whatever the ids: it gives up at the first
    /// record of an id not below DENSE (this thread reads it), and past KEPT sums of runs of
    /// many ids; the scan is the one-thread scan either way.
    #[test]
    fn the_second_threads_sums_are_bounded() {
        let mut log = Log::new();
        log.start(1, "/a", "double")
            .start(DENSE + 7, "/far", "double");
        let mut near = 0;
        for k in 0..1000u64 {
            if k == 900 {
                near = log.0.len();
            }
            log.double(1, k, 1.0);
        }
        let far = log.0.len();
        log.double(DENSE + 7, 1000, 2.0).double(1, 1001, 1.0);
        let bytes = log.bytes();
        let tail = Tail::walk(&bytes, near, usize::MAX, &AtomicBool::new(false));
        assert_eq!(tail.end, Some(far));
        let first = records_start(&bytes).unwrap();
        assert_eq!(
            said(Scan::split_at(&bytes, first, Some(near))).0,
            each(&bytes)
        );
        // Runs of 3000 ids each between metadata records: 400 of them hold 1.2 M sums.
        let mut log = Log::new();
        for id in 1..=3000 {
            log.start(id, &format!("/e{id}"), "double");
        }
        let from = log.0.len();
        for k in 0..400u64 {
            for id in 1..=3000 {
                log.double(id, k, 0.0);
            }
            log.metadata(1);
        }
        let bytes = log.bytes();
        let tail = Tail::walk(&bytes, from, usize::MAX, &AtomicBool::new(false));
        let kept: usize = tail.parts.iter().map(Part::sums).sum();
        assert!(
            tail.end.is_some() && kept > KEPT && kept <= KEPT + 3000,
            "{kept}"
        );
        let first = records_start(&bytes).unwrap();
        let (split, kept) = said(Scan::split_at(&bytes, first, Some(from + 1000)));
        assert_eq!((split, kept), (each(&bytes), false));
    }

    /// A log of more control records after its middle than a summed walk keeps: the second
    /// thread gives up (its memory would grow with their count, each run holding a record or
    /// two), and the scan is still the one-thread scan. Runs of a large id reuse one vector.
    #[test]
    fn many_control_records_are_walked_on_one_thread() {
        // 4000 records of an entry, then `pairs` control records each before a record of id
        // 4095.
        let log_of_pairs = |pairs: u64| {
            let mut log = Log::new();
            log.start(1, "/a", "double").start(4095, "/w", "double");
            for k in 0..4000u64 {
                log.double(1, k, 1.0);
            }
            for k in 0..pairs {
                log.metadata(1).double(4095, 4000 + k, 2.0);
            }
            log.bytes()
        };
        let tail = |bytes: &[u8]| {
            let from = sync(bytes, bytes.len() / 2).expect("a first record");
            Tail::walk(bytes, from, usize::MAX, &AtomicBool::new(false))
        };
        let many = log_of_pairs(4 * PARTS as u64);
        let gave_up = tail(&many);
        assert!(gave_up.end.is_some() && gave_up.parts.len() == PARTS + 1);
        // Fewer: kept, one part per control record and per run between them.
        let few = log_of_pairs(3000);
        assert!(tail(&few).end.is_none() && tail(&few).parts.len() > 1000);
        for (bytes, kept) in [(&many, false), (&few, true)] {
            let first = records_start(bytes).unwrap();
            let (one, _) = said(Scan::split_at(bytes, first, None));
            assert_eq!(
                (one, kept),
                said(Scan::split_at(bytes, first, Some(bytes.len() / 2)))
            );
        }
    }

    /// More control records before the middle than a summed walk keeps (as the second
    /// thread's would be, from there): this thread's walk, which reads them at once, keeps
    /// nothing of them, and the scan is the one-thread scan, the second thread's walk kept.
    #[test]
    fn many_control_records_before_the_middle() {
        let mut log = Log::new();
        log.start(1, "/a", "double").start(2, "/w", "double");
        let pairs = 2 * PARTS as u64;
        for k in 0..pairs {
            log.metadata(1).double(2, k, 2.0);
        }
        for k in 0..6 * pairs {
            log.double(1, k, 1.0);
        }
        let bytes = log.bytes();
        let first = records_start(&bytes).unwrap();
        let head = Tail::walk(&bytes, first, bytes.len() / 2, &AtomicBool::new(false));
        assert!(
            head.end.is_some_and(|at| at < bytes.len() / 4),
            "{:?}",
            head.end
        );
        let (one, _) = said(Scan::split_at(&bytes, first, None));
        assert_eq!(
            (one, true),
            said(Scan::split_at(&bytes, first, Some(bytes.len() / 2)))
        );
    }
}

/// Review 11's checks of the split first pass: logs of more control records than a summed
/// walk keeps, around the middle, with ids not started, schema records, a record spanning
/// the middle and a cut; the split walk must find what one thread's walk finds, error
/// included, wherever the middle falls.
#[cfg(test)]
mod review11 {
    use super::*;

    use datalog::Log;

    fn said(scan: Result<(Scan, bool), WpilogError>) -> String {
        match scan {
            Ok((scan, _)) => format!("{scan:?}"),
            Err(e) => format!("error: {e}"),
        }
    }

    /// The offsets of every record of `bytes`.
    fn offsets(bytes: &[u8]) -> Vec<usize> {
        let mut records = Records::new(bytes, records_start(bytes).unwrap());
        let mut offsets = vec![];
        while let Ok(Some(r)) = records.next_record() {
            offsets.push(r.offset);
        }
        offsets
    }

    /// One thread's walk and the split walk agree with the middle at each of `middles`.
    fn agree(bytes: &[u8], middles: impl IntoIterator<Item = usize>, what: &str) -> String {
        let first = records_start(bytes).unwrap();
        let one = said(Scan::split_at(bytes, first, None));
        for middle in middles {
            let middle = middle.clamp(first + 1, bytes.len() - 1);
            let split = said(Scan::split_at(bytes, first, Some(middle)));
            assert_eq!(one, split, "{what}, the middle at {middle}");
        }
        one
    }

    /// `pairs` control records each before a record of id 2, then `tail` (a closure that
    /// writes the rest).
    fn log_of_controls(pairs: u64, rest: impl FnOnce(&mut Log)) -> Vec<u8> {
        let mut log = Log::new();
        log.start(1, "/a", "double").start(2, "/w", "double");
        log.start(3, "/.schema/struct:P", "structschema");
        for k in 0..pairs {
            log.metadata(1).double(2, k, 2.0);
        }
        rest(&mut log);
        log.bytes()
    }

    /// The middle around the record at which the head's summed walk gives up (the
    /// PARTS-th part), and a record of an id not started, a schema record and an entry
    /// started after it: every middle from a little before to a little after.
    #[test]
    fn the_heads_give_up_point_anywhere_near_the_middle() {
        let pairs = PARTS as u64 / 2 + 2;
        for bad in [false, true] {
            let bytes = log_of_controls(pairs, |log| {
                log.record(3, 7, b"double x");
                if bad {
                    log.double(9, 5, 1.0);
                }
                log.start(4, "/late", "double");
                for k in 0..3000u64 {
                    log.double(1 + (k % 2) as u32 * 3, 10_000 - k, 1.0);
                }
            });
            let all = offsets(&bytes);
            let give_up = all[PARTS + 6];
            let one = agree(
                &bytes,
                (give_up - 200..give_up + 200).step_by(7),
                &format!("bad {bad}"),
            );
            assert_eq!(one.contains("error: "), bad, "{one:.300}");
        }
    }

    /// A raw record of 2 MB across the middle (the first record at or after the middle lies
    /// far past it; the second thread's first trusted one may lie inside it).
    #[test]
    fn a_record_across_the_middle() {
        let mut payload = vec![0u8; 2 << 20];
        // Inside the payload, what reads as doubles of id 1.
        let mut fake = Log::new();
        for k in 0..5000u64 {
            fake.double(1, k, 1.0);
        }
        payload[1000..1000 + fake.0.len() - 12].copy_from_slice(&fake.0[12..]);
        let mut log = Log::new();
        log.start(1, "/a", "double").start(5, "/raw", "raw");
        for k in 0..10_000u64 {
            log.double(1, k, 1.0);
        }
        let raw = log.0.len();
        log.record(5, 20_000, &payload);
        for k in 0..10_000u64 {
            log.metadata(1).double(1, 30_000 + k, 1.0);
        }
        let bytes = log.bytes();
        let _ = agree(
            &bytes,
            [
                raw - 5,
                raw,
                raw + 3,
                raw + 1000,
                raw + 1001,
                raw + 1_000_000,
            ],
            "a raw record",
        );
    }

    /// A log cut inside a record just after the middle, and just before it, with more
    /// control records before the middle than a summed walk keeps.
    #[test]
    fn a_cut_near_the_middle() {
        let bytes = log_of_controls(PARTS as u64, |log| {
            for k in 0..500u64 {
                log.double(1, k, 1.0);
            }
        });
        for cut in [1, 5, 11, 12] {
            let bytes = &bytes[..bytes.len() - cut];
            let n = bytes.len();
            let one = agree(
                bytes,
                [n - 2, n - 20, n - 40, n - 300],
                &format!("cut {cut}"),
            );
            assert!(one.contains("cut: Some"), "{}", &one[one.len() - 300..]);
        }
    }

    /// A damaged log whose first record is of an id not started, followed by millions of
    /// records of distinct ids (none started): one thread's walk stops at the first record;
    /// the split walk must too, not sum the first half (a slot per id: 1.4 GB and 22 s for
    /// a 63 MB log in a debug build, `omnidrive inspect`) before replaying it to that error.
    /// Timed, with a wide margin: the one-thread walk takes microseconds.
    #[test]
    fn an_id_not_started_at_the_first_record_ends_the_split_walk_at_once() {
        let mut bytes = Log::new().bytes();
        for id in 10..3_000_010u32 {
            // A 4-byte id, no payload, a 1-byte time: 7 bytes.
            bytes.push(0x03);
            bytes.extend(id.to_le_bytes());
            bytes.extend([0, 0]);
        }
        let first = records_start(&bytes).unwrap();
        let one = said(Scan::split_at(&bytes, first, None));
        assert!(one.contains("no Start record started"), "{one}");
        let clock = std::time::Instant::now();
        let split = said(Scan::split_at(&bytes, first, Some(bytes.len() / 2)));
        let took = clock.elapsed();
        assert_eq!(one, split);
        assert!(
            took < std::time::Duration::from_millis(1500),
            "the split walk took {took:?} to find the error at the first record"
        );
    }

    /// A log like a robot's (doubles, booleans, int64, double arrays and strings of varied
    /// sizes, times in µs): from how many of a spread of middles the second thread's walk
    /// is kept, by the first trusted offset (the walk before c4b44dd) and by [`sync`].
    #[test]
    fn kept_from_a_spread_of_middles() {
        for zeros in [false, true] {
            kept_from_middles_of(zeros);
        }
    }

    /// [`kept_from_a_spread_of_middles`] of the log of every kind, or (`zeros`) of doubles
    /// of 0 only (a motor at rest), whose payloads read as records of 4 bytes.
    fn kept_from_middles_of(zeros: bool) {
        let mut log = Log::new();
        log.start(1, "/d", "double").start(2, "/b", "boolean");
        log.start(3, "/i", "int64").start(4, "/arr", "double[]");
        log.start(5, "/s", "string");
        let mut t = 1_000_000u64;
        for k in 0..20_000u64 {
            t += 20_000 + k % 7;
            log.double(1, t, if zeros { 0.0 } else { k as f64 * 0.37 });
            if zeros {
                continue;
            }
            log.record(2, t + 1, &[(k % 2) as u8]);
            log.record(3, t + 2, &(k * 12345).to_le_bytes());
            let arr: Vec<u8> = (0..3)
                .flat_map(|j| ((k + j) as f64).sqrt().to_le_bytes())
                .collect();
            log.record(4, t + 3, &arr);
            log.record(5, t + 4, "state ".repeat((k % 5) as usize).as_bytes());
        }
        let bytes = log.bytes();
        let all = offsets(&bytes);
        let first_trusted = |middle: usize| {
            let end = bytes.len().min(middle + SEARCH);
            (middle..end).find_map(|from| {
                let mut records = Records::new(&bytes, from);
                for _ in 0..TRUST {
                    match records.next_record() {
                        Ok(Some(r)) if bytes[r.offset] < 0x80 => {}
                        _ => return None,
                    }
                }
                Some(records.pos())
            })
        };
        let (mut old, mut new) = (0, 0);
        let middles: Vec<usize> = (1..400).map(|k| bytes.len() / 2 + k * 37).collect();
        for &middle in &middles {
            old +=
                usize::from(first_trusted(middle).is_some_and(|p| all.binary_search(&p).is_ok()));
            new += usize::from(sync(&bytes, middle).is_some_and(|p| all.binary_search(&p).is_ok()));
        }
        assert!(
            new >= old && new == middles.len(),
            "kept: {old} of {} by the first trusted, {new} by sync",
            middles.len()
        );
    }
}
