//! Temporary output files that a signal must not leave behind.
//!
//! Every temporary file is registered here while it lives. The first one starts a thread that
//! waits for SIGINT, SIGTERM and SIGHUP (signal-hook); on one it removes every registered file,
//! so the previous output stays intact, and exits with status 128 + the signal's number. The
//! registry's lock is held while a file is created, renamed into place or removed, so a signal
//! never races a rename. If the thread cannot be started the signals keep their default action.

use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, Once};

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
use tempfile::NamedTempFile;

/// The temporary files alive now.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn live() -> MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Starts the signal thread once, and returns when its handlers are installed.
fn watch_signals() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let (ready, installed) = std::sync::mpsc::channel();
        let spawned = std::thread::Builder::new()
            .name("signals".into())
            .stack_size(256 << 10)
            .spawn(move || {
                // Installed on this thread, so a thread that cannot start leaves the default
                // actions in place rather than signals that nobody acts on.
                let Ok(mut signals) =
                    signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
                else {
                    let _ = ready.send(());
                    return;
                };
                let _ = ready.send(());
                if let Some(signal) = signals.forever().next() {
                    let files = live();
                    for path in files.iter() {
                        let _ = std::fs::remove_file(path);
                    }
                    std::process::exit(128 + signal);
                }
            });
        if spawned.is_ok() {
            let _ = installed.recv();
        }
    });
}

/// A registered temporary file: removed when dropped, by a signal, or renamed by `persist`.
pub struct LiveTemp {
    file: Option<NamedTempFile>,
}

impl LiveTemp {
    /// Creates a temporary file with `make` and registers it, under the registry's lock.
    pub fn create(make: impl FnOnce() -> io::Result<NamedTempFile>) -> io::Result<Self> {
        watch_signals();
        let mut files = live();
        let file = make()?;
        files.push(file.path().to_path_buf());
        Ok(LiveTemp { file: Some(file) })
    }

    /// The open file.
    pub fn file(&mut self) -> &mut std::fs::File {
        self.file
            .as_mut()
            .expect("present until persisted")
            .as_file_mut()
    }

    /// Renames the file onto `dest` and unregisters it.
    pub fn persist(mut self, dest: &Path) -> io::Result<()> {
        let mut files = live();
        let file = self.file.take().expect("present until persisted");
        let path = file.path().to_path_buf();
        let result = file.persist(dest).map(drop).map_err(|e| e.error);
        files.retain(|p| *p != path);
        result
    }
}

impl Drop for LiveTemp {
    fn drop(&mut self) {
        if let Some(file) = self.file.take() {
            let mut files = live();
            let path = file.path().to_path_buf();
            drop(file);
            files.retain(|p| *p != path);
        }
    }
}
