//! Many signals on one clock: the rows are the times of one signal, every other signal is
//! interpolated linearly at those times (angles unwrapped first), or held at its last sample
//! with `hold`; a row outside a signal's time span is dropped at the ends, never extrapolated.

use super::Series;
use crate::error::{Error, LogProblem, Result};
use crate::io::Table;
use crate::io::schema::ANGLES;

/// Whose times are the rows.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Clock {
    /// The first series.
    #[default]
    First,
    /// The series of this signal (as the user mapped it) or of this column of ours.
    Of(String),
}

/// How the signals are put on the clock.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AlignOptions {
    /// Whose times are the rows.
    pub clock: Clock,
    /// Sample-and-hold instead of linear interpolation.
    pub hold: bool,
    /// The turn of an angle in its unit: angles are unwrapped by it before they are
    /// interpolated, and a series of [`Series::radians`] is given in that unit. `None` is 2π
    /// (radians); 360 for degrees.
    pub turn: Option<f64>,
    /// `t` counts from the clock's first sample (a bag's epoch stamps), kept or not, so that
    /// mapping one more signal never shifts the times; not from the log's zero.
    pub from_clock_start: bool,
}

/// Rows of the clock dropped because a signal has no sample around them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Dropped {
    /// The signal.
    pub signal: String,
    /// Rows dropped before its first sample.
    pub start: usize,
    /// Rows dropped after its last sample.
    pub end: usize,
}

/// Signals on one clock.
#[derive(Debug)]
pub struct Aligned {
    /// `t` (seconds) and one column per series, named by our names.
    pub table: Table,
    /// The signal whose times are the rows.
    pub clock: String,
    /// What `t` counts from, ns: the clock's first sample with
    /// [`AlignOptions::from_clock_start`], else 0.
    pub origin: i64,
    /// The rows dropped at the ends, per signal that dropped any.
    pub dropped: Vec<Dropped>,
}

/// Puts `series` on the times of the clock: see the module's documentation.
pub fn align(mut series: Vec<Series>, options: &AlignOptions) -> Result<Aligned> {
    prepare(&mut series, options)?;
    let clock = clock_of(&series, &options.clock)?;
    let clock_series = &series[clock];
    let times = &clock_series.times;
    let (from, to, dropped) = covered(&series, clock)?;
    let rows = &times[from..to];
    let origin = if options.from_clock_start {
        times[0]
    } else {
        0
    };
    let mut names = vec![crate::io::schema::TIME.to_string()];
    let mut columns = vec![
        rows.iter()
            .map(|&t| (t - origin) as f64 / 1e9)
            .collect::<Vec<f64>>(),
    ];
    for s in &series {
        names.push(s.ours.clone());
        columns.push(resample(s, rows, options.hold));
    }
    Ok(Aligned {
        table: Table::new(names, columns),
        clock: clock_series.signal.clone(),
        origin,
        dropped,
    })
}

/// Checks every series ([`check`]), and gives its values in the turn's unit, angles
/// unwrapped: what the values are before they are put on the clock.
pub(super) fn prepare(series: &mut [Series], options: &AlignOptions) -> Result<()> {
    let turn = options.turn.unwrap_or(std::f64::consts::TAU);
    // The unit of plain numbers (a gyro logged in degrees) is the turn's; a rotation's angle
    // is radians by its type, and is given in that unit here so that one unit reads all.
    let per_radian = turn / std::f64::consts::TAU;
    for s in series {
        check(s)?;
        if s.radians && per_radian != 1.0 {
            s.values.iter_mut().for_each(|v| *v *= per_radian);
        }
        if ANGLES.contains(&s.ours.as_str()) {
            unwrap(&mut s.values, turn);
        }
    }
    Ok(())
}

/// The index of the clock's series.
pub(super) fn clock_of(series: &[Series], clock: &Clock) -> Result<usize> {
    let k = match clock {
        Clock::First => 0,
        Clock::Of(name) => series
            .iter()
            .position(|s| &s.signal == name || &s.ours == name)
            .ok_or_else(|| {
                Error::Log(LogProblem::NoClock {
                    clock: name.clone(),
                    mapped: series.iter().map(|s| s.signal.clone()).collect(),
                })
            })?,
    };
    if k >= series.len() {
        return Err(Error::Log(LogProblem::NoClock {
            clock: "(none)".into(),
            mapped: Vec::new(),
        }));
    }
    Ok(k)
}

