//! The progress bar on standard error: only on a terminal, never with --quiet, and only for
//! batches and large single files.

use std::io::{IsTerminal, Read};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::config::{ConvertConfig, Stream};

/// Single files larger than this get a progress bar (on a terminal).
const PROGRESS_BYTES: u64 = 4 << 20;

/// The progress bar on standard error: only on a terminal, never with --quiet, and only for
/// batches and large single files. Its position is bytes read; its message files and rows/s.
pub struct Progress {
    bar: Option<ProgressBar>,
    files: usize,
    done: AtomicU64,
    rows: AtomicU64,
    start: Instant,
}

impl Progress {
    pub fn new(config: &ConvertConfig) -> Self {
        let bytes: u64 = config
            .jobs
            .iter()
            .map(|j| match &j.input {
                Stream::File(p) => std::fs::metadata(p).map_or(0, |m| m.len()),
                Stream::Std => 0,
            })
            .sum();
        let wanted = !config.quiet
            && std::io::stderr().is_terminal()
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

    pub fn wrap<R: Read + Send + 'static>(&self, input: R) -> Box<dyn Read + Send> {
        match &self.bar {
            Some(bar) => Box::new(bar.wrap_read(input)),
            None => Box::new(input),
        }
    }

    pub fn rows(&self, n: u64) {
        self.rows.fetch_add(n, Ordering::Relaxed);
        self.update();
    }

    pub fn file_done(&self) {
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

    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
