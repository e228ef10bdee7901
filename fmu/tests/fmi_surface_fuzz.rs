//! The project fuzzes its own FMI surface: random call sequences over the three archives
//! and both FMI versions, through the exported C functions, and random in-range
//! parameter sets.
//!
//! Promises checked (fmu/README.md, "Behaviour importers can rely on"):
//! - no panic escapes (one would abort this process) and none is caught and logged;
//! - every refused call (`Error` from a setter, a getter, a lifecycle call, a step that
//!   is refused before it runs, a state call) leaves the instance as it was: everything
//!   the getters read and the time are unchanged;
//! - a step of a valid length in step mode fails only where a value the importer set was
//!   out of what can run, and then the message names it; a refused
//!   `ExitInitializationMode` names a variable;
//! - a state got, serialized, deserialized and set again changes nothing;
//! - every in-range parameter set (each value its default, a corner of its range or a
//!   random value inside it) is refused at `ExitInitializationMode` naming a variable,
//!   or runs 1 s of 1 ms steps with finite outputs.
//!
//! `HYDROMUSCLE_FUZZ_CASES` sets the number of cases of each property (CI: the default),
//! `HYDROMUSCLE_FUZZ_SEED` the random stream (CI: [`CI_SEED`], so that a CI run is
//! reproducible; every run prints its seed); the longer campaign draws new seeds, and its
//! figures are in docs/reliability.md.

mod common;
mod fuzz;

use std::sync::atomic::{AtomicU64, Ordering};

use fuzz::{Inst, Model, St, Var};
use hydromuscle_fmu::variables::{Causality, VarType};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};

/// The random stream of a run without `HYDROMUSCLE_FUZZ_SEED`.
const CI_SEED: u64 = 20261225;

/// Cases of each property: `HYDROMUSCLE_FUZZ_CASES`, else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("HYDROMUSCLE_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn runner(cases: u32) -> TestRunner {
    let seed = std::env::var("HYDROMUSCLE_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(CI_SEED);
    eprintln!("fuzz: {cases} cases, HYDROMUSCLE_FUZZ_SEED={seed}");
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 256,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &bytes))
}

/// A value for a settable variable.
#[derive(Clone, Copy, Debug)]
enum Val {
    /// Inside the range, at this fraction (log-spaced where the range spans decades).
    Frac(f64),
    Min,
    Max,
    BeyondMin,
    BeyondMax,
    NaN,
    Inf,
    NegInf,
    Huge,
}

/// A step length.
#[derive(Clone, Copy, Debug)]
enum Len {
    Ms,
    Frac(f64),
    Zero,
    Negative,
    NaN,
    TooLong,
}

#[derive(Clone, Debug)]
enum Op {
    Set(prop::sample::Index, Val),
    SetWrongType(prop::sample::Index),
    GetAll,
    EnterInit,
    ExitInit,
    Step(Len),
    Steps(u16),
    StateRoundTrip,
    Garbage(Vec<u8>),
    Reset,
    Terminate,
}

/// The lifecycle as the importer tracks it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Instantiated,
    Init,
    Step,
    Terminated,
    Failed,
}

fn val() -> impl Strategy<Value = Val> {
    prop_oneof![
        6 => (0.0..=1.0f64).prop_map(Val::Frac),
        2 => Just(Val::Min),
        2 => Just(Val::Max),
        1 => Just(Val::BeyondMin),
        1 => Just(Val::BeyondMax),
        1 => Just(Val::NaN),
        1 => Just(Val::Inf),
        1 => Just(Val::NegInf),
        1 => Just(Val::Huge),
    ]
}

fn len() -> impl Strategy<Value = Len> {
    prop_oneof![
        8 => Just(Len::Ms),
        4 => (0.0..=1.0f64).prop_map(Len::Frac),
        1 => Just(Len::Zero),
        1 => Just(Len::Negative),
        1 => Just(Len::NaN),
        1 => Just(Len::TooLong),
    ]
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        12 => (any::<prop::sample::Index>(), val()).prop_map(|(i, v)| Op::Set(i, v)),
        1 => any::<prop::sample::Index>().prop_map(Op::SetWrongType),
        2 => Just(Op::GetAll),
        3 => Just(Op::EnterInit),
        3 => Just(Op::ExitInit),
        6 => len().prop_map(Op::Step),
        2 => (1u16..200).prop_map(Op::Steps),
        2 => Just(Op::StateRoundTrip),
        1 => prop::collection::vec(any::<u8>(), 0..64).prop_map(Op::Garbage),
        1 => Just(Op::Reset),
        1 => Just(Op::Terminate),
    ]
}