/// The rows of the clock (`series[clock]`) that every signal covers, a contiguous range
/// `from..to`, and the rows each signal dropped at the ends; refused when none is left.
pub(super) fn covered(series: &[Series], clock: usize) -> Result<(usize, usize, Vec<Dropped>)> {
    let times = &series[clock].times;
    let (mut from, mut to) = (0, times.len());
    // The signals that set the range's start and end, for the message when it is empty.
    let (mut late, mut early) = (clock, clock);
    let mut dropped = Vec::new();
    for (k, s) in series.iter().enumerate() {
        let (first, last) = (s.times[0], s.times[s.times.len() - 1]);
        let start = times.partition_point(|&t| t < first);
        let end = times.len() - times.partition_point(|&t| t <= last);
        if start > 0 || end > 0 {
            dropped.push(Dropped {
                signal: s.signal.clone(),
                start,
                end,
            });
        }
        if start >= from {
            (from, late) = (start, k);
        }
        if times.len() - end <= to {
            (to, early) = (times.len() - end, k);
        }
    }
    if from < to {
        return Ok((from, to, dropped));
    }
    // One signal alone may miss every row; else two miss each other.
    let alone = series.iter().position(|s| {
        times.partition_point(|&t| t < s.times[0])
            >= times.partition_point(|&t| t <= s.times[s.times.len() - 1])
    });
    let (late, early) = alone.map_or((late, early), |k| (k, k));
    Err(Error::Log(LogProblem::NoOverlap {
        clock: series[clock].signal.clone(),
        late: series[late].signal.clone(),
        early: series[early].signal.clone(),
    }))
}

/// Refuses a series without samples, with a repeated time or a value that is not finite.
fn check(s: &Series) -> Result<()> {
    if s.times.is_empty() {
        return Err(Error::Log(LogProblem::NoSamples {
            signal: s.signal.clone(),
        }));
    }
    if let Some(w) = s.times.windows(2).find(|w| w[1] <= w[0]) {
        return Err(Error::Log(LogProblem::RepeatedTime {
            signal: s.signal.clone(),
            t: w[1],
        }));
    }
    if let Some((t, v)) = s.times.iter().zip(&s.values).find(|(_, v)| !v.is_finite()) {
        return Err(Error::Log(LogProblem::NotFinite {
            signal: s.signal.clone(),
            t: *t,
            value: *v,
        }));
    }
    Ok(())
}

/// Makes an angle continuous: each step is taken the short way round.
fn unwrap(values: &mut [f64], turn: f64) {
    let mut offset = 0.0;
    let mut previous = match values.first() {
        Some(&v) => v,
        None => return,
    };
    for v in values.iter_mut().skip(1) {
        let raw = *v;
        let step = raw - previous;
        offset -= turn * (step / turn).round();
        previous = raw;
        *v = raw + offset;
    }
}

