//! Warnings on stderr, silenced by the global `--quiet`.
//!
//! Errors are always printed (by `main`); warnings — a model's triangle-inequality warning on
//! every `dynamics` call, gravity lost in a URDF, an undefined forward dynamics — go through
//! [`print`], which says nothing once [`silence`] was called.

use std::sync::atomic::{AtomicBool, Ordering};

static QUIET: AtomicBool = AtomicBool::new(false);

/// From now on, [`print`] prints nothing (`--quiet`).
pub fn silence() {
    QUIET.store(true, Ordering::Relaxed);
}

/// Print one warning line (already starting with `warning:` or `note:`) to stderr, unless
/// silenced. A stderr that cannot be written is ignored: a warning is not worth an exit.
pub fn print(line: impl std::fmt::Display) {
    if !QUIET.load(Ordering::Relaxed) {
        use std::io::Write;
        let _ = writeln!(std::io::stderr(), "{line}");
    }
}
