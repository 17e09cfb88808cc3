//! The `omnidrive` binary: parses arguments, opens files, reports errors. All the work is in
//! the library.

mod cli;

use std::fs::File;
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Parser;

use cli::{Cli, Command, ConvertConfig, Stream};
use omnidrive::{Converter, Robot, check::Report};

/// Exit statuses (documented in the README).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Exit {
    /// Success, or a downstream pipe closed early.
    Ok = 0,
    /// A failure of the system: I/O, a full disk.
    Failure = 1,
    /// Bad input or usage.
    BadInput = 2,
}

/// An input the user gave cannot be used: a missing file, an unwritable output folder.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct BadInput(String);

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Convert(args) => args.config().and_then(|c| convert(&c)),
        Command::Check(args) => check(&args.robot),
    };
    let exit = match result {
        Ok(()) => Exit::Ok,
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
        if cause.is::<BadInput>() || cause.is::<clap::Error>() {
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

fn check(robot: &Path) -> Result<()> {
    let robot = load_robot(robot)?;
    let mut out = io::stdout().lock();
    write!(out, "{}", Report::new(&robot))?;
    out.flush()?;
    Ok(())
}

fn convert(config: &ConvertConfig) -> Result<()> {
    let robot = load_robot(&config.robot)?;
    let converter = Converter::new(&robot, config.options);
    let input: Box<dyn Read + Send> = match &config.input {
        Stream::Std => Box::new(io::stdin()),
        Stream::File(p) => Box::new(
            File::open(p).map_err(|e| BadInput(format!("{}: cannot open: {e}", p.display())))?,
        ),
    };
    let source = config.input.name();
    match &config.output {
        Stream::Std => {
            let out = BufWriter::with_capacity(1 << 16, io::stdout().lock());
            converter.run(input, out).with_context(|| source)?;
        }
        Stream::File(path) => {
            let temp = temp_beside(path)?;
            let mut out = BufWriter::with_capacity(1 << 16, temp);
            converter.run(input, &mut out).with_context(|| source)?;
            let temp = out
                .into_inner()
                .map_err(|e| e.into_error())
                .with_context(|| format!("{}: cannot write", path.display()))?;
            temp.persist(path)
                .map_err(|e| e.error)
                .with_context(|| format!("{}: cannot replace", path.display()))?;
        }
    }
    Ok(())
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
