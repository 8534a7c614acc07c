//! Progress display on stderr: shown only when stderr is a terminal, `--quiet` is not given
//! and the work has already taken a second (short runs print nothing extra).

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

const DELAY: Duration = Duration::from_secs(1);

/// A bar (known length) or spinner (unknown), hidden for the first second.
pub struct Progress {
    bar: ProgressBar,
    enabled: bool,
    shown: bool,
    start: Instant,
    done: Arc<AtomicBool>,
}

impl Progress {
    fn new(bar: ProgressBar, quiet: bool) -> Self {
        bar.set_draw_target(ProgressDrawTarget::hidden());
        let enabled = !quiet && std::io::stderr().is_terminal();
        Self { bar, enabled, shown: false, start: Instant::now(), done: Arc::new(AtomicBool::new(false)) }
    }

    /// A bar to `len` units of work (`update` advances it).
    pub fn bar(len: u64, message: &str, quiet: bool) -> Self {
        let bar = ProgressBar::new(len);
        let style = ProgressStyle::with_template("{msg} [{bar:40}] {percent:>3}% ({elapsed})")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
        bar.set_style(style);
        bar.set_message(message.to_string());
        Self::new(bar, quiet)
    }

    /// A spinner for one blocking call; it appears from a timer thread after a second.
    pub fn spinner(message: &str, quiet: bool) -> Self {
        let bar = ProgressBar::new_spinner();
        bar.set_message(message.to_string());
        let p = Self::new(bar, quiet);
        if p.enabled {
            let (bar, done) = (p.bar.clone(), p.done.clone());
            std::thread::spawn(move || {
                std::thread::sleep(DELAY);
                if !done.load(Ordering::SeqCst) {
                    bar.set_draw_target(ProgressDrawTarget::stderr());
                    bar.enable_steady_tick(Duration::from_millis(100));
                }
            });
        }
        p
    }

    /// Sets the bar's position, showing it once a second has passed.
    pub fn update(&mut self, pos: u64) {
        if self.enabled && !self.shown && self.start.elapsed() >= DELAY {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        self.bar.set_position(pos);
    }

    /// Removes the bar or spinner.
    pub fn finish(&self) {
        self.done.store(true, Ordering::SeqCst);
        self.bar.finish_and_clear();
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.finish();
    }
}
