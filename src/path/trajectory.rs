//! Trajectory files (SPEC 4.2): which form a header describes, and how a row becomes a sample.

use crate::io::Record;

use crate::error::{Error, HeaderHint, Result, RowProblem};
use crate::io::suggest::missing_error;
use crate::io::{CsvIn, TimeUnit};

/// Names accepted for the heading column of the pose form.
pub const HEADING_NAMES: [&str; 5] = ["phi", "psi", "theta", "yaw", "heading"];

/// The other value columns of the three forms.
const TWIST_NAMES: [&str; 7] = ["x", "y", "vx", "vy", "omega", "vx_body", "vy_body"];

/// The three trajectory forms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// `t, x, y, φ`: the path itself; velocities and accelerations are differentiated.
    Pose,
    /// `t, vx, vy, omega`: world-frame twist; the pose is integrated.
    WorldTwist,
    /// `t, vx_body, vy_body, omega`: body-frame twist; heading integrated first.
    BodyTwist,
}

impl Form {
    fn columns(self) -> [&'static str; 3] {
        match self {
            Form::Pose => ["x", "y", "phi"],
            Form::WorldTwist => ["vx", "vy", "omega"],
            Form::BodyTwist => ["vx_body", "vy_body", "omega"],
        }
    }

    /// Human name of the form, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Form::Pose => "pose (t, x, y, phi|psi|theta|yaw|heading)",
            Form::WorldTwist => "world twist (t, vx, vy, omega)",
            Form::BodyTwist => "body twist (t, vx_body, vy_body, omega)",
        }
    }
}

fn form_name(form: Form) -> &'static str {
    match form {
        Form::Pose => "pose",
        Form::WorldTwist => "world twist",
        Form::BodyTwist => "body twist",
    }
}

/// One row of a trajectory: time and the form's three values, as read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// x, y, heading (pose) or vx, vy, omega (twist forms), in the file's units.
    pub values: [f64; 3],
}

/// Where the form's columns are in a header.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// The recognised form.
    pub form: Form,
    /// Column indices of t and the three values.
    index: [usize; 4],
    /// Their names as written in the header.
    names: [String; 4],
    /// Number of fields in the header.
    width: usize,
    /// Unit of the time column.
    time_unit: TimeUnit,
}

impl Layout {
    /// The layout of the file `reader` opened ([`Layout::from_header`] on its names, after
    /// any column map), reading times in its time unit and naming cells as the file does;
    /// when a header of one column holds tabs or semicolons, a hint at the delimiter
    /// that would split it.
    pub fn of<R: std::io::Read>(reader: &CsvIn<R>) -> Result<Layout> {
        reader.columns().refuse_unread(
            |name| name == "t" || HEADING_NAMES.contains(&name) || TWIST_NAMES.contains(&name),
            "t, x, y, phi|psi|theta|yaw|heading, vx, vy, omega, vx_body, vy_body",
        )?;
        let header = reader.names();
        let delimiter = reader.delimiter();
        let mut layout = Layout::from_header(header).map_err(|mut e| {
            if let (Error::Header { hints, .. }, [only]) = (&mut e, header)
                && let Some(d) = [b'\t', b';']
                    .into_iter()
                    .find(|d| *d != delimiter && only.contains(*d as char))
            {
                hints.push(HeaderHint::Delimiter(d));
            }
            e
        })?;
        for (name, &c) in layout.names.iter_mut().zip(&layout.index) {
            *name = reader.labels()[c].clone();
        }
        let reads: Vec<&str> = layout
            .index
            .iter()
            .map(|&c| reader.names()[c].as_str())
            .collect();
        reader.check_used(
            &layout.index,
            &format!("the {} form: {}", form_name(layout.form), reads.join(", ")),
        )?;
        layout.time_unit = reader.time_unit();
        Ok(layout)
    }

