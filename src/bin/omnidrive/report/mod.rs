//! Renderers of the library's reports as text for a person.

pub mod check;
pub mod diff;
pub mod planner;
pub mod retime;
pub mod robot;

pub use check::LimitTable;
pub use diff::DiffText;
pub use planner::{PlannerContext, PlannerLines};
pub use retime::RetimeLine;
pub use robot::RobotReport;

/// Width of a table's name column: the longest name, at least "wheel".
fn name_width<'a>(names: impl Iterator<Item = &'a str>) -> usize {
    names.map(str::len).max().unwrap_or(0).max("wheel".len())
}

pub use omnidrive::io::number;

/// A table's or a summary's number: `decimals` fixed decimals where they show at least one
/// significant digit and the number is below 1e6 (`7.160`, `0.0827`), else 4 significant digits
/// in exponent form (`4.167e-4`, `1.500e17`), so that neither a tiny value reads as 0 nor a
/// huge one as a hundred digits.
pub fn fixed(v: f64, decimals: usize) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (0.1f64.powi(decimals as i32)..1e6).contains(&a) {
        format!("{v:.decimals$}")
    } else {
        format!("{v:.3e}")
    }
}

/// A slowdown factor k ≥ 1 with `decimals` decimals, rounded up: a path run the printed
/// number of times slower keeps its limits too (rounded to nearest, 1.1450070669 printed
/// as 1.145007 is not enough).
pub fn factor_up(k: f64, decimals: usize) -> String {
    let scale = 10f64.powi(decimals as i32);
    let up = (k * scale).ceil() / scale;
    // The division can land a unit in the last place below k·scale's ceiling.
    let up = if up < k { up + 1.0 / scale } else { up };
    fixed(up, decimals)
}

#[cfg(test)]
mod tests {
    use super::{factor_up, fixed, number};

    #[test]
    fn a_slowdown_factor_is_rounded_up() {
        assert_eq!(factor_up(1.1450070669, 6), "1.145008");
        assert_eq!(factor_up(1.0000000001, 6), "1.000001");
        assert_eq!(factor_up(1.198371, 6), "1.198371");
        assert_eq!(factor_up(1.19837, 4), "1.1984");
        for k in [1.1450070669f64, 1.3, 2.0 / 3.0 + 1.0, 1.0 + 1e-12] {
            let printed: f64 = factor_up(k, 6).parse().unwrap();
            assert!(printed >= k, "{k}");
        }
    }

    #[test]
    fn tiny_and_huge_numbers_keep_significant_digits() {
        assert_eq!(fixed(7.16, 3), "7.160");
        assert_eq!(fixed(13.7154, 3), "13.715");
        assert_eq!(fixed(0.0827, 4), "0.0827");
        assert_eq!(fixed(0.0, 3), "0.000");
        assert_eq!(fixed(4.1666e-4, 3), "4.167e-4");
        assert_eq!(fixed(1.5e17, 6), "1.500e17");
        assert_eq!(fixed(-2.0e-9, 4), "-2.000e-9");
        assert_eq!(fixed(999_999.0, 3), "999999.000");
        assert_eq!(fixed(f64::INFINITY, 4), "inf");
    }

    #[test]
    fn numbers_read_as_a_person_writes_them() {
        assert_eq!(number(0.4093440000000001), "0.409344");
        assert_eq!(number(7.805), "7.805");
        assert_eq!(number(12.0), "12");
        assert_eq!(number(9.80665), "9.80665");
        assert_eq!(number(2.5e-7), "2.5e-7");
        assert_eq!(number(-1.23456789e9), "-1.23457e9");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(-0.0000001), "-1e-7");
    }
}
