//! The suggestion of a `--map` (and `--time-unit`, `--heading-unit`) when a column we need is
//! missing but a likely one is there: file names are compared without case, spaces or
//! punctuation, and without a trailing unit word.

use super::schema::{POSITION_PREFIX, WHEEL_PREFIXES as PREFIXES, WheelGroup};
use crate::error::Error;

/// The header error for a `problem` about the columns `missing` (our names), with the
/// `--map` that would read likely columns of `header` when there are some.
pub(crate) fn missing_error(mut problem: String, missing: &[&str], header: &[String]) -> Error {
    if let Some(hint) = suggest(missing, header) {
        problem.push_str("; ");
        problem.push_str(&hint);
    }
    Error::header(problem)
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
const TIME_UNITS: [(&str, Option<&str>); 6] = [
    ("s", None),
    ("sec", None),
    ("ms", Some("ms")),
    ("us", Some("us")),
    ("µs", Some("us")),
    ("ns", Some("ns")),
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
/// them, as the `--map` (and `--time-unit`, `--heading-unit`) that would read them, naming
/// those of `missing` that no column fits; `None` when nothing fits.
pub fn suggest(missing: &[&str], header: &[String]) -> Option<String> {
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
    let list: Vec<String> = pairs.iter().map(|(o, t)| format!("{o}={t}")).collect();
    let map = list.join(",");
    // A name with a space or a shell character is quoted, so the line can be pasted.
    let plain = |c: char| c.is_ascii_alphanumeric() || "_-.,=/+:@".contains(c);
    let map = if map.chars().all(plain) {
        map
    } else {
        format!("'{}'", map.replace('\'', "'\\''"))
    };
    let files: Vec<String> = pairs.iter().map(|(_, t)| format!("'{t}'")).collect();
    let mut text = format!("the file has {}: pass --map {map}", files.join(", "));
    if let Some(u) = unit {
        text.push_str(&format!(" --time-unit {u}"));
    }
    if degrees {
        text.push_str(" --heading-unit deg");
    }
    if !unfound.is_empty() {
        let names: Vec<String> = unfound.iter().map(|n| format!("'{n}'")).collect();
        text.push_str(&format!(
            ", and map {} too (no column looks like {})",
            names.join(", "),
            if unfound.len() == 1 { "it" } else { "them" }
        ));
    }
    Some(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(names: &[&str]) -> Vec<String> {
        names.iter().map(|n| n.to_string()).collect()
    }

    #[test]
    fn suggestions_name_the_map() {
        let h = header(&["time_ms", "X", "pos_y", "yaw_deg"]);
        assert_eq!(
            suggest(&["t", "x", "y", "phi"], &h).unwrap(),
            "the file has 'time_ms', 'X', 'pos_y', 'yaw_deg': pass --map t=time_ms,x=X,y=pos_y,phi=yaw_deg --time-unit ms --heading-unit deg"
        );
        assert_eq!(suggest(&["t"], &header(&["a", "b"])), None);
        // Spaces, capitals and unit words: every needed name, and the units they imply.
        assert_eq!(
            suggest(
                &["t", "x", "y", "phi"],
                &header(&["time ms", "X", "pos_y", "yaw_deg"])
            )
            .unwrap(),
            "the file has 'time ms', 'X', 'pos_y', 'yaw_deg': pass --map 't=time ms,x=X,y=pos_y,phi=yaw_deg' --time-unit ms --heading-unit deg"
        );
        assert_eq!(
            suggest(&["t", "x"], &header(&["stamp_ns", "x_m"])).unwrap(),
            "the file has 'stamp_ns', 'x_m': pass --map t=stamp_ns,x=x_m --time-unit ns"
        );
        assert_eq!(
            suggest(&["t", "x"], &header(&["Time (s)", "X"])).unwrap(),
            "the file has 'Time (s)', 'X': pass --map 't=Time (s),x=X'"
        );
        assert_eq!(
            suggest(&["t", "x", "y"], &header(&["clock", "X", "pos_y"])).unwrap(),
            "the file has 'X', 'pos_y': pass --map x=X,y=pos_y, and map 't' too (no column looks like it)"
        );
        assert_eq!(
            suggest(&["pos_fl", "omega_fr"], &header(&["FL_rad", "vel_fr"])).unwrap(),
            "the file has 'FL_rad', 'vel_fr': pass --map pos_fl=FL_rad,omega_fr=vel_fr"
        );
    }
}
