//! Numbers as a person reads them in a message or a table.

/// A number as a person writes it: at most 6 significant digits, no trailing zeros, plain
/// between 1e-4 and 1e6 and in exponent form outside (`0.409344`, `7.805`, `2.5e-7`).
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { v.to_string() };
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        let text = format!("{v:.decimals$}");
        let text = if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.')
        } else {
            &text
        };
        if text == "-0" {
            "0".into()
        } else {
            text.to_string()
        }
    } else {
        let text = format!("{v:.5e}");
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exponent}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn six_significant_digits_without_trailing_zeros() {
        assert_eq!(number(0.4093441), "0.409344");
        assert_eq!(number(7.805), "7.805");
        assert_eq!(number(2.5e-7), "2.5e-7");
        assert_eq!(number(1.5e17), "1.5e17");
        assert_eq!(number(-0.0000001), "-1e-7");
        assert_eq!(number(-0.0001), "-0.0001");
        assert_eq!((number(0.0), number(-0.0)), ("0".into(), "0".into()));
    }
}
