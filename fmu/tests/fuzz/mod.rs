//! The fuzzer's driver: one instance of any of the three models, through either FMI
//! version's exported C functions, with its log, the instance time the importer keeps,
//! and a snapshot of everything the getters read (to check that a refused call changed
//! nothing).

#![allow(dead_code)]

use std::ffi::{CString, c_void};

use hydromuscle_fmu::arm::MuscleArm;
use hydromuscle_fmu::bundle::HydraulicMuscleBundle;
use hydromuscle_fmu::controller::RecruitmentController;
use hydromuscle_fmu::fmi2::*;
use hydromuscle_fmu::fmi3::*;
use hydromuscle_fmu::model::FmuModel;
use hydromuscle_fmu::model_description::instantiation_token;
use hydromuscle_fmu::types::*;
use hydromuscle_fmu::variables::{Causality, VarType, Variability};

use crate::common::{Log, Log2, fmi2_callbacks, log3};

/// Which archive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// `HydraulicMuscleBundle`.
    Bundle,
    /// `MuscleArm`.
    Arm,
    /// `RecruitmentController`.
    Controller,
}

/// What the fuzzer needs of a variable, whatever the model.
#[derive(Clone, Debug)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub causality: Causality,
    pub variability: Variability,
    pub ty: VarType,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

fn vars_of<M: FmuModel>() -> Vec<Var> {
    M::table()
        .variables()
        .iter()
        .map(|v| Var {
            name: v.name.clone(),
            vr: v.vr,
            causality: v.causality,
            variability: v.variability,
            ty: v.ty,
            min: v.min,
            max: v.max,
        })
        .collect()
}

impl Model {
    /// Every variable of the model's table.
    pub fn vars(self) -> Vec<Var> {
        match self {
            Model::Bundle => vars_of::<HydraulicMuscleBundle>(),
            Model::Arm => vars_of::<MuscleArm>(),
            Model::Controller => vars_of::<RecruitmentController>(),
        }
    }

    fn token(self) -> String {
        match self {
            Model::Bundle => instantiation_token::<HydraulicMuscleBundle>(),
            Model::Arm => instantiation_token::<MuscleArm>(),
            Model::Controller => instantiation_token::<RecruitmentController>(),
        }
    }
}

/// The handle and log of one FMI version.
enum Handle {
    V2 {
        c: fmi2Component,
        log: Box<Log2>,
        _cb: Box<fmi2CallbackFunctions>,
    },
    V3 {
        c: fmi3Instance,
        log: Box<Log>,
    },
}

/// One instance, its time and the number of calls made.
pub struct Inst {
    h: Handle,
    pub model: Model,
    pub time: f64,
    pub calls: u64,
}

/// A status as `0` OK, `1` Warning, `2` Discard, `3` Error, `4` Fatal (both versions).
pub type St = u32;

