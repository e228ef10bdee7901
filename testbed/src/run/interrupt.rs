//! Ctrl-C and `kill`: [`install`] (the command line calls it once) turns SIGINT and
//! SIGTERM into a request that runs see through [`requested`] after each step; they stop
//! there, finish their MP4, write `summary.json` with `"status": "interrupted"` and the
//! simulated time reached, and put their run folder in place ([`crate::run::folder`]). A
//! second signal while they do ends the process at once (exit code 130); the next run
//! cleans up what that leaves.
//!
//! Without [`install`] (a library user, the report) [`requested`] stays `false`.

use crate::error::{Result, TestbedError};
use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Exit code of a process stopped by SIGINT (128 + 2), the shell's convention.
pub const EXIT_INTERRUPTED: u8 = 130;

/// Installs the SIGINT / SIGTERM handler (once per process).
pub fn install() -> Result<()> {
    ctrlc::set_handler(|| {
        if REQUESTED.swap(true, Ordering::SeqCst) {
            // a second signal: stop now
            std::process::exit(i32::from(EXIT_INTERRUPTED));
        }
        eprintln!(
            "\ninterrupt: stopping after this step; the run folder keeps the run so far \
             (press Ctrl-C again to quit at once)"
        );
    })
    .map_err(|e| TestbedError::invalid("signal handler", e, "cannot be installed"))
}

/// Whether SIGINT or SIGTERM has arrived since [`install`].
pub fn requested() -> bool {
    REQUESTED.load(Ordering::Relaxed)
}
