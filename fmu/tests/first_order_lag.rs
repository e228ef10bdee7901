//! A second, tiny model behind the same glue: a first-order lag `tau y' = K u - y`,
//! implemented here against `FmuModel` and driven through the generic entry points
//! (`Fmi3::<Lag>`, `Fmi2::<Lag>` via `simulate::run`) that the exported symbols call.
//! It exercises the glue without physics: modelDescription from another table,
//! instantiate and token, set/get of reals, integers and booleans, initialisation,
//! variable steps, FMU state save/restore and serialisation, and the error paths.

mod common;

use std::ffi::{CString, c_void};

use common::{Log, log3};
use hydromuscle_fmu::bundle::HydraulicMuscleBundle;
// A unit list may serve several models: only the units in use are declared.
use hydromuscle_fmu::bundle::units::UNITS;
use hydromuscle_fmu::fmi3::Fmi3;
use hydromuscle_fmu::model::{DefaultExperiment, FmuModel};
use hydromuscle_fmu::model_description::instantiation_token;
use hydromuscle_fmu::package::{documentation_html, model_description};
use hydromuscle_fmu::simulate;
use hydromuscle_fmu::state::{Snapshot, serialize};
use hydromuscle_fmu::state_machine::ModelState;
use hydromuscle_fmu::types::*;
use hydromuscle_fmu::variables::{Value, VariableTable, independent, input, output, param};
use serde::{Deserialize, Serialize};

/// How the lag's variables reach its data.
#[derive(Clone, Copy, Debug)]
enum Key {
    Time,
    Tau,
    Gain,
    Y0,
    Limit,
    Hold,
    U,
    Y,
    Steps,
    Settled,
}

/// `tau y' = K u - y`, stepped exactly: `y += (K u - y) (1 - exp(-h / tau))`.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Lag {
    tau: f64,
    gain: f64,
    y0: f64,
    limit: f64,
    hold: bool,
    u: f64,
    y: f64,
    t: f64,
    steps: i32,
    initialised: bool,
}

impl Default for Lag {
    fn default() -> Self {
        Self {
            tau: 0.5,
            gain: 2.0,
            y0: 0.0,
            limit: 10.0,
            hold: false,
            u: 0.0,
            y: 0.0,
            t: 0.0,
            steps: 0,
            initialised: false,
        }
    }
}

impl Lag {
    fn settled(&self) -> bool {
        (self.y - self.gain * self.u).abs() <= 1e-6 * (1.0 + (self.gain * self.u).abs())
    }
}

impl FmuModel for Lag {
    type Access = Key;
    type Error = String;

