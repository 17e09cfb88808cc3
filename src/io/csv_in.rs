//! The one CSV reader of the crate: every command that reads a CSV file reads it here.
//!
//! One rule for the header (names trimmed; a non-empty name may appear once), one cell parser
//! (fast-float2 on bytes, the grammar of `str::parse::<f64>`), one line-number rule (the
//! physical line of the file, the header being line 1, counting blank lines and any of LF,
//! CRLF or CR-only line endings), and one mapping of read errors onto [`Error`].

use std::io::Read;

use super::Table;
pub use super::cell::{parse_cell, parse_number};
use super::column_map::{Columns, TimeOrigin, TimeUnit};
pub use super::line_ends::MAX_LINE;
use super::line_ends::{LineEnds, LineTooLong};
pub use super::records::Record;
use super::records::{RecordError, Records};
use super::schema::TIME;
use super::suggest::missing_error;
use super::time_origin::FromFirst;
use crate::error::{Error, MapProblem, Result, RowProblem};

/// A CSV file with a header row, read record by record into a reused [`Record`]; or a
/// [`Table`]'s rows, read the same way ([`CsvIn::table`]).
pub struct CsvIn<R: Read> {
    reader: Backend<R>,
    /// The names commands look up: the header's, renamed by a column map.
    names: Vec<String>,
    /// The names as the file writes them, for messages.
    labels: Vec<String>,
    /// Field delimiter.
    delimiter: u8,
    /// Unit of the time column.
    time_unit: TimeUnit,
    /// The mapped columns: our name and the column's index.
    mapped: Vec<(String, usize)>,
    /// The column map and time unit it was opened with.
    columns: Columns,
    /// Line feeds counted before the last record's start.
    line_feeds: u64,
    /// The time column and its count from the first time, with [`TimeOrigin::First`].
    from_first: Option<(usize, FromFirst)>,
}

/// Where the records come from.
// One per reader, not per record: boxing the text's reader would only add an indirection to
// every read.
#[allow(clippy::large_enum_variant)]
enum Backend<R> {
    /// A CSV text.
    Text(Records<LineEnds<R>>),
    /// A table's rows; `next` is the next row's index.
    Table { table: Table, next: usize },
}

impl<R: Read> Backend<R> {
    fn text(&mut self) -> &mut Records<LineEnds<R>> {
        match self {
            Backend::Text(records) => records,
            Backend::Table { .. } => unreachable!("a table's rows are never read as text"),
        }
    }
}

/// What every command reads a trajectory or a log from: a CSV text (any [`Read`]) or a
/// [`Table`], opened with a delimiter and a column map.
pub trait Source {
    /// The reader of the text.
    type Reader: Read;

    /// Opens the rows: [`CsvIn::open`] for a text, [`CsvIn::table`] for a table.
    fn open_rows(self, delimiter: u8, columns: &Columns) -> Result<CsvIn<Self::Reader>>;

    /// How many rows there are, when known before reading them (a table's); 0 otherwise. A
    /// conversion into columns reserves that much once, instead of growing each column
    /// (which, in two conversions at once in one process, serialised their page faults).
    fn rows_hint(&self) -> usize {
        0
    }
}

impl<R: Read> Source for R {
    type Reader = R;

    fn open_rows(self, delimiter: u8, columns: &Columns) -> Result<CsvIn<R>> {
        CsvIn::open(self, delimiter, columns)
    }
}

impl Source for Table {
    type Reader = std::io::Empty;

    fn open_rows(self, _: u8, columns: &Columns) -> Result<CsvIn<std::io::Empty>> {
        CsvIn::table(self, columns)
    }

    fn rows_hint(&self) -> usize {
        self.rows()
    }
}

/// A text or a table, chosen at run time (the command line's input).
pub enum Rows<R> {
    /// CSV text.
    Text(R),
    /// Numbers already (a log).
    Table(Table),
}

impl<R: Read> Source for Rows<R> {
    type Reader = R;

    fn open_rows(self, delimiter: u8, columns: &Columns) -> Result<CsvIn<R>> {
        match self {
            Rows::Text(input) => CsvIn::open(input, delimiter, columns),
            Rows::Table(table) => CsvIn::table(table, columns),
        }
    }
}

