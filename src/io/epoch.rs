//! The warning before reading a file whose times look like an epoch (a clock since 1970
//! rather than since the start): its first time, read as [`super::Columns`] say.

use super::column_map::{Columns, TimeOrigin};
use super::csv_in::{CsvIn, Record};
use super::schema::TIME;

/// A time that looks like an epoch rather than a time since start: over 1e8 s (three years)
/// after the time unit is applied. No run is that long; every epoch clock since 1973 is past it.
pub const EPOCH_SECONDS: f64 = 1e8;

/// What a first time `t` (s) that [`epoch_start`] found shows, in the words every front end
/// warns with (each adds how to count from the first row instead).
pub fn epoch_words(t: f64) -> String {
    format!(
        "the first time is {} s, which looks like an epoch (a clock since 1970), not a time \
         since the start",
        super::number(t)
    )
}

/// The first time of a CSV text, in seconds, when it looks like an epoch
/// ([`EPOCH_SECONDS`]) and `columns` counts times as the file writes them: what to warn
/// about before reading a file whose times would lose their precision. `None` otherwise, or
/// when the text has no time column or no row (the reading proper reports those).
pub fn epoch_start(
    input: impl std::io::Read,
    delimiter: u8,
    columns: &Columns,
) -> crate::Result<Option<f64>> {
    if columns.time_origin != TimeOrigin::File {
        return Ok(None);
    }
    let mut reader = CsvIn::open(input, delimiter, columns)?;
    let Some(t) = reader.find(TIME) else {
        return Ok(None);
    };
    let mut record = Record::default();
    let Some(line) = reader.next_record(&mut record)? else {
        return Ok(None);
    };
    let seconds = match record.number(t, line, TIME) {
        Ok(v) => columns.time_unit.seconds(v),
        Err(_) => return Ok(None),
    };
    Ok((seconds.abs() > EPOCH_SECONDS).then_some(seconds))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::TimeUnit;

    /// Guards the precision of epoch stamps: every step of 10 ms is 0.01 s to the last bit.
    #[test]
    fn epoch_nanosecond_stamps_keep_every_step_exactly() {
        let mut text = String::from("x,t\n");
        for k in 0..1000u64 {
            text.push_str(&format!(
                "0,{}\n",
                1_700_000_000_000_000_000u64 + k * 10_000_000
            ));
        }
        let mut columns = Columns::default();
        columns.time_unit = TimeUnit::Ns;
        columns.time_origin = TimeOrigin::First;
        let mut reader = CsvIn::open(text.as_bytes(), b',', &columns).unwrap();
        let mut record = Record::default();
        let mut k = 0;
        while let Some(line) = reader.next_record(&mut record).unwrap() {
            let t = TimeUnit::Ns.seconds(record.number(1, line, "t").unwrap());
            assert_eq!(t, k as f64 / 100.0, "row {k}");
            k += 1;
        }
        assert_eq!(k, 1000);
        // Parsed as doubles first, the same stamps lose the step (what the option is for).
        let naive =
            |k: u64| TimeUnit::Ns.seconds((1_700_000_000_000_000_000u64 + k * 10_000_000) as f64);
        assert_ne!(naive(1) - naive(0), 0.01);
        // Read as the file writes them, the first time looks like an epoch.
        assert_eq!(epoch_start(text.as_bytes(), b',', &columns).unwrap(), None);
        columns.time_origin = TimeOrigin::File;
        assert_eq!(
            epoch_start(text.as_bytes(), b',', &columns).unwrap(),
            Some(1.7e9)
        );
        let small = "t,x\n12.5,0\n";
        assert_eq!(
            epoch_start(small.as_bytes(), b',', &Columns::default()).unwrap(),
            None
        );
    }
}