    const MODEL_NAME: &'static str = "FirstOrderLag";
    const DESCRIPTION: &'static str = "First-order lag tau y' = K u - y";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start: 0.0,
        stop: 2.0,
        step: 0.01,
    };
    const EVENTS: &'static str = "settling";
    const DOCUMENTATION_HTML: &'static str =
        "<p>A first-order lag: <code>tau y' = K u - y</code>.</p>\n";

    fn table() -> &'static VariableTable<Key> {
        static TABLE: std::sync::OnceLock<VariableTable<Key>> = std::sync::OnceLock::new();
        TABLE.get_or_init(|| {
            let rows = vec![
                independent("time", Key::Time)
                    .unit("s")
                    .description("Simulation time"),
                param("tau", Key::Tau)
                    .fixed()
                    .unit("s")
                    .range(1e-3, 100.0)
                    .description("Time constant"),
                param("gain", Key::Gain)
                    .tunable()
                    .range(-100.0, 100.0)
                    .description("Static gain K"),
                param("y0", Key::Y0)
                    .fixed()
                    .range(-100.0, 100.0)
                    .description("Initial output"),
                param("limit", Key::Limit)
                    .fixed()
                    .range(0.0, 1e3)
                    .description("Largest |y|"),
                param("hold", Key::Hold)
                    .tunable()
                    .boolean()
                    .description("Hold the output"),
                input("u", Key::U).range(-100.0, 100.0).description("Input"),
                output("y", Key::Y).description("Output"),
                output("steps", Key::Steps)
                    .discrete()
                    .integer()
                    .description("Steps taken"),
                output("settled", Key::Settled)
                    .discrete()
                    .boolean()
                    .description("y = K u"),
            ];
            let fresh = Lag::default();
            VariableTable::new(UNITS, rows, |k| fresh.get(k))
        })
    }

    fn get(&self, k: Key) -> Value {
        match k {
            Key::Time => Value::Real(self.t),
            Key::Tau => Value::Real(self.tau),
            Key::Gain => Value::Real(self.gain),
            Key::Y0 => Value::Real(self.y0),
            Key::Limit => Value::Real(self.limit),
            Key::Hold => Value::Boolean(self.hold),
            Key::U => Value::Real(self.u),
            Key::Y => Value::Real(self.y),
            Key::Steps => Value::Integer(self.steps),
            Key::Settled => Value::Boolean(self.settled()),
        }
    }

    fn set(&mut self, k: Key, v: Value, running: bool) -> Result<(), String> {
        match (k, v) {
            (Key::Gain, Value::Real(_)) if running && self.hold => {
                return Err("cannot change while the output is held".to_string());
            }
            (Key::Tau, Value::Real(x)) => self.tau = x,
            (Key::Gain, Value::Real(x)) => self.gain = x,
            (Key::Y0, Value::Real(x)) => self.y0 = x,
            (Key::Limit, Value::Real(x)) => self.limit = x,
            (Key::Hold, Value::Boolean(b)) => self.hold = b,
            (Key::U, Value::Real(x)) => self.u = x,
            (k, v) => return Err(format!("{k:?} cannot take {v:?}")),
        }
        Ok(())
    }

    fn initialize(&mut self) -> Result<(), String> {
        if self.y0.abs() > self.limit {
            return Err(format!("y0 = {} exceeds limit = {}", self.y0, self.limit));
        }
        self.y = self.y0;
        self.initialised = true;
        Ok(())
    }

    fn ensure_outputs(&mut self) -> Result<(), String> {
        if !self.initialised {
            self.y = self.y0;
        }
        Ok(())
    }

    fn advance(&mut self, h: f64) -> Result<Vec<String>, String> {
        // A deliberate bug, for the test that a panic reaches the logger only.
        assert!(self.u != 13.0, "deliberate bug: u = 13");
        let was_settled = self.settled();
        if !self.hold {
            self.y += (self.gain * self.u - self.y) * -(-h / self.tau).exp_m1();
        }
        self.t += h;
        self.steps += 1;
        if self.y.abs() > self.limit {
            return Err(format!("y = {} exceeds limit = {}", self.y, self.limit));
        }
        Ok(if self.settled() && !was_settled {
            vec![format!("settled at y = {}", self.y)]
        } else {
            vec![]
        })
    }

    fn describe_configuration(&self) -> String {
        format!("tau = {} s, K = {}", self.tau, self.gain)
    }

    fn validate_state(&self) -> Result<(), String> {
        if self.initialised && self.y.abs() > self.limit {
            return Err(format!("y = {} exceeds limit = {}", self.y, self.limit));
        }
        if self.steps < 0 {
            return Err(format!("steps = {} is negative", self.steps));
        }
        Ok(())
    }
}

fn vr(name: &str) -> u32 {
    Lag::table().by_name(name).expect(name).vr
}

/// A lag instance driven through `Fmi3::<Lag>`, with its log.
struct Lag3 {
    c: fmi3Instance,
    log: Box<Log>,
}

type F = Fmi3<Lag>;

