//! A communication step longer than the controller period runs as whole 1 ms internal
//! steps: the outputs (the window metrics among them) are bit for bit those of an
//! importer stepping at 1 ms, through FMI 2 and FMI 3, and a step that is not a whole
//! number of periods ends with a partial step, as an importer's 1 ms steps followed by
//! the rest would.

mod common;

use common::*;
use hydromuscle_fmu::types::*;
use hydromuscle_fmu::variables::VarType;

const H: f64 = 1e-3;

/// An FMI 3 instance with the metrics' window (1, 3] s, initialised at 0.
fn fmu3(name: &str) -> Fmu3 {
    let mut f = Fmu3::new(name);
    assert_eq!(f.set_real(vr("metrics.window_start"), 1.0), FMI3_OK);
    assert_eq!(f.set_real(vr("metrics.window_end"), 3.0), FMI3_OK);
    f.init();
    f
}

/// Steps `f` from `t` by `n` steps of `h`; returns the end time.
fn run3(f: &mut Fmu3, mut t: f64, h: f64, n: usize) -> f64 {
    for _ in 0..n {
        assert_eq!(f.step(t, h), FMI3_OK, "{}", f.last_error());
        t += h;
    }
    t
}

#[test]
fn long_communication_steps_give_the_outputs_of_1_ms_steps_bit_for_bit_fmi3() {
    let mut a = fmu3("a");
    run3(&mut a, 0.0, H, 3000);
    let expected = a.output_bits();
    assert_eq!(
        a.int(vr("metrics.samples")),
        2000,
        "1 ms samples in (1, 3] s"
    );
    assert!(a.real(vr("metrics.rms_error")) > 0.0);
    assert!(a.real(vr("metrics.peak_unit_pressure")) > 0.0);
    for (h, n) in [(0.25, 12), (3.0, 1), (0.007, 428)] {
        let mut b = fmu3("b");
        let t = run3(&mut b, 0.0, h, n);
        let t = run3(&mut b, t, H, ((3.0 - t) / H).round() as usize);
        assert!((t - 3.0).abs() < 1e-9);
        assert_eq!(b.output_bits(), expected, "steps of {h} s");
    }
}

#[test]
fn a_step_that_is_not_whole_periods_ends_with_a_partial_step() {
    let mut a = fmu3("a");
    let t = run3(&mut a, 0.0, H, 500);
    run3(&mut a, t, 0.3e-3, 1);
    let mut b = fmu3("b");
    run3(&mut b, 0.0, 0.5003, 1);
    assert_eq!(b.output_bits(), a.output_bits());
    // a rest below the 10 us minimum step joins the last whole period
    let mut c = fmu3("c");
    let t = run3(&mut c, 0.0, H, 499);
    run3(&mut c, t, 1.005e-3, 1);
    let mut d = fmu3("d");
    run3(&mut d, 0.0, 0.500005, 1);
    assert_eq!(d.output_bits(), c.output_bits());
}

#[test]
fn long_communication_steps_give_the_outputs_of_1_ms_steps_bit_for_bit_fmi2() {
    let reals: Vec<u32> = outputs()
        .into_iter()
        .filter(|v| matches!(v.ty, VarType::Real { .. }))
        .map(|v| v.vr)
        .collect();
    let run = |h: f64, n: usize| {
        let mut f = Fmu2::new("f2");
        let set = |f: &mut Fmu2, name: &str, x: f64| unsafe {
            let vr = vr(name);
            assert_eq!(hydromuscle_fmu::fmi2::fmi2SetReal(f.c, &vr, 1, &x), FMI2_OK);
        };
        set(&mut f, "metrics.window_start", 0.5);
        set(&mut f, "metrics.window_end", 2.0);
        f.init_at(0.0);
        for k in 0..n {
            assert_eq!(f.step(k as f64 * h, h), FMI2_OK, "{}", f.last_error());
        }
        reals
            .iter()
            .map(|&v| f.real(v).to_bits())
            .collect::<Vec<_>>()
    };
    let expected = run(H, 2000);
    assert_eq!(run(0.5, 4), expected);
    assert_eq!(run(2.0, 1), expected);
}

#[test]
fn a_window_that_ends_before_it_starts_is_refused_by_name() {
    let mut f = Fmu3::new("w");
    assert_eq!(f.set_real(vr("metrics.window_start"), 2.0), FMI3_OK);
    assert_eq!(f.set_real(vr("metrics.window_end"), 1.0), FMI3_OK);
    assert_eq!(f.enter_init_at(0.0), FMI3_OK);
    assert_eq!(f.exit_init(), FMI3_ERROR);
    assert!(
        f.last_error().contains("metrics.window_end"),
        "{}",
        f.last_error()
    );
}
