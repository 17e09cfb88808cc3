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
    /// Two, used in turn: see [`RowWriter::shortest`].
    zmij: [zmij::Buffer; 2],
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

/// Appends `text`, zmij's of `v`, in ryu's form: the `+` of a positive exponent dropped.
#[inline]
fn push_text(buf: &mut Vec<u8>, text: &[u8], v: f64) {
    if v.abs() >= 1e16 {
        buf.extend(text.iter().filter(|&&b| b != b'+'));
    } else {
        push_short(buf, text);
    }
}

/// Appends `text` (at most 24 bytes, a number's) to `buf` by 8-byte words, the last one
/// overlapping: a few moves instead of a call of `memcpy` for each number.
#[inline]
fn push_short(buf: &mut Vec<u8>, text: &[u8]) {
    let n = text.len();
    if !(8..=24).contains(&n) {
        buf.extend_from_slice(text);
        return;
    }
    buf.reserve(n);
    let start = buf.len();
    // SAFETY: `reserve` made room for `n` more bytes; every word read lies inside `text`
    // (8 <= n) and every word written inside the `n` bytes after `start`, which are all
    // written (the words cover 0..n) before the length takes them in.
    unsafe {
        let src = text.as_ptr();
        let dst = buf.as_mut_ptr().add(start);
        std::ptr::copy_nonoverlapping(src, dst, 8);
        if n > 16 {
            std::ptr::copy_nonoverlapping(src.add(8), dst.add(8), 8);
        }
        std::ptr::copy_nonoverlapping(src.add(n - 8), dst.add(n - 8), 8);
        buf.set_len(start + n);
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
            zmij: [zmij::Buffer::new(), zmij::Buffer::new()],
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
        match self.precision {
            None => self.shortest(values),
            Some(p) => {
                for (k, &v) in values.iter().enumerate() {
                    if k > 0 {
                        self.buf.push(self.delimiter);
                    }
                    push_fixed(&mut self.buf, v, p);
                }
            }
        }
        self.buf.push(b'\n');
        if self.buf.len() >= BLOCK {
            self.out.write_all(&self.buf)?;
            self.buf.clear();
        }
        Ok(())
    }

    /// The numbers of a row in shortest form, with their delimiters. Each number's text is
    /// appended after the next one is formatted (in the other buffer): read at once, the
    /// bytes zmij has just stored made the copy wait for the stores (a fifth of the
    /// odometry thread's time went to that copy).
    #[inline]
    fn shortest(&mut self, values: &[f64]) {
        let [a, b] = &mut self.zmij;
        let (buf, delimiter) = (&mut self.buf, self.delimiter);
        let mut waiting: Option<(&[u8], f64)> = None;
        let pairs = values.chunks_exact(2);
        let last = pairs.remainder().first();
        for pair in pairs {
            let text = a.format_finite(pair[0]).as_bytes();
            if let Some((before, v)) = waiting {
                push_text(buf, before, v);
                buf.push(delimiter);
            }
            let (first, v) = (text, pair[0]);
            let text = b.format_finite(pair[1]).as_bytes();
            push_text(buf, first, v);
            buf.push(delimiter);
            waiting = Some((text, pair[1]));
        }
        if let Some(&v) = last {
            let text = a.format_finite(v).as_bytes();
            if let Some((before, v)) = waiting {
                push_text(buf, before, v);
                buf.push(delimiter);
            }
            waiting = Some((text, v));
        }
        if let Some((text, v)) = waiting {
            push_text(buf, text, v);
        }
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

    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// Rows of every width up to 9, of any finite numbers (any bit pattern): each field is
        /// ryu's shortest text of its number, the fields in order; each number's text is
        /// appended after the next one's is formatted, and that changes nothing.
        #[test]
        fn rows_of_any_width_are_ryus_texts(
            rows in proptest::collection::vec(
                proptest::collection::vec(
                    any::<u64>()
                        .prop_map(f64::from_bits)
                        .prop_filter("finite", |v| v.is_finite()),
                    0..10),
                0..20),
        ) {
            let (got, want) = written_and_ryus(&rows);
            prop_assert_eq!(got, want);
        }
    }

    /// Numbers whose shortest texts are odd: signed zeros, subnormals, the extremes, both sides
    /// of 1e16 (where ryu's exponents start), texts of 1 to 24 bytes.
    const ODD: [f64; 24] = [
        0.0,
        -0.0,
        5e-324,
        -5e-324,
        2.2250738585072014e-308,
        2.225073858507201e-308,
        f64::MAX,
        f64::MIN,
        1e16,
        -1e16,
        9999999999999998.0,
        999999999999999.9,
        1e15,
        123456789012345680.0,
        1e21,
        1e22,
        1e23,
        -1.2345678901234567e-300,
        1e-7,
        0.1,
        1.0 / 3.0,
        -2.5,
        7.0,
        f64::EPSILON,
    ];

    /// `rows` written by a RowWriter (shortest form, `;`) and as ryu's texts joined.
    fn written_and_ryus(rows: &[Vec<f64>]) -> (String, String) {
        let mut w = RowWriter::new(Vec::new(), None, b';');
        let mut want = String::new();
        for row in rows {
            w.row(row).unwrap();
            let fields: Vec<String> = row
                .iter()
                .map(|&v| ryu::Buffer::new().format_finite(v).to_owned())
                .collect();
            want.push_str(&fields.join(";"));
            want.push('\n');
        }
        (String::from_utf8(w.finish().unwrap()).unwrap(), want)
    }

    /// Rows of every width from 0 to 30 of the odd numbers, each starting at another of them:
    /// every field ryu's text, in order (the previous number's text appended after the next
    /// one is formatted, in the other buffer).
    #[test]
    fn rows_of_odd_numbers_are_ryus_texts() {
        let rows: Vec<Vec<f64>> = (0..=30)
            .flat_map(|width| {
                (0..ODD.len())
                    .map(move |shift| (0..width).map(|k| ODD[(k + shift) % ODD.len()]).collect())
            })
            .collect();
        let (got, want) = written_and_ryus(&rows);
        assert_eq!(got, want);
    }

    /// A row far longer than the writer's block (its buffer grows inside the row), then many
    /// short rows across several blocks: the same bytes as ryu's.
    #[test]
    fn a_row_longer_than_a_block_and_rows_across_blocks() {
        let long: Vec<f64> = (0..30_000)
            .map(|k| ODD[k % ODD.len()] * (k as f64 + 0.5))
            .collect();
        let mut rows = vec![long];
        rows.extend((0..20_000).map(|k| vec![k as f64 * 1.1e-3, -(k as f64), 1e17 + k as f64]));
        let (got, want) = written_and_ryus(&rows);
        assert!(got.len() > 1 << 17);
        assert_eq!(got, want);
    }

    /// Every length a number's text can have, after every length of what is already in the
    /// buffer: the bytes appended are the text's, nothing else moves.
    #[test]
    fn short_texts_are_appended_whole() {
        let source: Vec<u8> = (b'a'..=b'z').collect();
        for before in 0..40 {
            for n in 0..=24 {
                let mut buf: Vec<u8> = source.iter().cycle().take(before).copied().collect();
                buf.shrink_to_fit();
                let mut want = buf.clone();
                push_short(&mut buf, &source[..n]);
                want.extend_from_slice(&source[..n]);
                assert_eq!(buf, want, "{before} bytes before, {n} appended");
            }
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
