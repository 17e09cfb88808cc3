//! `convert`'s config: one stream to one stream, or many files into a folder.

use std::path::PathBuf;

use omnidrive::Options;
use omnidrive::planner::{Format, ReadOptions};

use super::{Result, Source, Stream};
use crate::cli::{ConvertArgs, Emit};
use crate::exit::Usage;
use crate::logs::LogOptions;

/// One file to convert and where its result goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Job {
    pub input: Stream,
    pub output: Stream,
    /// The input's format.
    pub format: Format,
}

impl Job {
    /// The input as a source read with `planner`, and a log with `log`.
    pub fn source(&self, planner: ReadOptions, log: &LogOptions) -> Source {
        Source {
            stream: self.input.clone(),
            format: self.format,
            planner,
            log: log.clone(),
        }
    }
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
    /// How a planner's file is read.
    pub planner: ReadOptions,
    /// How a log's signals become rows.
    pub log: LogOptions,
    pub options: Options,
}

impl ConvertConfig {
    /// The conversion options for one file: delimiters follow the file names unless given.
    pub fn job_options(&self, job: &Job) -> Options {
        let mut options = self.options.clone();
        options.delimiter = job.input.delimiter(self.delimiter, b',');
        options.output_delimiter = job.output.delimiter(self.delimiter, options.delimiter);
        options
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
        // A bag is written from the converted rows' text: rounded text would round its stamps.
        if self.precision.is_some()
            && let Some(job) = jobs.iter().find(|j| crate::logs::writes_bag(&j.output))
        {
            return Err(Usage::new(format!(
                "--precision rounds CSV text; {} is a bag, written at full precision",
                job.output.name()
            )));
        }
        // `--split` and `--differentiate` are refused for an input they do not apply to.
        let columns = &self.path.columns;
        let sources = jobs
            .iter()
            .map(|j| {
                self.format
                    .source(j.input.clone(), self.path.differentiate)?
                    .with_log(columns)
            })
            .collect::<Result<Vec<Source>>>()?;
        let planner = sources
            .first()
            .map_or(ReadOptions::default(), |s| s.planner);
        let log = LogOptions {
            quiet: self.quiet,
            ..columns.log_options(&columns.columns()?)
        };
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
            delimiter: self.path.columns.delimiter()?,
            planner,
            log,
            options: Options {
                emit: omnidrive::convert::Emit {
                    state: self.emit.contains(&Emit::State),
                    electrical: self.emit.contains(&Emit::Electrical),
                    loads: self.emit.contains(&Emit::Loads),
                },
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
                format: self.format.format_of(&inputs[0]),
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
            let format = self.format.format_of(&input);
            // A planner's file converts to CSV: `path.traj` gives `DIR/path.csv`.
            let name = match format {
                Format::Csv => name.to_owned(),
                _ => std::path::Path::new(name)
                    .with_extension("csv")
                    .into_os_string(),
            };
            if let Some(first) = seen.insert(name.clone(), path.clone()) {
                return Err(Usage::new(format!(
                    "{} and {} would both be written to {}",
                    first.display(),
                    path.display(),
                    dir.join(name).display()
                )));
            }
            jobs.push(Job {
                output: Stream::File(dir.join(name)),
                format,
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
    use crate::config::Stream;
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
        assert_eq!(c.options.path.start.0, [-1.0, 2.0, 90f64.to_radians()]);
        assert_eq!(
            c.jobs,
            [Job {
                input: Stream::Std,
                output: Stream::Std,
                format: Format::Csv,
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
    fn a_planners_file_converts_to_csv_and_only_it_takes_split() {
        let c = convert(&["a/x.traj", "b/y.csv", "--out-dir", "out"]).unwrap();
        assert_eq!(c.jobs[0].output, Stream::File("out/x.csv".into()));
        assert_eq!(c.jobs[0].format, Format::Choreo);
        assert_eq!(c.jobs[1].format, Format::Csv);
        let e = convert(&["a/x.traj", "a/x.csv", "--out-dir", "out"]).unwrap_err();
        assert!(e.contains("would both be written to out/x.csv"), "{e}");
        let c = convert(&["x.traj", "--split", "1", "--differentiate"]).unwrap();
        assert_eq!(
            c.planner,
            ReadOptions {
                split: Some(1),
                differentiate: true
            }
        );
        let e = convert(&["x.csv", "--split", "1"]).unwrap_err();
        assert!(e.contains("--split applies to a Choreo trajectory"), "{e}");
        let e = convert(&["-", "--differentiate"]).unwrap_err();
        assert!(e.contains("<stdin> is read as CSV"), "{e}");
        let c = convert(&["-", "--format", "choreo", "--split", "0"]).unwrap();
        assert_eq!(c.jobs[0].format, Format::Choreo);
        assert_eq!(
            convert(&["x.path"]).unwrap().jobs[0].format,
            Format::PathPlanner
        );
    }

    #[test]
    fn delimiters() {
        use super::super::parse_delimiter;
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