impl Lag3 {
    fn with_token(token: &str) -> Result<Self, Box<Log>> {
        let log: Box<Log> = Box::default();
        let (n, t) = (CString::new("lag").unwrap(), CString::new(token).unwrap());
        let env = &*log as *const Log as *mut c_void;
        let c = unsafe {
            F::fmi3InstantiateCoSimulation(
                n.as_ptr(),
                t.as_ptr(),
                std::ptr::null(),
                false,
                true,
                false,
                false,
                std::ptr::null(),
                0,
                env,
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

    fn new() -> Self {
        Self::with_token(&instantiation_token::<Lag>()).expect("instantiate")
    }

    fn enter_init(&mut self) -> fmi3Status {
        unsafe { F::fmi3EnterInitializationMode(self.c, false, 0.0, 0.0, false, 0.0) }
    }

    fn exit_init(&mut self) -> fmi3Status {
        unsafe { F::fmi3ExitInitializationMode(self.c) }
    }

    fn init(&mut self) {
        assert_eq!(self.enter_init(), FMI3_OK, "{}", self.last_error());
        assert_eq!(self.exit_init(), FMI3_OK, "{}", self.last_error());
    }

    fn step(&mut self, t: f64, h: f64) -> fmi3Status {
        let (mut a, mut b, mut e, mut last) = (false, false, false, 0.0);
        let s = unsafe { F::fmi3DoStep(self.c, t, h, true, &mut a, &mut b, &mut e, &mut last) };
        if s == FMI3_OK {
            assert!((last - (t + h)).abs() < 1e-12, "lastSuccessfulTime {last}");
        }
        s
    }

    fn set_real(&mut self, name: &str, x: f64) -> fmi3Status {
        unsafe { F::fmi3SetFloat64(self.c, &vr(name), 1, &x, 1) }
    }

    fn real(&mut self, name: &str) -> f64 {
        let mut x = f64::NAN;
        let s = unsafe { F::fmi3GetFloat64(self.c, &vr(name), 1, &mut x, 1) };
        assert_eq!(s, FMI3_OK, "{}", self.last_error());
        x
    }

    fn int(&mut self, name: &str) -> i32 {
        let mut x = -1;
        assert_eq!(
            unsafe { F::fmi3GetInt32(self.c, &vr(name), 1, &mut x, 1) },
            FMI3_OK
        );
        x
    }

    fn boolean(&mut self, name: &str) -> bool {
        let mut x = false;
        assert_eq!(
            unsafe { F::fmi3GetBoolean(self.c, &vr(name), 1, &mut x, 1) },
            FMI3_OK
        );
        x
    }

    fn messages(&self) -> Vec<String> {
        self.log
            .lock()
            .unwrap()
            .iter()
            .map(|(_, _, m)| m.clone())
            .collect()
    }

    fn last_error(&self) -> String {
        let log = self.log.lock().unwrap();
        let e = log.iter().rev().find(|(s, _, _)| *s >= FMI3_ERROR);
        e.map(|(_, _, m)| m.clone()).unwrap_or_default()
    }
}

impl Drop for Lag3 {
    fn drop(&mut self) {
        unsafe { F::fmi3FreeInstance(self.c) }
    }
}

#[test]
fn the_glue_describes_a_second_model_from_its_own_table() {
    assert_eq!(Lag::table().problems(), Vec::<String>::new());
    let x3 = model_description::<Lag>(FmiVersion::Fmi3);
    let x2 = model_description::<Lag>(FmiVersion::Fmi2);
    let token = instantiation_token::<Lag>();
    assert_ne!(token, instantiation_token::<HydraulicMuscleBundle>());
    assert!(x3.contains(&format!(
        "modelName=\"FirstOrderLag\" instantiationToken=\"{token}\""
    )));
    assert!(x2.contains(&format!("modelName=\"FirstOrderLag\" guid=\"{token}\"")));
    assert!(x3.contains("<CoSimulation modelIdentifier=\"FirstOrderLag\""));
    assert!(x3.contains("<DefaultExperiment startTime=\"0\" stopTime=\"2\" stepSize=\"0.01\"/>"));
    assert!(x3.contains(
        "<Float64 name=\"tau\" valueReference=\"1\" causality=\"parameter\" variability=\"fixed\" initial=\"exact\" description=\"Time constant\" declaredType=\"Time\" start=\"0.5\" min=\"0.001\" max=\"100\"/>"
    ), "{x3}");
    assert!(x3.contains("<Boolean name=\"hold\" valueReference=\"5\" causality=\"parameter\" variability=\"tunable\""));
    assert!(x3.contains(
        "<Int32 name=\"steps\" valueReference=\"8\" causality=\"output\" variability=\"discrete\""
    ));
    assert!(!x3.contains("Pressure"), "only the units in use");
    assert!(x3.contains(
        "<Unit name=\"s\"><BaseUnit s=\"1\"/><DisplayUnit name=\"ms\" factor=\"1000\"/></Unit>"
    ));
    assert!(x3.contains("description=\"Events: settling, initialisation, termination"));
    // FMI 2 leaves out `time`: the first variable is tau.
    assert!(x2.contains("<!-- index 1 -->\n    <ScalarVariable name=\"tau\" valueReference=\"1\""));
    let doc = documentation_html::<Lag>();
    assert!(doc.contains("<title>FirstOrderLag</title>"));
    assert!(doc.contains("<code>tau y' = K u - y</code>.</p>\n<h2>Variables</h2>"));
    assert!(doc.contains("<td><code>settled</code></td>"));
    assert!(doc.contains("(every output, 100 ms interval, 10 ms communication step)"));
}

#[test]
fn step_response_through_the_fmi3_entry_points_is_the_exact_lag() {
    let mut f = Lag3::new();
    assert_eq!(f.set_real("u", 1.0), FMI3_OK);
    assert_eq!(f.set_real("tau", 0.2), FMI3_OK);
    f.init();
    assert!(
        f.messages()
            .iter()
            .any(|m| m.contains("initialised at t = 0 s: tau = 0.2 s, K = 2"))
    );
    // Variable steps: 1 ms, 2.5 ms, 10 ms, repeated, to 20 tau.
    let (mut t, mut k) = (0.0, 0);
    for h in [1e-3, 2.5e-3, 1e-2].iter().cycle().take(900) {
        assert_eq!(f.step(t, *h), FMI3_OK, "{}", f.last_error());
        t += h;
        k += 1;
        let exact = 2.0 * -(-t / 0.2f64).exp_m1();
        assert!(
            (f.real("y") - exact).abs() < 1e-12,
            "t = {t}: {} vs {exact}",
            f.real("y")
        );
    }
    assert_eq!(f.int("steps"), k);
    assert!((f.real("time") - t).abs() < 1e-12);
    assert!(f.boolean("settled"), "y = {} after {t} s", f.real("y"));
    assert!(
        f.messages().iter().any(|m| m.contains("settled at y = ")),
        "event logged"
    );
    // A tunable parameter takes effect while stepping; the held output stays.
    assert_eq!(f.set_real("gain", 3.0), FMI3_OK, "{}", f.last_error());
    assert!(!f.boolean("settled"));
    let hold = vr("hold");
    assert_eq!(
        unsafe { F::fmi3SetBoolean(f.c, &hold, 1, &true, 1) },
        FMI3_OK
    );
    let y = f.real("y");
    assert_eq!(f.step(t, 0.1), FMI3_OK);
    assert_eq!(f.real("y").to_bits(), y.to_bits(), "held");
    assert_eq!(unsafe { F::fmi3Terminate(f.c) }, FMI3_OK);
    assert!(
        f.messages()
            .iter()
            .any(|m| m.contains("terminated at t = "))
    );
}

#[test]
fn the_fmi2_reference_loop_runs_the_lag() {
    let run = simulate::run::<Lag>(1.0, 0.01, 1, &[("u", 0.5), ("hold", 0.0)]).unwrap();
    assert_eq!(run.names, ["time", "y", "steps", "settled"]);
    assert_eq!(run.rows.len(), 101);
    for r in &run.rows {
        let exact = 2.0 * 0.5 * -(-r[0] / 0.5f64).exp_m1();
        assert!(
            (r[1] - exact).abs() < 1e-12,
            "t = {}: {} vs {exact}",
            r[0],
            r[1]
        );
    }
    assert_eq!(run.rows.last().unwrap()[2], 100.0);
    let e = simulate::run::<Lag>(1.0, 0.01, 1, &[("tau", 0.0)]).unwrap_err();
    assert!(
        e.contains("tau") && e.contains("below its minimum 0.001"),
        "{e}"
    );
}

#[test]
fn restoring_and_deserializing_a_state_redo_steps_bit_identically() {
    let mut f = Lag3::new();
    assert_eq!(f.set_real("u", 1.0), FMI3_OK);
    f.init();
    for k in 0..10 {
        assert_eq!(f.step(k as f64 * 0.01, 0.01), FMI3_OK);
    }
    let mut s: fmi3FMUState = std::ptr::null_mut();
    assert_eq!(unsafe { F::fmi3GetFMUState(f.c, &mut s) }, FMI3_OK);
    let redo = |f: &mut Lag3| {
        for k in 10..20 {
            assert_eq!(f.step(k as f64 * 0.01, 0.01), FMI3_OK, "{}", f.last_error());
        }
        (f.real("y").to_bits(), f.int("steps"))
    };
    let after = redo(&mut f);
    assert_eq!(unsafe { F::fmi3SetFMUState(f.c, s) }, FMI3_OK);
    assert_eq!(redo(&mut f), after);

    let mut size = 0;
    assert_eq!(
        unsafe { F::fmi3SerializedFMUStateSize(f.c, s, &mut size) },
        FMI3_OK
    );
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { F::fmi3SerializeFMUState(f.c, s, bytes.as_mut_ptr(), size) },
        FMI3_OK
    );
    let mut g = Lag3::new();
    let mut s2: fmi3FMUState = std::ptr::null_mut();
    let d = unsafe { F::fmi3DeserializeFMUState(g.c, bytes.as_ptr(), size, &mut s2) };
    assert_eq!(d, FMI3_OK, "{}", g.last_error());
    assert_eq!(unsafe { F::fmi3SetFMUState(g.c, s2) }, FMI3_OK);
    assert_eq!(
        redo(&mut g),
        after,
        "a fresh instance redoes the same steps"
    );

    // A state of another model version (token) is refused by name.
    let forged = Snapshot::<Lag> {
        token: instantiation_token::<HydraulicMuscleBundle>(),
        state: ModelState::StepMode,
        time: 0.0,
        start_time: 0.0,
        clock_ns: 0,
        model: Lag::default(),
    };
    let other = serialize(&forged).unwrap();
    let mut s3: fmi3FMUState = std::ptr::null_mut();
    let d = unsafe { F::fmi3DeserializeFMUState(g.c, other.as_ptr(), other.len(), &mut s3) };
    assert_eq!(d, FMI3_ERROR);
    assert!(s3.is_null());
    assert!(
        g.last_error()
            .contains("written by a different model version"),
        "{}",
        g.last_error()
    );
    assert_eq!(unsafe { F::fmi3FreeFMUState(f.c, &mut s) }, FMI3_OK);
    assert_eq!(unsafe { F::fmi3FreeFMUState(g.c, &mut s2) }, FMI3_OK);
    assert!(s.is_null() && s2.is_null());
}

#[test]
fn bad_calls_and_values_are_refused_by_name_and_the_instance_stays_usable() {
    let log = Lag3::with_token("{00000000-0000-0000-0000-000000000000}")
        .err()
        .expect("refused");
    assert!(
        log.lock()
            .unwrap()
            .iter()
            .any(|(_, _, m)| m.contains("instantiationToken"))
    );

    let mut f = Lag3::new();
    assert_eq!(f.step(0.0, 0.01), FMI3_ERROR);
    assert!(
        f.last_error()
            .contains("fmi3DoStep: not allowed in state Instantiated")
    );
    assert_eq!(f.set_real("tau", 1e-4), FMI3_ERROR);
    assert!(
        f.last_error()
            .contains("`tau` = 0.0001 is below its minimum 0.001"),
        "{}",
        f.last_error()
    );
    assert_eq!(f.set_real("u", f64::NAN), FMI3_ERROR);
    assert!(
        f.last_error().contains("`u` = NaN is not finite"),
        "{}",
        f.last_error()
    );
    assert_eq!(f.set_real("y", 1.0), FMI3_ERROR);
    assert!(
        f.last_error()
            .contains("`y` (vr 7) is an output, it cannot be set")
    );
    let tau = vr("tau");
    assert_eq!(unsafe { F::fmi3SetInt32(f.c, &tau, 1, &3, 1) }, FMI3_ERROR);
    assert!(
        f.last_error()
            .contains("`tau` (vr 1) is Real/Float64, not Integer/Int32")
    );
    let unknown = 99;
    assert_eq!(
        unsafe { F::fmi3SetFloat64(f.c, &unknown, 1, &1.0, 1) },
        FMI3_ERROR
    );
    assert!(
        f.last_error()
            .contains("unknown value reference 99 (valid: 0..9)")
    );
    f.init();
    assert_eq!(f.set_real("tau", 1.0), FMI3_ERROR);
    assert!(
        f.last_error()
            .contains("`tau` (vr 1) is a fixed parameter and cannot be set in state StepMode")
    );
    assert_eq!(f.step(0.0, 0.01), FMI3_OK, "still usable");
}

#[test]
fn model_errors_at_initialisation_and_in_a_step_are_reported_and_recovered() {
    let mut f = Lag3::new();
    assert_eq!(f.set_real("y0", 20.0), FMI3_OK);
    assert_eq!(f.enter_init(), FMI3_OK);
    assert_eq!(
        f.real("y"),
        20.0,
        "outputs in initialisation mode follow the parameters"
    );
    assert_eq!(f.exit_init(), FMI3_ERROR);
    assert!(
        f.last_error()
            .contains("fmi3ExitInitializationMode: invalid parameters: y0 = 20 exceeds limit = 10"),
        "{}",
        f.last_error()
    );
    assert_eq!(
        f.set_real("y0", 0.0),
        FMI3_OK,
        "still in initialisation mode"
    );
    assert_eq!(f.exit_init(), FMI3_OK, "{}", f.last_error());
    // K u = 100 drives y past the limit within a few steps of tau.
    assert_eq!(f.set_real("u", 50.0), FMI3_OK);
    let mut t = 0.0;
    let status = loop {
        let s = f.step(t, 0.05);
        if s != FMI3_OK {
            break s;
        }
        t += 0.05;
    };
    assert_eq!(status, FMI3_ERROR);
    assert!(
        f.last_error().contains("model failed at t = ")
            && f.last_error()
                .contains("exceeds limit = 10; the instance needs Reset"),
        "{}",
        f.last_error()
    );
    assert!(f.real("y") > 10.0, "getters still work");
    assert_eq!(f.step(t, 0.05), FMI3_ERROR);
    assert!(f.last_error().contains("not allowed in state Error"));
    assert_eq!(unsafe { F::fmi3Reset(f.c) }, FMI3_OK);
    f.init();
    assert_eq!(f.real("u"), 0.0, "reset restores the start values");
    assert_eq!(f.step(0.0, 0.05), FMI3_OK);
}

/// When the model refuses a value of a multi-value set (here the gain
/// while the output is held), the values applied before it are put back.
#[test]
fn a_model_refusal_in_a_multi_value_set_undoes_the_values_before_it() {
    let mut f = Lag3::new();
    f.init();
    let hold = vr("hold");
    assert_eq!(
        unsafe { F::fmi3SetBoolean(f.c, &hold, 1, &true, 1) },
        FMI3_OK
    );
    let vrs = [vr("u"), vr("gain")];
    let s = unsafe { F::fmi3SetFloat64(f.c, vrs.as_ptr(), 2, [5.0, 3.0].as_ptr(), 2) };
    assert_eq!(s, FMI3_ERROR);
    assert!(
        f.last_error().contains(
            "`gain`: cannot change while the output is held (no value of this call was applied)"
        ),
        "{}",
        f.last_error()
    );
    assert_eq!((f.real("u"), f.real("gain")), (0.0, 2.0), "u was put back");
    assert_eq!(f.step(0.0, 0.01), FMI3_OK);
}

/// No panic message reaches the host's stderr.
///
/// Symptom: a contained panic (e.g. a step after a corrupted FMU state) printed a Rust
/// panic message and backtrace on the host's stderr. Cause: the default panic hook runs
/// before `catch_unwind` catches. Fix: `ffi::contain` installs once a hook that stays
/// silent for panics inside FMU calls on that thread and records them for the FMU's
/// logger (`internal error (panic at file:line: message)`).
///
/// The host is this test binary run again as a child process (so that its real stderr
/// can be read); the child steps a lag whose advance panics.
#[test]
fn a_contained_panic_reaches_the_fmu_logger_and_not_stderr() {
    const CHILD: &str = "HYDROMUSCLE_PANIC_CHILD";
    if std::env::var_os(CHILD).is_some() {
        let mut f = Lag3::new();
        assert_eq!(f.set_real("u", 13.0), FMI3_OK);
        f.init();
        assert_eq!(f.step(0.0, 0.01), FMI3_ERROR);
        let e = f.last_error();
        assert!(
            e.contains("fmi3DoStep: internal error (panic at fmu/tests/first_order_lag.rs:")
                && e.contains("deliberate bug: u = 13); the instance needs Reset"),
            "{e}"
        );
        assert_eq!(f.step(0.01, 0.01), FMI3_ERROR, "error state after a panic");
        assert_eq!(unsafe { F::fmi3Reset(f.c) }, FMI3_OK);
        // A panic outside an FMU call still reaches the previous hook.
        let r = std::panic::catch_unwind(|| panic!("outside an FMU call"));
        assert!(r.is_err());
        println!("child done");
        return;
    }
    let exe = std::env::current_exe().unwrap();
    let out = std::process::Command::new(exe)
        .args([
            "a_contained_panic_reaches_the_fmu_logger_and_not_stderr",
            "--exact",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD, "1")
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(stdout.contains("child done"), "{stdout}");
    assert!(!stderr.contains("deliberate bug"), "stderr: {stderr}");
    assert!(
        stderr.contains("outside an FMU call"),
        "other panics still print: {stderr}"
    );
}
