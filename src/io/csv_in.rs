//! The one CSV reader of the crate: every command that reads a CSV file reads it here.
//!
//! One rule for the header (names trimmed; a non-empty name may appear once), one cell parser
//! (fast-float2 on bytes, the grammar of `str::parse::<f64>`), one line-number rule (the
//! physical line of the file, the header being line 1, counting blank lines and any of LF,
//! CRLF or CR-only line endings), and one mapping of read errors onto [`Error`].

use std::collections::VecDeque;
use std::io::{self, Read};

use csv::ByteRecord;

use crate::error::{Error, Result};

/// A CSV file with a header row, read record by record into a reused [`ByteRecord`].
pub struct CsvIn<R: Read> {
    reader: csv::Reader<LineEnds<R>>,
    names: Vec<String>,
    /// Line feeds counted before the last record's start.
    line_feeds: u64,
}

impl<R: Read> CsvIn<R> {
    /// Opens `input` with fields separated by `delimiter` and reads its header row.
    ///
    /// Fails with [`Error::Empty`] when there is no header, and with [`Error::Header`] when a
    /// name is not UTF-8 or a non-empty name appears twice.
    pub fn new(input: R, delimiter: u8) -> Result<Self> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(false)
            .delimiter(delimiter)
            .buffer_capacity(1 << 16)
            .from_reader(LineEnds::new(input));
        let mut line_feeds = 0;
        let header = match reader.byte_headers() {
            Ok(h) => h,
            Err(e) => return Err(read_error(e, reader.get_mut(), &mut line_feeds)),
        };
        if header.is_empty() || (header.len() == 1 && header[0].is_empty()) {
            return Err(Error::Empty);
        }
        let mut names: Vec<String> = Vec::with_capacity(header.len());
        for (col, raw) in header.iter().enumerate() {
            let name = std::str::from_utf8(raw).map_err(|_| {
                Error::header(format!(
                    "column {} of the header is not UTF-8 text",
                    col + 1
                ))
            })?;
            let name = name.trim();
            if !name.is_empty()
                && let Some(first) = names.iter().position(|n| n == name)
            {
                return Err(Error::header(format!(
                    "column '{name}' appears twice (columns {} and {})",
                    first + 1,
                    col + 1
                )));
            }
            names.push(name.to_string());
        }
        let mut csv = CsvIn {
            reader,
            names,
            line_feeds,
        };
        // Rows start counting after the header's own line.
        let start = csv.reader.position().byte();
        csv.line_feeds = csv
            .reader
            .get_mut()
            .line_feeds_before(start, csv.line_feeds);
        Ok(csv)
    }

    /// The trimmed column names, in file order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The index of column `name`, if the header has it.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Reads the next record into `record`; returns its physical line, or `None` at the end.
    pub fn next_record(&mut self, record: &mut ByteRecord) -> Result<Option<u64>> {
        match self.reader.read_byte_record(record) {
            Ok(true) => {
                let start = record.position().map_or(0, |p| p.byte());
                self.line_feeds = self
                    .reader
                    .get_mut()
                    .line_feeds_before(start, self.line_feeds);
                Ok(Some(self.line_feeds + 1))
            }
            Ok(false) => Ok(None),
            Err(e) => Err(read_error(e, self.reader.get_mut(), &mut self.line_feeds)),
        }
    }
}

/// The longest line a CSV file may have: a trajectory row is a few dozen bytes, and a file
/// without line ends (/dev/zero) must not grow a record without limit.
pub const MAX_LINE: u64 = 1 << 20;

/// The reader's refusal of a line longer than [`MAX_LINE`], carried through the csv crate
/// as an I/O error and turned back into a located [`Error::Row`].
#[derive(Debug)]
struct LineTooLong {
    line: u64,
}

impl std::fmt::Display for LineTooLong {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {} is longer than {MAX_LINE} bytes", self.line)
    }
}

impl std::error::Error for LineTooLong {}

