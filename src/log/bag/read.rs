//! The wanted topics read from every file of a bag, on two threads. A bag's chunks are
//! independent (each is decompressed and decoded on its own), so the runs of records that
//! hold wanted messages are cut in two halves of about equal bytes; each thread reads its
//! half in file order into its own [`Wanted`]s, and the second half is appended to the
//! first: the same numbers, in the same order, as one thread reading the whole. Each thread
//! holds one chunk decompressed at a time, so memory stays two chunks.
//!
//! An error is the first in file order: the first half's, else the second's, its message
//! index counted from the topic's start.

use std::collections::BTreeMap;

use super::cdr::Flat;
use super::container::Source;
use super::records::{self, Unpacker};
use super::wanted::Wanted;
use crate::error::BagError;

/// Threads at most: the machine's cores, up to two (a bag's reading is not worth more
/// memory than two chunks).
fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().min(2))
}

/// Reads the numbers of `topics` from every file of `sources`.
pub(super) fn read(sources: &[Source], topics: &mut [Wanted]) -> Result<(), BagError> {
    read_in(sources, topics, threads())
}

/// [`read`] in `parts` runs, each on its own thread (the first on this one).
fn read_in(sources: &[Source], topics: &mut [Wanted], parts: usize) -> Result<(), BagError> {
    // Per file: its channels' topics.
    let wanted: Vec<BTreeMap<u16, usize>> = sources
        .iter()
        .map(|source| {
            let mut wanted = BTreeMap::new();
            for (t, w) in topics.iter().enumerate() {
                for (id, _) in source.channels.iter().filter(|(_, c)| c.topic == w.topic) {
                    wanted.insert(*id, t);
                }
            }
            wanted
        })
        .collect();
    let pieces: Vec<(usize, &[u8])> = sources
        .iter()
        .zip(&wanted)
        .enumerate()
        .flat_map(|(s, (source, wanted))| source.pieces(wanted).into_iter().map(move |p| (s, p)))
        .collect();
    let cuts = cut(&pieces, parts);
    let part = |from: usize, to: usize, topics: &mut [Wanted]| {
        read_pieces(sources, &wanted, &pieces[from..to], topics)
    };
    std::thread::scope(|scope| {
        let later: Vec<_> = cuts
            .windows(2)
            .skip(1)
            .map(|w| {
                let mut fresh: Vec<Wanted> = topics.iter().map(Wanted::fresh).collect();
                let (from, to) = (w[0], w[1]);
                scope.spawn(move || part(from, to, &mut fresh).map(|()| fresh))
            })
            .collect();
        part(cuts[0], cuts[1], topics)?;
        for handle in later {
            let read = match handle.join() {
                Ok(read) => read,
                Err(panic) => std::panic::resume_unwind(panic),
            };
            match read {
                Ok(more) => {
                    for (w, more) in topics.iter_mut().zip(more) {
                        w.append(more);
                    }
                }
                Err(e) => {
                    let e = topics.iter().fold(e, |e, w| w.later(e));
                    return Err(e);
                }
            }
        }
        Ok(())
    })
}

/// Where `pieces` are cut into `parts` runs of about equal bytes: `parts + 1` indices from 0
/// to the end, fewer when there are fewer pieces.
fn cut(pieces: &[(usize, &[u8])], parts: usize) -> Vec<usize> {
    let total: usize = pieces.iter().map(|(_, p)| p.len()).sum();
    let mut cuts = vec![0];
    let mut bytes = 0;
    for (k, (_, piece)) in pieces.iter().enumerate() {
        bytes += piece.len();
        // Past the next share of the bytes, and not the last piece (the end closes the cuts).
        let share = total / parts.max(1) * cuts.len();
        if bytes >= share && k + 1 < pieces.len() && cuts.len() < parts {
            cuts.push(k + 1);
        }
    }
    cuts.push(pieces.len());
    cuts
}

/// Reads `pieces` (each a file's index and a run of its records) in order into `topics`.
fn read_pieces(
    sources: &[Source],
    wanted: &[BTreeMap<u16, usize>],
    pieces: &[(usize, &[u8])],
    topics: &mut [Wanted],
) -> Result<(), BagError> {
    let mut unpacker = Unpacker::default();
    let mut flat = Flat::default();
    for &(s, piece) in pieces {
        let piece = sources[s].placed(piece);
        records::messages(&mut unpacker, piece, &wanted[s], |t, log, data| {
            topics[t].push(log, data, &mut flat)
        })
        .map_err(|e| sources[s].locate(e))?;
    }
    Ok(())
}
