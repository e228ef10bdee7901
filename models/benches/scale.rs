//! How the closed-loop step grows with the bundle's layout: `N` = 1..6 motor units of 2
//! fibers (2..12 fibers) and 3 units of 4 fibers (12 fibers), variable recruitment over
//! the `N` units, the chapter 2 lift at 4.54 kg with its PI gains, built-in arm. Prints,
//! per layout: ns per 1 ms step, wall and this thread's CPU time (medians of batches
//! restarted from one saved state 5 s into the lift), the implicit solves per step ([`SolverCounters`]) and the memory one
//! instance holds after the warm-up (`size_of::<System>()` plus the heap of a clone,
//! counted by this binary's allocator). A benchmark: figures, no assertions.
//! `cargo bench -p hydromuscle-models --bench scale [-- --batches N]`

use std::alloc::{GlobalAlloc, Layout, System as SystemAlloc};
use std::hint::black_box;
use std::sync::atomic::{AtomicIsize, Ordering};
use std::time::Instant;

use hydromuscle_models::SolverCounters;
use hydromuscle_models::recruitment::RecruitmentParams;
use hydromuscle_models::system::{System, SystemParams};

/// Bytes live on the heap (allocated minus freed).
static LIVE: AtomicIsize = AtomicIsize::new(0);

struct Counting;

// SAFETY: forwards every call to the system allocator unchanged; only counts bytes.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LIVE.fetch_add(layout.size() as isize, Ordering::Relaxed);
        // SAFETY: the caller's contract is passed through.
        unsafe { SystemAlloc.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size() as isize, Ordering::Relaxed);
        // SAFETY: the caller's contract is passed through.
        unsafe { SystemAlloc.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LIVE.fetch_add(
            new_size as isize - layout.size() as isize,
            Ordering::Relaxed,
        );
        // SAFETY: the caller's contract is passed through.
        unsafe { SystemAlloc.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// This thread's CPU time, ns (`/proc/thread-self/schedstat`; 0 where there is none): the
/// other load on the machine inflates it far less than wall time.
fn thread_cpu_ns() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()))
        .unwrap_or(0.0)
}

fn params(units: usize, fibers_per_unit: usize) -> SystemParams {
    let mut p = SystemParams::chapter2_lift(4.54, RecruitmentParams::thesis_variable(3)).unwrap();
    p.bundle = p.bundle.with_layout(units, fibers_per_unit);
    p.recruitment = RecruitmentParams::thesis_variable(units);
    p
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let batches = args
        .iter()
        .position(|a| a == "--batches")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(9usize);
    let batch = 2000;
    println!(
        "closed-loop System step vs layout (1 ms, variable recruitment, PI, built-in arm, 4.54 kg lift from 5 s; median of {batches} batches of {batch} steps)"
    );
    println!(
        "{:>5} {:>6} {:>8} {:>8} {:>10} {:>9} {:>9} {:>11} {:>10}",
        "units",
        "fibers",
        "ns wall",
        "ns CPU",
        "CPU/fiber",
        "rail it.",
        "unit sol.",
        "evals/solve",
        "bytes"
    );
    let mut layouts: Vec<(usize, usize)> = (1..=6).map(|n| (n, 2)).collect();
    layouts.push((3, 4));
    for (units, k) in layouts {
        let mut s = System::new(params(units, k)).unwrap();
        s.advance(5.0).unwrap();
        // an instance's heap after the warm-up, counted on a clone
        let before = LIVE.load(Ordering::Relaxed);
        let saved = s.clone();
        let bytes = LIVE.load(Ordering::Relaxed) - before + std::mem::size_of::<System>() as isize;
        let mut times = Vec::with_capacity(batches);
        let mut cpu = Vec::with_capacity(batches);
        let mut counters = SolverCounters::default();
        for _ in 0..batches {
            let mut s = saved.clone();
            s.reset_solver_counters();
            let (t, cpu0) = (Instant::now(), thread_cpu_ns());
            for _ in 0..batch {
                s.advance(black_box(1e-3)).unwrap();
            }
            times.push(t.elapsed().as_secs_f64() * 1e9 / batch as f64);
            cpu.push((thread_cpu_ns() - cpu0) / batch as f64);
            counters = s.solver_counters();
            black_box(s.outputs().angle);
        }
        times.sort_by(f64::total_cmp);
        cpu.sort_by(f64::total_cmp);
        let (ns, cpu_ns) = (times[times.len() / 2], cpu[cpu.len() / 2]);
        let per = |x: u64| x as f64 / counters.steps.max(1) as f64;
        println!(
            "{:>5} {:>6} {:>8.0} {:>8.0} {:>10.0} {:>9.2} {:>9.2} {:>11.2} {:>10}",
            units,
            units * k,
            ns,
            cpu_ns,
            cpu_ns / (units * k) as f64,
            per(counters.rail_iterations),
            per(counters.unit_solves),
            counters.unit_evaluations as f64 / counters.unit_solves.max(1) as f64,
            bytes
        );
    }
}
