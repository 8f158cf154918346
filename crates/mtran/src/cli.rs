//! What the commands (`plan`, `bench`, `model`, `simulate`, `mjcf`, `learn`, `generate`,
//! `reconfig`) share: how they report bad input ([`fail`], exit code [`BAD_INPUT`]), the
//! flags Ctrl-C sets ([`CtrlC`], exit code [`INTERRUPTED`]) and the progress bar of a motion
//! model's build ([`BuildBar`]).

use crate::model::BuildProgress;
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Display;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Exit code of bad input (and of a failure that is not the command's answer).
pub const BAD_INPUT: u8 = 2;

/// Exit code of a command stopped by Ctrl-C before its end.
pub const INTERRUPTED: u8 = 130;

/// Prints `error: {msg}` on stderr and returns exit code [`BAD_INPUT`].
pub fn fail(msg: impl Display) -> ExitCode {
    fail_as("error", msg)
}

/// Prints `{who}: {msg}` on stderr and returns exit code [`BAD_INPUT`] (for a command that
/// names itself in its messages, as `mjcf` does).
pub fn fail_as(who: &str, msg: impl Display) -> ExitCode {
    eprintln!("{who}: {msg}");
    ExitCode::from(BAD_INPUT)
}

/// Prints `error: {msg}` on stderr and returns exit code [`INTERRUPTED`].
pub fn interrupted(msg: impl Display) -> ExitCode {
    eprintln!("error: {msg}");
    ExitCode::from(INTERRUPTED)
}

/// The flags a command's Ctrl-C handler sets ([`CtrlC::install`]).
#[derive(Clone, Debug, Default)]
pub struct CtrlC {
    /// Set by the first Ctrl-C (and left set): stop the work (planning, a build, a sweep).
    pub cancel: Arc<AtomicBool>,
    /// Set by the second Ctrl-C and any later one: stop what the first one left to finish
    /// (`plan`'s replay).
    pub again: Arc<AtomicBool>,
}

impl CtrlC {
    /// Installs the process's Ctrl-C handler, which sets [`CtrlC::cancel`] and then
    /// [`CtrlC::again`]. Call it once per process; where no handler can be installed the flags
    /// stay unset and Ctrl-C ends the process as usual.
    pub fn install() -> Self {
        let flags = Self::default();
        let (c, a) = (flags.cancel.clone(), flags.again.clone());
        let _ = ctrlc::set_handler(move || {
            if c.swap(true, Ordering::Relaxed) {
                a.store(true, Ordering::Relaxed);
            }
        });
        flags
    }

    /// Whether Ctrl-C was pressed.
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// The progress bar of a motion model's build (entries done of all) on stderr, drawn only
/// when stderr is a terminal.
#[derive(Debug)]
pub struct BuildBar(ProgressBar);

impl BuildBar {
    /// A bar drawn with `template` (indicatif's syntax: `{bar:40}`, `{pos}` entries done of
    /// `{len}`, `{elapsed_precise}`, `{eta}`); it starts empty, its length unknown until the
    /// first [`BuildBar::show`].
    pub fn new(template: &str) -> Self {
        let bar = ProgressBar::new(0);
        bar.set_style(ProgressStyle::with_template(template).expect("a valid template"));
        Self(bar)
    }

    /// Shows the build's progress `p`.
    pub fn show(&self, p: BuildProgress) {
        self.0.set_length(p.total as u64);
        self.0.set_position(p.done as u64);
    }

    /// Clears the bar from the terminal.
    pub fn finish(&self) {
        self.0.finish_and_clear();
    }
}