fn target() -> impl Strategy<Value = (Model, u8)> {
    (
        prop_oneof![
            Just(Model::Bundle),
            Just(Model::Arm),
            Just(Model::Controller)
        ],
        prop_oneof![Just(2u8), Just(3u8)],
    )
}

/// The real value `v` stands for in `var`'s range.
fn real_of(var: &Var, v: Val) -> f64 {
    // A bound not declared (none is, today) is taken a million times the other away.
    let lo = var
        .min
        .unwrap_or(var.max.map_or(-1e6, |hi| hi - hi.abs().max(1.0) * 1e6));
    let hi = var.max.unwrap_or(lo + lo.abs().max(1.0) * 1e6);
    match v {
        Val::Frac(f) if lo > 0.0 && hi / lo > 100.0 => {
            (lo.ln() + f * (hi.ln() - lo.ln())).exp().clamp(lo, hi)
        }
        Val::Frac(f) => (lo + f * (hi - lo)).clamp(lo, hi),
        Val::Min => lo,
        Val::Max => hi,
        Val::BeyondMin => lo - lo.abs().max(1.0) * 1e-9,
        Val::BeyondMax => hi + hi.abs().max(1.0) * 1e-9,
        Val::NaN => f64::NAN,
        Val::Inf => f64::INFINITY,
        Val::NegInf => f64::NEG_INFINITY,
        Val::Huge => 1e308,
    }
}

/// Whether `x` is finite and inside `var`'s declared range (a bound not declared does
/// not bound it).
fn inside(var: &Var, x: f64) -> bool {
    x.is_finite() && var.min.is_none_or(|m| x >= m) && var.max.is_none_or(|m| x <= m)
}

/// Sets `var` to what `v` stands for with the setter of its type; whether the value
/// was inside the declared range.
fn set(inst: &mut Inst, var: &Var, v: Val) -> (St, bool) {
    match var.ty {
        VarType::Real { .. } => {
            let x = real_of(var, v);
            (inst.set_real(var.vr, x), inside(var, x))
        }
        VarType::Integer => {
            let x = real_of(var, v);
            let i = if x.is_finite() {
                x.round().clamp(i32::MIN as f64, i32::MAX as f64) as i32
            } else {
                i32::MAX
            };
            (inst.set_int(var.vr, i), inside(var, i as f64))
        }
        VarType::Boolean => {
            let b = matches!(v, Val::Max | Val::BeyondMax) || matches!(v, Val::Frac(f) if f > 0.5);
            (inst.set_bool(var.vr, b), true)
        }
    }
}

static SEQUENCES: AtomicU64 = AtomicU64::new(0);
static CALLS: AtomicU64 = AtomicU64::new(0);
static REFUSED: AtomicU64 = AtomicU64::new(0);

/// Fails the case if anything the getters read or the time changed across a refused
/// call.
fn unchanged(
    inst: &mut Inst,
    vars: &[Var],
    before: &(Vec<(St, u64)>, u64),
    what: &str,
) -> Result<(), TestCaseError> {
    let after = inst.snapshot(vars);
    if &after != before {
        let changed: Vec<&str> = vars
            .iter()
            .zip(before.0.iter().zip(&after.0))
            .filter(|(_, (a, b))| a != b)
            .map(|(v, _)| v.name.as_str())
            .collect();
        return Err(TestCaseError::fail(format!(
            "{what} was refused ({}) but changed {changed:?} (time {} -> {})",
            inst.last_message(),
            f64::from_bits(before.1),
            f64::from_bits(after.1)
        )));
    }
    Ok(())
}

/// Whether `message` names one of the table's variables.
fn names_a_variable(message: &str, vars: &[Var]) -> bool {
    vars.iter()
        .any(|v| v.causality != Causality::Output && message.contains(v.name.as_str()))
}

