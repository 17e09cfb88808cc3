//! The `omnidrive` binary: parses arguments, opens files, reports errors. All the work is in
//! the library.

mod cli;

use std::fs::File;
use std::io::{self, BufWriter, IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{CommandFactory, Parser};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use cli::{
    CheckArgs, Cli, Command, ConvertConfig, DiffArgs, GenArgs, HeadingRule, Job, OdometryArgs,
    PlotArgs, ShapeName, Stream, delimiter_for,
};
use omnidrive::compare::{self, Tolerance};
use omnidrive::csv_io::RowWriter;
use omnidrive::generate::{Heading, PathSpec, Shape};
use omnidrive::limits;
use omnidrive::odometry::Odometry;
use omnidrive::{Converter, Robot, check::Report};

/// Exit statuses (documented in the README).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Exit {
    /// Success, or a downstream pipe closed early.
    Ok = 0,
    /// A failure of the system (I/O, a full disk); for `diff`, files that differ.
    Failure = 1,
    /// Bad input or usage.
    BadInput = 2,
    /// A limit exceeded (`check` with a trajectory).
    LimitExceeded = 3,
}

/// An input the user gave cannot be used: a missing file, an unwritable output folder.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct BadInput(String);

/// Single files larger than this get a progress bar (on a terminal).
const PROGRESS_BYTES: u64 = 4 << 20;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Convert(args) => args.config().and_then(|c| convert(&c)),
        Command::Check(args) => check(&args),
        Command::Odometry(args) => odometry(&args),
        Command::Gen(args) => generate(&args),
        Command::Plot(args) => plot(&args),
        Command::Diff(args) => diff(&args),
        Command::Completions { shell } => {
            let mut cmd = Cli::command();
            clap_complete::generate(shell, &mut cmd, "omnidrive", &mut io::stdout());
            Ok(Exit::Ok)
        }
    };
    let exit = match result {
        Ok(exit) => exit,
        Err(err) => classify(&err, || eprintln!("omnidrive: {err:#}")),
    };
    ExitCode::from(exit as u8)
}

/// The exit status for an error; `report` prints it unless a closed pipe ends the run quietly.
fn classify(err: &anyhow::Error, report: impl FnOnce()) -> Exit {
    let broken_pipe = err.chain().any(|c| {
        let io = c.downcast_ref::<io::Error>().or_else(|| {
            c.downcast_ref::<omnidrive::Error>()
                .and_then(omnidrive::Error::io_error)
        });
        io.is_some_and(|io| io.kind() == io::ErrorKind::BrokenPipe)
    });
    if broken_pipe {
        return Exit::Ok;
    }
    report();
    for cause in err.chain() {
        if cause.is::<BadInput>() {
            return Exit::BadInput;
        }
        if let Some(e) = cause.downcast_ref::<omnidrive::Error>() {
            return if e.is_bad_input() {
                Exit::BadInput
            } else {
                Exit::Failure
            };
        }
    }
    // Errors raised by the argument checks in `cli` are usage errors; everything else that
    // reaches here without a library error inside is a failure of the system.
    if err.chain().any(|c| c.is::<io::Error>()) {
        Exit::Failure
    } else {
        Exit::BadInput
    }
}

fn load_robot(path: &Path) -> Result<Robot> {
    let bytes = std::fs::read(path)
        .map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        BadInput(format!(
            "{}: not UTF-8 text (byte {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })?;
    Robot::from_yaml(&text).with_context(|| path.display().to_string())
}

fn check(args: &CheckArgs) -> Result<Exit> {
    let robot = load_robot(&args.robot)?;
    let Some(path) = &args.trajectory else {
        let mut out = io::stdout().lock();
        write!(out, "{}", Report::new(&robot))?;
        out.flush()?;
        return Ok(Exit::Ok);
    };
    let input = Stream::from_arg(&Some(path.clone()));
    let mut options = args.path.options()?;
    options.delimiter = delimiter_for(&input, None, b',');
    let converter = Converter::new(&robot, options);
    let report =
        limits::check_limits(&robot, &converter, reader(&input)?).with_context(|| input.name())?;
    let mut out = io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut out, &report).map_err(io::Error::from)?;
        writeln!(out)?;
    } else {
        write!(out, "{report}")?;
    }
    out.flush()?;
    Ok(if report.within_limits {
        Exit::Ok
    } else {
        Exit::LimitExceeded
    })
}

