//! Opening inputs and writing outputs: standard streams, or files replaced only on success
//! through a temporary file beside them.
//!
//! The rules (README, "Errors and exit codes"): an output is never the same file as an input;
//! only a regular file (or a new path) is replaced through a temporary file and a rename, and
//! anything else (a FIFO, a character device such as /dev/null, /dev/stdout) is written
//! straight through; a folder is never an input or an output; a signal removes the temporary
//! files (see `cleanup`).

mod cleanup;

use std::fs::{self, File};
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::config::Stream;
use crate::exit::{BadInput, Exit};

/// Robot files larger than this are refused before parsing (a robot file is a few hundred
/// bytes; /dev/zero would otherwise grow without limit).
const MAX_ROBOT_BYTES: u64 = 1 << 20;

/// Runs `write` on standard output, or on `output`: a regular file (or a new path) through a
/// temporary file renamed into place on success, anything else straight through. The output
/// is checked and opened before `write` starts, so a bad output fails before any work.
pub fn with_output(
    output: &Stream,
    write: impl FnOnce(&mut dyn Write) -> Result<()>,
) -> Result<()> {
    match output {
        Stream::Std => {
            let mut out = Named {
                inner: BufWriter::with_capacity(1 << 16, io::stdout().lock()),
                name: "standard output".into(),
            };
            held(&mut out, write)?;
            out.flush()?;
        }
        Stream::File(path) => match target(path)? {
            Target::Replace(dest) => {
                let mut temp = temp_beside(path, &dest)?;
                write(&mut Named {
                    inner: temp.file(),
                    name: path.display().to_string(),
                })?;
                temp.persist(&dest)
                    .with_context(|| format!("{}: cannot replace", path.display()))?;
            }
            Target::Through => {
                let mut file = fs::OpenOptions::new()
                    .append(true)
                    .open(path)
                    .map_err(|e| BadInput(format!("{}: cannot open: {e}", path.display())))?;
                held(
                    &mut Named {
                        inner: &mut file,
                        name: path.display().to_string(),
                    },
                    write,
                )?;
                file.flush()?;
            }
        },
    }
    Ok(())
}

/// Runs `write` on `out`, a stream written straight through; with `--strict` on a buffer
/// first, copied to `out` only once `write` has finished: a warning that `--strict` makes an
/// error then leaves nothing written there either (without it, the rows stream as made).
fn held(out: &mut dyn Write, write: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    if !crate::exit::strict() {
        return write(out);
    }
    let mut buffer = Vec::new();
    write(&mut buffer)?;
    out.write_all(&buffer)?;
    Ok(())
}

/// A failure to write the output, named as such: a full disk on standard output is reported
/// as standard output's, not as the input file's.
#[derive(Debug)]
pub struct OutputFailed {
    pub name: String,
    pub source: io::Error,
}

impl std::fmt::Display for OutputFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.name, self.source)
    }
}

impl std::error::Error for OutputFailed {}

/// A writer whose errors say they happened on the output.
struct Named<W> {
    inner: W,
    name: String,
}

impl<W: Write> Named<W> {
    fn tag(&self, e: io::Error) -> io::Error {
        io::Error::new(
            e.kind(),
            OutputFailed {
                name: self.name.clone(),
                source: e,
            },
        )
    }
}

impl<W: Write> Write for Named<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.inner.write(buf).map_err(|e| self.tag(e))
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.inner.write_all(buf).map_err(|e| self.tag(e))
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush().map_err(|e| self.tag(e))
    }
}

/// True when `err` is a failure to write the output (so it should not be named after the
/// input being read).
pub fn is_output_failure(err: &omnidrive::Error) -> bool {
    err.io_error()
        .and_then(|e| e.get_ref())
        .is_some_and(|inner| inner.is::<OutputFailed>())
}

/// How an output file is written.
#[derive(Debug, PartialEq, Eq)]
enum Target {
    /// Through a temporary file renamed onto this path (the output, or a symlink's target).
    Replace(PathBuf),
    /// Straight into the existing file: a FIFO, a device, a descriptor under /dev or /proc.
    Through,
}

