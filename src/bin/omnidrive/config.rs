//! The second stage of argument handling: every command's clap arguments become a plain,
//! checked config, and the rules for standard input/output and delimiters live here, once.

use std::path::PathBuf;

use omnidrive::tools::diff::Tolerance;
use omnidrive::tools::generate::{Heading, PathSpec, Shape};
use omnidrive::{Convention, Options, PathOptions, Stencil};

use crate::cli::{
    CheckArgs, ConvertArgs, DiffArgs, Emit, GenArgs, HeadingRule, HeadingUnit, OdometryArgs,
    PathArgs, PlotArgs, ShapeName,
};
use crate::exit::Usage;

type Result<T> = std::result::Result<T, Usage>;

/// Where data comes from or goes to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Stream {
    /// Standard input or standard output.
    Std,
    /// A named file.
    File(PathBuf),
}

impl Stream {
    /// `-` or no path is standard input/output.
    pub fn from_arg(arg: Option<&PathBuf>) -> Stream {
        match arg {
            Some(p) if p.as_os_str() != "-" => Stream::File(p.clone()),
            _ => Stream::Std,
        }
    }

    /// Name for messages.
    pub fn name(&self) -> String {
        match self {
            Stream::Std => "<stdin>".into(),
            Stream::File(p) => p.display().to_string(),
        }
    }

    /// The delimiter of this stream: `explicit` if given; else, for a file, tab for `.tsv`
    /// and `,` otherwise; for standard input or output, `std_default`.
    pub fn delimiter(&self, explicit: Option<u8>, std_default: u8) -> u8 {
        explicit.unwrap_or(match self {
            Stream::File(p) if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("tsv")) => {
                b'\t'
            }
            Stream::File(_) => b',',
            Stream::Std => std_default,
        })
    }
}

/// One file to convert and where its result goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Job {
    pub input: Stream,
    pub output: Stream,
}

/// A checked `convert` invocation.
#[derive(Debug)]
pub struct ConvertConfig {
    pub robot: PathBuf,
    pub jobs: Vec<Job>,
    /// Conversions at once, ≥ 1.
    pub threads: usize,
    /// The folder of a batch, created if needed.
    pub out_dir: Option<PathBuf>,
    pub quiet: bool,
    /// An explicit `--delimiter`.
    pub delimiter: Option<u8>,
    pub options: Options,
}

impl ConvertConfig {
    /// The conversion options for one file: delimiters follow the file names unless given.
    pub fn job_options(&self, job: &Job) -> Options {
        let mut options = self.options;
        options.delimiter = job.input.delimiter(self.delimiter, b',');
        options.output_delimiter = job.output.delimiter(self.delimiter, options.delimiter);
        options
    }
}

/// A checked `check` invocation.
#[derive(Debug)]
pub struct CheckConfig {
    pub robot: PathBuf,
    /// The trajectory to check the limits on, if any.
    pub trajectory: Option<Stream>,
    pub json: bool,
    /// Conversion options, the trajectory's delimiter included.
    pub options: Options,
}

/// A checked `odometry` invocation.
#[derive(Debug)]
pub struct OdometryConfig {
    pub robot: PathBuf,
    pub input: Stream,
    pub output: Stream,
    /// Start pose, metres and radians.
    pub start: [f64; 3],
    pub delimiter: u8,
}

/// A checked `plot` invocation.
#[derive(Debug)]
pub struct PlotConfig {
    pub input: Stream,
    pub output: Stream,
    pub title: String,
    pub delimiter: u8,
}

/// A checked `gen` invocation.
#[derive(Debug)]
pub struct GenConfig {
    pub spec: PathSpec,
    pub output: Stream,
    pub delimiter: u8,
}

/// A checked `diff` invocation.
#[derive(Debug)]
pub struct DiffConfig {
    pub expected: PathBuf,
    pub actual: PathBuf,
    pub tolerance: Tolerance,
    pub columns: Option<Vec<String>>,
    pub delimiter: u8,
}

/// Parses `--start X,Y,PHI`, PHI in `unit`, into metres and radians.
pub fn parse_start(text: Option<&str>, unit: HeadingUnit) -> Result<[f64; 3]> {
    let Some(text) = text else {
        return Ok([0.0; 3]);
    };
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let nums: Vec<f64> = parts.iter().filter_map(|p| p.parse().ok()).collect();
    if parts.len() != 3 || nums.len() != 3 || nums.iter().any(|v| !v.is_finite()) {
        return Err(Usage::new(format!(
            "--start: expected three finite numbers X,Y,PHI, got \"{text}\""
        )));
    }
    let phi = match unit {
        HeadingUnit::Rad => nums[2],
        HeadingUnit::Deg => nums[2].to_radians(),
    };
    Ok([nums[0], nums[1], phi])
}

