//! The suggestion of a column map (and time unit, heading unit) when a column we need is
//! missing but a likely one is there: file names are compared without case, spaces or
//! punctuation, and without a trailing unit word.

use super::TimeUnit;
use super::schema::{POSITION_PREFIX, WHEEL_PREFIXES as PREFIXES, WheelGroup};
use crate::error::{Error, HeaderHint, MapSuggestion};

/// The header error for a `problem` about the columns `missing` (our names), with the
/// column map that would read likely columns of `header` when there are some.
pub(crate) fn missing_error(problem: String, missing: &[&str], header: &[String]) -> Error {
    Error::Header {
        problem,
        hints: suggest(missing, header)
            .map(HeaderHint::Map)
            .into_iter()
            .collect(),
    }
}

/// Names files use for our columns (compared without case), besides our own.
fn aliases(wanted: &str) -> &'static [&'static str] {
    match wanted {
        "t" => &[
            "time",
            "timestamp",
            "stamp",
            "time_s",
            "seconds",
            "sec",
            "secs",
            "t_s",
            "time_ms",
            "t_ms",
            "timestamp_ms",
            "time_us",
            "timestamp_us",
            "time_ns",
            "timestamp_ns",
        ],
        "x" => &["pos_x", "position_x", "x_m", "px", "pose_x"],
        "y" => &["pos_y", "position_y", "y_m", "py", "pose_y"],
        "phi" => &[
            "yaw_deg",
            "yaw_rad",
            "heading_deg",
            "heading_rad",
            "theta_deg",
            "theta_rad",
            "rotation",
            "rot",
            "angle",
            "pose_yaw",
            "orientation",
        ],
        "vx" => &["vel_x", "v_x", "velocity_x", "xdot", "x_dot"],
        "vy" => &["vel_y", "v_y", "velocity_y", "ydot", "y_dot"],
        "omega" => &[
            "w",
            "wz",
            "omega_z",
            "yaw_rate",
            "angular_velocity",
            "angular_z",
            "vyaw",
            "vtheta",
            "phidot",
            "phi_dot",
        ],
        "vx_body" => &["vx_robot", "forward", "vel_forward"],
        "vy_body" => &["vy_robot", "strafe", "vel_strafe", "left"],
        "gyro" => &[
            "gyro_yaw",
            "gyro_angle",
            "gyro_deg",
            "gyro_rad",
            "imu_yaw",
            "imu_heading",
            "yaw_gyro",
            "navx",
        ],
        _ => &[],
    }
}

/// Whether `lower` (a file's column name, lower case) likely holds the wheel column `wanted`
/// (`pos_<wheel>` or `omega_<wheel>`): the wheel's name with a word for an angle or a rate.
fn wheel_alias(wanted: &str, lower: &str) -> bool {
    let (wheel, words): (&str, &[&str]) = if let Some(w) = wanted.strip_prefix(POSITION_PREFIX) {
        (w, &["pos", "position", "rad", "enc", "encoder", "angle"])
    } else if let Some(w) = WheelGroup::Omega.wheel_of(wanted) {
        (w, &["vel", "velocity", "speed", "omega", "rate", "rad_s"])
    } else {
        return false;
    };
    let wheel = wheel.to_ascii_lowercase();
    words
        .iter()
        .any(|word| lower == format!("{wheel}_{word}") || lower == format!("{word}_{wheel}"))
}

/// A file's column name as it is compared with ours: lower case, every run of characters
/// other than letters and digits one `_`, none at either end (`Time (ms)` → `time_ms`).
fn normalised(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for c in name.chars().flat_map(char::to_lowercase) {
        if c.is_alphanumeric() {
            out.push(c);
        } else if !out.is_empty() && !out.ends_with('_') {
            out.push('_');
        }
    }
    out.trim_end_matches('_').to_string()
}

/// The unit words a column name may end in: time units (the `--time-unit` they need) and
/// angle units.
const TIME_UNITS: [(&str, Option<TimeUnit>); 6] = [
    ("s", None),
    ("sec", None),
    ("ms", Some(TimeUnit::Ms)),
    ("us", Some(TimeUnit::Us)),
    ("µs", Some(TimeUnit::Us)),
    ("ns", Some(TimeUnit::Ns)),
];
const ANGLE_UNITS: [&str; 4] = ["deg", "degrees", "rad", "radians"];

/// A normalised name without a trailing unit word: the base and the word, if any.
fn without_unit(name: &str) -> (&str, Option<&str>) {
    match name.rsplit_once('_') {
        Some((base, unit))
            if !base.is_empty()
                && (TIME_UNITS.iter().any(|(u, _)| *u == unit) || ANGLE_UNITS.contains(&unit)) =>
        {
            (base, Some(unit))
        }
        _ => (name, None),
    }
}

