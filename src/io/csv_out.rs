//! Writing the output CSV (SPEC 4.3): one reused buffer, shortest round-trip numbers.
//!
//! Formatting floats is most of the cost of a conversion, so numbers go straight into one
//! buffer that is handed to the writer in large blocks. zmij produces the same shortest
//! round-trip text as ryu (checked on 2·10⁷ values, see BENCHMARKS.md) except that it writes
//! `e+` for positive exponents, which is mended to ryu's `e` so the output does not depend on
//! the formatter.

use std::io::{self, Write};

/// Bytes gathered before they are handed to the underlying writer.
const BLOCK: usize = 1 << 16;

/// Writes rows of numbers, formatted the same way every time.
pub struct RowWriter<W: Write> {
    out: W,
    buf: Vec<u8>,
    zmij: zmij::Buffer,
    precision: Option<usize>,
    delimiter: u8,
}

/// Refuses a row of results holding an infinity or a NaN, naming its first such column
/// (`columns` name the values in order) and what it suggests.
pub fn finite_row<S: AsRef<str>>(
    values: &[f64],
    columns: &[S],
    line: u64,
    suspect: crate::error::Suspect,
) -> crate::error::Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(k) => Err(crate::error::Error::Row {
            line,
            problem: crate::error::RowProblem::NotFinite {
                column: columns[k].as_ref().to_string(),
                value: values[k],
                suspect,
            },
        }),
    }
}

/// Appends the shortest round-trip form of a finite `v` to `buf`.
#[inline]
pub fn push_shortest(buf: &mut Vec<u8>, fmt: &mut zmij::Buffer, v: f64) {
    let text = fmt.format_finite(v).as_bytes();
    if v.abs() >= 1e16 {
        buf.extend(text.iter().filter(|&&b| b != b'+'));
    } else {
        buf.extend_from_slice(text);
    }
}

/// Appends `v` with `decimals` decimals; a value that rounds to zero is written without a
/// sign (`0.000`, never `-0.000`).
fn push_fixed(buf: &mut Vec<u8>, v: f64, decimals: usize) {
    let start = buf.len();
    let _ = write!(buf, "{v:.decimals$}");
    if buf[start] == b'-' && buf[start + 1..].iter().all(|&b| b == b'0' || b == b'.') {
        buf.remove(start);
    }
}

impl<W: Write> RowWriter<W> {
    /// A writer of shortest round-trip numbers, or of `precision` decimals when given,
    /// separated by `delimiter`.
    pub fn new(out: W, precision: Option<usize>, delimiter: u8) -> Self {
        RowWriter {
            out,
            buf: Vec::with_capacity(BLOCK + 1024),
            zmij: zmij::Buffer::new(),
            precision,
            delimiter,
        }
    }

    /// Writes the header row, quoting names as CSV requires.
    pub fn header(&mut self, names: &[String]) -> io::Result<()> {
        let mut w = csv::WriterBuilder::new()
            .delimiter(self.delimiter)
            .from_writer(Vec::new());
        w.write_record(names).map_err(io::Error::other)?;
        let bytes = w
            .into_inner()
            .map_err(|e| io::Error::other(e.to_string()))?;
        self.buf.extend_from_slice(&bytes);
        Ok(())
    }

    /// Writes one row of finite numbers.
    pub fn row(&mut self, values: &[f64]) -> io::Result<()> {
        for (k, &v) in values.iter().enumerate() {
            if k > 0 {
                self.buf.push(self.delimiter);
            }
            match self.precision {
                None => push_shortest(&mut self.buf, &mut self.zmij, v),
                Some(p) => push_fixed(&mut self.buf, v, p),
            }
        }
        self.buf.push(b'\n');
        if self.buf.len() >= BLOCK {
            self.out.write_all(&self.buf)?;
            self.buf.clear();
        }
        Ok(())
    }

    /// Writes what is left, flushes, and returns the underlying writer.
    pub fn finish(mut self) -> io::Result<W> {
        self.out.write_all(&self.buf)?;
        self.out.flush()?;
        Ok(self.out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_shortest_round_trip() {
        let mut w = RowWriter::new(Vec::new(), None, b',');
        w.header(&["t".into(), "omega_a,b".into()]).unwrap();
        w.row(&[0.1, 1.0 / 3.0]).unwrap();
        w.row(&[1e-300, -2.5]).unwrap();
        w.row(&[-6.5360773422516504e16, 1e300]).unwrap();
        let text = String::from_utf8(w.finish().unwrap()).unwrap();
        assert_eq!(
            text,
            "t,\"omega_a,b\"\n0.1,0.3333333333333333\n1e-300,-2.5\n-6.5360773422516504e16,1e300\n"
        );
        for field in text.lines().skip(1).flat_map(|l| l.split(',')) {
            let x: f64 = field.parse().unwrap();
            assert_eq!(ryu::Buffer::new().format_finite(x), field);
        }
    }

    #[test]
    fn precision_gives_fixed_decimals() {
        let mut w = RowWriter::new(Vec::new(), Some(3), b',');
        w.row(&[0.1, -2.0, 12345.6789]).unwrap();
        w.row(&[-0.0004, -0.0, -0.00049, -0.0006]).unwrap();
        assert_eq!(
            w.finish().unwrap(),
            b"0.100,-2.000,12345.679\n0.000,0.000,0.000,-0.001\n"
        );
    }
}