/// The values of `s` at `rows` (every row within its span): linear between the samples
/// around a row (a sample's own value at its time), or the last sample's at or before it.
pub(super) fn resample(s: &Series, rows: &[i64], hold: bool) -> Vec<f64> {
    let mut out = Vec::with_capacity(rows.len());
    // Index of the last sample at or before the row (the rows increase).
    let mut k = 0;
    for &t in rows {
        while k + 1 < s.times.len() && s.times[k + 1] <= t {
            k += 1;
        }
        let (t0, v0) = (s.times[k], s.values[k]);
        if hold || t == t0 || k + 1 == s.times.len() {
            out.push(v0);
            continue;
        }
        let (t1, v1) = (s.times[k + 1], s.values[k + 1]);
        let f = (t - t0) as f64 / (t1 - t0) as f64;
        out.push(v0 + (v1 - v0) * f);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(ours: &str, times: &[i64], values: &[f64]) -> Series {
        Series {
            ours: ours.into(),
            signal: format!("/{ours}"),
            times: times.to_vec(),
            values: values.to_vec(),
            radians: false,
        }
    }

    fn column<'a>(a: &'a Aligned, name: &str) -> &'a [f64] {
        let k = a.table.names().iter().position(|n| n == name).unwrap();
        &a.table.columns()[k]
    }

    #[test]
    fn the_clocks_rows_take_the_others_interpolated_and_drop_the_ends() {
        let clock = series("pos_a", &[0, 10, 20, 30, 40], &[0.0, 1.0, 2.0, 3.0, 4.0]);
        let gyro = series("gyro", &[5, 25, 35], &[1.0, 3.0, 2.0]);
        let a = align(vec![clock, gyro], &AlignOptions::default()).unwrap();
        assert_eq!(a.table.names(), ["t", "pos_a", "gyro"]);
        assert_eq!(column(&a, "t"), [10e-9, 20e-9, 30e-9]);
        assert_eq!(column(&a, "pos_a"), [1.0, 2.0, 3.0]);
        assert_eq!(column(&a, "gyro"), [1.5, 2.5, 2.5]);
        assert_eq!(
            a.dropped,
            [Dropped {
                signal: "/gyro".into(),
                start: 1,
                end: 1
            }]
        );
        assert_eq!((a.clock.as_str(), a.origin), ("/pos_a", 0));
        let held = AlignOptions {
            hold: true,
            from_clock_start: true,
            ..AlignOptions::default()
        };
        let clock = series("pos_a", &[0, 10, 20, 30, 40], &[0.0, 1.0, 2.0, 3.0, 4.0]);
        let gyro = series("gyro", &[5, 25, 35], &[1.0, 3.0, 2.0]);
        let a = align(vec![clock, gyro], &held).unwrap();
        assert_eq!(column(&a, "gyro"), [1.0, 1.0, 3.0]);
        assert_eq!(column(&a, "t"), [10e-9, 20e-9, 30e-9]);
        assert_eq!(a.origin, 0);
    }

    #[test]
    fn another_signal_can_be_the_clock_by_its_name_or_ours() {
        let make = || {
            vec![
                series("pos_a", &[0, 10, 20], &[0.0, 1.0, 2.0]),
                series("gyro", &[5, 15], &[0.0, 1.0]),
            ]
        };
        for name in ["gyro", "/gyro"] {
            let options = AlignOptions {
                clock: Clock::Of(name.into()),
                ..AlignOptions::default()
            };
            let a = align(make(), &options).unwrap();
            assert_eq!(column(&a, "pos_a"), [0.5, 1.5]);
        }
        let options = AlignOptions {
            clock: Clock::Of("/imu".into()),
            ..AlignOptions::default()
        };
        let e = align(make(), &options).unwrap_err().to_string();
        assert_eq!(
            e,
            "--clock /imu: not a mapped signal (mapped: /pos_a, /gyro)"
        );
    }

    #[test]
    fn angles_are_unwrapped_before_they_are_interpolated() {
        // From just below +π to just above −π is a small step the short way round.
        let clock = series("x", &[0, 10, 20], &[0.0; 3]);
        let phi = series("phi", &[0, 20], &[3.1, -3.1]);
        let a = align(vec![clock, phi], &AlignOptions::default()).unwrap();
        let mid = column(&a, "phi")[1];
        assert!((mid - std::f64::consts::PI).abs() < 1e-12, "{mid}");
        // In degrees the turn is 360.
        let clock = series("x", &[0, 10, 20], &[0.0; 3]);
        let gyro = series("gyro", &[0, 20], &[179.0, -179.0]);
        let degrees = AlignOptions {
            turn: Some(360.0),
            ..AlignOptions::default()
        };
        let a = align(vec![clock, gyro], &degrees).unwrap();
        assert_eq!(column(&a, "gyro"), [179.0, 180.0, 181.0]);
        // A rotation's angle is radians by its type: given in degrees for a turn of 360.
        let clock = series("x", &[0, 10], &[0.0; 2]);
        let mut rotation = series("phi", &[0, 10], &[std::f64::consts::FRAC_PI_2, 1.0]);
        rotation.radians = true;
        let a = align(vec![clock, rotation], &degrees).unwrap();
        assert_eq!(column(&a, "phi"), [90.0, 1f64.to_degrees()]);
        // Not an angle: kept as it is.
        let clock = series("x", &[0, 10, 20], &[0.0; 3]);
        let y = series("y", &[0, 20], &[3.1, -3.1]);
        let a = align(vec![clock, y], &AlignOptions::default()).unwrap();
        assert!(column(&a, "y")[1].abs() < 1e-12);
    }

    #[test]
    fn bad_signals_are_refused_by_name_and_time() {
        let cases = [
            (series("x", &[], &[]), "'/x' has no samples"),
            (
                series("x", &[0, 1_500_000_000, 1_500_000_000], &[0.0; 3]),
                "'/x' has two samples at the same time, 1.5 s",
            ),
            (
                series("x", &[0, 2_000_000_000], &[0.0, f64::NAN]),
                "'/x' at 2 s: NaN is not a finite number",
            ),
        ];
        for (s, says) in cases {
            let e = align(vec![s], &AlignOptions::default()).unwrap_err();
            assert_eq!(e.to_string(), says);
            assert!(e.is_bad_input());
        }
        let early = series("x", &[0, 1], &[0.0; 2]);
        let late = series("y", &[5, 6], &[0.0; 2]);
        let e = align(vec![early, late], &AlignOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "no time of the clock '/x' lies within the samples of '/y'"
        );
        // Each covers half of the clock's rows, and the two halves do not meet.
        let clock = series("x", &[0, 10, 20, 30], &[0.0; 4]);
        let a = series("y", &[0, 12], &[0.0; 2]);
        let b = series("phi", &[18, 30], &[0.0; 2]);
        let e = align(vec![clock, a, b], &AlignOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "no time of the clock '/x' lies within the samples of both '/y' and '/phi' \
             ('/phi' starts after the last row that '/y' covers)"
        );
    }

    proptest::proptest! {
        /// A signal linear in time is read back on any clock as that line, at exactly the rows
        /// inside its span; the clock's own values pass unchanged.
        #[test]
        fn a_line_is_interpolated_as_itself_on_the_rows_it_spans(
            clock_steps in proptest::collection::vec(1i64..1_000_000, 2..60),
            other_steps in proptest::collection::vec(1i64..1_000_000, 2..60),
            start in -5_000_000i64..5_000_000,
            slope in -10.0f64..10.0,
        ) {
            let times = |steps: &[i64], at: i64| -> Vec<i64> {
                steps.iter().scan(at, |t, d| { *t += d; Some(*t) }).collect()
            };
            let clock_times = times(&clock_steps, 0);
            let other_times = times(&other_steps, start);
            let line = |t: i64| 0.25 + slope * t as f64 * 1e-6;
            let clock_values: Vec<f64> = clock_times.iter().map(|&t| t as f64).collect();
            let other_values: Vec<f64> = other_times.iter().map(|&t| line(t)).collect();
            let inside: Vec<i64> = clock_times.iter().copied()
                .filter(|t| (other_times[0]..=other_times[other_times.len() - 1]).contains(t))
                .collect();
            let result = align(
                vec![series("x", &clock_times, &clock_values), series("y", &other_times, &other_values)],
                &AlignOptions::default(),
            );
            if inside.is_empty() {
                proptest::prop_assert!(result.is_err());
                return Ok(());
            }
            let a = result.unwrap();
            let kept: Vec<f64> = inside.iter().map(|&t| t as f64).collect();
            proptest::prop_assert_eq!(column(&a, "x"), &kept[..]);
            for (&t, &v) in inside.iter().zip(column(&a, "y")) {
                proptest::prop_assert!((v - line(t)).abs() <= 1e-9 * (1.0 + line(t).abs()), "{} vs {}", v, line(t));
            }
            let dropped: usize = a.dropped.iter().map(|d| d.start + d.end).sum();
            proptest::prop_assert_eq!(dropped, clock_times.len() - inside.len());
        }
    }
}