impl<R: Read> CsvIn<R> {
    /// A table's rows, read as a file's records: the table's names are already ours (a log's
    /// reader applied the column map), times are in seconds, and each row's "line" is its
    /// 1-based index plus one, as if the names were a header. `columns` only tells which
    /// names were mapped, so that a mapped name the command does not read is refused as it
    /// is for a file ([`CsvIn::check_used`]).
    pub fn table(table: Table, columns: &Columns) -> Result<Self> {
        let names = table.names().to_vec();
        let mapped = columns
            .pairs()
            .filter_map(|(ours, _)| {
                let col = names.iter().position(|n| n == ours)?;
                Some((ours.to_string(), col))
            })
            .collect();
        Ok(CsvIn {
            reader: Backend::Table { table, next: 0 },
            labels: names.clone(),
            names,
            delimiter: b',',
            time_unit: TimeUnit::S,
            mapped,
            columns: columns.clone(),
            line_feeds: 0,
            from_first: None,
        })
    }

    /// Opens `input` with fields separated by `delimiter` and reads its header row.
    ///
    /// Fails with [`Error::Empty`] when there is no header, and with [`Error::Header`] when a
    /// name is not UTF-8 or a non-empty name appears twice.
    pub fn new(input: R, delimiter: u8) -> Result<Self> {
        let mut reader = Records::new(LineEnds::new(input), delimiter);
        let mut line_feeds = 0;
        let mut header = Record::default();
        match reader.read(&mut header) {
            Ok(Some(_)) => {}
            Ok(None) => return Err(Error::Empty),
            Err(e) => return Err(read_error(e, reader.source_mut(), &mut line_feeds)),
        }
        if header.len() == 1 && header[0].is_empty() {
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
            reader: Backend::Text(reader),
            labels: names.clone(),
            names,
            delimiter,
            time_unit: TimeUnit::S,
            mapped: Vec::new(),
            columns: Columns::default(),
            line_feeds,
            from_first: None,
        };
        // Rows start counting after the header's own line.
        let start = csv.reader.text().offset();
        csv.line_feeds = csv
            .reader
            .text()
            .source_mut()
            .line_feeds_before(start, csv.line_feeds);
        Ok(csv)
    }

    /// [`CsvIn::new`], then the header read through `columns`: mapped columns take our
    /// names, and times are read in `columns.time_unit`, from `columns.time_origin` (the
    /// time column's cells rewritten as the exact difference to the first).
    pub fn open(input: R, delimiter: u8, columns: &Columns) -> Result<Self> {
        let mut csv = CsvIn::new(input, delimiter)?;
        csv.names = columns.rename(&csv.labels)?;
        csv.time_unit = columns.time_unit;
        csv.mapped = columns
            .pairs()
            .filter_map(|(ours, theirs)| {
                let col = csv.labels.iter().position(|l| l == theirs)?;
                Some((ours.to_string(), col))
            })
            .collect();
        csv.columns = columns.clone();
        if columns.time_origin == TimeOrigin::First {
            csv.from_first = csv.find(TIME).map(|t| (t, FromFirst::default()));
        }
        Ok(csv)
    }

    /// Refuses a column map entry for a column the command does not read (of `used`): a map
    /// that is accepted must not be silently ignored. `reads` names what it reads.
    pub fn check_used(&self, used: &[usize], reads: &str) -> Result<()> {
        match self.mapped.iter().find(|(_, col)| !used.contains(col)) {
            None => Ok(()),
            Some((ours, col)) => Err(Error::map_entry(
                format!("{ours}={}", self.labels[*col]),
                MapProblem::NotReadHere {
                    name: ours.clone(),
                    reads: reads.to_string(),
                },
            )),
        }
    }

    /// The column map and time unit the file was opened with.
    pub fn columns(&self) -> &Columns {
        &self.columns
    }

    /// The trimmed column names, in file order, as commands look them up (after a map).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The column names as the file writes them, in file order.
    pub fn labels(&self) -> &[String] {
        &self.labels
    }

