//! The arm's own weight has one source of truth, preset `arm_rig` of the models crate
//! (`ArmParams::arm_mass`, `arm_com_distance`, `arm_inertia`: the moment fitted by
//! `studies::rig_calibration`), which the FMU's built-in arm reads. The rig's
//! `urdf/arm.urdf` must say the same: the arm link's mass and centre of mass, a
//! counterweight that balances only the carriage (whose weight reaches the arm through
//! the pin at R), and the inertia the built-in arm uses; so the bundle holds the same
//! unbalanced moment in the rapier rig as in the FMU.

use hydromuscle_models::physics::arm::ArmParams;
use hydromuscle_testbed::rig::reduced_arm::ReducedArm;
use hydromuscle_testbed::*;

fn rig(load: f64) -> Rig {
    Rig::thesis(RigOptions {
        load_mass: Some(load),
        ..RigOptions::default()
    })
    .unwrap()
}

/// The URDF's `arm` link itself (read from the file: since the rig folds the links on
/// fixed joints into their parents, the rapier arm body also carries the counterweight
/// and the load link, so its mass is not the link's).
#[test]
fn urdf_arm_link_has_the_presets_mass_and_centre_of_mass() {
    let preset = ArmParams::rig(0.0).unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf/arm.urdf");
    let robot = rapier3d_urdf::urdf_rs::read_file(&path).unwrap();
    let link = robot.links.iter().find(|l| l.name == "arm").unwrap();
    let m = link.inertial.mass.value;
    let x = link.inertial.origin.xyz.0[0];
    assert!(
        (m / preset.arm_mass - 1.0).abs() < 1e-5,
        "URDF arm {m} kg, preset {} kg",
        preset.arm_mass
    );
    assert!(
        (x - preset.arm_com_distance).abs() < 1e-6,
        "URDF arm COM {x} m, preset {} m",
        preset.arm_com_distance
    );
}

#[test]
fn counterweight_balances_only_the_carriage() {
    // with no load, the arm-fixed bodies' moment plus the carriage's is the arm link's
    let preset = ArmParams::rig(0.0).unwrap();
    let m = ReducedArm::from_rig(&rig(0.0));
    let moment = m.gravity * (m.arm_mass * m.arm_com_x + m.carriage_mass * m.lever_arm);
    let preset_moment = preset.arm_moment() * m.gravity / preset.gravity;
    assert!(
        (moment / preset_moment - 1.0).abs() < 1e-4,
        "rig {moment} N m, preset {preset_moment} N m"
    );
}

#[test]
fn built_in_arm_inertia_is_the_rigs_at_the_lift_midpoint() {
    // J(theta) = J_a + m_c R^2 cos^2 theta varies by 0.1 % over the lift; the preset
    // takes it at -10 deg, the middle of the -25 .. +5 deg lift, load excluded
    let preset = ArmParams::rig(0.0).unwrap();
    let m = ReducedArm::from_rig(&rig(0.0));
    let j = m.inertia((-10f64).to_radians());
    assert!(
        (j / preset.arm_inertia - 1.0).abs() < 2e-3,
        "rig {j} kg m2, preset {} kg m2",
        preset.arm_inertia
    );
}

#[test]
fn holding_tension_is_the_models_at_every_load() {
    for load in [0.0, 2.27, 4.54, 6.80, 9.07] {
        let f_rig = ReducedArm::from_rig(&rig(load)).holding_tension();
        let p = ArmParams::rig(load).unwrap();
        let f_model = p.holding_tension() * 9.81 / p.gravity;
        assert!(
            (f_rig / f_model - 1.0).abs() < 1e-4,
            "{load} kg: rig {f_rig} N, models {f_model} N"
        );
        // the load's part is the thesis's m g L / R
        let part = rig(load).sidecar().static_tension(load, 9.81);
        assert!((part - p.load_holding_tension() * 9.81 / p.gravity).abs() < 1e-6 * (1.0 + part));
    }
}
