//! Splitting the byte stream into records: the csv crate's grammar (csv_core's parser, quotes
//! and all) at the speed of a line scan.
//!
//! Numeric files have no quotes, and a line without a quote byte is split by csv_core exactly
//! where its delimiters are. So each line is first looked at as a whole: without a quote its
//! fields are found with `memchr` (a few SIMD steps per line instead of a state machine per
//! byte); a record that does hold a quote is handed to csv_core from its first byte, and may
//! run over several lines as a quoted field can. Blank lines are skipped between records, as
//! csv_core does, and every record must have as many fields as the first one (the header).
//! The stream must have LF line ends only ([`LineEnds`](super::line_ends::LineEnds) hands
//! them over so).

use std::io::{self, Read};
use std::ops::Index;

use csv_core::ReadRecordResult;

/// Bytes read from the source at a time at most (and the buffer's first size).
const CHUNK: usize = 1 << 16;

/// One record: its fields' bytes (unquoted) one after another, and where each field ends;
/// or, for a row of a [`Table`](super::Table), its numbers as they are.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Record {
    bytes: Vec<u8>,
    ends: Vec<usize>,
    /// Bytes between one field's end and the next one's start: 1 for a line split where its
    /// delimiters are (they stay in `bytes`), 0 for csv_core's unquoted output.
    gap: usize,
    /// A table's row: the fields are these numbers, and there are no bytes.
    numbers: Option<Vec<f64>>,
}

impl Record {
    /// A record of `fields` (for tests and tools that build one by hand).
    pub fn from_fields<F: AsRef<[u8]>>(fields: &[F]) -> Self {
        let mut record = Record::default();
        for f in fields {
            record.bytes.extend_from_slice(f.as_ref());
            record.ends.push(record.bytes.len());
        }
        record
    }

    /// The number of fields.
    pub fn len(&self) -> usize {
        match &self.numbers {
            Some(numbers) => numbers.len(),
            None => self.ends.len(),
        }
    }

    /// Field `k` as a finite number: a table's number as it is, a cell's text parsed
    /// ([`parse_cell`](super::parse_cell)); `line` and `column` locate it for the message.
    #[inline]
    pub fn number(&self, k: usize, line: u64, column: &str) -> crate::error::Result<f64> {
        match &self.numbers {
            Some(numbers) => {
                let v = numbers[k];
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(not_finite(v, line, column))
                }
            }
            None => super::cell::parse_cell(&self[k], line, column),
        }
    }

    /// Replaces field `k`'s text by `text` (a text record's; a table's row is left alone).
    pub(super) fn replace(&mut self, k: usize, text: &[u8]) {
        if self.numbers.is_some() || k >= self.ends.len() {
            return;
        }
        let start = if k == 0 {
            0
        } else {
            self.ends[k - 1] + self.gap
        };
        let end = self.ends[k];
        self.bytes.splice(start..end, text.iter().copied());
        for e in &mut self.ends[k..] {
            *e = *e + text.len() - (end - start);
        }
    }

    /// Makes this record a table's row of `len` numbers, to be filled in.
    #[inline]
    pub(super) fn numbers_mut(&mut self, len: usize) -> &mut [f64] {
        self.bytes.clear();
        self.ends.clear();
        let numbers = self.numbers.get_or_insert_with(Vec::new);
        numbers.resize(len, 0.0);
        numbers
    }

    /// True for a record without fields.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Field `k`'s text, if there is one (a table's row has numbers, no text: see
    /// [`Record::number`]).
    pub fn get(&self, k: usize) -> Option<&[u8]> {
        let end = *self.ends.get(k)?;
        let start = if k == 0 {
            0
        } else {
            self.ends[k - 1] + self.gap
        };
        Some(&self.bytes[start..end])
    }

    /// The fields in order.
    pub fn iter(&self) -> impl Iterator<Item = &[u8]> {
        (0..self.len()).map(|k| &self[k])
    }

    fn clear(&mut self) {
        self.numbers = None;
        self.bytes.clear();
        self.ends.clear();
        self.gap = 0;
    }
}