fn odometry(args: &OdometryArgs) -> Result<Exit> {
    let robot = load_robot(&args.robot)?;
    let start = cli::parse_start(args.start.as_deref(), args.heading_unit)?;
    let input = Stream::from_arg(&args.input);
    let output = Stream::from_arg(&args.output);
    let delimiter = delimiter_for(&input, None, b',');
    let source = input.name();
    let reader = reader(&input)?;
    let odometry = Odometry::new(&robot);
    with_output(&output, |out| {
        odometry
            .run(reader, out, start, delimiter)
            .map(|_| ())
            .with_context(|| source.clone())
    })?;
    Ok(Exit::Ok)
}

fn plot(args: &PlotArgs) -> Result<Exit> {
    let input = Stream::from_arg(&args.input);
    let source = input.name();
    let reader = reader(&input)?;
    let title = args.title.clone().unwrap_or_else(|| match &input {
        Stream::File(p) => p
            .file_name()
            .map_or(source.clone(), |n| n.to_string_lossy().into_owned()),
        Stream::Std => "omnidrive".into(),
    });
    let svg = omnidrive::plot::plot(reader, delimiter_for(&input, None, b','), &title)
        .with_context(|| source.clone())?;
    with_output(&Stream::from_arg(&args.output), |out| {
        Ok(out.write_all(svg.as_bytes())?)
    })?;
    Ok(Exit::Ok)
}

fn generate(args: &GenArgs) -> Result<Exit> {
    let shape = match args.shape {
        ShapeName::Line => Shape::Line {
            length: args.length,
        },
        ShapeName::Circle => Shape::Circle {
            radius: args.radius,
        },
        ShapeName::Lemniscate => Shape::Lemniscate {
            radius: args.radius,
        },
        ShapeName::Spin => Shape::Spin { turns: args.turns },
    };
    let spec = PathSpec {
        shape,
        heading: match args.heading {
            HeadingRule::Fixed => Heading::Fixed,
            HeadingRule::Tangent => Heading::Tangent,
        },
        duration: args.duration,
        rate: args.rate,
    };
    let rows = spec.rows()?;
    let output = Stream::from_arg(&args.output);
    let delimiter = delimiter_for(&output, None, b',');
    with_output(&output, |out| {
        let mut w = RowWriter::new(out, None, delimiter);
        w.header(&["t", "x", "y", "phi"].map(String::from))?;
        for (t, [x, y, phi]) in rows {
            w.row(&[t, x, y, phi])?;
        }
        w.finish()?;
        Ok(())
    })?;
    Ok(Exit::Ok)
}

/// Runs `write` on standard output, or on a temporary file renamed to `output` on success.
fn with_output(output: &Stream, write: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    match output {
        Stream::Std => {
            let mut out = BufWriter::with_capacity(1 << 16, io::stdout().lock());
            write(&mut out)?;
            out.flush()?;
        }
        Stream::File(path) => {
            let mut temp = temp_beside(path)?;
            write(&mut temp)?;
            temp.persist(path)
                .map_err(|e| e.error)
                .with_context(|| format!("{}: cannot replace", path.display()))?;
        }
    }
    Ok(())
}

/// Standard input, or the named file.
fn reader(input: &Stream) -> Result<Box<dyn Read + Send>> {
    Ok(match input {
        Stream::Std => Box::new(io::stdin()),
        Stream::File(p) => Box::new(open(p)?),
    })
}

fn open(path: &Path) -> Result<File> {
    File::open(path).map_err(|e| BadInput(format!("{}: cannot open: {e}", path.display())).into())
}

fn diff(args: &DiffArgs) -> Result<Exit> {
    let delimiter = args
        .delimiter
        .as_deref()
        .map(cli::parse_delimiter)
        .transpose()?;
    let expected = Stream::File(args.expected.clone());
    let delimiter = delimiter_for(&expected, delimiter, b',');
    let report = compare::compare(
        open(&args.expected)?,
        open(&args.actual)?,
        Tolerance {
            rtol: args.rtol,
            atol: args.atol,
        },
        args.columns.as_deref(),
        delimiter,
    )
    .with_context(|| format!("{} vs {}", args.expected.display(), args.actual.display()))?;
    let mut out = io::stdout().lock();
    write!(out, "{report}")?;
    out.flush()?;
    Ok(if report.equal() {
        Exit::Ok
    } else {
        Exit::Failure
    })
}

