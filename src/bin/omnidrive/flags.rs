//! The one mapping of the library's option fields onto this command line's flags, and the
//! library's errors rendered with it: the library says `RetimeOptions::margin`, the user
//! typed `--margin`, so the message says `--margin`.

use std::error::Error as StdError;

use omnidrive::Error;
use omnidrive::error::{Field, HeaderHint, MapSuggestion};

/// The flag (with its value, where the field is one value of a flag) that sets `field`.
pub fn flag(field: Field) -> String {
    let flag = match field {
        Field::Window => "--window",
        Field::Order => "--order",
        Field::Standstill => "--standstill",
        Field::EmitElectrical => "--emit electrical",
        Field::EmitLoads => "--emit loads",
        Field::Delimiter => "--delimiter",
        Field::Map => "--map",
        Field::TimeUnit => "--time-unit",
        Field::HeadingUnit => "--heading-unit",
        Field::Margin => "--margin",
        Field::RetimeRate | Field::GenRate => "--rate",
        Field::Duration => "--duration",
        Field::MaxVelocity => "--max-velocity",
        Field::MaxAcceleration => "--max-acceleration",
        Field::MaxAngularVelocity => "--max-angular-velocity",
        Field::MaxAngularAcceleration => "--max-angular-acceleration",
        Field::StartSpeed => "--start-speed",
        Field::EndSpeed => "--end-speed",
        Field::Length => "--length",
        Field::Radius => "--radius",
        Field::Turns => "--turns",
        Field::Points => "--points",
        Field::Angle => "--angle",
        Field::DiffColumns => "--columns",
        Field::DiffTolerances => "--tol",
        // A field the library adds later: its own name is still clear.
        other => return other.to_string(),
    };
    flag.to_string()
}

/// A library error as this command line words it: its flags for the library's fields.
pub fn message(e: &Error) -> String {
    match e {
        Error::Option { field, problem } => format!("{} {}", flag(*field), problem.named(&flag)),
        Error::Retime { problem } => problem.named(&flag).to_string(),
        Error::Header { problem, hints } => {
            let hints: String = hints.iter().map(|h| format!("; {}", hint(h))).collect();
            format!("line 1 (header): {problem}{hints}")
        }
        Error::InFile { which, source } => format!("{which} file: {}", message(source)),
        e => e.to_string(),
    }
}

/// `err` as `{:#}` shows it (each cause after the one before, joined by ": "), the
/// library's errors worded by [`message`].
pub fn render(err: &anyhow::Error) -> String {
    err.chain().map(cause).collect::<Vec<_>>().join(": ")
}