/// Parses a `--delimiter` value.
pub fn parse_delimiter(text: &str) -> Result<u8> {
    let d = match text {
        "tab" | "\\t" | "\t" => b'\t',
        t if t.len() == 1 && t.is_ascii() => t.as_bytes()[0],
        _ => {
            return Err(Usage::new(format!(
                "--delimiter: expected one ASCII character or `tab`, got \"{text}\""
            )));
        }
    };
    if d.is_ascii_alphanumeric() || b".+-\"\n\r".contains(&d) {
        return Err(Usage::new(format!(
            "--delimiter: '{}' can appear inside numbers or quotes",
            d as char
        )));
    }
    Ok(d)
}

impl PathArgs {
    /// The conversion options these arguments describe.
    fn options(&self) -> Result<Options> {
        let stencil = Stencil::new(self.window, self.order).map_err(Usage::from_library)?;
        let heading_scale = match self.heading_unit {
            HeadingUnit::Rad => 1.0,
            HeadingUnit::Deg => 1f64.to_radians(),
        };
        Ok(Options {
            path: PathOptions {
                stencil,
                start: parse_start(self.start.as_deref(), self.heading_unit)?,
                heading_scale,
                unwrap: !self.no_unwrap,
            },
            convention: if self.as_printed {
                Convention::AsPrinted
            } else {
                Convention::Corrected
            },
            ..Options::default()
        })
    }
}

impl CheckArgs {
    /// Checks the arguments.
    pub fn config(&self) -> Result<CheckConfig> {
        let trajectory = self.trajectory.as_ref().map(|p| Stream::from_arg(Some(p)));
        let mut options = self.path.options()?;
        if let Some(t) = &trajectory {
            options.delimiter = t.delimiter(None, b',');
        }
        Ok(CheckConfig {
            robot: self.robot.clone(),
            trajectory,
            json: self.json,
            options,
        })
    }
}

impl OdometryArgs {
    /// Checks the arguments.
    pub fn config(&self) -> Result<OdometryConfig> {
        let input = Stream::from_arg(self.input.as_ref());
        Ok(OdometryConfig {
            robot: self.robot.clone(),
            start: parse_start(self.start.as_deref(), self.heading_unit)?,
            delimiter: input.delimiter(None, b','),
            input,
            output: Stream::from_arg(self.output.as_ref()),
        })
    }
}

impl PlotArgs {
    /// Checks the arguments; the title defaults to the input's file name.
    pub fn config(&self) -> Result<PlotConfig> {
        let input = Stream::from_arg(self.input.as_ref());
        let title = self.title.clone().unwrap_or_else(|| match &input {
            Stream::File(p) => p
                .file_name()
                .map_or(input.name(), |n| n.to_string_lossy().into_owned()),
            Stream::Std => "omnidrive".into(),
        });
        Ok(PlotConfig {
            delimiter: input.delimiter(None, b','),
            input,
            output: Stream::from_arg(self.output.as_ref()),
            title,
        })
    }
}

impl GenArgs {
    /// Checks the arguments.
    pub fn config(&self) -> Result<GenConfig> {
        let shape = match self.shape {
            ShapeName::Line => Shape::Line {
                length: self.length,
            },
            ShapeName::Circle => Shape::Circle {
                radius: self.radius,
            },
            ShapeName::Lemniscate => Shape::Lemniscate {
                radius: self.radius,
            },
            ShapeName::Spin => Shape::Spin { turns: self.turns },
        };
        let spec = PathSpec {
            shape,
            heading: match self.heading {
                HeadingRule::Fixed => Heading::Fixed,
                HeadingRule::Tangent => Heading::Tangent,
            },
            duration: self.duration,
            rate: self.rate,
        };
        spec.samples().map_err(Usage::from_library)?;
        let output = Stream::from_arg(self.output.as_ref());
        Ok(GenConfig {
            spec,
            delimiter: output.delimiter(None, b','),
            output,
        })
    }
}

impl DiffArgs {
    /// Checks the arguments; the delimiter follows the expected file's name unless given.
    pub fn config(&self) -> Result<DiffConfig> {
        let explicit = self.delimiter.as_deref().map(parse_delimiter).transpose()?;
        let expected = Stream::File(self.expected.clone());
        Ok(DiffConfig {
            expected: self.expected.clone(),
            actual: self.actual.clone(),
            tolerance: Tolerance {
                rtol: self.rtol,
                atol: self.atol,
            },
            columns: self.columns.clone(),
            delimiter: expected.delimiter(explicit, b','),
        })
    }
}

