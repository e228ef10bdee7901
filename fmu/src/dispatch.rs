//! The models this one shared library serves, and the instance handles that remember
//! which model an instance is.
//!
//! FMI asks for one binary per archive, named after the archive's `modelIdentifier`
//! (`binaries/<platform>/<modelIdentifier>.so`), and gives the binary the
//! instantiation token of the archive's modelDescription.xml at instantiation (FMI 2
//! `fmuGUID`, FMI 3 `instantiationToken`), "to check that the XML file is compatible
//! with the implementation". This library is built once and copied into every archive
//! under that archive's name; at instantiation the token picks the model whose table
//! it was generated from ([`Served::from_token`]), and a token of no model served here
//! is refused, so the check the standard asks for is kept. One build serves the three
//! archives (one set of C symbols, one licence list), at the price of each archive
//! carrying the code of all three models.
//!
//! The handle the C symbols give the importer is a [`Handle`]: the model and the
//! `Instance<M>` behind it. Every exported function that takes an instance opens the
//! handle and calls the generic entry point of that model (`Fmi2::<M>::fmi2DoStep`);
//! the generic entry points, which the tests and the in-process master call, take the
//! `Instance<M>` itself.

use std::ffi::c_void;
use std::sync::OnceLock;

use crate::model::FmuModel;
use crate::model_description::instantiation_token;

/// A model the library serves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Served {
    /// [`crate::bundle::HydraulicMuscleBundle`].
    Bundle,
    /// [`crate::arm::MuscleArm`].
    Arm,
    /// [`crate::controller::RecruitmentController`].
    Controller,
}

/// Every model the library serves.
pub const SERVED: [Served; 3] = [Served::Bundle, Served::Arm, Served::Controller];

/// Runs `$body` with the type alias `$m` naming the model of `$served`.
#[macro_export]
#[doc(hidden)]
macro_rules! with_served {
    ($served:expr, $m:ident => $body:expr) => {
        match $served {
            $crate::dispatch::Served::Bundle => {
                type $m = $crate::bundle::HydraulicMuscleBundle;
                $body
            }
            $crate::dispatch::Served::Arm => {
                type $m = $crate::arm::MuscleArm;
                $body
            }
            $crate::dispatch::Served::Controller => {
                type $m = $crate::controller::RecruitmentController;
                $body
            }
        }
    };
}

impl Served {
    /// The model an unknown token is reported by (the first archive's).
    pub const DEFAULT: Served = Served::Bundle;

    /// The model's name (its archive's and binary's `modelIdentifier`).
    pub fn model_name(self) -> &'static str {
        with_served!(self, M => M::MODEL_NAME)
    }

    /// The model's instantiation token (computed once).
    pub fn token(self) -> &'static str {
        static TOKENS: OnceLock<Vec<String>> = OnceLock::new();
        let tokens = TOKENS.get_or_init(|| {
            SERVED
                .iter()
                .map(|s| with_served!(*s, M => instantiation_token::<M>()))
                .collect()
        });
        &tokens[self as usize]
    }

    /// The model whose instantiation token is `token`.
    pub fn from_token(token: Option<&str>) -> Option<Served> {
        let token = token?;
        SERVED.into_iter().find(|s| s.token() == token)
    }

    /// The model called `name`.
    pub fn from_name(name: &str) -> Option<Served> {
        SERVED.into_iter().find(|s| s.model_name() == name)
    }
}

/// `name token` of every served model, for messages.
pub fn served_tokens() -> String {
    SERVED
        .iter()
        .map(|s| format!("{} {}", s.model_name(), s.token()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// What an exported instance pointer points to.
#[derive(Debug)]
pub struct Handle {
    /// The model.
    pub served: Served,
    /// The `Instance<M>` of that model.
    pub instance: *mut c_void,
}

/// Wraps the instance a generic instantiate returned (null stays null).
pub fn wrap(served: Served, instance: *mut c_void) -> *mut c_void {
    if instance.is_null() {
        return instance;
    }
    match std::panic::catch_unwind(|| Box::into_raw(Box::new(Handle { served, instance }))) {
        Ok(h) => h as *mut c_void,
        Err(_) => std::ptr::null_mut(),
    }
}

/// The model and instance behind an exported handle (null: the default model and a
/// null instance, which the entry points refuse).
///
/// # Safety
/// `handle` is null or a pointer [`wrap`] returned and not yet freed.
pub unsafe fn open(handle: *mut c_void) -> (Served, *mut c_void) {
    if handle.is_null() {
        return (Served::DEFAULT, std::ptr::null_mut());
    }
    let h = unsafe { &*(handle as *const Handle) };
    (h.served, h.instance)
}

/// Frees the handle itself (after the generic free released the instance).
///
/// # Safety
/// `handle` is null or a pointer [`wrap`] returned and not yet freed.
pub unsafe fn free(handle: *mut c_void) {
    if !handle.is_null() {
        drop(unsafe { Box::from_raw(handle as *mut Handle) });
    }
}

/// Whether model `M` is one this library serves.
pub fn serves<M: FmuModel>() -> bool {
    Served::from_name(M::MODEL_NAME).is_some_and(|s| s.token() == instantiation_token::<M>())
}