/// Runs one call sequence and checks the promises after each call.
fn run_sequence(model: Model, version: u8, ops: &[Op]) -> Result<(), TestCaseError> {
    let vars = model.vars();
    let settable: Vec<&Var> = vars
        .iter()
        .filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
        .collect();
    let mut inst = Inst::new(model, version);
    let mut mode = Mode::Instantiated;
    // The inputs set since instantiation: a step may still fail on one the model cannot
    // follow (a chord the braid cannot reach), naming it.
    let mut inputs_set: Vec<String> = Vec::new();
    for op in ops {
        let before = inst.snapshot(&vars);
        let (status, what): (St, String) = match op {
            Op::Set(i, v) => {
                let var = settable[i.index(settable.len())];
                let (s, inside) = set(&mut inst, var, *v);
                if s == 0 && var.causality == Causality::Input {
                    inputs_set.push(var.name.clone());
                }
                if s == 0 && !inside {
                    return Err(TestCaseError::fail(format!(
                        "{} = {v:?} (outside its declared range) was accepted",
                        var.name
                    )));
                }
                (s, format!("set {} = {v:?}", var.name))
            }
            Op::SetWrongType(i) => {
                let var = settable[i.index(settable.len())];
                let s = match var.ty {
                    VarType::Real { .. } => inst.set_int(var.vr, 1),
                    _ => inst.set_real(var.vr, 1.0),
                };
                if s == 0 {
                    return Err(TestCaseError::fail(format!(
                        "{}: a setter of another type was accepted",
                        var.name
                    )));
                }
                (s, format!("wrong-type set of {}", var.name))
            }
            Op::GetAll => (0, "get".into()),
            Op::EnterInit => {
                let s = inst.enter_init();
                if s == 0 {
                    mode = Mode::Init;
                }
                (s, "enter initialisation".into())
            }
            Op::ExitInit => {
                let s = inst.exit_init();
                if s == 0 {
                    mode = Mode::Step;
                } else if mode == Mode::Init && !names_a_variable(&inst.last_message(), &vars) {
                    return Err(TestCaseError::fail(format!(
                        "ExitInitializationMode refused without naming a variable: {}",
                        inst.last_message()
                    )));
                }
                (s, "exit initialisation".into())
            }
            Op::Step(l) => {
                let h = match l {
                    Len::Ms => 1e-3,
                    Len::Frac(f) => 1e-5 * (1e4f64).powf(*f),
                    Len::Zero => 0.0,
                    Len::Negative => -1e-3,
                    Len::NaN => f64::NAN,
                    Len::TooLong => 1e3,
                };
                let s = inst.step(h);
                let valid = matches!(l, Len::Ms | Len::Frac(_));
                if s != 0 && valid && mode == Mode::Step {
                    step_failure(&inst, &inputs_set)?;
                    mode = Mode::Failed;
                    continue;
                }
                (s, format!("step h = {h}"))
            }
            Op::Steps(n) => {
                let mut s = 0;
                for _ in 0..*n {
                    s = inst.step(1e-3);
                    if s != 0 {
                        break;
                    }
                }
                if s != 0 && mode == Mode::Step {
                    step_failure(&inst, &inputs_set)?;
                    mode = Mode::Failed;
                    continue;
                }
                (s, format!("{n} steps"))
            }
            Op::StateRoundTrip => {
                let s = inst.state_round_trip();
                unchanged(&mut inst, &vars, &before, "a state round trip")?;
                (
                    s.iter().copied().max().unwrap_or(0),
                    "state round trip".into(),
                )
            }
            Op::Garbage(bytes) => (inst.restore_bytes(bytes), "deserialize garbage".into()),
            Op::Reset => {
                let s = inst.reset();
                if s == 0 {
                    mode = Mode::Instantiated;
                }
                (s, "reset".into())
            }
            Op::Terminate => {
                let s = inst.terminate();
                if s == 0 {
                    mode = Mode::Terminated;
                }
                (s, "terminate".into())
            }
        };
        if status >= 3 {
            REFUSED.fetch_add(1, Ordering::Relaxed);
            unchanged(&mut inst, &vars, &before, &what)?;
        }
        if let Some(m) = inst.messages().iter().find(|m| m.contains("panic")) {
            return Err(TestCaseError::fail(format!("after {what}: {m}")));
        }
    }
    SEQUENCES.fetch_add(1, Ordering::Relaxed);
    CALLS.fetch_add(inst.calls, Ordering::Relaxed);
    Ok(())
}

static INPUT_FAILURES: AtomicU64 = AtomicU64::new(0);

/// A step of a valid length failed in step mode with every value in range (one outside
/// was refused by its setter, checked above): a finding, unless the message names an
/// input the importer set (a value the model cannot follow at that instant, which only
/// the step can see).
fn step_failure(inst: &Inst, inputs_set: &[String]) -> Result<(), TestCaseError> {
    let m = inst.last_message();
    if inputs_set.iter().any(|n| m.contains(&format!("`{n}`"))) {
        INPUT_FAILURES.fetch_add(1, Ordering::Relaxed);
        return Ok(());
    }
    Err(TestCaseError::fail(format!(
        "a step failed with every value in range: {m}"
    )))
}

