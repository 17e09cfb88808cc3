//! A data log's rows made as it is decoded ([`stream`]): see [`crate::log::stream`].

use super::resolve::Extract;
use super::{Decoding, Scan, read_to_cut};
use crate::error::{Error, Result};
use crate::log::stream::{self, Aligner, Feed, Streamed, Tell, Told};
use crate::log::{AlignOptions, Series, Want, align};

/// Samples decoded at a time, between two looks for rows that are ready.
const PART: usize = 4096;

/// The rows that [`super::read`] then [`align`] give of the log in `bytes`, made as the
/// command reads them; `tell` hears the log's warnings as reading whole tells them: a cut
/// before the first row (the first pass finds it), the dropped rows once they are certain,
/// before the rows end. Errors of the log's header and entries come here; one in
/// its records ends the rows, and is the log's verdict ([`stream::RowClock::settle`]).
///
/// The records are decoded as they lie when those of every wanted entry are in time order
/// (what a logger writes); else the log is read whole first, and only the alignment runs
/// beside the command.
pub fn stream<B>(
    bytes: B,
    wants: &[Want],
    options: &AlignOptions,
    mut tell: Tell,
) -> Result<Streamed>
where
    B: std::ops::Deref<Target = [u8]> + Send + 'static,
{
    let mut scan = Scan::of(&bytes)?;
    let plans = scan.plans(wants)?;
    let heads: Vec<Series> = wants
        .iter()
        .enumerate()
        .map(|(w, want)| Series {
            ours: want.ours.clone(),
            signal: want.signal.clone(),
            radians: plans.iter().flatten().any(|e| e.want == w && e.radians),
            ..Series::default()
        })
        .collect();
    let aligner = match Aligner::new(heads, options, false) {
        Ok(aligner) if scan.in_order(&plans, wants.len()) => aligner,
        // Read whole: its errors in the order reading whole finds them.
        _ => {
            let (read, _) = read_to_cut(&bytes, wants)?;
            if let Some(at) = read.truncated_at {
                tell(Told::Cut { at });
            }
            return stream::stream(read.series, options, tell);
        }
    };
    // Known from the first pass: told before any row, as reading whole tells it (also when
    // the command stops reading early).
    if let Some(cut) = scan.cut {
        tell(Told::Cut {
            at: cut.offset as u64,
        });
    }
    let feed = Records {
        decoding: Decoding::new(&scan),
        bytes,
        scan,
        plans,
        wants: wants.to_vec(),
        options: options.clone(),
    };
    Ok(stream::pulled(feed, aligner, tell, false))
}

/// A data log's records, decoded a part at a time.
struct Records<B> {
    bytes: B,
    scan: Scan,
    plans: Vec<Vec<Extract>>,
    decoding: Decoding,
    wants: Vec<Want>,
    options: AlignOptions,
}

impl<B> Feed for Records<B>
where
    B: std::ops::Deref<Target = [u8]> + Send + 'static,
{
    fn feed(&mut self, aligner: &mut Aligner) -> Result<bool> {
        let mut own: Option<Error> = None;
        let more = self.decoding.run(
            &self.bytes,
            &self.scan,
            &self.plans,
            &mut |want, t, value| match aligner.push(want, t, value) {
                Ok(()) => true,
                Err(e) => {
                    own = Some(e);
                    false
                }
            },
            PART,
        )?;
        match own {
            Some(e) => Err(e),
            None => Ok(more),
        }
    }

    fn whole(&mut self, tell: &mut Tell) -> Option<Error> {
        let mut read = || {
            // The cut was told before the first row.
            let (read, _) = read_to_cut(&self.bytes, &self.wants)?;
            let aligned = align(read.series, &self.options)?;
            tell(Told::Dropped {
                clock: &aligned.clock,
                dropped: &aligned.dropped,
            });
            Ok(())
        };
        read().err()
    }
}

impl Scan {
    /// True when the records of every want (`wants` of them) are in time order in the file:
    /// those of each of its entry's starts, and the starts one after another.
    fn in_order(&self, plans: &[Vec<Extract>], wants: usize) -> bool {
        let mut last: Vec<Option<u64>> = vec![None; wants];
        for (started, plan) in self.starts.iter().zip(plans) {
            if plan.is_empty() {
                continue;
            }
            if !started.ordered {
                return false;
            }
            let Some((first, end)) = started.span else {
                continue;
            };
            for e in plan {
                if last[e.want].is_some_and(|l| first < l) {
                    return false;
                }
                last[e.want] = Some(end);
            }
        }
        true
    }
}