/// Decides how `path` is written; a folder (or a symlink to one) is bad input.
fn target(path: &Path) -> Result<Target> {
    let folder = || BadInput(format!("{}: is a folder, expected a file", path.display()));
    let meta = match fs::symlink_metadata(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return Ok(Target::Replace(path.to_path_buf()));
        }
        Err(e) => return Err(BadInput(format!("{}: cannot use: {e}", path.display())).into()),
        Ok(m) => m,
    };
    let kind = meta.file_type();
    if kind.is_file() {
        return Ok(Target::Replace(path.to_path_buf()));
    }
    if kind.is_dir() {
        return Err(folder().into());
    }
    if !kind.is_symlink() {
        return Ok(Target::Through);
    }
    match fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(folder().into()),
        // A symlink to a regular file: replace the file it names, keep the link. Links into
        // /dev or /proc (/dev/stdout, /proc/self/fd/1) name descriptors, never renamed over.
        Ok(m) if m.is_file() && !through_descriptors(path) => match fs::canonicalize(path) {
            Ok(real) => Ok(Target::Replace(real)),
            Err(_) => Ok(Target::Through),
        },
        _ => Ok(Target::Through),
    }
}

/// True when `path` or a link on the way to its file is under /dev or /proc: /dev/stdout and
/// /proc/self/fd/1 name an open descriptor (a file the shell opened, maybe for appending).
fn through_descriptors(path: &Path) -> bool {
    let mut at = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    for _ in 0..40 {
        if at.starts_with("/dev") || at.starts_with("/proc") {
            return true;
        }
        match fs::read_link(&at) {
            Ok(next) => at = at.parent().map_or(next.clone(), |dir| dir.join(&next)),
            Err(_) => return false,
        }
    }
    true
}

/// Refuses, before any work, an output that is the same file as an input (compared by device
/// and inode, so a symlink, a hard link or another spelling of the path is caught).
pub fn refuse_overwrite<'a>(
    inputs: impl IntoIterator<Item = &'a Path>,
    outputs: impl IntoIterator<Item = &'a Path>,
) -> Result<()> {
    use std::os::unix::fs::MetadataExt;
    let id = |p: &Path| {
        fs::metadata(p)
            .ok()
            .filter(|m| m.is_file())
            .map(|m| (m.dev(), m.ino()))
    };
    let inputs: Vec<&Path> = inputs.into_iter().collect();
    // A folder read as an input (a rosbag2 bag) holds its files: none is written over.
    let folders: Vec<(&Path, std::path::PathBuf)> = inputs
        .iter()
        .filter_map(|p| Some((*p, fs::canonicalize(p).ok().filter(|c| c.is_dir())?)))
        .collect();
    let inputs: Vec<(&Path, (u64, u64))> = inputs
        .into_iter()
        .filter_map(|p| id(p).map(|i| (p, i)))
        .collect();
    for output in outputs {
        let parent = match output.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        if let Ok(parent) = fs::canonicalize(parent)
            && let Some((folder, _)) = folders.iter().find(|(_, f)| parent.starts_with(f))
        {
            return Err(BadInput(format!(
                "{}: is inside the input folder {}; refusing to write into an input",
                output.display(),
                folder.display()
            ))
            .into());
        }
        let Some(out_id) = id(output) else { continue };
        if let Some((input, _)) = inputs.iter().find(|(_, i)| *i == out_id) {
            return Err(BadInput(format!(
                "{}: is the same file as the input {}; refusing to write over an input",
                output.display(),
                input.display()
            ))
            .into());
        }
    }
    Ok(())
}

impl Stream {
    /// The named file, if this is one.
    pub fn path(&self) -> Option<&Path> {
        match self {
            Stream::Std => None,
            Stream::File(p) => Some(p),
        }
    }
}

/// Standard input, or the named file.
pub fn reader(input: &Stream) -> Result<Box<dyn Read + Send>> {
    Ok(match input {
        Stream::Std => Box::new(io::stdin()),
        Stream::File(p) => Box::new(open(p)?),
    })
}

/// Opens an input file; a missing file or a folder is bad input.
pub fn open(path: &Path) -> Result<File> {
    let file =
        File::open(path).map_err(|e| BadInput(format!("{}: cannot open: {e}", path.display())))?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err(BadInput(format!("{}: is a folder, expected a file", path.display())).into());
    }
    Ok(file)
}

