//! A bag's rows made as its chunks are read ([`Bag::stream`]): see [`crate::log::stream`].

use std::collections::BTreeMap;

use super::cdr::Flat;
use super::records::{self, Unpacker};
use super::wanted::Wanted;
use super::{Bag, Plan};
use crate::error::{BagError, BagProblem, Error, Result};
use crate::log::stream::{self, Aligner, Feed, Streamed, Tell, Told};
use crate::log::{AlignOptions, Series, Stamp, Want, align};

impl Bag {
    /// The rows that [`Bag::series`] then [`align`] give, made a chunk at a time as the
    /// command reads them; `tell` hears the rows dropped at the ends once they are certain,
    /// before the rows end. Errors of the wanted topics' types and fields come here; one in the
    /// messages ends the rows, and is the bag's verdict ([`stream::RowClock::settle`]).
    ///
    /// The chunks are decoded as they lie when every wanted topic's messages are in log-time
    /// order in the file (what a recorder writes; known before any chunk is decompressed, from
    /// the message indexes, or from the walk that reads a bag without them), with header
    /// stamps or log times; else the bag is read whole first, and only the alignment runs
    /// as the command reads.
    pub fn stream(
        self,
        wants: &[Want],
        stamp: Stamp,
        options: &AlignOptions,
        tell: Tell,
    ) -> Result<Streamed> {
        let plan = self.plan(wants)?;
        if !plan.topics.iter().all(Wanted::claimed) {
            return stream::stream(self.series(wants, stamp)?, options, tell);
        }
        let heads: Vec<Series> = wants
            .iter()
            .zip(&plan.signals)
            .zip(&plan.slots)
            .map(|((want, signal), &(t, p))| Series {
                ours: want.ours.clone(),
                signal: signal.clone(),
                radians: plan.topics[t].is_yaw(p),
                ..Series::default()
            })
            .collect();
        let Ok(aligner) = Aligner::new(heads, options, false) else {
            // Read whole: its errors (the messages' before the clock's) in the order reading
            // whole finds them.
            return stream::stream(self.series(wants, stamp)?, options, tell);
        };
        let header: Vec<bool> = plan.topics.iter().map(|w| w.uses_header(stamp)).collect();
        // Per topic: the wants it feeds.
        let mut feeds: Vec<Vec<usize>> = vec![Vec::new(); plan.topics.len()];
        for (want, &(t, _)) in plan.slots.iter().enumerate() {
            feeds[t].push(want);
        }
        let numbers = feeds.iter().map(|f| vec![0.0; f.len()]).collect();
        let feed = Chunks {
            bag: self,
            plan,
            header,
            feeds,
            numbers,
            source: 0,
            wanted: BTreeMap::new(),
            pieces: Vec::new(),
            unpacker: Unpacker::default(),
            flat: Flat::default(),
            wants: wants.to_vec(),
            stamp,
            options: options.clone(),
        };
        Ok(stream::pulled(feed, aligner, tell, false))
    }
}

/// A bag's wanted messages, read a chunk at a time.
struct Chunks {
    bag: Bag,
    plan: Plan,
    /// Per topic: timed by its header stamps (else by the log time).
    header: Vec<bool>,
    /// Per topic: the wants it feeds (each with the pick of the same rank in its topic).
    feeds: Vec<Vec<usize>>,
    /// Per topic: a message's picked numbers.
    numbers: Vec<Vec<f64>>,
    /// The next file to open (an index into the bag's), and the topic of each channel of
    /// the file being read.
    source: usize,
    wanted: BTreeMap<u16, usize>,
    /// The pieces of that file still to read, the next last.
    pieces: Vec<std::ops::Range<usize>>,
    unpacker: Unpacker,
    flat: Flat,
    wants: Vec<Want>,
    stamp: Stamp,
    options: AlignOptions,
}

impl Chunks {
    /// The next piece to read, the files opened one after another; None at the end.
    fn next_piece(&mut self) -> Option<std::ops::Range<usize>> {
        loop {
            if let Some(piece) = self.pieces.pop() {
                return Some(piece);
            }
            let source = self.bag.sources.get(self.source)?;
            let topics = &self.plan.topics;
            self.wanted = source
                .channels
                .iter()
                .filter_map(|(id, c)| Some((*id, topics.iter().position(|w| w.topic == c.topic)?)))
                .collect();
            self.pieces = source.piece_ranges(&self.wanted);
            self.pieces.reverse();
            self.source += 1;
        }
    }
}

impl Feed for Chunks {
    /// One piece (a chunk, or a run of records) of the wanted messages.
    fn feed(&mut self, aligner: &mut Aligner) -> Result<bool> {
        let Some(piece) = self.next_piece() else {
            return Ok(false);
        };
        let source = &self.bag.sources[self.source - 1];
        let (topics, flat) = (&mut self.plan.topics, &mut self.flat);
        let (header, feeds, numbers) = (&self.header, &self.feeds, &mut self.numbers);
        let mut own: Option<Error> = None;
        let mut each = |t: usize, log: u64, data: &[u8]| {
            let w = &mut topics[t];
            w.push(log, data, flat)?;
            if let Some(lie) = w.index_lie() {
                return Err(lie);
            }
            if let Some(time) = w.take(header[t], &mut numbers[t]) {
                for (&want, &n) in feeds[t].iter().zip(&numbers[t]) {
                    if let Err(e) = aligner.push(want, time, n) {
                        own = Some(e);
                        return Err(stopped());
                    }
                }
            }
            Ok(())
        };
        let read = records::messages(
            &mut self.unpacker,
            (piece.start, source.piece(piece)),
            &self.wanted,
            &mut each,
        );
        match (own, read) {
            (Some(e), _) => Err(e),
            (None, Err(e)) => Err(source.locate(e).into()),
            (None, Ok(())) => Ok(true),
        }
    }

    fn whole(&mut self, tell: &mut Tell) -> Option<Error> {
        let mut read = || {
            let aligned = align(self.bag.series(&self.wants, self.stamp)?, &self.options)?;
            tell(Told::Dropped {
                clock: &aligned.clock,
                dropped: &aligned.dropped,
            });
            Ok(())
        };
        read().err()
    }
}

/// What ends [`records::messages`] early when the reason is ours (kept beside it), not the
/// bag's.
fn stopped() -> BagError {
    BagError::new(BagProblem::Container("stopped".into()))
}