    /// The field delimiter.
    pub fn delimiter(&self) -> u8 {
        self.delimiter
    }

    /// The unit of the time column.
    pub fn time_unit(&self) -> TimeUnit {
        self.time_unit
    }

    /// `missing column …` for `wanted` (our names), with what the command needs and the
    /// column map that would read a likely column of the file.
    pub fn missing(&self, wanted: &[&str], needs: &str) -> Error {
        let list: Vec<String> = wanted.iter().map(|w| format!("'{w}'")).collect();
        let problem = format!("missing column {} ({needs})", list.join(", "));
        missing_error(problem, wanted, &self.names)
    }

    /// The index of column `name`, if the header has it.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Reads the next record into `record`; returns its physical line, or `None` at the end.
    pub fn next_record(&mut self, record: &mut Record) -> Result<Option<u64>> {
        let reader = match &mut self.reader {
            Backend::Text(reader) => reader,
            Backend::Table { table, next } => {
                let row = *next;
                let width = table.names().len();
                if !table.read_row(row, record.numbers_mut(width))? {
                    return Ok(None);
                }
                *next += 1;
                return Ok(Some(row as u64 + 2));
            }
        };
        match reader.read(record) {
            Ok(Some(start)) => {
                self.line_feeds = reader
                    .source_mut()
                    .line_feeds_before(start, self.line_feeds);
                if let Some((t, from_first)) = &mut self.from_first {
                    from_first.shift(record, *t);
                }
                Ok(Some(self.line_feeds + 1))
            }
            Ok(None) => Ok(None),
            Err(e) => Err(read_error(e, reader.source_mut(), &mut self.line_feeds)),
        }
    }
}

