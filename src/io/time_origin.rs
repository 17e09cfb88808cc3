//! Times counted from the file's first time (`Columns::time_origin`), subtracted exactly.
//!
//! A ROS stamp in epoch nanoseconds (1.7e18) has 19 digits, and a double keeps 16: parsed
//! first and subtracted after, steps of 10 ms come out as 0.009999872 or 0.010000128 s. So
//! the subtraction is done on the cell's decimal text, as a 128-bit integer mantissa and a
//! power of ten, before the time unit divides it; the difference, a few digits long, is then
//! written back into the cell and read as any time is. Decimal seconds (`1700000000.010`) are
//! exact the same way.

use super::records::Record;

/// A decimal number `mantissa`·10^`exponent`, exactly as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Decimal {
    mantissa: i128,
    exponent: i32,
}

impl Decimal {
    /// Parses `[+-]digits[.digits][(e|E)[+-]digits]`; `None` for anything else (a cell that is
    /// not a plain decimal is left for the number parser to judge) or more than 38 digits.
    fn parse(text: &[u8]) -> Option<Decimal> {
        let text = text.trim_ascii();
        let (negative, rest) = match text.split_first() {
            Some((b'-', rest)) => (true, rest),
            Some((b'+', rest)) => (false, rest),
            _ => (false, text),
        };
        let (number, exp) = match rest.iter().position(|&b| b == b'e' || b == b'E') {
            Some(at) => (&rest[..at], Some(&rest[at + 1..])),
            None => (rest, None),
        };
        let (whole, fraction) = match number.iter().position(|&b| b == b'.') {
            Some(at) => (&number[..at], &number[at + 1..]),
            None => (number, &number[number.len()..]),
        };
        if whole.is_empty() && fraction.is_empty() {
            return None;
        }
        let mut mantissa: i128 = 0;
        for &b in whole.iter().chain(fraction) {
            if !b.is_ascii_digit() {
                return None;
            }
            mantissa = mantissa
                .checked_mul(10)?
                .checked_add(i128::from(b - b'0'))?;
        }
        let mut exponent = -i32::try_from(fraction.len()).ok()?;
        if let Some(exp) = exp {
            let exp = std::str::from_utf8(exp).ok()?;
            exponent = exponent.checked_add(exp.parse::<i32>().ok()?)?;
        }
        Some(Decimal {
            mantissa: if negative { -mantissa } else { mantissa },
            exponent,
        })
    }

    /// `self − origin`, exactly, when both fit one 128-bit mantissa at the finer exponent.
    fn minus(self, origin: Decimal) -> Option<Decimal> {
        let exponent = self.exponent.min(origin.exponent);
        let scale = |d: Decimal| -> Option<i128> {
            let up = u32::try_from(d.exponent - exponent).ok()?;
            d.mantissa.checked_mul(10i128.checked_pow(up)?)
        };
        Some(Decimal {
            mantissa: scale(self)?.checked_sub(scale(origin)?)?,
            exponent,
        })
    }
}

/// The state of counting a file's times from its first: the first time, once read.
#[derive(Debug, Default)]
pub(crate) struct FromFirst {
    origin: Option<Decimal>,
    /// The text of a shifted cell (reused).
    text: String,
}

impl FromFirst {
    /// Rewrites field `k` of `record` as its time since the first time read (itself, the
    /// first time it is called with a plain decimal). A cell that is not a plain decimal is
    /// left as it is, to be reported where it is parsed; a difference beyond 128 bits falls
    /// back to doubles.
    pub(crate) fn shift(&mut self, record: &mut Record, k: usize) {
        let Some(t) = record.get(k).and_then(Decimal::parse) else {
            return;
        };
        let origin = *self.origin.get_or_insert(t);
        self.text.clear();
        use std::fmt::Write;
        // Infallible: writing to a String.
        let _ = match t.minus(origin) {
            Some(d) => write!(self.text, "{}e{}", d.mantissa, d.exponent),
            None => write!(self.text, "{:?}", value(t) - value(origin)),
        };
        record.replace(k, self.text.as_bytes());
    }
}

/// A decimal as the nearest double (the slow way: only where 128 bits do not hold the
/// difference).
fn value(d: Decimal) -> f64 {
    format!("{}e{}", d.mantissa, d.exponent)
        .parse()
        .unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shifted(cells: &[&str]) -> Vec<String> {
        let mut from = FromFirst::default();
        cells
            .iter()
            .map(|c| {
                let mut r = Record::from_fields(&["a", c, "b"]);
                from.shift(&mut r, 1);
                assert_eq!((&r[0], &r[2]), (&b"a"[..], &b"b"[..]), "{c}");
                String::from_utf8(r[1].to_vec()).unwrap()
            })
            .collect()
    }

    #[test]
    fn epoch_nanoseconds_are_subtracted_as_integers() {
        let got = shifted(&[
            "1700000000000000000",
            "1700000000010000000",
            " 1700000000020000001 ",
        ]);
        assert_eq!(got, ["0e0", "10000000e0", "20000001e0"]);
        let got = shifted(&["1700000000.000", "1700000000.01", "1.70000000002e9"]);
        assert_eq!(got, ["0e-3", "10e-3", "20e-3"]);
        assert_eq!("10e-3".parse::<f64>().unwrap(), 0.01);
    }

    #[test]
    fn cells_that_are_not_plain_decimals_are_left_alone() {
        let got = shifted(&["x", "5", "nan", "inf", "", "-", "1e", "7.5", "-1.5e1"]);
        assert_eq!(
            got,
            ["x", "0e0", "nan", "inf", "", "-", "1e", "25e-1", "-20e0"]
        );
        // Beyond 128 bits: doubles.
        let got = shifted(&["1e-30", "1e20"]);
        assert_eq!(got, ["0e-30", "1e20"]);
    }
}
