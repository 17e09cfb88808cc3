//! Files that do not use our column names or count time in seconds: `--map NAME=COLUMN` and
//! `--time-unit`, applied once where a file is opened ([`super::CsvIn::open`]), and the
//! suggestion of a `--map` when a column we need is missing but a likely one is there.

use crate::error::{Error, Result};

/// Names a file's columns may be mapped to: every column a command reads, by name or prefix.
const NAMES: [&str; 15] = [
    "t", "x", "y", "phi", "psi", "theta", "yaw", "heading", "vx", "vy", "omega", "vx_body",
    "vy_body", "gyro", "slip",
];
const PREFIXES: [&str; 7] = [
    "omega_",
    "pos_",
    "torque_",
    "current_",
    "voltage_",
    "load_",
    "traction_",
];

/// The unit of a file's time column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TimeUnit {
    /// Seconds (the default).
    #[default]
    S,
    /// Milliseconds.
    Ms,
    /// Microseconds.
    Us,
    /// Nanoseconds.
    Ns,
}

impl TimeUnit {
    /// Parses `s`, `ms`, `us` or `ns`.
    pub fn parse(text: &str) -> Result<TimeUnit> {
        match text {
            "s" => Ok(TimeUnit::S),
            "ms" => Ok(TimeUnit::Ms),
            "us" | "µs" => Ok(TimeUnit::Us),
            "ns" => Ok(TimeUnit::Ns),
            _ => Err(Error::option(
                "--time-unit",
                format!("expected s, ms, us or ns, got \"{text}\""),
            )),
        }
    }

    /// A time in this unit, in seconds: divided by an exact power of ten, so a whole number
    /// of milliseconds becomes the same double as the decimal text of its seconds.
    pub fn seconds(self, t: f64) -> f64 {
        match self {
            TimeUnit::S => t,
            TimeUnit::Ms => t / 1e3,
            TimeUnit::Us => t / 1e6,
            TimeUnit::Ns => t / 1e9,
        }
    }
}

/// How a file's header is read: which file column stands for which of our names, and the
/// unit of `t`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Columns {
    /// (our name, the file's column), at most once each.
    map: Vec<(String, String)>,
    /// Unit of the time column.
    pub time_unit: TimeUnit,
}

impl Columns {
    /// Parses a `--map` value, `NAME=COLUMN[,NAME=COLUMN…]` (several `--map` may be joined
    /// with commas). NAME must be one of ours; neither side may appear twice.
    pub fn with_map(mut self, text: &str) -> Result<Columns> {
        for pair in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let bad = |problem: String| Error::option("--map", format!("{pair}: {problem}"));
            let Some((ours, theirs)) = pair.split_once('=') else {
                return Err(bad("expected NAME=COLUMN".into()));
            };
            let (ours, theirs) = (ours.trim(), theirs.trim());
            if theirs.is_empty() {
                return Err(bad("the file's column name is empty".into()));
            }
            if !NAMES.contains(&ours)
                && !PREFIXES
                    .iter()
                    .any(|p| ours.len() > p.len() && ours.starts_with(p))
            {
                return Err(bad(format!(
                    "'{ours}' is not a column omnidrive reads (one of {}, or {}<wheel>)",
                    NAMES.join(", "),
                    PREFIXES.join("<wheel>, ")
                )));
            }
            if self.map.iter().any(|(o, _)| o == ours) {
                return Err(bad(format!("'{ours}' is mapped twice")));
            }
            if let Some((o, _)) = self.map.iter().find(|(_, t)| t == theirs) {
                return Err(bad(format!("column '{theirs}' is already mapped to '{o}'")));
            }
            self.map.push((ours.to_string(), theirs.to_string()));
        }
        Ok(self)
    }

    /// The mapped pairs (our name, the file's column).
    pub fn pairs(&self) -> impl Iterator<Item = (&str, &str)> {
        self.map.iter().map(|(o, t)| (o.as_str(), t.as_str()))
    }

    /// Refuses a mapped NAME that the command never reads (`reads` is false for it; `what`
    /// lists what it reads), before the header is looked at: `--map gyro=x` for a trajectory
    /// would otherwise take `x` away and blame a missing `x`.
    pub(crate) fn refuse_unread(&self, reads: impl Fn(&str) -> bool, what: &str) -> Result<()> {
        match self.pairs().find(|(ours, _)| !reads(ours)) {
            None => Ok(()),
            Some((ours, theirs)) => Err(Error::option(
                "--map",
                format!("{ours}={theirs}: this command does not read '{ours}' (it reads {what})"),
            )),
        }
    }

    /// The names a header stands for: a mapped column takes our name, a column that has one
    /// of the mapped names itself is set aside (renamed to nothing), every other keeps its
    /// own. Fails when a mapped column is not in the header.
    pub(crate) fn rename(&self, header: &[String]) -> Result<Vec<String>> {
        for (ours, theirs) in self.pairs() {
            if !header.iter().any(|h| h == theirs) {
                return Err(Error::option(
                    "--map",
                    format!(
                        "{ours}={theirs}: the file has no column '{theirs}' (its columns: {})",
                        header.join(", ")
                    ),
                ));
            }
        }
        Ok(header
            .iter()
            .map(|h| {
                if let Some((ours, _)) = self.pairs().find(|(_, t)| t == h) {
                    ours.to_string()
                } else if self.pairs().any(|(o, _)| o == h) {
                    String::new()
                } else {
                    h.clone()
                }
            })
            .collect())
    }
}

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
    let (wheel, words): (&str, &[&str]) = if let Some(w) = wanted.strip_prefix("pos_") {
        (w, &["pos", "position", "rad", "enc", "encoder", "angle"])
    } else if let Some(w) = wanted.strip_prefix("omega_") {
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
    fn a_map_renames_and_sets_aside() {
        let c = Columns::default().with_map("phi=yaw_deg, t=time").unwrap();
        let h = header(&["time", "x", "y", "phi", "yaw_deg"]);
        assert_eq!(c.rename(&h).unwrap(), header(&["t", "x", "y", "", "phi"]));
        let swap = Columns::default().with_map("x=y,y=x").unwrap();
        assert_eq!(
            swap.rename(&header(&["t", "x", "y"])).unwrap(),
            header(&["t", "y", "x"])
        );
        let e = c.rename(&header(&["t", "x"])).unwrap_err().to_string();
        assert!(e.contains("no column 'yaw_deg'"), "{e}");
    }

    #[test]
    fn names_a_command_never_reads_are_refused_by_name() {
        let c = Columns::default().with_map("t=time,gyro=x").unwrap();
        let e = c
            .refuse_unread(|n| n != "gyro", "t, x, y, phi")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "--map gyro=x: this command does not read 'gyro' (it reads t, x, y, phi)"
        );
        assert!(c.refuse_unread(|_| true, "").is_ok());
    }

    #[test]
    fn bad_maps_are_refused() {
        for (text, says) in [
            ("phi", "expected NAME=COLUMN"),
            ("phy=yaw", "not a column omnidrive reads"),
            ("x=a,x=b", "mapped twice"),
            ("x=a,y=a", "already mapped"),
            ("x=", "empty"),
            ("omega_=w", "not a column"),
        ] {
            let e = Columns::default().with_map(text).unwrap_err().to_string();
            assert!(e.contains(says), "{text}: {e}");
        }
        assert!(Columns::default().with_map("pos_fl=enc0").is_ok());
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
        assert_eq!(TimeUnit::Ms.seconds(1500.0), 1.5);
        assert_eq!(
            TimeUnit::Ns.seconds(12_500_000.0),
            "0.0125".parse::<f64>().unwrap()
        );
    }
}