impl Index<usize> for Record {
    type Output = [u8];

    fn index(&self, k: usize) -> &[u8] {
        self.get(k)
            .unwrap_or_else(|| panic!("field {k} of a record of {}", self.len()))
    }
}

/// Why a record could not be read.
#[derive(Debug)]
pub(super) enum RecordError {
    /// Reading the source failed.
    Io(io::Error),
    /// The record starting at byte `start` has `len` fields, the first record `expected`.
    UnequalLengths {
        start: u64,
        expected: usize,
        len: usize,
    },
}

/// Records of a byte stream with LF line ends.
pub(super) struct Records<R> {
    source: R,
    buf: Vec<u8>,
    /// The unread bytes are `buf[at..filled]`.
    at: usize,
    filled: usize,
    /// Stream offset of `buf[0]`.
    base: u64,
    /// The source has nothing more.
    eof: bool,
    core: csv_core::Reader,
    delimiter: u8,
    /// Lines may be split without csv_core (a delimiter that is neither a quote nor a line
    /// end).
    scan: bool,
    /// Fields of the first record.
    expected: Option<usize>,
    /// The stream's start was looked at for a UTF-8 byte order mark.
    bom_checked: bool,
    /// `buf[at..searched]` has no line end (the search for one resumes there).
    searched: usize,
}

impl<R: Read> Records<R> {
    pub(super) fn new(source: R, delimiter: u8) -> Self {
        Records::with_buffer(source, delimiter, CHUNK)
    }

    /// [`Records::new`] with a first buffer of `capacity` bytes (it grows for longer lines).
    fn with_buffer(source: R, delimiter: u8, capacity: usize) -> Self {
        Records {
            source,
            buf: vec![0; capacity.max(1)],
            at: 0,
            filled: 0,
            base: 0,
            eof: false,
            core: csv_core::ReaderBuilder::new().delimiter(delimiter).build(),
            delimiter,
            scan: !matches!(delimiter, b'"' | b'\n' | b'\r'),
            expected: None,
            bom_checked: false,
            searched: 0,
        }
        .primed()
    }

    /// csv_core strips a byte order mark from the first input it is given; here the stream's
    /// start is looked at once (in [`Records::read`]), so csv_core is first handed a blank line,
    /// which it skips, and never strips anything from a quoted record later on.
    fn primed(mut self) -> Self {
        let _ = self.core.read_record(b"\n", &mut [0; 1], &mut [0; 1]);
        self
    }

    /// The source, for the line bookkeeping of its [`LineEnds`](super::line_ends::LineEnds).
    pub(super) fn source_mut(&mut self) -> &mut R {
        &mut self.source
    }

    /// Stream offset of the next unread byte.
    pub(super) fn offset(&self) -> u64 {
        self.base + self.at as u64
    }

    /// Reads the next record into `record`; returns the stream offset of its first byte (after
    /// any blank lines before it), or `None` at the end.
    pub(super) fn read(&mut self, record: &mut Record) -> Result<Option<u64>, RecordError> {
        record.clear();
        while !self.bom_checked {
            if self.filled >= 3 || self.eof {
                if self.buf[..self.filled].starts_with(b"\xef\xbb\xbf") {
                    self.at = 3;
                }
                self.bom_checked = true;
            } else {
                self.fill().map_err(RecordError::Io)?;
            }
        }
        loop {
            // The line end is looked for only in bytes not yet looked at (a long line read in
            // small pieces is not searched again from its start each time).
            let from = self.searched.max(self.at);
            let end = memchr::memchr(b'\n', &self.buf[from..self.filled]).map(|k| from + k);
            let rest = &self.buf[self.at..self.filled];
            let line = match end {
                Some(e) if e == self.at => {
                    // A blank line between records.
                    self.at += 1;
                    continue;
                }
                Some(e) => &rest[..e - self.at],
                None if self.eof && rest.is_empty() => return Ok(None),
                None if self.eof => rest,
                None => {
                    self.searched = self.filled;
                    self.fill().map_err(RecordError::Io)?;
                    continue;
                }
            };
            let start = self.offset();
            if self.scan && memchr::memchr(b'"', line).is_none() {
                record.bytes.extend_from_slice(line);
                record
                    .ends
                    .extend(memchr::memchr_iter(self.delimiter, line));
                record.ends.push(line.len());
                record.gap = 1;
                self.at = (self.at + line.len() + 1).min(self.filled);
            } else if !self.quoted(record)? {
                return Ok(None);
            }
            return self.counted(record, start).map(Some);
        }
    }

