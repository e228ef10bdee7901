//! A private `XDG_RUNTIME_DIR` for headless runs.
//!
//! On a machine without a desktop session `XDG_RUNTIME_DIR` is unset, and the Vulkan
//! loader's probe of Mesa's Wayland support makes libwayland print `error: XDG_RUNTIME_DIR
//! is invalid or not set in the environment.` once per instance, although nothing is wrong
//! (no window is ever opened). [`prepare_runtime_dir`] points the variable at a private
//! folder (`$TMPDIR/hydromuscle-runtime-<uid>`, mode 0700) when it is unset, so that line
//! goes away; stderr itself is left alone, so real errors still show.

use std::path::PathBuf;

/// Makes (or reuses) `$TMPDIR/hydromuscle-runtime-<uid>` with mode 0700 and sets
/// `XDG_RUNTIME_DIR` to it when the variable is unset or not an absolute path; returns the
/// folder it set, or `None` when it left the environment as it was (already set, or no
/// private folder could be made: an existing one owned by another user or open to others
/// is not used).
///
/// # Safety
///
/// It changes the process environment: call it while the process has a single thread
/// (at the start of `main`), as [`std::env::set_var`] requires.
pub unsafe fn prepare_runtime_dir() -> Option<PathBuf> {
    use std::os::unix::fs::{DirBuilderExt, MetadataExt, PermissionsExt};
    let current = std::env::var_os("XDG_RUNTIME_DIR");
    if current.is_some_and(|v| PathBuf::from(v).is_absolute()) {
        return None;
    }
    let uid = std::fs::metadata("/proc/self").ok()?.uid();
    let dir = std::env::temp_dir().join(format!("hydromuscle-runtime-{uid}"));
    match std::fs::DirBuilder::new().mode(0o700).create(&dir) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
        Err(_) => return None,
    }
    let meta = std::fs::symlink_metadata(&dir).ok()?;
    if !meta.is_dir() || meta.uid() != uid || meta.permissions().mode() & 0o077 != 0 {
        return None;
    }
    // SAFETY: the caller guarantees a single-threaded process (this function's contract).
    unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
    Some(dir)
}