/// The crate's error for a failed CSV read: I/O stays I/O, anything else names the physical
/// line where the bad record starts.
fn read_error<R>(e: csv::Error, ends: &mut LineEnds<R>, line_feeds: &mut u64) -> Error {
    let start = e.position().map_or(0, |p| p.byte());
    *line_feeds = ends.line_feeds_before(start, *line_feeds);
    let line = *line_feeds + 1;
    match e.into_kind() {
        csv::ErrorKind::Io(io) => {
            match io.get_ref().and_then(|e| e.downcast_ref::<LineTooLong>()) {
                Some(long) => Error::Row {
                    line: long.line,
                    problem: format!(
                        "longer than {} MiB; not a CSV row (is this a trajectory file?)",
                        MAX_LINE >> 20
                    ),
                },
                None => Error::Io(io),
            }
        }
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => Error::Row {
            line,
            problem: format!("{len} fields, but the header has {expected_len}"),
        },
        other => Error::Row {
            line,
            problem: format!("not a readable CSV row: {other:?}"),
        },
    }
}

/// Parses one cell as any number, infinities and NaN included (for comparing files).
pub fn parse_number(raw: &[u8]) -> Option<f64> {
    fast_float2::parse::<f64, _>(raw.trim_ascii()).ok()
}

/// Parses one cell as a finite number; `line` and `column` locate it for the message.
pub fn parse_cell(raw: &[u8], line: u64, column: &str) -> Result<f64> {
    let bytes = raw.trim_ascii();
    match fast_float2::parse::<f64, _>(bytes) {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(Error::Cell {
            line,
            column: column.to_string(),
            value: String::from_utf8_lossy(bytes).into_owned(),
            problem: describe_bad_number(bytes),
        }),
    }
}

/// Why a cell is not a usable number (the slow path, for the message).
fn describe_bad_number(bytes: &[u8]) -> String {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return format!("{} is not UTF-8 text", String::from_utf8_lossy(bytes));
    };
    match text.parse::<f64>() {
        _ if text.is_empty() => "empty, expected a number".into(),
        Ok(_) => format!("\"{text}\" is not a finite number"),
        Err(_) => format!("\"{text}\" is not a number"),
    }
}

/// Hands the csv parser LF line endings only (CRLF and a lone CR become LF) and remembers
/// where the line feeds are, so a record's physical line can be told from its byte offset:
/// the csv crate itself counts neither blank lines nor CR-only line ends.
struct LineEnds<R> {
    inner: R,
    /// The last byte handed out was a CR turned into LF: a following LF is dropped.
    after_cr: bool,
    /// Bytes handed out so far.
    offset: u64,
    /// Offsets of the line feeds handed out and not yet counted; the csv reader reads at
    /// most its buffer ahead, so this holds at most one buffer's worth.
    feeds: VecDeque<u64>,
    /// Line feeds handed out so far.
    total_feeds: u64,
    /// Offset just after the last line feed handed out.
    line_start: u64,
}

impl<R> LineEnds<R> {
    fn new(inner: R) -> Self {
        LineEnds {
            inner,
            after_cr: false,
            offset: 0,
            feeds: VecDeque::new(),
            total_feeds: 0,
            line_start: 0,
        }
    }

    /// `counted` plus the line feeds not counted yet before the record that the csv reader
    /// says starts at byte `start`: those before it, and the blank lines it skipped from
    /// there (line feeds right at `start`, one after another).
    fn line_feeds_before(&mut self, mut start: u64, mut counted: u64) -> u64 {
        while let Some(&f) = self.feeds.front() {
            if f > start {
                break;
            }
            if f == start {
                start += 1;
            }
            self.feeds.pop_front();
            counted += 1;
        }
        counted
    }

    /// Notes the line feeds of the bytes just handed out; fails when a line grows longer
    /// than [`MAX_LINE`].
    fn note(&mut self, data: &[u8]) -> io::Result<()> {
        let too_long = |line| Err(io::Error::other(LineTooLong { line }));
        let base = self.offset;
        for k in memchr::memchr_iter(b'\n', data) {
            let at = base + k as u64;
            if at - self.line_start > MAX_LINE {
                return too_long(self.total_feeds + 1);
            }
            self.feeds.push_back(at);
            self.total_feeds += 1;
            self.line_start = at + 1;
        }
        self.offset += data.len() as u64;
        if self.offset - self.line_start > MAX_LINE {
            return too_long(self.total_feeds + 1);
        }
        Ok(())
    }
}

