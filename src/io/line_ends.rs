//! Line ends for the CSV reader: CRLF and CR-only become LF, and the line feeds are
//! counted, so a record's physical line can be told from its byte offset.

use std::collections::VecDeque;
use std::io::{self, Read};

/// The longest line a CSV file may have: a trajectory row is a few dozen bytes, and a file
/// without line ends (/dev/zero) must not grow a record without limit.
pub const MAX_LINE: u64 = 1 << 20;

/// The reader's refusal of a line longer than [`MAX_LINE`], carried through the record reader
/// (`io::records`) as an I/O error and turned back into a located [`Error::Row`].
#[derive(Debug)]
pub(super) struct LineTooLong {
    pub(super) line: u64,
}

impl std::fmt::Display for LineTooLong {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {} is longer than {MAX_LINE} bytes", self.line)
    }
}

impl std::error::Error for LineTooLong {}

/// Hands the record reader LF line endings only (CRLF and a lone CR become LF) and remembers
/// where the line feeds are, so a record's physical line can be told from its byte offset:
/// csv_core itself counts neither blank lines nor CR-only line ends.
pub(super) struct LineEnds<R> {
    inner: R,
    /// The last byte handed out was a CR turned into LF: a following LF is dropped.
    after_cr: bool,
    /// Bytes handed out so far.
    offset: u64,
    /// Offsets of the line feeds handed out and not yet counted; the record reader reads at
    /// most its buffer ahead, so this holds at most one buffer's worth.
    feeds: VecDeque<u64>,
    /// Line feeds handed out so far.
    total_feeds: u64,
    /// Offset just after the last line feed handed out.
    line_start: u64,
}

impl<R> LineEnds<R> {
    pub(super) fn new(inner: R) -> Self {
        LineEnds {
            inner,
            after_cr: false,
            offset: 0,
            feeds: VecDeque::new(),
            total_feeds: 0,
            line_start: 0,
        }
    }

    /// `counted` plus the line feeds not counted yet before the record that the record reader
    /// says starts at byte `start`: those before it, and the blank lines it skipped from
    /// there (line feeds right at `start`, one after another).
    pub(super) fn line_feeds_before(&mut self, mut start: u64, mut counted: u64) -> u64 {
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
