//! The co-simulation step allocates nothing on the testbed's side (the driver
//! glue around the FMU call is O(1) and allocation-free), counted by a global allocator
//! wrapped around the system's (per thread). What rapier's `PhysicsWorld::step` allocates
//! for its own workspaces (~13 small allocations per step of this rig, nalgebra's dynamic
//! matrices of the multibody) is rapier's and not counted: the glue around it is.
//!
//! Symptom: the FMU driver cloned the archive's path (a heap `PathBuf`) on
//! every step, only to name it in an error that almost never comes. Cause: the error
//! closure captured an owned copy so that it could outlive the borrow of the backend.
//! Fix: the closure borrows the path and the time (split borrows); the error path alone
//! formats. The FMU's own allocations (its binary has its own allocator) are not counted
//! here; its `doStep` is allocation-free by the FMU crate's tests.

use hydromuscle_testbed::fmu::archive::FmiVersion;
use hydromuscle_testbed::fmu::driver::{FmuDriver, FmuDriverOptions, ParamValue};
use hydromuscle_testbed::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::PathBuf;

struct Counting;

thread_local! {
    // per thread: the test harness runs other tests beside this one
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: an allocation while the thread's locals are torn down is not counted
    let _ = ALLOCATIONS.try_with(|a| a.set(a.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `n` calls of `f` after as many warm-up calls.
fn allocations_in(n: usize, mut f: impl FnMut()) -> usize {
    for _ in 0..n {
        f();
    }
    let before = ALLOCATIONS.with(Cell::get);
    for _ in 0..n {
        f();
    }
    ALLOCATIONS.with(Cell::get) - before
}

fn rig() -> Rig {
    Rig::thesis(RigOptions {
        load_mass: Some(4.54),
        ..RigOptions::default()
    })
    .unwrap()
}

/// The step's glue around rapier's `PhysicsWorld::step` (which sizes its own workspaces
/// and is not ours to count): chords, the driver, forces and tensions.
fn glue_allocations<D: MuscleDriver>(rig: &mut Rig, driver: &mut D) -> usize {
    let n = rig.fiber_count();
    let mut chords = Vec::with_capacity(n);
    let (mut lengths, mut rates, mut tensions) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut out = vec![FiberOutput::default(); n];
    let mut time = 0.0;
    allocations_in(500, || {
        rig.chords(&mut chords);
        for (i, c) in chords.iter().enumerate() {
            lengths[i] = c.length;
            rates[i] = c.rate;
        }
        let inputs = DriverInputs {
            time,
            dt: rig.dt(),
            joint_angle: rig.arm_angle(),
            joint_rate: rig.arm_rate(),
            chords: &lengths,
            chord_rates: &rates,
        };
        driver.step(&inputs, &mut out).unwrap();
        for (t, o) in tensions.iter_mut().zip(&out) {
            *t = o.tension;
        }
        rig.reset_forces();
        rig.apply_tensions(&chords, &tensions).unwrap();
        time += rig.dt();
    })
}

#[test]
fn the_step_glue_with_constant_tensions_allocates_nothing() {
    let mut rig = rig();
    let n = rig.fiber_count();
    let f = rig::reduced_arm::ReducedArm::from_rig(&rig).holding_tension() / n as f64;
    let rest = rig.sidecar().bundle.active_length;
    let mut driver = ConstantTension::new(vec![f; n], rest).unwrap();
    assert_eq!(glue_allocations(&mut rig, &mut driver), 0);
}

#[test]
#[ignore = "needs build/fmu (scripts/build-fmu.sh); run with --ignored"]
fn the_fmu_driver_step_allocates_nothing() {
    let dir = std::env::var_os("HYDROMUSCLE_FMU_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../build/fmu"));
    let archive = dir.join("HydraulicMuscleBundle-fmi3.fmu");
    assert!(
        archive.is_file(),
        "missing {}: run scripts/build-fmu.sh (or set HYDROMUSCLE_FMU_DIR)",
        archive.display()
    );
    let mut rig = rig();
    let options = FmuDriverOptions {
        version: FmiVersion::Fmi3,
        parameters: vec![("arm.load_mass".into(), ParamValue::Real(4.54))],
        ..FmuDriverOptions::default()
    };
    let mut driver = FmuDriver::open(&archive, rig.fiber_count(), &options).unwrap();
    let count = glue_allocations(&mut rig, &mut driver);
    assert_eq!(
        count, 0,
        "{count} allocations in 500 steps of the driver glue"
    );
}