/// One cause of a chain, the library's worded by [`message`] (an `InFile`'s source is its
/// boxed error).
fn cause(c: &(dyn StdError + 'static)) -> String {
    if let Some(e) = c.downcast_ref::<Error>() {
        message(e)
    } else if let Some(e) = c.downcast_ref::<Box<Error>>() {
        message(e)
    } else {
        c.to_string()
    }
}

/// A header hint as the flags that would read the file.
fn hint(h: &HeaderHint) -> String {
    match h {
        HeaderHint::Delimiter(d) => format!(
            "the header is one column holding '{}': pass {} {}",
            (*d as char).escape_default(),
            flag(Field::Delimiter),
            HeaderHint::delimiter_name(*d)
        ),
        HeaderHint::Map(s) => map_hint(s),
        other => other.to_string(),
    }
}

/// "the file has 'time ms', 'X': pass --map 't=time ms,x=X' --time-unit ms".
fn map_hint(s: &MapSuggestion) -> String {
    let list: Vec<String> = s.pairs.iter().map(|(o, t)| format!("{o}={t}")).collect();
    let map = list.join(",");
    // A name with a space or a shell character is quoted, so the line can be pasted.
    let plain = |c: char| c.is_ascii_alphanumeric() || "_-.,=/+:@".contains(c);
    let map = if map.chars().all(plain) {
        map
    } else {
        format!("'{}'", map.replace('\'', "'\\''"))
    };
    let mut text = format!("{}: pass {} {map}", s.files(), flag(Field::Map));
    if let Some(u) = s.time_unit {
        text.push_str(&format!(" {} {}", flag(Field::TimeUnit), u));
    }
    if s.degrees {
        text.push_str(&format!(" {} deg", flag(Field::HeadingUnit)));
    }
    text + &s.unfound_text()
}

#[cfg(test)]
mod tests {
    use super::*;
    use omnidrive::Stencil;
    use omnidrive::io::suggest;

    #[test]
    fn every_field_has_a_flag() {
        for &field in Field::ALL {
            let f = flag(field);
            assert!(f.starts_with("--"), "{field}: {f}");
        }
    }

    #[test]
    fn option_errors_name_the_flags() {
        let e = Stencil::new(5, 5).unwrap_err();
        assert_eq!(message(&e), "--order (5) must be less than --window (5)");
        assert_eq!(
            e.to_string(),
            "Stencil::order (5) must be less than Stencil::window (5)"
        );
        let e = anyhow::Error::from(Stencil::new(4, 2).unwrap_err()).context("path.csv");
        assert_eq!(render(&e), "path.csv: --window must be odd, got 4");
        let boxed = Error::InFile {
            which: "expected",
            source: Box::new(Stencil::new(4, 2).unwrap_err()),
        };
        // The chain as `{:#}` shows it (an `InFile` is followed by its source).
        assert_eq!(
            render(&anyhow::Error::from(boxed)),
            "expected file: --window must be odd, got 4: --window must be odd, got 4"
        );
        let plain = anyhow::Error::from(Error::InFile {
            which: "actual",
            source: Box::new(Error::Empty),
        })
        .context("b.csv");
        assert_eq!(render(&plain), format!("{plain:#}"));
    }

    #[test]
    fn retime_problems_name_the_flags() {
        let e = Error::Retime {
            problem: omnidrive::error::RetimeProblem::Infeasible {
                at: omnidrive::error::InputSample {
                    number: 7,
                    t: Some(0.6),
                },
                repairs: 3,
                resampled: true,
                without_margin: None,
            },
        };
        assert_eq!(
            message(&e),
            "after 3 rounds of aiming lower where check found a limit broken, no timing keeps \
             the limits at the path's sample 7 (t = 0.6 in the input); a higher --rate samples \
             the motion closely enough for check"
        );
        assert!(
            e.to_string()
                .contains("a higher RetimeOptions::rate samples"),
            "{e}"
        );
    }

    fn header(names: &[&str]) -> Vec<String> {
        names.iter().map(|n| n.to_string()).collect()
    }

    fn said(missing: &[&str], names: &[&str]) -> String {
        map_hint(&suggest(missing, &header(names)).unwrap())
    }

    #[test]
    fn suggestions_name_the_flags_ready_to_paste() {
        assert_eq!(
            said(
                &["t", "x", "y", "phi"],
                &["time_ms", "X", "pos_y", "yaw_deg"]
            ),
            "the file has 'time_ms', 'X', 'pos_y', 'yaw_deg': pass --map t=time_ms,x=X,y=pos_y,phi=yaw_deg --time-unit ms --heading-unit deg"
        );
        // Spaces, capitals and unit words: every needed name, and the units they imply.
        assert_eq!(
            said(
                &["t", "x", "y", "phi"],
                &["time ms", "X", "pos_y", "yaw_deg"]
            ),
            "the file has 'time ms', 'X', 'pos_y', 'yaw_deg': pass --map 't=time ms,x=X,y=pos_y,phi=yaw_deg' --time-unit ms --heading-unit deg"
        );
        assert_eq!(
            said(&["t", "x"], &["stamp_ns", "x_m"]),
            "the file has 'stamp_ns', 'x_m': pass --map t=stamp_ns,x=x_m --time-unit ns"
        );
        assert_eq!(
            said(&["t", "x"], &["Time (s)", "X"]),
            "the file has 'Time (s)', 'X': pass --map 't=Time (s),x=X'"
        );
        assert_eq!(
            said(&["t", "x", "y"], &["clock", "X", "pos_y"]),
            "the file has 'X', 'pos_y': pass --map x=X,y=pos_y, and map 't' too (no column looks like it)"
        );
        assert_eq!(
            said(&["pos_fl", "omega_fr"], &["FL_rad", "vel_fr"]),
            "the file has 'FL_rad', 'vel_fr': pass --map pos_fl=FL_rad,omega_fr=vel_fr"
        );
        assert_eq!(
            hint(&HeaderHint::Delimiter(b'\t')),
            "the header is one column holding '\\t': pass --delimiter tab"
        );
    }
}
