//! A bag's rows made as its chunks are read ([`Bag::stream`]): see [`crate::log::stream`].

use std::collections::BTreeMap;

use super::cdr::Flat;
use super::records::{self, Unpacker};
use super::{Bag, Plan};
use crate::error::{BagError, BagProblem, Error, Result};
use crate::log::stream::{self, Aligner, Out, RowClock, Streamed, Tell, Told};
use crate::log::{AlignOptions, Series, Stamp, Want, align};

/// Messages read between two looks for rows that are ready.
const LOOK: usize = 64;

impl Bag {
    /// The rows that [`Bag::series`] then [`align`] give, made on a thread of their own while
    /// the command reads the first ones; `tell` hears the rows dropped at the ends once they
    /// are certain, before the rows end. Errors of the wanted topics' types and fields come
    /// here; one in the messages ends the rows, and is the bag's verdict
    /// ([`stream::RowClock::settle`]).
    ///
    /// The chunks are decoded as they lie when every wanted topic's messages are in log-time
    /// order in the file (what a recorder writes; the order is known from the chunk indexes,
    /// before any chunk is read); else the bag is read whole first, and only the alignment
    /// runs beside the command.
    pub fn stream(
        self,
        wants: &[Want],
        stamp: Stamp,
        options: &AlignOptions,
        tell: Tell,
    ) -> Result<Streamed> {
        let plan = self.plan(wants)?;
        if !self.in_log_order(&plan) {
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
        let aligner = Aligner::new(heads, options, false)?;
        let (names, clock) = aligner.heads();
        let job = Job {
            bag: self,
            plan,
            aligner,
            wants: wants.to_vec(),
            stamp,
            options: options.clone(),
            clock: clock.clone(),
            tell,
        };
        Ok(stream::spawn(names, clock, move |out, rows| {
            job.run(out, rows);
        }))
    }

    /// True when the messages of every topic of `plan`, as [`Bag::stream`] reads them (file
    /// by file, chunk by chunk), are in log-time order: one channel per file, its messages in
    /// order, and each file's after the previous one's.
    fn in_log_order(&self, plan: &Plan) -> bool {
        plan.topics.iter().all(|w| {
            let mut last: Option<u64> = None;
            for source in &self.sources {
                let mut channels = source.channels.values().filter(|c| c.topic == w.topic);
                let Some(c) = channels.next() else {
                    continue;
                };
                if channels.next().is_some() || !c.in_order {
                    return false;
                }
                if let Some((first, end)) = c.span {
                    if last.is_some_and(|l| first < l) {
                        return false;
                    }
                    last = Some(end);
                }
            }
            true
        })
    }
}

/// A bag decoded into rows on the rows' thread.
struct Job {
    bag: Bag,
    plan: Plan,
    aligner: Aligner,
    wants: Vec<Want>,
    stamp: Stamp,
    options: AlignOptions,
    /// The clock's signal.
    clock: String,
    tell: Tell,
}

/// Why the messages stopped before the end.
enum Stop {
    /// A problem of the bag (in a message, or in the numbers the rows refuse).
    Bag(Error),
    /// The command stopped reading.
    HungUp,
}

impl Job {
    fn run(mut self, out: &mut Out, rows: &RowClock) {
        let end = match self.messages(out) {
            Ok(()) if out.hung_up() => Err(None),
            Ok(()) => self.aligner.finish(out).map_err(Some),
            Err(Stop::Bag(e)) => Err(Some(e)),
            Err(Stop::HungUp) => Err(None),
        };
        let tell = &mut self.tell;
        match end {
            Ok(dropped) if !out.hung_up() => tell(Told::Dropped {
                clock: &self.clock,
                dropped: &dropped,
            }),
            end => {
                let own = end.err().flatten();
                let (bag, wants, stamp, options) =
                    (&self.bag, &self.wants, self.stamp, &self.options);
                stream::settle_whole(out, rows, own, || {
                    let aligned = align(bag.series(wants, stamp)?, options)?;
                    tell(Told::Dropped {
                        clock: &aligned.clock,
                        dropped: &aligned.dropped,
                    });
                    Ok(())
                });
            }
        }
    }

    /// Reads every wanted message in the file's order, pushing its numbers to the aligner
    /// and handing over the rows that are ready.
    fn messages(&mut self, out: &mut Out) -> std::result::Result<(), Stop> {
        let (topics, aligner) = (&mut self.plan.topics, &mut self.aligner);
        let header: Vec<bool> = topics.iter().map(|w| w.uses_header(self.stamp)).collect();
        // Per topic: the wants it feeds, each with its pick.
        let mut feeds: Vec<Vec<(usize, usize)>> = vec![Vec::new(); topics.len()];
        for (want, &(t, p)) in self.plan.slots.iter().enumerate() {
            feeds[t].push((want, p));
        }
        let mut numbers: Vec<Vec<f64>> = feeds.iter().map(|f| vec![0.0; f.len()]).collect();
        let (mut unpacker, mut flat) = (Unpacker::default(), Flat::default());
        let mut stop: Option<Stop> = None;
        let mut read = 0usize;
        for source in &self.bag.sources {
            let wanted: BTreeMap<u16, usize> = source
                .channels
                .iter()
                .filter_map(|(id, c)| Some((*id, topics.iter().position(|w| w.topic == c.topic)?)))
                .collect();
            for piece in source.pieces(&wanted) {
                let mut each = |t: usize, log: u64, data: &[u8]| {
                    let w = &mut topics[t];
                    w.push(log, data, &mut flat)?;
                    if let Some(time) = w.take(header[t], &mut numbers[t]) {
                        for (&(want, _), &n) in feeds[t].iter().zip(&numbers[t]) {
                            if let Err(e) = aligner.push(want, time, n) {
                                stop = Some(Stop::Bag(e));
                                return Err(stopped());
                            }
                        }
                    }
                    read += 1;
                    // Rows are looked for every so many messages, not at each.
                    if read.is_multiple_of(LOOK) && !aligner.rows(out) {
                        stop = Some(Stop::HungUp);
                        return Err(stopped());
                    }
                    Ok(())
                };
                if let Err(e) = records::messages(&mut unpacker, piece, &wanted, &mut each) {
                    return Err(stop
                        .take()
                        .unwrap_or_else(|| Stop::Bag(source.locate(e).into())));
                }
            }
        }
        Ok(())
    }
}

/// What ends [`records::messages`] early when the reason is ours (kept beside it), not the
/// bag's.
fn stopped() -> BagError {
    BagError::new(BagProblem::Container("stopped".into()))
}
