//! Exit statuses, and the one place that maps an error onto one.
//!
//! 0 ok (also when a downstream pipe closes early); 1 a failure of the system; 2 bad input or
//! usage; and the verdicts, which are not failures: `diff` found differences (1), `check`
//! found a limit exceeded (3). The mapping looks at error types only, never at message text.

use std::io;

/// Exit statuses (documented in the README).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Exit {
    /// Success, or a downstream pipe closed early.
    Ok = 0,
    /// A failure of the system (I/O, a full disk); for `diff`, files that differ.
    Failure = 1,
    /// Bad input or usage.
    BadInput = 2,
    /// A limit exceeded (`check` with a trajectory).
    LimitExceeded = 3,
}

impl Exit {
    /// `diff`'s verdict: the files differ.
    pub const DIFFERENT: Exit = Exit::Failure;
}

/// A usage error: arguments that cannot be used together or are out of range.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Usage(String);

impl Usage {
    pub fn new(message: impl Into<String>) -> Self {
        Usage(message.into())
    }

    /// A library error about an option, reported as usage (naming the flags).
    pub fn from_library(e: omnidrive::Error) -> Self {
        Usage(crate::flags::message(&e))
    }
}

/// A warning that `--strict` made an error: the command stops before anything is written.
#[derive(Debug, thiserror::Error)]
#[error("{0} (an error with --strict)")]
pub struct Strict(String);

/// Whether `--strict` was given: set once, before the command runs.
static STRICT: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Makes every later [`warn`] an error (`--strict`).
pub fn set_strict(strict: bool) {
    STRICT.store(strict, std::sync::atomic::Ordering::Relaxed);
}

/// Whether warnings are errors (`--strict`): a command that would skip a check to stay quiet
/// runs it anyway.
pub fn strict() -> bool {
    STRICT.load(std::sync::atomic::Ordering::Relaxed)
}

/// A warning: `omnidrive: warning: <message>` on standard error; with `--strict`, an error
/// (exit 2) instead, which the caller returns before its output is kept.
pub fn warn(message: std::fmt::Arguments<'_>) -> Result<(), Strict> {
    if strict() {
        return Err(Strict(format!("warning: {message}")));
    }
    say(format_args!("warning: {message}"));
    Ok(())
}

/// Whether a command's warnings matter: said (not `quiet`), or errors (`--strict`). A check
/// that only feeds a warning is skipped otherwise.
pub fn heard(quiet: bool) -> bool {
    !quiet || strict()
}

/// [`warn`], except that a `quiet` command says nothing (`--strict` still makes it an error).
pub fn warn_unless(quiet: bool, message: std::fmt::Arguments<'_>) -> Result<(), Strict> {
    if !heard(quiet) {
        return Ok(());
    }
    warn(message)
}

/// An input the user named cannot be used: a missing file, an unwritable output folder.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// What an error means for the exit status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// A closed pipe downstream: stop quietly with status 0.
    ClosedPipe,
    /// Report the error and exit with this status.
    Report(Exit),
}

/// Classifies `err` by the types in its chain.
pub fn outcome(err: &anyhow::Error) -> Outcome {
    if err
        .chain()
        .filter_map(io_error)
        .any(|io| io.kind() == io::ErrorKind::BrokenPipe)
    {
        return Outcome::ClosedPipe;
    }
    for cause in err.chain() {
        if cause.is::<Usage>()
            || cause.is::<BadInput>()
            || cause.is::<Strict>()
            || cause.is::<clap::Error>()
        {
            return Outcome::Report(Exit::BadInput);
        }
        if let Some(e) = cause.downcast_ref::<omnidrive::Error>() {
            return Outcome::Report(if e.is_bad_input() {
                Exit::BadInput
            } else {
                Exit::Failure
            });
        }
    }
    Outcome::Report(Exit::Failure)
}

