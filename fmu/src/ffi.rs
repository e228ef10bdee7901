//! The C side of every entry point: C strings and arrays from raw pointers (null and
//! empty handled), the instance behind a handle, and panic containment, so that nothing
//! panics across the FFI boundary.

use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::instance::Instance;
use crate::model::FmuModel;
use crate::state_machine::ModelState;
use crate::types::{FmiResult, Status};

/// Converts a C string to Rust (None for null); invalid UTF-8 is replaced.
///
/// # Safety
/// `s` is null or a valid zero-terminated string.
pub unsafe fn c_str(s: *const c_char) -> Option<String> {
    if s.is_null() {
        None
    } else {
        Some(
            unsafe { std::ffi::CStr::from_ptr(s) }
                .to_string_lossy()
                .into_owned(),
        )
    }
}

/// Builds a slice from a C array, treating (null, 0) as empty.
///
/// # Safety
/// `p` is null or points to `n` valid elements.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// Builds a mutable slice from a C array, treating (null, 0) as empty.
///
/// # Safety
/// `p` is null or points to `n` valid elements.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// Runs `body` on the instance behind `c`, catching panics: a null instance gives
/// `Error`, a panic is logged through the importer's logger (only there: see
/// [`contain`]), puts the instance in the `Error` state and gives `Error`.
///
/// # Safety
/// `c` is null or a pointer returned by this library's instantiate for model `M` and not
/// yet freed.
pub unsafe fn with_instance<M: FmuModel>(
    c: *mut std::ffi::c_void,
    call: &str,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> u32 {
    if c.is_null() {
        return Status::Error as u32;
    }
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    match contain(|| body(&mut *inst)) {
        Ok(Ok(())) => Status::Ok as u32,
        Ok(Err(s)) => s as u32,
        Err(what) => {
            inst.state = ModelState::Error;
            let _ = contain(|| {
                inst.log(
                    Status::Error,
                    "logStatusError",
                    &format!("{call}: internal error (panic {what}); the instance needs Reset"),
                )
            });
            Status::Error as u32
        }
    }
}

thread_local! {
    /// Whether this thread is inside [`contain`] (depth, for nesting), and the message of
    /// the latest panic the quiet hook caught there.
    static CONTAINED: std::cell::RefCell<(u32, Option<String>)> =
        const { std::cell::RefCell::new((0, None)) };
}

/// Runs `f`, catching a panic: `Err` carries the panic's message and location
/// (`at file:line: message`), for the FMU's logger.
///
/// No panic message reaches the host's stderr: the first call installs, once per
/// process, a panic hook that stays silent for panics raised inside `contain` on the
/// calling thread (it records their message for the caller instead) and hands every other
/// panic to the hook that was installed before (the host's, or the default one that
/// prints). The only state is thread-local (FMI forbids concurrent calls on one instance,
/// and each thread sees only its own calls), so instances on separate threads do not
/// interfere.
pub fn contain<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let inside = CONTAINED
                .try_with(|c| {
                    let mut c = c.borrow_mut();
                    if c.0 > 0 {
                        c.1 = Some(describe_panic(info));
                        true
                    } else {
                        false
                    }
                })
                .unwrap_or(false);
            if !inside {
                previous(info);
            }
        }));
    });
    let enter = |d: i32| {
        let _ = CONTAINED.try_with(|c| {
            let mut c = c.borrow_mut();
            c.0 = c.0.saturating_add_signed(d);
        });
    };
    enter(1);
    let r = catch_unwind(AssertUnwindSafe(f));
    enter(-1);
    r.map_err(|payload| {
        let recorded = CONTAINED
            .try_with(|c| c.borrow_mut().1.take())
            .ok()
            .flatten();
        recorded.unwrap_or_else(|| format!("with message: {}", payload_text(&*payload)))
    })
}

/// `at file:line: message` of a panic.
fn describe_panic(info: &std::panic::PanicHookInfo<'_>) -> String {
    let text = payload_text(info.payload());
    match info.location() {
        Some(l) => format!("at {}:{}: {text}", l.file(), l.line()),
        None => text,
    }
}

/// The text of a panic payload (`&str` or `String`; other payloads have none).
fn payload_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".to_string())
}
