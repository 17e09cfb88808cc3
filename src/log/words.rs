//! What a log's reading warns about, in words that every front end says alike.

use super::{Aligned, Dropped};

/// A data log cut short inside the record at byte `at`, as reading it warns.
pub fn cut_words(at: u64) -> String {
    format!("the log is cut short inside the record at byte {at}: read up to the record before it")
}

impl Aligned {
    /// The rows of the clock dropped at the ends, one sentence per signal that dropped any:
    /// "dropped 1 row of 'CLOCK' before the first sample of 'SIGNAL' and 2 rows after its last
    /// (not extrapolated)".
    pub fn dropped_words(&self) -> Vec<String> {
        dropped_words(&self.clock, &self.dropped)
    }
}

/// [`Aligned::dropped_words`] of the rows `dropped` of the clock `clock` (a streamed log's,
/// told once it has been read: [`super::Told::Dropped`]).
pub fn dropped_words(clock: &str, dropped: &[Dropped]) -> Vec<String> {
    let rows = |n: usize| -> String {
        if n == 1 {
            "1 row".into()
        } else {
            format!("{n} rows")
        }
    };
    dropped
        .iter()
        .map(|d| {
            let signal = &d.signal;
            let said = match (d.start, d.end) {
                (n, 0) => format!(
                    "{} of '{clock}' before the first sample of '{signal}'",
                    rows(n)
                ),
                (0, n) => format!(
                    "{} of '{clock}' after the last sample of '{signal}'",
                    rows(n)
                ),
                (a, b) => format!(
                    "{} of '{clock}' before the first sample of '{signal}' and {} after its \
                     last",
                    rows(a),
                    rows(b)
                ),
            };
            format!("dropped {said} (not extrapolated)")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::{AlignOptions, Clock, Series, align};

    fn series(ours: &str, times: &[i64]) -> Series {
        Series {
            ours: ours.into(),
            signal: format!("/{ours}"),
            values: times.iter().map(|&t| t as f64).collect(),
            times: times.to_vec(),
            radians: false,
        }
    }

    #[test]
    fn each_signal_that_drops_rows_gets_one_sentence() {
        let clock = series("x", &[0, 10, 20, 30, 40]);
        let late = series("y", &[15, 40]);
        let early = series("phi", &[0, 20]);
        let options = AlignOptions {
            clock: Clock::First,
            hold: false,
            turn: None,
            from_clock_start: false,
        };
        let aligned = align(vec![clock, late, early], &options).unwrap();
        assert_eq!(
            aligned.dropped_words(),
            [
                "dropped 2 rows of '/x' before the first sample of '/y' (not extrapolated)",
                "dropped 2 rows of '/x' after the last sample of '/phi' (not extrapolated)",
            ]
        );
    }
}