impl Inst {
    /// Instantiates `model` through FMI `version` (2 or 3), logging on.
    pub fn new(model: Model, version: u8) -> Self {
        let name = CString::new("fuzz").unwrap();
        let token = CString::new(model.token()).unwrap();
        let h = if version == 2 {
            let log: Box<Log2> = Box::default();
            let cb = Box::new(fmi2_callbacks(&log));
            let c = unsafe {
                fmi2Instantiate(
                    name.as_ptr(),
                    FMI2_CO_SIMULATION,
                    token.as_ptr(),
                    std::ptr::null(),
                    &*cb,
                    0,
                    1,
                )
            };
            assert!(!c.is_null(), "fmi2Instantiate");
            Handle::V2 { c, log, _cb: cb }
        } else {
            let log: Box<Log> = Box::default();
            let c = unsafe {
                fmi3InstantiateCoSimulation(
                    name.as_ptr(),
                    token.as_ptr(),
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
            assert!(!c.is_null(), "fmi3InstantiateCoSimulation");
            Handle::V3 { c, log }
        };
        Self {
            h,
            model,
            time: 0.0,
            calls: 1,
        }
    }

    /// Every message logged so far.
    pub fn messages(&self) -> Vec<String> {
        match &self.h {
            Handle::V2 { log, .. } => log.lock().unwrap().iter().map(|r| r.3.clone()).collect(),
            Handle::V3 { log, .. } => log.lock().unwrap().iter().map(|r| r.2.clone()).collect(),
        }
    }

    /// The last message logged (empty if none).
    pub fn last_message(&self) -> String {
        self.messages().pop().unwrap_or_default()
    }

    pub fn set_real(&mut self, vr: u32, x: f64) -> St {
        self.calls += 1;
        match &self.h {
            Handle::V2 { c, .. } => unsafe { fmi2SetReal(*c, &vr, 1, &x) },
            Handle::V3 { c, .. } => unsafe { fmi3SetFloat64(*c, &vr, 1, &x, 1) },
        }
    }

    pub fn set_int(&mut self, vr: u32, x: i32) -> St {
        self.calls += 1;
        match &self.h {
            Handle::V2 { c, .. } => unsafe { fmi2SetInteger(*c, &vr, 1, &x) },
            Handle::V3 { c, .. } => unsafe { fmi3SetInt32(*c, &vr, 1, &x, 1) },
        }
    }

    pub fn set_bool(&mut self, vr: u32, x: bool) -> St {
        self.calls += 1;
        match &self.h {
            Handle::V2 { c, .. } => unsafe { fmi2SetBoolean(*c, &vr, 1, &(x as i32)) },
            Handle::V3 { c, .. } => unsafe { fmi3SetBoolean(*c, &vr, 1, &x, 1) },
        }
    }

    /// Reads variable `v` with the getter of its type: (status, bits of the value).
    pub fn get(&mut self, v: &Var) -> (St, u64) {
        self.calls += 1;
        let vr = v.vr;
        match (&self.h, v.ty) {
            (Handle::V2 { c, .. }, VarType::Real { .. }) => {
                if v.causality == Causality::Independent {
                    return (0, 0);
                }
                let mut x = 0.0;
                let s = unsafe { fmi2GetReal(*c, &vr, 1, &mut x) };
                (s, x.to_bits())
            }
            (Handle::V2 { c, .. }, VarType::Integer) => {
                let mut x = 0;
                let s = unsafe { fmi2GetInteger(*c, &vr, 1, &mut x) };
                (s, x as u64)
            }
            (Handle::V2 { c, .. }, VarType::Boolean) => {
                let mut x = 0;
                let s = unsafe { fmi2GetBoolean(*c, &vr, 1, &mut x) };
                (s, x as u64)
            }
            (Handle::V3 { c, .. }, VarType::Real { .. }) => {
                let mut x = 0.0;
                let s = unsafe { fmi3GetFloat64(*c, &vr, 1, &mut x, 1) };
                (s, x.to_bits())
            }
            (Handle::V3 { c, .. }, VarType::Integer) => {
                let mut x = 0;
                let s = unsafe { fmi3GetInt32(*c, &vr, 1, &mut x, 1) };
                (s, x as u64)
            }
            (Handle::V3 { c, .. }, VarType::Boolean) => {
                let mut x = false;
                let s = unsafe { fmi3GetBoolean(*c, &vr, 1, &mut x, 1) };
                (s, x as u64)
            }
        }
    }

    /// Everything the getters read, and the instance time.
    pub fn snapshot(&mut self, vars: &[Var]) -> (Vec<(St, u64)>, u64) {
        (
            vars.iter().map(|v| self.get(v)).collect(),
            self.time.to_bits(),
        )
    }

    pub fn enter_init(&mut self) -> St {
        self.calls += 1;
        let t = self.time;
        match &self.h {
            Handle::V2 { c, .. } => unsafe {
                let s = fmi2SetupExperiment(*c, 0, 0.0, t, 0, 0.0);
                if s != FMI2_OK {
                    return s;
                }
                fmi2EnterInitializationMode(*c)
            },
            Handle::V3 { c, .. } => unsafe {
                fmi3EnterInitializationMode(*c, false, 0.0, t, false, 0.0)
            },
        }
    }

    pub fn exit_init(&mut self) -> St {
        self.calls += 1;
        match &self.h {
            Handle::V2 { c, .. } => unsafe { fmi2ExitInitializationMode(*c) },
            Handle::V3 { c, .. } => unsafe { fmi3ExitInitializationMode(*c) },
        }
    }

    /// One step of `h` from the importer's time; the time advances when it is OK.
    pub fn step(&mut self, h: f64) -> St {
        self.calls += 1;
        let t = self.time;
        let s = match &self.h {
            Handle::V2 { c, .. } => unsafe { fmi2DoStep(*c, t, h, 1) },
            Handle::V3 { c, .. } => {
                let (mut a, mut b, mut e, mut l) = (false, false, false, 0.0);
                unsafe { fmi3DoStep(*c, t, h, true, &mut a, &mut b, &mut e, &mut l) }
            }
        };
        if s == 0 {
            self.time = t + h;
        }
        s
    }

    pub fn reset(&mut self) -> St {
        self.calls += 1;
        let s = match &self.h {
            Handle::V2 { c, .. } => unsafe { fmi2Reset(*c) },
            Handle::V3 { c, .. } => unsafe { fmi3Reset(*c) },
        };
        if s == 0 {
            self.time = 0.0;
        }
        s
    }

    pub fn terminate(&mut self) -> St {
        self.calls += 1;
        match &self.h {
            Handle::V2 { c, .. } => unsafe { fmi2Terminate(*c) },
            Handle::V3 { c, .. } => unsafe { fmi3Terminate(*c) },
        }
    }

    /// Gets the state, serializes it, deserializes the bytes and sets that state: the
    /// statuses of the four calls (the last two are skipped after a refusal).
    pub fn state_round_trip(&mut self) -> Vec<St> {
        self.calls += 4;
        let mut out = Vec::new();
        match &self.h {
            Handle::V2 { c, .. } => unsafe {
                let mut s: fmi2FMUstate = std::ptr::null_mut();
                out.push(fmi2GetFMUstate(*c, &mut s));
                if out[0] != FMI2_OK {
                    return out;
                }
                let mut n = 0;
                out.push(fmi2SerializedFMUstateSize(*c, s, &mut n));
                let mut bytes = vec![0i8; n];
                out.push(fmi2SerializeFMUstate(*c, s, bytes.as_mut_ptr(), n));
                fmi2FreeFMUstate(*c, &mut s);
                let mut d: fmi2FMUstate = std::ptr::null_mut();
                out.push(fmi2DeSerializeFMUstate(*c, bytes.as_ptr(), n, &mut d));
                if d.is_null() {
                    return out;
                }
                out.push(fmi2SetFMUstate(*c, d));
                fmi2FreeFMUstate(*c, &mut d);
            },
            Handle::V3 { c, .. } => unsafe {
                let mut s: fmi3FMUState = std::ptr::null_mut();
                out.push(fmi3GetFMUState(*c, &mut s));
                if out[0] != FMI3_OK {
                    return out;
                }
                let mut n = 0;
                out.push(fmi3SerializedFMUStateSize(*c, s, &mut n));
                let mut bytes = vec![0u8; n];
                out.push(fmi3SerializeFMUState(*c, s, bytes.as_mut_ptr(), n));
                fmi3FreeFMUState(*c, &mut s);
                let mut d: fmi3FMUState = std::ptr::null_mut();
                out.push(fmi3DeserializeFMUState(*c, bytes.as_ptr(), n, &mut d));
                if d.is_null() {
                    return out;
                }
                out.push(fmi3SetFMUState(*c, d));
                fmi3FreeFMUState(*c, &mut d);
            },
        }
        out
    }

    /// Deserializes `bytes` (taken elsewhere, possibly damaged): the status; a state made
    /// from them is set and freed.
    pub fn restore_bytes(&mut self, bytes: &[u8]) -> St {
        self.calls += 1;
        match &self.h {
            Handle::V2 { c, .. } => unsafe {
                let mut d: fmi2FMUstate = std::ptr::null_mut();
                let s = fmi2DeSerializeFMUstate(*c, bytes.as_ptr().cast(), bytes.len(), &mut d);
                if !d.is_null() {
                    fmi2FreeFMUstate(*c, &mut d);
                }
                s
            },
            Handle::V3 { c, .. } => unsafe {
                let mut d: fmi3FMUState = std::ptr::null_mut();
                let s = fmi3DeserializeFMUState(*c, bytes.as_ptr(), bytes.len(), &mut d);
                if !d.is_null() {
                    fmi3FreeFMUState(*c, &mut d);
                }
                s
            },
        }
    }
}

impl Drop for Inst {
    fn drop(&mut self) {
        match &self.h {
            Handle::V2 { c, .. } => unsafe { fmi2FreeInstance(*c) },
            Handle::V3 { c, .. } => unsafe { fmi3FreeInstance(*c) },
        }
    }
}
