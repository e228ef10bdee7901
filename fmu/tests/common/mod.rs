//! Helpers shared by the integration tests: locating the built shared library and
//! packaging the archives into a temporary folder.

#![allow(dead_code)]

use std::path::PathBuf;

use hydromuscle_fmu::bundle::HydraulicMuscleBundle;
use hydromuscle_fmu::package::{documentation_html, write_archive};
use hydromuscle_fmu::types::FmiVersion;

/// The cdylib cargo built with this test executable: `target/<profile>/deps/` (where
/// `cargo test` writes it), else `target/<profile>/` (where `cargo build` copies it).
/// The copy in `target/<profile>/` is only refreshed by `cargo build`: after a change to
/// the variable table a stale one there carried the old instantiation token, and
/// `importer_fmi_crate.rs` failed with a bare "Instantiation" error.
pub fn shared_library() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable");
    let deps = exe.parent().expect("target/<profile>/deps");
    let lib = [deps, deps.parent().expect("target/<profile>")]
        .into_iter()
        .map(|d| d.join("libhydromuscle_fmu.so"))
        .find(|l| l.is_file());
    lib.unwrap_or_else(|| panic!("libhydromuscle_fmu.so not built next to {}", exe.display()))
}

/// Packages both archives into a fresh temporary folder named after `tag`.
pub fn package(tag: &str) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("hydromuscle-fmu-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let lib = shared_library();
    let doc = documentation_html::<HydraulicMuscleBundle>();
    let a2 =
        write_archive::<HydraulicMuscleBundle>(FmiVersion::Fmi2, &lib, &dir, &doc, "time\n0\n")
            .expect("fmi2 archive");
    let a3 =
        write_archive::<HydraulicMuscleBundle>(FmiVersion::Fmi3, &lib, &dir, &doc, "time\n0\n")
            .expect("fmi3 archive");
    (a2, a3)
}

use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Mutex;

use hydromuscle_fmu::bundle::Access;
use hydromuscle_fmu::fmi3::*;
use hydromuscle_fmu::model::FmuModel;
use hydromuscle_fmu::model_description::instantiation_token;
use hydromuscle_fmu::types::*;
use hydromuscle_fmu::variables::{Causality, VarType, Variability, Variable};

/// Log records: (status, category, message).
pub type Log = Mutex<Vec<(u32, String, String)>>;

/// FMI 3 logger that appends to the `Log` behind the environment pointer.
pub unsafe extern "C" fn log3(
    env: *mut c_void,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    let log = unsafe { &*(env as *const Log) };
    let c = unsafe { CStr::from_ptr(category) }
        .to_string_lossy()
        .into_owned();
    let m = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    log.lock().unwrap().push((status, c, m));
}

/// An FMI 3 instance driven through the library's exports in-process, with its log.
pub struct Fmu3 {
    /// Instance handle.
    pub c: fmi3Instance,
    /// What the FMU logged.
    pub log: Box<Log>,
}

impl Fmu3 {
    /// Instantiates with the right token and logging on.
    pub fn new(name: &str) -> Self {
        Self::with_token(name, &instantiation_token::<HydraulicMuscleBundle>())
            .expect("instantiate")
    }