fn convert(config: &ConvertConfig) -> Result<Exit> {
    let robot = load_robot(&config.robot)?;
    if let Some(dir) = &config.out_dir {
        std::fs::create_dir_all(dir)
            .map_err(|e| BadInput(format!("{}: cannot create folder: {e}", dir.display())))?;
    }
    let workers = config.threads.min(config.jobs.len()).max(1);
    // Each conversion can use a reading thread of its own when there are threads to spare.
    let two_threads = config.threads >= 2 * workers;
    let progress = Progress::new(config);
    if config.jobs.len() == 1 {
        let converter = Converter::new(&robot, job_options(config, &config.jobs[0]));
        convert_one(&converter, &config.jobs[0], two_threads, &progress)?;
        progress.finish();
        return Ok(Exit::Ok);
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(workers)
        .build()
        .context("cannot start the worker threads")?;
    let results: Vec<Result<()>> = pool.install(|| {
        config
            .jobs
            .par_iter()
            .map(|job| {
                let converter = Converter::new(&robot, job_options(config, job));
                let done = convert_one(&converter, job, two_threads, &progress);
                progress.file_done();
                done
            })
            .collect()
    });
    progress.finish();
    let mut exit = Exit::Ok;
    let mut failed = 0;
    for err in results.iter().filter_map(|r| r.as_ref().err()) {
        failed += 1;
        exit = exit.max(classify(err, || eprintln!("omnidrive: {err:#}")));
    }
    if failed > 0 {
        eprintln!(
            "omnidrive: {failed} of {} files failed; the others were converted",
            config.jobs.len()
        );
    }
    Ok(exit)
}

/// The conversion options for one file: delimiters follow the file names unless given.
fn job_options(config: &ConvertConfig, job: &Job) -> omnidrive::Options {
    let mut options = config.options;
    options.delimiter = delimiter_for(&job.input, config.delimiter, b',');
    options.output_delimiter = delimiter_for(&job.output, config.delimiter, options.delimiter);
    options
}

fn convert_one(
    converter: &Converter,
    job: &Job,
    two_threads: bool,
    progress: &Progress,
) -> Result<()> {
    let source = job.input.name();
    let input = progress.wrap(reader(&job.input)?);
    with_output(&job.output, |out| {
        let summary = if two_threads {
            converter.run(input, out)
        } else {
            converter.run_on_one_thread(input, out)
        };
        summary
            .map(|s| progress.rows(s.rows))
            .with_context(|| source.clone())
    })
}

/// A temporary file in the output's folder, removed unless it is renamed into place.
fn temp_beside(path: &Path) -> Result<tempfile::NamedTempFile> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    tempfile::Builder::new()
        .prefix(".omnidrive-")
        .suffix(".tmp")
        // As a plain file would be created: 0666 less the umask (tempfile's default is 0600).
        .permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666))
        .tempfile_in(&dir)
        .map_err(|e| {
            BadInput(format!(
                "{}: cannot write in folder {}: {e}",
                path.display(),
                dir.display()
            ))
            .into()
        })
}

/// The progress bar on standard error: only on a terminal, never with --quiet, and only for
/// batches and large single files. Its position is bytes read; its message files and rows/s.
struct Progress {
    bar: Option<ProgressBar>,
    files: usize,
    done: AtomicU64,
    rows: AtomicU64,
    start: Instant,
}

impl Progress {
    fn new(config: &ConvertConfig) -> Self {
        let bytes: u64 = config
            .jobs
            .iter()
            .map(|j| match &j.input {
                Stream::File(p) => std::fs::metadata(p).map_or(0, |m| m.len()),
                Stream::Std => 0,
            })
            .sum();
        let wanted = !config.quiet
            && io::stderr().is_terminal()
            && (config.jobs.len() > 1 || bytes > PROGRESS_BYTES);
        let bar = wanted.then(|| {
            let bar = ProgressBar::with_draw_target(Some(bytes), ProgressDrawTarget::stderr());
            bar.set_style(
                ProgressStyle::with_template(
                    "{msg} [{bar:30}] {binary_bytes}/{binary_total_bytes} ETA {eta}",
                )
                .expect("a valid template")
                .progress_chars("=> "),
            );
            bar
        });
        let progress = Progress {
            bar,
            files: config.jobs.len(),
            done: AtomicU64::new(0),
            rows: AtomicU64::new(0),
            start: Instant::now(),
        };
        progress.update();
        progress
    }

    fn wrap<R: Read + Send + 'static>(&self, input: R) -> Box<dyn Read + Send> {
        match &self.bar {
            Some(bar) => Box::new(bar.wrap_read(input)),
            None => Box::new(input),
        }
    }

    fn rows(&self, n: u64) {
        self.rows.fetch_add(n, Ordering::Relaxed);
        self.update();
    }

    fn file_done(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
        self.update();
    }

    fn update(&self) {
        if let Some(bar) = &self.bar {
            let rate = self.rows.load(Ordering::Relaxed) as f64
                / self.start.elapsed().as_secs_f64().max(1e-3);
            bar.set_message(format!(
                "files {}/{}, {:.2} M rows/s",
                self.done.load(Ordering::Relaxed),
                self.files,
                rate / 1e6
            ));
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
