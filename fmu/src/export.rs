//! `export!`: each FMI entry point written once, naming itself once.
//!
//! ```text
//! export! {
//!     impl Fmi2;
//!     /// `fmi2Terminate`.
//!     fn fmi2Terminate(c: fmi2Component) -> fmi2Status as call {
//!         unsafe { with_instance::<M>(c, call, |inst| inst.terminate()) }
//!     }
//! }
//! ```
//!
//! gives, for every function of the list,
//!
//! - the entry point generic over the model, as an associated function of the version's
//!   type (`Fmi2::<M>::fmi2Terminate`), with `call` bound to the name `"fmi2Terminate"`
//!   for messages and `M` the model; tests drive any model through these;
//! - the C symbol, `#[unsafe(no_mangle)] pub unsafe extern "C" fn fmi2Terminate(..)`
//!   (`c_symbol!`), calling the former for the model of the call: the one whose
//!   instantiation token the importer passed, remembered in the instance handle
//!   (`crate::dispatch`).
//!
//! `tests/signatures.rs` checks every C symbol against the official headers.

/// Writes the generic entry points and the C exports of a list of FMI functions (see the
/// module documentation).
macro_rules! export {
    (
        impl $api:ident;
        $(
            $(#[$doc:meta])*
            fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? $(as $call:ident)?
            $body:block
        )*
    ) => {
        impl<M: $crate::model::FmuModel> $api<M> {
            $(
                $(#[$doc])*
                // The header fixes the names and the arguments.
                #[allow(non_snake_case, clippy::too_many_arguments)]
                pub unsafe fn $name($($arg: $ty),*) $(-> $ret)? {
                    $(let $call: &'static str = stringify!($name);)?
                    $body
                }
            )*
        }
        $(
            c_symbol! { $api; $(#[$doc])* fn $name($($arg: $ty),*) $(-> $ret)? }
        )*
    };
}

/// The C symbol of one entry point: it finds the model of the call (from the token at
/// instantiation, from the handle afterwards; `crate::dispatch`) and calls the generic
/// entry point of that model.
macro_rules! c_symbol {
    // Instantiation: the token picks the model; the instance is wrapped in a handle.
    ($api:ident; $(#[$doc:meta])* fn fmi2Instantiate(
        $a0:ident: $t0:ty, $a1:ident: $t1:ty, $tok:ident: $t2:ty $(, $arg:ident: $ty:ty)*
    ) -> $ret:ty) => {
        c_symbol! { @instantiate $api; $(#[$doc])* fn fmi2Instantiate($a0: $t0, $a1: $t1, $tok: $t2 $(, $arg: $ty)*) -> $ret; $tok }
    };
    ($api:ident; $(#[$doc:meta])* fn fmi3InstantiateCoSimulation(
        $a0:ident: $t0:ty, $tok:ident: $t1:ty $(, $arg:ident: $ty:ty)*
    ) -> $ret:ty) => {
        c_symbol! { @instantiate $api; $(#[$doc])* fn fmi3InstantiateCoSimulation($a0: $t0, $tok: $t1 $(, $arg: $ty)*) -> $ret; $tok }
    };
    ($api:ident; $(#[$doc:meta])* fn fmi3InstantiateModelExchange(
        $a0:ident: $t0:ty, $tok:ident: $t1:ty $(, $arg:ident: $ty:ty)*
    ) -> $ret:ty) => {
        c_symbol! { @instantiate $api; $(#[$doc])* fn fmi3InstantiateModelExchange($a0: $t0, $tok: $t1 $(, $arg: $ty)*) -> $ret; $tok }
    };
    ($api:ident; $(#[$doc:meta])* fn fmi3InstantiateScheduledExecution(
        $a0:ident: $t0:ty, $tok:ident: $t1:ty $(, $arg:ident: $ty:ty)*
    ) -> $ret:ty) => {
        c_symbol! { @instantiate $api; $(#[$doc])* fn fmi3InstantiateScheduledExecution($a0: $t0, $tok: $t1 $(, $arg: $ty)*) -> $ret; $tok }
    };
    (@instantiate $api:ident; $(#[$doc:meta])* fn $name:ident($($arg:ident: $ty:ty),*) -> $ret:ty; $tok:ident) => {
        $(#[$doc])*
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            let served = $crate::dispatch::Served::from_token(
                unsafe { $crate::ffi::c_str($tok) }.as_deref(),
            )
            .unwrap_or($crate::dispatch::Served::DEFAULT);
            let instance = $crate::with_served!(served, M => unsafe { $api::<M>::$name($($arg),*) });
            $crate::dispatch::wrap(served, instance)
        }
    };
    // Freeing: the instance, then its handle.
    ($api:ident; $(#[$doc:meta])* fn $name:ident($c:ident: $ct:ty) ; free) => {
        $(#[$doc])*
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name($c: $ct) {
            let (served, instance) = unsafe { $crate::dispatch::open($c) };
            $crate::with_served!(served, M => unsafe { $api::<M>::$name(instance) });
            unsafe { $crate::dispatch::free($c) };
        }
    };
    ($api:ident; $(#[$doc:meta])* fn fmi2FreeInstance($c:ident: $ct:ty)) => {
        c_symbol! { $api; $(#[$doc])* fn fmi2FreeInstance($c: $ct); free }
    };
    ($api:ident; $(#[$doc:meta])* fn fmi3FreeInstance($c:ident: $ct:ty)) => {
        c_symbol! { $api; $(#[$doc])* fn fmi3FreeInstance($c: $ct); free }
    };
    // Every other function of an instance: the handle's model.
    ($api:ident; $(#[$doc:meta])* fn $name:ident(c: $ct:ty $(, $arg:ident: $ty:ty)*) $(-> $ret:ty)?) => {
        c_symbol! { @instance $api; $(#[$doc])* fn $name(c: $ct $(, $arg: $ty)*) $(-> $ret)? }
    };
    ($api:ident; $(#[$doc:meta])* fn $name:ident(instance: $ct:ty $(, $arg:ident: $ty:ty)*) $(-> $ret:ty)?) => {
        c_symbol! { @instance $api; $(#[$doc])* fn $name(instance: $ct $(, $arg: $ty)*) $(-> $ret)? }
    };
    (@instance $api:ident; $(#[$doc:meta])* fn $name:ident($c:ident: $ct:ty $(, $arg:ident: $ty:ty)*) $(-> $ret:ty)?) => {
        $(#[$doc])*
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name($c: $ct $(, $arg: $ty)*) $(-> $ret)? {
            let (served, $c) = unsafe { $crate::dispatch::open($c) };
            $crate::with_served!(served, M => unsafe { $api::<M>::$name($c $(, $arg)*) })
        }
    };
    // No instance (versions, types platform): any model answers the same.
    ($api:ident; $(#[$doc:meta])* fn $name:ident() $(-> $ret:ty)?) => {
        $(#[$doc])*
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name() $(-> $ret)? {
            unsafe { $api::<$crate::bundle::HydraulicMuscleBundle>::$name() }
        }
    };
}
