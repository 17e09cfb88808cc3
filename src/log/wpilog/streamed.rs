//! A data log's rows made as it is decoded ([`stream`]): see [`crate::log::stream`].

use super::resolve::Extract;
use super::{Scan, decode, read_to_cut};
use crate::error::{Error, Result};
use crate::log::stream::{self, Aligner, Out, RowClock, Streamed, Tell, Told};
use crate::log::{AlignOptions, Series, Want, align};

/// Samples decoded between two looks for rows that are ready.
const LOOK: usize = 64;

/// The rows that [`super::read`] then [`align`] give of the log in `bytes`, made on a thread
/// of their own while the command reads the first ones; `tell` hears the log's warnings (a
/// cut, dropped rows) once they are certain, before the rows end. Errors of the log's
/// header and entries come here; one in its records ends the rows, and is the log's verdict
/// ([`stream::RowClock::settle`]).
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
    let (names, clock) = aligner.heads();
    let job = Job {
        scan,
        plans,
        aligner,
        wants: wants.to_vec(),
        options: options.clone(),
        clock: clock.clone(),
        tell,
    };
    Ok(stream::spawn(names, clock, move |out, rows| {
        job.run(&bytes, out, rows)
    }))
}

/// A data log decoded into rows on the rows' thread.
struct Job {
    scan: Scan,
    plans: Vec<Vec<Extract>>,
    aligner: Aligner,
    wants: Vec<Want>,
    options: AlignOptions,
    /// The clock's signal.
    clock: String,
    tell: Tell,
}

impl Job {
    fn run(mut self, bytes: &[u8], out: &mut Out, rows: &RowClock) {
        let (aligner, tell) = (&mut self.aligner, &mut self.tell);
        let mut own: Option<Error> = None;
        let mut pushed = 0usize;
        let decoded = decode(bytes, &self.scan, &self.plans, &mut |want, t, value| {
            if let Err(e) = aligner.push(want, t, value) {
                own = Some(e);
                return false;
            }
            pushed += 1;
            // Rows are looked for every so many samples, not at each.
            !pushed.is_multiple_of(LOOK) || aligner.rows(out)
        });
        let end = match decoded {
            Err(e) => Err(Some(e)),
            Ok(()) => match own.take() {
                Some(e) => Err(Some(e)),
                None if out.hung_up() => Err(None),
                None => aligner.finish(out).map_err(Some),
            },
        };
        match end {
            Ok(dropped) if !out.hung_up() => {
                if let Some(cut) = self.scan.cut {
                    tell(Told::Cut {
                        at: cut.offset as u64,
                    });
                }
                tell(Told::Dropped {
                    clock: &self.clock,
                    dropped: &dropped,
                });
            }
            end => {
                let own = end.err().flatten();
                let (wants, options) = (&self.wants, &self.options);
                stream::settle_whole(out, rows, own, || {
                    let (read, _) = read_to_cut(bytes, wants)?;
                    if let Some(at) = read.truncated_at {
                        tell(Told::Cut { at });
                    }
                    let aligned = align(read.series, options)?;
                    tell(Told::Dropped {
                        clock: &aligned.clock,
                        dropped: &aligned.dropped,
                    });
                    Ok(())
                });
            }
        }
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