/// Whether the file's column `h` likely holds our column `wanted`.
fn likely(wanted: &str, h: &str) -> bool {
    let name = normalised(h);
    let (base, _) = without_unit(&name);
    h != wanted
        && !name.is_empty()
        && [name.as_str(), base].into_iter().any(|n| {
            n == wanted
                || aliases(wanted).contains(&n)
                || wheel_alias(wanted, n)
                || (n
                    .strip_prefix(wanted)
                    .is_some_and(|rest| rest.starts_with('_'))
                    && !PREFIXES.iter().any(|p| n.starts_with(p)))
        })
}

/// For the columns `missing` (our names), the file columns among `header` that likely hold
/// them, as the column map (and time unit, heading unit) that would read them, naming those
/// of `missing` that no column fits; `None` when nothing fits.
pub fn suggest(missing: &[&str], header: &[String]) -> Option<MapSuggestion> {
    let mut pairs: Vec<(&str, String)> = Vec::new();
    let mut unfound: Vec<&str> = Vec::new();
    let mut unit = None;
    let mut degrees = false;
    for &wanted in missing {
        let taken = |h: &String| pairs.iter().any(|(_, t)| t == h);
        let Some(h) = header.iter().find(|h| likely(wanted, h) && !taken(h)) else {
            unfound.push(wanted);
            continue;
        };
        let name = normalised(h);
        let (_, word) = without_unit(&name);
        if wanted == "t" {
            unit = TIME_UNITS
                .iter()
                .find(|(u, _)| Some(*u) == word)
                .and_then(|(_, flag)| *flag);
        }
        degrees |= matches!(word, Some("deg" | "degrees"));
        pairs.push((wanted, h.clone()));
    }
    if pairs.is_empty() {
        return None;
    }
    Some(MapSuggestion {
        pairs: pairs.into_iter().map(|(o, t)| (o.to_string(), t)).collect(),
        time_unit: unit.map(TimeUnit::name),
        degrees,
        unfound: unfound.into_iter().map(String::from).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(names: &[&str]) -> Vec<String> {
        names.iter().map(|n| n.to_string()).collect()
    }

    /// The suggestion as the library words it (the binary's words, with flags and shell
    /// quoting, are tested with its rendering in `src/bin/omnidrive/flags.rs`).
    fn said(missing: &[&str], names: &[&str]) -> Option<String> {
        suggest(missing, &header(names)).map(|s| HeaderHint::Map(s).to_string())
    }

    #[test]
    fn suggestions_name_the_map() {
        let s = suggest(
            &["t", "x", "y", "phi"],
            &header(&["time_ms", "X", "pos_y", "yaw_deg"]),
        );
        let pairs = [
            ("t", "time_ms"),
            ("x", "X"),
            ("y", "pos_y"),
            ("phi", "yaw_deg"),
        ];
        assert_eq!(
            s,
            Some(MapSuggestion {
                pairs: pairs.map(|(o, t)| (o.to_string(), t.to_string())).to_vec(),
                time_unit: Some("ms"),
                degrees: true,
                unfound: Vec::new(),
            })
        );
        assert_eq!(
            said(
                &["t", "x", "y", "phi"],
                &["time_ms", "X", "pos_y", "yaw_deg"]
            )
            .unwrap(),
            "the file has 'time_ms', 'X', 'pos_y', 'yaw_deg': set Columns::map \
             t=time_ms,x=X,y=pos_y,phi=yaw_deg, Columns::time_unit ms, \
             PathOptions::heading_unit Degrees"
        );
        assert_eq!(suggest(&["t"], &header(&["a", "b"])), None);
        // Spaces, capitals and unit words: every needed name, and the units they imply.
        assert_eq!(
            said(
                &["t", "x", "y", "phi"],
                &["time ms", "X", "pos_y", "yaw_deg"]
            )
            .unwrap(),
            "the file has 'time ms', 'X', 'pos_y', 'yaw_deg': set Columns::map \
             t=time ms,x=X,y=pos_y,phi=yaw_deg, Columns::time_unit ms, \
             PathOptions::heading_unit Degrees"
        );
        assert_eq!(
            said(&["t", "x"], &["stamp_ns", "x_m"]).unwrap(),
            "the file has 'stamp_ns', 'x_m': set Columns::map t=stamp_ns,x=x_m, Columns::time_unit ns"
        );
        assert_eq!(
            said(&["t", "x"], &["Time (s)", "X"]).unwrap(),
            "the file has 'Time (s)', 'X': set Columns::map t=Time (s),x=X"
        );
        assert_eq!(
            said(&["t", "x", "y"], &["clock", "X", "pos_y"]).unwrap(),
            "the file has 'X', 'pos_y': set Columns::map x=X,y=pos_y, and map 't' too (no column looks like it)"
        );
        assert_eq!(
            said(&["pos_fl", "omega_fr"], &["FL_rad", "vel_fr"]).unwrap(),
            "the file has 'FL_rad', 'vel_fr': set Columns::map pos_fl=FL_rad,omega_fr=vel_fr"
        );
    }
}
