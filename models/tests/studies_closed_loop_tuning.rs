//! The simulated Tyreus-Luyben tuning of the rig (`models/src/studies/closed_loop_tuning.rs`):
//! rerunning it reproduces the preset `controller_gains`.

use hydromuscle_models::rig::gains as rig_gains;
use hydromuscle_models::studies::closed_loop_tuning;

/// Rerunning the simulated Tyreus-Luyben tuning reproduces the gains stored in the
/// preset (within 2 %: the search's bracket tolerance is 1 %).
#[test]
fn retuning_reproduces_the_preset_gains() {
    let e = rig_gains::chapter2_entry(4.54).unwrap();
    let cases = [(None, &e.sem), (Some(2), &e.levels[1])];
    for (level, stored) in cases {
        let r = closed_loop_tuning::retune_chapter2(4.54, level).unwrap();
        let g = stored.gains("V/rad", "V/rad/s").unwrap();
        let ku = stored.ku.si("controller_gains", "ku", "V/rad").unwrap();
        eprintln!(
            "4.54 kg {level:?}: Ku {} (preset {ku}), kp {} (preset {})",
            r.result.test.ultimate.gain, r.result.gains.kp, g.kp
        );
        assert!(
            (r.result.gains.kp / g.kp - 1.0).abs() < 0.02,
            "{level:?} kp"
        );
        assert!(
            (r.result.gains.ki / g.ki - 1.0).abs() < 0.02,
            "{level:?} ki"
        );
    }
    let c3 = rig_gains::rig_gains().unwrap().chapter3;
    let (outer, k_in) = closed_loop_tuning::retune_chapter3_cascade().unwrap();
    let stored = c3.cascade_outer.gains("Pa/rad", "Pa/rad/s").unwrap();
    assert!((outer.result.gains.kp / stored.kp - 1.0).abs() < 0.02);
    let k_in_stored = c3
        .cascade_inner
        .si("controller_gains", "inner", "V/Pa")
        .unwrap();
    assert!((k_in / k_in_stored - 1.0).abs() < 1e-6);
}
