//! Work on a second thread, or here when no thread can be spawned: the one place that spawns
//! one. [`pipeline`] streams batches from a producer (parsing a file) to this thread (convert,
//! odometry); [`join`] runs two independent computations side by side.

use std::sync::mpsc;

use crate::error::Result;

/// Batches the producer may be ahead: memory stays bounded by that many batches.
pub const AHEAD: usize = 4;

/// Runs `produce` on a second thread; every batch it hands to its `send` reaches `consume`
/// here, in order (`send` returns false once `consume` has stopped, with an error or a closed
/// pipe). An error of `produce` arrives after the batches before it. When no thread can be
/// spawned, `produce` runs on this thread and hands its batches to `consume` directly.
pub fn pipeline<T, P>(mut produce: P, consume: &mut dyn FnMut(T) -> Result<()>) -> Result<()>
where
    T: Send,
    P: FnMut(&mut dyn FnMut(T) -> bool) -> Result<()> + Send,
{
    let spawned = std::thread::scope(|scope| -> Result<bool> {
        let (tx, rx) = mpsc::sync_channel::<Result<T>>(AHEAD);
        let producer = &mut produce;
        let spawn = std::thread::Builder::new().spawn_scoped(scope, move || {
            let result = producer(&mut |batch| tx.send(Ok(batch)).is_ok());
            if let Err(e) = result {
                let _ = tx.send(Err(e));
            }
        });
        if spawn.is_err() {
            return Ok(false);
        }
        for batch in rx {
            consume(batch?)?;
        }
        Ok(true)
    })?;
    if spawned {
        return Ok(());
    }
    let mut failed = None;
    let result = produce(&mut |batch| {
        if failed.is_some() {
            return false;
        }
        match consume(batch) {
            Ok(()) => true,
            Err(e) => {
                failed = Some(e);
                false
            }
        }
    });
    match failed {
        Some(e) => Err(e),
        None => result,
    }
}

/// Runs `there` on a second thread while `here` runs on this one, and returns both results;
/// when no thread can be spawned, both run here. A panic on the second thread resumes here.
pub fn join<A, B, RA, RB>(there: A, here: B) -> (RA, RB)
where
    A: Fn() -> RA + Sync,
    RA: Send,
    B: FnOnce() -> RB,
{
    let there = &there;
    std::thread::scope(
        |scope| match std::thread::Builder::new().spawn_scoped(scope, there) {
            Ok(handle) => {
                let here = here();
                let there = handle
                    .join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
                (there, here)
            }
            Err(_) => (there(), here()),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    #[test]
    fn batches_arrive_in_order_then_the_error() {
        let mut seen = Vec::new();
        let result = pipeline(
            |send: &mut dyn FnMut(u32) -> bool| {
                for k in 0..100 {
                    if !send(k) {
                        return Ok(());
                    }
                }
                Err(Error::Empty)
            },
            &mut |k| {
                seen.push(k);
                Ok(())
            },
        );
        assert_eq!(seen, (0..100).collect::<Vec<_>>());
        assert!(matches!(result, Err(Error::Empty)));
        // A consumer that stops early stops the producer.
        let mut produced = 0;
        let result = pipeline(
            |send: &mut dyn FnMut(u32) -> bool| {
                for k in 0..1_000_000 {
                    produced += 1;
                    if !send(k) {
                        return Ok(());
                    }
                }
                Ok(())
            },
            &mut |k| if k == 3 { Err(Error::Empty) } else { Ok(()) },
        );
        assert!(matches!(result, Err(Error::Empty)));
        assert!(produced < 1_000_000, "{produced}");
    }

    #[test]
    fn join_returns_both_results_in_their_places() {
        let data: Vec<u64> = (1..=1000).collect();
        let (sum, count) = join(|| data.iter().sum::<u64>(), || data.len());
        assert_eq!((sum, count), (500_500, 1000));
    }
}
