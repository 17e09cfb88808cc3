//! Writing the output CSV (SPEC 4.3): one reused line buffer, shortest round-trip numbers.

use std::io::{self, Write};

/// Writes rows of numbers, formatted the same way every time.
pub struct RowWriter<W: Write> {
    out: W,
    line: Vec<u8>,
    ryu: ryu::Buffer,
    precision: Option<usize>,
}

impl<W: Write> RowWriter<W> {
    /// A writer of shortest round-trip numbers, or of `precision` decimals when given.
    pub fn new(out: W, precision: Option<usize>) -> Self {
        RowWriter {
            out,
            line: Vec::with_capacity(256),
            ryu: ryu::Buffer::new(),
            precision,
        }
    }

    /// Writes the header row, quoting names as CSV requires.
    pub fn header(&mut self, names: &[String]) -> io::Result<()> {
        let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
        w.write_record(names).map_err(io::Error::other)?;
        let bytes = w
            .into_inner()
            .map_err(|e| io::Error::other(e.to_string()))?;
        self.out.write_all(&bytes)
    }

    /// Writes one row of finite numbers.
    pub fn row(&mut self, values: &[f64]) -> io::Result<()> {
        self.line.clear();
        for (k, &v) in values.iter().enumerate() {
            if k > 0 {
                self.line.push(b',');
            }
            match self.precision {
                None => self
                    .line
                    .extend_from_slice(self.ryu.format_finite(v).as_bytes()),
                Some(p) => write!(self.line, "{v:.p$}")?,
            }
        }
        self.line.push(b'\n');
        self.out.write_all(&self.line)
    }

    /// Flushes and returns the underlying writer.
    pub fn finish(mut self) -> io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_shortest_round_trip() {
        let mut w = RowWriter::new(Vec::new(), None);
        w.header(&["t".into(), "omega_a,b".into()]).unwrap();
        w.row(&[0.1, 1.0 / 3.0]).unwrap();
        w.row(&[1e-300, -2.5]).unwrap();
        let text = String::from_utf8(w.finish().unwrap()).unwrap();
        assert_eq!(
            text,
            "t,\"omega_a,b\"\n0.1,0.3333333333333333\n1e-300,-2.5\n"
        );
        for field in text.lines().skip(1).flat_map(|l| l.split(',')) {
            let x: f64 = field.parse().unwrap();
            assert_eq!(ryu::Buffer::new().format_finite(x), field);
        }
    }

    #[test]
    fn precision_gives_fixed_decimals() {
        let mut w = RowWriter::new(Vec::new(), Some(3));
        w.row(&[0.1, -2.0, 12345.6789]).unwrap();
        assert_eq!(w.finish().unwrap(), b"0.100,-2.000,12345.679\n");
    }
}