    /// Instantiates with `token`; returns the log on failure.
    pub fn with_token(name: &str, token: &str) -> Result<Self, Box<Log>> {
        let log: Box<Log> = Box::default();
        let n = CString::new(name).unwrap();
        let t = CString::new(token).unwrap();
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                n.as_ptr(),
                t.as_ptr(),
                std::ptr::null(),
                false,
                true,
                false,
                false,
                std::ptr::null(),
                0,
                &*log as *const Log as *mut c_void,
                Some(log3),
                None,
            )
        };
        if c.is_null() {
            Err(log)
        } else {
            Ok(Self { c, log })
        }
    }

    /// Enter and exit initialisation at t = 0.
    pub fn init(&mut self) {
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(self.c, false, 0.0, 0.0, false, 0.0),
                FMI3_OK,
                "{:?}",
                self.messages()
            );
            assert_eq!(
                fmi3ExitInitializationMode(self.c),
                FMI3_OK,
                "{:?}",
                self.messages()
            );
        }
    }

    /// One doStep; returns the status.
    pub fn step(&mut self, t: f64, h: f64) -> fmi3Status {
        let (mut a, mut b, mut e, mut l) = (false, false, false, 0.0);
        unsafe { fmi3DoStep(self.c, t, h, true, &mut a, &mut b, &mut e, &mut l) }
    }

    /// Sets one real.
    pub fn set_real(&mut self, vr: u32, x: f64) -> fmi3Status {
        unsafe { fmi3SetFloat64(self.c, &vr, 1, &x, 1) }
    }

    /// Sets one integer.
    pub fn set_int(&mut self, vr: u32, x: i32) -> fmi3Status {
        unsafe { fmi3SetInt32(self.c, &vr, 1, &x, 1) }
    }

    /// Gets one real (panics on error).
    pub fn real(&mut self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        assert_eq!(
            unsafe { fmi3GetFloat64(self.c, &vr, 1, &mut x, 1) },
            FMI3_OK,
            "{:?}",
            self.messages()
        );
        x
    }

    /// Every output as bits (reals, integers and booleans), in table order.
    pub fn output_bits(&mut self) -> Vec<u64> {
        let mut out = Vec::new();
        for v in outputs() {
            match v.ty {
                VarType::Real { .. } => out.push(self.real(v.vr).to_bits()),
                VarType::Integer => {
                    let mut x = 0;
                    assert_eq!(
                        unsafe { fmi3GetInt32(self.c, &v.vr, 1, &mut x, 1) },
                        FMI3_OK
                    );
                    out.push(x as u64);
                }
                VarType::Boolean => {
                    let mut x = false;
                    assert_eq!(
                        unsafe { fmi3GetBoolean(self.c, &v.vr, 1, &mut x, 1) },
                        FMI3_OK
                    );
                    out.push(x as u64);
                }
            }
        }
        out
    }

    /// The logged messages.
    pub fn messages(&self) -> Vec<String> {
        self.log
            .lock()
            .unwrap()
            .iter()
            .map(|(_, _, m)| m.clone())
            .collect()
    }

    /// The last logged error message.
    pub fn last_error(&self) -> String {
        self.log
            .lock()
            .unwrap()
            .iter()
            .rev()
            .find(|(s, _, _)| *s >= FMI3_ERROR)
            .map(|(_, _, m)| m.clone())
            .unwrap_or_default()
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        unsafe { fmi3FreeInstance(self.c) }
    }
}

/// All outputs.
pub fn outputs() -> Vec<&'static Variable<Access>> {
    HydraulicMuscleBundle::table()
        .variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect()
}

/// The first variable matching `f`.
pub fn find(f: impl Fn(&Variable<Access>) -> bool) -> &'static Variable<Access> {
    HydraulicMuscleBundle::table()
        .variables()
        .iter()
        .find(|v| f(v))
        .expect("a matching variable")
}

/// A real input.
pub fn real_input() -> &'static Variable<Access> {
    find(|v| v.causality == Causality::Input && matches!(v.ty, VarType::Real { .. }))
}

/// A fixed real parameter with a minimum.
pub fn fixed_real_with_min() -> &'static Variable<Access> {
    find(|v| {
        v.causality == Causality::Parameter
            && v.variability == Variability::Fixed
            && matches!(v.ty, VarType::Real { .. })
            && v.min.is_some()
    })
}

/// A real output.
pub fn real_output() -> &'static Variable<Access> {
    find(|v| v.causality == Causality::Output && matches!(v.ty, VarType::Real { .. }))
}

/// Converts a C string.
pub fn s(p: *const c_char) -> String {
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

impl Fmu3 {
    /// Sets several reals in one call; returns the status.
    pub fn set_reals(&mut self, vrs: &[u32], xs: &[f64]) -> fmi3Status {
        unsafe { fmi3SetFloat64(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr(), xs.len()) }
    }

    /// Gets one integer (panics on error).
    pub fn int(&mut self, vr: u32) -> i32 {
        let mut x = 0;
        assert_eq!(
            unsafe { fmi3GetInt32(self.c, &vr, 1, &mut x, 1) },
            FMI3_OK,
            "{:?}",
            self.messages()
        );
        x
    }

    /// Gets one boolean (panics on error).
    pub fn boolean(&mut self, vr: u32) -> bool {
        let mut x = false;
        assert_eq!(
            unsafe { fmi3GetBoolean(self.c, &vr, 1, &mut x, 1) },
            FMI3_OK,
            "{:?}",
            self.messages()
        );
        x
    }

    /// `EnterInitializationMode` at `start`; returns the status.
    pub fn enter_init_at(&mut self, start: f64) -> fmi3Status {
        unsafe { fmi3EnterInitializationMode(self.c, false, 0.0, start, false, 0.0) }
    }

    /// `ExitInitializationMode`; returns the status.
    pub fn exit_init(&mut self) -> fmi3Status {
        unsafe { fmi3ExitInitializationMode(self.c) }
    }

    /// The serialized bytes of the instance's current state.
    pub fn serialized_state(&mut self) -> Vec<u8> {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        unsafe {
            assert_eq!(
                fmi3GetFMUState(self.c, &mut s),
                FMI3_OK,
                "{}",
                self.last_error()
            );
            let mut size = 0;
            assert_eq!(fmi3SerializedFMUStateSize(self.c, s, &mut size), FMI3_OK);
            let mut bytes = vec![0u8; size];
            assert_eq!(
                fmi3SerializeFMUState(self.c, s, bytes.as_mut_ptr(), size),
                FMI3_OK
            );
            assert_eq!(fmi3FreeFMUState(self.c, &mut s), FMI3_OK);
            bytes
        }
    }

    /// Deserializes `bytes` and sets the state; returns the deserialize status (the state
    /// is set and freed when it is OK).
    pub fn restore(&mut self, bytes: &[u8]) -> fmi3Status {
        let mut s: fmi3FMUState = std::ptr::null_mut();
        unsafe {
            let d = fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut s);
            if d != FMI3_OK {
                assert!(s.is_null(), "no state is made from refused bytes");
                return d;
            }
            assert_eq!(fmi3SetFMUState(self.c, s), FMI3_OK, "{}", self.last_error());
            assert_eq!(fmi3FreeFMUState(self.c, &mut s), FMI3_OK);
            d
        }
    }
}