    /// Reads one record that holds a quote with csv_core, from its first byte; false at the
    /// end of the stream.
    fn quoted(&mut self, record: &mut Record) -> Result<bool, RecordError> {
        let (mut out, mut ends) = (0, 0);
        record.bytes.resize(64, 0);
        record.ends.resize(8, 0);
        loop {
            // At the end of the source the input is empty, which csv_core takes as the end.
            let (result, read, written, ended) = self.core.read_record(
                &self.buf[self.at..self.filled],
                &mut record.bytes[out..],
                &mut record.ends[ends..],
            );
            self.at += read;
            out += written;
            ends += ended;
            match result {
                ReadRecordResult::InputEmpty if !self.eof => {
                    self.fill().map_err(RecordError::Io)?
                }
                ReadRecordResult::InputEmpty => {}
                ReadRecordResult::OutputFull => {
                    let n = 2 * record.bytes.len();
                    record.bytes.resize(n, 0);
                }
                ReadRecordResult::OutputEndsFull => {
                    let n = 2 * record.ends.len();
                    record.ends.resize(n, 0);
                }
                ReadRecordResult::Record => break,
                ReadRecordResult::End => {
                    record.clear();
                    return Ok(false);
                }
            }
        }
        // csv_core's field ends count from the record's first byte, as ours do.
        record.bytes.truncate(out);
        record.ends.truncate(ends);
        Ok(true)
    }

    /// Checks the record's length against the first record's.
    fn counted(&mut self, record: &Record, start: u64) -> Result<u64, RecordError> {
        match self.expected {
            None => self.expected = Some(record.len()),
            Some(expected) if expected != record.len() => {
                return Err(RecordError::UnequalLengths {
                    start,
                    expected,
                    len: record.len(),
                });
            }
            Some(_) => {}
        }
        Ok(start)
    }

    /// Reads more of the source behind the unread bytes (moved to the front first, the
    /// buffer doubled when they fill it); sets `eof` when the source has no more.
    fn fill(&mut self) -> io::Result<()> {
        if self.at > 0 {
            self.buf.copy_within(self.at..self.filled, 0);
            self.base += self.at as u64;
            self.filled -= self.at;
            self.searched = self.searched.saturating_sub(self.at);
            self.at = 0;
        }
        if self.filled == self.buf.len() {
            self.buf.resize(2 * self.buf.len(), 0);
        }
        // At most CHUNK bytes at a time, however large the buffer has grown, as the csv
        // crate's 64 KiB buffer read: every complete line before a read is handed out before
        // the read can fail (a line over MAX_LINE further on must not hide an earlier error).
        let end = self.buf.len().min(self.filled + CHUNK);
        let n = loop {
            match self.source.read(&mut self.buf[self.filled..end]) {
                Ok(n) => break n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            }
        };
        self.eof = n == 0;
        self.filled += n;
        Ok(())
    }
}

