//! Opening inputs and writing outputs: standard streams, or files replaced only on success
//! through a temporary file beside them.

use std::fs::File;
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::config::Stream;
use crate::exit::BadInput;

/// Runs `write` on standard output, or on a temporary file renamed to `output` on success.
pub fn with_output(
    output: &Stream,
    write: impl FnOnce(&mut dyn Write) -> Result<()>,
) -> Result<()> {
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
pub fn reader(input: &Stream) -> Result<Box<dyn Read + Send>> {
    Ok(match input {
        Stream::Std => Box::new(io::stdin()),
        Stream::File(p) => Box::new(open(p)?),
    })
}

pub fn open(path: &Path) -> Result<File> {
    File::open(path).map_err(|e| BadInput(format!("{}: cannot open: {e}", path.display())).into())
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

/// Reads and validates a robot file; its problems are bad input, named after the file.
pub fn load_robot(path: &Path) -> Result<omnidrive::Robot> {
    let bytes = std::fs::read(path)
        .map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        BadInput(format!(
            "{}: not UTF-8 text (byte {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })?;
    omnidrive::Robot::from_yaml(&text).with_context(|| path.display().to_string())
}