/// The I/O error a cause is or holds, if any.
fn io_error<'a>(cause: &'a (dyn std::error::Error + 'static)) -> Option<&'a io::Error> {
    cause.downcast_ref::<io::Error>().or_else(|| {
        cause
            .downcast_ref::<omnidrive::Error>()
            .and_then(omnidrive::Error::io_error)
    })
}

/// Prints `err` once (unless a closed pipe ends the run quietly) and returns its status.
pub fn report(err: &anyhow::Error) -> Exit {
    match outcome(err) {
        Outcome::ClosedPipe => Exit::Ok,
        Outcome::Report(exit) => {
            say(format_args!("{}", crate::flags::render(err)));
            exit
        }
    }
}

/// Writes `omnidrive: <message>` and a newline to standard error, ignoring failures: a full
/// disk or a closed stderr must not turn an error report into a panic (`eprintln!` panics).
pub fn say(message: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let _ = writeln!(io::stderr().lock(), "omnidrive: {message}");
}

/// Prints a verdict's report with `print`, then returns the verdict: a downstream pipe that
/// closes early only stops the printing, it never changes the status (`diff a b | head -1`
/// still exits 1). Another write failure (a full disk) is reported on standard error and
/// makes a success a failure (1), but keeps a verdict that is more than that (`check`'s 3: the
/// limit is exceeded whether or not its table could be written).
pub fn print_verdict(
    verdict: Exit,
    print: impl FnOnce(&mut dyn io::Write) -> io::Result<()>,
) -> anyhow::Result<Exit> {
    let mut out = io::stdout().lock();
    let written = print(&mut out).and_then(|()| io::Write::flush(&mut out));
    let (status, failure) = verdict_after(verdict, written);
    if let Some(e) = failure {
        report(&e);
    }
    Ok(status)
}

/// The status of `verdict` once its report was written with `written`, and the write error
/// to report, if any.
fn verdict_after(verdict: Exit, written: io::Result<()>) -> (Exit, Option<anyhow::Error>) {
    match written {
        Ok(()) => (verdict, None),
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => (verdict, None),
        Err(e) => {
            let e = anyhow::Error::from(e).context("standard output");
            let failure = match outcome(&e) {
                Outcome::Report(exit) => exit,
                Outcome::ClosedPipe => Exit::Ok,
            };
            (verdict.max(failure), Some(e))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use anyhow::Context;

    #[test]
    fn statuses_follow_the_error_types() {
        let usage = anyhow::Error::from(Usage::new("--jobs must be at least 1"));
        assert_eq!(outcome(&usage), Outcome::Report(Exit::BadInput));
        let bad: anyhow::Result<()> = Err(omnidrive::Error::Empty.into());
        let bad = bad.context("a.csv").unwrap_err();
        assert_eq!(outcome(&bad), Outcome::Report(Exit::BadInput));
        let io = anyhow::Error::from(omnidrive::Error::Io(io::Error::other("disk")));
        assert_eq!(outcome(&io), Outcome::Report(Exit::Failure));
        let pipe = anyhow::Error::from(io::Error::from(io::ErrorKind::BrokenPipe));
        assert_eq!(outcome(&pipe.context("out")), Outcome::ClosedPipe);
        let other = anyhow::anyhow!("something else");
        assert_eq!(outcome(&other), Outcome::Report(Exit::Failure));
    }

    #[test]
    fn a_failed_write_of_a_verdict_keeps_a_verdict_above_failure() {
        let full = || Err(io::Error::other("No space left on device"));
        let status = |verdict, written| {
            let (exit, failure) = verdict_after(verdict, written);
            (exit, failure.map(|e| format!("{e:#}")))
        };
        let reported = Some("standard output: No space left on device".to_string());
        assert_eq!(
            status(Exit::LimitExceeded, full()),
            (Exit::LimitExceeded, reported.clone())
        );
        assert_eq!(status(Exit::Ok, full()), (Exit::Failure, reported.clone()));
        assert_eq!(status(Exit::DIFFERENT, full()), (Exit::Failure, reported));
        let pipe = Err(io::Error::from(io::ErrorKind::BrokenPipe));
        assert_eq!(status(Exit::Ok, pipe), (Exit::Ok, None));
        assert_eq!(
            status(Exit::LimitExceeded, Ok(())),
            (Exit::LimitExceeded, None)
        );
    }
}