impl<R: Read> Read for LineEnds<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        loop {
            let n = self.inner.read(buf)?;
            if n == 0 {
                return Ok(0);
            }
            let data = &mut buf[..n];
            if !self.after_cr && memchr::memchr(b'\r', data).is_none() {
                self.note(&buf[..n])?;
                return Ok(n);
            }
            let mut kept = 0;
            for k in 0..n {
                let b = data[k];
                if b == b'\n' && self.after_cr {
                    self.after_cr = false;
                    continue;
                }
                self.after_cr = b == b'\r';
                data[kept] = if b == b'\r' { b'\n' } else { b };
                kept += 1;
            }
            if kept > 0 {
                self.note(&buf[..kept])?;
                return Ok(kept);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lines of every record of `text`, read in chunks of `chunk` bytes.
    fn lines(text: &[u8], chunk: usize) -> Vec<u64> {
        struct Chunks<'a>(&'a [u8], usize);
        impl Read for Chunks<'_> {
            fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
                let n = self.0.len().min(self.1).min(buf.len());
                buf[..n].copy_from_slice(&self.0[..n]);
                self.0 = &self.0[n..];
                Ok(n)
            }
        }
        let mut csv = CsvIn::new(Chunks(text, chunk), b',').unwrap();
        let mut record = ByteRecord::new();
        let mut out = Vec::new();
        while let Some(line) = csv.next_record(&mut record).unwrap() {
            out.push(line);
        }
        out
    }

    #[test]
    fn lines_are_physical_for_every_line_ending_and_blank_lines() {
        for chunk in [1, 2, 3, 64] {
            assert_eq!(lines(b"t,x\n1,2\n\n3,4\n", chunk), [2, 4], "LF");
            assert_eq!(lines(b"t,x\r\n1,2\r\n\r\n3,4\r\n", chunk), [2, 4], "CRLF");
            assert_eq!(lines(b"t,x\r1,2\r\r3,4\r", chunk), [2, 4], "CR");
            assert_eq!(lines(b"t,x\r\n1,2\r3,4\n5,6", chunk), [2, 3, 4], "mixed");
        }
    }

    #[test]
    fn a_line_longer_than_the_limit_is_a_located_row_error() {
        let mut text = b"t,x\n1,2\n".to_vec();
        text.extend(std::iter::repeat_n(b'7', MAX_LINE as usize + 1));
        let mut csv = CsvIn::new(&text[..], b',').unwrap();
        let mut record = ByteRecord::new();
        assert_eq!(csv.next_record(&mut record).unwrap(), Some(2));
        let e = csv.next_record(&mut record).unwrap_err();
        assert!(matches!(e, Error::Row { line: 3, .. }), "{e}");
        // Exactly the limit is still a line.
        let mut text = b"t\n".to_vec();
        text.extend(std::iter::repeat_n(b'7', MAX_LINE as usize));
        text.push(b'\n');
        let mut csv = CsvIn::new(&text[..], b',').unwrap();
        assert_eq!(csv.next_record(&mut record).unwrap(), Some(2));
    }

    #[test]
    fn duplicate_names_are_refused_once_for_all() {
        let e = CsvIn::new(&b"t,x,y, x\n"[..], b',').err().unwrap();
        assert_eq!(
            e.to_string(),
            "line 1 (header): column 'x' appears twice (columns 2 and 4)"
        );
        assert!(CsvIn::new(&b"t,,x,\n"[..], b',').is_ok());
        assert!(matches!(CsvIn::new(&b""[..], b','), Err(Error::Empty)));
    }

    #[test]
    fn bad_cells_name_line_column_and_value() {
        let e = parse_cell(b" 1.2.3 ", 43, "x").unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 43, column 'x': \"1.2.3\" is not a number"
        );
        let e = parse_cell(b"NaN", 7, "y").unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 7, column 'y': \"NaN\" is not a finite number"
        );
        assert_eq!(parse_cell(b" -2.5e3", 1, "t").unwrap(), -2500.0);
        assert!(parse_number(b"nan").unwrap().is_nan());
    }
}
