//! Reading on a second thread: a producer parses the file into batches on its own thread
//! while this one works on the batch before (convert's arrangement, for any command).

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
    let result = produce(&mut |batch| match consume(batch) {
        Ok(()) => true,
        Err(e) => {
            failed = Some(e);
            false
        }
    });
    match failed {
        Some(e) => Err(e),
        None => result,
    }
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
}