impl ConvertArgs {
    /// Checks the arguments and builds the library's options.
    pub fn config(&self) -> Result<ConvertConfig> {
        if let Some(p) = self.precision.filter(|&p| p > 17) {
            return Err(Usage::new(format!(
                "--precision: at most 17 decimals, got {p}"
            )));
        }
        let jobs = self.plan()?;
        let threads = match self.jobs {
            Some(0) => return Err(Usage::new("--jobs must be at least 1")),
            Some(j) => j,
            None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        };
        Ok(ConvertConfig {
            robot: self.robot.clone(),
            jobs,
            threads,
            out_dir: self.out_dir.clone(),
            quiet: self.quiet,
            delimiter: self.delimiter.as_deref().map(parse_delimiter).transpose()?,
            options: Options {
                emit_state: self.emit == Some(Emit::State),
                precision: self.precision,
                ..self.path.options()?
            },
        })
    }

    /// Inputs and outputs: one stream to one stream, or many files into `--out-dir`.
    fn plan(&self) -> Result<Vec<Job>> {
        let inputs: Vec<Stream> = if self.inputs.is_empty() {
            vec![Stream::Std]
        } else {
            self.inputs
                .iter()
                .map(|p| Stream::from_arg(Some(p)))
                .collect()
        };
        let Some(dir) = &self.out_dir else {
            if inputs.len() > 1 {
                return Err(Usage::new(format!(
                    "{} inputs need --out-dir DIR (-o takes a single input)",
                    inputs.len()
                )));
            }
            let output = Stream::from_arg(self.output.as_ref());
            return Ok(vec![Job {
                input: inputs[0].clone(),
                output,
            }]);
        };
        let mut seen = std::collections::HashMap::new();
        let mut jobs = Vec::new();
        for input in inputs {
            let Stream::File(path) = &input else {
                return Err(Usage::new(
                    "--out-dir needs named input files, not standard input",
                ));
            };
            let Some(name) = path.file_name() else {
                return Err(Usage::new(format!("{}: not a file name", path.display())));
            };
            if let Some(first) = seen.insert(name.to_owned(), path.clone()) {
                return Err(Usage::new(format!(
                    "{} and {} would both be written to {}",
                    first.display(),
                    path.display(),
                    dir.join(name).display()
                )));
            }
            jobs.push(Job {
                output: Stream::File(dir.join(name)),
                input,
            });
        }
        Ok(jobs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::{Cli, Command};
    use clap::Parser;

    fn convert(args: &[&str]) -> std::result::Result<ConvertConfig, String> {
        let mut full = vec!["omnidrive", "convert", "--robot", "r.yaml"];
        full.extend_from_slice(args);
        match Cli::try_parse_from(full)
            .map_err(|e| e.to_string())?
            .command
        {
            Command::Convert(a) => a.config().map_err(|e| e.to_string()),
            _ => unreachable!(),
        }
    }

    #[test]
    fn start_accepts_negative_numbers_in_the_heading_unit() {
        let c = convert(&["--start", "-1,2,90", "--heading-unit", "deg"]).unwrap();
        assert_eq!(c.options.path.start, [-1.0, 2.0, 90f64.to_radians()]);
        assert_eq!(
            c.jobs,
            [Job {
                input: Stream::Std,
                output: Stream::Std
            }]
        );
    }

    #[test]
    fn batch_maps_inputs_into_the_folder_and_refuses_clashes() {
        let c = convert(&["a/x.csv", "b/y.tsv", "--out-dir", "out"]).unwrap();
        assert_eq!(c.jobs[1].output, Stream::File("out/y.tsv".into()));
        let e = convert(&["a/x.csv", "b/x.csv", "--out-dir", "out"]).unwrap_err();
        assert!(e.contains("would both be written to out/x.csv"), "{e}");
        assert!(convert(&["a.csv", "b.csv"]).is_err());
        assert!(convert(&["a.csv", "b.csv", "-o", "c.csv"]).is_err());
    }

    #[test]
    fn delimiters() {
        assert_eq!(parse_delimiter("tab").unwrap(), b'\t');
        assert_eq!(parse_delimiter(";").unwrap(), b';');
        assert!(parse_delimiter("1").is_err());
        assert!(parse_delimiter("ab").is_err());
        let tsv = Stream::File("x.TSV".into());
        assert_eq!(tsv.delimiter(None, b','), b'\t');
        assert_eq!(tsv.delimiter(Some(b';'), b','), b';');
        assert_eq!(Stream::Std.delimiter(None, b'\t'), b'\t');
        assert_eq!(Stream::File("x.csv".into()).delimiter(None, b'\t'), b',');
    }
}