/// The value reference of the bundle's variable `name`.
pub fn vr(name: &str) -> u32 {
    HydraulicMuscleBundle::table()
        .by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

/// FMI 2 log records: (status, instance name, category, message).
pub type Log2 = Mutex<Vec<(u32, String, String, String)>>;

/// The FMI 2 logger is C-variadic, which stable Rust cannot define; the FMU always calls
/// it as `logger(env, name, status, category, "%s", message)`, and on x86-64 System V a
/// non-variadic function with those six arguments receives them in the same registers
/// (this is also how fmpy's ctypes callback receives it).
pub unsafe extern "C" fn log2(
    env: *mut c_void,
    name: *const c_char,
    status: u32,
    category: *const c_char,
    fmt: *const c_char,
    msg: *const c_char,
) {
    let log = unsafe { &*(env as *const Log2) };
    assert_eq!(s(fmt), "%s");
    log.lock()
        .unwrap()
        .push((status, s(name), s(category), s(msg)));
}

/// FMI 2 callbacks logging into `log`.
pub fn fmi2_callbacks(log: &Log2) -> fmi2CallbackFunctions {
    type Variadic =
        unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    type Fixed = unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        u32,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    let f: Fixed = log2;
    fmi2CallbackFunctions {
        logger: Some(unsafe { std::mem::transmute::<Fixed, Variadic>(f) }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log2 as *mut c_void,
    }
}

/// An FMI 2 instance of the bundle driven through the library's exports, with its log
/// (boxed, so that the callbacks' environment pointer stays valid).
pub struct Fmu2 {
    /// Instance handle.
    pub c: fmi2Component,
    /// What the FMU logged.
    pub log: Box<Log2>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Fmu2 {
    /// Instantiates (co-simulation, logging on).
    pub fn new(name: &str) -> Self {
        use hydromuscle_fmu::fmi2::fmi2Instantiate;
        let log: Box<Log2> = Box::default();
        let cb = Box::new(fmi2_callbacks(&log));
        let n = CString::new(name).unwrap();
        let t = CString::new(instantiation_token::<HydraulicMuscleBundle>()).unwrap();
        let c = unsafe {
            fmi2Instantiate(
                n.as_ptr(),
                FMI2_CO_SIMULATION,
                t.as_ptr(),
                std::ptr::null(),
                &*cb,
                0,
                1,
            )
        };
        assert!(!c.is_null());
        Self {
            c,
            log,
            _callbacks: cb,
        }
    }

    /// Setup, enter and exit initialisation at t = `start`.
    pub fn init_at(&mut self, start: f64) {
        use hydromuscle_fmu::fmi2::*;
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, start, 0, 0.0), FMI2_OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), FMI2_OK);
            assert_eq!(
                fmi2ExitInitializationMode(self.c),
                FMI2_OK,
                "{}",
                self.last_error()
            );
        }
    }

    /// One doStep; returns the status.
    pub fn step(&mut self, t: f64, h: f64) -> fmi2Status {
        unsafe { hydromuscle_fmu::fmi2::fmi2DoStep(self.c, t, h, 1) }
    }

    /// Gets one real (panics on error).
    pub fn real(&mut self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        let st = unsafe { hydromuscle_fmu::fmi2::fmi2GetReal(self.c, &vr, 1, &mut x) };
        assert_eq!(st, FMI2_OK, "{}", self.last_error());
        x
    }

    /// The last logged error message.
    pub fn last_error(&self) -> String {
        let log = self.log.lock().unwrap();
        let e = log.iter().rev().find(|(st, _, _, _)| *st >= FMI2_ERROR);
        e.map(|(_, _, _, m)| m.clone()).unwrap_or_default()
    }
}

impl Drop for Fmu2 {
    fn drop(&mut self) {
        unsafe { hydromuscle_fmu::fmi2::fmi2FreeInstance(self.c) }
    }
}
