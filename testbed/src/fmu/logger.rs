//! The FMU's own messages: the `fmi` crate hands every message an FMU logs (through the
//! FMI logger callback, for FMI 2 and 3) to the `log` crate; [`install`] sets a logger that
//! keeps, per thread, the last warning or error an FMU logged, so that a failed FMI call
//! can say why ([`since`]). FMU instances of the `fmi` crate are not `Send` and log on the
//! thread that calls them, so parallel runs keep apart. Messages of other crates are
//! ignored.
//!
//! If the host program has set a `log` logger of its own, [`install`] leaves it and FMU
//! errors carry only the FMI status.

use std::cell::RefCell;

thread_local! {
    /// (messages logged so far on this thread, the last one)
    static LAST: RefCell<(u64, Option<String>)> = const { RefCell::new((0, None)) };
}

struct FmuLogger;

/// Whether `record` comes from an FMU through the `fmi` crate's logger callbacks (FMI 3:
/// module path `fmu`; FMI 2: `logger`).
fn from_fmu(record: &log::Record<'_>) -> bool {
    matches!(record.module_path(), Some("fmu") | Some("logger"))
}

impl log::Log for FmuLogger {
    fn enabled(&self, _: &log::Metadata<'_>) -> bool {
        true
    }

    fn log(&self, record: &log::Record<'_>) {
        if !from_fmu(record) || record.level() > log::Level::Warn {
            return;
        }
        let text = record.args().to_string();
        LAST.with(|l| {
            let mut l = l.borrow_mut();
            l.0 += 1;
            l.1 = Some(text);
        });
    }

    fn flush(&self) {}
}

static LOGGER: FmuLogger = FmuLogger;

/// Installs the logger (once; later calls and a host's own logger leave it as it is).
pub fn install() {
    let _ = log::set_logger(&LOGGER);
}

/// A mark of this thread's message count, for [`since`].
pub fn mark() -> u64 {
    LAST.with(|l| l.borrow().0)
}

/// The last warning or error an FMU logged on this thread after `mark`, if any.
pub fn since(mark: u64) -> Option<String> {
    LAST.with(|l| {
        let l = l.borrow();
        (l.0 > mark).then(|| l.1.clone()).flatten()
    })
}

/// `status` with the FMU's message since `mark` appended: `Error: <the FMU's reason>`.
pub fn with_reason(status: &dyn std::fmt::Debug, mark: u64) -> String {
    match since(mark) {
        Some(m) => format!("{status:?}: {m}"),
        None => format!("{status:?} (the FMU logged no reason)"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_fmu_message_since_a_mark_is_kept_and_others_are_not() {
        install();
        let m = mark();
        assert_eq!(since(m), None);
        let fmu = |text: &str, path: &'static str, level| {
            log::logger().log(
                &log::Record::builder()
                    .args(format_args!("{text}"))
                    .level(level)
                    .module_path(Some(path))
                    .build(),
            )
        };
        fmu("ignored: another crate", "wgpu", log::Level::Error);
        fmu("ignored: info", "fmu", log::Level::Info);
        assert_eq!(since(m), None);
        fmu("first", "fmu", log::Level::Warn);
        fmu(
            "recruitment.mode = 7 must be 0, 1 or 2",
            "logger",
            log::Level::Error,
        );
        assert_eq!(
            since(m).as_deref(),
            Some("recruitment.mode = 7 must be 0, 1 or 2")
        );
        assert_eq!(since(mark()), None, "nothing after a new mark");
        assert!(with_reason(&"Error", m).ends_with("must be 0, 1 or 2"));
    }
}