    /// Recognises the form from the names of a header row (as [`crate::io::CsvIn`] reads
    /// them: trimmed, no name twice). The pose form wins over the twist forms when a header
    /// holds more than one; extra columns are ignored.
    pub fn from_header(header: &[String]) -> Result<Layout> {
        let names: Vec<(usize, &str)> = header
            .iter()
            .enumerate()
            .filter(|(_, n)| !n.is_empty())
            .map(|(c, n)| (c, n.as_str()))
            .collect();
        let find = |wanted: &str| names.iter().find(|(_, n)| *n == wanted).map(|(c, _)| *c);
        let headings: Vec<(usize, &str)> = names
            .iter()
            .filter(|(_, n)| HEADING_NAMES.contains(n))
            .copied()
            .collect();
        if headings.len() > 1 {
            let list: Vec<&str> = headings.iter().map(|(_, n)| *n).collect();
            return Err(Error::header(format!(
                "more than one heading column ({}); keep one",
                list.join(", ")
            )));
        }
        let t = find("t");
        let candidates = [Form::Pose, Form::WorldTwist, Form::BodyTwist];
        for form in candidates {
            let cols = form.columns();
            let heading = headings.first().copied();
            let found: Vec<Option<(usize, &str)>> = cols
                .iter()
                .map(|c| {
                    if *c == "phi" {
                        heading
                    } else {
                        find(c).map(|i| (i, *c))
                    }
                })
                .collect();
            if let (Some(t), Some(a), Some(b), Some(c)) = (t, found[0], found[1], found[2]) {
                return Ok(Layout {
                    form,
                    index: [t, a.0, b.0, c.0],
                    names: ["t".into(), a.1.into(), b.1.into(), c.1.into()],
                    width: header.len(),
                    time_unit: TimeUnit::S,
                });
            }
        }
        // Nothing complete: name what is missing for the form the header looks most like.
        let looks_like = if find("vx_body").is_some() || find("vy_body").is_some() {
            Form::BodyTwist
        } else if find("vx").is_some() || find("vy").is_some() || find("omega").is_some() {
            Form::WorldTwist
        } else {
            Form::Pose
        };
        let mut missing: Vec<&str> = Vec::new();
        if t.is_none() {
            missing.push("t");
        }
        for c in looks_like.columns() {
            if (c == "phi" && headings.is_empty()) || (c != "phi" && find(c).is_none()) {
                missing.push(c);
            }
        }
        let problem = format!(
            "missing column {} for the {} form",
            missing
                .iter()
                .map(|&m| if m == "phi" {
                    "'phi (or psi, theta, yaw, heading)'".to_string()
                } else {
                    format!("'{m}'")
                })
                .collect::<Vec<_>>()
                .join(", "),
            looks_like.describe()
        );
        Err(missing_error(problem, &missing, header))
    }

    /// Parses one data row. `line` is the row's 1-based line in the file.
    pub fn parse(&self, record: &Record, line: u64) -> Result<Sample> {
        if record.len() != self.width {
            return Err(Error::Row {
                line,
                problem: RowProblem::Fields {
                    fields: record.len(),
                    header: self.width,
                },
            });
        }
        let mut v = [0.0; 4];
        for (k, slot) in v.iter_mut().enumerate() {
            *slot = self.number(record, k, line)?;
        }
        Ok(Sample {
            t: self.time_unit.seconds(v[0]),
            values: [v[1], v[2], v[3]],
        })
    }

    fn number(&self, record: &Record, k: usize, line: u64) -> Result<f64> {
        record.number(self.index[k], line, &self.names[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(names: &[&str]) -> Vec<String> {
        names.iter().map(|n| n.to_string()).collect()
    }

    #[test]
    fn forms_are_recognised_from_the_header() {
        let l = Layout::from_header(&header(&["yaw", "t", "extra", "y", "x"])).unwrap();
        assert_eq!(l.form, Form::Pose);
        let s = l
            .parse(&Record::from_fields(&["0.5", "2", "zz", " 4 ", "3"]), 2)
            .unwrap();
        assert_eq!((s.t, s.values), (2.0, [3.0, 4.0, 0.5]));
        let l = Layout::from_header(&header(&["t", "vx", "vy", "omega"])).unwrap();
        assert_eq!(l.form, Form::WorldTwist);
        let l = Layout::from_header(&header(&["t", "vx_body", "omega", "vy_body"])).unwrap();
        assert_eq!(l.form, Form::BodyTwist);
    }

    #[test]
    fn missing_and_duplicate_columns_are_named() {
        let e = Layout::from_header(&header(&["t", "x", "phi"])).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 1 (header): missing column 'y' for the pose (t, x, y, phi|psi|theta|yaw|heading) form"
        );
    }

    #[test]
    fn bad_cells_are_located() {
        let l = Layout::from_header(&header(&["t", "x", "y", "phi"])).unwrap();
        let e = l
            .parse(&Record::from_fields(&["1", "1.2.3", "0", "0"]), 43)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 43, column 'x': \"1.2.3\" is not a number"
        );
        let e = l
            .parse(&Record::from_fields(&["1", "0", "NaN", "0"]), 7)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 7, column 'y': \"NaN\" is not a finite number"
        );
    }
}