/// A table's number that is not finite, as the error of its cell (kept out of the way of
/// [`Record::number`], which is inlined into every reader's loop).
#[cold]
fn not_finite(v: f64, line: u64, column: &str) -> crate::error::Error {
    crate::error::Error::Cell {
        line,
        column: column.to_string(),
        value: v.to_string(),
        problem: crate::error::CellProblem::NotFinite,
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A source handing out at most `.1` bytes per read (the csv_in tests read through it too).
    pub(in crate::io) struct Chunks<'a>(pub(in crate::io) &'a [u8], pub(in crate::io) usize);

    impl Read for Chunks<'_> {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            let n = self.0.len().min(self.1).min(buf.len());
            buf[..n].copy_from_slice(&self.0[..n]);
            self.0 = &self.0[n..];
            Ok(n)
        }
    }

    /// What a reader saw: per record its fields and the offset of its first byte, then
    /// the error that stopped it (offset, expected and found lengths), if any.
    type Seen = (Vec<(Vec<Vec<u8>>, u64)>, Option<(u64, u64, u64)>);

    fn ours(text: &[u8], delimiter: u8, chunk: usize, capacity: usize) -> Seen {
        let mut records = Records::with_buffer(Chunks(text, chunk), delimiter, capacity);
        let mut record = Record::default();
        let mut seen = Vec::new();
        loop {
            match records.read(&mut record) {
                Ok(Some(start)) => seen.push((record.iter().map(<[u8]>::to_vec).collect(), start)),
                Ok(None) => return (seen, None),
                Err(RecordError::UnequalLengths {
                    start,
                    expected,
                    len,
                }) => return (seen, Some((start, expected as u64, len as u64))),
                Err(RecordError::Io(e)) => panic!("{e}"),
            }
        }
    }

    /// The first byte of the record the csv crate says it looked for from `position`: after
    /// a byte order mark at the start and the blank lines it skips.
    fn first_byte(text: &[u8], position: Option<&csv::Position>) -> u64 {
        let mut at = position.map_or(0, |p| p.byte()) as usize;
        if at == 0 && text.starts_with(b"\xef\xbb\xbf") {
            at = 3;
        }
        while text.get(at) == Some(&b'\n') {
            at += 1;
        }
        at as u64
    }

    /// The csv crate's reader, as the crate read files before this module.
    fn theirs(text: &[u8], delimiter: u8) -> Seen {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(false)
            .delimiter(delimiter)
            .from_reader(text);
        let mut record = csv::ByteRecord::new();
        let mut seen = Vec::new();
        loop {
            match reader.read_byte_record(&mut record) {
                Ok(true) => {
                    let start = first_byte(text, record.position());
                    seen.push((record.iter().map(<[u8]>::to_vec).collect(), start));
                }
                Ok(false) => return (seen, None),
                Err(e) => match e.into_kind() {
                    csv::ErrorKind::UnequalLengths {
                        pos,
                        expected_len,
                        len,
                    } => {
                        let start = first_byte(text, pos.as_ref());
                        return (seen, Some((start, expected_len, len)));
                    }
                    other => panic!("{other:?}"),
                },
            }
        }
    }

    #[test]
    fn quoted_fields_over_lines_blank_lines_and_a_last_line_without_its_end() {
        let text = b"t,x\n\n1,\"a,\n\"\"b\"\n\n\n3,4\n\"5\",6";
        for chunk in [1, 2, 5, 64] {
            for capacity in [1, 3, 1 << 16] {
                let (seen, error) = ours(text, b',', chunk, capacity);
                assert_eq!(error, None);
                let fields: Vec<Vec<&[u8]>> = seen
                    .iter()
                    .map(|(r, _)| r.iter().map(Vec::as_slice).collect())
                    .collect();
                let want: [&[&[u8]]; 4] = [
                    &[b"t", b"x"],
                    &[b"1", b"a,\n\"b"],
                    &[b"3", b"4"],
                    &[b"5", b"6"],
                ];
                assert_eq!(fields, want, "chunk {chunk}, capacity {capacity}");
                assert_eq!(seen, theirs(text, b',').0);
            }
        }
    }

    #[test]
    fn a_quoted_record_longer_and_wider_than_its_first_room_is_read_whole() {
        // More than 64 bytes and more than 8 fields: csv_core's output grows.
        let long = "x".repeat(500);
        let wide: Vec<String> = (0..30).map(|k| format!("\"{k}\"")).collect();
        let text = format!("a\n\"{long}\"\n{}\n", wide.join(","));
        let (seen, error) = ours(text.as_bytes(), b',', 7, 16);
        assert_eq!(error, Some((505, 1, 30)));
        assert_eq!(seen[1].0, [long.as_bytes().to_vec()]);
        assert_eq!((seen.clone(), error), theirs(text.as_bytes(), b','));
    }

    #[test]
    fn an_interrupted_read_is_tried_again_and_a_failed_one_reported() {
        /// Fails its first read with `kind`, then hands out `.0`.
        struct Flaky<'a>(&'a [u8], Option<io::ErrorKind>);
        impl Read for Flaky<'_> {
            fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
                if let Some(kind) = self.1.take() {
                    return Err(io::Error::from(kind));
                }
                Chunks(self.0, usize::MAX)
                    .read(buf)
                    .inspect(|&n| self.0 = &self.0[n..])
            }
        }
        let mut record = Record::default();
        let text = b"a,b\n1,2\n";
        let mut records = Records::new(Flaky(text, Some(io::ErrorKind::Interrupted)), b',');
        assert_eq!(records.read(&mut record).unwrap(), Some(0));
        assert_eq!(records.read(&mut record).unwrap(), Some(4));
        let mut records = Records::new(Flaky(text, Some(io::ErrorKind::Other)), b',');
        let Err(RecordError::Io(e)) = records.read(&mut record) else {
            panic!("the failed read is an error");
        };
        assert_eq!(e.kind(), io::ErrorKind::Other);
    }

    #[test]
    fn the_buffer_stays_as_small_as_the_longest_line_needs() {
        let text: String = (0..10_000).map(|k| format!("{k},{}\n", k % 7)).collect();
        let mut records = Records::with_buffer(text.as_bytes(), b',', 64);
        let mut record = Record::default();
        let mut n = 0;
        while records.read(&mut record).unwrap().is_some() {
            n += 1;
        }
        assert_eq!(n, 10_000);
        assert_eq!(records.buf.len(), 64);
    }

    #[test]
    fn a_byte_order_mark_is_dropped_at_the_start_only() {
        let text = b"\xef\xbb\xbft,x\n\xef\xbb\xbf\"1\",2\n";
        for chunk in [1, 2, 64] {
            let (seen, _) = ours(text, b',', chunk, 2);
            assert_eq!(seen[0].0, [b"t".to_vec(), b"x".to_vec()], "chunk {chunk}");
            assert_eq!(seen[1].0[0], b"\xef\xbb\xbf\"1\"", "chunk {chunk}");
            assert_eq!(seen, theirs(text, b',').0);
        }
    }

    #[test]
    fn records_know_their_fields() {
        let record = Record::from_fields(&["1", "", "ab"]);
        assert_eq!((record.len(), record.is_empty()), (3, false));
        assert_eq!(record.iter().collect::<Vec<_>>(), [&b"1"[..], b"", b"ab"]);
        assert_eq!(record.get(3), None);
        assert!(Record::default().is_empty());
    }

    #[test]
    fn a_record_of_another_length_is_refused_where_it_starts() {
        let text = b"a,b\n1,2\n\n3\n";
        assert_eq!(ours(text, b',', 64, 8).1, Some((9, 2, 1)));
        assert_eq!(theirs(text, b',').1, Some((9, 2, 1)));
    }

    proptest! {
        /// On any LF-only text, quotes, blank lines and delimiters included, the records,
        /// where each starts, and the first length error are the csv crate's, however
        /// the source is chunked and however small the buffer starts; a byte order mark at
        /// the start is dropped as the csv crate drops it.
        #[test]
        fn the_records_are_the_csv_crates(
            bytes in proptest::collection::vec(
                proptest::sample::select(b"ab1 ,;\t\n\n\"\xef".to_vec()), 0..300),
            bom in any::<bool>(),
            delimiter in proptest::sample::select(b",;\t\n".to_vec()),
            chunk in 1usize..80,
            capacity in 1usize..100,
        ) {
            let bytes = if bom { [&b"\xef\xbb\xbf"[..], &bytes].concat() } else { bytes };
            prop_assert_eq!(ours(&bytes, delimiter, chunk, capacity), theirs(&bytes, delimiter));
        }
    }
}