/// The crate's error for a failed read: I/O stays I/O (a line over [`MAX_LINE`] excepted),
/// a record of the wrong length names the physical line where it starts.
fn read_error<R>(e: RecordError, ends: &mut LineEnds<R>, line_feeds: &mut u64) -> Error {
    match e {
        RecordError::Io(io) => match io.get_ref().and_then(|e| e.downcast_ref::<LineTooLong>()) {
            Some(long) => Error::Row {
                line: long.line,
                problem: RowProblem::TooLong {
                    mib: MAX_LINE >> 20,
                },
            },
            None => Error::Io(io),
        },
        RecordError::UnequalLengths {
            start,
            expected,
            len,
        } => {
            *line_feeds = ends.line_feeds_before(start, *line_feeds);
            Error::Row {
                line: *line_feeds + 1,
                problem: RowProblem::Fields {
                    fields: len,
                    header: expected,
                },
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::io::records::tests::Chunks;

    /// Every record's line and fields, then the error that stopped the reading, if any.
    type Rows = (Vec<(u64, Vec<Vec<u8>>)>, Option<String>);

    /// The rows of `text` (after its header) as this reader reads them from `chunk`-byte reads.
    fn rows(text: &[u8], delimiter: u8, chunk: usize) -> Rows {
        let mut csv = CsvIn::new(Chunks(text, chunk), delimiter).unwrap();
        let mut record = Record::default();
        let mut out = Vec::new();
        loop {
            match csv.next_record(&mut record) {
                Ok(Some(line)) => out.push((line, record.iter().map(<[u8]>::to_vec).collect())),
                Ok(None) => return (out, None),
                Err(e) => return (out, Some(e.to_string())),
            }
        }
    }

    /// The same as the crate read them before `io::records`: the csv crate over the same
    /// [`LineEnds`], lines told from its record positions, errors mapped as they were.
    fn rows_before(text: &[u8], delimiter: u8) -> Rows {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(false)
            .delimiter(delimiter)
            .buffer_capacity(1 << 16)
            .from_reader(LineEnds::new(text));
        let error = |e: csv::Error, ends: &mut LineEnds<&[u8]>, feeds: &mut u64| {
            let start = e.position().map_or(0, |p| p.byte());
            *feeds = ends.line_feeds_before(start, *feeds);
            match e.into_kind() {
                csv::ErrorKind::UnequalLengths {
                    expected_len, len, ..
                } => format!(
                    "line {}: {len} fields, but the header has {expected_len}",
                    *feeds + 1
                ),
                other => panic!("{other:?}"),
            }
        };
        reader.byte_headers().unwrap();
        let start = reader.position().byte();
        let mut feeds = reader.get_mut().line_feeds_before(start, 0);
        let mut record = csv::ByteRecord::new();
        let mut out = Vec::new();
        loop {
            match reader.read_byte_record(&mut record) {
                Ok(true) => {
                    let start = record.position().map_or(0, |p| p.byte());
                    feeds = reader.get_mut().line_feeds_before(start, feeds);
                    out.push((feeds + 1, record.iter().map(<[u8]>::to_vec).collect()));
                }
                Ok(false) => return (out, None),
                Err(e) => return (out, Some(error(e, reader.get_mut(), &mut feeds))),
            }
        }
    }

    #[test]
    fn blank_lines_split_between_two_reads_still_count() {
        // The reader before io::records said line 3 here when the pipe's first read ended
        // between the two CRs (the csv crate's position is where its search began).
        let text = b"t,x,y,phi\n\r\r1\n";
        for chunk in 1..text.len() {
            let (_, error) = rows(text, b',', chunk);
            assert_eq!(
                error.as_deref(),
                Some("line 4: 1 fields, but the header has 4"),
                "chunk {chunk}"
            );
        }
    }

    proptest::proptest! {
        /// After a header, any text of CR, LF, quotes, delimiters and blank lines gives the
        /// rows, their physical lines and the first error the csv crate gave (read whole;
        /// ours from reads of any size).
        #[test]
        fn rows_lines_and_errors_are_those_of_the_csv_crate(
            body in proptest::collection::vec(
                proptest::sample::select(b"1a ,;\t\r\n\n\r\n\"\xef".to_vec()), 0..300),
            delimiter in proptest::sample::select(b",;\t".to_vec()),
            chunk in 1usize..80,
        ) {
            let d = delimiter as char;
            let text = [format!("t{d}x{d}y\n").as_bytes(), &body].concat();
            proptest::prop_assert_eq!(rows(&text, delimiter, chunk), rows_before(&text, delimiter));
        }
    }

    #[test]
    fn a_bad_row_before_a_long_line_is_the_error_even_after_a_line_of_the_limit() {
        // Line 2 is MAX_LINE bytes (allowed, the buffer grows to twice that), then 1 MiB of
        // rows, one with a field too few, then a line too long: the short row is reported, as
        // the csv crate's 64 KiB reads reported it, not the long line read in the same go.
        let max = MAX_LINE as usize;
        let mut text = b"t,x\n0,".to_vec();
        text.extend(std::iter::repeat_n(b'7', max - 2));
        let mut line = 2;
        while text.len() < 2 * max + 500 {
            line += 1;
            text.extend(format!("\n{line},0").as_bytes());
        }
        text.extend(format!("\n{}\n0,", line + 1).as_bytes());
        text.extend(std::iter::repeat_n(b'8', max + 10));
        text.push(b'\n');
        let (read, error) = rows(&text, b',', usize::MAX);
        assert_eq!(read.len(), line - 1);
        let want = format!("line {}: 1 fields, but the header has 2", line + 1);
        assert_eq!(error, Some(want));
        assert_eq!(rows_before(&text, b',').1, error);
    }

    /// Lines of every record of `text`, read in chunks of `chunk` bytes.
    fn lines(text: &[u8], chunk: usize) -> Vec<u64> {
        let mut csv = CsvIn::new(Chunks(text, chunk), b',').unwrap();
        let mut record = Record::default();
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
        let mut record = Record::default();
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
    fn a_byte_order_mark_before_the_header_is_not_part_of_its_first_name() {
        let csv = CsvIn::new(&b"\xef\xbb\xbft,x\n1,2\n"[..], b',').unwrap();
        assert_eq!(csv.names(), ["t", "x"]);
        assert_eq!(lines(b"\xef\xbb\xbft,x\r\n\r\n1,2\r\n", 2), [3]);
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
