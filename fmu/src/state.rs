//! FMU state: get / set / free by cloning the model, serialize / deserialize with serde
//! (MessagePack: self-describing, so the models' internally tagged enums round-trip, and
//! every `f64` is stored as its 8 bytes, so a restored state redoes a step with
//! bit-identical outputs).

use serde::{Deserialize, Serialize};

use crate::instance::{FmiResult, Instance, ModelState, mask};
use crate::model::HmbModel;
use crate::model_description::instantiation_token;

/// A saved instance state (what an FMU state pointer points to).
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot {
    /// Instantiation token of the binary that wrote it.
    pub token: String,
    /// State machine state.
    pub state: ModelState,
    /// Instance time, s.
    pub time: f64,
    /// Start time, s.
    pub start_time: f64,
    /// Model clock, ns.
    pub clock_ns: i64,
    /// The model.
    pub model: HmbModel,
}

impl Instance {
    /// Takes a snapshot of the instance.
    pub fn snapshot(&mut self, call: &str) -> FmiResult<Snapshot> {
        self.check_state(call, mask::GET_STATE)?;
        Ok(Snapshot {
            token: instantiation_token(self.table()),
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            clock_ns: self.clock_ns,
            model: self.model.clone(),
        })
    }

    /// Restores a snapshot.
    pub fn restore(&mut self, call: &str, s: &Snapshot) -> FmiResult {
        self.check_state(call, mask::SET_STATE)?;
        if s.token != instantiation_token(self.table()) {
            return self.fail(call, "the FMU state was saved by a different model version");
        }
        self.state = s.state;
        self.time = s.time;
        self.start_time = s.start_time;
        self.clock_ns = s.clock_ns;
        self.model = s.model.clone();
        Ok(())
    }

    /// Overwrites an existing snapshot in place (so that `GetFMUState` on a non-null
    /// state reuses it, as the standard asks).
    pub fn snapshot_into(&mut self, call: &str, s: &mut Snapshot) -> FmiResult {
        *s = self.snapshot(call)?;
        Ok(())
    }
}

/// Serializes a snapshot.
pub fn serialize(s: &Snapshot) -> Result<Vec<u8>, String> {
    rmp_serde::to_vec_named(s).map_err(|e| e.to_string())
}

/// Deserializes a snapshot written by [`serialize`].
pub fn deserialize(bytes: &[u8]) -> Result<Snapshot, String> {
    let mut de = rmp_serde::Deserializer::new(bytes);
    let s: Snapshot = serde::Deserialize::deserialize(&mut de).map_err(|e| e.to_string())?;
    let rest = de.into_inner().len();
    if rest != 0 {
        return Err(format!("{rest} trailing bytes after the state"));
    }
    Ok(s)
}

/// Checks a serialized state's token against this binary's.
pub fn check_token(inst: &mut Instance, call: &str, s: &Snapshot) -> FmiResult {
    if s.token != instantiation_token(inst.table()) {
        return inst.fail(
            call,
            "the serialized FMU state was written by a different model version",
        );
    }
    Ok(())
}