/// A temporary file beside `shown` (the output as the user named it) in `dest`'s folder,
/// removed unless it is renamed into place, and removed by a signal too.
fn temp_beside(shown: &Path, dest: &Path) -> Result<cleanup::LiveTemp> {
    let dir = match dest.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    cleanup::LiveTemp::create(|| {
        tempfile::Builder::new()
            .prefix(".omnidrive-")
            .suffix(".tmp")
            // As a plain file would be created: 0666 less the umask (tempfile's default is 0600).
            .permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666))
            .tempfile_in(&dir)
    })
    .map_err(|e| {
        let message = format!(
            "{}: cannot write in folder {}: {e}",
            shown.display(),
            dir.display()
        );
        if is_about_the_path(&e) {
            BadInput(message).into()
        } else {
            // Too many open files, a full disk, an I/O error: the system, not the input.
            anyhow::Error::new(e).context(format!(
                "{}: cannot create a temporary file in folder {}",
                shown.display(),
                dir.display()
            ))
        }
    })
}

/// True when an error creating a file is about the path the user named (missing, not a
/// folder, not writable) rather than a failure of the system.
fn is_about_the_path(e: &io::Error) -> bool {
    use io::ErrorKind::*;
    matches!(
        e.kind(),
        NotFound | PermissionDenied | NotADirectory | IsADirectory | ReadOnlyFilesystem
    )
}

/// Reads and validates a robot file; its problems are bad input, named after the file.
pub fn load_robot(path: &Path) -> Result<omnidrive::Robot> {
    let cannot_read = |e: io::Error| BadInput(format!("{}: cannot read: {e}", path.display()));
    let file = File::open(path).map_err(cannot_read)?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err(BadInput(format!("{}: is a folder, expected a file", path.display())).into());
    }
    let mut bytes = Vec::new();
    file.take(MAX_ROBOT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot_read)?;
    if bytes.len() as u64 > MAX_ROBOT_BYTES {
        return Err(BadInput(format!(
            "{}: larger than {} MiB, not a robot file",
            path.display(),
            MAX_ROBOT_BYTES >> 20
        ))
        .into());
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        BadInput(format!(
            "{}: not UTF-8 text (byte {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })?;
    omnidrive::Robot::from_yaml(&text).with_context(|| path.display().to_string())
}

/// Prints a completion script: generated in memory, then written, so a full disk or a closed
/// pipe is an error to report (or a quiet end), not a panic inside clap_complete.
pub fn completions(shell: clap_complete::Shell, cmd: &mut clap::Command) -> Result<Exit> {
    let mut script = Vec::new();
    clap_complete::generate(shell, cmd, "omnidrive", &mut script);
    let mut out = io::stdout().lock();
    out.write_all(&script)
        .and_then(|()| out.flush())
        .context("standard output")?;
    Ok(Exit::Ok)
}

/// Warns when the first time of a CSV file looks like an epoch and is read as written: its
/// steps lose digits as doubles. Standard input (which cannot be read twice) and anything but
/// a regular file are not looked at; a file that cannot be read is left to the reading proper.
pub fn warn_epoch(
    source: &crate::config::Source,
    delimiter: u8,
    columns: &omnidrive::io::Columns,
) -> Result<(), crate::exit::Strict> {
    if source.format != omnidrive::planner::Format::Csv {
        return Ok(());
    }
    let Some(path) = source.stream.path().filter(|p| p.is_file()) else {
        return Ok(());
    };
    let Ok(file) = File::open(path) else {
        return Ok(());
    };
    if let Ok(Some(t)) = omnidrive::io::epoch_start(file, delimiter, columns) {
        crate::exit::warn(format_args!(
            "{}: {}: pass --time-origin first to count from the first row, exactly",
            path.display(),
            omnidrive::io::epoch_words(t)
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_disk_or_too_many_files_is_the_system_not_the_path() {
        for (code, about_path) in [(2, true), (13, true), (20, true), (24, false), (28, false)] {
            let e = io::Error::from_raw_os_error(code);
            assert_eq!(is_about_the_path(&e), about_path, "errno {code}");
        }
    }

    #[test]
    fn only_regular_files_and_new_paths_are_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("a.csv");
        fs::write(&file, "x").unwrap();
        assert_eq!(target(&file).unwrap(), Target::Replace(file.clone()));
        let new = dir.path().join("new.csv");
        assert_eq!(target(&new).unwrap(), Target::Replace(new));
        assert!(target(dir.path()).is_err());
        assert_eq!(target(Path::new("/dev/null")).unwrap(), Target::Through);
        assert_eq!(target(Path::new("/dev/stdout")).unwrap(), Target::Through);
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink(&file, &link).unwrap();
        assert_eq!(
            target(&link).unwrap(),
            Target::Replace(fs::canonicalize(&file).unwrap())
        );
    }
}