#[test]
fn random_call_sequences_keep_the_fmi_promises() {
    let n = cases(24);
    let mut r = runner(n);
    let strategy = (target(), prop::collection::vec(op(), 1..48));
    let result = r.run(&strategy, |((model, version), ops)| {
        run_sequence(model, version, &ops)
    });
    eprintln!(
        "fuzz: {} call sequences, {} calls, {} refused calls, {} steps failed naming an input",
        SEQUENCES.load(Ordering::Relaxed),
        CALLS.load(Ordering::Relaxed),
        REFUSED.load(Ordering::Relaxed),
        INPUT_FAILURES.load(Ordering::Relaxed)
    );
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// A parameter's value in a random set: mostly its default, else a corner or inside.
fn param_val() -> impl Strategy<Value = Option<Val>> {
    prop_oneof![
        12 => Just(None),
        2 => Just(Some(Val::Min)),
        2 => Just(Some(Val::Max)),
        3 => (0.0..=1.0f64).prop_map(|f| Some(Val::Frac(f))),
    ]
}

static SETS: AtomicU64 = AtomicU64::new(0);
static SETS_RUN: AtomicU64 = AtomicU64::new(0);

/// Sets the chosen parameters, initialises and runs 1 s.
fn run_parameter_set(
    model: Model,
    version: u8,
    choice: &[Option<Val>],
) -> Result<(), TestCaseError> {
    let vars = model.vars();
    let params: Vec<&Var> = vars
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .collect();
    let mut inst = Inst::new(model, version);
    let mut set_names = Vec::new();
    for (var, v) in params.iter().zip(choice) {
        let Some(v) = v else { continue };
        let (s, _) = set(&mut inst, var, *v);
        if s != 0 {
            return Err(TestCaseError::fail(format!(
                "{} = {v:?} (in range) refused: {}",
                var.name,
                inst.last_message()
            )));
        }
        set_names.push(format!("{} = {v:?}", var.name));
    }
    SETS.fetch_add(1, Ordering::Relaxed);
    prop_assert_eq!(inst.enter_init(), 0, "{}", inst.last_message());
    if inst.exit_init() != 0 {
        let m = inst.last_message();
        prop_assert!(
            names_a_variable(&m, &vars),
            "refused without naming a variable: {m}"
        );
        return Ok(());
    }
    for k in 0..1000 {
        if inst.step(1e-3) != 0 {
            return Err(TestCaseError::fail(format!(
                "step {k} of the accepted set {set_names:?} failed: {}",
                inst.last_message()
            )));
        }
    }
    for v in vars.iter().filter(|v| v.causality == Causality::Output) {
        if let (0, bits) = inst.get(v)
            && matches!(v.ty, VarType::Real { .. })
            && !f64::from_bits(bits).is_finite()
        {
            return Err(TestCaseError::fail(format!(
                "{} = {} after 1 s of {set_names:?}",
                v.name,
                f64::from_bits(bits)
            )));
        }
    }
    SETS_RUN.fetch_add(1, Ordering::Relaxed);
    CALLS.fetch_add(inst.calls, Ordering::Relaxed);
    Ok(())
}

#[test]
fn random_in_range_parameter_sets_run_or_are_refused_at_initialisation() {
    let n = cases(24);
    let mut r = runner(n);
    let strategy = (target(), prop::collection::vec(param_val(), 200));
    let result = r.run(&strategy, |((model, version), choice)| {
        run_parameter_set(model, version, &choice)
    });
    eprintln!(
        "fuzz: {} in-range parameter sets, {} ran 1 s",
        SETS.load(Ordering::Relaxed),
        SETS_RUN.load(Ordering::Relaxed)
    );
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// Regression test (found by the parameter-set property above).
/// Symptom: the controller archive refused a downshift fraction above the upshift
/// fraction with "`recruitment.downshift[0]` = 0.5 is out of range", a name the
/// importer never set. Cause: the controller archive passed the models' errors on
/// unrenamed (the bundle archive renamed them). Fix: its `ExitInitializationMode`
/// renames them through its own table, as the bundle's does.
#[test]
fn the_controller_archive_names_the_variable_the_user_set() {
    for version in [2, 3] {
        let model = Model::Controller;
        let vars = model.vars();
        let vr = |n: &str| vars.iter().find(|v| v.name == n).unwrap().vr;
        let mut inst = Inst::new(model, version);
        assert_eq!(inst.set_real(vr("recruitment.upshift_fraction"), 0.01), 0);
        assert_eq!(inst.enter_init(), 0);
        assert_eq!(inst.exit_init(), 3);
        let m = inst.last_message();
        assert!(
            m.contains("`recruitment.post_downshift_fraction (between levels 1 and 2)` = "),
            "FMI {version}: {m}"
        );
    }
}
